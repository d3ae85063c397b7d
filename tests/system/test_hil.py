"""System test: hardware in the loop. `tbm-rig up --without dh5980_x` runs the real graph on the
wall clock while a separate process stands in for the real DH5980 bridge on the sensor's topic;
the bag and the analyser then treat the device's data like the simulated sensor's."""

from __future__ import annotations

import contextlib
import os
import re
import signal
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
import yaml

from waiting import ChildProcess, wait_until

from tbm_rig_ros import contract
from tbm_rig_ros.analysis import analyse_run, load_run
from tbm_rig_ros.bag import BagReader
from tbm_rig_ros.bag.typestore import typestore_from_bag
from tbm_rig_ros.experiment.run import DEFAULT_GRAPH
from tbm_rig_ros.plc.logic import PROBE_NOT_CONNECTED

pytestmark = pytest.mark.system

DEVICE_TOPIC = contract.accel_topic("dh5980_x")
SIMULATED_TOPIC = contract.accel_topic("dh5980_y")
SIM_TOPICS = (contract.PLC_STATE, contract.BEARING_STATE, contract.VIBRATION, SIMULATED_TOPIC)
PROBE_TOPIC = contract.temperature_topic(contract.BODY_PROBE)  # the PLC faults a start without a probe
SENSOR_ID = "DH5980-X-HIL"
RATE_HZ = 20000.0
BLOCK_SAMPLES = 1000                      # 50 ms per block, like the simulated sensor
AMPLITUDE_MPS2 = 1.5
FREQUENCY_HZ = 250.0                      # inside the DH5980 band; 80 samples per period
BLOCK_NS = round(BLOCK_SAMPLES * 1e9 / RATE_HZ)
RUN_BLOCKS = 200                          # ≈ 10 s of wall time after the PLC is started
STAMP_LAG_MAX_NS = 1_000_000_000          # stamp vs the recorder's wall-clock receive time
RATE_TOLERANCE = 0.10                     # rig seconds per wall second, around 1
FLOAT32_ATOL = 4 * float(np.finfo(np.float32).eps) * AMPLITUDE_MPS2
PLC_MODE_RUNNING = 1                      # tbm_rig_msgs/PlcState MODE_RUNNING
PLC_MODE_FAULT = 4                        # tbm_rig_msgs/PlcState MODE_FAULT
PLC_LOAD = {"thrust_setpoint_n": 5000.0, "speed_setpoint_rpm": 20.0, "thrust_ramp_n_per_s": 5000.0}

# A real DH5980 bridge as a separate process: only rclpy and the message package, the QoS and
# stamping rules of the README's topic contract, a sine of known amplitude and frequency.
STAND_IN = r'''
import array, signal, sys, threading, time
import numpy as np
import rclpy
import rclpy.duration
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from tbm_rig_msgs.msg import AccelBlock

topic, frame_id, sensor_id = sys.argv[1:4]
rate_hz, block, amplitude, frequency_hz = float(sys.argv[4]), int(sys.argv[5]), float(sys.argv[6]), float(sys.argv[7])
stop = threading.Event()
for sig in (signal.SIGINT, signal.SIGTERM):
    signal.signal(sig, lambda *_: stop.set())
rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
node = rclpy.create_node("dh5980_x_bridge")
qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                 durability=DurabilityPolicy.VOLATILE)
pub = node.create_publisher(AccelBlock, topic, qos)
while pub.get_subscription_count() == 0 and not stop.wait(0.05):
    pass  # blocks published before the recorder matched would be lost to it
print("matched: publishing", flush=True)
period_ns = round(block * 1e9 / rate_hz)
start_ns = time.time_ns()
published = 0
while not stop.is_set():
    stamp_ns = start_ns + published * period_ns
    if stop.wait(max(0, stamp_ns + period_ns - time.time_ns()) / 1e9):
        break  # the block is sent once its last sample has been taken
    n = np.arange(published * block, (published + 1) * block)
    msg = AccelBlock()
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
    msg.header.frame_id = frame_id
    msg.sequence = published + 1
    msg.sensor_id = sensor_id
    msg.sample_rate_hz = rate_hz
    samples = amplitude * np.sin(2 * np.pi * frequency_hz * n / rate_hz)
    msg.samples_mps2 = array.array("f", samples.astype(np.float32).tobytes())
    pub.publish(msg)
    published += 1
# as a well-behaved device does: its writer lives until every reader acknowledged its last block
# (destroyed at once, the blocks still in flight to another host are lost: 7 of 589 once, under load)
acked = pub.wait_for_all_acked(rclpy.duration.Duration(seconds=5.0))
print(f"published {published} blocks, sequence 1..{published}" + ("" if acked else " (not all acknowledged)"), flush=True)
node.destroy_node()
rclpy.shutdown()
'''


def expected_samples(blocks: int) -> np.ndarray:
    n = np.arange(blocks * BLOCK_SAMPLES)
    return (AMPLITUDE_MPS2 * np.sin(2 * np.pi * FREQUENCY_HZ * n / RATE_HZ)).astype(np.float32)


def hil_graph(tmp_path: Path) -> tuple[Path, Path]:
    """The packaged graph with the PLC's load set-points and the bag in `tmp_path`."""
    data = yaml.safe_load(Path(DEFAULT_GRAPH).read_text(encoding="utf-8"))
    nodes = {node["name"]: node for node in data["nodes"]}
    nodes["plc"].setdefault("parameters", {}).update(PLC_LOAD)
    bag = tmp_path / "bag"
    nodes["recorder"]["parameters"]["output"] = str(bag)
    path = tmp_path / "rig.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    return path, bag


@contextlib.contextmanager
def graph_up(args: list[str], env: dict[str, str], cwd: Path) -> Iterator[ChildProcess]:
    """`tbm-rig up ...`; on the way out also kills nodes that a killed launcher left behind."""
    up = ChildProcess.python("-m", "tbm_rig_ros.cli", "up", *args, env=env, cwd=cwd)
    try:
        yield up
    finally:
        up.stop(timeout_s=20)
        pids = [int(p) for p in re.findall(r"\[launcher\] node '\w+' started \(pid (\d+)\)", up.output())]
        for pid in pids:
            if _is_our_node(pid, env["ROS_DOMAIN_ID"]):
                os.killpg(pid, signal.SIGKILL)


def _is_our_node(pid: int, domain: str) -> bool:
    """A live process of this test's graph (its pid may have been reused by anyone else)."""
    try:
        cmdline = Path(f"/proc/{pid}/cmdline").read_bytes()
        environ = Path(f"/proc/{pid}/environ").read_bytes().split(b"\0")
    except OSError:
        return False
    return b"tbm_rig_ros.nodes" in cmdline and f"ROS_DOMAIN_ID={domain}".encode() in environ


class RecorderReport:
    """The recorder's latest `received` count per topic, from /diagnostics."""

    def __init__(self, probe) -> None:
        from diagnostic_msgs.msg import DiagnosticArray
        self.received: dict[str, int] = {}
        probe.create_subscription(DiagnosticArray, contract.DIAGNOSTICS, self._on_diagnostics, 10)

    def _on_diagnostics(self, msg) -> None:
        for status in msg.status:
            if status.name.startswith("recorder: "):
                values = {kv.key: kv.value for kv in status.values}
                self.received[status.name.removeprefix("recorder: ")] = int(values["received"])

    def count(self, topic: str) -> int:
        return self.received.get(topic, 0)


class PlcWatch:
    """The PLC's latest mode and status, from its state topic."""

    def __init__(self, probe) -> None:
        from tbm_rig_msgs.msg import PlcState
        self.mode: int | None = None
        self.statuses: list[str] = []
        probe.create_subscription(PlcState, contract.PLC_STATE, self._on_state, 100)

    def _on_state(self, msg) -> None:
        self.mode = msg.mode
        if not self.statuses or self.statuses[-1] != msg.status:
            self.statuses.append(msg.status)


START_ATTEMPTS = 5


def _spin_for(seconds: float, spin) -> None:
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        spin()


def start_plc(probe, spin, plc: PlcWatch) -> None:
    """Press start and wait for the PLC to report RUNNING. The PLC refuses a start while its probe
    subscription has matched no publisher (the start permissive); it faults, fail-safe, on a probe it
    cannot trust at that tick: "no body probe reading yet" (its own subscription has no reading), or
    "no body probe reading for" (the simulator, catching up on the wall clock after its slow first
    steps, stamps the readings more than 3 s behind). An operator then presses start again, and so does
    this test, up to START_ATTEMPTS times, a second apart. Any other fault fails the test with the
    PLC's statuses."""
    from std_srvs.srv import Trigger
    client = probe.create_client(Trigger, "/plc/start")
    wait_until(client.service_is_ready, 20, "the PLC's start service", spin)
    for attempt in range(1, START_ATTEMPTS + 1):
        future = client.call_async(Trigger.Request())
        wait_until(future.done, 10, "the PLC to answer start", spin)
        reply = future.result()
        if not reply.success:  # the start permissive: the PLC has not matched the probe yet
            assert PROBE_NOT_CONNECTED in reply.message and attempt < START_ATTEMPTS, reply.message
            print(f"start {attempt} refused ({reply.message}); pressing start again in 1 s")
            _spin_for(1.0, spin)
            continue
        plc.mode = None
        wait_until(lambda: plc.mode in (PLC_MODE_RUNNING, PLC_MODE_FAULT), 10,
                   "the PLC to report RUNNING or FAULT", spin)
        if plc.mode == PLC_MODE_RUNNING:
            return
        assert attempt < START_ATTEMPTS and "no body probe reading" in plc.statuses[-1], plc.statuses
        print(f"start {attempt} faulted ({plc.statuses[-1]}); pressing start again in 1 s")
        _spin_for(1.0, spin)


def stamps_and_log_times(bag: Path, topic: str) -> tuple[np.ndarray, np.ndarray]:
    """header.stamp and the recorder's receive time (log time) of every message, (ns)."""
    with BagReader(bag) as reader:
        store = typestore_from_bag(reader)
        type_name = reader.topics[topic].type
        pairs = []
        for raw in reader.messages([topic]):
            stamp = store.deserialize_cdr(raw.data, type_name).header.stamp
            pairs.append((stamp.sec * 1_000_000_000 + stamp.nanosec, raw.log_time_ns))
    return np.array(pairs, dtype=np.int64).T


def rig_seconds_per_wall_second(stamps_ns: np.ndarray, log_ns: np.ndarray) -> float:
    """Slope of the stamps against the receive times: a least-squares fit, so that the burst in
    which the simulator catches up after its slow first step does not dominate."""
    wall_s, rig_s = (log_ns - log_ns[0]) * 1e-9, (stamps_ns - stamps_ns[0]) * 1e-9
    return float(np.polyfit(wall_s, rig_s, 1)[0])


def run_with_stand_in(tmp_path: Path, env: dict[str, str], probe, spin) -> tuple[Path, int]:
    """`tbm-rig up --without dh5980_x` plus the stand-in bridge, the PLC loaded for ≈ 10 s, then
    SIGINT to both; the bag and the number of blocks the stand-in published."""
    report = RecorderReport(probe)
    plc = PlcWatch(probe)
    graph, bag = hil_graph(tmp_path)
    script = tmp_path / "dh5980_bridge.py"
    script.write_text(STAND_IN, encoding="utf-8")
    with graph_up([str(graph), "--without", "dh5980_x"], env, tmp_path) as up, \
            ChildProcess([sys.executable, str(script), DEVICE_TOPIC, "seat_x", SENSOR_ID, str(RATE_HZ),
                          str(BLOCK_SAMPLES), str(AMPLITUDE_MPS2), str(FREQUENCY_HZ)], env) as device:
        headline = up.wait_for_line(r"HIL mode: ", timeout_s=20)
        assert ("dh5980_x left out; a device must publish tbm_rig_msgs/msg/AccelBlock on "
                f"{DEVICE_TOPIC}; graph paced to the wall clock") in headline
        device.wait_for_line(r"^matched: publishing$", timeout_s=30)
        wait_until(lambda: all(report.count(t) > 0 for t in (DEVICE_TOPIC, PROBE_TOPIC, *SIM_TOPICS)),
                   30, "the recorder to receive the device's, the probe's and the simulator's topics",
                   spin)
        start_plc(probe, spin, plc)
        blocks_at_start = report.count(SIMULATED_TOPIC)
        wait_until(lambda: report.count(SIMULATED_TOPIC) >= blocks_at_start + RUN_BLOCKS, 30,
                   f"{RUN_BLOCKS} more simulated sensor blocks", spin)
        assert device.stop() == 0, device.output()
        published = int(device.wait_for_line(r"^published \d+ blocks", timeout_s=5).split()[1])
        wait_until(lambda: report.count(DEVICE_TOPIC) >= published, 10,
                   f"the recorder to receive all {published} device blocks", spin)
        up.proc.send_signal(signal.SIGINT)
        assert up.proc.wait(timeout=30) == 0, up.output()
        up.wait_for_line(r"\[recorder\] bag closed: ", timeout_s=5)
    return bag, published


def assert_device_blocks_recorded_whole(run, published: int) -> None:
    stats = run.stats[DEVICE_TOPIC]
    assert (stats.count, stats.sequence_gaps, stats.first_sequence, stats.last_sequence) == \
        (published, 0, 1, published)
    device = run.accel[DEVICE_TOPIC]
    assert (device.mount, device.sensor_id, device.sample_rate_hz) == ("seat_x", SENSOR_ID, RATE_HZ)
    assert set(device.block_sizes.tolist()) == {BLOCK_SAMPLES}
    assert set(np.diff(device.block_stamps_ns).tolist()) == {BLOCK_NS}
    np.testing.assert_allclose(device.samples_mps2, expected_samples(published), rtol=0,
                               atol=FLOAT32_ATOL)
    assert abs(np.max(np.abs(device.samples_mps2)) - AMPLITUDE_MPS2) <= FLOAT32_ATOL


def assert_stamps_track_the_wall_clock(run) -> tuple[dict[str, float], dict[str, float]]:
    """Rig seconds per wall second and max |stamp − receive time| (ms) per simulated topic.

    The receive time is when the recorder's callback ran; while it subscribes to the graph's
    topics it lags by up to ~1 s under load, and the start gate holds each topic's first messages
    until the recorder subscribes, then sends them in a burst; so the lag and the rate are both
    checked from the PLC's start on (the test starts the PLC once the recorder receives every
    topic)."""
    running = run.plc.stamps_ns[run.plc.values["mode"] == PLC_MODE_RUNNING]
    assert running.size > 0, f"no RUNNING PLC state in the bag; modes {set(run.plc.values['mode'])}"
    rates, lags_ms = {}, {}
    for topic in SIM_TOPICS:
        stamps_ns, log_ns = stamps_and_log_times(run.path, topic)
        since_start = log_ns >= running[0]
        lags_ms[topic] = float(np.max(np.abs(log_ns - stamps_ns)[since_start])) / 1e6
        assert lags_ms[topic] < STAMP_LAG_MAX_NS / 1e6, topic
        rates[topic] = rig_seconds_per_wall_second(stamps_ns[since_start], log_ns[since_start])
        assert abs(rates[topic] - 1.0) < RATE_TOLERANCE, (topic, rates[topic])
    stamps_ns, log_ns = stamps_and_log_times(run.path, DEVICE_TOPIC)
    assert np.all(log_ns - stamps_ns >= BLOCK_NS)  # a device sends a block once it is complete
    assert np.all((log_ns - stamps_ns)[log_ns >= running[0]] < BLOCK_NS + STAMP_LAG_MAX_NS)
    return rates, lags_ms


def assert_analysed_like_a_simulated_sensor(run) -> None:
    analysis = analyse_run(run)
    rows = {row.quantity: row for row in analysis.rows}
    assert {f"{DEVICE_TOPIC} RMS", f"{DEVICE_TOPIC} peak", f"{SIMULATED_TOPIC} RMS"} <= rows.keys()
    assert rows[f"{DEVICE_TOPIC} RMS"].measured == pytest.approx(AMPLITUDE_MPS2 / np.sqrt(2), rel=0.02)
    assert rows[f"{DEVICE_TOPIC} peak"].measured == pytest.approx(AMPLITUDE_MPS2, abs=FLOAT32_ATOL)
    assert analysis.operating_point.radial_load_n == pytest.approx(PLC_LOAD["thrust_setpoint_n"])


def test_a_device_process_replaces_dh5980_x_on_the_wall_clock(tmp_path, ros_env, ros_probe):
    wall_start = time.monotonic()
    bag, published = run_with_stand_in(tmp_path, ros_env, *ros_probe)
    run_wall_s = time.monotonic() - wall_start

    run = load_run(bag)
    assert_device_blocks_recorded_whole(run, published)
    simulated = run.stats[SIMULATED_TOPIC]
    assert simulated.count >= RUN_BLOCKS and simulated.sequence_gaps == 0
    rates, lags_ms = assert_stamps_track_the_wall_clock(run)
    assert_analysed_like_a_simulated_sensor(run)
    print(f"HIL run: {run_wall_s:.1f} s wall; device blocks {published}, simulated "
          f"{simulated.count}; rig/wall, max |stamp - receive time|: "
          + ", ".join(f"{t} {rates[t]:.4f} {lags_ms[t]:.0f} ms" for t in SIM_TOPICS))

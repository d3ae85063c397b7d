"""System test: the rig split across two hosts with `tbm-rig up --only`.

Two network namespaces joined by a veth pair stand in for two PCs (`tests/netns.py`): host A runs
`up --only plc,bearing_sim`, host B `up --only dh5980_x,dh5980_y,thermo_body,recorder`, both in
one ROS domain with ROS_AUTOMATIC_DISCOVERY_RANGE=SUBNET (only inside the namespaces). A conductor
on host B runs a short programme through the PLC and the simulator on host A; the bag must be
complete (0 lost, 0 sequence gaps) and hold the same payloads as the same programme run on one
host (`tbm-rig experiment`'s `run_experiment`, same graph, seed, profile and programme),
compared by `scripts/golden_payloads.py`'s functions. The data must have crossed the veth.

The wall-clock (HIL) variant: host A runs `up --only plc,bearing_sim --wall-clock` and a DH5980
stand-in in place of dh5980_x (the process of `test_hil.py`), host B the rest with the recorder;
every block the device published is in the bag, in order, without a gap.
"""

from __future__ import annotations

import dataclasses
import importlib.util
import signal
import sys
import time
from contextlib import ExitStack
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from conftest import unique_domain_id
from netns import Host, NamespacesUnavailable, TwoHosts
from published_counts import assert_everything_published_is_recorded
from waiting import ChildProcess, isolated_ros_env

from tbm_rig_ros import contract
from tbm_rig_ros.analysis import load_run
from tbm_rig_ros.bag import BagReader
from tbm_rig_ros.bag.typestore import typestore_from_bag
from tbm_rig_ros.experiment.run import DEFAULT_GRAPH, prepare_graph, run_experiment
from tbm_rig_ros.launch import GraphSpec, load_graph
from tbm_rig_ros.model.profiles import Profile
from tbm_rig_ros.plc import Mode, parse_program

pytestmark = pytest.mark.system

ROOT = Path(__file__).resolve().parents[2]
HOST_A_NODES = "plc,bearing_sim"
HOST_B_NODES = "dh5980_x,dh5980_y,thermo_body,recorder"
HOST_A_TOPICS = (contract.CLOCK, contract.PLC_STATE, contract.BEARING_STATE, contract.VIBRATION)
PROGRAM = parse_program({"name": "two-hosts", "interference_um": 30, "steps": [
    {"name": "run-up", "thrust_n": 0, "speed_rpm": 20, "clamp_mpa": 10, "duration_s": 0.5},
    {"name": "cut", "thrust_n": 2000, "speed_rpm": 20, "clamp_mpa": 10, "duration_s": 1.5},
    {"name": "unload", "thrust_n": 0, "speed_rpm": 0, "clamp_mpa": 10, "duration_s": 0.5}]})
FAST_RAMPS = {"thrust_ramp_n_per_s": 8000.0, "speed_ramp_rpm_per_s": 80.0}  # a short run that still cuts
COMPLETED_AFTER_NS = 2_500_000_000  # the programme's steps (its ramps fit inside them)
RUN_TIMEOUT_S = 90.0


def _module(name: str, path: Path) -> Any:
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


golden = _module("golden_payloads", ROOT / "scripts" / "golden_payloads.py")
hil = _module("two_hosts_hil", Path(__file__).with_name("test_hil.py"))  # its DH5980 stand-in

# Runs on host B, where the recorder is: the PLC and the simulator it drives are on host A.
CONDUCTOR = r'''
import sys, time
from tbm_rig_ros.experiment.conductor import Conductor
from tbm_rig_ros.plc import parse_program
started = time.monotonic()
program, recorded = parse_program(sys.argv[1]), sys.argv[2].split(",")
with Conductor() as conductor:
    conductor.wait_for(conductor.run_client.service_is_ready, 60, "the PLC's run_program service")
    print(f"found the PLC on the other host after {time.monotonic() - started:.2f} s", flush=True)
    conductor.wait_until_wired(recorded, timeout_s=60)
    print(f"wired after {time.monotonic() - started:.2f} s", flush=True)
    print(conductor.run_program(program), flush=True)
    conductor.start_simulator()
    conductor.follow_program(program, 60, lambda rig_s, plc: None)
    conductor.stop_simulator()
    # across hosts a lost datagram is resent at the next heartbeat (3 s): counts still for 4 s
    conductor.wait_until_drained(timeout_s=60, quiet_reports=9)
print(f"conducted in {time.monotonic() - started:.2f} s", flush=True)
'''

# Prints "received TOPIC N" whenever the recorder's /diagnostics report a new count on a watched
# TOPIC, and "reached" once each TOPIC=COUNT has at least COUNT; runs until SIGINT.
WATCHER = r'''
import signal, sys, rclpy
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.signals import SignalHandlerOptions
wanted = {topic: int(count) for topic, count in (arg.rsplit("=", 1) for arg in sys.argv[1:])}
received, stop = {}, []
signal.signal(signal.SIGINT, lambda *_: stop.append(True))
def on_diagnostics(msg):
    for status in msg.status:
        topic = status.name.removeprefix("recorder: ")
        if topic in wanted:
            count = int({kv.key: kv.value for kv in status.values}["received"])
            if received.get(topic) != count:
                print(f"received {topic} {count}", flush=True)
            received[topic] = count
rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
node = rclpy.create_node("two_hosts_watcher")
node.create_subscription(DiagnosticArray, "/diagnostics", on_diagnostics, 10)
reached = False
while not stop:
    rclpy.spin_once(node, timeout_sec=0.1)
    if not reached and all(received.get(topic, 0) >= count for topic, count in wanted.items()):
        reached = True
        print("reached", flush=True)
'''


@pytest.fixture
def two_hosts():
    hosts = TwoHosts()
    try:
        hosts.create()
    except NamespacesUnavailable as exc:
        # a missing privilege or tool, not a missing feature (tests/test_hygiene.py ENVIRONMENT_SKIPS)
        pytest.skip(f"cannot make two network namespaces: {exc}")
    try:
        yield hosts
    finally:
        hosts.delete()


def namespace_env() -> dict[str, str]:
    return {"ROS_DOMAIN_ID": str(unique_domain_id()), "ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"}


def graph_data(graph: GraphSpec) -> dict[str, Any]:
    """A GraphSpec as the mapping of a graph file (`parse_graph` reads it back)."""
    def plain(value: Any) -> Any:
        return list(value) if isinstance(value, tuple) else value
    nodes = [{k: plain(v) for k, v in dataclasses.asdict(node).items() if v is not None}
             for node in graph.nodes]
    head = {"name": graph.name, "parameters": graph.parameters, "env": graph.env, "nodes": nodes}
    return head if graph.domain_id is None else {**head, "domain_id": graph.domain_id}


def write_graph(path: Path, data: dict[str, Any]) -> Path:
    path.write_text(yaml.safe_dump(data, sort_keys=False), encoding="utf-8")
    return path


def rig(tmp_path: Path) -> Path:
    """The packaged rig with the PLC's fast ramps, as a file both runs start."""
    graph = load_graph(DEFAULT_GRAPH).with_parameters("plc", FAST_RAMPS)
    return write_graph(tmp_path / "rig.yaml", graph_data(graph))


def start(stack: ExitStack, host: Host, env: dict[str, str], *command: str, cwd: Path) -> ChildProcess:
    return stack.enter_context(ChildProcess(host.argv(env, *command), cwd=cwd))


def up(stack: ExitStack, host: Host, env: dict[str, str], graph: Path, *options: str) -> ChildProcess:
    return start(stack, host, env, sys.executable, "-m", "tbm_rig_ros.cli", "up", str(graph), *options,
                 cwd=graph.parent)


def wait_for_exit(child: ChildProcess, others: list[ChildProcess], timeout_s: float, what: str) -> int:
    """`child`'s exit code; fails (with everyone's output) if it takes longer or another dies first."""
    deadline = time.monotonic() + timeout_s
    while child.proc.poll() is None:
        dead = [o for o in others if o.proc.poll() is not None]
        if dead or time.monotonic() > deadline:
            why = f"{dead[0].proc.args[-4:]} exited" if dead else f"timed out after {timeout_s:g} s"
            raise AssertionError(f"{what}: {why}\n" + outputs(child, *others))
        try:
            child.proc.wait(timeout=0.1)
        except Exception:  # noqa: BLE001 - subprocess.TimeoutExpired: not yet
            pass
    return child.proc.returncode


def outputs(*children: ChildProcess) -> str:
    return "\n".join(f"--- {' '.join(c.proc.args[-4:])}\n" + "\n".join(c.lines[-60:]) for c in children)


def keep_logs(directory: Path, **children: ChildProcess) -> None:
    """Each child's output in DIRECTORY/NAME.log, for a look after a failure."""
    for name, child in children.items():
        (directory / f"{name}.log").write_text(child.output() + "\n", encoding="utf-8")


def stop_ups(*ups: ChildProcess) -> None:
    """SIGINT to every `tbm-rig up` at once; each must exit 0, the recorder's bag closed."""
    for child in ups:
        child.proc.send_signal(signal.SIGINT)
    for child in ups:
        assert wait_for_exit(child, [], 30, "tbm-rig up to stop on SIGINT") == 0, outputs(*ups)
    assert any("[recorder] bag closed: " in child.output() for child in ups), outputs(*ups)


def assert_complete(bag: Path) -> None:
    """Every topic recorded with 0 sequence gaps, and the recorder counted 0 lost on each."""
    run = load_run(bag)
    gaps = {topic: stats.sequence_gaps for topic, stats in run.stats.items()}
    counts = {topic: stats.count for topic, stats in run.stats.items()}
    assert gaps and all(counts.values()) and set(gaps.values()) == {0}, \
        ({t for t, n in counts.items() if not n}, gaps)
    lost = {k: v for k, v in run.custom_data.items() if k.startswith("recorder.lost.")}
    assert {f"recorder.lost.{topic}" for topic in run.stats} <= set(lost) and set(lost.values()) == {"0"}, lost


def stamps(bag: Path, topic: str) -> np.ndarray:
    """The stamp (header.stamp, or a Clock's clock) of each message on `topic`, in recorded order (ns)."""
    with BagReader(bag) as reader:
        store = typestore_from_bag(reader)
        type_name = reader.topics[topic].type
        messages = [store.deserialize_cdr(raw.data, type_name) for raw in reader.messages([topic])]
    times = [m.clock if topic == contract.CLOCK else m.header.stamp for m in messages]
    return np.array([t.sec * 1_000_000_000 + t.nanosec for t in times], dtype=np.int64)


def completed_ns(bag: Path) -> int:
    """Rig time of the PLC's first state reporting the programme completed and idle."""
    with BagReader(bag) as reader:
        store = typestore_from_bag(reader)
        type_name = reader.topics[contract.PLC_STATE].type
        for raw in reader.messages([contract.PLC_STATE]):
            state = store.deserialize_cdr(raw.data, type_name)
            if state.programs_completed >= 1 and state.mode == Mode.IDLE:
                return state.header.stamp.sec * 1_000_000_000 + state.header.stamp.nanosec
    raise AssertionError(f"{bag}: the programme never completed")


def payloads_before(bag: Path, end_ns: int) -> dict[str, list[str]]:
    """golden_payloads' payloads of the messages stamped before `end_ns` (the programme's end, as
    in test_lead_equivalence.py: after it the conductor stops the simulator on the wall clock, and
    a leading PLC has published its lead), a /clock the simulator said again (its PLC had not
    answered within 0.25 s of wall time: a wall-clock artefact) counted once."""
    out = golden.payloads(bag)
    for topic, messages in out.items():
        times = stamps(bag, topic)
        assert len(times) == len(messages) and np.all(np.diff(times) >= 0), f"{bag}: {topic} out of order"
        out[topic] = messages[:int(np.sum(times < end_ns))]
    clock = out[contract.CLOCK]
    out[contract.CLOCK] = [m for i, m in enumerate(clock) if i == 0 or m != clock[i - 1]]
    return out


def bytes_of(bag: Path, topics: tuple[str, ...]) -> int:
    with BagReader(bag) as reader:
        return sum(len(raw.data) for raw in reader.messages(list(topics)))


def run_split(hosts: TwoHosts, tmp_path: Path) -> tuple[Path, str, int, str]:
    """The programme through the graph split across the two hosts: the bag, the conductor's
    output, the bytes host A sent over the veth and both hosts' output."""
    bag = tmp_path / "two_hosts" / "bag"
    graph = prepare_graph(load_graph(rig(tmp_path)), bag, PROGRAM, Profile.PHYSICAL)
    path = write_graph(tmp_path / "split.yaml", graph_data(graph))
    recorded = ",".join(graph.node("recorder").parameters["topics"])
    env = namespace_env()
    sent_before = hosts.a.veth_bytes()[1]
    with ExitStack() as stack:
        host_a = up(stack, hosts.a, env, path, "--only", HOST_A_NODES)
        host_b = up(stack, hosts.b, env, path, "--only", HOST_B_NODES)
        conductor = start(stack, hosts.b, env, sys.executable, "-c", CONDUCTOR,
                          yaml.safe_dump(PROGRAM.as_dict()), recorded, cwd=tmp_path)
        stack.callback(keep_logs, tmp_path, host_a=host_a, host_b=host_b, conductor=conductor)
        code = wait_for_exit(conductor, [host_a, host_b], RUN_TIMEOUT_S, "the conductor on host B")
        assert code == 0, outputs(conductor, host_a, host_b)
        stop_ups(host_a, host_b)
    assert "split graph: bearing_sim, plc here" in host_a.output()
    return bag, conductor.output(), hosts.a.veth_bytes()[1] - sent_before, host_a.output() + host_b.output()


def run_single_host(tmp_path: Path) -> Path:
    out = tmp_path / "one_host"
    out.mkdir()
    with isolated_ros_env(), (out / "graph.log").open("w") as log:
        result = run_experiment(out, PROGRAM, graph_path=rig(tmp_path), sink=log,
                                timeout_s=RUN_TIMEOUT_S, profile=Profile.PHYSICAL)
    return result.bag_path


def test_the_graph_split_across_two_hosts_records_what_one_host_records(two_hosts, tmp_path):
    started = time.monotonic()
    bag, conducted, sent, ups_output = run_split(two_hosts, tmp_path)
    split_s = time.monotonic() - started
    assert_complete(bag)
    # the publishers of host A, the sensors of host B: every message each published is in the bag
    logged = assert_everything_published_is_recorded(bag, ups_output)
    assert set(logged) == set(load_run(bag).stats), logged
    # the data went over the veth, not through shared memory between the namespaces
    assert sent > bytes_of(bag, HOST_A_TOPICS), (sent, bytes_of(bag, HOST_A_TOPICS))

    started = time.monotonic()
    reference = run_single_host(tmp_path)
    single_s = time.monotonic() - started
    assert_complete(reference)
    end_ns = completed_ns(reference)
    assert completed_ns(bag) == end_ns >= COMPLETED_AFTER_NS
    split, single = payloads_before(bag, end_ns), payloads_before(reference, end_ns)
    assert set(split) == set(single) >= {*HOST_A_TOPICS, contract.accel_topic("dh5980_x")}
    assert golden.differences(split, single) == []
    counts = ", ".join(f"{topic} {len(messages)}" for topic, messages in sorted(split.items()))
    print(f"two hosts: {split_s:.1f} s wall ({conducted.strip().splitlines()[0]}; "
          f"{conducted.strip().splitlines()[-1]}), host A sent {sent / 1e6:.2f} MB over the veth; "
          f"one host: {single_s:.1f} s; same payloads: {counts}")


def hil_graph(tmp_path: Path) -> tuple[Path, Path]:
    bag = tmp_path / "hil" / "bag"
    graph = load_graph(DEFAULT_GRAPH).with_parameters("recorder", {"output": str(bag)})
    return write_graph(tmp_path / "hil.yaml", graph_data(graph)), bag


HIL_BLOCKS = 20  # ≈ 1 s of wall time once the device's blocks reach the recorder


def run_hil_split(hosts: TwoHosts, tmp_path: Path) -> tuple[Path, int, str]:
    """Host A: PLC, simulator and the DH5980 stand-in; host B: dh5980_y, the probe, the recorder;
    both on the wall clock. The bag, the number of blocks the device published and both hosts'
    output."""
    path, bag = hil_graph(tmp_path)
    script = tmp_path / "dh5980_bridge.py"
    script.write_text(hil.STAND_IN, encoding="utf-8")
    env = namespace_env()
    device_topic = hil.DEVICE_TOPIC
    with ExitStack() as stack:
        host_a = up(stack, hosts.a, env, path, "--only", HOST_A_NODES, "--wall-clock")
        host_b = up(stack, hosts.b, env, path, "--only", "dh5980_y,thermo_body,recorder", "--wall-clock")
        watch = start(stack, hosts.b, env, sys.executable, "-c", WATCHER, f"{device_topic}={HIL_BLOCKS}",
                      f"{hil.SIMULATED_TOPIC}=1", f"{contract.PLC_STATE}=1",
                      f"{contract.temperature_topic(contract.BODY_PROBE)}=1", cwd=tmp_path)
        device = start(stack, hosts.a, env, sys.executable, str(script), device_topic, "seat_x", hil.SENSOR_ID,
                       str(hil.RATE_HZ), str(hil.BLOCK_SAMPLES), str(hil.AMPLITUDE_MPS2),
                       str(hil.FREQUENCY_HZ), cwd=tmp_path)
        stack.callback(keep_logs, tmp_path, host_a=host_a, host_b=host_b, device=device, watch=watch)
        watch.wait_for_line(r"^reached$", timeout_s=RUN_TIMEOUT_S)
        assert device.stop() == 0, device.output()
        published = int(device.wait_for_line(r"^published \d+ blocks", timeout_s=5).split()[1])
        watch.wait_for_line(rf"^received {device_topic} {published}$", timeout_s=30)
        stop_ups(host_a, host_b)
    assert "wall clock on every node" in host_a.output()
    return bag, published, host_a.output() + host_b.output()


def test_a_device_on_the_other_host_is_recorded_without_loss_on_the_wall_clock(two_hosts, tmp_path):
    started = time.monotonic()
    bag, published, ups_output = run_hil_split(two_hosts, tmp_path)
    wall_s = time.monotonic() - started
    run = load_run(bag)
    assert_complete(bag)
    # our nodes on both hosts: all they published is in the bag; the device (not ours) sends no
    # count, and the bag names it as a publisher that did not report
    logged = assert_everything_published_is_recorded(bag, ups_output)
    assert set(logged) == set(run.stats) - {hil.DEVICE_TOPIC}, logged
    assert run.custom_data[f"recorder.unreported.{hil.DEVICE_TOPIC}"] == "/dh5980_x_bridge", run.custom_data
    assert contract.CLOCK not in run.stats  # nothing publishes /clock on the wall clock
    hil.assert_device_blocks_recorded_whole(run, published)
    assert run.stats[hil.SIMULATED_TOPIC].sequence_gaps == 0
    np.testing.assert_array_equal(run.accel[hil.DEVICE_TOPIC].block_sizes, hil.BLOCK_SAMPLES)
    print(f"HIL on two hosts: {wall_s:.1f} s wall; device blocks {published}, all recorded; "
          f"simulated {hil.SIMULATED_TOPIC} {run.stats[hil.SIMULATED_TOPIC].count}")

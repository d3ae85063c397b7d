"""Rehearsed faults in the nodes started by hand, rosrun-style (`nodes.fault_injection`): a DH5980
given a dropout at start and a NaN at run time (`faults` set through the parameter service), the
simulator a spike on the true vibration; each fault's start and end on /rig/faults."""

from __future__ import annotations

import array
import json

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray
from rcl_interfaces.msg import Parameter, ParameterType, ParameterValue
from rcl_interfaces.srv import SetParameters
from tbm_rig_msgs.msg import AccelBlock, VibrationBlock
from waiting import ChildProcess, wait_until

from tbm_rig_ros import contract
from tbm_rig_ros.nodes.qos import DATA_QOS, FAULT_QOS
from tbm_rig_ros.nodes.runtime import ns_to_stamp, stamp_to_ns

STEP_NS = 50_000_000
SOURCE_HZ, SAMPLES = 20000.0, 1000


def _fault(kind: str, target: str, at_s: float, duration_s: float, **extra) -> str:
    return json.dumps([{"kind": kind, "target": target, "at_s": at_s, "duration_s": duration_s, **extra}])


def _events(messages: list[DiagnosticArray]) -> list[tuple[int, str, str]]:
    """(stamp, event, kind) of each fault event received."""
    found = []
    for msg in messages:
        values = {kv.key: kv.value for kv in msg.status[0].values}
        found.append((stamp_to_ns(msg.header.stamp), values["event"], json.loads(values["fault"])["kind"]))
    return found


def _block(k: int) -> VibrationBlock:
    msg = VibrationBlock(sequence=k + 1, sample_rate_hz=SOURCE_HZ)
    ns_to_stamp(k * STEP_NS, msg.header.stamp)
    noise = np.random.default_rng(k).normal(0.0, 0.5, SAMPLES).astype(np.float32)
    msg.seat_x_mps2 = array.array("f", noise.tobytes())
    msg.disc_y_mps2 = array.array("f", noise.tobytes())
    return msg


def test_a_dh5980_drops_blocks_at_start_and_nans_once_set_at_run_time(ros_env, ros_probe):
    node, spin = ros_probe
    out: list[AccelBlock] = []
    faults: list[DiagnosticArray] = []
    node.create_subscription(AccelBlock, contract.accel_topic("dh5980_x"), out.append, DATA_QOS)
    node.create_subscription(DiagnosticArray, contract.FAULTS, faults.append, FAULT_QOS)
    vibration = node.create_publisher(VibrationBlock, contract.VIBRATION, DATA_QOS)
    with ChildProcess.python("-m", "tbm_rig_ros.nodes.dh5980", "--ros-args", "-r", "__node:=dh5980_x",
                             "-p", f"faults:={json.dumps(_fault('dropout', 'dh5980_x', 0.2, 0.2))}",
                             env=ros_env) as sensor:
        wait_until(lambda: vibration.get_subscription_count() > 0 and node.count_publishers(contract.FAULTS) > 0,
                   20, "the DH5980 wired", spin)
        for k in range(21):                          # rig time 0 … 1.0 s
            vibration.publish(_block(k))
        wait_until(lambda: len(out) >= 17 and len(faults) >= 2, 20, "the blocks and the dropout's events", spin)
        assert [m.sequence for m in out] == [1, 2, 3, 4] + list(range(9, 22))     # 0.20–0.35 s dropped
        assert _events(faults) == [(200_000_000, "start", "dropout"), (400_000_000, "end", "dropout")]
        client = node.create_client(SetParameters, "/dh5980_x/set_parameters")
        wait_until(client.service_is_ready, 20, "the DH5980's parameter service", spin)
        value = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=_fault("nan", "dh5980_x", 0.1, 0.1))
        future = client.call_async(SetParameters.Request(parameters=[Parameter(name="faults", value=value)]))
        wait_until(future.done, 20, "the parameter set", spin)
        assert future.result().results[0].successful
        for k in range(21, 31):                      # 1.05 … 1.5 s: the NaN counts from 1.0 s
            vibration.publish(_block(k))
        wait_until(lambda: len(out) >= 27 and len(faults) >= 4, 20, "the NaN's blocks and events", spin)
        nan_blocks = [stamp_to_ns(m.header.stamp) for m in out if np.isnan(np.asarray(m.samples_mps2)).any()]
        assert nan_blocks == [1_100_000_000, 1_150_000_000]   # the blocks of 1.10–1.20 s
        assert _events(faults)[2:] == [(1_100_000_000, "start", "nan"), (1_200_000_000, "end", "nan")]
        bad = ParameterValue(type=ParameterType.PARAMETER_STRING, string_value=_fault("nan", "dh5980_y", 0.1, 0.1))
        future = client.call_async(SetParameters.Request(parameters=[Parameter(name="faults", value=bad)]))
        wait_until(future.done, 20, "the refused parameter set", spin)
        assert "target='dh5980_y' refused: allowed 'dh5980_x', this node" in future.result().results[0].reason
    assert sensor.proc.returncode == 0, sensor.output()


def test_the_simulator_adds_a_spike_to_the_true_vibration(ros_env, ros_probe):
    node, spin = ros_probe
    blocks: list[VibrationBlock] = []
    faults: list[DiagnosticArray] = []
    node.create_subscription(VibrationBlock, contract.VIBRATION, blocks.append, DATA_QOS)
    node.create_subscription(DiagnosticArray, contract.FAULTS, faults.append, FAULT_QOS)
    spike = _fault("spike", "bearing_sim", 0.1, 0.05, magnitude=500.0)
    with ChildProcess.python("-m", "tbm_rig_ros.nodes.bearing_sim", "--ros-args", "-p", f"faults:={json.dumps(spike)}",
                             "-p", "lockstep_plc:=false", "-p", "publish_clock:=false", "-p", "end_time_sec:=0.3",
                             "-p", "min_vibration_subscribers:=1", env=ros_env) as sim:
        wait_until(lambda: len(blocks) >= 6 and len(faults) >= 2, 60, "six blocks and the spike's events", spin)
    assert sim.proc.returncode == 0, sim.output()
    origin_ns = stamp_to_ns(blocks[0].header.stamp)            # wall-clock stamps: rig time 0 is the first
    peaks = {stamp_to_ns(b.header.stamp) - origin_ns: float(np.max(np.asarray(b.seat_x_mps2))) for b in blocks}
    assert [t for t, peak in peaks.items() if peak > 400.0] == [100_000_000]
    events = _events(faults)
    assert [(t - origin_ns, e, k) for t, e, k in events] == [(100_000_000, "start", "spike"),
                                                             (150_000_000, "end", "spike")]

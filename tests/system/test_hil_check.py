"""System test: `tbm-rig hil check NODE`. The project's own simulated sensors, in a rig graph on the
wall clock (`tbm-rig up --wall-clock`, in the test's own ROS domain: `ros_env`), pass; each deliberately broken device stand-in
(tests/devices.py: a separate rclpy process with one defect) fails exactly its one rule, named in
one line; a role nobody publishes is a FAIL line, not a crash."""

from __future__ import annotations

import contextlib
import json
import signal
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
import yaml

from devices import seat_amplitude_mps2, stand_in
from waiting import ChildProcess

from tbm_rig_ros import contract
from tbm_rig_ros.experiment.run import DEFAULT_GRAPH

pytestmark = pytest.mark.system

ACCEL_S = 3.0          # 60 blocks of 50 ms, from the first one's arrival
PROBE_S = 8.0          # 8 readings of the 1 s probe (the rules judge from 5)
WAIT_S = 30.0          # for the first message: discovery under the other worker's load
CHECK_TIMEOUT_S = 90.0


def hil_check(node: str, duration_s: float, env: dict[str, str], wait_s: float = WAIT_S) -> tuple[int, dict, str]:
    """`tbm-rig hil check NODE --json` to completion: (exit code, the JSON, stderr)."""
    done = subprocess.run([sys.executable, "-m", "tbm_rig_ros.cli", "hil", "check", node, "--duration",
                           str(duration_s), "--wait", str(wait_s), "--json"], capture_output=True, text=True,
                          env=env, timeout=CHECK_TIMEOUT_S)
    return done.returncode, json.loads(done.stdout) if done.stdout.strip() else {}, done.stderr


def failed(document: dict) -> list[str]:
    return [v["rule"] for v in document["verdicts"] if v["level"] == "fail"]


def lines(document: dict) -> str:
    return "\n".join(f"{v['level']:<4} {v['rule']:<17} {v['measured']}" for v in document["verdicts"])


@pytest.fixture(scope="module")
def amplitude_mps2() -> float:
    return seat_amplitude_mps2()


@contextlib.contextmanager
def wall_clock_rig(tmp_path: Path, env: dict[str, str]) -> Iterator[None]:
    """The packaged rig on the wall clock (`tbm-rig up --wall-clock`), its bag in `tmp_path`, once
    its simulator keeps pace with the wall clock; stopped on the way out."""
    data = yaml.safe_load(Path(DEFAULT_GRAPH).read_text(encoding="utf-8"))
    recorder = next(node for node in data["nodes"] if node["name"] == "recorder")
    recorder["parameters"]["output"] = str(tmp_path / "bag")
    graph = tmp_path / "rig.yaml"
    graph.write_text(yaml.safe_dump(data), encoding="utf-8")
    up = ChildProcess.python("-m", "tbm_rig_ros.cli", "up", str(graph), "--wall-clock", env=env, cwd=tmp_path)
    try:
        for topic in (contract.accel_topic("dh5980_x"), contract.temperature_topic(contract.BODY_PROBE)):
            up.wait_for_line(rf"\[recorder\].*subscribed {topic} ", timeout_s=60)   # its publisher is up
        wait_until_at_pace(int(env["ROS_DOMAIN_ID"]))
        yield
        up.proc.send_signal(signal.SIGINT)
        assert up.proc.wait(timeout=30) == 0, up.output()
    finally:
        up.stop(timeout_s=30)


AT_PACE_BLOCKS = 20
AT_PACE_LAG_NS = 200_000_000
BLOCK_NS = round(contract.SIM_STEP_S * 1e9)    # a block is sent once its last sample is taken


def wait_until_at_pace(domain_id: int, timeout_s: float = 240.0) -> None:  # a loaded CI run once needed > 120 s
    """Until the simulator has caught up with the wall clock after its slow first steps: the
    last AT_PACE_BLOCKS of dh5980_x's blocks each arrived within AT_PACE_LAG_NS of its last sample."""
    import time

    import rclpy
    from tbm_rig_msgs.msg import AccelBlock
    from waiting import wait_until

    from tbm_rig_ros.nodes.qos import DATA_QOS
    from tbm_rig_ros.nodes.runtime import stamp_to_ns
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=domain_id)
    node = rclpy.create_node("at_pace_probe", context=context)
    executor = rclpy.executors.SingleThreadedExecutor(context=context)
    executor.add_node(node)
    lags: list[int] = []
    node.create_subscription(AccelBlock, contract.accel_topic("dh5980_x"), lambda m: lags.append(
        time.time_ns() - stamp_to_ns(m.header.stamp) - BLOCK_NS), DATA_QOS)
    try:
        wait_until(lambda: len(lags) >= AT_PACE_BLOCKS and max(lags[-AT_PACE_BLOCKS:]) < AT_PACE_LAG_NS,
                   timeout_s, "the simulated rig at the wall clock's pace", lambda: executor.spin_once(timeout_sec=0.05))
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=context)


def test_the_simulated_sensors_pass(ros_env, tmp_path):
    with wall_clock_rig(tmp_path, ros_env):
        for node, duration_s in (("dh5980_x", ACCEL_S), (contract.BODY_PROBE, PROBE_S)):
            code, document, stderr = hil_check(node, duration_s, ros_env)
            assert code == 0 and failed(document) == [], lines(document) + stderr
            assert document["topic"] == (contract.accel_topic(node) if node.startswith("dh5980")
                                         else contract.temperature_topic(node))


BROKEN = [
    ("accel", "best_effort", "qos", "offers best_effort"),
    ("accel", "sim_time", "stamp_clock", "sim time or an unset clock?"),
    ("accel", "restarting_sequence", "sequence", "restart(s) or repeat(s)"),
    ("accel", "in_g", "units", "reads like g"),
    ("accel", "declared_rate", "sample_rate", "declared 25600 Hz"),
    ("accel", "bursty", "burstiness", "inter-arrival CV"),
    ("probe", "kelvin", "units", "reads like kelvin"),
]


@pytest.mark.parametrize("kind, defect, rule, says", BROKEN, ids=[b[1] for b in BROKEN])
def test_a_broken_device_fails_its_one_rule(ros_env, amplitude_mps2, kind, defect, rule, says):
    node = "dh5980_x" if kind == "accel" else contract.BODY_PROBE
    topic = contract.accel_topic(node) if kind == "accel" else contract.temperature_topic(node)
    with stand_in(kind, topic, defect, ros_env, amplitude_mps2) as device:
        device.wait_for_line(r"^ready$", timeout_s=30)
        code, document, stderr = hil_check(node, ACCEL_S if kind == "accel" else PROBE_S, ros_env)
    assert code == 1, lines(document) + stderr
    assert failed(document) == [rule], lines(document)
    verdict = next(v for v in document["verdicts"] if v["rule"] == rule)
    assert says in verdict["measured"], verdict


def test_the_good_stand_in_passes(ros_env, amplitude_mps2):
    """The stand-ins' baseline: without its defect it passes, so each defect alone fails above."""
    with stand_in("accel", contract.accel_topic("dh5980_x"), "good", ros_env, amplitude_mps2) as device:
        device.wait_for_line(r"^ready$", timeout_s=30)
        code, document, stderr = hil_check("dh5980_x", ACCEL_S, ros_env)
    assert code == 0 and failed(document) == [], lines(document) + stderr
    units = next(v for v in document["verdicts"] if v["rule"] == "units")
    assert "× the model's" in units["measured"]   # the stand-in's PLC state: the loaded comparison


def test_nothing_publishing_is_a_fail_line(ros_env):
    code, document, stderr = hil_check("dh5980_y", 1.0, ros_env, wait_s=2.0)
    assert code == 1 and "Traceback" not in stderr
    assert failed(document) == ["publishers", "messages"], lines(document)
    messages = next(v for v in document["verdicts"] if v["rule"] == "messages")
    assert messages["measured"].startswith("0 in 2"), lines(document)   # the window: the wait

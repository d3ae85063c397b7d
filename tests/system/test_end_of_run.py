"""Every message published is in the bag, however the run ends (`transport.end_of_run`).

- a soak: the rig stopped by SIGINT to `tbm-rig up` at random moments, or by its programme's
  end, while a CPU hog loads both cores (5 runs here; `scripts/soak_end_of_run.py` runs 30);
- a publisher SIGKILLed mid-run is named as not reporting, and nothing is counted missing;
- a node that reports more than the recorder took makes the recorder exit 1, naming the topic
  and the count, and the launcher says so.
"""

from __future__ import annotations

import importlib.util
import io
import os
import random
import re
import signal
import sys
import time
from pathlib import Path

import pytest
from published_counts import assert_everything_published_is_recorded
from publishers import record
from waiting import ChildProcess, wait_until

from tbm_rig_ros.bag import read_metadata
from tbm_rig_ros.experiment.run import DEFAULT_GRAPH
from tbm_rig_ros.launch import GraphSpec, Launcher, load_graph
from tbm_rig_ros.launch.graph import NodeSpec
from tbm_rig_ros.launch.run import failed_recorders

pytestmark = pytest.mark.system

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("soak_end_of_run", ROOT / "scripts" / "soak_end_of_run.py")
soak = importlib.util.module_from_spec(_spec)
sys.modules["soak_end_of_run"] = soak  # its dataclasses look their module up there
_spec.loader.exec_module(soak)

SOAK_MODES = ("sigint", "programme", "sigint", "programme", "sigint")
SOAK_SEED = 20261224


def _hog_processes() -> int:
    """Busy processes that, with this test's graph, keep every core loaded: one per core, less the
    other pytest-xdist worker's (it runs CPU-bound tests meanwhile: a third busy process would push
    its timing asserts, such as the model's step budget, past their headroom)."""
    workers = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
    return max(1, (os.cpu_count() or 2) - (workers - 1))


def test_runs_stopped_at_random_moments_under_load_record_every_published_message(ros_env, tmp_path):
    rng = random.Random(SOAK_SEED)
    domain = int(ros_env["ROS_DOMAIN_ID"])
    with soak.CpuHog(_hog_processes()) as hog:
        results = [soak.soak_once(tmp_path / f"run_{i}", domain, rng, mode) for i, mode in enumerate(SOAK_MODES)]
        assert hog.busy(), "the CPU hog stopped"
    lines = "\n".join(r.line() for r in results)
    print(lines)
    assert all(r.passed for r in results), lines
    # a programme always runs to its end; a SIGINT soon after the start under load may come before
    # the first step (then nothing is published, and nothing may be missing: still checked above)
    assert all(r.messages > 100 for r in results if r.mode == "programme"), lines
    assert sum(r.messages for r in results) > 2000, lines


def _rig(tmp_path: Path) -> GraphSpec:
    return load_graph(DEFAULT_GRAPH).with_parameters("recorder", {"output": str(tmp_path / "bag")})


def test_a_sigkilled_publisher_is_named_as_not_reporting_and_nothing_is_missing(ros_env, tmp_path):
    sink = io.StringIO()
    graph = _rig(tmp_path)
    with Launcher(graph, sink=sink) as launcher:
        launcher.start()
        wait_until(lambda: sink.getvalue().count("]: ready") >= len(graph.nodes), 90, "every node ready", _pause)
        wait_until(lambda: "[dh5980_y] " in sink.getvalue() and _recorded_some(sink), 60, "data recorded", _pause)
        os.kill(launcher.pid("dh5980_y"), signal.SIGKILL)   # a required node: the graph stops
        assert launcher.wait(timeout_s=60) == 1
        recorder_code = launcher.returncodes["recorder"]
    output = sink.getvalue()
    custom = read_metadata(tmp_path / "bag").custom_data
    killed = "/rig/sensors/dh5980_y/accel"
    assert custom[f"recorder.unreported.{killed}"] == "/dh5980_y", custom
    assert f"recorder.missing.{killed}" not in custom
    assert {k: v for k, v in custom.items() if k.startswith("recorder.missing.")} and all(
        v == "0" for k, v in custom.items() if k.startswith("recorder.missing.")), custom
    assert recorder_code == 0, output[-3000:]
    assert f"recorder: {killed}: publisher(s) that did not report their counts: /dh5980_y" in output


def _pause() -> None:
    time.sleep(0.05)  # the launcher's threads write the sink; nothing here to spin


def _recorded_some(sink: io.StringIO) -> bool:
    return "subscribed /rig/sensors/dh5980_y/accel" in sink.getvalue()


# A node of ours (`nodes.publications`) that publishes AccelBlocks on one topic from a 50 ms
# timer: the tests' stand-ins differ only in their name, topic and tick.
COUNTING_NODE = r"""
import sys
from rclpy.node import Node
from tbm_rig_msgs.msg import AccelBlock
from tbm_rig_ros.nodes.publications import Publications
from tbm_rig_ros.nodes.qos import DATA_QOS
from tbm_rig_ros.nodes.runtime import run_node

class Stand_in(Node):
    def __init__(self):
        super().__init__("{name}")
        self.publications = Publications(self)
        self.pub = self.publications.counted(self.create_publisher(AccelBlock, "{topic}", DATA_QOS))
        self.create_timer(0.05, self.tick)

    def tick(self):
{tick}
sys.exit(run_node(Stand_in))
"""


def counting_node(name: str, topic: str, tick: str) -> str:
    """The stand-in's script; `tick` is its timer's body (at one indent level, 4 spaces)."""
    body = "\n".join("        " + line for line in tick.strip("\n").splitlines())
    return COUNTING_NODE.format(name=name, topic=topic, tick=body)


# A node of ours that says it published 10 messages on /fake/t, of which it sent 7: the three
# "lost" are what the recorder must find missing (the stand-in for a lost tail).
OVERCOUNTING_NODE = counting_node("fake", "/fake/t", """
if self.pub.count < 7 and self.pub.get_subscription_count() > 0:
    self.pub.publish(AccelBlock(sequence=self.pub.count + 1))
    if self.pub.count == 7:
        print("sent 7", flush=True)
        self.pub.count = 10
""")


def test_a_message_reported_and_not_taken_fails_the_recorder_by_topic_and_count(ros_env, tmp_path):
    bag = tmp_path / "bag"
    with record(ros_env, "-o", str(bag), "/fake/t") as recorder, \
            ChildProcess.python("-c", OVERCOUNTING_NODE, env=ros_env) as node:
        node.wait_for_line(r"sent 7", timeout_s=60)
        assert node.stop() == 0, node.output()
        # while it runs the recorder answers only a node whose messages it has all; this one waited
        assert "published /fake/t: 10 messages (no answer from the recorder)" in node.output(), node.output()
        recorder.proc.send_signal(signal.SIGINT)
        assert recorder.proc.wait(timeout=30) == 1, recorder.output()
    out = recorder.output()
    assert "recorder: missing /fake/t: 3 of 10 messages /fake published are not in the bag" in out, out
    custom = read_metadata(bag).custom_data
    assert (custom["recorder.published./fake/t"], custom["recorder.missing./fake/t"],
            custom["recorder.written./fake/t"]) == ("10", "3", "7")


def test_the_launcher_names_a_recorder_whose_bag_is_not_complete(ros_env, tmp_path):
    script = tmp_path / "overcounting.py"
    script.write_text(OVERCOUNTING_NODE, encoding="utf-8")
    graph = GraphSpec(name="overcount", nodes=(
        NodeSpec(name="fake", executable=(sys.executable, str(script))),
        NodeSpec(name="recorder", module="tbm_rig_ros.nodes.recorder",
                 parameters={"output": str(tmp_path / "bag"), "topics": ["/fake/t"]})))
    sink = io.StringIO()
    with Launcher(graph, sink=sink) as launcher:
        launcher.start()
        wait_until(lambda: "sent 7" in sink.getvalue(), 60, "the fake node's 7 messages", _pause)
        launcher.shutdown()
        assert failed_recorders(launcher) == [
            "recorder 'recorder' exited with code 1: its bag is not complete (its last lines name what is missing)"]
    assert "missing /fake/t: 3 of 10" in sink.getvalue()


# A node of ours whose topic waits for two reader nodes, of which only the recorder comes: its
# messages stay held, and the run is stopped before the gate opens.
GATED_NODE = counting_node("gated", "/gated/t", """
if len(self.pub.held) < 5:
    self.pub.publish(AccelBlock())
    if len(self.pub.held) == 5:
        print("held 5", flush=True)
""")


def test_a_run_stopped_before_the_readers_matched_drops_the_held_messages_unpublished(ros_env, tmp_path):
    bag = tmp_path / "bag"
    with record(ros_env, "-o", str(bag), "/gated/t") as recorder, \
            ChildProcess.python("-c", GATED_NODE, "--ros-args", "-p", "await_subscribers:=['/gated/t=2:/recorder']",
                                env=ros_env) as node:
        node.wait_for_line(r"held 5", timeout_s=60)
        recorder.wait_for_line(r"subscribed /gated/t", timeout_s=60)
        node.proc.send_signal(signal.SIGINT)
        recorder.proc.send_signal(signal.SIGINT)
        assert node.proc.wait(timeout=30) == 0 and recorder.proc.wait(timeout=30) == 0, \
            node.output() + recorder.output()
    assert "/gated/t: 5 messages held for readers that never matched (awaiting 2 readers, /recorder among them) " \
        "are dropped" in node.output()
    assert "published /gated/t: 0 messages" in node.output(), node.output()
    custom = read_metadata(bag).custom_data
    assert (custom["recorder.published./gated/t"], custom["recorder.missing./gated/t"]) == ("0", "0"), custom


# A node of ours with no start gate (no recorder in its graph) that publishes before any recorder
# runs: 5 messages, then 5 more once a reader has matched.
EARLY_NODE = counting_node("early", "/early/t", """
if self.pub.count < 5 or (self.pub.count < 10 and self.pub.get_subscription_count() > 0):
    self.pub.publish(AccelBlock(sequence=self.pub.count + 1))
    print(f"sent {self.pub.count}", flush=True)
""")


def test_messages_published_before_the_recorder_came_are_counted_apart_from_missing(ros_env, tmp_path):
    bag = tmp_path / "bag"
    with ChildProcess.python("-c", EARLY_NODE, env=ros_env) as node:
        node.wait_for_line(r"^sent 5$", timeout_s=60)
        with record(ros_env, "-o", str(bag), "/early/t") as recorder:
            node.wait_for_line(r"^sent 10$", timeout_s=60)
            assert node.stop() == 0, node.output()
            recorder.proc.send_signal(signal.SIGINT)
            assert recorder.proc.wait(timeout=30) == 0, recorder.output()
    assert "recorder: /early/t: published before recording: 5 (/early)" in recorder.output(), recorder.output()
    custom = read_metadata(bag).custom_data
    assert (custom["recorder.published./early/t"], custom["recorder.before_recording./early/t"],
            custom["recorder.missing./early/t"], custom["recorder.written./early/t"]) == ("10", "5", "0", "5"), custom


def test_sigterm_to_an_experiment_stops_its_graph_and_keeps_every_message(ros_env, tmp_path):
    out = tmp_path / "exp"
    with ChildProcess.python("-m", "tbm_rig_ros.cli", "experiment", "--out", str(out), env=ros_env) as child:
        child.wait_for_line(r"\[experiment\] rig time", timeout_s=120)
        child.proc.send_signal(signal.SIGTERM)
        assert child.proc.wait(timeout=60) == 130, child.output()
    output = child.output()
    # the rig's nodes in one process (`launch.groups`), the recorder in its own
    pids = [int(p) for p in re.findall(r"\[launcher\] (?:node|group) '\w+' started \(pid (\d+)\)", output)]
    assert len(pids) == 2 and not [p for p in pids if _alive(p)], output[-3000:]
    assert output.count("]: ready") == 6, output[-3000:]
    assert "tbm-rig: interrupted" in output
    logged = assert_everything_published_is_recorded(out / "bag", output)
    assert len(logged) == 7, logged


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True

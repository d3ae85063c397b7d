"""System test: a rig in one process (`launch.groups`, `nodes.group`) against every node in its own.

- The same short programme through `tbm-rig experiment`'s graph grouped and with separate
  processes records the same payloads, decoded field by field by rosbags, up to the programme's
  end (what follows is the conductor's wall-clock stop: `test_lead_equivalence`), and in both
  every message published is in the bag (0 lost, 0 missing).
- A node of a group that raises, in a callback or while it is made, stops its group with a line
  naming it; the other nodes of the group still end in order (their counts are logged and taken).
- A SIGKILLed group: the recorder names each of its nodes as not reporting, nothing is missing.
"""

from __future__ import annotations

import dataclasses
import io
import os
import signal
import time
from pathlib import Path

import pytest
from bag_payloads import assert_same_payloads_to_the_programme_end, short_cut
from published_counts import assert_everything_published_is_recorded
from waiting import isolated_ros_env, wait_until

from tbm_rig_ros.analysis import load_run
from tbm_rig_ros.bag import read_metadata
from tbm_rig_ros.experiment.run import DEFAULT_GRAPH, run_experiment
from tbm_rig_ros.launch import GraphSpec, Launcher, NodeSpec, load_graph
from tbm_rig_ros.launch.groups import ROOT_GROUP, rig_groups

pytestmark = pytest.mark.system

PROGRAM = short_cut("groups-equivalence")


@pytest.fixture(scope="module")
def bags(tmp_path_factory):
    """(grouped bag, its graph output), (separate bag, its graph output)."""
    out = tmp_path_factory.mktemp("groups")
    runs = []
    for layout, grouped in (("grouped", True), ("separate", False)):
        log_path = out / f"{layout}.log"
        with isolated_ros_env(), log_path.open("w") as log:
            result = run_experiment(out / layout, PROGRAM, sink=log, timeout_s=120.0, grouped=grouped)
        runs.append((result.bag_path, log_path.read_text()))
    return runs


def test_the_grouped_run_started_one_process_for_the_rig_and_the_separate_one_six(bags):
    (_, grouped), (_, separate) = bags
    assert grouped.count("[launcher] group 'rig' started") == 1 and grouped.count("' started (pid") == 2
    assert separate.count("[launcher] group ") == 0 and separate.count("' started (pid") == 6
    for output in (grouped, separate):     # each node's own lines under its own prefix
        for label in ("bearing_sim", "plc", "dh5980_x", "dh5980_y", "thermo_body", "recorder"):
            assert f"[{label}] [INFO]" in output and f"[{label}]: ready" in output, label


def test_both_layouts_record_every_message_published(bags):
    for bag, output in bags:
        logged = assert_everything_published_is_recorded(bag, output)
        assert len(logged) == 7, logged
        for topic, stats in load_run(bag).stats.items():
            assert stats.count > 0 and stats.sequence_gaps == 0 and stats.first_sequence == 1, (bag, topic)
        custom = read_metadata(bag).custom_data
        missing = {k: v for k, v in custom.items() if k.startswith("recorder.missing.")}
        assert missing and set(missing.values()) == {"0"}, custom


def test_grouped_and_separate_record_the_same_payloads_up_to_the_programme_end(bags):
    (grouped_bag, _), (separate_bag, _) = bags
    assert_same_payloads_to_the_programme_end(grouped_bag, separate_bag)


RAISER = '''
from rclpy.node import Node


class Raiser(Node):
    def __init__(self, cli_args=None):
        super().__init__("raiser", cli_args=cli_args)
        if {at_start}:
            raise ValueError("planted at start")
        self.create_timer(1.5, self._tick)

    def _tick(self):
        raise RuntimeError("planted in a callback")


NODE_CLASS = Raiser
'''


def raising_rig(tmp_path: Path, at_start: bool) -> GraphSpec:
    """The rig grouped, the recorder apart, and in the rig's group a node that raises."""
    (tmp_path / "raiser.py").write_text(RAISER.format(at_start=at_start), encoding="utf-8")
    graph = load_graph(DEFAULT_GRAPH).with_parameters("recorder", {"output": str(tmp_path / "bag")})
    raiser = NodeSpec("raiser", module="raiser", group=ROOT_GROUP)
    return rig_groups(dataclasses.replace(graph, nodes=(*graph.nodes, raiser),
                                          env={"PYTHONPATH": str(tmp_path)}))


def _pause() -> None:
    time.sleep(0.05)  # the launcher's threads write the sink; nothing here to spin


def test_a_node_that_raises_in_a_callback_stops_its_group_naming_it(ros_env, tmp_path):
    sink = io.StringIO()
    graph = raising_rig(tmp_path, at_start=False)
    with Launcher(graph, sink=sink) as launcher:
        launcher.start()
        assert launcher.wait(timeout_s=90) == 1
        codes = launcher.returncodes
    output = sink.getvalue()
    assert ("[rig] group 'rig': node 'raiser' raised RuntimeError: planted in a callback; "
            "stopping the group") in output, output[-3000:]
    assert launcher.failure == "required group 'rig' died (exit code 1; failed: 'raiser' 1)"
    assert codes["raiser"] == 1 and codes["plc"] == 0 and codes["recorder"] == 0, codes
    # the group's other nodes ended in order: their counts logged and taken by the recorder
    assert "[plc] [INFO]" in output and "published /rig/plc/state" in output
    assert_everything_published_is_recorded(tmp_path / "bag", output)


def test_a_node_that_fails_to_start_stops_its_group_naming_it(ros_env, tmp_path):
    sink = io.StringIO()
    with Launcher(raising_rig(tmp_path, at_start=True), sink=sink) as launcher:
        launcher.start()
        assert launcher.wait(timeout_s=90) == 1
    output = sink.getvalue()
    assert ("[rig] group 'rig': node 'raiser' failed to start: ValueError: planted at start; "
            "stopping the group") in output, output[-3000:]
    assert launcher.returncodes["raiser"] == 1


def test_a_sigkilled_group_is_named_node_by_node_as_not_reporting_and_nothing_is_missing(ros_env, tmp_path):
    sink = io.StringIO()
    graph = rig_groups(load_graph(DEFAULT_GRAPH).with_parameters("recorder", {"output": str(tmp_path / "bag")}))
    with Launcher(graph, sink=sink) as launcher:
        launcher.start()
        wait_until(lambda: sink.getvalue().count("]: ready") >= len(graph.nodes), 90, "every node ready", _pause)
        wait_until(lambda: "subscribed /rig/sensors/dh5980_y/accel" in sink.getvalue(), 60, "data recorded", _pause)
        os.kill(launcher.pid("plc"), signal.SIGKILL)
        assert launcher.wait(timeout_s=60) == 1
        recorder_code = launcher.returncodes["recorder"]
    output = sink.getvalue()
    custom = read_metadata(tmp_path / "bag").custom_data
    unreported = {k[len("recorder.unreported."):]: v for k, v in custom.items() if k.startswith("recorder.unreported.")}
    assert unreported["/rig/plc/state"] == "/plc" and unreported["/rig/bearing/state"] == "/bearing_sim", custom
    assert unreported["/rig/sensors/dh5980_y/accel"] == "/dh5980_y", custom
    assert all(v == "0" for k, v in custom.items() if k.startswith("recorder.missing.")), custom
    assert recorder_code == 0, output[-3000:]

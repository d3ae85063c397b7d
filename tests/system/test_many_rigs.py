"""Two rigs in one graph (`many_rigs`, `tbm-rig up --rigs 2`): each in its namespace with its own
PLC, simulator and sensors, started through its own namespaced service, recorded by one
recorder without loss, and read back per rig by the analyser."""

from __future__ import annotations

import dataclasses
import io
import time
from pathlib import Path

import numpy as np
import pytest

from conftest import unique_domain_id
from published_counts import assert_everything_published_is_recorded

from tbm_rig_ros import contract
from tbm_rig_ros.analysis import load_run
from tbm_rig_ros.analysis.recorded import bag_rig_namespaces
from tbm_rig_ros.bag import BagReader
from tbm_rig_ros.experiment.fleet import Fleet
from tbm_rig_ros.experiment.run import DEFAULT_GRAPH
from tbm_rig_ros.launch.groups import rig_groups
from tbm_rig_ros.launch import Launcher, load_graph, many_rigs
from tbm_rig_ros.launch.rigs import rig_namespaces
from tbm_rig_ros.plc import Mode

pytestmark = pytest.mark.system

RIGS = 2
THRUST_N, SPEED_RPM = 3000.0, 20.0
RUN_S = 4.0          # wall time recorded at the operating point
TAIL_S = {contract.temperature_topic(contract.BODY_PROBE): 2.5}  # 1 Hz; every other topic: 20–50 Hz
TAIL_DEFAULT_S = 1.0


def fleet_graph(tmp_path: Path, domain: int, layout: str):
    graph = many_rigs(load_graph(DEFAULT_GRAPH), RIGS)
    graph = rig_groups(graph) if layout == "grouped" else graph   # `up --rigs N`'s default, or --separate-processes
    for ns in rig_namespaces(RIGS):
        graph = graph.with_parameters(f"{ns[1:]}/plc", {
            "thrust_setpoint_n": THRUST_N, "speed_setpoint_rpm": SPEED_RPM,
            "thrust_ramp_n_per_s": 8000.0, "speed_ramp_rpm_per_s": 80.0})
    graph = graph.with_parameters("recorder", {"output": str(tmp_path / "fleet")})
    return dataclasses.replace(graph, domain_id=domain,
                               env={"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"})


def none_exited(launcher: Launcher) -> None:
    exited = {name: code for name, code in launcher.poll().items() if code is not None}
    assert not exited, f"nodes exited: {exited}"


def at_operating_point(states) -> bool:
    return all(s.mode == Mode.RUNNING and s.thrust_n >= THRUST_N - 1 for s in states.values())


def run_fleet(tmp_path: Path, layout: str) -> tuple[Path, int, str]:
    """Run both rigs at the operating point for RUN_S; stop the publishers, then the recorder.
    The bag, the wall time (ns) the publishers were stopped, the launcher's output."""
    domain = unique_domain_id()
    graph = fleet_graph(tmp_path, domain, layout)
    sink = io.StringIO()
    with Launcher(graph, sink=sink) as launcher:
        launcher.start()
        with Fleet(rig_namespaces(RIGS), domain, alive=lambda: none_exited(launcher)) as fleet:
            fleet.start_all(timeout_s=90)
            fleet.wait_for(at_operating_point, 60, "both rigs at 3 kN and 20 rpm")
            until = time.monotonic() + RUN_S
            fleet.wait_for(lambda _: time.monotonic() >= until, RUN_S + 5, f"{RUN_S} s at the operating point")
        stopped_ns = time.time_ns()
        for label in graph.node_names:
            if label != "recorder":
                launcher.stop(label)
        assert launcher.stop("recorder") == 0, sink.getvalue()[-3000:]
    return tmp_path / "fleet", stopped_ns, sink.getvalue()


@pytest.fixture(scope="module", params=["grouped", "separate"])
def fleet_bag(tmp_path_factory, request) -> tuple[Path, int, str]:
    return run_fleet(tmp_path_factory.mktemp(f"many_rigs_{request.param}"), request.param)


def test_every_rig_topic_is_recorded_in_its_namespace(fleet_bag) -> None:
    bag, _, output = fleet_bag
    rig_topics = (contract.PLC_STATE, contract.BEARING_STATE, contract.VIBRATION,
                  contract.accel_topic("dh5980_x"), contract.accel_topic("dh5980_y"),
                  contract.temperature_topic(contract.BODY_PROBE))
    with BagReader(bag) as reader:
        topics = set(reader.topics)
        custom = dict(reader.metadata.custom_data)
    assert topics == {f"/cutter_0{i}{t}" for i in (1, 2) for t in rig_topics}, output[-2000:]
    assert bag_rig_namespaces(bag) == ("/cutter_01", "/cutter_02")
    lost = {k: v for k, v in custom.items() if k.startswith("recorder.lost.")}
    assert len(lost) == 12 and set(lost.values()) == {"0"}, lost


def test_each_rig_ran_its_own_programme_without_gaps_or_a_lost_tail(fleet_bag) -> None:
    bag, stopped_ns, _ = fleet_bag
    for ns in ("/cutter_01", "/cutter_02"):
        run = load_run(bag, ns)
        for topic, stats in run.stats.items():
            assert stats.count > 0 and stats.sequence_gaps == 0, (topic, stats)
        assert run.plc is not None and np.max(run.plc.values["thrust_n"]) >= THRUST_N - 1, ns
        assert np.max(run.plc.values["speed_rpm"]) == pytest.approx(SPEED_RPM), ns
        last = {topic: _last_stamp(bag, topic) for topic in run.stats}
        for topic, stamp_ns in last.items():
            allowed = TAIL_S.get(topic.removeprefix(ns), TAIL_DEFAULT_S)
            assert (stopped_ns - stamp_ns) / 1e9 < allowed, (topic, (stopped_ns - stamp_ns) / 1e9)


def test_every_message_published_is_in_the_bag(fleet_bag) -> None:
    bag, _, output = fleet_bag
    logged = assert_everything_published_is_recorded(bag, output)
    # every rig topic of both rigs, and nothing else, counted by its publisher
    assert len(logged) == 12 and all(t.startswith(("/cutter_01/", "/cutter_02/")) for t in logged), logged


def test_the_rigs_are_not_copies_of_one_another(fleet_bag) -> None:
    bag, _, _ = fleet_bag
    first, second = (load_run(bag, ns).accel for ns in ("/cutter_01", "/cutter_02"))
    for sensor in ("dh5980_x", "dh5980_y"):
        a = first[f"/cutter_01{contract.accel_topic(sensor)}"]
        b = second[f"/cutter_02{contract.accel_topic(sensor)}"]
        assert a.sensor_id != b.sensor_id
        n = min(a.samples_mps2.size, b.samples_mps2.size)
        assert n > 20_000 and not np.allclose(a.samples_mps2[-n:], b.samples_mps2[-n:])


def _last_stamp(bag: Path, topic: str) -> int:
    """Header stamp (wall-clock ns on this graph) of the topic's last message in the bag."""
    from tbm_rig_ros.bag import CdrLayout
    with BagReader(bag) as reader:
        layout = CdrLayout.of_type(reader.topics[topic].type, reader.schema(topic))
        data = None
        for raw in reader.messages([topic]):
            data = raw.data
    assert data is not None, topic
    reading = layout.read(data)
    assert reading is not None, topic
    return reading.value("header.stamp.sec") * 1_000_000_000 + reading.value("header.stamp.nanosec")

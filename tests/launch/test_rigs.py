"""N rigs in one graph (`launch.rigs.many_rigs`, `tbm-rig up --rigs N`): each rig in its ROS
namespace, one recorder for all, on the wall clock."""
from __future__ import annotations

import pytest

from tbm_rig_ros import cli, contract
from tbm_rig_ros.experiment.run import DEFAULT_GRAPH
from tbm_rig_ros.launch import GraphError, GraphSpec, load_graph, many_rigs, node_command
from tbm_rig_ros.launch.rigs import rig_namespaces

RIG_NODES = ("bearing_sim", "plc", "dh5980_x", "dh5980_y", "thermo_body")


@pytest.fixture
def rig() -> GraphSpec:
    return load_graph(DEFAULT_GRAPH)


def test_every_rig_node_is_repeated_in_its_namespace_under_its_own_name(rig) -> None:
    graph = many_rigs(rig, 3)

    assert graph.node_names == (*(f"cutter_0{i}/{n}" for i in (1, 2, 3) for n in RIG_NODES), "recorder")
    plc = graph.node("cutter_02/plc")
    assert (plc.name, plc.namespace) == ("plc", "/cutter_02")
    argv = node_command(plc)
    assert argv[argv.index("__node:=plc") - 1:argv.index("__ns:=/cutter_02") + 1] == \
        ["-r", "__node:=plc", "-r", "__ns:=/cutter_02"]
    assert graph.node("recorder").namespace is None


def test_namespaces_have_two_digits_and_more_beyond_99() -> None:
    assert rig_namespaces(2) == ("/cutter_01", "/cutter_02")
    assert rig_namespaces(100)[0] == "/cutter_001" and rig_namespaces(100)[-1] == "/cutter_100"


@pytest.mark.parametrize("n", [0, -1, 1000, 2.0, True, "3"])
def test_a_rig_count_out_of_range_is_refused_naming_it(rig, n) -> None:
    with pytest.raises(GraphError, match=rf"rigs={n!r} refused: allowed an integer in 1–999"):
        many_rigs(rig, n)


def test_the_recorder_records_every_rigs_topics_and_no_clock(rig) -> None:
    topics = many_rigs(rig, 2).node("recorder").parameters["topics"]

    listed = [t for t in rig.node("recorder").parameters["topics"] if t != contract.CLOCK]
    assert topics == [f"/cutter_0{i}{t}" for i in (1, 2) for t in listed]


def test_the_graph_runs_on_the_wall_clock(rig) -> None:
    graph = many_rigs(rig, 2)

    assert graph.parameters["use_sim_time"] is False
    for i in (1, 2):
        sim = graph.node(f"cutter_0{i}/bearing_sim").parameters
        assert (sim["publish_clock"], sim["lockstep_plc"], sim["real_time_factor"]) == (False, False, 1.0)
        assert sim["use_sim_time"] is False


def test_each_rig_has_its_own_seeds_and_sensor_serials(rig) -> None:
    graph = many_rigs(rig, 2)

    assert [graph.node(f"cutter_0{i}/bearing_sim").parameters["seed"] for i in (1, 2)] == [0, 1]
    assert [graph.node(f"cutter_0{i}/thermo_body").parameters["seed"] for i in (1, 2)] == [0, 1]
    assert [graph.node(f"cutter_0{i}/dh5980_x").parameters["serial"] for i in (1, 2)] == \
        ["DH5980-X-0417-01", "DH5980-X-0417-02"]


def test_the_contract_places_each_rigs_topics_in_its_namespace(rig) -> None:
    graph = many_rigs(rig, 2)

    published = contract.published(graph.node("cutter_02/dh5980_y"), sim_time=False)
    assert published == [("/cutter_02/rig/sensors/dh5980_y/accel", "tbm_rig_msgs/msg/AccelBlock")]
    readers = contract.readers(graph.nodes, "/cutter_01/rig/bearing/vibration")
    assert [n.label for n in readers] == ["cutter_01/dh5980_x", "cutter_01/dh5980_y"]


def test_a_graph_without_rig_nodes_is_refused(rig) -> None:
    with pytest.raises(GraphError, match=r"graph 'rig' has no rig node to repeat .*nodes: 'recorder'"):
        many_rigs(rig.only("recorder"), 2)


def test_a_name_may_repeat_in_another_namespace_only(rig) -> None:
    plc = rig.node("plc")
    import dataclasses
    with pytest.raises(GraphError, match=r"duplicate node 'cutter_01/plc'"):
        dataclasses.replace(rig, nodes=(dataclasses.replace(plc, namespace="/cutter_01"),) * 2)


# -- tbm-rig up --rigs ---------------------------------------------------------------------------

def test_up_rigs_starts_n_rigs_and_says_so(started, capsys) -> None:
    assert cli.main(["up", "--rigs", "2"]) == 0

    [graph] = started
    assert len(graph.nodes) == 11
    assert capsys.readouterr().out.startswith("[up] 2 rigs in /cutter_01 … /cutter_02; wall clock")


def test_up_rigs_with_only_starts_one_rigs_part_on_this_host(started) -> None:
    assert cli.main(["up", "--rigs", "3", "--only", "cutter_03/plc,cutter_03/bearing_sim"]) == 0

    [graph] = started
    assert graph.node_names == ("cutter_03/bearing_sim", "cutter_03/plc")
    assert graph.parameters["use_sim_time"] is False


@pytest.mark.parametrize("argv", [["--rigs", "0"], ["--rigs", "1000"]])
def test_up_refuses_a_rig_count_out_of_range(started, capsys, argv) -> None:
    assert cli.main(["up", *argv]) == 2

    assert started == []
    assert f"rigs={int(argv[1])} refused: allowed an integer in 1–999" in capsys.readouterr().err


def test_the_bridge_serves_every_rigs_topics_by_default() -> None:
    from tbm_rig_ros.nodes.bridge import RIG_TOPICS
    from tbm_rig_ros.transport.bridge import TopicFilter
    served = TopicFilter.of([""], RIG_TOPICS)

    for topic in ("/rig/plc/state", "/cutter_07/rig/plc/state", "/cutter_123/rig/sensors/dh5980_x/accel",
                  "/cutter_01/rig/sensors/thermo_body/temperature", "/clock", "/diagnostics"):
        assert served.selected(topic), topic
    for topic in ("/cutter_01/clock", "/a/b/rig/plc/state", "/rosout"):
        assert not served.selected(topic), topic

"""`tbm-rig up --only`: this host's part of the graph (`launch.split`), the rest on other hosts."""
from __future__ import annotations

import dataclasses

import pytest

from tbm_rig_ros import cli, contract
from tbm_rig_ros.experiment.run import DEFAULT_GRAPH
from tbm_rig_ros.launch.gates import GATE_PARAMETER
from tbm_rig_ros.launch import GraphError, GraphSpec, load_graph, split_graph, wall_clock
from tbm_rig_ros.launch.__main__ import main as launch_main
from tbm_rig_ros.launch.split import start_gate

HOST_A = ["plc", "bearing_sim"]
HOST_B = ["dh5980_x", "dh5980_y", "thermo_body", "recorder"]
SUBNET = {"ROS_DOMAIN_ID": "42", "ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"}


@pytest.fixture
def rig() -> GraphSpec:
    return load_graph(DEFAULT_GRAPH)


# -- GraphSpec.only -----------------------------------------------------------------------------

def test_only_keeps_the_named_nodes_in_the_graphs_order(rig: GraphSpec) -> None:
    assert rig.only(["plc", "bearing_sim"]).node_names == ("bearing_sim", "plc")
    assert rig.only("recorder").node_names == ("recorder",)


def test_only_is_the_complement_of_without(rig: GraphSpec) -> None:
    assert rig.only(HOST_B) == rig.without(HOST_A)


def test_only_names_every_unknown_node_and_the_graphs_nodes(rig: GraphSpec) -> None:
    with pytest.raises(GraphError, match=r"no nodes 'dh5980_z', 'plc2'; nodes: 'bearing_sim', 'plc', "
                                         r"'dh5980_x', 'dh5980_y', 'thermo_body', 'recorder'"):
        rig.only(["plc", "plc2", "dh5980_z"])


def test_only_refuses_to_keep_nothing(rig: GraphSpec) -> None:
    with pytest.raises(GraphError, match="no node named to keep; nodes: 'bearing_sim'"):
        rig.only([])


# -- split_graph --------------------------------------------------------------------------------

def test_a_split_keeps_sim_time(rig: GraphSpec) -> None:
    for names in (HOST_A, HOST_B):
        here = split_graph(rig, names, SUBNET).graph
        assert here.parameters == rig.parameters and here.parameters["use_sim_time"] is True
        assert {n.name: _without_gate(n.parameters) for n in here.nodes if n.module != contract.BEARING_SIM} == \
            {n.name: n.parameters | (_RIG_CLOCK if n.module == contract.RECORDER else {})
             for n in rig.only(names).nodes if n.module != contract.BEARING_SIM}


_RIG_CLOCK = {"use_sim_time": False, "rig_clock": True}   # a sim-time recorder reads /clock itself


def _without_gate(parameters):
    return {k: v for k, v in parameters.items() if k != GATE_PARAMETER}


def test_each_publisher_of_a_split_waits_for_its_readers_in_the_whole_graph(rig: GraphSpec) -> None:
    here = {n.name: n.parameters.get(GATE_PARAMETER) for n in split_graph(rig, HOST_B, SUBNET).graph.nodes}
    there = {n.name: n.parameters.get(GATE_PARAMETER) for n in split_graph(rig, HOST_A, SUBNET).graph.nodes}
    # counted by hand from rig.yaml: the PLC's state is read by the simulator and the recorder,
    # each accelerometer only by the recorder, the probe by the PLC and the recorder, /clock by
    # every node on sim time (the PLC, both accelerometers, the probe) and the recorder
    gates = {**here, **there}
    assert gates["plc"] == ["/rig/plc/state=2:/recorder"]
    assert gates["dh5980_x"] == ["/rig/sensors/dh5980_x/accel=1:/recorder"]
    assert gates["thermo_body"] == ["/rig/sensors/thermo_body/temperature=2:/recorder"]
    assert gates["bearing_sim"] == ["/clock=5:/recorder", "/rig/bearing/state=2:/recorder",
                                    "/rig/bearing/vibration=3:/recorder"]
    assert gates["recorder"] is None


def test_the_simulator_waits_for_every_reader_of_the_whole_graph(rig: GraphSpec) -> None:
    sim = split_graph(rig, HOST_A, SUBNET).graph.node("bearing_sim").parameters

    # two accelerometers and the recorder read the vibration; the probe and the recorder the state
    assert (sim["min_vibration_subscribers"], sim["min_state_subscribers"]) == (3, 2)
    assert start_gate(rig) == {"min_vibration_subscribers": 3, "min_state_subscribers": 2}


def test_a_gate_the_graph_sets_is_kept(rig: GraphSpec) -> None:
    graph = rig.with_parameters("bearing_sim", {"min_vibration_subscribers": 1})

    sim = split_graph(graph, HOST_A, SUBNET).graph.node("bearing_sim").parameters

    assert (sim["min_vibration_subscribers"], sim["min_state_subscribers"]) == (1, 2)


def test_a_recorder_of_every_topic_counts_as_a_reader(rig: GraphSpec) -> None:
    recorder = dataclasses.replace(rig.node("recorder"), parameters={"all_topics": True})
    graph = dataclasses.replace(rig, nodes=(*rig.without("recorder").nodes, recorder))

    assert start_gate(graph) == {"min_vibration_subscribers": 3, "min_state_subscribers": 2}
    assert start_gate(rig.without("recorder")) == {"min_vibration_subscribers": 2, "min_state_subscribers": 1}


def test_on_the_wall_clock_the_simulator_is_not_gated(rig: GraphSpec) -> None:
    # its wall-clock stamps count from its start: a gate would put them behind the wall clock
    sim = split_graph(wall_clock(rig), HOST_A, SUBNET).graph.node("bearing_sim").parameters

    assert "min_vibration_subscribers" not in sim and sim["publish_clock"] is False


def test_describe_says_what_runs_where_and_on_which_clock(rig: GraphSpec) -> None:
    lines = split_graph(rig, HOST_A, SUBNET).describe()

    assert lines == [
        "split graph: bearing_sim, plc here; dh5980_x, dh5980_y, thermo_body, recorder on other hosts "
        "(`tbm-rig up --only ...` there)",
        "  ROS domain 42 (the same on every host); discovery range SUBNET",
        "  sim time: rig time is bearing_sim's /clock, published here",
        "  bearing_sim steps once its readers have matched, wherever they run: 3 of "
        "/rig/bearing/vibration, 2 of /rig/bearing/state",
    ]
    other = split_graph(rig, HOST_B, SUBNET).describe()
    assert "  sim time: rig time is bearing_sim's /clock from another host, over DDS" in other


def test_describe_on_the_wall_clock_asks_for_synchronised_clocks(rig: GraphSpec) -> None:
    lines = split_graph(wall_clock(rig), HOST_B, {}).describe()

    assert "  ROS domain 0 (the same on every host); discovery range SUBNET" in lines
    assert any("wall clock on every node" in line and "NTP/PTP" in line for line in lines)


@pytest.mark.parametrize("reach", ["LOCALHOST", "OFF"])
def test_a_discovery_range_that_cannot_reach_another_host_is_warned_about(rig: GraphSpec, reach: str) -> None:
    lines = split_graph(rig, HOST_B, {"ROS_AUTOMATIC_DISCOVERY_RANGE": reach}).describe()

    assert any(line.startswith(f"  warning: ROS_AUTOMATIC_DISCOVERY_RANGE={reach} ") for line in lines)


def test_static_peers_reach_other_hosts_from_localhost(rig: GraphSpec) -> None:
    env = {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST", "ROS_STATIC_PEERS": "10.0.0.2;rig-b"}

    lines = split_graph(rig, HOST_B, env).describe()

    assert not any("warning" in line for line in lines)
    assert "  ROS domain 0 (the same on every host); discovery range LOCALHOST, static peers 10.0.0.2;rig-b" \
        in lines


def test_a_graphs_domain_id_is_the_one_described(rig: GraphSpec) -> None:
    graph = GraphSpec(rig.name, rig.nodes, rig.parameters, rig.env, domain_id=7)

    assert "  ROS domain 7 (the same on every host); discovery range SUBNET" in \
        split_graph(graph, HOST_A, SUBNET).describe()


# -- tbm-rig up --only ---------------------------------------------------------------------------

@pytest.mark.parametrize("argv", [["--only", "plc,bearing_sim"], ["--only", "plc", "--only", "bearing_sim"],
                                  ["--only", " plc , bearing_sim "]])
def test_up_only_starts_the_named_nodes_in_sim_time(started, capsys, argv: list[str]) -> None:
    assert cli.main(["up", *argv]) == 0

    [graph] = started
    assert graph.node_names == ("bearing_sim", "plc") and graph.parameters["use_sim_time"] is True
    assert capsys.readouterr().out.startswith("[up] split graph: bearing_sim, plc here; dh5980_x")


def test_up_only_with_wall_clock_runs_the_part_on_the_wall_clock(started) -> None:
    assert cli.main(["up", "--only", "dh5980_y,recorder", "--wall-clock"]) == 0

    [graph] = started
    assert graph.node_names == ("dh5980_y", "recorder") and graph.parameters["use_sim_time"] is False
    assert "/clock" not in graph.node("recorder").parameters["topics"]


@pytest.mark.parametrize(("argv", "message"), [
    (["--only", "plc,dh5980_z"], "tbm-rig up: graph 'rig' has no node 'dh5980_z'; nodes: 'bearing_sim', "
                                 "'plc', 'dh5980_x', 'dh5980_y', 'thermo_body', 'recorder'"),
    (["--only", "plc", "--without", "recorder"], "tbm-rig up: --only and --without exclude each other"),
    (["--only", "plc,,recorder"], "tbm-rig up: --only 'plc,,recorder': empty node name; give NODE[,NODE...]"),
    (["--only", ""], "tbm-rig up: --only '': empty node name"),
])
def test_up_only_refuses_with_exit_code_2(started, capsys, argv: list[str], message: str) -> None:
    assert cli.main(["up", *argv]) == 2

    assert started == []
    assert capsys.readouterr().err.startswith(message)


# -- python -m tbm_rig_ros.launch --only ---------------------------------------------------------

def test_the_launch_module_takes_only_too(monkeypatch) -> None:
    graphs: list[GraphSpec] = []
    monkeypatch.setattr("tbm_rig_ros.launch.__main__.run_graph", lambda graph: graphs.append(graph) or 0)

    assert launch_main([str(DEFAULT_GRAPH), "--only", "recorder", "--only", "plc"]) == 0

    assert [g.node_names for g in graphs] == [("plc", "recorder")]


def test_the_launch_module_refuses_only_with_without(capsys) -> None:
    with pytest.raises(SystemExit) as exit_info:
        launch_main([str(DEFAULT_GRAPH), "--only", "plc", "--without", "recorder"])

    assert exit_info.value.code == 2
    assert "--only and --without exclude each other" in capsys.readouterr().err

"""Hardware in the loop as a pure transformation of the graph; `tbm-rig up` printing it."""
from __future__ import annotations

from typing import Any

import pytest

from tbm_rig_ros import cli, contract
from tbm_rig_ros.experiment.run import DEFAULT_GRAPH, with_model_record
from tbm_rig_ros.launch import (
    GraphError,
    GraphSpec,
    NodeSpec,
    hardware_in_the_loop,
    load_graph,
    node_command,
    wall_clock,
)
from tbm_rig_ros.launch.hil import CONTRACT_REFERENCE

WALL_CLOCK_SIM = {"publish_clock": False, "lockstep_plc": False, "real_time_factor": 1.0}


@pytest.fixture
def rig() -> GraphSpec:
    return load_graph(DEFAULT_GRAPH)


def parameters_seen(graph: GraphSpec, name: str) -> dict[str, str]:
    """`-p name:=value` pairs of a node's argv; the last one wins, as in rcl."""
    argv = node_command(graph.node(name), graph.parameters)
    pairs = [argv[i + 1].split(":=", 1) for i, arg in enumerate(argv) if arg == "-p"]
    return dict(pairs)


def test_the_packaged_rig_runs_in_sim_time(rig: GraphSpec) -> None:
    assert rig.parameters["use_sim_time"] is True
    assert parameters_seen(rig, "plc")["use_sim_time"] == "true"


def test_wall_clock_turns_sim_time_off_on_every_node(rig: GraphSpec) -> None:
    graph = wall_clock(rig)

    assert {name: parameters_seen(graph, name)["use_sim_time"] for name in graph.node_names} == \
        dict.fromkeys(rig.node_names, "false")


def test_wall_clock_paces_the_simulator_without_clock_or_lockstep(rig: GraphSpec) -> None:
    sim = wall_clock(rig).node("bearing_sim").parameters

    assert {k: sim[k] for k in WALL_CLOCK_SIM} == WALL_CLOCK_SIM


def test_wall_clock_stops_recording_clock(rig: GraphSpec) -> None:
    topics = wall_clock(rig).node("recorder").parameters["topics"]

    assert "/clock" in rig.node("recorder").parameters["topics"]
    assert "/clock" not in topics and "/rig/sensors/dh5980_x/accel" in topics


def test_wall_clock_leaves_the_original_graph_alone(rig: GraphSpec) -> None:
    before = load_graph(DEFAULT_GRAPH)

    wall_clock(rig)

    assert rig == before


def test_hardware_in_the_loop_leaves_out_the_named_node_only(rig: GraphSpec) -> None:
    hil = hardware_in_the_loop(rig, ["dh5980_x"])

    assert hil.graph.node_names == tuple(n for n in rig.node_names if n != "dh5980_x")
    assert [node.name for node in hil.left_out] == ["dh5980_x"]
    assert hil.graph.parameters["use_sim_time"] is False


def test_hardware_in_the_loop_refuses_an_unknown_node(rig: GraphSpec) -> None:
    with pytest.raises(GraphError, match="no node 'dh5980_z'.*'dh5980_x'"):
        hardware_in_the_loop(rig, ["dh5980_z"])


@pytest.mark.parametrize("left_out, topics", [
    ("dh5980_x", [("/rig/sensors/dh5980_x/accel", "tbm_rig_msgs/msg/AccelBlock")]),
    ("dh5980_y", [("/rig/sensors/dh5980_y/accel", "tbm_rig_msgs/msg/AccelBlock")]),
    ("thermo_body", [("/rig/sensors/thermo_body/temperature", "sensor_msgs/msg/Temperature")]),
    ("plc", [("/rig/plc/state", "tbm_rig_msgs/msg/PlcState")]),
    ("bearing_sim", [("/rig/bearing/state", "tbm_rig_msgs/msg/BearingState"),
                     ("/rig/bearing/vibration", "tbm_rig_msgs/msg/VibrationBlock")]),
    ("recorder", []),
])
def test_device_topics_are_those_the_left_out_node_published(rig: GraphSpec, left_out: str,
                                                             topics: list) -> None:
    assert hardware_in_the_loop(rig, left_out).device_topics() == topics


def test_headline_names_node_type_topic_and_pacing(rig: GraphSpec) -> None:
    lines = hardware_in_the_loop(rig, ["dh5980_x"]).describe()

    assert lines[0] == ("HIL mode: dh5980_x left out; a device must publish "
                        "tbm_rig_msgs/msg/AccelBlock on /rig/sensors/dh5980_x/accel; "
                        "graph paced to the wall clock")
    assert "  recorder records /rig/sensors/dh5980_x/accel from the device" in lines


@pytest.mark.parametrize("left_out, expected", [
    ("plc", ("bearing_sim reads tbm_rig_msgs/msg/PlcState on /rig/plc/state from the device "
             "(steps unloaded (0 N, 0 rpm) until it arrives)")),
    ("bearing_sim", ("dh5980_x, dh5980_y read tbm_rig_msgs/msg/VibrationBlock on "
                     "/rig/bearing/vibration from the device (nothing to process until it arrives)")),
    ("thermo_body", ("plc reads sensor_msgs/msg/Temperature on /rig/sensors/thermo_body/temperature "
                     "from the device (a FAULT once running without a reading for probe_timeout_sec)")),
    ("recorder", "no recorder in the graph: nothing is recorded"),
])
def test_describe_says_what_the_rest_of_the_graph_does(rig: GraphSpec, left_out: str,
                                                       expected: str) -> None:
    assert "  " + expected in hardware_in_the_loop(rig, left_out).describe()


def test_without_the_simulator_nothing_needs_its_wall_clock_parameters(rig: GraphSpec) -> None:
    lines = hardware_in_the_loop(rig, "bearing_sim").describe()

    assert lines[1] == "  use_sim_time false on every node, no /clock"


def test_wall_clock_alone_says_so(rig: GraphSpec) -> None:
    lines = hardware_in_the_loop(rig).describe()

    assert lines[0] == "wall-clock mode: no node left out; graph paced to the wall clock"
    assert lines[1] == ("  use_sim_time false on every node, no /clock; bearing_sim: "
                        "publish_clock false, lockstep_plc false, real_time_factor 1.0")


def test_a_renamed_output_topic_is_the_device_topic_and_gets_recorded() -> None:
    graph = GraphSpec("g", (
        NodeSpec("probe", module="tbm_rig_ros.nodes.thermo",
                 parameters={"output_topic": "/bench/probe"}),
        NodeSpec("recorder", module="tbm_rig_ros.nodes.recorder",
                 parameters={"topics": ["/clock", "/rig/plc/state"]}),
    ))

    hil = hardware_in_the_loop(graph, "probe")

    assert hil.device_topics() == [("/bench/probe", "sensor_msgs/msg/Temperature")]
    assert hil.graph.node("recorder").parameters["topics"] == ["/rig/plc/state", "/bench/probe"]


@pytest.mark.parametrize("recorder_parameters, expected", [
    ({"all_topics": True}, "recorder records every topic, the device's too"),
    ({}, ("recorder takes its topics from its params file: check that it records "
          "/rig/sensors/x/accel")),
])
def test_a_recorder_without_a_topic_list_is_left_as_it_is(recorder_parameters: dict[str, Any],
                                                          expected: str) -> None:
    recorder = NodeSpec("recorder", module="tbm_rig_ros.nodes.recorder",
                        parameters=recorder_parameters)
    graph = GraphSpec("g", (NodeSpec("x", module="tbm_rig_ros.nodes.dh5980"), recorder))

    hil = hardware_in_the_loop(graph, "x")

    assert hil.graph.node("recorder").parameters == recorder_parameters
    assert "  " + expected in hil.describe()


def test_a_node_outside_the_contract_table_is_named_as_such() -> None:
    graph = GraphSpec("g", (NodeSpec("bridge", executable=("my-bridge",)),))

    headline = hardware_in_the_loop(graph, "bridge").describe()[0]

    assert "a device must publish what node 'bridge' published (its module has no HIL contract)" \
        in headline


def test_a_remapped_topic_is_the_one_a_device_publishes() -> None:
    node = NodeSpec("x", module="tbm_rig_ros.nodes.dh5980",
                    remappings={"/rig/sensors/x/accel": "/bench/x"})

    port = contract.Port(contract.TOPICS[contract.ACCEL], "output_topic")

    assert port.default("x") == "/rig/sensors/x/accel" and port.name(node) == "/bench/x"


def test_the_device_contract_line_states_the_contracts_qos() -> None:
    assert CONTRACT_REFERENCE.startswith("device contract: reliable, volatile QoS; ")


# -- tbm-rig up ---------------------------------------------------------------------------------

@pytest.mark.parametrize("argv", [["--without", "dh5980_x"], ["--wall-clock"]])
def test_up_runs_hil_on_the_wall_clock_and_says_so(started, capsys, argv: list[str]) -> None:
    assert cli.main(["up", *argv]) == 0

    [graph] = started
    assert graph.parameters["use_sim_time"] is False
    assert graph.node("bearing_sim").parameters["lockstep_plc"] is False
    assert ("dh5980_x" in graph.node_names) == ("--wall-clock" in argv)
    first = capsys.readouterr().out.splitlines()[0]
    assert first.startswith("[up] ") and first.endswith("graph paced to the wall clock")


def test_up_without_flags_keeps_sim_time(started, capsys) -> None:
    assert cli.main(["up"]) == 0

    assert started == [with_model_record(load_graph(DEFAULT_GRAPH))]   # plus only what made the bag
    assert capsys.readouterr().out == ""


def test_up_refuses_an_unknown_node_with_exit_code_2(started, capsys) -> None:
    assert cli.main(["up", "--without", "dh5980_z"]) == 2

    assert started == []
    assert "no node 'dh5980_z'" in capsys.readouterr().err

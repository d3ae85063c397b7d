"""The publishers' start gates in a graph with a recorder (`launch.gates`), counted by hand from rig.yaml."""
from __future__ import annotations

from tbm_rig_ros.experiment.run import DEFAULT_GRAPH
from tbm_rig_ros.launch import load_graph, many_rigs
from tbm_rig_ros.launch.gates import GATE_PARAMETER, with_start_gates


def gates(graph):
    return {n.label: n.parameters.get(GATE_PARAMETER) for n in graph.nodes}


def test_every_publisher_waits_for_each_of_its_readers():
    got = gates(with_start_gates(load_graph(DEFAULT_GRAPH)))
    assert got == {
        # /clock: the PLC, both accelerometers and the probe (sim time: their time sources) and the recorder
        "bearing_sim": ["/clock=5:/recorder", "/rig/bearing/state=2:/recorder", "/rig/bearing/vibration=3:/recorder"],
        "plc": ["/rig/plc/state=2:/recorder"],
        "dh5980_x": ["/rig/sensors/dh5980_x/accel=1:/recorder"],
        "dh5980_y": ["/rig/sensors/dh5980_y/accel=1:/recorder"],
        "thermo_body": ["/rig/sensors/thermo_body/temperature=2:/recorder"],
        "recorder": None,
    }


def test_a_graph_without_a_recorder_is_not_gated():
    graph = load_graph(DEFAULT_GRAPH).without(["recorder"])
    assert with_start_gates(graph) == graph


def test_a_gate_the_graph_sets_is_kept():
    graph = load_graph(DEFAULT_GRAPH).with_parameters("plc", {GATE_PARAMETER: ["/rig/plc/state=1"]})
    assert gates(with_start_gates(graph))["plc"] == ["/rig/plc/state=1"]


def test_each_rig_waits_in_its_own_namespace():
    got = gates(with_start_gates(many_rigs(load_graph(DEFAULT_GRAPH), 2)))
    # on the wall clock the simulator publishes no /clock
    assert got["cutter_02/bearing_sim"] == ["/cutter_02/rig/bearing/state=2:/recorder",
                                            "/cutter_02/rig/bearing/vibration=3:/recorder"]
    assert got["cutter_01/plc"] == ["/cutter_01/rig/plc/state=2:/recorder"]


def test_a_recorder_on_sim_time_reads_the_rig_clock_itself():
    graph = load_graph(DEFAULT_GRAPH)
    assert graph.parameters["use_sim_time"] is True
    recorder = with_start_gates(graph).node("recorder").parameters
    assert recorder["use_sim_time"] is False and recorder["rig_clock"] is True
    others = [n for n in with_start_gates(graph).nodes if n.name != "recorder"]
    assert not any("rig_clock" in n.parameters for n in others)
    wall = graph.with_parameters("recorder", {"use_sim_time": False})
    assert "rig_clock" not in with_start_gates(wall).node("recorder").parameters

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
        "bearing_sim": ["/clock=/dh5980_x,/dh5980_y,/plc,/recorder,/thermo_body",
                        "/rig/bearing/state=/recorder,/thermo_body",
                        "/rig/bearing/vibration=/dh5980_x,/dh5980_y,/recorder"],
        "plc": ["/rig/plc/state=/bearing_sim,/recorder"],
        "dh5980_x": ["/rig/sensors/dh5980_x/accel=/recorder"],
        "dh5980_y": ["/rig/sensors/dh5980_y/accel=/recorder"],
        "thermo_body": ["/rig/sensors/thermo_body/temperature=/plc,/recorder"],
        "recorder": None,
    }


def test_a_graph_without_a_recorder_is_not_gated():
    graph = load_graph(DEFAULT_GRAPH).without(["recorder"])
    assert with_start_gates(graph) == graph


def test_a_gate_the_graph_sets_is_kept():
    graph = load_graph(DEFAULT_GRAPH).with_parameters("plc", {GATE_PARAMETER: ["/rig/plc/state=/recorder"]})
    assert gates(with_start_gates(graph))["plc"] == ["/rig/plc/state=/recorder"]


def test_each_rig_waits_in_its_own_namespace():
    got = gates(with_start_gates(many_rigs(load_graph(DEFAULT_GRAPH), 2)))
    # on the wall clock the simulator publishes no /clock
    assert got["cutter_02/bearing_sim"] == [
        "/cutter_02/rig/bearing/state=/cutter_02/thermo_body,/recorder",
        "/cutter_02/rig/bearing/vibration=/cutter_02/dh5980_x,/cutter_02/dh5980_y,/recorder"]
    assert got["cutter_01/plc"] == ["/cutter_01/rig/plc/state=/cutter_01/bearing_sim,/recorder"]

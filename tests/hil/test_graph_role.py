"""What `tbm-rig hil check NODE` expects of a graph's role (`hil.expectations.graph_role`)."""

from __future__ import annotations

import pytest

from tbm_rig_ros import contract
from tbm_rig_ros.experiment.run import DEFAULT_GRAPH
from tbm_rig_ros.hil.errors import HilInputError
from tbm_rig_ros.hil.expectations import SensorKind, graph_role, sensor_nodes
from tbm_rig_ros.launch import load_graph, many_rigs

GRAPH = load_graph(DEFAULT_GRAPH)


def test_the_rigs_sensors_are_the_roles():
    assert sorted(sensor_nodes(GRAPH.nodes)) == ["dh5980_x", "dh5980_y", "thermo_body"]


def test_an_accelerometer_role_has_its_topic_rate_and_the_plcs_state():
    role = graph_role(GRAPH.nodes, "dh5980_y", GRAPH.name)
    exp = role.expectation
    assert (exp.kind, exp.topic, exp.type_name) == (SensorKind.ACCELEROMETER, contract.accel_topic("dh5980_y"),
                                                    "tbm_rig_msgs/msg/AccelBlock")
    assert (exp.samples_per_block, role.plc_topic) == (1000, contract.PLC_STATE)


def test_the_graphs_parameters_flow_in():
    graph = GRAPH.with_parameters("dh5980_x", {"sample_rate_hz": 10000.0}).with_parameters(
        "bearing_sim", {"step_sec": 0.1}).with_parameters("plc", {"probe_timeout_sec": 5.0}).with_parameters(
        "thermo_body", {"sample_period_sec": 0.5})
    assert graph_role(graph.nodes, "dh5980_x").expectation.samples_per_block == 1000
    probe = graph_role(graph.nodes, "thermo_body").expectation
    assert (probe.period_ns, probe.probe_timeout_ns) == (500_000_000, 5 * 10**9)


def test_a_rig_in_a_namespace_is_watched_there():
    rigs = many_rigs(GRAPH, 2)
    role = graph_role(rigs.nodes, "cutter_02/dh5980_x")
    assert (role.expectation.topic, role.plc_topic) == ("/cutter_02/rig/sensors/dh5980_x/accel",
                                                        "/cutter_02/rig/plc/state")


def test_a_node_that_is_no_sensor_is_refused_naming_the_roles():
    with pytest.raises(HilInputError) as refused:
        graph_role(GRAPH.nodes, "plc", GRAPH.name)
    assert str(refused.value) == ("check NODE='plc' refused: allowed a sensor node of graph 'rig', "
                                  "dh5980_x, dh5980_y, thermo_body")

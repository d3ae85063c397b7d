"""The bridge as a node of a graph: `graphs/rig_with_bridge.yaml` is the rig plus a bridge, a
bridge's address and topics are checked when a graph is read, and HIL mode keeps the bridge."""

from __future__ import annotations

from importlib import resources

import pytest

from tbm_rig_ros.experiment.run import DEFAULT_GRAPH
from tbm_rig_ros.launch import GraphError, hardware_in_the_loop, load_graph, node_command, parse_graph
from tbm_rig_ros.launch.graph import BRIDGE_MODULE

WITH_BRIDGE = resources.files("tbm_rig_ros") / "graphs" / "rig_with_bridge.yaml"


def test_the_bridge_graph_is_the_rig_plus_a_bridge_on_localhost():
    rig, with_bridge = load_graph(DEFAULT_GRAPH), load_graph(WITH_BRIDGE)
    assert with_bridge.without("bridge").nodes == rig.nodes
    assert with_bridge.parameters == rig.parameters and with_bridge.env == rig.env
    bridge = with_bridge.node("bridge")
    assert bridge.module == BRIDGE_MODULE and bridge.required is False
    assert bridge.parameters == {"port": 8765, "host": "127.0.0.1", "topics": [""]}
    assert node_command(bridge, with_bridge.parameters)[1:3] == ["-m", BRIDGE_MODULE]


@pytest.mark.parametrize("parameters, message", [
    ({"port": 99999}, r"node 'bridge': field 'parameters.port': port=99999 refused: allowed an int 0–65535"),
    ({"port": "8765"}, r"field 'parameters.port': port='8765' refused"),
    ({"host": "a b"}, r"field 'parameters.host': host='a b' refused"),
    ({"topics": ["rig/plc/state"]}, r"field 'parameters.topics': topics: 'rig/plc/state' refused"),
    ({"topics": "/rig/plc/state"}, r"field 'parameters.topics': topics='/rig/plc/state' refused: allowed a list"),
])
def test_a_bridge_with_a_bad_address_or_topic_is_refused_when_read(parameters, message):
    graph = {"name": "g", "nodes": [{"name": "bridge", "module": BRIDGE_MODULE, "parameters": parameters}]}
    with pytest.raises(GraphError, match=message):
        parse_graph(graph)


def test_hil_mode_keeps_the_bridge_on_the_wall_clock():
    hil = hardware_in_the_loop(load_graph(WITH_BRIDGE), ["dh5980_x"])
    assert "bridge" in hil.graph.node_names and hil.graph.parameters["use_sim_time"] is False
    assert hil.graph.node("bridge").parameters["topics"] == [""]  # patterns: the device's topic too

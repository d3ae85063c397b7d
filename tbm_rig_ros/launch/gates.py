"""The start gate of every publisher in a graph with a recorder (pure: a `GraphSpec` transformation).

``with_start_gates(graph, whole)`` gives each node of ``graph`` that publishes rig topics the
``await_subscribers`` parameter (`nodes.publications`): for each topic it publishes, how many
nodes of the ``whole`` graph read it, recorders included (for /clock also every node on sim
time: rclpy's time source reads it), and the recorders among them by name. The node then holds
that topic's messages until that many nodes subscribe to it, the recorders among them (a reader
from outside the graph must not stand in for one; a device standing in for a node is counted),
and its writer has matched every subscription, so that a recorder (or a
sensor) that subscribes seconds after the first step still gets the first message. A graph
without a recorder is left alone, as is a node that sets the parameter itself.
"""
from __future__ import annotations

import dataclasses

from tbm_rig_ros import contract
from tbm_rig_ros.transport.end_of_run import Gate, format_gates

from .graph import GraphSpec, NodeSpec

__all__ = ["GATE_PARAMETER", "reader_nodes", "sim_time", "subscriber_gates", "with_start_gates"]

GATE_PARAMETER = "await_subscribers"


def subscriber_gates(node: NodeSpec, whole: GraphSpec) -> dict[str, Gate]:
    """{topic: its reader nodes in ``whole``, counted, and its recorders among them by fully
    qualified name} for each topic ``node`` publishes."""
    recorders = {n.label for n in whole.nodes if contract.role(n.module).records}
    gates = {}
    for topic, _type in contract.published(node, sim_time(whole)):
        readers = reader_nodes(whole, topic)
        gates[topic] = Gate(len(readers), frozenset("/" + label for label in readers & recorders))
    return gates


def reader_nodes(whole: GraphSpec, topic: str) -> set[str]:
    """The labels of the nodes of ``whole`` that subscribe to ``topic``: its readers by the
    contract, the recorders recording it, and for /clock every node on sim time and every
    recorder (in sim time a recorder reads /clock for its receive times)."""
    readers = {n.label for n in contract.readers(whole.nodes, topic)}
    readers |= {n.label for n in whole.nodes if contract.role(n.module).records and _records(n, topic)}
    if topic == contract.CLOCK and sim_time(whole):
        readers |= {n.label for n in whole.nodes if _on_sim_time(n, whole) or contract.role(n.module).records}
    return readers


def _records(node: NodeSpec, topic: str) -> bool:
    topics = node.parameters.get("topics")
    return (isinstance(topics, list) and topic in topics) or node.parameters.get("all_topics") is True


def _on_sim_time(node: NodeSpec, whole: GraphSpec) -> bool:
    return node.parameters.get("use_sim_time", whole.parameters.get("use_sim_time", False)) is True


def sim_time(graph: GraphSpec) -> bool:
    """Whether the graph runs on rig time: its simulator (if any) publishes /clock."""
    simulators = [n for n in graph.nodes if n.module == contract.BEARING_SIM]
    if simulators:
        return all(n.parameters.get("publish_clock", True) is not False for n in simulators)
    return graph.parameters.get("use_sim_time") is True


def with_start_gates(graph: GraphSpec, whole: GraphSpec | None = None) -> GraphSpec:
    """``graph`` with every publishing node gated on its readers in ``whole`` (default: itself),
    if ``whole`` has a recorder."""
    whole = whole or graph
    if not any(contract.role(n.module).records for n in whole.nodes):
        return graph
    return dataclasses.replace(graph, nodes=tuple(_rig_clock(_gated(node, whole), whole) for node in graph.nodes))


def _rig_clock(node: NodeSpec, whole: GraphSpec) -> NodeSpec:
    """A recorder on sim time reads the rig clock itself (`rig_clock`) rather than by rclpy's time
    source: that /clock reader, made at the node's start and dropped at once, counted as the
    recorder's /clock subscription and opened the /clock gate before the recorder's own (the soak
    found /clock's first message published before recording, 2 runs of 30)."""
    if not contract.role(node.module).records or not _on_sim_time(node, whole) or "rig_clock" in node.parameters:
        return node
    return dataclasses.replace(node, parameters={**node.parameters, "use_sim_time": False, "rig_clock": True})


def _gated(node: NodeSpec, whole: GraphSpec) -> NodeSpec:
    if GATE_PARAMETER in node.parameters or not contract.role(node.module).publishes:
        return node
    gates = {t: g for t, g in subscriber_gates(node, whole).items() if g.readers}
    if not gates:
        return node
    return dataclasses.replace(node, parameters={**node.parameters, GATE_PARAMETER: format_gates(gates)})

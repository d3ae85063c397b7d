"""The start gate of every publisher in a graph with a recorder (pure: a `GraphSpec` transformation).

``with_start_gates(graph, whole)`` gives each node of ``graph`` that publishes rig topics the
``await_subscribers`` parameter (`nodes.publications`): for each topic it publishes, how many
nodes of the ``whole`` graph read it, recorders included. The node then holds that topic's
messages until its writer has matched that many readers, so that a recorder (or a sensor)
that subscribes seconds after the first step still gets the first message. A graph without a
recorder is left alone, as is a node that sets the parameter itself.
"""
from __future__ import annotations

import dataclasses

from tbm_rig_ros import contract
from tbm_rig_ros.transport.end_of_run import format_gates

from .graph import GraphSpec, NodeSpec

__all__ = ["GATE_PARAMETER", "recorders_of", "subscriber_gates", "with_start_gates"]

GATE_PARAMETER = "await_subscribers"


def recorders_of(graph: GraphSpec, topic: str) -> int:
    """How many recorders of ``graph`` record ``topic`` (listed, or ``all_topics``)."""
    def records(node: NodeSpec) -> bool:
        topics = node.parameters.get("topics")
        listed = isinstance(topics, list) and topic in topics
        return listed or node.parameters.get("all_topics") is True
    return sum(1 for node in graph.nodes if contract.role(node.module).records and records(node))


def subscriber_gates(node: NodeSpec, whole: GraphSpec) -> dict[str, int]:
    """{topic: readers in ``whole``, recorders included} for each topic ``node`` publishes."""
    return {topic: len(contract.readers(whole.nodes, topic)) + recorders_of(whole, topic)
            for topic, _type in contract.published(node)}


def with_start_gates(graph: GraphSpec, whole: GraphSpec | None = None) -> GraphSpec:
    """``graph`` with every publishing node gated on its readers in ``whole`` (default: itself),
    if ``whole`` has a recorder."""
    whole = whole or graph
    if not any(contract.role(n.module).records for n in whole.nodes):
        return graph
    return dataclasses.replace(graph, nodes=tuple(_gated(node, whole) for node in graph.nodes))


def _gated(node: NodeSpec, whole: GraphSpec) -> NodeSpec:
    if GATE_PARAMETER in node.parameters or not contract.role(node.module).publishes:
        return node
    gates = {t: n for t, n in subscriber_gates(node, whole).items() if n}
    if not gates:
        return node
    return dataclasses.replace(node, parameters={**node.parameters, GATE_PARAMETER: format_gates(gates)})

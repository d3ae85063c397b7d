"""Part of the graph on this host, the rest on others: ``tbm-rig up --only NODE[,NODE...]``.

``split_graph(graph, only, env)`` is a pure transformation of a ``GraphSpec``: only the named
nodes run here; the others run on other hosts (each started there with its own ``--only``), in
the same ROS domain, found by DDS discovery. Unlike ``--without`` nothing is replaced by a
device, so the graph keeps its clock: in sim time the nodes here read ``/clock`` from the
simulator wherever it runs.

What a whole-graph ``up`` may take for granted and a split may not:

- *the simulator's start*: it steps at once, and on one host every reader is up within a second
  or two. With readers on another host, started minutes later maybe, they would miss the start;
  so in sim time the simulator waits (its start gate, ``min_vibration_subscribers`` and
  ``min_state_subscribers``) until every reader of its output in the *whole* graph has matched,
  wherever it runs. Not on the wall clock: there its stamps count from its own start, and a
  gate would put them behind the wall clock by the time it waited;
- *discovery*: a range of ``LOCALHOST`` (without ``ROS_STATIC_PEERS``) or ``OFF`` never finds
  the other hosts: ``describe()`` warns.

Supervision stays per host: a required node that dies stops this host's part, not the others'.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from tbm_rig_ros import contract

from .gates import reader_nodes, sim_time, with_start_gates
from .graph import GraphSpec, NodeSpec

__all__ = ["SplitGraph", "split_graph", "start_gate"]

START_GATE = {"min_vibration_subscribers": contract.VIBRATION,
              "min_state_subscribers": contract.BEARING_STATE}
"""The simulator's start-gate parameters and the topic whose readers each one counts."""
NO_REMOTE_DISCOVERY = {"OFF": "discovers no other node at all",
                       "LOCALHOST": "finds no node on another host"}


@dataclass(frozen=True)
class SplitGraph:
    """The nodes to start here, the whole graph they belong to, and the discovery settings."""

    graph: GraphSpec
    whole: GraphSpec
    env: Mapping[str, str]

    @property
    def elsewhere(self) -> tuple[NodeSpec, ...]:
        return tuple(node for node in self.whole.nodes if node.label not in self.graph.node_names)

    def describe(self) -> list[str]:
        """Lines for the operator: what runs here and elsewhere, domain, discovery, clock."""
        lines = [self._headline(), self._discovery_line(), *self._warnings(), self._clock_line(),
                 *self._gate_lines()]
        return lines[:1] + ["  " + line for line in lines[1:]]

    def _headline(self) -> str:
        here = ", ".join(self.graph.node_names)
        there = ", ".join(node.label for node in self.elsewhere) or "(none)"
        return f"split graph: {here} here; {there} on other hosts (`tbm-rig up --only ...` there)"

    def _setting(self, name: str) -> str:
        return {**self.env, **self.whole.env}.get(name, "")

    def _discovery_line(self) -> str:
        domain = self.whole.domain_id if self.whole.domain_id is not None else \
            (self._setting("ROS_DOMAIN_ID") or "0")
        reach = self._setting("ROS_AUTOMATIC_DISCOVERY_RANGE") or "SUBNET"
        peers = self._setting("ROS_STATIC_PEERS")
        line = f"ROS domain {domain} (the same on every host); discovery range {reach}"
        return line + (f", static peers {peers}" if peers else "")

    def _warnings(self) -> list[str]:
        reach = self._setting("ROS_AUTOMATIC_DISCOVERY_RANGE").upper()
        if reach == "LOCALHOST" and self._setting("ROS_STATIC_PEERS"):
            return []
        if reach not in NO_REMOTE_DISCOVERY:
            return []
        return [f"warning: ROS_AUTOMATIC_DISCOVERY_RANGE={reach} {NO_REMOTE_DISCOVERY[reach]}; "
                "set it to SUBNET, or list the other hosts in ROS_STATIC_PEERS"]

    def _clock_line(self) -> str:
        if not sim_time(self.whole):
            return "wall clock on every node (start every host with --wall-clock); host clocks " \
                   "must agree (NTP/PTP): stamps are each host's wall-clock time"
        simulators = [n.label for n in self.whole.nodes if n.module == contract.BEARING_SIM]
        here = [name for name in simulators if name in self.graph.node_names]
        if here:
            return f"sim time: rig time is {', '.join(here)}'s /clock, published here"
        source = ", ".join(simulators) or "a simulator"
        return f"sim time: rig time is {source}'s /clock from another host, over DDS"

    def _gate_lines(self) -> list[str]:
        lines = []
        for node in self.graph.nodes:
            if node.module == contract.BEARING_SIM and sim_time(self.whole):
                counts = [f"{node.parameters.get(name, 0)} of {topic}" for name, topic in START_GATE.items()]
                lines.append(f"{node.label} steps once its readers have matched, wherever they run: "
                             + ", ".join(counts))
        return lines


def split_graph(graph: GraphSpec, only: Iterable[str], env: Mapping[str, str]) -> SplitGraph:
    """The nodes of ``graph`` named in ``only``, the simulator among them gated on every reader
    of the whole graph (in sim time, unless the graph sets its gate); ``GraphError`` for a name
    the graph does not have. ``env``: the environment the nodes inherit (discovery settings)."""
    here = with_start_gates(graph.only(only), graph)
    if sim_time(graph):
        gate = start_gate(graph)
        nodes = tuple(_gated(node, gate) for node in here.nodes)
        here = dataclasses.replace(here, nodes=nodes)
    return SplitGraph(here, graph, dict(env))


def start_gate(graph: GraphSpec) -> dict[str, int]:
    """How many nodes of the whole graph read each topic of the start gate (recorders too)."""
    return {name: len(reader_nodes(graph, topic)) for name, topic in START_GATE.items()}


def _gated(node: NodeSpec, gate: Mapping[str, int]) -> NodeSpec:
    """The simulator with the start gate, its own values kept; any other node unchanged."""
    if node.module != contract.BEARING_SIM:
        return node
    return dataclasses.replace(node, parameters={**gate, **node.parameters})

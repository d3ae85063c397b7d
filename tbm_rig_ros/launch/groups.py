"""Which nodes share a process (pure: `GraphSpec` transformations): a rig per process.

A node's ``group`` (`graph.NodeSpec`) puts it in a process with the other nodes of that group, one
executor spinning them all (`nodes.group`): Fast DDS then delivers between them inside the
process. `benchmarks/composition.py` measures what that saves per message, and
`benchmarks/experiment.py` what it saves on the paper's programmes.

- ``rig_groups(graph)``: each rig's nodes (those the topic contract gives a role: simulator, PLC,
  sensors) in one group per ROS namespace, ``rig`` for the rig at the root and ``cutter_01`` …
  for `rigs.many_rigs`' rigs. Recorders, a bridge and nodes of no role keep their own process:
  `RECORDER_IN_GROUP` says why.
- ``separate_processes(graph)``: every node in a process of its own (``--separate-processes``).

``--only`` and ``--without`` apply to nodes, grouped or not: a node left out (a device takes its
place) leaves its group, and a group split across hosts runs as one process on each.
"""
from __future__ import annotations

import dataclasses

from tbm_rig_ros import contract

from .graph import GraphSpec, NodeSpec

__all__ = ["RECORDER_IN_GROUP", "ROOT_GROUP", "rig_groups", "separate_processes"]

ROOT_GROUP = "rig"
RECORDER_IN_GROUP = False
"""Whether the recorder joins its rig's group. Measured (`benchmarks/experiment.py`, layouts
``grouped`` and ``grouped_with_recorder``): see docs/timing-and-benchmarks.md. With N rigs one
recorder records them all, so it belongs to no one rig's group either way."""


def rig_groups(graph: GraphSpec, recorder: bool = RECORDER_IN_GROUP) -> GraphSpec:
    """``graph`` with each rig's nodes in one group per namespace (a node that names its own
    group keeps it); with ``recorder``, a recorder joins the group of the rig whose namespace it
    shares."""
    return dataclasses.replace(graph, nodes=tuple(_in_rig_group(n, recorder) for n in graph.nodes))


def separate_processes(graph: GraphSpec) -> GraphSpec:
    """``graph`` with every node in a process of its own."""
    return dataclasses.replace(graph, nodes=tuple(dataclasses.replace(n, group=None) for n in graph.nodes))


def _in_rig_group(node: NodeSpec, recorder: bool) -> NodeSpec:
    role = contract.role(node.module)
    joins = role is not contract.NO_ROLE and (recorder or not role.records)
    if node.group is not None or not joins:
        return node
    return dataclasses.replace(node, group=_group_name(node.namespace))


def _group_name(namespace: str | None) -> str:
    """``rig`` at the root, else the namespace without its leading '/' (``cutter_01``)."""
    return namespace[1:] if namespace else ROOT_GROUP

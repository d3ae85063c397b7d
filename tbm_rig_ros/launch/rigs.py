"""N rigs in one graph, each in its own ROS namespace: ``tbm-rig up --rigs N``.

``many_rigs(graph, n)`` is a pure transformation of a ``GraphSpec``: every node of the rig (a
module the topic contract gives a role, recorders aside) is repeated in the namespaces
``/cutter_01`` … ``/cutter_NN``, under its own node name, as ROS would have it: ``/cutter_01/plc``
publishes ``/cutter_01/rig/plc/state`` and serves ``/cutter_01/plc/start``; the launcher calls
it ``cutter_01/plc`` (`NodeSpec.label`). Recorders, a bridge and nodes the contract does not know
stay once, at the root; a recorder's list of rig topics becomes the same list for every rig.

N simulators cannot share one ``/clock``, so the graph runs on the wall clock (`hil.wall_clock`:
each simulator paced at real-time factor 1, no /clock, no lockstep), as a fleet of real rigs
would. Each rig's chipping and probe noise get their own seed (the graph's seed + rig index - 1)
and each DH5980 its own serial (``<serial>-<rig index>``, which seeds its gain error), so the rigs
are not copies of one another.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Iterable

from tbm_rig_ros import contract

from .errors import GraphError
from .graph import GraphSpec, NodeSpec
from .hil import wall_clock

__all__ = ["RIG_PREFIX", "RIGS_MAX", "many_rigs", "rig_namespaces"]

RIG_PREFIX = "cutter"
RIGS_MAX = 999
"""At most this many rigs in one graph (chosen: three digits of rig index; one machine holds far
fewer, `benchmarks/results/scale.json`)."""
SEEDED = (contract.BEARING_SIM, contract.THERMO)


def rig_namespaces(n: int) -> tuple[str, ...]:
    """``/cutter_01`` … for ``n`` rigs (at least two digits, more beyond 99)."""
    _check_count(n)
    width = max(2, len(str(n)))
    return tuple(f"/{RIG_PREFIX}_{i:0{width}d}" for i in range(1, n + 1))


def many_rigs(graph: GraphSpec, n: int) -> GraphSpec:
    """``graph``'s rig ``n`` times over, each in its namespace, on the wall clock; the recorders
    (and nodes of no role) once, at the root, recording every rig's topics."""
    namespaces = rig_namespaces(n)
    rig = [node for node in graph.nodes if _per_rig(node)]
    if not rig:
        raise GraphError(f"graph {graph.name!r} has no rig node to repeat (plc, bearing_sim, "
                         "sensors); nodes: " + ", ".join(map(repr, graph.node_names)))
    copies = [_in_rig(node, ns, index) for index, ns in enumerate(namespaces, 1) for node in rig]
    shared = [_recording_rigs(node, namespaces) for node in graph.nodes if not _per_rig(node)]
    return wall_clock(dataclasses.replace(graph, name=f"{graph.name}_x{n}",
                                          nodes=(*copies, *shared)))


def _check_count(n: int) -> None:
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= RIGS_MAX:
        raise GraphError(f"rigs={n!r} refused: allowed an integer in 1–{RIGS_MAX}")


def _per_rig(node: NodeSpec) -> bool:
    role = contract.role(node.module)
    return role is not contract.NO_ROLE and not role.records


def _in_rig(node: NodeSpec, namespace: str, index: int) -> NodeSpec:
    parameters = dict(node.parameters)
    if node.module in SEEDED:
        parameters["seed"] = int(parameters.get("seed", 0)) + index - 1
    if node.module == contract.DH5980 and "serial" in parameters:
        parameters["serial"] = f"{parameters['serial']}-{index:02d}"
    return dataclasses.replace(node, namespace=namespace + (node.namespace or ""),
                               parameters=parameters)


def _recording_rigs(node: NodeSpec, namespaces: Iterable[str]) -> NodeSpec:
    """A recorder whose topic list names rig topics records them in every rig's namespace."""
    listed = node.parameters.get("topics")
    if not contract.role(node.module).records or not isinstance(listed, list):
        return node
    topics = [t for t in listed if not t.startswith(contract.RIG_ROOT)]
    topics += [contract.in_namespace(ns, t) for ns in namespaces for t in listed
               if t.startswith(contract.RIG_ROOT)]
    return dataclasses.replace(node, parameters={**node.parameters, "topics": topics})

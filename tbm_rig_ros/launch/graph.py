"""Graph description: which nodes to start, with which parameters, remappings and environment.

A graph is read from YAML (``load_graph``) or from a mapping (``parse_graph``) into frozen
dataclasses; nothing here starts a process (``command.node_command`` turns a node into an argv)::

    name: rig
    parameters: {use_sim_time: true}      # every node gets these (a node's own value wins)
    domain_id: 7                          # every node's ROS_DOMAIN_ID (default: inherited)
    env: {RCUTILS_LOGGING_USE_STDOUT: "1"}  # added to every node's environment
    nodes:
      - name: plc                         # ROS node name; with the namespace, the node's label
        module: tbm_rig_ros.nodes.plc     # run as `python -m module`, or:
        # executable: [tbm-rig-plc]       #   an argv list
        parameters: {thrust_setpoint_n: 5000.0}
        params_file: params/plc.yaml      # relative to the graph file
        remappings: {/rig/plc/state: /rig/plc/state}
        namespace: /rig
        required: true                    # its failure shuts the graph down (default)
        respawn: false                    # restart when it exits (needs required: false)
        respawn_delay_s: 1.0
        env: {}
        group: rig                        # one process for every node of the group (`launch.groups`)

Note that YAML reads ``1e3`` as a string; write ``1.0e3`` or ``1000.0`` for a double.
"""
from __future__ import annotations

import dataclasses
import difflib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from tbm_rig_ros.transport.bridge import BridgeError, TopicFilter, check_host, check_port

from .errors import GraphError
from .names import check_name
from .rcl_syntax import format_parameter_value

__all__ = ["BRIDGE_MODULE", "DOMAIN_IDS", "GraphError", "GraphSpec", "NodeSpec", "load_graph", "parse_graph"]

BRIDGE_MODULE = "tbm_rig_ros.nodes.bridge"
"""The live bridge's module: a graph's optional ``bridge`` node (``graphs/rig_with_bridge.yaml``),
whose ``port``, ``host`` and ``topics`` are checked when the graph is read."""

DOMAIN_IDS = range(0, 233)
"""Valid ROS_DOMAIN_IDs: Fast DDS computes ports as 7400 + 250 * domain + offset (≤ 65535)."""


@dataclass(frozen=True)
class NodeSpec:
    """One node of the graph. Exactly one of ``module`` and ``executable`` is given."""

    name: str
    module: str | None = None
    executable: tuple[str, ...] | None = None
    parameters: dict[str, Any] = field(default_factory=dict)
    params_file: str | None = None
    remappings: dict[str, str] = field(default_factory=dict)
    namespace: str | None = None
    required: bool = True
    respawn: bool = False
    respawn_delay_s: float = 1.0
    env: dict[str, str] = field(default_factory=dict)
    group: str | None = None
    """The process group the node runs in: every node of a group shares one process and one
    executor, as in a component container (`launch.groups`); None: a process of its own."""

    def __post_init__(self) -> None:
        if isinstance(self.executable, list):
            object.__setattr__(self, "executable", tuple(self.executable))
        if isinstance(self.namespace, str) and not self.namespace.startswith("/"):
            object.__setattr__(self, "namespace", "/" + self.namespace)
        _validate_node(self)

    @property
    def label(self) -> str:
        """What the graph and the launcher call the node: its name, or, in a namespace, the
        namespace and name without the leading '/' (``cutter_01/plc`` for the node
        ``/cutter_01/plc``), so that N rigs may each hold a ``plc``. It is the output prefix
        and the name ``--only``/``--without`` take."""
        return self.name if not self.namespace else f"{self.namespace[1:]}/{self.name}"


@dataclass(frozen=True)
class GraphSpec:
    """A named set of nodes plus the parameters and environment they all share.

    ``domain_id`` is the ROS_DOMAIN_ID the launcher gives every node (None: what the launcher's
    environment says); the graph's process keeps its own environment.
    """

    name: str
    nodes: tuple[NodeSpec, ...]
    parameters: dict[str, Any] = field(default_factory=dict)
    env: dict[str, str] = field(default_factory=dict)
    domain_id: int | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "nodes", tuple(self.nodes))
        _validate_graph(self)

    @property
    def node_names(self) -> tuple[str, ...]:
        """The nodes' labels (`NodeSpec.label`): their names, namespaced where they have one."""
        return tuple(node.label for node in self.nodes)

    @property
    def groups(self) -> dict[str, tuple[NodeSpec, ...]]:
        """{group name: its nodes, in the graph's order}, for the nodes that are in a group."""
        groups: dict[str, tuple[NodeSpec, ...]] = {}
        for node in self.nodes:
            if node.group is not None:
                groups[node.group] = groups.get(node.group, ()) + (node,)
        return groups

    def node(self, name: str) -> NodeSpec:
        """The node labelled ``name``; ``GraphError`` listing the valid labels otherwise."""
        for node in self.nodes:
            if node.label == name:
                return node
        raise GraphError(f"graph {self.name!r} has no node {name!r}; nodes: {self._listing()}")

    def without(self, names: str | Iterable[str]) -> GraphSpec:
        """A copy without the named nodes (e.g. to run one of them by hand)."""
        removed = {names} if isinstance(names, str) else set(names)
        for name in sorted(removed):
            self.node(name)
        kept = tuple(node for node in self.nodes if node.label not in removed)
        return dataclasses.replace(self, nodes=kept)

    def only(self, names: str | Iterable[str]) -> GraphSpec:
        """A copy with just the named nodes, in the graph's order (the others run elsewhere);
        ``GraphError`` naming every unknown name and the graph's nodes."""
        kept = {names} if isinstance(names, str) else set(names)
        if not kept:
            raise GraphError(f"graph {self.name!r}: no node named to keep; nodes: {self._listing()}")
        unknown = sorted(kept - set(self.node_names))
        if unknown:
            which = ("node " if len(unknown) == 1 else "nodes ") + ", ".join(map(repr, unknown))
            raise GraphError(f"graph {self.name!r} has no {which}; nodes: {self._listing()}")
        return dataclasses.replace(self, nodes=tuple(n for n in self.nodes if n.label in kept))

    def with_parameters(self, node_name: str, parameters: Mapping[str, Any]) -> GraphSpec:
        """A copy in which ``node_name`` has ``parameters`` set on top of its own."""
        old = self.node(node_name)
        new = dataclasses.replace(old, parameters={**old.parameters, **parameters})
        nodes = tuple(new if node is old else node for node in self.nodes)
        return dataclasses.replace(self, nodes=nodes)

    def _listing(self) -> str:
        return ", ".join(repr(n) for n in self.node_names) or "(none)"


def load_graph(path: str | Path) -> GraphSpec:
    """Read a graph YAML file; a relative ``params_file`` is taken relative to the file."""
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except yaml.YAMLError as exc:
        raise GraphError(f"{path}: invalid YAML: {exc}") from None
    try:
        return parse_graph(data, base_dir=path.parent)
    except GraphError as exc:
        raise GraphError(f"{path}: {exc}") from None


def parse_graph(data: Any, *, base_dir: str | Path | None = None) -> GraphSpec:
    """Build a ``GraphSpec`` from the mapping a YAML graph file holds."""
    if not isinstance(data, Mapping):
        raise GraphError(f"graph: expected a mapping at the top level, got {_type(data)}")
    _reject_unknown("graph", data, _GRAPH_FIELDS)
    for key in ("name", "nodes"):
        if key not in data:
            raise GraphError(f"graph: missing field {key!r}")
    raw_nodes = data["nodes"]
    if not isinstance(raw_nodes, list):
        raise GraphError(f"graph: field 'nodes': expected a list of nodes, got {_type(raw_nodes)}")
    nodes = [_parse_node(i, raw, base_dir) for i, raw in enumerate(raw_nodes)]
    return GraphSpec(
        name=data["name"],
        nodes=tuple(nodes),
        parameters=_mapping_or_empty(data.get("parameters")),
        env=_mapping_or_empty(data.get("env")),
        domain_id=data.get("domain_id"),
    )


_NODE_FIELDS = tuple(f.name for f in dataclasses.fields(NodeSpec))
_GRAPH_FIELDS = ("name", "parameters", "env", "domain_id", "nodes")
_MAPPING_FIELDS = ("parameters", "remappings", "env")


def _parse_node(index: int, raw: Any, base_dir: str | Path | None) -> NodeSpec:
    if not isinstance(raw, Mapping):
        raise GraphError(f"node #{index}: expected a mapping, got {_type(raw)}")
    name = raw.get("name")
    where = f"node {name!r}" if isinstance(name, str) else f"node #{index}"
    _reject_unknown(where, raw, _NODE_FIELDS)
    if "name" not in raw:
        raise GraphError(f"{where}: missing field 'name'")
    fields = dict(raw)
    for key in _MAPPING_FIELDS:
        if key in fields:
            fields[key] = _mapping_or_empty(fields[key])
    params_file = fields.get("params_file")
    if isinstance(params_file, str) and base_dir is not None:
        fields["params_file"] = str(Path(base_dir, params_file))
    return NodeSpec(**fields)


def _reject_unknown(where: str, raw: Mapping, allowed: tuple[str, ...]) -> None:
    for key in raw:
        if key not in allowed:
            close = difflib.get_close_matches(str(key), allowed, n=1)
            hint = f"; did you mean {close[0]!r}?" if close else f"; allowed: {', '.join(allowed)}"
            raise GraphError(f"{where}: unknown field {key!r}{hint}")


def _mapping_or_empty(value: Any) -> Any:
    """``None`` (an empty YAML entry) becomes ``{}``; a mapping is copied; the rest fails later."""
    if value is None:
        return {}
    return dict(value) if isinstance(value, Mapping) else value


def _type(value: Any) -> str:
    return type(value).__name__


def _fail(node: NodeSpec | str, field_name: str, message: str) -> GraphError:
    where = node if isinstance(node, str) else f"node {node.name!r}"
    return GraphError(f"{where}: field {field_name!r}: {message}")


def _validate_node(spec: NodeSpec) -> None:
    reason = check_name(spec.name, "node")
    if reason:
        raise GraphError(f"node {spec.name!r}: field 'name': {reason}")
    _validate_program(spec)
    _validate_parameters(f"node {spec.name!r}", spec.parameters)
    _validate_strings(spec, "remappings", spec.remappings)
    _validate_env(f"node {spec.name!r}", spec.env)
    _validate_options(spec)
    if spec.module == BRIDGE_MODULE:
        _validate_bridge(spec)


def _check_bridge_topics(topics: Any) -> None:
    if not isinstance(topics, list):
        raise BridgeError(f"topics={topics!r} refused: allowed a list of topic names")
    TopicFilter(tuple(t for t in topics if t))


_BRIDGE_CHECKS = {"port": check_port, "host": check_host, "topics": _check_bridge_topics}


def _validate_bridge(spec: NodeSpec) -> None:
    """A bridge's address and topics, by the bridge's own rules (`transport.bridge`)."""
    for name, check in _BRIDGE_CHECKS.items():
        if name in spec.parameters:
            try:
                check(spec.parameters[name])
            except BridgeError as exc:
                raise _fail(spec, f"parameters.{name}", str(exc)) from None


def _validate_program(spec: NodeSpec) -> None:
    if (spec.module is None) == (spec.executable is None):
        raise _fail(spec, "module", "give exactly one of 'module' or 'executable'")
    if spec.module is not None:
        reason = check_name(spec.module, "module")
        if reason:
            raise _fail(spec, "module", reason)
        return
    argv = spec.executable
    if not isinstance(argv, tuple) or not argv or not all(isinstance(a, str) and a for a in argv):
        raise _fail(spec, "executable", f"expected a non-empty list of strings, got {argv!r}")


def _validate_parameters(where: str, parameters: Any) -> None:
    if not isinstance(parameters, Mapping):
        raise _fail(where, "parameters", f"expected a mapping, got {_type(parameters)}")
    for name, value in parameters.items():
        reason = check_name(name, "parameter")
        if reason:
            raise _fail(where, "parameters", reason)
        try:
            format_parameter_value(value)
        except (TypeError, ValueError) as exc:
            raise _fail(where, f"parameters.{name}", str(exc)) from None


def _validate_strings(spec: NodeSpec, field_name: str, mapping: Any) -> None:
    if not isinstance(mapping, Mapping):
        raise _fail(spec, field_name, f"expected a mapping, got {_type(mapping)}")
    for key, value in mapping.items():
        if not (isinstance(key, str) and isinstance(value, str) and key and value):
            raise _fail(spec, field_name, f"expected non-empty strings, got {key!r}: {value!r}")


def _validate_env(where: str, env: Any) -> None:
    if not isinstance(env, Mapping):
        raise _fail(where, "env", f"expected a mapping, got {_type(env)}")
    for key, value in env.items():
        reason = check_name(key, "env")
        if reason:
            raise _fail(where, "env", reason)
        if not isinstance(value, str):
            raise _fail(where, f"env.{key}", f"expected a string (quote it), got {value!r}")


def _validate_options(spec: NodeSpec) -> None:
    path = spec.params_file
    if path is not None and not (isinstance(path, str) and path):
        raise _fail(spec, "params_file", f"expected a path, got {spec.params_file!r}")
    reason = None if spec.namespace is None else check_name(spec.namespace, "namespace")
    if reason:
        raise _fail(spec, "namespace", reason)
    for flag in ("required", "respawn"):
        if not isinstance(getattr(spec, flag), bool):
            raise _fail(spec, flag, f"expected true or false, got {getattr(spec, flag)!r}")
    delay = spec.respawn_delay_s
    if isinstance(delay, bool) or not isinstance(delay, (int, float)) or not 0 <= delay < 3600:
        raise _fail(spec, "respawn_delay_s", f"expected seconds in [0, 3600), got {delay!r}")
    if spec.respawn and spec.required:
        raise _fail(spec, "respawn", "a respawning node never fails the graph; set required: false")
    _validate_group(spec)


def _validate_group(spec: NodeSpec) -> None:
    """A group's name is a ROS-style name; only a module node can join one, and not to respawn
    alone (its process is the group's)."""
    if spec.group is None:
        return
    reason = check_name(spec.group, "group")
    if reason:
        raise _fail(spec, "group", reason)
    if spec.module is None:
        raise _fail(spec, "group", "only a node given by 'module' can share a group's process; "
                                   f"{spec.executable!r} runs in a process of its own")
    if spec.respawn:
        raise _fail(spec, "respawn", f"a node of group {spec.group!r} shares the group's process "
                                     "and cannot respawn alone; leave it out of the group")


def _validate_graph(graph: GraphSpec) -> None:
    if not isinstance(graph.name, str) or not graph.name:
        raise GraphError(f"graph: field 'name': expected a non-empty string, got {graph.name!r}")
    seen: set[str] = set()
    for node in graph.nodes:
        if not isinstance(node, NodeSpec):
            raise GraphError(f"graph {graph.name!r}: field 'nodes': {node!r} is not a NodeSpec")
        if node.label in seen:
            raise GraphError(f"graph {graph.name!r}: duplicate node {node.label!r} (a name may "
                             "repeat only in different namespaces)")
        seen.add(node.label)
    _validate_parameters(f"graph {graph.name!r}", graph.parameters)
    _validate_env(f"graph {graph.name!r}", graph.env)
    _validate_domain(graph)
    _validate_groups(graph)


def _validate_groups(graph: GraphSpec) -> None:
    """A group's name is not also a node's label (both name output lines), and its nodes agree
    on the environment they share."""
    labels = set(graph.node_names)
    for name, members in graph.groups.items():
        if name in labels:
            raise GraphError(f"graph {graph.name!r}: group {name!r} has the label of a node; "
                             "give the group another name")
        envs = {tuple(sorted(m.env.items())) for m in members}
        if len(envs) > 1:
            raise GraphError(f"graph {graph.name!r}: the nodes of group {name!r} ("
                             + ", ".join(m.label for m in members) + ") share one process and "
                             "so one environment, but their 'env' differ: " +
                             "; ".join(f"{m.label}: {dict(m.env)}" for m in members))


def _validate_domain(graph: GraphSpec) -> None:
    """An int in DOMAIN_IDS, and no second say on the domain in an ``env``."""
    domain = graph.domain_id
    if domain is None:
        return
    where = f"graph {graph.name!r}"
    if isinstance(domain, bool) or not isinstance(domain, int) or domain not in DOMAIN_IDS:
        raise _fail(where, "domain_id", f"expected an int in {DOMAIN_IDS.start}–"
                                        f"{DOMAIN_IDS.stop - 1}, got {domain!r}")
    for owner, env in ((where, graph.env), *((f"node {n.name!r}", n.env) for n in graph.nodes)):
        if "ROS_DOMAIN_ID" in env:
            raise _fail(owner, "env.ROS_DOMAIN_ID", f"the graph's domain_id ({domain}) sets it; "
                                                    "give the domain in one place")

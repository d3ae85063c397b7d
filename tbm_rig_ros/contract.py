"""The rig's topic contract: names, message types, QoS, and which node publishes and reads what.

This is the one statement of the contract a real device must meet to replace a node. The nodes
(`tbm_rig_ros.nodes`) take their topic names from it, `nodes.qos` turns its QoS into rclpy's,
`launch.hil` derives what a device must publish from `ROLES`, `experiment.run` which topics a
left-out sensor takes with it, and the tests what a graph's bag holds.

Pure and a leaf: it imports only the standard library (no rclpy, nothing of the project).
Message types are ``pkg/msg/Type`` strings; QoS policies are named as rosbag2 spells them
(``keep_last``, ``reliable``, ``volatile``: the vocabulary of `bag.QosProfile`).

A topic name may hold ``{name}``: the name of the node whose topic it is (``accel_topic("dh5980_x")``
is ``/rig/sensors/dh5980_x/accel``).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Protocol

# --- QoS ------------------------------------------------------------------------------------

# The policies a publisher or subscription can ask for, in rosbag2's names (a subset of
# bag.qos.HISTORY / RELIABILITY / DURABILITY, which also hold what a graph may report: "unknown").
HISTORY = ("system_default", "keep_last", "keep_all")
RELIABILITY = ("system_default", "reliable", "best_effort", "best_available")
DURABILITY = ("system_default", "transient_local", "volatile", "best_available")
MAX_DEPTH = 1_000_000


@dataclass(frozen=True)
class Qos:
    """The QoS a publisher or subscription is created with (`nodes.qos.rclpy_qos` makes it rclpy's).

    The same fields and names as the first four of `bag.QosProfile`; deadline, lifespan and
    liveliness are left at the middleware's defaults.
    """

    history: str = "keep_last"
    depth: int = 10
    reliability: str = "reliable"
    durability: str = "volatile"

    def __post_init__(self) -> None:
        for name, allowed in (("history", HISTORY), ("reliability", RELIABILITY),
                              ("durability", DURABILITY)):
            if getattr(self, name) not in allowed:
                raise ValueError(f"QoS {name}={getattr(self, name)!r} refused: allowed {', '.join(allowed)}")
        depth = self.depth
        if isinstance(depth, bool) or not isinstance(depth, int) or not 0 <= depth <= MAX_DEPTH:
            raise ValueError(f"QoS depth={depth!r} refused: allowed an int 0–{MAX_DEPTH}")


# Rig data: reliable, deep enough that a sim-time run far faster than real time loses nothing.
DATA_QOS = Qos(depth=1000)
# /clock as our simulator publishes it: reliable (best-effort subscribers such as rclpy's time
# source are compatible), deep so that data-driven subscribers see every tick.
CLOCK_QOS = DATA_QOS
# Status (/diagnostics): reliable and shallow.
STATUS_QOS = Qos(depth=10)
# The end-of-run reports (`transport.end_of_run`): reliable and transient-local, so that a report
# sent before its reader matched still arrives. Every node's report shares the recorder's one
# keyless reader history, so the depth bounds the nodes reporting at once (a reader of depth 1
# kept only the last of six reports, measured).
REPORT_QOS = Qos(depth=1000, durability="transient_local")
# Rehearsed faults' start and end events (`nodes.fault_injection`): rare, reliable, kept until read.
FAULT_QOS = Qos(depth=100)

# --- topics ---------------------------------------------------------------------------------

CLOCK = "/clock"
SIM_STEP_S = 0.05  # the simulator's default step_sec: rig time per /clock tick and vibration block
PLC_STATE = "/rig/plc/state"
BEARING_STATE = "/rig/bearing/state"
VIBRATION = "/rig/bearing/vibration"
DIAGNOSTICS = "/diagnostics"
ACCEL = "/rig/sensors/{name}/accel"              # {name}: the accelerometer node's name
TEMPERATURE = "/rig/sensors/{name}/temperature"  # {name}: the probe node's name
BODY_PROBE = "thermo_body"  # the probe node whose temperature the PLC's interlock reads
FAULTS = "/rig/faults"  # a rehearsed fault's start and end, from the node that injects it (`plc.faults.fault_record`)
PUBLISHED_REPORT = "/recording/published"  # each node's published counts at the end of a run
TAKEN_REPORT = "/recording/taken"          # the recorder's answer: each node's messages all taken
END_OF_RUN_TOPICS = (PUBLISHED_REPORT, TAKEN_REPORT)
"""Every publishing node of ours publishes the first and reads the second (`transport.end_of_run`);
not asked of a device: one without them is recorded as a publisher that did not report."""


def accel_topic(sensor_name: str) -> str:
    return ACCEL.format(name=sensor_name)


def temperature_topic(sensor_name: str) -> str:
    return TEMPERATURE.format(name=sensor_name)


RIG_ROOT = "/rig/"
"""Every topic of a rig starts with it; a rig in the ROS namespace ``/cutter_01`` has its topics
under ``/cutter_01/rig/…``. /clock and /diagnostics belong to no rig."""


def in_node_namespace(topic: str) -> str:
    """The name a node creates a rig topic under: relative (``rig/plc/state``), so that it
    resolves in the node's namespace, as ROS names should: ``/rig/plc/state`` at the root,
    ``/cutter_01/rig/plc/state`` for a node started with ``-r __ns:=/cutter_01``. Topics of no
    rig (/clock, /diagnostics) stay absolute: one per graph."""
    return topic[1:] if topic.startswith(RIG_ROOT) else topic


def in_namespace(namespace: str | None, topic: str) -> str:
    """Where a rig topic resolves for a node in ``namespace`` (`in_node_namespace`):
    ``/cutter_01/rig/plc/state`` for ``/rig/plc/state`` in ``/cutter_01``; other topics, and
    every topic at the root, unchanged."""
    if not namespace or namespace == "/" or not topic.startswith(RIG_ROOT):
        return topic
    return namespace.rstrip("/") + topic


def rig_namespace(topic: str) -> str | None:
    """The namespace of the rig a topic belongs to ("" for a rig at the root, ``/cutter_01`` for
    ``/cutter_01/rig/plc/state``); None for a topic of no rig."""
    at = topic.find(RIG_ROOT)
    return None if at < 0 else topic[:at]


@dataclass(frozen=True)
class Topic:
    """A topic of the rig: its name (may hold ``{name}``), ROS type and QoS."""

    name: str
    type_name: str
    qos: Qos = DATA_QOS

    def of(self, node_name: str) -> str:
        """The name for the node called `node_name` (``{name}`` filled in)."""
        return self.name.format(name=node_name)


TOPICS: Mapping[str, Topic] = MappingProxyType({t.name: t for t in (
    Topic(CLOCK, "rosgraph_msgs/msg/Clock", CLOCK_QOS),
    Topic(PLC_STATE, "tbm_rig_msgs/msg/PlcState"),
    Topic(BEARING_STATE, "tbm_rig_msgs/msg/BearingState"),
    Topic(VIBRATION, "tbm_rig_msgs/msg/VibrationBlock"),
    Topic(ACCEL, "tbm_rig_msgs/msg/AccelBlock"),
    Topic(TEMPERATURE, "sensor_msgs/msg/Temperature"),
    Topic(DIAGNOSTICS, "diagnostic_msgs/msg/DiagnosticArray", STATUS_QOS),
    Topic(FAULTS, "diagnostic_msgs/msg/DiagnosticArray", FAULT_QOS),
    Topic(PUBLISHED_REPORT, "diagnostic_msgs/msg/DiagnosticArray", REPORT_QOS),
    Topic(TAKEN_REPORT, "diagnostic_msgs/msg/DiagnosticArray", REPORT_QOS),
)})

# --- who publishes and reads what -----------------------------------------------------------


class NodeLike(Protocol):
    """What the contract needs to know of a node in a graph (`launch.NodeSpec` is one)."""

    @property
    def name(self) -> str: ...
    @property
    def module(self) -> str | None: ...
    @property
    def parameters(self) -> Mapping[str, Any]: ...
    @property
    def remappings(self) -> Mapping[str, str]: ...
    @property
    def namespace(self) -> str | None: ...


@dataclass(frozen=True)
class Port:
    """One node's use of a topic: which topic, whose (``{name}`` is `owner`, else the node's own
    name), the node parameter that renames it, and whether it exists in sim time only."""

    topic: Topic
    parameter: str | None = None
    owner: str | None = None
    sim_time_only: bool = False

    @property
    def type_name(self) -> str:
        return self.topic.type_name

    def default(self, node_name: str) -> str:
        """The topic's name for the node `node_name` before its parameters and remappings."""
        return self.topic.of(self.owner or node_name)

    def name(self, node: NodeLike) -> str:
        """The topic as `node` uses it, after its parameters, its namespace and remappings."""
        renamed = node.parameters.get(self.parameter) if self.parameter else None
        if isinstance(renamed, str) and renamed:  # as given: absolute, or in the namespace
            ns = (node.namespace or "").rstrip("/")
            topic = renamed if renamed.startswith("/") else f"{ns}/{renamed}"
        else:
            topic = in_namespace(node.namespace, self.default(node.name))
        return node.remappings.get(topic, topic)


@dataclass(frozen=True)
class Input:
    """A topic a node reads, and what the node does while nothing arrives on it."""

    port: Port
    meanwhile: str


@dataclass(frozen=True)
class Role:
    """What the nodes of one module do in the rig, as far as replacing them is concerned."""

    publishes: tuple[Port, ...] = ()
    reads: tuple[Input, ...] = ()
    wall_clock_parameters: Mapping[str, Any] = field(default_factory=dict)
    records: bool = False  # a recorder: its `topics` list must hold what devices publish
    sensor: bool = False   # a sensor a PLC programme selects by node name (`sensors:`)


BEARING_SIM = "tbm_rig_ros.nodes.bearing_sim"
PLC = "tbm_rig_ros.nodes.plc"
DH5980 = "tbm_rig_ros.nodes.dh5980"
THERMO = "tbm_rig_ros.nodes.thermo"
RECORDER = "tbm_rig_ros.nodes.recorder"
GROUP = "tbm_rig_ros.nodes.group"
"""The process of a group of nodes (a graph's ``group:``), started as
``python -m GROUP NAME --node LABEL MODULE --ros-args ... --node ...``: one executor for all."""
GROUP_MEMBER_FLAG = "--node"
GROUP_MEMBER_LINE = "[node {label}] "
"""Starts a line a member of a group printed itself (not by its logger): the launcher shows it as
that node's."""
GROUP_EXIT_MARKER = "[group exit codes]"
"""Starts a group process's last line: the JSON {node label: exit code} of its members."""

NOTHING_TO_PROCESS = "nothing to process until it arrives"
_T = TOPICS
ROLES: Mapping[str, Role] = MappingProxyType({
    BEARING_SIM: Role(
        publishes=(Port(_T[CLOCK], sim_time_only=True), Port(_T[BEARING_STATE]), Port(_T[VIBRATION])),
        reads=(Input(Port(_T[PLC_STATE]), "steps unloaded (0 N, 0 rpm) until it arrives"),),
        wall_clock_parameters=MappingProxyType({"publish_clock": False, "lockstep_plc": False,
                                                "real_time_factor": 1.0})),
    PLC: Role(
        publishes=(Port(_T[PLC_STATE]),),
        reads=(Input(Port(_T[TEMPERATURE], "temperature_topic", owner=BODY_PROBE),
                     "a FAULT once running without a reading for probe_timeout_sec"),
               Input(Port(_T[CLOCK], sim_time_only=True), "no tick until it arrives"))),
    DH5980: Role(publishes=(Port(_T[ACCEL], "output_topic"),),
                 reads=(Input(Port(_T[VIBRATION]), NOTHING_TO_PROCESS),), sensor=True),
    THERMO: Role(publishes=(Port(_T[TEMPERATURE], "output_topic"),),
                 reads=(Input(Port(_T[BEARING_STATE]), NOTHING_TO_PROCESS),), sensor=True),
    RECORDER: Role(records=True),
})
NO_ROLE = Role()


def role(module: str | None) -> Role:
    """The role of a node module; `NO_ROLE` for a module the contract does not know."""
    return ROLES.get(module or "", NO_ROLE)


def published(node: NodeLike, sim_time: bool = True) -> list[tuple[str, str]]:
    """(topic, type name) of what `node` publishes (on the wall clock: no sim-time-only topic)."""
    return [(port.name(node), port.type_name) for port in role(node.module).publishes
            if sim_time or not port.sim_time_only]


def published_types(nodes: Iterable[NodeLike], sim_time: bool = True) -> dict[str, str]:
    """{topic: type name} of everything the `nodes` publish."""
    return {topic: type_name for node in nodes for topic, type_name in published(node, sim_time)}


def readers(nodes: Iterable[NodeLike], topic: str) -> list[NodeLike]:
    """The `nodes` that read `topic`."""
    return [node for node in nodes
            if any(read.port.name(node) == topic for read in role(node.module).reads)]

"""Rehearsed faults at run time, for the sensor nodes and the simulator (thin over `hil.faults`).

A node's ``faults`` parameter holds its faults as a JSON list of a programme's ``faults:`` entries
(`plc.faults.parse_faults`; each must target the node itself). Given at start (the graph, or
`tbm-rig experiment`, which passes each node the faults its programme schedules for it) the
``at_s`` count from rig time 0, the programme's start in sim time (the simulator on the wall
clock: from its own start; a sensor on the wall clock: set them at run time); set at run time
(``ros2 param set /dh5980_x faults '[{"kind": "dropout", "target": "dh5980_x", "at_s": 1, "duration_s": 5}]'``)
they count from the node's latest rig time (the stamp of the last message it received), and
replace the faults it had. Each output (a block stream, the probe's readings, a simulator
channel) passes through `block` / `reading`. Each fault's start and end is published on
`contract.FAULTS` (`tbm_rig_msgs`-free: a DiagnosticArray whose key-values are
`plc.faults.fault_record`), stamped with its rig time, when the node's data first reaches it.
"""

from __future__ import annotations

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node

from tbm_rig_ros import contract
from tbm_rig_ros.hil.faults import Block, FaultEvent, FaultState, apply_to_block, apply_to_reading, events, fault_state
from tbm_rig_ros.nodes.params import Parameters, ParamSpec
from tbm_rig_ros.nodes.qos import FAULT_QOS
from tbm_rig_ros.nodes.runtime import ns_to_stamp
from tbm_rig_ros.plc.faults import Fault, fault_record, parse_faults

PARAMETER = "faults"


def faults_spec(target: str) -> ParamSpec:
    """The ``faults`` parameter of the node named `target`."""
    return ParamSpec(PARAMETER, "", "rehearsed faults: a JSON list of {kind, target, at_s, duration_s, ...} "
                     "(docs/plc.md, Rehearsed faults); at rig times from 0 when given at start, from the "
                     "node's latest stamp when set at run time", check=lambda text: parse_faults(text, target))


class FaultInjector:
    """The faults of one node (its ``faults`` parameter, declared here), its outputs' fault states,
    and the start/end events it publishes."""

    def __init__(self, node: Node, outputs: tuple[str, ...], origin_ns: int = 0) -> None:
        """`origin_ns`: the rig time the faults given at start count from (0; the simulator on the
        wall clock: its start)."""
        self._node, self._outputs = node, outputs
        self._pub = None
        self.latest_ns = origin_ns
        self.params = Parameters(node, [faults_spec(node.get_name())],
                                 on_change=lambda _name, text: self.set_faults(text))
        self._schedule(parse_faults(self.params[PARAMETER], node.get_name()), origin_ns)

    def set_faults(self, text: str) -> None:
        """New faults set at run time: from the node's latest rig time on."""
        self._schedule(parse_faults(text, self._node.get_name()), self.latest_ns)
        self._node.get_logger().info(f"faults set at rig time {self.latest_ns / 1e9:g} s: "
                                     + ("; ".join(f.describe() for f in self.faults) or "none"))

    def _schedule(self, faults: tuple[Fault, ...], origin_ns: int) -> None:
        self.faults = faults
        target = self._node.get_name()
        self.states: dict[str, FaultState] = {o: fault_state(faults, target, origin_ns) for o in self._outputs}
        self._pending: list[FaultEvent] = events(faults, origin_ns)
        if faults and self._pub is None:
            publisher = self._node.create_publisher(DiagnosticArray, contract.in_node_namespace(contract.FAULTS),
                                                    FAULT_QOS)
            publications = getattr(self._node, "publications", None)
            self._pub = publications.counted(publisher) if publications is not None else publisher

    def block(self, output: str, block: Block) -> Block | None:
        """`block` as the faults leave it (None: dropped)."""
        self._advance(block.stamp_ns)
        if not self.faults:
            return block
        self.states[output], out = apply_to_block(self.states[output], block)
        return out

    def reading(self, output: str, stamp_ns: int, value: float) -> tuple[int, float] | None:
        """One reading as the faults leave it (None: silent)."""
        self._advance(stamp_ns)
        if not self.faults:
            return stamp_ns, value
        self.states[output], out = apply_to_reading(self.states[output], stamp_ns, value)
        return out

    def _advance(self, t_ns: int) -> None:
        """The node's data has reached rig time `t_ns`: publish each event up to it."""
        self.latest_ns = max(self.latest_ns, t_ns)
        while self._pending and self._pending[0].t_ns <= t_ns:
            self._publish(self._pending.pop(0))

    def _publish(self, event: FaultEvent) -> None:
        msg = DiagnosticArray()
        ns_to_stamp(event.t_ns, msg.header.stamp)
        status = DiagnosticStatus(level=DiagnosticStatus.WARN if event.starts else DiagnosticStatus.OK,
                                  name=f"fault: {event.fault.target}", hardware_id=self._node.get_name(),
                                  message=f"{event.fault.describe()}: {'starts' if event.starts else 'ends'}")
        status.values = [KeyValue(key=k, value=v) for k, v in fault_record(event.fault, event.starts).items()]
        msg.status = [status]
        self._node.get_logger().info(status.message)
        if self._pub is not None:
            self._pub.publish(msg)

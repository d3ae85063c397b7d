"""Many rigs from one node: start every rig's PLC and watch their states (`tbm-rig up --rigs N`).

One rclpy node in this process (one DDS participant however many rigs) holds, per rig namespace,
a client of ``<ns>/plc/start_once`` (each start under a request id, sent again while no reply
comes: the PLC starts once per id, `experiment.service_calls`) and subscriptions to
``<ns>/rig/plc/state``, to the rig's body probe and to its bearing state (how far each
simulator's stamps lie behind the wall clock). The rigs are started only once every probe has
reported `PROBE_READINGS` times: on the wall clock a PLC started earlier faults at once on a
probe it has not heard from for probe_timeout_sec since its first tick (fail-safe).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

import rclpy
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import Temperature
from tbm_rig_msgs.msg import BearingState, PlcState
from tbm_rig_msgs.srv import Command

from tbm_rig_ros import contract
from tbm_rig_ros.experiment.service_calls import call_service, spin_until
from tbm_rig_ros.experiment.errors import ConductorError
from tbm_rig_ros.nodes.qos import DATA_QOS
from tbm_rig_ros.nodes.runtime import stamp_to_ns
from tbm_rig_ros.plc.logic import PROBE_NOT_CONNECTED
from tbm_rig_ros.plc.requests import new_request_id

__all__ = ["Fleet"]

RETRY_S = 0.2  # between starts the PLC refused while its probe was not yet discovered
PROBE_READINGS = 3
"""Readings of every rig's probe before the rigs are started (chosen): the probe reports at 1 Hz
once its simulator steps, so three readings mean every rig has been stepping for about 2 s, past
the start-up of all N graphs, during which a simulator starved of CPU may pause for seconds."""


class Fleet:
    """Context manager owning an rclpy context and one node, in ROS domain `domain_id`."""

    def __init__(self, namespaces: Sequence[str], domain_id: int | None = None,
                 alive: Callable[[], None] = lambda: None) -> None:
        self.namespaces = tuple(namespaces)
        self.alive = alive
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id,
                   signal_handler_options=SignalHandlerOptions.NO)
        self.node = Node("tbm_rig_fleet", context=self.context)
        self.executor = rclpy.executors.SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.states: dict[str, PlcState] = {}
        self.probed: dict[str, int] = dict.fromkeys(self.namespaces, 0)
        self.lag_s: dict[str, float] = {}  # wall clock at receipt minus the simulator's stamp
        self.starts = {ns: self.node.create_client(Command, f"{ns}/plc/start_once") for ns in self.namespaces}
        for ns in self.namespaces:
            self.node.create_subscription(PlcState, contract.in_namespace(ns, contract.PLC_STATE),
                                          lambda msg, ns=ns: self.states.__setitem__(ns, msg), DATA_QOS)
            probe = contract.in_namespace(ns, contract.temperature_topic(contract.BODY_PROBE))
            self.node.create_subscription(Temperature, probe, lambda _, ns=ns: self._probed(ns), DATA_QOS)
            self.node.create_subscription(BearingState, contract.in_namespace(ns, contract.BEARING_STATE),
                                          lambda msg, ns=ns: self._stepped(ns, msg), DATA_QOS)

    def _probed(self, ns: str) -> None:
        self.probed[ns] += 1

    def _stepped(self, ns: str, msg: BearingState) -> None:
        self.lag_s[ns] = (time.time_ns() - stamp_to_ns(msg.header.stamp)) / 1e9

    def __enter__(self) -> Fleet:
        return self

    def __exit__(self, *exc) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)

    def start_all(self, timeout_s: float) -> dict[str, str]:
        """Start every rig's PLC (at its set-point parameters), sending again while a PLC refuses
        for a probe not yet connected; {namespace: the PLC's reply}. `ConductorError` otherwise."""
        spin_until(self.executor, lambda: min(self.probed.values()) >= PROBE_READINGS, timeout_s,
                   f"{PROBE_READINGS} readings of every rig's body probe", self.alive)
        return {ns: self._start(ns, time.monotonic() + timeout_s, timeout_s) for ns in self.namespaces}

    def _start(self, ns: str, deadline: float, timeout_s: float) -> str:
        while True:
            request = Command.Request(request_id=new_request_id(self.node.get_name()))
            reply = call_service(self.executor, self.node, self.starts[ns], request, timeout_s, self.alive,
                                 on_new_client=lambda _old, new, ns=ns: self.starts.__setitem__(ns, new))
            if reply.success:
                return reply.message
            if PROBE_NOT_CONNECTED not in reply.message or time.monotonic() > deadline:
                raise ConductorError(f"{ns}/plc refused to start: {reply.message}")
            pause = time.monotonic() + RETRY_S
            spin_until(self.executor, lambda until=pause: time.monotonic() >= until, 1.0, "the pause before a retry")

    def wait_caught_up(self, max_lag_s: float, timeout_s: float) -> None:
        """Until every simulator's newest stamp is within `max_lag_s` of the wall clock. On the
        wall clock a simulator starved of CPU at start-up falls behind and then catches up; until
        it has, its probe's readings are stamped in the past, and a PLC judges them stale."""
        spin_until(self.executor, lambda: len(self.lag_s) == len(self.namespaces)
                   and max(self.lag_s.values()) < max_lag_s, timeout_s,
                   f"every simulator within {max_lag_s:g} s of the wall clock", self.alive)

    def wait_for(self, condition: Callable[[dict[str, PlcState]], bool], timeout_s: float, what: str) -> None:
        """Spin until `condition(states)` holds for the newest PLC state of every rig."""
        spin_until(self.executor, lambda: len(self.states) == len(self.namespaces) and condition(self.states),
                   timeout_s, what, self.alive)

"""Many rigs from one node: start every rig's PLC and watch their states (`tbm-rig up --rigs N`).

One rclpy node in this process (one DDS participant however many rigs) holds, per rig namespace,
a client of ``<ns>/plc/start`` and subscriptions to ``<ns>/rig/plc/state`` and to the rig's body
probe. A rig is started only once its probe has reported: on the wall clock a PLC started
earlier faults at once on a probe it has not heard from since its first tick (fail-safe).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

import rclpy
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions
from sensor_msgs.msg import Temperature
from std_srvs.srv import Trigger
from tbm_rig_msgs.msg import PlcState

from tbm_rig_ros import contract
from tbm_rig_ros.experiment.conductor import call_service, spin_until
from tbm_rig_ros.experiment.errors import ConductorError
from tbm_rig_ros.nodes.qos import DATA_QOS
from tbm_rig_ros.plc.logic import PROBE_NOT_CONNECTED

__all__ = ["Fleet"]

RETRY_S = 0.2  # between starts the PLC refused while its probe was not yet discovered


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
        self.probed: set[str] = set()
        self.starts = {ns: self.node.create_client(Trigger, f"{ns}/plc/start") for ns in self.namespaces}
        for ns in self.namespaces:
            self.node.create_subscription(PlcState, contract.in_namespace(ns, contract.PLC_STATE),
                                          lambda msg, ns=ns: self.states.__setitem__(ns, msg), DATA_QOS)
            probe = contract.in_namespace(ns, contract.temperature_topic(contract.BODY_PROBE))
            self.node.create_subscription(Temperature, probe, lambda _, ns=ns: self.probed.add(ns), DATA_QOS)

    def __enter__(self) -> Fleet:
        return self

    def __exit__(self, *exc) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)

    def start_all(self, timeout_s: float) -> dict[str, str]:
        """Start every rig's PLC (at its set-point parameters), sending again while a PLC refuses
        for a probe not yet connected; {namespace: the PLC's reply}. `ConductorError` otherwise."""
        spin_until(self.executor, lambda: len(self.probed) == len(self.namespaces), timeout_s,
                   "a reading of every rig's body probe", self.alive)
        return {ns: self._start(ns, time.monotonic() + timeout_s, timeout_s) for ns in self.namespaces}

    def _start(self, ns: str, deadline: float, timeout_s: float) -> str:
        while True:
            reply = call_service(self.executor, self.starts[ns], Trigger.Request(), timeout_s, self.alive)
            if reply.success:
                return reply.message
            if PROBE_NOT_CONNECTED not in reply.message or time.monotonic() > deadline:
                raise ConductorError(f"{ns}/plc refused to start: {reply.message}")
            pause = time.monotonic() + RETRY_S
            spin_until(self.executor, lambda: time.monotonic() >= pause, 1.0, "the pause before a retry")

    def wait_for(self, condition: Callable[[dict[str, PlcState]], bool], timeout_s: float, what: str) -> None:
        """Spin until `condition(states)` holds for the newest PLC state of every rig."""
        spin_until(self.executor, lambda: len(self.states) == len(self.namespaces) and condition(self.states),
                   timeout_s, what, self.alive)

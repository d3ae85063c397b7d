"""The live watcher of `tbm-rig hil check`: one role's topic observed for a while, as
`hil.observations.Observations` for `hil.rules.judge` (thin: every judgement is the pure core's).

It subscribes to the topic with the contract's QoS (as the PLC and the recorder read it) and, if a
publisher offers an incompatible reliability (best effort), also best effort, so that the QoS rule
fails alone while the other rules still judge the data. Per message it records the host's wall
clock on arrival, the header stamp, the sequence, the samples and the declared rate; per publisher
the QoS it offers (`get_publishers_info_by_topic`, in rosbag2's names: `nodes.qos.bag_qos_profile`);
the types its publishers use; and the PLC's operating point (median of its states), if
a PLC publishes. It owns its rclpy context, in the domain of the environment (or `domain_id`).
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import rclpy
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from rclpy.qos import ReliabilityPolicy
from rclpy.signals import SignalHandlerOptions
from tbm_rig_msgs.msg import PlcState

from tbm_rig_ros import contract
from tbm_rig_ros.hil.observations import MessageObservation, Observations, PublisherQos, RigCondition, ValueSummary
from tbm_rig_ros.nodes.qos import DATA_QOS, bag_qos_profile, rclpy_qos
from tbm_rig_ros.nodes.runtime import message_class, stamp_to_ns

POLL_S = 0.5          # how often the graph is asked who publishes the topic, and with which QoS
SPIN_S = 0.05         # longest wait of one spin: the watch ends within it of its duration
SETTLE_S = 0.25
"""Measured: a reliable writer's first samples reach a reader that has just matched it together
(the catch-up of the match: 3 blocks within 8 ms, then 50 ms apart). Arrivals in the first 0.25 s
after the first one are not judged, so the join is not read as the device's burst."""
QUIET = SubscriptionEventCallbacks(incompatible_qos=lambda _event: None)
"""No rclpy warning for a best-effort publisher: the qos rule's line says it."""
BEST_EFFORT = rclpy_qos(contract.Qos(depth=contract.DATA_QOS.depth, reliability="best_effort"))


@dataclass(frozen=True)
class Watched:
    """What to watch: the role's topic and type (the contract's), and the PLC's state topic."""

    topic: str
    type_name: str
    plc_topic: str = contract.PLC_STATE


def observation_of(msg, arrival_ns: int) -> MessageObservation:
    """One AccelBlock (samples, sequence, declared rate) or one reading (`temperature`)."""
    stamp_ns = stamp_to_ns(msg.header.stamp)
    if hasattr(msg, "samples_mps2"):
        samples = np.frombuffer(msg.samples_mps2, dtype=np.float32) if len(msg.samples_mps2) else np.zeros(0)
        return MessageObservation(arrival_ns, stamp_ns, ValueSummary.of(samples), int(msg.sequence),
                                  float(msg.sample_rate_hz), msg.header.frame_id)
    return MessageObservation(arrival_ns, stamp_ns, ValueSummary.of(float(msg.temperature)),
                              frame_id=msg.header.frame_id)


def publisher_qos(info) -> PublisherQos:
    qos = bag_qos_profile(info.qos_profile)
    node = f"{info.node_namespace.rstrip('/')}/{info.node_name}"
    return PublisherQos(node, qos.reliability, qos.durability, qos.history, qos.depth)


class HilWatch:
    """Context manager: the watcher node; `watch(duration_s)` gives the observations."""

    def __init__(self, watched: Watched, domain_id: int | None = None) -> None:
        self.watched = watched
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=domain_id, signal_handler_options=SignalHandlerOptions.NO)
        self.node = Node("tbm_rig_hil_watch", context=self.context)
        self.executor = rclpy.executors.SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.messages: list[MessageObservation] = []
        self.publishers: dict[bytes, PublisherQos] = {}   # by endpoint GID: its name may come later
        self.types: set[str] = set()
        self.plc: list[tuple[float, float, float]] = []
        self._type = message_class(watched.type_name)
        self._best_effort = None
        self.node.create_subscription(self._type, watched.topic, self._on_message, DATA_QOS,
                                      event_callbacks=QUIET)
        self.node.create_subscription(PlcState, watched.plc_topic, self._on_plc, DATA_QOS)

    def __enter__(self) -> HilWatch:
        return self

    def __exit__(self, *exc) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)

    def _on_message(self, msg) -> None:
        self.messages.append(observation_of(msg, time.time_ns()))

    def _on_plc(self, msg: PlcState) -> None:
        self.plc.append((msg.thrust_n, msg.speed_rpm, msg.interference_um))

    def _poll_graph(self) -> None:
        """Who publishes the topic, with which QoS, and as which type (the publishers' own: the
        watcher's subscription puts the contract's type in the graph too); a best-effort reader
        besides the contract's once a publisher offers best effort (the contract's gets nothing)."""
        infos = self.node.get_publishers_info_by_topic(self.watched.topic)
        for info in infos:
            offered = publisher_qos(info)
            self.publishers[bytes(info.endpoint_gid)] = offered
            self.types.add(info.topic_type)
            if info.qos_profile.reliability == ReliabilityPolicy.BEST_EFFORT and self._best_effort is None:
                self._best_effort = self.node.create_subscription(self._type, self.watched.topic, self._on_message,
                                                                  BEST_EFFORT, event_callbacks=QUIET)

    def watch(self, duration_s: float, wait_s: float) -> Observations:
        """Everything seen in `duration_s` of wall time from SETTLE_S after the first message's
        arrival, which is awaited up to `wait_s` (discovery, and a device's first message). Without
        a message by then, the window is the wait: the rules then say nothing arrived. So discovery
        on a busy host neither shortens the window nor reads as a burst at its start."""
        start_ns = time.time_ns()
        self._spin_until(start_ns + round(wait_s * 1e9), lambda: bool(self.messages))
        if self.messages:
            self._spin_until(self.messages[0].arrival_ns + round(SETTLE_S * 1e9))
            self.messages.clear()
            start_ns = time.time_ns()
            self._spin_until(start_ns + round(duration_s * 1e9))
        self._poll_graph()
        return Observations(self.watched.topic, tuple(sorted(self.types)), tuple(self.publishers.values()),
                            tuple(self.messages), start_ns, time.time_ns(), self._rig())

    def _spin_until(self, end_ns: int, done=lambda: False) -> None:
        """Spin (asking the graph for the publishers every POLL_S) until `end_ns`, or earlier once `done()`."""
        next_poll_ns = time.time_ns()
        while (now_ns := time.time_ns()) < end_ns and not done():
            if now_ns >= next_poll_ns:
                self._poll_graph()
                next_poll_ns = now_ns + round(POLL_S * 1e9)
            self.executor.spin_once(timeout_sec=min(SPIN_S, max(0.0, (end_ns - now_ns) / 1e9)))

    def _rig(self) -> RigCondition | None:
        if not self.plc:
            return None
        load, speed, interference = np.median(np.array(self.plc), axis=0)
        return RigCondition(float(load), float(speed), float(interference))

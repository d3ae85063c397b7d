"""A node's counted publishers: held until their readers have matched, stopped in order.

``self.publications = Publications(self)`` and ``Counted`` publishers from
``self.publications.counted(publisher)``. Then:

- **Start gate.** The ``await_subscribers`` parameter (``["/rig/plc/state=2", …]``, set by the
  launcher for every node of a graph with a recorder: the nodes of the whole graph that read
  the topic, counted, and the recorders among them by name, `launch.gates`) holds each message of
  a topic in order until that many nodes subscribe to it, the recorders among them, and its writer
  has matched each of their subscriptions, and then publishes them, stamps untouched. So a recorder that subscribes seconds
  after the first step still gets the first message. After ``await_subscribers_timeout_sec``
  (wall) the held messages go out anyway, with a warning: they are "published before recording".
- **Count.** Each publish counts; DDS numbers a writer's samples 1, 2, 3 …, so the count is also
  the writer's last sequence number.
- **Ordered stop** (`finish_steps`, driven by `runtime.run_nodes` on SIGINT/SIGTERM before the
  node closes): publishing stops (a later ``publish`` is dropped, not counted), held messages go out
  once their readers have matched (at most `GATE_AT_END_S`; else they are dropped, unpublished),
  the counts go out on `contract.PUBLISHED_REPORT`, and, if a recorder reads that topic, the
  node keeps its writers and spins until the recorder's answer on `contract.TAKEN_REPORT` names
  it (at most `END_WAIT_S` + `PUBLISHER_MARGIN_S`). Only then are the writers destroyed.
"""

from __future__ import annotations

import time
from collections import deque
from typing import Any, Iterator

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock as RclClock
from rclpy.clock_type import ClockType
from rclpy.duration import Duration
from rclpy.node import Node

from tbm_rig_ros import contract
from tbm_rig_ros.nodes.params import Parameters, ParamSpec
from tbm_rig_ros.nodes.qos import REPORT_QOS
from tbm_rig_ros.nodes.rcl_take import publisher_gid
from tbm_rig_ros.transport.end_of_run import (END_WAIT_S, PUBLISHER_MARGIN_S, UNKNOWN_NODE, Gate,
                                              PublisherReport, parse_gates)
from tbm_rig_ros.transport.errors import SelectionError
from tbm_rig_ros.transport.published_check import PUBLISHED_LINE

GATE_POLL_S = 0.02  # how often held messages look for their readers (wall s)
GATE_AT_END_S = 1.0
"""At the end of a run, how long held messages wait for their readers before they are dropped:
well inside the recorder's END_WAIT_S, so that the report reaches a recorder still waiting (with
the same 3.5 s both ways a recorder gave up just before the report came)."""
HOLD_MAX = 100_000  # held messages per topic beyond which the gate opens (memory bound)
ACK_WAIT_S = 1.0
"""Without a recorder to answer, how long the node waits in all for its reliable readers to
acknowledge (`Publisher.wait_for_all_acked`) before it destroys its writers."""


def _check_gates(values: list[str]) -> None:
    try:
        parse_gates(values)
    except SelectionError as exc:
        raise ValueError(str(exc)) from None


SPECS = [
    ParamSpec("await_subscribers", [""], "hold each topic's messages until N nodes subscribe to it, "
              "the named recorders among them, and the writer has matched them: "
              "'/topic=N[:/recorder,...]' entries (the launcher sets them in a graph with a recorder)",
              check=_check_gates, read_only=True),
    ParamSpec("await_subscribers_timeout_sec", 30.0, "wall time after which held messages are "
              "published even without their readers", 0.0, 3600.0, read_only=True),
]


class Counted:
    """A publisher that counts what it publishes, holds it behind the start gate, and refuses
    to publish once the node is finishing."""

    def __init__(self, publisher, owner: Publications, need: Gate | None) -> None:
        self._publisher = publisher
        self._owner = owner
        self.need = need
        self.count = 0
        self.gid = publisher_gid(publisher)
        self.held: deque[Any] = deque()

    def publish(self, msg) -> None:
        if self._owner.finishing:
            return
        if self.held or not self.open():
            self.held.append(msg)
            if len(self.held) >= HOLD_MAX:
                self._owner.warn_open(self, f"{HOLD_MAX} messages held")
                self.release()
            return
        self._send(msg)

    def _send(self, msg) -> None:
        self._publisher.publish(msg)
        self.count += 1

    def open(self) -> bool:
        """Whether the gate is open (then it stays open): `need` holds (see `readers_matched`)."""
        if self.need is not None and self._owner.readers_matched(self._publisher, self.need):
            self.need = None
        return self.need is None

    def release(self) -> None:
        """Publish what is held, in order, and open the gate for good."""
        self.need = None
        while self.held:
            self._send(self.held.popleft())

    def __getattr__(self, name: str):
        return getattr(self._publisher, name)


class Publications:
    """The counted publishers of one node and its part in the ordered stop."""

    def __init__(self, node: Node) -> None:
        self._node = node
        self.params = Parameters(node, SPECS)
        self.gates = parse_gates(self.params["await_subscribers"])
        self.counted_publishers: list[Counted] = []
        self.finishing = False
        self.answer: str | None = None
        self._since = time.monotonic()
        self.report_pub = node.create_publisher(DiagnosticArray, contract.PUBLISHED_REPORT, REPORT_QOS)
        node.create_subscription(DiagnosticArray, contract.TAKEN_REPORT, self._on_taken, REPORT_QOS)
        node.create_timer(GATE_POLL_S, self._poll_gates, clock=RclClock(clock_type=ClockType.STEADY_TIME))

    @property
    def name(self) -> str:
        return self._node.get_fully_qualified_name()

    def counted(self, publisher) -> Counted:
        """`publisher` counted, behind its topic's start gate (``await_subscribers``)."""
        counted = Counted(publisher, self, self.gates.get(publisher.topic_name))
        self.counted_publishers.append(counted)
        return counted

    def readers_matched(self, publisher, need: Gate) -> bool:
        """`need.readers` reader nodes in the graph (one rmw has not named yet counted by its DDS
        participant), every recorder of `need` among them by name, and the writer matched to
        every subscription the graph shows (the PLC on sim time has two on /clock: its own and its
        time source's)."""
        subscriptions = self._node.get_subscriptions_info_by_topic(publisher.topic_name)
        named = {_node_name(s) for s in subscriptions if UNKNOWN_NODE not in s.node_name}
        nodes = {_reader_node(s) for s in subscriptions}
        return (len(nodes) >= need.readers and need.recorders <= named
                and publisher.get_subscription_count() >= len(subscriptions))

    def _poll_gates(self) -> None:
        timed_out = time.monotonic() - self._since > self.params["await_subscribers_timeout_sec"]
        for pub in self.counted_publishers:
            if pub.held and (pub.open() or timed_out):
                if timed_out and not pub.open():
                    self.warn_open(pub, f"{self.params['await_subscribers_timeout_sec']:g} s passed")
                pub.release()

    def warn_open(self, pub: Counted, why: str) -> None:
        matched = pub.get_subscription_count()
        self._node.get_logger().warn(
            f"{pub.topic_name}: {why} with {matched} readers matched, awaiting {_awaiting(pub)}; publishing "
            f"the {len(pub.held)} held messages (a reader that has not matched misses them)")

    def report(self) -> PublisherReport:
        counts: dict[str, int] = {}
        writers: dict[str, tuple[bytes, ...]] = {}
        for pub in self.counted_publishers:
            counts[pub.topic_name] = counts.get(pub.topic_name, 0) + pub.count
            writers[pub.topic_name] = writers.get(pub.topic_name, ()) + (pub.gid,)
        return PublisherReport(self.name, counts, writers)

    def _on_taken(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            if status.name == self.name:
                self.answer = status.message

    def finish_steps(self) -> Iterator[float]:
        """Stop publishing, report the counts and, while a recorder is there to answer (a writer
        on TAKEN_REPORT: a bridge or an echo reading the reports is none), wait for its answer;
        then log the counts. Yields how long to spin between looks (`runtime.run_nodes` spins
        every node of the process meanwhile)."""
        self.finishing = True
        started = time.monotonic()
        yield from self._release_or_drop(started + GATE_AT_END_S)
        self.report_pub.publish(_report_message(self.report(), self._node))
        recorder = self._recorder_present()
        deadline = started + END_WAIT_S + PUBLISHER_MARGIN_S
        while recorder and self.answer is None and time.monotonic() < deadline and self._recorder_present():
            yield 0.02
        self._log(recorder)

    def _release_or_drop(self, deadline: float) -> Iterator[float]:
        """Publish what is held once its readers have matched (waiting until `deadline`); what
        is still held then is dropped unpublished and said so: sent to readers that have not
        matched, it would be published and lost (a run stopped 1.2 s after its start lost 6)."""
        closed = [pub for pub in self.counted_publishers if pub.held and not pub.open()]
        while closed and time.monotonic() < deadline:
            yield 0.02
            closed = [pub for pub in closed if not pub.open()]
        for pub in self.counted_publishers:
            if pub.open():
                pub.release()
            elif pub.held:
                self._node.get_logger().warn(
                    f"{pub.topic_name}: {len(pub.held)} messages held for readers that never matched "
                    f"(awaiting {_awaiting(pub)}) are dropped, not published")
                pub.held.clear()

    def _recorder_present(self) -> bool:
        return bool(self._node.get_publishers_info_by_topic(contract.TAKEN_REPORT))

    def _log(self, recorder: bool) -> None:
        acked = self.answer is not None or self._wait_acked()
        note = (f" (recorder: {self.answer})" if self.answer is not None else
                " (no answer from the recorder)" if recorder else
                "" if acked else f" (not all acknowledged within {ACK_WAIT_S:g} s)")
        for pub in self.counted_publishers:
            line = PUBLISHED_LINE.format(topic=pub.topic_name, count=pub.count)
            self._node.get_logger().info(line + note)

    def _wait_acked(self) -> bool:
        deadline = time.monotonic() + ACK_WAIT_S
        acked = True
        for pub in self.counted_publishers:
            left_ns = int(max(0.0, deadline - time.monotonic()) * 1e9)
            try:
                acked = pub.wait_for_all_acked(Duration(nanoseconds=left_ns)) and acked
            except Exception:  # noqa: BLE001 - the context is already shut down
                acked = False
        return acked


def _node_name(info) -> str:
    """The fully qualified name of a graph endpoint's node."""
    return info.node_namespace.rstrip("/") + "/" + info.node_name


def _awaiting(pub: Counted) -> str:
    """What a held topic still waits for, for a warning."""
    return pub.need.text() if pub.need else "none"


PARTICIPANT_PREFIX_BYTES = 12  # a DDS GUID's prefix names its participant (the rest, the endpoint)


def _reader_node(info) -> tuple:
    """A subscription's node: its name, or while rmw does not know it yet, its participant."""
    if UNKNOWN_NODE in info.node_name:
        return ("participant", bytes(info.endpoint_gid[:PARTICIPANT_PREFIX_BYTES]))
    return ("node", _node_name(info))


def _report_message(report: PublisherReport, node: Node) -> DiagnosticArray:
    msg = DiagnosticArray()
    msg.header.stamp = node.get_clock().now().to_msg()
    status = DiagnosticStatus(name=report.node, hardware_id=report.node,
                              message=f"published {sum(report.counts.values())} messages")
    status.values = [KeyValue(key=k, value=v) for k, v in report.pairs()]
    msg.status.append(status)
    return msg

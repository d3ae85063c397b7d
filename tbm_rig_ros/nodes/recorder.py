"""Recorder node: raw (serialized) subscriptions → rosbag2-compatible bag directory (MCAP).

Topics are chosen by list, `all_topics`, `regex` and `exclude_regex` (see
`tbm_rig_ros.transport.selection`), and picked up when they appear. QoS follows the publishers
(reliable only if every publisher is; transient-local likewise) unless `qos_overrides_path` names
a rosbag2-style overrides YAML.

Taking. Each ready subscription is drained by the recorder itself (`DrainingExecutor`), up to
DRAIN_MAX messages per turn, through rcl's C API (`rcl_take_serialized_message`, see
`nodes/rcl_take.py`), which gives the publisher's GID beside its publication sequence number. Loss is a gap in one publisher's sequence
(`tbm_rig_ros.transport.accounting`); the number goes into the MCAP record's `sequence` field
(mod 2**32). Received / written / lost / publishers per topic go to `/diagnostics` every
`diagnostics_period_sec` (wall clock), into the closing summary and, at close, into the bag's
custom data (`recorder.received./topic`, `recorder.written./topic`, `recorder.lost./topic`,
`recorder.publishers./topic`), with `recorder.max_unflushed_age_ms`: the longest any message
waited in memory for its flush, i.e. the data a SIGKILL at the worst moment would have cost.

Custom data. The `custom_data` parameter's pairs, and `tbm-rig-ros.version` (the package version,
`model.fingerprint`) unless a pair gives it; `tbm-rig experiment` adds the simulator's model hash.

Flushing. A wall-clock timer (every flush_period_sec / FLUSH_TICKS) flushes the bag whenever
flush_period_sec of wall time has passed since the last flush with data pending, so a SIGKILL
loses at most ≈ flush_period_sec × (1 + 1/FLUSH_TICKS) of data plus one drain, whatever the
traffic. Chunks end at 768 KiB (BagWriter's default).

Stopping. SIGINT/SIGTERM end the spin between callbacks (`runtime.run_node`). Then the ordered
stop (`transport.end_of_run`): the recorder keeps taking until every node that reports its
counts on `contract.PUBLISHED_REPORT` has reported and each of its writers' last sequence is
taken (or the node has left the graph, or `END_WAIT_S` has passed), and answers each node on
`contract.TAKEN_REPORT` (also while running, for a node that stops before the recorder). Then
every subscription is drained once more, the counts go into the bag (published, published
before recording, missing, nodes that did not report), and the bag is closed. The exit code is
0 only if every message received was written and none that was reported published is missing;
a missing message is named with its topic and count.

Executor: SingleThreadedExecutor. rclpy Jazzy's experimental EventsExecutor (PyPI wheels) never
fired our timers (steady, system or ROS clock) and ignored SIGINT/SIGTERM, so discovery of late
topics and clean shutdown both failed with it.
"""

from __future__ import annotations

import struct
import time
from collections.abc import Iterator
from pathlib import Path

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rosgraph_msgs.msg import Clock
from rclpy.clock import Clock as RclClock
from rclpy.clock_type import ClockType
from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter

from tbm_rig_ros import contract
from tbm_rig_ros.bag import BagError, BagWriter, PartialWrite
from tbm_rig_ros.model.fingerprint import VERSION_KEY, package_version
from tbm_rig_ros.nodes.qos import CLOCK_QOS, REPORT_QOS, STATUS_QOS, bag_qos_profiles, rclpy_qos
from tbm_rig_ros.nodes.params import Parameters, ParamSpec
from tbm_rig_ros.nodes.rcl_take import SerializedTaker
from tbm_rig_ros.nodes.runtime import message_class, run_node
from tbm_rig_ros.transport import selection as sel
from tbm_rig_ros.transport.accounting import TopicCounts, accounting_custom_data, summary_table
from tbm_rig_ros.transport.end_of_run import (END_WAIT_S, PublisherReport, RecordingLedger,
                                              published_custom_data)


DRAIN_MAX = 256  # messages taken per turn before timers and other topics get a turn
FLUSH_TICKS = 5  # flush timer ticks per flush period
_UINT32 = 1 << 32


SPECS = [
    ParamSpec("output", "", "bag directory to create (must not exist or be empty); '{stamp}' "
              "becomes the local time as YYYY_MM_DD-HH_MM_SS", read_only=True),
    ParamSpec("topics", [""], "topics to record (empty: none unless all_topics)", read_only=True),
    ParamSpec("all_topics", False, "record every topic that appears", read_only=True),
    ParamSpec("exclude_regex", "^/(rosout|parameter_events)$", "topics not to record",
              check=lambda v: sel.check_regex(v, "exclude_regex"), read_only=True),
    ParamSpec("rig_clock", False, "stamp receive times with the rig clock read from /clock, as "
              "use_sim_time does, but without rclpy's own /clock reader (the launcher sets it, and "
              "use_sim_time false, in a sim-time graph: that reader, made at start and dropped, "
              "let a start gate open before the recorder's own /clock subscription)", read_only=True),
    ParamSpec("discovery_period_sec", 0.2, "how often to look for new topics (wall s)", 0.01, 60.0),
    ParamSpec("flush_period_sec", 0.25, "wall time between flushes: bounds the data a SIGKILL "
              "loses (wall s)",
              0.01, 60.0, read_only=True),
    ParamSpec("diagnostics_period_sec", 0.5, "period of /diagnostics (wall s)", 0.05, 60.0),
    ParamSpec("custom_data", [""], "key=value pairs stored in metadata.yaml (beside tbm-rig-ros.version, "
              "the recorder's package version, unless given here)", read_only=True),
    ParamSpec("regex", "", "also record topics matching this regular expression",
              check=sel.check_regex, read_only=True),
    ParamSpec("qos_overrides_path", "", "YAML of per-topic QoS (reliability, durability, history, "
              "depth) as for ros2 bag record --qos-profile-overrides-path", read_only=True),
    ParamSpec("max_bag_size_bytes", 0, "split the bag at this file size (0: never)", 0, 2**62,
              read_only=True),
    ParamSpec("max_bag_duration_sec", 0.0, "split the bag after this much log time (0: never)",
              0.0, 1e9, read_only=True),
    ParamSpec("compression", "none", "MCAP chunk compression: none, zstd or lz4",
              check=lambda v: _check_choice("compression", v, ("none", "zstd", "lz4")), read_only=True),
]


_NO_EVENTS = SubscriptionEventCallbacks(use_default_callbacks=False)


def _check_choice(name: str, value: str, allowed: tuple[str, ...]) -> None:
    if value not in allowed:
        raise ValueError(f"{name}={value!r} refused: allowed {', '.join(allowed)}")


class DrainingExecutor(SingleThreadedExecutor):
    """A SingleThreadedExecutor that hands a ready subscription with a `drain` attribute to it
    instead of taking one message itself: the recorder takes with the publisher's GID.

    A pause before each wait while the recorder was lightly loaded (to let a wait collect more
    messages of many slow topics) was tried and taken out: `benchmarks/recorder.py` measured the
    recorder at 0.79 / 0.85 / 0.46 of the draining subscriber (100 / 1 000 / 10 000 samples) with
    it and 0.83 / 1.04 / 0.72 without, the same day, with more loss under a flat-out publisher."""

    def _take_subscription(self, sub):
        drain = getattr(sub, "drain", None)
        if drain is None:
            return super()._take_subscription(sub)

        async def _execute() -> None:
            drain()
        return _execute


class RecorderNode(Node):
    def __init__(self, cli_args: list[str] | None = None) -> None:
        super().__init__("recorder", cli_args=cli_args)
        p = self.params = Parameters(self, SPECS)
        if not p["output"]:
            raise SystemExit("recorder: parameter 'output' (bag directory) is required")
        self.wanted = {t for t in p["topics"] if t}
        try:
            self.selection = sel.TopicSelection(frozenset(self.wanted), p["all_topics"], p["regex"],
                                                p["exclude_regex"])
            self.qos_overrides = sel.load_qos_overrides(p["qos_overrides_path"])
            custom = {VERSION_KEY: package_version(), **sel.parse_custom_data(p["custom_data"])}
        except sel.SelectionError as exc:
            raise SystemExit(f"recorder: {exc}") from None
        self.output = Path(p["output"].replace("{stamp}", time.strftime("%Y_%m_%d-%H_%M_%S")))
        self.writer = BagWriter(self.output, custom_data=custom,
                                flush_period_ns=round(p["flush_period_sec"] * 1e9),
                                **_writer_options(p))
        self.counts: dict[str, TopicCounts] = {}
        self.takers: dict[str, SerializedTaker] = {}
        self.subscriptions_by_topic = {}
        self.write_failures = 0
        self.sim_time = self._own_sim_time()
        self.rig_now_ns = 0
        self.now_ns = self._now_ns()
        wall = RclClock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(p["discovery_period_sec"], self._discover, clock=wall)
        self.create_timer(p["flush_period_sec"] / FLUSH_TICKS, self._flush_if_due, clock=wall)
        self.diag_pub = self.create_publisher(DiagnosticArray, contract.DIAGNOSTICS, STATUS_QOS)
        self.create_timer(p["diagnostics_period_sec"], self._publish_diagnostics, clock=wall)
        self.ledger = RecordingLedger()
        self.answered: dict[str, str] = {}
        self.end_wait_s = 0.0
        self.taken_pub = self.create_publisher(DiagnosticArray, contract.TAKEN_REPORT, REPORT_QOS)
        self.create_subscription(DiagnosticArray, contract.PUBLISHED_REPORT, self._on_report, REPORT_QOS)
        self._discover()
        self.get_logger().info(f"recording to {self.output}")

    def _selected(self, topic: str) -> bool:
        return self.selection.selected(topic)

    def _discover(self) -> None:
        for topic, types in self.get_topic_names_and_types():
            if topic in self.subscriptions_by_topic or not self._selected(topic):
                continue
            publishers = self.get_publishers_info_by_topic(topic)
            if not publishers:
                continue
            self._subscribe(topic, types[0], publishers)
        self._learn_writers()

    def _learn_writers(self) -> None:
        """Which node owns each writer (GID) of the recorded topics, from the graph."""
        for topic in self.subscriptions_by_topic:
            for info in self.get_publishers_info_by_topic(topic):
                self.ledger.on_writer(topic, bytes(info.endpoint_gid), _node_name(info))

    def _reporting_nodes(self) -> set[str]:
        """The nodes in the graph that will report their counts (a writer on PUBLISHED_REPORT)."""
        return {_node_name(info) for info in self.get_publishers_info_by_topic(contract.PUBLISHED_REPORT)}

    def _on_report(self, msg: DiagnosticArray) -> None:
        for status in msg.status:
            try:
                report = PublisherReport.from_pairs(status.name, ((kv.key, kv.value) for kv in status.values))
            except ValueError as exc:
                self.get_logger().error(f"end-of-run report refused: {exc}")
                continue
            self.ledger.on_report(report)
        self._answer(final=False)

    def _answer(self, final: bool) -> None:
        """Tell each reported node its verdict once all is taken (`final`: every reported node)."""
        changed = False
        for node, verdict in self.ledger.verdicts(self.counts).items():
            if (verdict.complete or final) and self.answered.get(node) != verdict.line():
                self.answered[node] = verdict.line()
                changed = True
        if changed:
            msg = DiagnosticArray()
            msg.header.stamp = self.get_clock().now().to_msg()
            msg.status = [DiagnosticStatus(name=n, message=line,
                                           level=DiagnosticStatus.OK if line.startswith("all") else DiagnosticStatus.WARN)
                          for n, line in sorted(self.answered.items())]
            self.taken_pub.publish(msg)

    def _pending(self) -> set[str]:
        """Reporting nodes still in the graph whose report or last messages have not come."""
        verdicts = self.ledger.verdicts(self.counts)
        return {node for node in self._reporting_nodes()
                if node not in verdicts or not verdicts[node].complete}

    def finish_steps(self) -> Iterator[float]:
        """The ordered stop: take until every reporting node's counts are in (at most END_WAIT_S);
        yields how long to spin between looks (`runtime.run_nodes`)."""
        started = time.monotonic()
        self._discover()
        while self._pending() and time.monotonic() - started < END_WAIT_S:
            yield 0.02
            self._answer(final=False)
        self.end_wait_s = time.monotonic() - started

    def _subscribe(self, topic: str, type_name: str, publishers) -> None:
        offered = bag_qos_profiles(publishers)
        self.writer.add_topic(topic, type_name, offered)
        self.counts[topic] = TopicCounts()
        profile = sel.subscription_qos(offered, self.qos_overrides.get(topic))
        # no default QoS/type event handlers: two more wait-set entities per topic at every wait,
        # and a reader the QoS keeps from a writer shows up as that writer's messages missing
        subscription = self.create_subscription(message_class(type_name), topic, _never_called,
                                                rclpy_qos(profile), raw=True, event_callbacks=_NO_EVENTS)
        taker = SerializedTaker(subscription)
        self.takers[topic] = taker
        subscription.drain = lambda: self._drain(topic, taker, DRAIN_MAX)
        self.subscriptions_by_topic[topic] = subscription
        self.get_logger().info(f"subscribed {topic} [{type_name}] "
                               f"{profile.reliability}/{profile.durability}")

    def _drain(self, topic: str, taker: SerializedTaker, limit: int) -> None:
        """Take up to `limit` queued messages of `topic`, then write them in one call."""
        counts, now_ns = self.counts[topic], self.now_ns
        is_clock = topic == contract.CLOCK and self.sim_time
        batch = []
        for data, gid, sequence, source_ns in taker.take_queued(limit):
            if is_clock:
                self.rig_now_ns = clock_ns(data)
            counts.on_received(gid, sequence)
            batch.append((data, now_ns(), source_ns, sequence % _UINT32))
        if not batch:
            return
        if len(self.answered) < len(self.ledger.reports):
            self._answer(final=False)
        try:
            counts.written += self.writer.write_many(topic, batch)
        except PartialWrite as exc:
            counts.written += exc.written
            self._report_write_failure(topic, exc, len(batch) - exc.written)
        except BagError as exc:
            self._report_write_failure(topic, exc, len(batch))

    def _report_write_failure(self, topic: str, exc: BagError, lost: int) -> None:
        """Messages that could not be written stay counted as received and not written."""
        before, self.write_failures = self.write_failures, self.write_failures + lost
        if before < 5 or before // 1000 != self.write_failures // 1000:
            self.get_logger().error(f"{topic}: message not written ({lost} of this drain, {self.write_failures} "
                                    f"so far): {exc}")

    def _own_sim_time(self) -> bool:
        """In sim time (`rig_clock`, or use_sim_time) the recorder keeps its own rig clock from the
        raw /clock messages and turns rclpy's time source off: with that second /clock reader in
        the same participant, the raw /clock subscription lost messages (153 of 5672 at ≈ 450
        /clock per second)."""
        if self.get_parameter("use_sim_time").value:
            self.set_parameters([Parameter("use_sim_time", Parameter.Type.BOOL, False)])
        elif not self.get_parameter("rig_clock").value:
            return False
        if not self.selection.selected(contract.CLOCK):
            self.create_subscription(Clock, contract.CLOCK, self._on_clock_only, CLOCK_QOS, raw=True)
        return True

    def _on_clock_only(self, data: bytes, info: dict) -> None:
        self.rig_now_ns = clock_ns(data)

    def _now_ns(self):
        """Receive-time source: the rig clock (last /clock) in sim time, else the system clock."""
        if self.sim_time:
            return lambda: self.rig_now_ns
        return time.time_ns

    def _flush_if_due(self) -> None:
        try:
            self.writer.flush_if_due()
        except BagError as exc:
            self.get_logger().error(f"flush failed: {exc}")

    def _publish_diagnostics(self) -> None:
        array_msg = DiagnosticArray()
        array_msg.header.stamp = self.get_clock().now().to_msg()
        for topic, c in sorted(self.counts.items()):
            status = DiagnosticStatus(name=f"recorder: {topic}", hardware_id=self.get_name())
            status.level = DiagnosticStatus.WARN if c.lost or c.unwritten else DiagnosticStatus.OK
            status.message = f"{c.lost} lost, {c.unwritten} not written" if c.lost or c.unwritten \
                else "ok"
            matched = self.subscriptions_by_topic[topic].get_publisher_count()
            status.values = [KeyValue(key=k, value=str(v)) for k, v in
                             (("received", c.received), ("written", c.written), ("lost", c.lost),
                              ("publishers_seen", c.publishers), ("matched_publishers", matched))]
            array_msg.status.append(status)
        self.diag_pub.publish(array_msg)

    def close(self) -> int:
        """Take what DDS still holds (at most a history's depth per topic, so that a publisher
        faster than the recorder cannot keep the close going), then close the bag with its
        counts; 0 if all received was written, else 1."""
        for topic, taker in self.takers.items():
            depth = self.subscriptions_by_topic[topic].qos_profile.depth
            self._drain(topic, taker, max(depth, DRAIN_MAX))
            taker.close()
        verdicts = self.ledger.verdicts(self.counts)
        unreported = self.ledger.unreported(self.counts, ignore=contract.END_OF_RUN_TOPICS)
        self._answer(final=True)
        self.writer.update_custom_data(accounting_custom_data(self.counts))
        self.writer.update_custom_data(published_custom_data(verdicts, unreported))
        self.writer.update_custom_data(
            {"recorder.max_unflushed_age_ms": f"{self.writer.max_unflushed_age_ns / 1e6:.1f}"})
        try:
            self.writer.close()
        except BagError as exc:
            print(f"recorder: closing the bag failed: {exc}\nrecorder: the data flushed so far is "
                  f"in {self.output}; free space and run `tbm-rig bag recover {self.output}`",
                  flush=True)
            return 1
        unwritten = sum(c.unwritten for c in self.counts.values())
        # the ROS context may already be shut down: print rather than log to /rosout
        print(f"bag closed: {self.output}\n{summary_table(self.counts)}", flush=True)
        if unwritten:
            print(f"recorder: {unwritten} messages received but not written", flush=True)
        missing = _say_missing(verdicts, unreported, self.end_wait_s)
        return 1 if unwritten or missing else 0


def _node_name(info) -> str:
    """The fully qualified name of a graph endpoint's node."""
    return info.node_namespace.rstrip("/") + "/" + info.node_name


def _say_missing(verdicts, unreported, end_wait_s: float) -> int:
    """Print the end-of-run check: what is missing (named), what was published before recording,
    which nodes did not report. The number of missing messages."""
    missing = 0
    for node, v in verdicts.items():
        for topic, n in sorted(v.missing.items()):
            if n:
                missing += n
                print(f"recorder: missing {topic}: {n} of {v.published[topic]} messages {node} "
                      "published are not in the bag", flush=True)
        for topic, n in sorted(v.before_recording.items()):
            if n:
                print(f"recorder: {topic}: published before recording: {n} ({node})", flush=True)
    for topic, nodes in unreported.items():
        print(f"recorder: {topic}: publisher(s) that did not report their counts: "
              f"{', '.join(nodes)}", flush=True)
    print(f"recorder: end of run: {len(verdicts)} nodes reported, {missing} messages missing "
          f"(ordered stop {end_wait_s:.2f} s)", flush=True)
    return missing


def _never_called(data: bytes) -> None:
    raise AssertionError("the recorder's subscriptions are drained, not called back")


def clock_ns(data: bytes) -> int:
    """Rig time (ns) of a serialized rosgraph_msgs/Clock: CDR header, int32 sec, uint32 nanosec."""
    sec, nanosec = struct.unpack_from("<iI" if data[1] & 1 else ">iI", data, 4)
    return sec * 1_000_000_000 + nanosec


def _writer_options(p: Parameters) -> dict:
    """Split and compression settings for BagWriter."""
    return {"compression": p["compression"], "max_bag_size_bytes": p["max_bag_size_bytes"],
            "max_bag_duration_ns": round(p["max_bag_duration_sec"] * 1e9)}


NODE_CLASS = RecorderNode  # a group's member (`nodes.group`): made with its own cli_args
EXECUTOR = DrainingExecutor

def main(args: list[str] | None = None) -> int:
    return run_node(RecorderNode, args, executor_factory=DrainingExecutor)


if __name__ == "__main__":
    raise SystemExit(main())

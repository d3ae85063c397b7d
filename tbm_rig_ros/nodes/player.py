"""Player node: a bag directory → its topics, raw, with the recorded timing scaled by `rate`.

    python -m tbm_rig_ros.nodes.player --ros-args -p bag:=bags/sample/bag -p rate:=5.0

Like `ros2 bag play`: messages go out in log-time order, as the recorded serialized (CDR) bytes,
each when `(log_time - first_log_time) / rate` of wall time (monotonic clock) has passed since
playback started. Pacing runs in a dedicated thread that waits on an event until the next message
(or /clock tick) is due, so a stop is immediate and no wait is longer than needed.

QoS: each topic is offered with the recorded publishers' reliability and durability (reliable /
transient-local only if every recorded publisher was), keep-last with depth max(recorded, 1000)
(the graph reports remote publishers as depth 0), keep-all if any recorded publisher was.
Deadline, lifespan and liveliness are not reproduced.

/clock: with `clock:=true` the player publishes rosgraph_msgs/Clock — at `clock_rate_hz` (wall
Hz) with the bag time playback has reached, or, with `clock_rate_hz:=0`, once before each message
with that message's log time. A bag that recorded /clock already has the rig's time: then its
/clock is played as recorded (even if `topics` leaves it out) and nothing is synthesised. Without
`clock`, a recorded /clock is played like any other topic when selected.

There is no "as fast as possible" mode: unpaced publishing overruns a reliable keep-last history
with no back-pressure and loses messages silently; `rate` (up to 100) bounds the speed instead.

`wait_for_subscribers:=N` holds playback until every played topic has N matched subscriptions,
so a recorder started alongside misses nothing at the start. At the end the player waits up to
`ack_timeout_sec` for reliable subscribers to acknowledge everything, then exits (unless `loop`).
"""

from __future__ import annotations

import threading
import time
from pathlib import Path

from rclpy.node import Node

from tbm_rig_ros import contract
from tbm_rig_ros.bag import BagError, BagReader
from tbm_rig_ros.nodes.qos import CLOCK_QOS, rclpy_qos
from tbm_rig_ros.nodes.params import Parameters, ParamSpec
from tbm_rig_ros.nodes.runtime import message_class, ns_to_stamp, run_node
from tbm_rig_ros.transport import play

_POLL_SEC = 0.05  # how often the subscriber gate looks at the graph


def _check_remaps(value: list[str]) -> None:
    play.parse_remaps(value)


SPECS = [
    ParamSpec("bag", "", "bag directory (or .mcap file) to play", read_only=True),
    ParamSpec("rate", 1.0, "bag seconds played per wall second", play.MIN_RATE, play.MAX_RATE,
              read_only=True),
    ParamSpec("loop", False, "start again at the end, until stopped", read_only=True),
    ParamSpec("start_offset_sec", 0.0, "skip this much bag time after its first message (s)",
              0.0, 1e9, read_only=True),
    ParamSpec("playback_duration_sec", 0.0, "play this much bag time (s); 0 = to the end",
              0.0, 1e9, read_only=True),
    ParamSpec("topics", [""], "bag topics to play (empty: all)", read_only=True),
    ParamSpec("remap", [""], "'FROM:=TO' pairs: publish bag topic FROM on TO",
              check=_check_remaps, read_only=True),
    ParamSpec("clock", False, "publish /clock (a recorded /clock is played instead of synthesised)",
              read_only=True),
    ParamSpec("clock_rate_hz", 40.0, "synthesised /clock rate (wall Hz); 0 = before every message",
              0.0, 1000.0, read_only=True),
    ParamSpec("wait_for_subscribers", 0, "start only when every played topic has this many "
              "matched subscriptions", 0, 1000, read_only=True),
    ParamSpec("ack_timeout_sec", 10.0, "at the end, wait this long for reliable subscribers to "
              "acknowledge everything (wall s)", 0.0, 600.0, read_only=True),
]


class PlayerNode(Node):
    def __init__(self, cli_args: list[str] | None = None) -> None:
        super().__init__("player", cli_args=cli_args)
        p = self.params = Parameters(self, SPECS)
        if not p["bag"]:
            raise SystemExit("player: parameter 'bag' (bag directory) is required")
        try:
            self.reader = BagReader(Path(p["bag"]))
        except BagError as exc:
            raise SystemExit(f"player: {exc}") from None
        try:
            self._configure(p)
        except (play.PlayError, SystemExit):
            self.reader.close()
            raise
        self.played = 0
        self._stop = threading.Event()
        self.finished = threading.Event()
        self._thread = threading.Thread(target=self._run, name="player", daemon=True)
        self._thread.start()

    def _configure(self, p: Parameters) -> None:
        bag_topics = self.reader.topics
        try:
            wanted = [t for t in p["topics"] if t]
            # an empty recorded /clock (e.g. a wall-clock run's) counts as none: synthesise it
            recorded_clock = p["clock"] and contract.CLOCK in bag_topics \
                and bag_topics[contract.CLOCK].message_count > 0
            if recorded_clock and wanted and contract.CLOCK not in wanted:
                wanted.append(contract.CLOCK)
            self.topics = play.select_topics(bag_topics, wanted)
            play.check_bag(self.reader, self.topics)
            names = play.apply_remaps(self.topics, play.parse_remaps(p["remap"]))
            self.window = play.PlayWindow.from_seconds(p["start_offset_sec"], p["playback_duration_sec"])
            self.rate = play.check_rate(p["rate"])
        except (play.PlayError, BagError) as exc:
            raise SystemExit(f"player: {exc}") from None
        self.publishers_by_topic = {}
        for topic in self.topics:
            info = bag_topics[topic]
            try:
                msg_type = message_class(info.type)
            except (ImportError, AttributeError, ValueError) as exc:
                raise SystemExit(f"player: topic {topic}: type {info.type!r} is not installed ({exc})") from None
            profile = play.playback_qos(info.offered_qos_profiles)
            self.publishers_by_topic[topic] = self.create_publisher(msg_type, names[topic],
                                                                    rclpy_qos(profile))
            self.get_logger().info(f"publishing {topic}" + (f" as {names[topic]}" if names[topic] != topic else "")
                                   + f" [{info.type}] {profile.reliability}/{profile.durability} "
                                   f"depth {profile.depth}")
        self.clock_pub = None
        self.clock_period_ns = 0
        self._next_tick_ns = 0
        if p["clock"] and not recorded_clock:
            from rosgraph_msgs.msg import Clock
            self._clock_msg = Clock()
            self.clock_pub = self.create_publisher(Clock, contract.CLOCK, CLOCK_QOS)
            hz = p["clock_rate_hz"]
            self.clock_period_ns = round(1e9 / hz) if hz > 0 else 0
            self.get_logger().info("synthesising /clock " + (f"at {hz:g} Hz" if hz > 0 else "per message"))
        elif recorded_clock:
            self.get_logger().info("playing the recorded /clock")

    # --- the playback thread ---------------------------------------------------------------

    def _run(self) -> None:
        try:
            if not self._wait_for_subscribers():
                return
            while self._play_once() and self.params["loop"]:
                pass
            if not self._stop.is_set():
                self._wait_acked()
                self.get_logger().info(f"finished: {self.played} messages played")
        except BagError as exc:  # damage or a payload not matching its schema, met while playing
            if not self._stop.is_set():
                self.get_logger().error(f"playback stopped: {exc}")
        except Exception as exc:  # noqa: BLE001 - reported, then the node stops
            if not self._stop.is_set():
                self.get_logger().error(f"playback failed: {exc!r}")
        finally:
            self.finished.set()
            if not self._stop.is_set():
                self.context.try_shutdown()  # ends the executor's spin: the process exits

    def _played_publishers(self):
        yield from self.publishers_by_topic.values()
        if self.clock_pub is not None:
            yield self.clock_pub

    def _wait_for_subscribers(self) -> bool:
        needed = self.params["wait_for_subscribers"]
        if needed == 0:
            return True
        self.get_logger().info(f"waiting for {needed} subscriber(s) on each played topic")
        while any(pub.get_subscription_count() < needed for pub in self._played_publishers()):
            if self._stop.wait(_POLL_SEC):
                return False
        self.get_logger().info("subscribers matched")
        return True

    def _play_once(self) -> bool:
        """One pass over the window; False if stopped."""
        start_ns = self.reader.metadata.starting_time_ns
        messages = play.window_messages(play.checked_messages(self.reader, self.topics), start_ns,
                                        self.window)
        self.get_logger().info(f"playing {self.topics} at rate {self.rate:g}")
        first_log_ns = t0 = None
        for msg in messages:
            if t0 is None:
                first_log_ns, t0 = msg.log_time_ns, time.monotonic_ns()
                self._next_tick_ns = t0
            due = t0 + play.wall_offset_ns(msg.log_time_ns, first_log_ns, self.rate)
            if not self._wait_until(due, t0, first_log_ns):
                return False
            if self.clock_pub is not None and self.clock_period_ns == 0:
                self._publish_clock(msg.log_time_ns)
            self.publishers_by_topic[msg.topic].publish(msg.data)
            self.played += 1
        return not self._stop.is_set()

    def _wait_until(self, due_ns: int, t0: int, first_log_ns: int) -> bool:
        """Wait until monotonic time `due_ns`, publishing synthesised /clock ticks meanwhile."""
        while True:
            now = time.monotonic_ns()
            if self.clock_period_ns:
                while self._next_tick_ns <= now:
                    self._publish_clock(play.bag_time_ns(now - t0, first_log_ns, self.rate))
                    self._next_tick_ns += self.clock_period_ns
                wake = min(due_ns, self._next_tick_ns)
            else:
                wake = due_ns
            if now >= due_ns:
                return not self._stop.is_set()
            if self._stop.wait((wake - now) / 1e9):
                return False

    def _publish_clock(self, bag_time_ns: int) -> None:
        ns_to_stamp(bag_time_ns, self._clock_msg.clock)
        self.clock_pub.publish(self._clock_msg)

    def _wait_acked(self) -> None:
        timeout = self.params["ack_timeout_sec"]
        played = dict(self.publishers_by_topic, **({contract.CLOCK: self.clock_pub} if self.clock_pub else {}))
        for topic, pub in played.items():
            if not pub.wait_for_all_acked(_duration(timeout)):
                self.get_logger().warning(f"{topic}: not every subscriber acknowledged within {timeout:g} s")

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=5)
        self.reader.close()
        # the ROS context may already be shut down: print rather than log to /rosout
        print(f"player stopped: {self.played} messages played", flush=True)


def _duration(seconds: float):
    from rclpy.duration import Duration
    return Duration(nanoseconds=round(seconds * 1e9))


NODE_CLASS = PlayerNode  # a group's member (`nodes.group`): made with its own cli_args

def main(args: list[str] | None = None) -> int:
    return run_node(PlayerNode, args)


if __name__ == "__main__":
    raise SystemExit(main())

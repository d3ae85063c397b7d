"""Live bridge node: the rig's topics over the Foxglove WebSocket protocol (Foxglove, Lichtblick).

    tbm-rig-bridge --ros-args -p port:=8765 -p host:=127.0.0.1 -p topics:="[/rig/plc/state]"

Serves what foxglove_bridge would: one channel per ROS topic (`transport.bridge.channel_spec`:
``cdr`` payloads, ``pkg/msg/Type`` ``ros2msg`` schemas with every dependency), the raw CDR bytes
of a ``raw=True`` subscription as the payload and the node clock's time (rig time in sim-time
graphs) in integer ns as the log time. Topics are found, and dropped, every
``discovery_period_sec`` (only topics with a publisher); with ``topics`` empty the rig's topics of
`tbm_rig_ros.contract` are served, ``{name}`` standing for any node's name.

A ROS subscription exists only while at least one client watches its channel. The SDK calls
the listener on its own threads: the listener only queues the event and triggers a guard
condition, and the node applies the events on its executor's thread, in their order.

Executor: SingleThreadedExecutor, as the recorder's (rclpy Jazzy's EventsExecutor did not fire
timers). SIGINT/SIGTERM end the spin (`runtime.run_node`); `close()` stops the server.
"""

from __future__ import annotations

import queue
from typing import Any

import foxglove
from rclpy.clock import Clock as RclClock
from rclpy.clock_type import ClockType
from rclpy.executors import SingleThreadedExecutor
from rclpy.node import Node

from tbm_rig_ros import contract
from tbm_rig_ros.nodes.params import Parameters, ParamSpec
from tbm_rig_ros.nodes.qos import bag_qos_profiles, rclpy_qos
from tbm_rig_ros.nodes.runtime import message_class, run_node
from tbm_rig_ros.transport import bridge as rules
from tbm_rig_ros.transport.selection import subscription_qos

RIG_TOPICS = tuple(topic.name for topic in contract.TOPICS.values() if topic.name not in contract.END_OF_RUN_TOPICS)
RIG_TOPICS += tuple("/{name}" + t for t in RIG_TOPICS if t.startswith(contract.RIG_ROOT))
"""What the bridge serves when `topics` is empty: every topic of the contract, ``{name}`` any node,
for the rig at the root and for every rig in a namespace of one segment (``tbm-rig up --rigs N``:
``/cutter_07/rig/plc/state``)."""


def _check_topics(topics: list[str]) -> None:
    rules.TopicFilter(tuple(t for t in topics if t))


SPECS = [
    ParamSpec("port", rules.DEFAULT_PORT, "WebSocket port (0: pick a free one, logged)", 0, 65535,
              read_only=True),
    ParamSpec("host", rules.DEFAULT_HOST, "address to listen on: 127.0.0.1 this machine only, 0.0.0.0 "
              "every interface (no authentication: trusted networks only)", check=rules.check_host,
              read_only=True),
    ParamSpec("topics", [""], "topics to serve ({name}: any node's name); empty: the rig's topics",
              check=_check_topics, read_only=True),
    ParamSpec("discovery_period_sec", 0.5, "how often to look for new and vanished topics (wall s)",
              0.05, 60.0),
    ParamSpec("message_backlog_size", 1024, "messages queued per client before the oldest are dropped",
              16, 1_000_000, read_only=True),
]


class _Listener:
    """The SDK's ServerListener: hands every (un)subscribe to the node's thread."""

    def __init__(self, events: queue.SimpleQueue, wake: Any) -> None:
        self._events = events
        self._wake = wake

    def on_subscribe(self, client: Any, channel: Any) -> None:
        self._hand_over("watch", channel.id, client.id)

    def on_unsubscribe(self, client: Any, channel: Any) -> None:
        self._hand_over("unwatch", channel.id, client.id)

    def _hand_over(self, kind: str, channel_id: int, client_id: int) -> None:
        self._events.put((kind, channel_id, client_id))
        try:
            self._wake.trigger()
        except Exception:  # noqa: BLE001 - the node is closing; nothing left to wake
            pass


class BridgeNode(Node):
    def __init__(self, cli_args: list[str] | None = None) -> None:
        super().__init__("bridge", cli_args=cli_args)
        p = self.params = Parameters(self, SPECS)
        self.topics = rules.TopicFilter.of(p["topics"], RIG_TOPICS)
        self.sdk_context = foxglove.Context()
        self.events: queue.SimpleQueue = queue.SimpleQueue()
        self.watchers = rules.Watchers()
        self.channels: dict[str, Any] = {}  # topic → foxglove.Channel
        self.types: dict[str, str] = {}  # topic → type name
        self.topic_of: dict[int, str] = {}  # channel id → topic
        self.subscribed: dict[str, Any] = {}  # topic → rclpy subscription, while watched
        self.forwarded: dict[str, int] = {}
        self.unservable: set[tuple[str, str]] = set()
        self._wake = self.create_guard_condition(self._apply_events)
        self.server = self._start_server(p)
        self.get_logger().info(f"serving {', '.join(self.topics.names)} on "
                               f"ws://{p['host']}:{self.server.port} (subprotocol foxglove.sdk.v1)")
        wall = RclClock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(p["discovery_period_sec"], self._discover, clock=wall)
        self._discover()

    def _start_server(self, p: Parameters):
        try:
            return foxglove.start_server(
                name=f"tbm-rig {self.get_fully_qualified_name()}", host=p["host"], port=p["port"],
                server_listener=_Listener(self.events, self._wake), context=self.sdk_context,
                message_backlog_size=p["message_backlog_size"])
        except Exception as exc:  # noqa: BLE001 - the SDK raises its own error types
            raise SystemExit(f"bridge: cannot listen on {p['host']}:{p['port']}: {exc}") from None

    @property
    def port(self) -> int:
        return int(self.server.port)

    def _discover(self) -> None:
        present = {topic: type_name for topic, type_name in self.topics.serve(self.get_topic_names_and_types()).items()
                   if self.count_publishers(topic) > 0}
        for topic, type_name in present.items():
            if topic not in self.channels:
                self._advertise(topic, type_name)
        for topic in [t for t in self.channels if t not in present or present[t] != self.types[t]]:
            self._withdraw(topic)

    def _advertise(self, topic: str, type_name: str) -> None:
        try:
            spec = rules.channel_spec(topic, type_name)
        except rules.BridgeError as exc:
            if (topic, type_name) not in self.unservable:
                self.unservable.add((topic, type_name))
                self.get_logger().error(str(exc))
            return
        schema = foxglove.Schema(name=spec.schema_name, encoding=spec.schema_encoding, data=spec.schema_data)
        channel = foxglove.Channel(topic, message_encoding=spec.message_encoding, schema=schema,
                                   context=self.sdk_context)
        self.channels[topic], self.types[topic] = channel, type_name
        self.topic_of[channel.id()] = topic
        self.get_logger().info(f"advertised {topic} [{spec.schema_name}] as channel {channel.id()}")

    def _withdraw(self, topic: str) -> None:
        channel = self.channels.pop(topic)
        del self.types[topic]
        self.topic_of.pop(channel.id(), None)
        self.watchers.forget(channel.id())
        self._unsubscribe(topic)
        channel.close()
        self.get_logger().info(f"withdrew {topic}: no publisher left")

    def _apply_events(self) -> None:
        while True:
            try:
                kind, channel_id, client_id = self.events.get_nowait()
            except queue.Empty:
                return
            topic = self.topic_of.get(channel_id)
            if topic is None:
                continue
            if kind == "watch" and self.watchers.watch(channel_id, client_id):
                self._subscribe(topic)
            elif kind == "unwatch" and self.watchers.unwatch(channel_id, client_id):
                self._unsubscribe(topic)

    def _subscribe(self, topic: str) -> None:
        type_name, channel = self.types[topic], self.channels[topic]
        profile = subscription_qos(bag_qos_profiles(self.get_publishers_info_by_topic(topic)))
        clock = self.get_clock()
        self.forwarded.setdefault(topic, 0)

        def forward(data: bytes) -> None:
            channel.log(data, log_time=clock.now().nanoseconds)
            self.forwarded[topic] += 1
        self.subscribed[topic] = self.create_subscription(message_class(type_name), topic, forward,
                                                          rclpy_qos(profile), raw=True)
        self.get_logger().info(f"watched: subscribed {topic} {profile.reliability}/{profile.durability}")

    def _unsubscribe(self, topic: str) -> None:
        subscription = self.subscribed.pop(topic, None)
        if subscription is not None:
            self.destroy_subscription(subscription)
            self.get_logger().info(f"no longer watched: unsubscribed {topic}")

    def close(self) -> int:
        """Stop the server (clients are disconnected) and close every channel."""
        self.server.stop()
        for channel in self.channels.values():
            channel.close()
        counts = ", ".join(f"{topic} {n}" for topic, n in sorted(self.forwarded.items())) or "nothing"
        print(f"bridge stopped; messages forwarded: {counts}", flush=True)
        return 0


NODE_CLASS = BridgeNode  # a group's member (`nodes.group`): made with its own cli_args
EXECUTOR = SingleThreadedExecutor

def main(args: list[str] | None = None) -> int:
    return run_node(BridgeNode, args, executor_factory=SingleThreadedExecutor)


if __name__ == "__main__":
    raise SystemExit(main())

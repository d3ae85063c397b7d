"""Process entry for our nodes: init with the command line's `--ros-args`, spin, close cleanly.

Signals. rclpy's own handlers shut the context down and then chain to Python's SIGINT handler,
which raises KeyboardInterrupt at whatever line runs next: inside a subscription callback, between
a bag write and its count, or inside a flush. Our nodes therefore install no rclpy handler. A
SIGINT or SIGTERM only sets a stop flag, which the spin loop reads between callbacks (at least
every SPIN_SLICE_S: Python runs a signal handler only once the executor's wait returns), so a
callback always runs to its end. Then the node's
`close()` runs (the recorder drains and finalises its bag) and the process exits with
`close()`'s code. A second signal during close is ignored: close is short and must finish.

Executor. rclpy's SingleThreadedExecutor rebuilds its wait set in Python on every spin: measured
on the temperature test, 50-70 % of each node's CPU went there, and the PLC-simulator round trip
took 2.7 ms. Nodes therefore spin rclpy's EventsExecutor (`rclpy.experimental`, C++ dispatch;
the same programme then ran 2.3x faster with identical payloads), except the recorder (it
drains its subscriptions itself through the wait-set executor's hooks) and the PLC (under CI
load its services left calls from a fresh client unanswered; its e-stop must answer).
"""

from __future__ import annotations

import signal
import sys
import time
from typing import Callable, Protocol

import rclpy
from rclpy.duration import Duration
from rclpy.executors import Executor, ExternalShutdownException
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

SPIN_SLICE_S = 0.1  # longest wait before the spin loop looks at the stop flag again


class ClosableNode(Protocol):
    def close(self) -> int | None: ...


class StopFlag:
    """Set by SIGINT/SIGTERM; the spin loop ends between callbacks once it is set."""

    def __init__(self) -> None:
        self.signal_number: int | None = None

    def install(self) -> None:
        for number in (signal.SIGINT, signal.SIGTERM):
            signal.signal(number, self._on_signal)

    def _on_signal(self, number: int, _frame: object) -> None:
        self.signal_number = number

    @property
    def set(self) -> bool:
        return self.signal_number is not None


def events_executor() -> Executor:
    from rclpy.experimental import EventsExecutor
    return EventsExecutor()


def run_node(factory: Callable[[], Node], args: list[str] | None = None,
             executor_factory: Callable[[], Executor] = events_executor) -> int:
    """Create the node from `factory` and spin it until SIGINT/SIGTERM; then call its `close()`.

    `args` defaults to `sys.argv`; `--ros-args ...` is parsed by rcl exactly as `ros2 run` does.
    Returns `close()`'s exit code (0 when it returns None).
    """
    stop = StopFlag()
    stop.install()
    rclpy.init(args=sys.argv if args is None else args,
               signal_handler_options=SignalHandlerOptions.NO)
    node = executor = None
    code = 0
    try:
        node = factory()
        if not stop.set:
            executor = executor_factory()
            _spin(node, executor, stop)
    except ExternalShutdownException:
        pass
    finally:
        code = _close(node)
        if executor is not None:  # else its __del__ meets a shut-down context at exit
            executor.shutdown()
        rclpy.try_shutdown()
    return code


def _spin(node: Node, executor: Executor, stop: StopFlag) -> None:
    executor.add_node(node)
    node.get_logger().info("ready")
    while not stop.set and rclpy.ok():
        executor.spin_once(timeout_sec=SPIN_SLICE_S)


def _close(node: Node | None) -> int:
    if node is None:
        return 0
    for number in (signal.SIGINT, signal.SIGTERM):
        signal.signal(number, signal.SIG_IGN)
    close = getattr(node, "close", None)
    code = close() if close is not None else None
    _finish_publishing(node)
    node.destroy_node()
    return int(code or 0)


class Counted:
    """A publisher that counts what it publishes: at shutdown `run_node` logs one line per
    counted publisher, ``published /rig/plc/state: 1234 messages`` (`PUBLISHED_LINE`), so that a
    recording can be checked against what was sent. Sequence gaps cannot show a lost tail (a
    stream that stalls and never resumes has none); this count can."""

    def __init__(self, publisher) -> None:
        self._publisher = publisher
        self.count = 0
        _COUNTED.append(self)

    def publish(self, msg) -> None:
        self._publisher.publish(msg)
        self.count += 1

    def __getattr__(self, name: str):
        return getattr(self._publisher, name)


_COUNTED: list[Counted] = []
PUBLISHED_LINE = "published {topic}: {count} messages"
ACK_WAIT_S = 1.0
"""At shutdown, how long a node waits in all for the reliable readers of its counted publishers
to acknowledge what it sent (`Publisher.wait_for_all_acked`), well below the launcher's 5 s SIGINT
grace. Without the wait the last messages published before the node stops can die with its
DataWriter. It narrows, but does not close, a loss seen in tests/system/test_many_rigs.py runs on
a loaded machine: with the publishers stopped before the recorder, the bag held 2–71 fewer
messages of a topic than its publisher logged, with every message acknowledged and no gap (a
lost tail leaves none). The cause is not found (README: Many rigs)."""


def _finish_publishing(node: Node) -> None:
    """Wait for each counted publisher's readers to acknowledge, then log its count."""
    deadline = time.monotonic() + ACK_WAIT_S
    for publisher in _COUNTED:
        try:
            left_s = max(0.0, deadline - time.monotonic())
            acked = publisher.wait_for_all_acked(Duration(nanoseconds=int(left_s * 1e9)))
        except Exception:  # noqa: BLE001 - the context is already shut down: nothing to wait for
            acked = False
        line = PUBLISHED_LINE.format(topic=publisher.topic_name, count=publisher.count)
        node.get_logger().info(line if acked else f"{line} (not all acknowledged within {ACK_WAIT_S:g} s: the last may be lost)")


def stamp_to_ns(stamp) -> int:
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def ns_to_stamp(stamp_ns: int, stamp) -> None:
    """Write integer nanoseconds into a builtin_interfaces/Time in place."""
    stamp.sec, stamp.nanosec = divmod(int(stamp_ns), 1_000_000_000)


def message_class(type_name: str):
    """The Python class of a ROS type named `pkg/msg/Type` (or `pkg/Type`)."""
    import importlib
    parts = type_name.split("/")
    if len(parts) == 2:
        parts = [parts[0], "msg", parts[1]]
    package, kind, name = parts
    return getattr(importlib.import_module(f"{package}.{kind}"), name)

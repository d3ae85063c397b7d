"""Process entry for our nodes: init with the command line's `--ros-args`, spin, close cleanly.

Signals. rclpy's own handlers shut the context down and then chain to Python's SIGINT handler,
which raises KeyboardInterrupt at whatever line runs next: inside a subscription callback, between
a bag write and its count, or inside a flush. Our nodes therefore install no rclpy handler. A
SIGINT or SIGTERM only sets a stop flag, which the spin loop reads between callbacks (at least
every SPIN_SLICE_S: Python runs a signal handler only once the executor's wait returns), so a
callback always runs to its end. Then comes the ordered stop (`nodes.publications`: the
counted publishers stop, report their counts and wait for the recorder's answer; the recorder
waits for every report and last sequence), the node's `close()` (the recorder finalises its
bag) and the process exits with `close()`'s code. A second signal during the stop or close is
ignored: both are bounded and must finish.

Executor. rclpy's SingleThreadedExecutor rebuilds its wait set in Python on every spin: measured
on the temperature test, 50-70 % of each node's CPU went there, and the PLC-simulator round trip
took 2.7 ms. Nodes therefore spin rclpy's EventsExecutor (`rclpy.experimental`, C++ dispatch;
the same programme then ran 2.3x faster with identical payloads), except the recorder (it
drains its subscriptions itself through the wait-set executor's hooks). The PLC moved to it too
once its replies could no longer be lost (`nodes.replies`): 0.22 against 0.51 ms of CPU per
tick (`benchmarks/plc_executor.py`).
"""

from __future__ import annotations

import signal
import sys
from typing import Callable, Protocol

import rclpy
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
        _ignore_signals()
        _finish(node, executor)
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


def _ignore_signals() -> None:
    """From the stop on: the ordered stop and close are bounded and must finish."""
    for number in (signal.SIGINT, signal.SIGTERM):
        signal.signal(number, signal.SIG_IGN)


class Finishing(Protocol):
    def finish(self, spin_once: Callable[[float], None]) -> None: ...


def _finish(node: Node | None, executor: Executor | None) -> None:
    """The ordered stop (`nodes.publications`): the node's counted publishers, then the node
    itself (the recorder), each with `spin_once(timeout_s)` to keep serving while they wait."""
    if node is None or executor is None:
        return

    def spin_once(timeout_s: float) -> None:
        executor.spin_once(timeout_sec=timeout_s)

    parts: list[Finishing] = [p for p in (getattr(node, "publications", None), node)
                              if callable(getattr(p, "finish", None))]
    for part in parts:
        try:
            part.finish(spin_once)
        except ExternalShutdownException:
            return


def _close(node: Node | None) -> int:
    if node is None:
        return 0
    close = getattr(node, "close", None)
    code = close() if close is not None else None
    node.destroy_node()
    return int(code or 0)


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

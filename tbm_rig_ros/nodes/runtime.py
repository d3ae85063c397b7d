"""Process entry for our nodes: init with the command line's `--ros-args`, spin, close cleanly.

One node per process (`run_node`), or several on one executor (`run_nodes`, a group of the graph:
`nodes.group`), each with its own `--ros-args`; signals, the ordered stop and `close()` are the
same for one node and for all the nodes of a process together.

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

import contextlib
import io
import signal
import sys
import traceback
from dataclasses import dataclass
from typing import Callable, Iterator, Protocol

import rclpy
from rclpy.executors import Executor, ExternalShutdownException
from rclpy.node import Node
from rclpy.signals import SignalHandlerOptions

from tbm_rig_ros import contract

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


@dataclass(frozen=True)
class Member:
    """One node of a process: its label (for messages) and how to make it. ``cli_args`` are
    the node's own ``--ros-args`` (in a group); None: the process's command line (alone)."""

    label: str
    factory: Callable[..., Node]
    cli_args: tuple[str, ...] | None = None

    def make(self) -> Node:
        if self.cli_args is None:
            return self.factory()
        return self.factory(cli_args=list(self.cli_args))


class MemberError(Exception):
    """A node of a group raised; the group stops, and this names the node (`label`)."""

    def __init__(self, message: str, label: str | None) -> None:
        super().__init__(message)
        self.label = label


def run_node(factory: Callable[[], Node], args: list[str] | None = None,
             executor_factory: Callable[[], Executor] = events_executor) -> int:
    """Create the node from `factory` and spin it until SIGINT/SIGTERM; then call its `close()`.

    `args` defaults to `sys.argv`; `--ros-args ...` is parsed by rcl exactly as `ros2 run` does.
    Returns `close()`'s exit code (0 when it returns None). An exception a callback raises ends
    the process with it, after the ordered stop and `close()`.
    """
    codes = run_nodes([Member("", factory)], sys.argv if args is None else args, executor_factory)
    return codes[""]


def run_nodes(members: list[Member], args: list[str], executor_factory: Callable[[], Executor],
              group: str | None = None) -> dict[str, int]:
    """Create every member and spin them all on one executor until SIGINT/SIGTERM; then the
    ordered stop of all of them together and each one's `close()`. {label: exit code}.

    In a `group`, a node that raises (made or in a callback) stops the group: `MemberError`
    naming it, after the others' ordered stop and close. Alone, the exception itself."""
    stop = StopFlag()
    stop.install()
    rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    nodes: dict[str, Node] = {}
    executor = None
    failure: BaseException | None = None
    try:
        for member in members:
            if stop.set:
                break
            nodes[member.label] = _make(member, group)
        if not stop.set:
            executor = executor_factory()
            _spin(nodes, executor, stop)
    except ExternalShutdownException:
        pass
    except (Exception, SystemExit) as exc:
        failure = exc if group is None else _member_error(exc, nodes, group)
    finally:
        _ignore_signals()
        _finish(nodes, executor)
        codes = {label: _close(node, label if group else None) for label, node in nodes.items()}
        if executor is not None:  # else its __del__ meets a shut-down context at exit
            executor.shutdown()
        rclpy.try_shutdown()
    if failure is not None and group is None:
        raise failure
    if isinstance(failure, MemberError):
        _report(failure, codes, group)
    return codes


def _report(failure: MemberError, codes: dict[str, int], group: str | None) -> None:
    """The failed node's traceback and the line naming it; its exit code 1."""
    cause = failure.__cause__ or failure.__context__
    if cause is not None and not isinstance(cause, SystemExit):
        traceback.print_exception(cause, file=sys.stderr)
    print(str(failure), file=sys.stderr, flush=True)
    codes[failure.label or str(group)] = 1


def _make(member: Member, group: str | None) -> Node:
    try:
        return member.make()
    except (Exception, SystemExit) as exc:
        if group is None:
            raise
        raise MemberError(f"group {group!r}: node {member.label!r} failed to start: "
                          f"{_describe(exc)}; stopping the group", member.label) from exc


def _member_error(exc: BaseException, nodes: dict[str, Node], group: str) -> MemberError:
    if isinstance(exc, MemberError):
        return exc
    label = raising_node(exc, nodes)
    who = f"node {label!r}" if label else "a node (see the traceback above)"
    error = MemberError(f"group {group!r}: {who} raised {_describe(exc)}; stopping the group", label)
    error.__cause__ = exc
    return error


def raising_node(exc: BaseException, nodes: dict[str, Node]) -> str | None:
    """The label of the node whose code raised `exc`: the innermost frame of its traceback whose
    `self` is one of `nodes`, or holds one (as `_node` or `node`: a node's helpers)."""
    by_id = {id(node): label for label, node in nodes.items()}
    found = None
    tb = exc.__traceback__
    while tb is not None:
        owner = tb.tb_frame.f_locals.get("self")
        for candidate in (owner, getattr(owner, "_node", None), getattr(owner, "node", None)):
            found = by_id.get(id(candidate), found) if candidate is not None else found
        tb = tb.tb_next
    return found


def _describe(exc: BaseException) -> str:
    if isinstance(exc, SystemExit):
        return f"SystemExit({exc.code!r})"
    return f"{type(exc).__name__}: {exc}"


def _spin(nodes: dict[str, Node], executor: Executor, stop: StopFlag) -> None:
    for node in nodes.values():
        executor.add_node(node)
    for node in nodes.values():
        node.get_logger().info("ready")
    while not stop.set and rclpy.ok():
        executor.spin_once(timeout_sec=SPIN_SLICE_S)


def _ignore_signals() -> None:
    """From the stop on: the ordered stop and close are bounded and must finish."""
    for number in (signal.SIGINT, signal.SIGTERM):
        signal.signal(number, signal.SIG_IGN)


class Finishing(Protocol):
    def finish_steps(self) -> Iterator[float]: ...


def _finish(nodes: dict[str, Node], executor: Executor | None) -> None:
    """The ordered stop (`nodes.publications`) of every node of the process at once: each node's
    counted publishers and the node itself (the recorder) are generators that yield how long to
    spin while they wait; they advance together, so a recorder in the same process answers the
    reports of its neighbours while they wait for it."""
    if executor is None:
        return
    parts: list[Finishing] = [p for node in nodes.values()
                              for p in (getattr(node, "publications", None), node)
                              if callable(getattr(p, "finish_steps", None))]
    steps = [part.finish_steps() for part in parts]
    try:
        while steps:
            waits = []
            for step in list(steps):
                try:
                    waits.append(next(step))
                except StopIteration:
                    steps.remove(step)
            if waits:
                executor.spin_once(timeout_sec=min(waits))
    except ExternalShutdownException:
        return


def _close(node: Node, label: str | None) -> int:
    """The node's `close()` (its lines marked as the node's, in a group) and its exit code."""
    close = getattr(node, "close", None)
    with _lines_of(label):
        code = close() if close is not None else None
    node.destroy_node()
    return int(code or 0)


@contextlib.contextmanager
def _lines_of(label: str | None) -> Iterator[None]:
    """In a group, each line printed meanwhile starts with `contract.GROUP_MEMBER_LINE`."""
    if label is None:
        yield
        return
    with contextlib.redirect_stdout(_Marked(sys.stdout, contract.GROUP_MEMBER_LINE.format(label=label))):
        yield


class _Marked(io.TextIOBase):
    """A text stream that starts each line it passes on with `mark`."""

    def __init__(self, stream, mark: str) -> None:
        self._stream, self._mark, self._at_start = stream, mark, True

    def write(self, text: str) -> int:
        for piece in text.splitlines(keepends=True):
            self._stream.write((self._mark if self._at_start else "") + piece)
            self._at_start = piece.endswith("\n")
        return len(text)

    def flush(self) -> None:
        self._stream.flush()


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

"""Start a graph's nodes as processes, supervise them, and stop them with escalating signals.

Supervision runs in background threads from ``start()`` on, whether or not anyone is in
``wait()``:

- a required node that exits non-zero (or is killed) on its own shuts the graph down and makes
  the result 1: ``[launcher] required node 'plc' died (exit code -9); shutting down``;
- a node that is not required is reported when it exits and, with ``respawn``, started again
  after ``respawn_delay_s``;
- an exit after we signalled the node (``stop``, ``shutdown``, ``interrupt``) is never a failure.

Stopping sends SIGINT to the node's process group, then SIGTERM after ``sigint_grace_s``, then
SIGKILL after ``sigterm_grace_s``. Every child is reaped before ``shutdown()`` returns. SIGINT
goes to every node at once: the ordered end of a run (`transport.end_of_run`) is between the
nodes, and bounded below the SIGINT grace.

In a graph with a recorder every publishing node gets its start gate (`launch.gates`).

A group of nodes (``group:`` in the graph) is one process (`nodes.group`), supervised like one
node: it is required if any of its nodes is, and never respawns. Every name the launcher takes
(``poll``, ``output``, ``pid``, ``stop``) is still a node's label; the answer is its group's
process, its own output lines (routed by the logger name rcutils prints) and its own exit code
(the group's last line, `contract.GROUP_EXIT_MARKER`). Stopping one node of a group stops the
group.
"""
from __future__ import annotations

import os
import signal
import sys
import threading
import time
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from enum import Enum, auto
from functools import partial
from types import TracebackType
from typing import TextIO

from .errors import LaunchError, NodeStartError
from .gates import with_start_gates
from .graph import GraphSpec, NodeSpec
from .output import PrefixedSink, Tail
from .process import NodeProcess
from .units import GroupLines, Unit, unit_command, units

OUTPUT_LINES = 200  # lines kept per node for output()
KILL_WAIT_S = 5.0  # after SIGKILL only a process stuck in the kernel takes longer
JOIN_TIMEOUT_S = 2.0  # output held open by an escaped grandchild is abandoned after this
# Blocking waits wake this often: a signal that the kernel hands to another thread runs its
# Python handler (or KeyboardInterrupt) only once the main thread wakes up.
SIGNAL_TICK_S = 0.05
LAUNCHER_PREFIX = "launcher"


class Phase(Enum):
    IDLE = auto()  # constructed, nothing started
    RUNNING = auto()  # supervising
    STOPPING = auto()  # shutdown in progress
    DONE = auto()  # every process reaped


@dataclass(frozen=True)
class _Stage:
    signal: signal.Signals
    grace_s: float


class _Node:
    """Supervision state of one process (a node or a group) across its incarnations; guarded by
    the launcher's lock."""

    def __init__(self, spec: Unit, argv: list[str], env: dict[str, str]) -> None:
        self.spec = spec
        self.argv = argv
        self.env = env
        self.lines = GroupLines(spec)
        self.tails = {label: Tail(OUTPUT_LINES) for label in self.lines.labels}
        self.process: NodeProcess | None = None
        self.processes: list[NodeProcess] = []  # incarnations whose threads may still run
        self.running = False
        self.returncode: int | None = None
        self.stopping = False  # we asked it to stop: its exit is neither failure nor respawned
        self.signal_level = -1  # highest stage signalled to the current incarnation
        self.respawn_timer: threading.Timer | None = None


def node_env(
    base: Mapping[str, str], graph: GraphSpec, spec: NodeSpec, colour: bool = False
) -> dict[str, str]:
    """``base`` + graph env + node env (+ the graph's ``domain_id`` as ROS_DOMAIN_ID), with
    unbuffered Python output so lines arrive promptly."""
    env = {**base, **graph.env, **spec.env}
    if graph.domain_id is not None:
        env["ROS_DOMAIN_ID"] = str(graph.domain_id)
    env.setdefault("PYTHONUNBUFFERED", "1")
    if colour:  # rcutils sees a pipe, not our terminal
        env.setdefault("RCUTILS_COLORIZED_OUTPUT", "1")
    return env


class Launcher:
    """Runs every node of ``graph`` as its own process; use as a context manager."""

    def __init__(
        self,
        graph: GraphSpec,
        *,
        sink: TextIO | None = None,
        env: Mapping[str, str] | None = None,
        sigint_grace_s: float = 5.0,
        sigterm_grace_s: float = 3.0,
    ) -> None:
        graph = with_start_gates(graph)
        grace = {"sigint_grace_s": sigint_grace_s, "sigterm_grace_s": sigterm_grace_s}
        for arg, value in grace.items():
            if not 0 <= value < float("inf"):
                raise ValueError(f"{arg} must be a finite number of seconds >= 0, got {value!r}")
        self.graph = graph
        self._sink = PrefixedSink(sys.stdout if sink is None else sink,
                                  (*graph.node_names, *graph.groups))
        base = dict(os.environ if env is None else env)
        self._nodes = {
            unit.label: _Node(unit, unit_command(unit, graph),
                              node_env(base, graph, unit.members[0], self._sink.colour))
            for unit in units(graph)
        }
        self._unit_of = {m.label: unit for unit in self._nodes.values() for m in unit.spec.members}
        self._stages = (
            _Stage(signal.SIGINT, sigint_grace_s),
            _Stage(signal.SIGTERM, sigterm_grace_s),
            _Stage(signal.SIGKILL, KILL_WAIT_S),
        )
        self._cond = threading.Condition()
        self._phase = Phase.IDLE
        self._failure: str | None = None
        self._escalation = 0  # stage the shutdown was pushed to by repeated interrupt()
        self._shutdown_thread: threading.Thread | None = None

    # -- lifecycle ---------------------------------------------------------------------------

    def __enter__(self) -> Launcher:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.shutdown()

    def start(self) -> None:
        """Start every node; ``NodeStartError`` (after stopping the others) if one cannot start;
        ``LaunchError`` if called twice."""
        with self._cond:
            if self._phase is not Phase.IDLE:
                raise LaunchError(f"start() called on a launcher that is {self._phase.name}")
            self._phase = Phase.RUNNING
            error = self._spawn_all()
        if error is not None:
            self._say(f"{error}; shutting down")
            self.shutdown()
            raise error

    def wait(self, timeout_s: float | None = None) -> int:
        """Block until every process has exited (or a required node failed and the rest were
        stopped); the result code. ``TimeoutError`` if still running after ``timeout_s``."""
        with self._cond:
            if self._phase is Phase.IDLE:
                raise LaunchError("wait() called before start()")
            if not self._wait_for(self._settled, timeout_s):
                raise TimeoutError(f"graph {self.graph.name!r} still running after {timeout_s} s")
            if self._phase is Phase.RUNNING:  # everything exited on its own
                self._phase = Phase.DONE
            thread = self._shutdown_thread
        if thread is not None:
            _join_ticking(thread)
        self._join(self._nodes.values())
        return self.result

    def shutdown(self) -> int:
        """Stop every node (SIGINT, SIGTERM, SIGKILL), reap them all; idempotent. The result."""
        with self._cond:
            if self._phase is Phase.IDLE:
                self._phase = Phase.DONE
            self._begin_shutdown()
            thread = self._shutdown_thread
        if thread is not None and thread is not threading.current_thread():
            _join_ticking(thread)
        return self.result

    def interrupt(self, reason: str = "interrupted") -> None:
        """Ctrl-C semantics, without blocking: the first call starts a shutdown in the
        background, the second sends SIGTERM at once, the third SIGKILL."""
        with self._cond:
            if self._phase is Phase.IDLE:
                self._phase = Phase.DONE
            elif self._phase is Phase.RUNNING:
                self._say(f"{reason}; stopping all nodes (again to escalate)")
                self._begin_shutdown()
            elif self._phase is Phase.STOPPING:
                self._escalation = min(self._escalation + 1, len(self._stages) - 1)
                sig = self._stages[self._escalation].signal
                self._say(f"{reason} again; escalating to {sig.name}")
                self._cond.notify_all()

    def stop(self, name: str) -> int | None:
        """Stop one node with the same escalation; it is not respawned. Its exit code."""
        node = self._node(name)
        with self._cond:
            node.stopping = True
            self._cancel_respawn(node)
        self._terminate([node], lambda: 0)
        self._join([node])
        return node.returncode

    # -- state -------------------------------------------------------------------------------

    @property
    def phase(self) -> Phase:
        return self._phase

    @property
    def result(self) -> int:
        """1 if a required node failed before shutdown was requested, else 0."""
        return 1 if self._failure else 0

    @property
    def failure(self) -> str | None:
        """Why the graph was shut down, if a required node failed."""
        return self._failure

    def poll(self) -> dict[str, int | None]:
        """Exit code of each node's latest incarnation; ``None`` while running or not started.
        A node of a group: its own code as the group reported it, else the group's."""
        with self._cond:
            return {label: (None if unit.running else unit.lines.member_codes.get(label, unit.returncode))
                    for label, unit in self._unit_of.items()}

    @property
    def returncodes(self) -> dict[str, int | None]:
        """Same as ``poll()``; after ``wait()``/``shutdown()`` every value is final."""
        return self.poll()

    def pid(self, name: str) -> int | None:
        """Pid of the node's latest incarnation (its group's, in a group; also the process-group
        id)."""
        node = self._node(name)
        return None if node.process is None else node.process.pid

    def command(self, name: str) -> list[str]:
        """The argv the node is started with."""
        return list(self._node(name).argv)

    def output(self, name: str) -> list[str]:
        """The last lines the node (or group) printed (all incarnations), without prefix; a node
        of a group: the lines its loggers printed."""
        return self._node(name).tails[name].lines()

    # -- internals (methods that need the lock say so) ---------------------------------------

    def _node(self, name: str) -> _Node:
        """The process of the node labelled ``name`` (or of the group ``name``)."""
        try:
            return self._unit_of.get(name) or self._nodes[name]
        except KeyError:
            names = ", ".join(map(repr, (*self._unit_of, *self.graph.groups))) or "(none)"
            message = f"graph {self.graph.name!r} has no node {name!r}; nodes: {names}"
            raise KeyError(message) from None

    def _say(self, message: str) -> None:
        self._sink.write(LAUNCHER_PREFIX, message)

    def _spawn_all(self) -> NodeStartError | None:
        """Lock held."""
        for node in self._nodes.values():
            try:
                self._spawn(node)
            except OSError as exc:
                return NodeStartError(f"cannot start node {node.spec.label!r} ({node.argv[0]}): {exc}")
        return None

    def _spawn(self, node: _Node) -> None:
        """Lock held (so the new process's exit is handled only after this returns)."""
        name = node.spec.label
        process = NodeProcess(
            name, node.argv, node.env,
            on_line=partial(self._on_line, node), on_exit=partial(self._on_exit, node),
        )
        process.start()
        node.processes = [p for p in node.processes if not p.join(0)] + [process]
        node.process, node.running, node.returncode, node.signal_level = process, True, None, -1
        node.lines.member_codes = {}
        members = f": nodes {', '.join(repr(m.label) for m in node.spec.members)}" if node.spec.group else ""
        self._say(f"{node.spec.kind} {name!r} started (pid {process.pid}){members}")

    def _on_line(self, node: _Node, line: str) -> None:
        routed = node.lines.route(line)
        if routed is not None:
            label, text = routed
            node.tails[label].append(text)
            self._sink.write(label, text)

    def _on_exit(self, node: _Node, _process: NodeProcess, returncode: int) -> None:
        name, spec = node.spec.label, node.spec
        with self._cond:
            node.running, node.returncode = False, returncode
            self._cond.notify_all()
            exited = f"{spec.kind} {name!r} exited (exit code {returncode})"
            if self._phase is not Phase.RUNNING or node.stopping:
                self._say(exited)
            elif spec.required and returncode != 0:
                self._failure = f"required {spec.kind} {name!r} died (exit code {returncode}{node.lines.failed()})"
                self._say(f"{self._failure}; shutting down")
                self._begin_shutdown()
            elif spec.respawn:
                self._say(f"{exited}; respawning in {spec.respawn_delay_s:g} s")
                self._schedule_respawn(node)
            else:
                self._say(exited)

    def _schedule_respawn(self, node: _Node) -> None:
        """Lock held."""
        timer = threading.Timer(node.spec.respawn_delay_s, self._respawn, args=(node,))
        timer.daemon = True
        node.respawn_timer = timer
        timer.start()

    def _respawn(self, node: _Node) -> None:
        with self._cond:
            if node.respawn_timer is not threading.current_thread():
                return  # cancelled
            node.respawn_timer = None
            if self._phase is Phase.RUNNING and not node.stopping:
                try:
                    self._spawn(node)
                except OSError as exc:
                    self._say(f"cannot respawn node {node.spec.label!r}: {exc}")
            self._cond.notify_all()

    def _cancel_respawn(self, node: _Node) -> None:
        """Lock held."""
        if node.respawn_timer is not None:
            node.respawn_timer.cancel()
            node.respawn_timer = None
            self._cond.notify_all()

    def _wait_for(self, predicate: Callable[[], bool], timeout_s: float | None) -> bool:
        """Lock held: like ``Condition.wait_for``, but waking every ``SIGNAL_TICK_S``."""
        deadline = None if timeout_s is None else time.monotonic() + timeout_s
        while not predicate():
            remaining = SIGNAL_TICK_S if deadline is None else deadline - time.monotonic()
            if remaining <= 0:
                return False
            self._cond.wait(min(remaining, SIGNAL_TICK_S))
        return True

    def _settled(self) -> bool:
        """Lock held: nothing runs and nothing will be started again."""
        if self._phase is Phase.DONE:
            return True
        idle = not any(n.running or n.respawn_timer for n in self._nodes.values())
        return self._phase is Phase.RUNNING and idle

    def _begin_shutdown(self) -> None:
        """Lock held; no-op unless running. The escalation runs in a (non-daemon) thread."""
        if self._phase is not Phase.RUNNING:
            return
        self._phase = Phase.STOPPING
        for node in self._nodes.values():
            self._cancel_respawn(node)
        thread = threading.Thread(target=self._run_shutdown, name="launcher-shutdown")
        self._shutdown_thread = thread
        thread.start()

    def _run_shutdown(self) -> None:
        nodes = list(self._nodes.values())
        self._terminate(nodes, lambda: self._escalation)
        self._join(nodes)
        with self._cond:
            self._phase = Phase.DONE
            self._cond.notify_all()

    def _terminate(self, nodes: list[_Node], requested: Callable[[], int]) -> None:
        """Signal ``nodes`` stage by stage until none runs; ``requested()`` may skip ahead."""
        last = len(self._stages) - 1
        level = 0
        with self._cond:
            while True:
                level = min(max(level, requested()), last)
                stage = self._stages[level]
                self._signal(nodes, level)
                self._wait_for(partial(_stage_over, nodes, requested, level), stage.grace_s)
                alive = ", ".join(repr(n.spec.label) for n in nodes if n.running)
                if not alive:
                    return
                if level == last:
                    self._say(f"{alive} still running {stage.grace_s:g} s after SIGKILL; giving up")
                    return
                if requested() <= level:
                    nxt = self._stages[level + 1].signal.name
                    self._say(f"{alive} still running {stage.grace_s:g} s after "
                              f"{stage.signal.name}; sending {nxt}")
                level += 1

    def _signal(self, nodes: Iterable[_Node], level: int) -> None:
        """Lock held: send the stage's signal to running nodes not yet signalled at that stage."""
        for node in nodes:
            process = node.process
            if node.running and process is not None and node.signal_level < level:
                if process.send_signal(self._stages[level].signal):
                    node.signal_level = level

    def _join(self, nodes: Iterable[_Node]) -> None:
        """Lock NOT held (exit handlers need it): wait for output to drain, up to a deadline."""
        with self._cond:
            processes = [p for node in nodes for p in node.processes]
        deadline = time.monotonic() + JOIN_TIMEOUT_S
        for process in processes:
            process.join(max(0.0, deadline - time.monotonic()))


def _stage_over(nodes: list[_Node], requested: Callable[[], int], level: int) -> bool:
    """Lock held: every node is gone, or the shutdown was pushed past this stage."""
    return not any(n.running for n in nodes) or requested() > level


def _join_ticking(thread: threading.Thread) -> None:
    while thread.is_alive():
        thread.join(SIGNAL_TICK_S)

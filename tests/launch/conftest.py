"""Fixtures for launcher tests: a stand-in node program (plain Python, no rclpy), sinks a test
can wait on instead of sleeping, and checks that processes are gone.

Helpers are handed out as fixtures (the suite runs with --import-mode=importlib, so test
modules cannot import this file).
"""
from __future__ import annotations

import io
import os
import re
import select
import signal
import subprocess
import sys
import threading
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest

from tbm_rig_ros.launch import GraphSpec, Launcher, NodeSpec

WAIT_S = 5.0  # upper bound for any condition a test waits on
SHORT_GRACE_S = 0.3  # grace periods for escalation tests

CHILD_PROGRAM = '''
import os, signal, subprocess, sys

mode, ros_args = sys.argv[1], sys.argv[2:]

def ready():
    print(f"ready pid={os.getpid()}", flush=True)

def run_until_sigint():
    signal.signal(signal.SIGINT, lambda *_: sys.exit(0))
    ready()
    while True:
        signal.pause()

if mode == "clean":
    print("line one")
    print("line two")
    print("args " + " ".join(ros_args))
    run_until_sigint()
elif mode == "env":
    print(" ".join(f"{k}={os.environ.get(k)}" for k in ("BASE", "GRAPH", "NODE", "ROS_DOMAIN_ID")))
    run_until_sigint()
elif mode in ("ignore_int", "ignore_int_term"):
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    if mode == "ignore_int_term":
        signal.signal(signal.SIGTERM, signal.SIG_IGN)
    ready()
    while True:
        signal.pause()
elif mode == "spawner":  # the grandchild ignores SIGINT and outlives us unless killed
    subprocess.Popen([sys.executable, "-I", "-c", "import os, signal; "
        "signal.signal(signal.SIGINT, signal.SIG_IGN); "
        "print(f'grandchild ready pid={os.getpid()}', flush=True); signal.pause()"])
    run_until_sigint()
elif mode == "fail":
    print("boom")
    sys.exit(3)
elif mode == "fail_on_usr1":
    signal.signal(signal.SIGUSR1, lambda *_: (print("boom"), sys.exit(3)))
    run_until_sigint()
else:
    sys.exit(f"unknown mode {mode}")
'''


class RecordingSink(io.StringIO):
    """A text sink whose writers wake up tests waiting for a line to appear."""

    def __init__(self) -> None:
        super().__init__()
        self._cond = threading.Condition()

    def write(self, text: str) -> int:
        with self._cond:
            written = super().write(text)
            self._cond.notify_all()
        return written

    def wait_for(self, pattern: str, count: int = 1, timeout_s: float = WAIT_S) -> list[re.Match]:
        """Wait until ``pattern`` (a multiline regex) matched ``count`` times; the matches."""
        regex = re.compile(pattern, re.MULTILINE)
        with self._cond:
            self._cond.wait_for(lambda: len(regex.findall(self.getvalue())) >= count, timeout_s)
            text = self.getvalue()
        matches = list(regex.finditer(text))
        assert len(matches) >= count, f"{pattern!r} not seen {count}x in {timeout_s} s:\n{text}"
        return matches

    def pid(self, name: str) -> int:
        """Wait for ``[name] ready pid=N``; N."""
        return int(self.wait_for(rf"^\[{name}\] ready pid=(\d+)$")[-1].group(1))


class TtySink(RecordingSink):
    def isatty(self) -> bool:
        return True


class Processes:
    """Checks that processes are gone."""

    def assert_gone(self, pid: int) -> None:
        """Our own child must be reaped: no process with ``pid`` exists any more."""
        with pytest.raises(ProcessLookupError):
            os.kill(pid, 0)

    def assert_dead(self, pid: int, timeout_s: float = WAIT_S) -> None:
        """Someone else's child (e.g. a grandchild we SIGKILLed): it terminates within
        ``timeout_s`` (a zombie awaiting init counts). Waits on a pidfd, not by polling."""
        try:
            pidfd = os.pidfd_open(pid)
        except ProcessLookupError:
            return
        try:
            readable, _, _ = select.select([pidfd], [], [], timeout_s)
        finally:
            os.close(pidfd)
        assert readable, f"pid {pid} still alive {timeout_s} s later"


class LauncherProcess:
    """A launcher run as a child (``python -c``/``-m``), its output collected by a thread."""

    def __init__(self, argv: list[str]) -> None:
        self.sink = RecordingSink()
        self.proc = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                     stderr=subprocess.STDOUT, text=True, start_new_session=True)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        for line in self.proc.stdout:  # type: ignore[union-attr]
            self.sink.write(line)

    def send(self, sig: signal.Signals) -> None:
        self.proc.send_signal(sig)

    def wait(self, timeout_s: float = WAIT_S) -> int:
        code = self.proc.wait(timeout_s)
        self._reader.join(timeout_s)
        return code

    def node_pids(self) -> set[int]:
        return {int(m.group(1)) for m in re.finditer(r"ready pid=(\d+)", self.sink.getvalue())}

    def kill(self) -> None:
        """Last resort for a failed test: the launcher, then the nodes it orphaned."""
        os.killpg(self.proc.pid, signal.SIGKILL)
        self.proc.wait()
        for pid in self.node_pids():  # not reaped by the dead launcher, so not reused yet
            try:
                os.killpg(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass


@pytest.fixture
def child_program(tmp_path: Path) -> Path:
    path = tmp_path / "child.py"
    path.write_text(CHILD_PROGRAM)
    return path


@pytest.fixture
def child(child_program: Path) -> Callable[..., NodeSpec]:
    """``child("name", "mode", **NodeSpec fields)``: a node running the stand-in program."""

    def make(name: str, mode: str, **fields: object) -> NodeSpec:
        argv = [sys.executable, "-I", str(child_program), mode]
        return NodeSpec(name=name, executable=argv, **fields)  # type: ignore[arg-type]

    return make


@pytest.fixture
def sink() -> RecordingSink:
    return RecordingSink()


@pytest.fixture
def tty_sink() -> TtySink:
    return TtySink()


@pytest.fixture
def processes() -> Iterator[Processes]:
    yield Processes()


@pytest.fixture
def launch(sink: RecordingSink) -> Iterator[Callable[..., Launcher]]:
    """``launch(*nodes, **Launcher kwargs)``: a started launcher, always shut down afterwards."""
    launchers: list[Launcher] = []

    def start(*nodes: NodeSpec, **kwargs: object) -> Launcher:
        kwargs.setdefault("sink", sink)
        kwargs.setdefault("sigint_grace_s", SHORT_GRACE_S)
        kwargs.setdefault("sigterm_grace_s", SHORT_GRACE_S)
        launcher = Launcher(GraphSpec(name="test", nodes=nodes), **kwargs)  # type: ignore[arg-type]
        launchers.append(launcher)
        launcher.start()
        return launcher

    yield start
    for launcher in launchers:
        launcher.shutdown()


@pytest.fixture
def launcher_process() -> Iterator[Callable[[list[str]], LauncherProcess]]:
    """``launcher_process(argv)``: a launcher child; it and its nodes are killed if left over."""
    started: list[LauncherProcess] = []

    def start(argv: list[str]) -> LauncherProcess:
        started.append(LauncherProcess(argv))
        return started[-1]

    yield start
    for process in started:
        if process.proc.poll() is None:
            process.kill()


@pytest.fixture
def started(monkeypatch) -> list[GraphSpec]:
    """The graphs `tbm-rig up` would have started (run_graph replaced)."""
    graphs: list[GraphSpec] = []
    monkeypatch.setattr("tbm_rig_ros.launch.run_graph", lambda graph: graphs.append(graph) or 0)
    return graphs

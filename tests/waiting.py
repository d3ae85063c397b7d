"""Waiting on conditions with timeouts (tests never sleep to synchronise)."""

from __future__ import annotations

import contextlib
import os
import re
import signal
import subprocess
import sys
import threading
import time
from typing import Any, Callable


def wait_until(condition: Callable[[], bool], timeout_s: float, what: str,
               poll: Callable[[], None]) -> None:
    """Call `poll` — something that blocks briefly, e.g. `executor.spin_once(timeout_sec=0.05)` —
    until `condition()` holds; fail after `timeout_s`."""
    deadline = time.monotonic() + timeout_s
    while not condition():
        if time.monotonic() > deadline:
            raise AssertionError(f"timed out after {timeout_s:g} s waiting for {what}")
        poll()


class ChildProcess:
    """A child process whose merged output is collected line by line in a thread."""

    def __init__(self, args: list[str], env: dict[str, str] | None = None, cwd=None) -> None:
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     stdin=subprocess.DEVNULL, text=True, env=env, cwd=cwd,
                                     start_new_session=True)
        self.lines: list[str] = []
        self._changed = threading.Condition()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    @classmethod
    def python(cls, *args: str, env: dict[str, str] | None = None, cwd=None) -> "ChildProcess":
        return cls([sys.executable, *args], env, cwd)

    def _read(self) -> None:
        for line in self.proc.stdout:
            with self._changed:
                self.lines.append(line.rstrip("\n"))
                self._changed.notify_all()
        with self._changed:
            self._changed.notify_all()

    def wait_for_line(self, pattern: str, timeout_s: float) -> str:
        regex = re.compile(pattern)
        deadline = time.monotonic() + timeout_s
        with self._changed:
            while True:
                for line in self.lines:
                    if regex.search(line):
                        return line
                remaining = deadline - time.monotonic()
                if remaining <= 0 or (self.proc.poll() is not None and not self._reader.is_alive()):
                    raise AssertionError(f"no output line matching {pattern!r} within {timeout_s:g} s; "
                                         f"output:\n" + "\n".join(self.lines[-40:]))
                self._changed.wait(timeout=remaining)

    def output(self) -> str:
        with self._changed:
            return "\n".join(self.lines)

    def stop(self, timeout_s: float = 10.0) -> int:
        """SIGINT, then (after `timeout_s`) SIGKILL; then SIGKILL to what is left of its process
        group (its session: a child it started and did not stop, e.g. after the SIGKILL). Returns
        the exit code."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout=timeout_s)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        try:
            os.killpg(self.proc.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass                      # the group is gone: nothing of it is left
        self._reader.join(timeout=5)
        return self.proc.returncode

    def __enter__(self) -> "ChildProcess":
        return self

    def __exit__(self, *exc) -> None:
        self.stop()


def run_tbm_rig(*args: str, timeout_s: float = 180.0) -> str:
    """`python -m tbm_rig_ros.cli ARGS` in a ROS domain of its own (localhost) to completion;
    its output. Fails with the output if it exits non-zero; the process group never outlives it."""
    import os

    from conftest import unique_domain_id
    env = dict(os.environ, ROS_DOMAIN_ID=str(unique_domain_id()), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    child = ChildProcess.python("-m", "tbm_rig_ros.cli", *args, env=env)
    try:
        child.proc.wait(timeout=timeout_s)
    finally:
        child.stop()
    assert child.proc.returncode == 0, child.output()
    return child.output()


@contextlib.contextmanager
def isolated_ros_env():
    """This process (a conductor) and the graph's nodes in a domain of their own, localhost."""
    from conftest import unique_domain_id
    saved = {k: os.environ.get(k) for k in ("ROS_DOMAIN_ID", "ROS_AUTOMATIC_DISCOVERY_RANGE")}
    os.environ.update(ROS_DOMAIN_ID=str(unique_domain_id()), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    try:
        yield
    finally:
        for key, value in saved.items():
            if value is None:
                os.environ.pop(key, None)
            else:
                os.environ[key] = value


def rig_s(plc) -> float:
    """Rig time (s) of a PlcState's header stamp."""
    return plc.header.stamp.sec + plc.header.stamp.nanosec * 1e-9


def run_within(function: Callable[[], Any], limit_s: float) -> Any:
    """Run ``function`` in a thread; fail the test if it has not returned within ``limit_s``
    (a plugin-free guard against hangs). Its result, or its exception, is handed back."""
    import pytest
    outcome: dict[str, Any] = {}

    def target() -> None:
        try:
            outcome["value"] = function()
        except BaseException as exc:  # noqa: BLE001 - re-raised in the test thread
            outcome["error"] = exc

    worker = threading.Thread(target=target, daemon=True)
    worker.start()
    worker.join(limit_s)
    if worker.is_alive():
        pytest.fail(f"did not return within {limit_s} s (hang)")
    if "error" in outcome:
        raise outcome["error"]
    return outcome.get("value")


def run_tbm_rig_on_a_terminal(*args: str, timeout_s: float = 180.0, columns: int = 200) -> str:
    """`run_tbm_rig`, but with a pseudo-terminal as stdout and stderr (as a user's shell gives
    it): what the terminal received, control sequences included."""
    import pty
    import select

    from conftest import unique_domain_id
    env = dict(os.environ, ROS_DOMAIN_ID=str(unique_domain_id()), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
               COLUMNS=str(columns))
    leader, follower = pty.openpty()
    proc = subprocess.Popen([sys.executable, "-m", "tbm_rig_ros.cli", *args], stdin=subprocess.DEVNULL,
                            stdout=follower, stderr=follower, env=env, start_new_session=True)
    os.close(follower)
    chunks: list[bytes] = []
    try:
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if select.select([leader], [], [], 0.2)[0]:
                try:
                    data = os.read(leader, 65536)
                except OSError:   # every writer closed the terminal
                    break
                if not data:
                    break
                chunks.append(data)
            elif proc.poll() is not None:
                break
        code = proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
        os.close(leader)
    screen = b"".join(chunks).decode("utf-8", "replace")
    assert code == 0, screen[-4000:]
    return screen

"""Waiting on conditions with timeouts (tests never sleep to synchronise)."""

from __future__ import annotations

import re
import signal
import subprocess
import sys
import threading
import time
from typing import Callable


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
        """SIGINT, then SIGKILL to the process group; returns the exit code."""
        if self.proc.poll() is None:
            self.proc.send_signal(signal.SIGINT)
            try:
                self.proc.wait(timeout=timeout_s)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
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

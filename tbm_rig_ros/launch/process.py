"""One running incarnation of a node: its own process group, a reader and a reaper thread.

The reaper waits for the leader without reaping it (``WNOWAIT``), SIGKILLs whatever is left of
the process group while the leader's pid is still held by the zombie (so the group id cannot be
reused), and only then reaps. Signals are sent to the whole group, never after the reap.
"""
from __future__ import annotations

import os
import signal
import subprocess
import threading
from collections.abc import Callable, Mapping, Sequence


OUTPUT_DRAIN_S = 2.0
"""How long the exit waits for the reader to pass on the last lines (only a grandchild that left
the process group can hold the pipe open longer)."""


class NodeProcess:
    """Start with ``start()``; ``on_line`` gets each output line, ``on_exit`` the return code."""

    def __init__(
        self,
        name: str,
        argv: Sequence[str],
        env: Mapping[str, str],
        on_line: Callable[[str], None],
        on_exit: Callable[[NodeProcess, int], None],
    ) -> None:
        self.name = name
        self._argv = list(argv)
        self._env = dict(env)
        self._on_line = on_line
        self._on_exit = on_exit
        self._lock = threading.Lock()  # makes "signal the group" and "reap" mutually exclusive
        self._popen: subprocess.Popen[bytes] | None = None
        self._threads: list[threading.Thread] = []

    @property
    def pid(self) -> int | None:
        return None if self._popen is None else self._popen.pid

    @property
    def returncode(self) -> int | None:
        return None if self._popen is None else self._popen.returncode

    def start(self) -> None:
        """Spawn the process; ``OSError`` (e.g. ``FileNotFoundError``) if it cannot be started."""
        self._popen = subprocess.Popen(
            self._argv,
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            env=self._env,
            start_new_session=True,  # own process group: no stray terminal Ctrl-C, killable as one
            close_fds=True,
        )
        for target, role in ((self._read, "reader"), (self._reap, "reaper")):
            thread = threading.Thread(
                target=target, args=(self._popen,), name=f"{self.name}-{role}", daemon=True
            )
            thread.start()
            self._threads.append(thread)

    def send_signal(self, sig: signal.Signals) -> bool:
        """Signal the process group; ``False`` if the process has already been reaped."""
        with self._lock:
            if self._popen is None or self._popen.returncode is not None:
                return False
            _killpg(self._popen.pid, sig)
            return True

    def join(self, timeout_s: float) -> bool:
        """Wait for the output to be drained and the exit handled; ``True`` if both finished."""
        for thread in self._threads:
            thread.join(timeout_s)
        return not any(thread.is_alive() for thread in self._threads)

    def _read(self, popen: subprocess.Popen[bytes]) -> None:
        with popen.stdout as pipe:  # type: ignore[union-attr]  # stdout=PIPE
            for raw in iter(pipe.readline, b""):
                self._on_line(raw.decode("utf-8", "replace").rstrip("\r\n"))

    def _reap(self, popen: subprocess.Popen[bytes]) -> None:
        if not _wait_without_reaping(popen.pid):
            popen.wait()  # no WNOWAIT here: reap first, sweep the group right after
        with self._lock:
            _killpg(popen.pid, signal.SIGKILL)  # leftovers of the group must not outlive the node
            returncode = popen.wait()
        self._threads[0].join(OUTPUT_DRAIN_S)  # its last lines first (a group's exit codes)
        self._on_exit(self, returncode)


def _wait_without_reaping(pid: int) -> bool:
    """Block until ``pid`` has exited, leaving it a zombie; ``False`` where waitid is missing."""
    if not hasattr(os, "waitid"):  # macOS
        return False
    try:
        os.waitid(os.P_PID, pid, os.WEXITED | os.WNOWAIT)
    except ChildProcessError:
        pass
    return True


def _killpg(pgid: int, sig: signal.Signals) -> None:
    try:
        os.killpg(pgid, sig)
    except (ProcessLookupError, PermissionError):
        pass

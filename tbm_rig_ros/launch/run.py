"""``run_graph``: the launcher as a foreground command, with Ctrl-C handling."""
from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from typing import TextIO

from tbm_rig_ros import contract

from .errors import LaunchError
from .graph import GraphSpec
from .launcher import Launcher

HANDLED_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)


def run_graph(
    graph: GraphSpec,
    sink: TextIO | None = None,
    *,
    sigint_grace_s: float = 5.0,
    sigterm_grace_s: float = 3.0,
) -> int:
    """Start ``graph``, supervise it until it ends or is interrupted; the exit code to report.

    SIGINT, SIGTERM or SIGHUP start a graceful shutdown; a second one sends SIGTERM to the
    nodes at once, a third SIGKILL. Exits caused by that shutdown count as clean (0), except a
    recorder's: it exits non-zero when its bag is not complete (a message received and not
    written, or published and missing), and so does this.
    """
    launcher = Launcher(
        graph, sink=sink, sigint_grace_s=sigint_grace_s, sigterm_grace_s=sigterm_grace_s
    )
    with _interrupt_handlers(launcher), launcher:
        try:
            launcher.start()
        except LaunchError:
            return 1
        code = launcher.wait()
    failed = failed_recorders(launcher)
    for line in failed:
        print(f"[launcher] {line}", flush=True)
    return max(code, 1 if failed else 0)


def failed_recorders(launcher: Launcher) -> list[str]:
    """A line for each recorder of the graph that exited non-zero: its bag is not complete."""
    return [f"recorder {name!r} exited with code {rc}: its bag is not complete (its last lines "
            "name what is missing)" for name, rc in launcher.returncodes.items()
            if rc and contract.role(launcher.graph.node(name).module).records]


@contextmanager
def _interrupt_handlers(launcher: Launcher) -> Iterator[None]:
    """Route signals to ``launcher.interrupt`` while inside; only possible in the main thread."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def handle(signum: int, _frame: object) -> None:
        # Hop to a thread: the handler may run while this thread holds the launcher's lock.
        reason = f"received {signal.Signals(signum).name}"
        threading.Thread(target=launcher.interrupt, args=(reason,), daemon=True).start()

    previous = {sig: signal.signal(sig, handle) for sig in HANDLED_SIGNALS}
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)

"""What a run shows as it goes: a live bar on a terminal, plain lines otherwise.

On a terminal (`out.isatty()`), `LiveBar` draws one bar per run with rich (rich.progress): the
run, rig time done of the programme's, the PLC's step and operating point, wall time and an ETA
(rich's estimate from the rig seconds done per wall second over the last 30 s). Whatever else is
printed meanwhile (the conductor's replies, the nodes' output) is shown above the bars. When the
output is not a terminal (a pipe, a file, CI), the callers print plain lines as before.
"""

from __future__ import annotations

from typing import Any, Callable, TextIO

from rich.console import Console
from rich.progress import BarColumn, TaskID, TextColumn, TimeElapsedColumn, TimeRemainingColumn
from rich.progress import Progress as RichProgress

from tbm_rig_ros.plc import Program

REFRESH_PER_S = 4


def is_terminal(out: TextIO) -> bool:
    """Whether `out` is an interactive terminal (then a live bar replaces the plain lines)."""
    isatty = getattr(out, "isatty", None)
    return bool(isatty and isatty())


def hms(seconds: float) -> str:
    """Rig time as H:MM:SS."""
    seconds = int(seconds)
    return f"{seconds // 3600:d}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"


def step_text(plc: Any) -> str:
    """The PLC's programme step as 'step  3/15' (or 'step  —/— ' outside a programme)."""
    if not plc.program_step_count:
        return "step  —/— "
    return f"step {plc.program_step + 1:2d}/{plc.program_step_count:2d}"


def point_text(plc: Any) -> str:
    """The PLC's operating point: thrust, speed, interference."""
    return f"{plc.thrust_n:5.0f} N {plc.speed_rpm:4.1f} rpm {plc.interference_um:4.1f} µm"


class LiveBar:
    """Live bars for one or more runs (a context manager); `run(label, program)` gives the
    `progress(rig_s, plc_state)` callback of one run."""

    def __init__(self, out: TextIO, console: Console | None = None,
                 get_time: Callable[[], float] | None = None) -> None:
        self._bars = RichProgress(
            TextColumn("{task.description}"), BarColumn(bar_width=24),
            TextColumn("rig {task.fields[rig]}"), TextColumn("{task.fields[step]}"),
            TextColumn("{task.fields[point]}"), TextColumn("wall"), TimeElapsedColumn(),
            TextColumn("ETA"), TimeRemainingColumn(),
            console=console or Console(file=out), refresh_per_second=REFRESH_PER_S,
            redirect_stdout=True, redirect_stderr=True, get_time=get_time)
        self._current: TaskID | None = None

    def __enter__(self) -> LiveBar:
        self._bars.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._bars.stop()

    def run(self, label: str, program: Program):
        """A new bar for a run of `program`; the previous run's bar stays, stopped."""
        if self._current is not None:
            self._bars.stop_task(self._current)
        total_s = program.duration_s
        task = self._current = self._bars.add_task(label, total=total_s, rig=f"{hms(0)} / {hms(total_s)}",
                                                   step="", point="")

        def report(rig_s: float, plc: Any) -> None:
            done_s = min(rig_s, total_s)
            self._bars.update(task, completed=done_s, rig=f"{hms(done_s)} / {hms(total_s)}",
                              step=step_text(plc), point=point_text(plc))
        return report

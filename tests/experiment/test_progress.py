"""The live bar on a terminal, plain lines elsewhere (`experiment.progress`, `paper.run_paper`).
End to end on a pseudo-terminal: tests/system/test_experiment_graph.py."""

from __future__ import annotations

import io
import os
import pty
import time
from types import SimpleNamespace

from rich.console import Console

from tbm_rig_ros.experiment import paper
from tbm_rig_ros.experiment.progress import LiveBar, hms, is_terminal
from tbm_rig_ros.plc import parse_program

PROGRAM = parse_program({"name": "short", "interference_um": 30, "steps": [
    {"name": "run-up", "thrust_n": 0, "speed_rpm": 20, "duration_s": 60},
    {"name": "cut", "thrust_n": 5000, "speed_rpm": 20, "duration_s": 3540}]})


def _plc(step: int, thrust_n: float) -> SimpleNamespace:
    return SimpleNamespace(program_step=step, program_step_count=2, thrust_n=thrust_n, speed_rpm=20.0,
                           interference_um=30.0)


def test_hms():
    assert hms(0) == "0:00:00" and hms(3599.9) == "0:59:59" and hms(55_890) == "15:31:30"


def test_is_terminal_only_for_a_tty():
    assert not is_terminal(io.StringIO())
    leader, follower = pty.openpty()
    try:
        with os.fdopen(follower, "w", closefd=False) as tty:
            assert is_terminal(tty)
    finally:
        os.close(leader)
        os.close(follower)


def test_live_bar_shows_rig_time_step_point_and_eta():
    screen = io.StringIO()
    console = Console(file=screen, force_terminal=True, width=200, color_system=None)
    wall_s = iter(range(10_000))   # a clock of its own: one wall second per reading of it
    with LiveBar(screen, console=console, get_time=lambda: float(next(wall_s))) as bar:
        report = bar.run("run 1/1 short", PROGRAM)
        for rig_s in (0.0, 600.0, 1200.0, 1800.0):
            report(rig_s, _plc(1, 5000.0))
        print("a line printed meanwhile")
    text = screen.getvalue()
    assert "run 1/1 short" in text and "rig 0:30:00 / 1:00:00" in text
    assert "step  2/ 2" in text and " 5000 N 20.0 rpm 30.0 µm" in text
    assert "ETA" in text and "a line printed meanwhile" in text
    assert "\x1b[" in text   # drawn in place with terminal control sequences


def test_live_bar_clamps_past_the_end():
    screen = io.StringIO()
    console = Console(file=screen, force_terminal=True, width=200, color_system=None)
    with LiveBar(screen, console=console) as bar:
        bar.run("run", PROGRAM)(4000.0, _plc(1, 0.0))
    assert "rig 1:00:00 / 1:00:00" in screen.getvalue()


def test_plain_lines_when_not_a_terminal():
    out = io.StringIO()
    report = paper._progress_printer("run 1/1 short", PROGRAM, time.monotonic(), out)
    report(1800.0, _plc(1, 5000.0))
    line = out.getvalue()
    assert line.startswith("[paper] run 1/1 short") and "rig 0:30:00 / 1:00:00 ( 50.0 %)" in line
    assert "\x1b[" not in line

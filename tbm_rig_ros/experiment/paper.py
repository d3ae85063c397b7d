"""`tbm-rig experiment paper`: the paper's three test programmes through the ROS graph, one bag
per run, then the comparison report.

Runs, in this order: the temperature test (15.5 h of rig time, probe only), the vibration test
(25/30/35 µm at 5000 N, 20 rpm) and the speed sweep (10–40 rpm). Each run is its own graph, in
sim time, flat out; node output goes to `DIR/<run>/graph.log`; a terminal shows a live bar per
run, other output a progress line every few seconds of wall time. `scale` < 1 shortens the holds and cooling periods
(`plc.program.scale_program`) for quicker looks; `runs` selects a subset.
"""

from __future__ import annotations

import contextlib
import sys
import time
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import TextIO

from tbm_rig_ros.experiment.errors import ExperimentError
from tbm_rig_ros.experiment.progress import LiveBar, hms, is_terminal, point_text, step_text
from tbm_rig_ros.experiment.run import PLC_LEAD_TICKS, run_experiment
from tbm_rig_ros.launch.errors import LaunchError
from tbm_rig_ros.model.profiles import Profile
from tbm_rig_ros.plc import Program, load_program
from tbm_rig_ros.plc.program import scale_program

PROGRAMS = resources.files("tbm_rig_ros") / "programs" / "paper"
RUNS = ("temperature", "vibration", "speed_sweep")
PROGRESS_PERIOD_S = 5.0   # wall time between progress lines
STEP_S = 0.1  # simulator step with accelerometers (2000-sample blocks): ×11 instead of ×8 at 0.05 s


@dataclass(frozen=True)
class RunResult:
    name: str
    program: Program
    bag_path: Path
    wall_s: float


def paper_programs(runs: tuple[str, ...] = RUNS, scale: float = 1.0) -> dict[str, Program]:
    unknown = [r for r in runs if r not in RUNS]
    if unknown:
        raise ExperimentError(f"unknown run(s) {unknown}; allowed {list(RUNS)}")
    programs = {r: load_program(PROGRAMS / f"{r}.yaml") for r in RUNS if r in runs}
    return {r: p if scale == 1.0 else scale_program(p, scale) for r, p in programs.items()}


def run_paper(out_dir: Path, runs: tuple[str, ...] = RUNS, scale: float = 1.0,
              profile: Profile = Profile.PHYSICAL, out: TextIO = sys.stdout,
              timeout_s: float = 1800.0, lead_ticks: int = PLC_LEAD_TICKS,
              grouped: bool = True) -> list[RunResult]:
    """Run the selected programmes one after the other; return where their bags are. On a
    terminal `out` shows a live bar per run (`progress.LiveBar`), else a line every few seconds.
    `grouped`: the rig's nodes in one process (`launch.groups`); else each in its own."""
    programs = paper_programs(runs, scale)
    total_rig_s = sum(p.duration_s for p in programs.values())
    print(f"[paper] {len(programs)} run(s), {total_rig_s / 3600:.2f} h of rig time: "
          + ", ".join(f"{r} ({p.duration_s / 3600:.2f} h)" for r, p in programs.items()), file=out, flush=True)
    bar = LiveBar(out) if is_terminal(out) else contextlib.nullcontext()
    results, started = [], time.monotonic()
    with bar:
        for index, (name, program) in enumerate(programs.items()):
            label = f"run {index + 1}/{len(programs)} {name}"
            progress = bar.run(label, program) if isinstance(bar, LiveBar) \
                else _progress_printer(label, program, started, out)
            result = _run_one(Path(out_dir) / name, name, program, progress, timeout_s, profile, lead_ticks,
                              grouped)
            results.append(result)
            print(f"[paper] {name}: {program.duration_s / 3600:.2f} h of rig time in {result.wall_s:.1f} s wall "
                  f"(×{program.duration_s / result.wall_s:.0f}); bag {result.bag_path}", file=out, flush=True)
    return results


def _run_one(run_dir: Path, name: str, program: Program, progress, timeout_s: float, profile: Profile,
             lead_ticks: int, grouped: bool) -> RunResult:
    """One programme in a graph of its own, node output to `run_dir/graph.log`."""
    run_dir.mkdir(parents=True, exist_ok=True)
    log_path = run_dir / "graph.log"
    try:
        with log_path.open("w", encoding="utf-8") as log:
            result = run_experiment(run_dir, program, sink=log, timeout_s=timeout_s, profile=profile,
                                    progress=progress, step_s=STEP_S, lead_ticks=lead_ticks,
                                    grouped=grouped)
    except (ExperimentError, LaunchError) as exc:   # the conductor's too: a ConductorError
        raise ExperimentError(f"run '{name}': {exc} (node output: {log_path})") from None
    return RunResult(name, program, result.bag_path, result.wall_s)


def _progress_printer(label: str, program: Program, started: float, out: TextIO):
    """A line every PROGRESS_PERIOD_S of wall time: rig time done, the PLC's step and state."""
    next_wall = [0.0]

    def report(rig_s: float, plc) -> None:
        now = time.monotonic()
        if now < next_wall[0]:
            return
        next_wall[0] = now + PROGRESS_PERIOD_S
        done = min(rig_s / program.duration_s, 1.0)
        print(f"[paper] {label:20s} rig {hms(rig_s)} / {hms(program.duration_s)} ({100 * done:5.1f} %)  "
              f"{step_text(plc)} {point_text(plc)}  wall {now - started:6.1f} s", file=out, flush=True)
    return report

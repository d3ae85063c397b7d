"""`tbm-rig experiment paper`: the paper's three test programmes through the ROS graph, one bag
per run, then the comparison report.

Runs, in this order: the temperature test (15.5 h of rig time, probe only), the vibration test
(25/30/35 µm at 5000 N, 20 rpm) and the speed sweep (10–40 rpm). Each run is its own graph, in
sim time, flat out; node output goes to `DIR/<run>/graph.log` and a progress line to the
console every few seconds of wall time. `scale` < 1 shortens the holds and cooling periods
(`plc.program.scale_program`) for quicker looks; `runs` selects a subset.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import TextIO

from tbm_rig_ros.experiment import ExperimentError, run_experiment
from tbm_rig_ros.model.profiles import Profile
from tbm_rig_ros.plc import Program, load_program
from tbm_rig_ros.plc.program import scale_program

PROGRAMS = resources.files("tbm_rig_ros") / "programs" / "paper"
RUNS = ("temperature", "vibration", "speed_sweep")
PROGRESS_PERIOD_S = 5.0   # wall time between progress lines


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
              timeout_s: float = 1800.0) -> list[RunResult]:
    """Run the selected programmes one after the other; return where their bags are."""
    programs = paper_programs(runs, scale)
    total_rig_s = sum(p.duration_s for p in programs.values())
    done_rig_s, results, started = 0.0, [], time.monotonic()
    print(f"[paper] {len(programs)} run(s), {total_rig_s / 3600:.2f} h of rig time: "
          + ", ".join(f"{r} ({p.duration_s / 3600:.2f} h)" for r, p in programs.items()), file=out, flush=True)
    for name, program in programs.items():
        run_dir = Path(out_dir) / name
        run_dir.mkdir(parents=True, exist_ok=True)
        progress = _progress_printer(name, program, done_rig_s, total_rig_s, started, out)
        with (run_dir / "graph.log").open("w", encoding="utf-8") as log:
            result = run_experiment(run_dir, program, sink=log, timeout_s=timeout_s, profile=profile,
                                    progress=progress)
        done_rig_s += program.duration_s
        results.append(RunResult(name, program, result.bag_path, result.wall_s))
        print(f"[paper] {name}: {program.duration_s / 3600:.2f} h of rig time in {result.wall_s:.1f} s wall "
              f"(×{program.duration_s / result.wall_s:.0f}); bag {result.bag_path}", file=out, flush=True)
    return results


def _progress_printer(name: str, program: Program, done_rig_s: float, total_rig_s: float,
                      started: float, out: TextIO):
    next_wall = [0.0]

    def report(rig_s: float, plc) -> None:
        now = time.monotonic()
        if now < next_wall[0] and rig_s < program.duration_s:
            return
        next_wall[0] = now + PROGRESS_PERIOD_S
        overall = (done_rig_s + min(rig_s, program.duration_s)) / total_rig_s
        print(f"[paper] {name:12s} rig {_hms(rig_s)} / {_hms(program.duration_s)}  "
              f"step {plc.program_step + 1:2d}/{max(plc.program_step_count, 1):2d} {plc.thrust_n:5.0f} N "
              f"{plc.speed_rpm:4.1f} rpm {plc.interference_um:4.1f} µm   all runs {100 * overall:5.1f} %  "
              f"wall {now - started:6.1f} s", file=out, flush=True)
    return report


def _hms(seconds: float) -> str:
    seconds = int(seconds)
    return f"{seconds // 3600:d}:{seconds // 60 % 60:02d}:{seconds % 60:02d}"

"""Benchmark of the paper programme: the ROS graph against the model alone (the baseline of issue 14).

Run: ``.venv/bin/python benchmarks/experiment.py [--scale S]``. Writes benchmarks/results/experiment.json.

In one run, side by side:
- the whole ``tbm-rig experiment paper`` path: ``experiment.paper.run_paper`` (one graph per
  programme, sim time, flat out) and then the report (``cli.analyse.paper_report``);
- the model alone on the same three programmes, no ROS: ``PlcLogic.tick`` -> ``RigModel.step`` ->
  ``ThermoProbe`` in one loop, with the graph's step sizes (1 s thermal-only for the temperature
  test, 0.1 s blocks with the dynamics model for the other two), so that ``total_wall_s /
  model_only_s`` is what the graph, the recorder and the analysis cost over the model's own work.
Per run: ``rig_s``, ``wall_s``, ``rtf``; then ``analysis_s``, ``total_wall_s``, ``model_only_s``
(per run and in all) and ``total_wall_s / model_only_s``. Beside each run: the messages its bag
holds, the CPU seconds the graph's processes and this one took (``resource.getrusage``) and their
ratio; ``cpu_s / cpus`` is the least wall time that work could take on this machine, however
well it were spread over the cores. One repeat: the programme takes minutes.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import platform
import resource
import tempfile
import time
from pathlib import Path

from tbm_rig_ros.cli.analyse import paper_report
from tbm_rig_ros.experiment.paper import RUNS, STEP_S, paper_programs, run_paper
from tbm_rig_ros.experiment.run import THERMAL_ONLY_STEP_S
from tbm_rig_ros.model import OperatingPoint, RigModel, RigParameters
from tbm_rig_ros.plc import Program
from tbm_rig_ros.plc.logic import PlcLogic
from tbm_rig_ros.sensors.thermo import ThermoProbe

RESULTS = Path(__file__).resolve().parent / "results" / "experiment.json"
VIBRATION_RUNS = {"temperature": False, "vibration": True, "speed_sweep": True}


def model_only_s(program: Program, vibration: bool) -> float:
    """Wall seconds of the model alone through ``program``, stepped as the graph steps it."""
    step_s = STEP_S if vibration else THERMAL_ONLY_STEP_S
    step_ns = round(step_s * 1e9)
    plc, probe = PlcLogic(), ThermoProbe()
    model = RigModel(RigParameters(), vibration=vibration, dynamics=vibration)
    start = time.perf_counter()
    plc.run_program(program)
    t_ns, end_ns = 0, round(program.duration_s * 1e9)
    while t_ns < end_ns:
        snap = plc.tick(t_ns)
        result = model.step(OperatingPoint(radial_load_n=snap.thrust_n, speed_rpm=snap.speed_rpm,
                                           interference_um=snap.interference_um), step_s)
        t_ns += step_ns
        for stamp_ns, reading_c in probe.update(t_ns, result.snapshot.body_temperature_c):
            plc.read_probe(stamp_ns, reading_c)
    return time.perf_counter() - start


def graph_path(out: Path, scale: float) -> tuple[dict, float, float]:
    """The runs through the graph and the report: per-run figures, analysis_s, total_wall_s."""
    started = time.monotonic()
    runs, bags = {}, []
    with contextlib.redirect_stdout(io.StringIO()):
        for name in RUNS:
            cpu_before = _cpu_s()
            (result,) = run_paper(out, (name,), scale, out=io.StringIO())
            runs[name] = _run_figures(result, _cpu_s() - cpu_before)
            bags.append(result.bag_path)
        analysis_start, cpu_before = time.monotonic(), _cpu_s()
        code = paper_report(bags, out)
    if code != 0:
        raise SystemExit(f"the report failed (exit {code})")
    end = time.monotonic()
    runs["analysis_cpu_s"] = _cpu_s() - cpu_before
    return runs, end - analysis_start, end - started


def _cpu_s() -> float:
    """CPU seconds (user + system) of this process and of its children that have ended: a run's
    graph nodes are children of this process and end with the run."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def _run_figures(result, cpu_s: float) -> dict:
    """rig_s, wall_s, rtf, loss, and the CPU the run took: ``cpu_s / cpus`` is the least wall time
    the same work could take on this machine's cores, however it was scheduled."""
    from tbm_rig_ros.analysis import load_run
    stats = load_run(result.bag_path).stats.values()
    messages = sum(s.count for s in stats)
    return {"rig_s": result.program.duration_s, "wall_s": result.wall_s,
            "rtf": result.program.duration_s / result.wall_s,
            "sequence_gaps": sum(s.sequence_gaps for s in stats), "messages_recorded": messages,
            "cpu_s": cpu_s, "cpu_floor_s": cpu_s / (os.cpu_count() or 1),
            "cpu_us_per_recorded_message": 1e6 * cpu_s / messages}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--scale", type=float, default=1.0, help="programme scale (1: the paper's)")
    args = parser.parse_args()
    programs = paper_programs(RUNS, args.scale)
    model = {name: model_only_s(p, VIBRATION_RUNS[name]) for name, p in programs.items()}
    with tempfile.TemporaryDirectory() as tmp:
        runs, analysis_s, total_wall_s = graph_path(Path(tmp), args.scale)
    analysis_cpu_s = runs.pop("analysis_cpu_s")
    for name in runs:
        runs[name]["model_only_s"] = model[name]
    model_total = sum(model.values())
    report = {"scale": args.scale, "runs": runs, "analysis_s": analysis_s,
              "analysis_cpu_s": analysis_cpu_s, "total_wall_s": total_wall_s,
              "model_only_s": model_total, "total_wall_s_over_model_only_s": total_wall_s / model_total,
              "machine": {"python": platform.python_version(), "cpus": os.cpu_count()}}
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    for name, r in runs.items():
        print(f"{name:12s} rig {r['rig_s']:8.0f} s  graph {r['wall_s']:6.1f} s (x{r['rtf']:6.0f}, "
              f"{r['sequence_gaps']} lost)  model alone {r['model_only_s']:6.1f} s  ratio {r['wall_s'] / r['model_only_s']:5.1f}"
              f"  CPU {r['cpu_s']:6.1f} s ({r['messages_recorded']} messages, "
              f"{r['cpu_us_per_recorded_message']:.0f} µs each)")
    print(f"analysis and report {analysis_s:.1f} s; total {total_wall_s:.1f} s against {model_total:.1f} s of model "
          f"alone (x{total_wall_s / model_total:.1f}); wrote {RESULTS}")


if __name__ == "__main__":
    main()

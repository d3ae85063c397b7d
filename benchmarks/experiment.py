"""Benchmark of the paper programme: the ROS graph against the model alone (the baseline of issue 14).

Run: ``.venv/bin/python benchmarks/experiment.py [--scale S]``. Writes benchmarks/results/experiment.json.

In one run, side by side:
- the whole ``tbm-rig experiment paper`` path: ``experiment.paper.run_paper`` (one graph per
  programme, sim time, flat out) and then the report (``cli.analyse.paper_report``);
- the model alone on the same three programmes, no ROS: ``PlcLogic.tick`` -> ``RigModel.step`` ->
  ``ThermoProbe`` in one loop, with the graph's step sizes (1 s thermal-only for the temperature
  test, 0.1 s blocks with the dynamics model for the other two), so that ``total_wall_s /
  model_only_s`` is what the graph, the recorder and the analysis cost over the model's own work.
Each programme runs in both layouts (``--layouts``): the rig's nodes in one process
(`launch.groups`, the default) and each node in its own, with the same-run ratios separate /
grouped of wall time and of CPU per recorded message. On the grouped bags the report runs twice:
with an empty model-only cache (cold), then with the cache it filled (warm); the whole
``experiment paper`` is the grouped runs' wall time plus the report's, cold and warm, against the
model alone. Per run: ``rig_s``, ``wall_s``, ``rtf``, ``model_only_s``. ``--profile DIR`` writes a
cProfile of each grouped rig process (`nodes.group`). Beside each run: the messages its bag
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
from tbm_rig_ros.nodes.group import PROFILE_ENV
from tbm_rig_ros.paper.result_cache import CACHE_ENV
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


LAYOUTS = ("grouped", "separate")
"""The rig's nodes in one process (`launch.groups`, the default), or each in its own."""


def graph_runs(out: Path, scale: float, layout: str) -> tuple[dict, list[Path], float]:
    """Each programme through the graph in `layout`: per-run figures, the bags, the wall time."""
    started = time.monotonic()
    runs, bags = {}, []
    with contextlib.redirect_stdout(io.StringIO()):
        for name in RUNS:
            cpu_before = _cpu_s()
            (result,) = run_paper(out / layout, (name,), scale, out=io.StringIO(), grouped=layout == "grouped")
            runs[name] = _run_figures(result, _cpu_s() - cpu_before)
            bags.append(result.bag_path)
    return runs, bags, time.monotonic() - started


def report_s(bags: list[Path], out: Path, cache: Path) -> tuple[float, float]:
    """(wall, CPU) seconds of the report on `bags` with the model-only cache in `cache`."""
    started, cpu_before = time.monotonic(), _cpu_s()
    saved = os.environ.get(CACHE_ENV)
    os.environ[CACHE_ENV] = str(cache)
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            code = paper_report(bags, out)
    finally:
        os.environ.pop(CACHE_ENV) if saved is None else os.environ.__setitem__(CACHE_ENV, saved)
    if code != 0:
        raise SystemExit(f"the report failed (exit {code})")
    return time.monotonic() - started, _cpu_s() - cpu_before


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
    parser.add_argument("--layouts", default=",".join(LAYOUTS), help="comma-separated: grouped, separate")
    parser.add_argument("--profile", type=Path, default=None, metavar="DIR",
                        help="profile each grouped rig process into DIR/<group>.prof (cProfile: slower)")
    args = parser.parse_args()
    if args.profile:
        os.environ[PROFILE_ENV] = str(args.profile.resolve())
    programs = paper_programs(RUNS, args.scale)
    model = {name: model_only_s(p, VIBRATION_RUNS[name]) for name, p in programs.items()}
    model_total = sum(model.values())
    layouts: dict[str, dict] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for layout in args.layouts.split(","):
            runs, bags, runs_s = graph_runs(Path(tmp), args.scale, layout)
            for name in runs:
                runs[name]["model_only_s"] = model[name]
            layouts[layout] = {"runs": runs, "runs_wall_s": runs_s}
            if layout == "grouped":
                layouts[layout].update(_reports(bags, Path(tmp), runs_s, model_total))
    report = {"scale": args.scale, "layouts": layouts, "model_only_s": model_total,
              "separate_over_grouped": _ratios(layouts),
              "machine": {"python": platform.python_version(), "cpus": os.cpu_count(),
                          "load_at_end": os.getloadavg()}}
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
    _print(report)


def _reports(bags: list[Path], tmp: Path, runs_s: float, model_total: float) -> dict:
    """The report with a cold cache (an empty directory), then warm (the same directory again),
    and the whole `experiment paper` each way: the runs' wall time plus the report's."""
    cache = tmp / "cache"
    cold_s, cold_cpu = report_s(bags, tmp / "report_cold", cache)
    warm_s, warm_cpu = report_s(bags, tmp / "report_warm", cache)
    return {"report_cold_s": cold_s, "report_cold_cpu_s": cold_cpu, "report_warm_s": warm_s,
            "report_warm_cpu_s": warm_cpu, "total_cold_s": runs_s + cold_s, "total_warm_s": runs_s + warm_s,
            "total_warm_s_over_model_only_s": (runs_s + warm_s) / model_total}


def _ratios(layouts: dict) -> dict:
    """Per run, separate / grouped: wall time and CPU per recorded message (same-run ratios)."""
    if not set(LAYOUTS) <= set(layouts):
        return {}
    grouped, separate = layouts["grouped"]["runs"], layouts["separate"]["runs"]
    return {name: {"wall": separate[name]["wall_s"] / grouped[name]["wall_s"],
                   "cpu_per_recorded_message": separate[name]["cpu_us_per_recorded_message"]
                   / grouped[name]["cpu_us_per_recorded_message"]} for name in grouped}


def _print(report: dict) -> None:
    for layout, figures in report["layouts"].items():
        for name, r in figures["runs"].items():
            print(f"{layout:8s} {name:12s} rig {r['rig_s']:8.0f} s  graph {r['wall_s']:6.1f} s (x{r['rtf']:6.0f}, "
                  f"{r['sequence_gaps']} lost)  model alone {r['model_only_s']:6.1f} s  "
                  f"CPU {r['cpu_s']:6.1f} s ({r['messages_recorded']} messages, "
                  f"{r['cpu_us_per_recorded_message']:.0f} µs each)")
    for name, ratio in report["separate_over_grouped"].items():
        print(f"separate / grouped {name:12s} wall x{ratio['wall']:.2f}, CPU per recorded message "
              f"x{ratio['cpu_per_recorded_message']:.2f}")
    grouped = report["layouts"].get("grouped", {})
    if "total_warm_s" in grouped:
        print(f"experiment paper (grouped): runs {grouped['runs_wall_s']:.1f} s + report cold "
              f"{grouped['report_cold_s']:.1f} s / warm {grouped['report_warm_s']:.1f} s = "
              f"{grouped['total_cold_s']:.1f} s cold, {grouped['total_warm_s']:.1f} s warm, against "
              f"{report['model_only_s']:.1f} s of model alone (x{grouped['total_warm_s_over_model_only_s']:.1f} warm); "
              f"wrote {RESULTS}")


if __name__ == "__main__":
    main()

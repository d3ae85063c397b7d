"""`tbm-rig experiment [paper]`: run a PLC programme (or the paper's three) through the graph,
record one bag per run, then analyse."""

from __future__ import annotations

import argparse
import contextlib
import sys
import time
from pathlib import Path

from tbm_rig_ros.cli._common import exit_code, profile_choices
from tbm_rig_ros.cli.analyse import add_no_cache, paper_report, single_bag


def register(sub) -> argparse.ArgumentParser:
    exp = sub.add_parser("experiment", help="run a PLC program through the graph, record, analyse")
    exp.add_argument("suite", nargs="?", choices=["paper"],
                     help="paper: the paper's temperature test, vibration test and speed sweep, "
                          "one bag each, then DIR/report.html")
    exp.add_argument("--out", type=Path, help="output directory (default runs/default, runs/paper)")
    exp.add_argument("--runs", default="temperature,vibration,speed_sweep",
                     help="paper: comma-separated subset of temperature, vibration, speed_sweep")
    exp.add_argument("--scale", type=float, default=1.0,
                     help="paper: holds and cooling last this fraction of the protocol's (0 < f ≤ 1)")
    exp.add_argument("--program", type=Path, help="PLC program YAML (default: 5000 N, 20 rpm, 30 µm)")
    exp.add_argument("--graph", type=Path, help="graph YAML (default: the packaged rig)")
    exp.add_argument("--timeout-s", type=float, default=1800.0, help="wall-time limit per run")
    exp.add_argument("--profile", choices=profile_choices(), default="physical",
                     help="model profile of the simulator (and of the analysis)")
    exp.add_argument("--plc-lead-ticks", type=int, default=None, metavar="N",
                     help="the PLC ticks up to N simulator steps ahead of /clock (default 32; 0 = "
                          "lockstep, one round trip per step): the same bags, and an interlock "
                          "acts within N + 1 steps of rig time")
    exp.add_argument("--separate-processes", action="store_true",
                     help="every node in a process of its own (default: the rig's nodes share one "
                          "process and executor; the recorder has its own; the same bags)")
    add_no_cache(exp)
    exp.set_defaults(func=run)
    return exp


def run(args) -> int:
    from tbm_rig_ros.experiment.run import DEFAULT_PROGRAM, run_experiment
    from tbm_rig_ros.model import Profile
    from tbm_rig_ros.plc import load_program
    if args.suite == "paper":
        return _paper(args)
    args.out = args.out or Path("runs/default")
    program = load_program(args.program or DEFAULT_PROGRAM)       # a bad or missing program: exit 2
    lead_ticks = _lead_ticks(args)
    try:
        with _live_bar(program) as progress:
            result = run_experiment(args.out, program, args.graph, timeout_s=args.timeout_s,
                                    profile=Profile(args.profile), progress=progress, lead_ticks=lead_ticks,
                                    grouped=not args.separate_processes)
    except Exception as exc:
        code = exit_code(exc)
        if code is None:
            raise
        # this catch adds what the one line of cli.main cannot: where the bag of the failed run is
        print(f"tbm-rig experiment: FAILED: {exc}", file=sys.stderr)
        if (args.out / "bag" / "metadata.yaml").exists():
            print(f"tbm-rig experiment: the bag up to the failure: {args.out / 'bag'}", file=sys.stderr)
        return code
    print(f"[experiment] program '{result.program.name}' done in {result.wall_s:.1f} s wall "
          f"for {result.program.duration_s:g} s of rig time")
    print(f"[experiment] bag: {result.bag_path}")
    return single_bag(result.bag_path, args.out)


@contextlib.contextmanager
def _live_bar(program):
    """On a terminal, a live bar for the run (its progress callback); else None: the run then
    prints a plain line every tenth of the programme."""
    from tbm_rig_ros.experiment.progress import LiveBar, is_terminal
    if not is_terminal(sys.stdout):
        yield None
        return
    with LiveBar(sys.stdout) as bar:
        yield bar.run(f"experiment {program.name}", program)


def _paper(args) -> int:
    from tbm_rig_ros.experiment.paper import run_paper
    from tbm_rig_ros.model import Profile
    out = args.out or Path("runs/paper")
    started = time.monotonic()
    # a failed run is an ExperimentError naming the run and its log: cli.main reports it
    results = run_paper(out, tuple(r.strip() for r in args.runs.split(",") if r.strip()), args.scale,
                        Profile(args.profile), timeout_s=args.timeout_s, lead_ticks=_lead_ticks(args),
                        grouped=not args.separate_processes)
    code = paper_report([r.bag_path for r in results], out, use_cache=not args.no_cache)
    print(f"[paper] done in {time.monotonic() - started:.1f} s wall; report: {out / 'report.html'}")
    return code


def _lead_ticks(args) -> int:
    from tbm_rig_ros.experiment.run import PLC_LEAD_TICKS
    from tbm_rig_ros.plc.lead import Lead
    return Lead(PLC_LEAD_TICKS if args.plc_lead_ticks is None else args.plc_lead_ticks).ticks

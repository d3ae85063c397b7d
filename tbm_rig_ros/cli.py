"""`tbm-rig`: the project's command line. Subcommands import what they need lazily, so that
`tbm-rig analyse` works where rclpy is not installed."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tbm_rig_ros.cli_common import one_line


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    if not hasattr(args, "func"):
        parser.print_help()
        return 2
    try:
        return args.func(args)
    except KeyboardInterrupt:
        # Ctrl-C is a normal way to stop: whatever was running has closed its files on the way
        # out (graphs are stopped by the launcher, bags closed by the recorder), so no traceback.
        print("tbm-rig: interrupted", file=sys.stderr)
        return 130


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="tbm-rig", description=__doc__)
    sub = parser.add_subparsers()
    up = sub.add_parser("up", help="start the rig's node graph (Ctrl-C stops it)")
    up.add_argument("graph", nargs="?", type=Path, help="graph YAML (default: the packaged rig)")
    up.add_argument("--without", action="append", default=[], metavar="NODE",
                    help="leave a node out: a real device publishes its topics instead, and the "
                         "graph runs on the wall clock (repeatable)")
    up.add_argument("--wall-clock", action="store_true",
                    help="run on the wall clock (HIL pacing) even with no node left out")
    up.set_defaults(func=_cmd_up)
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
    exp.add_argument("--profile", choices=["physical", "paper"], default="physical",
                     help="model profile of the simulator (and of the analysis)")
    exp.set_defaults(func=_cmd_experiment)
    ana = sub.add_parser("analyse", help="measured vs model table from a bag, or the paper report from "
                                          "several (no ROS needed)")
    ana.add_argument("bag", type=Path, nargs="+")
    ana.add_argument("--out", type=Path, help="one bag: also write analysis.txt and analysis.csv here; "
                                              "paper report: its directory (default runs/paper_report)")
    ana.add_argument("--report", action="store_true",
                     help="the paper report (report.html, tables/, figures/) even for one bag")
    ana.set_defaults(func=_cmd_analyse)
    mod = sub.add_parser("model", help="the model's analogues of the paper's Figs 5–7, 9–11 and Section 2.1")
    mod.add_argument("--out", type=Path, default=Path("runs/model"), help="CSV and PNG output directory")
    mod.set_defaults(func=_cmd_model)
    dyn = sub.add_parser("dynamics", help="the model's analogues of the paper's Figs 12 and 13")
    dyn.add_argument("--out", type=Path, default=Path("runs/dynamics"), help="CSV and PNG output directory")
    dyn.add_argument("--profile", choices=["physical", "paper"], default="physical")
    dyn.set_defaults(func=_cmd_dynamics)
    from tbm_rig_ros import cli_bag, cli_fit, cli_play, cli_record
    cli_fit.register(sub)
    cli_bag.register(sub)
    cli_play.register(sub)
    cli_record.register(sub)
    return parser


def _cmd_up(args) -> int:
    from tbm_rig_ros.experiment import DEFAULT_GRAPH
    from tbm_rig_ros.launch import GraphError, hardware_in_the_loop, load_graph, run_graph
    try:
        graph = load_graph(args.graph or DEFAULT_GRAPH)
        hil = hardware_in_the_loop(graph, args.without) if args.without or args.wall_clock else None
    except (GraphError, OSError) as exc:
        print(f"tbm-rig up: {exc}", file=sys.stderr)
        return 2
    if hil is not None:
        print("\n".join(f"[up] {line}" for line in hil.describe()), flush=True)
        graph = hil.graph
    return run_graph(graph)


def _cmd_experiment(args) -> int:
    from tbm_rig_ros.experiment import ExperimentError, run_experiment
    from tbm_rig_ros.model import Profile
    from tbm_rig_ros.plc import PlcInputError
    if args.suite == "paper":
        return _cmd_experiment_paper(args)
    args.out = args.out or Path("runs/default")
    try:
        result = run_experiment(args.out, args.program, args.graph, timeout_s=args.timeout_s,
                                profile=Profile(args.profile))
    except (ExperimentError, PlcInputError, RuntimeError) as exc:
        print(f"tbm-rig experiment: FAILED: {exc}", file=sys.stderr)
        if (args.out / "bag" / "metadata.yaml").exists():
            print(f"tbm-rig experiment: the bag up to the failure: {args.out / 'bag'}", file=sys.stderr)
        return 1
    print(f"[experiment] program '{result.program.name}' done in {result.wall_s:.1f} s wall "
          f"for {result.program.duration_s:g} s of rig time")
    print(f"[experiment] bag: {result.bag_path}")
    return _analyse(result.bag_path, args.out)


def _cmd_experiment_paper(args) -> int:
    import time

    from tbm_rig_ros.experiment import ExperimentError
    from tbm_rig_ros.model import Profile
    from tbm_rig_ros.paper_experiment import run_paper
    from tbm_rig_ros.plc import PlcInputError
    out = args.out or Path("runs/paper")
    started = time.monotonic()
    try:
        results = run_paper(out, tuple(r.strip() for r in args.runs.split(",") if r.strip()), args.scale,
                            Profile(args.profile), timeout_s=args.timeout_s)
    except (ExperimentError, PlcInputError, RuntimeError) as exc:
        print(f"tbm-rig experiment paper: FAILED: {exc}", file=sys.stderr)
        return 1
    code = _paper_report([r.bag_path for r in results], out)
    print(f"[paper] done in {time.monotonic() - started:.1f} s wall; report: {out / 'report.html'}")
    return code


def _cmd_model(args) -> int:
    from tbm_rig_ros.analysis.model_table import text_table, write_table_csv
    from tbm_rig_ros.analysis.paper_model import build_report
    from tbm_rig_ros.analysis.plots import draw_all
    report = build_report()
    print(text_table(report))
    paths = draw_all(report.figures, args.out)
    paths.append(write_table_csv(report.rows, args.out / "model_table.csv"))
    print(f"\n[model] wrote {len(paths)} files to {args.out}: " + ", ".join(p.name for p in paths))
    return 0


def _cmd_dynamics(args) -> int:
    from tbm_rig_ros.analysis import dynamics_table as table
    from tbm_rig_ros.analysis.paper_dynamics import bifurcation, stability, vibration
    from tbm_rig_ros.analysis.plots import draw_all
    from tbm_rig_ros.model import profile_parameters
    rig = profile_parameters(args.profile)
    stab_rows, stab_figs = stability(rig)
    print(table.stability_text(stab_rows) + "\n")
    branches, bif_fig = bifurcation(rig)
    print(table.bifurcation_text(branches) + "\n")
    vib_rows, vib_figs = vibration(rig)
    print(table.vibration_text(vib_rows))
    paths = draw_all(stab_figs + [bif_fig] + vib_figs, args.out)
    paths += [table.write_rows_csv(stab_rows, args.out / "fig12_stability.csv"),
              table.write_rows_csv(vib_rows, args.out / "fig13_vibration.csv")]
    print(f"\n[dynamics] wrote {len(paths)} files to {args.out}")
    return 0


def _cmd_analyse(args) -> int:
    if len(args.bag) > 1 or args.report:
        return _paper_report(args.bag, args.out or Path("runs/paper_report"))
    return _analyse(args.bag[0], args.out)


def _paper_report(bags: list[Path], out: Path) -> int:
    from tbm_rig_ros.analysis import AnalysisError
    from tbm_rig_ros.analysis.paper_report import build_paper_report
    from tbm_rig_ros.analysis.paper_rows import text_table
    try:
        report = build_paper_report(bags, out, progress=lambda m: print(f"[analyse] {m}", flush=True))
    except AnalysisError as exc:
        print(f"tbm-rig analyse: {one_line(exc)}", file=sys.stderr)
        return 1
    with_paper = [r for r in report.rows if r.paper is not None]
    print(f"[analyse] {len(with_paper)} of {len(report.rows)} comparison rows carry a published number "
          f"(all rows: {out / 'tables' / 'comparison.csv'}):")
    print(text_table(with_paper))
    for line in report.findings + report.not_compared:
        print(f"[analyse] {line}")
    print(f"[analyse] wrote {len(report.paths)} files; report: {out / 'report.html'}")
    return 0


def _analyse(bag: Path, out: Path | None) -> int:
    from tbm_rig_ros.analysis import AnalysisError, analyse_bag, write_analysis
    try:
        analysis = analyse_bag(bag)
    except AnalysisError as exc:
        print(f"tbm-rig analyse: {one_line(exc)}", file=sys.stderr)
        return 1
    print(analysis.as_text())
    if out is not None:
        paths = write_analysis(analysis, out)
        print(f"[analyse] wrote {', '.join(str(p) for p in paths)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

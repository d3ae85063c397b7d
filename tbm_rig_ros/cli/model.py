"""`tbm-rig model`: the model's analogues of the paper's Figs 5–7, 9–11 and Section 2.1.

`tbm-rig model --assembly [--json] [--profile P]`: cold clearance, preload, stiffness, heat,
temperatures and vibration under each order of assembly (`fit.assembly`) at 2 / 5 / 8 kN and
25 / 30 / 35 µm, 20 rpm (writes no files)."""

from __future__ import annotations

import argparse
from pathlib import Path

from tbm_rig_ros.cli._common import UsageError, profile_choices


def register(sub) -> argparse.ArgumentParser:
    mod = sub.add_parser("model", help="the model's analogues of the paper's Figs 5–7, 9–11 and Section 2.1")
    mod.add_argument("--out", type=Path, default=Path("runs/model"), help="CSV and PNG output directory")
    mod.add_argument("--json", action="store_true",
                     help="print every row of the model table (or the --sensitivity result) as JSON (and write "
                          "no files)")
    what = mod.add_mutually_exclusive_group()
    what.add_argument("--provenance", action="store_true",
                      help="list every model parameter with its value, kind and source (and write no files)")
    what.add_argument("--sensitivity", action="store_true",
                      help="each headline quantity over the assumed inputs' plausible ranges: its band, the inputs "
                           "that dominate it, and each claim's verdict over the ranges (with --json: as JSON); "
                           "1-3 minutes on two cores, then cached")
    mod.add_argument("--samples", type=int, default=32,
                     help="--sensitivity: Sobol' base samples N, a power of 2 (default 32: N (k + 2) runs)")
    mod.add_argument("--trajectories", type=int, default=4, help="--sensitivity: Morris trajectories (default 4)")
    mod.add_argument("--no-cache", action="store_true", help="--sensitivity: recompute, and store nothing")
    mod.add_argument("--assembly", action="store_true",
                     help="heat, stiffness and vibration under each order of assembly (fit.assembly) at the "
                          "paper's loads and interferences (with --json: as JSON; writes no files)")
    mod.add_argument("--profile", choices=profile_choices(), default="physical",
                     help="the profile whose parameters --provenance or --assembly use (default: physical)")
    mod.set_defaults(func=run)
    return mod


def run(args) -> int:
    if args.assembly:
        return _run_assembly(args)
    if args.sensitivity:
        return _sensitivity(args)
    if args.provenance:
        from tbm_rig_ros.model.profiles import profile_parameter_sources
        from tbm_rig_ros.paper.model_table import provenance_text
        print(provenance_text(profile_parameter_sources(args.profile), args.profile))
        return 0
    from tbm_rig_ros.paper.model_figures import build_report
    if args.json:
        from tbm_rig_ros.paper.model_table import model_json
        print(model_json(build_report().rows))
        return 0
    from tbm_rig_ros.paper.model_table import model_text, write_table_csv
    from tbm_rig_ros.paper.plots import draw_all
    report = build_report()
    print(model_text(report))
    paths = draw_all(report.figures, args.out)
    paths.append(write_table_csv(report.rows, args.out / "model_table.csv"))
    print(f"\n[model] wrote {len(paths)} files to {args.out}: " + ", ".join(p.name for p in paths))
    return 0


def _sensitivity(args) -> int:
    import sys
    from tbm_rig_ros.paper.errors import PaperError
    from tbm_rig_ros.paper.sensitivity import Design, sensitivity
    from tbm_rig_ros.paper.sensitivity_text import sensitivity_json, sensitivity_text
    try:
        design = Design(sobol_n=args.samples, morris_r=args.trajectories)
    except PaperError as exc:
        raise UsageError(f"--samples {args.samples} / --trajectories {args.trajectories} refused: {exc}") from None
    result = sensitivity(args.profile, design, use_cache=not args.no_cache,
                         progress=lambda m: print(f"[model] {m}", file=sys.stderr, flush=True))
    print(sensitivity_json(result) if args.json else sensitivity_text(result))
    return 0


def _run_assembly(args) -> int:
    if args.provenance or args.sensitivity:
        raise UsageError(f"--assembly and --{'provenance' if args.provenance else 'sensitivity'} cannot be combined")
    import json

    from tbm_rig_ros.paper.assembly_table import (assembly_dynamics, assembly_dynamics_text, assembly_json,
                                                  assembly_rows, assembly_text)
    rows = assembly_rows(args.profile)
    dynamics = assembly_dynamics(args.profile)
    if args.json:
        print(json.dumps({"quasi_static": json.loads(assembly_json(rows)), "dynamics": dynamics}, indent=1))
    else:
        print(assembly_text(rows) + "\n\n" + assembly_dynamics_text(dynamics))
    return 0

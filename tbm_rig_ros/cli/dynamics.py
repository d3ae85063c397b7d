"""`tbm-rig dynamics`: the model's analogues of the paper's Figs 12 and 13, or (`--json`) the
bearing's exponent, motion class and every sensor's orders per speed and interference."""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

from tbm_rig_ros.cli._common import UsageError, profile_choices


def register(sub) -> argparse.ArgumentParser:
    dyn = sub.add_parser("dynamics", help="the model's analogues of the paper's Figs 12 and 13")
    dyn.add_argument("--out", type=Path, default=Path("runs/dynamics"), help="CSV and PNG output directory")
    dyn.add_argument("--profile", choices=profile_choices(), default="physical")
    dyn.add_argument("--json", action="store_true",
                     help="print per speed and interference: exponent, motion class, orders (mean, sd)")
    dyn.add_argument("--speeds", type=float, nargs="+", default=None,
                     help="cutter speeds (rpm): of --json, or of Fig. 12 and the bifurcation grid (default: the "
                          "paper's 10, 20, 30, 40)")
    dyn.add_argument("--interferences", type=float, nargs="+", default=None, help="interferences (µm) of --json")
    dyn.add_argument("--seeds", type=int, default=8, help="chipping realisations per point (>= 2; default 8)")
    dyn.add_argument("--duration", type=float, default=20.0, help="seconds of rig time per realisation")
    dyn.add_argument("--workers", type=int, default=min(2, os.cpu_count() or 1), help="parallel processes")
    dyn.set_defaults(func=run)
    return dyn


def _check(args) -> None:
    """`UsageError` for an option out of range (before any simulation)."""
    if args.seeds < 2:
        raise UsageError(f"--seeds {args.seeds} refused: at least 2 realisations give a standard deviation")
    if not 3.0 < args.duration <= 600.0:
        raise UsageError(f"--duration {args.duration:g} refused: allowed (3, 600] s (the first 2 s are dropped)")
    if args.workers < 1:
        raise UsageError(f"--workers {args.workers} refused: at least 1")


def run(args) -> int:
    from tbm_rig_ros.model import profile_parameters
    _check(args)
    rig = profile_parameters(args.profile)
    return _json(args, rig) if args.json else _figures(args, rig)


def _json(args, rig) -> int:
    from tbm_rig_ros.paper import dynamics_grid as grid
    data = grid.dynamics_grid(rig, args.profile, tuple(args.speeds or grid.GRID_SPEEDS_RPM),
                              tuple(args.interferences or grid.GRID_INTERFERENCES_UM), tuple(range(args.seeds)),
                              args.duration, workers=args.workers)
    print(json.dumps(data, indent=2))
    return 0


def _figures(args, rig) -> int:
    from tbm_rig_ros.paper import dynamics_table as table
    from tbm_rig_ros.paper.dynamics_figures import (FIG12_SPEEDS_RPM, bifurcation, bifurcation_grid, stability,
                                                    vibration)
    from tbm_rig_ros.paper.plots import draw_all
    speeds = tuple(args.speeds) if args.speeds else FIG12_SPEEDS_RPM
    stab_rows, stab_figs = stability(rig, speeds)
    print(table.stability_text(stab_rows) + "\n")
    branches, bif_fig = bifurcation(rig)
    print(table.bifurcation_text(branches) + "\n")
    grid = bifurcation_grid(rig, speeds)
    print(table.grid_text(grid) + "\n")
    vib_rows, vib_figs, _ = vibration(rig, tuple(range(args.seeds)), args.duration, args.workers)
    print(table.vibration_text(vib_rows))
    paths = draw_all(stab_figs + [bif_fig] + vib_figs, args.out)
    paths += [table.write_rows_csv(stab_rows, args.out / "fig12_stability.csv"),
              table.write_rows_csv(grid, args.out / "fig12_grid.csv"),
              table.write_rows_csv(vib_rows, args.out / "fig13_vibration.csv")]
    print(f"\n[dynamics] wrote {len(paths)} files to {args.out}")
    return 0

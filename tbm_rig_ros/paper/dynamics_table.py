"""The `tbm-rig dynamics` tables as text and CSV."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np

from tbm_rig_ros.analysis.table import Column, text_table, write_csv
from tbm_rig_ros.paper.dynamics_figures import (FIG12_INTERFERENCE_UM, FIG12_LOAD_N, POINT_TOL, GridPoint,
                                                StabilityRow, VibrationRow)
from tbm_rig_ros.analysis.hold_signals import OrderBase
from tbm_rig_ros.paper.dynamics_stats import BAND_SD, TONE_FACTOR, CoherentOrder, chipping_3x_text
from tbm_rig_ros.paper.published import PAPER_VIBRATION_LOAD_N, PAPER_VIBRATION_SPEED_RPM

STABILITY_COLUMNS = (Column("rpm", 4, ">"), Column("f_pass Hz", 9, ">"), Column("pts/pass", 8, ">"),
                     Column("pts/rev", 8, ">"), Column("λ(T) 1/s", 9, ">"), Column("λ(T/2)", 9, ">"),
                     Column("linear", 9, ">"), Column("f_n/f_pass", 10, ">"), Column("model verdict", 15, gap=2),
                     Column("paper"))
VIBRATION_COLUMNS = (Column("µm", 4, ">"), Column("peak", 13, ">"), Column("paper", 6, ">"), Column("in", 3, ">"),
                     Column("3X pass", 15, ">"), Column("coherent", 8, ">"), Column("noise", 7, ">"),
                     Column("tone", 5, ">"), Column("3X rot", 15, ">"),
                     Column("paper", 6, ">"), Column("in", 3, ">"), Column("Y peak", 7, ">"),
                     Column("Y 3X pass", 9, ">"))
GRID_COLUMNS = (Column("load N", 6, ">"), Column("clear. µm", 9, ">"), Column("rpm", 4, ">"),
                Column("pts/pass", 8, ">"), Column("λ 1/s", 9, ">"), Column("verdict", 15, gap=2))


def stability_text(rows: list[StabilityRow]) -> str:
    head = (f"Fig. 12 — {FIG12_LOAD_N:.0f} N, {FIG12_INTERFERENCE_UM:.0f} µm, transient solver, deterministic "
            f"forcing (chipping off); Poincaré points counted at {POINT_TOL:g} of the trajectory span; λ: the "
            "bearing subsystem's largest exponent (variational equations, QR) over T, and at T/2")
    lines = [head, text_table(STABILITY_COLUMNS, [
        [f"{r.speed_rpm:.0f}", f"{r.roller_pass_hz:.3f}", str(r.points_per_roller_pass), str(r.points_per_revolution),
         f"{r.lyapunov_per_s:.2f}", f"{r.lyapunov_half_record_per_s:.2f}", f"{r.linear_rate_per_s:.2f}",
         f"{r.natural_to_pass_ratio:.0f}", r.verdict, r.paper_claim] for r in rows])]
    if any(r.verdict != r.paper_claim for r in rows):
        lines.append(f"The model does not reproduce the paper's claim where the columns differ. Its largest exponent "
                     f"(the bearing subsystem's, T = {rows[0].lyapunov_record_s:g} s) is negative at every speed and "
                     "equals the linearised bearing's slowest decay: no chaos. Sections per roller pass show many "
                     "points because the deterministic forcing has several incommensurate periods (the roller pass, "
                     "the cage turn of the roller scatter, the cutter and head turns of the runout and rock path): "
                     "quasi-periodic, not chaotic. The contact natural frequency is hundreds of times the roller pass: "
                     "the bearing is quasi-static, and clearance chaos would need the roller pass near the natural "
                     "frequency (tens of thousands of rpm).")
    return "\n".join(lines)


def bifurcation_text(branches) -> str:
    """Distinct hub positions per roller pass at each speed (1 = period-1)."""
    counts = []
    for speed, xs in branches:
        span = float(np.ptp(xs)) if xs.size else 0.0
        spread = span / max(abs(float(np.mean(xs))), 1e-30) if xs.size else 0.0
        counts.append(f"{speed:g} rpm: {xs.size} passes, spread {spread:.1e}")
    return "Bifurcation diagram over speed (hub x once per roller pass, fast solver):\n  " + "; ".join(counts)


def grid_text(points: list[GridPoint]) -> str:
    head = ("Bifurcation grid over speed, operating clearance and load (fast solver, deterministic forcing; "
            "negative clearance = preload)")
    return "\n".join([head, text_table(GRID_COLUMNS, [
        [f"{g.load_n:.0f}", f"{g.clearance_um:+.0f}", f"{g.speed_rpm:.0f}", str(g.points_per_roller_pass),
         f"{g.lyapunov_per_s:.2f}", g.verdict] for g in points])])


def _yes(flag: bool) -> str:
    return "yes" if flag else "no"


def vibration_text(rows: list[VibrationRow]) -> str:
    head = (f"Fig. 13 — {PAPER_VIBRATION_LOAD_N:.0f} N, {PAPER_VIBRATION_SPEED_RPM:.0f} rpm, fast solver with "
            f"chipping, mean ± sd over {rows[0].seeds} seeds, seat X in the DH5980 band (Y: the disc sensor); "
            f"3X with X = roller pass or X = cutter rotation (the paper does not say); 'in': the paper's number "
            f"within mean ± {BAND_SD:g} sd; 'coherent': |mean over the seeds of the complex 3X|; 'noise': one "
            f"{rows[0].record_s:g} s record's chipping noise at 3X (rms, ∝ 1/√T); 'tone': the coherent 3X above "
            f"{TONE_FACTOR:g}x noise/√seeds")
    return "\n".join([head, text_table(VIBRATION_COLUMNS, [
        [f"{r.interference_um:.0f}", f"{r.peak_mps2:.3f} ± {r.peak_sd_mps2:.3f}", f"{r.paper_peak_mps2:.2f}",
         _yes(r.peak_inside), f"{r.order3_roller_pass_mps2:.4f} ± {r.order3_roller_pass_sd_mps2:.4f}",
         f"{r.order3_roller_pass_coherent_mps2:.4f}", f"{r.order3_roller_pass_noise_mps2:.4f}",
         _yes(r.order3_roller_pass_is_tone), f"{r.order3_rotation_mps2:.4f} ± {r.order3_rotation_sd_mps2:.4f}",
         f"{r.paper_order3_mps2:.3f}", _yes(r.order3_inside), f"{r.disc_peak_mps2:.3f}",
         f"{r.disc_order3_roller_pass_mps2:.4f}"] for r in rows]), _chipping_line(rows)])


def _chipping_line(rows: list[VibrationRow]) -> str:
    r = rows[0]
    third = CoherentOrder(r.order3_roller_pass_coherent_mps2, r.order3_roller_pass_noise_mps2, r.seeds, r.record_s)
    return (f"At {r.interference_um:.0f} µm, seat X: "
            + chipping_3x_text(third, OrderBase.ROLLER_PASS.frequency_hz(PAPER_VIBRATION_SPEED_RPM)))


def write_rows_csv(rows: list, path: Path) -> Path:
    """Dataclass rows (StabilityRow, VibrationRow, GridPoint) as CSV, one column per field."""
    fields = [f.name for f in dataclasses.fields(rows[0])]
    return write_csv(path, fields, [[getattr(r, f) for f in fields] for r in rows])

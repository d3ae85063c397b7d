"""The model's own dynamics in the paper report: Fig. 13 over chipping seeds, both sensors, both
order bases, and Fig. 12's bearing exponent with its convergence.

These rows are the model at the paper's vibration cases (5000 N, 20 rpm, 25/30/35 µm), not a
replay of a bag: mean ± sd over ``dynamics_stats.SEEDS``, the paper's number beside them, and
whether it falls inside mean ± 2 sd. Each order's row states its record length, the coherent amplitude
over the seeds against its noise (the tone rule of ``dynamics_stats``), one record's chipping noise at
that bin and the floors on both sides. The findings say whether the interference fit moves the
orders beyond the seed scatter, how the disc (Y) differs from the seat (X), and at which record
length chipping alone would give the paper's 3X.
"""

from __future__ import annotations

import numpy as np

from tbm_rig_ros.analysis.hold_signals import DEFAULT_ORDER_BASES, ORDERS, OrderBase
from tbm_rig_ros.analysis.workers import WorkerPool, pool_for
from tbm_rig_ros.model import RigParameters
from tbm_rig_ros.model.dynamics import DynamicsConfig
from tbm_rig_ros.paper.dynamics_figures import (FIG12_INTERFERENCE_UM, FIG12_SPEEDS_RPM, FIG13_DURATION_S,
                                                bearing_exponent, vibration)
from tbm_rig_ros.paper.dynamics_stats import (BAND_SD, SEEDS, TONE_FACTOR, PointStats, SensorStats, Spread,
                                              chipping_3x_text)
from tbm_rig_ros.paper.plots import Curve, Figure
from tbm_rig_ros.paper.published import (PAPER_FIG12_CLAIM, PAPER_FIG13_3X_MPS2, PAPER_FIG13_PEAK_MPS2,
                                         PAPER_OPTIMUM_INTERFERENCE_UM, PAPER_VIBRATION_LOAD_N, PAPER_VIBRATION_SPEED_RPM)
from tbm_rig_ros.paper.rows import PaperRow

SECTION = "model dynamics"
SENSOR_NAMES = {"seat_x": "seat X", "disc_y": "disc Y"}


PROFILE_NOTES = {"physical": "physical profile (assumed modal data and geometric errors)",
                 "paper": "paper profile (its bearing-path factor fitted on Fig. 17b's experiment 3X, 0.484 m/s²)"}


def _row(profile: str, figure: str, quantity: str, op: str, spread: Spread, paper=None, ref: str = "",
         note: str = "") -> PaperRow:
    inside = "" if paper is None else f"; the paper's {paper:g} is {'inside' if spread.contains(paper) else 'outside'} " \
                                      f"mean ± {BAND_SD:g} sd"
    return PaperRow(SECTION, figure, quantity, "m/s²", op, "model", None, spread.mean,
                    model_variant=f"model, {PROFILE_NOTES.get(profile, profile)}, fast solver with chipping, "
                                  f"{spread.n} seeds", paper=paper, paper_ref=ref,
                    note=f"sd {spread.sd:.3g}{inside}{'; ' + note if note else ''}")


def _sensor_rows(profile: str, um: float, sensor: str, stats: SensorStats) -> list[PaperRow]:
    op = f"{PAPER_VIBRATION_LOAD_N:.0f} N, {PAPER_VIBRATION_SPEED_RPM:.0f} rpm, {um:.0f} µm"
    seat = sensor == "seat_x"
    name = SENSOR_NAMES[sensor]
    rows = [_row(profile, "Fig. 13a", f"{name} peak", op, stats.peak_mps2, PAPER_FIG13_PEAK_MPS2[um] if seat else None,
                 "Fig. 13a, paper's simulation" if seat else ""),
            _row(profile, "—", f"{name} RMS", op, stats.rms_mps2)]
    for base in DEFAULT_ORDER_BASES:
        x_hz = base.frequency_hz(PAPER_VIBRATION_SPEED_RPM)
        for i, k in enumerate(ORDERS):
            paper = PAPER_FIG13_3X_MPS2[um] if seat and k == 3 and base is OrderBase.ROLLER_PASS else None
            rows.append(_row(profile, "Fig. 13b", f"{name} {k}X, X = {base.value} {x_hz:.4g} Hz", op,
                             stats.orders_mps2[base][i], paper, "Fig. 13b, paper's simulation" if paper else "",
                             _tone_note(stats, base, k)))
    return rows


def _tone_note(stats: SensorStats, base: OrderBase, k: int) -> str:
    i = ORDERS.index(k)
    c = stats.coherent_mps2[base][i]
    below, above = stats.floors_below_mps2[base][i].mean, stats.floors_above_mps2[base][i].mean
    verdict = "a tone" if stats.is_tone(base, k) else f"no tone (under {TONE_FACTOR:g}x its noise)"
    cross = "above both" if stats.above_floors(base, k) else "not above both"
    return (f"{verdict}: coherent over {c.n} seeds {c.coherent_mps2:.3g} against its noise "
            f"{c.coherent_noise_mps2:.2g}; one {stats.record_s:g} s record's chipping noise at this bin "
            f"{c.noise_mps2:.2g} (rms, ∝ 1/√T); floors at {k - 0.5:g}X / {k + 0.5:g}X {below:.3g} / {above:.3g} "
            f"({cross})")


def _interference_finding(profile: str, stats: dict[float, PointStats]) -> str:
    i3 = ORDERS.index(3)
    values = {um: s.sensors["seat_x"].orders_mps2[OrderBase.ROLLER_PASS][i3] for um, s in stats.items()}
    low, high = min(values), max(values)
    change = values[high].mean - values[low].mean
    scatter = float(np.hypot(values[high].sd, values[low].sd))
    text = ", ".join(f"{um:.0f} µm {v.mean:.4g} ± {v.sd:.2g}" for um, v in values.items())
    if abs(change) <= BAND_SD * scatter:
        return (f"model dynamics ({profile} profile): the interference fit does not move seat X's 3X (X = roller "
                f"pass) beyond the seed "
                f"scatter ({text} m/s²): at 25-35 µm the pair is preloaded with every roller loaded, so waviness and "
                f"roller scatter move the hub almost alike, and the rock contact (~8e6 N/m) rather than the pair "
                f"(~4e9 N/m) sets the stiffness through which they load the rig")
    return f"model dynamics ({profile} profile): the interference fit moves seat X's 3X (X = roller pass): {text} m/s²"


def _chipping_finding(profile: str, stats: dict[float, PointStats]) -> str:
    um = PAPER_OPTIMUM_INTERFERENCE_UM if PAPER_OPTIMUM_INTERFERENCE_UM in stats else min(stats)
    third = stats[um].sensors["seat_x"].coherent_mps2[OrderBase.ROLLER_PASS][ORDERS.index(3)]
    return (f"model dynamics ({profile} profile, {um:.0f} µm): seat X, X = roller pass: "
            + chipping_3x_text(third, OrderBase.ROLLER_PASS.frequency_hz(PAPER_VIBRATION_SPEED_RPM)))


def _y_finding(profile: str, stats: dict[float, PointStats]) -> str:
    s = stats[min(stats)]
    seat, disc = s.sensors["seat_x"], s.sensors["disc_y"]
    return (f"model dynamics ({profile} profile): the disc (Y) differs from the seat (X): peak {disc.peak_mps2.mean:.3g} against "
            f"{seat.peak_mps2.mean:.3g} m/s², RMS {disc.rms_mps2.mean:.3g} against {seat.rms_mps2.mean:.3g} m/s²: "
            "Y is driven by the rolling force and the rig's lateral mode, X by the normal force")


def exponent_rows(rig: RigParameters) -> tuple[list[PaperRow], Figure]:
    rows, curves = [], []
    for speed in FIG12_SPEEDS_RPM:
        config = DynamicsConfig(PAPER_VIBRATION_LOAD_N, speed, FIG12_INTERFERENCE_UM, rig=rig, include_chipping=False)
        lyap = bearing_exponent(config)
        op = f"{PAPER_VIBRATION_LOAD_N:.0f} N, {speed:.0f} rpm, {FIG12_INTERFERENCE_UM:.0f} µm"
        rows.append(PaperRow(SECTION, "Fig. 12", "largest Lyapunov exponent of the bearing subsystem", "1/s", op,
                             "model", None, lyap.largest_per_s, model_variant="model, deterministic forcing",
                             paper=PAPER_FIG12_CLAIM.get(speed),
                             note=f"variational equations with QR over {lyap.record_s:g} s; "
                                  f"{lyap.largest_at_half_per_s:.3f} /s at {lyap.half_record_s:g} s; the linearised "
                                  f"bearing's slowest decay {lyap.linear_rate_per_s:.3f} /s"))
        curves.append(Curve(f"{speed:.0f} rpm", lyap.series_t_s, lyap.series_largest_per_s))
    title = "Fig. 12 analogue: convergence of the bearing subsystem's largest exponent against record length"
    return rows, Figure("model_fig12_exponent_convergence", title, "record length (s)", "λ (1/s)", tuple(curves))


def model_dynamics(rigs: dict[str, RigParameters], seeds: tuple[int, ...] = SEEDS,
                   duration_s: float = FIG13_DURATION_S, workers: int | WorkerPool = 2
                   ) -> tuple[list[PaperRow], list[Figure], list[str]]:
    """Rows, figures and findings of the model's dynamics at the paper's cases, per profile (name ->
    parameters); the bearing exponent of the first (the bearing-path factor does not enter it).
    One pool of `workers` processes (or the open pool given) serves every profile and interference
    (`analysis.workers`)."""
    rows: list[PaperRow] = []
    figures: list[Figure] = []
    findings: list[str] = []
    with pool_for(workers.workers if isinstance(workers, WorkerPool) else workers,
                  workers if isinstance(workers, WorkerPool) else None) as pool:
        points = {profile: vibration(rig, seeds, duration_s, pool, prefix=f"model_{profile}_")[1:]
                  for profile, rig in rigs.items()}
    for profile, (figs, stats) in points.items():
        rows += [r for um, point in stats.items() for sensor, st in point.sensors.items()
                 for r in _sensor_rows(profile, um, sensor, st)]
        figures += figs
        findings += [_interference_finding(profile, stats), _y_finding(profile, stats),
                     _chipping_finding(profile, stats)]
    exp_rows, exp_figure = exponent_rows(next(iter(rigs.values())))
    return rows + exp_rows, figures + [exp_figure], findings

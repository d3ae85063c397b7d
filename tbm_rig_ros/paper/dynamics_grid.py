"""`tbm-rig dynamics --json`: per speed and interference, the bearing's exponent, the motion class,
and every sensor's peak, RMS and 1X-5X (X = roller pass and X = cutter rotation) over the seeds.

At each point: the bearing subsystem's largest exponent (``model.dynamics.lyapunov``) with its
record length and its value at half the record; the motion class from the per-roller-pass
Poincaré section of the deterministic model (fast solver, chipping off) and that exponent; and
``paper.dynamics_stats.point_statistics`` with chipping (mean and sd over the seeds). Each order
carries its record length, the coherent amplitude over the seeds with its noise, one record's
chipping noise at that bin, the tone verdict (``dynamics_stats``' rule) and the two-sided floor
cross-check.
"""

from __future__ import annotations

from typing import Any

from tbm_rig_ros.analysis.hold_signals import DEFAULT_ORDER_BASES, ORDERS, OrderBase
from tbm_rig_ros.analysis.workers import WorkerPool
from tbm_rig_ros.model import RigParameters
from tbm_rig_ros.model.dynamics import DynamicsConfig, Solver
from tbm_rig_ros.paper.dynamics_figures import (LYAPUNOV_RECORD_S, bearing_exponent, motion_class,
                                                roller_pass_section, surrogate_series)
from tbm_rig_ros.paper.dynamics_stats import (BAND_SD, DURATION_S, PAPER_3X_MPS2, SEEDS, TONE_FACTOR, PointStats,
                                              SensorStats, Spread, false_alarm_rate, order_index,
                                              point_statistics)
from tbm_rig_ros.paper.published import PAPER_VIBRATION_LOAD_N

GRID_SPEEDS_RPM = (10.0, 20.0, 30.0, 40.0)
GRID_INTERFERENCES_UM = (25.0, 30.0, 35.0)
ORDER_DEFINITIONS = {
    OrderBase.ROLLER_PASS.value: "X = Z f_cage, the roller-pass frequency (the varying-compliance frequency); "
                                 "f_cage = f_cutter (1 + gamma) / 2 with the outer ring turning",
    OrderBase.ROTATION.value: "X = f_cutter, the cutter's (and the outer rings') rotation",
}


def _spread(s: Spread) -> dict[str, float]:
    return {"mean": s.mean, "sd": s.sd}


def _order(stats: SensorStats, base: OrderBase, k: int, x_hz: float) -> dict[str, Any]:
    i = order_index(k)
    c = stats.coherent_mps2[base][i]
    return {"order": k, "frequency_hz": k * x_hz, **_spread(stats.orders_mps2[base][i]), "record_s": stats.record_s,
            "coherent_mps2": c.coherent_mps2, "coherent_noise_mps2": c.coherent_noise_mps2,
            "noise_mps2": c.noise_mps2, "tone": stats.is_tone(base, k),
            "floor_below_mean": stats.floors_below_mps2[base][i].mean,
            "floor_above_mean": stats.floors_above_mps2[base][i].mean, "above_floors": stats.above_floors(base, k)}


def _sensor(stats: SensorStats, speed_rpm: float) -> dict[str, Any]:
    orders = {base.value: [_order(stats, base, k, base.frequency_hz(speed_rpm)) for k in ORDERS]
              for base in DEFAULT_ORDER_BASES}
    third = stats.coherent_mps2[OrderBase.ROLLER_PASS][order_index(3)]
    return {"peak_mps2": _spread(stats.peak_mps2), "rms_mps2": _spread(stats.rms_mps2), "orders_mps2": orders,
            "chipping_record_s_for_paper_3x": [third.record_for_noise_s(a) for a in PAPER_3X_MPS2]}


def tone_rule(n_seeds: int) -> str:
    """The tone rule and its false-alarm rate at ``n_seeds``, as the JSON states it."""
    return (f"tone: |mean over the seeds of the complex amplitude at kX| > {TONE_FACTOR:g} x its noise "
            f"(sd of the complex amplitudes / sqrt(n)); false-alarm rate per order "
            f"{100 * false_alarm_rate(n_seeds):.2g} % at {n_seeds} seeds (circular Gaussian chipping); "
            "noise_mps2: one record's chipping noise at the bin (rms, for record_s; as 1/sqrt(T)); "
            f"above_floors: the cross-check, above the amplitudes at (k -/+ 1/2) X by {BAND_SD:g} combined sd; "
            "chipping_record_s_for_paper_3x: the record length at which the sensor's chipping noise alone reads "
            "the paper's lowest and highest 3X at its 3X (X = roller pass)")


def grid_point(rig: RigParameters, speed_rpm: float, interference_um: float, seeds: tuple[int, ...],
               duration_s: float, record_s: float, workers: int | WorkerPool) -> dict[str, Any]:
    deterministic = DynamicsConfig(PAPER_VIBRATION_LOAD_N, speed_rpm, interference_um, rig=rig,
                                   include_chipping=False)
    lyap = bearing_exponent(deterministic, record_s)
    result, section = roller_pass_section(deterministic, Solver.FAST, f"{speed_rpm:g} rpm, {interference_um:g} µm")
    verdict, points = motion_class(section, lyap.largest_per_s, surrogate_series(result))
    stats: PointStats = point_statistics(rig, PAPER_VIBRATION_LOAD_N, speed_rpm, interference_um, seeds, duration_s,
                                         workers)
    return {"speed_rpm": speed_rpm, "interference_um": interference_um,
            "lyapunov": {"largest_per_s": lyap.largest_per_s, "record_s": lyap.record_s,
                         "half_record_s": lyap.half_record_s, "largest_at_half_per_s": lyap.largest_at_half_per_s,
                         "linear_rate_per_s": lyap.linear_rate_per_s,
                         "contact_natural_frequency_hz": lyap.contact_natural_frequency_hz},
            "motion_class": verdict, "points_per_roller_pass": points,
            "sensors": {name: _sensor(s, speed_rpm) for name, s in stats.sensors.items()}}


def dynamics_grid(rig: RigParameters, profile: str, speeds=GRID_SPEEDS_RPM, interferences=GRID_INTERFERENCES_UM,
                  seeds: tuple[int, ...] = SEEDS, duration_s: float = DURATION_S,
                  record_s: float = LYAPUNOV_RECORD_S, workers: int = 1) -> dict[str, Any]:
    """Every point of the grid; one pool of `workers` processes serves them all (`analysis.workers`)."""
    with WorkerPool(workers) as pool:
        points = [grid_point(rig, s, um, seeds, duration_s, record_s, pool) for s in speeds for um in interferences]
    return {"profile": profile, "load_n": PAPER_VIBRATION_LOAD_N, "seeds": list(seeds), "duration_s": duration_s,
            "orders": ORDER_DEFINITIONS, "band": "DH5980 nominal band, first 2 s dropped",
            "tone_rule": tone_rule(len(seeds)), "paper_3x_mps2": list(PAPER_3X_MPS2), "points": points}

"""`tbm-rig dynamics --json`: per speed and interference, the bearing's exponent, the motion class,
and every sensor's peak, RMS and 1X-5X (X = roller pass and X = cutter rotation) over the seeds.

At each point: the bearing subsystem's largest exponent (``model.dynamics.lyapunov``) with its
record length and its value at half the record; the motion class from the per-roller-pass
Poincaré section of the deterministic model (fast solver, chipping off) and that exponent; and
``paper.dynamics_stats.point_statistics`` with chipping (mean and sd over the seeds).
"""

from __future__ import annotations

from typing import Any

from tbm_rig_ros.analysis.hold_signals import DEFAULT_ORDER_BASES, ORDERS, OrderBase
from tbm_rig_ros.analysis.workers import WorkerPool
from tbm_rig_ros.model import RigParameters
from tbm_rig_ros.model.dynamics import DynamicsConfig, Solver
from tbm_rig_ros.paper.dynamics_figures import (LYAPUNOV_RECORD_S, bearing_exponent, motion_class,
                                                roller_pass_section, surrogate_series)
from tbm_rig_ros.paper.dynamics_stats import (DURATION_S, SEEDS, PointStats, SensorStats, Spread,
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


def _sensor(stats: SensorStats, speed_rpm: float) -> dict[str, Any]:
    orders = {}
    for base in DEFAULT_ORDER_BASES:
        x_hz = base.frequency_hz(speed_rpm)
        orders[base.value] = [{"order": k, "frequency_hz": k * x_hz, **_spread(stats.orders_mps2[base][i]),
                               "floor_mean": stats.floors_mps2[base][i].mean, "tone": stats.is_tone(base, k)}
                              for i, k in enumerate(ORDERS)]
    return {"peak_mps2": _spread(stats.peak_mps2), "rms_mps2": _spread(stats.rms_mps2), "orders_mps2": orders}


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
            "orders": ORDER_DEFINITIONS, "band": "DH5980 nominal band, first 2 s dropped", "points": points}

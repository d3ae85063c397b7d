"""The model's headline quantities at the paper's cases, from one parameter set.

What a bearing engineer reads off the model, each at the paper's operating points (20 rpm; the
loads 2 / 5 / 8 kN; with the rig's fit, 30 µm, and without, 0 µm — ``model_figures``'s
conventions; steady temperatures at the profile's assembly temperature as ambient, as Figs 9-11; a
varied assembly temperature moves only the fit's thermal change, not the room):

* cheap (a few steady solves, ~70 ms): the Fig. 7 stiffness ratio, the fit's effect on the probe
  and on the cup at each load, the largest cup − probe difference, the roller temperature at
  2 and 8 kN and its rise, the rollers' time to 95 % of the rise at 5 kN, and the bearing
  subsystem's largest exponent (the linearised hub-on-bearings Jacobian's largest real part at
  5 kN, 30 µm: exactly −ζ ω of its slowest mode, ``dynamics.lyapunov``);
* expensive (one simulation, ~0.3 s): the seat sensor's peak and 3X (X = the roller pass) in
  the DH5980 band at 5 kN, 20 rpm, 30 µm, one chipping realisation (the same seed for every
  parameter set: common random numbers, so a difference is the parameters', not the chipping's).

``cheap_quantities`` and ``vibration_quantities`` take the parameters and the bearing damping
ratio (an input of the dynamics, not of ``RigParameters``) and return name -> value.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import tbm_rig_ros.analysis.hold_signals as hs
from tbm_rig_ros.analysis.replay import dh5980_band
from tbm_rig_ros.model import OperatingPoint, RigParameters
from tbm_rig_ros.model.dynamics import DynamicsConfig, Solver, simulate
from tbm_rig_ros.model.dynamics.lyapunov import bearing_exponent_linearised
from tbm_rig_ros.model.rig import steady_temperatures_c
from tbm_rig_ros.model.stiffness import stiffness_vs_interference
from tbm_rig_ros.model.thermal import Node
from tbm_rig_ros.model.thermal_curves import temperature_rise_vs_time
from tbm_rig_ros.paper.dynamics_stats import SETTLE_S, order_index, record_metrics
from tbm_rig_ros.paper.errors import PaperError
from tbm_rig_ros.paper.model_figures import FIG15_16_INTERFERENCE_UM
from tbm_rig_ros.paper.published import PAPER_FIG7_LOAD_N, PAPER_FIG7_N_PER_M, PAPER_THERMAL

__all__ = ["CHEAP", "HEADLINE_LOADS_N", "VIBRATION", "Quantity", "cheap_quantities", "default_damping_ratio",
           "vibration_quantities"]

HEADLINE_LOADS_N = (PAPER_THERMAL.low_load_n, 5000.0, PAPER_THERMAL.high_load_n)
DYNAMIC_LOAD_N, DYNAMIC_UM = 5000.0, FIG15_16_INTERFERENCE_UM[0]
VIBRATION_RECORD_S = 6.0
"""Simulated seconds per vibration sample (the first ``SETTLE_S`` dropped): 4 s of record, 0.25 Hz lines."""


@dataclass(frozen=True)
class Quantity:
    name: str
    unit: str
    text: str


def _kn(load_n: float) -> str:
    return f"{load_n / 1000:.0f}kN"


CHEAP: tuple[Quantity, ...] = (
    Quantity("fig7_stiffness_ratio", "×", "Fig. 7: radial stiffness at 20 µm / 5 µm, 2 kN"),
    *(Quantity(f"fit_effect_probe_{_kn(f)}", "K", f"probe with − without the fit, {f:.0f} N") for f in HEADLINE_LOADS_N),
    *(Quantity(f"fit_effect_cup_{_kn(f)}", "K", f"cup with − without the fit, {f:.0f} N") for f in HEADLINE_LOADS_N),
    Quantity("cup_minus_probe_max_k", "K", "largest (cup − probe) over the loads, with the fit"),
    Quantity("cup_without_minus_probe_max_k", "K", "largest (cup without the fit − probe with it) over the loads"),
    *(Quantity(f"probe_{_kn(f)}_c", "°C", f"steady probe with the fit, {f:.0f} N") for f in HEADLINE_LOADS_N),
    Quantity("roller_2kN_c", "°C", "steady roller temperature, 2000 N, with the fit"),
    Quantity("roller_8kN_c", "°C", "steady roller temperature, 8000 N, with the fit"),
    Quantity("roller_rise_k", "K", "roller rise 2000 → 8000 N"),
    Quantity("roller_time_to_95_min", "min", "rollers' time to 95 % of the rise from cold, 5000 N"),
    Quantity("exponent_per_s", "1/s", "bearing subsystem's largest exponent (linearised), 5 kN, 30 µm"),
)
VIBRATION: tuple[Quantity, ...] = (
    Quantity("seat_peak_mps2", "m/s²", "seat sensor peak, 5 kN, 20 rpm, 30 µm, one chipping seed"),
    Quantity("seat_3x_mps2", "m/s²", "seat sensor 3X (X = roller pass), 5 kN, 20 rpm, 30 µm, one chipping seed"),
)


def _steady(params: RigParameters, load_n: float, um: float, ambient_c: float) -> tuple[float, float, float]:
    """(cup, probe, roller) steady temperatures at ``load_n``, 20 rpm, ``um``."""
    op = OperatingPoint(radial_load_n=load_n, speed_rpm=PAPER_THERMAL.speed_rpm, interference_um=um,
                        ambient_temperature_c=ambient_c)
    temps = steady_temperatures_c(op, params)[0]
    return float(temps[Node.CUP]), float(temps[params.thermal.probe_node]), float(temps[Node.ROLLERS])


def _fig7_ratio(params: RigParameters) -> float:
    low, high = min(PAPER_FIG7_N_PER_M), max(PAPER_FIG7_N_PER_M)
    k = stiffness_vs_interference(params, PAPER_FIG7_LOAD_N, [low, high]).radial_stiffness_n_per_m
    return float(k[1] / k[0])


def cheap_quantities(params: RigParameters, damping_ratio: float, ambient_c: float | None = None) -> dict[str, float]:
    """Every quantity of ``CHEAP`` for one parameter set (``ambient_c`` default: its assembly temperature)."""
    with_um, without_um = FIG15_16_INTERFERENCE_UM
    room = params.fit.reference_temperature_c if ambient_c is None else float(ambient_c)
    w = {f: _steady(params, f, with_um, room) for f in HEADLINE_LOADS_N}
    wo = {f: _steady(params, f, without_um, room) for f in HEADLINE_LOADS_N}
    out = {"fig7_stiffness_ratio": _fig7_ratio(params)}
    for f in HEADLINE_LOADS_N:
        out[f"fit_effect_probe_{_kn(f)}"] = w[f][1] - wo[f][1]
        out[f"fit_effect_cup_{_kn(f)}"] = w[f][0] - wo[f][0]
    out["cup_minus_probe_max_k"] = max((w[f][0] - w[f][1] for f in HEADLINE_LOADS_N), key=abs)
    out["cup_without_minus_probe_max_k"] = max((wo[f][0] - w[f][1] for f in HEADLINE_LOADS_N), key=abs)
    for f in HEADLINE_LOADS_N:
        out[f"probe_{_kn(f)}_c"] = w[f][1]
    low, high = HEADLINE_LOADS_N[0], HEADLINE_LOADS_N[-1]
    out["roller_2kN_c"], out["roller_8kN_c"] = w[low][2], w[high][2]
    out["roller_rise_k"] = w[high][2] - w[low][2]
    out["roller_time_to_95_min"] = temperature_rise_vs_time(params, 5000.0, ambient_c=room).time_to_steady_s / 60.0
    out["exponent_per_s"] = bearing_exponent_linearised(_config(params, damping_ratio))
    return out


def default_damping_ratio() -> float:
    """The dynamics' bearing damping ratio when none is given (``DynamicsConfig``'s default)."""
    return float(next(f.default for f in dataclasses.fields(DynamicsConfig) if f.name == "bearing_damping_ratio"))


def _config(params: RigParameters, damping_ratio: float, interference_um: float = DYNAMIC_UM) -> DynamicsConfig:
    return DynamicsConfig(radial_load_n=DYNAMIC_LOAD_N, speed_rpm=PAPER_THERMAL.speed_rpm,
                          interference_um=interference_um, rig=params, bearing_damping_ratio=damping_ratio)


def vibration_quantities(params: RigParameters, damping_ratio: float, seed: int = 0,
                         interference_um: float = DYNAMIC_UM) -> dict[str, float]:
    """Every quantity of ``VIBRATION`` for one parameter set (one simulation; 30 µm unless told)."""
    result = simulate(_config(params, damping_ratio, interference_um), VIBRATION_RECORD_S, Solver.FAST, seed=seed)
    if not result.success:
        raise PaperError(f"the vibration sample's solver failed: {result.message}")
    fs = result.sample_rate_hz
    record = dh5980_band(result.seat_x_mps2, fs, fs)[int(round(SETTLE_S * fs)):]
    metrics = record_metrics(record, fs, PAPER_THERMAL.speed_rpm)
    return {"seat_peak_mps2": float(metrics["peak"]),
            "seat_3x_mps2": float(metrics[hs.OrderBase.ROLLER_PASS][order_index(3)])}

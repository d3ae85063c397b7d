"""Temperatures and thermal displacements of the rig versus load and time (paper Figs 9, 10, 11).

Pure functions of ``RigParameters`` returning frozen dataclasses of read-only arrays. Temperatures
are those of the lumped network (``thermal``) with the heat sources of ``heat``; steady curves solve
G T = q + g_amb T_amb, time curves step the exact matrix exponential from a cold start (every node
at the ambient). Displacements are ``thermal_displacement`` of the steady shaft and cone rises above
``params.fit.reference_temperature_c``.

``ambient_c=None`` means the reference temperature of the fit (20 deg C physical; the paper
profile's is the finite-element default, see ``paper_profile``): the rig runs where it was
assembled. The bearing friction follows the roller loads (``heat``), so the heat and the
temperatures depend on the interference (a fit that preloads the bearing loads every roller): the
steady state is the fixed point of ``rig.steady_temperatures_c``. Time curves hold the heat at
that steady value (the fit's part of it changes by well under 1 W over the rise).

The paper's own numbers live in ``tbm_rig_ros.paper.published``; nothing here returns them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TypedDict

import numpy as np

from tbm_rig_ros.rig_ranges import INTERFERENCE_INSTALLED_UM

from .errors import ModelInputError, require_in_range
from .parameters import OperatingPoint, RigParameters
from .rig import steady_temperatures_c, thermal_network
from .thermal import Node
from .thermal_displacement import thermal_displacement

__all__ = [
    "CURVES_INTERFERENCE_UM",
    "FIG9_DURATION_S",
    "FIG9_STEP_S",
    "FIG10_LOADS_N",
    "STEADY_FRACTION",
    "DisplacementCurves",
    "TemperatureCurves",
    "TimeCurves",
    "temperature_rise_vs_time",
    "temperatures_vs_load",
    "thermal_displacement_vs_load",
]

FIG10_LOADS_N = tuple(float(f) for f in range(2000, 8001, 1000))
"""Cutter loads of Figs 10 and 11 and of the temperature test: 2000-8000 N in 1000 N steps."""
FIG9_DURATION_S = 1800.0
"""Fig. 9 and the temperature test: 0.5 h per load."""
FIG9_STEP_S = 10.0
STEADY_FRACTION = 0.95
"""'Steady' = the node has covered this fraction of its rise from the cold start."""
MAX_TIME_STEPS = 100_000
CURVES_INTERFERENCE_UM = INTERFERENCE_INSTALLED_UM
"""The fit of Figs 9-11 (which state none): assumed to be the rig's installed one (`rig_ranges`)."""


def _frozen(values: Sequence[float] | np.ndarray) -> np.ndarray:
    array = np.array(values, dtype=float)
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class TemperatureCurves:
    """Steady node temperatures (deg C) versus cutter load (N); arrays are read-only."""

    loads_n: np.ndarray
    roller_c: np.ndarray
    cage_c: np.ndarray
    cone_c: np.ndarray
    cup_c: np.ndarray
    shaft_c: np.ndarray
    hub_c: np.ndarray
    body_c: np.ndarray
    heat_w: np.ndarray
    """Total heat entering the cutter at each load (W)."""
    speed_rpm: float
    interference_um: float
    ambient_c: float
    probe_node: Node = Node.HUB
    """The node the rig's probe reads (``ThermalParameters.probe_node``)."""

    def of(self, node: Node) -> np.ndarray:
        """The curve of one network node."""
        return getattr(self, _FIELD[node])

    @property
    def probe_c(self) -> np.ndarray:
        """The curve the rig's probe reads."""
        return self.of(self.probe_node)


@dataclass(frozen=True, eq=False)
class TimeCurves:
    """Node temperatures (deg C) at times ``t_s`` from a cold start at one load; read-only arrays."""

    t_s: np.ndarray
    roller_c: np.ndarray
    cage_c: np.ndarray
    cone_c: np.ndarray
    cup_c: np.ndarray
    shaft_c: np.ndarray
    hub_c: np.ndarray
    body_c: np.ndarray
    load_n: float
    speed_rpm: float
    ambient_c: float
    time_to_steady_s: float
    """Time for the rollers to cover STEADY_FRACTION of their rise (exact, not on the t_s grid)."""
    body_time_to_steady_s: float
    """The same for the probe's node (``probe_node``, the hub: the paper's tool body)."""

    def of(self, node: Node) -> np.ndarray:
        """The curve of one network node."""
        return getattr(self, _FIELD[node])


@dataclass(frozen=True, eq=False)
class DisplacementCurves:
    """Diametral thermal displacements (um) versus cutter load at steady state; read-only arrays.

    ``fit_change_um`` = ``shaft_um`` - ``cone_um`` (> 0 tightens); rises are above ``reference_c``.
    """

    loads_n: np.ndarray
    shaft_um: np.ndarray
    cone_um: np.ndarray
    fit_change_um: np.ndarray
    shaft_rise_k: np.ndarray
    cone_rise_k: np.ndarray
    speed_rpm: float
    ambient_c: float
    reference_c: float


_FIELD = {Node.ROLLERS: "roller_c", Node.CAGE: "cage_c", Node.CONE: "cone_c", Node.CUP: "cup_c",
          Node.SHAFT: "shaft_c", Node.HUB: "hub_c", Node.BODY: "body_c"}


class _NodeCurves(TypedDict):
    """The per-node fields of TemperatureCurves and TimeCurves (see ``_FIELD``)."""

    roller_c: np.ndarray
    cage_c: np.ndarray
    cone_c: np.ndarray
    cup_c: np.ndarray
    shaft_c: np.ndarray
    hub_c: np.ndarray
    body_c: np.ndarray


def _node_curves(temps: np.ndarray) -> _NodeCurves:
    """Read-only curves of every node from ``temps`` (one column per node)."""
    def curve(node: Node) -> np.ndarray:
        return _frozen(temps[:, node])

    return _NodeCurves(roller_c=curve(Node.ROLLERS), cage_c=curve(Node.CAGE), cone_c=curve(Node.CONE),
                       cup_c=curve(Node.CUP), shaft_c=curve(Node.SHAFT), hub_c=curve(Node.HUB),
                       body_c=curve(Node.BODY))


def _operating_points(params: RigParameters, loads_n: Sequence[float], speed_rpm: float,
                      interference_um: float, ambient_c: float | None) -> list[OperatingPoint]:
    ambient = params.fit.reference_temperature_c if ambient_c is None else ambient_c
    loads = np.atleast_1d(np.asarray(loads_n, dtype=float))
    if loads.ndim != 1 or loads.size == 0:
        raise ModelInputError(f"loads_n must be a non-empty sequence of loads in [0, 8000] N, got {loads_n!r}")
    return [OperatingPoint(radial_load_n=float(load), speed_rpm=speed_rpm,
                           interference_um=interference_um, ambient_temperature_c=ambient) for load in loads]


def _steady(params: RigParameters, ops: list[OperatingPoint]) -> tuple[np.ndarray, np.ndarray]:
    network = thermal_network(params)
    states = [steady_temperatures_c(op, params, network) for op in ops]
    return np.array([temps for temps, _, _ in states]), np.array([total for _, total, _ in states])


def temperatures_vs_load(params: RigParameters, loads_n: Sequence[float] = FIG10_LOADS_N,
                         speed_rpm: float = 20.0, interference_um: float = CURVES_INTERFERENCE_UM,
                         ambient_c: float | None = None) -> TemperatureCurves:
    """Steady temperature of every node versus cutter load (Fig. 10)."""
    ops = _operating_points(params, loads_n, speed_rpm, interference_um, ambient_c)
    temps, heat = _steady(params, ops)
    return TemperatureCurves(
        loads_n=_frozen([op.radial_load_n for op in ops]), **_node_curves(temps),
        heat_w=_frozen(heat), speed_rpm=float(speed_rpm), interference_um=float(interference_um),
        ambient_c=ops[0].ambient_temperature_c, probe_node=params.thermal.probe_node)


def temperature_rise_vs_time(params: RigParameters, load_n: float, duration_s: float = FIG9_DURATION_S,
                             step_s: float = FIG9_STEP_S, speed_rpm: float = 20.0,
                             ambient_c: float | None = None, interference_um: float = CURVES_INTERFERENCE_UM) -> TimeCurves:
    """Temperatures from a cold start at one load, by exact steps of ``step_s`` (Fig. 9), with the
    heat of the steady state held constant."""
    op = _operating_points(params, [load_n], speed_rpm, interference_um, ambient_c)[0]
    step = require_in_range("step_s", step_s, 1e-3, 3600.0)
    duration = require_in_range("duration_s", duration_s, 0.0, 86400.0)
    count = round(duration / step)
    if abs(count * step - duration) > 1e-9 * max(duration, 1.0) or count > MAX_TIME_STEPS:
        raise ModelInputError(f"duration_s must be a whole number (<= {MAX_TIME_STEPS}) of step_s = {step:g} s, "
                              f"got {duration_s!r}")
    network = thermal_network(params)
    heat = steady_temperatures_c(op, params, network)[2]
    ambient = op.ambient_temperature_c
    cold = np.full(len(Node), ambient)
    rows = [cold]
    for _ in range(count):
        rows.append(network.step(rows[-1], heat, ambient, round(step * 1e9)))
    temps = np.array(rows)
    return TimeCurves(
        t_s=_frozen(step * np.arange(count + 1)), **_node_curves(temps),
        load_n=op.radial_load_n, speed_rpm=op.speed_rpm, ambient_c=ambient,
        time_to_steady_s=network.rise_time_s(heat, ambient, cold, Node.ROLLERS, STEADY_FRACTION),
        body_time_to_steady_s=network.rise_time_s(heat, ambient, cold, params.thermal.probe_node, STEADY_FRACTION))


def thermal_displacement_vs_load(params: RigParameters, loads_n: Sequence[float] = FIG10_LOADS_N,
                                 speed_rpm: float = 20.0, ambient_c: float | None = None,
                                 interference_um: float = CURVES_INTERFERENCE_UM) -> DisplacementCurves:
    """Steady thermal displacement of shaft and cone and the fit change versus cutter load (Fig. 11)."""
    ops = _operating_points(params, loads_n, speed_rpm, interference_um, ambient_c)
    temps, _ = _steady(params, ops)
    reference = params.fit.reference_temperature_c
    shaft_rise, cone_rise = temps[:, Node.SHAFT] - reference, temps[:, Node.CONE] - reference
    ambient_rise = ops[0].ambient_temperature_c - reference
    moves = [thermal_displacement(params.geometry, params.material, params.material, params.thermal_displacement,
                                  s, c, ambient_rise) for s, c in zip(shaft_rise, cone_rise)]
    return DisplacementCurves(
        _frozen([op.radial_load_n for op in ops]),
        shaft_um=_frozen([m.shaft_m * 1e6 for m in moves]), cone_um=_frozen([m.cone_m * 1e6 for m in moves]),
        fit_change_um=_frozen([m.fit_change_m * 1e6 for m in moves]),
        shaft_rise_k=_frozen(shaft_rise), cone_rise_k=_frozen(cone_rise), speed_rpm=float(speed_rpm),
        ambient_c=ops[0].ambient_temperature_c, reference_c=reference)

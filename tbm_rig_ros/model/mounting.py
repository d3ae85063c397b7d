"""The mounted pair's radial clearance per order of assembly, in one place, and c0 from a rolling torque.

``mounting`` is the chain the rig (``rig._quasi_static``) and the stiffness curves
(``stiffness.cold_clearance_m``) share: effective cone interference -> Lame fits (cone on the shaft,
``press_fit.lame_fit``; cup in the hub, ``press_fit.lame_cup_fit``, the hub of the rig's steel,
``RigParameters.material``) -> the clearance of ``FitParameters.assembly`` (``assembly.Assembly``):

* SET_BEFORE_PRESSING: c = c_s - Delta_cone(i + f) - Delta_cup + t
* ADJUSTED_AFTER_MOUNTING: c = c_s - (Delta_cone(i + f) - Delta_cone(i)) + t
* CONSTANT_FORCE: c with pair_preload_n(c) = preload_force_n (no fit, no temperature)

with c_s = ``pair.assembled_clearance_m`` of the adjusted clearance c0, i the effective cone
interference, f its thermal change (``thermal_displacement``) and t the free thermal change of the
clearance (``press_fit.thermal_clearance_change_m``). The cup fit's thermal change (cup against
hub) is not modelled: at the default cup interference 0 it would be a fit the model does not have.

Rolling torque: the SKF friction moment of the pair at no radial load (``heat.bearing_friction``
with Fr = 0 and Fa = the pair's axial preload ``pair.pair_preload_n``), seal drag EXCLUDED (measure
before fitting the seals, or subtract ``HeatParameters.seal_drag_torque_n_m``). With clearance the
preload and so the torque are those of c = 0: a rolling torque identifies only a preload (c < 0).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.optimize import brentq

from .assembly import MAX_CLEARANCE_M, Assembly
from .catalogue import BearingGeometry
from .errors import ModelInputError, require_in_range
from .heat import HeatParameters, bearing_friction
from .pair import assembled_clearance_m, pair_preload_n
from .parameters import RigParameters
from .press_fit import (CupFitResult, FitResult, effective_interference_m, lame_cup_fit, lame_fit,
                        thermal_clearance_change_m)
from .thermal import BEARINGS_PER_CUTTER, Node
from .thermal_displacement import thermal_displacement

__all__ = ["Mounting", "PRELOAD_SEARCH_M", "clearance_for_preload_m", "clearance_from_rolling_torque_m",
           "cold_mounted_clearance_m", "mounting", "pair_rolling_torque_n_m"]

PRELOAD_SEARCH_M = 1e-3
"""The clearances searched for a preload or a rolling torque: [-1 mm, 0] (``pair.solve_pair``'s range)."""


@dataclass(frozen=True)
class Mounting:
    """The mounted pair at given temperatures: its fits and its radial clearance (SI)."""

    clearance_m: float
    """Radial operating clearance (diametral; negative = preload)."""
    cone_fit: FitResult
    """The cone on the shaft at the interference plus its thermal change."""
    cup_fit: CupFitResult
    fit_change_m: float
    """Thermal change of the cone's interference (> 0 tightens)."""
    thermal_clearance_change_m: float
    """Free thermal change of the clearance (rings and rollers)."""


def mounting(params: RigParameters, interference_um: float, temperatures_c: np.ndarray | None = None,
             ambient_c: float | None = None) -> Mounting:
    """Fits and clearance at node temperatures (deg C, indexed by ``Node``; None: every node at the
    fit's reference temperature, the cold pair) and the ambient (None: the reference)."""
    g, mat, fit = params.geometry, params.material, params.fit
    ref = fit.reference_temperature_c
    rise = [0.0] * len(Node) if temperatures_c is None else [float(t) - ref for t in temperatures_c]
    ambient_rise = 0.0 if ambient_c is None else ambient_c - ref
    fit_change = thermal_displacement(g, mat, mat, params.thermal_displacement, rise[Node.SHAFT], rise[Node.CONE],
                                      ambient_rise).fit_change_m
    effective = effective_interference_m(interference_um * 1e-6, g.bore_m, fit.shaft_finish)
    cone = lame_fit(effective + fit_change, g, mat, mat, fit.shaft_bore_m)
    cup = lame_cup_fit(fit.cup_interference_um * 1e-6, g, mat, mat, fit.hub_outer_diameter_m)
    free = thermal_clearance_change_m(g, mat, rise[Node.ROLLERS], rise[Node.CONE], rise[Node.CUP])
    setting = assembled_clearance_m(fit.adjusted_clearance_m, g, params.pair)
    if fit.assembly is Assembly.SET_BEFORE_PRESSING:
        clearance = setting - cone.raceway_growth_m + free - cup.raceway_contraction_m
    elif fit.assembly is Assembly.ADJUSTED_AFTER_MOUNTING:
        cold = lame_fit(effective, g, mat, mat, fit.shaft_bore_m)
        clearance = setting - (cone.raceway_growth_m - cold.raceway_growth_m) + free
    else:
        clearance = clearance_for_preload_m(g, fit.preload_force_n)
    return Mounting(clearance, cone, cup, fit_change, free)


def cold_mounted_clearance_m(params: RigParameters, interference_um: float) -> float:
    """Radial clearance of the mounted pair at the reference temperature for an apparent interference."""
    return mounting(params, interference_um).clearance_m


@lru_cache(maxsize=256)
def clearance_for_preload_m(geometry: BearingGeometry, preload_n: float) -> float:
    """The (negative) clearance whose axial preload is ``preload_n`` (N, > 0): pair_preload_n(c) = F."""
    high = pair_preload_n(geometry, -PRELOAD_SEARCH_M)
    force = require_in_range("preload_n", preload_n, 0.0, high)
    if force == 0.0:
        return 0.0
    return float(brentq(lambda c: pair_preload_n(geometry, c) - force, -PRELOAD_SEARCH_M, 0.0,
                        xtol=1e-15, rtol=1e-12, maxiter=200))


def pair_rolling_torque_n_m(geometry: BearingGeometry, heat: HeatParameters, speed_rpm: float,
                            clearance_m: float) -> float:
    """Friction moment of both bearings (N m) at no radial load and the preload of ``clearance_m``
    (SKF model of ``heat``; seal drag excluded)."""
    axial = pair_preload_n(geometry, clearance_m)
    return BEARINGS_PER_CUTTER * bearing_friction(geometry, heat, speed_rpm, 0.0, axial).total_n_m


def clearance_from_rolling_torque_m(torque_n_m: float, speed_rpm: float, params: RigParameters) -> float:
    """The clearance (m, <= 0: a preload) at which the pair's rolling torque (no radial load, seals
    excluded) is ``torque_n_m`` at ``speed_rpm``; ModelInputError names the value and the reachable range."""
    speed = require_in_range("speed_rpm", speed_rpm, 1.0, 1000.0)
    g, heat = params.geometry, params.heat
    low = pair_rolling_torque_n_m(g, heat, speed, 0.0)
    high = pair_rolling_torque_n_m(g, heat, speed, -MAX_CLEARANCE_M)
    try:
        torque = float(torque_n_m)
    except (TypeError, ValueError):
        torque = float("nan")
    if not low < torque <= high:
        raise ModelInputError(
            f"rolling torque must be in ({low:.4g}, {high:.4g}] N m at {speed:g} rpm (the pair's torque without "
            f"preload up to that of c = -{MAX_CLEARANCE_M * 1e6:.0f} um, the adjusted clearance's limit; seals excluded: a torque at or "
            f"below the unpreloaded one means a clearance, which a torque cannot measure), got {torque_n_m!r}")
    return float(brentq(lambda c: pair_rolling_torque_n_m(g, heat, speed, c) - torque, -MAX_CLEARANCE_M, 0.0,
                        xtol=1e-15, rtol=1e-12, maxiter=200))

"""Stiffness curves of the rig's bearing: versus load (paper Figs 5, 6) and versus interference (Fig. 7).

Definitions (one bearing of the pair, SI):

* **Per-contact stiffness versus load** (Figs 5, 6): the normal stiffness k = dQ/d delta of the cone
  (inner) and cup (outer) contact of the MOST LOADED roller, in ONE bearing carrying half the cutter
  load (F / 2), at ZERO operating clearance, with a roller on the load line (psi_0 = 0). The load
  share is the discrete distribution over Z rollers (``contact.load_distribution``); at zero
  clearance it is homogeneous, so Q_max = zeta F / (2 Z cos alpha) with zeta = 4.085 for Z = 20
  (Stribeck's continuous value 4.08) and k grows exactly as F^0.1, as the paper's values do.
  Radial and axial components are k cos^2(alpha) and k sin^2(alpha) of that contact.
  ``clearance_m`` can be set to show how a clearance or preload breaks the F^0.1 law.
* **Bearing radial stiffness versus interference** (Fig. 7): dF/dx of one bearing of the 5-DOF
  back-to-back pair (``pair.solve_pair``) carrying the cutter load F at the pair centre (each
  bearing F / 2), roller on the load line, cold (no thermal change), with the radial clearance
  reduced by the press fit: c = assembled clearance - raceway growth (``press_fit.lame_fit``) when
  the pair is set before pressing (the default ``FitParameters.assembly``; ``mounting`` for the others).
  Textbook Palmgren in every profile (the paper profile's stiffness factor acts only on the
  Figs 5/6 per-contact values, see ``contact``). ``preload_n`` is the pair's axial preload at no
  external load for the same clearance.

The paper's own numbers live in ``tbm_rig_ros.paper.published``; nothing here returns them.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np

from .contact import (axial_component_n_per_m, contact_constant, contact_stiffness_n_per_m, load_distribution,
                      per_bearing_load_n, radial_component_n_per_m)
from .errors import ModelInputError, require_in_range, require_positive
from .mounting import cold_mounted_clearance_m
from .pair import pair_preload_n, read_only, solve_pair
from .parameters import RigParameters

__all__ = [
    "FIG5_LOADS_N",
    "FIG7_INTERFERENCE_UM",
    "InterferenceCurve",
    "StiffnessCurves",
    "StiffnessQuantity",
    "cold_clearance_m",
    "load_law_exponent",
    "paper_percentage_change",
    "stiffness_vs_interference",
    "stiffness_vs_load",
    "true_percentage_change",
]

FIG5_LOADS_N = tuple(float(f) for f in range(2000, 8001, 500))
"""Cutter loads of Figs 5 and 6: 2000-8000 N in 500 N steps (13 points)."""
FIG7_INTERFERENCE_UM = tuple(5.0 + 2.5 * i for i in range(13))
"""Interferences for Fig. 7: 5-35 um in 2.5 um steps (the paper's 5-20 um plus its 25-35 um range)."""
MAX_CURVE_LOAD_N = 1e5
INTERFERENCE_RANGE_UM = (-50.0, 60.0)


class StiffnessQuantity(enum.Enum):
    """The per-contact stiffness quantities of Figs 5 and 6."""

    INNER = "roller-inner raceway contact"
    OUTER = "roller-outer raceway contact"
    INNER_RADIAL = "inner contact, radial component"
    INNER_AXIAL = "inner contact, axial component"
    OUTER_RADIAL = "outer contact, radial component"
    OUTER_AXIAL = "outer contact, axial component"


@dataclass(frozen=True, eq=False)
class StiffnessCurves:
    """Per-contact stiffness (N/m) of the most loaded roller versus cutter load (see module doc).

    ``loads_n`` are cutter loads F; each bearing carries F / 2. Arrays are read-only.
    """

    loads_n: np.ndarray
    clearance_m: float
    max_inner_contact_load_n: np.ndarray
    max_outer_contact_load_n: np.ndarray
    inner_n_per_m: np.ndarray
    outer_n_per_m: np.ndarray
    inner_radial_n_per_m: np.ndarray
    inner_axial_n_per_m: np.ndarray
    outer_radial_n_per_m: np.ndarray
    outer_axial_n_per_m: np.ndarray
    bearing_radial_n_per_m: np.ndarray
    """dF/dx of one bearing at the same state (not a per-contact value)."""

    def of(self, quantity: StiffnessQuantity) -> np.ndarray:
        """The curve of one quantity."""
        return getattr(self, _FIELD[quantity])

    def at(self, quantity: StiffnessQuantity, load_n: float) -> float:
        """Value of a quantity at one of ``loads_n`` (exact match)."""
        index = np.flatnonzero(self.loads_n == float(load_n))
        if index.size == 0:
            raise ModelInputError(f"load_n must be one of the curve's loads_n, got {load_n!r}")
        return float(self.of(quantity)[index[0]])


_FIELD = {
    StiffnessQuantity.INNER: "inner_n_per_m", StiffnessQuantity.OUTER: "outer_n_per_m",
    StiffnessQuantity.INNER_RADIAL: "inner_radial_n_per_m", StiffnessQuantity.INNER_AXIAL: "inner_axial_n_per_m",
    StiffnessQuantity.OUTER_RADIAL: "outer_radial_n_per_m", StiffnessQuantity.OUTER_AXIAL: "outer_axial_n_per_m",
}


@dataclass(frozen=True, eq=False)
class InterferenceCurve:
    """Radial stiffness of one bearing versus cold interference at one cutter load (arrays read-only)."""

    interference_um: np.ndarray
    load_n: float
    """Cutter load F; the bearing carries F / 2."""
    clearance_m: np.ndarray
    """Cold radial operating clearance (diametral; negative = preload)."""
    loaded_rollers: np.ndarray
    radial_stiffness_n_per_m: np.ndarray
    """dF/dx with a roller on the load line."""
    mean_radial_stiffness_n_per_m: np.ndarray
    """Mean of roller-on-line and roller-midway radial stiffness."""
    inner_contact_n_per_m: np.ndarray
    """Normal stiffness of the most loaded roller's cone contact (times the profile's stiffness factor)."""
    preload_n: np.ndarray
    """Axial preload of the pair at no external load (0 with clearance)."""


def _values(name: str, values: object, low: float, high: float) -> np.ndarray:
    array = np.atleast_1d(np.asarray(values, dtype=float))
    if array.ndim != 1 or array.size == 0:
        raise ModelInputError(f"{name} must be a non-empty 1-D sequence, got {values!r}")
    for value in array:
        require_in_range(name, value, low, high)
    return array.copy()


def stiffness_vs_load(params: RigParameters, loads_n: object = FIG5_LOADS_N,
                      clearance_m: float = 0.0) -> StiffnessCurves:
    """Figs 5/6 quantities for each cutter load (N, each > 0), at the given operating clearance."""
    loads = _values("loads_n", loads_n, 0.0, MAX_CURVE_LOAD_N)
    if np.any(loads <= 0.0):
        raise ModelInputError(f"loads_n must be in (0, {MAX_CURVE_LOAD_N:g}], got {loads_n!r}")
    g = params.geometry
    dists = [load_distribution(g, per_bearing_load_n(f), clearance_m, 0.0, params.contact) for f in loads]
    inner = np.array([d.inner_contact_stiffness_n_per_m for d in dists])
    outer = np.array([d.outer_contact_stiffness_n_per_m for d in dists])
    ai, ao = g.cone_contact_angle_rad, g.cup_contact_angle_rad
    return StiffnessCurves(
        loads_n=read_only(loads),
        clearance_m=float(clearance_m),
        max_inner_contact_load_n=read_only(np.array([float(d.inner_contact_loads_n.max()) for d in dists])),
        max_outer_contact_load_n=read_only(np.array([float(d.outer_contact_loads_n.max()) for d in dists])),
        inner_n_per_m=read_only(inner),
        outer_n_per_m=read_only(outer),
        inner_radial_n_per_m=read_only(radial_component_n_per_m(inner, ai)),
        inner_axial_n_per_m=read_only(axial_component_n_per_m(inner, ai)),
        outer_radial_n_per_m=read_only(radial_component_n_per_m(outer, ao)),
        outer_axial_n_per_m=read_only(axial_component_n_per_m(outer, ao)),
        bearing_radial_n_per_m=read_only(np.array([d.radial_stiffness_n_per_m for d in dists])),
    )


def cold_clearance_m(params: RigParameters, interference_um: float) -> float:
    """Radial clearance of the mounted pair at the reference temperature for an apparent interference,
    per ``params.fit.assembly`` (``mounting.cold_mounted_clearance_m``)."""
    return cold_mounted_clearance_m(params, interference_um)


def stiffness_vs_interference(params: RigParameters, load_n: float = 2000.0,
                              interference_um: object = FIG7_INTERFERENCE_UM) -> InterferenceCurve:
    """Fig. 7, physical: bearing radial stiffness through the clearance reduction of the press fit."""
    load = require_positive("load_n", load_n)
    require_in_range("load_n", load, 0.0, MAX_CURVE_LOAD_N)
    interference = _values("interference_um", interference_um, *INTERFERENCE_RANGE_UM)
    clearance = np.array([cold_clearance_m(params, i) for i in interference])
    g, pair = params.geometry, params.pair
    on_line = [solve_pair(g, pair, c, (load, 0.0, 0.0, 0.0, 0.0), 0.0) for c in clearance]
    midway = [solve_pair(g, pair, c, (load, 0.0, 0.0, 0.0, 0.0), math.pi / g.roller_count) for c in clearance]
    factor = params.contact.stiffness_factor
    k_cone = [factor * _max_cone_stiffness(params, s) for s in on_line]
    return InterferenceCurve(
        interference_um=read_only(interference),
        load_n=load,
        clearance_m=read_only(clearance),
        loaded_rollers=read_only(np.array([int(s.loaded_rollers[0]) for s in on_line])),
        radial_stiffness_n_per_m=read_only(np.array([float(s.bearing_radial_n_per_m[0]) for s in on_line])),
        mean_radial_stiffness_n_per_m=read_only(np.array(
            [0.5 * float(a.bearing_radial_n_per_m[0] + b.bearing_radial_n_per_m[0]) for a, b in zip(on_line, midway)])),
        inner_contact_n_per_m=read_only(np.array(k_cone)),
        preload_n=read_only(np.array([pair_preload_n(g, c) for c in clearance])),
    )


def _max_cone_stiffness(params: RigParameters, state) -> float:
    cone, _cup = state.contact_loads_n(params.geometry)
    return contact_stiffness_n_per_m(contact_constant(params.geometry, params.contact), float(cone.max()))


def paper_percentage_change(k_low: float, k_high: float) -> float:
    """The paper's "increase" (%): 100 (k_high - k_low) / k_high, relative to the HIGH value."""
    low, high = require_positive("k_low", k_low), require_positive("k_high", k_high)
    return 100.0 * (high - low) / high


def true_percentage_change(k_low: float, k_high: float) -> float:
    """Relative increase (%): 100 (k_high - k_low) / k_low."""
    low, high = require_positive("k_low", k_low), require_positive("k_high", k_high)
    return 100.0 * (high - low) / low


def load_law_exponent(curves: StiffnessCurves, quantity: StiffnessQuantity) -> float:
    """Exponent n of k ~ F^n between the first and last load of a curve."""
    k = curves.of(quantity)
    return math.log(k[-1] / k[0]) / math.log(curves.loads_n[-1] / curves.loads_n[0])

"""Disc-cutter rock forces: the CSM model (Rostami) and the chipping fluctuation on top of it.

phi = arccos((R - p) / R); P0 = 2.12 [S sigma_c^2 sigma_t / (phi sqrt(R T))]^(1/3);
Ft = T R phi P0 / (1 + psi); the resultant acts at beta = phi / (2 + psi) from the vertical
(Rostami 1997, CSM: the pressure ~ (theta / phi)^psi over the contact arc puts its centroid there;
psi = 0, a uniform pressure, gives phi / 2): Fn = Ft cos(beta), Froll = Ft sin(beta), so the
rolling coefficient is RC = Froll / Fn = tan(beta).

The rig imposes the normal load (2-8 kN), so the penetration is the unknown: ``penetration_for_normal_force``
solves Fn(p) = F. Fn grows monotonically with phi up to phi ~ 1.3 rad; the search is bracketed
below ``MAX_CONTACT_ANGLE_RAD``.

Assumptions (physical guesses, stated once): a 6.5-inch disc (``RIG_CUTTER_RADIUS_M``, 82.55 mm:
the cutter rolls on the rock without slip at the outer-ring speed), a 6 mm constant-section tip,
40 mm spacing and a medium sandstone (sigma_c 50 MPa, sigma_t 4 MPa). That gives p = 0.33 mm at
5 kN (0.021 mm at 2 kN, 1.36 mm at 8 kN: p ~ Fn^3) and RC = 0.011 / 0.043 / 0.087 at 2 / 5 / 8 kN
(RC ~ Fn^1.5, so the rolling work RC Fn v ~ Fn^2.5); the rock contact's slope dFn/dp is
3.2e7 / 5.0e6 / 1.9e6 N/m (it falls with the load, dFn/dp ~ Fn/(3p)).

This module is pure (no numba): ``heat`` uses it for the rock's rolling work, ``dynamics.rock``
re-exports it for the dynamic model.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.optimize import brentq

from .errors import ModelInputError, require_in_range
from .provenance import Kind, param

__all__ = ["CUTTER_RADIUS_PLAUSIBLE_M", "CUTTER_RADIUS_WHY", "CutterForces", "MAX_CONTACT_ANGLE_RAD",
           "RIG_CUTTER_RADIUS_M", "RockParameters", "RockTangent", "csm_forces",
           "csm_rolling_coefficient", "penetration_for_normal_force", "resultant_angle_rad",
           "rock_tangent", "rock_under_cutter", "rolling_force_fluctuation"]

MAX_CONTACT_ANGLE_RAD = 1.2
"""Upper end of the penetration search (Fn(phi) peaks near 1.3 rad)."""
CSM_COEFFICIENT = 2.12
"""Rostami's empirical constant of the CSM base pressure (textbook)."""
RIG_CUTTER_RADIUS_M = 0.08255
"""The rig's disc: 6.5 inch (165.1 mm), the smallest standard disc-cutter size (17 inch, 432 mm,
is the standard TBM disc). ASSUMED: the paper gives no disc diameter; its cutter runs on a 32006X
pair (30 mm bore, 55 mm cups), about a quarter of a 17-inch cutter's bearings, and the hub and
ring estimate of ``thermal`` (a ~160 mm ring) fit a 6.5-inch disc. One place for the number:
``RigParameters.cutter_radius_m`` and ``RockParameters.cutter_radius_m`` take it as default."""
CUTTER_RADIUS_PLAUSIBLE_M = (0.0635, 0.216)
CUTTER_RADIUS_WHY = ("a 5-inch disc (0.0635 m: the smallest whose ring clears the hub that carries the 55 mm "
                     "cups, ThermalParameters.disc_ring_bore_radius_m up to 0.06 m) up to the standard 17-inch "
                     "TBM disc (0.216 m); the 30 mm bore pair makes the lower half likelier")
ROLLING_COEFFICIENT_LOAD_QUANTUM_N = 0.01
"""Load resolution of the cached rolling coefficient."""

_ROSTAMI = "Rostami 1997, CSM model"


@dataclass(frozen=True)
class RockParameters:
    """Rock and cutter of the CSM model (SI)."""

    compressive_strength_pa: float = param(50e6, Kind.ASSUMED, "medium sandstone; the paper names no rock",
                                           plausible=(3e7, 1.5e8),
                                           why="rig rock blocks: weak sandstone (30 MPa) to granite (150 MPa)")
    tensile_strength_pa: float = param(4e6, Kind.ASSUMED, "medium sandstone (~sigma_c / 12)",
                                       plausible=(2e6, 1.2e7), why="sigma_c / 15 to sigma_c / 8 over those rocks")
    spacing_m: float = param(0.04, Kind.ASSUMED, "one cutter on the rig; a typical TBM cutter spacing",
                             plausible=(0.03, 0.09), why="spacing of a single track (relieved) cut on a rig: 30-90 mm")
    cutter_radius_m: float = param(RIG_CUTTER_RADIUS_M, Kind.ASSUMED, "= RigParameters.cutter_radius_m "
                                   "(rock_under_cutter; csm.RIG_CUTTER_RADIUS_M: a 6.5-inch disc)",
                                   plausible=CUTTER_RADIUS_PLAUSIBLE_M, why=CUTTER_RADIUS_WHY)
    tip_width_m: float = param(6e-3, Kind.ASSUMED, "constant-section tip of a small disc", plausible=(0.004, 0.013),
                               why="constant-section tips of small discs (4-10 mm) up to a 17-inch disc's 12.7 mm")
    pressure_distribution_psi: float = param(0.1, Kind.TEXTBOOK, f"{_ROSTAMI}: psi ~ 0.1 for sharp CCS cutters")

    def __post_init__(self) -> None:
        require_in_range("compressive_strength_pa", self.compressive_strength_pa, 1e6, 1e9)
        require_in_range("tensile_strength_pa", self.tensile_strength_pa, 1e5, 1e8)
        require_in_range("spacing_m", self.spacing_m, 1e-3, 1.0)
        require_in_range("cutter_radius_m", self.cutter_radius_m, 0.01, 0.5)
        require_in_range("tip_width_m", self.tip_width_m, 1e-4, 0.05)
        require_in_range("pressure_distribution_psi", self.pressure_distribution_psi, -0.2, 0.5)


@dataclass(frozen=True)
class CutterForces:
    """CSM forces at one penetration: total, normal (load direction) and rolling (N)."""

    penetration_m: float
    contact_angle_rad: float
    base_pressure_pa: float
    total_force_n: float
    normal_force_n: float
    rolling_force_n: float

    @property
    def rolling_coefficient(self) -> float:
        """Froll / Fn = tan(beta), beta = phi / (2 + psi)."""
        return self.rolling_force_n / self.normal_force_n if self.normal_force_n > 0 else 0.0


def resultant_angle_rad(rock: RockParameters, contact_angle_rad: float) -> float:
    """beta = phi / (2 + psi): angle of the CSM resultant from the vertical."""
    return contact_angle_rad / (2.0 + rock.pressure_distribution_psi)


def _forces_at_angle(rock: RockParameters, phi: float) -> CutterForces:
    r, t = rock.cutter_radius_m, rock.tip_width_m
    p0 = CSM_COEFFICIENT * (rock.spacing_m * rock.compressive_strength_pa ** 2 * rock.tensile_strength_pa
                            / (phi * math.sqrt(r * t))) ** (1.0 / 3.0)
    total = t * r * phi * p0 / (1.0 + rock.pressure_distribution_psi)
    beta = resultant_angle_rad(rock, phi)
    return CutterForces(r * (1.0 - math.cos(phi)), phi, p0, total, total * math.cos(beta), total * math.sin(beta))


def csm_forces(rock: RockParameters, penetration_m: float) -> CutterForces:
    """CSM forces at a penetration p (m), 0 < p < R (1 - cos MAX_CONTACT_ANGLE_RAD)."""
    limit = rock.cutter_radius_m * (1.0 - math.cos(MAX_CONTACT_ANGLE_RAD))
    p = require_in_range("penetration_m", penetration_m, 0.0, limit)
    if p == 0.0:
        return CutterForces(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    return _forces_at_angle(rock, math.acos((rock.cutter_radius_m - p) / rock.cutter_radius_m))


def penetration_for_normal_force(rock: RockParameters, normal_force_n: float) -> CutterForces:
    """CSM state whose normal force equals ``normal_force_n`` (N); raises if the rock cannot carry it."""
    target = require_in_range("normal_force_n", normal_force_n, 0.0, 1e7)
    if target == 0.0:
        return CutterForces(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    top = _forces_at_angle(rock, MAX_CONTACT_ANGLE_RAD).normal_force_n
    if target >= top:
        raise ModelInputError(f"normal_force_n must be below {top:g} N for this rock and cutter "
                              f"(CSM, contact angle <= {MAX_CONTACT_ANGLE_RAD} rad), got {normal_force_n!r}")
    phi = brentq(lambda a: _forces_at_angle(rock, a).normal_force_n - target, 1e-12, MAX_CONTACT_ANGLE_RAD,
                 xtol=1e-15, rtol=1e-14, maxiter=200)
    return _forces_at_angle(rock, phi)


def csm_rolling_coefficient(rock: RockParameters, normal_force_n: float) -> float:
    """RC = Froll / Fn of the CSM state carrying ``normal_force_n``; cached on the load (0.01 N)."""
    load = require_in_range("normal_force_n", normal_force_n, 0.0, 1e7)
    return _rolling_coefficient_cached(rock, round(load / ROLLING_COEFFICIENT_LOAD_QUANTUM_N)
                                       * ROLLING_COEFFICIENT_LOAD_QUANTUM_N)


@lru_cache(maxsize=1024)
def _rolling_coefficient_cached(rock: RockParameters, normal_force_n: float) -> float:
    return penetration_for_normal_force(rock, normal_force_n).rolling_coefficient


def rolling_force_fluctuation(normal_fluctuation_n: np.ndarray, forces: CutterForces) -> np.ndarray:
    """Rolling-force fluctuation moving with the normal one: Froll/Fn times it (same chips)."""
    return forces.rolling_coefficient * np.asarray(normal_fluctuation_n, dtype=float)


@dataclass(frozen=True)
class RockTangent:
    """The CSM state's slopes at one normal force: dFn/dp, the rock contact's stiffness along the
    load (N/m), and dFroll/dFn, how the rolling force follows a change of the normal force."""

    normal_stiffness_n_per_m: float
    rolling_slope: float


TANGENT_STEP = 1e-6
"""Relative step in the contact angle of the central differences of ``rock_tangent``."""


@lru_cache(maxsize=256)
def rock_tangent(rock: RockParameters, normal_force_n: float) -> RockTangent:
    """Slopes of the CSM state carrying ``normal_force_n`` (central differences in the contact
    angle phi: p = R (1 - cos phi), so dp/dphi = R sin phi). Zero load: the rock carries nothing,
    (0, 0)."""
    state = penetration_for_normal_force(rock, normal_force_n)
    if state.normal_force_n == 0.0:
        return RockTangent(0.0, 0.0)
    phi, h = state.contact_angle_rad, TANGENT_STEP * state.contact_angle_rad
    up, down = _forces_at_angle(rock, phi + h), _forces_at_angle(rock, phi - h)
    dfn = (up.normal_force_n - down.normal_force_n) / (2.0 * h)
    droll = (up.rolling_force_n - down.rolling_force_n) / (2.0 * h)
    return RockTangent(dfn / (rock.cutter_radius_m * math.sin(phi)), droll / dfn)


@lru_cache(maxsize=64)
def rock_under_cutter(rock: RockParameters, cutter_radius_m: float) -> RockParameters:
    """The rock as the CSM sees it under a cutter of ``cutter_radius_m`` (cached: once per rig)."""
    if rock.cutter_radius_m == cutter_radius_m:
        return rock
    return dataclasses.replace(rock, cutter_radius_m=cutter_radius_m)

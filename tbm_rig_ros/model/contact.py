"""Roller-raceway line contact (Palmgren) and the discrete radial load distribution.

Conventions
-----------
* One bearing of the back-to-back pair. The pair is symmetric about the load line, so each bearing
  carries half the cutter load (``per_bearing_load_n``) and the axial forces the two cones induce
  cancel: the shaft's axial displacement is zero and only the radial ring displacement x is solved.
  This single-row law is what Figs 5/6 are defined on; the simulator, the analyser and Fig. 7 use
  the 5-DOF pair of ``pair`` (x, y, z and two tilts, preload, induced axial forces), which reduces
  to it for a load at the pair centre without preload (tested in tests/model/test_pair.py).
* Each roller j carries a radial load component q_j. Its cone contact (angle alpha_i) and cup
  contact (angle alpha_o) carry the same radial component, Q_i = q / cos(alpha_i) and
  Q_o = q / cos(alpha_o); the difference of their axial components goes into the cone rib. This is
  the convention that gives the paper's k_o / k_i = (cos alpha_i / cos alpha_o)^0.1.
* Radial approach of roller j: u_j = x cos(psi_j) - c / 2, c the diametral radial clearance
  (negative = preload), psi_j = psi_0 + 2 pi j / Z. The approach is shared by the two contacts in
  series; a contact's normal approach is delta = u_contact cos(alpha). With Q = K delta^(10/9) the
  radial law of a contact is q = K cos(alpha)^(19/9) u^(10/9) and the roller's radial constant is
  the series combination of the two (``roller_radial_constant``). The radial stiffness of a
  contact is k cos^2(alpha) and the axial k sin^2(alpha), k = dQ/d delta its normal stiffness.
* ``ContactParameters.stiffness_factor`` f multiplies the REPORTED contact stiffnesses only (the
  cone and cup normal stiffness k = dQ/d delta of the most loaded roller, the quantities of the
  paper's Figs 5/6, where the paper profile reproduces the paper's level). The force law, the load
  distribution, the bearing's radial stiffness dF/dx and the preload stay textbook Palmgren
  (Q = K delta^(10/9)) in every profile: f = 1 is textbook; the paper profile's f is stored in
  ``paper_profile``. (Before issue 12, f scaled K -> f^(10/9) K and so inflated the
  preload about x4 in the paper profile.)
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import TypeVar

import numpy as np
from scipy.optimize import brentq

from .catalogue import BearingGeometry
from .errors import require_in_range
from .provenance import Kind, param

__all__ = [
    "LOAD_EXPONENT",
    "PALMGREN_COEFFICIENT_SI",
    "ContactParameters",
    "LoadDistribution",
    "axial_component_n_per_m",
    "contact_constant",
    "contact_load_n",
    "contact_stiffness_n_per_m",
    "load_distribution",
    "palmgren_constant",
    "per_bearing_load_n",
    "radial_component_n_per_m",
    "roller_radial_constant",
    "series_constant",
]

LOAD_EXPONENT = 10.0 / 9.0
PALMGREN_COEFFICIENT_SI = 8.06e10
"""8.06e4 N/mm^(10/9) per mm^(8/9) of length, converted: Q = 8.06e10 l^(8/9) delta^(10/9), SI."""
MAX_LOAD_N = 1e6
MAX_CLEARANCE_M = 1e-3


@dataclass(frozen=True)
class ContactParameters:
    """Contact-law parameters of a rig profile.

    ``stiffness_factor``: multiplier on the reported per-contact stiffness k = dQ/d delta (Figs 5/6
    quantities) only; never on the force law or the preload. 1.0 = textbook Palmgren.
    """

    stiffness_factor: float = param(
        1.0, Kind.TEXTBOOK,
        "1 = textbook Palmgren (Harris, Rolling Bearing Analysis, line contact Q = 8.06e4 l^(8/9) "
        "delta^(10/9), N and mm); the paper profile replaces it by STIFFNESS_FACTOR_PAPER "
        "(model/paper_profile.py)")

    def __post_init__(self) -> None:
        require_in_range("stiffness_factor", self.stiffness_factor, 1e-3, 1e3)


def palmgren_constant(contact_length_m: float) -> float:
    """K in Q = K delta^(10/9) (N/m^(10/9)) for a line contact of the given length."""
    return PALMGREN_COEFFICIENT_SI * contact_length_m ** (8.0 / 9.0)


def contact_constant(geometry: BearingGeometry, contact: ContactParameters) -> float:
    """Palmgren constant K(l) of one roller-raceway contact: textbook in every profile.

    ``contact`` is accepted for the callers' convenience; its stiffness factor does not enter the
    force law (see the module doc)."""
    del contact
    return palmgren_constant(geometry.contact_length_m)


FloatOrArray = TypeVar("FloatOrArray", float, np.ndarray)
"""A float, or an array of them: the functions typed with it return what they are given."""


def contact_load_n(constant: float, deflection_m: FloatOrArray) -> FloatOrArray:
    """Q = K <delta>^(10/9); zero for a gap (delta <= 0)."""
    return constant * np.maximum(deflection_m, 0.0) ** LOAD_EXPONENT


def contact_stiffness_n_per_m(constant: float, load_n: float) -> float:
    """k = dQ/d delta = (10/9) K^0.9 Q^0.1 (zero at zero load)."""
    return LOAD_EXPONENT * constant ** 0.9 * max(load_n, 0.0) ** 0.1


def radial_component_n_per_m(stiffness_n_per_m: FloatOrArray, contact_angle_rad: float) -> FloatOrArray:
    """Radial part of a contact's normal stiffness: k cos^2(alpha)."""
    return stiffness_n_per_m * math.cos(contact_angle_rad) ** 2


def axial_component_n_per_m(stiffness_n_per_m: FloatOrArray, contact_angle_rad: float) -> FloatOrArray:
    """Axial part of a contact's normal stiffness: k sin^2(alpha)."""
    return stiffness_n_per_m * math.sin(contact_angle_rad) ** 2


def series_constant(inner: float, outer: float) -> float:
    """Constant of two Palmgren contacts in series: (K_i^-0.9 + K_o^-0.9)^(-10/9)."""
    return (inner ** -0.9 + outer ** -0.9) ** -LOAD_EXPONENT


def roller_radial_constant(geometry: BearingGeometry, contact: ContactParameters) -> float:
    """K_r in q = K_r u^(10/9): cone and cup contacts in series, each K cos(alpha)^(19/9)."""
    k = contact_constant(geometry, contact)
    exponent = 1.0 + LOAD_EXPONENT
    return series_constant(k * math.cos(geometry.cone_contact_angle_rad) ** exponent,
                           k * math.cos(geometry.cup_contact_angle_rad) ** exponent)


def per_bearing_load_n(cutter_load_n: float) -> float:
    """Load carried by one bearing of the symmetric back-to-back pair: F / 2."""
    return 0.5 * cutter_load_n


@dataclass(frozen=True, eq=False)
class LoadDistribution:
    """Quasi-static load distribution of one bearing under a radial load (SI).

    Contact stiffnesses are the normal stiffnesses k = dQ/d delta of the most loaded roller's cone
    and cup contacts; ``radial_stiffness_n_per_m`` is the bearing's dF/dx.
    """

    displacement_m: float
    roller_angles_rad: np.ndarray
    roller_loads_n: np.ndarray
    """Roller load referred to the mean contact angle, q_j / cos(alpha_m): sum(Q cos psi) cos(alpha_m) = F."""
    inner_contact_loads_n: np.ndarray
    """Cone contact normal loads Q_i,j = q_j / cos(alpha_i)."""
    outer_contact_loads_n: np.ndarray
    """Cup contact normal loads Q_o,j = q_j / cos(alpha_o)."""
    loaded_rollers: int
    inner_contact_stiffness_n_per_m: float
    outer_contact_stiffness_n_per_m: float
    radial_stiffness_n_per_m: float

    @property
    def max_roller_load_n(self) -> float:
        return float(self.roller_loads_n.max())


def _approaches(x_m: float, cos_psi: np.ndarray, clearance_m: float) -> np.ndarray:
    return x_m * cos_psi - 0.5 * clearance_m


def _solve_displacement(load_n: float, constant: float, cos_psi: np.ndarray, clearance_m: float) -> float:
    def residual(x_m: float) -> float:
        q = contact_load_n(constant, _approaches(x_m, cos_psi, clearance_m))
        return float(np.dot(q, cos_psi)) - load_n

    low = max(0.5 * clearance_m, 0.0)
    step = (load_n / constant) ** 0.9 + 1e-9
    high = low + step
    while residual(high) <= 0.0:
        high += step
        step *= 2.0
    if residual(low) >= 0.0:
        return low
    return brentq(residual, low, high, xtol=1e-16, rtol=1e-13, maxiter=200)


_DEFAULT_CONTACT = ContactParameters()


def load_distribution(geometry: BearingGeometry, load_n: float, clearance_m: float,
                      cage_angle_rad: float = 0.0,
                      contact: ContactParameters = _DEFAULT_CONTACT) -> LoadDistribution:
    """Roller loads, loaded count and stiffnesses of ONE bearing carrying ``load_n`` radially.

    Cached on (geometry, load, clearance, angle, contact); pass already-rounded values for cache hits.
    """
    load = require_in_range("load_n", load_n, 0.0, MAX_LOAD_N)
    clearance = require_in_range("clearance_m", clearance_m, -MAX_CLEARANCE_M, MAX_CLEARANCE_M)
    angle = require_in_range("cage_angle_rad", cage_angle_rad, -100.0, 100.0)
    return _load_distribution_cached(geometry, load, clearance, angle, contact)


@lru_cache(maxsize=4096)
def _load_distribution_cached(geometry: BearingGeometry, load_n: float, clearance_m: float,
                              cage_angle_rad: float, contact: ContactParameters) -> LoadDistribution:
    z = geometry.roller_count
    psi = cage_angle_rad + 2.0 * np.pi * np.arange(z) / z
    cos_psi = np.cos(psi)
    k_contact = contact_constant(geometry, contact)
    k_roller = roller_radial_constant(geometry, contact)
    x = 0.0 if load_n <= 0.0 else _solve_displacement(load_n, k_roller, cos_psi, clearance_m)
    approach = np.maximum(_approaches(x, cos_psi, clearance_m), 0.0)
    radial_loads = contact_load_n(k_roller, approach)
    slope = LOAD_EXPONENT * k_roller * approach ** (1.0 / 9.0)
    inner = radial_loads / math.cos(geometry.cone_contact_angle_rad)
    outer = radial_loads / math.cos(geometry.cup_contact_angle_rad)
    return LoadDistribution(
        displacement_m=x,
        roller_angles_rad=psi,
        roller_loads_n=radial_loads / math.cos(geometry.mean_contact_angle_rad),
        inner_contact_loads_n=inner,
        outer_contact_loads_n=outer,
        loaded_rollers=int(np.count_nonzero(radial_loads > 0.0)),
        inner_contact_stiffness_n_per_m=contact.stiffness_factor * contact_stiffness_n_per_m(
            k_contact, float(inner.max())),
        outer_contact_stiffness_n_per_m=contact.stiffness_factor * contact_stiffness_n_per_m(
            k_contact, float(outer.max())),
        radial_stiffness_n_per_m=float(np.dot(slope, cos_psi ** 2)),
    )

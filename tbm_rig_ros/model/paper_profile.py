"""The model's `paper` profile: the physical rig plus constants fitted on the paper's figures.

Each constant is stored once, below, and what it was fitted on is written once, in
``PAPER_PROFILE_SOURCES`` (the provenance ``tbm-rig model --provenance --profile paper`` prints for the
field the constant sets; a test checks it names exactly the fields the profile changes, and the
constant each holds). The model never reads the paper's numbers: ``tbm_rig_ros.paper.profile_fit``
refits every constant from ``paper.published`` (tests check each stored constant equals its refit;
``scripts/fit_paper_profile.py`` prints them side by side). The fits build on each other, in this
order: the stiffness on the physical rig; the thermal constants on the rig with that stiffness (the
friction heat follows the roller loads, so the contact law matters); the bearing-path factor on the
rig with both. A change of an earlier constant makes the later ones stale.

Stiffness. The paper's Figs 5/6 values are about 3.8x textbook Palmgren under this model's definition
(the most loaded roller of one bearing carrying F / 2 at zero clearance, see ``stiffness``);
docs/physics.md §3's "about 3" compares with k = (10/9) K^0.9 F^0.1, the whole cutter load on one
contact. The factor scales only the reported per-contact stiffness: the force law, the pair's preload,
the load distribution and the bearing's radial stiffness (Fig. 7, the dynamics) stay textbook
Palmgren (issue 12; before, it scaled K -> f^(10/9) K and inflated the preload about x4). The profile
then predicts the other seven values of Figs 5/6.

Heat. One heat factor cannot hit both roller values: the rock's rolling work grows like F^2.5 (CSM
rolling coefficient ~F^1.5), so the physical heat is tiny at 2000 N and the paper's roller rises (17.2
and 33.0 K above 22 C) need a second named number, a load-independent drag torque at the rollers
(12.3 N m, 26 W at 20 rpm). The scale comes out about 1.9: the physical load-dependent heat gives only
about half of the paper's +15.87 K from 2000 to 8000 N. That torque is more than ten times any SKF-based
estimate of a load-independent drag for this bearing (grease churning and cage: below 1 N m, the
physical profile's plausible range of ``heat.load_independent_torque_n_m``): a fitted stand-in for heat
the paper's model has and ours does not, not a physical drag.

Displacement. One displacement factor cannot reproduce Fig. 11 (proof in ``thermal_displacement``: the
shaft is heated through the cone, so with one common length the fit would loosen). Each part gets an
effective length (~0.095 m for the shaft, about a cutter shaft's length, ~0.062 m for the cone). The
levers move the fit, so the clearance, the roller loads and a little of the heat: the four thermal
constants are alternated until they are consistent. The levers act only on the rise above the
AMBIENT (``thermal_displacement``), so a cold rig has no fit change at any ambient; the reference
temperature is also the ambient of the profile's curves (through ``ambient_c=None``).

NOT predictions: the time to steady state (Fig. 9; the network's conductances were chosen for it,
see ``thermal``), the fit change at 2000 N and 8000 N (Fig. 11; its level is set by the reference
temperature). PREDICTED, not fitted: every other node and load (Fig. 10), the temperature order, the
probe (the hub) against the bearing (Sec. 4), the with / without interference fit difference
(Figs 15/16), and the vibration's other orders, interferences and speeds.

Structure. The bearing-path factor multiplies the blocked force with which the bearing's geometric
errors (raceway waviness, roller scatter, varying compliance) load the rig structure
(``dynamics.drive``, ``structure.RigStructure.bearing_path_factor``); the ring runout and the rock
path keep their physical path.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from types import MappingProxyType
from typing import Mapping

from .contact import ContactParameters
from .parameters import RigParameters
from .provenance import Kind, Provenance
from .thermal_displacement import ThermalDisplacementParameters

__all__ = [
    "BEARING_PATH_FACTOR_PAPER", "CONE_LEVER_PAPER_M", "HEAT_SCALE_PAPER", "LOAD_INDEPENDENT_TORQUE_PAPER_N_M",
    "PAPER_PROFILE_SOURCES", "REFERENCE_TEMPERATURE_PAPER_C", "SHAFT_LEVER_PAPER_M", "STIFFNESS_FACTOR_PAPER",
    "THERMAL_FACTORS_PAPER", "ThermalFactors", "paper_parameters", "paper_parameters_stiffness",
    "paper_parameters_structure", "paper_parameters_thermal", "thermal_profile_parameters",
]

STIFFNESS_FACTOR_PAPER = 3.7856219669095013
"""Multiplies the reported per-contact stiffness k = dQ/d delta (the Figs 5/6 quantities) and nothing else."""

# Refitted (issue 26): the 6.5-inch disc raises the CSM rock heat (RC 0.043 at 5 kN, was 0.028), the disc
# ring follows the cutter radius, and the friction takes the pair's own axial load (tan 13.5 deg, not the
# cup's sin 16 deg: less sliding heat, so more torque). Before: 2.0288686187612703, 11.000079981193455,
# 0.09511778140544068, 0.06185885548894332.
HEAT_SCALE_PAPER = 1.86333443978087
"""Multiplies the physical heat sources."""
LOAD_INDEPENDENT_TORQUE_PAPER_N_M = 12.315723697943353
"""Load-independent drag torque (N m), its heat at the rollers."""
SHAFT_LEVER_PAPER_M = 0.09519617704609831
"""Effective length of the shaft's thermal displacement (m)."""
CONE_LEVER_PAPER_M = 0.061910856756437795
"""Effective length of the cone's thermal displacement (m)."""
REFERENCE_TEMPERATURE_PAPER_C = 22.0
"""Reference temperature of the fit and ambient of the profile's curves (°C); not fitted."""

# Refitted (issue 26, part 7): the path's drawn phases, the 6.5-inch disc's softer rock contact and the
# cutterhead mode on it (15 Hz at 5 kN, was 18). Before: 1071.7739726561201.
BEARING_PATH_FACTOR_PAPER = 607.2354171134348
"""Multiplies the blocked force of the bearing's geometric errors on the rig structure."""

_BY = "by paper/profile_fit.py"
_HEAT_FIT = (f"Fig. 10 (roller at 2000 and 8000 N; the heat scale and the torque jointly, alternated with the "
             f"Fig. 11 levers) {_BY}")


def _fitted(constant: str, fitted_on: str) -> Provenance:
    return Provenance(Kind.CHOSEN_TO_MATCH, f"{constant}, fitted on {fitted_on}")


PAPER_PROFILE_SOURCES: Mapping[str, Provenance] = MappingProxyType({
    "contact.stiffness_factor": _fitted("STIFFNESS_FACTOR_PAPER", f"Fig. 5 (inner contact at 2000 N) {_BY}"),
    "heat.heat_scale": _fitted("HEAT_SCALE_PAPER", _HEAT_FIT),
    "heat.load_independent_torque_n_m": _fitted("LOAD_INDEPENDENT_TORQUE_PAPER_N_M", _HEAT_FIT),
    "thermal_displacement.shaft_lever_m": _fitted(
        "SHAFT_LEVER_PAPER_M", f"Fig. 11 (shaft displacement increase 2000-8000 N) {_BY}"),
    "thermal_displacement.cone_lever_m": _fitted(
        "CONE_LEVER_PAPER_M", f"Fig. 11 (cone displacement increase 2000-8000 N) {_BY}"),
    "structure.bearing_path_factor": _fitted(
        "BEARING_PATH_FACTOR_PAPER", "Fig. 17b (the experiment's 3X = 0.484 m/s², seat X, X = roller pass, 5000 N, "
                                     f"20 rpm, 30 um, mean of 8 chipping seeds) {_BY}"),
    "fit.reference_temperature_c": Provenance(
        Kind.CHOSEN_TO_MATCH, "REFERENCE_TEMPERATURE_PAPER_C, not fitted: 22 C, ANSYS Workbench's default ambient "
                              "and reference temperature (the paper states none); kept because the Fig. 11 "
                              "fit-change values extrapolate to zero at 22.2 C, so it sets the level of Fig. 11's "
                              "fit change"),
})
"""Path -> provenance of every field the paper profile sets away from the physical rig (the source
starts with the name of the constant the field holds)."""


@dataclass(frozen=True)
class ThermalFactors:
    """The paper profile's four fitted thermal numbers."""

    heat_scale: float
    load_independent_torque_n_m: float
    shaft_lever_m: float
    cone_lever_m: float


THERMAL_FACTORS_PAPER = ThermalFactors(HEAT_SCALE_PAPER, LOAD_INDEPENDENT_TORQUE_PAPER_N_M,
                                       SHAFT_LEVER_PAPER_M, CONE_LEVER_PAPER_M)


def paper_parameters(base: RigParameters) -> RigParameters:
    """``base`` with every constant of the paper profile (stiffness, thermal, structure)."""
    return paper_parameters_structure(paper_parameters_thermal(paper_parameters_stiffness(base)))


def paper_parameters_stiffness(base: RigParameters) -> RigParameters:
    """``base`` with the paper profile's contact stiffness factor."""
    return dataclasses.replace(base, contact=ContactParameters(stiffness_factor=STIFFNESS_FACTOR_PAPER))


def thermal_profile_parameters(base: RigParameters, heat_scale: float, torque_n_m: float,
                               shaft_lever_m: float | None = None, cone_lever_m: float | None = None) -> RigParameters:
    """``base`` with the given heat factors and levers (None: the physical lever) and the paper profile's
    reference temperature: the paper profile's shape, for any factors (the fit varies them)."""
    heat = dataclasses.replace(base.heat, heat_scale=heat_scale, load_independent_torque_n_m=torque_n_m)
    fit = dataclasses.replace(base.fit, reference_temperature_c=REFERENCE_TEMPERATURE_PAPER_C)
    levers = ThermalDisplacementParameters(shaft_lever_m, cone_lever_m)
    return dataclasses.replace(base, heat=heat, fit=fit, thermal_displacement=levers)


def paper_parameters_thermal(base: RigParameters, factors: ThermalFactors = THERMAL_FACTORS_PAPER) -> RigParameters:
    """``base`` with the paper profile's heat, reference temperature and displacement levers.

    The stored factors were fitted on ``paper.profile_fit.thermal_fit_base()`` (the default rig with
    the paper profile's stiffness); for another ``base`` pass
    ``paper.profile_fit.fit_thermal_factors(base=base)``. Other fields (contact, modes, network) are kept.
    """
    return thermal_profile_parameters(base, factors.heat_scale, factors.load_independent_torque_n_m,
                                      factors.shaft_lever_m, factors.cone_lever_m)


def paper_parameters_structure(base: RigParameters) -> RigParameters:
    """``base`` with the paper profile's bearing-path factor."""
    structure = dataclasses.replace(base.structure, bearing_path_factor=BEARING_PATH_FACTOR_PAPER)
    return dataclasses.replace(base, structure=structure)

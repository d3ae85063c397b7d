"""Press fits (Lame thick cylinders): the cone on the shaft, the cup in the hub; the radial clearance.

Interference and clearance are diametral. A negative interference is a clearance fit: no pressure.
The cone's fit grows its raceway, the cup's contracts its raceway; how much of either reaches the
operating clearance depends on the order of assembly (``assembly.Assembly``, ``mounting``).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from .assembly import MAX_CLEARANCE_M, Assembly
from .catalogue import BearingGeometry, Material
from .errors import ModelInputError, require_in_range
from .provenance import Kind, param

__all__ = [
    "HOOP_STRESS_GUIDELINE_PA",
    "CupFitResult",
    "FitParameters",
    "FitResult",
    "ShaftFinish",
    "effective_interference_m",
    "lame_cup_fit",
    "lame_fit",
    "operating_clearance_m",
    "thermal_clearance_change_m",
    "thermal_fit_change_m",
]

HOOP_STRESS_GUIDELINE_PA = 127e6
"""Catalogue guideline for the hoop stress at a cone bore (NSK/NTN); above it the fit is 'heavy'."""


class ShaftFinish(enum.Enum):
    """Surface smoothing at press fit: effective = apparent * d / (d + s) (NSK/NTN rule)."""

    GROUND = 2e-3
    MACHINED = 3e-3
    NONE = 0.0


@dataclass(frozen=True)
class FitParameters:
    """Fit and clearance parameters of the installed bearing pair.

    ``adjusted_clearance_m``: radial internal clearance (diametral play) of the axially adjusted
    pair before the press fit is accounted, at ``reference_temperature_c``. Not published. 9.5 um
    (issue 12's review: 9-10 um from the clearance class and the fit) lies inside ISO 5753-1
    Group N for 24 < d <= 30 mm (5-20 um, ``BearingGeometry.radial_clearance_group_n_*``); it
    replaces the former 20 um guess. It was not tuned on Fig. 7, but the review's value was
    recomputed with Fig. 7 in view, so it is labelled assumed, not catalogue.
    """

    adjusted_clearance_m: float = param(
        9.5e-6, Kind.ASSUMED,
        "adjusted pair's radial clearance before the fit: 9.5 um, inside ISO 5753-1 Group N "
        "(24 < d <= 30 mm: 5-20 um); issue 12 review's 9-10 um (clearance class and fit); the "
        "paper gives none (its 'fixed pretension', §2.2 item 3, is not quantified)",

        plausible=(5e-06, 2e-05), why='ISO 5753-1 Group N, 24 < d <= 30 mm: 5-20 um (the class a pair set to a clearance falls in; tbm-rig calibrate clearance derives it from an endplay or a rolling torque)')
    shaft_bore_m: float = param(0.0, Kind.ASSUMED, "solid cutter shaft (the paper shows no bore)",
        plausible=(0.0, 0.01), why='a solid shaft, or a lubrication / bolt bore up to a third of the 30 mm fit')
    shaft_finish: ShaftFinish = param(
        ShaftFinish.GROUND, Kind.CATALOGUE,
        "NSK/NTN interference-loss rule, ground shaft: effective = apparent d / (d + 2), d in mm")
    reference_temperature_c: float = param(
        20.0, Kind.ASSUMED, "assembly (cold fit) temperature: room temperature 20 degC",
        plausible=(15.0, 25.0), why="a workshop's temperature at assembly")
    assembly: Assembly = param(
        Assembly.SET_BEFORE_PRESSING, Kind.ASSUMED,
        "order of assembly, not published: set_before_pressing (the pair set to the adjusted clearance as "
        "a unit, then the cups pressed into the hub and the cones onto the shaft: both fits close the "
        "clearance); adjusted_after_mounting (fits made first, then the pair set to an endplay or a rolling "
        "torque: the cold fits are absorbed, their thermal change still acts); constant_force (a spring or "
        "hydraulic nut holds preload_force_n: clearance independent of fits and temperatures)")
    cup_interference_um: float = param(
        0.0, Kind.ASSUMED,
        "diametral interference of the cup in the hub: 0 = the paper's model, which has only the cone fit "
        "(Sec. 2.1: H7/p6); taken as effective (no smoothing rule applied)",
        plausible=(0.0, 39.0), why="ISO 286 N7 hub bore against an ISO 492 Normal cup, D = 55 mm: -7 to 39 um "
        "(model.fits.iso492.housing_fit); the rotating cups carry the tight fit")
    hub_outer_diameter_m: float = param(
        0.1, Kind.ASSUMED, "outer diameter of the (steel) hub round the cups, not published: 100 mm",
        plausible=(0.075, 0.23), why="a 10 mm wall round the 55 mm cup seat, up to the 230 mm disc (hub and "
        "disc ring as one body, RigParameters.cutter_radius_m)")
    preload_force_n: float = param(
        6000.0, Kind.ASSUMED,
        "axial preload of the constant_force assembly (spring / hydraulic nut), not published: 6 kN, about "
        "the preload the installed 30 um fit makes when the pair is set before pressing (5.9 kN), so the "
        "options compare at one cold preload; used only by Assembly.CONSTANT_FORCE",
        plausible=(500.0, 8000.0), why="a light spring setting (0.5 kN) up to the largest cutter load, 8 kN "
        "(Table 2); the fit's own preload is 4-8 kN at 25-35 um")

    def __post_init__(self) -> None:
        require_in_range("adjusted_clearance_m", self.adjusted_clearance_m, -MAX_CLEARANCE_M, MAX_CLEARANCE_M)
        require_in_range("shaft_bore_m", self.shaft_bore_m, 0.0, 0.1)
        if not isinstance(self.assembly, Assembly):
            raise ModelInputError(f"assembly must be one of {[a.name.lower() for a in Assembly]}, "
                                  f"got {self.assembly!r}")
        require_in_range("cup_interference_um", self.cup_interference_um, -100.0, 100.0)
        require_in_range("hub_outer_diameter_m", self.hub_outer_diameter_m, 0.056, 1.0)
        require_in_range("preload_force_n", self.preload_force_n, 1.0, 1e5)


@dataclass(frozen=True)
class FitResult:
    """Lame solution for one diametral interference (SI)."""

    effective_interference_m: float
    pressure_pa: float
    hoop_stress_pa: float
    raceway_growth_m: float
    """Diametral growth of the cone raceway (= loss of radial internal clearance)."""

    @property
    def exceeds_guideline(self) -> bool:
        """True if the hoop stress exceeds HOOP_STRESS_GUIDELINE_PA."""
        return self.hoop_stress_pa > HOOP_STRESS_GUIDELINE_PA


@dataclass(frozen=True)
class CupFitResult:
    """Lame solution of the cup pressed into the hub (SI)."""

    interference_m: float
    pressure_pa: float
    raceway_hoop_stress_pa: float
    """Hoop stress at the cup's bore (its raceway): compressive, so <= 0."""
    raceway_contraction_m: float
    """Diametral contraction of the cup raceway (= loss of radial internal clearance), >= 0."""


def effective_interference_m(apparent_m: float, bore_m: float, finish: ShaftFinish) -> float:
    """Interference left after surface smoothing; a clearance fit (<= 0) is returned unchanged."""
    if apparent_m <= 0.0:
        return apparent_m
    return apparent_m * bore_m / (bore_m + finish.value)


def _compliance_per_diameter(geometry: BearingGeometry, shaft: Material, ring: Material,
                             shaft_bore_m: float) -> float:
    """Lame bracket: interference = pressure * d * bracket."""
    d, d0, di = geometry.bore_m, shaft_bore_m, geometry.cone_raceway_diameter_m
    if not 0.0 <= d0 < d:
        raise ModelInputError(f"shaft_bore_m must be in [0, {d:g}), got {d0!r}")
    shaft_term = ((d * d + d0 * d0) / (d * d - d0 * d0) - shaft.poisson_ratio) / shaft.youngs_modulus_pa
    ring_term = ((di * di + d * d) / (di * di - d * d) + ring.poisson_ratio) / ring.youngs_modulus_pa
    return d * (shaft_term + ring_term)


def lame_fit(effective_m: float, geometry: BearingGeometry, shaft: Material, ring: Material,
             shaft_bore_m: float = 0.0) -> FitResult:
    """Fit pressure, bore hoop stress and raceway growth for an effective diametral interference.

    The cone is a thick cylinder from the bore d to the mean raceway diameter Di. Raises
    ModelInputError if the hoop stress would exceed the ring's yield strength.
    """
    d, di = geometry.bore_m, geometry.cone_raceway_diameter_m
    bracket = _compliance_per_diameter(geometry, shaft, ring, shaft_bore_m)
    hoop_per_pressure = (di * di + d * d) / (di * di - d * d)
    limit_m = ring.yield_strength_pa / hoop_per_pressure * bracket
    if effective_m > limit_m:
        raise ModelInputError(
            f"interference (effective) must be in [-inf, {limit_m * 1e6:.1f} um] to keep the cone "
            f"hoop stress below yield {ring.yield_strength_pa / 1e6:g} MPa, "
            f"got {effective_m * 1e6:.3f} um")
    pressure = max(effective_m, 0.0) / bracket
    growth = 2.0 * pressure * d * d * di / (ring.youngs_modulus_pa * (di * di - d * d))
    return FitResult(effective_m, pressure, pressure * hoop_per_pressure, growth)


def _cup_compliance_m_per_pa(geometry: BearingGeometry, cup: Material, hub: Material,
                              hub_outer_diameter_m: float) -> float:
    """Lame bracket of the cup-in-hub fit: interference = pressure * D * bracket (D the cup's outer diameter)."""
    d_o, big_d, d_h = geometry.cup_raceway_diameter_m, geometry.outer_diameter_m, hub_outer_diameter_m
    if not d_h > big_d:
        raise ModelInputError(f"hub_outer_diameter_m must be in ({big_d:g}, inf), got {d_h!r}")
    hub_term = ((d_h * d_h + big_d * big_d) / (d_h * d_h - big_d * big_d) + hub.poisson_ratio) / hub.youngs_modulus_pa
    cup_term = ((big_d * big_d + d_o * d_o) / (big_d * big_d - d_o * d_o) - cup.poisson_ratio) / cup.youngs_modulus_pa
    return big_d * (hub_term + cup_term)


def lame_cup_fit(interference_m: float, geometry: BearingGeometry, cup: Material, hub: Material,
                 hub_outer_diameter_m: float) -> CupFitResult:
    """Fit pressure, raceway hoop stress and raceway contraction of the cup in the hub.

    The cup is a thick cylinder from the mean raceway diameter Do to its outer diameter D, the hub
    one from D to ``hub_outer_diameter_m``: p = delta / (D [((Dh^2 + D^2) / (Dh^2 - D^2) + nu_h) / E_h
    + ((D^2 + Do^2) / (D^2 - Do^2) - nu_c) / E_c]); the raceway contracts by 2 p D^2 Do / (E_c (D^2 - Do^2))
    and its hoop stress is -2 p D^2 / (D^2 - Do^2). Raises ModelInputError if that stress exceeds yield.
    """
    d_o, big_d = geometry.cup_raceway_diameter_m, geometry.outer_diameter_m
    bracket = _cup_compliance_m_per_pa(geometry, cup, hub, hub_outer_diameter_m)
    hoop_per_pressure = 2.0 * big_d * big_d / (big_d * big_d - d_o * d_o)
    limit_m = cup.yield_strength_pa / hoop_per_pressure * bracket
    if interference_m > limit_m:
        raise ModelInputError(
            f"cup interference must be in [-inf, {limit_m * 1e6:.1f} um] to keep the cup raceway's hoop "
            f"stress below yield {cup.yield_strength_pa / 1e6:g} MPa, got {interference_m * 1e6:.3f} um")
    pressure = max(interference_m, 0.0) / bracket
    contraction = 2.0 * pressure * big_d * big_d * d_o / (cup.youngs_modulus_pa * (big_d * big_d - d_o * d_o))
    return CupFitResult(interference_m, pressure, -pressure * hoop_per_pressure, contraction)


def thermal_fit_change_m(bore_m: float, shaft: Material, ring: Material,
                         shaft_rise_k: float, cone_rise_k: float) -> float:
    """Change of diametral interference d * (alpha_s dT_s - alpha_r dT_r); > 0 tightens."""
    return bore_m * (shaft.thermal_expansion_per_k * shaft_rise_k
                     - ring.thermal_expansion_per_k * cone_rise_k)


def thermal_clearance_change_m(geometry: BearingGeometry, material: Material, roller_rise_k: float,
                               cone_rise_k: float, cup_rise_k: float) -> float:
    """Free thermal change of the radial clearance: alpha (Do dT_cup - Di dT_cone - 2 Dwm cos am dT_roller)."""
    roller_span_m = geometry.cup_raceway_diameter_m - geometry.cone_raceway_diameter_m
    return material.thermal_expansion_per_k * (
        geometry.cup_raceway_diameter_m * cup_rise_k
        - geometry.cone_raceway_diameter_m * cone_rise_k
        - roller_span_m * roller_rise_k)


def operating_clearance_m(adjusted_clearance_m: float, fit: FitResult,
                          thermal_change_m: float) -> float:
    """Radial operating clearance (diametral play); negative = preload."""
    return adjusted_clearance_m - fit.raceway_growth_m + thermal_change_m

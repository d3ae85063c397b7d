"""Thermal displacements at the shaft-cone fit and the change of interference they cause (Fig. 11).

All displacements are DIAMETRAL (m), like the interference; the radial growth is half. A part's
displacement is u = alpha * dT * lever, with dT its temperature rise above the temperature at which
the interference is stated (``FitParameters.reference_temperature_c``). The fit change is
u_shaft - u_cone (> 0 tightens), the paper's own relation (its 12.88 - 8.73 = 8.61 - 4.45 um).

* **Physical** (levers ``None`` = the bore diameter d): u_shaft = alpha_s dT_s d is the free growth
  of the shaft at the fit, u_cone = alpha_r dT_c d that of the cone bore (a ring's bore grows with
  the ring's mean temperature), so the fit change is d (alpha_s dT_s - alpha_r dT_c),
  ``fit.thermal_fit_change_m``. Heat reaches the shaft only through the cone, so in the network
  dT_shaft < dT_cone: the fit LOOSENS slightly with load (about -0.06 um at 2000 N, -0.24 um at 8000 N)
  and no single factor on these growths can give the paper's tightening.
* **Paper profile** (levers set by ``paper_profile``): the paper's shaft and cone values rise
  by 12.88 and 8.73 um from 2000 to 8000 N, 3.3x and 2.1x the diametral growth of a 30 mm fit. They
  behave like finite-element TOTAL displacements, which grow with the distance from the model's
  fixed point, not with the fit radius: each part gets its own effective length (lever), the shaft's
  (~0.1 m, about a cutter shaft's length) longer than the cone's, and it is these levers, not the
  temperatures, that make the paper's fit tighten. This is a calibration, not physics.
* **Uniform temperature, no fit change.** A lever describes the displacement the HEATING causes
  (the finite-element model heats from its ambient); a uniform change of temperature of the whole
  cutter is a plain free growth at the fit diameter, which leaves a same-material fit unchanged.
  So the rise above the reference is split at the ambient: u = alpha [d (T_amb - T_ref) + lever
  (T - T_amb)] (``ambient_rise_k`` = T_amb - T_ref). A cold rig at any ambient then has a fit
  change of exactly 0 (it was -0.8 um at 20 C with the paper profile's 22 C reference), and the
  paper's own curves (ambient = reference) are unchanged.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .catalogue import BearingGeometry, Material
from .errors import ModelInputError, require_in_range
from .provenance import Kind, param

__all__ = ["MAX_LEVER_M", "ThermalDisplacement", "ThermalDisplacementParameters", "thermal_displacement"]

MAX_LEVER_M = 1.0
"""Upper bound of an effective length (m): the rig's parts are well below a metre."""


@dataclass(frozen=True)
class ThermalDisplacementParameters:
    """Effective lengths (m) turning a temperature rise into a diametral displacement.

    ``None`` is the physical value, the bore diameter d of the bearing.
    """

    shaft_lever_m: float | None = param(
        None, Kind.TEXTBOOK, "None = the bore diameter: free thermal growth at the fit (Lame / alpha dT d); the "
        "paper profile's lever is fitted on Fig. 11 (model/paper_profile.py)")
    cone_lever_m: float | None = param(
        None, Kind.TEXTBOOK, "None = the bore diameter: free thermal growth of the cone bore; the paper profile's "
        "lever is fitted on Fig. 11 (model/paper_profile.py)")

    def __post_init__(self) -> None:
        for name in ("shaft_lever_m", "cone_lever_m"):
            value = getattr(self, name)
            if value is not None:
                require_in_range(name, value, 1e-6, MAX_LEVER_M)

    @property
    def is_physical(self) -> bool:
        """True if both levers are the bore diameter (no calibration)."""
        return self.shaft_lever_m is None and self.cone_lever_m is None


@dataclass(frozen=True)
class ThermalDisplacement:
    """Diametral thermal displacements of the shaft at the fit and of the cone bore (m)."""

    shaft_m: float
    cone_m: float

    @property
    def fit_change_m(self) -> float:
        """Change of diametral interference u_shaft - u_cone (m); > 0 tightens."""
        return self.shaft_m - self.cone_m


def _rise(name: str, value: float) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ModelInputError(f"{name} must be a finite number of kelvin, got {value!r}") from None
    if not math.isfinite(number):
        raise ModelInputError(f"{name} must be a finite number of kelvin, got {value!r}")
    return number


def thermal_displacement(geometry: BearingGeometry, shaft: Material, ring: Material,
                         params: ThermalDisplacementParameters, shaft_rise_k: float,
                         cone_rise_k: float, ambient_rise_k: float = 0.0) -> ThermalDisplacement:
    """Displacements of shaft and cone for rises above the reference (K).

    u = alpha [d a + lever (dT - a)] with a = ``ambient_rise_k`` (ambient minus reference): the
    uniform part a grows freely at the bore d, the heating above the ambient with the lever.
    """
    d = geometry.bore_m
    shaft_lever = d if params.shaft_lever_m is None else params.shaft_lever_m
    cone_lever = d if params.cone_lever_m is None else params.cone_lever_m
    uniform = _rise("ambient_rise_k", ambient_rise_k)
    shaft_heating = _rise("shaft_rise_k", shaft_rise_k) - uniform
    cone_heating = _rise("cone_rise_k", cone_rise_k) - uniform
    return ThermalDisplacement(
        shaft_m=shaft.thermal_expansion_per_k * (d * uniform + shaft_heating * shaft_lever),
        cone_m=ring.thermal_expansion_per_k * (d * uniform + cone_heating * cone_lever),
    )

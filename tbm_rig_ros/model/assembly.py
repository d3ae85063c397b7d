"""How the bearing pair is assembled, and its clearance from a measurable endplay.

The pair's adjusted clearance c0 (``FitParameters.adjusted_clearance_m``, diametral) is what the
fitter sets; what the press fits then do to it depends on the order of the work (``Assembly``):

* ``SET_BEFORE_PRESSING`` (default, the model before the option existed): the pair is set to c0 as
  a unit, then the cups are pressed into the hub and the cones onto the shaft; both fits' raceway
  changes close the clearance: c = c0 - Delta_cone - Delta_cup (+ thermal).
* ``ADJUSTED_AFTER_MOUNTING``: both fits are made first, then the pair is adjusted (to an endplay
  or a rolling torque) to c0; the cold fits are absorbed in the setting: c = c0 (+ thermal,
  including the thermal change of the cone fit).
* ``CONSTANT_FORCE``: a spring (or a hydraulic nut) holds the axial preload force
  ``FitParameters.preload_force_n``; the clearance is the one whose preload is that force
  (``pair.pair_preload_n``), independent of the fits and of the temperatures (the spring takes them).

Endplay. In ``pair`` a roller's normal gap is g = (c / 2) cos(alpha_m); an axial shift z of the hub
closes it by z sin(alpha_m) in one bearing and opens it in the other. The hub travels from one
bearing's contact to the other's by e_a = 2 g / sin(alpha_m) = c / tan(alpha_m): the pair's axial
play (endplay). A negative endplay is a preload (c < 0): the axial range between the two bearings'
lift-off.
"""

from __future__ import annotations

import enum
import math

from .catalogue import BearingGeometry
from .errors import require_in_range

__all__ = ["Assembly", "MAX_CLEARANCE_M", "clearance_from_endplay_m", "endplay_from_clearance_m", "max_endplay_m"]

MAX_CLEARANCE_M = 200e-6
"""The adjusted clearance's range (+-200 um, ``FitParameters.adjusted_clearance_m``)."""


class Assembly(enum.Enum):
    """The order in which the pair is set and its fits are made (module doc); profile files name
    them in lower case: ``fit.assembly: adjusted_after_mounting``."""

    SET_BEFORE_PRESSING = "set before pressing"
    ADJUSTED_AFTER_MOUNTING = "adjusted after mounting"
    CONSTANT_FORCE = "constant force"


def endplay_from_clearance_m(clearance_m: float, geometry: BearingGeometry) -> float:
    """The pair's axial play e_a = c / tan(alpha_m) (m; negative = preload)."""
    require_in_range("clearance_m", clearance_m, -MAX_CLEARANCE_M, MAX_CLEARANCE_M)
    return clearance_m / math.tan(geometry.mean_contact_angle_rad)


def max_endplay_m(geometry: BearingGeometry) -> float:
    """The largest endplay (either sign) ``clearance_from_endplay_m`` takes: MAX_CLEARANCE_M / tan(alpha_m)."""
    return MAX_CLEARANCE_M / math.tan(geometry.mean_contact_angle_rad)


def clearance_from_endplay_m(endplay_m: float, geometry: BearingGeometry) -> float:
    """The diametral clearance c = e_a tan(alpha_m) of a measured endplay (m; negative = preload)."""
    limit_m = max_endplay_m(geometry)
    require_in_range("endplay_m", endplay_m, -limit_m, limit_m)
    return endplay_m * math.tan(geometry.mean_contact_angle_rad)

"""Required ("basic") interference of an inner ring on its shaft, by the NSK/NTN catalogue method.

Catalogue method (NSK Technical Report CAT. E728g §3.2 "Required effective interference due to
load"; NTN "Ball and Roller Bearings" CAT. 2200/E §7.3.3, formulae (7.1)–(7.3)), diametral, µm:

* load:        ΔdF = 0.08·√(d·Fr/B)   (Fr in N; the same formula reads 0.25·√(d·Fr/B) with Fr in
  kgf), and for a heavy load, Fr > f·C0r, ΔdF = 0.02·Fr/B (0.2·Fr/B with kgf). NSK puts the
  heavy-load limit at f = 0.2, NTN at f = 0.3; ``heavy_load_fraction`` selects it.
* temperature: ΔdT = 0.0015·d·ΔT, ΔT the difference between the bearing interior and the
  surroundings (K).
* The sum is the *effective* interference; the *apparent* one to put on the drawing allows for the
  smoothing of the seat at press fit: apparent = effective·(d + s)/d with s = 2 mm for a ground
  shaft and 3 mm for a machined one (``ShaftFinish``, shared with the Lamé fit in ``model.fit``).

d and B in mm. With d = 30, B = 17, Fr = 5000 N (the whole cutter load on one cone, the
conservative reading; each cone of the back-to-back pair really carries a share of it) and
ΔT = 30 K: 7.51 + 1.35 = 8.86 µm effective, 9.45 µm apparent on a ground shaft.

``paper_route_required_interference_um`` reproduces how the paper obtained its 0.025 mm: the kgf
coefficient 0.25 applied to a load in newtons, no seat-smoothing factor (docs/physics.md §1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..errors import ModelInputError, require_in_range, require_positive
from ..press_fit import ShaftFinish

__all__ = ["CATALOGUE_LABEL", "PAPER_ROUTE_LABEL", "RequiredInterference",
           "paper_route_required_interference_um", "required_interference_um"]

LOAD_COEFFICIENT_N = 0.08
"""ΔdF = 0.08·√(d·Fr/B) µm with Fr in N."""
LOAD_COEFFICIENT_KGF = 0.25
"""The same formula with Fr in kgf (0.25 ≈ 0.08·√9.80665)."""
HEAVY_LOAD_COEFFICIENT_N = 0.02
"""ΔdF = 0.02·Fr/B µm with Fr in N, for Fr > heavy_load_fraction·C0r."""
TEMPERATURE_COEFFICIENT_PER_K = 0.0015
"""ΔdT = 0.0015·d·ΔT µm (d in mm, ΔT in K)."""

CATALOGUE_LABEL = "catalogue method (NSK/NTN), Fr in N"
PAPER_ROUTE_LABEL = ("reproduction of the paper's unit slip: kgf coefficient 0.25 applied to a "
                     "load in N, no seat-smoothing factor (not a valid design value)")


@dataclass(frozen=True)
class RequiredInterference:
    """Terms of a required interference (diametral, µm)."""

    load_term_um: float
    temperature_term_um: float
    effective_um: float
    """load + temperature: what must remain after the seat has been smoothed by pressing."""
    total_um: float
    """Apparent (drawing) interference: effective·(d + s)/d."""
    heavy_load: bool
    """True if the heavy-load formula 0.02·Fr/B was used."""
    label: str


def required_interference_um(*, bore_mm: float, width_mm: float, radial_load_n: float,
                             temperature_difference_k: float,
                             static_load_rating_n: float | None = None,
                             heavy_load_fraction: float = 0.2,
                             shaft_finish: ShaftFinish = ShaftFinish.GROUND) -> RequiredInterference:
    """Required apparent interference of an inner ring under a rotating or indeterminate load.

    ``static_load_rating_n`` (C0r) enables the heavy-load branch; without it the light/normal-load
    formula is used for any load.
    """
    d = require_in_range("bore_mm", bore_mm, 1.0, 500.0)
    b = require_positive("width_mm", width_mm)
    fr = require_in_range("radial_load_n", radial_load_n, 0.0, 1e8)
    dt = require_in_range("temperature_difference_k", temperature_difference_k, 0.0, 300.0)
    fraction = require_in_range("heavy_load_fraction", heavy_load_fraction, 0.05, 1.0)
    if not isinstance(shaft_finish, ShaftFinish):
        raise ModelInputError(f"shaft_finish must be one of {[f.name for f in ShaftFinish]}, "
                              f"got {shaft_finish!r}")
    heavy = False
    if static_load_rating_n is not None:
        c0r = require_positive("static_load_rating_n", static_load_rating_n)
        heavy = fr > fraction * c0r
    load = HEAVY_LOAD_COEFFICIENT_N * fr / b if heavy else LOAD_COEFFICIENT_N * math.sqrt(d * fr / b)
    temperature = TEMPERATURE_COEFFICIENT_PER_K * d * dt
    effective = load + temperature
    apparent = effective * (d * 1e-3 + shaft_finish.value) / (d * 1e-3)
    label = f"{CATALOGUE_LABEL}, {'heavy' if heavy else 'normal'} load, {shaft_finish.name.lower()} shaft"
    return RequiredInterference(load, temperature, effective, apparent, heavy, label)


def paper_route_required_interference_um(*, bore_mm: float = 30.0, width_mm: float = 17.0,
                                         radial_load_n: float = 5000.0,
                                         temperature_difference_k: float = 30.0
                                         ) -> RequiredInterference:
    """The paper's own route, reproduced: 0.25·√(d·Fr/B) + 0.0015·d·ΔT with Fr in N.

    This is a reproduction of a unit slip, not a design value: 0.25 is the coefficient for Fr in
    kgf, so applying it to newtons overstates the load term by √9.81 ≈ 3.1. Defaults are the
    paper's case (d 30 mm, B 17 mm, 5000 N, ΔT 30 K) → 23.48 + 1.35 = 24.83 µm ≈ its 0.025 mm.
    The catalogue value for the same inputs is ``required_interference_um``.
    """
    d = require_in_range("bore_mm", bore_mm, 1.0, 500.0)
    b = require_positive("width_mm", width_mm)
    fr = require_in_range("radial_load_n", radial_load_n, 0.0, 1e8)
    dt = require_in_range("temperature_difference_k", temperature_difference_k, 0.0, 300.0)
    load = LOAD_COEFFICIENT_KGF * math.sqrt(d * fr / b)
    temperature = TEMPERATURE_COEFFICIENT_PER_K * d * dt
    total = load + temperature
    return RequiredInterference(load, temperature, total, total, False, PAPER_ROUTE_LABEL)

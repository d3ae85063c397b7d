"""Catalogue data: bearing geometry and material constants (SI units)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from .errors import ModelInputError, require_positive
from .provenance import Kind, label, param, param_required

__all__ = ["BEARING_32006X", "BEARING_STEEL", "BearingGeometry", "Material"]

_M, _T = Kind.MEASURED_IN_PAPER, Kind.TEXTBOOK


@dataclass(frozen=True)
class BearingGeometry:
    """Tapered roller bearing geometry (metres, radians).

    ``cup_width_m`` is the paper's Table 1 value (13 mm) and is the one the model uses (cup mass);
    ``cup_width_catalogue_m`` keeps the catalogue value (14 mm) for reference only.
    """

    bore_m: float = param_required(_M, "Table 1: d = 30 mm (32006X)")
    outer_diameter_m: float = param_required(_M, "Table 1: D = 55 mm")
    cone_width_m: float = param_required(_M, "Table 1: B = 17 mm")
    cup_width_m: float = param_required(_M, "Table 1: C = 13 mm (catalogues give 14 mm)")
    cup_width_catalogue_m: float = param_required(
        Kind.CATALOGUE, "SKF / Timken 32006X: C = 14 mm (kept for reference, the model uses Table 1's)")
    pitch_diameter_m: float = param_required(_M, "Table 1: dm = 42.5 mm")
    mean_contact_angle_rad: float = param_required(_M, "Table 1: alpha_m = 13.5 deg")
    half_cone_angle_rad: float = param_required(
        _M, "Table 1: beta = 2.5 deg (disagrees with the table's own Dw, dw, L: 1.90 deg)")
    roller_length_m: float = param_required(_M, "Table 1: L = 12.09 mm")
    roller_large_diameter_m: float = param_required(_M, "Table 1: Dw = 6.24 mm")
    roller_small_diameter_m: float = param_required(_M, "Table 1: dw = 5.44 mm")
    roller_count: int = param(20, Kind.ASSUMED, "not published (Table 1 omits it); 20 rollers estimated "
                              "from the pitch circle and roller diameter of Table 1",
        plausible=(18, 22), why="Z = pi dm / (Dw + gap): 21.4 with no gap between rollers of Table 1's size; cages of this size leave 5-15 % of the pitch circle, 18-21 rollers; 22 an upper bound")
    source: str = label("")
    radial_clearance_group_n_min_m: float = param(
        5e-6, Kind.STANDARD,
        "ISO 5753-1 radial internal clearance, Group N, 24 < d <= 30 mm: 5-20 um (the radial-bearing "
        "table; a single tapered roller bearing has no clearance class, the pair is adjusted)")
    radial_clearance_group_n_max_m: float = param(
        20e-6, Kind.STANDARD, "ISO 5753-1 radial internal clearance, Group N, 24 < d <= 30 mm: 5-20 um")
    axial_load_factor_y: float = param(
        1.4, Kind.CATALOGUE, "SKF 32006 X: Y = 1.4 (e = 0.43); induced axial force 0.5 Fr / Y")

    def __post_init__(self) -> None:
        for name in ("bore_m", "outer_diameter_m", "pitch_diameter_m", "roller_length_m",
                     "roller_large_diameter_m", "roller_small_diameter_m", "cone_width_m",
                     "cup_width_m"):
            require_positive(name, getattr(self, name))
        if not self.bore_m < self.pitch_diameter_m < self.outer_diameter_m:
            raise ModelInputError(
                f"pitch_diameter_m must be in ({self.bore_m:g}, {self.outer_diameter_m:g}), "
                f"got {self.pitch_diameter_m!r}")
        if not (isinstance(self.roller_count, int) and 3 <= self.roller_count <= 200):
            raise ModelInputError(f"roller_count must be an int in [3, 200], got {self.roller_count!r}")

    @property
    def cup_contact_angle_rad(self) -> float:
        """Outer-ring (cup) contact angle alpha_o = alpha_m + beta."""
        return self.mean_contact_angle_rad + self.half_cone_angle_rad

    @property
    def cone_contact_angle_rad(self) -> float:
        """Inner-ring (cone) contact angle alpha_i = alpha_m - beta."""
        return self.mean_contact_angle_rad - self.half_cone_angle_rad

    @property
    def roller_half_angle_rad(self) -> float:
        """Half-angle of the roller's taper from its dimensions, atan((Dw − dw) / (2 L)).

        For Table 1 this is 1.90°, not the table's β = 2.5°. The model uses the table's β for the
        contact angles (it fixes αo = 16°, which agrees with the catalogue's e = 0.43, Y = 1.4);
        this property keeps the disagreement visible.
        """
        return math.atan((self.roller_large_diameter_m - self.roller_small_diameter_m)
                         / (2.0 * self.roller_length_m))

    @property
    def mean_roller_diameter_m(self) -> float:
        """Dwm = (Dw + dw) / 2."""
        return 0.5 * (self.roller_large_diameter_m + self.roller_small_diameter_m)

    @property
    def cone_raceway_diameter_m(self) -> float:
        """Mean cone raceway diameter Di = dm - Dwm cos(alpha_m)."""
        return self.pitch_diameter_m - self.mean_roller_diameter_m * math.cos(self.mean_contact_angle_rad)

    @property
    def cup_raceway_diameter_m(self) -> float:
        """Mean cup raceway diameter Do = dm + Dwm cos(alpha_m)."""
        return self.pitch_diameter_m + self.mean_roller_diameter_m * math.cos(self.mean_contact_angle_rad)

    @property
    def contact_length_m(self) -> float:
        """Line-contact length used by Palmgren's law: the full roller length L (as the paper)."""
        return self.roller_length_m


@dataclass(frozen=True)
class Material:
    """Isotropic linear-elastic material with thermal properties (SI)."""

    name: str = label()
    youngs_modulus_pa: float = param_required(_T, "bearing steel 100Cr6/GCr15: E = 208 GPa (handbook value)")
    poisson_ratio: float = param_required(_T, "steel: nu = 0.3 (handbook value)")
    thermal_expansion_per_k: float = param_required(_T, "100Cr6: alpha = 11.5e-6 /K (handbook value)")
    density_kg_per_m3: float = param_required(_T, "steel: 7850 kg/m3 (handbook value)")
    specific_heat_j_per_kg_k: float = param_required(_T, "steel: c = 460 J/(kg K) (Incropera, carbon steels)")
    conductivity_w_per_m_k: float = param_required(_T, "100Cr6: k = 40-46 W/(m K); 45 (handbook value)")
    yield_strength_pa: float = param_required(
        Kind.ASSUMED, "1000 MPa, a conservative round value below hardened 100Cr6's (> 1.5 GPa handbook)",
        plausible=(1000000000.0, 2000000000.0), why='through-hardened 100Cr6 yields at 1.5-2 GPa; 1 GPa a conservative floor')

    def __post_init__(self) -> None:
        for name in ("youngs_modulus_pa", "density_kg_per_m3", "specific_heat_j_per_kg_k",
                     "conductivity_w_per_m_k", "yield_strength_pa"):
            require_positive(name, getattr(self, name))
        if not 0.0 <= self.poisson_ratio < 0.5:
            raise ModelInputError(f"poisson_ratio must be in [0, 0.5), got {self.poisson_ratio!r}")


BEARING_32006X = BearingGeometry(
    bore_m=30e-3,
    outer_diameter_m=55e-3,
    cone_width_m=17e-3,
    cup_width_m=13e-3,
    cup_width_catalogue_m=14e-3,
    pitch_diameter_m=42.5e-3,
    mean_contact_angle_rad=math.radians(13.5),
    half_cone_angle_rad=math.radians(2.5),
    roller_length_m=12.09e-3,
    roller_large_diameter_m=6.24e-3,
    roller_small_diameter_m=5.44e-3,
    roller_count=20,
    source=("Paper Table 1 (d, D, B, C=13 mm, dm, alpha_m, beta, L, Dw, dw); C=14 mm from "
            "manufacturer catalogues; roller count not published, 20 assumed from geometry."),
)

BEARING_STEEL = Material(
    name="bearing steel (GCr15 / 100Cr6)",
    youngs_modulus_pa=208e9,
    poisson_ratio=0.3,
    thermal_expansion_per_k=11.5e-6,
    density_kg_per_m3=7850.0,
    specific_heat_j_per_kg_k=460.0,
    conductivity_w_per_m_k=45.0,
    yield_strength_pa=1000e6,
)

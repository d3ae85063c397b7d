"""Heat sources of the cutter: bearing friction (SKF four-term model), rock rolling work, seal drag.

All powers are for the whole cutter (both bearings). Where each source enters the thermal network
is decided here too (``heat_by_node``).

Bearing friction: the SKF model for calculating the frictional moment (SKF Rolling bearings
catalogue, section "Friction"), M = M_rr + M_sl + M_seal + M_drag per bearing, in N mm with dm in
mm, n in rpm, nu in mm2/s and loads in N; for a tapered roller bearing

* rolling   M_rr = phi_ish phi_rs G_rr (nu n)^0.6,  G_rr = R1 dm^2.38 (Fr + R2 Y Fa)^0.31;
* sliding   M_sl = mu_sl G_sl,  G_sl = S1 dm^0.82 (Fr + S2 Y Fa),
  mu_sl = phi_bl mu_bl + (1 - phi_bl) mu_EHL,  phi_bl = exp(-2.6e-8 (n nu)^1.4 dm);
* inlet shear heating  phi_ish = 1 / (1 + 1.84e-9 (n dm)^1.28 nu^0.64);
* kinematic replenishment  phi_rs = exp(-K_rs nu n (d + D) sqrt(K_Z / (2 (D - d))));
* seals: the cutter's floating seal is no SKF bearing seal, so M_seal is a named torque of the
  whole cutter (``seal_drag_torque_n_m``); drag: SKF's M_drag is for an oil bath, ~n^2, zero here
  (grease / oil mist at 20 rpm).

The loads are those the bearing's rollers actually carry, so the friction sees the preload: Fr is
the radial load of the bearing (cutter load / 2) and Fa is the axial force of the pair's equilibrium
(its rollers' normals at the mean angle: ``axial_loads_n``), from the roller contact loads (``roller_contact_loads_n``: the
normal load of every roller's cup contact, both bearings). With clearance that is the induced axial
force (~0.36 Fr, ISO 281's 0.5 Fr / Y); an interference that turns the clearance into a preload
loads every roller and Fa grows with it (SKF: Fa is the total axial load, preload included). H =
omega M (M in N m).

For the 32006X at 20 rpm (nu n = 1200), with the rig's 30 um fit (a ~6 kN axial preload, issue 26's
numbers): M_rr ~ 0.04 N m, M_sl ~ 0.8 N m per bearing (mu_sl ~ 0.15, boundary-lubricated at this speed),
so the bearing friction is ~3.6 W for the pair at 2-8 kN; the rock's rolling work brings 1.1 / 11 / 36 W
at 2 / 5 / 8 kN and the seal 2.1 W (6.8 / 16.8 / 41.8 W in all). The friction is the part that depends
on the fit: without it (0 um) the pair runs with clearance and M_sl falls to ~0.2 N m.

Rock rolling work: P = RC Fn v, v = omega R_mount, with RC = Froll / Fn from the project's CSM
(``csm``: 0.011 / 0.043 / 0.087 at 2 / 5 / 8 kN under the 6.5-inch disc, so P ~ Fn^2.5); the share ``rock_heat_fraction``
enters the cutter at the disc ring, i.e. the hub node (the rest goes into the rock and the chips).

``HeatParameters.heat_scale`` and ``load_independent_torque_n_m`` are 1 and 0 (physical); the
paper profile (``paper_profile``) sets them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .catalogue import BearingGeometry
from .csm import RockParameters, csm_rolling_coefficient, rock_under_cutter
from .errors import ModelInputError, require_in_range
from .provenance import Kind, param, param_factory
from .thermal import BEARINGS_PER_CUTTER, Node

__all__ = ["BearingFriction", "HeatParameters", "HeatSources", "bearing_friction", "heat_by_node", "heat_sources",
           "axial_loads_n"]

_SKF = "SKF Rolling bearings catalogue, Friction: the SKF model for calculating the frictional moment"
_SKF_320X = (f"{_SKF}, geometry constants of tapered roller bearings, series 320 X (value as recalled from "
             "the catalogue table, not re-read from the print)")


@dataclass(frozen=True)
class HeatParameters:
    """Heat source coefficients, each with its provenance (``tbm-rig model --provenance``)."""

    lubricant_viscosity_mm2_per_s: float = param(
        60.0, Kind.ASSUMED, "grease base oil at the operating temperature; the paper names no lubricant",

        plausible=(20.0, 150.0), why='grease base oils ISO VG 68-460 at 40-80 degC operating temperature')
    skf_r1: float = param(2.38e-6, Kind.CATALOGUE, _SKF_320X + ": R1")
    skf_r2: float = param(10.9, Kind.CATALOGUE, _SKF_320X + ": R2")
    skf_s1: float = param(0.014, Kind.CATALOGUE, _SKF_320X + ": S1")
    skf_s2: float = param(2.0, Kind.CATALOGUE, _SKF_320X + ": S2")
    boundary_friction_coefficient: float = param(0.15, Kind.CATALOGUE, f"{_SKF}: mu_bl = 0.15")
    ehl_friction_coefficient: float = param(0.002, Kind.CATALOGUE, f"{_SKF}: mu_EHL = 0.002 for tapered roller "
                                                                    "bearings")
    replenishment_constant_krs: float = param(3e-8, Kind.CATALOGUE, f"{_SKF}: K_rs = 3e-8, low oil level / grease")
    geometry_constant_kz: float = param(6.0, Kind.CATALOGUE, f"{_SKF}: K_Z = 6 for tapered roller bearings "
                                                             "(recalled)")
    drag_torque_n_m: float = param(0.0, Kind.ASSUMED, "SKF's M_drag is for an oil bath (~n^2); grease at 20 rpm: 0",
        plausible=(0.0, 0.1), why="SKF's oil-bath drag scaled to grease packing at 10-40 rpm: at most 0.1 N m")
    sliding_heat_to_rollers_share: float = param(
        0.5, Kind.ASSUMED, "rib-roller end sliding heat split equally between the rollers and the cone",
        plausible=(0.3, 0.7), why='an equal split +- 0.2: the roller end and the rib are of one steel, the rib is better cooled')
    rock: RockParameters = param_factory(
        RockParameters, Kind.ASSUMED, "CSM rock of model.csm; cutter radius = RigParameters.cutter_radius_m")
    rock_heat_fraction: float = param(
        0.3, Kind.CHOSEN_TO_MATCH, "share of the rolling work entering the cutter; chosen with the former fixed "
        "RC 0.08 so that the physical roller rise equalled the paper's +15.87 K (Fig. 10); with the CSM's rolling "
        "coefficient it no longer matches Fig. 10 (physical rise 8.3 K, 2-8 kN): kept, and varied over its range",
        plausible=(0.1, 0.5), why="10-50 % of the rolling work into the cutter: the rest goes into the rock and the "
        "chips (no measurement for a disc this size)")
    seal_drag_torque_n_m: float = param(1.0, Kind.ASSUMED, "floating seal drag of the cutter (whole cutter)",
        plausible=(0.3, 3.0), why='floating (duo-cone) seal drag of small disc cutters, 0.3-3 N m')
    heat_scale: float = param(1.0, Kind.CHOICE, "1 = the physical sources unscaled; the paper profile fits it "
                                                 "on Fig. 10 (model/paper_profile.py)")
    load_independent_torque_n_m: float = param(
        0.0, Kind.ASSUMED, "0 = none; the paper profile fits it on Fig. 10 (model/paper_profile.py)",
        plausible=(0.0, 1.0), why="unmodelled drag beyond SKF's terms and the seal (grease churning, cage): SKF-level estimates stay below 1 N m; the paper profile's fitted 11 N m (23 W at 20 rpm) lies ~10x above it")

    def __post_init__(self) -> None:
        require_in_range("lubricant_viscosity_mm2_per_s", self.lubricant_viscosity_mm2_per_s, 1.0, 1e4)
        require_in_range("skf_r1", self.skf_r1, 0.0, 1e-3)
        require_in_range("skf_r2", self.skf_r2, 0.0, 100.0)
        require_in_range("skf_s1", self.skf_s1, 0.0, 1.0)
        require_in_range("skf_s2", self.skf_s2, 0.0, 100.0)
        require_in_range("boundary_friction_coefficient", self.boundary_friction_coefficient, 0.0, 1.0)
        require_in_range("ehl_friction_coefficient", self.ehl_friction_coefficient, 0.0, 1.0)
        require_in_range("replenishment_constant_krs", self.replenishment_constant_krs, 0.0, 1e-6)
        require_in_range("geometry_constant_kz", self.geometry_constant_kz, 0.1, 100.0)
        require_in_range("drag_torque_n_m", self.drag_torque_n_m, 0.0, 100.0)
        require_in_range("sliding_heat_to_rollers_share", self.sliding_heat_to_rollers_share, 0.0, 1.0)
        if not isinstance(self.rock, RockParameters):
            raise ModelInputError(f"rock must be a RockParameters, got {type(self.rock).__name__}")
        require_in_range("rock_heat_fraction", self.rock_heat_fraction, 0.0, 1.0)
        require_in_range("seal_drag_torque_n_m", self.seal_drag_torque_n_m, 0.0, 100.0)
        require_in_range("heat_scale", self.heat_scale, 0.0, 100.0)
        require_in_range("load_independent_torque_n_m", self.load_independent_torque_n_m, 0.0, 100.0)


@dataclass(frozen=True)
class BearingFriction:
    """SKF frictional moments of ONE bearing (N m)."""

    rolling_n_m: float
    sliding_n_m: float
    drag_n_m: float

    @property
    def total_n_m(self) -> float:
        return self.rolling_n_m + self.sliding_n_m + self.drag_n_m


@dataclass(frozen=True)
class HeatSources:
    """Heat powers of the whole cutter (W), ``heat_scale`` applied."""

    rolling_friction_w: float
    sliding_friction_w: float
    rock_w: float
    seal_w: float
    load_independent_w: float = 0.0
    drag_w: float = 0.0

    @property
    def bearing_friction_w(self) -> float:
        """Rolling + sliding + drag of both bearings."""
        return self.rolling_friction_w + self.sliding_friction_w + self.drag_w

    @property
    def total_w(self) -> float:
        return self.bearing_friction_w + self.rock_w + self.seal_w + self.load_independent_w


def axial_loads_n(geometry: BearingGeometry, roller_contact_loads_n: np.ndarray) -> np.ndarray:
    """Axial force of each bearing, the pair's: Fa = tan(alpha_m) cos(alpha_o) sum_j Q_o,j (N).

    The pair (``pair``) sets each roller's normal along the mean contact angle alpha_m and its cup
    contact load Q_o shares the radial component (``PairState.contact_loads_n``); so the axial force
    the pair's equilibrium carries is sum Q sin(alpha_m) = tan(alpha_m) sum Q_o cos(alpha_o). (Taking
    sin(alpha_o) sum Q_o instead gave tan 16 / tan 13.5 = 1.19 times the pair's own axial force.)"""
    loads = np.asarray(roller_contact_loads_n, dtype=float)
    if loads.ndim != 2 or loads.shape[0] != BEARINGS_PER_CUTTER or not np.all(np.isfinite(loads)) \
            or np.any(loads < 0.0):
        raise ModelInputError(f"roller_contact_loads_n must be a {BEARINGS_PER_CUTTER} x Z array of loads in "
                              f"[0, inf) N, got shape {loads.shape}")
    return (math.tan(geometry.mean_contact_angle_rad) * math.cos(geometry.cup_contact_angle_rad)
            * loads.sum(axis=1))


def bearing_friction(geometry: BearingGeometry, params: HeatParameters, speed_rpm: float,
                     radial_load_n: float, axial_load_n: float) -> BearingFriction:
    """SKF rolling, sliding and drag moments of one tapered roller bearing (N m)."""
    dm_mm = geometry.pitch_diameter_m * 1e3
    d_mm, big_d_mm = geometry.bore_m * 1e3, geometry.outer_diameter_m * 1e3
    nu, n, y = params.lubricant_viscosity_mm2_per_s, speed_rpm, geometry.axial_load_factor_y
    phi_ish = 1.0 / (1.0 + 1.84e-9 * (n * dm_mm) ** 1.28 * nu ** 0.64)
    phi_rs = math.exp(-params.replenishment_constant_krs * nu * n * (d_mm + big_d_mm)
                      * math.sqrt(params.geometry_constant_kz / (2.0 * (big_d_mm - d_mm))))
    g_rr = params.skf_r1 * dm_mm ** 2.38 * (radial_load_n + params.skf_r2 * y * axial_load_n) ** 0.31
    phi_bl = math.exp(-2.6e-8 * (n * nu) ** 1.4 * dm_mm)
    mu_sl = phi_bl * params.boundary_friction_coefficient + (1.0 - phi_bl) * params.ehl_friction_coefficient
    g_sl = params.skf_s1 * dm_mm ** 0.82 * (radial_load_n + params.skf_s2 * y * axial_load_n)
    return BearingFriction(rolling_n_m=phi_ish * phi_rs * g_rr * (nu * n) ** 0.6 * 1e-3,
                           sliding_n_m=mu_sl * g_sl * 1e-3, drag_n_m=params.drag_torque_n_m)


def heat_sources(geometry: BearingGeometry, params: HeatParameters, cutter_load_n: float, speed_rpm: float,
                 rolling_speed_m_per_s: float, roller_contact_loads_n: np.ndarray,
                 cutter_radius_m: float | None = None) -> HeatSources:
    """Heat powers at a cutter load, ring speed, rolling speed on the rock and roller contact loads.

    ``roller_contact_loads_n``: cup-contact normal load of every roller (N), one row per bearing.
    ``cutter_radius_m`` (default: the rock's) is the CSM cutter radius.
    """
    omega = 2.0 * math.pi * speed_rpm / 60.0
    radial = cutter_load_n / BEARINGS_PER_CUTTER
    friction = [bearing_friction(geometry, params, speed_rpm, radial, float(fa))
                for fa in axial_loads_n(geometry, roller_contact_loads_n)]
    rock = params.rock if cutter_radius_m is None else rock_under_cutter(params.rock, cutter_radius_m)
    rolling_work_w = csm_rolling_coefficient(rock, cutter_load_n) * cutter_load_n * rolling_speed_m_per_s
    scale = params.heat_scale
    return HeatSources(
        rolling_friction_w=scale * omega * sum(f.rolling_n_m for f in friction),
        sliding_friction_w=scale * omega * sum(f.sliding_n_m for f in friction),
        drag_w=scale * omega * sum(f.drag_n_m for f in friction),
        rock_w=scale * params.rock_heat_fraction * rolling_work_w,
        seal_w=scale * params.seal_drag_torque_n_m * omega,
        load_independent_w=params.load_independent_torque_n_m * omega,
    )


def heat_by_node(sources: HeatSources, params: HeatParameters) -> np.ndarray:
    """Heat input of each thermal node (W), indexed by ``Node``.

    Rolling friction and the load-independent drag at the rollers; the rib sliding split between
    rollers and cone; the rock heat at the hub (the disc ring, where the rock contact is); the seal
    drag half at the hub, half at the shaft.
    """
    q = np.zeros(len(Node))
    share = params.sliding_heat_to_rollers_share
    q[Node.ROLLERS] = (sources.rolling_friction_w + sources.drag_w + share * sources.sliding_friction_w
                       + sources.load_independent_w)
    q[Node.CONE] = (1.0 - share) * sources.sliding_friction_w
    q[Node.HUB] = sources.rock_w + 0.5 * sources.seal_w
    q[Node.SHAFT] = 0.5 * sources.seal_w
    return q

"""`tbm-rig model`: the model's analogues of the paper's Section 2.1 numbers and Figs 5–7, 9–11.

Every row has the standard-physics value, the paper profile's value, the paper's published number
and the difference, and the role of each model value: ``fitted`` (a paper-profile constant was
fitted on this very value by paper/profile_fit.py), ``chosen-to-match`` (an input was picked or
fitted by looking at this result: a parameter whose provenance is chosen-to-match names its figure
or section) or ``predicted`` (no input was chosen by looking at it). ``role`` is the paper-profile
value's, ``physical_role`` the physical value's. Where standard physics cannot give the paper's
value, ``note`` says why.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from tbm_rig_ros.model import (
    BEARING_32006X,
    BEARING_STEEL,
    HeatParameters,
    OperatingPoint,
    Profile,
    ShaftFinish,
    lame_fit,
    predict_steady,
    profile_parameters,
)
from tbm_rig_ros.model.profiles import profile_parameter_sources
from tbm_rig_ros.model.paper_profile import LOAD_INDEPENDENT_TORQUE_PAPER_N_M
from tbm_rig_ros.model.provenance import Kind, provenance_of
from tbm_rig_ros.model.press_fit import HOOP_STRESS_GUIDELINE_PA, effective_interference_m
from tbm_rig_ros.model.fits.iso286 import fit as iso_fit
from tbm_rig_ros.model.fits.iso492 import bearing_fit
from tbm_rig_ros.model.fits.required import (
    paper_route_required_interference_um,
    required_interference_um,
)
from tbm_rig_ros.model.stiffness import StiffnessQuantity as Q
from tbm_rig_ros.model.stiffness import (
    paper_percentage_change,
    stiffness_vs_interference,
    stiffness_vs_load,
    true_percentage_change,
)
from tbm_rig_ros.model.thermal_curves import (
    temperature_rise_vs_time,
    temperatures_vs_load,
    thermal_displacement_vs_load,
)
from tbm_rig_ros.paper.fig7_curve import paper_fig7_empirical_fit
from tbm_rig_ros.paper.plots import Curve, Figure
from tbm_rig_ros.paper.profile_fit import CALIBRATION_KEY
from tbm_rig_ros.paper.published import (
    PAPER_FIG5_6,
    PAPER_FIG5_6_PERCENTAGES,
    PAPER_FIG7_LOAD_N,
    PAPER_FIG7_N_PER_M,
    PAPER_H7_P6_INTERFERENCE_UM,
    PAPER_REQUIRED_INTERFERENCE_UM,
    PAPER_TABLE_1_HALF_CONE_ANGLE_DEG,
    PAPER_THERMAL,
)

FIG7_UM = np.arange(5.0, 20.01, 1.25)
LOADS_N = np.arange(2000.0, 8000.1, 1000.0)
REQUIRED_LOAD_N, REQUIRED_TEMPERATURE_DIFFERENCE_K = 5000.0, 30.0
"""The case of the paper's required interference (its Eqs (2)-(6); reconstructed in docs/physics.md §1)."""


FITTED, CHOSEN, PREDICTED = "fitted", "chosen-to-match", "predicted"
ROLES = (FITTED, CHOSEN, PREDICTED)
_LEGACY_ROLES = {"fitted on": FITTED}   # the first round's spelling, still accepted
def _plausible_high(cls: type, name: str) -> float:
    prov = provenance_of(cls, name)
    if prov is None or prov.plausible is None:
        raise ValueError(f"{cls.__name__}.{name} has no plausible range")
    return prov.plausible[1]


FIG15_16_INTERFERENCE_UM = (30.0, 0.0)
"""Sec. 4 / Figs 15, 16: with the interference fit (the rig's 30 µm, the paper's optimum) and without."""
_OMEGA_20_RPM = 2.0 * math.pi * 20.0 / 60.0
_SKF_DRAG_MAX_N_M = _plausible_high(HeatParameters, "load_independent_torque_n_m")


@dataclass(frozen=True)
class ModelRow:
    section: str
    quantity: str
    unit: str
    physical: float | None
    paper_profile: float | None
    paper: float | None
    role: str = PREDICTED     # of the paper-profile value: one of ROLES
    note: str = ""            # why standard physics cannot give the paper's value, or a remark
    operating_point: str = ""
    physical_role: str | None = None   # of the physical value; None: PREDICTED if role is FITTED, else role

    def __post_init__(self) -> None:
        object.__setattr__(self, "role", _LEGACY_ROLES.get(self.role, self.role))
        if self.physical_role is None:
            object.__setattr__(self, "physical_role", PREDICTED if self.role == FITTED else self.role)
        for name in ("role", "physical_role"):
            if getattr(self, name) not in ROLES:
                raise ValueError(f"ModelRow.{name} must be one of {ROLES}, got {getattr(self, name)!r}")

    @property
    def figure(self) -> str:
        """The paper's figure, table or section the row reproduces (the ``section`` column)."""
        return self.section

    def difference_pct(self, value: float | None) -> float | None:
        if value is None or self.paper is None or self.paper == 0:
            return None
        return 100.0 * (value - self.paper) / abs(self.paper)

    def as_json(self) -> dict[str, object]:
        """The row as the JSON object of ``tbm-rig model --json``."""
        return {"figure": self.figure, "quantity": self.quantity, "unit": self.unit,
                "operating_point": self.operating_point, "physical": self.physical,
                "paper_profile": self.paper_profile, "paper": self.paper, "role": self.role,
                "physical_role": self.physical_role, "diff_physical_pct": self.difference_pct(self.physical),
                "diff_paper_profile_pct": self.difference_pct(self.paper_profile), "note": self.note}


@dataclass(frozen=True)
class ModelReport:
    rows: tuple[ModelRow, ...]
    figures: tuple[Figure, ...]


def build_report() -> ModelReport:
    physical, paper = profile_parameters(Profile.PHYSICAL), profile_parameters(Profile.PAPER)
    rows = (_section_2_1() + _fig5_6_rows(physical, paper) + _fig7_rows(physical, paper)
            + _thermal_rows(physical, paper) + _fig15_16_rows(physical, paper))
    figures = (_fig5_6_figures(physical, paper) + (_fig7_figure(physical, paper),)
               + _thermal_figures(physical, paper))
    return ModelReport(tuple(rows), tuple(figures))


def _section_2_1() -> list[ModelRow]:
    g = BEARING_32006X
    d_mm, b_mm = g.bore_m * 1e3, g.cone_width_m * 1e3
    case = dict(bore_mm=d_mm, width_mm=b_mm, radial_load_n=REQUIRED_LOAD_N,
                temperature_difference_k=REQUIRED_TEMPERATURE_DIFFERENCE_K)
    catalogue, route = required_interference_um(**case), paper_route_required_interference_um(**case)
    h7p6 = iso_fit(d_mm, "H7", "p6")
    real = bearing_fit(d_mm, "p6")
    low, high = PAPER_H7_P6_INTERFERENCE_UM
    s = "2.1"
    return [
        ModelRow(s, f"required interference, {REQUIRED_LOAD_N:.0f} N, ΔT {REQUIRED_TEMPERATURE_DIFFERENCE_K:.0f} K",
                 "µm", catalogue.total_um, route.total_um, PAPER_REQUIRED_INTERFERENCE_UM, CHOSEN,
                 note=f"physics (catalogue, Fr in N) cannot give {PAPER_REQUIRED_INTERFERENCE_UM:.0f} µm: the "
                      "paper's value needs the kgf coefficient 0.25 applied to newtons; the paper-profile column "
                      "is that route, reconstructed by looking at the paper's value (chosen-to-match)",
                 operating_point=f"{REQUIRED_LOAD_N:.0f} N, ΔT {REQUIRED_TEMPERATURE_DIFFERENCE_K:.0f} K",
                 physical_role=PREDICTED),
        ModelRow(s, "30 H7/p6 minimum interference", "µm", h7p6.min_interference_um, h7p6.min_interference_um, low,
                 operating_point=f"{d_mm:.0f} mm, ISO 286"),
        ModelRow(s, "30 H7/p6 maximum interference", "µm", h7p6.max_interference_um, h7p6.max_interference_um, high,
                 operating_point=f"{d_mm:.0f} mm, ISO 286"),
        ModelRow(s, "30 mm bore (ISO 492 Normal) on p6, minimum", "µm", real.min_interference_um,
                 None, None, note="a real bore is 0/−12 µm, not H7 as the paper assumes",
                 operating_point=f"{d_mm:.0f} mm, ISO 492 / ISO 286"),
        ModelRow(s, "30 mm bore (ISO 492 Normal) on p6, maximum", "µm", real.max_interference_um, None, None,
                 operating_point=f"{d_mm:.0f} mm, ISO 492 / ISO 286"),
    ] + [_hoop_row(um) for um in (25.0, 30.0, 35.0)] + [
        ModelRow("Tab. 1", f"roller half-angle from Dw, dw, L (table β = {PAPER_TABLE_1_HALF_CONE_ANGLE_DEG:g}°)",
                 "°", math.degrees(g.roller_half_angle_rad), None, PAPER_TABLE_1_HALF_CONE_ANGLE_DEG,
                 note="Table 1's β disagrees with its own roller dimensions; the model uses "
                      f"β = {math.degrees(g.half_cone_angle_rad):g}° (αo = 16° agrees with the catalogue's e = 0.43)"),
    ]


def _hoop_row(interference_um: float) -> ModelRow:
    g, steel = BEARING_32006X, BEARING_STEEL
    fit = lame_fit(effective_interference_m(interference_um * 1e-6, g.bore_m, ShaftFinish.GROUND), g, steel, steel)
    warning = (f"WARNING: above the {HOOP_STRESS_GUIDELINE_PA / 1e6:.0f} MPa catalogue guideline"
               if fit.exceeds_guideline else "")
    return ModelRow("2.1", f"cone bore hoop stress at {interference_um:.0f} µm (Lamé, solid shaft)", "MPa",
                    fit.hoop_stress_pa / 1e6, fit.hoop_stress_pa / 1e6, None, note=warning,
                    operating_point=f"{interference_um:.0f} µm, ground shaft, cold")


_FIG5_6 = ((Q.INNER, "Fig. 5"), (Q.OUTER, "Fig. 5"), (Q.OUTER_RADIAL, "Fig. 6"), (Q.OUTER_AXIAL, "Fig. 6"))
_SHORT = {Q.INNER: "inner contact", Q.OUTER: "outer contact", Q.OUTER_RADIAL: "outer radial part",
          Q.OUTER_AXIAL: "outer axial part"}


def _fig5_6_rows(physical, paper) -> list[ModelRow]:
    phys, prof = stiffness_vs_load(physical), stiffness_vs_load(paper)
    rows = []
    for q, fig in _FIG5_6:
        for load in (2000.0, 8000.0):
            published = PAPER_FIG5_6[(q, load)].value_n_per_m
            role = FITTED if (q, load) == CALIBRATION_KEY else PREDICTED
            rows.append(ModelRow(fig, f"{_SHORT[q]} stiffness, {load:.0f} N", "N/m", phys.at(q, load), prof.at(q, load),
                                 published, role, _STIFFNESS_NOTE if role == FITTED else ""))
        low, high = (prof.at(q, 2000.0), prof.at(q, 8000.0))
        rows.append(ModelRow(fig, f"{_SHORT[q]}, rise 2000→8000 N, paper's way Δk/k8000", "%",
                             paper_percentage_change(phys.at(q, 2000.0), phys.at(q, 8000.0)),
                             paper_percentage_change(low, high), PAPER_FIG5_6_PERCENTAGES[q]))
        rows.append(ModelRow(fig, f"{_SHORT[q]}, rise 2000→8000 N, usual Δk/k2000", "%",
                             true_percentage_change(phys.at(q, 2000.0), phys.at(q, 8000.0)),
                             true_percentage_change(low, high), None))
    return rows


_STIFFNESS_NOTE = ("physics (Palmgren, most loaded roller, F/2 per bearing) gives 3.8× less; "
                   "STIFFNESS_FACTOR_PAPER is fitted on this value")


def _fig7_rows(physical, paper) -> list[ModelRow]:
    ends_um = sorted(PAPER_FIG7_N_PER_M)
    phys = stiffness_vs_interference(physical, PAPER_FIG7_LOAD_N, ends_um)
    prof = stiffness_vs_interference(paper, PAPER_FIG7_LOAD_N, ends_um)
    rows = []
    for i, um in enumerate(ends_um):
        rows.append(ModelRow("Fig. 7", f"bearing radial stiffness, {PAPER_FIG7_LOAD_N:.0f} N, {um:.0f} µm", "N/m",
                             float(phys.radial_stiffness_n_per_m[i]), float(prof.radial_stiffness_n_per_m[i]),
                             PAPER_FIG7_N_PER_M[um]))
    ratio = lambda c: float(c.radial_stiffness_n_per_m[-1] / c.radial_stiffness_n_per_m[0])  # noqa: E731
    paper_ratio = PAPER_FIG7_N_PER_M[ends_um[-1]] / PAPER_FIG7_N_PER_M[ends_um[0]]
    rows.append(ModelRow("Fig. 7", f"stiffness ratio {ends_um[-1]:.0f} µm / {ends_um[0]:.0f} µm", "×", ratio(phys),
                         ratio(prof), paper_ratio,
                         note=f"physics cannot give ×{paper_ratio:.1f}: the 5-DOF pair from the "
                              f"{physical.fit.adjusted_clearance_m * 1e6:.1f} µm adjusted clearance (press fit "
                              "closes it into preload) rises far less; the paper's curve follows k ∝ I^(10/9), the "
                              "force-law exponent (empirical fit in the figure); textbook Palmgren in both profiles"))
    return rows


def _thermal_rows(physical, paper) -> list[ModelRow]:
    p = PAPER_THERMAL
    t_phys, t_prof = temperatures_vs_load(physical, LOADS_N), temperatures_vs_load(paper, LOADS_N)
    d_phys, d_prof = thermal_displacement_vs_load(physical, LOADS_N), thermal_displacement_vs_load(paper, LOADS_N)
    time_phys = temperature_rise_vs_time(physical, 5000.0)
    time_prof = temperature_rise_vs_time(paper, 5000.0)
    first, last = 0, len(LOADS_N) - 1
    op = f"{p.speed_rpm:.0f} rpm, {t_prof.interference_um:.0f} µm"
    at = lambda load: f"{load:.0f} N, {op}"  # noqa: E731
    span = f"{LOADS_N[first]:.0f}→{LOADS_N[last]:.0f} N, {p.speed_rpm:.0f} rpm"
    fig9, fig10, fig11 = (("Fig. 9",), ("Fig. 10",), ("Fig. 11",))
    heat_note = ("physical heat paths give a lower level (same rise); HEAT_SCALE_PAPER and "
                 f"LOAD_INDEPENDENT_TORQUE_PAPER_N_M are fitted on the two roller values; that torque, "
                 f"{LOAD_INDEPENDENT_TORQUE_PAPER_N_M:.1f} N·m ({LOAD_INDEPENDENT_TORQUE_PAPER_N_M * _OMEGA_20_RPM:.0f} W "
                 f"at 20 rpm), is more than ten times any SKF-based estimate of a load-independent drag (< "
                 f"{_SKF_DRAG_MAX_N_M:g} N·m, the physical profile's plausible range): a stand-in for heat the paper's "
                 "model has and ours does not")
    rise_role = _role(Profile.PHYSICAL, fig10)
    return [
        ModelRow("Fig. 9", "rollers: 95 % of the rise, 5000 N", "min", time_phys.time_to_steady_s / 60,
                 time_prof.time_to_steady_s / 60, None, _role(Profile.PAPER, fig9),
                 note=f"paper: rises until {p.steady_window_s[0] / 60:.0f} min, steady by "
                      f"{p.steady_window_s[1] / 60:.0f} min; {_window_verdict(time_prof, p)}",
                 operating_point=f"5000 N, {p.speed_rpm:.0f} rpm, from cold", physical_role=_role(Profile.PHYSICAL, fig9)),
        ModelRow("Fig. 10", "roller temperature, 2000 N", "°C", float(t_phys.roller_c[first]),
                 float(t_prof.roller_c[first]), p.roller_low_load_c, FITTED, heat_note,
                 at(LOADS_N[first]), rise_role),
        ModelRow("Fig. 10", "roller temperature, 8000 N", "°C", float(t_phys.roller_c[last]),
                 float(t_prof.roller_c[last]), p.roller_high_load_c, FITTED, operating_point=at(LOADS_N[last]),
                 physical_role=rise_role),
        ModelRow("Fig. 10", "roller rise 2000→8000 N", "K", float(t_phys.roller_c[last] - t_phys.roller_c[first]),
                 float(t_prof.roller_c[last] - t_prof.roller_c[first]), p.roller_rise_k, FITTED,
                 f"the physical rise is {rise_role} (no factor); the profile's follows from its two fitted values",
                 span, rise_role),
        ModelRow("Fig. 11", "shaft displacement increase 2000→8000 N", "µm",
                 float(d_phys.shaft_um[last] - d_phys.shaft_um[first]),
                 float(d_prof.shaft_um[last] - d_prof.shaft_um[first]), p.shaft_displacement_increase_um,
                 FITTED, "physics: radial growth at the 30 mm fit; the paper's values look like FE total "
                         "displacements (SHAFT_LEVER_PAPER_M fitted here)", span, _role(Profile.PHYSICAL, fig11)),
        ModelRow("Fig. 11", "cone displacement increase 2000→8000 N", "µm",
                 float(d_phys.cone_um[last] - d_phys.cone_um[first]),
                 float(d_prof.cone_um[last] - d_prof.cone_um[first]), p.cone_displacement_increase_um,
                 FITTED, operating_point=span, physical_role=_role(Profile.PHYSICAL, fig11)),
        ModelRow("Fig. 11", "fit change, 2000 N", "µm", float(d_phys.fit_change_um[first]),
                 float(d_prof.fit_change_um[first]), p.fit_change_low_load_um, _role(Profile.PAPER, fig11),
                 "physics: the shaft is heated through the cone, so it stays cooler and the fit loosens; "
                 "paper profile: its rise follows from the two fitted levers and its level from the 22 °C "
                 "reference (see --provenance)", f"{LOADS_N[first]:.0f} N, {p.speed_rpm:.0f} rpm",
                 _role(Profile.PHYSICAL, fig11)),
        ModelRow("Fig. 11", "fit change, 8000 N", "µm", float(d_phys.fit_change_um[last]),
                 float(d_prof.fit_change_um[last]), p.fit_change_high_load_um, _role(Profile.PAPER, fig11),
                 operating_point=f"{LOADS_N[last]:.0f} N, {p.speed_rpm:.0f} rpm",
                 physical_role=_role(Profile.PHYSICAL, fig11)),
    ]


_FIG15_16 = ("Fig. 15", "Fig. 16", "Sec. 4")


def _steady_c(params, load_n: float, interference_um: float) -> tuple[float, float]:
    """(bearing cup, probe) steady temperatures; the probe is what the rig's thermo node reads
    (BearingState.body_temperature_c). Ambient: the profile's reference, as in Figs 9-11."""
    op = OperatingPoint(radial_load_n=float(load_n), speed_rpm=PAPER_THERMAL.speed_rpm,
                        interference_um=interference_um, ambient_temperature_c=params.fit.reference_temperature_c)
    snap = predict_steady(op, params, vibration_duration_s=0.0).snapshot
    return snap.cup_temperature_c, snap.body_temperature_c


def _fig15_16_rows(physical, paper) -> list[ModelRow]:
    """Steady probe temperature with and without the fit per load, and the paper's Fig. 16 statistic:
    the largest (simulated bearing − measured probe), the probe on the rig with its fit."""
    p, (with_um, without_um) = PAPER_THERMAL, FIG15_16_INTERFERENCE_UM
    steady = {(name, load, um): _steady_c(params, load, um) for name, params in (("phys", physical), ("prof", paper))
              for load in LOADS_N for um in FIG15_16_INTERFERENCE_UM}
    role, phys_role = _role(Profile.PAPER, _FIG15_16), _role(Profile.PHYSICAL, _FIG15_16)
    rows = []
    for um, label in ((with_um, "with"), (without_um, "without")):
        for load in LOADS_N:
            rows.append(ModelRow("Fig. 16", f"steady probe temperature, {label} fit ({um:.0f} µm), {load:.0f} N", "°C",
                                 steady[("phys", load, um)][1], steady[("prof", load, um)][1], None, role,
                                 operating_point=f"{load:.0f} N, {p.speed_rpm:.0f} rpm, {um:.0f} µm",
                                 physical_role=phys_role))

    def worst(name: str, bearing_um: float) -> float:
        diffs = [steady[(name, load, bearing_um)][0] - steady[(name, load, with_um)][1] for load in LOADS_N]
        return max(diffs, key=abs)

    def fit_effect(name: str) -> float:
        return max(steady[(name, load, with_um)][0] - steady[(name, load, without_um)][0] for load in LOADS_N)

    span = f"{LOADS_N[0]:.0f}–{LOADS_N[-1]:.0f} N, {p.speed_rpm:.0f} rpm, probe at {with_um:.0f} µm"
    with_, without = p.max_probe_difference_c, p.max_probe_difference_without_fit_c
    return rows + [
        ModelRow("Fig. 16", "max (bearing cup − probe), bearing with fit", "K", worst("phys", with_um),
                 worst("prof", with_um), p.max_probe_difference_c, role,
                 "signed difference of the largest magnitude over the loads; the paper's is simulated "
                 "bearing − tool-body probe, given as a magnitude", span, phys_role),
        ModelRow("Fig. 16", "max (bearing cup − probe), bearing without fit", "K", worst("phys", without_um),
                 worst("prof", without_um), p.max_probe_difference_without_fit_c, role,
                 f"the bearing simulated at {without_um:.0f} µm, the probe on the rig at {with_um:.0f} µm. The "
                 f"paper's {without:g} is a magnitude: since its fit raises the temperature and its probe reads "
                 f"below the with-fit bearing (by at most {with_:g} °C), its without-fit bearing can only be "
                 f"{without:g} °C off by lying BELOW the probe", span, phys_role),
        ModelRow("Fig. 16", "bearing (cup) with − without fit, largest over the loads", "K", fit_effect("phys"),
                 fit_effect("prof"), None, role,
                 f"the paper gives no such number; its {with_:g} and {without:g} °C (see the row above) imply at "
                 f"least {without:g} K at some load, not {without:g} − {with_:g} = {without - with_:.2f} K",
                 f"{LOADS_N[0]:.0f}–{LOADS_N[-1]:.0f} N, "
                 f"{p.speed_rpm:.0f} rpm, {with_um:.0f} vs {without_um:.0f} µm", phys_role),
    ]


_REFERENCE = re.compile(r"\b(Figs?|Sec)\.?\s*(\d+(?:\.\d+)?(?:\s*(?:,|/|and|&)\s*\d+(?:\.\d+)?)*)")


def references(text: str) -> set[str]:
    """The figures and sections a provenance text names: "Figs 15, 16 / Sec. 3.2" ->
    {"Fig. 15", "Fig. 16", "Sec. 3.2"}."""
    found = set()
    for kind, numbers in _REFERENCE.findall(text):
        prefix = "Fig." if kind.startswith("Fig") else "Sec."
        found |= {f"{prefix} {n}" for n in re.split(r"\s*(?:,|/|and|&)\s*", numbers)}
    return found


def chosen_references(profile: Profile) -> set[str]:
    """Every figure or section some chosen-to-match parameter of ``profile`` was chosen on."""
    return set().union(*(references(s.source) for s in profile_parameter_sources(profile)
                         if s.kind is Kind.CHOSEN_TO_MATCH))


def _role(profile: Profile, refs: tuple[str, ...]) -> str:
    """CHOSEN if a parameter of ``profile`` was chosen by looking at one of ``refs``, else PREDICTED."""
    return CHOSEN if chosen_references(profile) & set(refs) else PREDICTED


def _window_verdict(curve, paper) -> str:
    low, high = paper.steady_window_s
    inside = low <= curve.time_to_steady_s <= high
    return f"the paper profile is {'inside' if inside else 'OUTSIDE'} that window (not fitted)"


def _fig5_6_figures(physical, paper) -> tuple[Figure, Figure]:
    phys, prof = stiffness_vs_load(physical), stiffness_vs_load(paper)
    figures = []
    for name, title, quantities in (("fig5_contact_stiffness", "Fig. 5: contact stiffness vs load", (Q.INNER, Q.OUTER)),
                                    ("fig6_outer_components", "Fig. 6: outer contact components",
                                     (Q.OUTER_RADIAL, Q.OUTER_AXIAL))):
        curves = tuple(Curve(f"{label} {q.value}", c.loads_n, c.of(q), style)
                       for q in quantities for label, c, style in (("physical", phys, "--"), ("paper profile", prof, "-")))
        points = tuple(Curve(f"paper {q.value}", np.array([2000.0, 8000.0]),
                             np.array([PAPER_FIG5_6[(q, f)].value_n_per_m for f in (2000.0, 8000.0)]))
                       for q in quantities)
        figures.append(Figure(name, title, "cutter load (N)", "stiffness (N/m)", curves, points, log_y=True))
    return tuple(figures)


def _fig7_figure(physical, paper) -> Figure:
    phys = stiffness_vs_interference(physical, PAPER_FIG7_LOAD_N, FIG7_UM)
    prof = stiffness_vs_interference(paper, PAPER_FIG7_LOAD_N, FIG7_UM)
    curves = (Curve("physical", FIG7_UM, phys.radial_stiffness_n_per_m, "--"),
              Curve("paper profile", FIG7_UM, prof.radial_stiffness_n_per_m, "-"),
              Curve("paper's curve, empirical fit k = c·I^(10/9) (not physics)", FIG7_UM,
                    np.asarray(paper_fig7_empirical_fit(FIG7_UM)), ":"))
    ends_um = sorted(PAPER_FIG7_N_PER_M)
    points = (Curve("paper", np.array(ends_um), np.array([PAPER_FIG7_N_PER_M[k] for k in ends_um])),)
    return Figure("fig7_stiffness_vs_interference", f"Fig. 7: radial stiffness vs interference, {PAPER_FIG7_LOAD_N:.0f} N",
                  "interference (µm)", "stiffness (N/m)", curves, points, log_y=True)


def _thermal_figures(physical, paper) -> tuple[Figure, ...]:
    p = PAPER_THERMAL
    rise = {(label, load): temperature_rise_vs_time(params, load)
            for label, params in (("physical", physical), ("paper profile", paper)) for load in (2000.0, 8000.0)}
    t_min = rise[("paper profile", 2000.0)].t_s / 60
    fig9 = Figure("fig9_temperature_vs_time", "Fig. 9: roller temperature from a cold start", "time (min)",
                  "temperature (°C)", tuple(Curve(f"{label}, {load:.0f} N", t_min, c.roller_c, "-" if "paper" in label else "--")
                                              for (label, load), c in rise.items()))
    t_prof, t_phys = temperatures_vs_load(paper, LOADS_N), temperatures_vs_load(physical, LOADS_N)
    nodes = ("roller_c", "cage_c", "cone_c", "cup_c", "body_c")
    fig10 = Figure("fig10_temperature_vs_load", "Fig. 10: steady temperatures, 20 rpm", "cutter load (N)",
                   "temperature (°C)",
                   tuple(Curve(f"paper profile {n[:-2]}", LOADS_N, getattr(t_prof, n)) for n in nodes)
                   + (Curve("physical roller", LOADS_N, t_phys.roller_c, "--"),),
                   (Curve("paper roller", np.array([2000.0, 8000.0]), np.array([p.roller_low_load_c, p.roller_high_load_c])),))
    d_prof, d_phys = thermal_displacement_vs_load(paper, LOADS_N), thermal_displacement_vs_load(physical, LOADS_N)
    fig11 = Figure("fig11_thermal_displacement", "Fig. 11: thermal displacement and fit change", "cutter load (N)",
                   "diametral displacement (µm)",
                   (Curve("paper profile shaft", LOADS_N, d_prof.shaft_um), Curve("paper profile cone", LOADS_N, d_prof.cone_um),
                    Curve("paper profile fit change", LOADS_N, d_prof.fit_change_um),
                    Curve("physical fit change", LOADS_N, d_phys.fit_change_um, "--")),
                   (Curve("paper fit change", np.array([2000.0, 8000.0]),
                          np.array([p.fit_change_low_load_um, p.fit_change_high_load_um])),))
    return fig9, fig10, fig11

"""The thermal paper profile against the paper (Figs 9, 10, 11, section 4), tolerances named.

Fitted values are checked too (they must stay hit); the PREDICTED ones are the temperature order,
the probe (the hub, the paper's tool body) against the bearing and the with / without interference
fit difference. The time to steady state (conductances chosen for it) and the fit change (level set
by the 22 C reference) are checked but are not predictions. Where the model disagrees with the
paper the disagreement is a strict xfail.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tbm_rig_ros.model import Node, OperatingPoint, RigModel, RigParameters, predict_steady, profile_parameters
from tbm_rig_ros.model.paper_profile import (CONE_LEVER_PAPER_M, HEAT_SCALE_PAPER,
                                             LOAD_INDEPENDENT_TORQUE_PAPER_N_M, REFERENCE_TEMPERATURE_PAPER_C,
                                             SHAFT_LEVER_PAPER_M, THERMAL_FACTORS_PAPER, ThermalFactors,
                                             paper_parameters_thermal)
from tbm_rig_ros.model.thermal_curves import (FIG10_LOADS_N, temperature_rise_vs_time, temperatures_vs_load,
                                              thermal_displacement_vs_load)
from tbm_rig_ros.model.thermal_displacement import ThermalDisplacementParameters
from tbm_rig_ros.paper.profile_fit import fit_thermal_factors, thermal_fit_base
from tbm_rig_ros.paper.published import PAPER_MAX_ERROR_PCT, PAPER_THERMAL

ROLLER_TOLERANCE_C = 1.0            # issue acceptance: roller 39.16 / 55.03 C within 1 C
FIT_CHANGE_TOLERANCE_UM = 0.3       # issue acceptance: fit change 4.45 / 8.61 um within 0.3 um
INCREASE_TOLERANCE_UM = 0.05        # shaft / cone increases are fitted: they must stay hit
FIT_EFFECT_K = {"physical": 0.510, "paper": 0.587}   # the fit's effect on max |cup - probe|, measured
#   (issue 26: the 6.5-inch disc's heat, the friction's axial load the pair's own, the refitted paper
#   profile: was 0.643 / 1.179, then 0.620 / 0.960 with the disc alone)
FIT_EFFECT_REL = 0.02               # the steady solves are deterministic: 2 % lets solver tolerances move,
#                                     while 0.02 K more or less on one max |cup - probe| (3 % of 0.64 K) fails
FACTOR_REL = 1e-9                   # stored constants == fit functions
PAPER = PAPER_THERMAL
LOW, HIGH = PAPER.low_load_n, PAPER.high_load_n


@pytest.fixture(scope="module")
def paper_params() -> RigParameters:
    return profile_parameters("paper")     # the thermal factors are fitted with the profile's stiffness


@pytest.fixture(scope="module")
def paper_temperatures(paper_params):
    return temperatures_vs_load(paper_params, FIG10_LOADS_N, PAPER.speed_rpm, PAPER.interference_um)


@pytest.fixture(scope="module")
def paper_displacements(paper_params):
    return thermal_displacement_vs_load(paper_params, FIG10_LOADS_N, PAPER.speed_rpm)


def _at(loads: np.ndarray, values: np.ndarray, load_n: float) -> float:
    return float(values[list(loads).index(load_n)])


def test_stored_factors_equal_the_fit():
    fitted = fit_thermal_factors()
    for name in ("heat_scale", "load_independent_torque_n_m", "shaft_lever_m", "cone_lever_m"):
        assert getattr(THERMAL_FACTORS_PAPER, name) == pytest.approx(getattr(fitted, name), rel=FACTOR_REL), name
    assert THERMAL_FACTORS_PAPER == ThermalFactors(HEAT_SCALE_PAPER, LOAD_INDEPENDENT_TORQUE_PAPER_N_M,
                                                   SHAFT_LEVER_PAPER_M, CONE_LEVER_PAPER_M)


def test_paper_roller_at_2000_n_is_the_published_difference():
    assert PAPER.roller_low_load_c == pytest.approx(39.16, abs=1e-12)


@pytest.mark.parametrize(("load_n", "paper_c"), [(LOW, PAPER.roller_low_load_c), (HIGH, PAPER.roller_high_load_c)])
def test_roller_temperature(paper_temperatures, load_n, paper_c):
    model = _at(paper_temperatures.loads_n, paper_temperatures.roller_c, load_n)
    assert model == pytest.approx(paper_c, abs=ROLLER_TOLERANCE_C)


@pytest.mark.parametrize(("load_n", "paper_um"), [(LOW, PAPER.fit_change_low_load_um),
                                                  (HIGH, PAPER.fit_change_high_load_um)])
@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "the fit change is 4.96 / 9.11 um, 0.5 um above the paper's 4.45 / 8.61 at both loads: its increase is "
    "fitted (levers), its level comes from the 22 C reference, which no longer lands it with the heat at the hub"))
def test_fit_change_level(paper_displacements, load_n, paper_um):
    d = paper_displacements
    assert _at(d.loads_n, d.fit_change_um, load_n) == pytest.approx(paper_um, abs=FIT_CHANGE_TOLERANCE_UM)


@pytest.mark.parametrize(("field", "paper_um"), [("shaft_um", PAPER.shaft_displacement_increase_um),
                                                 ("cone_um", PAPER.cone_displacement_increase_um)])
def test_displacement_increase_2000_to_8000_n(paper_displacements, field, paper_um):
    values = getattr(paper_displacements, field)
    increase = _at(paper_displacements.loads_n, values, HIGH) - _at(paper_displacements.loads_n, values, LOW)
    assert increase == pytest.approx(paper_um, abs=INCREASE_TOLERANCE_UM)


_SLOW = pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "the conductances were chosen (Fig. 9) with the rock heat at the rollers; it now enters at the hub, "
    "a slow node, and the physical rollers need 24.1-25.7 min from 4 kN (the paper profile's 8 kN, 24.1 min "
    "before issue 26's friction fix, is now 23.99 min: inside)"))
_STEADY_CASES = [pytest.param(profile, load, marks=_SLOW) if (profile, load) in
                 {("physical", 4000.0), ("physical", 5000.0), ("physical", 6000.0), ("physical", 7000.0),
                  ("physical", 8000.0)} else (profile, load)
                 for profile in ("physical", "paper") for load in FIG10_LOADS_N]


@pytest.mark.parametrize(("profile", "load_n"), _STEADY_CASES)
def test_steady_state_between_20_and_24_min(paper_params, profile, load_n):
    params = paper_params if profile == "paper" else RigParameters()
    low, high = PAPER.steady_window_s
    assert low <= temperature_rise_vs_time(params, load_n).time_to_steady_s <= high


def _curves(paper_temperatures, profile: str):
    return paper_temperatures if profile == "paper" else temperatures_vs_load(RigParameters())


_ROCK_AT_HUB = ("the rock heat enters at the disc ring (the hub), not at the rollers as in the paper's FE model: "
                "the cup, next to the hub, is warmer than the cone")


@pytest.mark.parametrize("profile", ["paper", pytest.param("physical", marks=pytest.mark.xfail(
    strict=True, raises=AssertionError, reason="physical: the rib sliding heat at the cone and the light "
                                               "load-independent heat put the cone above the cage at low load"))])
def test_order_roller_cage_cone(paper_temperatures, profile):
    c = _curves(paper_temperatures, profile)
    assert np.all(c.roller_c > c.cage_c)
    assert np.all(c.cage_c > c.cone_c)


@pytest.mark.parametrize("profile", ["physical", "paper"])
@pytest.mark.xfail(strict=True, raises=AssertionError, reason=_ROCK_AT_HUB)
def test_order_cone_above_cup(paper_temperatures, profile):
    c = _curves(paper_temperatures, profile)
    assert np.all(c.cone_c > c.cup_c)


@pytest.mark.parametrize("profile", ["physical", "paper"])
def test_stationary_seat_is_the_coolest_part(paper_temperatures, profile):
    c = _curves(paper_temperatures, profile)
    assert np.all(c.body_c < np.minimum.reduce([c.cup_c, c.hub_c, c.shaft_c]))
    assert np.all(c.body_c > c.ambient_c)


@pytest.mark.parametrize("profile", ["physical", "paper"])
def test_temperatures_rise_with_load(paper_temperatures, profile):
    c = paper_temperatures if profile == "paper" else temperatures_vs_load(RigParameters())
    for node in Node:
        assert np.all(np.diff(c.of(node)) > 0), node


def test_paper_fit_tightens_and_the_physical_fit_loosens(paper_displacements):
    assert np.all(paper_displacements.fit_change_um > 0) and np.all(np.diff(paper_displacements.fit_change_um) > 0)
    physical = thermal_displacement_vs_load(RigParameters())
    assert np.all(physical.fit_change_um < 0)


def test_one_heat_scale_alone_cannot_hit_both_rollers():
    # fit only a scale at 8000 N (no load-independent term): 2000 N falls far below 39.16 C
    base = paper_parameters_thermal(thermal_fit_base(), ThermalFactors(1.0, 0.0, SHAFT_LEVER_PAPER_M, CONE_LEVER_PAPER_M))
    rise = temperatures_vs_load(base, [LOW, HIGH]).roller_c - REFERENCE_TEMPERATURE_PAPER_C
    scale = (PAPER.roller_high_load_c - REFERENCE_TEMPERATURE_PAPER_C) / rise[1]
    assert REFERENCE_TEMPERATURE_PAPER_C + scale * rise[0] < PAPER.roller_low_load_c - 5 * ROLLER_TOLERANCE_C


@pytest.mark.parametrize("lever_m", [0.03, 0.1, 0.5])
def test_one_common_lever_cannot_tighten_the_fit(paper_params, lever_m):
    common = dataclasses.replace(paper_params, thermal_displacement=ThermalDisplacementParameters(lever_m, lever_m))
    assert np.all(thermal_displacement_vs_load(common).fit_change_um < 0)


def test_rig_model_reaches_the_paper_roller_and_fit_change(paper_params):
    op = OperatingPoint(radial_load_n=HIGH, speed_rpm=PAPER.speed_rpm, interference_um=PAPER.interference_um, ambient_temperature_c=REFERENCE_TEMPERATURE_PAPER_C)
    model = RigModel(dataclasses.replace(paper_params, sample_rate_hz=1000.0), REFERENCE_TEMPERATURE_PAPER_C)
    for _ in range(12):
        snapshot = model.step(op, 600.0).snapshot
    assert snapshot.roller_temperature_c == pytest.approx(PAPER.roller_high_load_c, abs=ROLLER_TOLERANCE_C)
    curve = thermal_displacement_vs_load(paper_params, [HIGH], PAPER.speed_rpm)
    assert snapshot.thermal_fit_change_um == pytest.approx(curve.fit_change_um[0], abs=0.01)   # 2 h ~ steady


def test_paper_profile_keeps_the_other_parameters():
    base = dataclasses.replace(RigParameters(), seed=7, mounting_radius_m=0.1)
    paper = paper_parameters_thermal(base)
    assert (paper.seed, paper.mounting_radius_m, paper.contact, paper.thermal) == (7, 0.1, base.contact, base.thermal)
    assert paper.heat.rock == base.heat.rock


def test_predict_steady_uses_the_paper_profile(paper_params):
    op = OperatingPoint(radial_load_n=LOW, speed_rpm=PAPER.speed_rpm, interference_um=PAPER.interference_um, ambient_temperature_c=REFERENCE_TEMPERATURE_PAPER_C)
    steady = predict_steady(op, paper_params, vibration_duration_s=0.0)
    assert steady.snapshot.roller_temperature_c == pytest.approx(PAPER.roller_low_load_c, abs=ROLLER_TOLERANCE_C)
    curve = thermal_displacement_vs_load(paper_params, [LOW], PAPER.speed_rpm)
    assert steady.snapshot.thermal_fit_change_um == pytest.approx(curve.fit_change_um[0], rel=1e-12)


# Was a strict xfail while the probe read the stationary seat (6-9 K below the cup). The probe reads
# the hub (the paper's tool body) now: cup - probe is 0.40-0.85 K (paper profile), -0.14-0.09 K (physical).
@pytest.mark.parametrize("profile", ["physical", "paper"])
def test_probe_within_the_papers_max_difference(paper_temperatures, profile):
    c = _curves(paper_temperatures, profile)
    assert np.max(np.abs(c.cup_c - c.probe_c)) <= PAPER.max_probe_difference_c


@pytest.mark.parametrize("profile", ["paper", pytest.param("physical", marks=pytest.mark.xfail(
    strict=True, raises=AssertionError, reason="physical: the rock heat enters at the hub, so above ~5 kN the "
                                               "probe (hub) reads above the cup; the paper's probe reads lower"))])
def test_probe_reads_below_the_bearing(paper_temperatures, profile):
    c = _curves(paper_temperatures, profile)
    assert np.all(c.cup_c > c.probe_c)


def test_the_probe_is_the_hub():
    assert RigParameters().thermal.probe_node is Node.HUB
    c = temperatures_vs_load(RigParameters(), [5000.0])
    assert c.probe_c[0] == c.hub_c[0]


@pytest.mark.parametrize("profile", ["physical", "paper"])
def test_the_fit_heats_the_bearing(paper_temperatures, profile):
    # predicted: the friction follows the roller loads and the 30 um fit preloads the pair
    params = paper_parameters_thermal(thermal_fit_base()) if profile == "paper" else RigParameters()
    with_fit = _curves(paper_temperatures, profile)
    without = temperatures_vs_load(params, FIG10_LOADS_N, PAPER.speed_rpm, 0.0)
    assert np.all(with_fit.heat_w > without.heat_w)
    for node in (Node.ROLLERS, Node.CUP, Node.HUB):
        assert np.all(with_fit.of(node) > without.of(node)), node


def _fit_effect_k(paper_temperatures, profile: str) -> float:
    """Max |bearing (cup) - probe| without the fit less with it, the probe being the rig as built
    (with the fit): the paper's 2.77 - 1.94 = 0.83 K (Sec. 4 / Fig. 16)."""
    params = paper_parameters_thermal(thermal_fit_base()) if profile == "paper" else RigParameters()
    with_fit = _curves(paper_temperatures, profile)
    without = temperatures_vs_load(params, FIG10_LOADS_N, PAPER.speed_rpm, 0.0)
    return float(np.max(np.abs(without.cup_c - with_fit.probe_c)) - np.max(np.abs(with_fit.cup_c - with_fit.probe_c)))


@pytest.mark.parametrize("profile", ["physical", "paper"])
def test_the_fit_brings_the_bearing_closer_to_the_probe(paper_temperatures, profile):
    # predicted, as the paper says (the effect > 0); its size is what the model gives today
    assert _fit_effect_k(paper_temperatures, profile) == pytest.approx(FIT_EFFECT_K[profile], rel=FIT_EFFECT_REL)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "the fit's effect on max |cup - probe| is 0.51 K (physical) / 0.59 K (paper profile), 39 % / 29 % below "
    "the paper's 0.83 K: outside the paper's own 7.08 % max error"))
@pytest.mark.parametrize("profile", ["physical", "paper"])
def test_the_fit_brings_the_bearing_closer_to_the_probe_by_the_papers_margin(paper_temperatures, profile):
    paper = PAPER.max_probe_difference_without_fit_c - PAPER.max_probe_difference_c
    assert _fit_effect_k(paper_temperatures, profile) == pytest.approx(paper, rel=PAPER_MAX_ERROR_PCT / 100)

"""Validation of the stiffness model against the paper's Figs 5, 6, 7 (section 3.1) and docs/physics.md §3.

Only ONE paper value (CALIBRATION_KEY) is used to fit the paper profile; the other seven are
predictions. Where physics disagrees with the paper (Fig. 7) it is asserted or kept as a strict xfail.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from tbm_rig_ros.model import RigParameters
from tbm_rig_ros.model.paper_profile import STIFFNESS_FACTOR_PAPER, paper_parameters_stiffness
from tbm_rig_ros.model.press_fit import FitParameters
from tbm_rig_ros.model.stiffness import (StiffnessQuantity, paper_percentage_change, stiffness_vs_interference,
                                         stiffness_vs_load, true_percentage_change)
from tbm_rig_ros.paper.fig7_curve import (PAPER_FIG7_COEFFICIENT_N_PER_M, fit_paper_fig7_coefficient,
                                          paper_fig7_empirical_fit)
from tbm_rig_ros.paper.profile_fit import CALIBRATION_KEY, fit_stiffness_factor
from tbm_rig_ros.paper.published import PAPER_FIG5_6, PAPER_FIG5_6_PERCENTAGES
from tbm_rig_ros.paper.published import PAPER_FIG7_N_PER_M as PAPER_FIG7

PAPER_VALUE_TOLERANCE = 0.005          # issue acceptance: all eight Fig 5/6 values within 0.5 %
FACTOR_CONSISTENCY_REL = 1e-9          # stored constant vs the fit function
PAPER_PERCENT_ABS = 0.005              # the paper prints percentages with two decimals
PHYSICS_MD_TRUE_RISE_PERCENT = 14.9    # docs/physics.md §3: "the true rise is 14.9 %"
TRUE_RISE_ABS = 0.05
FIG7_EMPIRICAL_TOLERANCE = 0.002       # the one-coefficient fit reproduces both end values within 0.2 %
FIG7_EXPONENT_ABS = 0.005              # the paper's end values follow I^(10/9) within rounding
PAPER_FIG7_RATIO = PAPER_FIG7[20.0] / PAPER_FIG7[5.0]   # x4.68
ADJUSTED_CLEARANCES_UM = tuple(float(c) for c in range(0, 41, 1))

PREDICTED = [key for key in PAPER_FIG5_6 if key != CALIBRATION_KEY]
QUANTITIES = list(PAPER_FIG5_6_PERCENTAGES)


def _id(key) -> str:
    return f"{key[0].name}-{key[1]:.0f}N"


@pytest.fixture(scope="module")
def paper_curves():
    return stiffness_vs_load(paper_parameters_stiffness(RigParameters()))


@pytest.fixture(scope="module")
def physical_curves():
    return stiffness_vs_load(RigParameters())


def _paper(quantity: StiffnessQuantity, load_n: float) -> float:
    return PAPER_FIG5_6[(quantity, load_n)].value_n_per_m


def test_the_fit_uses_the_inner_contact_at_2000_n():
    assert CALIBRATION_KEY == (StiffnessQuantity.INNER, 2000.0)
    assert PAPER_FIG5_6[CALIBRATION_KEY].value_n_per_m == 1.372e9
    assert len(PAPER_FIG5_6) == 8 and len(PREDICTED) == 7


def test_the_fit_reads_no_other_paper_value():
    scrambled = {key: dataclasses.replace(v, value_n_per_m=7.0 * v.value_n_per_m) if key != CALIBRATION_KEY else v
                 for key, v in PAPER_FIG5_6.items()}
    assert fit_stiffness_factor(scrambled) == fit_stiffness_factor()
    moved = {CALIBRATION_KEY: dataclasses.replace(PAPER_FIG5_6[CALIBRATION_KEY], value_n_per_m=2.0 * 1.372e9)}
    assert fit_stiffness_factor(moved) == pytest.approx(2.0 * fit_stiffness_factor(), rel=1e-12)


def test_stored_factor_equals_the_fit():
    assert STIFFNESS_FACTOR_PAPER == pytest.approx(fit_stiffness_factor(), rel=FACTOR_CONSISTENCY_REL)


def test_paper_profile_hits_the_calibration_value(paper_curves):
    assert paper_curves.at(*CALIBRATION_KEY) == pytest.approx(_paper(*CALIBRATION_KEY), rel=1e-9)


@pytest.mark.parametrize("key", PREDICTED, ids=_id)
def test_paper_profile_predicts_fig5_6(paper_curves, key):
    assert paper_curves.at(*key) == pytest.approx(PAPER_FIG5_6[key].value_n_per_m, rel=PAPER_VALUE_TOLERANCE)


@pytest.mark.parametrize("key", list(PAPER_FIG5_6), ids=_id)
def test_physical_profile_is_one_factor_below_the_paper(physical_curves, key):
    ratio = PAPER_FIG5_6[key].value_n_per_m / physical_curves.at(*key)
    assert ratio == pytest.approx(STIFFNESS_FACTOR_PAPER, rel=PAPER_VALUE_TOLERANCE)


@pytest.mark.parametrize("quantity", QUANTITIES, ids=lambda q: q.name)
def test_paper_percentages_come_from_its_own_numbers_the_paper_s_way(quantity):
    low, high = _paper(quantity, 2000.0), _paper(quantity, 8000.0)
    assert paper_percentage_change(low, high) == pytest.approx(PAPER_FIG5_6_PERCENTAGES[quantity],
                                                               abs=PAPER_PERCENT_ABS)
    assert true_percentage_change(low, high) == pytest.approx(PHYSICS_MD_TRUE_RISE_PERCENT, abs=0.1)


@pytest.mark.parametrize("quantity", QUANTITIES, ids=lambda q: q.name)
def test_model_percentages(paper_curves, quantity):
    # the F^0.1 law gives the same rise for every quantity: 1 - 4^-0.1 the paper's way, 4^0.1 - 1 truly
    low, high = paper_curves.at(quantity, 2000.0), paper_curves.at(quantity, 8000.0)
    assert paper_percentage_change(low, high) == pytest.approx(100.0 * (1.0 - 4.0 ** -0.1), rel=1e-9)
    assert round(paper_percentage_change(low, high), 2) == 12.94
    assert true_percentage_change(low, high) == pytest.approx(PHYSICS_MD_TRUE_RISE_PERCENT, abs=TRUE_RISE_ABS)


def test_only_the_inner_pair_of_the_paper_follows_f_to_the_0_1_within_rounding():
    # inner: 12.94 % = the F^0.1 value; outer 13.03 %: the paper's 1.581e9 is 0.1 % above 4^0.1 * 1.375e9
    inner = math.log(_paper(StiffnessQuantity.INNER, 8000.0) / _paper(StiffnessQuantity.INNER, 2000.0)) / math.log(4.0)
    outer = math.log(_paper(StiffnessQuantity.OUTER, 8000.0) / _paper(StiffnessQuantity.OUTER, 2000.0)) / math.log(4.0)
    assert inner == pytest.approx(0.1, abs=5e-5)
    assert outer == pytest.approx(0.1, abs=1e-3) and outer != pytest.approx(0.1, abs=5e-4)


def test_stored_fig7_coefficient_equals_its_fit():
    assert PAPER_FIG7_COEFFICIENT_N_PER_M == pytest.approx(fit_paper_fig7_coefficient(), rel=FACTOR_CONSISTENCY_REL)


@pytest.mark.parametrize("interference_um", sorted(PAPER_FIG7))
def test_fig7_empirical_fit_reproduces_the_paper_end_values(interference_um):
    assert paper_fig7_empirical_fit(interference_um) == pytest.approx(PAPER_FIG7[interference_um],
                                                                      rel=FIG7_EMPIRICAL_TOLERANCE)


def test_the_paper_fig7_follows_the_force_law_exponent():
    exponent = math.log(PAPER_FIG7_RATIO) / math.log(20.0 / 5.0)
    assert exponent == pytest.approx(10 / 9, abs=FIG7_EXPONENT_ABS)


@pytest.mark.parametrize("field", ["radial_stiffness_n_per_m", "mean_radial_stiffness_n_per_m"])
@pytest.mark.parametrize("profile", ["physical", "paper"])
def test_fig7_physical_curve_rises_less_than_the_paper(profile, field):
    params = RigParameters() if profile == "physical" else paper_parameters_stiffness(RigParameters())
    stiffness = getattr(stiffness_vs_interference(params, 2000.0, [5.0, 20.0]), field)
    assert 1.0 < stiffness[1] / stiffness[0] < PAPER_FIG7_RATIO


@pytest.fixture(scope="module")
def best_physical_fig7_ratio():
    """Largest k(20 um) / k(5 um) over adjusted clearances 0-40 um (physical profile)."""
    ratios = []
    for clearance_um in ADJUSTED_CLEARANCES_UM:
        params = RigParameters(fit=FitParameters(adjusted_clearance_m=clearance_um * 1e-6))
        k = stiffness_vs_interference(params, 2000.0, [5.0, 20.0]).radial_stiffness_n_per_m
        ratios.append(k[1] / k[0])
    return max(ratios)


def test_no_adjusted_clearance_gives_the_paper_fig7_rise(best_physical_fig7_ratio):
    assert best_physical_fig7_ratio < 0.6 * PAPER_FIG7_RATIO


@pytest.mark.xfail(strict=True, raises=AssertionError,
                   reason="paper Fig. 7 rises x4.68 over 5-20 um (4.32e8 -> 2.02e9 N/m; 4.68 = 4^(10/9), a "
                          "force-law exponent, not a stiffness law); the 5-DOF pair from the 9.5 um adjusted "
                          "clearance gives x2.63 (7.09e8 -> 1.86e9 N/m, textbook Palmgren in both profiles): "
                          "the 20 um end is 8 % low, the 5 um end 64 % high, and no physical clearance reaches x4.68")
def test_fig7_physical_curve_matches_the_paper():
    curve = stiffness_vs_interference(paper_parameters_stiffness(RigParameters()), 2000.0, sorted(PAPER_FIG7))
    np.testing.assert_allclose(curve.radial_stiffness_n_per_m, [PAPER_FIG7[i] for i in sorted(PAPER_FIG7)],
                               rtol=0.1)

"""Analytic oracles for the contact stiffness curves (contact.py, stiffness.py) and their input checks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tbm_rig_ros.model import BEARING_32006X, ModelInputError, RigParameters
from tbm_rig_ros.model.contact import (ContactParameters, axial_component_n_per_m, contact_constant,
                                       load_distribution, palmgren_constant,
                                       radial_component_n_per_m)
from tbm_rig_ros.model.press_fit import effective_interference_m, lame_fit
from tbm_rig_ros.model.stiffness import (FIG5_LOADS_N, StiffnessQuantity, cold_clearance_m,
                                         load_law_exponent, paper_percentage_change, stiffness_vs_interference,
                                         stiffness_vs_load, true_percentage_change)
from tbm_rig_ros.paper.fig7_curve import paper_fig7_empirical_fit

STRIBECK_LINE_CONTACT = 4.08          # Q_max = 4.08 F / (Z cos alpha), zero clearance, Z -> infinity
STRIBECK_TOLERANCE = 0.005            # discrete Z = 20 (roller on the load line) vs the continuous 4.08
EXACT = 1e-10

ALPHA_I = BEARING_32006X.cone_contact_angle_rad
ALPHA_O = BEARING_32006X.cup_contact_angle_rad


@pytest.fixture()
def physical() -> RigParameters:
    return RigParameters()


@pytest.fixture()
def curves(physical):
    return stiffness_vs_load(physical)


def test_contact_angles_are_the_paper_s():
    assert (math.degrees(ALPHA_I), math.degrees(ALPHA_O)) == pytest.approx((11.0, 16.0), rel=1e-12)


def test_fig5_loads_are_2000_to_8000_in_500_n_steps(curves):
    np.testing.assert_array_equal(curves.loads_n, np.arange(2000.0, 8000.1, 500.0))
    assert len(FIG5_LOADS_N) == 13


@pytest.mark.parametrize("factor", [1.0, 3.0])
def test_single_loaded_roller_contacts_in_series(factor):
    # one roller on the load line carries q = F; each contact carries the same radial component.
    # The stiffness factor scales only the REPORTED contact stiffnesses (issue 12): the force law,
    # the approach and the bearing's radial stiffness are textbook Palmgren whatever the factor.
    contact = ContactParameters(stiffness_factor=factor)
    load, clearance = 100.0, 100e-6
    dist = load_distribution(BEARING_32006X, load, clearance, 0.0, contact)
    assert dist.loaded_rollers == 1
    q_i, q_o = load / math.cos(ALPHA_I), load / math.cos(ALPHA_O)
    assert (dist.inner_contact_loads_n[0], dist.outer_contact_loads_n[0]) == pytest.approx((q_i, q_o), rel=EXACT)
    k = palmgren_constant(BEARING_32006X.roller_length_m)
    k_i, k_o = 10 / 9 * k ** 0.9 * q_i ** 0.1, 10 / 9 * k ** 0.9 * q_o ** 0.1
    assert dist.inner_contact_stiffness_n_per_m == pytest.approx(factor * k_i, rel=EXACT)
    assert dist.outer_contact_stiffness_n_per_m == pytest.approx(factor * k_o, rel=EXACT)
    # radial approaches add: x = c/2 + delta_i / cos(alpha_i) + delta_o / cos(alpha_o)
    approach = (q_i / k) ** 0.9 / math.cos(ALPHA_I) + (q_o / k) ** 0.9 / math.cos(ALPHA_O)
    assert dist.displacement_m == pytest.approx(0.5 * clearance + approach, rel=EXACT)
    # radial compliances add: 1 / k_r = 1 / (k_i cos^2 alpha_i) + 1 / (k_o cos^2 alpha_o)
    series = 1.0 / (1.0 / (k_i * math.cos(ALPHA_I) ** 2) + 1.0 / (k_o * math.cos(ALPHA_O) ** 2))
    assert dist.radial_stiffness_n_per_m == pytest.approx(series, rel=EXACT)


@pytest.mark.parametrize("clearance_m", [20e-6, 0.0, -10e-6])
def test_factor_multiplies_only_the_reported_contact_stiffness(clearance_m):
    one = load_distribution(BEARING_32006X, 1000.0, clearance_m, 0.0, ContactParameters(1.0))
    three = load_distribution(BEARING_32006X, 1000.0, clearance_m, 0.0, ContactParameters(3.0))
    assert three.inner_contact_stiffness_n_per_m == pytest.approx(3.0 * one.inner_contact_stiffness_n_per_m, rel=1e-12)
    assert three.outer_contact_stiffness_n_per_m == pytest.approx(3.0 * one.outer_contact_stiffness_n_per_m, rel=1e-12)
    # the force law (loads, displacement, radial stiffness, hence the preload) does not move
    np.testing.assert_array_equal(three.roller_loads_n, one.roller_loads_n)
    assert (three.displacement_m, three.radial_stiffness_n_per_m) == (one.displacement_m, one.radial_stiffness_n_per_m)
    assert contact_constant(BEARING_32006X, ContactParameters(3.0)) == contact_constant(
        BEARING_32006X, ContactParameters(1.0))


def test_zero_clearance_stiffness_is_proportional_to_the_factor(physical):
    # the premise of the closed-form fit in paper.profile_fit: the load share does not depend on K
    scaled = RigParameters(contact=ContactParameters(stiffness_factor=2.5))
    ratio = stiffness_vs_load(scaled).inner_n_per_m / stiffness_vs_load(physical).inner_n_per_m
    np.testing.assert_allclose(ratio, 2.5, rtol=1e-9)


def test_zero_clearance_load_share_matches_the_discrete_sum_and_stribeck(curves):
    z = BEARING_32006X.roller_count
    cos_psi = np.cos(2.0 * np.pi * np.arange(z) / z)
    discrete = z / float(np.sum(np.clip(cos_psi, 0.0, None) ** (19 / 9)))
    zeta = curves.max_inner_contact_load_n * z * math.cos(ALPHA_I) / (0.5 * curves.loads_n)
    np.testing.assert_allclose(zeta, discrete, rtol=1e-9)
    np.testing.assert_allclose(zeta, STRIBECK_LINE_CONTACT, rtol=STRIBECK_TOLERANCE)


@pytest.mark.parametrize("quantity", list(StiffnessQuantity))
def test_zero_clearance_stiffness_follows_f_to_the_0_1(curves, quantity):
    np.testing.assert_allclose(curves.of(quantity) / curves.loads_n ** 0.1,
                               curves.of(quantity)[0] / curves.loads_n[0] ** 0.1, rtol=1e-9)


def test_clearance_breaks_the_f_to_the_0_1_law(physical):
    with_clearance = stiffness_vs_load(physical, clearance_m=20e-6)
    assert load_law_exponent(with_clearance, StiffnessQuantity.INNER) != pytest.approx(0.1, abs=1e-3)


def test_equal_radial_components_give_the_outer_to_inner_ratio(curves):
    expected = (math.cos(ALPHA_I) / math.cos(ALPHA_O)) ** 0.1
    np.testing.assert_allclose(curves.outer_n_per_m / curves.inner_n_per_m, expected, rtol=1e-12)


@pytest.mark.parametrize(("total", "radial", "axial", "angle"), [
    ("inner_n_per_m", "inner_radial_n_per_m", "inner_axial_n_per_m", ALPHA_I),
    ("outer_n_per_m", "outer_radial_n_per_m", "outer_axial_n_per_m", ALPHA_O),
])
def test_radial_and_axial_components(curves, total, radial, axial, angle):
    k = getattr(curves, total)
    np.testing.assert_allclose(getattr(curves, radial), k * math.cos(angle) ** 2, rtol=1e-12)
    np.testing.assert_allclose(getattr(curves, axial), k * math.sin(angle) ** 2, rtol=1e-12)
    np.testing.assert_allclose(getattr(curves, radial) + getattr(curves, axial), k, rtol=1e-12)


def test_component_functions():
    assert radial_component_n_per_m(2.0, math.pi / 3) == pytest.approx(0.5, rel=1e-12)
    assert axial_component_n_per_m(2.0, math.pi / 3) == pytest.approx(1.5, rel=1e-12)


def test_curves_are_read_only(curves):
    with pytest.raises(ValueError):
        curves.inner_n_per_m[0] = 0.0


def test_percentages():
    assert paper_percentage_change(1.0, 2.0) == pytest.approx(50.0)
    assert true_percentage_change(1.0, 2.0) == pytest.approx(100.0)


def test_cold_clearance_is_adjusted_minus_raceway_growth(physical):
    g = physical.geometry
    fit = lame_fit(effective_interference_m(20e-6, g.bore_m, physical.fit.shaft_finish), g,
                   physical.material, physical.material)
    assert cold_clearance_m(physical, 20.0) == pytest.approx(physical.fit.adjusted_clearance_m
                                                             - fit.raceway_growth_m, rel=1e-12)


def test_fig7_physical_curve_rises_as_the_clearance_closes(physical):
    curve = stiffness_vs_interference(physical)
    assert np.all(np.diff(curve.clearance_m) < 0)
    assert np.all(np.diff(curve.loaded_rollers) >= 0)
    assert np.all(np.diff(curve.radial_stiffness_n_per_m) > 0)
    assert np.all(np.diff(curve.mean_radial_stiffness_n_per_m) > 0)


def test_rig_parameters_default_to_the_physical_profile():
    assert RigParameters().contact.stiffness_factor == 1.0


@pytest.mark.parametrize(("call", "field"), [
    (lambda p: stiffness_vs_load(p, [2000.0, -1.0]), "loads_n"),
    (lambda p: stiffness_vs_load(p, [0.0]), "loads_n"),
    (lambda p: stiffness_vs_load(p, [math.nan]), "loads_n"),
    (lambda p: stiffness_vs_load(p, []), "loads_n"),
    (lambda p: stiffness_vs_load(p, clearance_m=math.inf), "clearance_m"),
    (lambda p: stiffness_vs_load(p).at(StiffnessQuantity.INNER, 2100.0), "load_n"),
    (lambda p: stiffness_vs_interference(p, load_n=-5.0), "load_n"),
    (lambda p: stiffness_vs_interference(p, interference_um=[5.0, 70.0]), "interference_um"),
    (lambda p: load_distribution(p.geometry, -1.0, 0.0), "load_n"),
    (lambda p: ContactParameters(stiffness_factor=0.0), "stiffness_factor"),
    (lambda p: ContactParameters(stiffness_factor=-3.0), "stiffness_factor"),
    (lambda p: paper_percentage_change(0.0, 1.0), "k_low"),
    (lambda p: true_percentage_change(1.0, -1.0), "k_high"),
    (lambda p: paper_fig7_empirical_fit(-5.0), "interference_um"),
])
def test_bad_inputs_raise_naming_the_field(physical, call, field):
    with pytest.raises(ModelInputError, match=field):
        call(physical)

"""Analytic oracles for the press fit (values computed by hand in the comments)."""

from __future__ import annotations

from dataclasses import replace

import pytest

from tbm_rig_ros.model import BEARING_32006X, BEARING_STEEL, ModelInputError
from tbm_rig_ros.model.press_fit import (FitParameters, ShaftFinish, effective_interference_m, lame_fit,
                                   operating_clearance_m, thermal_clearance_change_m, thermal_fit_change_m)

REL = 1e-9


def test_solid_shaft_pressure_hoop_and_growth(round_geometry, round_steel):
    # d = 30 mm, Di = 40 mm, k = 0.75, k^2 = 0.5625, 1 - k^2 = 0.4375, delta = 20 um, E = 200 GPa
    # p = E delta (1 - k^2) / (2 d) = 200e9 * 20e-6 * 0.4375 / 0.06 = 29.1666... MPa
    # hoop = p (1 + k^2) / (1 - k^2) = 29.1666 * 1.5625 / 0.4375 = 104.1666... MPa
    # raceway growth = delta * k = 15 um
    fit = lame_fit(20e-6, round_geometry, round_steel, round_steel)
    assert fit.pressure_pa == pytest.approx(29.166666666666e6, rel=REL)
    assert fit.hoop_stress_pa == pytest.approx(104.166666666666e6, rel=REL)
    assert fit.raceway_growth_m == pytest.approx(15e-6, rel=REL)


def test_hollow_shaft_pressure_and_growth(round_geometry, round_steel):
    # d0 = 15 mm: shaft (900 + 225) / (900 - 225) - 0.3 = 1.366666...
    #             ring (1600 + 900) / (1600 - 900) + 0.3 = 3.871428...
    # p = delta E / (d * 5.238095...) = 20e-6 * 200e9 / (0.03 * 5.238095) = 25.454545... MPa
    # growth (docs/physics.md) = delta k (1 - (d0/d)^2) / (1 - (d0/Di)^2) = 15 * 0.75 / 0.859375 = 13.090909 um
    fit = lame_fit(20e-6, round_geometry, round_steel, round_steel, shaft_bore_m=15e-3)
    assert fit.pressure_pa == pytest.approx(25.4545454545e6, rel=REL)
    assert fit.raceway_growth_m == pytest.approx(13.0909090909e-6, rel=REL)


def test_two_materials_shigley_interference_pressure(round_geometry, round_steel):
    """A steel shaft in a softer ring, so the shaft's and the ring's Poisson terms cannot trade
    places unseen. Shigley, Mechanical Engineering Design, thick-cylinder shrink fit (radial
    interference delta, interface radius R, ring outer radius r_o, solid shaft r_i = 0):
        p = delta / (R/E_o ((r_o^2 + R^2)/(r_o^2 - R^2) + nu_o) + R/E_i (1 - nu_i))
    Shaft: E_i = 210 GPa, nu_i = 0.3 (steel, handbook). Ring: E_o = 110 GPa, nu_o = 0.34 (a bronze,
    handbook round values). R = 15 mm, r_o = 20 mm (d = 30, Di = 40 mm), 20 um diametral: delta = 10 um.
    ring (400 + 225)/(400 - 225) + 0.34 = 3.911428..., / 110 GPa = 3.555844e-11 /Pa
    shaft (1 - 0.3) / 210 GPa = 3.333333e-12 /Pa; sum * R = 5.833766e-13 m/Pa
    p = 10e-6 / 5.833766e-13 = 17.14158 MPa (the Poisson signs swapped would give 18.74 MPa)
    Raceway growth: the ring's outer surface under internal pressure (Roark, thick cylinder),
    u(r_o) = 2 p R^2 r_o / (E_o (r_o^2 - R^2)) = 2 * 17.14158e6 * 225e-6 * 20e-3 / (110e9 * 175e-6)
    = 8.01425 um radial, 16.0285 um diametral."""
    shaft = replace(round_steel, youngs_modulus_pa=210e9, poisson_ratio=0.3)
    ring = replace(round_steel, name="test bronze", youngs_modulus_pa=110e9, poisson_ratio=0.34)
    big_r, r_o, delta, e_i, nu_i, e_o, nu_o = 15e-3, 20e-3, 10e-6, 210e9, 0.3, 110e9, 0.34
    pressure = delta / (big_r / e_o * ((r_o**2 + big_r**2) / (r_o**2 - big_r**2) + nu_o) + big_r / e_i * (1 - nu_i))
    growth = 2 * 2 * pressure * big_r**2 * r_o / (e_o * (r_o**2 - big_r**2))
    assert pressure == pytest.approx(17.14158e6, rel=1e-6)                 # the hand-worked value above
    assert growth == pytest.approx(16.0285e-6, rel=1e-5)
    fit = lame_fit(20e-6, round_geometry, shaft, ring)
    assert fit.pressure_pa == pytest.approx(pressure, rel=REL)
    assert fit.raceway_growth_m == pytest.approx(growth, rel=REL)


def test_clearance_fit_has_no_pressure(round_geometry, round_steel):
    fit = lame_fit(-10e-6, round_geometry, round_steel, round_steel)
    assert (fit.pressure_pa, fit.hoop_stress_pa, fit.raceway_growth_m) == (0.0, 0.0, 0.0)


def test_32006x_clearance_loss_per_apparent_micrometre():
    # Dwm = 5.84 mm, Di = 42.5 - 5.84 cos 13.5 deg = 42.5 - 5.678641 = 36.821359 mm
    # k = 30 / 36.821359 = 0.814745; ground shaft keeps 30 / 32 = 0.9375 -> 0.763824 um per um
    effective = effective_interference_m(1e-6, BEARING_32006X.bore_m, ShaftFinish.GROUND)
    fit = lame_fit(effective, BEARING_32006X, BEARING_STEEL, BEARING_STEEL)
    assert fit.raceway_growth_m / 1e-6 == pytest.approx(0.763824, abs=2e-6)


def test_thermal_fit_change():
    # d alpha (dTs - dTr) = 0.030 * 11.5e-6 * (10 - 4) = 2.07 um (tightens: shaft hotter)
    change = thermal_fit_change_m(30e-3, BEARING_STEEL, BEARING_STEEL, 10.0, 4.0)
    assert change == pytest.approx(2.07e-6, rel=REL)


def test_uniform_warming_leaves_fit_unchanged():
    assert thermal_fit_change_m(30e-3, BEARING_STEEL, BEARING_STEEL, 15.0, 15.0) == 0.0


def test_thermal_clearance_change(round_geometry, round_steel):
    # Do = 60 mm, Di = 40 mm, rollers span 20 mm: 10e-6 * (60*2 - 40*1 - 20*3) mm = 10e-6 * 20e-3 = 0.2 um
    change = thermal_clearance_change_m(round_geometry, round_steel, 3.0, 1.0, 2.0)
    assert change == pytest.approx(0.2e-6, rel=1e-9)


def test_operating_clearance_subtracts_growth(round_geometry, round_steel):
    fit = lame_fit(20e-6, round_geometry, round_steel, round_steel)
    assert operating_clearance_m(20e-6, fit, -1e-6) == pytest.approx(4e-6, rel=1e-9)


def test_hoop_stress_above_yield_is_rejected():
    with pytest.raises(ModelInputError, match="interference"):
        lame_fit(400e-6, BEARING_32006X, BEARING_STEEL, BEARING_STEEL)


def test_fit_parameters_validate():
    with pytest.raises(ModelInputError, match="adjusted_clearance_m"):
        FitParameters(adjusted_clearance_m=1.0)

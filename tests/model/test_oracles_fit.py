"""Analytic oracles for the press fit (values computed by hand in the comments)."""

from __future__ import annotations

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

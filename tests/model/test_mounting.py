"""The mounted clearance per order of assembly (model.mounting), used by the rig and the stiffness curves."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from tbm_rig_ros.model import ModelInputError, Node, OperatingPoint, RigModel, RigParameters
from tbm_rig_ros.model.assembly import Assembly
from tbm_rig_ros.model.assembly_comparison import with_assembly
from tbm_rig_ros.model.catalogue import BEARING_32006X
from tbm_rig_ros.model.heat import HeatParameters, bearing_friction
from tbm_rig_ros.model.mounting import (clearance_for_preload_m, clearance_from_rolling_torque_m,
                                        cold_mounted_clearance_m, mounting, pair_rolling_torque_n_m)
from tbm_rig_ros.model.pair import normal_constant, pair_preload_n
from tbm_rig_ros.model.press_fit import effective_interference_m, lame_fit
from tbm_rig_ros.model.stiffness import cold_clearance_m

BASE = RigParameters()
C0 = 9.5e-6                       # FitParameters.adjusted_clearance_m
ALPHA = 1.15e-5                   # bearing steel's expansion coefficient (textbook)
CUP_20_UM_CONTRACTION_M = 15.91e-6   # hand-computed in test_cup_fit.test_a_hand_computed_fit


def _with_fit(assembly: Assembly, **fit) -> RigParameters:
    params = with_assembly(BASE, assembly)
    return dataclasses.replace(params, fit=dataclasses.replace(params.fit, **fit))


def _cone_growth_m(interference_m: float) -> float:
    g = BASE.geometry
    return lame_fit(interference_m, g, BASE.material, BASE.material).raceway_growth_m


def _temperatures(**rises: float) -> np.ndarray:
    temps = np.full(len(Node), 20.0)
    for name, rise in rises.items():
        temps[Node[name]] += rise
    return temps


@pytest.mark.parametrize("um", [25.0, 30.0, 35.0])
def test_set_before_pressing_is_the_former_chain(um: float) -> None:
    effective = effective_interference_m(um * 1e-6, 0.03, BASE.fit.shaft_finish)
    assert cold_mounted_clearance_m(BASE, um) == C0 - _cone_growth_m(effective)
    assert cold_clearance_m(BASE, um) == cold_mounted_clearance_m(BASE, um)


def test_the_cup_fit_closes_the_clearance_when_set_before_pressing() -> None:
    params = _with_fit(Assembly.SET_BEFORE_PRESSING, cup_interference_um=20.0)
    shift = cold_mounted_clearance_m(BASE, 30.0) - cold_mounted_clearance_m(params, 30.0)
    assert shift == pytest.approx(CUP_20_UM_CONTRACTION_M, rel=2e-3)


@pytest.mark.parametrize("cup_um", [0.0, 20.0])
@pytest.mark.parametrize("um", [0.0, 25.0, 35.0])
def test_adjusted_after_mounting_absorbs_the_cold_fits(um: float, cup_um: float) -> None:
    params = _with_fit(Assembly.ADJUSTED_AFTER_MOUNTING, cup_interference_um=cup_um)
    assert cold_mounted_clearance_m(params, um) == pytest.approx(C0, abs=1e-15)
    assert cold_clearance_m(params, um) == cold_mounted_clearance_m(params, um)


def test_a_hot_cup_opens_the_clearance_in_both_set_assemblies() -> None:
    """Cup +10 K alone: the free growth alpha Do dT = 1.15e-5 * 48.18 mm * 10 K = 5.541 um."""
    hot = _temperatures(CUP=10.0)
    for assembly in (Assembly.SET_BEFORE_PRESSING, Assembly.ADJUSTED_AFTER_MOUNTING):
        params = with_assembly(BASE, assembly)
        opened = mounting(params, 30.0, hot, 20.0).clearance_m - cold_mounted_clearance_m(params, 30.0)
        assert opened == pytest.approx(ALPHA * 0.0481786 * 10.0, rel=1e-5)


def test_the_thermal_change_of_the_cone_fit_acts_after_mounting_too() -> None:
    """Shaft +10 K alone (physical levers): the fit tightens by alpha d dT = 3.45 um, and the cone
    raceway grows by its Lame share of that, whichever way the pair was set."""
    hot = _temperatures(SHAFT=10.0)
    tightening = ALPHA * 0.030 * 10.0
    effective = effective_interference_m(30e-6, 0.03, BASE.fit.shaft_finish)
    expected = _cone_growth_m(effective + tightening) - _cone_growth_m(effective)
    for assembly in (Assembly.SET_BEFORE_PRESSING, Assembly.ADJUSTED_AFTER_MOUNTING):
        params = with_assembly(BASE, assembly)
        state = mounting(params, 30.0, hot, 20.0)
        assert state.fit_change_m == pytest.approx(tightening, rel=1e-9)
        closed = cold_mounted_clearance_m(params, 30.0) - state.clearance_m
        assert closed == pytest.approx(expected, rel=1e-9)


def test_constant_force_gives_the_clearance_of_the_preload_whatever_the_fit_and_temperature() -> None:
    """Closed form: F = Z K_n (-(c / 2) cos a)^(10/9) sin a, so c = -(2 / cos a) (F / (Z K_n sin a))^0.9."""
    g, force = BEARING_32006X, 6000.0
    a = g.mean_contact_angle_rad
    expected = -(2.0 / math.cos(a)) * (force / (g.roller_count * normal_constant(g) * math.sin(a))) ** 0.9
    params = _with_fit(Assembly.CONSTANT_FORCE, cup_interference_um=20.0)
    for um, temps in ((0.0, None), (35.0, None), (30.0, _temperatures(CUP=10.0, SHAFT=5.0, ROLLERS=20.0))):
        assert mounting(params, um, temps, 25.0).clearance_m == pytest.approx(expected, rel=1e-9)
    assert pair_preload_n(g, clearance_for_preload_m(g, force)) == pytest.approx(force, rel=1e-9)


def test_a_preload_beyond_the_searched_clearances_is_refused() -> None:
    with pytest.raises(ModelInputError, match=r"preload_n must be in \[0, "):
        clearance_for_preload_m(BEARING_32006X, 1e8)


def test_the_rig_runs_each_assembly() -> None:
    """The rig's quasi-static state goes through mounting: the constant force holds its clearance
    however hot the rig runs; set after mounting, the interference leaves the clearance nearly alone."""
    op = OperatingPoint(radial_load_n=8000.0, speed_rpm=20.0, interference_um=35.0)
    constant = with_assembly(BASE, Assembly.CONSTANT_FORCE)
    snap = RigModel(constant, vibration=False).step(op, 1800.0).snapshot
    assert snap.body_temperature_c > 25.0
    assert snap.clearance_um == pytest.approx(clearance_for_preload_m(BEARING_32006X, 6000.0) * 1e6, abs=1e-12)
    after = RigModel(with_assembly(BASE, Assembly.ADJUSTED_AFTER_MOUNTING), vibration=False).step(op, 1800.0).snapshot
    assert abs(after.clearance_um - C0 * 1e6) < 3.0
    assert after.fit_pressure_mpa == pytest.approx(snap.fit_pressure_mpa, rel=1e-2) and after.fit_pressure_mpa > 10.0


def test_rolling_torque_is_the_pairs_skf_moment_at_its_preload() -> None:
    g, heat = BEARING_32006X, HeatParameters()
    c = -5e-6
    one = bearing_friction(g, heat, 20.0, 0.0, pair_preload_n(g, c)).total_n_m
    assert pair_rolling_torque_n_m(g, heat, 20.0, c) == pytest.approx(2.0 * one, rel=1e-12)
    assert pair_rolling_torque_n_m(g, heat, 20.0, 3e-6) == pair_rolling_torque_n_m(g, heat, 20.0, 0.0)


@pytest.mark.parametrize("clearance_um", [-0.5, -5.0, -20.0])
def test_the_clearance_is_found_back_from_its_rolling_torque(clearance_um: float) -> None:
    torque = pair_rolling_torque_n_m(BEARING_32006X, BASE.heat, 20.0, clearance_um * 1e-6)
    assert clearance_from_rolling_torque_m(torque, 20.0, BASE) == pytest.approx(clearance_um * 1e-6, rel=1e-7)


@pytest.mark.parametrize("torque", [0.0, -1.0, 1e4, float("nan")])
def test_a_torque_out_of_reach_names_the_value_and_the_range(torque: float) -> None:
    with pytest.raises(ModelInputError, match=r"rolling torque must be in \(0, [0-9.]+\] N m at 20 rpm .* got "):
        clearance_from_rolling_torque_m(torque, 20.0, BASE)

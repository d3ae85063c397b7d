"""Validation against the paper and docs/physics.md, with the tolerances as named constants.

Where standard physics disagrees with the paper, the disagreement is recorded as a strict xfail.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tbm_rig_ros.model import BEARING_32006X, BEARING_STEEL, OperatingPoint, lame_fit, predict_steady
from tbm_rig_ros.model.excitation import roller_pass_frequency_hz
from tbm_rig_ros.model.press_fit import ShaftFinish, effective_interference_m

HOOP_TOLERANCE_MPA = 1.0             # docs/physics.md quotes whole MPa
CLEARANCE_LOSS_TOLERANCE = 0.005     # docs/physics.md: "about 0.76 um per um"
STEADY_WINDOW_S = (20 * 60.0, 24 * 60.0)   # paper Fig. 9: rises until 20 min, steady by 24 min
PAPER_ROLLER_RISE_K = 15.87          # roller 2000 -> 8000 N (paper section 3.2)
ROLLER_RISE_TOLERANCE_K = 2.0
PAPER_PEAK_ACCELERATION_MPS2 = 2.46  # 5000 N, 30 um (paper Fig. 13)
PEAK_ORDER_RANGE_MPS2 = (1.0, 3.5)   # "of order 1-3 m/s^2": same order, not a fit
F_VC_20RPM_HZ = 3.78                 # docs/physics.md §5
PAPER_INNER_STIFFNESS_2000N = 1.372e9
PAPER_ROLLER_8000N_C = 55.03


@pytest.fixture(scope="module")
def steady():
    return {load: predict_steady(OperatingPoint(radial_load_n=load, speed_rpm=20.0, interference_um=30.0)) for load in (2000.0, 5000.0, 8000.0)}


@pytest.mark.parametrize(("interference_um", "hoop_mpa"), [(25.0, 135.0), (30.0, 162.0), (35.0, 189.0)])
def test_hoop_stress_matches_physics_md(interference_um, hoop_mpa):
    effective = effective_interference_m(interference_um * 1e-6, BEARING_32006X.bore_m, ShaftFinish.GROUND)
    fit = lame_fit(effective, BEARING_32006X, BEARING_STEEL, BEARING_STEEL)
    assert fit.hoop_stress_pa / 1e6 == pytest.approx(hoop_mpa, abs=HOOP_TOLERANCE_MPA)
    assert fit.exceeds_guideline


def test_clearance_loss_per_micrometre_matches_physics_md():
    effective = effective_interference_m(30e-6, BEARING_32006X.bore_m, ShaftFinish.GROUND)
    fit = lame_fit(effective, BEARING_32006X, BEARING_STEEL, BEARING_STEEL)
    assert fit.raceway_growth_m / 30e-6 == pytest.approx(0.76, abs=CLEARANCE_LOSS_TOLERANCE)


@pytest.mark.parametrize("load", [2000.0, pytest.param(5000.0, marks=pytest.mark.xfail(
    strict=True, raises=AssertionError, reason="rock heat at the hub (slow node): 24.7 min")), pytest.param(
    8000.0, marks=pytest.mark.xfail(strict=True, raises=AssertionError, reason="rock heat at the hub: 25.7 min"))])
def test_steady_within_the_paper_window(steady, load):
    low, high = STEADY_WINDOW_S
    assert low <= steady[load].roller_time_to_95_percent_s <= high


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "physical: the rib sliding heat puts the cone above the rollers at 2000 N, and the rock heat, entering "
    "at the hub (the probe's node), puts the hub and cup above the rollers at 8000 N; the paper's FE model "
    "heats the roller contacts"))
def test_temperature_order_and_probe_below_bearing(steady):
    for load in (2000.0, 5000.0, 8000.0):
        s = steady[load].snapshot
        assert s.roller_temperature_c > max(s.cone_temperature_c, s.cup_temperature_c) > s.body_temperature_c
        assert s.body_temperature_c > s.ambient_temperature_c


def test_probe_and_bearing_are_warmer_than_the_ambient(steady):
    for load in (2000.0, 5000.0, 8000.0):
        s = steady[load].snapshot
        assert min(s.roller_temperature_c, s.cup_temperature_c, s.body_temperature_c) > s.ambient_temperature_c


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "physical: 7.6 K; the rock's rolling coefficient now comes from the CSM (0.007-0.057), and the former "
    "fixed 0.08 with its 0.3 heat fraction had, in effect, been chosen so this came out at 15.87 K"))
def test_roller_rise_from_2000_to_8000_n(steady):
    rise = steady[8000.0].snapshot.roller_temperature_c - steady[2000.0].snapshot.roller_temperature_c
    assert rise == pytest.approx(PAPER_ROLLER_RISE_K, abs=ROLLER_RISE_TOLERANCE_K)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "issue 13: the rig structure's assumed 18 Hz cutterhead/frame mode (600 kg, model/data/rig_structure.yaml) "
    "is driven by the rock's chipping: the light model's seat X peak at 5000 N is 5.06 m/s², above the 3.5 m/s² "
    "band around the paper's 2.46-2.69 (the modal data are assumed, not fitted on the peak)"))
def test_peak_acceleration_is_of_the_paper_order(steady):
    low, high = PEAK_ORDER_RANGE_MPS2
    for peak in (steady[5000.0].seat_x_peak_mps2, steady[5000.0].disc_y_peak_mps2):
        assert low <= peak <= high
        assert abs(math.log10(peak / PAPER_PEAK_ACCELERATION_MPS2)) < 0.5


def test_roller_pass_frequency_at_20_rpm():
    assert roller_pass_frequency_hz(BEARING_32006X, 20.0 / 60.0) == pytest.approx(F_VC_20RPM_HZ, abs=0.01)


def test_stiffness_rises_with_interference_at_2000_n():
    stiffness = [predict_steady(OperatingPoint(radial_load_n=2000.0, speed_rpm=20.0, interference_um=i), vibration_duration_s=0.0)
                 .snapshot.radial_stiffness_n_per_m for i in (5.0, 20.0, 30.0)]
    assert np.all(np.diff(stiffness) > 0)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason="textbook Palmgren is ~3x below the paper's level (docs/physics.md §3); "
                                        "no calibration factor applied")
def test_contact_stiffness_level_matches_paper(steady):
    inner = steady[2000.0].snapshot.inner_contact_stiffness_n_per_m
    assert inner == pytest.approx(PAPER_INNER_STIFFNESS_2000N, rel=0.2)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason="physical heat estimates give ~30 C at 8000 N, the paper 55 C")
def test_roller_temperature_level_matches_paper(steady):
    assert steady[8000.0].snapshot.roller_temperature_c == pytest.approx(PAPER_ROLLER_8000N_C, abs=3.0)

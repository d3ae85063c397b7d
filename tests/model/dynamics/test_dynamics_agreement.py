"""Fast vs transient in the sensor band, step-halving convergence, adaptive vs fixed, seeds."""

from __future__ import annotations

from tbm_rig_ros.model.dynamics.solve import STEPS_PER_PERIOD

import numpy as np
import pytest
from scipy.signal import butter, sosfiltfilt

from tbm_rig_ros.analysis.spectra import order_amplitudes, peak, rms
from tbm_rig_ros.model.dynamics import Solver, simulate

SENSOR_BAND_HZ = (10.0, 2000.0)
AGREEMENT_TOLERANCE = 0.02
"""FAST vs TRANSIENT_FIXED: RMS, peak and 3X amplitude in the sensor band."""
STEP_HALVING_TOLERANCE = 0.01
ORDER = 3.0
"""3X, base = roller-pass (varying-compliance) frequency."""
CHANNELS = ("seat_x_mps2", "disc_y_mps2")


def _band(x: np.ndarray, fs: float) -> np.ndarray:
    return sosfiltfilt(butter(4, SENSOR_BAND_HZ, btype="band", fs=fs, output="sos"), x)


def _metrics(result, channel: str) -> tuple[float, float, float]:
    x = _band(getattr(result, channel), result.sample_rate_hz)
    order = order_amplitudes(getattr(result, channel), result.sample_rate_hz, result.roller_pass_hz, (ORDER,))
    return rms(x), peak(x), float(order.amplitudes[0])


def _relative(a, b):
    return [abs(u - v) / abs(v) for u, v in zip(a, b)]


@pytest.mark.parametrize("channel", CHANNELS)
def test_fast_agrees_with_transient_in_band(fast_result, fixed_result, channel):
    assert fast_result.success and fixed_result.success
    assert max(_relative(_metrics(fast_result, channel), _metrics(fixed_result, channel))) < AGREEMENT_TOLERANCE


@pytest.mark.parametrize("channel", CHANNELS)
def test_step_halving_changes_peak_and_3x_by_less_than_1_percent(fixed_result, halved_result, channel):
    coarse, fine = _metrics(fixed_result, channel), _metrics(halved_result, channel)
    assert max(_relative(coarse[1:], fine[1:])) < STEP_HALVING_TOLERANCE


@pytest.mark.parametrize("channel", CHANNELS)
def test_adaptive_agrees_with_fixed(adaptive_result, fixed_result, channel):
    assert adaptive_result.success
    assert max(_relative(_metrics(adaptive_result, channel), _metrics(fixed_result, channel))) < 0.005


def test_default_step_resolves_the_contact_mode(fixed_result):
    assert fixed_result.step_s <= 1.0 / (STEPS_PER_PERIOD * fixed_result.contact_natural_frequency_hz)
    assert STEPS_PER_PERIOD >= 20   # RK4 at >= 20 steps per contact period (the step-halving test checks the error)


SEAT_X_RMS_MPS2 = 1.034
DISC_Y_RMS_MPS2 = 0.3503
"""RMS of fast_result (5000 N, 20 rpm, 25 um, seed 3), unfiltered, measured; seeds 3/4/5/11 give seat X
1.03/1.28/0.61/0.95 m/s², so the band below is this seed's value, not the operating point's. (Issue 26
part 7, the 6.5-inch disc, the path's drawn phases and the cutterhead mode on the rock slope: was
1.006 / 0.3642, seeds 1.01/1.53/0.66/1.13.)"""


def test_accelerations_are_physical(fast_result):
    # the seeded signal is deterministic: within AGREEMENT_TOLERANCE (the FAST solver's stated
    # agreement with the transient one) of the measured value
    assert rms(fast_result.seat_x_mps2) == pytest.approx(SEAT_X_RMS_MPS2, rel=AGREEMENT_TOLERANCE)
    assert rms(fast_result.disc_y_mps2) == pytest.approx(DISC_Y_RMS_MPS2, rel=AGREEMENT_TOLERANCE)
    assert np.all(np.isfinite(fast_result.disc_y_mps2))


@pytest.mark.parametrize("solver", [Solver.FAST, Solver.TRANSIENT_FIXED])
def test_same_seed_same_signal(paper_point, solver):
    a = simulate(paper_point, 0.05, solver, seed=11)
    b = simulate(paper_point, 0.05, solver, seed=11)
    np.testing.assert_array_equal(a.seat_x_mps2, b.seat_x_mps2)
    np.testing.assert_array_equal(a.disc_y_mps2, b.disc_y_mps2)


def test_other_seed_other_signal(paper_point):
    a = simulate(paper_point, 0.05, Solver.FAST, seed=11)
    b = simulate(paper_point, 0.05, Solver.FAST, seed=12)
    assert not np.array_equal(a.seat_x_mps2, b.seat_x_mps2)


def test_paper_profile_runs():
    from tbm_rig_ros.model import profile_parameters
    from tbm_rig_ros.model.dynamics import DynamicsConfig
    config = DynamicsConfig(5000.0, 20.0, 25.0, rig=profile_parameters("paper"))
    fast = simulate(config, 0.1, Solver.FAST)
    fixed = simulate(config, 0.1, Solver.TRANSIENT_FIXED)
    assert fast.success and fixed.success
    assert fast.contact_natural_frequency_hz > 3000.0
    assert rms(fast.seat_x_mps2) == pytest.approx(rms(fixed.seat_x_mps2), rel=AGREEMENT_TOLERANCE)

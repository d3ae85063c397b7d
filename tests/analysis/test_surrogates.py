"""Chaos told from noise: IAAFT surrogates, the rank test, the four motion classes (known answers).

Chaos: Lorenz (σ=10, ρ=28, β=8/3; λ1 = 0.906 1/s) and Rössler (a=b=0.2, c=5.7; λ1 = 0.071 1/s)
(Sprott, Chaos and Time-Series Analysis, 2003). Not chaos: a sine with 10 % white noise
(periodic), AR(1) noise (φ = 0.9: linear Gaussian, the test's null), two incommensurate tones
(1 and √2: quasi-periodic). Integrated here with solve_ivp, independent of the code under test.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest
import scipy.signal
from scipy.integrate import solve_ivp

from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.nonlinear import (REL_POINT_TOL, MotionType, classify_motion, count_distinct_points,
                                            largest_lyapunov_rosenstein, phase_trajectory, poincare_section,
                                            point_tolerance)
from tbm_rig_ros.analysis.surrogates import iaaft, phase_randomised, surrogate_test

N_SAMPLES = 4000
NOISE = 0.1                       # of the sine's amplitude: "10 % noise"


def _lorenz(t, s):
    x, y, z = s
    return [10.0 * (y - x), x * (28.0 - z) - y, x * y - 8.0 / 3.0 * z]


def _rossler(t, s):
    x, y, z = s
    return [-y - z, x + 0.2 * y, 0.2 + z * (x - 5.7)]


def _x_component(rhs, x0, dt_s: float, transient_s: float, n: int = N_SAMPLES) -> np.ndarray:
    t = transient_s + np.arange(n) * dt_s
    return solve_ivp(rhs, (0.0, t[-1]), x0, t_eval=t, rtol=1e-7, atol=1e-7).y[0]


@pytest.fixture(scope="module")
def lorenz_x() -> np.ndarray:
    return _x_component(_lorenz, [1.0, 1.0, 1.0], 0.01, 20.0)


def _sine_with_noise(fs_hz: float = 100.0) -> np.ndarray:
    t = np.arange(N_SAMPLES) / fs_hz
    return np.sin(2 * np.pi * t) + NOISE * np.random.default_rng(3).normal(size=t.size)


def _ar1(phi: float = 0.9) -> np.ndarray:
    e = np.random.default_rng(4).normal(size=N_SAMPLES)
    return scipy.signal.lfilter([1.0], [1.0, -phi], e)


def _section(x: np.ndarray, fs_hz: float, period_s: float) -> np.ndarray:
    """Stroboscopic section of (x, dx/dt) in units of the trajectory's span (as the callers do), the first
    two periods skipped (filter and one-sided-derivative transients at the start)."""
    a, v = phase_trajectory(x, fs_hz)
    xs, vs = poincare_section(np.arange(x.size) / fs_hz, a, v, period_s, skip_periods=2)  # edge transients
    return np.column_stack((xs / np.ptp(a), vs / np.ptp(v)))


def _classify(x, fs_hz, period_s, m, tau, theiler, fit, section_of=None):
    """(class, exponent, test) the way the speed sweep does it: section, Rosenstein, IAAFT test."""
    section = _section(x if section_of is None else section_of, fs_hz, period_s)
    lam = largest_lyapunov_rosenstein(x, fs_hz, m, tau, theiler, fit)
    test = surrogate_test(x, m, tau, seed=0)
    return classify_motion(section, lam, scale=1.0, surrogate_rejects=test.rejects), lam, test


def test_lorenz_is_chaotic(lorenz_x):
    motion, lam, test = _classify(lorenz_x, 100.0, 0.5, 3, 10, 100, (50, 250))
    assert lam > 0.5 and test.rejects
    assert motion == MotionType.CHAOTIC


def test_rossler_is_chaotic():
    x = _x_component(_rossler, [1.0, 1.0, 0.0], 0.1, 100.0)
    motion, lam, test = _classify(x, 10.0, 6.0, 3, 15, 60, (0, 30))
    assert lam > 0.05 and test.rejects    # λ1 = 0.071 1/s; 0.05 = LYAPUNOV_TOL_PER_S
    assert motion == MotionType.CHAOTIC


def test_sine_with_white_noise_is_periodic():
    x = _sine_with_noise()
    smooth = scipy.signal.filtfilt(*scipy.signal.butter(4, 5.0, fs=100.0), x)   # the report band-filters too
    motion, lam, test = _classify(x, 100.0, 1.0, 3, 10, 100, (0, 20), section_of=smooth)
    assert lam > 0.05                      # the exponent alone would call the noise chaos
    assert not test.rejects
    assert motion == MotionType.PERIODIC


def test_ar1_noise_is_indistinguishable_from_noise():
    x = _ar1()
    motion, lam, test = _classify(x, 1.0, 10.0, 3, 1, 10, (0, 20))
    assert not test.rejects
    assert motion == MotionType.NOISE
    assert motion.value == "indistinguishable from noise"


def test_ar1_noise_would_be_chaotic_by_its_exponent_alone():
    x = _ar1()
    lam = largest_lyapunov_rosenstein(x, 1.0, 3, 1, 10, (0, 20))
    section = _section(x, 1.0, 10.0)
    assert classify_motion(section, lam, scale=1.0) == MotionType.CHAOTIC   # the review's finding
    assert classify_motion(section, lam, scale=1.0, surrogate_rejects=False) == MotionType.NOISE


def test_two_incommensurate_tones_are_quasi_periodic():
    t = np.arange(N_SAMPLES) / 100.0
    x = np.sin(2 * np.pi * t) + 0.8 * np.sin(2 * np.pi * np.sqrt(2.0) * t + 0.3)
    motion, _, test = _classify(x, 100.0, 1.0, 3, 10, 100, (0, 20))
    assert not test.rejects
    assert motion == MotionType.QUASI_PERIODIC


def test_periodic_signal_with_10_percent_noise_gives_one_section_point():
    x = _sine_with_noise()
    smooth = scipy.signal.filtfilt(*scipy.signal.butter(4, 5.0, fs=100.0), x)
    section = _section(smooth, 100.0, 1.0)
    assert count_distinct_points(section, REL_POINT_TOL) > 30          # every point "distinct" at 1e-3
    assert count_distinct_points(section, point_tolerance(section, point_tol=REL_POINT_TOL, scale=1.0)) == 1


def test_period_3_with_noise_gives_three_section_points():
    t = np.arange(12_000) / 100.0
    clean = np.sin(2 * np.pi * t / 3.0) + 0.5 * np.sin(2 * np.pi * t)
    x = clean + NOISE * np.random.default_rng(5).normal(size=t.size)
    section = _section(scipy.signal.filtfilt(*scipy.signal.butter(4, 5.0, fs=100.0), x), 100.0, 1.0)
    tol = point_tolerance(section, point_tol=REL_POINT_TOL, scale=1.0)
    assert count_distinct_points(section, tol) == 3
    assert classify_motion(section, 0.0, scale=1.0) == MotionType.PERIODIC


def test_iaaft_keeps_the_amplitude_distribution_exactly_and_the_spectrum_closely(lorenz_x):
    surr = iaaft(lorenz_x, 5, np.random.default_rng(0))
    assert surr.shape == (5, lorenz_x.size)
    for s in surr:
        np.testing.assert_array_equal(np.sort(s), np.sort(lorenz_x))
        assert not np.array_equal(s, lorenz_x)
    amplitude = np.abs(np.fft.rfft(lorenz_x))
    error = np.linalg.norm(np.abs(np.fft.rfft(surr, axis=1)) - amplitude, axis=1) / np.linalg.norm(amplitude)
    assert np.all(error < 0.02)      # measured 0.001-0.002


def test_phase_randomised_keeps_the_spectrum_exactly(lorenz_x):
    surr = phase_randomised(lorenz_x, 3, np.random.default_rng(0))
    amplitude = np.abs(np.fft.rfft(lorenz_x))
    np.testing.assert_allclose(np.abs(np.fft.rfft(surr, axis=1)), np.tile(amplitude, (3, 1)),
                               rtol=1e-9, atol=1e-9 * amplitude.max())
    assert np.all(np.abs(surr - lorenz_x).max(axis=1) > 1.0)


def test_surrogate_test_is_reproducible_and_ranks_nineteen(lorenz_x):
    x = lorenz_x[:1500]
    first, again = surrogate_test(x, 3, 10, seed=7), surrogate_test(x, 3, 10, seed=7)
    assert first == again and len(first.surrogate_statistics) == 19
    assert first.rejects == (first.statistic < min(first.surrogate_statistics))
    assert first.samples <= 0.9 * x.size


def _nolds_measures():
    """nolds.measures loaded alone: `import nolds` 0.6.3 fails on its datasets sub-package here."""
    spec = importlib.util.find_spec("nolds")
    assert spec is not None and spec.origin is not None
    path = Path(spec.origin).parent / "measures.py"
    module_spec = importlib.util.spec_from_file_location("nolds_measures", path)
    module = importlib.util.module_from_spec(module_spec)
    module_spec.loader.exec_module(module)
    return module


def test_rosenstein_agrees_with_nolds_on_lorenz(lorenz_x):
    x = lorenz_x[:2000]
    ours = largest_lyapunov_rosenstein(x, 100.0, 3, 10, 100, 20)
    theirs = _nolds_measures().lyap_r(x, emb_dim=3, lag=10, min_tsep=100, tau=0.01, trajectory_len=20,
                                      fit="poly")
    assert ours == pytest.approx(theirs, rel=1e-6)


@pytest.mark.parametrize(("call", "name"), [
    (lambda: iaaft(np.arange(10.0), 0, np.random.default_rng(0)), "n_surrogates"),
    (lambda: iaaft(np.arange(10.0), 2, 0), "rng"),
    (lambda: surrogate_test(np.arange(100.0), 3, 1, max_samples=3), "max_samples"),
    (lambda: surrogate_test(np.ones(100), 3, 1), "x"),
    (lambda: classify_motion(np.ones((3, 2)), 0.0, surrogate_rejects="yes"), "surrogate_rejects"),
    (lambda: point_tolerance(np.ones((3, 2)), scale=0.0), "scale"),
])
def test_bad_arguments_raise_naming_the_argument(call, name):
    with pytest.raises(AnalysisError, match=f"'{name}'"):
        call()

"""Largest Lyapunov exponent: analytic and literature oracles (Benettin for models, Rosenstein for data)."""

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.nonlinear import largest_lyapunov_benettin, largest_lyapunov_rosenstein

LORENZ_LAMBDA_PER_S = 0.9056  # σ=10, ρ=28, β=8/3 (Sprott, Chaos and Time-Series Analysis, 2003)
REL_TOL = 0.10
ZETA = 0.05
OMEGA_RAD_S = 2 * np.pi


def _lorenz(t, s):
    x, y, z = s
    return np.array([10.0 * (y - x), x * (28.0 - z) - y, x * y - 8.0 / 3.0 * z])


def _oscillator(force_amplitude):
    def rhs(t, s):
        x, v = s
        return np.array([v, force_amplitude * np.cos(1.3 * t)
                         - 2 * ZETA * OMEGA_RAD_S * v - OMEGA_RAD_S**2 * x])
    return rhs


def test_benettin_lorenz():
    lam = largest_lyapunov_benettin(_lorenz, [1.0, 1.0, 1.0], 0.01, 20_000, 10,
                                    n_transient_steps=1000)
    assert lam == pytest.approx(LORENZ_LAMBDA_PER_S, rel=REL_TOL)


def test_benettin_damped_oscillator_is_minus_zeta_omega():
    lam = largest_lyapunov_benettin(_oscillator(0.0), [1.0, 0.0], 0.01, 20_000, 10)
    assert lam == pytest.approx(-ZETA * OMEGA_RAD_S, rel=REL_TOL)


def test_benettin_forced_damped_oscillator_is_not_chaotic():
    # linear: the forcing leaves the variational equation, so the exponent is the free one,
    # -zeta omega = -0.314 1/s (measured -0.307, 2.4 % off over the 200 s run; REL_TOL as above)
    lam = largest_lyapunov_benettin(_oscillator(5.0), [0.0, 0.0], 0.01, 20_000, 10)
    assert lam == pytest.approx(-ZETA * OMEGA_RAD_S, rel=REL_TOL)


@pytest.fixture(scope="module")
def lorenz_x():
    fs_hz = 100.0
    t_s = 20.0 + np.arange(0.0, 100.0, 1.0 / fs_hz)  # after a 20 s transient
    sol = solve_ivp(_lorenz, (0.0, t_s[-1]), [1.0, 1.0, 1.0], t_eval=t_s, rtol=1e-9, atol=1e-9)
    return sol.y[0], fs_hz


def test_rosenstein_lorenz_is_positive(lorenz_x):
    x, fs_hz = lorenz_x
    lam = largest_lyapunov_rosenstein(x, fs_hz, embedding_dim=3, delay_samples=10,
                                      min_separation_samples=100, fit_range_samples=(50, 250))
    assert 0.6 < lam < 1.2


def test_rosenstein_sine_is_zero():
    fs_hz = 100.0
    x = np.sin(2 * np.pi * 1.37 * np.arange(0.0, 100.0, 1.0 / fs_hz))
    lam = largest_lyapunov_rosenstein(x, fs_hz, embedding_dim=3, delay_samples=10,
                                      min_separation_samples=100, fit_range_samples=(50, 250))
    assert abs(lam) < 0.1


@pytest.mark.parametrize(("kwargs", "name"), [
    ({"dt": 0.0}, "dt"),
    ({"n_steps": 0}, "n_steps"),
    ({"renorm_every": 200}, "renorm_every"),
    ({"d0": -1.0}, "d0"),
    ({"rhs": "lorenz"}, "rhs"),
    ({"x0": [[1.0]]}, "x0"),
])
def test_benettin_bad_arguments(kwargs, name):
    args = {"rhs": _lorenz, "x0": [1.0, 1.0, 1.0], "dt": 0.01, "n_steps": 100, "renorm_every": 10}
    args.update(kwargs)
    with pytest.raises(AnalysisError, match=f"'{name}'"):
        largest_lyapunov_benettin(**args)


@pytest.mark.parametrize(("kwargs", "name"), [
    ({"sample_rate_hz": -1.0}, "sample_rate_hz"),
    ({"embedding_dim": 0}, "embedding_dim"),
    ({"delay_samples": 0}, "delay_samples"),
    ({"min_separation_samples": -1}, "min_separation_samples"),
    ({"fit_range_samples": 1}, "fit_range_samples"),
    ({"fit_range_samples": (10, 5)}, "fit_range_samples"),
    ({"x": np.ones(50)}, "x"),
])
def test_rosenstein_bad_arguments(kwargs, name):
    args = {"x": np.sin(np.arange(2000) * 0.1), "sample_rate_hz": 100.0, "embedding_dim": 3,
            "delay_samples": 10, "min_separation_samples": 20, "fit_range_samples": 50}
    args.update(kwargs)
    with pytest.raises(AnalysisError, match=f"'{name}'"):
        largest_lyapunov_rosenstein(**args)

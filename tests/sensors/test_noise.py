"""The sensors' white noise: zero mean and the configured rms, over many seeded samples; none at all
when the noise is 0. The bounds follow from the noise parameter alone: for n independent normal
samples of standard deviation s, the sample mean has standard deviation s / sqrt(n) and the sample
standard deviation about s / sqrt(2 n); each bound is Z_BOUND of those (the draws are seeded, so a
run repeats exactly; Z_BOUND only keeps the bounds honest for any seed)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tbm_rig_ros.sensors import Dh5980, Dh5980Config, ThermoConfig, ThermoProbe

S = 1_000_000_000
Z_BOUND = 5.0          # standard errors allowed (chosen: a 5-sigma miss has odds below 1e-6)
FS = 20000.0           # the model's rate, Dh5980Config.source_rate_hz's default
NOISE_MPS2 = 0.5       # chosen: not 1, so rms and variance cannot be confused unseen
NOISE_C = 0.2          # likewise, for the probe
N_ACCEL = 40000        # 2 s at 20 kHz
N_PROBE = 20000        # 20000 s of 1 s readings


def _bounds(values: np.ndarray, rms: float) -> tuple[float, float]:
    """|mean| allowed, |std - rms| allowed, for `values` of noise `rms`."""
    n = values.size
    return Z_BOUND * rms / math.sqrt(n), Z_BOUND * rms / math.sqrt(2 * n)


def _in_band_sine() -> np.ndarray:
    t = np.arange(N_ACCEL) / FS
    return 3.0 * np.sin(2 * np.pi * 200.0 * t)        # 200 Hz, inside the 10–2000 Hz band


def test_dh5980_noise_has_zero_mean_and_the_configured_rms():
    """The same serial (same gain, same filter) with and without noise: the difference is the
    noise alone, on top of the gain error, not scaled by it."""
    clean, _ = Dh5980(Dh5980Config(serial="N1", noise_rms_mps2=0.0)).measure(_in_band_sine())
    noisy, _ = Dh5980(Dh5980Config(serial="N1", noise_rms_mps2=NOISE_MPS2)).measure(_in_band_sine())
    noise = noisy - clean
    mean_tol, std_tol = _bounds(noise, NOISE_MPS2)
    assert abs(noise.mean()) <= mean_tol                     # 0.0125 m/s²
    assert abs(noise.std() - NOISE_MPS2) <= std_tol          # 0.0088 m/s²


def test_dh5980_on_a_still_mount_reads_white_zero_mean_noise():
    """No motion in, noise alone out: zero mean, the configured rms, and consecutive samples
    uncorrelated (the lag-1 autocorrelation of white noise is 0 with standard error 1/sqrt(n))."""
    noise, _ = Dh5980(Dh5980Config(serial="N2", noise_rms_mps2=NOISE_MPS2)).measure(np.zeros(N_ACCEL))
    mean_tol, std_tol = _bounds(noise, NOISE_MPS2)
    assert abs(noise.mean()) <= mean_tol and abs(noise.std() - NOISE_MPS2) <= std_tol
    lag1 = np.corrcoef(noise[:-1], noise[1:])[0, 1]
    assert abs(lag1) <= Z_BOUND / math.sqrt(noise.size)


def test_dh5980_without_noise_measures_zero_as_exactly_zero():
    out, first = Dh5980(Dh5980Config(serial="N3", noise_rms_mps2=0.0)).measure(np.zeros(N_ACCEL))
    assert first == 0 and out.size == N_ACCEL
    assert np.array_equal(out, np.zeros(N_ACCEL))


def test_dh5980_noise_is_repeatable_per_serial():
    def run(serial: str) -> np.ndarray:
        return Dh5980(Dh5980Config(serial=serial, noise_rms_mps2=NOISE_MPS2)).measure(np.zeros(1000))[0]
    assert np.array_equal(run("N4"), run("N4"))
    assert not np.array_equal(run("N4"), run("N5"))


def _probe_readings(noise_rms_c: float, seed: int = 7, body_c: float = 40.0) -> np.ndarray:
    """Readings of a probe without lag or quantisation at a steady body temperature."""
    probe = ThermoProbe(ThermoConfig(sample_period_s=1.0, time_constant_s=0.0, noise_rms_c=noise_rms_c,
                                     resolution_c=0.0, seed=seed))
    probe.update(0, body_c)
    return np.array([value for _, value in probe.update(N_PROBE * S, body_c)])


def test_probe_noise_has_zero_mean_and_the_configured_rms():
    readings = _probe_readings(NOISE_C)
    assert readings.size == N_PROBE
    mean_tol, std_tol = _bounds(readings, NOISE_C)
    assert abs(readings.mean() - 40.0) <= mean_tol           # 0.0071 K
    assert abs(readings.std() - NOISE_C) <= std_tol          # 0.0050 K


def test_probe_without_noise_reads_the_body_exactly():
    assert set(_probe_readings(0.0, body_c=41.25).tolist()) == {41.25}


@pytest.mark.parametrize("seed_a, seed_b, same", [(7, 7, True), (7, 8, False)])
def test_probe_noise_follows_its_seed(seed_a, seed_b, same):
    assert np.array_equal(_probe_readings(NOISE_C, seed_a), _probe_readings(NOISE_C, seed_b)) == same

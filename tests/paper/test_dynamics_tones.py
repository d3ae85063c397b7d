"""The tone rule of `paper.dynamics_stats` on synthetic records: the coherent mean over records keeps a
phase-locked tone and not a noise floor, however steeply the floor rises across the bins; one record's
noise at a bin goes as 1/sqrt(T); the false-alarm rate is the stated one.

Expected values come from the signals' construction: the tone's amplitude and phase, and for white
noise of sd s the hann DFT's E|c|^2 = 4 s^2 sum w^2 / (sum w)^2 = 6 s^2 / N (periodic hann: sum w = N/2,
sum w^2 = 3N/8)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tbm_rig_ros.analysis.hold_signals import OrderBase
from tbm_rig_ros.paper import dynamics_grid
from tbm_rig_ros.paper.dynamics_stats import (BAND_SD, PAPER_3X_MPS2, TONE_FACTOR, CoherentOrder, SensorStats,
                                              chipping_3x_text, false_alarm_rate, record_metrics, sensor_statistics)
from tbm_rig_ros.paper.published import PAPER_FIG13_3X_MPS2

FS = 1000.0          # Hz: the orders at 20 rpm (X = 3.78 Hz roller pass) lie far below Nyquist
SPEED_RPM = 20.0
BASE = OrderBase.ROLLER_PASS
X_HZ = 3.7787        # Z f_cage at 20 rpm (docs/model-and-dynamics.md), to 4 digits


def _noise(seed: int, n: int, shape=None) -> np.ndarray:
    """Gaussian noise of sd 1 per sample, its spectrum's modulus shaped by ``shape(f)`` (random phases)."""
    white = np.random.default_rng(seed).standard_normal(n)
    if shape is None:
        return white
    spec = np.fft.rfft(white)
    return np.fft.irfft(spec * shape(np.fft.rfftfreq(n, 1.0 / FS)), n)


def _stats(signals) -> SensorStats:
    return sensor_statistics([record_metrics(x, FS, SPEED_RPM) for x in signals])


def _one_sided_tone(stats: SensorStats, order: int) -> bool:
    """The rule before: the order above the amplitude at (k + 1/2) X alone by BAND_SD combined sd."""
    s, f = stats.orders_mps2[BASE][order - 1], stats.floors_above_mps2[BASE][order - 1]
    return s.mean - f.mean > BAND_SD * math.hypot(s.sd, f.sd)


def test_the_base_is_the_roller_pass_at_20_rpm():
    assert BASE.frequency_hz(SPEED_RPM) == pytest.approx(X_HZ, abs=1e-4)


def test_a_phase_locked_tone_in_noise_is_a_tone():
    """0.1 cos(2 pi 3X t + 0.6) in white noise of sd 0.5, 8 records of 10 s: per-bin noise 0.5 sqrt(6/N) = 0.012,
    of the mean over 8 records 0.0043. Tolerance: 3 times that."""
    n = int(10 * FS)
    t = np.arange(n) / FS
    tone = 0.1 * np.cos(2 * np.pi * 3 * X_HZ * t + 0.6)
    stats = _stats([tone + 0.5 * _noise(seed, n) for seed in range(8)])
    expected_noise = 0.5 * math.sqrt(6.0 / n) / math.sqrt(8)
    third = stats.coherent_mps2[BASE][2]
    assert stats.is_tone(BASE, 3) and stats.above_floors(BASE, 3)
    assert third.coherent_mps2 == pytest.approx(0.1, abs=3 * expected_noise)
    assert third.coherent_noise_mps2 == pytest.approx(expected_noise, rel=0.5)
    assert not any(stats.is_tone(BASE, k) for k in (1, 2, 4, 5))
    assert stats.record_s == 10.0


def test_the_coherent_mean_recovers_a_tone_buried_in_each_record():
    """A 0.015 tone under per-bin noise of 0.0245 (white sd 1, 10 s): each record's peak reads it high (tone plus
    noise), the mean of 64 records' complex amplitudes reads 0.015 within 3 x 0.0245 / sqrt(64) = 0.0092."""
    n = int(10 * FS)
    t = np.arange(n) / FS
    tone = 0.015 * np.cos(2 * np.pi * 3 * X_HZ * t - 1.2)
    stats = _stats([tone + _noise(100 + seed, n) for seed in range(64)])
    tol = 3 * math.sqrt(6.0 / n) / math.sqrt(64)
    assert stats.coherent_mps2[BASE][2].coherent_mps2 == pytest.approx(0.015, abs=tol)
    assert stats.orders_mps2[BASE][2].mean > 0.015 + tol   # the incoherent reading is biased up


def _falling_floor(f):
    """The upper flank of a mode just below 5X: flat to 4.5X, then falling as f^-19 (5.5X sits 6x under 5X)."""
    return np.minimum(1.0, (np.maximum(f, 1e-9) / (4.5 * X_HZ)) ** -19)


def _mode_just_above(f):
    """|H| of a mode at 5.05X, damping ratio 0.005: 5X sits ~8x above both 4.5X and 5.5X."""
    r = f / (5.05 * X_HZ)
    return 1.0 / np.sqrt((1 - r * r) ** 2 + (2 * 0.005 * r) ** 2)


@pytest.mark.parametrize("shape, two_sided", [(_falling_floor, False), (_mode_just_above, True)],
                         ids=["floor-falling-through-5X", "mode-just-above-5X"])
def test_a_steep_noise_floor_is_no_tone(shape, two_sided):
    """Noise alone (random phase in each of 16 records), its spectrum steep at 5X: the one-sided rule calls 5X a
    tone; the coherent rule does not. The two-sided floor rejects the monotonic flank but not a peak on 5X:
    hence it is the cross-check and the coherent mean the rule."""
    n = int(10 * FS)
    stats = _stats([_noise(200 + seed, n, shape) for seed in range(16)])
    assert _one_sided_tone(stats, 5)
    assert not stats.is_tone(BASE, 5)
    assert stats.above_floors(BASE, 5) is two_sided


@pytest.mark.parametrize("length_s", [4.0, 16.0])
def test_one_records_noise_at_a_bin_goes_as_one_over_root_t(length_s):
    """White noise of sd 0.2: one record's rms noise at a bin is 0.2 sqrt(6 / N) (N = fs T), so it halves from
    4 s to 16 s. 60 records, pooled over the five roller-pass orders (~600 degrees of freedom: +-3 % sd)."""
    n = int(length_s * FS)
    stats = _stats([0.2 * _noise(300 + seed, n) for seed in range(60)])
    pooled = math.sqrt(np.mean([c.noise_mps2 ** 2 for c in stats.coherent_mps2[BASE]]))
    expected = 0.2 * math.sqrt(6.0 / n)
    assert pooled == pytest.approx(expected, rel=0.12)
    assert stats.coherent_mps2[BASE][2].noise_at_mps2(1.0) == pytest.approx(
        stats.coherent_mps2[BASE][2].noise_mps2 * math.sqrt(length_s))


def test_the_false_alarm_rate_is_the_f_distributions_tail():
    """4000 trials of 8 complex Gaussian amplitudes without a tone: the fraction whose ratio exceeds r is
    (1 + r^2 / 7)^-7: 0.142 at r = 1.5 (+-0.0055 sd), 0.0031 at r = 3 (+-0.0009)."""
    rng = np.random.default_rng(7)
    draws = rng.standard_normal((4000, 8)) + 1j * rng.standard_normal((4000, 8))
    ratios = np.array([CoherentOrder.of(d, 10.0).ratio for d in draws])
    assert false_alarm_rate(8, 1.5) == pytest.approx((1 + 2.25 / 7) ** -7)
    assert np.mean(ratios > 1.5) == pytest.approx(0.142, abs=0.022)
    assert np.mean(ratios > TONE_FACTOR) < 0.008
    assert false_alarm_rate(8) == pytest.approx(0.00307, abs=1e-5)
    assert false_alarm_rate(2) == pytest.approx(0.1)


def test_the_record_length_at_which_chipping_reads_the_papers_3x():
    """Noise 0.03 m/s² in an 18 s record: 0.45 m/s² (15x) needs 18 / 15^2 = 0.08 s; 4.5 s reads 0.06."""
    order = CoherentOrder(0.001, 0.03, 8, 18.0)
    assert order.record_for_noise_s(0.45) == pytest.approx(0.08)
    assert order.noise_at_mps2(4.5) == pytest.approx(0.06)
    assert PAPER_3X_MPS2 == (min(PAPER_FIG13_3X_MPS2.values()), max(PAPER_FIG13_3X_MPS2.values()))
    text = chipping_3x_text(order, X_HZ)
    assert f"{PAPER_3X_MPS2[0]:g}-{PAPER_3X_MPS2[1]:g} m/s²" in text and "shorter than the 0.53 s" in text


def test_the_json_order_carries_record_noise_and_both_floors():
    n = int(10 * FS)
    t = np.arange(n) / FS
    stats = _stats([0.1 * np.cos(2 * np.pi * 3 * X_HZ * t) + 0.5 * _noise(seed, n) for seed in range(4)])
    sensor = dynamics_grid._sensor(stats, SPEED_RPM)
    third = sensor["orders_mps2"]["roller pass"][2]
    assert third["record_s"] == 10.0 and third["tone"] and third["above_floors"]
    assert third["coherent_noise_mps2"] == pytest.approx(third["noise_mps2"] / 2)
    assert {"floor_below_mean", "floor_above_mean", "coherent_mps2", "mean", "sd"} <= set(third)
    assert len(sensor["chipping_record_s_for_paper_3x"]) == 2
    assert "3 x its noise" in dynamics_grid.tone_rule(8) and "0.31 %" in dynamics_grid.tone_rule(8)

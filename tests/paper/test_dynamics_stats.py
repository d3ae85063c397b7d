"""Statistics over chipping realisations, and the paper profile's one structural factor."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from tbm_rig_ros.analysis.hold_signals import OrderBase
from tbm_rig_ros.model import RigParameters
from tbm_rig_ros.model.paper_profile import BEARING_PATH_FACTOR_PAPER
from tbm_rig_ros.model.profiles import profile_parameters
from tbm_rig_ros.paper.profile_fit import fit_bearing_path_factor
from tbm_rig_ros.paper.dynamics_stats import Spread, point_statistics, realisation_metrics
from tbm_rig_ros.paper.errors import PaperError

FS = 20000.0


def test_spread_is_the_mean_and_sample_sd():
    s = Spread.of([1.0, 2.0, 4.0])
    assert (s.mean, s.n) == (pytest.approx(7 / 3), 3)
    assert s.sd == pytest.approx(math.sqrt(((1 - 7 / 3) ** 2 + (2 - 7 / 3) ** 2 + (4 - 7 / 3) ** 2) / 2))
    assert s.contains(7 / 3 + 1.9 * s.sd) and not s.contains(7 / 3 + 2.1 * s.sd)


def _dh5980_gain(f_hz: float) -> float:
    """The sensor's nominal response: 2nd-order high-pass, 4th-order low-pass, corners from a ±5 %
    flat 10-2000 Hz band (the formula of physics: |H| = 0.95 at each band edge)."""
    low = 10.0 * (1 / 0.95 ** 2 - 1) ** 0.25
    high = 2000.0 / (1 / 0.95 ** 2 - 1) ** 0.125
    return 1 / math.sqrt(1 + (low / f_hz) ** 4) / math.sqrt(1 + (f_hz / high) ** 8)


def test_realisation_metrics_read_a_tone_at_its_order():
    speed = 20.0
    x = OrderBase.ROLLER_PASS.frequency_hz(speed)
    t = np.arange(int(20 * FS)) / FS
    seat = 0.5 * np.sin(2 * math.pi * 3 * x * t)
    fake = SimpleNamespace(sample_rate_hz=FS, rotation_hz=speed / 60.0, seat_x_mps2=seat, disc_y_mps2=0.0 * seat)
    metrics = realisation_metrics(fake)["seat_x"]
    orders = metrics[OrderBase.ROLLER_PASS]
    assert orders[2] == pytest.approx(0.5 * _dh5980_gain(3 * x), rel=0.01)
    assert max(orders[0], orders[1], orders[3], orders[4]) < 0.01
    assert metrics["rms"] == pytest.approx(0.5 * _dh5980_gain(3 * x) / math.sqrt(2), rel=0.01)


def test_point_statistics_over_seeds():
    stats = point_statistics(RigParameters(), 5000.0, 20.0, 30.0, seeds=(0, 1, 2), duration_s=5.0)
    seat, disc = stats.sensors["seat_x"], stats.sensors["disc_y"]
    assert seat.peak_mps2.n == 3 and seat.peak_mps2.sd > 0.0
    assert seat.peak_mps2.mean != pytest.approx(disc.peak_mps2.mean, rel=0.05)   # Y is not X
    assert len(seat.orders_mps2[OrderBase.ROTATION]) == 5


def test_point_statistics_needs_two_seeds():
    with pytest.raises(PaperError, match="need >= 2 seeds"):
        point_statistics(RigParameters(), 5000.0, 20.0, 30.0, seeds=(0,), duration_s=5.0)


def test_the_stored_factor_is_its_refit_on_fig17b():
    assert profile_parameters("paper").structure.bearing_path_factor == BEARING_PATH_FACTOR_PAPER
    assert BEARING_PATH_FACTOR_PAPER == pytest.approx(fit_bearing_path_factor(workers=2), rel=1e-9)


@pytest.fixture(scope="module")
def paper_profile_points():
    """The paper profile at Fig. 13's three interferences (2 seeds of 10 s: the disagreements below are
    many sd wide)."""
    rig = profile_parameters("paper")
    return {um: point_statistics(rig, 5000.0, 20.0, um, seeds=(0, 1), duration_s=10.0, workers=2)
            for um in (25.0, 30.0, 35.0)}


def test_the_geometric_tones_are_phase_locked_across_chipping_seeds(paper_profile_points):
    """Only the chipping changes with the seed: the paper profile's 3X (waviness) has the same phase in every
    record, so the modulus of the mean complex amplitude equals the mean modulus (a random phase would shrink it
    by 1/sqrt(2) at 2 seeds), and it is a tone under the coherent rule."""
    for point in paper_profile_points.values():
        seat = point.sensors["seat_x"]
        third = seat.coherent_mps2[OrderBase.ROLLER_PASS][2]
        assert third.coherent_mps2 == pytest.approx(seat.orders_mps2[OrderBase.ROLLER_PASS][2].mean, rel=0.05)
        assert seat.is_tone(OrderBase.ROLLER_PASS, 3) and third.record_s == 8.0


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "Fig. 13b: the paper's 3X dips at the optimum, 0.494 -> 0.452 -> 0.497 m/s² over 25/30/35 um (30 um lies "
    "0.0435 below the mean of the others); the paper profile, fitted on 0.484 at 30 um, gives 0.484 at all three "
    "(the same seeds at every fit: the dip is < 1e-3): at 25-35 um every roller is loaded and the rock contact "
    "(8.3e6 N/m) rather than the pair (4.1e9 N/m) sets the path, so the fit does not move the orders"))
def test_the_paper_profile_reproduces_the_interference_dip_at_3x(paper_profile_points):
    third = {um: p.sensors["seat_x"].orders_mps2[OrderBase.ROLLER_PASS][2].mean for um, p in paper_profile_points.items()}
    dip = third[30.0] - 0.5 * (third[25.0] + third[35.0])
    assert dip == pytest.approx(0.452 - 0.5 * (0.494 + 0.497), abs=0.01)


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "Fig. 13a: the paper's peak is 2.46-2.69 m/s²; the paper profile's bearing-path factor (x1072) that lifts 3X to "
    "0.484 lifts 5X (18.9 Hz, on the assumed 18 Hz cutterhead mode) to ~3.2 m/s² and the peak to ~8.4 m/s²"))
def test_the_paper_profile_peak_is_the_papers(paper_profile_points):
    for um, point in paper_profile_points.items():
        assert point.sensors["seat_x"].peak_mps2.contains({25.0: 2.69, 30.0: 2.46, 35.0: 2.58}[um])


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "Fig. 17b: the experiment's 3X is 0.484 m/s²; the physical profile's cone waviness (0.033 um at 3Z±1 lobes, "
    "assumed) through the rock contact gives a 3X tone of ~5e-4 m/s² (chipping off), under the chipping noise at "
    "that bin: ~0.03 m/s² rms in one 18 s record, the spectrum peak there reading ~0.045"))
def test_the_physical_profile_reaches_the_experiments_3x():
    point = point_statistics(RigParameters(), 5000.0, 20.0, 30.0, seeds=(0, 1), duration_s=10.0)
    assert point.sensors["seat_x"].orders_mps2[OrderBase.ROLLER_PASS][2].contains(0.484)

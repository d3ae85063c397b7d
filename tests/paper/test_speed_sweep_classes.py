"""The speed sweep's measured-signal class (Fig. 12): noise is not chaos, a noisy tone is periodic."""

from __future__ import annotations

import numpy as np
import pytest

import tbm_rig_ros.analysis.hold_signals as hs
from analysis.paper_bag_factory import BagSpec, Step, plc_states, write_bag
from tbm_rig_ros.analysis.hold_signals import HoldSignal, OrderBase
from tbm_rig_ros.paper.report import build_paper_report
from tbm_rig_ros.paper.rows import PaperRow
from tbm_rig_ros.paper.speed_sweep import stability_of

FS_HZ = 5000.0
SPEED_RPM = 20.0
DURATION_S = 12.0
X_TOPIC = "/rig/sensors/dh5980_x/accel"


def _signal(x: np.ndarray) -> HoldSignal:
    return HoldSignal(hs.paper_filter(x), FS_HZ, (0, int(DURATION_S * 1e9)), 0)


def test_filtered_noise_is_indistinguishable_from_noise_not_chaotic():
    x = np.random.default_rng(0).normal(size=int(DURATION_S * FS_HZ))
    result = stability_of(_signal(x), SPEED_RPM)
    assert result.lyapunov_per_s is not None and result.lyapunov_per_s > 0.05   # the exponent alone says chaos
    assert result.surrogate is not None and not result.surrogate.rejects
    assert result.motion == "indistinguishable from noise"


def test_roller_pass_tone_with_10_percent_noise_is_period_1():
    t = np.arange(int(DURATION_S * FS_HZ)) / FS_HZ
    f_hz = 3 * OrderBase.ROLLER_PASS.frequency_hz(SPEED_RPM)      # 3X: repeats every roller pass
    x = np.sin(2 * np.pi * f_hz * t) + 0.1 * np.random.default_rng(1).normal(size=t.size)
    result = stability_of(_signal(x), SPEED_RPM)
    assert result.motion == "periodic"
    assert result.section_points == 1


# -- the emulator's own signal: the replayed model through the sweep's pipeline ----------------------

SWEEP_STEPS_RPM = (10.0, 30.0)
HOLD_S = 10.0


@pytest.fixture(scope="module")
def emulated_classes(tmp_path_factory) -> dict[float, PaperRow]:
    """The report's model column of a sweep bag at 10 and 30 rpm (5000 N, 30 µm): the model that makes
    the emulator's signals, replayed with chipping (at the bag's 5 kHz accelerometer rate), through the
    measured signal's pipeline."""
    steps = [Step(2, 0, 10, 30)] + [Step(HOLD_S, 5000, s, 30) for s in SWEEP_STEPS_RPM] + [Step(2, 0, 0, 30)]
    n = int(sum(s.duration_s for s in steps) * FS_HZ)
    accel = np.random.default_rng(2).normal(size=n)
    root = tmp_path_factory.mktemp("sweep")
    bag = write_bag(root / "sweep", BagSpec(plc=plc_states(steps), accel={X_TOPIC: ("seat_x", FS_HZ, accel)}))
    report = build_paper_report([bag], root / "out")
    rows = [r for r in report.rows if r.quantity == f"{X_TOPIC} motion class"]
    return {float(r.operating_point.split(", ")[1].split()[0]): r for r in rows}


def test_the_emulated_signal_is_noise_not_chaos(emulated_classes):
    # before the surrogate test: "chaotic" at every speed (Rosenstein 87-97 1/s on chipping noise)
    assert {s: r.model for s, r in emulated_classes.items()} == {10.0: "indistinguishable from noise",
                                                                 30.0: "indistinguishable from noise"}
    assert emulated_classes[10.0].measured == "indistinguishable from noise"   # the bag's white noise


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "the paper's Fig. 12 reads chaos at 30 rpm; the emulated signal's Rosenstein exponent is positive, but "
    "its nonlinear prediction error is not below its 19 IAAFT surrogates': indistinguishable from noise"))
def test_the_emulated_signal_is_chaotic_at_30_rpm_as_the_paper_says(emulated_classes):
    row = emulated_classes[30.0]
    assert row.paper == "chaotic"
    assert row.model == row.paper

"""The replay's fast path gives what the step-by-step model gives: `RigModel.steps` (a block of
steps, the light model's filters over the whole block) against `RigModel.step` one at a time, and
the replay's block band filter against `dh5980_band` of the whole channel."""

from __future__ import annotations

import numpy as np
import pytest

import tbm_rig_ros.analysis.replay as rp
from tbm_rig_ros.model import OperatingPoint, RigModel, RigParameters

FS = 20_000.0
RTOL = 1e-12

# (thrust N, speed rpm, interference um, duration s): idle, ramp, a zero-length step, a hold, a
# speed change, standstill under load, a step shorter than a sample, unloaded rolling
SCHEDULE = [(0.0, 0.0, 30.0, 0.05), (2000.0, 10.0, 30.0, 0.05), (4000.0, 20.0, 30.0, 0.0),
            (5000.0, 20.0, 30.0, 0.1), (5000.0, 20.0, 30.0, 0.1), (5000.0, 30.0, 30.0, 0.07),
            (5000.0, 0.0, 30.0, 0.05), (5000.0, 20.0, 30.0, 0.00003), (0.0, 20.0, 30.0, 0.05),
            (3000.0, 25.0, 10.0, 0.123)]


def _one_by_one(model: RigModel) -> tuple[list, np.ndarray, np.ndarray]:
    results = [model.step(OperatingPoint(radial_load_n=f, speed_rpm=n, interference_um=i), d) for f, n, i, d in SCHEDULE]
    return ([r.snapshot for r in results], np.concatenate([r.seat_x_mps2 for r in results]),
            np.concatenate([r.disc_y_mps2 for r in results]))


@pytest.mark.parametrize("cut", [1, 3, len(SCHEDULE)])
def test_blocks_of_steps_give_the_samples_and_states_of_single_steps(cut):
    params = RigParameters(sample_rate_hz=FS, seed=3)
    snaps, seat, disc = _one_by_one(RigModel(params))
    model = RigModel(params)
    blocks = [model.steps([OperatingPoint(radial_load_n=f, speed_rpm=n, interference_um=i) for f, n, i, _ in SCHEDULE[lo:lo + cut]],
                          [d for *_, d in SCHEDULE[lo:lo + cut]]) for lo in range(0, len(SCHEDULE), cut)]
    assert [b.first_sample_index for b in blocks][0] == 0
    assert [s for b in blocks for s in b.snapshots] == snaps
    np.testing.assert_allclose(np.concatenate([b.seat_x_mps2 for b in blocks]), seat, rtol=RTOL, atol=0)
    np.testing.assert_allclose(np.concatenate([b.disc_y_mps2 for b in blocks]), disc, rtol=RTOL, atol=0)
    assert seat.size == round(sum(d for *_, d in SCHEDULE) * FS) and np.abs(seat).max() > 0


def test_blocks_without_vibration_give_the_states_and_no_samples():
    params = RigParameters(sample_rate_hz=FS)
    snaps, _, _ = _one_by_one(RigModel(params, vibration=False))
    block = RigModel(params, vibration=False).steps([OperatingPoint(radial_load_n=f, speed_rpm=n, interference_um=i) for f, n, i, _ in SCHEDULE],
                                                   [d for *_, d in SCHEDULE])
    assert list(block.snapshots) == snaps and block.seat_x_mps2.size == 0


def test_the_block_band_filter_is_the_dh5980_band_of_the_whole_channel():
    signal = np.random.default_rng(5).normal(size=30_001)
    band = rp.BandFilter(FS)
    pieces = np.concatenate([band(signal[a:b]) for a, b in ((0, 7), (7, 7), (7, 12_345), (12_345, 30_001))])
    np.testing.assert_allclose(pieces, rp.dh5980_band(signal, FS, FS), rtol=RTOL, atol=1e-15)


def test_blocks_cover_every_step_once_and_bound_the_samples(monkeypatch):
    monkeypatch.setattr(rp, "BLOCK_SAMPLES", 1000)
    durations = np.array([0.01] * 30 + [1.0] + [0.0] * 5 + [0.02] * 7)   # 200 samples, a gap, empty steps
    blocks = rp._blocks(durations, FS)
    assert [lo for lo, _ in blocks] == [0] + [hi for _, hi in blocks[:-1]] and blocks[-1][1] == durations.size
    assert all(durations[lo:hi - 1].sum() * FS < 1000 for lo, hi in blocks)

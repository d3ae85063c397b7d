"""Replays in worker processes give exactly what the calling process gives (the committed sample bag)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import tbm_rig_ros.analysis.replay as rp
from tbm_rig_ros.analysis import replay_pool as pool
from tbm_rig_ros.analysis.recorded import load_run
from tbm_rig_ros.model import ModelInputError

SAMPLE_BAG = Path(__file__).parents[2] / "bags" / "sample" / "bag"
RTOL = 1e-12


@pytest.fixture(scope="module")
def requests():
    run = load_run(SAMPLE_BAG)
    params = rp.run_parameters(run, rp.accel_rate_hz(run))
    until = int(run.plc.stamps_ns[120])      # 120 of the 370 steps: the start, ramp and part of the hold
    return [pool.request(run, params, until, v, vibration=True, dynamics=rp.uses_dynamics(run))
            for v in (rp.AS_RECORDED, rp.WITHOUT_FIT_AND_THERMAL)]


def test_a_request_carries_no_accelerometer_blocks(requests):
    assert all(r.run.accel == {} and r.run.bearing is None and r.steps == 370 for r in requests)


def test_workers_give_the_replays_of_one_process(requests, monkeypatch):
    alone = pool.replay_all(requests, workers=1)
    monkeypatch.setattr(pool, "PARALLEL_MIN_STEPS", 0)        # force the worker processes
    parallel = pool.replay_all(requests, workers=2)
    for a, p in zip(alone, parallel, strict=True):
        assert a.variant == p.variant and a.start_ns == p.start_ns
        assert np.array_equal(a.stamps_ns, p.stamps_ns)
        for node, temps in a.temperatures_c.items():
            np.testing.assert_allclose(p.temperatures_c[node], temps, rtol=RTOL, atol=0)
        np.testing.assert_allclose(p.seat_x_mps2, a.seat_x_mps2, rtol=RTOL, atol=0)
        np.testing.assert_allclose(p.disc_y_mps2, a.disc_y_mps2, rtol=RTOL, atol=0)
    assert alone[0].seat_x_mps2.size > 0
    assert not np.array_equal(alone[0].temperatures_c["shaft"], alone[1].temperatures_c["shaft"]) or \
        not np.array_equal(alone[0].seat_x_mps2, alone[1].seat_x_mps2)


def test_a_short_batch_stays_in_process(requests, monkeypatch):
    monkeypatch.setattr(pool, "ProcessPoolExecutor", None)     # would fail if a pool were started
    assert sum(r.steps for r in requests) < pool.PARALLEL_MIN_STEPS
    assert len(pool.replay_all(requests)) == 2


def test_a_refused_replay_raises_in_the_caller(requests):
    bad = pool.ReplayRequest(requests[0].run, requests[0].params, requests[0].until_ns, rp.ReplayVariant(
        "bad", interference_um=1e3), vibration=False)
    with pytest.raises(ModelInputError, match="interference_um"):
        pool.replay_all([bad, requests[0]], workers=1)


def test_workers_must_be_positive(requests):
    with pytest.raises(ValueError, match="workers must be >= 1, got 0"):
        pool.replay_all(requests, workers=0)

"""A long replay on two cores (issue 17): the state stepped here and the vibration in a worker
give the very numbers of the serial loop, for the light and the dynamics model; a worker's error
or death is raised here, and the worker never outlives its pipeline."""

from __future__ import annotations

import os

import numpy as np
import pytest

import tbm_rig_ros.analysis.replay as rp
from analysis.paper_bag_factory import BagSpec, Step, plc_states, write_bag
from tbm_rig_ros.analysis.recorded import load_run
from tbm_rig_ros.analysis.replay_pipeline import (PIPELINE_MIN_MEMORY_MB, PIPELINE_MIN_STEPS, Pipeline,
                                                  PipelineError, pipeline_workers)
from tbm_rig_ros.model import OperatingPoint, RigModel, RigParameters

FS = 5000.0
S = 1_000_000_000


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """30 s of PLC history (a ramp, a hold, a speed change) and a probe: 600 steps."""
    steps = [Step(2, 0, 0), Step(10, 5000, 20), Step(10, 5000, 30), Step(8, 3000, 25)]
    bag = write_bag(tmp_path_factory.mktemp("pipe") / "bag",
                    BagSpec(plc=plc_states(steps), probe=[(i * S, 21.0) for i in range(30)]))
    return load_run(bag)


@pytest.mark.parametrize("dynamics", [False, True], ids=["light", "dynamics"])
def test_the_pipelined_replay_gives_the_serial_numbers(run, dynamics):
    params = RigParameters(sample_rate_hz=FS, seed=1)
    window = (int(run.plc.stamps_ns[0]) + 3 * S, int(run.plc.stamps_ns[-1]) - S)
    serial, want = rp.replay_moments(run, params, window, dynamics=dynamics, workers=1)
    piped, got = rp.replay_moments(run, params, window, dynamics=dynamics, workers=2)
    assert got == want and all(m.count > 0.8 * (window[1] - window[0]) / S * FS for m in got.values())
    np.testing.assert_array_equal(piped.stamps_ns, serial.stamps_ns)
    for node in rp.NODES:
        np.testing.assert_array_equal(piped.temperatures_c[node], serial.temperatures_c[node])


def test_long_histories_take_two_workers_and_short_ones_or_small_budgets_one():
    two = 2 if (os.cpu_count() or 1) >= 2 else 1
    assert pipeline_workers(PIPELINE_MIN_STEPS - 1) == 1
    assert pipeline_workers(PIPELINE_MIN_STEPS) == two
    assert pipeline_workers(10**6, PIPELINE_MIN_MEMORY_MB) == two
    assert pipeline_workers(10**6, PIPELINE_MIN_MEMORY_MB - 1) == 1


class _FailsAt:
    """A take that raises (or kills its process) at its n-th block."""

    def __init__(self, n: int, kill: bool = False) -> None:
        self.n, self.kill, self.seen = n, kill, 0

    def __call__(self, block) -> None:
        self.seen += 1
        if self.seen == self.n:
            if self.kill:
                os._exit(7)
            raise ValueError(f"block {self.n} refused")


def _states(n: int):
    model = RigModel(RigParameters(sample_rate_hz=FS))
    return model, [model.advance_steps([OperatingPoint(radial_load_n=4000.0, speed_rpm=20.0, interference_um=30.0)] * 4, [0.05] * 4) for _ in range(n)]


def test_an_error_in_the_worker_is_raised_here():
    model, blocks = _states(40)
    with Pipeline(model.params, False, _FailsAt(20)) as pipe, pytest.raises(ValueError, match="block 20 refused"):
        for block in blocks:
            pipe.send(block)
        pipe.finish()


def test_a_worker_that_dies_is_an_error_not_a_hang():
    model, blocks = _states(40)
    with Pipeline(model.params, False, _FailsAt(3, kill=True)) as pipe, \
            pytest.raises(PipelineError, match="exited with code 7"):
        for block in blocks:
            pipe.send(block)
        pipe.finish()


def test_the_worker_is_stopped_when_the_caller_fails():
    model, blocks = _states(2)
    pipe = Pipeline(model.params, False, _FailsAt(10**6))
    with pytest.raises(KeyboardInterrupt), pipe:
        pipe.send(blocks[0])
        raise KeyboardInterrupt
    assert not pipe._process.is_alive() and pipe._process.exitcode is not None

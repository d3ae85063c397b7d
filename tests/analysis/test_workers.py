"""The package's one worker-pool helper (`analysis.workers`): spawned processes, results in order,
one pool kept across batches, a job's error raised here."""

from __future__ import annotations

import os
import time
from pathlib import Path

import pytest

from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.workers import WorkerPool, context, parallel_map, pool_for
from waiting import wait_until

STATE = {"value": "as imported"}
"""Changed by a test in this process: a spawned worker imports this module afresh and sees the
import's value; a forked one would see the change."""


def _state(_job: int) -> str:
    return STATE["value"]


def _pid(_job: int) -> int:
    return os.getpid()


MARKERS = "TBM_TEST_WORKER_MARKERS"  # a directory the pool's workers see (spawned: by the environment)


def _square_late_first(x: int) -> int:
    """x²; job 0 finishes only once job 1 has (a condition, with a timeout), so it finishes last."""
    markers = Path(os.environ[MARKERS])
    if x == 0:
        wait_until((markers / "done-1").exists, 30.0, "job 1's marker", poll=lambda: time.sleep(0.01))
    else:
        (markers / f"done-{x}").touch()
    return x * x


def _refuse(x: int) -> int:
    if x == 1:
        raise ValueError(f"job {x} refused")
    return x


def test_the_context_spawns():
    assert context().get_start_method() == "spawn"


def test_a_worker_inherits_nothing_of_this_process(monkeypatch):
    monkeypatch.setitem(STATE, "value", "changed here")
    with WorkerPool(2) as pool:
        assert pool.map(_state, [0, 1]) == ["as imported", "as imported"]


def test_one_worker_runs_here_without_a_process():
    with WorkerPool(1) as pool:
        assert pool.map(_pid, [0, 1, 2]) == [os.getpid()] * 3


@pytest.fixture(scope="module")
def pool(tmp_path_factory):
    """Two spawned workers shared by the tests below (each start costs seconds: the imports), told
    where the jobs leave their markers before they start."""
    with pytest.MonkeyPatch.context() as env:
        env.setenv(MARKERS, str(tmp_path_factory.mktemp("markers")))
        with WorkerPool(2) as shared:
            yield shared


def test_results_keep_the_jobs_order_whatever_finishes_first(pool):
    assert pool.map(_square_late_first, [0, 1, 2, 3]) == [0, 1, 4, 9]
    assert sorted(pool.completed(_square_late_first, [0, 1, 2])) == [(0, 0), (1, 1), (2, 4)]


def test_one_pool_serves_every_batch(pool):
    pids = {pid for _ in range(3) for pid in pool.map(_pid, [0, 1])}
    assert os.getpid() not in pids and 1 <= len(pids) <= 2


def test_a_jobs_error_is_raised_here(pool):
    with pytest.raises(ValueError, match="job 1 refused"):
        pool.map(_refuse, [0, 1, 2])


def test_parallel_map_in_an_open_pool_or_here(pool):
    assert parallel_map(_square_late_first, [3, 2, 1], pool) == [9, 4, 1]
    assert parallel_map(_pid, [0, 1], 1) == [os.getpid()] * 2
    assert parallel_map(_pid, [0], 2) == [os.getpid()]     # one job: no process started for it
    assert parallel_map(_square_late_first, [], 2) == []


def test_a_pool_runs_from_its_first_batch_of_two_until_closed():
    pool = WorkerPool(2)
    pool.map(_pid, [0])                      # one job: here, no process
    assert not pool.running
    pool.map(_pid, [0, 1])
    assert pool.running
    pool.close()
    assert not pool.running


def test_pool_for_lends_a_shared_pool_of_the_size_asked_and_makes_others(pool):
    with pool_for(2, pool) as lent:
        assert lent is pool
    assert os.getpid() not in pool.map(_pid, [0, 1]) and pool.running   # left open: still its processes
    with pool_for(1, pool) as own:
        assert own is not pool and own.workers == 1
    with pool_for(2) as new:
        assert new is not pool and new.workers == 2


@pytest.mark.parametrize("workers", [0, -1, 1.5, True])
def test_a_pool_needs_at_least_one_worker(workers):
    with pytest.raises(AnalysisError, match=r"workers: expected an integer >= 1, got " + repr(workers)):
        WorkerPool(workers)

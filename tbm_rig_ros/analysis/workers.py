"""Worker processes, started one way for the whole package.

Every process of the package that runs Python work beside this one comes from here: the many-bags
summary (`paper.report`), the report's model replays (`paper.replays`), the chipping seeds
(`paper.dynamics_stats.parallel_map`) and the replay's vibration worker (`analysis.replay_pipeline`).
They start by `START_METHOD`, ``spawn``: a fresh interpreter that inherits no thread, lock or open
file of this one. A ``fork`` of a process that holds threads (rclpy's executor in a node, a
thread-pool in numpy or numba) can deadlock in the child, and it would inherit the open bags and
the accelerometer spill files; ``forkserver`` forks a clean server instead, but that server is a
second long-lived process with state of its own, started from whatever this process had imported.

A worker's start costs its imports: 7-9 s for a pool of two under a load of 4-6 on the shared 2-core
machine, against 0.5 s by fork (measured, issue 25). So a caller with several batches keeps one
`WorkerPool` open across them (`paper.model_dynamics`, `paper.dynamics_grid`), and a batch of one
job, or a pool of one worker, runs here without a process.
"""

from __future__ import annotations

import contextlib
import multiprocessing
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from multiprocessing.context import BaseContext
from typing import Callable, ContextManager, Iterator, Sequence, TypeVar

from tbm_rig_ros.analysis.errors import AnalysisError

J = TypeVar("J")
R = TypeVar("R")
START_METHOD = "spawn"


def context() -> BaseContext:
    """The multiprocessing context every worker of the package starts from."""
    return multiprocessing.get_context(START_METHOD)


class WorkerPool:
    """Up to `workers` processes (started on the first batch of two or more jobs, kept for the
    next ones); `workers` 1: every batch here, in order. A context manager (`close` on exit)."""

    def __init__(self, workers: int) -> None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise AnalysisError(f"workers: expected an integer >= 1, got {workers!r}")
        self.workers = workers
        self._pool: ProcessPoolExecutor | None = None

    @property
    def running(self) -> bool:
        """Its processes have started (a batch of two or more jobs ran) and not yet been closed."""
        return self._pool is not None

    def completed(self, function: Callable[[J], R], jobs: Sequence[J]) -> Iterator[tuple[int, R]]:
        """(index in `jobs`, `function(job)`) for every job as it finishes; a job's error is
        raised when its turn comes."""
        if self.workers == 1 or len(jobs) < 2:
            for k, j in enumerate(jobs):
                yield k, function(j)
            return
        if self._pool is None:
            self._pool = ProcessPoolExecutor(max_workers=self.workers, mp_context=context())
        futures: dict[Future[R], int] = {self._pool.submit(function, j): k for k, j in enumerate(jobs)}
        try:
            for future in as_completed(futures):
                yield futures[future], future.result()
        finally:
            for future in futures:
                future.cancel()

    def map(self, function: Callable[[J], R], jobs: Sequence[J]) -> list[R]:
        """``[function(j) for j in jobs]``: the same results in the same order."""
        done = dict(self.completed(function, jobs))
        return [done[k] for k in range(len(jobs))]

    def close(self) -> None:
        """Stop the processes (idempotent): they finish their running job first."""
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def __enter__(self) -> WorkerPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def parallel_map(function: Callable[[J], R], jobs: Sequence[J], workers: int | WorkerPool) -> list[R]:
    """``[function(j) for j in jobs]`` (same results, same order) in `workers`: an open pool, or a
    number of processes for this batch alone (never more than the jobs)."""
    if isinstance(workers, WorkerPool):
        return workers.map(function, jobs)
    with WorkerPool(max(1, min(workers, len(jobs)))) as pool:
        return pool.map(function, jobs)


def pool_for(workers: int, shared: WorkerPool | None = None) -> ContextManager[WorkerPool]:
    """`shared` (an open pool, left open) when it has `workers` processes, else a pool of `workers`
    of its own for the ``with`` block: one caller's pool serves the batches of another."""
    if shared is not None and shared.workers == workers:
        return contextlib.nullcontext(shared)
    return WorkerPool(workers)

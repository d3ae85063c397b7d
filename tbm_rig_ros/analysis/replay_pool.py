"""Independent model replays (variants, several bags) on both cores.

A replay is a serial loop over the PLC history (`replay.replay`), but replays of different variants
or bags share nothing: `replay_all` runs them in up to `default_workers()` worker processes
(`forkserver` start: no fork of a parent that may hold threads or open bag files). A request
carries the run without its accelerometer blocks and bearing states (`lean_run`: the replay reads
the PLC history, the first probe reading and the custom data only), and a worker returns the
`ModelReplay` (its arrays, no open file). Batches shorter than `PARALLEL_MIN_STEPS` in all run in
the calling process: there a worker's start-up costs more than it saves.
"""

from __future__ import annotations

import dataclasses
import multiprocessing
import os
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

from tbm_rig_ros.analysis.recorded import RecordedRun
from tbm_rig_ros.analysis.replay import AS_RECORDED, ModelReplay, ReplayVariant, replay
from tbm_rig_ros.model import RigParameters

PARALLEL_MIN_STEPS = 10_000
"""Below this many PLC steps in all, one process. Measured on the shared 2-core machine (issue 17):
a forkserver pool of 2 took 3.4-5.3 s (median 4.8 s) to start and import the model; two replays of
S steps in all save about S/2 steps of ~1 ms (light model, 20 kHz, 2000 samples a step), even at
S ~ 10 k. The committed sample bag has 370 steps: it stays in-process."""


@dataclass(frozen=True)
class ReplayRequest:
    """The arguments of one `replay.replay` call."""

    run: RecordedRun
    params: RigParameters
    until_ns: int
    variant: ReplayVariant = AS_RECORDED
    vibration: bool = True
    dynamics: bool = False
    ambient_c: float | None = None

    @property
    def steps(self) -> int:
        return 0 if self.run.plc is None else int(self.run.plc.stamps_ns.size)


def lean_run(run: RecordedRun) -> RecordedRun:
    """The run without what a replay does not read (accelerometer blocks on disk, bearing states)."""
    return dataclasses.replace(run, accel={}, bearing=None)


def request(run: RecordedRun, params: RigParameters, until_ns: int, variant: ReplayVariant = AS_RECORDED,
            vibration: bool = True, dynamics: bool = False, ambient_c: float | None = None) -> ReplayRequest:
    return ReplayRequest(lean_run(run), params, until_ns, variant, vibration, dynamics, ambient_c)


def default_workers() -> int:
    return min(2, os.cpu_count() or 1)


def replay_all(requests: list[ReplayRequest], workers: int | None = None) -> list[ModelReplay]:
    """`[replay(...) for each request]`, in the requests' order, in `workers` processes (default
    `default_workers()`; one process below `PARALLEL_MIN_STEPS` steps in all). The first error of
    a replay (e.g. `ModelInputError`) is raised here."""
    workers = default_workers() if workers is None else workers
    if workers < 1:
        raise ValueError(f"workers must be >= 1, got {workers}")
    if workers == 1 or len(requests) < 2 or sum(r.steps for r in requests) < PARALLEL_MIN_STEPS:
        return [_one(r) for r in requests]
    context = multiprocessing.get_context("forkserver")
    with ProcessPoolExecutor(max_workers=min(workers, len(requests)), mp_context=context) as pool:
        return list(pool.map(_one, requests))


def _one(r: ReplayRequest) -> ModelReplay:
    return replay(r.run, r.params, r.until_ns, r.variant, vibration=r.vibration, dynamics=r.dynamics,
                  ambient_c=r.ambient_c)

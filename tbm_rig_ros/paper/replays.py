"""The report's model replays, all at once on both cores.

A replay steps the rig model through a bag's PLC history (`analysis.replay.replay`); the report
needs five of them for the paper's three bags (temperature with and without the fit, vibration as
recorded and without fit and thermal displacement, the sweep as recorded), each a serial loop of
tens of thousands of model steps and independent of the others. They run as one batch in
`workers` processes (`analysis.workers`); a worker gets the bag's run without its accelerometer blocks (the replay
reads the PLC history and the first probe reading only).

A replay whose vibration would not fit the memory budget (issue 17: an hour at 20 kHz is 576 MB
per mount) is a job with `StreamedHolds`: the worker keeps no vibration but each hold window's
in-band samples, spilled to a temporary file (`streaming.Float64Spill`), and returns only the
small per-hold results (`HoldReplay`), computed in the worker as the measured ones are.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

import tbm_rig_ros.analysis.hold_signals as hs
import tbm_rig_ros.analysis.replay as rp
from tbm_rig_ros.analysis.holds import Hold
from tbm_rig_ros.analysis.recorded import RecordedRun
from tbm_rig_ros.analysis.replay import ModelReplay, ReplayVariant, replay
from tbm_rig_ros.analysis.streaming import Float64Spill, MemoryBudget
from tbm_rig_ros.analysis.workers import WorkerPool, parallel_map
from tbm_rig_ros.model import ModelInputError, RigParameters
from tbm_rig_ros.paper.hold_results import HoldResult, summarise
from tbm_rig_ros.sensors import Dh5980, Dh5980Config

PARALLEL_MIN_STEPS = 20_000  # below this many model steps in all, one process: a worker's start-up
                             # (imports, ~1-2 s) costs more than it saves


@dataclass(frozen=True)
class StreamedHolds:
    """What a streamed replay reduces its vibration to: these holds (index in the bag's holds,
    hold) at these mounts, with the stability analysis at `stability_mount`."""

    holds: tuple[tuple[int, Hold], ...]
    mounts: tuple[str, ...]
    stability_mount: str | None
    bases: tuple[hs.OrderBase, ...]
    budget: MemoryBudget


@dataclass(frozen=True)
class ReplayJob:
    key: tuple[str, str]          # (bag name, report section)
    run: RecordedRun
    params: RigParameters
    until_ns: int
    variant: ReplayVariant
    vibration: bool
    dynamics: bool = False
    streamed: StreamedHolds | None = None   # None: the whole replay comes back (`ModelReplay`)


@dataclass(frozen=True)
class ReplayFailure:
    """The model refused the replay's input (`ModelInputError`): the report names it."""

    message: str


@dataclass(frozen=True)
class HoldReplay:
    """A streamed replay: (hold index, mount) → the hold's result (None: no samples in the window)."""

    variant: ReplayVariant
    results: dict[tuple[int, str], HoldResult | None]


def job(key: tuple[str, str], run: RecordedRun, params: RigParameters, until_ns: int,
        variant: ReplayVariant, vibration: bool, dynamics: bool = False,
        streamed: StreamedHolds | None = None) -> ReplayJob:
    lean = dataclasses.replace(run, accel={}, bearing=None)
    return ReplayJob(key, lean, params, until_ns, variant, vibration, dynamics, streamed)


def vibration_samples(j: ReplayJob) -> int:
    """Samples per mount the replay's whole vibration would hold."""
    return int((j.until_ns - int(j.run.plc.stamps_ns[0])) / 1e9 * j.params.sample_rate_hz) if j.vibration else 0


def run_replays(jobs: list[ReplayJob], workers: int | WorkerPool
                ) -> dict[tuple[str, str], dict[str, ModelReplay | HoldReplay | ReplayFailure]]:
    """key → {variant label → replay or failure}, in the jobs' order, in `workers` processes or an
    open pool (here, in one process, for short histories: `PARALLEL_MIN_STEPS`)."""
    out: dict[tuple[str, str], dict[str, ModelReplay | HoldReplay | ReplayFailure]] = {}
    steps = sum(j.run.plc.stamps_ns.size for j in jobs)
    for j, result in zip(jobs, parallel_map(_one, jobs, workers if steps >= PARALLEL_MIN_STEPS else 1)):
        out.setdefault(j.key, {})[j.variant.label] = result
    return out


def _one(j: ReplayJob) -> ModelReplay | HoldReplay | ReplayFailure:
    try:
        if j.streamed is not None:
            return _streamed(j, j.streamed)
        return replay(j.run, j.params, j.until_ns, j.variant, vibration=j.vibration, dynamics=j.dynamics)
    except ModelInputError as exc:
        return ReplayFailure(str(exc))


def _streamed(j: ReplayJob, spec: StreamedHolds) -> HoldReplay:
    """The replay with each hold window's in-band samples spilled, then reduced hold by hold."""
    fs = j.params.sample_rate_hz
    start_ns = int(j.run.plc.stamps_ns[0])
    windows = {i: hs.window_of(h) for i, h in spec.holds}
    bands = {m: Dh5980(Dh5980Config(source_rate_hz=fs, sample_rate_hz=fs, gain_error_limit=0.0, noise_rms_mps2=0.0))
             for m in spec.mounts}
    spills = {(i, m): Float64Spill() for i in windows for m in spec.mounts}

    def take(result) -> None:
        t_ns = start_ns + ((result.first_sample_index + np.arange(result.seat_x_mps2.size)) * 1e9 / fs).astype(np.int64)
        for mount in spec.mounts:
            channel = result.seat_x_mps2 if mount == "seat_x" else result.disc_y_mps2
            band = bands[mount].measure(np.asarray(channel, dtype=float))[0]   # the filter's state carried
            for i, (a, b) in windows.items():
                spills[(i, mount)].append(band[(t_ns >= a) & (t_ns < b)])

    try:
        # replay's own loop (the vibration of each block handed to `take`), the one `replay_moments` uses
        rp.step_through(j.run, j.params, j.until_ns, take, j.variant, dynamics=j.dynamics)
        holds = dict(spec.holds)
        return HoldReplay(j.variant, {(i, m): _reduced(spill, holds[i], windows[i], fs, spec, m)
                                      for (i, m), spill in spills.items()})
    finally:
        for spill in spills.values():
            spill.close()


def _reduced(spill: Float64Spill, hold: Hold, window: tuple[int, int], fs: float, spec: StreamedHolds,
             mount: str) -> HoldResult | None:
    if spill.count < 3 * hs.FILTER_WINDOW_SAMPLES:
        return None
    source = hs.HoldSource(spill.count, fs, window, 0, spill.chunks)
    load = lambda: hs.HoldSignal(hs.paper_filter(next(spill.chunks(spill.count))), fs, window, 0)  # noqa: E731
    return summarise(source, load, hold.speed_rpm, spec.bases, spec.budget, mount == spec.stability_mount)

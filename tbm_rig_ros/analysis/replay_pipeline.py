"""One long replay on two cores: its steps' state here, their vibration in a worker process.

A replay is a serial loop, but its two halves depend on each other one way only: each step's
thermal and quasi-static state (`RigModel.advance_steps`: about 30 % of a light-model step)
gives the inputs of its vibration (`RigVibration.block`, then the replay's `take`: band filter
and running statistics, the other 70 %), and nothing flows back. So this process steps the state
and sends each block's segments to a worker that owns a `RigVibration` made from the same
parameters (the same draws: the samples are the very ones of the serial loop) and hands every
block to `take`, which it returns at the end. At most `IN_FLIGHT` messages of
`BLOCKS_PER_MESSAGE` blocks wait in the queue, so memory stays flat.

The worker is started as every worker of the package is (`analysis.workers`: `spawn`, never a
fork of a process that may hold threads or open bags) and is stopped whatever happens here (an exception, Ctrl-C): `Pipeline.close`. An error in
the worker is raised here.
"""

from __future__ import annotations

import multiprocessing
import os
import queue
from typing import Any, Callable

import tbm_rig_ros.analysis.workers as workers
from tbm_rig_ros.errors import RigError
from tbm_rig_ros.model import RigParameters, RigVibration, StateBlock
from tbm_rig_ros.model.rig import BlockResult

BLOCKS_PER_MESSAGE = 16
IN_FLIGHT = 8
POLL_S = 0.5            # how often a blocked put or get looks whether the worker still lives
PIPELINE_MIN_STEPS = 40_000
"""Below this many model steps a replay runs in one process. Measured on the shared 2-core machine
(issue 17): the worker starts in about 1.9 s, and two processes running flat out each run about
27 % slower than one alone, so the pipeline saves little: 36 000 steps took 13.5-14.2 s against
14.6-15.2 s in one process, 144 000 steps 58.6 s against 68.6 s."""
PIPELINE_MIN_MEMORY_MB = 512
"""The worker's own resident memory (108 MB measured, the model's imports) must fit in the budget
beside the analysis (about 280 MB at 1024 MiB): below this budget, one process."""


def pipeline_workers(steps: int, memory_mb: int | None = None) -> int:
    """2 for a replay of at least `PIPELINE_MIN_STEPS` steps on a machine with 2 cores and (if
    given) a memory budget of at least `PIPELINE_MIN_MEMORY_MB`, else 1."""
    enough = memory_mb is None or memory_mb >= PIPELINE_MIN_MEMORY_MB
    return 2 if steps >= PIPELINE_MIN_STEPS and enough and (os.cpu_count() or 1) >= 2 else 1


class PipelineError(RigError, RuntimeError):
    """The worker died without saying why (killed, out of memory): a failure, exit code 1."""


class Pipeline:
    """``send`` each `StateBlock` in order, then ``finish`` for the worker's `take`; a context manager."""

    def __init__(self, params: RigParameters, dynamics: bool, take: Callable[[BlockResult], Any]) -> None:
        context = workers.context()
        self._inbox = context.Queue(IN_FLIGHT)
        self._outbox = context.Queue()
        self._process = context.Process(target=_work, args=(params, dynamics, take, self._inbox, self._outbox),
                                        name="tbm-rig-replay-vibration", daemon=True)
        self._process.start()
        self._pending: list[tuple] = []
        self.worker_peak_rss_mb: float | None = None   # the worker's VmHWM, once it has finished

    def send(self, block: StateBlock) -> None:
        self._pending.append((block.segments, block.first_sample_index, block.end_time_ns))
        if len(self._pending) >= BLOCKS_PER_MESSAGE:
            self._put(self._pending)
            self._pending = []

    def finish(self) -> Any:
        """The worker's `take` after the last block (raises the worker's error, if any)."""
        if self._pending:
            self._put(self._pending)
            self._pending = []
        self._put(None)
        while True:
            try:
                kind, value = self._outbox.get(timeout=POLL_S)
                break
            except queue.Empty:
                self._alive()
        self._process.join()
        if kind == "error":
            raise value
        take, self.worker_peak_rss_mb = value
        return take

    def _put(self, message: list | None) -> None:
        while True:
            try:
                self._inbox.put(message, timeout=POLL_S)
                return
            except queue.Full:
                self._alive()

    def _alive(self) -> None:
        """Raise the worker's error if it sent one, PipelineError if it died without."""
        try:
            kind, value = self._outbox.get_nowait()
        except queue.Empty:
            if self._process.is_alive():
                return
            raise PipelineError(f"the replay's vibration worker exited with code {self._process.exitcode}") from None
        raise value if kind == "error" else PipelineError("the replay's vibration worker finished early")

    def close(self) -> None:
        """Stop the worker (idempotent); after `finish` it has already exited."""
        if self._process.is_alive():
            self._process.terminate()
        self._process.join()
        for q in (self._inbox, self._outbox):
            q.cancel_join_thread()
            q.close()

    def __enter__(self) -> Pipeline:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _work(params: RigParameters, dynamics: bool, take: Callable[[BlockResult], Any],
          inbox: multiprocessing.Queue, outbox: multiprocessing.Queue) -> None:
    """The worker: every block's vibration, handed to `take`; then ("done", (take, its peak RSS))
    or ("error", exc)."""
    try:
        vibration = RigVibration(params, dynamics)
        while (message := inbox.get()) is not None:
            for segments, first, end_ns in message:
                seat, disc = vibration.block(segments)
                take(BlockResult((), seat, disc, first, end_ns))
        outbox.put(("done", (take, peak_rss_mb())))
    except BaseException as exc:  # noqa: BLE001 - every failure goes back to the caller
        outbox.put(("error", exc))


def peak_rss_mb() -> float | None:
    """This process's peak resident memory (VmHWM, MiB); None where /proc does not say."""
    try:
        with open("/proc/self/status") as status:
            return next(int(line.split()[1]) for line in status if line.startswith("VmHWM")) / 1024
    except (OSError, StopIteration, ValueError):
        return None

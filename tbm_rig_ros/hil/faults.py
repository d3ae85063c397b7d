"""What a scheduled fault does to a sensor's output: pure numpy, for the nodes to call.

The schedule itself (kinds, `Fault`, its checks, a programme's ``faults:``) is `tbm_rig_ros.plc.faults`,
re-exported here. A node keeps one `FaultState` per output (an accelerometer's blocks, the probe's
readings, each of the simulator's channels) and passes each block through `apply_to_block` (each
reading through `apply_to_reading`): it gets the block as faulted, or None when the fault drops it
(dropout, silent), and the state to keep. Times are rig nanoseconds; a fault's times count from
the state's `origin_ns` (the programme's start). A block's sample k is at
``stamp_ns + k / sample_rate_hz``: faults act sample by sample, except that a dropout or silence
drops a block whose first sample falls inside it, and a clock skew moves a block's stamp when its
first sample does.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass, replace

import numpy as np

from tbm_rig_ros.plc.faults import Fault, FaultKind

__all__ = ["Block", "Fault", "FaultEvent", "FaultKind", "FaultState", "apply_to_block", "apply_to_reading",
           "events", "fault_state"]

DROPPING = (FaultKind.DROPOUT, FaultKind.SILENT)


@dataclass(frozen=True, eq=False)
class Block:
    stamp_ns: int
    samples: np.ndarray      # float: m/s² (a block), °C (a reading: one sample)
    sample_rate_hz: float = 1.0

    def times_ns(self) -> np.ndarray:
        k = np.arange(self.samples.size, dtype=np.int64)
        return self.stamp_ns + np.round(k * (1e9 / self.sample_rate_hz)).astype(np.int64)


@dataclass(frozen=True)
class FaultState:
    """The faults of one output and what a stuck fault holds: the last value put out."""

    faults: tuple[Fault, ...] = ()
    origin_ns: int = 0
    held: float | None = None

    def active(self, t_ns: int) -> tuple[Fault, ...]:
        """The faults active at rig time `t_ns`."""
        return tuple(f for f in self.faults if f.active(t_ns, self.origin_ns))

    def touching(self, first_ns: int, last_ns: int) -> tuple[Fault, ...]:
        """The faults active at some time in [first_ns, last_ns]."""
        return tuple(f for f in self.faults
                     if self.origin_ns + f.start_rig_ns <= last_ns and first_ns < self.origin_ns + f.end_rig_ns)


def fault_state(faults: Iterable[Fault], target: str, origin_ns: int = 0) -> FaultState:
    """The state for the output of node `target`: its faults, in schedule order."""
    return FaultState(tuple(f for f in faults if f.target == target), origin_ns)


def apply_to_block(state: FaultState, block: Block) -> tuple[FaultState, Block | None]:
    """The block as the faults leave it (None: dropped), and the state to pass with the next."""
    if any(f.kind in DROPPING for f in state.active(block.stamp_ns)):
        return state, None
    times_ns = block.times_ns()
    samples = np.array(block.samples, dtype=float)
    for fault in state.touching(int(times_ns[0]), int(times_ns[-1])) if samples.size else ():
        inside = (times_ns >= state.origin_ns + fault.start_rig_ns) & (times_ns < state.origin_ns + fault.end_rig_ns)
        _apply_values(fault, samples, inside, state.held)
    stamp_ns = _skewed_ns(state, block.stamp_ns)
    held = float(samples[-1]) if samples.size else state.held
    return replace(state, held=held), Block(stamp_ns, samples, block.sample_rate_hz)


def _apply_values(fault: Fault, samples: np.ndarray, inside: np.ndarray, held: float | None) -> None:
    if fault.kind is FaultKind.NAN:
        samples[inside] = np.nan
    elif fault.kind is FaultKind.SPIKE:
        samples[inside] += fault.magnitude
    elif fault.kind is FaultKind.STUCK and inside.any():
        first = int(np.argmax(inside))
        value = samples[first - 1] if first > 0 else held if held is not None else samples[first]
        samples[inside] = value


def _skewed_ns(state: FaultState, stamp_ns: int) -> int:
    """The stamp as a skewed clock gives it: + offset + skew × time since the fault's start."""
    for fault in state.active(stamp_ns):
        if fault.kind is FaultKind.CLOCK_SKEW:
            since_ns = stamp_ns - state.origin_ns - fault.start_rig_ns
            stamp_ns += fault.offset_ns + round(fault.skew_ppm * 1e-6 * since_ns)
    return stamp_ns


def apply_to_reading(state: FaultState, stamp_ns: int, value: float) -> tuple[FaultState, tuple[int, float] | None]:
    """One reading (the probe's): (stamp_ns, value) as the faults leave it, or None (silent)."""
    state, block = apply_to_block(state, Block(stamp_ns, np.array([value], dtype=float)))
    return state, None if block is None else (block.stamp_ns, float(block.samples[0]))


@dataclass(frozen=True)
class FaultEvent:
    """A fault's start or end at rig time `t_ns`: what a bag records, what a conductor acts on."""

    t_ns: int
    starts: bool
    fault: Fault


def events(faults: Iterable[Fault], origin_ns: int = 0) -> list[FaultEvent]:
    """Every fault's start and end, in time order (an end before a start at the same time)."""
    found = [FaultEvent(origin_ns + t, starts, f) for f in faults
             for t, starts in ((f.start_rig_ns, True), (f.end_rig_ns, False))]
    return sorted(found, key=lambda e: (e.t_ns, e.starts))

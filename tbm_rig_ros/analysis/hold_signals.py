"""Acceleration of one hold, measured and predicted, processed the same way for both.

Processing (both columns): the hold minus `SETTLE_S` at its start (band filter and structural
modes settle), then the paper's "average median filter" (`spectra.average_median_filter`, window
`FILTER_WINDOW_SAMPLES`; the paper gives no window: 5 samples removes spikes of up to 2 samples
and leaves content below ~1 kHz at 20 kHz sampling practically unchanged). The model column is the
replayed true vibration through the DH5980's nominal band (no gain error, no noise).

Order base "X" (the paper never defines 1X): `OrderBase` names the choice; every order amplitude
carries its base.

Long holds (issue 17): `HoldSource` says where a hold's raw signal is without reading it;
`filtered_chunks` gives `paper_filter`'s output chunk by chunk (the filter's exact overlap,
`streaming.filtered_chunks`) and `streamed_orders` the `orders_of` amplitudes from those chunks,
so a hold longer than memory gives the in-memory numbers to rounding.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum
from typing import Callable, Iterator

import numpy as np

import tbm_rig_ros.analysis.spectra as spectra
import tbm_rig_ros.analysis.streaming as streaming
from tbm_rig_ros.analysis.holds import Hold
from tbm_rig_ros.analysis.recorded import AccelSeries
from tbm_rig_ros.analysis.replay import ModelReplay
from tbm_rig_ros.model import BEARING_32006X
from tbm_rig_ros.model.excitation import cage_frequency_hz, roller_pass_frequency_hz

SETTLE_S = 2.0
FILTER_WINDOW_SAMPLES = 5
ORDERS = (1, 2, 3, 4, 5)


class OrderBase(str, Enum):
    """What 1X is: the cutter (outer ring) rotation, the cage, or the roller pass Z·f_cage."""

    ROTATION = "rotation"
    CAGE = "cage"
    ROLLER_PASS = "roller pass"

    def frequency_hz(self, speed_rpm: float) -> float:
        rotation = speed_rpm / 60.0
        if self is OrderBase.ROTATION:
            return rotation
        if self is OrderBase.CAGE:
            return cage_frequency_hz(BEARING_32006X, rotation)
        return roller_pass_frequency_hz(BEARING_32006X, rotation)


DEFAULT_ORDER_BASES = (OrderBase.ROLLER_PASS, OrderBase.ROTATION)


@dataclass(frozen=True)
class HoldSignal:
    samples_mps2: np.ndarray       # filtered, inside the window
    sample_rate_hz: float
    window_ns: tuple[int, int]
    lost_blocks: int               # blocks missing inside the window (measured only)


def window_of(hold: Hold) -> tuple[int, int]:
    return hold.start_ns + round(SETTLE_S * 1e9), hold.end_ns


def paper_filter(x: np.ndarray) -> np.ndarray:
    """The filtered signal without the `window - 1` samples at each end that the edges affect."""
    window = min(FILTER_WINDOW_SAMPLES, _odd_at_most(len(x)))
    trim = window - 1
    filtered = spectra.average_median_filter(x, window)
    return filtered[trim:filtered.size - trim] if filtered.size > 2 * trim + 2 else filtered


def _odd_at_most(n: int) -> int:
    return max(1, n if n % 2 else n - 1)


def measured(acc: AccelSeries, hold: Hold) -> HoldSignal | None:
    """The filtered measured signal of `hold`, None if no block lies inside its window."""
    window = window_of(hold)
    raw = acc.samples_between(*window)
    if raw.size < 3 * FILTER_WINDOW_SAMPLES:
        return None
    return HoldSignal(paper_filter(raw), acc.sample_rate_hz, window, _lost(acc, window))


def predicted(replay: ModelReplay, mount: str, hold: Hold) -> HoldSignal | None:
    window = window_of(hold)
    raw = replay.channel_between(mount, *window)
    if raw.size < 3 * FILTER_WINDOW_SAMPLES:
        return None
    return HoldSignal(paper_filter(raw), replay.sample_rate_hz, window, 0)


def orders_of(signal: HoldSignal, base: OrderBase, speed_rpm: float) -> np.ndarray | None:
    """Amplitudes at 1X…5X of `base`, None if the hold is too short to resolve 1X (< 2 periods)."""
    f1 = base.frequency_hz(speed_rpm)
    if signal.samples_mps2.size / signal.sample_rate_hz < 2.0 / f1:
        return None
    return spectra.order_amplitudes(signal.samples_mps2, signal.sample_rate_hz, f1, ORDERS).amplitudes


@dataclass(frozen=True)
class HoldSource:
    """A hold's raw (unfiltered) signal, not read yet: `chunks(chunk_samples)` reads it again on
    each call, in order, in float64 chunks of at most `chunk_samples`."""

    count: int                     # raw samples inside the window
    sample_rate_hz: float
    window_ns: tuple[int, int]
    lost_blocks: int
    chunks: Callable[[int], Iterator[np.ndarray]]

    @property
    def filtered_count(self) -> int:
        """Samples `paper_filter` leaves of `count`."""
        trim = _trim(self.count)
        return self.count - 2 * trim if self.count > 2 * trim + 2 else self.count


def _trim(count: int) -> int:
    return min(FILTER_WINDOW_SAMPLES, _odd_at_most(count)) - 1


def _lost(acc: AccelSeries, window: tuple[int, int]) -> int:
    inside = (acc.block_stamps_ns >= window[0]) & (acc.block_stamps_ns < window[1])
    seq = acc.block_sequences[inside]
    return int(np.sum(np.maximum(np.diff(seq) - 1, 0))) if seq.size > 1 else 0


def measured_source(acc: AccelSeries, hold: Hold) -> HoldSource | None:
    """What `measured` would filter, unread; None where `measured` gives None."""
    window = window_of(hold)
    count = acc.count_between(*window)
    if count < 3 * FILTER_WINDOW_SAMPLES:
        return None
    return HoldSource(count, acc.sample_rate_hz, window, _lost(acc, window),
                      lambda chunk_samples: acc.chunks_between(*window, chunk_samples))


def filtered_chunks(source: HoldSource, chunk_samples: int) -> Iterator[np.ndarray]:
    """`paper_filter` of the source's samples, in chunks (the edge samples it drops, dropped)."""
    window = min(FILTER_WINDOW_SAMPLES, _odd_at_most(source.count))
    trim = window - 1 if source.count > 2 * (window - 1) + 2 else 0
    given = 0
    for piece in streaming.filtered_chunks(source.chunks(chunk_samples), source.count, window, chunk_samples):
        lo, hi = max(trim - given, 0), min(piece.size, source.count - trim - given)
        given += piece.size
        if hi > lo:
            yield piece[lo:hi]


def streamed_orders(source: HoldSource, base: OrderBase, speed_rpm: float, chunk_samples: int) -> np.ndarray | None:
    """`orders_of` the filtered source, read in chunks (a direct DFT at the bins the search reads)."""
    f1 = base.frequency_hz(speed_rpm)
    total = source.filtered_count
    if total / source.sample_rate_hz < 2.0 / f1:
        return None
    return streaming.order_amplitudes(filtered_chunks(source, chunk_samples), total, source.sample_rate_hz, f1,
                                      ORDERS).amplitudes

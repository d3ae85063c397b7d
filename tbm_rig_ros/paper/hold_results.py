"""One hold's numbers for the report, measured or model, in memory bounded by the budget (issue 17).

A hold whose raw window fits the budget (`MemoryBudget.chunk_samples` samples) is filtered whole
and measured with the in-memory functions, as before: the same numbers to the last bit. A longer
hold is read in chunks twice or more (`hold_signals.filtered_chunks`): peak and RMS as running
moments, each order base's 1X–5X as a direct DFT at the bins the tone search reads
(`streaming.order_amplitudes`) — the in-memory numbers to rounding.

What needs every sample at once cannot stream: the amplitude spectrum drawn in Fig. 13b (every
bin of one FFT), the phase trajectory and Poincaré section and the Rosenstein exponent (the
decimation filter runs forward and backward over the signal; the section is clustered as a
whole). Those are computed on the hold's first filtered chunk (`streamed_chunk`: half the
budget's `chunk_samples`, so that the FFT's and the trajectory's temporaries fit beside the
filter's buffers; 118 s at 20 kHz with the default 1024 MiB, 13 s with 256 MiB), and
`HoldResult.cut` says so; the report names the cut holds in the figures' titles and a finding.
The result is small (no signal beyond `HEAD_S` and the spectrum up to `SPECTRUM_TOP_HZ`), so it
crosses processes.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

import tbm_rig_ros.analysis.hold_signals as hs
import tbm_rig_ros.analysis.spectra as spectra
import tbm_rig_ros.paper.speed_sweep as stab
from tbm_rig_ros.analysis.streaming import MemoryBudget, Moments

SPECTRUM_TOP_HZ = 60.0
"""The Fig. 13b analogue shows 0–60 Hz; only those bins are kept."""
HEAD_S = 1.0
"""The Fig. 17a analogue shows the first second of the filtered window."""


@dataclass(frozen=True)
class HoldResult:
    """Peak, RMS, order amplitudes per base, and the figure material of one filtered hold signal."""

    window_ns: tuple[int, int]
    sample_rate_hz: float
    samples: int                   # filtered samples of the whole hold
    lost_blocks: int
    peak: float
    rms: float
    orders: dict[hs.OrderBase, np.ndarray | None]   # None: too short for 2 periods of 1X
    spectrum: spectra.Spectrum     # 0–SPECTRUM_TOP_HZ, of the leading `bounded_samples`
    head_mps2: np.ndarray          # the first HEAD_S
    stability: stab.Stability | None
    bounded_samples: int           # samples the spectrum and the stability were computed on

    @property
    def cut(self) -> bool:
        """True if the spectrum and the stability saw only the hold's leading part."""
        return self.bounded_samples < self.samples

    @property
    def bounded_s(self) -> float:
        return self.bounded_samples / self.sample_rate_hz


def summarise(source: hs.HoldSource | None, load: Callable[[], hs.HoldSignal | None], speed_rpm: float,
              bases: Sequence[hs.OrderBase], budget: MemoryBudget, with_stability: bool = False) -> HoldResult | None:
    """The hold's result: from `load()` (the whole filtered signal) if the source's samples fit
    `budget`, else streamed from `source`; None without samples (as `hold_signals.measured`)."""
    if source is None:
        return None
    if source.count <= budget.chunk_samples:
        signal = load()
        return None if signal is None else of_signal(signal, speed_rpm, bases, with_stability)
    return of_source(source, speed_rpm, bases, budget, with_stability)


def of_signal(signal: hs.HoldSignal, speed_rpm: float, bases: Sequence[hs.OrderBase],
              with_stability: bool = False) -> HoldResult:
    """Every number from the whole signal in memory (the path of holds that fit)."""
    x = signal.samples_mps2
    fs = signal.sample_rate_hz
    orders = {b: hs.orders_of(signal, b, speed_rpm) for b in bases}
    return HoldResult(signal.window_ns, fs, x.size, signal.lost_blocks, spectra.peak(x), spectra.rms(x), orders,
                      _low_spectrum(x, fs), x[:_head(fs, x.size)].copy(),
                      stab.stability_of(signal, speed_rpm) if with_stability else None, x.size)


def of_source(source: hs.HoldSource, speed_rpm: float, bases: Sequence[hs.OrderBase], budget: MemoryBudget,
              with_stability: bool = False) -> HoldResult:
    """Peak, RMS and orders streamed over the whole hold; spectrum, head and stability from its
    first filtered chunk (the leading part; see the module docstring for why)."""
    chunk = streamed_chunk(budget)
    fs = source.sample_rate_hz
    moments, lead = Moments(), None
    for piece in hs.filtered_chunks(source, chunk):
        moments = moments.add(piece)
        if lead is None:
            lead = _leading(piece, source, speed_rpm, with_stability)
    orders = {b: hs.streamed_orders(source, b, speed_rpm, chunk) for b in bases}
    spectrum, head, stability, bounded = lead
    return HoldResult(source.window_ns, fs, moments.count, source.lost_blocks, moments.peak, moments.rms, orders,
                      spectrum, head, stability, bounded)


def streamed_chunk(budget: MemoryBudget) -> int:
    """Samples per chunk of a streamed hold: half the budget's chunk, since a pass holds the
    filter's buffers beside the leading part's FFT or the DFT's phase table (measured: ~200 bytes
    per chunk sample at the peak, against the budget's BYTES_PER_CHUNK_SAMPLE × 2)."""
    return max(budget.chunk_samples // 2, 8 * hs.FILTER_WINDOW_SAMPLES)


def _leading(piece: np.ndarray, source: hs.HoldSource, speed_rpm: float, with_stability: bool):
    """(spectrum, head, stability, samples) of the first filtered chunk, computed while it is held."""
    fs = source.sample_rate_hz
    signal = hs.HoldSignal(piece, fs, source.window_ns, source.lost_blocks)
    stability = stab.stability_of(signal, speed_rpm) if with_stability else None
    return _low_spectrum(piece, fs), piece[:_head(fs, piece.size)].copy(), stability, piece.size


def _low_spectrum(x: np.ndarray, fs: float) -> spectra.Spectrum:
    spec = spectra.amplitude_spectrum(x, fs)
    keep = spec.freq_hz <= SPECTRUM_TOP_HZ
    return spectra.Spectrum(spec.freq_hz[keep].copy(), spec.amplitude[keep].copy(), spec.window)


def _head(fs: float, size: int) -> int:
    return int(min(HEAD_S * fs, size))


def cut_note(results: Sequence[HoldResult | None]) -> str:
    """'' or the figure-title note naming the shortest leading part the cut holds were reduced to."""
    cut = [r for r in results if r is not None and r.cut]
    if not cut:
        return ""
    shortest = min(cut, key=lambda r: r.bounded_samples)
    return (f" [{len(cut)} hold signal(s) longer than the memory budget: computed on their first "
            f"{shortest.bounded_s:.0f} s]")

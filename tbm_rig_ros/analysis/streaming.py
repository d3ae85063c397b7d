"""The spectra functions over signals longer than memory: running statistics over chunks.

Every function here takes the signal as an iterable of consecutive chunks (1-D float arrays) and
gives what the in-memory function of `spectra` gives on their concatenation:

| streamed                     | in memory                           | agreement                      |
|------------------------------|-------------------------------------|--------------------------------|
| `Moments` (peak, RMS)        | `spectra.peak`, `spectra.rms`       | peak exact; RMS to rounding (the sum of squares is summed per chunk) |
| `filtered_chunks`            | `spectra.average_median_filter`     | median exact; the moving average to rounding (scipy's running sum restarts per chunk) |
| `order_amplitudes`           | `spectra.order_amplitudes` (hann)   | to rounding: a direct DFT at the few bins the tone search reads |

What is not streamed: a full amplitude spectrum (a figure) needs every bin; callers bound it to a
prefix of the signal (`MemoryBudget.chunk_samples`) and say so. `Float64Spill` keeps a signal
made step by step (a model replay's window) on disk so it can be read back in chunks.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from typing import Iterable, Iterator, Sequence

import numpy as np
import scipy.fft

import tbm_rig_ros.analysis.checks as checks
import tbm_rig_ros.analysis.spectra as spectra
from tbm_rig_ros.analysis.errors import AnalysisError

MEMORY_MB_RANGE = (256, 1_048_576)
"""Allowed `MemoryBudget.memory_mb` (and `tbm-rig analyse --memory-mb`)."""
BASE_MB = 160
"""Resident memory of the analyser before any signal: interpreter, numpy/scipy/rosbags, the
rig model, the PLC and probe series (a few MB per hour of rig time)."""
BYTES_PER_CHUNK_SAMPLE = 96
"""Peak bytes per sample of a chunk while it is processed: the float64 chunk and the filter's
and the model replay's temporaries (median, average, band filter, the DFT's window)."""
DFT_BLOCK = 1 << 15
"""Samples per matrix product of the streamed DFT (its phase table: DFT_BLOCK × bins complex)."""


@dataclass(frozen=True)
class MemoryBudget:
    """How much resident memory an analysis may use (MiB); `chunk_samples` follows from it."""

    memory_mb: int = 1024

    def __post_init__(self) -> None:
        low, high = MEMORY_MB_RANGE
        if isinstance(self.memory_mb, bool) or not isinstance(self.memory_mb, (int, np.integer)) \
                or not low <= self.memory_mb <= high:
            raise AnalysisError(f"memory_mb must be an integer in [{low}, {high}] MiB; got {self.memory_mb!r}")

    @property
    def chunk_samples(self) -> int:
        """Samples of one signal chunk (at least one second at 20 kHz)."""
        return max(20_000, (self.memory_mb - BASE_MB) * 2**20 // BYTES_PER_CHUNK_SAMPLE // 2)


DEFAULT_BUDGET = MemoryBudget()


@dataclass(frozen=True)
class Moments:
    """Running count, sum of squares and largest |x| of a signal."""

    count: int = 0
    sum_squares: float = 0.0
    largest_abs: float = 0.0

    def add(self, chunk: np.ndarray) -> Moments:
        x = np.asarray(chunk, dtype=float)
        if x.size == 0:
            return self
        largest = max(float(x.max()), -float(x.min()))  # |x|'s largest without an |x| array
        return Moments(self.count + x.size, self.sum_squares + float(np.dot(x, x)),
                       max(self.largest_abs, largest))

    @property
    def peak(self) -> float:
        return self.largest_abs

    @property
    def rms(self) -> float:
        if self.count == 0:
            raise AnalysisError("no samples: RMS and peak need at least one")
        return float(np.sqrt(self.sum_squares / self.count))


def moments(chunks: Iterable[np.ndarray]) -> Moments:
    out = Moments()
    for chunk in chunks:
        out = out.add(chunk)
    return out


def rechunk(chunks: Iterable[np.ndarray], size: int) -> Iterator[np.ndarray]:
    """The same samples in chunks of exactly `size` (the last one shorter)."""
    pending: list[np.ndarray] = []
    held = 0
    for chunk in chunks:
        pending.append(np.asarray(chunk, dtype=float))
        held += pending[-1].size
        while held >= size:
            joined = np.concatenate(pending)
            yield joined[:size]
            pending, held = [joined[size:]], joined.size - size
    if held:
        yield np.concatenate(pending)


def filtered_chunks(chunks: Iterable[np.ndarray], total: int, window: int, chunk_samples: int,
                    edge: str = "nearest") -> Iterator[np.ndarray]:
    """`spectra.average_median_filter` of the concatenated chunks (`total` samples), in chunks.

    Output sample i depends on the input within ± (window − 1) of i (median and average of
    half-width (window − 1)/2 each), so each piece of `chunk_samples` outputs is filtered from its
    inputs with that margin on both sides; the edge rule applies only at the signal's own ends.
    """
    margin = window - 1
    buf = np.empty(0)
    done = 0   # outputs given so far; buf starts at input index done - (margin held before it)
    source = iter(rechunk(chunks, chunk_samples))
    start = 0  # input index of buf[0]
    exhausted = False
    while done < total:
        while not exhausted and start + buf.size < min(total, done + chunk_samples + margin):
            nxt = next(source, None)
            exhausted = nxt is None
            buf = buf if nxt is None else np.concatenate([buf, nxt])
        end = min(total, done + chunk_samples)
        filtered = spectra.average_median_filter(buf, window, edge) if buf.size >= window else buf
        yield filtered[done - start:end - start]
        keep_from = max(0, end - margin) - start
        buf, start, done = buf[keep_from:], start + keep_from, end


def _bins_needed(n_fft: int, fs: float, frequencies: Sequence[float], half_hz: float) -> np.ndarray:
    """Every bin the tone search reads for each frequency: its band ± 2 neighbours."""
    df = fs / n_fft
    top = n_fft // 2
    bins: set[int] = set()
    for f in frequencies:
        lo = max(0, int(np.floor((f - half_hz) / df)) - 2)
        hi = min(top, int(np.ceil((f + half_hz) / df)) + 2)
        bins.update(range(lo, hi + 1))
    return np.array(sorted(bins), dtype=np.int64)


def _dft_at(chunks: Iterable[np.ndarray], total: int, n_fft: int, bins: np.ndarray) -> tuple[np.ndarray, float]:
    """(Σ x[n]·w[n]·exp(−2πi·k·n/n_fft) at each bin k, Σ w) with w the periodic hann of `total`."""
    acc = np.zeros(bins.size, dtype=complex)
    wsum = 0.0
    local = np.arange(DFT_BLOCK, dtype=np.int64)
    table = np.empty((DFT_BLOCK, bins.size), dtype=complex)   # DFT_BLOCK × bins, a column at a time
    for column, k in enumerate(bins):                           # (the same values, a column's temporaries)
        table[:, column] = np.exp(-2j * np.pi * (((local * k) % n_fft) / n_fft))
    offset = 0
    for block in rechunk(chunks, DFT_BLOCK):
        n = offset + np.arange(block.size)
        w = 0.5 - 0.5 * np.cos(2.0 * np.pi * n / total)
        turn = np.array([(int(k) * offset) % n_fft for k in bins]) / n_fft
        acc += (block * w) @ table[:block.size] * np.exp(-2j * np.pi * turn)
        wsum += float(np.sum(w))
        offset += block.size
    return acc, wsum


def order_amplitudes(chunks: Iterable[np.ndarray], total: int, sample_rate_hz: float, base_frequency_hz: float,
                     orders: Sequence[float] = (1, 2, 3, 4, 5)) -> spectra.OrderAmplitudes:
    """`spectra.order_amplitudes` (hann, default band) of the concatenated chunks (`total` samples)."""
    fs = checks.positive("sample_rate_hz", sample_rate_hz)
    base = checks.positive("base_frequency_hz", base_frequency_hz)
    order_tuple = tuple(float(k) for k in orders)
    if total < 2 or max(order_tuple) * base > fs / 2:
        raise AnalysisError(f"streamed order amplitudes need ≥ 2 samples and orders ≤ Nyquist {fs / 2:g} Hz; "
                            f"got {total} samples, max order {max(order_tuple):g} × {base:g} Hz")
    n_fft = scipy.fft.next_fast_len(total, real=True)
    df = fs / n_fft
    bins = _bins_needed(n_fft, fs, [k * base for k in order_tuple], df / 2)
    acc, wsum = _dft_at(chunks, total, n_fft, bins)
    amp = np.abs(acc) / wsum
    amp[bins > 0] *= 2.0
    if n_fft % 2 == 0:
        amp[bins == n_fft // 2] /= 2.0
    return spectra.OrderAmplitudes(base, order_tuple, np.array(
        [_tone(bins, amp, fs, n_fft, k * base) for k in order_tuple]))


def _tone(bins: np.ndarray, amp: np.ndarray, fs: float, n_fft: int, frequency_hz: float) -> float:
    """`spectra.tone_amplitude` on the contiguous run of computed bins around `frequency_hz`."""
    centre = int(np.searchsorted(bins, int(round(frequency_hz * n_fft / fs))))
    lo = hi = min(centre, bins.size - 1)
    while lo > 0 and bins[lo - 1] == bins[lo] - 1:
        lo -= 1
    while hi < bins.size - 1 and bins[hi + 1] == bins[hi] + 1:
        hi += 1
    # the search never reaches a run's ends (± 2 bins of margin) unless they are the spectrum's
    spec = spectra.Spectrum(bins[lo:hi + 1] * (1.0 / (n_fft * (1.0 / fs))), amp[lo:hi + 1], "hann")
    return spectra.tone_amplitude(spec, frequency_hz)


class Float64Spill:
    """float64 samples appended to an anonymous temporary file and read back in chunks: a signal
    made step by step (a model replay's in-band window) that is too long to hold. A context
    manager; `close()` frees the file."""

    SAMPLE_BYTES = 8

    def __init__(self) -> None:
        self._file = tempfile.TemporaryFile(prefix="tbm-rig-f64-")
        self.count = 0

    def __enter__(self) -> Float64Spill:
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def append(self, samples: np.ndarray) -> None:
        x = np.ascontiguousarray(samples, dtype="<f8")
        self._file.write(x.data)
        self.count += x.size

    def chunks(self, chunk_samples: int) -> Iterator[np.ndarray]:
        """Every sample so far, in order, in float64 chunks of at most `chunk_samples`."""
        self._file.flush()
        for first in range(0, self.count, chunk_samples):
            size = min(chunk_samples, self.count - first)
            raw = os.pread(self._file.fileno(), size * self.SAMPLE_BYTES, first * self.SAMPLE_BYTES)
            yield np.frombuffer(raw, dtype="<f8").astype(np.float64)

    def close(self) -> None:
        self._file.close()

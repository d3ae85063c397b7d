"""Amplitude spectra, order (1X, 2X, ...) amplitudes, peak/RMS and the paper's filter — pure numpy/scipy.

Everything is SI: signals in their own unit (m/s² for the rig's accelerometers), times in s,
frequencies in Hz. The functions take plain arrays, so they run on model output and on recorded
sensor data alike.

"X" (orders). The paper quotes "3X" amplitudes (Section 4, Fig. 17) but never says what frequency
"1X" is: shaft/housing rotation, cage rotation or roller pass (varying compliance) are all
plausible. Here the base is always an explicit argument, `base_frequency_hz`, chosen by the caller,
and it is carried in the result so a reported order amplitude always states its base.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Sequence

import numpy as np
import scipy.fft
import scipy.ndimage
import scipy.signal

import tbm_rig_ros.analysis.checks as checks
from tbm_rig_ros.analysis.errors import AnalysisError

WINDOWS = ("hann", "boxcar", "flattop")
"""Allowed `window` names. hann and boxcar peaks are interpolated between bins (exact for one
tone); flattop needs no interpolation (scalloping loss < 0.02 dB)."""

EDGE_MODES = ("nearest", "reflect", "mirror")
"""Allowed `edge` names for `average_median_filter` (scipy.ndimage boundary modes)."""


@dataclass(frozen=True)
class Spectrum:
    """Single-sided amplitude spectrum: a sine of amplitude A at a bin centre reads A."""

    freq_hz: np.ndarray
    amplitude: np.ndarray
    window: str = "hann"


@dataclass(frozen=True)
class OrderAmplitudes:
    """Amplitude at each order k of `base_frequency_hz` (the caller's definition of 1X)."""

    base_frequency_hz: float
    orders: tuple[float, ...]
    amplitudes: np.ndarray


def _window_name(window) -> str:
    if window not in WINDOWS:
        raise AnalysisError(f"argument 'window' must be one of {WINDOWS}; got {window!r}")
    return window


WINDOW_CACHE_MAX_SAMPLES = 1 << 20
"""Windows up to this length (8 MB) are kept, at most 4 of them: the report takes many spectra of
records of equal length; a longer one is computed each time (the memory budget's holds)."""


def _window(name: str, size: int) -> np.ndarray:
    """`scipy.signal.get_window(name, size, fftbins=True)` (read-only when kept)."""
    if size > WINDOW_CACHE_MAX_SAMPLES:
        return scipy.signal.get_window(name, size, fftbins=True)
    return _kept_window(name, size)


@lru_cache(maxsize=4)
def _kept_window(name: str, size: int) -> np.ndarray:
    win = scipy.signal.get_window(name, size, fftbins=True)
    win.setflags(write=False)
    return win


def amplitude_spectrum(x, sample_rate_hz: float, window: str = "hann") -> Spectrum:
    """Single-sided amplitude spectrum of `x`, corrected for the window's coherent gain.

    amplitude[k] = |rfft(x·w)[k]|·2/Σw (DC and, for even lengths, Nyquist not doubled), so a sine
    of amplitude A centred on a bin reads exactly A. Off-bin tones read low (scalloping, up to
    15 % for hann); use `tone_amplitude` or `order_amplitudes`, which interpolate. The mean is not
    removed. A length with large prime factors is zero-padded to the next fast FFT length (an
    FFT of 1 159 999 samples takes 0.3 s, of 1 160 000 samples 0.03 s): the bins get finer, the
    amplitude scale stays.
    """
    sig = checks.series("x", x)
    fs = checks.positive("sample_rate_hz", sample_rate_hz)
    win = _window(_window_name(window), sig.size)
    n = scipy.fft.next_fast_len(sig.size, real=True)
    amp = np.abs(scipy.fft.rfft(sig * win, n)) / np.sum(win)
    amp[1:] *= 2.0
    if n % 2 == 0:
        amp[-1] /= 2.0
    return Spectrum(np.fft.rfftfreq(n, d=1.0 / fs), amp, window)


def _interpolated_peak(spec: Spectrum, k: int) -> float:
    """Amplitude of a tone whose largest bin is `k`, corrected for the offset from the bin centre."""
    amp = spec.amplitude
    if spec.window == "flattop" or k == 0 or k == amp.size - 1:
        return float(amp[k])
    if amp[k] < amp[k - 1] or amp[k] < amp[k + 1] or amp[k] == 0.0:
        return float(amp[k])  # not a local maximum: no single tone to interpolate
    alpha = max(amp[k - 1], amp[k + 1]) / amp[k]
    if spec.window == "hann":  # |W(d)| ∝ sinc(d)/(1-d²); ratio of neighbours = (1+d)/(2-d)
        d = (2.0 * alpha - 1.0) / (1.0 + alpha)
        gain = np.sinc(d) / (1.0 - d * d)
    else:  # boxcar: |W(d)| ∝ sinc(d); ratio = d/(1-d)
        d = alpha / (1.0 + alpha)
        gain = np.sinc(d)
    return float(amp[k] / gain)


def tone_amplitude(spectrum: Spectrum, frequency_hz: float, bandwidth_hz: float | None = None) -> float:
    """Amplitude of the tone near `frequency_hz`: the largest bin within ± `bandwidth_hz`
    (default ± half a bin, i.e. the nearest bin), moved one bin to a larger neighbour if it sits
    on the flank of a peak (a tone half a bin away), then interpolated between bins."""
    freq = spectrum.freq_hz
    f = float(frequency_hz)
    df = freq[1] - freq[0]
    if not (np.isfinite(f) and 0.0 <= f <= freq[-1] + df / 2):
        raise AnalysisError(f"argument 'frequency_hz' must lie in [0, {freq[-1]:g}] Hz (Nyquist); "
                            f"got {frequency_hz!r}")
    half = df / 2 if bandwidth_hz is None else checks.positive("bandwidth_hz", bandwidth_hz)
    lo = int(np.searchsorted(freq, f - half, side="left"))
    hi = int(np.searchsorted(freq, f + half, side="right"))
    if hi <= lo:  # band narrower than a bin: the nearest bin
        lo = int(np.argmin(np.abs(freq - f)))
        hi = lo + 1
    amp = spectrum.amplitude
    k = lo + int(np.argmax(amp[lo:hi]))
    if 0 < k < amp.size - 1 and max(amp[k - 1], amp[k + 1]) > amp[k]:
        k = k - 1 if amp[k - 1] > amp[k + 1] else k + 1  # a tone on the band edge: its top bin
    return _interpolated_peak(spectrum, k)


def order_amplitudes(x, sample_rate_hz: float, base_frequency_hz: float,
                     orders: Sequence[float] = (1, 2, 3, 4, 5), bandwidth_hz: float | None = None,
                     window: str = "hann") -> OrderAmplitudes:
    """Amplitude at k × `base_frequency_hz` for each k in `orders` (hann spectrum, interpolated).

    `base_frequency_hz` is 1X and is the caller's choice (rotation, cage or roller-pass frequency:
    the paper does not define it). Each amplitude is the largest bin within ± `bandwidth_hz` of
    k·base (default ± half a bin), corrected for scalloping.
    """
    base = checks.positive("base_frequency_hz", base_frequency_hz)
    order_tuple = tuple(float(k) for k in np.atleast_1d(np.asarray(orders, dtype=float)))
    if not order_tuple or not all(np.isfinite(k) and k > 0 for k in order_tuple):
        raise AnalysisError(f"argument 'orders' must be a non-empty sequence of numbers > 0; got {orders!r}")
    fs = checks.positive("sample_rate_hz", sample_rate_hz)
    if max(order_tuple) * base > fs / 2:
        raise AnalysisError(f"argument 'orders' must keep k × base_frequency_hz ≤ Nyquist {fs / 2:g} Hz; "
                            f"got max order {max(order_tuple):g} × {base:g} Hz")
    spec = amplitude_spectrum(x, fs, window)
    amps = np.array([tone_amplitude(spec, k * base, bandwidth_hz) for k in order_tuple])
    return OrderAmplitudes(base, order_tuple, amps)


def complex_amplitudes(x, sample_rate_hz: float, frequencies_hz: Sequence[float], window: str = "hann") -> np.ndarray:
    """Complex amplitude A e^{i phi} at each frequency f > 0: a windowed DFT at exactly f (no bin grid).

    c(f) = 2 sum_k x_k w_k e^{-2 pi i f t_k} / sum_k w_k with t_k = k / fs from the first sample, so a
    tone A cos(2 pi f t + phi) reads A e^{i phi} (besides its own image at -f, < 1e-4 of A for hann
    once the record holds a few periods). A tone at another frequency leaks in by the window's
    response at the difference. Records that start at the same phase of a periodic forcing give
    the same phase here: their mean keeps the phase-locked part. Noise of one-sided density S(f)
    reads E|c|^2 = 4 S sum w^2 / (fs (sum w)^2), 3 S / T for hann over a record of T s (white noise of
    sd s: 6 s^2 / N).
    """
    sig = checks.series("x", x)
    fs = checks.positive("sample_rate_hz", sample_rate_hz)
    freqs = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
    if freqs.size == 0 or not np.all(np.isfinite(freqs)) or np.any(freqs <= 0.0) or np.any(freqs > fs / 2):
        raise AnalysisError(f"argument 'frequencies_hz' must be a non-empty sequence in (0, {fs / 2:g}] Hz "
                            f"(Nyquist); got {frequencies_hz!r}")
    win = _window(_window_name(window), sig.size)
    return 2.0 * _dft_at(sig * win, fs, freqs) / np.sum(win)


def _dft_at(x: np.ndarray, fs: float, freqs_hz: np.ndarray, block: int = 1024) -> np.ndarray:
    """sum_k x_k e^{-2 pi i f k / fs} at each f: blocks of `block` samples, e^{-i w (t_b + tau)} split into
    the block start's and the offset's phasor (2 sqrt(N)-ish exponentials instead of N per frequency)."""
    rows = -(-x.size // block)
    padded = np.zeros(rows * block)
    padded[:x.size] = x
    offsets = np.exp(-2j * np.pi * np.outer(np.arange(block) / fs, freqs_hz))
    starts = np.exp(-2j * np.pi * np.outer(np.arange(rows) * block / fs, freqs_hz))
    blocks = padded.reshape(rows, block)
    return np.sum((blocks @ offsets.real + 1j * (blocks @ offsets.imag)) * starts, axis=0)


def peak(x) -> float:
    """Largest absolute value (the mean is not removed)."""
    return float(np.max(np.abs(checks.series("x", x, min_len=1))))


def rms(x) -> float:
    """Root mean square (the mean is not removed)."""
    return float(np.sqrt(np.mean(np.square(checks.series("x", x, min_len=1)))))


def average_median_filter(x, window: int, edge: str = "nearest") -> np.ndarray:
    """The paper's "average median filtering" (Section 4) — an interpretation.

    The paper names the filter without defining it; no standard filter has that name. Read here
    as: a centred moving median of odd length `window` (removes isolated spikes up to
    (window-1)/2 samples wide), followed by a centred moving average of the same length (smooths
    the remaining noise). Constant and linear signals pass unchanged.

    Edges: both stages extend the signal past its ends by `edge` (scipy.ndimage mode: "nearest"
    repeats the end sample, "reflect"/"mirror" reflect it). The output has the input's length;
    only samples at least `window - 1` from either end are free of edge effects.
    """
    sig = checks.series("x", x, min_len=1)
    if isinstance(window, bool) or not isinstance(window, (int, np.integer)) or window < 1 \
            or window % 2 == 0 or window > sig.size:
        raise AnalysisError(f"argument 'window' must be an odd integer in [1, {sig.size}] (len(x)); "
                            f"got {window!r}")
    if edge not in EDGE_MODES:
        raise AnalysisError(f"argument 'edge' must be one of {EDGE_MODES}; got {edge!r}")
    med = scipy.ndimage.median_filter(sig, size=int(window), mode=edge)
    return scipy.ndimage.uniform_filter1d(med, size=int(window), mode=edge)

"""Output-only modal identification of the rig from an operating record: FDD peaks, EFDD damping.

Written here in numpy/scipy (the method is short; pyOMA2, PyPI pyoma-2, is a test requirement
only, the check below). Brincker, Zhang & Andersen, "Modal identification of output-only systems using
frequency domain decomposition" (2001), and Brincker, Ventura & Andersen, "Damping estimation by
frequency domain decomposition" (2001):

1. The accelerometer channels (one or more, same rate) are decimated to a working rate of at least
   ``DECIMATE_MARGIN`` × the band's upper edge (``scipy.signal.resample_poly``, the same linear-phase
   filter on every channel, so their cross-spectra keep their phases), then their cross-spectral
   matrix G(f) is estimated by Welch (``scipy.signal.csd``, Hann, 50 % overlap) with segments of
   1 / ``resolution_hz`` s. The default 0.1 Hz puts 10 lines across the 1 Hz half-power band of a
   10 Hz mode with zeta 0.05. A record needs ``MIN_AVERAGES`` segments (``minimum_record_s``).
2. G(f) = U S U^H per frequency; the first singular value s1(f) holds the dominant mode, the first
   singular vector u1(f) its shape.
3. Tones (the rig's rotation and roller-pass orders: sines, not modes) are found first: a peak of
   s1 with ``PROMINENCE_DB`` of prominence whose half-power width is under ``TONE_MAX_WIDTH_BINS``
   frequency lines. A sine seen through a Hann window is 1.44 lines wide at half power whatever
   its amplitude, a mode 2 zeta f wide: the rule keeps modes with 2 zeta f >= 3 df (zeta >= 0.015
   at 10 Hz with the default resolution; the estimation noise of s1 can narrow a mode's measured
   width, so keep modes well above that). A rotation order smeared by a drifting speed is wider
   than a line and may pass as a mode: its EFDD damping then tells (it is what the drift makes it).
   The tones' lines (± ``TONE_GUARD_BINS``) are bridged by interpolation in dB, so a tone inside a
   mode's bell does not ring in its correlation function.
4. Modes are the peaks of that cleaned s1, lightly smoothed (``SMOOTH_BINS``; the smoothing only
   locates peaks: a noise wiggle's prominence shrinks, a mode's does not), with ``PROMINENCE_DB``
   of prominence, inside the band; at most ``max_modes``, the most prominent. A peak still under
   the tone width is reported as a tone. A mode masked in s1 by a stronger neighbour (the 24 Hz mode
   6 Hz above the emulator's 18 Hz one) shows as a peak of s2: a peak of the smoothed, bridged s2 with
   ``PROMINENCE_DB`` is a candidate where no s1 peak lies within an s1 half-power width (there s2 is
   that peak's leakage) and u1 has left the nearest s1 peak's shape (MAC < ``MAC_THRESHOLD``: the
   neighbour's bell has ended, another mode shares s1). Its EFDD runs on the spectrum with the
   neighbour's shape projected out (P G P, P = I - u u^H); it is kept if it decays like one mode,
   within that peak's half-power width and not within an s1 peak's (that mode again). Candidates that
   fail are not listed (s2 is mostly the noise floor). s1 modes come first in ``max_modes``.
5. EFDD per mode: the SDOF bell is the run of lines around the peak where one of the singular
   vectors (the best-matching one: past a neighbour's crossing the mode may live in s2) keeps a MAC
   to the peak's u1 >= ``MAC_THRESHOLD``, its singular value within ``BELL_FLOOR_DB`` of the peak
   (tone lines pass, bridged). With one channel the MAC is always 1 and the floor alone ends it.
   The bell, divided by (2 pi f)^4 (the modal displacement's spectrum: the exact SDOF correlation
   for a force flat across the bell), is inverse-transformed to a correlation function. Its
   extrema (normalised to lag 0) after the first ``SKIP_EXTREMA``, from ``FIT_RANGE[0]`` down to
   ``FIT_RANGE[1]`` (down to ``LONG_FIT_FLOOR`` when that holds under ``LONG_FIT_EXTREMA``), give the
   logarithmic decrement (a straight line through ln|extremum| against the half-period count), its
   zero crossings up to the last fitted extremum the damped period; f_n = f_d / sqrt(1 - zeta^2).
   Choice, measured: the first extrema carry a neighbour's tail ringing in the bell (the emulator's
   320 Hz mode holds the 180 Hz one's in the seat channel: fitted 0.9 .. 0.2 from the first it read
   +47 .. +54 % of the truth's damping on four seeds); skipping three (as pyOMA2's EFDD does) and
   reading a short decay down to 0.1 gives +5 .. +13 % there, and leaves the ten synthetic records'
   -9 .. +14 % at -10 .. +15 %. Fitting every mode down to 0.1 would give -23 % on one of them. A peak whose correlation gives fewer than
   ``MIN_EXTREMA`` extrema in that span does not decay like one mode and is rejected (so is a mode
   damped above zeta ~0.15, whose envelope crosses that span in under three half-periods).
6. The bell's rectangular cut (where a neighbouring mode takes the singular vectors over) biases
   that decay: the cut tails beat with the mode (+12 % damping on average for the test's 25 Hz
   mode, whose bell a 17 Hz neighbour cuts at 3 half-power half-widths). So the decay is read again
   (``COMPLETION_PASSES``) with the lines outside the bell filled by the SDOF spectrum of the
   previous estimate, scaled to the bell; it settles in one pass (+2 % on average over twelve
   records of that mode).

Checked against pyOMA2 1.4.3 on the same records (``tests/analysis/test_modal_vs_pyoma2.py``; ten
seeds of the synthetic record, four of the emulator's). Synthetic, three channels, 20 Hz zeta 0.02
and 45 Hz zeta 0.03: frequencies within 0.3 % of the truth (pyOMA2's SSI 0.3 %, its EFDD 0.8 %),
damping -10 .. +15 % (its SSI-cov -9 .. +8 %), MAC >= 0.9998 with the truth and with its FDD and SSI.
pyOMA2's EFDD as shipped reads +69 .. +101 % damping (its bell is sqrt(s1)); the same code given s1
reads -2 .. +17 %. The emulator's record (light model, default structure, 120 s, seed 0): here
18.08 Hz zeta 0.052, 23.94 / 0.045, 180.0 / 0.050, 322.3 / 0.045; pyOMA2's SSI 18.09 / 0.053,
23.96 / 0.050, 180.07 / 0.049, 320.9 / 0.039; the structure 18 / 24 / 180 / 320 Hz, 0.05 / 0.05 /
0.05 / 0.04. The shapes of the 24 Hz mode (MAC 0.86 with the structure's: with two channels the
filtered spectrum's shape is orthogonal to the 18 Hz one) and of the 320 Hz mode (0.93: the 180 Hz
mode's tail in the seat channel) stay strict xfails.

Output-only identification gives frequencies, damping ratios and relative shapes, never modal
masses: ``structure_from_identification`` replaces only natural_frequency_hz and damping_ratio of
the nearest base mode (``match_modes``) and keeps the base's masses and shape coefficients. A
replaced rock-contact mode (``structure``: ``stiffness_from: rock_contact``) keeps the identified
frequency at every load: one record gives one load's frequency.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np
import scipy.signal

from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.recorded import ACCEL, AccelSeries, load_run
from tbm_rig_ros.analysis.table import Column, fmt, text_table
from tbm_rig_ros.model.errors import ModelInputError
from tbm_rig_ros.model.provenance import Kind, Provenance
from tbm_rig_ros.model.structure import RigMode, RigStructure

__all__ = ["DEFAULT_BAND_HZ", "DEFAULT_MAX_MODES", "DEFAULT_RESOLUTION_HZ", "MAX_FREQUENCY_RATIO", "IdentifiedMode",
           "ModalIdentification", "ModeMatch", "ModeMatching", "RejectedPeak", "bag_channels", "check_options",
           "identification_text", "identify_from_bag", "identify_modes", "match_modes", "minimum_record_s",
           "structure_from_identification"]

DEFAULT_BAND_HZ = (3.0, 500.0)
DEFAULT_RESOLUTION_HZ = 0.1
DEFAULT_MAX_MODES = 8
MIN_AVERAGES = 10
"""Welch segments (50 % overlap) a record must hold: ``minimum_record_s``."""
DECIMATE_MARGIN = 4.0
PROMINENCE_DB = 6.0
"""A peak's prominence (dB of s1): 6 dB also puts its half-power line above its bases."""
TONE_MAX_WIDTH_BINS = 3.0
TONE_GUARD_BINS = 3
SMOOTH_BINS = 5
MAC_THRESHOLD = 0.8
BELL_FLOOR_DB = 20.0
FIT_RANGE = (0.9, 0.2)
SKIP_EXTREMA = 3
LONG_FIT_EXTREMA = 12
LONG_FIT_FLOOR = 0.1
MIN_EXTREMA = 3
COMPLETION_PASSES = 2
"""Re-reads of the decay with the lines outside the bell filled by the SDOF of the previous estimate."""
MAX_FREQUENCY_RATIO = 1.5
"""``match_modes``: an identified mode replaces a base mode within this factor of its frequency."""


@dataclass(frozen=True)
class IdentifiedMode:
    """One mode: EFDD frequency and damping; shape = u1 at the peak (unit norm, largest part real > 0)."""

    frequency_hz: float
    damping_ratio: float
    peak_frequency_hz: float
    channels: tuple[str, ...]
    shape: tuple[complex, ...]
    mac_width_hz: float           # the SDOF bell's width
    half_power_width_hz: float    # of s1 at the peak (tones bridged)
    prominence_db: float
    extrema_fitted: int


@dataclass(frozen=True)
class RejectedPeak:
    """A peak of s1 not taken as a mode, and why ("tone", "no single-mode decay")."""

    frequency_hz: float
    reason: str
    half_power_width_hz: float
    prominence_db: float


@dataclass(frozen=True)
class ModalIdentification:
    modes: tuple[IdentifiedMode, ...]   # by frequency
    rejected: tuple[RejectedPeak, ...]
    channels: tuple[str, ...]
    sample_rate_hz: float
    analysis_rate_hz: float
    record_s: float
    resolution_hz: float
    band_hz: tuple[float, float]
    averages: int
    source: str = ""

    @property
    def tones_hz(self) -> tuple[float, ...]:
        return tuple(p.frequency_hz for p in self.rejected if p.reason == "tone")


@dataclass(frozen=True)
class _Fdd:
    frequency_hz: np.ndarray
    s: np.ndarray         # (lines, channels) singular values, largest first
    u: np.ndarray         # (lines, channels, channels) singular vectors u[line, :, k]
    resolution_hz: float
    rate_hz: float

    @property
    def s1(self) -> np.ndarray:
        return self.s[:, 0]

    @property
    def u1(self) -> np.ndarray:
        return self.u[:, :, 0]


# --- arguments -------------------------------------------------------------------------------------

def check_options(band_hz: Sequence[float] = DEFAULT_BAND_HZ, max_modes: int = DEFAULT_MAX_MODES,
                  resolution_hz: float = DEFAULT_RESOLUTION_HZ) -> tuple[float, float]:
    """The band as floats; AnalysisError naming a bad band, max_modes or resolution_hz."""
    band = tuple(band_hz)
    if len(band) != 2 or not all(isinstance(b, (int, float)) and math.isfinite(b) for b in band):
        raise AnalysisError(f"band_hz must be two finite frequencies (low, high) in Hz, got {band_hz!r}")
    low, high = float(band[0]), float(band[1])
    if low <= 0.0 or low >= high:
        raise AnalysisError(f"band_hz must satisfy 0 < low < high, got low={low:g} Hz, high={high:g} Hz")
    if isinstance(max_modes, bool) or not isinstance(max_modes, int) or max_modes < 1:
        raise AnalysisError(f"max_modes must be an integer >= 1, got {max_modes!r}")
    if not (isinstance(resolution_hz, (int, float)) and math.isfinite(resolution_hz) and resolution_hz > 0):
        raise AnalysisError(f"resolution_hz must be a frequency > 0 Hz, got {resolution_hz!r}")
    if resolution_hz * 4 * TONE_MAX_WIDTH_BINS > high - low:
        raise AnalysisError(f"resolution_hz={resolution_hz:g} is too coarse for the band {low:g}-{high:g} Hz: "
                            f"allowed at most {(high - low) / (4 * TONE_MAX_WIDTH_BINS):g} Hz")
    return low, high


def minimum_record_s(resolution_hz: float = DEFAULT_RESOLUTION_HZ) -> float:
    """The shortest record for ``MIN_AVERAGES`` Welch segments of 1 / resolution_hz s, 50 % overlap."""
    return (1.0 + 0.5 * (MIN_AVERAGES - 1)) / resolution_hz


def _channel_matrix(channels: Mapping[str, np.ndarray], sample_rate_hz: float) -> np.ndarray:
    if not channels:
        raise AnalysisError("identify_modes needs at least one channel, got none")
    if not (math.isfinite(sample_rate_hz) and sample_rate_hz > 0):
        raise AnalysisError(f"sample_rate_hz must be a rate > 0 Hz, got {sample_rate_hz!r}")
    arrays = [np.asarray(x, dtype=float) for x in channels.values()]
    sizes = {name: a.shape for name, a in zip(channels, arrays)}
    if any(a.ndim != 1 for a in arrays) or len({a.size for a in arrays}) != 1:
        raise AnalysisError(f"channels must be 1-D arrays of one length, got shapes {sizes}")
    data = np.vstack(arrays)
    if not np.all(np.isfinite(data)):
        raise AnalysisError(f"channels hold {int(np.count_nonzero(~np.isfinite(data)))} non-finite samples")
    return data


# --- FDD -------------------------------------------------------------------------------------------

def _decimated(data: np.ndarray, rate_hz: float, high_hz: float) -> tuple[np.ndarray, float]:
    if high_hz >= 0.45 * rate_hz:
        raise AnalysisError(f"band upper edge {high_hz:g} Hz refused at a sample rate of {rate_hz:g} Hz: "
                            f"allowed below {0.45 * rate_hz:g} Hz")
    factor = int(rate_hz // (DECIMATE_MARGIN * high_hz))
    if factor < 2:
        return data, rate_hz
    return scipy.signal.resample_poly(data, 1, factor, axis=1), rate_hz / factor


def _fdd(data: np.ndarray, rate_hz: float, resolution_hz: float) -> _Fdd:
    """Welch cross-spectral matrix G_ij = E[X_i conj(X_j)] and its SVD per line."""
    nperseg = int(round(rate_hz / resolution_hz))
    n = data.shape[0]
    g = np.empty((nperseg // 2 + 1, n, n), dtype=complex)
    for i in range(n):
        for j in range(i, n):
            f, pxy = scipy.signal.csd(data[j], data[i], fs=rate_hz, window="hann", nperseg=nperseg,
                                      noverlap=nperseg // 2, detrend="constant")
            g[:, i, j] = pxy
            g[:, j, i] = np.conj(pxy)
    u, s, _ = np.linalg.svd(g)
    return _Fdd(f, s, u, rate_hz / nperseg, rate_hz)


def _mac(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """MAC of each vector along the axis -2 of ``a`` (..., channels, k) with the vector ``b``."""
    num = np.abs(np.einsum("...ck,c->...k", a, np.conj(b))) ** 2
    return num / (np.sum(np.abs(a) ** 2, axis=-2) * np.sum(np.abs(b) ** 2))


# --- peaks -----------------------------------------------------------------------------------------

def _db(s: np.ndarray) -> np.ndarray:
    return 10.0 * np.log10(np.maximum(s, np.max(s) * 1e-30 + 1e-300))


def _half_power_width_bins(s: np.ndarray, i: int) -> float:
    """Width (lines) where s stays above s[i] / 2 around i, interpolated; stops at a higher line."""
    half = 0.5 * s[i]

    def reach(step: int) -> float:
        j = i
        while 0 <= j + step < s.size and half < s[j + step] <= s[i]:
            j += step
        if not 0 <= j + step < s.size or s[j + step] > s[i]:
            return float(abs(j - i))
        return abs(j - i) + (s[j] - half) / (s[j] - s[j + step])
    return reach(-1) + reach(1)


def _band_peaks(level_db: np.ndarray, lo: int, hi: int) -> tuple[np.ndarray, np.ndarray]:
    """Peaks in lines [lo, hi) with PROMINENCE_DB of prominence: (indices, prominences in dB)."""
    peaks, props = scipy.signal.find_peaks(level_db[lo:hi], prominence=PROMINENCE_DB)
    return peaks + lo, props["prominences"]


def _tone_lines(size: int, tones: Sequence[int]) -> np.ndarray:
    """The mask of the lines of each tone, ± TONE_GUARD_BINS."""
    mask = np.zeros(size, dtype=bool)
    for t in tones:
        mask[max(t - TONE_GUARD_BINS, 0):t + TONE_GUARD_BINS + 1] = True
    return mask


def _bridged(values: np.ndarray, toned: np.ndarray) -> np.ndarray:
    """``values`` with the tone lines interpolated (dB) from the others."""
    if not toned.any() or toned.all():
        return values.copy()
    idx = np.arange(values.size)
    return np.where(toned, 10.0 ** (np.interp(idx, idx[~toned], _db(values)[~toned]) / 10.0), values)


def _peak_frequency_hz(fdd: _Fdd, level_db: np.ndarray, i: int) -> float:
    """The frequency of the peak at line i, by a parabola through its three lines (dB)."""
    a, b, c = level_db[i - 1:i + 2]
    offset = 0.5 * (a - c) / (a - 2 * b + c) if a - 2 * b + c < 0 else 0.0
    return float(fdd.frequency_hz[i] + offset * fdd.resolution_hz)


def _tones(fdd: _Fdd, lo: int, hi: int) -> list[tuple[int, RejectedPeak]]:
    """(line, peak) of each tone: a peak of s1 under TONE_MAX_WIDTH_BINS wide at half power."""
    level = _db(fdd.s1)
    tones = []
    for i, prom in zip(*_band_peaks(level, lo, hi)):
        width = _half_power_width_bins(fdd.s1, int(i))
        if width < TONE_MAX_WIDTH_BINS:
            tones.append((int(i), RejectedPeak(_peak_frequency_hz(fdd, level, int(i)), "tone",
                                               float(width * fdd.resolution_hz), float(prom))))
    return tones


def _line(fdd: _Fdd, frequency_hz: float) -> int:
    return int(round(frequency_hz / fdd.resolution_hz))


def _mode_peaks(level: np.ndarray, lo: int, hi: int, max_modes: int) -> list[tuple[int, float]]:
    """(line, prominence dB) of the most prominent peaks of the smoothed ``level``, refined on it."""
    smooth = np.convolve(_db(level), np.ones(SMOOTH_BINS) / SMOOTH_BINS, mode="same")
    peaks, prominences = _band_peaks(smooth, lo, hi)
    order = np.argsort(prominences)[::-1][:max_modes]
    half = SMOOTH_BINS // 2
    refined = [(int(max(p - half, 0) + np.argmax(level[max(p - half, 0):p + half + 1])), float(prominences[k]))
               for k, p in zip(order, peaks[order])]
    return sorted(refined)


def _masked_peaks(fdd: _Fdd, s1: np.ndarray, toned: np.ndarray, lo: int, hi: int,
                  first: Sequence[tuple[int, float]]) -> list[tuple[int, int, float]]:
    """(line, line of the masking s1 peak, prominence dB) of each peak of s2 (tones bridged) that may be a
    mode a stronger neighbour masks in s1: with ``PROMINENCE_DB`` (smoothed s2), no s1 peak within an s1
    half-power width of it (that is the s1 peak's leakage into s2), and u1 there no longer the nearest s1
    peak's shape (MAC < ``MAC_THRESHOLD``: the neighbour's bell has ended, another mode shares s1)."""
    if fdd.s.shape[1] < 2 or not first:
        return []
    s2 = _bridged(fdd.s[:, 1], toned)
    taken = [(p, _half_power_width_bins(s1, p)) for p, _ in first]
    found = []
    for p, prom in _mode_peaks(s2, lo, hi, hi - lo):
        q = min(taken, key=lambda t: abs(t[0] - p))[0]
        if all(abs(p - t) > width for t, width in taken) and _mac(fdd.u1[p][:, None], fdd.u1[q])[0] < MAC_THRESHOLD:
            found.append((p, q, prom))
    return found


def _projected(fdd: _Fdd, shape: np.ndarray) -> _Fdd:
    """The FDD of P G P, P = I - u u^H: the cross-spectral matrix with the mode of shape ``u`` filtered out."""
    g = np.einsum("fik,fk,fjk->fij", fdd.u, fdd.s, np.conj(fdd.u))
    proj = np.eye(shape.size) - np.outer(shape, np.conj(shape)) / np.vdot(shape, shape).real
    u, s, _ = np.linalg.svd(proj @ g @ proj)
    return _Fdd(fdd.frequency_hz, s, u, fdd.resolution_hz, fdd.rate_hz)


# --- EFDD ------------------------------------------------------------------------------------------

def _bell(fdd: _Fdd, level: np.ndarray, toned: np.ndarray, peak: int, k: int) -> tuple[int, int, np.ndarray]:
    """[first, last] line of the SDOF bell around ``peak`` of ``level`` (singular value k, tones bridged) and
    its values per line: at each line the singular value whose vector matches the peak's (a neighbour may
    hold s1 there), tone lines bridged."""
    clean = np.flatnonzero(~toned)
    ref = fdd.u[clean[np.argmin(np.abs(clean - peak))] if clean.size else peak, :, k]
    mac = _mac(fdd.u, ref)
    best = np.argmax(mac, axis=1)
    value = np.where(toned, level, fdd.s[np.arange(level.size), best])
    inside = toned | ((mac[np.arange(level.size), best] >= MAC_THRESHOLD)
                      & (value >= level[peak] * 10 ** (-BELL_FLOOR_DB / 10)))
    first, last = peak, peak
    while first > 1 and inside[first - 1]:
        first -= 1
    while last < level.size - 2 and inside[last + 1]:
        last += 1
    return first, last, _bridged(value[first:last + 1], toned[first:last + 1])


def _correlation(fdd: _Fdd, first: int, bell: np.ndarray, fill: tuple[float, float] | None = None) -> np.ndarray:
    """The bell's correlation function (displacement-equivalent), normalised to lag 0; with ``fill``
    (natural frequency Hz, damping ratio) the lines outside the bell hold that SDOF's spectrum, scaled
    to the bell by the median ratio."""
    f = fdd.frequency_hz
    inside = slice(first, first + bell.size)
    spectrum = np.zeros(f.size)
    spectrum[inside] = bell / (2 * np.pi * f[inside]) ** 4
    if fill is not None:
        fn, zeta = fill
        model = 1.0 / ((fn ** 2 - f ** 2) ** 2 + (2 * zeta * fn * f) ** 2)
        scaled = model * np.exp(np.median(np.log(spectrum[inside] / model[inside])))
        spectrum = np.where(np.arange(f.size) == 0, 0.0, scaled)
        spectrum[inside] = bell / (2 * np.pi * f[inside]) ** 4
    n = 2 * (spectrum.size - 1)
    r = np.fft.irfft(spectrum, n)[: n // 2]
    return r / r[0]


def _natural(decay: tuple[float, float, int]) -> tuple[float, float]:
    fd, zeta, _ = decay
    return fd / math.sqrt(1.0 - zeta ** 2), zeta


def _bell_decay(fdd: _Fdd, first: int, bell: np.ndarray) -> tuple[float, float, int] | None:
    """(natural frequency Hz, damping ratio, extrema fitted) of the bell, the cut tails filled."""
    decay = _decay(_correlation(fdd, first, bell), fdd.rate_hz)
    if decay is None:
        return None
    for _ in range(COMPLETION_PASSES):
        decay = _decay(_correlation(fdd, first, bell, _natural(decay)), fdd.rate_hz) or decay
    return (*_natural(decay), decay[2])


def _crossings_and_extrema(r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Zero-crossing positions (samples, interpolated) and each half period's extremum |r| (the first
    half period's is lag 0's, 1)."""
    k = np.flatnonzero(np.signbit(r[:-1]) != np.signbit(r[1:]))
    crossings = k + r[k] / (r[k] - r[k + 1])
    bounds = np.concatenate([[0], k + 1, [r.size]])
    peaks = np.array([a + int(np.argmax(np.abs(r[a:b]))) for a, b in zip(bounds[:-1], bounds[1:]) if b > a])
    return crossings, _parabolic_extrema(np.abs(r), peaks)


def _parabolic_extrema(x: np.ndarray, peaks: np.ndarray) -> np.ndarray:
    """The height of each local maximum of ``x`` at ``peaks``, by a parabola through its three samples."""
    inner = (peaks > 0) & (peaks < x.size - 1)
    heights = x[peaks].astype(float)
    i = peaks[inner]
    a, b, c = x[i - 1], x[i], x[i + 1]
    curvature = a - 2 * b + c
    safe = np.where(curvature < 0, curvature, -1.0)
    heights[inner] = np.where(curvature < 0, b - (a - c) ** 2 / (8 * safe), b)
    return heights


def _fitted_extrema(amplitude: np.ndarray, low: float) -> np.ndarray:
    """Indices of the extrema fitted: after the first ``SKIP_EXTREMA``, at most FIT_RANGE[0], up to the
    first under ``low``."""
    below = np.flatnonzero(amplitude < low)
    end = int(below[0]) if below.size else amplitude.size
    use = np.arange(1 + SKIP_EXTREMA, end)
    return use[amplitude[use] <= FIT_RANGE[0]]


def _decay(r: np.ndarray, rate_hz: float) -> tuple[float, float, int] | None:
    """(damped frequency Hz, damping ratio, extrema fitted) from the correlation; None if it does not decay."""
    crossings, amplitude = _crossings_and_extrema(r)
    use = _fitted_extrema(amplitude, FIT_RANGE[1])
    if use.size < LONG_FIT_EXTREMA:
        use = _fitted_extrema(amplitude, LONG_FIT_FLOOR)
    if use.size < MIN_EXTREMA:
        return None
    slope = np.polyfit(use, np.log(amplitude[use]), 1)[0]
    delta = -2.0 * slope
    if delta <= 0:
        return None
    zeta = delta / math.sqrt(4 * math.pi ** 2 + delta ** 2)
    zc = crossings[:use[-1] + 1]
    if zc.size < 2:
        return None
    half_period = np.polyfit(np.arange(zc.size), zc, 1)[0] / rate_hz
    return float(1.0 / (2.0 * half_period)), float(zeta), int(use.size)


def _shape(u: np.ndarray) -> tuple[complex, ...]:
    big = u[np.argmax(np.abs(u))]
    v = u * np.conj(big) / abs(big) / np.linalg.norm(u)
    return tuple(complex(c) for c in v)


def _efdd(fdd: _Fdd, level: np.ndarray, toned: np.ndarray, peak: tuple[int, float], k: int,
          channels: tuple[str, ...]) -> IdentifiedMode | RejectedPeak:
    """The mode of the peak (line, prominence dB) of ``level``, singular value k (tones bridged)."""
    peak, prominence_db = peak
    width_hz = float(_half_power_width_bins(level, peak) * fdd.resolution_hz)
    peak_hz = float(fdd.frequency_hz[peak])
    if width_hz < TONE_MAX_WIDTH_BINS * fdd.resolution_hz:
        return RejectedPeak(peak_hz, "tone", width_hz, prominence_db)
    first, last, bell = _bell(fdd, level, toned, peak, k)
    decay = _bell_decay(fdd, first, bell)
    if decay is None:
        return RejectedPeak(peak_hz, "no single-mode decay", width_hz, prominence_db)
    fn, zeta, fitted = decay
    return IdentifiedMode(fn, zeta, peak_hz, channels, _shape(fdd.u[peak, :, k]),
                          (last - first + 1) * fdd.resolution_hz, width_hz, prominence_db, fitted)


def _masked_mode(fdd: _Fdd, toned: np.ndarray, found: tuple[int, int, float],
                 channels: tuple[str, ...]) -> IdentifiedMode | None:
    """EFDD of a masked peak on the spectrum with the masking mode's shape (u1 at its peak) filtered out:
    its peak within the s2 peak's half-power width, its natural frequency within the filtered peak's."""
    line, masking, prominence_db = found
    filtered = _projected(fdd, fdd.u1[masking])
    level = _bridged(filtered.s1, toned)
    reach = int(math.ceil(_half_power_width_bins(_bridged(fdd.s[:, 1], toned), line)))
    peak = line - reach + int(np.argmax(level[line - reach:line + reach + 1]))
    mode = _efdd(filtered, level, toned, (peak, prominence_db), 0, channels)
    if not isinstance(mode, IdentifiedMode) or abs(mode.frequency_hz - mode.peak_frequency_hz) > mode.half_power_width_hz:
        return None
    return mode


def _masked_modes(fdd: _Fdd, s1: np.ndarray, toned: np.ndarray, lines: tuple[int, int],
                  first: Sequence[tuple[int, float]], channels: tuple[str, ...]) -> list[IdentifiedMode]:
    """The modes masked in s1 (``_masked_peaks``, ``_masked_mode``), the most prominent first; a candidate
    that fails, or lands within an s1 peak's half-power width (that mode again), is dropped unlisted (s2 is
    mostly the noise floor)."""
    found = [_masked_mode(fdd, toned, c, channels) for c in _masked_peaks(fdd, s1, toned, *lines, first)]
    taken = [(fdd.frequency_hz[p], _half_power_width_bins(s1, p) * fdd.resolution_hz) for p, _ in first]
    new = [m for m in found if m is not None and all(abs(m.frequency_hz - f) > w for f, w in taken)]
    return sorted(new, key=lambda m: -m.prominence_db)


# --- entry points ----------------------------------------------------------------------------------

def identify_modes(channels: Mapping[str, np.ndarray], sample_rate_hz: float,
                   band_hz: Sequence[float] = DEFAULT_BAND_HZ, max_modes: int = DEFAULT_MAX_MODES,
                   resolution_hz: float = DEFAULT_RESOLUTION_HZ, source: str = "") -> ModalIdentification:
    """The modes in ``band_hz`` of simultaneous records ``channels`` (name -> samples, m/s^2)."""
    low, high = check_options(band_hz, max_modes, resolution_hz)
    data = _channel_matrix(channels, float(sample_rate_hz))
    record_s = data.shape[1] / sample_rate_hz
    if record_s < minimum_record_s(resolution_hz):
        raise AnalysisError(f"record of {record_s:.1f} s is too short for a resolution of {resolution_hz:g} Hz: "
                            f"the minimum is {minimum_record_s(resolution_hz):.1f} s ({MIN_AVERAGES} Welch "
                            f"segments of {1 / resolution_hz:g} s, 50 % overlap)")
    work, rate_hz = _decimated(data - data.mean(axis=1, keepdims=True), float(sample_rate_hz), high)
    fdd = _fdd(work, rate_hz, resolution_hz)
    lo, hi = _line(fdd, low), min(_line(fdd, high) + 1, fdd.s1.size)
    tones = _tones(fdd, lo, hi)
    toned = _tone_lines(fdd.s1.size, [line for line, _ in tones])
    s1 = _bridged(fdd.s1, toned)
    names = tuple(channels)
    peaks = _mode_peaks(s1, lo, hi, max_modes)
    found = [_efdd(fdd, s1, toned, p, 0, names) for p in peaks]
    modes = [m for m in found if isinstance(m, IdentifiedMode)]
    modes += _masked_modes(fdd, s1, toned, (lo, hi), peaks, names)[:max_modes - len(modes)]
    rejected = [t for _, t in tones] + [m for m in found if isinstance(m, RejectedPeak)]
    averages = 1 + (work.shape[1] - round(rate_hz / resolution_hz)) // (round(rate_hz / resolution_hz) // 2)
    return ModalIdentification(
        tuple(sorted(modes, key=lambda m: m.frequency_hz)),
        tuple(sorted(rejected, key=lambda p: p.frequency_hz)),
        names, float(sample_rate_hz), rate_hz, record_s, fdd.resolution_hz, (low, high), int(averages), source)


def identify_from_bag(path: Path | str, band_hz: Sequence[float] = DEFAULT_BAND_HZ,
                      max_modes: int = DEFAULT_MAX_MODES,
                      resolution_hz: float = DEFAULT_RESOLUTION_HZ) -> ModalIdentification:
    """``identify_modes`` on a bag's accelerometer channels, over their longest common contiguous span."""
    check_options(band_hz, max_modes, resolution_hz)
    run = load_run(Path(path))
    if not run.accel:
        raise AnalysisError(f"bag {path} holds no accelerometer data: modal identification needs accelerometer "
                            f"topics ({ACCEL}); it has {sorted(run.stats)}")
    channels, rate_hz = bag_channels(run.accel)
    return identify_modes(channels, rate_hz, band_hz, max_modes, resolution_hz, str(path))


# --- bag channels ----------------------------------------------------------------------------------

def _runs(series: AccelSeries) -> list[tuple[int, int, int]]:
    """Contiguous stretches of blocks: (first stamp ns, samples, offset of its first sample)."""
    period_ns = 1e9 / series.sample_rate_hz
    offsets = np.concatenate([[0], np.cumsum(series.block_sizes)])
    runs: list[tuple[int, int, int]] = []
    for k, stamp in enumerate(series.block_stamps_ns):
        size = int(series.block_sizes[k])
        if runs and abs(runs[-1][0] + runs[-1][1] * period_ns - stamp) <= 0.5 * period_ns:
            runs[-1] = (runs[-1][0], runs[-1][1] + size, runs[-1][2])
        else:
            runs.append((int(stamp), size, int(offsets[k])))
    return runs


def _common_span(spans: list[list[tuple[float, float]]]) -> tuple[float, float]:
    common = spans[0]
    for other in spans[1:]:
        common = [(max(a0, b0), min(a1, b1)) for a0, a1 in common for b0, b1 in other if min(a1, b1) > max(a0, b0)]
    return max(common, key=lambda s: s[1] - s[0], default=(0.0, 0.0))


def _samples(series: AccelSeries, start_ns: float, count: int) -> np.ndarray:
    period_ns = 1e9 / series.sample_rate_hz
    for stamp, size, offset in _runs(series):
        if stamp - 0.5 * period_ns <= start_ns < stamp + size * period_ns:
            first = offset + max(0, int(round((start_ns - stamp) / period_ns)))
            return series.samples_mps2[first:min(first + count, offset + size)]
    return np.empty(0)


def _channel_name(series: AccelSeries, all_series: Sequence[AccelSeries]) -> str:
    mounts = [s.mount for s in all_series]
    return series.mount if series.mount and mounts.count(series.mount) == 1 else series.topic


def bag_channels(accel: Mapping[str, AccelSeries]) -> tuple[dict[str, np.ndarray], float]:
    """The accelerometer channels over their longest common contiguous span, and their one sample rate."""
    series = [accel[t] for t in sorted(accel)]
    rates = {s.topic: s.sample_rate_hz for s in series}
    if len(set(rates.values())) != 1:
        raise AnalysisError(f"accelerometer sample rates differ: {rates}; modal identification needs one rate")
    rate_hz = series[0].sample_rate_hz
    period_ns = 1e9 / rate_hz
    spans = [[(float(a), a + n * period_ns) for a, n, _ in _runs(s)] for s in series]
    start_ns, end_ns = _common_span(spans)
    count = int(math.floor((end_ns - start_ns) / period_ns + 1e-6))
    cut = {_channel_name(s, series): _samples(s, start_ns, count) for s in series}
    count = min((x.size for x in cut.values()), default=0)
    if count == 0:
        raise AnalysisError(f"the accelerometer topics {sorted(rates)} share no contiguous span of samples "
                            f"(their blocks never overlap in time)")
    return {name: x[:count] for name, x in cut.items()}, rate_hz


# --- the structure file ----------------------------------------------------------------------------

@dataclass(frozen=True)
class ModeMatch:
    identified: IdentifiedMode
    base: RigMode


@dataclass(frozen=True)
class ModeMatching:
    matches: tuple[ModeMatch, ...]      # by identified frequency
    unmatched: tuple[IdentifiedMode, ...]


def match_modes(modes: Sequence[IdentifiedMode], base: RigStructure,
                max_frequency_ratio: float = MAX_FREQUENCY_RATIO) -> ModeMatching:
    """Each identified mode to the nearest base mode in log-frequency, each base mode at most once,
    within ``max_frequency_ratio``; the closest pairs first. A base mode on the rock contact is matched
    at its file frequency (the packaged cutterhead mode's value at 5 kN); pass
    ``base.at_rock_stiffness(k_rock)`` for the record's load."""
    pairs = sorted((abs(math.log(m.frequency_hz / b.natural_frequency_hz)), i, j)
                   for i, m in enumerate(modes) for j, b in enumerate(base.modes))
    taken: dict[int, int] = {}
    for distance, i, j in pairs:
        if distance <= math.log(max_frequency_ratio) and i not in taken and j not in taken.values():
            taken[i] = j
    matches = tuple(ModeMatch(modes[i], base.modes[j]) for i, j in sorted(taken.items()))
    return ModeMatching(matches, tuple(m for i, m in enumerate(modes) if i not in taken))


def _identified_source(identification: ModalIdentification, bag_name: str) -> str:
    return (f"identified by FDD/EFDD from {bag_name}, {identification.record_s:.0f} s of "
            f"{', '.join(identification.channels)} at {identification.sample_rate_hz:g} Hz, resolution "
            f"{identification.resolution_hz:g} Hz, band {identification.band_hz[0]:g}-"
            f"{identification.band_hz[1]:g} Hz (tbm-rig calibrate modal)")


def _replaced(mode: RigMode, identified: IdentifiedMode, source: str) -> RigMode:
    prov = Provenance(Kind.CHOSEN_TO_MATCH, f"{source}; MAC bell {identified.mac_width_hz:.2f} Hz")
    kept = {k: v for k, v in mode.provenance.items() if k not in ("natural_frequency_hz", "damping_ratio")}
    provenance = {**kept, "natural_frequency_hz": prov, "damping_ratio": prov}
    try:   # an identified frequency is the record's: a rock-contact mode keeps it, no longer follows the load
        return dataclasses.replace(mode, natural_frequency_hz=float(identified.frequency_hz),
                                   damping_ratio=float(identified.damping_ratio), provenance=provenance,
                                   stiffness_from="")
    except ModelInputError as exc:
        raise AnalysisError(f"the mode identified at {identified.frequency_hz:.3f} Hz cannot replace base mode "
                            f"{mode.name!r}: {exc}") from None


def structure_from_identification(identification: ModalIdentification, base: RigStructure, bag_name: str,
                                  max_frequency_ratio: float = MAX_FREQUENCY_RATIO) -> RigStructure:
    """``base`` with the frequency and damping of each matched mode replaced by the identified ones.

    Masses, shape coefficients, roles and the unmatched base modes stay the base's (with their
    provenance first, so the file's per-mode kind/source stays theirs); identified modes that match
    no base mode are not added (``match_modes`` lists them)."""
    source = _identified_source(identification, bag_name)
    matching = match_modes(identification.modes, base, max_frequency_ratio)
    new = {m.base.name: _replaced(m.base, m.identified, source) for m in matching.matches}
    names = ", ".join(new) or "none"
    provenance = (f"natural frequencies and damping ratios of {names} {source}; modal masses, mode shapes and "
                  f"the other modes from the base structure ({base.provenance or 'no provenance given'}): "
                  f"output-only identification gives no modal mass")
    return dataclasses.replace(base, modes=tuple(new.get(m.name, m) for m in base.modes), provenance=provenance)


_COLUMNS = (Column("f Hz", 9, ">"), Column("zeta", 7, ">", 2), Column("bell Hz", 8, ">", 2),
            Column("replaces", 20, "<", 2), Column("was f Hz", 9, ">"), Column("was zeta", 8, ">", 2))


def identification_text(identification: ModalIdentification, matching: ModeMatching) -> str:
    """The identified modes as a table, with the base mode each replaced and its previous values."""
    base_of = {m.identified: m.base for m in matching.matches}
    rows = []
    for m in identification.modes:
        b = base_of.get(m)
        rows.append([fmt(m.frequency_hz), f"{m.damping_ratio:.4f}", fmt(m.mac_width_hz, 3),
                     b.name if b else "(no base mode)", fmt(b.natural_frequency_hz) if b else fmt(None),
                     f"{b.damping_ratio:.4f}" if b else fmt(None)])
    head = (f"modal identification (FDD/EFDD) of {identification.source or 'the record'}: "
            f"{identification.record_s:.1f} s of {', '.join(identification.channels)} at "
            f"{identification.sample_rate_hz:g} Hz (analysed at {identification.analysis_rate_hz:g} Hz), "
            f"resolution {identification.resolution_hz:g} Hz, {identification.averages} averages, band "
            f"{identification.band_hz[0]:g}-{identification.band_hz[1]:g} Hz")
    lines = [head, text_table(_COLUMNS, rows) if rows else "no mode found in the band"]
    lines += [f"rejected peak at {p.frequency_hz:.3f} Hz: {p.reason} (half-power width {p.half_power_width_hz:.3f} Hz)"
              for p in identification.rejected]
    return "\n".join(lines)

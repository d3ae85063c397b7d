"""Surrogate-data test for nonlinear determinism: is a measured series told apart from linear noise?

A positive Rosenstein exponent does not make a series chaotic: noise gives one too (neighbours
separate at once, whatever the dynamics). The null hypothesis tested here is "a static monotonic
transform of a stationary linear Gaussian process" (Theiler et al. 1992, Physica D 58, 77;
Schreiber & Schmitz 2000, Physica D 142, 346). Surrogates that obey the null and keep the
series' amplitude distribution exactly and its power spectrum closely are made by IAAFT
(iterative amplitude-adjusted Fourier transform, Schreiber & Schmitz 1996, Phys. Rev. Lett. 77,
635); `phase_randomised` gives the plain Fourier surrogates (Gaussian null, spectrum exact).

Discriminating statistic (choice): the out-of-sample nonlinear prediction error
(`prediction_error`), a local-constant predictor in a delay embedding (Sugihara & May 1990,
Nature 344, 734; Kantz & Schreiber, Nonlinear Time Series Analysis, 2nd ed. 2004, §4.2). A
deterministic signal is better predicted from its own nearest neighbours than any linear process
with its spectrum, so the one-sided test rejects when the original's error is below all its
surrogates'. Schreiber & Schmitz (2000, §5) find it among the most powerful statistics and, unlike
a Lyapunov estimate, it needs no choice of a scaling range and is cheap (one k-d tree per series).
Rank test (Theiler et al. 1992): with `SURROGATES` = 19 the false-rejection probability of a
series that obeys the null is 1/20, the one-sided 95 % level.

A periodic series whose length is not a whole number of periods leaks in the FFT, and its
surrogates differ from it for that reason alone; `end_matched` picks the stretch of the series
whose ends match best (Schreiber & Schmitz 2000, §4.3) before surrogates are made.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.spatial

import tbm_rig_ros.analysis.checks as checks
from tbm_rig_ros.analysis.errors import AnalysisError

SURROGATES = 19
"""Rank test at 95 %, one-sided: 1/(19 + 1) = 0.05 (Theiler et al. 1992)."""
IAAFT_MAX_ITERATIONS = 100
"""Choice: IAAFT stops when the ranks no longer change, or after this many iterations (Rössler: the
spectrum's relative error 0.0038 after 100, 0.0034 after 200)."""
NEIGHBOURS = 4
"""Choice: neighbours averaged by the local-constant predictor."""
MAX_SAMPLES = 4096
"""Choice: series longer than this are tested on an end-matched stretch of at most this length (runtime)."""
END_SHRINK_FRACTION = 0.1
"""Choice: `end_matched` may shorten the stretch by up to this fraction to match its ends."""
MAX_PRIME_FACTOR = 97
"""Choice: `end_matched` tries only lengths without a larger prime factor (FFT speed; 181 of the
497 lengths 3600-4096 qualify; with 23, 58 did and two incommensurate tones leaked into a rejection)."""
END_WINDOW = 32
"""Choice: samples over which `end_matched` compares the stretch's end with what precedes its start."""


@dataclass(frozen=True)
class SurrogateTest:
    """One surrogate test: the original's statistic, its surrogates', and the decision."""

    statistic: float
    """Normalised prediction error of the original (1 = no better than the mean)."""
    surrogate_statistics: tuple[float, ...]
    rejects: bool
    """True: the original's error is below every surrogate's: not linear Gaussian noise (95 %)."""
    samples: int
    """Length of the stretch tested."""


def _positive_int(name: str, value, low: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
        raise AnalysisError(f"argument {name!r} must be an integer ≥ {low}; got {value!r}")
    return int(value)


def iaaft(x, n_surrogates: int, rng: np.random.Generator,
          max_iterations: int = IAAFT_MAX_ITERATIONS) -> np.ndarray:
    """(n_surrogates, len(x)) IAAFT surrogates of `x`: each a permutation of `x` (the amplitude
    distribution exactly), with the periodogram of `x` to within the iteration's convergence.

    Schreiber & Schmitz (1996): start from a random shuffle; alternately impose the Fourier
    amplitudes of `x` (keeping the phases) and the values of `x` (keeping the rank order), until
    the rank order is unchanged or `max_iterations`. The last step is the rank order, so the
    result is exactly a permutation of `x`."""
    sig = checks.series("x", x, min_len=4)
    n = _positive_int("n_surrogates", n_surrogates)
    iterations = _positive_int("max_iterations", max_iterations)
    if not isinstance(rng, np.random.Generator):
        raise AnalysisError(f"argument 'rng' must be a numpy Generator (np.random.default_rng(seed)); got {rng!r}")
    values = np.sort(sig)
    amplitude = np.abs(np.fft.rfft(sig))
    surr = np.array([rng.permutation(sig) for _ in range(n)])
    order = np.argsort(surr, axis=1)
    active = np.arange(n)
    for _ in range(iterations):
        spectrum = np.fft.rfft(surr[active], axis=1)
        unit = spectrum / np.maximum(np.abs(spectrum), np.finfo(float).tiny)
        new_order = np.argsort(np.fft.irfft(amplitude * unit, n=sig.size, axis=1), axis=1)
        surr[active[:, None], new_order] = values
        moved = np.any(new_order != order[active], axis=1)
        order[active] = new_order
        active = active[moved]
        if active.size == 0:
            break
    return surr


def phase_randomised(x, n_surrogates: int, rng: np.random.Generator) -> np.ndarray:
    """(n_surrogates, len(x)) Fourier surrogates: the periodogram of `x` exactly, random phases
    (uniform on [0, 2π); the mean and, for even lengths, the Nyquist bin kept real). Their values
    are Gaussian whatever the distribution of `x` (Theiler et al. 1992, algorithm 1)."""
    sig = checks.series("x", x, min_len=4)
    n = _positive_int("n_surrogates", n_surrogates)
    if not isinstance(rng, np.random.Generator):
        raise AnalysisError(f"argument 'rng' must be a numpy Generator (np.random.default_rng(seed)); got {rng!r}")
    spectrum = np.fft.rfft(sig)
    phases = np.exp(1j * rng.uniform(0.0, 2 * np.pi, size=(n, spectrum.size)))
    phases[:, 0] = 1.0
    if sig.size % 2 == 0:
        phases[:, -1] = 1.0
    return np.fft.irfft(spectrum * phases, n=sig.size, axis=1)


def end_matched(x, length: int, shrink_fraction: float = END_SHRINK_FRACTION,
                window: int = END_WINDOW) -> np.ndarray:
    """The stretch x[s : s + n] of `length` samples or down to `shrink_fraction` fewer whose ends join best.

    Cost: Σ_{j=1..window} (x[s − j] − x[s + n − j])², the squared mismatch between the `window`
    samples before the start and the stretch's last `window` samples, i.e. how far the stretch is
    from wrapping around like the series continues (the idea of Schreiber & Schmitz 2000, §4.3,
    end-point mismatch, over a window so that noise averages out; a periodic signal gets a whole
    number of periods). Its FFT then leaks least, and so do its surrogates."""
    sig = checks.series("x", x, min_len=4)
    n_max = _positive_int("length", length, 4)
    w = _positive_int("window", window)
    if n_max + w > sig.size:
        raise AnalysisError(f"argument 'length' must be ≤ len(x) − window = {sig.size - w}; got {length!r}")
    best, best_cost = (w, n_max), np.inf
    for n in range(n_max, max(4, int(n_max * (1.0 - shrink_fraction))) - 1, -1):
        if _largest_prime_factor(n) > MAX_PRIME_FACTOR:
            continue                # the surrogates' FFTs: 2-4x slower for a large prime factor
        c = np.concatenate(([0.0], np.cumsum((sig[:-n] - sig[n:]) ** 2)))   # c[k] = Σ_{i<k} (x[i] − x[i+n])²
        starts = np.arange(w, sig.size - n + 1)
        cost = c[starts] - c[starts - w]
        i = int(np.argmin(cost))
        if cost[i] < best_cost:
            best, best_cost = (int(starts[i]), n), float(cost[i])
    return sig[best[0]: best[0] + best[1]]


def _largest_prime_factor(n: int) -> int:
    factor, largest = 2, 1
    while factor * factor <= n:
        while n % factor == 0:
            largest, n = factor, n // factor
        factor += 1
    return max(largest, n) if n > 1 else largest


def prediction_error(x, embedding_dim: int, delay_samples: int, horizon_samples: int,
                     neighbours: int = NEIGHBOURS) -> float:
    """Normalised out-of-sample prediction error of a local-constant predictor.

    Delay vectors (x[i], x[i+τ], …, x[i+(m−1)τ]) of the first half of the series are the library;
    each vector of the second half is predicted `horizon_samples` past its last coordinate as the
    mean of what followed its `neighbours` nearest library vectors (Euclidean). Returns the RMS
    error over the second half divided by the series' standard deviation (1: no better than the
    mean; 0: perfect). Out of sample, so no Theiler window is needed."""
    sig = checks.series("x", x, min_len=4)
    m = _positive_int("embedding_dim", embedding_dim)
    tau = _positive_int("delay_samples", delay_samples)
    h = _positive_int("horizon_samples", horizon_samples)
    k = _positive_int("neighbours", neighbours)
    span = (m - 1) * tau + h
    n_vec = sig.size - span
    half = n_vec // 2
    if half < k + 1:
        raise AnalysisError(f"argument 'x' is too short ({sig.size} samples) for embedding_dim={m}, "
                            f"delay_samples={tau}, horizon_samples={h} and {k} neighbours")
    scale = float(np.std(sig))
    if scale == 0.0:
        raise AnalysisError("argument 'x' is constant: its prediction error is undefined")
    emb = np.column_stack([sig[i * tau: i * tau + n_vec] for i in range(m)])
    future = sig[span: span + n_vec]
    _, idx = scipy.spatial.cKDTree(emb[:half]).query(emb[half:], k=k)
    predicted = np.mean(future[idx.reshape(n_vec - half, k)], axis=1)
    return float(np.sqrt(np.mean((predicted - future[half:]) ** 2)) / scale)


def surrogate_test(x, embedding_dim: int, delay_samples: int, horizon_samples: int | None = None, *,
                   n_surrogates: int = SURROGATES, seed: int = 0,
                   max_samples: int = MAX_SAMPLES) -> SurrogateTest:
    """IAAFT rank test of `x` against the linear-Gaussian-noise null, on the prediction error.

    The test runs on the end-matched stretch (`end_matched`) of at most min(`max_samples`, 90 % of
    the series − `END_WINDOW`) samples, up to `END_SHRINK_FRACTION` shorter (runtime, and room to
    match the ends). `horizon_samples` defaults to the delay. `seed` seeds `np.random.default_rng`:
    the same series and seed give the same result. Rejects when the original's error is smaller
    than every surrogate's (one-sided; 95 % with the default 19 surrogates). A rejection says "not
    linear Gaussian noise", which chaos needs but does not prove (Schreiber & Schmitz 2000, §6)."""
    sig = checks.series("x", x, min_len=2 * END_WINDOW + 16)
    cap = _positive_int("max_samples", max_samples, 16)
    n = _positive_int("n_surrogates", n_surrogates)
    length = min(cap, int(0.9 * sig.size) - END_WINDOW)
    stretch = end_matched(sig, length)
    h = delay_samples if horizon_samples is None else horizon_samples
    stat = prediction_error(stretch, embedding_dim, delay_samples, h)
    surr = iaaft(stretch, n, np.random.default_rng(seed))
    stats = tuple(prediction_error(s, embedding_dim, delay_samples, h) for s in surr)
    return SurrogateTest(stat, stats, bool(stat < min(stats)), stretch.size)

"""Nonlinear-dynamics measures: phase trajectory, Poincaré section, largest Lyapunov exponent.

Pure numpy/scipy, on plain arrays (model output or recorded data). SI throughout: times in s,
exponents in 1/s. Section 3.4 of the paper reads motion from phase trajectories and Poincaré
sections (1 point = period-1, N points = period-N, closed curve = quasi-periodic, cloud = chaos);
this module adds the largest Lyapunov exponent — Benettin's method for a model f(t, x),
Rosenstein's for measured series — so the classification does not rest on pictures alone.

Noise also makes a cloud and a positive Rosenstein exponent. `classify_motion` therefore has four
classes (`MotionType`): periodic, quasi-periodic, chaotic, and "indistinguishable from noise"; for
a measured series "chaotic" needs the surrogate test (`analysis.surrogates`) to reject linear
Gaussian noise as well, and a cloud it cannot tell from its surrogates is noise. Section points
count as distinct only beyond the section's own noise (`section_noise`, `point_tolerance`), so a
periodic signal with 10 % noise shows its period's clusters, not hundreds of points.

How many points a periodic section shows depends on the sampling period: once per revolution
and once per roller pass give different counts for the same motion. `poincare_section` takes
`period_s` from the caller, who must state which convention it is.
"""

from __future__ import annotations

from enum import Enum
from typing import Callable, Sequence

import numpy as np
import scipy.spatial

import tbm_rig_ros.analysis.checks as checks
from tbm_rig_ros.analysis.errors import AnalysisError


class MotionType(str, Enum):
    """Result of `classify_motion`; members compare equal to their string values."""

    PERIODIC = "periodic"
    QUASI_PERIODIC = "quasi-periodic"
    CHAOTIC = "chaotic"
    NOISE = "indistinguishable from noise"
    """A section cloud whose series the surrogate test cannot tell from linear Gaussian noise."""


def _int_at_least(name: str, value, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
        raise AnalysisError(f"argument {name!r} must be an integer ≥ {low}; got {value!r}")
    return int(value)


def phase_trajectory(signal, sample_rate_hz: float) -> tuple[np.ndarray, np.ndarray]:
    """(signal, d signal/dt): the phase-plane pair for a sampled signal.

    The derivative is by second-order central differences (one-sided second-order at both ends,
    `numpy.gradient`). Pass displacement to get the paper's (x, ẋ) plane; passing acceleration
    gives (a, da/dt). Integrating a measured acceleration to velocity drifts and needs a
    high-pass the caller must choose, so it is deliberately not done here.
    """
    x = checks.series("signal", signal, min_len=3)
    fs = checks.positive("sample_rate_hz", sample_rate_hz)
    return x, np.gradient(x, 1.0 / fs, edge_order=2)


def poincare_section(t_s, x, v, period_s: float, phase_s: float = 0.0,
                     skip_periods: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Stroboscopic Poincaré section: (x, v) linearly interpolated at t = phase_s + k·period_s.

    All integer k with the sample time inside [t_s[0], t_s[-1]] are used, after dropping the
    first `skip_periods` of them (transients). `period_s` is the forcing period of the caller's
    convention (one revolution, one roller pass, ...), and fixes how many points a periodic
    motion shows.
    """
    t = checks.series("t_s", t_s)
    xs = checks.series("x", x)
    vs = checks.series("v", v)
    if xs.size != t.size or vs.size != t.size:
        raise AnalysisError(f"arguments 'x' and 'v' must have the length of 't_s' ({t.size}); "
                            f"got {xs.size} and {vs.size}")
    if np.any(np.diff(t) <= 0):
        raise AnalysisError("argument 't_s' must be strictly increasing")
    period = checks.positive("period_s", period_s)
    phase = float(phase_s)
    if not np.isfinite(phase):
        raise AnalysisError(f"argument 'phase_s' must be a finite number; got {phase_s!r}")
    skip = _int_at_least("skip_periods", skip_periods, 0)
    eps = 1e-9 * period
    k0 = int(np.ceil((t[0] - phase - eps) / period))
    k1 = int(np.floor((t[-1] - phase + eps) / period))
    times = phase + period * np.arange(k0 + skip, k1 + 1)
    return np.interp(times, t, xs), np.interp(times, t, vs)


def _points(name: str, points) -> np.ndarray:
    arr = np.asarray(points, dtype=float)
    if arr.ndim == 1:
        arr = arr[:, None]
    if arr.ndim != 2 or arr.shape[0] < 1 or not np.all(np.isfinite(arr)):
        raise AnalysisError(f"argument {name!r} must be finite points of shape (n,) or (n, d) with "
                            f"n ≥ 1, e.g. np.column_stack((x, v)); got shape {np.shape(points)}")
    return arr


def count_distinct_points(points, tol: float) -> int:
    """Number of clusters of `points` (shape (n,) or (n, d)): a point within Euclidean distance
    `tol` (absolute, in the points' units) of an earlier cluster's first point joins it."""
    return len(_cluster_leaders(_points("points", points), checks.positive("tol", tol)))


def _cluster_leaders(pts: np.ndarray, tol: float) -> np.ndarray:
    """The first point of each cluster: a point farther than ``tol`` from every earlier leader leads one."""
    reps = np.empty_like(pts)
    n = 0
    for p in pts:
        if n == 0 or np.min(np.sqrt(np.sum((reps[:n] - p) ** 2, axis=1))) > tol:
            reps[n] = p
            n += 1
    return reps[:n]


REL_POINT_TOL = 1e-3
"""Default distinct-point tolerance for `classify_motion`, relative to the section's extent."""
LYAPUNOV_TOL_PER_S = 0.05
"""Default: a largest exponent above this (1/s) counts as chaos."""
MAX_PERIOD = 32
"""Default: the longest period-N still called periodic (the paper reports 13 points)."""
NOISE_TOL_SIGMAS = 6.0
"""Choice: points within this many section-noise sigmas (`section_noise`) are one: two draws of one
Gaussian cluster are farther apart with probability ≤ exp(-36/4) = 1.2e-4 (isotropic 2-D; less if not)."""
MAX_NOISE_FRACTION = 0.08
"""Choice: section noise (`section_noise`, in units of the trajectory's span) above this makes the
section a cloud. Measured on the known-answer signals (tests/analysis/test_surrogates.py,
tests/paper/test_speed_sweep_classes.py): period-1 with 10 % noise 0.030 (low-passed) and 0.058
(the 3X tone through the paper's filter, whose (a, da/dt) plane keeps much of the noise); white
noise through that filter 0.119, AR(1) 0.16, Lorenz 0.19. 0.08 sits between 0.058 and 0.119."""
ORDER_FRACTION = 0.9
"""Choice: a period-N section revisits its clusters in order (k and k + N in the same one) at least this often."""


def section_noise(points, max_lag: int = MAX_PERIOD) -> float:
    """Noise of a Poincaré section, from repetition: √(Σ σ_i²) over its coordinates (points' units).

    Estimator: the lag N = 1 … min(max_lag, n // 2) whose pairs (k, k + N) have the smallest median
    distance is taken as the period; for the true period those pairs differ by noise alone, two
    independent draws of N(0, σ_i²) in coordinate i, so σ_i = MAD of the differences / (0.6745 √2)
    (robust to a few outliers). For a cloud every lag's differences are the cloud's size, for a
    quasi-periodic section the drift along the curve over the lag: the estimate is then an upper
    bound on the noise, and `classify_motion` uses it only when it is small against the trajectory
    (`MAX_NOISE_FRACTION`) and checks the clusters are revisited in order. 0.0 below 2 points."""
    pts = _points("points", points)
    lags = range(1, min(_int_at_least("max_lag", max_lag, 1), pts.shape[0] // 2) + 1)
    if len(lags) == 0:
        return 0.0
    best = min(lags, key=lambda n: float(np.median(np.linalg.norm(pts[n:] - pts[:-n], axis=1))))
    diff = pts[best:] - pts[:-best]
    mad = np.median(np.abs(diff - np.median(diff, axis=0)), axis=0)
    return float(np.sqrt(np.sum((mad / (0.6745 * np.sqrt(2.0))) ** 2)))


def point_tolerance(section_points, *, point_tol: float | None = None, scale: float | None = None,
                    max_period: int = MAX_PERIOD) -> float:
    """The distinct-point tolerance `classify_motion` uses: `point_tol` (default `REL_POINT_TOL` ×
    the section's largest span, 1e-12 if all points coincide), widened to `NOISE_TOL_SIGMAS` ×
    `section_noise` when that noise is at most `MAX_NOISE_FRACTION` × `scale` (the trajectory's
    extent in the points' units; default the section's largest span) and the section is periodic at
    the wider tolerance (≤ `max_period` clusters, each visited twice on average, in order). So a
    periodic section counts its clusters, not its noisy points, and any other keeps `point_tol`."""
    pts = _points("section_points", section_points)
    span = float(np.max(np.ptp(pts, axis=0)))
    if point_tol is None:
        tol = REL_POINT_TOL * span if span > 0 else 1e-12
    else:
        tol = checks.positive("point_tol", point_tol)
    sigma = section_noise(pts)
    extent = span if scale is None else checks.positive("scale", scale)
    if sigma > MAX_NOISE_FRACTION * extent or NOISE_TOL_SIGMAS * sigma <= tol:
        return tol
    wide = NOISE_TOL_SIGMAS * sigma
    return wide if _periodic_at(pts, wide, _int_at_least("max_period", max_period, 1)) else tol


def _periodic_at(pts: np.ndarray, tol: float, max_period: int) -> bool:
    n_distinct = count_distinct_points(pts, tol)
    return n_distinct <= max_period and pts.shape[0] >= 2 * n_distinct and _revisits_in_order(pts, tol, n_distinct)


def is_cloud(section_points, *, scale: float | None = None) -> bool:
    """True if the section does not repeat to within `MAX_NOISE_FRACTION` × `scale` at any lag up
    to `MAX_PERIOD` (see `section_noise`): a cloud, not points or a curve."""
    pts = _points("section_points", section_points)
    extent = float(np.max(np.ptp(pts, axis=0))) if scale is None else checks.positive("scale", scale)
    return section_noise(pts) > MAX_NOISE_FRACTION * extent


def _revisits_in_order(pts: np.ndarray, tol: float, n_clusters: int) -> bool:
    """Each point's nearest cluster representative equals that of the point n_clusters later."""
    reps = _cluster_leaders(pts, tol)
    labels = np.argmin(np.linalg.norm(pts[:, None, :] - reps[None, :, :], axis=2), axis=1)
    same = labels[n_clusters:] == labels[:-n_clusters]
    return bool(np.mean(same) >= ORDER_FRACTION)


def classify_motion(section_points, lyapunov: float, *, point_tol: float | None = None,
                    lyapunov_tol_per_s: float = LYAPUNOV_TOL_PER_S,
                    max_period: int = MAX_PERIOD, scale: float | None = None,
                    surrogate_rejects: bool | None = None) -> MotionType:
    """Periodic, quasi-periodic, chaotic or indistinguishable from noise, from a Poincaré section,
    the largest exponent and (for a measured series) the surrogate test's decision.

    Thresholds (documented defaults, all overridable):
    - lyapunov > `lyapunov_tol_per_s` (1/s) and the surrogate test rejects linear Gaussian noise
      (`surrogate_rejects` True; None: no test, for an exponent from a model's own equations)
                                                                → chaotic;
    - otherwise, N distinct section points (tolerance `point_tolerance`: `point_tol`, widened to
      the section's noise level when that is small against `scale`) with N ≤ `max_period`, every
      cluster visited at least twice on average (n_points ≥ 2N) and visited in order (point k and
      k + N in one cluster for `ORDER_FRACTION` of k)           → periodic (period-N);
    - otherwise, a cloud (`is_cloud`) that the surrogate test did not tell from noise
      (`surrogate_rejects` False)                                → indistinguishable from noise;
    - otherwise                                                 → quasi-periodic.
    `scale` is the trajectory's extent in the points' units (callers that divide the section by the
    trajectory's span pass 1.0); default the section's own largest span. A section too short to
    repeat is never called periodic: use more periods.
    """
    pts = _points("section_points", section_points)
    lam = float(lyapunov)
    if not np.isfinite(lam):
        raise AnalysisError(f"argument 'lyapunov' must be a finite number (1/s); got {lyapunov!r}")
    lam_tol = checks.positive("lyapunov_tol_per_s", lyapunov_tol_per_s)
    period_max = _int_at_least("max_period", max_period, 1)
    if surrogate_rejects is not None and not isinstance(surrogate_rejects, (bool, np.bool_)):
        raise AnalysisError(f"argument 'surrogate_rejects' must be True, False or None; got {surrogate_rejects!r}")
    if lam > lam_tol and surrogate_rejects is not False:
        return MotionType.CHAOTIC
    if _periodic_at(pts, point_tolerance(pts, point_tol=point_tol, scale=scale, max_period=period_max), period_max):
        return MotionType.PERIODIC
    if surrogate_rejects is False and is_cloud(pts, scale=scale):
        return MotionType.NOISE
    return MotionType.QUASI_PERIODIC


def _rk4_step(rhs, t: float, x: np.ndarray, dt: float) -> np.ndarray:
    k1 = np.asarray(rhs(t, x), dtype=float)
    k2 = np.asarray(rhs(t + dt / 2, x + dt / 2 * k1), dtype=float)
    k3 = np.asarray(rhs(t + dt / 2, x + dt / 2 * k2), dtype=float)
    k4 = np.asarray(rhs(t + dt, x + dt * k3), dtype=float)
    return x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def largest_lyapunov_benettin(rhs: Callable[[float, np.ndarray], np.ndarray], x0, dt: float,
                              n_steps: int, renorm_every: int, d0: float = 1e-8, t0: float = 0.0,
                              n_transient_steps: int = 0) -> float:
    """Largest Lyapunov exponent (1/s) of ẋ = rhs(t, x) by Benettin's method.

    A reference and a perturbed trajectory (initial separation `d0` along (1, ..., 1)/√n) are
    integrated with fixed-step RK4 (step `dt`); every `renorm_every` steps the log of the growth
    of the separation is summed and the separation rescaled to `d0`. λ = Σ ln(d/d0) / elapsed
    time over the complete renormalisation blocks in `n_steps` (a trailing partial block is
    ignored). `n_transient_steps` steps of the reference alone are run first. Separation is the
    Euclidean norm of the full state (scale states with mixed units if needed).
    """
    if not callable(rhs):
        raise AnalysisError(f"argument 'rhs' must be callable f(t, x); got {rhs!r}")
    x = checks.series("x0", x0, min_len=1).copy()
    step = checks.positive("dt", dt)
    steps = _int_at_least("n_steps", n_steps, 1)
    block = _int_at_least("renorm_every", renorm_every, 1)
    if block > steps:
        raise AnalysisError(f"argument 'renorm_every' must be ≤ n_steps ({steps}); got {renorm_every!r}")
    sep0 = checks.positive("d0", d0)
    transient = _int_at_least("n_transient_steps", n_transient_steps, 0)
    t = float(t0)
    for _ in range(transient):
        x = _rk4_step(rhs, t, x, step)
        t += step
    y = x + sep0 * np.ones_like(x) / np.sqrt(x.size)
    log_sum = 0.0
    n_blocks = steps // block
    for _ in range(n_blocks):
        for _ in range(block):
            x = _rk4_step(rhs, t, x, step)
            y = _rk4_step(rhs, t, y, step)
            t += step
        sep = float(np.linalg.norm(y - x))
        if not np.isfinite(sep) or sep == 0.0 or not np.all(np.isfinite(x)):
            raise AnalysisError(f"argument 'rhs' produced a non-finite or collapsed trajectory at "
                                f"t = {t:g} s (separation {sep!r}); reduce 'dt' or 'renorm_every'")
        log_sum += np.log(sep / sep0)
        y = x + (y - x) * (sep0 / sep)
    return log_sum / (n_blocks * block * step)


def _fit_range(fit_range_samples) -> tuple[int, int]:
    if isinstance(fit_range_samples, (int, np.integer)) and not isinstance(fit_range_samples, bool):
        start, stop = 0, int(fit_range_samples)
    else:
        try:
            start, stop = (int(v) for v in fit_range_samples)
        except (TypeError, ValueError):
            start, stop = -1, -1
    if start < 0 or stop - start < 2:
        raise AnalysisError("argument 'fit_range_samples' must be an int ≥ 2 or a pair "
                            f"(start, stop) with 0 ≤ start and stop - start ≥ 2; got {fit_range_samples!r}")
    return start, stop


def largest_lyapunov_rosenstein(x, sample_rate_hz: float, embedding_dim: int, delay_samples: int,
                                min_separation_samples: int,
                                fit_range_samples: int | Sequence[int]) -> float:
    """Largest Lyapunov exponent (1/s) of a measured series, Rosenstein et al. (1993).

    The series is embedded in `embedding_dim` dimensions with delay `delay_samples`; each point's
    nearest neighbour (Euclidean) more than `min_separation_samples` away in time is found; the
    mean over pairs of ln(distance after k samples) is fitted by least squares against k/fs for
    k in `fit_range_samples` (int n → k = 0..n-1, or a pair (start, stop) → k = start..stop-1).
    The fit range must lie in the linear (pre-saturation) part of the divergence curve: choose it
    from `rosenstein_divergence`. Pairs at zero distance are left out of the mean.
    """
    k, mean_log = rosenstein_divergence(x, embedding_dim, delay_samples, min_separation_samples,
                                        _fit_range(fit_range_samples)[1])
    start, stop = _fit_range(fit_range_samples)
    fs = checks.positive("sample_rate_hz", sample_rate_hz)
    slope = np.polyfit(k[start:stop] / fs, mean_log[start:stop], 1)[0]
    return float(slope)


def rosenstein_divergence(x, embedding_dim: int, delay_samples: int, min_separation_samples: int,
                          n_samples: int) -> tuple[np.ndarray, np.ndarray]:
    """(k, mean ln d(k)) for k = 0..n_samples-1: the divergence curve Rosenstein's slope is fit to."""
    sig = checks.series("x", x)
    m = _int_at_least("embedding_dim", embedding_dim, 1)
    tau = _int_at_least("delay_samples", delay_samples, 1)
    theiler = _int_at_least("min_separation_samples", min_separation_samples, 0)
    n_k = _int_at_least("n_samples", n_samples, 1)
    n_emb = sig.size - (m - 1) * tau
    n_cand = n_emb - n_k + 1
    if n_cand < 2 * theiler + 3:
        raise AnalysisError(f"argument 'x' is too short ({sig.size} samples) for embedding_dim={m}, "
                            f"delay_samples={tau}, min_separation_samples={theiler} and a "
                            f"{n_k}-sample fit range")
    emb = np.column_stack([sig[i * tau: i * tau + n_emb] for i in range(m)])
    cand = emb[:n_cand]
    i_pts = np.arange(n_cand)
    j_pts = _nearest_outside_window(cand, theiler)
    ks = np.arange(n_k)
    dist = np.linalg.norm(emb[i_pts[:, None] + ks] - emb[j_pts[:, None] + ks], axis=2)
    with np.errstate(divide="ignore"):
        logd = np.where(dist > 0, np.log(np.where(dist > 0, dist, 1.0)), np.nan)
    counts = np.sum(np.isfinite(logd), axis=0)
    if np.any(counts == 0):
        raise AnalysisError("argument 'x' gives neighbour pairs at zero distance only "
                            "(exactly repeating samples); add noise or change the embedding")
    return ks.astype(float), np.nanmean(logd, axis=0)


def _nearest_outside_window(points: np.ndarray, theiler: int) -> np.ndarray:
    """Index of each point's nearest neighbour more than `theiler` samples away in time."""
    n = points.shape[0]
    tree = scipy.spatial.cKDTree(points)
    rows = np.arange(n)
    result = np.full(n, -1)
    for n_query in (min(16, n), min(2 * theiler + 2, n)):  # 2θ+2 always reaches outside the window
        todo = rows[result < 0]
        if todo.size == 0:
            break
        _, idx = tree.query(points[todo], k=n_query)
        idx = idx.reshape(todo.size, -1)
        far = np.abs(idx - todo[:, None]) > theiler
        first = np.argmax(far, axis=1)
        found = far[np.arange(todo.size), first]
        result[todo[found]] = idx[found, first[found]]
    return result


def bifurcation_points(param_values: Sequence[float],
                       simulate: Callable[[float], np.ndarray]) -> list[tuple[float, np.ndarray]]:
    """[(p, simulate(p) as an array)] for each p: the data of a bifurcation diagram. `simulate`
    returns the Poincaré-section x points of the steady response at parameter p."""
    if not callable(simulate):
        raise AnalysisError(f"argument 'simulate' must be callable simulate(param); got {simulate!r}")
    values = np.atleast_1d(np.asarray(param_values, dtype=float))
    if values.ndim != 1 or values.size == 0 or not np.all(np.isfinite(values)):
        raise AnalysisError(f"argument 'param_values' must be a non-empty 1-D sequence of finite "
                            f"numbers; got {param_values!r}")
    return [(float(p), np.asarray(simulate(float(p)), dtype=float)) for p in values]

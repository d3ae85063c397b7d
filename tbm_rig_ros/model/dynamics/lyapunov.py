"""Lyapunov exponents of the bearing subsystem by the variational equations (Benettin / Shimada-Nagashima).

The exponent of the full 10-state model (system.rhs) tends to the seat mode's -zeta omega: the
two structural modes are linear and driven one way, so they are exponents of the full system
but say nothing about the bearing. Here only the hub on its two bearings is integrated: states
0-5 of system.rhs (x, y, z, vx, vy, vz), under the same external force, with k tangent vectors
that follow the 6x6 Jacobian. Every renormalisation interval the tangent vectors are
re-orthonormalised (Gram-Schmidt = QR) and log |R_ii| is accumulated; lambda_i = sum / T.

The tangent vectors are measured in the energy-like norm (dx, dv / omega_i), omega_i =
sqrt(K_ii / m) of the initial tangent stiffness. The exponents do not depend on the norm in the
limit, but in SI units a velocity component is omega (~1e4 /s) times its displacement, so the
Euclidean norm of an oscillating tangent vector swings by ln(omega) ~ 9 within a period, an
O(9 / T) error of the finite-record estimate that this norm removes.

The initial tangent basis is random (seeded): at z = 0 the axial motion is decoupled from x, y
by symmetry, so a basis started in the x-y plane would never see the axial mode (the slowest).

This module reads the model only through ``bearing_force``, ``external_force``, the header
constants P_MASS, P_CX, P_CY, P_CZ and ``model_params`` (the adapter ``_bearing_model``);
``bearing_stiffness`` mirrors ``bearing_force``'s roller loop, and ``bearing_jacobian`` can use a
central difference of ``bearing_force`` instead (``jacobian="central"``) if the two diverge.

``lyapunov_spectrum_qr`` is the same method for any rhs(t, x) and jac(t, x) in numpy (the oracle
tests: linear systems, Lorenz).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Literal

import numpy as np
from numba import njit

from ..errors import ModelInputError, require_in_range
from .solve import STEPS_PER_PERIOD, contact_natural_frequency_hz, external_forces
from .system import (EXPONENT, P_CAGE_0, P_CAGE_W, P_CLEAR, P_COS_A, P_CX, P_CY, P_CZ, P_KN, P_MASS, P_SIN_A,
                     P_Z, STATE_SIZE, TWO_PI, DynamicsConfig, _offset, _roller_angle, bearing_force, model_params)
from .system import rhs as bearing_rhs   # the hub on its bearings is the whole 6-state model

__all__ = ["BEARING_STATES", "LyapunovResult", "bearing_exponent_linearised", "bearing_jacobian", "bearing_lyapunov",
           "bearing_rhs",
           "bearing_stiffness", "bearing_stiffness_central", "lyapunov_spectrum_qr"]

BEARING_STATES = STATE_SIZE   # the hub on its bearings: the whole dynamic model
MAX_DURATION_S = 600.0
CENTRAL_STEP_M = 1e-10
SERIES_POINTS = 50
Jacobian = Literal["analytic", "central"]


@dataclass(frozen=True, eq=False)
class LyapunovResult:
    """Exponents of the bearing subsystem (1/s) over a record of ``record_s`` after ``transient_s``.

    ``exponents_per_s`` descending; ``largest_per_s`` = exponents_per_s[0]; ``largest_at_half_per_s``
    the running estimate (the largest of the k running estimates) at ``half_record_s``;
    ``series_t_s``, ``series_largest_per_s`` the running estimate against record time.
    ``linear_rate_per_s`` max Re(eig) of the 6x6 Jacobian at the initial equilibrium,
    ``trace_per_s`` its trace -(c_x + c_y + c_z) / m (the sum of all six exponents, Liouville).
    """

    exponents_per_s: tuple[float, ...]
    largest_per_s: float
    record_s: float
    half_record_s: float
    largest_at_half_per_s: float
    series_t_s: np.ndarray
    series_largest_per_s: np.ndarray
    step_s: float
    renorm_s: float
    transient_s: float
    linear_rate_per_s: float
    linear_eigenvalues_per_s: tuple[complex, ...]
    trace_per_s: float
    contact_natural_frequency_hz: float
    jacobian: str
    bearing_errors: bool
    seed: int

    @property
    def relative_change(self) -> float:
        """|lambda(T) - lambda(T/2)| / |lambda(T)|: the convergence against record length."""
        return abs(self.largest_per_s - self.largest_at_half_per_s) / abs(self.largest_per_s)


# --- the bearing subsystem (numba) -----------------------------------------------------------

@njit(cache=True)
def _roller(p, j, nz, theta, ct, st):
    """cos, sin of roller j's angle in space and its geometric error g_j: bearing_force's per-roller terms."""
    cp, sp = _roller_angle(p, j, ct, st)
    return cp, sp, _offset(p, j, theta + TWO_PI * j / nz)


@njit(cache=True)
def bearing_stiffness(t, x, y, z, p):
    """d(bearing_force)/d(x, y, z) (N/m, 3x3), analytically: bearing_force's roller loop differentiated."""
    kn, ca, sa, cl = p[P_KN], p[P_COS_A], p[P_SIN_A], p[P_CLEAR]
    nz = int(p[P_Z])
    theta = p[P_CAGE_0] + p[P_CAGE_W] * t
    ct, st = math.cos(theta), math.sin(theta)
    zs = z * sa
    k = np.zeros((3, 3))
    for j in range(nz):
        cp, sp, g = _roller(p, j, nz, theta, ct, st)
        radial = (x * cp + y * sp) * ca - cl + g
        da = radial + zs
        db = radial - zs
        ka = EXPONENT * kn * da ** (1.0 / 9.0) if da > 0.0 else 0.0
        kb = EXPONENT * kn * db ** (1.0 / 9.0) if db > 0.0 else 0.0
        ks = (ka + kb) * ca * ca
        kd = (ka - kb) * ca * sa
        k[0, 0] += ks * cp * cp
        k[0, 1] += ks * cp * sp
        k[1, 1] += ks * sp * sp
        k[0, 2] += kd * cp
        k[1, 2] += kd * sp
        k[2, 2] += (ka + kb) * sa * sa
    k[1, 0] = k[0, 1]
    k[2, 0] = k[0, 2]
    k[2, 1] = k[1, 2]
    return k


@njit(cache=True)
def bearing_stiffness_central(t, x, y, z, p):
    """d(bearing_force)/d(x, y, z) (N/m, 3x3) by central differences of step CENTRAL_STEP_M."""
    h = CENTRAL_STEP_M
    k = np.empty((3, 3))
    for i in range(3):
        dx = h if i == 0 else 0.0
        dy = h if i == 1 else 0.0
        dz = h if i == 2 else 0.0
        fp = bearing_force(t, x + dx, y + dy, z + dz, p)
        fm = bearing_force(t, x - dx, y - dy, z - dz, p)
        for r in range(3):
            k[r, i] = (fp[r] - fm[r]) / (2.0 * h)
    return k


@njit(cache=True)
def bearing_jacobian(t, s, p, central):
    """6x6 Jacobian of bearing_rhs at state s: [[0, I], [-K / m, -C / m]] (K analytic or central)."""
    if central:
        k = bearing_stiffness_central(t, s[0], s[1], s[2], p)
    else:
        k = bearing_stiffness(t, s[0], s[1], s[2], p)
    inv_m = 1.0 / p[P_MASS]
    jac = np.zeros((BEARING_STATES, BEARING_STATES))
    for i in range(3):
        jac[i, 3 + i] = 1.0
        for j in range(3):
            jac[3 + i, j] = -k[i, j] * inv_m
    jac[3, 3] = -p[P_CX] * inv_m
    jac[4, 4] = -p[P_CY] * inv_m
    jac[5, 5] = -p[P_CZ] * inv_m
    return jac


@njit(cache=True)
def _tangent_rhs(t, s, u, p, scale, central):
    """d(state)/dt and d(u)/dt, u the tangent vectors (columns) in the scaled coordinates D^-1 ds."""
    jac = bearing_jacobian(t, s, p, central)
    du = np.zeros_like(u)
    for i in range(BEARING_STATES):
        for j in range(BEARING_STATES):
            a = jac[i, j] * scale[j] / scale[i]
            if a != 0.0:
                for c in range(u.shape[1]):
                    du[i, c] += a * u[j, c]
    return bearing_rhs(t, s, p), du


@njit(cache=True)
def _rk4_tangent(t, s, u, h, p, scale, central):
    """One classical RK4 step of the state and its tangent vectors together."""
    k1s, k1u = _tangent_rhs(t, s, u, p, scale, central)
    k2s, k2u = _tangent_rhs(t + 0.5 * h, s + 0.5 * h * k1s, u + 0.5 * h * k1u, p, scale, central)
    k3s, k3u = _tangent_rhs(t + 0.5 * h, s + 0.5 * h * k2s, u + 0.5 * h * k2u, p, scale, central)
    k4s, k4u = _tangent_rhs(t + h, s + h * k3s, u + h * k3u, p, scale, central)
    return (s + (h / 6.0) * (k1s + 2.0 * k2s + 2.0 * k3s + k4s),
            u + (h / 6.0) * (k1u + 2.0 * k2u + 2.0 * k3u + k4u))


@njit(cache=True)
def _gram_schmidt(u):
    """Orthonormalise the columns of u in place (modified Gram-Schmidt); ln |R_ii| per column."""
    logs = np.empty(u.shape[1])
    for c in range(u.shape[1]):
        for prev in range(c):
            dot = 0.0
            for i in range(u.shape[0]):
                dot += u[i, prev] * u[i, c]
            for i in range(u.shape[0]):
                u[i, c] -= dot * u[i, prev]
        norm = math.sqrt(np.sum(u[:, c] * u[:, c]))
        logs[c] = math.log(norm) if norm > 0.0 else -math.inf
        if norm > 0.0:
            u[:, c] /= norm
    return logs


@njit(cache=True)
def _qr_run(s0, u0, p, scale, h, per_renorm, n_transient, n_record, central):
    """Transient then record renormalisation intervals of ``per_renorm`` RK4 steps each.

    Returns (sum of ln |R_ii| over the record, running largest estimate after each record interval).
    """
    s, u = s0.copy(), u0.copy()
    sums = np.zeros(u.shape[1])
    running = np.empty(n_record)
    step = 0
    for b in range(n_transient + n_record):
        for _ in range(per_renorm):
            s, u = _rk4_tangent(step * h, s, u, h, p, scale, central)
            step += 1
        logs = _gram_schmidt(u)
        if b >= n_transient:
            sums += logs
            running[b - n_transient] = np.max(sums) / ((b - n_transient + 1) * per_renorm * h)
    return sums, running


# --- the adapter and the driver ----------------------------------------------------------------

def _bearing_model(config: DynamicsConfig, total_s: float, fs: float, seed: int,
                   bearing_errors: bool) -> tuple[np.ndarray, np.ndarray]:
    """Parameter array (system.model_params, forcing as solve.external_forces) and the initial state
    (the nominal pair's quasi-static (x, y), z = 0, at rest)."""
    n = int(math.ceil(total_s * fs)) + 2
    fx, fy = external_forces(config, n, fs, seed)
    p, xy = model_params(config, fx, fy, fs, bearing_errors=bearing_errors)
    s0 = np.zeros(BEARING_STATES)
    s0[0], s0[1] = xy
    return p, s0


def _norm_scale(p: np.ndarray, s0: np.ndarray, fn_hz: float) -> np.ndarray:
    """(1, 1, 1, omega_x, omega_y, omega_z), omega_i = sqrt(K_ii / m) at s0 (2 pi f_n if K_ii <= 0)."""
    k = bearing_stiffness(0.0, s0[0], s0[1], s0[2], p)
    fallback = 2.0 * math.pi * fn_hz
    omegas = [math.sqrt(k[i, i] / p[P_MASS]) if k[i, i] > 0.0 else fallback for i in range(3)]
    return np.array([1.0, 1.0, 1.0, *omegas])


def _random_basis(n: int, k: int, seed: int) -> np.ndarray:
    """k orthonormal columns in R^n, random (seeded)."""
    q, _ = np.linalg.qr(np.random.default_rng(seed).standard_normal((n, k)))
    return np.ascontiguousarray(q)


def _fixed_step(fs: float, fn_hz: float, step_s: float | None) -> float:
    """The largest step dividing 1 / fs and <= step_s (default 1 / (STEPS_PER_PERIOD f_n))."""
    limit = min(1.0 / fs, 1.0 / (STEPS_PER_PERIOD * fn_hz))
    target = limit if step_s is None else require_in_range("step_s", step_s, 1e-9, limit)
    return 1.0 / (fs * max(1, math.ceil(1.0 / (fs * target) - 1e-9)))


def _check_arguments(config, duration_s, seed, fs, renorm_s, n_exponents, transient_s, jacobian):
    if not isinstance(config, DynamicsConfig):
        raise ModelInputError(f"config must be a DynamicsConfig, got {type(config).__name__}")
    duration = require_in_range("duration_s", duration_s, 1e-3, MAX_DURATION_S)
    if not (isinstance(seed, (int, np.integer)) and not isinstance(seed, bool) and 0 <= seed < 2**63):
        raise ModelInputError(f"seed must be an int in [0, 2**63), got {seed!r}")
    require_in_range("fs", fs, 1000.0, 1e6)
    require_in_range("renorm_s", renorm_s, 1e-6, duration / 2.0)
    require_in_range("transient_s", transient_s, 0.0, 10.0)
    if not (isinstance(n_exponents, (int, np.integer)) and 1 <= n_exponents <= BEARING_STATES):
        raise ModelInputError(f"n_exponents must be an int in [1, {BEARING_STATES}], got {n_exponents!r}")
    if jacobian not in ("analytic", "central"):
        raise ModelInputError(f"jacobian must be 'analytic' or 'central', got {jacobian!r}")
    return duration


def _series(running: np.ndarray, interval_s: float) -> tuple[np.ndarray, np.ndarray]:
    """About SERIES_POINTS samples of the running estimate, the last at the end of the record."""
    idx = np.unique(np.round(np.linspace(0, running.size - 1, min(SERIES_POINTS, running.size))).astype(int))
    return (idx + 1) * interval_s, running[idx].copy()


def bearing_lyapunov(config: DynamicsConfig, duration_s: float, *, seed: int = 0, fs: float = 20000.0,
                     step_s: float | None = None, renorm_s: float = 1e-3, n_exponents: int = BEARING_STATES,
                     transient_s: float = 0.02, jacobian: Jacobian = "analytic",
                     bearing_errors: bool = True) -> LyapunovResult:
    """The ``n_exponents`` largest Lyapunov exponents (1/s) of the hub on its bearings.

    The forcing is solve.external_forces(config, ...) (chipping if config.include_chipping; pass
    include_chipping=False for the deterministic forcing). The state and the tangent vectors run
    ``transient_s`` (renormalised, not counted) then ``duration_s`` (rounded to whole
    renormalisation intervals: ``record_s``) with fixed-step RK4, step <= 1 / (STEPS_PER_PERIOD f_n)
    dividing 1 / fs. ``jacobian`` "central" differentiates bearing_force numerically.
    ``bearing_errors`` False: the nominal bearing (system.model_params without waviness and roller scatter).
    """
    duration = _check_arguments(config, duration_s, seed, fs, renorm_s, n_exponents, transient_s, jacobian)
    p, s0 = _bearing_model(config, transient_s + duration + renorm_s, float(fs), int(seed), bool(bearing_errors))
    fn_hz = contact_natural_frequency_hz(p, (float(s0[0]), float(s0[1])))
    h = _fixed_step(float(fs), fn_hz, step_s)
    per_renorm = max(1, round(renorm_s / h))
    interval = per_renorm * h
    n_record = max(2, round(duration / interval))
    n_transient = round(transient_s / interval)
    u0 = _random_basis(BEARING_STATES, int(n_exponents), int(seed))
    sums, running = _qr_run(s0, u0, p, _norm_scale(p, s0, fn_hz), h, per_renorm, n_transient, n_record,
                            jacobian == "central")
    exponents = tuple(float(v) for v in np.sort(sums / (n_record * interval))[::-1])
    rate, eigenvalues, trace = _linearised(p, s0)
    t_series, l_series = _series(running, interval)
    return LyapunovResult(exponents, exponents[0], n_record * interval, (n_record // 2) * interval,
                          float(running[n_record // 2 - 1]), t_series, l_series, h, interval,
                          n_transient * interval, rate, eigenvalues, trace, fn_hz, str(jacobian),
                          bool(bearing_errors), int(seed))


def bearing_exponent_linearised(config: DynamicsConfig, fs: float = 20000.0) -> float:
    """Largest real part of the hub-on-bearings Jacobian's eigenvalues at the quasi-static start (1/s):
    the linearised exponent ``bearing_lyapunov`` reports as ``linearised_rate`` (no QR run)."""
    p, s0 = _bearing_model(config, 0.01, float(fs), 0, True)
    return _linearised(p, s0)[0]


def _linearised(p: np.ndarray, s0: np.ndarray) -> tuple[float, tuple[complex, ...], float]:
    """Max Re(eig), the eigenvalues (descending real part) and the trace of the 6x6 Jacobian at s0, t = 0."""
    jac0 = bearing_jacobian(0.0, s0, p, False)
    eig = sorted((complex(v) for v in np.linalg.eigvals(jac0)), key=lambda v: (-v.real, v.imag))
    return eig[0].real, tuple(eig), float(np.trace(jac0))


# --- the generic method (numpy) -----------------------------------------------------------------

def _rk4_variational(rhs, jac, t: float, x: np.ndarray, q: np.ndarray, dt: float):
    """One RK4 step of x' = rhs(t, x), Q' = jac(t, x) Q."""
    def f(tt, xx, qq):
        return np.asarray(rhs(tt, xx), dtype=float), np.asarray(jac(tt, xx), dtype=float) @ qq
    k1x, k1q = f(t, x, q)
    k2x, k2q = f(t + 0.5 * dt, x + 0.5 * dt * k1x, q + 0.5 * dt * k1q)
    k3x, k3q = f(t + 0.5 * dt, x + 0.5 * dt * k2x, q + 0.5 * dt * k2q)
    k4x, k4q = f(t + dt, x + dt * k3x, q + dt * k3q)
    return (x + dt / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
            q + dt / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q))


def _count(name: str, value, low: int, high: int) -> int:
    if not (isinstance(value, (int, np.integer)) and not isinstance(value, bool) and low <= value <= high):
        raise ModelInputError(f"{name} must be an int in [{low}, {high}], got {value!r}")
    return int(value)


def lyapunov_spectrum_qr(rhs: Callable[[float, np.ndarray], np.ndarray],
                         jac: Callable[[float, np.ndarray], np.ndarray], x0, dt: float, n_steps: int,
                         renorm_every: int, n_exponents: int, *, transient_steps: int = 0, t0: float = 0.0,
                         seed: int = 0) -> np.ndarray:
    """The ``n_exponents`` largest Lyapunov exponents of x' = rhs(t, x), descending (1/time unit).

    Fixed-step RK4 (step ``dt``) of the state and of n_exponents tangent vectors (Q' = jac(t, x) Q,
    random orthonormal start); QR every ``renorm_every`` steps, lambda_i = sum ln |R_ii| / time over
    the whole blocks of ``n_steps`` (a trailing partial block is dropped), after
    ``transient_steps`` steps (renormalised, not counted). Euclidean norm: scale mixed units first.
    """
    if not (callable(rhs) and callable(jac)):
        raise ModelInputError("rhs and jac must be callables f(t, x)")
    x = np.array(x0, dtype=float).ravel()
    if x.size == 0 or not np.all(np.isfinite(x)):
        raise ModelInputError(f"x0 must be a non-empty finite vector, got {x0!r}")
    step = require_in_range("dt", dt, 1e-15, 1e6)
    steps = _count("n_steps", n_steps, 1, 10**9)
    block = _count("renorm_every", renorm_every, 1, steps)
    k = _count("n_exponents", n_exponents, 1, x.size)
    transient = _count("transient_steps", transient_steps, 0, 10**9)
    q = _random_basis(x.size, k, seed)
    t = float(t0)
    for i in range(transient):
        x, q = _rk4_variational(rhs, jac, t, x, q, step)
        t += step
        if (i + 1) % block == 0 or i + 1 == transient:
            q, _ = _qr_positive(q)
    sums = np.zeros(k)
    n_blocks = steps // block
    for _ in range(n_blocks):
        for _ in range(block):
            x, q = _rk4_variational(rhs, jac, t, x, q, step)
            t += step
        q, d = _qr_positive(q)
        sums += np.log(d)
    return np.sort(sums / (n_blocks * block * step))[::-1]


def _qr_positive(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Q with the signs that make diag(R) >= 0, and |diag(R)|."""
    q, r = np.linalg.qr(q)
    d = np.diag(r)
    return q * np.where(d < 0.0, -1.0, 1.0), np.abs(d)

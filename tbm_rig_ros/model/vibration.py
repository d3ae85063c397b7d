"""Structural modes (single-DOF each) integrated exactly for piecewise-linear force input.

Each mode m x'' + 2 zeta omega m x' + m omega^2 x = F(t) is discretised with the matrix exponential
of its state-space form, first-order hold: exact when F varies linearly between samples. (A
zero-order hold would be exact for a staircase force, but it delays the force by half a sample
against the direct feedthrough of the acceleration output, a 0.3-0.8 % amplitude error at
50-250 Hz; the first-order hold errs by O((f/fs)^2).) The output is the acceleration
x'' = (F - c x' - k x) / m, which has direct feedthrough. The discrete transfer
function runs in ``scipy.signal.lfilter`` with its filter state carried between calls, so a signal
produced in blocks equals the one produced in one call to machine precision.

A mode whose stiffness changes between blocks (the rig's cutterhead mode on the rock contact,
``structure``: its frequency follows the load) is retuned at the block boundary
(``ModeFilter.retune``): the filter state is mapped to the mode's physical displacement and
velocity, which carry over unchanged, and back into the new filter's state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from scipy.linalg import expm
from scipy.signal import lfilter, ss2tf

from .errors import require_in_range, require_positive
from .provenance import Kind, param_required
from .structure import RigMode, RigStructure

__all__ = ["ModeFilter", "StructuralMode", "StructureFilter", "acceleration_response", "discretise_foh",
           "oscillator_state_space"]


@dataclass(frozen=True)
class StructuralMode:
    """One structural mode seen by a sensor: natural frequency, damping ratio, modal mass."""

    natural_frequency_hz: float = param_required(
        Kind.ASSUMED, "guess for a cutter seat / rig disc plate mode (tens to hundreds of Hz, docs/physics.md §5; "
        "the paper gives none)")
    damping_ratio: float = param_required(Kind.ASSUMED, "guess, a bolted steel structure (0.04-0.05)")
    modal_mass_kg: float = param_required(Kind.ASSUMED, "guess, tens of kg for a cutter seat / disc plate")

    def __post_init__(self) -> None:
        require_in_range("natural_frequency_hz", self.natural_frequency_hz, 1e-3, 1e5)
        require_in_range("damping_ratio", self.damping_ratio, 0.0, 0.99)
        require_positive("modal_mass_kg", self.modal_mass_kg)

    @property
    def omega_rad_per_s(self) -> float:
        return 2.0 * math.pi * self.natural_frequency_hz


def oscillator_state_space(mode: StructuralMode) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(A, B, C, D) with state [x, x'], input force (N), output acceleration (m/s^2)."""
    w, z, m = mode.omega_rad_per_s, mode.damping_ratio, mode.modal_mass_kg
    a = np.array([[0.0, 1.0], [-w * w, -2.0 * z * w]])
    b = np.array([[0.0], [1.0 / m]])
    c = a[1:2, :].copy()
    d = np.array([[1.0 / m]])
    return a, b, c, d


def discretise_foh(a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray,
                   dt_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Exact first-order-hold discretisation (Franklin & Powell) of (A, B, C, D).

    With Phi = e^{A T}, Gamma1 = int_0^T e^{A s} ds B, Gamma2 = int_0^T e^{A s} (T - s) / T ds B
    (one matrix exponential), the discrete system in the state xi = x - Gamma2 u is
    (Phi, Gamma1 + (Phi - I) Gamma2, C, D + C Gamma2).
    """
    phi, gamma1, gamma2 = _foh_terms(a, b, dt_s)
    return phi, gamma1 + (phi - np.eye(a.shape[0])) @ gamma2, c, d + c @ gamma2


def _foh_terms(a: np.ndarray, b: np.ndarray, dt_s: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(Phi, Gamma1, Gamma2) of ``discretise_foh``, from one matrix exponential."""
    n, m = a.shape[0], b.shape[1]
    block = np.zeros((n + 2 * m, n + 2 * m))
    block[:n, :n] = a * dt_s
    block[:n, n:n + m] = b * dt_s
    block[n:n + m, n + m:] = np.eye(m)
    exp = expm(block)
    return exp[:n, :n], exp[:n, n:n + m], exp[:n, n + m:]


def acceleration_response(mode: StructuralMode, frequency_hz: float | np.ndarray) -> np.ndarray:
    """Continuous accelerance H(j omega) = -omega^2 / (m (omega_n^2 - omega^2 + 2 j zeta omega_n omega))."""
    w = 2.0 * np.pi * np.asarray(frequency_hz, dtype=float)
    wn, z = mode.omega_rad_per_s, mode.damping_ratio
    return -w * w / (mode.modal_mass_kg * (wn * wn - w * w + 2j * z * wn * w))


@lru_cache(maxsize=512)
def _discrete(mode: StructuralMode, sample_rate_hz: float) -> tuple[np.ndarray, ...]:
    """(numerator, denominator, Gamma2, M) of the mode's FOH filter: lfilter's state z = M xi, xi =
    x - Gamma2 u the discretisation's state (x = [x, x'], u the next input). Read-only arrays."""
    a, b, c, d = oscillator_state_space(mode)
    phi, gamma1, gamma2 = _foh_terms(a, b, 1.0 / sample_rate_hz)
    gamma = gamma1 + (phi - np.eye(2)) @ gamma2
    c_d, d_d = c, d + c @ gamma2
    num, den = ss2tf(phi, gamma, c_d, d_d)
    # lfilter's direct form II transposed: y[n] = b0 u[n] + z0, z0 = C xi and z1 = C (Phi + a1 I) xi
    # (the u[n] terms cancel: b1 = C Gamma + a1 D)
    m = np.vstack([c_d, c_d @ (phi + den[1] * np.eye(2))])
    out = (np.asarray(num[0], dtype=float), np.asarray(den, dtype=float), gamma2, m)
    for arr in out:
        arr.setflags(write=False)
    return out


class ModeFilter:
    """Force (N) -> acceleration (m/s^2) of one mode at a fixed sample rate, with carried state."""

    def __init__(self, mode: StructuralMode, sample_rate_hz: float) -> None:
        self.sample_rate_hz = float(sample_rate_hz)
        self._set(mode)
        self._state = np.zeros(2)

    def _set(self, mode: StructuralMode) -> None:
        self.mode = mode
        self.numerator, self.denominator, self._gamma2, self._to_state = _discrete(mode, self.sample_rate_hz)

    def displacement_velocity(self, next_force_n: float) -> np.ndarray:
        """The mode's [x (m), x' (m/s)] at the next sample, whose force is ``next_force_n``."""
        xi = np.linalg.solve(self._to_state, self._state)
        return xi + self._gamma2[:, 0] * next_force_n

    def retune(self, mode: StructuralMode, next_force_n: float) -> None:
        """Continue as ``mode`` from the next sample (force ``next_force_n``), the displacement and velocity
        carried over: the block boundary where the mode's stiffness changes."""
        if mode == self.mode:
            return
        x = self.displacement_velocity(next_force_n)
        self._set(mode)
        self._state = self._to_state @ (x - self._gamma2[:, 0] * next_force_n)

    def __call__(self, force_n: np.ndarray) -> np.ndarray:
        """Acceleration at the same samples as ``force_n``; the state carries to the next call."""
        if force_n.size == 0:
            return np.zeros(0)
        out, self._state = lfilter(self.numerator, self.denominator, force_n, zi=self._state)
        return out

    def reset(self) -> None:
        """Return the mode to rest."""
        self._state = np.zeros(2)


class StructureFilter:
    """The rig structure (``structure.RigStructure``): force fluctuations at the cutter along the
    load (x) and the rolling direction (y), N, in; seat X and disc Y accelerations (m/s^2) out.
    One ``ModeFilter`` per mode on its modal force load_x dF_x + load_y dF_y; the sensors sum the
    modes' accelerations with their shape coefficients. State carries between calls."""

    def __init__(self, structure: RigStructure, sample_rate_hz: float) -> None:
        self.structure = structure
        self._modes = [(m, ModeFilter(_structural(m), sample_rate_hz)) for m in structure.modes]
        self.rock_stiffness_n_per_m = 0.0

    def retune(self, rock_n_per_m: float, next_force_x_n: float, next_force_y_n: float) -> None:
        """From the next sample (forces ``next_force_*``), the rock-contact modes on a rock contact of slope
        ``rock_n_per_m`` (0: not in contact, the file's frequency); displacement and velocity carry over."""
        self.rock_stiffness_n_per_m = float(rock_n_per_m)
        for mode, flt in self._modes:
            if mode.follows_rock_contact:
                force = mode.load_x * next_force_x_n + mode.load_y * next_force_y_n
                flt.retune(_structural(mode.at_rock_stiffness(rock_n_per_m)), force)

    def runs(self, force_x_n: np.ndarray, force_y_n: np.ndarray, counts: np.ndarray,
             rock_n_per_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Seat X and disc Y of consecutive blocks (``counts[i]`` samples on rock slope ``rock_n_per_m[i]``),
        concatenated: the filters run once over each run of blocks on the same slope."""
        if not self.structure.follows_rock_contact:
            return self(force_x_n, force_y_n)
        ends = np.cumsum(counts)
        change = np.flatnonzero(np.diff(rock_n_per_m) != 0.0) + 1
        starts = np.concatenate([[0], change])
        stops = np.concatenate([change, [len(counts)]])
        seat, disc = np.zeros(force_x_n.size), np.zeros(force_x_n.size)
        for first, last in zip(starts, stops):
            a, b = int(ends[first] - counts[first]), int(ends[last - 1])
            if b > a:
                self.retune(float(rock_n_per_m[first]), float(force_x_n[a]), float(force_y_n[a]))
                seat[a:b], disc[a:b] = self(force_x_n[a:b], force_y_n[a:b])
        return seat, disc

    def __call__(self, force_x_n: np.ndarray, force_y_n: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        seat = np.zeros(force_x_n.size)
        disc = np.zeros(force_x_n.size)
        for mode, flt in self._modes:
            acc = flt(mode.load_x * force_x_n + mode.load_y * force_y_n)
            seat += mode.seat_x * acc
            disc += mode.disc_y * acc
        return seat, disc

    def reset(self) -> None:
        for _, flt in self._modes:
            flt.reset()


def _structural(mode: RigMode) -> StructuralMode:
    return StructuralMode(mode.natural_frequency_hz, mode.damping_ratio, mode.modal_mass_kg)

"""Structural modes (single-DOF each) integrated exactly for piecewise-linear force input.

Each mode m x'' + 2 zeta omega m x' + m omega^2 x = F(t) is discretised with the matrix exponential
of its state-space form, first-order hold: exact when F varies linearly between samples. (A
zero-order hold would be exact for a staircase force, but it delays the force by half a sample
against the direct feedthrough of the acceleration output, a 0.3-0.8 % amplitude error at
50-250 Hz; the first-order hold errs by O((f/fs)^2).) The output is the acceleration
x'' = (F - c x' - k x) / m, which has direct feedthrough. The discrete transfer
function runs in ``scipy.signal.lfilter`` with its filter state carried between calls, so a signal
produced in blocks equals the one produced in one call to machine precision.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm
from scipy.signal import lfilter, ss2tf

from .errors import require_in_range, require_positive
from .provenance import Kind, param_required
from .structure import RigStructure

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
    n, m = a.shape[0], b.shape[1]
    block = np.zeros((n + 2 * m, n + 2 * m))
    block[:n, :n] = a * dt_s
    block[:n, n:n + m] = b * dt_s
    block[n:n + m, n + m:] = np.eye(m)
    exp = expm(block)
    phi, gamma1, gamma2 = exp[:n, :n], exp[:n, n:n + m], exp[:n, n + m:]
    return phi, gamma1 + (phi - np.eye(n)) @ gamma2, c, d + c @ gamma2


def acceleration_response(mode: StructuralMode, frequency_hz: float | np.ndarray) -> np.ndarray:
    """Continuous accelerance H(j omega) = -omega^2 / (m (omega_n^2 - omega^2 + 2 j zeta omega_n omega))."""
    w = 2.0 * np.pi * np.asarray(frequency_hz, dtype=float)
    wn, z = mode.omega_rad_per_s, mode.damping_ratio
    return -w * w / (mode.modal_mass_kg * (wn * wn - w * w + 2j * z * wn * w))


class ModeFilter:
    """Force (N) -> acceleration (m/s^2) of one mode at a fixed sample rate, with carried state."""

    def __init__(self, mode: StructuralMode, sample_rate_hz: float) -> None:
        num, den = ss2tf(*discretise_foh(*oscillator_state_space(mode), 1.0 / sample_rate_hz))
        self.mode = mode
        self.numerator = np.asarray(num[0], dtype=float)
        self.denominator = np.asarray(den, dtype=float)
        self._state = np.zeros(2)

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
        self._modes = [(m, ModeFilter(StructuralMode(m.natural_frequency_hz, m.damping_ratio, m.modal_mass_kg),
                                      sample_rate_hz)) for m in structure.modes]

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

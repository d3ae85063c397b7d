"""Periodic forcing of the rig: geometric errors in the load path, acting as blocked forces.

Four sources, each with its own parameters, provenance and switch:

* **cutter-ring runout and out-of-roundness**: radial error of the disc ring at the rock,
  e_ring(t) = sum_n a_n cos(n theta_cutter + phi_n): orders of the cutter rotation;
* **rock-path variation**: height of the rock surface along the circular track, locked to the
  head revolution, e_rock(t) = sum_n b_n cos(n theta_head + phi_n), with the head turning at
  f_head = f_cutter R_cutter / R_mount (the cutter rolls without slip on the track);
* **cone raceway waviness**: a radial deviation of the stationary cones, fixed in space, of kZ - 1
  and kZ + 1 lobes for k = 1, 2, ...: it moves the hub at k times the roller pass (Wardle 1988:
  only lobe numbers kZ +- 1 give radial vibration of a fixed-ring raceway);
* **roller-diameter scatter**: one fixed deviation per roller (drawn once from
  ``geometry_seed``, mean removed: a common offset is a clearance change): cage orders.

Every phase (phi_n of the runout and of the rock path, one per lobe number of the waviness) is drawn
once from ``geometry_seed``, uniformly in [0, 2 pi) (``forcing_phases``): one bearing, ring and rock
block, the same for every chipping seed (``RigParameters.seed``). Equal phases would make the runout
and the rock path add coherently wherever the head's orders meet the cutter's.

The last two enter the roller law (``dynamics.system``): the hub's quasi-static displacement
under the load then carries them, with the bearing's own varying compliance, as the bearing
error e_b(t) (the displacement beyond what the load change explains). Every error e acts on the
structure as the blocked force k_c e (substructuring: ``structure`` holds the modes with the cutter
in contact), k_c the series stiffness of the rock contact (CSM tangent dFn/dp, ``csm.rock_tangent``)
and the pair's radial tangent stiffness; the bearing's errors are further scaled by the
structure's ``bearing_path_factor`` (1 physically; the paper profile fits it). The rolling force
follows the blocked force with the CSM's dFroll/dFn. The hub itself is not driven by these forces:
they change its deflection by well under 0.1 um.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Sequence

import numpy as np

from .errors import ModelInputError, require_in_range
from .provenance import Kind, param

__all__ = ["ForcingPhases", "MAX_ORDERS", "PathAngles", "PeriodicForcing", "WAVINESS_TABLE_SIZE",
           "blocked_stiffness_n_per_m", "forcing_phases", "path_error_m", "roller_offsets_m", "waviness_table_m"]

WAVINESS_TABLE_SIZE = 8192
"""Samples of the waviness over one turn of the cone (>= 60 per lobe at 5Z + 1 lobes)."""
_A = Kind.ASSUMED
MAX_ORDERS = 10
"""Most orders of one error series (a phase is drawn for each, used or not: adding an order keeps
the other orders' phases)."""
PHASE_STREAM = 1
"""The phases' stream of ``geometry_seed`` (the roller draw uses the seed itself)."""


def _harmonics(name: str, values: tuple[float, ...], high_um: float) -> None:
    if not isinstance(values, tuple) or len(values) > MAX_ORDERS:
        raise ModelInputError(f"{name} must be a tuple of at most {MAX_ORDERS} amplitudes (um), got {values!r}")
    for i, v in enumerate(values):
        require_in_range(f"{name}[{i}]", v, 0.0, high_um)


@dataclass(frozen=True)
class PeriodicForcing:
    """Geometric errors of the load path (amplitudes in um, per order 1, 2, ...)."""

    ring_runout_um: tuple[float, ...] = param(
        (10.0, 3.0, 1.0), _A, "disc ring radial runout and out-of-roundness per cutter-rotation order, a guess "
        "for a turned and hardened ring (runout tolerances of 0.01-0.03 mm); phases drawn from geometry_seed",
        plausible=(0.3, 3.0), scale=True, why="a factor on every order: 3-30 um at 1X spans a ground to a "
        "rough-turned ring's runout")
    rock_path_um: tuple[float, ...] = param(
        (20.0, 5.0), _A, "height variation of a sawn rock block's surface along the track per head-revolution "
        "order, a guess (flatness 0.02-0.05 mm over 400 mm); phases drawn from geometry_seed",
        plausible=(0.25, 4.0), scale=True, why="a factor on every order: 5-80 um at 1X spans a ground to a "
        "roughly sawn block's flatness")
    cone_waviness_um: tuple[float, ...] = param(
        (0.10, 0.05, 0.033, 0.025, 0.02), _A, "cone raceway waviness at kZ-1 and kZ+1 lobes, k = 1..5: 0.1 um "
        "at ~Z lobes falling as 1/lobes, a guess for a ground raceway (typical 0.02-0.2 um); one phase per lobe "
        "number drawn from geometry_seed", plausible=(0.2, 2.0), scale=True,
        why="a factor on every order: the typical 0.02-0.2 um of a ground raceway")
    roller_scatter_um: float = param(
        0.5, _A, "standard deviation of the roller diameters of one set: ISO 3096 grade G2 allows a lot "
        "diameter variation of 2 um; a quarter of it, a guess",
        plausible=(0.1, 1.0), why="5-50 % of ISO 3096 grade G2's 2 um lot diameter variation")
    geometry_seed: int = param(12345, Kind.CHOICE, "seed of the roller-diameter draw and of the phases of the runout, "
                               "rock-path and waviness orders: one fixed bearing, ring and rock block, not a chipping "
                               "realisation (an arbitrary choice)")
    include_ring_runout: bool = param(True, Kind.CHOICE, "model switch")
    include_rock_path: bool = param(True, Kind.CHOICE, "model switch")
    include_waviness: bool = param(True, Kind.CHOICE, "model switch")
    include_roller_scatter: bool = param(True, Kind.CHOICE, "model switch")

    def __post_init__(self) -> None:
        _harmonics("ring_runout_um", self.ring_runout_um, 500.0)
        _harmonics("rock_path_um", self.rock_path_um, 2000.0)
        _harmonics("cone_waviness_um", self.cone_waviness_um, 10.0)
        require_in_range("roller_scatter_um", self.roller_scatter_um, 0.0, 20.0)
        if not (isinstance(self.geometry_seed, int) and 0 <= self.geometry_seed < 2**63):
            raise ModelInputError(f"geometry_seed must be an int in [0, 2**63), got {self.geometry_seed!r}")

    @property
    def bearing_errors(self) -> bool:
        """Whether the roller law carries waviness or roller scatter."""
        return (self.include_waviness and any(self.cone_waviness_um)) or \
            (self.include_roller_scatter and self.roller_scatter_um > 0.0)


def blocked_stiffness_n_per_m(rock_n_per_m: float, pair_n_per_m: float) -> float:
    """k_c = 1 / (1 / k_rock + 1 / k_pair): the stiffness an error in the path acts through."""
    if rock_n_per_m <= 0.0 or pair_n_per_m <= 0.0:
        return 0.0
    return 1.0 / (1.0 / rock_n_per_m + 1.0 / pair_n_per_m)


@dataclass(frozen=True)
class ForcingPhases:
    """The phases (rad, in [0, 2 pi)) of one bearing's geometric errors, ``MAX_ORDERS`` each: ring
    runout and rock path per order, waviness per k at kZ - 1 and at kZ + 1 lobes."""

    ring_runout_rad: tuple[float, ...]
    rock_path_rad: tuple[float, ...]
    waviness_minus_rad: tuple[float, ...]
    waviness_plus_rad: tuple[float, ...]


@lru_cache(maxsize=64)
def forcing_phases(geometry_seed: int) -> ForcingPhases:
    """The phases of the bearing ``geometry_seed`` names: uniform in [0, 2 pi), from its own stream
    (``PHASE_STREAM``), in a fixed order (runout, rock path, waviness kZ - 1, kZ + 1)."""
    rng = np.random.default_rng([geometry_seed, PHASE_STREAM])
    draw = rng.uniform(0.0, 2.0 * math.pi, size=(4, MAX_ORDERS))
    ring, rock, minus, plus = (tuple(float(v) for v in row) for row in draw)
    return ForcingPhases(ring, rock, minus, plus)


def _series(amplitudes_um: tuple[float, ...], phases_rad: tuple[float, ...], angle_rad: np.ndarray) -> np.ndarray:
    out = np.zeros_like(angle_rad)
    for n, (a, phase) in enumerate(zip(amplitudes_um, phases_rad), start=1):
        if a:
            out += a * 1e-6 * np.cos(n * angle_rad + phase)
    return out


def path_error_m(forcing: PeriodicForcing, cutter_angle_rad: np.ndarray, head_angle_rad: np.ndarray) -> np.ndarray:
    """Ring runout plus rock-path height (m) at the given cutter and head angles (the switches apply)."""
    out = np.zeros_like(np.asarray(cutter_angle_rad, dtype=float))
    phases = forcing_phases(forcing.geometry_seed)
    if forcing.include_ring_runout:
        out += _series(forcing.ring_runout_um, phases.ring_runout_rad, np.asarray(cutter_angle_rad, dtype=float))
    if forcing.include_rock_path:
        out += _series(forcing.rock_path_um, phases.rock_path_rad, np.asarray(head_angle_rad, dtype=float))
    return out


def waviness_table_m(forcing: PeriodicForcing, roller_count: int) -> np.ndarray:
    """The cone's radial deviation (m) on WAVINESS_TABLE_SIZE angles over one turn (zeros if off)."""
    angle = 2.0 * math.pi * np.arange(WAVINESS_TABLE_SIZE) / WAVINESS_TABLE_SIZE
    table = np.zeros(WAVINESS_TABLE_SIZE)
    if not forcing.include_waviness:
        return table
    phases = forcing_phases(forcing.geometry_seed)
    for k, a in enumerate(forcing.cone_waviness_um, start=1):
        minus, plus = phases.waviness_minus_rad[k - 1], phases.waviness_plus_rad[k - 1]
        table += a * 1e-6 * (np.cos((k * roller_count - 1) * angle + minus)
                             + np.cos((k * roller_count + 1) * angle + plus))
    return table


def roller_offsets_m(forcing: PeriodicForcing, roller_count: int) -> np.ndarray:
    """Diameter deviation of each roller (m), mean removed (zeros if off)."""
    if not forcing.include_roller_scatter or forcing.roller_scatter_um == 0.0:
        return np.zeros(roller_count)
    draw = np.random.default_rng(forcing.geometry_seed).standard_normal(roller_count)
    draw -= draw.mean()
    return forcing.roller_scatter_um * 1e-6 * draw


class PathAngles:
    """The cutter's and the head's angle (rad) at each sample of consecutive blocks, integrated from
    the cutter speed (the head turns at f_cutter R_cutter / R_mount); the phases carry between blocks."""

    def __init__(self, cutter_radius_m: float, mounting_radius_m: float, sample_rate_hz: float) -> None:
        self._head_per_cutter = cutter_radius_m / mounting_radius_m
        self._fs = float(sample_rate_hz)
        self._cutter_rad = self._head_rad = 0.0

    def __call__(self, speed_rpm: float, count: int) -> tuple[np.ndarray, np.ndarray]:
        """One block's angles (`segments` gives the same for many blocks at once)."""
        rotation_hz = speed_rpm / 60.0
        w_cutter, w_head = 2.0 * math.pi * rotation_hz, 2.0 * math.pi * (rotation_hz * self._head_per_cutter)
        t = np.arange(count) / self._fs
        cutter, head = self._cutter_rad + w_cutter * t, self._head_rad + w_head * t
        span = count / self._fs
        self._cutter_rad = (self._cutter_rad + w_cutter * span) % (2.0 * math.pi)
        self._head_rad = (self._head_rad + w_head * span) % (2.0 * math.pi)
        return cutter, head

    def segments(self, speeds_rpm: Sequence[float], counts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The angles of consecutive blocks (``counts[i]`` samples at ``speeds_rpm[i]``), concatenated:
        the same as one call per block."""
        starts = np.empty((len(counts), 4))       # cutter and head phase, cutter and head rate
        for row, speed_rpm, count in zip(starts, speeds_rpm, counts):
            rotation_hz = speed_rpm / 60.0
            w_cutter, w_head = 2.0 * math.pi * rotation_hz, 2.0 * math.pi * (rotation_hz * self._head_per_cutter)
            row[:] = (self._cutter_rad, self._head_rad, w_cutter, w_head)
            span = int(count) / self._fs
            self._cutter_rad = (self._cutter_rad + w_cutter * span) % (2.0 * math.pi)
            self._head_rad = (self._head_rad + w_head * span) % (2.0 * math.pi)
        total = int(np.sum(counts))
        offsets = np.repeat(np.cumsum(counts) - counts, counts)
        t = (np.arange(total) - offsets) / self._fs
        cutter0, head0, cutter_rate, head_rate = (np.repeat(starts[:, c], counts) for c in range(4))
        return cutter0 + cutter_rate * t, head0 + head_rate * t

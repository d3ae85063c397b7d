"""The lighter vibration model (``vibration_model: excitation``): no roller law, no hub.

The rock's chipping and crushing force and the bearing's varying-compliance force
(``excitation.ExcitationGenerator``) act along the load at the cutter, the rolling force follows
them in the CSM ratio Froll / Fn, and the path's ring runout and rock-path height act as blocked
forces (``periodic``), all on the rig structure (``vibration.StructureFilter``; its rock-contact
mode on the rock's slope at each step's load). The bearing's
waviness and roller scatter need the roller law: only the dynamics model (``dynamics.drive``)
carries them. Sample k of the run is at k / fs; the cutter and head angles carry across blocks,
and the structure starts at rest in its static deflection under the first sample's force.
"""

from __future__ import annotations

from typing import NamedTuple, Sequence

import numpy as np

from .csm import csm_rolling_coefficient, rock_tangent
from .excitation import ExcitationGenerator, ExcitationInput
from .parameters import OperatingPoint, RigParameters
from .periodic import PathAngles, blocked_stiffness_n_per_m, path_error_m
from .vibration import StructureFilter

__all__ = ["LightSegment", "LightVibration"]


class LightVibration:
    def __init__(self, params: RigParameters, seed: int) -> None:
        self.params = params
        self._fs = params.sample_rate_hz
        self._excitation = ExcitationGenerator(params.geometry, params.excitation, self._fs, seed)
        self._structure = StructureFilter(params.structure, self._fs)
        self._angles = PathAngles(params.cutter_radius_m, params.mounting_radius_m, self._fs)
        self._reference: tuple[float, float] | None = None

    def __call__(self, op: OperatingPoint, excitation: ExcitationInput, pair_radial_n_per_m: float,
                 first_sample: int, count: int) -> tuple[np.ndarray, np.ndarray]:
        """Seat X and disc Y (m/s^2) of samples first_sample ... first_sample + count - 1: one
        step's path (`segments` gives the same for many steps at once; one step through it was
        40 % slower)."""
        force = self._excitation.force_n(first_sample, count, excitation)
        load, rock = op.radial_load_n, self.params.rock
        angles = self._angles(op.speed_rpm, count)
        fx, fy, k_rock = force, np.zeros_like(force), 0.0
        if load > 0.0 and count > 0:
            tangent = rock_tangent(rock, load)
            k_rock = tangent.normal_stiffness_n_per_m
            k_c = blocked_stiffness_n_per_m(k_rock, pair_radial_n_per_m)
            blocked = k_c * path_error_m(self.params.periodic, *angles)
            fx, fy = force + blocked, csm_rolling_coefficient(rock, load) * force + tangent.rolling_slope * blocked
        return self._structured(fx, fy, np.array([fx.size]), np.array([k_rock]))

    def _structured(self, fx: np.ndarray, fy: np.ndarray, counts: np.ndarray,
                    rock_n_per_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The forces through the rig's modes (the rock-contact modes on each block's rock slope); the
        structure starts at rest in its static deflection."""
        if fx.size and self._reference is None:
            self._reference = (float(fx[0]), float(fy[0]))
        ref = self._reference or (0.0, 0.0)
        return self._structure.runs(fx - ref[0], fy - ref[1], counts, rock_n_per_m)

    def segments(self, segments: Sequence[LightSegment]) -> tuple[np.ndarray, np.ndarray]:
        """Seat X and disc Y of consecutive segments, concatenated: the same samples as one call per
        segment, with the filters run once over all of them (the replay of hours of PLC steps)."""
        counts = np.array([s.sample_count for s in segments], dtype=np.int64)
        force = self._excitation.forces_n([(s.first_sample, s.sample_count, s.excitation) for s in segments])
        cutter, head = self._angles.segments([s.op.speed_rpm for s in segments], counts)
        rock = self.params.rock
        coefficients = np.zeros((len(segments), 5))  # loaded, k_c, dFroll/dFn of the force and the blocked force, k_rock
        for row, s in zip(coefficients, segments):
            load = s.op.radial_load_n
            if load > 0.0 and s.sample_count > 0:
                tangent = rock_tangent(rock, load)
                row[:] = (1.0, blocked_stiffness_n_per_m(tangent.normal_stiffness_n_per_m, s.pair_radial_n_per_m),
                          csm_rolling_coefficient(rock, load), tangent.rolling_slope, tangent.normal_stiffness_n_per_m)
        loaded = np.repeat(coefficients[:, 0] == 1.0, counts)
        fx, fy = force.copy(), np.zeros_like(force)
        if loaded.any():
            k_c, roll, slope = (np.repeat(coefficients[:, c], counts)[loaded] for c in (1, 2, 3))
            blocked = k_c * path_error_m(self.params.periodic, cutter[loaded], head[loaded])
            fx[loaded] = force[loaded] + blocked
            fy[loaded] = roll * force[loaded] + slope * blocked
        return self._structured(fx, fy, counts, coefficients[:, 4])


class LightSegment(NamedTuple):
    """One step's input to ``LightVibration.segments``."""

    op: OperatingPoint
    excitation: ExcitationInput
    pair_radial_n_per_m: float
    first_sample: int
    sample_count: int

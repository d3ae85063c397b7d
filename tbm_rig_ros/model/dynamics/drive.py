"""From the hub to the accelerometers: the load path's errors and forces drive the rig structure.

Per block, the structure (``vibration.StructureFilter``) takes at the cutter

    dF_x = (F_t,x - F_ref,x) + F_b,      dF_y = (F_t,y - F_ref,y) + (dFroll/dFn) F_b,
    F_b  = k_c (e_path + f e_bearing)    (the blocked force of the geometric errors, ``periodic``)

F_t the force the hub passes on (its external force less its inertia), F_ref the first sample's
input (the structure starts at rest in its static deflection), e_path the ring runout
and rock-path height at the cutter and head angles, e_bearing the hub displacement the load
change does not explain: x_hub(t) - x_nominal(F_x(t)), with x_nominal the nominal bearing's
(no waviness, no scatter) quasi-static displacement averaged over the roller on the load line and
midway, tabulated on ``NOMINAL_POINTS`` loads. e_bearing holds the waviness, the roller scatter and
the bearing's own varying compliance. f is the structure's ``bearing_path_factor`` (1 in the
physical profile). The structure's rock-contact modes sit on the rock's slope k_rock at the
point's load (``DrivePoint.rock_stiffness_n_per_m``), retuned where it changes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..periodic import blocked_stiffness_n_per_m, path_error_m
from ..parameters import RigParameters
from ..vibration import StructureFilter
from .system import P_CAGE_0, DynamicsConfig, model_params, pair_equilibrium, quasi_static_equilibrium

__all__ = ["DrivePoint", "NOMINAL_POINTS", "StructureDrive", "drive_point"]

NOMINAL_POINTS = 64
NOMINAL_RANGE = (0.1, 2.5)
"""The tabulated loads, as fractions of the mean normal force."""
_TOL_M = 1e-10


@dataclass(frozen=True, eq=False)
class DrivePoint:
    """What the drive needs from one operating point (read-only arrays)."""

    blocked_stiffness_n_per_m: float
    """k_c: the rock contact in series with the pair (physical)."""
    bearing_path_factor: float
    rolling_slope: float
    nominal_force_n: np.ndarray
    nominal_x_m: np.ndarray
    rock_stiffness_n_per_m: float = 0.0
    """k_rock: the rock contact's slope, the spring of the structure's rock-contact modes (0: no contact)."""

    def bearing_error_m(self, force_x_n: np.ndarray, hub_x_m: np.ndarray) -> np.ndarray:
        if self.nominal_force_n.size == 0:
            return np.zeros_like(hub_x_m)
        return hub_x_m - np.interp(force_x_n, self.nominal_force_n, self.nominal_x_m)


def drive_point(config: DynamicsConfig, fs: float) -> DrivePoint:
    """k_c, dFroll/dFn and the nominal bearing's displacement table at the config's operating point."""
    forces, tangent = config.cutter_forces, config.rock_tangent
    fn = forces.normal_force_n
    if fn <= 0.0:
        return DrivePoint(0.0, 1.0, 0.0, np.empty(0), np.empty(0))
    k_pair = float(pair_equilibrium(config, fn, forces.rolling_force_n).stiffness[0, 0])
    k_c = blocked_stiffness_n_per_m(tangent.normal_stiffness_n_per_m, k_pair)
    grid = fn * np.linspace(*NOMINAL_RANGE, NOMINAL_POINTS)
    roll = (forces.rolling_force_n + forces.rolling_coefficient * (grid - fn)) if config.include_rolling_force \
        else np.zeros_like(grid)
    x = _nominal_x(config, fs, grid, roll)
    solved = np.isfinite(x)   # a load the nominal bearing cannot carry from the warm start is left out
    grid, x = (grid[solved], x[solved]) if solved.sum() >= 2 else (np.empty(0), np.empty(0))
    grid.setflags(write=False)
    x.setflags(write=False)
    return DrivePoint(k_c, config.rig.structure.bearing_path_factor, tangent.rolling_slope, grid, x,
                      tangent.normal_stiffness_n_per_m)


def _nominal_x(config: DynamicsConfig, fs: float, grid: np.ndarray, roll: np.ndarray) -> np.ndarray:
    """x of the nominal bearing at each load, averaged over two cage angles (on the line, midway)."""
    p, xy = model_params(config, grid[:2], roll[:2], fs, bearing_errors=False)
    scratch = np.empty(config.rig.geometry.roller_count)
    out = np.zeros(grid.size)
    for cage in (0.0, math.pi / config.rig.geometry.roller_count):
        p[P_CAGE_0] = cage
        x, y = xy
        for i in range(grid.size):
            xi, yi, _, _, _ = quasi_static_equilibrium(0.0, grid[i], roll[i], x, y, p, _TOL_M, scratch)
            out[i] += 0.5 * xi
            x, y = (xi, yi) if math.isfinite(xi) else (x, y)
    return out


class StructureDrive:
    """Block by block: cutter forces and the path's errors in, seat X and disc Y out (state carried)."""

    def __init__(self, rig: RigParameters, sample_rate_hz: float) -> None:
        self.rig = rig
        self._filter = StructureFilter(rig.structure, sample_rate_hz)
        self._reference: tuple[float, float] | None = None

    def __call__(self, point: DrivePoint, force_x_n: np.ndarray, force_y_n: np.ndarray,
                 bearing_error_m: np.ndarray, cutter_angle_rad: np.ndarray,
                 head_angle_rad: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Seat X and disc Y for the hub's transmitted force F_t (x, y) and its bearing error."""
        error = point.bearing_path_factor * bearing_error_m + path_error_m(self.rig.periodic, cutter_angle_rad,
                                                                           head_angle_rad)
        blocked = point.blocked_stiffness_n_per_m * error
        fx, fy = force_x_n + blocked, force_y_n + point.rolling_slope * blocked
        if self._reference is None:
            self._reference = (float(fx[0]), float(fy[0]))
        dfx, dfy = fx - self._reference[0], fy - self._reference[1]
        if dfx.size and point.rock_stiffness_n_per_m != self._filter.rock_stiffness_n_per_m:
            self._filter.retune(point.rock_stiffness_n_per_m, float(dfx[0]), float(dfy[0]))
        return self._filter(dfx, dfy)

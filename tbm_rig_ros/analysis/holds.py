"""Every hold of a recorded PLC history: thrust and speed at their (non-zero) set-points.

The paper's experiments are sequences of holds (a load, a speed, an interference) separated by
ramps, cooling or unloaded set-up steps. Holds are found from the PLC states alone, so programs of
any length work; nothing here knows a program's durations.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tbm_rig_ros.analysis.recorded import Series

SETPOINT_TOL = 1e-6
"""Relative tolerance of 'at its set-point' (the PLC's ramps end exactly on the set-point)."""
MIN_HOLD_S = 3.0
"""Shorter stretches at a set-point are not holds."""


@dataclass(frozen=True)
class Hold:
    """One hold: [start_ns, end_ns] of rig time (ns), the operating point it held."""

    start_ns: int
    end_ns: int
    radial_load_n: float
    speed_rpm: float
    interference_um: float
    program_step: int

    @property
    def duration_s(self) -> float:
        return (self.end_ns - self.start_ns) / 1e9

    @property
    def label(self) -> str:
        return f"{self.radial_load_n:.0f} N, {self.speed_rpm:.0f} rpm, {self.interference_um:.0f} µm"


def _at_setpoint(value: np.ndarray, setpoint: np.ndarray) -> np.ndarray:
    return (setpoint > 0) & (np.abs(value - setpoint) <= SETPOINT_TOL * np.maximum(setpoint, 1.0))


def find_holds(plc: Series, min_hold_s: float = MIN_HOLD_S) -> list[Hold]:
    """Holds in time order: runs of PLC states with thrust and speed at their non-zero set-points
    and set-points and interference unchanged, lasting at least `min_hold_s`."""
    v = plc.values
    on = _at_setpoint(v["thrust_n"], v["thrust_setpoint_n"]) & _at_setpoint(v["speed_rpm"],
                                                                           v["speed_setpoint_rpm"])
    key = np.column_stack((v["thrust_setpoint_n"], v["speed_setpoint_rpm"], v["interference_um"]))
    changed = np.any(np.diff(key, axis=0) != 0, axis=1) | (np.diff(on.astype(int)) != 0)
    starts = np.concatenate(([0], np.flatnonzero(changed) + 1))
    ends = np.concatenate((starts[1:], [on.size]))
    holds = []
    for a, b in zip(starts, ends):
        if not on[a]:
            continue
        start_ns, end_ns = int(plc.stamps_ns[a]), int(plc.stamps_ns[b - 1])
        if (end_ns - start_ns) / 1e9 >= min_hold_s:
            holds.append(Hold(start_ns, end_ns, float(v["thrust_setpoint_n"][a]),
                              float(v["speed_setpoint_rpm"][a]), float(v["interference_um"][a]),
                              int(v["program_step"][a])))
    return holds

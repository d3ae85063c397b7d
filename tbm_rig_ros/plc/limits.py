"""Ranges of the rig (paper, Table 2) and the checks that enforce them."""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from tbm_rig_ros import rig_ranges as R
from tbm_rig_ros.plc.errors import PlcInputError


@dataclass(frozen=True)
class RigLimits:
    """Operating limits of the rig. Loads and speeds may also be zero (unloaded, stopped)."""

    load_min_n: float = R.LOAD_MIN_N
    load_max_n: float = R.LOAD_MAX_N
    speed_min_rpm: float = R.SPEED_MIN_RPM
    speed_max_rpm: float = R.SPEED_MAX_RPM
    thrust_pressure_max_mpa: float = 20.0
    clamp_pressure_max_mpa: float = 13.0
    clamp_pressure_for_thrust_mpa: float = 8.0   # rock must be clamped before thrust is applied
    thrust_cylinder_area_m2: float = 5.0e-4      # 20 MPa × 5 cm² = 10 kN at the cutter
    body_temperature_max_c: float = 120.0        # over-temperature interlock (probe on tool body)
    # Plausible range of a body-probe reading; outside it the probe, not the cutter, is broken.
    # Assumed, not from a catalogue (no data sheet of the rig's probe at hand). A type-K thermocouple
    # or a Pt100 covers far more (−200…1250 °C, −200…850 °C), so a reading outside
    # −50…300 °C is a broken wire or converter (open thermocouple: full scale), not the
    # temperature of a steel tool body in a test hall (its bearing's grease is gone long
    # before 300 °C).
    probe_plausible_min_c: float = -50.0
    probe_plausible_max_c: float = 300.0
    interference_min_um: float = R.INTERFERENCE_MIN_UM
    interference_max_um: float = R.INTERFERENCE_MAX_UM
    interference_installed_um: float = R.INTERFERENCE_INSTALLED_UM

    def check_load(self, field: str, load_n: float) -> float:
        """Return `load_n` as float if it is 0 or within the test-load range, else raise."""
        load_n = float(load_n)
        if load_n == 0.0 or self.load_min_n <= load_n <= self.load_max_n:
            return load_n
        raise PlcInputError(f"{field}={load_n:g} N refused: allowed 0 (unloaded) or "
                            f"{self.load_min_n:g}–{self.load_max_n:g} N")

    def check_speed(self, field: str, speed_rpm: float) -> float:
        speed_rpm = float(speed_rpm)
        if speed_rpm == 0.0 or self.speed_min_rpm <= speed_rpm <= self.speed_max_rpm:
            return speed_rpm
        raise PlcInputError(f"{field}={speed_rpm:g} rpm refused: allowed 0 (stopped) or "
                            f"{self.speed_min_rpm:g}–{self.speed_max_rpm:g} rpm")

    def check_clamp(self, field: str, clamp_mpa: float) -> float:
        return _check_range(field, clamp_mpa, 0.0, self.clamp_pressure_max_mpa, "MPa")

    def check_interference(self, field: str, interference_um: float) -> float:
        return _check_range(field, interference_um, self.interference_min_um,
                            self.interference_max_um, "µm")

    def thrust_pressure_mpa(self, load_n: float) -> float:
        """Thrust cylinder oil pressure that delivers `load_n` at the cutter."""
        return load_n / self.thrust_cylinder_area_m2 / 1e6

    def __post_init__(self) -> None:
        for f in fields(self):
            if not math.isfinite(getattr(self, f.name)):
                raise PlcInputError(f"{f.name}={getattr(self, f.name)} refused: not a finite number")
        if not self.probe_plausible_min_c < self.body_temperature_max_c <= self.probe_plausible_max_c:
            raise PlcInputError(f"body_temperature_max_c={self.body_temperature_max_c:g} °C refused: "
                                f"allowed above {self.probe_plausible_min_c:g} and up to "
                                f"{self.probe_plausible_max_c:g} °C (the probe's plausible range)")
        max_load_n = self.thrust_pressure_max_mpa * 1e6 * self.thrust_cylinder_area_m2
        if self.load_max_n > max_load_n:
            raise PlcInputError(f"load_max_n={self.load_max_n:g} N needs more than the thrust "
                                f"cylinder's {self.thrust_pressure_max_mpa:g} MPa "
                                f"(at most {max_load_n:g} N)")


def _check_range(field: str, value: float, low: float, high: float, unit: str) -> float:
    value = float(value)
    if low <= value <= high:
        return value
    raise PlcInputError(f"{field}={value:g} {unit} refused: allowed {low:g}–{high:g} {unit}")

"""The body probe as the PLC sees it: the latest reading, and why it cannot be trusted.

A real PLC treats a missing or implausible sensor as a fault, never as "no news". Two kinds of
check, each naming the cause and the value:
- the value (any mode): NaN, ±inf, outside the probe's plausible range (`RigLimits`), above the
  over-temperature limit;
- the age (only while the cutter may move, see `PlcLogic`): no reading for longer than
  `ProbeWatch.timeout_s` of rig time, none at all within `timeout_s` of the PLC's first tick, or
  one stamped more than `timeout_s` ahead of rig time (a clock that cannot be trusted either).
`ProbeWatch(required=False)` runs deliberately without a probe: no age check; readings that do
arrive are still checked.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from tbm_rig_ros.plc.errors import PlcInputError
from tbm_rig_ros.plc.limits import RigLimits

TIMEOUT_MIN_S, TIMEOUT_MAX_S = 0.1, 3600.0


@dataclass(frozen=True)
class ProbeReading:
    stamp_ns: int          # rig time of the reading (header.stamp)
    temperature_c: float


@dataclass(frozen=True)
class ProbeWatch:
    """How the PLC watches the body probe: `required` (a missing or stale probe is a fault) and
    the longest silence it allows, `timeout_s` of rig time."""

    required: bool = True
    timeout_s: float = 3.0

    def __post_init__(self) -> None:
        if not TIMEOUT_MIN_S <= self.timeout_s <= TIMEOUT_MAX_S:  # also refuses NaN
            raise PlcInputError(f"probe_timeout_s={self.timeout_s:g} s refused: allowed "
                                f"{TIMEOUT_MIN_S:g}–{TIMEOUT_MAX_S:g} s")

    @property
    def timeout_ns(self) -> int:
        return round(self.timeout_s * 1e9)


def value_fault(reading: ProbeReading, limits: RigLimits) -> str | None:
    """Why the reading's value cannot be trusted or trips the over-temperature interlock."""
    value_c = reading.temperature_c
    if math.isnan(value_c):
        return f"body probe reading {value_c} °C is not a number"
    if math.isinf(value_c):
        return f"body probe reading {value_c} °C is infinite"
    if not limits.probe_plausible_min_c <= value_c <= limits.probe_plausible_max_c:
        return (f"body probe reading {value_c:.1f} °C is implausible: outside "
                f"{limits.probe_plausible_min_c:g}…{limits.probe_plausible_max_c:g} °C")
    if value_c > limits.body_temperature_max_c:
        return f"over-temperature: body {value_c:.1f} °C > {limits.body_temperature_max_c:g} °C"
    return None


def age_fault(reading: ProbeReading | None, now_ns: int, first_tick_ns: int,
              watch: ProbeWatch) -> str | None:
    """Why the probe counts as missing at rig time `now_ns`: silent too long, never heard of
    since the PLC's first tick at `first_tick_ns`, or stamped in the future."""
    allowed = f"(allowed {watch.timeout_s:g} s)"
    if reading is None:
        waited_ns = now_ns - first_tick_ns
        if waited_ns > watch.timeout_ns:
            return f"no body probe reading yet, {waited_ns * 1e-9:.2f} s after the PLC's first tick {allowed}"
        return None
    age_ns = now_ns - reading.stamp_ns
    if age_ns > watch.timeout_ns:
        return f"no body probe reading for {age_ns * 1e-9:.2f} s {allowed}"
    if -age_ns > watch.timeout_ns:
        return f"body probe reading stamped {-age_ns * 1e-9:.2f} s ahead of rig time {allowed}"
    return None

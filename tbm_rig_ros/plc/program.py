"""PLC test programs: YAML text → a validated, immutable `Program`.

Format::

    name: vibration-30um
    interference_um: 30        # bearing fit installed for this program (optional)
    sensors: [dh5980_x, dh5980_y, thermo_body]   # sensor nodes the program reads (optional: all)
    steps:
      - name: load             # optional
        thrust_n: 5000         # cutter load set-point, 0 or 2000–8000 N
        speed_rpm: 20          # 0 or 10–40 rpm
        clamp_mpa: 10          # optional, default 10 MPa, 0–13 MPa
        duration_s: 120        # rig time the step lasts, > 0
      - name: set-up-35um      # an interference set-up step: cutter stopped and unloaded
        thrust_n: 0
        speed_rpm: 0
        interference_um: 35    # the fit installed once thrust and speed are 0
        duration_s: 60
    faults:                    # optional: faults to rehearse, at rig times from the programme's start
      - {kind: silent, target: thermo_body, at_s: 30, duration_s: 5}   # `tbm_rig_ros.plc.faults`

Every step is checked before the program is accepted; an error names the step and the field.
`sensors` is for the experiment runner: a sensor the program does not list is left out of the
graph (the paper's temperature test read no accelerometer). `faults` (`plc.faults`) must each end
within the programme and target the simulator or a sensor the programme reads.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import yaml

from tbm_rig_ros.plc.errors import PlcInputError
from tbm_rig_ros.plc.faults import ACCELEROMETERS, PROBES, Fault, check_schedule, fault_as_dict, parse_fault
from tbm_rig_ros.plc.limits import RigLimits

_STEP_KEYS = {"name", "thrust_n", "speed_rpm", "clamp_mpa", "duration_s", "interference_um"}
_PROGRAM_KEYS = {"name", "interference_um", "steps", "description", "sensors", "faults"}
SENSOR_NODES = ACCELEROMETERS + PROBES   # ("dh5980_x", "dh5980_y", "thermo_body")
DEFAULT_CLAMP_MPA = 10.0
MAX_STEP_DURATION_S = 48 * 3600.0


@dataclass(frozen=True)
class ProgramStep:
    name: str
    thrust_n: float
    speed_rpm: float
    clamp_mpa: float
    duration_s: float
    interference_um: float | None = None   # set-up step: install this fit (unloaded, stopped)

    @property
    def duration_ns(self) -> int:
        return round(self.duration_s * 1e9)


@dataclass(frozen=True)
class Program:
    name: str
    steps: tuple[ProgramStep, ...]
    interference_um: float | None = None
    sensors: tuple[str, ...] = SENSOR_NODES
    faults: tuple[Fault, ...] = ()   # rehearsed faults, at rig times from the programme's start

    @property
    def duration_s(self) -> float:
        return sum(step.duration_s for step in self.steps)

    @property
    def duration_ns(self) -> int:
        return sum(step.duration_ns for step in self.steps)

    def as_dict(self) -> dict[str, Any]:
        """The program as `parse_program` reads it (for the PLC's run_program service)."""
        steps = [{k: v for k, v in vars(step).items() if v is not None} for step in self.steps]
        head: dict[str, Any] = {"name": self.name, "sensors": list(self.sensors), "steps": steps}
        if self.faults:
            head["faults"] = [fault_as_dict(fault) for fault in self.faults]
        return head if self.interference_um is None else {**head, "interference_um": self.interference_um}


def scale_program(program: Program, factor: float, min_duration_s: float = 60.0) -> Program:
    """A shorter (factor < 1) run of the same protocol: steps of at least `min_duration_s` (holds,
    cooling) last `factor` times as long, but no less than `min_duration_s`; ramps and set-ups
    keep their length."""
    if not 0.0 < factor <= 1.0:
        raise PlcInputError(f"duration scale factor={factor:g} refused: allowed 0 < factor ≤ 1")
    steps = tuple(replace(step, duration_s=max(min_duration_s, step.duration_s * factor))
                  if step.duration_s >= min_duration_s else step for step in program.steps)
    return replace(program, steps=steps)


def load_program(path: str | Path, limits: RigLimits = RigLimits()) -> Program:
    return parse_program(Path(path).read_text(encoding="utf-8"), limits)


def parse_program(text_or_dict: str | dict[str, Any], limits: RigLimits = RigLimits()) -> Program:
    """Parse and validate a program; raise `PlcInputError` naming step and field."""
    raw = _as_mapping(text_or_dict)
    unknown = set(raw) - _PROGRAM_KEYS
    if unknown:
        raise PlcInputError(f"program: unknown field(s) {sorted(unknown)}; "
                            f"allowed {sorted(_PROGRAM_KEYS)}")
    steps_raw = raw.get("steps")
    if not isinstance(steps_raw, list) or not steps_raw:
        raise PlcInputError("program: 'steps' must be a non-empty list")
    interference = raw.get("interference_um")
    if interference is not None:
        interference = limits.check_interference("program.interference_um",
                                                 _number("program", "interference_um", interference))
    steps = tuple(_parse_step(i, s, limits) for i, s in enumerate(steps_raw))
    sensors = _sensors(raw.get("sensors", list(SENSOR_NODES)))
    faults = _faults(raw.get("faults", []))
    check_schedule(faults, sensors, sum(step.duration_ns for step in steps))
    return Program(name=str(raw.get("name", "unnamed")), steps=steps, interference_um=interference,
                   sensors=sensors, faults=faults)


def _faults(value: Any) -> tuple[Fault, ...]:
    if not isinstance(value, list):
        raise PlcInputError(f"program: faults={value!r} must be a list of faults (kind, target, at_s, duration_s)")
    return tuple(parse_fault(f"fault {i}", raw) for i, raw in enumerate(value))


def _sensors(value: Any) -> tuple[str, ...]:
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise PlcInputError(f"program: sensors={value!r} must be a list of names from {list(SENSOR_NODES)}")
    unknown = [v for v in value if v not in SENSOR_NODES]
    if unknown:
        raise PlcInputError(f"program: sensors {unknown} unknown; allowed {list(SENSOR_NODES)}")
    return tuple(value)


def _as_mapping(text_or_dict: str | dict[str, Any]) -> dict[str, Any]:
    if isinstance(text_or_dict, dict):
        return text_or_dict
    try:
        raw = yaml.safe_load(text_or_dict)
    except yaml.YAMLError as exc:
        raise PlcInputError(f"program: not valid YAML ({exc})") from None
    if not isinstance(raw, dict):
        raise PlcInputError("program: expected a mapping with 'steps'")
    return raw


def _parse_step(index: int, raw: Any, limits: RigLimits) -> ProgramStep:
    where = f"step {index}"
    if not isinstance(raw, dict):
        raise PlcInputError(f"{where}: expected a mapping, got {raw!r}")
    where = f"step {index} ({raw['name']})" if "name" in raw else where
    unknown = set(raw) - _STEP_KEYS
    if unknown:
        raise PlcInputError(f"{where}: unknown field(s) {sorted(unknown)}; allowed {sorted(_STEP_KEYS)}")
    for key in ("thrust_n", "speed_rpm", "duration_s"):
        if key not in raw:
            raise PlcInputError(f"{where}: missing field '{key}'")
    duration = _number(where, "duration_s", raw["duration_s"])
    if not 0.0 < duration <= MAX_STEP_DURATION_S:
        raise PlcInputError(f"{where}: duration_s={duration:g} s refused: allowed "
                            f"0 < duration_s ≤ {MAX_STEP_DURATION_S:g} s")
    thrust = _number(where, "thrust_n", raw["thrust_n"])
    speed = _number(where, "speed_rpm", raw["speed_rpm"])
    clamp = _number(where, "clamp_mpa", raw.get("clamp_mpa", DEFAULT_CLAMP_MPA))
    try:
        thrust = limits.check_load("thrust_n", thrust)
        speed = limits.check_speed("speed_rpm", speed)
        clamp = limits.check_clamp("clamp_mpa", clamp)
    except PlcInputError as exc:
        raise PlcInputError(f"{where}: {exc}") from None
    if thrust > 0.0 and speed == 0.0:
        raise PlcInputError(f"{where}: thrust_n={thrust:g} N needs the cutter turning "
                            "(speed_rpm 10–40), got speed_rpm=0")
    if thrust > 0.0 and clamp < limits.clamp_pressure_for_thrust_mpa:
        raise PlcInputError(f"{where}: thrust_n={thrust:g} N needs clamp_mpa ≥ "
                            f"{limits.clamp_pressure_for_thrust_mpa:g} MPa, got {clamp:g}")
    interference = raw.get("interference_um")
    if interference is not None:
        interference = limits.check_interference(f"{where}: interference_um",
                                                 _number(where, "interference_um", interference))
        if thrust or speed:
            raise PlcInputError(f"{where}: interference_um set-up needs the cutter stopped and "
                                f"unloaded (thrust_n=0, speed_rpm=0), got thrust_n={thrust:g}, "
                                f"speed_rpm={speed:g}")
    return ProgramStep(str(raw.get("name", f"step{index}")), thrust, speed, clamp, duration, interference)


def _number(where: str, field: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise PlcInputError(f"{where}: {field}={value!r} is not a number")
    if not math.isfinite(value):  # YAML .nan, .inf, -.inf
        raise PlcInputError(f"{where}: {field}={value} refused: not a finite number")
    return float(value)

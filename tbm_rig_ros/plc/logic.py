"""`PlcLogic`: what the rig's PLC does each tick, free of ROS.

The PLC ramps the thrust, clamp pressure and cutter speed toward their targets, and enforces the
interlocks:
- thrust is only applied while the rock is clamped (clamp ≥ `clamp_pressure_for_thrust_mpa`) and
  the cutter turns at ≥ `speed_min_rpm`; the speed is only lowered once the thrust is off;
- a FAULT ramps thrust (at `estop_thrust_n_per_s`), then speed (at `estop_speed_rpm_per_s`), to
  zero and stays there until `start()` resets it; `status` names the cause. Causes: a thrust
  pressure above its limit, and the body probe (`tbm_rig_ros.plc.probe`):
  - at every tick in every mode but FAULT, the latest reading's value: NaN, ±inf, outside the
    probe's plausible range, or an over-temperature of the tool body;
  - while RUNNING or STOPPING (the cutter may move) and `ProbeWatch.required`, its age: no
    reading for longer than `ProbeWatch.timeout_s` of rig time, none since the PLC's first tick
    for that long, or one stamped that far ahead. IDLE and ESTOP do not need a probe (nothing
    is driven up), so a dead probe faults at the first tick after `start()`/`run_program()`
    (a probe never heard of: once `timeout_s` has passed since the PLC's first tick);
- an e-stop latches: the thrust ramps to zero at `estop_thrust_n_per_s` and the speed stops;
- a start permissive: with `ProbeWatch.required`, `start()` and `run_program()` are refused
  (PlcInputError starting with PROBE_NOT_CONNECTED) while no probe publisher is connected
  (`connect_probe`): a start would otherwise race the probe's discovery and fault at once.
A program sets the targets step by step in rig time. Readings come in through `read_probe`.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, fields, replace

from tbm_rig_ros.plc.errors import PlcInputError
from tbm_rig_ros.plc.limits import RigLimits
from tbm_rig_ros.plc.probe import ProbeReading, ProbeWatch, age_fault, value_fault
from tbm_rig_ros.plc.program import DEFAULT_CLAMP_MPA, Program

PROBE_NOT_CONNECTED = "start refused: body probe not connected"


class Mode(enum.IntEnum):
    """Values match tbm_rig_msgs/PlcState MODE_* constants."""

    IDLE = 0
    RUNNING = 1
    STOPPING = 2
    ESTOP = 3
    FAULT = 4


@dataclass(frozen=True)
class Ramps:
    thrust_n_per_s: float = 1000.0
    speed_rpm_per_s: float = 10.0
    clamp_mpa_per_s: float = 5.0
    estop_thrust_n_per_s: float = 8000.0
    estop_speed_rpm_per_s: float = 40.0

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if not (math.isfinite(value) and value > 0.0):
                raise PlcInputError(f"{f.name}={value} refused: allowed a finite rate > 0")


@dataclass(frozen=True)
class Targets:
    thrust_n: float = 0.0
    speed_rpm: float = 0.0
    clamp_mpa: float = 0.0


@dataclass(frozen=True)
class PlcSnapshot:
    """One PLC state; field names are those of tbm_rig_msgs/PlcState."""

    stamp_ns: int
    mode: Mode
    estop_latched: bool
    thrust_pressure_mpa: float
    clamp_pressure_mpa: float
    thrust_setpoint_n: float
    thrust_n: float
    speed_setpoint_rpm: float
    speed_rpm: float
    interference_um: float
    program_name: str
    program_step: int
    program_step_count: int
    programs_completed: int
    status: str


@dataclass
class _ProgramRun:
    program: Program
    step: int
    step_start_ns: int | None  # None until the first tick after the program was started


class PlcLogic:
    """Modes, set-points, ramps, interlocks and the program runner. Call `tick` with rig time."""

    def __init__(self, limits: RigLimits = RigLimits(), ramps: Ramps = Ramps(),
                 interference_um: float | None = None, probe: ProbeWatch = ProbeWatch()) -> None:
        self.limits = limits
        self.ramps = ramps
        self.probe = probe
        self.probe_reading: ProbeReading | None = None
        self.probe_publishers = 1  # the node reports the probe topic's matched publishers
        installed = limits.interference_installed_um if interference_um is None else interference_um
        self.interference_um = limits.check_interference("interference_um", installed)
        self.mode = Mode.IDLE
        self.estop_latched = False
        self.setpoints = Targets(clamp_mpa=DEFAULT_CLAMP_MPA)
        self.thrust_n = 0.0
        self.speed_rpm = 0.0
        self.clamp_mpa = 0.0
        self.status = "idle"
        self.programs_completed = 0
        self._run: _ProgramRun | None = None
        self._last_ns: int | None = None
        self._first_ns: int | None = None

    # --- commands ---------------------------------------------------------------------------
    def set_setpoints(self, thrust_n: float | None = None, speed_rpm: float | None = None,
                      clamp_mpa: float | None = None) -> None:
        """Change manual set-points (validated); they act while RUNNING without a program."""
        new = self.setpoints
        if thrust_n is not None:
            new = replace(new, thrust_n=self.limits.check_load("thrust_setpoint_n", thrust_n))
        if speed_rpm is not None:
            new = replace(new, speed_rpm=self.limits.check_speed("speed_setpoint_rpm", speed_rpm))
        if clamp_mpa is not None:
            new = replace(new, clamp_mpa=self.limits.check_clamp("clamp_setpoint_mpa", clamp_mpa))
        self.setpoints = new

    def set_interference(self, interference_um: float) -> None:
        """A different bearing fit can only be installed while the cutter is unloaded."""
        value = self.limits.check_interference("interference_um", interference_um)
        if value != self.interference_um and (self.thrust_n > 0.0 or self.speed_rpm > 0.0):
            raise PlcInputError("interference_um can only change while thrust and speed are 0")
        self.interference_um = value

    def start(self) -> str:
        """Run with the manual set-points; also resets a latched e-stop or a fault."""
        self._check_permissive()
        self.estop_latched = False
        self.mode = Mode.RUNNING
        self.status = "running on manual set-points" if self._run is None else self.status
        return "started"

    def stop(self) -> str:
        """Ramp thrust, then speed, to zero; abandons a running program."""
        if self.mode in (Mode.ESTOP, Mode.FAULT):
            return f"not stopping: mode is {self.mode.name}"
        self._run = None
        self.mode = Mode.STOPPING
        self.status = "stopping: ramping thrust and speed to zero"
        return "stopping"

    def estop(self, reason: str = "e-stop pressed") -> str:
        self._run = None
        self.estop_latched = True
        self.mode = Mode.ESTOP
        self.status = f"E-STOP: {reason}"
        return "e-stop latched"

    def run_program(self, program: Program) -> str:
        if self.mode in (Mode.ESTOP, Mode.FAULT):
            raise PlcInputError(f"cannot run program in mode {self.mode.name}; call start first")
        if self._run is not None:
            raise PlcInputError(f"program '{self._run.program.name}' is still running")
        self._check_permissive()
        if program.interference_um is not None:
            self.set_interference(program.interference_um)
        self._run = _ProgramRun(program, 0, None)
        self.mode = Mode.RUNNING
        self.status = f"program '{program.name}' step 0 ({program.steps[0].name})"
        return f"program '{program.name}' accepted: {len(program.steps)} steps, {program.duration_s:g} s"

    def _check_permissive(self) -> None:
        if self.probe.required and self.probe_publishers < 1:
            raise PlcInputError(f"{PROBE_NOT_CONNECTED}: {self.probe_publishers} publishers of its "
                                "topic matched (allowed: at least 1 while probe_required)")

    # --- inputs -----------------------------------------------------------------------------
    def connect_probe(self, publishers: int) -> None:
        """How many publishers of the probe's topic this PLC's subscription has matched."""
        self.probe_publishers = int(publishers)

    def read_probe(self, stamp_ns: int, temperature_c: float) -> None:
        """The body probe's latest reading (°C) taken at rig time `stamp_ns` (ns); judged at the
        next tick, whatever its value."""
        self.probe_reading = ProbeReading(int(stamp_ns), float(temperature_c))

    def probe_missing(self, now_ns: int) -> str | None:
        """Why the probe counts as missing at rig time `now_ns` in the current mode (a FAULT at
        the next tick), or None. Never while IDLE, ESTOP or FAULT, or if it is not required."""
        if not self.probe.required or self.mode not in (Mode.RUNNING, Mode.STOPPING):
            return None
        first_ns = now_ns if self._first_ns is None else self._first_ns
        return age_fault(self.probe_reading, now_ns, first_ns, self.probe)

    # --- the cycle --------------------------------------------------------------------------
    def tick(self, stamp_ns: int, probe_judged_ns: int | None = None) -> PlcSnapshot:
        """Advance to rig time `stamp_ns` (ns) and return the state at that time. The probe's
        age is judged at `probe_judged_ns` (default `stamp_ns`): a PLC ticking ahead of the
        simulator (`plc.lead`) judges it at the simulator's clock, which the readings can have
        reached."""
        dt_s = 0.0 if self._last_ns is None else max(0, stamp_ns - self._last_ns) * 1e-9
        self._last_ns = stamp_ns
        self._first_ns = stamp_ns if self._first_ns is None else self._first_ns
        self._check_interlocks(stamp_ns if probe_judged_ns is None else probe_judged_ns)
        self._advance_program(stamp_ns)
        self._ramp(self._targets(), dt_s)
        self._set_up_interference()
        if self.mode == Mode.STOPPING and self.thrust_n == 0.0 and self.speed_rpm == 0.0:
            self.mode, self.status = Mode.IDLE, "idle"
        return self._snapshot(stamp_ns)

    def _check_interlocks(self, now_ns: int) -> None:
        if self.mode == Mode.FAULT:
            return
        reading = self.probe_reading
        reason = (value_fault(reading, self.limits) if reading is not None else None) \
            or self.probe_missing(now_ns) or self._pressure_fault()
        if reason is not None:
            self._fault(reason)

    def _pressure_fault(self) -> str | None:
        pressure_mpa = self.limits.thrust_pressure_mpa(self.thrust_n)
        if pressure_mpa > self.limits.thrust_pressure_max_mpa:
            return (f"thrust pressure {pressure_mpa:.1f} MPa above limit "
                    f"{self.limits.thrust_pressure_max_mpa:g} MPa")
        return None

    def _set_up_interference(self) -> None:
        """A set-up step installs its fit once the cutter has stopped and is unloaded."""
        run = self._run
        step = run.program.steps[run.step] if run is not None else None
        if step is not None and step.interference_um is not None and self.thrust_n == 0.0 \
                and self.speed_rpm == 0.0:
            self.interference_um = step.interference_um

    def _fault(self, reason: str) -> None:
        self._run = None
        self.mode = Mode.FAULT
        self.status = f"FAULT: {reason}"

    def _advance_program(self, stamp_ns: int) -> None:
        run = self._run
        if run is None:
            return
        if run.step_start_ns is None:
            run.step_start_ns = stamp_ns
        while stamp_ns - run.step_start_ns >= run.program.steps[run.step].duration_ns:
            run.step_start_ns += run.program.steps[run.step].duration_ns
            run.step += 1
            if run.step == len(run.program.steps):
                self._finish_program(run.program)
                return
        self.status = f"program '{run.program.name}' step {run.step} ({run.program.steps[run.step].name})"

    def _finish_program(self, program: Program) -> None:
        self._run = None
        self.programs_completed += 1
        self.setpoints = replace(self.setpoints, thrust_n=0.0, speed_rpm=0.0)
        self.mode = Mode.STOPPING
        self.status = f"program '{program.name}' completed"

    def _targets(self) -> Targets:
        if self.mode in (Mode.ESTOP, Mode.FAULT, Mode.STOPPING, Mode.IDLE):
            return Targets(clamp_mpa=self.clamp_mpa if self.mode != Mode.IDLE else self.setpoints.clamp_mpa)
        if self._run is not None:
            step = self._run.program.steps[self._run.step]
            return Targets(step.thrust_n, step.speed_rpm, step.clamp_mpa)
        return self.setpoints

    def _ramp(self, target: Targets, dt_s: float) -> None:
        fast = self.mode in (Mode.ESTOP, Mode.FAULT)
        thrust_rate = self.ramps.estop_thrust_n_per_s if fast else self.ramps.thrust_n_per_s
        speed_rate = self.ramps.estop_speed_rpm_per_s if fast else self.ramps.speed_rpm_per_s
        self.clamp_mpa = _toward(self.clamp_mpa, target.clamp_mpa, self.ramps.clamp_mpa_per_s * dt_s)
        thrust_allowed = (self.clamp_mpa >= self.limits.clamp_pressure_for_thrust_mpa
                          and self.speed_rpm >= self.limits.speed_min_rpm)
        thrust_target = target.thrust_n if thrust_allowed else 0.0
        self.thrust_n = _toward(self.thrust_n, thrust_target, thrust_rate * dt_s)
        # keep the cutter turning while it is still pressed into the rock
        speed_target = target.speed_rpm if (self.thrust_n == 0.0 or target.speed_rpm > 0.0) \
            else max(self.speed_rpm, self.limits.speed_min_rpm)
        self.speed_rpm = _toward(self.speed_rpm, speed_target, speed_rate * dt_s)

    def _snapshot(self, stamp_ns: int) -> PlcSnapshot:
        run = self._run
        return PlcSnapshot(
            stamp_ns=stamp_ns, mode=self.mode, estop_latched=self.estop_latched,
            thrust_pressure_mpa=self.limits.thrust_pressure_mpa(self.thrust_n),
            clamp_pressure_mpa=self.clamp_mpa,
            thrust_setpoint_n=self._targets().thrust_n, thrust_n=self.thrust_n,
            speed_setpoint_rpm=self._targets().speed_rpm, speed_rpm=self.speed_rpm,
            interference_um=self.interference_um,
            program_name=run.program.name if run else "", program_step=run.step if run else 0,
            program_step_count=len(run.program.steps) if run else 0,
            programs_completed=self.programs_completed, status=self.status)


def _toward(value: float, target: float, max_change: float) -> float:
    if abs(target - value) <= max_change:
        return target
    return value + max_change if target > value else value - max_change

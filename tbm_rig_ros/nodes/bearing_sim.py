"""Bearing simulator node: owns rig time, steps the bearing model, publishes state and vibration.

Each step of `step_sec` of rig time: read the latest PLC state (thrust, speed, interference), run
`RigModel.step`, publish the vibration block of [t, t+dt) stamped t, the bearing state at t+dt,
then `/clock` = t+dt. In sim time with `lockstep_plc` the next step waits until it holds the
PLC's states up to t+dt (one stamped t+dt or later) and steps with the latest stamped ≤ t+dt, so
every run is deterministic whatever the speed-up. A PLC that ticks ahead (its `lead_ticks`) has
them there already; one that ticks per `/clock` answers each clock; `real_time_factor` (0 = as fast
as possible, 1 = wall clock) caps the pace. For hardware in the loop set `publish_clock:=false`,
`lockstep_plc:=false`, `real_time_factor:=1.0`: stamps are then wall-clock time. Rehearsed
faults on `bearing_sim` (its ``faults`` parameter, `nodes.fault_injection`) act on the true
vibration every accelerometer reads, each channel alike (a dropout publishes no block).
"""

from __future__ import annotations

import array
import collections
import time

import numpy as np
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from std_srvs.srv import Trigger
from tbm_rig_msgs.msg import BearingState, PlcState, VibrationBlock

from tbm_rig_ros.model import OperatingPoint, Profile, RigModel, RigParameters
from tbm_rig_ros.model.fingerprint import MODEL_HASH_KEY, model_hash, simulator_parameters
from tbm_rig_ros.model.profile_file import check_profile_file, load_profile_file
from tbm_rig_ros.model.structure import load_structure_file
from tbm_rig_ros import contract
from tbm_rig_ros.hil.faults import Block
from tbm_rig_ros.nodes.fault_injection import FaultInjector
from tbm_rig_ros.nodes.params import Parameters, ParamSpec
from tbm_rig_ros.nodes.qos import CLOCK_QOS, DATA_QOS
from tbm_rig_ros.nodes.publications import Publications
from tbm_rig_ros.nodes.runtime import ns_to_stamp, run_node, stamp_to_ns
from tbm_rig_ros.plc import RigLimits
from tbm_rig_ros.plc.sim_timing import (CLOCK_REPEAT_S, Lockstep, Pace, PaceOrigin, PlcWait, StartGate,
                                        answers_clock, end_reached, settle)


def _check_vibration_model(value: str) -> None:
    if value not in ("dynamics", "excitation"):
        raise ValueError(f"vibration_model={value!r} refused: allowed 'dynamics' or 'excitation'")


def _check_profile(value: str) -> None:
    Profile.parse(value)


def _check_structure_file(value: str) -> None:
    """'' (the packaged structure) or a readable, valid structure file (every mode and value checked)."""
    if value:
        try:
            load_structure_file(value)
        except ValueError as exc:
            raise ValueError(f"structure_file={value!r} refused: {exc}") from None


def _check_profile_file(value: str) -> None:
    """'' (no file) or a readable, valid profile file (every path and value checked)."""
    try:
        check_profile_file(value)
    except ValueError as exc:
        raise ValueError(f"profile_file={value!r} refused: {exc}") from None


SPECS = [
    ParamSpec("sample_rate_hz", 20000.0, "vibration sample rate (Hz)", 1000.0, 100000.0),
    ParamSpec("step_sec", contract.SIM_STEP_S, "rig time per simulation step and vibration block (s)", 0.001, 1.0),
    ParamSpec("real_time_factor", 0.0, "pace: rig seconds per wall second; 0 = as fast as possible",
              0.0, 10000.0),
    ParamSpec("autostart", True, "start stepping at once (false: wait for ~/start)"),
    ParamSpec("end_time_sec", 0.0, "stop stepping at this rig time (s); 0 = never", 0.0, 1e7),
    ParamSpec("publish_clock", True, "publish /clock (sim-time runs); false for wall-clock HIL runs"),
    ParamSpec("lockstep_plc", True, "wait for the PLC state of each step (deterministic sim time)"),
    ParamSpec("min_vibration_subscribers", 0, "do not step before /rig/bearing/vibration has matched "
              "this many subscribers (sensors, recorder)", 0, 100),
    ParamSpec("min_state_subscribers", 0, "do not step before /rig/bearing/state has matched this many "
              "subscribers (probe, recorder)", 0, 100),
    ParamSpec("plc_timeout_sec", 5.0, "wall time to wait for the PLC before stepping without it",
              0.01, 600.0),
    ParamSpec("seed", 0, "seed of the rock-chipping excitation", 0, 2**31 - 1),
    ParamSpec("vibration_model", "dynamics", "acceleration from the nonlinear bearing model's fast "
              "solver (dynamics) or from the chipping force on the modes directly (excitation)",
              check=_check_vibration_model, read_only=True),
    ParamSpec("vibration", True, "compute and publish /rig/bearing/vibration; false for thermal-only "
              "runs (hours of rig time with no accelerometer, e.g. the temperature test)", read_only=True),
    ParamSpec("profile", "physical", "model profile: physical (standard physics) or paper (calibrated "
              "on the paper's values, see scripts/fit_paper_profile.py)", check=_check_profile, read_only=True),
    ParamSpec("profile_file", "", "YAML profile file (e.g. from tbm-rig calibrate): its base profile and "
              "parameter overrides replace `profile`; '' = none", check=_check_profile_file, read_only=True),
    ParamSpec("structure_file", "", "YAML rig-structure file (modes, e.g. from tbm-rig calibrate modal) in place "
              "of the profile's; '' = the profile's", check=_check_structure_file, read_only=True),
    ParamSpec("initial_temperature_c", 20.0, "temperature of every part at start (°C)", -20.0, 60.0),
    ParamSpec("ambient_temperature_c", 20.0, "ambient temperature (°C)", -20.0, 60.0),
]
TIMER_BUDGET_SEC = 0.02  # longest run of steps in one timer callback (wall s): callbacks stay served
CLOCK_REPEAT_SEC = CLOCK_REPEAT_S  # wall time after which an unanswered /clock is published again


class BearingSimNode(Node):
    def __init__(self, cli_args: list[str] | None = None) -> None:
        super().__init__("bearing_sim", cli_args=cli_args)
        p = self.params = Parameters(self, SPECS)
        self.publications = Publications(self)
        self.step_ns = round(p["step_sec"] * 1e9)
        base = RigParameters(sample_rate_hz=p["sample_rate_hz"], seed=p["seed"])
        self.model = RigModel(self._rig_parameters(base),
                              initial_temperature_c=p["initial_temperature_c"],
                              dynamics=p["vibration_model"] == "dynamics", vibration=p["vibration"])
        self.offset_ns = 0 if p["publish_clock"] else time.time_ns()
        self.faults = FaultInjector(self, VIBRATION_CHANNELS, origin_ns=self.offset_ns)  # its rig time 0
        self.plc: PlcState | None = None              # the PLC state the next step uses
        self.plc_ahead: collections.deque[PlcState] = collections.deque()  # lockstep: stamped later
        self.running = False
        self.finished = False
        self.sequence = 0
        self._reset_wait()
        self.pace_origin: PaceOrigin | None = None
        # no /clock publisher at all in wall-clock (HIL) runs: an empty /clock would be recorded
        self.clock_pub = self.publications.counted(self.create_publisher(Clock, contract.CLOCK, CLOCK_QOS)) \
            if p["publish_clock"] else None
        self.state_pub = self.publications.counted(self.create_publisher(BearingState, contract.in_node_namespace(contract.BEARING_STATE), DATA_QOS))
        self.vib_pub = self.publications.counted(self.create_publisher(VibrationBlock, contract.in_node_namespace(contract.VIBRATION), DATA_QOS))
        self.create_subscription(PlcState, contract.in_node_namespace(contract.PLC_STATE), self._on_plc, DATA_QOS)
        self.create_service(Trigger, "~/start", self._srv_start)
        self.create_service(Trigger, "~/stop", self._srv_stop)
        self.create_timer(Pace(p["real_time_factor"]).timer_period_s(p["step_sec"]), self._on_timer)
        if p["autostart"]:
            self._start()

    def _rig_parameters(self, base: RigParameters) -> RigParameters:
        """The model from `profile`, `profile_file` and `structure_file` by the rule the bag's model
        hash follows (`model.fingerprint.simulator_parameters`), each file and the hash logged."""
        p = self.params
        params = simulator_parameters(p["profile"], p["profile_file"], p["structure_file"], base)
        if p["profile_file"]:
            loaded = load_profile_file(p["profile_file"])
            self.get_logger().info(f"model: profile file {p['profile_file']} ({loaded.base.value} "
                                   f"profile with {', '.join(loaded.values())} set, in place of "
                                   f"profile={p['profile']!r}; {loaded.provenance})")
        if p["structure_file"]:
            structure = params.structure
            self.get_logger().info(f"model: structure file {p['structure_file']} ({len(structure.modes)} modes: "
                                   + ", ".join(f"{m.name} {m.natural_frequency_hz:.4g} Hz"
                                             + (" (follows the rock contact)" if m.follows_rock_contact else "")
                                             for m in structure.modes)
                                   + f"; bearing path factor {structure.bearing_path_factor:g}; {structure.provenance})")
        self.get_logger().info(f"model: {MODEL_HASH_KEY} {model_hash(params, p['vibration_model'])}")
        return params

    @property
    def now_ns(self) -> int:
        return self.offset_ns + self.model.time_ns

    # --- control ----------------------------------------------------------------------------
    def _start(self) -> str:
        if self.finished:
            return f"finished at rig time {self.model.time_ns / 1e9:g} s"
        self.running = True
        self._reset_pace()
        self._reset_wait()
        self._publish_clock()
        return f"stepping from rig time {self.model.time_ns / 1e9:g} s"

    def _srv_start(self, request, response):
        response.message, response.success = self._start(), not self.finished
        return response

    def _srv_stop(self, request, response):
        self.running = False
        response.success = True
        response.message = f"stopped at rig time {self.model.time_ns / 1e9:g} s after {self.sequence} steps"
        self.get_logger().info(response.message)
        return response

    # --- stepping: the timing rules are plc.sim_timing's; here they are fed and acted on ---------
    def _on_plc(self, msg: PlcState) -> None:
        """A state answering this step's /clock is stepped on at once; states a leading PLC sent
        ahead wait for the timer, which steps through them in a burst (one wake-up of every
        reader per burst, not per step)."""
        if not self.params["lockstep_plc"]:
            self.plc = msg
        else:
            self.plc_ahead.append(msg)
            if not answers_clock(stamp_to_ns(msg.header.stamp), self.now_ns):
                return
        self._try_step()

    def _on_timer(self) -> None:
        deadline = time.monotonic() + TIMER_BUDGET_SEC
        while time.monotonic() < deadline and self._try_step():
            pass

    def _try_step(self) -> bool:
        if not self.running:
            return False
        if not self._subscribed():
            # the start gate is closed: pacing and the PLC timeout count from when it opens
            self._reset_pace()
            self._reset_wait()
            return False
        if not Pace(self.params["real_time_factor"]).is_due(self.pace_origin, time.monotonic(),
                                                            self.model.time_ns):
            return False
        if end_reached(round(self.params["end_time_sec"] * 1e9), self.model.time_ns):
            self.running, self.finished = False, True
            self.get_logger().info(f"end_time_sec reached after {self.sequence} steps")
            return False
        if not self._plc_ready():
            return False
        self._step()
        return True

    def _subscribed(self) -> bool:
        """The start gate: every expected reader of our data has matched, so none misses the start."""
        if self.sequence > 0:
            return True  # the gate guards the first step only: no counts asked after it
        gate = StartGate(self.params["min_vibration_subscribers"], self.params["min_state_subscribers"])
        return gate.is_open(self.vib_pub.get_subscription_count(), self.state_pub.get_subscription_count())

    def _plc_ready(self) -> bool:
        if not self.params["lockstep_plc"] or self._plc_state_known(self.now_ns):
            return True
        verdict = Lockstep(self.params["plc_timeout_sec"], CLOCK_REPEAT_SEC).look(self.wait, time.monotonic())
        self.wait = verdict.wait
        if verdict.repeat_clock:
            # a PLC that joined late missed the /clock it should answer: say it again
            self._publish_clock()
        if verdict.step_anyway:
            self.get_logger().warn(f"no PLC state for rig time {self.model.time_ns / 1e9:g} s within "
                                   f"{self.params['plc_timeout_sec']:g} s; stepping with the last one")
        return verdict.step_anyway

    def _plc_state_known(self, now_ns: int) -> bool:
        """Whether the PLC's states up to `now_ns` are all in (see `settle`); `self.plc` becomes
        the latest stamped ≤ `now_ns` (the first, if none is)."""
        ahead = self.plc_ahead
        current_ns = None if self.plc is None else stamp_to_ns(self.plc.header.stamp)
        settled = settle(now_ns, current_ns, (stamp_to_ns(m.header.stamp) for m in ahead))
        for _ in range(settled.taken):
            self.plc = ahead.popleft()
        if settled.peek_first:
            self.plc = ahead[0]
        return settled.known

    def _step(self) -> None:
        start_ns = self.now_ns
        result = self.model.step(self._operating_point(), self.step_ns * 1e-9)
        self.sequence += 1
        if self.model.vibration:
            vibration = self._vibration(start_ns, result)
            if vibration is not None:
                self.vib_pub.publish(vibration)
        self.state_pub.publish(self._state(result.snapshot))
        self._publish_clock()
        self._reset_wait()

    def _reset_wait(self) -> None:
        """A new /clock is out: start waiting for the PLC's answer to it."""
        self.wait = PlcWait(time.monotonic())

    def _reset_pace(self) -> None:
        """The pace counts from now."""
        self.pace_origin = PaceOrigin(time.monotonic(), self.model.time_ns)

    def _operating_point(self) -> OperatingPoint:
        ambient = self.params["ambient_temperature_c"]
        if self.plc is None:
            return OperatingPoint(radial_load_n=0.0, speed_rpm=0.0,
                                  interference_um=RigLimits().interference_installed_um,
                                  ambient_temperature_c=ambient)
        return OperatingPoint(radial_load_n=self.plc.thrust_n, speed_rpm=self.plc.speed_rpm,
                              interference_um=self.plc.interference_um, ambient_temperature_c=ambient)

    def _publish_clock(self) -> None:
        if self.clock_pub is not None:
            msg = Clock()
            ns_to_stamp(self.now_ns, msg.clock)
            self.clock_pub.publish(msg)

    def _vibration(self, start_ns: int, result) -> VibrationBlock | None:
        """The step's block, as the simulator's faults leave each channel; None: dropped."""
        rate_hz = self.params["sample_rate_hz"]
        channels = {name: self.faults.block(name, Block(start_ns, getattr(result, name), rate_hz))
                    for name in VIBRATION_CHANNELS}
        if any(block is None for block in channels.values()):
            return None
        msg = VibrationBlock()
        ns_to_stamp(start_ns, msg.header.stamp)
        msg.header.frame_id = "cutter"
        msg.sequence = self.sequence
        msg.sample_rate_hz = rate_hz
        msg.seat_x_mps2 = _float32(channels["seat_x_mps2"].samples)
        msg.disc_y_mps2 = _float32(channels["disc_y_mps2"].samples)
        return msg

    def _state(self, snap) -> BearingState:
        msg = BearingState()
        ns_to_stamp(self.now_ns, msg.header.stamp)
        msg.header.frame_id = "cutter"
        msg.sequence = self.sequence
        for field in STATE_FIELDS:
            setattr(msg, field, getattr(snap, field))
        return msg


VIBRATION_CHANNELS = ("seat_x_mps2", "disc_y_mps2")
STATE_FIELDS = [f for f in BearingState.get_fields_and_field_types() if f not in ("header", "sequence")]


def _float32(samples: np.ndarray) -> array.array:
    # assigning a numpy array to a float32[] field copies element by element (~100x slower)
    return array.array("f", np.asarray(samples, dtype=np.float32).tobytes())


NODE_CLASS = BearingSimNode  # a group's member (`nodes.group`): made with its own cli_args

def main(args: list[str] | None = None) -> int:
    return run_node(BearingSimNode, args)


if __name__ == "__main__":
    raise SystemExit(main())

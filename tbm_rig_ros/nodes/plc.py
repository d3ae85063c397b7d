"""PLC stand-in node: set-points, ramps, interlocks, e-stop and test programs on the ROS graph.

In sim time it is data-driven: every `/clock` tick advances the PLC to that rig time and publishes
one `PlcState` stamped with it (the bearing simulator waits for that state before its next step).
On the wall clock it ticks on a timer of `state_period_sec`.

The body probe (`temperature_topic`) is an interlock input: each reading goes to the core with its
`header.stamp`; a NaN/inf/implausible value, an over-temperature, or — with `probe_required` —
no reading for `probe_timeout_sec` of rig time while running is a FAULT naming the cause
(`tbm_rig_ros.plc.probe`). In sim time a flat-out simulator can outrun a live probe by seconds
of rig time; a tick whose reading is overdue is therefore held for up to `probe_lag_wait_sec`
of wall time (rig time stands still meanwhile: the simulator waits for this tick's state), and
ticked as soon as a fresh reading arrives, or with the FAULT when the wait runs out. So a dead
probe faults at the same rig time whatever the pace.

With `lead_ticks` > 0 the PLC ticks on the simulator's grid (learnt from `/clock`) up to that
many steps ahead (`tbm_rig_ros.plc.lead`): the same states without one round trip per step, and
an interlock acts within (lead_ticks + 1) steps of rig time.

Services: ~/start, ~/stop and ~/estop (std_srvs/Trigger, executed on every call, for hand use),
~/start_once (tbm_rig_msgs/Command) and ~/run_program (tbm_rig_msgs/RunProgram), executed once
per request id (`plc.requests.RequestLog`): a client that got no reply calls again with the same
id and gets the first reply, and neither a programme nor a start (which resets a latched e-stop
or a fault) runs twice. Every reply goes out or is reported lost by name (`nodes.replies`: Fast
DDS can fail to send a reply to a client discovered moments before; it is sent again).
"""

from __future__ import annotations

import hashlib
import time
from dataclasses import replace

from rclpy.clock import Clock as RosClock
from rclpy.clock import ClockType
from rclpy.node import Node
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Temperature
from std_srvs.srv import Trigger
from tbm_rig_msgs.msg import PlcState
from tbm_rig_msgs.srv import Command, RunProgram

from tbm_rig_ros import contract
from tbm_rig_ros.nodes.params import Parameters, ParamSpec
from tbm_rig_ros.nodes.qos import CLOCK_QOS, DATA_QOS
from tbm_rig_ros.nodes.publications import Publications
from tbm_rig_ros.nodes.replies import Replies
from tbm_rig_ros.nodes.runtime import events_executor, ns_to_stamp, run_node, stamp_to_ns
from tbm_rig_ros.plc import PlcInputError, PlcLogic, PlcSnapshot, ProbeWatch, RigLimits, parse_program
from tbm_rig_ros.plc.lead import LEAD_TICKS_MAX, Lead
from tbm_rig_ros.plc.logic import Ramps
from tbm_rig_ros.plc.probe import TIMEOUT_MAX_S, TIMEOUT_MIN_S
from tbm_rig_ros.plc.requests import RequestLog

LIMITS = RigLimits()
PROBE = ProbeWatch()
HOLD_POLL_SEC = 0.02  # wall-clock period at which a held tick looks at its wait again
REQUESTS_REMEMBERED = 1024  # replies kept for repeats of ~/start_once and ~/run_program (chosen)


def _specs() -> list[ParamSpec]:
    L = LIMITS
    return [
        ParamSpec("thrust_setpoint_n", 0.0, "cutter load set-point: 0 (unloaded) or "
                  f"{L.load_min_n:g}–{L.load_max_n:g} N", 0.0, L.load_max_n,
                  lambda v: L.check_load("thrust_setpoint_n", v)),
        ParamSpec("speed_setpoint_rpm", 0.0, "cutter speed set-point: 0 (stopped) or "
                  f"{L.speed_min_rpm:g}–{L.speed_max_rpm:g} rpm", 0.0, L.speed_max_rpm,
                  lambda v: L.check_speed("speed_setpoint_rpm", v)),
        ParamSpec("clamp_setpoint_mpa", 10.0, "rock clamp cylinder pressure set-point (MPa)",
                  0.0, L.clamp_pressure_max_mpa),
        ParamSpec("interference_um", L.interference_installed_um, "diametral interference of the installed bearing "
                  "(µm); changeable only while unloaded", L.interference_min_um, L.interference_max_um),
        ParamSpec("thrust_ramp_n_per_s", 1000.0, "thrust ramp rate (N/s)", 1.0, 1e5),
        ParamSpec("speed_ramp_rpm_per_s", 10.0, "speed ramp rate (rpm/s)", 0.1, 1e3),
        ParamSpec("estop_thrust_ramp_n_per_s", 8000.0, "thrust ramp rate on e-stop (N/s)", 1.0, 1e6),
        ParamSpec("body_temperature_max_c", LIMITS.body_temperature_max_c,
                  "over-temperature interlock on the tool-body probe (°C)", 20.0,
                  L.probe_plausible_max_c),
        ParamSpec("probe_required", PROBE.required, "the body probe must report while the cutter "
                  "may move: none for probe_timeout_sec is a FAULT; false runs deliberately without "
                  "a probe (readings that do arrive are still checked)"),
        ParamSpec("probe_timeout_sec", PROBE.timeout_s, "longest silence of the body probe while "
                  "running, in rig time (s)", TIMEOUT_MIN_S, TIMEOUT_MAX_S),
        ParamSpec("probe_lag_wait_sec", 3.0, "sim time only: wall time a tick with an overdue probe "
                  "reading waits for a probe lagging behind the simulator before it faults (s); "
                  "keep below bearing_sim's plc_timeout_sec", 0.0, 4.0),
        ParamSpec("lead_ticks", 0, "sim time only: how many simulator steps ahead of /clock (and of "
                  "the newest probe reading) the PLC ticks; 0 = one tick per /clock (lockstep). An "
                  "interlock acts within lead_ticks + 1 steps of rig time", 0, LEAD_TICKS_MAX,
                  read_only=True),
        ParamSpec("state_period_sec", 0.02, "state period when ticking on the wall clock (s)",
                  0.001, 1.0),
        ParamSpec("temperature_topic", contract.in_node_namespace(contract.temperature_topic(contract.BODY_PROBE)),
                  "body probe read by the probe and over-temperature interlocks", read_only=True),
    ]


class PlcNode(Node):
    def __init__(self, cli_args: list[str] | None = None) -> None:
        super().__init__("plc", cli_args=cli_args)
        self.params = Parameters(self, _specs(), on_change=self._param_changed)
        self.publications = Publications(self)
        p = self.params
        ramps = Ramps(thrust_n_per_s=p["thrust_ramp_n_per_s"], speed_rpm_per_s=p["speed_ramp_rpm_per_s"],
                      estop_thrust_n_per_s=p["estop_thrust_ramp_n_per_s"])
        limits = RigLimits(body_temperature_max_c=p["body_temperature_max_c"])
        probe = ProbeWatch(required=p["probe_required"], timeout_s=p["probe_timeout_sec"])
        self.logic = PlcLogic(limits, ramps, interference_um=p["interference_um"], probe=probe)
        self.logic.set_setpoints(p["thrust_setpoint_n"], p["speed_setpoint_rpm"], p["clamp_setpoint_mpa"])
        self.sequence = 0
        self.lead = Lead(p["lead_ticks"])
        self._step_ns: int | None = None          # the simulator's step, learnt from /clock
        self._held_ns: int | None = None          # sim time: the next tick not published yet
        self._held_since: float | None = None     # monotonic wall time the hold began
        self._clock_ns: int | None = None         # the newest /clock
        self._first_tick_ns: int | None = None
        self._last_tick_ns: int | None = None
        self._probe_gate_waived = False           # a lagging probe waited for once: the age judges it
        self._hold_judged_ns: int | None = None   # with a lead: the clock a held tick's probe is judged at
        self.pub = self.publications.counted(self.create_publisher(PlcState, contract.in_node_namespace(contract.PLC_STATE), DATA_QOS))
        self.probe_sub = self.create_subscription(Temperature, p["temperature_topic"],
                                                  self._on_temperature, DATA_QOS)
        self._serve_commands()
        if self.get_parameter("use_sim_time").value:
            self.create_subscription(Clock, contract.CLOCK, self._on_clock, CLOCK_QOS)
            self.create_timer(HOLD_POLL_SEC, self._release,
                              clock=RosClock(clock_type=ClockType.STEADY_TIME))
        else:
            self.create_timer(p["state_period_sec"], self._on_timer)

    def _param_changed(self, name: str, value) -> None:
        if name in _SETTINGS:
            self._change_setting(name, value)
        elif name == "thrust_setpoint_n":
            self.logic.set_setpoints(thrust_n=value)
        elif name == "speed_setpoint_rpm":
            self.logic.set_setpoints(speed_rpm=value)
        elif name == "clamp_setpoint_mpa":
            self.logic.set_setpoints(clamp_mpa=value)
        elif name == "interference_um":
            try:
                self.logic.set_interference(value)
            except PlcInputError as exc:
                self.get_logger().error(str(exc))

    def _change_setting(self, name: str, value) -> None:
        """Ramps, the over-temperature limit and the probe watch: in effect from the next tick."""
        attribute, field = _SETTINGS[name]
        setattr(self.logic, attribute, replace(getattr(self.logic, attribute), **{field: value}))

    # --- services ---------------------------------------------------------------------------
    def _serve_commands(self) -> None:
        self.requests: RequestLog[tuple] = RequestLog(REQUESTS_REMEMBERED)
        self.replies = Replies(self)
        for name, command in (("start", self.logic.start), ("stop", self.logic.stop),
                              ("estop", self.logic.estop)):
            self.replies.serve(Trigger, f"~/{name}", self._trigger(name, command))
        self.replies.serve(Command, "~/start_once", self._start_once)
        self.replies.serve(RunProgram, "~/run_program", self._run_program)

    def _trigger(self, name: str, command):
        def handle(request, response):
            response.success, response.message = self._command(name, command)
            return response
        return handle

    def _command(self, name: str, command) -> tuple[bool, str]:
        self.logic.connect_probe(self.probe_sub.get_publisher_count())
        try:
            success, message = True, command() + self._clock_note()
        except PlcInputError as exc:
            success, message = False, str(exc)
        self.get_logger().info(f"{name}: {message}")
        return success, message

    def _start_once(self, request, response):
        response.success, response.message = self._once(
            "start_once", request.request_id, "",
            lambda: self._command(f"start_once request_id={request.request_id!r}", self.logic.start),
            lambda message: (False, message))
        return response

    def _once(self, service: str, request_id: str, fingerprint: str, execute, refused) -> tuple:
        """`execute()`'s reply, or for a repeat of `request_id` the first one's; `refused(message)`
        for an id that cannot be used."""
        try:
            outcome = self.requests.answer(service, request_id, fingerprint, execute)
        except PlcInputError as exc:
            self.get_logger().error(str(exc))
            return refused(str(exc))
        if outcome.repeated:
            self.get_logger().info(f"{service}: request_id={request_id!r} (a repeat: answered as before): "
                                   f"{outcome.reply}")
        return outcome.reply

    def _clock_note(self) -> str:
        """Where rig time stood when a command arrived: with a lead it acts at the first tick not
        yet published, within (lead_ticks + 1) steps of this clock."""
        if self._clock_ns is None:
            return ""
        return f" at /clock {self._clock_ns / 1e9:.3f} s; acts from tick {self._next_tick_s()}"

    def _next_tick_s(self) -> str:
        return "—" if self._held_ns is None else f"{self._held_ns / 1e9:.3f} s"

    def _run_program(self, request, response):
        fingerprint = hashlib.sha256(request.program_yaml.encode()).hexdigest()
        (response.accepted, response.message, response.step_count, response.duration_s) = self._once(
            "run_program", request.request_id, fingerprint,
            lambda: self._program(request.program_yaml, request.request_id),
            lambda message: (False, f"program refused: {message}", 0, 0.0))
        return response

    def _program(self, program_yaml: str, request_id: str) -> tuple[bool, str, int, float]:
        """(accepted, message, step count, duration in s) of running `program_yaml`."""
        self.logic.connect_probe(self.probe_sub.get_publisher_count())
        try:
            program = parse_program(program_yaml, self.logic.limits)
            message = self.logic.run_program(program)
        except PlcInputError as exc:
            self.get_logger().error(f"run_program request_id={request_id!r}: program refused: {exc}")
            return False, f"program refused: {exc}", 0, 0.0
        self.get_logger().info(f"run_program request_id={request_id!r}: {message}")
        return True, message, len(program.steps), program.duration_s

    def _on_temperature(self, msg: Temperature) -> None:
        self.logic.read_probe(stamp_to_ns(msg.header.stamp), msg.temperature)
        self._probe_gate_waived = False
        self._release()

    def _on_clock(self, msg: Clock) -> None:
        clock_ns = stamp_to_ns(msg.clock)
        if self._step_ns is None and self._clock_ns is not None and clock_ns > self._clock_ns:
            self._step_ns = clock_ns - self._clock_ns
        self._clock_ns = clock_ns if self._clock_ns is None else max(self._clock_ns, clock_ns)
        if self._held_ns is None and (self._last_tick_ns is None or clock_ns > self._last_tick_ns):
            self._held_ns = clock_ns          # lockstep, or the first tick of a lead; a /clock the
            #                                   simulator repeats, already answered, is not ticked again
        self._release()

    @property
    def _leading(self) -> bool:
        return self.lead.ticks > 0 and self._step_ns is not None

    def _release(self) -> None:
        """Publish the held ticks that may go out (`_may_tick`), in order."""
        while self._held_ns is not None and self._may_tick(self._held_ns):
            now_ns = self._held_ns
            judged_ns = self._judged_ns(now_ns)
            self._held_since = self._hold_judged_ns = None
            self._first_tick_ns = now_ns if self._first_tick_ns is None else self._first_tick_ns
            self._last_tick_ns = now_ns
            self._publish(self.logic.tick(now_ns, judged_ns))
            self._held_ns = now_ns + self._step_ns if self._leading else None

    def _judged_ns(self, now_ns: int) -> int:
        """The rig time the probe's age is judged at: the tick's, or with a lead the rig time the
        simulator is known to have reached (the newest /clock or the newest reading's stamp,
        whichever is later: the /clock can lag behind the readings), frozen while a tick is held
        for an overdue reading (a leading simulator runs on meanwhile)."""
        if not self._leading:
            return now_ns
        if self._hold_judged_ns is not None:
            return self._hold_judged_ns
        reading = self.logic.probe_reading
        reached_ns = self._clock_ns if reading is None else max(self._clock_ns, reading.stamp_ns)
        return min(now_ns, reached_ns)

    def _may_tick(self, now_ns: int) -> bool:
        """Within the lead (`Lead.horizon_ns`; a probe that lags it is waited for once, for
        probe_lag_wait_sec), and no overdue probe reading still being waited for."""
        if self._leading and now_ns > self.lead.horizon_ns(self._step_ns, self._clock_ns, self._probe_ns(),
                                                           self.logic.probe.timeout_ns):
            if now_ns > self.lead.horizon_ns(self._step_ns, self._clock_ns, None) or self._still_waiting():
                return False
            self._probe_gate_waived = True
        judged_ns = self._judged_ns(now_ns)
        if self.logic.probe_missing(judged_ns) is None or not self._still_waiting():
            return True
        self._hold_judged_ns = judged_ns if self._leading else None
        return False

    def _probe_ns(self) -> int | None:
        """The rig time the lead counts from on the probe's side: its newest reading (before the
        first, the first tick); None when the probe does not pace the PLC."""
        if not self.logic.probe.required or self._probe_gate_waived:
            return None
        reading = self.logic.probe_reading
        return reading.stamp_ns if reading is not None else self._first_tick_ns

    def _still_waiting(self) -> bool:
        if self._held_since is None:
            self._held_since = time.monotonic()
        return time.monotonic() - self._held_since < self.params["probe_lag_wait_sec"]

    def _on_timer(self) -> None:
        self._publish(self.logic.tick(self.get_clock().now().nanoseconds))

    def _publish(self, snap: PlcSnapshot) -> None:
        self.sequence += 1
        self.pub.publish(to_message(snap, self.sequence))


_SETTINGS = {  # parameter → (PlcLogic attribute, field of its frozen dataclass)
    "thrust_ramp_n_per_s": ("ramps", "thrust_n_per_s"),
    "speed_ramp_rpm_per_s": ("ramps", "speed_rpm_per_s"),
    "estop_thrust_ramp_n_per_s": ("ramps", "estop_thrust_n_per_s"),
    "body_temperature_max_c": ("limits", "body_temperature_max_c"),
    "probe_required": ("probe", "required"),
    "probe_timeout_sec": ("probe", "timeout_s"),
}


def to_message(snap: PlcSnapshot, sequence: int) -> PlcState:
    msg = PlcState()
    ns_to_stamp(snap.stamp_ns, msg.header.stamp)
    msg.header.frame_id = "rig"
    msg.sequence = sequence
    msg.mode = int(snap.mode)
    for field in ("estop_latched", "thrust_pressure_mpa", "clamp_pressure_mpa", "thrust_setpoint_n",
                  "thrust_n", "speed_setpoint_rpm", "speed_rpm", "interference_um", "program_name",
                  "program_step", "program_step_count", "programs_completed", "status"):
        setattr(msg, field, getattr(snap, field))
    return msg


NODE_CLASS = PlcNode  # a group's member (`nodes.group`): made with its own cli_args

def main(args: list[str] | None = None, executor_factory=events_executor) -> int:
    # The EventsExecutor, as the other nodes: its replies to fresh clients are as sure as the
    # wait-set executor's (both lost some to Fast DDS, `nodes.replies`; now resent, and 500 of 500
    # fresh clients answered under each, scripts/service_stress.py), at 0.22 ms of CPU per tick
    # against 0.51 ms (benchmarks/results/plc_executor.json).
    return run_node(PlcNode, args, executor_factory=executor_factory)


if __name__ == "__main__":
    raise SystemExit(main())

"""The experiment's conductor node: waits on the graph's own signals, never on sleeps.

Its service calls (`experiment.service_calls.call_service`) are sent again while no reply came:
the PLC's run_program with a request id (the PLC runs a programme once per id), the e-stop and
the simulator's stop as they are (safe to repeat), and the simulator's start as it is (executed by
state: a repeat while it steps only re-anchors its pacing, before the conductor goes on).
"""

from __future__ import annotations

import time
from typing import Callable

import rclpy
from rclpy.signals import SignalHandlerOptions
from diagnostic_msgs.msg import DiagnosticArray
from rosgraph_msgs.msg import Clock
from rclpy.node import Node
from std_srvs.srv import Trigger
from tbm_rig_msgs.msg import PlcState
from tbm_rig_msgs.srv import RunProgram

from tbm_rig_ros import contract
from tbm_rig_ros.experiment.errors import ConductorError
from tbm_rig_ros.experiment.service_calls import call_service, spin_until
from tbm_rig_ros.nodes.qos import CLOCK_QOS, DATA_QOS, STATUS_QOS
from tbm_rig_ros.nodes.runtime import stamp_to_ns
from tbm_rig_ros.plc import Mode, Program
from tbm_rig_ros.plc.logic import PROBE_NOT_CONNECTED
from tbm_rig_ros.plc.requests import new_request_id

__all__ = ["Conductor", "ConductorError", "call_service", "spin_until"]


class Conductor:
    """Context manager owning an rclpy context and one node in this process, in ROS domain
    `domain_id` (None: ROS_DOMAIN_ID of the environment, as rcl reads it)."""

    def __init__(self, alive: Callable[[], None] = lambda: None, domain_id: int | None = None) -> None:
        self.alive = alive
        self.context = rclpy.Context()
        # No rclpy signal handlers: Ctrl-C stays a plain KeyboardInterrupt in this process, so
        # the launcher's context manager stops the graph (and the recorder closes the bag).
        rclpy.init(context=self.context, domain_id=domain_id,
                   signal_handler_options=SignalHandlerOptions.NO)
        self.node = Node("tbm_rig_conductor", context=self.context)
        self.executor = rclpy.executors.SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.plc: PlcState | None = None
        self.recorder_reports: list[dict[str, dict[str, str]]] = []  # topic → {received, ..., matched_publishers}
        n = self.node
        n.create_subscription(PlcState, contract.PLC_STATE, self._on_plc, DATA_QOS)
        self.rig_ns: int | None = None  # the simulator's latest /clock (sim-time graphs)
        n.create_subscription(Clock, contract.CLOCK, self._on_clock, CLOCK_QOS)
        n.create_subscription(DiagnosticArray, contract.DIAGNOSTICS, self._on_diag, STATUS_QOS)
        self.run_client = n.create_client(RunProgram, "/plc/run_program")
        self.start_client = n.create_client(Trigger, "/bearing_sim/start")
        self.stop_client = n.create_client(Trigger, "/bearing_sim/stop")
        self.estop_client = n.create_client(Trigger, "/plc/estop")

    def __enter__(self) -> "Conductor":
        return self

    def __exit__(self, *exc) -> None:
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown(context=self.context)

    # --- callbacks --------------------------------------------------------------------------
    def _on_plc(self, msg: PlcState) -> None:
        self.plc = msg

    def _on_clock(self, msg: Clock) -> None:
        self.rig_ns = stamp_to_ns(msg.clock)

    def _on_diag(self, msg: DiagnosticArray) -> None:
        report = {s.name.removeprefix("recorder: "): {kv.key: kv.value for kv in s.values}
                  for s in msg.status if s.name.startswith("recorder: ")}
        if report:
            self.recorder_reports.append(report)

    # --- waiting ----------------------------------------------------------------------------
    def wait_for(self, condition: Callable[[], bool], timeout_s: float, what: str) -> None:
        spin_until(self.executor, condition, timeout_s, what, self.alive)

    def call(self, client, request, timeout_s: float = 30.0):
        def rebind(old, new) -> None:  # the client attribute keeps naming the live client
            for name in ("run_client", "start_client", "stop_client", "estop_client"):
                if getattr(self, name) is old:
                    setattr(self, name, new)
        return call_service(self.executor, self.node, client, request, timeout_s, self.alive,
                            on_new_client=rebind)

    def wait_until_wired(self, recorded: list[str], timeout_s: float) -> None:
        """Services up, and in two consecutive recorder reports every recorded topic has a
        matched publisher (the second report gives the publisher's side time to match too)."""
        def matched(report: dict[str, dict[str, str]]) -> bool:
            return all(int(report.get(t, {}).get("matched_publishers", 0)) >= 1 for t in recorded)

        def wired() -> bool:
            last_two = self.recorder_reports[-2:]
            return len(last_two) == 2 and all(map(matched, last_two)) and all(
                c.service_is_ready() for c in (self.run_client, self.start_client, self.stop_client))
        self.wait_for(wired, timeout_s, f"the recorder to match a publisher on each of {recorded}")

    # --- the experiment ---------------------------------------------------------------------
    def run_program(self, program: Program, timeout_s: float = 30.0) -> str:
        """Send the program (under one request id while no reply comes: it runs once); while the
        PLC's start permissive refuses it (its body probe not yet connected: discovery still under
        way) send it again as a new request, up to `timeout_s`."""
        import yaml
        text = yaml.safe_dump(program.as_dict())
        deadline = time.monotonic() + timeout_s
        while True:
            request = RunProgram.Request(program_yaml=text, request_id=new_request_id(self.node.get_name()))
            reply = self.call(self.run_client, request)
            if reply.accepted:
                return reply.message
            if PROBE_NOT_CONNECTED not in reply.message or time.monotonic() > deadline:
                raise ConductorError(reply.message)
            pause_until = time.monotonic() + 0.1
            self.wait_for(lambda until=pause_until: time.monotonic() >= until, 1.0, "the pause before sending again")

    def start_simulator(self) -> None:
        reply = self.call(self.start_client, Trigger.Request())
        if not reply.success:
            raise ConductorError(f"bearing_sim refused to start: {reply.message}")

    def estop(self) -> str:
        """Press the PLC's e-stop (thrust ramps to zero at the e-stop rate, the latch holds)."""
        return self.call(self.estop_client, Trigger.Request()).message

    def stop_simulator(self) -> str:
        return self.call(self.stop_client, Trigger.Request()).message

    def follow_program(self, program: Program, timeout_s: float,
                       progress: Callable[[float, PlcState], None]) -> None:
        """Wait until the PLC reports the program completed and idle; `progress(rig_s, state)`
        for each new state seen. A PLC in FAULT or ESTOP ends the program: ConductorError with
        the PLC's status (the graph is then shut down and the bag closed, FAULT included)."""
        seen: list[PlcState | None] = [None]

        def done() -> bool:
            plc = self.plc
            if plc is None:
                return False
            if plc is not seen[0]:
                seen[0] = plc
                progress(stamp_to_ns(plc.header.stamp) * 1e-9, plc)
            return plc.mode in (Mode.FAULT, Mode.ESTOP) or (
                plc.programs_completed >= 1 and plc.mode == Mode.IDLE)
        self.wait_for(done, timeout_s, f"program '{program.name}' to complete")
        if self.plc.mode in (Mode.FAULT, Mode.ESTOP):
            self._abandon(program, self.plc)
        self._wait_for_the_simulator(stamp_to_ns(self.plc.header.stamp), timeout_s)

    def _wait_for_the_simulator(self, completed_ns: int, timeout_s: float) -> None:
        """A PLC with a lead reports the programme's end up to its lead ahead of rig time: on sim
        time, wait until the simulator's /clock has reached that end before anyone stops it, or
        the run's tail depends on how fast the conductor is (a two-host run stopped 13 steps
        short of it). On the wall clock (no /clock) there is nothing to wait for."""
        if self.rig_ns is None:
            return
        self.wait_for(lambda: self.rig_ns is not None and self.rig_ns >= completed_ns, timeout_s,
                      f"the simulator to reach rig time {completed_ns / 1e9:g} s, the programme's end")

    def _abandon(self, program: Program, cause: PlcState) -> None:
        """Let the PLC ramp the cutter down (so that the bag records it), then fail naming why."""
        self.wait_for(lambda: self.plc.thrust_n == 0.0 and self.plc.speed_rpm == 0.0, 60.0,
                      "the PLC to ramp thrust and speed to 0")
        rig_s = stamp_to_ns(cause.header.stamp) * 1e-9
        raise ConductorError(f"program '{program.name}' abandoned at rig time {rig_s:.2f} s: "
                             f"PLC {Mode(cause.mode).name}: {cause.status}")

    def wait_until_drained(self, timeout_s: float, quiet_reports: int = 2) -> None:
        """`quiet_reports` consecutive recorder reports with the same counts after the simulator
        stopped. On one host 2 do (shared memory delivers at once); across hosts a lost UDP
        datagram of a reliable topic is resent only after the writer's next heartbeat (Fast DDS:
        3 s), so the recorder's counts can stand still that long before the tail arrives."""
        seen = len(self.recorder_reports)

        def drained() -> bool:
            fresh = self.recorder_reports[seen:]
            return len(fresh) >= quiet_reports and all(r == fresh[-1] for r in fresh[-quiet_reports:])
        self.wait_for(drained, timeout_s, "the recorder to drain")

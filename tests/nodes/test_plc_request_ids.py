"""The PLC executes ~/start_once and ~/run_program once per request id: a repeat (a client's retry
after a lost reply) gets the first reply, and neither a programme nor a start runs twice."""

from __future__ import annotations

from std_srvs.srv import Trigger
from tbm_rig_msgs.msg import PlcState
from tbm_rig_msgs.srv import Command, RunProgram
from waiting import ChildProcess, wait_until

PROGRAM = "name: turn\nsteps:\n  - {name: turn, thrust_n: 0, speed_rpm: 20, duration_s: 60}\n"
PLC_ARGS = ("-m", "tbm_rig_ros.nodes.plc", "--ros-args", "-p", "use_sim_time:=false", "-p", "probe_required:=false")


def call(node, spin, srv_type, name: str, request):
    client = node.create_client(srv_type, name)
    wait_until(client.service_is_ready, 20, f"service {name}", spin)
    future = client.call_async(request)
    wait_until(future.done, 20, f"reply of {name}", spin)
    return future.result()


def test_a_repeated_run_program_is_answered_as_before_and_runs_the_programme_once(ros_env, ros_probe):
    node, spin = ros_probe
    with ChildProcess.python(*PLC_ARGS, env=ros_env) as plc:
        first = call(node, spin, RunProgram, "/plc/run_program", RunProgram.Request(program_yaml=PROGRAM, request_id="c-1"))
        again = call(node, spin, RunProgram, "/plc/run_program", RunProgram.Request(program_yaml=PROGRAM, request_id="c-1"))
        other = call(node, spin, RunProgram, "/plc/run_program", RunProgram.Request(program_yaml=PROGRAM, request_id="c-2"))
        plc.wait_for_line(r"run_program: request_id='c-1' \(a repeat: answered as before\)", timeout_s=10)
        reused = call(node, spin, RunProgram, "/plc/run_program",
                      RunProgram.Request(program_yaml=PROGRAM.replace("60", "30"), request_id="c-1"))
    assert first.accepted and (again.accepted, again.message, again.step_count, again.duration_s) == (
        True, first.message, 1, 60.0)
    assert not other.accepted and "program 'turn' is still running" in other.message   # a new request
    assert not reused.accepted
    assert "request_id='c-1' refused: already used for another request" in reused.message


def test_a_repeated_start_once_does_not_reset_an_e_stop_pressed_meanwhile(ros_env, ros_probe):
    node, spin = ros_probe
    states: list[PlcState] = []
    node.create_subscription(PlcState, "/rig/plc/state", states.append, 10)
    with ChildProcess.python(*PLC_ARGS, env=ros_env):
        first = call(node, spin, Command, "/plc/start_once", Command.Request(request_id="fleet-1"))
        call(node, spin, Trigger, "/plc/estop", Trigger.Request())
        again = call(node, spin, Command, "/plc/start_once", Command.Request(request_id="fleet-1"))
        count = len(states)
        wait_until(lambda: len(states) >= count + 5, 20, "more PLC states", spin)
        assert (again.success, again.message) == (first.success, first.message) == (True, "started")
        assert states[-1].mode == PlcState.MODE_ESTOP and states[-1].estop_latched
        fresh = call(node, spin, Command, "/plc/start_once", Command.Request(request_id="fleet-2"))
        assert fresh.success
        wait_until(lambda: states[-1].mode == PlcState.MODE_RUNNING, 20, "the PLC running again", spin)

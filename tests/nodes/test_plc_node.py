"""The PLC node started by hand, rosrun-style, with bad and good command-line parameters."""

from __future__ import annotations

import pytest

rclpy = pytest.importorskip("rclpy")

from std_srvs.srv import Trigger  # noqa: E402
from tbm_rig_msgs.msg import PlcState  # noqa: E402
from waiting import ChildProcess, wait_until  # noqa: E402


def test_out_of_range_thrust_is_refused_and_the_node_keeps_running(ros_env, ros_probe):
    node, spin = ros_probe
    states: list[PlcState] = []
    node.create_subscription(PlcState, "/rig/plc/state", states.append, 10)
    with ChildProcess.python("-m", "tbm_rig_ros.nodes.plc", "--ros-args",
                             "-p", "thrust_setpoint_n:=99999", "-p", "speed_setpoint_rpm:=20.0",
                             "-p", "use_sim_time:=false", env=ros_env) as plc:
        line = plc.wait_for_line("refused", timeout_s=20)
        assert "thrust_setpoint_n=99999 N refused: allowed 0 (unloaded) or 2000–8000 N" in line
        start = node.create_client(Trigger, "/plc/start")
        wait_until(start.service_is_ready, 20, "service /plc/start", spin)
        future = start.call_async(Trigger.Request())
        wait_until(future.done, 20, "reply of /plc/start", spin)
        # running on the manual set-points: the accepted speed is the target, the refused thrust is not
        wait_until(lambda: bool(states) and states[-1].mode == PlcState.MODE_RUNNING, 20,
                   "the PLC running", spin)
        assert plc.proc.poll() is None
        assert states[-1].speed_setpoint_rpm == 20.0
        assert states[-1].thrust_setpoint_n == 0.0
    assert plc.proc.returncode == 0


def test_remapped_node_name_namespace_and_params_file(ros_env, ros_probe, tmp_path):
    node, spin = ros_probe
    params = tmp_path / "plc.yaml"
    params.write_text("/**:\n  ros__parameters:\n    interference_um: 25.0\n    use_sim_time: false\n")
    states: list[PlcState] = []
    node.create_subscription(PlcState, "/rig/plc/state", states.append, 10)
    with ChildProcess.python("-m", "tbm_rig_ros.nodes.plc", "--ros-args", "--params-file", str(params),
                             "-r", "__node:=plc_b", "-r", "__ns:=/bench", env=ros_env):
        wait_until(lambda: ("plc_b", "/bench") in node.get_node_names_and_namespaces(), 20,
                   "node /bench/plc_b in the graph", spin)
        wait_until(lambda: bool(states), 20, "a PLC state", spin)
        assert states[-1].interference_um == 25.0


def test_run_program_refuses_an_invalid_program_before_anything_moves(ros_env, ros_probe):
    from tbm_rig_msgs.srv import RunProgram
    node, spin = ros_probe
    states: list[PlcState] = []
    node.create_subscription(PlcState, "/rig/plc/state", states.append, 10)
    bad = ("name: bad\nsteps:\n  - {name: load, thrust_n: 5000, speed_rpm: 20, duration_s: 60}\n"
           "  - {name: set-up-35um, thrust_n: 0, speed_rpm: 20, interference_um: 35, duration_s: 10}\n")
    with ChildProcess.python("-m", "tbm_rig_ros.nodes.plc", "--ros-args", "-p", "use_sim_time:=false",
                             env=ros_env) as plc:
        client = node.create_client(RunProgram, "/plc/run_program")
        wait_until(client.service_is_ready, 20, "service /plc/run_program", spin)
        future = client.call_async(RunProgram.Request(program_yaml=bad))
        wait_until(future.done, 20, "reply of /plc/run_program", spin)
        reply = future.result()
        assert not reply.accepted
        assert "step 1 (set-up-35um): interference_um set-up needs the cutter stopped and unloaded" in reply.message
        count = len(states)
        wait_until(lambda: len(states) >= count + 5, 20, "more PLC states", spin)
        assert all(s.mode == PlcState.MODE_IDLE and s.thrust_n == 0.0 and s.speed_rpm == 0.0
                   and s.program_name == "" for s in states)
        assert plc.proc.poll() is None

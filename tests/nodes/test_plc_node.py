"""The PLC node started by hand, rosrun-style, with bad and good command-line parameters."""

from __future__ import annotations

from std_srvs.srv import Trigger  # noqa: E402
from tbm_rig_msgs.msg import PlcState  # noqa: E402
from waiting import ChildProcess, wait_until  # noqa: E402


def test_out_of_range_thrust_is_refused_and_the_node_keeps_running(ros_env, ros_probe):
    node, spin = ros_probe
    states: list[PlcState] = []
    node.create_subscription(PlcState, "/rig/plc/state", states.append, 10)
    with ChildProcess.python("-m", "tbm_rig_ros.nodes.plc", "--ros-args",
                             "-p", "thrust_setpoint_n:=99999", "-p", "speed_setpoint_rpm:=20.0",
                             "-p", "use_sim_time:=false", "-p", "probe_required:=false", env=ros_env) as plc:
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
    # the rig's topics are relative names: in namespace /bench the state is /bench/rig/plc/state
    node.create_subscription(PlcState, "/bench/rig/plc/state", states.append, 10)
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


def start_plc(node, spin):
    start = node.create_client(Trigger, "/plc/start")
    wait_until(start.service_is_ready, 20, "service /plc/start", spin)
    future = start.call_async(Trigger.Request())
    wait_until(future.done, 20, "reply of /plc/start", spin)
    return future.result()


def test_the_start_permissive_refuses_a_start_while_no_probe_publisher_exists(ros_env, ros_probe):
    """No publisher on the probe topic at all: start is refused (success false, the cause named)
    and the PLC stays IDLE, rather than starting and faulting on a probe still being discovered."""
    node, spin = ros_probe
    states: list[PlcState] = []
    node.create_subscription(PlcState, "/rig/plc/state", states.append, 10)
    with ChildProcess.python("-m", "tbm_rig_ros.nodes.plc", "--ros-args", "-p", "use_sim_time:=false",
                             env=ros_env) as plc:
        reply = start_plc(node, spin)
        assert not reply.success
        assert reply.message.startswith("start refused: body probe not connected: 0 publishers")
        count = len(states)
        wait_until(lambda: len(states) >= count + 5, 20, "more PLC states", spin)
        assert all(s.mode == PlcState.MODE_IDLE for s in states)
        assert plc.proc.poll() is None


def test_running_without_a_probe_faults_and_a_nan_reading_faults_naming_the_cause(ros_env, ros_probe):
    """On the wall clock: a start with no probe ever heard of faults at once (the PLC has been up
    longer than probe_timeout_sec); with the probe reading, a NaN faults."""
    from sensor_msgs.msg import Temperature

    from tbm_rig_ros.nodes.qos import DATA_QOS
    node, spin = ros_probe
    states: list[PlcState] = []
    node.create_subscription(PlcState, "/rig/plc/state", states.append, 10)
    probe = node.create_publisher(Temperature, "/rig/sensors/thermo_body/temperature", DATA_QOS)
    with ChildProcess.python("-m", "tbm_rig_ros.nodes.plc", "--ros-args", "-p", "use_sim_time:=false",
                             "-p", "speed_setpoint_rpm:=20.0", "-p", "probe_timeout_sec:=0.5",
                             env=ros_env) as plc:
        wait_until(lambda: probe.get_subscription_count() >= 1 and bool(states), 20,
                   "the PLC subscribed and publishing", spin)
        wait_until(lambda: states[-1].header.stamp.sec * 1e9 + states[-1].header.stamp.nanosec
                   > stamp_ns(states[0]) + 0.6e9, 20, "0.6 s of PLC states", spin)
        start_plc(node, spin)
        wait_until(lambda: states[-1].mode == PlcState.MODE_FAULT, 20, "the FAULT", spin)
        assert states[-1].status.startswith("FAULT: no body probe reading yet, ")
        assert states[-1].status.endswith(" s after the PLC's first tick (allowed 0.5 s)")
        assert not any(s.mode == PlcState.MODE_RUNNING and s.speed_rpm > 0.0 for s in states)

        def publish(value_c: float) -> None:
            msg = Temperature(temperature=value_c)
            msg.header.stamp = node.get_clock().now().to_msg()
            probe.publish(msg)
        publish(25.0)
        start_plc(node, spin)
        wait_until(lambda: states[-1].mode == PlcState.MODE_RUNNING and states[-1].speed_rpm > 0.0, 20,
                   "the PLC running with a probe", spin)
        publish(float("nan"))
        wait_until(lambda: states[-1].mode == PlcState.MODE_FAULT, 20, "the FAULT on NaN", spin)
        assert states[-1].status == "FAULT: body probe reading nan °C is not a number"
        assert plc.proc.poll() is None


def stamp_ns(state) -> int:
    return state.header.stamp.sec * 1_000_000_000 + state.header.stamp.nanosec


def test_in_sim_time_a_tick_with_an_overdue_reading_waits_for_the_probe_then_faults(ros_env, ros_probe):
    """A lagging probe is waited for (rig time stands still, the tick is answered when the reading
    comes); a silent one faults when probe_lag_wait_sec of wall time has run out."""
    import time

    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import Temperature

    from tbm_rig_ros.nodes.qos import CLOCK_QOS, DATA_QOS
    node, spin = ros_probe
    states: list[PlcState] = []
    node.create_subscription(PlcState, "/rig/plc/state", states.append, DATA_QOS)
    clock = node.create_publisher(Clock, "/clock", CLOCK_QOS)
    probe = node.create_publisher(Temperature, "/rig/sensors/thermo_body/temperature", DATA_QOS)

    def at(t_s: float) -> PlcState | None:
        return next((s for s in states if stamp_ns(s) == round(t_s * 1e9)), None)

    def tick(t_s: float) -> float:
        msg = Clock()
        msg.clock.sec, msg.clock.nanosec = divmod(round(t_s * 1e9), 1_000_000_000)
        clock.publish(msg)
        return time.monotonic()

    def read(t_s: float, value_c: float = 25.0) -> None:
        msg = Temperature(temperature=value_c)
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(round(t_s * 1e9), 1_000_000_000)
        probe.publish(msg)

    with ChildProcess.python("-m", "tbm_rig_ros.nodes.plc", "--ros-args", "-p", "use_sim_time:=true",
                             "-p", "speed_setpoint_rpm:=20.0", "-p", "probe_lag_wait_sec:=1.5",
                             env=ros_env) as plc:
        wait_until(lambda: clock.get_subscription_count() >= 1 and probe.get_subscription_count() >= 1
                   and node.count_publishers("/rig/plc/state") >= 1, 20, "the PLC wired", spin)
        start_plc(node, spin)
        read(0.0)
        tick(0.0)
        wait_until(lambda: at(0.0) is not None, 20, "the state at 0 s", spin)
        assert at(0.0).mode == PlcState.MODE_RUNNING
        tick(3.5)                                                 # reading 3.5 s old: held
        # the PLC says where it stands in a command's reply: /clock 3.5 s seen, tick 3.5 s not yet
        # published (a start while RUNNING on manual set-points changes nothing)
        wait_until(lambda: start_plc(node, spin).message.endswith("at /clock 3.500 s; acts from tick 3.500 s"),
                   5, "the PLC holding its tick at 3.5 s", spin)
        assert at(3.5) is None
        read(3.4)                                                 # the lagging probe catches up
        wait_until(lambda: at(3.5) is not None, 1.0, "the held state at 3.5 s", spin)
        assert at(3.5).mode == PlcState.MODE_RUNNING
        held_at = tick(7.0)                                       # 3.6 s since 3.4 s, and nothing comes
        wait_until(lambda: at(7.0) is not None, 20, "the state at 7 s", spin)
        assert time.monotonic() - held_at >= 1.5
        assert at(7.0).mode == PlcState.MODE_FAULT
        assert at(7.0).status == "FAULT: no body probe reading for 3.60 s (allowed 3 s)"
        assert plc.proc.poll() is None


def test_probe_settings_changed_at_run_time_take_effect(ros_env, ros_probe):
    """`ros2 param set /plc probe_required false` (and a refused timeout) on a running PLC."""
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient
    node, spin = ros_probe
    states: list[PlcState] = []
    node.create_subscription(PlcState, "/rig/plc/state", states.append, 10)
    with ChildProcess.python("-m", "tbm_rig_ros.nodes.plc", "--ros-args", "-p", "use_sim_time:=false",
                             "-p", "speed_setpoint_rpm:=20.0", "-p", "probe_timeout_sec:=0.5",
                             env=ros_env) as plc:
        params = AsyncParameterClient(node, "/plc")
        wait_until(lambda: params.services_are_ready(), 20, "the PLC's parameter services", spin)
        future = params.set_parameters([Parameter("probe_timeout_sec", value=0.01),
                                        Parameter("probe_required", value=False)])
        wait_until(future.done, 20, "the reply to set_parameters", spin)
        refused, accepted = future.result().results
        assert not refused.successful     # by rclpy's range check in the descriptor, naming it
        assert refused.reason == "Parameter probe_timeout_sec out of range Min: 0.1, Max: 3600.0, value: 0.01"
        assert accepted.successful
        wait_until(lambda: bool(states) and stamp_ns(states[-1]) > stamp_ns(states[0]) + 0.6e9, 20,
                   "0.6 s of PLC states", spin)
        start_plc(node, spin)
        wait_until(lambda: states[-1].mode == PlcState.MODE_RUNNING and states[-1].speed_rpm > 0.0, 20,
                   "the PLC running without a probe", spin)
        assert all(s.mode != PlcState.MODE_FAULT for s in states)
        assert plc.proc.poll() is None


def test_with_a_lead_the_plc_ticks_ahead_on_the_learnt_grid_paced_by_the_clock_and_the_probe(ros_env, ros_probe):
    """lead_ticks 40: after /clock 0 and 0.1 s (the step learnt) the PLC ticks on the 0.1 s grid up to
    the probe timeout less one step past the newest reading (0 s → 2.9 s; the lead, 4 s, is longer).
    A reading stamped 3.5 s, ahead of the newest /clock by more than the 3 s probe timeout (the
    clock lags behind the readings), is no fault: rig time has reached it. It moves the horizon to
    min(0.1 + 4.0, 3.5 + 2.9) = 4.1 s."""
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import Temperature

    from tbm_rig_ros.nodes.qos import CLOCK_QOS, DATA_QOS
    node, spin = ros_probe
    states: list[PlcState] = []
    node.create_subscription(PlcState, "/rig/plc/state", states.append, DATA_QOS)
    clock = node.create_publisher(Clock, "/clock", CLOCK_QOS)
    probe = node.create_publisher(Temperature, "/rig/sensors/thermo_body/temperature", DATA_QOS)

    def publish_at(publisher, msg, stamp, t_s: float) -> None:
        stamp.sec, stamp.nanosec = divmod(round(t_s * 1e9), 1_000_000_000)
        publisher.publish(msg)

    def tick(t_s: float) -> None:
        msg = Clock()
        publish_at(clock, msg, msg.clock, t_s)

    def read(t_s: float) -> None:
        msg = Temperature(temperature=25.0)
        publish_at(probe, msg, msg.header.stamp, t_s)

    with ChildProcess.python("-m", "tbm_rig_ros.nodes.plc", "--ros-args", "-p", "use_sim_time:=true",
                             "-p", "speed_setpoint_rpm:=20.0", "-p", "lead_ticks:=40", env=ros_env) as plc:
        wait_until(lambda: clock.get_subscription_count() >= 1 and probe.get_subscription_count() >= 1
                   and node.count_publishers("/rig/plc/state") >= 1, 20, "the PLC wired", spin)
        assert start_plc(node, spin).success
        read(0.0)
        tick(0.0)
        tick(0.1)
        wait_until(lambda: bool(states) and stamp_ns(states[-1]) == 2_900_000_000, 20, "ticks to 2.9 s", spin)
        read(3.5)
        wait_until(lambda: stamp_ns(states[-1]) == 4_100_000_000, 20, "the tick at 4.1 s", spin)
        assert [stamp_ns(s) for s in states] == [k * 100_000_000 for k in range(42)]
        assert all(s.mode == PlcState.MODE_RUNNING for s in states), {s.status for s in states}
        assert plc.proc.poll() is None

"""node_command: the exact argv (the value grammar itself: test_rcl_syntax.py)."""
from __future__ import annotations

import pytest
from rcl_params import rcl_reads

from tbm_rig_ros.launch import NodeSpec, node_command


def test_module_node_command_is_exact() -> None:
    spec = NodeSpec(
        name="plc",
        module="tbm_rig_ros.nodes.plc",
        parameters={"thrust_setpoint_n": 5000.0, "use_sim_time": False},
        params_file="/cfg/plc.yaml",
        remappings={"/rig/plc/state": "/rig/plc/state_raw"},
        namespace="rig",
    )
    graph_params = {"use_sim_time": True, "log_every_n": 10}

    assert node_command(spec, graph_params, python="/usr/bin/python3") == [
        "/usr/bin/python3", "-m", "tbm_rig_ros.nodes.plc",
        "--ros-args",
        "-r", "__node:=plc",
        "-r", "__ns:=/rig",
        "-r", "/rig/plc/state:=/rig/plc/state_raw",
        "-p", "log_every_n:=10",
        "--params-file", "/cfg/plc.yaml",
        "-p", "thrust_setpoint_n:=5000.0",
        "-p", "use_sim_time:=false",
    ]


def test_executable_node_command_is_exact() -> None:
    spec = NodeSpec(name="thermo", executable=["tbm-rig-thermo", "--verbose"])

    assert node_command(spec, {}) == [
        "tbm-rig-thermo", "--verbose", "--ros-args", "-r", "__node:=thermo",
    ]


def test_graph_parameters_yield_to_the_nodes_own_and_values_are_typed_for_rcl() -> None:
    spec = NodeSpec(name="n", module="m", parameters={"serial": "0417", "gains": [1, 2.5]})

    assert node_command(spec, {"serial": "x", "loop": True}, python="py")[-6:] == [
        "-p", "loop:=true", "-p", 'serial:="0417"', "-p", "gains:=[1.0, 2.5]"]


@pytest.mark.ros   # rcl_reads starts a node (discovery off)
def test_rcl_reads_a_node_command_back() -> None:
    """The real parser, in a child process (the launcher itself never imports rclpy)."""
    spec = NodeSpec(name="probe", executable=["probe"],
                    parameters={"serial": "0417", "rate": 5.0, "topics": ["/a", "b c"]})
    argv = node_command(spec, {"use_sim_time": True})

    assert rcl_reads(["serial", "rate", "topics", "use_sim_time"], argv[1:]) == {
        "serial": ["STRING", "0417"], "rate": ["DOUBLE", 5.0],
        "topics": ["STRING_ARRAY", ["/a", "b c"]], "use_sim_time": ["BOOL", True]}

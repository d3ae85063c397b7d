"""node_command / format_parameter_value: the exact argv, and values rcl types correctly."""
from __future__ import annotations

import json
import math
import os
import subprocess
import sys

import pytest

from tbm_rig_ros.launch import NodeSpec, format_parameter_value, node_command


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


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (True, "true"),
        (False, "false"),
        (5000, "5000"),
        (-3, "-3"),
        (5000.0, "5000.0"),
        (-0.5, "-0.5"),
        (1e20, "1.0e+20"),
        (2.5e-7, "2.5e-07"),
        (math.inf, ".inf"),
        (-math.inf, "-.inf"),
        (math.nan, ".nan"),
        ("abc", "abc"),
        ("/rig/plc/state", "/rig/plc/state"),
        ("", '""'),
        ("5", '"5"'),
        ("1.5", '"1.5"'),
        ("yes", '"yes"'),
        ("True", '"True"'),
        ("a b", '"a b"'),
        ("x:=y", '"x:=y"'),
        ('say "hi"', '"say \\"hi\\""'),
        ([1.0, 2.0], "[1.0, 2.0]"),
        ([1, 2.5], "[1.0, 2.5]"),
        ([1, 2], "[1, 2]"),
        ([True, False], "[true, false]"),
        (["a", "b c"], '[a, "b c"]'),
    ],
)
def test_parameter_value_format(value: object, text: str) -> None:
    assert format_parameter_value(value) == text


@pytest.mark.parametrize("value", [[], [1, "a"], [True, 1], None, {"a": 1}, [[1]]])
def test_parameter_value_without_ros_type_is_refused(value: object) -> None:
    with pytest.raises((TypeError, ValueError)):
        format_parameter_value(value)


ROUND_TRIP = [  # (value, type rcl must give it, value read back)
    (True, "bool", True),
    (5000, "int", 5000),
    (5000.0, "float", 5000.0),
    (1e20, "float", 1e20),
    ("5", "str", "5"),
    ("yes", "str", "yes"),
    ("a b", "str", "a b"),
    ([1, 2.5], "float", [1.0, 2.5]),
    (["a", "1"], "str", ["a", "1"]),
]
PROBE = """
import json, sys, rclpy
from rclpy.node import Node
rclpy.init(args=sys.argv)
node = Node("probe", automatically_declare_parameters_from_overrides=True)
def plain(value):
    if isinstance(value, (bool, int, float, str)):
        return [type(value).__name__, value]
    return [sorted({type(v).__name__ for v in value}), list(value)]
params = node.get_parameters_by_prefix("rt")
print(json.dumps({name: plain(p.value) for name, p in params.items()}))
node.destroy_node()
rclpy.shutdown()
"""


def test_rcl_reads_parameters_back_with_their_type() -> None:
    """The real parser, in a child process (the launcher itself never imports rclpy)."""
    params = {f"rt.p{i}": value for i, (value, _, _) in enumerate(ROUND_TRIP)}
    argv = node_command(NodeSpec(name="probe", executable=["probe"], parameters=params), {})
    env = {**os.environ, "ROS_AUTOMATIC_DISCOVERY_RANGE": "OFF"}
    done = subprocess.run([sys.executable, "-c", PROBE, *argv[1:]], capture_output=True,
                          text=True, timeout=30, env=env, check=True)
    seen = json.loads(done.stdout.strip().splitlines()[-1])

    expected = {}
    for i, (value, kind, read_back) in enumerate(ROUND_TRIP):
        expected[f"p{i}"] = [[kind], read_back] if isinstance(value, list) else [kind, read_back]
    assert seen == expected

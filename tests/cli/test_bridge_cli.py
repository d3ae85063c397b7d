"""`tbm-rig bridge`: its options become the bridge node's parameters; bad ones are refused before
any ROS starts; the verb runs the node in its process and stops on Ctrl-C."""

from __future__ import annotations

import re
import signal

import pytest

from tbm_rig_ros.cli import _parser, main
from tbm_rig_ros.cli.bridge import ros_arguments
from waiting import ChildProcess


def test_options_become_the_nodes_parameters():
    args = _parser().parse_args(["bridge", "--port", "0", "--host", "0.0.0.0", "/rig/plc/state",
                                 "/rig/sensors/{name}/accel"])
    assert ros_arguments(args) == ["--ros-args", "-p", "port:=0", "-p", 'host:="0.0.0.0"',
                                   "-p", 'topics:=[/rig/plc/state, "/rig/sensors/{name}/accel"]']


def test_the_defaults_are_localhost_8765_and_the_rig_topics():
    assert ros_arguments(_parser().parse_args(["bridge"])) == [
        "--ros-args", "-p", "port:=8765", "-p", 'host:="127.0.0.1"', "-p", 'topics:=[""]']


def test_a_port_outside_0_65535_is_refused_by_the_parser(capsys):
    with pytest.raises(SystemExit) as exit_info:
        _parser().parse_args(["bridge", "--port", "70000"])
    assert exit_info.value.code == 2
    assert "--port '70000' refused: allowed 0–65535" in capsys.readouterr().err


@pytest.mark.parametrize("argv, message", [
    (["bridge", "rig/plc/state"], "topics: 'rig/plc/state' refused: allowed absolute topic names"),
    (["bridge", "--host", "a b"], "host='a b' refused"),
])
def test_a_bad_topic_or_host_exits_2_naming_it(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err                   # errors go to stderr, as every verb's
    assert err.startswith("tbm-rig bridge: ") and message in err


def test_the_verb_is_listed(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    assert "bridge" in capsys.readouterr().out


def test_the_verb_serves_and_stops_on_ctrl_c_with_code_0(ros_env):
    with ChildProcess.python("-m", "tbm_rig_ros.cli", "bridge", "--port", "0", env=ros_env) as bridge:
        line = bridge.wait_for_line(r"on ws://127\.0\.0\.1:\d+ ", timeout_s=30)
        assert re.search(r"serving /clock, /rig/plc/state, .*/rig/sensors/\{name\}/accel", line)
        bridge.wait_for_line(r"\]: ready$", timeout_s=30)
        bridge.proc.send_signal(signal.SIGINT)
        assert bridge.proc.wait(timeout=20) == 0, bridge.output()
    assert "Traceback" not in bridge.output() and "bridge stopped; messages forwarded: nothing" in bridge.output()

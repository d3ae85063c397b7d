"""`tbm-rig play` option handling (no ROS graph): node command line, refusals, rclpy-free import."""

from __future__ import annotations

import argparse
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest
from rcl_params import rcl_reads

from tbm_rig_ros.cli import play as cli_play

SAMPLE = Path(__file__).resolve().parents[2] / "bags" / "sample" / "bag"


def _parse(argv):
    parser = argparse.ArgumentParser()
    sub = parser.add_subparsers()
    cli_play.register(sub)
    return parser.parse_args(["play", *argv])


def test_node_args_carry_every_option_as_a_parameter():
    args = _parse(["/b ag's", "--rate", "5", "--loop", "--start-offset", "1.5", "--duration", "2",
                   "--topics", "/a", "/b", "--remap", "/a:=/x", "--clock", "--wait-for-subscribers", "2"])
    assert args.func is cli_play.run
    assert cli_play.node_args(args) == [
        "tbm-rig play", "--ros-args",
        "-p", 'bag:="/b ag\'s"', "-p", "rate:=5.0", "-p", "loop:=true", "-p", "start_offset_sec:=1.5",
        "-p", "playback_duration_sec:=2.0", "-p", "wait_for_subscribers:=2",
        "-p", "topics:=[/a, /b]", "-p", 'remap:=["/a:=/x"]',
        "-p", "clock:=true", "-p", "clock_rate_hz:=40.0"]


@pytest.mark.ros   # rcl_reads starts a node (discovery off)
def test_the_player_node_reads_every_option_with_its_type():
    args = _parse(["/b ag's", "--rate", "5", "--topics", "/a", "--remap", "/a:=/x", "--clock", "0"])
    out = cli_play.node_args(args)
    names = ["bag", "rate", "loop", "start_offset_sec", "playback_duration_sec", "wait_for_subscribers",
             "topics", "remap", "clock", "clock_rate_hz"]
    assert rcl_reads(names, out[1:]) == {
        "bag": ["STRING", "/b ag's"], "rate": ["DOUBLE", 5.0], "loop": ["BOOL", False],
        "start_offset_sec": ["DOUBLE", 0.0], "playback_duration_sec": ["DOUBLE", 0.0],
        "wait_for_subscribers": ["INTEGER", 0], "topics": ["STRING_ARRAY", ["/a"]],
        "remap": ["STRING_ARRAY", ["/a:=/x"]], "clock": ["BOOL", True], "clock_rate_hz": ["DOUBLE", 0.0]}


def test_node_args_of_defaults_leave_lists_and_clock_to_the_node():
    out = cli_play.node_args(_parse(["bag"]))
    assert not any(a.startswith(("topics", "remap", "clock")) for a in out)


@pytest.mark.parametrize("argv, message", [
    (["bag", "--rate", "0"], "rate=0.0 refused: allowed 0.01–100"),
    (["bag", "--rate", "fast"], "rate 'fast' is not a number"),
    (["bag", "--start-offset", "-1"], "'-1' must be >= 0"),
])
def test_bad_option_exits_2_naming_it(capsys, argv, message):
    with pytest.raises(SystemExit) as exit_:
        cli_play.main(argv)
    assert exit_.value.code == 2
    assert message in capsys.readouterr().err


@pytest.mark.parametrize("argv, message", [
    ([str(SAMPLE), "--remap", "/rig/plc/state=/x"], "remap '/rig/plc/state=/x' is not of the form FROM:=TO"),
    ([str(SAMPLE), "--topics", "/nope"], "topics ['/nope'] are not in the bag"),
    (["/no/such/bag"], "bag /no/such/bag does not exist"),
])
def test_bad_remap_topic_or_bag_exits_2_before_ros_starts(capsys, argv, message):
    assert cli_play.main(argv) == 2
    assert message in capsys.readouterr().err


def test_play_helpers_and_cli_module_import_with_rclpy_blocked():
    script = textwrap.dedent("""
        import importlib.abc, sys
        class Block(importlib.abc.MetaPathFinder):
            def find_spec(self, name, path, target=None):
                if name.split('.')[0] == 'rclpy':
                    raise ImportError('blocked: ' + name)
        sys.meta_path.insert(0, Block())
        import tbm_rig_ros.transport.play, tbm_rig_ros.cli.play
        print('ok')
    """)
    done = subprocess.run([sys.executable, "-c", script], check=False, capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "ok"

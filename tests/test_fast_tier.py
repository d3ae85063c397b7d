"""The fast tier, `pytest -m "not ros"`, starts no ROS: tests/conftest.py marks `ros` every test that
starts ROS (a ROS fixture, a `ros` or `system` marker) and runs every other test where rcl refuses to
create a context, so a test that starts ROS without the marker fails, in the fast tier and in the
full run alike. Shown on a throwaway suite run with this conftest: a mis-marked test fails, whether
it starts rcl here, in a child or in a module fixture; the marked ones run."""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
import textwrap
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

TESTS = Path(__file__).resolve().parent

SUITE = '''
import os, subprocess, sys

import pytest


def init_here():
    import rclpy
    context = rclpy.Context()
    rclpy.init(context=context)
    rclpy.try_shutdown(context=context)


def init_in_a_child(env=None):
    env = {**(env or os.environ), "ROS_AUTOMATIC_DISCOVERY_RANGE": "OFF"}
    done = subprocess.run([sys.executable, "-c", "import rclpy; rclpy.init(); rclpy.shutdown()"],
                          env=env, capture_output=True, text=True, timeout=60, check=False)
    assert done.returncode == 0, done.stderr


def test_unmarked_starts_rcl_here():
    init_here()


def test_unmarked_starts_rcl_in_a_child():
    init_in_a_child()


@pytest.fixture(scope="module")
def module_graph():
    init_in_a_child()


def test_unmarked_starts_rcl_in_a_module_fixture(module_graph):
    pass


def test_unmarked_without_ros_may_still_use_rclpy_serialization():
    from rclpy.serialization import deserialize_message, serialize_message
    from std_msgs.msg import String
    assert deserialize_message(serialize_message(String(data="x")), String).data == "x"


@pytest.mark.ros
def test_marked_starts_rcl_here():
    init_here()


@pytest.mark.ros
def test_marked_starts_rcl_in_a_child():
    init_in_a_child()


def test_with_ros_env_starts_rcl_in_a_child(ros_env):
    init_in_a_child(ros_env)


@pytest.fixture
def graph_env(ros_env):
    return ros_env


def test_with_a_fixture_on_ros_env_starts_rcl_in_a_child(graph_env):
    init_in_a_child(graph_env)


@pytest.mark.system
def test_system_starts_rcl_in_a_child():
    init_in_a_child()
'''

MIS_MARKED = {"test_unmarked_starts_rcl_here", "test_unmarked_starts_rcl_in_a_child",
              "test_unmarked_starts_rcl_in_a_module_fixture"}
WITHOUT_ROS = {"test_unmarked_without_ros_may_still_use_rclpy_serialization"}
ROS = {"test_marked_starts_rcl_here", "test_marked_starts_rcl_in_a_child", "test_with_ros_env_starts_rcl_in_a_child",
       "test_with_a_fixture_on_ros_env_starts_rcl_in_a_child", "test_system_starts_rcl_in_a_child"}


def run_suite(tmp_path: Path, marker: str) -> dict[str, str | None]:
    """The throwaway suite, with this conftest, run with `-m marker`: {test: None (passed) or its
    failure text}; deselected tests are absent."""
    (tmp_path / "tests").mkdir()
    for helper in ("conftest.py", "domain_ids.py"):
        shutil.copy(TESTS / helper, tmp_path / "tests" / helper)
    (tmp_path / "tests" / "test_suite.py").write_text(SUITE)
    (tmp_path / "pytest.ini").write_text(textwrap.dedent("""\
        [pytest]
        markers =
            ros: starts ROS
            system: a ROS graph
        """))
    report = tmp_path / "report.xml"
    subprocess.run([sys.executable, "-m", "pytest", "-p", "no:cacheprovider", "-p", "no:xdist", "-q",
                    "--strict-markers", "-m", marker, f"--junitxml={report}", "tests"],
                   cwd=tmp_path, capture_output=True, text=True, timeout=300, check=False)
    outcomes: dict[str, str | None] = {}
    for case in ET.parse(report).iter("testcase"):
        problem = case.find("failure")
        if problem is None:
            problem = case.find("error")
        assert case.find("skipped") is None, case.attrib["name"]
        outcomes[case.attrib["name"]] = None if problem is None else (problem.get("message", "") + (problem.text or ""))
    return outcomes


def test_a_test_that_starts_ros_unmarked_fails_in_the_fast_tier(tmp_path: Path) -> None:
    outcomes = run_suite(tmp_path, "not ros")
    assert set(outcomes) == MIS_MARKED | WITHOUT_ROS   # the marked ones, by hand or by fixture, deselected
    for name in MIS_MARKED:
        assert outcomes[name] is not None, f"{name} started rcl unmarked and passed"
        assert "SECURITY ERROR" in outcomes[name] and "ROS-refused-in-a-test-not-marked-ros" in outcomes[name], \
            outcomes[name]
    assert outcomes["test_unmarked_without_ros_may_still_use_rclpy_serialization"] is None


@pytest.mark.ros   # its suite's marked tests start rcl (nodes none, discovery off)
def test_the_tests_marked_ros_by_hand_or_by_fixture_start_ros(tmp_path: Path) -> None:
    assert run_suite(tmp_path, "ros") == dict.fromkeys(ROS)


def test_every_system_test_is_a_ros_test() -> None:
    """`-m system` selects all of tests/system, `-m "not ros"` none of it: every test there is both."""
    done = subprocess.run([sys.executable, "-m", "pytest", "--collect-only", "-q", "-n", "0", "-p", "no:cacheprovider",
                           "-m", "not (system and ros)", str(TESTS / "system")],
                          capture_output=True, text=True, timeout=300, check=False)
    summary = done.stdout.strip().splitlines()[-1]
    assert done.returncode == 5 and re.match(r"no tests collected \((\d{2,}) deselected\)", summary), \
        done.stdout + done.stderr   # 5: none selected

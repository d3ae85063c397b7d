"""`tbm-rig analyse` on the sample bag in a Python where no ROS module can be imported."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

SAMPLE_BAG = Path(__file__).parents[2] / "bags" / "sample" / "bag"

BLOCK_ROS = """
import importlib.abc, sys
ROS = {"rclpy", "rcl_interfaces", "rosidl_runtime_py", "rosidl_parser", "std_msgs", "sensor_msgs",
       "builtin_interfaces", "rosgraph_msgs", "diagnostic_msgs", "std_srvs", "tbm_rig_msgs",
       "rpyutils", "rmw_implementation"}
class BlockRos(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in ROS:
            raise ImportError(f"{name} is blocked: the analyser must run without ROS")
sys.meta_path.insert(0, BlockRos())
from tbm_rig_ros.cli import main
code = main(["analyse", *sys.argv[1:]])
loaded = sorted(m for m in sys.modules if m.split(".")[0] in ROS)
print("ROS modules loaded:", loaded)
sys.exit(code)
"""


def test_analyse_runs_with_every_ros_module_blocked(tmp_path):
    result = subprocess.run([sys.executable, "-c", BLOCK_ROS, str(SAMPLE_BAG)],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert "ROS modules loaded: []" in result.stdout
    assert "/rig/sensors/dh5980_x/accel RMS" in result.stdout
    assert "measured" in result.stdout and "model" in result.stdout


def test_paper_report_runs_with_every_ros_module_blocked(tmp_path):
    # two chipping seeds: the model-dynamics section's code runs without ROS as with eight
    result = subprocess.run([sys.executable, "-c", BLOCK_ROS, str(SAMPLE_BAG), "--report", "--model-seeds", "2",
                             "--sensitivity-samples", "0",
                             "--out", str(tmp_path)], capture_output=True, text=True, timeout=180)
    assert result.returncode == 0, result.stderr
    assert "ROS modules loaded: []" in result.stdout
    assert "err paper%" in result.stdout and (tmp_path / "report.html").exists()


def test_paper_report_bad_bag_gives_one_clear_line(tmp_path):
    result = subprocess.run([sys.executable, "-m", "tbm_rig_ros.cli", "analyse", str(SAMPLE_BAG),
                             str(tmp_path / "nope"), "--out", str(tmp_path / "out")],
                            capture_output=True, text=True, timeout=120)
    assert result.returncode == 2
    assert "tbm-rig analyse: cannot read bag" in result.stderr and "nope" in result.stderr
    assert "Traceback" not in result.stderr


def test_blocker_really_blocks(tmp_path):
    code = BLOCK_ROS.split("from tbm_rig_ros.cli")[0] + "import rclpy\n"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert result.returncode != 0 and "blocked" in result.stderr


def test_missing_bag_gives_one_clear_line(tmp_path):
    result = subprocess.run([sys.executable, "-m", "tbm_rig_ros.cli", "analyse", str(tmp_path / "nope")],
                            capture_output=True, text=True, timeout=60)
    assert result.returncode == 2
    assert result.stderr.startswith("tbm-rig analyse: cannot read bag")
    assert "Traceback" not in result.stderr

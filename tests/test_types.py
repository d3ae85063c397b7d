"""The typed layers pass mypy with the project's settings ([tool.mypy] in pyproject.toml)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CHECKED = ("tbm_rig_ros/model", "tbm_rig_ros/bag", "tbm_rig_ros/transport", "tbm_rig_ros/contract.py",
           "tbm_rig_ros/plc", "tbm_rig_ros/sensors", "tbm_rig_ros/hil")


def test_mypy_finds_nothing(tmp_path):
    command = [sys.executable, "-m", "mypy", "--cache-dir", str(tmp_path / "mypy_cache"), *CHECKED]
    result = subprocess.run(command, cwd=ROOT, capture_output=True, text=True, timeout=300, check=False)
    assert result.returncode == 0, result.stdout + result.stderr

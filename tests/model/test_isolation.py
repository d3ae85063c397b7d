"""The model imports and runs without rclpy, mcap or matplotlib."""

from __future__ import annotations

import subprocess
import sys
import textwrap

SCRIPT = textwrap.dedent("""
    import importlib.abc, sys

    class Block(importlib.abc.MetaPathFinder):
        def find_spec(self, name, path, target=None):
            if name.split('.')[0] in ('rclpy', 'mcap', 'mcap_ros2', 'matplotlib'):
                raise ImportError('blocked: ' + name)
            return None

    sys.meta_path.insert(0, Block())
    import tbm_rig_ros.model as model
    result = model.RigModel().step(model.OperatingPoint(radial_load_n=5000.0, speed_rpm=20.0, interference_um=30.0), 0.05)
    assert result.seat_x_mps2.size == 1000
    bad = [m for m in sys.modules if m.split('.')[0] in ('rclpy', 'mcap', 'matplotlib')]
    assert not bad, bad
    print('ok')
""")


def test_model_imports_with_rclpy_blocked():
    done = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "ok"

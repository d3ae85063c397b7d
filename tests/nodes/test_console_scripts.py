"""Each node's console script starts rosrun-style and refuses an out-of-range parameter."""

from __future__ import annotations

import signal
import sys
from pathlib import Path

import pytest

from waiting import ChildProcess  # noqa: E402

BIN = Path(sys.executable).parent
SAMPLE_BAG = Path(__file__).parents[2] / "bags" / "sample" / "bag"


@pytest.mark.parametrize("script, bad, message", [
    ("tbm-rig-plc", "speed_setpoint_rpm:=55.0", "speed_setpoint_rpm=55 rpm refused: allowed 0 (stopped) or 10–40 rpm"),
    ("tbm-rig-bearing-sim", "step_sec:=5.0", "step_sec=5.0 refused: allowed 0.001–1"),
    ("tbm-rig-bearing-sim", "vibration_model:=toy", "vibration_model='toy' refused: allowed 'dynamics' or 'excitation'"),
    ("tbm-rig-bearing-sim", "profile:=fudge", "profile must be one of ['physical', 'paper'], got 'fudge'"),
    ("tbm-rig-dh5980", "packet_loss:=0.9", "packet_loss=0.9 refused: allowed 0–0.5"),
    ("tbm-rig-thermo", "sample_period_sec:=0.0001", "sample_period_sec=0.0001 refused: allowed 0.01–3600"),
    ("tbm-rig-recorder", "flush_period_sec:=0.0", "flush_period_sec=0.0 refused: allowed 0.01–60"),
    ("tbm-rig-player", "rate:=0.0", "rate=0.0 refused: allowed 0.01–100"),
])
def test_console_script_refuses_bad_parameter_and_keeps_running(ros_env, tmp_path, script, bad, message):
    args = [str(BIN / script), "--ros-args", "-p", bad, "-p", "autostart:=false"]
    if script == "tbm-rig-recorder":
        args += ["-p", f"output:={tmp_path / 'bag'}"]
    if script == "tbm-rig-player":  # hold playback (no subscriber) so the node stays up
        args += ["-p", f"bag:={SAMPLE_BAG}", "-p", "wait_for_subscribers:=1"]
    with ChildProcess(args, env=ros_env) as node:
        line = node.wait_for_line("refused|must be one of", timeout_s=30)
        assert message in line
        node.wait_for_line(r"\]: ready$", timeout_s=30)
        assert node.proc.poll() is None
    assert node.proc.returncode == 0


@pytest.mark.parametrize("script", ["tbm-rig-plc", "tbm-rig-bearing-sim", "tbm-rig-dh5980",
                                    "tbm-rig-thermo", "tbm-rig-recorder", "tbm-rig-player"])
def test_ctrl_c_stops_every_node_with_code_0_and_no_traceback(ros_env, tmp_path, script):
    args = [str(BIN / script), "--ros-args", "-p", "use_sim_time:=false"]
    if script == "tbm-rig-recorder":
        args += ["-p", f"output:={tmp_path / 'bag'}", "-p", "all_topics:=true"]
    if script == "tbm-rig-player":
        args += ["-p", f"bag:={SAMPLE_BAG}", "-p", "loop:=true"]
    with ChildProcess(args, env=ros_env) as node:
        node.wait_for_line(r"\]: ready$", timeout_s=30)
        node.proc.send_signal(signal.SIGINT)
        assert node.proc.wait(timeout=30) == 0, node.output()
    assert "Traceback" not in node.output() and "KeyboardInterrupt" not in node.output()

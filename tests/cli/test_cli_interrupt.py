"""Ctrl-C in any `tbm-rig` command: one line on stderr, exit 130, no traceback."""

from __future__ import annotations

from tbm_rig_ros import cli
from tbm_rig_ros.cli import model


def interrupted(_args) -> int:
    raise KeyboardInterrupt


def test_ctrl_c_in_a_command_exits_130_with_one_line(monkeypatch, capsys, tmp_path):
    monkeypatch.setattr(model, "run", interrupted)
    assert cli.main(["model", "--out", str(tmp_path)]) == 130
    captured = capsys.readouterr()
    assert captured.err == "tbm-rig: interrupted\n" and "Traceback" not in captured.out


def test_ctrl_c_works_when_the_shell_started_it_with_sigint_ignored(tmp_path):
    """A script's `tbm-rig ... &` inherits SIGINT ignored; tbm-rig restores it, so `kill -INT`
    still stops the command with exit 130."""
    import signal
    import subprocess
    import sys
    script = ("import time, tbm_rig_ros.cli as c\n"
              "from tbm_rig_ros.cli import model\n"
              "def wait(_args):\n    print('waiting', flush=True)\n    time.sleep(60)\n    return 0\n"
              "model.run = wait\n"
              f"raise SystemExit(c.main(['model', '--out', {str(tmp_path)!r}]))\n")
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                             text=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    try:
        assert child.stdout.readline().strip() == "waiting"
        child.send_signal(signal.SIGINT)
        assert child.wait(timeout=20) == 130
        assert child.stderr.read() == "tbm-rig: interrupted\n"
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()

"""Fresh clients calling the PLC right after discovery are all answered, under both executors
(`scripts/service_stress.py`; its default of 500 clients takes minutes, this runs fewer)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from waiting import ChildProcess

ROOT = Path(__file__).resolve().parents[2]
CLIENTS = 60
WORKERS = 4
RUN_LIMIT_S = 240.0


@pytest.mark.parametrize("executor", ["waitset", "events"])
def test_every_fresh_client_is_answered(ros_env, tmp_path, executor):
    out = tmp_path / "stress.json"
    with ChildProcess.python(str(ROOT / "scripts" / "service_stress.py"), "--executor", executor,
                             "--clients", str(CLIENTS), "--workers", str(WORKERS), "--json", str(out),
                             "--log-dir", str(tmp_path / "logs"), env=ros_env) as stress:
        stress.wait_for_line(r'^\{"executor"', timeout_s=RUN_LIMIT_S)
        stress.proc.wait(timeout=30)
    [result] = json.loads(out.read_text())
    summary = result["summary"]
    unanswered = [c for c in result["calls"] if not c["answered"]]
    assert summary["calls"] == CLIENTS, stress.output()
    assert unanswered == [], stress.output()
    assert stress.proc.returncode == 0, stress.output()

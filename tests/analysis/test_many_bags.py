"""The paper report of several bags, summarised in worker processes on both cores (issue 17): the
same rows as one bag after another, and one progress line per bag."""

from __future__ import annotations

import os
import re

import numpy as np
import pytest

import tbm_rig_ros.paper.report as paper_report
from analysis.paper_bag_factory import BagSpec, Step, plc_states, write_bag
from tbm_rig_ros.analysis.hold_signals import OrderBase
from tbm_rig_ros.paper.rows import row_values

FS = 5000.0
X_TOPIC = "/rig/sensors/dh5980_x/accel"
STEPS = {"vib25": [Step(1, 0, 20, 25), Step(5, 5000, 20, 25), Step(1, 0, 0, 25)],
         "vib35": [Step(1, 0, 20, 35), Step(5, 5000, 20, 35), Step(1, 0, 0, 35)]}


def _bag(root, name, steps):
    n = int(sum(s.duration_s for s in steps) * FS)
    t = np.arange(n) / FS
    x = 0.4 * np.sin(2 * np.pi * 3 * OrderBase.ROLLER_PASS.frequency_hz(20) * t)
    x += np.random.default_rng(len(name)).normal(0, 0.1, n)
    return write_bag(root / name / "bag", BagSpec(plc=plc_states(steps), accel={X_TOPIC: ("seat_x", FS, x)}))


@pytest.fixture(scope="module")
def bags(tmp_path_factory):
    root = tmp_path_factory.mktemp("many")
    return [_bag(root, name, steps) for name, steps in STEPS.items()]


@pytest.fixture(scope="module")
def parallel(bags, tmp_path_factory):
    lines: list[str] = []
    report = paper_report.build_paper_report(bags, tmp_path_factory.mktemp("par") / "out", progress=lines.append)
    return report, lines


def test_two_bags_use_two_worker_processes(bags):
    assert paper_report.bag_workers(len(bags), paper_report.DEFAULT_BUDGET) == min(2, len(bags), os.cpu_count())


def test_a_small_budget_is_not_split_below_the_smallest_allowed():
    assert paper_report.bag_workers(5, paper_report.MemoryBudget(256)) == 1


def test_the_parallel_report_has_the_sequential_rows(bags, parallel, tmp_path, monkeypatch):
    monkeypatch.setattr(paper_report, "BAG_WORKERS", 1)
    sequential = paper_report.build_paper_report(bags, tmp_path / "out")
    report, _ = parallel
    assert [b.name for b in report.bags] == [b.name for b in sequential.bags] == list(STEPS)
    assert [row_values(r) for r in report.rows] == [row_values(r) for r in sequential.rows]
    assert len([r for r in report.rows if r.section == "vibration"]) > 10


def test_one_progress_line_per_bag(bags, parallel):
    _, lines = parallel
    done = [m for m in lines if re.match(r"bag \d/2 ", m)]
    assert sorted(m.split()[1] for m in done) == ["1/2", "2/2"]
    for bag in bags:
        (line,) = [m for m in done if f" {bag}: " in m]
        assert re.search(r": \d+\.\d MB in \d+\.\d s$", line)

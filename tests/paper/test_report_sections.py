"""The paper report assembled once from section values, each bag's model derived once (issue 25)."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import tbm_rig_ros.paper.report as paper_report
from tbm_rig_ros.paper.report import Section, joined

SAMPLE_BAG = Path(__file__).parents[2] / "bags" / "sample" / "bag"


def test_sections_join_field_by_field_in_order():
    first = Section(rows=("r1",), findings=("f1",))
    second = Section(rows=("r2", "r3"), figures=("g1",), not_compared=("n1",))
    assert joined([first, Section(), second]) == Section(("r1", "r2", "r3"), ("g1",), ("f1",), ("n1",))


def test_each_bags_model_is_derived_once(tmp_path, monkeypatch):
    calls: Counter[str] = Counter()

    def counted(name):
        real = getattr(paper_report, name)

        def wrapper(*args, **kwargs):
            calls[name] += 1
            return real(*args, **kwargs)
        return wrapper

    for name in ("run_parameters", "vibration_parameters"):
        monkeypatch.setattr(paper_report, name, counted(name))
    report = paper_report.build_paper_report([SAMPLE_BAG], tmp_path / "out")
    assert [b.roles for b in report.bags] == [("vibration",)]
    assert calls == {"run_parameters": 1, "vibration_parameters": 1}
    (bag,) = report.bags
    assert bag.model.vibration_params.sample_rate_hz == next(iter(bag.run.accel.values())).sample_rate_hz

"""The verdicts of `tbm-rig hil check` as text (one line per rule), as JSON, and as an exit code."""

from __future__ import annotations

import json
from collections.abc import Sequence

from tbm_rig_ros.errors import EXIT_FAILURE, EXIT_OK
from tbm_rig_ros.hil.expectations import Expectation
from tbm_rig_ros.hil.rules import Level, Verdict

RULE_WIDTH = 17


def verdict_line(verdict: Verdict) -> str:
    """``FAIL qos               dh5980_x offers best_effort, … (allowed reliable, …)``"""
    return f"{verdict.level.name:<4} {verdict.rule:<{RULE_WIDTH}} {verdict.measured} (allowed {verdict.allowed})"


def verdict_lines(exp: Expectation, verdicts: Sequence[Verdict]) -> list[str]:
    """A head naming the role and topic, one line per rule, and the summary."""
    return [f"hil check {exp.role}: {exp.topic} ({exp.type_name})",
            *(verdict_line(v) for v in verdicts), summary(verdicts)]


def summary(verdicts: Sequence[Verdict]) -> str:
    counts = {level: sum(v.level is level for v in verdicts) for level in Level}
    failed = [v.rule for v in verdicts if v.level is Level.FAIL]
    head = "FAILED" if failed else "OK"
    tail = f": {', '.join(failed)}" if failed else ""
    return f"{head}: {counts[Level.PASS]} pass, {counts[Level.WARN]} warn, {counts[Level.FAIL]} fail{tail}"


def verdicts_json(exp: Expectation, verdicts: Sequence[Verdict]) -> str:
    document = {"role": exp.role, "topic": exp.topic, "type": exp.type_name, "exit_code": exit_code(verdicts),
                "verdicts": [{"rule": v.rule, "level": v.level.name.lower(), "measured": v.measured,
                              "allowed": v.allowed} for v in verdicts]}
    return json.dumps(document, ensure_ascii=False, indent=2)


def exit_code(verdicts: Sequence[Verdict]) -> int:
    """0 when no rule fails (warnings allowed), else 1."""
    return EXIT_FAILURE if any(v.level is Level.FAIL for v in verdicts) else EXIT_OK

"""Rules the test suite keeps about itself (issue 10's test hygiene), checked on its source."""

from __future__ import annotations

import re
from pathlib import Path

TESTS = Path(__file__).parent
SOURCES = sorted(p for p in TESTS.rglob("*.py") if p.name != Path(__file__).name)


def offending(pattern: str) -> list[str]:
    regex = re.compile(pattern)
    return [f"{p.relative_to(TESTS)}:{n}" for p in SOURCES
            for n, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
            if regex.search(line)]


def test_every_xfail_is_strict_and_names_what_it_raises():
    decorators = []
    for p in SOURCES:
        text = p.read_text(encoding="utf-8")
        decorators += [(p, m.group(0)) for m in re.finditer(r"xfail\((?:[^()]|\([^()]*\))*\)", text)]
    bad = [f"{p.name}: {d[:60]}" for p, d in decorators if "strict=True" not in d or "raises=" not in d]
    assert decorators and not bad


ENVIRONMENT_SKIPS = {"system/test_two_hosts.py"}
"""Where a skip is allowed: for a missing privilege or tool of the machine (network namespaces
need root and `ip`, as issue 16 says), never for a missing feature."""


def test_no_test_skips_for_a_missing_feature():
    found = offending(r"importorskip|pytest\.skip\b|mark\.skip|inspect\.signature")
    assert [f for f in found if f.rsplit(":", 1)[0] not in ENVIRONMENT_SKIPS] == []
    assert len(found) <= len(ENVIRONMENT_SKIPS)   # one each, in the fixture that needs the machine


def test_no_test_writes_to_a_fixed_path_under_tmp():
    assert offending(r"""["']/tmp(/|["'])""") == []

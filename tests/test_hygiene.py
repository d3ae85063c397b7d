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


XFAIL_CALL = re.compile(r"xfail\((?:[^()]|\([^()]*\))*\)")
BARE_XFAIL = re.compile(r"(?:mark\.xfail|pytest\.xfail)\b(?!\()")   # @pytest.mark.xfail with no arguments


def xfail_problems(name: str, text: str) -> list[str]:
    """Each xfail in `text` that is bare, not strict, or does not name what it raises; and every
    imperative `pytest.xfail(...)` (it cannot be strict)."""
    bad = [f"{name}: bare {m.group(0)}" for m in BARE_XFAIL.finditer(text)]
    bad += [f"{name}: {m.group(0)[:60]}" for m in XFAIL_CALL.finditer(text)
            if "strict=True" not in m.group(0) or "raises=" not in m.group(0)
            or text[max(0, m.start() - 7):m.start()] == "pytest."]
    return bad


def test_every_xfail_is_strict_and_names_what_it_raises():
    texts = {str(p.relative_to(TESTS)): p.read_text(encoding="utf-8") for p in SOURCES}
    assert texts and any(XFAIL_CALL.search(t) for t in texts.values())
    assert [bad for name, text in texts.items() for bad in xfail_problems(name, text)] == []


XF = "xf" + "ail"  # the planted texts are spelt so that no reader of this file takes them for marks


STRICT = "strict" + "=True"   # likewise


def test_the_expected_failure_check_catches_a_bare_a_lax_and_an_imperative_one():
    assert xfail_problems("t.py", f"@pytest.mark.{XF}\ndef test(): ...") == [f"t.py: bare mark.{XF}"]
    assert xfail_problems("t.py", f"@pytest.mark.{XF}(raises=ValueError)") == [f"t.py: {XF}(raises=ValueError)"]
    assert xfail_problems("t.py", f"@pytest.mark.{XF}({STRICT})") == [f"t.py: {XF}({STRICT})"]
    assert xfail_problems("t.py", f"    pytest.{XF}({STRICT}, raises=X)") == [f"t.py: {XF}({STRICT}, raises=X)"]
    assert xfail_problems("t.py", f"@pytest.mark.{XF}({STRICT}, raises=AssertionError, reason='x')") == []


ENVIRONMENT_SKIPS = {"system/test_two_hosts.py"}
"""Where a skip is allowed: for a missing privilege or tool of the machine (network namespaces
need root and `ip`, as issue 16 says), never for a missing feature."""


def test_no_test_skips_for_a_missing_feature():
    found = offending(r"importorskip|pytest\.skip\b|mark\.skip|inspect\.signature")
    assert [f for f in found if f.rsplit(":", 1)[0] not in ENVIRONMENT_SKIPS] == []
    assert len(found) <= len(ENVIRONMENT_SKIPS)   # one each, in the fixture that needs the machine


def test_no_test_writes_to_a_fixed_path_under_tmp():
    assert offending(r"""["']/tmp(/|["'])""") == []

"""report.html built from bags/sample/bag: it opens with the claims table, its detail tables are
collapsible, every figure has units on both axes, it needs nothing from outside, and it renders in
headless Chromium without a console message."""

from __future__ import annotations

import base64
import re
import subprocess
import tempfile
from html.parser import HTMLParser
from pathlib import Path

import pytest

from tbm_rig_ros.paper.report import build_paper_report
from tbm_rig_ros.paper.verdicts import CLAIMS, NOT_COMPARABLE, OUTCOMES

SAMPLE_BAG = Path(__file__).parents[2] / "bags" / "sample" / "bag"
CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_FLAGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                  "--disable-background-networking", "--disable-component-update", "--disable-sync",
                  "--enable-logging=stderr", "--v=0", "--dump-dom")
UNIT = re.compile(r"\(.+\)|\[.+\]")


@pytest.fixture(scope="module")
def sample_report(tmp_path_factory):
    return build_paper_report([SAMPLE_BAG], tmp_path_factory.mktemp("sample") / "out")


@pytest.fixture(scope="module")
def page(sample_report) -> str:
    return next(p for p in sample_report.paths if p.name == "report.html").read_text(encoding="utf-8")


class _Outline(HTMLParser):
    """Tables in page order, each with its id and whether it sits inside a <details>; the ids."""

    def __init__(self) -> None:
        super().__init__()
        self.tables: list[tuple[str | None, bool]] = []
        self.ids: set[str] = set()
        self.hrefs: list[str] = []
        self._details = 0

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if a.get("id"):
            self.ids.add(a["id"])
        if a.get("href"):
            self.hrefs.append(a["href"])
        if tag == "details":
            self._details += 1
        elif tag == "table":
            self.tables.append((a.get("id"), self._details > 0))

    def handle_endtag(self, tag):
        if tag == "details":
            self._details -= 1


def _outline(page: str) -> _Outline:
    outline = _Outline()
    outline.feed(page)
    return outline


def test_the_page_opens_with_the_claims_table(page):
    outline = _outline(page)
    assert outline.tables[0] == ("claims", False)
    assert page.index("id='claims'") < page.index("<details")
    for claim in CLAIMS:
        assert f"id='claim-{claim.key}'" in page


def test_every_claim_has_one_verdict_and_a_link_to_its_section(page):
    outline = _outline(page)
    claims_table = page[page.index("id='claims'"):page.index("</table>", page.index("id='claims'"))]
    verdicts = re.findall(r"<td class='v [a-z-]+'>([^<]+)</td>", claims_table)
    assert len(verdicts) == len(CLAIMS) and set(verdicts) <= set(OUTCOMES)
    links = [h for h in outline.hrefs if h.startswith("#")]
    assert len(links) >= len(CLAIMS) and all(h[1:] in outline.ids for h in links)


def test_the_sample_bag_judges_vibration_and_says_why_temperature_is_not_comparable(sample_report, page):
    assert [b.roles for b in sample_report.bags] == [("vibration",)]
    text = (sample_report.paths[0].parent / "claims.csv").read_text(encoding="utf-8")
    lines = {line.split(",", 1)[0]: line for line in text.splitlines()[1:]}
    assert set(lines) == {c.key for c in CLAIMS}
    assert NOT_COMPARABLE not in lines["fig13a-peak"]
    assert NOT_COMPARABLE in lines["temperature-rises-with-load"] and "no temperature rows" in lines[
        "temperature-rises-with-load"]


def test_detail_tables_are_collapsible(page):
    outline = _outline(page)
    others = outline.tables[1:]
    assert others and all(inside for _, inside in others)
    assert page.count("<summary>") == page.count("<details>") + page.count("<details open>")


def test_every_figure_has_units_on_both_axes(sample_report):
    assert sample_report.figures
    for f in sample_report.figures:
        assert UNIT.search(f.x_label) and UNIT.search(f.y_label), f"{f.name}: '{f.x_label}' / '{f.y_label}'"


def test_the_page_needs_nothing_from_outside(page, sample_report):
    assert not re.search(r"""(src|href)\s*=\s*["']?\s*(https?:|//|file:|figures/)""", page)
    assert "<script" not in page and "<link" not in page and "@import" not in page and "url(" not in page
    images = re.findall(r"src=\"data:image/png;base64,([^\"]+)\"", page)
    assert len(images) == len([p for p in sample_report.paths if p.suffix == ".png"]) > 0
    assert all(base64.b64decode(i)[:8] == b"\x89PNG\r\n\x1a\n" for i in images)


def _chromium(url: str) -> subprocess.CompletedProcess:
    if not CHROMIUM.exists():
        pytest.fail(f"{CHROMIUM} not found: scripts/setup.sh installs it (Debian package 'chromium')")
    with tempfile.TemporaryDirectory(prefix="chromium-profile-") as profile:
        return subprocess.run([str(CHROMIUM), *CHROMIUM_FLAGS, f"--user-data-dir={profile}", url],
                              capture_output=True, text=True, timeout=120, check=False)


def _console(stderr: str) -> list[str]:
    """Lines where Chromium reports a page console message or an uncaught exception."""
    return [line for line in stderr.splitlines() if ":CONSOLE" in line or "Uncaught" in line]


def test_the_console_check_catches_a_script_error(tmp_path):
    bad = tmp_path / "bad.html"
    bad.write_text("<!DOCTYPE html><html><body><p id='x'>x</p><script>throw new Error('boom')</script></body></html>")
    result = _chromium(bad.as_uri())
    assert result.returncode == 0 and "id=\"x\"" in result.stdout
    assert any("boom" in line for line in _console(result.stderr)), result.stderr[-2000:]


def test_chromium_renders_the_page_without_console_messages(sample_report):
    page = next(p for p in sample_report.paths if p.name == "report.html")
    result = _chromium(page.as_uri())
    assert result.returncode == 0, result.stderr[-2000:]
    assert _console(result.stderr) == [], result.stderr[-2000:]
    dom = result.stdout
    assert 'id="claims"' in dom and dom.count('<tr id="claim-') == len(CLAIMS)
    assert dom.index('id="claims"') < dom.index("<details")

"""The paper report's files: tables/*.csv, figures/*.png and one self-contained report.html.

The page opens with the paper's claims, one line each with its verdict (`paper.verdicts`), each
linked to its detail section; then the collapsible overview and the sections' figures and
collapsible row tables. No script, no external asset: images are base64 data URIs."""

from __future__ import annotations

import base64
import html
from pathlib import Path

import tbm_rig_ros.analysis.hold_signals as hs
from tbm_rig_ros.analysis.table import fmt, write_csv
from tbm_rig_ros.analysis.workers import WorkerPool, parallel_map
from tbm_rig_ros.paper.plots import Figure, draw
from tbm_rig_ros.paper.published import (PAPER_FIG17_3X_EXPERIMENT_MPS2, PAPER_FIG17_3X_WITH_MPS2,
                                         PAPER_FIG17_3X_WITHOUT_MPS2, PAPER_MAX_ERROR_PCT)
from tbm_rig_ros.paper.rows import COLUMNS, row_values, write_rows_csv
import tbm_rig_ros.paper.verdicts as verdicts_module
from tbm_rig_ros.paper.band_verdicts import BandVerdict, band_verdicts
from tbm_rig_ros.paper.verdicts import CLAIMS, OUTCOMES, TOLERANCE_PCT, ClaimVerdict, judge_claims

CSS = """body{font-family:sans-serif;margin:2em;max-width:1400px}table{border-collapse:collapse;font-size:12px}
td,th{border:1px solid #bbb;padding:2px 5px;text-align:left}th{background:#eee}td.n{text-align:right}
img{max-width:640px;margin:4px}.note{color:#555;font-size:13px}summary{cursor:pointer;font-weight:bold;margin:6px 0}
table.claims{font-size:13px}table.claims td{vertical-align:top}td.reproduced{background:#d7f0d7}
td.not-reproduced{background:#f6d3d3}td.not-comparable{background:#e8e8e8}td.v{font-weight:bold;white-space:nowrap}"""
SECTIONS = (("temperature", "Temperature test (Figs 9, 10, 15, 16)"), ("vibration", "Vibration test (Figs 13, 17)"),
            ("sweep", "Speed sweep: order amplitudes per speed"), ("stability", "Speed sweep: stability (Fig. 12)"),
            ("model dynamics", "Model dynamics at the paper's cases (Figs 12, 13): chipping seeds, both sensors, "
                               "both order bases"),
            ("data", "Data gaps"))


def write_report(report, out_dir: Path, workers: int | WorkerPool = 1) -> list[Path]:
    """The files; the figures drawn in `workers` processes (or an open pool)."""
    tables, figures = out_dir / "tables", out_dir / "figures"
    tables.mkdir(parents=True, exist_ok=True)
    figures.mkdir(parents=True, exist_ok=True)
    verdicts = judge_claims(report.rows)
    bands = {} if report.sensitivity is None else band_verdicts(report.sensitivity)
    paths = [write_rows_csv(report.rows, tables / "comparison.csv"), _holds_csv(report, tables / "holds.csv"),
             _topics_csv(report, tables / "topics.csv"), _claims_csv(verdicts, bands, tables / "claims.csv")]
    if report.sensitivity is not None:
        paths.append(_bands_csv(report.sensitivity, tables / "sensitivity.csv"))
    pngs = parallel_map(_draw, [(f, figures) for f in report.figures], workers)
    page = out_dir / "report.html"
    page.write_text(_html(report, pngs, verdicts, bands), encoding="utf-8")
    return paths + pngs + [page]


def _draw(job: tuple[Figure, Path]) -> Path:
    """Worker: one figure's PNG."""
    return draw(*job)


def _band_cells(bands: dict[str, BandVerdict], key: str) -> tuple[str, str]:
    band = bands.get(key)
    return ("not computed", "") if band is None else (band.outcome, band.text)


def _claims_csv(verdicts: list[ClaimVerdict], bands: dict[str, BandVerdict], path: Path) -> Path:
    return write_csv(path, ["claim", "section", "paper", "emulator_shows", "verdict", "reason", "rule",
                            "over_the_ranges", "over_the_ranges_why"],
                     [[v.claim.key, v.claim.section, v.claim.text, v.verdict.shows, v.verdict.outcome,
                       v.verdict.reason, v.claim.rule, *_band_cells(bands, v.claim.key)] for v in verdicts])


def _bands_csv(result, path: Path) -> Path:
    return write_csv(path, ["quantity", "unit", "method", "default", "low", "high", "p05", "p95", "dominant"],
                     [[q.name, q.unit, q.method, q.default, q.low, q.high, q.p05, q.p95, " ".join(q.dominant)]
                      for q in result.quantities])


def anchor(section: str) -> str:
    """The id of a detail section on the page."""
    return "sec-" + "-".join(section.split())


def _holds_csv(report, path: Path) -> Path:
    return write_csv(path, ["bag", "roles", "program_step", "start_s", "end_s", "duration_s", "radial_load_n",
                            "speed_rpm", "interference_um"],
                     [[b.name, " ".join(b.roles), h.program_step, h.start_ns / 1e9, h.end_ns / 1e9, h.duration_s,
                       h.radial_load_n, h.speed_rpm, h.interference_um] for b in report.bags for h in b.holds])


def _topics_csv(report, path: Path) -> Path:
    return write_csv(path, ["bag", "topic", "type", "count", "sequence_gaps", "grid_period_ms", "grid_gaps",
                            "grid_missing"],
                     [[b.name, s.topic, s.type_name, s.count, s.sequence_gaps,
                       None if s.grid_period_ns is None else s.grid_period_ns / 1e6, s.grid_gaps, s.grid_missing]
                      for b in report.bags for s in b.run.stats.values()])


def _table(head: list[str], body: list[list]) -> str:
    cells = lambda row, tag: "".join(  # noqa: E731
        f"<{tag}{' class=n' if isinstance(v, (int, float)) else ''}>{html.escape(fmt(v) if not isinstance(v, str) else v)}</{tag}>"
        for v in row)
    return "<table><tr>" + cells(head, "th") + "</tr>" + "".join(f"<tr>{cells(r, 'td')}</tr>" for r in body) + "</table>"


def _overview(report) -> str:
    bags = _table(["bag", "path", "program", "model profile", "rig duration (s)", "holds", "used for"],
                  [[b.name, str(b.run.path), ", ".join(b.run.program_names) or b.run.custom_data.get("program", "—"),
                    b.run.custom_data.get("model_profile", "physical"), round(b.duration_s, 1), len(b.holds),
                    ", ".join(b.roles) or "nothing"] for b in report.bags])
    holds = _table(["bag", "step", "operating point", "window (s rig time)", "duration (s)"],
                   [[b.name, h.program_step, h.label, f"{h.start_ns / 1e9:.1f}–{h.end_ns / 1e9:.1f}",
                     round(h.duration_s, 1)] for b in report.bags for h in b.holds])
    topics = _table(["bag", "topic", "type", "messages", "sequence gaps", "grid (ms)", "time-grid gaps", "missing on grid"],
                    [[b.name, s.topic, s.type_name, s.count, s.sequence_gaps,
                      "—" if s.grid_period_ns is None else s.grid_period_ns / 1e6, s.grid_gaps, s.grid_missing]
                     for b in report.bags for s in b.run.stats.values()])
    return f"<h3>Bags</h3>{bags}<h3>Holds found</h3>{holds}<h3>Topics and data gaps</h3>{topics}"


def _method(report) -> str:
    bases = ", ".join(f"{b.value}" for b in report.order_bases)
    return (f"<ul class=note>"
            "<li><b>measured</b>: the bag's sensor data; <b>model</b>: RigModel replaying the bag's recorded PLC "
            "history (same ramps and holds), variant named per row; <b>paper</b>: a number published in the paper, "
            "with its figure/section — never computed here, and never used in an error.</li>"
            "<li><b>err paper%</b> = 100·(measured − model)/model: the paper's way (relative to the simulation; its "
            f"“max error {PAPER_MAX_ERROR_PCT:g} %” = ({PAPER_FIG17_3X_EXPERIMENT_MPS2:g} − "
            f"{PAPER_FIG17_3X_WITHOUT_MPS2:g})/{PAPER_FIG17_3X_WITHOUT_MPS2:g}). <b>err usual%</b> = 100·(model − measured)/measured; "
            "<b>difference</b> = model − measured. For temperatures the paper quotes the largest |simulation − "
            "experiment| in °C: the Fig. 16 summary rows (column <b>statistic</b>).</li>"
            f"<li>Acceleration: hold minus {hs.SETTLE_S:g} s settling; the paper's “average median filter” read as a "
            f"{hs.FILTER_WINDOW_SAMPLES}-sample moving median then moving average (window not given in the paper), "
            "applied to measured and model alike; the model through the DH5980's nominal 10–2000 Hz band.</li>"
            f"<li>Order base X (the paper does not define it): reported for X = {bases}; the base and its "
            "frequency are in each row's quantity.</li>"
            "<li>The paper's Fig. 13 and Fig. 12 numbers are its <i>simulation</i>; Fig. 17 gives simulation without "
            f"({PAPER_FIG17_3X_WITHOUT_MPS2:g}), with ({PAPER_FIG17_3X_WITH_MPS2:g}) and experiment "
            f"({PAPER_FIG17_3X_EXPERIMENT_MPS2:g}) at 3X, at an interference it does not state.</li></ul>")


def _rows_html(rows) -> str:
    head = [c for c in COLUMNS if c not in ("section",)]
    return _table(head, [[v for c, v in zip(COLUMNS, row_values(r)) if c != "section"] for r in rows])


def _png(path: Path) -> str:
    data = base64.b64encode(path.read_bytes()).decode("ascii")
    return f'<img alt="{html.escape(path.stem)}" src="data:image/png;base64,{data}">'


def _claims(verdicts: list[ClaimVerdict], bands: dict[str, BandVerdict]) -> str:
    titles = dict(SECTIONS)
    head = ("<tr><th>the paper's claim</th><th>the emulator shows</th><th>verdict</th><th>reason</th>"
            "<th>over the assumed ranges</th><th>details</th></tr>")
    body = "".join(
        f"<tr id='claim-{v.claim.key}'><td>{html.escape(v.claim.text)}</td><td>{html.escape(v.verdict.shows)}</td>"
        f"<td class='v {'-'.join(v.verdict.outcome.split())}'>{html.escape(v.verdict.outcome)}</td>"
        f"<td>{html.escape(v.verdict.reason)}</td>{_band_td(bands, v.claim.key)}<td><a href='#{anchor(v.claim.section)}'>"
        f"{html.escape(titles.get(v.claim.section, v.claim.section))}</a></td></tr>" for v in verdicts)
    counts = ", ".join(f"{sum(v.verdict.outcome == o for v in verdicts)} {o}" for o in OUTCOMES)
    return (f"<h2 id='claims-title'>The paper's claims: {counts}</h2>"
            f"<table id='claims' class='claims'>{head}{body}</table>")


def _band_td(bands: dict[str, BandVerdict], key: str) -> str:
    outcome, text = _band_cells(bands, key)
    return f"<td title='{html.escape(text)}'><b>{html.escape(outcome)}</b><br>{html.escape(text)}</td>"


def _assumptions(report) -> str:
    result = report.sensitivity
    if result is None:
        return ("<section id='sec-assumptions'><h2>Assumptions</h2><p>not computed: the verdicts above are for "
                "one parameter set (tbm-rig model --sensitivity shows them over the assumed ranges)</p></section>")
    how = "a cached result" if result.cached else f"computed in {result.seconds:.0f} s"
    rows = [[q.name, q.unit, q.default, f"{fmt(q.low)} – {fmt(q.high)}", f"{fmt(q.p05)} – {fmt(q.p95)}",
             ", ".join(q.dominant) or "none moves it", q.text] for q in result.quantities]
    return (f"<section id='sec-assumptions'><h2>Assumptions: the headline quantities over the assumed ranges "
            f"({html.escape(result.profile)} profile)</h2><p class=note>Every assumed input varied uniformly over "
            f"its plausible range (tbm-rig model --provenance lists them): Sobol' indices (SALib) for the steady "
            f"and linear quantities, Morris screening for the vibration; {how}. The band is the samples' range, "
            "the dominant inputs those with the largest total index (Sobol') or mu* (Morris).</p>"
            + _table(["quantity", "unit", "default", "band", "5–95 %", "dominant inputs", "what"], rows)
            + "</section>")


def cache_lines(report) -> list[str]:
    """How each model-only part came into the report: "cached result from DIR (key …)" or "computed now"."""
    return [status.text() for status in getattr(report, "cache", ())]


def _cache(report) -> str:
    lines = cache_lines(report)
    if not lines:
        return ""
    items = "".join(f"<li>{html.escape(line)}</li>" for line in lines)
    return (f"<details id='cache'><summary>Model-only results: {sum(s.cached for s in report.cache)} of {len(lines)} "
            f"read from the cache</summary><p class=note>They depend only on the model's parameters, the code and "
            f"the package version, and are computed once per set (tbm-rig analyse --no-cache computes them again "
            f"and leaves the cache alone).</p><ul class=note>{items}</ul></details>")


def _rules() -> str:
    doc = (verdicts_module.__doc__ or "").split("Rules (", 1)[-1]
    items = "".join(f"<li><b>{html.escape(c.key)}</b>: {html.escape(c.rule)}</li>" for c in CLAIMS)
    return (f"<details><summary>How the verdicts are computed (tolerance ±{TOLERANCE_PCT:g} %, the paper's own "
            f"max error)</summary><pre class=note>Rules ({html.escape(doc)}</pre><ul class=note>{items}</ul></details>")


def _section(key: str, title: str, rows, imgs: str) -> str:
    inner = "<p>not compared</p>" if not rows else (
        imgs + f"<details><summary>{len(rows)} rows</summary>{_rows_html(rows)}</details>")
    return f"<section id='{anchor(key)}'><h2>{html.escape(title)}</h2>{inner}</section>"


def _html(report, pngs: list[Path], verdicts: list[ClaimVerdict], bands: dict[str, BandVerdict]) -> str:
    parts = [f"<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'><title>TBM rig vs paper</title>"
             f"<style>{CSS}</style></head><body><h1>TBM cutter-bearing rig: measurement, model and the paper side by "
             "side</h1>", _claims(verdicts, bands), _rules(), _assumptions(report), _cache(report),
             f"<details><summary>Overview: {len(report.bags)} bag(s), "
             f"{sum(len(b.holds) for b in report.bags)} holds</summary>{_overview(report)}</details>",
             f"<details><summary>How to read the detail tables</summary>{_method(report)}</details>"]
    prefixes = {"temperature": ("fig9", "fig10", "fig15", "fig16"), "vibration": ("fig13", "fig17"),
                "stability": ("fig12",), "model dynamics": ("model_",)}
    for key, title in SECTIONS:
        rows = [r for r in report.rows if r.section == key]
        imgs = "".join(_png(p) for p in pngs if p.stem.startswith(prefixes.get(key, ("-",))))
        parts.append(_section(key, title, rows, imgs))
    parts.append("<h2>Findings</h2><ul>" + "".join(f"<li>{html.escape(n)}</li>" for n in report.findings)
                 + "</ul>" if report.findings else "")
    parts.append("<h2>Not compared</h2><ul>" + "".join(f"<li>{html.escape(n)}</li>" for n in report.not_compared)
                 + "</ul>" if report.not_compared else "")
    return "\n".join(parts) + "</body></html>\n"

"""The `tbm-rig model` table as text, CSV and JSON, and the parameters' provenance as text."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Iterable

from tbm_rig_ros.analysis.table import Column, text_table, write_csv
from tbm_rig_ros.model.provenance import Kind, ParameterSource
from tbm_rig_ros.paper.model_figures import ModelReport, ModelRow

COLUMNS = (Column("sec.", 7), Column("quantity", 56), Column("unit", 4), Column("physics", 11, ">"),
           Column("paper prof.", 11, ">"), Column("paper", 11, ">"), Column("Δ% phys", 8, ">"),
           Column("Δ% prof", 8, ">"), Column("role", gap=2))
CSV_HEADERS = ("section", "quantity", "unit", "physical", "paper_profile", "paper", "diff_physical_pct",
               "diff_paper_profile_pct", "role", "note", "operating_point", "physical_role")


def _num(value: float | None) -> str:
    if value is None:
        return "—"
    return f"{value:.4g}" if abs(value) < 1e5 else f"{value:.4e}"


def _pct(value: float | None) -> str:
    return "—" if value is None else f"{value:+.2f}"


def model_text(report: ModelReport) -> str:
    notes: list[str] = []
    cells = []
    for row in report.rows:
        mark = ""
        if row.note:
            notes.append(row.note)
            mark = f" [{len(notes)}]"
        cells.append([row.section, row.quantity, row.unit, _num(row.physical), _num(row.paper_profile),
                      _num(row.paper), _pct(row.difference_pct(row.physical)),
                      _pct(row.difference_pct(row.paper_profile)), _roles(row) + mark])
    lines = ["Model vs paper (Δ% = 100·(model − paper)/paper). Role of the paper-profile value (of the "
             "physical one in brackets where it differs): 'fitted' = a paper-profile constant was fitted on "
             "this value; 'chosen-to-match' = an input was chosen by looking at this result (see "
             "`tbm-rig model --provenance`); 'predicted' = no input was.", "",
             text_table(COLUMNS, cells)]
    lines += [""] + [f"[{i}] {n}" for i, n in enumerate(notes, 1)]
    return "\n".join(lines)


def _roles(row: ModelRow) -> str:
    return row.role if row.physical_role == row.role else f"{row.role} (phys. {row.physical_role})"


def write_table_csv(rows: tuple[ModelRow, ...], path: Path) -> Path:
    return write_csv(path, CSV_HEADERS, [[r.section, r.quantity, r.unit, r.physical, r.paper_profile, r.paper,
                                          r.difference_pct(r.physical), r.difference_pct(r.paper_profile), r.role,
                                          r.note, r.operating_point, r.physical_role] for r in rows])


def _finite(value: object) -> object:
    """JSON has no NaN / inf: such a value is written as null."""
    return None if isinstance(value, float) and not math.isfinite(value) else value


def model_json(rows: Iterable[ModelRow]) -> str:
    """Every row of the model table as one JSON list (``tbm-rig model --json``)."""
    return json.dumps([{k: _finite(v) for k, v in r.as_json().items()} for r in rows], ensure_ascii=False,
                      indent=1, allow_nan=False)


def _value(value: object) -> str:
    if isinstance(value, float):
        return f"{value:.6g}"
    return getattr(value, "name", None) or str(value)


def _source(source: ParameterSource) -> str:
    return f"{source.source} [range: {source.why}]" if source.why else source.source


def _range(source: ParameterSource) -> str:
    if source.plausible is None:
        return ""
    low, high = source.plausible
    return f"x{low:.3g}-{high:.3g}" if source.scale else f"{low:.3g}-{high:.3g}"


def provenance_text(sources: Iterable[ParameterSource], profile: str) -> str:
    """The parameters of ``profile``, grouped by kind: path, value and where it comes from."""
    sources = list(sources)
    lines = [f"Parameters of the {profile} profile and where each comes from ({len(sources)} parameters)."]
    for kind in Kind:
        group = [s for s in sources if s.kind is kind]
        if group:
            lines += ["", f"{kind.value} ({len(group)})",
                      text_table((Column("parameter", 42), Column("value", 12, ">"), Column("plausible", 14, ">"),
                                  Column("source", gap=2)),
                                 [[s.path, _value(s.value), _range(s), _source(s)] for s in group])]
    return "\n".join(lines)

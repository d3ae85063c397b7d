"""A report section's rows, figures and findings as JSON data and back (`paper.result_cache`).

Numbers go as Python floats, ints and bools (numpy scalars and arrays converted, tuples as lists);
back, a figure's curves are float arrays again and every tuple a tuple. JSON floats round-trip
exactly, so a section read back renders the same table cells and curves as the one computed.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from tbm_rig_ros.paper.plots import Curve, Figure
from tbm_rig_ros.paper.rows import PaperRow

__all__ = ["figure_from_json", "figure_json", "plain", "row_from_json", "row_json", "section_from_json",
           "section_json"]


def plain(value: Any) -> Any:
    """``value`` as JSON data: numpy scalars and arrays as Python numbers and lists, tuples as lists."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, dict):
        return {str(k): plain(v) for k, v in value.items()}
    return value


def row_json(row: PaperRow) -> dict[str, Any]:
    return {f.name: plain(getattr(row, f.name)) for f in dataclasses.fields(row)}


def row_from_json(data: dict[str, Any]) -> PaperRow:
    return PaperRow(**data)


def _curve_json(curve: Curve) -> dict[str, Any]:
    return {"label": curve.label, "x": plain(np.asarray(curve.x)), "y": plain(np.asarray(curve.y)),
            "style": curve.style}


def _curve_from_json(data: dict[str, Any]) -> Curve:
    return Curve(data["label"], np.asarray(data["x"], dtype=float), np.asarray(data["y"], dtype=float),
                 data["style"])


def figure_json(figure: Figure) -> dict[str, Any]:
    return {"name": figure.name, "title": figure.title, "x_label": figure.x_label, "y_label": figure.y_label,
            "curves": [_curve_json(c) for c in figure.curves],
            "paper_points": [_curve_json(c) for c in figure.paper_points], "log_y": figure.log_y,
            "csv": figure.csv}


def figure_from_json(data: dict[str, Any]) -> Figure:
    return Figure(data["name"], data["title"], data["x_label"], data["y_label"],
                  tuple(_curve_from_json(c) for c in data["curves"]),
                  tuple(_curve_from_json(c) for c in data["paper_points"]), bool(data["log_y"]), bool(data["csv"]))


def section_json(rows, figures, findings) -> dict[str, Any]:
    """Rows, figures and findings (any sequences) as one JSON object."""
    return {"rows": [row_json(r) for r in rows], "figures": [figure_json(f) for f in figures],
            "findings": [str(f) for f in findings]}


def section_from_json(data: dict[str, Any]) -> tuple[tuple[PaperRow, ...], tuple[Figure, ...], tuple[str, ...]]:
    return (tuple(row_from_json(r) for r in data["rows"]), tuple(figure_from_json(f) for f in data["figures"]),
            tuple(data["findings"]))

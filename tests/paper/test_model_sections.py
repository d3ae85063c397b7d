"""The report's model-only parts come from the result cache (paper.result_cache, paper.model_sections):
a cold and a warm report write the same tables byte for byte, the report says which part was read
and which computed, a corrupt cache file is a miss, --no-cache leaves the cache alone, and the
package version is part of every key."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import tbm_rig_ros.paper.result_cache as result_cache
from analysis.paper_bag_factory import BagSpec, Step, plc_states, write_bag
from tbm_rig_ros.paper.plots import Curve, Figure
from tbm_rig_ros.paper.report import ModelDynamicsOptions, build_paper_report
from tbm_rig_ros.paper.rows import PaperRow
from tbm_rig_ros.paper.section_json import plain, section_from_json, section_json

FS = 5000.0
STEPS = [Step(1, 0, 20, 30), Step(8, 5000, 20, 30), Step(1, 0, 0, 30)]
OPTIONS = ModelDynamicsOptions(seeds=(0, 1), duration_s=5.0, workers=1)
KEY = {"kind": "test-part", "value": 1}


@pytest.fixture()
def cache(monkeypatch, tmp_path) -> Path:
    monkeypatch.setenv(result_cache.CACHE_ENV, str(tmp_path / "cache"))
    return tmp_path / "cache"


def _bag(root: Path) -> Path:
    t = np.arange(int(sum(s.duration_s for s in STEPS) * FS)) / FS
    samples = 0.5 * np.sin(2 * np.pi * 11.3 * t) + 0.01 * np.random.default_rng(3).normal(size=t.size)
    return write_bag(root / "vibration" / "bag", BagSpec(plc=plc_states(STEPS),
                                                         accel={"/rig/sensors/dh5980_x/accel": ("seat_x", FS, samples)}))


def _tables(out: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted((out / "tables").glob("*.csv"))}


def test_a_cold_and_a_warm_report_write_the_same_tables(cache, tmp_path) -> None:
    bag = _bag(tmp_path)
    cold = build_paper_report([bag], tmp_path / "cold", model_dynamics=OPTIONS)
    warm = build_paper_report([bag], tmp_path / "warm", model_dynamics=OPTIONS)
    assert [(s.section, s.cached) for s in cold.cache] == [("model dynamics", False)]
    assert [(s.section, s.cached) for s in warm.cache] == [("model dynamics", True)]
    assert warm.cache[0].path.parent == cache and warm.cache[0].key == cold.cache[0].key
    assert _tables(tmp_path / "cold") == _tables(tmp_path / "warm")
    assert any(r.section == "model dynamics" for r in warm.rows)
    assert [f.name for f in warm.figures] == [f.name for f in cold.figures]
    html = (tmp_path / "warm" / "report.html").read_text(encoding="utf-8")
    assert f"model dynamics: cached result from {cache}" in html
    assert "model dynamics: computed now" in (tmp_path / "cold" / "report.html").read_text(encoding="utf-8")


def test_no_cache_computes_and_leaves_the_cache_alone(cache, tmp_path, monkeypatch) -> None:
    import tbm_rig_ros.paper.model_dynamics as md
    calls: list[dict] = []
    row = PaperRow("model dynamics", "Fig. 13a", "seat X peak", "m/s²", "op", "model", None, 1.5)
    monkeypatch.setattr(md, "model_dynamics", lambda rigs, *a: calls.append(rigs) or ([row], [], ["found"]))
    bag = _bag(tmp_path)
    for _ in range(2):
        report = build_paper_report([bag], tmp_path / "out", model_dynamics=OPTIONS, use_cache=False)
        assert [(s.cached, s.path) for s in report.cache] == [(False, None)]
    assert len(calls) == 2 and set(calls[0]) == {"physical", "paper"}
    assert "cache off: --no-cache" in report.cache[0].text() and row in report.rows and "found" in report.findings
    assert not cache.exists()


def _compute_counting(calls: list[int]):
    def compute() -> dict:
        calls.append(1)
        return {"x": np.float32(0.1), "n": np.int64(3), "t": (1.0, 2.0)}
    return compute


def test_a_corrupt_cache_file_is_a_miss_and_is_replaced(cache) -> None:
    calls: list[int] = []
    first, status = result_cache.cached("part", KEY, _compute_counting(calls), plain, dict)
    assert not status.cached and status.path is not None
    status.path.write_text("{not json", encoding="utf-8")
    again, status = result_cache.cached("part", KEY, _compute_counting(calls), plain, dict)
    assert not status.cached and len(calls) == 2 and again == first
    third, status = result_cache.cached("part", KEY, _compute_counting(calls), plain, dict)
    assert status.cached and len(calls) == 2 and third == first


def test_a_value_computed_now_is_the_value_read_back(cache) -> None:
    """Through JSON both times: numpy scalars become Python numbers and tuples lists, cold and warm alike."""
    cold, _ = result_cache.cached("part", KEY, _compute_counting([]), plain, dict)
    warm, status = result_cache.cached("part", KEY, _compute_counting([]), plain, dict)
    assert status.cached and cold == warm == {"x": float(np.float32(0.1)), "n": 3, "t": [1.0, 2.0]}
    assert type(cold["x"]) is float and str(cold["x"]) == str(warm["x"])


def test_the_package_version_is_part_of_the_key(cache, monkeypatch) -> None:
    result_cache.cached("part", KEY, _compute_counting([]), plain, dict)
    stored = json.loads(result_cache.path_of(KEY).read_text(encoding="utf-8"))
    assert stored["key"][result_cache.VERSION_KEY] == result_cache.package_version()
    before = result_cache.digest(KEY)
    monkeypatch.setattr(result_cache, "package_version", lambda: "0.0.0-other")
    assert result_cache.digest(KEY) != before
    assert result_cache.load(KEY) is None                       # another version: a miss


def test_rows_and_figures_round_trip_through_json() -> None:
    rows = (PaperRow("model dynamics", "Fig. 13a", "peak", "m/s²", "op", "model", None, np.float64(5.25),
                     paper=2.69, note="n"), PaperRow("stability", "Fig. 12", "class", "", "op", "b", None, "periodic"))
    figure = Figure("f", "t", "x", "y", (Curve("c", np.arange(3.0), np.array([0.1, 0.2, 0.3])),), log_y=True, csv=False)
    back_rows, back_figures, findings = section_from_json(json.loads(json.dumps(section_json(rows, [figure], ["a"]))))
    assert back_rows == rows and findings == ("a",)
    (back,) = back_figures
    assert (back.name, back.log_y, back.csv, back.paper_points) == ("f", True, False, ())
    assert back.curves[0].y.tolist() == [0.1, 0.2, 0.3] and back.curves[0].x.dtype == np.float64

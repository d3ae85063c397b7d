"""The sensitivity study's plumbing (paper.sensitivity): SALib's indices name the input a quantity
depends on, the bands span the samples, the result is cached by what it depends on, and the claims
over the ranges follow the samples. The model is replaced by functions whose answer is known."""

from __future__ import annotations

import json

import pytest

import tbm_rig_ros.paper.headline as headline
import tbm_rig_ros.paper.sensitivity as sens
from tbm_rig_ros.cli import main
from tbm_rig_ros.paper.band_verdicts import DEPENDS, FAILS, HOLDS, NOT_VARIED, band_verdicts
from tbm_rig_ros.paper.errors import PaperError
from tbm_rig_ros.paper.published import PAPER_THERMAL

C0 = "fit.adjusted_clearance_m"
TINY = sens.Design(sobol_n=64, morris_r=4, workers=1)


def _cheap(params, damping, ambient_c=None):
    """Only the clearance moves these (linearly), and only the damping the exponent."""
    c0_um = params.fit.adjusted_clearance_m * 1e6
    out = {q.name: 1.0 for q in headline.CHEAP}
    out.update({"fig7_stiffness_ratio": c0_um, "exponent_per_s": -1000.0 * damping,
                "roller_time_to_95_min": c0_um * 2.0})            # 10-40 min over 5-20 µm
    for k in (2, 5, 8):
        out[f"probe_{k}kN_c"] = 20.0 + k
    return out


def _vibration(params, damping, seed=0):
    return {"seat_peak_mps2": params.excitation.chip_drop_fraction * 10.0, "seat_3x_mps2": 0.0}


@pytest.fixture()
def fake_model(monkeypatch, tmp_path):
    monkeypatch.setattr(headline, "cheap_quantities", _cheap)
    monkeypatch.setattr(headline, "vibration_quantities", _vibration)
    monkeypatch.setenv("TBM_RIG_CACHE_DIR", str(tmp_path / "cache"))
    return tmp_path / "cache"


def test_indices_name_the_one_input_a_quantity_depends_on(fake_model) -> None:
    result = sens.sensitivity("physical", TINY)
    ratio = result.band("fig7_stiffness_ratio")
    assert ratio.dominant == (C0,)
    assert ratio.indices[C0]["ST"] == pytest.approx(1.0, abs=0.15)
    assert max(v["ST"] for p, v in ratio.indices.items() if p != C0) < 0.05
    assert 5.0 <= ratio.low < 6.0 and 19.0 < ratio.high <= 20.0       # the c0 range, 5-20 µm
    assert result.band("exponent_per_s").dominant == (sens.DAMPING_PATH,)
    peak = result.band("seat_peak_mps2")
    assert peak.method == "morris" and peak.dominant == ("excitation.chip_drop_fraction",)
    assert result.band("roller_2kN_c").dominant == ()                   # constant: nothing moves it


def test_the_result_is_cached_by_design_and_read_back(fake_model) -> None:
    first = sens.sensitivity("physical", TINY)
    again = sens.sensitivity("physical", TINY)
    assert not first.cached and again.cached
    assert again.quantities == first.quantities
    other = sens.sensitivity("physical", sens.Design(sobol_n=8, morris_r=4, workers=1))
    assert not other.cached
    for f in fake_model.iterdir():
        f.write_text("not json")
    assert not sens.sensitivity("physical", TINY).cached


def test_no_cache_stores_nothing(fake_model) -> None:
    sens.sensitivity("physical", TINY, use_cache=False)
    assert not fake_model.exists() or not any(fake_model.iterdir())


def test_claims_over_the_ranges_follow_the_samples(fake_model) -> None:
    verdicts = band_verdicts(sens.sensitivity("physical", TINY))
    assert verdicts["temperature-rises-with-load"].outcome == HOLDS     # 22 < 25 < 28 in every sample
    assert verdicts["roller-temperature"].outcome == FAILS              # 1 °C, nowhere near the paper's
    assert verdicts["model-fig12-chaos"].outcome == HOLDS               # -1000 zeta < 0
    level = verdicts["temperature-levels-off"]                          # time 2 c0 <= 24 min: c0 <= 12 µm
    assert level.outcome == DEPENDS and level.input_path == C0
    assert "is low" in level.text
    assert 0.3 < level.holding_fraction < 0.7
    assert verdicts["fig17b-experiment-3x"].outcome == NOT_VARIED
    assert PAPER_THERMAL.steady_window_s[1] == 24 * 60.0                # the bound the 12 µm above assumes


def test_a_design_out_of_range_is_refused() -> None:
    with pytest.raises(PaperError, match="sobol_n must be a power of 2 >= 4, got 12"):
        sens.Design(sobol_n=12)
    with pytest.raises(PaperError, match=r"morris_r must be in \[2, 100\], got 1"):
        sens.Design(morris_r=1)


def test_the_cli_refuses_a_bad_sample_count(capsys) -> None:
    assert main(["model", "--sensitivity", "--samples", "12"]) == 2
    assert "--samples 12" in capsys.readouterr().err


def test_the_cli_prints_bands_and_claims_as_json(fake_model, capsys, monkeypatch) -> None:
    monkeypatch.setattr(sens, "Design", lambda sobol_n, morris_r: TINY)
    assert main(["model", "--sensitivity", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    names = {q["name"] for q in data["quantities"]}
    assert {"fig7_stiffness_ratio", "seat_3x_mps2", "exponent_per_s"} <= names
    assert data["claims"]["fit-heats-bearing"]["outcome"] in (HOLDS, DEPENDS, FAILS)
    assert "samples" not in data and data["cached"] is False


def test_the_report_shows_the_claims_over_the_ranges_and_the_bands(fake_model) -> None:
    from types import SimpleNamespace

    from tbm_rig_ros.paper import report_files
    from tbm_rig_ros.paper.verdicts import judge_claims
    result = sens.sensitivity("physical", TINY)
    bands = band_verdicts(result)
    claims = report_files._claims(judge_claims([]), bands)
    assert "<th>over the assumed ranges</th>" in claims
    assert claims.count("<b>holds across the ranges</b>") == sum(v.outcome == HOLDS for v in bands.values()) > 0
    section = report_files._assumptions(SimpleNamespace(sensitivity=result))
    assert all(q.name in section for q in result.quantities) and "computed in" in section
    assert "not computed" in report_files._assumptions(SimpleNamespace(sensitivity=None))
    assert "<b>not computed</b>" in report_files._claims(judge_claims([]), {})

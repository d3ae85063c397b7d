"""The claims' verdict rules on hand-made rows. Each expected verdict is worked out here from the
rule as the module states it (tolerance = the paper's max error, signs of steps, ordering of pairs),
not by asking the code under test."""

from __future__ import annotations

import pytest

from tbm_rig_ros.paper.published import (PAPER_FIG12_CLAIM, PAPER_FIG13_PEAK_MPS2, PAPER_FIG17_3X_WITH_MPS2,
                                         PAPER_FIG17_3X_WITHOUT_MPS2, PAPER_MAX_ERROR_PCT, PAPER_THERMAL)
from tbm_rig_ros.paper.rows import PaperRow
from tbm_rig_ros.paper.verdicts import (CLAIMS, NOT_COMPARABLE, NOT_REPRODUCED, OUTCOMES, REPRODUCED, Case, Verdict,
                                        combine, judge_claims)

X_PEAK = "/rig/sensors/dh5980_x/accel peak (filtered)"
X_3X = "/rig/sensors/dh5980_x/accel 3X, X = roller pass 3.779 Hz"
WITH = "with thermal displacement and interference fit"
WITHOUT = "without thermal displacement and interference fit"


def _verdict(key: str, rows: list[PaperRow]) -> Verdict:
    claim = next(c for c in CLAIMS if c.key == key)
    return judge_claims(rows, [claim])[0].verdict


def _peak(um: float, model: float, paper: float | None = None) -> PaperRow:
    return PaperRow("vibration", "Fig. 13a", X_PEAK, "m/s²", f"5000 N, 20 rpm, {um:.0f} µm", "vib", 1.0, model,
                    model_variant=WITH, paper=PAPER_FIG13_PEAK_MPS2[um] if paper is None else paper)


def test_every_claim_is_not_comparable_without_rows():
    verdicts = judge_claims([])
    assert len(verdicts) == len(CLAIMS) >= 15
    assert {v.verdict.outcome for v in verdicts} == {NOT_COMPARABLE}
    assert all(v.verdict.reason.startswith("no ") and "rows in the report" in v.verdict.reason for v in verdicts)


def test_claim_keys_are_unique_and_outcomes_are_the_three():
    assert len({c.key for c in CLAIMS}) == len(CLAIMS)
    assert OUTCOMES == ("reproduced", "not reproduced", "not comparable")
    with pytest.raises(ValueError, match="not one of"):
        Verdict("almost", "", "")


@pytest.mark.parametrize("factor", [1.0, 1.05, 0.95, 1.09, 0.90, 2.0])
def test_a_value_is_reproduced_within_the_papers_own_max_error(factor):
    paper = PAPER_FIG13_PEAK_MPS2[30.0]
    model = factor * paper
    expected = REPRODUCED if abs(model - paper) <= PAPER_MAX_ERROR_PCT / 100 * paper else NOT_REPRODUCED
    assert _verdict("fig13a-peak", [_peak(30.0, model)]).outcome == expected


def test_one_value_outside_the_tolerance_fails_the_claim():
    rows = [_peak(25.0, PAPER_FIG13_PEAK_MPS2[25.0]), _peak(30.0, 3 * PAPER_FIG13_PEAK_MPS2[30.0])]
    verdict = _verdict("fig13a-peak", rows)
    assert verdict.outcome == NOT_REPRODUCED and verdict.reason.startswith("1 of 2 fail")


@pytest.mark.parametrize("values, expected", [
    ((3.0, 2.0, 4.0), REPRODUCED),        # down then up, as the paper's 2.69 → 2.46 → 2.58
    ((2.0, 3.0, 4.0), NOT_REPRODUCED),    # up, up
    ((3.0, 3.0, 4.0), NOT_REPRODUCED),    # flat then up
])
def test_the_shape_over_interference_follows_the_papers_steps(values, expected):
    rows = [_peak(um, v) for um, v in zip((25.0, 30.0, 35.0), values)]
    assert _verdict("fig13a-peak-shape", rows).outcome == expected


def test_a_shape_needs_every_interference_the_paper_gives():
    verdict = _verdict("fig13a-peak-shape", [_peak(30.0, 2.0), _peak(35.0, 3.0)])
    assert verdict.outcome == NOT_COMPARABLE and "25" in verdict.reason


def _pair(um: float, with_fit: float, without: float) -> list[PaperRow]:
    op = f"5000 N, 20 rpm, {um:.0f} µm"
    return [PaperRow("vibration", "Fig. 17b", X_3X, "m/s²", op, "vib", 0.1, with_fit, model_variant=WITH, paper=0.45),
            PaperRow("vibration", "Fig. 17b", X_3X, "m/s²", op, "vib", 0.1, without, model_variant=WITHOUT, paper=0.45)]


@pytest.mark.parametrize("with_fit, without", [(0.50, 0.45), (0.45, 0.50), (0.45, 0.45)])
def test_fig17_the_fit_must_order_3x_as_the_paper_does(with_fit, without):
    papers_sign = PAPER_FIG17_3X_WITH_MPS2 > PAPER_FIG17_3X_WITHOUT_MPS2
    expected = REPRODUCED if (with_fit > without) == papers_sign and with_fit != without else NOT_REPRODUCED
    assert _verdict("fig17b-fit-raises-3x", _pair(30.0, with_fit, without)).outcome == expected


def _steady(load: float, probe: float, model: float) -> PaperRow:
    return PaperRow("temperature", "Fig. 16", "steady temperature: probe vs model probe node (hub)", "°C",
                    f"{load:.0f} N, 20 rpm, 30 µm", "temp", probe, model,
                    model_variant="with interference fit, hub = tool body (the probe's node)")


@pytest.mark.parametrize("probe, model, expected", [
    ((20.0, 22.0, 25.0), (20.5, 22.5, 25.5), REPRODUCED),
    ((20.0, 22.0, 21.0), (20.5, 22.5, 25.5), NOT_REPRODUCED),   # the probe falls at the last load
    ((20.0,), (20.5,), NOT_COMPARABLE),                          # one load: no trend
])
def test_temperature_must_rise_with_load_in_probe_and_model(probe, model, expected):
    rows = [_steady(load, p, m) for load, p, m in zip((2000.0, 5000.0, 8000.0), probe, model)]
    assert _verdict("temperature-rises-with-load", rows).outcome == expected


def _max_diff(variant: str, statistic: float, paper: float) -> PaperRow:
    return PaperRow("temperature", "Fig. 16", "max |model cup − probe| over 2 load(s)", "K", "2000, 8000 N", "",
                    None, None, f"{variant}, cup", paper, statistic=statistic)


@pytest.mark.parametrize("with_fit, without", [(-0.5, 1.0), (1.0, -0.5)])
def test_fig16_the_fit_must_bring_the_model_closer_to_the_probe(with_fit, without):
    rows = [_max_diff("with interference fit", with_fit, PAPER_THERMAL.max_probe_difference_c),
            _max_diff("without interference fit", without, PAPER_THERMAL.max_probe_difference_without_fit_c)]
    papers_closer = PAPER_THERMAL.max_probe_difference_c < PAPER_THERMAL.max_probe_difference_without_fit_c
    expected = REPRODUCED if (abs(with_fit) < abs(without)) == papers_closer else NOT_REPRODUCED
    assert _verdict("fit-closer-to-experiment", rows).outcome == expected


@pytest.mark.parametrize("statistic", [5.0, -5.0, 10.0, -234.9])
def test_the_max_error_bound_is_the_papers(statistic):
    row = PaperRow("vibration", "Sec. 4", "max |error| at 3X, paper's way, vs model without", "%",
                   "all vibration holds", "", None, None, WITHOUT, PAPER_MAX_ERROR_PCT, statistic=statistic)
    expected = REPRODUCED if abs(statistic) <= PAPER_MAX_ERROR_PCT else NOT_REPRODUCED
    assert _verdict("max-error", [row]).outcome == expected


def _motion(speed: float, verdict: str) -> PaperRow:
    return PaperRow("stability", "Fig. 12", "motion class of the deterministic model", "", f"5000 N, {speed:.0f} rpm, "
                    "30 µm", "sweep", None, verdict, "model, deterministic forcing", PAPER_FIG12_CLAIM.get(speed))


def test_fig12_motion_classes():
    as_paper = [_motion(s, w) for s, w in PAPER_FIG12_CLAIM.items()]
    assert _verdict("fig12-motion-model", as_paper).outcome == REPRODUCED
    quasi = [_motion(s, "quasi-periodic") for s in PAPER_FIG12_CLAIM]
    assert _verdict("fig12-motion-model", quasi).outcome == NOT_REPRODUCED
    without_30 = [r for r, s in zip(as_paper, PAPER_FIG12_CLAIM) if PAPER_FIG12_CLAIM[s] != "chaotic"]
    verdict = _verdict("fig12-motion-model", without_30)
    assert verdict.outcome == NOT_COMPARABLE and "30 rpm" in verdict.reason


@pytest.mark.parametrize("failing_first", [True, False])
def test_a_failing_case_outranks_a_missing_one(failing_first):
    # The module's rule: any failing case → NOT_REPRODUCED, before "a case that cannot be judged
    # (and no failure) → NOT_COMPARABLE". Cases in either order, so the order cannot decide.
    failing = Case("30 µm: 3.0 (paper 2.46)", False, "+22 % from the paper's 2.46")
    missing = Case("25 µm: no hold", None, "no hold at 25 µm")
    verdict = combine([failing, missing] if failing_first else [missing, failing], "no rows")
    assert verdict.outcome == NOT_REPRODUCED
    assert verdict.reason == "1 of 1 fail: +22 % from the paper's 2.46"


def test_fig12_one_speed_wrong_and_one_missing_is_not_reproduced():
    # 10 rpm read chaotic (the paper: periodic) fails; 30 rpm has no hold (cannot be judged);
    # the failure wins, as the class rule states ("unless another speed already fails").
    rows = [_motion(s, "chaotic" if s == 10.0 else w) for s, w in PAPER_FIG12_CLAIM.items() if s != 30.0]
    verdict = _verdict("fig12-motion-model", rows)
    assert verdict.outcome == NOT_REPRODUCED and "10 rpm chaotic" in verdict.reason


def test_fig12_exponent_sign_reads_chaos():
    def row(speed: float, exponent: float) -> PaperRow:
        return PaperRow("model dynamics", "Fig. 12", "largest Lyapunov exponent of the bearing subsystem", "1/s",
                        f"5000 N, {speed:.0f} rpm, 30 µm", "model", None, exponent, paper=PAPER_FIG12_CLAIM[speed])
    chaos_where_claimed = [row(s, 1.0 if w == "chaotic" else -1.0) for s, w in PAPER_FIG12_CLAIM.items()]
    assert _verdict("model-fig12-chaos", chaos_where_claimed).outcome == REPRODUCED
    never_chaotic = [row(s, -250.0) for s in PAPER_FIG12_CLAIM]
    assert _verdict("model-fig12-chaos", never_chaotic).outcome == NOT_REPRODUCED


def test_rows_of_another_section_do_not_count():
    sweep = PaperRow("sweep", "Fig. 13a", X_PEAK, "m/s²", "5000 N, 20 rpm, 30 µm", "sweep", 1.0,
                     PAPER_FIG13_PEAK_MPS2[30.0], model_variant=WITH, paper=PAPER_FIG13_PEAK_MPS2[30.0])
    assert _verdict("fig13a-peak", [sweep]).outcome == NOT_COMPARABLE

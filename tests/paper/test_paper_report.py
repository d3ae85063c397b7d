"""The multi-bag paper report on synthetic bags with known signals (analytic oracles)."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from analysis.paper_bag_factory import BagSpec, Step, plc_states, write_bag
from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.hold_signals import OrderBase
from tbm_rig_ros.paper.report import build_paper_report
from tbm_rig_ros.paper.rows import PaperRow
from tbm_rig_ros.paper.temperature import time_to_rise

SAMPLE_BAG = Path(__file__).parents[2] / "bags" / "sample" / "bag"
FS = 5000.0
X_TOPIC = "/rig/sensors/dh5980_x/accel"
AMPLITUDES = {25.0: 0.40, 30.0: 0.50, 35.0: 0.60}
VIB_STEPS = [Step(1, 0, 20, 25), Step(8, 5000, 20, 25), Step(1, 0, 0, 30), Step(8, 5000, 20, 30),
             Step(1, 0, 0, 35), Step(8, 5000, 20, 35), Step(1, 0, 0, 35)]
RELATIVE_TOL = 0.01


def _sine_per_hold(steps: list[Step], amplitude_of) -> np.ndarray:
    """A sine at 3 × the roller-pass frequency of each hold's speed, amplitude_of(step), zero elsewhere."""
    t_end = sum(s.duration_s for s in steps)
    t = np.arange(int(t_end * FS)) / FS
    x = np.zeros_like(t)
    start = 0.0
    for s in steps:
        inside = (t >= start) & (t < start + s.duration_s)
        if s.thrust_n > 0:
            f3 = 3 * OrderBase.ROLLER_PASS.frequency_hz(s.speed_rpm)
            x[inside] = amplitude_of(s) * np.sin(2 * np.pi * f3 * t[inside])
        start += s.duration_s
    return x


@pytest.fixture(scope="module")
def vibration_report(tmp_path_factory):
    root = tmp_path_factory.mktemp("vib")
    samples = _sine_per_hold(VIB_STEPS, lambda s: AMPLITUDES[s.interference_um])
    bag = write_bag(root / "vibration" / "bag", BagSpec(plc=plc_states(VIB_STEPS), accel={X_TOPIC: ("seat_x", FS, samples)}))
    return build_paper_report([bag], root / "out")


def _rows(report, figure: str, quantity_part: str, variant_part: str = "") -> list[PaperRow]:
    return [r for r in report.rows if r.figure == figure and quantity_part in r.quantity and variant_part in r.model_variant]


def test_time_to_rise_of_a_first_order_curve():
    tau, hold = 60.0, 600.0
    t = np.arange(0.0, hold + 1, 1.0)
    y = 20.0 + 8.0 * (1 - np.exp(-t / tau))
    expected = -tau * math.log(1 - 0.95 * (1 - math.exp(-hold / tau)))
    assert time_to_rise(t, y, y[-1]) == pytest.approx(expected, abs=1.0)


def test_errors_the_papers_way_and_the_usual_way():
    row = PaperRow("vibration", "Fig. 17b", "3X", "m/s²", "", "", measured=0.484, model=0.452)
    assert row.error_paper_pct == pytest.approx(7.0796, abs=1e-3)       # the paper's 7.08 %
    assert row.error_usual_pct == pytest.approx(-6.6116, abs=1e-3)
    assert row.difference == pytest.approx(-0.032)


@pytest.mark.parametrize("interference_um", sorted(AMPLITUDES))
def test_measured_3x_and_peak_of_a_known_sine(vibration_report, interference_um):
    label = f"{interference_um:.0f} µm"
    order3 = [r for r in _rows(vibration_report, "Fig. 17b", "3X, X = roller pass") if label in r.operating_point]
    peak = [r for r in _rows(vibration_report, "Fig. 13a", "peak") if label in r.operating_point]
    assert order3 and peak
    for row in order3 + peak:
        assert row.measured == pytest.approx(AMPLITUDES[interference_um], rel=RELATIVE_TOL)


def test_paper_numbers_only_in_the_paper_column(vibration_report):
    row = [r for r in _rows(vibration_report, "Fig. 13a", "peak", "with thermal") if "30 µm" in r.operating_point][0]
    assert row.paper == 2.46 and "Fig. 13a" in row.paper_ref
    assert row.model != 2.46 and row.error_paper_pct == pytest.approx(100 * (row.measured - row.model) / row.model)


def test_vibration_report_says_what_it_could_not_compare(vibration_report):
    missing = " ".join(vibration_report.not_compared)
    assert "temperature test" in missing and "speed sweep" in missing
    assert [b.roles for b in vibration_report.bags] == [("vibration",)]


def test_html_is_self_contained(vibration_report):
    page = next(p for p in vibration_report.paths if p.name == "report.html").read_text()
    assert page.count("data:image/png;base64,") == len([p for p in vibration_report.paths if p.suffix == ".png"]) > 0
    assert not re.search(r"(src|href)=[\"']?(https?:|//|figures/)", page)
    assert (vibration_report.paths[0].parent / "comparison.csv").exists()


def test_lost_blocks_are_reported(tmp_path):
    steps = VIB_STEPS[:2]
    samples = _sine_per_hold(steps, lambda s: 0.5)
    bag = write_bag(tmp_path / "lossy", BagSpec(plc=plc_states(steps), accel={X_TOPIC: ("seat_x", FS, samples)},
                                                drop_blocks=(100, 101, 150)))
    report = build_paper_report([bag], tmp_path / "out")
    gaps = [r for r in report.rows if r.quantity == f"{X_TOPIC} sequence gaps"]
    grid = [r for r in report.rows if r.quantity.startswith(f"{X_TOPIC} time-grid gaps")]
    assert gaps[0].measured == 3 and grid[0].measured == 3


# -- temperature test -----------------------------------------------------------------------------

TAU_S, HOLD_S, COOL_S = 40.0, 400.0, 100.0
RISES_K = {2000.0: 4.0, 6000.0: 9.0}


@pytest.fixture(scope="module")
def temperature_report(tmp_path_factory):
    root = tmp_path_factory.mktemp("temp")
    steps = []
    for load in RISES_K:
        steps += [Step(HOLD_S, load, 20, 30), Step(COOL_S, 0, 0, 30)]
    plc = plc_states(steps, period_s=1.0)
    probe = []
    for stamp, fields in plc:
        hold_index = int(stamp // ((HOLD_S + COOL_S) * 1e9))
        t_in = stamp / 1e9 - hold_index * (HOLD_S + COOL_S)
        rise = RISES_K[fields["thrust_setpoint_n"]] * (1 - math.exp(-t_in / TAU_S)) if fields["thrust_n"] else 0.0
        probe.append((stamp, 20.0 + rise))
    bag = write_bag(root / "temperature" / "bag", BagSpec(plc=plc, probe=probe))
    return build_paper_report([bag], root / "out")


@pytest.mark.parametrize("load", sorted(RISES_K))
def test_steady_probe_temperature_per_load(temperature_report, load):
    rows = [r for r in _rows(temperature_report, "Fig. 16", "probe vs model probe node") if f"{load:.0f} N" in r.operating_point]
    assert len(rows) == 2       # with and without interference fit
    for row in rows:
        assert row.measured == pytest.approx(20.0 + RISES_K[load], abs=1e-3)


@pytest.mark.parametrize("load", sorted(RISES_K))
def test_time_to_steady_of_the_probe(temperature_report, load):
    (row,) = [r for r in _rows(temperature_report, "Fig. 9/15", "time to") if f"{load:.0f} N" in r.operating_point]
    assert row.measured * 60 == pytest.approx(TAU_S * math.log(20), abs=1.0)
    assert row.paper is None      # a 400 s hold says nothing about the paper's 24 min


def test_temperature_summary_rows_carry_the_papers_numbers(temperature_report):
    summary = [r for r in temperature_report.rows if r.statistic is not None and "cup" in r.quantity]
    assert sorted(r.paper for r in summary) == [1.94, 2.77]
    assert all(r.measured is None and r.model is None for r in summary)
    assert "vibration test" in " ".join(temperature_report.not_compared)


@pytest.mark.parametrize("load", sorted(RISES_K))
def test_the_fit_shows_in_the_replays(temperature_report, load):
    # issue 12: the friction follows the roller loads, so the replay at 0 um is cooler than the one at 30 um
    rows = [r for r in _rows(temperature_report, "Fig. 15/16", "model with − without interference fit")
            if f"{load:.0f} N" in r.operating_point]
    assert len(rows) == 2       # at the cup and at the probe node
    for row in rows:
        assert row.model > 0.0
        assert row.paper == pytest.approx(2.77 - 1.94, abs=1e-12)   # the paper's Sec. 4 numbers
    assert not any("give the same temperatures" in f for f in temperature_report.findings)


@pytest.mark.parametrize("load", sorted(RISES_K))
def test_cup_minus_probe_rows_carry_the_papers_numbers(temperature_report, load):
    rows = [r for r in _rows(temperature_report, "Sec. 4/Fig. 16", "model cup − model probe node")
            if f"{load:.0f} N" in r.operating_point]
    assert sorted(r.paper for r in rows) == [1.94, 2.77]
    assert all(abs(r.model) < 1.94 for r in rows)


# -- speed sweep ----------------------------------------------------------------------------------

def test_sweep_of_pure_sines_is_periodic_from_data(tmp_path):
    steps = [Step(1, 0, 10, 30), Step(10, 5000, 10, 30), Step(10, 5000, 40, 30)]
    samples = _sine_per_hold(steps, lambda s: 0.3)
    bag = write_bag(tmp_path / "sweep", BagSpec(plc=plc_states(steps), accel={X_TOPIC: ("seat_x", FS, samples)}))
    report = build_paper_report([bag], tmp_path / "out")
    motion = {r.operating_point: r for r in report.rows if r.quantity.endswith("motion class")}
    assert {k: r.measured for k, r in motion.items()} == {"5000 N, 10 rpm, 30 µm": "periodic",
                                                          "5000 N, 40 rpm, 30 µm": "periodic"}
    assert {r.paper for r in motion.values()} == {"periodic"}
    points = [r for r in report.rows if "distinct Poincaré" in r.quantity]
    assert [r.measured for r in points] == [1.0, 1.0]      # a 3X sine repeats every roller pass
    order3 = [r for r in report.rows if r.section == "sweep" and "3X, X = roller pass" in r.quantity]
    assert [r.measured for r in order3] == pytest.approx([0.3, 0.3], rel=RELATIVE_TOL)


# -- bad input ------------------------------------------------------------------------------------

def test_not_a_bag(tmp_path):
    (tmp_path / "junk").mkdir()
    (tmp_path / "junk" / "notes.txt").write_text("hello")
    with pytest.raises(AnalysisError, match="cannot read bag"):
        build_paper_report([tmp_path / "junk"], tmp_path / "out")


def test_truncated_bag_is_reported_up_to_the_damage(tmp_path):
    # issue 17: a bag cut off (still being written, or killed) is analysed up to where it ends
    bag = write_bag(tmp_path / "cut", BagSpec(plc=plc_states(VIB_STEPS[:2])))
    mcap = next(bag.glob("*.mcap"))
    mcap.write_bytes(mcap.read_bytes()[: mcap.stat().st_size // 2])
    report = build_paper_report([bag], tmp_path / "out")
    (line,) = [f for f in report.findings if "read up to the damage" in f]
    assert "truncated" in line and "byte" in line


def test_missing_plc_topic(tmp_path):
    bag = write_bag(tmp_path / "noplc", BagSpec(probe=[(i * 1_000_000_000, 20.0) for i in range(10)]))
    with pytest.raises(AnalysisError, match="/rig/plc/state"):
        build_paper_report([bag], tmp_path / "out")


def test_bag_without_a_hold(tmp_path):
    bag = write_bag(tmp_path / "idle", BagSpec(plc=plc_states([Step(10, 0, 0, 30)])))
    with pytest.raises(AnalysisError, match="no hold"):
        build_paper_report([bag], tmp_path / "out")


def test_no_bag(tmp_path):
    with pytest.raises(AnalysisError, match="no bag"):
        build_paper_report([], tmp_path / "out")


# -- the committed sample bag ---------------------------------------------------------------------

def test_sample_bag_end_to_end(tmp_path):
    report = build_paper_report([SAMPLE_BAG], tmp_path / "out")
    assert [b.roles for b in report.bags] == [("vibration",)]
    assert {r.figure for r in report.rows if r.section == "vibration"} >= {"Fig. 13a", "Fig. 13b", "Fig. 17b"}
    assert (tmp_path / "out" / "report.html").stat().st_size > 10_000
    assert (tmp_path / "out" / "tables" / "comparison.csv").read_text().startswith("section,figure,quantity")


def test_deterministic_model_rows_pin_the_disagreement_with_fig12_at_30rpm():
    """The model under deterministic forcing is not chaotic at 30 rpm: its bearing exponent is the
    linearised bearing's slowest decay (the axial mode, -c_z / 2m ~ -251 1/s at 30 um), far below the
    structural modes' -zeta omega; the paper claims chaos there."""
    from tbm_rig_ros.analysis.holds import Hold
    from tbm_rig_ros.model import profile_parameters
    from tbm_rig_ros.paper.speed_sweep import deterministic_rows
    hold = Hold(0, 10_000_000_000, 5000.0, 30.0, 30.0, 3)
    cls, lyap = deterministic_rows("sweep", hold, profile_parameters("physical"))
    assert cls.model != "chaotic" and cls.paper == "chaotic"
    assert lyap.model == pytest.approx(-250.9, abs=1.0)
    assert "at half the record" in lyap.note

@pytest.fixture(scope="module")
def model_dynamics_report(tmp_path_factory):
    from tbm_rig_ros.paper.report import ModelDynamicsOptions
    tmp_path = tmp_path_factory.mktemp("model_dynamics")
    samples = _sine_per_hold(VIB_STEPS, lambda s: AMPLITUDES[s.interference_um])
    bag = write_bag(tmp_path / "bag", BagSpec(plc=plc_states(VIB_STEPS), accel={X_TOPIC: ("seat_x", FS, samples)}))
    report = build_paper_report([bag], tmp_path / "out",
                                model_dynamics=ModelDynamicsOptions(seeds=(0, 1), duration_s=5.0, workers=1))
    return report, tmp_path


def test_the_model_dynamics_section(model_dynamics_report):
    """The model's own Fig. 12/13 analysis: both sensors, both order bases, seed statistics, the bearing
    exponent with its value at half the record, and the two findings (interference, Y against X)."""
    report, tmp_path = model_dynamics_report
    rows = [r for r in report.rows if r.section == "model dynamics"]
    quantities = {r.quantity for r in rows}
    for sensor in ("seat X", "disc Y"):
        assert {f"{sensor} peak", f"{sensor} RMS", f"{sensor} 3X, X = roller pass 3.779 Hz",
                f"{sensor} 3X, X = rotation 0.3333 Hz"} <= quantities
    paper_3x = [r for r in rows if r.paper is not None and "3X, X = roller pass" in r.quantity]
    assert {r.paper for r in paper_3x} == {0.494, 0.452, 0.497} and all("mean ± 2 sd" in r.note for r in paper_3x)
    exponents = [r for r in rows if r.figure == "Fig. 12"]
    assert len(exponents) == 4 and all(r.model < -200.0 and "at 0.25 s" in r.note for r in exponents)
    assert any(f.startswith("model dynamics (physical profile): the interference fit") for f in report.findings)
    paper_tone = [r for r in rows if "paper profile" in r.model_variant and r.quantity.startswith("seat X 3X, X = roller")]
    assert len(paper_tone) == 3
    assert all("one 3 s record's chipping noise at this bin" in r.note for r in paper_tone)
    assert any(f.startswith("model dynamics (physical profile, 30 µm): seat X, X = roller pass: chipping alone")
               and "would read the paper's" in f for f in report.findings)
    assert any("the disc (Y) differs from the seat (X)" in f for f in report.findings)
    html = (tmp_path / "out" / "report.html").read_text(encoding="utf-8")
    assert "Model dynamics at the paper&#x27;s cases" in html and 'alt="model_fig12_exponent_convergence"' in html
    assert 'alt="model_paper_fig13_spectrum"' in html and 'alt="model_physical_fig13_spectrum"' in html


# The paper profile's 3X is a tone under the coherent rule (issue 26 part 6): a strict xfail while the
# one-sided floor read the 14.6 Hz mode's flank, it passes since the seed-averaged spectrum judges it.
def test_the_paper_profile_3x_is_a_tone(model_dynamics_report):
    report, _ = model_dynamics_report
    rows = [r for r in report.rows if r.section == "model dynamics" and "paper profile" in r.model_variant
            and r.quantity.startswith("seat X 3X, X = roller")]
    assert len(rows) == 3 and all("a tone" in r.note for r in rows)

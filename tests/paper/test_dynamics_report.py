"""`tbm-rig dynamics`: Fig. 12 and 13 analogues, and `--json`. What the model gives at the paper's
cases is checked against physics (the exponent is the linearised bearing's slowest decay, never
positive); the paper's own numbers sit beside them and are not asserted."""

from __future__ import annotations

import contextlib
import csv
import io
import json

import pytest

from tbm_rig_ros.cli import main
from tbm_rig_ros.paper.published import PAPER_FIG13_3X_MPS2


def _run(args: list[str]) -> tuple[int, str]:
    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer):
        code = main(args)
    return code, buffer.getvalue()


@pytest.fixture(scope="module")
def dynamics_output(tmp_path_factory):
    out = tmp_path_factory.mktemp("dynamics")
    code, text = _run(["dynamics", "--out", str(out), "--speeds", "30", "--seeds", "2", "--duration", "5",
                       "--workers", "1"])
    assert code == 0
    read = lambda name: list(csv.DictReader((out / name).open(encoding="utf-8")))  # noqa: E731
    return out, text, read("fig12_stability.csv"), read("fig13_vibration.csv"), read("fig12_grid.csv")


def test_fig12_the_bearing_exponent_has_converged_on_its_linear_decay(dynamics_output):
    _, text, stability, _, _ = dynamics_output
    (row,) = stability
    assert float(row["speed_rpm"]) == 30.0 and row["paper_claim"] == "chaotic"
    lam, half, linear = (float(row[k]) for k in ("lyapunov_per_s", "lyapunov_half_record_per_s", "linear_rate_per_s"))
    assert lam == pytest.approx(linear, rel=0.01) and lam == pytest.approx(half, rel=0.01)
    assert lam < -4 * 56.5   # the bearing's own decay, not a structural mode's -zeta omega
    assert row["verdict"] != "chaotic" and "does not reproduce the paper's claim" in text
    assert float(row["natural_to_pass_ratio"]) > 500   # quasi-static bearing


def test_the_grid_runs_over_clearance_and_load_and_finds_no_chaos(dynamics_output):
    _, _, _, _, grid = dynamics_output
    assert {(float(g["load_n"]), float(g["clearance_um"])) for g in grid} == \
        {(load, c) for load in (2000.0, 8000.0) for c in (-10.0, 0.0, 10.0, 20.0)}
    assert all(float(g["lyapunov_per_s"]) < 0.0 and g["verdict"] != "chaotic" for g in grid)
    preloaded = [float(g["lyapunov_per_s"]) for g in grid if float(g["clearance_um"]) < 0]
    loose = [float(g["lyapunov_per_s"]) for g in grid if float(g["clearance_um"]) > 0]
    assert max(loose) > min(preloaded)   # a load zone (fewer rollers) is softer: slower decay


def test_fig13_rows_carry_seed_statistics_and_both_sensors(dynamics_output):
    _, _, _, vibration, _ = dynamics_output
    assert {float(r["interference_um"]) for r in vibration} == {25.0, 30.0, 35.0}
    for r in vibration:
        assert int(r["seeds"]) == 2 and float(r["peak_sd_mps2"]) > 0.0
        assert float(r["disc_peak_mps2"]) != pytest.approx(float(r["peak_mps2"]), rel=0.05)   # Y is not X
        assert r["order3_roller_pass_is_tone"] == "False"   # physical: the 3X tone is below the chipping noise
        assert float(r["record_s"]) == 3.0 and float(r["order3_roller_pass_noise_mps2"]) > 0.0


def test_figures_written(dynamics_output):
    out, _, _, _, _ = dynamics_output
    for name in ["fig12_phase_30rpm", "fig12_bifurcation", "fig13_time", "fig13_spectrum"]:
        assert (out / f"{name}.png").stat().st_size > 10_000


def test_json_gives_exponent_class_and_orders_per_point():
    code, text = _run(["dynamics", "--json", "--profile", "paper", "--speeds", "20", "--interferences", "30",
                       "--seeds", "2", "--duration", "6", "--workers", "1"])
    assert code == 0
    data = json.loads(text)
    (point,) = data["points"]
    lyap = point["lyapunov"]
    assert lyap["record_s"] == 2 * lyap["half_record_s"] and lyap["largest_per_s"] < 0.0
    assert point["motion_class"] in ("periodic", "quasi-periodic")
    assert set(data["orders"]) == {"roller pass", "rotation"}
    seat = point["sensors"]["seat_x"]
    orders = seat["orders_mps2"]["roller pass"]
    assert [o["order"] for o in orders] == [1, 2, 3, 4, 5]
    assert orders[2]["frequency_hz"] == pytest.approx(3 * 3.779, abs=0.01)
    third = orders[2]
    assert {"tone", "coherent_mps2", "coherent_noise_mps2", "above_floors"} <= set(third)
    assert third["record_s"] == 4.0 and third["noise_mps2"] > 0.0
    assert "false-alarm rate" in data["tone_rule"]
    assert data["paper_3x_mps2"] == [min(PAPER_FIG13_3X_MPS2.values()), max(PAPER_FIG13_3X_MPS2.values())]
    assert {"peak_mps2", "rms_mps2"} <= set(point["sensors"]["disc_y"])


@pytest.mark.xfail(strict=True, raises=AssertionError, reason=(
    "Fig. 17b: the paper's 3X is a tone; the paper profile (factor 607, refitted) gives 3X 0.414 m/s² over a floor "
    "of 0.292 (20 rpm, 30 um, 2 seeds of 6 s): since issue 26 part 7 the cutterhead mode is on the rock contact at "
    "14.6 Hz (5 kN; was 18 Hz), so 4X (15.1 Hz, 2.03 m/s²) takes the resonance and the chipping lifts 3X's floor"))
def test_json_the_paper_profile_3x_is_a_tone():
    code, text = _run(["dynamics", "--json", "--profile", "paper", "--speeds", "20", "--interferences", "30",
                       "--seeds", "2", "--duration", "6", "--workers", "1"])
    assert code == 0
    third = json.loads(text)["points"][0]["sensors"]["seat_x"]["orders_mps2"]["roller pass"][2]
    # the paper profile's 3X tone: coherent over the seeds, above the floors on both sides
    assert third["tone"] and third["coherent_mps2"] > 3 * third["coherent_noise_mps2"] and third["above_floors"]
    assert third["mean"] > 2 * max(third["floor_below_mean"], third["floor_above_mean"])


@pytest.mark.parametrize("args, message", [
    (["--seeds", "1"], "--seeds 1 refused"), (["--duration", "2"], "--duration 2 refused"),
    (["--workers", "0"], "--workers 0 refused")])
def test_bad_options_are_refused(args, message, capsys):
    assert main(["dynamics", "--json", *args]) == 2
    assert message in capsys.readouterr().err

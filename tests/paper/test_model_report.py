"""`tbm-rig model`: every paper number of Section 2.1 and Figs 5–7, 9–11 appears beside the model."""

from __future__ import annotations

import contextlib
import csv
import io
import json
import re

import pytest

from tbm_rig_ros.cli import main
from tbm_rig_ros.paper.model_figures import ModelRow, references

# The paper's numbers, copied from the paper's text (not from the code under test).
PAPER_NUMBERS = [25.0, 1.0, 35.0, 1.372e9, 1.576e9, 1.375e9, 1.581e9, 1.271e9, 1.461e9, 1.045e8, 1.201e8,
                 12.94, 13.03, 13.00, 12.99, 4.32e8, 2.02e9, 39.16, 55.03, 15.87, 1.94, 2.77, 12.88, 8.73, 4.45,
                 8.61]
ROLES = {"fitted", "predicted", "chosen-to-match"}
JSON_KEYS = {"figure", "quantity", "unit", "operating_point", "physical", "paper_profile", "paper", "role", "note"}
FIG16_LOADS_N = [2000, 3000, 4000, 5000, 6000, 7000, 8000]   # Sec. 4: 2000 to 8000 N at intervals of 1000 N


def _stdout(argv: list[str]) -> str:
    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer):
        assert main(argv) == 0
    return buffer.getvalue()


@pytest.fixture(scope="module")
def model_output(tmp_path_factory):
    out = tmp_path_factory.mktemp("model")
    import contextlib
    import io
    buffer = io.StringIO()
    with contextlib.redirect_stdout(buffer):
        code = main(["model", "--out", str(out)])
    assert code == 0
    with (out / "model_table.csv").open(encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
    return out, buffer.getvalue(), rows


def test_every_paper_number_has_a_row_with_both_profiles(model_output):
    _, _, rows = model_output
    papers = [float(r["paper"]) for r in rows if r["paper"]]
    for number in PAPER_NUMBERS:
        matches = [r for r in rows if r["paper"] and abs(float(r["paper"]) - number) <= 1e-9 * abs(number) + 1e-9]
        assert matches, f"paper value {number} missing; have {papers}"
        assert all(r["physical"] and (r["paper_profile"] or r["section"] == "2.1") for r in matches)


def test_paper_profile_meets_the_issue_tolerances(model_output):
    _, _, rows = model_output
    by = {r["quantity"]: r for r in rows}
    stiffness = [q for q, r in by.items() if r["section"] in ("Fig. 5", "Fig. 6") and r["unit"] == "N/m"]
    assert len(stiffness) == 8
    for q in stiffness:
        assert abs(float(by[q]["diff_paper_profile_pct"])) < 0.5, q
    assert abs(float(by["roller temperature, 2000 N"]["paper_profile"]) - 39.16) < 1.0
    assert abs(float(by["roller temperature, 8000 N"]["paper_profile"]) - 55.03) < 1.0
    # issue 12: with the heat at the hub the fit change is 4.96 / 9.11 um, 0.5 um above the paper's; that
    # disagreement is a strict xfail in tests/model/test_thermal_paper.py::test_fit_change_level
    assert abs(float(by["fit change, 2000 N"]["paper_profile"]) - 4.45) < 0.6
    assert abs(float(by["fit change, 8000 N"]["paper_profile"]) - 8.61) < 0.6
    assert 20.0 <= float(by["rollers: 95 % of the rise, 5000 N"]["paper_profile"]) <= 24.0


def test_fitted_rows_are_marked_and_few(model_output):
    _, _, rows = model_output
    fitted = [r["quantity"] for r in rows if r["role"] == "fitted"]
    assert "inner contact stiffness, 2000 N" in fitted
    assert "inner contact stiffness, 8000 N" not in fitted
    assert "fit change, 2000 N" not in fitted and "fit change, 8000 N" not in fitted


def test_where_physics_cannot_reach_the_paper_the_output_says_why(model_output):
    _, text, rows = model_output
    by = {r["quantity"]: r for r in rows}
    assert "cannot give 25 µm" in by["required interference, 5000 N, ΔT 30 K"]["note"]
    assert "cannot give ×4.7" in by["stiffness ratio 20 µm / 5 µm"]["note"]
    assert "physics (catalogue, Fr in N) cannot give 25 µm" in text


def test_figures_are_written(model_output):
    out, _, _ = model_output
    for name in ("fig5_contact_stiffness", "fig6_outer_components", "fig7_stiffness_vs_interference",
                 "fig9_temperature_vs_time", "fig10_temperature_vs_load", "fig11_thermal_displacement"):
        assert (out / f"{name}.png").stat().st_size > 10_000
        header = (out / f"{name}.csv").read_text(encoding="utf-8").splitlines()[0]
        assert "paper profile" in header or "physical" in header


def test_fig5_csv_has_the_13_load_steps(model_output):
    out, _, _ = model_output
    lines = (out / "fig5_contact_stiffness.csv").read_text(encoding="utf-8").splitlines()
    assert [float(line.split(",")[0]) for line in lines[1:]] == [2000.0 + 500.0 * k for k in range(13)]


@pytest.fixture(scope="module")
def json_rows():
    return json.loads(_stdout(["model", "--json"]))


def test_json_lists_every_row_of_the_table_with_its_keys_and_role(json_rows, model_output):
    _, _, csv_rows = model_output
    assert [r["quantity"] for r in json_rows] == [r["quantity"] for r in csv_rows]
    for row in json_rows:
        assert JSON_KEYS <= set(row), row
        assert row["role"] in ROLES and row["physical_role"] in ROLES, row
    assert {r["role"] for r in json_rows} == ROLES


def test_json_has_the_fig16_probe_rows_with_and_without_fit_in_both_profiles(json_rows):
    for label, um in (("with", 30), ("without", 0)):
        for load in FIG16_LOADS_N:
            [row] = [r for r in json_rows if r["figure"] == "Fig. 16"
                     and r["quantity"] == f"steady probe temperature, {label} fit ({um} µm), {load} N"]
            assert isinstance(row["physical"], float) and isinstance(row["paper_profile"], float)
            assert f"{load} N" in row["operating_point"] and f"{um} µm" in row["operating_point"]
            assert 15.0 < row["physical"] < 120.0 and 15.0 < row["paper_profile"] < 120.0


def test_json_gives_the_cup_minus_probe_maxima_beside_the_papers(json_rows):
    by = {r["quantity"]: r for r in json_rows if r["figure"] == "Fig. 16"}
    assert by["max (bearing cup − probe), bearing with fit"]["paper"] == 1.94       # Sec. 4
    assert by["max (bearing cup − probe), bearing without fit"]["paper"] == 2.77    # Sec. 4
    effect = by["bearing (cup) with − without fit, largest over the loads"]
    assert effect["paper"] is None and "2.77" in effect["note"]
    for r in (by["max (bearing cup − probe), bearing with fit"], by["max (bearing cup − probe), bearing without fit"],
              effect):
        assert isinstance(r["physical"], float) and isinstance(r["paper_profile"], float)


def test_the_fit_raises_the_bearing_and_the_probe_together(json_rows):
    # Steady temperatures of a linear network with positive conductances rise at every node when any
    # heat input rises (the inverse of its conductance matrix is non-negative): the fit's effect on
    # the cup and on the probe have the same sign (both zero if the heat ignores the fit).
    by = {r["quantity"]: r for r in json_rows if r["figure"] == "Fig. 16"}
    effect = by["bearing (cup) with − without fit, largest over the loads"]
    probe_gap = {col: max(by[f"steady probe temperature, with fit (30 µm), {load} N"][col]
                          - by[f"steady probe temperature, without fit (0 µm), {load} N"][col] for load in FIG16_LOADS_N)
                 for col in ("physical", "paper_profile")}
    for col in ("physical", "paper_profile"):
        assert (effect[col] > 0) == (probe_gap[col] > 0), col


def test_roles_follow_what_was_chosen_by_looking_at_the_paper(json_rows):
    by = {r["quantity"]: r for r in json_rows}
    # Issue 12: the conductances were chosen so that the slowest time constant gives 20-24 min.
    time_row = by["rollers: 95 % of the rise, 5000 N"]
    assert time_row["role"] == "chosen-to-match" and time_row["physical_role"] == "chosen-to-match"
    # The paper profile's fit change follows from the two levers fitted on Fig. 11 and the 22 °C
    # reference: it is not a prediction.
    assert by["fit change, 2000 N"]["role"] != "predicted" and by["fit change, 8000 N"]["role"] != "predicted"
    # The paper's required interference is only reached by a route reconstructed from it.
    assert by["required interference, 5000 N, ΔT 30 K"]["role"] == "chosen-to-match"
    assert by["required interference, 5000 N, ΔT 30 K"]["physical_role"] == "predicted"
    for quantity in ("roller temperature, 2000 N", "roller temperature, 8000 N", "inner contact stiffness, 2000 N",
                     "shaft displacement increase 2000→8000 N", "cone displacement increase 2000→8000 N"):
        assert by[quantity]["role"] == "fitted", quantity


def test_a_row_refuses_an_unknown_role() -> None:
    with pytest.raises(ValueError, match="role"):
        ModelRow("Fig. 1", "q", "K", 1.0, 1.0, None, "guessed")
    with pytest.raises(ValueError, match="physical_role"):
        ModelRow("Fig. 1", "q", "K", 1.0, 1.0, None, physical_role="fitted on")
    assert ModelRow("Fig. 1", "q", "K", 1.0, 1.0, 1.0, "fitted on").role == "fitted"  # the old spelling


def test_references_read_the_figures_and_sections_a_source_names() -> None:
    assert references("fitted on Fig. 5 (inner contact at 2000 N)") == {"Fig. 5"}
    assert references("Figs 15, 16 and Sec. 3.2; 20-24 min") == {"Fig. 15", "Fig. 16", "Sec. 3.2"}
    assert references("chosen-to-match Fig. 9 / Sec. 3.2") == {"Fig. 9", "Sec. 3.2"}
    assert references("Table 1: d = 30 mm") == set()


@pytest.mark.parametrize("profile", ["physical", "paper"])
def test_provenance_lists_every_parameter_with_its_kind(profile: str) -> None:
    text = _stdout(["model", "--provenance", "--profile", profile])
    groups = dict(re.findall(r"^([a-z-]+) \((\d+)\)$", text, flags=re.MULTILINE))
    assert set(groups) <= ROLES | {"catalogue", "standard", "textbook", "measured-in-paper", "assumed", "choice"}
    total = int(re.search(r"\((\d+) parameters\)", text).group(1))
    assert sum(int(n) for n in groups.values()) == total > 40
    lines = text.splitlines()
    # Table 2 gives the mounting radius as 95-135 mm; the model takes 115 mm.
    [radius] = [line for line in lines if line.startswith("mounting_radius_m ")]
    assert "0.115" in radius and "Table 2" in radius
    assert any(re.match(r"heat\.\w+ ", line) for line in lines)
    kind_of = {}
    kind = None
    for line in lines:
        if re.match(r"^[a-z-]+ \(\d+\)$", line):
            kind = line.split(" (")[0]
        elif re.match(r"^[a-z_]+(\.[a-z_0-9]+)+ ", line):
            kind_of[line.split()[0]] = kind
    assert kind_of["geometry.bore_m"] == "measured-in-paper"
    expected = "chosen-to-match" if profile == "paper" else "textbook"
    assert kind_of["contact.stiffness_factor"] == expected


def test_the_fitted_torque_is_said_to_be_far_above_any_skf_estimate(json_rows):
    # the paper profile's load-independent torque (fitted on Fig. 10) against the physical range's 1 N·m
    from tbm_rig_ros.model.paper_profile import LOAD_INDEPENDENT_TORQUE_PAPER_N_M
    [row] = [r for r in json_rows if r["quantity"] == "roller temperature, 2000 N"]
    assert LOAD_INDEPENDENT_TORQUE_PAPER_N_M > 10.0
    assert f"{LOAD_INDEPENDENT_TORQUE_PAPER_N_M:.1f} N·m" in row["note"] and "ten times" in row["note"]

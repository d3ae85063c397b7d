"""`tbm-rig calibrate modal BAG --out structure.yaml` through the command line's main().

The bag holds the synthetic record of `analysis.test_modal` (three modes of known frequency and
damping, three tones, sensor noise), written with the project's BagWriter; the oracle is the
simulated parameters.
"""

from __future__ import annotations

import subprocess
import sys

import pytest

from analysis.paper_bag_factory import BagSpec, Step, plc_states, write_bag
from analysis.test_modal import DAMPING_TOLERANCE, FREQUENCY_TOLERANCE, TRUE_MODES, write_record_bag
from tbm_rig_ros.analysis import modal
from tbm_rig_ros.cli import calibrate, main
from tbm_rig_ros.model.provenance import Kind
from tbm_rig_ros.model.structure import RigStructure, default_structure, load_structure_file, write_structure_file

REPLACED = ("cutterhead_frame_x", "frame_lateral_y", "cutter_seat_x")   # nearest 17, 25 and 190 Hz


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    return write_record_bag(tmp_path_factory.mktemp("modal") / "bag")


def _error_line(capsys) -> str:
    err = capsys.readouterr().err
    assert err.startswith("tbm-rig calibrate: ") and len(err.strip().splitlines()) == 1, err
    return err


def test_calibrate_modal_writes_the_identified_modes_into_a_structure_file(bag, tmp_path, capsys):
    out = tmp_path / "structure.yaml"
    assert main(["calibrate", "modal", str(bag), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "modal identification (FDD/EFDD)" in printed and f"wrote {out}" in printed
    rows = {line.split()[3]: line.split() for line in printed.splitlines() if line.split()[3:4] and
            line.split()[3] in REPLACED}
    assert rows["cutterhead_frame_x"][4:] == ["14.6", "0.0500"]   # the base's previous values (18 before issue 26 part 7)
    assert sum("tone" in line for line in printed.splitlines()) == 3
    structure = load_structure_file(out)
    base = default_structure()
    for name, true in zip(REPLACED, TRUE_MODES):
        mode = structure.mode(name)
        assert mode.natural_frequency_hz == pytest.approx(true.frequency_hz, rel=FREQUENCY_TOLERANCE)
        assert mode.damping_ratio == pytest.approx(true.damping_ratio, rel=DAMPING_TOLERANCE)
        assert mode.modal_mass_kg == base.mode(name).modal_mass_kg
        assert mode.provenance["damping_ratio"].kind is Kind.CHOSEN_TO_MATCH
        assert str(bag) in mode.provenance["natural_frequency_hz"].source
        assert float(rows[name][0]) == pytest.approx(mode.natural_frequency_hz, rel=1e-3)
    assert structure.mode("cutter_disc_y") == base.mode("cutter_disc_y")     # not seen: unchanged
    assert "output-only identification gives no modal mass" in structure.provenance


def test_the_band_and_max_modes_are_passed_on(bag, tmp_path, capsys):
    out = tmp_path / "s.yaml"
    assert main(["calibrate", "modal", str(bag), "--out", str(out), "--band", "100", "400", "--max-modes", "1"]) == 0
    assert "band 100-400 Hz" in capsys.readouterr().out
    structure = load_structure_file(out)
    assert structure.mode("cutter_seat_x").natural_frequency_hz == pytest.approx(190.0, rel=FREQUENCY_TOLERANCE)
    assert structure.mode("cutterhead_frame_x") == default_structure().mode("cutterhead_frame_x")


def test_a_base_structure_file_is_the_one_updated(bag, tmp_path, capsys):
    base = default_structure()
    only = RigStructure(modes=(base.mode("cutter_seat_x"),), provenance="one mode")
    base_file = write_structure_file(only, tmp_path / "base.yaml")
    out = tmp_path / "s.yaml"
    assert main(["calibrate", "modal", str(bag), "--out", str(out), "--base-structure", str(base_file)]) == 0
    captured = capsys.readouterr()
    assert "(no base mode)" in captured.out
    assert captured.err.count("matches no base mode") == 2                  # 17 and 25 Hz, not written
    assert [m.name for m in load_structure_file(out).modes] == ["cutter_seat_x"]


def test_a_bag_without_accelerometer_data_is_refused(tmp_path, capsys):
    bag = write_bag(tmp_path / "plc_only", BagSpec(plc=plc_states([Step(5, 0, 20)], 1.0)))
    out = tmp_path / "s.yaml"
    assert main(["calibrate", "modal", str(bag), "--out", str(out)]) == 2              # a bag it cannot use
    err = _error_line(capsys)
    assert f"bag {bag} holds no accelerometer data" in err
    assert "accelerometer topics (tbm_rig_msgs/msg/AccelBlock)" in err
    assert not out.exists()


@pytest.mark.parametrize("arguments, message", [
    (["--band", "500", "3"], "band_hz must satisfy 0 < low < high, got low=500 Hz, high=3 Hz"),
    (["--band", "20", "20"], "band_hz must satisfy 0 < low < high, got low=20 Hz, high=20 Hz"),
    (["--band", "-5", "100"], "band_hz must satisfy 0 < low < high, got low=-5 Hz"),
    (["--max-modes", "0"], "max_modes must be an integer >= 1, got 0"),
    (["--max-modes", "-2"], "max_modes must be an integer >= 1, got -2"),
])
def test_bad_arguments_are_refused_before_the_bag_is_read(arguments, message, tmp_path, capsys):
    missing = tmp_path / "no_such_bag"
    assert main(["calibrate", "modal", str(missing), "--out", str(tmp_path / "s.yaml"), *arguments]) == 2
    err = _error_line(capsys)
    assert message in err and str(missing) not in err


def test_a_missing_bag_and_a_bad_base_file_are_refused_in_one_line(bag, tmp_path, capsys):
    assert main(["calibrate", "modal", str(tmp_path / "nothing"), "--out", str(tmp_path / "s.yaml")]) == 2
    assert "nothing" in _error_line(capsys)
    bad = tmp_path / "bad.yaml"
    bad.write_text("modes: []\n")
    assert main(["calibrate", "modal", str(bag), "--out", str(tmp_path / "s.yaml"), "--base-structure", str(bad)]) == 2
    assert "'modes' must be a non-empty list" in _error_line(capsys)


def test_calibrate_lists_its_subcommands(capsys):
    assert main(["calibrate"]) == 2
    assert "{thermal,modal,clearance}" in capsys.readouterr().out


def test_the_help_states_the_analysis_defaults():
    assert calibrate.BAND_HZ_HELP == " ".join(f"{b:g}" for b in modal.DEFAULT_BAND_HZ)
    assert calibrate.MAX_MODES_HELP == str(modal.DEFAULT_MAX_MODES)
    done = subprocess.run([sys.executable, "-m", "tbm_rig_ros.cli", "calibrate", "modal", "--help"],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("usage: tbm-rig calibrate modal") and "--base-structure" in done.stdout

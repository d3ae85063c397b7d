"""The rig structure: its file, its checks and its filter against the single-DOF accelerance."""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml

from tbm_rig_ros.model.provenance import Kind
from tbm_rig_ros.model.structure import (DEFAULT_STRUCTURE_FILE, NUMBER_FIELDS, RigMode, RigStructure,
                                         StructureFileError, default_structure, load_structure_file,
                                         parse_structure, write_structure_file)
from tbm_rig_ros.model.vibration import StructureFilter

FS = 20000.0


def _raw() -> dict:
    return yaml.safe_load(DEFAULT_STRUCTURE_FILE.read_text(encoding="utf-8"))


def test_the_packaged_structure_is_assumed_data_with_a_provenance_for_every_number():
    structure = default_structure()
    assert [m.name for m in structure.modes] == ["cutterhead_frame_x", "frame_lateral_y", "cutter_seat_x",
                                                  "cutter_disc_y"]
    assert {m.role for m in structure.modes} == {"rig", "local"}
    for mode in structure.modes:
        assert set(mode.provenance) == set(NUMBER_FIELDS)
        assert all(p.kind is Kind.ASSUMED and p.source.strip() for p in mode.provenance.values())
    rig_modes = [m.natural_frequency_hz for m in structure.modes if m.role == "rig"]
    assert all(10.0 <= f <= 30.0 for f in rig_modes)   # the cutterhead / frame band
    assert structure.bearing_path_factor == 1.0


def test_write_and_load_round_trip(tmp_path):
    structure = default_structure()
    again = load_structure_file(write_structure_file(structure, tmp_path / "s.yaml"))
    assert again == structure
    assert [m.provenance for m in again.modes] == [m.provenance for m in structure.modes]


def test_a_number_may_carry_its_own_provenance():
    raw = _raw()
    raw["modes"][0]["damping_ratio"] = {"value": 0.031, "kind": "chosen-to-match", "source": "identified"}
    mode = parse_structure(raw).modes[0]
    assert mode.damping_ratio == 0.031
    assert mode.provenance["damping_ratio"].kind is Kind.CHOSEN_TO_MATCH
    assert mode.provenance["modal_mass_kg"].kind is Kind.ASSUMED


def test_a_mode_carries_its_plausible_ranges_and_why():
    mode = load_structure_file(DEFAULT_STRUCTURE_FILE).mode("cutter_seat_x")
    prov = mode.provenance["natural_frequency_hz"]
    assert prov.plausible == (100.0, 300.0) and "100-300 Hz" in prov.why


@pytest.mark.parametrize("edit, match", [
    (lambda r: r["modes"][0].update(natural_frequency_hz=-3.0), r"natural_frequency_hz=-3.0 refused: allowed 0.5-10000"),
    (lambda r: r["modes"][0].update(damping_ratio="low"), r"damping_ratio must be a number, got 'low'"),
    (lambda r: r["modes"][0].update(role="frame"), r"role 'frame' refused: allowed \['rig', 'local'\]"),
    (lambda r: r["modes"][0].update(kind="guessed"), r"kind 'guessed' refused"),
    (lambda r: r["modes"][0].update(colour="red"), r"unknown fields \['colour'\]"),
    (lambda r: r["modes"][0].pop("seat_x"), r"missing fields \['seat_x'\]"),
    (lambda r: r["modes"][1].update(name=r["modes"][0]["name"]), r"mode names must be unique"),
    (lambda r: r.update(bearing_path_factor=0.0), r"bearing_path_factor=0.0 refused"),
    (lambda r: r.update(modes=[]), r"'modes' must be a non-empty list"),
    (lambda r: r.update(extra=1), r"unknown top-level keys \['extra'\]"),
    (lambda r: r["modes"][0].update(plausible={"damping_ratio": [0.2, 0.3]}, why="x"),
     r"plausible damping_ratio=\[0.2, 0.3\] refused: allowed \[low, high\] around its value 0.05"),
    (lambda r: r["modes"][0].update(plausible={"damping_ratio": [0.01, 0.1]}, why=""),
     r"plausible ranges need a why"),
])
def test_a_bad_file_is_refused_naming_the_value(tmp_path, edit, match):
    raw = _raw()
    edit(raw)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(raw), encoding="utf-8")
    with pytest.raises(StructureFileError, match=match) as info:
        load_structure_file(path)
    assert str(path) in str(info.value)


def test_an_unreadable_file_is_a_clear_error(tmp_path):
    with pytest.raises(StructureFileError, match="cannot read the structure file"):
        load_structure_file(tmp_path / "missing.yaml")
    (tmp_path / "x.yaml").write_text("modes: [", encoding="utf-8")
    with pytest.raises(StructureFileError, match="cannot read the structure file"):
        load_structure_file(tmp_path / "x.yaml")


def _steady_amplitude(signal: np.ndarray, f_hz: float) -> float:
    """Amplitude of the f_hz line over the last whole second (an integer number of periods)."""
    tail = signal[-int(FS):]
    t = np.arange(tail.size) / FS
    return float(2.0 * abs(np.mean(tail * np.exp(-2j * math.pi * f_hz * t))))


def test_the_filter_is_the_sum_of_single_dof_accelerances():
    modes = (RigMode("a", "rig", 18.0, 0.05, 600.0, 1.0, 0.1, 1.0, 0.2),
             RigMode("b", "local", 180.0, 0.05, 50.0, 1.0, 0.2, 1.0, 0.3))
    f_hz, force_n = 12.0, 40.0   # a whole number of periods per second (no leakage)
    t = np.arange(int(6 * FS)) / FS
    fx = force_n * np.sin(2 * math.pi * f_hz * t)
    seat, disc = StructureFilter(RigStructure(modes), FS)(fx, np.zeros_like(fx))

    def accelerance(m: RigMode) -> complex:   # textbook: -w^2 / (m (wn^2 - w^2 + 2 j zeta wn w))
        w, wn = 2 * math.pi * f_hz, 2 * math.pi * m.natural_frequency_hz
        return -w * w / (m.modal_mass_kg * (wn * wn - w * w + 2j * m.damping_ratio * wn * w))
    expected_seat = abs(sum(m.load_x * m.seat_x * accelerance(m) for m in modes)) * force_n
    expected_disc = abs(sum(m.load_x * m.disc_y * accelerance(m) for m in modes)) * force_n
    assert _steady_amplitude(seat, f_hz) == pytest.approx(expected_seat, rel=2e-3)
    assert _steady_amplitude(disc, f_hz) == pytest.approx(expected_disc, rel=2e-3)


def test_the_rolling_force_reaches_the_disc_through_load_y():
    modes = (RigMode("lateral", "rig", 24.0, 0.05, 500.0, 0.0, 1.0, 0.0, 1.0),)
    t = np.arange(int(4 * FS)) / FS
    fy = 10.0 * np.sin(2 * math.pi * 20.0 * t)
    seat, disc = StructureFilter(RigStructure(modes), FS)(np.zeros_like(fy), fy)
    assert not seat.any() and _steady_amplitude(disc, 20.0) > 0.01

"""analysis.modal: FDD/EFDD identification of modes whose parameters the test sets.

The record is built here, not by the code under test: three modes (17 Hz zeta 0.05, 25 Hz zeta
0.04, 190 Hz zeta 0.05) with distinct load and sensor shapes, each a `model.vibration.ModeFilter`
(exact first-order-hold discretisation) at 20 kHz, driven by two independent white random forces
(normal and rolling), plus three pure tones (7.56, 11.34 and 22.68 Hz, the last inside the 25 Hz
mode's bell) and 5 % white sensor noise, 240 s. The oracle is those parameters: frequencies within
5 %, damping ratios within 30 %, the tones reported as tones and never as modes.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import pytest

from analysis.paper_bag_factory import BagSpec, Step, plc_states, write_bag
from tbm_rig_ros.analysis import modal
from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.recorded import AccelSeries
from tbm_rig_ros.contract import accel_topic
from tbm_rig_ros.model.provenance import Kind
from tbm_rig_ros.model.structure import default_structure, load_structure_file, write_structure_file
from tbm_rig_ros.model.vibration import ModeFilter, StructuralMode

RATE_HZ = 20000.0
RECORD_S = 240.0
SEAT, DISC = accel_topic("dh5980_x"), accel_topic("dh5980_y")


@dataclass(frozen=True)
class TrueMode:
    frequency_hz: float
    damping_ratio: float
    modal_mass_kg: float
    load: tuple[float, float]     # share of the normal and the rolling force
    shape: tuple[float, float]    # seen by the seat (X) and the disc (Y) sensor


TRUE_MODES = (TrueMode(17.0, 0.05, 600.0, (1.0, 0.1), (1.0, 0.2)),
              TrueMode(25.0, 0.04, 500.0, (0.1, 1.0), (0.2, 1.0)),
              TrueMode(190.0, 0.05, 50.0, (1.0, 0.2), (1.0, -0.5)))
TONES = ((7.56, 0.02), (11.34, 0.03), (22.68, 0.15))   # (Hz, amplitude m/s^2 at the seat)
FREQUENCY_TOLERANCE, DAMPING_TOLERANCE = 0.05, 0.30


@functools.lru_cache(maxsize=None)
def synthetic_record(record_s: float = RECORD_S, seed: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """(seat X, disc Y) accelerations (m/s^2) at RATE_HZ; read-only, shared by the tests."""
    rng = np.random.default_rng(seed)
    n = int(record_s * RATE_HZ)
    normal_n, rolling_n = rng.normal(0.0, 1000.0, n), rng.normal(0.0, 700.0, n)
    seat, disc = np.zeros(n), np.zeros(n)
    for m in TRUE_MODES:
        q = ModeFilter(StructuralMode(m.frequency_hz, m.damping_ratio, m.modal_mass_kg), RATE_HZ)(
            m.load[0] * normal_n + m.load[1] * rolling_n)
        seat += m.shape[0] * q
        disc += m.shape[1] * q
    t_s = np.arange(n) / RATE_HZ
    for f_hz, amplitude in TONES:
        seat += amplitude * np.sin(2 * np.pi * f_hz * t_s + 0.3)
        disc += 0.7 * amplitude * np.sin(2 * np.pi * f_hz * t_s + 1.1)
    seat += rng.normal(0.0, 0.05 * seat.std(), n)
    disc += rng.normal(0.0, 0.05 * disc.std(), n)
    for x in (seat, disc):
        x.flags.writeable = False
    return seat, disc


def recovery_errors(found: modal.ModalIdentification) -> list[tuple[float, float]]:
    """(relative frequency error, relative damping error) of the identified mode nearest each true one."""
    errors = []
    for m in TRUE_MODES:
        near = min(found.modes, key=lambda i: abs(i.frequency_hz - m.frequency_hz))
        errors.append((near.frequency_hz / m.frequency_hz - 1.0, near.damping_ratio / m.damping_ratio - 1.0))
    return errors


def assert_recovered(found: modal.ModalIdentification) -> None:
    assert len(found.modes) == len(TRUE_MODES), [m.frequency_hz for m in found.modes]
    for m, (df, dz) in zip(TRUE_MODES, recovery_errors(found)):
        assert abs(df) < FREQUENCY_TOLERANCE and abs(dz) < DAMPING_TOLERANCE, (m, df, dz)


def write_record_bag(path, drop_blocks=()):
    seat, disc = synthetic_record()
    return write_bag(path, BagSpec(accel={SEAT: ("seat_x", RATE_HZ, seat), DISC: ("disc_y", RATE_HZ, disc)},
                                   drop_blocks=drop_blocks))


@pytest.fixture(scope="module")
def identified():
    seat, disc = synthetic_record()
    return modal.identify_modes({"seat_x": seat, "disc_y": disc}, RATE_HZ)


def test_the_simulated_modes_are_recovered(identified):
    assert_recovered(identified)
    assert [m.channels for m in identified.modes] == [("seat_x", "disc_y")] * 3
    assert identified.analysis_rate_hz == 2000.0 and identified.resolution_hz == pytest.approx(0.1)
    assert identified.record_s == pytest.approx(RECORD_S)


def test_the_mode_shapes_are_the_simulated_ones(identified):
    for m, found in zip(TRUE_MODES, identified.modes):
        shape = np.array(found.shape)
        mac = abs(shape @ np.array(m.shape)) ** 2 / (np.linalg.norm(shape) ** 2 * np.linalg.norm(m.shape) ** 2)
        assert mac > 0.95, (m, found.shape)
        assert abs(np.linalg.norm(shape) - 1.0) < 1e-9


def test_the_tones_are_rejected_and_never_taken_as_modes(identified):
    for f_hz, _ in TONES:
        assert all(abs(m.frequency_hz - f_hz) > 0.5 for m in identified.modes), f_hz
        assert min(abs(t - f_hz) for t in identified.tones_hz) < 0.02, (f_hz, identified.tones_hz)
    assert all(p.half_power_width_hz < modal.TONE_MAX_WIDTH_BINS * identified.resolution_hz
               for p in identified.rejected if p.reason == "tone")


def test_a_mode_is_wider_than_the_tone_rule(identified):
    for found in identified.modes:
        assert found.half_power_width_hz > 2 * modal.TONE_MAX_WIDTH_BINS * identified.resolution_hz
        assert found.extrema_fitted >= modal.MIN_EXTREMA


def test_one_channel_finds_the_modes_it_sees():
    seat, disc = synthetic_record()
    found = modal.identify_modes({"seat_x": seat}, RATE_HZ)
    frequencies = [m.frequency_hz for m in found.modes]
    assert len(frequencies) == 2, frequencies          # the seat sees the 25 Hz mode at 0.2 only
    for true, f in zip((TRUE_MODES[0], TRUE_MODES[2]), frequencies):
        assert f == pytest.approx(true.frequency_hz, rel=FREQUENCY_TOLERANCE)
    assert found.modes[0].shape == (1.0 + 0j,)


def test_max_modes_keeps_the_most_prominent(identified):
    seat, disc = synthetic_record()
    found = modal.identify_modes({"seat_x": seat, "disc_y": disc}, RATE_HZ, max_modes=1)
    best = max(identified.modes, key=lambda m: m.prominence_db)
    assert [m.peak_frequency_hz for m in found.modes] == [best.peak_frequency_hz]


def test_the_band_limits_the_search():
    seat, disc = synthetic_record()
    found = modal.identify_modes({"seat_x": seat, "disc_y": disc}, RATE_HZ, band_hz=(100.0, 400.0))
    assert [round(m.frequency_hz) for m in found.modes] == [190]
    assert found.rejected == ()


def test_the_same_through_a_bag_over_its_longest_contiguous_span(tmp_path):
    # Block 4000 of 4800 (50 ms each) lost on both channels: the first 200 s are the longest span.
    bag = write_record_bag(tmp_path / "bag", drop_blocks=(4000,))
    found = modal.identify_from_bag(bag)
    assert found.record_s == pytest.approx(200.0)
    assert found.channels == ("seat_x", "disc_y") and found.source == str(bag)
    assert_recovered(found)


def _series(topic, mount, stamps_s, size=100, rate_hz=1000.0, start=0.0):
    stamps = np.array([round(s * 1e9) for s in stamps_s], dtype=np.int64)
    samples = start + np.arange(stamps.size * size, dtype=float)
    return AccelSeries(topic, topic, mount, rate_hz, stamps, np.arange(1, stamps.size + 1),
                       np.full(stamps.size, size), samples)


def test_the_channels_are_cut_to_their_longest_common_contiguous_span():
    # X: blocks 0-0.9 s and 1.1-2.0 s (one lost); Y: 0.3-2.0 s. Common: 1.1-2.0 s (0.3-0.9 is shorter).
    x = _series(SEAT, "seat_x", [0.1 * k for k in range(20) if k != 10])
    y = _series(DISC, "disc_y", [0.1 * k for k in range(3, 20)], start=1e6)
    channels, rate_hz = modal.bag_channels({SEAT: x, DISC: y})
    assert rate_hz == 1000.0 and list(channels) == ["seat_x", "disc_y"]
    assert channels["seat_x"].size == channels["disc_y"].size == 900
    assert channels["seat_x"][0] == 1000.0            # sample 1.1 s of X: block 11 (from 0), the 11th kept
    assert channels["disc_y"][0] == 1e6 + 800.0       # sample 1.1 s of Y, which starts at 0.3 s


def test_channels_that_never_overlap_are_refused():
    x = _series(SEAT, "seat_x", [0.1 * k for k in range(5)])
    y = _series(DISC, "disc_y", [1.0 + 0.1 * k for k in range(5)])
    with pytest.raises(AnalysisError, match="share no contiguous span of samples"):
        modal.bag_channels({SEAT: x, DISC: y})


def test_different_sample_rates_are_refused():
    x = _series(SEAT, "seat_x", [0.1 * k for k in range(5)])
    y = _series(DISC, "disc_y", [0.1 * k for k in range(5)], rate_hz=2000.0, size=200)
    with pytest.raises(AnalysisError, match=r"sample rates differ: .*dh5980_x/accel': 1000\.0.*2000\.0"):
        modal.bag_channels({SEAT: x, DISC: y})


def test_a_bag_without_accelerometer_data_is_refused(tmp_path):
    bag = write_bag(tmp_path / "plc_only", BagSpec(plc=plc_states([Step(5, 0, 20)], 1.0)))
    with pytest.raises(AnalysisError) as err:
        modal.identify_from_bag(bag)
    assert f"bag {bag} holds no accelerometer data" in str(err.value)
    assert "accelerometer topics (tbm_rig_msgs/msg/AccelBlock)" in str(err.value)


def test_a_record_too_short_for_the_resolution_is_refused():
    seat, _ = synthetic_record()
    with pytest.raises(AnalysisError, match=r"record of 30\.0 s is too short for a resolution of 0\.1 Hz: "
                                            r"the minimum is 55\.0 s"):
        modal.identify_modes({"seat_x": seat[:int(30 * RATE_HZ)]}, RATE_HZ)
    assert modal.minimum_record_s(0.1) == pytest.approx(55.0)


@pytest.mark.parametrize("options, message", [
    ({"band_hz": (500.0, 3.0)}, "band_hz must satisfy 0 < low < high, got low=500 Hz, high=3 Hz"),
    ({"band_hz": (50.0, 50.0)}, "band_hz must satisfy 0 < low < high, got low=50 Hz, high=50 Hz"),
    ({"band_hz": (-5.0, 100.0)}, "band_hz must satisfy 0 < low < high, got low=-5 Hz"),
    ({"band_hz": (3.0,)}, "band_hz must be two finite frequencies (low, high) in Hz, got (3.0,)"),
    ({"band_hz": (3.0, math.inf)}, "band_hz must be two finite frequencies"),
    ({"max_modes": 0}, "max_modes must be an integer >= 1, got 0"),
    ({"max_modes": 2.5}, "max_modes must be an integer >= 1, got 2.5"),
    ({"resolution_hz": 0.0}, "resolution_hz must be a frequency > 0 Hz, got 0.0"),
    ({"resolution_hz": 50.0}, "resolution_hz=50 is too coarse for the band 3-500 Hz"),
])
def test_bad_options_are_refused_naming_the_value(options, message):
    with pytest.raises(AnalysisError) as err:
        modal.check_options(**options)
    assert message in str(err.value)


def test_a_band_above_the_sample_rate_is_refused():
    seat, _ = synthetic_record()
    with pytest.raises(AnalysisError, match="band upper edge 500 Hz refused at a sample rate of 1000 Hz"):
        modal.identify_modes({"x": seat[:60_000]}, 1000.0)


def test_channels_of_different_lengths_are_refused():
    with pytest.raises(AnalysisError, match="channels must be 1-D arrays of one length"):
        modal.identify_modes({"a": np.zeros(10), "b": np.zeros(11)}, 1000.0)


def _mode(frequency_hz, damping_ratio=0.03):
    return modal.IdentifiedMode(frequency_hz, damping_ratio, frequency_hz, ("seat_x",), (1 + 0j,), 5.0, 1.0, 10.0, 8)


def test_each_base_mode_is_replaced_at_most_once_by_the_nearest():
    base = default_structure()          # 14.6 (the rock-contact mode's file value, 5 kN), 24, 180, 320 Hz
    matching = modal.match_modes([_mode(17.9), _mode(18.2), _mode(60.0), _mode(330.0)], base)
    pairs = [(m.identified.frequency_hz, m.base.name) for m in matching.matches]
    # 17.9 is nearer 14.6 Hz than 18.2 is (|ln(17.9/14.6)| = 0.204 < |ln(18.2/14.6)| = 0.220): 18.2 takes the
    # next free base mode within x1.5, 24 Hz (x1.32). (Issue 26 part 7: the base was 18 Hz.)
    assert pairs == [(17.9, "cutterhead_frame_x"), (18.2, "frame_lateral_y"), (330.0, "cutter_disc_y")]
    assert [m.frequency_hz for m in matching.unmatched] == [60.0]       # 2.5x from 24 Hz, 3x from 180 Hz


def test_the_structure_takes_the_identified_frequency_and_damping_only(identified, tmp_path):
    base = default_structure()
    structure = modal.structure_from_identification(identified, base, "rig.bag")
    by_name = {m.name: m for m in structure.modes}
    expected = dict(zip(("cutterhead_frame_x", "frame_lateral_y", "cutter_seat_x"), identified.modes))
    for old in base.modes:
        new = by_name[old.name]
        assert (new.modal_mass_kg, new.load_x, new.load_y, new.seat_x, new.disc_y, new.role) == \
            (old.modal_mass_kg, old.load_x, old.load_y, old.seat_x, old.disc_y, old.role)
        assert new.provenance["modal_mass_kg"] == old.provenance["modal_mass_kg"]
        if old.name not in expected:
            assert new == old and new.provenance == old.provenance
            continue
        assert (new.natural_frequency_hz, new.damping_ratio) == \
            (expected[old.name].frequency_hz, expected[old.name].damping_ratio)
        assert not new.follows_rock_contact      # the record's frequency, at every load
        for name in ("natural_frequency_hz", "damping_ratio"):
            assert new.provenance[name].kind is Kind.CHOSEN_TO_MATCH
            assert new.provenance[name].source.startswith("identified by FDD/EFDD from rig.bag, 240 s")
    assert "output-only identification gives no modal mass" in structure.provenance
    path = write_structure_file(structure, tmp_path / "structure.yaml")
    loaded = load_structure_file(path)
    assert loaded == structure
    assert loaded.mode("cutter_seat_x").provenance["damping_ratio"].kind is Kind.CHOSEN_TO_MATCH
    assert loaded.mode("cutter_seat_x").provenance["modal_mass_kg"].kind is Kind.ASSUMED


def test_an_identified_mode_matching_no_base_mode_is_not_written():
    found = modal.ModalIdentification((_mode(60.0),), (), ("seat_x",), 20000.0, 2000.0, 100.0, 0.1, (3.0, 500.0), 19)
    structure = modal.structure_from_identification(found, default_structure(), "b")
    assert structure.modes == default_structure().modes
    assert "natural frequencies and damping ratios of none identified" in structure.provenance


def test_an_identified_value_outside_the_structure_range_is_refused():
    found = modal.ModalIdentification((_mode(18.0, 0.95),), (), ("seat_x",), 20000.0, 2000.0, 100.0, 0.1,
                                      (3.0, 500.0), 19)
    with pytest.raises(AnalysisError, match="identified at 18.000 Hz cannot replace base mode 'cutterhead_frame_x'"):
        modal.structure_from_identification(found, default_structure(), "b")


def test_the_table_names_the_replaced_modes_and_their_previous_values(identified):
    base = default_structure()
    text = modal.identification_text(identified, modal.match_modes(identified.modes, base))
    lines = text.splitlines()
    assert "240.0 s of seat_x, disc_y at 20000 Hz" in lines[0]
    assert lines[1].split() == ["f", "Hz", "zeta", "bell", "Hz", "replaces", "was", "f", "Hz", "was", "zeta"]
    assert lines[2].split()[3:] == ["cutterhead_frame_x", "14.6", "0.0500"]   # was 18 (issue 26 part 7)
    assert sum("tone" in line for line in lines) == 3

"""A programme's `faults:` (`plc.faults`): parsed, checked naming fault, field, range and value."""

from __future__ import annotations

from pathlib import Path

import pytest

from tbm_rig_ros.plc import Fault, FaultKind, PlcInputError, load_program, parse_program
from tbm_rig_ros.plc.faults import fault_as_dict, parse_fault

PROGRAM = """
name: rehearsal
sensors: [dh5980_x, thermo_body]
steps:
  - {name: up, thrust_n: 0, speed_rpm: 20, duration_s: 5}
  - {name: cut, thrust_n: 5000, speed_rpm: 20, clamp_mpa: 10, duration_s: 60}
faults:
"""
PROGRAMS = Path(__file__).resolve().parents[2] / "tbm_rig_ros" / "programs"


def _with(*faults: str):
    return parse_program(PROGRAM + "".join(f"  - {f}\n" for f in faults))


def test_every_kind_is_parsed_and_survives_as_dict():
    program = _with("{kind: dropout, target: dh5980_x, at_s: 10, duration_s: 2}",
                    "{kind: stuck, target: dh5980_x, at_s: 12, duration_s: 1}",
                    "{kind: nan, target: thermo_body, at_s: 20, duration_s: 1.5}",
                    "{kind: spike, target: bearing_sim, at_s: 30, duration_s: 0.01, magnitude: -40}",
                    "{kind: clock_skew, target: dh5980_x, at_s: 40, duration_s: 10, offset_s: 0.25, skew_ppm: 50}",
                    "{kind: silent, target: thermo_body, at_s: 50, duration_s: 5}")
    assert [f.kind for f in program.faults] == list(FaultKind)
    assert program.faults[2] == Fault(FaultKind.NAN, "thermo_body", 20 * 10**9, 1_500_000_000)
    assert program.faults[4].offset_ns == 250_000_000 and program.faults[4].skew_ppm == 50.0
    assert parse_program(program.as_dict()) == program


def test_a_programme_without_faults_has_none_and_its_dict_has_no_key():
    program = parse_program(PROGRAM.replace("faults:\n", ""))
    assert program.faults == () and "faults" not in program.as_dict()


@pytest.mark.parametrize("path", sorted(PROGRAMS.rglob("*.yaml")), ids=lambda p: p.name)
def test_the_packaged_programmes_still_load(path):
    assert load_program(path).faults == ()


@pytest.mark.parametrize("fault, message", [
    ("{kind: melt, target: dh5980_x, at_s: 1, duration_s: 1}", "fault 0: kind='melt' refused: allowed ['dropout'"),
    ("{kind: silent, target: dh5980_x, at_s: 1, duration_s: 1}",
     "fault 0: silent on dh5980_x: target='dh5980_x' refused: allowed ['thermo_body']"),
    ("{kind: nan, target: dh5980_y, at_s: 1, duration_s: 1}",
     "fault 0 (nan on dh5980_y): target='dh5980_y' is not among the programme's sensors ['dh5980_x', 'thermo_body']"),
    ("{kind: nan, target: dh5980_x, at_s: 60, duration_s: 10}",
     "at_s + duration_s = 70 s refused: allowed up to the programme's end, 65 s"),
    ("{kind: nan, target: dh5980_x, at_s: -1, duration_s: 1}", "fault 0: at_s=-1 s refused: allowed 0–"),
    ("{kind: nan, target: dh5980_x, at_s: 1, duration_s: 0}", "duration_s=0 s refused: allowed > 0 and ≤ 3600 s"),
    ("{kind: spike, target: dh5980_x, at_s: 1, duration_s: 1}", "spike on dh5980_x: magnitude=0 refused"),
    ("{kind: spike, target: dh5980_x, at_s: 1, duration_s: 1, magnitude: 2000}",
     "magnitude=2000 refused: allowed a finite value, 0 < |magnitude| ≤ 1000"),
    ("{kind: nan, target: dh5980_x, at_s: 1, duration_s: 1, magnitude: 3}", "magnitude=3 refused: allowed 0 (spike only)"),
    ("{kind: clock_skew, target: dh5980_x, at_s: 1, duration_s: 1}", "a clock skew needs one of them non-zero"),
    ("{kind: clock_skew, target: dh5980_x, at_s: 1, duration_s: 1, skew_ppm: 5000}",
     "skew_ppm=5000 refused: allowed −1000…1000 ppm"),
    ("{kind: stuck, target: dh5980_x, at_s: 1, duration_s: 1, offset_s: 1}", "offset_ns=1000000000 refused: allowed 0"),
    ("{kind: nan, target: dh5980_x, at_s: .nan, duration_s: 1}", "at_s=nan refused: not a finite number"),
    ("{kind: nan, target: dh5980_x, duration_s: 1}", "fault 0: missing field 'at_s'"),
    ("{kind: nan, target: dh5980_x, at_s: 1, duration_s: 1, when: now}", "unknown field(s) ['when']"),
    ("[nan, dh5980_x]", "fault 0: expected a mapping"),
])
def test_a_bad_fault_is_refused_naming_fault_field_range_and_value(fault, message):
    with pytest.raises(PlcInputError) as info:
        _with(fault)
    assert message in str(info.value)


def test_faults_must_be_a_list():
    with pytest.raises(PlcInputError, match="faults=.* must be a list"):
        parse_program(PROGRAM + "  {kind: nan}\n")


def test_a_fault_built_in_code_is_checked_too():
    with pytest.raises(PlcInputError, match=r"duration_ns=0 refused: allowed an int 1–"):
        Fault(FaultKind.NAN, "dh5980_x", 0, 0)


def test_the_mapping_form_round_trips_and_describes():
    fault = parse_fault("live", {"kind": "clock_skew", "target": "thermo_body", "at_s": 3, "duration_s": 2,
                                 "offset_s": -0.5})
    assert parse_fault("again", fault_as_dict(fault)) == fault
    assert fault.describe() == "clock_skew of -0.5 s, 0 ppm on thermo_body at 3 s for 2 s"
    assert fault.active(3 * 10**9) and not fault.active(5 * 10**9) and fault.active(13 * 10**9, origin_ns=10**10)


# --- a node's `faults` parameter and a bag's fault events -------------------------------------

def test_a_nodes_faults_parameter_survives_as_text():
    from tbm_rig_ros.plc.faults import faults_text, parse_faults
    program = _with("{kind: dropout, target: dh5980_x, at_s: 10, duration_s: 2}",
                    "{kind: clock_skew, target: dh5980_x, at_s: 20, duration_s: 5, offset_s: 0.2, skew_ppm: 50}")
    assert parse_faults(faults_text(program.faults), "dh5980_x") == program.faults
    assert parse_faults("", "dh5980_x") == () and parse_faults("[]", "dh5980_x") == ()


@pytest.mark.parametrize("text, message", [
    ('[{"kind": "dropout", "target": "dh5980_y", "at_s": 1, "duration_s": 1}]',
     "faults[0]: target='dh5980_y' refused: allowed 'dh5980_x', this node"),
    ("{kind: dropout}", "faults: '{kind: dropout}' refused: not a JSON list of faults"),
    ('{"kind": "dropout"}', "refused: allowed a JSON list of faults"),
    ('[{"kind": "dropout", "target": "dh5980_x", "at_s": 1, "duration_s": -1}]',
     "faults[0]: duration_s=-1 s refused: allowed > 0"),
])
def test_a_bad_faults_parameter_is_refused_naming_entry_and_field(text, message):
    from tbm_rig_ros.plc.faults import parse_faults
    with pytest.raises(PlcInputError, match=None) as refused:
        parse_faults(text, "dh5980_x")
    assert message in str(refused.value)


def test_a_fault_event_round_trips_through_its_record():
    from tbm_rig_ros.plc.faults import fault_record, parse_fault_record
    fault = Fault(FaultKind.SPIKE, "thermo_body", 3 * 10**9, 10**9, magnitude=200.0)
    assert parse_fault_record(fault_record(fault, True)) == (fault, True)
    assert parse_fault_record(fault_record(fault, False)) == (fault, False)
    with pytest.raises(PlcInputError, match="event='begin' refused: allowed"):
        parse_fault_record({**fault_record(fault, True), "event": "begin"})

"""The PLC's reaction to each rehearsed fault against its documented bounds (`analysis.faults`):
on synthetic state series, and on the PLC's own logic fed a probe through the fault's effect."""

from __future__ import annotations

import numpy as np
import pytest

from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.faults import (Reaction, bounds, expected_reaction, fault_reactions, fault_section,
                                         plc_reaction)
from tbm_rig_ros.hil.faults import apply_to_reading, fault_state
from tbm_rig_ros.plc import Fault, FaultKind, PlcLogic, parse_program
from tbm_rig_ros.plc.lead import Lead
from tbm_rig_ros.plc.logic import Mode
from tbm_rig_ros.plc.probe import ProbeWatch

S = 10**9
TICK_NS = 20_000_000   # the PLC's state period, 0.02 s
B = bounds()


def _series(changes: dict[float, Mode], until_s: float = 20.0) -> tuple[np.ndarray, np.ndarray]:
    """States every 20 ms from 0 s, the mode changing at the given times."""
    stamps = np.arange(0, round(until_s * S), TICK_NS, dtype=np.int64)
    modes = np.zeros(stamps.size, dtype=np.uint8)
    for t_s, mode in sorted(changes.items()):
        modes[stamps >= round(t_s * S)] = int(mode)
    return stamps, modes


def _silent(at_s: float, duration_s: float) -> Fault:
    return Fault(FaultKind.SILENT, "thermo_body", round(at_s * S), round(duration_s * S))


@pytest.mark.parametrize("changes, reaction, delay_s", [
    ({0.0: Mode.RUNNING, 8.02: Mode.FAULT}, Reaction.FAULT, 3.02),
    ({0.0: Mode.RUNNING, 6.0: Mode.STOPPING}, Reaction.RAMP_DOWN, 1.0),
    ({0.0: Mode.RUNNING}, Reaction.NONE, None),
    ({0.0: Mode.FAULT}, Reaction.NONE, None),          # a FAULT it was already in is no reaction
    ({0.0: Mode.RUNNING, 15.0: Mode.FAULT}, Reaction.NONE, None),   # after the window
])
def test_the_first_reaction_in_the_window_and_its_delay(changes, reaction, delay_s):
    stamps, modes = _series(changes)
    found, delay_ns = plc_reaction(stamps, modes, 5 * S, 12 * S)
    assert found is reaction
    assert delay_ns == (None if delay_s is None else round(delay_s * S))


def test_a_silent_probe_longer_than_the_timeout_must_fault_within_the_bound():
    expected = expected_reaction(_silent(5, 4), Mode.RUNNING, B)
    assert expected.reaction is Reaction.FAULT
    assert expected.within_ns == ProbeWatch().timeout_ns + Lead().bound_ns(round(0.05 * S))


@pytest.mark.parametrize("fault, mode, reaction", [
    (_silent(5, 1), Mode.RUNNING, Reaction.NONE),          # 1 s + a 1 s period ≤ 3 s
    (_silent(5, 2.5), Mode.RUNNING, None),                 # the last reading's phase decides
    (_silent(5, 4), Mode.IDLE, Reaction.NONE),             # no age check while idle
    (Fault(FaultKind.NAN, "thermo_body", 5 * S, 2 * S), Mode.IDLE, Reaction.FAULT),   # values: any mode
    (Fault(FaultKind.NAN, "thermo_body", 5 * S, S // 2), Mode.RUNNING, None),      # under a period
    (Fault(FaultKind.STUCK, "thermo_body", 5 * S, 9 * S), Mode.RUNNING, Reaction.NONE),
    (Fault(FaultKind.SPIKE, "thermo_body", 5 * S, 2 * S, magnitude=400.0), Mode.RUNNING, Reaction.FAULT),
    (Fault(FaultKind.SPIKE, "thermo_body", 5 * S, 2 * S, magnitude=40.0), Mode.RUNNING, None),
    (Fault(FaultKind.CLOCK_SKEW, "thermo_body", 5 * S, 2 * S, offset_ns=4 * S), Mode.RUNNING, Reaction.FAULT),
    (Fault(FaultKind.CLOCK_SKEW, "thermo_body", 5 * S, 2 * S, skew_ppm=100.0), Mode.RUNNING, Reaction.NONE),
    (Fault(FaultKind.DROPOUT, "dh5980_x", 5 * S, 9 * S), Mode.RUNNING, Reaction.NONE),
])
def test_what_the_bounds_promise_for_each_fault(fault, mode, reaction):
    assert expected_reaction(fault, mode, B).reaction is reaction


def test_a_late_fault_is_not_as_documented_and_the_section_says_so():
    stamps, modes = _series({0.0: Mode.RUNNING, 13.0: Mode.FAULT})
    late, = fault_reactions([_silent(5, 9)], 0, stamps, modes, B)
    assert late.reaction is Reaction.FAULT and late.delay_ns == 8 * S > late.expected.within_ns
    assert late.as_expected is False
    head, line = fault_section([late])
    assert head == "faults rehearsed: 1, 1 not as documented"
    assert line.startswith("  silent on thermo_body at 5 s for 9 s: PLC") and line.endswith("NOT AS DOCUMENTED")


def test_unequal_series_are_refused():
    with pytest.raises(AnalysisError, match="must be equal"):
        plc_reaction(np.arange(3), np.zeros(2), 0, 1)


PROGRAM = """
name: probe-dies
steps:
  - {name: up, thrust_n: 0, speed_rpm: 20, duration_s: 5}
  - {name: cut, thrust_n: 5000, speed_rpm: 20, clamp_mpa: 10, duration_s: 30}
faults:
  - {kind: silent, target: thermo_body, at_s: 12.5, duration_s: 10}
  - {kind: dropout, target: dh5980_x, at_s: 2, duration_s: 5}
"""


def _run(program) -> tuple[np.ndarray, np.ndarray]:
    """The PLC's logic, lockstep at 0.05 s steps, fed the body probe (1 s grid) through the faults."""
    plc, probe = PlcLogic(), fault_state(program.faults, "thermo_body")
    plc.run_program(program)
    stamps, modes = [], []
    for t_ns in range(0, round(program.duration_s * S), 50_000_000):
        if t_ns % S == 0:
            probe, heard = apply_to_reading(probe, t_ns, 30.0)
            if heard is not None:
                plc.read_probe(*heard)
        state = plc.tick(t_ns)
        stamps.append(t_ns)
        modes.append(int(state.mode))
    return np.array(stamps, dtype=np.int64), np.array(modes)


def test_the_plcs_own_logic_faults_on_a_silent_probe_within_its_documented_bound():
    program = parse_program(PROGRAM)
    silent, dropout = fault_reactions(program.faults, 0, *_run(program), B)
    assert silent.reaction is Reaction.FAULT and silent.as_expected is True
    assert 2 * S <= silent.delay_ns <= silent.expected.within_ns    # the last reading at 12 s: FAULT past 15 s
    assert dropout.reaction is Reaction.NONE and dropout.as_expected is True
    assert "PLC FAULT after" in silent.line() and silent.line().endswith(": ok")

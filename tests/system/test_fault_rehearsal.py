"""System test: a programme's scheduled faults through `run_experiment`. A radio dropout on dh5980_x
and a spike on the simulator's true vibration (no PLC reaction expected to either: the PLC reads no
accelerometer), then a silent body probe (a PLC FAULT within probe_timeout_sec + the reaction
bound): the injecting nodes publish each fault's start and end on /rig/faults, the bag records
them, and the fault section judges the PLC's reaction from the bag alone (`tbm-rig analyse` and
the paper report's findings alike). The FAULT ends the run (as any interlock does), the bag up to it stays."""

from __future__ import annotations

import numpy as np
import pytest
from waiting import isolated_ros_env

from tbm_rig_ros import contract
from tbm_rig_ros.analysis import load_run
from tbm_rig_ros.analysis.faults import Reaction
from tbm_rig_ros.analysis.fault_records import run_bounds
from tbm_rig_ros.analysis.report import fault_lines
from tbm_rig_ros.experiment.errors import ExperimentError
from tbm_rig_ros.experiment.run import run_experiment
from tbm_rig_ros.plc import parse_program
from tbm_rig_ros.plc.faults import FaultKind

pytestmark = pytest.mark.system

PROGRAM = parse_program("""
name: fault-rehearsal
interference_um: 30
sensors: [dh5980_x, thermo_body]
steps:
  - {name: run-up, thrust_n: 0, speed_rpm: 20, duration_s: 1.0}
  - {name: cut, thrust_n: 2000, speed_rpm: 20, duration_s: 7.0}
faults:
  - {kind: dropout, target: dh5980_x, at_s: 0.5, duration_s: 1.0}
  - {kind: spike, target: bearing_sim, at_s: 3.5, duration_s: 0.1, magnitude: 100}
  - {kind: silent, target: thermo_body, at_s: 2.5, duration_s: 4.0}
""")
DROPOUT, SPIKE, SILENT = PROGRAM.faults
STEP_NS = round(contract.SIM_STEP_S * 1e9)
ACCEL_TOPIC = contract.accel_topic("dh5980_x")


@pytest.fixture(scope="module")
def rehearsal(tmp_path_factory):
    out = tmp_path_factory.mktemp("fault_rehearsal")
    with isolated_ros_env(), pytest.raises(ExperimentError) as failure:   # the PLC's FAULT ends the run
        run_experiment(out, PROGRAM, timeout_s=240.0)
    return load_run(out / "bag"), str(failure.value)


def test_the_silent_probe_faults_the_plc(rehearsal):
    run, failure = rehearsal
    assert "no body probe reading" in failure, failure


def test_the_bag_records_each_fault_with_its_start_and_end(rehearsal):
    run, _ = rehearsal
    by_kind = {f.fault.kind: f for f in run.faults}
    assert set(by_kind) == {FaultKind.DROPOUT, FaultKind.SPIKE, FaultKind.SILENT}
    dropout, spike, silent = by_kind[FaultKind.DROPOUT], by_kind[FaultKind.SPIKE], by_kind[FaultKind.SILENT]
    assert dropout.fault == DROPOUT and spike.fault == SPIKE and silent.fault == SILENT
    assert (spike.start_ns, spike.end_ns) == (SPIKE.start_rig_ns, SPIKE.end_rig_ns)
    # rig times from the programme's start, rig time 0 in `tbm-rig experiment`
    assert (dropout.start_ns, dropout.end_ns) == (DROPOUT.start_rig_ns, DROPOUT.end_rig_ns)
    assert silent.start_ns == SILENT.start_rig_ns
    assert silent.end_ns in (None, SILENT.end_rig_ns)    # the FAULT may stop the run before it ends


def test_the_dropout_leaves_a_gap_of_its_length(rehearsal):
    run, _ = rehearsal
    stamps = run.accel[ACCEL_TOPIC].block_stamps_ns
    inside = (stamps >= DROPOUT.start_rig_ns) & (stamps < DROPOUT.end_rig_ns)
    assert not inside.any()
    assert run.stats[ACCEL_TOPIC].sequence_gaps == DROPOUT.duration_ns // STEP_NS


def test_the_simulators_spike_reaches_the_accelerometer_inside_its_window(rehearsal):
    """+100 m/s² on the true vibration for 0.1 s: the DH5980's high-pass (a 5.7 Hz corner) lets its
    leading edge through at full size; before it, the cut's vibration stays far below. (At 3.5 s: the
    model's response to the cutter's first contact, 450 m/s² at 1.6 s, has decayed below 2 m/s².)"""
    run, _ = rehearsal
    series = run.accel[ACCEL_TOPIC]
    first_block = series.samples_between(SPIKE.start_rig_ns, SPIKE.start_rig_ns + STEP_NS)   # its first block
    before = series.samples_between(SPIKE.start_rig_ns - 4 * STEP_NS, SPIKE.start_rig_ns)
    assert first_block.size and before.size
    assert np.abs(first_block[:100]).max() > 0.5 * SPIKE.magnitude       # the first 5 ms
    assert np.abs(before).max() < 0.1 * SPIKE.magnitude


def test_the_probe_is_silent_while_its_fault_lasts(rehearsal):
    run, _ = rehearsal
    stamps = run.temperature[contract.temperature_topic(contract.BODY_PROBE)].stamps_ns
    assert not ((stamps >= SILENT.start_rig_ns) & (stamps < SILENT.end_rig_ns)).any()


def test_the_fault_section_finds_each_reaction_within_its_bound(rehearsal):
    run, _ = rehearsal
    lines = fault_lines(run)
    assert lines[0] == "faults rehearsed: 3, 0 not as documented", "\n".join(lines)
    assert "dropout on dh5980_x at 0.5 s for 1 s: PLC none; expected none" in lines[1]
    assert "silent on thermo_body at 2.5 s for 4 s: PLC FAULT after" in lines[3]
    assert lines[3].endswith(": ok"), "\n".join(lines)
    assert "spike of 100 on bearing_sim at 3.5 s for 0.1 s: PLC none; expected none" in lines[5]
    b = run_bounds(run.custom_data)
    assert b.reaction_ns == (32 + 1) * STEP_NS   # the experiment's lead, read back from the bag
    mode = np.asarray(run.plc.values["mode"])
    fault_ns = int(run.plc.stamps_ns[int(np.argmax(mode == 4))])
    assert 0 < fault_ns - SILENT.start_rig_ns <= b.probe_timeout_ns + b.reaction_ns
    print("\n".join(lines))


def test_the_reaction_kinds(rehearsal):
    from tbm_rig_ros.analysis.faults import fault_reactions
    run, _ = rehearsal
    b = run_bounds(run.custom_data)
    found = {f.fault.kind: fault_reactions([f.fault], f.origin_ns, run.plc.stamps_ns, run.plc.values["mode"], b)[0]
             for f in run.faults}
    assert found[FaultKind.DROPOUT].reaction is Reaction.NONE and found[FaultKind.SPIKE].reaction is Reaction.NONE
    assert found[FaultKind.SILENT].reaction is Reaction.FAULT and found[FaultKind.SILENT].as_expected


def test_the_single_bag_analysis_prints_the_fault_section(rehearsal, capsys):
    from tbm_rig_ros.cli.analyse import single_bag
    run, _ = rehearsal
    assert single_bag(run.path, None) == 0
    printed = capsys.readouterr().out
    assert "faults rehearsed: 3, 0 not as documented" in printed
    assert "recorded: start 0.500 s, end 1.500 s rig time" in printed


def test_the_paper_reports_findings_carry_the_fault_section(rehearsal):
    from tbm_rig_ros.paper.report import _bags_section, summarise_bag
    run, _ = rehearsal
    summary = summarise_bag(run.path)
    findings = _bags_section([summary]).findings
    mine = [f.removeprefix(f"{summary.name}: ") for f in findings]
    start = mine.index("faults rehearsed: 3, 0 not as documented")
    dropout, dropout_times, silent, _silent_times, spike = mine[start + 1:start + 6]
    assert dropout.startswith("dropout on dh5980_x at 0.5 s for 1 s: PLC none; expected none"), dropout
    assert dropout_times == "recorded: start 0.500 s, end 1.500 s rig time"
    assert silent.startswith("silent on thermo_body at 2.5 s for 4 s: PLC FAULT after") and silent.endswith(": ok")
    assert spike.startswith("spike of 100 on bearing_sim at 3.5 s for 0.1 s: PLC none"), spike

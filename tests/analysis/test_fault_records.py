"""A bag's fault events paired into faults and judged (`analysis.fault_records`), without ROS."""

from __future__ import annotations

import numpy as np
import pytest

from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.fault_records import RecordedFault, fault_events, paired, reaction_lines, run_bounds
from tbm_rig_ros.plc import Fault, FaultKind
from tbm_rig_ros.plc.faults import LEAD_TICKS_KEY, PROBE_REQUIRED_KEY, PROBE_TIMEOUT_KEY, STEP_KEY, fault_record
from tbm_rig_ros.plc.logic import Mode

S = 10**9
SILENT = Fault(FaultKind.SILENT, "thermo_body", 10 * S, 5 * S)
DROPOUT = Fault(FaultKind.DROPOUT, "dh5980_x", 2 * S, S)


def _event(origin_ns: int, fault: Fault, starts: bool) -> tuple[int, dict[str, str]]:
    return origin_ns + (fault.start_rig_ns if starts else fault.end_rig_ns), fault_record(fault, starts)


def test_starts_pair_with_their_ends_and_a_missing_end_is_none():
    events = fault_events([_event(0, SILENT, True), _event(0, DROPOUT, False), _event(0, DROPOUT, True)])
    assert paired(events) == (RecordedFault(DROPOUT, 2 * S, 3 * S), RecordedFault(SILENT, 10 * S, None))


def test_a_damaged_event_is_refused_naming_its_time():
    with pytest.raises(AnalysisError, match="recorded fault event at rig time 4 s: .*event=None refused"):
        fault_events([(4 * S, {"fault": "{}"})])


def test_the_bounds_follow_the_bags_custom_data():
    assert run_bounds({}).reaction_ns == round(0.05 * S)                     # lockstep, 50 ms steps
    assert run_bounds({LEAD_TICKS_KEY: "32", STEP_KEY: "0.05"}).reaction_ns == 33 * round(0.05 * S)
    with pytest.raises(AnalysisError, match="plc_lead_ticks"):
        run_bounds({LEAD_TICKS_KEY: "many"})


def test_a_silent_probes_bound_follows_the_probe_watch_the_bag_records():
    assert run_bounds({}).probe_timeout_ns == 3 * S and run_bounds({}).probe_required   # the PLC's defaults
    recorded = run_bounds({PROBE_TIMEOUT_KEY: "7.5", PROBE_REQUIRED_KEY: "false"})
    assert recorded.probe_timeout_ns == 7_500_000_000 and not recorded.probe_required
    with pytest.raises(AnalysisError, match=r"probe_timeout_s=0\.01 s refused"):
        run_bounds({PROBE_TIMEOUT_KEY: "0.01"})


def test_the_section_names_each_fault_its_reaction_and_its_recorded_times():
    stamps = np.arange(0, 20 * S, 20_000_000, dtype=np.int64)
    modes = np.full(stamps.size, int(Mode.RUNNING), dtype=np.uint8)
    modes[stamps >= 13 * S + 100_000_000] = int(Mode.FAULT)   # 3.1 s after the silence began
    recorded = (RecordedFault(DROPOUT, 2 * S, 3 * S), RecordedFault(SILENT, 10 * S, None))
    lines = reaction_lines(recorded, stamps, modes, {LEAD_TICKS_KEY: "32", STEP_KEY: "0.05"})
    assert lines[0] == "faults rehearsed: 2, 0 not as documented"
    assert lines[1].startswith("  dropout on dh5980_x at 2 s for 1 s: PLC none; expected none")
    assert lines[2] == "    recorded: start 2.000 s, end 3.000 s rig time"
    assert lines[3].startswith("  silent on thermo_body at 10 s for 5 s: PLC FAULT after 3.1 s; expected FAULT "
                               "within 4.65 s") and lines[3].endswith(": ok")
    assert lines[4] == "    recorded: start 10.000 s, no end recorded"
    assert reaction_lines((), stamps, modes, {}) == []

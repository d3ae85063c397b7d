"""The rehearsed faults a bag recorded, and the PLC's reaction to each (the report's fault section).

The node that injects a fault (`nodes.fault_injection`) publishes its start and its end on
`contract.FAULTS` (a DiagnosticArray, stamped with the event's rig time, its key-values
`plc.faults.fault_record`). Here those events are paired into `RecordedFault`s and judged with
`analysis.faults`: each fault's origin is its recorded start less its scheduled ``at_s``. The
bounds follow what the bag's custom data says of the run (`LEAD_TICKS_KEY`, `STEP_KEY`:
`tbm-rig experiment` writes them when its programme schedules faults); the PLC's probe timeout
and the probe's period are the nodes' defaults, unless the bag records the PLC's probe watch
(`PROBE_TIMEOUT_KEY`, `PROBE_REQUIRED_KEY`).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from tbm_rig_ros import contract
from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.faults import bounds, fault_reactions, fault_section
from tbm_rig_ros.plc.errors import PlcInputError
from tbm_rig_ros.plc.faults import (LEAD_TICKS_KEY, PROBE_REQUIRED_KEY, PROBE_TIMEOUT_KEY, STEP_KEY, Fault,
                                    parse_fault_record)
from tbm_rig_ros.plc.probe import ProbeWatch
from tbm_rig_ros.plc.lead import Lead

FAULTS_TYPE = contract.TOPICS[contract.FAULTS].type_name


@dataclass(frozen=True)
class RecordedFault:
    fault: Fault
    start_ns: int              # rig time of its recorded start and end
    end_ns: int | None         # None: the bag holds no end (the run stopped first)

    @property
    def origin_ns(self) -> int:
        """The rig time the fault's schedule counts from."""
        return self.start_ns - self.fault.start_rig_ns


def fault_events(messages: Iterable[tuple[int, Mapping[str, str]]]) -> list[tuple[int, Fault, bool]]:
    """(stamp, fault, starts) of each recorded event's (stamp ns, key-values)."""
    found = []
    for stamp_ns, values in messages:
        try:
            fault, starts = parse_fault_record(dict(values))
        except PlcInputError as exc:
            raise AnalysisError(f"recorded fault event at rig time {stamp_ns / 1e9:g} s: {exc}") from None
        found.append((int(stamp_ns), fault, starts))
    return found


def paired(events: Iterable[tuple[int, Fault, bool]]) -> tuple[RecordedFault, ...]:
    """Each start with the first later end of the same fault, in the order of the starts."""
    started: list[tuple[int, Fault]] = []
    ends: list[tuple[int, Fault]] = []
    for stamp_ns, fault, starts in sorted(events, key=lambda e: (e[0], e[2])):
        (started if starts else ends).append((stamp_ns, fault))
    found = []
    for start_ns, fault in started:
        end_ns = next((t for t, f in ends if f == fault and t >= start_ns), None)
        if end_ns is not None:
            ends.remove((end_ns, fault))
        found.append(RecordedFault(fault, start_ns, end_ns))
    return tuple(found)


def run_bounds(custom_data: Mapping[str, str]):
    """`analysis.faults.Bounds` of the run the custom data describes (lockstep, the default step, if
    it says nothing)."""
    try:
        lead = Lead(int(custom_data.get(LEAD_TICKS_KEY, "0")))
        step_s = float(custom_data.get(STEP_KEY, str(contract.SIM_STEP_S)))
        probe = ProbeWatch(required=custom_data.get(PROBE_REQUIRED_KEY, "true") == "true",
                           timeout_s=float(custom_data.get(PROBE_TIMEOUT_KEY, str(ProbeWatch().timeout_s))))
    except (ValueError, PlcInputError) as exc:
        keys = "/".join((LEAD_TICKS_KEY, STEP_KEY, PROBE_TIMEOUT_KEY, PROBE_REQUIRED_KEY))
        raise AnalysisError(f"custom data {keys}: {exc}") from None
    return bounds(lead, step_s, probe)


def reaction_lines(recorded: Iterable[RecordedFault], plc_stamps_ns: np.ndarray, plc_modes: np.ndarray,
                   custom_data: Mapping[str, str]) -> list[str]:
    """The fault section: each recorded fault, its start and end, the PLC's reaction against its bound."""
    recorded = tuple(recorded)
    if not recorded:
        return []
    b = run_bounds(custom_data)
    reactions = [r for f in recorded for r in fault_reactions([f.fault], f.origin_ns, plc_stamps_ns, plc_modes, b)]
    section = fault_section(reactions)
    recorded_lines = [f"    recorded: start {f.start_ns / 1e9:.3f} s, "
                      + (f"end {f.end_ns / 1e9:.3f} s rig time" if f.end_ns is not None else "no end recorded")
                      for f in recorded]
    return [section[0], *(line for pair in zip(section[1:], recorded_lines) for line in pair)]

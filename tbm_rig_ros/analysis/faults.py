"""How the PLC reacted to each rehearsed fault: FAULT, ramp-down or none, how soon, and whether
that is what the PLC's documented bounds promise (the report's fault section).

The PLC reads one sensor, the body probe (`contract.BODY_PROBE`), so only faults on it can draw a
reaction (`expected_reaction`); a fault on an accelerometer or the simulator should draw none.
The bounds (`plc.lead`, `plc.probe`): a reading that trips an interlock at rig time t acts by
t + `Lead.bound_ns(step)`; a silent probe faults once its newest reading is older than
`probe_timeout_sec`, within the same bound after that. A fault's first affected reading comes
within one probe period of its start. Times are rig nanoseconds.
"""

from __future__ import annotations

import enum
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from tbm_rig_ros import contract
from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.plc.faults import Fault, FaultKind
from tbm_rig_ros.plc.lead import Lead
from tbm_rig_ros.plc.limits import RigLimits
from tbm_rig_ros.plc.logic import Mode
from tbm_rig_ros.plc.probe import ProbeWatch
from tbm_rig_ros.sensors import ThermoConfig

_NS_PER_S = 10**9
MOVING = (Mode.RUNNING, Mode.STOPPING)
"""The modes in which the PLC judges the probe's age (`plc.probe`: only while the cutter may move)."""


class Reaction(enum.Enum):
    FAULT = "FAULT"
    RAMP_DOWN = "ramp-down"   # a controlled stop (STOPPING) without a FAULT
    NONE = "none"


@dataclass(frozen=True)
class Bounds:
    """The PLC's documented reaction bounds for one run."""

    reaction_ns: int          # `Lead.bound_ns(step)`: an interlock seen at t acts by t + this
    probe_timeout_ns: int     # `probe_timeout_sec`
    probe_period_ns: int      # the probe's reading period
    probe_required: bool = True
    limits: RigLimits = RigLimits()


def bounds(lead: Lead | None = None, step_s: float = contract.SIM_STEP_S, probe: ProbeWatch = ProbeWatch(),
           probe_period_s: float | None = None, limits: RigLimits = RigLimits()) -> Bounds:
    """The bounds of a PLC with `lead` (default lockstep) on a simulator of step `step_s`, watching
    the probe so; the probe's period defaults to the simulated probe's."""
    lead = Lead() if lead is None else lead
    period = ThermoConfig() if probe_period_s is None else ThermoConfig(sample_period_s=probe_period_s)
    return Bounds(lead.bound_ns(round(step_s * _NS_PER_S)), probe.timeout_ns, period.sample_period_ns,
                  probe.required, limits)


@dataclass(frozen=True)
class Expected:
    """What the PLC should do: `reaction` within `within_ns` of the fault's start (None: the
    bounds do not decide it), and why."""

    reaction: Reaction | None
    within_ns: int | None
    why: str


def expected_reaction(fault: Fault, mode: Mode, b: Bounds) -> Expected:
    """What the PLC in `mode` at the fault's start should do about `fault`."""
    if fault.target != contract.BODY_PROBE:
        return Expected(Reaction.NONE, None, "the PLC reads no accelerometer")
    if mode == Mode.FAULT:
        return Expected(Reaction.NONE, None, "the PLC is already in FAULT")
    if fault.kind is FaultKind.STUCK:
        return Expected(Reaction.NONE, None, "a stuck reading stays plausible: the PLC cannot see it")
    if fault.kind is FaultKind.SILENT:
        return _silent(fault, mode, b)
    if fault.kind is FaultKind.CLOCK_SKEW:
        return _skewed(fault, mode, b)
    return _bad_value(fault, b)


def _silent(fault: Fault, mode: Mode, b: Bounds) -> Expected:
    if not b.probe_required or mode not in MOVING:
        return Expected(Reaction.NONE, None, f"no probe age check while {mode.name} (or not required)")
    within_ns = b.probe_timeout_ns + b.reaction_ns
    why = f"probe_timeout_sec {_s(b.probe_timeout_ns)} + reaction bound {_s(b.reaction_ns)}"
    if fault.duration_ns > b.probe_timeout_ns:
        return Expected(Reaction.FAULT, within_ns, why)
    if fault.duration_ns + b.probe_period_ns <= b.probe_timeout_ns:
        return Expected(Reaction.NONE, None, f"silent {_s(fault.duration_ns)} + one period ≤ probe_timeout_sec")
    return Expected(None, None, "silent about probe_timeout_sec: the last reading's phase decides")


def _bad_value(fault: Fault, b: Bounds) -> Expected:
    """NaN: every reading inside the fault is refused; a spike only if it leaves the plausible
    range from any reading in it. Either acts once a reading falls inside (one period)."""
    span_c = b.limits.probe_plausible_max_c - b.limits.probe_plausible_min_c
    certain = fault.kind is FaultKind.NAN or abs(fault.magnitude) > span_c
    if not certain:
        return Expected(None, None, "a spike within the plausible span: the reading decides")
    if fault.duration_ns < b.probe_period_ns:
        return Expected(None, None, "shorter than a probe period: a reading may not fall inside")
    return Expected(Reaction.FAULT, b.probe_period_ns + b.reaction_ns,
                    f"a probe period {_s(b.probe_period_ns)} + reaction bound {_s(b.reaction_ns)}")


def _skewed(fault: Fault, mode: Mode, b: Bounds) -> Expected:
    """The stamps shift by offset + skew × t; past ±probe_timeout_sec the PLC refuses their age."""
    if not b.probe_required or mode not in MOVING:
        return Expected(Reaction.NONE, None, f"no probe age check while {mode.name} (or not required)")
    crossing_ns = _crossing_ns(fault, b.probe_timeout_ns)
    if crossing_ns is None or crossing_ns >= fault.duration_ns:
        return Expected(Reaction.NONE, None, "the stamps stay within probe_timeout_sec of rig time")
    return Expected(Reaction.FAULT, crossing_ns + b.probe_period_ns + b.reaction_ns,
                    "the skew passes probe_timeout_sec, then a probe period + reaction bound")


def _crossing_ns(fault: Fault, timeout_ns: int) -> int | None:
    """When |offset + skew × t| first exceeds the timeout (None: never)."""
    if abs(fault.offset_ns) > timeout_ns:
        return 0
    if fault.skew_ppm == 0.0:
        return None
    edge_ns = timeout_ns if fault.skew_ppm > 0 else -timeout_ns
    return round((edge_ns - fault.offset_ns) / (fault.skew_ppm * 1e-6))


@dataclass(frozen=True)
class FaultReaction:
    fault: Fault
    start_ns: int             # rig time of the fault's start and end
    end_ns: int
    reaction: Reaction
    delay_ns: int | None      # from the fault's start to the first state showing the reaction
    expected: Expected

    @property
    def as_expected(self) -> bool | None:
        """None when the bounds do not decide; else the reaction is the expected one, in time."""
        want = self.expected
        if want.reaction is None:
            return None
        late = want.within_ns is not None and self.delay_ns is not None and self.delay_ns > want.within_ns
        return self.reaction is want.reaction and not late

    def line(self) -> str:
        delay = f" after {_s(self.delay_ns)}" if self.delay_ns is not None else ""
        want = self.expected
        within = f" within {_s(want.within_ns)}" if want.within_ns is not None else ""
        expected = f"{want.reaction.value}{within}" if want.reaction else "not decided"
        verdict = {True: "ok", False: "NOT AS DOCUMENTED", None: "—"}[self.as_expected]
        return (f"{self.fault.describe()}: PLC {self.reaction.value}{delay}; expected {expected} "
                f"({want.why}): {verdict}")


def plc_reaction(stamps_ns: np.ndarray, modes: np.ndarray, start_ns: int, until_ns: int) -> tuple[Reaction, int | None]:
    """The PLC's first reaction in [start_ns, until_ns]: a FAULT it was not in at the start, else a
    STOPPING it was not in; the delay from `start_ns` to that state's stamp."""
    stamps_ns, modes = np.asarray(stamps_ns, dtype=np.int64), np.asarray(modes).astype(int)
    if stamps_ns.shape != modes.shape or stamps_ns.size == 0:
        raise AnalysisError(f"PLC states: stamps {stamps_ns.shape} and modes {modes.shape} must be equal, non-empty")
    before = modes[stamps_ns <= start_ns]
    at_start = int(before[-1]) if before.size else int(modes[0])
    inside = (stamps_ns >= start_ns) & (stamps_ns <= until_ns)
    for reaction, mode in ((Reaction.FAULT, Mode.FAULT), (Reaction.RAMP_DOWN, Mode.STOPPING)):
        hits = np.flatnonzero(inside & (modes == int(mode)))
        if at_start != int(mode) and hits.size:
            return reaction, int(stamps_ns[hits[0]] - start_ns)
    return Reaction.NONE, None


def mode_at(stamps_ns: np.ndarray, modes: np.ndarray, t_ns: int) -> Mode:
    """The PLC's mode at rig time `t_ns`: its last state at or before, else its first."""
    before = np.flatnonzero(np.asarray(stamps_ns) <= t_ns)
    return Mode(int(np.asarray(modes)[before[-1] if before.size else 0]))


def fault_reactions(faults: Iterable[Fault], origin_ns: int, stamps_ns: np.ndarray, modes: np.ndarray,
                    b: Bounds) -> list[FaultReaction]:
    """Each fault's reaction, looked for from its start until the later of its end and its
    expected bound (plus the reaction bound); times of the faults count from `origin_ns`."""
    found = []
    for fault in faults:
        start_ns, end_ns = origin_ns + fault.start_rig_ns, origin_ns + fault.end_rig_ns
        expected = expected_reaction(fault, mode_at(stamps_ns, modes, start_ns), b)
        until_ns = max(end_ns, start_ns + (expected.within_ns or 0)) + b.reaction_ns
        reaction, delay_ns = plc_reaction(stamps_ns, modes, start_ns, until_ns)
        found.append(FaultReaction(fault, start_ns, end_ns, reaction, delay_ns, expected))
    return found


def fault_section(reactions: Sequence[FaultReaction]) -> list[str]:
    """The report's fault section: a head and one line per fault."""
    if not reactions:
        return []
    failed = sum(r.as_expected is False for r in reactions)
    head = f"faults rehearsed: {len(reactions)}, {failed} not as documented"
    return [head, *(f"  {r.line()}" for r in reactions)]


def _s(ns: int) -> str:
    return f"{ns / _NS_PER_S:.3g} s"

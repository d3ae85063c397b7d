"""When the bearing simulator may take its next step: the start gate, the pace and the lockstep.

The simulator owns rig time and steps it by `step_sec`. Before a step it asks, in this order:
- the start gate (`StartGate`): before the first step, have the expected readers of its vibration
  and state matched, so that none misses the start? While the gate is closed the pace and the
  PLC wait count from the moment it opens (the node restarts both).
- the pace (`Pace`): with a `real_time_factor` r > 0, the rig time stepped since the pace's
  origin, divided by r, may not run ahead of the wall time since that origin; r = 0 is as fast
  as possible.
- the end (`end_reached`): rig time `end_ns` (0 = never) reached stops the stepping.
- the lockstep (`settle`, `Lockstep`): in sim time the step at rig time t waits until it holds
  the PLC's states up to t (one stamped t or later has come), and steps with the latest stamped
  ≤ t. While it waits, the /clock it published is said again every `clock_repeat_s` of wall
  time (a PLC that joined late missed it); after `plc_timeout_s` it steps with the state it has.

Rig times are integer nanoseconds; wall times are monotonic seconds (floats), as the node reads
them. No ROS here: the node feeds counts and times in, and publishes and logs what comes out.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

from tbm_rig_ros.plc.errors import PlcInputError

CLOCK_REPEAT_S = 0.25        # wall time after which an unanswered /clock is published again
SUBSCRIBERS_MAX = 100
REAL_TIME_FACTOR_MAX = 10000.0
PLC_TIMEOUT_S_MIN, PLC_TIMEOUT_S_MAX = 0.01, 600.0
CLOCK_REPEAT_S_MIN, CLOCK_REPEAT_S_MAX = 0.001, 60.0
TIMER_PERIOD_FAST_S = 0.002  # the stepping timer's period as fast as possible
TIMER_PERIOD_MAX_S = 0.01    # and its longest when paced


def _check_int(name: str, value: object, low: int, high: int) -> None:
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise PlcInputError(f"{name}={value!r} refused: allowed an int {low}–{high}")


def _check_number(name: str, value: object, low: float, high: float) -> None:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not low <= value <= high:
        raise PlcInputError(f"{name}={value!r} refused: allowed {low:g}–{high:g}")


@dataclass(frozen=True)
class StartGate:
    """The gate to the first step: how many readers of the vibration and of the state must have
    matched. It guards the first step only (the node stops asking once it has stepped)."""

    min_vibration_subscribers: int = 0
    min_state_subscribers: int = 0

    def __post_init__(self) -> None:
        _check_int("min_vibration_subscribers", self.min_vibration_subscribers, 0, SUBSCRIBERS_MAX)
        _check_int("min_state_subscribers", self.min_state_subscribers, 0, SUBSCRIBERS_MAX)

    def is_open(self, vibration_subscribers: int, state_subscribers: int) -> bool:
        return (vibration_subscribers >= self.min_vibration_subscribers
                and state_subscribers >= self.min_state_subscribers)


@dataclass(frozen=True)
class PaceOrigin:
    """Where the pace counts from: the wall time (monotonic s) and rig time (ns) of one instant."""

    wall_s: float
    rig_ns: int


@dataclass(frozen=True)
class Pace:
    """Rig seconds per wall second; 0 = as fast as possible."""

    real_time_factor: float = 0.0

    def __post_init__(self) -> None:
        _check_number("real_time_factor", self.real_time_factor, 0.0, REAL_TIME_FACTOR_MAX)

    def is_due(self, origin: PaceOrigin | None, wall_s: float, rig_ns: int) -> bool:
        """Whether the step at rig time `rig_ns` may be taken at wall time `wall_s`: the rig time
        since `origin`, divided by the factor, is no more than the wall time since it."""
        if self.real_time_factor == 0.0 or origin is None:
            return True
        return (rig_ns - origin.rig_ns) * 1e-9 / self.real_time_factor <= wall_s - origin.wall_s

    def timer_period_s(self, step_s: float) -> float:
        """How often the node's stepping timer fires: fast when unpaced, else a paced step's wall
        time, at most `TIMER_PERIOD_MAX_S`."""
        if self.real_time_factor == 0:
            return TIMER_PERIOD_FAST_S
        return min(TIMER_PERIOD_MAX_S, step_s / self.real_time_factor)


def end_reached(end_ns: int, rig_ns: int) -> bool:
    """Whether rig time `rig_ns` has reached the end `end_ns` (0 = never)."""
    return bool(end_ns) and rig_ns >= end_ns


def answers_clock(stamp_ns: int, clock_ns: int) -> bool:
    """Whether a PLC state stamped `stamp_ns` answers the simulator's /clock `clock_ns` (the node
    steps on it at once); a later one was sent ahead and waits for the stepping timer."""
    return stamp_ns <= clock_ns


@dataclass(frozen=True)
class Settled:
    """The PLC states queue settled at rig time now: take `taken` states off its front (the last
    one taken becomes the current state); if `peek_first`, there is no current state and none is
    due, so the queue's first (left queued) becomes current; `known`: the states up to now are in."""

    taken: int
    peek_first: bool
    known: bool


def settle(now_ns: int, current_ns: int | None, queued_ns: Iterable[int]) -> Settled:
    """Settle the queue of PLC states stamped `queued_ns` (in arrival order; read only as far as
    the first stamped after `now_ns`) against the current state stamped `current_ns` (None: none
    yet). The states up to now are known when one stamped `now_ns` or later has come."""
    taken, later_queued = 0, False
    for stamp_ns in queued_ns:
        if stamp_ns > now_ns:
            later_queued = True
            break
        taken, current_ns = taken + 1, stamp_ns
    if later_queued:
        return Settled(taken, peek_first=current_ns is None, known=True)
    return Settled(taken, peek_first=False, known=current_ns is not None and current_ns >= now_ns)


@dataclass(frozen=True)
class PlcWait:
    """Waiting for the PLC's answer to a /clock: since wall time `since_s` (monotonic s), and how
    many times that /clock has been published, counting the first."""

    since_s: float
    clock_repeats: int = 1

    def __post_init__(self) -> None:
        if isinstance(self.clock_repeats, bool) or not isinstance(self.clock_repeats, int) \
                or self.clock_repeats < 1:
            raise PlcInputError(f"clock_repeats={self.clock_repeats!r} refused: allowed an int ≥ 1")


@dataclass(frozen=True)
class WaitVerdict:
    """One look at a PLC wait: the wait after it, whether to publish the /clock again, and whether
    to step anyway (the PLC timed out: the node warns and steps with the state it has)."""

    wait: PlcWait
    repeat_clock: bool
    step_anyway: bool


@dataclass(frozen=True)
class Lockstep:
    """How long to wait for the PLC (wall s) before stepping without it, and how often to say an
    unanswered /clock again meanwhile."""

    plc_timeout_s: float = 5.0
    clock_repeat_s: float = CLOCK_REPEAT_S

    def __post_init__(self) -> None:
        _check_number("plc_timeout_s", self.plc_timeout_s, PLC_TIMEOUT_S_MIN, PLC_TIMEOUT_S_MAX)
        _check_number("clock_repeat_s", self.clock_repeat_s, CLOCK_REPEAT_S_MIN, CLOCK_REPEAT_S_MAX)

    def look(self, wait: PlcWait, wall_s: float) -> WaitVerdict:
        """At wall time `wall_s`, with the PLC's states not yet known: the /clock is said again
        once its n-th publication is more than n repeats old (one more per look, however late
        the look), and the wait times out once it is longer than the timeout."""
        waited_s = wall_s - wait.since_s
        repeat = waited_s > wait.clock_repeats * self.clock_repeat_s
        if repeat:
            wait = PlcWait(wait.since_s, wait.clock_repeats + 1)
        return WaitVerdict(wait, repeat_clock=repeat, step_anyway=waited_s > self.plc_timeout_s)

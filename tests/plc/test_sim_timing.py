"""The simulator's timing rules: the start gate, the pace, the end, and the lockstep with the PLC
(its states queue, the /clock repeats, the timeout). Expected values are written by hand."""

import pytest

from tbm_rig_ros.plc import PlcInputError
from tbm_rig_ros.plc.sim_timing import (Lockstep, Pace, PaceOrigin, PlcWait, Settled, StartGate, WaitVerdict,
                                        answers_clock, end_reached, settle)

S = 1_000_000_000
STEP = S // 100            # 10 ms steps
T = 7 * S                  # the simulator's clock in the lockstep cases


# --- the start gate --------------------------------------------------------------------------
def test_with_no_readers_expected_the_gate_is_open_at_once():
    assert StartGate().is_open(0, 0)


def test_the_gate_opens_once_both_kinds_of_reader_have_matched():
    gate = StartGate(min_vibration_subscribers=2, min_state_subscribers=1)
    assert not gate.is_open(1, 1)          # a vibration reader missing
    assert not gate.is_open(2, 0)          # the state reader missing
    assert gate.is_open(2, 1)
    assert gate.is_open(3, 5)              # more than expected is open too


# --- the pace --------------------------------------------------------------------------------
def test_as_fast_as_possible_every_step_is_due():
    origin = PaceOrigin(wall_s=100.0, rig_ns=0)
    assert Pace(0.0).is_due(origin, 100.0, 3600 * S)       # an hour of rig time in no wall time
    assert Pace(1.0).is_due(None, 0.0, 3600 * S)           # no origin yet: nothing to pace against


def test_at_real_time_rig_time_keeps_to_wall_time():
    origin = PaceOrigin(wall_s=100.0, rig_ns=0)
    assert not Pace(1.0).is_due(origin, 101.5, 2 * S)      # 2 s of rig time after 1.5 s of wall time
    assert Pace(1.0).is_due(origin, 102.5, 2 * S)          # after 2.5 s
    assert Pace(1.0).is_due(origin, 100.0, 0)              # the first step at once


def test_the_pace_counts_from_its_origin_in_both_clocks():
    origin = PaceOrigin(wall_s=50.0, rig_ns=3 * S)         # the gate opened at rig time 3 s
    assert not Pace(1.0).is_due(origin, 50.9, 4 * S)       # 1 s of rig time after 0.9 s of wall time
    assert Pace(1.0).is_due(origin, 51.1, 4 * S)


def test_ten_times_real_time_takes_a_tenth_of_the_wall_time():
    origin = PaceOrigin(wall_s=100.0, rig_ns=0)
    assert not Pace(10.0).is_due(origin, 100.4, 5 * S)     # 5 s of rig time wants 0.5 s of wall time
    assert Pace(10.0).is_due(origin, 100.6, 5 * S)


def test_the_stepping_timer_is_fast_unpaced_and_a_paced_step_capped_at_10_ms():
    assert Pace(0.0).timer_period_s(0.01) == 0.002
    assert Pace(1.0).timer_period_s(0.01) == 0.01
    assert Pace(10.0).timer_period_s(0.01) == pytest.approx(0.001)
    assert Pace(0.5).timer_period_s(0.01) == 0.01          # 20 ms per step, the timer at 10 ms


# --- the end ---------------------------------------------------------------------------------
def test_the_end_is_reached_at_its_rig_time_and_never_when_zero():
    assert not end_reached(0, 3600 * S)
    assert not end_reached(5 * S, 5 * S - STEP)
    assert end_reached(5 * S, 5 * S)
    assert end_reached(5 * S, 5 * S + STEP)


# --- the lockstep: the PLC states queue ------------------------------------------------------
def test_a_state_at_or_before_the_clock_answers_it_a_later_one_was_sent_ahead():
    assert answers_clock(T, T)
    assert answers_clock(T - STEP, T)
    assert not answers_clock(T + STEP, T)


def test_with_no_state_at_all_the_step_waits():
    assert settle(T, None, []) == Settled(taken=0, peek_first=False, known=False)


def test_a_current_state_stamped_at_the_clock_is_known_one_behind_it_is_not():
    assert settle(T, T, []) == Settled(taken=0, peek_first=False, known=True)
    assert settle(T, T - STEP, []) == Settled(taken=0, peek_first=False, known=False)


def test_states_up_to_the_clock_are_taken_the_latest_becoming_current():
    assert settle(T, None, [T - STEP, T]) == Settled(taken=2, peek_first=False, known=True)


def test_states_behind_the_clock_are_taken_and_the_step_still_waits():
    assert settle(T, None, [T - 2 * STEP, T - STEP]) == Settled(taken=2, peek_first=False, known=False)


def test_states_sent_ahead_stay_queued_and_make_the_clock_known():
    """A leading PLC: its state for the clock is taken, the two beyond it wait in the queue."""
    assert settle(T, T - STEP, [T, T + STEP, T + 2 * STEP]) == Settled(taken=1, peek_first=False, known=True)
    assert settle(T, T, [T + STEP]) == Settled(taken=0, peek_first=False, known=True)


def test_with_no_current_state_and_only_later_ones_the_first_is_used_and_left_queued():
    assert settle(T, None, [T + STEP, T + 2 * STEP]) == Settled(taken=0, peek_first=True, known=True)


def test_the_queue_is_read_only_as_far_as_the_first_state_after_the_clock():
    queued = iter([T, T + STEP, T + 2 * STEP])
    assert settle(T, None, queued).taken == 1
    assert next(queued) == T + 2 * STEP


# --- the lockstep: the /clock repeats and the timeout ----------------------------------------
def test_a_fresh_wait_neither_repeats_the_clock_nor_steps():
    wait = PlcWait(since_s=0.0)
    assert Lockstep(5.0, 0.25).look(wait, 0.2) == WaitVerdict(wait, repeat_clock=False, step_anyway=False)


def test_the_clock_is_said_again_each_quarter_second_unanswered():
    """Looks every 0.1 s: the n-th publication is repeated at the first look more than n × 0.25 s
    after the wait began (0.5 s and 1.0 s are not more than 0.5 s and 1.0 s)."""
    lockstep, wait, repeated = Lockstep(5.0, 0.25), PlcWait(since_s=0.0), []
    for wall_s in (0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0, 1.1):
        verdict = lockstep.look(wait, wall_s)
        wait = verdict.wait
        if verdict.repeat_clock:
            repeated.append(wall_s)
    assert repeated == [0.3, 0.6, 0.8, 1.1]
    assert wait == PlcWait(since_s=0.0, clock_repeats=5)


def test_a_late_look_repeats_the_clock_once_not_once_per_quarter_second_missed():
    verdict = Lockstep(5.0, 0.25).look(PlcWait(since_s=0.0), 2.0)
    assert verdict.repeat_clock and verdict.wait == PlcWait(since_s=0.0, clock_repeats=2)
    again = Lockstep(5.0, 0.25).look(verdict.wait, 2.0)
    assert again.repeat_clock and again.wait.clock_repeats == 3


def test_the_default_repeat_is_a_quarter_second():
    assert Lockstep().clock_repeat_s == 0.25
    assert Lockstep().plc_timeout_s == 5.0


def test_past_the_timeout_the_step_is_taken_without_the_plc():
    lockstep, wait = Lockstep(5.0, 0.25), PlcWait(since_s=0.0, clock_repeats=21)   # repeats due past 5.25 s
    assert not lockstep.look(wait, 5.0).step_anyway                                 # 5 s is not more than 5 s
    assert lockstep.look(wait, 5.01) == WaitVerdict(wait, repeat_clock=False, step_anyway=True)
    late = lockstep.look(wait, 5.3)                                                 # a repeat due too
    assert late.repeat_clock and late.step_anyway and late.wait.clock_repeats == 22


def test_a_late_plc_is_waited_for_then_stepped_on():
    """The PLC joins after the simulator published /clock T: the step waits and the clock is
    said again; the answer stamped T then arrives, is stepped on at once and becomes current."""
    assert not settle(T, T - STEP, []).known
    assert Lockstep(5.0, 0.25).look(PlcWait(since_s=10.0), 10.3).repeat_clock
    assert answers_clock(T, T)
    assert settle(T, T - STEP, [T]) == Settled(taken=1, peek_first=False, known=True)


def test_a_plc_answering_after_the_timeout_only_catches_up():
    """The simulator stepped past T without it and waits at T + STEP: the late answer for T
    becomes current, and the step still waits for the state for T + STEP."""
    assert answers_clock(T, T + STEP)
    assert settle(T + STEP, T - STEP, [T]) == Settled(taken=1, peek_first=False, known=False)


# --- validation -------------------------------------------------------------------------------
@pytest.mark.parametrize(("make", "message"), [
    (lambda: StartGate(min_vibration_subscribers=-1), r"min_vibration_subscribers=-1 refused: allowed an int 0–100"),
    (lambda: StartGate(min_state_subscribers=101), r"min_state_subscribers=101 refused: allowed an int 0–100"),
    (lambda: StartGate(min_state_subscribers=1.0), r"min_state_subscribers=1\.0 refused: allowed an int 0–100"),
    (lambda: Pace(-0.5), r"real_time_factor=-0\.5 refused: allowed 0–10000"),
    (lambda: Pace(True), r"real_time_factor=True refused: allowed 0–10000"),
    (lambda: Lockstep(plc_timeout_s=0.0), r"plc_timeout_s=0\.0 refused: allowed 0\.01–600"),
    (lambda: Lockstep(clock_repeat_s=0.0), r"clock_repeat_s=0\.0 refused: allowed 0\.001–60"),
    (lambda: PlcWait(0.0, clock_repeats=0), r"clock_repeats=0 refused: allowed an int ≥ 1"),
])
def test_a_rule_out_of_range_is_refused_naming_the_field_the_range_and_the_value(make, message):
    with pytest.raises(PlcInputError, match=message):
        make()


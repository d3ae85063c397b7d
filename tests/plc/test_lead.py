"""The PLC's lead: how far ahead of /clock and of the probe it may tick, its reaction bound, and
the probe's age judged at the simulator's clock (`PlcLogic.tick(stamp_ns, probe_judged_ns)`).
Expected values are written by hand."""

import pytest

from tbm_rig_ros.plc import Mode, PlcInputError, PlcLogic, parse_program
from tbm_rig_ros.plc.lead import Lead

S = 1_000_000_000
STEP = S // 10
GOOD_C = 25.0     # a body temperature well inside the limits (chosen)


def test_the_horizon_is_the_lead_beyond_the_clock_and_beyond_the_newest_reading():
    lead, timeout = Lead(32), 10 * S                                        # a lead shorter than the timeout
    assert lead.horizon_ns(STEP, 10 * S, None, timeout) == 10 * S + 32 * STEP     # no probe to wait for
    assert lead.horizon_ns(STEP, 10 * S, 9 * S, timeout) == 9 * S + 32 * STEP     # the probe lags: it paces
    assert lead.horizon_ns(STEP, 10 * S, 11 * S, timeout) == 10 * S + 32 * STEP   # the clock paces


def test_past_the_newest_reading_the_horizon_stays_a_step_inside_the_probe_timeout():
    """A lead of 3.2 s (32 steps of 0.1 s) against the 3 s probe timeout: at most 2.9 s past the
    newest reading, so that a healthy probe a few steps behind never looks 3 s old."""
    assert Lead(32).horizon_ns(STEP, 10 * S, 9 * S, 3 * S) == 9 * S + 29 * STEP
    assert Lead(32).horizon_ns(S, 100 * S, 99 * S, 3 * S) == 101 * S      # 1 s steps: 2 s past it


def test_lockstep_has_no_horizon_beyond_the_clock_and_a_one_step_bound():
    assert Lead(0).horizon_ns(STEP, 10 * S, 9 * S, 3 * S) == 9 * S          # min(clock, reading)
    assert Lead(0).bound_ns(STEP) == STEP
    assert Lead(32).bound_ns(STEP) == 33 * STEP                             # 3.3 s of rig time


@pytest.mark.parametrize("ticks", [-1, 1001, 2.5, True])
def test_a_lead_out_of_range_is_refused_naming_the_value(ticks):
    with pytest.raises(PlcInputError, match=rf"lead_ticks={ticks!r} refused: allowed an int 0 \(lockstep\)–1000"):
        Lead(ticks)


# -- the probe's age judged at the simulator's clock -------------------------------------------------

def _leading_plc(last_reading_s: float) -> PlcLogic:
    """A PLC cutting (5000 N, 20 rpm, 60 s) with a good reading every 0.1 s tick up to and
    including `last_reading_s`; the probe's timeout is the default 3 s."""
    logic = PlcLogic()
    logic.run_program(parse_program({"steps": [{"thrust_n": 5000, "speed_rpm": 20, "duration_s": 60}]}))
    for k in range(round(last_reading_s * 10) + 1):
        logic.read_probe(k * STEP, GOOD_C)
        logic.tick(k * STEP)
    return logic


def test_a_tick_ahead_of_the_clock_judges_the_probe_at_the_clock():
    """Reading at 10.0 s, the PLC ticking at 13.5 s while the simulator is at 12.0 s: 2.0 s old at
    the clock (allowed 3 s), though 3.5 s older than the tick."""
    logic = _leading_plc(10.0)
    snap = logic.tick(135 * STEP, probe_judged_ns=120 * STEP)
    assert (snap.mode, snap.stamp_ns, snap.thrust_n) == (Mode.RUNNING, 135 * STEP, 5000.0)


def test_the_age_is_the_judged_clock_less_the_reading_not_the_tick_less_it():
    logic = _leading_plc(10.0)
    snap = logic.tick(125 * STEP, probe_judged_ns=135 * STEP)
    assert snap.mode == Mode.FAULT
    assert snap.status == "FAULT: no body probe reading for 3.50 s (allowed 3 s)"


def test_without_a_judged_clock_the_age_is_judged_at_the_tick():
    logic = _leading_plc(10.0)
    assert logic.tick(130 * STEP).mode == Mode.RUNNING                 # 3.0 s: allowed
    snap = logic.tick(131 * STEP)
    assert snap.status == "FAULT: no body probe reading for 3.10 s (allowed 3 s)"


def test_a_leading_plc_faults_a_silent_probe_at_the_same_clock_as_lockstep():
    """Silent after 10.0 s: lockstep faults at the tick at 13.1 s, the first clock with the reading
    more than 3 s old. Leading by 32 steps, at clock 13.0 s the PLC ticks on to the horizon,
    13.0 + 3.2 = 16.2 s, judged at 13.0 s: RUNNING; its next tick (16.3 s), judged at clock 13.1 s,
    faults, within the reaction bound 13.1 + 3.3 s."""
    lockstep, leading = _leading_plc(10.0), _leading_plc(10.0)
    for k in range(101, 131):
        lockstep.tick(k * STEP)
        leading.tick(k * STEP)
    assert lockstep.tick(131 * STEP).mode == Mode.FAULT
    horizon_ns = Lead(32).horizon_ns(STEP, 130 * STEP, None)
    assert horizon_ns == 162 * STEP
    ahead = [leading.tick(k * STEP, probe_judged_ns=130 * STEP) for k in range(131, 163)]
    assert {s.mode for s in ahead} == {Mode.RUNNING}
    snap = leading.tick(163 * STEP, probe_judged_ns=131 * STEP)
    assert snap.mode == Mode.FAULT and snap.status == "FAULT: no body probe reading for 3.10 s (allowed 3 s)"
    assert 163 * STEP <= 131 * STEP + Lead(32).bound_ns(STEP)


def test_an_over_temperature_reading_faults_at_once_whatever_the_judged_clock():
    logic = _leading_plc(10.0)
    logic.read_probe(120 * STEP, 120.5)                                # limit 120 °C (RigLimits)
    snap = logic.tick(135 * STEP, probe_judged_ns=120 * STEP)
    assert snap.status == "FAULT: over-temperature: body 120.5 °C > 120 °C"

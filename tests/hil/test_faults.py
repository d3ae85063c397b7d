"""What a scheduled fault does to a sensor's blocks and readings (`hil.faults`)."""

from __future__ import annotations

import numpy as np
import pytest

from tbm_rig_ros.hil.faults import (Block, Fault, FaultKind, apply_to_block, apply_to_reading, events,
                                    fault_state)

MS = 1_000_000
RATE_HZ = 1000.0   # a sample per ms: sample k of a block stamped t is at t + k ms


def _block(stamp_ms: int, n: int = 10, value: float = 1.0) -> Block:
    return Block(stamp_ms * MS, np.full(n, value) + np.arange(n), RATE_HZ)


def _fault(kind: FaultKind, start_ms: int, duration_ms: int, target: str = "dh5980_x", **extra) -> Fault:
    return Fault(kind, target, start_ms * MS, duration_ms * MS, **extra)


def test_a_dropout_drops_the_blocks_that_start_inside_it():
    state = fault_state([_fault(FaultKind.DROPOUT, 10, 20)], "dh5980_x")
    kept = [apply_to_block(state, _block(t))[1] is not None for t in (0, 10, 20, 29, 30)]
    assert kept == [True, False, False, False, True]


def test_nan_and_spike_act_sample_by_sample():
    state = fault_state([_fault(FaultKind.NAN, 3, 2), _fault(FaultKind.SPIKE, 7, 1, magnitude=50.0)], "dh5980_x")
    _, out = apply_to_block(state, _block(0))
    assert out is not None
    assert np.isnan(out.samples[3:5]).all() and np.isfinite(np.delete(out.samples, [3, 4])).all()
    assert out.samples[7] == 58.0 and out.samples[6] == 7.0 and out.samples[8] == 9.0


def test_stuck_holds_the_last_value_put_out_across_blocks():
    state = fault_state([_fault(FaultKind.STUCK, 10, 15)], "dh5980_x")
    state, first = apply_to_block(state, _block(0))        # 1…10, all before the fault
    state, second = apply_to_block(state, _block(10))       # inside from its first sample
    state, third = apply_to_block(state, _block(20))        # inside up to sample 4
    assert first is not None and second is not None and third is not None
    assert (second.samples == 10.0).all()
    assert (third.samples[:5] == 10.0).all() and list(third.samples[5:]) == [6.0, 7.0, 8.0, 9.0, 10.0]


def test_clock_skew_moves_stamps_only_while_active():
    state = fault_state([_fault(FaultKind.CLOCK_SKEW, 1000, 2000, offset_ns=5 * MS, skew_ppm=1000.0)], "dh5980_x")
    stamps = [apply_to_block(state, _block(t))[1].stamp_ns for t in (0, 1000, 2000, 3000)]
    assert stamps == [0, 1005 * MS, 2000 * MS + 5 * MS + 1 * MS, 3000 * MS]


def test_a_silent_probe_says_nothing_and_the_origin_shifts_the_schedule():
    state = fault_state([_fault(FaultKind.SILENT, 2000, 3000, target="thermo_body")], "thermo_body",
                        origin_ns=10_000 * MS)
    heard = [apply_to_reading(state, t * MS, 25.0)[1] for t in (11_000, 12_000, 14_999, 15_000)]
    assert heard == [(11_000 * MS, 25.0), None, None, (15_000 * MS, 25.0)]


def test_faults_of_other_nodes_are_left_out():
    state = fault_state([_fault(FaultKind.NAN, 0, 10, target="dh5980_y")], "dh5980_x")
    assert state.faults == () and apply_to_block(state, _block(0))[1] is not None


def test_events_are_in_time_order_an_end_before_a_start():
    a, b = _fault(FaultKind.NAN, 0, 10), _fault(FaultKind.DROPOUT, 10, 5)
    found = [(e.t_ns // MS, e.starts, e.fault is a) for e in events([b, a], origin_ns=100 * MS)]
    assert found == [(100, True, True), (110, False, True), (110, True, False), (115, False, False)]


@pytest.mark.parametrize("n", [0, 1])
def test_an_empty_or_one_sample_block_passes(n):
    state = fault_state([_fault(FaultKind.SPIKE, 0, 10, magnitude=1.0)], "dh5980_x")
    _, out = apply_to_block(state, _block(0, n=n))
    assert out is not None and out.samples.size == n and (n == 0 or out.samples[0] == 2.0)

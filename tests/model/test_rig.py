"""Behaviour of the RigModel interface: time grid, idle states, reproducibility, speed."""

from __future__ import annotations

import dataclasses
import math
import pathlib
import time

import numpy as np
import pytest

from tbm_rig_ros.model import BearingSnapshot, Node, OperatingPoint, RigModel, RigParameters, predict_steady
from tbm_rig_ros.model import rig as rig_module

OP_5000 = OperatingPoint(radial_load_n=5000.0, speed_rpm=20.0, interference_um=30.0)
MSG = pathlib.Path(__file__).resolve().parents[2] / "msg_schemas" / "tbm_rig_msgs" / "msg" / "BearingState.msg"


def _msg_fields() -> list[str]:
    names = []
    for line in MSG.read_text().splitlines():
        words = line.split("#")[0].split()
        if len(words) == 2 and words[0] != "std_msgs/Header":
            names.append(words[1])
    return [n for n in names if n != "sequence"]


def test_snapshot_fields_are_the_message_fields():
    assert [f.name for f in dataclasses.fields(BearingSnapshot)] == _msg_fields()


def test_steps_tile_the_sample_grid():
    model = RigModel()
    duration, fs = 0.0123457, 20000.0            # 246.914 samples per step
    expected_first = 0
    for _ in range(37):
        result = model.step(OP_5000, duration)
        assert result.first_sample_index == expected_first
        assert result.seat_x_mps2.size in (246, 247) and result.disc_y_mps2.size == result.seat_x_mps2.size
        expected_first += result.seat_x_mps2.size
        assert result.end_time_ns == model.time_ns
    assert isinstance(model.time_ns, int) and model.time_ns == 37 * 12345700
    assert expected_first == math.ceil(model.time_ns * fs / 1e9)


def test_twenty_steps_equal_one_step():
    # The network step is exact for a constant heat; the friction heat follows the roller loads, which
    # follow the temperatures, and is held at its start-of-step value: 20 short steps see the rising
    # preload sooner (issue 12), so the rises agree to 0.1 %, not to rounding. Vibration matches to the
    # tiny per-step change of the VC amplitude (the bearing stiffness follows the temperatures).
    one, many = RigModel(), RigModel()
    whole = one.step(OP_5000, 1.0)
    parts = [many.step(OP_5000, 0.05) for _ in range(20)]
    np.testing.assert_allclose(many.temperatures_c - 20.0, one.temperatures_c - 20.0, rtol=1e-3)
    seat = np.concatenate([p.seat_x_mps2 for p in parts])
    np.testing.assert_allclose(seat, whole.seat_x_mps2, rtol=0, atol=1e-5)
    assert many.time_ns == one.time_ns == 10**9


@pytest.mark.parametrize("op", [OperatingPoint(radial_load_n=0.0, speed_rpm=0.0, interference_um=30.0), OperatingPoint(radial_load_n=0.0, speed_rpm=20.0, interference_um=-50.0),
                                OperatingPoint(radial_load_n=8000.0, speed_rpm=0.0, interference_um=60.0), OperatingPoint(radial_load_n=0.0, speed_rpm=0.0, interference_um=0.0)])
def test_idle_states_are_finite_and_still(op):
    result = RigModel().step(op, 0.5)
    values = dataclasses.astuple(result.snapshot)
    assert all(math.isfinite(v) for v in values)
    assert not result.seat_x_mps2.any() and not result.disc_y_mps2.any()


def test_zero_speed_has_no_rolling_heat():
    assert RigModel().step(OperatingPoint(radial_load_n=8000.0, speed_rpm=0.0, interference_um=30.0), 1.0).snapshot.heat_w == 0.0


def test_snapshot_types_suit_a_ros_message():
    snapshot = RigModel().step(OP_5000, 0.05).snapshot
    for f in dataclasses.fields(snapshot):
        value = getattr(snapshot, f.name)
        assert type(value) is (int if f.name == "loaded_rollers" else float), f.name


def test_same_seed_same_signal_other_seed_other_signal():
    a, b, c = RigModel(), RigModel(), RigModel(RigParameters(seed=1))
    xa, xb, xc = (m.step(OP_5000, 0.5).seat_x_mps2 for m in (a, b, c))
    np.testing.assert_array_equal(xa, xb)
    assert not np.allclose(xa, xc)


def test_long_run_reaches_predicted_steady_state():
    params = RigParameters(sample_rate_hz=1000.0)     # 3 h of vibration samples at 20 kHz is slow
    model = RigModel(params)
    for _ in range(180):
        model.step(OP_5000, 60.0)
    steady = predict_steady(OP_5000, params, vibration_duration_s=0.0)
    assert model.temperatures_c[Node.ROLLERS] == pytest.approx(steady.snapshot.roller_temperature_c, abs=1e-3)
    assert model.temperatures_c[Node.HUB] == pytest.approx(steady.hub_temperature_c, abs=1e-3)


def test_prediction_uses_another_seed_than_the_run():
    steady = predict_steady(OP_5000, vibration_duration_s=0.0)
    assert steady.vibration_seed != RigParameters().seed


def test_a_step_at_a_steady_operating_point_solves_once_and_reuses_the_pair(monkeypatch):
    """What a step costs, counted rather than timed (benchmarks/dynamics.py times it): one quasi-static
    state per step (the next step's heat comes from this step's end state), and the pair's equilibrium
    solved only for a clearance not met before (cached on CLEARANCE_QUANTUM_M)."""
    calls = []
    quasi_static = rig_module._quasi_static

    def counted(*args):
        calls.append(args)
        return quasi_static(*args)
    monkeypatch.setattr(rig_module, "_quasi_static", counted)
    model = RigModel()
    model.step(OP_5000, 0.05)
    calls.clear()
    misses_before = rig_module._pair_loads_cached.cache_info().misses
    snapshots = [model.step(OP_5000, 0.05).snapshot for _ in range(200)]
    clearances = {round(s.clearance_um * 1e-6 / rig_module.CLEARANCE_QUANTUM_M) for s in snapshots}
    assert len(calls) == 200
    assert 1 < len(clearances) < 200                    # warming: the clearance moves, by a few nm
    assert rig_module._pair_loads_cached.cache_info().misses - misses_before <= len(clearances)


def test_prediction_is_fast():
    start = time.process_time()
    predict_steady(OP_5000)
    assert time.process_time() - start < 1.0


def test_without_vibration_the_thermal_state_is_the_same_and_no_samples_come_out():
    full, thermal = RigModel(), RigModel(vibration=False)
    for _ in range(4):
        a = full.step(OP_5000, 0.5)
        b = thermal.step(OP_5000, 0.5)
    assert b.seat_x_mps2.size == 0 and b.disc_y_mps2.size == 0
    assert a.seat_x_mps2.size == 10000
    assert b.snapshot == a.snapshot
    assert thermal.time_ns == full.time_ns == 2_000_000_000

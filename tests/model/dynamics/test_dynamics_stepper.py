"""DynamicsStepper (the simulator's block-by-block fast solver) against simulate(FAST)."""

from __future__ import annotations

import numpy as np
import pytest

from tbm_rig_ros.model import OperatingPoint, RigModel, RigParameters
from tbm_rig_ros.model.dynamics import DynamicsConfig, Solver, simulate
from tbm_rig_ros.model.dynamics.stepper import CLEARANCE_QUANTUM_M, DynamicsStepper
from tbm_rig_ros.model.stiffness import cold_clearance_m

FS = 20000.0
N = 40000
AGREEMENT = 0.005  # max |difference| / peak against the one-shot fast solver


@pytest.fixture(scope="module")
def clearance_m():
    c = cold_clearance_m(RigParameters(), 30.0)
    return round(c / CLEARANCE_QUANTUM_M) * CLEARANCE_QUANTUM_M


def run(block: int, clearance: float) -> np.ndarray:
    stepper = DynamicsStepper(RigParameters(), FS, seed=0)
    out, k = [], 0
    while k < N:
        n = min(block, N - k)
        out.append(stepper.step(5000.0, 20.0, 30.0, clearance, k, n)[0])
        k += n
    return np.concatenate(out)


def test_output_does_not_depend_on_block_size(clearance_m):
    a, b = run(1000, clearance_m), run(777, clearance_m)
    # equal to rounding (the cage phase is accumulated per block): 1e-9 m/s² against ~2 m/s² peaks
    assert np.max(np.abs(a - b)) < 1e-9


def test_agrees_with_the_one_shot_fast_solver(clearance_m):
    ref = simulate(DynamicsConfig(5000.0, 20.0, 30.0, clearance_m=clearance_m), N / FS, Solver.FAST, seed=0)
    ours = run(1000, clearance_m)
    assert np.max(np.abs(ours - ref.seat_x_mps2)) / np.max(np.abs(ref.seat_x_mps2)) < AGREEMENT


def test_rig_model_with_dynamics_through_a_ramp_and_standstill():
    model = RigModel(dynamics=True)
    peaks = []
    for k in range(60):  # idle, ramp 0 → 5000 N at 20 rpm, hold
        load = min(5000.0, max(0.0, (k - 10) * 250.0))
        speed = 0.0 if k < 5 else 20.0
        result = model.step(OperatingPoint(radial_load_n=load, speed_rpm=speed, interference_um=30.0), 0.05)
        assert result.seat_x_mps2.size == 1000 and np.all(np.isfinite(result.seat_x_mps2))
        peaks.append(np.max(np.abs(result.seat_x_mps2)))
    assert max(peaks[:5]) < 1e-9          # standing still and unloaded: no vibration (to rounding)
    assert 0.3 < max(peaks[40:]) < 5.0    # cutting at 5000 N: of the paper's order (2.5 m/s²)

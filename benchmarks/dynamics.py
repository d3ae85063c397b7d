"""Benchmark of the cutter-bearing dynamics: real-time factors, fast/transient agreement, step halving.

Run: ``.venv/bin/python benchmarks/dynamics.py``. Writes benchmarks/results/dynamics.json.
Real-time factor = simulated seconds / wall seconds (two channels at 20 kHz, one process, one core);
medians of REPEATS runs after a warm-up (numba compilation excluded), measured side by side. Every
path carries the rig structure (4 modes), the path's periodic forcing and the bearing's waviness
and roller scatter. ``stepper_rtf`` is the simulator node's own stepping path
(``RigModel.step`` with the dynamics stepper, 50 ms blocks, the thermal and quasi-static state
included), ``fast_rtf`` the one-shot ``simulate``. Targets (issue 13): stepper and fast >= 50,
transient >= 2. The baseline beside them: the same stepper with the bearing errors and the periodic
forcing switched off (the structure kept), to show what they cost.
"""

from __future__ import annotations

import json
import os
import platform
import statistics
import time
from pathlib import Path

from scipy.signal import butter, sosfiltfilt

import dataclasses

from tbm_rig_ros.analysis.spectra import order_amplitudes, peak, rms
from tbm_rig_ros.model import OperatingPoint, RigModel, RigParameters
from tbm_rig_ros.model.dynamics import DynamicsConfig, Solver, simulate
from tbm_rig_ros.model.periodic import PeriodicForcing

DURATION_S = 5.0
REPEATS = 3
SAMPLE_RATE_HZ = 20000.0
BAND_HZ = (10.0, 2000.0)
SEED = 7
RESULTS = Path(__file__).resolve().parent / "results" / "dynamics.json"


def _timed(config, solver, **kwargs):
    walls, result = [], None
    for _ in range(REPEATS):
        start = time.perf_counter()
        result = simulate(config, DURATION_S, solver, sample_rate_hz=SAMPLE_RATE_HZ, seed=SEED, **kwargs)
        walls.append(time.perf_counter() - start)
    return result, DURATION_S / statistics.median(walls)


STEP_S = 0.05
NO_ERRORS = PeriodicForcing(include_ring_runout=False, include_rock_path=False, include_waviness=False,
                            include_roller_scatter=False)


def _stepper_rtf(rig: RigParameters) -> float:
    """The simulator's stepping path: RigModel.step with the dynamics stepper, 50 ms blocks."""
    op = OperatingPoint(radial_load_n=5000.0, speed_rpm=20.0, interference_um=25.0)
    walls = []
    for _ in range(REPEATS):
        model = RigModel(rig, dynamics=True)
        model.step(op, STEP_S)   # the operating point's caches, outside the timing
        start = time.perf_counter()
        for _ in range(int(DURATION_S / STEP_S)):
            model.step(op, STEP_S)
        walls.append(time.perf_counter() - start)
    return DURATION_S / statistics.median(walls)


def _metrics(result, channel):
    x = getattr(result, channel)
    band = sosfiltfilt(butter(4, BAND_HZ, btype="band", fs=result.sample_rate_hz, output="sos"), x)
    third = order_amplitudes(x, result.sample_rate_hz, result.roller_pass_hz, (3,)).amplitudes[0]
    return {"rms_mps2": rms(band), "peak_mps2": peak(band), "order3_mps2": float(third)}


def _change(a, b):
    return {k: abs(a[k] - b[k]) / abs(b[k]) for k in a}


def main() -> None:
    config = DynamicsConfig(radial_load_n=5000.0, speed_rpm=20.0, interference_um=25.0)
    for solver in Solver:  # warm-up: compile / load the numba cache
        simulate(config, 0.01, solver)
    stepper_rtf = _stepper_rtf(RigParameters())
    stepper_plain_rtf = _stepper_rtf(dataclasses.replace(RigParameters(), periodic=NO_ERRORS))
    fast, fast_rtf = _timed(config, Solver.FAST)
    fixed, fixed_rtf = _timed(config, Solver.TRANSIENT_FIXED)
    adaptive, adaptive_rtf = _timed(config, Solver.TRANSIENT_ADAPTIVE)
    halved = simulate(config, DURATION_S, Solver.TRANSIENT_FIXED, step_s=0.5 * fixed.step_s,
                      sample_rate_hz=SAMPLE_RATE_HZ, seed=SEED)
    channels = ("seat_x_mps2", "disc_y_mps2")
    metrics = {name: {ch: _metrics(r, ch) for ch in channels}
               for name, r in (("fast", fast), ("transient_fixed", fixed), ("transient_adaptive", adaptive),
                               ("transient_fixed_half_step", halved))}
    agreement = {ch: _change(metrics["fast"][ch], metrics["transient_fixed"][ch]) for ch in channels}
    halving = {ch: _change(metrics["transient_fixed"][ch], metrics["transient_fixed_half_step"][ch]) for ch in channels}
    step_halving_change = max(max(v["peak_mps2"], v["order3_mps2"]) for v in halving.values())
    report = {
        "fast_rtf": fast_rtf, "transient_rtf": fixed_rtf, "transient_adaptive_rtf": adaptive_rtf,
        "stepper_rtf": stepper_rtf, "stepper_without_errors_rtf": stepper_plain_rtf,
        "step_halving_change": step_halving_change,
        "fast_vs_transient_max_relative_difference": max(max(v.values()) for v in agreement.values()),
        "fast_vs_transient": agreement, "step_halving": halving, "metrics": metrics,
        "transient_step_s": fixed.step_s, "contact_natural_frequency_hz": fixed.contact_natural_frequency_hz,
        "adaptive_steps": adaptive.steps, "penetration_mm": fixed.penetration_m * 1e3,
        "rolling_force_n": fixed.rolling_force_n, "clearance_um": fixed.clearance_m * 1e6,
        "duration_s": DURATION_S, "repeats": REPEATS, "sample_rate_hz": SAMPLE_RATE_HZ,
        "operating_point": {"radial_load_n": 5000.0, "speed_rpm": 20.0, "interference_um": 25.0},
        "machine": {"python": platform.python_version(), "cpus": os.cpu_count()},
    }
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(json.dumps(report, indent=2, default=float) + "\n")
    print(f"stepper (node path) real-time factor {stepper_rtf:6.1f}x  (target >= 50); without bearing errors "
          f"and periodic forcing {stepper_plain_rtf:.1f}x (ratio {stepper_rtf / stepper_plain_rtf:.2f})")
    print(f"FAST real-time factor              {fast_rtf:8.1f}x  (target >= 50)")
    print(f"TRANSIENT_FIXED real-time factor   {fixed_rtf:8.1f}x  (target >= 2), step {fixed.step_s * 1e6:.2f} us, "
          f"f_n {fixed.contact_natural_frequency_hz:.0f} Hz")
    print(f"TRANSIENT_ADAPTIVE real-time factor{adaptive_rtf:8.1f}x  ({adaptive.steps} steps)")
    for ch in channels:
        a, h = agreement[ch], halving[ch]
        print(f"{ch}: fast vs transient  rms {a['rms_mps2']:.2e}  peak {a['peak_mps2']:.2e}  3X {a['order3_mps2']:.2e};"
              f"  step halving  peak {h['peak_mps2']:.2e}  3X {h['order3_mps2']:.2e}")
        m = metrics["transient_fixed"][ch]
        print(f"   transient: rms {m['rms_mps2']:.3f}  peak {m['peak_mps2']:.3f}  3X {m['order3_mps2']:.4f} m/s^2")
    print(f"step_halving_change {step_halving_change:.2e}; wrote {RESULTS}")


if __name__ == "__main__":
    main()

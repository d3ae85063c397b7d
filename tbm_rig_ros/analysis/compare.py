"""Measured vs model for the operating point recorded in a bag: its longest hold.

The hold is the longest of `holds.find_holds` (thrust and speed at their set-points); the window
is that hold minus `SETTLE_S` at its start. The model column is `replay.replay` of the recorded PLC
history (the same replay the paper report uses, with its own chipping seed): a prediction for the
same operating point, not a copy of the simulated signal. Acceleration is compared inside the
DH5980's nominal band (the sensor model with no gain error and no noise) over the window.
Temperatures compare the probe's last reading in the window with the model's body node at that
time.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

import tbm_rig_ros.analysis.replay as rp
from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.holds import Hold, find_holds
from tbm_rig_ros.analysis.recorded import RecordedRun, load_run
from tbm_rig_ros.analysis.recorded_model import model_check
from tbm_rig_ros.analysis.streaming import DEFAULT_BUDGET, MemoryBudget, Moments, moments
from tbm_rig_ros.model import OperatingPoint, SteadyPrediction, predict_steady
from tbm_rig_ros.model.profile_file import ProfileFile

SETTLE_S = 1.0
"""Left out at the start of the hold: the structure's and the sensor's transients."""


@dataclass(frozen=True)
class Row:
    quantity: str
    unit: str
    measured: float
    model: float | None

    @property
    def difference(self) -> float | None:
        return None if self.model is None else self.measured - self.model

    @property
    def difference_pct(self) -> float | None:
        if self.model is None or self.model == 0:
            return None
        return 100.0 * (self.measured - self.model) / self.model


@dataclass(frozen=True)
class Analysis:
    run: RecordedRun
    operating_point: OperatingPoint
    window_ns: tuple[int, int]
    rows: tuple[Row, ...]
    steady: SteadyPrediction      # the model's steady state at the operating point (no run needed)
    findings: tuple[str, ...] = ()  # e.g. the replay's model is not the recording's (`recorded_model`)


def analyse_bag(path: Path, profile_file: ProfileFile | None = None, rig: str | None = None,
                budget: MemoryBudget = DEFAULT_BUDGET) -> Analysis:
    """`rig`: the namespace of the rig to analyse in a bag of several (`recorded.rig_namespaces`).
    Memory stays within `budget` whatever the bag's length: one pass keeps the accelerometer
    samples on disk, the window is read back in chunks and the replay keeps running statistics."""
    return analyse_run(load_run(path, rig), profile_file, budget)


def analyse_run(run: RecordedRun, profile_file: ProfileFile | None = None,
                budget: MemoryBudget = DEFAULT_BUDGET) -> Analysis:
    """`profile_file`: replay that file's model instead of the bag's `model_profile`."""
    if run.plc is None or len(run.plc.stamps_ns) < 2:
        raise AnalysisError(f"{run.path}: no /rig/plc/state (PlcState) messages; "
                            "the operating history comes from the PLC")
    hold = longest_hold(run)
    window = (hold.start_ns + round(SETTLE_S * 1e9), hold.end_ns)
    op = OperatingPoint(radial_load_n=hold.radial_load_n, speed_rpm=hold.speed_rpm,
                        interference_um=hold.interference_um)
    params = rp.vibration_parameters(run, profile_file)
    model, predicted = rp.replay_moments(run, params, window, dynamics=rp.uses_dynamics(run),
                                         memory_mb=budget.memory_mb)
    rows = (_temperature_rows(run, model, window) + _accel_rows(run, predicted, window, budget.chunk_samples)
            + _count_rows(run))
    findings = tuple(f for f in [model_check(run, params).finding()] if f)
    return Analysis(run, op, window, tuple(rows), predict_steady(op, params, vibration_duration_s=0.0), findings)


def longest_hold(run: RecordedRun) -> Hold:
    """The run's longest hold (the first of equals)."""
    holds = find_holds(run.plc)
    if not holds:
        stopped = f" (incomplete bag: {run.stopped.describe()})" if run.stopped else ""
        raise AnalysisError(f"{run.path}: the thrust never held a set-point long enough to compare{stopped}")
    return max(holds, key=lambda h: h.end_ns - h.start_ns)


def _temperature_rows(run: RecordedRun, model: rp.ModelReplay, window: tuple[int, int]) -> list[Row]:
    rows = []
    for topic, series in run.temperature.items():
        inside = np.flatnonzero(series.stamps_ns <= window[1])
        if inside.size == 0:
            continue
        last = inside[-1]
        t_ns = series.stamps_ns[last]
        model_c = float(model.temperature_at(rp.PROBE, t_ns))
        rows.append(Row(f"{topic} at t={(t_ns - model.start_ns) / 1e9:.0f} s", "°C",
                        float(series.values["temperature"][last]), model_c))
    return rows


def _accel_rows(run: RecordedRun, predicted: dict[str, Moments], window: tuple[int, int],
                chunk_samples: int) -> list[Row]:
    rows = []
    for topic, acc in run.accel.items():
        measured = moments(acc.chunks_between(*window, chunk_samples))
        if measured.count == 0:
            raise AnalysisError(f"{topic}: no samples inside the hold window")
        if acc.mount not in predicted:
            raise AnalysisError(f"{topic}: header.frame_id {acc.mount!r} names no mount point; "
                                f"expected one of {list(rp.MOUNTS)}")
        model = predicted[acc.mount]
        rows.append(Row(f"{topic} RMS", "m/s²", measured.rms, model.rms if model.count else None))
        rows.append(Row(f"{topic} peak", "m/s²", measured.peak, model.peak if model.count else None))
    return rows


def _count_rows(run: RecordedRun) -> list[Row]:
    return [Row(f"{s.topic} sequence gaps", "msgs", float(s.sequence_gaps), 0.0)
            for s in run.stats.values()]

"""Measured vs model for the operating history recorded in a bag.

The model column replays the recorded PLC history (thrust, speed, interference against rig time)
through the same `RigModel` the simulator runs, but with a different chipping seed: it is a
prediction for the same operating point, not a copy of the simulated signal. Acceleration is
compared inside the DH5980's nominal band (the sensor model with no gain error and no noise), over
the hold window (thrust at its set-point, after a settling time). Temperatures compare the probe's
last reading in the hold window with the model's body node at that time.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tbm_rig_ros.analysis import signals
from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.recorded import AccelSeries, RecordedRun, load_run
from tbm_rig_ros.analysis.replay import dh5980_band
from tbm_rig_ros.model import (
    OperatingPoint,
    Profile,
    RigModel,
    RigParameters,
    SteadyPrediction,
    predict_steady,
    profile_parameters,
)

REPLAY_STEP_S = 0.05
REPLAY_SEED = 1  # the simulator's default seed is 0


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

    def as_text(self) -> str:
        from tbm_rig_ros.analysis.report import text_table
        return text_table(self)


@dataclass(frozen=True)
class Replay:
    stamps_ns: np.ndarray         # end of each replay step
    body_temperature_c: np.ndarray
    accel_start_ns: int
    seat_x_mps2: np.ndarray
    disc_y_mps2: np.ndarray
    sample_rate_hz: float


def analyse_bag(path: Path) -> Analysis:
    return analyse_run(load_run(path))


def analyse_run(run: RecordedRun) -> Analysis:
    if run.plc is None or len(run.plc.stamps_ns) < 2:
        raise AnalysisError(f"{run.path}: no /rig/plc/state (PlcState) messages; "
                            "the operating history comes from the PLC")
    v = run.plc.values
    window = signals.hold_window(run.plc.stamps_ns, v["thrust_n"], v["thrust_setpoint_n"])
    if window is None:
        raise AnalysisError(f"{run.path}: the thrust never held a set-point long enough to compare")
    in_window = (run.plc.stamps_ns >= window[0]) & (run.plc.stamps_ns <= window[1])
    op = OperatingPoint(float(np.mean(v["thrust_n"][in_window])), float(np.mean(v["speed_rpm"][in_window])),
                        float(np.median(v["interference_um"][in_window])))
    sample_rate = next(iter(run.accel.values())).sample_rate_hz if run.accel else 20000.0
    params = run_parameters(run, sample_rate)
    replay = replay_history(run, window[1], params)
    rows = _temperature_rows(run, replay, window) + _accel_rows(run, replay, window) + _count_rows(run)
    return Analysis(run, op, window, tuple(rows), predict_steady(op, params, vibration_duration_s=0.0))


def run_parameters(run: RecordedRun, sample_rate_hz: float) -> RigParameters:
    """The model the run was simulated with, by the bag's custom data `model_profile` (default
    physical), with the analyser's own chipping seed."""
    profile = run.custom_data.get("model_profile", Profile.PHYSICAL.value)
    try:
        return profile_parameters(profile, RigParameters(sample_rate_hz=sample_rate_hz, seed=REPLAY_SEED))
    except ValueError as exc:
        raise AnalysisError(f"{run.path}: custom_data model_profile: {exc}") from None


def replay_history(run: RecordedRun, until_ns: int, params: RigParameters) -> Replay:
    """Run the model through the recorded PLC history from its first state to `until_ns`."""
    stamps, v = run.plc.stamps_ns, run.plc.values
    model = RigModel(params, dynamics=run.custom_data.get("vibration_model", "excitation") == "dynamics")
    t_ns, out_t, body, seat, disc = int(stamps[0]), [], [], [], []
    step_ns = round(REPLAY_STEP_S * 1e9)
    while t_ns < until_ns:
        i = max(0, int(np.searchsorted(stamps, t_ns, side="right")) - 1)
        op = OperatingPoint(float(v["thrust_n"][i]), float(v["speed_rpm"][i]), float(v["interference_um"][i]))
        result = model.step(op, REPLAY_STEP_S)
        t_ns += step_ns
        out_t.append(t_ns)
        body.append(result.snapshot.body_temperature_c)
        seat.append(result.seat_x_mps2)
        disc.append(result.disc_y_mps2)
    return Replay(np.array(out_t), np.array(body), int(stamps[0]), np.concatenate(seat),
                  np.concatenate(disc), params.sample_rate_hz)


def _temperature_rows(run: RecordedRun, replay: Replay, window: tuple[int, int]) -> list[Row]:
    rows = []
    for topic, series in run.temperature.items():
        inside = np.flatnonzero(series.stamps_ns <= window[1])
        if inside.size == 0:
            continue
        last = inside[-1]
        t_ns = series.stamps_ns[last]
        model_c = float(np.interp(t_ns, replay.stamps_ns, replay.body_temperature_c))
        rows.append(Row(f"{topic} at t={(t_ns - replay.accel_start_ns) / 1e9:.0f} s", "°C",
                        float(series.values["temperature"][last]), model_c))
    return rows


def _accel_rows(run: RecordedRun, replay: Replay, window: tuple[int, int]) -> list[Row]:
    rows = []
    for topic, acc in run.accel.items():
        measured = acc.samples_between(*window)
        if measured.size == 0:
            raise AnalysisError(f"{topic}: no samples inside the hold window")
        predicted = _model_in_band(replay, acc, window)
        rows.append(Row(f"{topic} RMS", "m/s²", signals.rms(measured), signals.rms(predicted)))
        rows.append(Row(f"{topic} peak", "m/s²", signals.peak(measured), signals.peak(predicted)))
    return rows


def _model_in_band(replay: Replay, acc: AccelSeries, window: tuple[int, int]) -> np.ndarray:
    channels = {"seat_x": replay.seat_x_mps2, "disc_y": replay.disc_y_mps2}
    if acc.mount not in channels:
        raise AnalysisError(f"{acc.topic}: header.frame_id {acc.mount!r} names no mount point; "
                            f"expected one of {sorted(channels)}")
    filtered = dh5980_band(channels[acc.mount], replay.sample_rate_hz, acc.sample_rate_hz)
    t_ns = replay.accel_start_ns + (np.arange(filtered.size) * 1e9 / acc.sample_rate_hz).astype(np.int64)
    return filtered[(t_ns >= window[0]) & (t_ns < window[1])]


def _count_rows(run: RecordedRun) -> list[Row]:
    return [Row(f"{s.topic} sequence gaps", "msgs", float(s.sequence_gaps), 0.0)
            for s in run.stats.values()]

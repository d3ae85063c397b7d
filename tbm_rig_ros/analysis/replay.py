"""The model's prediction for a recorded operating history: the PLC states replayed through `RigModel`.

Each interval between consecutive PLC states is one model step at the earlier state's operating
point (thrust, speed, interference), so the model sees the recorded ramps, holds, set-up steps and
data gaps exactly as the rig did. Variants used by the paper's comparisons: the installed
interference replaced (`interference_um`, e.g. 0 for "without interference fit"), the thermal fit
change switched off (`thermal_fit_change=False`: shaft and cone levers at the smallest allowed
1 µm, so the fit change is ~3e-5 of the physical one), vibration off (thermal only, for hours).

The model is the one the run was simulated with (`run_parameters`: the bag's custom data
`model_profile` and `vibration_model`), or the one of a profile file (`tbm-rig analyse
--profile-file`, e.g. written by `tbm-rig calibrate thermal`), but with its own chipping seed
`REPLAY_SEED`: the model column is a prediction for the same operating history, not a copy of the
simulated signal.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from scipy import signal

from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.replay_pipeline import Pipeline, pipeline_workers
from tbm_rig_ros.analysis.recorded import RecordedRun
from tbm_rig_ros.analysis.streaming import Moments
from tbm_rig_ros.model import OperatingPoint, Profile, RigModel, RigParameters, profile_parameters
from tbm_rig_ros.model.rig import BlockResult
from tbm_rig_ros.model.profile_file import ProfileFile, ProfileFileError, profile_file_parameters
from tbm_rig_ros.model.thermal_displacement import ThermalDisplacementParameters
from tbm_rig_ros.sensors import Dh5980, Dh5980Config

NODES = ("roller", "cone", "cup", "shaft", "body")
PROBE = "body"
"""The node the probe reads: the snapshot's `body_temperature_c` is `ThermalParameters.probe_node`'s."""
MOUNTS = ("seat_x", "disc_y")
NO_FIT_CHANGE_LEVER_M = 1e-6
REPLAY_SEED = 1  # the simulator's default seed is 0


@dataclass(frozen=True)
class ReplayVariant:
    """What is changed against the recorded history: None = as recorded."""

    label: str
    interference_um: float | None = None
    thermal_fit_change: bool = True


AS_RECORDED = ReplayVariant("model")
WITHOUT_INTERFERENCE = ReplayVariant("model without interference fit", interference_um=0.0)
WITHOUT_FIT_AND_THERMAL = ReplayVariant("model without thermal displacement and interference fit",
                                        interference_um=0.0, thermal_fit_change=False)


@dataclass(frozen=True)
class ModelReplay:
    variant: ReplayVariant
    stamps_ns: np.ndarray               # end of each step (a PLC stamp)
    temperatures_c: dict[str, np.ndarray]   # per node of NODES, at stamps_ns
    start_ns: int                       # model time 0; vibration sample k is at start_ns + k/fs
    seat_x_mps2: np.ndarray
    disc_y_mps2: np.ndarray
    sample_rate_hz: float
    _in_band: dict[str, np.ndarray] = field(default_factory=dict, repr=False, compare=False)

    def temperature_at(self, node: str, stamps_ns: np.ndarray) -> np.ndarray:
        return np.interp(stamps_ns, self.stamps_ns, self.temperatures_c[node])

    def channel_between(self, mount: str, start_ns: int, end_ns: int) -> np.ndarray:
        """Vibration of a mount (seat_x / disc_y) in the DH5980's nominal band, [start, end)."""
        if mount not in MOUNTS:
            raise AnalysisError(f"header.frame_id {mount!r} names no mount point; expected one of {list(MOUNTS)}")
        if mount not in self._in_band:   # filtered once per mount, not once per hold
            channel = {"seat_x": self.seat_x_mps2, "disc_y": self.disc_y_mps2}[mount]
            self._in_band[mount] = dh5980_band(channel, self.sample_rate_hz, self.sample_rate_hz)
        band = self._in_band[mount]
        t_ns = self.start_ns + (np.arange(band.size) * 1e9 / self.sample_rate_hz).astype(np.int64)
        return band[(t_ns >= start_ns) & (t_ns < end_ns)]


def run_parameters(run: RecordedRun, sample_rate_hz: float | None = None,
                   profile_file: ProfileFile | None = None) -> RigParameters:
    """The model the run was simulated with, by the bag's custom data `model_profile` (default
    physical), or `profile_file`'s (its base profile and overrides) if given, with the replay's own
    chipping seed; `sample_rate_hz` None keeps the model's default."""
    base = RigParameters(seed=REPLAY_SEED)
    if sample_rate_hz is not None:
        base = dataclasses.replace(base, sample_rate_hz=sample_rate_hz)
    if profile_file is not None:
        try:
            return profile_file_parameters(profile_file, base)
        except ProfileFileError as exc:
            raise AnalysisError(f"{run.path}: {exc}") from None
    profile = run.custom_data.get("model_profile", Profile.PHYSICAL.value)
    try:
        return profile_parameters(profile, base)
    except ValueError as exc:
        raise AnalysisError(f"{run.path}: custom_data model_profile: {exc}") from None


def uses_dynamics(run: RecordedRun) -> bool:
    """True if the run was simulated with the dynamics vibration model (custom data `vibration_model`)."""
    return run.custom_data.get("vibration_model", "excitation") == "dynamics"


def accel_rate_hz(run: RecordedRun) -> float | None:
    """The sample rate of the run's first accelerometer, None without one."""
    return next(iter(run.accel.values())).sample_rate_hz if run.accel else None


def vibration_parameters(run: RecordedRun, profile_file: ProfileFile | None = None) -> RigParameters:
    """`run_parameters` for the replays that are compared with the run's accelerometers: at their
    sample rate (`accel_rate_hz`; the model's default without one)."""
    return run_parameters(run, accel_rate_hz(run), profile_file)


def dh5980_band(true_mps2: np.ndarray, source_rate_hz: float, sample_rate_hz: float) -> np.ndarray:
    """The DH5980 model with no gain error and no noise: its band filter and decimation only."""
    sensor = Dh5980(Dh5980Config(source_rate_hz=source_rate_hz, sample_rate_hz=sample_rate_hz,
                                 gain_error_limit=0.0, noise_rms_mps2=0.0))
    return sensor.measure(np.asarray(true_mps2, dtype=float))[0]


def variant_parameters(params: RigParameters, variant: ReplayVariant) -> RigParameters:
    if variant.thermal_fit_change:
        return params
    levers = ThermalDisplacementParameters(NO_FIT_CHANGE_LEVER_M, NO_FIT_CHANGE_LEVER_M)
    return dataclasses.replace(params, thermal_displacement=levers)


def replay(run: RecordedRun, params: RigParameters, until_ns: int, variant: ReplayVariant = AS_RECORDED,
           vibration: bool = True, dynamics: bool = False, ambient_c: float | None = None) -> ModelReplay:
    """Step the model through the PLC history from its first state to the first stamp ≥ `until_ns`.

    The model starts at the first PLC state with every node at the first probe reading, or 20 °C
    without a probe (the rig starts cold). `ambient_c` None: `OperatingPoint`'s default ambient.
    The whole vibration is kept (8 bytes per sample and mount): for long windows use
    `replay_moments`."""
    seat, disc = [], []
    stamps, temps, _ = step_through(run, params, until_ns, lambda block: (seat.append(block.seat_x_mps2),
                                                                          disc.append(block.disc_y_mps2)),
                                    variant, vibration, dynamics, ambient_c)
    return ModelReplay(variant, stamps, temps, int(run.plc.stamps_ns[0]),
                       np.concatenate(seat or [np.empty(0)]), np.concatenate(disc or [np.empty(0)]),
                       params.sample_rate_hz)


def replay_moments(run: RecordedRun, params: RigParameters, window_ns: tuple[int, int],
                   dynamics: bool = False, workers: int | None = None,
                   memory_mb: int | None = None) -> tuple[ModelReplay, dict[str, Moments]]:
    """`replay` up to the window's end keeping no vibration: each mount's in-band signal (the
    DH5980 band filter run block by block, its state carried: the same samples as `dh5980_band` of
    the whole channel) is reduced to the running peak and RMS of its samples inside `window_ns`
    — what `ModelReplay.channel_between` over the window would give, in constant memory.
    `workers` 2: the vibration in a second process (`replay_pipeline`, the same numbers); None:
    by `pipeline_workers` (long histories, two cores, a `memory_mb` budget with room for it)."""
    take = WindowMoments(params.sample_rate_hz, int(run.plc.stamps_ns[0]), window_ns)
    if workers is None:
        steps = int(np.searchsorted(run.plc.stamps_ns, window_ns[1], side="left"))
        workers = pipeline_workers(steps, memory_mb)
    stamps, temps, take = step_through(run, params, window_ns[1], take, dynamics=dynamics, workers=workers)
    empty = np.empty(0)
    return ModelReplay(AS_RECORDED, stamps, temps, take.start_ns, empty, empty, params.sample_rate_hz), take.found


class WindowMoments:
    """A replay's `take`: each mount's in-band samples inside a window reduced to `Moments`
    (picklable: it may run in the pipeline's worker and come back)."""

    def __init__(self, rate_hz: float, start_ns: int, window_ns: tuple[int, int]) -> None:
        self.rate_hz, self.start_ns, self.window_ns = rate_hz, start_ns, window_ns
        self.bands = {m: BandFilter(rate_hz) for m in MOUNTS}
        self.found = {m: Moments() for m in MOUNTS}

    def __call__(self, block: BlockResult) -> None:
        k = block.first_sample_index + np.arange(block.seat_x_mps2.size)
        t_ns = self.start_ns + (k * 1e9 / self.rate_hz).astype(np.int64)
        inside = (t_ns >= self.window_ns[0]) & (t_ns < self.window_ns[1])
        for mount, channel in (("seat_x", block.seat_x_mps2), ("disc_y", block.disc_y_mps2)):
            band = self.bands[mount](channel)
            self.found[mount] = self.found[mount].add(band if inside.all() else band[inside])


class BandFilter:
    """`dh5980_band` block by block, its state carried: the DH5980's band filter (`Dh5980Config`'s
    corners and orders) at the model's rate; with no gain error, no noise and no decimation the
    sensor's output is this filter's (`Dh5980.measure` adds a zero-RMS noise draw, skipped here)."""

    def __init__(self, rate_hz: float) -> None:
        config = Dh5980Config(source_rate_hz=rate_hz, sample_rate_hz=rate_hz, gain_error_limit=0.0,
                              noise_rms_mps2=0.0)
        self._sos = np.vstack([
            signal.butter(config.highpass_order, config.highpass_corner_hz, "highpass", fs=rate_hz, output="sos"),
            signal.butter(config.lowpass_order, config.lowpass_corner_hz, "lowpass", fs=rate_hz, output="sos")])
        self._zi = np.zeros((self._sos.shape[0], 2))

    def __call__(self, true_mps2: np.ndarray) -> np.ndarray:
        if true_mps2.size == 0:
            return np.empty(0)
        out, self._zi = signal.sosfilt(self._sos, np.asarray(true_mps2, dtype=float), zi=self._zi)
        return out


BLOCK_SAMPLES = 1 << 13
"""Vibration samples per block of model steps (`RigModel.steps`): 64 kB per mount and temporary, which stays in the cache (measured: 2^13 samples ran ~1.5x faster per step than 2^16)."""
BLOCK_MAX_STEPS = 1024
"""Steps per block at most (thermal-only replays, steps without samples)."""


def step_through(run: RecordedRun, params: RigParameters, until_ns: int, take: Callable[[BlockResult], object],
                 variant: ReplayVariant = AS_RECORDED, vibration: bool = True, dynamics: bool = False,
                 ambient_c: float | None = None, workers: int = 1
                 ) -> tuple[np.ndarray, dict[str, np.ndarray], Callable[[BlockResult], object]]:
    """The replay's loop: (stamps at the end of each step, node temperatures, `take`); `take(block)`
    is given each block of steps' `BlockResult` (its vibration) as it comes. `workers` 2: the
    vibration and `take` run in a worker process, and the `take` returned is the worker's after
    the last block (it must pickle); 1: all here, `take` itself."""
    stamps, v = run.plc.stamps_ns, run.plc.values
    model = RigModel(variant_parameters(params, variant), initial_temperature_c=_initial_c(run),
                     dynamics=dynamics, vibration=vibration)
    last = min(int(np.searchsorted(stamps, until_ns, side="left")), stamps.size - 1)
    temps = {n: np.empty(last) for n in NODES}
    ambient = {} if ambient_c is None else {"ambient_temperature_c": float(ambient_c)}
    interference = v["interference_um"] if variant.interference_um is None else np.full(stamps.size,
                                                                                         variant.interference_um)
    durations_s = np.diff(stamps[:last + 1]) / 1e9
    pipe = Pipeline(model.params, model.dynamics, take) if workers > 1 and vibration else None
    try:
        for lo, hi in _blocks(durations_s, params.sample_rate_hz if vibration else 0.0):
            ops = [OperatingPoint(radial_load_n=float(v["thrust_n"][i]), speed_rpm=float(v["speed_rpm"][i]),
                                  interference_um=float(interference[i]), **ambient) for i in range(lo, hi)]
            block = model.advance_steps(ops, durations_s[lo:hi].tolist()) if pipe else \
                model.steps(ops, durations_s[lo:hi].tolist())
            for n in NODES:
                temps[n][lo:hi] = [getattr(snap, f"{n}_temperature_c") for snap in block.snapshots]
            if pipe:
                pipe.send(block)
            else:
                take(block)
        if pipe:
            take = pipe.finish()
    finally:
        if pipe:
            pipe.close()
    return stamps[1:last + 1].copy(), temps, take


def _blocks(durations_s: np.ndarray, sample_rate_hz: float) -> list[tuple[int, int]]:
    """[lo, hi) step ranges of about `BLOCK_SAMPLES` samples (at most `BLOCK_MAX_STEPS` steps)."""
    out, lo, samples = [], 0, 0.0
    for i, d in enumerate((durations_s * sample_rate_hz).tolist()):
        samples += d
        if samples >= BLOCK_SAMPLES or i + 1 - lo >= BLOCK_MAX_STEPS:
            out.append((lo, i + 1))
            lo, samples = i + 1, 0.0
    if lo < durations_s.size:
        out.append((lo, durations_s.size))
    return out


def _initial_c(run: RecordedRun) -> float:
    for series in run.temperature.values():
        if series.stamps_ns.size:
            return float(series.values["temperature"][0])
    return 20.0

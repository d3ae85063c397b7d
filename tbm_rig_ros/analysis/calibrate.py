"""`tbm-rig calibrate thermal`: the thermal network fitted to a recorded probe history.

The recorded PLC history (thrust, speed, interference) is replayed through `RigModel` by
`replay.replay` (thermal only) with trial parameters; the model's probe node
(`ThermalParameters.probe_node`), seen through a first-order probe lag of `probe_lag_s`, is compared
with every probe reading, and `scipy.optimize.least_squares` minimises the sum of squares over the
parameters of `FITTED_PARAMETERS` (in log space: each stays positive, at most `FACTOR_BOUND` from
its base value). Several bags are fitted jointly.

Why these parameters. One probe sees one node. From the rises and cool-downs of a few loads it can
tell (1) how far the probe rises per watt of heat at steady state, (2) the slow time constant of
the rise and the cool-down and (3) weakly, the shape of the approach (the mix of the two slow modes
the two paths to ambient set). The node capacities come from masses (geometry, estimated sizes)
and are kept. The heat scale sets (1) alone; the two conductances to ambient (hub and seat) set the
slow time constants and, with the heat scale, (1). The internal links (press fits, roller contacts,
25 and 3 W/K) are much stiffer and change mainly the fast modes and the differences between nodes
the probe cannot see. On the two-load history of tests/analysis/test_calibrate.py (probe on the
hub) the three fitted values come out within 0.2 % of the truth at 0.05-0.9 % (the Jacobian's
1 sigma; the stated sigma below, 0.25-4.4 %), largest correlation 0.97; a fourth, internal link fitted with them is poorly and biasedly determined
(cup-hub 22.4 +- 1.6 W/K for a true 25, hub-seat 0.24 +- 0.015 for a true 0.3) and, with the probe
on the seat, shaft-seat made the fit degenerate (correlations 0.9999). So the set is the heat scale
plus the two ambient conductances. A fit is reported as ill-conditioned when the scaled Jacobian's
condition number exceeds `CONDITION_LIMIT`, a correlation exceeds `CORRELATION_LIMIT`, a relative
uncertainty exceeds `RELATIVE_SIGMA_LIMIT` or a parameter ends on its bound.

Uncertainties (1 sigma) must cover what the fit gets wrong, not only the probe's noise. The
residuals of a probe history are far from independent: the 0.1 K quantisation of a slowly moving
reading, the probe model (the emulator's probe holds each step's end temperature over the step, so
it leads the linear replay by half a step) and whatever else the model misses stay correlated over
whole rises and cool-downs. The Jacobian's covariance s^2 (J^T J)^-1, even scaled for the lag-1
autocorrelation, was 4-7 times too small on the emulator's own 15.5 h temperature bag (heat scale
1.002 +- 0.00028 for a true 1). So sigma has three parts, in log space (sigma_value = value
sigma_log, delta method):

1. a block bootstrap over the segments (`reading_blocks`: each usable hold or cool-down with the
   readings up to the next one is a block): `BOOTSTRAP_RESAMPLES` resamples of the blocks with
   replacement, each refitted by one Gauss-Newton step from the optimum with the Jacobian there
   (u_b = u* - (J^T W J)^-1 J^T W r, W the blocks' multiplicities; 2000 take 0.03 s of CPU on
   the 15.5 h history, where one full refit from the optimum would take ~20 s, the whole fit 16 s;
   on a 1.3 h history full refits of four resamples moved 1-4 % more than the one-step ones for the
   heat scale, up to 18 % more for the seat's conductance),
   the sd of the refitted values times sqrt(G / (G - 1)) for G blocks (the bootstrap's variance of
   a mean over G blocks is (G - 1) / G of the unbiased one). It carries every error that differs
   between segments. Below `MIN_BOOTSTRAP_BLOCKS` blocks it is not made (a warning says so);
2. the Jacobian's, cov = s^2 (J^T J)^-1 with s^2 = sum r^2 / (n - p), scaled by (1 + rho) /
   (1 - rho) with rho the residuals' lag-1 autocorrelation (AR(1) effective sample size; the
   method before the bootstrap, reported as `FittedValue.jacobian_sigma`); per parameter the
   larger of 1 and 2 is kept (with the bootstrap's correlations), so a history too short for the
   bootstrap is not credited with a small one;
3. the probe's timing, an error common to every segment that no resampling sees: the shift of the
   optimum per second of probe lag (d u / d lag = -(J^T J)^-1 J^T dr/dlag, dr/dlag by a central
   difference of the lag filter on the replayed probe node) times `probe_lag_sigma_s` (default
   half the median reading interval: a reading stands for the probe at some instant within its
   sample period), added in quadrature (a rank-one covariance term).

On a synthetic 15.5 h history (the paper's temperature programme, the physical model stepped at
the emulator's 1 s and read by its probe) the fit gives heat scale 1.0013 +- 0.0018 (Jacobian
alone +- 0.00033), hub 2.505 +- 0.0096 W/K, seat 3.000 +- 0.035 W/K for 1, 2.5 and 3: 0.75, 0.56
and 0.01 sigma off; the lag term is most of sigma for the heat scale and the hub (with a
noise-free probe the fit is off by 0.16 %, 0.35 % and 0.9 % at a lag of 8 s, within 0.01 % at
7.5 s, the emulator's effective lag).
The coverage test (tests/analysis/test_calibrate_coverage.py) checks that the truth lies within
2 sigma in at least 18 of 20 perturbed cases (the Jacobian's sigma alone: 4-8 of 20).

Ambient: the replay starts every node at the first probe reading (the rig starts at ambient), and
the ambient is that reading unless given (`ambient_c`). The probe's lag is an input (default: the
project's probe model, `sensors.ThermoConfig`); for a real probe give its datasheet value.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

import numpy as np
from scipy.optimize import least_squares

import tbm_rig_ros.analysis.replay as rp
from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.holds import find_holds
from tbm_rig_ros.analysis.recorded import RecordedRun, Series, load_run
from tbm_rig_ros.analysis.table import Column, fmt, text_table
from tbm_rig_ros.model import Profile, RigParameters, profile_parameters
from tbm_rig_ros.model.profile_file import (Override, ProfileFile, ProfileFileError, leaf_value,
                                            apply_overrides)
from tbm_rig_ros.model.provenance import Kind
from tbm_rig_ros.sensors import ThermoConfig

FITTED_PARAMETERS = ("heat.heat_scale", "thermal.hub_ambient_w_per_k", "thermal.body_ambient_w_per_k")
"""The fitted set (dotted paths of RigParameters); see the module text for why these."""
OPERATING_FIELDS = ("thrust_n", "speed_rpm", "interference_um")
STEP_S = 5.0
"""Replay step between changes of the operating point. The steps are exact (matrix exponential);
the probe node is interpolated linearly between step ends, within 0.004 K of 1 s steps on the
rises and cool-downs of tests/analysis/test_calibrate.py (probe noise 0.04 K)."""
NO_THRUST_N = 50.0
"""Below this thrust the cutter makes no rock heat: a cool-down (the PLC's ramps end on 0 exactly; a
real rig's measured thrust may not)."""
MIN_SEGMENT_S = 120.0
MIN_SEGMENT_READINGS = 30
FACTOR_BOUND = 20.0
CONDITION_LIMIT = 1e3
CORRELATION_LIMIT = 0.999
RELATIVE_SIGMA_LIMIT = 0.1
DEFAULT_PROBE_LAG_S = ThermoConfig().time_constant_s
BOOTSTRAP_RESAMPLES = 2000
"""Choice: each resample is one 3x3 solve (~2000 take ~10 ms); the sd of a sd from 2000 resamples
is ~1.6 %."""
BOOTSTRAP_SEED = 0   # choice: the resamples are the same for the same bags
MIN_BOOTSTRAP_BLOCKS = 4
"""Choice: below 4 blocks the bootstrap's sd is mostly noise (its own relative sd ~ 1 / sqrt(2 (G - 1)))."""
LAG_STEP_S = 0.1   # choice: central difference step of dr/dlag (the filter is smooth in the lag)


@dataclass(frozen=True)
class Segment:
    """A hold (heat on) or a cool-down (no thrust after a hold) of a bag, with its probe readings."""

    kind: str
    start_ns: int
    end_ns: int
    readings: int

    @property
    def duration_s(self) -> float:
        return (self.end_ns - self.start_ns) / 1e9

    @property
    def usable(self) -> bool:
        return self.duration_s >= MIN_SEGMENT_S and self.readings >= MIN_SEGMENT_READINGS

    def label(self, origin_ns: int) -> str:
        return (f"{self.kind} {(self.start_ns - origin_ns) / 1e9:.0f}-{(self.end_ns - origin_ns) / 1e9:.0f} s "
                f"({self.readings} readings)")


@dataclass(frozen=True)
class FittedValue:
    path: str
    base_value: float
    value: float
    sigma: float          # 1 sigma, in the parameter's unit (the module text: all three parts)
    jacobian_sigma: float     # the Jacobian's alone (white residuals, lag-1 scaled)
    bootstrap_sigma: float    # the block bootstrap's alone (nan: not made)
    lag_sigma: float          # the probe-lag term alone

    @property
    def relative_sigma(self) -> float:
        return self.sigma / self.value if self.value else math.inf


@dataclass(frozen=True)
class BagData:
    """One bag prepared for the fit: its thinned PLC history and its probe readings."""

    run: RecordedRun
    probe_topic: str
    stamps_ns: np.ndarray
    readings_c: np.ndarray
    ambient_c: float
    segments: tuple[Segment, ...]


@dataclass(frozen=True)
class ThermalCalibration:
    base: Profile
    fitted: tuple[FittedValue, ...]
    correlation: np.ndarray
    condition_number: float
    rms_residual_c: float
    readings: int
    residual_autocorrelation: float
    sigma_inflation: float
    probe_lag_s: float
    bags: tuple[BagData, ...]
    uncertainty: SigmaMethod
    warnings: tuple[str, ...] = field(default=())
    measured: tuple[Override, ...] = field(default=())
    """Values measured on the rig and held fixed in the fit (e.g. c0 from an endplay), written with them."""

    @property
    def ill_conditioned(self) -> bool:
        return bool(self.warnings)

    def profile_file(self) -> ProfileFile:
        names = ", ".join(str(b.run.path) for b in self.bags)
        provenance = f"fitted on {names} by tbm-rig calibrate thermal"
        overrides = tuple(Override(f.path, f.value, f.sigma, Kind.CHOSEN_TO_MATCH, provenance) for f in self.fitted)
        return ProfileFile(self.base, provenance, self.measured + overrides, self.fit_record())

    def fit_record(self) -> dict:
        return {
            "method": "least squares on every probe reading (replay.replay, thermal only)",
            "sigma": self.uncertainty.record(self.fitted),
            "base_values": {f.path: f.base_value for f in self.fitted},
            "bags": [{"path": str(b.run.path), "probe_topic": b.probe_topic, "ambient_c": b.ambient_c,
                      "readings": int(b.readings_c.size),
                      "segments": [s.label(int(b.run.plc.stamps_ns[0])) for s in b.segments if s.usable]}
                     for b in self.bags if b.run.plc is not None],
            "probe_lag_s": self.probe_lag_s,
            "readings": self.readings,
            "rms_residual_c": self.rms_residual_c,
            "residual_autocorrelation": self.residual_autocorrelation,
            "sigma_inflation": self.sigma_inflation,
            "condition_number": self.condition_number,
            "correlation": [[round(float(c), 4) for c in row] for row in self.correlation],
            "warnings": list(self.warnings),
        }


@dataclass(frozen=True)
class SigmaMethod:
    """How the stated sigma was made (the module text): the bootstrap's blocks and resamples, the
    probe-lag uncertainty."""

    blocks: int
    holds: int
    cool_downs: int
    resamples: int          # 0: no bootstrap (fewer than MIN_BOOTSTRAP_BLOCKS blocks)
    failed_resamples: int   # resamples whose J^T W J was singular, left out
    probe_lag_sigma_s: float

    def text(self) -> str:
        lag = f"probe lag ± {self.probe_lag_sigma_s:g} s in quadrature"
        if not self.resamples:
            return (f"σ: Jacobian (white residuals, lag-1 scaled; {self.blocks} block(s): too few for the "
                    f"bootstrap) with {lag}")
        return (f"σ: block bootstrap over {self.blocks} segments ({self.holds} holds, {self.cool_downs} "
                f"cool-downs), {self.resamples} resamples (one Gauss-Newton refit each), at least the "
                f"Jacobian's, with {lag}")

    def record(self, fitted: Sequence[FittedValue]) -> dict:
        return {"text": self.text(), "blocks": self.blocks, "resamples": self.resamples,
                "failed_resamples": self.failed_resamples, "seed": BOOTSTRAP_SEED,
                "probe_lag_sigma_s": self.probe_lag_sigma_s,
                "parts": {f.path: {"jacobian": f.jacobian_sigma,
                                   "bootstrap": None if math.isnan(f.bootstrap_sigma) else f.bootstrap_sigma,
                                   "probe_lag": f.lag_sigma} for f in fitted}}


def thinned_history(plc: Series, step_s: float = STEP_S) -> Series:
    """The PLC history with the same piecewise-constant operating point, on fewer stamps: every
    change of thrust, speed or interference kept, and between changes one stamp every `step_s`."""
    stamps = plc.stamps_ns
    key = np.column_stack([plc.values[k] for k in OPERATING_FIELDS])
    changed = np.concatenate(([True], np.any(np.diff(key, axis=0) != 0, axis=1)))
    grid = np.arange(int(stamps[0]), int(stamps[-1]), round(step_s * 1e9), dtype=np.int64)
    new = np.union1d(np.union1d(stamps[changed], grid), stamps[-1:])
    index = np.searchsorted(stamps, new, side="right") - 1
    return Series(new, {k: v[index] for k, v in plc.values.items()})


def segments_of(plc: Series, probe_stamps_ns: np.ndarray) -> tuple[Segment, ...]:
    """Holds (`holds.find_holds`) and the cool-downs after them: thrust below `NO_THRUST_N` from
    after the hold until the thrust comes back, if that happens before the next hold."""
    def count(a: int, b: int) -> int:
        return int(np.count_nonzero((probe_stamps_ns >= a) & (probe_stamps_ns <= b)))
    found = []
    off = plc.values["thrust_n"] < NO_THRUST_N
    holds = find_holds(plc)
    for hold, following in zip(holds, [*holds[1:], None]):
        found.append(Segment("hold", hold.start_ns, hold.end_ns, count(hold.start_ns, hold.end_ns)))
        end = int(np.searchsorted(plc.stamps_ns, hold.end_ns, side="right"))
        unloaded = np.flatnonzero(off[end:])
        if unloaded.size == 0:
            continue
        first = end + int(unloaded[0])
        loaded = np.flatnonzero(~off[first:])
        last = first + int(loaded[0]) - 1 if loaded.size else off.size - 1
        a, b = int(plc.stamps_ns[first]), int(plc.stamps_ns[last])
        if following is None or a < following.start_ns:
            found.append(Segment("cool-down", a, b, count(a, b)))
    return tuple(found)


def _probe_series(run: RecordedRun, probe_topic: str | None) -> tuple[str, Series]:
    topics = {t: s for t, s in run.temperature.items() if s.stamps_ns.size}
    if not topics:
        raise AnalysisError(f"{run.path}: no probe readings (sensor_msgs/Temperature); calibration fits the "
                            "model to the probe history")
    if probe_topic is not None:
        if probe_topic not in topics:
            raise AnalysisError(f"{run.path}: no probe readings on {probe_topic}; it has {sorted(topics)}")
        return probe_topic, topics[probe_topic]
    if len(topics) > 1:
        raise AnalysisError(f"{run.path}: several probes {sorted(topics)}; choose one (--probe-topic)")
    return next(iter(topics.items()))


def prepare_bag(run: RecordedRun, probe_topic: str | None = None, ambient_c: float | None = None) -> BagData:
    """Check that the bag can calibrate (a PLC history, a probe, a usable hold or cool-down)."""
    if run.plc is None or run.plc.stamps_ns.size < 2:
        raise AnalysisError(f"{run.path}: no /rig/plc/state (PlcState) messages; the heat input comes from "
                            "the PLC history")
    topic, probe = _probe_series(run, probe_topic)
    plc = run.plc
    inside = (probe.stamps_ns >= plc.stamps_ns[0]) & (probe.stamps_ns <= plc.stamps_ns[-1])
    stamps, readings = probe.stamps_ns[inside], probe.values["temperature"][inside]
    segments = segments_of(plc, stamps)
    if not any(s.usable for s in segments):
        origin = int(plc.stamps_ns[0])
        found = ", ".join(s.label(origin) for s in segments) or "none"
        raise AnalysisError(
            f"{run.path}: no usable hold or cool-down: calibration needs a hold (thrust and speed at their "
            f"set-points) or a cool-down (no thrust after a hold) of at least {MIN_SEGMENT_S:g} s with at "
            f"least {MIN_SEGMENT_READINGS} probe readings; found: {found}")
    first = float(probe.values["temperature"][0])
    thinned = dataclasses.replace(run, plc=thinned_history(plc, STEP_S), temperature={topic: probe})
    return BagData(thinned, topic, stamps, readings, first if ambient_c is None else float(ambient_c), segments)


def probe_lag(times_s: np.ndarray, node_c: np.ndarray, lag_s: float) -> np.ndarray:
    """A first-order probe (time constant `lag_s`) on `node_c`, linear between samples (exact for
    that input), starting in equilibrium with the first sample."""
    if lag_s <= 0.0 or node_c.size == 0:
        return node_c.copy()
    out = np.empty_like(node_c)
    out[0] = node_c[0]
    h = np.diff(times_s)
    decay = np.exp(-h / lag_s)
    slope = np.diff(node_c) / np.where(h > 0, h, 1.0)
    for k in range(1, node_c.size):
        s = lag_s * slope[k - 1]
        out[k] = node_c[k] - s + (out[k - 1] - node_c[k - 1] + s) * decay[k - 1]
    return out


def predicted_node_c(bag: BagData, params: RigParameters) -> np.ndarray:
    """The model's probe node at each of the bag's probe stamps (before the probe's lag)."""
    model = rp.replay(bag.run, params, int(bag.run.plc.stamps_ns[-1]), vibration=False,  # type: ignore[union-attr]
                      ambient_c=bag.ambient_c)
    return model.temperature_at(rp.PROBE, bag.stamps_ns)


def _lagged(bag: BagData, node_c: np.ndarray, probe_lag_s: float) -> np.ndarray:
    return probe_lag((bag.stamps_ns - bag.stamps_ns[0]) / 1e9, node_c, probe_lag_s)


def predicted_probe_c(bag: BagData, params: RigParameters, probe_lag_s: float) -> np.ndarray:
    """The model's probe reading at each of the bag's probe stamps (no noise, no quantisation)."""
    return _lagged(bag, predicted_node_c(bag, params), probe_lag_s)


def reading_blocks(bags: Sequence[BagData]) -> np.ndarray:
    """The bootstrap's block of every reading (the bags' readings in order): each usable segment
    starts a block that runs to the next usable segment's start; readings before a bag's first
    usable segment belong to it."""
    out, offset = [], 0
    for bag in bags:
        starts = np.array([s.start_ns for s in bag.segments if s.usable], dtype=np.int64)
        index = np.clip(np.searchsorted(starts, bag.stamps_ns, side="right") - 1, 0, None)
        out.append(index + offset)
        offset += starts.size
    return np.concatenate(out)


def bootstrap_shifts(jac: np.ndarray, r: np.ndarray, blocks: np.ndarray, resamples: int,
                     seed: int = BOOTSTRAP_SEED) -> np.ndarray:
    """The refitted shifts u_b - u* (resamples x p) of the blocks resampled with replacement, each by
    one Gauss-Newton step from the optimum; singular resamples are left out."""
    count = int(blocks.max()) + 1
    a = np.stack([jac[blocks == k].T @ jac[blocks == k] for k in range(count)])
    g = np.stack([jac[blocks == k].T @ r[blocks == k] for k in range(count)])
    weights = np.random.default_rng(seed).multinomial(count, np.full(count, 1.0 / count), size=resamples)
    aw = np.einsum("bk,kij->bij", weights.astype(float), a)
    gw = weights @ g
    ok = np.linalg.cond(aw) < 1e12
    return -np.linalg.solve(aw[ok], gw[ok][..., None])[..., 0]


def _base_values(base: RigParameters, paths: Sequence[str]) -> np.ndarray:
    values = []
    for path in paths:
        try:
            value = leaf_value(base, path)
        except AttributeError:
            raise AnalysisError(f"fitted parameter {path!r} names no model parameter") from None
        if not isinstance(value, (int, float)) or not value > 0.0:
            raise AnalysisError(f"cannot fit {path}: its base value is {value!r}, not a positive number")
        values.append(float(value))
    return np.array(values)


def calibrate_runs(runs: Sequence[RecordedRun], base: Profile | str = Profile.PHYSICAL,
                   probe_lag_s: float = DEFAULT_PROBE_LAG_S, ambient_c: float | None = None,
                   probe_topic: str | None = None, fitted: Sequence[str] = FITTED_PARAMETERS,
                   probe_lag_sigma_s: float | None = None, measured: Sequence[Override] = ()) -> ThermalCalibration:
    """Fit `fitted` (dotted paths) jointly on every bag's probe history. `probe_lag_sigma_s`: the
    probe lag's 1-sigma uncertainty (default: half the median reading interval). `measured`: values
    measured on the rig (e.g. ``fit.adjusted_clearance_m`` from an endplay), held fixed in the fit and
    written into its profile file."""
    if not runs:
        raise AnalysisError("no bag to calibrate on")
    if not (math.isfinite(probe_lag_s) and 0.0 <= probe_lag_s <= 3600.0):
        raise AnalysisError(f"probe_lag_s must be in [0, 3600] s, got {probe_lag_s!r}")
    if probe_lag_sigma_s is not None and not (math.isfinite(probe_lag_sigma_s) and 0.0 <= probe_lag_sigma_s <= 3600.0):
        raise AnalysisError(f"probe_lag_sigma_s must be in [0, 3600] s, got {probe_lag_sigma_s!r}")
    bags = tuple(prepare_bag(r, probe_topic, ambient_c) for r in runs)
    if not any(s.usable and s.kind == "hold" for b in bags for s in b.segments):
        raise AnalysisError("no usable hold in any bag: a cool-down alone cannot tell the heat scale; "
                            f"calibration needs a hold of at least {MIN_SEGMENT_S:g} s")
    profile = Profile.parse(base)
    params0 = apply_overrides(profile_parameters(profile, RigParameters(seed=rp.REPLAY_SEED)),
                              {m.path: m.value for m in measured})
    base_values = _base_values(params0, fitted)
    readings = np.concatenate([b.readings_c for b in bags])

    def parameters(u: np.ndarray) -> RigParameters:
        return apply_overrides(params0, dict(zip(fitted, (base_values * np.exp(u)).tolist())))

    def residuals(u: np.ndarray) -> np.ndarray:
        params = parameters(u)
        return np.concatenate([predicted_probe_c(b, params, probe_lag_s) for b in bags]) - readings

    bound = math.log(FACTOR_BOUND)
    try:
        result = least_squares(residuals, np.zeros(len(fitted)), bounds=(-bound, bound), diff_step=1e-4,
                               x_scale=1.0)
    except ProfileFileError as exc:
        raise AnalysisError(f"the fit left the model's allowed range: {exc}") from None
    lag_sigma_s = default_lag_sigma_s(bags) if probe_lag_sigma_s is None else float(probe_lag_sigma_s)
    dr_dlag = _residual_lag_derivative(bags, parameters(result.x), probe_lag_s)
    summary = _summary(result, profile, fitted, base_values, bags, probe_lag_s, bound, dr_dlag, lag_sigma_s)
    return dataclasses.replace(summary, measured=tuple(measured))


def default_lag_sigma_s(bags: Sequence[BagData]) -> float:
    """Half the median interval between probe readings (the module text, part 3)."""
    steps = np.concatenate([np.diff(b.stamps_ns) for b in bags]) / 1e9
    return 0.5 * float(np.median(steps)) if steps.size else 0.0


def _residual_lag_derivative(bags: Sequence[BagData], params: RigParameters, probe_lag_s: float) -> np.ndarray:
    """dr/dlag at the optimum: a central difference of the lag filter (one-sided at lag 0)."""
    low = max(probe_lag_s - LAG_STEP_S, 0.0)
    high = probe_lag_s + LAG_STEP_S
    parts = []
    for bag in bags:
        node = predicted_node_c(bag, params)
        parts.append((_lagged(bag, node, high) - _lagged(bag, node, low)) / (high - low))
    return np.concatenate(parts)


@dataclass(frozen=True)
class _Covariance:
    cov_u: np.ndarray           # total, log space
    jacobian_u: np.ndarray      # sigmas, log space
    bootstrap_u: np.ndarray     # nan: not made
    lag_u: np.ndarray
    method: SigmaMethod


def _jacobian_covariance(r: np.ndarray, jac: np.ndarray, n: int, p: int) -> tuple[np.ndarray, float, float]:
    """s^2 (J^T J)^-1 scaled for the lag-1 autocorrelation rho; (cov, rho, inflation). Raises
    LinAlgError when J^T J is singular."""
    s2 = float(r @ r) / max(n - p, 1)
    rho = float(np.corrcoef(r[:-1], r[1:])[0, 1]) if n > 2 and np.std(r) > 0 else 0.0
    inflation = math.sqrt((1.0 + rho) / (1.0 - rho)) if 0.0 < rho < 1.0 else 1.0
    return s2 * np.linalg.inv(jac.T @ jac) * inflation ** 2, rho, inflation


def _covariance(r: np.ndarray, jac: np.ndarray, cov_jac: np.ndarray, bags: Sequence[BagData],
                dr_dlag: np.ndarray, lag_sigma_s: float) -> _Covariance:
    """The three parts of sigma (module text) and the total covariance, log space."""
    blocks = reading_blocks(bags)
    count = int(blocks.max()) + 1
    kinds = [s.kind for b in bags for s in b.segments if s.usable]
    sigma_jac = np.sqrt(np.clip(np.diag(cov_jac), 0.0, None))
    stat = cov_jac
    sigma_boot = np.full(sigma_jac.size, math.nan)
    resamples = failed = 0
    shifts = bootstrap_shifts(jac, r, blocks, BOOTSTRAP_RESAMPLES) if count >= MIN_BOOTSTRAP_BLOCKS else None
    if shifts is not None and shifts.shape[0] >= 2:
        resamples, failed = shifts.shape[0], BOOTSTRAP_RESAMPLES - shifts.shape[0]
        boot = np.cov(shifts, rowvar=False) * count / (count - 1)
        sigma_boot = np.sqrt(np.clip(np.diag(boot), 0.0, None))
        sigma_stat = np.maximum(sigma_boot, sigma_jac)
        safe = np.where(sigma_boot > 0, sigma_boot, 1.0)
        corr = boot / np.outer(safe, safe)
        np.fill_diagonal(corr, 1.0)
        stat = corr * np.outer(sigma_stat, sigma_stat)
    lag_u = -np.linalg.solve(jac.T @ jac, jac.T @ dr_dlag) * lag_sigma_s
    method = SigmaMethod(count, kinds.count("hold"), kinds.count("cool-down"), resamples, failed, lag_sigma_s)
    return _Covariance(stat + np.outer(lag_u, lag_u), sigma_jac, sigma_boot, np.abs(lag_u), method)


def _summary(result, profile: Profile, fitted: Sequence[str], base_values: np.ndarray, bags: tuple[BagData, ...],
             probe_lag_s: float, bound: float, dr_dlag: np.ndarray, lag_sigma_s: float) -> ThermalCalibration:
    p = len(fitted)
    r, jac = result.fun, result.jac
    n = r.size
    warnings = []
    norms = np.linalg.norm(jac, axis=0)
    scaled = jac / np.where(norms > 0, norms, 1.0)
    condition = float(np.linalg.cond(scaled)) if np.all(norms > 0) else math.inf
    try:
        cov_jac, rho, inflation = _jacobian_covariance(r, jac, n, p)
        parts = _covariance(r, jac, cov_jac, bags, dr_dlag, lag_sigma_s)
        sigma_u = np.sqrt(np.clip(np.diag(parts.cov_u), 0.0, None))
        correlation = parts.cov_u / np.outer(sigma_u, sigma_u)
        method, jac_u, boot_u, lag_u = parts.method, parts.jacobian_u, parts.bootstrap_u, parts.lag_u
    except np.linalg.LinAlgError:
        rho, inflation = 0.0, 1.0
        sigma_u = jac_u = boot_u = lag_u = np.full(p, math.inf)
        correlation = np.full((p, p), math.nan)
        method = SigmaMethod(0, 0, 0, 0, 0, lag_sigma_s)
        warnings.append("J^T J is singular: the probe history does not determine these parameters")
    values = base_values * np.exp(result.x)
    fitted_values = tuple(FittedValue(path, float(b), float(v), float(v * s), float(v * sj), float(v * sb),
                                      float(v * sl))
                          for path, b, v, s, sj, sb, sl in zip(fitted, base_values, values, sigma_u, jac_u, boot_u,
                                                               lag_u))
    warnings += _warnings(fitted, fitted_values, result.x, correlation, condition, bound, rho, method)
    return ThermalCalibration(profile, fitted_values, correlation, condition, math.sqrt(float(r @ r) / n), n,
                              rho, inflation, probe_lag_s, bags, method, tuple(warnings))


def _warnings(fitted: Sequence[str], values: Sequence[FittedValue], u: np.ndarray, correlation: np.ndarray,
              condition: float, bound: float, rho: float, method: SigmaMethod) -> list[str]:
    p = len(fitted)
    warnings = []
    if condition > CONDITION_LIMIT:
        warnings.append(f"ill-conditioned: condition number {condition:.3g} of the scaled Jacobian "
                        f"(limit {CONDITION_LIMIT:g})")
    for i in range(p):
        for j in range(i + 1, p):
            if abs(correlation[i, j]) > CORRELATION_LIMIT:
                warnings.append(f"ill-conditioned: {fitted[i]} and {fitted[j]} correlated {correlation[i, j]:+.4f} "
                                f"(limit ±{CORRELATION_LIMIT})")
    for f, x in zip(values, u):
        if f.relative_sigma > RELATIVE_SIGMA_LIMIT:
            warnings.append(f"poorly determined: {f.path} = {f.value:.4g} ± {f.sigma:.2g} "
                            f"({100 * f.relative_sigma:.0f} % > {100 * RELATIVE_SIGMA_LIMIT:.0f} %)")
        if abs(x) >= bound - 1e-6:
            warnings.append(f"{f.path} ended on its bound ({FACTOR_BOUND:g}x from {f.base_value:g})")
    if 0 < method.blocks < MIN_BOOTSTRAP_BLOCKS:
        warnings.append(f"only {method.blocks} segment(s): too few for the block bootstrap; sigma is the "
                        "Jacobian's (independent residuals assumed) with the probe-lag term, likely too small")
    if rho > 0.5:
        warnings.append(f"residuals correlated (lag-1 {rho:.2f}): the model does not follow the probe "
                        "everywhere")
    return warnings


def calibrate_thermal(paths: Sequence[Path], **options) -> ThermalCalibration:
    """`calibrate_runs` on the bags at `paths` (see there for the options)."""
    return calibrate_runs([load_run(Path(p)) for p in paths], **options)


_FITTED_COLUMNS = (Column("parameter", 34), Column("base", 10, ">"), Column("fitted", 10, ">"),
                   Column("± 1 sigma", 10, ">"), Column("rel", 7, ">"), Column("jacobian", 10, ">"),
                   Column("bootstrap", 10, ">"), Column("probe lag", 10, ">"))


def _sigma_row(f: FittedValue) -> list[str]:
    boot = "-" if math.isnan(f.bootstrap_sigma) else fmt(f.bootstrap_sigma, 2)
    return [f.path, fmt(f.base_value), fmt(f.value), fmt(f.sigma, 2), f"{100 * f.relative_sigma:.2f}%",
            fmt(f.jacobian_sigma, 2), boot, fmt(f.lag_sigma, 2)]


def calibration_text(cal: ThermalCalibration) -> str:
    lines = [f"thermal calibration over the {cal.base.value} profile: {cal.readings} probe readings in "
             f"{len(cal.bags)} bag(s), probe lag {cal.probe_lag_s:g} s",
             text_table(_FITTED_COLUMNS, [_sigma_row(f) for f in cal.fitted]),
             cal.uncertainty.text()]
    lines.append(f"RMS residual {cal.rms_residual_c:.4f} °C; residual lag-1 autocorrelation "
                 f"{cal.residual_autocorrelation:.2f} (Jacobian sigma ×{cal.sigma_inflation:.2f}); condition "
                 f"number {cal.condition_number:.3g}")
    corr = cal.correlation
    pairs = [f"{cal.fitted[i].path} / {cal.fitted[j].path} {corr[i, j]:+.3f}"
             for i in range(len(cal.fitted)) for j in range(i + 1, len(cal.fitted))]
    if pairs:
        lines.append("correlations: " + "; ".join(pairs))
    for b in cal.bags:
        origin = int(b.run.plc.stamps_ns[0])  # type: ignore[union-attr]
        used = ", ".join(s.label(origin) for s in b.segments if s.usable)
        lines.append(f"{b.run.path}: {b.probe_topic}, ambient {b.ambient_c:.2f} °C; {used}")
    lines += [f"WARNING: {w}" for w in cal.warnings]
    return "\n".join(lines)

"""The rules `tbm-rig hil check` judges a device by: one small function per rule.

Each rule is ``(Expectation, Observations) -> Verdict``: PASS, WARN or FAIL, what was measured
and what is allowed. A rule that cannot judge (too few messages, or a rule it builds on failed:
no latency without wall-clock stamps) says so at WARN, so one fault gives one FAIL line. Every
threshold below says where it comes from. `judge` runs the rules that apply to the role.
"""

from __future__ import annotations

import enum
import functools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from tbm_rig_ros import rig_ranges
from tbm_rig_ros.hil.expectations import Expectation, SensorKind
from tbm_rig_ros.hil.observations import Observations, RigCondition
from tbm_rig_ros.model import OperatingPoint, predict_steady
from tbm_rig_ros.plc.limits import RigLimits

_NS_PER_S = 10**9


class Level(enum.IntEnum):
    PASS = 0
    WARN = 1
    FAIL = 2


@dataclass(frozen=True)
class Verdict:
    rule: str
    level: Level
    measured: str
    allowed: str


MIN_MESSAGES = 5
"""Assumed: the fewest messages the rate, spacing and spread rules judge (four intervals)."""
RATE_WARN, RATE_FAIL = 0.02, 0.05
"""Block rate off its nominal by more than 2 % warns, 5 % fails. Source: the simulated graph, paced
to the wall clock, advances 0.998–1.015 rig s per wall s on two busy cores (docs/hil-and-hosts.md,
tests/system/test_hil.py); the 5 % is assumed."""
SPACING_WARN_BLOCK = 0.1
"""Assumed: a block stamp may miss `stamp + samples / rate` of its predecessor by up to half a
sample period (rounding) to pass, by up to 10 % of a block to warn; beyond, it names another sample."""
CLOCK_AHEAD_MAX_NS = 10_000_000
"""Assumed: a stamp may be up to 10 ms ahead of its arrival (two clocks synchronised by NTP on a
LAN agree to about 1 ms); further ahead, the device's clock runs ahead of the host's."""
CLOCK_BEHIND_MAX_NS = 60 * _NS_PER_S
"""Assumed: a stamp more than 60 s behind its arrival is on another clock, not late: far beyond a
working link's delay (latency fails at 1 s) and far short of sim time's distance (rig seconds
since the start, ≈ 1.7e9 s behind the wall clock) or an unset device clock (years)."""
LATENCY_WARN_NS, LATENCY_FAIL_NS = 500_000_000, 1_000_000_000
"""Arrival after the (last) sample's stamp: p95 above 0.5 s or any above 1 s warns, p95 above 1 s
fails. Source: tests/system/test_hil.py holds the simulated graph's stamps within 1 s of the
recorder's receive time, measured ≤ 0.5 s on two busy cores (docs/hil-and-hosts.md)."""
BURST_CV_WARN, BURST_CV_FAIL = 0.3, 0.6
"""Assumed: the inter-arrival times' coefficient of variation of a paced stream is well below 0.3
(5 ms jitter on 50 ms blocks: 0.14); messages sent k at a time give √(k − 1): pairs 1.0."""
BURST_GAP_WARN = 5
"""Assumed: an arrival gap of more than 5 nominal periods warns (a stall, even if rare)."""
PERIOD_WARN = 0.1
"""Assumed: a probe's reading period off the simulated one by more than 10 % warns (the contract
asks only that it is well inside the PLC's probe timeout: the probe_timeout rule)."""
PROBE_TIMEOUT_MARGIN = 0.5
"""Assumed: a silence longer than half the PLC's probe timeout warns: one more lost reading would
fault the PLC."""
STANDARD_GRAVITY_MPS2 = 9.80665
"""CGPM 1901 (3rd CGPM), exact: 1 g in m/s², the factor between an accelerometer in g and in m/s²."""
UNIT_BAND = math.sqrt(STANDARD_GRAVITY_MPS2)
"""The geometric midpoint between a stream in m/s² and the same in g: a level more than √9.81 ≈ 3.1
below what is expected reads as g rather than as a quiet rig."""
ACCEL_PEAK_MAX_MPS2 = 100.0
"""Assumed: ten times the rig's largest peak, ≈ 9.4 m/s² at 8000 N, 40 rpm, 30 µm
(`model.predict_steady`; tests/hil keep that true); a stream in mm/s² or raw counts reads far above."""
CELSIUS_TO_KELVIN = 273.15
"""SI: T/K = t/°C + 273.15."""
PROBE_MIN_C = rig_ranges.AMBIENT_MIN_C
PROBE_MAX_C = RigLimits().body_temperature_max_c
"""A body-probe reading is plausible between the coldest hall the model accepts (−20 °C) and the
PLC's over-temperature limit (120 °C: the rig does not run hotter). The same span in kelvin
(253…393 K) lies wholly above it: a probe in kelvin fails."""

Rule = Callable[[Expectation, Observations], Verdict]


def _s(ns: float) -> str:
    return f"{ns / _NS_PER_S:.3g} s"


def _few(rule: str, obs: Observations, minimum: int = MIN_MESSAGES) -> Verdict | None:
    n = len(obs.messages)
    return None if n >= minimum else Verdict(rule, Level.WARN, f"not judged: {n} messages", f"≥ {minimum}")


def _graded(value: float, warn: float, fail: float) -> Level:
    return Level.FAIL if value > fail else Level.WARN if value > warn else Level.PASS


# --- the graph: who publishes what, with which QoS -------------------------------------------

def publishers(exp: Expectation, obs: Observations) -> Verdict:
    nodes = [p.node for p in obs.publishers]
    level = Level.PASS if len(nodes) == 1 else Level.FAIL
    hint = {0: ": nothing publishes the topic", 1: ""}.get(len(nodes), f" ({', '.join(nodes)}: is the "
                                                                      f"simulated {exp.role} still running?)")
    return Verdict("publishers", level, f"{len(nodes)} publisher(s) on {obs.topic}{hint}", "exactly 1, the device")


def message_type(exp: Expectation, obs: Observations) -> Verdict:
    if not obs.type_names and not obs.publishers:   # the publishers rule says it
        return Verdict("type", Level.WARN, "not judged: no publisher", exp.type_name)
    ok = obs.type_names == (exp.type_name,)
    return Verdict("type", Level.PASS if ok else Level.FAIL, ", ".join(obs.type_names) or "no type", exp.type_name)


def qos(exp: Expectation, obs: Observations) -> Verdict:
    want = exp.qos
    allowed = f"{want.reliability}, {want.durability}, {want.history} depth ≥ {want.depth}"
    if not obs.publishers:
        return Verdict("qos", Level.WARN, "not judged: no publisher", allowed)
    worst = max(_qos_level(want, p) for p in obs.publishers)
    offered = "; ".join(f"{p.node} offers {p.reliability}, {p.durability}, " + _history(p) for p in obs.publishers)
    return Verdict("qos", worst, offered, allowed)


HISTORY_UNSEEN = "unknown"
"""The history a reader sees of another process's writer: DDS discovery carries a writer's
reliability and durability but not its history or depth (Fast DDS reports "unknown", depth 0)."""


def _history(offered) -> str:
    if offered.history == HISTORY_UNSEEN:
        return "history not visible over DDS"
    return f"{offered.history} depth {offered.depth}"


def _qos_level(want, offered) -> Level:
    """Reliability or durability below the contract's cannot match its readers (the PLC reads the
    probe reliable): FAIL. More than asked (transient_local) or a shallower history than the
    simulated nodes' (a reliable writer then drops what a slow reader has not acknowledged): WARN.
    A history the graph does not report (`HISTORY_UNSEEN`: another process's writer) is not judged."""
    if offered.reliability != want.reliability:
        return Level.FAIL
    if offered.durability != want.durability:
        return Level.FAIL if want.durability == "transient_local" else Level.WARN
    if offered.history == "keep_last" and offered.depth < want.depth:
        return Level.WARN
    return Level.PASS if offered.history in ("keep_last", "keep_all", HISTORY_UNSEEN) else Level.WARN


def messages(exp: Expectation, obs: Observations) -> Verdict:
    n, expected = len(obs.messages), obs.duration_ns / exp.period_ns
    level = Level.PASS if n >= MIN_MESSAGES else Level.FAIL
    return Verdict("messages", level, f"{n} in {_s(obs.duration_ns)} (nominal {expected:.0f})",
                   f"≥ {MIN_MESSAGES} to judge the rest (watch longer: --duration)")


# --- rate and size ------------------------------------------------------------------------------

def block_rate(exp: Expectation, obs: Observations) -> Verdict:
    nominal_hz = _NS_PER_S / exp.period_ns
    allowed = f"{nominal_hz:g} /s ± {RATE_FAIL:.0%}"
    stamps = obs.column("stamp_ns")
    if (few := _few("block_rate", obs)) or stamps[-1] <= stamps[0]:
        return few or Verdict("block_rate", Level.WARN, "not judged: stamps do not advance", allowed)
    rate_hz = (stamps.size - 1) * _NS_PER_S / (stamps[-1] - stamps[0])
    level = _graded(abs(rate_hz / nominal_hz - 1.0), RATE_WARN, RATE_FAIL)
    return Verdict("block_rate", level, f"{rate_hz:.3g} blocks/s of stamp time", allowed)


def samples_per_block(exp: Expectation, obs: Observations) -> Verdict:
    """±1 sample: a decimating sensor keeps ⌊n / d⌋ or ⌈n / d⌉ of a step's n samples (`Dh5980.measure`)."""
    expected = exp.samples_per_block or 0
    counts = obs.column("sample_count")
    allowed = f"{expected} ± 1 ({exp.sample_rate_hz:g} Hz × {_s(exp.period_ns)})"
    if counts.size == 0:
        return Verdict("samples_per_block", Level.WARN, "not judged: no block", allowed)
    ok = bool(np.all(np.abs(counts - expected) <= 1))
    return Verdict("samples_per_block", Level.PASS if ok else Level.FAIL,
                   f"{int(counts.min())}–{int(counts.max())} (median {np.median(counts):g})", allowed)


def sample_rate(exp: Expectation, obs: Observations) -> Verdict:
    """The declared `sample_rate_hz` against the contract's; the rate the stamps advance at is shown."""
    declared = sorted({m.sample_rate_hz for m in obs.messages if m.sample_rate_hz is not None})
    allowed = f"{exp.sample_rate_hz:g} Hz, the same in every block"
    if not declared:
        return Verdict("sample_rate", Level.FAIL if obs.messages else Level.WARN, "none declared", allowed)
    ok = len(declared) == 1 and math.isclose(declared[0], exp.sample_rate_hz or 0.0, rel_tol=1e-9)
    measured = f"declared {', '.join(f'{d:g}' for d in declared)} Hz{_stamp_rate(obs)}"
    return Verdict("sample_rate", Level.PASS if ok else Level.FAIL, measured, allowed)


def _stamp_rate(obs: Observations) -> str:
    stamps, counts = obs.column("stamp_ns"), obs.column("sample_count")
    if stamps.size < 2 or stamps[-1] <= stamps[0]:
        return ""
    return f"; stamps advance at {counts[:-1].sum() * _NS_PER_S / (stamps[-1] - stamps[0]):.6g} samples/s"


def reading_period(exp: Expectation, obs: Observations) -> Verdict:
    allowed = f"{_s(exp.period_ns)} ± {PERIOD_WARN:.0%}"
    if few := _few("reading_period", obs):
        return few
    median_ns = float(np.median(np.diff(obs.column("stamp_ns"))))
    level = Level.PASS if abs(median_ns / exp.period_ns - 1.0) <= PERIOD_WARN else Level.WARN
    return Verdict("reading_period", level, f"median {_s(median_ns)} between stamps", allowed)


# --- stamps -----------------------------------------------------------------------------------------

def _offsets_ns(obs: Observations) -> np.ndarray:
    return obs.column("arrival_ns") - obs.column("stamp_ns")


def stamp_clock(exp: Expectation, obs: Observations) -> Verdict:
    allowed = (f"the host's wall clock: arrival − stamp {-CLOCK_AHEAD_MAX_NS / 1e9:g}…"
               f"{CLOCK_BEHIND_MAX_NS / 1e9:g} s (synchronised by NTP/PTP, not sim time)")
    if not obs.messages:
        return Verdict("stamp_clock", Level.WARN, "not judged: no message", allowed)
    median_ns = float(np.median(_offsets_ns(obs)))
    if median_ns > CLOCK_BEHIND_MAX_NS:
        why = " (sim time or an unset clock?)"
    elif median_ns < -CLOCK_AHEAD_MAX_NS:
        why = " (the device's clock is ahead of the host's)"
    else:
        return Verdict("stamp_clock", Level.PASS, f"arrival − stamp median {_s(median_ns)}", allowed)
    return Verdict("stamp_clock", Level.FAIL, f"arrival − stamp median {_s(median_ns)}{why}", allowed)


def stamp_monotonic(exp: Expectation, obs: Observations) -> Verdict:
    steps = np.diff(obs.column("stamp_ns"))
    back = int(np.count_nonzero(steps <= 0))
    measured = f"{back} of {steps.size} steps not forward" + (f" (largest back {_s(-steps.min())})" if back else "")
    return Verdict("stamp_monotonic", Level.FAIL if back else Level.PASS, measured, "every stamp after the last")


def stamp_spacing(exp: Expectation, obs: Observations) -> Verdict:
    """Consecutive blocks (by sequence, gaps allowed) against stamp + samples ÷ the contract's rate."""
    rate_hz = exp.sample_rate_hz or 1.0
    sample_ns, block_ns = _NS_PER_S / rate_hz, exp.period_ns
    allowed = f"|error| ≤ {sample_ns / 2 / 1e3:.3g} µs (½ sample); warn ≤ {SPACING_WARN_BLOCK * block_ns / 1e6:.3g} ms"
    errors_ns = _spacing_errors_ns(obs, rate_hz)
    if (few := _few("stamp_spacing", obs)) or errors_ns.size == 0:
        return few or Verdict("stamp_spacing", Level.WARN, "not judged: no consecutive blocks", allowed)
    worst_ns = float(np.abs(errors_ns).max())
    level = _graded(worst_ns, sample_ns / 2, SPACING_WARN_BLOCK * block_ns)
    return Verdict("stamp_spacing", level, f"max |error| {worst_ns / 1e3:.3g} µs over {errors_ns.size} steps", allowed)


def _spacing_errors_ns(obs: Observations, rate_hz: float) -> np.ndarray:
    stamps, counts = obs.column("stamp_ns"), obs.column("sample_count")
    seqs = np.array([m.sequence if m.sequence is not None else -1 for m in obs.messages], dtype=np.int64)
    hops = np.diff(seqs)
    keep = (hops >= 1) & (np.diff(stamps) > 0)
    expected_ns = hops * counts[:-1] * (_NS_PER_S / rate_hz)
    return (np.diff(stamps) - expected_ns)[keep]


def latency(exp: Expectation, obs: Observations) -> Verdict:
    """Arrival after the last sample's time (a block is sent once its last sample is taken)."""
    allowed = f"p95 ≤ {_s(LATENCY_WARN_NS)}, max ≤ {_s(LATENCY_FAIL_NS)}; fail p95 > {_s(LATENCY_FAIL_NS)}"
    if stamp_clock(exp, obs).level is not Level.PASS:
        return Verdict("latency", Level.WARN, "not judged: stamps not on the host's wall clock (stamp_clock)", allowed)
    last_ns = (obs.column("sample_count") - 1) * (_NS_PER_S / (exp.sample_rate_hz or math.inf))
    lat_ns = _offsets_ns(obs) - last_ns
    median_ns, p95_ns, max_ns = np.percentile(lat_ns, [50, 95, 100])
    level = (Level.FAIL if p95_ns > LATENCY_FAIL_NS
             else Level.WARN if p95_ns > LATENCY_WARN_NS or max_ns > LATENCY_FAIL_NS else Level.PASS)
    return Verdict("latency", level, f"median {_s(median_ns)}, p95 {_s(p95_ns)}, max {_s(max_ns)}", allowed)


# --- sequence, values ---------------------------------------------------------------------------

def sequence(exp: Expectation, obs: Observations) -> Verdict:
    seqs = [m.sequence for m in obs.messages]
    allowed = "+1 per block from any start; gaps (lost blocks) warn; never back or repeated"
    if any(s is None for s in seqs) or len(seqs) < 2:
        return Verdict("sequence", Level.WARN, f"not judged: {len(seqs)} messages, some without a sequence", allowed)
    hops = np.diff(np.array(seqs, dtype=np.int64))
    back, missing = int(np.count_nonzero(hops <= 0)), int(hops[hops > 1].sum() - np.count_nonzero(hops > 1))
    level = Level.FAIL if back else Level.WARN if missing else Level.PASS
    measured = f"{back} restart(s) or repeat(s), {missing} missing of {int(hops.size) + 1 + missing}"
    return Verdict("sequence", level, measured, allowed)


def finite(exp: Expectation, obs: Observations) -> Verdict:
    bad = sum(m.values.nonfinite for m in obs.messages)
    total = sum(m.values.count for m in obs.messages)
    return Verdict("finite", Level.FAIL if bad else Level.PASS, f"{bad} NaN/inf of {total} values", "none")


def units(exp: Expectation, obs: Observations) -> Verdict:
    if exp.kind is SensorKind.PROBE:
        return _probe_units(obs)
    return _accel_units(exp, obs)


def _probe_units(obs: Observations) -> Verdict:
    allowed = f"{PROBE_MIN_C:g}…{PROBE_MAX_C:g} °C"
    lows = [m.values.min for m in obs.messages if m.values.nonfinite < m.values.count]
    highs = [m.values.max for m in obs.messages if m.values.nonfinite < m.values.count]
    if not lows:
        return Verdict("units", Level.WARN, "not judged: no finite reading", allowed)
    low, high = min(lows), max(highs)
    measured = f"{low:.1f}…{high:.1f} °C"
    if PROBE_MIN_C <= low and high <= PROBE_MAX_C:
        return Verdict("units", Level.PASS, measured, allowed)
    kelvin = PROBE_MIN_C + CELSIUS_TO_KELVIN <= low and high <= PROBE_MAX_C + CELSIUS_TO_KELVIN
    hint = f" (reads like kelvin: {low - CELSIUS_TO_KELVIN:.1f}…{high - CELSIUS_TO_KELVIN:.1f} °C)" if kelvin else ""
    return Verdict("units", Level.FAIL, measured + hint, allowed)


def _accel_units(exp: Expectation, obs: Observations) -> Verdict:
    rms = np.array([m.values.rms for m in obs.messages if np.isfinite(m.values.rms)])
    if rms.size == 0:
        return Verdict("units", Level.WARN, "not judged: no finite block", "m/s²")
    level_mps2 = float(np.median(rms))
    peak = max(m.values.peak for m in obs.messages if np.isfinite(m.values.rms))
    floor_mps2 = (exp.noise_rms_mps2 or 0.0) / UNIT_BAND
    measured = f"median block RMS {level_mps2:.3g} m/s², peak {peak:.3g} m/s²"
    allowed = f"m/s²: peak ≤ {ACCEL_PEAK_MAX_MPS2:g}, RMS ≥ {floor_mps2:.2g} (noise floor ÷ √g)"
    if peak > ACCEL_PEAK_MAX_MPS2:
        return Verdict("units", Level.FAIL, measured + " (mm/s² or raw counts?)", allowed)
    if level_mps2 < floor_mps2:
        return Verdict("units", Level.FAIL, measured + " (below the sensor's noise: reads like g)", allowed)
    return _against_model(obs, level_mps2, measured, allowed)


def _against_model(obs: Observations, level_mps2: float, measured: str, allowed: str) -> Verdict:
    """Under load, the level against the model's RMS at the PLC's operating point, within √g either way."""
    mount = obs.messages[0].frame_id
    expected = _model_rms_mps2(obs.rig, mount) if obs.rig is not None and obs.rig.loaded else None
    if expected is None:
        return Verdict("units", Level.PASS, measured, allowed + "; no loaded operating point: g not ruled out")
    ratio = level_mps2 / expected
    allowed += f"; {1 / UNIT_BAND:.2f}–{UNIT_BAND:.2f} × the model's {expected:.3g} m/s² at {mount}"
    measured += f" = {ratio:.3g} × the model's"
    if ratio < 1.0 / UNIT_BAND:
        return Verdict("units", Level.FAIL, measured + f" (reads like g: ×{STANDARD_GRAVITY_MPS2:g} gives "
                                                       f"{ratio * STANDARD_GRAVITY_MPS2:.2f})", allowed)
    return Verdict("units", Level.PASS if ratio <= UNIT_BAND else Level.FAIL, measured, allowed)


def _model_rms_mps2(rig: RigCondition, mount: str) -> float | None:
    return _predicted_rms(round(rig.radial_load_n, -1), round(rig.speed_rpm, 1), round(rig.interference_um, 0), mount)


@functools.lru_cache(maxsize=32)
def _predicted_rms(load_n: float, speed_rpm: float, interference_um: float, mount: str) -> float | None:
    """The model's RMS at `mount` (``seat_x``, ``disc_y``: a field ``<mount>_rms_mps2`` of
    `SteadyPrediction`), from 2 s of simulated vibration; None for another mount."""
    prediction = predict_steady(OperatingPoint(radial_load_n=load_n, speed_rpm=speed_rpm,
                                               interference_um=interference_um), vibration_duration_s=2.0)
    value = getattr(prediction, f"{mount}_rms_mps2", None)
    return float(value) if value else None


# --- arrivals -----------------------------------------------------------------------------------

def burstiness(exp: Expectation, obs: Observations) -> Verdict:
    allowed = (f"inter-arrival CV ≤ {BURST_CV_WARN:g} (fail > {BURST_CV_FAIL:g}); "
               f"gaps ≤ {BURST_GAP_WARN} × {_s(exp.period_ns)}")
    if few := _few("burstiness", obs):
        return few
    gaps = np.diff(obs.column("arrival_ns")).astype(float)
    cv, worst = float(gaps.std() / gaps.mean()) if gaps.mean() > 0 else math.inf, float(gaps.max())
    level = max(_graded(cv, BURST_CV_WARN, BURST_CV_FAIL),
                Level.WARN if worst > BURST_GAP_WARN * exp.period_ns else Level.PASS)
    return Verdict("burstiness", level, f"inter-arrival CV {cv:.2f}, largest gap {_s(worst)}", allowed)


def probe_timeout(exp: Expectation, obs: Observations) -> Verdict:
    """The longest silence, between arrivals and between stamps and from the last arrival to the
    watch's end, against the PLC's `probe_timeout_sec` (it faults a run past it)."""
    timeout_ns = exp.probe_timeout_ns or 0
    allowed = f"< {_s(timeout_ns)} (probe_timeout_sec); warn > {PROBE_TIMEOUT_MARGIN:.0%} of it"
    if not obs.messages:
        return Verdict("probe_timeout", Level.FAIL, f"no reading in {_s(obs.duration_ns)}", allowed)
    arrivals, stamps = obs.column("arrival_ns"), obs.column("stamp_ns")
    silences = np.concatenate([np.diff(arrivals), np.diff(stamps), [obs.end_ns - arrivals[-1]]])
    worst = float(silences.max())
    level = _graded(worst, PROBE_TIMEOUT_MARGIN * timeout_ns, timeout_ns)
    return Verdict("probe_timeout", level, f"longest silence {_s(worst)}", allowed)


# --- the rule sets ------------------------------------------------------------------------------

COMMON: tuple[Rule, ...] = (publishers, message_type, qos, messages)
ACCELEROMETER_RULES: tuple[Rule, ...] = COMMON + (
    block_rate, samples_per_block, sample_rate, stamp_clock, stamp_monotonic, stamp_spacing, latency,
    sequence, finite, units, burstiness)
PROBE_RULES: tuple[Rule, ...] = COMMON + (
    reading_period, stamp_clock, stamp_monotonic, latency, finite, units, burstiness)


def rules_for(exp: Expectation) -> tuple[Rule, ...]:
    if exp.kind is SensorKind.ACCELEROMETER:
        return ACCELEROMETER_RULES
    return PROBE_RULES + ((probe_timeout,) if exp.probe_timeout_ns is not None else ())


def judge(exp: Expectation, obs: Observations) -> list[Verdict]:
    """Every rule that applies to the role, in a fixed order."""
    return [rule(exp, obs) for rule in rules_for(exp)]

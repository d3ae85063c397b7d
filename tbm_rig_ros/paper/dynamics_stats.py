"""Statistics over chipping realisations: peak, RMS and the orders of both sensors, mean ± sd, and
which orders are tones.

The rock's chipping is random, so one simulation is one realisation. At each operating point the
fast solver runs ``SEEDS`` (8) seeds; each sensor's signal goes through the DH5980's nominal band
(``analysis.replay.dh5980_band``), the first ``SETTLE_S`` are dropped (band filter and modes settle),
and peak, RMS and the 1X-5X amplitudes are taken with both order bases: X = the roller pass and
X = the cutter rotation (``analysis.hold_signals.OrderBase``, the one definition of X). A paper
number falls inside the model's band when it lies within mean ± ``BAND_SD`` sd.

Tones: the coherent mean over the seeds. Only the chipping changes with the seed: the geometric
errors (ring runout, rock path, cone waviness, roller scatter) have fixed phases, their angles
start at 0 at t = 0 (``model.periodic``: phases 0, the roller draw fixed by ``geometry_seed``;
``PathAngles`` and the cage angle integrate from 0 at the constant speed) and every record starts
``SETTLE_S`` after t = 0. So at order kX each record's complex amplitude
(``analysis.spectra.complex_amplitudes``, a hann DFT at exactly kX) is c_s = d + e_s, d the
deterministic tone (the same in every record) and e_s the chipping's (random phase). The mean over
n seeds keeps d and shrinks e by 1/sqrt(n). With sigma^2 = sum |c_s - mean|^2 / (n - 1) (the
incoherent part), sigma is the chipping noise one record reads at that bin (rms, for that record
length T: a broadband process's amplitude at a bin goes as 1/sqrt(T), E|e|^2 = 3 S / T for hann,
S its one-sided density) and sigma / sqrt(n) the noise of the mean. The rule: order k is a tone when
|mean| > ``TONE_FACTOR`` (3) sigma / sqrt(n). False-alarm rate: for circular Gaussian chipping at
the bin (a record holds hundreds of chips) with no tone, |mean|^2 n / sigma^2 follows F(2, 2n - 2),
so P(|mean| > r sigma / sqrt(n)) = (1 + r^2 / (n - 1))^-(n - 1) (``false_alarm_rate``): 0.31 % per
order at 8 seeds and r = 3 (1.6 % at 4, 10 % at 2 seeds). A rising noise floor is not a tone: its
phase is random from seed to seed.

The cross-check: the floors on both sides, the amplitudes at (k - 1/2) X and (k + 1/2) X
(interpolated peak, as the orders); ``above_floors`` when the order stands above both by more than
``BAND_SD`` combined sd. On a mode's flank the floor above an order can lie far below it while the
one below does not (5X at 20 rpm, 18.9 Hz, on the flank of the assumed 18 Hz cutterhead mode): the
floor above alone read it as a tone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping

import numpy as np

import tbm_rig_ros.analysis.spectra as spectra
from tbm_rig_ros.analysis.hold_signals import DEFAULT_ORDER_BASES, ORDERS, OrderBase
from tbm_rig_ros.analysis.replay import dh5980_band
from tbm_rig_ros.analysis.workers import WorkerPool, parallel_map
from tbm_rig_ros.model import RigParameters
from tbm_rig_ros.model.dynamics import DynamicsConfig, Solver, simulate
from tbm_rig_ros.paper.errors import PaperError
from tbm_rig_ros.paper.published import (PAPER_FIG13_3X_MPS2, PAPER_FIG17_3X_EXPERIMENT_MPS2,
                                         PAPER_FIG17_3X_WITH_MPS2, PAPER_FIG17_3X_WITHOUT_MPS2)

SEEDS = tuple(range(8))
SETTLE_S = 2.0
DURATION_S = 20.0
BAND_SD = 2.0
TONE_FACTOR = 3.0
"""A choice: the coherent amplitude over its noise that makes a tone (false-alarm rate: module docstring)."""
FLOORS_BELOW = tuple(k - 0.5 for k in ORDERS)
FLOORS_ABOVE = tuple(k + 0.5 for k in ORDERS)
SENSORS = {"seat_x": "seat_x_mps2", "disc_y": "disc_y_mps2"}
"""Sensor name -> SimulationResult field: seat X (the DH5980 on the cutter seat), disc Y (on the disc)."""
PAPER_3X_MPS2 = (min(*PAPER_FIG13_3X_MPS2.values(), PAPER_FIG17_3X_WITHOUT_MPS2, PAPER_FIG17_3X_WITH_MPS2,
                     PAPER_FIG17_3X_EXPERIMENT_MPS2),
                 max(*PAPER_FIG13_3X_MPS2.values(), PAPER_FIG17_3X_WITHOUT_MPS2, PAPER_FIG17_3X_WITH_MPS2,
                     PAPER_FIG17_3X_EXPERIMENT_MPS2))
"""The range of the paper's 3X amplitudes (Figs 13b and 17b, simulation and experiment), m/s²."""


@dataclass(frozen=True)
class Spread:
    """Mean and sample standard deviation of one quantity over the realisations."""

    mean: float
    sd: float
    n: int

    @classmethod
    def of(cls, values) -> "Spread":
        v = np.asarray(values, dtype=float)
        return cls(float(v.mean()), float(v.std(ddof=1)) if v.size > 1 else 0.0, int(v.size))

    def contains(self, value: float) -> bool:
        """Whether ``value`` lies within mean ± BAND_SD sd."""
        return abs(value - self.mean) <= BAND_SD * self.sd

    def text(self, digits: int = 3) -> str:
        return f"{self.mean:.{digits}g} ± {self.sd:.{digits - 1}g}"


@dataclass(frozen=True)
class CoherentOrder:
    """One order's complex amplitudes over the realisations: the modulus of their mean (the
    phase-locked tone) and their rms scatter about it (one record's chipping noise at this bin)."""

    coherent_mps2: float
    noise_mps2: float
    """sqrt(sum |c_s - mean|^2 / (n - 1)): the rms chipping amplitude one record of ``record_s`` reads here."""
    n: int
    record_s: float

    @classmethod
    def of(cls, values, record_s: float) -> "CoherentOrder":
        c = np.asarray(values, dtype=complex)
        mean = c.mean()
        noise = math.sqrt(float(np.sum(np.abs(c - mean) ** 2)) / (c.size - 1)) if c.size > 1 else 0.0
        return cls(float(abs(mean)), noise, int(c.size), float(record_s))

    @property
    def coherent_noise_mps2(self) -> float:
        """The noise of the mean over the n records: noise / sqrt(n)."""
        return self.noise_mps2 / math.sqrt(self.n)

    @property
    def ratio(self) -> float:
        """Coherent amplitude over its noise (inf without scatter)."""
        return self.coherent_mps2 / self.coherent_noise_mps2 if self.coherent_noise_mps2 > 0.0 else math.inf

    def is_tone(self) -> bool:
        """Whether the coherent amplitude exceeds TONE_FACTOR times its noise."""
        return self.ratio > TONE_FACTOR

    def noise_at_mps2(self, record_s: float) -> float:
        """One record's chipping noise at this bin for a record of ``record_s`` (broadband: ∝ 1/sqrt(T))."""
        return self.noise_mps2 * math.sqrt(self.record_s / record_s)

    def record_for_noise_s(self, amplitude_mps2: float) -> float:
        """The record length at which one record's chipping noise here reads ``amplitude_mps2``."""
        return self.record_s * (self.noise_mps2 / amplitude_mps2) ** 2


def false_alarm_rate(n: int, factor: float = TONE_FACTOR) -> float:
    """P(|mean| > factor sigma / sqrt(n)) for n records of circular Gaussian noise without a tone:
    |mean|^2 n / sigma^2 ~ F(2, 2n - 2), whose tail is (1 + x / (n - 1))^-(n - 1)."""
    if n < 2:
        raise PaperError(f"n must be >= 2 records, got {n!r}")
    return (1.0 + factor * factor / (n - 1)) ** -(n - 1)


@dataclass(frozen=True)
class SensorStats:
    peak_mps2: Spread
    rms_mps2: Spread
    orders_mps2: Mapping[OrderBase, tuple[Spread, ...]]
    """1X-5X per order base: the interpolated spectrum peak of each record (tone plus noise)."""
    floors_below_mps2: Mapping[OrderBase, tuple[Spread, ...]]
    """The noise floor below each order: the amplitude at (k - 1/2) X."""
    floors_above_mps2: Mapping[OrderBase, tuple[Spread, ...]]
    """The noise floor above each order: the amplitude at (k + 1/2) X."""
    coherent_mps2: Mapping[OrderBase, tuple[CoherentOrder, ...]]
    """1X-5X per order base: the coherent mean of the complex amplitudes and the chipping noise."""
    record_s: float
    """The length of each record the orders are read from (after SETTLE_S)."""

    def is_tone(self, base: OrderBase, order: int) -> bool:
        """Whether order ``order``'s coherent amplitude exceeds TONE_FACTOR times its noise."""
        return self.coherent_mps2[base][order_index(order)].is_tone()

    def above_floors(self, base: OrderBase, order: int) -> bool:
        """The cross-check: whether the order stands above the floors on both sides by more than BAND_SD
        combined sd."""
        i = order_index(order)
        s = self.orders_mps2[base][i]
        return all(s.mean - f.mean > BAND_SD * math.hypot(s.sd, f.sd)
                   for f in (self.floors_below_mps2[base][i], self.floors_above_mps2[base][i]))


@dataclass(frozen=True)
class PointStats:
    """One operating point over its realisations."""

    load_n: float
    speed_rpm: float
    interference_um: float
    duration_s: float
    seeds: tuple[int, ...]
    sensors: Mapping[str, SensorStats]

    def frequency_hz(self, base: OrderBase) -> float:
        return base.frequency_hz(self.speed_rpm)


def record_metrics(record, sample_rate_hz: float, speed_rpm: float) -> dict:
    """Peak, RMS, length and orders of one settled, band-limited record: per base the orders'
    amplitudes, the floors on both sides and the orders' complex amplitudes (phase from the record's
    first sample)."""
    fs = sample_rate_hz
    out: dict = {"peak": spectra.peak(record), "rms": spectra.rms(record), "record_s": len(record) / fs}
    for base in DEFAULT_ORDER_BASES:
        x = base.frequency_hz(speed_rpm)
        out[base] = spectra.order_amplitudes(record, fs, x, ORDERS).amplitudes
        out[(base, "below")] = spectra.order_amplitudes(record, fs, x, FLOORS_BELOW).amplitudes
        out[(base, "above")] = spectra.order_amplitudes(record, fs, x, FLOORS_ABOVE).amplitudes
        out[(base, "complex")] = spectra.complex_amplitudes(record, fs, [k * x for k in ORDERS])
    return out


def realisation_metrics(result, settle_s: float = SETTLE_S) -> dict[str, dict]:
    """``record_metrics`` of each sensor of one simulation (DH5980 band, settled part)."""
    fs = result.sample_rate_hz
    return {sensor: record_metrics(dh5980_band(getattr(result, field), fs, fs)[int(round(settle_s * fs)):], fs,
                                   result.rotation_hz * 60.0)
            for sensor, field in SENSORS.items()}


def _one(args) -> dict[str, dict]:
    config, duration_s, seed = args
    result = simulate(config, duration_s, Solver.FAST, seed=seed)
    if not result.success:
        raise PaperError(f"{config.radial_load_n:g} N, {config.speed_rpm:g} rpm, {config.interference_um:g} µm, "
                         f"seed {seed}: the solver failed: {result.message}")
    return realisation_metrics(result)


def point_statistics(rig: RigParameters, load_n: float, speed_rpm: float, interference_um: float,
                     seeds: tuple[int, ...] = SEEDS, duration_s: float = DURATION_S,
                     workers: int | WorkerPool = 1) -> PointStats:
    """Every sensor's peak, RMS and orders over the seeds (``workers`` > 1 or an open pool: in
    worker processes, `analysis.workers`)."""
    if len(seeds) < 2 or duration_s <= SETTLE_S + 1.0:
        raise PaperError(f"need >= 2 seeds and duration_s > {SETTLE_S + 1.0:g} s, got {len(seeds)} seeds, "
                         f"{duration_s!r} s")
    config = DynamicsConfig(load_n, speed_rpm, interference_um, rig=rig)
    runs = parallel_map(_one, [(config, duration_s, s) for s in seeds], workers)
    return PointStats(load_n, speed_rpm, interference_um, duration_s, tuple(seeds),
                      {sensor: sensor_statistics([r[sensor] for r in runs]) for sensor in SENSORS})


def sensor_statistics(runs: list[dict]) -> SensorStats:
    """One sensor over the realisations, from each one's ``record_metrics``."""
    record_s = runs[0]["record_s"]

    def spreads(key) -> tuple[Spread, ...]:
        return tuple(Spread.of([r[key][i] for r in runs]) for i in range(len(ORDERS)))

    def coherent(base: OrderBase) -> tuple[CoherentOrder, ...]:
        return tuple(CoherentOrder.of([r[(base, "complex")][i] for r in runs], record_s) for i in range(len(ORDERS)))
    return SensorStats(Spread.of([r["peak"] for r in runs]), Spread.of([r["rms"] for r in runs]),
                       {base: spreads(base) for base in DEFAULT_ORDER_BASES},
                       {base: spreads((base, "below")) for base in DEFAULT_ORDER_BASES},
                       {base: spreads((base, "above")) for base in DEFAULT_ORDER_BASES},
                       {base: coherent(base) for base in DEFAULT_ORDER_BASES}, record_s)


def order_index(order: int) -> int:
    if order not in ORDERS:
        raise PaperError(f"order {order!r} is not one of {ORDERS}")
    return ORDERS.index(order)


def chipping_3x_text(order: CoherentOrder, base_hz: float) -> str:
    """At which record length chipping alone would read the paper's 3X (``PAPER_3X_MPS2``) at a bin
    whose noise is ``order``'s, for X = ``base_hz``."""
    low, high = PAPER_3X_MPS2
    long_s, short_s = order.record_for_noise_s(low), order.record_for_noise_s(high)
    resolve_s = 2.0 / base_hz
    text = (f"chipping alone reads {order.noise_mps2:.3g} m/s² (rms over {order.n} seeds) at 3X = {3 * base_hz:.4g} Hz "
            f"in one {order.record_s:g} s record; a broadband process's amplitude at a bin grows as 1/√T as the "
            f"record shortens, so chipping alone would read the paper's {low:g}-{high:g} m/s² only in a record of "
            f"{short_s:.2g}-{long_s:.2g} s ({3 * base_hz * short_s:.2g}-{3 * base_hz * long_s:.2g} periods of 3X)")
    if long_s < resolve_s:
        return text + (f": shorter than the {resolve_s:.2g} s (2/X) a hann window needs to part 3X from 2X and 4X, "
                       "so no record in which 3X is an order gives the paper's 3X from chipping alone (the 1/√T "
                       "scaling is itself an extrapolation there: the window's band, 1.5/T wide, spans the orders)")
    return text

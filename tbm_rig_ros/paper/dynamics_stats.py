"""Statistics over chipping realisations: peak, RMS and the orders of both sensors, mean ± sd.

The rock's chipping is random, so one simulation is one realisation. At each operating point the
fast solver runs ``SEEDS`` (8) seeds; each sensor's signal goes through the DH5980's nominal band
(``analysis.replay.dh5980_band``), the first ``SETTLE_S`` are dropped (band filter and modes settle),
and peak, RMS and the 1X-5X amplitudes are taken with both order bases: X = the roller pass and
X = the cutter rotation (``analysis.hold_signals.OrderBase``, the one definition of X). A paper
number falls inside the model's band when it lies within mean ± ``BAND_SD`` sd. Beside each order
the noise floor is the amplitude half an order above it ((k + 1/2) X): an order is a tone when it
stands above its floor by more than ``BAND_SD`` combined sd.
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

SEEDS = tuple(range(8))
SETTLE_S = 2.0
DURATION_S = 20.0
BAND_SD = 2.0
FLOOR_ORDERS = tuple(k + 0.5 for k in ORDERS)
SENSORS = {"seat_x": "seat_x_mps2", "disc_y": "disc_y_mps2"}
"""Sensor name -> SimulationResult field: seat X (the DH5980 on the cutter seat), disc Y (on the disc)."""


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
class SensorStats:
    peak_mps2: Spread
    rms_mps2: Spread
    orders_mps2: Mapping[OrderBase, tuple[Spread, ...]]
    """1X-5X per order base."""
    floors_mps2: Mapping[OrderBase, tuple[Spread, ...]]
    """The noise floor beside each order: the amplitude at (k + 1/2) X."""

    def is_tone(self, base: OrderBase, order: int) -> bool:
        """Whether order ``order`` stands above its floor by more than BAND_SD combined sd."""
        i = order_index(order)
        s, f = self.orders_mps2[base][i], self.floors_mps2[base][i]
        return s.mean - f.mean > BAND_SD * math.hypot(s.sd, f.sd)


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


def realisation_metrics(result, settle_s: float = SETTLE_S) -> dict[str, dict]:
    """Peak, RMS and orders of each sensor of one simulation (DH5980 band, settled part)."""
    fs = result.sample_rate_hz
    out = {}
    for sensor, field in SENSORS.items():
        band = dh5980_band(getattr(result, field), fs, fs)[int(round(settle_s * fs)):]
        speed = result.rotation_hz * 60.0
        out[sensor] = {"peak": spectra.peak(band), "rms": spectra.rms(band)}
        for base in DEFAULT_ORDER_BASES:
            x = base.frequency_hz(speed)
            out[sensor][base] = spectra.order_amplitudes(band, fs, x, ORDERS).amplitudes
            out[sensor][(base, "floor")] = spectra.order_amplitudes(band, fs, x, FLOOR_ORDERS).amplitudes
    return out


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
                      {sensor: _sensor_stats([r[sensor] for r in runs]) for sensor in SENSORS})


def _sensor_stats(runs: list[dict]) -> SensorStats:
    def spreads(key) -> tuple[Spread, ...]:
        return tuple(Spread.of([r[key][i] for r in runs]) for i in range(len(ORDERS)))
    return SensorStats(Spread.of([r["peak"] for r in runs]), Spread.of([r["rms"] for r in runs]),
                       {base: spreads(base) for base in DEFAULT_ORDER_BASES},
                       {base: spreads((base, "floor")) for base in DEFAULT_ORDER_BASES})


def order_index(order: int) -> int:
    if order not in ORDERS:
        raise PaperError(f"order {order!r} is not one of {ORDERS}")
    return ORDERS.index(order)

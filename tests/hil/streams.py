"""Device streams for the HIL rules' tests: the project's own sensor models (`sensors.Dh5980` on
`RigModel`'s vibration, `sensors.ThermoProbe` on its body temperature), stamped on a wall clock,
and the broken stand-ins made from them."""

from __future__ import annotations

import functools
from dataclasses import dataclass, replace

import numpy as np

from tbm_rig_ros import contract
from tbm_rig_ros.hil.expectations import Expectation, expectation
from tbm_rig_ros.hil.observations import MessageObservation, Observations, PublisherQos, RigCondition, ValueSummary
from tbm_rig_ros.model import OperatingPoint, RigModel
from tbm_rig_ros.sensors import Dh5980, Dh5980Config, ThermoConfig, ThermoProbe

WALL_T0_NS = 1_750_000_000 * 10**9        # the wall clock at the rig's start (June 2025)
LINK_DELAY_NS = 20_000_000                 # a device's transport delay: 20 ms
JITTER_NS = 5_000_000                      # its spread: 5 ms
LOAD = RigCondition(radial_load_n=5000.0, speed_rpm=20.0, interference_um=30.0)
IDLE = RigCondition(radial_load_n=0.0, speed_rpm=0.0, interference_um=30.0)
GOOD_QOS = PublisherQos("/dh5980_bridge", "reliable", "volatile", "keep_last", 1000)


@dataclass(frozen=True)
class Raw:
    """One message before it is summarised: what a stand-in changes."""

    arrival_ns: int
    stamp_ns: int
    values: np.ndarray
    sequence: int | None = None
    sample_rate_hz: float | None = None
    frame_id: str = ""


def _arrivals_ns(sent_ns: np.ndarray, seed: int) -> np.ndarray:
    jitter = np.abs(np.random.default_rng(seed).normal(0.0, JITTER_NS, sent_ns.size))
    return sent_ns + LINK_DELAY_NS + jitter.astype(np.int64)


@functools.cache
def accel_raw(blocks: int = 200, loaded: bool = True) -> tuple[Raw, ...]:
    """`blocks` DH5980 blocks at the seat (50 ms each, 20 kHz), the rig at 5000 N, 20 rpm (or idle)."""
    rig = LOAD if loaded else IDLE
    model, sensor = RigModel(), Dh5980(Dh5980Config(serial="DH5980-X-0417"))
    op = OperatingPoint(radial_load_n=rig.radial_load_n, speed_rpm=rig.speed_rpm, interference_um=rig.interference_um)
    rate_hz = sensor.config.sample_rate_hz
    found = []
    for index in range(blocks):
        step = model.step(op, contract.SIM_STEP_S)
        measured = sensor.measure(step.seat_x_mps2)
        assert measured is not None
        samples, first = measured
        stamp_ns = WALL_T0_NS + round((step.first_sample_index + first) * 1e9 / model.params.sample_rate_hz)
        found.append((stamp_ns, samples, index))
    sent_ns = np.array([s + round(v.size * 1e9 / rate_hz) for s, v, _ in found], dtype=np.int64)
    return tuple(Raw(int(a), s, v, i, rate_hz, "seat_x") for a, (s, v, i) in zip(_arrivals_ns(sent_ns, 1), found))


@functools.cache
def probe_raw(seconds: int = 30) -> tuple[Raw, ...]:
    """The body probe's readings (1 s grid) on the model's body temperature at 8000 N, 40 rpm."""
    model, probe = RigModel(initial_temperature_c=20.0), ThermoProbe(ThermoConfig())
    op = OperatingPoint(radial_load_n=8000.0, speed_rpm=40.0, interference_um=30.0)
    steps = round(seconds / contract.SIM_STEP_S)
    block = model.advance_steps([op] * steps, [contract.SIM_STEP_S] * steps)
    step_ns = round(contract.SIM_STEP_S * 1e9)
    readings = [r for i, snap in enumerate(block.snapshots)
                for r in probe.update((i + 1) * step_ns, snap.body_temperature_c)]
    stamps = np.array([WALL_T0_NS + s for s, _ in readings], dtype=np.int64)
    return tuple(Raw(int(a), int(s), np.array([c]), frame_id="cutter_body")
                 for a, s, (_, c) in zip(_arrivals_ns(stamps, 2), stamps, readings))


def observe(raws: tuple[Raw, ...] | list[Raw], exp: Expectation, *, rig: RigCondition | None = LOAD,
            publishers: tuple[PublisherQos, ...] = (GOOD_QOS,), type_names: tuple[str, ...] | None = None,
            ) -> Observations:
    messages = tuple(MessageObservation(r.arrival_ns, r.stamp_ns, ValueSummary.of(r.values), r.sequence,
                                        r.sample_rate_hz, r.frame_id) for r in raws)
    start_ns = min(r.arrival_ns for r in raws) - 100_000_000 if raws else WALL_T0_NS
    end_ns = max(r.arrival_ns for r in raws) + 20_000_000 if raws else WALL_T0_NS + 10**10
    return Observations(exp.topic, type_names or (exp.type_name,), publishers, messages, start_ns, end_ns, rig)


def accel_expectation() -> Expectation:
    return expectation("dh5980_x", contract.DH5980)


def probe_expectation() -> Expectation:
    return expectation(contract.BODY_PROBE, contract.THERMO)


def good_accel(loaded: bool = True) -> Observations:
    return observe(accel_raw(loaded=loaded), accel_expectation(), rig=LOAD if loaded else IDLE)


def good_probe() -> Observations:
    return observe(probe_raw(), probe_expectation(), rig=None)


def with_values(raws, factor: float = 1.0, offset: float = 0.0) -> list[Raw]:
    return [replace(r, values=r.values * factor + offset) for r in raws]

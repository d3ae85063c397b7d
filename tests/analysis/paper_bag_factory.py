"""Synthetic rig bags with known signals, written with BagWriter and serialised by a rosbags
typestore built from the project's message schemas (no ROS needed)."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np

from tbm_rig_ros.bag import BagWriter, QosProfile, default_search_paths, message_definition
from tbm_rig_ros.bag.typestore import _store_with, types_from_definition

PLC, ACCEL, TEMP = "tbm_rig_msgs/msg/PlcState", "tbm_rig_msgs/msg/AccelBlock", "sensor_msgs/msg/Temperature"
PLC_TOPIC, PROBE_TOPIC = "/rig/plc/state", "/rig/sensors/thermo_body/temperature"
S = 1_000_000_000


def _store():
    types = {}
    for name in (PLC, ACCEL, TEMP):
        types.update(types_from_definition(name, message_definition(name, default_search_paths())))
    return _store_with(types)


STORE = _store()


def _default(store, field_type):
    kind, detail = field_type
    if kind.name == "NAME":
        return make(store, detail)
    if kind.name == "BASE":
        base = detail[0]
        return "" if base == "string" else False if base == "bool" else 0.0 if base.startswith("float") else 0
    return np.array([], dtype=np.float32)


def make(store, type_name: str, **values):
    """A message of `type_name` with `values` set and every other field zero/empty."""
    cls = store.types[type_name]
    _, fields = store.fielddefs[type_name]
    kwargs = {name: values[name] if name in values else _default(store, ftype) for name, ftype in fields}
    return cls(**kwargs)


def header(stamp_ns: int, frame_id: str = ""):
    stamp = make(STORE, "builtin_interfaces/msg/Time", sec=stamp_ns // S, nanosec=stamp_ns % S)
    return make(STORE, "std_msgs/msg/Header", stamp=stamp, frame_id=frame_id)


class Step(NamedTuple):
    duration_s: float
    thrust_n: float
    speed_rpm: float
    interference_um: float = 30.0


def plc_states(steps: list[Step], period_s: float = 0.05) -> list[tuple[int, dict]]:
    """(stamp_ns, fields) every `period_s`; thrust and speed sit on their set-points at once."""
    out, t_ns, period_ns = [], 0, round(period_s * S)
    for index, step in enumerate(steps):
        end_ns = t_ns + round(step.duration_s * S)
        while t_ns < end_ns:
            out.append((t_ns, dict(thrust_n=step.thrust_n, thrust_setpoint_n=step.thrust_n, speed_rpm=step.speed_rpm,
                                   speed_setpoint_rpm=step.speed_rpm, interference_um=step.interference_um,
                                   program_step=index, program_step_count=len(steps), program_name="synthetic",
                                   mode=1)))
            t_ns += period_ns
    return out


def hold_bounds_ns(steps: list[Step], period_s: float = 0.05) -> list[tuple[int, int]]:
    """[first, last] PLC stamp of each loaded step: the holds find_holds must return."""
    bounds, t_ns, period_ns = [], 0, round(period_s * S)
    for step in steps:
        n = math.ceil(round(step.duration_s * S) / period_ns)
        if step.thrust_n > 0 and step.speed_rpm > 0:
            bounds.append((t_ns, t_ns + (n - 1) * period_ns))
        t_ns += n * period_ns
    return bounds


@dataclass
class BagSpec:
    plc: list[tuple[int, dict]] | None = None
    probe: list[tuple[int, float]] | None = None
    accel: dict[str, tuple[str, float, np.ndarray]] = dataclasses.field(default_factory=dict)
    """topic -> (mount, sample rate Hz, samples from t = 0); written as 50 ms blocks."""
    drop_blocks: tuple[int, ...] = ()
    custom_data: dict[str, str] = dataclasses.field(default_factory=lambda: {"model_profile": "physical"})


def write_bag(path: Path, spec: BagSpec) -> Path:
    with BagWriter(path, custom_data=spec.custom_data) as bag:
        if spec.plc is not None:
            bag.add_topic(PLC_TOPIC, PLC, [QosProfile()])
            for i, (stamp, fields) in enumerate(spec.plc):
                msg = make(STORE, PLC, header=header(stamp), sequence=i + 1, **fields)
                bag.write(PLC_TOPIC, STORE.serialize_cdr(msg, PLC), stamp + 1)
        if spec.probe is not None:
            bag.add_topic(PROBE_TOPIC, TEMP, [QosProfile()])
            for stamp, value in spec.probe:
                msg = make(STORE, TEMP, header=header(stamp, "tool_body"), temperature=float(value))
                bag.write(PROBE_TOPIC, STORE.serialize_cdr(msg, TEMP), stamp + 2)
        for topic, (mount, rate, samples) in spec.accel.items():
            _write_accel(bag, topic, mount, rate, samples, spec.drop_blocks)
    return path


def _write_accel(bag, topic, mount, rate, samples, drop_blocks) -> None:
    bag.add_topic(topic, ACCEL, [QosProfile()])
    size = round(0.05 * rate)
    for k in range(samples.size // size):
        if k in drop_blocks:
            continue
        stamp = round(k * size / rate * S)
        msg = make(STORE, ACCEL, header=header(stamp, mount), sequence=k + 1, sensor_id=topic.split("/")[-2],
                   sample_rate_hz=rate, samples_mps2=samples[k * size:(k + 1) * size].astype(np.float32))
        bag.write(topic, STORE.serialize_cdr(msg, ACCEL), stamp + 3)

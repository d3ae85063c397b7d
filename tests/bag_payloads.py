"""A bag's messages as comparable values: two runs of one programme must record the same payloads
(`tests/system/test_lead_equivalence.py`, `tests/system/test_groups.py`), decoded by rosbags (an
independent reader) field by field."""

from __future__ import annotations

import dataclasses

import numpy as np
from rosbags.highlevel import AnyReader

from tbm_rig_ros.plc import Mode, parse_program

LEFT_OUT = ("/rosout", "/diagnostics", "/parameter_events")  # wall-clock and process facts


def short_cut(name: str):
    """The programme both comparisons run: 1.5 s run-up, 4 s at 5000 N and 20 rpm, 0.5 s unload."""
    return parse_program({"name": name, "interference_um": 30, "steps": [
        {"name": "run-up", "thrust_n": 0, "speed_rpm": 20, "duration_s": 1.5},
        {"name": "cut", "thrust_n": 5000, "speed_rpm": 20, "duration_s": 4},
        {"name": "unload", "thrust_n": 0, "speed_rpm": 0, "duration_s": 0.5}]})


def stamp_ns(message) -> int:
    stamp = message.clock if hasattr(message, "clock") else message.header.stamp
    return stamp.sec * 1_000_000_000 + stamp.nanosec


def canonical(value):
    """A deserialised message as nested tuples of its field values (arrays as bytes): the CDR
    bytes themselves may differ in their alignment padding."""
    if dataclasses.is_dataclass(value):
        return tuple((f.name, canonical(getattr(value, f.name))) for f in dataclasses.fields(value))
    if isinstance(value, np.ndarray):
        return (value.dtype.str, value.tobytes())
    if isinstance(value, list):
        return tuple(canonical(v) for v in value)
    return value


def payloads(bag) -> dict[str, list[tuple[int, tuple]]]:
    """topic → (stamp, field values) of each message in recorded order, a /clock repeat once."""
    out: dict[str, list[tuple[int, tuple]]] = {}
    with AnyReader([bag]) as reader:
        for conn, _log_time, raw in reader.messages():
            if conn.topic not in LEFT_OUT:
                seen = out.setdefault(conn.topic, [])
                message = reader.deserialize(raw, conn.msgtype)
                entry = (stamp_ns(message), canonical(message))
                if not (conn.topic == "/clock" and seen and seen[-1] == entry):
                    seen.append(entry)
    return out


def completed_ns(bag) -> int:
    """Rig time of the PLC's first state reporting the programme completed and idle."""
    with AnyReader([bag]) as reader:
        plc = [c for c in reader.connections if c.topic == "/rig/plc/state"]
        for conn, _log_time, raw in reader.messages(connections=plc):
            state = reader.deserialize(raw, conn.msgtype)
            if state.programs_completed >= 1 and state.mode == Mode.IDLE:
                return stamp_ns(state)
    raise AssertionError(f"{bag}: the programme never completed")


def assert_same_payloads_to_the_programme_end(bag_a, bag_b) -> None:
    """Every topic's messages of `short_cut`, the same in both bags before the PLC reported the
    programme completed (after it, the conductor's wall-clock stop decides the tails)."""
    a_all, b_all = payloads(bag_a), payloads(bag_b)
    end_ns = completed_ns(bag_a)
    assert completed_ns(bag_b) == end_ns > 6_000_000_000            # 1.5 + 4 + 0.5 s, then the ramp down
    assert set(a_all) == set(b_all)
    for topic in a_all:
        a = [p for p in a_all[topic] if p[0] < end_ns]
        b = [p for p in b_all[topic] if p[0] < end_ns]
        assert len(a) > 0 and len(a) == len(b), (topic, len(a), len(b))
        first = next((k for k, (x, y) in enumerate(zip(a, b)) if x != y), None)
        assert first is None, f"{topic}: message {first} (stamp {a[first][0]} ns) differs"

"""A bag's messages as comparable values: two runs of one programme must record the same payloads
(`tests/system/test_lead_equivalence.py`, `tests/system/test_groups.py`), decoded by rosbags (an
independent reader) field by field."""

from __future__ import annotations

import dataclasses

import numpy as np
from rosbags.highlevel import AnyReader

from tbm_rig_ros.plc import Mode

LEFT_OUT = ("/rosout", "/diagnostics", "/parameter_events")  # wall-clock and process facts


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

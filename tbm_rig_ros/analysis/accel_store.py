"""AccelBlock payloads read without deserialising them: the small fields, and where the float32
samples sit (`sample_store` keeps them out of memory).

The layout is the bag's layout reader's (`tbm_rig_ros.bag.cdr.CdrLayout`) computed from
AccelBlock's definition (msg_schemas/tbm_rig_msgs/msg/AccelBlock.msg): `parse_accel` reads one
payload's small fields and where its samples start, `parse_accel_rows` the small fields of many
payloads laid out alike as numpy columns. A topic whose schema gives another layout
(`same_layout`), or whose first block disagrees with rosbags' decoding (`matches`), is decoded by
rosbags instead.
"""

from __future__ import annotations

import functools
from typing import Any, NamedTuple

import numpy as np

from tbm_rig_ros import contract
from tbm_rig_ros.bag import BagError, message_definition
from tbm_rig_ros.bag.cdr import CdrLayout

ACCEL_BLOCK = contract.TOPICS[contract.ACCEL].type_name
HEAD_FIELDS = ("header.stamp.sec", "header.stamp.nanosec", "header.frame_id", "sequence", "sensor_id",
               "sample_rate_hz", "samples_mps2")
"""The fields `parse_accel` reads, in the order `_head_at` gives their indices."""
SAMPLE_BYTES = 4   # float32 on the wire and in the spill file
_NS_PER_S = 1_000_000_000


@functools.lru_cache(maxsize=1)
def accel_layout() -> CdrLayout | None:
    """AccelBlock's layout from its definition; None if the definition cannot be found or read,
    or lacks a field of HEAD_FIELDS."""
    try:
        layout = CdrLayout.of_type(ACCEL_BLOCK, message_definition(ACCEL_BLOCK))
    except BagError:
        return None
    return layout if set(HEAD_FIELDS) <= set(layout.names) else None


@functools.lru_cache(maxsize=1)
def _head_at() -> tuple[int, ...]:
    """Where each of HEAD_FIELDS is in `accel_layout`'s fields."""
    layout = accel_layout()
    return () if layout is None else tuple(map(layout.names.index, HEAD_FIELDS))


def same_layout(types: dict[str, Any]) -> bool:
    """Whether a bag's AccelBlock schema (rosbags field definitions `types`) lays the message out
    as `accel_layout` reads it."""
    layout = accel_layout()
    try:
        return layout is not None and CdrLayout.of_types(types, ACCEL_BLOCK).fields == layout.fields
    except BagError:
        return False


class AccelHead(NamedTuple):
    """The small fields of one AccelBlock and where its samples sit in the payload."""

    stamp_ns: int
    frame_id: str
    sequence: int
    sensor_id: str
    sample_rate_hz: float
    count: int
    samples_offset: int   # byte offset of samples_mps2[0] in the payload


def parse_accel(data: bytes) -> AccelHead | None:
    """The head of a little-endian AccelBlock payload; None if the bytes do not fit the layout
    (big-endian, or lengths that overrun the payload): decode those with rosbags."""
    layout = accel_layout()
    reading = layout.read(data) if layout is not None else None
    if reading is None:
        return None
    sec, nanosec, frame_id, sequence, sensor_id, rate, samples = map(reading.values.__getitem__, _head_at())
    return AccelHead(sec * _NS_PER_S + nanosec, frame_id, sequence, sensor_id, rate, samples.size,
                     reading.starts[_head_at()[-1]])


class AccelRows(NamedTuple):
    """Many AccelBlocks of one payload length, read at once (`parse_accel_rows`)."""

    stamps_ns: np.ndarray
    sequences: np.ndarray
    sample_rates_hz: np.ndarray
    count: int                 # samples per block (the same in every payload)
    payloads: list[bytes]
    samples_offset: int        # where the samples start in every payload


def parse_accel_rows(payloads: list[bytes]) -> AccelRows | None:
    """The blocks of `payloads` (all of one length); None unless every one has the first one's
    string lengths and sample count (then every field sits at the same offset). Only the heads
    are copied (into one array); the samples stay in the payloads."""
    layout = accel_layout()
    reading = layout.read(payloads[0]) if layout is not None else None
    if layout is None or reading is None:
        return None
    at = _head_at()[-1]
    span = reading.starts[at]
    rows = np.frombuffer(b"".join([data[:span] for data in payloads]), dtype=np.uint8).reshape(len(payloads), span)
    if not layout.alike(rows, reading):
        return None
    column = functools.partial(layout.column, rows, reading)
    stamps = column("header.stamp.sec").astype(np.int64) * _NS_PER_S + column("header.stamp.nanosec")
    return AccelRows(stamps, column("sequence").astype(np.int64), column("sample_rate_hz"),
                     reading.counts[at], payloads, span)


def matches(head: AccelHead, decoded) -> bool:
    """Whether the fast parse agrees with rosbags' decoding of the same payload."""
    stamp = decoded.header.stamp.sec * _NS_PER_S + decoded.header.stamp.nanosec
    return (head.stamp_ns, head.frame_id, head.sequence, head.sensor_id, head.sample_rate_hz,
            head.count) == (stamp, decoded.header.frame_id, decoded.sequence, decoded.sensor_id,
                            decoded.sample_rate_hz, len(decoded.samples_mps2))

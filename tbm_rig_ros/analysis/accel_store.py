"""AccelBlock payloads read without deserialising them: the small fields, and where the float32
samples sit (`sample_store` keeps them out of memory).

An AccelBlock's CDR layout is fixed (header, sequence, sensor_id, sample_rate_hz, samples_mps2),
so the offset of the sample array follows from the two string lengths; `parse_accel` reads the
small fields with `struct` and views the samples with `np.frombuffer`. The first block of each
topic is also decoded by rosbags and the two compared (`matches`): a topic whose schema differs
from this layout is decoded by rosbags instead.
"""

from __future__ import annotations

import struct
from typing import NamedTuple

import numpy as np

SAMPLE_BYTES = 4   # float32 on the wire and in the spill file
_CDR = 4           # encapsulation header
_MAX_PADDING = 3


class AccelHead(NamedTuple):
    """The small fields of one AccelBlock and where its samples sit in the payload."""

    stamp_ns: int
    frame_id: str
    sequence: int
    sensor_id: str
    sample_rate_hz: float
    count: int
    samples_offset: int   # byte offset of samples_mps2[0] in the payload


def _string(data: bytes, pos: int) -> tuple[str, int]:
    """(text, position after it) of a CDR string whose length prefix is at body offset `pos`."""
    pos += -pos % 4
    (length,) = struct.unpack_from("<I", data, _CDR + pos)
    raw = data[_CDR + pos + 4:_CDR + pos + 4 + length]
    return bytes(raw[:-1]).decode("utf-8"), pos + 4 + length


def parse_accel(data: bytes) -> AccelHead | None:
    """The head of a little-endian AccelBlock payload; None if the bytes do not fit the layout
    (big-endian, or lengths that overrun the payload): decode those with rosbags."""
    if len(data) < _CDR + 16 or data[1] != 1:
        return None
    try:
        sec, nanosec = struct.unpack_from("<iI", data, _CDR)
        frame_id, pos = _string(data, 8)
        pos += -pos % 8
        (sequence,) = struct.unpack_from("<Q", data, _CDR + pos)
        sensor_id, pos = _string(data, pos + 8)
        pos += -pos % 8
        rate, count = struct.unpack_from("<dI", data, _CDR + pos)
    except (struct.error, UnicodeDecodeError):
        return None
    start = _CDR + pos + 12
    if not 0 <= len(data) - (start + SAMPLE_BYTES * count) <= _MAX_PADDING:
        return None
    return AccelHead(sec * 1_000_000_000 + nanosec, frame_id, sequence, sensor_id, rate, count, start)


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
    head = parse_accel(payloads[0])
    if head is None:
        return None
    span = head.samples_offset
    rows = np.frombuffer(b"".join([data[:span] for data in payloads]), dtype=np.uint8).reshape(len(payloads), span)
    seq_at = _CDR + _align8(12 + len(head.frame_id.encode()) + 1)
    rate_at = _CDR + _align8(seq_at - _CDR + 12 + len(head.sensor_id.encode()) + 1)
    fixed = ((_CDR + 8, 4), (seq_at + 8, 4), (rate_at + 8, 4))  # both string lengths, the count
    if rate_at + 12 != span or any((rows[:, at:at + n] != rows[0, at:at + n]).any() for at, n in fixed):
        return None
    column = lambda at, n, dtype: np.ascontiguousarray(rows[:, at:at + n]).view(dtype).ravel()  # noqa: E731
    stamps = column(_CDR, 4, "<i4").astype(np.int64) * 1_000_000_000 + column(_CDR + 4, 4, "<u4")
    return AccelRows(stamps, column(seq_at, 8, "<u8").astype(np.int64), column(rate_at, 8, "<f8"),
                     head.count, payloads, span)


def _align8(offset: int) -> int:
    return offset + (-offset % 8)


def samples_of(data: bytes, head: AccelHead) -> np.ndarray:
    """The float32 samples of a parsed payload (a view, no copy)."""
    return np.frombuffer(data, dtype="<f4", count=head.count, offset=head.samples_offset)


def matches(head: AccelHead, decoded) -> bool:
    """Whether the fast parse agrees with rosbags' decoding of the same payload."""
    stamp = decoded.header.stamp.sec * 1_000_000_000 + decoded.header.stamp.nanosec
    return (head.stamp_ns, head.frame_id, head.sequence, head.sensor_id, head.sample_rate_hz,
            head.count) == (stamp, decoded.header.frame_id, decoded.sequence, decoded.sensor_id,
                            decoded.sample_rate_hz, len(decoded.samples_mps2))

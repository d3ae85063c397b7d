"""Accelerometer samples kept out of memory: AccelBlock payloads read without deserialising them,
their float32 samples appended to an anonymous temporary file and read back per window.

An AccelBlock's CDR layout is fixed (header, sequence, sensor_id, sample_rate_hz, samples_mps2),
so the offset of the sample array follows from the two string lengths; `parse_accel` reads the
small fields with `struct` and views the samples with `np.frombuffer`. The first block of each
topic is also decoded by rosbags and the two compared (`matches`): a topic whose schema differs
from this layout is decoded by rosbags instead.
"""

from __future__ import annotations

import os
import struct
import tempfile
from dataclasses import dataclass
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


class SpillWriter:
    """Appends float32 samples to an anonymous temporary file (deleted when closed), unbuffered:
    a batch of payloads goes to the kernel in `os.writev` calls straight from the payloads' bytes
    (one copy, where a buffered writer copies twice: 0.7 against about 1.4 GB/s measured here)."""

    def __init__(self) -> None:
        self._file = tempfile.TemporaryFile(prefix="tbm-rig-accel-", buffering=0)
        self.count = 0

    def append(self, samples: np.ndarray) -> None:
        self._write([np.ascontiguousarray(samples, dtype="<f4").data])
        self.count += samples.size

    def append_payload(self, data: bytes, head: AccelHead) -> None:
        """The samples of a parsed payload, copied straight from its bytes."""
        self._write([memoryview(data)[head.samples_offset:head.samples_offset + SAMPLE_BYTES * head.count]])
        self.count += head.count

    def append_rows(self, rows: AccelRows) -> None:
        """The samples of many parsed blocks, straight from their payloads."""
        first, end = rows.samples_offset, rows.samples_offset + SAMPLE_BYTES * rows.count
        self._write([memoryview(data)[first:end] for data in rows.payloads])
        self.count += rows.count * len(rows.payloads)

    def _write(self, pieces: list) -> None:
        fd = self._file.fileno()
        for at in range(0, len(pieces), _IOV_MAX):
            group = pieces[at:at + _IOV_MAX]
            written = os.writev(fd, group)
            wanted = sum(len(piece) for piece in group)
            if written < wanted:  # a short write (a full disk raises): the rest in plain writes
                rest = memoryview(b"".join(bytes(piece) for piece in group))[written:]
                while rest:
                    rest = rest[os.write(fd, rest):]

    def finish(self) -> SpilledSamples:
        """The samples written so far, readable by slice; the writer hands its file over."""
        return SpilledSamples(self._file, self.count)


_IOV_MAX = min(1024, os.sysconf("SC_IOV_MAX"))


@dataclass(frozen=True, eq=False)
class SpilledSamples:
    """Array-like view of spilled samples: `len`, `size`, and `[a:b]` → float64 array read from
    the file (os.pread: safe from several threads). `close()` frees the file (also freed when the
    object is garbage-collected, the file having no name)."""

    file: object
    size: int

    def __len__(self) -> int:
        return self.size

    def __getitem__(self, index: slice) -> np.ndarray:
        if not isinstance(index, slice) or index.step not in (None, 1):
            raise TypeError("spilled samples are read by contiguous slice only")
        first, stop, _ = index.indices(self.size)
        return self.read(first, max(0, stop - first))

    def read(self, first: int, count: int) -> np.ndarray:
        """Samples [first, first + count) as float64."""
        raw = os.pread(self.file.fileno(), count * SAMPLE_BYTES, first * SAMPLE_BYTES)
        return np.frombuffer(raw, dtype="<f4").astype(np.float64)

    def __array__(self, dtype=None, copy=None) -> np.ndarray:
        out = self.read(0, self.size)
        return out if dtype is None else out.astype(dtype)

    def close(self) -> None:
        self.file.close()

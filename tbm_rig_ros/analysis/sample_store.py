"""Accelerometer samples kept out of memory, read back per window.

Samples of blocks from uncompressed chunks stay where they are, in the bag: only their file
offsets are kept (17 bytes a block). Samples that have no place in a file (compressed chunks,
payloads rosbags decoded) go to an anonymous temporary file, written unbuffered with `os.writev`
straight from the payloads (one copy). Either way the store is a list of extents (source, byte
offset, samples) read back by `StoredSamples[a:b]` with `os.preadv` (safe from several threads):
one call per run of nearby extents of a source (at most `READ_SPAN_BYTES` from first to last),
the samples going straight into the result and the bytes between them into a scratch buffer.
"""

from __future__ import annotations

import os
import tempfile
from array import array
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tbm_rig_ros.analysis.accel_store import SAMPLE_BYTES, AccelHead, AccelRows

SPILL = 0
"""Source 0 is the spill file; sources 1… are bag files."""
READ_SPAN_BYTES = 16 << 20
"""At most this many bytes of a source read at once (other topics' records included)."""
MAX_GAP_BYTES = 1 << 20
"""Extents further apart than this in their source are read apart (a large other topic between)."""
_IOV_MAX = min(1024, os.sysconf("SC_IOV_MAX"))


class SampleWriter:
    """Collects a topic's samples as extents, in block order; `finish` hands them over."""

    def __init__(self) -> None:
        self._spill = tempfile.TemporaryFile(prefix="tbm-rig-accel-", buffering=0)
        self._spilled_bytes = 0
        self._files: dict[Path, int] = {}
        self._source, self._offset, self._count = array("b"), array("q"), array("q")
        self.count = 0

    def append(self, samples: np.ndarray) -> None:
        """Samples that live nowhere else (decoded by rosbags): to the spill file."""
        self._spill_pieces([np.ascontiguousarray(samples, dtype="<f4").data], samples.size)

    def append_payload(self, data: bytes, head: AccelHead) -> None:
        """The samples of one parsed payload, to the spill file."""
        first = head.samples_offset
        self._spill_pieces([memoryview(data)[first:first + SAMPLE_BYTES * head.count]], head.count)

    def append_rows(self, rows: AccelRows, file: Path | None = None, payload_offsets: np.ndarray | None = None) -> None:
        """Many parsed blocks: referred to where they are in `file` if `payload_offsets` (each
        payload's byte offset in that file) are given, else copied to the spill file."""
        if file is None or payload_offsets is None:
            first, end = rows.samples_offset, rows.samples_offset + SAMPLE_BYTES * rows.count
            self._spill_pieces([memoryview(data)[first:end] for data in rows.payloads], rows.count * len(rows.payloads))
            return
        source = self._files.setdefault(Path(file), len(self._files) + 1)
        self._source.extend([source] * len(payload_offsets))
        self._offset.extend((np.asarray(payload_offsets, dtype=np.int64) + rows.samples_offset).tolist())
        self._count.extend([rows.count] * len(payload_offsets))
        self.count += rows.count * len(payload_offsets)

    def _spill_pieces(self, pieces: list, samples: int) -> None:
        if self._source and self._source[-1] == SPILL:   # contiguous with the last spilled extent
            self._count[-1] += samples
        else:
            self._source.append(SPILL)
            self._offset.append(self._spilled_bytes)
            self._count.append(samples)
        fd = self._spill.fileno()
        for at in range(0, len(pieces), _IOV_MAX):
            group = pieces[at:at + _IOV_MAX]
            written = os.writev(fd, group)
            wanted = sum(len(piece) for piece in group)
            if written < wanted:  # a short write (a full disk raises): the rest in plain writes
                rest = memoryview(b"".join(bytes(piece) for piece in group))[written:]
                while rest:
                    rest = rest[os.write(fd, rest):]
        self._spilled_bytes += SAMPLE_BYTES * samples
        self.count += samples

    def finish(self) -> StoredSamples:
        """The samples so far, readable by slice; the writer hands its files over."""
        files = [self._spill] + [open(path, "rb", buffering=0) for path in self._files]  # noqa: SIM115
        counts = np.frombuffer(self._count, dtype=np.int64).copy()
        return StoredSamples(tuple(files), np.frombuffer(self._source, dtype=np.int8).copy(),
                             np.frombuffer(self._offset, dtype=np.int64).copy(), counts,
                             np.concatenate([[0], np.cumsum(counts)]).astype(np.int64), self.count)


@dataclass(frozen=True, eq=False)
class StoredSamples:
    """Array-like view of stored samples: `len`, `size`, and `[a:b]` → float64 array. `close()`
    frees the files (also freed when the object is garbage-collected; the spill file has no name)."""

    files: tuple
    sources: np.ndarray      # per extent: SPILL or a bag file's index in `files`
    offsets: np.ndarray      # per extent: byte offset of its first sample in its source
    counts: np.ndarray       # per extent: samples
    starts: np.ndarray       # per extent (and one past the end): index of its first sample
    size: int

    def __len__(self) -> int:
        return self.size

    def __getitem__(self, index: slice) -> np.ndarray:
        if not isinstance(index, slice) or index.step not in (None, 1):
            raise TypeError("stored samples are read by contiguous slice only")
        first, stop, _ = index.indices(self.size)
        return self.read(first, max(0, stop - first))

    def read(self, first: int, count: int) -> np.ndarray:
        """Samples [first, first + count) as float64."""
        out = np.empty(max(count, 0), dtype="<f4")
        if count <= 0:
            return out.astype(np.float64)
        k0 = int(np.searchsorted(self.starts, first, side="right")) - 1
        k1 = int(np.searchsorted(self.starts, first + count, side="left"))
        lo = np.maximum(self.starts[k0:k1], first) - self.starts[k0:k1]
        hi = np.minimum(self.starts[k0 + 1:k1 + 1], first + count) - self.starts[k0:k1]
        byte_lo = self.offsets[k0:k1] + SAMPLE_BYTES * lo
        byte_hi = self.offsets[k0:k1] + SAMPLE_BYTES * hi
        into = np.concatenate([[0], np.cumsum(hi - lo)]) * SAMPLE_BYTES   # where each piece goes in `out`
        view, scratch = memoryview(out).cast("B"), memoryview(bytearray(MAX_GAP_BYTES))
        for a, b in _groups(self.sources[k0:k1], byte_lo, byte_hi):
            fd = self.files[int(self.sources[k0 + a])].fileno()
            _scatter_read(fd, view, scratch, byte_lo[a:b], byte_hi[a:b], into[a:b])
        return out.astype(np.float64)

    def __array__(self, dtype=None, copy=None) -> np.ndarray:
        out = self.read(0, self.size)
        return out if dtype is None else out.astype(dtype)

    def close(self) -> None:
        for file in self.files:
            file.close()


def _scatter_read(fd: int, out: memoryview, scratch: memoryview, byte_lo: np.ndarray, byte_hi: np.ndarray,
                  into: np.ndarray) -> None:
    """Extents [byte_lo, byte_hi) of a file (ascending, gaps ≤ the scratch) into `out` at `into`,
    in `os.preadv` calls over the whole span: the bytes between extents go to `scratch`."""
    lo, hi, into = byte_lo.tolist(), byte_hi.tolist(), into.tolist()
    buffers: list = []
    ends: list[int] = []   # file offset where each buffer's bytes end
    for i, (a, b, at) in enumerate(zip(lo, hi, into)):
        if i and a > hi[i - 1]:
            buffers.append(scratch[:a - hi[i - 1]])
            ends.append(a)
        buffers.append(out[at:at + b - a])
        ends.append(b)
    start = lo[0]
    for k in range(0, len(buffers), _IOV_MAX):
        end = ends[min(k + _IOV_MAX, len(buffers)) - 1]
        if os.preadv(fd, buffers[k:k + _IOV_MAX], start) != end - start:
            raise OSError(f"short read of stored samples at byte {start}: the file changed or was cut")
        start = end


def _groups(sources: np.ndarray, byte_lo: np.ndarray, byte_hi: np.ndarray) -> list[tuple[int, int]]:
    """[a, b) runs of extents read in one `pread`: one source, ascending, gaps ≤ MAX_GAP_BYTES,
    at most READ_SPAN_BYTES from the first extent's start to the last one's end."""
    breaks = np.flatnonzero((sources[1:] != sources[:-1]) | (byte_lo[1:] < byte_hi[:-1])
                            | (byte_lo[1:] - byte_hi[:-1] > MAX_GAP_BYTES)) + 1
    out = []
    for a, b in zip([0, *breaks.tolist()], [*breaks.tolist(), sources.size]):
        while a < b:   # split where the span would pass READ_SPAN_BYTES (at least one extent a read)
            end = int(np.searchsorted(byte_hi[a:b], byte_lo[a] + READ_SPAN_BYTES, side="right")) + a
            end = max(end, a + 1)
            out.append((a, end))
            a = end
    return out

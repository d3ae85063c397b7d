"""A full pass over a file's messages a chunk at a time, as arrays: the analyser's fast path.

`McapFile.messages` parses every record into a Message object and merges them through a heap
(≈ 5 µs a message here). A complete file's chunks come with MessageIndex records that give each
message's offset in its chunk, so here a chunk's fixed message fields (opcode, length, channel,
sequence, log and publish time) are gathered with numpy at those offsets, and each payload is a
memoryview of the chunk. The result is exactly what the message path gives, batch by batch:

- the chunk is read and checked as the message path reads it (`McapFile.indexed_chunk`: its
  ChunkIndex, its CRC), and so is every message (declared channel, log time in the chunk's range);
- the index is trusted only as far as it is proven: every offset must hold a Message record of
  the index's channel and log time, the records must not overlap, and the bytes between them
  must parse (`split_records`) as records that are not messages, so that the messages found are
  all the chunk holds, in record order;
- within a channel, messages come in log-time order, record order on ties (the heap's order);
  chunks come one after the other, which is the heap's order for a channel when no chunk holding
  it starts before an earlier one ends.

Any chunk whose index does not prove out is read by the message path (which raises its usual
BagError if the chunk is damaged); a file whose chunks overlap in time, or that has no chunk
indexes (recovered, still being written), is read by the message path and grouped into batches.
"""

from __future__ import annotations

import struct
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from mcap.opcode import Opcode
from mcap.records import ChunkIndex, Message

from ._index import Entry
from ._records import MESSAGE_FIXED, MESSAGE_HEAD, RECORD_HEAD, Malformed, split_records
from .errors import BagError

if TYPE_CHECKING:
    from ._mcapfile import McapFile

GROUP = 2048
"""Messages per batch of a channel where messages are grouped (the message path's batches)."""
_FIXED = np.dtype([("opcode", "u1"), ("length", "<u8"), ("channel_id", "<u2"), ("sequence", "<u4"),
                   ("log_time", "<u8"), ("publish_time", "<u8")])   # MESSAGE_HEAD, packed
_SPAN = np.arange(MESSAGE_HEAD.size)
_INDEX_HEAD = struct.Struct("<BQHI")   # MessageIndex: opcode, length, channel id, entries' bytes
assert _FIXED.itemsize == MESSAGE_HEAD.size  # noqa: S101 - the two layouts must agree


@dataclass(frozen=True, eq=False)
class MessageBatch:
    """Messages of one channel, in log-time order (record order on ties); `topic` and `file` are
    set by `BagReader.batches` ("" and None from a file alone)."""

    channel_id: int
    log_times_ns: np.ndarray        # int64
    publish_times_ns: np.ndarray    # int64
    sequences: np.ndarray           # int64: the MCAP records' sequence (0 = unknown)
    payloads: list                  # bytes or memoryview, one per message
    payload_offsets: np.ndarray | None   # int64 file offset of each payload; None if unknown
    verified: bool                  # a CRC vouches for the payloads
    topic: str = ""
    file: Path | None = None        # the file `payload_offsets` refer to

    def __len__(self) -> int:
        return len(self.payloads)


def batches(file: McapFile, channel_ids: frozenset[int]) -> Iterator[MessageBatch]:
    """The messages of ``channel_ids`` as batches; BagError from the iterator where the file is
    damaged (after every batch read before the damage), as `McapFile.messages` raises."""
    entries = sorted((e for e in file.index.entries if e.channels is None or not e.channels.isdisjoint(channel_ids)),
                     key=lambda e: (e.start, e.offset))
    if not _in_sequence(entries, channel_ids):
        yield from grouped(file.tagged_messages(channel_ids))
        return
    counted: dict[int, int] = {}
    for entry in entries:
        for batch in _entry_batches(file, entry, channel_ids):
            counted[batch.channel_id] = counted.get(batch.channel_id, 0) + len(batch)
            yield batch
    file.check_counts(channel_ids, counted)


def _in_sequence(entries: list[Entry], channel_ids: frozenset[int]) -> bool:
    """True if, for every channel, no entry holding it starts before an earlier one ends: then the
    entries' order is each channel's log-time order (entries of other channels may overlap)."""
    for cid in channel_ids:
        latest = None
        for entry in entries:
            if entry.channels is not None and cid not in entry.channels:
                continue
            if latest is not None and entry.start < latest:
                return False
            latest = entry.end if latest is None else max(latest, entry.end)
    return True


def _entry_batches(file: McapFile, entry: Entry, channel_ids: frozenset[int]) -> list[MessageBatch]:
    if entry.expect is not None and entry.expect.message_index_length:
        try:
            found = _indexed(file, entry, channel_ids)
        except Malformed:
            found = None
        if found is not None:
            return found
    messages = [m for m in file.load(entry) if m.channel_id in channel_ids]
    return _of_messages(messages, entry.verified)


def _indexed(file: McapFile, entry: Entry, channel_ids: frozenset[int]) -> list[MessageBatch] | None:
    """The chunk's batches by its MessageIndex records; None where the index does not prove out
    (see the module docstring), Malformed where the chunk itself is damaged."""
    head, data, records_at = file.indexed_chunk(entry)
    assert entry.expect is not None  # noqa: S101 - indexed entries carry their ChunkIndex
    index = _message_index(file, entry.expect)
    if index is None or any(cid not in file.index.channels for cid in index):
        return None
    offsets = np.concatenate([o for o, _ in index.values()]) if index else np.empty(0, np.int64)
    if offsets.size and (offsets.min() < 0 or offsets.max() + MESSAGE_HEAD.size > len(data)):
        return None
    fixed = np.frombuffer(data, np.uint8)[offsets[:, None] + _SPAN].view(_FIXED)[:, 0] if offsets.size \
        else np.empty(0, _FIXED)
    if not _fields_agree(fixed, index, head.start, head.end) or not _tiles(data, offsets, fixed):
        return None
    out, at = [], 0
    view = memoryview(data)
    for cid, (offs, _) in index.items():
        rows = fixed[at:at + offs.size]
        at += offs.size
        if cid in channel_ids and offs.size:
            out.append(_batch(cid, offs, rows, view, records_at, entry.verified))
    return out


def _message_index(file: McapFile, expect: ChunkIndex) -> dict[int, tuple[np.ndarray, np.ndarray]] | None:
    """channel id → (record offsets, log times) from the chunk's MessageIndex records; None if
    they do not parse or do not cover the channels the ChunkIndex names."""
    where = expect.message_index_offsets
    if not where:
        return {}
    first = min(where.values())
    raw = file.read_at(first, expect.message_index_length)
    out = {}
    for cid, offset in where.items():
        at = offset - first
        if at < 0 or at + _INDEX_HEAD.size > len(raw):
            return None
        opcode, length, channel_id, size = _INDEX_HEAD.unpack_from(raw, at)
        if opcode != Opcode.MESSAGE_INDEX or channel_id != cid or size % 16 or 6 + size != length \
                or at + RECORD_HEAD.size + length > len(raw):
            return None
        pairs = np.frombuffer(raw, "<u8", size // 8, at + _INDEX_HEAD.size).reshape(-1, 2)
        out[cid] = (pairs[:, 1].astype(np.int64), pairs[:, 0])
    return out


def _fields_agree(fixed: np.ndarray, index: dict, start: int, end: int) -> bool:
    """Every indexed offset holds a Message of the index's channel and log time, in the chunk's range."""
    empty = np.empty(0, np.int64)
    channels = np.concatenate([np.full(o.size, cid) for cid, (o, _) in index.items()]) if index else empty
    logs = np.concatenate([t for _, t in index.values()]) if index else empty
    return bool((fixed["opcode"] == Opcode.MESSAGE).all() and (fixed["length"] >= MESSAGE_FIXED).all()
                and (fixed["channel_id"] == channels).all() and (fixed["log_time"] == logs).all()
                and ((fixed["log_time"] >= start) & (fixed["log_time"] <= end)).all())


def _tiles(data, offsets: np.ndarray, fixed: np.ndarray) -> bool:
    """True if the messages do not overlap and everything between them parses as records that are
    not messages: then the index names every message of the chunk."""
    order = np.argsort(offsets, kind="stable")
    starts = offsets[order]
    ends = starts + RECORD_HEAD.size + fixed["length"][order].astype(np.int64)
    if ends.size and ends[-1] > len(data):
        return False
    gap_from = np.concatenate([[0], ends])
    gap_to = np.concatenate([starts, [len(data)]])
    if (gap_to < gap_from).any():
        return False
    for lo, hi in zip(gap_from[gap_to > gap_from].tolist(), gap_to[gap_to > gap_from].tolist()):
        records, _, _ = split_records(bytes(data[lo:hi]))
        if any(isinstance(r, Message) for r, _ in records):
            return False
    return True


def _batch(cid: int, offs: np.ndarray, rows: np.ndarray, view: memoryview, records_at: int,
           verified: bool) -> MessageBatch:
    """One channel's messages of a chunk: record order, then stably by log time."""
    order = np.argsort(offs, kind="stable")
    order = order[np.argsort(rows["log_time"][order], kind="stable")]
    offs, rows = offs[order], rows[order]
    firsts = offs + MESSAGE_HEAD.size
    lasts = offs + RECORD_HEAD.size + rows["length"].astype(np.int64)
    payloads = [view[a:b] for a, b in zip(firsts.tolist(), lasts.tolist())]
    return MessageBatch(cid, rows["log_time"].astype(np.int64), rows["publish_time"].astype(np.int64),
                        rows["sequence"].astype(np.int64), payloads,
                        firsts + records_at if records_at >= 0 else None, verified)


def _of_messages(messages: list[Message], verified: bool) -> list[MessageBatch]:
    """Batches of one entry's messages (record order): per channel, stably by log time."""
    by_channel: dict[int, list[Message]] = {}
    for message in messages:
        by_channel.setdefault(message.channel_id, []).append(message)
    return [_message_batch(cid, sorted(group, key=lambda m: m.log_time), verified)
            for cid, group in by_channel.items()]


def _message_batch(cid: int, messages: list[Message], verified: bool) -> MessageBatch:
    array = lambda values: np.fromiter(values, np.int64, len(messages))  # noqa: E731
    return MessageBatch(cid, array(m.log_time for m in messages), array(m.publish_time for m in messages),
                        array(m.sequence for m in messages), [m.data for m in messages], None, verified)


def grouped(tagged: Iterable[tuple[Message, bool]], size: int = GROUP) -> Iterator[MessageBatch]:
    """(message, verified) pairs in log-time order as batches of up to ``size`` per channel; the
    batches read before an error from ``tagged`` are yielded before it is raised."""
    pending: dict[int, list[tuple[Message, bool]]] = {}
    try:
        for message, verified in tagged:
            group = pending.setdefault(message.channel_id, [])
            group.append((message, verified))
            if len(group) >= size:
                yield _pairs_batch(message.channel_id, pending.pop(message.channel_id))
    except BagError:
        yield from (_pairs_batch(cid, group) for cid, group in pending.items())
        raise
    yield from (_pairs_batch(cid, group) for cid, group in pending.items())


def _pairs_batch(cid: int, group: list[tuple[Message, bool]]) -> MessageBatch:
    return _message_batch(cid, [m for m, _ in group], all(v for _, v in group))

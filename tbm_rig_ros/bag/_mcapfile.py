"""One MCAP file read defensively: every failure becomes a BagError naming the file.

Index: from the summary section when the file is complete and its summary sound (when the
Footer stores a summary CRC it must match: a damaged summary is never trusted); otherwise
(``recover=True`` on an incomplete file, ``walk=True``, or a writer that left no
statistics/chunk index) by walking the records (``_walk``). Records are parsed strictly
(``_records``). Messages come out in log-time order by a k-way merge over chunks (a chunk is
loaded once the merge reaches its start time).

What a strict read checks, so that a file that reads without BagError reads right: a chunk
the summary names must agree with its ChunkIndex (length, time range, compression) and pass
its CRC; every record in it must be well-formed; every message's channel must be declared
and its log time lie in the chunk's range; and a complete pass over a channel's messages
must find as many as the summary's statistics count. With ``recover=True`` damaged chunks
are skipped and noted instead of raising.
"""

from __future__ import annotations

import heapq
import io
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import BinaryIO

from mcap.opcode import Opcode
from mcap.records import Channel, ChunkIndex, Message, Metadata, MetadataIndex, Schema, Statistics

from ._crc import crc32
from ._index import SOURCE_SUMMARY, SOURCE_SUMMARY_NO_CRC, Entry, Index
from ._records import (
    FOOTER_RECORD_SIZE,
    RECORD_HEAD,
    ChunkHead,
    Malformed,
    chunk_data,
    parse_channel,
    parse_chunk_head,
    parse_chunk_index,
    parse_footer,
    parse_metadata,
    parse_metadata_index,
    parse_schema,
    parse_statistics,
    split_records,
)
from ._walk import absorb_summary_copies, walk
from .errors import BagError

MAGIC = b"\x89MCAP0\r\n"
_MIN_COMPLETE_SIZE = 2 * len(MAGIC) + FOOTER_RECORD_SIZE
_FOOTER_CRC_PREFIX = 1 + 8 + 8 + 8  # the Footer's bytes its summary CRC covers
_SKIPPED_IN_SUMMARY = frozenset({Opcode.ATTACHMENT_INDEX, Opcode.SUMMARY_OFFSET})


@dataclass(frozen=True)
class Summary:
    """A file's summary section; ``checked``: its CRC was stored and matched."""

    schemas: dict[int, Schema]
    channels: dict[int, Channel]
    statistics: Statistics | None
    chunk_indexes: tuple[ChunkIndex, ...]
    metadata_indexes: tuple[MetadataIndex, ...]
    checked: bool


def _describe(exc: BaseException) -> str:
    """An exception as text, never empty."""
    return str(exc) or type(exc).__name__


def _corrupt(path: Path, where: str, exc: BaseException) -> BagError:
    """A BagError for a damaged file, keeping the underlying exception as the cause."""
    return BagError(f"{path} is corrupt ({where}): {_describe(exc)}")


def _read_at(stream: BinaryIO, offset: int, count: int) -> bytes:
    stream.seek(offset)
    return stream.read(count)


def read_summary(stream: BinaryIO, size: int) -> Summary | None:
    """The summary section of a complete file (None if it has none); Malformed if damaged."""
    footer_offset = size - len(MAGIC) - FOOTER_RECORD_SIZE
    footer = parse_footer(_read_at(stream, footer_offset, FOOTER_RECORD_SIZE))
    if footer.summary_start == 0:
        return None
    if not len(MAGIC) < footer.summary_start <= footer_offset:
        raise Malformed(f"Footer puts the summary at byte {footer.summary_start}, outside "
                        f"the file's {size} bytes")
    end = footer.summary_offset_start or footer_offset
    if not footer.summary_start <= end <= footer_offset:
        raise Malformed(f"Footer puts the summary offsets at byte {end}, outside the summary")
    data = _read_at(stream, footer.summary_start, footer_offset - footer.summary_start)
    if footer.summary_crc:
        crc = crc32(_read_at(stream, footer_offset, _FOOTER_CRC_PREFIX), crc32(data))
        if crc != footer.summary_crc:
            raise Malformed(f"summary section fails its CRC (stored {footer.summary_crc:#010x}, "
                            f"computed {crc:#010x})")
    return _parse_summary(data[:end - footer.summary_start], bool(footer.summary_crc))


def _parse_summary(data: bytes, checked: bool) -> Summary:
    """The records of a summary section (before its summary offsets)."""
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    chunks: list[ChunkIndex] = []
    metadata: list[MetadataIndex] = []
    statistics = None
    pos = 0
    while pos < len(data):
        if pos + RECORD_HEAD.size > len(data):
            raise Malformed(f"summary record at offset {pos} is cut off")
        opcode, length = RECORD_HEAD.unpack_from(data, pos)
        body = data[pos + RECORD_HEAD.size:pos + RECORD_HEAD.size + length]
        if len(body) != length:
            raise Malformed(f"summary record at offset {pos} ({length} bytes) runs past the "
                            "summary")
        if opcode == Opcode.SCHEMA:
            schema = parse_schema(body)
            schemas[schema.id] = schema
        elif opcode == Opcode.CHANNEL:
            channel = parse_channel(body)
            channels[channel.id] = channel
        elif opcode == Opcode.STATISTICS:
            statistics = parse_statistics(body)
        elif opcode == Opcode.CHUNK_INDEX:
            chunks.append(parse_chunk_index(body))
        elif opcode == Opcode.METADATA_INDEX:
            metadata.append(parse_metadata_index(body))
        elif opcode not in _SKIPPED_IN_SUMMARY and opcode < 0x80:
            raise Malformed(f"summary record at offset {pos} has opcode {opcode:#04x}, which "
                            "does not belong in a summary")
        pos += RECORD_HEAD.size + length
    return Summary(schemas, channels, statistics, tuple(chunks), tuple(metadata), checked)


def _index_from_summary(summary: Summary) -> Index | None:
    """The index a summary provides; None if it lacks statistics or chunk indexes."""
    stats = summary.statistics
    if stats is None or (stats.message_count and not summary.chunk_indexes):
        return None
    index = Index(counts=dict(stats.channel_message_counts))
    absorb_summary_copies(index, summary.schemas, summary.channels, _source(summary))
    if stats.message_count:
        index.start, index.end = stats.message_start_time, stats.message_end_time
    for chunk in summary.chunk_indexes:
        channels = frozenset(chunk.message_index_offsets) or None
        index.entries.append(Entry(chunk.message_start_time, chunk.message_end_time,
                                   chunk.chunk_start_offset, channels, expect=chunk))
    return index


def _source(summary: Summary) -> str:
    return SOURCE_SUMMARY if summary.checked else SOURCE_SUMMARY_NO_CRC


def check_magic(stream: BinaryIO, path: Path, recover: bool) -> tuple[int, bool]:
    """(size, complete): BagError for an empty or non-MCAP file, or (unless ``recover``) a
    file without the closing magic, i.e. one whose writer never finished."""
    size = stream.seek(0, io.SEEK_END)
    if size == 0:
        raise BagError(f"{path} is empty (0 bytes), not an MCAP file")
    head = _read_at(stream, 0, len(MAGIC))
    if head != MAGIC:
        raise BagError(f"{path} is not an MCAP file (starts with {head!r})")
    complete = size >= _MIN_COMPLETE_SIZE and \
        _read_at(stream, size - len(MAGIC), len(MAGIC)) == MAGIC
    if not complete and not recover:
        raise BagError(f"{path} is truncated: it has no MCAP footer, so its writer never "
                       "finished (killed?); open it with recover=True to read the complete "
                       "chunks")
    return size, complete


class McapFile:
    """An open, indexed .mcap file; ``recover=True`` accepts truncated or damaged files."""

    def __init__(self, path: Path, *, recover: bool = False, walk: bool = False) -> None:
        """Open and index ``path``; BagError if it cannot be read as (allowed) MCAP.

        ``walk``: index by walking the records even if the file has a summary (whose
        Schema and Channel records and chunk offsets then still count, if it is sound).
        """
        self.path = Path(path)
        self._recover = recover
        try:
            self._stream: BinaryIO = self.path.open("rb")
        except OSError as exc:
            raise BagError(f"cannot open {self.path}: {exc}") from exc
        try:
            self._size, self.complete = check_magic(self._stream, self.path, recover)
            self.index = self._build_index(recover, walk)
        except BaseException:
            self._stream.close()
            raise

    def _build_index(self, recover: bool, force_walk: bool) -> Index:
        """Summary-based index for complete files, else a record walk."""
        notes: list[str] = []
        self._summary = self._read_summary(recover, notes) if self.complete else None
        index = None
        if self._summary is not None and not force_walk:
            index = _index_from_summary(self._summary)
        self._counted = index is not None  # counts from statistics: check them on a full pass
        if index is None:
            index = Index()
            if self._summary is not None:
                absorb_summary_copies(index, self._summary.schemas, self._summary.channels,
                                      _source(self._summary))
                index.known_chunks = tuple(sorted(
                    c.chunk_start_offset for c in self._summary.chunk_indexes))
            walk(self._stream, self._size, self.path, index, tolerant=recover)
        index.damage[:0] = notes
        return index

    def _read_summary(self, recover: bool, notes: list[str]) -> Summary | None:
        """The summary, or (recovering) None and a note if it is damaged."""
        try:
            return read_summary(self._stream, self._size)
        except Malformed as exc:
            if not recover:
                raise _corrupt(self.path, "summary section", exc) from None
            notes.append(f"summary section unusable ({exc}): used the data section alone")
            return None

    @property
    def size(self) -> int:
        """The file's size in bytes."""
        return self._size

    def close(self) -> None:
        """Close the file (idempotent)."""
        self._stream.close()

    def metadata_records(self) -> list[Metadata]:
        """The file's Metadata records (e.g. rosbag2's ``serialized_metadata``)."""
        if self._summary is None or self.index.metadata:
            return list(self.index.metadata)
        try:
            return [self._metadata_at(m) for m in self._summary.metadata_indexes]
        except Malformed as exc:
            raise _corrupt(self.path, "metadata records", exc) from None

    def _metadata_at(self, where: MetadataIndex) -> Metadata:
        record = _read_at(self._stream, where.offset, where.length)
        if len(record) != where.length or where.length < RECORD_HEAD.size:
            raise Malformed(f"Metadata record at byte {where.offset} runs past the file")
        opcode, length = RECORD_HEAD.unpack_from(record)
        if opcode != Opcode.METADATA or RECORD_HEAD.size + length != where.length:
            raise Malformed(f"no Metadata record of {where.length} bytes at byte {where.offset}")
        return parse_metadata(record[RECORD_HEAD.size:])

    def _load(self, entry: Entry) -> list[Message]:
        """The messages of an entry (none, noted, if damaged and recovering)."""
        try:
            if entry.span is None:
                return self._load_indexed_chunk(entry)
            data = _read_at(self._stream, entry.span[0], entry.span[1] - entry.span[0])
            if entry.head is not None:
                data = chunk_data(entry.head, data, exact_size=not self._recover)
            records, _, _ = split_records(data)
            return [r for r, _ in records if isinstance(r, Message)][:entry.keep]
        except Malformed as exc:
            if not self._recover:
                raise _corrupt(self.path, f"chunk at byte {entry.offset}", exc) from None
            self.index.damage.append(f"skipped chunk at byte {entry.offset}: {exc}")
            return []

    def load(self, entry: Entry) -> list[Message]:
        """The messages of one entry in record order (BagError if damaged, unless recovering)."""
        return self._load(entry)

    def _load_indexed_chunk(self, entry: Entry) -> list[Message]:
        """The messages of the chunk a ChunkIndex names, checked against that index."""
        head, data, _ = self.indexed_chunk(entry)
        records, _, _ = split_records(bytes(data))
        messages = [r for r, _ in records if isinstance(r, Message)]
        for message in messages:
            self._check_message(message, head.start, head.end)
        return messages

    def indexed_chunk(self, entry: Entry) -> tuple[ChunkHead, bytes | memoryview, int]:
        """(head, uncompressed records, file offset of the records or -1 if compressed) of the
        chunk a ChunkIndex names, checked against that index and its CRC; Malformed if not."""
        expect = entry.expect
        assert expect is not None  # noqa: S101 - summary entries always carry their index
        head_bytes = _read_at(self._stream, entry.offset, RECORD_HEAD.size)
        if len(head_bytes) < RECORD_HEAD.size:
            raise Malformed("the chunk index points past the end of the file")
        opcode, length = RECORD_HEAD.unpack(head_bytes)
        if opcode != Opcode.CHUNK:
            raise Malformed(f"expected a Chunk record, found opcode {opcode:#04x}")
        if RECORD_HEAD.size + length != expect.chunk_length:
            raise Malformed(f"the Chunk record is {RECORD_HEAD.size + length} bytes, its chunk "
                            f"index says {expect.chunk_length}")
        body = _read_at(self._stream, entry.offset + RECORD_HEAD.size, length)
        if len(body) != length:
            raise Malformed(f"the Chunk record ({length} bytes) runs past the end of the file")
        head = parse_chunk_head(body)
        if not head.consistent_with(length):
            raise Malformed(f"its record length {length} and its records' length "
                            f"{head.records_length} disagree")
        said = (head.start, head.end, head.compression)
        if said != (expect.message_start_time, expect.message_end_time, expect.compression):
            raise Malformed(f"its head says (start, end, compression) = {said}, its chunk index "
                            f"{(expect.message_start_time, expect.message_end_time, expect.compression)}")
        at = entry.offset + RECORD_HEAD.size + head.head_size if head.compression == "" else -1
        return head, chunk_data(head, memoryview(body)[head.head_size:]), at

    def read_at(self, offset: int, count: int) -> bytes:
        """Up to ``count`` bytes of the file from ``offset``."""
        return _read_at(self._stream, offset, count)

    def _check_message(self, message: Message, start: int, end: int) -> None:
        """Malformed unless the message's channel is declared and its time in range."""
        if message.channel_id not in self.index.channels:
            raise Malformed(f"a message on channel {message.channel_id}, which the file does "
                            "not declare")
        if not start <= message.log_time <= end:
            raise Malformed(f"a message logged at {message.log_time} ns, outside the chunk's "
                            f"range [{start}, {end}] ns")

    def messages(self, channel_ids: frozenset[int] | None = None) -> Iterator[Message]:
        """Messages of ``channel_ids`` (None: all) in log-time order, file order on ties."""
        for message, _ in self.tagged_messages(channel_ids):
            yield message

    def tagged_messages(self, channel_ids: frozenset[int] | None = None
                        ) -> Iterator[tuple[Message, bool]]:
        """(message, verified) like :meth:`messages`; verified: a CRC vouches for its bytes."""
        entries = sorted((e for e in self.index.entries
                          if channel_ids is None or e.channels is None
                          or not e.channels.isdisjoint(channel_ids)),
                         key=lambda e: (e.start, e.offset))
        heap: list[tuple[int, int, Message, bool]] = []
        counted: dict[int, int] = {}
        tiebreak = position = 0
        while position < len(entries) or heap:
            while position < len(entries) and (not heap or entries[position].start <= heap[0][0]):
                entry = entries[position]
                for message in self._load(entry):
                    if channel_ids is None or message.channel_id in channel_ids:
                        heapq.heappush(heap, (message.log_time, tiebreak, message, entry.verified))
                        tiebreak += 1
                position += 1
            if heap:
                _, _, message, verified = heapq.heappop(heap)
                counted[message.channel_id] = counted.get(message.channel_id, 0) + 1
                yield message, verified
        self.check_counts(channel_ids, counted)

    def check_counts(self, channel_ids: frozenset[int] | None, counted: dict[int, int]) -> None:
        """After a full pass: BagError unless the chunks held what the statistics count."""
        if not self._counted or self._recover:
            return
        wanted = set(self.index.counts) | set(counted) if channel_ids is None else channel_ids
        for channel_id in sorted(wanted):
            stated, found = self.index.counts.get(channel_id, 0), counted.get(channel_id, 0)
            if stated != found:
                channel = self.index.channels.get(channel_id)
                topic = f" ({channel.topic})" if channel else ""
                raise BagError(f"{self.path} is corrupt (summary statistics): they count "
                               f"{stated} messages on channel {channel_id}{topic}, its chunks "
                               f"hold {found}")


"""A lean MCAP writer: the records mcap.writer.Writer writes, without copying message payloads.

mcap's Writer copies every payload into a BytesIO chunk buffer, then the chunk into a record
buffer, then into the file (≈ 70 µs per 40 kB message on this machine). Here a chunk is a list
of byte strings: each message adds a 27-byte record head and a reference to its payload, the CRC
is updated incrementally, and the chunk's new records go to the file with one write. Every other
record (header, schema, channel, message index, metadata, statistics, chunk index, summary
offsets, footer) is written with mcap's own record classes.

Layout: Header; Schema and Channel records in the data section as they are registered (outside
chunks, so a file cut short still declares them before their messages); Chunk + its
MessageIndex records; Metadata; DataEnd; summary (schemas, channels, statistics, chunk indexes,
metadata indexes, summary offsets); Footer.

A chunk ends before the message that would take it past `chunk_size` bytes of records (a message
larger than that gets a chunk of its own). A `flush()` before that does not end an uncompressed
chunk: it writes the chunk as it is so far as the file's last record (a complete, valid Chunk
record; its MessageIndex records follow only when the chunk ends), and later flushes extend it in
place. The file only ever grows at its end, apart from one patch: the new message records are
appended after the records already on disk, then the chunk's fixed-size head (length, end time,
size, CRC: one write of 49 bytes) is patched to cover them. A SIGKILL between those steps leaves
the previous version of the chunk intact, followed by whole Message records and at most one cut
one; `bag recover` keeps the chunk and the whole records. A compressed chunk cannot grow in place,
so there a flush ends it (chunks are then as large as one flush period's data).
"""

from __future__ import annotations

import struct
from collections import defaultdict
from collections.abc import Sequence
from typing import BinaryIO

from mcap.data_stream import RecordBuilder
from mcap.opcode import Opcode
from mcap.records import (
    Channel,
    ChunkIndex,
    DataEnd,
    Footer,
    Header,
    Metadata,
    MetadataIndex,
    Schema,
    Statistics,
    SummaryOffset,
)

from ._crc import crc32
from ._mcapfile import MAGIC
from ._records import MESSAGE_FIXED, MESSAGE_HEAD
from .errors import BagError

_CHUNK_HEAD = struct.Struct("<BQQQQI")     # opcode, length, start, end, uncompressed size, crc
_FOOTER_PREFIX = struct.Struct("<BQQQ")


def _compressor(compression: str):
    if compression == "zstd":
        import zstandard
        return zstandard.ZstdCompressor().compress
    if compression == "lz4":
        import lz4.frame
        return lz4.frame.compress
    if compression:
        raise BagError(f"compression={compression!r}: allowed '', 'zstd', 'lz4'")
    return None


def message_index_record(channel_id: int, records: list[tuple[int, int]]) -> bytes:
    """A MessageIndex record, as mcap's MessageIndex.write makes it, packed in one call (mcap's
    writes each number separately: 5.6 µs per message of a 100-sample chunk)."""
    body = 2 + 4 + 16 * len(records)
    flat = [number for entry in records for number in entry]
    return struct.pack(f"<BQHI{len(flat)}Q", Opcode.MESSAGE_INDEX, body, channel_id, 16 * len(records), *flat)


class _Chunk:
    """The chunk being built: records not yet on disk, index, time range and CRC of all records."""

    def __init__(self) -> None:
        self.pieces: list[bytes] = []     # record bytes not yet written to the file
        self.size = 0                     # bytes of all records (on disk or not)
        self.disk_size = 0                # bytes of records already in the file
        self.disk_offset: int | None = None  # where the chunk record starts, once written
        self.crc = 0
        self.start = 0
        self.end = 0
        self.indexes: dict[int, list[tuple[int, int]]] = {}

    @property
    def empty(self) -> bool:
        return self.size == 0

    def pending(self) -> tuple[bytes, int]:
        """The records not yet on disk as one string, and the chunk's CRC once they are (one CRC
        call per write instead of two per message). Nothing changes until `written`."""
        records = b"".join(self.pieces)
        return records, crc32(records, self.crc)

    def written(self, crc: int) -> None:
        """The pending records are on disk (a failed write keeps them pending, for the retry)."""
        self.crc, self.pieces, self.disk_size = crc, [], self.size


class LeanWriter:
    """Drop-in for the part of mcap.writer.Writer that BagWriter uses (chunked, indexed)."""

    def __init__(self, stream: BinaryIO, chunk_size: int = 786_432, compression: str = "") -> None:
        self._stream = stream
        self._chunk_size = chunk_size
        self._compression = compression
        self._compress = _compressor(compression)
        self._chunk = _Chunk()
        self._schemas: dict[int, Schema] = {}
        self._channels: dict[int, Channel] = {}
        self._chunk_indexes: list[ChunkIndex] = []
        self._metadata_indexes: list[MetadataIndex] = []
        self._stats = Statistics(message_count=0, schema_count=0, channel_count=0,
                                 attachment_count=0, metadata_count=0, chunk_count=0,
                                 message_start_time=0, message_end_time=0,
                                 channel_message_counts=defaultdict(int))

    def _write_record(self, record) -> int:
        """Write one record at the end of the file; return its offset.

        A chunk already (provisionally) on disk is ended first: it must stay the file's tail."""
        if self._chunk.disk_offset is not None:
            self._end_chunk()
        builder = RecordBuilder()
        record.write(builder)
        offset = self._stream.tell()
        self._stream.write(builder.end())
        return offset

    @property
    def size_bytes(self) -> int:
        """The file's size once everything added so far is written (chunk head not counted)."""
        return self._stream.tell() + self._chunk.size - self._chunk.disk_size

    def start(self, profile: str = "", library: str = "") -> None:
        self._stream.write(MAGIC)
        self._write_record(Header(profile=profile, library=library))

    def register_schema(self, name: str, encoding: str, data: bytes) -> int:
        schema = Schema(id=len(self._schemas) + 1, name=name, encoding=encoding, data=data)
        self._schemas[schema.id] = schema
        self._stats.schema_count += 1
        self._write_record(schema)
        return schema.id

    def register_channel(self, topic: str, message_encoding: str, schema_id: int,
                         metadata: dict[str, str] | None = None) -> int:
        channel = Channel(id=len(self._channels) + 1, topic=topic, message_encoding=message_encoding,
                          schema_id=schema_id, metadata=dict(metadata or {}))
        self._channels[channel.id] = channel
        self._stats.channel_count += 1
        self._write_record(channel)
        return channel.id

    def add_message(self, channel_id: int, log_time: int, data: bytes, publish_time: int,
                    sequence: int = 0) -> None:
        _, error = self.add_messages(channel_id, ((data, log_time, publish_time, sequence),))
        if error is not None:
            raise error

    def add_messages(self, channel_id: int, items: Sequence[tuple[bytes, int, int, int]]
                     ) -> tuple[int, Exception | None]:
        """`add_message` for each ``(data, log_time, publish_time, sequence)``, in one loop (a
        recorder's drain: 2-3x less Python per message); (how many were added, the error that
        stopped it or None)."""
        pack, head_size, limit = MESSAGE_HEAD.pack, MESSAGE_HEAD.size, self._chunk_size
        added, error = 0, None
        try:
            for data, log_time, publish_time, sequence in items:
                chunk = self._chunk
                if chunk.size and chunk.size + head_size + len(data) > limit:
                    self._end_chunk()  # first: if writing fails, the message is not taken
                    chunk = self._chunk
                if chunk.size:
                    chunk.start, chunk.end = min(chunk.start, log_time), max(chunk.end, log_time)
                else:
                    chunk.start = chunk.end = log_time
                chunk.indexes.setdefault(channel_id, []).append((log_time, chunk.size))
                chunk.pieces += (pack(Opcode.MESSAGE, MESSAGE_FIXED + len(data), channel_id, sequence, log_time,
                                      publish_time), data)
                chunk.size += head_size + len(data)
                added += 1
        except Exception as exc:  # noqa: BLE001 - a chunk that could not be written: the caller's to raise
            error = exc
        if added:
            self._count(channel_id, items[:added])
        return added, error

    def _count(self, channel_id: int, items: Sequence[tuple[bytes, int, int, int]]) -> None:
        stats, times = self._stats, [item[1] for item in items]
        lo, hi = min(times), max(times)
        if stats.message_count:
            lo, hi = min(lo, stats.message_start_time), max(hi, stats.message_end_time)
        stats.message_start_time, stats.message_end_time = lo, hi
        stats.message_count += len(items)
        stats.channel_message_counts[channel_id] += len(items)

    def _end_chunk(self) -> None:
        """Write the chunk in its final form with its message indexes; start a new one."""
        if self._chunk.empty:
            return
        records_size = self._write_chunk()
        self._chunk_indexes.append(self._write_message_indexes(self._chunk, records_size))
        self._stats.chunk_count += 1
        self._chunk = _Chunk()

    def _write_chunk(self) -> int:
        """Write the chunk as it is now at its offset (the file's tail); its records' size."""
        chunk, stream = self._chunk, self._stream
        if chunk.disk_offset is None:
            chunk.disk_offset = stream.tell()
        records, crc = chunk.pending()
        if self._compress is not None:   # a compressed chunk is written once, whole
            records = self._compress(records)
            records_size = len(records)
            stream.seek(chunk.disk_offset)
            stream.write(self._chunk_head(chunk, records_size, crc))
            stream.write(records)
        else:
            records_size = chunk.size
            head = self._chunk_head(chunk, records_size, crc)
            records_start = chunk.disk_offset + len(head)
            stream.seek(records_start + chunk.disk_size)  # new records after those on disk ...
            stream.write(records)   # one copy: 2x faster than writelines of the pieces at 40 kB
            stream.seek(chunk.disk_offset)                 # ... then the head that covers them
            stream.write(head)
            stream.seek(records_start + records_size)
        chunk.written(crc)
        return records_size

    def _chunk_head(self, chunk: _Chunk, records_size: int, crc: int) -> bytes:
        name = self._compression.encode()
        length = 8 + 8 + 8 + 4 + 4 + len(name) + 8 + records_size
        return (_CHUNK_HEAD.pack(Opcode.CHUNK, length, chunk.start, chunk.end, chunk.size, crc)
                + struct.pack("<I", len(name)) + name + struct.pack("<Q", records_size))

    def _write_message_indexes(self, chunk: _Chunk, records_size: int) -> ChunkIndex:
        index_start = self._stream.tell()
        pieces, offsets, size = [], {}, 0
        for channel_id, records in chunk.indexes.items():
            offsets[channel_id] = index_start + size
            pieces.append(message_index_record(channel_id, records))
            size += len(pieces[-1])
        self._stream.write(b"".join(pieces))
        assert chunk.disk_offset is not None
        return ChunkIndex(
            message_start_time=chunk.start, message_end_time=chunk.end,
            chunk_start_offset=chunk.disk_offset, chunk_length=index_start - chunk.disk_offset,
            message_index_offsets=offsets, message_index_length=self._stream.tell() - index_start,
            compression=self._compression, compressed_size=records_size,
            uncompressed_size=chunk.size)

    def flush(self) -> None:
        """Put every message added so far in the file and hand the file buffer to the OS.

        An uncompressed chunk is written provisionally and keeps growing; a compressed one ends."""
        if self._compress is not None:
            self._end_chunk()
        elif not self._chunk.empty:
            self._write_chunk()
        self._stream.flush()

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        self._end_chunk()
        offset = self._write_record(Metadata(name=name, metadata=data))
        self._stats.metadata_count += 1
        self._metadata_indexes.append(MetadataIndex(offset=offset, length=self._stream.tell() - offset,
                                                    name=name))

    def finish(self) -> None:
        """Last chunk, DataEnd, summary and footer (the stream stays open)."""
        self._end_chunk()
        self._write_record(DataEnd(data_section_crc=0))
        summary_start = self._stream.tell()
        builder = RecordBuilder()
        offsets = []
        groups = ((Opcode.SCHEMA, self._schemas.values()), (Opcode.CHANNEL, self._channels.values()),
                  (Opcode.STATISTICS, [self._stats]), (Opcode.CHUNK_INDEX, self._chunk_indexes),
                  (Opcode.METADATA_INDEX, self._metadata_indexes))
        for opcode, records in groups:
            group_start = builder.count
            for record in records:
                record.write(builder)
            if builder.count > group_start:
                offsets.append(SummaryOffset(group_opcode=opcode, group_start=summary_start + group_start,
                                             group_length=builder.count - group_start))
        summary_offset_start = summary_start + builder.count
        for offset in offsets:
            offset.write(builder)
        summary = builder.end()
        crc = crc32(_FOOTER_PREFIX.pack(Opcode.FOOTER, 8 + 8 + 4, summary_start, summary_offset_start),
                         crc32(summary))
        self._stream.write(summary)
        self._write_record(Footer(summary_start=summary_start, summary_offset_start=summary_offset_start,
                                  summary_crc=crc))
        self._stream.write(MAGIC)

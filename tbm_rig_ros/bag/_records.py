"""Strict parsers for MCAP record bodies (no I/O): damaged bytes raise Malformed.

mcap's own readers are lenient on damaged input: a short read returns fewer bytes instead of
failing, lengths are not checked against the record, and a chunk's ``uncompressed_size`` is
handed to the decompressor as an allocation size. Here every length is checked against the
bytes at hand, every byte of a record body must be consumed, and decompression is bounded by
the size the chunk declares, so damaged bytes raise :class:`Malformed` (naming what is wrong)
and never yield a record that only looks right. Records come out as mcap's record classes.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from typing import TypeVar

from mcap.opcode import Opcode
from mcap.records import (
    Channel,
    ChunkIndex,
    Message,
    Metadata,
    MetadataIndex,
    Schema,
    Statistics,
)

from ._crc import crc32

RECORD_HEAD = struct.Struct("<BQ")          # opcode, body length
MESSAGE_HEAD = struct.Struct("<BQHIQQ")     # opcode, length, channel, sequence, log, publish
MESSAGE_FIXED = MESSAGE_HEAD.size - RECORD_HEAD.size
MAX_CHUNK_BYTES = 1 << 32                   # mcap's default record size limit (4 GiB)
MAX_COMPRESSION_NAME = 16                   # "zstd", "lz4", "": longer names are damage
_CHUNK_FIXED = struct.Struct("<QQQII")      # start, end, uncompressed size, crc, name length
_FOOTER_BODY = struct.Struct("<QQI")
FOOTER_RECORD_SIZE = RECORD_HEAD.size + _FOOTER_BODY.size
_U16 = struct.Struct("<H")
_U32 = struct.Struct("<I")
_U64 = struct.Struct("<Q")
_READ_PIECE = 1 << 20


class Malformed(ValueError):
    """Bytes that do not parse as the record their opcode names; the message says what."""


class _Cursor:
    """Bounds-checked little-endian reads from one record body."""

    __slots__ = ("_data", "_pos", "_what")

    def __init__(self, data: bytes, what: str) -> None:
        self._data = data
        self._pos = 0
        self._what = what

    def take(self, count: int) -> bytes:
        """The next ``count`` bytes; Malformed if the body has fewer."""
        end = self._pos + count
        if count < 0 or end > len(self._data):
            raise Malformed(f"{self._what}: needs {count} bytes at offset {self._pos}, "
                            f"{len(self._data) - self._pos} left")
        chunk = self._data[self._pos:end]
        self._pos = end
        return bytes(chunk)

    def number(self, fmt: struct.Struct) -> int:
        """One unsigned integer of ``fmt``."""
        (value,) = fmt.unpack(self.take(fmt.size))
        return int(value)

    def string(self) -> str:
        """A uint32-length-prefixed UTF-8 string."""
        raw = self.take(self.number(_U32))
        try:
            return raw.decode("utf-8")
        except UnicodeDecodeError as exc:
            raise Malformed(f"{self._what}: string is not UTF-8 ({exc})") from None

    def blob(self, length_fmt: struct.Struct = _U32) -> bytes:
        """Length-prefixed bytes."""
        return self.take(self.number(length_fmt))

    def string_map(self) -> dict[str, str]:
        """A map<string, string> (uint32 byte length, then key/value pairs)."""
        inner = _Cursor(self.blob(), f"{self._what} map")
        result = {}
        while not inner.at_end():
            key = inner.string()
            result[key] = inner.string()
        return result

    def id_map(self, value_fmt: struct.Struct) -> dict[int, int]:
        """A map<uint16, value_fmt> (uint32 byte length, then pairs)."""
        inner = _Cursor(self.blob(), f"{self._what} map")
        result = {}
        while not inner.at_end():
            key = inner.number(_U16)
            result[key] = inner.number(value_fmt)
        return result

    def at_end(self) -> bool:
        """Whether every byte has been read."""
        return self._pos >= len(self._data)

    def done(self) -> None:
        """Malformed unless every byte of the body has been read."""
        if not self.at_end():
            raise Malformed(f"{self._what}: {len(self._data) - self._pos} bytes left over "
                            "after its last field (wrong length?)")


def parse_schema(body: bytes) -> Schema:
    """A Schema record body."""
    cur = _Cursor(body, "Schema record")
    schema_id = cur.number(_U16)
    name, encoding, data = cur.string(), cur.string(), cur.blob()
    cur.done()
    if schema_id == 0:
        raise Malformed("Schema record with id 0 (reserved for 'no schema')")
    return Schema(id=schema_id, name=name, encoding=encoding, data=data)


def parse_channel(body: bytes) -> Channel:
    """A Channel record body."""
    cur = _Cursor(body, "Channel record")
    channel_id, schema_id = cur.number(_U16), cur.number(_U16)
    topic, encoding, metadata = cur.string(), cur.string(), cur.string_map()
    cur.done()
    return Channel(id=channel_id, schema_id=schema_id, topic=topic, message_encoding=encoding,
                   metadata=metadata)


def parse_message(body: bytes) -> Message:
    """A Message record body (the payload is everything after the fixed fields)."""
    if len(body) < MESSAGE_FIXED:
        raise Malformed(f"Message record of {len(body)} bytes, shorter than its "
                        f"{MESSAGE_FIXED} bytes of fixed fields")
    channel_id, sequence, log_time, publish_time = struct.unpack_from("<HIQQ", body)
    return Message(channel_id=channel_id, sequence=sequence, log_time=log_time,
                   publish_time=publish_time, data=bytes(body[MESSAGE_FIXED:]))


def parse_metadata(body: bytes) -> Metadata:
    """A Metadata record body."""
    cur = _Cursor(body, "Metadata record")
    name, metadata = cur.string(), cur.string_map()
    cur.done()
    return Metadata(name=name, metadata=metadata)


def check_message_index(body: bytes) -> None:
    """Malformed unless ``body`` is a well-formed MessageIndex record (its content is unused)."""
    cur = _Cursor(body, "MessageIndex record")
    cur.number(_U16)
    entries = cur.blob()
    cur.done()
    if len(entries) % 16:
        raise Malformed(f"MessageIndex record with {len(entries)} bytes of entries, "
                        "not a multiple of 16")


def parse_header(body: bytes) -> None:
    """Malformed unless ``body`` is a well-formed Header record."""
    cur = _Cursor(body, "Header record")
    cur.string()
    cur.string()
    cur.done()


def parse_statistics(body: bytes) -> Statistics:
    """A Statistics record body."""
    cur = _Cursor(body, "Statistics record")
    message_count, schema_count = cur.number(_U64), cur.number(_U16)
    channel_count, attachment_count = cur.number(_U32), cur.number(_U32)
    metadata_count, chunk_count = cur.number(_U32), cur.number(_U32)
    start, end = cur.number(_U64), cur.number(_U64)
    counts = cur.id_map(_U64)
    cur.done()
    return Statistics(message_count=message_count, schema_count=schema_count,
                      channel_count=channel_count, attachment_count=attachment_count,
                      metadata_count=metadata_count, chunk_count=chunk_count,
                      message_start_time=start, message_end_time=end,
                      channel_message_counts=counts)


def parse_chunk_index(body: bytes) -> ChunkIndex:
    """A ChunkIndex record body."""
    cur = _Cursor(body, "ChunkIndex record")
    start, end = cur.number(_U64), cur.number(_U64)
    offset, length = cur.number(_U64), cur.number(_U64)
    offsets = cur.id_map(_U64)
    index_length, compression = cur.number(_U64), cur.string()
    compressed, uncompressed = cur.number(_U64), cur.number(_U64)
    cur.done()
    return ChunkIndex(message_start_time=start, message_end_time=end, chunk_start_offset=offset,
                      chunk_length=length, message_index_offsets=offsets,
                      message_index_length=index_length, compression=compression,
                      compressed_size=compressed, uncompressed_size=uncompressed)


def parse_metadata_index(body: bytes) -> MetadataIndex:
    """A MetadataIndex record body."""
    cur = _Cursor(body, "MetadataIndex record")
    offset, length, name = cur.number(_U64), cur.number(_U64), cur.string()
    cur.done()
    return MetadataIndex(offset=offset, length=length, name=name)


@dataclass(frozen=True)
class Footer:
    """The Footer record: where the summary starts and its CRC (0: none stored)."""

    summary_start: int
    summary_offset_start: int
    summary_crc: int


def parse_footer(record: bytes) -> Footer:
    """The whole Footer record (head included)."""
    if len(record) != FOOTER_RECORD_SIZE:
        raise Malformed(f"Footer record of {len(record)} bytes, expected {FOOTER_RECORD_SIZE}")
    opcode, length = RECORD_HEAD.unpack_from(record)
    if opcode != Opcode.FOOTER or length != _FOOTER_BODY.size:
        raise Malformed(f"no Footer record before the closing magic (opcode {opcode:#04x}, "
                        f"length {length})")
    return Footer(*_FOOTER_BODY.unpack_from(record, RECORD_HEAD.size))


@dataclass(frozen=True)
class ChunkHead:
    """The fields of a Chunk record before its records; ``head_size`` counts their bytes."""

    start: int
    end: int
    uncompressed_size: int
    crc: int
    compression: str
    records_length: int
    head_size: int

    def consistent_with(self, body_length: int) -> bool:
        """Whether the record's length and the records' length agree."""
        return self.head_size + self.records_length == body_length


def parse_chunk_head(body: bytes) -> ChunkHead:
    """The head of a Chunk record body (``body`` may be cut after the head)."""
    if len(body) < _CHUNK_FIXED.size:
        raise Malformed(f"Chunk record of {len(body)} bytes, shorter than its fixed fields")
    start, end, size, crc, name_length = _CHUNK_FIXED.unpack_from(body)
    if name_length > MAX_COMPRESSION_NAME:
        raise Malformed(f"Chunk record with a {name_length}-byte compression name "
                        f"(at most {MAX_COMPRESSION_NAME})")
    head_size = _CHUNK_FIXED.size + name_length + 8
    if len(body) < head_size:
        raise Malformed(f"Chunk record of {len(body)} bytes, shorter than its head")
    try:
        name = bytes(body[_CHUNK_FIXED.size:head_size - 8]).decode("utf-8")
    except UnicodeDecodeError:
        raise Malformed("Chunk record whose compression name is not UTF-8") from None
    (records_length,) = _U64.unpack_from(body, head_size - 8)
    if start > end:
        raise Malformed(f"Chunk record whose start time {start} is after its end time {end}")
    return ChunkHead(start, end, size, crc, name, records_length, head_size)


_Records = TypeVar("_Records", bytes, memoryview)
"""A chunk's records as read: bytes, or a memoryview of them (then an uncompressed chunk's come back uncopied)."""


def chunk_data(head: ChunkHead, records: _Records, *, exact_size: bool = True) -> _Records | bytes:
    """The uncompressed records of a chunk, size- and (if stored) CRC-checked.

    ``exact_size=False``: an uncompressed chunk's records need not match its stated
    uncompressed size (redundant there; the CRC still vouches for them) - for recovery of a
    chunk whose head was only partly rewritten."""
    if head.uncompressed_size > MAX_CHUNK_BYTES:
        raise Malformed(f"chunk claims {head.uncompressed_size} uncompressed bytes, more than "
                        f"the {MAX_CHUNK_BYTES} allowed")
    data = _decompress(head.compression, records, head.uncompressed_size)
    if len(data) != head.uncompressed_size and (exact_size or head.compression):
        raise Malformed(f"chunk holds {len(data)} bytes of records, its head says "
                        f"{head.uncompressed_size}")
    if head.crc and crc32(data) != head.crc:
        raise Malformed(f"chunk fails its CRC (stored {head.crc:#010x}, computed "
                        f"{crc32(data):#010x})")
    return data


def _decompress(compression: str, records: _Records, size: int) -> _Records | bytes:
    """Decompress at most ``size`` + 1 bytes (so a lying size cannot exhaust memory)."""
    if compression == "":
        return records
    try:
        if compression == "zstd":
            import zstandard
            reader = zstandard.ZstdDecompressor().stream_reader(records)
            pieces = []
            wanted = size + 1
            while wanted > 0:
                piece = reader.read(min(wanted, _READ_PIECE))
                if not piece:
                    break
                pieces.append(piece)
                wanted -= len(piece)
            return b"".join(pieces)
        if compression == "lz4":
            import lz4.frame
            return bytes(lz4.frame.LZ4FrameDecompressor().decompress(records, max_length=size + 1))
    except Exception as exc:  # noqa: BLE001 - the codecs raise their own kinds on bad bytes
        raise Malformed(f"{compression} chunk does not decompress: "
                        f"{exc or type(exc).__name__}") from None
    raise Malformed(f"chunk compression {compression!r} is not one of '', 'zstd', 'lz4'")


ChunkRecord = Schema | Channel | Message


def split_records(data: bytes, *, salvage: bool = False
                  ) -> tuple[list[tuple[ChunkRecord, int]], int, str]:
    """The records of a chunk's uncompressed data: ([(record, end offset)], bytes parsed, problem).

    Strict (``salvage=False``): Malformed for anything that does not parse; records of
    other types are skipped, as the MCAP spec asks. ``salvage``: stop, without raising, at
    the first record that does not parse completely or is not a Schema, Channel or Message
    record; ``problem`` says why ("" if every byte parsed).
    """
    records: list[tuple[ChunkRecord, int]] = []
    pos, size = 0, len(data)
    while pos < size:
        try:
            record, end = _next_chunk_record(data, pos, salvage)
        except Malformed as exc:
            if not salvage:
                raise
            return records, pos, str(exc)
        if record is not None:
            records.append((record, end))
        pos = end
    return records, pos, ""


def _next_chunk_record(data: bytes, pos: int, salvage: bool) -> tuple[ChunkRecord | None, int]:
    """The record at ``pos`` of a chunk's data and where the next one starts."""
    if pos + RECORD_HEAD.size > len(data):
        raise Malformed(f"record at offset {pos} of the records is cut off")
    opcode, length = RECORD_HEAD.unpack_from(data, pos)
    start = pos + RECORD_HEAD.size
    end = start + length
    if end > len(data):
        raise Malformed(f"record at offset {pos} of the records ({length} bytes) runs past "
                        f"their end ({len(data) - start} bytes left)")
    if opcode == Opcode.MESSAGE:
        if length < MESSAGE_FIXED:
            raise Malformed(f"Message record at offset {pos} of the records is {length} bytes, "
                            f"shorter than its {MESSAGE_FIXED} bytes of fixed fields")
        channel_id, sequence, log_time, publish_time = struct.unpack_from("<HIQQ", data, start)
        return Message(channel_id=channel_id, sequence=sequence, log_time=log_time,
                       publish_time=publish_time,
                       data=bytes(data[start + MESSAGE_FIXED:end])), end
    if opcode == Opcode.SCHEMA:
        return parse_schema(data[start:end]), end
    if opcode == Opcode.CHANNEL:
        return parse_channel(data[start:end]), end
    if salvage:
        raise Malformed(f"record at offset {pos} of the records has opcode {opcode:#04x}, not a "
                        "Schema, Channel or Message record")
    return None, end

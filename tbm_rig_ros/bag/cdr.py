"""The one reader of CDR message bytes: little-endian XCDR1 (classic ROS 2 CDR) read by a layout
computed from the message's schema.

Wire layout: a 4-byte encapsulation header (``00 01 00 00`` = CDR_LE), then the fields in
declaration order, nested messages inlined, each primitive aligned to its own size counted from
the end of the header. A string is a uint32 length (the NUL included), the bytes and the NUL; a
sequence is a uint32 count, then (aligned to the element size, when it has elements) the
elements; a fixed array is its elements, aligned to their size.

`CdrLayout.of_type` flattens a type's fields (rosbags' parse of the schema text) to dotted names in
wire order and compiles them into steps: a run of primitives is one `struct.Struct` per alignment
of its start, a string, a sequence or a fixed array a step of its own, so a message costs a
handful of `unpack_from` calls. `read` gives one payload's values and where each field sits;
`alike` and `column` read many payloads laid out alike (rows of a uint8 array) a field at a time::

    layout = CdrLayout.of_type("tbm_rig_msgs/msg/AccelBlock", reader.schema(topic))
    reading = layout.read(raw.data)          # None: the bytes do not fit the layout
    samples = reading.value("samples_mps2")  # a read-only float32 view of the payload
"""

from __future__ import annotations

import struct
from typing import Any, NamedTuple, Sequence

import numpy as np

from .errors import BagError
from .schema import ros2_type_name
from .typestore import types_from_definition

PRIMITIVES = {"bool": "?", "byte": "B", "char": "B", "int8": "b", "uint8": "B", "int16": "h",
              "uint16": "H", "int32": "i", "uint32": "I", "int64": "q", "uint64": "Q",
              "float32": "f", "float64": "d"}
"""struct codes of the ROS 2 primitive types (sizes as rosbags' ``SIZEMAP``)."""
STRING = "string"
HEADER_BYTES = 4          # the encapsulation header
MAX_PADDING_BYTES = 3     # rmw pads a payload to a multiple of 4 bytes (every one in bags/sample/bag is)
_MAX_ALIGN = 8            # XCDR1 aligns to a primitive's size, float64/int64 the largest
_U32 = struct.Struct("<I")


class CdrReading(NamedTuple):
    """One payload read by a `CdrLayout`: per field in wire order, its value (a string decoded,
    a sequence or array a read-only numpy view), the absolute offset of its first value byte,
    and its count (1 for a primitive, bytes without the NUL for a string, elements otherwise)."""

    names: tuple[str, ...]
    values: list
    starts: list[int]
    counts: list[int]
    prefixes: list[int]   # absolute offsets of the uint32 length prefixes (strings, sequences)

    def value(self, name: str) -> Any:
        """The value of dotted field `name`."""
        return self.values[self.names.index(name)]


class _Misfit(Exception):
    """The bytes do not fit the layout (caught in `CdrLayout.read`)."""


def _packer(kinds: tuple[str, ...], residue: int) -> tuple[struct.Struct, tuple[int, ...], int]:
    """A Struct for primitives `kinds` starting `residue` bytes past an 8-byte boundary of the
    body, each field's offset from the start, and the bytes it spans."""
    fmt, pos, offsets = "<", residue, []
    for kind in kinds:
        size = struct.calcsize("<" + PRIMITIVES[kind])
        pad = -pos % size
        fmt += "x" * pad + PRIMITIVES[kind]
        offsets.append(pos + pad - residue)
        pos += pad + size
    return struct.Struct(fmt), tuple(offsets), pos - residue


def _aligned(pos: int, size: int) -> int:
    """Absolute offset `pos` moved up to a multiple of `size` counted from the end of the header."""
    return pos + (-(pos - HEADER_BYTES) % size)


class _Primitives:
    def __init__(self, kinds: tuple[str, ...]) -> None:
        self.by_residue = tuple(_packer(kinds, residue) for residue in range(_MAX_ALIGN))
        self.ones = [1] * len(kinds)

    def read(self, data, pos: int, out: CdrReading) -> int:
        packer, offsets, size = self.by_residue[(pos - HEADER_BYTES) % _MAX_ALIGN]
        out.values.extend(packer.unpack_from(data, pos))
        out.starts.extend(map(pos.__add__, offsets))
        out.counts.extend(self.ones)
        return pos + size


class _String:
    def read(self, data, pos: int, out: CdrReading) -> int:
        pos = _aligned(pos, 4)
        (length,) = _U32.unpack_from(data, pos)
        end = pos + 4 + length
        if length == 0 or end > len(data):
            raise _Misfit
        out.values.append(str(data[pos + 4:end - 1], "utf-8"))
        out.starts.append(pos + 4)
        out.counts.append(length - 1)
        out.prefixes.append(pos)
        return end


class _Elements:
    """A sequence (`count` None: read from its uint32 prefix) or a fixed array of primitives."""

    def __init__(self, kind: str, count: int | None) -> None:
        self.dtype, self.count = np.dtype("<" + PRIMITIVES[kind]), count

    def read(self, data, pos: int, out: CdrReading) -> int:
        count = self.count
        if count is None:
            pos = _aligned(pos, 4)
            out.prefixes.append(pos)
            (count,) = _U32.unpack_from(data, pos)
            pos += 4
        pos = _aligned(pos, self.dtype.itemsize) if count else pos
        end = pos + count * self.dtype.itemsize
        if end > len(data):
            raise _Misfit
        out.values.append(np.frombuffer(data, dtype=self.dtype, count=count, offset=pos))
        out.starts.append(pos)
        out.counts.append(count)
        return end


def _kind_parts(kind: str) -> tuple[str, int | None, bool]:
    """(element type, fixed count or None, whether an array or sequence) of a field kind:
    ``float64``, ``string``, ``float32[]`` (a sequence), ``float32[3]`` (a fixed array)."""
    if not kind.endswith("]"):
        return kind, None, False
    element, _, count = kind[:-1].partition("[")
    return element, int(count) if count else None, True


def _compile(kinds: Sequence[str]) -> list:
    steps: list = []
    run: list[str] = []
    for kind in kinds:
        element, count, many = _kind_parts(kind)
        if element not in PRIMITIVES and element != STRING or (many and element == STRING):
            raise BagError(f"CDR field kind {kind!r} is not a primitive, a string, or a sequence "
                           f"or array of primitives")
        if not many and element in PRIMITIVES:
            run.append(element)
            continue
        steps += [_Primitives(tuple(run))] if run else []
        run = []
        steps.append(_String() if element == STRING else _Elements(element, count))
    return steps + ([_Primitives(tuple(run))] if run else [])


class CdrLayout:
    """The wire layout of one message type: `fields` are (dotted name, kind) in wire order."""

    def __init__(self, fields: Sequence[tuple[str, str]]) -> None:
        self.fields = tuple((name, kind) for name, kind in fields)
        self.names = tuple(name for name, _ in self.fields)
        self._steps = [step.read for step in _compile([kind for _, kind in self.fields])]
        self._dtypes = [np.dtype(np.uint8) if kind == STRING else np.dtype("<" + PRIMITIVES[_kind_parts(kind)[0]])
                        for _, kind in self.fields]
        self._per_row = [_kind_parts(kind)[2] or kind == STRING for _, kind in self.fields]

    @classmethod
    def of_type(cls, type_name: str, definition: str, encoding: str = "ros2msg") -> CdrLayout:
        """The layout of `type_name` from its schema text (``ros2msg`` or ``ros2idl``, with every
        type it uses); BagError if the text does not parse or has a field this reader does not
        lay out."""
        return cls.of_types(types_from_definition(type_name, definition, encoding), type_name)

    @classmethod
    def of_types(cls, types: dict[str, Any], type_name: str) -> CdrLayout:
        """The layout of `type_name` from rosbags field definitions `types` (`types_from_definition`);
        BagError if it has a field this reader does not lay out."""
        return cls(_flatten(types, ros2_type_name(type_name)))

    def read(self, data: bytes | bytearray | memoryview) -> CdrReading | None:
        """Every field of one payload; None unless it is little-endian CDR of this layout (the
        body ending within MAX_PADDING_BYTES of the payload's end)."""
        if len(data) < HEADER_BYTES or data[1] != 1:
            return None
        out, pos = CdrReading(self.names, [], [], [], []), HEADER_BYTES
        try:
            for step in self._steps:
                pos = step(data, pos, out)
        except (struct.error, UnicodeDecodeError, _Misfit):
            return None
        return out if 0 <= len(data) - pos <= MAX_PADDING_BYTES else None

    @staticmethod
    def alike(rows: np.ndarray, reading: CdrReading) -> bool:
        """Whether every row of `rows` (uint8, a payload or its start a row) has the length
        prefixes of `reading` (a reading of the first row): then every field sits at the same
        offset in every payload of the first one's length."""
        return all((rows[:, at:at + 4] == rows[0, at:at + 4]).all() for at in reading.prefixes)

    def column(self, rows: np.ndarray, reading: CdrReading, name: str) -> np.ndarray:
        """Field `name` of rows laid out as `reading` (see `alike`): a primitive as a 1-D array,
        a string's bytes (without the NUL) or a sequence's elements as a row each."""
        i = self.names.index(name)
        at, dtype = reading.starts[i], self._dtypes[i]
        block = np.ascontiguousarray(rows[:, at:at + reading.counts[i] * dtype.itemsize]).view(dtype)
        return block if self._per_row[i] else block.ravel()


def _flatten(types: dict[str, Any], type_name: str, prefix: str = "") -> list[tuple[str, str]]:
    """(dotted name, kind) of every field of `type_name` in wire order, nested messages inlined."""
    out: list[tuple[str, str]] = []
    for name, (node, detail) in types[type_name][1]:
        if node.name == "NAME":
            out += _flatten(types, detail, f"{prefix}{name}.")
        elif node.name == "BASE":
            out.append((f"{prefix}{name}", detail[0]))
        elif node.name in ("SEQUENCE", "ARRAY") and detail[0][0].name == "BASE":
            count = "" if node.name == "SEQUENCE" else str(detail[1])
            out.append((f"{prefix}{name}", f"{detail[0][1][0]}[{count}]"))
        else:
            raise BagError(f"{type_name}.{name}: a sequence or array of messages is not laid out "
                           "by CdrLayout")
    return out

"""A fast reader of the few fields the analyser needs from flat CDR messages (PlcState,
BearingState, Temperature): primitives, strings and nested messages of those, no arrays.

The layout is compiled once per schema from its field definitions (rosbags' parse of the bag's
own schema text): runs of primitives between strings become one `struct.Struct` per alignment of
their start, so a message costs a handful of `unpack_from` calls instead of a deserialiser's
object graph (≈ 4 µs against ≈ 30 µs). The analyser checks the first message of each topic
against rosbags' decoding and falls back to it on any disagreement or odd payload.
"""

from __future__ import annotations

import functools
import struct
from typing import Any, Sequence

import numpy as np

_CODES = {"bool": "?", "byte": "B", "char": "B", "int8": "b", "uint8": "B", "int16": "h", "uint16": "H",
          "int32": "i", "uint32": "I", "int64": "q", "uint64": "Q", "float32": "f", "float64": "d"}
_CDR = 4
_MAX_PADDING = 3
_DTYPES = {kind: np.dtype("<" + code) for kind, code in _CODES.items()}


def _flatten(types: dict[str, Any], type_name: str, prefix: str = "") -> list[tuple[str, str]] | None:
    """(dotted name, primitive or "string") of every field in wire order; None if any is an array."""
    out: list[tuple[str, str]] = []
    for name, (kind, detail) in types[type_name][1]:
        if kind.name == "NAME":
            inner = _flatten(types, detail, f"{prefix}{name}.")
            if inner is None:
                return None
            out += inner
        elif kind.name == "BASE" and (detail[0] in _CODES or detail[0] == "string"):
            out.append((f"{prefix}{name}", detail[0]))
        else:
            return None
    return out


class FlatLayout:
    """Reads `wanted` (dotted field names) of one flat message type from little-endian CDR."""

    def __init__(self, fields: list[tuple[str, str]], wanted: Sequence[str]) -> None:
        self.wanted = tuple(wanted)
        names = [n for n, _ in fields]
        self._index = [names.index(w) for w in self.wanted]
        self._kinds = [kind for _, kind in fields]
        self._segments: list[tuple[str, ...] | str] = []   # runs of primitive types, or "string"
        run: list[str] = []
        for _, kind in fields:
            if kind == "string":
                self._segments += ([tuple(run)] if run else []) + ["string"]
                run = []
            else:
                run.append(kind)
        self._segments += [tuple(run)] if run else []

    @classmethod
    def of(cls, types: dict[str, Any], type_name: str, wanted: Sequence[str]) -> FlatLayout | None:
        """The layout of `type_name` (in rosbags field definitions `types`), None if not flat or
        a wanted field is missing."""
        fields = _flatten(types, type_name)
        if fields is None or not set(wanted) <= {n for n, _ in fields}:
            return None
        return cls(fields, wanted)

    def read(self, data: bytes) -> tuple | None:
        """The wanted values of one payload; None if it is not little-endian CDR of this layout."""
        if len(data) < _CDR or data[1] != 1:
            return None
        values: list = []
        pos = 0
        try:
            for segment in self._segments:
                if segment == "string":
                    pos += -pos % 4
                    (length,) = struct.unpack_from("<I", data, _CDR + pos)
                    end = _CDR + pos + 4 + length
                    if length == 0 or end > len(data):
                        return None
                    values.append(bytes(data[end - length:end - 1]).decode("utf-8"))
                    pos += 4 + length
                else:
                    packer, size = _packer(segment, pos % 8)
                    values += packer.unpack_from(data, _CDR + pos)
                    pos += size
        except (struct.error, UnicodeDecodeError):
            return None
        if not 0 <= len(data) - _CDR - pos <= _MAX_PADDING:
            return None
        return tuple(values[i] for i in self._index)

    def positions(self, data: bytes) -> list[int] | None:
        """The absolute byte offset of every field (a string's: its length prefix) in this
        payload, in wire order; None if the payload does not fit the layout."""
        if len(data) < _CDR or data[1] != 1:
            return None
        out, pos = [], 0
        for kind in self._kinds:
            size = 4 if kind == "string" else _DTYPES[kind].itemsize
            pos += -pos % size
            out.append(_CDR + pos)
            if kind == "string":
                if _CDR + pos + 4 > len(data):
                    return None
                pos += int.from_bytes(data[_CDR + pos:_CDR + pos + 4], "little")
            pos += size
        return out if 0 <= len(data) - _CDR - pos <= _MAX_PADDING else None

    def columns(self, rows: np.ndarray) -> dict[str, Any] | None:
        """The wanted fields of many payloads of one length at once (`rows`: uint8, one payload a
        row): a numeric field as an array, a string field as its distinct values in order of
        first appearance. None unless every row's strings have the first row's lengths (then
        every field sits at the same offset in every row) and the first row fits the layout."""
        where = self.positions(rows[0].tobytes())
        if where is None:
            return None
        strings = [at for at, kind in zip(where, self._kinds) if kind == "string"]
        if any((rows[:, at:at + 4] != rows[0, at:at + 4]).any() for at in strings):
            return None
        return {name: self._column(rows, where[i], self._kinds[i]) for name, i in zip(self.wanted, self._index)}

    @staticmethod
    def _column(rows: np.ndarray, at: int, kind: str) -> Any:
        if kind != "string":
            dtype = _DTYPES[kind]
            return np.ascontiguousarray(rows[:, at:at + dtype.itemsize]).view(dtype).ravel()
        length = int.from_bytes(rows[0, at:at + 4].tobytes(), "little")
        texts = rows[:, at + 4:at + 3 + length]   # without the terminating NUL
        return [bytes(t).decode("utf-8") for t in dict.fromkeys(map(bytes, texts))]

    def from_message(self, msg: object) -> tuple:
        """The wanted values of a decoded message (rosbags object)."""
        return tuple(functools.reduce(getattr, name.split("."), msg) for name in self.wanted)


@functools.lru_cache(maxsize=256)
def _packer(kinds: tuple[str, ...], residue: int) -> tuple[struct.Struct, int]:
    """A Struct for primitives `kinds` starting `residue` bytes past an 8-byte boundary, and the
    bytes it spans (CDR aligns each primitive to its size)."""
    fmt, pos = "<", residue
    for kind in kinds:
        size = struct.calcsize("<" + _CODES[kind])
        pad = -pos % size
        fmt += "x" * pad + _CODES[kind]
        pos += pad + size
    return struct.Struct(fmt), pos - residue

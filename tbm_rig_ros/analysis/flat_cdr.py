"""The few fields the analyser needs of a state message (PlcState, BearingState, Temperature), read
from its CDR bytes by the bag's layout reader (`tbm_rig_ros.bag.cdr.CdrLayout`, computed from the
bag's own schema) instead of a deserialiser's object graph: on the sample bag's PlcState ≈ 4 µs a
message against ≈ 9 µs for rosbags' decoding and attribute reads (measured).

The analyser checks the first message of each topic against rosbags' decoding and falls back to
it on any disagreement or odd payload.
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from tbm_rig_ros.bag import BagError
from tbm_rig_ros.bag.cdr import STRING, CdrLayout, CdrReading


class FlatLayout:
    """Reads `wanted` (dotted field names) of one message type from little-endian CDR; `fields`
    are the type's (dotted name, kind) in wire order (`CdrLayout`)."""

    def __init__(self, fields: Sequence[tuple[str, str]], wanted: Sequence[str]) -> None:
        self.wanted = tuple(wanted)
        self.cdr = CdrLayout(fields)
        self._index = [self.cdr.names.index(w) for w in self.wanted]
        self._strings = {name for name, kind in self.cdr.fields if kind == STRING}

    @classmethod
    def of(cls, types: dict[str, Any], type_name: str, wanted: Sequence[str]) -> FlatLayout | None:
        """The layout of `type_name` (in rosbags field definitions `types`), None if the layout
        reader cannot lay the type out or a wanted field is missing."""
        try:
            fields = CdrLayout.of_types(types, type_name).fields
        except BagError:
            return None
        return cls(fields, wanted) if set(wanted) <= {name for name, _ in fields} else None

    def read(self, data: bytes) -> tuple | None:
        """The wanted values of one payload; None if it is not little-endian CDR of this layout."""
        reading = self.cdr.read(data)
        return None if reading is None else tuple(reading.values[i] for i in self._index)

    def columns(self, rows: np.ndarray) -> dict[str, Any] | None:
        """The wanted fields of many payloads of one length at once (`rows`: uint8, one payload a
        row): a numeric field as an array, a string field as its distinct values in order of
        first appearance. None unless every row's strings have the first row's lengths (then
        every field sits at the same offset in every row) and the first row fits the layout."""
        reading = self.cdr.read(rows[0].tobytes())
        if reading is None or not self.cdr.alike(rows, reading):
            return None
        return {name: self._column(rows, reading, name) for name in self.wanted}

    def _column(self, rows: np.ndarray, reading: CdrReading, name: str) -> Any:
        column = self.cdr.column(rows, reading, name)
        if name not in self._strings:
            return column
        return [bytes(text).decode("utf-8") for text in dict.fromkeys(map(bytes, column))]

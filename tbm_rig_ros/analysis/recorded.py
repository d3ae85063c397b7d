"""A recorded rig bag as numpy series: PLC and bearing states, sensor blocks, temperatures.

Times stay integer nanoseconds (`*_ns`); `t_s` is derived once, relative to the first stamp of
the run. Topics are found by type, so a bag of a HIL run with a real sensor on a remapped topic
reads the same way.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from tbm_rig_ros import contract
from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.fault_records import RecordedFault, fault_events, paired
from tbm_rig_ros.analysis.accel_store import ACCEL_BLOCK, matches, parse_accel, parse_accel_rows, same_layout
from tbm_rig_ros.analysis.sample_store import SampleWriter, StoredSamples
from tbm_rig_ros.bag import BagError, BagReader, MessageBatch
from tbm_rig_ros.bag.reader import RawMessage
from tbm_rig_ros.analysis.flat_cdr import FlatLayout
from tbm_rig_ros.bag.typestore import MessageDecoder, types_from_definition

PLC = contract.TOPICS[contract.PLC_STATE].type_name
BEARING = contract.TOPICS[contract.BEARING_STATE].type_name
ACCEL = ACCEL_BLOCK
TEMPERATURE = contract.TOPICS[contract.TEMPERATURE].type_name
PLC_FIELDS = ("thrust_n", "speed_rpm", "interference_um", "thrust_setpoint_n", "mode",
              "speed_setpoint_rpm", "program_step")
DECODED = (PLC, BEARING, ACCEL, TEMPERATURE)
"""Types the analyser reads; other topics (/clock, the simulator's true vibration) are counted from
their MCAP records without being deserialised (the bulk of a long bag's bytes)."""
GRID_GAP_FACTOR = 1.5
"""An interval longer than this many times a topic's median interval is a time-grid gap."""
BEARING_FIELDS = ("radial_load_n", "speed_rpm", "interference_um", "body_temperature_c",
                  "roller_temperature_c", "radial_stiffness_n_per_m", "clearance_um")


class UnreadableBagError(AnalysisError, BagError):
    """A bag the analyser cannot read (damaged, or payloads not matching their schemas): both the
    analysis package's AnalysisError and the bag layer's BagError, whose message it carries."""


@dataclass(frozen=True)
class TopicStats:
    topic: str
    type_name: str
    count: int
    sequence_gaps: int       # messages missing by the publisher's sequence numbers
    first_sequence: int | None
    last_sequence: int | None
    grid_period_ns: int | None = None   # median interval between stamps (header, else log time)
    grid_gaps: int = 0                  # intervals longer than GRID_GAP_FACTOR × the median
    grid_missing: int = 0               # messages those intervals leave out, on the median grid


@dataclass(frozen=True)
class AccelSeries:
    topic: str
    sensor_id: str
    mount: str                 # header.frame_id: seat_x (cutter seat) or disc_y (cutter disc)
    sample_rate_hz: float
    block_stamps_ns: np.ndarray
    block_sequences: np.ndarray
    block_sizes: np.ndarray
    samples_mps2: np.ndarray | StoredSamples   # blocks concatenated in order (gaps not filled);
    # from a bag: left in the bag or spilled to a temporary file, read by slice ([a:b]: float64)

    def _runs_between(self, start_ns: int, end_ns: int) -> list[tuple[int, int]]:
        """(first sample, end sample) of each contiguous run of blocks starting in [start, end)."""
        offsets = np.concatenate([[0], np.cumsum(self.block_sizes)])
        keep = np.flatnonzero((self.block_stamps_ns >= start_ns) & (self.block_stamps_ns < end_ns))
        if keep.size == 0:
            return []
        breaks = np.flatnonzero(np.diff(keep) != 1)
        firsts, lasts = np.concatenate([[0], breaks + 1]), np.concatenate([breaks, [keep.size - 1]])
        return [(int(offsets[keep[a]]), int(offsets[keep[b] + 1])) for a, b in zip(firsts, lasts)]

    def count_between(self, start_ns: int, end_ns: int) -> int:
        """How many samples `samples_between` would return (without reading them)."""
        return sum(b - a for a, b in self._runs_between(start_ns, end_ns))

    def samples_between(self, start_ns: int, end_ns: int) -> np.ndarray:
        """Samples of the blocks whose first sample lies in [start_ns, end_ns)."""
        runs = self._runs_between(start_ns, end_ns)
        return np.concatenate([np.asarray(self.samples_mps2[a:b], dtype=float) for a, b in runs]
                              or [np.empty(0)])

    def chunks_between(self, start_ns: int, end_ns: int, chunk_samples: int) -> Iterator[np.ndarray]:
        """`samples_between` as consecutive float64 chunks of at most `chunk_samples`."""
        for a, b in self._runs_between(start_ns, end_ns):
            for first in range(a, b, chunk_samples):
                yield np.asarray(self.samples_mps2[first:min(b, first + chunk_samples)], dtype=float)


@dataclass(frozen=True)
class Series:
    stamps_ns: np.ndarray
    values: dict[str, np.ndarray]


@dataclass(frozen=True)
class RecordedRun:
    path: Path
    stats: dict[str, TopicStats]
    plc: Series | None
    bearing: Series | None
    accel: dict[str, AccelSeries] = field(default_factory=dict)
    temperature: dict[str, Series] = field(default_factory=dict)
    custom_data: dict[str, str] = field(default_factory=dict)
    program_names: tuple[str, ...] = ()   # distinct non-empty PlcState.program_name, in order
    stopped: Stop | None = None           # the bag could not be read to its end: where and why
    faults: tuple[RecordedFault, ...] = ()   # rehearsed faults, from their start and end events (`contract.FAULTS`)


@dataclass(frozen=True)
class Stop:
    """Where the reading of a damaged or unfinished bag stopped, and why."""

    reason: str
    last_stamp_ns: int | None      # the last rig-time stamp read (header, any topic)
    byte_offset: int | None        # in the file, where the damage is (from the reader's note)
    rig_time_s: float | None       # last_stamp_ns from the run's first stamp

    def describe(self) -> str:
        at = f"at rig time {self.rig_time_s:.3f} s" if self.rig_time_s is not None else "before any stamp"
        where = f", byte {self.byte_offset}" if self.byte_offset is not None else ""
        return f"read up to the damage ({at}{where}): {self.reason}"


def load_run(path: Path, rig: str | None = None) -> RecordedRun:
    """Read a bag directory in one pass; `AnalysisError` if it holds no rig data,
    `UnreadableBagError` (an AnalysisError and a BagError) if it cannot be read at all or a
    payload does not match its schema. A bag damaged part-way, or still being written (no
    footer), is read up to the damage: `RecordedRun.stopped` says where and why.
    `rig`: the namespace of the rig to read (`rig_namespaces`) in a bag of several; with one rig
    it may be left out. Accelerometer samples stay in the bag (or go to a temporary file), not to memory
    (`AccelSeries.samples_mps2`), so memory does not grow with the bag's length."""
    path = Path(path)
    try:
        reader, opened_with = _open(path)
    except BagError as exc:
        raise UnreadableBagError(f"cannot read bag {path}: {exc}") from exc
    with reader:
        try:
            return _load(reader, path, rig, opened_with)
        except BagError as exc:
            raise UnreadableBagError(f"cannot read bag {path}: {exc}") from exc


def _open(path: Path) -> tuple[BagReader, str]:
    """The bag opened strictly, or, if that fails (no footer: still being written or killed; a
    damaged summary), in recovery mode: (reader, "" or why the strict open failed)."""
    try:
        return BagReader(path), ""
    except BagError as strict:
        try:
            return BagReader(path, recover=True), str(strict)
        except BagError:
            raise strict from None


def rig_namespaces(topics) -> tuple[str, ...]:
    """The namespaces of the rigs whose topics `topics` (names) hold, sorted ("" is the root)."""
    return tuple(sorted({ns for ns in map(contract.rig_namespace, topics) if ns is not None}))


def bag_rig_namespaces(path: Path) -> tuple[str, ...]:
    """`rig_namespaces` of a bag directory's topics."""
    try:
        with BagReader(Path(path)) as reader:
            return rig_namespaces(reader.topics)
    except BagError as exc:
        raise UnreadableBagError(f"cannot read bag {path}: {exc}") from exc


def _rig_topics(topics, rig: str | None, path: Path) -> set[str]:
    """The topics of the chosen rig plus those of no rig (/clock, /diagnostics)."""
    rigs = rig_namespaces(topics)
    if rig is None and len(rigs) > 1:
        raise AnalysisError(f"bag {path} holds {len(rigs)} rigs ({', '.join(rigs)}): choose one (--rig)")
    if rig is not None and rig not in rigs:
        raise AnalysisError(f"bag {path} holds no rig {rig!r}: allowed {', '.join(map(repr, rigs)) or 'none'}")
    chosen = rigs[0] if rig is None and rigs else rig
    return {t for t in topics if contract.rig_namespace(t) in (None, chosen)}


def _load(reader: BagReader, path: Path, rig: str | None, opened_with: str) -> RecordedRun:
    decoder = MessageDecoder.for_bag(reader)
    wanted = _rig_topics(reader.topics, rig, path)
    topics = {name: _TopicReader(name, info.type, decoder, _flat_layout(reader, name, info.type),
                                 info.type == ACCEL and same_layout(_types(reader, name, ACCEL)))
              for name, info in reader.topics.items() if name in wanted}
    failure = _read_all(reader.batches(sorted(wanted)), topics)
    types = {t: r.type_name for t, r in topics.items()}
    stats = {t: r.stats() for t, r in topics.items()}
    by_type = lambda wanted: [t for t in types if types[t] == wanted and topics[t].count]  # noqa: E731
    plc = topics[by_type(PLC)[0]].series() if by_type(PLC) else None
    bearing = topics[by_type(BEARING)[0]].series() if by_type(BEARING) else None
    accel = {t: topics[t].accel_series() for t in by_type(ACCEL)}
    temperature = {t: topics[t].series() for t in by_type(TEMPERATURE)}
    if plc is None and not accel and not temperature:
        raise AnalysisError(f"bag {path} holds no rig topics (PlcState, AccelBlock, Temperature); "
                            f"it has {sorted(types)}")
    names = tuple(topics[by_type(PLC)[0]].programs) if by_type(PLC) else ()
    stop = _stop(topics.values(), opened_with, failure, reader.recovery_notes)
    faults = _recorded_faults(reader, decoder, [t for t in wanted if t.endswith(contract.FAULTS)])
    return RecordedRun(path, stats, plc, bearing, accel, temperature, dict(reader.metadata.custom_data), names, stop,
                       faults)


def _recorded_faults(reader: BagReader, decoder: MessageDecoder, topics: list[str]) -> tuple[RecordedFault, ...]:
    """The fault events of `topics` (a few messages: decoded one by one), paired start with end."""
    if not topics:
        return ()
    messages = []
    try:
        for _raw, msg in decoder.decoded(reader.messages(sorted(topics))):
            values = {kv.key: kv.value for status in msg.status for kv in status.values}
            messages.append((_stamp_ns(msg), values))
    except BagError:
        pass      # a damaged bag: the events up to the damage (`RecordedRun.stopped` says where)
    return paired(fault_events(messages))


def _read_all(batches: Iterator[MessageBatch], topics: dict[str, _TopicReader]) -> str:
    """Feed every batch to its topic's reader; "" or the reader's error where the bag is damaged
    (a payload that does not match its schema raises: that is not damage but a wrong schema)."""
    failure = ""
    while True:
        try:
            batch = next(batches)
        except StopIteration:
            break
        except BagError as exc:
            failure = str(exc)
            break
        topics[batch.topic].add(batch)
    for topic in topics.values():
        topic.flush()
    return failure


_BYTE = re.compile(r"stopped at byte (\d+)|at byte (\d+)")


def _stop(topics, opened_with: str, failure: str, notes: tuple[str, ...]) -> Stop | None:
    """Where reading stopped short of the bag's end, None if it did not."""
    reasons = [r for r in (opened_with, failure, *notes) if r]
    if not reasons:
        return None
    offsets = [int(a or b) for text in (failure, *notes) for a, b in _BYTE.findall(text)]
    stamps = [s for t in topics for s in (t.first_stamp, t.last_stamp) if s is not None]
    last = max(stamps) if stamps else None
    rig_s = (last - min(stamps)) / 1e9 if stamps else None
    return Stop("; ".join(reasons), last, offsets[0] if offsets else None, rig_s)


SEQUENCED = (PLC, BEARING)


def wanted_fields(type_name: str) -> tuple[str, ...]:
    """The dotted fields the analyser reads of a decoded type, in the order `_decoded` takes them."""
    fields = {PLC: PLC_FIELDS + ("program_name",), BEARING: BEARING_FIELDS, TEMPERATURE: ("temperature",)}[type_name]
    return ("header.stamp.sec", "header.stamp.nanosec") + (("sequence",) if type_name in SEQUENCED else ()) + fields


def _wanted_of(msg, type_name: str) -> tuple:
    return tuple(functools.reduce(getattr, name.split("."), msg) for name in wanted_fields(type_name))


def _flat_layout(reader: BagReader, topic: str, type_name: str) -> FlatLayout | None:
    if type_name not in (PLC, BEARING, TEMPERATURE):
        return None
    return FlatLayout.of(_types(reader, topic, type_name), type_name, wanted_fields(type_name))


def _types(reader: BagReader, topic: str, type_name: str) -> dict:
    """rosbags field definitions of the topic's schema in the bag."""
    return types_from_definition(type_name, reader.schema(topic), reader.schema_encoding(topic))


BATCH = 2048
"""Messages of a topic read at once (`_TopicReader.flush`): numpy reads their fields for all of
them in one go, at about a microsecond a message, where one message at a time costs 5–20 µs of
Python; 2048 AccelBlocks of 1000 samples are 8 MB."""


PENDING_BATCHES = 16
"""Batches a topic's pending payloads span at most: each payload is a view of its chunk, so this
bounds the chunks kept in memory (a 1 Hz topic would otherwise keep one chunk per message)."""


class _TopicReader:
    """Collects one topic's messages as compact arrays while the bag is read (one pass).

    Payloads wait in `_pending` and are read `BATCH` at a time: each run of equal-length payloads
    whose strings have equal lengths is read column-wise by numpy (`FlatLayout.columns`,
    `parse_accel_rows`); any other payload one at a time. The first payload of every topic is
    also decoded by rosbags: if the fast reading disagrees, rosbags reads the whole topic, as it
    does an AccelBlock topic whose schema does not fit `parse_accel`'s layout (`accel_fits`)."""

    def __init__(self, topic: str, type_name: str, decoder: MessageDecoder, flat: FlatLayout | None = None,
                 accel_fits: bool = False) -> None:
        self.topic, self.type_name, self._decoder, self._flat = topic, type_name, decoder, flat
        self.count = 0
        self._mcap_sequences: list[np.ndarray] = []
        self._stamps: list[np.ndarray] = []      # header stamps (ns), per flushed run
        self._sequences: list[np.ndarray] = []   # the message's own `sequence` field, where it has one
        self._numbers: list[np.ndarray] = []     # decoded topics: (rows, len(_fields)) per run
        self.programs: dict[str, None] = {}
        self._fields = {PLC: PLC_FIELDS, BEARING: BEARING_FIELDS, TEMPERATURE: ("temperature",)}.get(type_name, ())
        self._accel: _AccelReader | None = _AccelReader(topic) if type_name == ACCEL else None
        self._pending: list = []                 # payloads (bytes or memoryview)
        self._pending_at: list[np.ndarray] = []  # per batch: its payloads' offsets in `_pending_file`, -1: none
        self._pending_file: Path | None = None
        self._pending_batches = 0                # batches (chunks) the pending payloads keep in memory
        self._pending_rows: list[tuple] = []     # values read one message at a time, not yet stored
        self._fast = (self._accel is not None and accel_fits) or flat is not None
        self.read = self._accel is not None or bool(self._fields)  # else its payloads are only counted

    def add(self, batch: MessageBatch) -> None:
        if not len(batch):
            return
        first = self.count == 0
        self.count += len(batch)
        self._mcap_sequences.append(batch.sequences)
        if not self.read:
            return
        if first:
            self._fast = self._agrees(bytes(batch.payloads[0]))
        if self._pending and batch.file != self._pending_file:
            self.flush()
        self._pending.extend(batch.payloads)
        at = batch.payload_offsets
        self._pending_at.append(at if at is not None and batch.file is not None else np.full(len(batch), -1))
        self._pending_file = batch.file
        self._pending_batches += 1
        if len(self._pending) >= BATCH or self._pending_batches >= PENDING_BATCHES:
            self.flush()

    def _agrees(self, data: bytes) -> bool:
        """Whether the topic is read fast and the fast reading of its first payload equals
        rosbags' decoding (a payload that matches no schema raises BagError here, fast or not)."""
        raw = RawMessage(self.topic, 0, 0, 0, data)
        msg = self._decoder.decode(raw, 1)
        if not self._fast:
            return False
        if self._accel is not None:
            head = parse_accel(raw.data)
            return head is not None and matches(head, msg)
        return self._flat.read(raw.data) == _wanted_of(msg, self.type_name)

    def flush(self) -> None:
        """Read the pending payloads, run by run of equal length."""
        pending, self._pending = self._pending, []
        at = np.concatenate(self._pending_at).astype(np.int64) if self._pending_at else np.empty(0, np.int64)
        self._pending_at = []
        self._pending_batches = 0
        if not pending:
            return
        lengths = np.fromiter(map(len, pending), dtype=np.int64, count=len(pending))
        ends = [*(np.flatnonzero(np.diff(lengths)) + 1).tolist(), len(pending)]
        for start, end in zip([0, *ends[:-1]], ends):
            self._read_run(pending[start:end], at[start:end])
        self._store_rows()

    def _read_run(self, run: list, at: np.ndarray) -> None:
        """One run of equal-length payloads; `at`: their offsets in `_pending_file` (-1: none)."""
        in_file = self._pending_file if at.size and at.min() >= 0 else None
        if self._fast and self._accel is not None and self._accel.add_rows(run, self, in_file, at):
            return
        rows = np.frombuffer(b"".join(run), dtype=np.uint8).reshape(len(run), -1) \
            if self._fast and self._flat is not None else None
        columns = self._flat.columns(rows) if rows is not None else None
        if columns is not None:
            self._store_rows()
            self._store_columns(columns)
            return
        for data in run:
            self._one(data)

    def _one(self, data: bytes) -> None:
        """One payload the column reading could not take: the fast reader's, else rosbags'."""
        raw, number = RawMessage(self.topic, 0, 0, 0, bytes(data)), self.count
        if self._accel is not None:
            stamp, sequence = self._accel.add(raw, self._decoder, number, self._fast)
            self._pending_rows.append((stamp, sequence))
            return
        values = self._flat.read(data) if self._flat is not None and self._fast else None
        self._pending_rows.append(values if values is not None
                                  else _wanted_of(self._decoder.decode(raw, number), self.type_name))

    def _store_columns(self, columns: dict) -> None:
        self._stamps.append(columns["header.stamp.sec"].astype(np.int64) * 1_000_000_000
                            + columns["header.stamp.nanosec"])
        if self.type_name in SEQUENCED:
            self._sequences.append(columns["sequence"].astype(np.int64))
        self._numbers.append(np.column_stack([columns[f].astype(float) for f in self._fields]))
        for program in columns.get("program_name", ()):
            if program:
                self.programs.setdefault(program, None)

    def _store_rows(self) -> None:
        """The values read one message at a time, as one run of columns."""
        rows, self._pending_rows = self._pending_rows, []
        if not rows:
            return
        if self._accel is not None:
            self._stamps.append(np.array([r[0] for r in rows], dtype=np.int64))
            self._sequences.append(np.array([r[1] for r in rows], dtype=np.int64))
            return
        names = wanted_fields(self.type_name)
        self._store_columns({name: (np.array([r[i] for r in rows]) if name != "program_name"
                                    else list(dict.fromkeys(r[i] for r in rows)))
                             for i, name in enumerate(names)})

    def add_accel_columns(self, stamps: np.ndarray, sequences: np.ndarray) -> None:
        self._store_rows()
        self._stamps.append(stamps)
        self._sequences.append(sequences)

    @property
    def stamps(self) -> np.ndarray:
        return np.concatenate(self._stamps) if self._stamps else np.empty(0, dtype=np.int64)

    @property
    def sequences(self) -> np.ndarray:
        return np.concatenate(self._sequences) if self._sequences else np.empty(0, dtype=np.int64)

    @property
    def first_stamp(self) -> int | None:
        return int(min(s.min() for s in self._stamps if s.size)) if any(s.size for s in self._stamps) else None

    @property
    def last_stamp(self) -> int | None:
        return int(max(s.max() for s in self._stamps if s.size)) if any(s.size for s in self._stamps) else None

    def series(self) -> Series:
        table = np.concatenate(self._numbers) if self._numbers else np.empty((0, len(self._fields)))
        return Series(self.stamps, {f: table[:, i].copy() for i, f in enumerate(self._fields)})

    def accel_series(self) -> AccelSeries:
        assert self._accel is not None  # noqa: S101 - called for AccelBlock topics only
        return self._accel.series(self.stamps, self.sequences)

    def stats(self) -> TopicStats:
        """Gaps by the message's own `sequence` field where it has one, else by the publication
        sequence numbers the recorder stored in the MCAP records (0 = unknown). Time-grid gaps need
        rig-time header stamps: only decoded topics get them (log times are the recorder's wall clock)."""
        own = self.sequences
        stored = np.concatenate(self._mcap_sequences) if self._mcap_sequences else np.empty(0, dtype=np.int64)
        seq = own if own.size else stored[stored > 0]
        gaps = int(np.sum(np.maximum(np.diff(seq) - 1, 0))) if seq.size > 1 else 0
        period, grid_gaps, missing = grid_gaps_of(np.sort(self.stamps))
        return TopicStats(self.topic, self.type_name, self.count, gaps, int(seq[0]) if seq.size else None,
                          int(seq[-1]) if seq.size else None, period, grid_gaps, missing)


class _AccelReader:
    """An AccelBlock topic: block heads in memory, samples left in the bag or spilled (`sample_store`)."""

    def __init__(self, topic: str) -> None:
        self.topic = topic
        self.sizes: list[np.ndarray] = []
        self.first = None   # (sensor_id, frame_id) of the first block
        self.rates: set[float] = set()
        self.samples = SampleWriter()

    def add_rows(self, run: list, topic: _TopicReader, file: Path | None, at: np.ndarray) -> bool:
        """Many blocks of one length at once (their samples left where they are in `file` at
        payload offsets `at`, if a file is given); False if they need reading one at a time."""
        parsed = parse_accel_rows(run)
        if parsed is None:
            return False
        if self.first is None:
            head = parse_accel(run[0])
            self.first = (head.sensor_id, head.frame_id)
        self.rates.update(np.unique(parsed.sample_rates_hz).tolist())
        self.sizes.append(np.full(len(parsed.stamps_ns), parsed.count, dtype=np.int64))
        self.samples.append_rows(parsed, file, at)
        topic.add_accel_columns(parsed.stamps_ns, parsed.sequences)
        return True

    def add(self, raw, decoder: MessageDecoder, number: int, fast: bool = True) -> tuple[int, int]:
        head = parse_accel(raw.data) if fast else None
        if head is None:
            return self._add_decoded(decoder.decode(raw, number))
        self.first = self.first or (head.sensor_id, head.frame_id)
        self.rates.add(head.sample_rate_hz)
        self.sizes.append(np.array([head.count], dtype=np.int64))
        self.samples.append_payload(raw.data, head)
        return head.stamp_ns, head.sequence

    def _add_decoded(self, msg) -> tuple[int, int]:
        self.first = self.first or (msg.sensor_id, msg.header.frame_id)
        self.rates.add(float(msg.sample_rate_hz))
        self.sizes.append(np.array([len(msg.samples_mps2)], dtype=np.int64))
        self.samples.append(np.asarray(msg.samples_mps2, dtype=np.float32))
        return _stamp_ns(msg), int(msg.sequence)

    def series(self, stamps: np.ndarray, sequences: np.ndarray) -> AccelSeries:
        if len(self.rates) != 1:
            raise AnalysisError(f"{self.topic}: sample rate changes within the run: {sorted(self.rates)}")
        sensor_id, frame_id = self.first
        sizes = np.concatenate(self.sizes) if self.sizes else np.empty(0, dtype=np.int64)
        return AccelSeries(self.topic, sensor_id, frame_id, next(iter(self.rates)), stamps, sequences,
                           sizes, self.samples.finish())


def _stamp_ns(msg) -> int:
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


def grid_gaps_of(stamps_ns: np.ndarray) -> tuple[int | None, int, int]:
    """(median interval (ns), number of intervals > GRID_GAP_FACTOR × median, messages missing
    on the median grid) of sorted stamps; (None, 0, 0) for fewer than three stamps."""
    if stamps_ns.size < 3:
        return None, 0, 0
    dt = np.diff(stamps_ns)
    period = int(np.median(dt))
    if period <= 0:
        return None, 0, 0
    long = dt[dt > GRID_GAP_FACTOR * period]
    return period, int(long.size), int(np.sum(np.round(long / period) - 1))

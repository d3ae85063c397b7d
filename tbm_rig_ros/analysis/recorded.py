"""A recorded rig bag as numpy series: PLC and bearing states, sensor blocks, temperatures.

Times stay integer nanoseconds (`*_ns`); `t_s` is derived once, relative to the first stamp of
the run. Topics are found by type, so a bag of a HIL run with a real sensor on a remapped topic
reads the same way.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from tbm_rig_ros import contract
from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.bag import BagError, BagReader
from tbm_rig_ros.bag.typestore import MessageDecoder, numbered

PLC = "tbm_rig_msgs/msg/PlcState"
BEARING = "tbm_rig_msgs/msg/BearingState"
ACCEL = "tbm_rig_msgs/msg/AccelBlock"
TEMPERATURE = "sensor_msgs/msg/Temperature"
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
    samples_mps2: np.ndarray   # blocks concatenated in order (gaps not filled)

    def samples_between(self, start_ns: int, end_ns: int) -> np.ndarray:
        """Samples of the blocks whose first sample lies in [start_ns, end_ns)."""
        offsets = np.concatenate([[0], np.cumsum(self.block_sizes)])
        keep = np.flatnonzero((self.block_stamps_ns >= start_ns) & (self.block_stamps_ns < end_ns))
        return np.concatenate([self.samples_mps2[offsets[i]:offsets[i + 1]] for i in keep]
                              or [np.empty(0)])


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


def load_run(path: Path, rig: str | None = None) -> RecordedRun:
    """Read a bag directory; `AnalysisError` if it holds no rig data, `UnreadableBagError` (an
    AnalysisError and a BagError) if it cannot be read or a payload does not match its schema.
    `rig`: the namespace of the rig to read (`rig_namespaces`) in a bag of several; with one rig
    it may be left out."""
    try:
        with BagReader(Path(path)) as reader:
            return _load(reader, Path(path), rig)
    except BagError as exc:
        raise UnreadableBagError(f"cannot read bag {path}: {exc}") from exc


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


def _load(reader: BagReader, path: Path, rig: str | None = None) -> RecordedRun:
    decoder = MessageDecoder.for_bag(reader)
    wanted = _rig_topics(reader.topics, rig, path)
    types = {name: info.type for name, info in reader.topics.items() if name in wanted}
    decoded: dict[str, list] = {t: [] for t in types}
    sequences: dict[str, list[int]] = {t: [] for t in types}
    for number, raw in numbered(reader.messages(sorted(wanted))):
        if types[raw.topic] in DECODED:
            decoded[raw.topic].append(decoder.decode(raw, number))
        sequences[raw.topic].append(raw.sequence)
    stats = {t: _stats(t, types[t], decoded[t], sequences[t]) for t in types}
    by_type = lambda wanted: [t for t in types if types[t] == wanted and decoded[t]]  # noqa: E731
    plc_msgs = decoded[by_type(PLC)[0]] if by_type(PLC) else []
    plc = _series(plc_msgs, PLC_FIELDS) if plc_msgs else None
    bearing = _series(decoded[by_type(BEARING)[0]], BEARING_FIELDS) if by_type(BEARING) else None
    accel = {t: _accel(t, decoded[t]) for t in by_type(ACCEL)}
    temperature = {t: _series(decoded[t], ("temperature",)) for t in by_type(TEMPERATURE)}
    if plc is None and not accel and not temperature:
        raise AnalysisError(f"bag {path} holds no rig topics (PlcState, AccelBlock, Temperature); "
                            f"it has {sorted(types)}")
    names = tuple(dict.fromkeys(m.program_name for m in plc_msgs if m.program_name))
    return RecordedRun(path, stats, plc, bearing, accel, temperature,
                       dict(reader.metadata.custom_data), names)


def _stamp_ns(msg) -> int:
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


def _series(msgs: list, fields: tuple[str, ...]) -> Series:
    stamps = np.array([_stamp_ns(m) for m in msgs], dtype=np.int64)
    return Series(stamps, {f: np.array([getattr(m, f) for m in msgs], dtype=float) for f in fields})


def _accel(topic: str, msgs: list) -> AccelSeries:
    rates = {m.sample_rate_hz for m in msgs}
    if len(rates) != 1:
        raise AnalysisError(f"{topic}: sample rate changes within the run: {sorted(rates)}")
    return AccelSeries(topic, msgs[0].sensor_id, msgs[0].header.frame_id, rates.pop(),
                       np.array([_stamp_ns(m) for m in msgs], dtype=np.int64),
                       np.array([m.sequence for m in msgs], dtype=np.int64),
                       np.array([len(m.samples_mps2) for m in msgs], dtype=np.int64),
                       np.concatenate([np.asarray(m.samples_mps2, dtype=float) for m in msgs]))


def _stats(topic: str, type_name: str, msgs: list, mcap_sequences: list[int]) -> TopicStats:
    """Gaps by the message's own `sequence` field where it has one, else by the publication
    sequence numbers the recorder stored in the MCAP records (0 = unknown). Time-grid gaps need
    rig-time header stamps: only decoded topics get them (log times are the recorder's wall clock)."""
    if msgs and hasattr(msgs[0], "sequence"):
        seq = [int(m.sequence) for m in msgs]
    else:
        seq = [s for s in mcap_sequences if s > 0]
    gaps = int(sum(max(0, b - a - 1) for a, b in zip(seq, seq[1:])))
    stamps = [_stamp_ns(m) for m in msgs] if msgs and hasattr(msgs[0], "header") else []
    period, grid_gaps, missing = grid_gaps_of(np.sort(np.asarray(stamps, dtype=np.int64)))
    return TopicStats(topic, type_name, len(mcap_sequences), gaps, seq[0] if seq else None,
                      seq[-1] if seq else None, period, grid_gaps, missing)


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

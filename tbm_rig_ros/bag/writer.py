"""Write rosbag2-compatible (Jazzy, metadata version 9) MCAP bag directories without ROS.

Layout, as ``ros2 bag record -s mcap`` makes it::

    <dir>/metadata.yaml
    <dir>/<dirname>_0.mcap    profile "ros2"; schemas "ros2msg"; channels "cdr" with
                              metadata offered_qos_profiles (YAML) and topic_type_hash

Splitting, as ``ros2 bag record --max-bag-size / --max-bag-duration`` (rosbag2_cpp
``SequentialWriter::should_split_bagfile``): before each message is written, the current
file is closed (summary, footer) and ``<dirname>_<n>.mcap`` opened when the current file
already holds ``max_bag_size_bytes`` or more, or when the message's log time is more than
``max_bag_duration_ns`` after the current file's first message; every topic is registered
again in the new file and metadata.yaml lists every file with its own times and count.

Chunking and crash safety. Chunks end at ``chunk_size`` bytes of records, by default
CHUNK_SIZE_BYTES = 768 KiB, the default of mcap's C++ writer (``McapWriterOptions::chunkSize``)
that rosbag2's MCAP storage plugin uses. On top of that, everything written is handed to the
OS (the unfinished chunk written provisionally at the file's tail, see ``_mcapwriter``) at each
topic's first message and whenever ``flush_period_ns`` of *wall* (monotonic) time has passed
since the last flush with data pending: checked at every write and by :meth:`flush_if_due`,
which a writer's owner calls from a wall-clock timer so that the bound holds after a burst
followed by silence. So a SIGKILL loses at most the messages of the last flush period of wall
time (plus what the owner's timer is late), whatever the traffic and whatever the log-time
pace. metadata.yaml is rewritten (atomically) at an automatic flush at most once per
METADATA_PERIOD_S of wall time (always by an explicit flush() and at close);
``bag recover`` rebuilds it. There is no destructor magic: call :meth:`BagWriter.close`
(or use ``with``), which writes the summary section and the final metadata.yaml.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from struct import error as struct_error
from types import TracebackType
from typing import BinaryIO, TypeVar

from mcap.exceptions import McapError
from mcap.writer import __version__ as _MCAP_VERSION

import tbm_rig_ros.bag._yaml as _yaml
from ._mcapwriter import LeanWriter
from tbm_rig_ros.errors import EXIT_FAILURE

from .errors import BagError
from .metadata import (
    NO_MESSAGES_START_NS,
    BagMetadata,
    FileInfo,
    TopicInfo,
    metadata_to_dict,
    write_metadata,
)
from .qos import QosProfile, dump_qos_profiles
from .schema import default_search_paths, message_definition, ros2_type_name, type_hash
from .typestore import rihs01_from_definition

LIBRARY = f"tbm_rig_ros.bag (lean chunk writer, mcap-python {_MCAP_VERSION} records)"
ROS_DISTRO = "jazzy"
_COMPRESSION = {"none": "", "zstd": "zstd", "lz4": "lz4"}
METADATA_PERIOD_S = 1.0  # wall time between metadata.yaml refreshes by automatic flushes
CHUNK_SIZE_BYTES = 768 * 1024  # mcap C++ McapWriterOptions::chunkSize default (rosbag2's)
_UINT32_LIMIT = 1 << 32
_UINT64_LIMIT = 1 << 64
_T = TypeVar("_T")


@dataclass
class _Topic:
    """A registered topic and its running message count."""

    name: str
    type: str
    qos: tuple[QosProfile, ...]
    type_hash: str
    channel_id: int
    count: int = 0

    def info(self) -> TopicInfo:
        """The metadata.yaml view of this topic."""
        return TopicInfo(self.name, self.type, "cdr", self.qos, self.type_hash, self.count)


@dataclass
class _FileStats:
    """Log-time range (ns) and counts of the file being written."""

    start_ns: int | None = None
    end_ns: int = 0
    count: int = 0
    topic_counts: dict[str, int] = field(default_factory=dict)

    def add(self, topic: str, log_time_ns: int) -> bool:
        """Count one message; True if it is the topic's first in this file."""
        self.count += 1
        self.start_ns = log_time_ns if self.start_ns is None else min(self.start_ns,
                                                                     log_time_ns)
        self.end_ns = max(self.end_ns, log_time_ns)
        self.topic_counts[topic] = self.topic_counts.get(topic, 0) + 1
        return self.topic_counts[topic] == 1

    def add_many(self, topic: str, count: int, lo_ns: int, hi_ns: int) -> bool:
        """Count `count` messages logged in [lo_ns, hi_ns]; True if they are the topic's first here."""
        self.count += count
        self.start_ns = lo_ns if self.start_ns is None else min(self.start_ns, lo_ns)
        self.end_ns = max(self.end_ns, hi_ns)
        before = self.topic_counts.get(topic, 0)
        self.topic_counts[topic] = before + count
        return before == 0

    def info(self, name: str) -> FileInfo:
        """The ``files`` entry of metadata.yaml for this file."""
        if not self.count or self.start_ns is None:
            return FileInfo(name)
        return FileInfo(name, self.start_ns, self.end_ns - self.start_ns, self.count)


def _prepare_directory(path: Path) -> None:
    """Create the bag directory; BagError if it exists and is not an empty directory."""
    if path.exists() and (not path.is_dir() or any(path.iterdir())):
        raise BagError(f"cannot create bag {path}: it exists and is not an empty directory")
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise BagError(f"cannot create bag directory {path}: {exc}") from exc


def _check_custom_data(custom_data: Mapping[str, str] | None) -> None:
    if custom_data and not all(isinstance(k, str) and isinstance(v, str) for k, v in custom_data.items()):
        raise BagError("custom_data keys and values must be str (rosbag2 stores strings)")


def _check_time(name: str, value: int) -> None:
    """BagError unless ``value`` is an int usable as an MCAP uint64 timestamp (ns)."""
    if type(value) is int and 0 <= value < _UINT64_LIMIT:
        return
    if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value < _UINT64_LIMIT:
        raise BagError(f"{name} must be an int of nanoseconds in [0, 2**64), got {value!r}")


def _valid_items(messages: Iterable[tuple[bytes, int, int, int]]
                 ) -> tuple[list[tuple[bytes, int, int, int]], BagError | None]:
    """The messages up to the first invalid one (bytes payloads), and that one's error or None."""
    items: list[tuple[bytes, int, int, int]] = []
    for data, log_time_ns, publish_ns, sequence in messages:
        try:
            _check_time("log_time_ns", log_time_ns)
            _check_time("publish_time_ns", publish_ns)
            _check_sequence(sequence)
        except BagError as exc:
            return items, exc
        items.append((data if isinstance(data, bytes) else bytes(data), log_time_ns, publish_ns, sequence))
    return items, None


def _check_sequence(sequence: int) -> None:
    if type(sequence) is int and 0 <= sequence < _UINT32_LIMIT:
        return
    if isinstance(sequence, bool) or not isinstance(sequence, int) or not 0 <= sequence < _UINT32_LIMIT:
        raise BagError(f"sequence must be an int in [0, 2**32), got {sequence!r}")


class PartialWrite(BagError):
    """`BagWriter.write_many` stopped at a message it could not write; ``written`` went in before it.
    A failure of the disk, not bad input: exit code 1."""

    exit_code = EXIT_FAILURE

    def __init__(self, message: str, written: int) -> None:
        super().__init__(message)
        self.written = written


class BagWriter:
    """Writer of one bag directory (a context manager). Safe to call from several threads."""

    def __init__(self, path: Path | str, *, search_paths: Sequence[Path] | None = None,
                 custom_data: Mapping[str, str] | None = None,
                 flush_period_ns: int = 250_000_000, chunk_size: int = CHUNK_SIZE_BYTES,
                 compression: str = "none", max_bag_size_bytes: int = 0,
                 max_bag_duration_ns: int = 0,
                 monotonic_ns: Callable[[], int] = time.monotonic_ns) -> None:
        """Create ``path`` and its MCAP file and write a provisional metadata.yaml.

        ``flush_period_ns`` (ns) of wall time between flushes (0: after every message), read
        from ``monotonic_ns`` (a parameter so that tests can drive it);
        ``compression`` of MCAP chunks: "none" (rosbag2's default), "zstd" or "lz4";
        ``max_bag_size_bytes`` / ``max_bag_duration_ns`` (ns): split thresholds, 0 = never.
        The size counted includes the messages not yet flushed, so a file overshoots the limit
        by at most one message plus its message indexes and summary.
        """
        if flush_period_ns < 0 or chunk_size <= 0:
            raise BagError("flush_period_ns must be >= 0 and chunk_size > 0")
        for name, value in (("max_bag_size_bytes", max_bag_size_bytes),
                            ("max_bag_duration_ns", max_bag_duration_ns)):
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                raise BagError(f"{name} must be an int >= 0 (0: no split), got {value!r}")
        if compression not in _COMPRESSION:
            raise BagError(f"compression must be one of {sorted(_COMPRESSION)}")
        _check_custom_data(custom_data)
        self.path = Path(path)
        self._search_paths = list(default_search_paths() if search_paths is None
                                  else search_paths)
        self._custom_data = dict(custom_data or {})
        self._flush_period_ns = flush_period_ns
        self._chunk_size = chunk_size
        self._compression = compression
        self._max_size_bytes = max_bag_size_bytes
        self._max_duration_ns = max_bag_duration_ns
        self._schema_texts: dict[str, str] = {}
        self._hashes: dict[str, str] = {}
        self._done_files: list[FileInfo] = []
        self._file = _FileStats()
        self._lock = threading.RLock()
        self._topics: dict[str, _Topic] = {}
        self._schemas: dict[str, tuple[int, str]] = {}  # type -> (schema id, type hash)
        self._start_ns: int | None = None
        self._end_ns = 0
        self._monotonic_ns = monotonic_ns
        self._last_flush_ns = monotonic_ns()
        self._pending = False  # messages written since the last flush
        self._pending_since_ns = 0  # monotonic time of the first of them
        self.max_unflushed_age_ns = 0  # longest a message waited for its flush (the crash window)
        self._last_metadata_s = time.monotonic()
        self._closed = False
        _prepare_directory(self.path)
        self.file_name = f"{self.path.name}_0.mcap"
        self._stream, self._mcap = self._open_mcap()
        write_metadata(self.path, self._metadata())

    @property
    def file_names(self) -> tuple[str, ...]:
        """Names of all .mcap files of the bag so far, the one being written last."""
        with self._lock:
            return tuple(f.path for f in self._done_files) + (self.file_name,)

    def _open_mcap(self) -> tuple[BinaryIO, LeanWriter]:
        """Create the .mcap file ``self.file_name`` and start its writer (profile "ros2")."""
        chunk_size, compression = self._chunk_size, self._compression
        try:
            stream = (self.path / self.file_name).open("xb")
        except OSError as exc:
            raise BagError(f"cannot create {self.path / self.file_name}: {exc}") from exc
        try:
            writer = LeanWriter(stream, chunk_size=chunk_size, compression=_COMPRESSION[compression])
            writer.start(profile="ros2", library=LIBRARY)
        except (McapError, OSError) as exc:
            stream.close()
            raise BagError(f"cannot start MCAP file {self.path / self.file_name}: {exc}") from exc
        return stream, writer

    def _check_open(self) -> None:
        """BagError once the writer is closed."""
        if self._closed:
            raise BagError(f"bag {self.path} is closed")

    @property
    def topics(self) -> dict[str, TopicInfo]:
        """Registered topics with their message counts so far."""
        with self._lock:
            return {name: topic.info() for name, topic in self._topics.items()}

    def add_topic(self, name: str, type_name: str, qos: Sequence[QosProfile] = (),
                  definition: str | None = None) -> None:
        """Register a topic: its schema (once per type), channel and offered QoS profiles.

        ``definition`` overrides the schema text looked up in the search paths (it is only
        used the first time a type is added). Adding the same name and type again does
        nothing; the same name with another type raises BagError.
        """
        ros_type = ros2_type_name(type_name)
        if not isinstance(name, str) or not name:
            raise BagError(f"topic name must be a non-empty str, got {name!r}")
        if not all(isinstance(q, QosProfile) for q in qos):
            raise BagError(f"qos of {name} must be QosProfile instances")
        with self._lock:
            self._check_open()
            known = self._topics.get(name)
            if known is not None:
                if known.type != ros_type:
                    raise BagError(f"topic {name} already has type {known.type}, not {ros_type}")
                return
            schema_id, hash_ = self._schema(ros_type, definition)
            channel_id = self._mcap_call(self._mcap.register_channel, name, "cdr", schema_id,
                                         {"offered_qos_profiles": dump_qos_profiles(qos),
                                          "topic_type_hash": hash_})
            self._topics[name] = _Topic(name, ros_type, tuple(qos), hash_, channel_id)
            write_metadata(self.path, self._metadata())

    def _schema(self, ros_type: str, definition: str | None) -> tuple[int, str]:
        """(schema id, RIHS01 hash) of a type, registering its schema the first time."""
        if ros_type in self._schemas:
            return self._schemas[ros_type]
        text = definition if definition is not None else message_definition(
            ros_type, self._search_paths)
        self._schema_texts[ros_type] = text
        hash_ = self._hashes.get(ros_type)
        if hash_ is None:
            hash_ = type_hash(ros_type, self._search_paths) if definition is None else None
        if hash_ is None:
            hash_ = _hash_from_text(ros_type, text)
        self._hashes[ros_type] = hash_
        schema_id = self._mcap_call(self._mcap.register_schema, ros_type, "ros2msg",
                                    text.encode("utf-8"))
        self._schemas[ros_type] = (schema_id, hash_)
        return schema_id, hash_

    def write(self, topic: str, data: bytes, log_time_ns: int,
              publish_time_ns: int | None = None, sequence: int = 0) -> None:
        """Append one serialized (CDR) message to a registered topic.

        ``log_time_ns`` (ns) is the receive time, ``publish_time_ns`` (ns) the send time
        (default: the log time); ``sequence`` (uint32) goes into the MCAP Message record.
        BagError means the message was not taken; once this returns, the message is in the bag
        (on disk by the next successful flush).
        """
        publish = log_time_ns if publish_time_ns is None else publish_time_ns
        self.write_many(topic, ((data, log_time_ns, publish, sequence),))

    def write_many(self, topic: str, messages: Iterable[tuple[bytes, int, int, int]]) -> int:
        """Append messages ``(data, log_time_ns, publish_time_ns, sequence)`` of one topic, each
        as :meth:`write` does, under one lock (a recorder's drain); how many were written.
        ``PartialWrite`` (a BagError) names how many went in before one could not."""
        with self._lock:
            self._check_open()
            entry = self._topics.get(topic)
            if entry is None:
                raise BagError(f"topic {topic!r} was not added to bag {self.path}")
            if self._max_size_bytes or self._max_duration_ns:   # a split may fall between any two
                return self._write_each(entry, messages)
            items, invalid = _valid_items(messages)
            written, first_in_file, error = self._append_all(entry, items)
            self._after_append(written, first_in_file)
            if error is not None:
                raise PartialWrite(f"writing {self.path / self.file_name} failed: {error}", written) from error
            if invalid is not None:
                raise PartialWrite(str(invalid), written) from invalid
            return written

    def _write_each(self, entry: _Topic, messages: Iterable[tuple[bytes, int, int, int]]) -> int:
        """`write_many` one message at a time (the bag splits by size or duration)."""
        written, first_in_file = 0, False
        try:
            for data, log_time_ns, publish_ns, sequence in messages:
                first_in_file |= self._append(entry, data, log_time_ns, publish_ns, sequence)
                written += 1
        except BagError as exc:
            raise PartialWrite(str(exc), written) from exc
        finally:
            self._after_append(written, first_in_file)
        return written

    def _append_all(self, entry: _Topic, items: list[tuple[bytes, int, int, int]]
                    ) -> tuple[int, bool, Exception | None]:
        """Valid items into the current file in one call: (how many went in, whether one was its
        topic's first in the file, the error that stopped it or None)."""
        if not items:
            return 0, False, None
        written, error = self._mcap.add_messages(entry.channel_id, items)
        if not written:
            return 0, False, error
        times = [item[1] for item in items[:written]]
        lo, hi = min(times), max(times)
        entry.count += written
        self._start_ns = lo if self._start_ns is None else min(self._start_ns, lo)
        self._end_ns = max(self._end_ns, hi)
        return written, self._file.add_many(entry.name, written, lo, hi), error

    def _append(self, entry: _Topic, data: bytes, log_time_ns: int, publish_ns: int, sequence: int) -> bool:
        """One message into the current file; True if it is its topic's first there."""
        _check_time("log_time_ns", log_time_ns)
        _check_time("publish_time_ns", publish_ns)
        _check_sequence(sequence)
        payload = data if isinstance(data, bytes) else bytes(data)
        if self._split_due(log_time_ns):
            self._split_locked()
        self._mcap_call(self._mcap.add_message, entry.channel_id, log_time_ns, payload, publish_ns, sequence)
        entry.count += 1
        self._start_ns = log_time_ns if self._start_ns is None else min(self._start_ns, log_time_ns)
        self._end_ns = max(self._end_ns, log_time_ns)
        return self._file.add(entry.name, log_time_ns)

    def _after_append(self, written: int, first_in_file: bool) -> None:
        """Mark new data pending; flush if a topic's first message in the file came or it is due."""
        if not written:
            return
        if not self._pending:
            self._pending, self._pending_since_ns = True, self._monotonic_ns()
        if first_in_file or self._flush_due():
            self._flush_after_write(metadata=first_in_file or self._metadata_due())

    def _flush_after_write(self, metadata: bool) -> None:
        """A flush due after a write. The message is in the writer already, so a failure (disk
        full, say) does not make the write fail: the data stays pending and the next
        :meth:`flush_if_due`, :meth:`flush` or :meth:`close` retries and raises."""
        try:
            self._flush_locked(metadata=metadata)
        except BagError:
            self._pending = True

    def _split_due(self, log_time_ns: int) -> bool:
        """rosbag2's should_split_bagfile, checked before writing a message at ``log_time_ns``.

        A file without messages is never split, so no empty file is ever produced.
        """
        stats = self._file
        if not stats.count:
            return False
        if self._max_size_bytes and self._mcap.size_bytes >= self._max_size_bytes:
            return True
        return bool(self._max_duration_ns) and stats.start_ns is not None and \
            log_time_ns - stats.start_ns > self._max_duration_ns

    def _split_locked(self) -> None:
        """Finish the current file and continue in ``<dirname>_<n>.mcap`` with every topic."""
        self._finish_mcap(self._metadata())
        self._done_files.append(self._file.info(self.file_name))
        self._file = _FileStats()
        self.file_name = f"{self.path.name}_{len(self._done_files)}.mcap"
        self._stream, self._mcap = self._open_mcap()
        self._schemas = {}
        for topic in self._topics.values():
            schema_id, _ = self._schema(topic.type, self._schema_texts[topic.type])
            topic.channel_id = self._mcap_call(
                self._mcap.register_channel, topic.name, "cdr", schema_id,
                {"offered_qos_profiles": dump_qos_profiles(topic.qos),
                 "topic_type_hash": topic.type_hash})
        write_metadata(self.path, self._metadata())

    def _flush_due(self) -> bool:
        """Whether messages are pending and flush_period_ns of wall time passed since the last
        flush."""
        return self._pending and \
            self._monotonic_ns() - self._last_flush_ns >= self._flush_period_ns

    def flush_if_due(self) -> bool:
        """Flush if :meth:`_flush_due`; True if it did. For the owner's wall-clock timer."""
        with self._lock:
            if self._closed or not self._flush_due():
                return False
            self._flush_locked(metadata=self._metadata_due())
            return True

    def update_custom_data(self, custom_data: Mapping[str, str]) -> None:
        """Add or replace custom data; it goes into the next metadata.yaml (flush or close)."""
        _check_custom_data(custom_data)
        with self._lock:
            self._custom_data.update(custom_data)

    def flush(self) -> None:
        """End the current chunk, hand everything to the OS and refresh metadata.yaml."""
        with self._lock:
            self._check_open()
            self._flush_locked()

    def _flush_locked(self, metadata: bool = True) -> None:
        """:meth:`flush` with the lock held; metadata.yaml only if ``metadata``."""
        self._mcap_call(self._mcap.flush)
        self._last_flush_ns = self._monotonic_ns()
        if self._pending:
            self.max_unflushed_age_ns = max(self.max_unflushed_age_ns,
                                            self._last_flush_ns - self._pending_since_ns)
        self._pending = False
        if metadata:
            write_metadata(self.path, self._metadata())
            self._last_metadata_s = time.monotonic()

    def _metadata_due(self) -> bool:
        """Automatic flushes refresh metadata.yaml at most every METADATA_PERIOD_S of wall time:
        in a sim-time run at 400× the flush period of log time passes at every message, and a
        metadata rewrite (≈ 3–7 ms) per message would stall the recorder. After a crash
        `recover` rebuilds metadata.yaml from the MCAP data anyway."""
        return time.monotonic() - self._last_metadata_s >= METADATA_PERIOD_S

    def _mcap_call(self, function: Callable[..., _T], *args: object) -> _T:
        """Call an mcap Writer method, turning its failures into BagError."""
        try:
            return function(*args)
        except (McapError, OSError, ValueError, struct_error) as exc:
            raise BagError(f"writing {self.path / self.file_name} failed: {exc}") from exc

    def _metadata(self) -> BagMetadata:
        """The bag's metadata as of now (rosbag2's conventions for an empty bag)."""
        count = sum(t.count for t in self._topics.values())
        start = self._start_ns if count and self._start_ns is not None else NO_MESSAGES_START_NS
        duration = self._end_ns - start if count else 0
        files = (*self._done_files, self._file.info(self.file_name))
        return BagMetadata(
            topics=tuple(t.info() for t in self._topics.values()),
            starting_time_ns=start, duration_ns=duration, message_count=count,
            relative_file_paths=tuple(f.path for f in files), files=files,
            custom_data=dict(self._custom_data), ros_distro=ROS_DISTRO,
        )

    def close(self) -> None:
        """Finish the MCAP file (summary, footer) and write the final metadata.yaml.

        Idempotent. The MCAP also gets rosbag2's ``rosbag2`` metadata record holding the
        same metadata as ``serialized_metadata``, as rosbag2's mcap storage plugin does.
        """
        with self._lock:
            if self._closed:
                return
            self._closed = True
            meta = self._metadata()
            self._finish_mcap(meta)
            write_metadata(self.path, meta)

    def _finish_mcap(self, meta: BagMetadata) -> None:
        """Write rosbag2's metadata record, the summary and the footer; close the file."""
        try:
            self._mcap_call(self._mcap.add_metadata, "rosbag2", {
                "serialized_metadata": _yaml.dump(metadata_to_dict(meta)).rstrip("\n")})
            self._mcap_call(self._mcap.finish)
        finally:
            self._close_stream()

    def _close_stream(self) -> None:
        """Close the file; its last buffered bytes can still fail to go out (a full disk)."""
        try:
            self._stream.close()
        except OSError as exc:
            raise BagError(f"closing {self.path / self.file_name} failed: {exc}") from exc

    def __enter__(self) -> BagWriter:
        """Return self; the bag is created by the constructor."""
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        """Close the bag, also when the block raised (the data written so far is kept)."""
        self.close()


def _hash_from_text(ros_type: str, definition: str) -> str:
    """RIHS01 of a type computed from its definition; "" if it cannot be computed."""
    try:
        return rihs01_from_definition(ros_type, definition)
    except BagError:
        return ""


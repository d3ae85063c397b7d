"""Read rosbag2 MCAP bags (a bag directory or a single ``.mcap``) without ROS.

Topics and counts come from the MCAP files themselves (summary or record walk), so they
are right even when metadata.yaml is only the provisional one of a killed recorder;
``metadata`` is metadata.yaml when the bag has one, else the rosbag2 metadata embedded in
the MCAP, else a summary of the file.
"""

from __future__ import annotations

import heapq
from collections.abc import Iterable, Iterator
from dataclasses import replace
from operator import attrgetter
from pathlib import Path
from types import TracebackType
from typing import NamedTuple

import yaml
from mcap.records import Message

import tbm_rig_ros.bag._yaml as _yaml
from ._batches import MessageBatch, grouped
from ._batches import batches as file_batches
from ._mcapfile import McapFile
from .errors import BagError
from .metadata import (
    METADATA_FILENAME,
    NO_MESSAGES_START_NS,
    BagMetadata,
    FileInfo,
    TopicInfo,
    metadata_from_dict,
    read_metadata,
)
from .qos import parse_qos_profiles
from .typestore import rihs01_from_definition


class RawMessage(NamedTuple):
    """One serialized message; ``log_time_ns`` / ``publish_time_ns`` are (ns)."""

    topic: str
    log_time_ns: int
    publish_time_ns: int
    sequence: int
    data: bytes


class _Topic(NamedTuple):
    """What the reader knows about a topic: its info and its schema."""

    info: TopicInfo
    schema: str
    schema_encoding: str


def single_mcap_file(path: Path) -> Path | None:
    """`path` if it names one .mcap file, None if it is a directory; BagError otherwise."""
    if not path.exists():
        raise BagError(f"bag {path} does not exist")
    if not path.is_file():
        return None
    if path.suffix != ".mcap":
        raise BagError(f"{path} is neither a bag directory nor an .mcap file")
    return path


def _locate(path: Path) -> tuple[list[Path], BagMetadata | None]:
    """The .mcap files of a bag path and its metadata.yaml content (None if absent)."""
    if single_mcap_file(path) is not None:
        return [path], None
    meta = read_metadata(path) if (path / METADATA_FILENAME).is_file() else None
    if meta is not None and (meta.storage_identifier != "mcap" or meta.compression_mode):
        raise BagError(f"bag {path}: storage {meta.storage_identifier!r} with compression mode "
                       f"{meta.compression_mode!r} is not supported (only uncompressed-file mcap)")
    if meta is not None and meta.relative_file_paths:
        files = [path / Path(name).name for name in meta.relative_file_paths]
        if missing := [str(f) for f in files if not f.is_file()]:
            raise BagError(f"bag {path}: files listed in {METADATA_FILENAME} are missing: {missing}")
        return files, meta
    files = sorted(path.glob("*.mcap"))
    if not files:
        raise BagError(f"bag directory {path} contains no .mcap file")
    return files, meta


def _file_topics(mcap: McapFile) -> dict[int, _Topic]:
    """Channel id -> topic description, from one file's channels, schemas and counts."""
    result: dict[int, _Topic] = {}
    for channel_id, channel in mcap.index.channels.items():
        schema = mcap.index.schemas.get(channel.schema_id)
        try:
            qos = parse_qos_profiles(channel.metadata.get("offered_qos_profiles", ""))
        except BagError as exc:
            raise BagError(f"{mcap.path}, topic {channel.topic}: {exc}") from exc
        info = TopicInfo(
            name=channel.topic,
            type=schema.name if schema else "",
            serialization_format=channel.message_encoding,
            offered_qos_profiles=qos,
            type_description_hash=channel.metadata.get("topic_type_hash", ""),
            message_count=mcap.index.counts.get(channel_id, 0),
        )
        text = schema.data.decode("utf-8", errors="replace") if schema else ""
        result[channel_id] = _Topic(info, text, schema.encoding if schema else "")
    _check_schemas(mcap.path, result.values())
    return result


SCHEMA_ENCODINGS = ("ros2msg", "ros2idl")
"""Schema encodings of rosbag2 bags (rosbag2 writes ros2idl for IDL-only types)."""


def _check_schemas(path: Path, topics: Iterable[_Topic]) -> None:
    """BagError naming ``path`` and the topic unless every schema is a parseable ROS 2 one."""
    checked: set[tuple[str, str, str]] = set()
    for topic in topics:
        name, type_ = topic.info.name, topic.info.type
        if not type_:
            raise BagError(f"{path}: topic {name} has no schema")
        if topic.schema_encoding not in SCHEMA_ENCODINGS:
            raise BagError(f"{path}: topic {name} ({type_}) has schema encoding "
                           f"{topic.schema_encoding!r}, not one of {list(SCHEMA_ENCODINGS)}")
        if topic.info.serialization_format != "cdr":
            raise BagError(f"{path}: topic {name} has message encoding "
                           f"{topic.info.serialization_format!r}, not 'cdr'")
        key = (type_, topic.schema_encoding, topic.schema)
        if key in checked:
            continue
        try:
            # hashing resolves every nested type: catches text rosbags parses leniently
            rihs01_from_definition(type_, topic.schema, topic.schema_encoding)
        except BagError as exc:
            raise BagError(f"{path}: topic {name}: {exc}") from exc
        checked.add(key)


def _merge_topic(known: _Topic | None, new: _Topic) -> _Topic:
    """Combine the same topic seen in two files (split bags): counts add up."""
    if known is None:
        return new
    if known.info.type != new.info.type:
        raise BagError(f"topic {new.info.name} has type {known.info.type} in one file "
                       f"and {new.info.type} in another")
    count = known.info.message_count + new.info.message_count
    return known._replace(info=replace(known.info, message_count=count))


class BagReader:
    """Reader over a rosbag2 bag directory or a single ``.mcap`` file (a context manager).

    ``recover=True`` also reads files whose writer never finished (SIGKILL, power loss) or
    that are damaged: chunks that fail to parse or fail their CRC are skipped, the whole
    records of a chunk cut off by the end of the file and Message records outside chunks
    are read (unchecked: no CRC covers them), and ``recovery_notes`` says what was lost.
    Without it such files raise BagError. Payloads are not decoded here: decode them with
    :class:`~tbm_rig_ros.bag.typestore.MessageDecoder`, which raises BagError (naming the
    topic and the message) for a payload that does not match its schema.
    """

    def __init__(self, path: Path | str, *, recover: bool = False) -> None:
        """Open the bag; BagError naming the file for anything unreadable."""
        self.path = Path(path)
        files, yaml_meta = _locate(self.path)
        self._files: list[McapFile] = []
        try:
            for file in files:
                self._files.append(McapFile(file, recover=recover))
            self._by_channel = [_file_topics(f) for f in self._files]
            self._topics = self._collect_topics(yaml_meta)
            self.metadata: BagMetadata = yaml_meta or self._embedded_or_summary()
        except BaseException:
            self.close()
            raise
        self._open = True

    def _collect_topics(self, yaml_meta: BagMetadata | None) -> dict[str, _Topic]:
        """All topics of all files; the hash falls back to metadata.yaml's."""
        topics: dict[str, _Topic] = {}
        for per_file in self._by_channel:
            for topic in per_file.values():
                topics[topic.info.name] = _merge_topic(topics.get(topic.info.name), topic)
        yaml_hashes = {t.name: t.type_description_hash for t in (yaml_meta.topics if yaml_meta else ())}
        for name, topic in topics.items():
            if not topic.info.type_description_hash and yaml_hashes.get(name):
                info = replace(topic.info, type_description_hash=yaml_hashes[name])
                topics[name] = topic._replace(info=info)
        return topics

    def _embedded_or_summary(self) -> BagMetadata:
        """rosbag2's ``serialized_metadata`` record of a single file, else a summary."""
        if len(self._files) == 1:
            records = [m for m in self._files[0].metadata_records() if m.name == "rosbag2"]
            text = records[-1].metadata.get("serialized_metadata", "") if records else ""
            if text:
                try:
                    return metadata_from_dict(_yaml.load(text))
                except (BagError, yaml.YAMLError, TypeError, ValueError, KeyError,
                        AttributeError) as exc:
                    raise BagError(f"{self._files[0].path}: bad embedded rosbag2 metadata: "
                                   f"{exc}") from exc
        return self._summary_metadata()

    def _summary_metadata(self) -> BagMetadata:
        """Metadata describing what the files contain."""
        files = tuple(_file_info(f) for f in self._files)
        with_messages = [f for f in files if f.message_count]
        start = min((f.starting_time_ns for f in with_messages), default=NO_MESSAGES_START_NS)
        end = max((f.starting_time_ns + f.duration_ns for f in with_messages), default=start)
        return BagMetadata(
            topics=tuple(t.info for t in self._topics.values()),
            starting_time_ns=start,
            duration_ns=end - start,
            message_count=sum(f.message_count for f in files),
            relative_file_paths=tuple(f.path for f in files),
            files=files,
            ros_distro="",
        )

    @property
    def files_metadata(self) -> BagMetadata:
        """Metadata computed from the files alone (counts, times, files); no custom data."""
        return self._summary_metadata()

    @property
    def file_paths(self) -> tuple[Path, ...]:
        """The .mcap files read, in the bag's order."""
        return tuple(f.path for f in self._files)

    @property
    def topics(self) -> dict[str, TopicInfo]:
        """Topic name -> TopicInfo (type, QoS, type hash, message count) from the files."""
        return {name: topic.info for name, topic in self._topics.items()}

    @property
    def recovery_notes(self) -> tuple[str, ...]:
        """With ``recover=True``: what was incomplete or skipped (grows while reading)."""
        notes = []
        for file in self._files:
            if not file.complete:
                notes.append(f"{file.path}: no footer (its writer did not finish)")
            notes.extend(f"{file.path}: {note}" for note in file.index.damage)
        return tuple(notes)

    def _topic(self, topic: str) -> _Topic:
        """The entry of a topic; BagError if the bag has no such topic."""
        try:
            return self._topics[topic]
        except KeyError:
            raise BagError(f"bag {self.path} has no topic {topic!r}; it has "
                           f"{sorted(self._topics)}") from None

    def schema(self, topic: str) -> str:
        """The message definition text stored for ``topic`` (``ros2msg`` for rosbag2 bags)."""
        return self._topic(topic).schema

    def schema_encoding(self, topic: str) -> str:
        """The schema encoding of ``topic`` (``ros2msg`` or ``ros2idl``)."""
        return self._topic(topic).schema_encoding

    def messages(self, topics: Iterable[str] | None = None) -> Iterator[RawMessage]:
        """Messages of ``topics`` (None: all) in log-time order; BagError for unknown topics.

        Damage found while reading (e.g. a chunk failing its CRC) raises BagError from
        the iterator.
        """
        if not self._open:
            raise BagError(f"bag {self.path} is closed")
        wanted = None if topics is None else {self._topic(t).info.name for t in topics}
        streams = []
        for file, channels in zip(self._files, self._by_channel):
            ids = frozenset(cid for cid, t in channels.items()
                            if wanted is None or t.info.name in wanted)
            if ids:
                streams.append(_raw_messages(file, channels, ids))
        if len(streams) == 1:
            return streams[0]
        return heapq.merge(*streams, key=attrgetter("log_time_ns"))

    def batches(self, topics: Iterable[str] | None = None) -> Iterator[MessageBatch]:
        """The messages of ``topics`` (None: all) as batches (`MessageBatch`: a chunk's messages
        of one topic as arrays, payloads as memoryviews): within a topic in the order
        :meth:`messages` gives, across topics in no set order. A full pass at a fraction of
        :meth:`messages`'s cost per message, with the same checks; BagError from the iterator
        where the bag is damaged, after every batch before the damage."""
        if not self._open:
            raise BagError(f"bag {self.path} is closed")
        wanted = None if topics is None else {self._topic(t).info.name for t in topics}
        picked = [(file, channels, frozenset(cid for cid, t in channels.items()
                                             if wanted is None or t.info.name in wanted))
                  for file, channels in zip(self._files, self._by_channel)]
        picked = [p for p in picked if p[2]]
        if not _files_in_sequence([file for file, _, _ in picked]):
            yield from _grouped_raw(self.messages(topics))
            return
        for file, channels, ids in picked:
            for batch in file_batches(file, ids):
                yield replace(batch, topic=channels[batch.channel_id].info.name, file=file.path)

    def close(self) -> None:
        """Close all files (idempotent)."""
        self._open = False
        for file in getattr(self, "_files", ()):
            file.close()

    def __enter__(self) -> BagReader:
        """Return self; the bag is opened by the constructor."""
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        """Close the bag."""
        self.close()


def _raw_messages(file: McapFile, channels: dict[int, _Topic],
                  ids: frozenset[int]) -> Iterator[RawMessage]:
    """One file's messages of channels ``ids`` as RawMessage."""
    for m in file.messages(ids):
        yield RawMessage(channels[m.channel_id].info.name, m.log_time, m.publish_time,
                         m.sequence, m.data)


def _files_in_sequence(files: list[McapFile]) -> bool:
    """True if the files follow one another in log time (a split bag), so that reading them one
    after the other keeps each topic's order."""
    spans = [(f.index.start, f.index.end) for f in files if f.index.start is not None and f.index.end is not None]
    return all(a[1] <= b[0] for a, b in zip(spans, spans[1:]))


def _grouped_raw(messages: Iterator[RawMessage]) -> Iterator[MessageBatch]:
    """Merged messages (of files that overlap in time) as batches; ``verified`` False: the
    merged stream does not say which CRC vouched for what."""
    ids: dict[str, int] = {}
    tagged = ((Message(channel_id=ids.setdefault(m.topic, len(ids)), sequence=m.sequence, log_time=m.log_time_ns,
                       publish_time=m.publish_time_ns, data=m.data), False) for m in messages)
    for batch in grouped(tagged):
        yield replace(batch, topic=list(ids)[batch.channel_id])   # ids are 0, 1, … in insertion order


def _file_info(file: McapFile) -> FileInfo:
    """FileInfo of one file from its index."""
    index = file.index
    count = sum(index.counts.values())
    if not count or index.start is None or index.end is None:
        return FileInfo(file.path.name)
    return FileInfo(file.path.name, index.start, index.end - index.start, count)

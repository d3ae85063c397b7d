"""What is on disk while a bag is still open: everything up to the last flush.

Flushes follow wall (monotonic) time, which these tests drive with a FakeClock."""

from __future__ import annotations

import io
from pathlib import Path

import pytest
from mcap.reader import NonSeekingReader
from mcap.records import Message
from mcap.stream_reader import StreamReader

from tbm_rig_ros.bag import BagReader, BagWriter, QosProfile, read_metadata
from tbm_rig_ros.bag import writer as bag_writer

S = 1_000_000_000
MS = 1_000_000
T0 = 1_700_000_000 * S
PERIOD = 100 * MS


class FakeClock:
    """A monotonic_ns for BagWriter that advances only when told."""

    def __init__(self) -> None:
        self.now_ns = 0

    def __call__(self) -> int:
        return self.now_ns


def stream_messages(data: bytes) -> list[Message]:
    """Messages mcap's StreamReader gets out of a file cut anywhere (stops at the cut)."""
    found = []
    try:
        for record in StreamReader(io.BytesIO(data)).records:
            if isinstance(record, Message):
                found.append(record)
    except Exception:  # noqa: BLE001 - the unfinished tail ends the stream, as a crash would
        pass
    return found


def non_seeking_messages(data: bytes) -> list[Message]:
    """Same through mcap's NonSeekingReader, in file order."""
    found = []
    try:
        for _, _, message in NonSeekingReader(io.BytesIO(data)).iter_messages(
                log_time_order=False):
            found.append(message)
    except Exception:  # noqa: BLE001
        pass
    return found


@pytest.fixture()
def live(tmp_path, fake_temperature_cdr):
    """An open writer with 1.23 s of messages (every 10 ms of wall time, plus /clock every 50 ms)."""
    clock = FakeClock()
    writer = BagWriter(tmp_path / "live", flush_period_ns=PERIOD, monotonic_ns=clock)
    writer.add_topic("/rig/temp", "sensor_msgs/msg/Temperature", [QosProfile()])
    writer.add_topic("/clock", "rosgraph_msgs/msg/Clock", [QosProfile()])
    written = []
    for i in range(124):
        log = T0 + i * 10 * MS
        clock.now_ns = i * 10 * MS
        writer.write("/rig/temp", fake_temperature_cdr(float(i)), log, sequence=i)
        written.append(("/rig/temp", log, i))
        if i % 5 == 0:
            writer.write("/clock", b"\x00\x01\x00\x00" + bytes(8), log + 1, sequence=i)
            written.append(("/clock", log + 1, i))
    yield writer, written
    writer.close()


def snapshot(writer: BagWriter) -> bytes:
    """The .mcap bytes as they are on disk right now (the writer stays open)."""
    return (writer.path / writer.file_name).read_bytes()


def test_stream_reader_recovers_all_but_the_last_flush_period(live):
    writer, written = live
    data = snapshot(writer)
    for got in (stream_messages(data), non_seeking_messages(data)):
        recovered = [(m.log_time, m.sequence) for m in got]
        assert recovered == [(log, seq) for _, log, seq in written[:len(recovered)]]
        lost = written[len(recovered):]
        assert lost, "the last messages are still in the writer's memory"
        last_kept = recovered[-1][0]
        assert all(0 < log - last_kept <= PERIOD for _, log, _ in lost)
        assert len(recovered) >= len(written) - 12  # at most one period (10 + 2 messages)


def test_metadata_yaml_never_claims_more_than_is_flushed(live):
    """Automatic flushes refresh metadata.yaml at most once per METADATA_PERIOD_S of wall time:
    it may lag the MCAP data, never lead it."""
    writer, written = live
    recovered = stream_messages(snapshot(writer))
    meta = read_metadata(writer.path)
    assert 1 <= meta.message_count <= len(recovered)
    assert {t.name for t in meta.topics} == {"/rig/temp", "/clock"}


def test_metadata_yaml_matches_what_is_flushed_when_refreshed_at_every_flush(
        tmp_path, fake_temperature_cdr, monkeypatch):
    monkeypatch.setattr(bag_writer, "METADATA_PERIOD_S", 0.0)
    clock = FakeClock()
    with BagWriter(tmp_path / "b", flush_period_ns=PERIOD, monotonic_ns=clock) as writer:
        writer.add_topic("/rig/temp", "sensor_msgs/msg/Temperature", [QosProfile()])
        for i in range(124):
            clock.now_ns = i * 10 * MS
            writer.write("/rig/temp", fake_temperature_cdr(float(i)), T0 + i * 10 * MS, sequence=i)
        recovered = stream_messages(snapshot(writer))
        meta = read_metadata(writer.path)
        assert meta.message_count == len(recovered) < 124
        assert meta.end_time_ns == recovered[-1].log_time
        writer.flush()
        assert read_metadata(writer.path).message_count == 124


def test_bag_reader_recover_reads_the_open_bag(live, tmp_path):
    writer, written = live
    copy = tmp_path / "copy"
    copy.mkdir()
    (copy / writer.file_name).write_bytes(snapshot(writer))
    (copy / "metadata.yaml").write_bytes((writer.path / "metadata.yaml").read_bytes())
    with BagReader(copy, recover=True) as bag:
        got = [(m.topic, m.log_time_ns, m.sequence) for m in bag.messages()]
        assert got == written[:len(got)] and len(got) == len(stream_messages(snapshot(writer)))
        assert bag.topics["/clock"].message_count == sum(1 for t in got if t[0] == "/clock")
        assert bag.recovery_notes


def test_first_message_of_each_topic_is_flushed_at_once(tmp_path, fake_temperature_cdr):
    with BagWriter(tmp_path / "b", flush_period_ns=10 * S, monotonic_ns=FakeClock()) as writer:
        writer.add_topic("/a", "sensor_msgs/msg/Temperature")
        writer.add_topic("/b", "sensor_msgs/msg/Temperature")
        writer.write("/a", fake_temperature_cdr(1.0), T0)
        assert [m.log_time for m in stream_messages(snapshot(writer))] == [T0]
        writer.write("/a", fake_temperature_cdr(2.0), T0 + 1)  # within the period: buffered
        assert len(stream_messages(snapshot(writer))) == 1
        writer.write("/b", fake_temperature_cdr(3.0), T0 + 2)  # first on /b: flushed
        assert len(stream_messages(snapshot(writer))) == 3
        writer.write("/b", fake_temperature_cdr(4.0), T0 + 3)
        writer.flush()
        assert len(stream_messages(snapshot(writer))) == 4


def test_provisional_metadata_exists_from_the_start(tmp_path):
    writer = BagWriter(tmp_path / "fresh")
    try:
        meta = read_metadata(tmp_path / "fresh")
        assert meta.message_count == 0 and meta.relative_file_paths == ("fresh_0.mcap",)
        writer.add_topic("/a", "sensor_msgs/msg/Temperature")
        assert [t.name for t in read_metadata(tmp_path / "fresh").topics] == ["/a"]
    finally:
        writer.close()
    assert read_metadata(tmp_path / "fresh").topics[0].type == "sensor_msgs/msg/Temperature"


def test_killed_writer_leaves_a_recoverable_bag(tmp_path, fake_temperature_cdr):
    """Abandon a writer without close() (as SIGKILL would) and read what it left."""
    clock = FakeClock()
    writer = BagWriter(tmp_path / "k", flush_period_ns=PERIOD, monotonic_ns=clock)
    writer.add_topic("/a", "sensor_msgs/msg/Temperature")
    for i in range(50):
        clock.now_ns = i * 20 * MS
        writer.write("/a", fake_temperature_cdr(float(i)), T0 + i * 20 * MS, sequence=i)
    path = Path(writer.path)
    with pytest.raises(Exception, match="truncated"):
        BagReader(path)
    with BagReader(path, recover=True) as bag:
        sequences = [m.sequence for m in bag.messages()]
    assert sequences == list(range(len(sequences))) and len(sequences) >= 45
    writer.close()


def test_log_time_pace_does_not_flush(tmp_path, fake_temperature_cdr):
    """Sim time at any pace: an hour of log time per message, no wall time, no flush."""
    with BagWriter(tmp_path / "b", flush_period_ns=PERIOD, monotonic_ns=FakeClock()) as writer:
        writer.add_topic("/a", "sensor_msgs/msg/Temperature")
        for i in range(20):
            writer.write("/a", fake_temperature_cdr(float(i)), T0 + i * 3600 * S)
        assert len(stream_messages(snapshot(writer))) == 1  # the topic's first, flushed at once


def test_burst_then_silence_is_flushed_by_the_timer(tmp_path, fake_temperature_cdr):
    clock = FakeClock()
    with BagWriter(tmp_path / "b", flush_period_ns=PERIOD, monotonic_ns=clock) as writer:
        writer.add_topic("/a", "sensor_msgs/msg/Temperature")
        for i in range(30):
            writer.write("/a", fake_temperature_cdr(float(i)), T0 + i * MS)
        assert len(stream_messages(snapshot(writer))) == 1
        clock.now_ns = PERIOD - 1
        assert not writer.flush_if_due()
        clock.now_ns = PERIOD
        assert writer.flush_if_due()
        assert len(stream_messages(snapshot(writer))) == 30
        clock.now_ns = 5 * PERIOD
        assert not writer.flush_if_due()  # nothing pending: no empty rewrite
        assert writer.max_unflushed_age_ns == PERIOD  # the burst's first message waited a period


def test_flushed_tail_chunk_grows_to_the_chunk_size(tmp_path):
    """A flush every 10 messages does not cut chunks: they end near chunk_size."""
    clock = FakeClock()
    chunk_size = 64 * 1024
    payload = b"\x00\x01\x00\x00" + bytes(996)  # 1000-byte CDR blob
    with BagWriter(tmp_path / "b", flush_period_ns=PERIOD, chunk_size=chunk_size,
                   monotonic_ns=clock) as writer:
        writer.add_topic("/a", "std_msgs/msg/ByteMultiArray")
        for i in range(1000):
            clock.now_ns = (i // 10) * PERIOD
            writer.write("/a", payload, T0 + i * MS, sequence=i)
    with BagReader(tmp_path / "b") as bag:
        assert [m.sequence for m in bag.messages()] == list(range(1000))
    from mcap.reader import make_reader
    with open(tmp_path / "b" / "b_0.mcap", "rb") as f:
        chunks = make_reader(f).get_summary().chunk_indexes
    sizes = [c.uncompressed_size for c in chunks]
    # 1000 messages of 1031 record bytes (31-byte head + 1000) in chunks of at most 64 KiB:
    # 63 records (64 953 bytes) per chunk, 16 chunks (15 full, then 55 records)
    assert len(chunks) == 16
    assert sizes[:-1] == [63 * 1031] * 15 and sizes[-1] == 55 * 1031


class RecordingStream(io.BytesIO):
    """A file that remembers every write as (offset, bytes), to replay a crash at any point."""

    def __init__(self) -> None:
        super().__init__()
        self.writes: list[tuple[int, bytes]] = []

    def write(self, data) -> int:
        self.writes.append((self.tell(), bytes(data)))
        return super().write(data)

    def writelines(self, lines) -> None:
        for line in lines:
            self.write(line)

    def state_after(self, n_writes: int, extra_bytes: int) -> bytes:
        """The file after the first n_writes writes and extra_bytes of the next one."""
        image = bytearray()
        replay = self.writes[:n_writes]
        if extra_bytes and n_writes < len(self.writes):
            offset, data = self.writes[n_writes]
            replay = replay + [(offset, data[:extra_bytes])]
        for offset, data in replay:
            if len(image) < offset:
                image.extend(bytes(offset - len(image)))
            image[offset:offset + len(data)] = data
        return bytes(image)


def test_a_kill_during_a_tail_rewrite_keeps_every_message_flushed_before():
    """Cut the extension of the provisional tail chunk after every write and inside each write
    of message records: the messages of the previous flush are always readable (mcap's
    StreamReader). The 49-byte patch of the chunk head is one write, cut only before or after."""
    from tbm_rig_ros.bag._mcapwriter import LeanWriter
    stream = RecordingStream()
    writer = LeanWriter(stream, chunk_size=1 << 20)
    writer.start(profile="ros2")
    schema = writer.register_schema("std_msgs/msg/ByteMultiArray", "ros2msg", b"uint8[] data")
    channel = writer.register_channel("/a", "cdr", schema)
    for i in range(5):
        writer.add_message(channel, T0 + i, bytes([i]) * 40, T0 + i, i)
    writer.flush()
    flushed_writes = len(stream.writes)
    for i in range(5, 9):
        writer.add_message(channel, T0 + i, bytes([i]) * 40, T0 + i, i)
    writer.flush()
    cuts = 0
    for n in range(flushed_writes, len(stream.writes)):
        offset, data = stream.writes[n]
        is_head_patch = offset < stream.writes[flushed_writes][0]  # the only write not at the end
        for extra in range(1 if is_head_patch else len(data)):
            sequences = [m.sequence for m in stream_messages(stream.state_after(n, extra))]
            assert sequences[:5] == [0, 1, 2, 3, 4], (n, extra, sequences)
            assert sequences == list(range(len(sequences)))
            cuts += 1
    assert [m.sequence for m in stream_messages(stream.getvalue())] == list(range(9))
    assert cuts > 100

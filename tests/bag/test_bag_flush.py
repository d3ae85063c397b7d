"""What is on disk while a bag is still open: everything up to the last flush."""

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
    """An open writer with 1.23 s of messages (every 10 ms, plus /clock every 50 ms)."""
    writer = BagWriter(tmp_path / "live", flush_period_ns=PERIOD)
    writer.add_topic("/rig/temp", "sensor_msgs/msg/Temperature", [QosProfile()])
    writer.add_topic("/clock", "rosgraph_msgs/msg/Clock", [QosProfile()])
    written = []
    for i in range(124):
        log = T0 + i * 10 * MS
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
    with BagWriter(tmp_path / "b", flush_period_ns=PERIOD) as writer:
        writer.add_topic("/rig/temp", "sensor_msgs/msg/Temperature", [QosProfile()])
        for i in range(124):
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
    with BagWriter(tmp_path / "b", flush_period_ns=10 * S) as writer:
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
    writer = BagWriter(tmp_path / "k", flush_period_ns=PERIOD)
    writer.add_topic("/a", "sensor_msgs/msg/Temperature")
    for i in range(50):
        writer.write("/a", fake_temperature_cdr(float(i)), T0 + i * 20 * MS, sequence=i)
    path = Path(writer.path)
    with pytest.raises(Exception, match="truncated"):
        BagReader(path)
    with BagReader(path, recover=True) as bag:
        sequences = [m.sequence for m in bag.messages()]
    assert sequences == list(range(len(sequences))) and len(sequences) >= 45
    writer.close()

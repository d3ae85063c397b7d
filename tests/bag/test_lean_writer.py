"""The lean MCAP writer read back by the mcap library itself (CRCs validated, indexes used)."""

import io

import pytest
from mcap.reader import NonSeekingReader, SeekingReader
from mcap.stream_reader import StreamReader

from tbm_rig_ros.bag._mcapwriter import LeanWriter


def _write(compression: str, chunk_size: int = 200) -> bytes:
    stream = io.BytesIO()
    w = LeanWriter(stream, chunk_size=chunk_size, compression=compression)
    w.start(profile="ros2", library="test")
    a = w.register_channel("/a", "cdr", w.register_schema("pkg/msg/A", "ros2msg", b"int32 x"))
    b = w.register_channel("/b", "cdr", w.register_schema("pkg/msg/B", "ros2msg", b"int8 y"),
                           {"offered_qos_profiles": ""})
    for i in range(30):
        w.add_message(a if i % 3 else b, 1000 + i, bytes([i]) * (i + 1), 500 + i, i)
        if i == 17:
            w.flush()
    w.add_metadata("rosbag2", {"serialized_metadata": "x: 1"})
    w.finish()
    return stream.getvalue()


@pytest.mark.parametrize("compression", ["", "zstd", "lz4"])
def test_mcap_reads_every_message_with_its_fields(compression):
    data = _write(compression)
    messages = list(NonSeekingReader(io.BytesIO(data), validate_crcs=True).iter_messages())
    assert len(messages) == 30
    for i, (schema, channel, message) in enumerate(messages):
        assert channel.topic == ("/a" if i % 3 else "/b")
        assert schema.name == ("pkg/msg/A" if i % 3 else "pkg/msg/B")
        assert (message.log_time, message.publish_time, message.sequence) == (1000 + i, 500 + i, i)
        assert message.data == bytes([i]) * (i + 1)


def test_summary_statistics_and_indexes():
    data = _write("")
    reader = SeekingReader(io.BytesIO(data), validate_crcs=True)
    summary = reader.get_summary()
    stats = summary.statistics
    assert (stats.message_count, stats.schema_count, stats.channel_count) == (30, 2, 2)
    assert (stats.message_start_time, stats.message_end_time) == (1000, 1029)
    assert dict(stats.channel_message_counts) == {1: 20, 2: 10}
    assert stats.chunk_count == len(summary.chunk_indexes) > 3
    assert stats.metadata_count == 1
    # index-driven reads: one topic, a time window
    assert [m.log_time for _, _, m in reader.iter_messages(topics=["/b"])] == list(range(1000, 1030, 3))
    assert len(list(reader.iter_messages(start_time=1010, end_time=1020))) == 10
    assert [m.name for m in reader.iter_metadata()] == ["rosbag2"]


def test_stream_reader_validates_chunk_crcs():
    records = list(StreamReader(io.BytesIO(_write("zstd")), validate_crcs=True).records)
    assert sum(type(r).__name__ == "Message" for r in records) == 30

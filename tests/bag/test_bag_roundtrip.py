"""Real messages (serialized by rclpy) written by BagWriter, read back by three readers:
ours (BagReader + CdrLayout), rosbags (AnyReader, types only from the bag) and mcap_ros2."""

from __future__ import annotations

from pathlib import Path
from typing import NamedTuple

import numpy as np
import pytest

from rclpy import serialization  # noqa: E402
from rosgraph_msgs.msg import Clock  # noqa: E402
from sensor_msgs.msg import Temperature  # noqa: E402
from tbm_rig_msgs.msg import AccelBlock  # noqa: E402

from mcap.reader import make_reader  # noqa: E402
from mcap_ros2.decoder import DecoderFactory  # noqa: E402
from rosbags.highlevel import AnyReader  # noqa: E402
from rosbags.rosbag2 import Reader as Rosbag2Reader  # noqa: E402

from tbm_rig_ros.bag import (  # noqa: E402
    BagReader,
    BagWriter,
    CdrLayout,
    QosProfile,
    type_hash,
    typestore_from_bag,
)

S = 1_000_000_000
MS = 1_000_000
T0 = 1_700_000_000 * S
ACCEL, TEMP, CLOCK = "/rig/accel/seat_x", "/rig/thermo/body", "/clock"
TYPES = {ACCEL: "tbm_rig_msgs/msg/AccelBlock", TEMP: "sensor_msgs/msg/Temperature",
         CLOCK: "rosgraph_msgs/msg/Clock"}
QOS = {ACCEL: QosProfile(reliability="best_effort", depth=50),
       TEMP: QosProfile(), CLOCK: QosProfile(durability="transient_local", depth=1)}


class Sent(NamedTuple):
    """One message as written."""

    topic: str
    log_time_ns: int
    publish_time_ns: int
    sequence: int
    message: object
    data: bytes


def accel(k: int) -> AccelBlock:
    msg = AccelBlock()
    msg.header.stamp.sec, msg.header.stamp.nanosec = 1_700_000_000 + k, 250_000_000
    msg.header.frame_id = "cutter_seat"
    msg.sequence = 1000 + k
    msg.sensor_id = "dh5980_x"
    msg.sample_rate_hz = 25_600.0
    msg.samples_mps2 = (np.arange(64, dtype=np.float32) * 0.5 + k).tolist()
    return msg


def temperature(k: int) -> Temperature:
    msg = Temperature()
    msg.header.stamp.sec, msg.header.stamp.nanosec = 1_700_000_000 + k, 7
    msg.header.frame_id = "cutter_body"
    msg.temperature, msg.variance = 40.0 + 0.25 * k, 0.01
    return msg


def clock(k: int) -> Clock:
    msg = Clock()
    msg.clock.sec, msg.clock.nanosec = 100 + k, 123_456_789
    return msg


def plan() -> list[Sent]:
    """18 messages in write order; the last clock message arrives late (earlier log time)."""
    sent = []
    for k in range(6):
        base = T0 + k * 100 * MS
        for topic, factory, dt in ((ACCEL, accel, 0), (TEMP, temperature, 3 * MS),
                                   (CLOCK, clock, 5 * MS)):
            log = base + dt if not (topic == CLOCK and k == 5) else T0 + 150 * MS
            msg = factory(k)
            sent.append(Sent(topic, log, log - 2 * MS, 7 * k + 1,
                             msg, serialization.serialize_message(msg)))
    return sent


@pytest.fixture()
def recorded(tmp_path) -> tuple[Path, list[Sent]]:
    sent = plan()
    path = tmp_path / "run_42"
    with BagWriter(path, custom_data={"program": "ramp"}, chunk_size=600) as bag:
        for topic, type_name in TYPES.items():
            bag.add_topic(topic, type_name, [QOS[topic]])
        for item in sent:
            bag.write(item.topic, item.data, item.log_time_ns, item.publish_time_ns, item.sequence)
    return path, sorted(sent, key=lambda s: s.log_time_ns)  # stable: file order on ties


def check_accel(actual, expected: AccelBlock) -> None:
    assert (actual.header.stamp.sec, actual.header.stamp.nanosec) == \
        (expected.header.stamp.sec, expected.header.stamp.nanosec)
    assert actual.header.frame_id == expected.header.frame_id
    assert (actual.sequence, actual.sensor_id) == (expected.sequence, expected.sensor_id)
    assert actual.sample_rate_hz == expected.sample_rate_hz
    assert np.array_equal(np.asarray(actual.samples_mps2, dtype=np.float32),
                          np.asarray(expected.samples_mps2, dtype=np.float32))


def test_our_reader_and_cdr_layout(recorded):
    path, sent = recorded
    with BagReader(path) as bag:
        got = list(bag.messages())
        assert [(m.topic, m.log_time_ns, m.publish_time_ns, m.sequence, m.data) for m in got] \
            == [(s.topic, s.log_time_ns, s.publish_time_ns, s.sequence, s.data) for s in sent]
        assert {t: i.message_count for t, i in bag.topics.items()} == {t: 6 for t in TYPES}
        assert {t: i.type for t, i in bag.topics.items()} == TYPES
        assert bag.topics[ACCEL].offered_qos_profiles == (QOS[ACCEL],)
        assert bag.topics[TEMP].type_description_hash == type_hash(TYPES[TEMP])
        assert bag.metadata.message_count == 18 and bag.metadata.custom_data == {"program": "ramp"}
        assert bag.metadata.starting_time_ns == sent[0].log_time_ns
        assert bag.metadata.end_time_ns == sent[-1].log_time_ns
        assert [m.sequence for m in bag.messages([CLOCK])] == [1, 8, 36, 15, 22, 29]
        assert bag.schema(ACCEL).startswith("# One block of samples")
        layouts = {t: CdrLayout.of_type(i.type, bag.schema(t)) for t, i in bag.topics.items()}
        for raw, item in zip(got, sent):
            decode_with_cdr_layout(layouts[raw.topic], raw, item)


def decode_with_cdr_layout(layout: CdrLayout, raw, item: Sent) -> None:
    reading = layout.read(raw.data)
    assert reading is not None  # the payload fits its layout, at most padding left over
    value = reading.value
    if raw.topic == ACCEL:
        expected = item.message
        assert (value("header.stamp.sec"), value("header.stamp.nanosec")) == \
            (expected.header.stamp.sec, expected.header.stamp.nanosec)
        assert value("header.frame_id") == "cutter_seat"
        assert (value("sequence"), value("sensor_id")) == (expected.sequence, "dh5980_x")
        assert value("sample_rate_hz") == 25_600.0
        samples = value("samples_mps2")
        assert samples.dtype == np.float32 and not samples.flags.writeable
        assert np.array_equal(samples, np.asarray(expected.samples_mps2, dtype=np.float32))
    elif raw.topic == TEMP:
        assert value("header.frame_id") == "cutter_body" and value("header.stamp.nanosec") == 7
        assert (value("temperature"), value("variance")) == \
            (item.message.temperature, item.message.variance)
    else:
        assert (value("clock.sec"), value("clock.nanosec")) == (item.message.clock.sec, 123_456_789)


def test_rosbags_anyreader_with_types_only_from_the_bag(recorded):
    path, sent = recorded
    with BagReader(path) as bag:
        store = typestore_from_bag(bag)
    with AnyReader([path], default_typestore=store) as reader:  # also checks RIHS01 hashes
        assert {c.topic: (c.msgtype, c.msgcount) for c in reader.connections} == \
            {t: (TYPES[t], 6) for t in TYPES}
        assert reader.message_count == 18
        assert reader.start_time == sent[0].log_time_ns
        assert reader.end_time == sent[-1].log_time_ns + 1
        got = list(reader.messages())
        assert [(c.topic, t) for c, t, _ in got] == [(s.topic, s.log_time_ns) for s in sent]
        for (connection, _, raw), item in zip(got, sent):
            message = reader.deserialize(raw, connection.msgtype)
            assert bytes(raw) == item.data
            compare_deserialized(connection.topic, message, item.message)
            compare_deserialized(connection.topic, store.deserialize_cdr(raw, connection.msgtype),
                                 item.message)


def compare_deserialized(topic: str, actual, expected) -> None:
    if topic == ACCEL:
        check_accel(actual, expected)
    elif topic == TEMP:
        assert (actual.temperature, actual.variance, actual.header.frame_id) == \
            (expected.temperature, expected.variance, expected.header.frame_id)
    else:
        assert (actual.clock.sec, actual.clock.nanosec) == \
            (expected.clock.sec, expected.clock.nanosec)


def test_rosbags_reads_metadata_and_qos(recorded):
    path, _ = recorded
    with Rosbag2Reader(path) as reader:
        assert reader.message_count == 18 and reader.ros_distro == "jazzy"
        assert reader.storage.metadata.custom == {"program": "ramp"}
        qos = {c.topic: c.ext.offered_qos_profiles[0] for c in reader.connections}
        assert qos[ACCEL].reliability.name == "BEST_EFFORT" and qos[ACCEL].depth == 50
        assert qos[CLOCK].durability.name == "TRANSIENT_LOCAL"
        assert qos[TEMP].deadline == (9223372036, 854775807)
        assert all(c.msgdef.data for c in reader.connections)


def test_mcap_ros2_decoder(recorded):
    path, sent = recorded
    with (path / "run_42_0.mcap").open("rb") as stream:
        reader = make_reader(stream, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == "ros2"
        summary = reader.get_summary()
        assert {s.name: s.encoding for s in summary.schemas.values()} == \
            {t: "ros2msg" for t in TYPES.values()}
        channels = {c.topic: c for c in summary.channels.values()}
        assert {t: c.message_encoding for t, c in channels.items()} == {t: "cdr" for t in TYPES}
        assert channels[TEMP].metadata["topic_type_hash"] == type_hash(TYPES[TEMP])
        assert channels[ACCEL].metadata["offered_qos_profiles"].startswith(
            "- history: keep_last\n  depth: 50\n  reliability: best_effort\n")
        assert summary.chunk_indexes and summary.statistics.message_count == 18
        got = list(reader.iter_decoded_messages(log_time_order=True))
    assert [(c.topic, m.log_time, m.publish_time, m.sequence) for _, c, m, _ in got] == \
        [(s.topic, s.log_time_ns, s.publish_time_ns, s.sequence) for s in sent]
    for (_, channel, _, decoded), item in zip(got, sent):
        compare_deserialized(channel.topic, decoded, item.message)


def test_rclpy_reads_back_identical_messages(recorded):
    path, sent = recorded
    with BagReader(path) as bag:
        for raw, item in zip(bag.messages([TEMP, CLOCK]), [s for s in sent if s.topic != ACCEL]):
            assert serialization.deserialize_message(raw.data, type(item.message)) == item.message

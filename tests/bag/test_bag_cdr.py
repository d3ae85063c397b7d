"""CdrLayout (the one CDR reader) on bytes serialized independently: by rosbags' serializer, by
rclpy, and by hand; layouts computed from message definitions."""

from __future__ import annotations

import struct

import numpy as np
import pytest
from rosbags.typesys import Stores, get_types_from_msg, get_typestore

from tbm_rig_ros.bag import BagError, CdrLayout, message_definition

ACCEL_BLOCK = "tbm_rig_msgs/msg/AccelBlock"
TYPES = {
    "t/msg/AfterByte": "uint8 flag\nfloat64 value",
    "t/msg/Floats": "uint8 flag\nfloat32[] values\nuint8 tail\nfloat64 last",
    "t/msg/Stamped": "std_msgs/Header header\nuint8 flag\nfloat64 value",
    "t/msg/Doubles": "float64[] values\nuint8 tail",
    "t/msg/Fixed": "uint8 flag\nfloat64[2] pair\nstring label\nint16 small",
}


@pytest.fixture(scope="module")
def store():
    """rosbags' Jazzy type store with the test types and AccelBlock (msg_schemas/) registered."""
    typestore = get_typestore(Stores.ROS2_JAZZY)
    for name, text in TYPES.items():
        typestore.register(get_types_from_msg(text, name))
    typestore.register(get_types_from_msg(message_definition(ACCEL_BLOCK).split("\n" + "=" * 80)[0],
                                          ACCEL_BLOCK))
    return typestore


def layout_of(name: str) -> CdrLayout:
    """The layout from the definition text, Header and Time appended as rosbag2 writes schemas."""
    header = message_definition("std_msgs/msg/Header")
    return CdrLayout.of_type(name, TYPES[name] + "\n" + "=" * 80 + "\nMSG: std_msgs/Header\n" + header)


def serialize(store, type_name: str, **fields) -> bytes:
    return bytes(store.serialize_cdr(store.types[type_name](**fields), type_name))


def header(store, sec: int, nanosec: int, frame_id: str):
    time = store.types["builtin_interfaces/msg/Time"](sec=sec, nanosec=nanosec)
    return store.types["std_msgs/msg/Header"](stamp=time, frame_id=frame_id)


def test_a_float64_after_a_uint8_is_aligned_to_eight(store):
    data = serialize(store, "t/msg/AfterByte", flag=7, value=-2.5)
    reading = layout_of("t/msg/AfterByte").read(data)
    assert reading.values == [7, -2.5]
    assert reading.starts == [4, 12]   # body offsets 0 and 8: seven bytes of padding between


@pytest.mark.parametrize("values", [[], [1.5], [0.25, -3.0, 7.0]], ids=["empty", "one", "three"])
def test_a_sequence_of_float32(store, values):
    data = serialize(store, "t/msg/Floats", flag=1, values=np.array(values, dtype=np.float32),
                     tail=9, last=6.125)
    reading = layout_of("t/msg/Floats").read(data)
    assert reading.names == ("flag", "values", "tail", "last")
    assert reading.values[0] == 1 and reading.values[2:] == [9, 6.125]
    floats = reading.value("values")
    assert floats.dtype == np.float32 and floats.tolist() == values
    assert reading.counts[1] == len(values) and reading.prefixes == [8]   # the count at body offset 4
    assert reading.starts[1] == 12                                       # float32s right after it


def test_a_sequence_is_a_read_only_view_of_the_payload(store):
    data = serialize(store, "t/msg/Floats", flag=1, values=np.arange(1000, dtype=np.float32), tail=9, last=0.0)
    floats = layout_of("t/msg/Floats").read(data).value("values")
    assert np.shares_memory(floats, np.frombuffer(data, np.uint8)) and not floats.flags.writeable


@pytest.mark.parametrize("values, tail_at", [([], 4 + 4), ([2.5], 4 + 16)], ids=["empty", "one"])
def test_float64_elements_are_aligned_only_when_there_are_some(store, values, tail_at):
    """The count sits at body 0; a float64 element would start at 8 (not 4), an empty sequence
    leaves the next field right after the count."""
    data = serialize(store, "t/msg/Doubles", values=np.array(values), tail=5)
    reading = layout_of("t/msg/Doubles").read(data)
    assert reading.value("values").tolist() == values and reading.value("tail") == 5
    assert reading.starts[1] == tail_at


@pytest.mark.parametrize("frame_id", ["", "a", "abc", "abcd", "seat_mount"])
def test_a_header_then_a_uint8_and_a_float64(store, frame_id):
    data = serialize(store, "t/msg/Stamped", header=header(store, -2, 300_000_000, frame_id),
                     flag=3, value=51_200.0)
    reading = layout_of("t/msg/Stamped").read(data)
    assert reading.names == ("header.stamp.sec", "header.stamp.nanosec", "header.frame_id", "flag", "value")
    assert reading.values == [-2, 300_000_000, frame_id, 3, 51_200.0]
    flag_at = 4 + 8 + 4 + len(frame_id) + 1                      # header, stamp, length, text, NUL
    assert reading.starts[3] == flag_at and (reading.starts[4] - 4) % 8 == 0
    assert struct.unpack_from("<d", data, reading.starts[4]) == (51_200.0,)


def test_a_fixed_array_then_a_string(store):
    data = serialize(store, "t/msg/Fixed", flag=1, pair=np.array([2.0, 3.0]), label="xy", small=-4)
    reading = layout_of("t/msg/Fixed").read(data)
    assert reading.value("pair").tolist() == [2.0, 3.0] and reading.starts[1] == 12
    assert (reading.value("label"), reading.value("small")) == ("xy", -4)


def accel_block(store, sequence: int, frame_id: str, sensor_id: str, samples: list[float]) -> bytes:
    return serialize(store, ACCEL_BLOCK, header=header(store, 12, 34, frame_id), sequence=sequence,
                     sensor_id=sensor_id, sample_rate_hz=25_600.0,
                     samples_mps2=np.array(samples, dtype=np.float32))


def test_accel_block_from_its_definition(store):
    data = accel_block(store, 2**40 + 5, "mount", "abc", [1.5, -2.25, 3.0])
    layout = CdrLayout.of_type(ACCEL_BLOCK, message_definition(ACCEL_BLOCK))
    reading = layout.read(data)
    assert reading.values[:6] == [12, 34, "mount", 2**40 + 5, "abc", 25_600.0]
    assert reading.value("samples_mps2").tolist() == [1.5, -2.25, 3.0]
    # by hand: frame_id ends at body 18, sequence at 24, sensor_id 32..40, rate 40, count 48
    assert reading.starts[3:] == [4 + 24, 4 + 36, 4 + 40, 4 + 52]


def test_columns_of_payloads_laid_out_alike(store):
    layout = CdrLayout.of_type(ACCEL_BLOCK, message_definition(ACCEL_BLOCK))
    payloads = [accel_block(store, k, "seat", "dh", [float(k), 2.0 * k]) for k in range(5)]
    rows = np.frombuffer(b"".join(payloads), np.uint8).reshape(5, -1)
    reading = layout.read(payloads[0])
    assert layout.alike(rows, reading)
    assert layout.column(rows, reading, "sequence").tolist() == [0, 1, 2, 3, 4]
    assert layout.column(rows, reading, "samples_mps2").tolist() == [[k, 2.0 * k] for k in range(5)]
    assert bytes(layout.column(rows, reading, "header.frame_id")[4]) == b"seat"


def test_strings_that_trade_lengths_are_not_alike(store):
    """Two payloads of one length whose strings trade lengths ('ab','c' and 'a','bc')."""
    layout = CdrLayout.of_type(ACCEL_BLOCK, message_definition(ACCEL_BLOCK))
    payloads = [accel_block(store, 1, "ab", "c", [1.0]), accel_block(store, 1, "a", "bc", [1.0])]
    assert len(payloads[0]) == len(payloads[1])
    rows = np.frombuffer(b"".join(payloads), np.uint8).reshape(2, -1)
    assert not layout.alike(rows, layout.read(payloads[0]))


def test_bytes_that_do_not_fit_are_refused(store):
    layout = layout_of("t/msg/Floats")
    good = serialize(store, "t/msg/Floats", flag=1, values=np.ones(3, np.float32), tail=2, last=1.0)
    big_endian = bytes(store.serialize_cdr(store.types["t/msg/Floats"](
        flag=1, values=np.ones(3, np.float32), tail=2, last=1.0), "t/msg/Floats", little_endian=False))
    assert layout.read(good) is not None
    assert layout.read(big_endian) is None
    assert layout.read(good[:-1]) is None                       # cut
    assert layout.read(good + bytes(3)) is not None             # padding to a multiple of 4
    assert layout.read(good + bytes(4)) is None                 # more than padding left over
    assert layout.read(good[:8] + struct.pack("<I", 1000) + good[12:]) is None   # count overruns


def test_a_sequence_of_messages_is_refused_naming_the_field():
    with pytest.raises(BagError, match=r"t/msg/Many\.stamps: a sequence or array of messages"):
        CdrLayout.of_type("t/msg/Many", "builtin_interfaces/Time[] stamps\n" + "=" * 80
                          + "\nMSG: builtin_interfaces/Time\nint32 sec\nuint32 nanosec\n")


def test_matches_rclpy_serialization():
    from rclpy import serialization
    from tbm_rig_msgs.msg import AccelBlock

    msg = AccelBlock()
    msg.header.stamp.sec, msg.header.stamp.nanosec = 12, 34
    msg.header.frame_id, msg.sequence, msg.sensor_id = "seat", 9, "dh5980_y"
    msg.sample_rate_hz = 51_200.0
    msg.samples_mps2 = [0.25 * i for i in range(257)]
    layout = CdrLayout.of_type(ACCEL_BLOCK, message_definition(ACCEL_BLOCK))
    reading = layout.read(serialization.serialize_message(msg))
    assert reading.values[:6] == [12, 34, "seat", 9, "dh5980_y", 51_200.0]
    assert reading.value("samples_mps2").tolist() == [0.25 * i for i in range(257)]

"""CdrReader on hand-made bytes (alignment from the end of the header) and on rclpy output."""

from __future__ import annotations

import struct

import numpy as np
import pytest

from tbm_rig_ros.bag import BagError, CdrReader

HEADER = b"\x00\x01\x00\x00"


def accel_block_bytes(samples: list[float]) -> bytes:
    """tbm_rig_msgs/AccelBlock laid out by hand; offsets are from the end of HEADER."""
    body = struct.pack("<iI", -2, 300_000_000)          # 0: stamp sec, nanosec
    body += struct.pack("<I", 6) + b"mount\x00"         # 8: frame_id, ends at 18
    body += b"\x00" * 6                                 # 18 -> 24: align uint64 to 8
    body += struct.pack("<Q", 2**40 + 5)                # 24: sequence
    body += struct.pack("<I", 4) + b"abc\x00"           # 32: sensor_id, ends at 40
    body += struct.pack("<d", 25_600.0)                 # 40: sample_rate_hz (aligned)
    body += struct.pack("<I", len(samples))             # 48: count
    body += struct.pack(f"<{len(samples)}f", *samples)  # 52: samples
    return HEADER + body


def test_hand_made_accel_block():
    data = accel_block_bytes([1.5, -2.25, 3.0])
    reader = CdrReader(data)
    assert reader.read_header() == (-2 * 1_000_000_000 + 300_000_000, "mount")
    assert reader.offset == 18
    assert reader.uint64() == 2**40 + 5  # only right if aligned relative to the body
    assert reader.string() == "abc"
    assert reader.float64() == 25_600.0
    samples = reader.float32_array()
    assert samples.tolist() == [1.5, -2.25, 3.0] and samples.dtype == np.float32
    assert reader.remaining == 0


def test_float32_array_is_a_zero_copy_view():
    data = accel_block_bytes([float(i) for i in range(1000)])
    reader = CdrReader(data)
    reader.read_header(), reader.uint64(), reader.string(), reader.float64()
    samples = reader.float32_array()
    assert np.shares_memory(samples, np.frombuffer(data, dtype=np.uint8))
    assert not samples.flags.writeable and samples[999] == 999.0


def test_small_types_and_float64_array():
    body = bytes([7, 1]) + b"\x00\x00" + struct.pack("<if", -9, 0.5)  # 0 u8, 1 bool, 4, 8
    body += b"\x00" * 4 + struct.pack("<q", -(2**40))                 # 16: int64
    body += struct.pack("<I", 2) + b"\x00" * 4                        # 24: count, pad to 32
    body += struct.pack("<2d", 1.0, 2.0) + struct.pack("<I", 0)      # 32: doubles; 48: count
    reader = CdrReader(HEADER + body)
    assert (reader.uint8(), reader.boolean(), reader.int32(), reader.float32()) == (7, True, -9, 0.5)
    assert reader.int64() == -(2**40)
    assert reader.float64_array().tolist() == [1.0, 2.0]
    assert reader.float32_array().size == 0 and reader.remaining == 0


def test_empty_string_and_zero_length_string():
    reader = CdrReader(HEADER + struct.pack("<I", 1) + b"\x00" + b"\x00" * 3 + struct.pack("<I", 0))
    assert reader.string() == "" and reader.string() == ""


@pytest.mark.parametrize("data, match", [
    (b"\x00\x01", "no encapsulation header"),
    (b"\x00\x00\x00\x00" + bytes(8), "unsupported CDR encapsulation 0000"),
])
def test_bad_headers(data, match):
    with pytest.raises(BagError, match=match):
        CdrReader(data)


def test_reading_past_the_end():
    with pytest.raises(BagError, match="too short"):
        CdrReader(HEADER + b"\x01\x00").uint32()
    with pytest.raises(BagError, match="string of 100 bytes"):
        CdrReader(HEADER + struct.pack("<I", 100) + b"abc").string()
    with pytest.raises(BagError, match="array of 1000"):
        CdrReader(HEADER + struct.pack("<I", 1000) + bytes(16)).float32_array()


def test_matches_rclpy_serialization():
    from rclpy import serialization
    from rosgraph_msgs.msg import Clock
    from sensor_msgs.msg import Temperature

    from tbm_rig_msgs.msg import AccelBlock

    msg = AccelBlock()
    msg.header.stamp.sec, msg.header.stamp.nanosec = 12, 34
    msg.header.frame_id, msg.sequence, msg.sensor_id = "seat", 9, "dh5980_y"
    msg.sample_rate_hz = 51_200.0
    msg.samples_mps2 = [0.25 * i for i in range(257)]
    reader = CdrReader(serialization.serialize_message(msg))
    assert reader.read_header() == (12_000_000_034, "seat")
    assert (reader.uint64(), reader.string(), reader.float64()) == (9, "dh5980_y", 51_200.0)
    assert reader.float32_array().tolist() == [0.25 * i for i in range(257)]

    temp = Temperature(temperature=61.5, variance=0.5)
    temp.header.frame_id = "body"
    reader = CdrReader(serialization.serialize_message(temp))
    assert reader.read_header() == (0, "body") and (reader.float64(), reader.float64()) == (61.5, 0.5)

    tick = Clock()
    tick.clock.sec, tick.clock.nanosec = 5, 6
    reader = CdrReader(serialization.serialize_message(tick))
    assert (reader.int32(), reader.uint32()) == (5, 6)

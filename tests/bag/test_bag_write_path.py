"""The fast CRC and the packed MessageIndex give exactly what the slow standard ones give; write_many is write each."""

import os
import zlib

from mcap.data_stream import RecordBuilder
from mcap.records import MessageIndex

from tbm_rig_ros.bag._crc import crc32
from tbm_rig_ros.bag._mcapwriter import message_index_record


def test_crc32_check_value():
    # CRC-32/ISO-HDLC check value of "123456789" (the catalogue of parametrised CRC algorithms)
    assert crc32(b"123456789") == 0xCBF43926


def test_crc32_equals_zlib_incrementally():
    for size in (0, 1, 33, 4_044, 40_044, 1 << 20):
        data = os.urandom(size)
        assert crc32(data) == zlib.crc32(data)
        assert crc32(data, 0xDEADBEEF) == zlib.crc32(data, 0xDEADBEEF)
        head, tail = data[: size // 3], data[size // 3:]
        assert crc32(tail, crc32(head)) == zlib.crc32(data)


def test_message_index_record_equals_mcaps():
    for records in ([], [(5, 0)], [(10 ** 18 + i, 27 * i) for i in range(1000)]):
        builder = RecordBuilder()
        MessageIndex(channel_id=7, records=records).write(builder)
        assert message_index_record(7, records) == builder.end()


def test_write_many_is_write_each_and_a_failure_says_how_many_went_in(tmp_path):
    from tbm_rig_ros.bag import BagReader, BagWriter, PartialWrite
    import pytest
    messages = [(bytes([0, 1, 0, 0, i]), 1_000 + i, 900 + i, i) for i in range(5)]
    with BagWriter(tmp_path / "many") as many, BagWriter(tmp_path / "each") as each:
        for bag in (many, each):
            bag.add_topic("/t", "std_msgs/msg/String")
        assert many.write_many("/t", messages) == 5
        for m in messages:
            each.write("/t", *m)
        bad = [(b"\0\1\0\0y", 2_000, 2_000, 9), (b"\0\1\0\0x", -1, 0, 0), messages[1]]
        with pytest.raises(PartialWrite, match="log_time_ns must be an int") as caught:
            many.write_many("/t", bad)
        assert caught.value.written == 1
    with BagReader(tmp_path / "many") as a, BagReader(tmp_path / "each") as b:
        got = list(a.messages())
        assert got[:5] == list(b.messages()) and len(got) == 6 and got[5].log_time_ns == 2_000

"""The fast CRC and the packed MessageIndex give exactly what the slow standard ones give."""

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

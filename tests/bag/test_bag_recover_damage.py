"""recover keeps everything that survived: one damaged chunk costs only that chunk's messages.

Expected sets are computed from the undamaged file with mcap's own reader (its chunk index
and chunks), independently of the recovery code. Tail states of a writer killed while
growing its last chunk are built by hand (struct and mcap record classes).
"""

from __future__ import annotations

import shutil
import struct
import zlib
from pathlib import Path

import pytest
from mcap.data_stream import ReadDataStream, RecordBuilder
from mcap.reader import make_reader
from mcap.records import Channel, Chunk, Header, Message, MessageIndex, Schema
from mcap.stream_reader import breakup_chunk
from mcap.writer import CompressionType, Writer

from tbm_rig_ros.cli import bag as cli_bag
from tbm_rig_ros.bag import (
    BagReader,
    BagWriter,
    QosProfile,
    message_definition,
    read_metadata,
    recover_bag,
    type_hash,
)
from tbm_rig_ros.bag.qos import dump_qos_profiles

S = 1_000_000_000
MS = 1_000_000
T0 = 1_700_000_000 * S
SAMPLE = Path(__file__).resolve().parents[2] / "bags" / "sample" / "bag"
TEMPERATURE = "sensor_msgs/msg/Temperature"
TOPICS = {"/rig/temp": TEMPERATURE, "/clock": "rosgraph_msgs/msg/Clock",
          "/rig/temp2": TEMPERATURE}
MAGIC = b"\x89MCAP0\r\n"


def clock_cdr(i: int) -> bytes:
    return b"\x00\x01\x00\x00" + struct.pack("<iI", i, 0)


def write_bag(path: Path, fake_temperature_cdr, compression: str = "none") -> Path:
    """Three topics, 60 messages each, in chunks of a few hundred bytes."""
    with BagWriter(path, chunk_size=500, compression=compression) as bag:
        for topic, type_name in TOPICS.items():
            bag.add_topic(topic, type_name, [QosProfile(depth=3)])
        for i in range(60):
            bag.write("/rig/temp", fake_temperature_cdr(20.0 + i), T0 + i * 10 * MS, sequence=i)
            bag.write("/clock", clock_cdr(i), T0 + i * 10 * MS + 1, sequence=i)
            bag.write("/rig/temp2", fake_temperature_cdr(-i), T0 + i * 10 * MS + 2, sequence=i)
    return path


def chunk_layout(file: Path) -> list[tuple[int, int, set[tuple]]]:
    """(chunk offset, chunk record length, its messages as (topic, log time, sequence))."""
    with file.open("rb") as stream:
        reader = make_reader(stream)
        summary = reader.get_summary()
        topics = {cid: c.topic for cid, c in summary.channels.items()}
        layout = []
        for index in summary.chunk_indexes:
            chunk = _chunk_at(stream, index.chunk_start_offset)
            keys = {(topics[m.channel_id], m.log_time, m.sequence)
                    for m in breakup_chunk(chunk) if isinstance(m, Message)}
            layout.append((index.chunk_start_offset, index.chunk_length, keys))
    return layout


def read_keys(path: Path) -> list[tuple]:
    with BagReader(path) as bag:
        return [(m.topic, m.log_time_ns, m.sequence) for m in bag.messages()]


def flip(file: Path, offset: int, mask: int = 0xFF) -> None:
    data = bytearray(file.read_bytes())
    data[offset] ^= mask
    file.write_bytes(bytes(data))


CHUNK_HEAD = 9 + 8 + 8 + 8 + 4 + 4  # opcode, length, start, end, size, crc, name length


def damage_chunk(file: Path, offset: int, length: int, kind: str) -> None:
    """Damage one chunk record: a payload byte, its CRC, its length(s)."""
    data = bytearray(file.read_bytes())
    name_length = struct.unpack_from("<I", data, offset + CHUNK_HEAD - 4)[0]
    records_length_at = offset + CHUNK_HEAD + name_length
    if kind == "payload":
        data[offset + length - 5] ^= 0x5A
    elif kind == "crc":
        data[offset + 9 + 24] ^= 0x01
    elif kind == "record length":
        data[offset + 1 + 6] ^= 0x40  # far past the end of the file
    elif kind == "both lengths":
        struct.pack_into("<Q", data, offset + 1, length - 9 - 7)
        struct.pack_into("<Q", data, records_length_at, length - CHUNK_HEAD - name_length - 15)
    file.write_bytes(bytes(data))


@pytest.mark.parametrize("kind", ["payload", "crc", "record length", "both lengths"])
@pytest.mark.parametrize("which", ["first", "middle", "last"])
def test_a_damaged_chunk_costs_only_its_messages(tmp_path, fake_temperature_cdr, which, kind):
    path = write_bag(tmp_path / "b", fake_temperature_cdr)
    file = path / "b_0.mcap"
    everything = read_keys(path)
    layout = chunk_layout(file)
    assert len(layout) >= 10
    offset, length, keys = layout[{"first": 0, "middle": len(layout) // 2, "last": -1}[which]]
    damage_chunk(file, offset, length, kind)
    report = recover_bag(path)
    lost = set() if kind == "record length" else keys  # its records' length still reads it
    assert read_keys(path) == [k for k in everything if k not in lost]
    (entry,) = report.files
    assert entry.rebuilt and entry.messages_recovered == len(everything) - len(lost)
    assert any(f"chunk at byte {offset}" in note for note in entry.notes), entry.notes


@pytest.mark.parametrize("which", ["first", "middle", "last"])
def test_a_chunk_that_does_not_decompress_costs_only_its_messages(tmp_path, fake_temperature_cdr,
                                                                   which):
    path = write_bag(tmp_path / "z", fake_temperature_cdr, compression="zstd")
    file = path / "z_0.mcap"
    everything = read_keys(path)
    layout = chunk_layout(file)
    offset, length, keys = layout[{"first": 0, "middle": len(layout) // 2, "last": -1}[which]]
    flip(file, offset + CHUNK_HEAD + 4 + 8 + 2)  # the zstd frame's header
    report = recover_bag(path)
    assert read_keys(path) == [k for k in everything if k not in keys]
    assert any("zstd" in note or "CRC" in note for note in report.files[0].notes)


@pytest.mark.parametrize("which", ["first", "middle", "last"])
def test_damaged_chunk_of_a_killed_writer(tmp_path, fake_temperature_cdr, which):
    """No summary (cut after the last chunk): Schema/Channel records from the data section."""
    path = write_bag(tmp_path / "k", fake_temperature_cdr)
    file = path / "k_0.mcap"
    everything = read_keys(path)
    layout = chunk_layout(file)
    offset, length, keys = layout[{"first": 0, "middle": len(layout) // 2, "last": -1}[which]]
    file.write_bytes(file.read_bytes()[:layout[-1][0] + layout[-1][1]])
    damage_chunk(file, offset, length, "payload")
    report = recover_bag(path)
    assert read_keys(path) == [k for k in everything if k not in keys]
    assert "records used: 5 from data section" in report.files[0].describe()  # 2 + 3


def mcap_writer_bag(path: Path, fake_temperature_cdr) -> Path:
    """The layout of mcap's Writer and rosbag2: Schema/Channel records inside the first chunk."""
    bag = write_bag(path.with_name(path.name + "_lean"), fake_temperature_cdr)
    path.mkdir()
    shutil.copy(bag / "metadata.yaml", path / "metadata.yaml")
    with BagReader(bag) as source, (path / f"{bag.name}_0.mcap").open("wb") as stream:
        writer = Writer(stream, chunk_size=500, compression=CompressionType.NONE)
        writer.start(profile="ros2", library="test")
        ids = {}
        for topic, info in source.topics.items():
            schema = writer.register_schema(info.type, "ros2msg", source.schema(topic).encode())
            ids[topic] = writer.register_channel(topic, "cdr", schema, {
                "offered_qos_profiles": dump_qos_profiles(info.offered_qos_profiles),
                "topic_type_hash": info.type_description_hash})
        for m in source.messages():
            writer.add_message(ids[m.topic], m.log_time_ns, m.data, m.publish_time_ns, m.sequence)
        writer.finish()
    shutil.rmtree(bag)
    return path


@pytest.mark.parametrize("summary", [True, False])
def test_first_chunk_holding_the_records_is_damaged(tmp_path, fake_temperature_cdr, summary):
    """With the summary its copies are used; without it, metadata.yaml's topics and the
    installed definitions stand in (channel ids by position, checked by decoding)."""
    path = mcap_writer_bag(tmp_path / "w", fake_temperature_cdr)
    file = next(path.glob("*.mcap"))
    everything = read_keys(path)
    layout = chunk_layout(file)
    with file.open("rb") as stream:
        first = next(r for r in breakup_chunk(_chunk_at(stream, layout[0][0]))
                     if not isinstance(r, Message))
    assert isinstance(first, (Schema, Channel))  # the records are in the first chunk
    if not summary:
        file.write_bytes(file.read_bytes()[:layout[-1][0] + layout[-1][1]])
    damage_chunk(file, layout[0][0], layout[0][1], "payload")
    report = recover_bag(path)
    assert read_keys(path) == [k for k in everything if k not in layout[0][2]]
    text = report.describe()
    assert ("6 from summary" if summary else "5 from metadata.yaml") in text, text
    with BagReader(path) as bag:
        assert bag.topics["/rig/temp"].offered_qos_profiles[0].depth == 3
        assert bag.topics["/clock"].type_description_hash == type_hash("rosgraph_msgs/msg/Clock")


def _chunk_at(stream, offset: int) -> Chunk:
    stream.seek(offset + 9)
    return Chunk.read(ReadDataStream(stream))


def test_sample_bag_with_a_damaged_first_chunk(tmp_path, capsys):
    """The realistic case of the issue: the sample bag (mcap's Writer layout)."""
    path = tmp_path / "bag"
    shutil.copytree(SAMPLE, path)
    file = path / "bag_0.mcap"
    everything = read_keys(path)
    layout = chunk_layout(file)
    damage_chunk(file, layout[0][0], layout[0][1], "payload")
    assert cli_bag.main(["recover", str(path)]) == 0
    out = capsys.readouterr().out
    kept = read_keys(path)
    assert kept == [k for k in everything if k not in layout[0][2]]
    assert "13 from summary" in out and "fails its CRC" in out
    print(f"sample bag, first chunk damaged: {len(kept)} of {len(everything)} messages kept "
          f"({len(kept) / len(everything):.2%})")


def test_sample_bag_cut_short_with_a_damaged_first_chunk(tmp_path):
    """No summary either: the data section's Schema/Channel records name every channel. (Today's
    recorder writes them before the first chunk; in the sample recorded before issue 25 they were
    inside the damaged first chunk and metadata.yaml stood in, as in
    test_first_chunk_holding_the_records_is_damaged.)"""
    path = tmp_path / "bag"
    shutil.copytree(SAMPLE, path)
    file = path / "bag_0.mcap"
    everything = read_keys(path)
    layout = chunk_layout(file)
    middle = len(layout) // 2   # chunk 40 of 74 before issue 25's re-recording; 4 of 9 since (768 KiB chunks)
    cut = layout[middle][0] + layout[middle][1] // 2
    file.write_bytes(file.read_bytes()[:cut])
    damage_chunk(file, layout[0][0], layout[0][1], "payload")
    report = recover_bag(path)
    whole = set().union(*(keys for _, _, keys in layout[1:middle]))
    kept = set(read_keys(path))
    assert whole <= kept <= set(everything) - layout[0][2]
    assert "13 from data section" in report.describe()   # 7 channels + 6 schemas
    assert report.files[0].salvaged > 0  # whole records of the cut chunk
    meta = read_metadata(path)
    assert meta.message_count == len(kept) and meta.custom_data["program"]


# --- tails of a writer killed while growing its last chunk (built by hand) ---------------

def record(opcode: int, body: bytes) -> bytes:
    return struct.pack("<BQ", opcode, len(body)) + body


def mcap_record(item) -> bytes:
    builder = RecordBuilder()
    item.write(builder)
    return builder.end()


def message_record(fake_temperature_cdr, i: int, channel: int = 1, log_time: int | None = None,
                   data: bytes | None = None) -> bytes:
    log = T0 + i * MS if log_time is None else log_time
    payload = fake_temperature_cdr(float(i)) if data is None else data
    return record(0x05, struct.pack("<HIQQ", channel, i, log, log) + payload)


def chunk_record(records: bytes, start: int, end: int, *, covers: bytes | None = None,
                 records_length: int | None = None) -> bytes:
    """A Chunk record; ``covers``: the records its head (length, size, CRC) describes."""
    described = records if covers is None else covers
    head = (struct.pack("<QQQI", start, end, len(described), zlib.crc32(described))
            + struct.pack("<I", 0) + struct.pack("<Q", len(described) if records_length is None
                                                 else records_length))
    return struct.pack("<BQ", 0x06, len(head) + len(described)) + head + records


def file_start() -> bytes:
    """Magic, Header, and the Schema and Channel of /rig/temp (outside chunks)."""
    definition = message_definition(TEMPERATURE).encode()
    qos = dump_qos_profiles([QosProfile()])
    return (MAGIC + mcap_record(Header(profile="ros2", library="hand"))
            + mcap_record(Schema(id=1, name=TEMPERATURE, encoding="ros2msg", data=definition))
            + mcap_record(Channel(id=1, schema_id=1, topic="/rig/temp", message_encoding="cdr",
                                  metadata={"offered_qos_profiles": qos,
                                            "topic_type_hash": type_hash(TEMPERATURE)})))


def messages(fake_temperature_cdr, numbers) -> bytes:
    return b"".join(message_record(fake_temperature_cdr, i) for i in numbers)


def recover_file(tmp_path: Path, data: bytes):
    path = tmp_path / "t"
    path.mkdir()
    (path / "t_0.mcap").write_bytes(data)
    report = recover_bag(path)
    with BagReader(path) as bag:
        return report, [m.sequence for m in bag.messages()]


def test_tail_chunk_then_whole_messages_then_stale_index_bytes(tmp_path, fake_temperature_cdr):
    """Killed after appending new records but before patching the chunk head over them."""
    chunk = chunk_record(messages(fake_temperature_cdr, range(5)), T0, T0 + 4 * MS)
    stale = mcap_record(MessageIndex(channel_id=1, records=[(T0 + i, 31 * i) for i in range(9)]))
    data = file_start() + chunk + messages(fake_temperature_cdr, range(5, 8)) + stale[13:]
    report, got = recover_file(tmp_path, data)
    assert got == list(range(8))
    (entry,) = report.files
    assert entry.salvaged == 3 and entry.bytes_dropped == len(stale) - 13


def test_tail_chunk_then_a_cut_message(tmp_path, fake_temperature_cdr):
    chunk = chunk_record(messages(fake_temperature_cdr, range(5)), T0, T0 + 4 * MS)
    extra = messages(fake_temperature_cdr, range(5, 8))
    report, got = recover_file(tmp_path, file_start() + chunk + extra[:-10])
    assert got == list(range(7)) and report.files[0].last_chunk_lost


def test_tail_chunk_longer_than_the_file_keeps_its_whole_records(tmp_path, fake_temperature_cdr):
    """The head covers ten messages, the file ends inside the eighth: seven are salvaged."""
    records = messages(fake_temperature_cdr, range(10))
    cut = len(messages(fake_temperature_cdr, range(7))) + 20
    first = chunk_record(messages(fake_temperature_cdr, range(100, 103)), T0 + 100 * MS,
                         T0 + 102 * MS)
    data = file_start() + first + chunk_record(records, T0, T0 + 9 * MS)
    data = data[:len(data) - len(records) + cut]
    report, got = recover_file(tmp_path, data)
    assert got == list(range(7)) + [100, 101, 102]
    (entry,) = report.files
    assert entry.salvaged == 7 and entry.last_chunk_lost
    assert any("7 messages of its complete records salvaged" in n for n in entry.notes)


def test_tail_chunk_whose_crc_covers_more_than_is_valid_is_dropped(tmp_path,
                                                                   fake_temperature_cdr):
    """Policy: a chunk failing its CRC is dropped whole, even if some records parse (a wrong
    byte inside a payload would parse too); earlier chunks are kept."""
    good = chunk_record(messages(fake_temperature_cdr, range(3)), T0, T0 + 2 * MS)
    meant = messages(fake_temperature_cdr, range(3, 9))
    on_disk = meant[:len(meant) // 2] + bytes(len(meant) - len(meant) // 2)  # zeros: not written
    tail = chunk_record(on_disk, T0 + 3 * MS, T0 + 8 * MS, covers=meant)
    report, got = recover_file(tmp_path, file_start() + good + tail)
    assert got == [0, 1, 2]
    assert any("fails its CRC" in note for note in report.files[0].notes)


def test_loose_message_on_an_unknown_channel_ends_the_walk(tmp_path, fake_temperature_cdr):
    chunk = chunk_record(messages(fake_temperature_cdr, range(3)), T0, T0 + 2 * MS)
    loose = (message_record(fake_temperature_cdr, 3) + message_record(fake_temperature_cdr, 4, 9)
             + message_record(fake_temperature_cdr, 5))
    report, got = recover_file(tmp_path, file_start() + chunk + loose)
    assert got == [0, 1, 2, 3]
    assert any("channel 9" in note for note in report.files[0].notes)


def test_salvage_stops_at_a_message_outside_the_chunk_time_range(tmp_path,
                                                                 fake_temperature_cdr):
    records = (messages(fake_temperature_cdr, range(3))
               + message_record(fake_temperature_cdr, 3, log_time=T0 + 999 * S)
               + messages(fake_temperature_cdr, range(4, 6)))
    data = file_start() + chunk_record(records, T0, T0 + 9 * MS)
    report, got = recover_file(tmp_path, data[:-5])
    assert got == [0, 1, 2]
    assert any("outside the chunk's range" in note for note in report.files[0].notes)


def test_unchecked_run_is_cut_at_its_first_message_that_does_not_decode(tmp_path,
                                                                      fake_temperature_cdr):
    """Loose records carry no CRC: decoding is their check; from the first bad one the run
    is dropped (a wrong length there would have misframed the rest)."""
    chunk = chunk_record(messages(fake_temperature_cdr, range(3)), T0, T0 + 2 * MS)
    loose = (messages(fake_temperature_cdr, range(3, 5))
             + message_record(fake_temperature_cdr, 5, data=b"\x00\x01\x00\x00" + bytes(3))
             + messages(fake_temperature_cdr, range(6, 8)))
    report, got = recover_file(tmp_path, file_start() + chunk + loose)
    assert got == [0, 1, 2, 3, 4]
    assert any("does not decode" in note and "3 unchecked messages" in note
               for note in report.files[0].notes), report.files[0].notes


def test_resync_after_garbage_finds_the_next_valid_chunk(tmp_path, fake_temperature_cdr):
    """No summary: after a record with a wrong length the walk searches the next chunk."""
    chunks = [chunk_record(messages(fake_temperature_cdr, range(i, i + 3)), T0 + i * MS,
                           T0 + (i + 2) * MS) for i in (0, 3, 6)]
    bad = bytearray(chunks[1])
    struct.pack_into("<Q", bad, 1, 7)  # record length 7: the walk lands inside the chunk
    report, got = recover_file(tmp_path, file_start() + chunks[0] + bytes(bad) + chunks[2])
    assert got == [0, 1, 2, 6, 7, 8]
    assert any("resumed at the chunk at byte" in note for note in report.files[0].notes)


def test_a_recovered_bag_reads_with_the_other_readers(tmp_path, fake_temperature_cdr):
    path = write_bag(tmp_path / "b", fake_temperature_cdr)
    layout = chunk_layout(path / "b_0.mcap")
    damage_chunk(path / "b_0.mcap", layout[0][0], layout[0][1], "payload")
    recover_bag(path)
    from rosbags.highlevel import AnyReader
    with AnyReader([path]) as reader:
        count = sum(1 for _ in reader.messages())
    with (path / "b_0.mcap").open("rb") as stream:
        assert sum(1 for _ in make_reader(stream).iter_messages()) == count == len(read_keys(path))

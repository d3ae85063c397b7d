"""recover_bag: rebuild what a killed writer left, keep the original, never touch healthy bags."""

from __future__ import annotations

import shutil
import struct
from pathlib import Path

import pytest
from mcap.reader import make_reader
from rosbags.highlevel import AnyReader

from tbm_rig_ros.cli import bag as cli_bag
from tbm_rig_ros.bag import BagError, BagReader, BagWriter, QosProfile, read_metadata, recover_bag

S = 1_000_000_000
MS = 1_000_000
T0 = 1_700_000_000 * S
PERIOD = 100 * MS


def copy_open_bag(writer: BagWriter, target: Path) -> Path:
    """The bag directory's bytes as they are now (as after a SIGKILL of the writer)."""
    shutil.copytree(writer.path, target)
    return target


def read_three_ways(path: Path) -> list[tuple[str, int]]:
    """Messages through BagReader; rosbags and mcap must agree on the count."""
    with BagReader(path) as bag:
        ours = [(m.topic, m.log_time_ns) for m in bag.messages()]
    with AnyReader([path]) as reader:
        assert sum(1 for _ in reader.messages()) == len(ours)
    count = 0
    for file in sorted(path.glob("*.mcap")):
        with file.open("rb") as stream:
            count += sum(1 for _ in make_reader(stream).iter_messages())
    assert count == len(ours)
    return ours


@pytest.fixture()
def killed(tmp_path, fake_temperature_cdr):
    """(copied bag of a writer still open, messages written); the writer flushes by wall time,
    which here advances with the log time (10 ms per message)."""
    clock = {"now_ns": 0}
    writer = BagWriter(tmp_path / "live", flush_period_ns=PERIOD, chunk_size=4096,
                       monotonic_ns=lambda: clock["now_ns"])
    writer.add_topic("/rig/temp", "sensor_msgs/msg/Temperature", [QosProfile(depth=7)])
    writer.add_topic("/clock", "rosgraph_msgs/msg/Clock", [QosProfile()])
    written = []
    for i in range(137):
        clock["now_ns"] = i * 10 * MS
        writer.write("/rig/temp", fake_temperature_cdr(float(i)), T0 + i * 10 * MS, sequence=i)
        written.append(("/rig/temp", T0 + i * 10 * MS))
        if i % 4 == 0:
            writer.write("/clock", b"\x00\x01\x00\x00" + bytes(8), T0 + i * 10 * MS + 1)
            written.append(("/clock", T0 + i * 10 * MS + 1))
    copy = copy_open_bag(writer, tmp_path / "killed")
    writer.close()
    return copy, written


def test_recover_a_killed_writer(killed):
    path, written = killed
    with pytest.raises(BagError, match="truncated"):
        BagReader(path)
    report = recover_bag(path)
    assert report.changed  # metadata.yaml was already right: the writer refreshes it at flush
    (entry,) = report.files
    assert entry.rebuilt and not entry.last_chunk_lost and entry.bytes_dropped == 0
    assert entry.damaged_copy == path / "live_0.mcap.damaged" and entry.damaged_copy.is_file()
    got = read_three_ways(path)
    assert got == written[:len(got)] and entry.messages_recovered == len(got)
    lost = written[len(got):]
    assert lost and all(t - got[-1][1] <= PERIOD for _, t in lost)  # only after the last flush
    meta = read_metadata(path)
    assert meta.message_count == len(got) and meta.end_time_ns == got[-1][1]
    assert {t.name: t.message_count for t in meta.topics} == {
        "/rig/temp": sum(1 for t, _ in got if t == "/rig/temp"),
        "/clock": sum(1 for t, _ in got if t == "/clock")}
    assert meta.topics[0].offered_qos_profiles == (QosProfile(depth=7),)


def test_recover_is_idempotent(killed):
    path, _ = killed
    recover_bag(path)
    before = {p.name: p.read_bytes() for p in path.iterdir()}
    again = recover_bag(path)
    assert not again.changed and "nothing changed" in again.describe()
    assert {p.name: p.read_bytes() for p in path.iterdir()} == before


def test_healthy_bag_is_untouched(tmp_path, make_two_topic_bag):
    path = make_two_topic_bag(tmp_path / "h", count=20)
    before = {p.name: p.read_bytes() for p in path.iterdir()}
    report = recover_bag(path)
    assert not report.changed and report.messages_recovered == 40
    assert {p.name: p.read_bytes() for p in path.iterdir()} == before


def complete_records_before(data: bytes, chunk, cut: int) -> int:
    """How many Message records of an uncompressed chunk end at or before byte ``cut``
    (parsed here with struct, independently of the bag package)."""
    pos = chunk.chunk_start_offset + 9 + 8 + 8 + 8 + 4 + 4 + 8  # no compression name
    end = chunk.chunk_start_offset + chunk.chunk_length
    count = 0
    while pos < end:
        opcode, length = struct.unpack_from("<BQ", data, pos)
        pos += 9 + length
        count += opcode == 0x05 and pos <= cut
    return count


def test_cut_mid_chunk(tmp_path, make_two_topic_bag):
    """The chunk cut by the end of the file keeps the messages whose records are whole."""
    path = make_two_topic_bag(tmp_path / "c", count=40, chunk_size=400)
    file = path / "c_0.mcap"
    original = file.read_bytes()
    with BagReader(path) as bag:
        written = [(m.topic, m.log_time_ns) for m in bag.messages()]  # = file order here
    with file.open("rb") as stream:
        chunks = make_reader(stream).get_summary().chunk_indexes
    cut = chunks[3].chunk_start_offset + chunks[3].chunk_length // 2
    file.write_bytes(original[:cut])
    whole = complete_records_before(original, chunks[3], cut)
    before = sum(complete_records_before(original, c, len(original)) for c in chunks[:3])
    assert whole > 0
    report = recover_bag(path)
    (entry,) = report.files
    assert entry.last_chunk_lost and entry.salvaged == whole
    assert entry.messages_recovered == before + whole
    assert 0 < entry.bytes_dropped < chunks[3].chunk_length // 2
    assert any("salvaged" in note for note in entry.notes)
    assert (path / "c_0.mcap.damaged").read_bytes() == original[:cut]  # nothing deleted
    assert read_three_ways(path) == written[:before + whole]
    assert read_metadata(path).custom_data == {"rig": "tbm-a", "run": "7"}


def test_corrupt_chunk_is_skipped_and_reported(tmp_path, make_two_topic_bag):
    path = make_two_topic_bag(tmp_path / "g", count=40, chunk_size=400)
    file = path / "g_0.mcap"
    with file.open("rb") as stream:
        chunk = make_reader(stream).get_summary().chunk_indexes[2]
    data = bytearray(file.read_bytes())
    middle = chunk.chunk_start_offset + chunk.chunk_length // 2
    data[middle:middle + 8] = b"\xde\xad\xbe\xef" * 2
    file.write_bytes(bytes(data))
    report = recover_bag(path)
    (entry,) = report.files
    assert report.partial and entry.bytes_dropped == chunk.chunk_length
    assert any("skipped" in note for note in entry.notes)
    assert 0 < len(read_three_ways(path)) < 80


def test_split_bag_with_a_killed_last_file(tmp_path, fake_temperature_cdr):
    writer = BagWriter(tmp_path / "s", max_bag_duration_ns=S, flush_period_ns=PERIOD)
    writer.add_topic("/a", "sensor_msgs/msg/Temperature")
    for i in range(35):
        writer.write("/a", fake_temperature_cdr(float(i)), T0 + i * 100 * MS)
    copy = copy_open_bag(writer, tmp_path / "k")
    writer.close()
    report = recover_bag(copy)
    assert [f.rebuilt for f in report.files] == [False, False, False, True]
    got = read_three_ways(copy)
    assert len(got) >= 30 and read_metadata(copy).relative_file_paths == (
        "s_0.mcap", "s_1.mcap", "s_2.mcap", "s_3.mcap")


def test_zero_length_file_is_set_aside(tmp_path, fake_temperature_cdr):
    writer = BagWriter(tmp_path / "z", max_bag_duration_ns=S)
    writer.add_topic("/a", "sensor_msgs/msg/Temperature")
    for i in range(15):
        writer.write("/a", fake_temperature_cdr(float(i)), T0 + i * 100 * MS)
    writer.close()
    (tmp_path / "z" / "z_1.mcap").write_bytes(b"")
    report = recover_bag(tmp_path / "z")
    assert report.partial and any("z_1.mcap" in n and "empty" in n for n in report.notes)
    assert (tmp_path / "z" / "z_1.mcap.damaged").exists()
    assert len(read_three_ways(tmp_path / "z")) == 11  # 0.0 .. 1.0 s in file 0


def test_nothing_readable_is_a_bag_error(tmp_path, run_quickly):
    (tmp_path / "e").mkdir()
    (tmp_path / "e" / "e_0.mcap").write_bytes(b"")
    with pytest.raises(BagError, match="e_0.mcap"):
        run_quickly(lambda: recover_bag(tmp_path / "e"))
    assert (tmp_path / "e" / "e_0.mcap").exists()  # untouched


def test_cli_recover(killed, capsys, tmp_path):
    path, _ = killed
    assert cli_bag.main(["recover", str(path)]) == 0
    assert "rebuilt" in capsys.readouterr().out
    assert cli_bag.main(["bag", "recover", str(path)]) == 0
    assert "nothing changed" in capsys.readouterr().out
    assert cli_bag.main(["recover", str(tmp_path / "nope")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "does not exist" in err

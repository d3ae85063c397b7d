"""`BagReader.batches` (issue 17): a full pass a chunk at a time gives, topic by topic, exactly the
messages `BagReader.messages` gives, whatever the chunks' layout, and falls back to the message
path wherever a chunk's MessageIndex records do not prove out. (`test_bag_property` holds the two
paths equal on truncated, flipped and spliced bags too.)"""

from __future__ import annotations

import struct
from contextlib import closing
from pathlib import Path

import pytest

from tbm_rig_ros.bag import BagError, BagReader, BagWriter, QosProfile
from tbm_rig_ros.bag._mcapfile import McapFile

S = 1_000_000_000
T0 = 1_700_000_000 * S
SAMPLE = Path(__file__).resolve().parents[2] / "bags" / "sample" / "bag"


def _cdr(value: int, size: int = 40) -> bytes:
    return b"\x00\x01\x00\x00" + struct.pack("<I", value) + bytes(size)


def _write(path: Path, times: list[tuple[str, int]], **options) -> Path:
    """A bag of two topics; ``times``: (topic, log time) in writing order."""
    with BagWriter(path, chunk_size=600, **options) as bag:
        bag.add_topic("/a", "std_msgs/msg/UInt32", [QosProfile()])
        bag.add_topic("/b", "std_msgs/msg/UInt32", [QosProfile()])
        for i, (topic, t) in enumerate(times):
            bag.write(topic, _cdr(i, 40 + 8 * (i % 3)), t, sequence=i + 1)
    return path


def _interleaved(n: int = 60) -> list[tuple[str, int]]:
    return [(("/a", "/b")[i % 2], T0 + (i // 2) * S) for i in range(n)]


def _by_topic_messages(path: Path) -> dict[str, list[tuple]]:
    out: dict[str, list[tuple]] = {}
    with BagReader(path) as bag:
        for m in bag.messages():
            out.setdefault(m.topic, []).append((m.log_time_ns, m.publish_time_ns, m.sequence, m.data))
    return out


def _by_topic_batches(path: Path) -> tuple[dict[str, list[tuple]], list]:
    out: dict[str, list[tuple]] = {}
    batches = []
    with BagReader(path) as bag:
        for batch in bag.batches():
            batches.append(batch)
            rows = zip(batch.log_times_ns.tolist(), batch.publish_times_ns.tolist(), batch.sequences.tolist(),
                       map(bytes, batch.payloads))
            out.setdefault(batch.topic, []).extend(rows)
    return out, batches


def _offsets_hold_payloads(batches: list) -> bool:
    for batch in batches:
        data = batch.file.read_bytes()
        for at, payload in zip(batch.payload_offsets.tolist(), batch.payloads):
            if data[at:at + len(payload)] != bytes(payload):
                return False
    return True


def test_batches_of_an_interleaved_bag_equal_its_messages_and_point_into_the_file(tmp_path):
    bag = _write(tmp_path / "bag", _interleaved())
    got, batches = _by_topic_batches(bag)
    assert got == _by_topic_messages(bag)
    assert len(batches) > 4 and all(b.payload_offsets is not None for b in batches)
    assert _offsets_hold_payloads(batches)


def test_the_committed_sample_bag_reads_the_same_both_ways():
    got, batches = _by_topic_batches(SAMPLE)
    assert got == _by_topic_messages(SAMPLE) and sum(len(b) for b in batches) == 2398  # 2234 before issue 25


def test_a_compressed_bag_gives_no_offsets_but_the_same_messages(tmp_path):
    bag = _write(tmp_path / "bag", _interleaved(), compression="zstd")
    got, batches = _by_topic_batches(bag)
    assert got == _by_topic_messages(bag) and all(b.payload_offsets is None for b in batches)


def test_topics_written_one_after_the_other_overlap_in_time_but_read_chunk_by_chunk(tmp_path):
    """All of /a, then all of /b: chunks of different topics overlap in time; each topic's own
    chunks follow one another, so the fast path still applies."""
    times = [("/a", T0 + i * S) for i in range(30)] + [("/b", T0 + i * S) for i in range(30)]
    bag = _write(tmp_path / "bag", times)
    got, batches = _by_topic_batches(bag)
    assert got == _by_topic_messages(bag) and all(b.payload_offsets is not None for b in batches)


def test_a_topic_whose_chunks_overlap_is_merged_as_messages_would_be(tmp_path):
    """/a's log times go back in time half-way: its chunks overlap, so the batches come from the
    message path's merge (log-time order, record order on ties)."""
    times = [("/a", T0 + i * S) for i in range(30)] + [("/a", T0 + i * S + 1) for i in range(30)] \
        + [("/b", T0 + 5 * S)] * 3
    bag = _write(tmp_path / "bag", times)
    got, batches = _by_topic_batches(bag)
    assert got == _by_topic_messages(bag)
    stamps = [t for t, *_ in got["/a"]]
    assert stamps == sorted(stamps) and all(b.payload_offsets is None for b in batches)


def test_a_split_bag_reads_file_after_file(tmp_path):
    bag = _write(tmp_path / "bag", _interleaved(200), max_bag_size_bytes=4000, flush_period_ns=0)
    assert len(list(bag.glob("*.mcap"))) > 1
    got, batches = _by_topic_batches(bag)
    assert got == _by_topic_messages(bag) and len({b.file for b in batches}) > 1
    assert _offsets_hold_payloads(batches)


def _patch(bag: Path, patches: list[tuple[int, bytes]]) -> None:
    mcap = next(bag.glob("*.mcap"))
    data = bytearray(mcap.read_bytes())
    for at, raw in patches:
        data[at:at + len(raw)] = raw
    mcap.write_bytes(bytes(data))


def _first_index_record(bag: Path) -> tuple[int, int]:
    """(file offset, entries) of the first chunk's first MessageIndex record."""
    with _open(bag) as file:
        at = min(file._summary.chunk_indexes[0].message_index_offsets.values())
        _, length, _, size = struct.unpack_from("<BQHI", file.read_at(at, 15))
    return at, size // 16


def _open(bag: Path) -> closing[McapFile]:
    return closing(McapFile(next(bag.glob("*.mcap"))))


def test_an_index_that_leaves_a_message_out_is_not_trusted(tmp_path):
    """The first MessageIndex record shortened by its last entry (its length fields rewritten,
    the 16 bytes left behind): the chunk's records then hold a message the index does not name.
    The message path never reads the index and is unaffected; the batches must not lose it."""
    bag = _write(tmp_path / "bag", _interleaved())
    want = _by_topic_messages(bag)
    at, entries = _first_index_record(bag)
    assert entries >= 2
    size = 16 * (entries - 1)
    _patch(bag, [(at + 1, struct.pack("<Q", 6 + size)), (at + 11, struct.pack("<I", size))])
    got, batches = _by_topic_batches(bag)
    assert got == want
    fallback = [b for b in batches if b.payload_offsets is None]   # the message path's, for that chunk
    assert 0 < len(fallback) <= 2 and batches[0] in fallback


@pytest.mark.parametrize("field", ["offset", "log_time"])
def test_an_index_entry_that_points_wrong_is_not_trusted(tmp_path, field):
    bag = _write(tmp_path / "bag", _interleaved())
    want = _by_topic_messages(bag)
    at, _ = _first_index_record(bag)
    entry = at + 15 + 16   # the second entry: (log time, offset)
    _patch(bag, [(entry + (8 if field == "offset" else 0), struct.pack("<Q", 3 if field == "offset" else 7))])
    got, batches = _by_topic_batches(bag)
    assert got == want and batches[0].payload_offsets is None


def test_a_damaged_chunk_raises_after_the_batches_before_it(tmp_path):
    bag = _write(tmp_path / "bag", _interleaved())
    with _open(bag) as file:
        chunks = sorted(file._summary.chunk_indexes, key=lambda c: c.chunk_start_offset)
        third = chunks[2].chunk_start_offset
    _patch(bag, [(third + 80, bytes(16))])
    seen = []
    with BagReader(bag) as reader, pytest.raises(BagError, match="CRC"):
        for batch in reader.batches():
            seen.append(batch)
    before = sum(len(b) for b in seen)
    with BagReader(bag) as reader:
        assert before == sum(len(_chunk_messages(reader, c)) for c in chunks[:2])


def _chunk_messages(reader: BagReader, chunk) -> list:
    file = reader._files[0]
    entry = next(e for e in file.index.entries if e.offset == chunk.chunk_start_offset)
    return file.load(entry)


def test_files_that_overlap_in_time_are_merged_as_messages_would_be(tmp_path):
    """Two .mcap files of one bag directory whose times interleave: reading them one after the
    other would break each topic's order, so the batches come from the merged messages."""
    first = _write(tmp_path / "one", [("/a", T0 + 2 * i * S) for i in range(20)])
    second = _write(tmp_path / "two", [("/a", T0 + (2 * i + 1) * S) for i in range(20)])
    bag = tmp_path / "bag"
    bag.mkdir()
    for k, source in enumerate((first, second)):
        next(source.glob("*.mcap")).rename(bag / f"bag_{k}.mcap")
    got, batches = _by_topic_batches(bag)
    assert got == _by_topic_messages(bag)
    stamps = [t for t, *_ in got["/a"]]
    assert len(stamps) == 40 and stamps == sorted(stamps) and all(b.payload_offsets is None for b in batches)

"""Property tests: real bags truncated, flipped, spliced and given mismatched schemas.

Every reader (BagReader + decoding every message, bag info, recover then read) must give
either a correct result or BagError, never another exception and never a hang. Correct:
a strict read gives exactly the original messages; recover keeps only original messages
(and, for one flipped byte or a cut, every message of every chunk the damage did not
touch). Base bags: the sample bag (mcap's Writer: Schema/Channel records in the first
chunk), and small bags of real payloads written by BagWriter, uncompressed and zstd.
"""

from __future__ import annotations

import atexit
import io
import shutil
import struct
import tempfile
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest
from waiting import run_within
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from mcap.records import Chunk, Message
from mcap.stream_reader import StreamReader, breakup_chunk

from tbm_rig_ros.bag import BagError, BagReader, BagWriter, bag_info, message_definition, recover_bag
from tbm_rig_ros.bag.typestore import MessageDecoder

SAMPLE = Path(__file__).resolve().parents[2] / "bags" / "sample" / "bag"
ACCEL = "tbm_rig_msgs/msg/AccelBlock"
CASE_LIMIT_S = 30.0
CASES: Counter[str] = Counter()
COMMON = settings(deadline=None, derandomize=True, database=None, print_blob=True,
                  suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])


def examples(count: int) -> settings:
    """The shared settings with ``count`` examples."""
    return settings(COMMON, max_examples=count)

Key = tuple[str, int, int, int, bytes]  # topic, log time, publish time, sequence, payload


@dataclass(frozen=True)
class Base:
    """A bag to damage: its file bytes, metadata.yaml and what a reader must find in it."""

    name: str
    file_name: str
    mcap: bytes
    yaml: bytes
    messages: tuple[Key, ...]
    info: str
    chunks: tuple[tuple[int, int, frozenset[int]], ...]  # (start, end, message positions)
    records: tuple[tuple[int, int], ...]  # message position -> (record start, end) or (-1,-1)
    boundaries: tuple[int, ...]  # offsets of the top-level records
    compressed: bool


def _read_messages(path: Path) -> list[Key]:
    """Every message of a bag, strictly, each decoded with its schema."""
    with BagReader(path) as bag:
        decoder = MessageDecoder.for_bag(bag)
        return [(m.topic, m.log_time_ns, m.publish_time_ns, m.sequence, m.data)
                for m in decoder.checked(bag.messages())]


def _layout(data: bytes, keys: list[Key], topics: dict[int, str]):
    """Chunks (offsets, which messages) and top-level record offsets, via mcap's StreamReader."""
    position = {k: i for i, k in enumerate(keys)}
    chunks, boundaries = [], []
    records = [(-1, -1)] * len(keys)
    offset = 8
    for record in StreamReader(io.BytesIO(data), emit_chunks=True).records:
        boundaries.append(offset)
        length = struct.unpack_from("<Q", data, offset + 1)[0]
        end = offset + 9 + length
        if isinstance(record, Chunk):
            inner, base = [], offset + 9 + 8 * 3 + 4 + 4 + len(record.compression) + 8
            pos = 0
            for item in breakup_chunk(record):
                if isinstance(item, Message):
                    key = (topics[item.channel_id], item.log_time, item.publish_time,
                           item.sequence, item.data)
                    inner.append(position[key])
            if not record.compression:
                while pos < len(record.data):
                    op, rec_len = struct.unpack_from("<BQ", record.data, pos)
                    if op == 0x05:
                        channel, seq, log, pub = struct.unpack_from("<HIQQ", record.data, pos + 9)
                        body = record.data[pos + 31:pos + 9 + rec_len]
                        records[position[(topics[channel], log, pub, seq, body)]] = (
                            base + pos, base + pos + 9 + rec_len)
                    pos += 9 + rec_len
            chunks.append((offset, end, frozenset(inner)))
        offset = end
    return tuple(chunks), tuple(records), tuple(boundaries)


def _base(name: str, directory: Path, compressed: bool) -> Base:
    file = next(directory.glob("*.mcap"))
    data = file.read_bytes()
    keys = _read_messages(directory)
    with BagReader(directory) as bag:
        topics = {cid: t.info.name for cid, t in bag._by_channel[0].items()}
    chunks, records, boundaries = _layout(data, keys, topics)
    return Base(name, file.name, data, (directory / "metadata.yaml").read_bytes(), tuple(keys),
                bag_info(directory), chunks, records, boundaries, compressed)


def _small_bag(path: Path, compression: str) -> Path:
    """Real payloads of four topics of the sample bag, in small chunks."""
    wanted = ["/rig/plc/state", "/clock", "/rig/bearing/state",
              "/rig/sensors/thermo_body/temperature"]
    with BagReader(SAMPLE) as sample:
        types = {t: sample.topics[t].type for t in wanted}
        picked, seen = [], Counter()
        for message in sample.messages(wanted):
            if seen[message.topic] < 12:
                picked.append(message)
                seen[message.topic] += 1
    with BagWriter(path, chunk_size=1200, compression=compression,
                   custom_data={"case": "property"}) as bag:
        for topic in wanted:
            bag.add_topic(topic, types[topic])
        for message in picked:
            bag.write(message.topic, message.data, message.log_time_ns,
                      message.publish_time_ns, message.sequence)
    return path


ROOT = Path(tempfile.mkdtemp(prefix="bag-property-"))
atexit.register(shutil.rmtree, ROOT, True)  # also when the module is collected but not run
BASES = {
    "sample": _base("sample", SAMPLE, False),
    "small": _base("small", _small_bag(ROOT / "small", "none"), False),
    "small_zstd": _base("small_zstd", _small_bag(ROOT / "small_zstd", "zstd"), True),
}


@pytest.fixture(scope="module", autouse=True)
def _report_cases():
    """Print the number of generated cases at the end (visible with -s or -rA)."""
    started = time.monotonic()
    yield
    total = sum(n for kind, n in CASES.items() if kind in ("truncate", "flip", "splice", "schema"))
    print(f"\nbag property cases: {total} {dict(sorted(CASES.items()))} "
          f"in {time.monotonic() - started:.1f} s")


def _write_case(data: bytes, yaml: bytes, file_name: str) -> Path:
    directory = Path(tempfile.mkdtemp(dir=ROOT)) / "bag"
    directory.mkdir()
    (directory / file_name).write_bytes(data)
    (directory / "metadata.yaml").write_bytes(yaml)
    return directory


def _outcome(function: Callable[[], Any]) -> Any:
    """function()'s result, or the BagError it raised (any other exception fails the test)."""
    try:
        return function()
    except BagError as exc:
        assert str(exc).strip() and "\n" not in str(exc).strip("\n"), repr(exc)
        return exc


@dataclass(frozen=True)
class Outcome:
    strict: list[Key] | BagError
    info: str | BagError
    recovered: list[Key] | BagError


def _read_batched(path: Path) -> dict[str, list[Key]]:
    """Every message of a bag by `BagReader.batches`, per topic, each payload also found at its
    stated file offset."""
    out: dict[str, list[Key]] = {}
    files: dict[Path, bytes] = {}
    with BagReader(path) as bag:
        for batch in bag.batches():
            keys = out.setdefault(batch.topic, [])
            for i, payload in enumerate(batch.payloads):
                keys.append((batch.topic, int(batch.log_times_ns[i]), int(batch.publish_times_ns[i]),
                             int(batch.sequences[i]), bytes(payload)))
                if batch.payload_offsets is not None:
                    if batch.file not in files:
                        files[batch.file] = batch.file.read_bytes()
                    at = int(batch.payload_offsets[i])
                    assert files[batch.file][at:at + len(payload)] == bytes(payload)
    return out


def _by_topic(keys: list[Key]) -> dict[str, list[Key]]:
    out: dict[str, list[Key]] = {}
    for key in keys:
        out.setdefault(key[0], []).append(key)
    return out


def _raw_messages(path: Path) -> list[Key]:
    with BagReader(path) as bag:
        return [(m.topic, m.log_time_ns, m.publish_time_ns, m.sequence, m.data) for m in bag.messages()]


def _check_batched(directory: Path) -> None:
    """The batch path reads what the message path reads (payloads not decoded), topic by topic,
    or fails as it does."""
    strict = _outcome(lambda: _raw_messages(directory))
    batched = _outcome(lambda: _read_batched(directory))
    if isinstance(strict, BagError):
        assert isinstance(batched, BagError), "batches() read a bag that messages() refuses"
    else:
        assert batched == _by_topic(strict)


def _run_readers(directory: Path) -> Outcome:
    strict = _outcome(lambda: _read_messages(directory))
    _check_batched(directory)
    info = _outcome(lambda: bag_info(directory))
    report = _outcome(lambda: recover_bag(directory))
    if isinstance(report, BagError):
        return Outcome(strict, info, report)
    recovered = _read_messages(directory)  # a recovered bag must read strictly, no BagError
    _check_batched(directory)
    again = recover_bag(directory)
    assert not again.changed, again.describe()  # idempotent
    return Outcome(strict, info, recovered)


def _check_subset(kept: list[Key], allowed: Counter[Key]) -> None:
    """Recovered messages are original ones (as a multiset), in log-time order."""
    assert not Counter(kept) - allowed, "recover produced messages that were never written"
    times = [k[1] for k in kept]
    assert times == sorted(times)


def _must_keep(base: Base, damaged: Callable[[int, int], bool]) -> set[int]:
    """Positions of messages in chunks that ``damaged(start, end)`` says are untouched."""
    return {i for start, end, inner in base.chunks if not damaged(start, end) for i in inner}


def _run(base: Base, data: bytes, kind: str) -> tuple[Outcome, Path]:
    CASES[kind] += 1
    CASES[f"{kind} on {base.name}"] += 1
    directory = _write_case(data, base.yaml, base.file_name)
    try:
        outcome = run_within(lambda: _run_readers(directory), CASE_LIMIT_S)
    finally:
        shutil.rmtree(directory.parent, ignore_errors=True)
    CASES[f"{kind}: strict read " + ("BagError" if isinstance(outcome.strict, BagError)
                                     else "correct")] += 1
    CASES[f"{kind}: recover " + ("BagError" if isinstance(outcome.recovered, BagError)
                                 else "kept all" if len(outcome.recovered) == len(base.messages)
                                 else "kept part")] += 1
    return outcome, directory


def _offsets(base: Base) -> st.SearchStrategy[int]:
    """Anywhere in the file, often at or near the start of a record (its head fields)."""
    size = len(base.mcap)
    near = st.builds(lambda b, d: min(max(b + d, 0), size - 1),
                     st.sampled_from(base.boundaries + (size - 37, size - 8)),
                     st.integers(-4, 60))
    return st.one_of(st.integers(0, size - 1), near)


BASE_NAMES = st.sampled_from(sorted(BASES))
WEIGHTED = st.sampled_from(["small", "small", "small_zstd", "small_zstd", "sample"])


# --- truncation ----------------------------------------------------------------------------

@examples(120)
@given(data=st.data())
def test_truncated_anywhere(data):
    base = BASES[data.draw(WEIGHTED, label="base")]
    size = len(base.mcap)
    cut = data.draw(st.one_of(st.integers(0, size), _offsets(base)), label="cut")
    outcome, _ = _run(base, base.mcap[:cut], "truncate")
    if cut == size:
        assert outcome.strict == list(base.messages)
    else:
        assert isinstance(outcome.strict, BagError) and isinstance(outcome.info, BagError)
    if isinstance(outcome.recovered, BagError):
        assert cut < 8, outcome.recovered  # only a cut magic makes it no MCAP file at all
        return
    _check_subset(outcome.recovered, Counter(base.messages))
    kept = set(outcome.recovered)
    whole = _must_keep(base, lambda start, end: end > cut)
    if not base.compressed:  # uncompressed: every message whose record is on disk survives
        whole |= {i for i, (_, end) in enumerate(base.records) if 0 < end <= cut}
    if base.name == "sample" and base.chunks[0][1] > cut:
        whole = set()  # no schema survives: metadata.yaml cannot name channels without messages
    missing = [base.messages[i][:2] for i in sorted(whole) if base.messages[i] not in kept]
    assert not missing, f"cut at {cut}: lost {missing[:5]}"


# --- flipped bytes -------------------------------------------------------------------------

@examples(220)
@given(data=st.data())
def test_flipped_bytes(data):
    base = BASES[data.draw(WEIGHTED, label="base")]
    flips = data.draw(st.lists(st.tuples(_offsets(base), st.integers(1, 255)),
                               min_size=1, max_size=3, unique_by=lambda f: f[0]), label="flips")
    damaged = bytearray(base.mcap)
    for offset, mask in flips:
        damaged[offset] ^= mask
    outcome, _ = _run(base, bytes(damaged), "flip")
    if not isinstance(outcome.strict, BagError):
        assert outcome.strict == list(base.messages)
    if not isinstance(outcome.info, BagError):
        assert outcome.info == base.info
    assert isinstance(outcome.strict, BagError) == isinstance(outcome.info, BagError)
    if isinstance(outcome.recovered, BagError):
        assert any(offset < 8 for offset, _ in flips), outcome.recovered  # the magic
        return
    _check_subset(outcome.recovered, Counter(base.messages))
    kept = set(outcome.recovered)
    hit = lambda start, end: any(start <= o < end for o, _ in flips)  # noqa: E731
    missing = [base.messages[i][:2] for i in sorted(_must_keep(base, hit))
               if base.messages[i] not in kept]
    assert not missing, f"flips {flips}: lost messages of undamaged chunks {missing[:5]}"


# --- splices -------------------------------------------------------------------------------

@examples(80)
@given(data=st.data())
def test_spliced_bags(data):
    first = BASES[data.draw(WEIGHTED, label="first")]
    second = BASES[data.draw(st.sampled_from(["small", "small_zstd", first.name]),
                             label="second")]
    cut_a = data.draw(st.one_of(_offsets(first), st.integers(0, len(first.mcap))), label="a")
    cut_b = data.draw(st.one_of(_offsets(second), st.integers(0, len(second.mcap))), label="b")
    spliced = first.mcap[:cut_a] + second.mcap[cut_b:]
    outcome, _ = _run(first, spliced, "splice")
    allowed = Counter(first.messages) + Counter(second.messages)  # both may hold a message
    for result in (outcome.strict, outcome.recovered):
        if not isinstance(result, BagError):
            _check_subset(result, allowed)
    if not isinstance(outcome.strict, BagError):
        assert outcome.strict in (list(first.messages), list(second.messages))


# --- schemas that do not match their payloads ----------------------------------------------

def _mismatch(definition: str, variant: str) -> str:
    """``definition`` with its first float32[]/float64 field turned into a mismatch."""
    lines = definition.split("\n")
    for i, line in enumerate(lines):
        code = line.split("#")[0].split()
        if len(code) == 2 and code[0] in ("float64", "float32[]", "uint64", "string"):
            if variant == "float64[]":
                lines[i] = line.replace(code[0], "float64[]", 1)
            elif variant == "removed":
                lines[i] = ""
            else:
                lines[i] = line + "\nfloat64[] extra_field"
            return "\n".join(lines)
    raise AssertionError(f"no field to change in {definition!r}")


def _rewrite_with_schema(base_dir: Path, target: Path, topic: str, definition: str,
                         compression: str) -> None:
    """Copy a bag, giving ``topic`` the schema text ``definition`` (the writer trusts it)."""
    with BagReader(base_dir) as source, BagWriter(target, chunk_size=4096,
                                                   compression=compression) as bag:
        for name, info in source.topics.items():
            bag.add_topic(name, info.type, info.offered_qos_profiles,
                          definition=definition if name == topic else source.schema(name))
        for message in source.messages():
            bag.write(message.topic, message.data, message.log_time_ns,
                      message.publish_time_ns, message.sequence)


@examples(30)
@given(data=st.data())
def test_mismatched_schema(data):
    base_name = data.draw(st.sampled_from(["small", "small", "sample"]), label="base")
    source = SAMPLE if base_name == "sample" else ROOT / "small"
    with BagReader(source) as bag:
        topics = sorted(bag.topics)
        types = {t: bag.topics[t].type for t in topics}
    topic = data.draw(st.sampled_from([t for t in topics if t != "/clock"]), label="topic")
    variant = data.draw(st.sampled_from(["float64[]", "removed", "added"]), label="variant")
    cut = data.draw(st.sampled_from([None, 0.5, 0.9]), label="truncate")
    CASES["schema"] += 1
    definition = _mismatch(message_definition(types[topic]), variant)
    directory = Path(tempfile.mkdtemp(dir=ROOT)) / "bag"
    try:
        _rewrite_with_schema(source, directory, topic, definition, "none")
        if cut is not None:
            file = directory / "bag_0.mcap"
            file.write_bytes(file.read_bytes()[:int(file.stat().st_size * cut)])
        outcome = run_within(lambda: _run_readers(directory), CASE_LIMIT_S)
    finally:
        shutil.rmtree(directory.parent, ignore_errors=True)
    if not isinstance(outcome.recovered, BagError):
        # the payloads happen to fit the changed schema too (e.g. float64 -> float64[] where
        # the value's low half is 0: an empty array, then the next field): nothing can tell
        CASES["schema (undetectable)"] += 1
        _check_subset(outcome.recovered, Counter(_bag_keys(source)))
        if cut is None:
            assert outcome.strict == outcome.recovered == _bag_keys(source)
        return
    checked = (outcome.strict, outcome.info, outcome.recovered) if cut is None else ()
    for result in checked:
        assert isinstance(result, BagError), f"{variant} schema of {topic}: {checked}"
    for result in (outcome.strict, outcome.recovered) if cut is None else (outcome.recovered,):
        assert topic in str(result) and "does not match schema" in str(result), str(result)


def _bag_keys(source: Path) -> list[Key]:
    with BagReader(source) as bag:
        return [(m.topic, m.log_time_ns, m.publish_time_ns, m.sequence, m.data)
                for m in bag.messages()]

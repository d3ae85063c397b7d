"""`sample_store` (issue 17): samples referred to in a file or spilled, read back by slice exactly
as written, whatever the mix of sources and however the reads are split."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import tbm_rig_ros.analysis.sample_store as store
from tbm_rig_ros.analysis.accel_store import AccelRows
from tbm_rig_ros.analysis.sample_store import SPILL, SampleWriter

BLOCK = 50
HEAD = 12   # bytes before the samples in each fake payload


def _file_of_blocks(path: Path, blocks: list[np.ndarray], gap: int) -> list[int]:
    """Payloads (HEAD bytes, then float32 samples) `gap` bytes apart in a file: their offsets."""
    offsets, data = [], bytearray(b"\xff" * 7)
    for block in blocks:
        offsets.append(len(data))
        data += b"\xee" * HEAD + block.astype("<f4").tobytes() + b"\xdd" * gap
    path.write_bytes(bytes(data))
    return offsets


def _rows(blocks: list[np.ndarray]) -> AccelRows:
    payloads = [b"\xee" * HEAD + b.astype("<f4").tobytes() for b in blocks]
    n = len(blocks)
    return AccelRows(np.zeros(n, np.int64), np.zeros(n, np.int64), np.zeros(n), BLOCK, payloads, HEAD)


@pytest.fixture()
def mixed(tmp_path):
    """Spilled samples, blocks in two files, spilled again: what they hold, and the store."""
    rng = np.random.default_rng(3)
    blocks = [rng.normal(size=BLOCK).astype(np.float32) for _ in range(40)]
    loose = rng.normal(size=77).astype(np.float32)
    a, b = tmp_path / "a.mcap", tmp_path / "b.mcap"
    at_a = _file_of_blocks(a, blocks[:20], gap=33)
    at_b = _file_of_blocks(b, blocks[20:30], gap=0)
    writer = SampleWriter()
    writer.append(loose)
    writer.append_rows(_rows(blocks[:20]), a, np.array(at_a))
    writer.append_rows(_rows(blocks[20:30]), b, np.array(at_b))
    writer.append_rows(_rows(blocks[30:]))                      # no file: spilled
    samples = writer.finish()
    yield np.concatenate([loose, *blocks]).astype(float), samples
    samples.close()


def test_every_slice_reads_what_was_written(mixed):
    want, samples = mixed
    assert samples.size == len(samples) == want.size
    assert set(samples.sources.tolist()) == {SPILL, 1, 2}
    np.testing.assert_array_equal(np.asarray(samples), want)
    rng = np.random.default_rng(0)
    for _ in range(200):
        a, b = sorted(rng.integers(0, want.size + 1, 2))
        np.testing.assert_array_equal(samples[a:b], want[a:b])
    np.testing.assert_array_equal(samples[-60:], want[-60:])
    assert samples[10:10].size == 0


def test_reads_split_into_small_spans_and_gaps_give_the_same(mixed, monkeypatch):
    want, samples = mixed
    monkeypatch.setattr(store, "READ_SPAN_BYTES", 3 * 4 * BLOCK)
    monkeypatch.setattr(store, "MAX_GAP_BYTES", 10)   # the 33-byte gaps of file a: one read per block
    for a, b in [(0, want.size), (70, 900), (77, 78), (1000, 2077)]:
        np.testing.assert_array_equal(samples[a:b], want[a:b])


def test_spilled_runs_are_one_extent_and_blocks_in_a_file_one_each(mixed):
    _, samples = mixed
    assert samples.sources.tolist() == [SPILL] + [1] * 20 + [2] * 10 + [SPILL]


def test_only_contiguous_slices_are_read(mixed):
    _, samples = mixed
    with pytest.raises(TypeError, match="contiguous slice"):
        samples[::2]

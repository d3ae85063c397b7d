"""The one-pass bag reading of `load_run` (issue 17): samples spilled out of memory and read back
exactly, the fast payload readers agreeing with rosbags, damaged and unfinished bags read up to
the damage, and the analysis within a memory budget."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from analysis.paper_bag_factory import PLC_TOPIC, BagSpec, Step, plc_states, write_bag
from tbm_rig_ros.analysis import analyse_bag
from tbm_rig_ros.analysis.sample_store import SPILL, StoredSamples
from tbm_rig_ros.analysis.recorded import load_run
from tbm_rig_ros.bag import BagReader
from tbm_rig_ros.bag.typestore import MessageDecoder

RATE = 5000.0
X_TOPIC, Y_TOPIC = "/rig/sensors/dh5980_x/accel", "/rig/sensors/dh5980_y/accel"
STEPS = [Step(2, 0, 0), Step(20, 5000, 20), Step(2, 0, 0)]
BENCHMARK = Path(__file__).parents[2] / "benchmarks" / "analyse.py"


def _samples(seed: int, seconds: float = 24.0) -> np.ndarray:
    return np.random.default_rng(seed).normal(0, 1, int(seconds * RATE))


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    spec = BagSpec(plc=plc_states(STEPS), probe=[(i * 1_000_000_000, 20.0 + 0.01 * i) for i in range(24)],
                   accel={X_TOPIC: ("seat_x", RATE, _samples(1)), Y_TOPIC: ("disc_y", RATE, _samples(2))})
    return write_bag(tmp_path_factory.mktemp("stream") / "bag", spec)


def test_samples_stay_in_the_bag_and_are_read_back_as_written(bag):
    run = load_run(bag)
    acc = run.accel[X_TOPIC]
    assert isinstance(acc.samples_mps2, StoredSamples)
    assert acc.samples_mps2.sources.size == acc.block_sizes.size and (acc.samples_mps2.sources != SPILL).all()
    written = _samples(1).astype(np.float32).astype(float)
    np.testing.assert_array_equal(acc.samples_between(0, 10**12), written)
    np.testing.assert_array_equal(acc.samples_between(5 * 10**9, 7 * 10**9), written[25_000:35_000])
    chunks = list(acc.chunks_between(5 * 10**9, 7 * 10**9, 333))
    assert max(c.size for c in chunks) == 333
    np.testing.assert_array_equal(np.concatenate(chunks), written[25_000:35_000])
    assert acc.count_between(5 * 10**9, 7 * 10**9) == 10_000


def test_every_field_agrees_with_rosbags(bag):
    run = load_run(bag)
    with BagReader(bag) as reader:
        decoder = MessageDecoder.for_bag(reader)
        plc = [decoder.decode(m, i) for i, m in enumerate(reader.messages([PLC_TOPIC]), 1)]
        accel = [decoder.decode(m, i) for i, m in enumerate(reader.messages([Y_TOPIC]), 1)]
    assert run.plc.values["thrust_n"].tolist() == [m.thrust_n for m in plc]
    assert run.plc.values["program_step"].tolist() == [m.program_step for m in plc]
    assert run.plc.stamps_ns.tolist() == [m.header.stamp.sec * 10**9 + m.header.stamp.nanosec for m in plc]
    assert run.program_names == ("synthetic",)
    y = run.accel[Y_TOPIC]
    assert (y.mount, y.sensor_id, y.sample_rate_hz) == ("disc_y", "dh5980_y", RATE)
    assert y.block_sequences.tolist() == [m.sequence for m in accel]
    assert run.stats[PLC_TOPIC].count == len(plc) and run.stopped is None


@pytest.fixture(scope="module")
def ordered(tmp_path_factory):
    """A bag written in rig-time order, as the recorder writes (the benchmark's writer): 24 s."""
    return _benchmark().write_bag(tmp_path_factory.mktemp("ordered") / "bag", hours=24 / 3600)


def _cut(bag: Path, tmp_path: Path, keep: float) -> Path:
    out = tmp_path / "cut"
    out.mkdir()
    mcap = next(bag.glob("*.mcap"))
    data = mcap.read_bytes()
    (out / mcap.name).write_bytes(data[: int(len(data) * keep)])
    return out


def test_a_bag_still_being_written_is_read_up_to_its_end_and_says_where(ordered, tmp_path):
    bag = ordered
    cut = _cut(bag, tmp_path, 0.6)   # no footer, no summary, the last chunk cut off
    run = load_run(cut)
    full = load_run(bag)
    assert run.stopped is not None and "truncated" in run.stopped.reason
    assert 0 < run.plc.stamps_ns.size < full.plc.stamps_ns.size
    assert run.stopped.last_stamp_ns == max(int(run.plc.stamps_ns[-1]), int(run.accel[X_TOPIC].block_stamps_ns[-1]),
                                            int(run.bearing.stamps_ns[-1]))
    assert run.stopped.byte_offset is not None and run.stopped.byte_offset <= int(0.6 * next(bag.glob("*.mcap"))
                                                                                   .stat().st_size)
    assert f"byte {run.stopped.byte_offset}" in run.stopped.describe()


def test_a_chunk_damaged_part_way_stops_the_reading_there(ordered, tmp_path):
    bag = ordered
    out = tmp_path / "flipped"
    out.mkdir()
    mcap = next(bag.glob("*.mcap"))
    data = bytearray(mcap.read_bytes())
    middle = len(data) // 2
    data[middle:middle + 64] = bytes(64)          # inside a chunk: its CRC fails
    (out / mcap.name).write_bytes(bytes(data))
    run = load_run(out)
    assert run.stopped is not None and "CRC" in run.stopped.reason
    assert run.stopped.byte_offset is not None and run.stopped.byte_offset < middle
    assert run.stopped.rig_time_s is not None and 0 < run.stopped.rig_time_s < 24.0


def test_the_table_of_a_damaged_bag_says_where_it_stopped(ordered, tmp_path):
    bag = ordered
    from tbm_rig_ros.analysis import analysis_text
    text = analysis_text(analyse_bag(_cut(bag, tmp_path, 0.8)))
    assert "incomplete bag: read up to the damage (at rig time" in text


def _benchmark():
    spec = importlib.util.spec_from_file_location("benchmark_analyse", BENCHMARK)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_benchmark_path_on_a_short_bag_stays_within_its_budget(tmp_path):
    bench = _benchmark()
    bag = bench.write_bag(tmp_path / "bag", hours=10 / 3600)
    result = bench.measure(bag, memory_mb=384, repeats=1)
    assert result["peak_rss_mb"] <= 384
    assert result["bag_mb"] > 1.0 and result["reader"]["mb_per_s"] > 0 and result["mb_per_s"] > 0
    rows = {q: (m, p) for q, m, p in result["rows"]}
    assert rows["/rig/sensors/dh5980_x/accel RMS"][1] is not None

"""`load_run` reads payloads column-wise in batches (`recorded.BATCH`, `FlatLayout.columns`,
`parse_accel_rows`) and one at a time where a run of payloads differs in length or layout. The
oracle is rosbags' own deserialisation of every message of the bag."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tbm_rig_ros.analysis import recorded
from tbm_rig_ros.analysis.recorded import BEARING_FIELDS, PLC_FIELDS, load_run
from tbm_rig_ros.bag import BagReader
from tbm_rig_ros.bag.typestore import MessageDecoder

SAMPLE_BAG = Path(__file__).parents[2] / "bags" / "sample" / "bag"


def decoded(bag: Path, topic: str) -> list:
    with BagReader(bag) as reader:
        decoder = MessageDecoder.for_bag(reader)
        return [decoder.decode(m, i) for i, m in enumerate(reader.messages([topic]), 1)]


def stamp(msg) -> int:
    return msg.header.stamp.sec * 1_000_000_000 + msg.header.stamp.nanosec


@pytest.fixture(params=[recorded.BATCH, 7, 1, "per-message"],
                ids=["batch", "small-batches", "batches-of-one", "per-message"])
def run(request, monkeypatch):
    """The sample bag read in batches of the default size, of 7 (runs cut at odd places), of 1,
    and with the column readers refusing every run (the one-at-a-time path throughout)."""
    if request.param == "per-message":
        monkeypatch.setattr(recorded.FlatLayout, "columns", lambda self, rows: None)
        monkeypatch.setattr(recorded, "parse_accel_rows", lambda rows: None)
    else:
        monkeypatch.setattr(recorded, "BATCH", request.param)
    return load_run(SAMPLE_BAG)


def test_rows_whose_strings_differ_in_length_are_not_read_as_columns() -> None:
    """Two payloads of one length whose two strings trade lengths ('ab','c' and 'a','bc')."""
    fields = [("header.stamp.sec", "int32"), ("a", "string"), ("b", "string"), ("x", "float64")]
    layout = recorded.FlatLayout(fields, ("x", "a"))

    def payload(a: str, b: str, x: float) -> bytes:
        body = (7).to_bytes(4, "little")
        for text in (a, b):
            body += b"\0" * (-len(body) % 4) + (len(text) + 1).to_bytes(4, "little") + text.encode() + b"\0"
        body += b"\0" * (-len(body) % 8) + np.float64(x).tobytes()
        return b"\0\x01\0\0" + body

    same = np.frombuffer(payload("ab", "c", 1.5) + payload("xy", "z", 2.5), np.uint8).reshape(2, -1)
    traded = np.frombuffer(payload("ab", "c", 1.5) + payload("a", "bc", 2.5), np.uint8).reshape(2, -1)
    columns = layout.columns(same)
    assert columns["x"].tolist() == [1.5, 2.5] and columns["a"] == ["ab", "xy"]
    assert layout.read(payload("a", "bc", 2.5)) == (2.5, "a")
    assert layout.columns(traded) is None


def test_the_sample_bags_plc_states_vary_in_length_so_both_paths_are_taken() -> None:
    with BagReader(SAMPLE_BAG) as reader:
        lengths = {len(m.data) for m in reader.messages(["/rig/plc/state"])}
    assert len(lengths) > 1


def test_state_fields_equal_rosbags(run) -> None:
    for topic, series, fields in (("/rig/plc/state", run.plc, PLC_FIELDS),
                                  ("/rig/bearing/state", run.bearing, BEARING_FIELDS)):
        msgs = decoded(SAMPLE_BAG, topic)
        assert series.stamps_ns.tolist() == [stamp(m) for m in msgs], topic
        for name in fields:
            assert series.values[name].tolist() == [float(getattr(m, name)) for m in msgs], (topic, name)
        assert run.stats[topic].last_sequence == msgs[-1].sequence
    names = {m.program_name for m in decoded(SAMPLE_BAG, "/rig/plc/state") if m.program_name}
    assert set(run.program_names) == names


def test_accelerometer_blocks_and_samples_equal_rosbags(run) -> None:
    for topic, acc in run.accel.items():
        msgs = decoded(SAMPLE_BAG, topic)
        assert acc.block_stamps_ns.tolist() == [stamp(m) for m in msgs]
        assert acc.block_sequences.tolist() == [m.sequence for m in msgs]
        assert acc.block_sizes.tolist() == [len(m.samples_mps2) for m in msgs]
        want = np.concatenate([np.asarray(m.samples_mps2, dtype=np.float32) for m in msgs]).astype(float)
        np.testing.assert_array_equal(acc.samples_mps2[0:acc.samples_mps2.size], want)


def test_temperatures_equal_rosbags(run) -> None:
    for topic, series in run.temperature.items():
        msgs = decoded(SAMPLE_BAG, topic)
        assert series.values["temperature"].tolist() == [m.temperature for m in msgs]
        assert series.stamps_ns.tolist() == [stamp(m) for m in msgs]

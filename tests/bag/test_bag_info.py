"""bag_info / `tbm-rig bag info`: ros2 bag info's layout; one clear BagError for bad files."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from mcap.reader import SeekingReader
from mcap.writer import Writer

from tbm_rig_ros.cli import bag as cli_bag
from tbm_rig_ros.bag import BagError, BagReader, BagWriter, bag_info, recover_bag

S = 1_000_000_000
T0 = 1_700_000_000 * S
SAMPLE = Path(__file__).resolve().parents[2] / "bags" / "sample" / "bag"


def test_info_layout(tmp_path, make_two_topic_bag):
    path = make_two_topic_bag(tmp_path / "b", count=5)
    text = bag_info(path)
    lines = text.splitlines()
    assert lines[0] == ""
    assert lines[1] == "Files:             b_0.mcap"
    assert re.fullmatch(r"Bag size:          \d+\.\d KiB", lines[2])
    assert lines[3] == "Storage id:        mcap"
    assert lines[4] == "ROS Distro:        jazzy"
    assert lines[5] == "Duration:          4.000000500s"
    assert re.fullmatch(r"Start:             \w{3} [ \d]\d \d{4} \d\d:\d\d:\d\d\.000 "
                        r"\(1700000000\.000000000\)", lines[6])
    assert lines[7].endswith("(1700000004.000000500)")
    assert lines[8] == "Messages:          10"
    assert ("Topic information: Topic: /rig/temp | Type: sensor_msgs/msg/Temperature | "
            "Count: 5 | Serialization Format: cdr") in lines
    assert any(line.strip().startswith("QoS: reliability: best_effort, durability: volatile, "
                                       "history: keep_last (5)") for line in lines)
    assert "Custom data:       rig: tbm-a" in lines and " " * 19 + "run: 7" in lines


def test_info_of_a_split_bag_lists_every_file(tmp_path, fake_temperature_cdr):
    with BagWriter(tmp_path / "s", max_bag_duration_ns=S) as bag:
        bag.add_topic("/a", "sensor_msgs/msg/Temperature")
        for i in range(5):
            bag.write("/a", fake_temperature_cdr(1.0), T0 + i * S)
    lines = bag_info(tmp_path / "s").splitlines()
    assert lines[1:4] == ["Files:             s_0.mcap", " " * 19 + "s_1.mcap",
                          " " * 19 + "s_2.mcap"]
    assert "Messages:          5" in lines


def test_info_of_the_sample_bag(capsys):
    assert cli_bag.main(["info", str(SAMPLE)]) == 0
    out = capsys.readouterr().out
    # issue 25's re-recording: 2234 -> 2398 messages, 370 -> 394 /clock (the PLC ticks ahead: 413 states)
    assert "Files:             bag_0.mcap" in out and "Messages:          2398" in out
    assert "Topic: /clock | Type: rosgraph_msgs/msg/Clock | Count: 394" in out


def write_wrong_schema(path: Path, encoding: str, text: bytes) -> Path:
    """A bag directory whose only channel has a bad schema."""
    path.mkdir()
    file = path / f"{path.name}_0.mcap"
    with file.open("wb") as stream:
        writer = Writer(stream)
        writer.start(profile="ros2", library="test")
        schema = writer.register_schema("bad_msgs/msg/Bad", encoding, text)
        channel = writer.register_channel("/bad", "cdr", schema, {})
        writer.add_message(channel, T0, b"\x00\x01\x00\x00" + bytes(4), T0)
        writer.finish()
    return file


WRONG_SCHEMAS = {
    "unparseable": ("ros2msg", b"int32 x\nthis is ( not a field {{\n", "cannot"),
    "garbage": ("ros2msg", b"\xff\xfe((((", "cannot"),
    "jsonschema": ("jsonschema", b'{"type": "object"}', "schema encoding 'jsonschema'"),
    "empty-encoding": ("", b"int32 x\n", "schema encoding ''"),
}


@pytest.mark.parametrize("case", sorted(WRONG_SCHEMAS))
def test_wrong_schema_is_one_clear_bag_error(tmp_path, run_quickly, capsys, case):
    encoding, text, match = WRONG_SCHEMAS[case]
    file = write_wrong_schema(tmp_path / "w", encoding, text)
    for action in (lambda: BagReader(tmp_path / "w"), lambda: bag_info(tmp_path / "w"),
                   lambda: recover_bag(tmp_path / "w")):
        with pytest.raises(BagError, match=re.escape(match)) as info:
            run_quickly(action)
        assert str(file) in str(info.value) and "/bad" in str(info.value)
    assert sorted(p.name for p in (tmp_path / "w").iterdir()) == ["w_0.mcap"]  # untouched
    assert cli_bag.main(["info", str(tmp_path / "w")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(file) in err and "Traceback" not in err


def damage(kind: str, file: Path) -> None:
    data = file.read_bytes()
    if kind == "truncated":
        file.write_bytes(data[: len(data) // 2])
    elif kind == "zero-length":
        file.write_bytes(b"")
    elif kind == "corrupt-chunk":  # 16 bytes in the middle of the first chunk
        with file.open("rb") as f:
            chunk = SeekingReader(f).get_summary().chunk_indexes[0]
        middle = chunk.chunk_start_offset + chunk.chunk_length // 2
        file.write_bytes(data[:middle] + b"\xde\xad\xbe\xef" * 4 + data[middle + 16:])


@pytest.mark.parametrize("kind", ["truncated", "zero-length", "corrupt-chunk"])
def test_bad_files_give_one_line_errors(tmp_path, make_two_topic_bag, run_quickly, capsys, kind):
    path = make_two_topic_bag(tmp_path / "b", count=40, chunk_size=400)
    file = path / "b_0.mcap"
    damage(kind, file)
    with pytest.raises(BagError) as info:
        run_quickly(lambda: bag_info(path))
    assert str(file) in str(info.value)
    assert cli_bag.main(["info", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(file) in err and "Traceback" not in err


def test_bag_without_subcommand_prints_usage(capsys):
    assert cli_bag.main([]) == 2
    assert "info" in capsys.readouterr().err

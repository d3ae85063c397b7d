"""One clear error for a damaged bag or one whose schema does not match its payloads.

Every reading path (analyse, bag info, play, recover) gives the bag layer's BagError naming
the bag, the topic, the message and what is wrong; the CLIs print it in one line and exit
non-zero (analyse and bag: 1, play: 2), without a traceback.
"""

from __future__ import annotations

import re
import struct
import subprocess
import sys
from pathlib import Path

import pytest
from mcap.reader import make_reader

from tbm_rig_ros import cli
from tbm_rig_ros.cli import bag as cli_bag, play as cli_play
from tbm_rig_ros.transport import play
from tbm_rig_ros.analysis import AnalysisError, load_run
from tbm_rig_ros.analysis.recorded import UnreadableBagError
from tbm_rig_ros.bag import BagError, BagReader, BagWriter, bag_info, message_definition, recover_bag
from tbm_rig_ros.bag.typestore import MessageDecoder

SAMPLE = Path(__file__).resolve().parents[2] / "bags" / "sample" / "bag"
ACCEL_TOPIC = "/rig/sensors/dh5980_x/accel"
ACCEL = "tbm_rig_msgs/msg/AccelBlock"
KEPT = ("/rig/plc/state", ACCEL_TOPIC, "/rig/sensors/thermo_body/temperature")
FLOAT_SEQUENCE = "float32[] samples_mps2"
VARIANTS = {
    "float64[] for float32[]": (FLOAT_SEQUENCE, "float64[] samples_mps2",
                                "field samples_mps2 (sequence of 1000 float64) needs 8000 "
                                "bytes at offset 72, 3996 left"),
    "field missing": ("float64 sample_rate_hz", "", "bytes left over after the last field"),
    "field added": (FLOAT_SEQUENCE, FLOAT_SEQUENCE + "\nfloat64 gain",
                    "field gain (float64) needs 8 bytes at offset 4072, 0 left"),
}


def sample_messages(count: int = 15):
    """The first ``count`` messages of three topics of the sample bag (real payloads)."""
    with BagReader(SAMPLE) as sample:
        types = {t: sample.topics[t].type for t in KEPT}
        seen: dict[str, int] = {}
        picked = []
        for message in sample.messages(list(KEPT)):
            if seen.get(message.topic, 0) < count:
                picked.append(message)
                seen[message.topic] = seen.get(message.topic, 0) + 1
    return types, picked


def write_bag(path: Path, accel_definition: str | None = None, chunk_size: int = 20_000) -> Path:
    """A bag of real rig payloads; ``accel_definition`` replaces AccelBlock's schema text."""
    types, picked = sample_messages()
    with BagWriter(path, chunk_size=chunk_size) as bag:
        for topic in KEPT:
            bag.add_topic(topic, types[topic],
                          definition=accel_definition if topic == ACCEL_TOPIC else None)
        for m in picked:
            bag.write(m.topic, m.data, m.log_time_ns, m.publish_time_ns, m.sequence)
    return path


@pytest.fixture(params=sorted(VARIANTS))
def mismatched(request, tmp_path) -> tuple[Path, str]:
    """(bag whose AccelBlock schema does not match its payloads, expected detail)."""
    old, new, detail = VARIANTS[request.param]
    definition = message_definition(ACCEL)
    assert old in definition
    return write_bag(tmp_path / "m", definition.replace(old, new, 1)), detail


def expect_clear(error: BaseException, path: Path, detail: str) -> None:
    text = str(error)
    assert isinstance(error, BagError), repr(error)
    assert str(path) in text and f"topic {ACCEL_TOPIC} message 1 " in text, text
    assert f"payload does not match schema {ACCEL}: " in text and detail in text, text
    assert "\n" not in text


def one_line(err: str) -> str:
    assert err.count("\n") == 1 and "Traceback" not in err, err
    return err


def test_reader_and_decoder(mismatched):
    path, detail = mismatched
    with BagReader(path) as bag, pytest.raises(BagError) as info:
        for _ in MessageDecoder.for_bag(bag).checked(bag.messages()):
            pass
    expect_clear(info.value, path, detail)


def test_analyse(mismatched, capsys):
    path, detail = mismatched
    with pytest.raises(BagError) as info:
        load_run(path)
    assert isinstance(info.value, AnalysisError) and isinstance(info.value, UnreadableBagError)
    expect_clear(info.value.__cause__, path, detail)
    assert cli.main(["analyse", str(path)]) == 2
    err = one_line(capsys.readouterr().err)
    assert err.startswith("tbm-rig analyse: cannot read bag") and detail in err


def test_bag_info(mismatched, capsys):
    path, detail = mismatched
    with pytest.raises(BagError) as info:
        bag_info(path)
    expect_clear(info.value, path, detail)
    assert cli_bag.main(["info", str(path)]) == 2
    assert detail in one_line(capsys.readouterr().err)


def test_play(mismatched, capsys):
    path, detail = mismatched
    with BagReader(path) as bag:
        with pytest.raises(BagError) as info:
            play.check_bag(bag, [ACCEL_TOPIC])
        expect_clear(info.value, path, detail)
        play.check_bag(bag, ["/rig/plc/state"])  # the other topics are fine
        with pytest.raises(BagError) as info:
            list(play.checked_messages(bag, list(bag.topics)))
        expect_clear(info.value, path, detail)
    assert cli_play.main([str(path)]) == 2  # before ROS starts
    err = one_line(capsys.readouterr().err)
    assert err.startswith("tbm-rig play: bag ") and detail in err


def test_recover(mismatched, capsys):
    path, detail = mismatched
    before = {p.name: p.read_bytes() for p in path.iterdir()}
    with pytest.raises(BagError) as info:
        recover_bag(path)
    expect_clear(info.value, path, detail)
    assert {p.name: p.read_bytes() for p in path.iterdir()} == before  # untouched
    assert cli_bag.main(["recover", str(path)]) == 2
    assert detail in one_line(capsys.readouterr().err)


def test_recover_of_a_killed_bag_with_a_mismatched_schema(mismatched):
    """The schema copy in the data section is all there is: it is used, and it mismatches."""
    path, detail = mismatched
    file = next(path.glob("*.mcap"))
    file.write_bytes(file.read_bytes()[: file.stat().st_size * 2 // 3])
    with pytest.raises(BagError) as info:
        recover_bag(path)
    expect_clear(info.value, path, detail)


def test_the_message_number_is_the_topics(tmp_path):
    """The 17th temperature message is cut short: the error names it, not the first."""
    types, picked = sample_messages(count=25)
    temperature = "/rig/sensors/thermo_body/temperature"
    path = tmp_path / "n"
    with BagWriter(path) as bag:
        bag.add_topic(temperature, types[temperature])
        number = 0
        for m in picked:
            if m.topic == temperature:
                number += 1
                data = m.data[:-8] if number == 17 else m.data
                bag.write(m.topic, data, m.log_time_ns, m.publish_time_ns, m.sequence)
    with pytest.raises(BagError, match=re.escape(
            f"topic {temperature} message 17 (log time ")) as info:
        bag_info(path)
    assert "field variance (float64) needs 8 bytes at offset" in str(info.value)


def test_payload_without_cdr_header(tmp_path):
    path = tmp_path / "h"
    with BagWriter(path) as bag:
        bag.add_topic("/clock", "rosgraph_msgs/msg/Clock")
        bag.write("/clock", b"\x07\x07", 5)
    with pytest.raises(BagError, match=r"/clock message 1 \(log time 5 ns\): payload does not "
                                       r"match schema rosgraph_msgs/msg/Clock: no CDR "
                                       r"encapsulation header \(starts with 0707"):
        bag_info(path)


# --- damaged bags, the same paths ---------------------------------------------------------

@pytest.fixture()
def damaged(tmp_path) -> tuple[Path, int]:
    """A healthy-looking bag whose middle chunk fails its CRC: (bag, chunk offset). The middle (of 16
    chunks; the third before issue 25's re-recording): in today's sample the first messages of the
    recorded topics share log time 0 over the first three chunks, and reading a topic's first
    message in log-time order opens every chunk that starts at it."""
    path = write_bag(tmp_path / "d", chunk_size=6000)
    file = next(path.glob("*.mcap"))
    with file.open("rb") as stream:
        indexes = make_reader(stream).get_summary().chunk_indexes
        chunk = indexes[len(indexes) // 2]
    data = bytearray(file.read_bytes())
    data[chunk.chunk_start_offset + chunk.chunk_length - 3] ^= 0x10
    file.write_bytes(bytes(data))
    return path, chunk.chunk_start_offset


def test_damaged_bag_on_every_reading_path(damaged, capsys):
    path, offset = damaged
    file = next(path.glob("*.mcap"))
    where = f"{file} is corrupt (chunk at byte {offset}): chunk fails its CRC"
    run = load_run(path)  # the analyser reads up to the damage (issue 17) and says where it stopped
    assert run.stopped is not None and where in run.stopped.reason and run.stopped.byte_offset == offset
    assert cli.main(["analyse", str(path)]) == 2  # what precedes the damage holds no hold to compare
    err = one_line(capsys.readouterr().err)
    assert "never held a set-point" in err and "incomplete bag: read up to the damage" in err and where in err
    assert cli_bag.main(["info", str(path)]) == 2
    assert where in one_line(capsys.readouterr().err)
    with BagReader(path) as bag:
        play.check_bag(bag, list(bag.topics))  # the first chunks are fine ...
        with pytest.raises(BagError, match=re.escape(where)):
            list(play.checked_messages(bag, list(bag.topics)))  # ... playback stops at it
    report = recover_bag(path)  # recover repairs it
    assert report.partial and read_all_count(path) < 45


def read_all_count(path: Path) -> int:
    with BagReader(path) as bag:
        return sum(1 for _ in MessageDecoder.for_bag(bag).checked(bag.messages()))


def test_play_cli_on_a_truncated_bag_exits_before_ros(tmp_path, capsys):
    path = write_bag(tmp_path / "t")
    file = next(path.glob("*.mcap"))
    file.write_bytes(file.read_bytes()[:5000])
    assert cli_play.main([str(path)]) == 2
    err = one_line(capsys.readouterr().err)
    assert "truncated" in err and str(file) in err


def test_summary_statistics_must_match_the_chunks(tmp_path):
    """A summary whose CRC is absent cannot vouch for its counts: a full pass checks them."""
    path = write_bag(tmp_path / "s")
    file = next(path.glob("*.mcap"))
    data = bytearray(file.read_bytes())
    footer = len(data) - 8 - 29
    summary_start = struct.unpack_from("<Q", data, footer + 9)[0]
    stats = summary_start
    while data[stats] != 0x0B:  # walk the summary's records to the Statistics record
        stats += 9 + struct.unpack_from("<Q", data, stats + 1)[0]
    first_count = stats + 9 + 8 + 2 + 4 * 4 + 8 + 8 + 4 + 2  # channel_message_counts[0]
    data[first_count] += 1  # one message more on that channel than its chunks hold
    struct.pack_into("<I", data, footer + 9 + 16, 0)  # no summary CRC
    file.write_bytes(bytes(data))
    with pytest.raises(BagError, match=r"summary statistics\): they count \d+ messages"):
        bag_info(path)


def test_player_node_refuses_a_mismatched_bag(tmp_path, ros_env):
    """The node run on its own (ros2 run / launch) checks the bag before publishing too."""
    old, new, detail = VARIANTS["float64[] for float32[]"]
    path = write_bag(tmp_path / "p", message_definition(ACCEL).replace(old, new, 1))
    done = subprocess.run([sys.executable, "-m", "tbm_rig_ros.nodes.player", "--ros-args",
                           "-p", f"bag:={path}"], capture_output=True, text=True, timeout=120,
                          env=ros_env, check=False)
    assert done.returncode != 0
    assert f"player: bag {path} topic {ACCEL_TOPIC} message 1 " in done.stderr, done.stderr
    assert detail in done.stderr and "Traceback" not in done.stderr

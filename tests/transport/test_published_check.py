"""The bag checked against its publishers' own accounts: equal, or each difference named."""

from __future__ import annotations

import struct

from tbm_rig_ros.bag import BagWriter
from tbm_rig_ros.transport.published_check import check_published, logged_counts

T0 = 1_700_000_000_000_000_000
OUTPUT = """[bearing_sim] [INFO] [1.0] [bearing_sim]: published /rig/bearing/state: 3 messages (recorder: all taken)
[plc] [INFO] [1.1] [plc]: published /rig/plc/state: 2 messages
"""


def clock_cdr(sec: int) -> bytes:
    return b"\x00\x01\x00\x00" + struct.pack("<iI", sec, 0)


def bag_of(path, counts: dict[str, int], custom: dict[str, str]):
    with BagWriter(path, custom_data=custom) as bag:
        for topic, n in counts.items():
            bag.add_topic(topic, "rosgraph_msgs/msg/Clock")
            for i in range(n):
                bag.write(topic, clock_cdr(i), T0 + i, sequence=i + 1)
    return path


def verdict(state: str, plc: str, **extra: str) -> dict[str, str]:
    out = {}
    for topic, n in (("/rig/bearing/state", state), ("/rig/plc/state", plc)):
        out |= {f"recorder.published.{topic}": n, f"recorder.missing.{topic}": "0",
                f"recorder.before_recording.{topic}": "0"}
    return out | extra


def test_the_logged_lines_are_read_per_topic_and_summed_over_nodes():
    twice = OUTPUT + "[other] published /rig/plc/state: 5 messages\n"
    assert logged_counts(twice) == {"/rig/bearing/state": 3, "/rig/plc/state": 7}


def test_equal_counts_pass(tmp_path):
    bag = bag_of(tmp_path / "b", {"/rig/bearing/state": 3, "/rig/plc/state": 2}, verdict("3", "2"))
    assert check_published(bag, OUTPUT) == []


def test_a_lost_tail_is_named_with_both_counts(tmp_path):
    bag = bag_of(tmp_path / "b", {"/rig/bearing/state": 2, "/rig/plc/state": 2},
                 verdict("3", "2") | {"recorder.missing./rig/bearing/state": "1"})
    assert check_published(bag, OUTPUT) == [
        "/rig/bearing/state: published 3, recorded 2",
        "/rig/bearing/state: custom data recorder.missing./rig/bearing/state='1', expected '0'"]


def test_a_topic_missing_from_the_bag_and_an_unreported_publisher_are_named(tmp_path):
    bag = bag_of(tmp_path / "b", {"/rig/bearing/state": 3},
                 verdict("3", "2") | {"recorder.unreported./rig/plc/state": "/plc"})
    assert check_published(bag, OUTPUT) == [
        "/rig/plc/state: published 2, recorded 0",
        "/rig/plc/state: publishers that did not report: /plc"]


def test_no_logged_count_is_a_problem(tmp_path):
    bag = bag_of(tmp_path / "b", {"/rig/bearing/state": 3}, {})
    assert check_published(bag, "nothing here") == ["no publisher logged its count"]


def test_a_topic_with_nothing_published_needs_no_count_from_the_recorder(tmp_path):
    # a run stopped before the recorder discovered the probe: it published 0, the bag holds 0
    output = OUTPUT + "[thermo_body] published /rig/sensors/thermo_body/temperature: 0 messages\n"
    bag = bag_of(tmp_path / "b", {"/rig/bearing/state": 3, "/rig/plc/state": 2}, verdict("3", "2"))
    assert check_published(bag, output) == []

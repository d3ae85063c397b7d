"""The end-of-run arithmetic: what a node published against what the recorder took, per writer."""

import pytest

from tbm_rig_ros.transport.accounting import TopicCounts
from tbm_rig_ros.transport.end_of_run import (Gate, PublisherReport, RecordingLedger, format_gates,
                                              parse_gates, published_custom_data)
from tbm_rig_ros.transport.errors import SelectionError

A, B, K = b"A" * 16, b"B" * 16, b"K" * 16
SIM, PROBE = "/bearing_sim", "/thermo_body"


def taken(pairs) -> TopicCounts:
    counts = TopicCounts()
    for gid, sequence in pairs:
        counts.on_received(gid, sequence)
    return counts


def ledger_with(*reports: PublisherReport) -> RecordingLedger:
    ledger = RecordingLedger()
    for report in reports:
        ledger.on_report(report)
    return ledger


def test_all_taken_is_complete():
    counts = {"/s": taken((A, s) for s in range(1, 121))}
    verdict = ledger_with(PublisherReport(SIM, {"/s": 120}, {"/s": (A,)})).verdict(
        PublisherReport(SIM, {"/s": 120}, {"/s": (A,)}), counts)
    assert verdict.complete and verdict.missing == {"/s": 0} and verdict.before_recording == {"/s": 0}
    assert verdict.line() == "all taken: 120 messages on 1 topics"


def test_a_lost_tail_is_missing_and_named():
    # 120 published, the last 17 never taken: no gap shows it, the count does
    report = PublisherReport(SIM, {"/s": 120}, {"/s": (A,)})
    verdict = ledger_with(report).verdict(report, {"/s": taken((A, s) for s in range(1, 104))})
    assert not verdict.complete and verdict.missing == {"/s": 17}
    assert verdict.line() == "missing: /s 17"


def test_a_late_recorder_counts_the_head_as_published_before_recording_not_missing():
    report = PublisherReport(SIM, {"/s": 120}, {"/s": (A,)})
    verdict = ledger_with(report).verdict(report, {"/s": taken((A, s) for s in range(18, 121))})
    assert verdict.before_recording == {"/s": 17} and verdict.missing == {"/s": 0}


def test_gaps_and_tail_add_up():
    report = PublisherReport(SIM, {"/s": 100}, {"/s": (A,)})
    kept = [s for s in range(1, 96) if s not in (10, 11, 50)]  # 3 lost in gaps, 96..100 the tail
    verdict = ledger_with(report).verdict(report, {"/s": taken((A, s) for s in kept)})
    assert verdict.missing == {"/s": 3 + 5}


def test_a_writer_nothing_was_taken_from_is_all_missing():
    report = PublisherReport(SIM, {"/s": 9}, {"/s": (A,)})
    verdict = ledger_with(report).verdict(report, {"/s": taken([(B, 1)])})
    assert verdict.missing == {"/s": 9} and verdict.before_recording == {"/s": 0}


def test_topics_not_recorded_are_left_out():
    report = PublisherReport(SIM, {"/s": 5, "/not_recorded": 7}, {"/s": (A,), "/not_recorded": (B,)})
    verdict = ledger_with(report).verdict(report, {"/s": taken((A, s) for s in range(1, 6))})
    assert dict(verdict.published) == {"/s": 5} and verdict.complete


def test_another_publisher_on_the_topic_does_not_hide_a_missing_message():
    # the probe and a second node both publish /t; the probe's last message is missing
    probe = PublisherReport(PROBE, {"/t": 3}, {"/t": (A,)})
    other = PublisherReport("/other", {"/t": 4}, {"/t": (B,)})
    counts = {"/t": taken([(A, 1), (B, 1), (A, 2), (B, 2), (B, 3), (B, 4)])}
    verdicts = ledger_with(probe, other).verdicts(counts)
    assert verdicts[PROBE].missing == {"/t": 1} and verdicts["/other"].complete


def test_writers_come_from_the_report_else_from_the_graph():
    ledger = RecordingLedger()
    ledger.on_writer("/s", A, SIM)
    ledger.on_writer("/s", A, "_NODE_NAMESPACE_UNKNOWN_/_NODE_NAME_UNKNOWN_")  # never replaces
    assert ledger.writers_of(SIM, "/s") == [A]
    ledger.on_report(PublisherReport(SIM, {"/s": 2}, {"/s": (B,)}))  # a respawned node: its writer now
    assert ledger.writers_of(SIM, "/s") == [B]


def test_a_node_that_did_not_report_is_named_and_counts_nothing_missing():
    ledger = ledger_with(PublisherReport(SIM, {"/s": 2}, {"/s": (A,)}))
    ledger.on_writer("/s", A, SIM)
    ledger.on_writer("/t", K, "/killed")
    ledger.on_writer("/recording/published", B, "/killed")
    counts = {"/s": taken([(A, 1), (A, 2)]), "/t": taken([(K, 1)]), "/recording/published": taken([(B, 1)])}
    assert ledger.unreported(counts, ignore=["/recording/published"]) == {"/t": ["/killed"]}
    data = published_custom_data(ledger.verdicts(counts), ledger.unreported(counts, ["/recording/published"]))
    assert data == {"recorder.published_by./bearing_sim./s": "2", "recorder.published./s": "2",
                    "recorder.before_recording./s": "0", "recorder.missing./s": "0",
                    "recorder.unreported./t": "/killed"}


def test_custom_data_sums_the_publishers_of_a_topic():
    ledger = ledger_with(PublisherReport(SIM, {"/t": 3}, {"/t": (A,)}),
                         PublisherReport(PROBE, {"/t": 4}, {"/t": (B,)}))
    counts = {"/t": taken([(A, 2), (A, 3), (B, 1), (B, 2)])}  # A's first before recording, B's tail missing
    data = published_custom_data(ledger.verdicts(counts), {})
    assert (data["recorder.published./t"], data["recorder.before_recording./t"],
            data["recorder.missing./t"]) == ("7", "1", "2")


def test_a_report_round_trips_through_its_key_values():
    report = PublisherReport("/cutter_01/plc", {"/cutter_01/rig/plc/state": 1234}, {"/cutter_01/rig/plc/state": (A, B)})
    pairs = report.pairs()
    assert pairs == [("/cutter_01/rig/plc/state", "1234"),
                     ("writers:/cutter_01/rig/plc/state", A.hex() + "," + B.hex())]
    assert PublisherReport.from_pairs("/cutter_01/plc", pairs) == report


@pytest.mark.parametrize(("node", "pairs", "match"), [
    ("plc", [], "node='plc' refused: a fully qualified node name"),
    ("/plc", [("/t", "12x")], r"/t='12x' refused: a count is an int >= 0"),
    ("/plc", [("/t", "-1")], r"count of /t=-1 refused: an int >= 0"),
    ("/plc", [("writers:/t", "zz")], r"writers:/t='zz' refused"),
])
def test_a_malformed_report_is_refused_by_name(node, pairs, match):
    with pytest.raises(ValueError, match=match):
        PublisherReport.from_pairs(node, pairs)


def test_gates_round_trip_and_bad_entries_are_named():
    gates = {"/rig/plc/state": Gate(2, frozenset({"/recorder"})), "/clock": Gate(5)}
    assert parse_gates(format_gates(gates)) == gates
    assert format_gates(gates) == ["/clock=5", "/rig/plc/state=2:/recorder"]
    assert parse_gates([""]) == {}
    for bad in ("rig/plc/state=2", "/rig/plc/state", "/t=0", "/t=1001", "/t=", "/t=2:recorder", "/t=2:/"):
        with pytest.raises(SelectionError, match=rf"await_subscribers entry '{bad}' refused: allowed"):
            parse_gates([bad])

"""Loss accounting per publisher: only real gaps in one publisher's sequence count as lost."""

from tbm_rig_ros.transport.accounting import TopicCounts, accounting_custom_data

A, B, C = b"A" * 16, b"B" * 16, b"C" * 16


def counts_of(pairs) -> TopicCounts:
    counts = TopicCounts()
    for gid, sequence in pairs:
        counts.on_received(gid, sequence)
    return counts


def test_two_lossless_publishers_interleaved_lose_nothing():
    # A is far ahead of B (started earlier): the numbers jump by thousands between messages
    pairs = [pair for k in range(100) for pair in ((A, 9001 + k), (B, 1 + k))]
    counts = counts_of(pairs)
    assert (counts.received, counts.lost, counts.publishers) == (200, 0, 2)


def test_restarted_publisher_is_a_new_publisher_not_a_loss():
    counts = counts_of([(A, s) for s in range(1, 501)] + [(C, s) for s in range(1, 11)])
    assert (counts.received, counts.lost, counts.publishers) == (510, 0, 2)


def test_late_joined_publisher_starting_high_is_not_a_loss():
    counts = counts_of([(A, s) for s in range(4000, 4010)])
    assert (counts.lost, counts.publishers) == (0, 1)


def test_real_drops_give_the_exact_count_per_publisher():
    kept_a = [s for s in range(1, 101) if s not in (5, 6, 7, 50)]       # 4 lost
    kept_b = [s for s in range(1, 31) if s % 10 != 0 or s == 30]        # 10 and 20 lost
    counts = counts_of([(A, s) for s in kept_a] + [(B, s) for s in kept_b])
    assert (counts.received, counts.lost) == (96 + 28, 6)


def test_reordered_or_repeated_sample_is_received_not_lost():
    counts = counts_of([(A, 1), (A, 3), (A, 2), (A, 3), (A, 4)])
    assert (counts.received, counts.lost) == (5, 1)


def test_unsupported_sequence_numbers_count_no_loss():
    counts = counts_of([(A, 0), (A, 0), (A, 0)])
    assert (counts.received, counts.lost, counts.publishers) == (3, 0, 1)


def test_custom_data_keys():
    counts = counts_of([(A, 1), (A, 3), (B, 7)])
    counts.written = 3
    assert accounting_custom_data({"/t": counts}) == {
        "recorder.received./t": "3", "recorder.written./t": "3", "recorder.lost./t": "1",
        "recorder.publishers./t": "2"}


def test_a_late_sample_does_not_move_the_publishers_last_number_back():
    # 5 reveals 2, 3, 4 as lost; the late 3 is received, not a loss, and leaves the last at 5, so 6
    # follows without a gap: 3 lost. A rule that moved the last back to 3 would count 4, 5 again (5).
    counts = counts_of([(A, 1), (A, 5), (A, 3), (A, 6)])
    assert (counts.received, counts.lost, counts.last_sequence_by_publisher[A]) == (4, 3, 6)
    assert counts.first_sequence_by_publisher[A] == 1 and counts.lost_by_publisher[A] == 3

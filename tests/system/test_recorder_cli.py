"""System tests of `tbm-rig record` (cli_record): late topics, accounting, crash bound."""

from __future__ import annotations

import os
import signal
import time

import pytest

from publishers import FLUSH_BOUND_S, FLUSH_PERIOD_S, publisher, record
from waiting import wait_until

from tbm_rig_ros.bag import BagError, BagReader, read_metadata, recover_bag
from tbm_rig_ros.model.fingerprint import VERSION_KEY, package_version

pytestmark = pytest.mark.system

def sequences(bag, topic: str, recover: bool = False) -> list[int]:
    """The topic's sequence numbers in the bag; [] while the bag is still empty."""
    try:
        with BagReader(bag, recover=recover) as reader:
            if topic not in reader.topics:
                return []
            return [m.sequence for m in reader.messages([topic])]
    except BagError:
        return []


def test_a_topic_appearing_after_start_is_recorded_and_accounted(tmp_path, ros_env):
    bag = tmp_path / "late"
    with record(ros_env, "-o", str(bag), "--all", "--custom-data", "rig=A") as rec:
        rec.wait_for_line(r"recording to ", timeout_s=30)
        with publisher("/late/accel", 100.0, ros_env) as pub:
            pub.wait_for_line("publishing", timeout_s=30)
            rec.wait_for_line(r"subscribed /late/accel \[tbm_rig_msgs/msg/AccelBlock\]", timeout_s=30)
            wait_until(lambda: len(sequences(bag, "/late/accel", recover=True)) >= 20, 30,
                       "20 messages of the late topic in the bag", lambda: time.sleep(0.05))
        rec.proc.send_signal(signal.SIGTERM)
        assert rec.proc.wait(timeout=30) == 0, rec.output()
        rec.wait_for_line(r"bag closed: ", timeout_s=5)
    seqs = sequences(bag, "/late/accel")
    assert len(seqs) >= 20 and seqs == list(range(seqs[0], seqs[0] + len(seqs)))
    custom = read_metadata(bag).custom_data
    assert custom["rig"] == "A" and custom[VERSION_KEY] == package_version()   # what made the bag
    assert custom["recorder.received./late/accel"] == str(len(seqs))
    assert custom["recorder.written./late/accel"] == str(len(seqs))
    assert custom["recorder.lost./late/accel"] == "0"
    assert "/rosout" not in BagReader(bag).topics


RATE_HZ = 200.0


@pytest.mark.parametrize("kill_delay_s", [0.0, 0.12, 0.24])
def test_sigkill_loses_at_most_one_flush_period(tmp_path, ros_env, record_property, kill_delay_s):
    bag = tmp_path / "killed"
    with publisher("/crash/accel", RATE_HZ, ros_env) as pub:
        pub.wait_for_line("publishing", timeout_s=30)
        with record(ros_env, "-o", str(bag), "/crash/accel",
                    "--flush-period", str(FLUSH_PERIOD_S)) as rec:
            rec.wait_for_line(r"subscribed /crash/accel", timeout_s=30)
            wait_until(lambda: len(sequences(bag, "/crash/accel", recover=True)) >= 300, 30,
                       "1.5 s of messages in the bag", lambda: time.sleep(0.05))
            # the bag just grew, i.e. a flush just happened: kill at some point of the next period
            deadline = time.monotonic() + kill_delay_s
            wait_until(lambda: time.monotonic() >= deadline, 5, "the kill moment", lambda: time.sleep(0.005))
            kill_ns = time.time_ns()
            os.killpg(rec.proc.pid, signal.SIGKILL)
            rec.proc.wait(timeout=10)
    recover_bag(bag)
    with BagReader(bag) as reader:
        messages = list(reader.messages(["/crash/accel"]))
    seqs = [m.sequence for m in messages]
    assert seqs == list(range(seqs[0], seqs[0] + len(seqs))), "gap inside the recovered data"
    lost_s = (kill_ns - messages[-1].log_time_ns) / 1e9
    record_property("sigkill_lost_s", lost_s)
    print(f"SIGKILL: {len(seqs)} recovered, last {lost_s * 1e3:.0f} ms "
          f"(≈ {lost_s * RATE_HZ:.0f} messages) lost")
    # lost: at most the flush bound of data, plus one message interval
    assert lost_s <= FLUSH_BOUND_S + 1 / RATE_HZ


def test_burst_then_silence_then_sigkill_keeps_the_bound_in_wall_time(tmp_path, ros_env):
    """A burst of 1 000 blocks (2 000 per second), then nothing: the flush timer puts the tail on
    disk within the wall-time bound although no further message arrives."""
    bag = tmp_path / "burst"
    with record(ros_env, "-o", str(bag), "/burst/accel", "--flush-period", str(FLUSH_PERIOD_S)) as rec:
        rec.wait_for_line(r"recording to ", timeout_s=30)
        with publisher("/burst/accel", 0.0, ros_env, burst=20, limit=1000) as pub:
            rec.wait_for_line(r"subscribed /burst/accel", timeout_s=30)
            pub.wait_for_line("done publishing 1000", timeout_s=30)
            silent_from = time.monotonic()
            deadline = silent_from + FLUSH_BOUND_S
            wait_until(lambda: time.monotonic() >= deadline, 5, "the kill moment",
                       lambda: time.sleep(0.005))
            os.killpg(rec.proc.pid, signal.SIGKILL)
            rec.proc.wait(timeout=10)
    recover_bag(bag)
    assert sequences(bag, "/burst/accel") == list(range(1, 1001))


def test_split_by_size_and_zstd_compression_pass_through(tmp_path, ros_env):
    bag = tmp_path / "split"
    with publisher("/split/accel", RATE_HZ, ros_env) as pub:
        pub.wait_for_line("publishing", timeout_s=30)
        with record(ros_env, "-o", str(bag), "/split/accel", "--max-bag-size", "20000",
                    "--compression", "zstd") as rec:
            rec.wait_for_line(r"subscribed /split/accel", timeout_s=30)
            wait_until(lambda: len(list(bag.glob("*.mcap"))) >= 3, 30, "the bag to split twice",
                       lambda: time.sleep(0.05))
            rec.proc.send_signal(signal.SIGINT)
            assert rec.proc.wait(timeout=30) == 0, rec.output()
    seqs = sequences(bag, "/split/accel")
    assert seqs == list(range(seqs[0], seqs[0] + len(seqs)))
    meta = read_metadata(bag)
    assert len(meta.relative_file_paths) >= 3
    assert meta.custom_data["recorder.written./split/accel"] == str(len(seqs))
    from mcap.reader import make_reader
    with (bag / meta.relative_file_paths[0]).open("rb") as f:
        chunks = make_reader(f).get_summary().chunk_indexes
    assert chunks and {c.compression for c in chunks} == {"zstd"}


def test_qos_override_file_and_regex_select_and_shape_the_subscription(tmp_path, ros_env):
    overrides = tmp_path / "qos.yaml"
    overrides.write_text("/qos/accel:\n  reliability: best_effort\n  history: keep_last\n  depth: 5\n")
    bag = tmp_path / "qos"
    with publisher("/qos/accel", 50.0, ros_env) as pub, publisher("/other/accel", 50.0, ros_env):
        pub.wait_for_line("publishing", timeout_s=30)
        with record(ros_env, "-o", str(bag), "--regex", "^/qos/",
                    "--qos-profile-overrides-path", str(overrides)) as rec:
            rec.wait_for_line(r"subscribed /qos/accel \[tbm_rig_msgs/msg/AccelBlock\] best_effort/volatile",
                              timeout_s=30)
            wait_until(lambda: len(sequences(bag, "/qos/accel", recover=True)) >= 5, 30,
                       "5 messages recorded", lambda: time.sleep(0.05))
            rec.proc.send_signal(signal.SIGINT)
            assert rec.proc.wait(timeout=30) == 0, rec.output()
    with BagReader(bag) as reader:
        assert set(reader.topics) == {"/qos/accel"}


def test_bad_qos_override_file_stops_the_recorder_with_the_reason(tmp_path, ros_env):
    overrides = tmp_path / "qos.yaml"
    overrides.write_text("/t: {reliability: sometimes}\n")
    with record(ros_env, "-o", str(tmp_path / "b"), "--all",
                "--qos-profile-overrides-path", str(overrides)) as rec:
        assert rec.proc.wait(timeout=30) != 0
        rec.wait_for_line(r"reliability='sometimes'", timeout_s=5)

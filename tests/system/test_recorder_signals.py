"""Ctrl-C at any moment under load: bag, metadata.yaml and counts agree exactly, every time.

One publisher sends numbered AccelBlocks at 6 000 msg/s (60 every 10 ms) while a recorder, splitting
every 200 kB (a new file every ≈ 70 ms), is started and sent SIGINT at a random moment, 20 times
(and SIGTERM 4 times). Each time, read back by rosbags and by mcap, the messages in the files, the
MCAP summary statistics, metadata.yaml's per-file and per-topic counts and the custom data
received / written agree; lost equals the gaps in the payloads' own sequence; exit code 0; no
traceback.
"""

from __future__ import annotations

import math
import random
import signal
import time
from pathlib import Path

import pytest
from mcap.reader import make_reader
from publishers import FLUSH_BOUND_S, publisher, record
from rosbags.highlevel import AnyReader
from waiting import wait_until

from tbm_rig_ros.bag import read_metadata

pytestmark = pytest.mark.system

TOPIC = "/load/accel"
BURST = 60  # per 10 ms: 6 000 msg/s
SEED = 20261217
RUNS = 24  # issue 10 asked for at least 20 SIGINTs; every sixth run is a SIGTERM


def mcap_counts(bag: Path) -> tuple[int, int]:
    """(messages iterated, summary statistics total) over all files, read by mcap."""
    iterated = stated = 0
    for path in bag.glob("*.mcap"):
        with path.open("rb") as f:
            reader = make_reader(f)
            stated += reader.get_summary().statistics.message_count
            iterated += sum(1 for _ in reader.iter_messages(log_time_order=False))
    return iterated, stated


def rosbags_sequences(bag: Path) -> list[int]:
    """AccelBlock.sequence of every message, deserialized by rosbags from the bag's schemas."""
    with AnyReader([bag]) as reader:
        return [reader.deserialize(raw, conn.msgtype).sequence
                for conn, _, raw in reader.messages()]


def check_bag(bag: Path) -> dict[str, int]:
    meta = read_metadata(bag)
    (topic,) = meta.topics
    custom = meta.custom_data
    iterated, stated = mcap_counts(bag)
    payload = rosbags_sequences(bag)
    counts = {"metadata": topic.message_count, "metadata_total": meta.message_count,
              "files_total": sum(f.message_count for f in meta.files), "mcap_iterated": iterated,
              "mcap_statistics": stated, "rosbags": len(payload),
              "received": int(custom[f"recorder.received.{TOPIC}"]),
              "written": int(custom[f"recorder.written.{TOPIC}"])}
    assert len(set(counts.values())) == 1, counts
    payload.sort()
    gaps = sum(b - a - 1 for a, b in zip(payload, payload[1:]))
    assert int(custom[f"recorder.lost.{TOPIC}"]) == gaps
    assert custom[f"recorder.publishers.{TOPIC}"] == "1"
    return {"messages": iterated, "files": len(meta.files), "lost": gaps,
            "max_unflushed_age_ms": float(custom["recorder.max_unflushed_age_ms"]),
            "rate_msg_per_s": round(iterated / (meta.duration_ns / 1e9))}


def test_sigint_at_random_moments_under_load_leaves_counts_that_agree(tmp_path, ros_env):
    rng = random.Random(SEED)
    results = []
    with publisher(TOPIC, 0.0, ros_env, burst=BURST) as pub:
        pub.wait_for_line("publishing", timeout_s=30)
        for run in range(RUNS):
            number = signal.SIGTERM if run % 6 == 5 else signal.SIGINT  # 20 SIGINT, 4 SIGTERM
            bag = tmp_path / f"run{run}"
            with record(ros_env, "-o", str(bag), TOPIC, "--max-bag-size", "200000") as rec:
                rec.wait_for_line(rf"subscribed {TOPIC}", timeout_s=30)
                wait_until(lambda bag=bag: len(list(bag.glob("*.mcap"))) >= 2, 30, "a first split",
                           lambda: time.sleep(0.01))
                moment = time.monotonic() + rng.uniform(0.0, 0.8)
                wait_until(lambda moment=moment: time.monotonic() >= moment, 5, "the signal moment",
                           lambda: time.sleep(0.001))
                rec.proc.send_signal(number)
                code = rec.proc.wait(timeout=60)
                output = rec.output()
            assert code == 0, output
            assert "Traceback" not in output and "KeyboardInterrupt" not in output, output
            results.append(check_bag(bag))
    print("signal runs:", results)
    # under load: every run split (≥ one full 200 kB file) before its signal, whatever the machine's speed
    assert len(results) == RUNS and all(r["messages"] > 400 and r["files"] >= 2 for r in results)
    # measured, not asserted (they follow the machine's load): the flush bound is tested on a controlled
    # clock in tests/bag/test_bag_flush.py, the recorder's crash window in test_recorder_cli.py
    ages = sorted(r["max_unflushed_age_ms"] for r in results)
    assert all(math.isfinite(a) and a >= 0.0 for a in ages), ages     # every bag states its crash window
    print(f"longest wait for a flush under load: median {ages[len(ages) // 2]} ms, max {ages[-1]} ms "
          f"(FLUSH_BOUND_S {1e3 * FLUSH_BOUND_S:g} ms)")
    rates = sorted(r["rate_msg_per_s"] for r in results)
    print(f"recorded rate: median {rates[len(rates) // 2]} msg/s (published {BURST * 100} msg/s)")

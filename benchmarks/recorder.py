"""Recorder throughput against a subscriber that drains its queue the same way but writes nothing.

    .venv/bin/python benchmarks/recorder.py        (≈ 2 min; writes benchmarks/results/recorder.json)

For AccelBlocks of 100, 1 000 and 10 000 float32 samples, a publisher process pushes as fast as it
can for PUBLISH_S seconds (reliable, depth 1000) to (a) a raw-subscription process whose callback
takes every queued message, as the recorder does, and writes nothing (the baseline: the fastest
take loop rclpy offers, so the ratio shows what recording costs) and (b) `tbm-rig record` on the
same topic. Rates are messages received ÷ (last − first receive time); medians of REPEATS runs,
the two interleaved so that machine noise hits both alike. Beside each rate: received of
published per run (a flat-out reliable publisher with a 1000-deep history overwrites what a slower
reader has not taken yet, so both lose at saturation). Write cost: the same CDR bytes through
BagWriter.write and mcap.Writer.add_message, in this process.

A one-message-per-callback subscriber (rclpy's plain executor path) is no longer measured: it is
a handicapped baseline (1 700–4 700 msg/s, 3–8× below the draining one).
"""

from __future__ import annotations

import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from domains import benchmark_domain_id  # noqa: E402

SIZES = (100, 1_000, 10_000)
REPEATS = 3
PUBLISH_S = 2.0
TOPIC = "/bench/accel"
RESULTS = Path(__file__).parent / "results" / "recorder.json"

PUBLISHER = """
import sys, time, array, rclpy
from tbm_rig_msgs.msg import AccelBlock
from tbm_rig_ros.nodes.qos import DATA_QOS
n, duration = int(sys.argv[1]), float(sys.argv[2])
rclpy.init()
node = rclpy.create_node("bench_publisher")
pub = node.create_publisher(AccelBlock, sys.argv[3], DATA_QOS)
msg = AccelBlock(sample_rate_hz=1000.0, samples_mps2=array.array("f", bytes(4 * n)))
deadline = time.monotonic() + 30
while pub.get_subscription_count() < 1 and time.monotonic() < deadline:
    rclpy.spin_once(node, timeout_sec=0.05)
t0 = time.monotonic()
count = 0
while time.monotonic() - t0 < duration:
    count += 1
    msg.sequence = count
    pub.publish(msg)
print(f"published {count} {count / (time.monotonic() - t0):.0f}", flush=True)
t1 = time.monotonic()
while time.monotonic() - t1 < 1.0:   # let reliable delivery drain before the writer goes
    rclpy.spin_once(node, timeout_sec=0.05)
"""

SUBSCRIBER = """
import sys, time, rclpy
from tbm_rig_msgs.msg import AccelBlock
from tbm_rig_ros.nodes.qos import DATA_QOS
rclpy.init()
node = rclpy.create_node("bench_subscriber")
stamps = []
holder = []

def on_message(data, info):
    stamps.append(time.monotonic())
    sub = holder[0]   # take what else is queued, as the recorder does, but write nothing
    with sub.handle:
        while sub.handle.take_message(sub.msg_type, True) is not None:
            stamps.append(time.monotonic())

holder.append(node.create_subscription(AccelBlock, sys.argv[1], on_message, DATA_QOS, raw=True))
print("ready", flush=True)
deadline = time.monotonic() + 60
while time.monotonic() < deadline:
    rclpy.spin_once(node, timeout_sec=0.5)
    if stamps and time.monotonic() - stamps[-1] > 1.0:
        break
print(f"received {len(stamps)} {stamps[0] if stamps else 0} {stamps[-1] if stamps else 0}", flush=True)
"""


def _env(domain: int) -> dict[str, str]:
    return dict(os.environ, ROS_DOMAIN_ID=str(domain), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")


def _publish(n: int, env) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", PUBLISHER, str(n), str(PUBLISH_S), TOPIC],
                            env=env, stdout=subprocess.PIPE, text=True)


def _published(pub: subprocess.Popen) -> int:
    out, _ = pub.communicate(timeout=60)
    return int(out.split()[1])


def draining_subscriber_rate(n: int, domain: int) -> tuple[float, int, int]:
    """(rate, received, published) of the draining subscriber, which writes nothing."""
    env = _env(domain)
    sub = subprocess.Popen([sys.executable, "-c", SUBSCRIBER, TOPIC, "drain"], env=env,
                           stdout=subprocess.PIPE, text=True)
    assert sub.stdout.readline().strip() == "ready"
    published = _published(_publish(n, env))
    out, _ = sub.communicate(timeout=60)
    _, count, first, last = out.split()
    count = int(count)
    return count / max(float(last) - float(first), 1e-9), count, published


def recorder_rate(n: int, domain: int, workdir: Path) -> tuple[float, int, int]:
    from tbm_rig_ros.bag import BagReader
    env = _env(domain)
    bag = workdir / f"bag_{n}_{domain}"
    pub = _publish(n, env)
    rec = subprocess.Popen([sys.executable, "-m", "tbm_rig_ros.cli.record", "-o", str(bag), TOPIC],
                           env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    published = _published(pub)
    rec.send_signal(signal.SIGINT)
    rec.wait(timeout=60)
    with BagReader(bag) as reader:
        times = [m.log_time_ns for m in reader.messages([TOPIC])]
    return len(times) / max((times[-1] - times[0]) / 1e9, 1e-9), len(times), published


def write_overhead(n: int, messages: int = 3000) -> dict[str, float]:
    """Seconds per message: BagWriter.write vs mcap.Writer.add_message, same bytes."""
    import array

    from mcap.writer import CompressionType, Writer
    from rclpy.serialization import serialize_message
    from tbm_rig_msgs.msg import AccelBlock

    from tbm_rig_ros.bag import BagWriter
    data = serialize_message(AccelBlock(samples_mps2=array.array("f", bytes(4 * n))))
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        with open(Path(tmp) / "plain.mcap", "wb") as f:
            w = Writer(f, compression=CompressionType.NONE)  # as BagWriter (rosbag2 default)
            w.start(profile="ros2")
            schema = w.register_schema("tbm_rig_msgs/msg/AccelBlock", "ros2msg", b"")
            channel = w.register_channel(TOPIC, "cdr", schema)
            for i in range(messages):
                w.add_message(channel, i * 1_000_000, data, i * 1_000_000, i)
            w.finish()
        plain = (time.perf_counter() - t0) / messages
        t0 = time.perf_counter()
        with BagWriter(Path(tmp) / "ours") as bag:
            bag.add_topic(TOPIC, "tbm_rig_msgs/msg/AccelBlock")
            for i in range(messages):
                bag.write(TOPIC, data, i * 1_000_000, None, i)
        ours = (time.perf_counter() - t0) / messages
    return {"plain_mcap_us_per_msg": plain * 1e6, "bag_writer_us_per_msg": ours * 1e6,
            "overhead_ratio": ours / plain}


RATED_PROGRAM = """
name: rated-load-600s
interference_um: 30
steps:
  - {name: run-up, thrust_n: 0, speed_rpm: 40, duration_s: 5}
  - {name: cut, thrust_n: 8000, speed_rpm: 40, duration_s: 595}
"""
RATED_RESULTS = RESULTS.parent / "recorder_rated_load.json"


def rated_load() -> int:
    """Zero loss at the rig's rated load: the whole graph (two 20 kHz accelerometers, the true
    vibration, temperatures, states) for 600 s of rig time, flat out, then gaps counted from the
    bag alone."""
    from tbm_rig_ros.analysis import load_run
    with tempfile.TemporaryDirectory() as tmp:
        program = Path(tmp) / "rated.yaml"
        program.write_text(RATED_PROGRAM)
        env = _env(benchmark_domain_id())
        t0 = time.monotonic()
        done = subprocess.run([sys.executable, "-m", "tbm_rig_ros.cli", "experiment", "--out", f"{tmp}/run",
                               "--program", str(program), "--timeout-s", "1200"], env=env,
                              capture_output=True, text=True)
        wall_s = time.monotonic() - t0
        if done.returncode != 0:
            print(done.stdout[-3000:], done.stderr[-3000:])
            return 1
        run = load_run(Path(tmp) / "run" / "bag")
    rig_s = float(run.plc.stamps_ns[-1]) / 1e9
    topics = {t: {"count": s.count, "sequence_gaps": s.sequence_gaps, "first_sequence": s.first_sequence}
              for t, s in run.stats.items()}
    lost = sum(s["sequence_gaps"] for s in topics.values()) + sum(s["first_sequence"] != 1 for s in topics.values())
    result = {"rig_time_s": round(rig_s, 1), "wall_s": round(wall_s, 1),
              "real_time_factor": round(rig_s / wall_s, 1), "messages_lost": lost, "topics": topics}
    RATED_RESULTS.write_text(json.dumps(result, indent=2) + "\n")
    print(f"rated load: {rig_s:.0f} s of rig time in {wall_s:.0f} s wall (x{rig_s / wall_s:.1f} incl. start-up "
          f"and analysis), {lost} messages lost; wrote {RATED_RESULTS}")
    return 0 if lost == 0 else 1


def _row(n: int, drain: list, rec: list) -> dict:
    """One block size's figures: medians, the ratio, and received of published per run."""
    drain_rate = statistics.median(r[0] for r in drain)
    rec_rate = statistics.median(r[0] for r in rec)
    return {"draining_subscriber_msg_per_s": round(drain_rate),
            "draining_received_of_published": [f"{r[1]}/{r[2]}" for r in drain],
            "recorder_msg_per_s": round(rec_rate),
            "recorded_of_published": [f"{r[1]}/{r[2]}" for r in rec],
            "recorder_over_draining": round(rec_rate / drain_rate, 3),
            "recorder_mb_per_s": round(rec_rate * 4 * n / 1e6, 1),
            "draining_lost_percent_median": _lost_percent(drain),
            "recorder_lost_percent_median": _lost_percent(rec),
            "write": {k: round(v, 3) for k, v in write_overhead(n).items()}}


def _lost_percent(runs: list) -> float:
    return round(statistics.median(100 * (1 - r[1] / r[2]) for r in runs), 1)


def main() -> int:
    if "--rated-load" in sys.argv[1:]:
        return rated_load()
    start = time.monotonic()
    results = {"publish_s": PUBLISH_S, "repeats": REPEATS, "executor": "SingleThreadedExecutor",
               "sizes": {}}
    with tempfile.TemporaryDirectory() as tmp:
        for n in SIZES:
            drain, rec = [], []
            for _ in range(REPEATS):   # interleaved, so that machine noise hits both alike
                drain.append(draining_subscriber_rate(n, benchmark_domain_id()))
                rec.append(recorder_rate(n, benchmark_domain_id(), Path(tmp)))
            row = results["sizes"][str(n)] = _row(n, drain, rec)
            print(f"{n:6d} samples: draining subscriber {row['draining_subscriber_msg_per_s']:7d} msg/s "
                  f"({row['draining_lost_percent_median']} % lost), recorder {row['recorder_msg_per_s']:7d} "
                  f"msg/s ({row['recorder_lost_percent_median']} % lost): ratio "
                  f"{row['recorder_over_draining']:.2f}; write {row['write']['bag_writer_us_per_msg']:.1f} "
                  f"vs mcap.Writer {row['write']['plain_mcap_us_per_msg']:.1f} µs/msg", flush=True)
    results["wall_s"] = round(time.monotonic() - start, 1)
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(json.dumps(results, indent=2) + "\n")
    print(f"wrote {RESULTS} in {results['wall_s']} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""`tbm-rig analyse` on a long rig bag: memory and speed against the bag reader alone (issue 17).

    .venv/bin/python benchmarks/analyse.py [--hours 2] [--memory-mb 1024] [--repeats 3]
        (2 h: ≈ 1.2 GB of bag; writes benchmarks/results/analyse.json)

Writes a synthetic bag with the project's BagWriter: `--hours` of rig time of one 5000 N, 20 rpm,
30 µm hold, the PLC and bearing states at 20 Hz, the body probe at 1 Hz and two DH5980 channels
at 20 kHz in 1000-sample blocks (the rig's own rates: one of each per 0.05 s simulator step).
Then, each in a child process of its own (peak RSS = that child's VmHWM), side by side in one
run: the reader alone (every message of the bag, `BagReader.messages`: the issue's baseline), the
batch reader alone (`BagReader.batches`: the faster read the analysis itself uses, so the
strongest baseline) and the analysis (`analyse_bag`, the path of `tbm-rig analyse BAG`, with
`--memory-mb`). The analysis's model replay (2 h of rig model at 20 kHz, its vibration in a
second process: `analysis.replay_pipeline`) is timed apart, and that worker's peak RSS is
reported beside the analysis's; `mb_per_s` is the bag over the analysis's wall time without the
replay, `mb_per_s_with_replay` with it. Medians of `--repeats` runs of each reader, alternating;
one analysis run.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

RESULTS = Path(__file__).parent / "results" / "analyse.json"
RATE_HZ, BLOCK = 20_000.0, 1000  # the DH5980's rate; samples per 0.05 s step (contract.SIM_STEP_S)
STEPS_PER_S = 20
S = 1_000_000_000
ACCEL_TOPICS = {"/rig/sensors/dh5980_x/accel": "seat_x", "/rig/sensors/dh5980_y/accel": "disc_y"}

PEAK_RSS = """
def peak_rss_mb():
    # VmHWM: this process image's own peak (ru_maxrss would carry the parent's over the execve)
    with open("/proc/self/status") as status:
        return next(int(line.split()[1]) for line in status if line.startswith("VmHWM")) / 1024
"""

READER = PEAK_RSS + """
import json, sys, time
from tbm_rig_ros.bag import BagReader
t = time.perf_counter()
with BagReader(sys.argv[1]) as reader:
    if sys.argv[2] == "messages":
        n = sum(1 for _ in reader.messages())
    else:
        n = sum(len(batch) for batch in reader.batches())
print(json.dumps({"wall_s": time.perf_counter() - t, "messages": n,
                  "peak_rss_mb": peak_rss_mb()}))
"""

ANALYSIS = PEAK_RSS + """
import json, sys, time
from pathlib import Path
import tbm_rig_ros.analysis.replay as rp
from tbm_rig_ros.analysis import analyse_bag, analysis_text
from tbm_rig_ros.analysis.streaming import MemoryBudget
spent = []
real = rp.replay_moments
def timed(*args, **kwargs):
    t = time.perf_counter()
    try:
        return real(*args, **kwargs)
    finally:
        spent.append(time.perf_counter() - t)
rp.replay_moments = timed
import tbm_rig_ros.analysis.replay_pipeline as pipeline
workers = []
finish = pipeline.Pipeline.finish
def finished(self):
    try:
        return finish(self)
    finally:
        workers.append(self.worker_peak_rss_mb)
pipeline.Pipeline.finish = finished
t = time.perf_counter()
analysis = analyse_bag(Path(sys.argv[1]), budget=MemoryBudget(int(sys.argv[2])))
wall = time.perf_counter() - t
print(analysis_text(analysis), file=sys.stderr)
print(json.dumps({"wall_s": wall, "replay_s": sum(spent),
                  "peak_rss_mb": peak_rss_mb(), "replay_worker_peak_rss_mb": workers[0] if workers else None,
                  "rows": [[r.quantity, r.measured, r.model] for r in analysis.rows]}))
"""


def write_bag(path: Path, hours: float) -> Path:
    """The synthetic long bag (see the module docstring)."""
    from tbm_rig_ros.bag import BagWriter, QosProfile, default_search_paths, message_definition
    from tbm_rig_ros.bag.typestore import _store_with, types_from_definition
    names = ("tbm_rig_msgs/msg/PlcState", "tbm_rig_msgs/msg/BearingState", "tbm_rig_msgs/msg/AccelBlock",
             "sensor_msgs/msg/Temperature")
    types: dict = {}
    for name in names:
        types.update(types_from_definition(name, message_definition(name, default_search_paths())))
    store = _store_with(types)
    plc, bearing, accel, temp = (store.types[n] for n in names)
    time_cls, header_cls = store.types["builtin_interfaces/msg/Time"], store.types["std_msgs/msg/Header"]
    header = lambda ns, frame="": header_cls(time_cls(ns // S, ns % S), frame)  # noqa: E731
    rng = np.random.default_rng(17)
    t = np.arange(64 * BLOCK) / RATE_HZ
    pool = (0.5 * np.sin(2 * np.pi * 31.0 * t) + rng.normal(0, 0.3, t.size)).astype(np.float32)
    end_ns = round(hours * 3600 * S)
    with BagWriter(path, custom_data={"model_profile": "physical", "vibration_model": "excitation"}) as bag:
        bag.add_topic("/rig/plc/state", names[0], [QosProfile()])
        bag.add_topic("/rig/bearing/state", names[1], [QosProfile()])
        bag.add_topic("/rig/sensors/thermo_body/temperature", names[3], [QosProfile()])
        for topic in ACCEL_TOPICS:
            bag.add_topic(topic, names[2], [QosProfile()])
        for k, ns in enumerate(range(0, end_ns, S // STEPS_PER_S)):
            on = ns >= 2 * S
            bag.write("/rig/plc/state", store.serialize_cdr(plc(
                header(ns), k + 1, 1, False, 0.0, 0.0, 5000.0 if on else 0.0, 5000.0 if on else 0.0,
                20.0 if on else 0.0, 20.0 if on else 0.0, 30.0, "bench-long", 0, 1, 0, ""), names[0]), ns + 1)
            bag.write("/rig/bearing/state", store.serialize_cdr(bearing(
                header(ns), k + 1, *([1.0] * 10), 8, 1.0, *([20.0] * 6)), names[1]), ns + 2)
            if k % STEPS_PER_S == 0:
                bag.write("/rig/sensors/thermo_body/temperature", store.serialize_cdr(
                    temp(header(ns, "tool_body"), 20.0 + ns / end_ns, 0.0), names[3]), ns + 3)
            for j, (topic, mount) in enumerate(ACCEL_TOPICS.items()):
                first = ((k * 7 + j * 13) % 60) * BLOCK
                msg = accel(header(ns, mount), k + 1, topic.split("/")[-2], RATE_HZ, pool[first:first + BLOCK])
                bag.write(topic, store.serialize_cdr(msg, names[2]), ns + 4 + j)
    return path


def child(script: str, *args: str) -> dict:
    out = subprocess.run([sys.executable, "-c", script, *args], check=True, capture_output=True, text=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def measure(bag: Path, memory_mb: int, repeats: int) -> dict:
    size_mb = sum(f.stat().st_size for f in bag.glob("*.mcap")) / 1e6
    readers, batches = [], []
    for _ in range(repeats):   # side by side, alternating
        readers.append(child(READER, str(bag), "messages"))
        batches.append(child(READER, str(bag), "batches"))
    analysis = child(ANALYSIS, str(bag), str(memory_mb))
    reader_s = statistics.median(r["wall_s"] for r in readers)
    batch_s = statistics.median(r["wall_s"] for r in batches)
    stream_s = analysis["wall_s"] - analysis["replay_s"]
    worker_mb = analysis["replay_worker_peak_rss_mb"]
    return {"bag_mb": round(size_mb, 1), "memory_mb": memory_mb,
            "wall_s": round(analysis["wall_s"], 2), "replay_s": round(analysis["replay_s"], 2),
            "wall_without_replay_s": round(stream_s, 2), "mb_per_s": round(size_mb / stream_s, 1),
            "mb_per_s_with_replay": round(size_mb / analysis["wall_s"], 1),
            "peak_rss_mb": round(analysis["peak_rss_mb"], 1),
            "replay_worker_peak_rss_mb": None if worker_mb is None else round(worker_mb, 1),
            "peak_rss_mb_both_processes": round(analysis["peak_rss_mb"] + (worker_mb or 0.0), 1),
            "reader": _reader(size_mb, reader_s, readers),
            "batch_reader": _reader(size_mb, batch_s, batches),
            "ratio_to_reader": round(reader_s / stream_s, 3),
            "ratio_to_batch_reader": round(batch_s / stream_s, 3), "rows": analysis["rows"]}


def _reader(size_mb: float, median_s: float, runs: list[dict]) -> dict:
    return {"mb_per_s": round(size_mb / median_s, 1), "wall_s": round(median_s, 3),
            "runs_s": [round(r["wall_s"], 3) for r in runs], "peak_rss_mb": round(max(r["peak_rss_mb"] for r in runs), 1)}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--hours", type=float, default=2.0)
    parser.add_argument("--memory-mb", type=int, default=1024)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--out", type=Path, default=RESULTS)
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="bench-analyse-") as tmp:
        began = time.perf_counter()
        bag = write_bag(Path(tmp) / "bag", args.hours)
        print(f"wrote {args.hours:g} h bag in {time.perf_counter() - began:.0f} s", flush=True)
        result = {"hours": args.hours, **measure(bag, args.memory_mb, args.repeats)}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(result, indent=1) + "\n")
    print(json.dumps({k: v for k, v in result.items() if k != "rows"}, indent=1))
    print(f"analysis {result['mb_per_s']} MB/s (without the replay) / reader {result['reader']['mb_per_s']} MB/s "
          f"= {result['ratio_to_reader']}; / batch reader {result['batch_reader']['mb_per_s']} MB/s = "
          f"{result['ratio_to_batch_reader']}; peak RSS {result['peak_rss_mb']} MB "
          f"(+ replay worker {result['replay_worker_peak_rss_mb']} MB)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

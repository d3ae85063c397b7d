"""How many rigs one machine runs at real-time factor 1 with nothing lost.

    .venv/bin/python benchmarks/scale.py [--max-rigs 8] [--window-s 60]
    (≈ 1.5–2 min per rig count; writes benchmarks/results/scale.json)

For N = 1, 2, …: `many_rigs(rig.yaml, N)` as `tbm-rig up --rigs N` starts it (each rig: simulator
paced at real-time factor 1, PLC, two DH5980 at 20 kHz, body probe, in one process per rig,
`launch.groups`, or with ``--separate-processes`` each its own; one recorder for all), every PLC started at OPERATING_POINT (`experiment.fleet`). After WARMUP_S at
the operating point, a window of `--window-s` of wall time is measured:

- real-time factor of each rig: the slope of its simulator's header stamps (rig time, counted on
  the wall clock from its start) over the recorder's receive times, in the window. A simulator
  that cannot keep up falls behind: slope < 1;
- loss: the recorder's own `recorder.lost.*` counts and the gaps in the publishers' sequence
  numbers the bag holds (whole run), and blocks per accelerometer against 20 per second;
- CPU per process kind (a rig's group, or each node kind): utime + stime from /proc/<pid>/stat
  over the window, in % of one core;
- channels (recorded topics, accelerometer channels), samples/s and payload MB/s recorded in the
  window.

A count passes with every rig's factor ≥ RTF_MIN, 0 lost, 0 gaps and every accelerometer at
≥ BLOCKS_MIN of its nominal blocks. The run stops at the first count that fails; the largest
passing N is the headline.
"""

from __future__ import annotations

import argparse
import dataclasses
import io
import json
import os
import platform
import resource
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from domains import benchmark_domain_id  # noqa: E402

from tbm_rig_ros import contract  # noqa: E402
from tbm_rig_ros.analysis.accel_store import parse_accel  # noqa: E402
from tbm_rig_ros.bag import BagReader, CdrLayout  # noqa: E402
from tbm_rig_ros.experiment.errors import ConductorError  # noqa: E402
from tbm_rig_ros.experiment.fleet import Fleet  # noqa: E402
from tbm_rig_ros.experiment.run import DEFAULT_GRAPH  # noqa: E402
from tbm_rig_ros.launch import Launcher, load_graph, many_rigs  # noqa: E402
from tbm_rig_ros.launch.groups import rig_groups  # noqa: E402
from tbm_rig_ros.launch.rigs import RIG_PREFIX, rig_namespaces  # noqa: E402
from tbm_rig_ros.plc import Mode  # noqa: E402

RESULTS = Path(__file__).parent / "results" / "scale.json"
OPERATING_POINT = {"thrust_setpoint_n": 5000.0, "speed_setpoint_rpm": 30.0}  # chosen: mid-range of the paper's 2–8 kN, 10–40 rpm
WARMUP_S = 15.0  # at the operating point before the window: start-up catch-up is over
RTF_MIN = 0.99
CAUGHT_UP_S = 0.5  # the window starts once every simulator is this close to the wall clock (a block is
                   # published at the end of its 0.05 s step, and delivered late on a busy machine)
CATCH_UP_TIMEOUT_S = 120.0  # ... within this: a simulator that has not caught up by then cannot
LAG_MAX_S = 0.5  # a simulator this far behind the wall clock at the window's end is not keeping up
BLOCKS_MIN = 0.98
BLOCK_HZ = 1.0 / contract.SIM_STEP_S  # accelerometer blocks per second of rig time
START_TIMEOUT_S = 240.0
CLK_TCK = os.sysconf("SC_CLK_TCK")


def kind_of(label: str) -> str:
    if "/" not in label and label.startswith(RIG_PREFIX):
        return "rig"      # a rig's group: every node of the rig in one process
    return label.rsplit("/", 1)[-1].split("_")[0] if "dh5980" not in label else "dh5980"


def fleet_graph(n: int, out: Path, domain: int, grouped: bool = True):
    graph = many_rigs(load_graph(DEFAULT_GRAPH), n)
    graph = rig_groups(graph) if grouped else graph
    for ns in rig_namespaces(n):
        graph = graph.with_parameters(f"{ns[1:]}/plc", OPERATING_POINT)
    graph = graph.with_parameters("recorder", {"output": str(out)})
    return dataclasses.replace(graph, domain_id=domain, env={"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST"})


def cpu_ticks(pid: int | None) -> int:
    if pid is None:
        return 0
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return 0
    return int(fields[11]) + int(fields[12])  # utime, stime (fields 14 and 15 of stat)


def machine_busy() -> tuple[int, int]:
    """(busy, total) jiffies of all CPUs from /proc/stat."""
    values = [int(v) for v in Path("/proc/stat").read_text().split("\n", 1)[0].split()[1:]]
    idle = values[3] + values[4]
    return sum(values) - idle, sum(values)


def at_operating_point(states) -> bool:
    return all(s.mode == Mode.RUNNING and s.thrust_n >= OPERATING_POINT["thrust_setpoint_n"] - 1
               and s.speed_rpm >= OPERATING_POINT["speed_setpoint_rpm"] - 0.01 for s in states.values())


def process_labels(launcher: Launcher) -> dict[str, str]:
    """{label of a process: a node's label in it}: each group once, by its name."""
    labels = {}
    for node in launcher.graph.nodes:
        labels.setdefault(node.group or node.label, node.label)
    return labels


def measure_window(launcher: Launcher, window_s: float, fleet: Fleet) -> dict:
    processes = process_labels(launcher)
    labels = list(processes)
    before = {label: cpu_ticks(launcher.pid(processes[label])) for label in labels}
    self_before = resource.getrusage(resource.RUSAGE_SELF)
    busy0, total0 = machine_busy()
    t0 = time.time_ns()
    until = time.monotonic() + window_s
    fleet.wait_for(lambda _: time.monotonic() >= until, window_s + 30, "the end of the window")
    t1 = time.time_ns()
    busy1, total1 = machine_busy()
    self_after = resource.getrusage(resource.RUSAGE_SELF)
    after = {label: cpu_ticks(launcher.pid(processes[label])) for label in labels}
    seconds = (t1 - t0) / 1e9
    per_node = {label: 100.0 * (after[label] - before[label]) / CLK_TCK / seconds for label in labels}
    conductor = (self_after.ru_utime + self_after.ru_stime - self_before.ru_utime - self_before.ru_stime)
    return {"t0_ns": t0, "t1_ns": t1, "per_node_pct": per_node,
            "launcher_and_fleet_pct": 100.0 * conductor / seconds,
            "machine_busy_pct": 100.0 * (busy1 - busy0) / max(1, total1 - total0) * os.cpu_count()}


def run_count(n: int, window_s: float, work: Path, grouped: bool = True) -> dict:
    domain = benchmark_domain_id()
    bag = work / f"rigs_{n}"
    graph = fleet_graph(n, bag, domain, grouped)
    sink = io.StringIO()
    with Launcher(graph, sink=sink) as launcher:
        launcher.start()
        def alive() -> None:
            dead = {k: v for k, v in launcher.poll().items() if v is not None}
            if dead:
                raise SystemExit(f"{n} rigs: nodes exited {dead}\n{sink.getvalue()[-3000:]}")
        with Fleet(rig_namespaces(n), domain, alive=alive) as fleet:
            try:
                fleet.wait_caught_up(CAUGHT_UP_S, CATCH_UP_TIMEOUT_S)
                fleet.start_all(START_TIMEOUT_S)
                fleet.wait_for(at_operating_point, START_TIMEOUT_S, "every rig at the operating point")
            except ConductorError as exc:
                states = {ns: f"mode {s.mode} thrust {s.thrust_n:.0f} N: {s.status}" for ns, s in fleet.states.items()}
                print(f"{n} rigs: {exc}; PLC states {states}\n{sink.getvalue()[-4000:]}", flush=True)
                return {"rigs": n, "started": False, "error": str(exc), "plc_states": states}
            warm = time.monotonic() + WARMUP_S
            fleet.wait_for(lambda _: time.monotonic() >= warm, WARMUP_S + 30, "the warm-up")
            caught_up = time.monotonic()
            try:
                fleet.wait_caught_up(CAUGHT_UP_S, CATCH_UP_TIMEOUT_S)
            except ConductorError as exc:
                return {"rigs": n, "started": False, "error": f"{exc} (lags {fleet.lag_s})"}
            catch_up_s = time.monotonic() - caught_up
            window = measure_window(launcher, window_s, fleet)
        for label in graph.node_names:
            if label != "recorder":
                launcher.stop(label)
        recorder_exit = launcher.stop("recorder")
    return {"rigs": n, "started": True, "catch_up_s": catch_up_s, "recorder_exit": recorder_exit, **window, **read_bag(bag, n, window)}


def read_bag(bag: Path, n: int, window: dict) -> dict:
    t0, t1 = window["t0_ns"], window["t1_ns"]
    seconds = (t1 - t0) / 1e9
    counts: dict[str, int] = defaultdict(int)
    payload = samples = 0
    gaps: dict[str, int] = defaultdict(int)
    last_seq: dict[str, int] = {}
    pairs: dict[str, list[tuple[int, int]]] = defaultdict(list)  # bearing state: (log, stamp)
    with BagReader(bag) as reader:
        types = {name: info.type for name, info in reader.topics.items()}
        layouts = {name: CdrLayout.of_type(types[name], reader.schema(name)) for name in types
                   if name.endswith(contract.BEARING_STATE)}
        custom = dict(reader.metadata.custom_data)
        for raw in reader.messages():
            if raw.sequence > 0 and raw.topic in last_seq:
                gaps[raw.topic] += max(0, raw.sequence - last_seq[raw.topic] - 1)
            last_seq[raw.topic] = raw.sequence
            if not t0 <= raw.log_time_ns < t1:
                continue
            counts[raw.topic] += 1
            payload += len(raw.data)
            samples += _samples(types[raw.topic], raw.data)
            if raw.topic.endswith(contract.BEARING_STATE):
                pairs[raw.topic].append((raw.log_time_ns, _stamp_ns(layouts[raw.topic], raw.data)))
    rtf = {topic: _slope(p) for topic, p in sorted(pairs.items())}
    end_lag = {topic: (p[-1][0] - p[-1][1]) / 1e9 for topic, p in sorted(pairs.items())}
    accel = {t: c for t, c in counts.items() if types[t] == "tbm_rig_msgs/msg/AccelBlock"}
    lost = sum(int(v) for k, v in custom.items() if k.startswith("recorder.lost."))
    return {"topics_recorded": len(types), "accelerometer_channels": len(accel),
            "messages_per_s": sum(counts.values()) / seconds, "accel_samples_per_s": samples / seconds,
            "payload_mb_per_s": payload / seconds / 1e6, "real_time_factor": rtf,
            "min_real_time_factor": min(rtf.values()) if rtf else 0.0,
            "end_lag_s": end_lag, "max_end_lag_s": max(end_lag.values()) if end_lag else float("inf"),
            "min_blocks_fraction": min(accel.values()) / (BLOCK_HZ * seconds) if accel else 0.0,
            "lost": lost, "sequence_gaps": sum(gaps.values()),
            "rigs_seen": len({contract.rig_namespace(t) for t in types}) == n}


def _stamp_ns(layout: CdrLayout, data: bytes) -> int:
    """The header stamp (ns) of a payload; SystemExit if it does not fit its schema's layout."""
    reading = layout.read(data)
    if reading is None:
        raise SystemExit(f"a {len(data)}-byte payload does not fit its topic's schema")
    return reading.value("header.stamp.sec") * 1_000_000_000 + reading.value("header.stamp.nanosec")


def _samples(type_name: str, data: bytes) -> int:
    """Samples an AccelBlock carries (the analyser's own head parse); 0 for other types."""
    if type_name != "tbm_rig_msgs/msg/AccelBlock":
        return 0
    head = parse_accel(data)
    return 0 if head is None else head.count


def _slope(pairs: list[tuple[int, int]]) -> float:
    """Rig seconds per wall second: least-squares slope of stamps over receive times."""
    if len(pairs) < 3:
        return 0.0
    log, stamp = (np.array(v, dtype=np.float64) for v in zip(*pairs))
    return float(np.polyfit((log - log[0]) / 1e9, (stamp - stamp[0]) / 1e9, 1)[0])


def passed(row: dict) -> bool:
    return row["started"] and (row["min_real_time_factor"] >= RTF_MIN and row["max_end_lag_s"] <= LAG_MAX_S and row["lost"] == 0 and row["sequence_gaps"] == 0
            and row["min_blocks_fraction"] >= BLOCKS_MIN and row["recorder_exit"] == 0 and row["rigs_seen"])


def cpu_by_kind(row: dict) -> dict[str, float]:
    """Median % of one core per node of each kind."""
    by_kind: dict[str, list[float]] = defaultdict(list)
    for label, pct in row["per_node_pct"].items():
        by_kind[kind_of(label)].append(pct)
    return {kind: round(float(np.median(v)), 1) for kind, v in sorted(by_kind.items())}


def summary_line(row: dict) -> str:
    if not row["started"]:
        return f"{row['rigs']:>2} rigs: not at the operating point: {row['error']} -> FAIL"
    return (f"{row['rigs']:>2} rigs: RTF min {row['min_real_time_factor']:.4f}, "
            f"lag at end {row['max_end_lag_s']:.3f} s, lost {row['lost']}, "
            f"gaps {row['sequence_gaps']}, blocks {row['min_blocks_fraction']:.3f} of nominal, "
            f"{row['topics_recorded']} topics, {row['accel_samples_per_s']:.0f} accelerometer samples/s, "
            f"{row['payload_mb_per_s']:.2f} MB/s, machine {row['machine_busy_pct']:.0f} % of one core; "
            f"CPU per node {cpu_by_kind(row)} -> {'pass' if passed(row) else 'FAIL'}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--max-rigs", type=int, default=8)
    parser.add_argument("--window-s", type=float, default=60.0)
    parser.add_argument("--first-rigs", type=int, default=1, help="start the search here")
    parser.add_argument("--separate-processes", action="store_true",
                        help="every node its own process (default: one process per rig)")
    args = parser.parse_args(argv)
    rows = []
    with tempfile.TemporaryDirectory(prefix="tbm_scale_") as work:
        for n in range(args.first_rigs, args.max_rigs + 1):
            row = run_count(n, args.window_s, Path(work), not args.separate_processes)
            row["cpu_pct_per_node_kind"] = cpu_by_kind(row) if row["started"] else {}
            row["passed"] = passed(row)
            rows.append(row)
            print(summary_line(row), flush=True)
            for path in Path(work).glob(f"rigs_{n}/*.mcap"):
                path.unlink()
            if not row["passed"]:
                break
    best = max((r["rigs"] for r in rows if r["passed"]), default=0)
    write_results(rows, best, args.window_s, "separate" if args.separate_processes else "grouped")
    return 0


def write_results(rows: list[dict], best: int, window_s: float, layout: str) -> None:
    top = next((r for r in rows if r["rigs"] == best), None)
    results = {
        "benchmark": "rigs at real-time factor 1 with 0 lost (benchmarks/scale.py)",
        "machine": {"cpus": os.cpu_count(), "python": platform.python_version(), "load_at_end": os.getloadavg()},
        "window_s": window_s, "layout": layout, "operating_point": OPERATING_POINT,
        "criteria": {"real_time_factor_min": RTF_MIN, "end_lag_max_s": LAG_MAX_S, "blocks_fraction_min": BLOCKS_MIN, "lost": 0, "gaps": 0},
        "largest_rigs_at_rtf_1": best,
        "at_largest": None if top is None else {k: top[k] for k in (
            "topics_recorded", "accelerometer_channels", "messages_per_s", "accel_samples_per_s",
            "payload_mb_per_s", "cpu_pct_per_node_kind", "machine_busy_pct", "min_real_time_factor",
            "max_end_lag_s")},
        "runs": [{k: v for k, v in r.items() if k not in ("t0_ns", "t1_ns")} for r in rows],
    }
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(json.dumps(results, indent=2) + "\n")
    print(f"largest N at real-time factor 1 with 0 lost: {best}; wrote {RESULTS}")


if __name__ == "__main__":
    raise SystemExit(main())

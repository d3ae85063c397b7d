"""CPU per message with publisher and subscriber in one process against two, under both executors.

    .venv/bin/python benchmarks/composition.py [--load] [--repeats 3] [--window-s 6]
    (≈ 2.5 min; writes the `quiet` or, with --load, the `loaded` section of
    benchmarks/results/composition.json and keeps the other)

Issue 27's microbenchmark. A 1 kHz timer publishes a std_msgs/Float64MultiArray of 16 values
(reliable, keep last 1000); a subscription takes each message. Layouts: both nodes in one process
spun by one executor (`one_process`), or a publisher process and a subscriber process
(`two_processes`); executors: rclpy's SingleThreadedExecutor (`ste`) and the EventsExecutor of
`rclpy.experimental` (`events`), each spun in `spin_once` slices as our nodes spin
(`tbm_rig_ros.nodes.runtime`). The figure is CPU time per message delivered, both sides together:
each process's user + system time (resource.getrusage, all its threads: Fast DDS's included) over
a window of `--window-s`, summed over the processes, divided by the messages the subscriber
received in that window. This process only orchestrates (it imports no rclpy): it starts the
processes in one process group, waits until the subscriber has received, and signals the window's
start and end (SIGUSR1) to the whole group at once; each process snapshots its own CPU and counts.

Loss: the publisher's sequence numbers at the window's two ends name the messages it published in
the window; those the subscriber never received (after a drain of DRAIN_S) are lost. The four
combinations run `--repeats` times, interleaved (the order turned each repeat) so that machine
noise hits all alike; medians and min–max. `--load` runs one busy-loop process per core during the
whole measurement (the issue's "loaded machine" rows).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import platform
import resource
import select
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from domains import benchmark_domain_id  # noqa: E402

RESULTS = Path(__file__).parent / "results" / "composition.json"
LAYOUTS = ("one_process", "two_processes")
EXECUTORS = ("ste", "events")
EXECUTOR_NAMES = {"ste": "SingleThreadedExecutor", "events": "EventsExecutor"}
ROLES = {"one_process": ("both",), "two_processes": ("pub", "sub")}
TOPIC = "/bench/composition"
PERIOD_S = 0.001
VALUES = 16
DEPTH = 1000
SPIN_SLICE_S = 0.1  # as tbm_rig_ros.nodes.runtime
READY_TIMEOUT_S = 60.0
WARMUP_S = 1.5  # after the subscriber's first message, before the window
DRAIN_S = 0.5  # after the window, before the processes stop: what is still in flight arrives
EXIT_TIMEOUT_S = 15.0
CLK_TCK = os.sysconf("SC_CLK_TCK")
QUOTED = {  # issue 27's figures (ms of CPU per message, min–max), measured outside the project
    "quiet": {"one_process/ste": (0.67, 0.72), "one_process/events": (0.18, 0.20),
              "two_processes/ste": (0.84, 0.88), "two_processes/events": (0.38, 0.57)},
    "loaded": {"one_process/ste": (0.81, 0.81), "one_process/events": (0.19, 0.19),
               "two_processes/ste": (1.58, 1.58), "two_processes/events": (0.59, 0.59)},
}


# --- the measured processes -------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Snapshot:
    """One process at one end of the window."""
    t: float  # time.monotonic(): CLOCK_MONOTONIC, the same clock in every process
    cpu_s: float
    published: int  # the publisher's last sequence number (1, 2, ...)
    received: int


class ChildState:
    """What a measured process counts; the signal handlers and callbacks write it."""

    def __init__(self) -> None:
        self.published = 0
        self.received = 0
        self.sequences: list[int] = []
        self.snapshots: list[Snapshot] = []
        self.stop = False

    def snapshot(self, *_args: object) -> None:
        usage = resource.getrusage(resource.RUSAGE_SELF)
        self.snapshots.append(Snapshot(time.monotonic(), usage.ru_utime + usage.ru_stime,
                                       self.published, self.received))

    def request_stop(self, *_args: object) -> None:
        self.stop = True


def make_executor(name: str):
    if name == "ste":
        from rclpy.executors import SingleThreadedExecutor
        return SingleThreadedExecutor()
    from rclpy.experimental import EventsExecutor
    return EventsExecutor()


def qos():
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
    return QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=DEPTH, reliability=ReliabilityPolicy.RELIABLE)


def add_publisher(state: ChildState):
    import rclpy
    from std_msgs.msg import Float64MultiArray
    node = rclpy.create_node("composition_publisher")
    publisher = node.create_publisher(Float64MultiArray, TOPIC, qos())
    msg = Float64MultiArray(data=[0.0] * VALUES)

    def tick() -> None:
        state.published += 1
        msg.data[0] = float(state.published)
        publisher.publish(msg)
    node.create_timer(PERIOD_S, tick)
    return node, publisher


def add_subscriber(state: ChildState):
    import rclpy
    from std_msgs.msg import Float64MultiArray
    node = rclpy.create_node("composition_subscriber")

    def on_message(msg) -> None:
        state.received += 1
        state.sequences.append(int(msg.data[0]))
    node.create_subscription(Float64MultiArray, TOPIC, on_message, qos())
    return node, None


def child(role: str, executor_name: str, out: Path) -> int:
    """A measured process: `pub`, `sub` or `both`; prints `ready` once it can be measured."""
    import rclpy
    from rclpy.signals import SignalHandlerOptions
    state = ChildState()
    signal.signal(signal.SIGUSR1, state.snapshot)
    signal.signal(signal.SIGTERM, state.request_stop)
    signal.signal(signal.SIGINT, state.request_stop)
    rclpy.init(signal_handler_options=SignalHandlerOptions.NO)
    executor = make_executor(executor_name)
    made = ([add_publisher(state)] if role in ("pub", "both") else []) + \
           ([add_subscriber(state)] if role in ("sub", "both") else [])
    nodes = [node for node, _ in made]
    for node in nodes:
        executor.add_node(node)
    try:
        spin(executor, made[0][1] if role == "pub" else None, state)
    finally:
        executor.shutdown()
        for node in nodes:
            node.destroy_node()
        rclpy.try_shutdown()
    out.write_text(json.dumps({"role": role, "snapshots": [dataclasses.asdict(s) for s in state.snapshots],
                               "sequences": state.sequences}))
    return 0


def spin(executor, publisher, state: ChildState) -> None:
    """Spin in slices until SIGTERM; ready once matched (a publisher alone) or once received."""
    ready = False
    while not state.stop:
        executor.spin_once(timeout_sec=SPIN_SLICE_S)
        if not ready:
            ready = state.received > 0 if publisher is None else publisher.get_subscription_count() > 0
            if ready:
                print("ready", flush=True)


# --- one measurement ---------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class Measurement:
    layout: str
    executor: str
    cpu_ms_per_message: float
    received: int
    published: int
    lost: int
    rate_hz: float
    cpu_share: dict[str, float]  # per role: CPU seconds per wall second over the window
    others_cores: float  # the rest of the machine over the window, in cores (the hogs, other work)


@dataclasses.dataclass(frozen=True)
class Side:
    """One role's account of the window, read from its output file."""
    role: str
    start: Snapshot
    end: Snapshot
    sequences: tuple[int, ...]


def child_env() -> dict[str, str]:
    return dict(os.environ, ROS_DOMAIN_ID=str(benchmark_domain_id()), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST",
                PYTHONPATH=os.pathsep.join(filter(None, [str(Path(__file__).resolve().parents[1]),
                                                          os.environ.get("PYTHONPATH")])))


def start_children(layout: str, executor: str, work: Path, procs: list[subprocess.Popen]) -> None:
    """The layout's processes, appended to `procs` as they start (for the caller to stop, even
    if a later one fails to start), all in one new process group (the first one's)."""
    env = child_env()
    for role in ROLES[layout]:
        group = procs[0].pid if procs else 0
        with (work / f"{role}.err").open("w") as err:
            procs.append(subprocess.Popen(
                [sys.executable, __file__, "--child", role, executor, str(work / f"{role}.json")], env=env,
                stdout=subprocess.PIPE, stderr=err, text=True, process_group=group))


def stop_group(procs: list[subprocess.Popen]) -> None:
    """SIGTERM to the group, then SIGKILL to whatever is still there: nothing outlives a run."""
    if not procs:
        return
    signal_group(procs, signal.SIGTERM)
    deadline = time.monotonic() + EXIT_TIMEOUT_S
    for proc in procs:
        try:
            proc.wait(timeout=max(0.1, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            pass
    try:
        os.killpg(procs[0].pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    for proc in procs:
        proc.wait()
        if proc.stdout is not None:
            proc.stdout.close()


def signal_group(procs: list[subprocess.Popen], number: int) -> None:
    try:
        os.killpg(procs[0].pid, number)
    except ProcessLookupError:
        pass


def wait_ready(procs: list[subprocess.Popen], work: Path) -> None:
    deadline = time.monotonic() + READY_TIMEOUT_S
    waiting = list(procs)
    while waiting:
        left = deadline - time.monotonic()
        if left <= 0:
            raise RuntimeError(f"not ready within {READY_TIMEOUT_S:.0f} s: {errors(work)}")
        readable, _, _ = select.select([p.stdout for p in waiting], [], [], min(left, 1.0))
        for proc in [p for p in waiting if p.stdout in readable]:
            line = proc.stdout.readline()
            if line.strip() != "ready":
                raise RuntimeError(f"a measured process ended before it was ready "
                                   f"(exit {proc.poll()}): {errors(work)}")
            waiting.remove(proc)


def errors(work: Path) -> str:
    return " | ".join(f"{p.stem}: {p.read_text()[-1500:]}" for p in sorted(work.glob("*.err")))


def read_side(path: Path) -> Side:
    data = json.loads(path.read_text())
    snaps = [Snapshot(**s) for s in data["snapshots"]]
    if len(snaps) != 2:
        raise RuntimeError(f"{path.name}: {len(snaps)} snapshots of the window, not 2")
    return Side(data["role"], snaps[0], snaps[1], tuple(data["sequences"]))


def run_once(layout: str, executor: str, window_s: float) -> Measurement:
    with tempfile.TemporaryDirectory(prefix="tbm_composition_") as tmp:
        work = Path(tmp)
        procs: list[subprocess.Popen] = []
        try:
            start_children(layout, executor, work, procs)
            wait_ready(procs, work)
            time.sleep(WARMUP_S)
            signal_group(procs, signal.SIGUSR1)
            busy0 = machine_busy_s()
            time.sleep(window_s)
            signal_group(procs, signal.SIGUSR1)
            busy1 = machine_busy_s()
            time.sleep(DRAIN_S)
        finally:
            stop_group(procs)
        codes = [p.returncode for p in procs]
        if any(codes):
            raise RuntimeError(f"{layout}/{executor}: exit codes {codes}: {errors(work)}")
        sides = [read_side(work / f"{role}.json") for role in ROLES[layout]]
    return account(layout, executor, sides, (busy1[0] - busy0[0]) / (busy1[1] - busy0[1]))


def machine_busy_s() -> tuple[float, float]:
    """(CPU seconds busy on all cores from /proc/stat, time.monotonic())."""
    values = [int(v) for v in Path("/proc/stat").read_text().split("\n", 1)[0].split()[1:]]
    return (sum(values) - values[3] - values[4]) / CLK_TCK, time.monotonic()


def account(layout: str, executor: str, sides: list[Side], machine_cores: float) -> Measurement:
    pub, sub = sides[0], sides[-1]
    first, last = pub.start.published, pub.end.published  # published in the window: first+1 .. last
    delivered = len({s for s in sub.sequences if first < s <= last})
    received = sub.end.received - sub.start.received
    cpu_s = sum(s.end.cpu_s - s.start.cpu_s for s in sides)
    seconds = sub.end.t - sub.start.t
    return Measurement(layout, executor, cpu_ms_per_message=1e3 * cpu_s / max(1, received), received=received,
                       published=last - first, lost=(last - first) - delivered, rate_hz=received / seconds,
                       cpu_share={s.role: (s.end.cpu_s - s.start.cpu_s) / (s.end.t - s.start.t) for s in sides},
                       others_cores=machine_cores - cpu_s / seconds)


# --- the load, the repeats, the report -----------------------------------------------------------

def start_hogs() -> list[subprocess.Popen]:
    """One busy loop per core, each in its own process group."""
    return [subprocess.Popen([sys.executable, "-c", "while True: pass"], process_group=0)
            for _ in range(os.cpu_count() or 1)]


def stop_hogs(hogs: list[subprocess.Popen]) -> None:
    for hog in hogs:
        try:
            os.killpg(hog.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        hog.wait()


def combinations(repeat: int) -> list[tuple[str, str]]:
    """The four combinations, the order turned by one at each repeat."""
    combos = [(layout, executor) for layout in LAYOUTS for executor in EXECUTORS]
    turn = repeat % len(combos)
    return combos[turn:] + combos[:turn]


def measure_all(repeats: int, window_s: float, load: bool) -> list[Measurement]:
    hogs: list[subprocess.Popen] = []
    runs: list[Measurement] = []
    try:
        if load:
            hogs = start_hogs()
            time.sleep(1.0)
        for repeat in range(repeats):
            for layout, executor in combinations(repeat):
                run = run_once(layout, executor, window_s)
                runs.append(run)
                print(f"  {layout:13s} {EXECUTOR_NAMES[executor]:22s} {run.cpu_ms_per_message:.3f} ms/msg, "
                      f"{run.rate_hz:6.1f} msg/s, lost {run.lost} of {run.published}; "
                      f"rest of the machine {run.others_cores:.2f} cores", flush=True)
    finally:
        stop_hogs(hogs)
    return runs


def summary(runs: list[Measurement]) -> dict[str, dict]:
    out = {}
    for layout in LAYOUTS:
        for executor in EXECUTORS:
            mine = [r for r in runs if r.layout == layout and r.executor == executor]
            cpu = [r.cpu_ms_per_message for r in mine]
            out[f"{layout}/{executor}"] = {
                "cpu_ms_per_message": {"median": round(statistics.median(cpu), 4), "min": round(min(cpu), 4),
                                       "max": round(max(cpu), 4)},
                "rate_hz_median": round(statistics.median(r.rate_hz for r in mine), 1),
                "others_cores_median": round(statistics.median(r.others_cores for r in mine), 2),
                "lost": sum(r.lost for r in mine), "published": sum(r.published for r in mine),
                "received": sum(r.received for r in mine)}
    return out


def ratios(rows: dict[str, dict]) -> dict[str, float]:
    def median(key: str) -> float:
        return rows[key]["cpu_ms_per_message"]["median"]
    out = {f"two_over_one/{e}": median(f"two_processes/{e}") / median(f"one_process/{e}") for e in EXECUTORS}
    out.update({f"ste_over_events/{lay}": median(f"{lay}/ste") / median(f"{lay}/events") for lay in LAYOUTS})
    return {k: round(v, 2) for k, v in out.items()}


def cell(row: dict) -> str:
    cpu = row["cpu_ms_per_message"]
    loss = "" if row["lost"] == 0 else f", LOST {row['lost']} of {row['published']}"
    return f"{cpu['median']:.2f} ({cpu['min']:.2f}–{cpu['max']:.2f}) ms, {row['rate_hz_median']:.0f}/s{loss}"


def quoted_cell(low_high: tuple[float, float]) -> str:
    low, high = low_high
    return f"{low:.2f} ms" if low == high else f"{low:.2f}–{high:.2f} ms"


def print_report(rows: dict[str, dict], section: str, repeats: int) -> None:
    width = 44
    print(f"\nCPU per message delivered, both sides ({section}; median (min–max) of {repeats}; "
          f"messages/s received; loss if any), and issue 27's quoted figures:")
    print(f"{'':15s}{'SingleThreadedExecutor':{width}s}{'EventsExecutor':{width}s}quoted STE / Events")
    for layout in LAYOUTS:
        ours = "".join(f"{cell(rows[f'{layout}/{e}']):{width}s}" for e in EXECUTORS)
        quoted = " / ".join(quoted_cell(QUOTED[section][f"{layout}/{e}"]) for e in EXECUTORS)
        print(f"{layout:15s}{ours}{quoted}")
    for name, value in ratios(rows).items():
        print(f"  {name}: {value:.2f}")
    others = statistics.median(row["others_cores_median"] for row in rows.values())
    print(f"  the rest of the machine during the windows: {others:.2f} cores (median)")


def write_results(section: str, rows: dict, runs: list[Measurement], args: argparse.Namespace,
                  wall_s: float) -> None:
    old = json.loads(RESULTS.read_text()) if RESULTS.is_file() else {}
    old[section] = {
        "when": time.strftime("%Y-%m-%d %H:%M:%S"),
        "machine": {"cpus": os.cpu_count(), "python": platform.python_version(), "load_at_end": os.getloadavg()},
        "window_s": args.window_s, "repeats": args.repeats, "cpu_hogs": os.cpu_count() if args.load else 0,
        "results": rows, "ratios": ratios(rows), "quoted": QUOTED[section], "wall_s": round(wall_s, 1),
        "runs": [dataclasses.asdict(r) for r in runs]}
    result = {"benchmark": "CPU per message, one process against two, SingleThreadedExecutor against "
                           "EventsExecutor (benchmarks/composition.py)",
              "message": f"std_msgs/Float64MultiArray of {VALUES} values at {1 / PERIOD_S:.0f} Hz, reliable, "
                         f"keep last {DEPTH}",
              **{k: old[k] for k in ("quiet", "loaded") if k in old}}
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    RESULTS.write_text(json.dumps(result, indent=1) + "\n")
    print(f"wrote the {section!r} section of {RESULTS} ({wall_s:.0f} s)")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--load", action="store_true", help="a busy-loop process per core during the measurement")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--window-s", type=float, default=6.0)
    args = parser.parse_args(argv)
    if args.repeats < 1 or args.window_s <= 0:
        parser.error("--repeats must be at least 1 and --window-s positive")
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(143))  # so that the finally blocks stop the processes
    section = "loaded" if args.load else "quiet"
    start = time.monotonic()
    runs = measure_all(args.repeats, args.window_s, args.load)
    rows = summary(runs)
    print_report(rows, section, args.repeats)
    write_results(section, rows, runs, args, time.monotonic() - start)
    return 0


if __name__ == "__main__":
    if sys.argv[1:2] == ["--child"]:
        raise SystemExit(child(sys.argv[2], sys.argv[3], Path(sys.argv[4])))
    raise SystemExit(main())

"""The PLC's CPU per tick under rclpy's wait-set executor and under the EventsExecutor.

    .venv/bin/python benchmarks/plc_executor.py     (≈ 2 min; writes benchmarks/results/plc_executor.json)

A PLC process (`tbm_rig_ros.nodes.plc`, no probe) ticks either on its wall-clock timer at 1 kHz
(`timer`: state_period_sec 0.001) or on `/clock` (`clock`: sim time, this process publishes a
/clock every 1 ms of wall time, one PlcState answers each). This process subscribes to its state
and counts the states; the PLC's CPU time (user + system, /proc/<pid>/stat) over MEASURE_S after
a warm-up, divided by the states received, is its CPU per tick. Medians of REPEATS runs, the two
executors interleaved so that machine noise hits both alike.
"""

from __future__ import annotations

import json
import os
import signal
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
from domains import benchmark_domain_id  # noqa: E402

EXECUTORS = ("waitset", "events")
MODES = ("timer", "clock")
REPEATS = 2
WARMUP_S = 3.0
MEASURE_S = 6.0
CLOCK_PERIOD_S = 0.001
SERVER_CODE = """
import sys
from tbm_rig_ros.nodes import plc
from tbm_rig_ros.nodes.runtime import events_executor
from rclpy.executors import SingleThreadedExecutor
factories = {"waitset": SingleThreadedExecutor, "events": events_executor}
sys.exit(plc.main(sys.argv, executor_factory=factories[sys.argv[1]]))
"""


def cpu_s(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def run_once(executor: str, mode: str) -> dict[str, float]:
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rosgraph_msgs.msg import Clock
    from tbm_rig_msgs.msg import PlcState

    from tbm_rig_ros.nodes.qos import CLOCK_QOS, DATA_QOS
    env = dict(os.environ, ROS_DOMAIN_ID=str(benchmark_domain_id()), ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")
    sim = "true" if mode == "clock" else "false"
    proc = subprocess.Popen([sys.executable, "-c", SERVER_CODE, executor, "--ros-args", "-p", f"use_sim_time:={sim}",
                             "-p", "probe_required:=false", "-p", "state_period_sec:=0.001"],
                            env=env, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            start_new_session=True)
    context = rclpy.Context()
    rclpy.init(context=context, domain_id=int(env["ROS_DOMAIN_ID"]))
    node = rclpy.create_node("plc_executor_bench", context=context)
    spinner = SingleThreadedExecutor(context=context)
    spinner.add_node(node)
    states = [0]
    node.create_subscription(PlcState, "/rig/plc/state", lambda _m: states.__setitem__(0, states[0] + 1), DATA_QOS)
    clock = node.create_publisher(Clock, "/clock", CLOCK_QOS)
    rig_ns = [0]

    def tick_clock() -> None:
        rig_ns[0] += 1_000_000
        msg = Clock()
        msg.clock.sec, msg.clock.nanosec = divmod(rig_ns[0], 1_000_000_000)
        clock.publish(msg)
    if mode == "clock":
        node.create_timer(CLOCK_PERIOD_S, tick_clock)
    try:
        return measure(proc, spinner, states)
    finally:
        spinner.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=context)
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()


def measure(proc: subprocess.Popen, spinner, states: list[int]) -> dict[str, float]:
    def spin_for(duration_s: float) -> None:
        end = time.monotonic() + duration_s
        while time.monotonic() < end:
            spinner.spin_once(timeout_sec=0.01)
    spin_for(WARMUP_S)
    while states[0] == 0 and proc.poll() is None:
        spin_for(0.5)
    cpu0, count0, t0 = cpu_s(proc.pid), states[0], time.monotonic()
    spin_for(MEASURE_S)
    cpu1, count1, t1 = cpu_s(proc.pid), states[0], time.monotonic()
    ticks = max(1, count1 - count0)
    return {"cpu_ms_per_tick": 1e3 * (cpu1 - cpu0) / ticks, "ticks_per_s": ticks / (t1 - t0),
            "cpu_share": (cpu1 - cpu0) / (t1 - t0)}


def main() -> int:
    runs: dict[str, list[dict[str, float]]] = {f"{m}/{e}": [] for m in MODES for e in EXECUTORS}
    for _ in range(REPEATS):
        for mode in MODES:
            for executor in EXECUTORS:
                runs[f"{mode}/{executor}"].append(run_once(executor, mode))
    results = {key: {name: round(statistics.median(r[name] for r in values), 4) for name in values[0]}
               for key, values in runs.items()}
    print(json.dumps(results, indent=1))
    out = ROOT / "benchmarks" / "results" / "plc_executor.json"
    out.write_text(json.dumps({"results": results, "runs": runs, "repeats": REPEATS, "measure_s": MEASURE_S},
                              indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

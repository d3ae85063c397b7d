"""Fresh clients calling the PLC's services right after discovery: is every call answered?

    .venv/bin/python scripts/service_stress.py [--clients 500] [--executor both] [--mode retry]

For each executor (`waitset`: rclpy's SingleThreadedExecutor, `events`: rclpy.experimental's
EventsExecutor) a PLC (`tbm_rig_ros.nodes.plc`, wall clock, no probe) is started in a process of
its own; then `--workers` client processes make `--clients` calls in all. Every call is made by
a fresh client: a new rclpy context (a new DDS participant, discovered from nothing), node and
client, which waits for the service (`service_is_ready`) and calls at once, cycling through
`--services`. `--mode raw` sends once and waits `--reply-timeout-s` (what a plain rclpy client
does; shows the drop); `--mode retry` calls as the conductor does
(`tbm_rig_ros.experiment.service_calls.call_service`, the same request id on every attempt, a
new client after every two unanswered attempts on one: `recreated` counts the calls that needed one).

Prints one summary line per executor and, with `--json`, writes the results. Exits 1 when any call
was unanswered, or when a client saw another server of its service (`servers_seen_max` > 1: a
graph of someone else's in this ROS_DOMAIN_ID; the PLC runs in a namespace of its own,
`/stress_<pid>`, so that only a graph of this script's could be one).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import select
import signal
import subprocess
import sys
import time
from dataclasses import asdict, dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
EXECUTORS = ("waitset", "events")
SERVICES = ("start_once", "run_program", "estop")
PROGRAM_YAML = "name: stress\nsteps:\n  - {name: turn, thrust_n: 0, speed_rpm: 20, duration_s: 1}\n"
SERVER_READY_TIMEOUT_S = 60.0
UNSENT_MARK = "reply not sent"          # the PLC's error line for a reply rmw did not send
RMW_UNSENT_MARK = "failed to send response"  # rclpy's RuntimeWarning for the same


@dataclass(frozen=True)
class Call:
    """One fresh client's call: what it called, whether a reply came, and how long it took."""

    service: str
    request_id: str
    answered: bool
    discover_s: float   # context, node and client created until service_is_ready
    reply_s: float      # the first request sent until the reply (or the give-up)
    servers: int        # servers of the service this client saw (1 unless a foreign graph shares the domain)
    error: str = ""
    clients: int = 1    # clients the call used (more than 1: call_service re-created it)


@dataclass(frozen=True)
class Summary:
    executor: str
    mode: str
    calls: int
    answered: int
    unanswered: int
    unanswered_unexecuted: int  # unanswered calls whose request id the server never logged
    unsent_logged: int          # replies the server reported as not sent
    repeats_answered: int       # requests the server answered from its request log
    recreated: int              # calls that needed a re-created client (answered or not)
    recreated_answered: int     # of those, the answered
    servers_seen_max: int       # most servers of one service a client saw (1: no foreign server)
    discover_s_median: float
    discover_s_max: float
    reply_s_median: float
    reply_s_max: float
    wall_s: float
    stalled_workers: int = 0    # workers stuck with clients left, replaced (`run_workers`)


# --- the server ------------------------------------------------------------------------------
SERVER_CODE = """
import sys
from tbm_rig_ros.nodes import plc
from tbm_rig_ros.nodes.runtime import events_executor
from rclpy.executors import SingleThreadedExecutor
factories = {"waitset": SingleThreadedExecutor, "events": events_executor}
sys.exit(plc.main(sys.argv, executor_factory=factories[sys.argv[1]]))
"""


def start_server(executor: str, env: dict[str, str], log_path: Path, namespace: str) -> subprocess.Popen:
    args = [sys.executable, "-c", SERVER_CODE, executor, "--ros-args", "-r", f"__ns:={namespace}",
            "-p", "use_sim_time:=false",
            "-p", "probe_required:=false", "-p", "state_period_sec:=0.02"]
    log = open(log_path, "w")
    proc = subprocess.Popen(args, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                            env=env, cwd=ROOT)
    deadline = time.monotonic() + SERVER_READY_TIMEOUT_S
    while "ready" not in log_path.read_text():
        if proc.poll() is not None or time.monotonic() > deadline:
            stop_process(proc)
            raise SystemExit(f"the PLC ({executor}) did not get ready:\n{log_path.read_text()[-3000:]}")
        time.sleep(0.05)  # polling a log file for a child's start-up line
    return proc


def stop_process(proc: subprocess.Popen, timeout_s: float = 10.0) -> None:
    if proc.poll() is None:
        proc.send_signal(signal.SIGINT)
        try:
            proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


# --- a client worker -------------------------------------------------------------------------
def request_for(service: str, request_id: str):
    from std_srvs.srv import Trigger
    from tbm_rig_msgs.srv import Command, RunProgram
    if service == "run_program":
        return RunProgram, RunProgram.Request(program_yaml=PROGRAM_YAML, request_id=request_id)
    if service == "start_once":
        return Command, Command.Request(request_id=request_id)
    return Trigger, Trigger.Request()


def one_call(index: int, service: str, namespace: str, mode: str, reply_timeout_s: float) -> Call:
    """A fresh context, node and client; wait for the service, call once (raw) or as the
    conductor does (retry); everything destroyed again."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node
    from rclpy.signals import SignalHandlerOptions

    from tbm_rig_ros.plc.requests import new_request_id
    request_id = new_request_id(f"stress{os.getpid()}x{index}") if service != "estop" else ""
    srv_type, request = request_for(service, request_id)
    context = rclpy.Context()
    rclpy.init(context=context, signal_handler_options=SignalHandlerOptions.NO)
    node = Node(f"stress_{os.getpid()}_{index}", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    try:
        start = time.monotonic()
        client = node.create_client(srv_type, f"{namespace}/plc/{service}")
        return _timed_call(executor, node, client, request, service, request_id, mode, reply_timeout_s, start)
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=context)


def _timed_call(executor, client_node, client, request, service, request_id, mode, reply_timeout_s,
                start) -> Call:
    from tbm_rig_ros.experiment.errors import ConductorError
    from tbm_rig_ros.experiment.service_calls import call_service, spin_until
    spin_until(executor, client.service_is_ready, 60.0, f"service {client.srv_name}")
    discovered = time.monotonic()
    servers = client_node.count_services(client.srv_name)
    clients = [client]
    try:
        if mode == "raw":
            future = client.call_async(request)
            spin_until(executor, future.done, reply_timeout_s, f"reply from {client.srv_name}")
        else:
            call_service(executor, client_node, client, request, timeout_s=reply_timeout_s,
                         on_new_client=lambda _old, new: clients.append(new))
        answered, error = True, ""
    except ConductorError as exc:
        answered, error = False, str(exc)
    return Call(service, request_id, answered, discovered - start, time.monotonic() - discovered, servers, error,
                len(clients))


def run_worker(first: int, count: int, services: list[str], namespace: str, mode: str,
               reply_timeout_s: float) -> None:
    for index in range(first, first + count):
        call = one_call(index, services[index % len(services)], namespace, mode, reply_timeout_s)
        print(json.dumps(asdict(call)), flush=True)


# --- the run ---------------------------------------------------------------------------------
def run_executor(executor: str, args, env: dict[str, str], log_dir: Path) -> tuple[Summary, list[Call]]:
    log_path = log_dir / f"plc_{executor}.log"
    namespace = f"/stress_{os.getpid()}"
    server = start_server(executor, env, log_path, namespace)
    start = time.monotonic()
    try:
        calls, stalled = run_workers(args, env, namespace)
    finally:
        stop_process(server)
    wall_s = time.monotonic() - start
    summary = summarise(executor, args.mode, calls, log_path.read_text(), wall_s)
    return dataclasses.replace(summary, stalled_workers=stalled), calls


STALL_S = 100.0     # no call's line for this long: the worker is stuck (a call waits at most 60 + 30 s)
RESTARTS_MAX = 2    # a stuck worker's remaining clients run in a new worker, at most this often


def run_workers(args, env: dict[str, str], namespace: str) -> tuple[list[Call], int]:
    """Every call of every worker, and how many workers were stuck and replaced: a worker once
    stopped calling for good inside a fresh context's set-up or tear-down (after an answered
    call), so its remaining clients run in a new worker and the stall is counted, not hidden."""
    shares = [args.clients // args.workers + (1 if w < args.clients % args.workers else 0)
              for w in range(args.workers)]
    firsts = [sum(shares[:w]) for w in range(args.workers)]
    pending = [(first, share) for first, share in zip(firsts, shares) if share]
    calls: list[Call] = []
    stalled = 0
    for attempt in range(RESTARTS_MAX + 1):
        workers = [(first, share, _start_worker(args, env, namespace, first, share)) for first, share in pending]
        pending = []
        for first, share, worker in workers:
            done = _collect(worker, STALL_S)
            calls += done
            if len(done) < share and attempt < RESTARTS_MAX:
                stalled += 1
                pending.append((first + len(done), share - len(done)))
        if not pending:
            break
    return calls, stalled


def _start_worker(args, env: dict[str, str], namespace: str, first: int, count: int) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, __file__, "--worker", str(first), str(count),
                             "--services", ",".join(args.services), "--namespace", namespace,
                             "--mode", args.mode, "--reply-timeout-s", str(args.reply_timeout_s)],
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, env=env, cwd=ROOT)


def _collect(worker: subprocess.Popen, stall_s: float) -> list[Call]:
    """The worker's calls, line by line, until it exits or prints nothing for `stall_s`; then stopped."""
    calls = []
    try:
        while select.select([worker.stdout], [], [], stall_s)[0]:
            line = worker.stdout.readline()
            if not line:
                break
            if line.startswith("{"):
                calls.append(Call(**json.loads(line)))
    finally:
        stop_process(worker)
    return calls


def summarise(executor: str, mode: str, calls: list[Call], server_log: str, wall_s: float) -> Summary:
    def median(values: list[float]) -> float:
        ordered = sorted(values)
        return ordered[len(ordered) // 2] if ordered else float("nan")
    discover = [c.discover_s for c in calls]
    reply = [c.reply_s for c in calls if c.answered]
    answered = sum(c.answered for c in calls)
    unsent = sum(UNSENT_MARK in line or RMW_UNSENT_MARK in line for line in server_log.splitlines())
    repeats = server_log.count("(a repeat: answered as before)")
    unexecuted = sum(not c.answered and bool(c.request_id) and c.request_id not in server_log for c in calls)
    recreated = [c for c in calls if c.clients > 1]
    return Summary(executor, mode, len(calls), answered, len(calls) - answered, unexecuted, unsent, repeats,
                   len(recreated), sum(c.answered for c in recreated),
                   max((c.servers for c in calls), default=0),
                   round(median(discover), 4), round(max(discover, default=float("nan")), 4),
                   round(median(reply), 4), round(max(reply, default=float("nan")), 4), round(wall_s, 2))


def parse(argv: list[str] | None = None):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--clients", type=int, default=500, help="fresh clients in all (default 500)")
    p.add_argument("--executor", choices=(*EXECUTORS, "both"), default="both")
    p.add_argument("--mode", choices=("raw", "retry"), default="retry")
    p.add_argument("--workers", type=int, default=4, help="client processes at once (default 4)")
    p.add_argument("--services", type=lambda s: s.split(","), default=list(SERVICES),
                   help=f"services called in turn (default {','.join(SERVICES)})")
    p.add_argument("--reply-timeout-s", type=float, default=30.0,
                   help="raw: the wait for the reply; retry: call_service's timeout (default 30, the "
                        "conductor's: a loaded CI host once needed more than 10)")
    p.add_argument("--json", type=Path, help="write the summaries and every call here")
    p.add_argument("--log-dir", type=Path, help="the PLC's output goes here (default: a temporary folder)")
    p.add_argument("--worker", nargs=2, type=int, metavar=("FIRST", "COUNT"), help=argparse.SUPPRESS)
    p.add_argument("--namespace", default="", help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    for name in ("clients", "workers"):
        if getattr(args, name) < 1:
            p.error(f"--{name.replace('_', '-')}={getattr(args, name)} refused: allowed an integer >= 1")
    unknown = set(args.services) - {*SERVICES, "start", "stop"}
    if unknown:
        p.error(f"--services {sorted(unknown)} refused: allowed {', '.join((*SERVICES, 'start', 'stop'))}")
    return args


def _exit_on_signal(number: int, _frame) -> None:
    raise SystemExit(128 + number)


def main(argv: list[str] | None = None) -> int:
    args = parse(argv)
    if args.worker:
        run_worker(*args.worker, args.services, args.namespace, args.mode, args.reply_timeout_s)
        return 0
    import tempfile
    signal.signal(signal.SIGTERM, _exit_on_signal)  # the finally clauses stop the PLC and the workers
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    executors = EXECUTORS if args.executor == "both" else (args.executor,)
    with tempfile.TemporaryDirectory(prefix="service_stress_") as tmp:
        log_dir = args.log_dir or Path(tmp)
        log_dir.mkdir(parents=True, exist_ok=True)
        results = [run_executor(executor, args, env, log_dir) for executor in executors]
    for summary, calls in results:
        print(json.dumps(asdict(summary)), flush=True)
        for call in calls:
            if not call.answered:
                print(f"  unanswered: {call.service} request_id={call.request_id!r}: {call.error}", flush=True)
    if args.json:
        args.json.write_text(json.dumps([{"summary": asdict(s), "calls": [asdict(c) for c in calls]}
                                         for s, calls in results], indent=1))
    return 0 if all(s.unanswered == 0 and s.servers_seen_max == 1 for s, _ in results) else 1


if __name__ == "__main__":
    raise SystemExit(main())

"""Soak the end of a run: rig graphs stopped at random moments while a CPU hog loads every core.

Each run is one of:

- ``sigint``: ``tbm-rig up`` (the packaged rig, sim time at real-time pace), SIGINT a random
  1–8 s of wall time after every node said it is ready (under the hog the start alone takes
  5–15 s);
- ``programme``: ``tbm-rig experiment`` with a short programme (a 2 kN cut of random 6–12 s of rig
  time, flat out), which ends the run itself when the programme completes.

In every run each topic's messages in the bag must equal what its publisher logged it published
(`transport.published_check`), the recorder must report nothing missing, and the command must
exit 0. Prints one line per run and a summary; exits 1 if any run failed.

    .venv/bin/python scripts/soak_end_of_run.py --runs 30 [--seed 1] [--domain 5] [--out DIR]
"""

from __future__ import annotations

import argparse
import os
import random
import re
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import yaml

from tbm_rig_ros.transport.published_check import check_published, logged_counts

TBM_RIG = [sys.executable, "-m", "tbm_rig_ros.cli"]
RUN_TIMEOUT_S = 180.0
SIGINT_AFTER_S = (1.0, 8.0)
READY_TIMEOUT_S = 120.0
ORDERED_STOP = re.compile(r"\(ordered stop (\d+\.\d+) s\)")  # the recorder's closing line
RIG_NODES = 6  # bearing_sim, plc, dh5980_x, dh5980_y, thermo_body, recorder
CUT_S = (6.0, 12.0)  # the 2 kN ramp takes 2 s at 1 kN/s and the analyser needs a 3 s hold


@dataclass(frozen=True)
class RunResult:
    mode: str
    detail: str
    exit_code: int
    problems: tuple[str, ...]
    messages: int
    wall_s: float
    ordered_stop_s: float | None  # the recorder's wait at the end for the publishers' last messages

    @property
    def passed(self) -> bool:
        return self.exit_code == 0 and not self.problems

    def line(self) -> str:
        verdict = "equal" if self.passed else "FAILED: " + "; ".join(
            ([f"exit code {self.exit_code}"] if self.exit_code else []) + list(self.problems))
        stop = "?" if self.ordered_stop_s is None else f"{self.ordered_stop_s:.2f}"
        return (f"{self.mode:9s} {self.detail:24s} {self.messages:6d} messages {self.wall_s:5.1f} s "
                f"(ordered stop {stop} s)  {verdict}")


class CpuHog:
    """`processes` busy processes (one per core: a full load) for as long as it is entered."""

    def __init__(self, processes: int) -> None:
        self.count = processes
        self.processes: list[subprocess.Popen] = []

    def __enter__(self) -> CpuHog:
        self.processes = [subprocess.Popen([sys.executable, "-c", "while True: pass"])
                          for _ in range(self.count)]
        return self

    def __exit__(self, *exc) -> None:
        for p in self.processes:
            p.kill()
            p.wait(5)

    def busy(self) -> bool:
        """Every hog process still runs."""
        return all(p.poll() is None for p in self.processes)


def _env(domain: int) -> dict[str, str]:
    return {**os.environ, "ROS_DOMAIN_ID": str(domain), "ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST",
            "PYTHONUNBUFFERED": "1"}


def run_sigint(work: Path, domain: int, after_s: float) -> RunResult:
    """`tbm-rig up` in `work`, SIGINT after `after_s`; the bag checked against the nodes' lines."""
    started = time.monotonic()
    log = work / "up.log"
    with log.open("w") as out:
        up = subprocess.Popen([*TBM_RIG, "up"], cwd=work, env=_env(domain), stdout=out,
                              stderr=subprocess.STDOUT, start_new_session=True)
        try:
            _wait_ready(log, up)
            time.sleep(after_s)
            up.send_signal(signal.SIGINT)
            code = up.wait(timeout=RUN_TIMEOUT_S)
        finally:
            if up.poll() is None:
                os.killpg(up.pid, signal.SIGKILL)
                up.wait()
    bags = sorted((work / "runs" / "up").glob("rig_*"))
    return _result("sigint", f"after {after_s:.1f} s", code, bags, log.read_text(), started)


def _wait_ready(log: Path, up: subprocess.Popen) -> None:
    """Until every node of the rig has logged ``ready`` (`runtime.run_node`)."""
    deadline = time.monotonic() + READY_TIMEOUT_S
    while log.read_text().count("]: ready") < RIG_NODES:
        if up.poll() is not None or time.monotonic() > deadline:
            raise RuntimeError(f"the rig did not come up within {READY_TIMEOUT_S:g} s:\n{log.read_text()[-2000:]}")
        time.sleep(0.1)


def short_programme(cut_s: float) -> dict:
    return {"name": f"soak-cut-{cut_s:.1f}s", "interference_um": 30, "steps": [
        {"name": "run-up", "thrust_n": 0, "speed_rpm": 20, "clamp_mpa": 10, "duration_s": 0.5},
        {"name": "cut", "thrust_n": 2000, "speed_rpm": 20, "clamp_mpa": 10, "duration_s": round(cut_s, 1)},
        {"name": "unload", "thrust_n": 0, "speed_rpm": 0, "clamp_mpa": 10, "duration_s": 0.5}]}


def run_programme(work: Path, domain: int, cut_s: float) -> RunResult:
    """`tbm-rig experiment` of a short programme; ends when the programme completes."""
    started = time.monotonic()
    program = work / "program.yaml"
    program.write_text(yaml.safe_dump(short_programme(cut_s)), encoding="utf-8")
    done = subprocess.run([*TBM_RIG, "experiment", "--out", str(work / "run"), "--program", str(program)],
                          cwd=work, env=_env(domain), capture_output=True, text=True, timeout=RUN_TIMEOUT_S)
    bag = work / "run" / "bag"
    return _result("programme", f"cut {cut_s:.1f} s", done.returncode, [bag] if bag.exists() else [],
                   done.stdout + done.stderr, started)


def _result(mode: str, detail: str, code: int, bags: list[Path], output: str, started: float) -> RunResult:
    stop = ORDERED_STOP.search(output)
    stop_s = float(stop[1]) if stop else None
    if len(bags) != 1:
        return RunResult(mode, detail, code, (f"{len(bags)} bags",), 0, time.monotonic() - started, stop_s)
    problems = tuple(check_published(bags[0], output))
    return RunResult(mode, detail, code, problems, sum(logged_counts(output).values()),
                     time.monotonic() - started, stop_s)


def soak_once(work: Path, domain: int, rng: random.Random, mode: str | None = None) -> RunResult:
    """One run in `work` (created), of `mode` (random if None)."""
    work.mkdir(parents=True)
    mode = mode or rng.choice(("sigint", "programme"))
    if mode == "sigint":
        return run_sigint(work, domain, rng.uniform(*SIGINT_AFTER_S))
    return run_programme(work, domain, rng.uniform(*CUT_S))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=30)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--domain", type=int, default=5, help="ROS_DOMAIN_ID (apart from the tests' 10–129 "
                        "and the benchmarks' 130–229)")
    parser.add_argument("--hog", type=int, default=os.cpu_count() or 2, help="busy processes (default: one per core)")
    parser.add_argument("--out", type=Path, default=None, help="keep the runs here (default: a temporary directory)")
    args = parser.parse_args(argv)
    rng = random.Random(args.seed)
    with tempfile.TemporaryDirectory(prefix="soak-") as tmp, CpuHog(args.hog):
        root = args.out or Path(tmp)
        results = []
        for i in range(args.runs):
            results.append(soak_once(root / f"run_{i:02d}", args.domain, rng))
            print(f"run {i + 1:2d}/{args.runs}: {results[-1].line()}", flush=True)
    passed = sum(r.passed for r in results)
    stops = sorted(r.ordered_stop_s for r in results if r.ordered_stop_s is not None)
    median = f"{stops[len(stops) // 2]:.2f} s (max {stops[-1]:.2f} s)" if stops else "?"
    print(f"soak: {passed} of {len(results)} runs with every published message in the bag "
          f"({sum(r.messages for r in results)} messages; hog of {args.hog} busy processes; "
          f"ordered stop median {median})")
    return 0 if passed == len(results) else 1


if __name__ == "__main__":
    raise SystemExit(main())

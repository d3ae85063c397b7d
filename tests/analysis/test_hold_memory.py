"""A bag whose hold does not fit a small memory budget is summarised for the paper report within
it (issue 17): the peak resident memory of a child process (VmHWM, as benchmarks/analyse.py) above
its resident memory once the analyser is imported stays within the budget's share for signals
(`memory_mb - BASE_MB`). The growth, not the whole peak, is what the budget sizes: the imported
libraries' resident pages varied by 65 MB between a fresh CI venv (305 MB peak) and this one (240)."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np

from analysis.paper_bag_factory import BagSpec, Step, plc_states, write_bag
from tbm_rig_ros.analysis.streaming import BASE_MB, BYTES_PER_CHUNK_SAMPLE

FS = 20_000.0
HOLD_S = 250.0
BUDGET_MB = 256
CHILD = """
import json, sys
from tbm_rig_ros.analysis.streaming import MemoryBudget
from tbm_rig_ros.paper.report import summarise_bag
def rss_mb(field):
    with open("/proc/self/status") as status:
        return next(int(line.split()[1]) for line in status if line.startswith(field)) / 1024
base = rss_mb("VmRSS")
summary = summarise_bag(sys.argv[1], MemoryBudget(int(sys.argv[2])))
(result,) = summary.measured.values()
print(json.dumps({"peak_rss_mb": rss_mb("VmHWM"), "base_rss_mb": base, "cut": result.cut, "samples": result.samples, "peak": result.peak}))
"""


def test_a_long_hold_is_summarised_within_a_small_budget(tmp_path):
    steps = [Step(1, 0, 20, 30), Step(HOLD_S, 5000, 20, 30), Step(1, 0, 0, 30)]
    n = int(sum(s.duration_s for s in steps) * FS)
    x = np.random.default_rng(5).normal(0, 0.5, n).astype(np.float32)
    bag = write_bag(tmp_path / "long", BagSpec(plc=plc_states(steps, period_s=1.0),
                                               accel={"/rig/sensors/dh5980_x/accel": ("seat_x", FS, x)}))
    assert HOLD_S * FS * BYTES_PER_CHUNK_SAMPLE > BUDGET_MB * 2**20   # the whole hold in memory would not fit
    out = subprocess.run([sys.executable, "-c", CHILD, str(bag), str(BUDGET_MB)], check=True, capture_output=True,
                         text=True, cwd=tmp_path)
    got = json.loads(out.stdout.strip().splitlines()[-1])
    assert got["cut"] and got["samples"] > 0.99 * (HOLD_S - 2) * FS
    assert got["peak_rss_mb"] - got["base_rss_mb"] < BUDGET_MB - BASE_MB, got

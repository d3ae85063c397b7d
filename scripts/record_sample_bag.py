"""Re-record the sample bag (bags/sample/, see bags/README.md) with today's model.

Runs `tbm-rig experiment --program tbm_rig_ros/programs/sample.yaml` into a scratch directory under
bags/, checks that the new bag records today's model hash (`model.fingerprint`), then puts it in
place of bags/sample/bag and regenerates bags/sample/analysis.txt and analysis.csv with
`tbm-rig analyse bags/sample/bag --out bags/sample`, run from the repository root so that the text
names the bag by its path in the repository. Prints the analysis; exits 1 (the old sample left
alone) if the run or the check fails.

    .venv/bin/python scripts/record_sample_bag.py
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from tbm_rig_ros.bag import read_metadata
from tbm_rig_ros.model.fingerprint import MODEL_HASH_KEY, model_hash, simulator_parameters

ROOT = Path(__file__).resolve().parents[1]
SAMPLE = Path("bags") / "sample"          # relative: analysis.txt names the bag by this path
PROGRAM = Path("tbm_rig_ros") / "programs" / "sample.yaml"
TBM_RIG = [sys.executable, "-m", "tbm_rig_ros.cli"]
RUN_TIMEOUT_S = 900.0                     # the run takes ~30-60 s of wall time on 2 cores


def todays_hash(bag: Path) -> str:
    """The hash today's simulator would record for the bag's model profile and vibration model."""
    custom = read_metadata(bag).custom_data
    return model_hash(simulator_parameters(custom["model_profile"]), custom["vibration_model"])


def record(scratch: Path) -> Path:
    """The sample program through the rig into `scratch`/run/bag; its path."""
    out = scratch / "run"
    subprocess.run([*TBM_RIG, "experiment", "--out", str(out), "--program", str(PROGRAM)], cwd=ROOT,
                   check=True, timeout=RUN_TIMEOUT_S)
    return out / "bag"


def check(bag: Path) -> None:
    recorded = read_metadata(bag).custom_data.get(MODEL_HASH_KEY)
    if recorded != todays_hash(bag):
        raise SystemExit(f"record_sample_bag: the new bag records {MODEL_HASH_KEY}={recorded}, today's model "
                         f"is {todays_hash(bag)}; the old sample is left in place")


def install(bag: Path) -> None:
    """`bag` in place of bags/sample/bag, and the analysis files regenerated from it."""
    target = ROOT / SAMPLE / "bag"
    shutil.rmtree(target)
    shutil.move(str(bag), str(target))
    subprocess.run([*TBM_RIG, "analyse", str(SAMPLE / "bag"), "--out", str(SAMPLE)], cwd=ROOT, check=True,
                   timeout=RUN_TIMEOUT_S)


def main() -> int:
    with tempfile.TemporaryDirectory(prefix=".sample-", dir=ROOT / "bags") as scratch:
        try:
            bag = record(Path(scratch))
        except (subprocess.CalledProcessError, subprocess.TimeoutExpired) as exc:
            print(f"record_sample_bag: the run failed ({exc}); the old sample is left in place", file=sys.stderr)
            return 1
        check(bag)
        install(bag)
    print(f"record_sample_bag: {SAMPLE / 'bag'} re-recorded; {SAMPLE / 'analysis.txt'} and "
          f"{SAMPLE / 'analysis.csv'} regenerated")
    return 0


if __name__ == "__main__":
    sys.exit(main())

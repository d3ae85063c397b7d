"""A full disk: the recorder keeps running, says what failed, exits 1, and what it flushed before
the disk filled is recoverable. The disk is a 1 MiB tmpfs the test mounts (CI runs as root)."""

from __future__ import annotations

import shutil
import signal
import subprocess
import time

import pytest
from publishers import publisher, record
from waiting import wait_until

from tbm_rig_ros.bag import BagReader, recover_bag

pytestmark = pytest.mark.system


@pytest.fixture()
def small_disk(tmp_path):
    mount = tmp_path / "disk"
    mount.mkdir()
    subprocess.run(["mount", "-t", "tmpfs", "-o", "size=1m", "tmpfs", str(mount)], check=True)
    yield mount
    subprocess.run(["umount", "-l", str(mount)], check=True)


def test_a_full_disk_is_reported_and_the_flushed_data_survives(tmp_path, ros_env, small_disk):
    bag = small_disk / "bag"
    with publisher("/full/accel", 100.0, ros_env, samples=5000) as pub:  # 20 kB blocks, 2 MB/s
        pub.wait_for_line("publishing", timeout_s=30)
        with record(ros_env, "-o", str(bag), "/full/accel") as rec:
            rec.wait_for_line(r"message not written", timeout_s=30)
            moment = time.monotonic() + 1.0  # the recorder goes on running with the disk full
            wait_until(lambda: time.monotonic() >= moment, 5, "a second of a full disk",
                       lambda: time.sleep(0.05))
            assert rec.proc.poll() is None, rec.output()
            rec.proc.send_signal(signal.SIGINT)
            assert rec.proc.wait(timeout=30) == 1, rec.output()
            output = rec.output()
    assert "No space left on device" in output and "bag recover" in output
    assert "Traceback" not in output
    copy = tmp_path / "copy"
    shutil.copytree(bag, copy)
    recover_bag(copy)
    with BagReader(copy) as reader:
        sequences = [m.sequence for m in reader.messages()]
    assert len(sequences) >= 10 and sequences == list(range(sequences[0], sequences[0] + len(sequences)))

"""Fast DDS keeps a deleted writer's samples for a reader that takes late (`scripts/repro_lost_tail.py`):
the losses the project saw at the end of a run were its own (README, "Every message published is in
the bag")."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.system

ROOT = Path(__file__).resolve().parents[2]
_spec = importlib.util.spec_from_file_location("repro_lost_tail", ROOT / "scripts" / "repro_lost_tail.py")
repro = importlib.util.module_from_spec(_spec)
sys.modules["repro_lost_tail"] = repro
_spec.loader.exec_module(repro)


@pytest.mark.parametrize("ack", [False, True], ids=["no-ack-wait", "ack-wait"])
def test_a_reader_that_takes_after_the_writer_exited_gets_every_message(ros_env, ack):
    # 600 numbered messages at 1 kHz, under the reader's depth of 1000: all must come
    assert repro.one_run(600, 1000.0, ack) == (600, 1, 600)


def test_beyond_the_depth_a_late_reader_keeps_the_last_messages_not_the_first(ros_env):
    assert repro.one_run(1500, 2000.0, False) == (1000, 501, 1500)

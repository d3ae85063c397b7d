"""Fixtures for the tbm_rig_ros.bag tests (helpers are fixtures: test modules import nothing
from here, which works whatever pytest import mode the project uses)."""

from __future__ import annotations

import struct
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from waiting import run_within

from tbm_rig_ros.bag import BagWriter, QosProfile

S = 1_000_000_000
T0 = 1_700_000_000 * S  # a plausible epoch time (ns); tests repeat these two constants


def _fake_temperature_cdr(value: float) -> bytes:
    """CDR of a sensor_msgs/Temperature with zero stamp and empty frame_id, built by hand."""
    return (b"\x00\x01\x00\x00" + struct.pack("<iII", 0, 0, 1) + b"\x00" + b"\x00" * 3
            + struct.pack("<dd", value, 0.0))


def _write_two_topic_bag(path: Path, count: int = 5, **writer_args: Any) -> Path:
    """A deterministic bag: /rig/temp (Temperature) and /clock (Clock) with hand-made CDR."""
    with BagWriter(path, custom_data={"rig": "tbm-a", "run": "7"}, **writer_args) as bag:
        bag.add_topic("/rig/temp", "sensor_msgs/msg/Temperature",
                      [QosProfile(reliability="best_effort", depth=5)])
        bag.add_topic("/clock", "rosgraph_msgs/Clock",
                      [QosProfile(durability="transient_local", depth=1)])
        for i in range(count):
            bag.write("/rig/temp", _fake_temperature_cdr(20.0 + i), T0 + i * S, sequence=i + 1)
            bag.write("/clock", b"\x00\x01\x00\x00" + struct.pack("<iI", 100 + i, 0),
                      T0 + i * S + 500, publish_time_ns=T0 + i * S + 400, sequence=i)
    return path


@pytest.fixture()
def run_quickly() -> Callable[..., Any]:
    """``run_quickly(fn, limit_s=5.0)``: call fn, failing the test if it hangs."""
    return lambda function, limit_s=5.0: run_within(function, limit_s)


@pytest.fixture()
def fake_temperature_cdr() -> Callable[[float], bytes]:
    """``fake_temperature_cdr(value)``: serialized Temperature bytes without rclpy."""
    return _fake_temperature_cdr


@pytest.fixture()
def make_two_topic_bag() -> Callable[..., Path]:
    """``make_two_topic_bag(path, count=5, **writer_args)``: write the standard test bag."""
    return _write_two_topic_bag

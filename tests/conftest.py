"""Shared fixtures: isolated ROS environments for tests that start nodes."""

from __future__ import annotations

import itertools
import os

import pytest

_domains = itertools.count(0)
# The tests' ROS_DOMAIN_IDs; the benchmarks use 130–229 (benchmarks/domains.py).
TEST_DOMAIN_IDS = range(10, 130)


def _worker() -> tuple[int, int]:
    """(this pytest-xdist worker's index, how many workers); (0, 1) without xdist."""
    name = os.environ.get("PYTEST_XDIST_WORKER", "")   # gw0, gw1, …
    count = max(1, int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1")))
    return (int(name[2:]) % count if name.startswith("gw") else 0), count


def unique_domain_id() -> int:
    """A ROS_DOMAIN_ID no other test of this session uses: each xdist worker has its own share of
    TEST_DOMAIN_IDS, cycled from a start derived from the pid."""
    index, count = _worker()
    share = len(TEST_DOMAIN_IDS) // count
    return TEST_DOMAIN_IDS.start + index * share + (os.getpid() * 7 + next(_domains)) % share


@pytest.fixture
def ros_env(monkeypatch) -> dict[str, str]:
    """Environment for child processes and for rclpy in this process: own domain, localhost."""
    domain = str(unique_domain_id())
    monkeypatch.setenv("ROS_DOMAIN_ID", domain)
    monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
    return dict(os.environ)


@pytest.fixture
def ros_probe(ros_env):
    """An rclpy node of the test's own (in its own context, in the test's domain) and a `spin`
    that blocks for at most 50 ms — the `poll` for `waiting.wait_until`."""
    import rclpy
    context = rclpy.Context()
    rclpy.init(context=context)
    node = rclpy.create_node("probe", context=context)
    executor = rclpy.executors.SingleThreadedExecutor(context=context)
    executor.add_node(node)
    yield node, lambda: executor.spin_once(timeout_sec=0.05)
    executor.shutdown()
    node.destroy_node()
    rclpy.try_shutdown(context=context)

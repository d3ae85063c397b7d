"""Shared fixtures: isolated ROS environments for tests that start nodes."""

from __future__ import annotations

import fcntl
import itertools
import os
import threading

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


ROS_GRAPH_DIRS = frozenset({"system", "nodes", "launch", "experiment"})
"""Test directories whose modules start ROS graphs or nodes."""
GRAPH_LOCK_WAIT_S = 1800.0


def pytest_collection_modifyitems(config, items) -> None:
    """Note the modules that start ROS processes: by directory, or a test with a ROS fixture."""
    tests = config.rootpath / "tests"
    config.stash[_ROS_MODULES] = {item.path for item in items
                                  if item.path.relative_to(tests).parts[0] in ROS_GRAPH_DIRS
                                  or {"ros_env", "ros_probe"} & set(item.fixturenames)
                                  or item.get_closest_marker("system")}


_ROS_MODULES = pytest.StashKey[set]()


@pytest.fixture(scope="module", autouse=True)
def _one_graph_at_a_time(request, tmp_path_factory):
    """Under pytest-xdist, a module that starts ROS processes holds a lock shared by the workers for
    all its tests and module fixtures, so one graph runs at a time as in a serial run (with two at
    once, a clean-clone run failed the bridge node's 10 s subscription wait); the other worker
    meanwhile runs modules without ROS."""
    run = os.environ.get("PYTEST_XDIST_TESTRUNUID")
    if run is None or request.node.path not in request.config.stash.get(_ROS_MODULES, set()):
        yield
        return
    shared = tmp_path_factory.getbasetemp().parent   # the workers' basetemps (popen-gwN) share it
    with open(shared / f"ros-graphs-{run}.lock", "a+") as lock:
        taker = threading.Thread(target=fcntl.flock, args=(lock, fcntl.LOCK_EX), daemon=True)
        taker.start()   # a blocking flock, waited for with a timeout (the lock is the open file's)
        taker.join(GRAPH_LOCK_WAIT_S)
        if taker.is_alive():
            pytest.fail(f"waited {GRAPH_LOCK_WAIT_S:g} s for the other worker's ROS graph tests")
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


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

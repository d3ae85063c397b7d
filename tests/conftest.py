"""Shared fixtures: isolated ROS environments for tests that start nodes; the `ros` marker.

Tiers: `pytest -m "not ros and not slow"` is the fast tier (no test that starts ROS, nor the one slow
test marked `slow`); `pytest -m system` the
real graphs of tests/system; plain `pytest` everything. Every test that starts ROS is marked `ros`
here (`starts_ros`), and every other test runs where rcl cannot start (REFUSE_ROS)."""

from __future__ import annotations

import fcntl
import os
import threading

import pytest

from domain_ids import TEST_DOMAIN_IDS, unique_domain_id  # noqa: F401  (one counter: see domain_ids)


ROS_FIXTURES = frozenset({"ros_env", "ros_probe"})
"""The fixtures of tests that start ROS; a fixture that depends on one (a test's closure,
`item.fixturenames`, holds it too) makes its tests ROS tests as well."""
GRAPH_LOCK_WAIT_S = 1800.0

REFUSE_ROS = {"ROS_SECURITY_ENABLE": "true", "ROS_SECURITY_STRATEGY": "Enforce",
              "ROS_SECURITY_KEYSTORE": "/nonexistent/ROS-refused-in-a-test-not-marked-ros--see-tests-conftest.py"}
"""The environment of every test that is not marked `ros`: rcl refuses to create a context in it,
in this process and in any child that inherits it (`failed to initialize rcl: SECURITY ERROR:
directory '/nonexistent/ROS-refused-in-a-test-not-marked-ros…/enclaves' does not exist`), while
importing rclpy and (de)serializing messages still work. So a test that starts ROS without being
marked fails, in the fast tier and in the full run alike (tests/test_fast_tier.py shows it)."""


def starts_ros(item: pytest.Item) -> bool:
    """The one definition of a test that starts ROS (an rclpy context here, or processes that create
    one): it uses a ROS fixture, or it or its module is marked `ros` by hand (a test that starts ROS
    some other way: a Launcher or `run_experiment` of the real nodes, `rcl_params.rcl_reads`, a
    `ChildProcess` of a node), or it is a `system` test."""
    return bool(ROS_FIXTURES & set(item.fixturenames) or item.get_closest_marker("ros")
                or item.get_closest_marker("system"))


@pytest.hookimpl(tryfirst=True)   # before `-m` deselects by marker
def pytest_collection_modifyitems(config, items) -> None:
    """Mark every test that starts ROS `ros` (`-m "not ros"`: the fast tier), and note their modules:
    they take the graph lock (`_one_graph_at_a_time`)."""
    for item in items:
        if starts_ros(item) and item.get_closest_marker("ros") is None:
            item.add_marker(pytest.mark.ros)
    config.stash[_ROS_MODULES] = {item.path for item in items if item.get_closest_marker("ros")}


_ROS_MODULES = pytest.StashKey[set]()


@pytest.hookimpl(wrapper=True)
def pytest_runtest_protocol(item, nextitem):
    """A test not marked `ros` runs, fixtures and all, in the REFUSE_ROS environment."""
    if item.get_closest_marker("ros") is not None:
        return (yield)
    saved = {name: os.environ.get(name) for name in REFUSE_ROS}
    os.environ.update(REFUSE_ROS)
    try:
        return (yield)
    finally:
        for name, value in saved.items():
            if value is None:
                os.environ.pop(name, None)
            else:
                os.environ[name] = value


@pytest.fixture(scope="module", autouse=True)
def _one_graph_at_a_time(request, tmp_path_factory):
    """Under pytest-xdist, a module that starts ROS processes (one with a test marked `ros`) holds a
    lock shared by the workers for all its tests and module fixtures, so one graph runs at a time as
    in a serial run (with two at once, a clean-clone run failed the bridge node's 10 s subscription
    wait); the other worker meanwhile runs modules without ROS."""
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


@pytest.fixture(scope="session", autouse=True)
def _result_cache_dir(tmp_path_factory):
    """The session's result cache (`paper.result_cache`: model dynamics, sensitivity) is a temporary
    directory, in this process and in every child it starts: no test reads or writes ~/.cache. A
    test that needs an empty cache sets TBM_RIG_CACHE_DIR to a directory of its own."""
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("TBM_RIG_CACHE_DIR", str(tmp_path_factory.mktemp("result_cache")))
        yield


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

"""The tests' ROS domains: `unique_domain_id` hands each ROS test a domain no other test of the
session uses.

Its counter lives here, in a module imported once (`tests` is on `pythonpath`), not in conftest.py:
pytest loads conftest.py under its own module name, and `from conftest import ...` in a test or
in `waiting.py` loaded a second copy with a second counter, which gave a module fixture's graph
the same domain as the next test's `ros_env`.
"""

from __future__ import annotations

import itertools
import os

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

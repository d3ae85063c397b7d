"""ROS_DOMAIN_IDs of the benchmarks: 130–229, apart from the tests' 10–129 (tests/conftest.py), so
that a benchmark and the test suite running at the same time never discover each other."""

from __future__ import annotations

import itertools
import os

BENCHMARK_DOMAIN_IDS = range(130, 230)
_next = itertools.count(os.getpid())


def benchmark_domain_id() -> int:
    """A domain of the benchmark range, a new one at each call (cycling)."""
    ids = BENCHMARK_DOMAIN_IDS
    return ids.start + next(_next) % len(ids)

"""The tests' and the benchmarks' ROS domains never overlap, and both stay in DDS's valid range."""

import importlib.util
from pathlib import Path

from conftest import TEST_DOMAIN_IDS, unique_domain_id

BENCHMARKS = Path(__file__).parents[1] / "benchmarks" / "domains.py"


def benchmark_ids() -> range:
    spec = importlib.util.spec_from_file_location("bench_domains", BENCHMARKS)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module.BENCHMARK_DOMAIN_IDS


def test_test_and_benchmark_domains_are_disjoint_and_valid():
    bench = benchmark_ids()
    assert not set(TEST_DOMAIN_IDS) & set(bench)
    # Fast DDS computes ports as 7400 + 250 * domain + offset: domains above 232 overflow
    assert min(TEST_DOMAIN_IDS) >= 0 and max(bench) <= 232


def test_unique_domain_id_stays_in_the_test_range():
    assert all(unique_domain_id() in TEST_DOMAIN_IDS for _ in range(500))


def test_each_xdist_worker_has_domains_of_its_own(monkeypatch):
    monkeypatch.setenv("PYTEST_XDIST_WORKER_COUNT", "2")
    drawn = {}
    for worker in ("gw0", "gw1"):
        monkeypatch.setenv("PYTEST_XDIST_WORKER", worker)
        drawn[worker] = {unique_domain_id() for _ in range(300)}
    assert not drawn["gw0"] & drawn["gw1"]
    assert all(d in TEST_DOMAIN_IDS for ids in drawn.values() for d in ids)
    assert min(len(ids) for ids in drawn.values()) == len(TEST_DOMAIN_IDS) // 2


def test_every_way_of_importing_it_shares_one_counter():
    """`from conftest import unique_domain_id` (a second copy of conftest, beside pytest's own)
    and `domain_ids` hand out consecutive domains from one counter, never the same one twice."""
    import conftest
    import domain_ids
    assert conftest.unique_domain_id is domain_ids.unique_domain_id
    taken = [f() for _ in range(20) for f in (conftest.unique_domain_id, domain_ids.unique_domain_id)]
    assert len(set(taken)) == len(taken)

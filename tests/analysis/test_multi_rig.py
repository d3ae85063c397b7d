"""A bag of several rigs (`/cutter_01/rig/...`, `/cutter_02/rig/...`) is analysed per rig."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tbm_rig_ros import contract
from tbm_rig_ros.analysis import AnalysisError, analyse_bag, load_run
from tbm_rig_ros.analysis.recorded import bag_rig_namespaces, rig_namespaces
from tbm_rig_ros.bag import BagReader, BagWriter

SAMPLE_BAG = Path(__file__).parents[2] / "bags" / "sample" / "bag"
RIGS = ("/cutter_01", "/cutter_02")


def test_namespace_of_a_topic():
    assert contract.rig_namespace("/rig/plc/state") == ""
    assert contract.rig_namespace("/cutter_01/rig/sensors/dh5980_x/accel") == "/cutter_01"
    assert contract.rig_namespace("/tbm/cutter_07/rig/bearing/state") == "/tbm/cutter_07"
    assert contract.rig_namespace("/clock") is None and contract.rig_namespace("/diagnostics") is None
    assert rig_namespaces(["/clock", "/b/rig/plc/state", "/a/rig/x", "/b/rig/y"]) == ("/a", "/b")


@pytest.fixture(scope="module")
def two_rigs(tmp_path_factory) -> Path:
    """The sample bag's rig topics twice, once per namespace; /clock once, as a recorder of two
    rigs in one graph would have them."""
    out = tmp_path_factory.mktemp("rigs") / "bag"
    with BagReader(SAMPLE_BAG) as reader, BagWriter(out, custom_data=dict(reader.metadata.custom_data)) as writer:
        names = {}
        for topic, info in reader.topics.items():
            copies = [ns + topic for ns in RIGS] if contract.rig_namespace(topic) == "" else [topic]
            names[topic] = copies
            for name in copies:
                writer.add_topic(name, info.type, info.offered_qos_profiles, reader.schema(topic))
        for m in reader.messages():
            for name in names[m.topic]:
                writer.write(name, m.data, m.log_time_ns, m.publish_time_ns, m.sequence)
    return out


def test_the_rigs_of_a_bag(two_rigs):
    assert bag_rig_namespaces(two_rigs) == RIGS
    assert bag_rig_namespaces(SAMPLE_BAG) == ("",)


def test_a_bag_of_several_rigs_needs_a_choice(two_rigs):
    with pytest.raises(AnalysisError, match=r"holds 2 rigs \(/cutter_01, /cutter_02\): choose one"):
        load_run(two_rigs)
    with pytest.raises(AnalysisError, match=r"holds no rig '/cutter_03': allowed '/cutter_01', '/cutter_02'"):
        load_run(two_rigs, "/cutter_03")


def test_each_rig_reads_as_the_single_rig_bag(two_rigs):
    single = load_run(SAMPLE_BAG)
    for rig in RIGS:
        run = load_run(two_rigs, rig)
        assert np.array_equal(run.plc.stamps_ns, single.plc.stamps_ns)
        assert all(np.array_equal(run.plc.values[k], single.plc.values[k]) for k in single.plc.values)
        assert sorted(run.accel) == sorted(rig + t for t in single.accel)
        for topic, acc in single.accel.items():
            assert np.array_equal(run.accel[rig + topic].samples_mps2, acc.samples_mps2)
        assert {t: s.count for t, s in run.stats.items()} == \
            {(rig + t if contract.rig_namespace(t) == "" else t): s.count for t, s in single.stats.items()}


def test_each_rig_gives_the_single_rig_table(two_rigs):
    single = analyse_bag(SAMPLE_BAG)
    rows = [(r.quantity.replace(f"{RIGS[1]}/", "/"), r.measured, r.model) for r in analyse_bag(two_rigs, rig=RIGS[1]).rows]
    assert rows == [(r.quantity, r.measured, r.model) for r in single.rows]


def test_the_cli_analyses_each_rig_in_turn(two_rigs, tmp_path):
    result = subprocess.run([sys.executable, "-m", "tbm_rig_ros.cli", "analyse", str(two_rigs), "--out",
                             str(tmp_path)], capture_output=True, text=True, timeout=180)
    assert result.returncode == 0, result.stderr
    assert "[analyse] rig /cutter_01 (1 of 2)" in result.stdout and "[analyse] rig /cutter_02 (2 of 2)" in result.stdout
    assert (tmp_path / "cutter_01" / "analysis.csv").exists() and (tmp_path / "cutter_02" / "analysis.csv").exists()
    assert (tmp_path / "cutter_01" / "analysis.csv").read_text() != ""

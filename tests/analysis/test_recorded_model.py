"""`tbm-rig analyse` says when the replay's model is not the one the bag records (or the bag records none)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from analysis.paper_bag_factory import BagSpec, Step, plc_states, write_bag
from tbm_rig_ros.analysis import analyse_run, analysis_text, load_run
from tbm_rig_ros.analysis.recorded_model import ModelCheck, model_check
from tbm_rig_ros.model import profile_parameters
from tbm_rig_ros.model.fingerprint import MODEL_HASH_KEY, VERSION_KEY, model_hash, package_version
from tbm_rig_ros.paper.report import build_paper_report

FS = 5000.0
X_TOPIC = "/rig/sensors/dh5980_x/accel"
STEPS = [Step(1, 0, 20, 30), Step(6, 5000, 20, 30)]
OTHER_HASH = "ab" * 32
TODAY = model_hash(profile_parameters("physical"), "dynamics")


def _custom(**extra: str) -> dict[str, str]:
    return {"model_profile": "physical", "vibration_model": "dynamics", **extra}


@pytest.fixture(scope="module")
def bag_factory(tmp_path_factory):
    t = np.arange(int(sum(s.duration_s for s in STEPS) * FS)) / FS
    samples = 0.5 * np.sin(2 * np.pi * 80.0 * t)

    def make(name: str, custom: dict[str, str]):
        spec = BagSpec(plc=plc_states(STEPS), accel={X_TOPIC: ("seat_x", FS, samples)}, custom_data=custom)
        return write_bag(tmp_path_factory.mktemp(name) / "bag", spec)
    return make


def test_the_same_model_says_nothing():
    check = ModelCheck(TODAY, "0.1.0", TODAY, "0.1.0")
    assert check.same and check.finding() is None


def test_a_different_model_names_both_hashes_and_versions():
    line = ModelCheck(TODAY, "0.2.0", OTHER_HASH, "0.1.0").finding()
    assert line.startswith("model differs from the recording's")
    assert f"recorded {OTHER_HASH[:16]} (tbm_rig_ros 0.1.0)" in line
    assert f"replay {TODAY[:16]} (tbm_rig_ros 0.2.0)" in line


def test_an_old_bag_without_a_hash_is_named_so():
    line = ModelCheck(TODAY, "0.1.0", None, None).finding()
    assert line.startswith("model of the recording unknown") and MODEL_HASH_KEY in line and "an old bag" in line
    assert f"replay {TODAY[:16]} (tbm_rig_ros 0.1.0)" in line and "version not recorded" in line


@pytest.mark.parametrize(("profile", "vibration_model", "same"), [
    ("physical", "dynamics", True), ("paper", "dynamics", False), ("physical", "excitation", False)])
def test_the_check_hashes_the_replays_model_with_the_runs_vibration_model(bag_factory, profile, vibration_model, same):
    run = load_run(bag_factory(f"{profile}-{vibration_model}", _custom(vibration_model=vibration_model,
                                                                       **{MODEL_HASH_KEY: TODAY})))
    check = model_check(run, profile_parameters(profile))
    assert check.same is same and check.recorded_hash == TODAY and check.replay_version == package_version()


@pytest.mark.parametrize(("custom", "expected"), [
    (_custom(**{MODEL_HASH_KEY: TODAY, VERSION_KEY: "0.1.0"}), None),
    (_custom(**{MODEL_HASH_KEY: OTHER_HASH, VERSION_KEY: "0.0.9"}), "model differs from the recording's"),
    (_custom(), "model of the recording unknown"),
], ids=["recorded-today", "recorded-another", "old-bag"])
def test_the_table_and_its_findings_say_it_in_one_line(bag_factory, custom, expected):
    analysis = analyse_run(load_run(bag_factory("table", custom)))
    lines = [line for line in analysis_text(analysis).splitlines() if MODEL_HASH_KEY in line]
    if expected is None:
        assert analysis.findings == () and lines == []
    else:
        assert len(analysis.findings) == 1 and analysis.findings[0].startswith(expected)
        assert lines == list(analysis.findings)


def test_the_paper_report_has_it_among_its_findings(bag_factory, tmp_path):
    other = bag_factory("paper-other", _custom(**{MODEL_HASH_KEY: OTHER_HASH}))
    today = bag_factory("paper-today", _custom(**{MODEL_HASH_KEY: TODAY}))
    report = build_paper_report([other, today], tmp_path / "out")
    about_model = [f for f in report.findings if MODEL_HASH_KEY in f]
    assert len(about_model) == 1 and about_model[0].startswith(f"{other.parent.name}: model differs from the recording's")
    assert f"recorded {OTHER_HASH[:16]}" in about_model[0] and f"replay {TODAY[:16]}" in about_model[0]


def test_a_replay_seed_and_rate_are_not_a_different_model(bag_factory):
    run = load_run(bag_factory("seed", _custom(**{MODEL_HASH_KEY: TODAY})))
    replayed = dataclasses.replace(profile_parameters("physical"), seed=1, sample_rate_hz=FS)
    assert model_check(run, replayed).same

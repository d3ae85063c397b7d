"""The model hash a bag records: stable, blind to run settings and descriptive text, changed by any number."""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

from tbm_rig_ros.model import ModelInputError, RigParameters, profile_parameters
from tbm_rig_ros.model.fingerprint import (MODEL_HASH_KEY, VERSION_KEY, canonical_json, model_hash,
                                           package_version, recorded_model, simulator_parameters)
from tbm_rig_ros.model.structure import default_structure, write_structure_file

ROOT = Path(__file__).parents[2]
PHYSICAL = profile_parameters("physical")


def test_the_hash_is_the_sha256_of_the_canonical_text():
    text = canonical_json(PHYSICAL, "dynamics")
    assert model_hash(PHYSICAL, "dynamics") == hashlib.sha256(text.encode()).hexdigest()
    assert re.fullmatch(r"[0-9a-f]{64}", model_hash(PHYSICAL, "dynamics"))


def test_the_canonical_text_holds_the_parameters_values():
    data = json.loads(canonical_json(PHYSICAL, "excitation"))
    assert data["vibration_model"] == "excitation"
    assert data["parameters"]["heat"]["heat_scale"] == PHYSICAL.heat.heat_scale
    assert data["parameters"]["structure"]["modes"][0]["natural_frequency_hz"] == \
        PHYSICAL.structure.modes[0].natural_frequency_hz
    assert data["parameters"]["fit"]["shaft_finish"] == PHYSICAL.fit.shaft_finish.value


def test_the_hash_is_the_same_in_another_process():
    """No dependence on dict order, id() or the string hash seed."""
    code = ("from tbm_rig_ros.model import profile_parameters\n"
            "from tbm_rig_ros.model.fingerprint import model_hash\n"
            "print(model_hash(profile_parameters('paper'), 'dynamics'))")
    env = {**os.environ, "PYTHONHASHSEED": "12345"}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120,
                         check=True).stdout.strip()
    assert out == model_hash(profile_parameters("paper"), "dynamics")


@pytest.mark.parametrize("change", [{"seed": 7}, {"sample_rate_hz": 2000.0}], ids=["seed", "sample_rate_hz"])
def test_run_settings_the_replay_chooses_itself_leave_the_hash(change):
    assert model_hash(dataclasses.replace(PHYSICAL, **change), "dynamics") == model_hash(PHYSICAL, "dynamics")


def test_descriptive_text_leaves_the_hash():
    structure = dataclasses.replace(PHYSICAL.structure, provenance="identified from another bag")
    geometry = dataclasses.replace(PHYSICAL.geometry, source="another citation")
    relabelled = dataclasses.replace(PHYSICAL, structure=structure, geometry=geometry)
    assert model_hash(relabelled, "dynamics") == model_hash(PHYSICAL, "dynamics")


@pytest.mark.parametrize("variant", [
    lambda p: dataclasses.replace(p, heat=dataclasses.replace(p.heat, heat_scale=p.heat.heat_scale * (1 + 1e-12))),
    lambda p: dataclasses.replace(p, structure=dataclasses.replace(
        p.structure, modes=(dataclasses.replace(p.structure.modes[0], natural_frequency_hz=19.0),
                            *p.structure.modes[1:]))),
    lambda p: dataclasses.replace(p, cutter_radius_m=0.12),
    lambda p: profile_parameters("paper"),
], ids=["heat_scale-by-1e-12", "first-mode-frequency", "cutter_radius_m", "paper-profile"])
def test_every_number_moves_the_hash(variant):
    assert model_hash(variant(PHYSICAL), "dynamics") != model_hash(PHYSICAL, "dynamics")


def test_the_vibration_model_moves_the_hash_and_is_checked():
    assert model_hash(PHYSICAL, "excitation") != model_hash(PHYSICAL, "dynamics")
    with pytest.raises(ModelInputError, match=r"vibration_model must be one of \['dynamics', 'excitation'\], got 'fast'"):
        model_hash(PHYSICAL, "fast")


def test_the_simulators_structure_file_replaces_the_profiles_modes(tmp_path):
    modes = default_structure().modes
    changed = dataclasses.replace(default_structure(), modes=(dataclasses.replace(modes[0], damping_ratio=0.08),
                                                              *modes[1:]))
    path = write_structure_file(changed, tmp_path / "structure.yaml")
    params = simulator_parameters("physical", structure_file=str(path))
    assert params.structure.modes[0].damping_ratio == 0.08
    assert model_hash(params, "dynamics") != model_hash(simulator_parameters("physical"), "dynamics")
    assert simulator_parameters("physical") == RigParameters()


def test_the_version_is_pyprojects():
    declared = re.search(r'^version = "([^"]+)"', (ROOT / "pyproject.toml").read_text(), re.M)
    assert declared and package_version() == declared.group(1)
    assert recorded_model(PHYSICAL, "dynamics") == {VERSION_KEY: declared.group(1),
                                                    MODEL_HASH_KEY: model_hash(PHYSICAL, "dynamics")}

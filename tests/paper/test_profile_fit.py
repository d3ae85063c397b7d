"""`paper.profile_fit.refit_paper_profile` and `scripts/fit_paper_profile.py`, with the fits replaced by
stand-ins (the real refits are checked against the stored constants in tests/model/test_stiffness_paper.py,
tests/model/test_thermal_paper.py and tests/paper/test_dynamics_stats.py)."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

import tbm_rig_ros.paper.profile_fit as profile_fit
from tbm_rig_ros.model.paper_profile import PAPER_PROFILE_SOURCES, ThermalFactors
from tbm_rig_ros.model.profile_file import leaf_value
from tbm_rig_ros.model.profiles import profile_parameters

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "fit_paper_profile.py"


def _script():
    spec = importlib.util.spec_from_file_location("fit_paper_profile", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_each_refit_lands_on_the_field_its_constant_sets(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(profile_fit, "fit_stiffness_factor", lambda: 1.0)
    monkeypatch.setattr(profile_fit, "fit_thermal_factors", lambda: ThermalFactors(2.0, 3.0, 4.0, 5.0))
    monkeypatch.setattr(profile_fit, "fit_bearing_path_factor", lambda workers: 6.0)
    assert profile_fit.refit_paper_profile() == {
        "contact.stiffness_factor": 1.0, "heat.heat_scale": 2.0, "heat.load_independent_torque_n_m": 3.0,
        "thermal_displacement.shaft_lever_m": 4.0, "thermal_displacement.cone_lever_m": 5.0,
        "structure.bearing_path_factor": 6.0}
    assert set(profile_fit.refit_paper_profile()) == set(PAPER_PROFILE_SOURCES) - {"fit.reference_temperature_c"}


def _stored() -> dict[str, float]:
    paper = profile_parameters("paper")
    return {path: leaf_value(paper, path) for path in PAPER_PROFILE_SOURCES if path != "fit.reference_temperature_c"}


def test_the_script_passes_when_every_stored_constant_is_its_fit(monkeypatch, capsys) -> None:
    script = _script()
    monkeypatch.setattr(script, "refit_paper_profile", lambda workers: _stored())
    assert script.main() == 0
    out = capsys.readouterr().out
    assert "STALE" not in out and "REFERENCE_TEMPERATURE_PAPER_C = 22.0 °C" in out
    assert all(f"{PAPER_PROFILE_SOURCES[p].source.partition(', ')[0]} " in out for p in _stored())


def test_the_script_names_a_stale_constant(monkeypatch, capsys) -> None:
    script = _script()
    refits = _stored() | {"heat.heat_scale": 2.0}
    monkeypatch.setattr(script, "refit_paper_profile", lambda workers: refits)
    assert script.main() == 1
    stale = [line for line in capsys.readouterr().out.splitlines() if "STALE" in line]
    assert len(stale) == 1 and stale[0].startswith("HEAT_SCALE_PAPER ") and "fitted on Fig. 10" in stale[0]

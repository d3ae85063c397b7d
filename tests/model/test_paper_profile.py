"""`model.paper_profile`: each constant of the paper profile and what it was fitted on, written once."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

import tbm_rig_ros.model.paper_profile as paper_profile
from tbm_rig_ros.model.paper_profile import PAPER_PROFILE_SOURCES, paper_parameters
from tbm_rig_ros.model import RigParameters, profile_parameters
from tbm_rig_ros.model.profile_file import leaf_value

ROOT = Path(__file__).resolve().parents[2]
SOURCES = sorted(p for p in (ROOT / "tbm_rig_ros").rglob("*.py")) + sorted((ROOT / "scripts").glob("*.py"))
FITTED = [path for path in PAPER_PROFILE_SOURCES if path != "fit.reference_temperature_c"]


def _constant_name(path: str) -> str:
    return PAPER_PROFILE_SOURCES[path].source.partition(", ")[0]


def _files_with(text: str) -> list[str]:
    return [str(p.relative_to(ROOT)) for p in SOURCES if text in p.read_text(encoding="utf-8")]


@pytest.mark.parametrize("path", list(PAPER_PROFILE_SOURCES))
def test_each_source_names_the_constant_its_field_holds(path: str) -> None:
    assert leaf_value(profile_parameters("paper"), path) == getattr(paper_profile, _constant_name(path))


def test_the_profile_applies_every_constant_to_the_given_base() -> None:
    base = RigParameters(sample_rate_hz=10000.0, seed=7)
    assert profile_parameters("paper", base) == paper_parameters(base)
    assert all(leaf_value(paper_parameters(base), p) == getattr(paper_profile, _constant_name(p))
               for p in PAPER_PROFILE_SOURCES)


@pytest.mark.parametrize("path", FITTED)
def test_each_fitted_value_is_written_once_in_the_code(path: str) -> None:
    # the full repr of a fitted float (e.g. 3.7856219669095013) is distinctive: a copy is a second place
    assert _files_with(repr(getattr(paper_profile, _constant_name(path)))) == ["tbm_rig_ros/model/paper_profile.py"]


@pytest.mark.parametrize("path", list(PAPER_PROFILE_SOURCES))
def test_what_each_was_fitted_on_is_written_once_in_the_code(path: str) -> None:
    # the first clause of the bracketed detail, e.g. "inner contact at 2000 N", once in the module's source
    detail = re.search(r"\(([^,;()]+)", PAPER_PROFILE_SOURCES[path].source).group(1)
    module = (ROOT / "tbm_rig_ros/model/paper_profile.py").read_text(encoding="utf-8")
    assert _files_with(detail) == ["tbm_rig_ros/model/paper_profile.py"] and module.count(detail) == 1

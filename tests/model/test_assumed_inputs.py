"""The assumed inputs' ranges (model.inputs): every assumed number has one, and a parameter set with
inputs changed has exactly those changed."""

from __future__ import annotations

import dataclasses
import numbers

import pytest

from tbm_rig_ros.model import RigParameters
from tbm_rig_ros.model.dynamics import DynamicsConfig
from tbm_rig_ros.model.errors import ModelInputError
from tbm_rig_ros.model.inputs import DERIVED_PATHS, INERT_PATHS, assumed_inputs, with_values
from tbm_rig_ros.model.profiles import profile_parameter_sources
from tbm_rig_ros.model.provenance import Kind, provenance_of


@pytest.mark.parametrize("profile", ["physical", "paper"])
def test_every_numeric_assumed_parameter_has_a_range_around_its_value(profile: str) -> None:
    missing, outside = [], []
    for s in profile_parameter_sources(profile):
        if s.kind is not Kind.ASSUMED or isinstance(s.value, bool) or s.path in DERIVED_PATHS:
            continue
        numeric = isinstance(s.value, numbers.Real) or (isinstance(s.value, tuple) and s.value
                                                        and all(isinstance(v, numbers.Real) for v in s.value))
        if not numeric:
            continue
        if s.plausible is None:
            missing.append(s.path)
            continue
        value = 1.0 if s.scale else float(s.value)
        if not s.plausible[0] <= value <= s.plausible[1]:
            outside.append((s.path, s.value, s.plausible))
        assert s.why.strip(), f"{s.path}: a range without its reason"
    assert missing == []
    assert outside == []


def test_the_damping_ratio_is_an_assumed_input_with_a_range() -> None:
    prov = provenance_of(DynamicsConfig, "bearing_damping_ratio")
    assert prov.kind is Kind.ASSUMED and prov.plausible == (0.01, 0.05)


def test_derived_and_inert_fields_are_not_inputs() -> None:
    paths = {i.path for i in assumed_inputs(RigParameters())}
    assert not paths & set(DERIVED_PATHS) and not paths & set(INERT_PATHS)
    assert "fit.adjusted_clearance_m" in paths and "periodic.ring_runout_um" in paths


def test_with_values_changes_exactly_the_named_inputs() -> None:
    base = RigParameters()
    new = with_values(base, {"fit.adjusted_clearance_m": 15e-6, "periodic.ring_runout_um": 2.0,
                             "geometry.roller_count": 18.6})
    assert new.fit.adjusted_clearance_m == 15e-6
    assert new.periodic.ring_runout_um == (20.0, 6.0, 2.0)       # (10, 3, 1) scaled by 2
    assert new.geometry.roller_count == 19 and isinstance(new.geometry.roller_count, int)
    assert dataclasses.replace(new, fit=base.fit, periodic=base.periodic, geometry=base.geometry) == base


def test_with_values_sets_a_rig_mode_by_name() -> None:
    base = RigParameters()
    mode = base.structure.modes[0]
    path = f"structure.modes.{mode.name}.damping_ratio"
    if path not in {i.path for i in assumed_inputs(base)}:
        pytest.fail(f"{path} has no plausible range (the structure file gives each mode's ranges)")
    new = with_values(base, {path: 0.07})
    assert new.structure.modes[0].damping_ratio == 0.07
    assert new.structure.modes[1:] == base.structure.modes[1:]


def test_an_unknown_input_is_refused_by_name() -> None:
    with pytest.raises(ModelInputError, match="'fit.no_such' is not an assumed input"):
        with_values(RigParameters(), {"fit.no_such": 1.0})

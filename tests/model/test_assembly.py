"""The order of assembly as a named option, and the endplay <-> clearance relation (issue 26, part 4)."""

from __future__ import annotations

import dataclasses
import math

import pytest

from tbm_rig_ros.model import FitParameters, ModelInputError, RigParameters
from tbm_rig_ros.model.assembly import Assembly, clearance_from_endplay_m, endplay_from_clearance_m, max_endplay_m
from tbm_rig_ros.model.catalogue import BEARING_32006X
from tbm_rig_ros.model.pair import PairParameters, solve_pair
from tbm_rig_ros.model.profile_file import ProfileFileError, apply_overrides, parse_profile_file
from tbm_rig_ros.model.provenance import Kind, provenance_of

TAN_13_5_DEG = 0.24007875908011   # tan(13.5 deg), from a table of tangents (Table 1: alpha_m = 13.5 deg)


def test_the_default_is_the_model_before_the_option() -> None:
    assert FitParameters().assembly is Assembly.SET_BEFORE_PRESSING
    prov = provenance_of(FitParameters, "assembly")
    assert prov is not None and prov.kind is Kind.ASSUMED
    for name in ("set_before_pressing", "adjusted_after_mounting", "constant_force"):
        assert name in prov.source


def test_the_new_numeric_fit_parameters_are_assumed_with_a_range() -> None:
    for name in ("cup_interference_um", "hub_outer_diameter_m", "preload_force_n"):
        prov = provenance_of(FitParameters, name)
        assert prov is not None and prov.kind is Kind.ASSUMED and prov.plausible is not None and prov.why
        low, high = prov.plausible
        assert low <= getattr(FitParameters(), name) <= high


def test_a_worked_endplay() -> None:
    """c0 = 9.5 um (the default) is an endplay of 9.5 / tan(13.5 deg) = 39.57 um; -20 um endplay is -4.80 um."""
    assert endplay_from_clearance_m(9.5e-6, BEARING_32006X) == pytest.approx(9.5e-6 / TAN_13_5_DEG, rel=1e-9)
    assert endplay_from_clearance_m(9.5e-6, BEARING_32006X) == pytest.approx(39.571e-6, abs=1e-9)
    assert clearance_from_endplay_m(-20e-6, BEARING_32006X) == pytest.approx(-4.8016e-6, abs=1e-10)
    assert clearance_from_endplay_m(endplay_from_clearance_m(7e-6, BEARING_32006X), BEARING_32006X) == \
        pytest.approx(7e-6, rel=1e-12)


def test_an_endplay_out_of_range_names_the_value_and_the_range() -> None:
    limit = max_endplay_m(BEARING_32006X)
    assert limit == pytest.approx(200e-6 / TAN_13_5_DEG, rel=1e-9)
    with pytest.raises(ModelInputError, match=r"endplay_m must be in \[-0.000833\d*, 0.000833\d*\], got 0.001"):
        clearance_from_endplay_m(1e-3, BEARING_32006X)


def _axial_position_at_lift_off_m(clearance_m: float, sign: float) -> float:
    """Hub axial shift z at which the bearing opposite to an axial force of sign ``sign`` just unloads
    (bisection on the force; solve_pair at each)."""
    pair = PairParameters()

    def other_loaded(force: float) -> bool:
        state = solve_pair(BEARING_32006X, pair, clearance_m, (0.0, 0.0, sign * force, 0.0, 0.0))
        return float(state.normal_loads_n[1 if sign > 0 else 0].max()) > 0.0

    low, high = 0.0, 1e5
    for _ in range(60):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if other_loaded(mid) else (low, mid)
    return float(solve_pair(BEARING_32006X, pair, clearance_m, (0.0, 0.0, sign * high, 0.0, 0.0)).displacement[2])


@pytest.mark.parametrize("clearance_um", [-5.0, -13.4])
def test_the_pairs_axial_travel_between_the_two_lift_offs_is_c_over_tan_alpha(clearance_um: float) -> None:
    """The 5-DOF pair, pushed axially both ways: the hub's travel between the force at which bearing B
    lifts off and the one at which A does is |c| / tan(alpha_m), the (negative) endplay's magnitude.
    (With clearance the pair's solver has no axial stop to find: the gap g = (c / 2) cos(alpha) is the
    same linear function of c on both sides of 0, so the preload side checks the relation.)"""
    c = clearance_um * 1e-6
    travel = _axial_position_at_lift_off_m(c, 1.0) - _axial_position_at_lift_off_m(c, -1.0)
    assert travel == pytest.approx(abs(c) / math.tan(BEARING_32006X.mean_contact_angle_rad), rel=1e-6)
    assert travel == pytest.approx(-endplay_from_clearance_m(c, BEARING_32006X), rel=1e-6)


@pytest.mark.parametrize("text", ["adjusted_after_mounting", "ADJUSTED_AFTER_MOUNTING", "adjusted-after-mounting",
                                  "Adjusted after mounting"])
def test_a_profile_file_names_the_assembly_as_users_type_it(text: str) -> None:
    params = apply_overrides(RigParameters(), {"fit.assembly": text})
    assert params.fit.assembly is Assembly.ADJUSTED_AFTER_MOUNTING
    profile = parse_profile_file(f"base: physical\nprovenance: test\nparameters:\n  fit.assembly: {text}\n")
    assert profile.values() == {"fit.assembly": text}


def test_a_profile_file_refuses_an_unknown_assembly() -> None:
    with pytest.raises(ProfileFileError, match=r"fit.assembly must be one of \['SET_BEFORE_PRESSING', "
                                               r"'ADJUSTED_AFTER_MOUNTING', 'CONSTANT_FORCE'\].*got 'glued'"):
        apply_overrides(RigParameters(), {"fit.assembly": "glued"})


def test_fit_parameters_refuse_an_assembly_that_is_not_one() -> None:
    with pytest.raises(ModelInputError, match="assembly must be one of"):
        FitParameters(assembly="constant_force")  # type: ignore[arg-type]
    with pytest.raises(ModelInputError, match=r"preload_force_n must be in \[1, 100000\], got 0"):
        dataclasses.replace(FitParameters(), preload_force_n=0.0)
    with pytest.raises(ModelInputError, match=r"hub_outer_diameter_m must be in \[0.056, 1\], got 0.05"):
        dataclasses.replace(FitParameters(), hub_outer_diameter_m=0.05)

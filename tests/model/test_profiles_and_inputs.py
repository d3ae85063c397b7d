"""Profiles, and the one error type for bad model inputs (issue: negative load, unknown tolerance
class, size beyond 500 mm, an interference that would burst the ring)."""

from __future__ import annotations

import pytest

from tbm_rig_ros.model import (BEARING_32006X, BEARING_STEEL, ModelInputError, OperatingPoint, Profile,
                               RigParameters, lame_fit, predict_steady, profile_parameters)
from tbm_rig_ros.model.fits.iso286 import fit, tolerance


@pytest.mark.parametrize("call, field, allowed", [
    (lambda: OperatingPoint(radial_load_n=-1.0, speed_rpm=20.0, interference_um=30.0), "radial_load_n", "[0, 8000]"),
    (lambda: tolerance(30, "Q7"), "letter", "shafts a, b, c"),
    (lambda: fit(30, "H7", "q6"), "letter", "holes A, B"),
    (lambda: tolerance(501, "p6"), "nominal_mm", "(0, 500] mm"),
    (lambda: lame_fit(300e-6, BEARING_32006X, BEARING_STEEL, BEARING_STEEL), "interference", "hoop stress below yield"),
    (lambda: OperatingPoint(radial_load_n=5000.0, speed_rpm=20.0, interference_um=300.0), "interference_um", "[-50, 60]"),
    (lambda: Profile.parse("fudge"), "profile", "['physical', 'paper']"),
])
def test_bad_input_raises_model_input_error_naming_field_and_range(call, field, allowed):
    with pytest.raises(ModelInputError) as info:
        call()
    assert isinstance(info.value, ValueError)
    assert str(info.value).startswith(field) and allowed in str(info.value)


def test_physical_profile_is_the_default_rig():
    assert profile_parameters("physical") == RigParameters()


def test_paper_profile_keeps_run_settings_and_changes_physics():
    base = RigParameters(sample_rate_hz=10000.0, seed=7)
    paper = profile_parameters(Profile.PAPER, base)
    assert (paper.sample_rate_hz, paper.seed) == (10000.0, 7)
    assert paper.contact != base.contact and paper.heat != base.heat


def test_paper_profile_runs_hotter_and_stiffer_at_the_same_point():
    op = OperatingPoint(radial_load_n=8000.0, speed_rpm=20.0, interference_um=30.0)
    phys = predict_steady(op, profile_parameters("physical"), vibration_duration_s=0.0).snapshot
    paper = predict_steady(op, profile_parameters("paper"), vibration_duration_s=0.0).snapshot
    assert paper.roller_temperature_c > phys.roller_temperature_c + 10.0
    assert paper.inner_contact_stiffness_n_per_m > 3.0 * phys.inner_contact_stiffness_n_per_m


def test_table_1_half_angle_disagrees_with_its_roller_dimensions():
    import math
    # atan((6.24 - 5.44) / (2 * 12.09)) = atan(0.033085) = 1.895°, against the table's β = 2.5°
    assert math.degrees(BEARING_32006X.roller_half_angle_rad) == pytest.approx(1.895, abs=0.001)
    assert math.degrees(BEARING_32006X.half_cone_angle_rad) == pytest.approx(2.5)

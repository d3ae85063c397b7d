"""Bad inputs raise ModelInputError naming the field, the range and the value."""

from __future__ import annotations

import math

import pytest

from tbm_rig_ros.model import (BEARING_32006X, ExcitationParameters, HeatParameters, ModelInputError,
                               OperatingPoint, RigModel, RigParameters, StructuralMode, ThermalParameters)

GOOD = {"radial_load_n": 5000.0, "speed_rpm": 20.0, "interference_um": 30.0, "ambient_temperature_c": 20.0}


@pytest.mark.parametrize(("field", "value", "allowed"), [
    ("radial_load_n", -1.0, "[0, 8000]"),
    ("radial_load_n", 8000.5, "[0, 8000]"),
    ("radial_load_n", math.nan, "[0, 8000]"),
    ("speed_rpm", -0.1, "[0, 40]"),
    ("speed_rpm", 41.0, "[0, 40]"),
    ("interference_um", -50.1, "[-50, 60]"),
    ("interference_um", 61.0, "[-50, 60]"),
    ("interference_um", math.inf, "[-50, 60]"),
    ("ambient_temperature_c", -21.0, "[-20, 60]"),
    ("ambient_temperature_c", 61.0, "[-20, 60]"),
    ("speed_rpm", "fast", "[0, 40]"),
])
def test_operating_point_rejects(field, value, allowed):
    with pytest.raises(ModelInputError) as err:
        OperatingPoint(**{**GOOD, field: value})
    message = str(err.value)
    assert field in message and allowed in message and repr(value) in message


def test_model_input_error_is_a_value_error():
    assert issubclass(ModelInputError, ValueError)


@pytest.mark.parametrize("duration", [-0.01, math.nan, 1e9])
def test_step_rejects_bad_duration(duration):
    with pytest.raises(ModelInputError, match="duration_s"):
        RigModel().step(OperatingPoint(**GOOD), duration)


@pytest.mark.parametrize(("factory", "field"), [
    (lambda: RigParameters(sample_rate_hz=10.0), "sample_rate_hz"),
    (lambda: RigParameters(mounting_radius_m=2.0), "mounting_radius_m"),
    (lambda: RigParameters(seed=-1), "seed"),
    (lambda: HeatParameters(rock_heat_fraction=1.5), "rock_heat_fraction"),
    (lambda: ThermalParameters(hub_bare_mass_kg=0.0), "hub_bare_mass_kg"),
    (lambda: ThermalParameters(hub_ambient_w_per_k=0.0, body_ambient_w_per_k=0.0), "body_ambient_w_per_k"),
    (lambda: ExcitationParameters(chip_drop_spread=2.0), "chip_drop_spread"),
    (lambda: StructuralMode(180.0, 1.2, 50.0), "damping_ratio"),
    (lambda: StructuralMode(180.0, 0.05, -1.0), "modal_mass_kg"),
    (lambda: RigModel(initial_temperature_c=500.0), "initial_temperature_c"),
])
def test_parameters_reject(factory, field):
    with pytest.raises(ModelInputError, match=field):
        factory()


def test_geometry_rejects_roller_count():
    import dataclasses
    with pytest.raises(ModelInputError, match="roller_count"):
        dataclasses.replace(BEARING_32006X, roller_count=2)

"""Regression: the thermal curves this model gives today (20 rpm, 30 um, ambient = reference temperature).

Not a check of correctness (see test_thermal_oracles and test_thermal_paper): a change must be
deliberate. The physical profile differs from the paper where noted in test_thermal_paper
(roller 22.5 / 30.8 C instead of 39.16 / 55.03 C; the fit LOOSENS by 0.03-0.11 um instead of
tightening by 4.45-8.61 um).
"""

from __future__ import annotations

import pytest

from tbm_rig_ros.model import RigParameters, profile_parameters
from tbm_rig_ros.model.thermal_curves import (temperature_rise_vs_time, temperatures_vs_load,
                                              thermal_displacement_vs_load)

REL = 1e-6
LOADS_N = (2000.0, 5000.0, 8000.0)
TEMPERATURE_FIELDS = ("roller_c", "cage_c", "cone_c", "cup_c", "shaft_c", "hub_c", "body_c", "heat_w")
DISPLACEMENT_FIELDS = ("shaft_um", "cone_um", "fit_change_um")
TIME_FIELDS = ("time_to_steady_s", "body_time_to_steady_s", "roller_at_20_min_c")

# Re-pinned for issue 12 (the physics moved deliberately): the friction is SKF's four-term model on
# the roller loads (it follows the fit's preload), the rock heat comes from the CSM (~F^2.5) and
# enters at the hub, the paper profile was refitted (heat scale 2.03, torque 11.0 N m, levers 0.095 /
# 0.062 m) on the paper profile's stiffness, and "body_time_to_steady_s" is now the probe's node (the
# hub). Before (physical, 2/5/8 kN): roller 25.89/33.83/41.77 C, hub 23.26/27.41/31.56 C, heat
# 13.7/31.2/48.6 W; after: roller 22.51/24.73/30.12 C, hub 21.69/24.47/31.31 C, heat 7.3/16.6/39.3 W.
# The paper-profile pins also move when the paper profile's stiffness calibration changes.
# Re-pinned for issue 26 part 7 (deliberate): the 6.5-inch disc's CSM heat (physical heat 7.41/17.47/42.30 W,
# was 7.32/16.59/39.34) and its disc ring on the hub node; the paper profile refitted (heat scale 1.86,
# torque 11.55 N m, levers 0.0952 / 0.0619 m).
PINNED = {
    "physical": {
        "roller_c": (22.52893924, 24.93626649, 30.8116276),
        "cage_c": (22.45050542, 24.85586877, 30.73405552),
        "cone_c": (22.56502939, 24.42077421, 28.90626969),
        "cup_c": (21.81308932, 24.75497848, 32.04469418),
        "shaft_c": (22.49064172, 24.27132953, 28.57624669),
        "hub_c": (21.71953833, 24.73201323, 32.20838984),
        "body_c": (21.03719716, 21.87967227, 23.92736044),
        "heat_w": (7.410437311, 17.46904989, 42.30305591),
        "shaft_um": (0.8592713943, 1.473608688, 2.958805109),
        "cone_um": (0.8849351381, 1.525167102, 3.072663044),
        "fit_change_um": (-0.02566374374, -0.05155841419, -0.1138579344),
        "time_to_steady_s": (1362.697636, 1478.098535, 1537.770241),
        "body_time_to_steady_s": (1581.203265, 1522.250095, 1498.779194),
        "roller_at_20_min_c": (22.35471683, 24.50952472, 29.76055352),
    },
    "paper": {
        "roller_c": (39.15904124, 43.77988197, 55.02904269),
        "cage_c": (38.08341361, 42.69445926, 53.93519138),
        "cone_c": (36.42715815, 40.02301908, 48.68842634),
        "cup_c": (32.56881814, 38.12974808, 51.88961432),
        "shaft_c": (35.85886838, 39.30863586, 47.6236703),
        "hub_c": (31.71181623, 37.39695548, 51.48833599),
        "body_c": (27.7794871, 29.40308648, 33.33846064),
        "heat_w": (41.61800187, 60.70164814, 107.7362219),
        "shaft_um": (15.17263758, 18.9494302, 28.05269899),
        "cone_um": (10.27215958, 12.83241828, 19.00220206),
        "fit_change_um": (4.900478007, 6.117011912, 9.050496936),
        "time_to_steady_s": (1272.550953, 1351.710125, 1440.021809),
        "body_time_to_steady_s": (1584.186251, 1550.49664, 1520.306904),
        "roller_at_20_min_c": (38.16925777, 42.31169274, 52.37994611),
    },
}
PROFILES = sorted(PINNED)


def _params(profile: str) -> RigParameters:
    return profile_parameters(profile)


@pytest.fixture(scope="module")
def curves():
    return {profile: (temperatures_vs_load(_params(profile), LOADS_N),
                      thermal_displacement_vs_load(_params(profile), LOADS_N),
                      [temperature_rise_vs_time(_params(profile), load) for load in LOADS_N])
            for profile in PROFILES}


@pytest.mark.parametrize("name", TEMPERATURE_FIELDS)
@pytest.mark.parametrize("profile", PROFILES)
def test_steady_temperatures(curves, profile, name):
    assert tuple(getattr(curves[profile][0], name)) == pytest.approx(PINNED[profile][name], rel=REL)


@pytest.mark.parametrize("name", DISPLACEMENT_FIELDS)
@pytest.mark.parametrize("profile", PROFILES)
def test_displacements(curves, profile, name):
    assert tuple(getattr(curves[profile][1], name)) == pytest.approx(PINNED[profile][name], rel=REL)


@pytest.mark.parametrize("name", TIME_FIELDS)
@pytest.mark.parametrize("profile", PROFILES)
def test_time_curves(curves, profile, name):
    times = curves[profile][2]
    values = [t.roller_c[list(t.t_s).index(1200.0)] if name == "roller_at_20_min_c" else getattr(t, name)
              for t in times]
    assert tuple(values) == pytest.approx(PINNED[profile][name], rel=REL)

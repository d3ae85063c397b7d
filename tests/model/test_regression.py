"""Regression: the numbers this model gives today (20 rpm, 30 um, 20 deg C ambient).

Not a check of correctness (see the oracle and validation files): a change here must be deliberate.
Vibration statistics depend on numpy's random streams (seed 0 + PREDICTION_SEED_OFFSET).
"""

from __future__ import annotations

import pytest

from tbm_rig_ros.model import OperatingPoint, predict_steady

REL = 1e-6

# Re-pinned for issue 12 (deliberate): SKF friction on the roller loads (the fit's preload heats the
# bearing), CSM rock heat (~F^2.5) at the hub, probe (body_temperature_c, body_time_to_95_percent_s)
# on the hub. Before at 5000 N: heat 31.19 W, roller 33.83 C, body 24.22 C (seat), clearance -4.534 um;
# after: see below (the vibration statistics did not move).
# Re-pinned for issue 26 part 7 (deliberate): a 6.5-inch disc (82.55 mm, was 115 mm) raises the CSM
# rolling work, the thermal hub node carries the ring of that disc (2.98 kg, was 3.0), the path's phases
# come from the geometry seed and the cutterhead mode follows the rock slope. Before at 5000 N: heat
# 16.59 W, roller 24.73 C, seat X RMS 1.142 m/s2; after: see below.
PINNED = {
    2000.0: {
        "thermal_fit_change_um": -0.02566374374, "fit_pressure_mpa": 32.74875248, "hoop_stress_mpa": 162.0733122,
        "clearance_um": -13.80568145, "inner_contact_stiffness_n_per_m": 438647191.7,
        "outer_contact_stiffness_n_per_m": 439567775.7, "radial_stiffness_n_per_m": 2055305476,
        "loaded_rollers": 20, "heat_w": 7.410437311, "roller_temperature_c": 22.52893924,
        "cone_temperature_c": 22.56502939, "cup_temperature_c": 21.81308932,
        "shaft_temperature_c": 22.49064172, "body_temperature_c": 21.71953833,
    },
    5000.0: {
        "thermal_fit_change_um": -0.05155841419, "fit_pressure_mpa": 32.71857318, "hoop_stress_mpa": 161.9239551,
        "clearance_um": -13.25484238, "inner_contact_stiffness_n_per_m": 441601575.6,
        "outer_contact_stiffness_n_per_m": 442528360.0, "radial_stiffness_n_per_m": 2043791270,
        "loaded_rollers": 20, "heat_w": 17.46904989, "roller_temperature_c": 24.93626649,
        "cone_temperature_c": 24.42077421, "cup_temperature_c": 24.75497848,
        "shaft_temperature_c": 24.27132953, "body_temperature_c": 24.73201323,
    },
    8000.0: {
        "thermal_fit_change_um": -0.1138579344, "fit_pressure_mpa": 32.64596536, "hoop_stress_mpa": 161.5646196,
        "clearance_um": -11.83192232, "inner_contact_stiffness_n_per_m": 441904648.8,
        "outer_contact_stiffness_n_per_m": 442832069.2, "radial_stiffness_n_per_m": 2011957792,
        "loaded_rollers": 20, "heat_w": 42.30305591, "roller_temperature_c": 30.8116276,
        "cone_temperature_c": 28.90626969, "cup_temperature_c": 32.04469418,
        "shaft_temperature_c": 28.57624669, "body_temperature_c": 32.20838984,
    },
}

# Issue 13 moved the vibration pins (deliberately): the rig structure of model/data/rig_structure.yaml
# (an 18 Hz cutterhead/frame mode the chipping drives), Y driven by the rolling force, the path's runout
# and rock-path blocked forces, and the varying compliance from the load distribution's ripple.
PINNED_EXTRA = {
    2000.0: {"hub_temperature_c": 21.71953833, "roller_time_to_95_percent_s": 1362.697636,
             "body_time_to_95_percent_s": 1581.203265, "seat_x_rms_mps2": 0.237959161,
             "seat_x_peak_mps2": 1.438299794, "disc_y_rms_mps2": 0.1032328129, "disc_y_peak_mps2": 0.5907576206},
    5000.0: {"hub_temperature_c": 24.73201323, "roller_time_to_95_percent_s": 1478.098535,
             "body_time_to_95_percent_s": 1522.250095, "seat_x_rms_mps2": 1.147618299,
             "seat_x_peak_mps2": 4.895711298, "disc_y_rms_mps2": 0.3391840575, "disc_y_peak_mps2": 1.691369431},
    8000.0: {"hub_temperature_c": 32.20838984, "roller_time_to_95_percent_s": 1537.770241,
             "body_time_to_95_percent_s": 1498.779194, "seat_x_rms_mps2": 2.535470969,
             "seat_x_peak_mps2": 9.336754017, "disc_y_rms_mps2": 0.677647202, "disc_y_peak_mps2": 3.52373442},
}


@pytest.fixture(scope="module")
def predictions():
    return {load: predict_steady(OperatingPoint(radial_load_n=load, speed_rpm=20.0, interference_um=30.0)) for load in PINNED}


@pytest.mark.parametrize("load", sorted(PINNED))
@pytest.mark.parametrize("name", sorted(PINNED[5000.0]))
def test_snapshot_value(predictions, load, name):
    assert getattr(predictions[load].snapshot, name) == pytest.approx(PINNED[load][name], rel=REL)


@pytest.mark.parametrize("load", sorted(PINNED_EXTRA))
@pytest.mark.parametrize("name", sorted(PINNED_EXTRA[5000.0]))
def test_prediction_value(predictions, load, name):
    assert getattr(predictions[load], name) == pytest.approx(PINNED_EXTRA[load][name], rel=REL)

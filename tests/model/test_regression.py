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
PINNED = {
    2000.0: {
        "thermal_fit_change_um": -0.02544838725, "fit_pressure_mpa": 32.74900347, "hoop_stress_mpa": 162.0745544,
        "clearance_um": -13.81084028, "inner_contact_stiffness_n_per_m": 438663549.1,
        "outer_contact_stiffness_n_per_m": 439584167.5, "radial_stiffness_n_per_m": 2055388474,
        "loaded_rollers": 20, "heat_w": 7.323032248, "roller_temperature_c": 22.50842358,
        "cone_temperature_c": 22.54947284, "cup_temperature_c": 21.78736938,
        "shaft_temperature_c": 22.4757094, "body_temperature_c": 21.69313177,
    },
    5000.0: {
        "thermal_fit_change_um": -0.04940391428, "fit_pressure_mpa": 32.72108417, "hoop_stress_mpa": 161.936382,
        "clearance_um": -13.30657708, "inner_contact_stiffness_n_per_m": 441760516.7,
        "outer_contact_stiffness_n_per_m": 442687634.6, "radial_stiffness_n_per_m": 2044703545,
        "loaded_rollers": 20, "heat_w": 16.59381514, "roller_temperature_c": 24.73091579,
        "cone_temperature_c": 24.26511486, "cup_temperature_c": 24.4973987,
        "shaft_temperature_c": 24.12191511, "body_temperature_c": 24.46754273,
    },
    8000.0: {
        "thermal_fit_change_um": -0.1065507722, "fit_pressure_mpa": 32.65448159, "hoop_stress_mpa": 161.6067664,
        "clearance_um": -12.00711588, "inner_contact_stiffness_n_per_m": 442425473,
        "outer_contact_stiffness_n_per_m": 443353986.4, "radial_stiffness_n_per_m": 2015538595,
        "loaded_rollers": 20, "heat_w": 39.33637413, "roller_temperature_c": 30.11539938,
        "cone_temperature_c": 28.37839564, "cup_temperature_c": 31.171676,
        "shaft_temperature_c": 28.06955283, "body_temperature_c": 31.31204706,
    },
}

# Issue 13 moved the vibration pins (deliberately): the rig structure of model/data/rig_structure.yaml
# (an 18 Hz cutterhead/frame mode the chipping drives), Y driven by the rolling force, the path's runout
# and rock-path blocked forces, and the varying compliance from the load distribution's ripple.
PINNED_EXTRA = {
    2000.0: {"hub_temperature_c": 21.69313177, "roller_time_to_95_percent_s": 1367.460807,
             "body_time_to_95_percent_s": 1591.742236, "seat_x_rms_mps2": 0.4555613111,
             "seat_x_peak_mps2": 2.014133072, "disc_y_rms_mps2": 0.1347166188, "disc_y_peak_mps2": 0.6324278739},
    5000.0: {"hub_temperature_c": 24.46754273, "roller_time_to_95_percent_s": 1480.938828,
             "body_time_to_95_percent_s": 1533.770134, "seat_x_rms_mps2": 1.142092052,
             "seat_x_peak_mps2": 5.058342332, "disc_y_rms_mps2": 0.3513622908, "disc_y_peak_mps2": 1.642657947},
    8000.0: {"hub_temperature_c": 31.31204706, "roller_time_to_95_percent_s": 1542.894165,
             "body_time_to_95_percent_s": 1509.372885, "seat_x_rms_mps2": 1.834443434,
             "seat_x_peak_mps2": 8.142757573, "disc_y_rms_mps2": 0.5965228382, "disc_y_peak_mps2": 2.76321195},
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

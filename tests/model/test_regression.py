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
# Re-pinned for issue 26 (deliberate): the friction takes the pair's own axial load (tan 13.5 deg of the radial
# share, not sin 16 deg of the cup loads). At 5000 N: heat 17.469 -> 16.850 W, roller 24.936 -> 24.690 C,
# body 24.732 -> 24.602 C; the vibration statistics did not move.
PINNED = {
    2000.0: {
        "thermal_fit_change_um": -0.02156625818, "fit_pressure_mpa": 32.75352795, "hoop_stress_mpa": 162.096946,
        "clearance_um": -13.74733113, "inner_contact_stiffness_n_per_m": 438453808,
        "outer_contact_stiffness_n_per_m": 439373986.1, "radial_stiffness_n_per_m": 2054324060,
        "loaded_rollers": 20, "heat_w": 6.763270333, "roller_temperature_c": 22.27167202,
        "cone_temperature_c": 22.30234893, "cup_temperature_c": 21.6630255,
        "shaft_temperature_c": 22.23983804, "body_temperature_c": 21.58348442,
    },
    5000.0: {
        "thermal_fit_change_um": -0.04763888091, "fit_pressure_mpa": 32.72314126, "hoop_stress_mpa": 161.9465625,
        "clearance_um": -13.19903042, "inner_contact_stiffness_n_per_m": 441429911.7,
        "outer_contact_stiffness_n_per_m": 442356335.7, "radial_stiffness_n_per_m": 2042805035,
        "loaded_rollers": 20, "heat_w": 16.84995234, "roller_temperature_c": 24.69014601,
        "cone_temperature_c": 24.16950066, "cup_temperature_c": 24.61141713,
        "shaft_temperature_c": 24.03141695, "body_temperature_c": 24.60185482,
    },
    8000.0: {
        "thermal_fit_change_um": -0.1103931059, "fit_pressure_mpa": 32.65000349, "hoop_stress_mpa": 161.5846043,
        "clearance_um": -11.78259916, "inner_contact_stiffness_n_per_m": 441757998.9,
        "outer_contact_stiffness_n_per_m": 442685111.5, "radial_stiffness_n_per_m": 2010944879,
        "loaded_rollers": 20, "heat_w": 41.75565734, "roller_temperature_c": 30.59397207,
        "cone_temperature_c": 28.68414235, "cup_temperature_c": 31.9177383,
        "shaft_temperature_c": 28.36416234, "body_temperature_c": 32.09328692,
    },
}

# Issue 13 moved the vibration pins (deliberately): the rig structure of model/data/rig_structure.yaml
# (an 18 Hz cutterhead/frame mode the chipping drives), Y driven by the rolling force, the path's runout
# and rock-path blocked forces, and the varying compliance from the load distribution's ripple.
PINNED_EXTRA = {
    2000.0: {"hub_temperature_c": 21.58348442, "roller_time_to_95_percent_s": 1371.655458,
             "body_time_to_95_percent_s": 1577.545261, "seat_x_rms_mps2": 0.237959161,
             "seat_x_peak_mps2": 1.438299795, "disc_y_rms_mps2": 0.1032328129, "disc_y_peak_mps2": 0.5907576209},
    5000.0: {"hub_temperature_c": 24.60185482, "roller_time_to_95_percent_s": 1486.781024,
             "body_time_to_95_percent_s": 1519.126054, "seat_x_rms_mps2": 1.147618299,
             "seat_x_peak_mps2": 4.895711298, "disc_y_rms_mps2": 0.3391840575, "disc_y_peak_mps2": 1.691369431},
    8000.0: {"hub_temperature_c": 32.09328692, "roller_time_to_95_percent_s": 1541.959365,
             "body_time_to_95_percent_s": 1497.452038, "seat_x_rms_mps2": 2.535470969,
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

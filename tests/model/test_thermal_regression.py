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
# Re-pinned for issue 26 (deliberate): the friction's axial load is the pair's (tan 13.5 deg, not the cup's
# sin 16 deg: 1.19x less), physical heat 6.76/16.85/41.76 W; the paper profile refitted (heat scale 1.863,
# torque 12.32 N m).
PINNED = {
    "physical": {
        "roller_c": (22.27167202, 24.69014601, 30.59397207),
        "cage_c": (22.20498322, 24.62098744, 30.52634936),
        "cone_c": (22.30234893, 24.16950066, 28.68414235),
        "cup_c": (21.6630255, 24.61141713, 31.9177383),
        "shaft_c": (22.23983804, 24.03141695, 28.36416234),
        "hub_c": (21.58348442, 24.60185482, 32.09328692),
        "body_c": (20.93485309, 21.78177176, 23.84081335),
        "heat_w": (6.763270333, 16.84995234, 41.75565734),
        "shaft_um": (0.7727441221, 1.390838847, 2.885636006),
        "cone_um": (0.7943103803, 1.438477728, 2.996029112),
        "fit_change_um": (-0.02156625818, -0.04763888091, -0.1103931059),
        "time_to_steady_s": (1371.655458, 1486.781024, 1541.959365),
        "body_time_to_steady_s": (1577.545261, 1519.126054, 1497.452038),
        "roller_at_20_min_c": (22.11238911, 24.27769596, 29.55553521),
    },
    "paper": {
        "roller_c": (39.15939741, 43.77810705, 55.02959891),
        "cage_c": (38.05972809, 42.66871225, 53.91160657),
        "cone_c": (36.22402245, 39.81781902, 48.48594673),
        "cup_c": (32.56430489, 38.12364012, 51.88398416),
        "shaft_c": (35.66534094, 39.11313543, 47.43076225),
        "hub_c": (31.70694871, 37.39056322, 51.48217892),
        "body_c": (27.70618236, 29.32895091, 33.26531664),
        "heat_w": (41.38591884, 60.46326078, 107.5013972),
        "shaft_um": (14.96021448, 18.7347083, 27.84048047),
        "cone_um": (10.12714629, 12.68583907, 18.85732802),
        "fit_change_um": (4.833068184, 6.048869233, 8.983152453),
        "time_to_steady_s": (1270.580128, 1350.379202, 1439.266981),
        "body_time_to_steady_s": (1582.483699, 1549.337341, 1519.667797),
        "roller_at_20_min_c": (38.17343168, 42.31388554, 52.3843994),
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

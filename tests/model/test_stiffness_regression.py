"""Regression: the stiffness numbers this model gives today (one bearing, cutter loads in N).

Not a check of correctness (see test_stiffness_oracles and test_stiffness_paper): a change here must
be deliberate.
"""

from __future__ import annotations

import pytest

from tbm_rig_ros.model import OperatingPoint, RigParameters
from tbm_rig_ros.model.rig import RigModel
from tbm_rig_ros.model.paper_profile import STIFFNESS_FACTOR_PAPER, paper_parameters_stiffness
from tbm_rig_ros.model.stiffness import StiffnessQuantity, stiffness_vs_interference, stiffness_vs_load

REL = 1e-6
LOADS_N = (2000.0, 5000.0, 8000.0)
FIG7_UM = (5.0, 10.0, 15.0, 20.0)

PINNED_FACTOR = 3.785621967

PINNED_LOAD = {
    "physical": {
        StiffnessQuantity.INNER: (3.6242393245e8, 3.9720149020e8, 4.1631577501e8),
        StiffnessQuantity.OUTER: (3.6318454755e8, 3.9803509258e8, 4.1718949233e8),
        StiffnessQuantity.INNER_RADIAL: (3.4922877556e8, 3.8274014946e8, 4.0115852000e8),
        StiffnessQuantity.INNER_AXIAL: (1.3195156887e7, 1.4461340738e7, 1.5157255010e7),
        StiffnessQuantity.OUTER_RADIAL: (3.3559125583e8, 3.6779399753e8, 3.8549312352e8),
        StiffnessQuantity.OUTER_AXIAL: (2.7593291723e7, 3.0241095057e7, 3.1696368812e7),
    },
    "paper": {
        StiffnessQuantity.INNER: (1.3720000000e9, 1.5036546866e9, 1.5760141431e9),
        StiffnessQuantity.OUTER: (1.3748794012e9, 1.5068103901e9, 1.5793217065e9),
        StiffnessQuantity.INNER_RADIAL: (1.3220481242e9, 1.4489095174e9, 1.5186345055e9),
        StiffnessQuantity.INNER_AXIAL: (4.9951875767e7, 5.4745169170e7, 5.7379637523e7),
        StiffnessQuantity.OUTER_RADIAL: (1.2704216300e9, 1.3923290363e9, 1.4593312365e9),
        StiffnessQuantity.OUTER_AXIAL: (1.0445777129e8, 1.1448135375e8, 1.1999047004e8),
    },
}

PINNED_BEARING_RADIAL = {
    # issue 12: the paper profile's stiffness factor no longer enters the force law (it scales only
    # the reported Figs 5/6 contact stiffnesses), so dF/dx is textbook in both profiles
    # (paper before: 3.1722461167e9, 3.4766492277e9, 3.6439538959e9).
    "physical": (8.3797223929e8, 9.1838256913e8, 9.6257733281e8),
    "paper": (8.3797223929e8, 9.1838256913e8, 9.6257733281e8),
}

# 2000 N, cold. Issue 12 moved these: the adjusted clearance is 9.5 um (was a guessed 20 um) and the
# curve comes from the 5-DOF pair (pair.solve_pair) with textbook Palmgren in both profiles.
# Before (physical): k 6.946e8, 7.030e8, 7.075e8, 7.945e8 (x1.144), clearance 16.18 ... 4.72 um,
# rollers 5, 5, 5, 7; paper: k 1.906e9 ... 2.605e9 (x1.367), rollers 3, 3, 3, 5.
_FIG7_NOW = {
    "radial_stiffness_n_per_m": (7.0937584595e8, 8.1082638676e8, 1.6265246470e9, 1.8635854195e9),
    "mean_radial_stiffness_n_per_m": (7.3863349817e8, 8.1938348668e8, 1.6265246470e9, 1.8635854195e9),
    "clearance_m": (5.6808851906e-6, 1.8617703811e-6, -1.9573444283e-6, -5.7764592378e-6),
    "loaded_rollers": (5, 7, 20, 20),
    "preload_n": (0.0, 0.0, 6.9976657179e2, 2.3289987628e3),
}
PINNED_FIG7 = {"physical": _FIG7_NOW, "paper": _FIG7_NOW}
PINNED_FIG7_RATIO = {"physical": 2.627077635, "paper": 2.627077635}   # k(20 um) / k(5 um), roller on line

PINNED_RIG_2000N_30UM = {   # cold snapshot (RigModel at 20 degC, zero-length step), 20 rpm
    # issue 12: pair model, 9.5 um clearance; the factor scales the contact stiffness only.
    # Before (predict_steady, warm): physical 3.866e8 / 1.764e9, paper 1.659e9 / 7.772e9.
    "physical": {"inner_contact_stiffness_n_per_m": 4.3735283857e8, "radial_stiffness_n_per_m": 2.0487300410e9},
    "paper": {"inner_contact_stiffness_n_per_m": 1.6556525130e9, "radial_stiffness_n_per_m": 2.0487300410e9},
}

PROFILES = sorted(PINNED_LOAD)


def _params(profile: str) -> RigParameters:
    return RigParameters() if profile == "physical" else paper_parameters_stiffness(RigParameters())


@pytest.fixture(scope="module")
def load_curves():
    return {profile: stiffness_vs_load(_params(profile), LOADS_N) for profile in PROFILES}


@pytest.fixture(scope="module")
def fig7_curves():
    return {profile: stiffness_vs_interference(_params(profile), 2000.0, FIG7_UM) for profile in PROFILES}


def test_factor():
    assert STIFFNESS_FACTOR_PAPER == pytest.approx(PINNED_FACTOR, rel=1e-9)


@pytest.mark.parametrize("quantity", list(StiffnessQuantity), ids=lambda q: q.name)
@pytest.mark.parametrize("profile", PROFILES)
def test_stiffness_vs_load(load_curves, profile, quantity):
    assert tuple(load_curves[profile].of(quantity)) == pytest.approx(PINNED_LOAD[profile][quantity], rel=REL)


@pytest.mark.parametrize("profile", PROFILES)
def test_bearing_radial_stiffness_vs_load(load_curves, profile):
    assert tuple(load_curves[profile].bearing_radial_n_per_m) == pytest.approx(PINNED_BEARING_RADIAL[profile], rel=REL)


@pytest.mark.parametrize("name", sorted(PINNED_FIG7["physical"]))
@pytest.mark.parametrize("profile", PROFILES)
def test_fig7_physical_curve(fig7_curves, profile, name):
    assert tuple(getattr(fig7_curves[profile], name)) == pytest.approx(PINNED_FIG7[profile][name], rel=REL)


@pytest.mark.parametrize("profile", PROFILES)
def test_fig7_physical_ratio(fig7_curves, profile):
    k = fig7_curves[profile].radial_stiffness_n_per_m
    assert k[-1] / k[0] == pytest.approx(PINNED_FIG7_RATIO[profile], rel=REL)


@pytest.mark.parametrize("name", sorted(PINNED_RIG_2000N_30UM["physical"]))
@pytest.mark.parametrize("profile", PROFILES)
def test_rig_runs_either_profile(profile, name):
    snapshot = RigModel(_params(profile), 20.0, vibration=False).step(OperatingPoint(radial_load_n=2000.0, speed_rpm=20.0, interference_um=30.0), 0.0).snapshot
    assert getattr(snapshot, name) == pytest.approx(PINNED_RIG_2000N_30UM[profile][name], rel=REL)

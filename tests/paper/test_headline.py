"""The headline quantities (paper.headline) agree with the model's other paths to the same numbers."""

from __future__ import annotations

import pytest

from tbm_rig_ros.model import OperatingPoint, RigParameters, predict_steady
from tbm_rig_ros.model.stiffness import stiffness_vs_interference
from tbm_rig_ros.paper.headline import CHEAP, cheap_quantities


@pytest.fixture(scope="module")
def physical() -> dict[str, float]:
    return cheap_quantities(RigParameters(), 0.02)


def test_every_cheap_quantity_is_computed(physical) -> None:
    assert set(physical) == {q.name for q in CHEAP}


@pytest.mark.parametrize("load_n", [2000.0, 5000.0, 8000.0])
def test_the_fit_effect_is_the_steady_snapshots_difference(physical, load_n: float) -> None:
    def body(um: float) -> tuple[float, float]:
        snap = predict_steady(OperatingPoint(radial_load_n=load_n, speed_rpm=20.0, interference_um=um),
                              RigParameters(), vibration_duration_s=0.0).snapshot
        return snap.body_temperature_c, snap.cup_temperature_c
    (probe_w, cup_w), (probe_wo, cup_wo) = body(30.0), body(0.0)
    kn = f"{load_n / 1000:.0f}kN"
    assert physical[f"fit_effect_probe_{kn}"] == pytest.approx(probe_w - probe_wo, abs=1e-9)
    assert physical[f"fit_effect_cup_{kn}"] == pytest.approx(cup_w - cup_wo, abs=1e-9)
    assert physical[f"probe_{kn}_c"] == pytest.approx(probe_w, abs=1e-9)


def test_the_fig7_ratio_is_the_stiffness_curves(physical) -> None:
    k = stiffness_vs_interference(RigParameters(), 2000.0, [5.0, 20.0]).radial_stiffness_n_per_m
    assert physical["fig7_stiffness_ratio"] == pytest.approx(k[1] / k[0], rel=1e-12)
    assert 2.0 < physical["fig7_stiffness_ratio"] < 3.0


def test_the_exponent_is_negative_and_scales_with_the_damping() -> None:
    low, high = (cheap_quantities(RigParameters(), z)["exponent_per_s"] for z in (0.01, 0.04))
    assert low < 0 and high == pytest.approx(4.0 * low, rel=0.05)   # -zeta omega: 4x the damping, 4x the rate

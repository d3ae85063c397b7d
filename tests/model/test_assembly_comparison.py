"""Heat, stiffness and vibration under each order of assembly (model.assembly_comparison)."""

from __future__ import annotations

import pytest

from tbm_rig_ros.model import OperatingPoint, RigParameters, predict_steady
from tbm_rig_ros.model.assembly import Assembly
from tbm_rig_ros.model.assembly_comparison import compare_assemblies

BASE = RigParameters()


@pytest.fixture(scope="module")
def rows():
    return compare_assemblies(BASE, (5000.0,), (25.0, 35.0), 20.0, vibration_duration_s=1.0)


def test_one_row_per_assembly_load_and_interference_in_order(rows) -> None:
    assert [(r.assembly, r.interference_um) for r in rows] == [(a, um) for a in Assembly for um in (25.0, 35.0)]


def test_the_default_rows_are_predict_steadys(rows) -> None:
    row = rows[0]
    steady = predict_steady(OperatingPoint(radial_load_n=5000.0, speed_rpm=20.0, interference_um=25.0), BASE, 1.0)
    assert (row.steady_clearance_um, row.heat_w, row.roller_c, row.probe_c, row.seat_x_rms_mps2) == (
        steady.snapshot.clearance_um, steady.snapshot.heat_w, steady.snapshot.roller_temperature_c,
        steady.snapshot.body_temperature_c, steady.seat_x_rms_mps2)
    assert row.cold_clearance_um < 0.0 and row.cold_preload_n > 3000.0   # the 25 um fit preloads the pair


def test_after_mounting_the_pair_keeps_its_clearance_and_the_spring_its_force(rows) -> None:
    after = [r for r in rows if r.assembly is Assembly.ADJUSTED_AFTER_MOUNTING]
    assert all(r.cold_clearance_um == pytest.approx(9.5, abs=1e-9) and r.cold_preload_n == 0.0 for r in after)
    spring = [r for r in rows if r.assembly is Assembly.CONSTANT_FORCE]
    assert all(r.cold_preload_n == pytest.approx(6000.0, rel=1e-9) for r in spring)
    assert spring[0].steady_clearance_um == spring[1].steady_clearance_um
    # a preloaded pair is stiffer than one with clearance
    assert min(r.radial_stiffness_n_per_m for r in spring) > 1.5 * max(r.radial_stiffness_n_per_m for r in after)

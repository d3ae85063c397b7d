"""Analytic oracles: SDOF oscillator through the integrators, static equilibrium, CSM forces."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit

from tbm_rig_ros.model import RigParameters, load_distribution
from tbm_rig_ros.model.periodic import PeriodicForcing
from tbm_rig_ros.model.dynamics import DynamicsConfig, RockParameters, Solver, csm_forces, \
    penetration_for_normal_force, simulate
from tbm_rig_ros.model.dynamics.integrators import dopri5, rk4_fixed
from tbm_rig_ros.model.dynamics.solve import external_forces
from tbm_rig_ros.model.dynamics.system import model_params, roller_loads_n

SDOF_TOLERANCE = 1e-6
"""Of the static deflection F / k."""
EQUILIBRIUM_TOLERANCE = 0.005
"""Relative, transient static equilibrium against contact.load_distribution."""
FN_HZ, ZETA, FORCE_N, MASS_KG = 400.0, 0.03, 100.0, 2.0
FS_HZ = 20000.0
NOMINAL_RIG = RigParameters(periodic=PeriodicForcing(include_waviness=False, include_roller_scatter=False))
"""The oracles are of the nominal bearing: no raceway waviness, no roller scatter."""


@njit(cache=True)
def sdof_rhs(t, y, p):
    out = np.empty(2)
    out[0] = y[1]
    out[1] = p[2] / p[3] - p[1] * y[1] - p[0] * y[0]
    return out


def sdof_exact(t: np.ndarray) -> np.ndarray:
    w = 2.0 * math.pi * FN_HZ
    wd = w * math.sqrt(1.0 - ZETA ** 2)
    static = FORCE_N / (MASS_KG * w * w)
    return static * (1.0 - np.exp(-ZETA * w * t) * (np.cos(wd * t) + ZETA / math.sqrt(1 - ZETA ** 2) * np.sin(wd * t)))


def _sdof_params() -> np.ndarray:
    w = 2.0 * math.pi * FN_HZ
    return np.array([w * w, 2.0 * ZETA * w, FORCE_N, MASS_KG])


def test_rk4_matches_the_exact_step_response():
    n = 2000
    states, status, _, _ = rk4_fixed(sdof_rhs, np.zeros(2), _sdof_params(), FS_HZ, n, 2)
    exact = sdof_exact(np.arange(n) / FS_HZ)
    assert status == 0
    assert np.max(np.abs(states[:, 0] - exact)) < SDOF_TOLERANCE * exact.max()


def test_dopri5_matches_the_exact_step_response():
    n = 2000
    atol = np.array([1e-12, 1e-12 * 2 * math.pi * FN_HZ])
    states, status, steps, _ = dopri5(sdof_rhs, np.zeros(2), _sdof_params(), FS_HZ, n, 1e-9, atol, 1e-5, 10**6)
    exact = sdof_exact(np.arange(n) / FS_HZ)
    assert status == 0 and steps > 0
    assert np.max(np.abs(states[:, 0] - exact)) < SDOF_TOLERANCE * exact.max()


@pytest.mark.parametrize("clearance_m", [None, -10e-6], ids=["fit-clearance", "preload"])
@pytest.mark.parametrize("solver", [Solver.TRANSIENT_FIXED, Solver.TRANSIENT_ADAPTIVE])
def test_transient_settles_on_the_load_distribution(clearance_m, solver):
    config = DynamicsConfig(5000.0, 0.0, 25.0, rig=NOMINAL_RIG, clearance_m=clearance_m,
                            include_rolling_force=False, bearing_damping_ratio=0.05)
    result = simulate(config, 0.05, solver, initial_hub_m=(0.0, 0.0, 1e-7))
    expected = load_distribution(config.rig.geometry, 2500.0, config.clearance, 0.0, config.rig.contact)
    x, y, z = result.hub_x_m[-1], result.hub_y_m[-1], result.hub_z_m[-1]
    assert result.success
    assert x == pytest.approx(expected.displacement_m, rel=EQUILIBRIUM_TOLERANCE)
    assert abs(y) < 1e-3 * x and abs(z) < 1e-3 * x
    fx, fy = external_forces(config, 4, FS_HZ, 0)
    p, _ = model_params(config, fx, fy, FS_HZ)
    loads = roller_loads_n(p, 0.0, x, y, z)
    np.testing.assert_allclose(loads[0], expected.roller_loads_n, rtol=EQUILIBRIUM_TOLERANCE,
                               atol=EQUILIBRIUM_TOLERANCE * expected.max_roller_load_n)
    np.testing.assert_allclose(loads[1], expected.roller_loads_n, rtol=EQUILIBRIUM_TOLERANCE,
                               atol=EQUILIBRIUM_TOLERANCE * expected.max_roller_load_n)


def test_fast_starts_on_the_load_distribution():
    config = DynamicsConfig(5000.0, 0.0, 25.0, rig=NOMINAL_RIG, include_rolling_force=False)
    result = simulate(config, 0.01, Solver.FAST)
    expected = load_distribution(config.rig.geometry, 2500.0, config.clearance, 0.0, config.rig.contact)
    np.testing.assert_allclose(result.hub_x_m, expected.displacement_m, rtol=1e-9)
    np.testing.assert_allclose(result.seat_x_mps2, 0.0, atol=1e-12)


def test_csm_by_hand():
    rock = RockParameters(compressive_strength_pa=100e6, tensile_strength_pa=10e6, spacing_m=0.05,
                          cutter_radius_m=0.1, tip_width_m=0.01, pressure_distribution_psi=0.1)
    p = 0.5e-3
    phi = math.acos((0.1 - p) / 0.1)
    p0 = 2.12 * (0.05 * 1e16 * 1e7 / (phi * math.sqrt(0.1 * 0.01))) ** (1 / 3)
    ft = 0.01 * 0.1 * phi * p0 / 1.1
    beta = phi / (2 + 0.1)      # Rostami's CSM: the resultant acts at phi / (2 + psi), not phi / 2
    forces = csm_forces(rock, p)
    assert forces.normal_force_n == pytest.approx(ft * math.cos(beta), rel=1e-12)
    assert forces.rolling_force_n == pytest.approx(ft * math.sin(beta), rel=1e-12)
    assert forces.rolling_coefficient == pytest.approx(math.tan(beta), rel=1e-12)


@pytest.mark.parametrize(("load_n", "coefficient"), [(2000.0, 0.0071), (5000.0, 0.028), (8000.0, 0.057)])
def test_csm_rolling_coefficient_of_the_former_230_mm_disc(load_n, coefficient):
    # the issue's ~0.0075 / 0.030 / 0.060 (review, phi / 2) for a 230 mm disc; with phi / (2 + psi) about
    # 5 % lower (the default disc is 6.5 inch since issue 26 part 7: RC 0.011 / 0.043 / 0.087)
    rock = RockParameters(cutter_radius_m=0.115)
    assert penetration_for_normal_force(rock, load_n).rolling_coefficient == pytest.approx(coefficient, rel=0.02)


@pytest.mark.parametrize("load_n", [2000.0, 5000.0, 8000.0])
def test_penetration_reproduces_the_normal_force(load_n):
    rock = RockParameters()
    solved = penetration_for_normal_force(rock, load_n)
    assert csm_forces(rock, solved.penetration_m).normal_force_n == pytest.approx(load_n, rel=1e-9)
    assert 0.0 < solved.penetration_m < 2e-3     # 1.36 mm at 8 kN under the 6.5-inch disc (was < 1e-3, 0.83 mm)

"""Oracles for the heat sources and the thermal network."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from tbm_rig_ros.model import BEARING_32006X, BEARING_STEEL, HeatParameters, Node, ThermalNetwork, ThermalParameters
from tbm_rig_ros.model.errors import ModelInputError
from tbm_rig_ros.model.csm import RockParameters, penetration_for_normal_force
from tbm_rig_ros.model.heat import axial_loads_n, bearing_friction, heat_by_node, heat_sources

AMBIENT_C = 20.0
LOADS_N = np.full((2, 20), 400.0)       # every roller's cup contact at 400 N, both bearings
OMEGA_20_RPM = 2.0 * math.pi * 20.0 / 60.0


@pytest.fixture()
def network() -> ThermalNetwork:
    return ThermalNetwork(BEARING_32006X, BEARING_STEEL, ThermalParameters())


@pytest.fixture()
def heat_w() -> np.ndarray:
    params = HeatParameters()
    return heat_by_node(heat_sources(BEARING_32006X, params, 5000.0, 20.0, 0.240855, LOADS_N), params)


def _skf_by_hand(fr_n: float, fa_n: float) -> tuple[float, float]:
    """SKF catalogue formulas typed out with the 32006X numbers (dm 42.5, d 30, D 55 mm; nu 60, n 20;
    320 X: R1 2.38e-6, R2 10.9, S1 0.014, S2 2; Y 1.4; mu_bl 0.15, mu_EHL 0.002; K_rs 3e-8, K_Z 6)."""
    phi_ish = 1.0 / (1.0 + 1.84e-9 * (20.0 * 42.5) ** 1.28 * 60.0 ** 0.64)
    phi_rs = math.exp(-3e-8 * 60.0 * 20.0 * (30.0 + 55.0) * math.sqrt(6.0 / (2.0 * (55.0 - 30.0))))
    m_rr = phi_ish * phi_rs * 2.38e-6 * 42.5 ** 2.38 * (fr_n + 10.9 * 1.4 * fa_n) ** 0.31 * 1200.0 ** 0.6
    phi_bl = math.exp(-2.6e-8 * 1200.0 ** 1.4 * 42.5)
    m_sl = (phi_bl * 0.15 + (1.0 - phi_bl) * 0.002) * 0.014 * 42.5 ** 0.82 * (fr_n + 2.0 * 1.4 * fa_n)
    return m_rr * 1e-3, m_sl * 1e-3


def test_skf_friction_by_hand():
    # Fr 2500 N, Fa 1000 N: M_rr ~ 0.031 N m, M_sl ~ 0.21 N m (boundary friction, mu_sl ~ 0.147)
    friction = bearing_friction(BEARING_32006X, HeatParameters(), 20.0, 2500.0, 1000.0)
    rolling, sliding = _skf_by_hand(2500.0, 1000.0)
    assert friction.rolling_n_m == pytest.approx(rolling, rel=1e-12)
    assert friction.sliding_n_m == pytest.approx(sliding, rel=1e-12)
    assert 0.02 < rolling < 0.04 and 0.15 < sliding < 0.3
    assert friction.drag_n_m == 0.0


# The pair's axial force: each roller's normal Q at the mean angle 13.5 deg, its cup load Q_o sharing the
# radial component, Q cos(13.5) = Q_o cos(16 deg); axial = sum Q sin(13.5) = tan(13.5) cos(16) sum Q_o.
FA_N = 8000.0 * math.cos(math.radians(16.0)) * math.tan(math.radians(13.5))


def test_axial_load_is_the_pairs_axial_force():
    # 20 rollers x 400 N at the cup; 1846 N (the cup angle's sin(16 deg) x 8000 would give 2205 N)
    np.testing.assert_allclose(axial_loads_n(BEARING_32006X, LOADS_N), FA_N, rtol=1e-12)
    assert 1845.0 < FA_N < 1847.0


def test_heat_sources_by_hand():
    fa = FA_N
    rolling, sliding = _skf_by_hand(2500.0, fa)
    rc = penetration_for_normal_force(RockParameters(), 5000.0).rolling_coefficient
    sources = heat_sources(BEARING_32006X, HeatParameters(), 5000.0, 20.0, 0.240855, LOADS_N)
    assert sources.rolling_friction_w == pytest.approx(2 * rolling * OMEGA_20_RPM, rel=1e-12)
    assert sources.sliding_friction_w == pytest.approx(2 * sliding * OMEGA_20_RPM, rel=1e-12)
    assert sources.rock_w == pytest.approx(0.3 * rc * 5000.0 * 0.240855, rel=1e-9)
    assert sources.seal_w == pytest.approx(OMEGA_20_RPM, rel=1e-12)


def test_friction_grows_with_the_roller_loads():
    light = heat_sources(BEARING_32006X, HeatParameters(), 5000.0, 20.0, 0.24, LOADS_N)
    preloaded = heat_sources(BEARING_32006X, HeatParameters(), 5000.0, 20.0, 0.24, 3.0 * LOADS_N)
    assert preloaded.bearing_friction_w > 2.0 * light.bearing_friction_w
    assert preloaded.rock_w == light.rock_w


def test_rock_heat_follows_the_csm_like_f_to_the_2_5():
    sources = [heat_sources(BEARING_32006X, HeatParameters(), f, 20.0, 0.24, LOADS_N).rock_w for f in (2000.0, 8000.0)]
    assert sources[1] / sources[0] == pytest.approx(4.0 ** 2.5, rel=0.05)


def test_no_speed_no_heat():
    assert heat_sources(BEARING_32006X, HeatParameters(), 8000.0, 0.0, 0.0, LOADS_N).total_w == 0.0


def test_heat_placement_conserves_power():
    params = HeatParameters(sliding_heat_to_rollers_share=0.4)
    sources = heat_sources(BEARING_32006X, params, 5000.0, 20.0, 0.24, LOADS_N)
    q = heat_by_node(sources, params)
    assert q.sum() == pytest.approx(sources.total_w, rel=1e-12)
    assert q[Node.HUB] == pytest.approx(sources.rock_w + 0.5 * sources.seal_w, rel=1e-12)   # rock heat at the hub
    assert q[Node.CONE] == pytest.approx(0.6 * sources.sliding_friction_w, rel=1e-12)


def test_contact_loads_must_be_two_rows_of_loads():
    with pytest.raises(ModelInputError, match="roller_contact_loads_n"):
        heat_sources(BEARING_32006X, HeatParameters(), 5000.0, 20.0, 0.24, np.full(20, 400.0))
    with pytest.raises(ModelInputError, match="roller_contact_loads_n"):
        heat_sources(BEARING_32006X, HeatParameters(), 5000.0, 20.0, 0.24, -LOADS_N)


def test_steady_state_equals_long_transient(network, heat_w):
    cold = np.full(len(Node), AMBIENT_C)
    late = network.step(cold, heat_w, AMBIENT_C, 10 * 3600 * 10**9)
    np.testing.assert_allclose(late, network.steady_state(heat_w, AMBIENT_C), rtol=1e-12)


def test_energy_balance_at_steady_state(network, heat_w):
    steady = network.steady_state(heat_w, AMBIENT_C)
    assert network.heat_to_ambient_w(steady, AMBIENT_C) == pytest.approx(heat_w.sum(), rel=1e-12)


def test_many_small_steps_equal_one_large_step(network, heat_w):
    small = np.full(len(Node), AMBIENT_C)
    for _ in range(600):
        small = network.step(small, heat_w, AMBIENT_C, 10**9)
    large = network.step(np.full(len(Node), AMBIENT_C), heat_w, AMBIENT_C, 600 * 10**9)
    np.testing.assert_allclose(small, large, rtol=1e-12)


def test_exact_step_agrees_with_an_ode_solver(network, heat_w):
    cold = np.full(len(Node), AMBIENT_C)
    g, c, g_amb = network.conductance_w_per_k, network.capacity_j_per_k, network.ambient_conductance_w_per_k

    def rhs(_t, temps):
        return (heat_w + g_amb * AMBIENT_C - g @ temps) / c

    ode = solve_ivp(rhs, (0.0, 900.0), cold, method="Radau", rtol=1e-11, atol=1e-11)
    np.testing.assert_allclose(network.step(cold, heat_w, AMBIENT_C, 900 * 10**9), ode.y[:, -1], rtol=1e-8)


def test_rise_time_matches_stepping(network, heat_w):
    cold = np.full(len(Node), AMBIENT_C)
    t95 = network.rise_time_s(heat_w, AMBIENT_C, cold, Node.ROLLERS)
    final = network.steady_state(heat_w, AMBIENT_C)[Node.ROLLERS]
    at = network.step(cold, heat_w, AMBIENT_C, round(t95 * 1e9))[Node.ROLLERS]
    assert (at - AMBIENT_C) / (final - AMBIENT_C) == pytest.approx(0.95, abs=1e-7)


def test_any_step_length_is_stable(network, heat_w):
    hot = np.full(len(Node), 150.0)
    out = network.step(hot, heat_w, AMBIENT_C, 10**18)
    assert np.all(np.isfinite(out))
    np.testing.assert_allclose(out, network.steady_state(heat_w, AMBIENT_C), rtol=1e-12)


def test_capacities_come_from_masses():
    # one roller: pi L / 12 (Dw^2 + Dw dw + dw^2) = pi 12.09 / 12 (38.9376 + 33.9456 + 29.5936) mm^3
    roller_m3 = math.pi * 12.09e-3 / 12 * (6.24e-3 ** 2 + 6.24e-3 * 5.44e-3 + 5.44e-3 ** 2)
    # The cage and grease are their own node (Node.CAGE), no longer lumped into the rollers.
    net = ThermalNetwork(BEARING_32006X, BEARING_STEEL, ThermalParameters())
    assert net.capacity_j_per_k[Node.ROLLERS] == pytest.approx(2 * 20 * roller_m3 * 7850 * 460, rel=1e-12)
    assert net.capacity_j_per_k[Node.CAGE] == pytest.approx(0.04 * 460, rel=1e-12)

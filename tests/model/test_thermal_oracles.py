"""Analytic oracles of the thermal model: heat sources, the exact network, displacements, curves."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from tbm_rig_ros.model import (BEARING_32006X, BEARING_STEEL, HeatParameters, Node, OperatingPoint, RigModel,
                               RigParameters, predict_steady)
from tbm_rig_ros.model.press_fit import thermal_fit_change_m
from tbm_rig_ros.model.heat import heat_by_node, heat_sources
from tbm_rig_ros.model.rig import steady_temperatures_c
from tbm_rig_ros.model.thermal import LinearNetwork, ThermalNetwork, ThermalParameters
from tbm_rig_ros.model.thermal_curves import (temperature_rise_vs_time, temperatures_vs_load,
                                              thermal_displacement_vs_load)
from tbm_rig_ros.model.thermal_displacement import ThermalDisplacementParameters, thermal_displacement

AMBIENT_C = 20.0
LOADS_N = np.full((2, 20), 400.0)
OMEGA_20_RPM = 2.0 * math.pi * 20.0 / 60.0


@pytest.fixture()
def two_nodes() -> dict:
    """Node 0 (C0) heated, linked by g01 to node 1 (C1), which alone loses g1 to ambient."""
    c0, c1, g01, g1 = 50.0, 400.0, 3.0, 2.0
    conductance = np.array([[g01, -g01], [-g01, g01 + g1]])
    network = LinearNetwork(np.array([c0, c1]), conductance, np.array([0.0, g1]))
    return {"network": network, "c": np.array([c0, c1]), "g01": g01, "g1": g1, "q": np.array([10.0, 0.0])}


@pytest.fixture()
def network() -> ThermalNetwork:
    return ThermalNetwork(BEARING_32006X, BEARING_STEEL, ThermalParameters())


@pytest.fixture()
def heat_5000n_w() -> np.ndarray:
    params = HeatParameters()
    return heat_by_node(heat_sources(BEARING_32006X, params, 5000.0, 20.0, 0.240855, LOADS_N), params)


def _two_node_closed_form(case: dict, t_s: float, initial_c: np.ndarray) -> np.ndarray:
    """Sylvester's formula for exp(-A t), A = C^-1 G, with the eigenvalues from the quadratic."""
    c, g01, g1, q = case["c"], case["g01"], case["g1"], case["q"]
    a = np.array([[g01, -g01], [-g01, g01 + g1]]) / c[:, None]
    trace, det = a[0, 0] + a[1, 1], a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]
    root = math.sqrt(trace * trace - 4.0 * det)
    lam1, lam2 = 0.5 * (trace + root), 0.5 * (trace - root)
    eye = np.eye(2)
    phi = (math.exp(-lam1 * t_s) * (a - lam2 * eye) - math.exp(-lam2 * t_s) * (a - lam1 * eye)) / (lam1 - lam2)
    steady = np.array([AMBIENT_C + q[0] / g1 + q[0] / g01, AMBIENT_C + q[0] / g1])
    return steady + phi @ (initial_c - steady)


@pytest.mark.parametrize("t_s", [0.0, 5.0, 60.0, 600.0, 7200.0])
def test_two_node_step_is_the_closed_form(two_nodes, t_s):
    cold = np.full(2, AMBIENT_C)
    stepped = two_nodes["network"].step(cold, two_nodes["q"], AMBIENT_C, round(t_s * 1e9))
    np.testing.assert_allclose(stepped, _two_node_closed_form(two_nodes, t_s, cold), rtol=1e-12)


def test_two_node_modal_response_is_the_closed_form(two_nodes):
    times = np.array([0.0, 30.0, 300.0, 3000.0])
    hot = np.array([80.0, 50.0])
    response = two_nodes["network"].response_c(times, two_nodes["q"], AMBIENT_C, hot)
    expected = np.array([_two_node_closed_form(two_nodes, t, hot) for t in times])
    np.testing.assert_allclose(response, expected, rtol=1e-12)


def test_two_node_steady_state_by_hand(two_nodes):
    # series resistances: node 1 = T_a + q / g1 = 25 C, node 0 = 25 + q / g01 = 28.333 C
    steady = two_nodes["network"].steady_state(two_nodes["q"], AMBIENT_C)
    np.testing.assert_allclose(steady, [20.0 + 5.0 + 10.0 / 3.0, 25.0], rtol=1e-14)


def test_two_node_time_constants_are_the_eigenvalues(two_nodes):
    c, g01, g1 = two_nodes["c"], two_nodes["g01"], two_nodes["g1"]
    trace = g01 / c[0] + (g01 + g1) / c[1]
    det = g01 * g1 / (c[0] * c[1])
    rates = np.array([trace - math.sqrt(trace ** 2 - 4 * det), trace + math.sqrt(trace ** 2 - 4 * det)]) / 2
    np.testing.assert_allclose(two_nodes["network"].time_constants_s(), 1.0 / rates, rtol=1e-12)


def test_cutter_steady_state_equals_long_transient(network, heat_5000n_w):
    cold = np.full(len(Node), AMBIENT_C)
    late = network.step(cold, heat_5000n_w, AMBIENT_C, 10 * 3600 * 10**9)
    np.testing.assert_allclose(late, network.steady_state(heat_5000n_w, AMBIENT_C), rtol=1e-12)


def test_transient_energy_balance(network, heat_5000n_w):
    # heat in = heat stored + heat lost to ambient, over the first 15 minutes (Simpson on a fine grid)
    cold = np.full(len(Node), AMBIENT_C)
    times = np.linspace(0.0, 900.0, 9001)
    temps = network.response_c(times, heat_5000n_w, AMBIENT_C, cold)
    loss_w = (temps - AMBIENT_C) @ network.ambient_conductance_w_per_k
    h = times[1] - times[0]
    lost_j = h / 3.0 * (loss_w[0] + loss_w[-1] + 4 * loss_w[1:-1:2].sum() + 2 * loss_w[2:-1:2].sum())
    stored_j = network.stored_heat_j(temps[-1], AMBIENT_C)
    assert stored_j + lost_j == pytest.approx(heat_5000n_w.sum() * 900.0, rel=1e-9)


def test_cage_is_the_conductance_weighted_mean_of_its_neighbours(network, heat_5000n_w):
    p = ThermalParameters()
    t = network.steady_state(heat_5000n_w, AMBIENT_C)
    weights = {Node.ROLLERS: p.roller_cage_w_per_k, Node.CONE: p.cage_cone_w_per_k, Node.CUP: p.cage_cup_w_per_k}
    mean = sum(g * t[n] for n, g in weights.items()) / sum(weights.values())
    assert t[Node.CAGE] == pytest.approx(mean, rel=1e-12)


def test_heat_scale_scales_the_physical_sources():
    one = heat_sources(BEARING_32006X, HeatParameters(), 5000.0, 20.0, 0.24, LOADS_N)
    two = heat_sources(BEARING_32006X, HeatParameters(heat_scale=2.0), 5000.0, 20.0, 0.24, LOADS_N)
    assert two.total_w == pytest.approx(2.0 * one.total_w, rel=1e-12)


def test_load_independent_torque_heats_the_rollers():
    params = HeatParameters(heat_scale=0.0, load_independent_torque_n_m=10.0)
    sources = heat_sources(BEARING_32006X, params, 8000.0, 20.0, 0.24, LOADS_N)
    q = heat_by_node(sources, params)
    assert q[Node.ROLLERS] == pytest.approx(10.0 * OMEGA_20_RPM, rel=1e-12)
    assert q.sum() == pytest.approx(q[Node.ROLLERS], rel=1e-12)


def test_no_speed_no_heat_even_with_a_load_independent_torque():
    params = HeatParameters(load_independent_torque_n_m=10.0)
    assert heat_sources(BEARING_32006X, params, 8000.0, 0.0, 0.0, LOADS_N).total_w == 0.0


def test_physical_displacement_gives_the_fit_change_formula():
    moves = thermal_displacement(BEARING_32006X, BEARING_STEEL, BEARING_STEEL, ThermalDisplacementParameters(),
                                 12.0, 15.0)
    expected = thermal_fit_change_m(30e-3, BEARING_STEEL, BEARING_STEEL, 12.0, 15.0)
    assert moves.fit_change_m == pytest.approx(expected, rel=1e-12)
    assert moves.shaft_m == pytest.approx(11.5e-6 * 12.0 * 30e-3, rel=1e-12)   # diametral growth


def test_equal_rises_leave_the_physical_fit_unchanged():
    moves = thermal_displacement(BEARING_32006X, BEARING_STEEL, BEARING_STEEL, ThermalDisplacementParameters(),
                                 17.0, 17.0)
    assert moves.fit_change_m == 0.0


def test_levers_scale_the_displacements():
    levers = ThermalDisplacementParameters(shaft_lever_m=0.1, cone_lever_m=0.05)
    moves = thermal_displacement(BEARING_32006X, BEARING_STEEL, BEARING_STEEL, levers, 10.0, 10.0)
    assert (moves.shaft_m, moves.cone_m) == pytest.approx((11.5e-6, 5.75e-6), rel=1e-12)


def test_time_curve_steps_agree_with_the_modal_solution():
    params = RigParameters()
    curves = temperature_rise_vs_time(params, 5000.0, duration_s=600.0, step_s=10.0)
    network = ThermalNetwork(params.geometry, params.material, params.thermal, params.cutter_radius_m)
    heat = steady_temperatures_c(OperatingPoint(radial_load_n=5000.0, speed_rpm=20.0, interference_um=30.0, ambient_temperature_c=AMBIENT_C), params)[2]   # held at its steady value
    exact = network.response_c(curves.t_s, heat, AMBIENT_C, np.full(len(Node), AMBIENT_C))
    for node in Node:
        np.testing.assert_allclose(curves.of(node), exact[:, node], rtol=1e-10)


def test_time_curve_ends_at_the_steady_curve():
    params = RigParameters()
    late = temperature_rise_vs_time(params, 8000.0, duration_s=6 * 3600.0, step_s=600.0)
    steady = temperatures_vs_load(params, [8000.0])
    for node in Node:
        assert late.of(node)[-1] == pytest.approx(steady.of(node)[0], rel=1e-9)
        assert late.of(node)[0] == AMBIENT_C


def test_time_to_steady_is_where_the_roller_covers_95_percent():
    params = RigParameters()
    curves = temperature_rise_vs_time(params, 5000.0, duration_s=3600.0, step_s=1.0)
    final = temperatures_vs_load(params, [5000.0]).roller_c[0]
    progress = (curves.roller_c - AMBIENT_C) / (final - AMBIENT_C)
    k = int(np.searchsorted(curves.t_s, curves.time_to_steady_s))
    assert progress[k - 1] < 0.95 <= progress[k]


def test_rig_model_fit_change_equals_the_displacement_curve():
    params = dataclasses.replace(RigParameters(), thermal_displacement=ThermalDisplacementParameters(0.1, 0.06))
    snapshot = predict_steady(OperatingPoint(radial_load_n=6000.0, speed_rpm=20.0, interference_um=30.0), params, vibration_duration_s=0.0).snapshot
    curve = thermal_displacement_vs_load(params, [6000.0])
    assert snapshot.thermal_fit_change_um == pytest.approx(curve.fit_change_um[0], rel=1e-12)


def test_uniform_temperature_leaves_any_fit_unchanged():
    # levers act on the rise above the ambient; a uniform rise a (ambient - reference) grows at d
    levers = ThermalDisplacementParameters(shaft_lever_m=0.1, cone_lever_m=0.05)
    moves = thermal_displacement(BEARING_32006X, BEARING_STEEL, BEARING_STEEL, levers, -2.0, -2.0, -2.0)
    assert moves.fit_change_m == 0.0
    assert moves.shaft_m == pytest.approx(11.5e-6 * -2.0 * 30e-3, rel=1e-12)


def test_levers_act_on_the_rise_above_the_ambient():
    # shaft 10 K above reference, ambient 2 K below it: u = alpha (d (-2) + lever (10 + 2))
    levers = ThermalDisplacementParameters(shaft_lever_m=0.1, cone_lever_m=0.05)
    moves = thermal_displacement(BEARING_32006X, BEARING_STEEL, BEARING_STEEL, levers, 10.0, 10.0, -2.0)
    assert moves.shaft_m == pytest.approx(11.5e-6 * (30e-3 * -2.0 + 0.1 * 12.0), rel=1e-12)
    assert moves.cone_m == pytest.approx(11.5e-6 * (30e-3 * -2.0 + 0.05 * 12.0), rel=1e-12)


@pytest.mark.parametrize("ambient_c", [15.0, 20.0, 22.0, 30.0])
def test_a_cold_rig_has_no_fit_change_at_any_ambient(ambient_c):
    # issue 12 cause 5: the paper profile gave -0.8 um on a cold rig at 20 C (reference 22 C)
    from tbm_rig_ros.model import profile_parameters
    params = profile_parameters("paper")
    model = RigModel(dataclasses.replace(params, sample_rate_hz=1000.0), initial_temperature_c=ambient_c,
                     vibration=False)
    snapshot = model.step(OperatingPoint(radial_load_n=5000.0, speed_rpm=0.0, interference_um=30.0, ambient_temperature_c=ambient_c), 600.0).snapshot
    assert snapshot.thermal_fit_change_um == pytest.approx(0.0, abs=1e-12)


def test_the_steady_fixed_point_raises_when_it_does_not_settle(monkeypatch: pytest.MonkeyPatch) -> None:
    # One iteration from the ambient cannot settle (the first heat moves every node by kelvins).
    import tbm_rig_ros.model.rig as rig
    from tbm_rig_ros.model.errors import ModelConvergenceError
    monkeypatch.setattr(rig, "STEADY_MAX_ITERATIONS", 1)
    op = OperatingPoint(radial_load_n=5000.0, speed_rpm=20.0, interference_um=30.0)
    with pytest.raises(ModelConvergenceError, match=r"did not settle in 1 iterations: the last moved .* K"):
        steady_temperatures_c(op, RigParameters())

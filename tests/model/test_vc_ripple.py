"""The light vibration model's varying-compliance (VC) amplitude is the pair's displacement ripple.

Under the constant cutter load the hub sits at x_on_line with a roller on the load line and at
x_midway with the roller set turned by pi / Z; the VC displacement amplitude is
A = (x_on_line - x_midway) / 2 and the force on the structure m_hub A omega_VC^2 cos(Z cage).
Oracles here: two solve_pair calls, the roller law summed by hand (bracketed root), and a closed form
for a clearance so wide that one roller (on the line) or two (midway) carry the load.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from tbm_rig_ros.model import BEARING_32006X, ExcitationParameters, OperatingPoint, RigParameters
from tbm_rig_ros.model import rig
from tbm_rig_ros.model.excitation import ExcitationGenerator, ExcitationInput, roller_pass_frequency_hz
from tbm_rig_ros.model.pair import normal_constant, solve_pair
from tbm_rig_ros.model.thermal import Node

PARAMS = RigParameters()
G = BEARING_32006X
Z = G.roller_count
MIDWAY = math.pi / Z


def _x_pair(load_n: float, clearance_m: float, cage_rad: float) -> float:
    return float(solve_pair(G, PARAMS.pair, clearance_m, (load_n, 0.0, 0.0, 0.0, 0.0), cage_rad).displacement[0])


def _x_by_hand(load_n: float, clearance_m: float, cage_rad: float) -> float:
    """Both bearings, load at the pair centre (no axial shift, no tilt): the roller j of each is
    squeezed by cos(a) (x cos psi_j - c / 2) along its normal and carries K_n delta^(10/9); the
    radial components of the 2 Z normal loads sum to the load."""
    a, kn = G.mean_contact_angle_rad, normal_constant(G)
    cos_psi = np.cos(cage_rad + 2.0 * np.pi * np.arange(Z) / Z)

    def residual(x: float) -> float:
        delta = np.maximum(math.cos(a) * (x * cos_psi - 0.5 * clearance_m), 0.0)
        return 2.0 * float(np.sum(kn * delta ** (10.0 / 9.0) * math.cos(a) * cos_psi)) - load_n

    assert clearance_m > 0.0   # with clearance x > c / 2 (no roller loaded below it)
    return brentq(residual, 0.5 * clearance_m, 1e-3, xtol=1e-18, rtol=1e-14)


def _quantised(load_n: float, clearance_m: float) -> tuple[float, float]:
    return (round(load_n / rig.LOAD_QUANTUM_N) * rig.LOAD_QUANTUM_N,
            round(clearance_m / rig.CLEARANCE_QUANTUM_M) * rig.CLEARANCE_QUANTUM_M)


@pytest.mark.parametrize("load_n", [2000.0, 5000.0, 8000.0])
@pytest.mark.parametrize("clearance_m", [9.5e-6, 5.681e-6, 2e-6])
def test_vc_amplitude_is_half_the_displacement_difference(load_n, clearance_m):
    state = rig._pair_load_distribution(PARAMS, load_n, clearance_m)
    load, key = _quantised(load_n, clearance_m)
    expected = 0.5 * (_x_pair(load, key, 0.0) - _x_pair(load, key, MIDWAY))
    assert state.vc_displacement_amplitude_m == pytest.approx(expected, rel=1e-12, abs=1e-18)
    # the roller law summed by hand (a different solver) agrees
    by_hand = 0.5 * (_x_by_hand(load, key, 0.0) - _x_by_hand(load, key, MIDWAY))
    assert state.vc_displacement_amplitude_m == pytest.approx(by_hand, rel=1e-6, abs=1e-15)
    assert abs(state.vc_displacement_amplitude_m) > 1e-9     # nm-scale with clearance


def test_closed_form_one_roller_on_the_line_two_midway():
    # Wide clearance, light load: on the line only roller 0 of each bearing carries,
    #   F = 2 K_n (cos a (x0 - c/2))^(10/9) cos a  ->  x0 = c/2 + (F / (2 K_n cos a))^0.9 / cos a;
    # midway only the two rollers at +-pi/Z:
    #   F = 4 K_n (cos a (x1 cos(pi/Z) - c/2))^(10/9) cos a cos(pi/Z)
    #   ->  x1 = (c/2 + (F / (4 K_n cos a cos(pi/Z)))^0.9 / cos a) / cos(pi/Z).
    load, clearance = 200.0, 100e-6
    a, kn, cm = G.mean_contact_angle_rad, normal_constant(G), math.cos(MIDWAY)
    x0 = 0.5 * clearance + (load / (2 * kn * math.cos(a))) ** 0.9 / math.cos(a)
    x1 = (0.5 * clearance + (load / (4 * kn * math.cos(a) * cm)) ** 0.9 / math.cos(a)) / cm
    assert x0 * math.cos(2 * MIDWAY) < 0.5 * clearance and x1 * math.cos(3 * MIDWAY) < 0.5 * clearance
    state = rig._pair_load_distribution(PARAMS, load, clearance)
    assert state.vc_displacement_amplitude_m == pytest.approx(0.5 * (x0 - x1), rel=1e-9)
    assert state.vc_displacement_amplitude_m < 0.0   # midway the hub sinks further (cos(pi/Z) < 1)


@pytest.mark.parametrize("interference_um", [25.0, 30.0, 35.0])
def test_preloaded_pair_has_no_vc_ripple(interference_um):
    # every roller loaded (20/20): the ripple is round-off, far below a picometre
    op = OperatingPoint(radial_load_n=5000.0, speed_rpm=20.0, interference_um=interference_um)
    state = rig._quasi_static(op, PARAMS, np.full(len(Node), 20.0), 0.0)
    assert state.snapshot.clearance_um < 0.0 and state.snapshot.loaded_rollers == Z
    assert abs(state.excitation.vc_displacement_amplitude_m) < 1e-15


def test_rig_passes_the_pair_amplitude_to_the_excitation():
    op = OperatingPoint(radial_load_n=5000.0, speed_rpm=20.0, interference_um=0.0)
    state = rig._quasi_static(op, PARAMS, np.full(len(Node), 20.0), 0.0)
    load, key = _quantised(5000.0, state.snapshot.clearance_um * 1e-6)
    expected = 0.5 * (_x_pair(load, key, 0.0) - _x_pair(load, key, MIDWAY))
    assert state.excitation.vc_displacement_amplitude_m == pytest.approx(expected, rel=1e-9)


def test_vc_force_is_hub_mass_times_amplitude_times_omega_squared():
    # F_vc = -m_hub x'' with x = A cos(Z cage): m_hub A omega_VC^2 cos(Z cage), +A omega^2 m at t = 0
    amplitude, outer_hz, fs = 15e-9, 20.0 / 60.0, 20000.0
    params = ExcitationParameters(chip_drop_fraction=0.0, crush_rms_fraction=0.0)
    force = ExcitationGenerator(G, params, fs, 0).force_n(
        0, 80000, ExcitationInput(5000.0, 0.24, outer_hz, amplitude))
    omega = 2 * math.pi * roller_pass_frequency_hz(G, outer_hz)
    expected = params.hub_mass_kg * amplitude * omega ** 2
    t = np.arange(force.size) / fs
    np.testing.assert_allclose(force, expected * np.cos(omega * t), rtol=0, atol=1e-9 * expected)


def test_old_tangent_ripple_estimate_overstated_the_ripple_here():
    # What the review found, at 5000 N and 9.5 um clearance (0 um interference, cold): the former
    # estimate F_b / k_mean * 0.5 (k_on_line - k_midway) / k_mean was 3.9 x the displacement ripple.
    load, clearance = 5000.0, 9.5e-6
    on_line = solve_pair(G, PARAMS.pair, clearance, (load, 0.0, 0.0, 0.0, 0.0), 0.0)
    midway = solve_pair(G, PARAMS.pair, clearance, (load, 0.0, 0.0, 0.0, 0.0), MIDWAY)
    k_a, k_b = on_line.bearing_radial_n_per_m[0], midway.bearing_radial_n_per_m[0]
    k_mean = 0.5 * (k_a + k_b)
    old = 0.5 * load / k_mean * 0.5 * (k_a - k_b) / k_mean
    new = rig._pair_load_distribution(PARAMS, load, clearance).vc_displacement_amplitude_m
    assert abs(old / new) == pytest.approx(3.9, abs=0.1)

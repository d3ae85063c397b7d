"""Issue 26, part 7: the cutterhead mode on the rock contact follows the load; the path's phases come
from the geometry seed; the cutter radius is its own number (and the thermal disc ring's)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.signal import welch

from tbm_rig_ros.model.catalogue import BEARING_32006X, BEARING_STEEL
from tbm_rig_ros.model.csm import RockParameters, penetration_for_normal_force
from tbm_rig_ros.model.dynamics.drive import DrivePoint, StructureDrive
from tbm_rig_ros.model.excitation import ExcitationInput
from tbm_rig_ros.model.light_vibration import LightSegment, LightVibration
from tbm_rig_ros.model.parameters import OperatingPoint, RigParameters
from tbm_rig_ros.model.periodic import WAVINESS_TABLE_SIZE, PeriodicForcing, path_error_m, waviness_table_m
from tbm_rig_ros.model.provenance import provenance_of
from tbm_rig_ros.model.structure import RigStructure, default_structure, load_structure_file, write_structure_file
from tbm_rig_ros.model.thermal import Node, ThermalNetwork, ThermalParameters
from tbm_rig_ros.model.vibration import ModeFilter, StructuralMode

FS = 20000.0
MASS_KG = 600.0
PRINTED_SLOPES_N_PER_M = {2000.0: 5.2e7, 5000.0: 8.3e6, 8000.0: 3.2e6}
"""The rock contact's slope under the former 230 mm disc, as the review printed it (2 digits)."""


def _cutterhead_only(rig: RigParameters) -> RigParameters:
    mode = default_structure().mode("cutterhead_frame_x")
    return dataclasses.replace(rig, structure=RigStructure((mode,)), periodic=PeriodicForcing(
        include_ring_runout=False, include_rock_path=False))


def _slope_by_finite_difference(rock: RockParameters, load_n: float) -> float:
    """dFn/dp from the penetrations at F -+ 1 %: not the code's tangent (that differentiates in phi)."""
    step = 0.01 * load_n
    up = penetration_for_normal_force(rock, load_n + step).penetration_m
    down = penetration_for_normal_force(rock, load_n - step).penetration_m
    return 2.0 * step / (up - down)


def _peak_hz(seat: np.ndarray, low_hz: float, high_hz: float) -> float:
    freq, psd = welch(seat, fs=FS, nperseg=int(8 * FS))
    band = (freq >= low_hz) & (freq <= high_hz)
    k = int(np.flatnonzero(band)[np.argmax(psd[band])])
    a, b, c = np.log(psd[k - 1:k + 2])          # parabolic peak on the log PSD
    return float(freq[k] + 0.5 * (a - c) / (a - 2.0 * b + c) * (freq[1] - freq[0]))


def _light_peak_hz(rig: RigParameters, load_n: float, seconds: float = 24.0) -> float:
    model = LightVibration(_cutterhead_only(rig), seed=3)
    op = OperatingPoint(radial_load_n=load_n, speed_rpm=20.0, interference_um=30.0)
    rotation_hz = op.speed_rpm / 60.0
    excitation = ExcitationInput(load_n, 2.0 * math.pi * rotation_hz * rig.cutter_radius_m, rotation_hz)
    count = int(seconds * FS)
    seat, _ = model.segments([LightSegment(op, excitation, 3e8, 0, count)])
    return _peak_hz(seat, 4.0, 80.0)


@pytest.mark.parametrize("load_n", [2000.0, 5000.0, 8000.0])
def test_the_light_model_puts_the_cutterhead_mode_on_the_rock_slope_at_each_load(load_n):
    """Under the former 230 mm disc the mode sits at sqrt(k / 600 kg) / 2 pi of the printed slopes
    (47 / 19 / 12 Hz); under the default 6.5-inch disc at that of the slope by finite differences."""
    former = RigParameters(cutter_radius_m=0.115)
    expected = math.sqrt(PRINTED_SLOPES_N_PER_M[load_n] / MASS_KG) / (2.0 * math.pi)
    assert _light_peak_hz(former, load_n) == pytest.approx(expected, rel=0.04)
    rig = RigParameters()
    expected = math.sqrt(_slope_by_finite_difference(rig.rock, load_n) / MASS_KG) / (2.0 * math.pi)
    assert _light_peak_hz(rig, load_n) == pytest.approx(expected, rel=0.03)


def test_a_light_run_through_load_steps_retunes_the_mode_per_step():
    rig = RigParameters()
    model = LightVibration(_cutterhead_only(rig), seed=3)
    segments, first = [], 0
    for load in (2000.0, 8000.0):
        op = OperatingPoint(radial_load_n=load, speed_rpm=20.0, interference_um=30.0)
        excitation = ExcitationInput(load, 2.0 * math.pi / 3.0 * rig.cutter_radius_m, 1.0 / 3.0)
        segments.append(LightSegment(op, excitation, 3e8, first, int(24 * FS)))
        first += int(24 * FS)
    seat, _ = model.segments(segments)
    for half, load in zip((seat[:first // 2], seat[first // 2 + int(2 * FS):]), (2000.0, 8000.0)):
        expected = math.sqrt(_slope_by_finite_difference(rig.rock, load) / MASS_KG) / (2.0 * math.pi)
        assert _peak_hz(half, 4.0, 80.0) == pytest.approx(expected, rel=0.03)


def _decay_hz(seat: np.ndarray) -> float:
    """The damped frequency from the zero crossings of a free decay."""
    crossings = np.flatnonzero(np.diff(np.signbit(seat[int(0.01 * FS):])))
    return float((len(crossings) - 1) / 2.0 / ((crossings[-1] - crossings[0]) / FS))


def test_the_dynamics_drive_puts_the_cutterhead_mode_on_the_point_s_rock_slope():
    rig = _cutterhead_only(RigParameters())
    zeta = rig.structure.modes[0].damping_ratio
    for k_rock in (3e6, 3e7):
        drive = StructureDrive(rig, FS)
        point = DrivePoint(0.0, 1.0, 0.0, np.empty(0), np.empty(0), k_rock)
        force = np.zeros(int(1.0 * FS))
        force[1] = 1000.0                                        # a kick after the reference sample
        seat, _ = drive(point, force, np.zeros_like(force), np.zeros_like(force), np.zeros_like(force),
                        np.zeros_like(force))
        expected = math.sqrt(k_rock / MASS_KG) / (2.0 * math.pi) * math.sqrt(1.0 - zeta ** 2)
        assert _decay_hz(seat) == pytest.approx(expected, rel=0.01)


def test_retuning_a_mode_carries_its_displacement_and_velocity():
    before, after = StructuralMode(15.0, 0.05, MASS_KG), StructuralMode(40.0, 0.05, MASS_KG)
    t = np.arange(3000) / FS
    force = 1000.0 * np.sin(2.0 * np.pi * 7.0 * t) + 3000.0 * t
    flt = ModeFilter(before, FS)
    first = flt(force[:1500])
    flt.retune(after, float(force[1500]))
    acc = np.concatenate([first, flt(force[1500:])])

    def rhs(time_s, y):
        mode = before if time_s < 1500 / FS else after
        w = mode.omega_rad_per_s
        return [y[1], np.interp(time_s, t, force) / MASS_KG - w * w * y[0] - 2.0 * mode.damping_ratio * w * y[1]]

    sol = solve_ivp(rhs, (0.0, t[-1]), [0.0, 0.0], t_eval=t, rtol=1e-10, atol=1e-14, max_step=2e-4)
    reference = np.array([rhs(time_s, y)[1] for time_s, y in zip(t, sol.y.T)])
    np.testing.assert_allclose(acc, reference, atol=1e-6 * np.abs(reference).max())


def test_the_structure_file_keeps_stiffness_from_and_refuses_a_bad_one(tmp_path):
    structure = default_structure()
    assert [m.name for m in structure.modes if m.follows_rock_contact] == ["cutterhead_frame_x"]
    again = load_structure_file(write_structure_file(structure, tmp_path / "s.yaml"))
    assert again.mode("cutterhead_frame_x").stiffness_from == "rock_contact"
    text = (tmp_path / "s.yaml").read_text(encoding="utf-8").replace("stiffness_from: rock_contact",
                                                                     "stiffness_from: oil_column")
    (tmp_path / "bad.yaml").write_text(text, encoding="utf-8")
    with pytest.raises(ValueError, match="stiffness_from 'oil_column' refused"):
        load_structure_file(tmp_path / "bad.yaml")
    other = structure.at_rock_stiffness(8.3e6)
    assert other.mode("frame_lateral_y") == structure.mode("frame_lateral_y")
    assert structure.at_rock_stiffness(0.0) == structure      # out of contact: the file's frequency


# --- the phases of the geometric errors --------------------------------------------------------------

def _line(signal: np.ndarray, angle: np.ndarray, order: int) -> complex:
    return complex(2.0 * np.mean(signal * np.exp(-1j * order * angle)))


def _turns(count: int = 4096) -> np.ndarray:
    return 2.0 * np.pi * np.arange(count) / count


def test_the_path_phases_are_drawn_per_geometry_seed_uniformly():
    angle = _turns()
    phases = []
    for seed in range(200):
        forcing = PeriodicForcing(geometry_seed=seed, include_rock_path=False)
        error = path_error_m(forcing, angle, angle)
        line = _line(error, angle, 1)
        assert abs(line) == pytest.approx(10e-6, rel=1e-9)    # the amplitude stays the parameter's
        phases.append(np.angle(line))
    phases = np.array(phases)
    assert abs(np.mean(np.exp(1j * phases))) < 0.2            # uniform: no preferred phase (0 was)
    counts = np.histogram(np.mod(phases, 2 * np.pi), bins=4, range=(0, 2 * np.pi))[0]
    assert counts.min() > 25                                   # 50 expected per quarter
    one = PeriodicForcing(geometry_seed=7)
    assert np.array_equal(path_error_m(one, angle, 0.3 * angle), path_error_m(PeriodicForcing(geometry_seed=7),
                                                                               angle, 0.3 * angle))


def test_the_waviness_lobes_have_their_own_phases():
    z = BEARING_32006X.roller_count
    angle = _turns(WAVINESS_TABLE_SIZE)
    lines = {}
    for seed in (1, 2):
        table = waviness_table_m(PeriodicForcing(geometry_seed=seed), z)
        lines[seed] = [_line(table, angle, lobes) for lobes in (z - 1, z + 1)]
        assert all(abs(v) == pytest.approx(0.10e-6, rel=1e-9) for v in lines[seed])
    assert abs(np.angle(lines[1][0] / lines[2][0])) > 0.05      # phases differ between bearings
    assert abs(np.angle(lines[1][0] / lines[1][1])) > 0.05      # and between the two lobe numbers


def test_the_geometric_errors_are_phase_locked_across_chipping_seeds():
    """Two chipping seeds of one bearing: the models' path errors are the same (only the chips differ)."""
    rig = RigParameters()
    op = OperatingPoint(radial_load_n=5000.0, speed_rpm=20.0, interference_um=30.0)
    excitation = ExcitationInput(5000.0, 2.0 * math.pi / 3.0 * rig.cutter_radius_m, 1.0 / 3.0)
    outputs = []
    for seed in (0, 1):
        with_path = LightVibration(dataclasses.replace(rig, seed=seed), seed)(op, excitation, 3e8, 0, 20000)[0]
        plain = LightVibration(dataclasses.replace(rig, periodic=PeriodicForcing(
            include_ring_runout=False, include_rock_path=False)), seed)(op, excitation, 3e8, 0, 20000)[0]
        outputs.append(with_path - plain)
    assert np.abs(outputs[0]).max() > 0.0
    np.testing.assert_allclose(outputs[0], outputs[1], rtol=0, atol=1e-7 * np.abs(outputs[0]).max())


# --- the cutter radius -------------------------------------------------------------------------------

def test_the_cutter_radius_is_not_the_mounting_radius_so_runout_and_rock_path_are_separate_lines():
    rig = RigParameters()
    assert rig.cutter_radius_m != rig.mounting_radius_m
    prov = provenance_of(RigParameters, "cutter_radius_m")
    assert prov.plausible is not None and prov.plausible[0] <= rig.cutter_radius_m <= prov.plausible[1]
    assert rig.rock.cutter_radius_m == rig.cutter_radius_m == RockParameters().cutter_radius_m
    cutter = 2.0 * np.pi * np.arange(400 * 256) / 256          # 400 cutter turns
    head = cutter * rig.cutter_radius_m / rig.mounting_radius_m
    error = path_error_m(rig.periodic, cutter, head) * np.hanning(cutter.size) * 2.0
    forcing = rig.periodic
    assert abs(_line(error, cutter, 1)) == pytest.approx(forcing.ring_runout_um[0] * 1e-6, rel=0.03)
    assert abs(_line(error, head, 1)) == pytest.approx(forcing.rock_path_um[0] * 1e-6, rel=0.03)
    assert abs(_line(error, cutter, 2)) == pytest.approx(forcing.ring_runout_um[1] * 1e-6, rel=0.03)
    assert abs(_line(error, head, 2)) == pytest.approx(forcing.rock_path_um[1] * 1e-6, rel=0.03)


def test_the_thermal_disc_ring_follows_the_cutter_radius():
    params = ThermalParameters()
    c = BEARING_STEEL.specific_heat_j_per_kg_k
    for radius in (0.08255, 0.12):
        ring = 7850.0 * math.pi * (radius ** 2 - 0.05 ** 2) * 0.012     # the steel annulus, by hand
        network = ThermalNetwork(BEARING_32006X, BEARING_STEEL, params, radius)
        assert network.capacity_j_per_k[Node.HUB] == pytest.approx((1.7 + ring) * c, rel=1e-12)
    assert 1.2 < 7850.0 * math.pi * (0.08255 ** 2 - 0.05 ** 2) * 0.012 < 1.35   # the ~1.2 kg ring of the estimate
    default = ThermalNetwork(BEARING_32006X, BEARING_STEEL, params, RigParameters().cutter_radius_m)
    assert np.array_equal(ThermalNetwork(BEARING_32006X, BEARING_STEEL, params).capacity_j_per_k,
                          default.capacity_j_per_k)

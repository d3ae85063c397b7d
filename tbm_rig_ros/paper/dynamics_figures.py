"""`tbm-rig dynamics`: the paper's stability (Fig. 12) and vibration (Fig. 13) analyses on the model.

Fig. 12 runs the transient solver (the per-revolution section: the fast one, over many more
revolutions) with the deterministic forcing (CSM mean force, the bearing's own varying compliance,
waviness and roller scatter, the path's runout; the random chipping is switched off, since a
noise-driven section is a cloud whatever the dynamics). Poincaré sections are taken with two
explicit conventions: once per roller pass and once per revolution of the cutter. The largest
Lyapunov exponent is the bearing subsystem's alone (``model.dynamics.lyapunov``: variational
equations with QR re-orthonormalisation), with its value at half the record beside it
(convergence). The bifurcation diagram runs over speed, and a grid over speed, clearance and load
gives each point's section count and exponent. The class (`motion_class`) is one of
`nonlinear.MotionType`'s four; "chaotic" needs a positive exponent and, where the test can change
the class, the IAAFT surrogate test on hub x (`analysis.surrogates`) to reject linear noise. Fig. 13 runs the fast solver with chipping over
8 seeds (``paper.dynamics_stats``), through the DH5980's nominal band, and reports peak and the
orders as mean ± sd with the base X stated: roller pass and cutter rotation.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.signal

import tbm_rig_ros.analysis.nonlinear as nonlinear
import tbm_rig_ros.analysis.spectra as spectra
import tbm_rig_ros.analysis.surrogates as surrogates
from tbm_rig_ros.analysis.hold_signals import ORDERS, OrderBase
from tbm_rig_ros.analysis.replay import dh5980_band
from tbm_rig_ros.analysis.workers import WorkerPool
from tbm_rig_ros.model import RigParameters
from tbm_rig_ros.model.dynamics import DynamicsConfig, Solver, simulate
from tbm_rig_ros.model.dynamics.lyapunov import LyapunovResult, bearing_lyapunov
from tbm_rig_ros.paper.dynamics_stats import SEEDS, PointStats, point_statistics
from tbm_rig_ros.paper.errors import PaperError
from tbm_rig_ros.paper.plots import Curve, Figure
from tbm_rig_ros.paper.published import (PAPER_FIG12_CLAIM, PAPER_FIG13_3X_MPS2, PAPER_FIG13_PEAK_MPS2,
                                         PAPER_OPTIMUM_INTERFERENCE_UM, PAPER_VIBRATION_LOAD_N,
                                         PAPER_VIBRATION_SPEED_RPM)

FIG12_SPEEDS_RPM = tuple(PAPER_FIG12_CLAIM)
FIG12_LOAD_N, FIG12_INTERFERENCE_UM = PAPER_VIBRATION_LOAD_N, PAPER_OPTIMUM_INTERFERENCE_UM   # not stated for Fig. 12
SECTION_PERIODS, SKIP_PERIODS = 30, 5   # roller passes in a section (transient), periods skipped
REVOLUTIONS = 20                        # revolutions in the per-revolution section (fast solver)
POINT_TOL = 1e-3            # of the trajectory's span, in each coordinate (widened to the section's noise)
SURROGATE_RATE_HZ = 2000.0              # choice: as the speed sweep's (paper.speed_sweep.ROSENSTEIN_RATE_HZ)
SURROGATE_EMBEDDING = (6, 3)            # choice: embedding dim, delay (samples), as the speed sweep's
LYAPUNOV_RECORD_S = 0.5                 # converged to ~1e-4 by 0.5 s (tests/model/dynamics/test_lyapunov.py)
BIFURCATION_SPEEDS_RPM = tuple(np.arange(10.0, 40.01, 2.5))
GRID_SPEEDS_RPM = (10.0, 20.0, 30.0, 40.0)
GRID_CLEARANCES_UM = (-10.0, 0.0, 10.0, 20.0)   # operating clearance: -10 um is about the 30 um fit's preload
GRID_LOADS_N = (2000.0, 8000.0)
GRID_PASSES, GRID_LYAPUNOV_S = 20, 0.1
FIG13_INTERFERENCES_UM = tuple(PAPER_FIG13_PEAK_MPS2)
FIG13_DURATION_S = 20.0


@dataclass(frozen=True)
class StabilityRow:
    speed_rpm: float
    roller_pass_hz: float
    points_per_roller_pass: int
    points_per_revolution: int
    lyapunov_per_s: float
    """The bearing subsystem's largest exponent over ``lyapunov_record_s``."""
    lyapunov_half_record_per_s: float
    lyapunov_record_s: float
    linear_rate_per_s: float
    """The slowest decay of the linearised bearing at its equilibrium (max real part of its eigenvalues)."""
    natural_to_pass_ratio: float
    """Contact natural frequency / roller-pass frequency: clearance chaos needs it near 1-2."""
    verdict: str
    paper_claim: str


@dataclass(frozen=True)
class VibrationRow:
    """Fig. 13 at one interference: seat X (the paper's sensor), mean ± sd over the seeds."""

    interference_um: float
    seeds: int
    peak_mps2: float
    peak_sd_mps2: float
    paper_peak_mps2: float
    peak_inside: bool
    order3_roller_pass_mps2: float
    order3_roller_pass_sd_mps2: float
    order3_roller_pass_is_tone: bool
    """The coherent 3X over the seeds exceeds its noise by ``dynamics_stats.TONE_FACTOR``."""
    order3_roller_pass_coherent_mps2: float
    order3_roller_pass_noise_mps2: float
    """One record's chipping noise at 3X (rms over the seeds), for ``record_s``."""
    record_s: float
    order3_rotation_mps2: float
    order3_rotation_sd_mps2: float
    paper_order3_mps2: float
    order3_inside: bool
    disc_peak_mps2: float
    disc_order3_roller_pass_mps2: float


STILL_SPAN = (1e-12, 1e-9)
"""Motion of the hub below 1 pm and 1 nm/s counts as standing still (a fully preloaded pair has no
roller-pass stiffness variation); points are compared relative to the span or to this floor, so
that rounding noise of a still hub is not read as many points."""


def section_points(result, period_s: float) -> np.ndarray:
    x, v = result.hub_x_m, result.hub_vx
    spans = np.maximum([np.ptp(x), np.ptp(v)], STILL_SPAN)
    xs, vs = nonlinear.poincare_section(result.t_s, x, v, period_s, skip_periods=SKIP_PERIODS)
    return np.column_stack((xs / spans[0], vs / spans[1]))


def _per_revolution_points(config: DynamicsConfig) -> np.ndarray:
    """Once per cutter revolution needs many revolutions: the fast solver (it agrees with the
    transient one in band, tests/model/dynamics) runs REVOLUTIONS + SKIP_PERIODS of them."""
    duration = (REVOLUTIONS + SKIP_PERIODS + 1) / config.rotation_hz
    return section_points(simulate(config, duration, Solver.FAST), 1.0 / config.rotation_hz)


def bearing_exponent(config: DynamicsConfig, record_s: float = LYAPUNOV_RECORD_S) -> LyapunovResult:
    """The bearing subsystem's Lyapunov exponents under the config's (deterministic) forcing."""
    return bearing_lyapunov(config, record_s, n_exponents=1)


def stability(rig: RigParameters, speeds=FIG12_SPEEDS_RPM) -> tuple[list[StabilityRow], list[Figure]]:
    rows, figures = [], []
    for speed in speeds:
        row, result, by_pass = deterministic_stability(rig, FIG12_LOAD_N, speed, FIG12_INTERFERENCE_UM,
                                                       Solver.TRANSIENT_FIXED)
        rows.append(row)
        figures.append(_phase_figure(speed, result, by_pass))
    return rows, figures


def roller_pass_section(config: DynamicsConfig, solver: Solver, failure: str,
                        passes: int = SECTION_PERIODS):
    """The simulation over ``passes`` roller passes after the skipped ones, and its Poincaré section
    once per roller pass; a failed solver is a PaperError starting with ``failure``."""
    result = simulate(config, (passes + SKIP_PERIODS + 1) / config.roller_pass_hz, solver)
    if not result.success:
        raise PaperError(f"{failure}: the solver failed: {result.message}")
    return result, section_points(result, 1.0 / result.roller_pass_hz)


def motion_class(section: np.ndarray, lyapunov_per_s: float, series: np.ndarray | None = None) -> tuple[str, int]:
    """The motion class from a section (in units of the trajectory's span) and the largest exponent,
    and the section's distinct points beyond its noise (`nonlinear.point_tolerance`). `series`
    (`surrogate_series`) is the IAAFT test's input, run only where it can change the class: a
    positive exponent (chaos needs the test to reject) or a section cloud (noise if it does not)."""
    needed = series is not None and (lyapunov_per_s > nonlinear.LYAPUNOV_TOL_PER_S
                                     or nonlinear.is_cloud(section, scale=1.0))
    rejects = surrogates.surrogate_test(series, *SURROGATE_EMBEDDING).rejects if needed else None
    tol = nonlinear.point_tolerance(section, point_tol=POINT_TOL, scale=1.0)
    return (nonlinear.classify_motion(section, lyapunov_per_s, point_tol=POINT_TOL, scale=1.0,
                                      surrogate_rejects=rejects).value,
            nonlinear.count_distinct_points(section, tol))


def surrogate_series(result) -> np.ndarray:
    """Hub x of a simulation at ~`SURROGATE_RATE_HZ`, at most `surrogates.MAX_SAMPLES` of it."""
    fs = 1.0 / float(result.t_s[1] - result.t_s[0])
    factor = max(1, int(round(fs / SURROGATE_RATE_HZ)))
    x = scipy.signal.decimate(result.hub_x_m, factor) if factor > 1 else np.asarray(result.hub_x_m)
    return x[: surrogates.MAX_SAMPLES]


def deterministic_stability(rig: RigParameters, load_n: float, speed_rpm: float, interference_um: float,
                            solver: Solver = Solver.TRANSIENT_FIXED, per_revolution: bool = True):
    """Poincaré points, the bearing subsystem's exponent and the motion class of the model under
    deterministic forcing (no rock chipping) at one operating point: (StabilityRow, the simulation,
    its section points). ``per_revolution=False`` skips the (slow) once-per-revolution section: its
    count is then 0."""
    config = DynamicsConfig(load_n, speed_rpm, interference_um, rig=rig, include_chipping=False)
    result, by_pass = roller_pass_section(config, solver, f"Fig. 12, {speed_rpm:g} rpm")
    by_rev = _per_revolution_points(config) if per_revolution else None
    lyap = bearing_exponent(config)
    verdict, points = motion_class(by_pass, lyap.largest_per_s, surrogate_series(result))
    row = StabilityRow(speed_rpm, result.roller_pass_hz, points,
                       0 if by_rev is None else nonlinear.count_distinct_points(by_rev, POINT_TOL),
                       lyap.largest_per_s, lyap.largest_at_half_per_s, lyap.record_s, lyap.linear_rate_per_s,
                       lyap.contact_natural_frequency_hz / result.roller_pass_hz, verdict,
                       PAPER_FIG12_CLAIM.get(speed_rpm, ""))
    return row, result, by_pass


@dataclass(frozen=True)
class GridPoint:
    """One point of the bifurcation grid: section points per roller pass and the bearing exponent."""

    load_n: float
    clearance_um: float
    speed_rpm: float
    points_per_roller_pass: int
    lyapunov_per_s: float
    verdict: str


def bifurcation_grid(rig: RigParameters, speeds=GRID_SPEEDS_RPM, clearances_um=GRID_CLEARANCES_UM,
                     loads_n=GRID_LOADS_N) -> list[GridPoint]:
    """Motion class over speed, operating clearance and load (fast solver, deterministic forcing)."""
    points = []
    for load in loads_n:
        for clearance in clearances_um:
            for speed in speeds:
                config = DynamicsConfig(load, speed, FIG12_INTERFERENCE_UM, rig=rig, clearance_m=clearance * 1e-6,
                                        include_chipping=False)
                result, section = roller_pass_section(config, Solver.FAST, f"bifurcation grid, {load:g} N, "
                                                      f"{clearance:g} µm, {speed:g} rpm", GRID_PASSES)
                lyap = bearing_exponent(config, GRID_LYAPUNOV_S).largest_per_s
                verdict, count = motion_class(section, lyap, surrogate_series(result))
                points.append(GridPoint(load, clearance, speed, count, lyap, verdict))
    return points


def bifurcation(rig: RigParameters) -> tuple[list[tuple[float, np.ndarray]], Figure]:
    """Hub x at each roller pass (fast solver, deterministic forcing) against cutter speed."""
    def section_x(speed: float) -> np.ndarray:
        config = DynamicsConfig(FIG12_LOAD_N, speed, FIG12_INTERFERENCE_UM, rig=rig, include_chipping=False)
        result = simulate(config, (SECTION_PERIODS + SKIP_PERIODS + 1) / config.roller_pass_hz, Solver.FAST)
        xs, _ = nonlinear.poincare_section(result.t_s, result.hub_x_m, result.hub_vx,
                                           1.0 / result.roller_pass_hz, skip_periods=SKIP_PERIODS)
        return xs * 1e6
    points = nonlinear.bifurcation_points(BIFURCATION_SPEEDS_RPM, section_x)
    curve = Curve("hub x at each roller pass", np.concatenate([np.full(p.size, s) for s, p in points]),
                  np.concatenate([p for _, p in points]), ".")
    title = f"Bifurcation diagram over speed, {FIG12_LOAD_N:.0f} N, {FIG12_INTERFERENCE_UM:.0f} µm"
    return points, Figure("fig12_bifurcation", title, "cutter speed (rpm)", "hub x (µm)", (curve,), csv=False)


def _phase_figure(speed: float, result, by_pass: np.ndarray) -> Figure:
    start = int(SKIP_PERIODS / result.roller_pass_hz * result.sample_rate_hz)
    x_um, v_mm = result.hub_x_m[start:] * 1e6, result.hub_vx[start:] * 1e3
    sx, sv = np.ptp(result.hub_x_m) * 1e6 or 1.0, np.ptp(result.hub_vx) * 1e3 or 1.0
    title = f"Fig. 12: hub phase trajectory, {speed:.0f} rpm, {FIG12_LOAD_N:.0f} N"
    return Figure(f"fig12_phase_{speed:.0f}rpm", title, "hub x (µm)", "hub vx (mm/s)",
                  (Curve("trajectory", x_um, v_mm, "-"),
                   Curve("Poincaré, per roller pass", by_pass[:, 0] * sx, by_pass[:, 1] * sv, "o")), csv=False)


def vibration(rig: RigParameters, seeds: tuple[int, ...] = SEEDS, duration_s: float = FIG13_DURATION_S,
              workers: int | WorkerPool = 1, prefix: str = ""
              ) -> tuple[list[VibrationRow], list[Figure], dict[float, PointStats]]:
    """Fig. 13 per interference over the seeds; figures (names start with ``prefix``) of the first
    seed's time signal and spectra (X and Y)."""
    rows, stats, spectra_curves, time_curves = [], {}, [], []
    for um in FIG13_INTERFERENCES_UM:
        config = DynamicsConfig(PAPER_VIBRATION_LOAD_N, PAPER_VIBRATION_SPEED_RPM, um, rig=rig)
        result = simulate(config, duration_s, Solver.FAST, seed=seeds[0])
        if not result.success:
            raise PaperError(f"Fig. 13, {um:g} µm: the solver failed: {result.message}")
        point = point_statistics(rig, PAPER_VIBRATION_LOAD_N, PAPER_VIBRATION_SPEED_RPM, um, seeds, duration_s,
                                 workers)
        stats[um] = point
        rows.append(_vibration_row(um, point))
        fs = result.sample_rate_hz
        for name, signal in (("seat X", result.seat_x_mps2), ("disc Y", result.disc_y_mps2)):
            steady = dh5980_band(signal, fs, fs)[int(2.0 * fs):]
            spec = spectra.amplitude_spectrum(steady, fs)
            keep = spec.freq_hz <= 60.0
            spectra_curves.append(Curve(f"{name}, {um:.0f} µm", spec.freq_hz[keep], spec.amplitude[keep]))
            if name == "seat X":
                times = np.arange(int(2.0 * fs)) / fs
                time_curves.append(Curve(f"{um:.0f} µm", times, steady[:times.size]))
    case = f"{PAPER_VIBRATION_LOAD_N:.0f} N, {PAPER_VIBRATION_SPEED_RPM:.0f} rpm"
    x_hz = OrderBase.ROLLER_PASS.frequency_hz(PAPER_VIBRATION_SPEED_RPM)
    figures = [Figure(f"{prefix}fig13_time", f"Fig. 13a: seat X acceleration (DH5980 band), {case}, seed {seeds[0]}",
                      "time (s)", "acceleration (m/s²)", tuple(time_curves)),
               Figure(f"{prefix}fig13_spectrum", f"Fig. 13b: amplitude spectra, seat X and disc Y (X = roller pass "
                      f"{x_hz:.3f} Hz: orders at {', '.join(f'{k * x_hz:.1f}' for k in ORDERS)} Hz)",
                      "frequency (Hz)", "amplitude (m/s²)", tuple(spectra_curves))]
    return rows, figures, stats


def _vibration_row(um: float, point: PointStats) -> VibrationRow:
    seat, disc = point.sensors["seat_x"], point.sensors["disc_y"]
    i3 = ORDERS.index(3)
    by_pass, by_rot = seat.orders_mps2[OrderBase.ROLLER_PASS][i3], seat.orders_mps2[OrderBase.ROTATION][i3]
    coherent = seat.coherent_mps2[OrderBase.ROLLER_PASS][i3]
    return VibrationRow(um, len(point.seeds), seat.peak_mps2.mean, seat.peak_mps2.sd, PAPER_FIG13_PEAK_MPS2[um],
                        seat.peak_mps2.contains(PAPER_FIG13_PEAK_MPS2[um]), by_pass.mean, by_pass.sd,
                        seat.is_tone(OrderBase.ROLLER_PASS, 3), coherent.coherent_mps2, coherent.noise_mps2,
                        seat.record_s, by_rot.mean, by_rot.sd, PAPER_FIG13_3X_MPS2[um],
                        by_pass.contains(PAPER_FIG13_3X_MPS2[um]), disc.peak_mps2.mean,
                        disc.orders_mps2[OrderBase.ROLLER_PASS][i3].mean)

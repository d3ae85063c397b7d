"""The speed sweep (paper Fig. 12, Section 3.3) from MEASURED data, beside the model and the paper.

The paper reads phase trajectories and Poincaré sections of its simulation (periodic at 10, 20 and
40 rpm, chaotic at 30 rpm). Here the same tools run on the recorded acceleration: the phase plane
is (a, da/dt) of the filtered seat-X signal (the rig measures acceleration, not displacement), the
section is stroboscopic once per roller pass, the largest Lyapunov exponent is Rosenstein's on the
signal decimated to `ROSENSTEIN_RATE_HZ`, and `nonlinear.classify_motion` gives one of four
classes: periodic, quasi-periodic, chaotic, indistinguishable from noise. The model column is the
replayed model through the same pipeline. A noise-driven signal (rock chipping, sensor noise)
gives positive Rosenstein exponents whatever the underlying dynamics, so "chaotic" also needs the
IAAFT surrogate test (`analysis.surrogates`: 19 surrogates of the decimated series, at most
`SURROGATE_SAMPLES` of it, nonlinear prediction error, 95 % one-sided) to reject linear Gaussian
noise; a section cloud the test cannot tell from its surrogates is "indistinguishable from noise".
Poincaré points count as distinct only beyond the section's noise (`nonlinear.point_tolerance`).
The test runs only where it can change the class (`motion_of`), ~0.3-0.5 s per signal."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.signal

import tbm_rig_ros.analysis.nonlinear as nonlinear
import tbm_rig_ros.analysis.surrogates as surrogates
from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.hold_signals import HoldSignal, OrderBase
from tbm_rig_ros.analysis.holds import Hold
from tbm_rig_ros.paper.published import PAPER_FIG12_ATTRACTORS, PAPER_FIG12_CLAIM
from tbm_rig_ros.paper.rows import PaperRow
from tbm_rig_ros.paper.plots import Curve, Figure

ROSENSTEIN_RATE_HZ = 2000.0
ROSENSTEIN_S = 4.0
EMBEDDING_DIM, DELAY_SAMPLES, THEILER_SAMPLES, FIT_SAMPLES = 6, 3, 50, 20
SKIP_PERIODS = 1                          # the first roller pass: one-sided derivative at the start
TRAJECTORY_PASSES = 3                     # roller passes of the phase trajectory drawn in the figure
SURROGATE_SEED = 0                        # choice: the IAAFT surrogates' seed (reproducible report)
SURROGATE_SAMPLES = 4096                  # choice: the test's stretch, ~2 s at ROSENSTEIN_RATE_HZ (runtime)


@dataclass(frozen=True)
class Stability:
    motion: str
    lyapunov_per_s: float | None
    section_points: int
    section: np.ndarray          # (n, 2) per roller pass: a, da/dt
    trajectory: np.ndarray       # (n, 2): a, da/dt over the first TRAJECTORY_PASSES
    surrogate: surrogates.SurrogateTest | None = None   # None: not needed (see `motion_of`) or too short
    point_tol: float = nonlinear.REL_POINT_TOL           # of the trajectory's span, as used for the count


def stability_of(signal: HoldSignal, speed_rpm: float) -> Stability:
    x = signal.samples_mps2
    fs = signal.sample_rate_hz
    a, dadt = nonlinear.phase_trajectory(x, fs)
    t = np.arange(x.size) / fs
    period = 1.0 / OrderBase.ROLLER_PASS.frequency_hz(speed_rpm)
    xs, vs = nonlinear.poincare_section(t, a, dadt, period, skip_periods=SKIP_PERIODS)
    span = np.array([np.ptp(a), np.ptp(dadt)])   # the section in units of the trajectory's span
    span[span == 0] = 1.0
    section = np.column_stack((xs, vs))
    y = _decimated(x, fs)
    lyap = _rosenstein(y, fs / max(1, int(round(fs / ROSENSTEIN_RATE_HZ))))
    n = min(a.size, int(fs / OrderBase.ROLLER_PASS.frequency_hz(speed_rpm)) * TRAJECTORY_PASSES)
    trajectory = np.column_stack((a[:n], dadt[:n]))
    if not len(section):
        return Stability("—", lyap, 0, section, trajectory)
    motion, test, tol = motion_of(section / span, lyap, y)
    count = nonlinear.count_distinct_points(section / span, tol)
    return Stability(motion, lyap, count, section, trajectory, test, tol)


def motion_of(section: np.ndarray, lyap: float | None, y: np.ndarray) -> tuple[str, surrogates.SurrogateTest | None, float]:
    """(class, surrogate test, distinct-point tolerance) of a section in units of the trajectory's
    span. The IAAFT test on the decimated series `y` runs only when it can change the class: a
    positive exponent (chaos needs the test to reject) or a cloud (noise if it does not)."""
    lam = 0.0 if lyap is None else lyap
    needed = lam > nonlinear.LYAPUNOV_TOL_PER_S or nonlinear.is_cloud(section, scale=1.0)
    test = _surrogate_test(y) if needed else None
    motion = nonlinear.classify_motion(section, lam, point_tol=nonlinear.REL_POINT_TOL, scale=1.0,
                                       surrogate_rejects=None if test is None else test.rejects).value
    if lyap is None:
        motion += " (by section only)"
    return motion, test, nonlinear.point_tolerance(section, point_tol=nonlinear.REL_POINT_TOL, scale=1.0)


def _decimated(x: np.ndarray, fs: float) -> np.ndarray:
    """The signal at ~`ROSENSTEIN_RATE_HZ`, its first `ROSENSTEIN_S`: what the exponent and the
    surrogate test see."""
    factor = max(1, int(round(fs / ROSENSTEIN_RATE_HZ)))
    y = scipy.signal.decimate(x, factor) if factor > 1 else x
    return y[: int(ROSENSTEIN_S * fs / factor)]


def _rosenstein(y: np.ndarray, rate_hz: float) -> float | None:
    try:
        return nonlinear.largest_lyapunov_rosenstein(y, rate_hz, EMBEDDING_DIM, DELAY_SAMPLES,
                                                     THEILER_SAMPLES, FIT_SAMPLES)
    except AnalysisError:
        return None   # too short or exactly repeating


def _surrogate_test(y: np.ndarray) -> surrogates.SurrogateTest | None:
    try:
        return surrogates.surrogate_test(y, EMBEDDING_DIM, DELAY_SAMPLES, seed=SURROGATE_SEED,
                                         max_samples=SURROGATE_SAMPLES)
    except AnalysisError:
        return None   # too short or constant: classified as without the test


def stability_rows(bag: str, hold: Hold, topic: str, measured: Stability, model: Stability) -> list[PaperRow]:
    claim = PAPER_FIG12_CLAIM.get(round(hold.speed_rpm))
    common = dict(section="stability", bag=bag, operating_point=hold.label, model_variant="model")
    return [
        PaperRow(figure="Fig. 12", quantity=f"{topic} motion class", unit="", measured=measured.motion,
                 model=model.motion, paper=claim, paper_ref="Fig. 12 / Sec. 3.3, paper's simulation" if claim else "",
                 **common),
        PaperRow(figure="Fig. 12", quantity=f"{topic} largest Lyapunov exponent (Rosenstein)", unit="1/s",
                 measured=measured.lyapunov_per_s, model=model.lyapunov_per_s,
                 note=f"{ROSENSTEIN_S:g} s at {ROSENSTEIN_RATE_HZ:g} Hz, m={EMBEDDING_DIM}, τ={DELAY_SAMPLES}, "
                      f"Theiler {THEILER_SAMPLES}, fit k<{FIT_SAMPLES}", **common),
        PaperRow(figure="Fig. 12", quantity=f"{topic} distinct Poincaré points per roller pass", unit="",
                 measured=float(measured.section_points), model=float(model.section_points),
                 paper=PAPER_FIG12_ATTRACTORS.get(round(hold.speed_rpm)),
                 paper_ref=f"Sec. 3.3: {PAPER_FIG12_ATTRACTORS[round(hold.speed_rpm)]} periodic attractors "
                           "(section convention not stated)" if round(hold.speed_rpm) in PAPER_FIG12_ATTRACTORS else "",
                 note=f"of {len(measured.section)} sections; tolerance {measured.point_tol:.3g} of the span "
                      f"(model {model.point_tol:.3g}): {nonlinear.REL_POINT_TOL:g}, or {nonlinear.NOISE_TOL_SIGMAS:g} σ "
                      "of the section's noise when that is small", **common),
        PaperRow(figure="Fig. 12", quantity=f"{topic} nonlinear prediction error (IAAFT surrogate test)", unit="",
                 measured=_error(measured), model=_error(model),
                 note=f"measured: {_test_note(measured)}; model: {_test_note(model)}", **common),
    ]


def _error(stability: Stability) -> float | None:
    return None if stability.surrogate is None else stability.surrogate.statistic


def _test_note(stability: Stability) -> str:
    test = stability.surrogate
    if test is None:
        return "not run (the class does not depend on it)"
    return (f"{len(test.surrogate_statistics)} IAAFT surrogates, smallest error {min(test.surrogate_statistics):.3f}, "
            f"{test.samples} samples: {'rejects' if test.rejects else 'does not reject'} linear Gaussian noise (95 %)")


def stability_row(rig, load_n: float, speed_rpm: float, interference_um: float):
    """The model's `StabilityRow` under deterministic forcing (no chipping, fast solver, no
    once-per-revolution section) at one operating point."""
    from tbm_rig_ros.paper.dynamics_figures import deterministic_stability
    from tbm_rig_ros.model.dynamics import Solver
    return deterministic_stability(rig, load_n, speed_rpm, interference_um, Solver.FAST, per_revolution=False)[0]


def deterministic_rows(bag: str, hold: Hold, rig, row=None) -> list[PaperRow]:
    """The model under deterministic forcing (no chipping, fast solver) at the hold's operating
    point: the classification the paper's Fig. 12 makes of its own simulation. ``row``: that
    `StabilityRow` if already computed (`paper.model_sections`), else computed here from ``rig``."""
    if row is None:
        row = stability_row(rig, hold.radial_load_n, hold.speed_rpm, hold.interference_um)
    claim = PAPER_FIG12_CLAIM.get(round(hold.speed_rpm))
    common = dict(section="stability", bag=bag, operating_point=hold.label, measured=None,
                  model_variant="model, deterministic forcing (no rock chipping), fast solver")
    return [
        PaperRow(figure="Fig. 12", quantity="motion class of the deterministic model", unit="",
                 model=row.verdict, paper=claim, paper_ref="Fig. 12 / Sec. 3.3, paper's simulation" if claim else "",
                 note=f"{row.points_per_roller_pass} distinct point(s) per roller pass", **common),
        PaperRow(figure="Fig. 12", quantity="largest Lyapunov exponent of the bearing subsystem (deterministic model)",
                 unit="1/s", model=float(row.lyapunov_per_s),
                 note=f"variational equations with QR over {row.lyapunov_record_s:g} s: "
                      f"{row.lyapunov_half_record_per_s:.2f} /s at half the record; the linearised bearing's slowest "
                      f"decay {row.linear_rate_per_s:.2f} /s; f_n / f_pass = {row.natural_to_pass_ratio:.0f}", **common),
    ]


def phase_figure(hold: Hold, topic: str, measured: Stability, model: Stability, note: str = "") -> Figure:
    """`note`: appended to the title (e.g. that a long hold was analysed on its leading part)."""
    a, dadt = measured.trajectory[:, 0], measured.trajectory[:, 1]
    return Figure(f"fig12_phase_{hold.speed_rpm:.0f}rpm",
                  f"Fig. 12 analogue (measured {topic}), {hold.label}: phase plane (a, da/dt){note}",
                  "acceleration (m/s²)", "da/dt (m/s³)",
                  (Curve(f"measured trajectory, {TRAJECTORY_PASSES} roller passes", a, dadt, "-"),
                   Curve("measured Poincaré, per roller pass", measured.section[:, 0], measured.section[:, 1], "o"),
                   Curve("model Poincaré, per roller pass", model.section[:, 0], model.section[:, 1], "x")),
                  csv=False)

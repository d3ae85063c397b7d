"""The vibration test (paper Section 4, Figs 13 and 17): peak and order amplitudes per interference.

Each vibration hold (5000 N, 20 rpm in the paper) of each accelerometer is compared with two model
replays of the same PLC history: with thermal displacement and the installed interference fit, and
without both. The paper's Fig. 13 numbers are its SIMULATION; its Fig. 17 gives simulation without,
simulation with and experiment at 3X, and "max error 7.08 %" = (0.484 − 0.452)/0.452, the paper's
way of computing an error. Fig. 17's interference is not stated (its 0.452 equals Fig. 13's 30 µm).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tbm_rig_ros.analysis.hold_signals import ORDERS, OrderBase
from tbm_rig_ros.analysis.holds import Hold
from tbm_rig_ros.paper.hold_results import HoldResult, cut_note
from tbm_rig_ros.paper.published import (PAPER_FIG13_3X_MPS2, PAPER_FIG13_PEAK_MPS2, PAPER_FIG17_3X_EXPERIMENT_MPS2,
                                         PAPER_FIG17_3X_WITH_MPS2, PAPER_FIG17_3X_WITHOUT_MPS2, PAPER_MAX_ERROR_PCT,
                                         PAPER_OPTIMUM_INTERFERENCE_UM, PAPER_VIBRATION_LOAD_N,
                                         PAPER_VIBRATION_SPEED_RPM)
from tbm_rig_ros.paper.rows import PaperRow
from tbm_rig_ros.paper.plots import Curve, Figure
from tbm_rig_ros.analysis.replay import AS_RECORDED, WITHOUT_FIT_AND_THERMAL

FIG17_EXPERIMENT = f"experiment {PAPER_FIG17_3X_EXPERIMENT_MPS2:g}"
VARIANT_NAMES = {AS_RECORDED.label: "with thermal displacement and interference fit",
                 WITHOUT_FIT_AND_THERMAL.label: "without thermal displacement and interference fit"}


@dataclass(frozen=True)
class VibrationCase:
    bag: str
    hold: Hold
    topic: str
    mount: str
    measured: HoldResult
    model: dict[str, HoldResult]       # replay variant label -> result

    def results(self) -> list[HoldResult]:
        return [self.measured, *self.model.values()]


def is_paper_point(hold: Hold) -> bool:
    return (abs(hold.radial_load_n - PAPER_VIBRATION_LOAD_N) < 1.0
            and abs(hold.speed_rpm - PAPER_VIBRATION_SPEED_RPM) < 0.5)


def _paper_value(table: dict[float, float], hold: Hold) -> float | None:
    return table.get(round(hold.interference_um)) if is_paper_point(hold) else None


def case_rows(case: VibrationCase, bases: tuple[OrderBase, ...], section: str = "vibration") -> list[PaperRow]:
    rows = []
    for label, model in case.model.items():
        with_fit = label == AS_RECORDED.label
        common = dict(section=section, bag=case.bag, operating_point=case.hold.label,
                      model_variant=VARIANT_NAMES[label])
        paper = _paper_value(PAPER_FIG13_PEAK_MPS2, case.hold) if with_fit else None
        rows.append(PaperRow(figure="Fig. 13a", quantity=f"{case.topic} peak (filtered)", unit="m/s²",
                             measured=case.measured.peak, model=model.peak, paper=paper,
                             paper_ref="Fig. 13a, paper's simulation" if paper is not None else "",
                             note=_lost_note(case.measured), **common))
        rows.append(PaperRow(figure="—", quantity=f"{case.topic} RMS (filtered)", unit="m/s²",
                             measured=case.measured.rms, model=model.rms, **common))
        rows += _order_rows(case, model, label, bases, common)
    return rows


def _order_rows(case: VibrationCase, model: HoldResult, label: str, bases, common) -> list[PaperRow]:
    rows = []
    for base in bases:
        meas, pred = case.measured.orders.get(base), model.orders.get(base)
        if meas is None or pred is None:
            continue
        f1 = base.frequency_hz(case.hold.speed_rpm)
        for k, m, p in zip(ORDERS, meas, pred):
            paper, ref = _order_paper(case.hold, label, k)
            rows.append(PaperRow(figure="Fig. 17b" if k == 3 else "Fig. 13b",
                                 quantity=f"{case.topic} {k}X, X = {base.value} {f1:.4g} Hz", unit="m/s²",
                                 measured=float(m), model=float(p), paper=paper, paper_ref=ref, **common))
    return rows


def _order_paper(hold: Hold, label: str, order: int) -> tuple[float | None, str]:
    if order != 3 or not is_paper_point(hold):
        return None, ""
    if label == AS_RECORDED.label and round(hold.interference_um) in PAPER_FIG13_3X_MPS2:
        return (PAPER_FIG13_3X_MPS2[round(hold.interference_um)],
                f"Fig. 13b simulation at this interference; Fig. 17b simulation with: {PAPER_FIG17_3X_WITH_MPS2:g}, "
                f"{FIG17_EXPERIMENT}")
    if label == WITHOUT_FIT_AND_THERMAL.label:
        return (PAPER_FIG17_3X_WITHOUT_MPS2,
                f"Fig. 17b simulation without (interference not stated); {FIG17_EXPERIMENT}")
    return None, ""


def _lost_note(signal: HoldResult) -> str:
    return f"{signal.lost_blocks} lost blocks in the window (blocks concatenated)" if signal.lost_blocks else ""


def max_error_row(rows: list[PaperRow]) -> PaperRow | None:
    """The paper's 7.08 % beside this report's largest |(measured − model without)/model without| at 3X."""
    errors = [r.error_paper_pct for r in rows if r.figure == "Fig. 17b" and r.error_paper_pct is not None
              and r.model_variant == VARIANT_NAMES[WITHOUT_FIT_AND_THERMAL.label]]
    if not errors:
        return None
    worst = max(errors, key=abs)
    return PaperRow("vibration", "Sec. 4", "max |error| at 3X, paper's way, vs model without", "%", "all vibration holds",
                    "", None, None, VARIANT_NAMES[WITHOUT_FIT_AND_THERMAL.label], PAPER_MAX_ERROR_PCT,
                    f"Sec. 4: ({PAPER_FIG17_3X_EXPERIMENT_MPS2:g} − {PAPER_FIG17_3X_WITHOUT_MPS2:g})/"
                    f"{PAPER_FIG17_3X_WITHOUT_MPS2:g}", "statistic = the largest of this report's 3X rows (all bases)",
                    worst)


def figures(cases: list[VibrationCase]) -> list[Figure]:
    if not cases:
        return []
    return [_peak_figure(cases), _spectrum_figure(cases), _fig17_time(cases)]


def _peak_figure(cases: list[VibrationCase]) -> Figure:
    """Peak per hold, one series per sensor (seat X squares/triangles, disc Y diamonds/crosses)."""
    curves = []
    for topic, (meas_marker, model_marker) in zip(sorted({c.topic for c in cases}), (("s", "^"), ("D", "x"))):
        mine = [c for c in cases if c.topic == topic]
        sensor = topic.split("/")[-2]
        curves.append(Curve(f"measured {sensor}", np.array([c.hold.interference_um for c in mine]),
                            np.array([c.measured.peak for c in mine]), meas_marker))
        for label in VARIANT_NAMES:
            with_label = [c for c in mine if label in c.model]
            if with_label:
                curves.append(Curve(f"model {VARIANT_NAMES[label]} {sensor}",
                                    np.array([c.hold.interference_um for c in with_label]),
                                    np.array([c.model[label].peak for c in with_label]),
                                    model_marker))
    paper = (Curve("paper (simulation), Fig. 13a", np.array(sorted(PAPER_FIG13_PEAK_MPS2)),
                   np.array([PAPER_FIG13_PEAK_MPS2[k] for k in sorted(PAPER_FIG13_PEAK_MPS2)]), "o"),)
    return Figure("fig13_peak_vs_interference", "Fig. 13a analogue: peak acceleration (filtered) per hold",
                  "interference (µm)", "peak acceleration (m/s²)", tuple(curves), paper, csv=False)


def _spectrum_figure(cases: list[VibrationCase]) -> Figure:
    curves = []
    for c in cases:
        for name, sig in (("measured", c.measured), ("model", c.model.get(AS_RECORDED.label))):
            if sig is None:
                continue
            curves.append(Curve(f"{name} {c.topic.split('/')[-2]} {c.hold.interference_um:.0f} µm",
                                sig.spectrum.freq_hz, sig.spectrum.amplitude, "-" if name == "measured" else "--"))
    note = cut_note([r for c in cases for r in c.results()])
    return Figure("fig13_spectrum", f"Fig. 13b analogue: amplitude spectra 0–60 Hz (filtered){note}", "frequency (Hz)",
                  "amplitude (m/s²)", tuple(curves), csv=False)


def _fig17_time(cases: list[VibrationCase]) -> Figure:
    case = min(cases, key=lambda c: abs(c.hold.interference_um - PAPER_OPTIMUM_INTERFERENCE_UM))
    n = case.measured.head_mps2.size
    t = np.arange(n) / case.measured.sample_rate_hz
    curves = [Curve("experiment (measured)", t, case.measured.head_mps2)]
    for label, sig in case.model.items():
        m = min(n, sig.head_mps2.size)
        curves.append(Curve(f"model {VARIANT_NAMES[label]}", t[:m], sig.head_mps2[:m], "--"))
    return Figure("fig17_time", f"Fig. 17a analogue: filtered time domain, {case.hold.label}, {case.topic}",
                  "time in window (s)", "acceleration (m/s²)", tuple(curves), csv=False)

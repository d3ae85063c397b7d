"""The temperature test (paper Section 4, Figs 9, 10, 15, 16): rise curves and steady values per load.

Per load hold: the probe (on the tool body, like the paper's) against two thermal-only replays of
the recorded PLC history — with the installed interference and with interference 0 ("without
interference fit"). The paper's tool body (刀体) is the hub carrying the cups; the model's probe
node is ``ThermalParameters.probe_node`` (the hub), carried in the replay's "body" channel
(``BearingSnapshot.body_temperature_c``). The like-for-like model value is that probe node; the
paper compares its BEARING simulation with the probe (hence "the experiment reads lower"), so the
rows carrying the paper's 1.94 °C / 2.77 °C compare the probe with the model's cup (outer ring).
The bearing friction follows the roller loads, so the two replays differ: the row "with − without
interference fit" gives the model's difference beside the paper's 2.77 − 1.94 = 0.83 °C (the
change of its max difference, the only number the paper prints for it). "Steady" = the mean over the last `steady_tail_s` of the hold; time to steady = time from
the hold's start until the rise first reaches 95 % of its end-of-hold value.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tbm_rig_ros.analysis.holds import Hold
from tbm_rig_ros.paper.rows import PaperRow
from tbm_rig_ros.paper.plots import Curve, Figure
from tbm_rig_ros.analysis.recorded import Series
from tbm_rig_ros.analysis.replay import AS_RECORDED, WITHOUT_INTERFERENCE, ModelReplay
from tbm_rig_ros.model import OperatingPoint, RigParameters, predict_steady
from tbm_rig_ros.paper.published import PAPER_TEMPERATURE_TEST_HOLD_S, PAPER_THERMAL

STEADY_TAIL_S = 60.0
STEADY_TAIL_FRACTION = 0.1
RISE_FRACTION = 0.95
BEARING_NODES = ("roller", "cone", "cup")
VARIANT_NAMES = {AS_RECORDED.label: "with interference fit", WITHOUT_INTERFERENCE.label: "without interference fit"}
PAPER_MAX_DIFF_C = {AS_RECORDED.label: PAPER_THERMAL.max_probe_difference_c,
                  WITHOUT_INTERFERENCE.label: PAPER_THERMAL.max_probe_difference_without_fit_c}


@dataclass(frozen=True)
class LoadCurve:
    """One load hold: probe and model temperatures on the probe's stamps, t from the hold start."""

    bag: str
    hold: Hold
    t_s: np.ndarray
    probe_c: np.ndarray
    model_c: dict[str, dict[str, np.ndarray]]    # variant label -> node -> temperatures

    @property
    def tail(self) -> np.ndarray:
        tail_s = min(STEADY_TAIL_S, STEADY_TAIL_FRACTION * self.hold.duration_s)
        return self.t_s >= self.t_s[-1] - tail_s

    def steady(self, values: np.ndarray) -> float:
        return float(np.mean(values[self.tail]))


def load_curve(bag: str, hold: Hold, probe: Series, replays: list[ModelReplay]) -> LoadCurve | None:
    inside = (probe.stamps_ns >= hold.start_ns) & (probe.stamps_ns <= hold.end_ns)
    if np.count_nonzero(inside) < 3:
        return None
    stamps = probe.stamps_ns[inside]
    model = {r.variant.label: {n: r.temperature_at(n, stamps) for n in BEARING_NODES + ("body",)}
             for r in replays}
    return LoadCurve(bag, hold, (stamps - hold.start_ns) / 1e9, probe.values["temperature"][inside], model)


def variants_equal(c: LoadCurve, tol_c: float = 1e-9) -> bool:
    """True if every model variant of the curve gives the same temperatures at every node."""
    first = next(iter(c.model_c.values()))
    return all(np.max(np.abs(nodes[n] - first[n])) <= tol_c for nodes in c.model_c.values() for n in first)


def time_to_rise(t_s: np.ndarray, values: np.ndarray, end_value: float) -> float | None:
    """First t where values − values[0] ≥ RISE_FRACTION·(end_value − values[0]); None if no rise."""
    rise = end_value - values[0]
    if rise <= 0:
        return None
    reached = np.flatnonzero(values - values[0] >= RISE_FRACTION * rise)
    return float(t_s[reached[0]]) if reached.size else None


def curve_rows(c: LoadCurve) -> list[PaperRow]:
    common = dict(section="temperature", bag=c.bag, operating_point=c.hold.label)
    probe = c.steady(c.probe_c)
    rows = []
    for label, nodes in c.model_c.items():
        name = VARIANT_NAMES[label]
        body, cup = c.steady(nodes["body"]), c.steady(nodes["cup"])
        rows += [
            PaperRow(figure="Fig. 16", quantity="steady temperature: probe vs model probe node (hub)", unit="°C",
                     measured=probe, model=body, model_variant=f"{name}, hub = tool body (the probe's node)",
                     **common),
            PaperRow(figure="Fig. 16", quantity="steady temperature: probe vs model bearing (cup)", unit="°C",
                     measured=probe, model=cup, model_variant=f"{name}, bearing outer ring (paper's comparison)",
                     **common),
            PaperRow(figure="Fig. 15", quantity="rise over the hold: probe vs model probe node (hub)", unit="K",
                     measured=probe - float(c.probe_c[0]), model=body - float(nodes["body"][0]),
                     model_variant=f"{name}, hub = tool body", **common),
            PaperRow(figure="Sec. 4/Fig. 16", quantity="model cup − model probe node (hub), steady", unit="K",
                     measured=None, model=cup - body, model_variant=name,
                     paper=PAPER_MAX_DIFF_C[label], paper_ref="Sec. 4: max simulated bearing − experiment",
                     note="the model's own bearing-to-probe drop; the paper's number is its max over the loads",
                     **common),
        ]
    rows += _fit_difference_rows(c, common)
    rows.append(_time_row(c, common))
    return rows


PAPER_FIT_EFFECT_C = PAPER_THERMAL.max_probe_difference_without_fit_c - PAPER_THERMAL.max_probe_difference_c
"""2.77 − 1.94 °C: how much closer the paper's simulation with the fit comes to the experiment (Sec. 4)."""


def _fit_difference_rows(c: LoadCurve, common: dict) -> list[PaperRow]:
    """Figs 15/16: steady model temperature with the fit minus without it, at the cup and the probe node."""
    if set(c.model_c) != {AS_RECORDED.label, WITHOUT_INTERFERENCE.label}:
        return []
    with_fit, without = c.model_c[AS_RECORDED.label], c.model_c[WITHOUT_INTERFERENCE.label]
    return [PaperRow(figure="Fig. 15/16", quantity=f"model with − without interference fit, steady {where}",
                     unit="K", measured=None, model=c.steady(with_fit[node]) - c.steady(without[node]),
                     model_variant="replays as recorded and at 0 µm", paper=PAPER_FIT_EFFECT_C,
                     paper_ref=(f"Sec. 4: {PAPER_THERMAL.max_probe_difference_without_fit_c:g} − "
                                f"{PAPER_THERMAL.max_probe_difference_c:g} °C (change of the max simulation − experiment)"),
                     note="the friction follows the roller loads; the fit's preload loads every roller", **common)
            for node, where in (("cup", "cup"), ("body", "probe node (hub)"))]


def _time_row(c: LoadCurve, common: dict) -> PaperRow:
    body = c.model_c[AS_RECORDED.label]["body"]
    measured = time_to_rise(c.t_s, c.probe_c, c.steady(c.probe_c))
    model = time_to_rise(c.t_s, body, c.steady(body))
    rise_end_s, level_s = PAPER_THERMAL.steady_window_s
    long_enough = c.hold.duration_s >= level_s
    return PaperRow(figure="Fig. 9/15", quantity=f"time to {RISE_FRACTION:.0%} of the hold's rise", unit="min",
                    measured=None if measured is None else measured / 60, model=None if model is None else model / 60,
                    model_variant="with interference fit, tool body",
                    paper=level_s / 60 if long_enough else None,
                    paper_ref=f"Sec. 3.2/Fig. 9 (simulated bearing): sharp rise before {rise_end_s / 60:.0f} min, "
                              f"level by {level_s / 60:.0f} min" if long_enough else "",
                    note="" if long_enough else f"hold {c.hold.duration_s / 60:.1f} min, shorter than the paper's "
                                                f"{PAPER_TEMPERATURE_TEST_HOLD_S / 60:.0f} min: no paper value",
                    **common)


def summary_rows(curves: list[LoadCurve]) -> list[PaperRow]:
    """The paper's Fig. 16 statistic: max |model − probe| over the loads, per variant and node."""
    rows = []
    for label in curves[0].model_c if curves else ():
        for node, paper_side in (("cup", True), ("body", False)):
            diffs = [c.steady(c.model_c[label][node]) - c.steady(c.probe_c) for c in curves]
            worst = max(diffs, key=abs)
            rows.append(PaperRow(
                "temperature", "Fig. 16", f"max |model {node} − probe| over {len(curves)} load(s)", "K",
                ", ".join(f"{c.hold.radial_load_n:.0f}" for c in curves) + " N", "", None, None,
                f"{VARIANT_NAMES[label]}, {node}", PAPER_MAX_DIFF_C[label] if paper_side else None,
                "Sec. 4/Fig. 16: max simulation − experiment" if paper_side else "",
                "signed statistic (model − probe) of the largest magnitude", worst))
    return rows


def fig10_rows(curves: list[LoadCurve], params: RigParameters) -> list[PaperRow]:
    """Model bearing temperatures per load (no sensor measures them) beside the paper's roller values."""
    paper = {PAPER_THERMAL.low_load_n: PAPER_THERMAL.roller_low_load_c,
             PAPER_THERMAL.high_load_n: PAPER_THERMAL.roller_high_load_c}
    rows, roller_steady = [], {}
    for c in curves:
        h = c.hold
        snap = predict_steady(OperatingPoint(radial_load_n=h.radial_load_n, speed_rpm=h.speed_rpm,
                                             interference_um=h.interference_um), params,
                              vibration_duration_s=0.0).snapshot
        roller_steady[h.radial_load_n] = snap.roller_temperature_c
        for node in BEARING_NODES:
            ref = paper.get(h.radial_load_n) if node == "roller" else None
            common = dict(section="temperature", figure="Fig. 10", quantity=f"model {node} temperature", unit="°C",
                          operating_point=h.label, bag=c.bag, measured=None, paper=ref,
                          paper_ref="Sec. 3.2/Fig. 10, paper's simulation" if ref is not None else "")
            rows.append(PaperRow(model=c.steady(c.model_c[AS_RECORDED.label][node]),
                                 model_variant="end of hold, replay", **common))
            rows.append(PaperRow(model=getattr(snap, f"{node}_temperature_c"),
                                 model_variant="steady state (t → ∞)", **common))
    if PAPER_THERMAL.low_load_n in roller_steady and PAPER_THERMAL.high_load_n in roller_steady:
        rows.append(PaperRow("temperature", "Fig. 10", f"model roller rise {PAPER_THERMAL.low_load_n:.0f} → "
                             f"{PAPER_THERMAL.high_load_n:.0f} N (steady)", "K",
                             f"{PAPER_THERMAL.low_load_n:.0f}/{PAPER_THERMAL.high_load_n:.0f} N", "", None,
                             roller_steady[PAPER_THERMAL.high_load_n] - roller_steady[PAPER_THERMAL.low_load_n],
                             "steady state (t → ∞)", PAPER_THERMAL.roller_rise_k, "Sec. 3.2, paper's simulation"))
    return rows


def figures(curves: list[LoadCurve]) -> list[Figure]:
    if not curves:
        return []
    c = min(curves, key=lambda k: abs(k.hold.radial_load_n - 5000.0))
    t_min = c.t_s / 60
    with_fit = c.model_c[AS_RECORDED.label]
    fig9 = Figure("fig9_temperature_vs_time", f"Fig. 9 analogue: temperatures over the hold, {c.hold.label}",
                  "time from hold start (min)", "temperature (°C)",
                  (Curve("measured probe (tool body)", t_min, c.probe_c),)
                  + tuple(Curve(f"model {n}", t_min, with_fit[n], "--") for n in BEARING_NODES + ("body",)))
    fig15 = Figure("fig15_temperature_rise", f"Fig. 15 analogue: temperature rise, {c.hold.label}",
                   "time from hold start (min)", "rise (K)",
                   (Curve("experiment (probe)", t_min, c.probe_c - c.probe_c[0]),)
                   + tuple(Curve(f"model body {VARIANT_NAMES[k]}", t_min, v["body"] - v["body"][0], "--")
                           for k, v in c.model_c.items())
                   + tuple(Curve(f"model cup {VARIANT_NAMES[k]}", t_min, v["cup"] - v["cup"][0], ":")
                           for k, v in c.model_c.items()))
    loads = np.array([k.hold.radial_load_n for k in curves])
    fig16 = Figure("fig16_steady_vs_load", "Fig. 16 analogue: steady temperature per load", "cutter load (N)",
                   "temperature (°C)", (Curve("experiment (probe)", loads, np.array([k.steady(k.probe_c) for k in curves]), "s-"),)
                   + tuple(Curve(f"model {n} {VARIANT_NAMES[lab]}", loads,
                                 np.array([k.steady(k.model_c[lab][n]) for k in curves]), "^--" if n == "cup" else "v:")
                           for lab in c.model_c for n in ("cup", "body")))
    fig10 = Figure("fig10_model_temperature_vs_load", "Fig. 10 analogue: model temperatures at the end of each hold",
                   "cutter load (N)", "temperature (°C)",
                   tuple(Curve(f"model {n}", loads, np.array([k.steady(k.model_c[AS_RECORDED.label][n]) for k in curves]),
                               "o-") for n in BEARING_NODES),
                   (Curve("paper roller (simulation)", np.array([PAPER_THERMAL.low_load_n, PAPER_THERMAL.high_load_n]),
                          np.array([PAPER_THERMAL.roller_low_load_c, PAPER_THERMAL.roller_high_load_c])),))
    return [fig9, fig15, fig16, fig10]

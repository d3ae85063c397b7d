"""Each claim's verdict over the assumed inputs' ranges: holds across them, depends on a named
input, or fails across them.

A claim's verdict in the report is judged on one parameter set (the bags' model). Here the same
rule is applied to the model's own headline quantities at every sample of the sensitivity study
(``paper.sensitivity``): the fraction of samples in which the claim holds says whether the verdict
survives its assumptions. Where it holds in some samples and not in others, the input that best
separates them is named: the one whose normalised value differs most between the holding and the
failing samples (and on which side of its range the claim holds).

Claims read from measured data, from several interferences at once (shapes), or from the replay's
variants are "not varied", with the reason: the study samples one operating case per quantity.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np

from tbm_rig_ros.paper.published import PAPER_FIG13_3X_MPS2, PAPER_FIG13_PEAK_MPS2, PAPER_THERMAL
from tbm_rig_ros.paper.sensitivity import SensitivityResult
from tbm_rig_ros.paper.verdicts import CLAIMS, within_tolerance

__all__ = ["BAND_OUTCOMES", "BandVerdict", "HOLDS", "DEPENDS", "FAILS", "NOT_VARIED", "band_verdicts"]

HOLDS, DEPENDS, FAILS, NOT_VARIED = ("holds across the ranges", "depends on an input", "fails across the ranges",
                                     "not varied")
BAND_OUTCOMES = (HOLDS, DEPENDS, FAILS, NOT_VARIED)
T = PAPER_THERMAL
DYNAMIC_UM = 30.0
Sample = Mapping[str, float]


@dataclass(frozen=True)
class BandVerdict:
    claim_key: str
    outcome: str
    text: str
    holding_fraction: float | None = None
    input_path: str | None = None


@dataclass(frozen=True)
class _Check:
    which: str                     # the sample set: "cheap" or "vibration"
    holds: Callable[[Sample], bool]
    what: str


def _at_loads(name: str, s: Sample) -> list[float]:
    """The quantity ``name`` (with ``{}`` for the load in kN) at 2, 5 and 8 kN."""
    return [s[name.format(k)] for k in (2, 5, 8)]


CHECKS: dict[str, _Check] = {
    "temperature-rises-with-load": _Check("cheap", lambda s: bool(np.all(np.diff(_at_loads("probe_{}kN_c", s)) > 0)),
                                          "the model's probe with the fit rises 2 → 5 → 8 kN"),
    "roller-temperature": _Check("cheap", lambda s: within_tolerance(s["roller_2kN_c"], T.roller_low_load_c)
                                 and within_tolerance(s["roller_8kN_c"], T.roller_high_load_c)
                                 and within_tolerance(s["roller_rise_k"], T.roller_rise_k),
                                 "the model's roller at 2 and 8 kN and its rise within tolerance"),
    "temperature-levels-off": _Check("cheap", lambda s: s["roller_time_to_95_min"] <= T.steady_window_s[1] / 60.0,
                                     "the rollers' time to 95 % at 5 kN within the paper's level-off time"),
    "fig16-max-difference": _Check("cheap", lambda s: within_tolerance(s["cup_minus_probe_max_k"],
                                                                       T.max_probe_difference_c),
                                   "the model's own largest cup − probe within tolerance of the paper's"),
    "fit-closer-to-experiment": _Check("cheap", lambda s: abs(s["cup_minus_probe_max_k"])
                                       < abs(s["cup_without_minus_probe_max_k"]),
                                       "|cup − probe| with the fit below that without it"),
    "fit-heats-bearing": _Check("cheap", lambda s: all(v > 0 for v in _at_loads("fit_effect_cup_{}kN", s)),
                                "the cup with − without the fit > 0 at 2, 5 and 8 kN"),
    "model-fig13a-peak": _Check("vibration", lambda s: within_tolerance(s["seat_peak_mps2"],
                                                                         PAPER_FIG13_PEAK_MPS2[DYNAMIC_UM]),
                                "the seat peak at 30 µm (one chipping seed) within tolerance"),
    "model-fig13b-3x": _Check("vibration", lambda s: within_tolerance(s["seat_3x_mps2"],
                                                                       PAPER_FIG13_3X_MPS2[DYNAMIC_UM]),
                              "the seat 3X at 30 µm (one chipping seed) within tolerance"),
    "model-fig12-chaos": _Check("cheap", lambda s: s["exponent_per_s"] <= 0.0,
                                "the linearised exponent ≤ 0 (not chaotic, the paper's word at 20 rpm)"),
}
CHECKS["fig13a-peak"] = CHECKS["model-fig13a-peak"]
CHECKS["fig13b-3x"] = CHECKS["model-fig13b-3x"]

NOT_VARIED_WHY: dict[str, str] = {
    "fig13a-peak-shape": "a shape over three interferences; the study samples one",
    "fig13b-3x-shape": "a shape over three interferences; the study samples one",
    "model-fig13a-peak-shape": "a shape over three interferences; the study samples one",
    "model-fig13b-3x-shape": "a shape over three interferences; the study samples one",
    "fig17b-fit-raises-3x": "the replay's with/without thermal-displacement pair; the study samples one variant",
    "fig17b-experiment-3x": "measured data",
    "max-error": "measured against the model, on the bag",
    "fig12-motion-measured": "measured data",
    "fig12-attractors": "the replay's Poincaré points per speed; the study samples 20 rpm",
    "fig12-motion-model": "a motion class needs a replay's Poincaré section per speed; model-fig12-chaos carries "
                          "the exponent over the ranges",
}


def _separating_input(result: SensitivityResult, which: str, ok: np.ndarray) -> tuple[str, str]:
    inputs = result.inputs[which]
    x = np.asarray(result.inputs_sampled[which], dtype=float)
    z = (x - [i.low for i in inputs]) / np.array([i.high - i.low for i in inputs])
    gaps = z[ok].mean(axis=0) - z[~ok].mean(axis=0)
    j = int(np.argmax(np.abs(gaps)))
    lower = z[:, j] < 0.5
    share = lambda mask: f"{100 * ok[mask].mean():.0f} %" if mask.any() else "—"  # noqa: E731
    side = "low" if gaps[j] < 0 else "high"
    return inputs[j].path, (f"holds mostly where {inputs[j].path} is {side}: in {share(lower)} of the samples "
                            f"in the lower half of its range [{inputs[j].low:g}, {inputs[j].high:g}], "
                            f"{share(~lower)} in the upper half")


def _verdict(key: str, check: _Check, result: SensitivityResult) -> BandVerdict:
    samples = result.samples[check.which]
    n = len(next(iter(samples.values())))
    ok = np.array([check.holds({q: v[i] for q, v in samples.items()}) for i in range(n)], dtype=bool)
    fraction = float(ok.mean())
    method = "Sobol'" if check.which == "cheap" else "Morris"
    base = f"{check.what}: in {ok.sum()} of {n} samples ({method} design over the assumed ranges)"
    if ok.all():
        return BandVerdict(key, HOLDS, base, fraction)
    if not ok.any():
        return BandVerdict(key, FAILS, base, fraction)
    path, why = _separating_input(result, check.which, ok)
    return BandVerdict(key, DEPENDS, f"{base}; depends on {path}: {why}", fraction, path)


def band_verdicts(result: SensitivityResult) -> dict[str, BandVerdict]:
    """Every claim's verdict over the ranges (claim key -> BandVerdict)."""
    out = {}
    for claim in CLAIMS:
        check = CHECKS.get(claim.key)
        if check is not None:
            out[claim.key] = _verdict(claim.key, check, result)
        else:
            out[claim.key] = BandVerdict(claim.key, NOT_VARIED, f"not varied: {NOT_VARIED_WHY[claim.key]}")
    return out

"""The paper's claims, one verdict each, computed from a report's rows by stated rules.

A claim is what the paper says (with its figure or section; its numbers read from
`paper.published`, never copied) and the rule that judges it on `PaperRow`s. A verdict is one of
REPRODUCED, NOT_REPRODUCED, NOT_COMPARABLE with what the emulator shows and a one-line reason.
Outcomes are never written down: they follow from the rows by these rules.

Rules (each claim uses one; a claim judges one or more *cases*, e.g. one row or one group):
* value — every row that carries the paper's number (or the claim's fixed paper number): the
  column within ±TOLERANCE_PCT of it, |x − p| ≤ TOLERANCE_PCT/100·|p|. TOLERANCE_PCT is the
  paper's own model-vs-experiment "maximum error" (Sec. 4, `PAPER_MAX_ERROR_PCT`): the agreement
  the paper itself calls verification.
* shape — per group (bag, quantity, variant), the values at the interferences the paper gives,
  in order, step in the same directions (↓/↑) as the paper's (Fig. 13: ↓ then ↑). Groups missing
  one of those interferences are left out; if none is complete the claim is not comparable.
* rise — per bag and column, the value strictly increases with the load over two or more loads.
* order — pairs (with the fit, without it) matched by bag, quantity and operating point: the
  emulator's pair is ordered as the paper's pair.
* bound — each value on the side of a bound the paper states (e.g. levelled off by 24 min).
* class — the motion class at each speed equals the paper's word; a speed the paper names that
  no row covers leaves the claim not comparable (unless another speed already fails).
Combining cases: no judged case → NOT_COMPARABLE (the reason says which rows are missing); any
failing case → NOT_REPRODUCED; a case that cannot be judged (and no failure) → NOT_COMPARABLE;
else REPRODUCED. Nothing is adjusted to make the model agree.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from typing import Callable, Mapping, Sequence

from tbm_rig_ros.paper.published import (PAPER_FIG12_ATTRACTORS, PAPER_FIG12_CLAIM, PAPER_FIG13_3X_MPS2,
                                         PAPER_FIG13_PEAK_MPS2, PAPER_FIG17_3X_EXPERIMENT_MPS2,
                                         PAPER_FIG17_3X_WITH_MPS2, PAPER_FIG17_3X_WITHOUT_MPS2, PAPER_MAX_ERROR_PCT,
                                         PAPER_OPTIMUM_INTERFERENCE_UM, PAPER_THERMAL)
from tbm_rig_ros.paper.rows import PaperRow

REPRODUCED, NOT_REPRODUCED, NOT_COMPARABLE = "reproduced", "not reproduced", "not comparable"
OUTCOMES = (REPRODUCED, NOT_REPRODUCED, NOT_COMPARABLE)
TOLERANCE_PCT = PAPER_MAX_ERROR_PCT
SHOWN_CASES = 4          # cases listed in "shows"; the rest counted


@dataclass(frozen=True)
class Verdict:
    outcome: str
    shows: str
    reason: str

    def __post_init__(self) -> None:
        if self.outcome not in OUTCOMES:
            raise ValueError(f"verdict outcome {self.outcome!r} is not one of {OUTCOMES}")


Judge = Callable[[Sequence[PaperRow]], Verdict]


@dataclass(frozen=True)
class Claim:
    key: str          # stable id (also the anchor of its line in the claims table)
    section: str      # the report section holding its rows (`PaperRow.section`)
    text: str         # what the paper says, with figure/section
    rule: str         # the rule, in words
    judge: Judge = field(compare=False)


@dataclass(frozen=True)
class ClaimVerdict:
    claim: Claim
    verdict: Verdict


@dataclass(frozen=True)
class Case:
    shows: str
    ok: bool | None   # None: this case cannot be judged
    why: str = ""


# -- selecting rows ---------------------------------------------------------------------------------

@dataclass(frozen=True)
class Pick:
    """Rows of one section whose figure is one of `figures`, quantity contains `quantity`, variant
    starts with `variant`, and (if `with_paper`) that carry a paper value."""

    section: str
    figures: tuple[str, ...]
    quantity: str = ""
    variant: str = ""
    with_paper: bool = True
    where: Callable[[PaperRow], bool] | None = field(default=None, compare=False)

    def __call__(self, rows: Sequence[PaperRow]) -> list[PaperRow]:
        return [r for r in rows if r.section == self.section and r.figure in self.figures
                and self.quantity in r.quantity and r.model_variant.startswith(self.variant)
                and (r.paper is not None or not self.with_paper) and (self.where is None or self.where(r))]

    def describe(self, rows: Sequence[PaperRow] = ()) -> str:
        """Why nothing was picked from `rows`."""
        if not any(r.section == self.section for r in rows):
            return f"no {self.section} rows in the report (no bag or run served that part)"
        what = f"{'/'.join(self.figures)} rows" + (f" '{self.quantity}'" if self.quantity else "")
        return f"no {what} in the {self.section} section" + (" with a paper value" if self.with_paper else "")


def _number(text: str, unit: str) -> float | None:
    """The number before `unit` in an operating point such as '5000 N, 20 rpm, 30 µm'."""
    found = re.search(rf"(-?\d+(?:\.\d+)?) {re.escape(unit)}(?:\b|,|$)", text)
    return float(found.group(1)) if found else None


def _value(row: PaperRow, column: str) -> float | None:
    v = getattr(row, column)
    return float(v) if isinstance(v, (int, float)) and math.isfinite(v) else None


def _tag(row: PaperRow, with_op: bool = True, with_variant: bool = True) -> str:
    """Short name of a row's case: sensor, order base, operating point, model profile."""
    parts = []
    if row.quantity.startswith("/"):
        parts.append(row.quantity.split("/")[-2])
    elif row.quantity.split()[:2] in (["seat", "X"], ["disc", "Y"]):
        parts.append(" ".join(row.quantity.split()[:2]))
    if " X = " in row.quantity:
        parts.append("X = " + row.quantity.split(" X = ")[1].rsplit(" ", 2)[0])
    parts += [_short_op(row.operating_point)] if with_op else []
    parts += [p for p in ("paper profile", "physical profile") if p in row.model_variant]
    parts += [name for prefix, name in ((WITH_FIT, "with fit"), (WITHOUT_FIT, "without fit"))
              if with_variant and row.model_variant.startswith(prefix)]
    return ", ".join(parts)


def _short_op(op: str) -> str:
    """'2000, 3000, 4000 N' (a summary over loads) → '3 loads 2000–4000 N'; others unchanged."""
    loads = re.fullmatch(r"(\d+(?:, \d+)+) N", op)
    if loads is None:
        return op
    values = loads.group(1).split(", ")
    return f"{len(values)} loads {values[0]}–{values[-1]} N"


def _with_unit(x: float, unit: str, digits: int = 3) -> str:
    return f"{x:.{digits}g}" + (f" {unit}" if unit else "")


# -- combining cases --------------------------------------------------------------------------------

def _shows(cases: Sequence[Case]) -> str:
    text = "; ".join(c.shows for c in cases[:SHOWN_CASES])
    return text + (f"; … {len(cases) - SHOWN_CASES} more" if len(cases) > SHOWN_CASES else "")


def combine(cases: Sequence[Case], absent: str) -> Verdict:
    """The combining rule of the module docstring."""
    if not any(c.ok is not None for c in cases):
        return Verdict(NOT_COMPARABLE, _shows(cases) or "—", cases[0].why if cases else absent)
    failing = [c for c in cases if c.ok is False]
    open_ = [c for c in cases if c.ok is None]
    judged = [c for c in cases if c.ok is not None]
    if failing:
        return Verdict(NOT_REPRODUCED, _shows(cases),
                       f"{len(failing)} of {len(judged)} fail: {failing[0].why}")
    if open_:
        return Verdict(NOT_COMPARABLE, _shows(cases), f"{len(open_)} case(s) missing: {open_[0].why}")
    return Verdict(REPRODUCED, _shows(cases), f"all {len(judged)} hold: {judged[0].why}")


def _failing_first(cases: list[Case]) -> list[Case]:
    return sorted(cases, key=lambda c: c.ok is not False)


# -- the rules --------------------------------------------------------------------------------------

def within_tolerance(value: float, paper: float) -> bool:
    return abs(value - paper) <= TOLERANCE_PCT / 100.0 * abs(paper)


def value_rule(pick: Pick, column: str, paper: float | None = None,
               tag: Callable[[PaperRow], str] = _tag) -> Judge:
    """`column` within ±TOLERANCE_PCT of the row's paper value (or of `paper` if given)."""
    def judge(rows: Sequence[PaperRow]) -> Verdict:
        cases = []
        for r in pick(rows):
            ref = paper if paper is not None else r.paper
            x = _value(r, column)
            if not isinstance(ref, (int, float)) or x is None:
                continue
            dev = 100.0 * (x - ref) / ref if ref else math.inf
            cases.append(Case(f"{tag(r)}: {_with_unit(x, r.unit)} (paper {ref:g})", within_tolerance(x, ref),
                              f"{dev:+.1f} % from the paper's {ref:g} (tolerance ±{TOLERANCE_PCT:g} %)"))
        return combine(_failing_first(cases), pick.describe(rows))
    return judge


def _steps(values: Sequence[float]) -> str:
    return "".join("↑" if b > a else "↓" if b < a else "=" for a, b in zip(values, values[1:]))


def shape_rule(pick: Pick, column: str, paper: Mapping[float, float]) -> Judge:
    """Per group, the directions of the steps over the paper's interferences equal the paper's."""
    xs = sorted(paper)
    expected = _steps([paper[x] for x in xs])

    def judge(rows: Sequence[PaperRow]) -> Verdict:
        groups: dict[tuple[str, str, str], dict[float, float]] = {}
        for r in pick(rows):
            um, x = _number(r.operating_point, "µm"), _value(r, column)
            if um is not None and x is not None:
                groups.setdefault((r.bag, r.quantity, r.model_variant), {})[um] = x
        cases = [_shape_case(rows_of, pick(rows), key, xs, expected) for key, rows_of in groups.items()]
        complete = [c for c in cases if c.ok is not None]
        return combine(complete or cases, pick.describe(rows))
    return judge


def _shape_case(values: dict[float, float], rows: list[PaperRow], key: tuple[str, str, str], xs: list[float],
                expected: str) -> Case:
    name = _tag(next(r for r in rows if (r.bag, r.quantity, r.model_variant) == key), with_op=False) or key[0]
    if not set(xs) <= set(values):
        return Case(f"{name}: holds at {', '.join(f'{v:g}' for v in sorted(values))} µm", None,
                    f"needs holds at {', '.join(f'{x:g}' for x in xs)} µm")
    series = [values[x] for x in xs]
    got = _steps(series)
    return Case(f"{name}: {' → '.join(f'{v:.4g}' for v in series)} ({got})", got == expected,
                f"steps {got} over {'/'.join(f'{x:g}' for x in xs)} µm, the paper's {expected}")


def rise_rule(pick: Pick, columns: tuple[str, ...]) -> Judge:
    """Per bag and column: strictly increasing with the load (two loads or more)."""
    def judge(rows: Sequence[PaperRow]) -> Verdict:
        picked = pick(rows)
        cases = []
        for bag in dict.fromkeys(r.bag for r in picked):
            for column in columns:
                by_load = {}
                for r in picked:
                    load, x = _number(r.operating_point, "N"), _value(r, column)
                    if r.bag == bag and load is not None and x is not None:
                        by_load[load] = x
                cases.append(_rise_case(bag, column, by_load, picked[0].unit))
        return combine(cases, pick.describe(rows))
    return judge


def _rise_case(bag: str, column: str, by_load: dict[float, float], unit: str) -> Case:
    loads = sorted(by_load)
    if len(loads) < 2:
        return Case(f"{bag} {column}: {len(loads)} load(s)", None, "needs holds at two loads or more")
    series = [by_load[x] for x in loads]
    rises = all(b > a for a, b in zip(series, series[1:]))
    return Case(f"{bag} {column}: {series[0]:.4g} → {series[-1]:.4g} {unit} over {loads[0]:.0f}–{loads[-1]:.0f} N",
                rises, f"{column} {'rises' if rises else 'does not rise'} at every step over {len(loads)} loads")


def order_rule(first: Pick, second: Pick, column: str, paper_first: float, paper_second: float,
               magnitude: bool = False) -> Judge:
    """Pairs (first, second) matched by bag, quantity, operating point: ordered as the paper's pair."""
    sign = _sign(paper_first - paper_second)
    word = {1: ">", -1: "<", 0: "="}

    def judge(rows: Sequence[PaperRow]) -> Verdict:
        seconds = {(r.bag, r.quantity, r.operating_point): r for r in second(rows)}
        cases = []
        for r in first(rows):
            other = seconds.get((r.bag, r.quantity, r.operating_point))
            a, b = _value(r, column), None if other is None else _value(other, column)
            if a is None or b is None:
                continue
            a, b = (abs(a), abs(b)) if magnitude else (a, b)
            got = _sign(a - b)
            cases.append(Case(f"{_tag(r, with_variant=False)}: with {a:.4g} {word[got]} without {b:.4g} {r.unit}",
                              got == sign,
                              f"{'|with|' if magnitude else 'with'} {word[got]} {'|without|' if magnitude else 'without'}"
                              f", the paper's {paper_first:g} {word[sign]} {paper_second:g}"))
        return combine(_failing_first(cases), first.describe(rows))
    return judge


def _sign(x: float) -> int:
    return (x > 0) - (x < 0)


def bound_rule(pick: Pick, columns: tuple[str, ...], bound: Callable[[PaperRow], float], above: bool,
               magnitude: bool = False, what: str = "") -> Judge:
    """Each value (or |value|) above (or at most) `bound(row)`."""
    def judge(rows: Sequence[PaperRow]) -> Verdict:
        cases = []
        for r in pick(rows):
            for column in columns:
                x = _value(r, column)
                if x is None:
                    continue
                x, limit = (abs(x) if magnitude else x), bound(r)
                ok = x > limit if above else x <= limit
                side = ">" if above else "≤"
                cases.append(Case(f"{_tag(r)}{' ' + column if len(columns) > 1 else ''}: {_with_unit(x, r.unit, 4)}", ok,
                                  f"{what or column} {x:.4g} {'' if ok else 'not '}{side} {limit:g} {r.unit}"))
        return combine(_failing_first(cases), pick.describe(rows))
    return judge


def class_rule(pick: Pick, column: str, paper: Mapping[float, str],
               classify: Callable[[object], str] = lambda v: str(v).split(" (")[0],
               expect: Callable[[str], str] = lambda word: word) -> Judge:
    """At each speed the paper names: classify(row's column) equals expect(paper's word)."""
    def judge(rows: Sequence[PaperRow]) -> Verdict:
        by_speed = {_number(r.operating_point, "rpm"): r for r in pick(rows) if getattr(r, column) is not None}
        if not by_speed:
            return combine([], pick.describe(rows))
        cases = []
        for speed, word in sorted(paper.items()):
            r = by_speed.get(speed)
            if r is None:
                cases.append(Case(f"{speed:g} rpm: no hold", None, f"no hold at {speed:g} rpm"))
                continue
            got = classify(getattr(r, column))
            cases.append(Case(f"{speed:g} rpm: {got}", got == expect(word),
                              f"{speed:g} rpm {got}, the paper's {expect(word)}"))
        return combine(cases, pick.describe(rows))
    return judge


# -- the claims -------------------------------------------------------------------------------------

def _nums(table: Mapping[float, float], unit: str) -> str:
    return ", ".join(f"{table[k]:g}" for k in sorted(table)) + f" {unit} at " + \
        ", ".join(f"{k:g}" for k in sorted(table)) + " µm"


def _fig12_text() -> str:
    by_word: dict[str, list[str]] = {}
    for speed, word in sorted(PAPER_FIG12_CLAIM.items()):
        by_word.setdefault(word, []).append(f"{speed:g}")
    return ", ".join(f"{w} at {', '.join(s)} rpm" for w, s in by_word.items())


def _chaos(value: object) -> str:
    return "chaotic" if isinstance(value, (int, float)) and value > 0 else "not chaotic"


def _at_optimum(row: PaperRow) -> bool:
    return _number(row.operating_point, "µm") == PAPER_OPTIMUM_INTERFERENCE_UM


def _roller_tag(row: PaperRow) -> str:
    return ("roller rise " if "rise" in row.quantity else "roller ") + row.operating_point.split(",")[0]


T = PAPER_THERMAL
WITH_FIT, WITHOUT_FIT = "with interference fit", "without interference fit"
VIB_WITH, VIB_WITHOUT = "with thermal displacement", "without thermal displacement"
TOL_TEXT = f"value within ±{TOLERANCE_PCT:g} % (the paper's max error) of the paper's number"

_FIG16_STEADY = Pick("temperature", ("Fig. 16",), "steady temperature: probe vs model probe node", WITH_FIT, False)
_FIG16_MAX = Pick("temperature", ("Fig. 16",), "max |model cup − probe|")
_VIB_PEAK = Pick("vibration", ("Fig. 13a",), "peak", VIB_WITH)
_VIB_3X = Pick("vibration", ("Fig. 17b",), "3X", VIB_WITH)
_MD_PEAK = Pick("model dynamics", ("Fig. 13a",), "peak")
_MD_3X = Pick("model dynamics", ("Fig. 13b",), "3X")

CLAIMS: tuple[Claim, ...] = (
    Claim("temperature-rises-with-load", "temperature",
          "Sec. 4 / Fig. 16: the steady temperature rises with the load, in simulation and experiment",
          "rise: the probe (measured) and the model's probe node, with the fit, strictly increase with the load",
          rise_rule(_FIG16_STEADY, ("measured", "model"))),
    Claim("roller-temperature", "temperature",
          f"Sec. 3.2 / Fig. 10: the roller reaches {T.roller_high_load_c:g} °C at {T.high_load_n:.0f} N, "
          f"{T.roller_rise_k:g} K above {T.low_load_n:.0f} N (simulation)",
          f"{TOL_TEXT}: the model's steady (t → ∞) roller temperatures and rise",
          value_rule(Pick("temperature", ("Fig. 10",), "roller", "steady state"), "model", tag=_roller_tag)),
    Claim("temperature-levels-off", "temperature",
          f"Sec. 3.2 / Fig. 9: the temperature rises sharply before {T.steady_window_s[0] / 60:.0f} min and levels "
          f"off by {T.steady_window_s[1] / 60:.0f} min",
          "bound: time to 95 % of each hold's rise (probe and model) at most the paper's level-off time; holds "
          "shorter than that carry no paper value",
          bound_rule(Pick("temperature", ("Fig. 9/15",), "time to"), ("measured", "model"),
                     lambda r: float(r.paper) if isinstance(r.paper, (int, float)) else math.inf, above=False,
                     what="time to 95 %")),
    Claim("fig16-max-difference", "temperature",
          f"Sec. 4 / Fig. 16: max simulated bearing − experiment {T.max_probe_difference_c:g} °C with the fit, "
          f"{T.max_probe_difference_without_fit_c:g} °C without",
          f"{TOL_TEXT}: the signed max (model cup − probe) over the loads",
          value_rule(_FIG16_MAX, "statistic")),
    Claim("fit-closer-to-experiment", "temperature",
          f"Sec. 4 / Fig. 16: the simulation with the fit is closer to the experiment "
          f"({T.max_probe_difference_c:g} < {T.max_probe_difference_without_fit_c:g} °C)",
          "order: |max(model cup − probe)| with the fit against without, ordered as the paper's pair",
          order_rule(Pick("temperature", ("Fig. 16",), "max |model cup − probe|", WITH_FIT),
                     Pick("temperature", ("Fig. 16",), "max |model cup − probe|", WITHOUT_FIT), "statistic",
                     T.max_probe_difference_c, T.max_probe_difference_without_fit_c, magnitude=True)),
    Claim("fit-heats-bearing", "temperature",
          "Sec. 4 / Fig. 15: with the interference fit the bearing's temperature rise is greater",
          "bound: the model's steady cup with − without the fit > 0 at every load",
          bound_rule(Pick("temperature", ("Fig. 15/16",), "steady cup", with_paper=False), ("model",),
                     lambda r: 0.0, above=True, what="with − without")),
    Claim("fig13a-peak", "vibration",
          f"Sec. 3.4 / Fig. 13a: peak acceleration {_nums(PAPER_FIG13_PEAK_MPS2, 'm/s²')} (simulation)",
          f"{TOL_TEXT}: the replay's peak (with the fit), every sensor and vibration hold",
          value_rule(_VIB_PEAK, "model")),
    Claim("fig13a-peak-shape", "vibration",
          "Sec. 3.4 / Fig. 13a: with growing interference the peak first falls, then rises",
          "shape: the replay's peak (with the fit) over the paper's interferences, per sensor",
          shape_rule(Pick("vibration", ("Fig. 13a",), "peak", VIB_WITH, False), "model", PAPER_FIG13_PEAK_MPS2)),
    Claim("fig13b-3x", "vibration",
          f"Sec. 3.4 / Fig. 13b: amplitude at 3X {_nums(PAPER_FIG13_3X_MPS2, 'm/s²')} (simulation)",
          f"{TOL_TEXT}: the replay's 3X (with the fit), every sensor and order base",
          value_rule(_VIB_3X, "model")),
    Claim("fig13b-3x-shape", "vibration",
          "Sec. 3.4 / Fig. 13b: the 3X amplitude first falls, then rises with the interference (least at "
          f"{PAPER_OPTIMUM_INTERFERENCE_UM:g} µm)",
          "shape: the replay's 3X (with the fit) over the paper's interferences, per sensor and order base",
          shape_rule(Pick("vibration", ("Fig. 17b",), "3X", VIB_WITH, False), "model", PAPER_FIG13_3X_MPS2)),
    Claim("fig17b-fit-raises-3x", "vibration",
          f"Sec. 4 / Fig. 17b: 3X is larger with thermal displacement and fit ({PAPER_FIG17_3X_WITH_MPS2:g} m/s²) "
          f"than without ({PAPER_FIG17_3X_WITHOUT_MPS2:g} m/s²)",
          "order: the replay's 3X with against without, per sensor, base and hold, ordered as the paper's pair",
          order_rule(Pick("vibration", ("Fig. 17b",), "3X", VIB_WITH, False),
                     Pick("vibration", ("Fig. 17b",), "3X", VIB_WITHOUT, False), "model",
                     PAPER_FIG17_3X_WITH_MPS2, PAPER_FIG17_3X_WITHOUT_MPS2)),
    Claim("fig17b-experiment-3x", "vibration",
          f"Sec. 4 / Fig. 17b: the experiment's 3X is {PAPER_FIG17_3X_EXPERIMENT_MPS2:g} m/s²",
          f"{TOL_TEXT}: the measured 3X at {PAPER_OPTIMUM_INTERFERENCE_UM:g} µm (Fig. 17 states no interference; "
          "its 0.452 is Fig. 13's at that one), every sensor and base",
          value_rule(Pick("vibration", ("Fig. 17b",), "3X", VIB_WITH, False, _at_optimum), "measured",
                     paper=PAPER_FIG17_3X_EXPERIMENT_MPS2)),
    Claim("max-error", "vibration",
          f"Sec. 4 / abstract: the maximum error between experiment and simulation is {PAPER_MAX_ERROR_PCT:g} %",
          f"bound: this report's largest |error| at 3X (the paper's way, against the model without) at most "
          f"{PAPER_MAX_ERROR_PCT:g} %",
          bound_rule(Pick("vibration", ("Sec. 4",), "max |error|"), ("statistic",),
                     lambda r: PAPER_MAX_ERROR_PCT, above=False, magnitude=True, what="|max error|")),
    Claim("fig12-motion-model", "stability",
          f"Sec. 3.3 / Fig. 12: the motion is {_fig12_text()} (simulation)",
          "class: the deterministic model's motion class at each of the paper's speeds equals the paper's",
          class_rule(Pick("stability", ("Fig. 12",), "motion class of the deterministic model"), "model",
                     PAPER_FIG12_CLAIM)),
    Claim("fig12-motion-measured", "stability",
          f"Sec. 3.3 / Fig. 12: the motion is {_fig12_text()} — read from the emulated rig's measured acceleration",
          "class: the measured signal's motion class (phase plane, Poincaré section, Rosenstein exponent, IAAFT "
          "surrogate test; 'indistinguishable from noise' is none of the paper's words) at each speed equals the paper's",
          class_rule(Pick("stability", ("Fig. 12",), "accel motion class"), "measured", PAPER_FIG12_CLAIM)),
    Claim("fig12-attractors", "stability",
          "Sec. 3.3 / Fig. 12: " + ", ".join(f"{n} periodic attractors at {s:g} rpm"
                                            for s, n in sorted(PAPER_FIG12_ATTRACTORS.items())),
          f"{TOL_TEXT}: the replayed model's distinct Poincaré points per roller pass",
          value_rule(Pick("stability", ("Fig. 12",), "distinct Poincaré points"), "model")),
    Claim("model-fig13a-peak", "model dynamics",
          f"Sec. 3.4 / Fig. 13a: peak acceleration {_nums(PAPER_FIG13_PEAK_MPS2, 'm/s²')} (simulation)",
          f"{TOL_TEXT}: the model's own seat-X peak, mean over chipping seeds, per profile",
          value_rule(_MD_PEAK, "model")),
    Claim("model-fig13a-peak-shape", "model dynamics",
          "Sec. 3.4 / Fig. 13a: with growing interference the peak first falls, then rises",
          "shape: the model's own seat-X peak (mean over seeds) over the paper's interferences, per profile",
          shape_rule(_MD_PEAK, "model", PAPER_FIG13_PEAK_MPS2)),
    Claim("model-fig13b-3x", "model dynamics",
          f"Sec. 3.4 / Fig. 13b: amplitude at 3X {_nums(PAPER_FIG13_3X_MPS2, 'm/s²')} (simulation)",
          f"{TOL_TEXT}: the model's own seat-X 3X (X = roller pass), mean over seeds, per profile",
          value_rule(_MD_3X, "model")),
    Claim("model-fig13b-3x-shape", "model dynamics",
          "Sec. 3.4 / Fig. 13b: the 3X amplitude first falls, then rises with the interference",
          "shape: the model's own seat-X 3X (mean over seeds) over the paper's interferences, per profile",
          shape_rule(_MD_3X, "model", PAPER_FIG13_3X_MPS2)),
    Claim("model-fig12-chaos", "model dynamics",
          f"Sec. 3.3 / Fig. 12: the motion is {_fig12_text()} (simulation)",
          "class: the bearing subsystem's largest Lyapunov exponent > 0 read as chaotic, ≤ 0 as not chaotic; "
          "the paper's 'periodic' counts as not chaotic",
          class_rule(Pick("model dynamics", ("Fig. 12",), "largest Lyapunov exponent"), "model", PAPER_FIG12_CLAIM,
                     classify=_chaos, expect=lambda word: "chaotic" if word == "chaotic" else "not chaotic")),
)


def judge_claims(rows: Sequence[PaperRow], claims: Sequence[Claim] = CLAIMS) -> list[ClaimVerdict]:
    """Every claim's verdict on `rows`, in the claims' order."""
    return [ClaimVerdict(c, c.judge(rows)) for c in claims]

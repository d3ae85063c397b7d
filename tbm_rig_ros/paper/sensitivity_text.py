"""`tbm-rig model --sensitivity` as text and JSON: each headline quantity's band and dominant
inputs, the inputs' ranges, and each claim's verdict over those ranges."""

from __future__ import annotations

import json
from dataclasses import asdict

from tbm_rig_ros.analysis.table import Column, text_table
from tbm_rig_ros.paper.band_verdicts import band_verdicts
from tbm_rig_ros.paper.sensitivity import QuantityBand, SensitivityResult, to_json

__all__ = ["sensitivity_json", "sensitivity_text"]

_BANDS = (Column("quantity", 32), Column("unit", 5), Column("default", 9, ">"), Column("band", 21, ">"),
          Column("5-95 %", 21, ">"), Column("dominant inputs", gap=2))


def _g(x: float) -> str:
    return f"{x:.4g}"


def _dominant(q: QuantityBand) -> str:
    score = "ST" if q.method == "sobol" else "mu_star"
    label = "ST" if q.method == "sobol" else "mu*"
    return ", ".join(f"{p} ({label} {q.indices[p][score]:.2g})" for p in q.dominant) or "none moves it"


def _bands(result: SensitivityResult) -> str:
    rows = [[q.name, q.unit, _g(q.default), f"{_g(q.low)} – {_g(q.high)}", f"{_g(q.p05)} – {_g(q.p95)}",
             _dominant(q)] for q in result.quantities]
    return text_table(_BANDS, rows)


def _inputs(result: SensitivityResult) -> str:
    every = {i.path: i for items in result.inputs.values() for i in items}
    rows = [[p, ("×" if i.scale else "") + f"{_g(i.low)} – {_g(i.high)}", _g(i.nominal()), i.why]
            for p, i in sorted(every.items())]
    return text_table((Column("input", 44), Column("range", 20, ">"), Column("default", 9, ">"),
                       Column("why this range", gap=2)), rows)


def sensitivity_text(result: SensitivityResult) -> str:
    d = result.design
    n_cheap = len(next(iter(result.samples["cheap"].values())))
    n_vib = len(next(iter(result.samples["vibration"].values())))
    head = (f"Sensitivity of the {result.profile} profile's headline quantities over the assumed inputs' "
            f"plausible ranges (uniform): Sobol' (SALib, N = {d['sobol_n']}: {n_cheap} samples, "
            f"{len(result.inputs['cheap'])} inputs) for the steady and linear quantities, Morris screening "
            f"(r = {d['morris_r']}: {n_vib} samples, {len(result.inputs['vibration'])} inputs) for the vibration; "
            f"{'cached result' if result.cached else f'computed in {result.seconds:.0f} s'} (key {result.key[:12]}).")
    verdicts = band_verdicts(result)
    claims = text_table((Column("claim", 30), Column("over the ranges", 24), Column("why", gap=2)),
                        [[k, v.outcome, v.text] for k, v in verdicts.items()])
    return "\n\n".join([head, _bands(result), "Claims over the ranges:\n" + claims,
                        "Inputs and their ranges:\n" + _inputs(result)])


def sensitivity_json(result: SensitivityResult, with_samples: bool = False) -> str:
    data = to_json(result)
    if not with_samples:
        data.pop("samples")
        data.pop("inputs_sampled")
    data["cached"] = result.cached
    data["claims"] = {k: asdict(v) for k, v in band_verdicts(result).items()}
    return json.dumps(data, indent=1)

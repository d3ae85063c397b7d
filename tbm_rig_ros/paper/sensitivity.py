"""How the model's headline quantities move over the assumed inputs' plausible ranges.

Every assumed input carries a plausible range (``model.inputs``). This module samples those ranges
with SALib and says, for each headline quantity (``paper.headline``), its band and the inputs that
dominate it:

* the cheap quantities (steady temperatures, Fig. 7, the exponent: ~70 ms a sample) get
  variance-based Sobol' indices: first-order S1 and total ST (Saltelli's sampling, SALib's
  ``sample.sobol`` and ``analyze.sobol``; ``N`` (k + 2) samples for k inputs);
* the vibration quantities (one simulation, ~0.3 s) are screened with Morris's elementary effects
  (SALib's ``sample.morris``, ``analyze.morris``; ``r`` (k + 1) samples): mu* ranks the inputs.

The inputs are uniform over their ranges, so a band's 5-95 % is over that box, not a probability
of the real rig. Each set varies only the inputs that can move its quantities (``CHEAP_EXCLUDES``,
``VIBRATION_INPUTS``); the others stay at their defaults. The result is cached per parameter set,
design and code (``paper.result_cache``), so the report shows it without recomputing.
"""

from __future__ import annotations

import dataclasses
import math
import time
from dataclasses import asdict, dataclass, field
from typing import Any, Sequence

import numpy as np

from tbm_rig_ros.analysis.workers import WorkerPool, parallel_map
from tbm_rig_ros.model import RigParameters
from tbm_rig_ros.model.dynamics import DynamicsConfig
from tbm_rig_ros.model.fingerprint import model_hash
from tbm_rig_ros.model.inputs import AssumedInput, assumed_inputs, with_values
from tbm_rig_ros.model.profiles import profile_parameters
from tbm_rig_ros.model.provenance import provenance_of
import tbm_rig_ros.paper.headline as headline
import tbm_rig_ros.paper.result_cache as result_cache
from tbm_rig_ros.paper.errors import PaperError

__all__ = ["DAMPING_PATH", "Design", "QuantityBand", "SensitivityResult", "design_inputs", "sensitivity"]

DAMPING_PATH = "dynamics.bearing_damping_ratio"
CHEAP_EXCLUDES = ("periodic.", "structure.", "excitation.chip", "excitation.crush")
"""Inputs that only the vibration reads (geometric errors, the rig's modes, the chipping)."""
VIBRATION_INPUTS = ("fit.adjusted_clearance_m", "fit.cup_interference_um", "geometry.roller_count",
                    "pair.bearing_spacing_m", "heat.rock.", "excitation.", "periodic.", "structure.",
                    "cutter_radius_m", DAMPING_PATH)
"""What the dynamics reads: the cold mounted clearance, the pair, the rock, the forcing and the modes."""
CHUNK = 24
CACHE_KIND = "sensitivity"


@dataclass(frozen=True)
class Design:
    """Sample sizes: Sobol' base samples ``sobol_n`` (a power of 2), Morris trajectories ``morris_r``."""

    sobol_n: int = 32
    morris_r: int = 4
    morris_levels: int = 4
    seed: int = 20261224
    workers: int = 2

    def __post_init__(self) -> None:
        if self.sobol_n < 4 or self.sobol_n & (self.sobol_n - 1):
            raise PaperError(f"sobol_n must be a power of 2 >= 4, got {self.sobol_n!r}")
        if not 2 <= self.morris_r <= 100:
            raise PaperError(f"morris_r must be in [2, 100], got {self.morris_r!r}")


@dataclass(frozen=True)
class QuantityBand:
    """One quantity over its set's samples: value at the defaults, band (the samples' and the
    defaults' extremes; 5-95 % over the samples), and the inputs' indices."""

    name: str
    unit: str
    text: str
    method: str                 # "sobol" or "morris"
    default: float
    low: float
    high: float
    p05: float
    p95: float
    indices: dict[str, dict[str, float]]
    dominant: tuple[str, ...]   # the inputs that dominate it, strongest first



@dataclass(frozen=True)
class SensitivityResult:
    profile: str
    key: str
    design: dict[str, Any]
    inputs: dict[str, list[AssumedInput]]       # per set ("cheap", "vibration")
    quantities: tuple[QuantityBand, ...]
    samples: dict[str, dict[str, list[float]]]  # per set: quantity -> value per sample
    inputs_sampled: dict[str, list[list[float]]]  # per set: the sample matrix (rows = samples)
    seconds: float
    cached: bool = field(default=False, compare=False)
    cache: result_cache.CacheStatus | None = field(default=None, compare=False)
    """How it came: read from the cache or computed now (`result_cache.cached`)."""

    def band(self, name: str) -> QuantityBand:
        for q in self.quantities:
            if q.name == name:
                return q
        raise KeyError(name)


def _damping_input() -> AssumedInput:
    prov = provenance_of(DynamicsConfig, "bearing_damping_ratio")
    if prov is None or prov.plausible is None:
        raise PaperError("DynamicsConfig.bearing_damping_ratio has no plausible range")
    return AssumedInput(DAMPING_PATH, headline.default_damping_ratio(), *prov.plausible, prov.why)


def design_inputs(params: RigParameters) -> dict[str, list[AssumedInput]]:
    """The inputs each set varies (``CHEAP_EXCLUDES``, ``VIBRATION_INPUTS``)."""
    every = [*assumed_inputs(params), _damping_input()]
    cheap = [i for i in every if not i.path.startswith(CHEAP_EXCLUDES)]
    vibration = [i for i in every if i.path.startswith(VIBRATION_INPUTS)]
    return {"cheap": cheap, "vibration": vibration}


def _problem(inputs: Sequence[AssumedInput]) -> dict[str, Any]:
    return {"num_vars": len(inputs), "names": [i.path for i in inputs],
            "bounds": [[i.low, i.high] for i in inputs]}


def _evaluate(job: tuple[str, RigParameters, list[AssumedInput], list[list[float]]]) -> list[dict[str, float]]:
    """Worker: the quantities of one chunk of samples."""
    which, base, inputs, rows = job
    by_path = {i.path: i for i in inputs if i.path != DAMPING_PATH}
    default_damping = _damping_input().default
    out = []
    for row in rows:
        values = dict(zip((i.path for i in inputs), row))
        damping = values.pop(DAMPING_PATH, default_damping)
        params = with_values(base, values, by_path)
        if which == "cheap":
            out.append(headline.cheap_quantities(params, damping, base.fit.reference_temperature_c))
        else:
            out.append(headline.vibration_quantities(params, damping))
    return out


def _run(which: str, base: RigParameters, inputs: list[AssumedInput], x: np.ndarray,
         workers: int | WorkerPool) -> dict[str, np.ndarray]:
    rows = x.tolist()
    chunks = [rows[i:i + CHUNK] for i in range(0, len(rows), CHUNK)]
    results = [r for chunk in parallel_map(_evaluate, [(which, base, inputs, c) for c in chunks], workers)
               for r in chunk]
    names = results[0].keys()
    return {n: np.array([r[n] for r in results], dtype=float) for n in names}


def _dominant(indices: dict[str, dict[str, float]], score: str, share: float = 0.1) -> tuple[str, ...]:
    """The inputs whose score is at least ``share`` of the largest, strongest first (at most 3)."""
    ranked = sorted(indices, key=lambda p: -indices[p][score])
    top = indices[ranked[0]][score] if ranked else 0.0
    if not top > 0:
        return ()
    return tuple(p for p in ranked[:3] if indices[p][score] >= share * top)


def _band(q: headline.Quantity, method: str, default: float, y: np.ndarray,
          indices: dict[str, dict[str, float]], score: str) -> QuantityBand:
    finite = y[np.isfinite(y)]
    if finite.size != y.size:
        raise PaperError(f"{q.name}: {y.size - finite.size} of {y.size} samples are not finite")
    return QuantityBand(q.name, q.unit, q.text, method, float(default), float(min(y.min(), default)),
                        float(max(y.max(), default)),
                        float(np.percentile(y, 5)), float(np.percentile(y, 95)), indices,
                        _dominant(indices, score))


def _sobol(base, inputs, design, workers) -> tuple[list[QuantityBand], dict, np.ndarray]:
    from SALib.analyze import sobol as sobol_analyze
    from SALib.sample import sobol as sobol_sample
    problem = _problem(inputs)
    x = sobol_sample.sample(problem, design.sobol_n, calc_second_order=False, seed=design.seed)
    y = _run("cheap", base, inputs, x, workers)
    defaults = headline.cheap_quantities(base, _damping_input().default)
    bands = []
    for q in headline.CHEAP:
        yq = y[q.name]
        if np.ptp(yq) == 0.0:
            indices = {p: {"S1": 0.0, "ST": 0.0, "S1_conf": 0.0, "ST_conf": 0.0} for p in problem["names"]}
        else:
            si = sobol_analyze.analyze(problem, yq, calc_second_order=False, seed=design.seed)
            indices = {p: {k: _finite(si[k][j]) for k in ("S1", "ST", "S1_conf", "ST_conf")}
                       for j, p in enumerate(problem["names"])}
        bands.append(_band(q, "sobol", defaults[q.name], yq, indices, "ST"))
    return bands, y, x


def _morris(base, inputs, design, workers) -> tuple[list[QuantityBand], dict, np.ndarray]:
    from SALib.analyze import morris as morris_analyze
    from SALib.sample import morris as morris_sample
    problem = _problem(inputs)
    x = morris_sample.sample(problem, design.morris_r, num_levels=design.morris_levels, seed=design.seed)
    y = _run("vibration", base, inputs, x, workers)
    defaults = headline.vibration_quantities(base, _damping_input().default)
    bands = []
    for q in headline.VIBRATION:
        si = morris_analyze.analyze(problem, x, y[q.name], num_levels=design.morris_levels, seed=design.seed)
        indices = {p: {k: _finite(si[k][j]) for k in ("mu_star", "sigma", "mu_star_conf")}
                   for j, p in enumerate(problem["names"])}
        bands.append(_band(q, "morris", defaults[q.name], y[q.name], indices, "mu_star"))
    return bands, y, x


def _finite(value: float) -> float:
    v = float(value)
    return v if math.isfinite(v) else 0.0


def cache_key(profile: str, params: RigParameters, design: Design,
              inputs: dict[str, list[AssumedInput]]) -> dict[str, Any]:
    """What the cached result depends on: the parameters, the ranges (``design_inputs``) and the
    design (`result_cache` adds the code and the package version)."""
    return {"kind": CACHE_KIND, "profile": profile, "model": model_hash(params, "dynamics"),
            "inputs": {k: [[i.path, i.low, i.high] for i in v] for k, v in inputs.items()},
            "design": {k: v for k, v in asdict(design).items() if k != "workers"}}


def sensitivity(profile: str = "physical", design: Design = Design(), use_cache: bool = True,
                progress=None) -> SensitivityResult:
    """The headline quantities' bands and dominant inputs for ``profile`` (cached unless told not to)."""
    say = progress or (lambda _m: None)
    params = profile_parameters(profile)
    inputs = design_inputs(params)
    key = cache_key(profile, params, design, inputs)
    result, status = result_cache.cached("sensitivity over the assumed ranges", key,
                                         lambda: _computed(profile, params, inputs, design, key, say),
                                         to_json, lambda data: _from_json(data, cached=False), use_cache)
    return dataclasses.replace(result, cached=status.cached, cache=status)


def _computed(profile: str, params: RigParameters, inputs: dict[str, list[AssumedInput]], design: Design,
              key: dict[str, Any], say) -> SensitivityResult:
    start = time.perf_counter()
    with WorkerPool(design.workers) as pool:
        say(f"Sobol': {len(inputs['cheap'])} inputs, {design.sobol_n * (len(inputs['cheap']) + 2)} samples")
        cheap, y_c, x_c = _sobol(params, inputs["cheap"], design, pool)
        say(f"Morris: {len(inputs['vibration'])} inputs, {design.morris_r * (len(inputs['vibration']) + 1)} samples")
        vib, y_v, x_v = _morris(params, inputs["vibration"], design, pool)
    result = SensitivityResult(
        profile, result_cache.digest(key), {k: v for k, v in asdict(design).items()}, inputs,
        tuple(cheap + vib), {"cheap": {k: v.tolist() for k, v in y_c.items()},
                             "vibration": {k: v.tolist() for k, v in y_v.items()}},
        {"cheap": x_c.tolist(), "vibration": x_v.tolist()}, time.perf_counter() - start)
    return result


def to_json(result: SensitivityResult) -> dict[str, Any]:
    data = asdict(dataclasses.replace(result, cache=None))
    data.pop("cached")
    data.pop("cache")
    return data


def _from_json(data: dict[str, Any], cached: bool) -> SensitivityResult:
    inputs = {k: [AssumedInput(**i) for i in v] for k, v in data["inputs"].items()}
    bands = tuple(QuantityBand(**{**q, "dominant": tuple(q["dominant"])}) for q in data["quantities"])
    return SensitivityResult(data["profile"], data["key"], data["design"], inputs, bands, data["samples"],
                             data["inputs_sampled"], data["seconds"], cached)

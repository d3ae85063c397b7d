"""The paper report's model-only parts, computed once per parameter set, code and package version.

Two parts of the report read no bag, only a model: the model-dynamics section (Fig. 13 over the
chipping seeds for each profile, both sensors, and Fig. 12's bearing exponent:
`paper.model_dynamics`) and the speed sweep's deterministic rows (the model's Fig. 12 class and
exponent at each sweep hold's operating point: `paper.speed_sweep.stability_row`). Both are kept in
the user's cache (`paper.result_cache`, keyed by the parameters' hash with their seed and sample
rate, and the cases; the cache adds the code and the package version) and read back the next time; ``use_cache``
False (`tbm-rig analyse --no-cache`) computes them and neither reads nor writes the cache. Each
returns its `CacheStatus`, which the report prints.
"""

from __future__ import annotations

import dataclasses
from typing import Any, Sequence

from tbm_rig_ros.analysis.holds import Hold
from tbm_rig_ros.analysis.workers import WorkerPool, parallel_map
from tbm_rig_ros.model import RigParameters
from tbm_rig_ros.model.fingerprint import model_hash
import tbm_rig_ros.paper.result_cache as result_cache
from tbm_rig_ros.paper.dynamics_figures import StabilityRow
from tbm_rig_ros.paper.plots import Figure
from tbm_rig_ros.paper.rows import PaperRow
from tbm_rig_ros.paper.section_json import plain, section_from_json, section_json

__all__ = ["DETERMINISTIC_KIND", "MODEL_DYNAMICS_KIND", "model_dynamics_part", "params_key", "point_of",
           "stability_rows"]

MODEL_DYNAMICS_KIND = "model-dynamics"
DETERMINISTIC_KIND = "deterministic-stability"
Point = tuple[float, float, float]   # (radial load N, speed rpm, interference µm)


def params_key(params: RigParameters) -> dict[str, Any]:
    """What a model-only result depends on of the parameters: their hash (`model.fingerprint`,
    which leaves out the run settings) and those run settings."""
    return {"model": model_hash(params, "dynamics"), "seed": params.seed, "sample_rate_hz": params.sample_rate_hz}


def model_dynamics_part(rigs: dict[str, RigParameters], seeds: Sequence[int], duration_s: float,
                        workers: int | WorkerPool, use_cache: bool = True
                        ) -> tuple[tuple[PaperRow, ...], tuple[Figure, ...], tuple[str, ...], result_cache.CacheStatus]:
    """`paper.model_dynamics.model_dynamics` of `rigs` (profile name -> parameters): rows, figures,
    findings and how they came (cached or computed now)."""
    from tbm_rig_ros.paper.model_dynamics import model_dynamics
    key = {"kind": MODEL_DYNAMICS_KIND, "rigs": {name: params_key(p) for name, p in rigs.items()},
           "seeds": [int(s) for s in seeds], "duration_s": float(duration_s)}
    (rows, figures, findings), status = result_cache.cached(
        "model dynamics", key, lambda: model_dynamics(rigs, tuple(seeds), duration_s, workers),
        lambda value: section_json(*value), section_from_json, use_cache)
    return rows, figures, findings, status


def _stability(job: tuple[RigParameters, Point]) -> StabilityRow:
    """Worker: one operating point's deterministic `StabilityRow`."""
    from tbm_rig_ros.paper.speed_sweep import stability_row
    rig, (load_n, speed_rpm, interference_um) = job
    return stability_row(rig, load_n, speed_rpm, interference_um)


def _rows_json(rows: list[StabilityRow]) -> dict[str, Any]:
    return {"rows": [plain(dataclasses.asdict(r)) for r in rows]}


def _rows_from_json(data: dict[str, Any]) -> list[StabilityRow]:
    return [StabilityRow(**r) for r in data["rows"]]


def stability_rows(rig: RigParameters, holds: Sequence[Hold], workers: int | WorkerPool, use_cache: bool = True
                   ) -> tuple[dict[Point, StabilityRow], result_cache.CacheStatus]:
    """The deterministic model's `StabilityRow` at each hold's operating point (one job per point,
    in `workers`), and how they came."""
    points = sorted({point_of(h) for h in holds})
    key = {"kind": DETERMINISTIC_KIND, "rig": params_key(rig), "points": [list(p) for p in points]}
    rows, status = result_cache.cached(
        "speed sweep, deterministic model", key, lambda: parallel_map(_stability, [(rig, p) for p in points], workers),
        _rows_json, _rows_from_json, use_cache)
    return dict(zip(points, rows)), status


def point_of(hold: Hold) -> Point:
    return float(hold.radial_load_n), float(hold.speed_rpm), float(hold.interference_um)

"""The multi-bag comparison with the paper (`tbm-rig analyse BAG [BAG ...] --report`, `tbm-rig experiment paper`).

Each bag's holds are found from its PLC history and each bag is put to the experiments it can
serve, by what it recorded:
* temperature test — a body probe, and holds at two or more loads, or no accelerometer at all
  (the paper switched the vibration sensors off for it);
* speed sweep — accelerometers and holds at two or more speeds;
* vibration test — accelerometers, holds at 5000 N and 20 rpm, in a bag that is not a sweep.
What no bag could serve is listed in `PaperReport.not_compared`.

Memory (issue 17): every hold's numbers come from `paper.hold_results` within the `MemoryBudget`
(`tbm-rig analyse --memory-mb`): holds that fit are filtered whole, longer ones streamed (their
figures and stability on a leading part, said in the figure titles and the findings); a model
replay whose vibration would not fit is reduced to per-hold results in its worker
(`paper.replays.StreamedHolds`). Several bags are read and summarised in worker processes on both
cores (`_summaries`); each worker returns a `BagSummary` without samples (the accelerometer spill
file cannot cross processes), with the measured per-hold results the sections read.

Each section is a function of the summaries and the replays that returns a `Section` value (rows,
figures, findings, what it could not compare); the `PaperReport` is those values joined once, in
order. Each bag's model is derived once, in its worker (`BagModel`), and passed to every section.
"""

from __future__ import annotations

import dataclasses
import functools
import os
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

import tbm_rig_ros.analysis.hold_signals as hs
import tbm_rig_ros.paper.speed_sweep as stab
import tbm_rig_ros.paper.temperature as thermal
import tbm_rig_ros.paper.vibration as vib
from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.analysis.holds import Hold, find_holds
from tbm_rig_ros.analysis.recorded import RecordedRun, load_run
from tbm_rig_ros.analysis.report import fault_lines
from tbm_rig_ros.analysis.recorded_model import model_check
from tbm_rig_ros.analysis.replay import (AS_RECORDED, WITHOUT_FIT_AND_THERMAL, WITHOUT_INTERFERENCE, ModelReplay,
                                         run_parameters, uses_dynamics, vibration_parameters)
from tbm_rig_ros.analysis.streaming import DEFAULT_BUDGET, MEMORY_MB_RANGE, MemoryBudget
from tbm_rig_ros.analysis.workers import WorkerPool, pool_for
from tbm_rig_ros.model import RigParameters
from tbm_rig_ros.paper.hold_results import HoldResult, cut_note, of_signal, summarise
from tbm_rig_ros.paper.model_sections import model_dynamics_part, point_of, stability_rows
from tbm_rig_ros.paper.replays import (HoldReplay, ReplayFailure, ReplayJob, StreamedHolds, job, run_replays,
                                       vibration_samples)
from tbm_rig_ros.paper.plots import Figure
from tbm_rig_ros.paper.published import PAPER_THERMAL
from tbm_rig_ros.paper.report_files import write_report
from tbm_rig_ros.paper.result_cache import CacheStatus
from tbm_rig_ros.paper.rows import PaperRow
from tbm_rig_ros.paper.sensitivity import SensitivityResult

Progress = Callable[[str], None]


@dataclass(frozen=True)
class ModelDynamicsOptions:
    """How the report's model-dynamics section runs: chipping seeds, seconds per seed, processes."""

    seeds: tuple[int, ...] = tuple(range(8))
    duration_s: float = 20.0
    workers: int = 2


REPLAY_WORKERS = 2  # processes for the report's model replays (`paper.replays`)
BAG_WORKERS = 2     # at most this many processes read and summarise bags (and never more than cores or bags)
REPORT_WORKERS = 2  # the one pool the report's batches share (a batch of another size starts its own)


@dataclass(frozen=True)
class BagModel:
    """The model a bag was simulated with (`analysis.replay.run_parameters`), derived once per bag."""

    params: RigParameters
    """At the model's own sample rate: the thermal replays, Fig. 10, the sweep's deterministic rows."""
    vibration_params: RigParameters
    """At the accelerometers' rate (`replay.vibration_parameters`): the vibration replays, model dynamics."""
    dynamics: bool
    """The dynamics vibration model (`replay.uses_dynamics`), else the excitation model."""

    @classmethod
    def of(cls, run: RecordedRun) -> BagModel:
        return cls(run_parameters(run), vibration_parameters(run), uses_dynamics(run))


@dataclass(frozen=True)
class BagSummary:
    run: RecordedRun
    name: str
    holds: tuple[Hold, ...]
    roles: tuple[str, ...]
    model: BagModel
    measured: dict[tuple[str, int], HoldResult | None] = field(default_factory=dict)
    """(accelerometer topic, index in `holds`) → the measured hold's result, for the holds the
    bag's sections read; `run.accel` keeps each series' blocks but no samples."""

    @property
    def duration_s(self) -> float:
        stamps = self.run.plc.stamps_ns
        return (int(stamps[-1]) - int(stamps[0])) / 1e9


@dataclass(frozen=True)
class Section:
    """One part of the report, computed as a value: its rows, figures, findings and what it could
    not compare; `PaperReport` is these parts joined in order (`joined`)."""

    rows: tuple[PaperRow, ...] = ()
    figures: tuple[Figure, ...] = ()
    findings: tuple[str, ...] = ()
    not_compared: tuple[str, ...] = ()
    cache: tuple[CacheStatus, ...] = ()
    """How its model-only parts came: read from the cache or computed now (`paper.model_sections`)."""


def joined(parts: Sequence[Section]) -> Section:
    """The parts one after another, field by field."""
    return Section(tuple(r for p in parts for r in p.rows), tuple(f for p in parts for f in p.figures),
                   tuple(f for p in parts for f in p.findings), tuple(n for p in parts for n in p.not_compared),
                   tuple(c for p in parts for c in p.cache))


@dataclass(frozen=True)
class PaperReport:
    bags: tuple[BagSummary, ...]
    rows: tuple[PaperRow, ...] = ()
    figures: tuple[Figure, ...] = ()
    not_compared: tuple[str, ...] = ()
    findings: tuple[str, ...] = ()
    order_bases: tuple[hs.OrderBase, ...] = hs.DEFAULT_ORDER_BASES
    paths: tuple[Path, ...] = ()
    sensitivity: SensitivityResult | None = None
    """The headline quantities over the assumed ranges (``paper.sensitivity``), if it was computed."""
    cache: tuple[CacheStatus, ...] = ()
    """Each cached part's status (model dynamics, the sweep's deterministic rows, the sensitivity)."""


def _load(path: Path) -> tuple[RecordedRun, str, tuple[Hold, ...]]:
    run = load_run(path)
    if run.plc is None or run.plc.stamps_ns.size < 2:
        raise AnalysisError(f"{path}: no /rig/plc/state (PlcState) messages; the holds and the "
                            "operating history come from the PLC")
    holds = tuple(find_holds(run.plc))
    if not holds:
        raise AnalysisError(f"{path}: the PLC history has no hold (thrust and speed at a non-zero "
                            "set-point for a few seconds); nothing to compare")
    name = Path(path).parent.name if Path(path).name == "bag" else Path(path).name
    return run, name, holds


@dataclass(frozen=True)
class _BagTask:
    path: Path
    budget: MemoryBudget
    bases: tuple[hs.OrderBase, ...]


def summarise_bag(path: Path, budget: MemoryBudget = DEFAULT_BUDGET,
                  bases: tuple[hs.OrderBase, ...] = hs.DEFAULT_ORDER_BASES) -> BagSummary:
    """One bag read and summarised in this process, within `budget` (what a worker does)."""
    return _summarise(_BagTask(Path(path), budget, tuple(bases)))[0]


def _summarise(task: _BagTask) -> tuple[BagSummary, float]:
    """(the bag's summary without samples, seconds): read, holds found, its model derived, the
    measured holds of its sections reduced to `HoldResult`s (a worker process's job: all of it
    picklable)."""
    began = time.perf_counter()
    run, name, holds = _load(task.path)
    roles = _roles(run, holds)
    wanted = _measured_holds(roles, holds)
    stability_topic = sweep_topic(run) if "sweep" in roles else None
    measured = {}
    for topic, acc in run.accel.items():
        for i in wanted:
            load = functools.partial(hs.measured, acc, holds[i])
            measured[(topic, i)] = summarise(hs.measured_source(acc, holds[i]), load, holds[i].speed_rpm,
                                             task.bases, task.budget, topic == stability_topic)
    lean = dataclasses.replace(run, accel={t: _without_samples(a) for t, a in run.accel.items()})
    return BagSummary(lean, name, holds, roles, BagModel.of(run), measured), time.perf_counter() - began


def _without_samples(acc):
    if hasattr(acc.samples_mps2, "close"):
        acc.samples_mps2.close()
    return dataclasses.replace(acc, samples_mps2=np.empty(0, dtype=np.float32))


def _measured_holds(roles: tuple[str, ...], holds: tuple[Hold, ...]) -> list[int]:
    """Indices of the holds the vibration and sweep sections read."""
    if "sweep" in roles:
        return list(range(len(holds)))
    return [i for i, h in enumerate(holds) if vib.is_paper_point(h)] if "vibration" in roles else []


def sweep_topic(run: RecordedRun) -> str:
    """The accelerometer the sweep's stability analysis reads: the seat's (X), else the first."""
    return next((t for t, a in run.accel.items() if a.mount == "seat_x"), next(iter(run.accel)))


def bag_workers(bags: int, budget: MemoryBudget) -> int:
    """Processes for `bags` bags: ≤ BAG_WORKERS, the cores and the bags, each with a share of the
    budget no smaller than the smallest budget allowed."""
    workers = min(BAG_WORKERS, os.cpu_count() or 1, bags)
    while workers > 1 and budget.memory_mb // workers < MEMORY_MB_RANGE[0]:
        workers -= 1
    return max(1, workers)


def _summaries(bags: Sequence[Path], budget: MemoryBudget, bases: tuple[hs.OrderBase, ...],
               say: Progress, shared: WorkerPool | None = None) -> tuple[BagSummary, ...]:
    """Every bag summarised, in the given order; in worker processes when there are several
    (`analysis.workers`, each with its share of the budget), one progress line per bag as it finishes."""
    workers = bag_workers(len(bags), budget)
    share = dataclasses.replace(budget, memory_mb=budget.memory_mb // workers)
    tasks = [_BagTask(Path(p), share, bases) for p in bags]
    results: dict[int, BagSummary] = {}
    with pool_for(workers, shared) as pool:
        for done, (k, (summary, seconds)) in enumerate(pool.completed(_summarise, tasks), 1):
            results[k] = summary
            say(f"bag {done}/{len(bags)} {tasks[k].path}: {_bag_mb(tasks[k].path):.1f} MB in {seconds:.1f} s")
    return tuple(results[k] for k in range(len(tasks)))


def _roles(run: RecordedRun, holds: tuple[Hold, ...]) -> tuple[str, ...]:
    roles = []
    loads = {round(h.radial_load_n) for h in holds}
    speeds = {round(h.speed_rpm) for h in holds}
    if run.temperature and (len(loads) >= 2 or not run.accel):
        roles.append("temperature")
    if run.accel and len(speeds) >= 2:
        roles.append("sweep")
    elif run.accel and any(vib.is_paper_point(h) for h in holds):
        roles.append("vibration")
    return tuple(roles)


def build_paper_report(bags: Sequence[Path], out_dir: Path, progress: Progress | None = None,
                       order_bases: tuple[hs.OrderBase, ...] = hs.DEFAULT_ORDER_BASES,
                       model_dynamics: ModelDynamicsOptions | None = None,
                       budget: MemoryBudget = DEFAULT_BUDGET,
                       sensitivity: Callable[[], SensitivityResult | None] | None = None,
                       use_cache: bool = True) -> PaperReport:
    """Analyse `bags`, write out_dir/report.html, out_dir/tables/*.csv, out_dir/figures/*.png.
    ``model_dynamics``: also the model's own Fig. 12/13 analysis at the paper's cases (with the
    default options 8 chipping seeds of 20 s per interference: about 20 s on two cores) when a bag
    has accelerometers; None leaves it out. ``budget``: the resident memory the hold signals and
    replays may use, whatever the bags' lengths (shared by the worker processes). ``sensitivity``:
    a function giving the model's headline quantities over the assumed ranges (``paper.sensitivity``),
    called once the bags are read: the claims table then says whether each verdict holds across them,
    and a section shows the bands. ``use_cache``: the model-only parts (the model dynamics, the sweep's
    deterministic rows: `paper.model_sections`) are read from the user's cache if stored there, else
    computed and stored; False computes them now and leaves the cache alone. The report says which
    (`PaperReport.cache`). One pool of worker processes serves every batch (`REPORT_WORKERS`)."""
    say = progress or (lambda _msg: None)
    if not bags:
        raise AnalysisError("no bag given")
    bases = tuple(order_bases)
    with WorkerPool(REPORT_WORKERS) as pool:
        summaries = _summaries(bags, budget, bases, say, pool)
        whole = _sections(summaries, budget, bases, model_dynamics, use_cache, say, pool)
        bands = None if sensitivity is None else sensitivity()
        cache = whole.cache + ((bands.cache,) if bands is not None and bands.cache is not None else ())
        report = PaperReport(summaries, whole.rows, whole.figures, whole.not_compared, whole.findings, bases,
                             sensitivity=bands, cache=cache)
        drawers = pool if pool.running else 1      # the PNGs in the pool's processes if they are up already
        return dataclasses.replace(report, paths=tuple(write_report(report, Path(out_dir), drawers)))


def _sections(summaries: tuple[BagSummary, ...], budget: MemoryBudget, bases: tuple[hs.OrderBase, ...],
              options: ModelDynamicsOptions | None, use_cache: bool, say: Progress, pool: WorkerPool) -> Section:
    """The replays in `pool`, then every section in order, joined."""
    jobs = _replay_jobs(summaries, budget, bases)
    say(f"{len(jobs)} model replays in {REPLAY_WORKERS} processes: "
        + ", ".join(f"{j.key[0]} {j.key[1]} ({j.variant.label}{', per hold' if j.streamed else ''})" for j in jobs))
    replays = run_replays(jobs, pool if pool.workers == REPLAY_WORKERS else REPLAY_WORKERS)
    with_role = {role: [b for b in summaries if role in b.roles] for role in ("temperature", "vibration", "sweep")}
    parts = [_bags_section(summaries), _temperature(with_role["temperature"], replays),
             _vibration(with_role["vibration"], replays, budget, bases),
             _sweep(with_role["sweep"], replays, budget, bases, use_cache, pool)]
    if options is not None and any(b.run.accel for b in summaries):
        parts.append(_model_dynamics(next(b for b in summaries if b.run.accel), options, say, use_cache, pool))
    return joined(parts)


def _bag_mb(path: Path) -> float:
    files = [path] if path.is_file() else list(path.glob("*.mcap"))
    return sum(f.stat().st_size for f in files) / 1e6


Replays = dict  # (bag name, section) → {variant label → ModelReplay | ReplayFailure}


def _replay_jobs(bags: Sequence[BagSummary], budget: MemoryBudget, bases: tuple[hs.OrderBase, ...]) -> list[ReplayJob]:
    """Every replay the three sections will read, longest first (the batch ends sooner); those
    whose vibration does not fit the budget beside the others reduced to per-hold results."""
    jobs = []
    for b in bags:
        if "temperature" in b.roles:
            jobs += [job((b.name, "temperature"), b.run, b.model.params, b.holds[-1].end_ns, v, vibration=False)
                     for v in (AS_RECORDED, WITHOUT_INTERFERENCE)]
        for section, variants, holds in (("vibration", (AS_RECORDED, WITHOUT_FIT_AND_THERMAL),
                                          [h for h in b.holds if vib.is_paper_point(h)]),
                                         ("sweep", (AS_RECORDED,), list(b.holds))):
            if section in b.roles and holds:
                jobs += [job((b.name, section), b.run, b.model.vibration_params, holds[-1].end_ns, v, vibration=True,
                             dynamics=b.model.dynamics) for v in variants]
    jobs = _streamed_where_needed(jobs, {b.name: b for b in bags}, budget, bases)
    return sorted(jobs, key=lambda j: -j.run.plc.stamps_ns.size)


def _streamed_where_needed(jobs: list[ReplayJob], bags: dict[str, BagSummary], budget: MemoryBudget,
                           bases: tuple[hs.OrderBase, ...]) -> list[ReplayJob]:
    """The whole replays (the report holds them all at once, 32 bytes per sample with the in-band
    copy) kept while their samples add up to at most `budget.chunk_samples`, shortest first; the
    rest as `StreamedHolds` jobs, each worker with its share of the budget."""
    share = dataclasses.replace(budget, memory_mb=max(MEMORY_MB_RANGE[0], budget.memory_mb // REPLAY_WORKERS))
    kept, out = 0, []
    for j in sorted(jobs, key=vibration_samples):
        kept += vibration_samples(j)
        if kept <= budget.chunk_samples:
            out.append(j)
            continue
        b = bags[j.key[0]]
        holds = tuple((i, h) for i, h in enumerate(b.holds) if j.key[1] == "sweep" or vib.is_paper_point(h))
        mounts = tuple(sorted({a.mount for a in b.run.accel.values()}))
        stability = b.run.accel[sweep_topic(b.run)].mount if j.key[1] == "sweep" else None
        out.append(dataclasses.replace(j, streamed=StreamedHolds(holds, mounts, stability, bases, share)))
    return out


def _bags_section(bags: Sequence[BagSummary]) -> Section:
    """What every bag says of itself: where an incomplete one stopped, whether its model is the
    replay's (`analysis.recorded_model`), its rehearsed faults and the PLC's reactions
    (`analysis.report.fault_lines`), and its topics' gaps."""
    stopped = [f"{b.name}: {b.run.stopped.describe()}" for b in bags if b.run.stopped]
    models = [f"{b.name}: {line}" for b in bags if (line := model_check(b.run, b.model.params).finding())]
    faults = [f"{b.name}: {line.strip()}" for b in bags for line in fault_lines(b.run)]   # rehearsed faults
    return Section(rows=tuple(_data_rows(bags)), findings=tuple(stopped + models + faults))


def _data_rows(bags: Sequence[BagSummary]) -> list[PaperRow]:
    rows = []
    for b in bags:
        for s in b.run.stats.values():
            rows.append(PaperRow("data", "—", f"{s.topic} sequence gaps", "msgs", "", b.name,
                                 float(s.sequence_gaps), None, note=f"{s.count} messages"))
            if s.grid_period_ns is not None:
                rows.append(PaperRow("data", "—", f"{s.topic} time-grid gaps (missing on a "
                                     f"{s.grid_period_ns / 1e6:g} ms grid)", "msgs", "", b.name,
                                     float(s.grid_missing), None, note=f"{s.grid_gaps} gaps"))
    return rows


def _temperature(bags: list[BagSummary], replays: Replays) -> Section:
    if not bags:
        return Section(not_compared=("temperature test (Figs 9, 10, 15, 16): no bag with a body probe and "
                                     "holds at several loads (or without accelerometers)",))
    parts = [_thermal_curves(b, replays) for b in bags]
    curves = [c for _, found in parts for c in found]
    findings = []
    if curves and all(thermal.variants_equal(c) for c in curves):
        findings.append("temperature: the model's replays with and without interference fit give the same "
                        "temperatures (its heat sources do not depend on the interference); the paper's "
                        f"Figs 15/16 show a difference ({PAPER_THERMAL.max_probe_difference_c:g} vs "
                        f"{PAPER_THERMAL.max_probe_difference_without_fit_c:g} °C)")
    summary = Section()
    if curves:
        summary = Section(tuple(thermal.summary_rows(curves) + thermal.fig10_rows(curves, bags[0].model.params)),
                          tuple(thermal.figures(curves)))
    return joined([section for section, _ in parts] + [Section(findings=tuple(findings)), summary])


def _thermal_curves(b: BagSummary, replays: Replays) -> tuple[Section, list[thermal.LoadCurve]]:
    """The bag's rows per hold and its load curves (none when a thermal replay failed)."""
    done = replays[(b.name, "temperature")]
    thermal_replays = [done[v.label] for v in (AS_RECORDED, WITHOUT_INTERFERENCE)]
    failed = [r.message for r in thermal_replays if isinstance(r, ReplayFailure)]
    if failed:
        return Section(not_compared=(f"{b.name}: the thermal replays could not be run: {failed[0]}",)), []
    probe = next(iter(b.run.temperature.values()))
    rows, missing, curves = [], [], []
    for h in b.holds:
        curve = thermal.load_curve(b.name, h, probe, thermal_replays)
        if curve is None:
            missing.append(f"{b.name}: hold {h.label}: fewer than 3 probe readings")
            continue
        curves.append(curve)
        rows += thermal.curve_rows(curve)
    return Section(rows=tuple(rows), not_compared=tuple(missing)), curves


def _accel_replays(b: BagSummary, section: str, replays: Replays) -> tuple[dict, Section]:
    """Replays by variant label; a variant the model could not run is reported and left out."""
    out, failed = {}, []
    model = "dynamics" if b.model.dynamics else "excitation"
    for label, result in replays.get((b.name, section), {}).items():
        if isinstance(result, ReplayFailure):
            failed.append(f"{b.name}: the {label} could not be run ({model} vibration model): {result.message}")
        else:
            out[label] = result
    return out, Section(not_compared=tuple(failed))


def _vibration(bags: list[BagSummary], replays: Replays, budget: MemoryBudget,
               bases: tuple[hs.OrderBase, ...]) -> Section:
    cases, parts = [], []
    for b in bags:
        holds = [i for i, h in enumerate(b.holds) if vib.is_paper_point(h)]
        done, failed = _accel_replays(b, "vibration", replays)
        found, said = _cases(b, holds, done, budget, bases) if done else ([], Section())
        cases += found
        parts += [failed, said]
    rows = [r for case in cases for r in vib.case_rows(case, bases)]
    worst = vib.max_error_row(rows)
    missing = () if cases else ("vibration test (Figs 13, 17): no accelerometer holds at 5000 N, 20 rpm "
                                "in a bag that is not a speed sweep",)
    return joined(parts + [Section(tuple(rows + ([worst] if worst else [])), tuple(vib.figures(cases)),
                                   not_compared=missing)])


def _cases(b: BagSummary, holds: list[int], replays, budget: MemoryBudget, bases: tuple[hs.OrderBase, ...],
           stability_topic: str | None = None) -> tuple[list[vib.VibrationCase], Section]:
    """The cases of hold indices `holds`: the bag's measured results beside the replays'; with the
    holds that had no samples, and the findings of the holds cut to the memory budget."""
    cases, missing, cut = [], [], []
    for i in holds:
        h = b.holds[i]
        for topic, acc in b.run.accel.items():
            meas = b.measured.get((topic, i))
            model = {k: _model_result(r, acc.mount, i, h, bases, topic == stability_topic)
                     for k, r in replays.items()}
            if meas is None or any(m is None for m in model.values()):
                missing.append(f"{b.name}: {topic}, hold {h.label}: no samples in the window")
                continue
            cases.append(vib.VibrationCase(b.name, h, topic, acc.mount, meas, model))
            cut += _cut_finding(cases[-1], budget)
    return cases, Section(findings=tuple(cut), not_compared=tuple(missing))


def _model_result(replay: ModelReplay | HoldReplay, mount: str, index: int, hold: Hold,
                  bases: tuple[hs.OrderBase, ...], with_stability: bool) -> HoldResult | None:
    if isinstance(replay, HoldReplay):
        return replay.results.get((index, mount))
    signal = hs.predicted(replay, mount, hold)   # a whole replay: its holds fit the budget
    return None if signal is None else of_signal(signal, hold.speed_rpm, bases, with_stability)


def _cut_finding(case: vib.VibrationCase, budget: MemoryBudget) -> list[str]:
    """The finding of a case whose figures and stability were cut to the budget (none if not cut)."""
    cut = [r for r in case.results() if r.cut]
    if not cut:
        return []
    return [f"{case.bag}: {case.topic}, hold {case.hold.label}: {case.measured.samples / case.measured.sample_rate_hz:.0f} s "
            f"of signal exceed the memory budget ({budget.memory_mb} MiB): peak, RMS and orders are streamed over the "
            f"whole hold; its spectrum figure and its phase trajectory, Poincaré section and Lyapunov exponent use "
            f"the first {min(r.bounded_s for r in cut):.0f} s only"]


def _sweep(bags: list[BagSummary], replays: Replays, budget: MemoryBudget, bases: tuple[hs.OrderBase, ...],
           use_cache: bool = True, pool: WorkerPool | int = 1) -> Section:
    if not bags:
        return Section(not_compared=("speed sweep (Fig. 12): no bag with accelerometers and holds at several speeds",))
    parts = []
    for b in bags:
        done, failed = _accel_replays(b, "sweep", replays)
        parts.append(failed)
        if done:
            topic = sweep_topic(b.run)
            cases, said = _cases(b, list(range(len(b.holds))), done, budget, bases, stability_topic=topic)
            model_rows, cache = _stability_rows(b, [c.hold for c in cases if c.topic == topic], use_cache, pool)
            parts += [said, cache] + [_sweep_case(b, case, topic, bases, model_rows) for case in cases]
    return joined(parts)


def _stability_rows(b: BagSummary, holds: list[Hold], use_cache: bool, pool: WorkerPool | int) -> tuple[dict, Section]:
    """The deterministic model's rows at these holds (`paper.model_sections`, cached) and a Section
    with their cache status; none for no hold."""
    if not holds:
        return {}, Section()
    rows, status = stability_rows(b.model.params, holds, pool, use_cache)
    return rows, Section(cache=(status,))


def _sweep_case(b: BagSummary, case: vib.VibrationCase, topic: str, bases: tuple[hs.OrderBase, ...],
                model_rows: dict) -> Section:
    """A sweep hold's order rows; at the stability topic also its stability rows (the deterministic
    model's from `model_rows`, by operating point) and phase figure."""
    rows = vib.case_rows(case, bases, section="sweep")
    if case.topic != topic:
        return Section(tuple(rows))
    model = case.model[AS_RECORDED.label]
    measured = case.measured.stability
    rows += stab.stability_rows(b.name, case.hold, topic, measured, model.stability)
    rows += stab.deterministic_rows(b.name, case.hold, b.model.params, model_rows[point_of(case.hold)])
    return Section(tuple(rows), (stab.phase_figure(case.hold, topic, measured, model.stability,
                                                   cut_note([case.measured, model])),))


def _model_dynamics(b: BagSummary, options: ModelDynamicsOptions, say: Progress, use_cache: bool = True,
                    pool: WorkerPool | None = None) -> Section:
    """The model's own Fig. 12/13 section for the bag's profile (and the paper profile), cached."""
    from tbm_rig_ros.model.paper_profile import paper_parameters_structure
    say(f"model dynamics at the paper's cases ({len(options.seeds)} chipping seeds of {options.duration_s:g} s per "
        "interference, bearing exponents)")
    base = b.model.vibration_params
    profile = b.run.custom_data.get("model_profile", "physical")
    rigs = {profile: base} if profile == "paper" else {profile: base, "paper": paper_parameters_structure(base)}
    workers = pool if pool is not None and pool.workers == options.workers else options.workers
    rows, figures, findings, status = model_dynamics_part(rigs, options.seeds, options.duration_s, workers, use_cache)
    return Section(rows, figures, findings, cache=(status,))

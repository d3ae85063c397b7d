"""`tbm-rig analyse BAG [BAG ...]`: the measured-vs-model table of one bag, or the paper report from
several (no ROS needed)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tbm_rig_ros.cli._common import UsageError, one_line


def register(sub) -> argparse.ArgumentParser:
    ana = sub.add_parser("analyse", help="measured vs model table from a bag, or the paper report from "
                                          "several (no ROS needed)")
    ana.add_argument("bag", type=Path, nargs="+")
    ana.add_argument("--out", type=Path, help="one bag: also write analysis.txt and analysis.csv here; "
                                              "paper report: its directory (default runs/paper_report)")
    ana.add_argument("--report", action="store_true",
                     help="the paper report (report.html, tables/, figures/) even for one bag")
    ana.add_argument("--profile-file", type=Path, default=None,
                     help="replay this profile file's model (e.g. from tbm-rig calibrate) instead of the "
                          "bag's model_profile (one bag only)")
    ana.add_argument("--rig", default=None,
                     help="one bag of several rigs: the namespace of the rig to analyse (e.g. /cutter_01); "
                          "default: each rig in turn")
    ana.add_argument("--model-seeds", type=int, default=8,
                     help="paper report: chipping seeds of the model's own Fig. 12/13 section (0 leaves it out; "
                          "default 8, about 20 s on two cores)")
    ana.add_argument("--sensitivity-samples", type=int, default=32,
                     help="paper report: Sobol' base samples of the model's sensitivity over the assumed ranges "
                          "(the claims over the ranges and the Assumptions section; a power of 2, default 32: "
                          "1-3 minutes on two cores the first time, then cached; 0 leaves it out)")
    add_no_cache(ana)
    ana.add_argument("--memory-mb", type=int, default=1024,
                     help="resident memory the analysis may use, MiB (default 1024; 256-1048576): bounds the "
                          "chunks signals are read and filtered in, whatever the bag's length; the paper report "
                          "shares it between the processes that read several bags")
    ana.set_defaults(func=run)
    return ana


def add_no_cache(parser: argparse.ArgumentParser) -> None:
    """``--no-cache``, the same for `tbm-rig analyse` and `tbm-rig experiment paper`."""
    parser.add_argument("--no-cache", action="store_true",
                        help="paper report: compute the model-only parts (model dynamics, the sweep's deterministic "
                             "rows, the sensitivity) now, neither reading nor writing the cache (default: read them "
                             "from the user's cache dir, $TBM_RIG_CACHE_DIR or ~/.cache/tbm-rig, if stored there "
                             "for these parameters, code and version)")


def run(args) -> int:
    from tbm_rig_ros.analysis import AnalysisError
    from tbm_rig_ros.analysis.streaming import MemoryBudget
    try:
        budget = MemoryBudget(args.memory_mb)
    except AnalysisError as exc:                    # adds the option's name to the range it breaks
        raise UsageError(f"--memory-mb {args.memory_mb} refused: {exc}") from None
    if len(args.bag) > 1 or args.report:
        if args.profile_file is not None:
            raise UsageError("--profile-file applies to the one-bag table; the paper report replays "
                             "each bag's own model_profile")
        if args.model_seeds == 1 or args.model_seeds < 0:
            raise UsageError(f"--model-seeds {args.model_seeds} refused: 0 (leave the section out) or >= 2")
        return paper_report(args.bag, args.out or Path("runs/paper_report"), args.model_seeds, budget,
                            args.sensitivity_samples, use_cache=not args.no_cache)
    return single_bag(args.bag[0], args.out, args.profile_file, args.rig, budget)


def paper_report(bags: list[Path], out: Path, model_seeds: int = 8, budget=None, sensitivity_samples: int = 32,
                 use_cache: bool = True) -> int:
    """Build the paper report from ``bags`` into ``out``; print its rows with a published number.
    ``model_seeds``: chipping seeds of the model-dynamics section (0: none). ``budget``: the
    ``MemoryBudget`` of ``--memory-mb`` (default 1024 MiB); several bags are read on both cores.
    ``sensitivity_samples``: Sobol' base samples of the sensitivity over the assumed ranges (0: none).
    ``use_cache`` False (``--no-cache``): the model-only parts computed now, the cache left alone."""
    from tbm_rig_ros.analysis.streaming import DEFAULT_BUDGET
    from tbm_rig_ros.paper.report import ModelDynamicsOptions, build_paper_report
    from tbm_rig_ros.paper.rows import rows_text
    options = ModelDynamicsOptions(seeds=tuple(range(model_seeds))) if model_seeds else None
    say = lambda m: print(f"[analyse] {m}", flush=True)  # noqa: E731
    design = _design(sensitivity_samples)
    bands = None if design is None else (lambda: _sensitivity(design, say, use_cache))
    report = build_paper_report(bags, out, progress=say, model_dynamics=options, budget=budget or DEFAULT_BUDGET,
                                sensitivity=bands, use_cache=use_cache)
    with_paper = [r for r in report.rows if r.paper is not None]
    print(f"[analyse] {len(with_paper)} of {len(report.rows)} comparison rows carry a published number "
          f"(all rows: {out / 'tables' / 'comparison.csv'}):")
    print(rows_text(with_paper))
    for line in report.findings + report.not_compared:
        print(f"[analyse] {line}")
    for status in report.cache:
        print(f"[analyse] {status.text()}")
    print(f"[analyse] wrote {len(report.paths)} files; report: {out / 'report.html'}")
    return 0


def _design(samples: int):
    """The sensitivity's design for ``--sensitivity-samples`` (None for 0: left out)."""
    if samples == 0:
        return None
    from tbm_rig_ros.paper.errors import PaperError
    from tbm_rig_ros.paper.sensitivity import Design
    try:
        return Design(sobol_n=samples)
    except PaperError as exc:
        raise UsageError(f"--sensitivity-samples {samples} refused: {exc} (or 0 to leave it out)") from None


def _sensitivity(design, say, use_cache: bool = True):
    """The physical profile's sensitivity over the assumed ranges (cached unless ``use_cache`` is False)."""
    from tbm_rig_ros.paper.sensitivity import sensitivity
    result = sensitivity("physical", design, use_cache=use_cache, progress=say)
    say(f"sensitivity over the assumed ranges: {'cached' if result.cached else f'{result.seconds:.0f} s'}")
    return result


def single_bag(bag: Path, out: Path | None, profile_file: Path | None = None, rig: str | None = None,
               budget=None) -> int:
    """Print one bag's measured-vs-model table; also write it under ``out`` if given.
    ``profile_file``: the model of that file instead of the bag's ``model_profile``. A bag of
    several rigs: the table of ``rig``, or of each rig in turn (written under ``out/<rig>``)."""
    from tbm_rig_ros.analysis import AnalysisError
    from tbm_rig_ros.analysis.recorded import bag_rig_namespaces
    from tbm_rig_ros.model.profile_file import load_profile_file
    loaded = None if profile_file is None else load_profile_file(profile_file)
    rigs = bag_rig_namespaces(bag) if rig is None else (rig,)
    if loaded is not None:
        print(f"[analyse] model: profile file {profile_file} ({loaded.base.value} profile with "
              f"{', '.join(loaded.values())} set; {loaded.provenance})")
    if len(rigs) <= 1:
        return _one_rig(bag, out, loaded, rig, budget)
    codes = []
    for name in rigs:
        print(f"[analyse] rig {name} ({rigs.index(name) + 1} of {len(rigs)})")
        try:
            codes.append(_one_rig(bag, None if out is None else out / name.strip("/").replace("/", "_"), loaded,
                                  name, budget))
        except AnalysisError as exc:            # one rig that cannot be analysed does not stop the others
            print(f"tbm-rig analyse: {one_line(exc)}", file=sys.stderr)
            codes.append(exc.exit_code)
    return max(codes)


def _one_rig(bag: Path, out: Path | None, loaded, rig: str | None, budget=None) -> int:
    """One rig's table printed (and written under ``out``); an `AnalysisError` if it fails."""
    from tbm_rig_ros.analysis import analyse_bag, analysis_text, write_analysis
    from tbm_rig_ros.analysis.streaming import DEFAULT_BUDGET
    analysis = analyse_bag(bag, loaded, rig, budget or DEFAULT_BUDGET)
    print(analysis_text(analysis))
    if out is not None:
        paths = write_analysis(analysis, out)
        print(f"[analyse] wrote {', '.join(str(p) for p in paths)}")
    return 0

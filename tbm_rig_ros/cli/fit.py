"""`tbm-rig fit`: ISO 286 limit deviations and fits, optionally against an ISO 492 bearing bore.

    tbm-rig fit 30H7/p6            hole and shaft limit deviations, min/max interference
    tbm-rig fit 50p6               one zone
    tbm-rig fit --bearing 30p6     the cone bore (ISO 492, metric tapered roller, Normal) on p6
    tbm-rig fit --bearing --class 6X 30p6

Deviations and interference in µm; interference = shaft − hole, negative = clearance.

``--json`` prints one JSON object:

* a fit: ``{"nominal_mm", "hole": {"zone", "upper_um", "lower_um"}, "shaft": {...},
  "min_interference_um", "max_interference_um", "kind"}``; with ``--bearing`` the hole zone is
  the bore (e.g. ``"bore Δdmp ISO 492 normal"``);
* one zone: ``{"nominal_mm", "<zone>": {"feature", "upper_um", "lower_um"}}``, keyed by the zone
  (e.g. ``"p6"``), ``feature`` being ``"hole"`` or ``"shaft"``.

Bad input exits with status 2 and one line on stderr naming the field and the allowed values.
"""

from __future__ import annotations

import argparse
import json

from tbm_rig_ros.cli._common import add_subcommand, run_verb, standalone_parser
from tbm_rig_ros.model.errors import ModelInputError
from tbm_rig_ros.model.fits import (
    Fit,
    ToleranceZone,
    bearing_fit,
    fit,
    parse_fit,
    parse_zone,
    tolerance,
)
from tbm_rig_ros.model.fits.iso286 import grade_label

__all__ = ["main", "register", "run"]

_PROG = "tbm-rig fit"


def register(subparsers) -> argparse.ArgumentParser:
    """Add the ``fit`` subcommand to an ``argparse`` sub-parser collection."""
    return add_subcommand(subparsers, "fit", "ISO 286 limits and fits (µm), ISO 492 bearing bore", __doc__, _add_arguments)


def main(argv: list[str] | None = None) -> int:
    """Run ``tbm-rig fit`` with ``argv`` (the arguments after ``fit``); return the exit status."""
    return run_verb(_PROG, run, standalone_parser(_PROG, __doc__, _add_arguments).parse_args(argv))


def run(args: argparse.Namespace) -> int:
    """Evaluate the parsed arguments; print the result; return the exit status (bad input: a
    `ModelInputError`, exit code 2)."""
    result = _evaluate(args.spec, args.bearing, args.tolerance_class)
    print(json.dumps(_as_json(result), ensure_ascii=False) if args.json else _as_text(result))
    return 0


def _add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("spec", help="a fit '30H7/p6', or one zone '50p6' / '30H7'")
    parser.add_argument("--bearing", action="store_true",
                        help="use the ISO 492 bore of a metric tapered roller bearing as the hole "
                             "(spec is then a shaft zone, e.g. '30p6')")
    parser.add_argument("--class", dest="tolerance_class", default=None, metavar="CLASS",
                        help="ISO 492 tolerance class with --bearing: normal (default), 6X, 5")
    parser.add_argument("--json", action="store_true", help="print JSON (shape: see description)")
    parser.set_defaults(func=run)


def _evaluate(spec: str, bearing: bool, tolerance_class: str | None) -> Fit | ToleranceZone:
    if tolerance_class is not None and not bearing:
        raise ModelInputError(f"--class applies only with --bearing, got --class {tolerance_class!r}")
    if bearing:
        if "/" in spec:
            raise ModelInputError("spec with --bearing must be one shaft zone such as '30p6', "
                                  f"got {spec!r}")
        nominal_mm, letter, grade = parse_zone(spec)
        return bearing_fit(nominal_mm, f"{letter}{grade_label(grade)}", tolerance_class or "normal")
    if "/" in spec:
        return fit(*parse_fit(spec))
    nominal_mm, letter, grade = parse_zone(spec)
    return tolerance(nominal_mm, f"{letter}{grade_label(grade)}")


def _um(value: float) -> str:
    return "0" if value == 0 else f"{value:+g}"


def _mm(value: float) -> str:
    return f"{value:.5f}".rstrip("0").rstrip(".")


def _zone_line(role: str, zone: ToleranceZone) -> str:
    return (f"  {role:<5} {zone.zone}: upper {_um(zone.upper_um)} µm, lower {_um(zone.lower_um)} µm"
            f"  ({_mm(zone.min_size_mm)} … {_mm(zone.max_size_mm)} mm)")


def _as_text(result: Fit | ToleranceZone) -> str:
    if isinstance(result, ToleranceZone):
        return "\n".join([f"{result.nominal_mm:g}{result.zone} (ISO 286)",
                          _zone_line(_feature(result), result)])
    hole, shaft = result.hole, result.shaft
    iso_hole = " " not in hole.zone
    header = (f"{hole.nominal_mm:g}{hole.zone}/{shaft.zone} (ISO 286)" if iso_hole
              else f"{hole.nominal_mm:g} mm {hole.zone} on {shaft.zone} (ISO 286 shaft)")
    return "\n".join([
        header,
        _zone_line("hole", result.hole),
        _zone_line("shaft", result.shaft),
        f"  interference: min {_um(result.min_interference_um)} µm, max "
        f"{_um(result.max_interference_um)} µm (negative = clearance): {result.kind.value} fit",
    ])


def _as_json(result: Fit | ToleranceZone) -> dict:
    if isinstance(result, ToleranceZone):
        return {"nominal_mm": result.nominal_mm,
                result.zone: {"feature": _feature(result), "upper_um": result.upper_um,
                              "lower_um": result.lower_um}}
    return {
        "nominal_mm": result.hole.nominal_mm,
        "hole": {"zone": result.hole.zone, "upper_um": result.hole.upper_um,
                 "lower_um": result.hole.lower_um},
        "shaft": {"zone": result.shaft.zone, "upper_um": result.shaft.upper_um,
                  "lower_um": result.shaft.lower_um},
        "min_interference_um": result.min_interference_um,
        "max_interference_um": result.max_interference_um,
        "kind": result.kind.value,
    }


def _feature(zone: ToleranceZone) -> str:
    return "hole" if zone.zone[0].isupper() else "shaft"


if __name__ == "__main__":
    raise SystemExit(main())

"""`tbm-rig calibrate {thermal,modal,clearance}`: fit the model to recorded bags or measurements (no ROS needed).

`tbm-rig calibrate thermal BAG [BAG ...] --out profile.yaml` fits the heat scale and the
conductances to ambient (`analysis.calibrate.FITTED_PARAMETERS`) to every probe reading of the bags
(rises and cool-downs), prints each fitted value with its 1-sigma uncertainty (a block bootstrap
over the holds and cool-downs, at least the Jacobian's, with the probe lag's uncertainty
`--probe-lag-sigma-s` in quadrature; `analysis.calibrate`), and writes a profile file that the
simulator (`-p profile_file:=...`) and the analyser (`tbm-rig analyse --profile-file ...`) accept.

`tbm-rig calibrate modal BAG --out structure.yaml [--base-structure FILE] [--band LOW HIGH]
[--max-modes N]` identifies the rig's operating modes from the bag's accelerometer records
(output-only: FDD peaks, EFDD damping, tones of the rotation orders rejected; `analysis.modal`),
prints them beside the base mode each one replaces, and writes a structure file
(`model.structure`; the simulator takes it as `-p structure_file:=...`) whose matched modes carry
the identified natural frequency and damping ratio. Modal masses and shape coefficients stay the
base structure's (default: the packaged one): an operating record gives no modal mass.

`tbm-rig calibrate clearance (--endplay-um E | --rolling-torque-n-m T [--speed-rpm N]) [--out FILE]
[--base P]` turns a measurement on the assembled cutter into the pair's adjusted clearance c0
(`fit.adjusted_clearance_m`): from the axial play e_a, c0 = e_a tan(alpha_m) (`model.assembly`; a
negative endplay is a preload); from the rolling torque of the pair without radial load and without
seals, the c0 whose SKF friction moment at the pair's preload is T (`model.mounting`; only a preload,
c0 < 0, can be found so). Prints c0 in µm and the relation used; with --out, writes a profile file that
sets `fit.adjusted_clearance_m` (kind `assumed`, the project has no kind for a measurement on the
user's rig; its source names the measurement and the date).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tbm_rig_ros.cli._common import UsageError, profile_choices, run_verb


def register(sub) -> argparse.ArgumentParser:
    cal = sub.add_parser("calibrate", help="fit the model to recorded bags: a profile file (thermal) or a "
                         "structure file (modal); no ROS needed",
                         description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    what = cal.add_subparsers(dest="what", metavar="{thermal,modal,clearance}")
    thermal = what.add_parser("thermal", help="heat scale and conductances to ambient from the probe history")
    thermal.add_argument("bag", type=Path, nargs="+")
    thermal.add_argument("--out", type=Path, required=True, help="the profile file to write (YAML)")
    thermal.add_argument("--base", choices=profile_choices(), default="physical",
                         help="the profile the fitted values override (default: physical)")
    thermal.add_argument("--probe-lag-s", type=float, default=None,
                         help="time constant of the probe (s); default: the project's probe model (8 s)")
    thermal.add_argument("--probe-lag-sigma-s", type=float, default=None,
                         help="1-sigma uncertainty of the probe lag (s), propagated into every sigma; default: "
                              "half the median interval between readings")
    thermal.add_argument("--ambient-c", type=float, default=None,
                         help="ambient temperature (°C); default: each bag's first probe reading")
    thermal.add_argument("--probe-topic", default=None, help="the probe's topic when a bag has several")
    _measured_clearance_options(thermal, required=False)
    thermal.set_defaults(func=run_thermal)
    _register_modal(what)
    _register_clearance(what)
    cal.set_defaults(func=lambda args: _usage(cal))
    return cal


def _usage(parser: argparse.ArgumentParser) -> int:
    parser.print_help()
    return 2


def run_thermal(args) -> int:
    from tbm_rig_ros.analysis.calibrate import DEFAULT_PROBE_LAG_S, calibrate_thermal, calibration_text
    from tbm_rig_ros.model.profile_file import write_profile_file
    lag = DEFAULT_PROBE_LAG_S if args.probe_lag_s is None else args.probe_lag_s
    measured = ()
    if args.endplay_um is not None or args.rolling_torque_n_m is not None:
        c0, how, source = _measured_clearance(args)
        print(f"[calibrate] the pair's clearance held at the measured c0 = {c0 * 1e6:.3f} um: {how}")
        from tbm_rig_ros.model.profile_file import Override
        from tbm_rig_ros.model.provenance import Kind
        measured = (Override("fit.adjusted_clearance_m", c0, None, Kind.ASSUMED, source),)
    result = calibrate_thermal(args.bag, base=args.base, probe_lag_s=lag, ambient_c=args.ambient_c,
                               probe_topic=args.probe_topic, probe_lag_sigma_s=args.probe_lag_sigma_s,
                               measured=measured)
    path = write_profile_file(result.profile_file(), args.out)
    print(calibration_text(result))
    for warning in result.warnings:
        print(f"tbm-rig calibrate: WARNING: {warning}", file=sys.stderr)
    print(f"[calibrate] wrote {path}")
    return 0


BAND_HZ_HELP, MAX_MODES_HELP = "3 500", "8"
"""The defaults of `analysis.modal` (DEFAULT_BAND_HZ, DEFAULT_MAX_MODES), named here without importing
it (scipy) when the parser is built; a test holds them equal."""


def _register_modal(what) -> None:
    modal = what.add_parser("modal", help="natural frequencies and damping ratios of the rig's modes from the "
                            "accelerometer records (FDD/EFDD), written into a structure file")
    modal.add_argument("bag", type=Path)
    modal.add_argument("--out", type=Path, required=True, help="the structure file to write (YAML)")
    modal.add_argument("--base-structure", type=Path, default=None,
                       help="the structure whose modes the identified ones replace (default: the packaged one)")
    modal.add_argument("--band", type=float, nargs=2, metavar=("LOW", "HIGH"), default=None,
                       help=f"the band searched for modes, Hz (default: {BAND_HZ_HELP})")
    modal.add_argument("--max-modes", type=int, default=None,
                       help=f"at most this many modes, the most prominent (default: {MAX_MODES_HELP})")
    modal.set_defaults(func=run_modal)


def run_modal(args) -> int:
    from tbm_rig_ros.analysis import modal
    from tbm_rig_ros.model.structure import default_structure, load_structure_file, write_structure_file
    band = modal.DEFAULT_BAND_HZ if args.band is None else tuple(args.band)
    max_modes = modal.DEFAULT_MAX_MODES if args.max_modes is None else args.max_modes
    modal.check_options(band, max_modes)
    base = default_structure() if args.base_structure is None else load_structure_file(args.base_structure)
    found = modal.identify_from_bag(args.bag, band_hz=band, max_modes=max_modes)
    matching = modal.match_modes(found.modes, base)
    structure = modal.structure_from_identification(found, base, str(args.bag))
    path = write_structure_file(structure, args.out)
    print(modal.identification_text(found, matching))
    for m in matching.unmatched:
        print(f"tbm-rig calibrate: WARNING: the mode at {m.frequency_hz:.2f} Hz matches no base mode within "
              f"x{modal.MAX_FREQUENCY_RATIO:g} of its frequency; not written", file=sys.stderr)
    print(f"[calibrate] wrote {path}")
    return 0


def _register_clearance(what) -> None:
    clearance = what.add_parser("clearance", help="the pair's adjusted clearance c0 from a measured endplay or "
                                "rolling torque (optionally written into a profile file)")
    _measured_clearance_options(clearance, required=True)
    clearance.add_argument("--out", type=Path, default=None, help="the profile file to write (YAML)")
    clearance.add_argument("--base", choices=profile_choices(), default="physical",
                           help="the profile the clearance overrides (default: physical)")
    clearance.set_defaults(func=run_clearance)


def _measured_clearance_options(parser: argparse.ArgumentParser, required: bool) -> None:
    measured = parser.add_mutually_exclusive_group(required=required)
    measured.add_argument("--endplay-um", type=float, default=None,
                          help="the pair's measured axial play, µm (negative: a preload): sets its clearance c0")
    measured.add_argument("--rolling-torque-n-m", type=float, default=None,
                          help="the pair's rolling torque at set-up without radial load and without seals, N m: "
                               "sets its clearance c0")
    parser.add_argument("--speed-rpm", type=float, default=20.0,
                        help="the speed the rolling torque was measured at (default: 20 rpm)")


def _measured_clearance(args) -> tuple[float, str, str]:
    """(c0 in m, the relation used, the provenance text) from --endplay-um or --rolling-torque-n-m."""
    import datetime
    import math
    from tbm_rig_ros.model.assembly import clearance_from_endplay_m, max_endplay_m
    from tbm_rig_ros.model.mounting import clearance_from_rolling_torque_m
    from tbm_rig_ros.model.profiles import profile_parameters
    params = profile_parameters(args.base)
    alpha = params.geometry.mean_contact_angle_rad
    if args.endplay_um is not None:
        limit_um = max_endplay_m(params.geometry) * 1e6
        if not (math.isfinite(args.endplay_um) and abs(args.endplay_um) <= limit_um):
            raise UsageError(f"--endplay-um must be in [{-limit_um:.1f}, {limit_um:.1f}] um (an adjusted clearance "
                             f"within +-200 um), got {args.endplay_um:g}")
        c0 = clearance_from_endplay_m(args.endplay_um * 1e-6, params.geometry)
        how = (f"c0 = e_a tan(alpha_m) = {args.endplay_um:g} um x tan({math.degrees(alpha):.2f} deg) "
               f"(model.assembly.clearance_from_endplay_m)")
        measured = f"endplay {args.endplay_um:g} um"
    else:
        c0 = clearance_from_rolling_torque_m(args.rolling_torque_n_m, args.speed_rpm, params)
        how = (f"c0: SKF friction moment of the pair at no radial load and the preload of c0 = "
               f"{args.rolling_torque_n_m:g} N m at {args.speed_rpm:g} rpm, seals excluded "
               f"(model.mounting.clearance_from_rolling_torque_m)")
        measured = f"rolling torque {args.rolling_torque_n_m:g} N m at {args.speed_rpm:g} rpm"
    return c0, how, f"measured: {measured} on {datetime.date.today().isoformat()} (tbm-rig calibrate)"


def run_clearance(args) -> int:
    from tbm_rig_ros.model.profile_file import Override, ProfileFile, write_profile_file
    from tbm_rig_ros.model.profiles import Profile
    from tbm_rig_ros.model.provenance import Kind
    c0, how, source = _measured_clearance(args)
    print(f"adjusted clearance c0 = {c0 * 1e6:.3f} um ({'preload' if c0 < 0 else 'clearance'})")
    print(how)
    if args.out is not None:
        profile = ProfileFile(Profile.parse(args.base), source,
                              (Override("fit.adjusted_clearance_m", c0, None, Kind.ASSUMED, source),),
                              {"relation": how})
        print(f"[calibrate] wrote {write_profile_file(profile, args.out)}")
    return 0


def main(argv: list[str] | None = None) -> int:
    """`python -m tbm_rig_ros.cli.calibrate {thermal,modal,clearance} ...`, as `tbm-rig calibrate ...`."""
    parser = argparse.ArgumentParser(prog="tbm-rig")
    register(parser.add_subparsers())
    args = parser.parse_args(["calibrate", *(sys.argv[1:] if argv is None else argv)])
    return run_verb("tbm-rig calibrate", args.func, args)


if __name__ == "__main__":
    raise SystemExit(main())

"""`tbm-rig record`: the recorder node in this process, options modelled on `ros2 bag record`.

    tbm-rig record -o runs/bag1 /rig/sensors/dh5980_x/accel /rig/plc/state
    tbm-rig record -o runs/bag2 --all --exclude '^/rosout$'
    tbm-rig record -o runs/bag3 --regex '^/rig/sensors/' --compression zstd --custom-data rig=A

Topics appearing later are picked up. Ctrl-C (SIGINT) or SIGTERM closes the bag and prints
the per-topic received / written / lost summary. Anything after `--ros-args` goes to rcl.
"""

from __future__ import annotations

import argparse
import re

from tbm_rig_ros.cli._common import UsageError, add_subcommand, run_verb, split_ros_args, standalone_parser
from tbm_rig_ros.launch.rcl_syntax import ros_args

__all__ = ["main", "register", "ros_arguments"]

_PROG = "tbm-rig record"


def _regex(value: str) -> str:
    try:
        re.compile(value)
    except re.error as exc:
        raise argparse.ArgumentTypeError(f"{value!r} is not a regular expression: {exc}") from None
    return value


def _non_negative(kind):
    def parse(value: str):
        number = kind(value)
        if number < 0:
            raise argparse.ArgumentTypeError(f"{value!r} must be >= 0")
        return number
    return parse


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("topics", nargs="*", metavar="TOPIC", help="topics to record")
    parser.add_argument("-o", "--output", required=True,
                        help="bag directory to create ('{stamp}' becomes the local time)")
    parser.add_argument("-a", "--all", action="store_true", help="record every topic")
    parser.add_argument("-e", "--regex", type=_regex, default="",
                        help="also record topics matching this regular expression")
    parser.add_argument("-x", "--exclude", type=_regex, default=None,
                        help="do not record topics matching this (applies to --all/--regex); "
                             "default excludes /rosout and /parameter_events")
    parser.add_argument("--qos-profile-overrides-path", default="", metavar="FILE",
                        help="YAML: topic -> {reliability, durability, history, depth}")
    parser.add_argument("-b", "--max-bag-size", type=_non_negative(int), default=0, metavar="BYTES",
                        help="split at this file size (0: never)")
    parser.add_argument("-d", "--max-bag-duration", type=_non_negative(float), default=0.0,
                        metavar="S", help="split after this many seconds (0: never)")
    parser.add_argument("--compression", choices=["none", "zstd", "lz4"], default="none",
                        help="MCAP chunk compression")
    parser.add_argument("--custom-data", nargs="+", default=[], metavar="KEY=VALUE",
                        help="stored in metadata.yaml custom_data")
    parser.add_argument("--flush-period", type=float, default=0.25, metavar="S",
                        help="bound on data lost if killed (s of log time)")


def register(subparsers) -> argparse.ArgumentParser:
    """Add the ``record`` subcommand to an ``argparse`` sub-parser collection."""
    parser = add_subcommand(subparsers, "record", "record topics to a rosbag2-compatible bag", __doc__,
                            add_arguments)
    parser.set_defaults(func=run)
    return parser


def ros_arguments(args: argparse.Namespace) -> list[str]:
    """The `--ros-args -p name:=value ...` that give the recorder node these options; a
    `UsageError` (a ValueError, exit code 2) for a --custom-data that is not KEY=VALUE."""
    for pair in args.custom_data:
        if "=" not in pair or not pair.partition("=")[0].strip():
            raise UsageError(f"--custom-data {pair!r} is not KEY=VALUE")
    params = {
        # a ROS array parameter cannot be empty: [""] is the recorder's "none"
        "output": args.output, "topics": args.topics or [""], "all_topics": args.all,
        "regex": args.regex, "qos_overrides_path": args.qos_profile_overrides_path,
        "max_bag_size_bytes": int(args.max_bag_size),
        "max_bag_duration_sec": float(args.max_bag_duration),
        "compression": args.compression, "custom_data": args.custom_data or [""],
        "flush_period_sec": float(args.flush_period),
    }
    if args.exclude is not None:
        params["exclude_regex"] = args.exclude
    return ros_args(params)


def run(args: argparse.Namespace, extra_ros_args: list[str] | None = None) -> int:
    node_args = ["tbm-rig-record", *ros_arguments(args), *(extra_ros_args or [])]   # refused before ROS starts
    from tbm_rig_ros.nodes import recorder
    return recorder.main(node_args)


def main(argv: list[str] | None = None) -> int:
    import sys
    argv, extra = split_ros_args(sys.argv[1:] if argv is None else argv)
    args = standalone_parser(_PROG, __doc__, add_arguments).parse_args(argv)
    return run_verb(_PROG, lambda parsed: run(parsed, extra), args)


if __name__ == "__main__":
    raise SystemExit(main())

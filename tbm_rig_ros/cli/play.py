"""`tbm-rig play`: play a bag into the ROS graph, like `ros2 bag play` (runs the player node).

    tbm-rig play bags/sample/bag                      all topics, recorded timing
    tbm-rig play bags/sample/bag --rate 5 --loop      five times faster, again and again
    tbm-rig play BAG --start-offset 2 --duration 5 --topics /rig/plc/state /clock
    tbm-rig play BAG --remap /rig/plc/state:=/replay/plc --clock 100

Exits when the bag has been played (never with --loop); Ctrl-C stops at once (status 130). Bad
options exit with status 2 and a line naming the option and the value; so does a bag that cannot be
read or whose first message on a played topic does not match its schema (checked before ROS starts).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from tbm_rig_ros.bag import BagReader
from tbm_rig_ros.cli._common import add_subcommand, run_verb, standalone_parser
from tbm_rig_ros.launch.rcl_syntax import ros_args
from tbm_rig_ros.transport import play

__all__ = ["main", "node_args", "register", "run"]

_PROG = "tbm-rig play"


def register(subparsers) -> argparse.ArgumentParser:
    """Add the ``play`` subcommand to an ``argparse`` sub-parser collection."""
    return add_subcommand(subparsers, "play", "play a bag into the graph (like ros2 bag play)", __doc__, _add_arguments)


def main(argv: list[str] | None = None) -> int:
    """Run ``tbm-rig play`` with ``argv`` (the arguments after ``play``); return the exit status."""
    return run_verb(_PROG, run, standalone_parser(_PROG, __doc__, _add_arguments).parse_args(argv))


def _rate(text: str) -> float:
    try:
        return play.check_rate(float(text))
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc) if isinstance(exc, play.PlayError)
                                         else f"rate {text!r} is not a number") from None


def _non_negative(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"{text!r} must be >= 0")
    return value


def _add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("bag", type=Path, help="bag directory or .mcap file")
    parser.add_argument("-r", "--rate", type=_rate, default=1.0,
                        help=f"bag seconds per wall second ({play.MIN_RATE:g}–{play.MAX_RATE:g}, default 1)")
    parser.add_argument("-l", "--loop", action="store_true", help="play again and again until Ctrl-C")
    parser.add_argument("--start-offset", type=_non_negative, default=0.0, metavar="SEC",
                        help="skip this much bag time after the first message")
    parser.add_argument("--duration", type=_non_negative, default=0.0, metavar="SEC",
                        help="play this much bag time (0: to the end)")
    parser.add_argument("--topics", nargs="+", default=[], metavar="TOPIC", help="topics to play (default: all)")
    parser.add_argument("-m", "--remap", nargs="+", default=[], metavar="FROM:=TO",
                        help="publish bag topic FROM on TO")
    parser.add_argument("--clock", type=_non_negative, nargs="?", const=40.0, default=None, metavar="HZ",
                        help="publish /clock at HZ (default 40; 0: before every message); "
                             "a bag's recorded /clock is played instead")
    parser.add_argument("--wait-for-subscribers", type=int, default=0, metavar="N",
                        help="start once every played topic has N matched subscribers")
    parser.set_defaults(func=run)


def node_args(args: argparse.Namespace) -> list[str]:
    """The player node's command line (``--ros-args -p ...``) for the parsed options."""
    params = {"bag": str(args.bag), "rate": float(args.rate), "loop": args.loop,
              "start_offset_sec": float(args.start_offset),
              "playback_duration_sec": float(args.duration),
              "wait_for_subscribers": int(args.wait_for_subscribers)}
    if args.topics:
        params["topics"] = list(args.topics)
    if args.remap:
        params["remap"] = list(args.remap)
    if args.clock is not None:
        params["clock"], params["clock_rate_hz"] = True, float(args.clock)
    return [_PROG, *ros_args(params)]


def run(args: argparse.Namespace) -> int:
    """Check the options, then play in this process; return the exit status. A bad option
    (`PlayError`) or bag (`BagError`) is raised before ROS starts: exit code 2."""
    play.parse_remaps(args.remap)
    if args.wait_for_subscribers < 0:
        raise play.PlayError(f"--wait-for-subscribers {args.wait_for_subscribers} must be >= 0")
    with BagReader(args.bag) as bag:
        play.check_bag(bag, play.select_topics(bag.topics, args.topics))
    from tbm_rig_ros.nodes import player
    return player.main(node_args(args))


if __name__ == "__main__":
    raise SystemExit(main())

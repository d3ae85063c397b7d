"""`tbm-rig bag info|recover`: inspect and repair bag directories (no ROS needed).

``cli`` calls :func:`register`; :func:`main` runs the ``bag`` command alone (tests).
A bag that is missing, malformed or damaged beyond repair exits with status 2 (a `BagError`, bad
input) and one line on stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from tbm_rig_ros.cli._common import run_verb


def register(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``bag`` with its ``info`` and ``recover`` subcommands to ``subparsers``."""
    bag = subparsers.add_parser("bag", help="inspect (info) and repair (recover) bags")
    bag.set_defaults(func=lambda args: _usage(bag))
    verbs = bag.add_subparsers(title="bag commands")
    info = verbs.add_parser("info", help="print what a bag holds, like `ros2 bag info`")
    info.add_argument("bag", type=Path, help="bag directory or .mcap file")
    info.set_defaults(func=_cmd_info)
    recover = verbs.add_parser(
        "recover", help="rebuild truncated or damaged .mcap files (originals kept as *.damaged)")
    recover.add_argument("bag", type=Path, help="bag directory or .mcap file")
    recover.set_defaults(func=_cmd_recover)
    return bag


def _usage(parser: argparse.ArgumentParser) -> int:
    parser.print_help(sys.stderr)
    return 2


def _cmd_info(args: argparse.Namespace) -> int:
    from tbm_rig_ros.bag import bag_info

    sys.stdout.write(bag_info(args.bag))
    return 0


def _cmd_recover(args: argparse.Namespace) -> int:
    from tbm_rig_ros.bag import recover_bag

    print(recover_bag(args.bag).describe())
    return 0


def main(argv: list[str] | None = None) -> int:
    """Run ``tbm-rig bag ...`` with ``argv`` (a leading ``"bag"`` is optional)."""
    parser = argparse.ArgumentParser(prog="tbm-rig")
    register(parser.add_subparsers())
    argv = list(sys.argv[1:] if argv is None else argv)
    args = parser.parse_args(argv if argv[:1] == ["bag"] else ["bag", *argv])
    return run_verb("tbm-rig bag", args.func, args)


if __name__ == "__main__":
    sys.exit(main())


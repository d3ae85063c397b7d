"""What every `tbm-rig` subcommand module shares: the same parser as a subcommand and standalone."""

from __future__ import annotations

import argparse
from typing import Callable

AddArguments = Callable[[argparse.ArgumentParser], None]


def add_subcommand(subparsers, name: str, help_text: str, doc: str | None,
                   add_arguments: AddArguments) -> argparse.ArgumentParser:
    """`tbm-rig NAME ...`: the subcommand's parser, with the module docstring as description."""
    parser = subparsers.add_parser(name, help=help_text, description=doc,
                                   formatter_class=argparse.RawDescriptionHelpFormatter)
    add_arguments(parser)
    return parser


def one_line(exc: BaseException) -> str:
    """An error's text on one line (messages may wrap or quote multi-line details)."""
    return " ".join(str(exc).split())


def split_ros_args(argv: list[str]) -> tuple[list[str], list[str]]:
    """(the verb's own arguments, what follows `--ros-args`), as a node's command line has them."""
    if "--ros-args" not in argv:
        return list(argv), []
    i = argv.index("--ros-args")
    return list(argv[:i]), list(argv[i + 1:])


def standalone_parser(prog: str, doc: str | None, add_arguments: AddArguments) -> argparse.ArgumentParser:
    """The same parser for `python -m tbm_rig_ros.cli_NAME` and the module's `main(argv)`."""
    parser = argparse.ArgumentParser(prog=prog, description=doc,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    add_arguments(parser)
    return parser

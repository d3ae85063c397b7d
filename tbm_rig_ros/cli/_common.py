"""What every `tbm-rig` subcommand module shares: the same parser as a subcommand and standalone,
and the one place errors become exit codes (:func:`run_verb`).

Exit codes, the same for every verb (``tbm_rig_ros.errors``; docs/architecture.md, "Errors"):
0 success, 1 failure, 2 usage or bad input, 130 interrupted.
"""

from __future__ import annotations

import argparse
import sys
from typing import Callable

from tbm_rig_ros.errors import EXIT_FAILURE, EXIT_INTERRUPTED, EXIT_USAGE, RigError

AddArguments = Callable[[argparse.ArgumentParser], None]
Verb = Callable[[argparse.Namespace], int]

# An OSError naming a path that is not there (or not the kind of file asked for) is bad input; any
# other (permissions, a full disk, a broken pipe) is a failure.
_MISSING_PATH = (FileNotFoundError, IsADirectoryError, NotADirectoryError)


class UsageError(RigError, ValueError):
    """A combination of options or a value a verb refuses before doing anything: exit code 2."""

    exit_code = EXIT_USAGE


def exit_code(exc: BaseException) -> int | None:
    """The exit status of an error reported in one line: a `RigError`'s own ``exit_code``, 2 for a
    missing path, 1 for any other OSError; None for anything else (a bug: it keeps its traceback)."""
    if isinstance(exc, RigError):
        return exc.exit_code
    if isinstance(exc, OSError):
        return EXIT_USAGE if isinstance(exc, _MISSING_PATH) else EXIT_FAILURE
    return None


def run_verb(prog: str, func: Verb, args: argparse.Namespace) -> int:
    """Run one verb: its exit status, or, for an error of the project (`exit_code`), one line
    ``PROG: message`` on stderr and the error's code; Ctrl-C: ``tbm-rig: interrupted`` and 130.
    The one catch of the command line: verbs only catch what they add information to."""
    try:
        return func(args)
    except KeyboardInterrupt:
        # Ctrl-C is a normal way to stop: whatever was running has closed its files on the way
        # out (graphs are stopped by the launcher, bags closed by the recorder), so no traceback.
        print("tbm-rig: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Exception as exc:
        code = exit_code(exc)
        if code is None:
            raise
        print(f"{prog}: {one_line(exc)}", file=sys.stderr)
        return code


def profile_choices() -> list[str]:
    """The values `--profile` (and `calibrate --base`) accept: those of `model.profiles.Profile`."""
    from tbm_rig_ros.model.profiles import Profile
    return [profile.value for profile in Profile]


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

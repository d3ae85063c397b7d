"""`tbm-rig`: the project's command line, one module per verb (as ``ros2bag``'s ``verb/``).

========== ==================================================================
module     verb
========== ==================================================================
``up``         ``tbm-rig up``: start a node graph (``--without``, ``--only``, ``--wall-clock``)
``experiment`` ``tbm-rig experiment [paper]``: run programmes, record, analyse
``analyse``    ``tbm-rig analyse BAG [BAG ...]``: measured vs model, or the paper report
``calibrate``  ``tbm-rig calibrate thermal BAG [BAG ...]``: fit the model, write a profile file;
               ``tbm-rig calibrate modal BAG``: identify the rig's modes, write a structure file
``model``      ``tbm-rig model``: the model's analogues of Figs 5–7, 9–11, Section 2.1
``dynamics``   ``tbm-rig dynamics [--json]``: the model's analogues of Figs 12 and 13
``fit``        ``tbm-rig fit``: ISO 286 / ISO 492 fits
``bag``        ``tbm-rig bag info|recover``
``play``       ``tbm-rig play``: play a bag into the graph
``record``     ``tbm-rig record``: record topics to a bag
``bridge``     ``tbm-rig bridge``: serve the rig's topics live to Foxglove / Lichtblick
``hil``        ``tbm-rig hil check NODE``: judge a device against the topic contract
``_common``    what every verb shares (parsers, one-line errors)
========== ==================================================================

Exit codes, the same for every verb: 0 success, 1 failure, 2 usage or bad input, 130 interrupted.
A verb raises; :func:`main` catches once (``_common.run_verb``): an error of the project
(``tbm_rig_ros.errors.RigError``, whose ``exit_code`` says which) prints ``tbm-rig VERB: message``
on stderr, Ctrl-C prints ``tbm-rig: interrupted``; no traceback.

Verbs import what they need lazily, so that ``tbm-rig analyse`` works where rclpy is not installed;
this package imports its verb modules only when the parser is built, so that
``python -m tbm_rig_ros.cli.record`` runs a module nothing has imported yet.
"""

from __future__ import annotations

import argparse
import importlib
import signal

from tbm_rig_ros.cli._common import run_verb

VERBS = ("up", "experiment", "analyse", "calibrate", "model", "dynamics", "fit", "bag", "play", "record",
         "bridge", "hil")


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    if not hasattr(args, "func"):
        parser.print_help()
        return 2
    _restore_sigint()
    _sigterm_stops_as_ctrl_c()
    return run_verb(f"tbm-rig {args.verb}", args.func, args)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="tbm-rig", description="the tbm-rig-ros command line")
    sub = parser.add_subparsers(dest="verb")
    for verb in VERBS:
        importlib.import_module(f"tbm_rig_ros.cli.{verb}").register(sub)
    return parser


def _sigterm_stops_as_ctrl_c() -> None:
    """SIGTERM stops a verb as Ctrl-C does (KeyboardInterrupt: context managers run, a graph is
    stopped by its launcher and its bag closed, exit 130). Python's default for SIGTERM ends the
    process at once: `tbm-rig experiment` then left its graph's nodes running (a soak found six
    orphans publishing into the next run's ROS domain). `up` routes it to its launcher itself."""
    signal.signal(signal.SIGTERM, _interrupt)


def _interrupt(_signum: int, _frame: object) -> None:
    raise KeyboardInterrupt


def _restore_sigint() -> None:
    """Ctrl-C (SIGINT) stops a verb even when it was started in the background by a script: a
    non-interactive shell starts such a process with SIGINT ignored, and Python then installs no
    KeyboardInterrupt handler (a `kill -INT` did nothing: a clean-clone run found it)."""
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)


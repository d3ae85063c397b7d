"""``python -m tbm_rig_ros.launch graph.yaml [--without NODE ... | --only NODE ...]``."""
from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from .errors import GraphError
from .graph import load_graph
from .run import run_graph


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m tbm_rig_ros.launch", description="Run a graph of ROS 2 nodes."
    )
    parser.add_argument("graph", type=Path, help="graph YAML file")
    parser.add_argument(
        "--without", action="append", default=[], metavar="NODE",
        help="do not start this node (e.g. to run it by hand); repeatable",
    )
    parser.add_argument(
        "--only", action="append", default=[], metavar="NODE",
        help="start only this node (the rest run elsewhere); repeatable; not with --without",
    )
    args = parser.parse_args(argv)
    if args.only and args.without:
        parser.error("--only and --without exclude each other")
    try:
        graph = load_graph(args.graph)
        graph = graph.only(args.only) if args.only else graph.without(args.without)
    except (GraphError, OSError) as exc:
        parser.error(str(exc))
    return run_graph(graph)


if __name__ == "__main__":
    sys.exit(main())

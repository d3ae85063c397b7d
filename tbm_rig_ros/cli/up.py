"""`tbm-rig up [graph.yaml] [--rigs N] [--without NODE | --only NODE,...] [--wall-clock]`: start
the rig's node graph (or N rigs of it), or this host's part of it."""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from tbm_rig_ros.cli._common import UsageError

__all__ = ["UsageError", "only_names", "prepare", "register", "run"]


def register(sub) -> argparse.ArgumentParser:
    up = sub.add_parser("up", help="start the rig's node graph (Ctrl-C stops it)")
    up.add_argument("graph", nargs="?", type=Path, help="graph YAML (default: the packaged rig)")
    up.add_argument("--without", action="append", default=[], metavar="NODE",
                    help="leave a node out: a real device publishes its topics instead, and the "
                         "graph runs on the wall clock (repeatable)")
    up.add_argument("--only", action="append", default=[], metavar="NODE[,NODE...]",
                    help="start only these nodes: the rest of the graph runs on other hosts "
                         "(there with --only too), in the same ROS domain; the clock is kept")
    up.add_argument("--rigs", type=int, default=None, metavar="N",
                    help="N rigs, each in its namespace /cutter_01 ... (nodes cutter_01/plc ...), "
                         "one recorder for all; on the wall clock")
    up.add_argument("--separate-processes", action="store_true",
                    help="with --rigs: every node in a process of its own (default: each rig's "
                         "nodes share one process, `launch.groups`)")
    up.add_argument("--wall-clock", action="store_true",
                    help="run on the wall clock (HIL pacing) even with no node left out")
    up.set_defaults(func=run)
    return up


def only_names(values: list[str]) -> list[str]:
    """The node names of repeated, comma-separated `--only` values; `UsageError` for an empty one."""
    names = []
    for value in values:
        parts = [part.strip() for part in value.split(",")]
        if not all(parts):
            raise UsageError(f"--only {value!r}: empty node name; give NODE[,NODE...]")
        names += parts
    return names


def run(args) -> int:
    from tbm_rig_ros.experiment.run import DEFAULT_GRAPH, with_model_record
    from tbm_rig_ros.launch import load_graph, run_graph
    graph, lines = prepare(load_graph(args.graph or DEFAULT_GRAPH), args)  # GraphError, UsageError: exit 2
    graph = with_model_record(graph)
    if lines:
        print("\n".join(f"[up] {line}" for line in lines), flush=True)
    return run_graph(graph)


def prepare(graph, args):
    """The graph to start and the lines saying what changed, from `--rigs`, `--only`,
    `--without` and `--wall-clock`."""
    from tbm_rig_ros.launch import hardware_in_the_loop, many_rigs, split_graph, wall_clock
    from tbm_rig_ros.launch.groups import rig_groups
    lines = []
    if args.rigs is not None:
        graph = many_rigs(graph, args.rigs)
        graph = graph if args.separate_processes else rig_groups(graph)
        spaces = sorted({node.namespace for node in graph.nodes if node.namespace})
        lines = [f"{args.rigs} rigs in {spaces[0]}" + (f" … {spaces[-1]}" if len(spaces) > 1 else "")
                 + "; wall clock (each simulator paced at real-time factor 1, no /clock); "
                 + ("every node its own process" if args.separate_processes
                    else "one process per rig")]
    if args.only and args.without:
        raise UsageError("--only and --without exclude each other: --only names the nodes that run "
                         "here (the rest run on other hosts), --without the nodes a device replaces")
    if args.only:
        split = split_graph(wall_clock(graph) if args.wall_clock else graph, only_names(args.only),
                            os.environ)
        return split.graph, lines + split.describe()
    if args.without or args.wall_clock:
        hil = hardware_in_the_loop(graph, args.without)
        return hil.graph, lines + hil.describe()
    return graph, lines

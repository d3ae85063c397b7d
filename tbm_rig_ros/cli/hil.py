"""`tbm-rig hil check NODE [--duration S] [--wait S] [--json] [--graph FILE]`: judge the device publishing in
place of the graph's sensor node NODE against the topic contract, rule by rule.

    tbm-rig hil check dh5980_x                 # 10 s of the device's blocks, one line per rule
    tbm-rig hil check thermo_body --duration 20 --json

NODE is a sensor node of the graph (the packaged rig unless --graph: dh5980_x, dh5980_y,
thermo_body). The watcher subscribes to its topic with the contract's QoS in the ROS domain of the
environment, for --duration seconds of wall time from the first message (awaited up to --wait
seconds: discovery, and the device's first message), reads what the graph says of the publishers (QoS,
type) and the PLC's operating point if one publishes; then prints one PASS / WARN / FAIL line per
rule (`tbm_rig_ros.hil.rules`), or JSON. Exit code 0 when no rule fails, 1 when one does, 2 for a
NODE that is not a sensor of the graph.
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

__all__ = ["register", "run"]

DEFAULT_DURATION_S = 10.0
DEFAULT_WAIT_S = 10.0
"""Chosen: the longest wait for the first message (discovery on a busy 2-core host took up to 3 s)."""
MAX_DURATION_S = 3600.0


def _seconds(option: str):
    def parse(value: str) -> float:
        seconds = float(value)
        if not (math.isfinite(seconds) and 0.0 < seconds <= MAX_DURATION_S):
            raise argparse.ArgumentTypeError(f"{option} {value} refused: allowed > 0 and ≤ {MAX_DURATION_S:g} s")
        return seconds
    return parse


def register(sub) -> argparse.ArgumentParser:
    hil = sub.add_parser("hil", help="hardware in the loop: check a device against the topic contract",
                         description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    verbs = hil.add_subparsers(dest="hil_verb", required=True)
    check = verbs.add_parser("check", help="judge the device in a sensor node's place, rule by rule",
                             description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    check.add_argument("node", metavar="NODE", help="the sensor node the device replaces (e.g. dh5980_x)")
    check.add_argument("--duration", type=_seconds("--duration"), default=DEFAULT_DURATION_S, metavar="S",
                       help=f"seconds of wall time to watch, from the first message (default {DEFAULT_DURATION_S:g})")
    check.add_argument("--wait", type=_seconds("--wait"), default=DEFAULT_WAIT_S, metavar="S",
                       help=f"longest wait for the first message (default {DEFAULT_WAIT_S:g})")
    check.add_argument("--json", action="store_true", help="the verdicts as JSON")
    check.add_argument("--graph", type=Path, default=None, help="graph YAML (default: the packaged rig)")
    check.set_defaults(func=run)
    return hil


def run(args) -> int:
    from tbm_rig_ros.experiment.run import DEFAULT_GRAPH
    from tbm_rig_ros.hil.expectations import graph_role
    from tbm_rig_ros.hil.report import exit_code, verdict_lines, verdicts_json
    from tbm_rig_ros.hil.rules import judge
    from tbm_rig_ros.launch import load_graph
    graph = load_graph(args.graph or DEFAULT_GRAPH)
    role = graph_role(graph.nodes, args.node, graph.name)      # HilInputError: exit 2
    exp = role.expectation
    from tbm_rig_ros.nodes.hil_watch import HilWatch, Watched   # rclpy only from here on
    with HilWatch(Watched(exp.topic, exp.type_name, role.plc_topic)) as watcher:
        observations = watcher.watch(args.duration, args.wait)
    verdicts = judge(exp, observations)
    print(verdicts_json(exp, verdicts) if args.json else "\n".join(verdict_lines(exp, verdicts)), flush=True)
    return exit_code(verdicts)

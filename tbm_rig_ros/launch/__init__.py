"""Our replacement for ``ros2 launch``: a YAML graph of nodes, each run as its own process or with
the other nodes of its group in one (``group:``, `nodes.group`).

The launcher never imports rclpy; it only builds ``--ros-args`` command lines and supervises
processes.

| module         | responsibility                                                    |
|----------------|-------------------------------------------------------------------|
| ``graph``      | YAML/dict → frozen ``GraphSpec``/``NodeSpec``, validation          |
| ``rcl_syntax`` | the rcl ``-p name:=value`` / ``-r from:=to`` grammar, typed values |
| ``command``    | ``NodeSpec`` (or a group's nodes) → argv with ``--ros-args``       |
| ``process``    | one child in its own process group: output reader, reaper         |
| ``output``     | ``[name] line`` prefixing onto one sink, per-node tail            |
| ``units``      | a node or a group of nodes as one process; a group's output lines  |
| ``launcher``   | ``Launcher``: start, supervise (required/respawn), escalate stop   |
| ``run``        | ``run_graph``: foreground run with SIGINT/SIGTERM handling        |
| ``hil``        | wall-clock graph with real devices in place of left-out nodes     |
| ``split``      | part of the graph on this host, the rest on others (``--only``)    |
| ``rigs``       | N rigs in one graph, one ROS namespace each (``--rigs N``)         |
| ``groups``     | which nodes share a process: a rig per process                    |
| ``errors``     | ``LaunchError`` and its subclasses ``GraphError``, ``NodeStartError`` |

Command line: ``python -m tbm_rig_ros.launch graph.yaml [--without NODE ... | --only NODE,...]``.
"""
from .command import node_command
from .errors import GraphError, LaunchError, NodeStartError
from .graph import GraphSpec, NodeSpec, load_graph, parse_graph
from .hil import HardwareInTheLoop, hardware_in_the_loop, wall_clock
from .launcher import Launcher, Phase
from .rcl_syntax import format_parameter_value
from .rigs import many_rigs
from .run import run_graph
from .split import SplitGraph, split_graph

__all__ = [
    "GraphError",
    "GraphSpec",
    "HardwareInTheLoop",
    "LaunchError",
    "Launcher",
    "NodeSpec",
    "NodeStartError",
    "Phase",
    "SplitGraph",
    "format_parameter_value",
    "hardware_in_the_loop",
    "load_graph",
    "many_rigs",
    "node_command",
    "parse_graph",
    "run_graph",
    "split_graph",
    "wall_clock",
]

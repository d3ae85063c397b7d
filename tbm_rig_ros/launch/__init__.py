"""Our replacement for ``ros2 launch``: a YAML graph of nodes, each run as its own process.

The launcher never imports rclpy; it only builds ``--ros-args`` command lines and supervises
processes.

| module        | responsibility                                                    |
|---------------|-------------------------------------------------------------------|
| ``graph``     | YAML/dict → frozen ``GraphSpec``/``NodeSpec``, validation          |
| ``command``   | ``NodeSpec`` → argv with ``--ros-args`` (rcl-typed ``-p`` values)  |
| ``process``   | one child in its own process group: output reader, reaper         |
| ``output``    | ``[name] line`` prefixing onto one sink, per-node tail            |
| ``launcher``  | ``Launcher``: start, supervise (required/respawn), escalate stop   |
| ``run``       | ``run_graph``: foreground run with SIGINT/SIGTERM handling        |
| ``hil``       | wall-clock graph with real devices in place of left-out nodes     |

Command line: ``python -m tbm_rig_ros.launch graph.yaml [--without NODE ...]``.
"""
from .command import format_parameter_value, node_command
from .graph import GraphError, GraphSpec, NodeSpec, load_graph, parse_graph
from .hil import HardwareInTheLoop, hardware_in_the_loop, wall_clock
from .launcher import Launcher, LaunchError, Phase
from .run import run_graph

__all__ = [
    "GraphError",
    "GraphSpec",
    "HardwareInTheLoop",
    "LaunchError",
    "Launcher",
    "NodeSpec",
    "Phase",
    "format_parameter_value",
    "hardware_in_the_loop",
    "load_graph",
    "node_command",
    "parse_graph",
    "run_graph",
    "wall_clock",
]

"""`tbm-rig bridge`: the live bridge node in this process, for Foxglove and Lichtblick.

    tbm-rig bridge                                  # the rig's topics on ws://127.0.0.1:8765
    tbm-rig bridge --port 0 /rig/plc/state '/rig/sensors/{name}/accel'
    tbm-rig bridge --host 0.0.0.0                   # every interface: trusted lab networks only

Open ws://localhost:8765 in the viewer (Foxglove, or Lichtblick from late 2025: the server speaks
the foxglove.sdk.v1 subprotocol only). A topic subscribes only while a viewer watches it; topics
appearing later are found. Ctrl-C (SIGINT) or SIGTERM stops it. Anything after `--ros-args` goes
to rcl.
"""

from __future__ import annotations

import argparse

from tbm_rig_ros.cli._common import add_subcommand, run_verb, split_ros_args, standalone_parser
from tbm_rig_ros.launch.rcl_syntax import ros_args

__all__ = ["main", "register", "ros_arguments"]

_PROG = "tbm-rig bridge"
DEFAULT_PORT = 8765  # transport.bridge.DEFAULT_PORT (not imported: parsing stays light)
DEFAULT_HOST = "127.0.0.1"


def _port(value: str) -> int:
    try:
        port = int(value)
    except ValueError:
        port = -1
    if not 0 <= port <= 65535:
        raise argparse.ArgumentTypeError(f"--port {value!r} refused: allowed 0–65535 (0: pick a free port)")
    return port


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("topics", nargs="*", metavar="TOPIC",
                        help="topics to serve ({name}: any node's name); default: the rig's topics")
    parser.add_argument("--port", type=_port, default=DEFAULT_PORT,
                        help=f"WebSocket port (default {DEFAULT_PORT}; 0: pick a free one, logged)")
    parser.add_argument("--host", default=DEFAULT_HOST,
                        help=f"address to listen on (default {DEFAULT_HOST}, this machine only; "
                             "0.0.0.0: every interface, no authentication)")


def register(subparsers) -> argparse.ArgumentParser:
    """Add the ``bridge`` subcommand to an ``argparse`` sub-parser collection."""
    parser = add_subcommand(subparsers, "bridge", "serve the rig's topics live to Foxglove / Lichtblick",
                            __doc__, add_arguments)
    parser.set_defaults(func=run)
    return parser


def ros_arguments(args: argparse.Namespace) -> list[str]:
    """The `--ros-args -p name:=value ...` that give the bridge node these options."""
    # a ROS array parameter cannot be empty: [""] is the bridge's "the rig's topics"
    return ros_args({"port": args.port, "host": args.host, "topics": list(args.topics) or [""]})


def run(args: argparse.Namespace, extra_ros_args: list[str] | None = None) -> int:
    from tbm_rig_ros.transport.bridge import TopicFilter, check_host
    check_host(args.host)                       # a bad host or topic: a BridgeError, exit code 2
    TopicFilter(tuple(args.topics))
    from tbm_rig_ros.nodes import bridge
    return bridge.main(["tbm-rig-bridge", *ros_arguments(args), *(extra_ros_args or [])])


def main(argv: list[str] | None = None) -> int:
    import sys
    argv, extra = split_ros_args(sys.argv[1:] if argv is None else argv)
    args = standalone_parser(_PROG, __doc__, add_arguments).parse_args(argv)
    return run_verb(_PROG, lambda parsed: run(parsed, extra), args)


if __name__ == "__main__":
    raise SystemExit(main())

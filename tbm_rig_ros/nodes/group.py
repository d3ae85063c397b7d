"""A process group of the graph: several nodes, one process, one executor ("manual composition").

rclpy has no component container; this is ours. The launcher starts a group (`launch.graph`,
``group:``) as ``python -m tbm_rig_ros.nodes.group NAME --node LABEL MODULE --ros-args ...``
once per member (`launch.command.group_command`, the syntax in `contract.GROUP`): each member gets the ``--ros-args`` it would
be started with alone, as the node's own arguments, so it keeps its name, namespace,
parameters, remappings, topics, services and QoS. Fast DDS then delivers between the members
inside the process.

A member module names its node class (``NODE_CLASS``, taking ``cli_args``) and the executor it
needs (``EXECUTOR``, default the EventsExecutor, `runtime.events_executor`). The group spins the
one executor every member can run on (`executor_for`): the EventsExecutor when all can, else
the recorder's draining wait-set executor when a recorder is a member, else rclpy's
SingleThreadedExecutor.

Signals, the ordered end of run and ``close()`` are `runtime.run_nodes`' for all members
together. A member that raises stops the group with a line naming it. The exit code is the
highest of the members'; the last line gives each member's (`contract.GROUP_EXIT_MARKER`), so that the launcher
can say which node's bag or work is incomplete.
"""

from __future__ import annotations

import contextlib
import cProfile
import importlib
import json
import os
import sys
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path

from rclpy.executors import Executor, SingleThreadedExecutor

from tbm_rig_ros import contract
from tbm_rig_ros.nodes.runtime import Member, events_executor, run_nodes

MEMBER_FLAG = contract.GROUP_MEMBER_FLAG


def parse_members(argv: Sequence[str]) -> tuple[str, list[tuple[str, str, list[str]]]]:
    """``NAME --node LABEL MODULE ARGS... --node ...`` -> (NAME, [(label, module, args)])."""
    if not argv or argv[0] == MEMBER_FLAG:
        raise SystemExit(f"group: usage: NAME {MEMBER_FLAG} LABEL MODULE [--ros-args ...] ...")
    name, members, current = argv[0], [], None
    for token in argv[1:]:
        if token == MEMBER_FLAG:
            current = []
            members.append(current)
        elif current is None:
            raise SystemExit(f"group {name!r}: expected {MEMBER_FLAG} before {token!r}")
        else:
            current.append(token)
    parsed = []
    for tokens in members:
        if len(tokens) < 2:
            raise SystemExit(f"group {name!r}: {MEMBER_FLAG} needs LABEL MODULE, got {tokens!r}")
        parsed.append((tokens[0], tokens[1], tokens[2:]))
    if not parsed:
        raise SystemExit(f"group {name!r}: no member given ({MEMBER_FLAG} LABEL MODULE ...)")
    return name, parsed


def member(label: str, module_name: str, args: list[str]) -> tuple[Member, Callable[[], Executor]]:
    """The member and the executor its module asks for."""
    module = importlib.import_module(module_name)
    node_class = getattr(module, "NODE_CLASS", None)
    if node_class is None:
        raise SystemExit(f"group: node {label!r}: module {module_name} names no NODE_CLASS, so it "
                         "cannot join a group; run it in a process of its own")
    return Member(label, node_class, tuple(args)), getattr(module, "EXECUTOR", events_executor)


def executor_for(wanted: Sequence[Callable[[], Executor]]) -> Callable[[], Executor]:
    """The executor every member can run on: the EventsExecutor if all ask for it; else a
    wait-set executor, the recorder's own if one asks for it (it serves plain callbacks too)."""
    others = [w for w in wanted if w is not events_executor]
    if not others:
        return events_executor
    special = [w for w in others if w is not SingleThreadedExecutor]
    if len(set(special)) > 1:
        raise SystemExit("group: its members need different executors: "
                         + ", ".join(getattr(w, "__name__", str(w)) for w in set(special)))
    return special[0] if special else SingleThreadedExecutor


PROFILE_ENV = "TBM_RIG_GROUP_PROFILE"
"""A directory: the group's process runs under cProfile and writes ``<dir>/<group>.prof`` (the
group's name with '/' as '_'), to show where a grouped rig's time goes
(`benchmarks/experiment.py --profile`)."""


def main(argv: list[str] | None = None) -> int:
    name, given = parse_members(sys.argv[1:] if argv is None else argv)
    members, wanted = zip(*(member(*m) for m in given))
    with _profiled(name):
        codes = run_nodes(list(members), [sys.argv[0]], executor_for(wanted), group=name)
    print(f"{contract.GROUP_EXIT_MARKER} {json.dumps(codes)}", flush=True)
    return max(codes.values(), default=0)


@contextlib.contextmanager
def _profiled(name: str) -> Iterator[None]:
    directory = os.environ.get(PROFILE_ENV)
    if not directory:
        yield
        return
    profile = cProfile.Profile()
    profile.enable()
    try:
        yield
    finally:
        profile.disable()
        Path(directory).mkdir(parents=True, exist_ok=True)
        profile.dump_stats(str(Path(directory) / f"{name.replace('/', '_')}.prof"))


if __name__ == "__main__":
    sys.exit(main())

"""What the launcher starts as one process (pure): a node alone, or a group of nodes (``group:``).

A group runs as `nodes.group` (`command.group_command`). Its output arrives on one pipe:
`GroupLines` gives each line to the node that printed it, by the logger name rcutils prints
(``[SEVERITY] [time] [cutter_01.plc]: ...``) or by the mark a member's own lines carry
(`contract.GROUP_MEMBER_LINE`), and reads the members' exit codes from the group's last line
(`contract.GROUP_EXIT_MARKER`).
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass

from tbm_rig_ros import contract

from .command import group_command, node_command
from .graph import GraphSpec, NodeSpec

__all__ = ["GroupLines", "Unit", "unit_command", "units"]


@dataclass(frozen=True)
class Unit:
    """One process of the graph: a node, or a group of nodes."""

    label: str
    members: tuple[NodeSpec, ...]
    group: bool = False

    @property
    def required(self) -> bool:
        return any(m.required for m in self.members)

    @property
    def respawn(self) -> bool:
        return not self.group and self.members[0].respawn

    @property
    def respawn_delay_s(self) -> float:
        return self.members[0].respawn_delay_s

    @property
    def kind(self) -> str:
        return "group" if self.group else "node"


def units(graph: GraphSpec) -> list[Unit]:
    """The graph's processes, in the order of their first node: a node alone, or its group."""
    result: list[Unit] = []
    groups = graph.groups
    for spec in graph.nodes:
        if spec.group is None:
            result.append(Unit(spec.label, (spec,)))
        elif spec is groups[spec.group][0]:
            result.append(Unit(spec.group, groups[spec.group], group=True))
    return result


def unit_command(unit: Unit, graph: GraphSpec) -> list[str]:
    """The argv that starts ``unit``."""
    if unit.group:
        return group_command(unit.label, unit.members, graph.parameters)
    return node_command(unit.members[0], graph.parameters)


_MEMBER_LINE = re.compile(re.escape(contract.GROUP_MEMBER_LINE).replace(r"\{label\}", r"([^\]]+)"))
_LOG_LINE = re.compile(r"\[[A-Z]+\] \[[0-9.]+\] \[([^\]]+)\]")


class GroupLines:
    """The output of one process: whose each line is, and the exit codes a group reports."""

    def __init__(self, unit: Unit) -> None:
        self.unit = unit
        self.labels = {unit.label, *(m.label for m in unit.members)}
        self._loggers = sorted(((m.label.replace("/", "."), m.label) for m in unit.members),
                               key=lambda pair: -len(pair[0]))  # the longest logger prefix first
        self.member_codes: dict[str, int] = {}

    def route(self, line: str) -> tuple[str, str] | None:
        """(label, line) the line belongs to: a node alone prints only its own; in a group, the
        member whose logger printed it or who marked it (the mark taken off), else the group.
        None for the group's exit codes, which are recorded instead."""
        if not self.unit.group:
            return self.unit.label, line
        if line.startswith(contract.GROUP_EXIT_MARKER):
            try:
                codes = json.loads(line[len(contract.GROUP_EXIT_MARKER):])
                self.member_codes = {str(k): int(v) for k, v in codes.items()}
                return None
            except (ValueError, AttributeError, TypeError):
                return self.unit.label, line
        marked = _MEMBER_LINE.match(line)
        if marked and marked.group(1) in self.labels:
            return marked.group(1), line[marked.end():]
        logged = _LOG_LINE.match(line)
        if logged:
            for prefix, label in self._loggers:
                if logged.group(1) == prefix or logged.group(1).startswith(prefix + "."):
                    return label, line
        return self.unit.label, line

    def failed(self) -> str:
        """``; failed: 'raiser' 1`` for the members that reported a non-zero code, else ''."""
        failed = [f"{label!r} {code}" for label, code in self.member_codes.items() if code]
        return f"; failed: {', '.join(failed)}" if failed else ""

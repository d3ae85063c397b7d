"""Hardware in the loop: the rig's graph on the wall clock, with real devices in place of nodes.

``hardware_in_the_loop(graph, without)`` is a pure transformation of a ``GraphSpec``: the named
nodes are left out (a real device publishes their topics instead), every node runs on the wall
clock (``use_sim_time`` false; the simulator paced at ``real_time_factor`` 1, no ``/clock``, no
lockstep with the PLC), recorders keep the left-out nodes' topics in their list, and
``describe()`` says what a device must publish and what else changes.

What each node of the rig publishes and reads, per module, is the topic contract's
(``tbm_rig_ros.contract.ROLES``). A module missing from it is left out without a contract to print.
"""
from __future__ import annotations

import dataclasses
from collections.abc import Iterable
from dataclasses import dataclass

from tbm_rig_ros import contract

from .graph import GraphSpec, NodeSpec
from .rcl_syntax import format_parameter_value

__all__ = ["HardwareInTheLoop", "hardware_in_the_loop", "wall_clock"]

CONTRACT_REFERENCE = (f"device contract: {contract.DATA_QOS.reliability}, {contract.DATA_QOS.durability} "
                      "QoS; header.stamp = wall-clock time of the (first) sample in integer ns; "
                      "sequence +1 per message, never refilled (README: Hardware in the loop)")


@dataclass(frozen=True)
class HardwareInTheLoop:
    """The graph to start (on the wall clock) and the nodes a device replaces."""

    graph: GraphSpec
    left_out: tuple[NodeSpec, ...]

    def device_topics(self) -> list[tuple[str, str]]:
        """(topic, type name) a device must publish, for every left-out node with a role."""
        return [pair for node in self.left_out for pair in contract.published(node, sim_time=False)]

    def describe(self) -> list[str]:
        """Lines for the operator: what is left out, what a device must publish, what changes."""
        lines = [self._headline(), self._clock_line()]
        if self.device_topics():
            lines.append(CONTRACT_REFERENCE)
        lines += self._reader_lines() + self._recorder_lines()
        return lines[:1] + ["  " + line for line in lines[1:]]

    def _headline(self) -> str:
        if not self.left_out:
            return "wall-clock mode: no node left out; graph paced to the wall clock"
        names = ", ".join(node.label for node in self.left_out)
        duties = [f"{type_name} on {topic}" for topic, type_name in self.device_topics()]
        duties += [f"what node {node.label!r} published (its module has no HIL contract)"
                   for node in self.left_out if node.module not in contract.ROLES]
        duty = f"a device must publish {' and '.join(duties)}" if duties else "no device topics"
        return f"HIL mode: {names} left out; {duty}; graph paced to the wall clock"

    def _clock_line(self) -> str:
        parts = ["use_sim_time false on every node, no /clock"]
        for node in self.graph.nodes:
            changed = contract.role(node.module).wall_clock_parameters
            if changed:
                values = ", ".join(f"{k} {format_parameter_value(v)}" for k, v in changed.items())
                parts.append(f"{node.label}: {values}")
        return "; ".join(parts)

    def _reader_lines(self) -> list[str]:
        """Who reads a device topic, and what they do until it arrives."""
        lines = []
        for topic, type_name in self.device_topics():
            readers: dict[str, list[str]] = {}  # what they do meanwhile → who
            for node in self.graph.nodes:
                for read in contract.role(node.module).reads:
                    if read.port.name(node) == topic:
                        readers.setdefault(read.meanwhile, []).append(node.label)
            lines += [f"{', '.join(names)} read{'s' if len(names) == 1 else ''} {type_name} on "
                      f"{topic} from the device ({meanwhile})" for meanwhile, names in readers.items()]
        return lines

    def _recorder_lines(self) -> list[str]:
        recorders = [node for node in self.graph.nodes if contract.role(node.module).records]
        if not recorders:
            return ["no recorder in the graph: nothing is recorded"]
        device = ", ".join(topic for topic, _ in self.device_topics())
        if not device:
            return []
        lines = []
        for recorder in recorders:
            if _records_everything(recorder):
                lines.append(f"{recorder.label} records every topic, the device's too")
            elif "topics" in recorder.parameters:
                lines.append(f"{recorder.label} records {device} from the device")
            else:
                lines.append(f"{recorder.label} takes its topics from its params file: check that "
                             f"it records {device}")
        return lines


def wall_clock(graph: GraphSpec) -> GraphSpec:
    """A copy of ``graph`` running on the wall clock: ``use_sim_time`` false for the graph and
    for every node that sets it, each role's ``wall_clock_parameters``, and ``/clock`` taken
    out of the recorders' topic lists."""
    nodes = tuple(_on_wall_clock(node) for node in graph.nodes)
    return dataclasses.replace(graph, nodes=nodes,
                               parameters={**graph.parameters, "use_sim_time": False})


def hardware_in_the_loop(graph: GraphSpec, without: str | Iterable[str] = ()) -> HardwareInTheLoop:
    """``graph`` on the wall clock without the nodes named in ``without``, whose topics the
    recorders keep recording; ``GraphError`` for a name the graph does not have."""
    names = {without} if isinstance(without, str) else set(without)
    kept = wall_clock(graph.without(names))
    left_out = tuple(node for node in graph.nodes if node.label in names)
    setup = HardwareInTheLoop(kept, left_out)
    device = [topic for topic, _ in setup.device_topics()]
    nodes = tuple(_recording(node, device) if contract.role(node.module).records else node
                  for node in kept.nodes)
    return dataclasses.replace(setup, graph=dataclasses.replace(kept, nodes=nodes))


def _on_wall_clock(node: NodeSpec) -> NodeSpec:
    role = contract.role(node.module)
    parameters = dict(node.parameters)
    if "use_sim_time" in parameters:
        parameters["use_sim_time"] = False
    parameters.update(role.wall_clock_parameters)
    listed = parameters.get("topics")
    if role.records and isinstance(listed, list) and contract.CLOCK in listed:
        # nothing publishes /clock on the wall clock; an empty /clock in the bag would make a
        # player take the bag for one that carries its own rig time
        parameters["topics"] = [topic for topic in listed if topic != contract.CLOCK]
    return dataclasses.replace(node, parameters=parameters)


def _records_everything(recorder: NodeSpec) -> bool:
    return recorder.parameters.get("all_topics") is True


def _recording(recorder: NodeSpec, device_topics: list[str]) -> NodeSpec:
    """The recorder with the device's topics added to an explicit ``topics`` list."""
    listed = recorder.parameters.get("topics")
    if _records_everything(recorder) or not isinstance(listed, list):
        return recorder
    missing = [topic for topic in device_topics if topic not in listed]
    if not missing:
        return recorder
    return dataclasses.replace(recorder, parameters={**recorder.parameters,
                                                     "topics": [*listed, *missing]})

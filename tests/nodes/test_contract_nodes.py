"""The topic contract against the nodes themselves: what the running rig's nodes publish and read,
with which types and QoS, is what `contract.ROLES` says; the parameters and types it names exist."""

from __future__ import annotations

import dataclasses
import importlib
import io

import pytest
from rclpy.node import NodeNameNonExistentError
from waiting import wait_until

from tbm_rig_ros import contract
from tbm_rig_ros.experiment.run import DEFAULT_GRAPH
from tbm_rig_ros.launch import Launcher, load_graph
from tbm_rig_ros.launch.groups import rig_groups
from tbm_rig_ros.nodes.qos import bag_qos_profile
from tbm_rig_ros.nodes.runtime import message_class

INFRASTRUCTURE = {"/rosout", "/parameter_events"}  # every rclpy node's own
END_OF_RUN = set(contract.END_OF_RUN_TOPICS)  # every publishing node of ours: checked on their own


def test_every_contract_type_is_installed() -> None:
    for topic in contract.TOPICS.values():
        message_class(topic.type_name)


@pytest.mark.parametrize("module", sorted(contract.ROLES))
def test_the_parameters_a_role_names_are_parameters_of_its_node(module: str) -> None:
    role = contract.ROLES[module]
    node_module = importlib.import_module(module)
    specs = node_module.SPECS if hasattr(node_module, "SPECS") else node_module._specs()
    declared = {spec.name for spec in specs}
    renaming = {port.parameter for port in (*role.publishes, *(r.port for r in role.reads))} - {None}
    recording = {"topics", "all_topics"} if role.records else set()
    assert renaming | set(role.wall_clock_parameters) | recording <= declared


def endpoints(probe, node_name: str) -> tuple[dict[str, str], dict[str, str]]:
    """({topic: type} published, {topic: type} subscribed) by `node_name`, as the graph shows them."""
    def plain(pairs):
        return {topic: types[0] for topic, types in pairs if topic not in INFRASTRUCTURE | END_OF_RUN}
    return (plain(probe.get_publisher_names_and_types_by_node(node_name, "/")),
            plain(probe.get_subscriber_names_and_types_by_node(node_name, "/")))


def end_of_run_endpoints(probe, node_name: str) -> tuple[set[str], set[str]]:
    return ({t for t, _ in probe.get_publisher_names_and_types_by_node(node_name, "/") if t in END_OF_RUN},
            {t for t, _ in probe.get_subscriber_names_and_types_by_node(node_name, "/") if t in END_OF_RUN})


def expected_reads(node) -> dict[str, str]:
    return {read.port.name(node): read.port.type_name for read in contract.role(node.module).reads}


LAYOUTS = {"separate": lambda graph: graph, "grouped": rig_groups}
"""Every node in its own process, or the rig's nodes in one (`launch.groups`): the same contract."""


@pytest.mark.parametrize("layout", sorted(LAYOUTS))
def test_the_running_nodes_publish_and_read_what_the_contract_says(ros_env, ros_probe, layout) -> None:
    probe, spin = ros_probe
    graph = load_graph(DEFAULT_GRAPH).without("recorder")
    graph = LAYOUTS[layout](graph.with_parameters("bearing_sim", {"autostart": False}))
    want = {node.name: (dict(contract.published(node)), expected_reads(node)) for node in graph.nodes}

    def complete() -> bool:
        """As many endpoints as the contract expects, on every node (which ones: asserted below)."""
        for name, (pubs, reads) in want.items():
            try:
                published, subscribed = endpoints(probe, name)
            except NodeNameNonExistentError:  # not discovered yet
                return False
            if len(published) < len(pubs) or len(subscribed) < len(reads):
                return False
        return True

    with Launcher(graph, sink=io.StringIO()) as launcher:
        launcher.start()
        wait_until(complete, 60, "every node's publishers and subscriptions in the graph", spin)
        seen = {name: endpoints(probe, name) for name in want}
        reports = {name: end_of_run_endpoints(probe, name) for name in want}
        offered = {topic: [bag_qos_profile(i.qos_profile) for i in probe.get_publishers_info_by_topic(topic)]
                   for pubs, _ in want.values() for topic in pubs}
        assert all(code is None for code in launcher.poll().values()), launcher.poll()
        processes = {launcher.pid(name) for name in want}
    assert len(processes) == (1 if layout == "grouped" else len(want))

    for name, (pubs, reads) in want.items():
        published, subscribed = seen[name]
        assert published == pubs, name
        # in sim time rclpy's time source reads /clock on every node, whatever the node does
        assert {t: k for t, k in subscribed.items() if t != contract.CLOCK} == \
            {t: k for t, k in reads.items() if t != contract.CLOCK}, name
        assert reads.keys() <= subscribed.keys(), name
        # and the end of run: its counts out, the recorder's answer in
        assert reports[name] == ({contract.PUBLISHED_REPORT}, {contract.TAKEN_REPORT}), name
    qos_of = {port.name(node): port.topic.qos for node in graph.nodes
              for port in contract.role(node.module).publishes}
    for topic, profiles in offered.items():  # the graph shows a remote publisher's depth as 0
        qos = qos_of[topic]
        assert {(p.reliability, p.durability) for p in profiles} == {(qos.reliability, qos.durability)}, topic


@pytest.mark.parametrize("layout", sorted(LAYOUTS))
def test_in_a_namespace_every_rig_topic_moves_with_the_node(ros_env, ros_probe, layout) -> None:
    """`-r __ns:=/cutter_07` on every node: the rig's topics are the contract's under /cutter_07
    (names are relative, as ROS names should be); /clock stays the graph's."""
    probe, spin = ros_probe
    ns = "/cutter_07"
    graph = load_graph(DEFAULT_GRAPH).without("recorder").with_parameters("bearing_sim", {"autostart": False})
    graph = dataclasses.replace(graph, nodes=tuple(dataclasses.replace(n, namespace=ns) for n in graph.nodes))
    graph = LAYOUTS[layout](graph)

    def moved(topics: dict[str, str]) -> dict[str, str]:
        return {(ns + t if contract.rig_namespace(t) == "" else t): k for t, k in topics.items()}

    want = {node.name: (moved(dict(contract.published(node))), moved(expected_reads(node))) for node in graph.nodes}

    def seen() -> dict[str, tuple[dict[str, str], dict[str, str]]] | None:
        try:
            found = {name: namespaced_endpoints(probe, name, ns) for name in want}
        except NodeNameNonExistentError:
            return None
        return found

    last: list[dict] = []      # the graph as the condition saw it complete (a second query may catch it mid-update)
    with Launcher(graph, sink=io.StringIO()) as launcher:
        launcher.start()
        def complete() -> bool:
            found = seen()
            if found is None or not all(len(found[n][0]) >= len(want[n][0]) and
                                        len(found[n][1]) >= len(want[n][1]) for n in want):
                return False
            last[:] = [found]
            return True
        wait_until(complete, 60, "every namespaced node's publishers and subscriptions", spin)
    [found] = last
    for name, (pubs, reads) in want.items():
        published, subscribed = found[name]
        assert published == pubs, name
        assert {t: k for t, k in subscribed.items() if t != contract.CLOCK} == \
            {t: k for t, k in reads.items() if t != contract.CLOCK}, name


def namespaced_endpoints(probe, node_name: str, ns: str) -> tuple[dict[str, str], dict[str, str]]:
    def plain(pairs):
        return {topic: types[0] for topic, types in pairs if topic not in INFRASTRUCTURE | END_OF_RUN}
    return (plain(probe.get_publisher_names_and_types_by_node(node_name, ns)),
            plain(probe.get_subscriber_names_and_types_by_node(node_name, ns)))

"""The live bridge's pure rules: topics served, channel descriptions, who watches what."""

from __future__ import annotations

import pytest

from tbm_rig_ros import contract
from tbm_rig_ros.bag import message_definition
from tbm_rig_ros.bag.schema import SEPARATOR
from tbm_rig_ros.bag.typestore import types_from_definition
from tbm_rig_ros.transport.bridge import BridgeError, TopicFilter, Watchers, channel_spec, check_host, check_port

RIG = tuple(t.name for t in contract.TOPICS.values())


def test_an_empty_list_serves_the_rig_topics_with_any_node_name():
    topics = TopicFilter.of([""], RIG)
    assert topics.names == RIG
    assert topics.selected("/rig/sensors/dh5980_x/accel") and topics.selected("/rig/sensors/dev7/accel")
    assert topics.selected("/rig/sensors/thermo_body/temperature") and topics.selected("/clock")
    assert not topics.selected("/rig/sensors/a/b/accel") and not topics.selected("/clock2")
    assert not topics.selected("/rosout") and not topics.selected("/rig/plc/state/extra")


def test_named_topics_replace_the_defaults_and_serve_takes_the_first_type():
    topics = TopicFilter.of(["/rig/plc/state", ""], RIG)
    graph = [("/rig/plc/state", ["tbm_rig_msgs/msg/PlcState", "other/msg/T"]), ("/clock", ["rosgraph_msgs/msg/Clock"]),
             ("/rig/plc/none", [])]
    assert topics.serve(graph) == {"/rig/plc/state": "tbm_rig_msgs/msg/PlcState"}


@pytest.mark.parametrize("topic", ["rig/plc/state", "", "/a b", 7])
def test_a_topic_that_is_no_absolute_name_is_refused_by_value(topic):
    with pytest.raises(BridgeError, match=rf"topics: {topic!r} refused: allowed absolute topic names"):
        TopicFilter((topic,))


def test_the_channel_carries_the_bags_full_ros2msg_definition():
    spec = channel_spec("/rig/sensors/dh5980_x/accel", "tbm_rig_msgs/AccelBlock")
    assert (spec.message_encoding, spec.schema_encoding) == ("cdr", "ros2msg")
    assert spec.schema_name == "tbm_rig_msgs/msg/AccelBlock"
    text = spec.schema_data.decode()
    assert text == message_definition("tbm_rig_msgs/msg/AccelBlock")  # the bag writer's schema text
    assert f"{SEPARATOR}\nMSG: std_msgs/Header\n" in text and "MSG: builtin_interfaces/Time" in text
    assert set(types_from_definition(spec.schema_name, text)) == {
        "tbm_rig_msgs/msg/AccelBlock", "std_msgs/msg/Header", "builtin_interfaces/msg/Time"}


def test_every_rig_type_has_a_channel():
    for topic in contract.TOPICS.values():
        assert channel_spec(topic.of("x"), topic.type_name).schema_data


def test_a_type_without_installed_definition_is_refused_naming_topic_and_type():
    with pytest.raises(BridgeError, match=r"topic /t \[nope_msgs/msg/T\] not served: no definition"):
        channel_spec("/t", "nope_msgs/msg/T")


def test_the_first_watcher_subscribes_and_the_last_unsubscribes():
    w = Watchers()
    assert w.watch(1, 10) is True
    assert w.watch(1, 11) is False and w.watch(1, 10) is False
    assert w.clients(1) == {10, 11}
    assert w.unwatch(1, 10) is False and w.watched(1)
    assert w.unwatch(1, 11) is True and not w.watched(1)


def test_events_for_unknown_channels_or_clients_change_nothing():
    w = Watchers()
    assert w.unwatch(5, 1) is False
    w.watch(2, 1)
    assert w.unwatch(2, 99) is False and w.watched(2)
    w.forget(2)
    assert w.unwatch(2, 1) is False and not w.watched(2)
    assert w.watch(2, 1) is True  # a new channel with that id starts afresh


@pytest.mark.parametrize("port", [-1, 65536, 1.5, True, "8765"])
def test_a_port_outside_0_65535_is_refused_by_value(port):
    with pytest.raises(BridgeError, match=rf"port={port!r} refused: allowed an int 0–65535"):
        check_port(port)


@pytest.mark.parametrize("host", ["", " ", "a b", None, "bad_host!"])
def test_a_host_that_is_no_address_is_refused(host):
    with pytest.raises(BridgeError, match=rf"host={host!r} refused"):
        check_host(host)


def test_any_address_and_port_0_are_allowed():
    assert check_host("0.0.0.0") == "0.0.0.0" and check_host("lab-pc.local") == "lab-pc.local"
    assert check_host("::1") == "::1" and check_port(0) == 0 and check_port(65535) == 65535

"""The shipped Foxglove/Lichtblick layout plots fields that exist: every message path in
`tbm_rig_ros/layouts/rig.foxglove.json` names a rig topic and a field of its message type, by the
schema the bridge advertises (`transport.bridge.channel_spec`, parsed as a viewer would)."""

from __future__ import annotations

import json
import re
from importlib import resources

import pytest

from tbm_rig_ros import contract
from tbm_rig_ros.bag.typestore import types_from_definition
from tbm_rig_ros.transport.bridge import TopicFilter, channel_spec

LAYOUT = json.loads((resources.files("tbm_rig_ros") / "layouts" / "rig.foxglove.json").read_text(encoding="utf-8"))
NUMERIC = {"bool", "byte", "char", "float32", "float64", "int8", "uint8", "int16", "uint16", "int32",
           "uint32", "int64", "uint64"}
_STEP = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)(\[(?:\d+|:)\])?")
_NAME, _SEQUENCE, _ARRAY = 2, 4, 3  # rosbags' Nodetype values


def message_paths() -> list[str]:
    return [path["value"] for panel in LAYOUT["configById"].values() for path in panel.get("paths", [])]


def rig_type(topic: str) -> str:
    for template in contract.TOPICS.values():
        if TopicFilter((template.name,)).selected(topic):
            return template.type_name
    raise AssertionError(f"{topic} is not a rig topic")


def field_type(type_name: str, steps: str) -> str:
    """The base type a message path's field steps (``a.b[:]``) end at; AssertionError if a step
    is no field of its type or indexes a field that is no array."""
    types = types_from_definition(type_name, channel_spec("/t", type_name).schema_data.decode())
    current: tuple = (_NAME, type_name)
    for step in steps.split("."):
        match = _STEP.fullmatch(step)
        assert match and current[0] == _NAME, f"{type_name}: {steps!r}: {step!r} cannot follow"
        fields = dict(types[current[1]][1])
        assert match.group(1) in fields, f"{current[1]} has no field {match.group(1)!r} (in {steps!r})"
        current = fields[match.group(1)]
        if match.group(2):
            assert current[0] in (_SEQUENCE, _ARRAY), f"{steps!r}: {match.group(1)} is no array"
            current = current[1][0]
    assert current[0] == 1, f"{steps!r} ends at a message, not a number"
    return current[1][0]


def test_the_layout_has_the_plots_the_issue_asks_for():
    paths = message_paths()
    assert len(paths) >= 6
    for needed in ("thrust_n", "speed_rpm", "temperature", "dh5980_x/accel", "dh5980_y/accel"):
        assert any(needed in p for p in paths), needed
    assert all(panel_id.startswith("Plot!") for panel_id in LAYOUT["configById"])
    assert {"configById", "layout", "globalVariables", "userNodes"} <= set(LAYOUT)


@pytest.mark.parametrize("path", message_paths())
def test_every_message_path_is_a_numeric_field_of_its_topics_schema(path):
    topic, _, steps = path.partition(".")
    assert steps, f"{path}: no field"
    assert field_type(rig_type(topic), steps) in NUMERIC, path


def test_the_checker_refuses_a_wrong_field_and_a_wrong_index():
    with pytest.raises(AssertionError, match="has no field 'thrust'"):
        field_type("tbm_rig_msgs/msg/PlcState", "thrust")
    with pytest.raises(AssertionError, match="is no array"):
        field_type("tbm_rig_msgs/msg/PlcState", "thrust_n[0]")
    with pytest.raises(AssertionError, match="ends at a message"):
        field_type("tbm_rig_msgs/msg/AccelBlock", "header")
    assert field_type("tbm_rig_msgs/msg/AccelBlock", "header.stamp.sec") == "int32"


def test_every_panel_of_the_mosaic_is_configured():
    def leaves(node) -> list[str]:
        return [node] if isinstance(node, str) else leaves(node["first"]) + leaves(node["second"])
    assert sorted(leaves(LAYOUT["layout"])) == sorted(LAYOUT["configById"])

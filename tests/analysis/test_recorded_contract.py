"""The analyser reads the contract's types and fields the messages have: nothing it names drifts
from `contract.py` or the `.msg` definitions (msg_schemas/)."""

import re

import pytest

from tbm_rig_ros import contract
from tbm_rig_ros.analysis import recorded
from tbm_rig_ros.bag import message_definition


@pytest.mark.parametrize(("topic", "type_name"), [
    (contract.PLC_STATE, recorded.PLC), (contract.BEARING_STATE, recorded.BEARING),
    (contract.ACCEL, recorded.ACCEL), (contract.TEMPERATURE, recorded.TEMPERATURE)])
def test_the_analysers_types_are_the_contracts(topic, type_name):
    assert type_name == contract.TOPICS[topic].type_name
    assert type_name in recorded.DECODED


def _top_level_fields(type_name: str) -> set[str]:
    """Field names of the message itself (its text up to the first nested definition)."""
    own = message_definition(type_name).split("\n" + "=" * 80 + "\n")[0]
    return {m.group(1) for m in re.finditer(r"^\s*[\w/\[\]<=]+\s+(\w+)\s*(?:#.*)?$", own, re.MULTILINE)}


@pytest.mark.parametrize(("type_name", "fields"), [(recorded.PLC, recorded.PLC_FIELDS),
                                                   (recorded.BEARING, recorded.BEARING_FIELDS)])
def test_the_fields_the_analyser_reads_are_the_messages(type_name, fields):
    assert set(fields) <= _top_level_fields(type_name), set(fields) - _top_level_fields(type_name)

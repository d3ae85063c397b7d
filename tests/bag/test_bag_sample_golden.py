"""The sample bag in bags/ (recorded by `tbm-rig experiment`) as a golden file."""

from __future__ import annotations

from pathlib import Path

import pytest

from tbm_rig_ros.bag import BagReader, message_definition, read_metadata
from tbm_rig_ros.model.fingerprint import MODEL_HASH_KEY, VERSION_KEY, model_hash, simulator_parameters

SAMPLE = Path(__file__).parents[2] / "bags" / "sample" / "bag"
EXPECTED_TYPES = {
    "/clock": "rosgraph_msgs/msg/Clock",
    "/rig/plc/state": "tbm_rig_msgs/msg/PlcState",
    "/rig/bearing/state": "tbm_rig_msgs/msg/BearingState",
    "/rig/bearing/vibration": "tbm_rig_msgs/msg/VibrationBlock",
    "/rig/sensors/dh5980_x/accel": "tbm_rig_msgs/msg/AccelBlock",
    "/rig/sensors/dh5980_y/accel": "tbm_rig_msgs/msg/AccelBlock",
    "/rig/sensors/thermo_body/temperature": "sensor_msgs/msg/Temperature",
}


def test_topics_and_types():
    with BagReader(SAMPLE) as reader:
        assert {t: i.type for t, i in reader.topics.items()} == EXPECTED_TYPES


def test_metadata_counts_match_the_mcap_summary_and_the_messages():
    meta = read_metadata(SAMPLE)
    assert meta.version == 9 and meta.storage_identifier == "mcap"
    counted: dict[str, int] = {}
    with BagReader(SAMPLE) as reader:
        for raw in reader.messages():
            counted[raw.topic] = counted.get(raw.topic, 0) + 1
    assert {t.name: t.message_count for t in meta.topics} == counted
    assert meta.message_count == sum(counted.values())
    # 12.5 s program + 4 s ramp-down at 0.05 s per step
    assert counted["/rig/sensors/dh5980_x/accel"] == counted["/rig/bearing/vibration"] >= 330


@pytest.mark.parametrize("topic", ["/rig/plc/state", "/rig/bearing/state", "/rig/sensors/dh5980_x/accel"])
def test_recorded_schema_is_todays_msg_definition(topic):
    """A change of a .msg file without re-recording the sample shows up here."""
    with BagReader(SAMPLE) as reader:
        recorded = reader.schema(topic)
        type_name = reader.topics[topic].type
    assert recorded == message_definition(type_name)
    assert "MSG: std_msgs/Header" in recorded and "MSG: builtin_interfaces/Time" in recorded


def test_the_sample_bag_records_todays_model():
    """A change of a model parameter without re-recording the sample shows up here: the sample's
    measurement would no longer be what today's simulator makes (`tbm-rig analyse` says so too)."""
    custom = read_metadata(SAMPLE).custom_data
    today = model_hash(simulator_parameters(custom["model_profile"]), custom["vibration_model"])
    recorded = custom.get(MODEL_HASH_KEY)
    assert recorded == today, (f"bags/sample/bag records {MODEL_HASH_KEY}={recorded} (tbm_rig_ros "
                               f"{custom.get(VERSION_KEY)}), today's model is {today}: run "
                               "scripts/record_sample_bag.py to re-record the sample bag")

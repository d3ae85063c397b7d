"""System test: the real graph, each node its own process, records a few seconds of rig time.

Runs `tbm-rig experiment` (graph up, PLC program, recording, drain, shutdown, analysis) in its own
ROS_DOMAIN_ID on localhost, on a pseudo-terminal as a user's shell would give it, then asserts from
the bag alone — read by our reader and by rosbags — that every topic arrived, complete and in
order, and from the screen that the live bar was drawn.
"""

from __future__ import annotations


import numpy as np
import pytest

from rosbags.highlevel import AnyReader  # noqa: E402

from tbm_rig_ros import contract
from tbm_rig_ros.analysis import load_run  # noqa: E402
from tbm_rig_ros.bag import BagReader  # noqa: E402
from tbm_rig_ros.experiment.run import DEFAULT_GRAPH
from tbm_rig_ros.launch import load_graph
from waiting import run_tbm_rig_on_a_terminal  # noqa: E402

pytestmark = pytest.mark.system

PROGRAM = """
name: system-test
interference_um: 30
steps:
  - {name: run-up, thrust_n: 0, speed_rpm: 20, duration_s: 1.5}
  - {name: cut, thrust_n: 5000, speed_rpm: 20, duration_s: 10}
  - {name: unload, thrust_n: 0, speed_rpm: 0, duration_s: 1}
"""
TOPICS = contract.published_types(load_graph(DEFAULT_GRAPH).nodes)  # {topic: type}, /clock included
STEP_NS = 50_000_000  # bearing_sim step_sec default


@pytest.fixture(scope="module")
def experiment(tmp_path_factory):
    out = tmp_path_factory.mktemp("experiment")
    program = out / "program.yaml"
    program.write_text(PROGRAM)
    output = run_tbm_rig_on_a_terminal("experiment", "--out", str(out / "run"), "--program", str(program),
                                       "--timeout-s", "120")
    return out / "run" / "bag", output


def test_the_terminal_shows_the_live_bar_and_the_nodes_output(experiment):
    _, screen = experiment
    assert "experiment system-test" in screen and "rig 0:00:12 / 0:00:12" in screen, screen[-3000:]
    assert "ETA" in screen and "\x1b[" in screen   # drawn in place
    assert "[bearing_sim]" in screen and "[experiment] program 'system-test' done" in screen


def test_every_topic_was_recorded_with_its_type(experiment):
    bag, _ = experiment
    with BagReader(bag) as reader:
        topics = {name: info.type for name, info in reader.topics.items()}
    assert topics == TOPICS


def test_no_sequence_gaps_and_nothing_lost_at_the_start(experiment):
    run = load_run(experiment[0])
    for topic, stats in run.stats.items():
        assert stats.count > 0, topic
        assert stats.sequence_gaps == 0, f"{topic}: {stats}"
        assert stats.first_sequence == 1, f"{topic} starts at {stats.first_sequence}"


def test_blocks_cover_rig_time_without_holes(experiment):
    run = load_run(experiment[0])
    for topic, acc in run.accel.items():
        assert set(np.diff(acc.block_stamps_ns)) == {STEP_NS}, topic
        assert set(np.diff(acc.block_sequences)) == {1}, topic
        assert acc.block_sizes.sum() == acc.samples_mps2.size
        assert np.all(acc.block_sizes == round(STEP_NS * acc.sample_rate_hz / 1e9)), topic
    duration_s = 12.5  # program length; the ramp-down after it adds more
    for acc in run.accel.values():
        assert acc.samples_mps2.size >= duration_s * acc.sample_rate_hz


def test_temperature_readings_sit_on_a_one_second_grid(experiment):
    run = load_run(experiment[0])
    (series,) = run.temperature.values()
    steps = np.diff(series.stamps_ns)
    assert set(steps) == {1_000_000_000}
    assert len(series.stamps_ns) >= 10


def test_rosbags_reads_the_bag_from_its_own_schemas(experiment):
    bag, _ = experiment
    with AnyReader([bag]) as reader:
        counts = {c.topic: 0 for c in reader.connections}
        for connection, _, raw in reader.messages():
            msg = reader.deserialize(raw, connection.msgtype)
            counts[connection.topic] += 1
            if connection.msgtype == contract.TOPICS[contract.PLC_STATE].type_name:
                assert 0.0 <= msg.thrust_n <= 5000.0
    assert set(counts) == set(TOPICS)
    with BagReader(bag) as ours:
        assert counts == {t: i.message_count for t, i in ours.topics.items()}


def test_thrust_reached_the_program_setpoint_and_the_analysis_ran(experiment):
    bag, output = experiment
    run = load_run(bag)
    assert run.plc.values["thrust_n"].max() == 5000.0
    assert run.plc.values["speed_rpm"].max() == 20.0
    assert "measured" in output and "model" in output
    assert f"bag: {bag}" in output


def test_mcap_ros2_decoder_reads_every_message_from_the_file_alone(experiment):
    from mcap.reader import make_reader
    from mcap_ros2.decoder import DecoderFactory
    bag, _ = experiment
    (mcap_file,) = bag.glob("*.mcap")
    counts: dict[str, int] = {}
    with mcap_file.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        assert reader.get_header().profile == "ros2"
        for _, channel, _, msg in reader.iter_decoded_messages():
            counts[channel.topic] = counts.get(channel.topic, 0) + 1
            if channel.topic == contract.accel_topic("dh5980_x"):
                assert len(msg.samples_mps2) == 1000 and msg.header.frame_id == "seat_x"
    with BagReader(bag) as ours:
        assert counts == {t: i.message_count for t, i in ours.topics.items()}

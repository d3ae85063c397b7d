"""System test: a bag played into a fresh recorder comes back message for message, byte for byte."""

from __future__ import annotations

import time
from collections import defaultdict
from pathlib import Path

import pytest

from tbm_rig_ros import contract
from tbm_rig_ros.bag import BagReader  # noqa: E402
from waiting import ChildProcess  # noqa: E402

pytestmark = pytest.mark.system

SAMPLE = Path(__file__).resolve().parents[2] / "bags" / "sample" / "bag"
IGNORED = {"/rosout", "/parameter_events", contract.DIAGNOSTICS}
RATES = [5.0, 100.0]  # 100: the maximum; each topic has < 1000 messages (the history depth)
PLAY_TIMEOUT_S = 60.0


def payloads(bag: Path) -> dict[str, list[bytes]]:
    out: dict[str, list[bytes]] = defaultdict(list)
    with BagReader(bag) as reader:
        for msg in reader.messages():
            if msg.topic not in IGNORED:
                out[msg.topic].append(msg.data)
    return dict(out)


@pytest.mark.parametrize("rate", RATES)
def test_playing_the_sample_into_a_recorder_reproduces_every_message(tmp_path, ros_env, rate):
    recorded = tmp_path / "replayed"
    with BagReader(SAMPLE) as sample:
        bag_duration_s = sample.metadata.duration_ns / 1e9
    with ChildProcess.python("-m", "tbm_rig_ros.nodes.recorder", "--ros-args", "-p", f"output:={recorded}",
                             "-p", "all_topics:=true", env=ros_env) as recorder:
        recorder.wait_for_line(r"\]: ready$", timeout_s=30)
        with ChildProcess.python("-m", "tbm_rig_ros.nodes.player", "--ros-args", "-p", f"bag:={SAMPLE}",
                                 "-p", f"rate:={rate}", "-p", "wait_for_subscribers:=1",
                                 env=ros_env) as player:
            player.wait_for_line("subscribers matched", timeout_s=30)
            started = time.monotonic()
            assert player.proc.wait(timeout=PLAY_TIMEOUT_S) == 0, player.output()
            played_s = time.monotonic() - started
            player.wait_for_line(r"finished: 2398 messages played", timeout_s=5)  # 2234 before issue 25
        assert recorder.stop(timeout_s=30) == 0, recorder.output()
        recorder.wait_for_line(r"bag closed: ", timeout_s=5)
    # paced by the bag's log times: 19.65 s of rig time at rate 5 take ≈ 3.9 s of wall time
    # (plus up to ≈ 3 s for the final acknowledgements: Fast DDS's heartbeat period)
    assert 0.95 * bag_duration_s / rate <= played_s <= bag_duration_s / rate + 10.0, played_s
    expected, got = payloads(SAMPLE), payloads(recorded)
    assert sorted(got) == sorted(expected)
    for topic, messages in expected.items():
        assert len(got[topic]) == len(messages), topic
        assert got[topic] == messages, f"{topic}: payloads differ"

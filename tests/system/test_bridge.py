"""System test: the rig's graph with the live bridge (`graphs/rig_with_bridge.yaml`) runs a short
programme flat out while a Foxglove-protocol client (`nodes/test_bridge_client.py`: websockets,
subprotocol foxglove.sdk.v1) watches the PLC state and both 20 kHz accelerometers.

Before the run, hostile clients (a plain TCP probe, an old-protocol client, bad JSON, an unknown
op, an unknown channel, an unknown subscription, a malformed subscribe, binary garbage, a frame
over the server's limit) try the bridge; then the well-behaved client gets every block, each
decoded against the advertised schema, and the recorder's bag has nothing lost."""

from __future__ import annotations

import contextlib
import re
import socket
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from nodes.test_bridge_client import FoxgloveClient
from waiting import isolated_ros_env, wait_until

from tbm_rig_ros import contract
from tbm_rig_ros.launch import Launcher, load_graph

pytestmark = pytest.mark.system

GRAPH = resources.files("tbm_rig_ros") / "graphs" / "rig_with_bridge.yaml"
PROGRAM = """
name: bridge-test
interference_um: 30
steps:
  - {name: run-up, thrust_n: 0, speed_rpm: 20, duration_s: 2}
  - {name: cut, thrust_n: 2000, speed_rpm: 20, duration_s: 3}
  - {name: unload, thrust_n: 0, speed_rpm: 0, duration_s: 1}
"""
ACCEL_X, ACCEL_Y = contract.accel_topic("dh5980_x"), contract.accel_topic("dh5980_y")
WATCHED = (contract.PLC_STATE, ACCEL_X, ACCEL_Y)
URL_LINE = re.compile(r"on ws://127\.0\.0\.1:(\d+) ")
OVER_LIMIT_BYTES = 17 << 20  # the SDK refuses a client frame over 16 MiB


@dataclass
class Run:
    bag: Path
    client: FoxgloveClient
    hostile: dict[str, object]
    received: dict[str, int]  # the recorder's count per topic at the end
    bridge_alive_after_run: bool
    launcher_code: int
    bridge_log: list[str] = field(default_factory=list)


def bridge_url(launcher: Launcher, timeout_s: float = 30.0) -> str:
    """The URL the bridge logs once it listens (port 0: a free one)."""
    def logged() -> re.Match | None:
        assert launcher.poll().get("bridge") is None, launcher.output("bridge")
        return next(filter(None, map(URL_LINE.search, launcher.output("bridge"))), None)

    def poll() -> None:  # blocks briefly (returns at once if the graph ends)
        with contextlib.suppress(TimeoutError):
            launcher.wait(timeout_s=0.05)
    wait_until(lambda: logged() is not None, timeout_s, "the bridge's URL", poll)
    return f"ws://127.0.0.1:{logged().group(1)}"


def hostile_clients(url: str, topic: str) -> dict[str, object]:
    """Everything a bad client can send; what the bridge answered."""
    from websockets.exceptions import ConnectionClosed, InvalidStatus
    seen: dict[str, object] = {}
    host, port = url.removeprefix("ws://").split(":")
    with socket.create_connection((host, int(port)), timeout=10) as probe:
        probe.sendall(b"\x16\x03\x01 not http at all\r\n\r\n")
        seen["tcp_probe_reply"] = probe.recv(4096)
    try:
        FoxgloveClient(url, subprotocols=("foxglove.websocket.v1",)).close()
        seen["old_subprotocol"] = "accepted"
    except InvalidStatus as exc:
        seen["old_subprotocol"] = exc.response.status_code
    with FoxgloveClient(url) as bad:
        channel_id = bad.channel(topic)["id"]
        for text in ("not json", '{"op": "bogus"}', '{"op": "subscribe", "subscriptions": [{"id": "x"}]}',
                     '{"op": "subscribe", "subscriptions": [{"id": 1, "channelId": 99999}]}',
                     '{"op": "unsubscribe", "subscriptionIds": [4242]}'):
            bad.ws.send(text)
        bad.ws.send(b"\xff\x00garbage")
        bad.send_json({"op": "subscribe", "subscriptions": [{"id": 2, "channelId": channel_id}]})
        bad.send_json({"op": "unsubscribe", "subscriptionIds": [2]})
        bad.wait_for(lambda: len(bad.statuses) >= 4, 10, "status errors for the bad messages")
        bad.ws.ping().wait(5)  # still connected
        seen["statuses"] = [s["message"] for s in bad.statuses]
        seen["open_after_bad_messages"] = not bad.closed_by_server
    with FoxgloveClient(url) as huge:
        huge.channel(topic)
        try:
            huge.ws.send(bytes(OVER_LIMIT_BYTES))
        except (OSError, ConnectionClosed):
            pass  # the server may close while the frame is still being sent
        huge.wait_for(lambda: huge.closed_by_server, 20, "the server to drop the over-limit client")
        seen["huge_frame_closed"] = huge.closed_by_server
    return seen


def run_programme(out: Path) -> Run:
    from tbm_rig_ros.experiment.conductor import Conductor
    from tbm_rig_ros.experiment.run import prepare_graph
    from tbm_rig_ros.model.profiles import Profile
    from tbm_rig_ros.plc import load_program
    (out / "program.yaml").write_text(PROGRAM)
    program = load_program(out / "program.yaml")
    graph = load_graph(GRAPH).with_parameters("bridge", {"port": 0, "discovery_period_sec": 0.1})
    graph = prepare_graph(graph, out / "bag", program, Profile.PHYSICAL)
    recorded = [t for t in graph.node("recorder").parameters["topics"] if t]
    with isolated_ros_env(), (out / "graph.log").open("w") as log, Launcher(graph, sink=log) as launcher:
        launcher.start()
        url = bridge_url(launcher)
        client = FoxgloveClient(url)
        with client, Conductor() as conductor:
            hostile = hostile_clients(url, ACCEL_X)
            subscriptions = {topic: client.subscribe(topic) for topic in WATCHED}
            conductor.wait_for(lambda: all(f"watched: subscribed {t} " in "\n".join(launcher.output("bridge"))
                                           for t in WATCHED), 20, "the bridge to subscribe")
            conductor.wait_until_wired(recorded, timeout_s=60.0)
            conductor.run_program(program)
            conductor.start_simulator()
            conductor.follow_program(program, 60.0, lambda rig_s, plc: None)
            conductor.stop_simulator()
            conductor.wait_until_drained(timeout_s=60.0)
            received = {t: int(r["received"]) for t, r in conductor.recorder_reports[-1].items()}
            client.wait_for(lambda: all(client.count(subscriptions[t]) >= received[t] for t in (ACCEL_X, ACCEL_Y)),
                            20, "the client to get every accelerometer block the recorder got")
            alive = launcher.poll().get("bridge") is None
        code = launcher.shutdown()
        bridge_log = launcher.output("bridge")
    client.subscriptions = subscriptions  # type: ignore[attr-defined]
    return Run(out / "bag", client, hostile, received, alive, code, bridge_log)


@pytest.fixture(scope="module")
def run(tmp_path_factory) -> Run:
    return run_programme(tmp_path_factory.mktemp("bridge"))


def frames(run: Run, topic: str):
    return run.client.received(run.client.subscriptions[topic])


def test_the_client_decodes_accelerometer_blocks_against_the_advertised_schema(run):
    channel = run.client.channels[ACCEL_X]
    assert (channel["encoding"], channel["schemaName"], channel["schemaEncoding"]) == \
        ("cdr", "tbm_rig_msgs/msg/AccelBlock", "ros2msg")
    assert "MSG: std_msgs/Header" in channel["schema"] and "MSG: builtin_interfaces/Time" in channel["schema"]
    got = frames(run, ACCEL_X)
    decoder = run.client.decoder(ACCEL_X)
    blocks = [decoder.decode(frame, i) for i, frame in enumerate(got, 1)]
    assert len(blocks) >= 120  # 6 s of rig time at 20 blocks/s, and the ramp-down after it
    assert {(b.sample_rate_hz, len(b.samples_mps2), b.header.frame_id) for b in blocks} == {(20000.0, 1000, "seat_x")}
    assert np.all(np.diff([b.sequence for b in blocks]) == 1)
    samples = np.concatenate([b.samples_mps2 for b in blocks])
    assert np.all(np.isfinite(samples)) and 0.01 < np.sqrt(np.mean(samples ** 2)) < 100.0
    stamps = np.array([b.header.stamp.sec * 10**9 + b.header.stamp.nanosec for b in blocks])
    assert set(np.diff(stamps)) == {50_000_000}
    log_times = np.array([f.log_time_ns for f in got])  # the bridge's rig clock, integer ns
    assert np.all(np.diff(log_times) >= 0) and np.all(np.abs(log_times - stamps) < 2 * 10**9)


def test_the_client_decodes_the_plc_state_of_the_programme(run):
    decoder = run.client.decoder(contract.PLC_STATE)
    states = [decoder.decode(f, i) for i, f in enumerate(frames(run, contract.PLC_STATE), 1)]
    assert max(s.thrust_n for s in states) == 2000.0 and max(s.speed_rpm for s in states) == 20.0
    assert {s.program_name for s in states} >= {"bridge-test"}
    assert np.all(np.diff([s.sequence for s in states]) == 1)


def test_hostile_clients_are_refused_and_the_bridge_serves_on(run):
    hostile = run.hostile
    assert hostile["tcp_probe_reply"] in (b"",) or b"400" in hostile["tcp_probe_reply"]
    assert hostile["old_subprotocol"] == 400
    assert hostile["open_after_bad_messages"] is True and hostile["huge_frame_closed"] is True
    statuses = " | ".join(hostile["statuses"])
    assert "Invalid message" in statuses and "Unknown channel ID: 99999" in statuses
    assert run.bridge_alive_after_run and run.launcher_code == 0
    assert len(frames(run, ACCEL_Y)) >= 120  # the well-behaved client, after all that
    assert not any("Traceback" in line for line in run.bridge_log)


def test_the_bridge_adds_no_loss_to_the_recording(run):
    from tbm_rig_ros.analysis import load_run
    from tbm_rig_ros.bag import read_metadata
    custom = read_metadata(run.bag).custom_data
    lost = {k: v for k, v in custom.items() if k.startswith("recorder.lost.")}
    assert set(lost) >= {f"recorder.lost.{ACCEL_X}", f"recorder.lost.{ACCEL_Y}"}
    assert set(lost.values()) == {"0"}, lost
    for topic, stats in load_run(run.bag).stats.items():
        assert stats.sequence_gaps == 0, f"{topic}: {stats}"
    for topic in (ACCEL_X, ACCEL_Y):  # and the client saw every block the recorder did
        assert len(frames(run, topic)) == run.received[topic], topic

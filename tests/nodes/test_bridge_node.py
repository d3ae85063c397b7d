"""The bridge node (`tbm-rig-bridge`) against a publisher in this process: late topics are served,
a ROS subscription exists only while a client watches, payloads are the publisher's CDR, bad
parameters are refused, vanished topics are withdrawn and Ctrl-C stops it cleanly."""

from __future__ import annotations

import re
import signal
import sys
from pathlib import Path

from nodes.test_bridge_client import FoxgloveClient
from waiting import ChildProcess, wait_until

from tbm_rig_ros import contract

BIN = Path(sys.executable).parent
PORT_LINE = r"serving .* on ws://127\.0\.0\.1:(\d+) "


def start_bridge(env, *params: str) -> tuple[ChildProcess, str]:
    args = [str(BIN / "tbm-rig-bridge"), "--ros-args", "-p", "port:=0", "-p", "discovery_period_sec:=0.1",
            *[a for p in params for a in ("-p", p)]]
    bridge = ChildProcess(args, env=env)
    port = re.search(PORT_LINE, bridge.wait_for_line(PORT_LINE, timeout_s=30)).group(1)
    return bridge, f"ws://127.0.0.1:{port}"


def bridge_readers(probe, topic: str) -> int:
    return sum(1 for info in probe.get_subscriptions_info_by_topic(topic) if info.node_name == "bridge")


def test_a_late_topic_is_served_only_while_watched_with_the_publishers_bytes(ros_env, ros_probe):
    from tbm_rig_msgs.msg import PlcState

    from tbm_rig_ros.nodes.qos import DATA_QOS
    probe, spin = ros_probe
    topic = contract.PLC_STATE
    bridge, url = start_bridge(ros_env, 'host:="a b"')
    with bridge, FoxgloveClient(url) as client:
        assert "host='a b' refused" in bridge.output()  # and kept 127.0.0.1: the URL above
        assert client.ws.subprotocol == "foxglove.sdk.v1" and topic not in client.channels
        pub = probe.create_publisher(PlcState, topic, DATA_QOS)  # appears after the bridge started
        raw_seen: list[bytes] = []
        probe.create_subscription(PlcState, topic, raw_seen.append, DATA_QOS, raw=True)
        channel = client.channel(topic)
        assert (channel["encoding"], channel["schemaName"], channel["schemaEncoding"]) == \
            ("cdr", "tbm_rig_msgs/msg/PlcState", "ros2msg")
        wait_until(lambda: bridge_readers(probe, topic) == 0, 5, "no subscription before a watcher", spin)

        sid = client.subscribe(topic)
        wait_until(lambda: bridge_readers(probe, topic) == 1 and pub.get_subscription_count() >= 2, 10,
                   "the bridge to subscribe", spin)
        sent = [0]

        def publish_and_spin() -> None:
            sent[0] += 1
            pub.publish(PlcState(sequence=sent[0], thrust_n=5000.0, program_name="bridge-test"))
            spin()
        wait_until(lambda: client.count(sid) >= 5, 20, "5 frames", publish_and_spin)
        frames, decoder = client.received(sid), client.decoder(topic)
        decoded = [decoder.decode(f, i) for i, f in enumerate(frames, 1)]
        sequences = [m.sequence for m in decoded]
        assert sequences == list(range(sequences[0], sequences[0] + len(frames)))  # in order, none lost
        assert {(m.thrust_n, m.program_name) for m in decoded} == {(5000.0, "bridge-test")}
        # the bytes a raw reader gets (the probe's own, in-process: without the up to 3 bytes of
        # padding the wire form carries), not re-encoded
        wait_until(lambda: len(raw_seen) >= sequences[-1], 10, "the probe's raw copies", spin)
        for frame, message in zip(frames, decoded):
            raw = raw_seen[message.sequence - 1]
            assert frame.data[:len(raw)] == raw and frame.data[len(raw):] in (b"", b"\0", b"\0\0", b"\0\0\0")

        client.unsubscribe(sid)
        wait_until(lambda: bridge_readers(probe, topic) == 0, 10, "the bridge to unsubscribe", spin)
        with FoxgloveClient(url) as second:
            second.subscribe(topic)
            wait_until(lambda: bridge_readers(probe, topic) == 1, 10, "a second client's subscription", spin)
        wait_until(lambda: bridge_readers(probe, topic) == 0, 10, "the disconnect to unsubscribe", spin)

        probe.destroy_publisher(pub)
        client.wait_for(lambda: topic not in client.channels, 10, "the withdrawal of the vanished topic")
        bridge.proc.send_signal(signal.SIGINT)
        assert bridge.proc.wait(timeout=20) == 0, bridge.output()
    assert "Traceback" not in bridge.output() and "KeyboardInterrupt" not in bridge.output()
    assert f"messages forwarded: {topic}" in bridge.output()


def test_a_busy_port_ends_the_bridge_with_one_line(ros_env):
    import socket
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        with ChildProcess([str(BIN / "tbm-rig-bridge"), "--ros-args", "-p", f"port:={port}"], env=ros_env) as bridge:
            assert bridge.proc.wait(timeout=30) != 0
        assert f"bridge: cannot listen on 127.0.0.1:{port}" in bridge.output()
        assert "Traceback" not in bridge.output()

"""A Foxglove WebSocket protocol client for the bridge's tests, written with `websockets` (not the
SDK): it offers the subprotocol `foxglove.sdk.v1`, collects `advertise` / `unadvertise` / `status`
and the binary `messageData` frames, and decodes payloads against the advertised schema with the
project's own decoder (`bag.typestore.MessageDecoder`). The other bridge tests import it
(`from nodes.test_bridge_client import FoxgloveClient`); the tests below check its frame parsing.

messageData (server → client, binary): opcode 0x01, uint32 subscription id, uint64 log time (ns),
then the payload; all little endian.
"""

from __future__ import annotations

import contextlib
import json
import struct
import threading
import time
from dataclasses import dataclass
from typing import Any, Callable

import pytest

SUBPROTOCOL = "foxglove.sdk.v1"
MESSAGE_DATA = 0x01
_FRAME = struct.Struct("<BIQ")


@dataclass(frozen=True)
class Frame:
    """One messageData frame, with what `MessageDecoder` needs of a payload."""

    subscription_id: int
    log_time_ns: int
    data: bytes
    topic: str = ""


def parse_message_data(frame: bytes) -> tuple[int, int, bytes]:
    """(subscription id, log time ns, payload) of a messageData frame; ValueError otherwise."""
    if len(frame) < _FRAME.size or frame[0] != MESSAGE_DATA:
        raise ValueError(f"not a messageData frame: {frame[:13].hex()}")
    _, subscription_id, log_time_ns = _FRAME.unpack_from(frame)
    return subscription_id, log_time_ns, frame[_FRAME.size:]


class FoxgloveClient:
    """One connection; a reader thread collects what the server sends."""

    def __init__(self, url: str, timeout_s: float = 10.0, subprotocols: tuple[str, ...] = (SUBPROTOCOL,)) -> None:
        from websockets.sync.client import connect
        self._stack = contextlib.ExitStack()
        self.ws = self._stack.enter_context(connect(url, subprotocols=list(subprotocols), max_size=None,
                                                    open_timeout=timeout_s))
        self.server_info: dict[str, Any] = {}
        self.channels: dict[str, dict[str, Any]] = {}  # topic → advertise entry
        self.statuses: list[dict[str, Any]] = []
        self.frames: dict[int, list[Frame]] = {}  # subscription id → frames, in order
        self.topics: dict[int, str] = {}  # subscription id → topic
        self.closed_by_server = False
        self._changed = threading.Condition()
        self._next_id = 1
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    def _read(self) -> None:
        from websockets.exceptions import ConnectionClosed
        try:
            for message in self.ws:
                with self._changed:
                    self._take(message)
                    self._changed.notify_all()
        except ConnectionClosed:
            pass
        with self._changed:
            self.closed_by_server = True
            self._changed.notify_all()

    def _take(self, message: str | bytes) -> None:
        if isinstance(message, bytes):
            if message[:1] == bytes([MESSAGE_DATA]):
                sid, log_time_ns, data = parse_message_data(message)
                self.frames.setdefault(sid, []).append(Frame(sid, log_time_ns, data, self.topics.get(sid, "")))
            return
        body = json.loads(message)
        op = body.get("op")
        if op == "serverInfo":
            self.server_info = body
        elif op == "advertise":
            self.channels.update({c["topic"]: c for c in body["channels"]})
        elif op == "unadvertise":
            gone = set(body["channelIds"])
            self.channels = {t: c for t, c in self.channels.items() if c["id"] not in gone}
        elif op == "status":
            self.statuses.append(body)

    def wait_for(self, condition: Callable[[], bool], timeout_s: float, what: str) -> None:
        deadline = time.monotonic() + timeout_s
        with self._changed:
            while not condition():
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    raise AssertionError(f"timed out after {timeout_s:g} s waiting for {what}")
                self._changed.wait(timeout=min(remaining, 0.2))

    def channel(self, topic: str, timeout_s: float = 20.0) -> dict[str, Any]:
        self.wait_for(lambda: topic in self.channels, timeout_s, f"the advertisement of {topic}")
        return self.channels[topic]

    def subscribe(self, topic: str, timeout_s: float = 20.0) -> int:
        channel_id = self.channel(topic, timeout_s)["id"]
        with self._changed:
            sid, self._next_id = self._next_id, self._next_id + 1
            self.topics[sid] = topic
        self.send_json({"op": "subscribe", "subscriptions": [{"id": sid, "channelId": channel_id}]})
        return sid

    def unsubscribe(self, sid: int) -> None:
        self.send_json({"op": "unsubscribe", "subscriptionIds": [sid]})

    def send_json(self, body: Any) -> None:
        self.ws.send(json.dumps(body))

    def count(self, sid: int) -> int:
        with self._changed:
            return len(self.frames.get(sid, ()))

    def received(self, sid: int) -> list[Frame]:
        with self._changed:
            return list(self.frames.get(sid, ()))

    def decoder(self, *topics: str):
        """The project's decoder for `topics`, built from their advertised schemas only."""
        from tbm_rig_ros.bag.typestore import MessageDecoder
        return MessageDecoder("bridge", {t: (self.channels[t]["schemaName"], self.channels[t]["schema"],
                                             self.channels[t]["schemaEncoding"]) for t in topics})

    def close(self) -> None:
        self._stack.close()
        self._reader.join(timeout=5)

    def __enter__(self) -> FoxgloveClient:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def test_a_message_data_frame_is_parsed():
    frame = _FRAME.pack(MESSAGE_DATA, 7, 1_234_567_890_123) + b"\x00\x01\x00\x00payload"
    assert parse_message_data(frame) == (7, 1_234_567_890_123, b"\x00\x01\x00\x00payload")


@pytest.mark.parametrize("frame", [b"", b"\x02" + bytes(12), b"\x01" + bytes(5)])
def test_anything_else_is_refused(frame):
    with pytest.raises(ValueError, match="not a messageData frame"):
        parse_message_data(frame)

"""The live bridge's rules (`tbm-rig bridge`), pure: which topics it serves, how each is described
to a Foxglove/Lichtblick client, and who watches what. No rclpy, no Foxglove SDK: the node
(`tbm_rig_ros.nodes.bridge`) turns these into ROS subscriptions and SDK channels.

A channel is described as foxglove_bridge describes a ROS topic: ``message_encoding`` ``cdr``,
schema name ``pkg/msg/Type``, schema encoding ``ros2msg`` and, as schema data, the full
concatenated definition (the top-level ``.msg`` text and every dependency after a line of
``=``): `bag.schema.message_definition`, the text our bags carry as their MCAP schema. Payloads
are the raw CDR bytes of a ``raw=True`` subscription, never re-encoded.

Topic names may hold ``{name}`` (a node's name, as in `tbm_rig_ros.contract`): the pattern
``/rig/sensors/{name}/accel`` serves every accelerometer that appears, a device's included.
"""

from __future__ import annotations

import ipaddress
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from tbm_rig_ros.bag.errors import BagError
from tbm_rig_ros.bag.schema import message_definition, ros2_type_name
from tbm_rig_ros.transport.errors import TransportError

__all__ = ["DEFAULT_HOST", "DEFAULT_PORT", "MESSAGE_ENCODING", "SCHEMA_ENCODING", "BridgeError",
           "ChannelSpec", "TopicFilter", "Watchers", "channel_spec", "check_host", "check_port"]

DEFAULT_PORT = 8765  # foxglove_bridge's and the viewers' default
DEFAULT_HOST = "127.0.0.1"  # this machine only; 0.0.0.0 opens the bridge to the network
PORT_RANGE = range(0, 65536)  # 0: the system picks a free port
MESSAGE_ENCODING = "cdr"
SCHEMA_ENCODING = "ros2msg"
_NAME_FIELD = re.compile(r"\\\{name\\\}")  # "{name}" after re.escape


class BridgeError(TransportError):
    """A bridge option or topic that cannot be served; the message names the option and value."""


def check_port(port: object) -> int:
    """`port` as an int in 0–65535 (0 = pick a free port), else BridgeError naming it."""
    if isinstance(port, bool) or not isinstance(port, int) or port not in PORT_RANGE:
        raise BridgeError(f"port={port!r} refused: allowed an int 0–65535 (0: pick a free port)")
    return port


def check_host(host: object) -> str:
    """`host` as a non-empty name or IP address to listen on, else BridgeError naming it."""
    if not isinstance(host, str) or not host.strip() or any(c.isspace() for c in host):
        raise BridgeError(f"host={host!r} refused: allowed an IP address or host name "
                          f"({DEFAULT_HOST} this machine only, 0.0.0.0 every interface)")
    try:
        ipaddress.ip_address(host)
    except ValueError:
        if not re.fullmatch(r"[A-Za-z0-9]([A-Za-z0-9.-]{0,252})", host):
            raise BridgeError(f"host={host!r} refused: not an IP address or host name") from None
    return host


def _check_topic(topic: object) -> str:
    if not isinstance(topic, str) or not topic.startswith("/") or any(c.isspace() for c in topic):
        raise BridgeError(f"topics: {topic!r} refused: allowed absolute topic names "
                          "(/rig/plc/state; {name} for any node's name)")
    return topic


@dataclass(frozen=True)
class TopicFilter:
    """The topics a bridge serves: exact names, or patterns with ``{name}`` (one path segment)."""

    names: tuple[str, ...]
    _patterns: tuple[re.Pattern[str], ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "names", tuple(_check_topic(t) for t in self.names))
        patterns = [re.compile(_NAME_FIELD.sub("[^/]+", re.escape(t)) + r"\Z") for t in self.names]
        object.__setattr__(self, "_patterns", tuple(patterns))

    @classmethod
    def of(cls, wanted: Iterable[str], defaults: Iterable[str]) -> TopicFilter:
        """`wanted` (empty strings ignored: a ROS list parameter cannot be empty), else `defaults`."""
        chosen = tuple(t for t in wanted if t)
        return cls(chosen or tuple(defaults))

    def selected(self, topic: str) -> bool:
        return any(p.match(topic) for p in self._patterns)

    def serve(self, graph: Iterable[tuple[str, Sequence[str]]]) -> dict[str, str]:
        """{topic: type} of what the graph has (`get_topic_names_and_types`) that is selected;
        a topic with several types is served with its first, as the recorder records it."""
        return {topic: types[0] for topic, types in graph if types and self.selected(topic)}


@dataclass(frozen=True)
class ChannelSpec:
    """What a client is told about one topic (the protocol's `advertise` entry)."""

    topic: str
    schema_name: str  # pkg/msg/Type
    schema_data: bytes  # the full ros2msg definition, dependencies included
    message_encoding: str = MESSAGE_ENCODING
    schema_encoding: str = SCHEMA_ENCODING


def channel_spec(topic: str, type_name: str, search_paths: Sequence[Path] | None = None) -> ChannelSpec:
    """The channel of `topic` carrying `type_name`; BridgeError if its definition is not installed
    (a viewer could not decode the payloads without it)."""
    try:
        definition = message_definition(type_name, search_paths)
        return ChannelSpec(_check_topic(topic), ros2_type_name(type_name), definition.encode("utf-8"))
    except BagError as exc:
        raise BridgeError(f"topic {topic} [{type_name}] not served: {exc}") from None


@dataclass
class Watchers:
    """Which clients watch which channel. `watch` answers True for the first watcher of a channel
    (subscribe to the ROS topic), `unwatch` True once the last one has gone (unsubscribe).
    Events for a channel or client it never saw are ignored: the SDK reports an unsubscribe
    also for a channel that was just removed. Not thread-safe: the node applies the SDK's
    events on its own thread, in their order."""

    _by_channel: dict[int, set[int]] = field(default_factory=dict)

    def watch(self, channel_id: int, client_id: int) -> bool:
        clients = self._by_channel.setdefault(channel_id, set())
        first = not clients
        clients.add(client_id)
        return first

    def unwatch(self, channel_id: int, client_id: int) -> bool:
        clients = self._by_channel.get(channel_id)
        if not clients or client_id not in clients:
            return False
        clients.discard(client_id)
        if clients:
            return False
        del self._by_channel[channel_id]
        return True

    def forget(self, channel_id: int) -> None:
        """The channel is gone (its topic vanished): nobody watches it any more."""
        self._by_channel.pop(channel_id, None)

    def watched(self, channel_id: int) -> bool:
        return bool(self._by_channel.get(channel_id))

    def clients(self, channel_id: int) -> frozenset[int]:
        return frozenset(self._by_channel.get(channel_id, ()))

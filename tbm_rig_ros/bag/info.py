"""``ros2 bag info``-style text for a bag (rosbag2_py ``format_bag_meta_data``), without ROS.

The layout (labels padded to 19 columns, ``Topic: ... | Type: ... | Count: ... |
Serialization Format: ...``) is rosbag2's. Counts, times and files come from the MCAP
files themselves; ``ROS Distro`` and custom data from metadata.yaml. Two additions: the
times carry the exact nanoseconds, and each topic is followed by its offered QoS profiles.
Dates are local time, as rosbag2 prints them (``time.localtime``). Every chunk is read
(CRC-checked) and every message decoded with its topic's schema, so a damaged file or a
schema that does not match its payloads is reported (BagError) rather than summarised.
"""

from __future__ import annotations

import time
from pathlib import Path

from .metadata import NO_MESSAGES_START_NS
from .qos import DURATION_INFINITE_NS, QosProfile
from .reader import BagReader
from .typestore import MessageDecoder

_INDENT = 19
_NS_PER_S = 1_000_000_000


def format_size(size_bytes: int) -> str:
    """rosbag2's ``format_file_size``: B, KiB, MiB, ... with one decimal above bytes."""
    size = float(size_bytes)
    units = ("B", "KiB", "MiB", "GiB", "TiB")
    index = 0
    while size >= 1024 and index < len(units) - 1:
        size /= 1024
        index += 1
    return f"{size:.0f} {units[index]}" if index == 0 else f"{size:.1f} {units[index]}"


def format_time_point(stamp_ns: int) -> str:
    """``Nov 14 2023 22:13:20.123 (1700000000.123456789)``: local date, ms, exact ns."""
    seconds, rest_ns = divmod(stamp_ns, _NS_PER_S)
    date = time.strftime("%b %e %Y %H:%M:%S", time.localtime(seconds))
    return f"{date}.{rest_ns // 1_000_000:03d} ({seconds}.{rest_ns:09d})"


def _format_duration_ns(duration_ns: int) -> str:
    seconds, rest_ns = divmod(duration_ns, _NS_PER_S)
    return f"{seconds}.{rest_ns:09d}s"


def _format_policy_time(ns: int) -> str:
    return "infinite" if ns == DURATION_INFINITE_NS else f"{ns} ns"


def format_qos(profile: QosProfile) -> str:
    """One offered QoS profile in one line."""
    history = (f"{profile.history} ({profile.depth})" if profile.history == "keep_last"
               else profile.history)
    return (f"reliability: {profile.reliability}, durability: {profile.durability}, "
            f"history: {history}, liveliness: {profile.liveliness}, "
            f"deadline: {_format_policy_time(profile.deadline)}, "
            f"lifespan: {_format_policy_time(profile.lifespan)}")


def _lines(label: str, items: list[str]) -> list[str]:
    """``label`` padded to the indent, then the items one per line, aligned."""
    head = f"{label:<{_INDENT}}"
    if not items:
        return [head.rstrip()]
    return [head + items[0], *(" " * _INDENT + item for item in items[1:])]


def bag_info(path: Path | str) -> str:
    """The ``ros2 bag info`` text of the bag at ``path``; BagError if it cannot be read."""
    with BagReader(Path(path)) as reader:
        files = reader.files_metadata
        yaml_meta = reader.metadata
        topics = list(reader.topics.values())
        size = sum(p.stat().st_size for p in reader.file_paths)
        names = [p.name for p in reader.file_paths]
        for _ in MessageDecoder.for_bag(reader).checked(reader.messages()):
            pass  # reads every chunk and decodes every message: BagError at the first bad one
    empty = files.message_count == 0 or files.starting_time_ns == NO_MESSAGES_START_NS
    start = 0 if empty else files.starting_time_ns
    out = [""]
    out += _lines("Files:", names)
    out += _lines("Bag size:", [format_size(size)])
    out += _lines("Storage id:", [yaml_meta.storage_identifier or "mcap"])
    out += _lines("ROS Distro:", [yaml_meta.ros_distro or "unknown"])
    out += _lines("Duration:", [_format_duration_ns(files.duration_ns)])
    out += _lines("Start:", [format_time_point(start)])
    out += _lines("End:", [format_time_point(start + files.duration_ns)])
    out += _lines("Messages:", [str(files.message_count)])
    topic_items: list[str] = []
    for topic in topics:
        topic_items.append(f"Topic: {topic.name} | Type: {topic.type} | "
                           f"Count: {topic.message_count} | "
                           f"Serialization Format: {topic.serialization_format}")
        topic_items.extend(f"  QoS: {format_qos(q)}" for q in topic.offered_qos_profiles)
    out += _lines("Topic information:", topic_items)
    custom = [f"{key}: {value}" for key, value in sorted(yaml_meta.custom_data.items())]
    out += _lines("Custom data:", custom or ["(none)"])
    return "\n".join(out) + "\n"

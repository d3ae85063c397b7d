"""Every message published is in the bag: a bag checked against its publishers' own accounts.

Two independent accounts of a run: each node's shutdown line ``published /topic: N messages``
(`PUBLISHED_LINE`, what its publishers sent), and the messages the bag holds, counted one by
one. `check_published` compares them per topic, and reads the recorder's own verdict in the
bag's custom data (`transport.end_of_run`: missing, published before recording, not reported).
Pure: no ROS; the soak script and the system tests use it.
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Iterable
from pathlib import Path

from tbm_rig_ros.bag import BagReader, read_metadata

__all__ = ["PUBLISHED_LINE", "bag_counts", "check_published", "logged_counts"]

PUBLISHED_LINE = "published {topic}: {count} messages"
_LINE = re.compile(re.escape(PUBLISHED_LINE).replace(r"\{topic\}", r"(?P<topic>/\S+)")
                   .replace(r"\{count\}", r"(?P<count>\d+)"))


def logged_counts(output: str) -> dict[str, int]:
    """{topic: count} from the nodes' shutdown lines (summed over the nodes publishing a topic)."""
    counts: Counter[str] = Counter()
    for match in _LINE.finditer(output):
        counts[match["topic"]] += int(match["count"])
    return dict(counts)


def bag_counts(bag: Path) -> dict[str, int]:
    """{topic: messages}, counted by reading every message of the bag."""
    with BagReader(bag) as reader:
        return dict(Counter(m.topic for m in reader.messages()))


def check_published(bag: Path, output: str, topics: Iterable[str] | None = None) -> list[str]:
    """What breaks the equality, one line each (empty: every message each publisher logged is
    in the bag, and the recorder reported nothing missing, early or unreported), for the topics
    the publishers logged (or `topics`)."""
    logged, recorded, custom = logged_counts(output), bag_counts(bag), dict(read_metadata(bag).custom_data)
    wanted = sorted(logged if topics is None else topics)
    if not wanted:
        return ["no publisher logged its count"]
    problems = [f"{t}: published {logged.get(t)}, recorded {recorded.get(t, 0)}"
                for t in wanted if logged.get(t) != recorded.get(t, 0)]
    for t in wanted:
        if logged.get(t) == 0 and recorded.get(t, 0) == 0 and f"recorder.published.{t}" not in custom:
            continue  # nothing published: a recorder stopped before it discovered the node has no count

        expected = {"published": str(logged.get(t)), "missing": "0", "before_recording": "0"}
        problems += [f"{t}: custom data recorder.{key}.{t}={custom.get(f'recorder.{key}.{t}')!r}, "
                     f"expected {value!r}" for key, value in expected.items()
                     if custom.get(f"recorder.{key}.{t}") != value]
        if f"recorder.unreported.{t}" in custom:
            problems.append(f"{t}: publishers that did not report: {custom[f'recorder.unreported.{t}']}")
    return problems

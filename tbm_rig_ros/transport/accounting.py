"""Received / written / lost per topic, with loss counted per publisher (pure, no ROS).

DDS publication sequence numbers count per publisher (per DataWriter, identified by its GID). A
gap in one publisher's numbers is loss: `sequence - last - 1` messages it sent that never
arrived. A publisher seen for the first time is not a loss, whatever its first number (it may have
published before the recorder matched it), nor is a publisher that leaves. A number at or below the
publisher's last one (a reordered or repeated sample) is counted as received and not as loss.
"""

from __future__ import annotations

from dataclasses import dataclass, field

SEQUENCE_UNSUPPORTED = 0  # rmw: RMW_MESSAGE_INFO_SEQUENCE_NUMBER_UNSUPPORTED


@dataclass
class TopicCounts:
    """The running counts of one recorded topic."""

    received: int = 0
    written: int = 0
    last_sequence_by_publisher: dict[bytes, int] = field(default_factory=dict)
    first_sequence_by_publisher: dict[bytes, int] = field(default_factory=dict)
    lost_by_publisher: dict[bytes, int] = field(default_factory=dict)

    def on_received(self, publisher_gid: bytes, sequence: int) -> None:
        """Count one message taken from DDS, and the loss its sequence number reveals."""
        self.received += 1
        if sequence == SEQUENCE_UNSUPPORTED:
            self.last_sequence_by_publisher.setdefault(publisher_gid, SEQUENCE_UNSUPPORTED)
            self.first_sequence_by_publisher.setdefault(publisher_gid, SEQUENCE_UNSUPPORTED)
            return
        last = self.last_sequence_by_publisher.get(publisher_gid)
        if last is None:
            self.first_sequence_by_publisher[publisher_gid] = sequence
        elif last != SEQUENCE_UNSUPPORTED and sequence > last + 1:
            self.lost_by_publisher[publisher_gid] = self.lost_by_publisher.get(publisher_gid, 0) \
                + sequence - last - 1
        if last is None or sequence > last:
            self.last_sequence_by_publisher[publisher_gid] = sequence

    @property
    def lost(self) -> int:
        """Messages lost in gaps, over every publisher."""
        return sum(self.lost_by_publisher.values())

    @property
    def publishers(self) -> int:
        """How many distinct publishers (GIDs) sent at least one received message."""
        return len(self.last_sequence_by_publisher)

    @property
    def unwritten(self) -> int:
        return self.received - self.written


def accounting_custom_data(counts: dict[str, TopicCounts]) -> dict[str, str]:
    """{topic: counts} → metadata custom_data keys `recorder.<what>.<topic>`."""
    out = {}
    for topic, c in sorted(counts.items()):
        out[f"recorder.received.{topic}"] = str(c.received)
        out[f"recorder.written.{topic}"] = str(c.written)
        out[f"recorder.lost.{topic}"] = str(c.lost)
        out[f"recorder.publishers.{topic}"] = str(c.publishers)
    return out


def summary_table(counts: dict[str, TopicCounts]) -> str:
    """The recorder's closing table: one line per topic."""
    lines = [f"{'topic':40s} {'received':>9s} {'written':>9s} {'lost':>6s} {'publishers':>10s}"]
    lines += [f"{t:40s} {c.received:9d} {c.written:9d} {c.lost:6d} {c.publishers:10d}"
              for t, c in sorted(counts.items())]
    return "\n".join(lines)

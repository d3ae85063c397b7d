"""The ordered end of a recorded run, and the published counts a bag is checked against (pure).

Every publishing node of ours counts what it publishes on each topic (`nodes.publications`).
At the end of a run it stops publishing, keeps its writers alive and reports its counts on
`contract.PUBLISHED_REPORT`. The recorder takes until it holds every reported writer's last
sequence, answers on `contract.TAKEN_REPORT`, and only then do the publishers destroy their
writers. Both waits are bounded; when the recorder's runs out it names what is missing.

This module holds the arithmetic of that exchange, with no ROS: the reports, the recorder's
ledger of which node owns which writer (GID), each node's verdict, and the custom-data keys.

Counting. A DDS writer numbers its samples 1, 2, 3 … (one per `publish`), so a node's count on
a topic is also its writer's last sequence number. For one (node, topic) with count C whose
writer's first received number is F, last L, with G numbers lost in between:

- *published before recording* = F − 1: sent before the recorder had matched the writer;
- *missing* = C − L + G: published while recorded, and not taken (the tail C − L, and gaps).

A writer the recorder never took from has F − 1 unknown; all C then count as missing (nothing
of it is in the bag). A node whose report never came (SIGKILLed, or a device of another
project) is named as *not reporting*, and nothing is counted missing for it.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from tbm_rig_ros.transport.accounting import TopicCounts
from tbm_rig_ros.transport.errors import SelectionError

__all__ = ["END_WAIT_S", "Gate", "NodeVerdict", "PublisherReport", "RecordingLedger", "format_gates",
           "parse_gates", "published_custom_data"]

END_WAIT_S = 3.5
"""How long the recorder waits at the end of a run for every reporting node's report and last
sequence (wall s). Below the launcher's 5 s SIGINT grace, so the ordered stop never meets SIGTERM;
the publishers wait this plus `PUBLISHER_MARGIN_S` for the recorder's answer."""
PUBLISHER_MARGIN_S = 0.5


WRITERS_KEY = "writers:"  # KeyValue key prefix: the GIDs (hex, comma-separated) of a topic's writers


@dataclass(frozen=True)
class PublisherReport:
    """What one node published: {topic: messages} (each also its writer's last sequence), and
    {topic: its writers' GIDs}, so the recorder needs no graph lookup to find them."""

    node: str
    counts: Mapping[str, int]
    writers: Mapping[str, tuple[bytes, ...]] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if not self.node.startswith("/"):
            raise ValueError(f"node={self.node!r} refused: a fully qualified node name (/ns/name)")
        for topic, count in self.counts.items():
            if isinstance(count, bool) or not isinstance(count, int) or count < 0:
                raise ValueError(f"{self.node}: count of {topic}={count!r} refused: an int >= 0")
        object.__setattr__(self, "counts", MappingProxyType(dict(self.counts)))
        object.__setattr__(self, "writers", MappingProxyType(dict(self.writers)))

    def pairs(self) -> list[tuple[str, str]]:
        """(topic, count) and (``writers:``topic, GIDs in hex) as strings: a DiagnosticStatus's
        KeyValues."""
        out = [(topic, str(count)) for topic, count in sorted(self.counts.items())]
        out += [(WRITERS_KEY + topic, ",".join(g.hex() for g in gids))
                for topic, gids in sorted(self.writers.items())]
        return out

    @classmethod
    def from_pairs(cls, node: str, pairs: Iterable[tuple[str, str]]) -> PublisherReport:
        """The report from its KeyValue strings; ValueError naming a value that does not parse."""
        counts, writers = {}, {}
        for key, text in pairs:
            try:
                if key.startswith(WRITERS_KEY):
                    writers[key[len(WRITERS_KEY):]] = tuple(bytes.fromhex(h) for h in text.split(",") if h)
                else:
                    counts[key] = int(text)
            except ValueError:
                raise ValueError(f"{node}: {key}={text!r} refused: a count is an int >= 0, "
                                 "writers are hex GIDs separated by commas") from None
        return cls(node, counts, writers)


@dataclass(frozen=True)
class NodeVerdict:
    """One reporting node at the end: per topic recorded, published / before recording / missing."""

    node: str
    published: Mapping[str, int]
    before_recording: Mapping[str, int]
    missing: Mapping[str, int]

    @property
    def complete(self) -> bool:
        return not any(self.missing.values())

    def line(self) -> str:
        """The recorder's one-line answer to the node (`TAKEN_REPORT`)."""
        if self.complete:
            return f"all taken: {sum(self.published.values())} messages on {len(self.published)} topics"
        return "missing: " + ", ".join(f"{t} {n}" for t, n in sorted(self.missing.items()) if n)


@dataclass
class RecordingLedger:
    """The recorder's side: reports received, and which node owns which writer of a topic."""

    reports: dict[str, PublisherReport] = field(default_factory=dict)
    owners: dict[tuple[str, bytes], str] = field(default_factory=dict)  # (topic, gid) → node

    def on_report(self, report: PublisherReport) -> None:
        self.reports[report.node] = report
        for topic, gids in report.writers.items():
            for gid in gids:
                self.owners[(topic, gid)] = report.node

    def on_writer(self, topic: str, gid: bytes, node: str) -> None:
        """A writer seen in the graph; a name the graph does not know yet never replaces one."""
        if UNKNOWN_NODE not in node or (topic, gid) not in self.owners:
            self.owners[(topic, gid)] = node

    def writers_of(self, node: str, topic: str) -> list[bytes]:
        """The node's writers of the topic: those its report names, else those the graph showed."""
        report = self.reports.get(node)
        if report is not None and topic in report.writers:
            return list(report.writers[topic])
        return [gid for (t, gid), owner in self.owners.items() if t == topic and owner == node]

    def verdict(self, report: PublisherReport, counts: Mapping[str, TopicCounts]) -> NodeVerdict:
        """The node's counts against what was taken, for the topics being recorded."""
        published, before, missing = {}, {}, {}
        for topic, count in report.counts.items():
            if topic not in counts:
                continue  # not recorded
            seen, last, lost, earlier = _taken(counts[topic], self.writers_of(report.node, topic))
            published[topic] = count
            before[topic] = earlier
            missing[topic] = max(0, count - last + lost) if seen else count
        return NodeVerdict(report.node, published, before, missing)

    def verdicts(self, counts: Mapping[str, TopicCounts]) -> dict[str, NodeVerdict]:
        return {node: self.verdict(report, counts) for node, report in sorted(self.reports.items())}

    def unreported(self, counts: Mapping[str, TopicCounts], ignore: Iterable[str] = ()) -> dict[str, list[str]]:
        """{topic: nodes that published on it and sent no report}, for topics being recorded."""
        skip = set(ignore)
        out: dict[str, set[str]] = {}
        for (topic, _gid), node in self.owners.items():
            if topic in counts and topic not in skip and node not in self.reports:
                out.setdefault(topic, set()).add(node)
        return {topic: sorted(nodes) for topic, nodes in sorted(out.items())}


def _taken(counts: TopicCounts, gids: list[bytes]) -> tuple[bool, int, int, int]:
    """(anything taken, last sequence, lost, published before recording) summed over the node's
    writers on the topic that sent anything (several writers of one node add up)."""
    seen = [g for g in gids if g in counts.last_sequence_by_publisher]
    last = sum(counts.last_sequence_by_publisher[g] for g in seen)
    lost = sum(counts.lost_by_publisher.get(g, 0) for g in seen)
    before = sum(max(0, counts.first_sequence_by_publisher[g] - 1) for g in seen)
    return bool(seen), last, lost, before


def published_custom_data(verdicts: Mapping[str, NodeVerdict],
                          unreported: Mapping[str, list[str]]) -> dict[str, str]:
    """Metadata custom_data keys: per topic `recorder.published.`, `recorder.before_recording.`,
    `recorder.missing.`, `recorder.unreported.` (nodes that did not report); per node and topic
    `recorder.published_by.<node>.<topic>` (count = its writer's last sequence)."""
    out: dict[str, str] = {}
    totals: dict[str, list[int]] = {}
    for node, v in sorted(verdicts.items()):
        for topic, count in sorted(v.published.items()):
            out[f"recorder.published_by.{node}.{topic}"] = str(count)
            total = totals.setdefault(topic, [0, 0, 0])
            total[0] += count
            total[1] += v.before_recording[topic]
            total[2] += v.missing[topic]
    for topic, (count, before, missing) in sorted(totals.items()):
        out[f"recorder.published.{topic}"] = str(count)
        out[f"recorder.before_recording.{topic}"] = str(before)
        out[f"recorder.missing.{topic}"] = str(missing)
    for topic, nodes in sorted(unreported.items()):
        out[f"recorder.unreported.{topic}"] = ",".join(nodes)
    return out


UNKNOWN_NODE = "_NODE_NAME_UNKNOWN_"  # rmw's name for a node whose discovery info has not come
GATE_SEPARATOR = "="
NODE_SEPARATOR = ","
RECORDERS_SEPARATOR = ":"


@dataclass(frozen=True)
class Gate:
    """What a topic's messages wait for: `readers` reader nodes (counted: a device standing in for
    a node has a name of its own) among which every one of `recorders` (named: a reader from
    outside the graph, a conductor or an echo, must not stand in for the recorder)."""

    readers: int
    recorders: frozenset[str] = frozenset()

    def text(self) -> str:
        return f"{self.readers} readers" + (f", {', '.join(sorted(self.recorders))} among them"
                                           if self.recorders else "")


def parse_gates(values: Iterable[str]) -> dict[str, Gate]:
    """``["/rig/plc/state=2:/recorder", "/clock=5", …]`` (the `await_subscribers` parameter) →
    {topic: Gate}; `SelectionError` naming an entry that is not ``/topic=N[:/node[,/node...]]``
    with N in 1–1000."""
    gates = {}
    for value in values:
        if not value:
            continue
        topic, sep, rest = value.partition(GATE_SEPARATOR)
        number, _, names = rest.partition(RECORDERS_SEPARATOR)
        recorders = frozenset(names.split(NODE_SEPARATOR)) if names else frozenset()
        if (not sep or not topic.startswith("/") or not number.isdigit() or not 1 <= int(number) <= 1000
                or not all(n.startswith("/") and len(n) > 1 for n in recorders)):
            raise SelectionError(f"await_subscribers entry {value!r} refused: allowed "
                                 "'/topic=N[:/recorder[,/recorder...]]' with N in 1–1000")
        gates[topic] = Gate(int(number), recorders)
    return gates


def format_gates(gates: Mapping[str, Gate]) -> list[str]:
    """{topic: Gate} → the `await_subscribers` parameter's strings."""
    return [f"{topic}{GATE_SEPARATOR}{g.readers}"
            + (RECORDERS_SEPARATOR + NODE_SEPARATOR.join(sorted(g.recorders)) if g.recorders else "")
            for topic, g in sorted(gates.items())]

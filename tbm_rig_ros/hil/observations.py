"""What `tbm-rig hil check` records of a live device topic, for `hil.rules` to judge.

The live watcher (a ROS adapter) fills these in; nothing here knows ROS. Per message: when it
arrived on the host's wall clock, its `header.stamp`, its `sequence`, how many samples it held,
the `sample_rate_hz` it declared, and a summary of its values. Per publisher: the QoS it offers
(as the graph reports it, in rosbag2's policy names, `contract.Qos`'s vocabulary). Times are
integer nanoseconds: `arrival_ns` on the host's wall clock (``time.time_ns()``), `stamp_ns` as the
device stamped it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ValueSummary:
    """The values of one message: an AccelBlock's samples (m/s²), or one temperature (°C)."""

    count: int
    nonfinite: int       # NaN or ±inf among them
    min: float           # of the finite values (NaN when none is finite)
    max: float
    rms: float

    @classmethod
    def of(cls, values: np.ndarray | list[float] | float) -> ValueSummary:
        array = np.atleast_1d(np.asarray(values, dtype=float))
        finite = array[np.isfinite(array)]
        if finite.size == 0:
            return cls(int(array.size), int(array.size), math.nan, math.nan, math.nan)
        return cls(int(array.size), int(array.size - finite.size), float(finite.min()), float(finite.max()),
                   float(np.sqrt(np.mean(finite * finite))))

    @property
    def peak(self) -> float:
        """Largest magnitude of the finite values."""
        return max(abs(self.min), abs(self.max))


@dataclass(frozen=True)
class MessageObservation:
    arrival_ns: int                  # host wall clock when the watcher took it
    stamp_ns: int                    # header.stamp
    values: ValueSummary
    sequence: int | None = None      # AccelBlock.sequence; None for a message without one
    sample_rate_hz: float | None = None   # AccelBlock.sample_rate_hz as declared; None for a reading
    frame_id: str = ""

    @property
    def sample_count(self) -> int:
        return self.values.count


@dataclass(frozen=True)
class PublisherQos:
    """The QoS one publisher of the topic offers (`get_publishers_info_by_topic`)."""

    node: str              # the publishing node's name, with its namespace
    reliability: str       # reliable, best_effort, ... (`contract.RELIABILITY`, or "unknown")
    durability: str        # volatile, transient_local, ...
    history: str           # keep_last, keep_all
    depth: int


@dataclass(frozen=True)
class RigCondition:
    """The operating point the PLC reported during the watch (median of `/rig/plc/state`), if the
    watcher read it: lets the units rule compare an accelerometer's level with the model's."""

    radial_load_n: float
    speed_rpm: float
    interference_um: float

    @property
    def loaded(self) -> bool:
        return self.radial_load_n > 0.0 and self.speed_rpm > 0.0


@dataclass(frozen=True)
class Observations:
    """Everything seen of one role's topic during one watch."""

    topic: str
    type_names: tuple[str, ...]          # the topic's types as the graph reports them
    publishers: tuple[PublisherQos, ...]
    messages: tuple[MessageObservation, ...]   # in arrival order
    start_ns: int                        # host wall clock: the watch's start and end
    end_ns: int
    rig: RigCondition | None = None

    @property
    def duration_ns(self) -> int:
        return self.end_ns - self.start_ns

    def column(self, name: str) -> np.ndarray:
        """One int64 field of every message (`arrival_ns`, `stamp_ns`, `sample_count`)."""
        return np.array([getattr(m, name) for m in self.messages], dtype=np.int64)

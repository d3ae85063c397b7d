"""Faults a programme schedules for rehearsal: what goes wrong, on which node, when, for how long.

A programme's optional ``faults:`` list (`tbm_rig_ros.plc.program`), at rig times from the
programme's start::

    faults:
      - {kind: dropout, target: dh5980_x, at_s: 30, duration_s: 5}        # radio dropout: no blocks
      - {kind: stuck, target: dh5980_y, at_s: 40, duration_s: 2}          # the last value, repeated
      - {kind: nan, target: thermo_body, at_s: 50, duration_s: 1}         # readings NaN
      - {kind: spike, target: dh5980_x, at_s: 60, duration_s: 0.01, magnitude: 50}   # + 50 m/s²
      - {kind: clock_skew, target: dh5980_x, at_s: 70, duration_s: 10, offset_s: 0.2, skew_ppm: 100}
      - {kind: silent, target: thermo_body, at_s: 90, duration_s: 5}      # the probe says nothing

Here only the schedule: kinds, `Fault`, its checks (every error names the fault, the field, the
allowed range and the value) and the mapping form (`fault_as_dict`, what a bag records). What a
fault does to a sensor's output is `tbm_rig_ros.hil.faults` (numpy; the nodes call it). Pure: the
standard library only. Times are integer nanoseconds of rig time.
"""

from __future__ import annotations

import enum
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from tbm_rig_ros.plc.errors import PlcInputError

SIMULATOR = "bearing_sim"
"""The simulator: a fault on it acts on the true vibration every accelerometer reads."""
SPIKE_MAX = 1000.0
"""Assumed: the largest spike accepted, in the target's units (m/s² for an accelerometer and the
simulator, K for the probe): a hundred times the rig's largest peak (≈ 9 m/s² at 8000 N, 40 rpm,
`model.predict_steady`) and far beyond any temperature the rig can reach."""
SKEW_MAX_PPM = 1000.0
"""Assumed: a crystal oscillator is off by 20–100 ppm; 1000 ppm is a broken clock."""
OFFSET_MAX_NS = 3600 * 10**9
"""Assumed: a clock off by more than an hour is not set at all; rehearse that with sim time."""
DURATION_MAX_NS = 3600 * 10**9
"""Assumed: a rehearsed fault lasts at most an hour; longer is a broken device, not a rehearsal."""


class FaultKind(enum.Enum):
    DROPOUT = "dropout"        # radio dropout: no block published while active (a sequence gap)
    STUCK = "stuck"            # every sample or reading: the last value before the fault
    NAN = "nan"                # every sample or reading NaN
    SPIKE = "spike"            # `magnitude` added to every sample or reading while active
    CLOCK_SKEW = "clock_skew"  # stamps offset by `offset_ns` + `skew_ppm` × time since start
    SILENT = "silent"          # the probe publishes nothing while active


ACCELEROMETERS = ("dh5980_x", "dh5980_y")
PROBES = ("thermo_body",)
"""The graph's sensor nodes (`program.SENSOR_NODES` is these: what a programme's `sensors` name)."""
TARGETS: dict[FaultKind, tuple[str, ...]] = {
    FaultKind.DROPOUT: ACCELEROMETERS + (SIMULATOR,),
    FaultKind.STUCK: ACCELEROMETERS + PROBES + (SIMULATOR,),
    FaultKind.NAN: ACCELEROMETERS + PROBES + (SIMULATOR,),
    FaultKind.SPIKE: ACCELEROMETERS + PROBES + (SIMULATOR,),
    FaultKind.CLOCK_SKEW: ACCELEROMETERS + PROBES,
    FaultKind.SILENT: PROBES,
}
"""Which nodes each kind may target (a radio dropout is an accelerometer's; silence, the probe's)."""


@dataclass(frozen=True)
class Fault:
    """One scheduled fault: active for rig times in [start_rig_ns, start_rig_ns + duration_ns)."""

    kind: FaultKind
    target: str
    start_rig_ns: int          # from the programme's start (or, injected live, the rig's clock)
    duration_ns: int
    magnitude: float = 0.0     # SPIKE only: added, in the target's units (m/s², K)
    offset_ns: int = 0         # CLOCK_SKEW only: the stamps' constant offset
    skew_ppm: float = 0.0      # CLOCK_SKEW only: the stamps' drift, from the fault's start

    def __post_init__(self) -> None:
        _check_fault(self)

    @property
    def end_rig_ns(self) -> int:
        return self.start_rig_ns + self.duration_ns

    def active(self, t_ns: int, origin_ns: int = 0) -> bool:
        """Whether rig time `t_ns` is inside the fault, its times counted from `origin_ns`."""
        return origin_ns + self.start_rig_ns <= t_ns < origin_ns + self.end_rig_ns

    def describe(self) -> str:
        extra = {FaultKind.SPIKE: f" of {self.magnitude:g}",
                 FaultKind.CLOCK_SKEW: f" of {self.offset_ns * 1e-9:g} s, {self.skew_ppm:g} ppm"}
        return (f"{self.kind.value}{extra.get(self.kind, '')} on {self.target} at "
                f"{self.start_rig_ns * 1e-9:g} s for {self.duration_ns * 1e-9:g} s")


def _refuse(fault: Fault | str, message: str) -> PlcInputError:
    where = fault if isinstance(fault, str) else f"{fault.kind.value} on {fault.target}"
    return PlcInputError(f"{where}: {message}")


def _check_int(fault: Fault, field: str, low: int, high: int) -> None:
    value = getattr(fault, field)
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise _refuse(fault, f"{field}={value!r} refused: allowed an int {low}–{high}")


def _check_fault(fault: Fault) -> None:
    if not isinstance(fault.kind, FaultKind):
        raise _refuse("fault", f"kind={fault.kind!r} refused: allowed {[k.value for k in FaultKind]}")
    if fault.target not in TARGETS[fault.kind]:
        raise _refuse(fault, f"target={fault.target!r} refused: allowed {list(TARGETS[fault.kind])}")
    _check_int(fault, "start_rig_ns", 0, 2**62)
    _check_int(fault, "duration_ns", 1, DURATION_MAX_NS)
    _check_int(fault, "offset_ns", -OFFSET_MAX_NS, OFFSET_MAX_NS)
    _check_kind_fields(fault)


def _check_kind_fields(fault: Fault) -> None:
    spike, skew = fault.kind is FaultKind.SPIKE, fault.kind is FaultKind.CLOCK_SKEW
    if not (math.isfinite(fault.magnitude) and abs(fault.magnitude) <= (SPIKE_MAX if spike else 0.0)):
        allowed = f"a finite value, 0 < |magnitude| ≤ {SPIKE_MAX:g}" if spike else "0 (spike only)"
        raise _refuse(fault, f"magnitude={fault.magnitude:g} refused: allowed {allowed}")
    if spike and fault.magnitude == 0.0:
        raise _refuse(fault, f"magnitude=0 refused: allowed 0 < |magnitude| ≤ {SPIKE_MAX:g}")
    if not (math.isfinite(fault.skew_ppm) and abs(fault.skew_ppm) <= (SKEW_MAX_PPM if skew else 0.0)):
        allowed = f"−{SKEW_MAX_PPM:g}…{SKEW_MAX_PPM:g} ppm" if skew else "0 (clock_skew only)"
        raise _refuse(fault, f"skew_ppm={fault.skew_ppm:g} refused: allowed {allowed}")
    if not skew and fault.offset_ns:
        raise _refuse(fault, f"offset_ns={fault.offset_ns} refused: allowed 0 (clock_skew only)")
    if skew and not fault.offset_ns and not fault.skew_ppm:
        raise _refuse(fault, "offset_s=0 and skew_ppm=0 refused: a clock skew needs one of them non-zero")


# --- the mapping form: a programme's `faults:` entry, a bag's record -------------------------

_FAULT_KEYS = {"kind", "target", "at_s", "duration_s", "magnitude", "offset_s", "skew_ppm"}


def parse_fault(where: str, raw: Any) -> Fault:
    """One ``faults:`` entry → `Fault`; `PlcInputError` naming `where`, the field and the value."""
    if not isinstance(raw, dict):
        raise _refuse(where, f"expected a mapping, got {raw!r}")
    unknown = set(raw) - _FAULT_KEYS
    if unknown:
        raise _refuse(where, f"unknown field(s) {sorted(unknown)}; allowed {sorted(_FAULT_KEYS)}")
    for key in ("kind", "target", "at_s", "duration_s"):
        if key not in raw:
            raise _refuse(where, f"missing field '{key}'")
    kinds = {k.value: k for k in FaultKind}
    if raw["kind"] not in kinds:
        raise _refuse(where, f"kind={raw['kind']!r} refused: allowed {list(kinds)}")
    times_ns = {key: _ns(where, key, raw.get(key, 0.0), low, high) for key, low, high in (
        ("at_s", 0, 2**62), ("duration_s", 1, DURATION_MAX_NS), ("offset_s", -OFFSET_MAX_NS, OFFSET_MAX_NS))}
    try:
        return Fault(kinds[raw["kind"]], str(raw["target"]), times_ns["at_s"], times_ns["duration_s"],
                     _float(where, "magnitude", raw.get("magnitude", 0.0)), times_ns["offset_s"],
                     _float(where, "skew_ppm", raw.get("skew_ppm", 0.0)))
    except PlcInputError as exc:
        raise _refuse(where, str(exc)) from None


def fault_as_dict(fault: Fault) -> dict[str, Any]:
    """The mapping `parse_fault` reads (zero-valued optional fields left out)."""
    head: dict[str, Any] = {"kind": fault.kind.value, "target": fault.target,
                            "at_s": fault.start_rig_ns / 1e9, "duration_s": fault.duration_ns / 1e9}
    optional = {"magnitude": fault.magnitude, "offset_s": fault.offset_ns / 1e9, "skew_ppm": fault.skew_ppm}
    return {**head, **{k: v for k, v in optional.items() if v}}


LEAD_TICKS_KEY = "plc_lead_ticks"
STEP_KEY = "sim_step_sec"
PROBE_TIMEOUT_KEY = "plc_probe_timeout_sec"
PROBE_REQUIRED_KEY = "plc_probe_required"
"""The bag's custom data a run with rehearsed faults carries (`tbm-rig experiment`): the PLC's lead
and the simulator's step, which its reaction bound follows (`plc.lead`), and how the PLC watched
the probe (`plc.probe.ProbeWatch`), which a silent probe's bound follows."""

FAULT_FIELD = "fault"
EVENT_FIELD = "event"
EVENTS = {"start": True, "end": False}
"""A fault's start or end as a bag records it (a `contract.FAULTS` message's key-values): the
fault in `fault_as_dict`'s form as JSON under FAULT_FIELD, and "start" or "end" under EVENT_FIELD;
the message's stamp is the event's rig time."""


def fault_record(fault: Fault, starts: bool) -> dict[str, str]:
    """The key-values of one fault event (`FAULT_FIELD`, `EVENT_FIELD`)."""
    return {EVENT_FIELD: "start" if starts else "end", FAULT_FIELD: json.dumps(fault_as_dict(fault), sort_keys=True)}


def parse_fault_record(values: dict[str, str]) -> tuple[Fault, bool]:
    """(the fault, whether it starts) of a recorded event's key-values; `PlcInputError` naming the field."""
    event = values.get(EVENT_FIELD)
    if event not in EVENTS:
        raise _refuse("fault event", f"{EVENT_FIELD}={event!r} refused: allowed {list(EVENTS)}")
    try:
        raw = json.loads(values.get(FAULT_FIELD, ""))
    except json.JSONDecodeError as exc:
        raise _refuse("fault event", f"{FAULT_FIELD}={values.get(FAULT_FIELD)!r} is not JSON: {exc}") from None
    return parse_fault("fault event", raw), EVENTS[event]


def parse_faults(text: str, target: str) -> tuple[Fault, ...]:
    """A node's ``faults`` parameter: a JSON list of ``faults:`` entries of a programme, each
    targeting the node `target` ("" or "[]": none); `PlcInputError` naming the entry and field."""
    if not text.strip():
        return ()
    try:
        raw = json.loads(text)
    except json.JSONDecodeError as exc:
        raise _refuse("faults", f"{text!r} refused: not a JSON list of faults ({exc})") from None
    if not isinstance(raw, list):
        raise _refuse("faults", f"{text!r} refused: allowed a JSON list of faults (kind, target, at_s, duration_s)")
    faults = tuple(parse_fault(f"faults[{i}]", entry) for i, entry in enumerate(raw))
    for index, fault in enumerate(faults):
        if fault.target != target:
            raise _refuse(f"faults[{index}]", f"target={fault.target!r} refused: allowed {target!r}, this node")
    return faults


def faults_text(faults: Sequence[Fault]) -> str:
    """The ``faults`` parameter that `parse_faults` reads back: the faults as a JSON list."""
    return json.dumps([fault_as_dict(f) for f in faults], sort_keys=True)


def check_schedule(faults: Sequence[Fault], sensors: Sequence[str], duration_ns: int) -> None:
    """Every fault ends within the programme (`duration_ns`) and targets a node of its graph:
    the simulator or a sensor the programme reads."""
    for index, fault in enumerate(faults):
        where = f"fault {index} ({fault.kind.value} on {fault.target})"
        if fault.target != SIMULATOR and fault.target not in sensors:
            raise _refuse(where, f"target={fault.target!r} is not among the programme's sensors {list(sensors)}")
        if fault.end_rig_ns > duration_ns:
            raise _refuse(where, f"at_s + duration_s = {fault.end_rig_ns * 1e-9:g} s refused: allowed up to the "
                                 f"programme's end, {duration_ns * 1e-9:g} s")


def _float(where: str, field: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise _refuse(where, f"{field}={value!r} refused: not a finite number")
    return float(value)


def _ns(where: str, field: str, value: Any, low_ns: int, high_ns: int) -> int:
    """Seconds → ns, refused outside low_ns…high_ns (named in seconds, as the programme gives it)."""
    value_ns = round(_float(where, field, value) * 1e9)
    if not low_ns <= value_ns <= high_ns:
        allowed = f"> 0 and ≤ {high_ns * 1e-9:g} s" if low_ns == 1 else f"{low_ns * 1e-9:g}–{high_ns * 1e-9:g} s"
        raise _refuse(where, f"{field}={value:g} s refused: allowed {allowed}")
    return value_ns

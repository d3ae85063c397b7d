"""What the contract asks of the device that takes a node's place: `Expectation`.

Each fact is read where it lives: the topic, its type and QoS from `tbm_rig_ros.contract`; the
accelerometer's sample rate and noise from `sensors.Dh5980Config`, its block period from the
simulator's step (`contract.SIM_STEP_S`: one block per step); the probe's period from
`sensors.ThermoConfig`; the PLC's probe timeout from `plc.ProbeWatch` (the PLC reads only the body
probe, `contract.BODY_PROBE`). A graph that sets other values passes them in.
"""

from __future__ import annotations

import enum
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, replace

from tbm_rig_ros import contract
from tbm_rig_ros.hil.errors import HilInputError
from tbm_rig_ros.plc.probe import ProbeWatch
from tbm_rig_ros.sensors import Dh5980Config, ThermoConfig

_NS_PER_S = 10**9


class SensorKind(enum.Enum):
    ACCELEROMETER = contract.DH5980
    PROBE = contract.THERMO


@dataclass(frozen=True)
class Expectation:
    """What the device publishing `role`'s topic must do."""

    role: str                        # the node the device replaces, e.g. dh5980_x
    kind: SensorKind
    topic: str
    type_name: str
    qos: contract.Qos
    period_ns: int                   # between messages: a block's length, or the probe's period
    sample_rate_hz: float | None = None      # accelerometer: samples per second
    noise_rms_mps2: float | None = None      # accelerometer: the sensor's noise floor
    probe_timeout_ns: int | None = None      # the PLC's longest allowed silence (body probe only)

    @property
    def samples_per_block(self) -> int | None:
        if self.sample_rate_hz is None:
            return None
        return round(self.sample_rate_hz * self.period_ns / _NS_PER_S)


def expectation(role: str, module: str, *, sample_rate_hz: float | None = None,
                sample_period_s: float | None = None, probe_timeout_s: float | None = None,
                step_s: float = contract.SIM_STEP_S) -> Expectation:
    """The expectation for the node `role` of `module` (a sensor module of `contract.ROLES`);
    the keyword values override the defaults (a graph's node parameters)."""
    kinds = {k.value: k for k in SensorKind}
    if module not in kinds:
        raise HilInputError(f"hil check {role}: module={module!r} refused: allowed a sensor module, {sorted(kinds)}")
    port = contract.ROLES[module].publishes[0]
    head = Expectation(role, kinds[module], port.default(role), port.type_name, port.topic.qos, 0)
    if head.kind is SensorKind.ACCELEROMETER:
        config = Dh5980Config() if sample_rate_hz is None else Dh5980Config(sample_rate_hz=sample_rate_hz)
        return replace(head, period_ns=round(step_s * _NS_PER_S), sample_rate_hz=config.sample_rate_hz,
                       noise_rms_mps2=config.noise_rms_mps2)
    probe = ThermoConfig() if sample_period_s is None else ThermoConfig(sample_period_s=sample_period_s)
    watch = ProbeWatch() if probe_timeout_s is None else ProbeWatch(timeout_s=probe_timeout_s)
    timeout_ns = watch.timeout_ns if role == contract.BODY_PROBE else None
    return replace(head, period_ns=probe.sample_period_ns, probe_timeout_ns=timeout_ns)


def sensor_nodes(nodes: Iterable[contract.NodeLike]) -> dict[str, contract.NodeLike]:
    """{label: node} of a graph's sensor nodes (`contract.Role.sensor`): the roles a device can take."""
    return {getattr(node, "label", node.name): node for node in nodes if contract.role(node.module).sensor}


@dataclass(frozen=True)
class GraphRole:
    """What `tbm-rig hil check` watches for a role of a graph: the expectation, with the topic as
    the graph's node would publish it, and the PLC's state topic of the same rig."""

    expectation: Expectation
    plc_topic: str


def graph_role(nodes: Sequence[contract.NodeLike], label: str, graph_name: str = "") -> GraphRole:
    """The role of the sensor node labelled `label` with the graph's parameters (its sample rate or
    period, the simulator's step, the PLC's probe timeout); `HilInputError` naming the allowed roles."""
    roles = sensor_nodes(nodes)
    if label not in roles:
        raise HilInputError(f"check NODE={label!r} refused: allowed a sensor node of graph {graph_name!r}, "
                            f"{', '.join(sorted(roles)) or '(none)'}")
    node = roles[label]
    settings = {"sample_rate_hz": node.parameters.get("sample_rate_hz"),
                "sample_period_s": node.parameters.get("sample_period_sec")}
    for other in nodes:
        if other.module == contract.BEARING_SIM:
            settings["step_s"] = other.parameters.get("step_sec")
        if other.module == contract.PLC:
            settings["probe_timeout_s"] = other.parameters.get("probe_timeout_sec")
    exp = expectation(node.name, str(node.module), **{k: v for k, v in settings.items() if v is not None})
    (topic, _type_name), = contract.published(node, sim_time=False)
    return GraphRole(replace(exp, topic=topic), contract.in_namespace(node.namespace, contract.PLC_STATE))

"""`tbm-rig experiment`: graph up, PLC program, recording, analysis — in sim time.

The conductor is a small ROS node in this process. It waits until the graph is wired (services
up, the recorder subscribed to every topic it records), sends the program to the PLC, releases
the simulator, follows the PLC's progress, stops the simulator when the program has completed,
waits until the recorder has drained, and then shuts the graph down (the recorder closes the bag
on SIGINT). Every wait is a condition with a timeout.
"""

from __future__ import annotations

import dataclasses
import os
import sys
import time
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any, Callable, TextIO

from tbm_rig_ros import contract
from tbm_rig_ros.experiment.errors import ConductorError, ExperimentError
from tbm_rig_ros.launch.graph import GraphSpec, load_graph
from tbm_rig_ros.launch.groups import RECORDER_IN_GROUP, rig_groups, separate_processes
from tbm_rig_ros.launch.launcher import Launcher
from tbm_rig_ros.launch.run import failed_recorders
from tbm_rig_ros.launch.split import start_gate
from tbm_rig_ros.model.fingerprint import recorded_model, simulator_parameters
from tbm_rig_ros.model.profiles import Profile
from tbm_rig_ros.plc import Program, load_program
from tbm_rig_ros.plc.probe import ProbeWatch
from tbm_rig_ros.plc.faults import (LEAD_TICKS_KEY, PROBE_REQUIRED_KEY, PROBE_TIMEOUT_KEY, STEP_KEY, Fault,
                                    faults_text)

DEFAULT_GRAPH = resources.files("tbm_rig_ros") / "graphs" / "rig.yaml"
DEFAULT_PROGRAM = resources.files("tbm_rig_ros") / "programs" / "default.yaml"


Progress = Callable[[float, Any], None]  # (rig time in s, latest PlcState)


@dataclass(frozen=True)
class ExperimentResult:
    bag_path: Path
    program: Program
    wall_s: float
    launcher_code: int


def default_domain_id() -> int:
    """ROS_DOMAIN_ID from the environment, else one derived from the pid (100–199)."""
    return int(os.environ.get("ROS_DOMAIN_ID", 100 + os.getpid() % 100))


def isolated(graph: GraphSpec) -> GraphSpec:
    """The graph in a ROS domain of its own (`default_domain_id`, unless the graph names one),
    on localhost (unless the graph's env says otherwise). The environment of this process is
    left alone: the launcher gives each node the graph's domain, the conductor is told it."""
    domain = graph.domain_id if graph.domain_id is not None else default_domain_id()
    env = {"ROS_AUTOMATIC_DISCOVERY_RANGE": "LOCALHOST", **graph.env}
    return dataclasses.replace(graph, domain_id=domain, env=env)


THERMAL_ONLY_STEP_S = 1.0  # simulator step when no accelerometer is read (thermal model only)
PLC_LEAD_TICKS = 32  # the PLC ticks up to this many simulator steps ahead (`plc.lead`): its reaction bound


def prepare_graph(graph: GraphSpec, bag_path: Path, program: Program, profile: Profile,
                  lead_ticks: int = PLC_LEAD_TICKS) -> GraphSpec:
    """Recorder output and custom data (what the analyser needs to replay the model, and what made
    the bag: `model.fingerprint.recorded_model` of the simulator's resolved parameters), the
    simulator held until the conductor releases it, flat out, with the chosen model profile, and
    only the sensors the program reads."""
    graph = select_sensors(graph, program.sensors)
    vibration = _simulator_setting(graph.node("bearing_sim"), "vibration_model")
    custom = [f"program={program.name}", f"model_profile={profile.value}", f"vibration_model={vibration}"]
    if program.faults:   # what the fault section's bounds follow (`analysis.fault_records`)
        custom += _fault_bounds_record(graph, lead_ticks)
    graph = graph.with_parameters("recorder", {"output": str(bag_path), "custom_data": custom})
    graph = with_faults(graph, program.faults)
    graph = with_plc_lead(graph, lead_ticks)
    graph = graph.with_parameters("bearing_sim", {"autostart": False, "real_time_factor": 0.0,
                                                  "profile": profile.value, **start_gate(graph)})
    return with_model_record(graph)


def _fault_bounds_record(graph: GraphSpec, lead_ticks: int) -> list[str]:
    """The custom data a run with rehearsed faults carries: the PLC's lead, the simulator's step,
    and the PLC's watch on the probe (the graph's value, else the PLC's default, `plc.probe`)."""
    plc = next(n for n in graph.nodes if n.module == contract.PLC).parameters
    timeout_s = float(plc.get("probe_timeout_sec", ProbeWatch().timeout_s))
    required = bool(plc.get("probe_required", ProbeWatch().required))
    return [f"{LEAD_TICKS_KEY}={lead_ticks}", f"{STEP_KEY}={_simulator_setting(graph.node('bearing_sim'), 'step_sec')}",
            f"{PROBE_TIMEOUT_KEY}={timeout_s}", f"{PROBE_REQUIRED_KEY}={str(required).lower()}"]


def with_faults(graph: GraphSpec, faults: tuple[Fault, ...]) -> GraphSpec:
    """Each node a fault targets gets its faults (its ``faults`` parameter, `nodes.fault_injection`:
    rig times from the programme's start), and the recorder records their start and end events
    (`contract.FAULTS`)."""
    for target in sorted({f.target for f in faults}):
        graph = graph.with_parameters(target, {"faults": faults_text([f for f in faults if f.target == target])})
    if faults and "recorder" in graph.node_names:
        topics = list(graph.node("recorder").parameters.get("topics", []))
        if contract.FAULTS not in topics:
            graph = graph.with_parameters("recorder", {"topics": [*topics, contract.FAULTS]})
    return graph


def with_model_record(graph: GraphSpec) -> GraphSpec:
    """Every recorder's custom data gains what made the bag (`model.fingerprint.recorded_model`:
    the package version and the hash of the simulator's resolved model), when the graph's
    simulators (one, or one per rig) all run one model. Used by `experiment` and `up`."""
    settings = {_model_settings(n) for n in graph.nodes if n.module == contract.BEARING_SIM}
    records = {_model_record(*s) for s in settings}   # once per distinct simulator, not per rig
    if len(records) != 1:    # no simulator here, or rigs of different models: no one hash
        return graph
    record = [f"{key}={value}" for key, value in records.pop()]
    for recorder in [n for n in graph.nodes if n.module == contract.RECORDER]:
        custom = [c for c in recorder.parameters.get("custom_data", []) if c]
        given = {c.partition("=")[0] for c in custom}
        graph = graph.with_parameters(recorder.label, {"custom_data": custom + [
            pair for pair in record if pair.partition("=")[0] not in given]})
    return graph


def _model_record(profile: str, profile_file: str, structure_file: str,
                  vibration: str) -> tuple[tuple[str, str], ...]:
    params = simulator_parameters(profile, profile_file, structure_file)
    return tuple(recorded_model(params, vibration).items())


def _model_settings(sim) -> tuple[str, ...]:
    """The simulator parameters its model follows: profile, profile file, structure file, vibration model."""
    return tuple(_simulator_setting(sim, name) for name in ("profile", "profile_file", "structure_file",
                                                            "vibration_model"))


def _simulator_setting(sim, name: str) -> str:
    """The simulator node's parameter `name`: the graph's value, else the node's default."""
    from tbm_rig_ros.nodes.bearing_sim import SPECS
    return str(sim.parameters.get(name, next(s.default for s in SPECS if s.name == name)))


def with_plc_lead(graph: GraphSpec, ticks: int) -> GraphSpec:
    """Every PLC ticks `ticks` simulator steps ahead of /clock (0: lockstep)."""
    for plc in [n.name for n in graph.nodes if n.module == contract.PLC]:
        graph = graph.with_parameters(plc, {"lead_ticks": ticks})
    return graph


def select_sensors(graph: GraphSpec, sensors: tuple[str, ...]) -> GraphSpec:
    """Leave out the sensor nodes not in `sensors` and stop recording their topics. With no
    accelerometer left the simulator runs its thermal model only, in steps of
    THERMAL_ONLY_STEP_S, and the true vibration is not recorded either (every sample of an
    active sensor is still recorded). With no probe left the PLC is told so (`probe_required`
    false): it would otherwise fault, as it must when a probe it relies on goes missing."""
    absent = [n for n in graph.nodes if contract.role(n.module).sensor and n.name not in sensors]
    graph = graph.without([n.name for n in absent])
    dropped = {topic for n in absent for topic, _ in contract.published(n)}
    if any(n.module == contract.THERMO for n in absent):
        graph = _without_probe_if_none_left(graph)
    if not contract.readers(graph.nodes, contract.VIBRATION):
        dropped.add(contract.VIBRATION)
        graph = graph.with_parameters("bearing_sim", {"vibration": False, "step_sec": THERMAL_ONLY_STEP_S})
    if not dropped or "recorder" not in graph.node_names:
        return graph
    topics = [t for t in graph.node("recorder").parameters.get("topics", []) if t not in dropped]
    return graph.with_parameters("recorder", {"topics": topics})


def _without_probe_if_none_left(graph: GraphSpec) -> GraphSpec:
    """The PLC told explicitly that it runs without a body probe, if no probe node is left."""
    if any(n.module == contract.THERMO for n in graph.nodes):
        return graph
    for plc in [n.name for n in graph.nodes if n.module == contract.PLC]:
        graph = graph.with_parameters(plc, {"probe_required": False})
    return graph


def run_experiment(out_dir: Path, program_path: Path | Program | None = None,
                   graph_path: Path | None = None, sink: TextIO | None = None,
                   timeout_s: float = 600.0, profile: Profile = Profile.PHYSICAL,
                   progress: Progress | None = None, step_s: float | None = None,
                   lead_ticks: int = PLC_LEAD_TICKS, grouped: bool = True,
                   recorder_in_group: bool = RECORDER_IN_GROUP) -> ExperimentResult:
    """Run one program (a YAML path or a parsed `Program`) through the graph; the bag lands in
    `out_dir/bag`. `progress(rig_s, plc_state)` is called as the run advances (default: a line
    to `sink` every tenth of the program). `step_s`: the simulator's step (vibration block
    length) instead of the graph's, unless the run is thermal-only. `lead_ticks`: how many steps
    the PLC ticks ahead of the simulator (`plc.lead`; 0 = lockstep). `grouped`: the rig's nodes
    share one process (`launch.groups`; `recorder_in_group`: the recorder too), else each node
    runs in its own; the bags are the same."""
    program = program_path if isinstance(program_path, Program) else load_program(program_path or DEFAULT_PROGRAM)
    bag_path = Path(out_dir) / "bag"
    if bag_path.exists():
        raise ExperimentError(f"{bag_path} already exists; choose another --out")
    bag_path.parent.mkdir(parents=True, exist_ok=True)
    graph = load_graph(graph_path or DEFAULT_GRAPH)
    if step_s is not None:
        graph = graph.with_parameters("bearing_sim", {"step_sec": step_s})
    graph = isolated(prepare_graph(graph, bag_path, program, profile, lead_ticks))
    graph = rig_groups(graph, recorder_in_group) if grouped else separate_processes(graph)
    start = time.monotonic()
    with Launcher(graph, sink=sink) as launcher:
        launcher.start()
        _conduct(launcher, graph, program, timeout_s, sink or sys.stdout, progress)
        code = launcher.shutdown()
    if code != 0:
        raise ExperimentError(f"graph exited with code {code}; see the node output above")
    incomplete = failed_recorders(launcher)
    if incomplete:
        raise ExperimentError("; ".join(incomplete))
    if not (bag_path / "metadata.yaml").exists():
        raise ExperimentError(f"recorder left no bag at {bag_path}")
    return ExperimentResult(bag_path, program, time.monotonic() - start, code)


def _conduct(launcher: Launcher, graph: GraphSpec, program: Program, timeout_s: float,
             out: TextIO, progress: Progress | None) -> None:
    from tbm_rig_ros.experiment.conductor import Conductor  # rclpy is imported only here

    recorded = _recorded_topics(graph)
    with Conductor(alive=lambda: _check_alive(launcher), domain_id=graph.domain_id) as conductor:
        conductor.wait_until_wired(recorded, timeout_s=60.0)
        reply = conductor.run_program(program)
        print(f"[experiment] {reply}", file=out, flush=True)
        conductor.start_simulator()
        try:
            conductor.follow_program(program, timeout_s, progress or tenths_printer(program, out))
        except ConductorError:
            _settle(conductor)
            raise
        conductor.stop_simulator()
        conductor.wait_until_drained(timeout_s=60.0)


def _settle(conductor) -> None:
    """An abandoned programme: stop the simulator and let the recorder drain what was published
    (the FAULT and the ramp down) before the graph is shut down; best effort, the first error
    is the one reported."""
    try:
        conductor.stop_simulator()
        conductor.wait_until_drained(timeout_s=60.0)
    except ConductorError:
        pass


def tenths_printer(program: Program, out: TextIO) -> Progress:
    """A progress line every tenth of the program's rig time."""
    total_s, started, next_s = program.duration_s, time.monotonic(), [0.0]

    def report(rig_s: float, plc) -> None:
        if rig_s >= next_s[0]:
            print(f"[experiment] rig time {rig_s:7.1f} / {total_s:g} s  thrust {plc.thrust_n:6.0f} N  "
                  f"speed {plc.speed_rpm:4.1f} rpm  wall {time.monotonic() - started:5.1f} s", file=out, flush=True)
            next_s[0] = rig_s + total_s / 10
    return report


def _recorded_topics(graph: GraphSpec) -> list[str]:
    recorder = graph.node("recorder")
    return [t for t in recorder.parameters.get("topics", []) if t]


def _check_alive(launcher: Launcher) -> None:
    for name, code in launcher.poll().items():
        node = launcher.graph.node(name)
        if code is not None and node.required:
            raise ExperimentError(f"required node '{name}' exited with code {code}")


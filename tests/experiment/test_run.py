"""`run_experiment` without ROS: the graph carries its domain, this process's environment is left
alone, and every failure of the experiment, the conductor or the launcher is one the CLI reports."""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

import pytest

from tbm_rig_ros import cli
from tbm_rig_ros.experiment import paper, run
from tbm_rig_ros.experiment.errors import ConductorError, ExperimentError
from tbm_rig_ros.launch import GraphSpec, LaunchError, NodeSpec, NodeStartError, load_graph
from tbm_rig_ros.model import Profile, profile_parameters
from tbm_rig_ros.model.fingerprint import (MODEL_HASH_KEY, VERSION_KEY, model_hash, package_version,
                                           simulator_parameters)
from tbm_rig_ros.model.structure import default_structure, write_structure_file
from tbm_rig_ros.plc import load_program


class RefusingLauncher:
    """Stands in for the launcher: keeps the graph it was given, then cannot start it."""

    graphs: list[GraphSpec] = []

    def __init__(self, graph: GraphSpec, sink=None) -> None:
        self.graphs.append(graph)

    def __enter__(self) -> RefusingLauncher:
        return self

    def __exit__(self, *exc) -> None:
        pass

    def start(self) -> None:
        raise NodeStartError("cannot start node 'plc' (python): no such file")


@pytest.fixture
def launcher(monkeypatch) -> list[GraphSpec]:
    RefusingLauncher.graphs = []
    monkeypatch.setattr(run, "Launcher", RefusingLauncher)
    return RefusingLauncher.graphs


def test_the_graph_gets_the_domain_and_this_process_keeps_its_environment(tmp_path: Path, monkeypatch,
                                                                          launcher) -> None:
    monkeypatch.setenv("ROS_DOMAIN_ID", "17")
    monkeypatch.delenv("ROS_AUTOMATIC_DISCOVERY_RANGE", raising=False)
    before = dict(os.environ)

    with pytest.raises(NodeStartError):
        run.run_experiment(tmp_path / "out")

    assert dict(os.environ) == before
    [graph] = launcher
    assert graph.domain_id == 17 and graph.env["ROS_AUTOMATIC_DISCOVERY_RANGE"] == "LOCALHOST"


def test_isolated_keeps_what_the_graph_says(monkeypatch) -> None:
    monkeypatch.delenv("ROS_DOMAIN_ID", raising=False)
    plain = GraphSpec("g", (NodeSpec("a", module="m"),))
    own = GraphSpec("g", plain.nodes, env={"ROS_AUTOMATIC_DISCOVERY_RANGE": "SUBNET"}, domain_id=3)

    assert run.isolated(own) == own
    assert run.isolated(plain).domain_id == 100 + os.getpid() % 100


def test_the_packages_errors_have_one_base() -> None:
    assert issubclass(ConductorError, ExperimentError) and issubclass(ExperimentError, RuntimeError)


@pytest.mark.parametrize("error", [ConductorError("timed out after 60 s waiting for the recorder"),
                                   NodeStartError("cannot start node 'plc'")])
def test_the_cli_reports_a_failed_experiment_in_one_line(tmp_path: Path, monkeypatch, capsys,
                                                         error: Exception) -> None:
    def fail(*args, **kwargs):
        raise error
    monkeypatch.setattr(run, "run_experiment", fail)

    assert cli.main(["experiment", "--out", str(tmp_path)]) == 1
    assert capsys.readouterr().err == f"tbm-rig experiment: FAILED: {error}\n"


def test_the_cli_reports_an_invalid_graph(tmp_path: Path, capsys) -> None:
    graph = tmp_path / "graph.yaml"
    graph.write_text("name: rig\nnodes: [{name: plc}]\n")

    assert cli.main(["experiment", "--out", str(tmp_path / "out"), "--graph", str(graph)]) == 2
    assert "FAILED: " in capsys.readouterr().err


def test_a_paper_run_that_fails_names_the_run_and_its_log(tmp_path: Path, monkeypatch) -> None:
    def fail(*args, **kwargs):
        raise ConductorError("program 'temperature' abandoned at rig time 3.00 s")
    monkeypatch.setattr(paper, "run_experiment", fail)

    with pytest.raises(ExperimentError, match=r"^run 'temperature': program 'temperature' abandoned .* "
                                              r"\(node output: .*temperature/graph.log\)$"):
        paper.run_paper(tmp_path, ("temperature",), scale=0.1)


def test_a_launch_error_is_caught_by_the_paper_run_too(tmp_path: Path, monkeypatch) -> None:
    def fail(*args, **kwargs):
        raise NodeStartError("cannot start node 'plc'")
    monkeypatch.setattr(paper, "run_experiment", fail)

    with pytest.raises(ExperimentError, match="^run 'temperature': cannot start node 'plc'") as caught:
        paper.run_paper(tmp_path, ("temperature",), scale=0.1)
    assert not isinstance(caught.value, LaunchError)


@pytest.mark.parametrize("profile", ["physical", "paper"])
def test_the_bag_is_told_what_made_it(tmp_path: Path, profile: str) -> None:
    graph = run.prepare_graph(load_graph(run.DEFAULT_GRAPH), tmp_path / "bag", load_program(run.DEFAULT_PROGRAM),
                              Profile(profile))
    custom = graph.node("recorder").parameters["custom_data"]
    assert f"{MODEL_HASH_KEY}={model_hash(profile_parameters(profile), 'dynamics')}" in custom
    assert f"{VERSION_KEY}={package_version()}" in custom


def test_the_recorded_hash_is_of_the_simulators_structure_file(tmp_path: Path) -> None:
    structure = dataclasses.replace(default_structure(), bearing_path_factor=0.5)
    path = write_structure_file(structure, tmp_path / "structure.yaml")
    graph = load_graph(run.DEFAULT_GRAPH).with_parameters("bearing_sim", {"structure_file": str(path)})
    graph = run.prepare_graph(graph, tmp_path / "bag", load_program(run.DEFAULT_PROGRAM), Profile.PHYSICAL)
    [recorded] = [c for c in graph.node("recorder").parameters["custom_data"] if c.startswith(MODEL_HASH_KEY)]
    assert recorded.split("=", 1)[1] == model_hash(dataclasses.replace(simulator_parameters("physical"),
                                                                       structure=structure), "dynamics")


def _recorded(graph: GraphSpec) -> list[str]:
    return [c for c in graph.node("recorder").parameters.get("custom_data", []) if c.startswith(MODEL_HASH_KEY)]


def test_up_graphs_record_their_model_too_one_rig_or_many() -> None:
    from tbm_rig_ros.launch import many_rigs
    physical = model_hash(profile_parameters("physical"), "dynamics")   # the simulator's defaults
    assert _recorded(run.with_model_record(load_graph(run.DEFAULT_GRAPH))) == [f"{MODEL_HASH_KEY}={physical}"]
    assert _recorded(run.with_model_record(many_rigs(load_graph(run.DEFAULT_GRAPH), 3))) == \
        [f"{MODEL_HASH_KEY}={physical}"]
    paper = load_graph(run.DEFAULT_GRAPH).with_parameters("bearing_sim", {"profile": "paper",
                                                                          "vibration_model": "excitation"})
    assert _recorded(run.with_model_record(paper)) == \
        [f"{MODEL_HASH_KEY}={model_hash(profile_parameters('paper'), 'excitation')}"]


def test_rigs_of_different_models_record_no_single_hash_and_a_given_one_is_kept() -> None:
    from tbm_rig_ros.launch import many_rigs
    rigs = many_rigs(load_graph(run.DEFAULT_GRAPH), 2)
    mixed = rigs.with_parameters("cutter_02/bearing_sim", {"profile": "paper"})
    assert _recorded(run.with_model_record(mixed)) == []
    given = rigs.with_parameters("recorder", {"custom_data": [f"{MODEL_HASH_KEY}=abc"]})
    assert _recorded(run.with_model_record(given)) == [f"{MODEL_HASH_KEY}=abc"]


FAULT_PROGRAM = """
name: rehearsal
sensors: [dh5980_x, thermo_body]
steps:
  - {name: cut, thrust_n: 2000, speed_rpm: 20, duration_s: 10}
faults:
  - {kind: dropout, target: dh5980_x, at_s: 1, duration_s: 2}
  - {kind: spike, target: bearing_sim, at_s: 2, duration_s: 0.1, magnitude: 20}
  - {kind: silent, target: thermo_body, at_s: 4, duration_s: 5}
"""


def test_a_programmes_faults_reach_their_nodes_and_the_recorder_records_their_events(tmp_path):
    from tbm_rig_ros import contract
    from tbm_rig_ros.plc import parse_program
    from tbm_rig_ros.plc.faults import parse_faults
    program = parse_program(FAULT_PROGRAM)
    graph = run.prepare_graph(load_graph(run.DEFAULT_GRAPH), tmp_path / "bag", program, Profile.PHYSICAL, 32)
    for target in ("dh5980_x", "bearing_sim", "thermo_body"):
        given = parse_faults(graph.node(target).parameters["faults"], target)
        assert given == tuple(f for f in program.faults if f.target == target)
    assert "faults" not in graph.node("plc").parameters
    recorder = graph.node("recorder").parameters
    assert recorder["topics"][-1] == contract.FAULTS
    assert {"plc_lead_ticks=32", "sim_step_sec=0.05", "plc_probe_timeout_sec=3.0",
            "plc_probe_required=true"} <= set(recorder["custom_data"])


def test_a_programme_without_faults_leaves_the_graph_as_it_was(tmp_path):
    from tbm_rig_ros import contract
    graph = run.prepare_graph(load_graph(run.DEFAULT_GRAPH), tmp_path / "bag", load_program(run.DEFAULT_PROGRAM),
                              Profile.PHYSICAL)
    assert all("faults" not in node.parameters for node in graph.nodes)
    assert contract.FAULTS not in graph.node("recorder").parameters["topics"]
    assert not any(c.startswith("plc_lead_ticks=") for c in graph.node("recorder").parameters["custom_data"])

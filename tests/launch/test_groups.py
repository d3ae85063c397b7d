"""Process groups, without ROS: the graph's ``group`` field and its checks, the rig's grouping
(`launch.groups`), a group's argv, and the launcher supervising a group process (a plain-Python
stand-in for `nodes.group` that prints as the real one does: rcutils log lines per member, lines
marked as a member's, and the members' exit codes)."""
from __future__ import annotations

import sys
from pathlib import Path

import pytest

from tbm_rig_ros import contract
from tbm_rig_ros.experiment.run import DEFAULT_GRAPH
from tbm_rig_ros.launch import GraphError, GraphSpec, Launcher, NodeSpec, load_graph, many_rigs, parse_graph
from tbm_rig_ros.launch.command import group_command, node_command
from tbm_rig_ros.launch.groups import ROOT_GROUP, rig_groups, separate_processes
from tbm_rig_ros.launch.units import units

WAIT_S = 10.0


def rig() -> GraphSpec:
    return load_graph(DEFAULT_GRAPH)


# -- the graph's field --------------------------------------------------------------------------

def test_a_group_is_read_from_yaml_and_lists_its_nodes_in_order() -> None:
    graph = parse_graph({"name": "g", "nodes": [
        {"name": "a", "module": "m.a", "group": "pair"}, {"name": "b", "module": "m.b"},
        {"name": "c", "module": "m.c", "group": "pair"}]})
    assert {name: [n.label for n in nodes] for name, nodes in graph.groups.items()} == {"pair": ["a", "c"]}
    assert [(u.label, [m.label for m in u.members]) for u in units(graph)] == [("pair", ["a", "c"]), ("b", ["b"])]


@pytest.mark.parametrize(("node", "message"), [
    ({"name": "a", "executable": ["x"], "group": "g1"}, "field 'group': only a node given by 'module'"),
    ({"name": "a", "module": "m", "group": "g1", "respawn": True, "required": False},
     "field 'respawn': a node of group 'g1' shares the group's process"),
    ({"name": "a", "module": "m", "group": "1x"}, "field 'group': '1x' is not a valid group name"),
    ({"name": "a", "module": "m", "group": 3}, "field 'group': expected a string, got int"),
])
def test_a_group_member_that_cannot_share_a_process_is_refused_by_name(node, message) -> None:
    with pytest.raises(GraphError, match=message):
        parse_graph({"name": "g", "nodes": [node]})


def test_a_group_named_like_a_node_and_members_whose_env_differ_are_refused() -> None:
    with pytest.raises(GraphError, match="group 'a' has the label of a node"):
        parse_graph({"name": "g", "nodes": [{"name": "a", "module": "m", "group": "a"}]})
    with pytest.raises(GraphError, match=r"nodes of group 'p' \(a, b\) share one process .* 'env' differ"):
        parse_graph({"name": "g", "nodes": [{"name": "a", "module": "m", "group": "p", "env": {"X": "1"}},
                                            {"name": "b", "module": "m", "group": "p"}]})


# -- the rig's grouping -------------------------------------------------------------------------

def test_the_rig_groups_its_nodes_and_leaves_the_recorder_alone() -> None:
    graph = rig_groups(rig())
    grouped = {n.label: n.group for n in graph.nodes}
    assert grouped == {"bearing_sim": ROOT_GROUP, "plc": ROOT_GROUP, "dh5980_x": ROOT_GROUP,
                       "dh5980_y": ROOT_GROUP, "thermo_body": ROOT_GROUP, "recorder": None}
    assert rig_groups(rig(), recorder=True).node("recorder").group == ROOT_GROUP
    assert all(n.group is None for n in separate_processes(graph).nodes)


def test_many_rigs_get_one_group_per_namespace_and_a_node_keeps_a_group_it_names() -> None:
    graph = rig_groups(many_rigs(rig(), 3))
    assert sorted(graph.groups) == ["cutter_01", "cutter_02", "cutter_03"]
    assert [n.label for n in graph.groups["cutter_02"]] == [
        "cutter_02/bearing_sim", "cutter_02/plc", "cutter_02/dh5980_x", "cutter_02/dh5980_y",
        "cutter_02/thermo_body"]
    own = rig().with_parameters("plc", {})
    own = GraphSpec(own.name, tuple(n if n.name != "plc" else NodeSpec(**{**n.__dict__, "group": "mine"})
                                    for n in own.nodes))
    assert rig_groups(own).node("plc").group == "mine"


def test_without_and_only_take_a_grouped_node_out_of_its_group() -> None:
    graph = rig_groups(rig())
    assert [n.label for n in graph.without("dh5980_x").groups[ROOT_GROUP]] == [
        "bearing_sim", "plc", "dh5980_y", "thermo_body"]
    assert [n.label for n in graph.only(["plc", "recorder"]).groups[ROOT_GROUP]] == ["plc"]


def test_a_groups_argv_gives_each_member_the_ros_args_it_would_have_alone() -> None:
    graph = rig_groups(many_rigs(rig(), 2))
    members = graph.groups["cutter_01"]
    argv = group_command("cutter_01", members, graph.parameters, python="py")
    assert argv[:4] == ["py", "-m", contract.GROUP, "cutter_01"]
    chunks = " ".join(argv[4:]).split(contract.GROUP_MEMBER_FLAG + " ")[1:]
    for chunk, spec in zip(chunks, members, strict=True):
        alone = node_command(spec, graph.parameters, python="py")
        assert chunk.split() == [spec.label, str(spec.module), *alone[3:]]


# -- the launcher and a group's process ----------------------------------------------------------

STAND_IN = '''
import json, signal, sys
name, argv = sys.argv[1], sys.argv[2:]
labels = [argv[i + 1] for i, a in enumerate(argv) if a == "--node"]
def log(label, text):
    print(f"[INFO] [1798150026.658241326] [{label.replace('/', '.')}]: {text}", flush=True)
for label in labels:
    log(label, "ready")
if any("die" in label for label in labels):
    print("''' + contract.GROUP_EXIT_MARKER + ''' " + json.dumps({l: int("die" in l) for l in labels}), flush=True)
    sys.exit(1)
def stop(*_):
    print("[node " + labels[-1] + "] closed by hand", flush=True)
    codes = {label: (3 if "fail" in label else 0) for label in labels}
    print("''' + contract.GROUP_EXIT_MARKER + ''' " + json.dumps(codes), flush=True)
    sys.exit(max(codes.values()))
signal.signal(signal.SIGINT, stop)
print("a line of the group itself", flush=True)
signal.pause()
'''


@pytest.fixture
def stand_in_group(tmp_path: Path, monkeypatch) -> str:
    (tmp_path / "stand_in_group.py").write_text(STAND_IN, encoding="utf-8")
    monkeypatch.setattr(contract, "GROUP", "stand_in_group")
    return str(tmp_path)


def grouped_graph(path: str, *names: str) -> GraphSpec:
    nodes = tuple(NodeSpec(name, module=f"m.{name}", namespace="/cutter_01", group="cutter_01",
                           env={"PYTHONPATH": path}) for name in names)
    return GraphSpec("g", nodes)


def test_a_groups_lines_go_to_the_node_that_printed_them(stand_in_group, sink) -> None:
    graph = grouped_graph(stand_in_group, "plc", "thermo_body")
    with Launcher(graph, sink=sink, sigint_grace_s=WAIT_S) as launcher:
        launcher.start()
        sink.wait_for(r"^\[cutter_01/thermo_body\] .*: ready$")
        sink.wait_for(r"^\[cutter_01\] a line of the group itself$")
        assert launcher.pid("cutter_01/plc") == launcher.pid("cutter_01/thermo_body")
        assert launcher.poll() == {"cutter_01/plc": None, "cutter_01/thermo_body": None}
    assert "[cutter_01/thermo_body] closed by hand" in sink.getvalue()
    assert launcher.output("cutter_01/plc")[0].endswith("[cutter_01.plc]: ready")
    assert launcher.output("cutter_01") == ["a line of the group itself"]
    assert launcher.returncodes == {"cutter_01/plc": 0, "cutter_01/thermo_body": 0}
    assert contract.GROUP_EXIT_MARKER not in sink.getvalue()
    assert sys.executable in launcher.command("cutter_01/plc")


def test_each_node_of_a_group_keeps_its_own_exit_code_and_a_failure_names_it(stand_in_group, sink) -> None:
    graph = grouped_graph(stand_in_group, "plc", "fail_probe")
    with Launcher(graph, sink=sink, sigint_grace_s=WAIT_S) as launcher:
        launcher.start()
        sink.wait_for(r"^\[cutter_01\] a line of the group itself$")   # its SIGINT handler is set
        assert launcher.stop("cutter_01/plc") == 3     # stopping one node stops its group
    assert launcher.returncodes == {"cutter_01/plc": 0, "cutter_01/fail_probe": 3}
    assert "[launcher] group 'cutter_01' exited (exit code 3)" in sink.getvalue()


def test_a_group_that_dies_fails_the_graph_naming_the_node_that_failed(stand_in_group, sink) -> None:
    graph = grouped_graph(stand_in_group, "plc", "die_probe")
    with Launcher(graph, sink=sink) as launcher:
        launcher.start()
        assert launcher.wait(timeout_s=WAIT_S) == 1
    assert launcher.failure == ("required group 'cutter_01' died (exit code 1; failed: "
                                "'cutter_01/die_probe' 1)")
    assert launcher.returncodes == {"cutter_01/plc": 0, "cutter_01/die_probe": 1}

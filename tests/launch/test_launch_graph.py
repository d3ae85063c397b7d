"""Graph YAML/dict → GraphSpec, validation messages, without() and with_parameters()."""
from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import pytest

from tbm_rig_ros.launch import GraphError, GraphSpec, NodeSpec, load_graph, parse_graph

GRAPH_YAML = """
name: rig
parameters: {use_sim_time: true}
env: {ROS_DOMAIN_ID: "7"}
nodes:
  - name: plc
    module: tbm_rig_ros.nodes.plc
    parameters: {thrust_setpoint_n: 5000.0}
    params_file: params/plc.yaml
    remappings: {/rig/plc/state: /rig/plc/state}
    required: true
  - name: thermo
    executable: [tbm-rig-thermo]
    namespace: sensors
    required: false
    respawn: true
    respawn_delay_s: 0.5
    env: {THERMO_PORT: /dev/ttyUSB0}
"""

VALID: dict[str, Any] = {
    "name": "rig",
    "nodes": [
        {"name": "plc", "module": "tbm_rig_ros.nodes.plc"},
        {"name": "thermo", "module": "tbm_rig_ros.nodes.thermo", "required": False},
    ],
}


def graph_with(**node_fields: Any) -> dict[str, Any]:
    """VALID with the first node's fields changed (a value of ... removes the field)."""
    data = copy.deepcopy(VALID)
    node = data["nodes"][0]
    for key, value in node_fields.items():
        if value is ...:
            node.pop(key, None)
        else:
            node[key] = value
    return data


def test_load_graph_reads_every_field(tmp_path: Path) -> None:
    path = tmp_path / "rig.yaml"
    path.write_text(GRAPH_YAML)

    graph = load_graph(path)

    assert graph.name == "rig"
    assert graph.parameters == {"use_sim_time": True}
    assert graph.env == {"ROS_DOMAIN_ID": "7"}
    assert graph.nodes == (
        NodeSpec(
            name="plc",
            module="tbm_rig_ros.nodes.plc",
            parameters={"thrust_setpoint_n": 5000.0},
            params_file=str(tmp_path / "params/plc.yaml"),
            remappings={"/rig/plc/state": "/rig/plc/state"},
        ),
        NodeSpec(
            name="thermo",
            executable=("tbm-rig-thermo",),
            namespace="/sensors",
            required=False,
            respawn=True,
            respawn_delay_s=0.5,
            env={"THERMO_PORT": "/dev/ttyUSB0"},
        ),
    )


def test_empty_yaml_sections_mean_empty() -> None:
    graph = parse_graph({"name": "rig", "parameters": None, "env": None, "nodes": [
        {"name": "plc", "module": "m", "parameters": None, "remappings": None, "env": None}]})

    assert graph.parameters == {} and graph.nodes[0].parameters == {}


@pytest.mark.parametrize(
    ("data", "message"),
    [
        pytest.param([], r"graph: expected a mapping", id="top-level-list"),
        pytest.param({"nodes": []}, r"graph: missing field 'name'", id="no-name"),
        pytest.param({"name": "rig"}, r"graph: missing field 'nodes'", id="no-nodes"),
        pytest.param({"name": "rig", "nodes": {}}, r"field 'nodes': expected a list", id="nodes-map"),
        pytest.param({**VALID, "nodez": []}, r"graph: unknown field 'nodez'; did you mean 'nodes'",
                     id="unknown-graph-key"),
        pytest.param({"name": "rig", "nodes": ["plc"]}, r"node #0: expected a mapping",
                     id="node-not-mapping"),
        pytest.param(graph_with(name=...), r"node #0: missing field 'name'", id="node-no-name"),
        pytest.param(graph_with(name="plc-1"), r"node 'plc-1': field 'name'", id="bad-node-name"),
        pytest.param(graph_with(paramters={}), r"node 'plc': unknown field 'paramters'; "
                     r"did you mean 'parameters'", id="unknown-node-key"),
        pytest.param(graph_with(module=...), r"node 'plc': field 'module': give exactly one of",
                     id="no-program"),
        pytest.param(graph_with(executable=["x"]), r"node 'plc': field 'module': give exactly one",
                     id="two-programs"),
        pytest.param(graph_with(module="tbm-rig.plc"), r"node 'plc': field 'module'",
                     id="bad-module"),
        pytest.param(graph_with(module=..., executable="tbm-rig-plc"),
                     r"node 'plc': field 'executable': expected a non-empty list", id="exe-str"),
        pytest.param(graph_with(module=..., executable=[]), r"node 'plc': field 'executable'",
                     id="exe-empty"),
        pytest.param({"name": "rig", "nodes": [VALID["nodes"][0]] * 2},
                     r"graph 'rig': duplicate node 'plc'", id="duplicate"),
        pytest.param(graph_with(parameters=[1]), r"node 'plc': field 'parameters': expected a mapping",
                     id="params-list"),
        pytest.param(graph_with(parameters={"gains": {"p": 1}}),
                     r"node 'plc': field 'parameters.gains'", id="param-dict"),
        pytest.param(graph_with(parameters={"gains": []}),
                     r"node 'plc': field 'parameters.gains': an empty list", id="param-empty-list"),
        pytest.param(graph_with(parameters={"gains": [1, "a"]}),
                     r"node 'plc': field 'parameters.gains': a ROS array holds one type",
                     id="param-mixed-list"),
        pytest.param(graph_with(parameters={"gain": None}), r"node 'plc': field 'parameters.gain'",
                     id="param-null"),
        pytest.param(graph_with(parameters={"bad name": 1}), r"node 'plc': field 'parameters'",
                     id="param-name"),
        pytest.param(graph_with(required="maybe"), r"node 'plc': field 'required'", id="required"),
        pytest.param(graph_with(respawn=True), r"node 'plc': field 'respawn': .*required: false",
                     id="respawn-required"),
        pytest.param(graph_with(respawn_delay_s=-1.0), r"node 'plc': field 'respawn_delay_s'",
                     id="delay-negative"),
        pytest.param(graph_with(respawn_delay_s="1s"), r"node 'plc': field 'respawn_delay_s'",
                     id="delay-str"),
        pytest.param(graph_with(remappings={"/a": 3}), r"node 'plc': field 'remappings'",
                     id="remap-value"),
        pytest.param(graph_with(namespace="1rig"), r"node 'plc': field 'namespace'", id="namespace"),
        pytest.param(graph_with(params_file=7), r"node 'plc': field 'params_file'", id="params-file"),
        pytest.param(graph_with(env={"PORT": 7}), r"node 'plc': field 'env.PORT': .*quote it",
                     id="env-int"),
        pytest.param({**VALID, "parameters": {"use_sim_time": None}},
                     r"graph 'rig': field 'parameters.use_sim_time'", id="graph-param"),
        pytest.param({**VALID, "env": {"A B": "x"}}, r"graph 'rig': field 'env'", id="graph-env"),
    ],
)
def test_invalid_graph_names_node_and_field(data: Any, message: str) -> None:
    with pytest.raises(GraphError, match=message):
        parse_graph(data)


def test_graph_error_is_a_value_error() -> None:
    assert issubclass(GraphError, ValueError)


def test_domain_id_is_read_from_yaml_and_defaults_to_none(tmp_path: Path) -> None:
    path = tmp_path / "rig.yaml"
    path.write_text("name: rig\ndomain_id: 42\nnodes: [{name: plc, module: m}]\n")

    assert load_graph(path).domain_id == 42
    assert parse_graph(VALID).domain_id is None


@pytest.mark.parametrize("domain", [-1, 233, "7", True, 4.0])
def test_a_domain_id_outside_dds_range_is_refused_naming_range_and_value(domain: Any) -> None:
    with pytest.raises(GraphError, match=rf"graph 'rig': field 'domain_id': expected an int in 0–232, "
                                         rf"got {domain!r}"):
        parse_graph({**VALID, "domain_id": domain})


@pytest.mark.parametrize("data", [
    {**VALID, "domain_id": 12, "env": {"ROS_DOMAIN_ID": "12"}},
    {**graph_with(env={"ROS_DOMAIN_ID": "3"}), "domain_id": 12},
])
def test_the_domain_is_given_in_one_place(data: dict) -> None:
    with pytest.raises(GraphError, match=r"field 'env.ROS_DOMAIN_ID': the graph's domain_id \(12\) sets it"):
        parse_graph(data)


def test_load_graph_reports_path_of_bad_yaml(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text("name: rig\nnodes: [\n")

    with pytest.raises(GraphError, match=r"bad\.yaml: invalid YAML"):
        load_graph(path)


def test_load_graph_reports_path_of_invalid_graph(tmp_path: Path) -> None:
    path = tmp_path / "rig.yaml"
    path.write_text("name: rig\nnodes: [{name: plc}]\n")

    with pytest.raises(GraphError, match=r"rig\.yaml: node 'plc': field 'module'"):
        load_graph(path)


def test_without_removes_nodes_and_keeps_the_rest() -> None:
    graph = parse_graph(VALID)

    assert graph.without(["plc"]).node_names == ("thermo",)
    assert graph.without("thermo").node_names == ("plc",)
    assert graph.node_names == ("plc", "thermo")


def test_without_unknown_node_lists_valid_names() -> None:
    with pytest.raises(GraphError, match=r"no node 'plcc'; nodes: 'plc', 'thermo'"):
        parse_graph(VALID).without(["plcc"])


def test_with_parameters_overrides_one_node_in_a_copy() -> None:
    graph = parse_graph(graph_with(parameters={"a": 1, "b": 2}))

    tweaked = graph.with_parameters("plc", {"b": 3.0, "c": True})

    assert tweaked.node("plc").parameters == {"a": 1, "b": 3.0, "c": True}
    assert graph.node("plc").parameters == {"a": 1, "b": 2}
    assert tweaked.node("thermo") is graph.node("thermo")


@pytest.mark.parametrize(
    ("node", "parameters", "message"),
    [
        ("plcc", {"a": 1}, r"no node 'plcc'; nodes: 'plc', 'thermo'"),
        ("plc", {"a": None}, r"node 'plc': field 'parameters.a'"),
    ],
)
def test_with_parameters_validates(node: str, parameters: dict, message: str) -> None:
    with pytest.raises(GraphError, match=message):
        parse_graph(VALID).with_parameters(node, parameters)


def test_specs_are_frozen() -> None:
    graph = parse_graph(VALID)

    with pytest.raises(AttributeError):
        graph.name = "other"  # type: ignore[misc]
    with pytest.raises(AttributeError):
        graph.nodes[0].required = False  # type: ignore[misc]


def test_graph_spec_can_be_built_in_code() -> None:
    graph = GraphSpec(name="g", nodes=[NodeSpec(name="a", executable=["true"])])  # type: ignore[arg-type]

    assert graph.nodes == (NodeSpec(name="a", executable=("true",)),)

"""Turn one node description into the argv that ``ros2 run`` users would type.

The ``-r``/``-p`` grammar and the typing of parameter values are `rcl_syntax`'s.
"""
from __future__ import annotations

import sys
from collections.abc import Mapping, Sequence
from typing import Any

from tbm_rig_ros import contract

from .graph import NodeSpec
from .rcl_syntax import param_args, remap_arg

__all__ = ["group_command", "node_command", "ros_args"]


def node_command(
    spec: NodeSpec, graph_params: Mapping[str, Any] | None = None, python: str = sys.executable
) -> list[str]:
    """The argv that starts ``spec``: ``python -m module`` (or ``executable``) plus ``--ros-args``.

    Graph-wide parameters come first, then ``--params-file``, then the node's own parameters:
    rcl lets a later source override an earlier one, so the most specific setting wins.
    """
    head = [python, "-m", spec.module] if spec.module else list(spec.executable or ())
    return head + ros_args(spec, graph_params)


def group_command(
    name: str, specs: Sequence[NodeSpec], graph_params: Mapping[str, Any] | None = None,
    python: str = sys.executable,
) -> list[str]:
    """The argv of group ``name``'s process: ``python -m GROUP_MODULE NAME`` and, per member,
    ``--node LABEL MODULE`` (`contract.GROUP`) with the ``--ros-args`` it would be started with alone."""
    argv = [python, "-m", contract.GROUP, name]
    for spec in specs:
        argv += [contract.GROUP_MEMBER_FLAG, spec.label, str(spec.module), *ros_args(spec, graph_params)]
    return argv


def ros_args(spec: NodeSpec, graph_params: Mapping[str, Any] | None = None) -> list[str]:
    """``--ros-args`` with the node's name, namespace, remappings and parameters."""
    args = ["--ros-args", *remap_arg("__node", spec.name)]
    if spec.namespace:
        args += remap_arg("__ns", spec.namespace)
    for source, target in spec.remappings.items():
        args += remap_arg(source, target)
    inherited = {k: v for k, v in (graph_params or {}).items() if k not in spec.parameters}
    args += param_args(inherited)
    if spec.params_file:
        args += ["--params-file", spec.params_file]
    args += param_args(spec.parameters)
    return args

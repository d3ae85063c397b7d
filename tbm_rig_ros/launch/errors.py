"""The errors of :mod:`tbm_rig_ros.launch`: one base, a subclass per kind of failure."""

from tbm_rig_ros.errors import EXIT_FAILURE, EXIT_USAGE, RigError


class LaunchError(RigError, RuntimeError):
    """Anything the launcher refuses or cannot do: a bad graph, a node that cannot start, the
    launcher used out of order. (A RuntimeError for callers that caught one before.) A failure:
    exit code 1."""

    exit_code = EXIT_FAILURE


class GraphError(LaunchError, ValueError):
    """A graph description is invalid; the message names the node and the field. Bad input:
    exit code 2."""

    exit_code = EXIT_USAGE


class NodeStartError(LaunchError):
    """A node's process could not be started (e.g. its executable does not exist)."""

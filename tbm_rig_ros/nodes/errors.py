"""The one base error of :mod:`tbm_rig_ros.nodes` (the rclpy adapters)."""

from tbm_rig_ros.errors import EXIT_FAILURE, RigError


class NodeError(RigError, RuntimeError):
    """A node cannot go on: the middleware failed under it (the message names the call and the
    topic). Bad parameters are not errors: they are refused and the node keeps running. A failure:
    exit code 1."""

    exit_code = EXIT_FAILURE

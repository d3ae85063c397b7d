"""The errors of :mod:`tbm_rig_ros.transport`: one base, one subclass per module."""

from tbm_rig_ros.errors import EXIT_USAGE, RigError


class TransportError(RigError, ValueError):
    """A recording or playback request that cannot be honoured; the message names the option
    (or file, or entry) and the value. Bad input: exit code 2."""

    exit_code = EXIT_USAGE


class SelectionError(TransportError):
    """A bad regular expression, QoS override file or custom-data entry of a recording."""


class PlayError(TransportError):
    """A playback option that cannot be honoured."""

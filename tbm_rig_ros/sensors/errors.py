"""The sensors package's one error type."""

from tbm_rig_ros.errors import EXIT_USAGE, RigError


class SensorConfigError(RigError, ValueError):
    """A sensor setting outside its allowed values; the message names field, range and value.
    Bad input: exit code 2."""

    exit_code = EXIT_USAGE

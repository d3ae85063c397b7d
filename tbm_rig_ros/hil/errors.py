"""The hil package's one error type."""

from tbm_rig_ros.errors import EXIT_USAGE, RigError


class HilInputError(RigError, ValueError):
    """A role, module or setting the HIL check or a fault cannot use; the message names the field,
    the allowed values and the bad value. Bad input: exit code 2."""

    exit_code = EXIT_USAGE

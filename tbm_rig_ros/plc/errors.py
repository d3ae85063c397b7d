"""The PLC core's one error type."""

from tbm_rig_ros.errors import EXIT_USAGE, RigError


class PlcInputError(RigError, ValueError):
    """A set-point, program or limit outside what the rig allows; the message names the field,
    the allowed values and the bad value. Bad input: exit code 2."""

    exit_code = EXIT_USAGE

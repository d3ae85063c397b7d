"""The one exception type of :mod:`tbm_rig_ros.bag`."""

from tbm_rig_ros.errors import EXIT_USAGE, RigError


class BagError(RigError):
    """Anything that goes wrong reading or writing a bag, its metadata or its schemas.

    The message names the file or type concerned; the original exception (from the
    mcap library, YAML, the OS, ...) is kept as ``__cause__``. A bag that is missing, malformed or
    does not match its schemas is bad input: exit code 2.
    """

    exit_code = EXIT_USAGE

"""The analysis package's one error type."""

from tbm_rig_ros.errors import EXIT_USAGE, RigError


class AnalysisError(RigError, ValueError):
    """A bag the analyser cannot use: unreadable, or a topic it needs is missing or empty; or an
    option out of range. Bad input: exit code 2."""

    exit_code = EXIT_USAGE

"""The errors of :mod:`tbm_rig_ros.experiment`: one base, the conductor's a subclass."""

from tbm_rig_ros.errors import EXIT_FAILURE, RigError


class ExperimentError(RigError, RuntimeError):
    """The graph did not do what the experiment needs (timeout, refused program, dead node), or
    the experiment cannot start (output exists, unknown run). (A RuntimeError for callers that
    caught one before.) A failure of the run: exit code 1."""

    exit_code = EXIT_FAILURE


class ConductorError(ExperimentError):
    """The conductor's wait ran out, or a node refused or abandoned what it was asked to do."""

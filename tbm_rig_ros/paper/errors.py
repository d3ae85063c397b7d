"""The paper package's one error type."""

from tbm_rig_ros.analysis.errors import AnalysisError
from tbm_rig_ros.errors import EXIT_FAILURE


class PaperError(AnalysisError):
    """A reproduction of the paper that cannot be completed (e.g. the model's solver failed on one
    of the paper's cases). An `AnalysisError` (so a `RigError`, reported in one line), but a failure,
    not bad input: exit code 1."""

    exit_code = EXIT_FAILURE

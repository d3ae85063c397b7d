"""The paper's Fig. 7 as an EMPIRICAL curve, k = C I_um^(10/9): for comparison tables only.

Fig. 7 is not reproduced by physics (a clearance / load-zone model gives far less than the paper's
x4.7, see ``model.stiffness.stiffness_vs_interference``): ``paper_fig7_empirical_fit`` is a labelled
curve fit of the paper's two end values, and the model never uses it. ``scripts/fit_paper_profile.py``
refits its coefficient beside the paper profile's constants.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from tbm_rig_ros.model.contact import LOAD_EXPONENT
from tbm_rig_ros.model.errors import require_in_range
from tbm_rig_ros.paper.published import PAPER_FIG7_N_PER_M

PAPER_FIG7_EXPONENT = LOAD_EXPONENT
"""10/9: the exponent of Palmgren's FORCE law, which the paper's Fig. 7 follows in interference."""

PAPER_FIG7_COEFFICIENT_N_PER_M = 72327998.4652084
"""C in k = C I_um^(10/9); equals ``fit_paper_fig7_coefficient()`` (tested)."""


def fit_paper_fig7_coefficient(paper: Mapping[float, float] = PAPER_FIG7_N_PER_M) -> float:
    """Least squares in log space of k = C I^(10/9) on the paper's end values: C = geometric mean of k / I^(10/9)."""
    logs = [math.log(k) - PAPER_FIG7_EXPONENT * math.log(i) for i, k in paper.items()]
    return math.exp(sum(logs) / len(logs))


def paper_fig7_empirical_fit(interference_um: float | np.ndarray) -> float | np.ndarray:
    """EMPIRICAL fit of the paper's Fig. 7, k = C I_um^(10/9) (N/m). NOT PHYSICS.

    It reproduces the paper's 4.32e8 -> 2.02e9 N/m over 5 -> 20 um; no clearance or contact model
    gives this x4.7 (see ``model.stiffness.stiffness_vs_interference`` for the physical curve). For
    comparison tables only.
    """
    values = np.asarray(interference_um, dtype=float)
    for value in np.atleast_1d(values):
        require_in_range("interference_um", value, 0.0, 60.0)
    result = PAPER_FIG7_COEFFICIENT_N_PER_M * values ** PAPER_FIG7_EXPONENT
    return float(result) if result.ndim == 0 else result

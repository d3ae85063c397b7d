"""The paper profile of the contact stiffness: one factor fitted on one published value.

The paper's Figs 5/6 values are about 3.8x textbook Palmgren under this model's definition (the most
loaded roller of one bearing carrying F / 2 at zero clearance, see ``stiffness``). docs/physics.md §3's
"about 3" compares with k = (10/9) K^0.9 F^0.1, i.e. the whole cutter load on one contact.

``STIFFNESS_FACTOR_PAPER`` multiplies the reported per-contact stiffness k = dQ/d delta (the
Figs 5/6 quantities) and nothing else: the force law, the pair's preload, the load distribution and
the bearing's radial stiffness (Fig. 7, the dynamics) stay textbook Palmgren (issue 12; before, it
scaled K -> f^(10/9) K and inflated the preload about x4). It is fitted on ONE paper value, the inner contact at 2000 N
(Fig. 5), by ``tbm_rig_ros.paper.calibration.fit_stiffness_factor`` with the model itself (the
model never reads the paper's numbers; a test checks the stored factor equals its refit); the
profile then predicts the other seven values of Figs 5/6.
"""

from __future__ import annotations

import dataclasses

from .contact import ContactParameters
from .parameters import RigParameters

__all__ = ["STIFFNESS_FACTOR_PAPER", "paper_parameters_stiffness"]

STIFFNESS_FACTOR_PAPER = 3.7856219669095013
"""Paper profile contact-stiffness factor (chosen-to-match: fitted on Fig. 5, inner contact at 2000 N,
by paper/calibration.py); equals ``paper.calibration.fit_stiffness_factor()`` (tested)."""


def paper_parameters_stiffness(base: RigParameters) -> RigParameters:
    """``base`` with the paper profile's contact stiffness factor."""
    return dataclasses.replace(base, contact=ContactParameters(stiffness_factor=STIFFNESS_FACTOR_PAPER))

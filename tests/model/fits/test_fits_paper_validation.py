"""Validation against the paper's numbers (kept apart from the regression tests).

The paper (seeds/000) states an H7/p6 fit of 0.001–0.035 mm on the 30 mm cone and a required
interference of 0.025 mm; docs/physics.md §1 explains the latter as the kgf coefficient applied to N.
"""

from __future__ import annotations

import pytest

from tbm_rig_ros.model.fits import bearing_fit, fit, paper_route_required_interference_um

PAPER_H7_P6_MM = (0.001, 0.035)
PAPER_REQUIRED_INTERFERENCE_MM = 0.025
PAPER_ROUNDING_MM = 0.0005
"""The paper gives millimetres to three decimals: agreement within half a unit of the last digit."""


def test_paper_h7_p6_fit_is_reproduced_exactly():
    result = fit(30, "H7", "p6")
    assert (result.min_interference_um * 1e-3, result.max_interference_um * 1e-3) == pytest.approx(
        PAPER_H7_P6_MM, abs=1e-12)


def test_real_bore_gives_a_tighter_fit_than_the_paper_assumes():
    # The paper treats the bore as H7; an ISO 492 Normal bore on p6 gives 22 … 47 µm.
    real = bearing_fit(30, "p6")
    assert real.min_interference_um > PAPER_H7_P6_MM[0] * 1e3
    assert real.max_interference_um > PAPER_H7_P6_MM[1] * 1e3


def test_paper_required_interference_comes_from_its_unit_slip():
    result = paper_route_required_interference_um()
    assert result.total_um * 1e-3 == pytest.approx(PAPER_REQUIRED_INTERFERENCE_MM,
                                                   abs=PAPER_ROUNDING_MM)

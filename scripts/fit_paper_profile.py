#!/usr/bin/env python3
"""Refit every constant of the model's `paper` profile and compare with the stored one.

Run: .venv/bin/python scripts/fit_paper_profile.py
The constants are stored in tbm_rig_ros/model/paper_profile.py (with what each is fitted on) and
fitted by tbm_rig_ros/paper/profile_fit.py; the profile then predicts every other number (see
`tbm-rig model`). The Fig. 7 curve's coefficient (tbm_rig_ros/paper/fig7_curve.py, not physics) is
refitted too. Exit code 1 if a stored constant no longer matches its fit.
"""

from __future__ import annotations

import sys

from tbm_rig_ros.model.paper_profile import PAPER_PROFILE_SOURCES
from tbm_rig_ros.model.profile_file import leaf_value
from tbm_rig_ros.model.profiles import Profile, profile_parameters
from tbm_rig_ros.paper import fig7_curve
from tbm_rig_ros.paper.profile_fit import refit_paper_profile
from tbm_rig_ros.paper.published import PAPER_FIG7_N_PER_M

REL_TOL = 1e-9


def _rows() -> list[tuple[str, float, float, str]]:
    """(name, stored, fitted, what it is fitted on) of every refitted constant."""
    paper = profile_parameters(Profile.PAPER)
    rows = []
    for path, fitted in refit_paper_profile(workers=2).items():
        name, _, fitted_on = PAPER_PROFILE_SOURCES[path].source.partition(", ")
        rows.append((name, leaf_value(paper, path), fitted, fitted_on))
    fig7 = ", ".join(f"{k:.3g} N/m at {i:g} µm" for i, k in PAPER_FIG7_N_PER_M.items())
    rows.append(("PAPER_FIG7_COEFFICIENT_N_PER_M (empirical curve, not physics)",
                 fig7_curve.PAPER_FIG7_COEFFICIENT_N_PER_M, fig7_curve.fit_paper_fig7_coefficient(),
                 f"Fig. 7 end values {fig7}"))
    return rows


def main() -> int:
    name, _, why = PAPER_PROFILE_SOURCES["fit.reference_temperature_c"].source.partition(", ")
    print(f"{name} = {profile_parameters(Profile.PAPER).fit.reference_temperature_c} °C ({why})")
    stale = 0
    for name, stored, fitted, source in _rows():
        ok = abs(stored - fitted) <= REL_TOL * abs(fitted)
        stale += not ok
        print(f"{name:62s} stored {stored:.10g}  fitted {fitted:.10g}  {'ok' if ok else 'STALE'}  <- {source}")
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())

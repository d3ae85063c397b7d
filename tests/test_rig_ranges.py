"""The rig's ranges live in one leaf (`tbm_rig_ros/rig_ranges.py`): the PLC's limits and the
model's operating point refuse the same values, and the paper's test loads lie on its bounds."""

import pytest

from tbm_rig_ros import rig_ranges as R
from tbm_rig_ros.model import ModelInputError, OperatingPoint
from tbm_rig_ros.paper.published import PAPER_THERMAL
from tbm_rig_ros.plc import PlcInputError, PlcLogic, RigLimits


def _point(**kw) -> OperatingPoint:
    return OperatingPoint(**{"radial_load_n": 5000.0, "speed_rpm": 20.0, "interference_um": 30.0, **kw})


@pytest.mark.parametrize(("field", "top", "plc_check"), [
    ("radial_load_n", R.LOAD_MAX_N, RigLimits().check_load),
    ("speed_rpm", R.SPEED_MAX_RPM, RigLimits().check_speed),
    ("interference_um", R.INTERFERENCE_MAX_UM, RigLimits().check_interference)])
def test_the_plc_and_the_model_refuse_the_same_top_of_a_range(field, top, plc_check):
    _point(**{field: top})
    plc_check(field, top)
    with pytest.raises(ModelInputError, match=field):
        _point(**{field: top + 0.5})
    with pytest.raises(PlcInputError, match=field):
        plc_check(field, top + 0.5)


def test_both_refuse_the_same_bottom_of_the_fit_range():
    _point(interference_um=R.INTERFERENCE_MIN_UM)
    with pytest.raises(ModelInputError, match="interference_um"):
        _point(interference_um=R.INTERFERENCE_MIN_UM - 0.5)
    with pytest.raises(PlcInputError, match="interference_um"):
        RigLimits().check_interference("interference_um", R.INTERFERENCE_MIN_UM - 0.5)


def test_the_papers_test_loads_are_the_rigs_bounds_and_the_installed_fit_is_in_range():
    assert (PAPER_THERMAL.low_load_n, PAPER_THERMAL.high_load_n) == (R.LOAD_MIN_N, R.LOAD_MAX_N)
    assert R.INTERFERENCE_MIN_UM < R.INTERFERENCE_INSTALLED_UM < R.INTERFERENCE_MAX_UM
    assert PlcLogic().interference_um == R.INTERFERENCE_INSTALLED_UM

"""`tbm-rig hil check`: its arguments and its refusals, before any ROS starts."""

from __future__ import annotations

import pytest

from tbm_rig_ros import cli
from tbm_rig_ros.errors import EXIT_USAGE


def test_a_node_that_is_no_sensor_exits_2_naming_the_roles(capsys):
    assert cli.main(["hil", "check", "plc"]) == EXIT_USAGE
    assert capsys.readouterr().err == ("tbm-rig hil: check NODE='plc' refused: allowed a sensor node of graph "
                                       "'rig', dh5980_x, dh5980_y, thermo_body\n")


@pytest.mark.parametrize("option", ["--duration", "--wait"])
@pytest.mark.parametrize("seconds", ["0", "-1", "nan", "7200"])
def test_a_time_out_of_range_is_refused(option, seconds, capsys):
    with pytest.raises(SystemExit) as exited:
        cli.main(["hil", "check", "dh5980_x", option, seconds])
    assert exited.value.code == EXIT_USAGE
    assert f"{option} {seconds} refused: allowed > 0 and ≤ 3600 s" in capsys.readouterr().err

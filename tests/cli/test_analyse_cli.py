"""`tbm-rig analyse --memory-mb` (issue 17) through the command line's main()."""

from __future__ import annotations

from pathlib import Path

import pytest

from tbm_rig_ros.cli import main

SAMPLE_BAG = Path(__file__).parents[2] / "bags" / "sample" / "bag"


@pytest.mark.parametrize("bad", ["100", "0", "2000000"])
def test_a_memory_budget_out_of_range_is_refused_naming_value_and_range(bad, capsys):
    assert main(["analyse", str(SAMPLE_BAG), "--memory-mb", bad]) == 2
    err = capsys.readouterr().err
    assert f"--memory-mb {bad} refused" in err and "[256, 1048576] MiB" in err


def test_a_small_budget_gives_the_same_table(capsys):
    assert main(["analyse", str(SAMPLE_BAG), "--memory-mb", "256"]) == 0
    small = capsys.readouterr().out
    assert main(["analyse", str(SAMPLE_BAG)]) == 0
    assert capsys.readouterr().out == small
    assert "dh5980_x/accel RMS" in small

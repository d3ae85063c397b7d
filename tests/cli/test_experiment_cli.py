"""`tbm-rig experiment` with a file that is not there: one line naming it, exit 2 (bad input), nothing
started."""

from __future__ import annotations

import pytest

from tbm_rig_ros import cli


@pytest.mark.parametrize("option", ["--program", "--graph"])
def test_a_missing_file_is_one_line_and_exit_2(option, tmp_path, capsys) -> None:
    missing = tmp_path / "nowhere.yaml"
    assert cli.main(["experiment", "--out", str(tmp_path / "out"), option, str(missing)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and str(missing) in err and "Traceback" not in err
    assert not (tmp_path / "out" / "bag").exists()

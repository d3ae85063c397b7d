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


@pytest.mark.parametrize("argv, use_cache", [([], True), (["--no-cache"], False)])
def test_no_cache_reaches_the_paper_report(argv, use_cache, tmp_path, monkeypatch) -> None:
    """`tbm-rig experiment paper --no-cache` and `tbm-rig analyse --report --no-cache` hand it to the report."""
    import tbm_rig_ros.cli.analyse as analyse_cli
    import tbm_rig_ros.cli.experiment as experiment_cli
    import tbm_rig_ros.experiment.paper as paper
    seen: list[bool] = []
    monkeypatch.setattr(paper, "run_paper", lambda *a, **k: [])
    monkeypatch.setattr(experiment_cli, "paper_report", lambda bags, out, use_cache=True: seen.append(use_cache) or 0)
    monkeypatch.setattr(analyse_cli, "paper_report", lambda *a, use_cache=True: seen.append(use_cache) or 0)
    assert cli.main(["experiment", "paper", "--out", str(tmp_path), *argv]) == 0
    assert cli.main(["analyse", str(tmp_path / "bag"), "--report", *argv]) == 0
    assert seen == [use_cache, use_cache]

"""`tbm-rig calibrate clearance`: c0 from a measured endplay or rolling torque."""

from __future__ import annotations

import pytest

from tbm_rig_ros.cli import main
from tbm_rig_ros.model.catalogue import BEARING_32006X
from tbm_rig_ros.model.mounting import pair_rolling_torque_n_m
from tbm_rig_ros.model.heat import HeatParameters
from tbm_rig_ros.model.profile_file import load_profile_file, profile_file_parameters
from tbm_rig_ros.model.provenance import Kind


def test_an_endplay_gives_c0_and_a_profile_file(tmp_path, capsys) -> None:
    out = tmp_path / "c0.yaml"
    assert main(["calibrate", "clearance", "--endplay-um", "39.571", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "c0 = 9.500 um" in printed and "e_a tan(alpha_m)" in printed and f"wrote {out}" in printed
    profile = load_profile_file(out)
    (override,) = profile.overrides
    assert override.path == "fit.adjusted_clearance_m" and override.kind is Kind.ASSUMED
    assert override.value == pytest.approx(9.5e-6, abs=1e-9)
    assert override.source.startswith("measured: endplay 39.571 um on ")
    assert profile_file_parameters(profile).fit.adjusted_clearance_m == pytest.approx(9.5e-6, abs=1e-9)


def test_a_negative_endplay_is_a_preload(capsys) -> None:
    assert main(["calibrate", "clearance", "--endplay-um", "-20"]) == 0
    assert "c0 = -4.802 um (preload)" in capsys.readouterr().out


def test_a_rolling_torque_gives_the_preload_it_needs(capsys) -> None:
    torque = pair_rolling_torque_n_m(BEARING_32006X, HeatParameters(), 20.0, -5e-6)
    assert main(["calibrate", "clearance", "--rolling-torque-n-m", repr(torque)]) == 0
    assert "c0 = -5.000 um (preload)" in capsys.readouterr().out


@pytest.mark.parametrize(("args", "message"), [
    (["--endplay-um", "5000"], "--endplay-um must be in [-833.1, 833.1] um (an adjusted clearance within +-200 um), "
                               "got 5000"),
    (["--rolling-torque-n-m", "1e6"], "rolling torque must be in (0, "),
    (["--rolling-torque-n-m", "1", "--speed-rpm", "0"], "speed_rpm must be in [1, 1000], got 0.0"),
])
def test_out_of_range_input_is_refused_in_one_line(args, message, tmp_path, capsys) -> None:
    assert main(["calibrate", "clearance", *args, "--out", str(tmp_path / "x.yaml")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("tbm-rig calibrate: ") and message in err and not (tmp_path / "x.yaml").exists()


def test_one_measurement_is_required(capsys) -> None:
    with pytest.raises(SystemExit):
        main(["calibrate", "clearance"])
    assert "one of the arguments --endplay-um --rolling-torque-n-m is required" in capsys.readouterr().err

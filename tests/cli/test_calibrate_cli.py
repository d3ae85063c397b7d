"""`tbm-rig calibrate thermal` and `tbm-rig analyse --profile-file` through the command line's main()."""

from __future__ import annotations

import dataclasses
import subprocess
import sys

import pytest

from analysis.paper_bag_factory import BagSpec, Step, plc_states, write_bag
from analysis.test_calibrate import recorded_probe
from tbm_rig_ros.cli import VERBS, main
from tbm_rig_ros.model import RigParameters
from tbm_rig_ros.model.profile_file import load_profile_file

STEPS = [Step(10, 0, 20), Step(300, 6000, 20), Step(900, 0, 0)]


@pytest.fixture(scope="module")
def bag(tmp_path_factory):
    plc = plc_states(STEPS, 1.0)
    base = RigParameters()
    truth = dataclasses.replace(base, heat=dataclasses.replace(base.heat, heat_scale=1.1))
    return write_bag(tmp_path_factory.mktemp("cli") / "bag", BagSpec(plc=plc, probe=recorded_probe(plc, truth)))


def test_calibrate_is_a_verb():
    assert "calibrate" in VERBS


def test_calibrate_thermal_writes_a_profile_file_the_analyser_reads(bag, tmp_path, capsys):
    out = tmp_path / "rig.yaml"
    assert main(["calibrate", "thermal", str(bag), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "heat.heat_scale" in printed and "± 1 sigma" in printed and f"wrote {out}" in printed
    profile = load_profile_file(out)
    assert profile.provenance == f"fitted on {bag} by tbm-rig calibrate thermal"
    assert profile.values()["heat.heat_scale"] == pytest.approx(1.1, rel=0.05)
    assert main(["analyse", str(bag), "--profile-file", str(out)]) == 0
    assert f"profile file {out}" in capsys.readouterr().out


def test_calibrate_refuses_a_bag_without_a_usable_hold(tmp_path, capsys):
    plc = plc_states([Step(10, 0, 20), Step(30, 3000, 20)], 1.0)
    bag = write_bag(tmp_path / "short", BagSpec(plc=plc, probe=recorded_probe(plc, RigParameters())))
    assert main(["calibrate", "thermal", str(bag), "--out", str(tmp_path / "x.yaml")]) == 2   # a bag it cannot use
    err = capsys.readouterr().err
    assert err.startswith("tbm-rig calibrate: ") and "no usable hold or cool-down" in err
    assert len(err.strip().splitlines()) == 1 and not (tmp_path / "x.yaml").exists()


def test_analyse_refuses_a_bad_profile_file_in_one_line(bag, tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("base: physical\nprovenance: x\nparameters: {thermal.hub_ambient: 2}\n")
    assert main(["analyse", str(bag), "--profile-file", str(bad)]) == 2     # a bad input file
    err = capsys.readouterr().err
    assert "tbm-rig analyse: " in err and "'thermal.hub_ambient' names no model parameter" in err


def test_analyse_refuses_a_profile_file_with_the_paper_report(bag, tmp_path, capsys):
    assert main(["analyse", str(bag), "--report", "--profile-file", str(tmp_path / "p.yaml")]) == 2
    assert "--profile-file applies to the one-bag table" in capsys.readouterr().err


def test_the_verb_runs_as_a_module():
    done = subprocess.run([sys.executable, "-W", "error::RuntimeWarning", "-m", "tbm_rig_ros.cli.calibrate",
                           "thermal", "--help"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("usage: tbm-rig calibrate thermal") and "--probe-lag-s" in done.stdout


def test_calibrate_without_what_prints_its_usage(capsys):
    assert main(["calibrate"]) == 2
    assert "thermal" in capsys.readouterr().out


def test_calibrate_thermal_holds_a_measured_endplay_as_c0_and_writes_it(bag, tmp_path, capsys):
    import math
    out = tmp_path / "rig.yaml"
    assert main(["calibrate", "thermal", str(bag), "--out", str(out), "--endplay-um", "50"]) == 0
    printed = capsys.readouterr().out
    c0_m = 50e-6 * math.tan(math.radians(13.5))            # e_a tan(alpha_m), Table 1's 13.5 deg
    assert f"c0 = {c0_m * 1e6:.3f} um" in printed
    profile = load_profile_file(out)
    assert profile.values()["fit.adjusted_clearance_m"] == pytest.approx(c0_m, rel=1e-12)
    [measured] = [o for o in profile.overrides if o.path == "fit.adjusted_clearance_m"]
    assert measured.source.startswith("measured: endplay 50 um on ")
    assert profile.values()["heat.heat_scale"] == pytest.approx(1.1, rel=0.05)   # the fit still recovers the truth

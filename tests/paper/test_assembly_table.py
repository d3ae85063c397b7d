"""`tbm-rig model --assembly`: the paper's operating points and the layout (paper.assembly_table)."""

from __future__ import annotations

import json

import pytest

from tbm_rig_ros.cli import main
from tbm_rig_ros.model import RigParameters
from tbm_rig_ros.model.assembly_comparison import compare_assemblies
from tbm_rig_ros.paper import assembly_table
from tbm_rig_ros.paper.assembly_table import (ASSEMBLY_INTERFERENCES_UM, ASSEMBLY_LOADS_N, ASSEMBLY_SPEED_RPM,
                                              assembly_json, assembly_text)


@pytest.fixture(scope="module")
def rows():
    return compare_assemblies(RigParameters(), (5000.0,), (30.0,), 20.0, vibration_duration_s=0.5)


def test_the_paper_operating_points() -> None:
    """Sec. 3.2 / 3.4: 2000, 5000, 8000 N; Fig. 13: 25, 30, 35 um; Sec. 4: 20 rpm."""
    assert ASSEMBLY_LOADS_N == (2000.0, 5000.0, 8000.0)
    assert ASSEMBLY_INTERFERENCES_UM == (25.0, 30.0, 35.0)
    assert ASSEMBLY_SPEED_RPM == 20.0


def test_text_and_json_name_every_option(rows) -> None:
    text = assembly_text(rows)
    for name in ("set_before_pressing", "adjusted_after_mounting", "constant_force"):
        assert name in text
    data = json.loads(assembly_json(rows))
    assert [d["assembly"] for d in data] == ["set_before_pressing", "adjusted_after_mounting", "constant_force"]
    assert data[2]["cold_preload_n"] == pytest.approx(6000.0, rel=1e-9)
    assert {"cold_clearance_um", "radial_stiffness_n_per_m", "heat_w", "roller_c", "probe_c",
            "seat_x_rms_mps2"} <= set(data[0])


def test_the_cli_prints_the_table(rows, monkeypatch, capsys) -> None:
    monkeypatch.setattr(assembly_table, "assembly_rows", lambda profile="physical": rows)
    fake = [{"assembly": "constant_force", "interference_um": 30.0, "seat_peak_mps2": 1.0, "seat_3x_mps2": 0.1}]
    monkeypatch.setattr(assembly_table, "assembly_dynamics", lambda profile="physical": fake)
    assert main(["model", "--assembly", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert len(data["quasi_static"]) == 3 and data["dynamics"] == fake
    assert main(["model", "--assembly"]) == 0
    assert "constant_force" in capsys.readouterr().out
    assert main(["model", "--assembly", "--provenance"]) == 2
    assert "--assembly and --provenance cannot be combined" in capsys.readouterr().err

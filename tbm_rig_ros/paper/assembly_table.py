"""`tbm-rig model --assembly`: heat, stiffness and vibration under each order of assembly, at the
paper's loads (2 / 5 / 8 kN: Sec. 3.2 and Sec. 3.4) and interferences (25 / 30 / 35 um, Fig. 13),
20 rpm (Sec. 4). The rows are ``model.assembly_comparison``'s; this module only picks the paper's
operating points and lays them out."""

from __future__ import annotations

import json

from tbm_rig_ros.analysis.table import Column, text_table
from tbm_rig_ros.model.assembly_comparison import AssemblyRow, compare_assemblies
from tbm_rig_ros.model.profiles import profile_parameters
from tbm_rig_ros.paper.published import (PAPER_FIG13_PEAK_MPS2, PAPER_THERMAL, PAPER_VIBRATION_LOAD_N,
                                         PAPER_VIBRATION_SPEED_RPM)

__all__ = ["ASSEMBLY_INTERFERENCES_UM", "ASSEMBLY_LOADS_N", "ASSEMBLY_SPEED_RPM", "assembly_dynamics",
           "assembly_dynamics_text", "assembly_json", "assembly_rows", "assembly_text"]

ASSEMBLY_LOADS_N = (PAPER_THERMAL.low_load_n, PAPER_VIBRATION_LOAD_N, PAPER_THERMAL.high_load_n)
ASSEMBLY_INTERFERENCES_UM = tuple(sorted(PAPER_FIG13_PEAK_MPS2))
ASSEMBLY_SPEED_RPM = PAPER_VIBRATION_SPEED_RPM

COLUMNS = (Column("assembly", 24), Column("load N", 7, ">"), Column("fit µm", 6, ">"), Column("cold c µm", 9, ">"),
           Column("preload N", 9, ">"), Column("steady c µm", 11, ">"), Column("k_r N/m", 10, ">"),
           Column("heat W", 7, ">"), Column("roller °C", 9, ">"), Column("probe °C", 8, ">"),
           Column("seat X RMS m/s²", 15, ">"))


def assembly_rows(profile: str = "physical") -> tuple[AssemblyRow, ...]:
    """Every option at the paper's loads and interferences (about 10 s)."""
    return compare_assemblies(profile_parameters(profile), ASSEMBLY_LOADS_N, ASSEMBLY_INTERFERENCES_UM,
                              ASSEMBLY_SPEED_RPM)


def assembly_text(rows: tuple[AssemblyRow, ...]) -> str:
    cells = [[r.assembly.name.lower(), f"{r.load_n:.0f}", f"{r.interference_um:.0f}", f"{r.cold_clearance_um:.2f}",
              f"{r.cold_preload_n:.0f}", f"{r.steady_clearance_um:.2f}", f"{r.radial_stiffness_n_per_m:.3e}",
              f"{r.heat_w:.2f}", f"{r.roller_c:.2f}", f"{r.probe_c:.2f}", f"{r.seat_x_rms_mps2:.3f}"] for r in rows]
    head = ("Each order of assembly (fit.assembly) at the paper's loads and interferences, "
            f"{ASSEMBLY_SPEED_RPM:g} rpm: cold clearance c and the pair's axial preload; steady clearance, one "
            "bearing's radial stiffness k_r, total heat, roller and probe temperatures, the light model's seat X "
            "RMS (rig.predict_steady). c < 0 is a preload.")
    return head + "\n\n" + text_table(COLUMNS, cells)


def assembly_json(rows: tuple[AssemblyRow, ...]) -> str:
    return json.dumps([{**{k: v for k, v in vars(r).items() if k != "assembly"}, "assembly": r.assembly.name.lower()}
                       for r in rows], indent=1)


def assembly_dynamics(profile: str = "physical") -> list[dict]:
    """The bearing dynamics under each option at the paper's interferences, 5 kN, 20 rpm: the seat
    sensor's peak and 3X (one chipping seed, the same for every row) from the 5-DOF dynamics model,
    which sees the pair's clearance (the light model's vibration does not)."""
    import dataclasses

    from tbm_rig_ros.model.assembly import Assembly
    from tbm_rig_ros.paper.headline import default_damping_ratio, vibration_quantities
    base = profile_parameters(profile)
    damping = default_damping_ratio()
    rows = []
    for option in Assembly:
        params = dataclasses.replace(base, fit=dataclasses.replace(base.fit, assembly=option))
        for um in ASSEMBLY_INTERFERENCES_UM:
            rows.append({"assembly": option.name.lower(), "interference_um": um,
                         **vibration_quantities(params, damping, interference_um=um)})
    return rows


def assembly_dynamics_text(rows: list[dict]) -> str:
    cells = [[r["assembly"], f"{r['interference_um']:.0f}", f"{r['seat_peak_mps2']:.3f}", f"{r['seat_3x_mps2']:.4f}"]
             for r in rows]
    return ("The 5-DOF bearing dynamics under each option, 5000 N, 20 rpm (one chipping seed, the same for every "
            "row): the seat sensor's peak and 3X (X = the roller pass) in the DH5980 band.\n\n"
            + text_table((Column("assembly", 24), Column("fit µm", 6, ">"), Column("seat peak m/s²", 14, ">"),
                          Column("seat 3X m/s²", 12, ">")), cells))

"""Heat, stiffness and vibration of the rig under each order of assembly (``assembly.Assembly``).

For each option, cutter load and cone interference: the cold mounted clearance and its axial
preload (``mounting``), and the steady state of ``rig.predict_steady`` (clearance, one bearing's
radial stiffness, heat, roller and probe temperatures, the light model's seat X RMS). The loads
and interferences are the caller's (``paper.assembly_table`` passes the paper's).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass

from .assembly import Assembly
from .mounting import cold_mounted_clearance_m
from .pair import pair_preload_n
from .parameters import OperatingPoint, RigParameters
from .rig import predict_steady

__all__ = ["AssemblyRow", "compare_assemblies", "with_assembly"]


@dataclass(frozen=True)
class AssemblyRow:
    """One option at one operating point (steady values from ``rig.predict_steady``)."""

    assembly: Assembly
    load_n: float
    interference_um: float
    speed_rpm: float
    cold_clearance_um: float
    cold_preload_n: float
    """The pair's axial preload at the cold clearance (0 with clearance)."""
    steady_clearance_um: float
    radial_stiffness_n_per_m: float
    """One bearing's radial stiffness at the steady state (the pair's is twice)."""
    heat_w: float
    roller_c: float
    probe_c: float
    seat_x_rms_mps2: float
    """The light model's seat X RMS over ``vibration_duration_s`` (``predict_steady``)."""


def with_assembly(params: RigParameters, assembly: Assembly) -> RigParameters:
    """``params`` with ``fit.assembly`` set."""
    return dataclasses.replace(params, fit=dataclasses.replace(params.fit, assembly=assembly))


def compare_assemblies(params: RigParameters, loads_n: Sequence[float], interferences_um: Sequence[float],
                       speed_rpm: float, vibration_duration_s: float = 20.0,
                       assemblies: Sequence[Assembly] = tuple(Assembly)) -> tuple[AssemblyRow, ...]:
    """Rows for every (assembly, load, interference), in that order (about 0.3 s each)."""
    rows = []
    for assembly in assemblies:
        option = with_assembly(params, assembly)
        for load in loads_n:
            for um in interferences_um:
                op = OperatingPoint(radial_load_n=float(load), speed_rpm=float(speed_rpm), interference_um=float(um),
                                    ambient_temperature_c=option.fit.reference_temperature_c)
                cold = cold_mounted_clearance_m(option, op.interference_um)
                steady = predict_steady(op, option, vibration_duration_s)
                s = steady.snapshot
                rows.append(AssemblyRow(assembly, op.radial_load_n, op.interference_um, op.speed_rpm, cold * 1e6,
                                        pair_preload_n(option.geometry, cold), s.clearance_um,
                                        s.radial_stiffness_n_per_m, s.heat_w, s.roller_temperature_c,
                                        s.body_temperature_c, steady.seat_x_rms_mps2))
    return tuple(rows)

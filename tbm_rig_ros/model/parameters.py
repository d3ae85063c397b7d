"""The bottom of the model: what the PLC imposes (OperatingPoint) and what is fixed for the life of a
rig model (RigParameters). Every other model module may import this one; it imports only leaves."""

from __future__ import annotations

from dataclasses import dataclass, field

from tbm_rig_ros import rig_ranges as R

from .catalogue import BEARING_32006X, BEARING_STEEL, BearingGeometry, Material
from .contact import ContactParameters
from .csm import CUTTER_RADIUS_PLAUSIBLE_M, CUTTER_RADIUS_WHY, RIG_CUTTER_RADIUS_M, rock_under_cutter
from .errors import ModelInputError, require_in_range
from .excitation import ExcitationParameters
from .heat import HeatParameters
from .pair import PairParameters
from .press_fit import FitParameters
from .provenance import Kind, param, param_factory
from .thermal import ThermalParameters
from .periodic import PeriodicForcing
from .structure import RigStructure, default_structure
from .thermal_displacement import ThermalDisplacementParameters

__all__ = ["OperatingPoint", "RigParameters"]


@dataclass(frozen=True, kw_only=True)
class OperatingPoint:
    """What the PLC imposes: cutter load (N), cutter speed (rpm), cold interference (um), ambient.
    Keyword-only: built by position, a thrust once silently became the speed."""

    radial_load_n: float
    speed_rpm: float
    interference_um: float
    ambient_temperature_c: float = 20.0

    def __post_init__(self) -> None:
        require_in_range("radial_load_n", self.radial_load_n, 0.0, R.LOAD_MAX_N)
        require_in_range("speed_rpm", self.speed_rpm, 0.0, R.SPEED_MAX_RPM)
        require_in_range("interference_um", self.interference_um, R.INTERFERENCE_MIN_UM,
                         R.INTERFERENCE_MAX_UM)
        require_in_range("ambient_temperature_c", self.ambient_temperature_c, R.AMBIENT_MIN_C,
                         R.AMBIENT_MAX_C)


@dataclass(frozen=True)
class RigParameters:
    """Everything fixed for the life of a rig model.

    ``structure``: the rig's modes as the accelerometers see them (``model.structure``, read from
    ``model/data/rig_structure.yaml``: assumed modal data, each mode with its provenance).
    ``periodic``: the load path's geometric errors (``model.periodic``). ``speed_rpm`` of the
    operating point is the cutter's (and the outer rings') speed; the cutter rolls on the rock at
    v = omega R_cutter and the head turns at f_cutter R_cutter / R_mount.
    """

    geometry: BearingGeometry = BEARING_32006X
    material: Material = BEARING_STEEL
    fit: FitParameters = field(default_factory=FitParameters)
    heat: HeatParameters = field(default_factory=HeatParameters)
    thermal: ThermalParameters = field(default_factory=ThermalParameters)
    thermal_displacement: ThermalDisplacementParameters = field(default_factory=ThermalDisplacementParameters)
    excitation: ExcitationParameters = field(default_factory=ExcitationParameters)
    contact: ContactParameters = field(default_factory=ContactParameters)
    structure: RigStructure = param_factory(
        default_structure, Kind.ASSUMED, "model/data/rig_structure.yaml: assumed modal data; each mode "
        "carries its own provenance (tbm-rig calibrate modal identifies them from a bag)")
    periodic: PeriodicForcing = field(default_factory=PeriodicForcing)
    mounting_radius_m: float = param(0.115, Kind.MEASURED_IN_PAPER,
                                     "Table 2 (Sec. 4): cutter mounting radius 95-135 mm; 115 mm is its middle")
    cutter_radius_m: float = param(RIG_CUTTER_RADIUS_M, Kind.ASSUMED, "the paper gives no disc diameter: a 6.5-inch "
                                   "(165 mm) disc, the smallest standard size, for a cutter on a 30 mm bore pair "
                                   "(csm.RIG_CUTTER_RADIUS_M); not the mounting radius: the head turns "
                                   "R_cutter / R_mount = 0.72 times per cutter turn",
                                   plausible=CUTTER_RADIUS_PLAUSIBLE_M, why=CUTTER_RADIUS_WHY)
    sample_rate_hz: float = param(20000.0, Kind.CHOICE, "simulation sample rate, a choice: 10x the DH5980's "
                                  "2000 Hz upper band edge (Sec. 4)")
    seed: int = param(0, Kind.CHOICE, "default random seed, an arbitrary choice (not a physical quantity)")
    pair: PairParameters = param_factory(PairParameters, Kind.ASSUMED,
                                         "back-to-back pair: spacing and assembly setting (see model/pair.py)")

    @property
    def rock(self):
        """The CSM rock under this rig's cutter (``heat.rock`` with the cutter radius)."""
        return rock_under_cutter(self.heat.rock, self.cutter_radius_m)

    def __post_init__(self) -> None:
        require_in_range("mounting_radius_m", self.mounting_radius_m, 0.05, 0.5)
        require_in_range("cutter_radius_m", self.cutter_radius_m, 0.02, 0.3)
        if not isinstance(self.structure, RigStructure):
            raise ModelInputError(f"structure must be a RigStructure, got {type(self.structure).__name__}")
        require_in_range("sample_rate_hz", self.sample_rate_hz, 1000.0, 1e6)
        if not (isinstance(self.seed, int) and 0 <= self.seed < 2**63):
            raise ModelInputError(f"seed must be an int in [0, 2**63), got {self.seed!r}")

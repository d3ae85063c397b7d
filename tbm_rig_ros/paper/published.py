"""Every number the paper prints that this project compares with, in one place, each with its
figure or section.

Source: "Influence of Interference Fit on Dynamic Characteristics of TBM Cutter Bearing" (the
project's seed text). These are comparison values, and the targets `paper.profile_fit` fits the
model's `paper` profile on; they are never model output. Layering: `paper/` imports this module,
`model/` and `analysis/` never do. The paper's numbers the model takes as its own inputs stay model
parameters: Table 1's geometry (`model.catalogue.BEARING_32006X`), the DH5980's 10–2000 Hz band
(`sensors`), the fitted constants of the paper profile (`model.paper_profile`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

from tbm_rig_ros.model.stiffness import StiffnessQuantity

# -- Section 2.1 and Table 1: the interference fit ------------------------------------------------

PAPER_REQUIRED_INTERFERENCE_UM = 25.0
"""Sec. 2.1: "the basic interference required for the cutter bearing is 0.025 mm"."""
PAPER_H7_P6_INTERFERENCE_UM = (1.0, 35.0)
"""Sec. 2.1: H7/p6, interference "between 0.001 and 0.035 mm" (minimum, maximum)."""
PAPER_TABLE_1_HALF_CONE_ANGLE_DEG = 2.5
"""Table 1: half-cone angle β (also the model's geometry, `catalogue.BEARING_32006X`)."""


# -- Section 3.1, Figs 5-7: stiffness --------------------------------------------------------------

@dataclass(frozen=True)
class PaperValue:
    """One published stiffness of Figs 5/6."""

    quantity: StiffnessQuantity
    load_n: float
    value_n_per_m: float
    label: str


def _stiffness(quantity: StiffnessQuantity, load_n: float, value: float, figure: str) -> tuple:
    return (quantity, load_n), PaperValue(quantity, load_n, value, f"paper {figure}, {quantity.value}, {load_n:.0f} N")


PAPER_FIG5_6: Mapping[tuple[StiffnessQuantity, float], PaperValue] = MappingProxyType(dict([
    _stiffness(StiffnessQuantity.INNER, 2000.0, 1.372e9, "Fig. 5"),
    _stiffness(StiffnessQuantity.INNER, 8000.0, 1.576e9, "Fig. 5"),
    _stiffness(StiffnessQuantity.OUTER, 2000.0, 1.375e9, "Fig. 5"),
    _stiffness(StiffnessQuantity.OUTER, 8000.0, 1.581e9, "Fig. 5"),
    _stiffness(StiffnessQuantity.OUTER_RADIAL, 2000.0, 1.271e9, "Fig. 6"),
    _stiffness(StiffnessQuantity.OUTER_RADIAL, 8000.0, 1.461e9, "Fig. 6"),
    _stiffness(StiffnessQuantity.OUTER_AXIAL, 2000.0, 1.045e8, "Fig. 6"),
    _stiffness(StiffnessQuantity.OUTER_AXIAL, 8000.0, 1.201e8, "Fig. 6"),
]))
"""Sec. 3.1 / Figs 5, 6 (N/m), keyed by (quantity, cutter load in N)."""

PAPER_FIG5_6_PERCENTAGES: Mapping[StiffnessQuantity, float] = MappingProxyType({
    StiffnessQuantity.INNER: 12.94, StiffnessQuantity.OUTER: 13.03,
    StiffnessQuantity.OUTER_RADIAL: 13.00, StiffnessQuantity.OUTER_AXIAL: 12.99,
})
"""Sec. 3.1 / Figs 5, 6: the "increase" from 2000 to 8000 N (%), computed as (k8000 - k2000) / k8000."""

PAPER_FIG7_LOAD_N = 2000.0
"""Sec. 3.1 / Fig. 7: "At the 2000 N load"."""
PAPER_FIG7_N_PER_M: Mapping[float, float] = MappingProxyType({5.0: 4.32e8, 20.0: 2.02e9})
"""Sec. 3.1 / Fig. 7, at PAPER_FIG7_LOAD_N: interference (µm) -> bearing stiffness (N/m)."""


# -- Section 3.2, Figs 9-11; Section 4, Figs 15, 16: temperatures and thermal displacement --------

PAPER_OPTIMUM_INTERFERENCE_UM = 30.0
"""Sec. 3.4: at 5000 N "when the bearing interference is 30 μm, the bearing vibration is small"."""


@dataclass(frozen=True)
class PaperThermal:
    """The paper's thermal numbers (Sections 3.2 and 4)."""

    speed_rpm: float = 20.0
    """Sec. 4: 20 r/min for the temperature test."""
    interference_um: float = PAPER_OPTIMUM_INTERFERENCE_UM
    """Figs 9-11 do not state theirs: the paper's optimum (Sec. 3.4), the issue's operating point."""
    low_load_n: float = 2000.0
    high_load_n: float = 8000.0
    roller_high_load_c: float = 55.03
    """Sec. 3.2 / Fig. 10: roller at 8000 N."""
    roller_rise_k: float = 15.87
    """Sec. 3.2: roller at 8000 N minus roller at 2000 N."""
    shaft_displacement_increase_um: float = 12.88
    """Sec. 3.2 / Fig. 11: shaft thermal displacement, increase from 2000 to 8000 N."""
    cone_displacement_increase_um: float = 8.73
    """Sec. 3.2 / Fig. 11: inner ring (cone), increase from 2000 to 8000 N."""
    fit_change_low_load_um: float = 4.45
    """Sec. 3.2 / abstract: change of fit at 2000 N (tighter)."""
    fit_change_high_load_um: float = 8.61
    """Sec. 3.2 / abstract: change of fit at 8000 N."""
    steady_window_s: tuple[float, float] = (20 * 60.0, 24 * 60.0)
    """Sec. 3.2 / Fig. 9: rises sharply until 20 min, levels off by 24 min."""
    max_probe_difference_c: float = 1.94
    """Sec. 4 / Fig. 16: max simulated (bearing) minus measured (tool-body probe), with the fit."""
    max_probe_difference_without_fit_c: float = 2.77
    """Sec. 4 / Fig. 16: the same for the paper's simulation without the interference fit."""

    @property
    def roller_low_load_c(self) -> float:
        """Roller at 2000 N: 55.03 - 15.87 = 39.16 °C (the paper gives only the difference)."""
        return self.roller_high_load_c - self.roller_rise_k


PAPER_THERMAL = PaperThermal()

PAPER_TEMPERATURE_TEST_HOLD_S = 30 * 60.0
"""Sec. 4: each load of the temperature test "was tested for 0.5 h"."""


# -- Section 3.3, Fig. 12: stability ----------------------------------------------------------------

PAPER_FIG12_CLAIM: Mapping[float, str] = MappingProxyType(
    {10.0: "periodic", 20.0: "periodic", 30.0: "chaotic", 40.0: "periodic"})
"""Sec. 3.3 / Fig. 12: the motion the paper reads from its simulation, by cutter speed (rpm)."""
PAPER_FIG12_ATTRACTORS: Mapping[float, int] = MappingProxyType({10.0: 13, 40.0: 13})
"""Sec. 3.3: "13 periodic attractors" in the Poincaré sections at 10 and 40 rpm (convention not stated)."""


# -- Section 3.4, Fig. 13; Section 4, Fig. 17: vibration --------------------------------------------

PAPER_VIBRATION_LOAD_N = 5000.0
"""Sec. 3.4 and Sec. 4: the vibration cases' radial load."""
PAPER_VIBRATION_SPEED_RPM = 20.0
"""Sec. 4: "the cutter speed is 20 r/min" in the vibration experiment."""
PAPER_FIG13_PEAK_MPS2: Mapping[float, float] = MappingProxyType({25.0: 2.69, 30.0: 2.46, 35.0: 2.58})
"""Sec. 3.4 / Fig. 13a: simulated peak acceleration by interference (µm)."""
PAPER_FIG13_3X_MPS2: Mapping[float, float] = MappingProxyType({25.0: 0.494, 30.0: 0.452, 35.0: 0.497})
"""Sec. 3.4 / Fig. 13b: simulated amplitude at the triple frequency by interference (µm)."""
PAPER_FIG17_3X_WITHOUT_MPS2 = 0.452
"""Sec. 4 / Fig. 17b: 3X, simulation without thermal displacement and interference fit."""
PAPER_FIG17_3X_WITH_MPS2 = 0.494
"""Sec. 4 / Fig. 17b: 3X, simulation with thermal displacement and interference fit."""
PAPER_FIG17_3X_EXPERIMENT_MPS2 = 0.484
"""Sec. 4 / Fig. 17b: 3X, experiment."""
PAPER_MAX_ERROR_PCT = 7.08
"""Sec. 4 and abstract: "maximum error ... 7.08 %" = (0.484 - 0.452) / 0.452."""

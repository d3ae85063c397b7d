"""Fitting the model's `paper` profile on the paper's published numbers.

The model keeps the fitted constants and applies them (``model.paper_profile``, which also says what
each is fitted on); this module refits them from ``published``, so tests and
``scripts/fit_paper_profile.py`` (through ``refit_paper_profile``) check every stored constant equals
its fit. Each fit reads only its own paper values:

* the stiffness factor: ``CALIBRATION_KEY`` of ``PAPER_FIG5_6``, closed form (``fit_stiffness_factor``);
* the four thermal factors: the two roller temperatures and the two displacement increases of
  ``PAPER_THERMAL``, alternated until consistent (``fit_thermal_factors``);
* the bearing-path factor: ``PAPER_FIG17_3X_EXPERIMENT_MPS2``. The structure is linear and the blocked
  force of the path's errors is proportional to the factor f, so each realisation's seat signal is
  s(f) = s_0 + f s_b. Two simulations per seed (f = 1 and f = 2) give s_0 and s_b; then f solves
  mean over the seeds of 3X(s_0 + f s_b) = the target (brentq), where 3X is the amplitude at three
  times the roller pass in the DH5980 band after the settling time, as ``paper.dynamics_stats``
  reports it. The base is the paper profile without the factor (its stiffness and thermal constants
  do not enter the dynamics' force law).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np
from scipy.optimize import brentq

import tbm_rig_ros.analysis.spectra as spectra
from tbm_rig_ros.analysis.hold_signals import OrderBase
from tbm_rig_ros.analysis.replay import dh5980_band
from tbm_rig_ros.model import Node, RigParameters
from tbm_rig_ros.model.dynamics import DynamicsConfig, Solver, simulate
from tbm_rig_ros.model.errors import ModelInputError
from tbm_rig_ros.model.paper_profile import (REFERENCE_TEMPERATURE_PAPER_C, ThermalFactors,
                                             paper_parameters_stiffness, paper_parameters_thermal,
                                             thermal_profile_parameters)
from tbm_rig_ros.model.stiffness import StiffnessQuantity, stiffness_vs_load
from tbm_rig_ros.model.thermal_curves import temperatures_vs_load
from tbm_rig_ros.paper.dynamics_stats import DURATION_S, SEEDS, SETTLE_S, parallel_map
from tbm_rig_ros.paper.errors import PaperError
from tbm_rig_ros.paper.published import (PAPER_FIG5_6, PAPER_FIG17_3X_EXPERIMENT_MPS2, PAPER_OPTIMUM_INTERFERENCE_UM,
                                         PAPER_THERMAL, PAPER_VIBRATION_LOAD_N, PAPER_VIBRATION_SPEED_RPM,
                                         PaperThermal, PaperValue)

# -- the stiffness factor -----------------------------------------------------------------------------

CALIBRATION_KEY = (StiffnessQuantity.INNER, 2000.0)
"""The ONE paper value the stiffness factor is fitted on."""


def fit_stiffness_factor(paper: Mapping[tuple[StiffnessQuantity, float], PaperValue] = PAPER_FIG5_6,
                         base: RigParameters | None = None) -> float:
    """Factor that makes the model's ``CALIBRATION_KEY`` stiffness equal the paper's.

    Closed form with the model: at zero clearance the load share does not depend on K, so the
    contact stiffness is exactly proportional to the factor; f = k_paper / k_model(f = 1). Reads
    only ``paper[CALIBRATION_KEY]``.
    """
    params = RigParameters() if base is None else base
    physical = dataclasses.replace(params, contact=dataclasses.replace(params.contact, stiffness_factor=1.0))
    target = paper[CALIBRATION_KEY]
    model = stiffness_vs_load(physical, [target.load_n]).at(target.quantity, target.load_n)
    return target.value_n_per_m / model


# -- the thermal factors ------------------------------------------------------------------------------

THERMAL_FIT_TOLERANCE_K = 1e-3
"""The heat fit stops when both roller temperatures are hit this closely (K). Not zero: the model's
roller loads sit on a 1 nm clearance grid (rig.CLEARANCE_QUANTUM_M), and with the preload the
temperatures move ~0.5 mK per nm, so an exact hit would cycle between two grid points."""
THERMAL_FIT_TOLERANCE_UM = 1e-3
"""The lever fit stops when both displacement increases are hit this closely (um)."""
THERMAL_FIT_MAX_ROUNDS = 50


def thermal_fit_base(base: RigParameters | None = None) -> RigParameters:
    """The rig the thermal factors are fitted on: ``base`` (default: the physical rig) with the paper
    profile's stiffness, as ``profile_parameters("paper")`` applies it. The friction heat follows the
    roller loads, so the contact calibration matters to the heat fit."""
    return paper_parameters_stiffness(RigParameters() if base is None else base)


def _roller_rises_k(params: RigParameters, paper: PaperThermal) -> np.ndarray:
    curves = temperatures_vs_load(params, (paper.low_load_n, paper.high_load_n), paper.speed_rpm,
                                  paper.interference_um)
    return curves.of(Node.ROLLERS) - curves.ambient_c


def fit_heat_factors(paper: PaperThermal = PAPER_THERMAL, base: RigParameters | None = None,
                     shaft_lever_m: float | None = None, cone_lever_m: float | None = None) -> tuple[float, float]:
    """(heat scale, load-independent torque in N m) that hit both roller values, at the given levers.

    T_roller - T_amb = s A(F) + M B(F) would be linear (A: the rise from the physical heat sources,
    B: from 1 N m of load-independent torque) if the heat did not depend on the temperatures; the
    friction follows the roller loads, which follow the clearance and so the temperatures, so A is
    taken at the loads of the present (s, M) and the 2x2 solve repeated until (s, M) settle. ``base`` is used as given (see
    ``thermal_fit_base``). Reads only the two roller values of ``paper``; the ambient is
    REFERENCE_TEMPERATURE_PAPER_C.
    """
    params = RigParameters() if base is None else base
    targets = np.array([paper.roller_low_load_c, paper.roller_high_load_c]) - REFERENCE_TEMPERATURE_PAPER_C

    def rises(x: np.ndarray) -> np.ndarray:
        return _roller_rises_k(thermal_profile_parameters(params, float(x[0]), float(x[1]), shaft_lever_m,
                                                          cone_lever_m), paper)

    unit_torque = rises(np.array([0.0, 1.0]))
    x = np.linalg.solve(np.column_stack([rises(np.array([1.0, 0.0])), unit_torque]), targets)
    for _ in range(THERMAL_FIT_MAX_ROUNDS):
        # rise(s, M) = s A(loads(s, M)) + M B: A at the present loads, then the 2x2 solve again
        present = rises(x)
        if np.all(np.abs(present - targets) <= THERMAL_FIT_TOLERANCE_K):
            return float(x[0]), float(x[1])
        physical = (present - x[1] * unit_torque) / x[0]
        x = np.linalg.solve(np.column_stack([physical, unit_torque]), targets)
    raise ModelInputError(f"heat factors did not settle in {THERMAL_FIT_MAX_ROUNDS} rounds: {x}")


def fit_lever_lengths(heat_scale: float, load_independent_torque_n_m: float, paper: PaperThermal = PAPER_THERMAL,
                      base: RigParameters | None = None, shaft_lever_m: float | None = None,
                      cone_lever_m: float | None = None) -> tuple[float, float]:
    """(shaft lever, cone lever) in m: each part's increase from 2000 to 8000 N equals the paper's.

    u = alpha dT lever is linear in the lever at given temperatures (ambient = reference), so
    lever = increase / (alpha x increase of the rise). The temperatures are those of the model with
    the levers ``shaft_lever_m``, ``cone_lever_m`` (they move the fit, the clearance and so a little
    of the heat); ``fit_thermal_factors`` iterates to the consistent set. ``base`` is used as given.
    Reads only the two displacement increases of ``paper``.
    """
    params = thermal_profile_parameters(RigParameters() if base is None else base, heat_scale,
                                        load_independent_torque_n_m, shaft_lever_m, cone_lever_m)
    curves = temperatures_vs_load(params, (paper.low_load_n, paper.high_load_n), paper.speed_rpm,
                                  paper.interference_um)
    alpha = params.material.thermal_expansion_per_k
    shaft_increase_k = float(np.diff(curves.of(Node.SHAFT))[0])
    cone_increase_k = float(np.diff(curves.of(Node.CONE))[0])
    return (paper.shaft_displacement_increase_um * 1e-6 / (alpha * shaft_increase_k),
            paper.cone_displacement_increase_um * 1e-6 / (alpha * cone_increase_k))


def fit_thermal_factors(paper: PaperThermal = PAPER_THERMAL, base: RigParameters | None = None) -> ThermalFactors:
    """All four factors, consistent with each other: heat at the levers, levers at the heat, alternated
    until nothing moves (the levers change the fit, hence the clearance, the roller loads and the
    friction heat). ``base`` defaults to ``thermal_fit_base()``."""
    params = thermal_fit_base() if base is None else base
    levers: tuple[float | None, float | None] = (None, None)
    increases_um = (paper.shaft_displacement_increase_um, paper.cone_displacement_increase_um)
    for _ in range(THERMAL_FIT_MAX_ROUNDS):
        scale, torque = fit_heat_factors(paper, params, *levers)
        fitted = fit_lever_lengths(scale, torque, paper, params, *levers)
        if None not in levers and all(abs(new / old - 1.0) * inc <= THERMAL_FIT_TOLERANCE_UM
                                      for new, old, inc in zip(fitted, levers, increases_um)):
            return ThermalFactors(scale, torque, *levers)   # the heat was fitted at these levers
        levers = fitted
    raise ModelInputError(f"thermal factors did not settle in {THERMAL_FIT_MAX_ROUNDS} rounds: levers {levers}")


# -- the bearing-path factor --------------------------------------------------------------------------

FIT_ORDER, FIT_BASE = 3, OrderBase.ROLLER_PASS
FACTOR_BRACKET = (1e-3, 1e5)


def structure_fit_base() -> RigParameters:
    """The rig the bearing-path factor is fitted on: the paper profile without that factor."""
    return paper_parameters_thermal(paper_parameters_stiffness(RigParameters()))


def _with_factor(rig: RigParameters, factor: float) -> RigParameters:
    return dataclasses.replace(rig, structure=dataclasses.replace(rig.structure, bearing_path_factor=factor))


def _seat_parts(rig: RigParameters, seed: int, duration_s: float) -> tuple[np.ndarray, np.ndarray, float]:
    """(s_0, s_b, fs) of the seat signal in the DH5980 band, settled."""
    signals = []
    for factor in (1.0, 2.0):
        config = DynamicsConfig(PAPER_VIBRATION_LOAD_N, PAPER_VIBRATION_SPEED_RPM, PAPER_OPTIMUM_INTERFERENCE_UM,
                                rig=_with_factor(rig, factor))
        result = simulate(config, duration_s, Solver.FAST, seed=seed)
        fs = result.sample_rate_hz
        signals.append(dh5980_band(result.seat_x_mps2, fs, fs)[int(round(SETTLE_S * fs)):])
    one, two = signals
    return 2.0 * one - two, two - one, fs


def _parts_of(args) -> tuple[np.ndarray, np.ndarray, float]:
    return _seat_parts(*args)


def fit_bearing_path_factor(base: RigParameters | None = None, seeds: tuple[int, ...] = SEEDS,
                            duration_s: float = DURATION_S, target_mps2: float = PAPER_FIG17_3X_EXPERIMENT_MPS2,
                            workers: int = 1) -> float:
    """The factor that puts the mean 3X (roller pass, seat X) at ``target_mps2`` (``workers`` > 1: the
    seeds' simulations in parallel processes; the result does not depend on it)."""
    rig = structure_fit_base() if base is None else base
    parts = parallel_map(_parts_of, [(rig, s, duration_s) for s in seeds], workers)
    x_hz = FIT_BASE.frequency_hz(PAPER_VIBRATION_SPEED_RPM)

    def mean_order(factor: float) -> float:
        return float(np.mean([spectra.order_amplitudes(s0 + factor * sb, fs, x_hz, (FIT_ORDER,)).amplitudes[0]
                              for s0, sb, fs in parts]))
    low, high = FACTOR_BRACKET
    if not mean_order(low) < target_mps2 < mean_order(high):
        raise PaperError(f"no bearing-path factor in {low:g}-{high:g} gives a mean 3X of {target_mps2} m/s² "
                         f"(from {mean_order(low):.3g} to {mean_order(high):.3g})")
    return float(brentq(lambda f: mean_order(f) - target_mps2, low, high, xtol=1e-12, rtol=1e-12))


# -- every constant refitted --------------------------------------------------------------------------

def refit_paper_profile(workers: int = 1) -> dict[str, float]:
    """Path of each field the paper profile fits (``model.paper_profile.PAPER_PROFILE_SOURCES``) -> its
    value refitted now (``workers``: for the bearing-path factor's simulations)."""
    thermal = fit_thermal_factors()
    return {"contact.stiffness_factor": fit_stiffness_factor(),
            "heat.heat_scale": thermal.heat_scale,
            "heat.load_independent_torque_n_m": thermal.load_independent_torque_n_m,
            "thermal_displacement.shaft_lever_m": thermal.shaft_lever_m,
            "thermal_displacement.cone_lever_m": thermal.cone_lever_m,
            "structure.bearing_path_factor": fit_bearing_path_factor(workers=workers)}

"""The rig model the simulator node drives: operating point in, bearing state and vibration out.

Time is kept as integer nanoseconds. Vibration samples sit on the global grid t_k = k / fs; a step
from t0 to t1 returns exactly the samples with t0 <= t_k < t1, so consecutive steps tile the grid.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache
from typing import Sequence

import numpy as np

from .catalogue import BearingGeometry
from .contact import ContactParameters, contact_constant, contact_stiffness_n_per_m
from .pair import PairParameters, solve_pair
from .errors import ModelConvergenceError, require_in_range
from .excitation import ExcitationInput
from .heat import heat_by_node, heat_sources
from .thermal import Node, ThermalNetwork
from .light_vibration import LightVibration
from .mounting import mounting
from .rig_vibration import NO_SAMPLES, RigVibration, Segment, segment
from .parameters import OperatingPoint, RigParameters

__all__ = ["BearingSnapshot", "BlockResult", "RigModel", "StateBlock", "SteadyPrediction",
           "StepResult", "predict_steady", "steady_temperatures_c", "thermal_network"]

CLEARANCE_QUANTUM_M = 1e-9
"""Clearance resolution of the cached pair equilibrium (the reported clearance is exact)."""
LOAD_QUANTUM_N = 0.02
"""Cutter-load resolution of the cached pair equilibrium (0.01 N per bearing, as before)."""
PREDICTION_SEED_OFFSET = 1_000_003
"""predict_steady draws its rock force from seed + this offset, never the default run's stream."""
_NS_PER_S = 10**9


@dataclass(frozen=True)
class BearingSnapshot:
    """Bearing pair state; field names are those of tbm_rig_msgs/BearingState.

    Stiffnesses are of ONE bearing (each carries half the cutter load); the pair's radial
    stiffness is twice ``radial_stiffness_n_per_m``. ``body_temperature_c`` is the temperature the
    rig's probe reads: the node ``params.thermal.probe_node`` (the hub, the paper's "tool body").
    """

    radial_load_n: float
    speed_rpm: float
    interference_um: float
    thermal_fit_change_um: float
    fit_pressure_mpa: float
    hoop_stress_mpa: float
    clearance_um: float
    inner_contact_stiffness_n_per_m: float
    outer_contact_stiffness_n_per_m: float
    radial_stiffness_n_per_m: float
    loaded_rollers: int
    heat_w: float
    roller_temperature_c: float
    cone_temperature_c: float
    cup_temperature_c: float
    shaft_temperature_c: float
    body_temperature_c: float
    ambient_temperature_c: float


@dataclass(frozen=True, eq=False)
class StepResult:
    """One step: state at the end of the step and the vibration samples inside it."""

    snapshot: BearingSnapshot
    seat_x_mps2: np.ndarray
    disc_y_mps2: np.ndarray
    first_sample_index: int
    """Global index k of seat_x_mps2[0]; its time is k / sample_rate_hz."""
    end_time_ns: int


@dataclass(frozen=True, eq=False)
class BlockResult:
    """Consecutive steps (``RigModel.steps``): the state at the end of each and their samples, concatenated."""

    snapshots: tuple[BearingSnapshot, ...]
    seat_x_mps2: np.ndarray
    disc_y_mps2: np.ndarray
    first_sample_index: int
    """Global index k of seat_x_mps2[0]; its time is k / sample_rate_hz."""
    end_time_ns: int


@dataclass(frozen=True, eq=False)
class StateBlock:
    """Consecutive steps' state (``RigModel.advance_steps``) and their vibration's inputs."""

    snapshots: tuple[BearingSnapshot, ...]
    segments: tuple[Segment, ...]   # one per step; none without vibration
    first_sample_index: int
    end_time_ns: int


@dataclass(frozen=True)
class SteadyPrediction:
    """Steady state of an operating point; vibration statistics from a separate simulation."""

    snapshot: BearingSnapshot
    hub_temperature_c: float
    roller_time_to_95_percent_s: float
    body_time_to_95_percent_s: float
    """Of the probe's node (``params.thermal.probe_node``), like ``snapshot.body_temperature_c``."""
    seat_x_rms_mps2: float
    seat_x_peak_mps2: float
    disc_y_rms_mps2: float
    disc_y_peak_mps2: float
    vibration_seed: int
    vibration_duration_s: float


@dataclass(frozen=True, eq=False)
class _QuasiStatic:
    snapshot: BearingSnapshot
    excitation: ExcitationInput
    roller_contact_loads_n: np.ndarray
    """Normal load (N) of every roller's cup (outer-raceway) contact, shape (bearings, rollers): the
    heat model's input (``heat.heat_sources``); read-only."""


def _rolling_speed_m_per_s(op: OperatingPoint, params: RigParameters) -> float:
    return 2.0 * math.pi * op.speed_rpm / 60.0 * params.cutter_radius_m


def _heat_w(op: OperatingPoint, params: RigParameters,
            roller_contact_loads_n: np.ndarray) -> tuple[float, np.ndarray]:
    """Total heat (W) and heat per node at ``op`` with the given roller contact loads."""
    sources = heat_sources(params.geometry, params.heat, op.radial_load_n, op.speed_rpm,
                           _rolling_speed_m_per_s(op, params), roller_contact_loads_n, params.cutter_radius_m)
    return sources.total_w, heat_by_node(sources, params.heat)


def thermal_network(params: RigParameters) -> ThermalNetwork:
    """The rig's thermal network (its disc ring sized by the cutter radius)."""
    return ThermalNetwork(params.geometry, params.material, params.thermal, params.cutter_radius_m)


STEADY_MAX_ITERATIONS = 100
STEADY_TOLERANCE_K = 1e-9


def steady_temperatures_c(op: OperatingPoint, params: RigParameters,
                          network: ThermalNetwork | None = None) -> tuple[np.ndarray, float, np.ndarray]:
    """Steady node temperatures (deg C), total heat (W) and heat per node (W) at ``op``.

    The friction heat depends on the roller loads, which depend on the clearance, which depends on
    the temperatures: fixed-point iteration from the ambient (temperatures -> quasi-static roller
    loads -> heat -> steady temperatures) until the temperatures move less than
    STEADY_TOLERANCE_K (the loads are cached on a 1 nm clearance grid, so it settles exactly).
    """
    network = thermal_network(params) if network is None else network
    temps = np.full(len(Node), float(op.ambient_temperature_c))
    for _ in range(STEADY_MAX_ITERATIONS):
        loads = _quasi_static(op, params, temps, 0.0).roller_contact_loads_n
        total_w, heat_w = _heat_w(op, params, loads)
        steady = network.steady_state(heat_w, op.ambient_temperature_c)
        moved_k = float(np.max(np.abs(steady - temps)))
        if moved_k <= STEADY_TOLERANCE_K:
            return steady, total_w, heat_w
        temps = steady
    raise ModelConvergenceError(
        f"steady temperatures at {op.radial_load_n:g} N, {op.speed_rpm:g} rpm, {op.interference_um:g} um did not "
        f"settle in {STEADY_MAX_ITERATIONS} iterations: the last moved {moved_k:.3g} K, allowed "
        f"{STEADY_TOLERANCE_K:g} K")


def _quasi_static(op: OperatingPoint, params: RigParameters, temperatures_c: np.ndarray,
                  heat_w: float) -> _QuasiStatic:
    """Fit, clearance (``mounting``: per ``params.fit.assembly``), load distribution and stiffness at the
    given node temperatures."""
    mounted = mounting(params, op.interference_um, temperatures_c, op.ambient_temperature_c)
    fit_change, fit, clearance = mounted.fit_change_m, mounted.cone_fit, mounted.clearance_m
    state = _pair_load_distribution(params, op.radial_load_n, clearance)
    snapshot = BearingSnapshot(
        float(op.radial_load_n), float(op.speed_rpm), float(op.interference_um), fit_change * 1e6,
        fit.pressure_pa * 1e-6, fit.hoop_stress_pa * 1e-6, clearance * 1e6, state.inner_contact_stiffness_n_per_m,
        state.outer_contact_stiffness_n_per_m, state.radial_stiffness_n_per_m, state.loaded_rollers, heat_w,
        roller_temperature_c=float(temperatures_c[Node.ROLLERS]),
        cone_temperature_c=float(temperatures_c[Node.CONE]), cup_temperature_c=float(temperatures_c[Node.CUP]),
        shaft_temperature_c=float(temperatures_c[Node.SHAFT]),
        body_temperature_c=float(temperatures_c[params.thermal.probe_node]),
        ambient_temperature_c=float(op.ambient_temperature_c))
    excitation = ExcitationInput(op.radial_load_n, _rolling_speed_m_per_s(op, params), op.speed_rpm / 60.0,
                                 state.vc_displacement_amplitude_m)
    return _QuasiStatic(snapshot, excitation, state.cup_contact_loads_n)


@dataclass(frozen=True, eq=False)
class _PairLoads:
    """What the rig reads from the pair's equilibrium: one bearing's stiffnesses (bearing A; the
    load acts at the pair centre, so A and B are equal) and both bearings' roller loads."""

    load_n: float
    """The quantised cutter load the pair carries."""
    inner_contact_stiffness_n_per_m: float
    outer_contact_stiffness_n_per_m: float
    radial_stiffness_n_per_m: float
    loaded_rollers: int
    cup_contact_loads_n: np.ndarray
    """Cup contact normal loads (2 x Z, read-only), from the pair's roller loads (pair.PairState)."""
    vc_displacement_amplitude_m: float
    """Varying-compliance amplitude A = (x_on_line - x_midway) / 2 of the hub's displacement along the
    load (pair.PairState.displacement[0] with a roller on the load line and midway between two); the
    hub moves by A cos(Z cage) about its mean (excitation.ExcitationInput)."""


def _pair_load_distribution(params: RigParameters, cutter_load_n: float, clearance_m: float) -> _PairLoads:
    """The 5-DOF pair under the cutter load at the pair centre, quantised for the caches."""
    load = round(cutter_load_n / LOAD_QUANTUM_N) * LOAD_QUANTUM_N
    key = round(clearance_m / CLEARANCE_QUANTUM_M) * CLEARANCE_QUANTUM_M
    return _pair_loads_cached(params.geometry, params.pair, params.contact, load, key)


@lru_cache(maxsize=4096)
def _pair_loads_cached(geometry: BearingGeometry, pair: PairParameters, contact: ContactParameters,
                       load_n: float, clearance_m: float) -> _PairLoads:
    """Roller on the load line (the state) and midway (with it, the varying-compliance amplitude).

    The VC amplitude is read from the displacements themselves, not linearised through the tangent
    stiffness ripple (0.5 (k_on_line - k_midway) / k_mean * F_b / k_mean, the former estimate, which
    misses the rollers entering and leaving the load zone: 0.2-12 times the displacement ripple, and
    at times of the other sign, in the clearance cases checked)."""
    external = (load_n, 0.0, 0.0, 0.0, 0.0)
    on_line = solve_pair(geometry, pair, clearance_m, external, 0.0)
    midway = solve_pair(geometry, pair, clearance_m, external, math.pi / geometry.roller_count)
    cone, cup = on_line.contact_loads_n(geometry)
    cup.setflags(write=False)
    k, f = contact_constant(geometry, contact), contact.stiffness_factor
    return _PairLoads(load_n, f * contact_stiffness_n_per_m(k, float(cone[0].max())),
                      f * contact_stiffness_n_per_m(k, float(cup[0].max())), float(on_line.bearing_radial_n_per_m[0]),
                      int(on_line.loaded_rollers[0]), cup,
                      0.5 * (float(on_line.displacement[0]) - float(midway.displacement[0])))


class RigModel:
    """Transient rig: thermal network, bearing state and structural vibration, stepped in rig time."""

    def __init__(self, params: RigParameters = RigParameters(), initial_temperature_c: float = 20.0,
                 dynamics: bool = False, vibration: bool = True) -> None:
        """``dynamics``: the acceleration comes from the nonlinear cutter-bearing model's fast
        solver (model.dynamics: CSM forces, roller contacts, hub, modes); otherwise from the
        excitation force applied to the modes directly (the first, lighter model).
        ``vibration=False``: thermal and quasi-static state only; steps return no samples (for
        hours of rig time, e.g. the temperature test, where no accelerometer is read)."""
        require_in_range("initial_temperature_c", initial_temperature_c, -20.0, 200.0)
        self.params = params
        self.vibration = vibration
        self.dynamics = dynamics and vibration
        self.vibration_model = RigVibration(params, self.dynamics) if vibration else None
        """The model's vibration and its state (None without vibration)."""
        self._network = thermal_network(params)
        self._temperatures_c = np.full(len(Node), float(initial_temperature_c))
        rate = Fraction(params.sample_rate_hz)
        self._rate_num, self._rate_den = rate.numerator, rate.denominator * _NS_PER_S
        self._time_ns = 0
        self._last_loads: tuple[OperatingPoint, np.ndarray] | None = None
        self._last_heat: tuple[OperatingPoint, np.ndarray, tuple[float, np.ndarray]] | None = None

    @property
    def time_ns(self) -> int:
        """Rig time (ns) at the end of the last step."""
        return self._time_ns

    @property
    def temperatures_c(self) -> np.ndarray:
        """Node temperatures (deg C), indexed by ``Node`` (a copy)."""
        return self._temperatures_c.copy()

    def _roller_loads_n(self, op: OperatingPoint) -> np.ndarray:
        """Roller contact loads at the start of a step: the last step's end state if ``op`` is unchanged
        (same temperatures, same operating point), else the quasi-static state at the present temperatures.
        The heat of a step is held at its start-of-step value (the step's heat input is constant)."""
        if self._last_loads is not None and self._last_loads[0] == op:
            return self._last_loads[1]
        return _quasi_static(op, self.params, self._temperatures_c, 0.0).roller_contact_loads_n

    def _step_heat_w(self, op: OperatingPoint) -> tuple[float, np.ndarray]:
        """`_heat_w` at the start of a step; the last step's value again when ``op`` and the roller
        loads are the very same (the loads come from the quantised pair cache, read-only, so an
        unchanged clearance step gives the same array: the same inputs of a pure function)."""
        loads = self._roller_loads_n(op)
        last = self._last_heat
        if last is not None and last[1] is loads and last[0] == op:
            return last[2]
        heat = _heat_w(op, self.params, loads)
        self._last_heat = (op, loads, heat)
        return heat

    def _sample_index(self, time_ns: int) -> int:
        """First k with k / fs >= time_ns (exact integer arithmetic)."""
        return -((-time_ns * self._rate_num) // self._rate_den)

    def _advance(self, op: OperatingPoint, duration_s: float) -> tuple[_QuasiStatic, int, int, int]:
        """Thermal and quasi-static state over one step: (end state, first and end sample index, end ns)."""
        dt_ns = round(require_in_range("duration_s", duration_s, 0.0, 86400.0) * _NS_PER_S)
        start_ns, end_ns = self._time_ns, self._time_ns + dt_ns
        heat_total_w, heat_w = self._step_heat_w(op)
        if dt_ns > 0:
            self._temperatures_c = self._network.step(self._temperatures_c, heat_w,
                                                      op.ambient_temperature_c, dt_ns)
        state = _quasi_static(op, self.params, self._temperatures_c, heat_total_w)
        self._last_loads = (op, state.roller_contact_loads_n)
        self._time_ns = end_ns
        return state, self._sample_index(start_ns), self._sample_index(end_ns), end_ns

    def _segment(self, op: OperatingPoint, state: _QuasiStatic, first: int, last: int) -> Segment:
        snapshot = state.snapshot
        return segment(self.dynamics, op, state.excitation, 2.0 * snapshot.radial_stiffness_n_per_m,
                       snapshot.clearance_um * 1e-6, first, last - first)

    def step(self, op: OperatingPoint, duration_s: float) -> StepResult:
        """Advance by ``duration_s`` (rounded to whole ns) at a constant operating point."""
        state, first, last, end_ns = self._advance(op, duration_s)
        if self.vibration_model is None:
            return StepResult(state.snapshot, NO_SAMPLES, NO_SAMPLES, first, end_ns)
        seat, disc = self.vibration_model.step(self._segment(op, state, first, last))
        return StepResult(state.snapshot, seat, disc, first, end_ns)

    def advance_steps(self, ops: Sequence[OperatingPoint], durations_s: Sequence[float]) -> StateBlock:
        """The thermal and quasi-static part of ``steps``: each step's state and what its vibration
        needs (`RigVibration.block` of the segments gives ``steps``'s samples)."""
        first_index = self._sample_index(self._time_ns)
        snapshots, segments = [], []
        for op, duration_s in zip(ops, durations_s, strict=True):
            state, first, last, _ = self._advance(op, duration_s)
            snapshots.append(state.snapshot)
            if self.vibration:
                segments.append(self._segment(op, state, first, last))
        return StateBlock(tuple(snapshots), tuple(segments), first_index, self._time_ns)

    def steps(self, ops: Sequence[OperatingPoint], durations_s: Sequence[float]) -> BlockResult:
        """``step`` for each (op, duration) in turn: the same snapshots and samples, the light model's
        vibration computed once for the whole block (its filters over all the block's samples)."""
        block = self.advance_steps(ops, durations_s)
        seat, disc = self.vibration_model.block(block.segments) if self.vibration_model else (NO_SAMPLES, NO_SAMPLES)
        return BlockResult(block.snapshots, seat, disc, block.first_sample_index, block.end_time_ns)


def _vibration_statistics(op: OperatingPoint, params: RigParameters, state: _QuasiStatic,
                          seed: int, duration_s: float) -> tuple[float, float, float, float]:
    seat, disc = LightVibration(params, seed)(op, state.excitation, 2.0 * state.snapshot.radial_stiffness_n_per_m,
                                              0, int(round(duration_s * params.sample_rate_hz)))
    if seat.size == 0:
        return 0.0, 0.0, 0.0, 0.0
    return _rms(seat), float(np.abs(seat).max()), _rms(disc), float(np.abs(disc).max())


def _rms(signal: np.ndarray) -> float:
    return float(np.sqrt(np.mean(signal * signal)))


def predict_steady(op: OperatingPoint, params: RigParameters = RigParameters(),
                   vibration_duration_s: float = 20.0) -> SteadyPrediction:
    """Steady temperatures, fit, stiffness and vibration level of an operating point.

    Rise times are from a cold start (all nodes at ambient). RMS and peak acceleration come from
    simulating ``vibration_duration_s`` with seed ``params.seed + PREDICTION_SEED_OFFSET`` (NOT the
    stream of a RigModel with the same parameters), at the steady bearing state.
    """
    require_in_range("vibration_duration_s", vibration_duration_s, 0.0, 600.0)
    network = thermal_network(params)
    steady, heat_total_w, heat_w = steady_temperatures_c(op, params, network)
    ambient = op.ambient_temperature_c
    cold = np.full(len(Node), ambient)
    state = _quasi_static(op, params, steady, heat_total_w)
    seed = params.seed + PREDICTION_SEED_OFFSET
    vibration = _vibration_statistics(op, params, state, seed, vibration_duration_s)
    return SteadyPrediction(
        state.snapshot, float(steady[Node.HUB]),
        network.rise_time_s(heat_w, ambient, cold, Node.ROLLERS),
        network.rise_time_s(heat_w, ambient, cold, params.thermal.probe_node),
        *vibration, seed, vibration_duration_s)

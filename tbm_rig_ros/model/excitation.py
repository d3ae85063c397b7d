"""Dynamic force on the cutter structure: rock chipping, crushing noise and varying compliance.

F_dyn(t) = LP2[F_n * chip(s)] + F_n * crush(t) + F_vc(t), with F_n the mean normal (cutter) load.
The mean load itself is quasi-static and left out (its slow changes give negligible acceleration).

* Chipping, in rolled distance s = v t: the force builds up linearly between chips and drops at each
  chip; chips are spaced by gamma-distributed lengths (mean ``chip_length_m``) and the drop of each
  is a random fraction of F_n. The drop is smoothed by two first-order lags of ``chip_drop_time_s``
  (finite unloading time of the crushed zone).
* Crushing: broadband force, first-order (AR(1)) noise with RMS ``crush_rms_fraction`` * F_n and
  corner frequency v / ``crush_correlation_length_m`` (grain crushing as the contact rolls on).
* Varying compliance (VC): with the outer ring turning, the roller set passes the fixed load line at
  f_VC = Z f_cage, f_cage = (f_o / 2)(1 + gamma), gamma = Dwm cos(alpha_m) / dm. Under the constant
  load the hub-to-shaft displacement depends on where the rollers stand:
  x(cage) = x_mean + A cos(Z cage), A = (x_on_line - x_midway) / 2 from the pair's equilibrium with a
  roller on the load line and midway between two (``vc_displacement_amplitude_m``, signed: the
  displacement is largest where the pair is softest). The hub's inertia turns that into the force
  on the structure F_vc = -m_hub x'' = m_hub A omega_VC^2 cos(Z cage) (the bearing force on the
  shaft is F - m_hub x''). Physically it is tiny at 10-40 rpm (quasi-static bearing, docs/physics.md
  §5); interference acts through it (a preloaded pair, every roller loaded, has A ~ 0).

The rig starts mid-way between two chips (chip force zero) with all filters at rest, so a rig
that never rolls sees no dynamic force. At standstill the chip force holds its last (static) value.

Random draws come from two streams spawned from one seed (chips per event in fixed batches,
crushing per sample), so the signal does not depend on how time is cut into blocks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
from scipy.signal import lfilter

from .catalogue import BearingGeometry
from .errors import require_in_range, require_positive
from .provenance import Kind, param

__all__ = ["ExcitationGenerator", "ExcitationInput", "ExcitationParameters", "cage_frequency_hz", "roller_pass_frequency_hz"]

_CHIP_BATCH = 16
_A = Kind.ASSUMED


def cage_frequency_hz(geometry: BearingGeometry, outer_ring_hz: float) -> float:
    """Cage frequency for a turning outer ring and fixed inner ring: (f_o / 2)(1 + gamma)."""
    gamma = geometry.mean_roller_diameter_m * math.cos(geometry.mean_contact_angle_rad) / geometry.pitch_diameter_m
    return 0.5 * outer_ring_hz * (1.0 + gamma)


def roller_pass_frequency_hz(geometry: BearingGeometry, outer_ring_hz: float) -> float:
    """Varying-compliance frequency f_VC = Z f_cage."""
    return geometry.roller_count * cage_frequency_hz(geometry, outer_ring_hz)


@dataclass(frozen=True)
class ExcitationParameters:
    """Rock-force fluctuation and VC coupling; all values are physical guesses, stated here.

    * ``chip_length_m`` 0.06: mean rolled distance between major chips (4 Hz at 0.24 m/s).
    * ``chip_spacing_shape`` 4: gamma shape of the chip spacing (coefficient of variation 0.5).
    * ``chip_drop_fraction`` 0.4 of F_n on average, uniform within +/- ``chip_drop_spread`` (0.5) of
      it: peak / mean force about 1.2-1.3, a lab cut at sub-mm penetration (CSM: 1.5-3 when deep).
    * ``chip_drop_time_s`` 5 ms: unloading time of the crushed zone as a chip breaks away.
    * ``crush_rms_fraction`` 0.002 of F_n, ``crush_correlation_length_m`` 1 mm (grain size).
    * ``hub_mass_kg`` 3: the hub and ring riding on the bearings (the thermal hub node's estimate,
      ``ThermalParameters.hub_bare_mass_kg`` plus ``thermal.disc_ring_mass_kg``: 2.98 kg, rounded).
    """

    chip_length_m: float = param(0.06, _A, "mean rolled distance between major chips, a guess "
                                 "(4 Hz at 0.24 m/s; chip frequencies 1-15 Hz, docs/physics.md §6)",

        plausible=(0.02, 0.15), why='major-chip spacing along the track of a lab cut: chip frequencies 1-15 Hz at 0.24 m/s (docs/physics.md §6)')
    chip_spacing_shape: float = param(4.0, _A, "gamma shape of the chip spacing, a guess (CoV 0.5)",
        plausible=(2.0, 8.0), why='coefficient of variation 0.35-0.7 of the chip spacing')
    chip_drop_fraction: float = param(0.4, _A, "mean chip force drop / F_n, a guess for a sub-mm lab cut "
                                      "(peak/mean 1.2-1.3; Rostami's CSM: 1.5-3 when deep)",
        plausible=(0.2, 0.6), why='force drop of a major chip: peak/mean 1.1-1.5 for a sub-mm lab cut')
    chip_drop_spread: float = param(0.5, _A, "uniform spread of the chip drop, a guess",
        plausible=(0.2, 0.8), why='spread of the chip drops: half to nearly all of the mean')
    chip_drop_time_s: float = param(5e-3, _A, "unloading time of the crushed zone, a guess",
        plausible=(0.002, 0.01), why='unloading of the crushed zone: 0.5-2.5 mm of rolling at 0.24 m/s')
    crush_rms_fraction: float = param(0.002, _A, "crushing noise RMS / F_n, a guess",
        plausible=(0.001, 0.01), why='crushing noise 0.1-1 % of the normal force')
    crush_correlation_length_m: float = param(1e-3, _A, "crushing correlation length ~ rock grain size, a guess",
        plausible=(0.0005, 0.003), why='grain sizes of sandstone to granite, 0.5-3 mm')
    hub_mass_kg: float = param(3.0, _A, "hub and ring on the bearings, estimated from their size "
                               "(the thermal hub node: hub_bare_mass_kg + disc_ring_mass_kg, 2.98 kg, rounded)",
                               plausible=(2.0, 5.0), why="hub and disc ring of a small disc cutter, from their sizes +- 50 %")

    def __post_init__(self) -> None:
        require_positive("chip_length_m", self.chip_length_m)
        require_in_range("chip_spacing_shape", self.chip_spacing_shape, 0.1, 1e3)
        require_in_range("chip_drop_fraction", self.chip_drop_fraction, 0.0, 2.0)
        require_in_range("chip_drop_spread", self.chip_drop_spread, 0.0, 1.0)
        require_in_range("chip_drop_time_s", self.chip_drop_time_s, 1e-6, 1.0)
        require_in_range("crush_rms_fraction", self.crush_rms_fraction, 0.0, 1.0)
        require_positive("crush_correlation_length_m", self.crush_correlation_length_m)
        require_in_range("hub_mass_kg", self.hub_mass_kg, 0.0, 1e3)


@dataclass(frozen=True)
class ExcitationInput:
    """What the excitation needs from the operating point for one block (SI)."""

    normal_force_n: float
    rolling_speed_m_per_s: float
    outer_ring_hz: float
    vc_displacement_amplitude_m: float = 0.0
    """A = (x_on_line - x_midway) / 2 of the hub under the constant load (signed; 0: no VC force)."""


class ExcitationGenerator:
    """Block-continuous dynamic force on the global sample grid k / fs."""

    def __init__(self, geometry: BearingGeometry, params: ExcitationParameters,
                 sample_rate_hz: float, seed: int) -> None:
        self._geometry, self._params, self._fs = geometry, params, float(sample_rate_hz)
        chip_seed, crush_seed = np.random.SeedSequence(seed).spawn(2)
        self._chip_rng = np.random.default_rng(chip_seed)
        self._crush_rng = np.random.default_rng(crush_seed)
        first_gap = self._chip_rng.gamma(params.chip_spacing_shape, params.chip_length_m / params.chip_spacing_shape)
        self._bounds_m = np.array([-0.5, 0.5]) * first_gap
        self._drops = self._draw_drops(2)
        self._ref_time_s, self._ref_distance_m, self._ref_cage_rad = 0.0, 0.0, 0.0
        self._speed_m_per_s, self._cage_rad_per_s = 0.0, 0.0
        self._crush_last = 0.0
        lag = math.exp(-1.0 / (self._fs * params.chip_drop_time_s))
        self._smooth_b, self._smooth_a = np.array([(1.0 - lag) ** 2]), np.array([1.0, -2.0 * lag, lag * lag])
        self._smooth_state = np.zeros(2)

    def _draw_drops(self, n: int) -> np.ndarray:
        p = self._params
        return p.chip_drop_fraction * (1.0 + p.chip_drop_spread * self._chip_rng.uniform(-1.0, 1.0, n))

    def _extend_chips(self, distance_m: float) -> None:
        p = self._params
        while self._bounds_m[-1] <= distance_m:
            gaps = self._chip_rng.gamma(p.chip_spacing_shape, p.chip_length_m / p.chip_spacing_shape, _CHIP_BATCH)
            self._bounds_m = np.concatenate([self._bounds_m, self._bounds_m[-1] + np.cumsum(gaps)])
            self._drops = np.concatenate([self._drops, self._draw_drops(_CHIP_BATCH)])

    def _retime(self, start_s: float, inputs: ExcitationInput) -> None:
        """Move the linear distance / cage-angle references to ``start_s`` if the speeds change."""
        cage = 2.0 * math.pi * cage_frequency_hz(self._geometry, inputs.outer_ring_hz)
        if inputs.rolling_speed_m_per_s == self._speed_m_per_s and cage == self._cage_rad_per_s:
            return
        elapsed = start_s - self._ref_time_s
        self._ref_distance_m += self._speed_m_per_s * elapsed
        self._ref_cage_rad += self._cage_rad_per_s * elapsed
        self._ref_time_s = start_s
        self._speed_m_per_s, self._cage_rad_per_s = inputs.rolling_speed_m_per_s, cage

    def _sawtooth(self, distance_m: np.ndarray) -> np.ndarray:
        self._extend_chips(float(distance_m[-1]))
        keep = max(int(np.searchsorted(self._bounds_m, distance_m[0], side="right")) - 1, 0)
        self._bounds_m, self._drops = self._bounds_m[keep:], self._drops[keep:]
        i = np.searchsorted(self._bounds_m, distance_m, side="right") - 1
        start, end = self._bounds_m[i], self._bounds_m[i + 1]
        return self._drops[i] * ((distance_m - start) / (end - start) - 0.5)

    def _crushing(self, counts: np.ndarray, speeds_m_per_s: list[float]) -> np.ndarray:
        """AR(1) noise of consecutive segments; one filter call per run of equal speed (the state
        carried between segments is pole * last output, as the filter's own)."""
        white = self._crush_rng.standard_normal(int(counts.sum()))
        out = np.empty_like(white)
        at, i = 0, 0
        while i < len(speeds_m_per_s):
            j = i + 1
            while j < len(speeds_m_per_s) and speeds_m_per_s[j] == speeds_m_per_s[i]:
                j += 1
            n = int(counts[i:j].sum())
            corner_hz = speeds_m_per_s[i] / self._params.crush_correlation_length_m
            pole = math.exp(-2.0 * math.pi * corner_hz / self._fs)
            gain = math.sqrt(max(1.0 - pole * pole, 0.0))
            out[at:at + n], _ = lfilter([gain], [1.0, -pole], white[at:at + n], zi=[pole * self._crush_last])
            self._crush_last = float(out[at + n - 1])
            at, i = at + n, j
        return out

    def _varying_compliance(self, times_s: np.ndarray, counts: np.ndarray, refs: np.ndarray,
                            amplitudes_m: np.ndarray) -> np.ndarray:
        """refs: per segment (reference time, reference cage angle, cage rate)."""
        out = np.zeros_like(times_s)
        on = np.repeat(amplitudes_m != 0.0, counts)
        if not on.any():
            return out
        z = self._geometry.roller_count
        omega_vc = z * refs[:, 2]
        amplitude = self._params.hub_mass_kg * amplitudes_m * omega_vc * omega_vc
        ref_t, ref_cage, rate = (np.repeat(refs[:, c], counts)[on] for c in range(3))
        cage = ref_cage + rate * (times_s[on] - ref_t)
        out[on] = np.repeat(amplitude, counts)[on] * np.cos(z * cage)
        return out

    def force_n(self, first_sample: int, count: int, inputs: ExcitationInput) -> np.ndarray:
        """Dynamic force at samples first_sample .. first_sample + count - 1 (N). One step's
        path, kept apart from `forces_n` (which gives the same samples for many steps at once)
        because the block path's bookkeeping made a single 0.05 s step 15–40 % slower;
        tests/analysis/test_replay_blocks.py holds the two equal."""
        if count == 0:
            return np.zeros(0)
        times_s = np.arange(first_sample, first_sample + count) / self._fs
        self._retime(first_sample / self._fs, inputs)
        distance_m = self._ref_distance_m + self._speed_m_per_s * (times_s - self._ref_time_s)
        chips = inputs.normal_force_n * self._sawtooth(distance_m)
        smooth, self._smooth_state = lfilter(self._smooth_b, self._smooth_a, chips, zi=self._smooth_state)
        crush = inputs.normal_force_n * self._params.crush_rms_fraction * self._crushing_one(
            count, inputs.rolling_speed_m_per_s)
        return smooth + crush + self._varying_compliance_one(times_s, inputs)

    def _crushing_one(self, n: int, speed_m_per_s: float) -> np.ndarray:
        corner_hz = speed_m_per_s / self._params.crush_correlation_length_m
        pole = math.exp(-2.0 * math.pi * corner_hz / self._fs)
        gain = math.sqrt(max(1.0 - pole * pole, 0.0))
        white = self._crush_rng.standard_normal(n)
        out, _ = lfilter([gain], [1.0, -pole], white, zi=[pole * self._crush_last])
        self._crush_last = float(out[-1])
        return out

    def _varying_compliance_one(self, times_s: np.ndarray, inputs: ExcitationInput) -> np.ndarray:
        if inputs.vc_displacement_amplitude_m == 0.0:
            return np.zeros_like(times_s)
        z = self._geometry.roller_count
        cage = self._ref_cage_rad + self._cage_rad_per_s * (times_s - self._ref_time_s)
        omega_vc = z * self._cage_rad_per_s
        amplitude = self._params.hub_mass_kg * inputs.vc_displacement_amplitude_m * omega_vc * omega_vc
        return amplitude * np.cos(z * cage)

    def forces_n(self, segments: Sequence[tuple[int, int, ExcitationInput]]) -> np.ndarray:
        """``force_n`` of consecutive segments (first_sample, count, inputs), concatenated: the same
        samples as one call per segment, computed for all at once."""
        segments = [s for s in segments if s[1] > 0]
        if not segments:
            return np.zeros(0)
        counts = np.array([s[1] for s in segments], dtype=np.int64)
        times_s = np.concatenate([np.arange(first, first + count) for first, count, _ in segments]) / self._fs
        refs = np.empty((len(segments), 5))    # ref time, ref distance, speed, ref cage, cage rate
        for row, (first, _, inputs) in zip(refs, segments):
            self._retime(first / self._fs, inputs)
            row[:] = (self._ref_time_s, self._ref_distance_m, self._speed_m_per_s, self._ref_cage_rad,
                      self._cage_rad_per_s)
        ref_t, ref_d, speed = (np.repeat(refs[:, c], counts) for c in range(3))
        distance_m = ref_d + speed * (times_s - ref_t)
        normal = np.array([s[2].normal_force_n for s in segments])
        chips = np.repeat(normal, counts) * self._sawtooth(distance_m)
        smooth, self._smooth_state = lfilter(self._smooth_b, self._smooth_a, chips, zi=self._smooth_state)
        crush = np.repeat(normal * self._params.crush_rms_fraction, counts) * self._crushing(
            counts, [s[2].rolling_speed_m_per_s for s in segments])
        amplitudes = np.array([s[2].vc_displacement_amplitude_m for s in segments])
        return smooth + crush + self._varying_compliance(times_s, counts, refs[:, [0, 3, 4]], amplitudes)

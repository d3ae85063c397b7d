"""The rig's vibration from its steps' quasi-static state: the light model or the dynamics model.

`RigModel` works out each step's thermal and quasi-static state (fit, clearance, stiffness, the
excitation's inputs); what the vibration needs of it is one `Segment` per step. `RigVibration`
turns segments into samples and carries the vibration's own state (the chipping draws, the
path's angles, the structure's filters, or the dynamics stepper's state) from step to step. Two
`RigVibration`s made from the same parameters give the same samples for the same segments: a
replay may run its vibration in another process (`analysis.replay_pipeline`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, NamedTuple, Sequence, Union, cast

import numpy as np

from .excitation import ExcitationInput
from .light_vibration import LightSegment, LightVibration
from .parameters import OperatingPoint, RigParameters

if TYPE_CHECKING:
    from .dynamics.stepper import DynamicsStepper

__all__ = ["DynamicsSegment", "RigVibration", "Segment", "segment"]


class DynamicsSegment(NamedTuple):
    """One step's input to the dynamics model's stepper."""

    radial_load_n: float
    speed_rpm: float
    interference_um: float
    clearance_m: float
    first_sample: int
    sample_count: int


Segment = Union[LightSegment, DynamicsSegment]

NO_SAMPLES = np.empty(0)
NO_SAMPLES.flags.writeable = False


def segment(dynamics: bool, op: OperatingPoint, excitation: ExcitationInput, pair_radial_n_per_m: float,
            clearance_m: float, first_sample: int, count: int) -> Segment:
    """What the model (``dynamics`` or the light one) needs of one step's state."""
    if dynamics:
        return DynamicsSegment(op.radial_load_n, op.speed_rpm, op.interference_um, clearance_m, first_sample, count)
    return LightSegment(op, excitation, pair_radial_n_per_m, first_sample, count)


class RigVibration:
    """Seat X and disc Y (m/s²) of consecutive steps, the model's vibration state carried."""

    def __init__(self, params: RigParameters, dynamics: bool = False) -> None:
        """``dynamics``: the nonlinear cutter-bearing model's fast solver (numba: compiled here);
        otherwise the excitation force applied to the modes directly (the light model)."""
        self.dynamics = dynamics
        self._light = LightVibration(params, params.seed)
        self._stepper: DynamicsStepper | None = None
        if dynamics:
            from .dynamics.stepper import DynamicsStepper  # numba: compiled only when asked for
            self._stepper = DynamicsStepper(params, params.sample_rate_hz, params.seed)

    def _dynamics(self) -> DynamicsStepper:
        if self._stepper is None:
            raise ValueError("a DynamicsSegment given to the light vibration model")
        return self._stepper

    def step(self, segment: Segment) -> tuple[np.ndarray, np.ndarray]:
        """One step's samples (the simulator's path: one step through `block` was 40 % slower)."""
        if isinstance(segment, DynamicsSegment):
            return self._dynamics().step(*segment)
        return self._light(segment.op, segment.excitation, segment.pair_radial_n_per_m, segment.first_sample,
                           segment.sample_count)

    def block(self, segments: Sequence[Segment]) -> tuple[np.ndarray, np.ndarray]:
        """Consecutive steps' samples, concatenated: the same as `step` for each in turn (the light
        model runs its filters once over the whole block)."""
        if not segments:
            return NO_SAMPLES, NO_SAMPLES
        if not self.dynamics:
            return self._light.segments(cast("Sequence[LightSegment]", segments))
        stepper = self._dynamics()
        pieces = [stepper.step(*s) for s in segments]
        return np.concatenate([p[0] for p in pieces]), np.concatenate([p[1] for p in pieces])

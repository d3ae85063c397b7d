"""The model's one error type and the range check that raises it."""

from __future__ import annotations

import math

from tbm_rig_ros.errors import EXIT_USAGE, RigError

__all__ = ["ModelConvergenceError", "ModelInputError", "require_in_range", "require_positive"]


class ModelInputError(RigError, ValueError):
    """An input to the model is outside its allowed range.

    The message names the field, the allowed range and the bad value. Bad input: exit code 2.
    """

    exit_code = EXIT_USAGE


class ModelConvergenceError(RigError, RuntimeError):
    """An iteration of the model did not settle within its limit (the message names the iteration,
    its limit and the residual left). Not bad input: exit code 1."""


def require_in_range(name: str, value: float, low: float, high: float) -> float:
    """Return ``value`` as float if ``low <= value <= high``, else raise ModelInputError."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ModelInputError(
            f"{name} must be a number in [{low:g}, {high:g}], got {value!r}"
        ) from None
    if not (math.isfinite(number) and low <= number <= high):
        raise ModelInputError(f"{name} must be in [{low:g}, {high:g}], got {value!r}")
    return number


def require_positive(name: str, value: float) -> float:
    """Return ``value`` as float if it is finite and > 0, else raise ModelInputError."""
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ModelInputError(f"{name} must be a number in (0, inf), got {value!r}") from None
    if not (math.isfinite(number) and number > 0.0):
        raise ModelInputError(f"{name} must be in (0, inf), got {value!r}")
    return number

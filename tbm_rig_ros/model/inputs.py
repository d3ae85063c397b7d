"""The model's assumed inputs as ranges, and a parameter set with some of them changed.

Every numeric parameter declared ``assumed`` (``provenance``) carries a plausible range and the
reason for it; :func:`assumed_inputs` lists them with their range, :func:`with_values` returns a
parameter object with some of them set (a tuple-valued one, amplitudes per order, is scaled by one
factor; an integer one is rounded). ``tbm-rig model --sensitivity`` samples these ranges
(``paper.sensitivity``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any, Mapping

from .errors import ModelInputError
from .provenance import Kind, parameter_sources

__all__ = ["AssumedInput", "DERIVED_PATHS", "INERT_PATHS", "assumed_inputs", "with_values"]

DERIVED_PATHS = {"heat.rock.cutter_radius_m": "set from cutter_radius_m (csm.rock_under_cutter): varied with it"}
"""Assumed fields that another field sets: not inputs of their own."""

INERT_PATHS = {"material.yield_strength_pa": "only the press fit's yield check reads it; no result moves with it"}
"""Assumed fields with a range that no computed quantity reads."""


@dataclass(frozen=True)
class AssumedInput:
    """One assumed input: its dotted path, default value, plausible range and the reason for it.

    ``scale``: the range is of one factor on every element of a tuple (the default is factor 1).
    ``integer``: the value is a count and is rounded.
    """

    path: str
    default: float
    low: float
    high: float
    why: str
    scale: bool = False
    integer: bool = False

    def nominal(self) -> float:
        return 1.0 if self.scale else float(self.default)


def assumed_inputs(params: Any, kinds: tuple[Kind, ...] = (Kind.ASSUMED, Kind.CHOSEN_TO_MATCH)) -> list[AssumedInput]:
    """The inputs of ``params`` with a plausible range (of ``kinds``: assumed, and a chosen-to-match one
    that states a range, such as ``heat.rock_heat_fraction``), derived and inert ones left out.

    Raises ModelInputError if a default lies outside its own range.
    """
    inputs = []
    for s in parameter_sources(params):
        if s.plausible is None or s.kind not in kinds or s.path in DERIVED_PATHS or s.path in INERT_PATHS:
            continue
        item = AssumedInput(s.path, 1.0 if s.scale else float(s.value), float(s.plausible[0]),
                            float(s.plausible[1]), s.why, s.scale, isinstance(s.value, int) and not s.scale)
        if not item.low <= item.nominal() <= item.high:
            raise ModelInputError(f"{s.path}: default {s.value!r} lies outside its plausible range "
                                  f"[{item.low:g}, {item.high:g}]")
        inputs.append(item)
    return inputs


def with_values(params: Any, values: Mapping[str, float], inputs: Mapping[str, AssumedInput] | None = None) -> Any:
    """``params`` with each dotted path of ``values`` set (a ``scale`` input multiplies its tuple)."""
    known = {i.path: i for i in assumed_inputs(params)} if inputs is None else dict(inputs)
    for path, value in values.items():
        item = known.get(path)
        if item is None:
            raise ModelInputError(f"{path!r} is not an assumed input with a range; known: {sorted(known)}")
        params = _replaced(params, path.split("."), _coerced(item, value, _get(params, path)))
    return params


def _coerced(item: AssumedInput, value: float, current: Any) -> Any:
    if item.scale:
        return tuple(float(v) * float(value) for v in current)
    return int(round(value)) if item.integer else float(value)


def _get(obj: Any, path: str) -> Any:
    for part in path.split("."):
        obj = _child(obj, part)
    return obj


def _child(obj: Any, name: str) -> Any:
    if isinstance(obj, tuple):   # the rig structure's modes, by name
        return next(m for m in obj if m.name == name)
    return getattr(obj, name)


def _replaced(obj: Any, parts: list[str], value: Any) -> Any:
    head, rest = parts[0], parts[1:]
    if isinstance(obj, tuple):
        return tuple(_replaced(m, rest, value) if m.name == head else m for m in obj)
    new = value if not rest else _replaced(getattr(obj, head), rest, value)
    return dataclasses.replace(obj, **{head: new})

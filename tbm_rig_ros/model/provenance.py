"""Where every model parameter comes from, kept beside the parameter itself.

A parameter field is declared with :func:`param` (or :func:`param_factory`), which stores a
:class:`Provenance` in the dataclass field's metadata::

    palmgren_f1: float = param(0.0004, Kind.TEXTBOOK, "Harris, Rolling Bearing Analysis: tapered roller")

:func:`param_required` does the same for a field without a default (``BearingGeometry``), and
:func:`label` marks a descriptive text field (a name, a citation) that is not a parameter.
:func:`parameter_sources` walks a parameter object (``RigParameters`` and every dataclass inside it)
and lists each leaf field with its value and provenance; a profile that sets a field to another
value passes ``overrides`` (path -> Provenance; the paper profile's are in ``paper_profile``).
``tbm-rig model --provenance`` prints that list, and a test checks that no leaf field lacks one.

Kinds (what a reader may conclude from a result that uses the parameter):

* ``catalogue``: a bearing maker's catalogue (SKF, Timken, NSK) for the 32006X or its class;
* ``standard``: an ISO/DIN standard (ISO 286, ISO 492, ISO 281, ISO 355);
* ``textbook``: a textbook or handbook value (Harris, Palmgren, Rostami's CSM, Incropera);
* ``measured-in-paper``: a number the paper gives as a fact of its rig or bearing (Table 1, 2);
* ``assumed``: an estimate the project made without looking at any paper result. Every numeric
  assumed parameter carries a plausible range (``plausible=(low, high)`` and ``why``, the reason
  for those bounds); ``tbm-rig model --sensitivity`` varies the inputs over them;
* ``choice``: a modelling or numerical choice that is not an estimate of a physical quantity (a
  sample rate, a random seed, a model switch);
* ``chosen-to-match``: picked, or fitted, by looking at a paper result (the note names the figure
  or section). A result that depends on such a parameter is not a prediction of that result.
"""

from __future__ import annotations

import dataclasses
import enum
from dataclasses import dataclass
from typing import Any, Callable, Mapping

__all__ = ["Kind", "Provenance", "ParameterSource", "param", "param_factory", "param_required", "label",
           "provenance_of", "parameter_sources", "missing_provenance", "unknown_override_paths"]

METADATA_KEY = "provenance"
LABEL_KEY = "not_a_parameter"


class Kind(str, enum.Enum):
    CATALOGUE = "catalogue"
    STANDARD = "standard"
    TEXTBOOK = "textbook"
    MEASURED_IN_PAPER = "measured-in-paper"
    ASSUMED = "assumed"
    CHOICE = "choice"
    CHOSEN_TO_MATCH = "chosen-to-match"


@dataclass(frozen=True)
class Provenance:
    """Kind and source of a number; an assumed one also its plausible range and the reason for it.

    For a tuple-valued parameter (amplitudes per order) the range is that of one factor applied to
    every element (``scale=True``); otherwise it is in the parameter's own units.
    """

    kind: Kind
    source: str
    plausible: tuple[float, float] | None = None
    why: str = ""
    scale: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.kind, Kind):
            raise TypeError(f"provenance kind must be a Kind, got {self.kind!r}")
        if not self.source.strip():
            raise ValueError("provenance source must say where the number comes from, got an empty text")
        if self.plausible is None:
            return
        low, high = self.plausible
        if not low < high:
            raise ValueError(f"plausible range must have low < high, got {self.plausible!r}")
        if not self.why.strip():
            raise ValueError(f"plausible range {self.plausible!r} must say why (the reason for its bounds)")


@dataclass(frozen=True)
class ParameterSource:
    """One leaf parameter: its dotted path from the root object, value and provenance."""

    path: str
    value: Any
    kind: Kind
    source: str
    plausible: tuple[float, float] | None = None
    why: str = ""
    scale: bool = False


def param(default: Any, kind: Kind, source: str, *, plausible: tuple[float, float] | None = None,
          why: str = "", scale: bool = False) -> Any:
    """A dataclass field with a default value and its provenance (an assumed one with its range)."""
    prov = Provenance(kind, source, plausible, why, scale)
    return dataclasses.field(default=default, metadata={METADATA_KEY: prov})


def param_factory(factory: Callable[[], Any], kind: Kind, source: str) -> Any:
    """A dataclass field with a default factory and its provenance."""
    return dataclasses.field(default_factory=factory, metadata={METADATA_KEY: Provenance(kind, source)})


def param_required(kind: Kind, source: str, *, plausible: tuple[float, float] | None = None,
                   why: str = "") -> Any:
    """A dataclass field without a default (the caller must give it) and its provenance."""
    return dataclasses.field(metadata={METADATA_KEY: Provenance(kind, source, plausible, why)})


def label(default: Any = dataclasses.MISSING) -> Any:
    """A descriptive text field (a name, a citation) that is not a parameter: the walk skips it
    (no default unless one is given)."""
    return dataclasses.field(default=default, metadata={LABEL_KEY: True})


def provenance_of(cls: type, name: str) -> Provenance | None:
    """The provenance of field ``name`` of dataclass ``cls`` (None if it has none)."""
    field = {f.name: f for f in dataclasses.fields(cls)}[name]
    return field.metadata.get(METADATA_KEY)


def _leaves(obj: Any, prefix: str):
    for field in dataclasses.fields(obj):
        if field.metadata.get(LABEL_KEY):
            continue
        value = getattr(obj, field.name)
        path = f"{prefix}{field.name}"
        if hasattr(value, "provenance_leaves"):   # e.g. the rig structure's modes, read from a file
            yield from value.provenance_leaves(path + ".")
        elif dataclasses.is_dataclass(value) and not isinstance(value, type):
            yield from _leaves(value, path + ".")
        else:
            yield path, value, field.metadata.get(METADATA_KEY)


def parameter_sources(obj: Any, overrides: Mapping[str, Provenance] | None = None) -> list[ParameterSource]:
    """Every leaf field under ``obj`` that has a provenance, in declaration order.

    ``overrides`` (dotted path -> Provenance) replaces the declared provenance of the fields a
    profile sets to other values (e.g. the paper profile's fitted constants); a path that is not a
    leaf raises ``KeyError`` (see :func:`unknown_override_paths`).
    """
    overrides = {} if overrides is None else dict(overrides)
    unknown = unknown_override_paths(obj, overrides)
    if unknown:
        raise KeyError(f"provenance overrides name no parameter field: {unknown}")
    rows = []
    for path, value, prov in _leaves(obj, ""):
        prov = overrides.get(path, prov)
        if prov is not None:
            rows.append(ParameterSource(path, value, prov.kind, prov.source, prov.plausible, prov.why,
                                        prov.scale))
    return rows


def unknown_override_paths(obj: Any, overrides: Mapping[str, Provenance]) -> list[str]:
    """The paths of ``overrides`` that are not leaf fields under ``obj``."""
    leaves = {path for path, _value, _prov in _leaves(obj, "")}
    return sorted(set(overrides) - leaves)


def missing_provenance(obj: Any) -> list[str]:
    """Dotted paths of the leaf fields under ``obj`` declared without a provenance."""
    return [path for path, _value, prov in _leaves(obj, "") if prov is None]

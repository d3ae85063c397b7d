"""Profile files: YAML overrides of model parameters, by dotted path, over a base profile.

A profile file makes the emulator match a particular rig (``tbm-rig calibrate thermal`` writes one
from a recorded probe history)::

    base: physical                     # the profile the overrides apply to: physical or paper
    provenance: fitted on runs/rig1/bag by tbm-rig calibrate thermal
    parameters:
      heat.heat_scale: {value: 1.21, uncertainty: 0.01, kind: chosen-to-match}
      thermal.hub_ambient_w_per_k: 2.03          # a plain number is a value without uncertainty
    fit: {...}                         # free-form record of how the values were obtained (kept, not read)

Paths are those of ``tbm-rig model --provenance`` (leaf fields of ``RigParameters``). Loading
validates every path and value against the model's own checks (``__post_init__``): an unknown
path, a value of the wrong type or out of range is a ``ProfileFileError`` naming the file, the path,
the value and what is allowed. Overrides go through ``dataclasses.replace``, so the dataclasses'
validation and field metadata (provenance) stay in force. ``uncertainty`` is 1 sigma, in the
parameter's unit; ``kind`` is a ``provenance.Kind`` (default ``assumed``).
"""

from __future__ import annotations

import dataclasses
import difflib
import enum
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

import yaml

from .errors import ModelInputError
from .parameters import RigParameters
from .profiles import Profile, profile_parameters
from .provenance import Kind, Provenance

__all__ = ["Override", "ProfileFile", "ProfileFileError", "apply_overrides", "check_profile_file", "leaf_value",
           "dump_profile_file", "leaf_paths", "load_profile_file", "parse_profile_file",
           "profile_file_parameters", "profile_file_sources", "write_profile_file"]

TOP_LEVEL_KEYS = ("base", "provenance", "parameters", "fit")
ENTRY_KEYS = ("value", "uncertainty", "kind", "source")


class ProfileFileError(ModelInputError):
    """A profile file that cannot be read or that names an invalid parameter or value."""


@dataclass(frozen=True)
class Override:
    """One parameter set by a profile file: its dotted path, value, 1-sigma uncertainty (None: not
    given) and provenance."""

    path: str
    value: Any
    uncertainty: float | None = None
    kind: Kind = Kind.ASSUMED
    source: str = ""


@dataclass(frozen=True)
class ProfileFile:
    base: Profile
    provenance: str
    overrides: tuple[Override, ...]
    fit: Mapping[str, Any] = field(default_factory=dict)
    path: Path | None = None

    def values(self) -> dict[str, Any]:
        return {o.path: o.value for o in self.overrides}


def leaf_paths(obj: Any, prefix: str = "") -> list[str]:
    """Dotted paths of every leaf field under the dataclass ``obj`` (nested dataclasses walked)."""
    paths = []
    for f in dataclasses.fields(obj):
        value = getattr(obj, f.name)
        if dataclasses.is_dataclass(value) and not isinstance(value, type):
            paths += leaf_paths(value, f"{prefix}{f.name}.")
        else:
            paths.append(f"{prefix}{f.name}")
    return paths


def leaf_value(obj: Any, path: str) -> Any:
    for name in path.split("."):
        obj = getattr(obj, name)
    return obj


def _coerce(path: str, current: Any, value: Any) -> Any:
    """``value`` in the type of the field's current value, or ProfileFileError."""
    if isinstance(current, enum.Enum):
        members = [m.name for m in type(current)]
        name = value.strip().upper().replace("-", "_").replace(" ", "_") if isinstance(value, str) else None
        if name in members:  # any case, '-' or ' ' for '_': adjusted-after-mounting
            return type(current)[name]
        raise ProfileFileError(f"{path} must be one of {members} (any case), got {value!r}")
    if isinstance(current, bool) or isinstance(value, bool):
        raise ProfileFileError(f"{path}: only numeric and named (enum) parameters can be set, got {value!r}")
    if isinstance(current, int):
        if isinstance(value, int) or (isinstance(value, float) and value.is_integer()):
            return int(value)
        raise ProfileFileError(f"{path} must be an integer, got {value!r}")
    if isinstance(current, float) or current is None:
        if isinstance(value, (int, float)) and math.isfinite(value):
            return float(value)
        raise ProfileFileError(f"{path} must be a finite number, got {value!r}")
    raise ProfileFileError(f"{path}: a {type(current).__name__} parameter cannot be set by a profile file")


def _replace(obj: Any, values: Mapping[str, Any]) -> Any:
    """``obj`` with the dotted-path ``values`` replaced, each nested dataclass rebuilt once."""
    direct = {k: v for k, v in values.items() if "." not in k}
    nested: dict[str, dict[str, Any]] = {}
    for key, value in values.items():
        if "." in key:
            head, rest = key.split(".", 1)
            nested.setdefault(head, {})[rest] = value
    for head, sub in nested.items():
        direct[head] = _replace(getattr(obj, head), sub)
    return dataclasses.replace(obj, **direct)


def _unknown_path_error(path: str, known: list[str]) -> ProfileFileError:
    close = difflib.get_close_matches(path, known, n=3, cutoff=0.6)
    hint = f"; did you mean {', '.join(close)}?" if close else ""
    return ProfileFileError(f"{path!r} names no model parameter{hint} (every path: tbm-rig model --provenance)")


def apply_overrides(params: RigParameters, values: Mapping[str, Any]) -> RigParameters:
    """``params`` with every dotted path of ``values`` set; ProfileFileError names the path, the value
    and what is allowed (the model's own range checks)."""
    known = leaf_paths(params)
    coerced = {}
    for path, value in values.items():
        if path not in known:
            raise _unknown_path_error(path, known)
        coerced[path] = _coerce(path, leaf_value(params, path), value)
        try:  # alone first, so that a range error names this path
            _replace(params, {path: coerced[path]})
        except ModelInputError as exc:
            raise ProfileFileError(f"{path} = {value!r} refused: {exc}") from None
    try:  # together: the checks across fields (e.g. a node left without any link)
        return _replace(params, coerced)
    except ModelInputError as exc:
        raise ProfileFileError(f"{', '.join(coerced)} refused together: {exc}") from None


def profile_file_parameters(profile_file: ProfileFile, base: RigParameters | None = None) -> RigParameters:
    """``base`` (default: the physical rig) with the file's base profile and then its overrides."""
    params = profile_parameters(profile_file.base, base)
    try:
        return apply_overrides(params, profile_file.values())
    except ProfileFileError as exc:
        raise ProfileFileError(f"{profile_file.path or 'profile file'}: {exc}") from None


def profile_file_sources(profile_file: ProfileFile) -> dict[str, Provenance]:
    """Path -> provenance of each overridden parameter (for ``provenance.parameter_sources``)."""
    return {o.path: Provenance(o.kind, o.source or profile_file.provenance) for o in profile_file.overrides}


def _override(path: Any, entry: Any) -> Override:
    if not isinstance(path, str):
        raise ProfileFileError(f"parameters: keys must be dotted parameter paths, got {path!r}")
    if not isinstance(entry, dict):
        return Override(path, entry)
    unknown = sorted(set(map(str, entry)) - set(ENTRY_KEYS))
    if unknown or "value" not in entry:
        raise ProfileFileError(f"parameters.{path} must be a number or a mapping with 'value' and optional "
                               f"{list(ENTRY_KEYS[1:])}, got keys {sorted(map(str, entry))}")
    sigma = entry.get("uncertainty")
    if sigma is not None and not (isinstance(sigma, (int, float)) and not isinstance(sigma, bool)
                                  and math.isfinite(sigma) and sigma >= 0.0):
        raise ProfileFileError(f"parameters.{path}.uncertainty must be a number >= 0 (1 sigma), got {sigma!r}")
    kinds = [k.value for k in Kind]
    kind = entry.get("kind", Kind.ASSUMED.value)
    if kind not in kinds:
        raise ProfileFileError(f"parameters.{path}.kind must be one of {kinds}, got {kind!r}")
    source = entry.get("source", "")
    if not isinstance(source, str):
        raise ProfileFileError(f"parameters.{path}.source must be a text, got {source!r}")
    return Override(path, entry["value"], None if sigma is None else float(sigma), Kind(kind), source)


def parse_profile_file(text: str, path: Path | None = None) -> ProfileFile:
    """A profile file from its YAML text, every path and value checked against the model."""
    name = str(path) if path is not None else "profile file"
    try:
        data = yaml.safe_load(text)
        if not isinstance(data, dict):
            raise ProfileFileError(f"must be a YAML mapping with keys {list(TOP_LEVEL_KEYS)}, got {data!r}")
        unknown = sorted(set(map(str, data)) - set(TOP_LEVEL_KEYS))
        if unknown:
            raise ProfileFileError(f"unknown keys {unknown}; allowed {list(TOP_LEVEL_KEYS)}")
        if "base" not in data:
            raise ProfileFileError(f"'base' missing: the profile the overrides apply to, one of "
                                   f"{[p.value for p in Profile]}")
        base = Profile.parse(data["base"])
        provenance = data.get("provenance")
        if not isinstance(provenance, str) or not provenance.strip():
            raise ProfileFileError(f"'provenance' must say where the values come from, got {provenance!r}")
        entries = data.get("parameters") or {}
        if not isinstance(entries, dict):
            raise ProfileFileError(f"'parameters' must map dotted paths to values, got {entries!r}")
        fit = data.get("fit") or {}
        if not isinstance(fit, dict):
            raise ProfileFileError(f"'fit' must be a mapping, got {fit!r}")
        profile = ProfileFile(base, provenance, tuple(_override(k, v) for k, v in entries.items()), fit, path)
        apply_overrides(profile_parameters(base), profile.values())
        return profile
    except yaml.YAMLError as exc:
        raise ProfileFileError(f"{name}: not valid YAML: {' '.join(str(exc).split())}") from None
    except ModelInputError as exc:
        raise ProfileFileError(f"{name}: {exc}") from None


def load_profile_file(path: Path | str) -> ProfileFile:
    """Read and check a profile file; ProfileFileError if it is unreadable or invalid."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ProfileFileError(f"cannot read profile file {path}: {exc}") from None
    return parse_profile_file(text, path)


def check_profile_file(path: str) -> None:
    """Raise ProfileFileError unless ``path`` is empty (no file) or a valid profile file."""
    if path:
        load_profile_file(path)


def _plain(value: Any) -> Any:
    if isinstance(value, enum.Enum):
        return value.name
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if hasattr(value, "item"):  # numpy scalars
        return value.item()
    return value


def dump_profile_file(profile_file: ProfileFile) -> str:
    """The YAML text of ``profile_file`` (``parse_profile_file`` reads it back)."""
    entries = {}
    for o in profile_file.overrides:
        entry: dict[str, Any] = {"value": _plain(o.value)}
        if o.uncertainty is not None:
            entry["uncertainty"] = float(o.uncertainty)
        entry["kind"] = o.kind.value
        if o.source:
            entry["source"] = o.source
        entries[o.path] = entry
    data = {"base": profile_file.base.value, "provenance": profile_file.provenance, "parameters": entries}
    if profile_file.fit:
        data["fit"] = _plain(dict(profile_file.fit))
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=100)


def write_profile_file(profile_file: ProfileFile, path: Path | str) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(dump_profile_file(profile_file), encoding="utf-8")
    return path

"""What made a bag: the package's version and a stable hash of the simulator's model parameters.

The hash is the sha256 of a canonical JSON text (keys sorted, no spaces, floats as Python's
shortest round-trip repr, enums by value) of the simulator's resolved `RigParameters` (its profile
or profile file applied, its structure file if any) and its vibration model (`dynamics` or
`excitation`): every number the simulated signals follow. Left out, so that a replay of the same
model gives the same hash:

- ``seed`` and ``sample_rate_hz``: run settings the replay chooses itself (its own chipping seed,
  the accelerometers' rate; `analysis.replay.run_parameters`);
- descriptive text (fields marked `provenance.label`: names, citations) and fields that equality
  ignores (``compare=False``: a mode's provenance), which change no number.

The operating history (PLC states, initial and ambient temperature) is the bag's, not the
model's. A change of the model's code that leaves every parameter alone keeps the hash: the
version beside it (`VERSION_KEY`) is the package's, from its installed metadata (pyproject.toml).
Both go into the bag's custom data (`MODEL_HASH_KEY`, `VERSION_KEY`).
"""

from __future__ import annotations

import dataclasses
import enum
import hashlib
import importlib.metadata
import json
from typing import Any

from .errors import ModelInputError
from .parameters import RigParameters
from .profile_file import load_profile_file, profile_file_parameters
from .profiles import profile_parameters
from .provenance import LABEL_KEY
from .structure import load_structure_file

__all__ = ["DISTRIBUTION", "MODEL_HASH_KEY", "RUN_SETTINGS", "VERSION_KEY", "VIBRATION_MODELS",
           "canonical_json", "model_hash", "package_version", "recorded_model", "simulator_parameters"]

DISTRIBUTION = "tbm-rig-ros"  # pyproject.toml [project] name
VERSION_KEY = "tbm-rig-ros.version"
MODEL_HASH_KEY = "model.parameters_sha256"
RUN_SETTINGS = ("seed", "sample_rate_hz")
VIBRATION_MODELS = ("dynamics", "excitation")  # the simulator's `vibration_model` parameter


def package_version() -> str:
    """The installed package's version (pyproject.toml's), 'unknown' if it is not installed."""
    try:
        return importlib.metadata.version(DISTRIBUTION)
    except importlib.metadata.PackageNotFoundError:
        return "unknown"


def _plain(value: Any) -> Any:
    """`value` as JSON data: dataclasses as {field: value} without labels and compare=False fields."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        return {f.name: _plain(getattr(value, f.name)) for f in dataclasses.fields(value)
                if f.compare and not f.metadata.get(LABEL_KEY)}
    if isinstance(value, enum.Enum):
        return _plain(value.value)
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {str(k): _plain(v) for k, v in value.items()}
    if hasattr(value, "tolist"):                     # numpy scalars and arrays
        return _plain(value.tolist())
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    raise ModelInputError(f"model parameter of type {type(value).__name__} has no canonical form: {value!r}")


def canonical_json(params: RigParameters, vibration_model: str) -> str:
    """The text `model_hash` hashes: the parameters without `RUN_SETTINGS`, and the vibration model."""
    if vibration_model not in VIBRATION_MODELS:
        raise ModelInputError(f"vibration_model must be one of {list(VIBRATION_MODELS)}, got {vibration_model!r}")
    fields = {k: v for k, v in _plain(params).items() if k not in RUN_SETTINGS}
    return json.dumps({"parameters": fields, "vibration_model": vibration_model}, sort_keys=True,
                      separators=(",", ":"), ensure_ascii=True, allow_nan=False)


def model_hash(params: RigParameters, vibration_model: str) -> str:
    """sha256 (64 hex digits) of `canonical_json`."""
    return hashlib.sha256(canonical_json(params, vibration_model).encode("ascii")).hexdigest()


def simulator_parameters(profile: str, profile_file: str = "", structure_file: str = "",
                         base: RigParameters | None = None) -> RigParameters:
    """The simulator's model from its parameters (`nodes.bearing_sim`): `profile_file` (if not '')
    in place of `profile`, then `structure_file`'s modes (if not '')."""
    base = RigParameters() if base is None else base
    params = profile_file_parameters(load_profile_file(profile_file), base) if profile_file \
        else profile_parameters(profile, base)
    return dataclasses.replace(params, structure=load_structure_file(structure_file)) if structure_file else params


def recorded_model(params: RigParameters, vibration_model: str) -> dict[str, str]:
    """The bag's custom data saying what made it: {VERSION_KEY: version, MODEL_HASH_KEY: hash}."""
    return {VERSION_KEY: package_version(), MODEL_HASH_KEY: model_hash(params, vibration_model)}

"""The rig's structure as the accelerometers see it: a modal model read from a YAML file.

Each mode i (in contact with the rock: operating modes, as an output-only identification from a
record gives them) is a single-DOF oscillator in its modal coordinate q_i::

    q_i'' + 2 zeta_i omega_i q_i' + omega_i^2 q_i = (load_x_i dF_x + load_y_i dF_y) / m_i

driven by the force fluctuation at the cutter (dF_x along the load, the rock's normal force; dF_y
along the rolling direction, the rolling force). The sensors read

    seat X = sum_i seat_x_i q_i'',      disc Y = sum_i disc_y_i q_i''

``load_*`` and the sensor coefficients are the mode shape at the load point and at the two
sensors (unitless, the shape normalised to the modal mass): they carry the X/Y coupling. Roles:
``rig`` (cutterhead, frame, thrust cylinder: 10-30 Hz) or ``local`` (cutter seat, disc).

A mode with ``stiffness_from: rock_contact`` has the rock contact as its spring: at each operating
point its frequency is sqrt(k_rock(F) / m) / 2 pi, k_rock(F) the CSM slope dFn/dp at the load F
(``csm.rock_tangent``; the structure's consumers pass it: ``RigStructure.at_rock_stiffness``,
``vibration.StructureFilter.retune``). It falls with the load (p ~ Fn^3): the packaged cutterhead
mode is at 37 / 15 / 9 Hz at 2 / 5 / 8 kN under the 6.5-inch disc. Its ``natural_frequency_hz`` is
the frequency where no rock stiffness is given (out of contact; modal matching without a load).

``bearing_path_factor`` scales the blocked force with which the bearing's geometric errors
(raceway waviness, roller scatter, varying compliance) load the structure: factor x k_c x error,
k_c the rock contact in series with the pair (``model.periodic``, ``dynamics.drive``). The
physical profile's factor is 1; the paper profile fits it on Fig. 17b
(``model.paper_profile``, fitted by ``paper.profile_fit``).

The file (``model/data/rig_structure.yaml`` is the default)::

    provenance: what the whole file is (assumed data, identified from a bag, ...)
    bearing_path_factor: 1.0                 # optional
    modes:
      - name: cutterhead_frame_x
        role: rig                              # rig or local
        kind: assumed                          # provenance of this mode's numbers (provenance.Kind)
        source: why these numbers
        natural_frequency_hz: 18.0             # a number, or {value, kind, source} for its own provenance
        stiffness_from: rock_contact           # optional: the rock contact is the mode's spring
        damping_ratio: 0.05
        modal_mass_kg: 400.0
        load_x: 1.0
        load_y: 0.1
        seat_x: 1.0
        disc_y: 0.15

Loading checks every value: a bad file is a ``StructureFileError`` naming file, mode, field,
value and what is allowed.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any, Iterator, Mapping

import yaml

from .errors import ModelInputError, require_in_range
from .provenance import Kind, Provenance, label, param, param_required, provenance_of

__all__ = ["DEFAULT_STRUCTURE_FILE", "MODE_FIELDS", "OPTIONAL_MODE_FIELDS", "ROCK_CONTACT", "RigMode", "RigStructure",
           "ROLES", "STIFFNESS_SOURCES", "StructureFileError",
           "default_structure", "dump_structure", "load_structure_file", "parse_structure",
           "write_structure_file"]

DEFAULT_STRUCTURE_FILE = Path(__file__).resolve().parent / "data" / "rig_structure.yaml"
ROLES = ("rig", "local")
NUMBER_FIELDS = {  # field -> (low, high)
    "natural_frequency_hz": (0.5, 10000.0),
    "damping_ratio": (1e-4, 0.9),
    "modal_mass_kg": (0.01, 1e6),
    "load_x": (-10.0, 10.0),
    "load_y": (-10.0, 10.0),
    "seat_x": (-10.0, 10.0),
    "disc_y": (-10.0, 10.0),
}
MODE_FIELDS = ("name", "role", "kind", "source", *NUMBER_FIELDS)
OPTIONAL_MODE_FIELDS = ("stiffness_from", "plausible", "why")
ROCK_CONTACT = "rock_contact"
STIFFNESS_SOURCES = ("", ROCK_CONTACT)
"""Where a mode's stiffness comes from: '' its own natural frequency, or the rock contact's slope."""
TOP_LEVEL_KEYS = ("provenance", "bearing_path_factor", "modes")
FACTOR_RANGE = (1e-3, 1e5)


class StructureFileError(ModelInputError):
    """A structure file that cannot be read or holds an invalid mode or value."""


@dataclass(frozen=True)
class RigMode:
    """One mode of the rig structure; ``provenance`` maps each number's field to where it comes from."""

    name: str
    role: str
    natural_frequency_hz: float
    damping_ratio: float
    modal_mass_kg: float
    load_x: float
    load_y: float
    seat_x: float
    disc_y: float
    provenance: Mapping[str, Provenance] = field(default_factory=dict, compare=False, hash=False)
    stiffness_from: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip():
            raise ModelInputError(f"mode name must be a non-empty text, got {self.name!r}")
        if self.role not in ROLES:
            raise ModelInputError(f"mode {self.name!r}: role must be one of {list(ROLES)}, got {self.role!r}")
        if self.stiffness_from not in STIFFNESS_SOURCES:
            raise ModelInputError(f"mode {self.name!r}: stiffness_from must be one of {list(STIFFNESS_SOURCES)}, "
                                  f"got {self.stiffness_from!r}")
        for name, (low, high) in NUMBER_FIELDS.items():
            require_in_range(f"mode {self.name!r}: {name}", getattr(self, name), low, high)

    @property
    def omega_rad_per_s(self) -> float:
        return 2.0 * math.pi * self.natural_frequency_hz

    @property
    def follows_rock_contact(self) -> bool:
        return self.stiffness_from == ROCK_CONTACT

    def at_rock_stiffness(self, rock_n_per_m: float) -> RigMode:
        """This mode on a rock contact of slope ``rock_n_per_m`` (N/m): sqrt(k / m) / 2 pi if it follows
        the rock contact and the rock carries the cutter (k > 0), held within the allowed frequencies;
        otherwise itself."""
        if not self.follows_rock_contact or not rock_n_per_m > 0.0:
            return self
        low, high = NUMBER_FIELDS["natural_frequency_hz"]
        hz = min(max(math.sqrt(rock_n_per_m / self.modal_mass_kg) / (2.0 * math.pi), low), high)
        prov = Provenance(Kind.ASSUMED, f"sqrt(k_rock / m) / 2 pi: the rock contact's CSM slope {rock_n_per_m:.4g} N/m "
                          f"on the modal mass {self.modal_mass_kg:g} kg (stiffness_from: rock_contact)")
        return dataclasses.replace(self, natural_frequency_hz=hz,
                                   provenance={**self.provenance, "natural_frequency_hz": prov})


@dataclass(frozen=True)
class RigStructure:
    """The rig's modes and the one factor on the blocked force of the bearing's geometric errors."""

    modes: tuple[RigMode, ...] = param_required(Kind.ASSUMED, "each mode carries its own provenance")
    bearing_path_factor: float = param(1.0, Kind.CHOICE, "1: the bearing's errors act through the rock "
                                       "contact in series with the pair, unscaled (physical profile)")
    provenance: str = label("")

    def __post_init__(self) -> None:
        if not isinstance(self.modes, tuple) or not self.modes or \
                not all(isinstance(m, RigMode) for m in self.modes):
            raise ModelInputError(f"modes must be a non-empty tuple of RigMode, got {self.modes!r}")
        names = [m.name for m in self.modes]
        if len(set(names)) != len(names):
            raise ModelInputError(f"mode names must be unique, got {names}")
        require_in_range("bearing_path_factor", self.bearing_path_factor, *FACTOR_RANGE)

    @property
    def follows_rock_contact(self) -> bool:
        """Whether any mode has the rock contact as its spring (its frequency follows the load)."""
        return any(m.follows_rock_contact for m in self.modes)

    def at_rock_stiffness(self, rock_n_per_m: float) -> RigStructure:
        """The structure at one operating point: the rock-contact modes at sqrt(k_rock / m) / 2 pi."""
        if not self.follows_rock_contact:
            return self
        return dataclasses.replace(self, modes=tuple(m.at_rock_stiffness(rock_n_per_m) for m in self.modes))

    def mode(self, name: str) -> RigMode:
        for m in self.modes:
            if m.name == name:
                return m
        raise ModelInputError(f"no mode named {name!r}; the structure has {[m.name for m in self.modes]}")

    def provenance_leaves(self, prefix: str) -> Iterator[tuple[str, Any, Provenance | None]]:
        """(path, value, provenance) of the factor and of every mode's numbers (``provenance`` walks it)."""
        factor = provenance_of(RigStructure, "bearing_path_factor")
        yield f"{prefix}bearing_path_factor", self.bearing_path_factor, factor
        for m in self.modes:
            for name in NUMBER_FIELDS:
                yield f"{prefix}modes.{m.name}.{name}", getattr(m, name), m.provenance.get(name)


def _fail(where: str, message: str) -> StructureFileError:
    return StructureFileError(f"{where}: {message}")


def _kind(where: str, value: Any) -> Kind:
    try:
        return Kind(value)
    except ValueError:
        raise _fail(where, f"kind {value!r} refused: allowed {[k.value for k in Kind]}") from None


def _number(where: str, name: str, raw: Any, default: Provenance) -> tuple[float, Provenance]:
    prov = default
    if isinstance(raw, Mapping):
        unknown = set(raw) - {"value", "kind", "source"}
        if unknown or "value" not in raw:
            raise _fail(where, f"{name} must be a number or {{value, kind, source}}, got {dict(raw)!r}")
        prov = Provenance(_kind(f"{where}: {name}", raw.get("kind", default.kind.value)),
                          str(raw.get("source", default.source)))
        raw = raw["value"]
    if isinstance(raw, bool) or not isinstance(raw, (int, float)):
        raise _fail(where, f"{name} must be a number, got {raw!r}")
    low, high = NUMBER_FIELDS[name]
    if not (math.isfinite(raw) and low <= raw <= high):
        raise _fail(where, f"{name}={raw!r} refused: allowed {low:g}-{high:g}")
    return float(raw), prov


def _ranges(where: str, raw: Mapping) -> dict[str, tuple[float, float]]:
    """The mode's optional ``plausible`` ranges (field -> [low, high], the value inside), with its ``why``."""
    given = raw.get("plausible", {})
    if not isinstance(given, Mapping) or set(given) - set(NUMBER_FIELDS):
        raise _fail(where, f"plausible must map some of {list(NUMBER_FIELDS)} to [low, high], got {given!r}")
    if given and not str(raw.get("why", "")).strip():
        raise _fail(where, "plausible ranges need a why: the reason for their bounds")
    ranges = {}
    for name, pair in given.items():
        ok = isinstance(pair, (list, tuple)) and len(pair) == 2 and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in pair)
        value = raw[name]["value"] if isinstance(raw.get(name), Mapping) else raw.get(name)
        if not ok or not pair[0] <= value <= pair[1]:
            raise _fail(where, f"plausible {name}={pair!r} refused: allowed [low, high] around its value {value!r}")
        ranges[name] = (float(pair[0]), float(pair[1]))
    return ranges


def _mode(where: str, raw: Any) -> RigMode:
    if not isinstance(raw, Mapping):
        raise _fail(where, f"a mode must be a mapping of {list(MODE_FIELDS)}, got {raw!r}")
    unknown = sorted(set(raw) - set(MODE_FIELDS) - set(OPTIONAL_MODE_FIELDS))
    missing = [f for f in MODE_FIELDS if f not in raw]
    if unknown or missing:
        raise _fail(where, f"unknown fields {unknown}, missing fields {missing}; allowed {list(MODE_FIELDS)}, "
                    f"optional {list(OPTIONAL_MODE_FIELDS)}")
    where = f"{where} ({raw['name']!r})"
    source = str(raw["source"]).strip()
    if not source:
        raise _fail(where, "source must say where the mode's numbers come from")
    default = Provenance(_kind(where, raw["kind"]), source)
    if raw["role"] not in ROLES:
        raise _fail(where, f"role {raw['role']!r} refused: allowed {list(ROLES)}")
    stiffness_from = raw.get("stiffness_from", "")
    if stiffness_from not in STIFFNESS_SOURCES:
        raise _fail(where, f"stiffness_from {stiffness_from!r} refused: allowed {list(STIFFNESS_SOURCES)}")
    values, provenance = {}, {}
    for name in NUMBER_FIELDS:
        values[name], provenance[name] = _number(where, name, raw[name], default)
    for name, pair in _ranges(where, raw).items():
        provenance[name] = dataclasses.replace(provenance[name], plausible=pair, why=str(raw["why"]).strip())
    return RigMode(str(raw["name"]), str(raw["role"]), provenance=provenance, stiffness_from=stiffness_from,
                   **values)


def parse_structure(data: Any, where: str = "structure") -> RigStructure:
    """A structure from the parsed YAML mapping (see the module docstring)."""
    if not isinstance(data, Mapping) or "modes" not in data:
        raise _fail(where, "must be a mapping with 'modes' (and optional 'provenance', 'bearing_path_factor')")
    unknown = sorted(set(data) - set(TOP_LEVEL_KEYS))
    if unknown:
        raise _fail(where, f"unknown top-level keys {unknown}")
    raw_modes = data["modes"]
    if not isinstance(raw_modes, list) or not raw_modes:
        raise _fail(where, f"'modes' must be a non-empty list, got {raw_modes!r}")
    modes = tuple(_mode(f"{where}: modes[{i}]", m) for i, m in enumerate(raw_modes))
    factor = data.get("bearing_path_factor", 1.0)
    low, high = FACTOR_RANGE
    if isinstance(factor, bool) or not isinstance(factor, (int, float)) or not low <= factor <= high:
        raise _fail(where, f"bearing_path_factor={factor!r} refused: allowed {low:g}-{high:g}")
    try:
        return RigStructure(modes, float(factor), str(data.get("provenance", "")))
    except ModelInputError as exc:
        raise _fail(where, str(exc)) from None


def load_structure_file(path: str | Path) -> RigStructure:
    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, yaml.YAMLError) as exc:
        raise StructureFileError(f"{path}: cannot read the structure file: {exc}") from None
    return parse_structure(data, str(path))


def dump_structure(structure: RigStructure, provenance: str | None = None) -> dict[str, Any]:
    """The YAML mapping of a structure (every number with its own provenance)."""
    modes = []
    for m in structure.modes:
        entry: dict[str, Any] = {"name": m.name, "role": m.role}
        first = next(iter(m.provenance.values()), Provenance(Kind.ASSUMED, "not stated"))
        entry["kind"], entry["source"] = first.kind.value, first.source
        for name in NUMBER_FIELDS:
            prov = m.provenance.get(name, first)
            value = float(getattr(m, name))
            same = (prov.kind, prov.source) == (first.kind, first.source)
            entry[name] = value if same else {"value": value, "kind": prov.kind.value, "source": prov.source}
        if m.stiffness_from:
            entry["stiffness_from"] = m.stiffness_from
        ranged = {n: p for n, p in m.provenance.items() if p.plausible is not None}
        if ranged:
            entry["plausible"] = {n: list(p.plausible) for n, p in ranged.items()}   # type: ignore[arg-type]
            entry["why"] = next(iter(ranged.values())).why
        modes.append(entry)
    return {"provenance": structure.provenance if provenance is None else provenance,
            "bearing_path_factor": float(structure.bearing_path_factor), "modes": modes}


def write_structure_file(structure: RigStructure, path: str | Path, provenance: str | None = None) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(dump_structure(structure, provenance), sort_keys=False, allow_unicode=True),
                    encoding="utf-8")
    return path


@lru_cache(maxsize=1)
def default_structure() -> RigStructure:
    """The packaged structure (assumed modal data, labelled so), read once, on first use."""
    return load_structure_file(DEFAULT_STRUCTURE_FILE)

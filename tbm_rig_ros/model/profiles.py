"""Model profiles: standard physics, and the `paper` profile with its fitted constants.

| profile    | what it is                                                                      |
|------------|---------------------------------------------------------------------------------|
| `physical` | textbook values (Palmgren, Lamé, SKF friction, CSM rock, estimated heat paths);  |
|            | a few were chosen by looking at the paper (conductances: Fig. 9; rock heat      |
|            | fraction: Fig. 10), each labelled so (``tbm-rig model --provenance``)           |
| `paper`    | physical + the constants of ``paper_profile``, each with what it was fitted on  |

Each profile's parameters carry their provenance: the declared one, except where a profile sets a
field to another value (``profile_sources_overrides``).
"""

from __future__ import annotations

import enum
from types import MappingProxyType
from typing import Mapping

from .errors import ModelInputError
from .paper_profile import PAPER_PROFILE_SOURCES, paper_parameters
from .parameters import RigParameters
from .provenance import ParameterSource, Provenance, parameter_sources

__all__ = ["Profile", "profile_parameter_sources", "profile_parameters", "profile_sources_overrides"]


class Profile(enum.Enum):
    PHYSICAL = "physical"
    PAPER = "paper"

    @classmethod
    def parse(cls, name: str | "Profile") -> "Profile":
        if isinstance(name, Profile):
            return name
        try:
            return cls(name)
        except ValueError:
            raise ModelInputError(f"profile must be one of {[p.value for p in cls]}, got {name!r}") from None


def profile_parameters(profile: Profile | str, base: RigParameters | None = None) -> RigParameters:
    """`base` (default: the physical rig) with the profile's constants applied."""
    base = RigParameters() if base is None else base
    return base if Profile.parse(profile) is Profile.PHYSICAL else paper_parameters(base)


def profile_sources_overrides(profile: Profile | str) -> Mapping[str, Provenance]:
    """The provenance overrides of ``profile`` (none for the physical profile)."""
    return PAPER_PROFILE_SOURCES if Profile.parse(profile) is Profile.PAPER else MappingProxyType({})


def profile_parameter_sources(profile: Profile | str, base: RigParameters | None = None) -> list[ParameterSource]:
    """Every parameter of ``profile`` (applied to ``base``) with its value and provenance."""
    return parameter_sources(profile_parameters(profile, base), profile_sources_overrides(profile))

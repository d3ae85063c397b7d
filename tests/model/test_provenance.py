"""Every model parameter says where it comes from (issue 12, "Honest labels")."""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass, field

import pytest

from tbm_rig_ros.model import RigParameters, profile_parameters
from tbm_rig_ros.model.paper_profile import PAPER_PROFILE_SOURCES
from tbm_rig_ros.model.profiles import profile_parameter_sources
from tbm_rig_ros.model.provenance import (
    Kind,
    Provenance,
    label,
    missing_provenance,
    param,
    param_required,
    parameter_sources,
)

FIGURE_OR_SECTION = re.compile(r"\b(Fig|Figs|Sec|Table|Tab)\b\.?\s*\d")


@dataclass(frozen=True)
class _Inner:
    a_m: float = param(1.0, Kind.TEXTBOOK, "a handbook")
    b_m: float = 2.0


@dataclass(frozen=True)
class _Outer:
    c_m: float = param_required(Kind.ASSUMED, "a guess")
    name: str = label("not a parameter")
    inner: _Inner = field(default_factory=_Inner)


def _leaf_values(obj: object, prefix: str = "") -> dict[str, object]:
    """Every leaf field under ``obj`` by dotted path (annotated or not; an independent walk)."""
    values: dict[str, object] = {}
    for f in dataclasses.fields(obj):  # type: ignore[arg-type]
        value = getattr(obj, f.name)
        if dataclasses.is_dataclass(value):
            values.update(_leaf_values(value, f"{prefix}{f.name}."))
        else:
            values[f"{prefix}{f.name}"] = value
    return values


def test_the_walk_finds_unannotated_fields_and_skips_labels() -> None:
    obj = _Outer(3.0)
    assert missing_provenance(obj) == ["inner.b_m"]
    rows = parameter_sources(obj)
    assert [(r.path, r.value, r.kind, r.source) for r in rows] == [
        ("c_m", 3.0, Kind.ASSUMED, "a guess"), ("inner.a_m", 1.0, Kind.TEXTBOOK, "a handbook")]


def test_overrides_replace_the_declared_provenance_and_must_name_a_field() -> None:
    fitted = Provenance(Kind.CHOSEN_TO_MATCH, "fitted on Fig. 1")
    rows = {r.path: r for r in parameter_sources(_Outer(3.0), {"inner.a_m": fitted})}
    assert (rows["inner.a_m"].kind, rows["inner.a_m"].source) == (Kind.CHOSEN_TO_MATCH, "fitted on Fig. 1")
    with pytest.raises(KeyError, match="inner.typo"):
        parameter_sources(_Outer(3.0), {"inner.typo": fitted})
    with pytest.raises(KeyError, match="name"):
        parameter_sources(_Outer(3.0), {"name": fitted})   # a label is not a parameter


@pytest.mark.parametrize("source", ["", "   ", "\t\n"])
def test_provenance_rejects_an_empty_source(source: str) -> None:
    with pytest.raises(ValueError, match="source"):
        Provenance(Kind.ASSUMED, source)
    with pytest.raises(ValueError, match="source"):
        param(1.0, Kind.ASSUMED, source)


def test_provenance_rejects_a_kind_that_is_not_a_kind() -> None:
    with pytest.raises(TypeError, match="Kind"):
        Provenance("assumed", "a guess")  # type: ignore[arg-type]


def test_every_parameter_of_the_physical_rig_has_a_provenance() -> None:
    assert missing_provenance(RigParameters()) == []


def test_every_parameter_of_the_paper_profile_has_a_provenance() -> None:
    assert missing_provenance(profile_parameters("paper")) == []


def test_the_paper_profile_overrides_name_exactly_the_fields_it_changes() -> None:
    physical, paper = _leaf_values(RigParameters()), _leaf_values(profile_parameters("paper"))
    changed = {path for path in physical if physical[path] != paper[path]}
    assert changed == set(PAPER_PROFILE_SOURCES)
    sources = {r.path: r for r in profile_parameter_sources("paper")}
    assert all(sources[path].kind is Kind.CHOSEN_TO_MATCH for path in changed)


@pytest.mark.parametrize("profile", ["physical", "paper"])
def test_chosen_to_match_sources_name_the_figure_or_section(profile: str) -> None:
    chosen = [r for r in profile_parameter_sources(profile) if r.kind is Kind.CHOSEN_TO_MATCH]
    vague = [(r.path, r.source) for r in chosen if not FIGURE_OR_SECTION.search(r.source)]
    assert vague == []


def test_the_figure_pattern_needs_a_number() -> None:
    assert FIGURE_OR_SECTION.search("fitted on Fig. 5 by paper/profile_fit.py")
    assert FIGURE_OR_SECTION.search("Table 1: d = 30 mm") and FIGURE_OR_SECTION.search("Sec. 4")
    assert not FIGURE_OR_SECTION.search("chosen to match the paper") and not FIGURE_OR_SECTION.search("Figure")


def test_known_parameters_carry_the_paper_table_they_come_from() -> None:
    rows = {r.path: r for r in profile_parameter_sources("physical")}
    # Table 1: d = 30 mm; Table 2: mounting radius 95-135 mm (the model takes the middle, 115 mm).
    assert (rows["geometry.bore_m"].value, rows["geometry.bore_m"].kind) == (0.030, Kind.MEASURED_IN_PAPER)
    assert "Table 1" in rows["geometry.bore_m"].source
    assert rows["mounting_radius_m"].kind is Kind.MEASURED_IN_PAPER and "Table 2" in rows["mounting_radius_m"].source
    assert rows["geometry.roller_count"].kind is Kind.ASSUMED  # the paper does not give it
    assert rows["material.youngs_modulus_pa"].kind is Kind.TEXTBOOK
    assert "geometry.source" not in rows and "material.name" not in rows
    assert rows["structure.modes.cutter_seat_x.natural_frequency_hz"].value == 180.0
    assert rows["structure.modes.cutter_disc_y.natural_frequency_hz"].value == 320.0
    assert rows["structure.modes.cutterhead_frame_x.modal_mass_kg"].kind is Kind.ASSUMED

"""Spelling rules for the names a graph file holds (ROS node names, namespaces, modules, ...)."""
from __future__ import annotations

import re
from typing import Any

_TOKEN = r"[A-Za-z_][A-Za-z0-9_]*"
_RULES = {
    "node": (re.compile(rf"{_TOKEN}\Z"), "letters, digits and '_', not starting with a digit"),
    "namespace": (re.compile(rf"(/{_TOKEN})+\Z"), "'/'-separated tokens of letters, digits, '_'"),
    "module": (re.compile(rf"{_TOKEN}(\.{_TOKEN})*\Z"), "a dotted Python module name"),
    "parameter": (re.compile(r"[A-Za-z_][A-Za-z0-9_./-]*\Z"), "letters, digits and '_./-'"),
    "group": (re.compile(rf"{_TOKEN}(/{_TOKEN})*\Z"), "'/'-separated tokens of letters, digits, '_'"),
    "env": (re.compile(rf"{_TOKEN}\Z"), "letters, digits and '_', not starting with a digit"),
}


def check_name(value: Any, kind: str) -> str | None:
    """``None`` if ``value`` is a valid ``kind`` name, else the reason it is not."""
    if not isinstance(value, str):
        return f"expected a string, got {type(value).__name__}"
    pattern, rule = _RULES[kind]
    if not pattern.match(value):
        return f"{value!r} is not a valid {kind} name ({rule})"
    return None

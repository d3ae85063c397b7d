"""A cache of model-only results in the user's cache directory, keyed by what they depend on.

A result (JSON data) is stored under the sha256 of its key: the parameters' hash, the design, and
``code_hash`` (the model's and the paper package's source), so a changed model or code never
reads an old result. The directory is ``$TBM_RIG_CACHE_DIR``, else ``$XDG_CACHE_HOME/tbm-rig``,
else ``~/.cache/tbm-rig``. A file that cannot be read is a miss (and is replaced); a result is
written to a temporary file and renamed, so a signal at any line leaves the old file or the new.
"""

from __future__ import annotations

import hashlib
import json
import os
from functools import lru_cache
from pathlib import Path
from typing import Any

__all__ = ["CACHE_ENV", "cache_dir", "code_hash", "digest", "load", "store"]

CACHE_ENV = "TBM_RIG_CACHE_DIR"
_PACKAGE = Path(__file__).resolve().parents[1]
CODE_DIRS = ("model", "paper", "analysis")


def cache_dir() -> Path:
    if os.environ.get(CACHE_ENV):
        return Path(os.environ[CACHE_ENV])
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "tbm-rig"


@lru_cache(maxsize=1)
def code_hash() -> str:
    """sha256 of the source of ``CODE_DIRS`` (file names and contents, sorted)."""
    h = hashlib.sha256()
    for sub in CODE_DIRS:
        for path in sorted((_PACKAGE / sub).rglob("*")):
            if path.suffix in (".py", ".yaml") and "__pycache__" not in path.parts:
                h.update(str(path.relative_to(_PACKAGE)).encode())
                h.update(path.read_bytes())
    return h.hexdigest()


def digest(key: dict[str, Any]) -> str:
    return hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()


def _path(key: dict[str, Any]) -> Path:
    return cache_dir() / f"{key.get('kind', 'result')}-{digest(key)[:32]}.json"


def load(key: dict[str, Any]) -> dict[str, Any] | None:
    """The stored result for ``key``, or None (none stored, or unreadable)."""
    try:
        data = json.loads(_path(key).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    return data.get("result") if isinstance(data, dict) and data.get("key") == key else None


def store(key: dict[str, Any], result: dict[str, Any]) -> Path:
    path = _path(key)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".{os.getpid()}.tmp")
    tmp.write_text(json.dumps({"key": key, "result": result}), encoding="utf-8")
    os.replace(tmp, path)
    return path

"""A cache of model-only results in the user's cache directory, keyed by what they depend on.

A result (JSON data) is stored under the sha256 of its key: what the caller names (the parameters'
hash, the design or the cases), and, added here to every key, ``code_hash`` (the model's, the
analysis's and the paper package's source) and the installed package's version
(``model.fingerprint.package_version``), so a changed model, code or release never reads an old result. The directory is
``$TBM_RIG_CACHE_DIR``, else ``$XDG_CACHE_HOME/tbm-rig``, else ``~/.cache/tbm-rig``. A file that
cannot be read is a miss (and is replaced); a result is written to a temporary file and renamed, so
a signal at any line leaves the old file or the new.

`cached` is the one way a report section uses it: the section's value read back, or computed now
(and stored), with a `CacheStatus` that the report prints; a value computed now is handed back
through the same JSON as a stored one, so a cold and a warm report render the very same numbers.
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any, Callable, TypeVar

from tbm_rig_ros.model.fingerprint import package_version

__all__ = ["CACHE_ENV", "CacheStatus", "cache_dir", "cached", "code_hash", "digest", "load", "path_of", "store"]

CACHE_ENV = "TBM_RIG_CACHE_DIR"
VERSION_KEY = "package_version"
CODE_KEY = "code"
_PACKAGE = Path(__file__).resolve().parents[1]
CODE_DIRS = ("model", "paper", "analysis")
T = TypeVar("T")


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


def _full(key: dict[str, Any]) -> dict[str, Any]:
    """The key as stored: the caller's with the source hash and the package version."""
    return {**key, CODE_KEY: code_hash(), VERSION_KEY: package_version()}


def digest(key: dict[str, Any]) -> str:
    """The sha256 a result of ``key`` is stored under (the source hash and package version included)."""
    return hashlib.sha256(json.dumps(_full(key), sort_keys=True).encode()).hexdigest()


def path_of(key: dict[str, Any]) -> Path:
    """The file a result of ``key`` is (or would be) stored in."""
    return cache_dir() / f"{key.get('kind', 'result')}-{digest(key)[:32]}.json"


def load(key: dict[str, Any]) -> dict[str, Any] | None:
    """The stored result for ``key``, or None (none stored, or unreadable)."""
    try:
        data = json.loads(path_of(key).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    hit = data.get("result") if isinstance(data, dict) and data.get("key") == _full(key) else None
    return hit if isinstance(hit, dict) else None


def store(key: dict[str, Any], result: dict[str, Any]) -> Path:
    path = path_of(key)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".{os.getpid()}.tmp")
    tmp.write_text(json.dumps({"key": _full(key), "result": result}), encoding="utf-8")
    os.replace(tmp, path)
    return path


@dataclass(frozen=True)
class CacheStatus:
    """How one cached section came into the report: read from the cache or computed now."""

    section: str
    cached: bool
    path: Path | None       # the cache file read or written; None: the cache was off (--no-cache)
    key: str                # the key's sha256
    seconds: float          # to read it, or to compute it

    def text(self) -> str:
        key = f"key {self.key[:12]}…"
        if self.cached and self.path is not None:
            return f"{self.section}: cached result from {self.path.parent} ({key})"
        if self.path is None:
            return f"{self.section}: computed now in {self.seconds:.1f} s (cache off: --no-cache; {key})"
        return f"{self.section}: computed now in {self.seconds:.1f} s (stored in {self.path.parent}, {key})"


def cached(section: str, key: dict[str, Any], compute: Callable[[], T], to_json: Callable[[T], dict[str, Any]],
           from_json: Callable[[dict[str, Any]], T], use_cache: bool = True) -> tuple[T, CacheStatus]:
    """(the value of ``key``, how it came): read back if stored (an unreadable or unparsable file is a
    miss), else computed, stored (unless ``use_cache`` is False: then nothing is read or written)
    and returned through the same JSON as a stored one."""
    began = time.perf_counter()
    hit = load(key) if use_cache else None
    if hit is not None:
        try:
            value = from_json(hit)
        except (KeyError, TypeError, ValueError, AttributeError):
            value = None            # a file of an older layout under the same key: a miss
        if value is not None:
            return value, CacheStatus(section, True, path_of(key), digest(key), time.perf_counter() - began)
    data = json.loads(json.dumps(to_json(compute())))
    path = store(key, data) if use_cache else None
    return from_json(data), CacheStatus(section, False, path, digest(key), time.perf_counter() - began)

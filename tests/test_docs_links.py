"""The documentation keeps itself honest: every relative link resolves (the file, and the heading
its anchor names), every repository file a page names in code exists, every docs page the code
cites exists (with the section it cites), and the README stays short. No ROS; reads text only."""

from __future__ import annotations

import functools
import glob
import re
from pathlib import Path

import pytest
from markdown_it import MarkdownIt

ROOT = Path(__file__).resolve().parents[1]
PAGES = sorted([ROOT / "README.md", ROOT / "bags" / "README.md", *(ROOT / "docs").glob("*.md")])
README_MAX_LINES = 260

REPO_DIRS = ("tbm_rig_ros", "scripts", "benchmarks", "tests", "docs", "msg_schemas", "ros", "bags", ".ci")
"""Top-level directories of the repository: a code span's word that starts with one of them and a
slash names a repository file or directory."""
REPO_FILES = ("pyproject.toml", "requirements.txt", "requirements-ros.txt", "requirements-colcon.txt",
              "README.md")
IGNORED_PARTS = {".venv", ".git", "__pycache__", ".pytest_cache", ".venv-logs", "runs", "build", "install", "log"}
SCHEMES = re.compile(r"^[a-z][a-z0-9+.-]*:", re.IGNORECASE)   # http:, https:, mailto:, ws: ...
WORD_SPLIT = re.compile(r"[\s`'\"()\[\]=<>;|]+")
TRAILING = ".,:;"
DOTTED = re.compile(r"\btbm_rig_ros(?:\.\w+)+")
CITATION = re.compile(r"\bdocs/([\w.-]+\.md)(?:\s*§\s*(\d+))?")
BARE_PHYSICS = re.compile(r"(?<!docs/)\bphysics\.md\b")


# --- reading the pages ----------------------------------------------------------------------

@functools.cache
def tokens(page: Path) -> tuple:
    return tuple(MarkdownIt("commonmark").enable("table").parse(page.read_text(encoding="utf-8")))


def _inline_children(page: Path):
    for token in tokens(page):
        yield from token.children or ()


def links(page: Path) -> list[str]:
    return [child.attrs["href"] for child in _inline_children(page)
            if child.type == "link_open" and isinstance(child.attrs.get("href"), str)]


def code_texts(page: Path) -> list[str]:
    """Every code span and every fenced or indented code block of the page."""
    spans = [child.content for child in _inline_children(page) if child.type == "code_inline"]
    blocks = [token.content for token in tokens(page) if token.type in ("fence", "code_block")]
    return spans + blocks


def slug(text: str) -> str:
    """GitHub's anchor for a heading: lower case, punctuation dropped, spaces to hyphens."""
    return re.sub(r"[^\w\- ]", "", text.strip().lower()).replace(" ", "-")


@functools.cache
def headings(page: Path) -> tuple[list[str], set[str]]:
    """(heading texts in order, their GitHub anchors: a repeated slug gets -1, -2 ...)."""
    texts, anchors, seen = [], set(), {}
    stream = tokens(page)
    for i, token in enumerate(stream):
        if token.type != "heading_open":
            continue
        text = "".join(c.content for c in stream[i + 1].children or () if c.type in ("text", "code_inline"))
        texts.append(text)
        base = slug(text)
        anchors.add(base if base not in seen else f"{base}-{seen[base]}")
        seen[base] = seen.get(base, 0) + 1
    return texts, anchors


# --- what a page names ----------------------------------------------------------------------

def _expand_braces(path: str) -> list[str]:
    match = re.search(r"\{([^{}]*)\}", path)
    if not match:
        return [path]
    return [p for choice in match.group(1).split(",")
            for p in _expand_braces(path[:match.start()] + choice + path[match.end():])]


def repository_paths(text: str) -> list[str]:
    """The words of a code text that name a repository file or directory."""
    found = []
    for word in WORD_SPLIT.split(text):
        word = word.rstrip(TRAILING)
        if word in REPO_FILES or word.split("/", 1)[0] in REPO_DIRS and "/" in word:
            found.append(word)
    return found


def bare_modules(text: str) -> list[str]:
    """Words like ``recorder.py``: a Python file named without its directory."""
    return [w.rstrip(TRAILING) for w in WORD_SPLIT.split(text)
            if re.fullmatch(r"\w+\.py", w.rstrip(TRAILING))]


def path_exists(path: str) -> bool:
    return all(glob.glob(str(ROOT / p)) for p in _expand_braces(path))


@functools.cache
def python_files() -> frozenset[str]:
    return frozenset(p.name for d in REPO_DIRS if (ROOT / d).is_dir() for p in (ROOT / d).rglob("*.py")
                     if not IGNORED_PARTS & set(p.relative_to(ROOT).parts))


def module_problem(dotted: str) -> str | None:
    """Why ``tbm_rig_ros.a.b.Name`` names nothing, or None: each part must be a sub-package or
    module, and the first part after a module a name its source mentions."""
    parts = dotted.split(".")
    here = ROOT / parts[0]
    for part in parts[1:]:
        if here.is_dir():
            if (here / part).is_dir() or (here / f"{part}.py").is_file():
                here = here / part if (here / part).is_dir() else here / f"{part}.py"
                continue
            init = here / "__init__.py"
            if init.is_file() and re.search(rf"\b{re.escape(part)}\b", init.read_text(encoding="utf-8")):
                return None
            return f"{dotted}: no module or name {part!r} in {here.relative_to(ROOT)}"
        if re.search(rf"\b{re.escape(part)}\b", here.read_text(encoding="utf-8")):
            return None
        return f"{dotted}: {here.relative_to(ROOT)} does not mention {part!r}"
    return None


def _page_id(page: Path) -> str:
    return str(page.relative_to(ROOT))


# --- the checks -----------------------------------------------------------------------------

@pytest.mark.parametrize("page", PAGES, ids=_page_id)
def test_every_relative_link_resolves(page):
    broken = []
    for href in links(page):
        if SCHEMES.match(href):
            continue
        target, _, anchor = href.partition("#")
        file = (page.parent / target).resolve() if target else page
        if not file.exists():
            broken.append(f"{href}: no {target}")
        elif anchor and file.suffix == ".md" and anchor not in headings(file)[1]:
            broken.append(f"{href}: no heading with the anchor #{anchor} in {file.relative_to(ROOT)}")
    assert broken == []


@pytest.mark.parametrize("page", PAGES, ids=_page_id)
def test_every_repository_file_named_exists(page):
    missing = sorted({p for text in code_texts(page) for p in repository_paths(text) if not path_exists(p)})
    assert missing == []


@pytest.mark.parametrize("page", PAGES, ids=_page_id)
def test_every_python_file_named_by_itself_exists(page):
    missing = sorted({m for text in code_texts(page) for m in bare_modules(text) if m not in python_files()})
    assert missing == []


@pytest.mark.parametrize("page", PAGES, ids=_page_id)
def test_every_module_named_exists(page):
    problems = sorted({problem for text in code_texts(page) for dotted in DOTTED.findall(text)
                       if (problem := module_problem(dotted))})
    assert problems == []


CODE = sorted((ROOT / "tbm_rig_ros").rglob("*.py"))


def _citations() -> list[tuple[str, int, str, str | None]]:
    return [(str(p.relative_to(ROOT)), n, m.group(1), m.group(2))
            for p in CODE for n, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1)
            for m in CITATION.finditer(line)]


def test_the_code_cites_docs():
    assert _citations(), "the code cites docs/physics.md; the pattern that finds citations is broken"


def test_every_docs_page_the_code_cites_exists_with_its_section():
    broken = []
    for where, line, name, section in _citations():
        page = ROOT / "docs" / name
        if not page.is_file():
            broken.append(f"{where}:{line}: docs/{name} does not exist")
        elif section and not any(text.startswith(f"{section}.") for text in headings(page)[0]):
            broken.append(f"{where}:{line}: docs/{name} has no section {section} (a heading '{section}. ...')")
    assert broken == []


def test_the_code_cites_physics_md_by_its_path():
    bare = [f"{p.relative_to(ROOT)}:{n}" for p in CODE
            for n, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1) if BARE_PHYSICS.search(line)]
    assert bare == []


def test_the_readme_is_short():
    lines = len((ROOT / "README.md").read_text(encoding="utf-8").splitlines())
    assert lines <= README_MAX_LINES


@pytest.mark.parametrize("command", ["bash scripts/setup.sh && .venv/bin/tbm-rig experiment paper --out runs/paper",
                                     "bash scripts/setup.sh && .venv/bin/python -m pytest -q"])
def test_the_readme_keeps_the_two_commands(command):
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("## The two commands", 1)[1].split("\n## ", 1)[0]
    assert f"```bash\n{command}\n```" in section


@pytest.mark.parametrize("page", [p for p in PAGES if p.parent.name == "docs"], ids=_page_id)
def test_every_docs_page_is_linked_from_the_readme(page):
    assert f"docs/{page.name}" in {href.partition("#")[0] for href in links(ROOT / "README.md")}


# --- the checks check -----------------------------------------------------------------------

@pytest.mark.parametrize(("heading", "anchor"), [
    ("Dynamics (`tbm-rig dynamics`, `benchmarks/dynamics.py`)", "dynamics-tbm-rig-dynamics-benchmarksdynamicspy"),
    ("Hardware in the loop: the topic contract", "hardware-in-the-loop-the-topic-contract"),
    ("`tbm-rig experiment paper`", "tbm-rig-experiment-paper"),
    ("5. Dynamics", "5-dynamics"),
])
def test_slugs_are_githubs(heading, anchor):
    assert slug(heading.replace("`", "")) == anchor


@pytest.mark.parametrize(("text", "paths"), [
    (".venv/bin/python scripts/fit_paper_profile.py  # refit", ["scripts/fit_paper_profile.py"]),
    ("tbm_rig_ros/programs/paper/{temperature,vibration}.yaml", ["tbm_rig_ros/programs/paper/{temperature,vibration}.yaml"]),
    ("analysis/calibrate.py: FITTED_PARAMETERS", []),
    ("install/tbm_rig_ros/lib/tbm_rig_ros/plc", []),
    ("-DCMAKE_PROJECT_INCLUDE=$PWD/src/tbm-rig-ros/msg_schemas/cmake/x.cmake", []),
    ("see `tests/system/test_hil.py`.", ["tests/system/test_hil.py"]),
])
def test_repository_paths_are_found_in_code_text(text, paths):
    assert repository_paths(text) == paths


@pytest.mark.parametrize(("path", "exists"), [
    ("tbm_rig_ros/programs/paper/{temperature,vibration,speed_sweep}.yaml", True),
    ("tbm_rig_ros/programs/paper/{temperature,nonesuch}.yaml", False),
    ("benchmarks/results/*.json", True),
    ("tbm_rig_ros/record_accounting.py", False),
])
def test_paths_expand_braces_and_globs(path, exists):
    assert path_exists(path) is exists


@pytest.mark.parametrize(("dotted", "ok"), [
    ("tbm_rig_ros.experiment.fleet.Fleet", True),
    ("tbm_rig_ros.launch.hardware_in_the_loop", True),
    ("tbm_rig_ros.analysis.nonesuch", False),
    ("tbm_rig_ros.analysis.calibrate.NO_SUCH_NAME", False),
])
def test_module_names_are_checked(dotted, ok):
    assert (module_problem(dotted) is None) is ok

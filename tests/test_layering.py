"""The package's layering, read from its source (every `import`, the lazy ones inside functions too, and
`importlib.import_module` / `__import__` calls), checked against tables written down below.

- MAY_IMPORT: which sub-packages of tbm_rig_ros each sub-package may import: exactly today's graph, so a
  new edge fails until it is written here. FLOORS ranks them: every allowed edge goes down a floor.
- THIRD_PARTY: the pure cores import the standard library and only the libraries listed for them
  (an allow-list: rclpy, rosbag2_py, any *_msgs... fail without being named anywhere).
- DYNAMIC_IMPORTS: the only modules that may import by name at run time; a string literal handed to
  import_module / __import__ is an import like any other and obeys the rules above.
- No cycles, between modules nor between packages.
- tests/ mirrors the package both ways.

The checks are functions of a root directory (one holding tbm_rig_ros/ and tests/), so the self-tests
at the bottom run them on a copy of the tree with one violation planted and see them fail.
"""

from __future__ import annotations

import ast
import functools
import shutil
import sys
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = "tbm_rig_ros"

# ---------------------------------------------------------------------------------------------------
# The tables. "tbm_rig_ros" is the package's own __init__ (importing it is implicit in every import of
# the project, so edges *to* it are not counted; it must import nothing).

# Ranks: every allowed import goes down at least one floor, so the table has no cycle and nothing
# imports upward. The pure cores (floors 0-4) sit under the ROS side (floors 5-7).
FLOORS: dict[str, int] = {
    "tbm_rig_ros": 0, "contract": 0,          # leaves: the package __init__ and the topic contract,
    "errors": 0,                              # and the error root every package's base error subclasses,
    "rig_ranges": 0,                          # and the rig's ranges (the PLC's limits, the model's operating point)
    "model": 1, "bag": 1, "plc": 1,           # cores that stand alone
    "sensors": 2, "transport": 2,
    "analysis": 3, "hil": 3,                 # hil: the device check and the faults' effects
    "paper": 4,
    "nodes": 5, "launch": 5,                  # the ROS side
    "experiment": 6,
    "cli": 7,
}

# Today's package graph, exactly (a new edge fails until it is written here, a dead one until removed).
MAY_IMPORT: dict[str, set[str]] = {
    "tbm_rig_ros": set(),
    "contract": set(),
    "errors": set(),
    "rig_ranges": set(),
    "model": {"errors", "rig_ranges"},
    "bag": {"errors"},
    "plc": {"errors", "rig_ranges"},
    "sensors": {"errors", "model"},
    "transport": {"bag", "errors"},
    "analysis": {"bag", "contract", "errors", "model", "plc", "sensors"},
    "hil": {"contract", "errors", "model", "plc", "rig_ranges", "sensors"},
    "paper": {"analysis", "errors", "model", "sensors"},
    "nodes": {"bag", "contract", "errors", "hil", "model", "plc", "sensors", "transport"},
    "launch": {"contract", "errors", "transport"},
    "experiment": {"contract", "errors", "launch", "model", "nodes", "plc"},
    "cli": {"analysis", "bag", "errors", "experiment", "hil", "launch", "model", "nodes", "paper", "plc",
            "transport"},
}

PURE_CORES = ("contract", "errors", "rig_ranges", "model", "bag", "transport", "plc", "sensors", "analysis", "hil",
              "paper")
ROS_SIDE = ("nodes", "launch", "experiment", "cli")

# What the pure cores may import besides the standard library (sys.stdlib_module_names) and the project:
# an allow-list, so rclpy, rosbag2_py, geometry_msgs or any other ROS package fails without being named.
THIRD_PARTY: dict[str, set[str]] = {
    "contract": set(),
    "errors": set(),
    "rig_ranges": set(),
    "model": {"numpy", "scipy", "yaml", "numba"},      # numba: model/dynamics' compiled integrators
    "bag": {"numpy", "mcap", "rosbags", "yaml", "zlib_ng",
            "lz4", "zstandard"},                        # lz4, zstandard: lazy, for compressed chunks
    "transport": {"yaml"},
    "plc": {"yaml"},
    "sensors": {"numpy", "scipy"},
    "analysis": {"numpy", "scipy"},
    "hil": {"numpy"},
    "paper": {"numpy", "scipy", "matplotlib", "SALib"},   # SALib: the sensitivity study (paper.sensitivity)
}

# The only modules that may import by name at run time (importlib.import_module, __import__,
# importlib.util / importlib.machinery, runpy), and why. importlib.resources / importlib.metadata are
# not imports of code and are allowed everywhere.
DYNAMIC_IMPORTS: dict[str, str] = {
    "tbm_rig_ros.nodes.runtime": "message_class(): the ROS message class of a type named at run time "
                                 "('pkg/msg/Type' from a graph, a bag or the bridge)",
    "tbm_rig_ros.nodes.group": "member(): a group's member modules, named on its command line by the "
                                "launcher (a graph's nodes of one group: `launch.command.group_command`)",
    "tbm_rig_ros.cli": "_parser(): each verb's module tbm_rig_ros.cli.<verb> from VERBS (checked as an "
                       "import of tbm_rig_ros.cli.*)",
}

# tests/<name>/ directories that mirror no package, and why.
MIRROR_EXCEPTIONS: dict[str, str] = {
    "system": "tests that launch a real ROS 2 graph across packages (pytest -m system)",
}

DYNAMIC_CALLS = ("import_module", "__import__")
DYNAMIC_NAMES = ("importlib.util", "importlib.machinery", "importlib.import_module", "importlib.__import__",
                 "builtins.__import__", "imp", "runpy")


# ---------------------------------------------------------------------------------------------------
# Reading the tree.

@dataclass(frozen=True, order=True)
class Edge:
    """``module`` (line ``line``) imports ``target``: a project module, or an outside top-level name."""
    module: str
    target: str
    line: int
    how: str = "import"

    def where(self) -> str:
        via = "" if self.how == "import" else f" via {self.how}"
        return f"{self.module} (line {self.line}) imports {self.target}{via}"


@dataclass(frozen=True)
class Dynamic:
    """A run-time import mechanism used by ``module``: an import_module / __import__ call, importlib.util."""
    module: str
    line: int
    what: str


@dataclass
class Tree:
    root: Path
    modules: dict[str, bool]                       # module name → is a package (__init__.py)
    project: list[Edge] = field(default_factory=list)
    external: list[Edge] = field(default_factory=list)
    dynamic: list[Dynamic] = field(default_factory=list)


def _module_name(root: Path, path: Path) -> tuple[str, bool]:
    parts = list(path.relative_to(root).with_suffix("").parts)
    is_package = parts[-1] == "__init__"
    return ".".join(parts[:-1] if is_package else parts), is_package


def _source_files(root: Path) -> list[Path]:
    return sorted(p for p in (root / PACKAGE).rglob("*.py") if "__pycache__" not in p.parts)


def _resolve(module: str, is_package: bool, level: int, name: str | None) -> str:
    """The absolute name of ``from <level dots><name> import`` written in ``module``."""
    if not level:
        return name or ""
    base = module.split(".") if is_package else module.split(".")[:-1]
    base = base[: len(base) - level + 1]
    return ".".join(base + ([name] if name else []))


def _statement_names(module: str, is_package: bool, node: ast.AST) -> list[str]:
    """Absolute names an import statement refers to (modules and their attributes)."""
    if isinstance(node, ast.Import):
        return [a.name for a in node.names]
    if isinstance(node, ast.ImportFrom):
        source = _resolve(module, is_package, node.level, node.module)
        return [source] + [f"{source}.{a.name}" for a in node.names]
    return []


def _call_name(node: ast.Call) -> str | None:
    func = node.func
    name = func.id if isinstance(func, ast.Name) else func.attr if isinstance(func, ast.Attribute) else None
    return name if name in DYNAMIC_CALLS else None


def _literal_argument(module: str, is_package: bool, node: ast.Call) -> str | None:
    """The name import_module("x") / __import__("x") imports ("pkg.sub" for f"pkg.sub.{y}"), else None."""
    if not node.args:
        return None
    arg = node.args[0]
    if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
        text = arg.value
        dots = len(text) - len(text.lstrip("."))
        return _resolve(module, is_package, dots, text[dots:] or None)
    if isinstance(arg, ast.JoinedStr) and arg.values and isinstance(arg.values[0], ast.Constant):
        return str(arg.values[0].value).rpartition(".")[0] or None     # f"pkg.sub.{x}" imports pkg.sub.*
    return None


def _dynamic_module(module: str, is_package: bool, node: ast.AST) -> str | None:
    """The run-time import machinery a node names: `importlib.util.…`, `from importlib import import_module`,
    `import runpy`, ... (a bare `import importlib`, for importlib.resources, is not one)."""
    names = _statement_names(module, is_package, node)
    if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name):
        names = [f"{node.value.id}.{node.attr}"]
    return next((n for n in names if n in DYNAMIC_NAMES or n.startswith(tuple(d + "." for d in DYNAMIC_NAMES))),
                None)


def _dynamic_call(module: str, is_package: bool, node: ast.Call) -> tuple[Dynamic, Edge | None]:
    """The run-time import a call makes, and the import it amounts to when its name is written down."""
    use = Dynamic(module, node.lineno, f"{_call_name(node)}({ast.unparse(node.args[0]) if node.args else ''})")
    literal = _literal_argument(module, is_package, node)
    return use, Edge(module, literal, node.lineno, use.what) if literal else None


@functools.lru_cache(maxsize=None)
def _scan(module: str, is_package: bool, text: str) -> tuple[tuple[Edge, ...], tuple[Dynamic, ...]]:
    """Every name ``module`` imports (unresolved) and every run-time import it makes. Cached on the text,
    so the planted copies below re-read only the file that was changed."""
    names: list[Edge] = []
    dynamic: list[Dynamic] = []
    for node in ast.walk(ast.parse(text)):
        line = getattr(node, "lineno", 0)
        names += [Edge(module, name, line) for name in _statement_names(module, is_package, node)]
        used = _dynamic_module(module, is_package, node)
        if used:
            dynamic.append(Dynamic(module, line, used))
        if isinstance(node, ast.Call) and _call_name(node):
            use, edge = _dynamic_call(module, is_package, node)
            dynamic.append(use)
            names += [edge] if edge else []
    return tuple(names), tuple(dynamic)


def _owner(modules: dict[str, bool], name: str) -> str | None:
    """The project module ``name`` lives in (the longest known prefix), None if not the project's."""
    while name and name not in modules:
        name = name.rpartition(".")[0]
    return name or None


def _add_edge(tree: Tree, edge: Edge) -> None:
    top = edge.target.split(".")[0]
    owner = _owner(tree.modules, edge.target)
    if top != PACKAGE:
        tree.external.append(Edge(edge.module, top, edge.line, edge.how))
    elif owner is not None and owner != edge.module:
        tree.project.append(Edge(edge.module, owner, edge.line, edge.how))


def read_tree(root: Path) -> Tree:
    files = _source_files(root)
    tree = Tree(root, dict(_module_name(root, p) for p in files))
    for path in files:
        names, dynamic = _scan(*_module_name(root, path), path.read_text(encoding="utf-8"))
        for edge in names:
            _add_edge(tree, edge)
        tree.dynamic += dynamic
    return tree


# ---------------------------------------------------------------------------------------------------
# Graphs and cycles.

def area(module: str) -> str:
    """The sub-package (or top-level module) a module belongs to: 'model', 'contract', ...; the package's
    own __init__ is 'tbm_rig_ros'."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 else PACKAGE


def package_edges(tree: Tree) -> Iterator[Edge]:
    """Project edges that cross from one area to another (edges to the package's own __init__ skipped)."""
    for edge in tree.project:
        if edge.target != PACKAGE and area(edge.module) != area(edge.target):
            yield edge


def package_graph(tree: Tree) -> dict[str, set[str]]:
    graph: dict[str, set[str]] = {area(m): set() for m in tree.modules}
    for edge in package_edges(tree):
        graph[area(edge.module)].add(area(edge.target))
    return graph


def module_graph(tree: Tree) -> dict[str, set[str]]:
    graph: dict[str, set[str]] = {m: set() for m in tree.modules}
    for edge in tree.project:
        graph[edge.module].add(edge.target)
    return graph


def strongly_connected(graph: dict[str, set[str]]) -> list[list[str]]:
    """Components of more than one node (Tarjan)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[list[str]] = []

    def visit(v: str) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = stack[stack.index(v):]
            del stack[stack.index(v):]
            if len(component) > 1:
                found.append(sorted(component))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def a_cycle(graph: dict[str, set[str]], component: list[str]) -> list[str]:
    """One cycle through the component's first node, as a path that ends where it starts (BFS)."""
    start, inside = component[0], set(component)
    paths = {start: [start]}
    queue = [start]
    for v in queue:
        for w in sorted(graph[v] & inside):
            if w == start:
                return paths[v] + [start]
            if w not in paths:
                paths[w] = paths[v] + [w]
                queue.append(w)
    return component


def module_cycles(tree: Tree) -> list[str]:
    graph = module_graph(tree)
    return [f"module cycle: {' → '.join(a_cycle(graph, c))}" for c in strongly_connected(graph)]


def package_cycles(tree: Tree) -> list[str]:
    graph = package_graph(tree)
    messages = []
    for component in strongly_connected(graph):
        cycle = a_cycle(graph, component)
        witnesses = [_witness(tree, a, b) for a, b in zip(cycle, cycle[1:])]
        messages.append(f"package cycle: {' → '.join(cycle)} ({'; '.join(witnesses)})")
    return messages


def _witness(tree: Tree, source: str, target: str) -> str:
    edge = min(e for e in package_edges(tree) if (area(e.module), area(e.target)) == (source, target))
    return edge.where()


# ---------------------------------------------------------------------------------------------------
# The rules: each returns messages naming the module, the import and the rule broken.

def _why_not(source: str, target: str) -> str:
    if source not in FLOORS or target not in FLOORS:
        unknown = source if source not in FLOORS else target
        return f"'{unknown}' is a package the table does not know (add it to FLOORS and MAY_IMPORT)"
    if FLOORS[target] > FLOORS[source]:
        return f"upward import (floor {FLOORS[source]} → floor {FLOORS[target]})"
    if FLOORS[target] == FLOORS[source]:
        return f"sideways import on floor {FLOORS[source]}"
    return "an edge MAY_IMPORT does not list (write it there if it is meant)"


def layering_violations(tree: Tree) -> list[str]:
    refused: dict[tuple[str, int, str], Edge] = {}      # one per statement: `from pkg import mod` names both
    for edge in package_edges(tree):
        if area(edge.target) not in MAY_IMPORT.get(area(edge.module), set()):
            key = (edge.module, edge.line, area(edge.target))
            refused[key] = max(refused.get(key, edge), edge, key=lambda e: len(e.target))
    return sorted(f"layering: {edge.where()}: {area(edge.module)} may not import {area(edge.target)}, "
                  f"{_why_not(area(edge.module), area(edge.target))}" for edge in refused.values())


def stale_table_entries(tree: Tree) -> list[str]:
    graph = package_graph(tree)
    return sorted(f"MAY_IMPORT: {source} → {target} is listed but no module of {source} imports {target} "
                  f"any more: remove it" for source, targets in MAY_IMPORT.items()
                  for target in targets - graph.get(source, set()))


def _is_third_party(name: str) -> bool:
    return name not in sys.stdlib_module_names and name != PACKAGE


def third_party_by_package(tree: Tree) -> dict[str, set[str]]:
    found: dict[str, set[str]] = {area(m): set() for m in tree.modules}
    for edge in tree.external:
        if _is_third_party(edge.target):
            found[area(edge.module)].add(edge.target)
    return found


def third_party_violations(tree: Tree) -> list[str]:
    return sorted({
        f"third-party allow-list: {edge.where()}: the pure core {area(edge.module)} may import only the "
        f"standard library and {sorted(THIRD_PARTY.get(area(edge.module), set()))}"
        for edge in tree.external
        if area(edge.module) in PURE_CORES and _is_third_party(edge.target)
        and edge.target not in THIRD_PARTY.get(area(edge.module), set())})


def dynamic_import_violations(tree: Tree) -> list[str]:
    uses: dict[tuple[str, int], set[str]] = {}
    for use in tree.dynamic:
        if use.module not in DYNAMIC_IMPORTS:
            uses.setdefault((use.module, use.line), set()).add(use.what)
    return [f"dynamic import: {module} (line {line}) uses {' / '.join(sorted(what))}: run-time imports are "
            f"refused outside DYNAMIC_IMPORTS {sorted(DYNAMIC_IMPORTS)}" for (module, line), what in sorted(uses.items())]


def own_init_violations(tree: Tree) -> list[str]:
    """`from tbm_rig_ros.bag import X` inside bag/ runs bag/__init__, which imports the module back.
    A package's __main__ (`python -m tbm_rig_ros.cli`) is run, never imported, so it may."""
    return sorted({
        f"own __init__: {edge.where()}: a module may not import the package it is part of"
        for edge in tree.project
        if edge.target != PACKAGE and tree.modules.get(edge.target, False)
        and edge.module.startswith(edge.target + ".") and not edge.module.endswith(".__main__")})


def _package_dirs(root: Path) -> set[str]:
    top = root / PACKAGE
    return {p.parent.relative_to(top).as_posix() for p in top.rglob("__init__.py")} - {"."}


def _test_dirs(root: Path) -> set[str]:
    top = root / "tests"
    return {p.parent.relative_to(top).as_posix() for p in top.rglob("test_*.py")
            if "__pycache__" not in p.parts} - {"."}


def mirror_violations(root: Path) -> list[str]:
    packages, tests = _package_dirs(root), _test_dirs(root)
    extra = {t for t in tests if t.split("/")[0] not in MIRROR_EXCEPTIONS}
    return sorted(
        [f"mirror: {PACKAGE}/{p}/ has no tests/{p}/ with test_*.py files" for p in packages - tests]
        + [f"mirror: tests/{t}/ mirrors no package ({PACKAGE}/{t}/__init__.py does not exist; "
           f"exceptions: {sorted(MIRROR_EXCEPTIONS)})" for t in extra - packages])


def all_violations(root: Path) -> list[str]:
    tree = read_tree(root)
    return (module_cycles(tree) + package_cycles(tree) + layering_violations(tree)
            + third_party_violations(tree) + dynamic_import_violations(tree) + own_init_violations(tree)
            + mirror_violations(root))


def _report(messages: list[str]) -> str:
    return "\n" + "\n".join(messages)


# ---------------------------------------------------------------------------------------------------
# The real tree.

TREE = read_tree(ROOT)


def test_the_reader_sees_the_package() -> None:
    # A reader that saw nothing would pass every rule below: check it saw known edges of each kind.
    project = {(e.module, e.target) for e in TREE.project}
    external = {(e.module, e.target) for e in TREE.external}
    assert len(TREE.modules) > 100
    assert ("tbm_rig_ros.model.rig", "tbm_rig_ros.model.parameters") in project
    assert ("tbm_rig_ros.launch.gates", "tbm_rig_ros.contract") in project
    assert ("tbm_rig_ros.nodes.runtime", "rclpy") in external
    assert ("tbm_rig_ros.bag._mcapwriter", "lz4") in external            # a lazy import inside a function
    assert {use.module for use in TREE.dynamic} == set(DYNAMIC_IMPORTS)


def test_there_are_no_module_cycles() -> None:
    assert module_cycles(TREE) == []


def test_there_are_no_package_cycles() -> None:
    assert package_cycles(TREE) == []


def test_every_import_between_packages_is_in_the_table() -> None:
    assert layering_violations(TREE) == [], _report(layering_violations(TREE))


def test_the_table_is_todays_graph_exactly() -> None:
    assert stale_table_entries(TREE) == [], _report(stale_table_entries(TREE))


def test_pure_cores_import_only_the_standard_library_and_their_allow_list() -> None:
    assert third_party_violations(TREE) == [], _report(third_party_violations(TREE))


def test_the_allow_list_is_todays_imports_exactly() -> None:
    imported = third_party_by_package(TREE)
    stale = sorted(f"THIRD_PARTY: {core} lists {name} but no module of {core} imports it: remove it"
                   for core in PURE_CORES for name in THIRD_PARTY[core] - imported[core])
    assert stale == [], _report(stale)


def test_run_time_imports_only_where_listed() -> None:
    assert dynamic_import_violations(TREE) == [], _report(dynamic_import_violations(TREE))


def test_no_module_imports_its_own_package_init() -> None:
    assert own_init_violations(TREE) == [], _report(own_init_violations(TREE))


def test_the_test_tree_mirrors_the_package_both_ways() -> None:
    assert mirror_violations(ROOT) == [], _report(mirror_violations(ROOT))


# ---------------------------------------------------------------------------------------------------
# The tables themselves: edits to them must keep the design.

def test_the_tables_name_the_packages_of_the_tree() -> None:
    areas = {area(m) for m in TREE.modules}
    assert set(FLOORS) == set(MAY_IMPORT) == areas
    assert set(THIRD_PARTY) == set(PURE_CORES) and set(PURE_CORES) | set(ROS_SIDE) | {PACKAGE} == areas


def test_every_allowed_import_goes_down_a_floor() -> None:
    upward = sorted(f"{a} → {b} (floor {FLOORS[a]} → {FLOORS[b]})"
                    for a, targets in MAY_IMPORT.items() for b in targets if FLOORS[b] >= FLOORS[a])
    assert upward == []


def test_the_pure_cores_sit_under_the_ros_side() -> None:
    assert max(FLOORS[c] for c in PURE_CORES) < min(FLOORS[r] for r in ROS_SIDE)
    assert FLOORS["paper"] > max(FLOORS["analysis"], FLOORS["model"])


def test_the_contract_and_the_package_init_are_leaves() -> None:
    assert MAY_IMPORT["contract"] == MAY_IMPORT[PACKAGE] == THIRD_PARTY["contract"] == set()


def _looks_like_ros(name: str) -> bool:
    return (name.startswith(("rcl", "rosidl", "rosbag2", "ros2", "launch", "ament", "rmw", "tbm_rig_msgs"))
            or name.endswith(("_msgs", "_srvs", "_interfaces")))


def test_the_allow_list_names_no_ros_package() -> None:
    assert sorted(n for names in THIRD_PARTY.values() for n in names if _looks_like_ros(n)) == []


def test_the_mirror_exceptions_are_test_directories_and_not_packages() -> None:
    assert set(MIRROR_EXCEPTIONS) <= _test_dirs(ROOT) - _package_dirs(ROOT)


# ---------------------------------------------------------------------------------------------------
# Self-tests: each violation planted in a copy of the tree (the package's sources, the tests' directory
# structure) makes the checks fail, naming it.

def _copy_tree(root: Path, to: Path) -> Path:
    for path in _source_files(root):
        (to / path.relative_to(root)).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(path, to / path.relative_to(root))
    for path in (root / "tests").rglob("test_*.py"):
        if "__pycache__" not in path.parts:
            (to / path.relative_to(root)).parent.mkdir(parents=True, exist_ok=True)
            (to / path.relative_to(root)).touch()
    return to


def _append(root: Path, module: str, *lines: str) -> None:
    path = root / PACKAGE / f"{module.replace('.', '/')}.py"
    path.write_text(path.read_text(encoding="utf-8") + "\n" + "\n".join(lines) + "\n", encoding="utf-8")


def _plant_upward_import(root: Path) -> None:
    _append(root, "nodes.thermo", "from tbm_rig_ros.experiment import run")


def _plant_import_module_in_a_core(root: Path) -> None:
    _append(root, "plc.probe", "import importlib", "def _later():", '    return importlib.import_module("rclpy")')


def _plant_unnamed_ros_packages(root: Path) -> None:
    _append(root, "bag.info", "import rosbag2_py", "from geometry_msgs.msg import Twist")


def _plant_core_importing_paper(root: Path) -> None:
    _append(root, "sensors.thermo", "from tbm_rig_ros.paper import published")


def _plant_package_cycle(root: Path) -> None:
    # launch.names → nodes.errors and nodes.thermo → launch.names: a package cycle, no module cycle.
    _append(root, "launch.names", "from tbm_rig_ros.nodes.errors import NodeError")
    _append(root, "nodes.thermo", "from tbm_rig_ros.launch.names import check_name")


def _plant_missing_test_directory(root: Path) -> None:
    shutil.rmtree(root / "tests" / "transport")


def _plant_upward_literal_in_a_listed_module(root: Path) -> None:
    _append(root, "nodes.runtime", "def _cli():", '    return importlib.import_module("tbm_rig_ros.cli.up")')


def _plant_module_cycle(root: Path) -> None:
    _append(root, "contract", "from tbm_rig_ros.model import errors")
    _append(root, "model.errors", "from tbm_rig_ros import contract")


def _plant_orphan_test_directory(root: Path) -> None:
    (root / "tests" / "graphs").mkdir()
    (root / "tests" / "graphs" / "test_rig.py").touch()


# plant → the messages it must produce, each given as substrings one message must contain.
PLANTS: dict[Callable[[Path], None], list[tuple[str, ...]]] = {
    _plant_upward_import: [
        ("layering:", "tbm_rig_ros.nodes.thermo", "imports tbm_rig_ros.experiment.run",
         "nodes may not import experiment", "upward import (floor 5 → floor 6)")],
    _plant_import_module_in_a_core: [
        ("dynamic import:", "tbm_rig_ros.plc.probe", "import_module('rclpy')", "refused outside DYNAMIC_IMPORTS"),
        ("third-party allow-list:", "tbm_rig_ros.plc.probe", "imports rclpy via import_module('rclpy')",
         "pure core plc may import only")],
    _plant_unnamed_ros_packages: [
        ("third-party allow-list:", "tbm_rig_ros.bag.info", "imports rosbag2_py", "pure core bag"),
        ("third-party allow-list:", "tbm_rig_ros.bag.info", "imports geometry_msgs", "pure core bag")],
    _plant_core_importing_paper: [
        ("layering:", "tbm_rig_ros.sensors.thermo", "imports tbm_rig_ros.paper.published",
         "sensors may not import paper", "upward import (floor 2 → floor 4)")],
    _plant_package_cycle: [
        ("package cycle: launch → nodes → launch", "tbm_rig_ros.launch.names", "tbm_rig_ros.nodes.thermo"),
        ("layering:", "tbm_rig_ros.nodes.thermo", "nodes may not import launch", "sideways import on floor 5")],
    _plant_missing_test_directory: [("mirror: tbm_rig_ros/transport/ has no tests/transport/",)],
    _plant_upward_literal_in_a_listed_module: [
        ("layering:", "tbm_rig_ros.nodes.runtime", "imports tbm_rig_ros.cli.up via import_module(",
         "nodes may not import cli", "upward import")],
    _plant_module_cycle: [
        ("module cycle: tbm_rig_ros.contract → tbm_rig_ros.model.errors → tbm_rig_ros.contract",),
        ("package cycle: contract → model → contract",)],
    _plant_orphan_test_directory: [("mirror: tests/graphs/ mirrors no package",)],
}


def _found(expected: tuple[str, ...], messages: list[str]) -> bool:
    return any(all(part in message for part in expected) for message in messages)


def test_an_unchanged_copy_passes(tmp_path: Path) -> None:
    # Otherwise the planted copies below could fail for a reason of the copy's own.
    assert all_violations(_copy_tree(ROOT, tmp_path)) == []


@pytest.mark.parametrize("plant", PLANTS, ids=lambda plant: plant.__name__.removeprefix("_plant_"))
def test_a_planted_violation_fails_by_name(plant: Callable[[Path], None], tmp_path: Path) -> None:
    root = _copy_tree(ROOT, tmp_path)
    plant(root)
    messages = all_violations(root)
    missing = [expected for expected in PLANTS[plant] if not _found(expected, messages)]
    assert missing == [], f"not reported: {missing}; reported:{_report(messages)}"


def test_the_planted_package_cycle_is_no_module_cycle(tmp_path: Path) -> None:
    root = _copy_tree(ROOT, tmp_path)
    _plant_package_cycle(root)
    tree = read_tree(root)
    assert module_cycles(tree) == [] and package_cycles(tree) != []

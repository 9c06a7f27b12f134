"""No import circles inside ``verify``: every module's imports (top-level and inside functions) form a DAG.

The graph is built statically: every ``verify/**/*.py`` is parsed, relative imports are resolved against
the module's package, and ``from pkg import name`` counts as an import of ``pkg.name`` when that is a module
of the package, else of ``pkg``. Imports under ``if TYPE_CHECKING:`` never run and are left out; a package's
implicit import of its parent ``__init__`` is not an edge (it is not a circle a reader can untangle).
"""
from __future__ import annotations

import ast
from pathlib import Path


PACKAGE = "verify"
ROOT = Path(__file__).resolve().parent.parent
PKG_DIR = ROOT / PACKAGE


def _module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for p in sorted(PKG_DIR.rglob("*.py"))}


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _import_nodes(tree: ast.AST):
    """Every ``import``/``from ... import`` node, at any depth, except those under ``if TYPE_CHECKING:``."""
    stack = [tree]
    while stack:
        node = stack.pop()
        if isinstance(node, ast.If) and _is_type_checking(node.test):
            stack.extend(node.orelse)
            continue
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            yield node
        stack.extend(ast.iter_child_nodes(node))


def _resolve(node: ast.ImportFrom, module: str, is_package: bool) -> str:
    """The absolute module a ``from`` import names (``from ..x import y`` inside ``verify.claims.a`` -> ``verify.x``)."""
    if not node.level:
        return node.module or ""
    base = module.split(".") if is_package else module.split(".")[:-1]
    base = base[:len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def import_graph() -> dict[str, set[str]]:
    """Module -> the modules of the package it imports."""
    mods = _modules()
    graph: dict[str, set[str]] = {m: set() for m in mods}
    for mod, path in mods.items():
        is_package = path.name == "__init__.py"
        tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
        for node in _import_nodes(tree):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            else:
                base = _resolve(node, mod, is_package)
                for a in node.names:
                    sub = f"{base}.{a.name}"
                    targets.append(sub if sub in mods else base)
            for t in targets:
                # `import verify.game.hji` imports verify.game.hji; keep the longest name that is a module
                while t and t not in mods:
                    t = t.rpartition(".")[0]
                if t and t != mod and (t == PACKAGE or t.startswith(PACKAGE + ".")):
                    graph[mod].add(t)
        if is_package and "iter_modules(__path__)" in path.read_text(encoding="utf-8"):
            # a package that imports its public submodules by discovery (verify.claims) imports each of them
            graph[mod] |= {m for m in mods if m.rpartition(".")[0] == mod and not m.rpartition(".")[2].startswith("_")}
    return graph


def cycles(graph: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected components with more than one module (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    on_stack: set[str] = set()
    stack: list[str] = []
    out: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(out)


def _path(graph: dict[str, set[str]], comp: list[str]) -> str:
    """One circle through the component, for the failure message: ``a -> b -> a``."""
    members = set(comp)
    start = comp[0]
    prev: dict[str, str] = {}
    frontier = [start]
    while frontier:
        nxt = []
        for v in frontier:
            for w in sorted(graph[v] & members):
                if w == start:
                    chain = [v]
                    while chain[-1] != start:
                        chain.append(prev[chain[-1]])
                    return " -> ".join([start] + chain[::-1][1:] + [start]) if len(chain) > 1 else f"{start} -> {start}"
                if w not in prev:
                    prev[w] = v
                    nxt.append(w)
        frontier = nxt
    return ", ".join(comp)


def test_the_graph_sees_function_level_and_relative_imports():
    g = import_graph()
    assert "verify.registry" in g["verify.runner"]          # top-level, relative
    assert "verify.claims" in g["verify.runner"]            # `from . import claims` inside a function
    assert "verify.claims.catalogue" in g["verify.claims"]  # a package's `from . import submodule`
    assert "verify.registry" in g["verify.claims.catalogue"]  # two dots
    assert "verify.claims.section5" in g["verify.claims"]    # imported by discovery (pkgutil)
    assert "verify.claims._common" not in g["verify.claims"]


def test_cycle_finder_finds_a_planted_circle():
    g = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert cycles(g) == [["a", "b", "c"]]
    assert _path(g, ["a", "b", "c"]) == "a -> b -> c -> a"
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_claims_import_neither_runner_nor_bench():
    g = import_graph()
    for mod, deps in g.items():
        if mod.startswith("verify.claims"):
            assert not deps & {"verify.runner", "verify.bench", "verify.cli"}, (mod, deps)


def test_low_level_modules_import_nothing_above_them():
    g = import_graph()
    for mod in ("verify._io", "verify._timing", "verify._jsonable", "verify._procs"):
        assert g[mod] == set(), (mod, g[mod])


def test_no_import_circles():
    g = import_graph()
    found = cycles(g)
    assert not found, "import circles: " + "; ".join(_path(g, c) for c in found)

"""No import circles inside ``verify``: every module's imports (top-level and inside functions) form a DAG.

The graph is built statically: every ``verify/**/*.py`` is parsed, relative imports are resolved against
the module's package, and ``from pkg import name`` counts as an import of ``pkg.name`` when that is a module
of the package, else of ``pkg``. Imports under ``if TYPE_CHECKING:`` never run and are left out; a package's
implicit import of its parent ``__init__`` is not an edge (it is not a circle a reader can untangle).
"""
from __future__ import annotations

import ast
from pathlib import Path

from verify.core.io import ROOT


PACKAGE = "verify"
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
    """The absolute module a ``from`` import names (``from ..x import y`` inside ``verify.paper.claims.a`` -> ``verify.x``)."""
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
                # `import verify.paper.game.hji` imports verify.paper.game.hji; keep the longest name that is a module
                while t and t not in mods:
                    t = t.rpartition(".")[0]
                if t and t != mod and (t == PACKAGE or t.startswith(PACKAGE + ".")):
                    graph[mod].add(t)
        if is_package and "iter_modules(__path__)" in path.read_text(encoding="utf-8"):
            # a package that imports its public submodules by discovery (verify.paper.claims) imports each of them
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


def test_the_graph_sees_function_level_and_package_imports():
    g = import_graph()
    assert "verify.core.records" in g["verify.core.runner"]          # top-level
    assert "verify.paper.claims.catalogue" in g["verify.paper.claims"]  # a package's `from pkg import submodule`
    assert "verify.core" in g["verify.paper.claims.catalogue"]
    assert "verify.paper.claims.section5" in g["verify.paper.claims"]    # imported by discovery (pkgutil)
    assert "verify.paper.claims._common" not in g["verify.paper.claims"]
    assert "verify.core.io" in g["verify.paper.atlas"]                  # inside a function


#: the floors: a module of the first may import only modules of the packages named beside it
_LAYERS = {"verify.core": ("verify.core",), "verify.prover": ("verify.core", "verify.prover"),
           "verify.report": ("verify.core", "verify.prover", "verify.report")}


def test_the_floors_import_nothing_above_them():
    g = import_graph()
    for mod, deps in g.items():
        for floor, allowed in _LAYERS.items():
            if mod == floor or mod.startswith(floor + "."):
                above = sorted(d for d in deps if not any(d == a or d.startswith(a + ".") for a in allowed))
                assert not above, f"{mod} imports {above} (it may import only {allowed})"
    for path in sorted((PKG_DIR / "core").rglob("*.py")) + sorted((PKG_DIR / "prover").rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        for node in _import_nodes(tree):
            names = [a.name for a in node.names] if isinstance(node, ast.Import) else [node.module or ""]
            assert not any(n == "derivations" or n.startswith("derivations.") for n in names), (path, names)


def test_the_neutral_floors_import_with_the_paper_unimportable():
    """The core and the prover import (and the core's registry, runner and rules work on a toy claim) with
    ``verify.paper``, ``derivations`` and ``verify.report`` made unimportable."""
    import subprocess
    import sys
    code = """
import sys
for name in ("verify.paper", "derivations", "verify.report", "verify.cli"):
    sys.modules[name] = None   # an import of any of them raises ImportError
import importlib, pkgutil
import verify.core, verify.prover
for pkg in (verify.core, verify.prover):
    for m in pkgutil.walk_packages(pkg.__path__, pkg.__name__ + "."):
        importlib.import_module(m.name)
from verify.core import Claim, Outcome, Registry, Status, summarize, rule_self_test
rule_self_test()
reg = Registry("toy")
reg.add(Claim(id="toy", title="t", location="l", statement="s", section="S", methods=("m",), expected=Status.VERIFIED))
out = Outcome(); out.method("m", "verified", "d")
assert summarize(out.methods) is Status.VERIFIED
assert not [k for k in sys.modules if k.startswith(("verify.paper", "derivations", "verify.report")) and sys.modules[k]]
print("neutral")
"""
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT, timeout=120)
    assert proc.returncode == 0 and proc.stdout.strip() == "neutral", proc.stderr[-2000:]


def test_cycle_finder_finds_a_planted_circle():
    g = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert cycles(g) == [["a", "b", "c"]]
    assert _path(g, ["a", "b", "c"]) == "a -> b -> c -> a"
    assert cycles({"a": {"b"}, "b": set()}) == []


def test_claims_import_neither_runner_nor_bench():
    g = import_graph()
    for mod, deps in g.items():
        if mod.startswith("verify.paper.claims"):
            assert not deps & {"verify.core.runner", "verify.paper.bench", "verify.cli"}, (mod, deps)


def test_low_level_modules_import_nothing_above_them():
    g = import_graph()
    for mod in ("verify.core.io", "verify.core.timing", "verify.core.jsonable", "verify.core.procs"):
        assert g[mod] == set(), (mod, g[mod])


def test_no_import_circles():
    g = import_graph()
    found = cycles(g)
    assert not found, "import circles: " + "; ".join(_path(g, c) for c in found)


def test_test_files_have_unique_basenames():
    """pytest imports test modules by basename (rootdir conftest, no packages): two test files of one name in two
    folders of the mirrored tree would fail collection."""
    names = [p.name for p in (ROOT / "tests").rglob("test_*.py")]
    assert len(names) == len(set(names)), sorted(n for n in names if names.count(n) > 1)

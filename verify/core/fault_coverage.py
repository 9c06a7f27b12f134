"""Which claims can a fault reach? A coverage map from one instrumented run per claim (issue 27, item 8).

:func:`coverage_map` runs each claim of the registry alone, in the unmodified tree, as the fault harness's probe runs
it (``--quick``, no cache of any kind, so that every derivation, level-set solve and OCP batch is computed), under
``coverage.py`` with its subprocess and fork patches (the level-set solver's interpreter and the pool's workers are
measured too), and records the lines each claim's run executed. The map is kept in the one cache, keyed by the
digest of the whole tree (:func:`verify.core.runner.code_hash`), coverage's and Python's versions: an edit anywhere
builds it anew.

:func:`claims_reaching` gives a fault's claims: those whose run executed one of the statements the fault's snippet
overlaps (a compound statement counts by its header only, so that a fault inside a function body does not reach
every claim that merely imports the module). The selection is conservative where the map cannot say: a fault in a
file that is not Python (a template, ``pyproject.toml``) reaches every claim, and so does a line that only a run of
several claims takes (:data:`RUN`). A run is deterministic and a probe runs without the cache, so a claim that never
executes the faulted statements ends as in the baseline: its record cannot reveal the fault. Claims the caller ties
(a corrected statement and its claim) are selected together, so that the run-level erratum rule still sees both.
Paper-neutral (``verify.core``).
"""
from __future__ import annotations

import ast
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path
from typing import Any, Callable, Iterator, Mapping, Sequence

from verify.core.cache import NO_CACHE_ENV, PURE_CACHE_ENV, Cache
from verify.core.io import ROOT

__all__ = ["coverage_map", "claims_reaching", "snippet_statements", "NAMESPACE", "PACKAGES", "RUN"]

NAMESPACE = "fault-coverage"
#: the map's entry of a run of several claims together (not a claim id: ids are lowercase words and dashes)
RUN = "*run*"
#: the packages whose lines the map records
PACKAGES = ("verify", "derivations")


def _map_key(root: Path, jobs: int) -> str:
    # the probes' --jobs belongs to the key: a check's batches take other lines in parallel than in series
    import coverage   # lazily: only the fault harness needs it
    from verify.core.runner import code_hash
    return Cache().key(NAMESPACE, {"tree": code_hash(tuple(root / p for p in PACKAGES)), "jobs": jobs,
                                   "coverage": coverage.__version__, "python": platform.python_version()})


def _rcfile(where: Path, root: Path) -> Path:
    rc = where / "coveragerc"
    rc.write_text("[run]\n"
                  f"source = {', '.join(str(root / p) for p in PACKAGES)}\n"
                  "parallel = true\n"
                  f"data_file = {where / 'data' / '.coverage'}\n"
                  "patch = subprocess, fork, _exit, execv\n", encoding="utf-8")
    (where / "data").mkdir()
    return rc


def _claim_lines(module: str, claim_ids: Sequence[str], root: Path, timeout: float, jobs: int) -> dict[str, list[int]]:
    """The lines (per file relative to ``root``) that the probe's run of ``claim_ids`` executes, with ``jobs`` workers
    as the probes have (a check's batches in parallel take other lines than in series)."""
    import coverage   # lazily: only the fault harness needs it
    with tempfile.TemporaryDirectory(prefix="verify-fault-cov-") as tmp:
        where = Path(tmp)
        rc = _rcfile(where, root)
        env = {k: v for k, v in os.environ.items() if k not in (PURE_CACHE_ENV,)}
        env.update(PYTHONPATH=str(root), VERIFY_PROGRESS="0", MPLBACKEND="Agg", COVERAGE_RCFILE=str(rc),
                   PYTHONDONTWRITEBYTECODE="1", **{NO_CACHE_ENV: "1"})
        cmd = [sys.executable, "-m", "coverage", "run", f"--rcfile={rc}", "-m", module, "--probe", "--full",
               "--claims", *claim_ids, "--jobs", str(jobs), "--json", str(where / "probe.json"),
               "--figures", str(where / "figures")]
        proc = subprocess.run(cmd, cwd=root, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                              timeout=timeout, check=False)
        report = where / "probe.json"   # the probe counts the records it finished: a crash finishes fewer
        finished = json.loads(report.read_text(encoding="utf-8")).get("finished", 0) if report.is_file() else 0
        if finished != len(claim_ids):
            tail = (proc.stderr or "").strip().splitlines()[-1:] or ["no output"]
            raise RuntimeError(f"the coverage run of {', '.join(claim_ids)} finished {finished} of {len(claim_ids)} "
                               f"claims (exit {proc.returncode}): {tail[0][:300]}; a partial map would hide faults, "
                               "so none is kept")
        cov = coverage.Coverage(data_file=str(where / "data" / ".coverage"), config_file=str(rc))
        cov.combine(data_paths=[str(where / "data")], keep=False, strict=False)
        data = cov.get_data()
        out = {}
        for f in data.measured_files():
            try:
                rel = Path(f).resolve().relative_to(root.resolve())
            except ValueError:
                continue
            out[str(rel)] = sorted(data.lines(f) or ())
        return out


def coverage_map(module: str, claim_ids: Sequence[str], *, jobs: int = 2, root: Path = ROOT, timeout: float = 1800.0,
                 progress: Callable[[str, int, int], None] | None = None,
                 run_claims: Sequence[str] = (), parallel: int | None = None) -> dict[str, Any]:
    """The coverage map of ``claim_ids``: ``{"claims": {id: {file: [lines]}}, "seconds", "key", "built"}``, the claims
    this tree's map in the cache lacks built (``built``) and added to it. ``module`` is the paper's fault entry point
    (its ``--probe`` runs one claim). ``run_claims`` (two or more) are run together once more, as :data:`RUN`: the
    lines only a run of several claims takes (the runner's pool, its scheduling), which a fault can reach in every
    claim. ``jobs``: the probes' workers (part of the key); ``parallel``: the runs at a time (default ``jobs``)."""
    cache = Cache()
    key = _map_key(root, jobs)
    known = (cache.get_json(NAMESPACE, key) or {}).get("claims", {})
    wanted = list(claim_ids) + ([RUN] if len(run_claims) > 1 else [])
    todo = [cid for cid in wanted if cid not in known]
    t0 = time.perf_counter()
    done: dict[str, dict[str, list[int]]] = dict(known)

    def one(cid: str) -> None:
        done[cid] = _claim_lines(module, list(run_claims) if cid == RUN else [cid], root, timeout, jobs)
        if progress:
            progress(cid, len(done) - len(known), len(todo))

    with ThreadPoolExecutor(max_workers=max(1, parallel or jobs)) as pool:
        list(pool.map(one, todo))
    if todo:
        cache.put_json(NAMESPACE, key, {"claims": done})
    return {"claims": {cid: done[cid] for cid in wanted}, "seconds": round(time.perf_counter() - t0, 1),
            "key": key, "built": todo}


_FUNC = (ast.FunctionDef, ast.AsyncFunctionDef)


def _header(node: ast.stmt) -> tuple[int, int]:
    """The lines of ``node`` that run when it is reached: all of a simple statement, the header (decorators included)
    of a compound one, up to its first inner statement."""
    lo, hi = node.lineno, node.end_lineno or node.lineno
    body = [b for f in ("body", "orelse", "finalbody", "handlers") for b in (getattr(node, f, None) or ())
            if isinstance(b, ast.AST) and hasattr(b, "lineno")]
    if body:
        lo = min([lo] + [d.lineno for d in getattr(node, "decorator_list", ())])
        hi = max(lo, min(b.lineno for b in body) - 1)
    return lo, hi


def _statements(tree: ast.AST) -> list[tuple[ast.stmt, bool]]:
    """Every statement of ``tree`` with whether it runs at import (no enclosing function: module and class level)."""
    out: list[tuple[ast.stmt, bool]] = []

    def visit(node: ast.AST, at_import: bool) -> None:
        inner = at_import and not isinstance(node, (*_FUNC, ast.Lambda))   # a function's body runs when called
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.stmt):
                out.append((child, inner))
            visit(child, inner)
    visit(tree, True)
    return out


def _overlapped(tree: ast.AST, first: int, last: int) -> list[tuple[ast.stmt, bool]]:
    out = []
    for node, at_import in _statements(tree):
        lo, hi = _header(node)
        if lo <= last and first <= hi:
            out.append((node, at_import))
    return out


def _span(source: str, old: str) -> tuple[int, int]:
    start = source.index(old)
    first = source.count("\n", 0, start) + 1
    return first, first + old.count("\n") - (1 if old.endswith("\n") else 0)


def snippet_statements(source: str, old: str) -> set[int] | None:
    """The lines of the statements that the (single) occurrence of ``old`` in ``source`` overlaps: every line of a
    simple statement, the header lines of a compound one (``def``, ``if``, ``for``, ...; not its body). ``None`` when
    ``source`` is not Python."""
    first, last = _span(source, old)
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return None
    out: set[int] = set()
    for node, _ in _overlapped(tree, first, last):
        lo, hi = _header(node)
        out.update(range(lo, hi + 1))
    return out


_PARSED: dict[tuple[str, str], ast.AST | None] = {}   # (file, text) -> its tree: a catalogue's faults share them


def _parse(rel: str, text: str) -> ast.AST | None:
    key = (rel, text)
    if key not in _PARSED:
        try:
            _PARSED[key] = ast.parse(text)
        except SyntaxError:
            _PARSED[key] = None
    return _PARSED[key]


class _Tree:
    """The Python files of the packages under ``root`` (``override``: file -> text instead of the file's), parsed:
    where each name is mentioned."""

    def __init__(self, root: Path, override: Mapping[str, str]):
        self.root, self.files = root, {}
        for pkg in PACKAGES:
            for f in sorted((root / pkg).rglob("*.py")):
                rel = str(f.relative_to(root))
                try:
                    text = override.get(rel) or f.read_text(encoding="utf-8")
                except UnicodeDecodeError:
                    continue
                tree = _parse(rel, text)
                if tree is not None:
                    self.files[rel] = tree

    def mentions(self, names: set[str]) -> Iterator[tuple[str, ast.stmt, bool, ast.AST]]:
        """``(file, innermost statement, at import, node)`` of every mention of ``names``: a name read or bound, an
        attribute, an imported alias, a keyword or parameter, a string that is the name (``getattr(m, "NAME")``; a
        name within prose, a message or a fault's snippet, is no access)."""
        for rel, tree in self.files.items():
            for stmt, at_import in _statements(tree):
                for node in _own_nodes(stmt):
                    hit = ((isinstance(node, ast.Name) and node.id in names)
                           or (isinstance(node, ast.Attribute) and node.attr in names)
                           or (isinstance(node, ast.alias) and (node.name.split(".")[-1] in names
                                                                or node.asname in names))
                           or (isinstance(node, (ast.arg, ast.keyword)) and node.arg in names)
                           or (isinstance(node, ast.Constant) and isinstance(node.value, str)
                               and node.value.strip() in names))
                    if hit:
                        yield rel, stmt, at_import, node


def _own_nodes(stmt: ast.stmt) -> Iterator[ast.AST]:
    """The expression nodes of ``stmt`` itself, not of the statements nested in it."""
    todo = [c for c in ast.iter_child_nodes(stmt) if not isinstance(c, ast.stmt)]
    while todo:
        node = todo.pop()
        yield node
        todo.extend(c for c in ast.iter_child_nodes(node) if not isinstance(c, ast.stmt))


def _is_docstring(stmt: ast.stmt) -> bool:
    return isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Constant) and isinstance(stmt.value.value, str)


def _bound_names(stmt: ast.stmt) -> set[str] | None:
    """The plain names an assignment binds (``None``: it binds something else too, an attribute or a subscript)."""
    targets = (stmt.targets if isinstance(stmt, ast.Assign) else [stmt.target]
               if isinstance(stmt, (ast.AnnAssign, ast.AugAssign)) else None)
    if targets is None:
        return None
    out: set[str] = set()
    for t in targets:
        for node in ast.walk(t):
            if isinstance(node, ast.Name):
                out.add(node.id)
            elif not isinstance(node, (ast.Tuple, ast.List, ast.Starred, ast.Load, ast.Store)):
                return None
    return out or None


def _effect_lines(tree: _Tree, rel: str, stmt: ast.stmt, changed: tuple[int, int] | None,
                  seen: set[tuple[str, int]]) -> dict[str, set[int]] | None:
    """The lines (per file) at which a change of the import-time statement ``stmt`` of ``rel`` (on lines ``changed``,
    ``None``: anywhere in it) can first make a run differ, beyond the import itself; ``None`` when this cannot be said.

    A function's header (its parameters, defaults, annotations) acts when the function is called: the lines of its
    body. An assignment of plain names acts where the names are read: the statements that mention them, followed
    through other import-time statements. Anything else (a decorator, a class header, an import, a call at import)
    cannot be followed."""
    if (rel, stmt.lineno) in seen:
        return {}
    seen.add((rel, stmt.lineno))
    if isinstance(stmt, _FUNC):
        first_body = stmt.body[0].lineno
        if changed is not None and (changed[0] < stmt.lineno or changed[1] >= first_body):
            return None   # a decorator (it rebinds the name), or the body: not a header-only change
        return {rel: set(range(first_body, (stmt.end_lineno or first_body) + 1))}
    names = _bound_names(stmt)
    if not names or names & {"__all__"}:
        return None
    out: dict[str, set[int]] = {}
    for f, use, at_import, node in tree.mentions(names):
        if f == rel and use.lineno == stmt.lineno:
            continue
        if isinstance(node, ast.alias):
            if node.asname not in (None, node.name.split(".")[-1]):
                return None   # imported under another name: its reads are not found by this one
            continue   # an import binds the same object: the reads of the name are mentions too
        if _is_docstring(use) or isinstance(use, (ast.Import, ast.ImportFrom)):
            continue
        if isinstance(use, ast.Assign) and _bound_names(use) == {"__all__"}:
            continue   # the names a star import takes: its reads are found by name
        if at_import and isinstance(use, _FUNC) and getattr(node, "lineno", use.lineno) < use.lineno:
            return None   # a decorator's argument: what it does at import cannot be followed
        if at_import and not (isinstance(use, _FUNC) and _in_body(use, node)):
            more = _effect_lines(tree, f, use, None, seen)
            if more is None:
                return None
            for g, lines in more.items():
                out.setdefault(g, set()).update(lines)
            continue
        lo, hi = _header(use)
        out.setdefault(f, set()).update(range(lo, hi + 1))
    return out


def _in_body(fn: ast.stmt, node: ast.AST) -> bool:
    """Whether ``node`` lies in the body of the function ``fn`` (not in its header: defaults, annotations)."""
    return getattr(node, "lineno", 0) >= fn.body[0].lineno


def claims_reaching(path: str, source: str, old: str, cmap: Mapping[str, Mapping[str, Sequence[int]]],
                    run_after: Mapping[str, Sequence[str]], root: Path | None = None) -> list[str] | None:
    """The claims of ``cmap`` a fault replacing ``old`` in ``path`` (text ``source``) can reach, with the claims tied
    to them by ``run_after`` (both ways, transitively: give only the ties that must run together); ``None`` (every
    claim) when the map cannot tell (not a Python file, or a line only a run of several claims takes).

    A statement that runs at import (a module constant, a function's header) is run by every claim that imports its
    module, yet acts only where its names are read or its function is called: with ``root`` (the tree, whose Python
    files are searched for the mentions), such a fault reaches the claims that ran those lines
    (:func:`_effect_lines`); where they cannot be found (a decorator, a call at import, a renaming import), or no claim
    ran them, it reaches the claims that ran the statement."""
    if not path.endswith(".py"):
        return None
    lines = snippet_statements(source, old)
    if lines is None:
        return None
    alone = set().union(*(set(f.get(path, ())) for c, f in cmap.items() if c != RUN))
    if lines & set(cmap.get(RUN, {}).get(path, ())) - alone:
        return None   # a line only a run of several claims takes: it can reach any claim
    chosen = _ran(cmap, {path: lines})
    if root is not None and chosen:
        first, last = _span(source, old)
        nodes = _overlapped(_parse(path, source), first, last)
        if nodes and all(at_import for _, at_import in nodes):
            tree = _Tree(root, {path: source})
            effect: dict[str, set[int]] | None = {}
            for node, _ in nodes:
                more = _effect_lines(tree, path, node, (first, last), set())
                if more is None:
                    effect = None
                    break
                for g, ls in more.items():
                    effect.setdefault(g, set()).update(ls)
            narrowed = _ran(cmap, effect) if effect else set()
            if narrowed:
                chosen = narrowed
    grow = True
    while grow:
        tied = {d for c in chosen for d in run_after.get(c, ())} | {c for c, ds in run_after.items()
                                                                   if set(ds) & chosen}
        grow = not tied <= chosen
        chosen |= tied
    return [cid for cid in cmap if cid in chosen and cid != RUN]


def _ran(cmap: Mapping[str, Mapping[str, Sequence[int]]], lines: Mapping[str, set[int]]) -> set[str]:
    """The claims of ``cmap`` whose run executed one of ``lines`` (per file)."""
    return {cid for cid, files in cmap.items() if cid != RUN
            and any(ls & set(files.get(f, ())) for f, ls in lines.items())}

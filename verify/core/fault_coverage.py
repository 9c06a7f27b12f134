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
from typing import Any, Callable, Mapping, Sequence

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
                 run_claims: Sequence[str] = ()) -> dict[str, Any]:
    """The coverage map of ``claim_ids``: ``{"claims": {id: {file: [lines]}}, "seconds", "key", "built"}``, the claims
    this tree's map in the cache lacks built (``built``) and added to it. ``module`` is the paper's fault entry point
    (its ``--probe`` runs one claim). ``run_claims`` (two or more) are run together once more, as :data:`RUN`: the
    lines only a run of several claims takes (the runner's pool, its scheduling), which a fault can reach in every
    claim."""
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

    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        list(pool.map(one, todo))
    if todo:
        cache.put_json(NAMESPACE, key, {"claims": done})
    return {"claims": {cid: done[cid] for cid in wanted}, "seconds": round(time.perf_counter() - t0, 1),
            "key": key, "built": todo}


def snippet_statements(source: str, old: str) -> set[int] | None:
    """The lines of the statements that the (single) occurrence of ``old`` in ``source`` overlaps: every line of a
    simple statement, the header lines of a compound one (``def``, ``if``, ``for``, ...; not its body). ``None`` when
    ``source`` is not Python."""
    start = source.index(old)
    first = source.count("\n", 0, start) + 1
    last = first + old.count("\n") - (1 if old.endswith("\n") else 0)
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return None
    out: set[int] = set()
    for node in ast.walk(tree):
        if not isinstance(node, ast.stmt):
            continue
        lo, hi = node.lineno, node.end_lineno or node.lineno
        body = [b for f in ("body", "orelse", "finalbody", "handlers") for b in (getattr(node, f, None) or ())
                if isinstance(b, ast.AST) and hasattr(b, "lineno")]
        if body:   # a compound statement: its header (decorators included) up to its first inner statement
            lo = min([lo] + [d.lineno for d in getattr(node, "decorator_list", ())])
            hi = min(b.lineno for b in body) - 1
            if hi < lo:
                hi = lo
        if lo <= last and first <= hi:
            out.update(range(lo, hi + 1))
    return out


def claims_reaching(path: str, source: str, old: str, cmap: Mapping[str, Mapping[str, Sequence[int]]],
                    run_after: Mapping[str, Sequence[str]]) -> list[str] | None:
    """The claims of ``cmap`` a fault replacing ``old`` in ``path`` (text ``source``) can reach, with the claims tied
    to them by ``run_after`` (both ways, transitively: give only the ties that must run together); ``None`` (every
    claim) when the map cannot tell (not a Python file, or a line only a run of several claims takes)."""
    if not path.endswith(".py"):
        return None
    lines = snippet_statements(source, old)
    if lines is None:
        return None
    chosen = {cid for cid, files in cmap.items() if cid != RUN and lines & set(files.get(path, ()))}
    alone = set().union(*(set(f.get(path, ())) for c, f in cmap.items() if c != RUN))
    if lines & set(cmap.get(RUN, {}).get(path, ())) - alone:
        return None   # a line only a run of several claims takes: it can reach any claim
    grow = True
    while grow:
        tied = {d for c in chosen for d in run_after.get(c, ())} | {c for c, ds in run_after.items()
                                                                   if set(ds) & chosen}
        grow = not tied <= chosen
        chosen |= tied
    return [cid for cid in cmap if cid in chosen and cid != RUN]


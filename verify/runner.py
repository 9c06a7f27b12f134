"""Run claims in dependency order on a process pool, cache their results, write ``results.json``.

A crashing check becomes ``error`` with its message; the run goes on. A claim whose
``requires_capture`` hypothesis fails for the parameters is ``skipped`` with the reason.
Each result is cached under a hash of the code (``verify/``, ``derivations/``), the
parameters, the run depth and the package versions, so a rerun with nothing changed is fast.
"""
from __future__ import annotations

import hashlib
import math
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
import traceback
from concurrent.futures import FIRST_COMPLETED, wait
from dataclasses import dataclass
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path
from typing import Any, Callable, Iterable

from ._jsonable import jsonable
from ._procs import fork_pool
from .params import GameParameters
from .registry import REGISTRY, Context, HypothesisNotMet, MethodResult, Registry, Status, summarize

__all__ = ["RunConfig", "run_claims", "write_json_atomic", "environment", "code_hash", "SCHEMA"]

SCHEMA = 1
ROOT = Path(__file__).resolve().parent.parent
_PACKAGES = ("sympy", "numpy", "scipy", "matplotlib", "jinja2", "tqdm", "python-flint", "casadi",
             "jax", "hj_reachability",
             "cvxpy", "clarabel")


@dataclass(frozen=True)
class RunConfig:
    """How to run: which claims, parameters, depth, workers, where the cache and figures live.

    The depth is ``quick``, the default, or ``thorough`` (larger samples); not both.
    """

    params: GameParameters
    ids: tuple[str, ...] | None = None
    quick: bool = False
    jobs: int = 2
    cache_dir: Path | None = ROOT / ".cache" / "claims"
    figure_dir: Path = ROOT / "reports" / "figures"
    progress: bool = True
    thorough: bool = False

    def __post_init__(self) -> None:
        if self.quick and self.thorough:
            raise ValueError("a run is either quick or thorough, not both")


def code_hash(roots: Iterable[Path] = (ROOT / "verify", ROOT / "derivations")) -> str:
    """SHA-256 over every ``.py`` file of the toolkit (paths and contents)."""
    h = hashlib.sha256()
    for root in roots:
        for path in sorted(Path(root).rglob("*.py")):
            h.update(str(path.relative_to(ROOT)).encode())
            h.update(path.read_bytes())
    return h.hexdigest()


def _versions() -> dict[str, str]:
    out = {}
    for name in _PACKAGES:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            pass
    return out


def _git_commit() -> str | None:
    try:
        r = subprocess.run(["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True, timeout=10)
        commit = r.stdout.strip() if r.returncode == 0 else None
        if commit:
            dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=ROOT,
                                   capture_output=True, text=True, timeout=10).stdout.strip()
            return commit + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        pass
    return None


def environment() -> dict[str, Any]:
    """Python, platform, package versions and git commit, for the reproducibility appendix."""
    return {"python": platform.python_version(), "platform": platform.platform(),
            "packages": _versions(), "git_commit": _git_commit(), "cpu_count": os.cpu_count()}


def write_json_atomic(path: Path, data: Any) -> None:
    """Write JSON to ``path`` through a temporary file and an atomic rename."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=path.name + ".", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            json.dump(data, fh, indent=1, sort_keys=False)
            fh.write("\n")
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


# ----- one claim ----------------------------------------------------------------------------
def _load_checks() -> Registry:
    from . import claims  # noqa: F401  (registers every check)
    return REGISTRY


def run_one(claim_id: str, params: GameParameters, quick: bool, figure_dir: str, thorough: bool = False,
            jobs: int = 2) -> dict[str, Any]:
    """Run one claim's check, isolated: any exception becomes an ``error`` record."""
    registry = _load_checks()
    claim = registry[claim_id]
    t0 = time.perf_counter()
    depth = "quick" if quick else "thorough" if thorough else "default"
    record: dict[str, Any] = {"status": None, "expected": str(claim.expected_for(depth)), "methods": [],
                              "evidence": {}, "errata": [], "figures": [], "derivation": []}
    if claim.check is None:
        reason = claim.expected_reason or "not implemented"
        record.update(status=str(Status.SKIPPED), skip_reason=reason)
        record["methods"] = [{"name": m, "status": "skipped", "detail": "not implemented"} for m in claim.methods]
    elif claim.requires_capture and params.barrier_closes:
        reason = (f"hypothesis fails: the barrier closes for these parameters "
                  f"(rho_v = {params.rho_v:.6g} >= tan(S)/rho_d = {math.tan(params.S) / params.rho_d:.6g}, "
                  f"Lemma 7 / Theorem 4), and this claim assumes capture from everywhere")
        record.update(status=str(Status.SKIPPED), skip_reason=reason, hypothesis_failed=True)
    else:
        ctx = Context(params=params, quick=quick, figure_dir=Path(figure_dir), thorough=thorough, jobs=jobs)
        try:
            Path(figure_dir).mkdir(parents=True, exist_ok=True)
            outcome = claim.check(ctx)
            methods = list(outcome.methods)
            status = summarize(methods, claim.certifying)  # pending methods are listed below but do not count
            methods += [MethodResult(p, Status.SKIPPED, "not implemented yet") for p in claim.pending]
            record.update(status=str(status), methods=[m.to_dict() for m in methods],
                          evidence=jsonable(outcome.evidence),
                          errata=[jsonable({"claim": claim_id, **e}) for e in outcome.errata],
                          figures=list(outcome.figures), derivation=jsonable(outcome.derivation))
            if status is Status.SKIPPED:
                record["skip_reason"] = "; ".join(m.detail for m in methods) or "no method ran"
        except HypothesisNotMet as exc:
            record.update(status=str(Status.SKIPPED), skip_reason=f"hypothesis fails: {exc}", hypothesis_failed=True)
        except Exception as exc:  # isolate the failure; the rest of the run goes on
            tb = traceback.format_exc(limit=8)
            record.update(status=str(Status.ERROR), error=f"{type(exc).__name__}: {exc}", traceback=tb,
                          methods=[{"name": "check", "status": "error", "detail": f"{type(exc).__name__}: {exc}"}])
    record["seconds"] = round(time.perf_counter() - t0, 4)
    return record


# ----- the cache ----------------------------------------------------------------------------
def _cache_key(claim_id: str, cfg: RunConfig, code: str, versions: dict[str, str]) -> str:
    blob = json.dumps({"claim": claim_id, "code": code, "params": cfg.params.to_dict(), "quick": cfg.quick,
                       "thorough": cfg.thorough, "versions": versions, "python": platform.python_version(), "schema": SCHEMA},
                      sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()[:32]


def _record_digest(record: dict[str, Any]) -> str:
    return hashlib.sha256(json.dumps(record, sort_keys=True, default=str).encode()).hexdigest()


#: the fields a cached record must have, with their types
_RECORD_FIELDS = {"status": str, "expected": str, "methods": list, "evidence": dict, "errata": list, "figures": list}


def _valid_record(record: Any) -> bool:
    """The schema of a run record: the fields and types of :data:`_RECORD_FIELDS`, a known status, methods as dicts."""
    if not isinstance(record, dict):
        return False
    if any(not isinstance(record.get(k), t) for k, t in _RECORD_FIELDS.items()):
        return False
    statuses = {str(s) for s in Status}
    return (record["status"] in statuses and record["status"] != str(Status.ERROR)
            and all(isinstance(m, dict) and m.get("status") in statuses for m in record["methods"])
            and all(isinstance(f, str) for f in record["figures"]))


def _cache_get(cfg: RunConfig, key: str) -> dict[str, Any] | None:
    """A cached record, or ``None`` if there is none or it fails the schema or its digest (a damaged or hand-edited
    file is recomputed, never reported)."""
    if cfg.cache_dir is None:
        return None
    path = Path(cfg.cache_dir) / f"{key}.json"
    try:
        blob = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not (isinstance(blob, dict) and set(blob) == {"record", "digest"} and _valid_record(blob["record"])
            and blob["digest"] == _record_digest(blob["record"])):
        return None
    record = blob["record"]
    if not all((Path(cfg.figure_dir) / f).exists() for f in record["figures"]):
        return None  # a figure was deleted: recompute
    return record


def _cache_put(cfg: RunConfig, key: str, record: dict[str, Any]) -> None:
    if cfg.cache_dir is None or record.get("status") == str(Status.ERROR):
        return  # never cache crashes
    stored = json.loads(json.dumps(record))   # the digest is of what is read back (int keys become strings)
    write_json_atomic(Path(cfg.cache_dir) / f"{key}.json", {"record": stored, "digest": _record_digest(stored)})


# ----- the run ------------------------------------------------------------------------------
def _progress(total: int, enabled: bool):
    try:
        from tqdm import tqdm
        return tqdm(total=total, desc="claims", unit="claim", disable=not enabled, file=sys.stderr,
                    dynamic_ncols=True)
    except ImportError:  # pragma: no cover
        class _Null:
            def update(self, n=1): pass
            def set_postfix_str(self, s): pass
            def close(self): pass
        return _Null()


def run_claims(cfg: RunConfig, on_result: Callable[[str, dict], None] | None = None) -> dict[str, Any]:
    """Run the selected claims and return the ``results.json`` document (not yet written)."""
    registry = _load_checks()
    t_start = time.perf_counter()
    started = datetime.now(timezone.utc).isoformat(timespec="seconds")
    order = registry.order(cfg.ids)
    code, versions = code_hash(), _versions()
    records: dict[str, dict[str, Any]] = {}
    keys = {cid: _cache_key(cid, cfg, code, versions) for cid in order}
    bar = _progress(len(order), cfg.progress)
    hits = 0

    def finish(cid: str, record: dict[str, Any], cached: bool) -> None:
        nonlocal hits
        record["cached"] = cached
        hits += cached
        if not cached:
            _cache_put(cfg, keys[cid], record)
        records[cid] = record
        bar.set_postfix_str(f"{cid}: {record['status']}")
        bar.update(1)
        if on_result:
            on_result(cid, record)

    todo = []
    for cid in order:
        hit = _cache_get(cfg, keys[cid])
        if hit is not None:
            finish(cid, hit, True)
        else:
            todo.append(cid)

    chosen = set(order)
    deps = {cid: [d for d in registry[cid].depends if d in chosen] for cid in todo}
    fig = str(cfg.figure_dir)
    if cfg.jobs <= 1 or len(todo) <= 1:
        for cid in todo:
            finish(cid, run_one(cid, cfg.params, cfg.quick, fig, thorough=cfg.thorough, jobs=cfg.jobs), False)
    else:
        pending = list(todo)
        running: dict[Any, str] = {}
        with fork_pool(cfg.jobs) as pool:
            while pending or running:
                ready = [c for c in pending if all(d in records for d in deps[c])]
                for cid in ready:
                    pending.remove(cid)
                    running[pool.submit(run_one, cid, cfg.params, cfg.quick, fig, thorough=cfg.thorough,
                                         jobs=cfg.jobs)] = cid
                if not running:
                    raise RuntimeError(f"cannot schedule claims {pending}: unmet dependencies")
                done, _ = wait(list(running), return_when=FIRST_COMPLETED)
                for fut in done:
                    cid = running.pop(fut)
                    try:
                        record = fut.result()
                    except Exception as exc:  # the worker itself died
                        record = {"status": str(Status.ERROR), "expected": str(registry[cid].expected_for(
                            "quick" if cfg.quick else "thorough" if cfg.thorough else "default")),
                                  "methods": [], "evidence": {}, "errata": [], "figures": [],
                                  "derivation": [], "error": f"worker failed: {exc!r}", "seconds": 0.0}
                    finish(cid, record, False)
    bar.close()

    claims_out = {}
    for cid in [c for c in registry.ids() if c in chosen]:  # catalogue order; `depends` gives the graph
        rec = records[cid]
        claims_out[cid] = {"status": rec["status"], "expected": rec["expected"], **registry[cid].metadata(),
                           **{k: v for k, v in rec.items() if k not in ("status", "expected")}}
    errata = [e for cid in claims_out for e in records[cid].get("errata", [])]
    total = time.perf_counter() - t_start
    return {
        "schema": SCHEMA,
        "paper": "Image Feedback based Optimal Control and the Value of Information in a Differential Game",
        "parameters": cfg.params.to_dict(),
        "run": {"quick": cfg.quick, "thorough": cfg.thorough, "jobs": cfg.jobs, "only": list(cfg.ids) if cfg.ids else None,
                "started": started, "finished": datetime.now(timezone.utc).isoformat(timespec="seconds")},
        "claims": claims_out,
        "errata": errata,
        "environment": environment(),
        "timing": {"total_seconds": round(total, 3),
                   "claim_seconds": round(sum(r.get("seconds", 0.0) for r in records.values() if not r.get("cached")), 3),
                   "cache_hits": hits, "claims_run": len(order) - hits},
    }


def unexpected(results: dict[str, Any]) -> list[tuple[str, str, str]]:
    """Claims whose status differs from the registry's expectation.

    A claim skipped because its hypotheses fail for the given parameters is not a
    deviation. Returns ``(id, status, expected)`` triples.
    """
    out = []
    for cid, rec in results["claims"].items():
        if rec["status"] != rec["expected"] and not rec.get("hypothesis_failed"):
            out.append((cid, rec["status"], rec["expected"]))
    return out

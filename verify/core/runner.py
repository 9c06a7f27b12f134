"""Run claims in dependency order on a process pool, cache their results, write ``results.json``.

The runner is generic: it knows claims, checks and records (:mod:`verify.core`), not the paper.
A crashing check becomes ``error`` with its message; the run goes on. So does a check that reports
a method the catalogue does not declare for its claim (a typo there could otherwise turn a certified
claim into a verified one). A claim one of whose ``requires`` hypotheses (registered by the
catalogue) fails for the parameters is ``skipped`` with the hypothesis's reason. Each result is a
:class:`~verify.core.RunRecord`, validated when written and when read back from the one cache
(:mod:`verify.core.cache`, namespace ``claims``), keyed by the code of the claim's check (its module and
everything it imports), the parameters, the run depth and the package versions, so a rerun with nothing
changed is fast and a change to one claim's module reruns that claim alone.
"""
from __future__ import annotations

import hashlib
import json
import math
import sys
import time
import traceback
from concurrent.futures import FIRST_COMPLETED, wait
from dataclasses import dataclass, replace
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping

from verify.core.cache import DEFAULT_ROOT, Cache, run_root
from verify.core.io import PACKAGES, ROOT, environment, write_json_atomic
from verify.core.jsonable import jsonable
from verify.core.procs import fork_pool
from verify.core.context import Context
from verify.core.evidence import certificates_of, power_of
from verify.core.records import Erratum, MethodResult, Outcome, RecordError, RunRecord
from verify.core.registry import Claim, HypothesisNotMet, HypothesisVerdict, Registry, load_claims
from verify.core.results import SCHEMA, ClaimResult, Results, typed_claims
from verify.core.findings import finding_problems, finding_rule_self_test, finding_states
from verify.core.reproduce import reproduction_problems, reproduction_self_test
from verify.core.rules import (apply_empty_sample_rule, empty_sample_problem, erratum_rule_problems, rule_self_test,
                               rule_violations, summarize)
from verify.core.status import Status

__all__ = ["RunConfig", "run_claims", "run_one", "run_cached", "progress_bar", "unexpected", "write_json_atomic", "environment", "code_hash",
           "SCHEMA", "ROOT"]


@dataclass(frozen=True)
class RunConfig:
    """How to run: which claims, parameters, depth, workers, where the cache and figures live.

    The depth is ``quick``, the default, or ``thorough`` (larger samples); not both.
    """

    params: Any
    ids: tuple[str, ...] | None = None
    quick: bool = False
    jobs: int = 2
    cache_dir: Path | None = DEFAULT_ROOT   # the one cache's root (records under its ``claims`` namespace); None: off
    figure_dir: Path | None = ROOT / "reports" / "figures"   # None: no figures (a record without any, keyed apart)
    progress: bool = True
    thorough: bool = False
    variants: bool = True   # see Context.variants (the atlas runs each cell's parameters alone)
    cheapest_first: bool = False   # the fault probe: the cheapest ready claim first (its first deviation soonest)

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


# ----- one claim ----------------------------------------------------------------------------
def _load_checks() -> Registry:
    return load_claims()  # the paper's claim modules, named by its distribution's entry point


def _depth(quick: bool, thorough: bool) -> str:
    return "quick" if quick else "thorough" if thorough else "default"


def _crash(expected: Status, message: str, tb: str | None = None, **kept: Any) -> RunRecord:
    """An ``error`` record: the message as the one method ``check`` and as ``error``."""
    methods = list(kept.pop("methods", [])) + [MethodResult("check", Status.ERROR, message)]
    return RunRecord(Status.ERROR, expected, methods=methods, error=message, traceback=tb, **kept)


def _as_erratum(e: Erratum | Mapping[str, Any]) -> Erratum:
    return e if isinstance(e, Erratum) else Erratum.from_dict(e)


def _from_outcome(registry: Registry, claim: Claim, expected: Status, outcome: Outcome) -> RunRecord:
    """The record of a check that returned: its methods summarized, or ``error`` if it broke the catalogue's contract."""
    if not isinstance(outcome, Outcome):
        return _crash(expected, f"the check returned {type(outcome).__name__}, not an Outcome")
    methods = apply_empty_sample_rule(outcome.methods, claim.sampled)   # no pass over nothing
    errata = [_as_erratum(e).for_claim(claim.id) for e in outcome.errata]
    detail = f"not implemented yet: {claim.pending_detail}" if claim.pending_detail else "not implemented yet"
    listed = methods + [MethodResult(p, Status.SKIPPED, detail) for p in claim.pending
                        if not any(m.name == p for m in methods)]
    status = summarize(listed, claim.certifying, claim.pending)  # a pending method keeps the claim from passing
    kept = dict(methods=listed, evidence=jsonable(outcome.evidence), errata=errata,
                figures=jsonable([f for f in outcome.figures if f is not None]),   # None: not drawn (no figure_dir)
                derivation=jsonable(outcome.derivation))
    problems = []
    undeclared = claim.undeclared(m.name for m in methods)
    if undeclared:
        problems.append(f"the check reported method(s) {', '.join(map(repr, undeclared))} that the catalogue does not "
                        f"declare for {claim.id!r} (declared: {', '.join(claim.methods) or 'none'})")
    strays = sorted({e.claim for e in errata if e.claim not in registry})
    if strays:
        problems.append(f"erratum for unknown claim id(s) {', '.join(map(repr, strays))}")
    if problems:
        return _crash(expected, "catalogue mismatch: " + "; ".join(problems), **kept)
    problems = erratum_rule_problems(claim.id, status, errata, corrected=claim.corrects is not None)
    if problems:
        return _crash(expected, "the erratum rule is broken: " + "; ".join(problems), **kept)
    return RunRecord(status, expected, **kept,
                     skip_reason=("; ".join(m.detail for m in listed) or "no method ran") if status is Status.SKIPPED else None)


def _hypothesis_skip(expected: Status, v: HypothesisVerdict) -> RunRecord:
    """The ``skipped`` record of a claim whose hypothesis ``v`` fails by its test or by its independent judgment.

    The skip names the hypothesis and both answers; where they disagree it says the test (or the catalogue) is wrong,
    and the record deviates (:func:`verify.core.deviates`): a wrong hypothesis test never passes as a skip.
    """
    name = f"hypothesis {v.name!r}" if v.name != "the check's own" else "the check's own hypothesis"
    if not v.test_fails:   # the test says it holds, the re-check that it fails: not run outside its hypothesis
        return RunRecord(Status.SKIPPED, expected, hypothesis_recheck="fails", skip_reason=(
            f"{name}: its test says it holds, but the independent re-check says it fails ({v.how}): the hypothesis "
            f"test is wrong, and the claim is not run outside its hypothesis"))
    reason = f"hypothesis fails: {v.reason} [{name}"
    if v.recheck == "fails":
        reason += f"; the independent re-check agrees: {v.how}]"
    elif v.recheck == "holds":
        reason += (f"; but it holds by the independent judgment: {v.how}: the hypothesis test is wrong (or the "
                   f"catalogue), and the claim that assumes it did not run]")
    else:
        reason += "; no independent re-check]"
    return RunRecord(Status.SKIPPED, expected, skip_reason=reason, hypothesis_failed=True, hypothesis_recheck=v.recheck)


def _run(registry: Registry, claim: Claim, expected: Status, ctx: Context) -> RunRecord:
    """The record of one claim's check (no timing), every failure inside it turned into a record."""
    if claim.check is None:
        return RunRecord(Status.SKIPPED, expected, skip_reason=claim.expected_reason or "not implemented",
                         methods=[MethodResult(m, Status.SKIPPED, "not implemented") for m in claim.methods])
    try:
        verdict = registry.judge(claim, ctx.params)
    except Exception as exc:  # an unregistered or crashing hypothesis test or re-check
        return _crash(expected, f"{type(exc).__name__}: {exc}", traceback.format_exc(limit=8))
    if verdict is not None:
        return _hypothesis_skip(expected, verdict)
    try:
        if ctx.figure_dir is not None:
            Path(ctx.figure_dir).mkdir(parents=True, exist_ok=True)
        return _from_outcome(registry, claim, expected, claim.check(ctx))
    except HypothesisNotMet as exc:   # a hypothesis the check decides itself: no re-check, but the reference pins it
        reference = registry.reference_verdict(ctx.params)
        return _hypothesis_skip(expected, HypothesisVerdict("the check's own", str(exc), *(reference or (None, ""))))
    except Exception as exc:  # isolate the failure; the rest of the run goes on
        return _crash(expected, f"{type(exc).__name__}: {exc}", traceback.format_exc(limit=8))


def run_one(claim_id: str, params: Any, quick: bool, figure_dir: str | None, thorough: bool = False,
            jobs: int = 2, variants: bool = True) -> dict[str, Any]:
    """Run one claim's check, isolated: any exception becomes an ``error`` record.

    Parameters
    ----------
    claim_id : str
        A catalogue id.
    params : Any
        The game (the check sees its canonical form, :meth:`~verify.core.Registry.canonical`).
    quick, thorough : bool
        The run depth (at most one set).
    figure_dir : str or None
        Where the check writes its figures (``None``: it draws none; the verdict is the same).
    jobs : int
        Worker processes the check may use inside itself.
    variants : bool
        Whether a check may add parameter sets of its own (:attr:`~verify.core.Context.variants`).

    Returns
    -------
    dict
        The JSON form of the claim's :class:`~verify.core.RunRecord`.
    """
    registry = _load_checks()
    claim = registry[claim_id]
    t0 = time.perf_counter()
    expected = claim.expected_for(_depth(quick, thorough))
    params = registry.canonical(params)   # the checks see the canonical form only: no verdict depends on the units
    ctx = Context(params=params, quick=quick, figure_dir=None if figure_dir is None else Path(figure_dir),
                  thorough=thorough, jobs=jobs, variants=variants)
    record = _run(registry, claim, expected, ctx)
    record.seconds = round(time.perf_counter() - t0, 4)
    try:
        record.validate()
        certificates_of(record.evidence), power_of(record.evidence)   # the evidence's reserved parts
        out = record.to_dict()
        json.dumps(out)   # the record must be writable as it is
    except (RecordError, TypeError, ValueError) as exc:  # a check produced something outside the schema
        out = _crash(expected, f"the record does not follow the schema: {type(exc).__name__}: {exc}",
                     seconds=record.seconds).to_dict()
    return out


# ----- the cache ----------------------------------------------------------------------------
def _cache(cfg: RunConfig) -> Cache:
    return Cache(cfg.cache_dir)


def _cache_key(claim: Claim, cfg: RunConfig, registry: Registry | None = None) -> str:
    """The claim record's key in the one cache (namespace ``claims``): the claim, the parameters, the depth and the
    code that decides the record: its check's module, the modules of its hypotheses, their re-checks and the
    canonical form (:meth:`~verify.core.Registry.hook_modules`), everything those import, and the runner's rules."""
    module = getattr(claim.check, "__module__", None)
    hooks = (registry or _load_checks()).hook_modules(claim)
    return _cache(cfg).key("claims", {"claim": claim.id, "params": cfg.params.to_dict(), "quick": cfg.quick,
                                      "thorough": cfg.thorough, "schema": SCHEMA,
                                      **({} if cfg.variants else {"variants": False}),
                                      **({} if cfg.figure_dir is not None else {"figures": False})},
                           code=tuple(m for m in (module, *hooks, __name__) if m), packages=PACKAGES)


def _trusted(record: Any, claim: Claim, expected: Status, registry: Registry) -> RunRecord | None:
    """``record`` read back as a :class:`RunRecord` if it follows the schema and agrees with the catalogue, else ``None``.

    Besides the schema: never an ``error``; the expected status is the catalogue's; every method is declared;
    every erratum names a known claim; and the status is the summary of the methods (a hand-edited status
    with a recomputed digest is still caught).
    """
    try:
        rec = RunRecord.from_dict(record)
        certificates_of(rec.evidence), power_of(rec.evidence)
    except (RecordError, TypeError, ValueError):
        return None
    if rec.status is Status.ERROR or rec.expected is not expected:
        return None
    if claim.undeclared(m.name for m in rec.methods) or any(e.claim not in registry for e in rec.errata):
        return None
    if any(empty_sample_problem(m, claim.sampled) for m in rec.methods):
        return None
    if summarize(rec.methods, claim.certifying, claim.pending) is not rec.status:
        return None
    if erratum_rule_problems(claim.id, rec.status, rec.errata, corrected=claim.corrects is not None):
        return None
    return rec


def _cache_get(cfg: RunConfig, key: str, claim: Claim, registry: Registry) -> dict[str, Any] | None:
    """A cached record, or ``None`` if there is none or it fails its digest, the schema or the catalogue
    (see :func:`_trusted`): a damaged or hand-edited file is recomputed, never reported."""
    expected = claim.expected_for(_depth(cfg.quick, cfg.thorough))
    record = _cache(cfg).get_json("claims", key, valid=lambda r: _trusted(r, claim, expected, registry) is not None)
    if record is None:
        return None
    if cfg.figure_dir is not None and not all((Path(cfg.figure_dir) / f["file"]).exists()
                                              for f in record.get("figures", ())):
        return None  # a figure was deleted: recompute
    return record


def _cache_put(cfg: RunConfig, key: str, record: dict[str, Any]) -> None:
    if record.get("status") == str(Status.ERROR):
        return  # never cache crashes
    RunRecord.from_dict(json.loads(json.dumps(record)))   # the schema on write, as on read (raises on a malformed one)
    _cache(cfg).put_json("claims", key, record)


def run_cached(claim_id: str, cfg: RunConfig) -> dict[str, Any]:
    """One claim's record for ``cfg``: a trusted cached record if there is one, else run here and cached.

    The same cache, key and trust rules as :func:`run_claims`. The record's ``cached`` says which it was.
    """
    with run_root(cfg.cache_dir):   # the OCP and HJI entries follow the run's cache (and its --no-cache) too
        return _run_cached(claim_id, cfg)


def _run_cached(claim_id: str, cfg: RunConfig) -> dict[str, Any]:
    registry = _load_checks()
    cfg = replace(cfg, params=registry.canonical(cfg.params))   # one game in any units is one cache entry
    key = _cache_key(registry[claim_id], cfg, registry)
    hit = _cache_get(cfg, key, registry[claim_id], registry)
    if hit is not None:
        hit["cached"] = True
        return hit
    record = run_one(claim_id, cfg.params, cfg.quick, None if cfg.figure_dir is None else str(cfg.figure_dir),
                     thorough=cfg.thorough, jobs=cfg.jobs,
                     variants=cfg.variants)
    record["cached"] = False
    _cache_put(cfg, key, record)
    return record


# ----- the run ------------------------------------------------------------------------------
def progress_bar(total: int, enabled: bool, desc: str = "claims", unit: str = "claim"):
    """A progress bar on stderr (tqdm; a stand-in that does nothing without it): the runner's and the atlas's."""
    try:
        from tqdm import tqdm   # lazily: optional (the stand-in below without it)
        return tqdm(total=total, desc=desc, unit=unit, disable=not enabled, file=sys.stderr, dynamic_ncols=True)
    except ImportError:  # pragma: no cover
        class _Null:
            def update(self, n=1): pass
            def set_postfix_str(self, s): pass
            def close(self): pass
        return _Null()


def _durations_path(cfg: RunConfig, depth: str) -> Path | None:
    return None if cfg.cache_dir is None else Path(cfg.cache_dir) / "durations" / f"{depth}.json"


def _durations(cfg: RunConfig, depth: str) -> dict[str, float]:
    """Each claim's seconds in the last run at this depth (any code version), for scheduling; ``{}`` if none."""
    path = _durations_path(cfg, depth)
    try:
        data = json.loads(path.read_text(encoding="utf-8")) if path is not None else {}
    except (OSError, ValueError):
        return {}
    if not isinstance(data, dict):
        return {}
    return {k: float(v) for k, v in data.items() if isinstance(k, str) and isinstance(v, (int, float))
            and math.isfinite(v) and v >= 0}


def _remember_durations(cfg: RunConfig, depth: str, records: dict[str, dict[str, Any]]) -> None:
    path = _durations_path(cfg, depth)
    if path is None:
        return
    known = _durations(cfg, depth)
    known.update({cid: float(r["seconds"]) for cid, r in records.items()
                  if not r.get("cached") and isinstance(r.get("seconds"), (int, float))})
    try:
        write_json_atomic(path, known)
    except OSError:
        pass   # a scheduling hint: never fail a run over it


def _upward_rank(registry: Registry, ids: list[str], seconds: dict[str, float]) -> dict[str, float]:
    """Longest path (in expected seconds) from each claim through the claims that depend on it, within ``ids``: the
    list-scheduling priority. A claim's seconds are its last measured ones, else its catalogue ``cost``."""
    chosen = set(ids)
    users: dict[str, list[str]] = {c: [] for c in ids}
    for c in ids:
        for d in registry[c].run_after:
            if d in chosen:
                users[d].append(c)
    rank: dict[str, float] = {}
    for c in reversed(registry.order(ids)):   # dependents first
        own = seconds.get(c, registry[c].cost)
        rank[c] = own + max((rank[u] for u in users[c]), default=0.0)
    return rank


def run_claims(cfg: RunConfig, on_result: Callable[[str, dict], None] | None = None) -> dict[str, Any]:
    """Run the selected claims and return the ``results.json`` document (not yet written).

    First the registry's rules are tested on known cases (:func:`verify.core.rule_self_test`): a broken status or
    deviation rule stops the run instead of judging it.
    """
    with run_root(cfg.cache_dir):   # the OCP and HJI entries follow the run's cache (and its --no-cache) too
        return _run_claims(cfg, on_result)


def _run_claims(cfg: RunConfig, on_result: Callable[[str, dict], None] | None = None) -> dict[str, Any]:
    rule_self_test()
    finding_rule_self_test()
    reproduction_self_test()
    registry = _load_checks()
    given = cfg.params
    cfg = replace(cfg, params=registry.canonical(given))   # what the checks see and the cache keys (any units: one entry)
    _cache(cfg).usable("claims")   # before the workers fork: an unusable cache is found, and warned about, once
    t_start = time.perf_counter()
    started = datetime.now(timezone.utc).isoformat(timespec="seconds")
    order = registry.order(cfg.ids)
    depth = _depth(cfg.quick, cfg.thorough)
    records: dict[str, dict[str, Any]] = {}
    keys = {cid: _cache_key(registry[cid], cfg, registry) for cid in order}
    bar = progress_bar(len(order), cfg.progress)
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
        hit = _cache_get(cfg, keys[cid], registry[cid], registry)
        if hit is not None:
            finish(cid, hit, True)
        else:
            todo.append(cid)

    chosen = set(order)
    deps = {cid: [d for d in registry[cid].run_after if d in chosen] for cid in todo}
    fig = None if cfg.figure_dir is None else str(cfg.figure_dir)
    if cfg.jobs <= 1 or len(todo) <= 1:
        for cid in todo:
            finish(cid, run_one(cid, cfg.params, cfg.quick, fig, thorough=cfg.thorough, jobs=cfg.jobs), False)
    else:
        pending = list(todo)
        running: dict[Any, str] = {}
        seconds = _durations(cfg, depth)
        # a probe stops at its first deviation: the cheapest first, so a fault a cheap check catches ends in seconds
        rank = ({c: -seconds.get(c, registry[c].cost) for c in todo} if cfg.cheapest_first
                else _upward_rank(registry, todo, seconds))
        with fork_pool(cfg.jobs) as pool:
            while pending or running:
                # one claim per free worker, the longest remaining chain first (a FIFO queue would run them in
                # catalogue order and leave a long claim for last)
                ready = sorted((c for c in pending if all(d in records for d in deps[c])), key=lambda c: -rank[c])
                for cid in ready[:max(0, cfg.jobs - len(running))]:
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
                        record = RunRecord(Status.ERROR, registry[cid].expected_for(depth),
                                           error=f"worker failed: {exc!r}").to_dict()
                    finish(cid, record, False)
    bar.close()
    _remember_durations(cfg, depth, records)

    claims_out: dict[str, ClaimResult] = {}
    for cid in [c for c in registry.ids() if c in chosen]:  # catalogue order; `depends` gives the graph
        rec = records[cid]
        claims_out[cid] = ClaimResult.from_dict(cid, {   # the schema on write, as on read (load_results)
            "status": rec["status"], "expected": rec["expected"],
            "expected_methods": {n: str(st) for n, st in registry[cid].expected_methods_for(depth).items()},
            **registry[cid].strength_pins(depth), **registry[cid].metadata(), **{k: v for k, v in rec.items() if k not in ("status", "expected")}})
    claims_json = {cid: c.to_dict() for cid, c in claims_out.items()}
    total = time.perf_counter() - t_start
    return Results(
        schema=SCHEMA,
        paper=registry.paper,
        parameters=given.to_dict(),
        run={"quick": cfg.quick, "thorough": cfg.thorough, "jobs": cfg.jobs, "only": list(cfg.ids) if cfg.ids else None,
             "started": started, "finished": datetime.now(timezone.utc).isoformat(timespec="seconds"),
             "rule_violations": rule_violations(claims_json) + finding_problems(
                 registry.findings, claims_json, corrected=[c for c in claims_json if registry[c].corrects])
                 + reproduction_problems(registry.reproducers, claims_json, cfg.params),
             "canonical_parameters": cfg.params.to_dict(), "units": registry.units},
        claims=claims_out,
        errata=tuple(e for c in claims_out.values() for e in c.errata),
        findings=tuple(finding_states(registry.findings, claims_json)),
        environment=environment(),
        timing={"total_seconds": round(total, 3),
                "claim_seconds": round(sum(r.get("seconds", 0.0) for r in records.values() if not r.get("cached")), 3),
                "cache_hits": hits, "claims_run": len(order) - hits},
    ).to_dict()


def unexpected(results: Results | Mapping[str, Any]) -> list[tuple[str, str, str]]:
    """Claims and methods whose status differs from the registry's expectation (:func:`verify.core.deviates`).

    ``results`` is the typed document (:func:`verify.core.results.load_results`) or its JSON form (its claims read
    through :func:`verify.core.results.typed_claims`). A claim skipped because its hypotheses fail for the given parameters is not a
    deviation. Returns ``(id, status, expected)`` triples: a claim's own, then one ``(id/method, ...)`` per
    deviating method (:func:`verify.core.method_deviations`).
    """
    claims = results.claims if isinstance(results, Results) else typed_claims(results["claims"])
    out = []
    for cid, rec in claims.items():
        if not rec.deviates():
            continue
        if str(rec.status) != str(rec.expected):
            out.append((cid, str(rec.status), str(rec.expected)))
        out.extend((f"{cid}/{name}", st, exp) for name, st, exp in rec.method_deviations())
    return out

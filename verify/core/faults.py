"""Fault injection: does the pipeline catch small code faults? (``make faults``; issue 15, "Checks that can fail").

A :class:`Fault` is one small, plausible code change (a sign flip, a constant off by 1%, a strict test made
non-strict, swapped arguments) given as an exact text replacement in one file of the toolkit. :func:`run_faults`
applies each fault to a temporary copy of the tree (``verify/``, ``derivations/``, the report templates and
``pyproject.toml``) and runs the pipeline there at ``--quick`` depth without the cache. A fault is *detected* when
the run deviates: a claim or one of its methods ends otherwise than the catalogue expects, or a check crashes
(``error``), or the package no longer imports. The unit tests are not counted: this measures the checks.

A paper's catalogue (this one's: :mod:`verify.paper.fault_catalogue`, run by ``python -m verify.paper.faults``) is written by hand; mutmut is not used. Its operators mutate every
token and judge each mutant by the test suite, where this harness judges by the pipeline (about a minute a fault):
the faults that matter here (a surface moved by 1%, a boundary test made non-strict, a derived term's sign) would be
a few among thousands of mutants, most of them in printing and plumbing code.

By default a run stops at the first deviation (the probe, :func:`probe`, calls the runner's own ``run_claims`` and
applies the runner's own :func:`~verify.core.deviates` to each record as it finishes, then ends the whole process
group); ``--full`` runs every claim and records every deviation. The unmodified copy is run first (the *baseline*):
it must not deviate, or every fault would look detected.

The report (``reports/faults.json``) gives the detection rate overall and per module, each fault's outcome and the
claims that caught it, and every survivor with its documented reason (``Fault.survives``: an equivalent fault, or a
blind spot naming the check that should catch it) or, when none is documented, says so.

``python -m verify.paper.faults [--only ID ...] [--sample K] [--full] [--json PATH] [--jobs N]``. Every option is
checked before any work (exit 2, naming the option and what it allows). ``--jobs N`` probes run at once
(:func:`run_probes`), each running its claims in series. A SIGTERM or a Ctrl-C (SIGINT) ends the
running probes' process groups and removes the temporary trees, then exits with 128 + the signal.
"""
from __future__ import annotations

import argparse
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import threading
import time
from contextlib import contextmanager
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Callable, Iterable, Iterator, Mapping, Sequence

from verify.core.cache import PURE_CACHE_ENV
from verify.core.fault_coverage import claims_reaching, coverage_map
from verify.core.io import ROOT, write_json_atomic
from verify.core.procs import die_with_parent, max_workers
from verify.core.registry import UnknownClaimError, load_claims
from verify.core.rules import deviates, method_deviations
from verify.core.runner import RunConfig, code_hash, progress_bar, run_claims

__all__ = ["Fault", "FaultSpec", "FaultError", "Interrupted", "catalogue", "apply_fault", "copy_tree", "run_fault",
           "run_faults", "probe", "main"]

SCHEMA = 1
#: the parts of the tree a pipeline run reads
TREE = ("verify", "derivations", "reports/templates", "pyproject.toml")
#: the exit code of a probe that saw a deviation, and of one whose run matched every expectation
DETECTED, CLEAN = 1, 0
#: the exit code of a refused option
USAGE = 2


class FaultError(ValueError):
    """A fault does not apply: its snippet is not found exactly once in its file."""


class Interrupted(BaseException):
    """A SIGTERM or SIGINT stopped the harness; the probes and temporary trees are already gone.

    A ``BaseException``, as ``KeyboardInterrupt``: no ``except Exception`` on the way up may take it for a fault's
    failure.

    Parameters
    ----------
    signum : int
        The signal's number (the exit code is ``128 + signum``).
    """

    def __init__(self, signum: int):
        super().__init__(signum)
        self.signum = signum


#: worker processes per fault probe: probes run their claims in series (no pool to start), ``--jobs`` of them at a
#: time, which keeps both cores busy also while a probe runs one claim
PROBE_JOBS = 1


class _Scratch:
    """What a run has started and must not leave behind: the probes' process groups and the temporary trees.

    The probe runs in its own session, so that ending its process group (its pool workers) spares the harness; so
    no signal to the harness, not even a Ctrl-C at the terminal, reaches it: :meth:`on_signal` kills its group and
    removes the trees, then raises :class:`Interrupted`. :meth:`hold` delays a signal while something is started
    and registered.
    """

    def __init__(self) -> None:
        self.groups: set[int] = set()
        self.trees: set[str] = set()
        self.holding = 0
        self.pending: int | None = None
        self.stopping = False

    def reset(self) -> None:
        """Forget an earlier run's signal (a command line called twice in one process)."""
        self.holding, self.pending, self.stopping = 0, None, False

    @contextmanager
    def hold(self) -> Iterator[None]:
        """Delay a signal to the end of the block: between ``fork`` and registering the probe's pid, or
        ``mkdtemp`` and registering the tree, the cleanup would not know them."""
        self.holding += 1
        try:
            yield
        finally:
            self.holding -= 1
            if self.pending is not None and not self.holding and not self.stopping:
                self.stop(self.pending)

    def on_signal(self, signum: int, frame: Any) -> None:
        """The handler of SIGTERM and SIGINT while the harness runs."""
        if self.stopping:   # a second Ctrl-C must not interrupt the first one's cleanup
            return
        if self.holding:
            self.pending = signum
            return
        self.stop(signum)

    def stop(self, signum: int) -> None:
        """End everything started (:meth:`clean`) and raise :class:`Interrupted`; later signals are ignored."""
        self.stopping = True
        self.clean()
        raise Interrupted(signum)

    def clean(self) -> None:
        """Kill every registered process group and remove every registered tree (idempotent)."""
        for pgid in list(self.groups):
            _kill_group(pgid)
        for tree in list(self.trees):
            shutil.rmtree(tree, ignore_errors=True)
        self.groups.clear()
        self.trees.clear()


_SCRATCH = _Scratch()


def _kill_group(pgid: int) -> None:
    try:   # the probe's pool workers are in its process group
        os.killpg(pgid, signal.SIGKILL)
    except (ProcessLookupError, PermissionError):
        pass


@contextmanager
def _stop_on_signals() -> Iterator[None]:
    """SIGTERM and SIGINT clean up (:class:`_Scratch`) and raise :class:`Interrupted` inside the block; a signal
    ignored when the harness started (``make faults &`` ignores SIGINT) stays ignored. After a stop both stay
    ignored: the process is exiting with 128 + the signal, and a second Ctrl-C during the interpreter's shutdown
    would turn that into a kill."""
    _SCRATCH.reset()
    if threading.current_thread() is not threading.main_thread():   # signal.signal works in the main thread only
        yield
        return
    old = {s: signal.getsignal(s) for s in (signal.SIGTERM, signal.SIGINT)}
    for s, handler in old.items():
        if handler is not signal.SIG_IGN:
            signal.signal(s, _SCRATCH.on_signal)
    try:
        yield
    finally:
        for s, handler in old.items():
            signal.signal(s, signal.SIG_IGN if _SCRATCH.stopping else handler)


@dataclass(frozen=True)
class Fault:
    """One small code fault: replace ``old`` (exactly once in ``path``) by ``new``.

    ``module`` is the deciding module family (``derivations``, ``partition``, ``surfaces``, ``synthesis``, ``simulator``,
    ``strategies``, ``ocp``, ``camera``, ``certify``, ``registry``, ...), ``kind`` the kind of fault, ``note`` what it
    breaks. ``survives`` documents why the pipeline is known not to catch it (an equivalent fault, or a blind spot
    and the check that should catch it); empty when it is expected to be caught.
    """

    id: str
    module: str
    path: str
    old: str
    new: str
    kind: str
    note: str
    survives: str = ""
    batch: str = ""   # which set it came from (issue 27: the faults written blind are reported apart)

    def apply_to(self, text: str) -> str:
        """``text`` with the fault applied; :class:`FaultError` unless ``old`` occurs exactly once."""
        n = text.count(self.old)
        if n != 1:
            raise FaultError(f"fault {self.id!r}: its snippet occurs {n} times in {self.path} (must be once)")
        return text.replace(self.old, self.new)


def catalogue(raw: Iterable[dict[str, str]]) -> tuple[Fault, ...]:
    """The faults of a hand-written catalogue (one ``dict`` of :class:`Fault`'s fields each); ids are unique."""
    faults = tuple(Fault(**entry) for entry in raw)
    ids = [f.id for f in faults]
    twice = sorted({i for i in ids if ids.count(i) > 1})
    if twice:
        raise ValueError(f"fault ids declared twice: {', '.join(twice)}")
    return faults


@dataclass(frozen=True)
class FaultSpec:
    """What a paper gives the harness: its fault catalogue, the parameters its pipeline runs at, and the module
    whose ``python -m`` entry runs the probe inside a copy of the tree (it calls :func:`main` with this spec)."""

    module: str
    faults: tuple[Fault, ...]
    params: Any


def copy_tree(dest: Path, root: Path = ROOT) -> Path:
    """Copy the parts of the tree a run reads (:data:`TREE`, without caches) to ``dest``; returns ``dest``."""
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", ".cache")
    for part in TREE:
        src = root / part
        if src.is_dir():
            shutil.copytree(src, dest / part, ignore=ignore)
        elif src.exists():
            (dest / part).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dest / part)
    return dest


def apply_fault(fault: Fault, tree: Path) -> None:
    """Apply ``fault`` to the copy ``tree`` (:meth:`Fault.apply_to` on its file)."""
    path = tree / fault.path
    if not path.is_file():
        raise FaultError(f"fault {fault.id!r}: no file {fault.path}")
    path.write_text(fault.apply_to(path.read_text(encoding="utf-8")), encoding="utf-8")


def _env(tree: Path, tmp: Path, pure: Path | None = None) -> dict[str, str]:
    env = dict(os.environ)
    # TMPDIR inside the fault's own tree: what the probe leaves in it (a killed probe cleans nothing) goes with it
    env.update(PYTHONPATH=str(tree), VERIFY_PROGRESS="0", PYTHONDONTWRITEBYTECODE="1", MPLBACKEND="Agg", TMPDIR=str(tmp))
    env.pop(PURE_CACHE_ENV, None)
    if pure is not None:   # the harness run's cache of code-only entries (derivations), keyed by the probe's own code
        env[PURE_CACHE_ENV] = str(pure)
    return env


@dataclass
class _Probe:
    """A probe started on a faulted copy (:func:`_start_probe`), ended by :func:`_end_probe`."""
    tmp: Path
    proc: subprocess.Popen
    t0: float
    timeout: float


def _start_probe(fault: Fault | None, spec: FaultSpec, *, jobs: int, full: bool, timeout: float,
                 only: Sequence[str] | None, root: Path, pure: Path | None) -> _Probe:
    t0 = time.perf_counter()
    with _SCRATCH.hold():
        tmp = Path(tempfile.mkdtemp(prefix="verify-fault-"))
        _SCRATCH.trees.add(str(tmp))
    try:
        tree = copy_tree(tmp / "tree", root)
        if fault is not None:
            apply_fault(fault, tree)
        (tmp / "tmp").mkdir()
        cmd = [sys.executable, "-m", spec.module, "--probe", "--jobs", str(jobs), "--json", str(tmp / "probe.json"),
               "--figures", str(tmp / "figures")] + (["--full"] if full else []) + \
              (["--claims", *only] if only else [])
        with _SCRATCH.hold(), open(tmp / "stderr", "w", encoding="utf-8") as err:   # a file: no pipe to drain
            proc = subprocess.Popen(cmd, cwd=tree, env=_env(tree, tmp / "tmp", pure), stdout=subprocess.DEVNULL,
                                    stderr=err, text=True, start_new_session=True)
            _SCRATCH.groups.add(proc.pid)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        _SCRATCH.trees.discard(str(tmp))
        raise
    return _Probe(tmp, proc, t0, timeout)


def _end_probe(p: _Probe, timed_out: bool) -> dict[str, Any]:
    """End ``p``'s process group, read its report, remove its tree; the result of :func:`run_fault`."""
    proc = p.proc
    try:
        _kill_group(proc.pid)
        _SCRATCH.groups.discard(proc.pid)
        proc.wait()
        report = p.tmp / "probe.json"
        seen = json.loads(report.read_text()) if report.is_file() else {}
        err = (p.tmp / "stderr").read_text(encoding="utf-8", errors="replace") if (p.tmp / "stderr").is_file() else ""
    finally:
        shutil.rmtree(p.tmp, ignore_errors=True)
        _SCRATCH.trees.discard(str(p.tmp))
    caught = seen.get("deviations", [])
    outcome = "timeout" if timed_out else None
    if outcome is None:
        outcome = "survived" if proc.returncode == CLEAN else "detected"
    elif caught:   # the run deviated before it hung: the checks caught it
        outcome = "detected"
    if outcome == "detected" and not caught:
        tail = err.strip().splitlines()[-1:] or ["no output"]
        caught = [f"the run did not complete (exit {proc.returncode}): {tail[0][:300]}"]
    return {"outcome": outcome, "exit": proc.returncode, "seconds": round(time.perf_counter() - p.t0, 1),
            "caught_by": caught, "claims_finished": seen.get("finished", 0),
            "stderr_tail": "\n".join(err.strip().splitlines()[-3:])[:600] if outcome != "survived" else ""}


def run_fault(fault: Fault | None, spec: FaultSpec, *, jobs: int = 2, full: bool = False, timeout: float = 900.0,
              only: Sequence[str] | None = None, root: Path = ROOT, pure: Path | None = None) -> dict[str, Any]:
    """Run the pipeline on a copy of the tree with ``fault`` applied (``None``: the baseline).

    Returns ``{"outcome": "detected" | "survived" | "timeout", "exit", "seconds", "caught_by", "stderr_tail"}``
    (``timeout``: the run neither finished nor deviated within ``timeout``; a hang is not a catch).
    ``caught_by`` lists the deviating claims and methods the probe saw (the first one unless ``full``). ``only``
    restricts the run to these claims (the tests' small sample). ``pure``: a cache root for the code-only entries
    the probes share (:func:`verify.core.cache.pure_cache`; ``None``: none, the probe derives everything).
    """
    p = _start_probe(fault, spec, jobs=jobs, full=full, timeout=timeout, only=only, root=root, pure=pure)
    try:
        p.proc.wait(timeout=timeout)
        timed_out = False
    except subprocess.TimeoutExpired:
        timed_out = True
    return _end_probe(p, timed_out)


def run_probes(faults: Sequence[Fault], claims: Callable[[Fault], Sequence[str] | None], spec: FaultSpec, *,
               parallel: int, jobs: int = 1, full: bool = False, timeout: float = 900.0, root: Path = ROOT,
               pure: Path | None = None,
               on_result: Callable[[int, Fault, dict[str, Any]], None] | None = None) -> list[dict[str, Any]]:
    """:func:`run_fault` for every fault, ``parallel`` probes at a time (each with ``jobs`` workers), from this one
    thread (the signal handling of :class:`_Scratch` stays in the main thread): the results in the faults' order.
    ``claims(fault)`` is the probe's ``only``; ``on_result(index, fault, result)`` is called as each one ends."""
    out: list[dict[str, Any] | None] = [None] * len(faults)
    todo = list(enumerate(faults))[::-1]
    running: list[tuple[int, _Probe]] = []
    while todo or running:
        while todo and len(running) < max(1, parallel):
            i, f = todo.pop()
            running.append((i, _start_probe(f, spec, jobs=jobs, full=full, timeout=timeout, only=claims(f),
                                            root=root, pure=pure)))
        time.sleep(0.05)
        for item in list(running):
            i, p = item
            late = time.perf_counter() - p.t0 > p.timeout
            if p.proc.poll() is None and not late:
                continue
            running.remove(item)
            out[i] = _end_probe(p, timed_out=p.proc.poll() is None)
            if on_result is not None:
                on_result(i, faults[i], out[i])
    return out   # type: ignore[return-value]


def probe(spec: FaultSpec, jobs: int, json_path: Path, figure_dir: Path, full: bool, only: Sequence[str] | None) -> int:
    """Inside a (faulty) copy: run every claim at ``--quick`` without the cache and stop at the first deviation.

    The same ``run_claims`` and :func:`~verify.core.deviates` as ``python -m verify`` (the record is given its
    claim's expected method statuses, as ``results.json`` does). Writes ``{"deviations", "finished"}`` to
    ``json_path`` after each record; returns :data:`DETECTED` or :data:`CLEAN`.
    """
    die_with_parent()   # a SIGKILLed harness cannot clean up: its probe (own session) must not run on under pid 1
    seen: dict[str, Any] = {"deviations": [], "finished": 0}

    def on_result(cid: str, record: dict) -> None:
        rec = {**record, "expected_methods": {n: str(s) for n, s in REGISTRY[cid].expected_methods_for("quick").items()},
               **REGISTRY[cid].strength_pins("quick")}   # a weaker check is detected too (STRENGTH_RULE)
        seen["finished"] += 1
        if rec["status"] == "error" or deviates(rec):
            what = [f"{cid}: {rec['status']} (expected {rec['expected']})"] if rec["status"] != rec["expected"] else []
            what += [f"{cid}/{n}: {st} (expected {e})" for n, st, e in method_deviations(rec)]
            if rec.get("error"):
                what.append(f"{cid}: {rec['error'][:300]}")
            seen["deviations"].extend(what)
        write_json_atomic(json_path, seen)
        if seen["deviations"] and not full:
            os._exit(DETECTED)   # the harness ends the process group (the pool's workers)

    REGISTRY = load_claims()
    cfg = RunConfig(params=spec.params, ids=tuple(only) if only else None, quick=True, jobs=jobs, cache_dir=None,
                    figure_dir=figure_dir, progress=False, cheapest_first=not full)
    results = run_claims(cfg, on_result=on_result)
    if results["run"]["rule_violations"]:
        seen["deviations"].extend(f"rule violation: {v}" for v in results["run"]["rule_violations"])
    write_json_atomic(json_path, seen)
    return DETECTED if seen["deviations"] else CLEAN


class _Usage(ValueError):
    """A refused option: the message names it and what it allows (exit :data:`USAGE`)."""


def _select(spec: FaultSpec, only: Sequence[str] | None, sample: int | None) -> list[Fault]:
    """The faults ``--only`` and ``--sample`` choose; :class:`_Usage` for an unknown or repeated id or a sample
    outside ``1 <= K <= `` the faults to choose from."""
    faults = list(spec.faults)
    if only is not None:
        known = {f.id: f for f in faults}
        missing = [i for i in only if i not in known]
        if missing:
            raise _Usage(f"--only: unknown fault id(s) {', '.join(map(repr, missing))} (see --list)")
        twice = [i for i in dict.fromkeys(only) if only.count(i) > 1]
        if twice:   # it would run twice and count twice in the detection rate
            raise _Usage(f"--only: fault id(s) given twice: {', '.join(twice)}")
        faults = [known[i] for i in only]
    if sample is not None:
        pool = "the faults given to --only" if only is not None else "the faults in the catalogue"
        if not 1 <= sample <= len(faults):   # 0 and negatives slid through to the whole catalogue, or most of it
            raise _Usage(f"--sample: must satisfy 1 <= K <= {len(faults)} ({pool}), got {sample}")
        # evenly spread, first fault included: a stride of len // K took the first K faults whenever K > len / 2
        faults = [faults[i * len(faults) // sample] for i in range(sample)]
    return faults


def _against(text: str | None) -> dict[str, Any] | None:
    """``--against``: a readable faults.json of a valid run."""
    if text is None:
        return None
    try:
        doc = json.loads(Path(text).read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise _Usage(f"--against: cannot read {text!r} as a faults.json: {exc}") from None
    if not isinstance(doc, dict) or doc.get("kind") != "fault-injection" or not isinstance(doc.get("faults"), list):
        raise _Usage(f"--against: {text!r} is not a faults.json of a completed run")
    return doc


def compare_runs(doc: Mapping[str, Any], other: Mapping[str, Any], name: str = "") -> dict[str, Any]:
    """The faults of both runs, and those ``other`` detected that ``doc`` did not (``lost``) or the reverse
    (``gained``): with ``other`` a run of every claim, ``lost`` empty shows that the selection loses no detection."""
    mine = {r["id"]: r["outcome"] == "detected" for r in doc.get("faults", ())}
    theirs = {r["id"]: r["outcome"] == "detected" for r in other.get("faults", ())}
    both = [i for i in mine if i in theirs]
    return {"against": name, "against_code_hash": other.get("code_hash"),
            "against_selection": other.get("selection"), "compared": len(both),
            "lost": [i for i in both if theirs[i] and not mine[i]],
            "gained": [i for i in both if mine[i] and not theirs[i]]}


def _json_path(text: str | None) -> Path:
    """The report's path (``--json``, default ``reports/faults.json``), checked before the run so the report is not
    lost at its end: a file whose directory exists and is writable. Nothing is created here."""
    if text is None:
        path = ROOT / "reports" / "faults.json"
    elif not text or text.endswith(os.sep) or (os.altsep and text.endswith(os.altsep)):
        raise _Usage(f"--json: expected a file path (for example DIR/faults.json), got the directory {text!r}")
    else:
        path = Path(text)
    if path.is_dir():
        raise _Usage(f"--json: {str(path)!r} is a directory; give a file path (for example {path / 'faults.json'})")
    parent = path.parent
    if not parent.is_dir():
        raise _Usage(f"--json: the directory of {str(path)!r} does not exist")
    if not os.access(parent, os.W_OK | os.X_OK):
        raise _Usage(f"--json: the directory of {str(path)!r} is not writable")
    return path


def _claims(ids: Sequence[str] | None) -> list[str] | None:
    """``--claims``, each id known to the registry: an unknown one crashed the baseline's probe, which then read as
    "the unmodified tree deviates" (exit 3) after seconds of work."""
    if ids is None:
        return None
    registry = load_claims()
    try:
        return [registry[i].id for i in ids]
    except UnknownClaimError as exc:
        raise _Usage(f"--claims: {exc}") from None


def run_faults(faults: Sequence[Fault], spec: FaultSpec, *, jobs: int = 2, full: bool = False, progress: bool = True,
               only_claims: Sequence[str] | None = None, root: Path = ROOT, select: bool = True) -> dict[str, Any]:
    """The baseline, then every fault (:func:`run_fault`); returns the ``faults.json`` document. The probes share one
    cache of code-only entries (the derivations, keyed by each probe's own code): ``VERIFY_PURE_CACHE`` when the
    caller has one (a test session's), else one of this harness run's, removed at the end.

    ``select``: each fault's probe runs only the claims whose code it touches (:mod:`verify.core.fault_coverage`; the
    map is built once per tree and kept in the cache); ``False`` runs every claim (or ``only_claims``) for every fault.
    """
    kw = dict(jobs=jobs, full=full, progress=progress, only_claims=only_claims, root=root, select=select)
    given = os.environ.get(PURE_CACHE_ENV)
    if given:
        return _run_faults(faults, spec, pure=Path(given), **kw)
    with _SCRATCH.hold():
        pure = Path(tempfile.mkdtemp(prefix="verify-fault-pure-"))
        _SCRATCH.trees.add(str(pure))
    try:
        return _run_faults(faults, spec, pure=pure, **kw)
    finally:
        shutil.rmtree(pure, ignore_errors=True)
        _SCRATCH.trees.discard(str(pure))


def _selection(faults: Sequence[Fault], spec: FaultSpec, jobs: int, only_claims: Sequence[str] | None, root: Path,
               progress: bool) -> tuple[dict[str, list[str] | None], dict[str, Any]]:
    """Per fault, the claims its probe runs (``None``: all, or ``only_claims``), and the selection's record."""
    registry = load_claims()
    pool = list(only_claims) if only_claims else registry.ids()
    bars: list = []   # made at the first report: only the runs the cached map lacks are counted

    def report(cid: str, k: int, n: int) -> None:   # a bar on a terminal, a log line elsewhere (a pipe, CI)
        if not bars:
            bars.append(progress_bar(n, progress, desc="coverage map", unit="run"))
        bars[0].update(1)
        if not progress:
            print(f"coverage map {k}/{n}: {cid}", file=sys.stderr, flush=True)

    two = sorted(pool, key=lambda c: (registry[c].cost, c))[:2]   # the run-level lines (the pool), once
    cmap = coverage_map(spec.module, pool, jobs=PROBE_JOBS, parallel=jobs, root=root, progress=report,
                        run_claims=two)
    for bar in bars:
        bar.close()
    # a corrected statement and its claim run together (the erratum rule judges the pair); dependencies need not:
    # with the cache off no claim reads another's record, and their closure would join almost every claim
    ties = {cid: (registry[cid].corrects,) if registry[cid].corrects else () for cid in pool}
    cheapest = two[0]
    out: dict[str, list[str] | None] = {}
    for f in faults:
        reach = claims_reaching(f.path, (root / f.path).read_text(encoding="utf-8"), f.old, cmap["claims"], ties,
                                root=root)
        # no claim reaches it: the probe still imports the tree and runs the rules' self-test (with one claim)
        out[f.id] = None if reach is None else (reach or [cheapest])
    sizes = [len(pool) if v is None else len(v) for v in out.values()]
    return out, {"by": "coverage map (verify.core.fault_coverage)", "claims": len(pool),
                 "map_seconds": cmap["seconds"], "map_built_for": len(cmap["built"]),
                 "claims_per_fault_mean": round(sum(sizes) / len(sizes), 2) if sizes else None}


def _rates(rows: Sequence[Mapping[str, Any]], group) -> dict[str, dict[str, Any]]:
    """``{group: {"faults", "detected", "rate"}}`` over the fault rows, grouped by ``group(row)``."""
    out: dict[str, dict[str, Any]] = {}
    for r in rows:
        m = out.setdefault(group(r), {"faults": 0, "detected": 0})
        m["faults"] += 1
        m["detected"] += r["outcome"] == "detected"
    for m in out.values():
        m["rate"] = round(m["detected"] / m["faults"], 3)
    return out


def _run_faults(faults: Sequence[Fault], spec: FaultSpec, *, jobs: int, full: bool, progress: bool,
                only_claims: Sequence[str] | None, root: Path, pure: Path, select: bool) -> dict[str, Any]:
    t0 = time.perf_counter()
    base = run_fault(None, spec, jobs=jobs, full=True, timeout=3600, only=only_claims, root=root, pure=pure)
    doc: dict[str, Any] = {"schema": SCHEMA, "kind": "fault-injection", "code_hash": code_hash()[:12],
                           "depth": "quick", "stop_at_first_deviation": not full, "jobs": jobs,
                           "probes_at_once": jobs, "workers_per_probe": PROBE_JOBS,
                           "only_claims": list(only_claims) if only_claims else None, "baseline": base}
    if base["outcome"] != "survived":
        doc.update(valid=False, reason="the unmodified tree deviates: every fault would look detected "
                                       f"({'; '.join(base['caught_by'][:5])})")
        return doc
    chosen: dict[str, list[str] | None] = {}
    if select:
        chosen, doc["selection"] = _selection(faults, spec, jobs, only_claims, root, progress)
    else:
        doc["selection"] = None
    # each probe runs its claims in series, `jobs` probes at a time: the baseline ran alone with `jobs` workers
    timeout = max(120.0, 3 * jobs * base["seconds"])
    bar = progress_bar(len(faults), progress, desc="faults", unit="fault")
    done = [0]

    def on_result(i: int, fault: Fault, res: dict[str, Any]) -> None:
        done[0] += 1
        bar.update(1)
        bar.set_postfix_str(f"{fault.id}: {res['outcome']}")
        if not progress:   # a log line per fault where there is no bar (a pipe, CI)
            print(f"fault {done[0]}/{len(faults)} {fault.id}: {res['outcome']} ({res['seconds']:.0f}s)"
                  + (f" by {res['caught_by'][0][:160]}" if res["caught_by"] else ""), file=sys.stderr, flush=True)

    def claims_of(fault: Fault) -> Sequence[str] | None:
        return chosen.get(fault.id) or only_claims

    results = run_probes(faults, claims_of, spec, parallel=jobs, jobs=PROBE_JOBS, full=full, timeout=timeout,
                         root=root, pure=pure, on_result=on_result)
    rows = [{**asdict(f), **res, "claims_run": list(claims_of(f) or []) or "all"} for f, res in zip(faults, results)]
    bar.close()
    by_module = _rates(rows, lambda r: r["module"])
    by_batch = _rates(rows, lambda r: r.get("batch") or "catalogue")
    # a hang is noticed, but by no check: it counts as a survivor
    detected = sum(r["outcome"] == "detected" for r in rows)
    hang = f"the run did not finish within {timeout:.0f} s (3 x the baseline x the probes at a time) and no check had deviated: a hang, not a catch"
    doc.update(valid=True, faults=rows, total=len(rows), detected=detected, timeouts=sum(r["outcome"] == "timeout" for r in rows),
               rate=round(detected / len(rows), 3) if rows else None, by_module=by_module, by_batch=by_batch,
               survivors=[{"id": r["id"], "module": r["module"], "note": r["note"], "claims_run": r["claims_run"],
                           "reason": (hang if r["outcome"] == "timeout" else
                                      r["survives"] or "undocumented: no reason recorded in the fault catalogue")}
                          for r in rows if r["outcome"] != "detected"],
               seconds=round(time.perf_counter() - t0, 1))
    return doc


def main(argv: list[str] | None, spec: FaultSpec) -> int:
    """A paper's ``python -m <spec.module>``: run its fault catalogue (or the probe inside a copy); returns the exit
    code."""
    p = argparse.ArgumentParser(prog=f"python -m {spec.module}", description=__doc__.splitlines()[0])
    p.add_argument("--only", nargs="+", metavar="ID", help="run only these faults")
    p.add_argument("--sample", type=int, metavar="K", help="run K faults spread over the catalogue (or over --only's), "
                   "1 <= K <= their number")
    p.add_argument("--claims", nargs="+", metavar="ID", help="run only these claims in each fault's pipeline run")
    p.add_argument("--full", action="store_true", help="run every claim per fault (default: stop at the first deviation)")
    p.add_argument("--all-claims", action="store_true", help="run every claim (or --claims') for every fault (default: "
                   "only the claims whose code the fault touches, from a coverage map built once per tree)")
    p.add_argument("--against", metavar="PATH", help="a faults.json of another run (say --all-claims) to compare with: "
                   "the faults it detected that this run did not are listed as lost")
    p.add_argument("--jobs", type=int, default=2, metavar="N", help="processes at a time, 1 <= N <= 4 x the cores "
                   "(default 2): the baseline runs with N workers, then N fault probes run at once, each running its "
                   "claims in series")
    p.add_argument("--json", metavar="PATH", help="where to write faults.json (default reports/faults.json; its directory "
                   "must exist)")
    p.add_argument("--list", action="store_true", help="list the faults and exit")
    p.add_argument("--probe", action="store_true", help=argparse.SUPPRESS)
    p.add_argument("--figures", type=Path, help=argparse.SUPPRESS)
    args = p.parse_args(argv)
    if args.probe:
        if args.json is None or args.figures is None:   # the harness always gives both
            print("error: --probe: needs --json PATH and --figures DIR (it is started by the harness, in a copy)",
                  file=sys.stderr)
            return USAGE
        return probe(spec, args.jobs, Path(args.json), args.figures, args.full, args.claims)
    if args.list:
        for f in spec.faults:
            print(f"{f.id:34s} {f.module:12s} {f.kind:10s} {f.path}")
        return 0
    with _stop_on_signals():   # from here on: the claims' import in _claims takes a second or two, then the work
        try:
            try:   # every option before any work: a bad one must not cost a baseline run, or an hour
                if not 1 <= args.jobs <= max_workers():
                    raise _Usage(f"--jobs: must satisfy 1 <= N <= {max_workers()} (4 x the cores), got {args.jobs}")
                faults = _select(spec, args.only, args.sample)
                path = _json_path(args.json)
                claims = _claims(args.claims)
                against = _against(args.against)
            except _Usage as exc:
                print(f"error: {exc}", file=sys.stderr)
                return USAGE
            for f in faults:   # a stale snippet is the catalogue's error, found before any run
                f.apply_to((ROOT / f.path).read_text(encoding="utf-8"))
            doc = run_faults(faults, spec, jobs=args.jobs, full=args.full, progress=sys.stderr.isatty(),
                             only_claims=claims, select=not args.all_claims)
            if against is not None and doc.get("valid"):
                doc["selection_check"] = compare_runs(doc, against, args.against)
            write_json_atomic(path, doc)
        except (Interrupted, KeyboardInterrupt) as exc:   # still inside: a second signal here is ignored, not fatal
            _SCRATCH.clean()   # KeyboardInterrupt: where SIGINT is not ours (not the main thread)
            signum = exc.signum if isinstance(exc, Interrupted) else signal.SIGINT
            print(f"faults: stopped by {signal.Signals(signum).name}: every probe it started is ended and the "
                  "temporary trees are removed; no report written", file=sys.stderr)
            return 128 + signum
    if not doc["valid"]:
        print(f"faults: {doc['reason']}", file=sys.stderr)
        return 3
    print(f"faults: {doc['detected']} of {doc['total']} detected ({100 * (doc['rate'] or 0):.0f}%) in {doc['seconds']:.0f}s")
    for batch, m in sorted(doc["by_batch"].items()):
        print(f"  {batch:12s} {m['detected']}/{m['faults']} ({100 * m['rate']:.0f}%)")
    check = doc.get("selection_check")
    if check is not None:
        print(f"  against {check['against']}: {check['compared']} faults compared, lost {check['lost'] or 'none'}")
    for mod, m in sorted(doc["by_module"].items()):
        print(f"  {mod:12s} {m['detected']}/{m['faults']}")
    for s in doc["survivors"]:
        print(f"  survived: {s['id']} ({s['module']}): {s['reason']}")
    print(f"faults: {path}")
    return 0

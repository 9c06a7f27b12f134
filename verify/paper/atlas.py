"""The claim atlas: each claim stated for general parameters, run over a grid of ``(rho_v, rho_d)``.

A cell is one parameter point ``l = Vp_max = 1``, ``b = rho_d``, ``Ve_max = rho_v``, ``Ve = f Ve_max`` (``f`` the
grid's ``ve_fraction``) and the paper's ``q1``, and a cell's verdicts are about it alone (the checks run with
``Context.variants`` off: none adds parameter sets of its own); a task is one (cell, claim) pair, run by the runner's own
:func:`~verify.core.runner.run_cached` (same checks, same content-hashed cache) on a :class:`~verify.core.engine.DaskEngine`.
Every task's record is reduced to its status, the reason when it is not a pass, the methods' statuses and the
claim's key figure (:class:`~verify.core.KeyFigure`). The result is ``reports/atlas.json`` (:data:`SCHEMA`,
described in the README) and one map per claim: of its key figure where it has one (status as markers), else of its
status (:func:`~verify.paper.figures.atlas_map_figure`). The :data:`HEADLINE` claims are the paper's findings the
report shows first.
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import tempfile
import time
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any, Iterable, Sequence

import numpy as np

from verify.core.cache import DEFAULT_ROOT
from verify.core.io import environment, save_figure, write_json_atomic
from verify.core.runner import RunConfig, code_hash, progress_bar, run_cached
from verify.paper import claims  # noqa: F401  (registers the checks and key figures)
from verify.paper.params import DEFAULTS, GameParameters, ParameterError
from verify.core import REGISTRY, RunRecord, Status

__all__ = ["AtlasGrid", "AtlasError", "HEAVY_SECONDS", "heavy_claims", "HEADLINE", "COARSE", "atlas_claims", "map_data", "draw_maps", "write_atlas",
           "default_workers", "run_atlas", "run_cell", "status_counts", "SCHEMA", "DEPTHS", "MAX_CELLS", "ROUND",
           "cost_estimate", "format_duration", "check_grid_size", "check_figure_dir", "check_output_file"]

SCHEMA = 1
DEPTHS = ("quick", "default", "thorough")

#: the cost (rough seconds at the default depth, :attr:`verify.core.Claim.cost`, declared beside each check) from which
#: a general claim is *heavy*: `make atlas` leaves it out unless --only names it. The heavy ones solve a level-set HJI
#: field or a batch of CasADi minimum-time problems at every cell (measured at quick depth on 2 workers: value-bounds
#: ~70 s a cell, partition-ocp ~30 s, dispersal-surface ~30 s, proposition-1-corrected ~25 s, theorem-3 ~15 s), or
#: search for a cycle (lemma-2, theorem-2). The default atlas of the others costs about 40 s a cell on one worker.
HEAVY_SECONDS = 10.0


def heavy_claims() -> list[str]:
    """The general claims whose declared cost is at least :data:`HEAVY_SECONDS`, in catalogue order."""
    return [c.id for c in REGISTRY if c.general and c.cost >= HEAVY_SECONDS]


#: the headline findings the coarse atlas maps by their key figures: the evader's gain over the printed value on the
#: universal surface, Theorem 5's wedge phi* and the band where Table 1's law stalls as a feedback
HEADLINE = ("universal-surface", "theorem-5", "table-1")

#: the coarse atlas of `make verify` (5 x 5 cells): cheap general claims, the :data:`HEADLINE` ones first, then the
#: barrier's margin (lemma-7) and claims skipped where the barrier closes. Cold on 2 cores shared with other jobs
#: (load 4-7), in adjacent runs: 139 s and 93 s wall without the two headline claims added, 179 s and 135 s with them
#: (+40 s, +42 s; the 60 s budget); CPU 85-90 s -> 162-173 s
COARSE = (*HEADLINE, "lemma-7", "lemma-8", "lemma-9", "lemma-10-corrected")

#: the most cells an atlas runs (20 x 20). The default claims declare 32 s a cell (:func:`cost_estimate`; the 10 x 10
#: `make atlas` took 28 min on two workers, as the declared costs predict), so 400 cells are about 3.6 h of worker time,
#: twice `make atlas`'s grid along each axis; beyond it a run is days (1000 x 1000: a year) while every task and every
#: cell's record is held in memory by the scheduler and the document, and a map's cells shrink below its markers.
#: A finer study runs several atlases over sub-ranges (--rho-v, --rho-d).
MAX_CELLS = 400

#: the decimals the grid's axes are rounded to (short exact rationals for the exact checks)
ROUND = 4

#: the decimals ``Ve = ve_fraction * rho_v`` is rounded to (:meth:`AtlasGrid.params`)
_VE_ROUND = 6


class AtlasError(ValueError):
    """A bad atlas option; the message names the option and the allowed range."""


def cost_estimate(cells: int, claim_ids: Sequence[str]) -> float:
    """The declared cost of an atlas, in worker-seconds: ``cells`` x the sum of the claims' :attr:`~verify.core.Claim.cost`
    (rough seconds a claim at the default depth; quick runs are cheaper, thorough ones dearer)."""
    return cells * sum(REGISTRY[c].cost for c in claim_ids)


def format_duration(seconds: float) -> str:
    """``seconds`` in the largest unit that keeps it readable: ``59 s``, ``12 min``, ``3.0 h``, ``41 days``."""
    if seconds < 60:
        return f"{seconds:.0f} s"
    if seconds < 3600:
        return f"{seconds / 60:.0f} min"
    if seconds < 48 * 3600:
        return f"{seconds / 3600:.1f} h"
    return f"{seconds / 86400:.0f} days"


def check_grid_size(n_v: int, n_d: int, claim_ids: Sequence[str] | None = None) -> None:
    """Refuse a grid of more than :data:`MAX_CELLS` cells, with the run's declared cost (:func:`cost_estimate`) for
    ``claim_ids`` (default: :func:`atlas_claims`'s).

    Raises
    ------
    AtlasError
        Naming ``--grid``, the limit and the estimate.
    """
    cells = n_v * n_d
    if cells <= MAX_CELLS:
        return
    ids = list(claim_ids) if claim_ids else atlas_claims()
    per_cell = cost_estimate(1, ids)
    total = cost_estimate(cells, ids)
    raise AtlasError(f"--grid: {n_v}x{n_d} is {cells} cells, over the limit of {MAX_CELLS} cells (20x20): the "
                     f"{len(ids)} claim(s) declare {per_cell:g} s a cell at the default depth (Claim.cost), about "
                     f"{format_duration(total)} of worker time for this grid ({format_duration(total / default_workers())} "
                     f"on {default_workers()} local worker(s)); choose at most {MAX_CELLS} cells, or several atlases "
                     "over narrower --rho-v/--rho-d ranges")


def _writable_dir(path: Path) -> bool:
    """Whether a new file can be made in the existing directory ``path`` (tried, not read off the permission bits:
    root, read-only mounts)."""
    try:
        with tempfile.NamedTemporaryFile(dir=path, prefix=".probe-"):
            return True
    except OSError:
        return False


def _nearest_existing(path: Path) -> Path:
    """``path`` or its nearest ancestor that exists (``.`` for a relative path none of whose parts exist)."""
    for p in (path, *path.parents):
        if os.path.lexists(p):
            return p
    return Path(".")


def check_figure_dir(text: str | os.PathLike, option: str = "--figures") -> Path:
    """The figure directory ``text``, checked before any work: an existing writable directory, or one that can be made
    (its nearest existing ancestor is a writable directory). Nothing is created.

    Raises
    ------
    AtlasError
        Naming ``option`` and why (empty, a file, under a file, not writable).
    """
    if not str(text).strip():
        raise AtlasError(f"{option}: expected a directory, got an empty path")
    path = Path(text)
    base = _nearest_existing(path)
    if not base.is_dir():
        what = "is a file" if base == path else f"is under {base}, which is not a directory"
        raise AtlasError(f"{option}: {path} {what}; the maps need a directory")
    if not _writable_dir(base):
        where = "" if base == path else f" (it would be made in {base})"
        raise AtlasError(f"{option}: cannot write into the directory {path}{where}: permission denied or read-only")
    return path


def check_output_file(text: str | os.PathLike, option: str = "--json") -> Path:
    """The output file ``text``, checked before any work: a file path (not empty, not ending in ``/``, not a
    directory) whose directory exists or can be made and takes a new file. Nothing is created.

    Raises
    ------
    AtlasError
        Naming ``option`` and why.
    """
    raw = os.fspath(text)
    if not raw.strip():
        raise AtlasError(f"{option}: expected a file path (for example reports/atlas.json), got an empty path")
    if raw.endswith(("/", os.sep)):   # Path() would drop the slash and write a file where a directory was meant
        raise AtlasError(f"{option}: {raw!r} ends with '/': give the file's path, for example {raw}atlas.json")
    path = Path(raw)
    if path.is_dir():
        raise AtlasError(f"{option}: {path} is a directory; give the file's path, for example {path / 'atlas.json'}")
    base = _nearest_existing(path.parent)
    if not base.is_dir():
        raise AtlasError(f"{option}: {path} is under {base}, which is not a directory")
    if not _writable_dir(base):
        raise AtlasError(f"{option}: cannot write {path}: its directory {base} is not writable")
    return path


@dataclass(frozen=True)
class AtlasGrid:
    """The grid of cells: every ``(rho_v, rho_d)`` pair of the two axes, at one ``Ve / Ve_max``.

    Attributes
    ----------
    rho_v : tuple of float
        ``Ve_max / Vp_max`` values, each in ``(0, 1)``, increasing.
    rho_d : tuple of float
        ``b / l`` values, each in ``(0, 1]``, increasing.
    ve_fraction : float
        ``Ve / Ve_max`` in ``(0, 1)`` (the slower evader of Section 5).
    """

    rho_v: tuple[float, ...]
    rho_d: tuple[float, ...]
    ve_fraction: float = 0.5

    def __post_init__(self) -> None:
        for name, axis, lo_ok in (("rho_v", self.rho_v, lambda v: 0 < v < 1), ("rho_d", self.rho_d, lambda v: 0 < v <= 1)):
            if not axis:
                raise AtlasError(f"--grid: the {name} axis has no value")
            bad = [v for v in axis if not (isinstance(v, (int, float)) and math.isfinite(v) and lo_ok(v))]
            if bad:
                allowed = "0 < rho_v < 1" if name == "rho_v" else "0 < rho_d <= 1"
                raise AtlasError(f"--{name.replace('_', '-')}: every value must satisfy {allowed}, got {bad[0]!r}")
            if list(axis) != sorted(set(axis)):
                raise AtlasError(f"--{name.replace('_', '-')}: the values must increase strictly")
        if not (isinstance(self.ve_fraction, (int, float)) and 0 < self.ve_fraction < 1):
            raise AtlasError(f"--ve-fraction: must satisfy 0 < Ve/Ve_max < 1, got {self.ve_fraction!r}")
        check_grid_size(*self.shape)
        self.cell_params()   # every cell's game now, so that a bad one is a usage error before any work

    def _invalid(self, rho_v: float, rho_d: float, exc: ParameterError) -> AtlasError:
        """The usage error of a cell whose game is invalid: the options that make it and their allowed range."""
        where = f"the cell rho_v = {rho_v:g}, rho_d = {rho_d:g} is not a valid game ({exc})"
        if str(exc).startswith("Ve:"):
            # Ve = round(F rho_v, 6) must lie in (0, rho_v): F rho_v in [1e-6, rho_v - 1e-6] is enough, tightest at the
            # smallest rho_v; shown rounded inwards so that the stated bounds themselves pass
            v, step = min(self.rho_v), 10.0 ** -_VE_ROUND
            lo = math.ceil(round(step / v * 1e8, 6)) / 1e8
            hi = math.floor(round((1 - step / v) * 1e8, 6)) / 1e8
            return AtlasError(f"--ve-fraction: F = {self.ve_fraction!r} with --rho-v down to {v:g}: {where}. Ve = F "
                              f"rho_v is rounded to {_VE_ROUND} decimals and must satisfy 0 < Ve < Ve_max = rho_v at "
                              f"every cell: need {lo:.8g} <= F <= {hi:.8g}")
        return AtlasError(f"--rho-v/--rho-d/--ve-fraction: {where}")

    def cell_params(self) -> list[GameParameters]:
        """Every cell's game, in :meth:`cells` order.

        Raises
        ------
        AtlasError
            For the first cell whose game is invalid, naming the options and the allowed range.
        """
        out = []
        for _i, _j, v, d in self.cells():
            try:
                out.append(self.params(v, d))
            except ParameterError as exc:
                raise self._invalid(v, d, exc) from None
        return out

    @classmethod
    def regular(cls, n_v: int = 10, n_d: int = 10, rho_v: tuple[float, float] = (0.1, 0.9),
                rho_d: tuple[float, float] = (0.1, 1.0), ve_fraction: float = 0.5) -> "AtlasGrid":
        """``n_v`` x ``n_d`` evenly spaced values over the closed ranges, rounded to :data:`ROUND` (4) decimals (exact
        rationals with small denominators for the exact checks); at most :data:`MAX_CELLS` cells.

        Raises
        ------
        AtlasError
            A side that is not a positive integer, too many cells (with the run's declared cost), a range outside its
            bounds or one whose values collapse under the rounding (naming the rounding and what they became), or a
            cell whose game is invalid.
        """
        for n in (n_v, n_d):
            if not (isinstance(n, int) and not isinstance(n, bool) and n >= 1):
                raise AtlasError(f"--grid: each side must be a positive integer, got {n!r}")
        check_grid_size(n_v, n_d)   # before the axes are built: a million cells is refused, not computed
        axes = []
        for opt, (lo, hi), n, ok in (("--rho-v", rho_v, n_v, lambda v: 0 < v < 1),
                                     ("--rho-d", rho_d, n_d, lambda v: 0 < v <= 1)):
            allowed = "0 < LO <= HI < 1" if opt == "--rho-v" else "0 < LO <= HI <= 1"
            if not (ok(lo) and ok(hi) and lo <= hi):
                raise AtlasError(f"{opt}: the range must satisfy {allowed}, got [{lo!r}, {hi!r}]")
            values = ((round(lo, ROUND),) if n == 1 else
                      tuple(round(lo + (hi - lo) * k / (n - 1), ROUND) for k in range(n)))
            shown = ", ".join(repr(v) for v in dict.fromkeys(values))
            if not all(ok(v) for v in values):
                raise AtlasError(f"{opt}: the values are rounded to {ROUND} decimals and [{lo!r}, {hi!r}] rounds to "
                                 f"[{shown}], outside {allowed}; move the range off the bound")
            if len(set(values)) < n:
                raise AtlasError(f"{opt}: the values are rounded to {ROUND} decimals and the {n} values over "
                                 f"[{lo!r}, {hi!r}] collapse to {len(set(values))} distinct ({shown}); widen the range "
                                 f"(at least {10 ** -ROUND:g} x {n - 1} wide) or take fewer cells along it")
            axes.append(values)
        return cls(axes[0], axes[1], ve_fraction)

    @property
    def shape(self) -> tuple[int, int]:
        """``(len(rho_v), len(rho_d))``."""
        return len(self.rho_v), len(self.rho_d)

    def params(self, rho_v: float, rho_d: float) -> GameParameters:
        """The game of one cell (``l = Vp_max = 1``, the paper's ``q1``)."""
        return GameParameters(l=1.0, b=rho_d, Vp_max=1.0, Ve_max=rho_v, Ve=round(self.ve_fraction * rho_v, _VE_ROUND),
                              q1=DEFAULTS.q1)

    def cells(self) -> list[tuple[int, int, float, float]]:
        """Every ``(i, j, rho_v[i], rho_d[j])``, ``i`` the rho_v index."""
        return [(i, j, v, d) for i, v in enumerate(self.rho_v) for j, d in enumerate(self.rho_d)]

    def to_dict(self) -> dict[str, Any]:
        """The grid as ``atlas.json`` records it (axes, ``ve_fraction``, the fixed ``l``, ``Vp_max``, ``q1``)."""
        return {"rho_v": list(self.rho_v), "rho_d": list(self.rho_d), "ve_fraction": self.ve_fraction,
                "l": 1.0, "Vp_max": 1.0, "q1": list(DEFAULTS.q1), "shape": list(self.shape)}


def atlas_claims(only: Sequence[str] | None = None) -> list[str]:
    """The claims to map: ``only`` (each must be general), else the general claims that are not heavy
    (:func:`heavy_claims`)."""
    general = [c.id for c in REGISTRY if c.general]
    if not only:
        heavy = set(heavy_claims())
        return [c for c in general if c not in heavy]
    chosen = []
    for cid in only:
        if cid not in REGISTRY:
            raise AtlasError(f"--only: unknown claim id {cid!r}; the atlas maps: {', '.join(general)}")
        if not REGISTRY[cid].general:
            raise AtlasError(f"--only: {cid!r} is not stated for general parameters (the atlas maps: {', '.join(general)})")
        chosen.append(REGISTRY[cid].id)
    return list(dict.fromkeys(chosen))


# ----- one task ------------------------------------------------------------------------------
_WORKER_CODE: str | None = None


def _reason(record: RunRecord) -> str | None:
    """Why a record is not a pass, in one line (``None`` for certified/verified/refuted)."""
    if record.status.decided:
        return None
    text = record.skip_reason or record.error or "; ".join(
        f"{m.name}: {m.detail}" for m in record.methods if m.status in (Status.FAILED, Status.ERROR))
    return (text or "no reason recorded")[:600]


def run_cell(claim_id: str, params: dict[str, Any], depth: str, figure_dir: str | None, cache_dir: str | None,
             code: str, *after: Any) -> dict[str, Any]:
    """One (cell, claim) task, on a worker: the claim's record through the runner's cache, reduced for the atlas.

    ``figure_dir`` is where the check's own figures go, ``None``: none is drawn (no verdict depends on a figure).

    ``after`` are the results of the same cell's tasks this one runs after (the claim's ``run_after``: a corrected
    statement reuses its claim's solves from the file caches); they are not read.

    A worker whose toolkit differs from the caller's (``code``, the content hash) refuses the task with an
    ``error`` rather than report another version's verdicts.
    """
    global _WORKER_CODE
    if _WORKER_CODE is None:
        _WORKER_CODE = code_hash()
    if _WORKER_CODE != code:
        return {"status": "error", "reason": f"the worker runs other code (hash {_WORKER_CODE[:12]}, the atlas "
                f"{code[:12]}): install the same checkout on every worker", "seconds": 0.0, "cached": False,
                "methods": {}, "key_figure": None}
    p = GameParameters.from_mapping(params, source="atlas cell")
    cfg = RunConfig(params=p, quick=depth == "quick", thorough=depth == "thorough", jobs=1, variants=False,
                    cache_dir=Path(cache_dir) if cache_dir else None,
                    figure_dir=Path(figure_dir) if figure_dir else None, progress=False)
    record = RunRecord.from_dict(run_cached(claim_id, cfg))   # through the record's schema
    claim = REGISTRY[claim_id]
    value, note = None, None
    if claim.key_figure is not None and record.status is not Status.ERROR:
        try:
            value = claim.key_figure.figure(record.evidence, p).value
        except Exception as exc:  # a reader that breaks on unusual evidence: say so, keep the verdict
            note = f"key figure unreadable: {type(exc).__name__}: {exc}"
    out = {"status": str(record.status), "reason": _reason(record), "seconds": record.seconds,
           "cached": bool(record.cached), "methods": {m.name: str(m.status) for m in record.methods},
           "key_figure": value}
    if note:
        out["key_figure_note"] = note
    return out


def _primary(p: GameParameters) -> dict[str, Any]:
    """The parameters' primary fields (what :meth:`GameParameters.from_mapping` takes)."""
    return {k: v for k, v in p.to_dict().items() if k != "derived"}


def _task_key(claim_id: str, params: GameParameters, depth: str, code: str) -> str:
    blob = json.dumps({"c": claim_id, "p": params.to_dict(), "d": depth, "code": code}, sort_keys=True)
    return f"atlas-{claim_id}-{hashlib.sha256(blob.encode()).hexdigest()[:16]}"


def _cell_dir(root: Path, params: GameParameters) -> Path:
    blob = json.dumps(params.to_dict(), sort_keys=True)
    return root / hashlib.sha256(blob.encode()).hexdigest()[:16]


# ----- the atlas ------------------------------------------------------------------------------
def status_counts(results: Iterable[str]) -> dict[str, int]:
    """How many of each status, in the order of :class:`~verify.core.Status`."""
    results = list(results)
    return {str(s): results.count(str(s)) for s in Status if results.count(str(s))}


def _ranges(cells: list[dict[str, Any]], cid: str) -> dict[str, dict[str, Any]]:
    """Per status: the cells' count and the smallest box of (rho_v, rho_d) holding them."""
    out: dict[str, dict[str, Any]] = {}
    for s in Status:
        pts = [(c["rho_v"], c["rho_d"]) for c in cells if c["results"].get(cid, {}).get("status") == str(s)]
        if pts:
            out[str(s)] = {"cells": len(pts), "rho_v": [min(p[0] for p in pts), max(p[0] for p in pts)],
                           "rho_d": [min(p[1] for p in pts), max(p[1] for p in pts)]}
    return out


def run_atlas(grid: AtlasGrid, claim_ids: Sequence[str], engine: Any, depth: str = "quick",
              cache_dir: Path | None = DEFAULT_ROOT, work_dir: Path | None = None,
              progress: bool = True) -> dict[str, Any]:
    """Run every (cell, claim) task of ``grid`` on ``engine`` and return the ``atlas.json`` document.

    Parameters
    ----------
    grid : AtlasGrid
        The cells.
    claim_ids : sequence of str
        General claims (:func:`atlas_claims`).
    engine : DaskEngine
        Where the tasks run.
    depth : {"quick", "default", "thorough"}
        The run depth of every task.
    cache_dir : Path or None
        The root of the one cache (:mod:`verify.core.cache`; ``None``: no cache).
    work_dir : Path or None
        Where the checks' own figures go, one folder per cell; ``None`` (default): the checks draw none. The atlas
        keeps only verdicts and key figures, and no verdict depends on a figure (:meth:`~verify.core.Context.save_figure`): drawing
        them was half of table-1's time a cell.

    Returns
    -------
    dict
        The atlas document (:data:`SCHEMA`); its figures are drawn by :func:`draw_maps`.
    """
    if depth not in DEPTHS:
        raise AtlasError(f"--depth: one of {', '.join(DEPTHS)}, got {depth!r}")
    started = datetime.now(timezone.utc).isoformat(timespec="seconds")
    t0 = time.perf_counter()
    code = code_hash()
    cells = []
    tasks, where = [], {}
    for (i, j, v, d), p in zip(grid.cells(), grid.cell_params()):
        cell = {"i": i, "j": j, "rho_v": v, "rho_d": d, "params": p.to_dict(), "barrier_closes": p.barrier_closes,
                "results": {}}
        cells.append(cell)
        keys = {cid: _task_key(cid, p, depth, code) for cid in claim_ids}
        for cid in REGISTRY.order(claim_ids):   # a claim's run_after first: its task waits for theirs
            where[keys[cid]] = (cell, cid)
            after = tuple(keys[d] for d in REGISTRY[cid].run_after if d in keys)
            figs = None if work_dir is None else str(_cell_dir(Path(work_dir), p))
            tasks.append((keys[cid], (cid, _primary(p), depth, figs, None if cache_dir is None else str(cache_dir), code),
                          after))
    bar = progress_bar(len(tasks), progress, desc="atlas", unit="task")
    for key, result in engine.map_unordered(run_cell, tasks):
        cell, cid = where[key]
        if isinstance(result, BaseException):
            result = {"status": "error", "reason": f"the task failed on the engine: {type(result).__name__}: {result}"[:400],
                      "seconds": 0.0, "cached": False, "methods": {}, "key_figure": None}
        cell["results"][cid] = result
        bar.set_postfix_str(f"{cid} @ ({cell['rho_v']:g}, {cell['rho_d']:g}): {result['status']}")
        bar.update(1)
    bar.close()
    wall = time.perf_counter() - t0
    per_claim = {}
    for cid in claim_ids:
        claim = REGISTRY[cid]
        sts = [c["results"][cid]["status"] for c in cells]
        kf = claim.key_figure
        per_claim[cid] = {"title": claim.title, "location": claim.location, "headline": cid in HEADLINE,
                          "key_figure": None if kf is None else {"name": kf.name, "unit": kf.unit},
                          "expected_at_paper": str(claim.expected_for(depth)), "counts": status_counts(sts),
                          "ranges": _ranges(cells, cid),
                          "seconds": round(sum(c["results"][cid]["seconds"] for c in cells), 3)}
    everything = [r["status"] for c in cells for r in c["results"].values()]
    run_s = sum(r["seconds"] for c in cells for r in c["results"].values() if not r["cached"])
    return {
        "schema": SCHEMA, "kind": "claim-atlas", "paper": REGISTRY.paper,
        "grid": grid.to_dict(), "depth": depth, "claims": per_claim, "cells": cells,
        "counts": status_counts(everything),
        "engine": engine.info(),
        "timing": {"wall_seconds": round(wall, 3), "task_seconds": round(run_s, 3), "tasks": len(tasks),
                   "cache_hits": sum(r["cached"] for c in cells for r in c["results"].values()),
                   "cells": len(cells), "cells_per_second": round(len(cells) / wall, 4) if wall > 0 else None},
        "started": started, "finished": datetime.now(timezone.utc).isoformat(timespec="seconds"),
        "code": code, "environment": environment(), "figures": {},
    }


def map_data(atlas: dict[str, Any], claim_id: str):
    """The :class:`~verify.paper.figures.AtlasMap` of one claim of an atlas document."""
    from verify.paper.figures import AtlasMap   # lazily: the figures load matplotlib
    nv, nd = atlas["grid"]["shape"]
    status = np.full((nv, nd), "", dtype=object)
    value = np.full((nv, nd), np.nan)
    for c in atlas["cells"]:
        r = c["results"].get(claim_id)
        if r is not None:
            status[c["i"], c["j"]] = r["status"]
            if r.get("key_figure") is not None:
                value[c["i"], c["j"]] = r["key_figure"]
    info = atlas["claims"][claim_id]
    kf = info.get("key_figure") or {}
    return AtlasMap(claim=claim_id, title=info["title"], rho_v=tuple(atlas["grid"]["rho_v"]),
                    rho_d=tuple(atlas["grid"]["rho_d"]), status=status, value=value,
                    value_name=kf.get("name"), value_unit=kf.get("unit", ""),
                    paper_point=(DEFAULTS.rho_v, DEFAULTS.rho_d), ve_fraction=atlas["grid"]["ve_fraction"],
                    colours={str(s): s.colour for s in Status})


def draw_maps(atlas: dict[str, Any], figure_dir: Path) -> dict[str, str]:
    """Draw and save one map per claim (``atlas-<id>.pdf``, :func:`~verify.paper.figures.atlas_map_figure`: of its key
    figure where it has one, else of its status); returns claim id -> file name."""
    from verify.paper.figures import atlas_map_figure   # lazily: the figures load matplotlib
    out = {}
    for cid in atlas["claims"]:
        out[cid] = save_figure(atlas_map_figure(map_data(atlas, cid)), Path(figure_dir), f"atlas-{cid}")
    return out


def write_atlas(atlas: dict[str, Any], path: Path) -> None:
    """Write ``atlas.json`` atomically."""
    write_json_atomic(Path(path), atlas)


def default_workers() -> int:
    """One worker per core."""
    return max(1, os.cpu_count() or 1)

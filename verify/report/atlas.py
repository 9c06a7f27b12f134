"""The claim atlas in the report: the template's variables, from ``atlas.json`` (:mod:`verify.paper.atlas`).

The report reads the latest ``atlas.json`` and the maps it names; it never runs the atlas. Each claim gets its
status counts, the parameter range of each status (the smallest box of ``(rho_v, rho_d)`` holding its cells, which
the map refines), the range of its key figure and why cells have none; the headline claims (the atlas's
``headline``) come first.
"""
from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any, Mapping

from verify.core import Status
from verify.report.context import _figures

__all__ = ["atlas_context", "load_atlas", "latest_atlas", "ATLAS_FILES"]

#: the atlas documents a report looks for beside ``results.json``: ``make atlas``'s and ``make verify``'s coarse one
ATLAS_FILES = ("atlas.json", "atlas-coarse.json")

_ORDER = tuple(str(s) for s in Status)


def load_atlas(path: Path) -> dict[str, Any] | None:
    """The atlas document at ``path``, or ``None`` if there is none or it is not a schema-1 atlas."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not (isinstance(data, dict) and data.get("kind") == "claim-atlas" and data.get("schema") == 1):
        return None
    return data


def latest_atlas(paths) -> dict[str, Any] | None:
    """The most recently finished of the atlas documents at ``paths`` (those missing or invalid are passed over)."""
    found = [a for a in (load_atlas(p) for p in paths) if a is not None]
    return max(found, key=lambda a: str(a.get("finished") or ""), default=None)


def _span(lo: float, hi: float) -> str:
    return f"{lo:g}" if math.isclose(lo, hi) else f"{lo:g} to {hi:g}"


def _range_text(counts: Mapping[str, int], ranges: Mapping[str, Any], total: int) -> str:
    """``"refuted in 62 of 100 cells (rho_v 0.1 to 0.9, rho_d 0.1 to 1); skipped in 38 (...)"``, statuses in order."""
    parts = []
    for st in _ORDER:
        n = counts.get(st)
        if not n:
            continue
        r = ranges.get(st) or {}
        where = (f" ($\\rho_v$ {_span(*r['rho_v'])}, $\\rho_d$ {_span(*r['rho_d'])})"
                 if r.get("rho_v") and r.get("rho_d") else "")
        parts.append(f"{st} in {n}" + (f" of {total} cells" if not parts else "") + where)
    return "; ".join(parts) or "no cell"


def atlas_context(atlas: Mapping[str, Any] | None, figure_dir: Path, tex_dir: Path) -> dict[str, Any] | None:
    """The template's ``atlas`` variable, or ``None`` when there is no atlas.

    Returns
    -------
    dict or None
        ``grid`` (axes' ranges and sizes, ``ve_fraction``), ``depth``, ``engine``, ``timing``, ``counts``,
        ``started``/``finished`` and ``claims``: per claim its ``id``, ``title``, ``counts``, ``text`` (the
        parameter range of each status, LaTeX), ``key_figure`` (name, unit, smallest and largest value),
        ``no_key_figure`` (why cells have none, with their count), ``headline``, ``uniform`` (one status in every
        cell and no key figure: the report gives its sentence, not its map) and ``figure`` (resolved like a
        claim's figures); the headline claims first.
    """
    if not atlas:
        return None
    grid = atlas["grid"]
    cells = atlas.get("cells") or []
    claims = []
    for cid, info in (atlas.get("claims") or {}).items():
        values = [c["results"][cid]["key_figure"] for c in cells
                  if cid in c.get("results", {}) and c["results"][cid].get("key_figure") is not None]
        reasons: dict[str, int] = {}
        for c in cells:
            r = c.get("results", {}).get(cid) or {}
            if r.get("status") in ("failed", "error") and r.get("reason"):
                reasons[r["reason"][:300]] = reasons.get(r["reason"][:300], 0) + 1
        kf = info.get("key_figure")
        absent: dict[str, int] = {}   # why a cell has no key figure: its status and the reason's first clause
        for c in cells if kf else ():
            r = c.get("results", {}).get(cid) or {}
            if r and r.get("key_figure") is None:
                why = r.get("reason") or r.get("key_figure_note") or "the run gives none"
                why = f"{r.get('status')}, " + re.split(r" \(|; ", why, maxsplit=1)[0][:300]   # the cell's numbers follow
                absent[why] = absent.get(why, 0) + 1
        fig = (atlas.get("figures") or {}).get(cid)
        claims.append({
            "id": cid, "title": info.get("title", ""), "counts": info.get("counts", {}),
            "text": _range_text(info.get("counts", {}), info.get("ranges", {}), len(cells)),
            "key_figure": None if not kf else {"name": kf["name"], "unit": kf.get("unit", ""),
                                               "min": min(values) if values else None,
                                               "max": max(values) if values else None, "n": len(values)},
            "headline": bool(info.get("headline")),
            # one status in every cell and no key figure: the sentence says all the map would
            "uniform": not values and sum(1 for n in (info.get("counts") or {}).values() if n) == 1,
            "undecided": sorted(reasons.items(), key=lambda kv: -kv[1])[:3],
            "no_key_figure": sorted(absent.items(), key=lambda kv: -kv[1])[:3],
            "figure": (_figures([{"file": fig, "caption": f"{cid} over the atlas grid"}], figure_dir, tex_dir)[0]
                       if fig else None),
        })
    return {"grid": {"rho_v": [grid["rho_v"][0], grid["rho_v"][-1]], "rho_d": [grid["rho_d"][0], grid["rho_d"][-1]],
                     "shape": grid["shape"], "ve_fraction": grid["ve_fraction"]},
            "depth": atlas.get("depth"), "engine": atlas.get("engine") or {}, "timing": atlas.get("timing") or {},
            "counts": [(st, (atlas.get("counts") or {}).get(st, 0)) for st in _ORDER
                       if (atlas.get("counts") or {}).get(st)],
            "started": atlas.get("started"), "finished": atlas.get("finished"), "code": (atlas.get("code") or "")[:12],
            "claims": sorted(claims, key=lambda a: not a["headline"])}   # stable: the atlas's order otherwise

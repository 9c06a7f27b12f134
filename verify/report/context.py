"""The report template's data: every variable of ``proof-check.tex.j2``, from ``results.json``.

:func:`template_context` reads the runner's document through its schema
(:class:`verify.core.results.Results`; a parsed JSON is read partially, so partial documents still render), orders the claims by the paper's
sections, numbers the errata, resolves figures to files LaTeX can include and
draws the dependency graph. Free text is left unescaped: the template escapes
it with its filters (see :mod:`verify.report.render`).
"""
from __future__ import annotations

import datetime as _dt
import os
import re
from pathlib import Path
from typing import Any, Iterable, Mapping

from verify.core import ERRATUM_KINDS, ERRATUM_RULE, FINDING_RULE, STATUS_RULE, Erratum, Status
from verify.core.results import ClaimResult, Results, as_results
from verify.report.equations import display_math
from verify.report.escape import claim_label, safe_math
from verify.report.findings import findings, proof_scope
from verify.report.graph import dependency_graph_tikz, graph_parts
from verify.report.records import STATUSES, UNKNOWN, status_key

__all__ = ["template_context"]

# What the primary and derived parameters mean (from verify/paper/params.py), for the appendix.
_PARAMETER_NOTES = {
    "l": "capture distance (robot radius)",
    "b": "distance from the robot centre to each wheel",
    "Vp_max": "maximum wheel speed of the pursuer",
    "Ve_max": "maximum speed of the evader",
    "Ve": "the lower evader speed of Section 5",
    "q1": "initial state of Theorem 1 (reduced space)",
    "rho_v": "speed ratio Ve_max / Vp_max, Eq. (3)",
    "rho_d": "length ratio b / l, Eq. (4)",
    "S": "usable-part angle arccos(rho_v)",
    "s_c": "arctan(rho_v rho_d), Lemma 8",
    "y_c": "lower end of the universal surface l / rho_v, Lemma 5",
    "barrier_closes": "rho_v >= tan(S) / rho_d (Lemma 7, Theorem 4)",
}


def _section_key(section: str) -> tuple:
    """Order the paper's sections: numbered ones by number, then appendices by letter."""
    m = re.match(r"\s*(\d+)(?:\.(\d+))?\b", section)
    if m:
        return (0, int(m.group(1)), int(m.group(2) or 0), section)
    m = re.match(r"\s*([A-Z])\b", section)
    if m:
        return (1, m.group(1), 0, section)
    return (2, section, 0, section)


#: about how many lines of a claim's evidence the appendix shows (beside its methods' details, which are shown whole;
#: results.json keeps the evidence whole, at the paths the summaries name)
EVIDENCE_LINES = 6


def _graph_parts(claims: Mapping[str, Any]) -> list[dict[str, Any]]:
    """The consequence map in parts of whole sections (:func:`~verify.report.graph.graph_parts`), each with the
    titles of its sections and its TikZ drawing; empty without claims."""
    parts = graph_parts(claims) if claims else []
    out = []
    for ids in parts:
        secs = list(dict.fromkeys(_section_title(claims[c].section) for c in ids))
        out.append({"sections": secs, "tikz": dependency_graph_tikz(claims, part=ids)})
    return out


def _section_title(section: str) -> str:
    """``3 System model`` -> ``Paper Section 3: System model``; ``A ...`` -> ``Paper Appendix A: ...``."""
    m = re.match(r"\s*(\d+(?:\.\d+)*)\s+(.*)$", section)
    if m:
        return f"Paper Section {m.group(1)}: {m.group(2)}"
    m = re.match(r"\s*([A-Z])\s+(.*)$", section)
    if m and m.group(1) == "A":   # the paper has one appendix; B and C are the toolkit's own (beyond, corrected)
        return f"Paper Appendix {m.group(1)}: {m.group(2)}"
    if m:
        return m.group(2)
    return section or "Unsectioned claims"


def _plural(n: int, one: str, many: str | None = None) -> str:
    """``1 erratum``, ``3 errata``."""
    return f"{n} {one if n == 1 else (many or one + 's')}"


def _verdict(claims: Mapping[str, ClaimResult], errata: list) -> dict[str, Any]:
    """The counts and lists the title page states."""
    words = [s.value for s in STATUSES]
    by_status = {s: [c for c, r in claims.items() if r.status == s] for s in words}
    others = [c for c, r in claims.items() if r.status not in words]
    decided = [c for st in Status if st.decided for c in by_status[str(st)]]
    hyp = [c for c in by_status["skipped"] if claims[c].hypothesis_failed or claims[c].hypothesis_recheck]
    not_impl = [c for c in by_status["skipped"] if c not in hyp]
    deviations = [c for c, r in claims.items() if r.deviates()]
    parts = [_plural(len(not_impl), "not yet implemented", "not yet implemented")]
    if hyp:
        parts.append(f"{len(hyp)} skipped because their hypotheses fail")
    if by_status["failed"]:
        parts.append(f"{len(by_status['failed'])} undecided")
    if by_status["error"]:
        parts.append(f"{len(by_status['error'])} crashed")
    if others:
        parts.append(_plural(len(others), "with an unknown status", "with an unknown status"))
    parts.append(_plural(len(errata), "erratum", "errata"))
    if deviations:
        headline = f"DEVIATIONS: {len(deviations)} of {_plural(len(claims), 'claim')} not as expected"
    elif decided:
        headline = (f"Every status matched the catalogue's expectation ({len(decided)} "
                    f"{'claim' if len(decided) == 1 else 'claims'} decided)")
    else:
        headline = "No claim decided yet"
    return {
        "ok": not deviations,
        "headline": headline,
        "details": "; ".join(parts),
        "deviations": deviations,
        "refuted": by_status["refuted"],
        "errors": by_status["error"],
        "counts": [(s, len(by_status[s])) for s in words] + ([(UNKNOWN, len(others))] if others else []),
        "total": len(claims),
    }


# Characters that \includegraphics cannot take literally (spaces, dots and underscores are fine).
_UNSAFE_PATH = "%#{}\\&$~^"


def _figures(entries: Iterable[Mapping[str, str]], figure_dir: Path, tex_dir: Path) -> list[dict[str, Any]]:
    """Resolve each figure entry (``{"file", "caption"}``) to a file LaTeX can include (PDF preferred over PNG), or
    mark it missing."""
    out = []
    for item in entries or ():
        rel = str(item.get("file") or "") if isinstance(item, Mapping) else str(item)
        caption = str(item.get("caption") or "") if isinstance(item, Mapping) else ""
        base = figure_dir / rel
        stem = base.with_suffix("") if base.suffix.lower() in (".pdf", ".png", ".jpg", ".jpeg") else base
        candidates = [stem.with_suffix(".pdf"), stem.with_suffix(".png"), base,
                      stem.with_suffix(".jpg"), stem.with_suffix(".jpeg")]
        found = next((p for p in candidates if p.is_file() and p.suffix.lower() in (".pdf", ".png", ".jpg", ".jpeg")),
                     None)
        entry: dict[str, Any] = {"name": rel, "caption": caption, "path": None,
                                 "problem": "is missing from the figure directory"}
        if found is not None:
            try:
                include = Path(os.path.relpath(found.resolve(), tex_dir.resolve())).as_posix()
            except ValueError:  # another drive (Windows)
                include = found.resolve().as_posix()
            if set(include) & set(_UNSAFE_PATH):
                entry["problem"] = "has a path that LaTeX cannot include (special characters)"
            else:
                entry.update(path=include, problem="")
        out.append(entry)
    return out


def _erratum(e: Erratum, known: set[str], numbers: list[Erratum]) -> dict[str, Any]:
    """One erratum with every field the template shows (absent ones empty).

    ``numbers`` is the top-level errata list: an erratum's number is its place there.
    """
    kind = e.kind or ""
    number = next((str(i) for i, other in enumerate(numbers, 1) if other == e), "")
    return {
        "number": number,
        "claim": e.claim or "",
        "linked": e.claim in known,
        "kind": kind or "unspecified",
        "kind_key": kind if kind in ERRATUM_KINDS else UNKNOWN,
        "location": e.location or "",
        "printed": e.printed or "",
        "derived": e.derived or "",
        "printed_latex": safe_math(e.printed_latex) if e.printed_latex else "",
        "derived_latex": safe_math(e.derived_latex) if e.derived_latex else "",
        "detail": e.detail or "",
    }


def _claim_context(cid: str, rec: ClaimResult, claims: Mapping[str, Any], used_by: dict[str, list[str]],
                   top_errata: list[Erratum], figure_dir: Path, tex_dir: Path) -> dict[str, Any]:
    """Everything the template shows of one claim (absent text empty)."""
    status = str(rec.status) or UNKNOWN
    expected = str(rec.expected) or UNKNOWN
    return {
        "id": cid,
        "label": claim_label(cid),
        "title": rec.title or cid,
        "location": rec.location,
        "statement": rec.statement,
        "scope": [{"finding": f, "text": t} for f, t in rec.scope.items()],
        **dict(zip(("where_short", "where"), proof_scope(rec))),
        "section": rec.section,
        "status": status,
        "status_key": status_key(status),
        "expected": expected,
        "expected_key": status_key(expected),
        "expected_reason": rec.expected_reason,
        "deviates": rec.deviates(),
        "hypothesis_failed": rec.hypothesis_failed,
        "depends": list(rec.depends),
        "used_by": used_by.get(cid, []),
        "methods": [{"name": m.name, "status": str(m.status), "status_key": status_key(str(m.status)),
                     "detail": m.detail} for m in rec.methods],
        "planned_methods": list(rec.planned_methods),
        "pending": list(rec.pending),
        # the certificate records are tabulated once, in the executive summary (findings.certificates)
        "evidence": rec.free_evidence,
        "errata": [_erratum(e, set(claims), top_errata) for e in rec.errata],
        "figures": _figures(rec.figures, figure_dir, tex_dir),
        "derivation": [{"label": d.get("label", ""), "display": display_math(d.get("latex", ""))}
                       for d in rec.derivation],
        "skip_reason": rec.skip_reason or "",
        "error": rec.error or "",
        "traceback": rec.traceback or "",
        "seconds": rec.seconds,
        "cached": bool(rec.cached),
    }


def template_context(results: Results | Mapping[str, Any], figure_dir: Path, tex_dir: Path) -> dict[str, Any]:
    """The template's variables, computed from the ``results.json`` document.

    Parameters
    ----------
    results : Results or Mapping[str, Any]
        The typed document (:func:`verify.core.results.load_results`), or the parsed ``results.json`` (schema 1),
        read partially (:func:`verify.core.results.as_results`: missing keys get defaults).
    figure_dir : Path
        The directory the claims' ``figures`` paths are relative to.
    tex_dir : Path
        The directory of the ``.tex`` file: figures are included relative to it.

    Returns
    -------
    dict
        The variables of ``proof-check.tex.j2``: the title page's ``verdict``,
        the ``claims`` (also ``claims_by_id``) grouped into ``sections`` in the
        paper's order, the ``errata``, the dependency ``graph`` as TikZ, the
        ``parameters``, ``derived`` quantities, ``environment``, ``packages``
        and ``timing`` of the run, and the ``statuses``
        (:class:`~verify.core.Status` members, which carry their meaning and
        colours) and ``errata_kinds`` the legends explain.
    """
    results = as_results(results)
    claims = results.claims
    used_by: dict[str, list[str]] = {c: [] for c in claims}
    for cid, rec in claims.items():
        for dep in rec.depends:
            if dep in used_by:
                used_by[dep].append(cid)
    top_errata = list(results.errata)
    items = [_claim_context(c, r, claims, used_by, top_errata, figure_dir, tex_dir) for c, r in claims.items()]
    sections: dict[str, list[dict[str, Any]]] = {}
    for item in items:
        sections.setdefault(item["section"], []).append(item)
    errata = [_erratum(e, set(claims), top_errata) for e in top_errata]
    params = dict(results.parameters)
    derived = params.pop("derived", {}) or {}
    env = dict(results.environment)
    packages = env.pop("packages", {}) or {}
    return {
        "paper": results.paper or "(untitled paper)",
        "schema": results.schema,
        # the run's own time when the JSON records it, else the day of rendering
        "date": results.run.get("finished") or _dt.date.today().isoformat(),
        "commit": env.get("git_commit"),
        "run": {k: v for k, v in results.run.items() if k not in ("canonical_parameters", "units")},
        # what the checks saw (the registry's canonical form) when it differs from what was given
        "canonical": _canonical_rows(results),
        "units": results.run.get("units") or "",
        "claims": items,
        "claims_by_id": {item["id"]: item for item in items},
        "known": set(claims),
        "sections": [{"title": _section_title(s), "claims": sections[s]}
                     for s in sorted(sections, key=_section_key)],
        "verdict": _verdict(claims, errata),
        "findings": findings(claims, top_errata, results.findings),
        "findings_known": {f["id"] for f in results.findings if f.get("active")},   # those with a triage paragraph
        "rules": {"status": STATUS_RULE, "erratum": ERRATUM_RULE, "finding": FINDING_RULE},
        "errata": errata,
        "graph": _graph_parts(claims),
        "evidence_lines": EVIDENCE_LINES,
        "parameters": [(k, v, _PARAMETER_NOTES.get(k, "")) for k, v in params.items()],
        "derived": [(k, v, _PARAMETER_NOTES.get(k, "")) for k, v in derived.items()],
        "environment": env,
        "packages": packages,
        "timing": dict(results.timing),
        "statuses": STATUSES,
        "errata_kinds": ERRATUM_KINDS,
    }


def _canonical_rows(results: Any) -> list[tuple[str, Any]]:
    """The canonical parameters the checks saw (``run.canonical_parameters``), as ``(name, value)`` rows, or ``[]``
    when none are recorded or they are the given ones."""
    canon = dict(results.run.get("canonical_parameters") or {})
    canon.pop("derived", None)
    given = {k: v for k, v in dict(results.parameters).items() if k != "derived"}
    return [] if not canon or canon == given else list(canon.items())

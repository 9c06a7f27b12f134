"""What the run found about the paper, read from ``results.json``: the executive summary and the consequence map.

Three kinds of claim are told apart: the paper's own claims (the catalogue's ids of ``CLAIMS.md``), the
corrected statements (``<id>-corrected``, with ``corrects``), and the claims beyond the paper (section ``B``:
the game's true value). The summary says what is wrong with the paper (each refuted claim, with the
erratum that carries the refutation and the corrected statement, if any), what survives (each paper claim
certified or verified, with the methods that decided it) and what is undecided. The consequence map follows
the declared dependencies: every claim that rests, directly or through others, on a refuted claim, and
whether its own methods confirmed it anyway.
"""
from __future__ import annotations

import re
from typing import Any, Mapping

from verify.core import REFUTING_KINDS, Status

__all__ = ["claim_kind", "rests_on_refuted", "findings"]

_PASSED = (str(Status.CERTIFIED), str(Status.VERIFIED))


def claim_kind(rec: Mapping[str, Any]) -> str:
    """``"corrected"`` (it corrects a claim), ``"beyond"`` (beyond the paper: section ``B``) or ``"paper"``."""
    if rec.get("corrects"):
        return "corrected"
    if re.match(r"\s*B\b", str(rec.get("section") or "")):
        return "beyond"
    return "paper"


def rests_on_refuted(claims: Mapping[str, Mapping[str, Any]]) -> dict[str, list[str]]:
    """For each claim, the refuted claims it rests on through its declared dependencies (transitively), in
    catalogue order; a claim's own status does not count, and a corrected claim does not rest on what it corrects
    unless it declares it."""
    refuted = [c for c, r in claims.items() if r.get("status") == str(Status.REFUTED)]
    memo: dict[str, set[str]] = {}

    def ancestors(cid: str, seen: frozenset = frozenset()) -> set[str]:
        if cid in memo:
            return memo[cid]
        out: set[str] = set()
        for dep in (claims.get(cid) or {}).get("depends") or ():
            if dep in claims and dep not in seen:
                out |= {dep} | ancestors(dep, seen | {cid})
        memo[cid] = out
        return out

    return {cid: [r for r in refuted if r in ancestors(cid)] for cid in claims}


def _first_sentence(text: str) -> str:
    """The first sentence of ``text`` (up to ``. `` or ``; ``), whole if it has none."""
    m = re.search(r"(?<=[a-z0-9)\]])(\.|;)\s", text)
    return text[: m.start()] if m else text.rstrip(".")


def _clip(text: str, n: int) -> str:
    """``text`` cut at a word boundary before ``n`` characters, with an ellipsis when cut."""
    if len(text) <= n:
        return text
    cut = text[:n].rsplit(" ", 1)[0]
    return cut.rstrip(",;:") + " ..."


def _decided_by(rec: Mapping[str, Any]) -> list[str]:
    """The methods that certified or verified the claim, grouped by status (``certified: a, b``, ``verified: c``)."""
    out = []
    for st in _PASSED:
        names = [str(m.get("name")) for m in rec.get("methods") or () if m.get("status") == st]
        if names:
            out.append(f"{st}: {', '.join(names)}")
    return out


def findings(claims: Mapping[str, Mapping[str, Any]], errata: list[Mapping[str, Any]]) -> dict[str, Any]:
    """The executive summary and the consequence map of a run.

    Parameters
    ----------
    claims : Mapping[str, Mapping[str, Any]]
        ``results["claims"]``.
    errata : list of Mapping
        ``results["errata"]``.

    Returns
    -------
    dict
        ``headline`` (the finding, for the cover), ``beyond`` (the claims beyond the paper), ``wrong`` (one row per refuted paper claim: id, title, location,
        kind and reason from the erratum that carries the refutation, and the corrected claim's id, status and
        statement), ``survives`` (the paper claims certified or verified, with the methods that decided them and
        the refuted claims they rest on), ``undecided`` (failed/error claims with the first undecided method's
        reason), ``consequences`` (every claim resting on a refuted one, with its status and whether its own
        methods confirmed it) and the counts.
    """
    kind = {c: claim_kind(r) for c, r in claims.items()}
    paper = [c for c in claims if kind[c] == "paper"]
    corrected_of = {r["corrects"]: c for c, r in claims.items() if kind[c] == "corrected"}
    rests = rests_on_refuted(claims)
    wrong = []
    for cid in paper:
        rec = claims[cid]
        if rec.get("status") != str(Status.REFUTED):
            continue
        carrier = next((e for e in errata if e.get("claim") == cid and e.get("kind") in REFUTING_KINDS), None)
        refuting = next((m for m in rec.get("methods") or () if m.get("status") == str(Status.REFUTED)), {})
        fix = corrected_of.get(cid)
        wrong.append({
            "id": cid, "title": rec.get("title") or cid, "location": rec.get("location") or "",
            "kind": (carrier or {}).get("kind") or "",
            "reason": (carrier or {}).get("derived") or _first_sentence(refuting.get("detail") or ""),
            "method": refuting.get("name") or "",
            "corrected": ({"id": fix, "status": claims[fix].get("status") or "", "statement": claims[fix].get("statement")
                           or ""} if fix else None),
        })
    survives = [{"id": c, "title": claims[c].get("title") or c, "status": claims[c].get("status"),
                 "how": _decided_by(claims[c]), "rests_on": rests[c]}
                for c in paper if claims[c].get("status") in _PASSED]
    undecided = []
    for cid, rec in claims.items():
        if rec.get("status") in (str(Status.FAILED), str(Status.ERROR)):
            m = next((m for m in rec.get("methods") or () if m.get("status") in (str(Status.FAILED), str(Status.ERROR))),
                     {})
            why = _first_sentence(rec.get("error") or m.get("detail") or "")
            head, colon, _ = why.partition(": ")   # the reason, before the list of cases it applies to
            if colon and len(head) >= 30:
                why = head + " (the cases: in the claim's section)"
            undecided.append({"id": cid, "title": rec.get("title") or cid, "status": rec.get("status"),
                              "kind": kind[cid], "method": m.get("name") or "", "why": why})
    consequences = [{"id": c, "status": claims[c].get("status"), "kind": kind[c], "rests_on": rests[c],
                     "confirmed": claims[c].get("status") in _PASSED}
                    for c in claims if rests[c]]
    n_errata = len(errata)
    paper_errata = sum(1 for e in errata if kind.get(e.get("claim"), "paper") == "paper")
    headline = (f"{len(wrong)} of {len(paper)} claims of the paper refuted, {paper_errata} "
                f"{'erratum' if paper_errata == 1 else 'errata'}")
    return {
        "headline": headline,
        "wrong": wrong,
        "survives": survives,
        "beyond": [{"id": c, "status": claims[c].get("status"), "statement": claims[c].get("statement") or ""}
                   for c in claims if kind[c] == "beyond"],
        "undecided": undecided,
        "consequences": consequences,
        "n_paper": len(paper),
        "n_corrected": sum(1 for c in claims if kind[c] == "corrected"),
        "n_beyond": sum(1 for c in claims if kind[c] == "beyond"),
        "n_errata": n_errata,
        "corrected_of": corrected_of,
        "certificates": certificates(claims),
    }


def _witness_method(rec: Mapping[str, Any]) -> Mapping[str, Any] | None:
    """The claim's rigorous-witness method (a name with ``witness``) that decided, if any."""
    return next((m for m in rec.get("methods") or () if "witness" in (m.get("name") or "")
                 and m.get("status") == str(Status.REFUTED)), None)


def certificates(claims: Mapping[str, Mapping[str, Any]]) -> dict[str, Any]:
    """Every certificate and rigorous witness of a run (``evidence["certificates"]``, :mod:`verify.prover.record`).

    Parameters
    ----------
    claims : Mapping[str, Mapping[str, Any]]
        ``results["claims"]``.

    Returns
    -------
    dict
        ``rows`` (one per claim, method and kind: the first record's statement and domain, ``records`` (how many),
        ``verdicts`` (``"81 proven"``), ``boxes`` and ``seconds`` summed), ``records`` (how many in all), ``counts``
        (records per kind and verdict), ``boxes`` and ``seconds`` in all, ``certified`` (the claims whose status is
        certified), ``refuted_without_witness`` (refuted claims with no decided witness method) and
        ``parameter_box_findings`` (parameter-box records that did not prove their statement, one row each).
    """
    groups: dict[tuple, dict] = {}
    findings_ = []
    counts: dict[str, dict[str, int]] = {}
    n = boxes = 0
    seconds = 0.0
    for cid, rec in claims.items():
        for c in (rec.get("evidence") or {}).get("certificates") or ():
            kind, verdict = c.get("kind") or "", c.get("verdict") or ""
            dom = "; ".join(f"{k} in [{', '.join(v)}]" if isinstance(v, list) else f"{k} = {v}"
                            for k, v in (c.get("domain") or {}).items())
            b, t = int(c.get("boxes") or 0), float(c.get("seconds") or 0.0)
            n, boxes, seconds = n + 1, boxes + b, seconds + t
            counts.setdefault(kind, {}).setdefault(verdict, 0)
            counts[kind][verdict] += 1
            g = groups.setdefault((cid, c.get("method") or "", kind), {
                "id": cid, "method": c.get("method") or "", "kind": kind, "statement": c.get("statement") or "",
                "domain": dom, "records": 0, "by_verdict": {}, "boxes": 0, "seconds": 0.0})
            g["records"] += 1
            g["by_verdict"][verdict] = g["by_verdict"].get(verdict, 0) + 1
            g["boxes"] += b
            g["seconds"] += t
            if kind == "parameter-box" and verdict != "proven":
                findings_.append({"id": cid, "method": c.get("method") or "", "domain": dom, "verdict": verdict,
                                  "reason": c.get("reason") or "", "witness": c.get("witness")})
    rows = list(groups.values())
    for g in rows:   # the table's text: the claim's section keeps every record whole
        g["statement"] = _clip(g["statement"], 170)
        g["verdicts"] = ", ".join(f"{k} {v}" if g["records"] > 1 else k for k, v in sorted(g["by_verdict"].items()))
        if g["records"] > 1:
            g["domain"] = f"{g['records']} records; the first: " + _clip(g["domain"], 100)
        else:
            g["domain"] = _clip(g["domain"], 120)
    return {"rows": rows, "records": n, "counts": counts, "boxes": boxes, "seconds": seconds,
            "certified": [c for c, r in claims.items() if r.get("status") == str(Status.CERTIFIED)],
            "refuted_without_witness": [c for c, r in claims.items()
                                        if r.get("status") == str(Status.REFUTED) and _witness_method(r) is None],
            "parameter_box_findings": findings_}

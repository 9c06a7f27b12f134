"""What the run found about the paper, read from ``results.json``: the executive summary and the consequence map.

Three kinds of claim are told apart: the paper's own claims (the catalogue's ids of ``CLAIMS.md``), the
corrected statements (``<id>-corrected``, with ``corrects``), and the claims beyond the paper (section ``B``:
the game's true value). The summary says what is wrong with the paper (each refuted claim, with the
erratum that carries the refutation and the corrected statement, if any), what survives (each paper claim
certified or verified, with where it is proven) and what is undecided. The consequence map follows
the declared dependencies: every claim that rests, directly or through others, on a refuted claim, and
whether its own methods confirmed it anyway.
"""
from __future__ import annotations

import re
from typing import Any, Mapping, Sequence

from verify.core import REFUTING_KINDS, MethodResult, Status
from verify.core.findings import SEVERITIES
from verify.core.results import ClaimResult, typed_claims, typed_errata

__all__ = ["claim_kind", "rests_on_refuted", "findings", "proof_scope"]

_PASSED = (str(Status.CERTIFIED), str(Status.VERIFIED))


def claim_kind(rec: ClaimResult | Mapping[str, Any]) -> str:
    """``"corrected"`` (it corrects a claim), ``"beyond"`` (beyond the paper: section ``B``) or ``"paper"``."""
    rec = rec if isinstance(rec, ClaimResult) else ClaimResult.from_dict("", rec, partial=True)
    if rec.corrects:
        return "corrected"
    if re.match(r"\s*B\b", rec.section or ""):
        return "beyond"
    return "paper"


def rests_on_refuted(claims: Mapping[str, ClaimResult | Mapping[str, Any]]) -> dict[str, list[str]]:
    """For each claim, the refuted claims it rests on through its declared dependencies (transitively), in
    catalogue order; a claim's own status does not count, and a corrected claim does not rest on what it corrects
    unless it declares it."""
    claims = typed_claims(claims)
    refuted = [c for c, r in claims.items() if r.status == str(Status.REFUTED)]
    memo: dict[str, set[str]] = {}

    def ancestors(cid: str, seen: frozenset = frozenset()) -> set[str]:
        if cid in memo:
            return memo[cid]
        out: set[str] = set()
        for dep in claims[cid].depends if cid in claims else ():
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


def _triage(root_causes: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """The active findings (``results.json`` ``findings``, :func:`verify.core.findings.finding_states`), gravest
    first (by severity, then as declared), with the claims each affects in this run."""
    order = list(SEVERITIES)
    rows = []
    for f in root_causes:
        if not f.get("active"):
            continue
        affected = list(dict.fromkeys([*f.get("claims_refuted", []),
                                       *(k.partition("@")[0].rpartition(":")[0] for k in f.get("errata_shown", []))]))
        rows.append({**f, "affected": affected, "severity_text": SEVERITIES.get(f["severity"], f["severity"]),
                     "source": f["provenance"] if f["provenance"] != "cited" else f"cited: {f.get('citation', '')}",
                     "source_short": (f["provenance"] if f["provenance"] != "cited" else
                                      "from " + ", ".join(re.findall(r"\[\d+\]", f.get("citation", ""))[:1] or ["a cited work"]))})
    return sorted(rows, key=lambda r: order.index(r["severity"]) if r["severity"] in order else len(order))


def proof_scope(rec: ClaimResult) -> tuple[str, str]:
    """Where a certified claim is proven, read from its proven certificate records (issue 28, item 3): ``(tag,
    sentence)``, the tag ``"box"`` (also on a parameter box around the run's parameters, its intervals named),
    ``"point"`` (at the run's parameters only, exact rationals) or ``"exact"`` (exact methods, no certificate that
    limits them to a parameter point); ``("", "")`` for a claim that is not certified."""
    if rec.status != str(Status.CERTIFIED):
        return "", ""
    proven = [c for c in rec.certificates if c.verdict == "proven"]
    boxes = [c for c in proven if c.kind == "parameter-box"]
    if boxes:
        dom = [f"{k} in [{', '.join(v)}]" if isinstance(v, (list, tuple)) else f"{k} {v}"
               for k, v in boxes[0].domain.items() if k.startswith("rho")]
        return "box", "at the run's parameters and on a parameter box" + (f" ({'; '.join(dom)})" if dom else "")
    if any(c.kind == "point" for c in proven):
        return "point", "at the run's parameters only (exact rationals)"
    return "exact", "exactly (SymPy, rational arithmetic): no certificate limits it to a parameter point"


def findings(claims: Mapping[str, ClaimResult | Mapping[str, Any]], errata: list,
             root_causes: Sequence[Mapping[str, Any]] = ()) -> dict[str, Any]:
    """The executive summary and the consequence map of a run.

    Parameters
    ----------
    claims : Mapping[str, ClaimResult]
        ``results.claims`` (:class:`~verify.core.results.Results`; JSON forms are read partially).
    errata : list of Erratum
        ``results.errata`` (JSON forms are read by :meth:`~verify.core.Erratum.from_dict`).
    root_causes : sequence of dict, optional
        ``results.findings``: the findings and what the run shows of them; the headline counts the active ones.

    Returns
    -------
    dict
        ``headline`` (for the cover: the findings, when the run has them), ``triage`` (the active findings,
        gravest first, :func:`_triage`), ``beyond`` (the claims beyond the paper), ``wrong`` (one row per refuted paper claim: id, title, location,
        kind and reason from the erratum that carries the refutation, and the corrected claim's id, status and
        statement), ``survives`` (the paper claims certified or verified, then the corrected statements that
        hold, each with its paper section, its proof scope and the refuted claims it rests on), ``undecided`` (failed/error claims with the first undecided method's
        reason), ``consequences`` (every claim resting on a refuted one, with its status and whether its own
        methods confirmed it) and the counts.
    """
    claims, errata = typed_claims(claims), typed_errata(errata)
    kind = {c: claim_kind(r) for c, r in claims.items()}
    paper = [c for c in claims if kind[c] == "paper"]
    corrected_of = {r.corrects: c for c, r in claims.items() if kind[c] == "corrected"}
    rests = rests_on_refuted(claims)
    wrong = []
    for cid in paper:
        rec = claims[cid]
        if rec.status != str(Status.REFUTED):
            continue
        carrier = next((e for e in errata if e.claim == cid and e.kind in REFUTING_KINDS), None)
        refuting = next((m for m in rec.methods if m.status == str(Status.REFUTED)), None)
        fix = corrected_of.get(cid)
        wrong.append({
            "id": cid, "title": rec.title or cid, "location": rec.location or "",
            "kind": carrier.kind if carrier else "",
            "reason": (carrier.derived if carrier else "") or _first_sentence(refuting.detail if refuting else ""),
            "method": refuting.name if refuting else "",
            "corrected": ({"id": fix, "status": str(claims[fix].status), "statement": claims[fix].statement}
                          if fix else None),
        })
    # the paper's claims that hold, and the refuted ones whose corrected statement holds (in the corrected form)
    survives = [{"id": c, "title": claims[c].title or c, "status": str(claims[c].status),
                 "section": claims[c].section, "scope": proof_scope(claims[c])[0], "rests_on": rests[c], "corrects": ""}
                for c in paper if claims[c].status in _PASSED]
    survives += [{"id": fix, "title": claims[fix].title or fix, "status": str(claims[fix].status),
                  "section": claims[cid].section, "scope": proof_scope(claims[fix])[0], "rests_on": rests[fix],
                  "corrects": cid}
                 for cid, fix in corrected_of.items() if cid in paper and claims[fix].status in _PASSED]
    undecided = []
    bad = (str(Status.FAILED), str(Status.ERROR))
    for cid, rec in claims.items():
        if rec.status in bad:
            m = next((m for m in rec.methods if m.status in bad), None)
            why = _first_sentence(rec.error or (m.detail if m else ""))
            head, colon, _ = why.partition(": ")   # the reason, before the list of cases it applies to
            if colon and len(head) >= 30:
                why = head + " (the cases: in the claim's section)"
            undecided.append({"id": cid, "title": rec.title or cid, "status": str(rec.status),
                              "kind": kind[cid], "method": m.name if m else "", "why": why})
    consequences = [{"id": c, "status": str(claims[c].status), "kind": kind[c], "rests_on": rests[c],
                     "confirmed": claims[c].status in _PASSED}
                    for c in claims if rests[c]]
    n_errata = len(errata)
    paper_errata = sum(1 for e in errata if kind.get(e.claim, "paper") == "paper")
    headline = (f"{len(wrong)} of {len(paper)} claims of the paper refuted, {paper_errata} "
                f"{'erratum' if paper_errata == 1 else 'errata'}")
    triage = _triage(root_causes)
    if triage:   # the findings are what is wrong; the refuted claims are their evidence
        grave = sum(1 for t in triage if t["severity"] == "false-where-used")
        headline = (f"{len(triage)} {'finding' if len(triage) == 1 else 'findings'} about the paper ({grave} false "
                    f"where the paper uses {'it' if grave == 1 else 'them'}), shown by {len(wrong)} refuted claims of "
                    f"its {len(paper)} and {paper_errata} {'erratum' if paper_errata == 1 else 'errata'} on them")
    return {
        "headline": headline,
        "triage": triage,
        "wrong": wrong,
        "survives": survives,
        "beyond": [{"id": c, "status": str(claims[c].status), "statement": claims[c].statement}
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


def _witness_method(rec: ClaimResult) -> MethodResult | None:
    """The claim's rigorous refuting method, if any: a witness method (a name with ``witness``) that refuted, or a
    refuting method whose refutation a proven certificate record of its own carries (an exact argument)."""
    proven = {c.method for c in rec.certificates if c.verdict == "proven"}
    return next((m for m in rec.methods if m.status == str(Status.REFUTED)
                 and ("witness" in m.name or m.name in proven)), None)


def certificates(claims: Mapping[str, ClaimResult | Mapping[str, Any]]) -> dict[str, Any]:
    """Every certificate and rigorous witness of a run (``evidence["certificates"]``, :mod:`verify.prover.record`).

    Parameters
    ----------
    claims : Mapping[str, ClaimResult]
        ``results.claims``: each claim's typed certificate records (:attr:`~verify.core.results.ClaimResult.certificates`).

    Returns
    -------
    dict
        ``rows`` (one per claim, method and kind: the first record's statement (``same_as``: the first row with
        the same statement, whose text it does not repeat) and domain, ``records`` (how many),
        ``verdicts`` (``"81 proven"``), ``boxes`` and ``seconds`` summed), ``records`` (how many in all), ``counts``
        (records per kind and verdict), ``boxes`` and ``seconds`` in all, ``certified`` (the claims whose status is
        certified), ``refuted_without_witness`` (refuted claims with no decided witness method),
        ``parameter_box_findings`` (parameter-box records that did not prove their statement, one row each) and
        ``witnesses`` (the first proven witness record of each claim and method: its counterexample's exact fields
        and the scalar figures it quotes; issue 28, reproducible from the page).
    """
    groups: dict[tuple, dict] = {}
    findings_, witnesses, seen = [], [], set()
    counts: dict[str, dict[str, int]] = {}
    n = boxes = 0
    seconds = 0.0
    claims = typed_claims(claims)
    for cid, rec in claims.items():
        for c in rec.certificates:
            kind, verdict = c.kind, c.verdict
            dom = c.domain_text
            b, t = c.boxes, float(c.seconds)
            n, boxes, seconds = n + 1, boxes + b, seconds + t
            counts.setdefault(kind, {}).setdefault(verdict, 0)
            counts[kind][verdict] += 1
            g = groups.setdefault((cid, c.method, kind), {
                "id": cid, "method": c.method, "kind": kind, "statement": c.statement,
                "domain": dom, "records": 0, "by_verdict": {}, "boxes": 0, "seconds": 0.0})
            g["records"] += 1
            g["by_verdict"][verdict] = g["by_verdict"].get(verdict, 0) + 1
            g["boxes"] += b
            g["seconds"] += t
            if kind == "witness" and verdict == "proven" and c.witness and (cid, c.method) not in seen:
                seen.add((cid, c.method))   # the first of a method's witnesses (its records keep them all)
                # the counterexample exactly (its fields are exact rationals), with the figures the record quotes
                witnesses.append({"id": cid, "method": c.method, "witness": dict(c.witness),
                                  "figures": {k: v for k, v in c.extra.items()
                                              if isinstance(v, (int, float, str)) and not isinstance(v, bool)
                                              and len(str(v)) <= 60}})
            if kind == "parameter-box" and verdict != "proven":
                findings_.append({"id": cid, "method": c.method, "domain": dom, "verdict": verdict,
                                  "reason": c.extra.get("reason") or "", "witness": c.witness})
    rows = list(groups.values())
    first: dict[str, dict] = {}
    for g in rows:   # the table's text: the claim's section keeps every record whole
        g["same_as"] = first.get(g["statement"])    # a statement printed once: the later rows point to its first row
        first.setdefault(g["statement"], {"id": g["id"], "method": g["method"]})
        g["statement"] = _clip(g["statement"], 170)
        g["verdicts"] = ", ".join(f"{k} {v}" if g["records"] > 1 else k for k, v in sorted(g["by_verdict"].items()))
        if g["records"] > 1:
            g["domain"] = f"{g['records']} records; the first: " + _clip(g["domain"], 100)
        else:
            g["domain"] = _clip(g["domain"], 120)
    return {"rows": rows, "records": n, "counts": counts, "boxes": boxes, "seconds": seconds,
            "certified": [c for c, r in claims.items() if r.status == str(Status.CERTIFIED)],
            "refuted_without_witness": [c for c, r in claims.items()
                                        if r.status == str(Status.REFUTED) and _witness_method(r) is None],
            "parameter_box_findings": findings_, "witnesses": witnesses}

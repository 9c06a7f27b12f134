"""Findings: the root causes behind a run's refutations (issue 28, item 1). Paper-neutral (``verify.core``).

A claim's refutation is evidence; a *finding* is what is wrong with the paper: one root cause, stated in one
sentence, with its severity class (:data:`SEVERITIES`), its provenance (stated in the paper under audit, or taken
from a cited work, with the citation), the claims and errata it explains, what to change in the paper, and the
strongest evidence the finding claims for itself (:data:`EVIDENCE`). The paper's catalogue declares its findings
in the registry (:meth:`verify.core.registry.Registry.add_finding`); the runner judges them against the run's records
by :data:`FINDING_RULE` (:func:`finding_problems`, whose breaches go to ``run.rule_violations`` like the erratum
rule's) and writes each one's state to ``results.json`` (:func:`finding_states`). The cover and the summary count
findings; the claims are their evidence.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Iterable, Mapping, Sequence

__all__ = ["SEVERITIES", "PROVENANCES", "EVIDENCE", "FINDING_RULE", "REFUTING", "Finding", "FindingError",
           "FindingRuleSelfTestError", "erratum_key", "finding_problems", "finding_states", "finding_rule_self_test"]

#: the severity classes, the gravest first: key -> what it means
SEVERITIES = {
    "false-where-used": "a theorem is false where the paper uses it",
    "proof-gap": "a proof has a gap",
    "missing-hypothesis": "a hypothesis is missing",
    "informal-unsupported": "an informal claim is not supported",
    "notation": "notation",
    "typo": "typo",
}
#: where a finding comes from: stated in the paper under audit, or taken from a work it cites (then ``citation``)
PROVENANCES = ("this paper", "cited")
#: the kinds of evidence, the strongest first
EVIDENCE = ("symbolic proof", "rigorous witness", "sampled")
#: the erratum kinds a finding must account for (the ones that carry a refutation or a missing assumption)
REFUTING = ("false", "hypothesis")

FINDING_RULE = (
    "A finding is one root cause of what is wrong with the paper. Every refuted claim of the paper and every erratum "
    "of kind false or hypothesis belongs to exactly one finding; a refuted corrected statement (the toolkit's own) "
    "belongs to none. A finding is active when the run shows at least one of the claims or errata it explains, and "
    "then its declared evidence must be shown by the run: a symbolic proof by the claim method it names ending "
    "certified or refuted, a rigorous witness by a refuting method of one of its claims that records a proven witness "
    "certificate, sampled evidence by a refuting method or an erratum. A breach is listed in results.json under "
    "run.rule_violations. Its severity follows from what it says: a theorem false where the paper uses it names the "
    "uses; an informal or comparative claim not supported says what was measured. A claim whose check relies on a premise a finding contradicts (the paper's law where the "
    "finding shows it differs, a guarantee the finding breaks) states in its scope how it keeps clear of it; the "
    "catalogue is refused otherwise.")


class FindingError(ValueError):
    """A finding declared with a field outside its allowed values (the message names the field)."""


def erratum_key(claim: str, kind: str, by: str | None = None) -> str:
    """How a finding names the errata it explains: ``"<claim>:<kind>"``, every erratum of that kind about ``claim``
    that its own check records, or ``"<claim>:<kind>@<by>"``, those that the check of claim ``by`` records about it."""
    return f"{claim}:{kind}" if by in (None, claim) else f"{claim}:{kind}@{by}"


def _parse_key(key: str) -> tuple[str, str, str]:
    """``(claim, kind, by)`` of an :func:`erratum_key`."""
    head, _, by = key.partition("@")
    claim, _, kind = head.rpartition(":")
    return claim, kind, by or claim


@dataclass(frozen=True)
class Finding:
    """One root cause.

    Attributes
    ----------
    id : str
        Lowercase words and dashes.
    cause : str
        The cause, in one sentence.
    severity : str
        A key of :data:`SEVERITIES`.
    provenance : str
        One of :data:`PROVENANCES`.
    citation : str
        The cited work (``provenance == "cited"``), as the paper cites it, with where it says so.
    claims : tuple of str
        The refuted claims it explains.
    errata : tuple of str
        The errata it explains, as :func:`erratum_key` ``"<claim>:<kind>"`` or ``"<claim>:<kind>@<recorder>"``
        (kind false or hypothesis).
    change : str
        What to change in the paper.
    evidence : str
        The strongest evidence it claims (one of :data:`EVIDENCE`), shown by the run (:data:`FINDING_RULE`).
    location : str
        Where in the paper (section, equation, table).
    proof : tuple of str
        ``(claim, method)`` of the symbolic proof, when ``evidence == "symbolic proof"``.
    uses : tuple of str
        Where the paper uses what the finding contradicts: required for severity ``false-where-used`` (a theorem
        is false *where the paper uses it*; without a named use it is not that class).
    measured : str
        What was measured, required for severity ``informal-unsupported`` (an informal or comparative claim is not
        refuted by a proof but by a measurement, which the finding states).
    premise_of : tuple of str
        The claims whose checks rely on a premise this finding contradicts (the paper's law where the finding shows
        it differs, a guarantee the finding breaks): each must state in its scope how it keeps clear of it
        (``Claim.scope``; the registry refuses the catalogue otherwise).
    """

    id: str
    cause: str
    severity: str
    provenance: str
    claims: tuple[str, ...] = ()
    errata: tuple[str, ...] = ()
    change: str = ""
    evidence: str = "sampled"
    location: str = ""
    citation: str = ""
    proof: tuple[str, ...] = field(default=())
    premise_of: tuple[str, ...] = ()
    uses: tuple[str, ...] = ()
    measured: str = ""

    def __post_init__(self) -> None:
        def need(ok: bool, msg: str) -> None:
            if not ok:
                raise FindingError(f"finding {self.id!r}: {msg}")
        need(bool(self.id) and self.id == self.id.lower() and " " not in self.id, "id: lowercase words and dashes")
        need(bool(self.cause.strip()), "cause: a sentence is required")
        need(self.severity in SEVERITIES, f"severity {self.severity!r}: one of {', '.join(SEVERITIES)}")
        need(self.provenance in PROVENANCES, f"provenance {self.provenance!r}: one of {', '.join(PROVENANCES)}")
        need((self.provenance == "cited") == bool(self.citation.strip()),
             "citation: required exactly when the provenance is 'cited'")
        need(self.evidence in EVIDENCE, f"evidence {self.evidence!r}: one of {', '.join(EVIDENCE)}")
        need(bool(self.claims or self.errata), "claims, errata: it must explain at least one")
        need(bool(self.change.strip()), "change: say what to change in the paper")
        for key in self.errata:
            claim, kind, by = _parse_key(key)
            need(bool(claim) and bool(by) and kind in REFUTING,
                 f"errata: {key!r} is not '<claim>:<false|hypothesis>' or '<claim>:<false|hypothesis>@<claim>'")
        need((self.severity == "false-where-used") == bool(self.uses),
             "uses: where the paper uses it is named exactly when the severity is false-where-used")
        need((self.severity == "informal-unsupported") == bool(self.measured.strip()),
             "measured: what was measured is stated exactly when the severity is informal-unsupported")
        need((self.evidence == "symbolic proof") == (len(self.proof) == 2),
             "proof: (claim, method) is required exactly when the evidence is a symbolic proof")

    @property
    def explains(self) -> tuple[str, ...]:
        """Every claim the finding names (its refuted claims, then the claims of its errata)."""
        return tuple(dict.fromkeys([*self.claims, *(_parse_key(k)[0] for k in self.errata)]))

    def to_dict(self) -> dict[str, Any]:
        """The declared fields, JSON form."""
        return {"id": self.id, "cause": self.cause, "severity": self.severity,
                "severity_text": SEVERITIES[self.severity], "provenance": self.provenance, "citation": self.citation,
                "location": self.location, "claims": list(self.claims), "errata": list(self.errata),
                "change": self.change, "evidence": self.evidence, "proof": list(self.proof),
                "premise_of": list(self.premise_of), "uses": list(self.uses), "measured": self.measured}


def _refuting_errata(records: Mapping[str, Mapping[str, Any]]) -> dict[str, list[str]]:
    """``erratum_key -> [the claims whose records carry it]`` for every erratum of kind false or hypothesis."""
    out: dict[str, list[str]] = {}
    for cid, rec in records.items():
        for e in rec.get("errata") or ():
            if e.get("kind") in REFUTING:
                out.setdefault(erratum_key(e.get("claim") or cid, e["kind"], cid), []).append(cid)
    return out


def _shown(f: Finding, records: Mapping[str, Mapping[str, Any]], errata: Mapping[str, Any]) -> str | None:
    """The strongest evidence of :data:`EVIDENCE` that the run's records show for ``f`` (``None``: none)."""
    if f.proof:
        rec = records.get(f.proof[0]) or {}
        if any(m.get("name") == f.proof[1] and m.get("status") in ("certified", "refuted")
               for m in rec.get("methods") or ()):
            return EVIDENCE[0]
    refuting = []
    for cid in f.claims:
        rec = records.get(cid) or {}
        if rec.get("status") == "refuted":
            refuting += [(rec, m["name"]) for m in rec.get("methods") or () if m.get("status") == "refuted"]
    for rec, name in refuting:
        certs = (rec.get("evidence") or {}).get("certificates") or () if isinstance(rec.get("evidence"), Mapping) else ()
        if any(c.get("method") == name and c.get("kind") == "witness" and c.get("verdict") == "proven" for c in certs):
            return EVIDENCE[1]
    if refuting or any(k in errata for k in f.errata):
        return EVIDENCE[2]
    return None


def finding_states(findings: Sequence[Finding], records: Mapping[str, Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Each finding as the run shows it: its declared fields, with ``active`` (the run shows one of its claims
    refuted or one of its errata), ``claims_refuted`` and ``errata_shown`` (those of the run), ``evidence_shown``
    (the strongest the run's records show, :func:`_shown`) and ``statuses`` of every claim it names that ran."""
    errata = _refuting_errata(records)
    out = []
    for f in findings:
        refuted = [c for c in f.claims if (records.get(c) or {}).get("status") == "refuted"]
        shown = [k for k in f.errata if k in errata]
        out.append({**f.to_dict(), "active": bool(refuted or shown), "claims_refuted": refuted, "errata_shown": shown,
                    "evidence_shown": _shown(f, records, errata) if (refuted or shown) else None,
                    "statuses": {c: records[c].get("status") for c in f.explains if c in records}})
    return out


def finding_problems(findings: Sequence[Finding], records: Mapping[str, Mapping[str, Any]],
                     corrected: Iterable[str] = ()) -> list[str]:
    """The breaches of :data:`FINDING_RULE` in a run (``results.json`` ``claims``); ``corrected`` are the ids of the
    corrected statements (the toolkit's own, which belong to no finding)."""
    corrected = set(corrected)
    problems = []
    ids = [f.id for f in findings]
    problems += [f"finding {i!r} is declared twice" for i in sorted({i for i in ids if ids.count(i) > 1})]
    for cid, rec in records.items():
        if rec.get("status") != "refuted":
            continue
        owners = [f.id for f in findings if cid in f.claims]
        if cid in corrected:
            if owners:
                problems.append(f"the corrected statement {cid!r} is the toolkit's own but belongs to finding(s) "
                                f"{', '.join(owners)}")
        elif len(owners) != 1:
            problems.append(f"the refuted claim {cid!r} belongs to {len(owners)} findings"
                            + (f" ({', '.join(owners)})" if owners else "") + "; it must belong to exactly one")
    for key in _refuting_errata(records):
        owners = [f.id for f in findings if key in f.errata]
        if len(owners) != 1:
            problems.append(f"the erratum {key!r} belongs to {len(owners)} findings"
                            + (f" ({', '.join(owners)})" if owners else "") + "; it must belong to exactly one")
    for state in finding_states(findings, records):
        if not state["active"]:
            continue
        got = state["evidence_shown"]
        if got is None or EVIDENCE.index(got) > EVIDENCE.index(state["evidence"]):
            problems.append(f"finding {state['id']!r} declares {state['evidence']} as its evidence but the run shows "
                            f"{got or 'none'}")
    return problems


class FindingRuleSelfTestError(AssertionError):
    """:func:`finding_rule_self_test` found the finding rule giving a wrong answer on a known case."""


def finding_rule_self_test() -> None:
    """Negative and positive controls of :func:`finding_problems` on known cases: an unexplained refutation, one
    explained twice, an erratum that no finding explains, a corrected statement claimed by a finding, evidence
    claimed beyond what the records show, and a clean run. The runner calls it before a run; raises
    :class:`FindingRuleSelfTestError`."""
    witness = {"certificates": [{"method": "w", "kind": "witness", "verdict": "proven"}]}
    records = {"a": {"status": "refuted", "methods": [{"name": "w", "status": "refuted"}], "evidence": witness,
                     "errata": [{"claim": "a", "kind": "false"}]},
               "b": {"status": "certified", "methods": [{"name": "s", "status": "certified"}],
                     "errata": [{"claim": "b", "kind": "hypothesis"}, {"claim": "b", "kind": "typo"}]},
               "c": {"status": "refuted", "methods": [{"name": "g", "status": "refuted"}], "evidence": {},
                     "errata": [{"claim": "c", "kind": "false"}]},
               "a-corrected": {"status": "refuted", "methods": [{"name": "g", "status": "refuted"}], "errata": []},
               "d": {"status": "verified", "methods": [], "errata": [{"claim": "a", "kind": "false"}]}}

    def F(i, claims=(), errata=(), evidence="sampled", proof=()):
        return Finding(i, "cause.", "proof-gap", "this paper", tuple(claims), tuple(errata), "change.", evidence,
                       proof=tuple(proof))
    good = [F("f1", ["a"], ["a:false"], "rigorous witness"), F("f2", [], ["b:hypothesis"], "symbolic proof", ("b", "s")),
            F("f3", ["c"], ["c:false", "a:false@d"])]
    cases = [
        (good, 0),
        (good[:2], 3),                                                        # c, its erratum, d's about a
        ([good[0], good[1], F("f3", ["c"], ["c:false"])], 1),                 # d's erratum about a is not a's own
        (good + [F("f4", ["a"])], 1),                                          # a explained twice
        ([good[0], F("f2", [], ["b:false"]), good[2]], 1),                     # b:hypothesis unexplained (f2 inactive)
        (good + [F("f5", ["a-corrected"])], 1),                                # a corrected statement is no finding's
        ([good[0], good[1], F("f3", ["c"], ["c:false", "a:false@d"], "rigorous witness")], 1),   # c: no witness
        ([good[0], F("f2", [], ["b:hypothesis"], "symbolic proof", ("b", "t")), good[2]], 1),   # no such method
    ]
    wrong = []
    for i, (fs, n) in enumerate(cases):
        got = finding_problems(fs, records, corrected=("a-corrected",))
        if len(got) != n:
            wrong.append(f"case {i}: {len(got)} problem(s) {got} (expected {n})")
    states = {s["id"]: s for s in finding_states(good, records)}
    if [states[k]["evidence_shown"] for k in ("f2", "f1", "f3")] != list(EVIDENCE):
        wrong.append(f"evidence shown: {[states[k]['evidence_shown'] for k in ('f1', 'f2', 'f3')]}")
    if wrong:
        raise FindingRuleSelfTestError("the finding rule is broken: " + "; ".join(wrong))

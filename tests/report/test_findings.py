"""The executive summary and the consequence map (verify/report/findings.py), and the corrected statements the
catalogue owes every refuted claim."""
import verify.paper.claims  # noqa: F401  (declares the catalogue)
from verify.core import REGISTRY, Status
from verify.report.findings import claim_kind, findings, rests_on_refuted
from verify.report.render import render_tex


def _rec(status, depends=(), section="5 Something", **extra):
    return {"status": status, "expected": status, "title": f"T {status}", "location": "L", "statement": "S.",
            "section": section, "depends": list(depends), "methods": [{"name": "m", "status": status, "detail": "d"}],
            "errata": [], "figures": [], "derivation": [], "evidence": {}, "seconds": 0.1, **extra}


def _claims():
    return {
        "base": _rec("certified"),
        "wrong": _rec("refuted", ["base"]),
        "uses-wrong": _rec("verified", ["wrong"]),
        "uses-uses": _rec("failed", ["uses-wrong"]),
        "apart": _rec("verified", ["base"]),
        "wrong-corrected": _rec("verified", section="C Corrected statements", corrects="wrong"),
        "value": _rec("failed", section="B Beyond the paper"),
    }


def _errata():
    return [{"claim": "wrong", "kind": "false", "printed": "p", "derived": "what holds instead", "detail": "w"},
            {"claim": "base", "kind": "typo", "printed": "p", "derived": "d", "detail": "w"}]


def test_claims_are_told_apart():
    c = _claims()
    assert [claim_kind(c[k]) for k in ("base", "wrong-corrected", "value")] == ["paper", "corrected", "beyond"]


def test_resting_on_a_refuted_claim_is_transitive_and_does_not_follow_corrects():
    rests = rests_on_refuted(_claims())
    assert rests["uses-wrong"] == ["wrong"] and rests["uses-uses"] == ["wrong"]
    assert rests["base"] == [] and rests["apart"] == [] and rests["wrong"] == []
    assert rests["wrong-corrected"] == []     # it corrects `wrong`, it does not use it


def test_the_summary_names_what_is_wrong_what_survives_and_the_consequences():
    f = findings(_claims(), _errata())
    assert f["headline"] == "1 of 5 claims of the paper refuted, 2 errata"
    (w,) = f["wrong"]
    assert w["id"] == "wrong" and w["kind"] == "false" and w["reason"] == "what holds instead"
    assert w["corrected"] == {"id": "wrong-corrected", "status": "verified", "statement": "S."}
    # the paper's claims that hold, then the corrected form of the refuted one (it survives as corrected)
    assert [s["id"] for s in f["survives"]] == ["base", "uses-wrong", "apart", "wrong-corrected"]
    assert [s["corrects"] for s in f["survives"]] == ["", "", "", "wrong"]
    assert {c["id"]: c["confirmed"] for c in f["consequences"]} == {"uses-wrong": True, "uses-uses": False}
    assert {u["id"] for u in f["undecided"]} == {"uses-uses", "value"}


def test_the_rendered_summary_names_every_refuted_claim(tmp_path):
    results = {"schema": 1, "paper": "P", "parameters": {}, "run": {}, "claims": _claims(), "errata": _errata(),
               "environment": {}, "timing": {}}
    tex = render_tex(results, tmp_path, tmp_path / "r.tex").read_text()
    summary = tex[tex.index(r"\section{Executive summary}"):tex.index(r"\section{Summary of every claim}")]
    for cid, rec in results["claims"].items():
        if rec["status"] == "refuted":
            assert rf"\texttt{{{cid}}}" in summary
    assert "1 of 5 claims of the paper refuted, 2 errata" in tex[:tex.index(r"\section{Executive summary}")]  # cover
    assert r"\section{Consequence map}" in tex


def test_every_refuted_claim_has_a_decided_corrected_claim():
    """CLAIMS.md, Corrected statements: each claim the toolkit refutes at the paper's parameters has `<id>-corrected`,
    expected to be decided there (certified or verified)."""
    declared = {c.corrects: c for c in REGISTRY if c.corrects is not None}
    for claim in REGISTRY:
        if claim.corrects is None and claim.expected is Status.REFUTED:
            assert claim.id in declared, f"{claim.id} is refuted but has no {claim.id}-corrected"
            assert declared[claim.id].expected in (Status.CERTIFIED, Status.VERIFIED), declared[claim.id].id


def test_a_rule_violation_across_claims_is_shown(tmp_path):
    results = {"schema": 1, "paper": "P", "parameters": {}, "run": {"rule_violations": ["'x' records an erratum"]},
               "claims": _claims(), "errata": _errata(), "environment": {}, "timing": {}}
    tex = render_tex(results, tmp_path, tmp_path / "r.tex").read_text()
    assert "A rule is broken across claims" in tex and "records an erratum" in tex


def test_the_cover_counts_findings_and_the_triage_lists_them_gravest_first(tmp_path):
    """With findings in the results (issue 28), the headline counts root causes, not refuted claims, and the
    executive summary opens with their triage: one row and one paragraph per active finding."""
    from verify.core.findings import Finding, finding_states
    claims = _claims()
    claims["wrong"]["errata"] = [_errata()[0]]
    fs = [Finding("typo-in-b", "A typo.", "typo", "this paper", errata=(), claims=("wrong",), change="Fix it."),
          Finding("wrong-lemma", "The lemma is false.", "false-where-used", "cited", citation="[3]",
                  errata=("wrong:false",), change="Restrict it.", uses=("Theorem 2's proof",))]
    states = finding_states(fs, claims)
    f = findings(claims, _errata(), states)
    assert f["headline"] == ("2 findings about the paper (1 false where the paper uses it), shown by 1 refuted "
                             "claims of its 5 and 2 errata on them")
    assert [t["id"] for t in f["triage"]] == ["wrong-lemma", "typo-in-b"]
    assert f["triage"][0]["source"] == "cited: [3]" and f["triage"][0]["affected"] == ["wrong"]
    results = {"schema": 1, "paper": "P", "parameters": {}, "run": {}, "claims": claims, "errata": _errata(),
               "findings": states, "environment": {}, "timing": {}}
    tex = render_tex(results, tmp_path, tmp_path / "r.tex").read_text()
    assert f["headline"] in tex[:tex.index(r"\section{Executive summary}")]
    summary = tex[tex.index(r"\section{Executive summary}"):tex.index(r"\section{Summary of every claim}")]
    assert summary.index("wrong-") < summary.index("typo-") < summary.index(r"\subsection{The refuted claims}")


def test_where_a_certified_claim_is_proven_is_read_from_its_certificates():
    """Issue 28, item 3: a parameter box, a point only, or exact methods with no certificate; nothing for a claim that
    is not certified."""
    from verify.core.results import typed_claims
    from verify.report.findings import proof_scope

    def cert(kind, domain):
        return {"method": "m", "kind": kind, "statement": "s", "domain": domain, "verdict": "proven", "boxes": 1,
                "seconds": 0.1, "witness": None,
                "negative_control": {"count": 1, "passed": True, "kinds": ["shifted"], "margin": 0.1}}
    box = cert("parameter-box", {"rho_v": ["147/250", "153/250"], "s": ["0", "1"]})
    recs = typed_claims({"b": _rec("certified", evidence={"certificates": [cert("point", {"s": ["0", "1"]}), box]}),
                         "p": _rec("certified", evidence={"certificates": [cert("point", {"s": ["0", "1"]})]}),
                         "e": _rec("certified"), "v": _rec("verified")})
    assert proof_scope(recs["b"]) == ("box", "at the run's parameters and on a parameter box (rho_v in [147/250, "
                                              "153/250])")
    assert proof_scope(recs["p"])[0] == "point" and proof_scope(recs["e"])[0] == "exact"
    assert proof_scope(recs["v"]) == ("", "")

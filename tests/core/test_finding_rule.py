"""Findings (issue 28, item 1): one root cause each; every refutation and every refuting erratum of a run belongs to
exactly one; a finding's declared evidence must be shown by the run; the rule is self-tested before every run."""
import pytest

from verify.core import findings as F
from verify.core.findings import Finding, FindingError, finding_problems, finding_states


def _f(**kw):
    base = dict(id="f", cause="A cause.", severity="proof-gap", provenance="this paper", claims=("a",),
                change="Say so.")
    return Finding(**{**base, **kw})


@pytest.mark.parametrize("field, value, words", [
    ("severity", "bad", "severity 'bad': one of false-where-used"),
    ("provenance", "elsewhere", "provenance 'elsewhere'"),
    ("citation", "[3]", "citation: required exactly when the provenance is 'cited'"),
    ("evidence", "hunch", "evidence 'hunch'"),
    ("claims", (), "it must explain at least one"),
    ("change", " ", "change: say what to change"),
    ("id", "Has Space", "id: lowercase"),
    ("severity", "false-where-used", "uses: where the paper uses it is named exactly when"),
    ("severity", "informal-unsupported", "measured: what was measured is stated exactly when"),
    ("uses", ("Sec. 2",), "uses: where the paper uses it is named exactly when"),
])
def test_a_finding_outside_its_fields_is_refused_naming_the_field(field, value, words):
    with pytest.raises(FindingError, match=words.replace("(", r"\(").replace(")", r"\)")):
        _f(**{field: value})


def test_errata_keys_and_proofs_are_checked():
    with pytest.raises(FindingError, match="errata: 'a:typo'"):
        _f(errata=("a:typo",))
    with pytest.raises(FindingError, match="proof: \\(claim, method\\) is required"):
        _f(evidence="symbolic proof")
    assert _f(errata=("b:false@c",)).explains == ("a", "b")
    assert F.erratum_key("a", "false", "a") == "a:false" and F.erratum_key("a", "false", "c") == "a:false@c"


def test_the_self_test_catches_a_rule_that_finds_nothing(monkeypatch):
    F.finding_rule_self_test()
    monkeypatch.setattr(F, "finding_problems", lambda *a, **k: [])
    with pytest.raises(F.FindingRuleSelfTestError, match="the finding rule is broken"):
        F.finding_rule_self_test()


def test_a_refutation_no_finding_explains_is_a_violation_and_an_inactive_finding_is_none():
    records = {"a": {"status": "refuted", "methods": [{"name": "m", "status": "refuted"}],
                     "errata": [{"claim": "a", "kind": "false"}]},
               "b": {"status": "certified", "methods": [], "errata": []}}
    one = _f(errata=("a:false",))
    assert finding_problems([one], records) == []
    assert any("'a' belongs to 0 findings" in p for p in finding_problems([], records))
    idle = _f(id="g", claims=("b",))
    assert finding_problems([one, idle], records) == []        # b is not refuted here: g is inactive, no breach
    states = {s["id"]: s for s in finding_states([one, idle], records)}
    assert states["f"]["active"] and not states["g"]["active"] and states["g"]["evidence_shown"] is None
    assert states["f"]["statuses"] == {"a": "refuted"}


def test_a_claim_that_relies_on_a_contradicted_premise_must_state_its_scope():
    """A finding's premise_of claims each say how their check keeps clear of the premise it contradicts; a scope
    about a finding that does not list the claim is refused too (issue 28, item 2)."""
    from verify.core.registry import Claim, Registry
    from verify.core.status import Status

    def reg(scope=(), premise_of=("c",)):
        r = Registry()
        r.add(Claim(id="c", title="C", location="L", statement="S.", section="1", expected=Status.VERIFIED,
                    scope=tuple(scope)))
        r.add(Claim(id="a", title="A", location="L", statement="S.", section="1", expected=Status.REFUTED))
        r.add_finding(_f(claims=("a",), premise_of=premise_of))
        return r
    reg(scope=(("f", "the check plays the corrected law"),)).check_findings()
    with pytest.raises(ValueError, match="contradicts a premise of c, which do\\(es\\) not state in its scope"):
        reg().check_findings()
    with pytest.raises(ValueError, match="states a scope about finding 'f', which does not list it"):
        reg(scope=(("f", "x"),), premise_of=()).check_findings()


def test_the_paper_claims_that_rest_on_a_contradicted_premise_state_their_scope():
    from verify.core.registry import load_claims
    r = load_claims()
    relying = {c: f.id for f in r.findings for c in f.premise_of}
    assert relying == {"commutative-diagram": "theorem-5-extra-roots", "table-1": "table-1-stall",
                       "theorem-2": "table-1-stall", "theorem-4": "table-1-stall"}
    assert all(dict(r[c].scope)[f] and r[c].metadata()["scope"][f] for c, f in relying.items())


def test_a_refuted_value_hji_carries_its_erratum_and_belongs_to_a_finding():
    """value-hji refutes through universal-surface's exact argument (and its HJI comparison under --thorough): its
    record then carries an erratum of kind false (the erratum rule; it ended error without one) and the finding
    synthesis-off-axis explains both."""
    from verify.core import Outcome, Status
    from verify.core.registry import load_claims
    from verify.core.rules import erratum_rule_problems
    from verify.paper.claims.value import not_the_value_erratum
    out = Outcome()
    not_the_value_erratum(out, "the synthesis is not the value: US +0.21 beyond 3 error bars")
    errata = [e.for_claim("value-hji") for e in out.errata]
    assert erratum_rule_problems("value-hji", Status.REFUTED, errata) == []
    r = load_claims()
    records = {"value-hji": {"status": "refuted", "methods": [{"name": "synthesis-vs-hji", "status": "refuted"}],
                             "errata": [{"claim": "value-hji", "kind": "false"}]},
               "universal-surface": {"status": "refuted", "methods": [{"name": "reply-bound-witness", "status": "refuted"},
                                                                      {"name": "viscosity-supersolution",
                                                                       "status": "refuted"}],
                                     "errata": [{"claim": "universal-surface", "kind": "false"}],
                                     "evidence": {"certificates": [{"method": "reply-bound-witness", "kind": "witness",
                                                                    "verdict": "proven"}]}}}
    assert finding_problems(r.findings, records) == []
    # the finding's symbolic proof is universal-surface's viscosity-supersolution: a run without it shows less
    records["universal-surface"]["methods"] = records["universal-surface"]["methods"][:1]
    assert finding_problems(r.findings, records) == [
        "finding 'synthesis-off-axis' declares symbolic proof as its evidence but the run shows rigorous witness"]

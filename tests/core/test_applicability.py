"""Issue 27, item 1: applicability pinned. A hypothesis skip is a correct answer only where an independent judgment
(the hypothesis's re-check, or at the paper's own parameters the catalogue's expectation that every claim applies)
agrees that the hypothesis fails; a wrong hypothesis test deviates instead of passing as a skip."""
import math
from fractions import Fraction
from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st

from verify.core import REGISTRY, Claim, HypothesisNotMet, MethodResult, Outcome, Registry, RunRecord, Status, deviates, rules
from verify.core.records import RecordError
from verify.core.results import ClaimResult
from verify.core import runner
from verify.core.runner import RunConfig, run_claims, unexpected
from verify.paper.claims.catalogue import capture_exact, capture_from_everywhere
from verify.paper.params import DEFAULTS, GameParameters, barrier_closes

EDGE = sorted((Path(__file__).resolve().parents[3] / "shared" / "params" / "edge").glob("*.toml"))
CLOSED = GameParameters(l=1.0, b=1.0, Vp_max=1.0, Ve_max=0.9, Ve=0.3, q1=(2.0, 2.0))


def _run(params, ids=("theorem-5",), tmp_path=None):
    return run_claims(RunConfig(params=params, ids=ids, quick=True, jobs=1, cache_dir=None, figure_dir=tmp_path,
                                progress=False))


def _float_test_wrong(monkeypatch, closes=True):
    """The float hypothesis test broken: the barrier 'closes' (or never does) whatever the parameters."""
    monkeypatch.setattr(GameParameters, "barrier_closes", property(lambda self: closes))


# ----- (a) a wrong hypothesis test at the paper's parameters, and at an edge file, deviates ----------------------
@pytest.mark.parametrize("where", ["paper", "p01_b_near_l.toml"])
def test_a_wrong_hypothesis_test_deviates(monkeypatch, tmp_path, where):
    params = DEFAULTS if where == "paper" else GameParameters.from_toml(next(p for p in EDGE if p.name == where))
    _float_test_wrong(monkeypatch)
    res = _run(params, tmp_path=tmp_path)
    rec = res["claims"]["theorem-5"]
    assert rec["status"] == "skipped" and rec["hypothesis_failed"] and rec["hypothesis_recheck"] == "holds", rec
    assert "hypothesis 'capture'" in rec["skip_reason"] and "the hypothesis test is wrong" in rec["skip_reason"]
    assert "barrier closes" in rec["skip_reason"]   # the test's answer, beside the independent one
    assert ("the paper's own" if where == "paper" else "the barrier is open") in rec["skip_reason"]
    assert deviates(rec) and ClaimResult.from_dict("theorem-5", rec).deviates()
    assert unexpected(res) == [("theorem-5", "skipped", "refuted")]   # the run exits 1, not 0


def test_a_float_test_that_misses_a_closed_barrier_deviates(monkeypatch, tmp_path):
    """The other way round: the test says capture holds where the exact re-check says the barrier closes. The claim
    is not run outside its hypothesis; the skip deviates."""
    _float_test_wrong(monkeypatch, closes=False)
    res = _run(CLOSED, tmp_path=tmp_path)
    rec = res["claims"]["theorem-5"]
    assert rec["status"] == "skipped" and not rec.get("hypothesis_failed") and rec["hypothesis_recheck"] == "fails"
    assert "its test says it holds, but the independent re-check says it fails" in rec["skip_reason"]
    assert unexpected(res)[0] == ("theorem-5", "skipped", "refuted")   # then its pinned methods, none reported
    assert all(c.startswith("theorem-5/") and st == "skipped" for c, st, _ in unexpected(res)[1:])


# ----- (b) the correct hypothesis at barrier-closing parameters still skips without deviating --------------------
def test_a_correct_hypothesis_skip_is_no_deviation(tmp_path):
    res = _run(CLOSED, ids=("theorem-5", "lemma-4"), tmp_path=tmp_path)
    for cid, rec in res["claims"].items():
        assert rec["status"] == "skipped" and rec["hypothesis_failed"] and rec["hypothesis_recheck"] == "fails", cid
        assert rec["skip_reason"].startswith("hypothesis fails: the barrier closes")
        assert "the independent re-check agrees: exactly" in rec["skip_reason"]
        assert not deviates(rec)
    assert unexpected(res) == []


def test_a_checks_own_hypothesis_skip_at_the_reference_parameters_deviates(monkeypatch, tmp_path):
    """A hypothesis the check decides itself (HypothesisNotMet, no re-check): exempt elsewhere, a deviation at the
    reference parameters, where the catalogue expects every claim to apply."""
    def scenario_missing(ctx):
        raise HypothesisNotMet("no initial state lies in the region")
    reg = Registry()
    reg.add(Claim("t", "T", "Theorem 1", "t", "S", methods=("m",), expected=Status.VERIFIED, check=scenario_missing))
    monkeypatch.setattr(runner, "_load_checks", lambda: reg)
    elsewhere = _run(CLOSED, ids=("t",), tmp_path=tmp_path)
    rec = elsewhere["claims"]["t"]
    assert rec["hypothesis_failed"] and "hypothesis_recheck" not in rec and "no independent re-check" in rec["skip_reason"]
    assert unexpected(elsewhere) == []
    reg.set_reference(DEFAULTS)
    assert unexpected(elsewhere := _run(CLOSED, ids=("t",), tmp_path=tmp_path)) == []
    at_ref = _run(DEFAULTS, ids=("t",), tmp_path=tmp_path)
    rec = at_ref["claims"]["t"]
    assert rec["hypothesis_recheck"] == "holds" and "reference parameters" in rec["skip_reason"]
    assert unexpected(at_ref) == [("t", "skipped", "verified")]


# ----- (c) the re-check agrees with the float test away from the boundary; near it, disagreement is reported ------
def test_the_paper_parameters_are_the_reference_and_capture_holds_there():
    assert REGISTRY.is_reference(DEFAULTS) and REGISTRY.is_reference(GameParameters(l=2.0, b=1.5, Vp_max=3.0,
                                                                                   Ve_max=1.8, Ve=0.9,
                                                                                   q1=(1.6726, 1.2522)))
    assert not REGISTRY.is_reference(CLOSED)
    assert capture_from_everywhere(DEFAULTS) is None and capture_exact(DEFAULTS)[0] is True


def test_the_recheck_agrees_with_the_test_on_every_edge_file():
    assert len(EDGE) == 14, EDGE
    closed = []
    for path in EDGE:
        p = REGISTRY.canonical(GameParameters.from_toml(path))
        holds, how = capture_exact(p)
        assert (capture_from_everywhere(p) is None) is holds, (path.name, how)
        closed += [] if holds else [path.name]
    assert closed == ["p04_vemax_095.toml", "p06_barrier_08.toml"]   # every other edge file: capture claims apply


def _exact_gap(rho_v: float, rho_d: float) -> float:
    v, d = Fraction(repr(rho_v)), Fraction(repr(rho_d))
    return float(v ** 4 * d ** 2 - (1 - v ** 2))


@settings(max_examples=400, deadline=None, derandomize=True)
@given(st.floats(0.001, 0.999), st.floats(0.001, 1.0))
def test_the_recheck_agrees_with_the_test_away_from_the_boundary(rho_v, rho_d):
    if abs(_exact_gap(rho_v, rho_d)) < 1e-9:
        return
    p = GameParameters(l=1.0, b=rho_d, Vp_max=1.0, Ve_max=rho_v, Ve=rho_v / 2, q1=(2.0, 2.0))
    assert capture_exact(p)[0] is (capture_from_everywhere(p) is None) is (not barrier_closes(rho_v, rho_d))


def _near_boundary_disagreements():
    """Parameters within a few ulps of the boundary rho_v^4 rho_d^2 = 1 - rho_v^2 where the float test and the exact
    re-check disagree (the float test answers by arccos and tan, each rounded)."""
    out = []
    for rho_d in (0.5, 0.75, 0.9):
        u = (math.sqrt(1 + 4 * rho_d ** 2) - 1) / (2 * rho_d ** 2)
        x = math.sqrt(u)
        for k in range(-40, 41):
            v = x + k * 2.0 ** -53
            p = GameParameters(l=1.0, b=rho_d, Vp_max=1.0, Ve_max=v, Ve=v / 2, q1=(2.0, 2.0))
            if capture_exact(p)[0] is not (capture_from_everywhere(p) is None):
                out.append(p)
    return out


def test_near_the_boundary_the_float_tests_disagreement_is_reported(tmp_path, monkeypatch):
    near = _near_boundary_disagreements()
    assert near, "no disagreement near the boundary: the float test would be exact there"
    reg = Registry()   # no canonical rounding: the parameters as given, within ulps of the boundary
    reg.hypothesis("capture", capture_from_everywhere, recheck=capture_exact)
    reg.add(Claim("d", "D", "", "d", "S", methods=("m",), requires=("capture",), expected=Status.CERTIFIED,
                  check=lambda ctx: Outcome([MethodResult("m", Status.CERTIFIED, "ok")])))
    monkeypatch.setattr(runner, "_load_checks", lambda: reg)
    for p in near:
        res = _run(p, ids=("d",), tmp_path=tmp_path)
        rec = res["claims"]["d"]
        float_says_closes = capture_from_everywhere(p) is not None
        assert rec["status"] == "skipped" and bool(rec.get("hypothesis_failed")) is float_says_closes, (p, rec)
        assert rec["hypothesis_recheck"] == ("holds" if float_says_closes else "fails")
        assert "the hypothesis test is wrong" in rec["skip_reason"] and "exactly" in rec["skip_reason"]
        assert unexpected(res)[0] == ("d", "skipped", "certified"), (p, rec)


# ----- (d) the rule self-test catches a deviation rule that exempts every hypothesis skip again ------------------
@pytest.mark.parametrize("broken", [
    lambda r: False if r.get("hypothesis_failed") else r.get("status") != r.get("expected"),   # the old rule
    lambda r: False if r.get("status") == "skipped" else r.get("status") != r.get("expected"),
])
def test_the_rule_self_test_catches_a_rule_that_exempts_every_skip(monkeypatch, broken):
    rules.rule_self_test()
    monkeypatch.setattr(rules, "deviates", broken)
    with pytest.raises(rules.RuleSelfTestError, match="deviation case"):
        rules.rule_self_test()


# ----- the record's field -----------------------------------------------------------------------------------------
def test_hypothesis_recheck_round_trips_and_is_validated():
    for rec in (RunRecord(Status.SKIPPED, Status.VERIFIED, skip_reason="x", hypothesis_failed=True,
                          hypothesis_recheck="holds"),
                RunRecord(Status.SKIPPED, Status.VERIFIED, skip_reason="x", hypothesis_recheck="fails")):
        assert RunRecord.from_dict(rec.to_dict()) == rec and rec.to_dict()["hypothesis_recheck"]
    for bad, message in (({"hypothesis_recheck": "maybe"}, "one of holds, fails"),
                         ({"hypothesis_recheck": "holds"}, "only beside hypothesis_failed"),
                         ({"status": "verified", "skip_reason": None, "hypothesis_recheck": "fails"},
                          "needs the status skipped")):
        fields = {"status": Status.SKIPPED, "expected": Status.VERIFIED, "skip_reason": "x", **bad}
        with pytest.raises(RecordError, match=message):
            RunRecord(**fields)


def test_a_recheck_must_answer_a_bool_and_a_sentence():
    reg = Registry()
    reg.hypothesis("h", lambda p: "fails", recheck=lambda p: ("yes", "how"))
    reg.add(Claim("x", "X", "", "", "S", methods=("m",), requires=("h",), expected=Status.VERIFIED,
                  check=lambda ctx: Outcome()))
    with pytest.raises(TypeError, match="not \\(bool, str\\)"):
        reg.judge(reg["x"], DEFAULTS)


def test_the_hypotheses_code_keys_the_cached_record():
    """A cached record was keyed by its check's module and the runner only: a changed hypothesis test or re-check
    (they decide whether the claim runs at all) kept serving the old record."""
    import verify.paper.claims  # noqa: F401
    from verify.core import REGISTRY
    needs = [c for c in REGISTRY if "capture" in c.requires]
    assert needs
    for c in needs:
        assert "verify.paper.claims.catalogue" in REGISTRY.hook_modules(c)
    free = next(c for c in REGISTRY if not c.requires)
    assert "verify.paper.claims.catalogue" not in REGISTRY.hook_modules(free) or free.check.__module__.endswith("catalogue")

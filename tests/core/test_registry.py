"""The claims registry and the runner: ordering, isolation of failures, unknown ids, caching, summaries; the
catalogue's declared methods (parametrized over the registry); the typed records and their one schema."""
import json

import pytest

import verify.paper.claims  # noqa: F401  (declares the catalogue and attaches the checks)
import verify.core.runner as runner
from verify.core.cache import Cache
from verify.paper.params import DEFAULTS
from verify.core import REGISTRY, Claim, Context, MethodResult, Outcome, Registry, Status, UnknownClaimError, summarize
from verify.core.runner import RunConfig, run_claims, unexpected


def _ok(ctx):
    out = Outcome()
    out.method("exact", Status.CERTIFIED, "fine")
    out.evidence["n"] = 3
    return out


def _boom(ctx):
    raise ZeroDivisionError("deliberate failure inside a check")


def _registry():
    from verify.paper.claims.catalogue import capture_from_everywhere
    reg = Registry(paper="A paper")
    reg.hypothesis("capture", capture_from_everywhere)
    ex = ("exact",)
    reg.add(Claim("a", "A", "Eq. (1)", "a holds", "S", methods=ex, expected=Status.CERTIFIED, check=_ok))
    reg.add(Claim("b", "B", "Eq. (2)", "b holds", "S", depends=("a",), methods=ex, expected=Status.CERTIFIED, check=_boom))
    reg.add(Claim("c", "C", "Eq. (3)", "c holds", "S", depends=("b",), methods=ex, expected=Status.CERTIFIED, check=_ok))
    reg.add(Claim("d", "D", "Eq. (4)", "d holds", "S", methods=ex, requires=("capture",), expected=Status.CERTIFIED,
                  check=_ok))
    reg.add(Claim("e", "E", "Eq. (5)", "e holds", "S", expected=Status.SKIPPED, expected_reason="not implemented (issue 9)"))
    return reg


@pytest.fixture
def fake(monkeypatch):
    reg = _registry()
    monkeypatch.setattr(runner, "_load_checks", lambda: reg)
    return reg


def test_registry_holds_exactly_the_catalogue(catalogue_ids):
    assert sorted(REGISTRY.ids()) == sorted(catalogue_ids)


def test_registry_matches_claims_md_when_present():
    from conftest import claims_md_ids
    ids = claims_md_ids()
    if ids is None:
        pytest.skip("../shared/CLAIMS.md is not beside this checkout")
    assert ids and len(ids) == len(set(ids))
    listed = [c.id for c in REGISTRY if c.corrects is None]
    assert set(ids) == set(listed)
    for claim in REGISTRY:   # the Corrected statements convention: `<id>-corrected`, `corrects: <id>`, <id> listed
        if claim.corrects is not None:
            assert claim.id == f"{claim.corrects}-corrected" and claim.corrects in ids


def test_a_corrected_claim_must_name_a_declared_claim():
    reg = Registry()
    reg.add(Claim("x", "X", "", "", "S"))
    with pytest.raises(ValueError, match="must be x-corrected"):
        reg.add(Claim("y-corrected", "Y", "", "", "S", corrects="x"))
    assert reg.add(Claim("x-corrected", "X'", "", "", "S", corrects="x")).metadata()["corrects"] == "x"
    reg.add(Claim("z-corrected", "Z", "", "", "S", corrects="z"))   # declared in any module order, then ordered:
    with pytest.raises(ValueError, match="not declared before"):
        reg.reorder(["x", "x-corrected", "z-corrected"])            # z is declared nowhere
    reg.add(Claim("z", "Z", "", "", "S"))
    with pytest.raises(ValueError, match="not declared before"):
        reg.reorder(["x", "x-corrected", "z-corrected", "z"])       # the corrected statement before its claim
    with pytest.raises(ValueError, match="leaves out"):
        reg.reorder(["x", "x-corrected", "z"])
    with pytest.raises(ValueError, match="undeclared"):
        reg.reorder(["x", "x-corrected", "z", "z-corrected", "w"])
    reg.reorder(["z", "z-corrected", "x", "x-corrected"])
    assert reg.ids() == ["z", "z-corrected", "x", "x-corrected"]


def test_catalogue_order_respects_dependencies(catalogue_ids):
    order = REGISTRY.order()
    assert len(order) == len(catalogue_ids)
    pos = {c: i for i, c in enumerate(order)}
    assert set(order) == set(REGISTRY.ids())
    for claim in REGISTRY:
        for dep in claim.depends:
            assert pos[dep] < pos[claim.id], (dep, claim.id)


def test_cycle_is_detected():
    reg = Registry()
    reg.add(Claim("x", "X", "", "", "S", depends=("y",)))
    reg.add(Claim("y", "Y", "", "", "S", depends=("x",)))
    with pytest.raises(ValueError, match="cycle"):
        reg.order()


def test_unknown_id_rejected():
    with pytest.raises(UnknownClaimError, match="unknown claim id 'lemma-99'"):
        REGISTRY["lemma-99"]
    with pytest.raises(UnknownClaimError):
        REGISTRY.order(["eq-1", "not-a-claim"])


def test_duplicate_declarations_rejected():
    reg = Registry()
    reg.add(Claim("x", "X", "", "", "S"))
    with pytest.raises(ValueError):
        reg.add(Claim("x", "X", "", "", "S"))
    reg.attach("x", _ok)
    with pytest.raises(ValueError):
        reg.attach("x", _ok)


@pytest.mark.parametrize("jobs", [1, 2])
def test_failing_check_is_isolated(fake, tmp_path, jobs):
    res = run_claims(RunConfig(params=DEFAULTS, jobs=jobs, cache_dir=None, figure_dir=tmp_path, progress=False))
    c = res["claims"]
    assert list(c) == ["a", "b", "d", "e", "c"] or list(c).index("b") < list(c).index("c")
    assert c["a"]["status"] == "certified" and c["a"]["evidence"] == {"n": 3}
    assert c["b"]["status"] == "error" and "deliberate failure" in c["b"]["error"]
    assert "ZeroDivisionError" in c["b"]["traceback"]
    assert c["c"]["status"] == "certified"  # the run goes on past the crash
    assert c["e"]["status"] == "skipped" and "issue 9" in c["e"]["skip_reason"]
    assert ("b", "error", "certified") in unexpected(res)
    json.dumps(res)  # serializable


def test_hypothesis_failure_skips(fake, tmp_path):
    from verify.paper.params import GameParameters
    closed = GameParameters(l=1.0, b=1.0, Vp_max=1.0, Ve_max=0.9, Ve=0.3, q1=(2.0, 2.0))
    res = run_claims(RunConfig(params=closed, ids=("d",), jobs=1, cache_dir=None, figure_dir=tmp_path, progress=False))
    d = res["claims"]["d"]
    assert d["status"] == "skipped" and d["hypothesis_failed"] and "barrier closes" in d["skip_reason"]
    assert unexpected(res) == []  # a hypothesis skip is not a deviation


def test_cache_hits_and_invalidation(fake, tmp_path):
    cfg = RunConfig(params=DEFAULTS, ids=("a", "b"), jobs=1, cache_dir=tmp_path / "cache", figure_dir=tmp_path, progress=False)
    first = run_claims(cfg)
    assert first["timing"]["cache_hits"] == 0
    second = run_claims(cfg)
    assert second["claims"]["a"]["cached"] is True
    assert second["claims"]["b"]["cached"] is False  # crashes are never cached
    other = RunConfig(params=DEFAULTS, ids=("a",), quick=True, jobs=1, cache_dir=tmp_path / "cache", figure_dir=tmp_path,
                      progress=False)
    assert run_claims(other)["claims"]["a"]["cached"] is False  # a different run depth is a different key


def test_thorough_depth_is_its_own_cache_key(fake, tmp_path):
    cfg = RunConfig(params=DEFAULTS, ids=("a",), jobs=1, cache_dir=tmp_path / "cache", figure_dir=tmp_path, progress=False)
    deep = RunConfig(params=DEFAULTS, ids=("a",), thorough=True, jobs=1, cache_dir=tmp_path / "cache", figure_dir=tmp_path,
                     progress=False)
    claim = runner._load_checks()["a"]
    assert runner._cache_key(claim, cfg) != runner._cache_key(claim, deep)
    first = run_claims(cfg)
    assert first["run"]["thorough"] is False and first["run"]["quick"] is False
    assert run_claims(cfg)["claims"]["a"]["cached"] is True
    res = run_claims(deep)
    assert res["claims"]["a"]["cached"] is False  # a thorough run does not reuse the default run's results
    assert res["run"]["thorough"] is True
    assert run_claims(deep)["claims"]["a"]["cached"] is True


def test_sample_counts_by_depth():
    assert Context(params=DEFAULTS).samples(10, 2) == 10
    assert Context(params=DEFAULTS).samples(10, 2, 50) == 10
    assert Context(params=DEFAULTS, quick=True).samples(10, 2, 50) == 2
    assert Context(params=DEFAULTS, thorough=True).samples(10, 2, 50) == 50
    assert Context(params=DEFAULTS, thorough=True).samples(10, 2) == 10  # no thorough count: the full one
    with pytest.raises(ValueError, match="quick or thorough"):
        Context(params=DEFAULTS, quick=True, thorough=True)
    with pytest.raises(ValueError, match="quick or thorough"):
        RunConfig(params=DEFAULTS, quick=True, thorough=True)


def test_run_one_passes_the_depth(monkeypatch, tmp_path):
    seen = []

    def spy(ctx):
        seen.append((ctx.quick, ctx.thorough))
        return _ok(ctx)
    reg = Registry()
    reg.add(Claim("a", "A", "Eq. (1)", "a holds", "S", methods=("exact",), expected=Status.CERTIFIED, check=spy))
    monkeypatch.setattr(runner, "_load_checks", lambda: reg)
    assert runner.run_one("a", DEFAULTS, False, str(tmp_path))["status"] == "certified"
    assert runner.run_one("a", DEFAULTS, True, str(tmp_path))["status"] == "certified"
    assert runner.run_one("a", DEFAULTS, False, str(tmp_path), thorough=True)["status"] == "certified"
    assert seen == [(False, False), (True, False), (False, True)]


@pytest.mark.parametrize("statuses, expected", [
    (["certified", "certified"], "certified"),
    (["certified", "verified"], "verified"),
    (["certified", "refuted"], "refuted"),
    (["verified", "failed"], "failed"),
    (["error", "refuted"], "refuted"),
    (["certified", "skipped"], "certified"),
    (["skipped"], "skipped"),
    ([], "skipped"),
])
def test_summary_is_the_strongest_honest_one(statuses, expected):
    ms = [MethodResult(f"m{i}", Status(s), "") for i, s in enumerate(statuses)]
    assert summarize(ms) is Status(expected)


def test_certifying_methods_keep_a_claim_certified():
    ms = [MethodResult("proof", Status.CERTIFIED, ""), MethodResult("numeric", Status.VERIFIED, "")]
    assert summarize(ms) is Status.VERIFIED
    assert summarize(ms, certifying=("proof",)) is Status.CERTIFIED
    assert summarize(ms, certifying=("numeric",)) is Status.VERIFIED
    bad = ms + [MethodResult("other", Status.REFUTED, "")]
    assert summarize(bad, certifying=("proof",)) is Status.REFUTED


def test_every_claim_has_metadata():
    for claim in REGISTRY:
        assert claim.title and claim.location and claim.statement and claim.section
        if claim.expected is Status.SKIPPED:
            assert claim.expected_reason


# ----- the catalogue declares every method a check reports (parametrized over the registry) -------------------------
def _method_literals():
    """Statically, per claims module function: the method names it reports (``out.method("...")``,
    ``identity_method(out, "...")``, ``facts_method(out, "...")``), the functions it calls, and the places where
    a method name is not a string literal; and which function is the check of each claim (``@check("id")``)."""
    import ast
    from pathlib import Path
    emitters = {"identity_method": 1, "facts_method": 1}
    folder = Path(verify.paper.claims.__file__).parent
    funcs, checks = {}, {}
    for path in sorted(folder.glob("*.py")):
        mod = path.stem
        tree = ast.parse(path.read_text(encoding="utf-8"))
        prefix = "verify.paper.claims."
        imported = {a.asname or a.name: (node.module[len(prefix):], a.name) for node in tree.body
                    if isinstance(node, ast.ImportFrom) and (node.module or "").startswith(prefix) for a in node.names}
        for node in tree.body:
            if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                continue
            names, calls, dynamic = set(), set(), []
            for sub in ast.walk(node):
                if not isinstance(sub, ast.Call):
                    continue
                f, idx = sub.func, None
                if isinstance(f, ast.Attribute) and f.attr == "method":
                    idx = 0
                elif isinstance(f, ast.Name) and f.id in emitters:
                    idx = emitters[f.id]
                if idx is not None and len(sub.args) > idx:
                    arg = sub.args[idx]
                    if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
                        names.add(arg.value)
                    else:
                        dynamic.append(f"{path.name}:{sub.lineno}")
                if isinstance(f, ast.Name):
                    calls.add(imported.get(f.id, (mod, f.id)))
            funcs[(mod, node.name)] = (names, calls, dynamic)
            for d in node.decorator_list:
                if isinstance(d, ast.Call) and getattr(d.func, "id", None) == "check":
                    checks[d.args[0].value] = (mod, node.name)
    return funcs, checks


_FUNCS, _CHECKS = _method_literals()


def _reach(claim_id):
    """The claims-module functions the check of ``claim_id`` can call (transitively), ``_common`` excluded
    (its helpers take the method name from their caller)."""
    seen, todo = set(), [_CHECKS[claim_id]]
    while todo:
        key = todo.pop()
        if key in seen or key not in _FUNCS or key[0] == "_common":
            continue
        seen.add(key)
        todo.extend(_FUNCS[key][1])
    return seen


@pytest.mark.parametrize("claim", list(REGISTRY), ids=lambda c: c.id)
def test_claim_has_a_check_and_declares_its_methods(claim):
    assert claim.check is not None, f"{claim.id}: no check attached"
    assert claim.methods, f"{claim.id}: no methods declared"
    assert len(set(claim.methods)) == len(claim.methods)
    assert set(claim.certifying) <= set(claim.methods), claim.certifying
    assert set(claim.pending) <= set(claim.methods), claim.pending
    assert set(claim.requires) <= set(REGISTRY.hypotheses()), claim.requires
    for dep in claim.depends:
        assert dep in REGISTRY


@pytest.mark.parametrize("claim", list(REGISTRY), ids=lambda c: c.id)
def test_catalogue_and_check_agree_on_the_methods(claim):
    """Statically: every declared method (not pending) can be reported by the check, and every method name the check
    can report is declared, for this claim or (a helper shared by two checks) for another claim reaching the same
    function. A run enforces the exact rule (an undeclared method is an ``error``); this catches typos without one."""
    assert claim.id in _CHECKS, f"{claim.id}: no @check in verify/paper/claims"
    reach = _reach(claim.id)
    reported = set().union(*(_FUNCS[k][0] for k in reach))
    dynamic = [d for k in reach for d in _FUNCS[k][2]]
    assert not dynamic, f"{claim.id}: method names that are not literals (cannot be checked statically): {dynamic}"
    never = set(claim.methods) - set(claim.pending) - reported
    assert not never, f"{claim.id}: declared but never reported by the check: {sorted(never)}"
    for key in reach:
        for name in _FUNCS[key][0] - set(claim.methods):
            others = [c.id for c in REGISTRY if c.id != claim.id and c.id in _CHECKS and key in _reach(c.id)
                      and name in c.methods]
            assert others, f"{claim.id}: {key[0]}.{key[1]} reports {name!r}, which no claim reaching it declares"


def test_every_hypothesis_is_registered_once():
    assert REGISTRY.hypotheses() == ["capture"]
    with pytest.raises(ValueError, match="twice"):
        REGISTRY.hypothesis("capture", lambda p: None)


def test_certifying_and_pending_must_be_declared():
    reg = Registry()
    with pytest.raises(ValueError, match="certifying names undeclared method.*'sympy-derivaton'"):
        reg.add(Claim("x", "X", "", "", "S", methods=("sympy-derivation",), certifying=("sympy-derivaton",)))
    with pytest.raises(ValueError, match="pending names undeclared"):
        reg.add(Claim("y", "Y", "", "", "S", methods=("a",), pending=("b",)))
    with pytest.raises(ValueError, match="declares a method twice"):
        reg.add(Claim("z", "Z", "", "", "S", methods=("a", "a")))
    assert reg.ids() == []


def _typo(ctx):
    out = Outcome()
    out.method("sympy-derivation", Status.CERTIFIED, "proved")
    out.method("sympy-derivaton", Status.VERIFIED, "a typo")
    return out


@pytest.mark.parametrize("jobs", [1, 2])
def test_an_undeclared_method_is_an_error_not_a_verdict(monkeypatch, tmp_path, jobs):
    """A typo in a method name could silently turn a certified claim into a verified one: the runner refuses it."""
    reg = Registry()
    reg.add(Claim("t", "T", "", "", "S", methods=("sympy-derivation", "dense"), certifying=("sympy-derivation",),
                  expected=Status.CERTIFIED, check=_typo))
    reg.add(Claim("a", "A", "", "", "S", methods=("exact",), expected=Status.CERTIFIED, check=_ok))
    monkeypatch.setattr(runner, "_load_checks", lambda: reg)
    res = run_claims(RunConfig(params=DEFAULTS, jobs=jobs, cache_dir=tmp_path / "c", figure_dir=tmp_path, progress=False))
    t = res["claims"]["t"]
    assert t["status"] == "error" and "'sympy-derivaton'" in t["error"] and "declared: sympy-derivation, dense" in t["error"]
    assert [m["name"] for m in t["methods"]] == ["sympy-derivation", "sympy-derivaton", "check"]
    assert res["claims"]["a"]["status"] == "certified"   # the run goes on
    assert ("t", "error", "certified") in unexpected(res)
    again = run_claims(RunConfig(params=DEFAULTS, jobs=1, cache_dir=tmp_path / "c", figure_dir=tmp_path, progress=False))
    assert again["claims"]["t"]["cached"] is False and again["claims"]["t"]["status"] == "error"   # never cached
    assert again["claims"]["a"]["cached"] is True


def test_pending_methods_are_listed_skipped_with_their_reason(monkeypatch, tmp_path):
    reg = Registry()
    reg.add(Claim("a", "A", "", "", "S", methods=("exact", "occlusion"), pending=("occlusion",),
                  pending_detail="missed detections are not modelled", expected=Status.FAILED, check=_ok))
    monkeypatch.setattr(runner, "_load_checks", lambda: reg)
    rec = runner.run_one("a", DEFAULTS, True, str(tmp_path))
    assert rec["status"] == "failed"   # an unimplemented part is not a pass (registry.STATUS_RULE)
    assert rec["methods"][-1] == {"name": "occlusion", "status": "skipped",
                                  "detail": "not implemented yet: missed detections are not modelled"}


# ----- typed records with one schema ---------------------------------------------------------------------------------
from verify.core import ERRATUM_KINDS, Erratum, RecordError, RunRecord, deviates  # noqa: E402


def test_erratum_kinds_are_those_of_claims_md():
    import re
    from conftest import CLAIMS_MD
    assert set(ERRATUM_KINDS) == {"typo", "notation", "hypothesis", "false"}
    if CLAIMS_MD.exists():
        text = CLAIMS_MD.read_text(encoding="utf-8")
        line = re.search(r'"kind": ([^,]*(?:\| [^,]*)*),', text).group(1)
        assert set(re.findall(r'"([a-z]+)"', line)) == set(ERRATUM_KINDS)


def test_erratum_round_trip_keeps_every_field():
    data = {"claim": "lemma-6", "kind": "notation", "location": "Lemma 6", "printed": "s in [0, pi]",
            "derived": "s in (0, pi)", "printed_latex": r"s \in [0,\pi]", "derived_latex": r"s \in (0,\pi)",
            "detail": "at s = 0 no control switches", "witness": {"s": 0.0}, "note": "an extra field"}
    e = Erratum.from_dict(data)
    assert e.extra == {"note": "an extra field"} and e.witness == {"s": 0.0}
    assert e.to_dict() == data
    assert Erratum.from_dict(e.to_dict()) == e
    short = Erratum("typo", "a", "b", "why")
    assert short.to_dict() == {"kind": "typo", "printed": "a", "derived": "b", "detail": "why"}
    assert short.for_claim("eq-1").claim == "eq-1" and e.for_claim("eq-1").claim == "lemma-6"


@pytest.mark.parametrize("bad, message", [
    ({"kind": "misprint", "printed": "a", "derived": "b", "detail": "c"}, "kind 'misprint' is not one of"),
    ({"kind": "typo", "printed": "a", "derived": "b"}, "missing detail"),
    ({"kind": "typo", "printed": 1, "derived": "b", "detail": "c"}, "printed: expected a string"),
    ({"kind": "typo", "printed": "a", "derived": "b", "detail": "c", "location": 3}, "location"),
    ([], "expected an object"),
])
def test_erratum_schema_rejects(bad, message):
    with pytest.raises(RecordError, match=message):
        Erratum.from_dict(bad)


def test_outcome_erratum_helper():
    out = Outcome()
    e = out.erratum("hypothesis", "p", "d", "why", location="Lemma 3", witness={"x": 1}, printed_latex="p")
    assert out.errata == [e] and e.location == "Lemma 3" and e.printed_latex == "p" and e.extra == {}
    with pytest.raises(RecordError, match="kind"):
        out.erratum("wrong", "p", "d", "why")


def _erratum_check(kind="typo", claim=None):
    def fn(ctx):
        out = _ok(ctx)
        out.erratum(kind, "printed", "derived", "why", **({"claim": claim} if claim else {}))
        out.errata.append({"kind": "notation", "printed": "p", "derived": "d", "detail": "a plain dict still works"})
        return out
    return fn


def test_errata_are_attributed_and_validated(monkeypatch, tmp_path):
    reg = Registry()
    reg.add(Claim("a", "A", "", "", "S", methods=("exact",), expected=Status.CERTIFIED, check=_erratum_check()))
    reg.add(Claim("b", "B", "", "", "S", methods=("exact",), expected=Status.CERTIFIED, check=_erratum_check(claim="a")))
    reg.add(Claim("c", "C", "", "", "S", methods=("exact",), expected=Status.CERTIFIED, check=_erratum_check(claim="zz")))
    reg.add(Claim("d", "D", "", "", "S", methods=("exact",), expected=Status.CERTIFIED, check=_erratum_check(kind="bad")))
    monkeypatch.setattr(runner, "_load_checks", lambda: reg)
    res = run_claims(RunConfig(params=DEFAULTS, jobs=1, cache_dir=None, figure_dir=tmp_path, progress=False))
    c = res["claims"]
    assert [e["claim"] for e in c["a"]["errata"]] == ["a", "a"]
    assert [e["claim"] for e in c["b"]["errata"]] == ["a", "b"]     # an erratum may belong to another claim
    assert c["c"]["status"] == "error" and "unknown claim id(s) 'zz'" in c["c"]["error"]
    assert c["d"]["status"] == "error" and "kind 'bad'" in c["d"]["error"]
    assert all({"claim", "kind", "printed", "derived", "detail"} <= set(e) for e in res["errata"])


def _good():
    return {"status": "certified", "expected": "certified", "methods": [{"name": "m", "status": "certified", "detail": ""}],
            "evidence": {}, "errata": [], "figures": [], "derivation": [], "seconds": 0.5}


@pytest.mark.parametrize("change, message", [
    ({"status": "proven"}, "unknown status 'proven'"),
    ({"expected": None}, "unknown status"),
    ({"colour": "red"}, "unknown field"),
    ({"methods": [{"name": "m", "status": "certified"}]}, "missing detail"),
    ({"methods": [{"name": "m", "status": "great", "detail": ""}]}, "unknown status 'great'"),
    ({"methods": {}}, "methods must be a list"),
    ({"evidence": []}, "evidence"),
    ({"errata": [{"kind": "typo", "printed": "a", "derived": "b", "detail": "c"}]}, "naming their claim"),
    ({"figures": ["/etc/passwd"]}, "figures"),
    ({"figures": ["../x.pdf"]}, "figures"),
    ({"derivation": [{"label": "x"}]}, "derivation"),
    ({"seconds": "1"}, "seconds"),
    ({"seconds": -1.0}, "seconds"),
    ({"skip_reason": "why"}, "skip_reason is given exactly when"),
    ({"status": "skipped"}, "skip_reason is given exactly when"),
    ({"status": "error", "error": None}, "error"),
    ({"error": "boom"}, "error is given exactly when"),
    ({"hypothesis_failed": True}, "hypothesis_failed"),
    ({"hypothesis_failed": False}, "written only when true"),
    ({"cached": "yes"}, "cached"),
    ({"traceback": "tb"}, "traceback"),
])
def test_run_record_schema_rejects(change, message):
    data = {**_good(), **change}
    data = {k: v for k, v in data.items() if v is not None or k != "error"}
    with pytest.raises(RecordError, match=message):
        RunRecord.from_dict(data)


def test_run_record_schema_missing_fields():
    for key in _good():
        with pytest.raises(RecordError, match=f"missing {key}"):
            RunRecord.from_dict({k: v for k, v in _good().items() if k != key})
    assert RunRecord.from_dict(_good()).to_dict() == _good()


def test_a_forged_status_with_a_recomputed_digest_is_not_trusted(fake, tmp_path):
    """The digest is no secret: a record whose status is not the summary of its methods is recomputed."""
    cfg = RunConfig(params=DEFAULTS, ids=("a",), jobs=1, cache_dir=tmp_path / "cache", figure_dir=tmp_path, progress=False)
    assert run_claims(cfg)["claims"]["a"]["status"] == "certified"
    (path,) = (tmp_path / "cache" / "claims").glob("*.json")
    blob = json.loads(path.read_text())
    key = path.stem
    for forged in ({"status": "refuted"}, {"expected": "refuted"},
                   {"methods": [{"name": "exakt", "status": "certified", "detail": "fine"}]}):
        record = {**blob["payload"], **forged}
        Cache(tmp_path / "cache").put_json("claims", key, record)   # the digest recomputed, as a forger would
        res = run_claims(cfg)
        assert res["claims"]["a"]["cached"] is False and res["claims"]["a"]["status"] == "certified", forged
    assert run_claims(cfg)["claims"]["a"]["cached"] is True


def test_deviates_is_the_one_rule(capsys):
    from verify import cli
    assert deviates({"status": "refuted", "expected": "certified"})
    assert not deviates({"status": "certified", "expected": "certified"})
    assert not deviates({"status": "skipped", "expected": "certified", "hypothesis_failed": True})
    results = {"claims": {"x": {"status": "refuted", "expected": "certified", "seconds": 1.0},
                          "y": {"status": "skipped", "expected": "verified", "hypothesis_failed": True, "seconds": 0.0}}}
    assert unexpected(results) == [("x", "refuted", "certified")]
    cli._print_table(results, __import__("sys").stdout)
    lines = capsys.readouterr().out.splitlines()
    assert "expected certified" in lines[0] and "expected" not in lines[1]


def test_the_runner_knows_nothing_of_the_paper():
    from pathlib import Path
    src = Path(runner.__file__).read_text(encoding="utf-8")
    for word in ("barrier", "Lemma", "Theorem", "Differential Game", "rho_v", "capture"):
        assert word not in src, word
    assert REGISTRY.paper.startswith("Image Feedback based Optimal Control")


def test_an_unregistered_hypothesis_is_an_error(monkeypatch, tmp_path):
    reg = Registry()
    reg.add(Claim("a", "A", "", "", "S", methods=("exact",), requires=("convexity",), expected=Status.CERTIFIED, check=_ok))
    monkeypatch.setattr(runner, "_load_checks", lambda: reg)
    rec = runner.run_one("a", DEFAULTS, True, str(tmp_path))
    assert rec["status"] == "error" and "'convexity'" in rec["error"]


def test_results_name_the_registry_paper(fake, tmp_path):
    res = run_claims(RunConfig(params=DEFAULTS, ids=("a",), jobs=1, cache_dir=None, figure_dir=tmp_path, progress=False))
    assert res["paper"] == "A paper"


def test_the_runner_starts_the_longest_chain_first():
    """List scheduling by upward rank: a claim's rank is its seconds plus its longest chain of dependents."""
    from verify.core.runner import _upward_rank
    reg = REGISTRY
    ids = ["table-1", "value-hji", "proposition-1", "lemma-5"]
    seconds = {"table-1": 4.0, "value-hji": 70.0, "proposition-1": 10.0, "lemma-5": 0.1}
    rank = _upward_rank(reg, ids, seconds)
    assert rank["proposition-1"] == 10.0
    assert rank["value-hji"] == 80.0                      # value-hji then proposition-1
    assert rank["table-1"] == 84.0                        # table-1 then value-hji then proposition-1
    assert rank["lemma-5"] == pytest.approx(84.1)           # table-1 depends on lemma-5
    # no measured seconds: the catalogue's cost hint
    assert _upward_rank(reg, ["value-hji"], {})["value-hji"] == reg["value-hji"].cost > 1


# --- the status rule and the erratum rule (registry.STATUS_RULE, registry.ERRATUM_RULE) ------------------------

def _ms(**statuses):
    return [MethodResult(name.replace("_", "-"), Status(st), "detail") for name, st in statuses.items()]


@pytest.mark.parametrize("methods, certifying, pending, expected", [
    # one refuting method decides, whatever else agreed or crashed
    (dict(proof="certified", sampling="verified", counterexample="refuted"), (), (), "refuted"),
    (dict(proof="certified", crash="error", counterexample="refuted"), (), (), "refuted"),
    # an undecided method is not a pass, even beside a proof
    (dict(proof="certified", solver="failed"), ("proof",), (), "failed"),
    # a declared method that is not implemented keeps the claim from passing
    (dict(proof="certified", occlusion="skipped"), ("proof",), ("occlusion",), "failed"),
    # ... while a method skipped because it does not apply (not pending) does not
    (dict(proof="certified", occlusion="skipped"), ("proof",), (), "certified"),
    # certifying methods with agreeing cross-checks certify; without the certifying role the claim is verified
    (dict(proof="certified", cross_check="verified"), ("proof",), (), "certified"),
    (dict(proof="certified", cross_check="verified"), (), (), "verified"),
    (dict(proof="verified", cross_check="certified"), ("proof",), (), "verified"),
])
def test_the_status_rule_on_synthetic_method_sets(methods, certifying, pending, expected):
    assert summarize(_ms(**methods), certifying, pending) is Status(expected)


def _erratum(kind, claim=None):
    from verify.core import Erratum
    return Erratum(kind=kind, printed="p", derived="d", detail="witness", claim=claim)


@pytest.mark.parametrize("status, kinds, broken", [
    ("refuted", ["false"], False),
    ("refuted", ["hypothesis", "typo"], False),
    ("refuted", ["typo", "notation"], True),     # typo/notation never carry a refutation on their own
    ("refuted", [], True),
    ("verified", ["typo"], False),
    ("verified", ["hypothesis"], False),         # a hypothesis stronger than needed: the claim still holds
    ("verified", ["false"], True),               # something false printed, yet the claim passed?
])
def test_the_erratum_rule_within_one_record(status, kinds, broken):
    from verify.core import erratum_rule_problems
    problems = erratum_rule_problems("x", status, [_erratum(k) for k in kinds])
    assert bool(problems) is broken


def test_a_refuted_corrected_statement_needs_no_paper_erratum():
    from verify.core import erratum_rule_problems
    assert erratum_rule_problems("x-corrected", "refuted", [], corrected=True) == []
    assert erratum_rule_problems("x", "refuted", []) != []


def test_an_erratum_about_another_claim_is_judged_across_the_run():
    from verify.core import erratum_rule_problems, rule_violations
    about_y = _erratum("false", claim="y")
    assert erratum_rule_problems("x", "verified", [about_y]) == []     # not x's own
    records = {"x": {"status": "verified", "errata": [about_y.to_dict()]}, "y": {"status": "verified", "errata": []}}
    assert rule_violations(records) and "'y'" in rule_violations(records)[0]
    records["y"]["status"] = "refuted"
    assert rule_violations(records) == []


def _refuted_by_a_typo(ctx):
    out = Outcome()
    out.method("exact", Status.REFUTED, "x = 1 breaks it")
    out.erratum("typo", "printed", "derived", "a sign")
    return out


def _pending_only(ctx):
    out = Outcome()
    out.method("exact", Status.CERTIFIED, "fine")
    return out


def test_the_runner_applies_both_rules(monkeypatch, tmp_path):
    reg = Registry(paper="A paper")
    reg.add(Claim("t", "T", "", "t holds", "S", methods=("exact",), expected=Status.REFUTED, check=_refuted_by_a_typo))
    reg.add(Claim("p", "P", "", "p holds", "S", methods=("exact", "later"), pending=("later",),
                  expected=Status.FAILED, check=_pending_only))
    monkeypatch.setattr(runner, "_load_checks", lambda: reg)
    res = run_claims(RunConfig(params=DEFAULTS, cache_dir=None, figure_dir=tmp_path, jobs=1))
    assert res["claims"]["t"]["status"] == "error" and "erratum rule" in res["claims"]["t"]["error"]
    assert res["claims"]["p"]["status"] == "failed"
    assert [m["status"] for m in res["claims"]["p"]["methods"]] == ["certified", "skipped"]
    assert res["run"]["rule_violations"] == []


# --- method-level expectations (issue 15) ---------------------------------------------------------------------------
def test_a_method_deviation_deviates_even_when_the_claim_does_not(capsys):
    from verify import cli
    from verify.core import method_deviations
    rec = {"status": "refuted", "expected": "refuted", "seconds": 1.0,
           "expected_methods": {"region-II": "verified", "region-III": "refuted", "closed-only": "skipped"},
           "methods": [{"name": "region-II", "status": "failed", "detail": "0/6 agree"},
                       {"name": "region-III", "status": "refuted", "detail": "witness"}]}
    assert method_deviations(rec) == [("region-II", "failed", "verified")]   # a method not reported counts as skipped
    assert deviates(rec)
    assert unexpected({"claims": {"p": rec}}) == [("p/region-II", "failed", "verified")]
    cli._print_table({"claims": {"p": rec}}, __import__("sys").stdout)
    assert "region-II failed (expected verified)" in capsys.readouterr().out
    rec["methods"][0]["status"] = "verified"
    assert not deviates(rec) and method_deviations(rec) == []
    rec["methods"].pop()           # a pinned method that stops being reported deviates
    assert method_deviations(rec) == [("region-III", "skipped", "refuted")]
    assert not deviates({**rec, "status": "skipped", "hypothesis_failed": True})


def test_every_declared_method_of_every_claim_is_pinned():
    for claim in REGISTRY:
        pinned = dict(claim.expected_methods)
        assert set(pinned) == set(claim.methods), claim.id
        for depth in ("quick", "default", "thorough"):
            assert set(claim.expected_methods_for(depth)) == set(claim.methods)
        # a claim expected certified or verified has no method expected refuted or error
        if claim.expected in (Status.CERTIFIED, Status.VERIFIED):
            assert not {Status.REFUTED, Status.ERROR} & set(pinned.values()), claim.id
        # a refuted claim's expectation rests on at least one method pinned refuted
        if claim.expected is Status.REFUTED:
            assert Status.REFUTED in pinned.values(), claim.id
        for c in claim.certifying:
            if claim.expected is Status.CERTIFIED:
                assert pinned[c] is Status.CERTIFIED, (claim.id, c)


def test_pinning_rejects_undeclared_unpinned_and_unknown_depths():
    reg = Registry()
    reg.add(Claim(id="a", title="A", location="L", statement="s", section="S", methods=("m", "n")))
    with pytest.raises(ValueError, match="unpinned 'n'"):
        reg.pin_methods("a", [("m", Status.VERIFIED)])
    with pytest.raises(ValueError, match="undeclared method"):
        reg.pin_methods("a", [("m", Status.VERIFIED), ("n", Status.VERIFIED), ("o", Status.VERIFIED)])
    with pytest.raises(ValueError, match="unknown depth"):
        reg.pin_methods("a", [("m", Status.VERIFIED), ("n", Status.VERIFIED)], [("deep", "m", Status.FAILED)])
    reg.pin_methods("a", [("m", Status.VERIFIED), ("n", Status.CERTIFIED)], [("quick", "n", Status.FAILED)])
    assert reg["a"].expected_methods_for("quick") == {"m": Status.VERIFIED, "n": Status.FAILED}
    assert reg["a"].expected_methods_for("default")["n"] is Status.CERTIFIED


def test_results_carry_the_method_expectations_of_the_run_depth(tmp_path, monkeypatch):
    reg = Registry()

    def chk(ctx):
        out = Outcome()
        out.method("m", Status.VERIFIED, "fine")
        out.method("n", Status.FAILED if ctx.quick else Status.VERIFIED, "depth-dependent")
        return out
    reg.add(Claim(id="a", title="A", location="L", statement="s", section="S", methods=("m", "n"),
                  expected=Status.VERIFIED, expected_at=(("quick", Status.FAILED),)))
    reg.pin_methods("a", [("m", Status.VERIFIED), ("n", Status.VERIFIED)], [("quick", "n", Status.FAILED)])
    reg.attach("a", chk)
    monkeypatch.setattr(runner, "_load_checks", lambda: reg)
    for quick in (True, False):
        res = run_claims(RunConfig(params=DEFAULTS, quick=quick, jobs=1, cache_dir=None, figure_dir=tmp_path))
        assert res["claims"]["a"]["expected_methods"]["n"] == ("failed" if quick else "verified")
        assert unexpected(res) == []


def test_the_rule_self_test_catches_a_broken_rule(monkeypatch):
    import verify.core.rules as registry
    registry.rule_self_test()   # the real rules pass
    real = registry.summarize
    monkeypatch.setattr(registry, "summarize", lambda ms, certifying=(), pending=(): (
        Status.CERTIFIED if any(m.status is Status.CERTIFIED for m in ms) else real(ms, certifying, pending)))
    with pytest.raises(registry.RuleSelfTestError, match="case 0"):
        registry.rule_self_test()
    monkeypatch.setattr(registry, "summarize", real)
    monkeypatch.setattr(registry, "method_deviations", lambda rec: [])
    with pytest.raises(registry.RuleSelfTestError, match="deviation case"):
        registry.rule_self_test()


#: the decimals a claim's expected_reason may quote: its configuration (grid steps, parameter points, ranges, the
#: speed of a corrected statement), never a figure its run computes (issue 28: an expectation that quotes the run's
#: own output makes "every status matched its expectation" circular)
CONFIG_NUMBERS = {"lemma-1": {"0.15"}, "lemma-3": {"0.005", "0.1", "0.01", "0.5"},
                  "theorem-4": {"0.8", "0.9", "0.9375"}, "value-hji": {"0.1", "0.05", "0.025", "0.0125"},
                  "proposition-1-corrected": {"0.3"}}


def test_expected_reasons_quote_no_figure_of_the_run():
    import re
    from verify.core.registry import load_claims
    quoted = {c.id: set(re.findall(r"(?<![\w.])\d+\.\d+(?:e-?\d+)?", c.expected_reason)) for c in load_claims()}
    extra = {cid: sorted(nums - CONFIG_NUMBERS.get(cid, set())) for cid, nums in quoted.items()
             if nums - CONFIG_NUMBERS.get(cid, set())}
    assert not extra, f"expected_reason quotes numbers that are not configuration: {extra}"

"""The claims registry and the runner: ordering, isolation of failures, unknown ids, caching, summaries."""
import json

import pytest

import verify.claims  # noqa: F401  (declares the catalogue and attaches the checks)
import verify.runner as runner
from verify.params import DEFAULTS
from verify.registry import REGISTRY, Claim, Context, MethodResult, Outcome, Registry, Status, UnknownClaimError, summarize
from verify.runner import RunConfig, run_claims, unexpected


def _ok(ctx):
    out = Outcome()
    out.method("exact", Status.CERTIFIED, "fine")
    out.evidence["n"] = 3
    return out


def _boom(ctx):
    raise ZeroDivisionError("deliberate failure inside a check")


def _registry():
    reg = Registry()
    reg.add(Claim("a", "A", "Eq. (1)", "a holds", "S", expected=Status.CERTIFIED, check=_ok))
    reg.add(Claim("b", "B", "Eq. (2)", "b holds", "S", depends=("a",), expected=Status.CERTIFIED, check=_boom))
    reg.add(Claim("c", "C", "Eq. (3)", "c holds", "S", depends=("b",), expected=Status.CERTIFIED, check=_ok))
    reg.add(Claim("d", "D", "Eq. (4)", "d holds", "S", requires_capture=True, expected=Status.CERTIFIED, check=_ok))
    reg.add(Claim("e", "E", "Eq. (5)", "e holds", "S", expected=Status.SKIPPED, expected_reason="not implemented (issue 9)"))
    return reg


@pytest.fixture
def fake(monkeypatch):
    reg = _registry()
    monkeypatch.setattr(runner, "_load_checks", lambda: reg)
    return reg


def test_registry_holds_exactly_the_catalogue(catalogue_ids):
    assert sorted(REGISTRY.ids()) == sorted(catalogue_ids)


def test_registry_matches_claims_md_when_present(root):
    import re
    path = root.parent / "shared" / "CLAIMS.md"
    if not path.exists():
        pytest.skip("../shared/CLAIMS.md is not beside this checkout")
    ids = set()
    for line in path.read_text().splitlines():
        m = re.match(r"^- (`[a-z0-9-]+`(?:, `[a-z0-9-]+`)*)", line)
        if m:
            ids.update(re.findall(r"`([a-z0-9-]+)`", m.group(1)))
    assert ids == set(REGISTRY.ids())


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
    from verify.params import GameParameters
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
    code, versions = runner.code_hash(), runner._versions()
    assert runner._cache_key("a", cfg, code, versions) != runner._cache_key("a", deep, code, versions)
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
    reg.add(Claim("a", "A", "Eq. (1)", "a holds", "S", expected=Status.CERTIFIED, check=spy))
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


@pytest.mark.parametrize("game", [
    {"l": 5.0, "b": 3.75, "Vp_max": 10.0, "Ve_max": 6.0, "Ve": 3.0, "q1": (4.1815, 3.1305)},   # the paper's, scaled
    {"l": 1.1979, "b": 0.612, "Vp_max": 1.6852, "Ve_max": 1.0705, "Ve": 0.5691, "q1": (1.351, 3.1329)},  # edge p11
])
def test_theorem_4_takes_the_users_ratios_once(game, tmp_path):
    # the simulated (rho_v, rho_d) pairs were once scaled twice (Ve_max * Vp_max), giving a ParameterError
    from verify.params import GameParameters
    rec = runner.run_one("theorem-4", GameParameters(**game), True, str(tmp_path))
    assert rec["status"] != "error", rec.get("error")
    rows = rec["evidence"]["capture_by_simulation"]["rows"]
    p = GameParameters(**game)
    if rows:
        assert abs(rows[0]["rho_v"] - p.rho_v) < 1e-12 and abs(rows[0]["rho_d"] - p.rho_d) < 1e-12

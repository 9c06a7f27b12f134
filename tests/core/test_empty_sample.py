"""Issue 26, item 2: no verdict over an empty sample. A sampled method that judged none, or did not say how many,
decides nothing: the runner turns its pass into ``failed`` (undecided), as it applies the status rule, and the rule
is self-tested before every run."""
import json

import pytest

import verify.core.rules as rules
import verify.core.runner as runner
from verify.core import Claim, MethodResult, Outcome, RecordError, Registry, Status
from verify.core.runner import RunConfig, run_claims
from verify.paper.params import DEFAULTS


def _registry(samples):
    """One claim whose sampled method ``m`` passes over ``samples`` states (``None``: it does not say)."""
    def check(ctx):
        out = Outcome()
        out.method("proof", Status.CERTIFIED, "a proof is not sampled")
        out.method("m", Status.VERIFIED, "all states agree", samples=samples)
        return out
    reg = Registry(paper="A paper")
    reg.add(Claim("a", "A", "Eq. (1)", "a holds", "S", methods=("proof", "m"), sampled=("m",), expected=Status.VERIFIED,
                  check=check))
    return reg


@pytest.mark.parametrize("samples, status, reason", [(0, "failed", "judged 0 samples"),
                                                     (None, "failed", "did not report how many"),
                                                     (40, "verified", None)])
def test_a_pass_over_nothing_is_undecided(monkeypatch, tmp_path, samples, status, reason):
    monkeypatch.setattr(runner, "_load_checks", lambda: _registry(samples))
    rec = run_claims(RunConfig(params=DEFAULTS, jobs=1, cache_dir=None, figure_dir=tmp_path, progress=False))["claims"]["a"]
    m = {x["name"]: x for x in rec["methods"]}["m"]
    assert rec["status"] == status and m["status"] == status
    assert (reason in m["detail"]) if reason else "undecided" not in m["detail"]
    assert m.get("samples") == samples


def test_a_cached_pass_over_nothing_is_not_trusted(monkeypatch, tmp_path):
    """A cache record edited to say 'verified over 0 samples' (with its digest recomputed) is recomputed."""
    monkeypatch.setattr(runner, "_load_checks", lambda: _registry(40))
    cfg = RunConfig(params=DEFAULTS, jobs=1, cache_dir=tmp_path / "c", figure_dir=tmp_path, progress=False)
    assert run_claims(cfg)["claims"]["a"]["cached"] is False
    reg = _registry(40)
    claim = reg["a"]
    rec = runner.run_one("a", DEFAULTS, False, str(tmp_path))
    rec["methods"][1]["samples"] = 0
    assert runner._trusted(rec, claim, Status.VERIFIED, reg) is None


def test_a_sample_count_is_a_count():
    for bad in (-1, 2.5, True, "3"):
        with pytest.raises(RecordError, match="samples"):
            MethodResult("m", Status.VERIFIED, "d", bad)
    assert MethodResult.from_dict(json.loads(json.dumps(MethodResult("m", Status.VERIFIED, "d", 7).to_dict()))).samples == 7
    assert "samples" not in MethodResult("m", Status.CERTIFIED, "d").to_dict()


def test_the_sampled_methods_must_be_declared():
    with pytest.raises(ValueError, match="sampled names undeclared"):
        Registry().add(Claim("a", "A", "Eq. (1)", "a", "S", methods=("m",), sampled=("n",)))


def test_the_rule_self_test_catches_a_rule_that_passes_nothing(monkeypatch):
    rules.rule_self_test()
    monkeypatch.setattr(rules, "apply_empty_sample_rule", lambda methods, sampled=(): list(methods))
    with pytest.raises(rules.RuleSelfTestError, match="case"):
        rules.rule_self_test()

"""Issue 26, item 2, in the paper's claims: every sampled method says how many samples its verdict is over.

Read from the session's quick run (``conftest.quick_records``): each method a claim declares sampled
(``claim(..., sampled=...)``) that passed reports a count of at least one; every method that ended ``verified`` is
declared sampled (or is on :data:`NOT_SAMPLED`, with the reason); the counts agree with the evidence where the
evidence counts the same thing. And a real check fed an empty sample ends undecided, not passed.
"""
from __future__ import annotations

import numpy as np
import pytest

import verify.paper.claims  # noqa: F401  (declares the catalogue)
import verify.paper.claims.appendix as appendix
from verify.core import REGISTRY
from verify.core.runner import run_one
from verify.paper.claims.optimal_control import AGREEMENT_STRATA, LATER_STRATA, NEITHER_STRATA, NEUTRAL_ACTIONS
from verify.paper.params import DEFAULTS

PASSED = ("verified", "certified")

#: methods that end ``verified`` at the paper's parameters without being sampled: each rests on one witness of an
#: existence statement (a scenario, a cycle, a game), which like a refutation needs no count; a search that finds
#: none leaves the method failed, so it cannot pass over nothing
NOT_SAMPLED = {
    ("value-solution", "structure"): "the derivation's identities and V*'s whole lattice (Isaacs' residual, continuity), "
                                     "not a sample of states",
    ("theorem-1", "exact-simulation"): "Theorem 1's one scenario: the two plays from q1 (or the searched start)",
    ("lemma-2", "return-map-root"): "the witness cycle, a root of the return map",
    ("lemma-2", "long-run"): "the witness cycle's one long game (its horizon in periods is in the evidence)",
    ("lemma-2", "pi-vmax-captures"): "one game: Pi_P(Ve_max) against the witness's switching evader",
    ("lemma-2", "fig6-q1"): "the paper's own example from q1 (skipped, not failed, when it does not cycle)",
    ("lemma-2", "schedule-vs-closed-form"): "the witness's own schedule, played once per heading against its closed form",
    ("theorem-2", "conclusion"): "the Lemma 2 witness re-played under both strategies",
}


def _methods(rec: dict) -> dict[str, dict]:
    return {m["name"]: m for m in rec["methods"]}


def test_every_sampled_pass_reports_its_count(quick_records):
    passed = 0
    for claim in REGISTRY:
        rec = quick_records.get(claim.id)
        if rec is None:
            continue
        for m in rec["methods"]:
            assert "undecided: it judged 0 samples" not in m["detail"], (claim.id, m["name"])   # no pass over nothing
            if m["name"] in claim.sampled and m["status"] in PASSED:
                passed += 1
                assert isinstance(m.get("samples"), int) and m["samples"] >= 1, (claim.id, m["name"], m.get("samples"))
    assert passed >= 60   # the quick run's sampled passes: the test itself is not over nothing


def test_every_verified_method_is_sampled_or_says_why_not(quick_records):
    loose = [(c.id, m["name"]) for c in REGISTRY if c.id in quick_records for m in quick_records[c.id]["methods"]
             if m["status"] == "verified" and m["name"] not in c.sampled and (c.id, m["name"]) not in NOT_SAMPLED]
    assert not loose, f"verified but neither declared sampled nor on NOT_SAMPLED: {loose}"
    for cid, name in NOT_SAMPLED:   # the allow-list names real methods that are not declared sampled
        assert name in REGISTRY[cid].methods and name not in REGISTRY[cid].sampled, (cid, name)


def _first_action_decided(ev: dict) -> int:
    return sum(r["action_class"] not in NEUTRAL_ACTIONS for r in ev["rows_by_state"])


def _strata(ev: dict, strata) -> int:
    return sum(s["n"] for k, s in ev["by_stratum"].items() if k in strata)


#: (claim, method) -> the same count read from the claim's evidence
FROM_EVIDENCE = {
    ("theorem-5", "dense-grid-vs-partition"): lambda ev: ev["samples_compared"],
    ("theorem-5-corrected", "dense-grid-vs-partition"): lambda ev: ev["dense_grid"]["samples_compared"],
    ("theorem-5-corrected", "min-root-vs-arb"): lambda ev: ev["min_root_vs_arb"]["angles"],
    ("partition-ocp", "capture-time"): lambda ev: len(ev["rows_by_state"]),
    ("partition-ocp", "general-confirms-structure"): lambda ev: ev["states"],
    ("partition-ocp", "first-action"): _first_action_decided,
    ("partition-ocp-corrected", "agreement"): lambda ev: _strata(ev, AGREEMENT_STRATA + NEITHER_STRATA),
    ("partition-ocp-corrected", "later-capture"): lambda ev: _strata(ev, LATER_STRATA),
    ("partition-ocp-corrected", "first-action"): lambda ev: ev["states"] - sum(
        s["first_action"].get(c, 0) for s in ev["by_stratum"].values() for c in NEUTRAL_ACTIONS),
    ("lemma-1", "dense-sampling"): lambda ev: ev["sampling"]["states_of_R_S_checked"],
    ("remark-2", "dense-sampling"): lambda ev: ev["samples"],
    ("lemma-7", "phase-diagram"): lambda ev: ev["phase_diagram"]["agree"] + ev["phase_diagram"]["disagree"],
    ("theorem-4", "phase-diagram"): lambda ev: ev["phase_diagram"]["agree"] + ev["phase_diagram"]["disagree"],
    ("theorem-4", "capture-by-simulation"): lambda ev: sum(r["states"] for r in ev["capture_by_simulation"]["rows"]),
    ("lemma-10", "sign-property-as-stated"): lambda ev: ev["sign_property"]["states_with_F_positive"],
    ("lemma-10", "sign-property-on-(0,phi_TS)"):
        lambda ev: ev["sign_property"]["states_with_F_positive_and_phi_in_(0,phi_TS)"],
    ("table-1", "characteristics-vs-partition"): lambda ev: sum(v["states"] for v in ev["samples_and_disagreements"].values()),
    ("eq-9", "characteristics"): lambda ev: ev["characteristics"]["angles"],
    ("proposition-1", "closed-loop-vs-ocp"): lambda ev: len(ev["states"]),
    ("proposition-2", "exact-simulation-grid"): lambda ev: sum(r["both_captured"] for r in ev["speeds"]),
    ("theorem-2", "dense-grid-controls"): lambda ev: ev["controls_by_region"]["compared"],
    ("value-bounds", "consistency"): lambda ev: len(ev["states"]),
    ("mirror-table", "ray-trace-parabolic"): lambda ev: sum(c["points"] for c in ev["cases"] if c["mirror"] == "parabolic"),
    ("mirror-table-corrected", "ray-trace"): lambda ev: sum(c["points"] for c in ev["cases"]),
    ("image-robustness", "fixed-step-vs-exact"): lambda ev: ev["fixed_step_vs_exact"]["compared"],
    ("image-robustness-corrected", "fixed-step-vs-exact"): lambda ev: ev["fixed_step_vs_exact"]["compared"],
    ("image-robustness", "rk4-vs-closed-form"): lambda ev: ev["rk4_vs_closed_form"]["holds"],
    ("image-robustness-corrected", "rk4-vs-closed-form"): lambda ev: ev["rk4_vs_closed_form"]["holds"],
}


@pytest.mark.parametrize("cid, method", sorted(FROM_EVIDENCE))
def test_the_counts_agree_with_the_evidence(quick_records, cid, method):
    rec = quick_records[cid]
    assert method in REGISTRY[cid].sampled
    m = _methods(rec)[method]
    assert m["samples"] == FROM_EVIDENCE[cid, method](rec["evidence"]) >= 1, (cid, method, m["samples"])


def test_a_real_check_over_an_empty_sample_is_undecided(monkeypatch, tmp_path):
    """theorem-5's grid drawn empty (its state generator returns no state): 'all 0 states agree' is no verdict."""
    monkeypatch.setattr(appendix, "polar_samples", lambda surfaces, n_phi=0, n_r=0, **kw: (np.empty(0), np.empty(0)))
    rec = run_one("theorem-5", DEFAULTS, True, str(tmp_path))
    m = _methods(rec)["dense-grid-vs-partition"]
    assert m["status"] == "failed" and m["samples"] == 0 and "0 samples" in m["detail"], m
    assert rec["status"] == "failed"   # refuted at the paper's parameters on the real grid: here nothing is decided

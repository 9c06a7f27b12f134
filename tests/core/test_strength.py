"""Issue 27, item 6: a weaker check is a deviation, whatever its status (:data:`verify.core.STRENGTH_RULE`).

The catalogue pins every sampled method's sample floor per depth and, where the evidence records a power figure, the
largest admissible smallest detected displacement of each object (``claim(..., samples=..., power=...)``, derived from
the seeded runs by ``tests/golden/strength.py``). A shrunk sample or a blunted power figure deviates although the
claim's status does not change; the rule self-test catches a rule that ignores the floors.
"""
from __future__ import annotations

import io

import numpy as np
import pytest

import verify.core.rules as rules
import verify.paper.claims  # noqa: F401  (declares the catalogue)
import verify.paper.claims.appendix as appendix
import verify.paper.claims.information as information
from verify.core import REGISTRY, Claim, Registry, Status, deviates, method_deviations, strength_deviations
from verify.core.results import ClaimResult
from verify.core.runner import run_one
from verify.paper.claims._spec import parse_power_floors, parse_sample_floors
from verify.paper.params import DEFAULTS

LADDER = {"lo": 1e-6, "hi": 1e-1, "per_decade": 2, "refine": 4}


def _record(samples=40, x=0.02, status="verified"):
    return {"status": status, "expected": status, "expected_methods": {"a": status},
            "expected_samples": {"a": 40}, "expected_power": {"a": {"x": 0.02}},
            "methods": [{"name": "a", "status": status, "detail": "d", "samples": samples}],
            "evidence": {"power": {"a": {"x": x, "ladder": LADDER}}}}


def _pinned(cid: str, rec: dict, depth: str = "quick") -> dict:
    """``rec`` (a :func:`run_one` record) with its claim's pins, as ``results.json`` carries them."""
    claim = REGISTRY[cid]
    return {**rec, "expected_methods": {n: str(s) for n, s in claim.expected_methods_for(depth).items()},
            **claim.strength_pins(depth)}


def test_the_rule_on_known_records():
    assert not deviates(_record()) and strength_deviations(_record()) == []
    assert deviates(_record(samples=10))   # the status is the same: only the strength fell
    assert method_deviations(_record(samples=10)) == [("a", "weaker than pinned: 10 samples", "floor 40")]
    assert deviates(_record(samples=None)) and not deviates(_record(samples=41))
    assert deviates(_record(x=0.1)) and deviates(_record(x=None)) and not deviates(_record(x=0.005))
    assert not deviates(_record(x=0.02 * 1.07))   # within one step of the ladder's refinement
    assert deviates({**_record(), "evidence": {}})   # the power figure gone
    skipped = {**_record(samples=1), "methods": [{"name": "a", "status": "skipped", "detail": "d"}],
               "expected_methods": {"a": "skipped"}}
    assert not deviates(skipped)   # a method that did not run has no strength to lose
    refuted = _record(samples=10, status="refuted")
    assert deviates(refuted)   # a refutation over a shrunk sample is a weaker check too


def test_the_rule_self_test_catches_a_rule_that_ignores_floors(monkeypatch):
    rules.rule_self_test()
    monkeypatch.setattr(rules, "strength_deviations", lambda rec: [])
    with pytest.raises(rules.RuleSelfTestError, match="strength case"):
        rules.rule_self_test()


def test_the_pins_parse_and_are_validated():
    assert parse_sample_floors("a=120|quick=40 b=9") == ([("a", 120), ("b", 9)], [("quick", "a", 40)])
    assert parse_power_floors({"a": {"x y": "2e-3|quick=5e-3", "z": "none", "w": 1e-6}}) == (
        [("a", "x y", 2e-3), ("a", "z", None), ("a", "w", 1e-6)], [("quick", "a", "x y", 5e-3)])
    reg = Registry()
    reg.add(Claim(id="c", title="C", location="L", statement="s", section="S", methods=("a", "b"), sampled=("a",)))
    reg.pin_strength("c", [("a", 120)], [("quick", "a", 40)], [("a", "x", 2e-3)], [("quick", "a", "x", 5e-3)])
    c = reg["c"]
    assert c.sample_floors_for("quick") == {"a": 40} and c.sample_floors_for("default") == {"a": 120}
    assert c.sample_floors_for("thorough") == {"a": 120}   # thorough falls back to the default floor
    assert c.power_floors_for("quick") == {"a": {"x": 5e-3}} and c.strength_pins("default") == {
        "expected_samples": {"a": 120}, "expected_power": {"a": {"x": 2e-3}}}
    for bad, match in (({"samples": [("b", 1)]}, "not declared sampled"), ({"samples": [("a", -1)]}, "negative"),
                       ({"samples": [("a", 1), ("a", 2)]}, "twice"), ({"samples_at": [("deep", "a", 1)]}, "depth"),
                       ({"power": [("zz", "x", 1e-3)]}, "undeclared"), ({"power": [("a", "x", 0.0)]}, "positive")):
        with pytest.raises(ValueError, match=match):
            reg.pin_strength("c", **bad)


def test_every_sampled_method_has_a_floor_at_quick_and_default():
    pinned = 0
    for claim in REGISTRY:
        for depth in ("quick", "default"):
            floors = claim.sample_floors_for(depth)
            assert set(floors) == set(claim.sampled), (claim.id, depth, set(claim.sampled) ^ set(floors))
            expected = claim.expected_methods_for(depth)
            for name, n in floors.items():   # a floor of 0 asks nothing: only where the method cannot pass
                assert n > 0 or expected[name] not in (Status.VERIFIED, Status.CERTIFIED), (claim.id, name, depth)
                pinned += 1
        for method in claim.power_floors_for("default"):
            assert method in claim.sampled, (claim.id, method)   # a power figure is a sampled method's
    assert pinned >= 2 * 80   # 83 sampled methods at the time of writing


def test_the_record_carries_its_pins_and_the_table_shows_a_weaker_check():
    from verify.cli import _print_table
    rec = {**_record(samples=10), "title": "T", "location": "L", "statement": "s", "section": "S", "depends": [],
           "planned_methods": ["a"], "pending": [], "expected_reason": "", "errata": [], "figures": [],
           "derivation": [], "seconds": 0.1}
    c = ClaimResult.from_dict("c", rec)
    assert c.expected_samples == {"a": 40} and c.expected_power == {"a": {"x": 0.02}}
    assert c.to_dict()["expected_samples"] == {"a": 40} and c.deviates() and c.status is Status.VERIFIED
    assert ClaimResult.from_dict("c", c.to_dict()) == c
    out = io.StringIO()
    _print_table({"claims": {"c": c.to_dict()}}, out)
    assert "a weaker than pinned: 10 samples (expected floor 40)" in out.getvalue()
    with pytest.raises(Exception, match="expected_samples"):
        ClaimResult.from_dict("c", {**rec, "expected_samples": {"a": -1}})


def test_a_shrunk_sample_deviates_although_the_status_stays(monkeypatch, tmp_path, quick_records):
    """theorem-5's polar grid drawn on half the angles and half the radii (a quarter of the states): the check still
    refutes, as at the paper's parameters (the session's quick run), and the run deviates all the same."""
    full = quick_records["theorem-5"]
    assert not deviates(full), method_deviations(full)
    real = appendix.polar_samples
    monkeypatch.setattr(appendix, "polar_samples", lambda S, n_phi=400, n_r=200, **kw: real(
        S, n_phi=n_phi // 2, n_r=n_r // 2, **kw))
    weak = _pinned("theorem-5", run_one("theorem-5", DEFAULTS, True, str(tmp_path)))
    assert weak["status"] == full["status"] == weak["expected"]
    assert [m["status"] for m in weak["methods"]] == [m["status"] for m in full["methods"]]
    assert deviates(weak)
    (name, what, floor), = method_deviations(weak)
    assert name == "dense-grid-vs-partition" and what.startswith("weaker than pinned") and floor == (
        f"floor {REGISTRY['theorem-5'].sample_floors_for('quick')[name]}")


def test_a_blunted_power_figure_deviates_although_the_status_stays(monkeypatch, tmp_path, quick_records):
    """eq-9's characteristics: its power is the tolerance itself (1e-8); a check that detects only ten times larger
    displacements (a tolerance loosened tenfold) still verifies, and deviates (against the session's quick run)."""
    full = quick_records["eq-9"]
    assert not deviates(full), method_deviations(full)
    real = information.smallest_detected
    monkeypatch.setattr(information, "smallest_detected", lambda detects, **kw: (
        lambda e: None if e is None else float(np.minimum(10 * e, 1e-1)))(real(detects, **kw)))
    weak = _pinned("eq-9", run_one("eq-9", DEFAULTS, True, str(tmp_path)))
    assert weak["status"] == full["status"] == "certified"
    assert [m["status"] for m in weak["methods"]] == [m["status"] for m in full["methods"]]
    found = method_deviations(weak)
    assert len(found) == 4 and all(n == "characteristics" and "detected only from" in w for n, w, _ in found), found


def test_the_quick_run_is_as_strong_as_pinned(quick_records):
    weaker = {cid: strength_deviations(_pinned(cid, rec)) for cid, rec in quick_records.items() if cid in REGISTRY}
    assert not {c: w for c, w in weaker.items() if w}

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


# ----- tolerance and coverage pins (issue 27, item 6: a looser tolerance or a smaller coverage at an equal count) -----
def _bounded(rel=1e-8, angle=(-3.0, 3.0), speeds=(0.3, 0.6), cases=14, coverage=True):
    cov = {"angle": {"min": angle[0], "max": angle[1]}, "speeds": list(speeds), "cases": cases}
    method = {"name": "a", "status": "verified", "detail": "d", "samples": 40, "tolerance": {"rel": rel},
              **({"coverage": cov} if coverage else {})}
    return {**_record(), "methods": [method], "expected_tolerance": {"a": {"rel": 1e-8}},
            "expected_coverage": {"a": {"angle": {"min": -3.0, "max": 3.0}, "speeds": [0.3, 0.6], "cases": 14}}}


def test_a_looser_tolerance_or_a_smaller_coverage_deviates_at_an_equal_count():
    from verify.core.rules import bound_deviations
    assert not deviates(_bounded()) and bound_deviations(_bounded()) == []
    assert not deviates(_bounded(rel=1e-9, angle=(-3.1, 3.1), speeds=(0.15, 0.3, 0.6), cases=20))   # stronger
    assert method_deviations(_bounded(rel=1e-7)) == [("a", "weaker than pinned: tolerance rel 1e-07", "at most 1e-08")]
    assert method_deviations(_bounded(angle=(0.0, 1.5))) == [
        ("a", "weaker than pinned: angle spans only [0, 1.5]", "at least [-3, 3]")]   # a quadrant at the same count
    assert deviates(_bounded(angle=(-3.0, 2.99))) and not deviates(_bounded(angle=(-3.0, 3.0 - 1e-12)))
    assert method_deviations(_bounded(speeds=(0.6,))) == [("a", "weaker than pinned: speeds lacks {0.3}",
                                                            "at least {0.3, 0.6}")]
    assert method_deviations(_bounded(cases=7)) == [("a", "weaker than pinned: cases only 7", "at least 14")]
    assert len(method_deviations(_bounded(coverage=False))) == 3   # a figure not reported is no coverage
    none = {**_bounded(), "methods": [{**_bounded()["methods"][0], "coverage": {
        "angle": {"min": None, "max": None}, "speeds": [0.3, 0.6], "cases": 14}}]}
    assert method_deviations(none) == [("a", "weaker than pinned: angle spans nothing", "at least [-3, 3]")]
    skipped = {**_bounded(rel=1.0), "methods": [{"name": "a", "status": "skipped", "detail": "d"}],
               "expected_methods": {"a": "skipped"}, "expected_samples": {}, "expected_power": {}}
    assert not deviates(skipped)


def test_the_rule_self_test_catches_a_rule_that_ignores_bounds(monkeypatch):
    monkeypatch.setattr(rules, "bound_deviations", lambda rec, ran=None: [])
    with pytest.raises(rules.RuleSelfTestError, match="bound case"):
        rules.rule_self_test()


def test_the_coverage_figures_are_measured():
    from verify.core.coverage import circle_arc, coverage_kind, span, value_set
    fan = np.linspace(0, 2 * np.pi, 12, endpoint=False)
    assert circle_arc(fan) == pytest.approx(2 * np.pi * 11 / 12)
    assert circle_arc(np.linspace(0, np.pi / 2, 12, endpoint=False)) < np.pi / 2   # a quarter turn at the same count
    assert circle_arc([1.0]) == 0.0 and circle_arc(fan - np.pi) == pytest.approx(circle_arc(fan))
    assert span([3.0, -1.0, np.nan, 2.0]) == {"min": -1.0, "max": 3.0} and span([]) == {"min": None, "max": None}
    assert value_set([0.6, 0.3, 0.30000000000000004]) == [0.3, 0.6]
    assert [coverage_kind(v) for v in (3, 2.5, {"min": 0, "max": 1}, [1, "a"], True, {"min": 0}, float("nan"))] == [
        "number", "number", "span", "set", None, None, None]


def test_the_bound_pins_parse_are_validated_and_travel_in_results_json():
    from verify.core import MethodResult
    from verify.paper.claims._spec import coverage_word, parse_bound_pins
    assert parse_bound_pins({"a": {"rel": "1e-08|quick=2e-08", "angle": "-3:3", "speeds": "0.3,0.6", "n": "14",
                                   "one": "0.3,", "q": "|quick=5"}}) == (
        [("a", "rel", 1e-8), ("a", "angle", {"min": -3.0, "max": 3.0}), ("a", "speeds", [0.3, 0.6]), ("a", "n", 14),
         ("a", "one", [0.3])], [("quick", "a", "rel", 2e-8), ("quick", "a", "q", 5)])
    for v in (1e-8, 14, {"min": -3.043417883165112, "max": 2.8}, [0.3, 0.6], [0.3]):
        ((_, _, back),), _ = parse_bound_pins({"a": {"x": coverage_word(v)}})
        assert back == (pytest.approx(v) if not isinstance(v, dict) else {k: pytest.approx(x) for k, x in v.items()})
    reg = Registry()
    reg.add(Claim(id="c", title="C", location="L", statement="s", section="S", methods=("a", "b"), sampled=("a",)))
    reg.pin_bounds("c", [("a", "rel", 1e-8)], [("quick", "a", "rel", 1e-7)], [("b", "n", 3)], [("quick", "b", "n", 2)])
    c = reg["c"]
    assert c.tolerance_pins_for("quick") == {"a": {"rel": 1e-7}} and c.coverage_pins_for("thorough") == {"b": {"n": 3}}
    assert c.strength_pins("default") == {"expected_tolerance": {"a": {"rel": 1e-8}}, "expected_coverage": {"b": {"n": 3}}}
    for bad, match in (({"tolerance": [("zz", "x", 1.0)]}, "not a declared method"),
                       ({"tolerance": [("a", "x", -1.0)]}, "not a number"),
                       ({"coverage": [("a", "x", {"min": 0})]}, "coverage figure"),
                       ({"coverage": [("a", "x", 1), ("a", "x", 2)]}, "twice"),
                       ({"coverage_at": [("deep", "a", "x", 1)]}, "unknown depth")):
        with pytest.raises(ValueError, match=match):
            reg.pin_bounds("c", **bad)
    m = MethodResult("a", Status.VERIFIED, "d", 40, {"rel": 1e-8}, {"angle": {"min": -3.0, "max": 3.0}, "n": 14})
    assert MethodResult.from_dict(m.to_dict()) == m and m.to_dict()["coverage"]["n"] == 14
    with pytest.raises(Exception, match="coverage"):
        MethodResult("a", Status.VERIFIED, "d", 40, coverage={"angle": {"lo": 0}})
    rec = {**_bounded(rel=1e-7), "title": "T", "location": "L", "statement": "s", "section": "S", "depends": [],
           "planned_methods": ["a"], "pending": [], "expected_reason": "", "errata": [], "figures": [],
           "derivation": [], "seconds": 0.1}
    cr = ClaimResult.from_dict("c", rec)
    assert cr.expected_tolerance == {"a": {"rel": 1e-8}} and cr.deviates() and ClaimResult.from_dict("c", cr.to_dict()) == cr
    import jsonschema
    from verify.core.results import json_schema
    jsonschema.validate(cr.to_dict(), json_schema()["properties"]["claims"]["additionalProperties"])


def _faulted(monkeypatch, fault_id: str):
    """The module of a fresh fault (``verify.paper.fault_catalogue_fresh``) with the fault applied, as a fresh module
    (the original stays loaded): what the fault probe runs, without a copy of the tree."""
    import importlib.util
    import sys
    from pathlib import Path
    from verify.paper.fault_catalogue_fresh import FRESH_FAULTS
    f = next(x for x in FRESH_FAULTS if x["id"] == fault_id)
    path = Path(__file__).resolve().parents[2] / f["path"]
    src = path.read_text()
    assert src.count(f["old"]) == 1, fault_id
    name = f["path"][:-3].replace("/", ".") + "_faulted"
    mod = importlib.util.module_from_spec(importlib.util.spec_from_loader(name, loader=None))
    monkeypatch.setitem(sys.modules, name, mod)   # dataclasses look their module up
    exec(compile(src.replace(f["old"], f["new"]), str(path), "exec"), mod.__dict__)
    return mod


def _weaker(cid: str, rec: dict) -> list:
    assert rec["status"] != "error", rec.get("error")
    return [d for d in method_deviations(_pinned(cid, rec)) if "weaker than pinned" in d[1]]


def test_the_tolerance_tenfold_fault_is_caught(monkeypatch, tmp_path):
    import verify.paper.claims.section5 as section5
    monkeypatch.setattr(section5, "cross_check", _faulted(monkeypatch, "fresh-crosscheck-tolerance-tenfold").cross_check)
    weak = run_one("theorem-1", DEFAULTS, True, str(tmp_path))
    assert weak["status"] == "verified"   # the looser replay still agrees
    assert _weaker("theorem-1", weak) == [("independent-integration", "weaker than pinned: tolerance replay 1e-07",
                                           "at most 1e-08")]


def test_the_mirror_relations_fault_is_caught(monkeypatch):
    import verify.paper.claims.theorem4 as theorem4
    from verify.core import Context, Outcome
    ctx = Context(DEFAULTS, quick=True, figure_dir=None)
    full = Outcome()
    theorem4._strategy_mirror(full, ctx)
    monkeypatch.setattr(theorem4, "controls_mirror",
                        _faulted(monkeypatch, "fresh-mirror-relations-stop-at-first-missing").controls_mirror)
    out = Outcome()
    theorem4._strategy_mirror(out, ctx)
    rec = {"status": "verified", "expected": "verified", "methods": [m.to_dict() for m in out.methods]}
    assert not _weaker("theorem-4", {**rec, "methods": [m.to_dict() for m in full.methods]})
    assert ("strategy-mirror", "weaker than pinned: relations only 0", "at least 12") in _weaker("theorem-4", rec)


def test_the_quarter_turn_fan_fault_is_caught(monkeypatch, tmp_path):
    import verify.paper.claims.singular_surfaces as singular_surfaces
    monkeypatch.setattr(singular_surfaces, "value_bracket",
                        _faulted(monkeypatch, "fresh-upper-bound-fan-quarter-turn").value_bracket)
    weak = run_one("universal-surface-corrected", DEFAULTS, True, str(tmp_path))
    (name, what, pin), = _weaker("universal-surface-corrected", weak)
    assert name == "bracket" and what.startswith("weaker than pinned: fan arc only 1.")


def test_the_one_quadrant_polar_grid_fault_is_caught(monkeypatch, tmp_path):
    import verify.paper.claims.section5 as section5
    faulted = _faulted(monkeypatch, "fresh-polar-grid-quadrant-one-only")
    monkeypatch.setattr(section5, "polar_grid", faulted.polar_grid)
    weak = run_one("proposition-2", DEFAULTS, True, str(tmp_path))
    whats = {w for n, w, _ in _weaker("proposition-2", weak) if n == "exact-simulation-grid"}
    assert any(w.startswith("weaker than pinned: bearings spans only") for w in whats), whats
    assert any(w.startswith("weaker than pinned: bearing_arc only") for w in whats), whats


def test_the_fewer_line_headings_fault_is_caught(monkeypatch, tmp_path):
    import verify.paper.game.bounds as bounds
    monkeypatch.setattr(bounds, "best_straight_line",
                        _faulted(monkeypatch, "fresh-best-line-fewer-headings").best_straight_line)
    weak = run_one("proposition-1-corrected", DEFAULTS, True, str(tmp_path))
    assert ("lower-bound-lines", "weaker than pinned: line headings only 36", "at least 144") in _weaker(
        "proposition-1-corrected", weak)


def test_the_five_weakening_faults_no_longer_say_they_survive():
    from verify.paper.fault_catalogue_fresh import FRESH_FAULTS
    weakening = {f["id"]: f for f in FRESH_FAULTS if f["kind"] == "weakening"}
    assert len(weakening) == 5 and not [i for i, f in weakening.items() if f.get("survives")]


def test_every_reported_tolerance_and_coverage_figure_is_pinned(quick_records):
    """A figure a method reports but the catalogue does not pin guards nothing: each is pinned at quick depth (the
    session's quick run; ``tests/golden/strength.py`` writes the pins)."""
    loose = []
    for cid, rec in quick_records.items():
        if cid not in REGISTRY:
            continue
        pins = {"tolerance": REGISTRY[cid].tolerance_pins_for("quick"), "coverage": REGISTRY[cid].coverage_pins_for("quick")}
        for m in rec.get("methods") or ():
            for key in ("tolerance", "coverage"):
                loose += [(cid, m["name"], key, n) for n in m.get(key) or {} if n not in pins[key].get(m["name"], {})]
    assert not loose, loose

"""Single claims at the paper's parameters, read from the session's one quick run (``conftest.quick_records``)
instead of running their checks again."""
import json

import pytest

from verify.core import RunRecord
from verify.core.runner import RunConfig, run_claims
from verify.paper.params import DEFAULTS, GameParameters


def test_run_record_round_trip_of_a_real_record(quick_records):
    rec = {k: v for k, v in quick_records["lemma-6"].items() if k in RunRecord.FIELDS}
    assert rec["status"] == "certified" and rec["errata"]
    assert RunRecord.from_dict(rec).to_dict() == rec
    assert RunRecord.from_dict(json.loads(json.dumps(rec))).to_dict() == rec


def test_eq_9_characteristics_are_verified_where_the_ts_is_not_empty(quick_records):
    """The other side of tests/core/test_soundness.py's empty-TS case: at the paper's parameters the characteristics
    switch on the TS and agree with Eq. (9)."""
    methods = {m["name"]: m["status"] for m in quick_records["eq-9"]["methods"]}
    assert methods["characteristics"] == "verified"


@pytest.mark.parametrize("length, speed", [(1e5, 1.0), (1e-150, 1e150), (1.0, 1e300)])
def test_the_verdicts_do_not_depend_on_the_units(quick_records, tmp_path, length, speed):
    """Issue 26: theorem-5 was verified at l = 1e5 (refuted at l = 1) and usable-part an error at Vp_max = 1e300. The
    same game in other units, run afresh (no cache), gives the session's quick verdicts, method by method."""
    p = DEFAULTS
    q = GameParameters(l=p.l * length, b=p.b * length, Vp_max=p.Vp_max * speed, Ve_max=p.Ve_max * speed,
                       Ve=p.Ve * speed, q1=(p.q1[0] * length, p.q1[1] * length))
    ids = ("usable-part", "theorem-5", "lemma-8")
    res = run_claims(RunConfig(params=q, ids=ids, quick=True, jobs=1, cache_dir=None, figure_dir=tmp_path, progress=False))
    for cid in ids:
        rec, paper = res["claims"][cid], quick_records[cid]
        assert rec["status"] == paper["status"], (cid, rec["status"], rec.get("error"))
        assert [(m["name"], m["status"]) for m in rec["methods"]] == [(m["name"], m["status"]) for m in paper["methods"]]


def test_value_bounds_states_say_which_side_is_rigorous(quick_records):
    """CLAIMS.md's evidence of value-bounds, per state: both sides and whether each is rigorous (a certified argument)
    or sampled; only rigorous sides make a bracket. Every lower side is proven (the committed line's reply bound or
    radial flight), and every upper side: the tracking pursuer on the y-axis ahead, elsewhere the smallest of the
    straight drive's guarantee in its set, the rotate-then-track, rotate-then-drive and rotate-to-TS pursuers'
    (issue 29)."""
    from verify.paper.game.tracking import (rotate_then_drive_upper_bound, rotate_to_ts_upper_bound,
                                            rotation_upper_bound, straight_capture_time, straight_set)
    from verify.paper.params import GameParameters
    p = GameParameters()
    states = quick_records["value-bounds"]["evidence"]["states"]
    keys = {"x", "y", "speed", "lower", "upper", "lower_rigorous", "upper_rigorous", "hji", "hji_error", "synthesis",
            "family"}
    assert states and all(keys <= set(s) for s in states)
    assert all(isinstance(s["lower_rigorous"], bool) and isinstance(s["upper_rigorous"], bool) for s in states)
    assert all(s["lower_rigorous"] for s in states)
    for s in states:
        assert s["upper_rigorous"], s
        assert s["lower"] <= s["upper"] and s["bracket_width"] == (s["upper"] - s["lower"]) / s["upper"]
        if s["x"] != 0.0:    # the smaller proven guarantee, to the Arb bound's 1e-8 over the float supremum
            g = min(float(rotation_upper_bound(p, s["speed"], s["x"], s["y"])),
                    float(rotate_then_drive_upper_bound(p, s["speed"], s["x"], s["y"])))
            if straight_set(p, s["speed"], s["x"], s["y"]):
                g = min(g, float(straight_capture_time(p, s["speed"], s["x"], s["y"])))
            # the rotate-to-TS pursuer's Arb bound is searched to 1e-7 (1 + g) (its tol; then rounded up to a dyadic)
            ts = float(rotate_to_ts_upper_bound(p, s["speed"], s["x"], s["y"]))
            slack = 2e-7 if ts < g else 1e-8
            g = min(g, ts)
            assert g - 1e-12 * (1 + g) <= s["upper"] <= g + slack * (1 + g), s
        # a proven lower side never exceeds the sampled pursuers' guarantee by more than the loop's resolution
        if s["upper_sampled"] is not None:
            assert s["lower"] <= s["upper_sampled"] + 0.04


def test_value_bounds_evader_certificate_closes_the_bracket_to_two_percent(quick_records):
    """Issue 29's goal, read from the quick run: the evader's certificate is proven whole at Ve_max, and its proven
    lower side against the proven upper side is at most 2% wide at 9 states on the y-axis beyond y_c and at 20 or more
    Region III states, with V* and the HJI value (within three error bars) inside the bracket at every state."""
    rec = quick_records["value-bounds"]
    methods = {m["name"]: m["status"] for m in rec["methods"]}
    assert methods["lower-certificate"] == "certified"
    ev = rec["evidence"]["evader_certificate"]
    assert ev["certificate"]["proven"] and all(ev["certificate"]["parts"].values())
    assert ev["sampled_decrease"]["least_rate_plus_one"] >= -1e-7
    states = ev["states"]
    tight = lambda kind: sum(s["width"] <= 0.02 for s in states if s["kind"] == kind)   # noqa: E731
    assert tight("axis above y_c") >= 9 and tight("III") >= 20
    for s in states:
        assert s["lower"] <= s["V_star"] <= s["upper"] * (1 + 1e-9), s
        if s["hji"] is not None and s["hji_error"] is not None:     # None: beyond the HJI's domain
            assert s["hji"] - 3 * s["hji_error"] <= s["upper"] and s["hji"] + 3 * s["hji_error"] >= s["lower"], s
    # the value-bounds rows it reaches take the certificate's lower side
    rows = [r for r in rec["evidence"]["states"] if r.get("lower_by") == "evader certificate"]
    assert rows and all(r["bracket_width"] <= 0.02 for r in rows if r["kind"] == "axis above y_c")


def test_value_solution_states_carry_the_catalogued_evidence(quick_records):
    """CLAIMS.md's evidence of value-solution, per state: V* with the proven bracket and the HJI value; V* inside every
    proven side (to the synthesis' Newton accuracy), and the paper's pursuer stalls in the players' table."""
    rec = quick_records["value-solution"]
    states = rec["evidence"]["states"]
    keys = {"x", "y", "speed", "value", "lower", "upper", "hji", "hji_error"}
    assert states and all(keys <= set(s) for s in states)
    for s in states:
        assert s["value"] >= s["lower"] - 1e-9 * (1 + s["value"])
        assert s["upper"] is None or s["value"] <= s["upper"] + 1e-9 * (1 + s["value"])
    assert all(s["upper"] is not None for s in states)
    # in Region III the proven upper side is the rotate-then-track guarantee, which V* equals
    r3 = [s for s in states if s["kind"] == "III"]
    assert r3 and all(abs(s["upper"] - s["value"]) <= 1e-8 * (1 + s["value"]) for s in r3)
    players = rec["evidence"]["players"]
    assert players and all(r["corrected vs corrected"] is not None for r in players)
    assert any(r["paper's pursuer vs the strongest evader found"] is None for r in players)

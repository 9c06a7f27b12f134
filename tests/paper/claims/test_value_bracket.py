"""value-bounds' ``rigorous-bracket`` rule on synthetic rows: it passes consistent proven sides and catches two proofs
that contradict each other, an HJI value far outside a proven bracket, and a state without a proven lower side."""
from __future__ import annotations

from verify.core import Status
from verify.paper.claims.value import _bracket_method
from verify.paper.params import GameParameters

P = GameParameters()


def _row(**kw):
    base = {"x": 0.0, "y": 2.0, "speed": 0.6, "kind": "axis above y_c", "lower": 2.574, "upper": 2.6155,
            "lower_rigorous": True, "upper_rigorous": True, "hji": 2.63, "hji_error": 0.085,
            "upper_by": "tracking pursuer (tracking)"}
    return {**base, **kw}


def _bracket(rows):
    w = [(r["upper"] - r["lower"]) / r["upper"] for r in rows if r["upper_rigorous"]]
    return {"axis above y_c (V=0.6)": {"rigorous": len(w), "within_2_percent": sum(x <= 0.02 for x in w),
                                       "largest_width": max(w, default=None)}}


def test_consistent_proven_sides_pass():
    rows = [_row(), _row(y=2.5, lower=3.846, upper=3.9775, hji=3.99, hji_error=0.14)]
    status, detail = _bracket_method(P, rows, _bracket(rows))
    assert status is Status.VERIFIED and "a proven lower side at 2 of 2 states" in detail


def test_contradicting_proofs_an_hji_miss_and_an_unproven_side_fail():
    for bad in (_row(lower=2.7),                               # lower above upper: two proofs contradict
                _row(hji=3.2, hji_error=0.05),                 # the HJI eleven bars above the proven upper side
                _row(lower_rigorous=False)):                   # a lower side that is not proven
        rows = [_row(y=2.5, lower=3.846, upper=3.9775, hji=3.99, hji_error=0.14), bad]
        status, _ = _bracket_method(P, rows, _bracket(rows))
        assert status is Status.FAILED, bad

"""The domain rule (issue 27 item 2): a certificate proves the domain its statement needs, decided exactly."""
from __future__ import annotations

from fractions import Fraction

import pytest

from verify.core.domains import describe_cell, domain_problems, endpoint, uncovered
from verify.core.evidence import CertificateRecord
from verify.core.records import RecordError
from verify.core.rules import DOMAIN_RULE, deviates, domain_deviations, method_deviations, rule_self_test
from verify.prover.record import certificate_record

PI = "[3.141592653589793 +/- 3.39e-16]"
TWO_PI = "[6.283185307179586 +/- 6.78e-16]"
CONTROL = {"negative_control": {"passed": True, "margin": 0.1}}


# ----- endpoints -----------------------------------------------------------------------------------------------------
def test_endpoints_are_exact_rationals_or_balls_read_on_the_sound_side():
    assert endpoint("1/8", "down") == endpoint("1/8", "up") == Fraction(1, 8)
    assert endpoint("6.3", "up") == Fraction(63, 10) and endpoint("1e-3", "down") == Fraction(1, 1000)
    assert endpoint("[2 +/- 0.5]", "down") == Fraction(3, 2) and endpoint("[2 +/- 0.5]", "up") == Fraction(5, 2)
    assert endpoint("[+/- 1e-5]", "down") == Fraction(-1, 100000)
    assert endpoint("[1.5e+2 +/- 1]", "up") == 151 and endpoint("[-2.5e-1 +/- 2.5e-1]", "up") == 0
    for bad in ("inf", "nan", "pi", "", "[1 +/- -1]"):
        with pytest.raises(ValueError):
            endpoint(bad, "up")
    with pytest.raises(ValueError):
        endpoint(0.5, "up")          # a float is no exact endpoint


# ----- containment: the corner cases --------------------------------------------------------------------------------
def test_equal_endpoints_are_covered():
    assert uncovered({"w": ["0", "1"]}, [{"w": ["0", "1"]}]) is None
    assert uncovered({"w": ["1/3", "1/3"]}, [{"w": ["0", "1/3"]}]) is None          # a point need at the end
    assert uncovered({"w": ["0", "1"]}, [{"w": ["0", "99999999/100000000"]}]) is not None


def test_a_ball_straddling_the_needed_end_is_not_a_cover():
    # the proof ends at pi's midpoint: pi's ball reaches beyond it, so the need is not met
    assert uncovered({"w": ["0", PI]}, [{"w": ["0", "3.141592653589793"]}]) is not None
    assert uncovered({"w": ["0", PI]}, [{"w": ["0", "22/7"]}]) is None
    # a proven end that is itself a ball counts inward: [22/7 +/- 1/7] ends at 3 for the rule
    assert uncovered({"w": ["0", PI]}, [{"w": ["0", "[3.142857142857142857 +/- 0.15]"]}]) is not None
    # and a needed lower end that is a ball counts at m - r
    assert uncovered({"w": ["[1 +/- 0.01]", "2"]}, [{"w": ["1", "2"]}]) is not None
    assert uncovered({"w": ["[1 +/- 0.01]", "2"]}, [{"w": ["0.99", "2"]}]) is None


def test_a_gap_between_boxes_is_found_and_touching_boxes_cover():
    need = {"u": ["0", "1"], "t": ["0", "1"]}
    touching = [{"u": ["0", "1"], "t": ["0", "1/2"]}, {"u": ["1/8", "1"], "t": ["1/2", "1"]},
                {"u": ["0", "1/8"], "t": ["1/2", "1"]}]
    assert uncovered(need, touching) is None
    gap = [touching[0], {"u": ["1/4", "1"], "t": ["1/2", "1"]}, touching[2]]
    cell = uncovered(need, gap)
    assert cell == {"u": (Fraction(1, 8), Fraction(1, 4), False), "t": (Fraction(1, 2), Fraction(1), False)}
    assert describe_cell(cell) == "u in (1/8, 1/4), t in (1/2, 1)"
    # 1-D: two boxes that touch, and two that miss a point-sized gap's neighbourhood
    assert uncovered({"s": ["0", "1"]}, [{"s": ["0", "1/2"]}, {"s": ["1/2", "1"]}]) is None
    assert uncovered({"s": ["0", "1"]}, [{"s": ["0", "1/2"]}, {"s": ["500001/1000000", "1"]}]) is not None


def test_boxes_in_any_order_overlapping_and_beyond_the_need():
    need = {"x": ["0", "1"], "y": ["0", "1"]}
    boxes = [{"x": ["1/2", "2"], "y": ["-1", "2"]}, {"x": ["-1", "3/5"], "y": ["1/2", "1"]},
             {"x": ["-1", "3/5"], "y": ["-1", "1/2"]}]
    assert uncovered(need, boxes) is None
    assert uncovered(need, boxes[:2]) == {"x": (Fraction(0), Fraction(1, 2), False),
                                          "y": (Fraction(0), Fraction(1, 2), False)}


def test_a_box_that_does_not_state_a_needed_variable_covers_nothing_and_extra_variables_are_not_judged():
    assert uncovered({"w": ["0", "1"], "t": ["0", "1"]}, [{"w": ["0", "1"]}]) is not None
    assert uncovered({"w": ["0", "1"]}, [{"w": ["0", "1"], "rho_v": ["1/2", "3/5"]}]) is None
    assert uncovered({"w": ["0", "1"]}, []) is not None
    assert uncovered({"w": ["0", "1"]}, [{"w": ["0", "unreadable"]}]) is not None
    with pytest.raises(ValueError):
        uncovered({"w": ["1", "0"]}, [{"w": ["0", "1"]}])       # an empty need is no need


# ----- the records and the rule ---------------------------------------------------------------------------------------
def _rec(needs, covers=None, domain=None, verdict="proven", kind="point"):
    return certificate_record("m", kind, "f > 0", domain or {}, verdict, proof=CONTROL, needs=needs, covers=covers)


def test_records_carry_needs_and_covers_and_round_trip():
    r = _rec({"w": ["0", PI]}, [{"w": ["0", "22/7"]}])
    assert r["needs"] == {"w": ["0", PI]} and r["covers"] == [{"w": ["0", "22/7"]}]
    assert CertificateRecord.from_dict(r).to_dict() == r
    plain = _rec(None, domain={"w": ["0", "1"]})
    assert "needs" not in plain and "covers" not in plain
    with pytest.raises(RecordError):
        _rec({"w": ["0"]})                       # not a [lo, hi] pair
    with pytest.raises(RecordError):
        CertificateRecord.from_dict({**r, "covers": {"w": ["0", "1"]}})


def test_domain_problems_names_the_variable_and_the_uncovered_part():
    short = _rec({"w": ["0", PI]}, [{"w": ["0", "31/10"]}])
    (msg,) = domain_problems(short)
    assert "w in (31/10, 3.14159265" in msg and "needs w in [0, " in msg
    assert domain_problems(_rec({"w": ["0", PI]}, [{"w": ["0", "22/7"]}])) == []
    # without covers the record's domain is the proven box
    assert domain_problems(_rec({"w": ["0", "1"]}, domain={"w": ["0", "1/2"]}))
    assert domain_problems(_rec({"w": ["0", "1"]}, domain={"w": ["0", "1"]})) == []
    # an undecided record proves nothing and is not judged; a record without needs is not judged
    assert domain_problems(_rec({"w": ["0", "1"]}, [{"w": ["0", "1/2"]}], verdict="undecided")) == []
    assert domain_problems(_rec(None, domain={"w": ["0", "1/2"]})) == []
    assert "does not state t" in domain_problems(_rec({"w": ["0", "1"], "t": ["0", "1"]}, [{"w": ["0", "1"]}]))[0]


def test_a_smaller_domain_deviates_whatever_the_statuses():
    ok = {"status": "certified", "expected": "certified", "expected_methods": {"m": "certified"},
          "methods": [{"name": "m", "status": "certified"}],
          "evidence": {"certificates": [_rec({"w": ["0", TWO_PI]}, [{"w": ["0", "63/10"]}])]}}
    assert not deviates(ok) and domain_deviations(ok) == []
    short = {**ok, "evidence": {"certificates": [_rec({"w": ["0", TWO_PI]}, [{"w": ["0", "31/5"]}])]}}
    assert deviates(short)
    ((name, what, pin),) = method_deviations(short)
    assert name == "m" and "smaller domain" in what and "w in (31/5" in what and pin == "the needed domain"
    # a claim skipped for a failing hypothesis is not judged
    assert domain_deviations({**short, "hypothesis_failed": True}) == []
    assert "exactly" in DOMAIN_RULE
    rule_self_test()


def test_the_self_test_catches_a_rule_that_lets_a_smaller_domain_pass(monkeypatch):
    import verify.core.rules as rules
    monkeypatch.setattr(rules, "domain_problems", lambda c: [])
    with pytest.raises(rules.RuleSelfTestError, match="domain case"):
        rules.rule_self_test()


def test_each_inequality_of_a_certificate_covers_the_need_on_its_own():
    need = {"s": ["0", "1"], "t": ["0", "1"]}
    both = {"K > 0": [{"s": ["0", "1"], "t": ["0", "1/2"]}, {"s": ["0", "1"], "t": ["1/2", "1"]}],
            "y > 0": [{"s": ["0", "1"], "t": "any"}]}           # y does not involve t: it holds for every t
    assert domain_problems(_rec(need, both)) == []
    short = {**both, "y > 0": [{"s": ["0", "7/8"], "t": "any"}]}
    (msg,) = domain_problems(_rec(need, short))
    assert "(its part 'y > 0')" in msg and "s in (7/8, 1)" in msg
    # a union across two inequalities proves neither where the other's box lies
    split = {"K > 0": [{"s": ["0", "1/2"], "t": ["0", "1"]}], "y > 0": [{"s": ["1/2", "1"], "t": "any"}]}
    assert len(domain_problems(_rec(need, split))) == 2
    assert "0 box(es)" in domain_problems(_rec(need, {**both, "y > 0": []}))[0]
    r = _rec(need, both)
    assert CertificateRecord.from_dict(r).to_dict() == r and r["covers"]["y > 0"] == [{"s": ["0", "1"], "t": "any"}]

"""Domains proven, not assumed (issue 27 item 2): each certificate states the domain its statement needs, computed
apart from its own set-up, and the domain its branch-and-bound covered; the five smaller-domain faults of the fresh
catalogue are caught by the domain rule at the certificate itself."""
from __future__ import annotations

import importlib
import sys
import types
from fractions import Fraction

import pytest
from flint import arb, fmpq

import verify.paper.claims  # noqa: F401  (declares the catalogue and attaches the checks)
from verify.core import Outcome
from verify.core.domains import domain_problems
from verify.paper.certify import needs as N
from verify.paper.fault_catalogue_fresh import FRESH_FAULTS
from verify.paper.params import DEFAULTS

RV, RD = fmpq(3, 5), fmpq(3, 4)          # the defaults' rho_v = Ve/Vp, rho_d = b/l
BOX_V, BOX_D = (RV * fmpq(49, 50), RV * fmpq(51, 50)), (RD * fmpq(49, 50), RD * fmpq(51, 50))


def _faulted(module: str, fault_id: str | None = None, old: str = "", new: str = "") -> types.ModuleType:
    """A copy of ``module`` with the catalogue's fault (or ``old`` -> ``new``) applied (its own globals, so no memo is
    shared)."""
    f = [f for f in FRESH_FAULTS if f["id"] == fault_id][0] if fault_id else {"old": old, "new": new}
    mod = importlib.import_module(module)
    src = open(mod.__file__, encoding="utf-8").read()
    assert src.count(f["old"]) == 1, f"the fault's old snippet is not unique in {module}"
    copy = types.ModuleType(module + "_faulted")
    copy.__dict__.update(__file__=mod.__file__, __package__=mod.__package__)
    sys.modules[copy.__name__] = copy          # dataclasses look their module up
    try:
        exec(compile(src.replace(f["old"], f["new"]), mod.__file__, "exec"), copy.__dict__)
    finally:
        sys.modules.pop(copy.__name__, None)
    return copy


def _one_problem(rec: dict) -> str:
    """The domain rule's messages about ``rec`` (a proven record), joined; at least one."""
    assert rec["verdict"] == "proven", rec.get("reason")
    probs = domain_problems(rec)
    assert probs, "the smaller domain is not caught"
    return " | ".join(probs)


# ----- the needs: from the paper's definitions ------------------------------------------------------------------------
def test_the_needs_enclose_the_papers_quantities():
    lo, hi = N.ts_arc(RV, RD)
    from verify.core.domains import endpoint
    s_c, S = float(arb(fmpq(9, 20)).atan()), float(arb(RV).acos())     # atan(rho_v rho_d), acos(rho_v)
    assert endpoint(lo, "down") <= Fraction(s_c) <= endpoint(lo, "up") or abs(float(endpoint(lo, "up")) - s_c) < 1e-15
    assert float(endpoint(hi, "down")) <= S + 1e-15 and float(endpoint(hi, "up")) >= S - 1e-15
    assert N.full_turn()[0] == "0" and endpoint(N.full_turn()[1], "up") > Fraction(6283185307179586, 10**15)
    # phi_TS from Eq. (9) at S equals the junction's angle of the certificate (barrier().end), within the balls
    from verify.paper.certify.paper import observation_6_2_certificate
    oc = observation_6_2_certificate(DEFAULTS, max_boxes=200_001)
    ph = N.phi_ts(RV, RD)
    assert oc["needs"]["phi"][1] == N.ball(ph) and abs(float(ph) - oc["phi_TS_deg"] * 3.141592653589793 / 180) < 1e-12


def test_every_certificate_at_the_defaults_covers_what_it_needs():
    from verify.paper.certify.inclusion import inclusion_box_certificate, inclusion_range_certificate
    from verify.paper.certify.partition import as_record, polar_description_box_certificate, polar_description_certificate
    from verify.paper.certify.ts_method import ts_certificate_method
    out = Outcome()
    ts_certificate_method(out, DEFAULTS, method="m")
    recs = [out.evidence["certificates"][0], as_record(polar_description_certificate(DEFAULTS), "m"),
            as_record(polar_description_box_certificate(BOX_V, BOX_D, root_test=False, max_boxes=3_001), "m"),
            as_record(inclusion_range_certificate(DEFAULTS, Fraction(3, 10)), "m"),
            as_record(inclusion_box_certificate(BOX_V, BOX_D, Fraction(1, 2), max_boxes=3_001), "m")]
    for r in recs:
        assert r["verdict"] == "proven" and r["needs"] and r["covers"], r["statement"]
        assert domain_problems(r) == [], r["statement"]
    # the TS arc: K > 0 by three boxes (A1, A2, B) touching at s_lo + delta and t = 1/2; y(s) > 0 for every t
    assert len(recs[0]["covers"]["K > 0"]) == 3 and set(recs[0]["needs"]) == {"s", "t"}
    assert recs[0]["covers"]["y(s) > 0"][0]["t"] == "any"
    # the inclusion certificate's two inequalities each cover the arc
    assert set(recs[3]["covers"]) == {"(7) > 0 on [s_c, pi/2]", "x + b > 0 on [s_c, pi/2]"}


# ----- the five smaller-domain faults, caught ---------------------------------------------------------------------------
def test_reply_bound_short_of_a_full_turn_is_caught(monkeypatch):
    from verify.paper.certify import reply, reply_methods
    state, alpha, speed = (Fraction(0), Fraction(3)), 0.0, Fraction(3, 5)
    thr = Fraction(1)
    good = reply_methods.value_lower_bound(DEFAULTS, state, alpha, speed, thr, max_boxes=20_000)["record"]
    assert good["needs"]["w"] == N.full_turn() and domain_problems(good) == []
    monkeypatch.setattr(reply, "W_RANGE", (fmpq(0), fmpq(31, 5)))          # fresh-reply-bound-circle-short-of-full-turn
    bad = reply_methods.value_lower_bound(DEFAULTS, state, alpha, speed, thr, max_boxes=20_000)["record"]
    msg = _one_problem(bad)
    assert "w in (31/5, 6.28318530" in msg


def test_ts_segment_arc_stopping_below_S_is_caught():
    from verify.paper.certify import ts_method
    lemma10 = _faulted("verify.paper.certify.lemma10", "fresh-ts-segment-arc-stops-below-S")
    cert = lemma10.ts_segment_certificate(DEFAULTS, max_boxes=100_001)
    rec = ts_method.certificate_record("m", "point", cert["statement"], {}, "proven", proof=cert,
                                       **ts_method._domains(cert, DEFAULTS))
    assert "s in (0.92729521" in _one_problem(rec)


def test_one_inequality_cut_short_is_caught_though_the_others_cover_the_arc():
    # y(s) > 0 proven on half the arc only, K > 0 on all of it: the union would cover, each part must
    from verify.paper.certify import ts_method
    lemma10 = _faulted("verify.paper.certify.lemma10",
                       old='{"s": (s_lo, s_hi)}, max_boxes=max_boxes)\n    half = fmpq(1, 2)',
                       new='{"s": (s_lo, (s_lo + s_hi) / 2)}, max_boxes=max_boxes)\n    half = fmpq(1, 2)')
    cert = lemma10.ts_segment_certificate(DEFAULTS, max_boxes=100_002)
    rec = ts_method.certificate_record("m", "point", cert["statement"], {}, "proven", proof=cert,
                                       **ts_method._domains(cert, DEFAULTS))
    (msg,) = domain_problems(rec)
    assert "(its part 'y(s) > 0')" in msg and "s in (0.67" in msg


def test_ts_box_gap_in_u_is_caught():
    from verify.paper.claims.image import _box_method
    lemma10 = _faulted("verify.paper.certify.lemma10", "fresh-ts-box-certificate-gap-in-u")
    out = Outcome()
    _box_method(out, "m", lemma10.ts_segment_box_certificate(BOX_V, BOX_D, max_boxes=3_001))
    assert "w in (1/8, 1/4), t in (1/2, 1)" in _one_problem(out.evidence["certificates"][0])


def test_a_box_set_up_whose_arc_map_stops_short_is_caught():
    # the box certificate's own map s(u) = s_c + u (S - s_c), shrunk by 1 %: u in [0, 1] no longer reaches S; the
    # record's covers are in the arc's own coordinate, with s_c and S written apart, so this shows
    from verify.paper.claims.image import _box_method
    lemma10 = _faulted("verify.paper.certify.lemma10", old="    s_of_u = sc + u * (S - sc)\n",
                       new="    s_of_u = sc + u * (S - sc) * sp.Rational(99, 100)\n")
    out = Outcome()
    _box_method(out, "m", lemma10.ts_segment_box_certificate(BOX_V, BOX_D, max_boxes=3_003))
    assert "w in (99/100, 1)" in _one_problem(out.evidence["certificates"][0])


def test_observation_6_2_angle_below_phi_ts_is_caught():
    from verify.paper.claims.image import arb_2d_record
    paper = _faulted("verify.paper.certify.paper", "fresh-observation-6-2-angle-below-phi-ts")
    rec = arb_2d_record(paper.observation_6_2_certificate(DEFAULTS, max_boxes=200_002))
    assert "phi in (0.50444126" in _one_problem(rec)


def test_inclusion_extension_stopping_at_S_is_caught():
    from verify.paper.certify.partition import as_record
    inclusion = _faulted("verify.paper.certify.inclusion", "fresh-inclusion-ts-extension-stops-at-S")
    rec = as_record(inclusion.inclusion_range_certificate(DEFAULTS, Fraction(3, 10), max_boxes=20_001), "m")
    msg = _one_problem(rec)
    assert msg.startswith("proves a smaller domain") and "w in (" in msg
    box = as_record(inclusion.inclusion_box_certificate(BOX_V, BOX_D, Fraction(1, 2), max_boxes=3_002), "m")
    assert "w in (" in _one_problem(box)


@pytest.mark.parametrize("fault_id", ["fresh-reply-bound-circle-short-of-full-turn", "fresh-ts-segment-arc-stops-below-S",
                                      "fresh-ts-box-certificate-gap-in-u", "fresh-observation-6-2-angle-below-phi-ts",
                                      "fresh-inclusion-ts-extension-stops-at-S"])
def test_the_caught_faults_no_longer_say_they_survive(fault_id):
    (f,) = [f for f in FRESH_FAULTS if f["id"] == fault_id]
    assert f["kind"] == "smaller-domain" and "survives" not in f


def test_the_axis_supersolution_proof_over_a_shifted_stretch_is_caught():
    """The supersolution proof's ``needs`` is the stretch ``[y_c, 20 y_c]`` computed from the parameters alone
    (:func:`~verify.paper.certify.needs.axis_stretch`); a set-up whose ``y_c`` is off (``l`` read as ``b``) proves a
    shorter stretch and the domain rule says so."""
    mod = _faulted("verify.paper.certify.viscosity", old="    y_c = num[l] * num[Vp] / num[Ve]\n",
                   new="    y_c = num[b] * num[Vp] / num[Ve]\n")
    good = importlib.import_module("verify.paper.certify.viscosity").supersolution_violation(DEFAULTS)["record"]
    assert good["verdict"] == "proven" and not domain_problems(good)
    assert "y" in _one_problem(mod.supersolution_violation(DEFAULTS)["record"])

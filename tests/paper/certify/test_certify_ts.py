"""The TS certificates over parameter boxes, the exact root counts and the Arb witnesses (verify.paper.certify.lemma10, paper)."""
from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from flint import fmpq

import verify.paper.claims  # noqa: F401  (declares the catalogue and attaches the checks)
from verify.paper.certify.lemma10 import (_cartesian_F, _exact, fmpq_of, lemma10_witness, sign_test_wedge, theorem5_witness,
                                    ts_segment_box_certificate, ts_segment_certificate)
from verify.paper.certify.paper import observation_6_2_box_certificate
from verify.paper.game import Partition
from verify.paper.game.surfaces import quartic_positive_roots, quartic_value
from verify.paper.params import DEFAULTS

RV, RD = fmpq(3, 5), fmpq(3, 4)          # the defaults' rho_v = Ve/Vp, rho_d = b/l


def _around(v, frac):
    return v * (1 - frac), v * (1 + frac)


# ----- TS segment certificate over a box of (rho_v, rho_d) ----------------------------------------------------------
def test_box_certificate_proves_a_small_box_around_the_defaults():
    c = ts_segment_box_certificate(_around(RV, fmpq(1, 50)), _around(RD, fmpq(1, 50)))
    assert c["proven"] is True and c["refuted"] is False and c["boxes"] > 0 and c["seconds"] > 0
    assert c["box"]["rho_v"] == [str(RV * fmpq(49, 50)), str(RV * fmpq(51, 50))]
    assert all(c["identities"].values()) and any("l^4" in k for k in c["identities"])   # the scaling is checked
    assert "min R_phi = r_TS(phi)" in c["statement"]


def test_box_into_barrier_closed_parameters_is_refused_with_a_reason():
    # rho_v rho_d >= tan(S) for rho_v = 4/5, rho_d = 11/10: the barrier closes (s_c >= S), there is no TS
    c = ts_segment_box_certificate(("0.7", "0.8"), ("0.9", "1.1"))
    assert c["proven"] is False and c["refuted"] is False and "barrier closes" in c["reason"]
    o = observation_6_2_box_certificate(("0.7", "0.8"), ("0.9", "1.1"))
    assert o["proven"] is False and o["refuted"] is False and "barrier closes" in o["reason"]


def test_box_outside_the_game_is_refused():
    c = ts_segment_box_certificate(("0.9", "1"), ("0.5", "0.6"))          # rho_v = 1: no usable part
    assert c["proven"] is False and "0 < rho_v < 1" in c["reason"]


def test_box_on_the_arc_of_the_extra_roots_is_refuted_with_a_witness():
    # s near -pi: the points X(s) are the third roots of F_phi (phi < phi*), and F > 0 below them on the segment
    c = ts_segment_box_certificate(_around(RV, fmpq(1, 100)), _around(RD, fmpq(1, 100)), s_range=("-3.12", "-2.95"),
                                   max_boxes=5000)
    assert c["proven"] is False and c["refuted"] is True
    w = c["witness"]
    assert set(w) == {"s", "t", "rho_v", "rho_d"} and fmpq_of(w["t"]) < 1


def test_exhausted_budget_is_undecided_never_proven():
    c = ts_segment_box_certificate(_around(RV, fmpq(1, 20)), _around(RD, fmpq(1, 20)), max_boxes=3)
    assert c["proven"] is False and c["refuted"] is False and "budget" in c["reason"]
    o = observation_6_2_box_certificate(_around(RV, fmpq(1, 20)), _around(RD, fmpq(1, 20)), max_boxes=3)
    assert o["proven"] is False and o["refuted"] is False and "budget" in o["reason"]


def test_shifted_quartic_is_refuted_with_a_rigorous_witness():
    # F + 1/100 does not vanish on Eq. (9); near the TS F(t X(s)) + 1/100 > 0 for t < 1: the statement is false
    def shifted(num, x, y):
        return _cartesian_F(num, x, y) + sp.Rational(1, 100)
    c = ts_segment_certificate(DEFAULTS, quartic=shifted)
    assert c["proven"] is False and c["refuted"] is True and not c["F_vanishes_on_Eq9"]
    w = c["witness"]
    num = _exact(DEFAULTS)
    from derivations.paths import transition_surface
    from derivations.symbols import s as s_sym
    s_w, t_w = (sp.Rational(w[k]) for k in ("s", "t"))
    assert t_w < 1
    TS = transition_surface()
    X, Y = (float(sp.sympify(e).subs(num).subs(s_sym, s_w)) for e in (TS.x, TS.y))
    xs, ys = sp.symbols("x y")
    val = float(shifted(num, xs, ys).subs({xs: float(t_w) * X, ys: float(t_w) * Y}))
    assert val >= 0                                    # the witness is a true counterexample (float cross-check)


def test_point_certificate_is_memoized_per_exact_parameters():
    a = ts_segment_certificate(DEFAULTS)
    b = ts_segment_certificate(DEFAULTS)
    assert a["proven"] and b["proven"] and "memoized" in b
    b["proofs"].clear()                                 # a caller's change does not reach the memo
    assert ts_segment_certificate(DEFAULTS)["proofs"]


def test_observation_6_2_box_certificate_proves_a_small_box():
    o = observation_6_2_box_certificate(_around(RV, fmpq(1, 20)), _around(RD, fmpq(1, 20)))
    assert o["proven"] is True and all(o["identities"].values()) and o["boxes"] > 0


# ----- exact root counts ----------------------------------------------------------------------------------------
def test_sign_test_wedge_counts_are_rigorous_and_agree_with_sympy():
    w = sign_test_wedge(DEFAULTS)
    assert w["rigorous"] and all(w["facts"].values())
    assert [iv[2] for iv in w["intervals"]] == [3, 1]
    num = _exact(DEFAULTS)
    m, y, x = sp.symbols("m y x")
    F = _cartesian_F(num, x, y)
    for piece in w["pieces"]:
        mq = sp.Rational(piece["sample_m"])
        roots = [r for r in set(sp.real_roots(sp.Poly(sp.expand(F.subs(x, mq * y)), y))) if r > 0]
        assert len(roots) == piece["positive_roots"]
    # the sample points lie strictly between the isolated discriminant roots
    cuts = [tuple(sp.Rational(v) for v in c["isolating_interval"]) for c in w["cuts"]]
    samples = [sp.Rational(p["sample_m"]) for p in w["pieces"]]
    assert samples[0] < cuts[0][0] and cuts[0][1] < samples[1] < sp.Rational(w["tan_phi_TS"])


# ----- Arb witnesses --------------------------------------------------------------------------------------------
def _ts_point(u=(3, 10)):
    """A rational point of the TS (F = 0 exactly): Eq. (9) at s = 2 atan(u), sin s, cos s rational."""
    u = sp.Rational(*u)
    num = _exact(DEFAULTS)
    from derivations.symbols import b, l, rho_v
    sn, cs = 2 * u / (1 + u**2), (1 - u**2) / (1 + u**2)
    xq = num[l] * sn - num[b] * num[rho_v] * cs
    yq = (xq + num[b]) * cs / sn
    assert sp.expand(_cartesian_F(num, *sp.symbols("x y")).subs(dict(zip(sp.symbols("x y"), (xq, yq))))) == 0
    assert DEFAULTS.s_c < 2 * math.atan(float(u)) < DEFAULTS.S
    return fmpq(int(sp.fraction(xq)[0]), int(sp.fraction(xq)[1])), fmpq(int(sp.fraction(yq)[0]), int(sp.fraction(yq)[1]))


def test_theorem5_witness_refutes_at_a_true_counterexample():
    S = Partition.from_params(DEFAULTS).surfaces
    ph = 0.02                                           # phi < phi* ~ 0.0514: three positive roots
    R = quartic_positive_roots(S, ph, precise=True)
    assert len(R) == 3
    r = 0.5 * (R[1] + R[2])                             # F < 0 between the 2nd and 3rd root, above the TS
    w = theorem5_witness(DEFAULTS, r * math.sin(ph), r * math.cos(ph))
    assert w["verdict"] == "proven" and all(c["holds"] is True for c in w["conditions"].values())


def test_theorem5_witness_on_the_ts_does_not_decide():
    xq, yq = _ts_point()                                # F = 0 exactly and r = r_TS: both enclosures straddle
    w = theorem5_witness(DEFAULTS, xq, yq)
    assert w["verdict"] == "undecided" and "straddles" in w["reason"]
    conds = w["conditions"]
    assert conds["F(r, phi) < 0 (printed (A.2)): the sign test says straight"]["holds"] is None
    assert w["precision_bits"] == 256                   # the higher precision was tried too


def test_theorem5_witness_below_the_ts_is_not_a_counterexample():
    S = Partition.from_params(DEFAULTS).surfaces
    ph = 0.3
    r = 0.5 * (S.l + float(S.ts_radius(ph)))            # F < 0 and below the TS: Theorem 5 is right there
    w = theorem5_witness(DEFAULTS, r * math.sin(ph), r * math.cos(ph))
    assert w["verdict"] == "undecided" and "not a counterexample" in w["reason"]


def test_lemma10_witness_refutes_beside_the_barrier_and_not_on_the_ts():
    S = Partition.from_params(DEFAULTS).surfaces
    best = None
    for ph in np.linspace(S.phi_TS, S.usable_part_angle, 40)[1:-1]:
        rB = float(S.barrier_radius(ph))
        for r in np.linspace(S.l, rB, 40)[1:-1]:
            f = float(quartic_value(S, np.array([r]), np.array([ph]))[0])
            if best is None or f > best[0]:
                best = (f, r, ph)
    assert best[0] > 0
    _, r, ph = best
    w = lemma10_witness(DEFAULTS, r * math.sin(ph), r * math.cos(ph))
    assert w["verdict"] == "proven" and all(c["holds"] is True for c in w["conditions"].values())
    xq, yq = _ts_point()
    w0 = lemma10_witness(DEFAULTS, xq, yq)
    assert w0["verdict"] == "undecided" and w0["conditions"]["F(r, phi) > 0 (printed (A.2))"]["holds"] is None


# ----- the claims -----------------------------------------------------------------------------------------------
def test_lemma_4_and_observation_6_2_methods_certify(quick_records):
    """At the paper's parameters (the session's quick run)."""
    rec = quick_records["lemma-4"]
    st = {m["name"]: m["status"] for m in rec["methods"]}
    assert st["ts-segment-arb-certificate"] == "certified" and st["ts-segment-parameter-box"] == "certified"
    kinds = {(r["method"], r["kind"], r["verdict"]) for r in rec["evidence"]["certificates"]}
    assert ("ts-segment-parameter-box", "parameter-box", "proven") in kinds
    rec = quick_records["observation-6-2"]
    st = {m["name"]: m["status"] for m in rec["methods"]}
    for name in ("2a-2c-ts-certificate", "2a-2b-root-counts", "2d-parameter-box", "2d-arb-certificate", "sympy-degree"):
        assert st[name] == "certified", name
    assert rec["status"] in ("certified", "verified")


def test_witness_methods_refute_rigorously(quick_records):
    for cid in ("lemma-10", "theorem-5"):
        rec = quick_records[cid]
        m = next(m for m in rec["methods"] if m["name"] == "arb-witness")
        assert m["status"] == "refuted" and "rigorous" in m["detail"]
        cert = [r for r in rec["evidence"]["certificates"] if r["method"] == "arb-witness"]
        assert cert and cert[0]["kind"] == "witness" and cert[0]["verdict"] == "proven"


@pytest.mark.slow
def test_box_certificate_wider_box():
    c = ts_segment_box_certificate(_around(RV, fmpq(3, 20)), _around(RD, fmpq(3, 20)), max_boxes=100_000)
    assert c["proven"] is True

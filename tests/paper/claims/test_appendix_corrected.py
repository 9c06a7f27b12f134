"""lemma-10-corrected and theorem-5-corrected: declared, decided at the paper's parameters, and able to fail.

Broken inputs that must be caught: the printed sign test (or the largest root of F_phi instead of the
smallest) fed to theorem-5-corrected's classifier; the TS-segment certificate run on the arc of Eq. (9)
that carries the extra roots of F_phi, or with a misprinted quartic.
"""
import math

import numpy as np
import pytest
import sympy as sp

import verify.paper.claims  # noqa: F401  (declares the catalogue and attaches the checks)
from verify.paper.certify.lemma10 import sign_test_wedge, ts_segment_certificate
from verify.paper.claims.appendix import (_decide_corrected_law, _theorem5_corrected_law, lemma_10, lemma_10_corrected,
                                    theorem_5, theorem_5_corrected)
from verify.paper.game.theorem5 import extra_root_wedge, theorem5_law
from verify.paper.game import Partition
from verify.paper.game.surfaces import quartic_positive_roots, smallest_positive_root
from verify.paper.params import DEFAULTS
from verify.core import REGISTRY, Context, Outcome, Status, erratum_rule_problems, summarize

QUICK = Context(params=DEFAULTS, quick=True)


def _status(cid, out):
    c = REGISTRY[cid]
    return summarize(out.methods, certifying=c.certifying, pending=c.pending)


def test_declared_with_corrects():
    for cid, orig in (("lemma-10-corrected", "lemma-10"), ("theorem-5-corrected", "theorem-5")):
        c = REGISTRY[cid]
        assert c.corrects == orig and c.check is not None and "capture" in c.requires
        assert orig not in c.depends   # the refuted claim's result is not used
    assert REGISTRY["lemma-10-corrected"].expected is Status.CERTIFIED
    assert REGISTRY["theorem-5-corrected"].expected is Status.CERTIFIED


def test_lemma_10_corrected_decided_at_the_paper_parameters():
    out = lemma_10_corrected(QUICK)
    assert not REGISTRY["lemma-10-corrected"].undeclared(m.name for m in out.methods)
    st = {m.name: m.status for m in out.methods}
    assert st == {"resultant-elimination": Status.CERTIFIED, "sign-property-on-(0,phi_TS)": Status.VERIFIED,
                  "ts-segment-arb-certificate": Status.CERTIFIED}
    assert _status("lemma-10-corrected", out) is Status.CERTIFIED
    assert out.evidence["sign_property"]["states_with_F_positive_and_phi_in_(0,phi_TS)"] > 1000


def test_theorem_5_corrected_decided_at_the_paper_parameters():
    out = theorem_5_corrected(QUICK)
    assert not REGISTRY["theorem-5-corrected"].undeclared(m.name for m in out.methods)
    st = {m.name: m.status for m in out.methods}
    assert st["dense-grid-vs-partition"] is Status.VERIFIED
    assert st["phi-star-exact"] is Status.CERTIFIED and st["min-root-is-TS-certificate"] is Status.CERTIFIED
    assert st["sign-test-where-valid"] is Status.VERIFIED
    ev = out.evidence["printed_sign_test"]
    assert ev["2a_failures_at_phi_<_phi*"] > 0 and ev["2a_failures_at_phi_>=_phi*"] == 0 and ev["1a_failures"] == 0
    assert _status("theorem-5-corrected", out) is Status.CERTIFIED   # its certifying set proves it (issue 13)
    assert out.evidence["dense_grid"]["samples_compared"] > 5000


def test_printed_sign_test_is_caught_by_the_corrected_classifier():
    out = Outcome()
    _decide_corrected_law(out, QUICK, law=theorem5_law)
    assert out.methods[-1].status is Status.REFUTED
    assert all(e["phi"] < 0.0514 for e in out.evidence["dense_grid"]["counterexamples"])


def test_largest_root_is_caught():
    def largest(S, ph):
        return np.array([quartic_positive_roots(S, p).max() for p in np.atleast_1d(ph)])   # float roots: a fault, not a proof
    out = Outcome()
    _decide_corrected_law(out, QUICK, law=lambda S, x, y: _theorem5_corrected_law(S, x, y, radius=largest))
    assert out.methods[-1].status is Status.REFUTED


def test_smallest_root_is_the_ts_radius():
    S = Partition.from_params(DEFAULTS).surfaces
    ph = np.array([1e-9, 1e-4, 0.01, 0.05, 0.2, 0.5 * S.phi_TS, S.phi_TS * (1 - 1e-9)])
    assert np.allclose(smallest_positive_root(S, ph), S.ts_radius(ph), rtol=1e-10, atol=0)


def test_phi_star_exact_matches_the_bisection():
    w = sign_test_wedge(DEFAULTS)
    assert [iv[2] for iv in w["intervals"]] == [3, 1]
    S = Partition.from_params(DEFAULTS).surfaces
    assert w["phi_star"] == pytest.approx(extra_root_wedge(S, n=400)["phi_star"], rel=1e-9)
    m = sp.sympify(w["tan_phi_star_value"])
    assert math.atan(float(m)) == pytest.approx(w["phi_star"], rel=1e-12)


def test_certificate_fails_on_the_arc_of_the_extra_roots():
    # s near -pi: the points X(s) are the third roots of F_phi (phi < phi*); F > 0 on (r_TS, r_2) below them
    c = ts_segment_certificate(DEFAULTS, s_range=("-3.12", "-2.95"), max_boxes=5000)
    assert c["proven"] is False and c["proofs"]["K>0"]["verdict"] is False and c["proofs"]["K>0"]["witness"]


def test_certificate_rejects_a_misprinted_quartic():
    from derivations.symbols import b, l, rho_v

    def misprint(num, x, y):   # (A.2) with the sign of 2 rho_v b^2 l r cos(phi) flipped, in Cartesian form
        L, B, RV = num[l], num[b], num[rho_v]
        return sp.expand(x**2 * ((B + x) ** 2 + y**2) - (L * (B + x) - B * RV * y) ** 2 - 4 * RV * B**2 * L * y)
    c = ts_segment_certificate(DEFAULTS, quartic=misprint)
    assert c["proven"] is False and not c["F_vanishes_on_Eq9"]


def test_errata_kinds_follow_the_rule():
    out = theorem_5(QUICK)
    e = [x for x in out.errata if x.kind == "false"]
    assert e and "converse" in e[0].detail and not erratum_rule_problems("theorem-5", Status.REFUTED, out.errata)
    out = lemma_10(QUICK)
    h = [x for x in out.errata if x.kind == "hypothesis"]
    assert h and "every use" in h[0].detail and "Theorem 3" in h[0].detail
    assert not erratum_rule_problems("lemma-10", Status.REFUTED, out.errata)

"""The evader's certificate (issue 29): the paper's design is proven whole, its lower side is ``lam V*`` where the
piece is unbent, and each kind of fault (a bending too steep for the vertices, a ramp too steep, no slack) is caught by
the proof, and the interior ones also by the independent float sampling of the decrease."""
from __future__ import annotations

import dataclasses
import math
from fractions import Fraction

import numpy as np
import pytest
from flint import arb

from verify.paper.certify.evader import (_compiled, _edges, _gamma, _key, _krawczyk, _segment_images, _vertex_proofs,
                                         design_evader_certificate, evader_lower_bound)
from verify.paper.game.bending import (VERTICES, _region3_map, certificate_decrease_samples, certificate_phi_rates,
                                       region3_path_points)
from verify.paper.game.corrected import CorrectedSynthesis
from verify.paper.game.play.motion import wheel_motion
from verify.paper.params import GameParameters

P = GameParameters()                                     # l = 1, b = 0.75, Vp = 1, Ve_max = 0.6
V = P.Ve_max


@pytest.fixture(scope="module")
def paper():
    """The paper's design (the whole proof runs once, in the quick pipeline's value-bounds:
    tests/pipeline/test_quick_records.py reads it)."""
    C = CorrectedSynthesis.from_params(P, V)
    return C, design_evader_certificate(P, V, 1.9 * C._k[4]), None


def test_the_paper_design_and_its_vertex_proofs(paper):
    C, D, _ = paper
    assert D.lam == Fraction(981, 1000) and D.q_lo > C._k[4] and D.sigma_a > 0
    assert all(r >= 0 for r in D.rates) and D.g >= 0 and D.phi(D.sigma_a) == 0 and D.phi(D.sigma_hi) > 1
    proofs = _vertex_proofs(D, _key(P, V), 4000)
    assert all(v["proven"] and v["least_margin"] > 0 for v in proofs.values()), proofs


@pytest.mark.parametrize("f", [1.1, 1.5, 1.9])
def test_lower_side_on_the_axis_is_lam_U(paper, f):
    C, D, _ = paper
    y0 = f * C._k[4]
    r = evader_lower_bound(P, V, D, 0.0, y0)
    U = float(C.axis_value(y0))
    assert r["lower"] == pytest.approx(0.981 * U, rel=1e-12) and r["lower"] < 0.981 * U
    assert (U - r["lower"]) / U <= 0.02                # the 2% at every axis state below q_ramp


def test_lower_side_in_region_three_by_krawczyk(paper):
    C, D, _ = paper
    x0, y0 = 0.125, 2.125                                # a lattice state of Region III, sigma = 0.047 < sigma_a
    r = evader_lower_bound(P, V, D, x0, y0)
    Vs = float(C.value(np.array([x0]), np.array([y0])).V[0])
    assert r["sigma"] < float(D.sigma_a) and r["lower"] == pytest.approx(0.981 * Vs, rel=1e-10)
    assert evader_lower_bound(P, V, D, -x0, y0)["lower"] == r["lower"]          # the mirror piece
    # the Krawczyk test refuses a box that holds no preimage
    q, s = Fraction(r["q"]), Fraction(r["sigma"])
    e = Fraction(1, 10**12)
    assert _krawczyk(_key(P, V), (q - e, q + e), (s - e, s + e), (x0, y0))
    assert not _krawczyk(_key(P, V), (q - e, q + e), (s - e, s + e), (x0 + 1e-3, y0))
    # outside the rectangle there is no lower side from it
    assert evader_lower_bound(P, V, D, 0.0, 0.9 * float(D.q_lo))["lower"] is None


def test_exact_vertex_function_matches_the_float_rates(paper):
    """The Arb function of a vertex, divided by ``-J``, is ``slack + H_v - a grad(sigma) . w - g grad(q) . w``: held
    against the float computation of :func:`certificate_phi_rates` at random points (the rate it allows is where the
    function vanishes)."""
    C, D, _ = paper
    rng = np.random.default_rng(3)
    slack = 19 / 981
    l_, b_, Vp_, V_, _, _ = C._k
    for _ in range(20):
        q, s, a, g = rng.uniform(1.8, 3.6), rng.uniform(0.05, 1.2), rng.uniform(0, 3), rng.uniform(0, 1.5)
        X, Y, Px, Py, xq, xs, yq, ys = (float(v) for v in _region3_map()(q, s, float(C.axis_rate(q)), l_, b_, Vp_, V_))
        J = xq * ys - xs * yq
        rho = math.hypot(Px, Py)
        for name, (w1, w2) in VERTICES.items():
            if name == "turn":
                continue
            nu, om = wheel_motion(w1 * Vp_, w2 * Vp_, b_)
            wx, wy = om * Y + V_ * Px / rho, -nu - om * X + V_ * Py / rho
            H = 1 + Px * wx - V_ * Px * Px / rho + Py * wy - V_ * Py * Py / rho + V_ * rho
            ds, dq = (-yq * wx + xq * wy) / J, (ys * wx - xs * wy) / J
            expect = slack + H - a * ds - g * dq
            f = _compiled(_key(P, V), name, with_slopes=True)
            got = f.value(*(arb(float(v)) for v in (q, s, a, g, slack))) / arb(-J)
            assert float(got.mid()) == pytest.approx(expect, rel=1e-9, abs=1e-9), (name, q, s)
    allowed, need = certificate_phi_rates(C, 2.5, 0.8, slack, 0.0)
    assert np.isfinite(allowed) and allowed > 0 and need <= allowed


def test_the_sampled_decrease_holds_with_the_turning_vertex_at_its_slack(paper):
    C, D, _ = paper
    r = certificate_decrease_samples(C, D, n=2000)
    # where phi' = 0 the turning vertex has dW/dt + 1 = 1 - lam exactly: the least value
    assert r["least_rate_plus_one"] == pytest.approx(0.019, abs=1e-7)


@pytest.mark.parametrize("fault", ["rates", "ramp"])
def test_a_bending_too_steep_is_caught_by_the_proof_and_by_the_sampling(paper, fault):
    C, D, _ = paper
    bad = (dataclasses.replace(D, rates=tuple(r * Fraction(13, 10) for r in D.rates)) if fault == "rates"
           else dataclasses.replace(D, g=3 * D.g))
    proofs = _vertex_proofs(bad, _key(P, V), 4000)
    assert not all(v["proven"] for v in proofs.values())
    assert certificate_decrease_samples(C, bad, n=2000)["least_rate_plus_one"] < -0.1


def test_the_edge_near_the_axis_is_proven_and_fails_without_slack(paper):
    """The last segments of the edge ``q = q_lo`` (next to the axis) are closed by committed lines; with ``lam = 1`` the
    line cannot beat ``W`` there (it is 0.2-3% below ``V*``), and the straight vertex has no margin at the axis."""
    _, D, _ = paper
    key = _key(P, V)
    near = _segment_images(D, key, _edges(D, 64))[-6:]
    ok = _gamma(D, P, V, near, depth=2)
    assert ok["proven"] and ok["line"] >= 6 and ok["radial"] == 0
    bad = dataclasses.replace(D, lam=Fraction(1))
    assert not _gamma(bad, P, V, near[:2], depth=1)["proven"]
    assert not _vertex_proofs(bad, key, 4000)["straight"]["proven"]


def test_the_map_stays_off_the_axis_and_outside_the_disc(paper):
    C, D, _ = paper
    q = np.linspace(float(D.q_lo), float(D.q_hi), 40)[:, None]
    s = np.linspace(1e-3, float(D.sigma_hi), 40)[None, :]
    X, Y = region3_path_points(C, q, s)
    assert np.all(X > 0) and np.all(np.hypot(X, Y) > P.l)

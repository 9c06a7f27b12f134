"""The Arb certificates of :mod:`verify.paper.certify.viscosity`: the supersolution violation on the US is proven at
the paper's parameters, over a parameter box and against the evader's best heading, and wrong inputs (a gradient
without the kink, a concave kink, a perturbed axis value, radial flight) are not certified; the claim method turns a
broken derivation into an undecided verdict."""
from __future__ import annotations

import dataclasses
from fractions import Fraction

import pytest
import sympy as sp

from derivations.viscosity import axis_viscosity
from verify.core import Context, Outcome, Status
from verify.paper.certify.viscosity import (closed_form_figures, heading_certificate, supersolution_violation,
                                            supersolution_violation_box)
from verify.paper.params import GameParameters

P = GameParameters()


def test_the_violation_is_proven_on_an_interval_of_the_axis_with_its_margin():
    r = supersolution_violation(P, y_over_y_c=(Fraction(1), Fraction(4)))
    assert r["proven"] and r["record"]["verdict"] == "proven" and r["record"]["negative_control"]["passed"]
    assert r["y"] == ["5/3", "20/3"]
    # the certified margin is a lower bound of the closed form's smallest value on the interval (at the far end)
    far = closed_form_figures(P, 20 / 3)["margin"]
    assert 0 < r["margin"] <= far


def test_the_violation_is_proven_over_a_parameter_box():
    r = supersolution_violation_box(eta=(Fraction(1), Fraction(2)))
    assert r["proven"] and r["record"]["kind"] == "parameter-box" and r["margin"] > 0


def test_wrong_gradients_are_not_certified():
    A = axis_viscosity()
    # no kink (a = 0): the subdifferential is the US's own gradient, where H = 0; p* is not in it
    flat = supersolution_violation(P, y_over_y_c=(Fraction(1), Fraction(2)), one_sided=(sp.Integer(0), A.c))
    assert not flat["proven"] and flat["record"]["verdict"] == "undecided"
    # a concave kink (a < 0): the supersolution test is vacuous
    concave = supersolution_violation(P, y_over_y_c=(Fraction(1), Fraction(2)), one_sided=(-A.a, A.c))
    assert not concave["proven"]
    # the printed value perturbed on the axis (c scaled by 1.1, beyond the margin): H(p*) < 0, nothing to certify
    slow = supersolution_violation(P, y_over_y_c=(Fraction(3, 2), Fraction(2)), one_sided=(A.a, A.c * sp.Rational(11, 10)))
    assert not slow["proven"]
    assert any(p["verdict"] is False for n, p in slow["proofs"].items() if n.startswith("vertex"))


def test_the_evader_heading_certificate_and_radial_flight():
    f = closed_form_figures(P, 2.5)
    assert f["heading_deg"] == pytest.approx(16.69924423399362, rel=1e-12)   # atan(0.3)
    h = heading_certificate(P, 2.5, floor=0.9 * f["margin"])
    assert h["proven"] and 0.9 * f["margin"] <= h["margin"] <= f["margin"]
    assert abs(h["psi_deg"] - f["heading_deg"]) < 1e-4
    # radial flight: the pursuer drives straight and V_s + t stays constant (1 + D V_s = 0): not certified
    assert not heading_certificate(P, 2.5, psi=0.0, max_boxes=2_000)["proven"]
    # a floor above the true rate is not certified
    assert not heading_certificate(P, 2.5, floor=1.05 * f["margin"], max_boxes=5_000)["proven"]


def test_the_claim_method_refutes_and_a_broken_identity_makes_it_undecided(monkeypatch):
    from verify.paper.claims import singular_surfaces
    import derivations.viscosity as dv
    rows = [{"x": 0.0, "y": 2.5, "evader_best_alpha_deg": -17.1, "gain": 0.096}]
    out = Outcome()
    singular_surfaces._us_viscosity(out, P, rows, Context(params=P, quick=True, jobs=1))
    m = {r.name: r for r in out.methods}["viscosity-supersolution"]
    assert m.status is Status.REFUTED and [e.kind for e in out.errata] == ["false"]
    assert out.evidence["viscosity"]["hypotheses_hold"] and not out.evidence["viscosity"]["broken_checks"]
    assert {c["verdict"] for c in out.evidence["certificates"]} == {"proven"}
    assert out.evidence["viscosity"]["states"][0]["heading_deg"] == pytest.approx(16.699, abs=1e-3)
    A = dv.axis_viscosity()
    broken = dataclasses.replace(A, checks={**A.checks, "margin_residual": sp.Symbol("q")})
    monkeypatch.setattr(dv, "axis_viscosity", lambda: broken)
    out = Outcome()
    singular_surfaces._us_viscosity(out, P, rows, Context(params=P, quick=True, jobs=1))
    m = {r.name: r for r in out.methods}["viscosity-supersolution"]
    assert m.status is Status.FAILED and "margin_residual" in m.detail and not out.errata

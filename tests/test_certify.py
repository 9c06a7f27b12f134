"""The Arb branch-and-bound of ``verify.certify``: it proves true inequalities and cannot be fooled by false ones."""
from fractions import Fraction

import sympy as sp
from flint import arb

from verify.certify import (ArbFunction, _ipow, _isqrt, _ldl_pivots, interval, lemma3_functions, mirror_domain,
                            observation_6_2_certificate, observation_6_2_sos, prove_positive)
from verify.params import DEFAULTS, GameParameters

x, y = sp.symbols("x y", real=True)


def test_interval_helpers_are_enclosures():
    X = interval(-1, 2)
    assert X.contains(-1) and X.contains(2)
    sq = _ipow(X, 2)
    assert sq.contains(0) and sq.contains(4) and sq.lower() >= -1e-6 and sq.upper() <= 4 + 1e-6
    assert _ipow(interval(-2, -1), 3).contains(-8) and _ipow(interval(-2, -1), 3).contains(-1)
    assert _isqrt(interval(0, 4)).contains(2) and _isqrt(interval(0, 4)).contains(0)
    assert interval(Fraction(1, 3), Fraction(1, 3)).contains(arb(1) / 3)


def test_known_positive_function_certifies():
    f = ArbFunction.from_sympy(x**2 + y**2 - x * y + sp.Rational(1, 10), [x, y])
    c = prove_positive(f, {"x": (-1, 1), "y": (-1, 1)})
    assert c.verdict is True and c.boxes >= 1 and 0 < c.min_lower <= 0.1
    # a transcendental one, without the gradient
    g = ArbFunction.from_sympy(sp.cos(x) + sp.Rational(1, 100), [x], gradient=False)
    assert prove_positive(g, {"x": (0, "1.5")}).verdict is True


def test_function_with_a_zero_fails_with_a_witness():
    f = ArbFunction.from_sympy((x - sp.Rational(1, 3)) * (y + 2), [x, y])
    c = prove_positive(f, {"x": (0, 1), "y": (0, 1)})
    assert c.verdict is False and c.witness is not None
    w = {k: sp.Rational(v) for k, v in c.witness.items()}
    assert ((w["x"] - sp.Rational(1, 3)) * (w["y"] + 2)) <= 0      # the witness is a true counterexample, exactly
    assert c.to_evidence()["witness_value"]


def test_touching_zero_is_never_certified():
    f = ArbFunction.from_sympy((x - sp.Rational(1, 3)) ** 2, [x])
    c = prove_positive(f, {"x": (0, 1)}, max_boxes=2000)
    assert c.verdict is not True


def test_budget_exhaustion_reports_none():
    f = ArbFunction.from_sympy(x**2 + sp.Rational(1, 10**12), [x])
    c = prove_positive(f, {"x": (-1, 1)}, max_boxes=5, derivative=False, monotone=False)
    assert c.verdict is None and "budget" in c.reason


def test_mirror_domain_contains_the_table_image():
    dom = mirror_domain()
    assert dom["proven"]
    assert dom["parabolic"]["psi"] == ("-99/100", "-4/5")
    xi_lo, _ = map(Fraction, dom["hyperbolic"]["xi"])
    assert 0 < xi_lo < Fraction(1, 10)


def test_lemma3_small_box_certifies_full_and_factor():
    F = lemma3_functions()
    assert F["residual"] == 0
    box = {"r": (0, "1/4"), "xi": ("1/2", 1), "psi": ("1/10", "1/2"), "z0": ("-1", "-1/2")}
    assert prove_positive(F["full"], box).verdict is True
    assert prove_positive(F["core"], {k: box[k] for k in ("r", "xi", "z0")}).verdict is True
    # the parabolic family (psi < 0 but xi + psi > 0)
    para = {"r": (0, "1/2"), "xi": (1, 1), "psi": ("-99/100", "-4/5"), "z0": ("-1", "-1/2")}
    assert prove_positive(F["full"], para).verdict is True


def test_lemma3_wrong_box_with_negative_xi_plus_psi_fails():
    F = lemma3_functions()
    box = {"r": (0, 10), "xi": ("49/1000", 1), "psi": ("-99/100", "99/100"), "z0": ("-5/2", "-11/100")}
    c = prove_positive(F["full"], box)
    assert c.verdict is False
    w = {k: sp.Rational(v) for k, v in c.witness.items()}
    assert w["xi"] + w["psi"] < 0
    exact = F["dg"].subs({sp.Symbol(k, real=True): v for k, v in w.items()})
    assert sp.nsimplify(exact) <= 0


def test_observation_6_2_certificate_defaults():
    oc = observation_6_2_certificate(DEFAULTS)
    assert oc["proven"] and oc["certificate"]["verdict"] is True
    assert Fraction(oc["phi_hi"]) > Fraction(5044, 10000)        # above phi_TS = 0.50444...
    assert oc["junction"] == ["53/100", "24/25"]


def test_observation_6_2_sub_box_and_a_false_extension():
    from derivations.printed import quartic_A2
    from derivations.symbols import b, l, phi, r, rho_v
    pp, rr = sp.symbols("phi r", real=True)
    F = sp.expand(quartic_A2().subs({l: 1, b: sp.Rational(3, 4), rho_v: sp.Rational(3, 5)}).subs({phi: pp, r: rr}))
    f = ArbFunction.from_sympy(-F, [pp, rr])
    assert prove_positive(f, {"phi": ("1/10", "1/5"), "r": ("1/2", 1)}).verdict is True
    # past l the quartic has roots: on r in [0, 2] at phi = 1/2 the claim F < 0 must fail
    c = prove_positive(f, {"phi": ("1/2", "1/2"), "r": (0, 2)})
    assert c.verdict is False


def test_observation_6_2_other_parameters():
    p = GameParameters(l=1.0, b=0.5, Vp_max=1.0, Ve_max=0.4, Ve=0.2, q1=(2.0, 2.0))
    oc = observation_6_2_certificate(p)
    assert oc["proven"], oc


def test_observation_6_2_sos_is_exact():
    so = observation_6_2_sos(DEFAULTS)
    assert so["proven"] and so["identity_residual"] == "0" and so["t"] == "53/96" and so["cartesian_form_equals_A2"]
    assert Fraction(so["gram_s0_min_pivot"]) > 0


def test_ldl_detects_indefinite():
    assert all(p > 0 for p in _ldl_pivots([[Fraction(2), Fraction(1)], [Fraction(1), Fraction(2)]]))
    assert not all(p > 0 for p in _ldl_pivots([[Fraction(1), Fraction(2)], [Fraction(2), Fraction(1)]]))

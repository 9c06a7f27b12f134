"""The Arb branch-and-bound of ``verify.paper.certify``: it proves true inequalities and cannot be fooled by false ones."""
import ast
from fractions import Fraction

import pytest

import sympy as sp
from flint import arb

from verify.paper.certify import lemma3_functions, mirror_domain, observation_6_2_certificate, observation_6_2_sos
from verify.prover import (ArbFunction, CertificateError, _ipow, _isqrt, _ldl_pivots, dyadic_above, interval,
                           prove_positive, sos_certificate)
from verify.paper.params import DEFAULTS, GameParameters
from verify.core.io import ROOT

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


# ----- the package's structure and its guards --------------------------------------------------------
#: every module that holds proof steps: the general prover and the paper's certificates
CERTIFY_DIRS = (ROOT / "verify" / "prover", ROOT / "verify" / "paper" / "certify")


def test_general_prover_imports_nothing_paper_specific():
    """The prover's modules import the standard library, SymPy, python-flint, cvxpy, NumPy and the two neutral floors
    only (``tests/test_imports.py`` imports them with the paper unimportable)."""
    allowed = {"__future__", "heapq", "itertools", "time", "dataclasses", "fractions", "typing", "sympy", "flint",
               "cvxpy", "numpy", "verify.core", "verify.prover"}
    for path in sorted((ROOT / "verify" / "prover").glob("*.py")):
        for node in ast.walk(ast.parse(path.read_text())):
            names = [node.module or ""] if isinstance(node, ast.ImportFrom) else \
                [a.name for a in node.names] if isinstance(node, ast.Import) else []
            for n in names:
                assert n.split(".")[0] in allowed or ".".join(n.split(".")[:2]) in allowed, (path.name, n)


def test_no_assert_guards_a_proof_step():
    """``python -O`` strips asserts: a proof step must be guarded by an explicit check."""
    for f in sorted(p for d in CERTIFY_DIRS for p in d.glob("*.py")):
        found = [n.lineno for n in ast.walk(ast.parse(f.read_text())) if isinstance(n, ast.Assert)]
        assert not found, f"{f.name}: assert on lines {found}"


def _upper_exact(x: arb) -> Fraction:
    man, exp = (int(v) for v in x.upper().man_exp())
    return Fraction(man) * Fraction(2) ** exp


@pytest.mark.parametrize("x", [arb(7) / 3, -arb(7) / 3, arb(0), arb(2) ** -25, arb(1) / 3 + arb(0, "1e-9"),
                               # magnitudes where int(float(upper) * 2**bits) + 1 (the former formula) is not above x
                               arb(10**12) + arb(2) ** -40, arb(10**15) / 3, arb(2) ** 60 + arb(2) ** -30])
def test_dyadic_above_is_exactly_above_the_ball(x):
    for bits in (0, 20, 30):
        q = Fraction(int(dyadic_above(x, bits).p), int(dyadic_above(x, bits).q))
        up = _upper_exact(x)
        assert q > up and q - up <= Fraction(1, 2**bits) and (q * 2**bits).denominator == 1


@pytest.mark.parametrize("x", [arb.nan(), arb(0, float("inf")), arb("inf") / arb("inf")])
def test_dyadic_above_rejects_a_non_finite_enclosure(x):
    with pytest.raises(CertificateError, match="non-finite"):
        dyadic_above(x, 20)


def test_observation_6_2_fails_honestly_without_a_bound_above_phi_ts(monkeypatch):
    """The guarded step (a rational bound above phi_TS) under a non-finite enclosure: not proven, with the reason."""
    import verify.paper.certify.paper as paper
    monkeypatch.setattr(paper, "enclosure", lambda *e: tuple(arb("inf") for _ in e))   # atan(inf / inf) is nan
    oc = observation_6_2_certificate(DEFAULTS)
    assert oc["proven"] is False and "no rigorous bound above phi_TS" in oc["reason"] and "certificate" not in oc


def test_observation_6_2_sos_fails_honestly_without_a_bound_above_tan_phi_ts(monkeypatch):
    import verify.paper.certify.paper as paper
    monkeypatch.setattr(paper, "enclosure", lambda *e: tuple(arb.nan() for _ in e))
    p = GameParameters(l=1.0, b=0.5, Vp_max=1.0, Ve_max=0.4, Ve=0.2, q1=(2.0, 2.0))   # tan(phi_TS) irrational
    so = observation_6_2_sos(p)
    assert so["proven"] is False and "no rigorous bound above tan(phi_TS)" in so["reason"]


def test_sos_certificate_validates_a_true_bound_and_not_a_false_one():
    disc = [1 - x**2 - y**2]
    ok = sos_certificate(2 - x**2 - y**2, disc, [x, y], [sp.Integer(1), x, y], [sp.Integer(1)])
    assert ok["validated"] and ok["identity_residual"] == "0" and Fraction(ok["gram_s0_min_pivot"]) > 0
    bad = sos_certificate(x**2 + y**2 - sp.Rational(1, 2), disc, [x, y], [sp.Integer(1), x, y], [sp.Integer(1)])
    assert bad["validated"] is False and bad["reason"]    # negative at the origin: no certificate can exist
    with pytest.raises(ValueError, match="monomials"):
        sos_certificate(2 - x**2, disc, [x, y], [1 + x], [sp.Integer(1)])

"""Exact real-root counting and isolation (verify.prover.roots) against SymPy's exact ``real_roots``."""
from __future__ import annotations

import random

import pytest
import sympy as sp
from flint import fmpq, fmpq_poly

from verify.prover.roots import count_real_roots, isolate_real_roots, refine_root, sturm_sequence

X = sp.Symbol("x")


def _rat(rng: random.Random, den: int = 6, num: int = 12) -> sp.Rational:
    return sp.Rational(rng.randint(-num, num), rng.randint(1, den))


def _quartics(n: int = 200, seed: int = 20261213):
    """Seeded rational quartics: random coefficients, products of rational linear factors (some repeated), and
    quadratic times linear factors; each with a rational point that is a root (for end-point tests) when it has one."""
    rng = random.Random(seed)
    out = []
    for i in range(n):
        kind = i % 4
        if kind == 0:                       # dense random coefficients
            c = [_rat(rng) for _ in range(4)] + [sp.Rational(rng.choice([-1, 1]) * rng.randint(1, 5), rng.randint(1, 3))]
            poly, known = sp.Poly(sum(ci * X**k for k, ci in enumerate(c)), X), []
        elif kind == 1:                     # four rational roots, with repeats
            rs = [_rat(rng) for _ in range(rng.randint(1, 4))]
            rs = (rs * 4)[:4]
            rng.shuffle(rs)
            poly, known = sp.Poly(_rat(rng, 3, 4) or 1, X) * sp.Poly(sp.prod([X - r for r in rs]), X), rs
        elif kind == 2:                     # a double rational root times a random quadratic
            r = _rat(rng)
            q = X**2 + _rat(rng) * X + _rat(rng)
            poly, known = sp.Poly((X - r) ** 2 * q, X), [r]
        else:                               # two rational roots times an irreducible or split quadratic
            r1, r2 = _rat(rng), _rat(rng)
            q = X**2 - sp.Rational(rng.randint(0, 20), rng.randint(1, 4))
            poly, known = sp.Poly((X - r1) * (X - r2) * q, X), [r1, r2]
        if poly.degree() == 4:
            out.append((poly, known))
    return out


def _distinct_real(poly: sp.Poly) -> list:
    roots = sorted(set(sp.real_roots(poly)), key=lambda v: sp.N(v, 50))
    return roots


def _inside(v, lo, hi, closed) -> bool:
    lo_ok = lo is None or (v >= lo if closed[0] else v > lo)
    hi_ok = hi is None or (v <= hi if closed[1] else v < hi)
    return bool(lo_ok and hi_ok)


CASES = _quartics()


def test_enough_cases():
    assert len(CASES) >= 190
    assert sum(1 for p, _ in CASES if sp.gcd(p, p.diff(X)).degree() > 0) >= 40     # repeated roots are exercised


@pytest.mark.parametrize("k", range(0, len(CASES), 1))
def test_counts_and_isolation_agree_with_sympy(k):
    poly, known = CASES[k]
    rng = random.Random(k)
    roots = _distinct_real(poly)
    coeffs = [sp.Rational(c) for c in reversed(poly.all_coeffs())]
    # whole line, distinct and with multiplicity
    assert count_real_roots(coeffs) == len(roots)
    assert count_real_roots(coeffs, multiplicity=True) == len(sp.real_roots(poly))
    # intervals: random ends, half-infinite ones, and ends at rational roots (all four closedness kinds)
    ends = [(_rat(rng), _rat(rng)) for _ in range(3)] + [(None, _rat(rng)), (_rat(rng), None)]
    if known:
        r = rng.choice(known)
        ends += [(r, r + 1), (r - 1, r), (r, r), (min(known), max(known))]
    for lo, hi in ends:
        if lo is not None and hi is not None and lo > hi:
            lo, hi = hi, lo
        for closed in ((True, True), (False, False), (True, False), (False, True)):
            want = sum(1 for v in roots if _inside(v, lo, hi, closed))
            assert count_real_roots(coeffs, lo, hi, closed) == want, (poly, lo, hi, closed)
    # isolating intervals: disjoint, sorted, one root each, and every root in one of them
    ivs = isolate_real_roots(coeffs)
    assert len(ivs) == len(roots)
    for (a, b), v in zip(ivs, roots):
        a_, b_ = sp.Rational(int(a.p), int(a.q)), sp.Rational(int(b.p), int(b.q))
        assert a_ <= v <= b_
        assert sum(1 for w in roots if a_ <= w <= b_) == 1
    for (_, b1), (a2, _) in zip(ivs, ivs[1:]):
        assert b1 < a2


def test_sturm_chain_of_a_repeated_root_is_the_squarefree_one():
    x = fmpq_poly([0, 1])
    p = (x - 1) ** 3 * (x + 2) ** 2
    chain = sturm_sequence(p)
    assert chain[0].degree() == 2                        # (x - 1)(x + 2), up to a constant
    assert count_real_roots(p) == 2 and count_real_roots(p, multiplicity=True) == 5
    assert count_real_roots(p, 1, 1) == 1 and count_real_roots(p, 1, 1, closed=(True, False)) == 0


def test_refine_keeps_the_root_and_rejects_a_non_isolating_interval():
    p = [-2, 0, 1]                                        # x^2 - 2
    a, b = refine_root(p, (1, 2), width=fmpq(1, 2**30))
    assert b - a <= fmpq(1, 2**30) and a * a < 2 < b * b
    with pytest.raises(ValueError):
        refine_root(p, (-2, 2))                           # both roots inside
    (lo, hi), = isolate_real_roots(p, 0, None)           # the positive root only
    assert 0 <= lo and lo * lo < 2 < hi * hi
    assert isolate_real_roots([0, 1], 0, 0) == [(fmpq(0), fmpq(0))]

"""Exact real-root counting and isolation for polynomials with rational coefficients (python-flint).

Nothing here knows the paper. Polynomials are ``flint.fmpq_poly`` (exact rationals); every
count is an exact Sturm count, so there is no rounding anywhere:

* :func:`sturm_sequence`: the Sturm chain of the square-free part ``p / gcd(p, p')``;
* :func:`count_real_roots`: the number of distinct real roots in an interval (open, closed or
  half-open, end points rational or infinite), or counted with multiplicity;
* :func:`isolate_real_roots`: disjoint closed rational intervals, one distinct real root each
  (a degenerate interval ``(q, q)`` is an exact rational root);
* :func:`refine_root`: shrink an isolating interval by exact bisection.

Sturm's theorem (for a square-free ``q`` with chain ``q_0 = q, q_1 = q', q_{k+1} = -rem(q_{k-1}, q_k)``):
with ``V(a)`` the number of sign changes of ``q_0(a), q_1(a), ...`` (zeros dropped), the number of
distinct roots in ``(a, b]`` is ``V(a) - V(b)``, also when ``a`` or ``b`` is a root (at a root of
``q``, ``q`` and ``q'`` have the same sign just to the right, opposite signs just to the left;
consecutive chain members have no common zero). The other interval kinds follow by adding or
removing the end points where ``q`` vanishes, checked exactly.
"""
from __future__ import annotations

from typing import Iterable, Sequence

from flint import fmpq, fmpq_poly, fmpz_poly

from verify.prover.arb import NegativeControlError, Number, to_fmpq

__all__ = ["as_fmpq_poly", "squarefree_part", "sturm_sequence", "sign_changes", "count_real_roots", "root_count_control",
           "isolate_real_roots", "refine_root", "cauchy_bound"]

Coeffs = fmpq_poly | fmpz_poly | Sequence[Number]


def as_fmpq_poly(coeffs: Coeffs) -> fmpq_poly:
    """An exact ``fmpq_poly`` from an ``fmpq_poly``/``fmpz_poly``, a SymPy ``Poly`` or coefficients.

    Parameters
    ----------
    coeffs : fmpq_poly, fmpz_poly, sympy.Poly or sequence
        A sequence is read in ascending degree, constant term first (the ``fmpq_poly`` convention);
        its entries go through :func:`verify.prover.arb.to_fmpq` (floats at their shortest decimal).

    Returns
    -------
    fmpq_poly
    """
    if isinstance(coeffs, fmpq_poly):
        return coeffs
    if isinstance(coeffs, fmpz_poly):
        return fmpq_poly(coeffs)
    if hasattr(coeffs, "all_coeffs") and hasattr(coeffs, "degree"):          # sympy.Poly: descending
        return fmpq_poly([to_fmpq(c) for c in reversed(coeffs.all_coeffs())])
    return fmpq_poly([to_fmpq(c) for c in coeffs])


def squarefree_part(p: fmpq_poly) -> fmpq_poly:
    """``p / gcd(p, p')``: the same distinct roots, each simple."""
    if p.degree() <= 0:
        return p
    g = p.gcd(p.derivative())
    q, rem = divmod(p, g)
    if not rem.is_zero():
        raise ArithmeticError(f"gcd(p, p') = {g} does not divide p exactly")
    return q


def sturm_sequence(coeffs: Coeffs) -> list[fmpq_poly]:
    """The Sturm chain of the square-free part of ``p`` (exact rationals).

    Parameters
    ----------
    coeffs : polynomial or coefficients
        See :func:`as_fmpq_poly`.

    Returns
    -------
    list of fmpq_poly
        ``q_0 = q, q_1 = q', q_{k+1} = -rem(q_{k-1}, q_k)`` down to a non-zero constant (``q`` square-free).
    """
    p = as_fmpq_poly(coeffs)
    if p.is_zero():
        raise ValueError("the zero polynomial has no Sturm sequence")
    q = squarefree_part(p)
    chain = [q]
    if q.degree() <= 0:
        return chain
    chain.append(q.derivative())
    while chain[-1].degree() > 0:
        _, r = divmod(chain[-2], chain[-1])
        if r.is_zero():        # cannot happen for a square-free q (the gcd is a constant)
            break
        chain.append(-r)
    return chain


def _sign(v) -> int:
    return (v > 0) - (v < 0)


def _sign_at_infinity(p: fmpq_poly, positive: bool) -> int:
    lc = _sign(p.coeffs()[-1]) if p.degree() >= 0 else 0
    return lc if positive or p.degree() % 2 == 0 else -lc


def sign_changes(chain: Iterable[fmpq_poly], x: Number | None, positive_infinity: bool = True) -> int:
    """Sign changes of the chain at ``x`` (zeros dropped); ``x = None`` is ``+oo`` or ``-oo``.

    Parameters
    ----------
    chain : iterable of fmpq_poly
        A Sturm chain.
    x : rational or None
        The point (exact), or an infinite end.
    positive_infinity : bool
        Which infinity ``None`` means.

    Returns
    -------
    int
    """
    if x is None:
        signs = [_sign_at_infinity(c, positive_infinity) for c in chain]
    else:
        xq = to_fmpq(x)
        signs = [_sign(c(xq)) for c in chain]
    signs = [v for v in signs if v]
    return sum(1 for a, b in zip(signs, signs[1:]) if a != b)


def count_real_roots(coeffs: Coeffs, lo: Number | None = None, hi: Number | None = None,
                     closed: tuple[bool, bool] = (True, True), multiplicity: bool = False) -> int:
    """The exact number of real roots of ``p`` in an interval with rational or infinite end points.

    Parameters
    ----------
    coeffs : polynomial or coefficients
        ``p``, with rational coefficients (see :func:`as_fmpq_poly`); not the zero polynomial.
    lo, hi : rational or None
        The end points (exact; floats at their shortest decimal); ``None`` is ``-oo`` / ``+oo``.
    closed : (bool, bool)
        Whether ``lo`` and ``hi`` belong to the interval (ignored at an infinite end).
    multiplicity : bool
        Count each root with its multiplicity (from the exact square-free factorization) instead of
        the distinct roots.

    Returns
    -------
    int
        ``0`` when the interval is empty.
    """
    if _CONTROL is None and not _IN_CONTROL:
        root_count_control()
    p = as_fmpq_poly(coeffs)
    if p.is_zero():
        raise ValueError("the zero polynomial has infinitely many roots")
    lo_q = None if lo is None else to_fmpq(lo)
    hi_q = None if hi is None else to_fmpq(hi)
    if lo_q is not None and hi_q is not None:
        if lo_q > hi_q or (lo_q == hi_q and not (closed[0] and closed[1])):
            return 0
    if multiplicity:
        _, factors = p.factor_squarefree()
        return sum(e * count_real_roots(f, lo, hi, closed) for f, e in factors)
    if p.degree() == 0:
        return 0
    chain = sturm_sequence(p)
    q = chain[0]
    va = sign_changes(chain, lo_q, positive_infinity=False)
    vb = sign_changes(chain, hi_q, positive_infinity=True)
    n = va - vb                                       # roots in (lo, hi]
    if hi_q is not None and not closed[1] and q(hi_q) == 0:
        n -= 1
    if lo_q is not None and closed[0] and q(lo_q) == 0:
        n += 1
    return n


def cauchy_bound(p: fmpq_poly) -> fmpq:
    """A rational ``B`` with every complex root of ``p`` in ``|z| < B``: ``1 + max |a_i / a_n|``."""
    c = p.coeffs()
    lead = c[-1]
    return 1 + max((abs(a / lead) for a in c[:-1]), default=fmpq(0))


def isolate_real_roots(coeffs: Coeffs, lo: Number | None = None, hi: Number | None = None) -> list[tuple[fmpq, fmpq]]:
    """Disjoint closed rational intervals, each containing exactly one distinct real root of ``p``.

    Exact bisection with Sturm counts on open pieces; an end or bisection point that is a root is returned
    as the degenerate interval ``(q, q)``. Every non-degenerate interval ``[a, b]`` has ``p(a) != 0``,
    ``p(b) != 0`` and exactly one root in it, and no two intervals meet (touching ends are separated by
    further bisection).

    Parameters
    ----------
    coeffs : polynomial or coefficients
        ``p`` (see :func:`as_fmpq_poly`); not the zero polynomial.
    lo, hi : rational or None
        Isolate only the roots in the closed interval ``[lo, hi]`` (default: all real roots).

    Returns
    -------
    list of (fmpq, fmpq)
        Sorted increasingly, one interval per distinct root.
    """
    if _CONTROL is None and not _IN_CONTROL:   # the counts' control first: a broken Sturm chain can loop here
        root_count_control()
    p = as_fmpq_poly(coeffs)
    if p.is_zero():
        raise ValueError("the zero polynomial has infinitely many roots")
    if p.degree() <= 0:
        return []
    chain = sturm_sequence(p)
    q = chain[0]
    B = cauchy_bound(q)
    a0 = -B if lo is None else max(to_fmpq(lo), -B)
    b0 = B if hi is None else min(to_fmpq(hi), B)
    if a0 > b0:
        return []
    out: list[tuple[fmpq, fmpq]] = []
    for e in ((a0,) if a0 == b0 else (a0, b0)):
        if q(e) == 0:
            out.append((e, e))
    if a0 == b0:
        return out

    def open_count(a, b):                             # distinct roots in the open (a, b)
        return sign_changes(chain, a) - sign_changes(chain, b) - (q(b) == 0)

    stack = [(a0, b0, open_count(a0, b0))]
    while stack:
        a, b, n = stack.pop()
        if n == 0:
            continue
        if n == 1 and q(a) != 0 and q(b) != 0:
            out.append((a, b))
            continue
        m = (a + b) / 2
        at_m = q(m) == 0
        if at_m:
            out.append((m, m))
        n1 = open_count(a, m)
        stack.append((a, m, n1))
        stack.append((m, b, n - n1 - at_m))
    out.sort(key=lambda iv: (iv[0], iv[1]))
    # separate touching ends (a shared end point is not a root, so bisection pulls the two apart)
    out = [refine_root(q, iv) if iv[0] != iv[1] else iv for iv in out]
    for i in range(len(out) - 1):
        while out[i][1] >= out[i + 1][0]:
            if out[i][0] == out[i][1] and out[i + 1][0] == out[i + 1][1]:   # two exact roots are distinct
                raise AssertionError(f"isolating intervals {out[i]} and {out[i + 1]} coincide")
            if out[i][0] != out[i][1]:
                out[i] = refine_root(q, out[i], width=(out[i][1] - out[i][0]) / 2)
            if out[i][1] >= out[i + 1][0] and out[i + 1][0] != out[i + 1][1]:
                out[i + 1] = refine_root(q, out[i + 1], width=(out[i + 1][1] - out[i + 1][0]) / 2)
    return out


def refine_root(coeffs: Coeffs, interval: tuple[Number, Number], width: Number | None = None) -> tuple[fmpq, fmpq]:
    """Shrink an isolating interval of a root of ``p`` by exact bisection (sign changes of the square-free part).

    Parameters
    ----------
    coeffs : polynomial or coefficients
        ``p``.
    interval : (a, b)
        Rationals with exactly one distinct root of ``p`` in ``[a, b]`` and ``p(a) p(b) != 0``, or ``a == b``.
    width : rational, optional
        Bisect until ``b - a <= width`` (default: leave the width, only check the interval).

    Returns
    -------
    (fmpq, fmpq)
        A sub-interval with the same properties (degenerate if a bisection point is the root).

    Raises
    ------
    ValueError
        If the square-free part does not change sign exactly once over the interval (not isolating).
    """
    p = as_fmpq_poly(coeffs)
    q = squarefree_part(p)
    a, b = (to_fmpq(v) for v in interval)
    if a == b:
        if q(a) != 0:
            raise ValueError(f"{a} is not a root")
        return a, b
    if count_real_roots(q, a, b) != 1 or q(a) == 0 or q(b) == 0:
        raise ValueError(f"[{a}, {b}] does not isolate one root with non-zero end values")
    sa = _sign(q(a))
    w = None if width is None else to_fmpq(width)
    while w is not None and b - a > w:
        m = (a + b) / 2
        sm = _sign(q(m))
        if sm == 0:
            return m, m
        if sm == sa:
            a = m
        else:
            b = m
    return a, b


_CONTROL: dict | None = None
_IN_CONTROL = False


def root_count_control() -> dict:
    """The negative and positive controls of the exact root counts (issue 15), once per process (memoized).

    Polynomials whose counts are known exactly: roots on the end points of closed and open intervals, a double root
    counted once and with its multiplicity, a pair of roots ``2^-30`` apart, a polynomial with no real root, and
    ``x^2 - 2`` (an irrational root). A count that differs raises
    :class:`~verify.prover.arb.NegativeControlError`. Returns ``{"cases", "passed": True}``.
    """
    global _CONTROL, _IN_CONTROL
    if _CONTROL is None:
        _IN_CONTROL = True
        e = fmpq(1, 2 ** 30)
        cubic = [-6, 11, -6, 1]                       # (x - 1)(x - 2)(x - 3)
        try:
            cases = _control_cases(cubic, e)
        finally:
            _IN_CONTROL = False
        wrong = [f"{name}: {got} (expected {want})" for name, got, want in cases if got != want]
        if wrong:
            raise NegativeControlError("the exact root count's control failed: " + "; ".join(wrong))
        _CONTROL = {"cases": [name for name, _, _ in cases], "passed": True}
    return dict(_CONTROL)


def _control_cases(cubic, e) -> list:
    """The cases of :func:`root_count_control`: ``(name, count, the known count)``."""
    return [
        ("(x-1)(x-2)(x-3) on [1, 3]", count_real_roots(cubic, 1, 3), 3),
        ("(x-1)(x-2)(x-3) on (1, 3)", count_real_roots(cubic, 1, 3, closed=(False, False)), 1),
        ("(x-1)(x-2)(x-3) on (0, oo)", count_real_roots(cubic, 0, None, closed=(False, False)), 3),
        ("x^2 + 1 on R", count_real_roots([1, 0, 1]), 0),
        ("(x-1)^2 (x+1) on R, distinct", count_real_roots([1, -1, -1, 1]), 2),
        ("(x-1)^2 (x+1) on R, with multiplicity", count_real_roots([1, -1, -1, 1], multiplicity=True), 3),
        ("x^2 - 2 on (0, 2)", count_real_roots([-2, 0, 1], 0, 2, closed=(False, False)), 1),
        ("(x-1)(x-1-2^-30) on (0, 2)", count_real_roots(fmpq_poly([1, -1]) * fmpq_poly([-1 - e, 1]), 0, 2), 2),
    ]

"""The key inequality of the reply bound (:mod:`verify.paper.certify.reply`), machine-checked.

Along any motion of the differential-drive pursuer of Eq. (2) the potential ``g_X = D + k a`` falls no faster than
the cost rate ``|nu| + b |omega|``: :func:`potential_rate_identity` checks symbolically the rates ``dD/dt`` and
``da/dt`` the proof uses, and :func:`potential_inequality_certificate` proves by Arb branch-and-bound the six
inequalities ``1 + dg/dt / Vp >= 0`` at the vertices of the control polytope, on both smooth branches
(``D > b`` and ``D < b``).
"""
from __future__ import annotations

import time

import sympy as sp
from flint import arb, fmpq

from verify.prover.arb import Number, to_fmpq

__all__ = ["potential_inequality_certificate", "potential_rate_identity"]


def _sc(t: fmpq) -> tuple[fmpq, fmpq]:
    """``(sin a, cos a)`` at ``a = 2 atan t``, exactly."""
    return 2 * t / (1 + t * t), (1 - t * t) / (1 + t * t)


def _iv(lo, hi) -> arb:
    return arb.union(arb(lo), arb(hi)) if lo != hi else arb(lo)


def _vertex_inequalities():
    """The vertex inequalities of the rate of ``g`` (``1 + s coefficient >= 0``), on a box of ``(t, k)``,
    ``t = tan(a/2)`` in ``[0, 1]`` (``a`` in ``[0, pi/2]``): name -> (lower bound on a box, what it states).

    On ``a``-boxes ``sin`` increases and ``cos`` decreases, so their ranges are their end values (exact
    rationals at ``a = 2 atan t``). Where the natural bound cannot reach 0 (``B1``, ``B2`` vanish at an end
    with a nonzero slope of the other terms) the sign of ``dh/da = +-(1 + a) sin a`` (non-negative by the
    same ranges) reduces the box to its end, where the value is evaluated exactly.
    """
    def A1(t0, t1, k0, k1):     # D >= b, k = b/D: 1 - cos a + k sin a (nu = +-Vp, coefficient +1 side)
        s0, c0 = _sc(t0)
        return 1 - arb(c0) + arb(k0) * arb(s0)

    def A2(t0, t1, k0, k1):     # 1 + cos a - k sin a
        s1, c1 = _sc(t1)
        return 1 + arb(c1) - arb(k1) * arb(s1)

    def A3(t0, t1, k0, k1):     # rotation, omega = +-Vp/b: 1 - b/b
        return arb(0)

    def B1(t0, t1, k0, k1):     # D < b, k = D/b: 1 + sin a - (1 + a) cos a, increasing ((1 + a) sin a >= 0)
        s0, c0 = _sc(t0)
        slope = (1 + 2 * arb(t0).atan()) * arb(s0)   # lower end of (1 + a) sin a on the box
        if not slope >= 0:
            return arb.nan()
        return 1 + arb(s0) - (1 + 2 * arb(t0).atan()) * arb(c0)

    def B2(t0, t1, k0, k1):     # 1 - sin a + (1 + a) cos a, decreasing
        s0, _ = _sc(t0)
        if not (1 + 2 * arb(t0).atan()) * arb(s0) >= 0:
            return arb.nan()
        s1, c1 = _sc(t1)
        return 1 - arb(s1) + (1 + 2 * arb(t1).atan()) * arb(c1)

    def B3(t0, t1, k0, k1):     # rotation: 1 - D/b
        return 1 - arb(k1)

    return {"A1": (A1, "D >= b, nu = +-Vp: 1 - cos a + (b/D) sin a >= 0"),
            "A2": (A2, "D >= b, nu = +-Vp: 1 + cos a - (b/D) sin a >= 0"),
            "A3": (A3, "D >= b, omega = +-Vp/b: 1 - b/b >= 0"),
            "B1": (B1, "D < b, nu = +-Vp: 1 + sin a - (1 + a) cos a >= 0"),
            "B2": (B2, "D < b, nu = +-Vp: 1 - sin a + (1 + a) cos a >= 0"),
            "B3": (B3, "D < b, omega = +-Vp/b: 1 - D/b >= 0")}


def potential_inequality_certificate(max_boxes: int = 4000, shift: Number = 0) -> dict:
    """Prove the rate inequality ``dg/dt >= -(|nu| + b |omega|)`` of the potential at the control vertices, in Arb.

    Each of the six inequalities ``h >= 0`` (:func:`_vertex_inequalities`) is proven on ``(t, k)`` in
    ``[0, 1]^2`` (``a = 2 atan t`` in ``[0, pi/2]``; ``k = b/D`` for ``D >= b``, ``D/b`` for ``D < b``) by bisection
    until every box has a rigorous lower bound ``>= 0``; the tight ones (``A1``, ``B1`` at ``a = 0``, ``A2`` and
    ``B2`` at ``a = pi/2``) hold with equality on a face, so ``>= 0`` and not ``> 0`` is what is proven.

    Parameters
    ----------
    max_boxes : int
        Budget per inequality (exhausted: undecided).
    shift : number
        Prove ``h - shift >= 0`` instead (a positive shift makes the tight ones false: the test's control).

    Returns
    -------
    dict
        ``proven`` (all six), and per inequality ``verdict`` (``proven``/``refuted``/``undecided``), ``boxes``,
        ``statement``, ``witness`` (a box corner where ``h - shift < 0`` rigorously).
    """
    sh = to_fmpq(shift)
    t0 = time.perf_counter()
    out = {}
    for name, (h, text) in _vertex_inequalities().items():
        stack, boxes, verdict, wit = [(fmpq(0), fmpq(1), fmpq(0), fmpq(1))], 0, "proven", None
        while stack:
            box = stack.pop()
            boxes += 1
            if boxes > max_boxes:
                verdict = "undecided"
                break
            lb = h(*box) - sh
            if not lb.is_nan() and lb.lower() >= 0:
                continue
            # a rigorous counterexample at a corner (degenerate box: the bound is the value there)
            for tt in (box[0], box[1]):
                for kk in (box[2], box[3]):
                    v = h(tt, tt, kk, kk) - sh
                    if not v.is_nan() and v.upper() < 0:
                        verdict, wit = "refuted", {"t": str(tt), "k": str(kk), "value": v.str(10, radius=True)}
            if verdict == "refuted":
                break
            a0, a1, k0, k1 = box
            am, km = (a0 + a1) / 2, (k0 + k1) / 2
            stack += [(a0, am, k0, km), (am, a1, k0, km), (a0, am, km, k1), (am, a1, km, k1)]
        out[name] = {"statement": text, "verdict": verdict, "boxes": boxes, "witness": wit}
    return {"proven": all(v["verdict"] == "proven" for v in out.values()), "inequalities": out,
            "seconds": round(time.perf_counter() - t0, 4), "domain": {"t = tan(a/2)": ["0", "1"], "k": ["0", "1"]}}


def potential_rate_identity() -> bool:
    """SymPy: along ``P' = nu (cos theta, sin theta)``, ``theta' = omega`` the rates of ``D`` and ``a`` are as used.

    In each of the four sign patterns ``(s, sigma)`` of (``cos psi``, ``sin psi``), with ``a = atan(sigma cross /
    (s dot))`` (``dot``, ``cross`` the heading's scalar and cross products with ``X - P``),
    ``dD/dt = -s nu cos a`` and ``da/dt = s nu sin a / D - s sigma omega`` exactly (``cos a = s dot / D``,
    ``sin a = sigma cross / D``).

    Returns
    -------
    bool
        All eight identities simplify to zero.
    """
    px, py, th, X1, X2, nu, om = sp.symbols("p_x p_y theta X_1 X_2 nu omega", real=True)
    rx, ry = X1 - px, X2 - py
    dot = rx * sp.cos(th) + ry * sp.sin(th)
    cross = sp.cos(th) * ry - sp.sin(th) * rx
    D = sp.sqrt(rx**2 + ry**2)

    def rate(e):
        return sp.diff(e, px) * nu * sp.cos(th) + sp.diff(e, py) * nu * sp.sin(th) + sp.diff(e, th) * om
    ok = sp.simplify(rate(D) + nu * dot / D) == 0            # -s nu cos a = -nu dot / D for either s
    for s in (1, -1):
        for sg in (1, -1):
            a = sp.atan(sg * cross / (s * dot))
            sin_a, cos_a = sg * cross / D, s * dot / D
            ok &= sp.simplify(rate(a) - (s * nu * sin_a / D - s * sg * om)) == 0
            ok &= sp.simplify(s * cos_a - dot / D) == 0
    return bool(ok)

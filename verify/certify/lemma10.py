"""Rigorous certificates for Lemma 10 restricted to ``phi`` in ``(0, phi_TS)`` and for the sign test of Theorem 5.

* :func:`ts_segment_certificate`: on every segment from the origin to a TS point ``X(s)`` (Eq. (9),
  ``s`` in ``[s_c, S]``) the quartic ``F`` of Eq. (A.2) is negative, except at ``X(s)`` itself. Arb
  branch-and-bound (:func:`verify.certify.prover.prove_positive`) in the coordinates ``(s, t)`` of the
  point ``t X(s)``, after dividing out the factor ``t - 1`` that ``F(X(s)) = 0`` guarantees.
* :func:`sign_test_wedge`: the exact set of angles where ``F_phi`` has more than one positive root, from
  the discriminant of ``F`` along the ray ``x = m y`` (``m = tan phi``) and exact Sturm counts.

Both take the game parameters exactly (``params.exact()``: shortest decimals).
"""
from __future__ import annotations

import time

import sympy as sp
from flint import fmpq

from .prover import ArbFunction, CertificateError, dyadic_above, enclosure, prove_positive

__all__ = ["ts_segment_certificate", "sign_test_wedge"]


def _exact(params) -> dict:
    from derivations.symbols import Ve, Vp, b, l, rho_v
    ex = params.exact()
    num = {l: sp.Rational(str(ex["l"])), b: sp.Rational(str(ex["b"])), Vp: sp.Rational(str(ex["Vp_max"])),
           Ve: sp.Rational(str(ex["Ve_max"]))}
    num[rho_v] = num[Ve] / num[Vp]
    return num


def _cartesian_F(num: dict, x: sp.Symbol, y: sp.Symbol) -> sp.Expr:
    """``F = x^2((b+x)^2 + y^2) - (l(b+x) - b rho_v y)^2`` at ``num``: the Cartesian form of Eq. (A.2).

    (The ``lemma-10`` elimination derives it; :func:`ts_segment_certificate` re-checks it against the
    printed polar (A.2) exactly at the given parameters.)
    """
    from derivations.symbols import b, l, rho_v
    L, B_, RV = num[l], num[b], num[rho_v]
    return sp.expand(x**2 * ((B_ + x) ** 2 + y**2) - (L * (B_ + x) - B_ * RV * y) ** 2)


def _trig_zero(expr: sp.Expr, *angles: sp.Symbol) -> bool:
    """Whether a rational expression in ``sin``, ``cos``, ``tan`` of ``angles`` is identically 0, exactly.

    The half-angle substitution ``sin a = 2u/(1+u^2)``, ``cos a = (1-u^2)/(1+u^2)`` turns it into a
    rational function of the ``u``; it vanishes identically iff its cancelled numerator is 0 (the
    substitution covers every angle but ``a = pi``, and continuity covers that one).
    """
    sub = {}
    for a in angles:
        u = sp.Dummy("u")
        sub.update({sp.sin(a): 2 * u / (1 + u**2), sp.cos(a): (1 - u**2) / (1 + u**2), sp.tan(a): 2 * u / (1 - u**2)})
    return sp.cancel(sp.together(sp.sympify(expr).subs(sub))) == 0


def _below(a, bits: int) -> fmpq:
    """A dyadic rational rigorously below the ball ``a``."""
    return -dyadic_above(-a, bits)


def ts_segment_certificate(params, max_boxes: int = 100_000, s_range: tuple | None = None, quartic=None) -> dict:
    """Certify ``F(t X(s)) < 0`` for ``s`` in ``[s_c, S]`` and ``t`` in ``[0, 1)`` (Lemma 10 on ``[0, phi_TS]``).

    ``X(s) = (x(s), y(s))`` is the TS of Eq. (9) (``derivations.paths.transition_surface``) and ``F``
    the quartic of Eq. (A.2) in Cartesian form (proven identical to the printed polar form here, exactly).
    Since ``F(X(s)) = 0`` identically (checked exactly), ``F(t X(s)) = (t - 1) K(s, t)`` with ``K`` the
    synthetic quotient, a polynomial in ``t`` of degree 3. The proof is that ``K > 0`` on
    ``[s_c, S] x [0, 1]`` except at the corner ``(s_c, 1)`` (the TS end on the y-axis at ``y_c``, where
    ``F(r, 0) = -b^2 (l - rho_v r)^2`` has a double root, so ``K(s_c, 1) = 0``):

    * ``K(s_c, t) = b^2 l^2 (1 - t)`` exactly (``X(s_c) = (0, l / rho_v)``);
    * box A1 ``[s_lo, s_hi] x [0, 1/2]`` and box A2 ``[s_lo + delta, s_hi] x [1/2, 1]``: ``K > 0`` (Arb);
    * box B ``[s_lo, s_lo + delta] x [1/2, 1]``: ``dK/ds > 0`` (Arb), so there
      ``K(s, t) >= K(s_c, t) + m (s - s_c) > 0`` unless ``(s, t) = (s_c, 1)``;

    with dyadic ``s_lo <= s_c`` and ``s_hi >= S`` around their Arb enclosures. Consequences (for every
    ``phi`` in ``[0, phi_TS]``): the ray of angle ``phi`` meets the TS in exactly one point
    ``r_TS(phi)`` (the angle of ``X(s)`` runs continuously from 0 to ``phi_TS``, and a second TS point
    on the ray would be a zero of ``F`` inside the segment to the first), ``F_phi < 0`` on
    ``[0, r_TS(phi))``, so ``F(r, phi) > 0`` implies ``r > r_TS(phi)`` and ``min R_phi = r_TS(phi)``.

    Parameters
    ----------
    params : GameParameters
        The game (``l``, ``b``, ``Vp_max``, ``Ve_max``), taken exactly.
    max_boxes : int
        Budget of each branch-and-bound.
    s_range : (lo, hi), optional
        Prove ``K > 0`` on ``[lo, hi] x [0, 1]`` instead (no corner argument): other arcs of the curve of
        Eq. (9). For tests: on the arc near ``s = -pi`` that carries the extra roots of ``F_phi`` the
        proof must fail with a witness.
    quartic : callable, optional
        ``quartic(num, x, y) -> sympy expression`` replacing ``F`` (for tests: a misprinted quartic).

    Returns
    -------
    dict
        ``proven`` (bool), ``reason``, the three sub-proofs' certificates, the exact identities checked,
        the enclosures of ``s_c`` and ``S`` and the time.
    """
    from derivations.paths import transition_surface
    from derivations.printed import quartic_A2
    from derivations.quartic import polar
    from derivations.symbols import b, l, rho_v, x as xs, y as ys
    t0 = time.perf_counter()
    num = _exact(params)
    L, B_, RV = num[l], num[b], num[rho_v]
    s, t, x, y, T = sp.symbols("s t x y T", real=True)
    F = (quartic or _cartesian_F)(num, x, y)
    from derivations.symbols import phi as phi_sym
    same_as_A2 = _trig_zero(polar(F.subs({x: xs, y: ys}, simultaneous=True)) - quartic_A2().subs(num), phi_sym)
    TS = transition_surface()
    from derivations.symbols import s as s_sym
    X, Y = (sp.sympify(e).subs(num).subs(s_sym, s) for e in (TS.x, TS.y))
    P = sp.Poly(sp.expand(F.subs({x: T * x, y: T * y}, simultaneous=True)), T)
    c = P.all_coeffs()[::-1]                                     # c_0 .. c_4 as polynomials in x, y
    c += [sp.Integer(0)] * (5 - len(c))
    K_xy = sum(sum(c[k] for k in range(j + 1, 5)) * t**j for j in range(4))   # (t - 1) K = P(t) - P(1)
    K = K_xy.subs({x: X, y: Y}, simultaneous=True)
    on_curve = _trig_zero(F.subs({x: X, y: Y}, simultaneous=True), s)   # P(1) = F(X(s)) = 0
    out = {"params_exact": {str(k): str(v) for k, v in num.items()}, "quartic_equals_A2": bool(same_as_A2),
           "F_vanishes_on_Eq9": bool(on_curve), "K": "F(t X(s)) = (t - 1) K(s, t), K of degree 3 in t"}
    if not on_curve:
        out.update(proven=False, reason="F(X(s)) is not identically 0: the factor t - 1 does not divide F(t X(s))",
                   seconds=time.perf_counter() - t0)
        return out
    Kf = ArbFunction.from_sympy(K, [s, t])
    if s_range is not None:
        c1 = prove_positive(Kf, {"s": s_range, "t": (0, 1)}, max_boxes=max_boxes)
        out.update(proven=bool(c1.verdict is True and same_as_A2), proofs={"K>0": c1.to_evidence()},
                   reason=c1.reason, statement=f"K > 0 on s in [{s_range[0]}, {s_range[1]}], t in [0, 1]",
                   seconds=time.perf_counter() - t0)
        return out
    sc, S = sp.atan(RV * B_ / L), sp.acos(RV)
    sca, Sa = enclosure(sc, S)
    if not sca < Sa:
        out.update(proven=False, reason="s_c >= S: the barrier closes, there is no TS arc", seconds=time.perf_counter() - t0)
        return out
    try:
        s_lo, s_hi = _below(sca, 40), dyadic_above(Sa, 40)
    except CertificateError as exc:
        out.update(proven=False, reason=f"no rigorous bounds on s_c, S: {exc}", seconds=time.perf_counter() - t0)
        return out
    corner_exact = sp.simplify(sp.expand_trig(K.subs(s, sc)) - B_**2 * L**2 * (1 - t)) == 0   # sin, cos of atan: radicals
    y_pos = prove_positive(ArbFunction.from_sympy(Y, [s]), {"s": (s_lo, s_hi)}, max_boxes=max_boxes)
    half = fmpq(1, 2)
    k = 4
    while fmpq(1, 2**k) > (s_hi - s_lo) / 8:      # delta: the largest power of 1/2 below a eighth of the arc
        k += 1
    delta = fmpq(1, 2**k)
    proofs = {
        "A1: K > 0 on [s_lo, s_hi] x [0, 1/2]": prove_positive(Kf, {"s": (s_lo, s_hi), "t": (0, half)}, max_boxes=max_boxes),
        "A2: K > 0 on [s_lo + delta, s_hi] x [1/2, 1]": prove_positive(Kf, {"s": (s_lo + delta, s_hi), "t": (half, 1)},
                                                                       max_boxes=max_boxes),
        "B: dK/ds > 0 on [s_lo, s_lo + delta] x [1/2, 1]": prove_positive(ArbFunction.from_sympy(sp.diff(K, s), [s, t]),
                                                                          {"s": (s_lo, s_lo + delta), "t": (half, 1)},
                                                                          max_boxes=max_boxes),
        "y(s) > 0 on [s_lo, s_hi] (the TS stays in the open upper half plane)": y_pos,
    }
    ok = all(cc.verdict is True for cc in proofs.values()) and corner_exact and same_as_A2
    bad = [k for k, cc in proofs.items() if cc.verdict is not True]
    reason = ("all sub-proofs hold" if ok else
              "; ".join([f"{k}: {proofs[k].reason}" + (f" (witness {proofs[k].witness}, value {proofs[k].witness_value})"
                                                      if proofs[k].witness else "") for k in bad]
                        + ([] if corner_exact else ["K(s_c, t) = b^2 l^2 (1 - t) not proven"])
                        + ([] if same_as_A2 else ["the Cartesian quartic is not (A.2)"])))
    out.update(proven=bool(ok), reason=reason, corner_identity=bool(corner_exact),
               s_c=sca.str(15, radius=True), S=Sa.str(15, radius=True), s_lo=str(s_lo), s_hi=str(s_hi), delta=str(delta),
               proofs={k: cc.to_evidence() for k, cc in proofs.items()},
               boxes=sum(cc.boxes for cc in proofs.values()),
               witness=next((proofs[k].witness for k in bad if proofs[k].witness), None),
               statement=("F(t X(s)) < 0 for s in [s_c, S], t in [0, 1): for every phi in [0, phi_TS] F_phi < 0 on "
                          "[0, r_TS(phi)), so F > 0 implies r > r_TS(phi) and min R_phi = r_TS(phi)") if ok else "not proven",
               seconds=time.perf_counter() - t0)
    return out


def sign_test_wedge(params) -> dict:
    """The angles ``phi`` in ``(0, phi_TS)`` where ``F_phi`` has more than one positive root, exactly.

    On the ray ``x = m y`` (``m = tan phi > 0``, ``y = r cos phi > 0``), ``F(m y, y)`` is a quartic in
    ``y`` with leading coefficient ``m^2 (1 + m^2) > 0`` and constant term ``-l^2 b^2 != 0``, so its
    number of positive roots changes only at the real roots of its discriminant in ``m``. Between
    consecutive roots the count is constant and is counted exactly (Sturm, at a rational point). The
    result is the list of sub-intervals of ``(0, tan phi_TS)`` with their counts and ``tan phi*``, the
    supremum of the ``m`` with more than one positive root (``None`` if there is none).

    Parameters
    ----------
    params : GameParameters
        The game, taken exactly.

    Returns
    -------
    dict
        ``discriminant_factor`` (the factor whose roots matter, as a string), ``intervals``
        (``[m_lo, m_hi, count]`` with ``m`` as 30-digit strings), ``tan_phi_star`` / ``phi_star``
        (exact root as a string and its float), ``tan_phi_TS``.
    """
    from derivations.paths import barrier
    t0 = time.perf_counter()
    num = _exact(params)
    m, y, x = sp.symbols("m y x", real=True)
    F = _cartesian_F(num, x, y)
    Q = sp.Poly(sp.expand(F.subs(x, m * y)), y)
    D = sp.factor_list(sp.discriminant(Q.as_expr(), y), m)[1]
    xe, ye = (sp.sympify(e).subs(num) for e in barrier().end)
    tan_ts = sp.radsimp(xe / ye)
    # the roots of the discriminant's factors in (0, tan phi_TS), exactly (CRootOf), sorted
    roots = sorted({rt for f, _ in D if sp.Poly(f, m).degree() > 0 for rt in sp.Poly(f, m).real_roots()
                    if rt > 0 and sp.N(rt - tan_ts, 50) < 0}, key=lambda v: sp.N(v, 50))
    cuts = [sp.Integer(0)] + roots + [tan_ts]
    intervals = []
    for a, c in zip(cuts[:-1], cuts[1:]):
        mid = sp.nsimplify(sp.N((a + c) / 2, 40), rational=True)      # a rational point strictly inside (a, c)
        cnt = sp.Poly(Q.as_expr().subs(m, mid), y).count_roots(0, None)
        intervals.append([str(sp.N(a, 30)), str(sp.N(c, 30)), int(cnt)])
    multi = [i for i, iv in enumerate(intervals) if iv[2] > 1]
    star = cuts[multi[-1] + 1] if multi else None
    return {"discriminant_factors": [str(sp.expand(f)) for f, _ in D], "tan_phi_TS": str(tan_ts),
            "intervals": intervals, "tan_phi_star": None if star is None else str(star),
            "tan_phi_star_value": None if star is None else str(sp.N(star, 30)),
            "phi_star": None if star is None else float(sp.atan(sp.N(star, 30))),
            "seconds": time.perf_counter() - t0}

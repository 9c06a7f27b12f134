"""Rigorous certificates for Lemma 10 / Lemma 4 on ``phi`` in ``[0, phi_TS]``, the sign test of Theorem 5, and witnesses.

* :func:`ts_segment_certificate`: on every segment from the origin to a TS point ``X(s)`` (Eq. (9),
  ``s`` in ``[s_c, S]``) the quartic ``F`` of Eq. (A.2) is negative, except at ``X(s)`` itself. Arb
  branch-and-bound (:func:`verify.prover.arb.prove_positive`) in the coordinates ``(s, t)`` of the
  point ``t X(s)``, after dividing out the factor ``t - 1`` that ``F(X(s)) = 0`` guarantees. Memoized per
  exact parameters within a process (several claims use it).
* :func:`ts_segment_box_certificate`: the same statement for every ``(rho_v, rho_d)`` in a box (``l = 1``
  by scaling), in the coordinates ``(u, t, rho_v, rho_d)`` with ``s = s_c + u (S - s_c)``.
* :func:`sign_test_wedge`: the exact set of angles where ``F_phi`` has more than one positive root, from
  the discriminant of ``F`` along the ray ``x = m y`` (``m = tan phi``), its roots isolated exactly and the
  positive roots counted by exact Sturm sequences (:mod:`verify.prover.roots`). Memoized like the first.
* :func:`lemma10_witness`, :func:`theorem5_witness`: a counterexample of Lemma 10 (``F > 0`` in Region I
  beside the barrier) or of Theorem 5 (2a) (``F < 0`` above the TS in the wedge) re-evaluated in Arb
  ball arithmetic at an exact rational state.

All take the game parameters exactly (``params.exact()``: shortest decimals).
"""
from __future__ import annotations

import contextlib
import copy
import time
from functools import lru_cache

import sympy as sp
from flint import arb, ctx as flint_ctx, fmpq, fmpq_poly

from verify.paper.certify.exact import exact_substitution
from verify.prover.arb import ArbFunction, CertificateError, Number, dyadic_above, enclosure, prove_positive, to_fmpq
from derivations.paths import barrier, switching, transition_surface, usable_part
from derivations.printed import barrier_radius_A3, quartic_A2
from derivations.quartic import polar
from derivations.symbols import Ve, Vp, b, l, phi, phi as phi_sym, r, rho_d, rho_v, s, s as s_sym, x as xs, y as ys
from verify.core.domains import ANY
from verify.paper.certify.needs import arc_fraction
from verify.prover.roots import as_fmpq_poly, count_real_roots, isolate_real_roots, refine_root, root_count_control

__all__ = ["ts_segment_certificate", "ts_segment_box_certificate", "sign_test_wedge", "lemma10_witness",
           "theorem5_witness", "clear_memo"]

#: memoized results per exact parameters (``ts_segment_certificate``, ``sign_test_wedge``), within one process
_MEMO: dict = {}


def clear_memo() -> None:
    """Forget the memoized certificates (tests that time or alter a certificate call it)."""
    _MEMO.clear()


def _params_key(params) -> tuple:
    ex = params.exact()
    return tuple((k, ex[k]) for k in ("l", "b", "Vp_max", "Ve_max"))


def _memoized(name: str, params, compute):
    """``compute()`` once per exact parameters and ``name`` in this process; later calls get a deep copy marked ``memoized``."""
    key = (name, _params_key(params))
    if key not in _MEMO:
        _MEMO[key] = compute()
        return copy.deepcopy(_MEMO[key])
    out = copy.deepcopy(_MEMO[key])
    out["memoized"] = "computed once in this process for these exact parameters; seconds are those of the first run"
    return out


@contextlib.contextmanager
def _precision(bits: int):
    """Arb working precision ``bits`` inside the block (python-flint's global context), restored after it."""
    old = flint_ctx.prec
    flint_ctx.prec = bits
    try:
        yield
    finally:
        flint_ctx.prec = old


def _exact(params) -> dict:
    return exact_substitution(params, with_rho_v=True)


def _cartesian_F(num: dict, x: sp.Symbol, y: sp.Symbol) -> sp.Expr:
    """``F = x^2((b+x)^2 + y^2) - (l(b+x) - b rho_v y)^2`` at ``num``: the Cartesian form of Eq. (A.2).

    (The ``lemma-10`` elimination derives it; :func:`ts_segment_certificate` re-checks it against the
    printed polar (A.2) exactly at the given parameters.)
    """
    return _F_xy(num[l], num[b], num[rho_v], x, y)


def _F_xy(L, B_, RV, x, y) -> sp.Expr:
    """The Cartesian (A.2), ``x^2((b+x)^2 + y^2) - (l(b+x) - b rho_v y)^2``, expanded, for any ``l, b, rho_v``."""
    return sp.expand(x**2 * ((B_ + x) ** 2 + y**2) - (L * (B_ + x) - B_ * RV * y) ** 2)


def _segment_quotient(F: sp.Expr, x: sp.Symbol, y: sp.Symbol, t: sp.Symbol) -> sp.Expr:
    """``K(x, y, t)`` with ``F(t x, t y) - F(x, y) = (t - 1) K`` (synthetic division, any degree).

    With ``P(T) = F(T x, T y) = sum_k c_k T^k``: ``P(t) - P(1) = (t - 1) sum_j (sum_{k > j} c_k) t^j``.
    """
    T = sp.Dummy("T")
    c = sp.Poly(sp.expand(F.subs({x: T * x, y: T * y}, simultaneous=True)), T).all_coeffs()[::-1]
    n = len(c)
    return sum(sum(c[k] for k in range(j + 1, n)) * t**j for j in range(n - 1))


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
        ``quartic(num, x, y) -> sympy expression`` replacing ``F`` (for tests: a misprinted quartic). When it
        does not vanish on Eq. (9) the factorization is unavailable and the statement itself is searched for a
        counterexample: branch-and-bound of ``-F(t X(s))`` on ``s`` strictly inside ``[s_c, S]``,
        ``t`` in ``[0, 1 - 2^-10]`` (a witness there refutes it; none proves nothing).

    Returns
    -------
    dict
        ``proven`` (bool), ``refuted`` (a rigorous point with ``t < 1`` where ``F(t X(s)) >= 0``), ``reason``,
        the sub-proofs' certificates, the exact identities checked, the enclosures of ``s_c`` and ``S`` and the
        time. The default call (no ``s_range``, no ``quartic``) is memoized per exact parameters in the process.
    """
    if s_range is None and quartic is None:
        # the key carries the printed (A.2) the certificate compares against: a test that alters the printed
        # formula must not leave its result for the next caller
        return _memoized(f"ts_segment_certificate/{max_boxes}/{sp.srepr(quartic_A2())}", params,
                         lambda: _ts_segment_certificate(params, max_boxes, None, None))
    return _ts_segment_certificate(params, max_boxes, s_range, quartic)


def _ts_segment_certificate(params, max_boxes: int, s_range, quartic) -> dict:
    t0 = time.perf_counter()
    num = _exact(params)
    L, B_, RV = num[l], num[b], num[rho_v]
    s, t, x, y = sp.symbols("s t x y", real=True)
    F = (quartic or _cartesian_F)(num, x, y)
    same_as_A2 = _trig_zero(polar(F.subs({x: xs, y: ys}, simultaneous=True)) - quartic_A2().subs(num), phi_sym)
    TS = transition_surface()
    X, Y = (sp.sympify(e).subs(num).subs(s_sym, s) for e in (TS.x, TS.y))
    K = _segment_quotient(F, x, y, t).subs({x: X, y: Y}, simultaneous=True)   # (t - 1) K = F(t X) - F(X)
    on_curve = _trig_zero(F.subs({x: X, y: Y}, simultaneous=True), s)   # F(X(s)) = 0
    out = {"params_exact": {str(k): str(v) for k, v in num.items()}, "quartic_equals_A2": bool(same_as_A2),
           "F_vanishes_on_Eq9": bool(on_curve), "K": "F(t X(s)) = (t - 1) K(s, t), K of degree 3 in t", "refuted": False}
    if not on_curve:
        out.update(_search_segment_counterexample(F, x, y, X, Y, s, t, RV, B_, L, max_boxes))
        out.update(proven=False, seconds=time.perf_counter() - t0,
                   reason="F(X(s)) is not identically 0: the factor t - 1 does not divide F(t X(s)); " + out["reason"])
        return out
    Kf = ArbFunction.from_sympy(K, [s, t])
    if s_range is not None:
        c1 = prove_positive(Kf, {"s": s_range, "t": (0, 1)}, max_boxes=max_boxes)
        out.update(proven=bool(c1.verdict is True and same_as_A2), proofs={"K>0": c1.to_evidence()},
                   reason=c1.reason, refuted=bool(c1.verdict is False and c1.witness and fmpq_of(c1.witness["t"]) < 1), statement=f"K > 0 on s in [{s_range[0]}, {s_range[1]}], t in [0, 1]",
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
    # a counterexample of the statement: K <= 0 at t < 1 with s rigorously inside [s_c, S] (the boxes reach 2^-40 beyond)
    refuting = [k for k in bad if k.startswith("A") and proofs[k].witness and fmpq_of(proofs[k].witness["t"]) < 1
                and arb(fmpq_of(proofs[k].witness["s"])) > sca and arb(fmpq_of(proofs[k].witness["s"])) < Sa]
    out.update(proven=bool(ok), reason=reason, corner_identity=bool(corner_exact), refuted=bool(refuting),
               s_c=sca.str(15, radius=True), S=Sa.str(15, radius=True), s_lo=str(s_lo), s_hi=str(s_hi), delta=str(delta),
               proofs={k: cc.to_evidence() for k, cc in proofs.items()},
               boxes=sum(cc.boxes for cc in proofs.values()),
               witness=next((proofs[k].witness for k in bad if proofs[k].witness), None),
               statement=("F(t X(s)) < 0 for s in [s_c, S], t in [0, 1): for every phi in [0, phi_TS] F_phi < 0 on "
                          "[0, r_TS(phi)), so F > 0 implies r > r_TS(phi) and min R_phi = r_TS(phi)") if ok else "not proven",
               seconds=time.perf_counter() - t0)
    return out


def fmpq_of(v: Number) -> fmpq:
    """An exact rational from a witness coordinate string (``"3/8"``) or a number."""
    if isinstance(v, str) and "/" in v:
        a, b_ = v.split("/")
        return fmpq(int(a), int(b_))
    return to_fmpq(v)


def _search_segment_counterexample(F, x, y, X, Y, s, t, RV, B_, L, max_boxes: int) -> dict:
    """Search ``F(t X(s)) >= 0`` with ``s`` strictly inside ``[s_c, S]`` and ``t <= 1 - 2^-10`` (no factorization)."""
    sca, Sa = enclosure(sp.atan(RV * B_ / L), sp.acos(RV))
    if not sca < Sa:
        return {"reason": "s_c >= S: no TS arc to search", "refuted": False}
    s_in_lo, s_in_hi = dyadic_above(sca, 40), _below(Sa, 40)      # strictly inside [s_c, S]
    G = sp.expand(F.subs({x: t * x, y: t * y}, simultaneous=True)).subs({x: X, y: Y}, simultaneous=True)
    c = prove_positive(ArbFunction.from_sympy(-G, [s, t]), {"s": (s_in_lo, s_in_hi), "t": (0, 1 - fmpq(1, 2**10))},
                       max_boxes=max(2000, max_boxes // 20))
    found = c.verdict is False
    return {"search": c.to_evidence(), "refuted": bool(found), "witness": c.witness,
            "reason": (f"the statement is false: F(t X(s)) >= 0 at the rigorous point {c.witness} (-F = {c.witness_value})"
                       if found else f"no counterexample found either ({c.reason})")}


# ----- the same statement over a box of (rho_v, rho_d) ------------------------------------------------------------
@lru_cache(maxsize=None)
def _box_setup() -> dict:
    """The symbolic part of :func:`ts_segment_box_certificate`, once per process: exact identities and compiled K.

    With ``l = 1`` and ``b = rho_d``: ``F`` (Cartesian (A.2)), the TS ``X(s)`` (Eq. (9)), the quotient ``K`` of
    ``F(t X(s)) = (t - 1) K`` and ``s = s_c + u (S - s_c)``, ``s_c = atan(rho_v rho_d)``, ``S = acos(rho_v)``.
    """
    u, t, x, y = sp.symbols("u t x y", real=True)
    rv, rd = rho_v, rho_d
    F1 = _F_xy(1, rd, rv, x, y)
    TS = transition_surface()
    X1, Y1 = (sp.sympify(e).subs({l: 1, b: rd}) for e in (TS.x, TS.y))
    sc, S = sp.atan(rv * rd), sp.acos(rv)
    W, U = switching(), usable_part()
    facts = {
        "F(l x, l y; l, b = rho_d l, rho_v) = l^4 F(x, y; 1, rho_d, rho_v) (Eq. (A.2) is homogeneous)":
            sp.expand(_F_xy(l, rd * l, rv, l * x, l * y) - l**4 * F1) == 0,
        "X(s; l, b = rho_d l) = l X(s; 1, rho_d) (Eq. (9) scales with l)":
            all(sp.simplify(sp.sympify(e).subs(b, rd * l) - l * e1) == 0 for e, e1 in ((TS.x, X1), (TS.y, Y1))),
        "Eq. (9) and (A.2) involve the speeds only through rho_v = Ve/Vp":
            (sp.sympify(TS.x).free_symbols | sp.sympify(TS.y).free_symbols) <= {l, b, rv, s}
            and _F_xy(l, b, rv, x, y).free_symbols <= {l, b, rv, x, y},
        "s_c = atan(rho_v rho_d) (Lemma 8) and S = acos(rho_v) (usable part), free of l":
            sp.simplify(sp.sympify(W.s_c) - sc) == 0 and sp.simplify(sp.sympify(U.angle).subs(Ve, rv * Vp) - S) == 0,
        "the Cartesian F is the printed (A.2) at l = 1, b = rho_d (half-angle substitution)":
            _trig_zero(polar(F1.subs({x: xs, y: ys}, simultaneous=True)) - quartic_A2().subs({l: 1, b: rd}), phi),
        "F(X(s)) = 0 identically in s, rho_v, rho_d (half-angle substitution)":
            _trig_zero(F1.subs({x: X1, y: Y1}, simultaneous=True), s),
    }
    K_s = _segment_quotient(F1, x, y, t).subs({x: X1, y: Y1}, simultaneous=True)
    facts["K(s_c, t) = rho_d^2 (1 - t) identically (X(s_c) = (0, 1/rho_v))"] = (
        sp.simplify(sp.expand_trig(K_s.subs(s, sc)) - rd**2 * (1 - t)) == 0)
    s_of_u = sc + u * (S - sc)
    K_u = K_s.subs(s, s_of_u)
    return {"facts": facts, "symbols": (u, t, rv, rd, s), "K_s": K_s,
            "K": ArbFunction.from_sympy(K_u, [u, t, rv, rd]),
            "dK/du": ArbFunction.from_sympy(sp.diff(K_u, u), [u, t, rv, rd]), "s(u)": s_of_u,
            "y": ArbFunction.from_sympy(Y1.subs(s, s_of_u), [u, rv, rd]),
            "S - s_c": ArbFunction.from_sympy(S - sc, [rv, rd])}


def _interval_pair(v, name: str) -> tuple[fmpq, fmpq]:
    lo, hi = (to_fmpq(a) for a in v)
    if lo > hi:
        raise ValueError(f"{name}: lo > hi")
    return lo, hi


def ts_segment_box_certificate(rho_v: tuple[Number, Number], rho_d: tuple[Number, Number], max_boxes: int = 20_000,
                               s_range: tuple[Number, Number] | None = None, refine: bool = True) -> dict:
    """Certify the TS segment statement of :func:`ts_segment_certificate` for every ``(rho_v, rho_d)`` in a box.

    Statement: for every ``rho_v`` in ``[rho_v_lo, rho_v_hi]``, ``rho_d`` in ``[rho_d_lo, rho_d_hi]`` and every
    ``l > 0`` (``b = rho_d l``; the speeds enter only through ``rho_v = Ve/Vp``), ``F(t X(s)) < 0`` for ``s`` in
    ``[s_c, S]``, ``t`` in ``[0, 1)``; hence for every ``phi`` in ``[0, phi_TS]`` the ray of angle ``phi`` meets
    the TS once, at ``r_TS(phi)``, ``F_phi < 0`` on ``[0, r_TS(phi))`` and ``min R_phi = r_TS(phi)`` (Lemma 4).

    ``l = 1`` without loss of generality: (A.2) is homogeneous, ``F(l x, l y; l, rho_d l) = l^4 F(x, y; 1, rho_d)``,
    and Eq. (9) scales, ``X(s; l, rho_d l) = l X(s; 1, rho_d)``, while ``s_c = atan(rho_v rho_d)`` and
    ``S = acos(rho_v)`` do not involve ``l`` (each checked exactly, :func:`_box_setup`). In the coordinates
    ``s = s_c + u (S - s_c)``, ``u`` in ``[0, 1]``, the box is fixed. The proof (Arb branch-and-bound over
    ``(u, t, rho_v, rho_d)``):

    * ``S - s_c > 0`` on the parameter box: the barrier is open (``rho_v < tan(S)/rho_d`` iff ``s_c < S``,
      Lemma 7) and the TS arc is non-empty; otherwise the box is refused (undecided, with the reason);
    * ``y(s) > 0`` on the arc; ``K > 0`` on ``[0, 1] x [0, 1/2]`` (A1) and on ``[1/8, 1] x [1/2, 1]`` (A2);
    * ``dK/du > 0`` on ``[0, 1/8] x [1/2, 1]`` (B) with ``K(u = 0, t) = rho_d^2 (1 - t)`` identically, so
      ``K(u, t) > K(0, t) >= 0`` for ``u > 0`` and ``K(0, t) > 0`` for ``t < 1``: the corner ``(s_c, 1)``
      (the TS end on the y-axis, where ``F(r, 0) = -b^2 (l - rho_v r)^2`` has a double root) holds uniformly.

    Parameters
    ----------
    rho_v, rho_d : (lo, hi)
        The parameter box (exact rationals or decimals; floats at their shortest decimal), ``0 < rho_v < 1``,
        ``rho_d > 0``.
    max_boxes : int
        Budget of each branch-and-bound.
    s_range : (lo, hi), optional
        Prove ``K > 0`` on the fixed arc ``s`` in ``[lo, hi]``, ``t`` in ``[0, 1]`` over the box instead (no corner
        argument; for tests: the arc near ``s = -pi`` carries the extra roots of ``F_phi`` and must fail).
    refine : bool
        Use the gradient (monotonicity, mean-value form, influence splitting) in every branch-and-bound; ``False``
        is plain interval bisection (the baseline of ``make bench``).

    Returns
    -------
    dict
        ``proven``, ``refuted`` (a rigorous parameter point and ``(u, t)``, ``t < 1``, where ``K <= 0``, so
        ``F(t X(s)) >= 0``: ``witness``), ``reason``, ``box``, ``statement``, the exact identities, the
        sub-proofs, total ``boxes`` and ``seconds``.
    """
    t0 = time.perf_counter()
    opts = {} if refine else {"derivative": False, "monotone": False, "split": "width"}
    out = {"box": {}, "proven": False, "refuted": False, "witness": None, "boxes": 0}
    try:
        rv_b, rd_b = _interval_pair(rho_v, "rho_v"), _interval_pair(rho_d, "rho_d")
    except ValueError as exc:
        out.update(reason=f"not a box: {exc}", seconds=time.perf_counter() - t0)
        return out
    out["box"] = {"rho_v": [str(rv_b[0]), str(rv_b[1])], "rho_d": [str(rd_b[0]), str(rd_b[1])], "l": "any (scaling)"}
    if not (0 < rv_b[0] and rv_b[1] < 1 and 0 < rd_b[0]):
        out.update(reason="outside the game's parameters: needs 0 < rho_v < 1 (a usable part) and rho_d > 0",
                   seconds=time.perf_counter() - t0)
        return out
    setup = _box_setup()
    facts = setup["facts"]
    out["identities"] = {k: bool(v) for k, v in facts.items()}
    if not all(facts.values()):
        out.update(reason="exact identities not proven: " + "; ".join(k for k, v in facts.items() if not v),
                   seconds=time.perf_counter() - t0)
        return out
    pbox = {"rho_v": rv_b, "rho_d": rd_b}
    proofs = {}
    if s_range is not None:
        u, t, rv, rd, s = setup["symbols"]
        Kf = ArbFunction.from_sympy(setup["K_s"], [s, t, rv, rd])
        c = prove_positive(Kf, {"s": tuple(s_range), "t": (0, 1), **pbox}, max_boxes=max_boxes, **opts)
        proofs[f"K > 0 on s in [{s_range[0]}, {s_range[1]}] x t in [0, 1] x box"] = c
    else:
        gap = prove_positive(setup["S - s_c"], pbox, max_boxes=max_boxes, **opts)
        proofs["S - s_c > 0 on the box (the barrier is open, the TS arc non-empty; Lemma 7)"] = gap
        if gap.verdict is True:
            half, delta = fmpq(1, 2), fmpq(1, 8)
            proofs["y(s) > 0 on the arc (the TS in the open upper half plane)"] = prove_positive(
                setup["y"], {"u": (0, 1), **pbox}, max_boxes=max_boxes, **opts)
            proofs["A1: K > 0 on u in [0, 1], t in [0, 1/2]"] = prove_positive(
                setup["K"], {"u": (0, 1), "t": (0, half), **pbox}, max_boxes=max_boxes, **opts)
            proofs["A2: K > 0 on u in [1/8, 1], t in [1/2, 1]"] = prove_positive(
                setup["K"], {"u": (delta, 1), "t": (half, 1), **pbox}, max_boxes=max_boxes, **opts)
            proofs["B: dK/du > 0 on u in [0, 1/8], t in [1/2, 1]"] = prove_positive(
                setup["dK/du"], {"u": (0, delta), "t": (half, 1), **pbox}, max_boxes=max_boxes, **opts)
    bad = [k for k, c in proofs.items() if c.verdict is not True]
    ok = not bad and len(proofs) >= (1 if s_range is not None else 5)
    refuting = [k for k in bad if ("K > 0" in k) and proofs[k].witness and fmpq_of(proofs[k].witness["t"]) < 1]
    if ok:
        reason = "all sub-proofs hold"
    elif bad and bad[0].startswith("S - s_c"):
        c = proofs[bad[0]]
        reason = ("the barrier closes (rho_v >= tan(S)/rho_d, s_c >= S) inside the box, e.g. at "
                  f"{c.witness}: no TS there" if c.verdict is False else
                  f"the box reaches too close to barrier-closed parameters (s_c < S not proven: {c.reason})")
    else:
        reason = "; ".join(f"{k}: {proofs[k].reason}" + (f" (witness {proofs[k].witness}, value {proofs[k].witness_value})"
                                                          if proofs[k].witness else "") for k in bad)
    w = next((proofs[k].witness for k in (refuting or bad) if proofs[k].witness), None)
    box_txt = f"rho_v in [{rv_b[0]}, {rv_b[1]}], rho_d in [{rd_b[0]}, {rd_b[1]}], every l > 0"
    if s_range is None:
        # the statement's domain: the whole arc (u in [0, 1]), t in [0, 1], the asked box; the boxes of K > 0 as proven
        # the arc in its own coordinate w = (s - s_c) / (S - s_c), s_c and S written here from their definitions
        # (needs.arc_fraction), so a set-up whose s(u) misses part of [s_c, S] shows too
        u_, _, rv_, rd_, _ = setup["symbols"]
        out["needs"] = {"w": ["0", "1"], "t": ["0", "1"], "rho_v": [str(to_fmpq(a)) for a in rho_v],
                        "rho_d": [str(to_fmpq(a)) for a in rho_d]}
        def in_w(c):
            return {"w": arc_fraction(setup["s(u)"], u_, sp.atan(rv_ * rd_), sp.acos(rv_), [u_, rv_, rd_],
                                      {"u": c.domain["u"], "rho_v": rv_b, "rho_d": rd_b}, at=tuple(c.domain["u"])),
                    "t": ANY, **{n: list(v) for n, v in c.domain.items() if n != "u"}}
        # two inequalities, each on the whole arc: K > 0 (A1, A2, B) and y(s) > 0 (it does not involve t)
        out["covers"] = {"K > 0": [in_w(c) for k, c in proofs.items() if k.startswith(("A1:", "A2:", "B:"))
                                   and c.verdict is True],
                         "y(s) > 0": [in_w(c) for k, c in proofs.items() if k.startswith("y(s) > 0")
                                      and c.verdict is True]}
    out.update(proven=bool(ok), refuted=bool(refuting), reason=reason, witness=w,
               proofs={k: c.to_evidence() for k, c in proofs.items()}, boxes=sum(c.boxes for c in proofs.values()),
               statement=(f"for every {box_txt}: F(t X(s)) < 0 for s in [s_c, S], t in [0, 1), so every ray of angle phi in "
                          "[0, phi_TS] meets the TS once, at r_TS(phi), F_phi < 0 on [0, r_TS(phi)) and min R_phi = r_TS(phi)"
                          if s_range is None else f"K > 0 on s in [{s_range[0]}, {s_range[1]}], t in [0, 1], for every {box_txt}"),
               seconds=time.perf_counter() - t0)
    return out


def sign_test_wedge(params) -> dict:
    """The angles ``phi`` in ``(0, phi_TS)`` where ``F_phi`` has more than one positive root, exactly.

    On the ray ``x = m y`` (``m = tan phi > 0``, ``y = r cos phi > 0``), ``Q_m(y) = F(m y, y)`` is a quartic in
    ``y`` with leading coefficient ``m^2 (1 + m^2) > 0`` and constant term ``-l^2 b^2 != 0`` (both checked
    exactly), so on an interval of ``m`` free of real roots of its discriminant ``D(m)`` its roots are simple,
    move continuously, cannot become complex (that needs a collision, ``D = 0``), cannot cross ``y = 0`` nor
    escape to infinity: the number of positive roots is constant there. The real roots of ``D`` in
    ``(0, tan phi_TS)`` are isolated exactly (:func:`verify.prover.roots.isolate_real_roots` on each
    irreducible factor; each isolating interval separated from ``tan phi_TS`` by exact bisection against
    its Arb enclosure, or shown equal to it exactly), and on each piece between them the positive roots
    are counted exactly (Sturm, :func:`verify.prover.roots.count_real_roots`) at a rational point strictly
    inside. At every ``m > 0``, the cuts included, ``Q_m(0) < 0`` and ``Q_m -> +oo`` give at least one
    positive root (intermediate values) and the degree at most four. Memoized per exact parameters.

    Parameters
    ----------
    params : GameParameters
        The game, taken exactly.

    Returns
    -------
    dict
        ``discriminant_factors``, ``intervals`` (``[m_lo, m_hi, count]`` with ``m`` as 30-digit strings),
        ``pieces`` (the exact isolating intervals and sample points), ``facts``, ``rigorous`` (every step
        exact, ``reason`` otherwise), ``tan_phi_star`` / ``tan_phi_star_value`` / ``phi_star`` (the supremum
        of the ``m`` with more than one positive root and its angle; ``None`` if there is none), ``tan_phi_TS``.
    """
    return _memoized("sign_test_wedge", params, lambda: _sign_test_wedge(params))


def _simple_between(lo: fmpq, hi: fmpq) -> fmpq:
    """The dyadic rational ``j / 2^k`` with the least ``k`` strictly between ``lo < hi``."""
    k = 0
    while True:
        j = (lo * 2**k).floor() + 1
        q = fmpq(int(j), 2**k)
        if q < hi:
            return q
        k += 1


def _q_str(q: fmpq, digits: int = 30) -> str:
    return str(sp.N(sp.Rational(int(q.p), int(q.q)), digits))


def _sign_test_wedge(params) -> dict:
    t0 = time.perf_counter()
    num = _exact(params)
    L, B_ = num[l], num[b]
    m, y, x = sp.symbols("m y x", real=True)
    F = _cartesian_F(num, x, y)
    Q = sp.Poly(sp.expand(F.subs(x, m * y)), y)
    coeff_polys = [as_fmpq_poly(sp.Poly(c, m)) for c in reversed(Q.all_coeffs())]    # c_0(m) .. c_4(m)
    facts = {
        "F(m y, y) has degree 4 in y": Q.degree() == 4,
        "its leading coefficient is m^2 (1 + m^2) > 0 for m > 0": sp.expand(Q.LC() - m**2 * (1 + m**2)) == 0,
        "its constant term is -l^2 b^2 < 0": sp.expand(Q.all_coeffs()[-1] + L**2 * B_**2) == 0 and L * B_ != 0,
        "the Cartesian F is the printed (A.2) (half-angle substitution)":
            _trig_zero(polar(F.subs({x: xs, y: ys}, simultaneous=True)) - quartic_A2().subs(num), phi_sym),
    }
    D = sp.Poly(sp.discriminant(Q.as_expr(), y), m)
    xe, ye = (sp.sympify(e).subs(num) for e in barrier().end)
    tan_ts = sp.radsimp(xe / ye)
    out = {"discriminant_factors": [], "tan_phi_TS": str(tan_ts), "facts": {k: bool(v) for k, v in facts.items()},
           "intervals": [], "pieces": [], "tan_phi_star": None, "tan_phi_star_value": None, "phi_star": None}

    def done(rigorous: bool, reason: str) -> dict:
        if rigorous:
            out.setdefault("negative_controls", {})["root-counts"] = root_count_control()
        out.update(rigorous=bool(rigorous and all(facts.values())), seconds=time.perf_counter() - t0,
                   reason=reason if all(facts.values()) else
                   "exact facts not proven: " + "; ".join(k for k, v in facts.items() if not v) + "; " + reason)
        return out
    if D.is_zero:
        return done(False, "the discriminant vanishes identically: Q_m has a multiple root for every m")
    _, factors = as_fmpq_poly(D).factor()
    out["discriminant_factors"] = [str(sp.Poly(list(reversed([sp.Rational(int(c.p), int(c.q)) for c in f.coeffs()])), m)
                                       .as_expr()) for f, _ in factors]
    # rational bounds of tan(phi_TS), exact when it is rational
    exact_ts = tan_ts.is_Rational

    def ts_bounds(bits: int) -> tuple[fmpq, fmpq]:
        if exact_ts:
            q = to_fmpq(tan_ts)
            return q, q
        with _precision(bits + 20):
            enc = enclosure(tan_ts)[0]
            return _below(enc, bits), dyadic_above(enc, bits)
    T_lo, T_hi = ts_bounds(60)
    if not T_lo > 0:
        return done(False, "tan(phi_TS) > 0 not proven: the TS/BS junction is not in the open first quadrant")
    cuts = []                                            # (lo, hi, factor) of each root of D in (0, tan phi_TS)
    for f, _ in factors:
        for a, c in isolate_real_roots(f, 0, T_hi):
            if c <= 0:
                continue                                 # the root m = 0 (the factor m) is not in (0, tan phi_TS)
            placed = None
            for bits in (60, 120, 240, 480):
                lo_t, hi_t = ts_bounds(bits)
                if a != c:
                    a, c = refine_root(f, (a, c), width=fmpq(1, 2**bits))
                if c < lo_t:
                    placed = "inside"
                elif a > hi_t:
                    placed = "outside"
                elif exact_ts and a == c == lo_t:
                    placed = "equal"
                if placed:
                    break
            if placed is None:
                fe = sp.Poly(list(reversed([sp.Rational(int(v.p), int(v.q)) for v in f.coeffs()])), m).as_expr()
                if sp.simplify(fe.subs(m, tan_ts)) == 0:
                    placed = "equal"                     # a root at tan(phi_TS) itself: an end point, not inside
                else:
                    return done(False, f"a root of {f} in [{a}, {c}] could not be separated from tan(phi_TS)")
            if placed == "inside":
                cuts.append((a, c, f))
    cuts = sorted(((*refine_root(f, (a, c), width=fmpq(1, 2**110)), f) for a, c, f in cuts), key=lambda v: v[0])   # 30 digits
    for (a1, c1, _), (a2, c2, _) in zip(cuts, cuts[1:]):
        if not c1 < a2:
            return done(False, f"isolating intervals [{a1}, {c1}] and [{a2}, {c2}] of different factors overlap")
    # one rational point strictly inside each piece, and the exact count of positive roots there
    ends = [(fmpq(0), fmpq(0))] + [(a, c) for a, c, _ in cuts] + [(T_lo, T_hi)]
    Dq = as_fmpq_poly(D)
    counts = []
    for (_, c1), (a2, _) in zip(ends, ends[1:]):
        mq = _simple_between(c1, a2)
        if not (c1 < mq < a2 and Dq(mq) != 0):
            return done(False, f"the sample point {mq} is not strictly inside a piece free of discriminant roots")
        Qm = fmpq_poly([cp(mq) for cp in coeff_polys])
        n = count_real_roots(Qm, 0, None, closed=(False, False))
        counts.append(n)
        out["pieces"].append({"sample_m": str(mq), "positive_roots": int(n)})
    labels = ["0"] + [_q_str((a + c) / 2) for a, c, _ in cuts] + [str(sp.N(tan_ts, 30))]
    out["intervals"] = [[labels[i], labels[i + 1], int(counts[i])] for i in range(len(counts))]
    out["cuts"] = [{"isolating_interval": [str(a), str(c)], "factor": str(f)} for a, c, f in cuts]
    multi = [i for i, n in enumerate(counts) if n > 1]
    if multi and multi[-1] < len(cuts):
        a, c, f = cuts[multi[-1]]
        mid = (a + c) / 2
        out.update(tan_phi_star=f"the root of {f} (variable x = m) in [{a}, {c}]", tan_phi_star_value=_q_str(mid),
                   phi_star=float(sp.atan(sp.N(sp.Rational(int(mid.p), int(mid.q)), 30))))
    elif multi:                                          # more than one root up to phi_TS: phi* = phi_TS
        out.update(tan_phi_star=str(tan_ts), tan_phi_star_value=str(sp.N(tan_ts, 30)),
                   phi_star=float(sp.atan(sp.N(tan_ts, 30))))
    return done(True, "every step exact")


# ----- counterexamples re-evaluated in ball arithmetic ----------------------------------------------------------
@lru_cache(maxsize=32)
def _witness_functions(key: tuple, prec: int) -> dict:
    """The printed (A.2) ``F(r, phi)``, (A.3) ``r_B(phi)``, Eq. (9) ``X(s)`` and the angles, compiled at ``prec`` bits.

    Constants are rounded when compiled, so the precision is part of the key.
    """
    num = exact_substitution(dict(key), with_rho_v=True)
    TS = transition_surface()
    xe, ye = (sp.sympify(e).subs(num) for e in barrier().end)
    with _precision(prec):
        F = ArbFunction.from_sympy(quartic_A2().subs(num), [r, phi], gradient=False)
        rB = ArbFunction.from_sympy(barrier_radius_A3().subs(num), [phi], gradient=False)
        X = ArbFunction.from_sympy(sp.sympify(TS.x).subs(num), [s], gradient=False)
        Y = ArbFunction.from_sympy(sp.sympify(TS.y).subs(num), [s], gradient=False)
        phi_ts, s_c, S = enclosure(sp.atan(xe / ye), sp.atan(num[rho_v] * num[b] / num[l]), sp.acos(num[rho_v]))
    return {"F": F, "rB": rB, "X": X, "Y": Y, "phi_TS": phi_ts, "s_c": s_c, "S": S, "num": num}


def _holds(d: arb) -> bool | None:
    """``d > 0`` decided by the ball: ``True`` (whole ball positive), ``False`` (whole ball ``<= 0``), ``None`` (straddles)."""
    if d.is_nan() or not d.is_finite():
        return None
    if d > 0:
        return True
    if d <= 0:
        return False
    return None


def _ball(a: arb, digits: int = 12) -> str:
    return a.str(digits, radius=True)


def _run_witness(params, x: Number, y: Number, conditions, precisions: tuple[int, ...]) -> dict:
    """Evaluate ``conditions(fns, xq, yq) -> {name: arb d}`` (each condition is ``d > 0``) at rising precision."""
    t0 = time.perf_counter()
    # float() first: a NumPy float's repr is not its decimal (to_fmpq reads floats through repr)
    xq, yq = (to_fmpq(float(v)) if isinstance(v, float) else to_fmpq(v) for v in (x, y))
    key = _params_key(params)
    res: dict = {}
    bits = precisions[0]
    for bits in precisions:
        fns = _witness_functions(key, bits)
        with _precision(bits):
            res = conditions(fns, xq, yq)
        held = [_holds(d) if isinstance(d, arb) else d for d, _ in res.values()]
        if all(h is True for h in held) or any(h is False for h in held):
            break
    conds = {k: {"holds": _holds(d) if isinstance(d, arb) else d,
                 "enclosure": _ball(d) if isinstance(d, arb) else note, "note": note if isinstance(d, arb) else ""}
             for k, (d, note) in res.items()}
    ok = all(c["holds"] is True for c in conds.values())
    undecided = [k for k, c in conds.items() if c["holds"] is None]
    false = [k for k, c in conds.items() if c["holds"] is False]
    return {"verdict": "proven" if ok else "undecided", "state": {"x": str(xq), "y": str(yq)},
            "conditions": conds, "convention": "each condition is d > 0 for a margin d; 'enclosure' is the Arb ball of d", "precision_bits": bits, "seconds": time.perf_counter() - t0,
            "reason": ("every enclosure decides: a rigorous counterexample" if ok else
                       "; ".join(([f"straddles (undecided): {', '.join(undecided)}"] if undecided else [])
                                 + ([f"decided the other way (not a counterexample): {', '.join(false)}"] if false else [])))}


def lemma10_witness(params, x: Number, y: Number, precisions: tuple[int, ...] = (64, 256)) -> dict:
    """Re-evaluate a counterexample of Lemma 10 as printed in Arb: ``F > 0`` at a state of Region I beside the barrier.

    At the exact rational state ``(x, y)`` (floats at their shortest decimal): ``r = sqrt(x^2 + y^2)`` and
    ``phi = atan(x / y)`` enclosed, ``F(r, phi)`` the printed (A.2), ``phi_TS`` the polar angle of the TS/BS
    junction, ``S = acos(rho_v)`` the polar angle of the BUP, ``r_B(phi)`` the printed (A.3). The conditions,
    each an enclosure that must exclude zero: ``F > 0``, ``phi_TS < phi < S``, ``l < r < r_B(phi)``. Together they
    say that ``F > 0`` at a state strictly between the terminal circle and the barrier, on the barrier's angles:
    Region I of the partition (R_S), not above the TS, so Lemma 10's "F > 0 => R_R" fails there. The exact
    Cartesian ``F(x, y)`` (a rational) must have the same sign. Undecided when an enclosure straddles at every
    precision tried.

    Parameters
    ----------
    params : GameParameters
        The game, taken exactly.
    x, y : number
        The state (``y > 0``).
    precisions : tuple of int
        Arb working precisions (bits) tried in turn until every condition is decided.

    Returns
    -------
    dict
        ``verdict`` (``"proven"``: a rigorous counterexample; ``"undecided"``), ``conditions`` (each ``holds``
        True / False / None with its enclosure), ``state``, ``F_cartesian_exact``, ``precision_bits``,
        ``reason``, ``statement``, ``seconds``.
    """

    def conditions(fns, xq, yq):
        num = fns["num"]
        if not yq > 0:
            return {"y > 0 (phi = atan(x/y) in (-pi/2, pi/2))": (False, "y <= 0")}
        r = arb(xq * xq + yq * yq).sqrt()
        ph = arb(xq / yq).atan()
        Fv = fns["F"].value(r, ph)
        Fc = _F_xy(num[l], num[b], num[rho_v], sp.Rational(int(xq.p), int(xq.q)), sp.Rational(int(yq.p), int(yq.q)))
        conds = {"F(r, phi) > 0 (printed (A.2))": (Fv, ""),
                 "phi > phi_TS": (ph - fns["phi_TS"], f"phi_TS in {_ball(fns['phi_TS'])}"),
                 "phi < S = acos(rho_v) (the BUP's polar angle)": (fns["S"] - ph, f"S in {_ball(fns['S'])}"),
                 "r > l": (r - arb(to_fmpq(num[l])), ""),
                 "r < r_B(phi) (printed (A.3))": (fns["rB"].value(ph) - r, "")}
        h = _holds(Fv)
        conds["the exact Cartesian F(x, y) has the same sign"] = (
            None if h is None else bool((Fc > 0) == h), f"F(x, y) = {Fc}")
        return conds
    out = _run_witness(params, x, y, conditions, precisions)
    out["statement"] = ("F > 0 at a state with phi_TS < phi < S and l < r < r_B(phi): strictly inside Region I (between "
                        "the terminal circle and the barrier, R_S), not above the TS, although Lemma 10 says F > 0 => R_R")
    return out


def theorem5_witness(params, x: Number, y: Number, precisions: tuple[int, ...] = (64, 256), bisections: int = 48) -> dict:
    """Re-evaluate a counterexample of Theorem 5 (2a) in Arb: ``F < 0`` at a state of the wedge that lies above the TS.

    At the exact rational state ``(x, y)``: ``F(r, phi) < 0`` (printed (A.2), enclosed), so the printed sign test
    says straight; ``0 < phi < phi_TS``; and ``r > r_TS(phi)``: the TS point on the state's ray is bracketed by
    rationals ``s_c < s1 < s2 < S`` (exact bisection) with ``g(s) = x(s) y - y(s) x`` (the cross product of
    ``X(s)`` (Eq. (9)) and the state) enclosed negative at ``s1`` and positive at ``s2``, so the ray meets the
    TS at some ``s*`` in ``(s1, s2)``; ``y(s) > 0`` on ``[s1, s2]`` (the same side of the origin) and
    ``|X(s)| < r`` on all of ``[s1, s2]`` (one interval enclosure), so ``|X(s*)| < r``. With the TS certificate
    (each ray of ``[0, phi_TS]`` meets the TS once: :func:`ts_segment_certificate`, memoized) ``|X(s*)| = r_TS(phi)``.
    The state is above the TS, in R_R, where the partition rotates: Theorem 5 (2a) gives the wrong control.

    Parameters
    ----------
    params : GameParameters
        The game, taken exactly.
    x, y : number
        The state.
    precisions : tuple of int
        Arb working precisions (bits) tried in turn.
    bisections : int
        Bisection steps of the bracket.

    Returns
    -------
    dict
        As :func:`lemma10_witness`, plus ``bracket`` (``s1``, ``s2`` exact) and the TS certificate's verdict.
    """
    ts = ts_segment_certificate(params)

    def conditions(fns, xq, yq):
        num = fns["num"]
        if not yq > 0:
            return {"y > 0": (False, "y <= 0")}
        r2 = xq * xq + yq * yq
        r = arb(r2).sqrt()
        ph = arb(xq / yq).atan()
        Fv = fns["F"].value(r, ph)
        X, Y = fns["X"].value, fns["Y"].value

        def g(sq):
            sb = arb(sq)
            return X(sb) * arb(yq) - Y(sb) * arb(xq)
        conds = {"F(r, phi) < 0 (printed (A.2)): the sign test says straight": (-Fv, ""),
                 "phi > 0": (xq > 0, f"x = {xq}"),
                 "phi < phi_TS": (fns["phi_TS"] - ph, f"phi_TS in {_ball(fns['phi_TS'])}"),
                 "r > l": (r - arb(to_fmpq(num[l])), "")}
        try:
            s1, s2 = dyadic_above(fns["s_c"], 60), _below(fns["S"], 60)
        except CertificateError as exc:
            conds["a rational TS arc strictly inside [s_c, S]"] = (None, str(exc))
            return conds
        if not s1 < s2:
            conds["a rational TS arc strictly inside [s_c, S]"] = (False, "s_c >= S")
            return conds
        g1, g2 = g(s1), g(s2)
        if _holds(-g1) and _holds(g2):
            for _ in range(bisections):
                mid = (s1 + s2) / 2
                gm = g(mid)
                if _holds(gm):
                    s2, g2 = mid, gm
                elif _holds(-gm):
                    s1, g1 = mid, gm
                else:
                    break
        S_iv = arb.union(arb(s1), arb(s2))
        Xi, Yi = X(S_iv), Y(S_iv)
        bracket = f"s1 = {s1}, s2 = {s2} (s_c in {_ball(fns['s_c'])}, S in {_ball(fns['S'])})"
        conds["g(s1) < 0: X(s1) is on the near side of the ray"] = (-g1, bracket)
        conds["g(s2) > 0: X(s2) is on the far side of the ray"] = (g2, bracket)
        conds["y(s) > 0 on [s1, s2]: the crossing is on the state's side of the origin"] = (Yi, "")
        conds["|X(s)| < r on [s1, s2]: r_TS(phi) = |X(s*)| < r (the state is above the TS)"] = (
            arb(r2) - (Xi * Xi + Yi * Yi), "")
        conds["the TS certificate is proven: the ray meets the TS only at s*"] = (
            bool(ts.get("proven")), f"ts_segment_certificate: {ts.get('reason')}")
        return conds
    out = _run_witness(params, x, y, conditions, precisions)
    out["statement"] = ("0 < phi < phi_TS and F < 0 (Theorem 5 (2a): straight), but r > r_TS(phi): the state is above the "
                        "TS, in R_R, where the partition rotates")
    out["ts_certificate_proven"] = bool(ts.get("proven"))
    return out

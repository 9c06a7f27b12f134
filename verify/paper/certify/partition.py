"""Rigorous certificates about the partition of the reduced space (Fig. 2): its polar description (Theorem 3).

What :meth:`verify.paper.game.partition.Partition.classify` computes is not a bisection: in quadrant I it
inverts the straight retro-time paths of Eq. (11) in closed form (the smaller root ``tau`` of a quadratic)
and tests three polynomial signs. The certificates here are about that predicate *in exact arithmetic*
(the floating-point implementation is the numerical cross-check of ``theorem-3``'s ``polar-description``);
everything else uses the paper's surfaces: the TS of Eq. (9) (``derivations.paths.transition_surface``),
the BS and ``r_B`` of Lemma 7 / Eq. (A.3) (``derivations.paths.barrier``).

Notation (quadrant I): ``V`` the partition's evader speed, ``rho_v = V / Vp < 1``, ``rho_d = b / l``,
``P(s) = l (sin s, cos s)``, ``Q = (0, y_c)``, ``y_c = l / rho_v``, ``S = acos(rho_v)``,
``s_c = atan(rho_v rho_d)``, ``tau_s(s) = b cos s / (Vp sin s)`` (Lemma 6), ``X(s)`` the TS point,
``phi_TS`` the polar angle of ``X(S)`` (angles clockwise from the y-axis, ``phi = atan2(x, y)``).

**The polar description** (:func:`polar_description_certificate`). Claim: for a state ``Z = r (sin phi,
cos phi)`` with ``x > 0``, ``y > 0``, ``r > l``, ``classify`` says straight iff
``0 < phi <= phi_TS and r < r_TS(phi)`` or ``phi_TS < phi <= S and r <= r_B(phi)``, where ``r_TS(phi)``
is the radius of the (unique) TS point on the ray. The axes, the disc and the other quadrants are decided
by the same code for the partition and the image law (``regions_of_quadrant_one``, the symmetries of
Eq. (1)); nothing is left to prove there. Proof (steps 1.-8.), with the exact identities (1)-(8) of
:func:`polar_identities` and the barrier's (SymPy, every parameter symbolic):

1. (1) The path from ``P(s)`` is ``(1 - lambda) P(s) + lambda Q``, ``lambda = V tau / l``: the segment from
   ``P(s)`` to ``Q``, reached at ``tau = l / V`` (Lemma 5).
2. (2) ``classify``'s quadratic ``C - 2 B tau + (Vp^2 - V^2) tau^2`` is ``q_Z(tau) = |Z - (0, Vp tau)|^2 -
   (l - V tau)^2``; it vanishes on the path, (3) its derivative there is ``2 Vp (l - V tau)(rho_v - cos s)``
   and (4) ``classify``'s two tests there are ``g_sw = (l - V tau) Vp sin s (tau_s(s) - tau)`` and
   ``g_up = (l - V tau)(cos s - rho_v)``.
3. Hence ``classify``'s straight set is ``Sigma = {path(s, tau): 0 < s <= S, 0 < tau < tau_s(s), V tau < l}``.
   (=>) ``B > 0``, ``disc >= 0``, ``C > 0`` give the smaller root ``tau > 0``; ``reach = l - V tau >= 0`` and
   ``x > 0`` give ``l - V tau > 0``, so ``Z = path(s, tau)`` with ``(sin s, cos s) = (x, y - Vp tau)/(l - V tau)``,
   ``sin s > 0``; ``g_up >= 0`` gives ``cos s >= rho_v`` (``s <= S``) and ``g_sw > 0`` gives ``tau < tau_s``.
   (<=) a path point is outside the disc, ``|Z|^2 >= ((l - V tau) + V tau)^2 + (Vp^2 - V^2) tau^2 > l^2``
   (expand ``|path|^2`` and use ``Vp cos s >= V``), and makes ``tau`` a positive root of ``q_Z``, the smaller one as ``q_Z'(tau) <= 0`` (3),
   both roots positive (their product has the sign of ``C > 0``) so ``B > 0``; the tests then pass by (4).
   The same argument shows that a state ``r > l`` lies on at most one path with ``cos s >= rho_v``, and
   a path point with ``0 < lambda < 1`` has a polar angle strictly between 0 and ``s`` (a positive
   combination of ``P(s)`` and ``Q``).
4. Fix ``phi`` in ``(0, S)``. A segment ``P(s) Q`` (not through the origin) has strictly monotone polar angle,
   from ``s`` to 0, so it crosses the ray of angle ``phi`` once if ``s > phi`` and never if ``s <= phi``:
   at ``Z(s)``. ``s -> Z(s)`` is continuous and injective on ``(phi, S]``, so ``|Z(s)|`` is strictly
   monotone, from ``l`` (``s -> phi``) to ``r_B(phi)`` at ``s = S`` ((8): ``r_B(phi) cos(phi - S) = l`` is the
   line through ``P(S)`` and ``Q``). So the ray's points covered by paths are exactly ``l < r <= r_B(phi)``,
   and there ``Z`` is straight iff ``h(s) = tau_s(s) - tau(s) > 0``.
5. ``h(s) = 0`` iff ``Z(s) = X(s)`` (5) with ``tau_s(s) < l / V``, i.e. ``s > s_c`` ((6): ``tau_s`` decreases and
   ``tau_s(s_c) = l / V``): the zeros of ``h`` are the TS points on the ray. (7) ``sin^2 s (x' y - x y') =
   b sin s cos s (l cos s + b rho_v sin s) + x (x + b)`` is proven ``> 0`` on ``[s_c, S]`` by Arb, so the TS
   angle ``atan2(x, y)`` (the TS is a path arc: ``y > 0``, ``|X| > l``) increases strictly from 0 (``X(s_c) = Q``)
   to ``phi_TS``: a ray meets the TS once if ``phi <= phi_TS``, never otherwise. ``s_c < S`` (exact: ``rho_v^4 rho_d^2 + rho_v^2 < 1``, the open barrier
   of Lemma 7) puts ``X(S)`` strictly inside the BS line segment ``P(S) Q``, so ``0 < phi_TS < S``.
6. ``h > 0`` as ``s -> phi`` (``tau -> 0``); at ``s = S``, ``Z(S)`` is the BS-line point at angle ``phi``, and
   ``h(S) > 0`` iff it lies between ``P(S)`` and ``X(S)`` iff ``phi > phi_TS`` (``= 0`` at ``phi_TS``). With
   one zero (``phi < phi_TS``), none (``phi > phi_TS``) or only ``s = S`` (``phi = phi_TS``), and ``|Z(s)|``
   increasing: straight iff ``r < r_TS(phi)`` for ``phi <= phi_TS``, iff ``r <= r_B(phi)`` for
   ``phi_TS < phi < S``; for ``phi >= S`` no path point has that angle (step 3) and ``r_B(S) = l``. QED.
7. So ``Y cup UP cup BS cup TS`` is a simple closed curve (TS and BS are radial graphs over
   ``[0, phi_TS]`` and ``[phi_TS, S]`` meeting only at ``X(S)``), star-shaped from the origin, and the
   region it bounds (the geometric ``R_S`` of Fig. 2, with the TS excluded and the BS included) is
   ``Sigma``.
8. The printed law (Theorem 3, Theorem 5) uses ``r_phi = min R_phi`` (Lemma 4), not ``r_TS``: with
   ``root_test=True`` :func:`verify.paper.certify.lemma10.ts_segment_certificate` is run too, and it proves
   ``min R_phi = r_TS(phi)`` on ``[0, phi_TS]``.

Only (7)'s inequality and ``s_c < S`` depend on the parameters; :func:`polar_description_box_certificate`
proves both for every ``(rho_v, rho_d)`` in a box (the geometry is invariant under scaling ``l``, ``b`` and
the speeds; ``rho_v^4 rho_d^2 + rho_v^2`` increases in both, so its box maximum is the upper corner).

**Lemma 1**, whose proof rests on the polar description at every speed, is certified in
:mod:`verify.paper.certify.inclusion`.

A certificate that does not close searches a rigorous counterexample: a rational state whose region,
evaluated in Arb from the exact ``classify`` predicate (:func:`arb_region`), differs from the claimed one.
"""
from __future__ import annotations

import copy
import math
import time
from fractions import Fraction
from functools import lru_cache
from typing import Callable, Mapping

import sympy as sp
from flint import arb, fmpq

from derivations.camera import projection, radial_map, xi_unit
from derivations.paths import barrier, retro_path, transition_surface
from derivations.symbols import Ve, Vp, b, l, phi, rho_v, s, tau, x, y
from verify.paper.certify import lemma10
from verify.paper.certify.needs import arc_fraction
from verify.paper.game.surfaces import SingularSurfaces
from verify.prover.arb import ArbFunction, Number, dyadic_above, enclosure, prove_positive
from verify.prover.record import certificate_record

__all__ = ["BOX_WIDTH", "parameter_box", "polar_identities", "arb_region", "polar_description_certificate",
           "polar_description_box_certificate", "image_law_reduction", "as_record"]

#: region codes of :func:`arb_region` (the values of :class:`verify.paper.game.partition.Region`)
CAPTURED, REGION_I, US, ROTATE, DS = 0, 1, 2, 3, 4
STRAIGHT = (REGION_I, US)

_MEMO: dict = {}


def _memo(key, build: Callable[[], dict]) -> dict:
    """One computation per key and process; callers get a copy (they put it in their evidence)."""
    if key not in _MEMO:
        _MEMO[key] = build()
    return copy.deepcopy(_MEMO[key])


def _frac(v) -> Fraction:
    if isinstance(v, Fraction):
        return v
    if isinstance(v, float):
        return Fraction(repr(v))
    if isinstance(v, fmpq):
        return Fraction(int(v.p), int(v.q))
    return Fraction(str(v)) if isinstance(v, (str, sp.Basic)) else Fraction(v)


def _num(params, speed=None) -> dict:
    """The game's lengths and speeds exactly (``params.exact()``: shortest decimals); ``speed`` replaces ``Ve_max``."""
    ex = params.exact()
    L, B_, Vp_ = (_frac(ex[k]) for k in ("l", "b", "Vp_max"))
    V = _frac(ex["Ve_max"]) if speed is None else _frac(speed)
    return {"l": L, "b": B_, "Vp": Vp_, "V": V, "rho_v": V / Vp_, "rho_d": B_ / L}


def _key(num: dict) -> tuple:
    return tuple(num[k] for k in ("l", "b", "Vp", "V"))


def _open_barrier(rv: Fraction, rd: Fraction) -> bool:
    """``s_c < S`` exactly: ``tan s_c = rho_v rho_d < tan S = sqrt(1 - rho_v^2)/rho_v`` iff ``rho_v^4 rho_d^2 + rho_v^2 < 1``."""
    return 0 < rv < 1 and rd > 0 and rv**4 * rd**2 + rv**2 < 1


def _below(a: arb, bits: int = 40) -> fmpq:
    return -dyadic_above(-a, bits)


def _R(v) -> sp.Expr:
    """A SymPy number from an exact rational (``Fraction``) or a SymPy expression."""
    return sp.Rational(v.numerator, v.denominator) if isinstance(v, Fraction) else sp.sympify(v)


#: relative half-width of the (rho_v, rho_d) boxes around the run's values, by run depth (the checks pick one)
BOX_WIDTH = {"default": Fraction(1, 20), "quick": Fraction(1, 50), "thorough": Fraction(3, 20)}


def parameter_box(params, width: Number) -> tuple[tuple[Fraction, Fraction], tuple[Fraction, Fraction]]:
    """The box ``rho_v (1 -+ width)``, ``rho_d (1 -+ width)`` around the run's ratios, exactly (``rho_v < 1`` kept).

    Parameters
    ----------
    params : GameParameters
        The game (its ratios exactly).
    width : number
        Relative half-width, ``0 <= width < 1``.

    Returns
    -------
    tuple
        ``((rho_v_lo, rho_v_hi), (rho_d_lo, rho_d_hi))`` as fractions; ``rho_v_hi`` is at most ``(1 + rho_v) / 2``.
    """
    num, w = _num(params), _frac(width)
    if not 0 <= w < 1:
        raise ValueError(f"width must lie in [0, 1), got {w}")
    rv, rd = num["rho_v"], num["rho_d"]
    return (rv * (1 - w), min(rv * (1 + w), (1 + rv) / 2)), (rd * (1 - w), rd * (1 + w))


# ----- the exact identities (every parameter symbolic) -----------------------------------------------------
def _trig_zero(expr, *angles) -> bool:
    """The half-angle test of the TS certificate (one home: :mod:`verify.paper.certify.lemma10`), as a ``bool``."""
    return bool(lemma10._trig_zero(expr, *angles))


def _identity_7_rhs():
    """The right side of identity (7): ``b sin s cos s (l cos s + b rho_v sin s) + x (x + b)``, ``x`` of Eq. (9)."""
    n, c = sp.sin(s), sp.cos(s)
    X = transition_surface().x
    return b * n * c * (l * c + b * rho_v * n) + X * (X + b)


@lru_cache(maxsize=None)
def polar_identities() -> dict[str, bool]:
    """The exact identities (1)-(7) of the polar description (module docstring), every parameter symbolic.

    Returns
    -------
    dict
        Statement -> ``True`` when SymPy proves it (half-angle substitution or ``simplify`` to 0), ``False``
        otherwise (not proven).
    """
    X, Y = retro_path().forward
    T = transition_surface()
    lam = Ve * tau / l
    yc = l * Vp / Ve
    C, B = x**2 + y**2 - l**2, y * Vp - l * Ve
    q = x**2 + (y - Vp * tau) ** 2 - (l - Ve * tau) ** 2
    on = {x: X, y: Y}
    g_sw = b * (y - Vp * tau) - Vp * tau * x
    g_up = (y - Vp * tau) - (Ve / Vp) * (l - Ve * tau)
    taus = b * sp.cos(s) / (Vp * sp.sin(s))
    sc = sp.atan(rho_v * b / l)
    xs, ys = T.x, T.y
    W = sp.diff(xs, s) * ys - xs * sp.diff(ys, s)
    return {
        "(1) the path of Eq. (11) from P(s) is (1 - lambda) P(s) + lambda Q, lambda = Ve tau / l, Q = (0, l Vp / Ve)":
            sp.expand(X - (1 - lam) * l * sp.sin(s)) == 0 and sp.expand(Y - ((1 - lam) * l * sp.cos(s) + lam * yc)) == 0,
        "(2) classify's quadratic C - 2 B tau + (Vp^2 - Ve^2) tau^2 is |Z - (0, Vp tau)|^2 - (l - Ve tau)^2, and it "
        "vanishes on the path": sp.expand(q - (C - 2 * B * tau + (Vp**2 - Ve**2) * tau**2)) == 0
                                and _trig_zero(q.subs(on, simultaneous=True), s),
        "(3) on the path dq/dtau = 2 (l - Ve tau)(Ve - Vp cos s)":
            _trig_zero(sp.diff(q, tau).subs(on, simultaneous=True) - 2 * (l - Ve * tau) * (Ve - Vp * sp.cos(s)), s),
        "(4) on the path g_sw = (l - Ve tau)(b cos s - Vp tau sin s) and g_up = (l - Ve tau)(cos s - Ve/Vp)":
            _trig_zero(g_sw.subs(on, simultaneous=True) - (l - Ve * tau) * (b * sp.cos(s) - Vp * tau * sp.sin(s)), s)
            and _trig_zero(g_up.subs(on, simultaneous=True) - (l - Ve * tau) * (sp.cos(s) - Ve / Vp), s),
        "(5) the TS of Eq. (9) is the path at tau_s(s) = b cos s / (Vp sin s)":
            all(_trig_zero(e - f.subs(tau, taus).subs(Ve, rho_v * Vp), s) for e, f in ((T.x, X), (T.y, Y))),
        "(6) tau_s(s_c) = l / Ve and d tau_s / ds = -b / (Vp sin^2 s) < 0":
            sp.simplify(taus.subs(s, sc) - l / (rho_v * Vp)) == 0 and sp.simplify(sp.diff(taus, s) + b / (Vp * sp.sin(s) ** 2)) == 0,
        "(7) sin^2 s (x' y - x y') = b sin s cos s (l cos s + b rho_v sin s) + x (x + b) on the TS":
            _trig_zero(sp.sin(s) ** 2 * W - _identity_7_rhs(), s),
    }


def _barrier_identities(radius=None, start=None, end=None) -> dict[str, bool]:
    """Identity (8): the BS of Lemma 7 (``start``, ``end``, ``radius``, default ``derivations.paths.barrier()``)."""
    if radius is None and start is None and end is None:
        return dict(_barrier_identities_default())
    return _barrier_identities_of(radius, start, end)


@lru_cache(maxsize=None)
def _barrier_identities_default() -> tuple:
    return tuple(_barrier_identities_of(None, None, None).items())


def _barrier_identities_of(radius, start, end) -> dict[str, bool]:
    B, T = barrier(), transition_surface()
    radius = B.radius if radius is None else sp.sympify(radius)
    start = B.start if start is None else tuple(map(sp.sympify, start))
    end = B.end if end is None else tuple(map(sp.sympify, end))
    S = sp.acos(rho_v)
    sub = {Ve: rho_v * Vp}

    def z(e):
        return sp.simplify(sp.sympify(e).subs(sub)) == 0
    return {
        "(8) the BS starts at the BUP P(S) and ends at X(S), the TS end":
            all(z(a - b_) for a, b_ in zip(start, (l * sp.sin(S), l * sp.cos(S))))
            and all(z(a - b_.subs(s, S)) for a, b_ in zip(end, (T.x, T.y))),
        "(8) r_B(phi) of Eq. (A.3) is the line through P(S) and Q: r_B(phi) cos(phi - S) = l, and <Q, n_S> = y_c cos S = l":
            z(radius * (sp.sin(phi) * sp.sin(S) + sp.cos(phi) * sp.cos(S)) - l) and z((l / rho_v) * sp.cos(S) - l),
    }


# ----- the exact classify predicate, in Arb ----------------------------------------------------------------
def arb_region(num: Mapping, x: Number, y: Number) -> int | None:
    """The region ``Partition.classify`` assigns to a quadrant-I state, evaluated rigorously (exact + Arb).

    The same tests as :meth:`verify.paper.game.partition.Partition._classify_block`, in exact rationals where they
    are rational (``C``, ``B``, the discriminant) and in Arb balls where the square root enters.

    Parameters
    ----------
    num : mapping
        ``l``, ``b``, ``Vp``, ``V`` as exact rationals (``Fraction``).
    x, y : number
        The state (exact rationals; floats are taken exactly), ``x >= 0``, ``y >= 0``.

    Returns
    -------
    int or None
        A region code (``CAPTURED``, ``REGION_I``, ``US``, ``ROTATE``, ``DS``), or ``None`` when an
        enclosure straddles a test's threshold.
    """
    X, Y = Fraction(x), Fraction(y)
    if X < 0 or Y < 0:
        raise ValueError("arb_region is for quadrant I (x >= 0, y >= 0)")
    L, B_, Vp_, V = (num[k] for k in ("l", "b", "Vp", "V"))
    r2 = X * X + Y * Y
    if r2 <= L * L:
        return CAPTURED
    if X == 0:
        return US if Y >= L * Vp_ / V else REGION_I
    if Y == 0:
        return DS
    Bq, C = Y * Vp_ - L * V, r2 - L * L
    disc = Bq * Bq - (Vp_ * Vp_ - V * V) * C
    if Bq <= 0 or disc < 0:
        return ROTATE
    q = lambda v: arb(fmpq(v.numerator, v.denominator))  # noqa: E731
    tau = q(C) / (q(Bq) + q(disc).sqrt())
    reach = q(L) - q(V) * tau
    g_sw = q(B_) * (q(Y) - q(Vp_) * tau) - q(Vp_) * tau * q(X)
    g_up = (q(Y) - q(Vp_) * tau) - q(V / Vp_) * reach
    tests = []
    for val, strict in ((reach, False), (g_sw, True), (g_up, False)):
        if (val > 0) if strict else (val >= 0):
            tests.append(True)
        elif (val <= 0) if strict else (val < 0):
            tests.append(False)
        else:
            tests.append(None)
    if False in tests:
        return ROTATE
    return REGION_I if all(tests) else None


def _ball(v: Fraction) -> arb:
    return arb(fmpq(v.numerator, v.denominator))


class _TS:
    """The TS of Eq. (9) at exact parameters, in Arb: angle, radius, and ``r_TS(phi)`` by rigorous bisection."""

    def __init__(self, num: dict):
        T = transition_surface()
        sub = {l: _R(num["l"]), b: _R(num["b"]), rho_v: _R(num["rho_v"])}
        self.fx = ArbFunction.from_sympy(T.x.subs(sub), [s], gradient=False)
        self.fy = ArbFunction.from_sympy(T.y.subs(sub), [s], gradient=False)
        rv, rd = _R(num["rho_v"]), _R(num["rho_d"])
        self.sc, self.S = enclosure(sp.atan(rv * rd), sp.acos(rv))
        self.phi_TS = self.angle(self.S)

    def angle(self, s: arb) -> arb:
        return (self.fx.value(s) / self.fy.value(s)).atan()

    def radius_at(self, phi: arb, steps: int = 60) -> arb | None:
        """An enclosure of ``r_TS(phi)`` (valid once the TS angle is proven increasing), ``None`` if undecided."""
        if not (phi > 0 and phi < self.phi_TS):
            return None
        lo, hi = self.sc, self.S      # theta(s_c) = 0 < phi < phi_TS = theta(S): the crossing lies between
        for _ in range(steps):
            mid = (lo + hi) / 2       # a thin ball; the comparisons below hold for all of it
            th = self.angle(mid)
            if th < phi:
                lo = mid
            elif th > phi:
                hi = mid
            else:
                break
        band = arb.union(lo, hi)
        xx, yy = self.fx.value(band), self.fy.value(band)
        return (xx * xx + yy * yy).sqrt()


def _claimed_region(num: dict, x: Fraction, y: Fraction, ts: _TS, phi_ts_claim: arb, rb: ArbFunction) -> int | None:
    """The region of the polar description built from claimed pieces (``phi_TS``, ``r_B``) at a quadrant-I state."""
    L = num["l"]
    if x * x + y * y <= L * L or x == 0 or y == 0:
        return arb_region(num, x, y)          # the axes and the disc: the same conventions on both sides
    ph = (_ball(x) / _ball(y)).atan()
    r = _ball(x * x + y * y).sqrt()
    if ph <= phi_ts_claim:
        rts = ts.radius_at(ph)
        if rts is None:
            return None
        return REGION_I if r < rts else ROTATE if r > rts else None
    if ph > phi_ts_claim and ph <= ts.S:
        rbv = rb.value(ph)
        return REGION_I if r <= rbv else ROTATE if r > rbv else None
    if ph > ts.S:
        return ROTATE
    return None


def _state(r: float, ph: float) -> tuple[Fraction, Fraction]:
    return Fraction(r * math.sin(ph)), Fraction(r * math.cos(ph))


def _surfaces(num: dict):
    return SingularSurfaces(float(num["l"]), float(num["b"]), float(num["Vp"]), float(num["V"]))


def _polar_witness(num: dict, radius_expr, end_xy, n: int = 24) -> dict | None:
    """A rational state where the polar description with the claimed ``r_B`` / BS end and ``classify`` differ, rigorously."""
    sub = {l: _R(num["l"]), b: _R(num["b"]), Vp: _R(num["Vp"]), Ve: _R(num["V"])}
    rb_e = sp.sympify(radius_expr).subs(sub)
    xe, ye = (sp.sympify(e).subs(sub) for e in end_xy)
    ts = _TS(num)
    (pts_claim,) = enclosure(sp.atan(xe / ye))
    rb = ArbFunction.from_sympy(rb_e, [phi], gradient=False)
    rbf = sp.lambdify(phi, rb_e, "math")
    Sf, pts_f = float(ts.S.mid()), float(pts_claim.mid())
    surf = _surfaces(num)
    angles = [Sf * k / (n + 1) for k in range(1, n + 1)]
    angles += [pts_f + w * (surf.phi_TS - pts_f) for w in (0.25, 0.5, 0.75)]    # between the claimed and true phi_TS
    for ph in angles:
        if not 0 < ph < Sf:
            continue
        claimed = float(rbf(ph)) if ph > pts_f or ph >= surf.phi_TS else float(surf.ts_radius(ph))
        true = _boundary_radius(surf, ph)
        radii = [rad * (1 + sgn * 2.0 ** -j) for rad in (claimed, true) for j in (5, 9, 13) for sgn in (-1, 1)]
        radii += [(claimed + true) / 2, float(rbf(ph)) * (1 - 2.0 ** -9)]
        for rad in radii:
            xq, yq = _state(rad, ph)
            if xq <= 0 or yq <= 0:
                continue
            truth = arb_region(num, xq, yq)
            claim = _claimed_region(num, xq, yq, ts, pts_claim, rb)
            if truth is not None and claim is not None and (truth in STRAIGHT) != (claim in STRAIGHT):
                return {"x": str(xq), "y": str(yq), "phi": f"{ph:.12g}", "r": f"{math.hypot(float(xq), float(yq)):.12g}",
                        "classify": "straight" if truth in STRAIGHT else "rotate",
                        "claimed_polar_description": "straight" if claim in STRAIGHT else "rotate"}
    return None


# ----- the polar description ---------------------------------------------------------------------------------
def _ts_angle_certificate(num: dict, max_boxes: int):
    """Arb: identity (7)'s right side > 0 for s = s_c + u (S - s_c), u in [0, 1] (the exact arc [s_c, S]); with the
    part of the arc it covers (``covers``, in the arc's own coordinate: :func:`~verify.paper.certify.needs.arc_fraction`)."""
    u = sp.Symbol("u", real=True)
    rv, rd = _R(num["rho_v"]), _R(num["rho_d"])
    sc, S = sp.atan(rv * rd), sp.acos(rv)
    su = sc + u * (S - sc)
    R = _identity_7_rhs().subs({l: _R(num["l"]), b: _R(num["b"]), rho_v: rv}).subs(s, su)
    c = prove_positive(ArbFunction.from_sympy(R, [u]), {"u": (0, 1)}, max_boxes=max_boxes)
    # from the box the prover ran (its recorded domain), not the one asked for: a shrunk range shows
    c.covers = ([{"w": arc_fraction(su, u, sp.atan(rv * rd), sp.acos(rv), [u], c.domain, at=tuple(c.domain["u"]))}]
                if c.verdict is True else [])
    return c


def _root_test(params, num: dict) -> dict:
    """``verify.paper.certify.lemma10.ts_segment_certificate`` once per exact parameters and process (a summary)."""
    def build():
        c = lemma10.ts_segment_certificate(params)
        return {"proven": bool(c.get("proven")), "reason": c.get("reason", ""), "boxes": int(c.get("boxes", 0) or 0),
                "seconds": float(c.get("seconds", 0.0)), "statement": c.get("statement", ""), "witness": c.get("witness")}
    return _memo(("root-test", _key(num)), build)


def polar_description_certificate(params, *, root_test: bool = True, max_boxes: int = 20_000, barrier_radius=None,
                                  barrier_end=None) -> dict:
    """Certify that ``Partition.classify`` (exact arithmetic) is the polar description of Theorem 3 at ``params``.

    The statement and proof are in the module docstring: in quadrant I, ``r > l``, straight iff
    ``0 < phi <= phi_TS`` and ``r < r_TS(phi)``, or ``phi_TS < phi <= S`` and ``r <= r_B(phi)``; the TS is a
    radial graph over ``[0, phi_TS]``, the BS over ``[phi_TS, S]``, and they meet only at ``X(S)``. Exact
    SymPy identities (symbolic in every parameter), the exact open-barrier test ``s_c < S`` and one Arb
    inequality (identity (7) ``> 0`` on ``[s_c, S]``); with ``root_test`` also ``min R_phi = r_TS(phi)``
    (:func:`verify.paper.certify.lemma10.ts_segment_certificate`), so the printed ``r_phi`` (Lemma 4) is ``r_TS``.
    Memoized per exact parameters within a process (without overrides).

    Parameters
    ----------
    params : GameParameters
        The game, taken exactly (``params.exact()``).
    root_test : bool
        Also certify ``min R_phi = r_TS(phi)`` on ``[0, phi_TS]`` (the printed law's ``r_phi``).
    max_boxes : int
        Budget of the Arb branch-and-bound.
    barrier_radius, barrier_end : sympy expressions, optional
        Replace ``r_B(phi)`` of Eq. (A.3) / the BS end ``X(S)`` (symbols of :mod:`derivations.symbols`): for tests,
        a deliberately wrong boundary, which must not be proven.

    Returns
    -------
    dict
        ``proven``, ``verdict`` (``"proven"``, ``"refuted"``, ``"undecided"``), ``reason``, ``statement``,
        ``domain``, ``identities``, ``open_barrier``, ``ts_angle`` (the Arb certificate), ``root_test``,
        ``boxes``, ``seconds``, ``witness`` (a rigorous state where the claimed description and ``classify``
        differ), ``detail`` (one paragraph for a method's detail), ``kind`` (``"point"``).
    """
    num = _num(params)
    if barrier_radius is None and barrier_end is None:
        return _memo(("polar", _key(num), root_test, max_boxes),
                     lambda: _polar_certificate(params, num, root_test, max_boxes, None, None))
    return _polar_certificate(params, num, root_test, max_boxes, barrier_radius, barrier_end)


def _polar_certificate(params, num, root_test, max_boxes, barrier_radius, barrier_end) -> dict:
    t0 = time.perf_counter()
    rv, rd = num["rho_v"], num["rho_d"]
    dom = {"l": str(num["l"]), "b": str(num["b"]), "Vp": str(num["Vp"]), "Ve": str(num["V"]),
           "region": "quadrant I, r > l (the axes, the disc, the other quadrants: the shared conventions)"}
    statement = ("Partition.classify (exact arithmetic) = the polar description: quadrant I, r > l, straight iff "
                 "(0 < phi <= phi_TS and r < r_TS(phi)) or (phi_TS < phi <= S and r <= r_B(phi)); the TS and the BS are "
                 "radial graphs over [0, phi_TS] and [phi_TS, S] meeting only at X(S), so the curve Y + UP + BS + TS is "
                 "simple, closed and star-shaped from the origin and bounds R_S" + (
                     "; and min R_phi = r_TS(phi) on [0, phi_TS] (the printed r_phi of Lemma 4)" if root_test else ""))
    out = {"kind": "point", "statement": statement, "domain": dom, "open_barrier": _open_barrier(rv, rd),
           "witness": None, "boxes": 0, "root_test": None}
    if not out["open_barrier"]:
        out.update(proven=False, verdict="undecided", identities={}, ts_angle=None,
                   reason=(f"the barrier closes (rho_v^4 rho_d^2 + rho_v^2 = {rv**4 * rd**2 + rv**2} >= 1, exact): s_c >= S, "
                           "there is no TS and the polar description of Theorem 3 does not apply"),
                   seconds=time.perf_counter() - t0)
        out["detail"] = f"not proven: {out['reason']}"
        return out
    B = barrier()
    ids = {**polar_identities(), **_barrier_identities(barrier_radius, None, barrier_end)}
    cert = _ts_angle_certificate(num, max_boxes)
    out["identities"] = {k: ("proved" if v else "not proved") for k, v in ids.items()}
    out["ts_angle"] = cert.to_evidence()
    out["boxes"] = cert.boxes
    geometric = all(ids.values()) and cert.verdict is True
    rt = _root_test(params, num) if root_test else None
    out["root_test"] = rt
    if rt:
        out["boxes"] += rt["boxes"]
    witness = None
    if not geometric and cert.verdict is True:
        # the claimed boundary is not the partition's: look for a rigorous state where they differ
        witness = _polar_witness(num, B.radius if barrier_radius is None else barrier_radius,
                                 B.end if barrier_end is None else barrier_end)
    elif cert.verdict is False:
        witness = {"s_parameter_u": cert.witness, "value": cert.witness_value}
    proven = geometric and (rt is None or rt["proven"])
    bad = [k for k, v in ids.items() if not v]
    if proven:
        verdict, reason = "proven", "every identity, the open barrier and the Arb inequality hold" + (
            ", and the TS segment certificate" if rt else "")
    elif witness is not None and cert.verdict is not False:
        verdict, reason = "refuted", "the claimed boundary differs from classify's at a rigorous state (witness)"
    elif cert.verdict is False:
        verdict, reason = "refuted", f"identity (7) <= 0 at a rigorous point: {cert.witness} ({cert.witness_value})"
    else:
        parts = ([f"not proved: {'; '.join(bad)}"] if bad else []) + (
            [f"Arb: {cert.reason}"] if cert.verdict is not True else []) + (
            [f"TS segment certificate: {rt['reason']}"] if rt and not rt["proven"] else [])
        verdict, reason = "undecided", "; ".join(parts) + ("; no rigorous counterexample found" if bad else "")
    out.update(proven=proven, verdict=verdict, reason=reason, witness=witness, seconds=time.perf_counter() - t0)
    # identity (7) > 0 is needed on the whole TS arc [s_c, S] (w in [0, 1]; the TS segment part has its own record)
    out["needs"], out["covers"] = {"w": ["0", "1"]}, getattr(cert, "covers", [])
    out["detail"] = _polar_detail(out, num)
    return out


def _polar_detail(c: dict, num: dict) -> str:
    ta = c.get("ts_angle") or {}
    rt = c.get("root_test")
    if c["verdict"] != "proven":
        return f"not proven ({c['verdict']}): {c['reason']}" + (f"; witness {c['witness']}" if c.get("witness") else "")
    return (f"parameters exactly (l, b, Vp, Ve) = ({num['l']}, {num['b']}, {num['Vp']}, {num['V']}): Partition.classify in "
            f"exact arithmetic is the polar description (quadrant I, r > l: straight iff 0 < phi <= phi_TS and r < r_TS(phi), "
            f"or phi_TS < phi <= S and r <= r_B(phi)). {len(c['identities'])} exact SymPy identities (classify's quadratic and "
            "tests on the straight paths P(s) -> Q, the TS as the paths at tau_s, r_B as the line P(S) Q), the open barrier "
            f"s_c < S exactly (rho_v^4 rho_d^2 + rho_v^2 = {num['rho_v']**4 * num['rho_d']**2 + num['rho_v']**2} < 1) and, by Arb "
            f"({ta.get('boxes')} boxes), sin^2 s (x'y - xy') > 0 on [s_c, S]: the TS angle increases, each ray phi in [0, phi_TS] "
            "meets the TS once and each ray in (phi_TS, S] the BS once, the two meet only at X(S); the boundary is a simple "
            "closed star-shaped curve"
            + (f"; and min R_phi = r_TS(phi) on [0, phi_TS] (TS segment certificate, {rt['boxes']} boxes), so the printed "
               "r_phi of Lemma 4 is r_TS" if rt else "")
            + f" ({c['seconds']:.2f} s)")


def _box_frac(box) -> tuple[Fraction, Fraction]:
    lo, hi = (_frac(v) for v in box)
    if lo > hi:
        raise ValueError(f"empty box [{lo}, {hi}]")
    return lo, hi


def polar_description_box_certificate(rho_v: tuple, rho_d: tuple, *, root_test: bool = True,
                                      max_boxes: int = 50_000) -> dict:
    """The polar description for every ``(rho_v, rho_d)`` in a box (every ``l``, ``b``, ``Vp`` with those ratios).

    The identities are symbolic in every parameter; the parameter-dependent steps are ``s_c < S`` (exact at
    the upper corner: ``rho_v^4 rho_d^2 + rho_v^2`` increases in both) and identity (7) ``> 0`` for ``s`` in
    ``[s_c, S]`` (Arb over ``(u, rho_v, rho_d)``, ``s = s_c + u (S - s_c)``, ``l = 1``: the geometry is
    scale-invariant). With ``root_test`` the TS segment certificate over the box
    (``verify.paper.certify.lemma10.ts_segment_box_certificate``) is required too; if that function is not
    available the result is undecided and says so.

    Parameters
    ----------
    rho_v, rho_d : (lo, hi)
        The box (exact rationals, decimal strings or floats at their shortest decimal); ``0 < rho_v < 1``.
    root_test : bool
        Require ``min R_phi = r_TS(phi)`` over the box as well.
    max_boxes : int
        Budget of each branch-and-bound.

    Returns
    -------
    dict
        As :func:`polar_description_certificate`, ``kind`` ``"parameter-box"`` and ``box``.
    """
    rv, rd = _box_frac(rho_v), _box_frac(rho_d)
    return _memo(("polar-box", rv, rd, root_test, max_boxes), lambda: _polar_box(rv, rd, root_test, max_boxes))


def _polar_box(rv, rd, root_test, max_boxes) -> dict:
    t0 = time.perf_counter()
    box = {"rho_v": [str(rv[0]), str(rv[1])], "rho_d": [str(rd[0]), str(rd[1])]}
    out = {"kind": "parameter-box", "box": box, "domain": dict(box), "witness": None, "boxes": 0, "root_test": None,
           "statement": ("for every (rho_v, rho_d) in the box: Partition.classify (exact arithmetic) = the polar description "
                         "(TS and BS radial graphs meeting only at X(S))"
                         + ("; and min R_phi = r_TS(phi) on [0, phi_TS]" if root_test else ""))}
    if not (0 < rv[0] and rv[1] < 1 and rd[0] > 0):
        raise ValueError(f"the box must satisfy 0 < rho_v < 1 and rho_d > 0: {box}")
    corner = rv[1] ** 4 * rd[1] ** 2 + rv[1] ** 2
    out["open_barrier"] = corner < 1
    if corner >= 1:
        out.update(proven=False, verdict="undecided", witness={"rho_v": str(rv[1]), "rho_d": str(rd[1])},
                   reason=(f"the box leaves the open side: at its corner (rho_v, rho_d) = ({rv[1]}, {rd[1]}) the barrier "
                           f"closes (rho_v^4 rho_d^2 + rho_v^2 = {corner} >= 1, exact), there is no TS and the polar "
                           "description does not apply"), seconds=time.perf_counter() - t0)
        out["detail"] = out["reason"]
        return out
    u, a, d = sp.symbols("u a d", positive=True)
    sc, S = sp.atan(a * d), sp.acos(a)
    R = _identity_7_rhs().subs({l: 1, b: d, rho_v: a}).subs(s, sc + u * (S - sc))
    cert = prove_positive(ArbFunction.from_sympy(R, [u, a, d]), {"u": (0, 1), "a": rv, "d": rd}, max_boxes=max_boxes)
    # identity (7) > 0 is needed on the TS arc [s_c, S] (w in [0, 1]) for every (rho_v, rho_d) of the asked box
    out["needs"] = {"w": ["0", "1"], "rho_v": [str(rv[0]), str(rv[1])], "rho_d": [str(rd[0]), str(rd[1])]}
    out["covers"] = ([{"w": arc_fraction(sc + u * (S - sc), u, sp.atan(a * d), sp.acos(a), [u, a, d], cert.domain,
                                         at=tuple(cert.domain["u"])),
                       "rho_v": list(cert.domain["a"]), "rho_d": list(cert.domain["d"])}] if cert.verdict is True else [])
    ids = {**polar_identities(), **_barrier_identities()}
    out["identities"] = {k: ("proved" if v else "not proved") for k, v in ids.items()}
    out["ts_angle"] = cert.to_evidence()
    out["boxes"] = cert.boxes
    rt = None
    if root_test:
        fn = getattr(lemma10, "ts_segment_box_certificate", None)
        if fn is None:
            rt = {"proven": False, "reason": "not available: verify.paper.certify.lemma10.ts_segment_box_certificate is not defined"}
        else:
            c = fn(rho_v=(rv[0], rv[1]), rho_d=(rd[0], rd[1]), max_boxes=max_boxes)
            rt = {"proven": bool(c.get("proven")), "reason": c.get("reason", ""), "boxes": int(c.get("boxes", 0) or 0),
                  "seconds": float(c.get("seconds", 0.0)), "box": c.get("box")}
            out["boxes"] += rt["boxes"]
        out["root_test"] = rt
    geometric = all(ids.values()) and cert.verdict is True
    proven = geometric and (rt is None or rt["proven"])
    if proven:
        verdict, reason = "proven", "identities, the corner's open barrier and the Arb inequality over the box hold" + (
            ", and the TS segment box certificate" if rt else "")
    elif cert.verdict is False:
        verdict, reason = "refuted", f"identity (7) <= 0 at a rigorous point {cert.witness} ({cert.witness_value})"
        out["witness"] = cert.witness
    else:
        parts = ([f"Arb: {cert.reason}"] if cert.verdict is not True else []) + (
            [f"TS segment box certificate: {rt['reason']}"] if rt and not rt["proven"] else []) + (
            ["an identity is not proved"] if not all(ids.values()) else [])
        verdict, reason = "undecided", "; ".join(parts)
    out.update(proven=proven, verdict=verdict, reason=reason, seconds=time.perf_counter() - t0)
    out["detail"] = (f"box rho_v in [{rv[0]}, {rv[1]}], rho_d in [{rd[0]}, {rd[1]}]: " + (
        f"the geometric part holds over the box (open barrier at the corner, exact: {corner} < 1; identity (7) > 0 by Arb, "
        f"{cert.boxes} boxes)" + (f"; the TS segment box certificate ({rt['boxes']} boxes)" if rt else "")
        + f" ({out['seconds']:.2f} s)" if proven else reason))
    return out


def _boundary_radius(surf, ph: float) -> float:
    return float(surf.ts_radius(ph)) if ph <= surf.phi_TS else float(surf.barrier_radius(ph))


# ----- the image law's reduction to the polar description ------------------------------------------------------
def image_law_reduction(ks: Mapping[str, sp.Expr]) -> dict[str, bool]:
    """The exact facts that make an image law the polar description composed with ``g`` (Theorem 3's reduction).

    Lemma 3 (``g'`` has the sign of ``xi + psi``), Proposition 3 (``(x_bar, y_bar) = lambda (x, y)``,
    ``lambda > 0``, so ``phi_bar = phi`` and the quadrant is kept) and ``xi + psi > 0`` for each camera: then
    ``r < r_TS(phi)`` iff ``g(r) < g(r_TS(phi))``, ``r <= r_B(phi)`` iff ``g(r) <= g(r_B(phi))``, and so on for ``l``
    and ``y_c``, in exact arithmetic and for every state.

    Parameters
    ----------
    ks : mapping
        Camera name -> its exact ``xi + psi`` (a SymPy number).

    Returns
    -------
    dict
        Fact -> ``True`` (proved) / ``False`` (not proved).
    """
    R, P = radial_map(), projection()
    lam = P.scale.subs(sp.Symbol("xi", real=True), xi_unit)
    return {
        "g'(r) = (xi+psi)(xi z0^2 - z0 sqrt(r^2+z0^2)) / (sqrt(r^2+z0^2)(xi sqrt(r^2+z0^2) - z0)^2) (exact)":
            sp.simplify(R.dg_factored_residual) == 0,
        "xi z0^2 - z0 sqrt(r^2+z0^2) > 0 and xi sqrt(r^2+z0^2) - z0 > 0 (xi >= 0, z0 < 0): g strictly increasing iff xi+psi > 0":
            bool(R.core_positive and R.denominator_positive),
        "(x_bar, y_bar) = lambda (x, y) with lambda > 0 for xi + psi > 0: phi_bar = phi and sign(x_bar) = sign(x), sign(y_bar) = sign(y)":
            bool(lam.is_positive),
        **{f"xi + psi = {v} > 0 for the {n} camera (exact, printed table)": bool(sp.sympify(v).is_positive) for n, v in ks.items()},
    }


def as_record(cert: Mapping, method: str) -> dict:
    """The :func:`verify.prover.record.certificate_record` of a certificate of this module, for ``method``.

    Parameters
    ----------
    cert : mapping
        A result of :func:`polar_description_certificate`, :func:`polar_description_box_certificate`,
        :func:`inclusion_range_certificate`, :func:`inclusion_box_certificate` or :func:`inclusion_certificate`.
    method : str
        The claim's method that reports it.

    Returns
    -------
    dict
        The record (kind, statement, domain, verdict, boxes, seconds, witness, and the reason).
    """
    extra = {"reason": cert.get("reason", "")}
    if cert.get("box"):
        extra["box"] = cert["box"]
    return certificate_record(method, cert["kind"], cert["statement"], cert["domain"], cert["verdict"],
                              boxes=cert.get("boxes", 0), seconds=cert.get("seconds", 0.0), witness=cert.get("witness"),
                              proof=cert, needs=cert.get("needs"), covers=cert.get("covers"), **extra)

"""A rigorous upper bound on the value on the y-axis: the tracking pursuer's guarantee ``U(y)`` in Arb (issue 29).

:mod:`derivations.tracking` proves that the pursuer which tracks the evader on the axis down to ``y_c`` and then drives
straight captures every evader from ``(0, y)`` by ``U(y)``; the strategy reads the evader's current velocity (an
Elliott-Kalton non-anticipative strategy), so ``U`` bounds the upper value, which equals the value because Isaacs'
condition holds (Eq. (1) separates the players). Here its hypotheses are checked exactly at the run's rational
parameters and ``U`` is enclosed in an Arb ball from the derivation's closed form.

Off the axis, :func:`rotation_bound_ball` encloses the rotate-then-track pursuer's guarantee
``sup_{0 <= s <= S} [s + U(reach(s))]`` (:mod:`derivations.tracking`) by branch and bound in Arb over the turn's
length ``s``, with the mean-value form where the reach is smooth: a one-dimensional supremum, so the bound is tight to
the requested tolerance.
"""
from __future__ import annotations

from fractions import Fraction
from functools import lru_cache

import numpy as np
import sympy as sp
from flint import arb, fmpq

from derivations.paths import switching, usable_part
from derivations.symbols import Ve, Vp, b, l, rho_d, rho_v, x, y
from derivations.symbols import s as s_up
from derivations.tracking import check_holds, tracking_surface
from verify.paper.certify.exact import exact_substitution
from verify.paper.certify.reply_methods import value_lower_bound
from verify.paper.game.tracking import rotate_to_ts_upper_bound
from verify.paper.params import GameParameters
from verify.prover.arb import ArbFunction, dyadic_above, enclosure, interval, to_fmpq

__all__ = ["axis_upper_bound_ball", "tracking_hypotheses", "straight_drive_bound_ball", "rotation_bound_ball",
           "rotate_then_drive_bound_ball", "rotate_to_ts_bound_ball", "outside_region_one", "certified_bracket"]


def tracking_hypotheses(params: GameParameters, speed, y_state) -> tuple[bool, str]:
    """Check, in exact rationals, what :mod:`derivations.tracking`'s guarantee at ``(0, y_state)`` needs.

    Returns ``(holds, reason)``: the derivation's identities hold, ``0 < speed < Vp``, ``y_state >= l``, and beyond
    ``y_c = l Vp / speed`` the closing rate is positive at ``y_c`` (it increases with ``y``) and the tracking wheels
    stay in the square (``y_c >= b speed / Vp``).
    """
    T = tracking_surface()
    failed = sorted(k for k, v in T.checks.items() if not check_holds(k, v))
    if failed:
        return False, f"the derivation's identities do not hold: {failed}"
    ex = params.exact()
    L, B, P, V, Y = (Fraction(v) for v in (ex["l"], ex["b"], ex["Vp_max"], Fraction(repr(float(speed))),
                                          Fraction(repr(float(y_state)))))
    if not 0 < V < P:
        return False, f"speed must satisfy 0 < speed < Vp_max = {P}, got {V}"
    if Y < L:
        return False, f"the state (0, {Y}) lies inside the capture disc (l = {L})"
    yc = L * P / V
    if Y > yc:
        if not P * P * yc * yc > V * V * (yc * yc + B * B):
            return False, (f"the tracking pursuer does not close in at y_c = {float(yc):.6g}: Vp <= Ve sqrt(1 + b^2/y_c^2)")
        if not yc >= B * V / P:
            return False, "the tracking wheels leave the square at y_c (y_c < b Ve / Vp)"
    return True, ""


def axis_upper_bound_ball(params: GameParameters, speed, y_state, bits: int = 40) -> dict:
    """Enclose ``U(y_state)`` (:mod:`derivations.tracking`) in Arb at the exact parameters.

    Parameters
    ----------
    params : GameParameters
        Taken exactly (their shortest decimals).
    speed : float
        The evader's speed (exact at its shortest decimal).
    y_state : float
        The state ``(0, y_state)``.
    bits : int
        The dyadic rounding of the stated bound.

    Returns
    -------
    dict
        ``holds`` (the hypotheses, :func:`tracking_hypotheses`), ``reason``; when they hold ``ball`` (the Arb
        enclosure, a string), ``bound`` (a dyadic rational above it, a string: the value at ``(0, y_state)`` is at
        most this) and ``bound_float``, and ``piece`` (``straight`` up to ``y_c``, ``tracking`` beyond).
    """
    ok, why = tracking_hypotheses(params, speed, y_state)
    if not ok:
        return {"holds": False, "reason": why}
    T = tracking_surface()
    sub = {**_exact_subs(params, speed), y: sp.Rational(repr(float(y_state)))}
    y_c = T.y_c.subs(sub)
    piece = "straight" if sub[y] <= y_c else "tracking"
    expr = (T.straight_time if piece == "straight" else T.upper_bound).subs(sub)
    return {"holds": True, "reason": "", **_stated_bound(expr, bits), "piece": piece}


def _stated_bound(expr: sp.Expr, bits: int) -> dict:
    """The Arb ball of the constant ``expr``, a dyadic rational above it, and a float at or above that rational (one
    ulp up from the nearest float, so that a float comparison never sees less than the proven bound)."""
    return _stated_bound_arb(enclosure(expr)[0], bits)


def _stated_bound_arb(ball: arb, bits: int) -> dict:
    """:func:`_stated_bound` for a ball already enclosed."""
    q = dyadic_above(ball, bits)
    return {"ball": ball.str(20, radius=True), "bound": str(q), "bound_float": float(np.nextafter(float(q), np.inf))}


def _exact_subs(params: GameParameters, speed) -> dict:
    return exact_substitution(params, float(speed))


def straight_drive_bound_ball(params: GameParameters, speed, x_state, y_state, bits: int = 40) -> dict:
    """The straight drive's guarantee from ``(x_state, y_state)`` (:mod:`derivations.tracking`), where it applies.

    The state must lie in the straight set ``k |x| + Ve y <= Vp l`` with ``y >= Ve |x| / k`` (decided exactly: the
    set's condition is squared into rationals); then ``bound`` (a dyadic rational, string) is above an Arb ball of the
    guaranteed capture time. Returns ``holds: False`` with the reason otherwise.
    """
    sub = _exact_subs(params, speed)
    X, Y = sp.Rational(repr(float(abs(x_state)))), sp.Rational(repr(float(y_state)))
    L, P, V = sub[l], sub[Vp], sub[Ve]
    if not 0 < V < P:
        return {"holds": False, "reason": f"speed must satisfy 0 < speed < Vp_max = {P}, got {V}"}
    k2 = P**2 - V**2
    # k X <= P L - V Y  and  k Y >= V X, with k = sqrt(k2) > 0: both squared with their signs checked
    in_set = P * L - V * Y >= 0 and k2 * X**2 <= (P * L - V * Y) ** 2 and Y >= 0 and k2 * Y**2 >= V**2 * X**2
    if not in_set:
        return {"holds": False, "reason": "not in the straight set k |x| + Ve y <= Vp l, y >= Ve |x| / k"}
    if X**2 + Y**2 <= L**2:
        return {"holds": False, "reason": "inside the capture disc"}
    T = tracking_surface()
    return {"holds": True, "reason": "", **_stated_bound(T.straight_set_time.subs({**sub, x: X, y: Y}), bits),
            "piece": "straight set"}


def rotation_bound_ball(params: GameParameters, speed, x_state, y_state, *, tol: float = 1e-10,
                        max_intervals: int = 4000, bits: int = 40) -> dict:
    """Enclose the rotate-then-track pursuer's guarantee from ``(x_state, y_state)`` (:mod:`derivations.tracking`).

    The bound is ``sup_{0 <= s <= S} g(s)``, ``g(s) = s + U+(reach(s))`` (``U+`` is ``U``, nondecreasing, and 0
    inside the disc), over the turn's length ``S = phi_0 / (Vp/b - Ve/l)``. Branch and bound over ``s`` in Arb at the
    exact parameters: on an interval ``I`` the larger ``s`` plus ``U+`` at the reach's upper end, or (where the reach
    is smooth on ``I``) the mean-value form ``g(m) + |g'(I)| |I| / 2`` with ``g' = 1 + U'(reach) reach'`` (``U'`` the
    hull of its pieces' slopes, Lebourg's theorem across the kinks at ``l`` and ``y_c``); intervals are split until
    their bound is within ``tol (1 + g)`` of the best point value found. Where the reach is empty on ``I`` (the ray
    misses the evader's disc) ``I`` holds no alignment and bounds nothing.

    Returns
    -------
    dict
        ``holds`` and ``reason`` (the axis guarantee's hypotheses, :func:`tracking_hypotheses`, and
        ``Vp/b > Ve/l``); when they hold ``bound`` (a dyadic rational above every interval's bound, a string),
        ``bound_float`` (a float at or above it), ``best`` (the largest point value of ``g`` found: the bound is
        within ``gap`` of the supremum), ``gap``, ``s_best``, ``turn`` (``S``'s upper end), ``intervals``.
    """
    start = _turn_case(params, speed, x_state, y_state)
    if isinstance(start, dict):
        return start
    om, kappa, r0, phi0 = start
    upper_on, value_at = _axis_events(params, speed, r0, phi0, om)
    return _turn_bound(upper_on, value_at, phi0, kappa, tol, max_intervals, bits,
                       "no alignment in the turn (the ray never meets the evader's disc)")


def _turn_case(params: GameParameters, speed, x_state, y_state, refuse=None):
    """The turn's start (:func:`_turn_start`) for a turning pursuer's bound, or the record ``{"holds": False,
    "reason": ...}`` of why there is none: the axis guarantee's hypotheses (:func:`tracking_hypotheses`) at the
    state's distance, then ``refuse()`` (a reason the pursuer does not turn from there, or ``None``), then the turn's
    own conditions."""
    ok, why = tracking_hypotheses(params, speed, max(float(params.l), float(np.hypot(x_state, y_state))))
    if ok and refuse is not None:
        why = refuse()
        ok = why is None
    if not ok:
        return {"holds": False, "reason": why}
    start = _turn_start(params, speed, x_state, y_state)
    return {"holds": False, "reason": start} if isinstance(start, str) else start


def _turn_start(params: GameParameters, speed, x_state, y_state):
    """``(omega, kappa, r0, phi0)`` of a turn in place from the folded state ``(|x|, |y|)`` (exact rationals and
    balls; ``kappa = Vp/b - Ve/l``, the bearing's least rate of fall), or the reason there is no such bound."""
    sub = _exact_subs(params, speed)
    L, B, P, V = (to_fmpq(str(sub[k])) for k in (l, b, Vp, Ve))
    om, kappa = P / B, P / B - V / L
    if not kappa > 0:
        return "the turn does not gain on the evader's bearing: Vp/b <= Ve/l"
    X, Y = abs(to_fmpq(float(x_state))), abs(to_fmpq(float(y_state)))
    r0 = (arb(X) ** 2 + arb(Y) ** 2).sqrt()
    if not r0 > arb(L):
        return "the state is not outside the capture disc"
    return om, kappa, r0, arb.atan2(arb(X), arb(Y))


def _axis_events(params: GameParameters, speed, r0: arb, phi0: arb, om: fmpq, beyond_y_c: bool = False):
    """``(upper_on, value_at)`` of the alignment events for :func:`_supremum`: ``s + U+(reach(s))`` bounded on an
    interval of ``s`` by ``U+`` at the reach's upper end or the mean-value form (:func:`rotation_bound_ball`);
    ``beyond_y_c``: only alignments at ``reach >= y_c`` count (:func:`rotate_then_drive_bound_ball`)."""
    sub = _exact_subs(params, speed)
    L, P, V = (to_fmpq(str(sub[k])) for k in (l, Vp, Ve))
    reach, U_track, rate = _rotation_functions(params, speed)
    y_c, straight_rate = L * P / V, arb(1) / (arb(P) - arb(V))
    l_a, y_c_a = arb(L), arb(y_c)

    def U_plus(rho: arb) -> arb:   # U+ at an exact point (the upper end of a reach's ball)
        if rho <= l_a:
            return arb(0)
        if rho <= y_c_a:
            return (rho - l_a) * straight_rate
        return U_track.value(rho)

    def slope(rho: arb) -> arb:    # the hull of U+'s slopes over the ball rho
        lo, hi = rho.lower(), rho.upper()
        parts = []
        if lo < l_a:
            parts.append(arb(0))
        if hi > l_a and lo < y_c_a:
            parts.append(straight_rate)
        if hi > y_c_a:
            parts.append(arb(1) / rate.value(arb.union(lo if lo > y_c_a else y_c_a, hi)))
        out = parts[0]
        for q in parts[1:]:
            out = arb.union(out, q)
        return out

    def at(sball: arb) -> tuple[arb, arb] | None:   # (reach, d reach / ds) on a ball of s, None where it is empty
        d = arb(om) * sball - phi0
        rho = reach.value(sball, d, r0)
        if rho.is_nan():
            return None
        g = reach.gradient(sball, d, r0)
        return rho, g[0] + arb(om) * g[1]

    def upper_on(a: fmpq, c: fmpq) -> arb | None:
        got = at(interval(a, c))
        if got is None or (beyond_y_c and got[0].upper() < y_c_a):
            return None
        rho, drho = got
        ub = arb(c) + U_plus(rho.upper())
        m = (a + c) / 2
        gm = at(arb(m))
        if gm is not None and drho.is_finite() and rho.lower() > 0:
            gd = arb(1) + slope(rho) * drho
            mv = arb(m) + U_plus(gm[0].upper()) + max(abs(gd.lower()), abs(gd.upper())) * arb((c - a) / 2)
            if mv.upper() < ub.upper():
                ub = mv
        return ub

    def value_at(m: fmpq) -> float | None:
        gm = at(arb(m))
        if gm is None or gm[0].is_nan() or (beyond_y_c and not gm[0].lower() >= y_c_a):
            return None
        return float((arb(m) + (U_plus(gm[0].lower()) if gm[0].lower() > l_a else arb(0))).lower())

    return upper_on, value_at


def rotate_then_drive_bound_ball(params: GameParameters, speed, x_state, y_state, *, tol: float = 1e-10,
                                 max_intervals: int = 6000, bits: int = 40) -> dict:
    """Enclose the guarantee of the pursuer that turns in place until the state enters the straight set or the evader
    is on the heading beyond ``y_c`` (:func:`~verify.paper.game.tracking.rotate_then_drive_upper_bound`, derived in
    :mod:`derivations.tracking`), by the branch and bound of :func:`rotation_bound_ball` over the turn's length.

    On an interval of ``s`` the axis events are bounded as there (their reach must reach ``y_c``), the edge events
    by ``s`` plus the edge's guarantee at the lower end of the entry's ball (the guarantee falls along the edge), or
    by the mean-value form where the entry is smooth and inside the edge. States of the straight set are the straight
    drive's (:func:`straight_drive_bound_ball`): ``holds`` is false for them, with that reason. Returns the fields of
    :func:`rotation_bound_ball`.
    """
    start = _turn_case(params, speed, x_state, y_state,
                       refuse=lambda: ("in the straight set: the straight drive's guarantee applies"
                                       if straight_drive_bound_ball(params, speed, x_state, y_state)["holds"] else None))
    if isinstance(start, dict):
        return start
    om, kappa, r0, phi0 = start
    axis_upper, axis_value = _axis_events(params, speed, r0, phi0, om, beyond_y_c=True)
    entry, exit_, disc, edge_time, x_c, fall = _edge_functions(params, speed)

    def edge_upper(a: fmpq, c: fmpq) -> arb | None:
        sb = interval(a, c)
        d = disc.value(sb, phi0, r0)
        x1 = entry.value(sb, phi0, r0)
        if d.upper() < 0 or x1.is_nan() or x1.lower() > x_c or exit_.value(sb, phi0, r0).upper() < 0:
            return None
        lo = x1.lower() if x1.lower() > 0 else arb(0)
        ub = arb(c) + edge_time.value(lo)
        if d.lower() > 0 and x1.lower() > 0 and x1.upper() < x_c:      # smooth: the mean-value form
            m = (a + c) / 2
            xm = entry.value(arb(m), phi0, r0)
            dx = entry.gradient(sb, phi0, r0)[0]
            slope_ = arb(1) - fall * dx
            mv = arb(m) + edge_time.value(xm.lower()) + max(abs(slope_.lower()), abs(slope_.upper())) * arb((c - a) / 2)
            if mv.upper() < ub.upper():
                ub = mv
        return ub

    upper_on = _larger_upper(axis_upper, edge_upper)

    def value_at(m: fmpq) -> float | None:
        # a value the function (nearly) attains, for the search's termination only (the bound is the accepted
        # intervals' balls): a discriminant within rounding of 0 (a tangency) counts
        vals = [v for v in (axis_value(m),) if v is not None]
        x1, d = entry.value(arb(m), phi0, r0), disc.value(arb(m), phi0, r0)
        if d.upper() >= 0 and not x1.is_nan() and x1.upper() <= x_c:
            vals.append(float((arb(m) + edge_time.value(x1.upper() if x1.upper() > 0 else arb(0))).lower()))
        return max(vals) if vals else None

    return _turn_bound(upper_on, value_at, phi0, kappa, tol, max_intervals, bits, "no event in the turn")


def outside_region_one(params: GameParameters, speed, x_state, y_state) -> bool:
    """Whether ``(|x_state|, |y_state|)`` is proven outside Region I of ``P(speed)`` (closed), in Arb at the exact
    parameters: no straight retro-time path from the UP, ``(l - Ve tau)(sin s, cos s) + (0, Vp tau)`` with ``0 <= s
    <= S`` and ``0 <= tau <= min(l / Ve, tau_s(s))`` (:mod:`derivations.tracking`), passes through it. A path through
    ``z`` has ``tau`` a root of ``|z - (0, Vp tau)| = l - Ve tau`` and ``s = atan2(x, y - Vp tau)``; each of the two
    roots is excluded by its ``tau`` outside ``[0, l / Ve]``, its ``s`` beyond ``S`` or ``tau > tau_s(s)``."""
    sub = _exact_subs(params, speed)
    L, P, V = (to_fmpq(str(sub[k])) for k in (l, Vp, Ve))
    X, Y = abs(to_fmpq(float(x_state))), abs(to_fmpq(float(y_state)))
    k2, Bq = P * P - V * V, P * Y - V * L
    disc = Bq * Bq - k2 * (X * X + Y * Y - L * L)
    if disc < 0:
        return True
    F = _entry_arb(params, float(speed))
    sq = arb(disc).sqrt()
    for sign in (-1, 1):
        t = (arb(Bq) + sign * sq) / arb(k2)
        if t < 0 or t > arb(L / V):
            continue
        sv = arb.atan2(arb(X), arb(Y) - arb(P) * t)
        if sv > F["S"]:
            continue
        if X > 0 and t > F["time"].value(sv):
            continue
        return False
    return True


@lru_cache(maxsize=32)
def _entry_arb(params: GameParameters, speed: float) -> dict:
    """The derivation's TS (``x``, ``y``, ``time`` = ``tau_s``, in ``s``, compiled with their slopes), the UP angles
    ``S`` and ``s_c``, the barrier's ends and ``tau_s(S)``, in Arb at the exact parameters (once per game)."""
    T = tracking_surface()
    sub = _exact_subs(params, speed)
    fx, fy, ft = (ArbFunction.from_sympy(e.subs(sub), (s_up,)) for e in (*T.ts_point, T.ts_time))
    ratios = {rho_v: sub[Ve] / sub[Vp], rho_d: sub[b] / sub[l]}
    S, s_c = enclosure(usable_part().angle.subs(sub), switching().s_c.subs(ratios))
    (bx, by), (ex, ey) = (enclosure(*pt) for pt in ((c.subs(sub) for c in q) for q in T.barrier_ends))
    (t_end,) = enclosure(T.barrier_end_time.subs(sub))
    return {"x": fx, "y": fy, "time": ft, "S": S, "s_c": s_c, "bup": (bx, by), "end": (ex, ey), "end_time": t_end}


def _entry_functions(params: GameParameters, speed):
    """The entry curve of :class:`~verify.paper.game.tracking.EntryCurve` in Arb at the exact parameters: ``point``
    (a cell ``[ta, tb]`` of ``theta`` -> balls ``(x, y)`` over it, and with ``slopes`` also ``dx/dtheta, dy/dtheta,
    dT/dtheta``; a cell lies on one piece) and ``upper_time`` (``theta`` -> a ball above the straight drive's
    guarantee at every point of parameter ``>= theta``: the guarantee falls along the curve)."""
    F = _entry_arb(params, float(speed))
    fx, fy, ft, S, s_c, t_end = F["x"], F["y"], F["time"], F["S"], F["s_c"], F["end_time"]
    (bx, by), (ex, ey) = F["bup"], F["end"]
    one = fmpq(1)

    def point(ta: fmpq, tb: fmpq, slopes: bool = False) -> tuple[arb, ...]:
        if tb <= one:
            sv, ds = s_c + interval(ta, tb) * (S - s_c), S - s_c
            if not slopes:
                return fx.value(sv), fy.value(sv)
            return (fx.value(sv), fy.value(sv), fx.gradient(sv)[0] * ds, fy.gradient(sv)[0] * ds,
                    ft.gradient(sv)[0] * ds)
        w = interval(ta - one, tb - one)
        return (ex + w * (bx - ex), ey + w * (by - ey)) + ((bx - ex, by - ey, -t_end) if slopes else ())

    def upper_time(ta: fmpq) -> arb:
        if ta < one:
            sv = s_c + arb(ta) * (S - s_c)
            return ft.value(arb.union(sv, S.lower()) if sv > S.lower() else sv)   # never past S (tau_s falls)
        return t_end * (arb(1) - arb(ta - one))

    return point, upper_time


def rotate_to_ts_bound_ball(params: GameParameters, speed, x_state, y_state, *, tol: float = 1e-7,
                            max_intervals: int = 4000, bits: int = 40, mean_value: bool = True) -> dict:
    """Enclose the guarantee of the pursuer that turns in place until the state enters Region I through the TS or the
    barrier (then drives straight) or the evader is on the heading beyond ``y_c`` (then tracks)
    (:func:`~verify.paper.game.tracking.rotate_to_ts_upper_bound`, derived in :mod:`derivations.tracking`), by the
    branch and bound of :func:`rotation_bound_ball` over the turn's length.

    The state must be proven outside Region I (:func:`outside_region_one`). On an interval ``[a, c]`` of the turn
    the evader's start, as the turning pursuer sees it, lies in a ball ``Z`` (Arb's sine and cosine of the interval)
    and the evader within ``Ve c`` of it; the curve's cells, in order, are excluded where their enclosure is farther
    than that from ``Z``, down to cells of the interval's width, and the interval's bound is ``c`` plus the guarantee
    at the first cell not excluded (every point the evader can reach then lies at or after it, where the guarantee is
    smaller). That bound converges linearly in the interval's width; where a cell ``[ta, tb]`` after the excluded ones
    is proven to hold the first entry for every ``t`` of the interval as one smooth branch (``G(t, tb) < 0`` and
    ``G_theta < 0`` on the box, ``G = |P - Z(t)|^2 - (Ve t)^2``), the mean-value form ``F(m) + |F'| (c - a) / 2`` with
    ``F' = 1 - T' G_t / G_theta`` replaces it (``mean_value=False``, the benchmark's baseline, leaves it out). The axis
    events are bounded as in :func:`rotate_then_drive_bound_ball`. Returns the fields of :func:`rotation_bound_ball`.
    """
    start = _turn_case(params, speed, x_state, y_state, refuse=lambda: (
        "on the axis: the tracking pursuer's guarantee applies" if float(x_state) == 0.0 else
        None if outside_region_one(params, speed, x_state, y_state) else
        "not proven outside Region I: the straight drive's guarantee applies"))
    if isinstance(start, dict):
        return start
    om, kappa, r0, phi0 = start
    axis_upper, axis_value = _axis_events(params, speed, r0, phi0, om, beyond_y_c=True)
    point, upper_time = _entry_functions(params, speed)
    V = to_fmpq(str(_exact_subs(params, speed)[Ve]))
    # cells of theta: the finest an interval's search goes, and the midpoint's (the guarantee falls by at most a
    # few units per unit of theta, so 2^-28 moves it by about 1e-8, well below the tolerance)
    finest, fine = fmpq(1, 1 << 44), fmpq(1, 1 << 28)

    def centre(tb: arb) -> tuple[arb, arb]:
        ang = phi0 - arb(om) * tb
        return r0 * ang.sin(), r0 * ang.cos()

    def first_cell(tb: arb, rad: fmpq, eta: fmpq) -> fmpq | None:
        zx, zy = centre(tb)
        r2 = arb(rad * rad)

        def search(ta: fmpq, tc: fmpq) -> fmpq | None:
            px, py = point(ta, tc)
            if (px - zx) ** 2 + (py - zy) ** 2 > r2:
                return None
            if tc - ta <= eta:
                return ta
            m = (ta + tc) / 2
            got = search(ta, m)
            return got if got is not None else search(m, tc)

        got = search(fmpq(0), fmpq(1))
        return got if got is not None else search(fmpq(1), fmpq(2))

    def first_entry_mean_value(a: fmpq, c: fmpq, ta: fmpq, eta: fmpq) -> arb | None:
        # On [a, c] the first entry is a smooth branch theta*(t) where a cell [ta, tb] after the excluded ones holds
        # it for every t: its far end inside every disc (G(t, tb) < 0, G = |P - Z(t)|^2 - (Ve t)^2) and G strictly
        # falling along it (G_theta < 0), and its near end not inside (G(t, ta) >= 0: after excluded cells, or proven
        # at theta = 0). Then F(t) = t + T(theta*(t)) has F' = 1 - T' G_t / G_theta, and F <= F(m) + |F'| (c - a)/2.
        tb_i = interval(a, c)
        zx, zy = centre(tb_i)
        ang = phi0 - arb(om) * tb_i
        zdx, zdy = -arb(om) * r0 * ang.cos(), arb(om) * r0 * ang.sin()
        lo_r2 = arb(V * a) ** 2
        if ta == 0:
            px, py = point(ta, ta)[:2]
            if not (px - zx) ** 2 + (py - zy) ** 2 > arb(V * c) ** 2:
                return None
        width = eta
        for _ in range(24):
            tb = ta + width
            if (ta < 1 < tb) or tb > 2:
                return None
            ex_, ey_ = point(tb, tb)[:2]
            if (ex_ - zx) ** 2 + (ey_ - zy) ** 2 < lo_r2:
                break
            width *= 2
        else:
            return None
        px, py, dpx, dpy, dT = point(ta, tb, slopes=True)
        qx, qy = px - zx, py - zy
        G_th = 2 * (qx * dpx + qy * dpy)
        if not G_th < 0:
            return None
        G_t = -2 * (qx * zdx + qy * zdy) - 2 * arb(V) ** 2 * tb_i
        slope = arb(1) - dT * G_t / G_th
        m = (a + c) / 2
        tm = first_cell(arb(m), V * m, fine)
        if tm is None:
            return None
        return arb(m) + upper_time(tm) + max(abs(slope.lower()), abs(slope.upper())) * arb((c - a) / 2)

    def curve_upper(a: fmpq, c: fmpq) -> arb | None:
        eta = max(min(c - a, fmpq(1, 64)), finest)
        ta = first_cell(interval(a, c), V * c, eta)
        if ta is None:
            return None
        ub = arb(c) + upper_time(ta)
        mv = first_entry_mean_value(a, c, ta, eta) if mean_value else None
        if mv is not None and mv.upper() < ub.upper():
            ub = mv
        return ub

    upper_on = _larger_upper(axis_upper, curve_upper)

    def value_at(m: fmpq) -> float | None:
        # a value the function (nearly) attains, for the search's termination only (the bound is the accepted
        # intervals' balls): the guarantee at the end of the first finest cell within reach
        vals = [v for v in (axis_value(m),) if v is not None]
        ta = first_cell(arb(m), V * m, fine)
        if ta is not None:
            vals.append(float((arb(m) + upper_time(min(ta + fine, fmpq(2)))).lower()))
        return max(vals) if vals else None

    return _turn_bound(upper_on, value_at, phi0, kappa, tol, max_intervals, bits, "no event in the turn")


def _larger_upper(*bounds):
    """``upper_on(a, c)`` of :func:`_supremum` for several event kinds: the largest of their balls (by upper end), or
    ``None`` where none holds an event."""
    def upper_on(a: fmpq, c: fmpq) -> arb | None:
        top = None
        for f in bounds:
            v = f(a, c)
            if v is not None and (top is None or v.upper() > top.upper()):
                top = v
        return top
    return upper_on


def _edge_functions(params: GameParameters, speed):
    """The derivation's front-edge entry ``x_min(s)``, exit and discriminant, with the turning pursuer's view of the
    evader's start ``z = r (sin(phi - omega s), cos(phi - omega s))``, in ``s, phi, r``; the edge's guarantee in
    ``x``; the corner ``x_c`` (a ball); and the guarantee's fall ``Vp / (k Ve)`` per unit of ``x`` (a ball)."""
    T = tracking_surface()
    sub = _exact_subs(params, speed)
    s_ = (T.rotation_reach.free_symbols - {Ve}) & T.edge_entry.free_symbols
    (s_,) = s_
    zx, zy = sorted(T.edge_entry.free_symbols - {Ve, Vp, l, s_}, key=str)
    ph, rr = sp.symbols("phi r", real=True)
    om = sub[Vp] / sub[b]
    Z = {zx: rr * sp.sin(ph - om * s_), zy: rr * sp.cos(ph - om * s_)}
    X = (T.edge_time.free_symbols - {Ve, Vp, l}).pop()
    et = T.edge_time.subs(sub)
    (x_c,) = enclosure(T.edge_corner.subs(sub))
    (fall,) = enclosure(-sp.diff(et, X))
    return (ArbFunction.from_sympy(T.edge_entry.subs(sub).subs(Z), (s_, ph, rr)),
            ArbFunction.from_sympy(T.edge_exit.subs(sub).subs(Z), (s_, ph, rr), gradient=False),
            ArbFunction.from_sympy(T.edge_entry_discriminant.subs(sub).subs(Z), (s_, ph, rr), gradient=False),
            ArbFunction.from_sympy(et, (X,), gradient=False), x_c, fall)


def _turn_bound(upper_on, value_at, phi0: arb, kappa: fmpq, tol: float, max_intervals: int, bits: int,
                none: str) -> dict:
    """The supremum over the turn ``[0, phi0 / kappa]`` (:func:`_supremum`) as a stated bound's record."""
    S_hi = _exact_upper(phi0 / arb(kappa))
    found = _supremum(upper_on, value_at, S_hi, tol, max_intervals)
    if found is None:
        return {"holds": False, "reason": none}
    top, best, s_best, n = found
    return {"holds": True, "reason": "", **_stated_bound_arb(top, bits), "best": best, "s_best": s_best,
            "gap": float(top.upper()) - best, "turn": float(S_hi), "intervals": n,
            "budget_exhausted": n >= max_intervals}


def _supremum(upper_on, value_at, S_hi: fmpq, tol: float, max_intervals: int):
    """Branch and bound for ``sup`` over ``[0, S_hi]`` of a function given by ``upper_on(a, c)`` (a ball above it on
    ``[a, c]``, or ``None`` where the interval holds no event) and ``value_at(m)`` (a value it attains, or ``None``):
    intervals are halved until their bound is within ``tol (1 + best)`` of the best value found, or the budget is
    spent (then every interval left is taken with its bound). Returns ``(bound, best, s_best, intervals)``, the bound
    an exact point above every interval's ball, or ``None`` when no interval holds an event."""
    best, s_best = -np.inf, 0.0
    accepted: list[arb] = []
    todo = [(fmpq(0), S_hi)]
    n = 0
    while todo:
        a, c = todo.pop()
        n += 1
        ub = upper_on(a, c)
        if ub is None:
            continue
        m = (a + c) / 2
        # the midpoint, and the turn's ends (a supremum at s = 0: the state on an edge it enters at once)
        for t in (m,) + ((a,) if a == 0 else ()) + ((c,) if c == S_hi else ()):
            v = value_at(t)
            if v is not None and v > best:
                best, s_best = v, float(t)
        if a == c or float(ub.upper()) <= best + tol * (1 + abs(best)) or n >= max_intervals:
            accepted.append(ub.upper())
        else:
            todo += [(a, m), (m, c)]
    if not accepted:
        return None
    top = accepted[0]
    for u in accepted[1:]:
        top = u if u > top else top
    return top, best, s_best, n


def _exact_upper(x: arb) -> fmpq:
    """The upper end of ``x`` as an exact rational."""
    man, exp = (int(v) for v in x.upper().man_exp())
    return fmpq(man << exp) if exp >= 0 else fmpq(man, 1 << -exp)


def _rotation_functions(params: GameParameters, speed):
    """The derivation's reach (in ``s, delta, r``), ``U`` beyond ``y_c`` and the closing rate (in ``y``), compiled to
    Arb at the exact parameters."""
    T = tracking_surface()
    sub = _exact_subs(params, speed)
    s_, d_, r_ = sorted(T.rotation_reach.free_symbols - {Ve}, key=str)     # T (the time s), delta, r
    return (ArbFunction.from_sympy(T.rotation_reach.subs(sub), (s_, d_, r_)),
            ArbFunction.from_sympy(T.upper_bound.subs(sub), (y,), gradient=False),
            ArbFunction.from_sympy(T.closing_rate.subs(sub), (y,), gradient=False))


def certified_bracket(params: GameParameters, speed, x_state, y_state, *, alpha: float | None = None,
                      line_bound: float | None = None, max_boxes: int = 20_000, ts_estimate: float | None = None) -> dict:
    """The rigorous sides of the value's bracket at one state.

    * lower: the larger of the radial-flight bound ``(r - l)/(Vp - Ve)`` (:mod:`derivations.tracking`, enclosed in
      Arb) and, given the evader's line ``alpha`` and its float bound ``line_bound``, the line bound proven by
      :func:`~verify.paper.certify.reply_methods.value_lower_bound` (every pursuer control captures after it);
    * upper: on the y-axis ahead the tracking pursuer's ``U(y)`` (:func:`axis_upper_bound_ball`); elsewhere the
      smallest of the straight drive's guarantee in its set (:func:`straight_drive_bound_ball`), the
      rotate-then-track pursuer's (:func:`rotation_bound_ball`), the rotate-then-drive pursuer's
      (:func:`rotate_then_drive_bound_ball`) and the rotate-to-TS pursuer's (:func:`rotate_to_ts_bound_ball`, the
      paper's Region II play; tried where its float guarantee, ``ts_estimate`` if given (a batch of states computes
      it at once, :func:`~verify.paper.game.tracking.rotate_to_ts_upper_bound`), is below the others').

    Returns
    -------
    dict
        ``lower`` (float, rounded down from the proven rational), ``lower_by`` (``radial``/``line``), ``lower_proof``,
        ``upper`` (float or ``None``), ``upper_by``, ``upper_proof`` (the enclosures and reasons).
    """
    sub = _exact_subs(params, speed)
    X, Y = sp.Rational(repr(float(x_state))), sp.Rational(repr(float(y_state)))
    (radial,) = enclosure((sp.sqrt(X**2 + Y**2) - sub[l]) / (sub[Vp] - sub[Ve]))
    lo, lo_by, lo_proof = float(radial.lower()), "radial", {"ball": radial.str(15, radius=True)}
    # float(lower()) may round up by an ulp: step one ulp down to stay below the ball
    lo = float(np.nextafter(lo, -np.inf))
    if alpha is not None and line_bound is not None and np.isfinite(line_bound) and line_bound > lo:
        res = value_lower_bound(params, (float(x_state), float(y_state)), float(alpha), float(speed),
                                _floor_rational(lo), line_bound=float(line_bound), max_boxes=max_boxes)
        lo_proof = {"radial_ball": lo_proof["ball"], "line": res["summary"], "t_proven": res["t_proven"],
                    "boxes": res["boxes"], "seconds": round(res["seconds"], 3)}
        if res["proven"] and res["t_ok"] is not None:
            t = float(np.nextafter(float(res["t_ok"]), -np.inf))
            if t > lo:
                lo, lo_by = t, "line"
    up, up_by, up_proof = None, None, {}
    if float(x_state) == 0.0 and float(y_state) > 0:
        u = axis_upper_bound_ball(params, speed, y_state)
        if u["holds"]:
            up, up_by = u["bound_float"], f"tracking pursuer ({u['piece']})"
        up_proof = u
    else:
        u = straight_drive_bound_ball(params, speed, x_state, y_state)
        if u["holds"]:
            up, up_by = u["bound_float"], "straight drive"
        rot = rotation_bound_ball(params, speed, x_state, y_state)
        if rot["holds"] and (up is None or rot["bound_float"] < up):
            up, up_by = rot["bound_float"], "rotate-then-track pursuer"
        drive = rotate_then_drive_bound_ball(params, speed, x_state, y_state)
        if drive["holds"] and (up is None or drive["bound_float"] < up):
            up, up_by = drive["bound_float"], "rotate-then-drive pursuer"
        # the TS pursuer's enclosure costs about ten times the others': tried where its float guarantee is lower
        est = (float(rotate_to_ts_upper_bound(params, float(speed), float(x_state), float(y_state)))
               if ts_estimate is None else float(ts_estimate))
        if np.isfinite(est) and (up is None or est < up * (1 - 1e-6)):
            ts = rotate_to_ts_bound_ball(params, speed, x_state, y_state)
            if ts["holds"] and (up is None or ts["bound_float"] < up):
                up, up_by = ts["bound_float"], "rotate-to-TS pursuer"
        else:
            ts = {"holds": False, "reason": "not tried: its float guarantee is not below the best proven bound"}
        up_proof = {"straight drive": u, "rotate-then-track": rot, "rotate-then-drive": drive, "rotate-to-TS": ts}
    return {"lower": lo, "lower_by": lo_by, "lower_proof": lo_proof, "upper": up, "upper_by": up_by,
            "upper_proof": up_proof}


def _floor_rational(v: float) -> fmpq:
    """A rational at or below the float ``v`` (its exact binary value)."""
    n, d = float(v).as_integer_ratio()
    return fmpq(n, d)


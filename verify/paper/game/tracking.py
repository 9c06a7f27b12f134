"""The corrected play on the y-axis (issue 29): the tracking pursuer, its guarantee and the evader that holds it.

Everything here is :mod:`derivations.tracking` compiled to NumPy:

* :func:`axis_upper_bound`: ``U(y)``, the capture time the tracking-then-straight pursuer guarantees from ``(0, y)``
  against every evader (``(y - l)/(Vp - Ve)`` up to ``y_c``, then the tracking integral); the rigorous enclosure is
  :func:`verify.paper.certify.tracking.axis_upper_bound_ball`;
* :func:`tracking_feasible`: whether the tracking pursuer closes in beyond ``y_c`` (closing rate positive there);
* :func:`tracking_controls` and :class:`TrackingPursuer`: a state feedback for the simulator that approximates the
  tracking strategy in sampled data (the exact strategy reads the evader's velocity, an Elliott-Kalton strategy; a
  state feedback can only follow it with a high-gain turn, so its capture times approach ``U`` as the hold and the
  gain's band shrink);
* :func:`tracking_evader`: the evader's best heading against it, ``atan(b / y)`` off the axis, on the side of ``x``;
* :func:`rotation_upper_bound`: off the axis, the capture time the rotate-then-track pursuer guarantees (it turns in
  place towards the evader, then tracks): ``sup_s [s + U(reach(s))]`` over the turn's length; the rigorous enclosure
  is :func:`verify.paper.certify.tracking.rotation_bound_ball`;
* :func:`rotate_then_drive_upper_bound` and :func:`rotate_to_ts_upper_bound`: the same turn, ended when the state
  enters the straight set (its front edge) or Region I (the TS or the barrier, the paper's switch), then the straight
  drive; enclosed by :func:`~verify.paper.certify.tracking.rotate_then_drive_bound_ball` and
  :func:`~verify.paper.certify.tracking.rotate_to_ts_bound_ball`.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

from derivations.symbols import Ve, Vp, b, l, x, y
from derivations.symbols import s as s_up
from derivations.tracking import tracking_surface
from verify.paper.game.play import reduced_evader
from verify.paper.params import GameParameters, switch_limit_angle, usable_part_angle

__all__ = ["axis_upper_bound", "rotation_upper_bound", "rotate_then_drive_upper_bound", "rotate_to_ts_upper_bound",
           "entry_curve", "rotation_turn_bound", "region3_switch_time", "region3_label",
           "region3_fold_time", "straight_evader_alignment_time", "disc_alignment_is_first", "tracking_feasible", "closing_rate", "tracking_value", "tracking_rate", "straight_set", "straight_capture_time",
           "tracking_controls", "tracking_heading", "TrackingPursuer", "tracking_evader"]


@lru_cache(maxsize=None)
def _compiled():
    T = tracking_surface()
    args = (y, l, b, Vp, Ve)
    xy = (x, y, l, b, Vp, Ve)
    s, d, r = sorted(T.rotation_reach.free_symbols - {Ve}, key=str)     # T (the time s), delta, r
    zx, zy = sorted(T.edge_entry.free_symbols - {Ve, Vp, l, s}, key=str)
    X = (T.edge_time.free_symbols - {Ve, Vp, l}).pop()
    return (sp.lambdify(args, T.upper_bound, "numpy"), sp.lambdify(args, T.straight_time, "numpy"),
            sp.lambdify(args, T.closing_rate, "numpy"),
            sp.lambdify(xy, [T.straight_set, T.straight_set_lower], "numpy"),
            # the set's time with its discriminant clamped at 0: on the set's front edge it is a double root, which
            # rounding can push below 0 (outside the set it is not used)
            sp.lambdify(xy, T.straight_set_time, [{"sqrt": lambda v: np.sqrt(np.maximum(v, 0.0))}, "numpy"]),
            sp.lambdify((r, d, s, Ve), T.rotation_reach, "numpy"),
            sp.lambdify((zx, zy, s, l, Vp, Ve), [T.edge_entry, T.edge_exit, T.edge_entry_discriminant], "numpy"),
            sp.lambdify((X, l, Vp, Ve), T.edge_time, "numpy"), sp.lambdify((l, Vp, Ve), T.edge_corner, "numpy"),
            sp.lambdify(((T.region3_switch_time.free_symbols - {b, Vp}).pop(), b, Vp), T.region3_switch_time, "numpy"),
            sp.lambdify(((T.region3_label.free_symbols - {b, Vp, Ve}).pop(), b, Vp, Ve), T.region3_label, "numpy"),
            sp.lambdify(((T.region3_fold_time.free_symbols - {b, Vp, Ve}).pop(), b, Vp, Ve), T.region3_fold_time,
                        "numpy"))


def region3_switch_time(p: GameParameters, q) -> np.ndarray:
    """``(b / Vp)(pi - 2 atan(b / q))``: the retro-time up to which turning in place is Isaacs' minimizer along Region
    III's characteristic from ``(0, q)`` (:mod:`derivations.tracking`; there the reverse drive ties with the turn).

    Parameters
    ----------
    p : GameParameters
    q : array_like
        Start heights ``q >= y_c`` on the axis, any shape.

    Returns
    -------
    ndarray, the shape of ``q``
    """
    return _compiled()[9](np.asarray(q, float), p.b, p.Vp_max)


def region3_fold_time(p: GameParameters, speed: float, q) -> np.ndarray:
    """The retro-time where Region III's map ``(q, sigma) -> (x, y)`` folds along the characteristic from ``(0, q)``
    (its Jacobian, affine in ``sigma`` and negative at 0, vanishes there; :mod:`derivations.tracking`); ``inf``
    where it never does."""
    with np.errstate(invalid="ignore", divide="ignore"):
        t = _compiled()[11](np.asarray(q, float), p.b, p.Vp_max, speed)
    return np.where(t > 0, t, np.inf)


def region3_label(b: float, Vp: float, V: float, rate) -> np.ndarray:
    """The start height ``q`` of the Region III characteristic whose invariant ``(p x z) / b`` is ``rate`` (the tracking
    rate ``C(q)``, inverted in closed form, :mod:`derivations.tracking`); ``nan`` where no ``q`` has that rate."""
    with np.errstate(invalid="ignore", divide="ignore"):
        return _compiled()[10](np.asarray(rate, float), b, Vp, V)


def tracking_value(l: float, b: float, Vp: float, V: float, y) -> np.ndarray:
    """``U(y)`` of :mod:`derivations.tracking` beyond ``y_c`` as a function of the game's numbers (no checks: the
    value at ``y < y_c`` is the formula's, not the straight drive's; see :func:`axis_upper_bound`)."""
    return _compiled()[0](np.asarray(y, float), l, b, Vp, V)


def tracking_rate(l: float, b: float, Vp: float, V: float, y) -> np.ndarray:
    """``dU/dy = 1 / (Vp - V sqrt(1 + b^2/y^2))``: the value's slope along the tracking surface."""
    return 1.0 / _compiled()[2](np.asarray(y, float), l, b, Vp, V)


def closing_rate(p: GameParameters, speed: float, y) -> np.ndarray:
    """The tracking closing rate ``Vp - Ve sqrt(1 + b^2/y^2)`` at ``(0, y)`` (:mod:`derivations.tracking`)."""
    return _compiled()[2](np.asarray(y, float), p.l, p.b, p.Vp_max, speed)


def tracking_feasible(p: GameParameters, speed: float) -> bool:
    """Whether the tracking pursuer closes in everywhere beyond ``y_c = l Vp / speed`` (the closing rate decreases
    towards the axis's foot, so it is enough at ``y_c``); when it does not, :func:`axis_upper_bound` is ``inf`` beyond
    ``y_c``."""
    return bool(closing_rate(p, speed, p.l * p.Vp_max / speed) > 0)


def axis_upper_bound(p: GameParameters, speed: float, y) -> np.ndarray:
    """``U(y)`` (:mod:`derivations.tracking`): the straight drive's ``(y - l)/(Vp - Ve)`` up to ``y_c``, the tracking
    integral beyond; ``inf`` beyond ``y_c`` where :func:`tracking_feasible` fails; ``nan`` inside the capture disc.

    Parameters
    ----------
    p : GameParameters
    speed : float
        The evader's speed ``Ve`` (``0 < speed < Vp``).
    y : array_like
        Points ``(0, y)`` of the axis, any shape.

    Returns
    -------
    ndarray, the shape of ``y``
    """
    yy = np.asarray(y, float)
    U, Ts = _compiled()[:2]
    y_c = p.l * p.Vp_max / speed
    with np.errstate(invalid="ignore", divide="ignore"):
        beyond = U(np.maximum(yy, y_c), p.l, p.b, p.Vp_max, speed) if tracking_feasible(p, speed) else np.inf
        out = np.where(yy <= y_c, Ts(yy, p.l, p.b, p.Vp_max, speed), beyond)
    return np.where(yy >= p.l, out, np.nan)


def rotation_turn_bound(p: GameParameters, speed: float, x, y) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(r, phi, S)``: the distance, the bearing ``phi = atan2(|x|, |y|)`` off the nearer end of the heading line and
    the longest the rotate-then-track pursuer turns, ``S = phi / (Vp/b - Ve/l)`` (:mod:`derivations.tracking`)."""
    x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
    phi = np.arctan2(np.abs(x), np.abs(y))
    return np.hypot(x, y), phi, phi / (p.Vp_max / p.b - speed / p.l)


def rotation_upper_bound(p: GameParameters, speed: float, x, y, n: int = 257, refine: int = 60,
                         alignment: bool = False):
    """The rotate-then-track pursuer's guarantee from ``(x, y)`` (:mod:`derivations.tracking`): it turns in place
    towards the evader (towards its back for ``y < 0``) until the bearing is 0, then tracks (``U``); against every
    evader the capture comes by ``sup_{0 <= s <= S} [s + U(reach(s))]``.

    In floats: the supremum is scanned on ``n`` points of the part of ``[0, S]`` where the heading's ray can meet the
    evader's disc (``|Vp s / b - phi| <= asin(Ve S / r)``) and refined around the best by golden sections
    (``refine`` steps, relative bracket ``0.618^refine``); the rigorous enclosure is
    :func:`verify.paper.certify.tracking.rotation_bound_ball`. On the axis (``S = 0``) it is ``U(|y|)``.

    Parameters
    ----------
    p : GameParameters
    speed : float
        The evader's speed.
    x, y : array_like
        Reduced states, broadcast together (shape ``(...)``); 0 in the capture disc (captured already).
    alignment : bool
        Also return where the supremum is found: the turn's length ``s*`` and the distance ``reach(s*)`` at which the
        evader is on the heading.

    Returns
    -------
    ndarray, the states' shape (and, with ``alignment``, ``s*`` and ``reach(s*)`` of that shape)
    """
    r, phi, S = (np.ravel(v)[:, None] for v in rotation_turn_bound(p, speed, x, y))
    shape = np.broadcast(np.asarray(x), np.asarray(y)).shape

    def g(s):
        return _alignment_event(p, speed, r, phi, s, -np.inf)[0]

    top, s_top = _refined_sup(g, _alignment_window(p, speed, r, phi, S, n), refine)
    inside = r <= p.l                                         # captured already: no turn
    top, s_top = np.where(inside, 0.0, top), np.where(inside, 0.0, s_top)
    if not alignment:
        return top.reshape(shape)
    reach = np.where(inside, r, _alignment_event(p, speed, r, phi, s_top, -np.inf)[1])
    return top.reshape(shape), s_top.reshape(shape), reach.reshape(shape)


def straight_evader_alignment_time(p: GameParameters, speed: float, x, y, n: int = 361, refine: int = 40,
                                   iterations: int = 60) -> np.ndarray:
    """The rotate-then-track pursuer's capture time against the best evader running straight in the world, its first
    alignment exact: ``sup_beta [t_a(beta) + U(reach)]`` over the evader's headings ``beta``, where ``t_a`` is the
    first time the bearing reaches 0 and ``reach`` the evader's distance then (or the time the line enters the capture
    disc, if that comes first).

    The pursuer does not move while it turns, and the bearing falls strictly, at least at ``Vp/b - Ve/l``, while the
    evader is outside the disc (:mod:`derivations.tracking`'s ``rotation_bearing_rate``), so ``t_a`` is the one root of
    the bearing on ``[0, S]``, found by bisection (``iterations`` steps); the supremum is scanned on ``n`` headings
    around the radial one and refined by golden sections (``refine`` steps). This is a payoff against one class of
    evaders, a lower estimate of the pursuer's guarantee, whose upper bound is :func:`rotation_upper_bound` (it lets
    the evader be anywhere on the ray within ``Ve s`` of its start, not only where it first aligns). Region III's
    characteristics are such plays. Shapes as :func:`rotation_upper_bound`; 0 in the capture disc.
    """
    r, phi, S = (np.ravel(v)[:, None] for v in rotation_turn_bound(p, speed, x, y))
    shape = np.broadcast(np.asarray(x), np.asarray(y)).shape
    x0, y0 = r * np.sin(phi), r * np.cos(phi)        # the quadrant-I state of the game's symmetries
    om, l_ = p.Vp_max / p.b, p.l

    def payoff(beta):
        ux, uy = np.sin(beta), np.cos(beta)
        with np.errstate(invalid="ignore"):
            pd = x0 * ux + y0 * uy
            disc = pd * pd - (r * r - l_ * l_)
            t_in = (-pd - np.sqrt(np.maximum(disc, 0.0))) / speed
            t_cap = np.where((disc >= 0) & (t_in >= 0), t_in, np.inf)

        def bearing(t):
            return _bearing(phi, x0, y0, x0 + speed * t * ux, y0 + speed * t * uy, om * t)
        lo, hi = np.zeros_like(beta), np.broadcast_to(np.minimum(S, t_cap), beta.shape).copy()
        captured = (bearing(hi) > 0) & (hi < S)            # the line enters the disc before the heading reaches it
        for _ in range(iterations):
            mid = 0.5 * (lo + hi)
            pos = bearing(mid) > 0
            lo, hi = np.where(pos, mid, lo), np.where(pos, hi, mid)
        t_a = 0.5 * (lo + hi)
        rho = np.hypot(x0 + speed * t_a * ux, y0 + speed * t_a * uy)
        U = axis_upper_bound(p, speed, np.maximum(rho, l_))
        return np.where(captured, np.broadcast_to(t_cap, beta.shape), t_a + U)
    radial = np.arctan2(x0, y0)
    betas = radial + np.linspace(-np.pi, np.pi, n)[None, :]
    top, _ = _refined_sup(payoff, betas, refine)
    top = np.where(r <= l_, 0.0, np.where(phi == 0, axis_upper_bound(p, speed, np.maximum(r, l_)), top))
    return top.reshape(shape)


def _bearing(phi, x0, y0, ex, ey, turned):
    """The evader's bearing off the pursuer's heading once the heading has turned by ``turned`` and the evader has
    moved from ``(x0, y0)`` (bearing ``phi``) to ``(ex, ey)`` along a straight line: ``phi`` plus the evader's turn about
    the pursuer (less than ``pi`` along a line that misses it) minus ``turned``. Angles from ``+y`` towards ``+x``."""
    return phi + np.arctan2(y0 * ex - x0 * ey, x0 * ex + y0 * ey) - turned


def disc_alignment_is_first(p: GameParameters, speed: float, x, y, s_star, reach) -> np.ndarray:
    """Whether the rotate-then-track guarantee's maximizer (the turn ``s_star`` and the distance ``reach`` on the
    heading then, :func:`rotation_upper_bound` with ``alignment``) is a first alignment of an evader that runs straight
    to that point at constant speed: the bearing along that path (it falls strictly while the evader is outside the
    disc, so it is 0 at ``s_star`` exactly when it was not 0 before) is 0 at ``s_star``, not ``-2 pi``, and the path
    stays outside the capture disc. Where it is not, the guarantee's disc lets the evader be where a straight runner
    cannot first align, and the guarantee can be loose; where it is, the guarantee is a straight runner's payoff."""
    r, phi, _ = (np.ravel(v) for v in rotation_turn_bound(p, speed, x, y))
    s_star, reach = np.ravel(np.asarray(s_star, float)), np.ravel(np.asarray(reach, float))
    om = p.Vp_max / p.b
    x0, y0 = r * np.sin(phi), r * np.cos(phi)
    px, py = reach * np.sin(om * s_star), reach * np.cos(om * s_star)
    bearing = _bearing(phi, x0, y0, px, py, om * s_star)
    # the segment's closest approach to the pursuer
    dx, dy = px - x0, py - y0
    with np.errstate(invalid="ignore", divide="ignore"):
        u = np.clip(-(x0 * dx + y0 * dy) / (dx * dx + dy * dy), 0.0, 1.0)
    closest = np.hypot(x0 + u * dx, y0 + u * dy)
    first = (np.abs(bearing) <= 1e-6) & (np.nan_to_num(closest, nan=r) > p.l)
    return (first | (s_star <= 0)).reshape(np.broadcast(np.asarray(x), np.asarray(y)).shape)


def _alignment_event(p: GameParameters, speed: float, r, phi, s, from_reach: float) -> tuple[np.ndarray, np.ndarray]:
    """``(s + U+(reach(s)), reach(s))`` of the evader on the heading after a turn ``s``: ``U`` from the reach on
    (``0`` below ``l``: captured during the turn), ``-inf`` where the ray misses the evader's disc or the reach is
    below ``from_reach`` (the rotate-then-drive pursuer counts alignments beyond ``y_c`` only)."""
    with np.errstate(invalid="ignore"):
        rho = _compiled()[5](r, p.Vp_max / p.b * s - phi, s, speed)
        U = np.where(rho > p.l, axis_upper_bound(p, speed, np.maximum(rho, p.l)), 0.0)
        return np.where(np.isfinite(rho) & (rho >= from_reach), s + U, -np.inf), rho


def _alignment_window(p: GameParameters, speed: float, r, phi, S, n: int) -> np.ndarray:
    """``n`` turn lengths per state (``(N, n)``) over the part of ``[0, S]`` where the heading's ray can meet the
    evader's disc: ``|omega s - phi| <= asin(Ve s / r) <= asin(Ve S / r) =: w`` (all of it once the disc may hold
    the origin), narrow for a slow evader far out."""
    om = p.Vp_max / p.b
    with np.errstate(invalid="ignore"):
        w = np.where(speed * S < r, np.arcsin(np.minimum(speed * S / r, 1.0)), np.inf)
    s_lo = np.clip((phi - w) / om, 0.0, S)
    s_hi = np.clip((phi + w) / om, 0.0, S)
    return s_lo + (s_hi - s_lo) * np.linspace(0.0, 1.0, n)[None, :]


def _golden(g, lo, hi, iterations: int):
    """Golden sections for the largest ``g`` on ``[lo, hi]`` (arrays, one bracket per element), one new point per
    step: the last two interior points ``a < c`` and their values ``(a, c, g(a), g(c))``."""
    w = (np.sqrt(5.0) - 1.0) / 2.0
    a, c = hi - w * (hi - lo), lo + w * (hi - lo)
    ga, gc = g(a), g(c)
    for _ in range(iterations):
        left = ga >= gc
        lo, hi = np.where(left, lo, a), np.where(left, c, hi)
        a, c = np.where(left, hi - w * (hi - lo), c), np.where(left, a, lo + w * (hi - lo))
        gn = g(np.where(left, a, c))        # the one new point per element
        ga, gc = np.where(left, gn, gc), np.where(left, ga, gn)
    return a, c, ga, gc


def _refined_sup(g, s: np.ndarray, refine: int) -> tuple[np.ndarray, np.ndarray]:
    """The largest ``g`` on the scan ``s`` (``(N, n)``, each row increasing), refined by golden sections between the
    best point's neighbours: ``(sup, where)``, each ``(N, 1)``."""
    n = s.shape[1]
    G = g(s)
    i = np.argmax(G, axis=1)[:, None]
    lo = np.take_along_axis(s, np.maximum(i - 1, 0), 1)
    hi = np.take_along_axis(s, np.minimum(i + 1, n - 1), 1)
    best = np.take_along_axis(G, i, 1)
    a, c, ga, gc = _golden(g, lo, hi, refine)
    top = np.maximum(best, np.maximum(ga, gc))
    where = np.where(best >= np.maximum(ga, gc), np.take_along_axis(s, i, 1), np.where(ga >= gc, a, c))
    return top, where


def _edge_crossing_windows(p: GameParameters, speed: float, r, phi, S, n: int) -> list[np.ndarray]:
    """``n`` turn lengths per state (``(N, n)`` each) around the two crossings of the straight set's front-edge line
    ``k x + Ve y = Vp l`` by the evader's start as the pursuer turns (the evader standing still): its signed distance
    to the line is ``d(s) = r sin(phi + beta - omega s) - l`` with ``beta = atan2(Ve, k)``, and the evader's disc of
    radius ``Ve s`` meets the line only where ``|d(s)| <= Ve s``, within about ``Ve s0 / |d'(s0)|`` of a crossing
    ``s0``; each window is twice that wide (all of ``[0, S]`` near a tangency)."""
    om, l = p.Vp_max / p.b, p.l
    beta = np.arctan2(speed, np.sqrt(p.Vp_max ** 2 - speed ** 2))
    out = []
    with np.errstate(invalid="ignore", divide="ignore"):
        a = np.arcsin(np.clip(l / r, -1.0, 1.0))
        for theta in (a, np.pi - a):
            s0 = (phi + beta - theta) / om
            slope = np.abs(r * om * np.cos(theta))                        # |d'(s0)|
            half = np.where(slope > 2 * speed, 2 * speed * np.abs(s0) / np.maximum(slope - speed, 1e-300), np.inf)
            lo = np.clip(np.where(np.isfinite(half), s0 - half, 0.0), 0.0, S)
            hi = np.clip(np.where(np.isfinite(half), s0 + half, S), 0.0, S)
            out.append(lo + (hi - lo) * np.linspace(0.0, 1.0, n)[None, :])
    return out


def rotate_then_drive_upper_bound(p: GameParameters, speed: float, x, y, n: int = 257, refine: int = 60) -> np.ndarray:
    """The guarantee of the pursuer that turns in place towards the evader until the state enters the straight set
    (then drives straight) or the evader is on the heading beyond ``y_c`` (then tracks), :mod:`derivations.tracking`.

    From a state of the straight set it is the straight drive's time (0 in the capture disc). Elsewhere, against every evader, the first of
    those events comes by the turn's end ``S``, at a point of the set's front edge or of the axis beyond ``y_c``
    within ``Ve s`` of where the evader started (in the world, where the turning pursuer stands still), so the
    capture comes by ``sup_{0 <= s <= S} max(s + U(reach(s)) [reach(s) >= y_c], s + edge_time(x_min(s)))`` with
    ``x_min(s)`` the front edge's point nearest the axis within reach (the straight drive's guarantee falls along
    the edge, from ``l / Ve`` at ``(0, y_c)`` to 0 at the capture circle). A capture during the turn happens
    outside the set, beyond the usable part, and is no later than the turn would have brought the evader, standing
    still there, into the set at the edge's corner. Not everywhere smaller than :func:`rotation_upper_bound` (the
    straight drive from the edge can be slower than turning on): the best proven bound is the smaller.

    Floats (scans of the alignment window and of ``[0, S]``, refined as :func:`rotation_upper_bound`); the rigorous
    enclosure is :func:`verify.paper.certify.tracking.rotate_then_drive_bound_ball`. Shapes as
    :func:`rotation_upper_bound`.
    """
    xa, ya = (np.abs(np.ravel(v)) for v in np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float)))
    shape = np.broadcast(np.asarray(x), np.asarray(y)).shape
    r, phi, S = (v[:, None] for v in rotation_turn_bound(p, speed, xa, ya))
    om, l, Vp = p.Vp_max / p.b, p.l, p.Vp_max
    y_c = l * Vp / speed
    entry, edge_time, corner = _compiled()[6:9]
    x_c = corner(l, Vp, speed)

    def on_axis(s):      # alignment beyond y_c, then tracking
        return _alignment_event(p, speed, r, phi, s, y_c)[0]

    def on_edge(s):      # entry at the front edge's point nearest the axis within reach, then the straight drive
        with np.errstate(invalid="ignore"):
            zx, zy = r * np.sin(phi - om * s), r * np.cos(phi - om * s)
            x1, x2, disc = entry(zx, zy, s, l, Vp, speed)
            ok = (disc >= 0) & (x1 <= x_c) & (x2 >= 0)
            return np.where(ok, s + edge_time(np.clip(x1, 0.0, None), l, Vp, speed), -np.inf)

    # each event kind's supremum refined on its own (the axis's lies in the alignment window; the edge's on all of
    # [0, S] and around each crossing of the edge's line by the evader standing still, where a fast turn sweeps the
    # state across the line in a window narrower than the scan's step)
    edge = [S * np.linspace(0.0, 1.0, n)[None, :]] + _edge_crossing_windows(p, speed, r, phi, S, n)
    top = np.maximum(_refined_sup(on_axis, _alignment_window(p, speed, r, phi, S, n), refine)[0],
                     np.max([_refined_sup(on_edge, w, refine)[0] for w in edge], axis=0))[:, 0]
    inside = straight_set(p, speed, xa, ya)
    top = np.where(inside, straight_capture_time(p, speed, xa, ya), top)
    # on the axis there is no turn: the guarantee is U (the straight drive's below y_c, tracking beyond)
    top = np.where(xa == 0, axis_upper_bound(p, speed, ya), top)
    top = np.where(np.hypot(xa, ya) <= p.l, 0.0, top)        # captured already
    return top.reshape(shape)


@dataclass(frozen=True)
class EntryCurve:
    """Region I's entry curve in quadrant I (:mod:`derivations.tracking`, "rotate, then switch at the TS"): the TS
    (Eq. (9)) from ``(0, y_c)`` to its end on the barrier, then the barrier to the BUP, with the straight drive's
    guarantee at each point, which falls along it from ``l / Ve`` to 0. One parameter ``theta`` in ``[0, 2]``: the TS
    at UP angle ``s = s_c + theta (S - s_c)`` for ``theta <= 1``, the barrier at ``w = theta - 1`` of the way from
    its TS end to the BUP. Build with :func:`entry_curve`."""

    s_c: float
    S: float
    end: tuple[float, float]        # the barrier's TS end
    bup: tuple[float, float]
    end_time: float                 # tau_s(S)
    _ts: object                     # the derivation's (x(s), y(s), tau_s(s)), lambdified
    _k: tuple                       # (l, b, Vp, Ve)

    def ts_time(self, s) -> np.ndarray:
        """``tau_s(s)`` (Lemma 6) at UP angles ``s``: the straight drive's guarantee from the TS point of angle ``s``."""
        return np.asarray(self._ts(np.asarray(s, float), *self._k)[2], float)

    def point(self, theta) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(x, y, T)`` at parameters ``theta`` (any shape): the point and the straight drive's guarantee there."""
        th = np.asarray(theta, float)
        sv = self.s_c + np.minimum(th, 1.0) * (self.S - self.s_c)
        tx, ty, tt = (np.broadcast_to(v, th.shape) for v in self._ts(sv, *self._k))
        w = np.clip(th - 1.0, 0.0, 1.0)
        on_ts = th <= 1.0
        return (np.where(on_ts, tx, self.end[0] + w * (self.bup[0] - self.end[0])),
                np.where(on_ts, ty, self.end[1] + w * (self.bup[1] - self.end[1])),
                np.where(on_ts, tt, self.end_time * (1.0 - w)))


@lru_cache(maxsize=64)
def _entry_curve(L: float, B: float, P: float, V: float) -> EntryCurve:
    T = tracking_surface()
    ts = sp.lambdify((s_up, l, b, Vp, Ve), [*T.ts_point, T.ts_time], "numpy")
    sub = {l: L, b: B, Vp: P, Ve: V}
    (bx, by), (ex, ey) = ((float(c.subs(sub)) for c in pt) for pt in T.barrier_ends)
    return EntryCurve(switch_limit_angle(V / P, B / L), usable_part_angle(V / P), (ex, ey), (bx, by),
                      float(T.barrier_end_time.subs(sub)), ts, (L, B, P, V))


def entry_curve(p: GameParameters, speed: float) -> EntryCurve:
    """Region I's entry curve of ``P(speed)`` (:class:`EntryCurve`)."""
    return _entry_curve(float(p.l), float(p.b), float(p.Vp_max), float(speed))


def _first_entry(curve: EntryCurve, zx, zy, rad, k: int = 64, sub: int = 32, iterations: int = 14) -> np.ndarray:
    """The guarantee ``T`` at the first point of ``curve`` (smallest ``theta``) within ``rad`` of ``(zx, zy)``, for
    arrays of one shape; ``-inf`` where none is found.

    The curve is cut into ``2 k`` chords; a chord is a candidate where its distance to the centre is at most ``rad``
    plus the curve's sagitta over it. On the first candidates in order (up to four) the curve is scanned at ``sub + 1``
    points and at the chord's point nearest the centre, and the crossing between the first point inside and the
    point before it is found by the Illinois method. A disc that meets the curve only between those points is missed: floats, not a proof (that is
    :func:`verify.paper.certify.tracking.rotate_to_ts_bound_ball`)."""
    th = np.concatenate([np.linspace(0.0, 1.0, k + 1), np.linspace(1.0, 2.0, k + 1)[1:]])
    cx, cy, _ = curve.point(th)
    mx, my, _ = curve.point(0.5 * (th[:-1] + th[1:]))
    ax_, ay_, dx, dy = cx[:-1], cy[:-1], np.diff(cx), np.diff(cy)
    L2 = np.maximum(dx * dx + dy * dy, 1e-300)
    # the curve's largest offset from a chord, at its midpoint (twice that: the offset's bound off the midpoint)
    sag = 2.0 * np.abs((mx - ax_) * dy - (my - ay_) * dx) / np.sqrt(L2) + 1e-12
    shape = np.shape(zx)
    zx, zy, rad = (np.ravel(v).astype(float) for v in np.broadcast_arrays(zx, zy, rad))
    out = np.full(zx.shape, -np.inf)
    step = max(1, 2 ** 20 // th.size)
    grid = np.linspace(0.0, 1.0, sub + 1)
    for i in range(0, zx.size, step):
        px, py, pr = zx[i:i + step, None], zy[i:i + step, None], rad[i:i + step, None]
        u = np.clip(((px - ax_) * dx + (py - ay_) * dy) / L2, 0.0, 1.0)
        cand = np.hypot(ax_ + u * dx - px, ay_ + u * dy - py) <= pr + sag
        res = out[i:i + step]
        todo = np.flatnonzero(cand.any(axis=1))
        for _ in range(4):                       # the first candidate chords in order
            if not todo.size:
                break
            c = cand[todo]
            j = np.argmax(c, axis=1)
            cand[todo, j] = False
            qx0, qy0, qr = px[todo], py[todo], pr[todo]
            t0, t1 = th[j], th[j + 1]
            pts = np.sort(t0[:, None] + (t1 - t0)[:, None] * np.concatenate(
                [np.broadcast_to(grid, (j.size, grid.size)), u[todo, j][:, None]], axis=1), axis=1)
            qx, qy, _ = curve.point(pts)
            dist = np.hypot(qx - qx0, qy - qy0)
            inn = dist <= qr
            hit = inn.any(axis=1)
            m = np.argmax(inn, axis=1)
            rows = np.arange(m.size)
            hi = pts[rows, m]
            lo = np.where(m > 0, pts[rows, np.maximum(m - 1, 0)], t0)
            # a disc smaller than the scan's step: the curve's point nearest the centre, by golden sections around
            # the nearest scanned point
            miss = np.flatnonzero(~hit)
            if miss.size:
                n_ = np.argmin(dist[miss], axis=1)
                a_ = pts[miss, np.maximum(n_ - 1, 0)]
                b_ = pts[miss, np.minimum(n_ + 1, pts.shape[1] - 1)]
                zx_, zy_, zr_ = qx0[miss, 0], qy0[miss, 0], qr[miss, 0]

                def closeness(t, zx_=zx_, zy_=zy_):          # minus the distance to the centre
                    ex, ey, _ = curve.point(t)
                    return -np.hypot(ex - zx_, ey - zy_)
                c_, e_, gc_, ge_ = _golden(closeness, a_, b_, 40)
                tc = np.where(gc_ >= ge_, c_, e_)
                got = -np.maximum(gc_, ge_) <= zr_
                hit[miss] = got
                before = np.sum(pts[miss] < tc[:, None], axis=1) - 1      # the scanned point before it (outside)
                hi[miss] = tc
                lo[miss] = np.where(before >= 0, pts[miss, np.maximum(before, 0)], t0[miss])
            h = np.flatnonzero(hit)
            lo, hi = lo[h], hi[h]
            cx0, cy0, cr0 = qx0[h, 0], qy0[h, 0], qr[h, 0]

            def gap(t, cx0=cx0, cy0=cy0, cr0=cr0):       # > 0 outside the disc, <= 0 inside
                ex, ey, _ = curve.point(t)
                return np.hypot(ex - cx0, ey - cy0) - cr0
            # the crossing between lo (outside) and hi (inside) by the Illinois method (regula falsi that halves the
            # retained end's value): superlinear on the smooth gap, and it keeps the bracket
            g_lo, g_hi = gap(lo), gap(hi)
            side = np.zeros(lo.shape, np.int8)
            for _ in range(iterations):
                den = g_hi - g_lo
                t = np.where(den < 0, hi - g_hi * (hi - lo) / np.where(den < 0, den, -1.0), 0.5 * (lo + hi))
                t = np.where((t > lo) & (t < hi), t, 0.5 * (lo + hi))
                gt = gap(t)
                inside = gt <= 0
                hi, g_hi = np.where(inside, t, hi), np.where(inside, gt, np.where(side == 1, 0.5 * g_hi, g_hi))
                lo, g_lo = np.where(inside, lo, t), np.where(inside, np.where(side == -1, 0.5 * g_lo, g_lo), gt)
                side = np.where(inside, -1, 1).astype(np.int8)
            res[todo[h]] = curve.point(hi)[2]
            todo = todo[~hit]
            todo = todo[cand[todo].any(axis=1)]
    return out.reshape(shape)


def in_region_one(p: GameParameters, speed: float, x, y) -> np.ndarray:
    """Whether ``(|x|, |y|)`` lies in Region I of ``P(speed)`` (closed): on a straight retro-time path from the UP,
    ``(l - Ve tau)(sin s, cos s) + (0, Vp tau)`` with ``0 <= s <= S`` and ``0 <= tau <= min(l / Ve, tau_s(s))``
    (:mod:`derivations.tracking`). Either root ``tau`` of ``|z - (0, Vp tau)| = l - Ve tau`` with its ``s =
    atan2(x, y - Vp tau)`` may be the path's; floats (the rigorous test is in
    :func:`verify.paper.certify.tracking.rotate_to_ts_bound_ball`). The states' shape."""
    x, y = (np.abs(np.asarray(v, float)) for v in np.broadcast_arrays(x, y))
    l, Vp = p.l, p.Vp_max
    k2 = Vp * Vp - speed * speed
    B = Vp * y - speed * l
    disc = B * B - k2 * (x * x + y * y - l * l)
    curve = entry_curve(p, speed)
    S = curve.S
    out = np.zeros(x.shape, bool)
    with np.errstate(invalid="ignore", divide="ignore"):
        for sign in (-1.0, 1.0):
            t = (B + sign * np.sqrt(disc)) / k2
            sv = np.arctan2(x, y - Vp * t)
            ts = curve.ts_time(sv)
            eps = 1e-12 * (1.0 + np.abs(t))
            ok = (disc >= 0) & (t >= -eps) & (t <= l / speed + eps) & (sv >= -1e-12) & (sv <= S + 1e-12)
            out |= ok & ((sv <= 0) | (t <= ts + eps))
    return out


def _curve_crossing_windows(p: GameParameters, speed: float, curve: EntryCurve, r, phi, S, n: int) -> np.ndarray:
    """``n`` turn lengths per state (``(N, n)``) around the time the evader's start, standing still, crosses the
    entry curve as the pursuer turns (its point at radius ``r``, if any): the disc of radius ``Ve s`` meets the curve
    only within about ``Ve s0 / (r omega |e_phi . n|)`` of that time (``n`` the curve's normal); the window is twice
    that wide (all of ``[0, S]`` where the crossing is slow). ``None`` where no state has such a window (the scan of
    ``[0, S]`` covers them)."""
    om = p.Vp_max / p.b
    th = np.linspace(0.0, 2.0, 2049)
    cx, cy, _ = curve.point(th)
    cr, cphi = np.hypot(cx, cy), np.arctan2(cx, cy)
    tx, ty = np.gradient(cx), np.gradient(cy)
    # e_phi . n at each curve point (e_phi = (cos phi, -sin phi), n = (ty, -tx) / |t|)
    incidence = np.abs(np.cos(cphi) * ty + np.sin(cphi) * tx) / np.hypot(tx, ty)
    order = np.argsort(cr)
    r1 = r[:, 0]
    phi_star = np.interp(r1, cr[order], cphi[order], left=np.nan, right=np.nan)
    inc = np.interp(r1, cr[order], incidence[order], left=np.nan, right=np.nan)
    s0 = (phi[:, 0] - phi_star) / om
    rate = r1 * om * inc
    with np.errstate(invalid="ignore", divide="ignore"):
        half = np.where(rate > 2 * speed, 2 * speed * np.abs(s0) / np.maximum(rate - speed, 1e-300), np.inf)
    ok = np.isfinite(s0) & np.isfinite(half)
    if not ok.any():
        return None
    lo = np.clip(np.where(ok, s0 - half, 0.0), 0.0, S[:, 0])
    hi = np.clip(np.where(ok, s0 + half, S[:, 0]), 0.0, S[:, 0])
    return lo[:, None] + (hi - lo)[:, None] * np.linspace(0.0, 1.0, n)[None, :]


def rotate_to_ts_upper_bound(p: GameParameters, speed: float, x, y, n: int = 257, refine: int = 60) -> np.ndarray:
    """The guarantee of the paper's Region II pursuer with the tracking surface: it turns in place towards the evader
    until the state enters Region I (through the TS or the barrier: then it drives straight) or the evader is on the
    heading beyond ``y_c`` (then it tracks), :mod:`derivations.tracking` ("rotate, then switch at the TS").

    From a state of Region I (:func:`in_region_one`) it is the straight drive's time; on the axis ``U``; 0 in the
    capture disc.
    Elsewhere the capture comes by ``sup_{0 <= s <= S} max(s + U(reach(s)) [reach(s) >= y_c], s + T(theta_min(s)))``
    with ``T(theta_min(s))`` the straight drive's guarantee at the entry curve's first point (:class:`EntryCurve`)
    within ``Ve s`` of the evader's start as the turning pursuer sees it. In Region II this is the paper's play, so it
    equals ``V*`` there (measured in ``value-solution``).

    Floats (the alignment window, ``[0, S]`` and the window where the evader's start crosses the curve, scanned and
    refined as :func:`rotation_upper_bound`; the curve scanned then bisected); the rigorous enclosure is
    :func:`verify.paper.certify.tracking.rotate_to_ts_bound_ball`. Shapes as :func:`rotation_upper_bound`.
    """
    xa, ya = (np.abs(np.ravel(v)) for v in np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float)))
    shape = np.broadcast(np.asarray(x), np.asarray(y)).shape
    r, phi, S = (v[:, None] for v in rotation_turn_bound(p, speed, xa, ya))
    om = p.Vp_max / p.b
    y_c = p.l * p.Vp_max / speed
    curve = entry_curve(p, speed)

    def on_axis(s):      # alignment beyond y_c, then tracking
        return _alignment_event(p, speed, r, phi, s, y_c)[0]

    def on_curve(s):     # entry at the curve's first point within reach, then the straight drive
        zx, zy = r * np.sin(phi - om * s), r * np.cos(phi - om * s)
        return s + _first_entry(curve, zx, zy, speed * s)

    windows = [S * np.linspace(0.0, 1.0, n)[None, :]]
    crossing = _curve_crossing_windows(p, speed, curve, r, phi, S, n)
    if crossing is not None:
        windows.append(crossing)
    top = np.maximum(_refined_sup(on_axis, _alignment_window(p, speed, r, phi, S, n), refine)[0],
                     np.max([_refined_sup(on_curve, w, refine)[0] for w in windows], axis=0))[:, 0]
    inside = in_region_one(p, speed, xa, ya)
    with np.errstate(invalid="ignore"):
        T = _compiled()[4](xa, ya, p.l, p.b, p.Vp_max, speed)
    top = np.where(inside, T, top)
    top = np.where(xa == 0, axis_upper_bound(p, speed, ya), top)
    top = np.where(np.hypot(xa, ya) <= p.l, 0.0, top)        # captured already
    return top.reshape(shape)


def tracking_controls(p: GameParameters, x, y, band: float) -> tuple[np.ndarray, np.ndarray]:
    """The tracking turn as a state feedback: ``omega = -(Vp / b) clip(theta / band, -1, 1)`` with ``theta =
    atan2(x, y)`` the evader's bearing off the heading, and ``nu = Vp - b |omega|`` (:mod:`derivations.tracking`).

    Beyond ``band`` (radians) it turns in place; inside, proportionally, driving with what the turn leaves. In sampled
    data with hold ``dt`` the bearing's update is stable for ``band > (Vp / b) dt / 2`` and does not overshoot for
    ``band >= (Vp / b) dt``. Returns the wheels ``(u1, u2) = (nu - b omega, nu + b omega)``, the states' shape.
    """
    x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
    om = -(p.Vp_max / p.b) * np.clip(np.arctan2(x, y) / band, -1.0, 1.0)
    nu = p.Vp_max - p.b * np.abs(om)
    return nu - p.b * om, nu + p.b * om


@dataclass(frozen=True, eq=False)
class TrackingPursuer:
    """The tracking strategy as a state feedback (a :class:`~verify.paper.game.protocols.Pursuer`).

    In :func:`straight_set` (where the straight drive captures every evader; on the axis ``y <= y_c``) it drives
    straight; elsewhere it turns towards the evader by :func:`tracking_controls` (``band`` in radians of bearing), in
    place while the bearing exceeds ``band``. An evader behind it (``y < 0``) it treats by the game's mirror
    ``y -> -y`` (the wheels change sign): it turns its back to the evader and reverses, as the rotate-then-track
    pursuer of :func:`rotation_upper_bound` does. So it is that pursuer as a state feedback (up to its band and hold);
    not the corrected pursuer off the axis (that is :class:`~verify.paper.game.corrected.CorrectedPursuer`). With
    ``switch_at_ts`` it drives straight in Region I only (:func:`in_region_one`), the paper's switch at the TS: the
    pursuer of :func:`rotate_to_ts_upper_bound`.
    """

    params: GameParameters
    speed: float
    band: float = 0.01
    switch_at_ts: bool = False

    def controls(self, x, y, t=None, speed=None) -> tuple[np.ndarray, np.ndarray]:
        """The wheel speeds ``(u1, u2)`` at reduced states ``(x, y)``."""
        p = self.params
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        ya = np.abs(y)               # behind: the mirror y -> -y, the wheels negated
        sign = np.where(y < 0, -1.0, 1.0)
        u1, u2 = tracking_controls(p, x, ya, self.band)
        into = in_region_one if self.switch_at_ts else straight_set
        straight = into(p, self.speed, x, ya) & (ya > 0)
        return sign * np.where(straight, p.Vp_max, u1), sign * np.where(straight, p.Vp_max, u2)

    def name(self) -> str:
        """``tracking pursuer`` with its band (and its switch, if at the TS)."""
        return f"tracking pursuer (band {self.band:.3g} rad{', straight in Region I' if self.switch_at_ts else ''})"

    @classmethod
    def for_hold(cls, params: GameParameters, speed: float, dt: float) -> "TrackingPursuer":
        """The tracking pursuer for a sampled loop with hold ``dt``: band ``max(0.01, 2 (Vp / b) dt)``, wide enough
        that its held turn does not overshoot the heading (:func:`tracking_controls`)."""
        return cls(params, speed, band=max(0.01, 2.0 * params.Vp_max / params.b * dt))


def straight_set(p: GameParameters, speed: float, x, y) -> np.ndarray:
    """Where driving straight captures every evader (:mod:`derivations.tracking`): ``k |x| + Ve y <= Vp l`` with
    ``k y >= Ve |x|`` (``k = sqrt(Vp^2 - Ve^2)``; below that edge the disc's closest approach is now, so a state
    outside the capture disc there is never captured by driving straight); forward invariant under the straight
    drive; on the axis ``0 <= y <= y_c``."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    front, lower = _compiled()[3](x, y, p.l, p.b, p.Vp_max, speed)
    return (front <= 0) & (lower <= 0)


def straight_capture_time(p: GameParameters, speed: float, x, y) -> np.ndarray:
    """The straight drive's guaranteed capture time from states of :func:`straight_set` (``nan`` outside):
    the first ``T`` at which the evader's disc of radius ``Ve T`` about ``(x, y - Vp T)`` lies in the capture disc."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    with np.errstate(invalid="ignore"):
        T = _compiled()[4](x, y, p.l, p.b, p.Vp_max, speed)
    return np.where(straight_set(p, speed, x, y), T, np.nan)


def tracking_heading(p: GameParameters, x, y) -> tuple[np.ndarray, np.ndarray]:
    """``(sin v2, cos v2)`` of the evader's best heading against tracking (:mod:`derivations.tracking`): ``atan(b/|y|)``
    off the pursuer's heading line (forwards for ``y >= 0``, backwards behind), on the side of ``x`` (``+x`` on the
    axis). Arrays of the states' broadcast shape."""
    x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
    side = np.where(x >= 0, 1.0, -1.0)
    n = np.hypot(y, p.b)
    return side * p.b / n, y / n


def tracking_evader(p: GameParameters):
    """:func:`tracking_heading` as a reduced-frame feedback for the simulator."""
    return reduced_evader(lambda x, y: tracking_heading(p, x, y))


"""How far ``V*`` can be bent down family by family: the measurement behind the lower side's plan (issue 29).

An evader-side certificate ``W = max(W0, W1, ...)`` with ``W1 = V* - c - K psi`` needs, at each of the four wheel
vertices ``v``, ``H_v(p) - K grad(psi) . (f_v + Ve p_hat) >= 0`` (``p = grad V*``, ``H_v = 1 + p . f_v + Ve |p|``;
README, "Open: a lower side near V*"). With ``psi = phi(sigma)``, ``sigma`` a family's retro-time, the optimal vertex
has ``grad(sigma) . (f_v + Ve p_hat) = -1`` and asks only ``phi' >= 0``; every other vertex allows
``K phi' <= H_v / (grad(sigma) . (f_v + Ve p_hat))`` where that denominator is positive. This module evaluates those
rates on Region III's characteristics (closed form, :mod:`derivations.tracking`) and on Region I's straight retro-time
paths from the UP (:func:`derivations.paths.retro_path`), and whether the largest common bending closes each family
below radial flight ``W0 = (r - l)/(Vp - Ve)`` before its end. Floats, not a proof: the Arb certificate is the open
step. ``python -m verify.paper.game.bending`` prints the measurement at the paper's parameters.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

from derivations.paths import retro_path
from derivations.symbols import Ve, Vp, b, l, tau
from derivations.symbols import s as s_up
from derivations.tracking import tracking_surface
from verify.paper.game.characteristics import up_costate_magnitude
from verify.paper.game.corrected import CorrectedSynthesis
from verify.paper.game.play.motion import reduced_velocity, wheel_motion
from verify.paper.game.surfaces import SingularSurfaces
from verify.paper.params import GameParameters

__all__ = ["VERTICES", "region3_bending_rate", "region1_bending_rate", "family_bending_rates", "Region3Closure",
           "region3_closure", "region1_closure", "region3_path_points", "region3_invert",
           "certificate_phi_rates", "certificate_decrease_samples"]

#: the wheel vertices ``(u1, u2) / Vp`` of the control square
VERTICES = {"turn": (1, -1), "straight": (1, 1), "reverse": (-1, -1), "other turn": (-1, 1)}


@lru_cache(maxsize=None)
def _region3_map():
    """Region III's path, costate and the path's partial derivatives in ``(q, sigma)``, compiled (``C`` an argument)."""
    T = tracking_surface()
    X, Y = T.region3_path
    q, sig, C = T.region3_symbols()
    exprs = [X, Y, *T.region3_costate, sp.diff(X, q), sp.diff(X, sig), sp.diff(Y, q), sp.diff(Y, sig)]
    return sp.lambdify((q, sig, C, l, b, Vp, Ve), exprs, "numpy")


def _vertex_flows(X, Y, Px, Py, Vp_, b_, V_):
    """Per wheel vertex ``(name, w_x, w_y, H)``: the state's velocity ``w = f_v + Ve p_hat`` with the evader along the
    costate ``p`` (Eq. (1)) and ``H_v = 1 + p . f_v + Ve |p| = 1 + p . w``."""
    rho = np.hypot(Px, Py)
    for name, (w1, w2) in VERTICES.items():
        nu, om = wheel_motion(w1 * Vp_, w2 * Vp_, b_)
        wx, wy = reduced_velocity(X, Y, nu, om, V_ * Px / rho, V_ * Py / rho)
        yield name, wx, wy, 1 + Px * wx + Py * wy


def _rates(X, Y, Px, Py, gx, gy, Vp_, b_, V_, optimal_vertex: str = "turn"):
    """The largest ``K phi'`` each non-optimal vertex allows, and the optimal vertex's denominator (``-1``; its ``H``
    is 0 along the characteristic, by the derivation)."""
    out, optimal = np.full(np.shape(X), np.inf), None
    for name, fx, fy, H in _vertex_flows(X, Y, Px, Py, Vp_, b_, V_):
        d = gx * fx + gy * fy
        if name == optimal_vertex:
            optimal = d
            continue
        with np.errstate(divide="ignore", invalid="ignore"):
            out = np.where(d > 0, np.minimum(out, H / np.where(d > 0, d, 1.0)), out)
    return out, optimal


def region3_bending_rate(C: CorrectedSynthesis, q, sigma) -> tuple[np.ndarray, np.ndarray]:
    """``(rate, d_turn)`` on Region III's characteristic from ``(0, q)`` after retro-time ``sigma`` (broadcast):
    the largest ``K phi'(sigma)`` the straight, reverse and other-turn vertices allow, and the turning vertex's
    ``grad(sigma) . (f + Ve p_hat)`` (``-1``: the flow runs down ``sigma`` at unit rate, so it allows any
    ``phi' >= 0``). ``grad(sigma)`` is the second row of the inverse of ``d(x, y)/d(q, sigma)``."""
    l_, b_, Vp_, V_, _, _ = C._k
    q, sigma = np.broadcast_arrays(np.asarray(q, float), np.asarray(sigma, float))
    rate = C.axis_rate(q)
    X, Y, Px, Py, xq, xs, yq, ys = _region3_map()(q, sigma, rate, l_, b_, Vp_, V_)
    det = xq * ys - xs * yq
    gx, gy = -yq / det, xq / det
    out, d_turn = _rates(X, Y, Px, Py, gx, gy, Vp_, b_, V_)
    return out, d_turn


def region3_path_points(C: CorrectedSynthesis, q, sigma) -> tuple[np.ndarray, np.ndarray]:
    """``(x, y)`` on Region III's characteristic from ``(0, q)`` after retro-time ``sigma`` (closed form, broadcast)."""
    l_, b_, Vp_, V_, _, _ = C._k
    q, sigma = np.broadcast_arrays(np.asarray(q, float), np.asarray(sigma, float))
    X, Y, *_ = _region3_map()(q, sigma, C.axis_rate(q), l_, b_, Vp_, V_)
    return X, Y


def region3_invert(C: CorrectedSynthesis, x, y, q, sigma, iterations: int = 8) -> tuple[np.ndarray, np.ndarray]:
    """The labels ``(q, sigma)`` of states ``(x, y)`` on Region III's map, by Newton from ``(q, sigma)`` (broadcast;
    quadratic convergence, so a few steps from a close start reach rounding)."""
    l_, b_, Vp_, V_, _, _ = C._k
    x, y, q, sigma = np.broadcast_arrays(*(np.asarray(v, float) for v in (x, y, q, sigma)))
    for _ in range(iterations):
        X, Y, _, _, xq, xs, yq, ys = _region3_map()(q, sigma, C.axis_rate(q), l_, b_, Vp_, V_)
        det = xq * ys - xs * yq
        ex, ey = x - X, y - Y
        q, sigma = q + (ys * ex - xs * ey) / det, sigma + (-yq * ex + xq * ey) / det
    return q, sigma


def certificate_phi_rates(C: CorrectedSynthesis, q, sigma, slack: float, g, label: bool = False):
    """What the evader's certificate (:mod:`verify.paper.certify.evader`) allows on Region III's characteristics, in
    floats: with the vertex inequality ``slack + H_v - phi' grad(sigma) . w_v - g grad(q) . w_v >= 0`` (``slack =
    (1 - lam)/lam``) at the straight, reverse and other-turn vertices, ``(allowed, need)``: the largest ``phi'``
    (where ``grad(sigma) . w_v > 0``) and the smallest (where it is negative; ``inf`` where it is 0 and the rest
    fails). With ``label``, the largest ``g`` with ``phi' = 0`` instead (where ``grad(q) . w_v > 0``).
    """
    l_, b_, Vp_, V_, _, _ = C._k
    q, sigma, g = np.broadcast_arrays(np.asarray(q, float), np.asarray(sigma, float), np.asarray(g, float))
    X, Y, Px, Py, xq, xs, yq, ys = _region3_map()(q, sigma, C.axis_rate(q), l_, b_, Vp_, V_)
    det = xq * ys - xs * yq
    allowed, need = np.full(q.shape, np.inf), np.full(q.shape, -np.inf)
    for name, fx, fy, H in _vertex_flows(X, Y, Px, Py, Vp_, b_, V_):
        if name == "turn":
            continue
        ds = (-yq * fx + xq * fy) / det
        dq = (ys * fx - xs * fy) / det
        with np.errstate(divide="ignore", invalid="ignore"):
            if label:
                allowed = np.where(dq > 0, np.minimum(allowed, (slack + H) / np.where(dq > 0, dq, 1.0)), allowed)
                continue
            m = slack + H - g * dq
            allowed = np.where(ds > 0, np.minimum(allowed, m / np.where(ds > 0, ds, 1.0)), allowed)
            need = np.where(ds < 0, np.maximum(need, m / np.where(ds < 0, ds, -1.0)), need)
            need = np.where((ds == 0) & (m < 0), np.inf, need)
    return allowed if label else (allowed, need)


def certificate_decrease_samples(C: CorrectedSynthesis, design, n: int = 4000, seed: int = 0,
                                  h: float = 1e-5) -> dict:
    """The evader's certificate sampled in floats, independently of its proof: at ``n`` random points of the rectangle
    ``Q`` (seeded), the rate of ``W`` along each wheel vertex with the evader on the costate, ``dW/dt = (W(z + h w) -
    W(z - h w)) / (2 h)``, with ``W`` read by inverting the map (Newton) and ``w = f_v + Ve p_hat``: the certificate
    says ``dW/dt >= -1`` everywhere. No gradient formula, margin or rate of the proof enters. ``design`` is an
    :class:`~verify.paper.certify.evader.EvaderDesign`.

    Returns
    -------
    dict
        ``samples``, ``least_rate_plus_one`` (the smallest ``dW/dt + 1`` over samples and vertices, ``>= 0`` up to
        the difference's error, about ``1e-9``), where it is (``q``, ``sigma``, ``vertex``) and ``h``.
    """
    l_, b_, Vp_, V_, _, _ = C._k
    lam = float(design.lam)
    knots = np.array([float(k) for k in design.knots])
    phi_k = np.array([float(design.phi(k)) for k in design.knots])
    rng = np.random.default_rng(seed)
    q = rng.uniform(float(design.q_lo), float(design.q_hi), n)
    sg = rng.uniform(0.0, float(design.sigma_hi), n)

    def W_of(qq, ss):
        G = float(design.g) * np.maximum(0.0, qq - float(design.q_ramp))
        return lam * (C.axis_value(qq) + ss - np.interp(ss, knots, phi_k) - G)

    X, Y, Px, Py, *_ = _region3_map()(q, sg, C.axis_rate(q), l_, b_, Vp_, V_)
    least, where = np.inf, None
    for name, wx, wy, _ in _vertex_flows(X, Y, Px, Py, Vp_, b_, V_):
        Wp = W_of(*region3_invert(C, X + h * wx, Y + h * wy, q, sg))
        Wm = W_of(*region3_invert(C, X - h * wx, Y - h * wy, q, sg))
        rate = (Wp - Wm) / (2 * h) + 1.0
        k = int(np.nanargmin(rate))
        if rate[k] < least:
            least, where = float(rate[k]), {"q": float(q[k]), "sigma": float(sg[k]), "vertex": name}
    return {"samples": n, "least_rate_plus_one": least, "where": where, "h": h}


@lru_cache(maxsize=None)
def _region1_map():
    X, Y = retro_path().forward
    return sp.lambdify((s_up, tau, l, Vp, Ve), [X, Y, sp.diff(X, s_up), sp.diff(X, tau), sp.diff(Y, s_up),
                                                sp.diff(Y, tau)], "numpy")


def region1_bending_rate(p: GameParameters, speed: float, s, t) -> tuple[np.ndarray, np.ndarray]:
    """``(rate, d_straight)`` on Region I's straight retro-time path from the UP point of angle ``s`` at retro-time
    ``t`` (Eq. (11)): the costate is ``(sin s, cos s) / (Vp cos s - Ve)`` (the straight vertex's ``H = 0``), the
    largest ``K phi_I'(tau)`` the other vertices allow, and the straight vertex's denominator (``-1``)."""
    s, t = np.broadcast_arrays(np.asarray(s, float), np.asarray(t, float))
    X, Y, xs, xt, ys, yt = _region1_map()(s, t, p.l, p.Vp_max, speed)
    rho = up_costate_magnitude(SingularSurfaces.from_params(p, speed), s)
    Px, Py = rho * np.sin(s), rho * np.cos(s)
    det = xs * yt - xt * ys                  # (l - Ve tau)(Vp cos s - Ve): 0 only at the apex tau = l / Ve
    with np.errstate(divide="ignore", invalid="ignore"):
        gx, gy = -ys / det, xs / det
    out, d_straight = _rates(X, Y, Px, Py, gx, gy, p.Vp_max, p.b, speed, optimal_vertex="straight")
    return out, d_straight


def _own(F, V) -> np.ndarray:
    """Where ``V*`` (the field ``F``) is the characteristic's value ``V``: to 1e-6 (1 + |V*|), far above ``V*``'s Newton
    tolerance and far below a jump to another branch."""
    return np.abs(F.V - V) <= 1e-6 * (1 + np.abs(F.V))


def family_bending_rates(C: CorrectedSynthesis, name: str, label, sigma) -> dict:
    """The bending rates on one of ``V*``'s rotating families (``"II"``, ``"fan"``, ``"III"``: the synthesis's own map
    from a label and a retro-time, differentiated by central differences): ``phi`` (by the retro-time) and ``G`` (by
    the label), each with the turning vertex's denominator (``-1`` and ``0``), and ``V* - W0`` along.

    Parameters
    ----------
    C : CorrectedSynthesis
    name : str
        The family.
    label, sigma : array_like
        The characteristic's label (Region II: the TS point's UP angle; the fan: the costate's angle; Region III:
        ``q``) and the retro-time, broadcast together.

    Returns
    -------
    dict
        ``phi_rate``, ``phi_turn``, ``G_rate``, ``G_turn``, ``gap`` (``V0 + sigma - W0``) and ``own`` (where ``V*`` is
        this characteristic's value), each of the broadcast shape.
    """
    f = {fam.name: fam for fam in C.families}[name]
    l_, b_, Vp_, V_, _, _ = C._k
    q, sig = np.broadcast_arrays(np.asarray(label, float), np.asarray(sigma, float))

    def at(qq, ss):
        (x, y), ang = C._state(f, qq, ss)
        rho = f.costate(qq)[1]
        return x, y, rho * np.sin(ang), rho * np.cos(ang)
    X, Y, Px, Py = at(q, sig)
    e, es = 1e-6 * np.maximum(np.abs(q), 1e-3), 1e-7        # relative steps: a label may be an angle or a height
    (xp, yp, _, _), (xm, ym, _, _) = at(q + e, sig), at(q - e, sig)
    (xs1, ys1, _, _), (xs0, ys0, _, _) = at(q, sig + es), at(q, sig - es)
    xq, yq, xs, ys = (xp - xm) / (2 * e), (yp - ym) / (2 * e), (xs1 - xs0) / (2 * es), (ys1 - ys0) / (2 * es)
    with np.errstate(divide="ignore", invalid="ignore"):
        det = xq * ys - xs * yq
        phi_rate, phi_turn = _rates(X, Y, Px, Py, -yq / det, xq / det, Vp_, b_, V_)
        G_rate, G_turn = _rates(X, Y, Px, Py, ys / det, -xs / det, Vp_, b_, V_)
    V = f.V0(q) + sig
    F = C.value(X, Y)
    own = _own(F, V)
    return {"phi_rate": phi_rate, "phi_turn": phi_turn, "G_rate": G_rate, "G_turn": G_turn,
            "gap": V - (np.hypot(X, Y) - l_) / (Vp_ - V_), "own": own}


@dataclass(frozen=True)
class Region3Closure:
    """Region III closed off by the largest common ``phi``: for each landing height ``q`` (``q / y_c`` in
    ``ratios``) the retro-time where the characteristic stops being ``V*``'s (another branch takes over), ``V* - W0``
    there and ``K phi`` there, with ``phi' `` the smallest rate over the characteristics ``q <= y0``."""

    ratios: np.ndarray
    end: np.ndarray
    gap_at_end: np.ndarray
    bend_at_end: np.ndarray

    @property
    def shortfall(self) -> float:
        """``max_q (V* - W0 - K phi)`` at the ends: the shift ``c`` still needed (negative: closed with room)."""
        return float(np.max(self.gap_at_end - self.bend_at_end))


def region3_closure(C: CorrectedSynthesis, y0_ratio: float, n_chars: int = 9, n_sigma: int = 2000,
                    sigma_max: float = 3.0) -> Region3Closure:
    """Whether ``phi(sigma)`` bending, at the smallest rate the vertices allow over Region III's characteristics
    landing at ``q`` in ``[y_c, y0]`` (``y0 = y0_ratio y_c``), brings ``W1`` below ``W0`` at each one's end."""
    l_, _, Vp_, V_, y_c, _ = C._k
    ratios = np.linspace(1.02, y0_ratio, n_chars)
    sig = np.linspace(1e-4, sigma_max, n_sigma)
    Q, Sg = np.meshgrid(ratios * y_c, sig, indexing="ij")
    rate, _ = region3_bending_rate(C, Q, Sg)
    X, Y, *_ = _region3_map()(Q, Sg, C.axis_rate(Q), *C._k[:4])
    F = C.value(X, Y)
    own = _own(F, C.axis_value(Q) + Sg)
    end = np.where((~own).any(axis=1), np.argmax(~own, axis=1), n_sigma - 1)
    common = np.min(np.minimum(rate, 50.0), axis=0)           # phi' the same for every characteristic
    phi = np.concatenate([[0.0], np.cumsum(0.5 * (common[1:] + common[:-1]) * np.diff(sig))])
    W0 = (np.hypot(X, Y) - l_) / (Vp_ - V_)
    k = np.arange(n_chars)
    return Region3Closure(ratios, sig[end], (C.axis_value(Q) + Sg - W0)[k, end], phi[end])


def region1_closure(p: GameParameters, speed: float, n_s: int = 300, n_tau: int = 600,
                    tau_min: float = 0.01) -> tuple[float, float, float]:
    """``(max of V* - W0 - K phi_I(tau) over Region I at retro-times tau >= tau_min, the same over all of it, max of
    V* - W0)`` with ``phi_I'`` the smallest rate the vertices allow over Region I at each retro-time. All three
    vanish on the UP (``tau = 0``); the first negative and the second zero mean that Region I lies below ``W0`` for
    every shift ``c > 0``."""
    C = CorrectedSynthesis.from_params(p, speed)
    S = float(np.arccos(speed / p.Vp_max))
    ss, ts = np.linspace(1e-3, S - 1e-3, n_s), np.linspace(0.0, p.l / speed, n_tau)
    Sg, Tg = np.meshgrid(ss, ts, indexing="ij")
    X, Y, *_ = _region1_map()(Sg, Tg, p.l, p.Vp_max, speed)
    F = C.value(X, Y)
    own = (F.family == 1) & _own(F, Tg)
    rate, _ = region1_bending_rate(p, speed, Sg, Tg)
    r_own = np.where(own, np.minimum(rate, 50.0), np.inf)
    common = np.min(r_own, axis=0)
    common = np.where(np.isfinite(common), common, 50.0)     # no state of Region I at that retro-time
    phi = np.concatenate([[0.0], np.cumsum(0.5 * (common[1:] + common[:-1]) * np.diff(ts))])
    gap = np.where(own, Tg - (np.hypot(X, Y) - p.l) / (p.Vp_max - speed), np.nan)
    excess = gap - phi[None, :]
    return float(np.nanmax(excess[:, ts >= tau_min])), float(np.nanmax(excess)), float(np.nanmax(gap))


if __name__ == "__main__":     # pragma: no cover - the README's measurement
    P = GameParameters()
    C = CorrectedSynthesis.from_params(P)
    for y0 in (1.2, 1.6, 2.0, 3.0, 4.0):
        R = region3_closure(C, y0)
        print(f"Region III, y0 = {y0} y_c: ends sigma {R.end.min():.3g}-{R.end.max():.3g}, V* - W0 there "
              f"{R.gap_at_end.min():.3g}-{R.gap_at_end.max():.3g}, shift still needed {R.shortfall:+.3f}")
    II = {f.name: f for f in C.families}["II"]
    s_ts = np.linspace(II.q_lo, II.q_hi, 9)[1:-1]
    R2 = family_bending_rates(C, "II", s_ts[:, None], np.array([1e-4, 0.1])[None, :])
    print(f"Region II on the TS (UP angles {s_ts[0]:.3f}-{s_ts[-1]:.3f}): V* - W0 {R2['gap'][0, 0]:.3f}-"
          f"{R2['gap'][-1, 0]:.3f}; G allowed {np.max(R2['G_rate'][:, 0]):.2g} there and "
          f"{np.min(R2['G_rate'][:, 1]):.2g}-{np.max(R2['G_rate'][:, 1]):.2g} at sigma = 0.1; phi allowed "
          f"{np.min(R2['phi_rate'][:, 0]):.2g}-{np.max(R2['phi_rate'][:, 0]):.2g}")
    away, excess, gap = region1_closure(P, P.Ve_max)
    print(f"Region I: max V* - W0 = {gap:.3f}, max (V* - W0 - K phi_I) = {excess:+.4f} ({away:+.4f} for tau >= 0.01)")

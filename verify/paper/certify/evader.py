"""The evader's certificate: a rigorous lower side on the value near ``V*`` on the y-axis beyond ``y_c`` and in Region
III (issue 29).

The committed straight line (:mod:`verify.paper.certify.reply`) is 2-4% below ``V*`` there: an evader committed in
advance gives the pursuer the information the corrected evader withholds. This certificate is a closed-loop evader
with a proven guarantee. It is built on Region III's characteristics, closed form in their label ``q`` (the start
``(0, q)`` on the axis) and retro-time ``sigma`` (:mod:`derivations.tracking`):

* **The piece.** ``W(q, sigma) = lam (U(q) + sigma - phi(sigma) - G(q))`` on the parameter rectangle
  ``Q = [q_lo, q_hi] x [0, sigma_hi]``, mirrored for ``x < 0``; ``U(q) + sigma`` is ``V*`` in Region III (its gradient
  is the characteristic's costate ``p``: ``p . z_q = C = U'`` and ``p . z_sigma = 1``, derived), ``phi`` and ``G``
  are nondecreasing, piecewise linear (``phi = 0`` up to ``sigma_a``, ``G = 0`` up to ``q_ramp``), and ``lam < 1``.
* **Inside** the image ``D`` of ``Q`` the evader runs along ``p`` (the corrected evader's heading; on the axis the
  side the state moves to). Then ``dW/dt >= -1`` against every pursuer control exactly when, at each wheel vertex
  ``v``, ``(1 - lam)/lam + H_v(p) - phi' grad(sigma) . w_v - G' grad(q) . w_v >= 0`` (``w_v = f_v + Ve p_hat``,
  ``H_v = 1 + p . f_v + Ve |p|``; linear in the control, so the vertices suffice). At the turning vertex
  ``H = 0``, ``grad(sigma) . w = -1`` and ``grad(q) . w = 0`` (the characteristics are its retro-time flow), so it
  asks only ``phi' >= 0``; the other three are proven by Arb branch-and-bound on ``Q``, with their margins
  ``Vp (C - V_y)``, ``Vp (C + V_y)``, ``2 Vp C`` in closed form. ``lam < 1`` is what makes every vertex strict
  (``H(lam p) = 1 - lam + lam H(p)``), and the bending closes ``D`` off.
* **The map is injective** on ``Q``: its Jacobian is negative on ``Q`` (proven) and the image of ``Q``'s boundary is
  a Jordan curve (the edges off the axis lie in ``x > 0`` and form a simple arc, proven on segments), so by the degree
  every point of ``D`` has one preimage. ``D`` misses the capture disc (``|z| > l`` on ``Q``, proven).
* **On the edge** ``Gamma`` of ``D`` (the images of ``q = q_lo``, ``sigma = sigma_hi``, ``q = q_hi``) the evader
  switches to a proven open-loop guarantee at least ``W``: radial flight ``(r - l)/(Vp - Ve)``, or a committed
  straight line whose reply bound (:func:`~verify.paper.certify.reply.line_capture_lower_bound`) is proven with the
  capture radius enlarged by the segment's extent (an evader within ``delta`` of the line's start is caught only once
  the pursuer is within ``l + delta`` of the line's).

So from a state ``z0`` of ``D`` every pursuer control captures no earlier than ``W(z0)``: until the state reaches
``Gamma`` (at ``t1``, or never) ``W`` falls at rate at most 1, and from there the switch guarantees ``W(z(t1))`` more.
The continuous-time play inside ``D`` (the side chosen on the axis against the pursuer's current control) is an
Elliott-Kalton strategy; its sampled-data realization is Krasovskii and Subbotin's extremal aiming on the hypograph of
``W``, which is v-stable by the vertex inequalities (the one theorem this rests on besides the proofs here). The
lower side at ``z0`` is ``W(z0)``, found by an interval Newton (Krawczyk) test for ``z0``'s preimage in ``Q``.
"""
from __future__ import annotations

import math
import time
from dataclasses import asdict, dataclass
from fractions import Fraction
from functools import lru_cache

import numpy as np
import sympy as sp
from flint import arb, fmpq

from derivations.model import reduced_kinematics
from derivations.symbols import Ve, Vp, b, l, u1, u2, v1, x, y
from derivations.tracking import check_holds, tracking_surface
from verify.paper.certify.exact import exact_substitution
from verify.paper.certify.reply import exact_direction, line_capture_lower_bound
from verify.paper.game.bending import VERTICES, certificate_phi_rates, region3_invert, region3_path_points
from verify.paper.game.corrected import CorrectedSynthesis
from verify.paper.game.tracking import region3_fold_time, region3_switch_time
from verify.paper.ocp import best_straight_line
from verify.paper.params import GameParameters
from verify.prover.record import certificate_record
from verify.prover.arb import ArbFunction, _compile, prove_positive

__all__ = ["EvaderDesign", "design_evader_certificate", "certify_evader", "evader_lower_bound",
           "certificate_record_of", "STATEMENT", "DERIVED_FACTS"]

#: what the certificate proves (the record's statement)
STATEMENT = ("the evader forces capture no earlier than W(z0) = lam (U(q) + sigma - phi(sigma) - G(q)) from every "
             "state z0 of D, the image of Region III's parameter rectangle Q: the four vertex inequalities on Q, the "
             "map's Jacobian and the Jordan edge (injective on Q), |z| > l on Q, and on D's edge a proven radial or "
             "committed-line guarantee at least W, all by Arb branch-and-bound; the sampled-data play is Krasovskii-"
             "Subbotin extremal aiming on W's v-stable hypograph")

#: the derived identities the certificate rests on (:mod:`derivations.tracking`)
DERIVED_FACTS = ("region3_costate_residual", "region3_heading_residual", "region3_norm_residual",
                 "region3_turn_hamiltonian_residual", "region3_margins_residual", "corner_zero_residual",
                 "region3_gradient_label_residual", "region3_gradient_time_residual", "antiderivative_residual")

_Q = "s"    # the derivation's name of the label q (the start height on the axis)
_VERTICES = {k: v for k, v in VERTICES.items() if k != "turn"}   # the turn needs only phi' >= 0


@dataclass(frozen=True)
class EvaderDesign:
    """The certificate's piece (module docstring), exact: ``lam``; ``Q = [q_lo, q_hi] x [0, sigma_hi]`` (dyadic);
    ``G = g (q - q_ramp)+``; ``phi`` piecewise linear with slopes ``rates[i]`` on ``[knots[i], knots[i+1]]``
    (``knots[0] = 0``, ``knots[-1] = sigma_hi``, zero slopes up to ``sigma_a``)."""

    lam: Fraction
    q_lo: Fraction
    q_ramp: Fraction
    q_hi: Fraction
    g: Fraction
    sigma_a: Fraction
    knots: tuple[Fraction, ...]
    rates: tuple[Fraction, ...]

    @property
    def sigma_hi(self) -> Fraction:
        """The rectangle's largest retro-time."""
        return self.knots[-1]

    def phi(self, sigma: Fraction) -> Fraction:
        """``phi(sigma)``, exactly (``sigma`` in ``[0, sigma_hi]``)."""
        out = Fraction(0)
        for a, c, r in zip(self.knots, self.knots[1:], self.rates):
            if sigma <= a:
                break
            out += r * (min(sigma, c) - a)
        return out

    def G(self, q: Fraction) -> Fraction:
        """``G(q) = g (q - q_ramp)+``, exactly."""
        return self.g * max(Fraction(0), q - self.q_ramp)

    def to_evidence(self) -> dict:
        """The design as strings (exact) and floats (to read)."""
        d = asdict(self)
        return {"exact": {k: ([str(v) for v in d[k]] if isinstance(d[k], tuple) else str(d[k])) for k in d},
                "lam": float(self.lam), "q_lo": float(self.q_lo), "q_ramp": float(self.q_ramp),
                "q_hi": float(self.q_hi), "g": float(self.g), "sigma_a": float(self.sigma_a),
                "sigma_hi": float(self.sigma_hi), "phi_at_sigma_hi": float(self.phi(self.sigma_hi)),
                "G_at_q_hi": float(self.G(self.q_hi)), "pieces": len(self.rates)}


def _dyadic(v: float, bits: int = 10, up: bool = False) -> Fraction:
    """``v`` rounded to ``bits`` significant binary digits (relative: the same design in any units)."""
    if v <= 0:
        return Fraction(0)
    k = bits - math.floor(math.log2(v))
    f = math.ceil if up else math.floor
    return Fraction(f(v * 2.0**k)) / Fraction(2) ** k if k >= 0 else Fraction(f(v / 2.0**-k)) * Fraction(2) ** -k


def design_evader_certificate(params: GameParameters, speed: float, q_top: float, *, lam: Fraction = Fraction(981, 1000),
                              pieces: int = 32, safety: float = 0.9,
                              sigma_a_fraction: Fraction = Fraction(3, 8)) -> EvaderDesign | None:
    """A design for the targets with labels up to ``q_top`` (floats; the proof is :func:`certify_evader`).

    ``q_lo = 1.05 y_c`` (the committed line is within 0.3% of ``V*`` there), ``q_ramp`` just above ``q_top`` and
    ``q_hi`` a third of the way further; ``sigma_hi`` 0.9 of the retro-time where the ``q_lo`` characteristic reaches
    ``1.05 l``, of its tie and of its fold; ``sigma_a = sigma_a_fraction sigma_hi`` (later: more states unbent, less
    room to close the edge); ``g`` half the slope the vertices allow on the
    ramp without ``phi``; ``phi'`` on each of ``pieces`` pieces ``safety`` times the smallest rate the vertices allow
    there (:func:`~verify.paper.game.bending.certificate_phi_rates`). ``None`` where no positive design exists.
    """
    C = CorrectedSynthesis.from_params(params, speed)
    l_, b_, Vp_, V_, y_c, _ = C._k
    slack = float(1 - lam) / float(lam)
    q_lo = _dyadic(1.05 * y_c, up=True)
    q_ramp = _dyadic(1.01 * q_top, up=True)
    q_hi = q_lo + (q_ramp - q_lo) * Fraction(4, 3)
    if q_ramp <= q_lo:
        return None
    sig = np.linspace(0.0, 3.0 * b_ / Vp_ * math.pi, 4001)
    rho = np.hypot(*region3_path_points(C, float(q_lo), sig))
    inside = np.flatnonzero(rho <= 1.05 * l_)
    ends = [sig[inside[0]] if inside.size else np.inf, float(region3_switch_time(params, float(q_lo))),
            float(region3_fold_time(params, speed, float(q_lo)))]
    sigma_hi = _dyadic(0.9 * min(ends))
    if sigma_hi <= 0:
        return None
    knots = tuple(sigma_hi * k / pieces for k in range(pieces + 1))
    k_a = round(sigma_a_fraction * pieces)
    qs = np.linspace(float(q_lo), float(q_hi), 97)
    ramp = qs >= float(q_ramp)
    g_allowed = certificate_phi_rates(C, qs[ramp][:, None], np.linspace(0, float(sigma_hi), 400)[None, :], slack,
                                      0.0, label=True)
    g = Fraction(0.5 * max(float(np.min(g_allowed)), 0.0)).limit_denominator(64)
    rates = []
    for i in range(pieces):
        if i < k_a:
            rates.append(Fraction(0))
            continue
        ss = np.linspace(float(knots[i]), float(knots[i + 1]), 12)
        gq = np.where(ramp, float(g), 0.0)[:, None]
        allowed, need = certificate_phi_rates(C, qs[:, None], ss[None, :], slack, gq)
        r = safety * float(np.min(allowed))
        if not np.isfinite(r) or r < float(np.max(need)) or r < 0:
            return None
        rates.append(Fraction(r).limit_denominator(256) if r > 0 else Fraction(0))
    return EvaderDesign(lam, q_lo, q_ramp, q_hi, g, knots[k_a], knots, tuple(rates))


# ----- the exact functions ---------------------------------------------------------------------------------------
@lru_cache(maxsize=None)
def _symbols():
    T = tracking_surface()
    return (T, *T.region3_symbols())


@lru_cache(maxsize=None)
def _exprs(key: tuple) -> dict:
    """SymPy expressions in ``(q, sigma)`` (and the slopes ``a = phi'``, ``g = G'``) at the exact parameters ``key``."""
    T, q, sg, Csym = _symbols()
    sub = dict(zip((l, b, Vp, Ve), (sp.Rational(v) for v in key)))
    a, g = sp.symbols("a g", real=True)
    rate = (1 / T.closing_rate.subs(y, q)).subs(sub)
    X, Y = (e.subs(sub) for e in T.region3_path)
    Px, Py = (e.subs(sub).subs(Csym, rate) for e in T.region3_costate)
    rho = rate * sp.sqrt(1 + sub[b] ** 2 / q**2)                  # |p| (region3_norm_residual)
    Xq, Xs, Yq, Ys = sp.diff(X, q), sp.diff(X, sg), sp.diff(Y, q), sp.diff(Y, sg)
    J = Xq * Ys - Xs * Yq
    kin = reduced_kinematics()
    margins = dict(zip(("straight", "reverse", "other turn"), (m.subs(sub).subs(Csym, rate) for m in T.region3_margins)))
    out = {"q": q, "sigma": sg, "a": a, "g": g, "X": X, "Y": Y, "J": J, "Xq": Xq, "Xs": Xs, "Yq": Yq, "Ys": Ys,
           "U": T.upper_bound.subs(y, q).subs(sub), "rho2": X**2 + Y**2}
    lam_slack = sp.Symbol("slack", positive=True)
    for name, (w1, w2) in _VERTICES.items():
        f = [e.subs(sub).subs({u1: w1 * sub[Vp], u2: w2 * sub[Vp], v1: 0}).subs({x: X, y: Y}) for e in (kin.xdot, kin.ydot)]
        wx, wy = f[0] + sub[Ve] * Px / rho, f[1] + sub[Ve] * Py / rho
        # (-J) (s + m_v) - a (-J grad(sigma)) . w - g (-J grad(q)) . w, with -J grad(sigma) = (Yq, -Xq) and
        # -J grad(q) = (-Ys, Xs): the vertex inequality times -J > 0
        out[name] = (-J) * (lam_slack + margins[name]) - a * (Yq * wx - Xq * wy) - g * (-Ys * wx + Xs * wy)
    out["slack"] = lam_slack
    return out


def _key(params: GameParameters, speed) -> tuple:
    sub = exact_substitution(params, speed)
    return tuple(str(sub[k]) for k in (l, b, Vp, Ve))


@lru_cache(maxsize=None)
def _compiled(key: tuple, what: str, with_slopes: bool = False) -> ArbFunction:
    E = _exprs(key)
    vars_ = [E["q"], E["sigma"]] + ([E["a"], E["g"], E["slack"]] if with_slopes else [])
    return ArbFunction.from_sympy(E[what], vars_)


@lru_cache(maxsize=None)
def _map_functions(key: tuple):
    """``(X, Y, Xq, Xs, Yq, Ys, U)`` compiled together for Arb balls of ``(q, sigma)``."""
    E = _exprs(key)
    return _compile([E[k] for k in ("X", "Y", "Xq", "Xs", "Yq", "Ys", "U")], [E["q"], E["sigma"]])


def _ball(lo: Fraction, hi: Fraction) -> arb:
    a, c = fmpq(lo.numerator, lo.denominator), fmpq(hi.numerator, hi.denominator)
    return arb(a) if lo == hi else arb.union(arb(a), arb(c))


def _fq(v: Fraction) -> fmpq:
    return fmpq(v.numerator, v.denominator)


def _W_ball(D: EvaderDesign, U: arb, qlo: Fraction, qhi: Fraction, slo: Fraction, shi: Fraction) -> arb:
    """An enclosure of ``U(q) + sigma - phi(sigma) - G(q)`` on a parameter box (``U`` its enclosure there): ``phi`` and
    ``G`` are monotone, so their ranges are their end values."""
    phi = arb.union(arb(_fq(D.phi(slo))), arb(_fq(D.phi(shi))))
    G = arb.union(arb(_fq(D.G(qlo))), arb(_fq(D.G(qhi))))
    return U + _ball(slo, shi) - phi - G


# ----- the proofs ------------------------------------------------------------------------------------------------
def _prove(f: ArbFunction, box: dict, max_boxes: int) -> dict:
    c = prove_positive(f, box, max_boxes=max_boxes)
    out = {"verdict": c.verdict, "boxes": c.boxes, "seconds": round(c.seconds, 3), "margin": c.min_lower,
           "reason": c.reason, "witness": c.witness,
           "box": {k: [str(v[0]), str(v[1])] for k, v in box.items() if k in (_Q, "sigma")}}
    if c.control:
        out["negative_control"] = c.control
    return out


def _vertex_proofs(D: EvaderDesign, key: tuple, max_boxes: int) -> dict:
    """The three non-turning vertex inequalities on ``Q``, one proof per piece of ``phi`` and of ``G`` (the slopes
    fixed there)."""
    slack = (1 - D.lam) / D.lam
    out = {}
    for name in _VERTICES:
        f = _compiled(key, name, with_slopes=True)
        runs, worst, covers = [], None, []
        q_pieces = [(D.q_lo, D.q_ramp, Fraction(0)), (D.q_ramp, D.q_hi, D.g)]
        for s0, s1, a in zip(D.knots, D.knots[1:], D.rates):
            for q0, q1, g in q_pieces:
                r = _prove(f, {_Q: (q0, q1), "sigma": (s0, s1), "a": (a, a), "g": (g, g),
                               "slack": (slack, slack)}, max_boxes)
                runs.append(r)
                if r["verdict"] is True:
                    covers.append(r["box"])
                elif worst is None:
                    worst = {"q": [str(q0), str(q1)], "sigma": [str(s0), str(s1)], **r}
            if worst is not None:
                break                                       # one failed piece decides: the rest is not needed
        out[name] = {"proven": worst is None and all(r["verdict"] is True for r in runs), "pieces": len(runs),
                     "boxes": sum(r["boxes"] for r in runs), "seconds": round(sum(r["seconds"] for r in runs), 2),
                     "least_margin": min((r["margin"] for r in runs if r["verdict"] is True), default=None),
                     "failed": worst, "covers": covers,
                     # one piece's negative controls stand for the rest (the same function, other slopes)
                     **({"negative_control": runs[0]["negative_control"]} if runs and "negative_control" in runs[0]
                        else {})}
    return out


def _edges(D: EvaderDesign, n: int) -> list[tuple[str, Fraction, Fraction, Fraction, Fraction]]:
    """The arc ``q = q_hi`` (up in ``sigma``), ``sigma = sigma_hi`` (down in ``q``), ``q = q_lo`` (down in
    ``sigma``), as ``n`` segments each: ``(edge, q0, q1, s0, s1)`` in the arc's order."""
    segs = []
    S, Qh, Ql = D.sigma_hi, D.q_hi, D.q_lo
    for k in range(n):
        segs.append(("q = q_hi", Qh, Qh, S * k / n, S * (k + 1) / n))
    for k in range(n):
        segs.append(("sigma = sigma_hi", Qh - (Qh - Ql) * (k + 1) / n, Qh - (Qh - Ql) * k / n, S, S))
    for k in range(n):
        segs.append(("q = q_lo", Ql, Ql, S * (n - k - 1) / n, S * (n - k) / n))
    return segs


def _segment_images(D: EvaderDesign, key: tuple, segs) -> list[dict]:
    F = _map_functions(key)
    out = []
    for name, q0, q1, s0, s1 in segs:
        X, Y, Xq, Xs, Yq, Ys, U = F(_ball(q0, q1), _ball(s0, s1))
        # the tangent along the arc's direction (q = const: +-d/dsigma; sigma = const: -d/dq)
        if name == "q = q_hi":
            tx, ty = Xs, Ys
        elif name == "q = q_lo":
            tx, ty = -Xs, -Ys
        else:
            tx, ty = -Xq, -Yq
        out.append({"edge": name, "q": (q0, q1), "sigma": (s0, s1), "X": X, "Y": Y, "t": (tx, ty), "U": U})
    return out


def _jordan_arc(images: list[dict]) -> dict:
    """The arc is simple: the images of non-adjacent segments are disjoint boxes, and two adjacent ones have tangents
    in one open half-plane (then the arc's projection on their sum is strictly monotone there). That the arc lies in
    ``x > 0`` but for its two ends on the axis is :func:`certify_evader`'s ``right_half`` (the inner segments' boxes
    are checked here too)."""
    n = len(images)
    lo = np.array([[float(im["X"].lower()), float(im["Y"].lower())] for im in images])
    hi = np.array([[float(im["X"].upper()), float(im["Y"].upper())] for im in images])
    lo, hi = np.nextafter(lo, -np.inf), np.nextafter(hi, np.inf)
    off_axis = all(im["X"] > 0 for im in images[1:-1])
    overlap = (lo[:, None, 0] <= hi[None, :, 0]) & (lo[None, :, 0] <= hi[:, None, 0]) & \
              (lo[:, None, 1] <= hi[None, :, 1]) & (lo[None, :, 1] <= hi[:, None, 1])
    def monotone(i0: int, i1: int) -> bool:
        """The tangents of segments ``i0 .. i1`` in one open half-plane (the sum's): the arc's projection on it is
        strictly monotone there, so the arc is injective on their union."""
        ts = [images[k]["t"] for k in range(i0, i1 + 1)]
        unit = [(float(t[0].mid()), float(t[1].mid())) for t in ts]
        d = [sum(u[c] / math.hypot(*u) for u in unit) for c in (0, 1)]      # the unit tangents' sum: a bisector
        dq = [fmpq(*Fraction(v).limit_denominator(10**6).as_integer_ratio()) for v in d]
        return all(t[0] * dq[0] + t[1] * dq[1] > 0 for t in ts)
    # boxes of segments a few apart may overlap near a sharp bend or a short edge: accepted where the arc is
    # monotone over the whole run between them
    i, j = np.nonzero(np.triu(overlap, 2))
    bad_pairs = [(int(a), int(c)) for a, c in zip(i, j) if c - a > 4 or not monotone(int(a), int(c))]
    bad_adjacent = [k for k in range(n - 1) if not monotone(k, k + 1)]
    return {"proven": off_axis and not bad_pairs and not bad_adjacent, "segments": n,
            "off_axis": off_axis, "overlapping_pairs": bad_pairs[:5],
            "adjacent_pairs_not_monotone": bad_adjacent[:5]}


def _gamma(D: EvaderDesign, params: GameParameters, speed, images: list[dict], depth: int = 6) -> dict:
    """On each segment of the edge a proven guarantee at least ``W``: radial flight, or a committed line with the
    capture radius enlarged by the segment's extent (split in two where neither is proven, up to ``depth`` times)."""
    key = _key(params, speed)
    ex = params.exact()
    sub = exact_substitution(params, speed)
    L, Vpq, Veq = (fmpq(int(sp.fraction(sub[k])[0]), int(sp.fraction(sub[k])[1])) for k in (l, Vp, Ve))
    lam = _fq(D.lam)
    stats = {"segments": 0, "radial": 0, "line": 0, "headings_searched": 0, "line_seconds": 0.0, "failed": []}
    last: list = []
    t0 = time.perf_counter()
    # the far edge first, then q = q_hi, then the axis edge q = q_lo (the costliest, many committed lines, and the one
    # that closes first): a design that does not close fails early; within an edge, the arc's order
    rank = {"sigma = sigma_hi": 0, "q = q_hi": 1, "q = q_lo": 2}
    order = sorted(range(len(images)), key=lambda k: (rank[images[k]["edge"]], k))
    stack = [(images[k], 0) for k in reversed(order)]
    F = _map_functions(key)
    while stack:
        im, d = stack.pop()
        (q0, q1), (s0, s1) = im["q"], im["sigma"]
        W = arb(lam) * _W_ball(D, im["U"], q0, q1, s0, s1)
        need = W.upper()
        r2 = im["X"] * im["X"] + im["Y"] * im["Y"]
        radial = (r2.sqrt() - arb(L)) / (arb(Vpq) - arb(Veq))
        if radial.lower() >= need or need <= 0:
            stats["segments"] += 1
            stats["radial"] += 1
            continue
        # a committed line from the box's centre, the capture radius enlarged by the box's half-diagonal
        cx, cy = im["X"].mid(), im["Y"].mid()
        cxq, cyq = fmpq(*Fraction(float(cx)).limit_denominator(2**40).as_integer_ratio()), \
            fmpq(*Fraction(float(cy)).limit_denominator(2**40).as_integer_ratio())
        ex_ = max(abs(arb(cxq) - im["X"].lower()).upper(), abs(im["X"].upper() - arb(cxq)).upper())
        ey_ = max(abs(arb(cyq) - im["Y"].lower()).upper(), abs(im["Y"].upper() - arb(cyq)).upper())
        delta = (ex_ * ex_ + ey_ * ey_).sqrt().upper()
        dq = fmpq(*Fraction(float(delta)).limit_denominator(2**30).as_integer_ratio())
        while arb(dq) < delta:
            dq = dq * fmpq(1001, 1000)
        ok = False
        fx, fy = float(cxq), float(cyq)
        if math.hypot(fx, fy) > float(L) + float(dq) + 1e-9:
            pe = dict(ex)
            pe["l"] = L + dq
            t_need = fmpq(*Fraction(float(need)).limit_denominator(2**40).as_integer_ratio())
            while arb(t_need) < need:
                t_need = t_need * fmpq(10**9 + 1, 10**9)
            # any heading gives a valid bound: the last one that worked first (the best heading moves slowly along
            # the edge), the evader's best line from the centre where it falls short in floats
            for alpha in ([last[0]] if last else []) + [None]:
                if alpha is None:
                    alpha = best_straight_line(params, fx, fy, float(speed), n_alpha=48, n_t1=401)[1]
                    stats["headings_searched"] += 1
                res = line_capture_lower_bound(pe, (cxq, cyq), exact_direction(alpha), Veq, t_need, max_boxes=3000)
                stats["line_seconds"] += res.seconds
                if res.verdict == "proven":
                    ok, last[:] = True, [alpha]
                    break
        if ok:
            stats["segments"] += 1
            stats["line"] += 1
            continue
        if d >= depth:
            stats["failed"].append({"edge": im["edge"], "q": [str(q0), str(q1)], "sigma": [str(s0), str(s1)],
                                    "W": float(need), "radial": float(radial.lower())})
            break                                           # one unclosed segment decides
        # split along the edge
        if q0 == q1:
            sm = (s0 + s1) / 2
            halves = [(q0, q1, s0, sm), (q0, q1, sm, s1)]
        else:
            qm = (q0 + q1) / 2
            halves = [(q0, qm, s0, s1), (qm, q1, s0, s1)]
        for a0, a1, b0, b1 in halves:
            X, Y, *_, U = F(_ball(a0, a1), _ball(b0, b1))
            stack.append(({"edge": im["edge"], "q": (a0, a1), "sigma": (b0, b1), "X": X, "Y": Y, "U": U}, d + 1))
    stats["seconds"] = round(time.perf_counter() - t0, 2)
    stats["line_seconds"] = round(stats["line_seconds"], 2)
    stats["proven"] = not stats["failed"]
    stats["failed"] = stats["failed"][:5]
    return stats


def certify_evader(params: GameParameters, speed, D: EvaderDesign, *, segments: int = 64,
                   max_boxes: int = 4000) -> dict:
    """Prove the certificate of design ``D`` at ``P(speed)`` (module docstring).

    Returns
    -------
    dict
        ``proven`` (every part), ``design`` (:meth:`EvaderDesign.to_evidence`), ``identities`` (the derived facts
        used), ``vertices`` (per vertex: pieces, boxes, seconds, least margin), ``jacobian``, ``outside_disc``,
        ``jordan``, ``gamma`` (segments by radial flight and by a committed line) and ``seconds``.
    """
    t0 = time.perf_counter()
    T = tracking_surface()
    failed = [k for k in DERIVED_FACTS if not check_holds(k, T.checks[k])]
    key = _key(params, speed)
    Qbox = {_Q: (D.q_lo, D.q_hi), "sigma": (Fraction(0), D.sigma_hi)}
    E = _exprs(key)
    jac = _prove(ArbFunction.from_sympy(-E["J"], [E["q"], E["sigma"]]), Qbox, max_boxes)
    disc = _prove(ArbFunction.from_sympy(E["rho2"] - sp.Rational(key[0]) ** 2, [E["q"], E["sigma"]]), Qbox, max_boxes)
    # the arc leaves the axis into x > 0 and stays there: x > 0 on Q but its axis edge (x_sigma > 0 near it)
    thin = D.sigma_hi / 64
    x_near = _prove(ArbFunction.from_sympy(E["Xs"], [E["q"], E["sigma"]]),
                    {_Q: (D.q_lo, D.q_hi), "sigma": (Fraction(0), thin)}, max_boxes)
    x_far = _prove(ArbFunction.from_sympy(E["X"], [E["q"], E["sigma"]]),
                   {_Q: (D.q_lo, D.q_hi), "sigma": (thin, D.sigma_hi)}, max_boxes)
    vertices = _vertex_proofs(D, key, max_boxes)
    images = _segment_images(D, key, _edges(D, segments))
    jordan = _jordan_arc(images)
    if all(v["proven"] for v in vertices.values()):
        gamma = _gamma(D, params, speed, images)
    else:                                                   # the certificate fails already: the edge is not needed
        gamma = {"proven": False, "segments": 0, "radial": 0, "line": 0, "headings_searched": 0, "failed": [],
                 "reason": "not tried: a vertex inequality is not proven"}
    parts = {"identities": not failed, "jacobian": jac["verdict"] is True, "outside_disc": disc["verdict"] is True,
             "right_half": x_near["verdict"] is True and x_far["verdict"] is True,
             "vertices": all(v["proven"] for v in vertices.values()), "jordan": jordan["proven"],
             "gamma": gamma["proven"]}
    return {"proven": all(parts.values()), "parts": parts, "statement": STATEMENT, "design": D.to_evidence(),
            "identities": {"used": list(DERIVED_FACTS), "failed": failed}, "vertices": vertices, "jacobian": jac,
            "outside_disc": disc, "right_half": {"near_axis": x_near, "beyond": x_far}, "jordan": jordan,
            "gamma": gamma, "seconds": round(time.perf_counter() - t0, 2)}


def certificate_record_of(cert: dict, method: str) -> dict:
    """The certificate as one :func:`~verify.prover.record.certificate_record` (kind ``point``): domain and needs the
    rectangle ``Q`` in ``(q, sigma)``, covers per inequality (the vertex proofs' pieces must tile it)."""
    D = cert["design"]["exact"]
    Q = {_Q: [D["q_lo"], D["q_hi"]], "sigma": ["0", D["knots"][-1]]}
    covers = {name: v["covers"] for name, v in cert["vertices"].items()}
    for part in ("jacobian", "outside_disc"):
        if cert[part]["verdict"] is True:
            covers[part] = [cert[part]["box"]]
    proof = {k: cert[k] for k in ("vertices", "jacobian", "outside_disc", "right_half")}
    return certificate_record(method, "point", STATEMENT, Q, "proven" if cert["proven"] else "undecided",
                              boxes=sum(v["boxes"] for v in cert["vertices"].values()) + cert["jacobian"]["boxes"]
                              + cert["outside_disc"]["boxes"], seconds=cert["seconds"], proof=proof, needs=Q,
                              covers=covers)


# ----- the lower side at a state -----------------------------------------------------------------------------------
def evader_lower_bound(params: GameParameters, speed, D: EvaderDesign, x_state: float, y_state: float) -> dict:
    """``W(z0)`` at a state of ``D`` (the mirror for ``x < 0``), as a proven rational, or ``None`` with the reason.

    On the axis ``z0 = (0, q)`` is the image of ``(q, 0)`` exactly. Elsewhere the preimage is found by Newton in
    floats and proven unique in a small parameter box by the Krawczyk test (the box inside ``Q``'s interior, the
    map injective there), and ``W`` is enclosed over that box.
    """
    key = _key(params, speed)
    xs, ys = abs(float(x_state)), float(y_state)
    if xs == 0.0:
        q = Fraction(repr(ys))
        if not D.q_lo < q < D.q_hi:
            return {"lower": None, "reason": f"(0, {ys:g}) is not on Q's axis edge ({float(D.q_lo):.4g}, {float(D.q_hi):.4g})"}
        U = _map_functions(key)(arb(_fq(q)), arb(0))[6]
        W = arb(_fq(D.lam)) * _W_ball(D, U, q, q, Fraction(0), Fraction(0))
        return {"lower": _floor_float(W), "q": float(q), "sigma": 0.0, "ball": W.str(15, radius=True)}
    C = CorrectedSynthesis.from_params(params, speed)
    F = C.value(np.array([xs]), np.array([ys]))
    if not np.isfinite(F.V[0]):
        return {"lower": None, "reason": "no value there"}
    q0, s0 = (float(v[0]) for v in C.region3_labels(np.array([xs]), np.array([ys]), F))
    if not (np.isfinite(q0) and np.isfinite(s0)):
        return {"lower": None, "reason": "no Region III label"}
    q0, s0 = (float(v) for v in region3_invert(C, xs, ys, q0, s0, iterations=30))   # Newton on the map (floats)
    r = 1e-12 * max(1.0, abs(q0))                              # Newton's labels are good to about 1e-15
    qlo, qhi = Fraction(q0 - r), Fraction(q0 + r)
    slo, shi = Fraction(s0 - r), Fraction(s0 + r)
    if not (D.q_lo < qlo and qhi < D.q_hi and 0 < slo and shi < D.sigma_hi):
        return {"lower": None, "reason": f"the state's labels (q, sigma) = ({q0:.4g}, {s0:.4g}) are not inside Q"}
    if not _krawczyk(key, (qlo, qhi), (slo, shi), (xs, ys)):
        return {"lower": None, "reason": "the Krawczyk test did not prove the preimage"}
    U = _map_functions(key)(_ball(qlo, qhi), _ball(slo, shi))[6]
    W = arb(_fq(D.lam)) * _W_ball(D, U, qlo, qhi, slo, shi)
    return {"lower": _floor_float(W), "q": q0, "sigma": s0, "ball": W.str(15, radius=True)}


def _krawczyk(key: tuple, qi: tuple, si: tuple, z: tuple) -> bool:
    """Whether the Krawczyk operator maps the parameter box into its interior: then ``z`` has exactly one preimage
    there."""
    F = _map_functions(key)
    qm, sm = (qi[0] + qi[1]) / 2, (si[0] + si[1]) / 2
    Xc, Yc, *centre, _ = F(arb(_fq(qm)), arb(_fq(sm)))
    _, _, Xq, Xs, Yq, Ys, _ = F(_ball(*qi), _ball(*si))
    a, b_, c, d = (float(v.mid()) for v in centre)
    det = a * d - b_ * c
    Yinv = [[d / det, -b_ / det], [-c / det, a / det]]
    Y_ = [[arb(_fq(Fraction(v))) for v in row] for row in Yinv]
    zx, zy = arb(_fq(Fraction(repr(z[0])))), arb(_fq(Fraction(repr(z[1]))))
    f0 = (Xc - zx, Yc - zy)
    Jb = [[Xq, Xs], [Yq, Ys]]
    M = [[(1 if i == j else 0) - (Y_[i][0] * Jb[0][j] + Y_[i][1] * Jb[1][j]) for j in range(2)] for i in range(2)]
    dvec = (_ball(qi[0] - qm, qi[1] - qm), _ball(si[0] - sm, si[1] - sm))
    K = [arb(_fq(c0)) - (Y_[i][0] * f0[0] + Y_[i][1] * f0[1]) + M[i][0] * dvec[0] + M[i][1] * dvec[1]
         for i, c0 in enumerate((qm, sm))]
    return all(arb(_fq(lo)) < Ki.lower() and Ki.upper() < arb(_fq(hi)) for Ki, (lo, hi) in zip(K, (qi, si)))


def _floor_float(W: arb) -> float | None:
    """A float at or below the ball ``W`` (one ulp below its lower end), ``None`` if not finite."""
    if not W.is_finite():
        return None
    return float(np.nextafter(float(W.lower()), -np.inf))

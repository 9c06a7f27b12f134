r"""A rigorous lower bound on the pursuer's best reply to an evader committed to a straight line (issue 13).

The refutations of ``universal-surface``, ``partition-ocp`` and ``proposition-1`` rest on an evader that
commits to one straight line and a pursuer whose best reply, solved by CasADi/IPOPT, captures later
than the paper's value ``V``. This module makes that rigorous: :func:`line_capture_lower_bound`
proves, in Arb ball arithmetic (python-flint), that **every** admissible pursuer control captures the
evader on the line strictly after a given time ``t_max``; with ``t_max`` above a rigorous enclosure
of ``V`` the claimed value is not the value (:func:`~verify.paper.certify.reply_methods.reply_bound_witness`).

The bound's parts live in sibling modules: the claimed values it is compared with
(:mod:`verify.paper.certify.reply_values`), the machine check of its key inequality
(:mod:`verify.paper.certify.reply_inequality`), and the reply-bound witnesses and certified lower bounds as a
check's methods (:mod:`verify.paper.certify.reply_methods`).

The bound (proof)
-----------------
*Pursuer.* The differential-drive robot of Eq. (2) has position ``P``, heading ``theta`` and wheel
speeds ``u1, u2`` in ``[-Vp, Vp]``; its forward speed is ``nu = (u1 + u2)/2`` and its turn rate
``omega = (u2 - u1)/(2 b)``. Since ``(|u1 + u2| + |u2 - u1|)/2 = max(|u1|, |u2|)``, the wheel-speed square
is exactly the polytope ``|nu| + b |omega| <= Vp``. Call ``c(t) = |nu| + b |omega|`` the *cost rate*: any
motion on ``[0, T]`` costs ``int_0^T c <= Vp T``.

*Potential.* Fix a point ``X``. Let ``D = |X - P|``, ``psi`` the signed angle from the heading to the
bearing ``X - P``, and ``a = min(|psi|, pi - |psi|)`` in ``[0, pi/2]`` the angle between the heading
*line* (forwards or backwards) and the bearing. Define

    g_X(P, theta) = D + k a,     k = min(b, D).

Along the motion ``dD/dt = -nu cos psi`` and ``dpsi/dt = nu sin psi / D - omega``. With
``s = sign(cos psi)`` (``X`` ahead or behind) and ``sigma = sign(sin psi)`` this reads
``dD/dt = -s nu cos a`` and ``da/dt = s nu sin a / D - s sigma omega`` (checked symbolically by
:func:`~verify.paper.certify.reply_inequality.potential_rate_identity`). Hence, on the smooth branches:

* ``D > b`` (``k = b``): ``dg/dt = s nu (-cos a + (b/D) sin a) - s sigma b omega``. With ``r = b/D`` in
  ``[0, 1]`` the function ``-cos a + r sin a`` increases on ``[0, pi/2]`` from ``-1`` to ``r <= 1``, so the
  coefficient of ``nu`` lies in ``[-1, 1]``, that of ``omega`` is ``b`` in modulus.
* ``D < b`` (``k = D``): ``dg/dt = s nu (sin a - (1 + a) cos a) - s sigma D omega``. The function
  ``h(a) = sin a - (1 + a) cos a`` has ``h' = (1 + a) sin a >= 0``, ``h(0) = -1``, ``h(pi/2) = 1``; the
  coefficient of ``omega`` is ``D < b`` in modulus.

In both, ``dg/dt >= -|nu| - b |omega| = -c``. The dependence on ``(nu, omega)`` is linear, so it is enough
that ``1 + dg/dt / Vp >= 0`` at the four vertices ``(nu, omega) = (+-Vp, 0), (0, +-Vp/b)`` of the polytope
(scaled by the cost rate); :func:`~verify.paper.certify.reply_inequality.potential_inequality_certificate` proves the six resulting
inequalities by Arb branch-and-bound on boxes of ``(tan(a/2), b/D)`` (resp. ``D/b``).

*Kinks.* ``g`` is continuous, locally Lipschitz where ``D > 0``, and a continuous selection of eight
smooth functions ``D + k a_j`` (``k`` in ``{b, D}``, ``a_j`` in ``{psi, -psi, pi - psi, pi + psi}``); two
selections agree on an open set only where they are the same formula, so every essentially active
branch at a point satisfies the rate inequality there (by continuity from its own region). Along an
absolutely continuous trajectory ``x(t) = (P, theta)`` the function ``f = g o x`` is absolutely
continuous, and at almost every ``t`` (``f`` and ``x`` differentiable, ``x' = F(x, u)``) the two-sided
directional derivative of ``g`` in the direction ``x'`` lies between ``min`` and ``max`` of
``<zeta, x'>`` over Clarke's generalized gradient, which is the convex hull of the essentially active
branches' gradients (Scholtes, *Piecewise Differentiable Functions*, Prop. 4.3.1); so
``f'(t) >= -c(t)`` almost everywhere. Hence ``g_X(start) - g_X(end) <= cost`` for every motion that
stays off ``X``, and, ``g_X = 0`` at ``P = X`` (continuity, ``0 <= g <= (1 + pi/2) D``), **every motion
that reaches ``X`` costs at least ``g_X(P0, theta0)``**. (For ``D >= b`` this is attained by rotating in
place, then driving straight: the bound is the rotate-then-straight reply when the best point has
``D >= b``.)

*Capture.* Let the evader run ``E(t) = E0 + Ve t u`` (``u`` a unit vector), and capture at the first
``T`` with ``|P(T) - E(T)| <= l``. Then ``X = P(T)`` lies in the disc ``B(E(T), l)`` and
``Vp T >= cost >= Psi(T) := min_{X in B(E(T), l)} g_X(P0, theta0)``. While ``P0`` lies outside the disc
the minimum is on the circle (moving ``X`` along the bearing towards ``P0`` lowers ``D`` and keeps ``a``;
``g`` increases with ``D``). In the reduced frame (pursuer at the origin facing ``+y``, the paper's
coordinates and the OCP's world frame at ``t = 0``) put ``X(t, w) = E(t) + l (sin w, cos w)`` and

    G(t, w) = g_{X(t, w)}(0, +y) - Vp t,     a = atan2(|X_x|, |X_y|).

**If ``|E0| > l`` and ``G > 0`` on ``[0, t_max] x [0, 2 pi]``, every pursuer control captures strictly
after ``t_max``.** (``G > 0`` keeps the origin off every circle, ``G = -Vp t <= 0`` there, so by continuity
``P0`` stays outside the discs; then ``Psi(t) > Vp t`` on ``[0, t_max]`` contradicts capture at any
``T <= t_max``.) Since the evader may commit to the line, the game's value is then ``> t_max``.

The Arb evaluation
------------------
:func:`line_capture_lower_bound` proves ``G > 0`` with :func:`verify.prover.arb.prove_positive` on
the box ``t in [0, t_max]``, ``w in [0, 63/10]`` (a full turn and more), all inputs exact rationals
(the game parameters by ``params.exact()``, the start by its shortest decimal, the direction an exact
rational unit vector, :func:`exact_direction`). On a box, ``g`` is bounded below by monotonicity:
it increases with ``D`` and with ``a``, ``D >= |(|X_x|_lo, |X_y|_lo)|`` and
``a >= atan2(|X_x|_lo, |X_y|_hi)`` (``|X_y|`` containing 0 gives ``a`` up to ``pi/2``); at a point the
same formulas give a true enclosure. The gradient callable encloses Clarke's generalized gradient of
``G`` on the box (the union of every branch and sign combination the box allows), so the prover's
monotonicity reduction and mean-value form are valid for this Lipschitz, piecewise smooth ``G``
(Lebourg's mean-value theorem); where the box may reach ``D = 0`` the gradient is ``nan`` and only
the natural bound is used. An exhausted budget is *undecided*; a point where the enclosure of ``G``
is ``<= 0`` means the bound does not reach ``t_max`` (it decides nothing about the claim).

The claimed values are enclosed rigorously too: on the US ``V = (|y| - l)/(Vp - Ve)`` exactly
(:func:`~verify.paper.certify.reply_values.us_value`); in Region III the synthesis' (and the closed loop's) value is
``(q - l)/(Vp - Ve) + sigma`` for the rotating characteristic from the US point ``(0, q)`` that reaches the
state after the retro-time ``sigma`` (rotate in place until aligned, then straight along the US,
against the evader's strategy), enclosed by a Krawczyk test on that 2 x 2 system
(:func:`~verify.paper.certify.reply_values.region3_value_enclosure`), started from the synthesis' own inversion
(:func:`~verify.paper.certify.reply_values.synthesis_value_enclosure`) or, without the synthesis' tables, from a scan along the line of
characteristics whose value is the synthesis' float ``V`` (:func:`~verify.paper.certify.reply_values.value_enclosure_from_float`; the
root is accepted as the synthesis' only when its enclosed value agrees with that float).

Certified lower bounds (the corrected statements)
-------------------------------------------------
The same bound certifies what ``universal-surface-corrected`` and ``partition-ocp-corrected`` (b) state:
that the value exceeds the printed one (``(|y| - l)/(Vp - Ve)`` on the axis, the synthesis' ``V`` in
Region III and beside the US) at the sampled states, and by at least the committed line's excess up to
a stated slack: :func:`~verify.paper.certify.reply_methods.value_lower_bound` proves capture after ``T_lb = L - slack (1 + L)`` (``L`` the
line's bound, the smaller of the OCP's and the potential's; rounded down by :func:`~verify.paper.certify.reply_methods.dyadic_floor`) and,
where that is not proven, after the threshold itself; :func:`~verify.paper.certify.reply_methods.lower_bound_method` turns a set of states
into a method's verdict (certified only when every state is proven, and ``T_lb`` at every state where
the potential bound reaches the OCP's, :data:`~verify.paper.certify.reply_methods.TIGHT_RTOL`).
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Mapping

import numpy as np
from flint import arb, fmpq
from scipy.optimize import brentq, minimize_scalar

from verify.prover.arb import ArbFunction, CertificateError, Number, prove_positive, to_fmpq

__all__ = ["exact_direction", "line_capture_lower_bound", "LineBound", "float_line_bound", "W_RANGE"]

#: the circle's angle range of the certificate: a full turn (2 pi < 63/10) and a little more
W_RANGE = (fmpq(0), fmpq(63, 10))


def _q(v) -> fmpq:
    """:func:`to_fmpq`, numpy scalars included (taken at their shortest decimal, like floats)."""
    return to_fmpq(float(v) if isinstance(v, np.floating) else int(v) if isinstance(v, np.integer) else v)


def _ball(v) -> arb:
    return v if isinstance(v, arb) else arb(_q(v))


# ----- the exact line ------------------------------------------------------------------------------------
def exact_direction(alpha: float, max_denominator: int = 2**24) -> tuple[fmpq, fmpq]:
    """An exact rational unit vector close to ``(sin alpha, cos alpha)`` (the OCP's heading, clockwise from ``+y``).

    ``tau = tan(beta/2)`` rounded to a rational (``beta`` is ``alpha`` folded into ``[-pi/2, pi/2]``) gives the
    Pythagorean pair ``(2 tau, 1 - tau^2)/(1 + tau^2)``; any line gives a valid bound, so rounding only moves
    the line slightly (by about ``1/max_denominator`` rad).

    Parameters
    ----------
    alpha : float
        The heading (radians).
    max_denominator : int
        Largest denominator of ``tau``.

    Returns
    -------
    (fmpq, fmpq)
        ``(u_x, u_y)`` with ``u_x^2 + u_y^2 = 1`` exactly.
    """
    a = math.remainder(float(alpha), 2 * math.pi)
    flip = abs(a) > math.pi / 2
    if flip:
        a -= math.copysign(math.pi, a)
    tau = Fraction(math.tan(a / 2)).limit_denominator(max_denominator)
    t = fmpq(tau.numerator, tau.denominator)
    ux, uy = 2 * t / (1 + t * t), (1 - t * t) / (1 + t * t)
    if flip:
        ux, uy = -ux, -uy
    if ux * ux + uy * uy != 1:   # exact by construction (a Pythagorean pair); never skipped under python -O
        raise CertificateError(f"the direction ({ux}, {uy}) is not an exact unit vector")
    return ux, uy


# ----- the potential on boxes ----------------------------------------------------------------------------
def _abs_range(x: arb) -> tuple[arb, arb]:
    """Exact end points ``(lo, hi)`` of ``|x|`` over the ball (``lo = 0`` if it contains 0)."""
    lo, hi = x.lower(), x.upper()
    if lo > 0:
        return lo, hi
    if hi < 0:
        return -hi, -lo
    return arb(0), (hi if hi > -lo else -lo)


class _Potential:
    """``G(t, w)`` of the module docstring on ``arb`` boxes: value (monotone bound) and Clarke gradient enclosure."""

    def __init__(self, l, b, Vp, speed, E0, u):
        self.l, self.b, self.Vp = _ball(l), _ball(b), _ball(Vp)
        self.b_lo, self.b_hi = self.b.lower(), self.b.upper()
        ve = _ball(speed)
        self.ex, self.ey = _ball(E0[0]), _ball(E0[1])
        self.vx, self.vy = ve * _ball(u[0]), ve * _ball(u[1])
        self.half_pi = arb.pi() / 2

    def point(self, T: arb, W: arb) -> tuple[arb, arb, arb, arb]:
        s, c = W.sin(), W.cos()
        return self.ex + self.vx * T + self.l * s, self.ey + self.vy * T + self.l * c, s, c

    def _g(self, x: arb, y: arb) -> arb:
        """A ball ``[g_lo, g_hi]`` with ``g_lo <= g(X) <= g_hi`` for every ``X`` in the box ``x`` times ``y``."""
        ax_lo, ax_hi = _abs_range(x)
        ay_lo, ay_hi = _abs_range(y)
        D_lo = (ax_lo * ax_lo + ay_lo * ay_lo).sqrt().lower()
        a_lo = arb(0) if ax_lo == 0 else arb.atan2(ax_lo, ay_hi).lower()
        k_lo = D_lo if D_lo < self.b_lo else self.b_lo
        g_lo = (D_lo + k_lo * a_lo).lower()
        D_hi = (ax_hi * ax_hi + ay_hi * ay_hi).sqrt().upper()
        a_hi = arb.atan2(ax_hi, ay_lo).upper() if ax_hi > 0 else arb(0)
        a_hi = a_hi if a_hi < self.half_pi.upper() else self.half_pi.upper()
        k_hi = D_hi if D_hi < self.b_hi else self.b_hi
        g_hi = (D_hi + k_hi * a_hi).upper()
        return arb.union(g_lo, g_hi)

    def value(self, T: arb, W: arb) -> arb:
        x, y, _, _ = self.point(T, W)
        return self._g(x, y) - self.Vp * T

    def gradient(self, T: arb, W: arb) -> list[arb]:
        x, y, s, c = self.point(T, W)
        ax_lo, ax_hi = _abs_range(x)
        ay_lo, ay_hi = _abs_range(y)
        D_lo = (ax_lo * ax_lo + ay_lo * ay_lo).sqrt().lower()
        if not D_lo > 0:
            return [arb.nan(), arb.nan()]   # the box may reach X = P0, where g is not differentiable
        D_hi = (ax_hi * ax_hi + ay_hi * ay_hi).sqrt().upper()
        D = arb.union(D_lo, D_hi)
        a_lo = arb(0) if ax_lo == 0 else arb.atan2(ax_lo, ay_hi).lower()
        a = arb.union(a_lo, arb.atan2(ax_hi, ay_lo).upper() if ax_hi > 0 else arb(0))
        fixed = (x.lower() > 0 or x.upper() < 0) and (y.lower() > 0 or y.upper() < 0)
        sigmas = [1 if (x.lower() > 0) == (y.lower() > 0) else -1] if fixed else [1, -1]
        rx, ry = x / D, y / D                 # grad D
        tx, ty = y / D, -x / D                # D grad a = sx sy (y, -x)/D
        grads = []
        if D_hi >= self.b_lo:                 # branch k = b (essentially active where D >= b)
            bd = self.b / D
            grads += [(rx + sg * bd * tx, ry + sg * bd * ty) for sg in sigmas]
        if D_lo <= self.b_hi:                 # branch k = D
            grads += [((1 + a) * rx + sg * tx, (1 + a) * ry + sg * ty) for sg in sigmas]
        Gt = Gw = None
        for gx, gy in grads:
            gt = self.vx * gx + self.vy * gy - self.Vp
            gw = self.l * (c * gx - s * gy)
            Gt = gt if Gt is None else arb.union(Gt, gt)
            Gw = gw if Gw is None else arb.union(Gw, gw)
        return [Gt, Gw]


@dataclass
class LineBound:
    """The outcome of :func:`line_capture_lower_bound`.

    ``verdict`` is ``"proven"`` (``G > 0`` on the whole box: every pursuer control captures after
    ``t_max``), ``"not reached"`` (a rigorous point where ``G <= 0``: the bound does not reach ``t_max``,
    which says nothing about the true reply) or ``"undecided"`` (budget exhausted, or not set up:
    ``reason``). ``min_G`` is the smallest lower bound of ``G`` over the accepted boxes.
    """

    verdict: str
    t_max: str
    domain: dict
    boxes: int = 0
    seconds: float = 0.0
    min_G: float | None = None
    witness: dict | None = None
    reason: str = ""
    line: dict = field(default_factory=dict)
    control: dict | None = None

    def to_evidence(self) -> dict:
        """JSON-ready summary."""
        return {"verdict": self.verdict, "t_max": self.t_max, "domain": self.domain, "boxes": self.boxes,
                "seconds": round(self.seconds, 4), "min_G_lower_bound": self.min_G, "witness": self.witness,
                "reason": self.reason, "line": self.line,
                **({"negative_control": self.control} if self.control else {})}


def line_capture_lower_bound(params_exact: Mapping[str, Number], E0: tuple[Number, Number], direction: tuple[Number, Number],
                             speed: Number, t_max: Number, max_boxes: int = 20_000, *, derivative: bool = True,
                             monotone: bool = True, split: str = "influence") -> LineBound:
    """Prove that every pursuer control captures the evader on the line ``E0 + speed t u`` strictly after ``t_max``.

    The pursuer starts at the origin facing ``+y`` (the reduced frame at ``t = 0``); the bound is the potential
    bound of the module docstring, ``G(t, w) > 0`` on ``[0, t_max] x W_RANGE`` proven by Arb branch-and-bound.

    Parameters
    ----------
    params_exact : mapping
        ``l``, ``b``, ``Vp_max`` as exact rationals (``GameParameters.exact()``).
    E0 : (number, number)
        The evader's start, exact rationals (floats are taken at their shortest decimal).
    direction : (number, number)
        An exact unit vector (:func:`exact_direction`); checked exactly.
    speed : number
        The evader's speed on the line.
    t_max : number
        The time to exceed.
    max_boxes : int
        Budget of the branch-and-bound.
    derivative, monotone, split
        :func:`~verify.prover.arb.prove_positive`'s options (the gradient's mean-value form, its sign's
        reduction to a face, the bisection rule); ``False, False, "width"`` is plain interval bisection
        (the benchmark's baseline).

    Returns
    -------
    LineBound
        ``proven`` / ``not reached`` / ``undecided`` with boxes, seconds and the margin ``min_G``.
    """
    l, b, Vp = (_q(params_exact[k]) for k in ("l", "b", "Vp_max"))
    ex, ey = (_q(v) for v in E0)
    ux, uy = (_q(v) for v in direction)
    sp_, tm = _q(speed), _q(t_max)
    dom = {"t": ["0", str(tm)], "w": [str(W_RANGE[0]), str(W_RANGE[1])]}
    line = {"E0": [str(ex), str(ey)], "u": [str(ux), str(uy)], "speed": str(sp_)}
    if ux * ux + uy * uy != 1:
        return LineBound("undecided", str(tm), dom, reason="the direction is not an exact unit vector", line=line)
    if not ex * ex + ey * ey > l * l:
        return LineBound("undecided", str(tm), dom, reason="the evader starts inside the capture disc", line=line)
    if not (tm > 0 and sp_ >= 0):
        return LineBound("undecided", str(tm), dom, reason="t_max must be > 0 and the speed >= 0", line=line)
    pot = _Potential(l, b, Vp, sp_, (ex, ey), (ux, uy))
    f = ArbFunction(("t", "w"), pot.value, pot.gradient, expr="g_X(t,w)(0, +y) - Vp t")
    cert = prove_positive(f, {"t": (fmpq(0), tm), "w": W_RANGE}, max_boxes=max_boxes, derivative=derivative,
                          monotone=monotone, split=split)
    verdict = {True: "proven", False: "not reached", None: "undecided"}[cert.verdict]
    # the domain the prover itself ran (what the record's covers states), not the one built above
    return LineBound(verdict, str(tm), {k: list(v) for k, v in cert.domain.items()}, cert.boxes, cert.seconds,
                     None if cert.min_lower == float("inf") else cert.min_lower,
                     cert.witness and {**cert.witness, "G": cert.witness_value}, cert.reason, line, cert.control)


def float_line_bound(l: float, b: float, Vp: float, speed: float, E0, u, n_w: int = 720, t_hi: float | None = None) -> float:
    """The potential bound ``inf{t : Psi(t) <= Vp t}`` in floating point (evidence and tests; not a proof).

    ``Psi(t)`` is the minimum of ``g`` over the circle by a dense ``w`` grid refined by a bounded search, the
    first crossing by a ``t`` scan and bisection.

    Parameters
    ----------
    l, b, Vp, speed : float
        Capture radius, half axle, pursuer and evader speed.
    E0, u : pair of float
        Start and unit direction of the evader's line.
    n_w : int
        Grid points on the circle.
    t_hi : float, optional
        Search horizon (default: where the pursuer surely catches up, ``(|E0| + l)/(Vp - speed)``, times two).

    Returns
    -------
    float
        The estimated bound (``0`` if the evader starts captured).
    """
    E0, u = np.asarray(E0, float), np.asarray(u, float)
    if np.hypot(*E0) <= l:
        return 0.0

    def g(x, y):
        D = np.hypot(x, y)
        return D + np.minimum(b, D) * np.arctan2(np.abs(x), np.abs(y))

    ws = np.linspace(0, 2 * math.pi, n_w, endpoint=False)

    def H(t):
        cx, cy = E0 + speed * t * u
        v = g(cx + l * np.sin(ws), cy + l * np.cos(ws))
        k = int(np.argmin(v))
        h = 2 * math.pi / n_w
        r = minimize_scalar(lambda w: g(cx + l * math.sin(w), cy + l * math.cos(w)), bounds=(ws[k] - h, ws[k] + h),
                            method="bounded", options={"xatol": 1e-13})
        return min(float(v[k]), float(r.fun)) - Vp * t

    t_hi = t_hi or 2 * (np.hypot(*E0) + l) / max(Vp - speed, 1e-9)
    ts = np.linspace(0, t_hi, 400)
    prev = H(0.0)
    for t0, t1 in zip(ts, ts[1:]):
        cur = H(t1)
        if cur <= 0 < prev:
            return float(brentq(H, t0, t1, xtol=1e-13))
        prev = cur
    return math.inf

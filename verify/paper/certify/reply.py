r"""A rigorous lower bound on the pursuer's best reply to an evader committed to a straight line (issue 13).

The refutations of ``universal-surface``, ``partition-ocp`` and ``proposition-1`` rest on an evader that
commits to one straight line and a pursuer whose best reply, solved by CasADi/IPOPT, captures later
than the paper's value ``V``. This module makes that rigorous: :func:`line_capture_lower_bound`
proves, in Arb ball arithmetic (python-flint), that **every** admissible pursuer control captures the
evader on the line strictly after a given time ``t_max``; with ``t_max`` above a rigorous enclosure
of ``V`` the claimed value is not the value (:func:`reply_bound_witness`).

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
:func:`potential_rate_identity`). Hence, on the smooth branches:

* ``D > b`` (``k = b``): ``dg/dt = s nu (-cos a + (b/D) sin a) - s sigma b omega``. With ``r = b/D`` in
  ``[0, 1]`` the function ``-cos a + r sin a`` increases on ``[0, pi/2]`` from ``-1`` to ``r <= 1``, so the
  coefficient of ``nu`` lies in ``[-1, 1]``, that of ``omega`` is ``b`` in modulus.
* ``D < b`` (``k = D``): ``dg/dt = s nu (sin a - (1 + a) cos a) - s sigma D omega``. The function
  ``h(a) = sin a - (1 + a) cos a`` has ``h' = (1 + a) sin a >= 0``, ``h(0) = -1``, ``h(pi/2) = 1``; the
  coefficient of ``omega`` is ``D < b`` in modulus.

In both, ``dg/dt >= -|nu| - b |omega| = -c``. The dependence on ``(nu, omega)`` is linear, so it is enough
that ``1 + dg/dt / Vp >= 0`` at the four vertices ``(nu, omega) = (+-Vp, 0), (0, +-Vp/b)`` of the polytope
(scaled by the cost rate); :func:`potential_inequality_certificate` proves the six resulting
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
(:func:`us_value`); in Region III the synthesis' (and the closed loop's) value is
``(q - l)/(Vp - Ve) + sigma`` for the rotating characteristic from the US point ``(0, q)`` that reaches the
state after the retro-time ``sigma`` (rotate in place until aligned, then straight along the US,
against the evader's strategy), enclosed by a Krawczyk test on that 2 x 2 system
(:func:`region3_value_enclosure`), started from the synthesis' own inversion
(:func:`synthesis_value_enclosure`) or, without the synthesis' tables, from a scan along the line of
characteristics whose value is the synthesis' float ``V`` (:func:`value_enclosure_from_float`; the
root is accepted as the synthesis' only when its enclosed value agrees with that float).

Certified lower bounds (the corrected statements)
-------------------------------------------------
The same bound certifies what ``universal-surface-corrected`` and ``partition-ocp-corrected`` (b) state:
that the value exceeds the printed one (``(|y| - l)/(Vp - Ve)`` on the axis, the synthesis' ``V`` in
Region III and beside the US) at the sampled states, and by at least the committed line's excess up to
a stated slack: :func:`value_lower_bound` proves capture after ``T_lb = L - slack (1 + L)`` (``L`` the
line's bound, the smaller of the OCP's and the potential's; rounded down by :func:`dyadic_floor`) and,
where that is not proven, after the threshold itself; :func:`lower_bound_method` turns a set of states
into a method's verdict (certified only when every state is proven, and ``T_lb`` at every state where
the potential bound reaches the OCP's, :data:`TIGHT_RTOL`).
"""
from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from functools import lru_cache
from fractions import Fraction
from typing import Mapping

import numpy as np
import sympy as sp
from flint import arb, fmpq

from verify.prover.arb import ArbFunction, CertificateError, Number, dyadic_above, prove_positive, to_fmpq

__all__ = ["exact_direction", "line_capture_lower_bound", "LineBound", "float_line_bound", "us_value",
           "region3_value_enclosure", "synthesis_value_enclosure", "potential_inequality_certificate", "potential_rate_identity",
           "reply_bound_witness", "witness_method", "record_witness_method", "WITNESS_STATEMENT", "W_RANGE",
           "value_enclosure_from_float", "value_lower_bound", "lower_bound_method", "record_lower_bound_method",
           "LOWER_BOUND_STATEMENT", "SLACK", "TIGHT_RTOL", "dyadic_floor"]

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
    return LineBound(verdict, str(tm), dom, cert.boxes, cert.seconds,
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
    from scipy.optimize import brentq, minimize_scalar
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


# ----- the claimed values, enclosed ----------------------------------------------------------------------
def us_value(params_exact: Mapping[str, Number], speed: Number, y: Number) -> fmpq:
    """The printed value on the US, ``(|y| - l)/(Vp - Ve)`` (Sec. 4.2, Lemma 5), as an exact rational."""
    l, Vp, v, yy = to_fmpq(params_exact["l"]), to_fmpq(params_exact["Vp_max"]), to_fmpq(speed), to_fmpq(y)
    return (abs(yy) - l) / (Vp - v)


def _region3_system(l, b, Vp, V):
    """SymPy: the Region III characteristic from ``(0, q)`` after retro-time ``sigma`` minus the state ``(x0, y0)``,
    and its value.

    The costate leaving the US (``characteristics.us_tributary_costate``): ``V_y = 1/(Vp - V)``,
    ``V_x = (a + V sqrt(1 + V_y^2 (a^2 - V^2)))/(a^2 - V^2)`` with ``a = Vp q / b``; the evader runs along it,
    the pursuer turns in place: ``X = R(Vp sigma / b)((0, q) - V sigma d)`` (``R`` clockwise), and the value is
    ``(q - l)/(Vp - V) + sigma`` (``Synthesis.families``, Region III).
    """
    q, sg, x0, y0 = sp.symbols("q sigma x0 y0", positive=True)   # q >= y_c, sigma > 0 in Region III
    a = Vp * q / b
    Vy = 1 / (Vp - V)
    Vx = (a + V * sp.sqrt(1 + Vy**2 * (a**2 - V**2))) / (a**2 - V**2)
    n = sp.sqrt(Vx**2 + Vy**2)
    r0, r1 = -V * sg * Vx / n, q - V * sg * Vy / n
    th = Vp * sg / b
    F1 = sp.cos(th) * r0 + sp.sin(th) * r1 - x0
    F2 = -sp.sin(th) * r0 + sp.cos(th) * r1 - y0
    return (q, sg, x0, y0), (F1, F2), (q - l) / (Vp - V) + sg


@lru_cache(maxsize=16)
def _region3_functions(l: str, b: str, Vp: str, V: str):
    """The compiled system of :func:`_region3_system` at exact parameters (Arb with gradients, and floats)."""
    (q, sg, x0, y0), (F1, F2), val = _region3_system(*(sp.Rational(v) for v in (l, b, Vp, V)))
    xs = [q, sg, x0, y0]
    f1, f2 = ArbFunction.from_sympy(F1, xs), ArbFunction.from_sympy(F2, xs)
    fv = ArbFunction.from_sympy(val, xs, gradient=False)
    num = sp.lambdify(xs, [F1, F2, sp.diff(F1, q), sp.diff(F1, sg), sp.diff(F2, q), sp.diff(F2, sg)], "math")
    return f1, f2, fv, num


@lru_cache(maxsize=16)
def _region3_residual(l: str, b: str, Vp: str, V: str):
    """The residual ``(F1, F2)`` of :func:`_region3_system` as a NumPy function (the vectorized start scan)."""
    (q, sg, x0, y0), (F1, F2), _ = _region3_system(*(sp.Rational(v) for v in (l, b, Vp, V)))
    return sp.lambdify([q, sg, x0, y0], [F1, F2], "numpy")


def region3_value_enclosure(params_exact: Mapping[str, Number], speed: Number, x: float, y: float,
                            guess: tuple[float, float], radius: Number = "1e-8") -> dict:
    """Enclose the Region III value of the synthesis at ``(x, y)`` (by symmetry ``(|x|, |y|)``) by a Krawczyk test.

    The value is ``(q - l)/(Vp - V) + sigma`` at the root ``(q, sigma)`` of the characteristic's equations
    (:func:`_region3_system`); ``guess`` is the synthesis' own inversion (``Synthesis._invert``), Newton-polished
    in floating point. The Krawczyk operator ``K = z - Y F(z) + (I - Y J(Z))(Z - z)`` on the box ``Z`` of the
    given radius around it, ``Y`` the inverse of the float Jacobian at the centre, ``J(Z)`` the Arb
    enclosure of the Jacobian: ``K`` inside ``Z`` proves a unique root in ``Z``, and the value is enclosed
    over ``K``.

    Parameters
    ----------
    params_exact : mapping
        ``l``, ``b``, ``Vp_max`` exact.
    speed : number
        The evader speed of the partition (``Ve_max`` or the lower ``Ve``).
    x, y : float
        The state (its shortest decimals are taken exactly).
    guess : (float, float)
        ``(q, sigma)`` near the root.
    radius : number
        Half width of the Krawczyk box.

    Returns
    -------
    dict
        ``proven`` (bool), ``value`` (the ``arb`` enclosure or ``None``), ``q``, ``sigma`` (strings), ``reason``.
    """
    f1, f2, fv, num = _region3_functions(*(str(_q(params_exact[k])) for k in ("l", "b", "Vp_max")), str(_q(speed)))
    X0 = [_q(abs(float(v))) for v in (x, y)]
    x0f, y0f = (float(v) for v in X0)
    z = np.array(guess, float)
    out = {"proven": False, "value": None, "q": None, "sigma": None, "box_radius": str(_q(radius)), "reason": ""}
    try:
        for _ in range(8):   # Newton polish (the synthesis inverts to ~1e-9)
            a1, a2, j11, j12, j21, j22 = num(z[0], z[1], x0f, y0f)
            z = z - np.linalg.solve([[j11, j12], [j21, j22]], [a1, a2])
        _, _, j11, j12, j21, j22 = num(z[0], z[1], x0f, y0f)
        Yf = np.linalg.inv([[j11, j12], [j21, j22]])
    except (ValueError, ZeroDivisionError, np.linalg.LinAlgError, OverflowError) as exc:
        out["reason"] = f"no float root near the synthesis' inversion ({type(exc).__name__})"
        return out
    if not np.all(np.isfinite(Yf)) or not np.all(np.isfinite(z)):
        out["reason"] = "no float root near the synthesis' inversion"
        return out
    Y = [[arb(_q(float(Yf[i, j]))) for j in range(2)] for i in range(2)]
    zc = [_q(float(v)) for v in z]
    r = _q(radius)
    Zc = [arb(v) for v in zc] + [arb(v) for v in X0]
    Z = [arb.union(arb(v - r), arb(v + r)) for v in zc] + [arb(v) for v in X0]
    Fc = [f1.value(*Zc), f2.value(*Zc)]
    J = [list(f1.gradient(*Z))[:2], list(f2.gradient(*Z))[:2]]
    dz = arb(0, arb(r).upper())
    K = []
    for i in range(2):
        Ki = Zc[i] - (Y[i][0] * Fc[0] + Y[i][1] * Fc[1])
        for j in range(2):
            M = (1 if i == j else 0) - (Y[i][0] * J[0][j] + Y[i][1] * J[1][j])
            Ki = Ki + M * dz
        K.append(Ki)
    inside = all(K[i].is_finite() and K[i].lower() > Z[i].lower() and K[i].upper() < Z[i].upper() for i in range(2))
    out.update(proven=bool(inside), q=K[0].str(20, radius=True), sigma=K[1].str(20, radius=True))
    if inside:
        out["value"] = fv.value(K[0], K[1], *Zc[2:])
    else:
        out["reason"] = "the Krawczyk image is not inside the box: no rigorous root there"
    return out


def synthesis_value_enclosure(Sy, params_exact: Mapping[str, Number], x: float, y: float) -> dict:
    """An Arb enclosure of the synthesis' value ``V`` at ``(x, y)`` where it has a closed form: the US (exact) and
    Region III (:func:`region3_value_enclosure`, from the synthesis' own inversion of its Region III family).

    Parameters
    ----------
    Sy : Synthesis
        The synthesis of ``P(speed)``.
    params_exact : mapping
        The exact parameters.
    x, y : float
        The state.

    Returns
    -------
    dict
        ``value`` (``arb`` or ``None``), ``family`` (the synthesis' code), ``how`` (the closed form used),
        ``float_V`` (the synthesis' float value), ``reason`` when ``value`` is ``None`` or the float value
        lies outside the enclosure (beyond 1e-8 (1 + V): the synthesis' inversion tolerance).
    """
    S = Sy.partition.surfaces
    F = Sy.value(np.array([float(x)]), np.array([float(y)]))
    fam, Vf = int(F.family[0]), float(F.V[0])
    out = {"value": None, "family": Sy.REGION_NAMES.get(fam, str(fam)), "float_V": Vf, "how": None, "reason": ""}
    speed = _q(S.speed)
    if fam == 2:
        out.update(value=arb(us_value(params_exact, speed, y)), how="US: (|y| - l)/(Vp - Ve), exact")
    elif fam == 5:
        data = next(d for d in Sy._tables if d[0].code == 5)
        q, sig, ok = Sy._invert(data[0], data, np.array([[abs(float(x))], [abs(float(y))]]))
        if not ok[0]:
            out["reason"] = "the synthesis' Region III inversion did not converge"
            return out
        try:
            r = region3_value_enclosure(params_exact, speed, x, y, (float(q[0]), float(sig[0])))
        except (NotImplementedError, ArithmeticError, ValueError) as exc:   # a closed form Arb cannot evaluate here
            out["reason"] = f"the Region III closed form could not be enclosed: {type(exc).__name__}: {exc}"
            return out
        out.update(krawczyk={k: r[k] for k in ("proven", "q", "sigma", "box_radius", "reason")})
        if not r["proven"]:
            out["reason"] = r["reason"]
            return out
        out.update(value=r["value"], how=("Region III: (q - l)/(Vp - Ve) + sigma on the characteristic from (0, q), "
                                          "Krawczyk-enclosed (rotate in place sigma, then straight along the US)"))
    else:
        out["reason"] = f"no closed-form enclosure of the synthesis' value in family {out['family']}"
        return out
    v = out["value"]
    if not (v - Vf).contains(0) and abs(float(v.mid()) - Vf) > 1e-8 * (1 + abs(Vf)):
        out["reason"] = f"the synthesis' float V = {Vf!r} lies outside the enclosure {v.str(12, radius=True)}"
        out["value"] = None
    return out


def value_enclosure_from_float(params_exact: Mapping[str, Number], speed: Number, x: float, y: float, V_float: float,
                               family: str = "III", n_scan: int = 400) -> dict:
    """An Arb enclosure of the synthesis' value at ``(x, y)`` identified by its float value, without the synthesis' tables.

    The same closed forms as :func:`synthesis_value_enclosure` (the US exactly, Region III by the Krawczyk test of
    :func:`region3_value_enclosure`), for a caller that has the synthesis' float ``V`` (``partition-ocp``'s solves,
    read from their file cache) but not the synthesis itself, whose tables cost about two seconds per parameter
    set. The Region III start for the Krawczyk test is found on the line ``q = l + (Vp - Ve)(V_float - sigma)``
    (where the characteristic's value is ``V_float``): the ``sigma`` of a scan that makes the characteristic's
    residual smallest, Newton-polished in two dimensions. The root the test proves is the characteristic's; it
    is the synthesis' one when its value agrees with ``V_float`` to ``1e-8 (1 + V)`` (the synthesis' inversion
    tolerance), which is checked: otherwise there is no enclosure.

    Parameters
    ----------
    params_exact : mapping
        ``l``, ``b``, ``Vp_max`` exact.
    speed : number
        The evader speed of the partition.
    x, y : float
        The state.
    V_float : float
        The synthesis' float value there.
    family : {"III", "US"}
        The family whose closed form is used (``"US"`` needs ``x == 0``).
    n_scan : int
        Points of the ``sigma`` scan.

    Returns
    -------
    dict
        ``value`` (``arb`` or ``None``), ``family``, ``how``, ``float_V``, ``reason`` (why ``value`` is ``None``),
        ``krawczyk`` (Region III: the test's box and root).
    """
    out = {"value": None, "family": family, "float_V": float(V_float), "how": None, "reason": ""}
    Vf = float(V_float)
    if not math.isfinite(Vf):
        out["reason"] = "no finite synthesis value"
        return out
    if family == "US":
        if float(x) != 0.0:
            out["reason"] = "the US closed form holds on the axis x = 0 only"
            return out
        out.update(value=arb(us_value(params_exact, speed, y)), how="US: (|y| - l)/(Vp - Ve), exact")
    elif family == "III":
        l, b, Vp = (_q(params_exact[k]) for k in ("l", "b", "Vp_max"))
        V = _q(speed)
        resid = _region3_residual(str(l), str(b), str(Vp), str(V))
        lf, vpf, vf = float(l), float(Vp), float(V)
        x0, y0 = abs(float(x)), abs(float(y))
        # sigma on a linear and a geometric grid (a state beside the US has a short retro-time)
        sgs = np.unique(np.concatenate([np.linspace(0.0, Vf, n_scan + 2)[1:-1], Vf * np.geomspace(1e-7, 0.5, n_scan // 2)]))
        with np.errstate(all="ignore"):   # outside the closed form's domain: nan, dropped
            F1, F2 = resid(lf + (vpf - vf) * (Vf - sgs), sgs, x0, y0)
            res = np.hypot(np.asarray(F1, float), np.asarray(F2, float))
        res[~np.isfinite(res)] = np.inf
        # the scan's local minima, smallest residual first: the root whose value is V_float is near one of them
        loc = [i for i in range(sgs.size) if res[i] < np.inf and (i == 0 or res[i] <= res[i - 1])
               and (i == sgs.size - 1 or res[i] <= res[i + 1])]
        loc.sort(key=lambda i: res[i])
        if not loc:
            out["reason"] = "no Region III characteristic with this value reaches the state (scan)"
            return out
        tried = []
        for i in loc[:4]:
            sg = float(sgs[i])
            try:
                r = region3_value_enclosure(params_exact, speed, x, y, (lf + (vpf - vf) * (Vf - sg), sg))
            except (NotImplementedError, ArithmeticError, ValueError) as exc:
                tried.append(f"{type(exc).__name__}: {exc}")
                continue
            out["krawczyk"] = {k: r[k] for k in ("proven", "q", "sigma", "box_radius", "reason")}
            if not r["proven"]:
                tried.append(r["reason"] or "the Krawczyk test did not prove a root")
                continue
            v = r["value"]
            if not (v - Vf).contains(0) and abs(float(v.mid()) - Vf) > 1e-8 * (1 + abs(Vf)):
                tried.append(f"a root of another value, {v.str(12, radius=True)}")
                continue
            out.update(value=v, how=("Region III: (q - l)/(Vp - Ve) + sigma on the characteristic from (0, q), "
                                     "Krawczyk-enclosed, identified with the synthesis by its float value"))
            break
        if out["value"] is None:
            out["reason"] = (f"no Region III characteristic of value {Vf!r} proven through the state "
                             f"({len(tried)} start(s): {'; '.join(tried)})")
            return out
    else:
        out["reason"] = f"no closed-form enclosure of the synthesis' value in family {family}"
        return out
    v = out["value"]
    if not (v - Vf).contains(0) and abs(float(v.mid()) - Vf) > 1e-8 * (1 + abs(Vf)):
        out["reason"] = (f"the synthesis' float V = {Vf!r} lies outside the enclosure {v.str(12, radius=True)}: "
                         "not the synthesis' characteristic")
        out["value"] = None
    return out


# ----- the key inequality, machine-checked -----------------------------------------------------------------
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


# ----- the witness method ----------------------------------------------------------------------------------
#: what a rigorous reply-bound witness proves (the certificate record's statement)
WITNESS_STATEMENT = ("every pursuer control (Eq. (2): |nu| + b|omega| <= Vp) captures the evader on the exact straight line "
             "E0 + Ve t u strictly after t_max, with t_max above the Arb enclosure of the claimed value: the potential "
             "bound G(t, w) = g_X(0, +y) - Vp t > 0 on [0, t_max] x [0, 63/10], X = E(t) + l (sin w, cos w), proven by "
             "Arb branch-and-bound (verify/paper/certify/reply.py), so the value exceeds the claimed one")


def reply_bound_witness(params, state: tuple[float, float], alpha: float, speed: float, claimed: arb,
                        claimed_label: str, ocp_bound: float | None = None, max_boxes: int = 20_000,
                        bits: int = 40, method: str = "reply-bound-witness") -> dict:
    """Certify that an evader on the OCP's line from ``state`` forces capture after the claimed value.

    ``t_max`` is the least multiple of ``2^-bits`` above the enclosure ``claimed`` (:func:`dyadic_above`); the
    line is the OCP's heading ``alpha`` rounded to an exact unit vector (:func:`exact_direction`). The
    witness is rigorous when :func:`line_capture_lower_bound` proves ``G > 0`` on ``[0, t_max]``: then the
    value is ``> t_max > claimed``.

    Parameters
    ----------
    params : GameParameters
        The parameters (taken exactly).
    state : (float, float)
        The evader's start in the reduced frame.
    alpha : float
        The OCP's evader heading (clockwise from ``+y``).
    speed : float
        The evader's speed.
    claimed : arb
        An enclosure of the claimed value ``V`` (or ``J``).
    claimed_label : str
        How the claimed value was enclosed (for the evidence).
    ocp_bound : float, optional
        The CasADi line bound at the state (for the evidence: the potential bound should match it).
    max_boxes, bits : int
        Budget and the rounding of ``t_max``.
    method : str
        The method name of the record.

    Returns
    -------
    dict
        ``rigorous`` (bool), ``record`` (:func:`~verify.prover.record.certificate_record`, kind ``witness``),
        ``summary`` (one line for a method's detail), ``bound`` (:meth:`LineBound.to_evidence`).
    """
    from verify.prover.record import certificate_record
    t0 = time.perf_counter()
    tm = dyadic_above(claimed, bits)
    u = exact_direction(alpha)
    E0 = (_q(state[0]), _q(state[1]))
    res = line_capture_lower_bound(params.exact(), E0, u, _q(speed), tm, max_boxes=max_boxes)
    fb = float_line_bound(params.l, params.b, params.Vp_max, float(speed), (float(state[0]), float(state[1])),
                          (float(u[0]), float(u[1])))
    secs = time.perf_counter() - t0
    ok = res.verdict == "proven"
    heading = math.degrees(math.atan2(float(u[0]), float(u[1])))
    cl = claimed.str(12, radius=True)
    summary = (f"({float(state[0]):.4g}, {float(state[1]):.4g}) on the line {heading:.4g} deg: "
               + (f"rigorous, every pursuer control captures after t_max = {float(tm):.15g} > {cl} "
                  f"(min G >= {res.min_G:.3g}, {res.boxes} boxes, {secs:.2f} s)" if ok else
                  f"undecided ({res.verdict}: {res.reason}; {res.boxes} boxes)")
               + f"; potential bound {fb:.7g}" + (f" vs the CasADi bound {ocp_bound:.7g}" if ocp_bound is not None else ""))
    rec = certificate_record(
        method, "witness", WITNESS_STATEMENT, {"t": res.domain["t"], "w": res.domain["w"]},
        "proven" if ok else "undecided", boxes=res.boxes, seconds=secs,
        witness={"x": E0[0], "y": E0[1], "u_x": u[0], "u_y": u[1], "speed": _q(speed)},
        claimed_value=cl, claimed_enclosure=claimed_label, t_max=str(tm), min_G_lower_bound=res.min_G,
        potential_bound_float=fb, ocp_bound=ocp_bound, reason=res.reason, bound_verdict=res.verdict)
    return {"rigorous": ok, "record": rec, "summary": summary, "bound": res.to_evidence(), "t_max": str(tm)}


def witness_method(params, candidates, *, max_boxes: int = 20_000, limit: int | None = None,
                   method: str = "reply-bound-witness") -> dict:
    """Run :func:`reply_bound_witness` on a check's refuting states, strongest first: the method's verdict.

    Parameters
    ----------
    params : GameParameters
        The parameters of the states.
    candidates : sequence of dict
        Each with ``state`` (x, y), ``alpha`` (the OCP's evader heading), ``speed``, ``claimed`` (an ``arb``
        enclosure of the claimed value, or ``None``), ``claimed_label`` and ``ocp_bound``; ``reason`` says why
        ``claimed`` is ``None``. The first is the check's own witness (its erratum's).
    max_boxes : int
        Budget of each branch-and-bound.
    limit : int, optional
        Certify at most this many candidates.
    method : str
        The method name of the records.

    Returns
    -------
    dict
        ``status`` (``"refuted"`` when at least one witness is rigorous and the key inequality of the bound is
        proven, ``"failed"`` when none is, ``"skipped"`` without candidates), ``detail``, ``records`` (one
        certificate record per candidate), ``potential_inequality`` (:func:`potential_inequality_certificate`),
        ``seconds``.
    """
    from verify.prover.record import certificate_record
    t0 = time.perf_counter()
    cands = list(candidates)[:limit] if limit is not None else list(candidates)
    ineq = potential_inequality_certificate()
    if not cands:
        return {"status": "skipped", "detail": "no refuting state to certify", "records": [],
                "potential_inequality": ineq, "seconds": round(time.perf_counter() - t0, 4)}
    records, lines, rigorous = [], [], []
    for i, c in enumerate(cands):
        if c.get("claimed") is None:
            rec = certificate_record(method, "witness", WITNESS_STATEMENT, {}, "undecided",
                                     witness={"x": _q(c["state"][0]), "y": _q(c["state"][1]), "speed": _q(c["speed"])},
                                     reason=c.get("reason") or "the claimed value has no rigorous enclosure here",
                                     ocp_bound=c.get("ocp_bound"))
            records.append(rec)
            lines.append(f"({float(c['state'][0]):.4g}, {float(c['state'][1]):.4g}): undecided, {rec['reason']}")
            continue
        try:
            w = reply_bound_witness(params, c["state"], c["alpha"], c["speed"], c["claimed"], c["claimed_label"],
                                    ocp_bound=c.get("ocp_bound"), max_boxes=max_boxes, method=method)
        except ArithmeticError as exc:   # CertificateError (a non-finite enclosure) and the like: undecided, said so
            rec = certificate_record(method, "witness", WITNESS_STATEMENT, {}, "undecided",
                                     witness={"x": _q(c["state"][0]), "y": _q(c["state"][1]), "speed": _q(c["speed"])},
                                     reason=f"{type(exc).__name__}: {exc}", ocp_bound=c.get("ocp_bound"))
            records.append(rec)
            lines.append(f"({float(c['state'][0]):.4g}, {float(c['state'][1]):.4g}): undecided, {rec['reason']}")
            continue
        records.append(w["record"])
        lines.append(w["summary"])
        if w["rigorous"]:
            rigorous.append(i)
    secs = time.perf_counter() - t0
    ineq_ok = ineq["proven"]
    boxes = sum(r["boxes"] for r in records)
    head = (f"{len(rigorous)} of {len(cands)} refuting states rigorous"
            + (" (the check's own witness among them)" if 0 in rigorous else
               f" (not the check's own witness; the first rigorous is candidate {rigorous[0] + 1})" if rigorous else "")
            + f"; {boxes} boxes, {secs:.2f} s in all; the bound's rate inequality at the control vertices "
            + ("proven" if ineq_ok else "NOT proven") + " by Arb")
    # the first rigorous witness in full, the others briefly (all of them are in the certificate records)
    first = rigorous[0] if rigorous else 0
    rest = [f"({float(c['state'][0]):.4g}, {float(c['state'][1]):.4g}) "
            + ("rigorous" if i in rigorous else "undecided") for i, c in enumerate(cands) if i != first]
    body = lines[first] + (f"; the others: {', '.join(rest)}" if rest else "")
    if rigorous and ineq_ok:
        status = "refuted"
        detail = ("rigorous: an evader committed to one exact straight line forces a capture later than the claimed "
                  "value against every pursuer control (Arb potential bound, verify/paper/certify/reply.py): " + head
                  + ". " + body)
    else:
        status = "failed"
        detail = "undecided: no rigorous witness: " + head + ". " + "; ".join(lines)
    return {"status": status, "detail": detail, "records": records, "potential_inequality": ineq,
            "seconds": round(secs, 4)}


def record_witness_method(out, w: dict, extra: Mapping | None = None) -> tuple:
    """Put :func:`witness_method`'s outcome into a check's ``Outcome``: the certificate records
    (:func:`~verify.prover.record.add_certificate`) and ``evidence["reply_bound_witness"]`` (the key inequality's
    certificate, seconds, ``extra``); return ``(status, detail)`` for the check to report under its literal method
    name (``reply-bound-witness``).

    Parameters
    ----------
    out : Outcome
        The check's outcome.
    w : dict
        :func:`witness_method`'s result.
    extra : mapping, optional
        More evidence (for example the seconds spent enclosing the claimed values).

    Returns
    -------
    tuple
        ``(Status, detail)``.
    """
    from verify.core import Status
    from verify.prover.record import add_certificate
    for rec in w["records"]:
        add_certificate(out.evidence, rec)
    out.evidence["reply_bound_witness"] = {"potential_inequality": w["potential_inequality"],
                                           "seconds": w["seconds"], **dict(extra or {})}
    return Status(w["status"]), w["detail"]


# ----- certified lower bounds on the value (the corrected statements) ------------------------------------------
#: the slack of the stated lower bound: the certificate proves capture after ``T_lb = L - SLACK (1 + L)`` (rounded
#: down to a multiple of ``2^-40``), ``L`` the line's bound (the smaller of the OCP's and the potential's). It is the
#: tolerance at which the corrected statements tell a line's bound from the printed value
#: (``optimal_control.BOUND_RTOL``); the boxes grow about as ``SLACK^(-1/2)`` (1e-6 costs three times as many)
SLACK = fmpq(1, 10**5)
#: the potential bound is *tight* at a state when its float value reaches the OCP's line bound to this (relative,
#: ``(1 + L)``): then ``T_lb`` is the OCP's bound up to :data:`SLACK`, and the corrected statement's "by at least
#: the line's excess" is certified up to that slack
TIGHT_RTOL = 1e-7

#: what a certified lower bound on the value states (the certificate record's statement)
LOWER_BOUND_STATEMENT = (
    "every pursuer control (Eq. (2): |nu| + b|omega| <= Vp) captures the evader on the exact straight line E0 + Ve t u "
    "strictly after t_max (the potential bound G(t, w) = g_X(0, +y) - Vp t > 0 on [0, t_max] x [0, 63/10], "
    "X = E(t) + l (sin w, cos w), proven by Arb branch-and-bound, verify/paper/certify/reply.py), so the value at E0 "
    "exceeds t_max; t_max is T_lb = L - slack (1 + L) rounded down to a multiple of 2^-40 (L the line's bound, the "
    "stated lower bound; the slack is in the record) or, where that is not proven, the threshold itself; "
    "t_max >= threshold is checked exactly")


def dyadic_floor(v: Number, bits: int) -> fmpq:
    """The largest multiple of ``2^-bits`` at or below ``v``, exactly (the counterpart of
    :func:`~verify.prover.arb.dyadic_above` for a time to prove: any rational below the bound will do).

    Parameters
    ----------
    v : number
        The value (a float is taken at its shortest decimal).
    bits : int
        Binary digits after the point.

    Returns
    -------
    fmpq
        ``floor(2^bits v) / 2^bits``.
    """
    d = 2**bits
    return fmpq(int((_q(v) * d).floor()), d)


def value_lower_bound(params, state: tuple[float, float], alpha: float, speed: float, threshold: fmpq, *,
                      line_bound: float | None = None, threshold_label: str = "", max_boxes: int = 20_000,
                      slack: fmpq = SLACK, tight_rtol: float = TIGHT_RTOL, bits: int = 40,
                      method: str = "line-beats-radial-certificate") -> dict:
    """Certify that the value at ``state`` exceeds ``threshold``, and where the bound is tight the line's bound itself.

    The evader commits to the OCP's line (heading ``alpha`` rounded to an exact unit vector,
    :func:`exact_direction`). First the stated lower bound ``T_lb = Lm - slack (1 + Lm)`` rounded down to a
    multiple of ``2^-bits``, ``Lm`` the smaller of ``line_bound`` (the OCP's) and the float potential bound
    (:func:`float_line_bound`), is tried when it lies above ``threshold``; if :func:`line_capture_lower_bound`
    proves it, the value is ``> T_lb >= threshold``. Otherwise ``threshold`` itself is tried. Proving
    ``G > 0`` on ``[0, t]`` means every pursuer control captures strictly after ``t``.

    Parameters
    ----------
    params : GameParameters
        The parameters (taken exactly).
    state : (float, float)
        The evader's start in the reduced frame.
    alpha : float
        The OCP's evader heading (clockwise from ``+y``).
    speed : float
        The evader's speed (exact at its shortest decimal).
    threshold : fmpq
        The time to exceed: the printed value exactly, or a rational above an enclosure of the claimed value.
    line_bound : float, optional
        The OCP's line bound at the state (the lower bound the corrected statement states).
    threshold_label : str
        What ``threshold`` is (for the evidence).
    max_boxes : int
        Budget of each branch-and-bound (exhausted: undecided).
    slack : fmpq
        Relative slack of ``T_lb``.
    tight_rtol : float
        The tightness tolerance (:data:`TIGHT_RTOL`).
    bits : int
        Rounding of ``T_lb``.
    method : str
        The method name of the record.

    Returns
    -------
    dict
        ``proven`` (the value exceeds ``threshold``), ``strong`` (it exceeds ``T_lb``), ``tight``, ``t_proven``
        (string or ``None``) and ``t_ok`` (the same ``fmpq``), ``T_lb``, ``record`` (:func:`~verify.prover.record.certificate_record`, kind ``point``),
        ``summary`` (one line).
    """
    from verify.prover.record import certificate_record
    t0 = time.perf_counter()
    thr = _q(threshold)
    u = exact_direction(alpha)
    E0 = (_q(state[0]), _q(state[1]))
    sp_ = _q(speed)
    ex = params.exact()
    fb = float_line_bound(params.l, params.b, params.Vp_max, float(sp_), (float(E0[0]), float(E0[1])),
                          (float(u[0]), float(u[1])))
    Lm = fb if line_bound is None or not math.isfinite(line_bound) else min(float(line_bound), fb)
    tight = line_bound is not None and math.isfinite(fb) and math.isfinite(line_bound) \
        and fb >= line_bound - tight_rtol * (1 + abs(line_bound))
    T_lb = dyadic_floor(Lm - float(slack) * (1 + abs(Lm)), bits) if math.isfinite(Lm) else None
    tries, res, t_ok = [], None, None
    for tm, level in ((T_lb, "T_lb"), (thr, "threshold")):
        if tm is None or (level == "T_lb" and not tm > thr):
            continue
        res = line_capture_lower_bound(ex, E0, u, sp_, tm, max_boxes=max_boxes)
        tries.append({"t_max": str(tm), "level": level, "verdict": res.verdict, "boxes": res.boxes,
                      "seconds": round(res.seconds, 4), "min_G_lower_bound": res.min_G, "reason": res.reason,
                      **({"negative_control": res.control} if res.control else {})})
        if res.verdict == "proven":
            t_ok = tm
            break
    secs = time.perf_counter() - t0
    ok = t_ok is not None and t_ok >= thr
    strong = ok and T_lb is not None and t_ok >= T_lb   # (T_lb <= threshold: implied by the threshold's proof)
    boxes = sum(t["boxes"] for t in tries)
    heading = math.degrees(math.atan2(float(u[0]), float(u[1])))
    where = f"({float(E0[0]):.4g}, {float(E0[1]):.4g}) on the line {heading:.4g} deg"
    if ok:
        summary = (f"{where}: proven, every pursuer control captures after {float(t_ok):.12g}"
                   + (" = T_lb" if t_ok == T_lb else f" (the threshold; T_lb = {float(T_lb):.12g} not proven)"
                      if T_lb is not None and T_lb > thr else " (the threshold)")
                   + f" > {threshold_label or float(thr)} ({boxes} boxes, {secs:.2f} s)")
    else:
        last = tries[-1] if tries else {"verdict": "undecided", "reason": "nothing to prove"}
        summary = f"{where}: undecided ({last['verdict']}: {last['reason'] or 'the bound does not reach it'}; {boxes} boxes)"
    rec = certificate_record(
        method, "point", LOWER_BOUND_STATEMENT,
        {"t": ["0", str(t_ok if ok else (tries[-1]["t_max"] if tries else thr))], "w": [str(W_RANGE[0]), str(W_RANGE[1])]},
        "proven" if ok else "undecided", boxes=boxes, seconds=secs,
        line={"E0": [str(E0[0]), str(E0[1])], "u": [str(u[0]), str(u[1])], "speed": str(sp_)},
        threshold=str(thr), threshold_label=threshold_label, T_lb=None if T_lb is None else str(T_lb),
        t_proven=None if not ok else str(t_ok), strong=strong, tight=tight, line_bound=line_bound,
        potential_bound_float=fb, slack=str(slack), attempts=tries, proof=tries)
    return {"proven": ok, "strong": strong, "tight": tight, "t_proven": None if not ok else str(t_ok), "t_ok": t_ok,
            "T_lb": T_lb, "record": rec, "summary": summary, "seconds": secs, "boxes": boxes,
            "potential_bound": fb}


def lower_bound_method(params_of, candidates, *, what: str, max_boxes: int = 20_000, slack: fmpq = SLACK,
                       method: str = "line-beats-radial-certificate", skip_reason: str = "no state to certify") -> dict:
    """Run :func:`value_lower_bound` at every candidate state: the verdict of a lower-bound certificate method.

    Parameters
    ----------
    params_of : GameParameters or callable
        The parameters, or ``candidate -> GameParameters`` (states of several parameter sets).
    candidates : sequence of dict
        Each with ``state``, ``alpha``, ``speed``, ``threshold`` (``fmpq``, or ``None`` with ``reason``: not set
        up), ``threshold_label``, ``line_bound`` and ``label`` (the state's name in the detail).
    what : str
        What ``threshold`` is, in the detail (for example ``"(|y| - l)/(Vp - Ve)"``).
    max_boxes : int
        Budget of each branch-and-bound.
    slack : fmpq
        Relative slack of the stated lower bound ``T_lb`` (:func:`value_lower_bound`).
    method : str
        The method name of the records.
    skip_reason : str
        The detail when there is no candidate.

    Returns
    -------
    dict
        ``status`` (``"certified"`` when the value is proven to exceed the threshold at every candidate, ``T_lb``
        is proven at every tight one and the bound's key inequality is proven; ``"failed"`` when any is
        undecided, named in the detail; ``"skipped"`` without candidates), ``detail``, ``records``,
        ``potential_inequality``, ``seconds``, ``counts``.
    """
    from verify.prover.record import certificate_record
    t0 = time.perf_counter()
    cands = list(candidates)
    ineq = potential_inequality_certificate()
    if not cands:
        return {"status": "skipped", "detail": skip_reason, "records": [], "potential_inequality": ineq,
                "seconds": round(time.perf_counter() - t0, 4), "counts": {}, "slack": str(slack)}
    records, undecided, weak_only, not_tight, gaps = [], [], [], [], []
    n_strong = 0
    for c in cands:
        lab = c.get("label") or f"({float(c['state'][0]):.4g}, {float(c['state'][1]):.4g})"
        if c.get("threshold") is None:
            records.append(certificate_record(method, "point", LOWER_BOUND_STATEMENT, {}, "undecided",
                                              line={"E0": [str(_q(c["state"][0])), str(_q(c["state"][1]))]},
                                              reason=c.get("reason") or "no threshold"))
            undecided.append(f"{lab}: {c.get('reason') or 'no threshold'}")
            continue
        p = params_of(c) if callable(params_of) else params_of
        try:
            r = value_lower_bound(p, c["state"], c["alpha"], c["speed"], c["threshold"], line_bound=c.get("line_bound"),
                                  threshold_label=c.get("threshold_label", ""), max_boxes=max_boxes, slack=slack,
                                  method=method)
        except ArithmeticError as exc:   # a non-finite enclosure and the like: undecided, said so
            records.append(certificate_record(method, "point", LOWER_BOUND_STATEMENT, {}, "undecided",
                                              line={"E0": [str(_q(c["state"][0])), str(_q(c["state"][1]))]},
                                              reason=f"{type(exc).__name__}: {exc}"))
            undecided.append(f"{lab}: {type(exc).__name__}: {exc}")
            continue
        r["record"]["label"] = lab
        records.append(r["record"])
        if not r["proven"]:
            undecided.append(f"{lab}: {r['summary'].split(': ', 1)[1]}")
            continue
        n_strong += r["strong"]
        if r["tight"] and not r["strong"]:
            weak_only.append(lab)
        if not r["tight"]:
            not_tight.append(f"{lab} (potential bound {r['potential_bound']:.7g} vs the OCP's {c.get('line_bound')})")
        if r["strong"]:
            gaps.append(float(r["t_ok"] - _q(c["threshold"])))   # the certified excess over the threshold (> it)
    secs = time.perf_counter() - t0
    boxes = sum(r["boxes"] for r in records)
    proven = len(cands) - len(undecided)
    ok = not undecided and not weak_only and ineq["proven"]
    head = (f"{proven} of {len(cands)} states: every pursuer control captures the evader on the OCP's line (rounded to an "
            f"exact one) strictly after {what} (Arb potential bound, verify/paper/certify/reply.py), so the value exceeds it; "
            f"at {n_strong} the stated lower bound itself, T_lb = L - {float(slack):g} (1 + L) rounded down (L the line's "
            f"bound), is proven: the value exceeds {what} by at least the proven time minus the threshold"
            + (f" = {min(gaps):.3g} to {max(gaps):.3g}" if gaps else "")
            + f"; {boxes} boxes, {secs:.2f} s; the bound's rate inequality at the control vertices "
            + ("proven" if ineq["proven"] else "NOT proven") + " by Arb")
    if not_tight:
        head += (f"; at {len(not_tight)} the potential bound is below the OCP's line bound (not tight: T_lb from the "
                 "potential bound, so the excess is certified only up to it): " + ", ".join(not_tight[:6])
                 + (" ..." if len(not_tight) > 6 else ""))
    if weak_only:
        head += f"; T_lb not proven although the bound is tight (undecided): {', '.join(weak_only)}"
    if undecided:
        head += f"; undecided at {len(undecided)}: " + "; ".join(undecided[:6]) + (" ..." if len(undecided) > 6 else "")
    return {"status": "certified" if ok else "failed", "detail": head if ok else "undecided: " + head,
            "records": records, "potential_inequality": ineq, "seconds": round(secs, 4),
            "slack": str(slack), "counts": {"states": len(cands), "proven": proven, "T_lb_proven": n_strong,
                                            "not_tight": len(not_tight), "undecided": len(undecided)}}


def record_lower_bound_method(out, w: dict, key: str, extra: Mapping | None = None) -> tuple:
    """Put :func:`lower_bound_method`'s outcome into a check's ``Outcome``: the certificate records
    (:func:`~verify.prover.record.add_certificate`) and ``evidence[key]`` (the key inequality's certificate, counts,
    seconds, ``extra``); return ``(status, detail)`` for the check to report under its literal method name.

    Parameters
    ----------
    out : Outcome
        The check's outcome.
    w : dict
        :func:`lower_bound_method`'s result.
    key : str
        The evidence key.
    extra : mapping, optional
        More evidence.

    Returns
    -------
    tuple
        ``(Status, detail)``.
    """
    from verify.core import Status
    from verify.prover.record import add_certificate
    for rec in w["records"]:
        add_certificate(out.evidence, rec)
    out.evidence[key] = {"potential_inequality": w["potential_inequality"], "counts": w["counts"], "slack": w.get("slack"),
                         "seconds": w["seconds"], **dict(extra or {})}
    return Status(w["status"]), w["detail"]

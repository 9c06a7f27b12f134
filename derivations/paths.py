"""Appendix A and Sections 4.2/5: the usable part, the retro-time paths and the singular surfaces.

Everything here follows from :mod:`.hamiltonian` by the method of characteristics:
on the terminal circle ``(l sin s, l cos s)`` the costate is ``rho_s n`` with the outward
normal ``n = (sin s, cos s)``; while the pursuer goes straight (``omega = 0``) the costate
is constant (:func:`derivations.hamiltonian.adjoint`), so the evader runs along ``n`` and
the retro-time path is a straight line (Eq. (A.1)/(11)) until a switching function
changes sign (Lemma 6). Angles ``s`` are measured clockwise from the positive y-axis.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derivations._persist import derivation
from derivations.hamiltonian import isaacs
from derivations.model import reduced_kinematics
from derivations.symbols import Ve, Vp, Vx, Vy, b, l, omega, phi, rho, rho_d, rho_v, s, tau, u1, u2, v1, v2, x, y

__all__ = ["UsablePart", "usable_part", "RetroPath", "retro_path", "RotatingPath", "rotating_path", "Switching", "switching",
           "TransitionSurface", "transition_surface", "Barrier", "barrier", "QUADRANTS"]

#: sign patterns (sign sin s, sign cos s) of the four quadrants of the reduced space
QUADRANTS = {"I": (1, 1), "II": (-1, 1), "III": (-1, -1), "IV": (1, -1)}
_Sn, _Cn = sp.symbols("S_n C_n", positive=True)  # |sin s|, |cos s|


@dataclass(frozen=True)
class UsablePart:
    """The usable part (Sec. 4.2): where the pursuer can force the state through the terminal circle.

    ``normal_velocity`` is ``n . f`` on the circle; ``omega_coefficient`` is its ``omega``
    term (zero: rotation does not move the state across the circle); ``penetration`` is
    ``max_v min_u n . f = Ve - Vp |cos s|``, negative exactly on the usable part;
    ``costate_magnitude`` solves the main equation with ``grad V = rho n`` in quadrant I.
    """

    normal_velocity: sp.Expr
    omega_coefficient: sp.Expr
    penetration: sp.Expr
    condition: sp.Expr          # |cos s| > rho_v
    angle: sp.Expr              # S = acos(rho_v), quadrant I arc s in [0, S)
    costate_magnitude: sp.Expr  # 1/(Vp cos s - Ve)
    main_equation_q1: sp.Expr   # the main equation with grad V = rho n, in C_n = cos s > 0 (quadrant I)
    terminal_controls: tuple[sp.Expr, sp.Expr]  # (sigma1, sigma2) at the terminal point, quadrant I


@derivation
def usable_part() -> UsablePart:
    """Derive the usable part from the kinematics and the main equation."""
    k = reduced_kinematics()
    on_circle = {x: l * sp.sin(s), y: l * sp.cos(s)}
    nf = sp.expand(sp.sin(s) * k.xdot_unicycle + sp.cos(s) * k.ydot_unicycle).subs(on_circle)
    nf = sp.expand(nf)
    om_coef = sp.simplify(nf.coeff(omega))
    nf_no_omega = sp.simplify(nf - om_coef * omega)
    # max over v: v1 cos(v2 - s) <= Ve; min over nu in [-Vp, Vp] of -nu cos s = -Vp |cos s|
    penetration = Ve - Vp * sp.Abs(sp.cos(s))
    I = isaacs()
    grad = {Vx: rho * sp.sin(s), Vy: rho * sp.cos(s)}
    sig = tuple(sp.simplify(sg.subs(grad).subs(on_circle)) for sg in (I.sigma1, I.sigma2))
    # quadrant I (cos s > 0): both switching functions are -rho cos s / 2 < 0 -> u1 = u2 = +Vp
    me = I.main_equation.subs(grad).subs(on_circle)
    me_q1 = sp.simplify(me.subs({sp.sin(s): sp.sqrt(1 - _Cn**2), sp.cos(s): _Cn}))
    rho_sol = sp.solve(sp.Eq(me_q1, 0), rho)
    return UsablePart(nf_no_omega + om_coef * omega, om_coef, penetration,
                      sp.Abs(sp.cos(s)) > Ve / Vp, sp.acos(Ve / Vp),
                      rho_sol[0].subs(_Cn, sp.cos(s)) if len(rho_sol) == 1 else sp.nan, me_q1, sig)


@dataclass(frozen=True)
class RetroPath:
    """A retro-time straight path from the terminal point at angle ``s`` (Eq. (A.1), Eq. (11)).

    ``forward`` is the front arc (the robot drives forward, ``u1 = u2 = +Vp``; sign ``+`` in
    (A.1)), ``backward`` the back arc (``u1 = u2 = -Vp``; sign ``-``). ``tau_c`` is the
    retro-time at which the path meets the y-axis, ``y_axis_hit`` the point's ``y``.
    """

    forward: tuple[sp.Expr, sp.Expr]
    backward: tuple[sp.Expr, sp.Expr]
    tau_c: sp.Expr
    y_axis_hit_forward: sp.Expr
    y_axis_hit_backward: sp.Expr


@derivation
def retro_path() -> RetroPath:
    """Integrate the retro-time dynamics ``dX/dtau = -f`` with constant controls from the circle."""
    k = reduced_kinematics()
    paths = []
    for sgn in (+1, -1):
        controls = {u1: sgn * Vp, u2: sgn * Vp, v1: Ve, v2: s}  # evader along the normal (Eq. (8))
        fx, fy = (sp.simplify(e.subs(controls)) for e in (k.xdot, k.ydot))
        # omega = 0, so f does not depend on the state: X(tau) = X(0) - int_0^tau f
        tt = sp.Symbol("tau_", nonnegative=True)
        X = l * sp.sin(s) - sp.integrate(fx, (tt, 0, tau))
        Y = l * sp.cos(s) - sp.integrate(fy, (tt, 0, tau))
        paths.append((sp.expand(X), sp.expand(Y)))
    (xf, yf), (xb, yb) = paths
    tc = sp.solve(sp.Eq(sp.factor(xf), 0), tau)
    tc = [c for c in tc if c != 0 and not c.has(sp.sin(s))] or tc
    tau_c = sp.simplify(tc[0])
    return RetroPath((xf, yf), (xb, yb), tau_c, sp.simplify(yf.subs(tau, tau_c)), sp.simplify(yb.subs(tau, tau_c)))


@dataclass(frozen=True)
class RotatingPath:
    """A retro-time path while the pursuer turns in place (Regions II, III and the fan, Table 1).

    With the wheels ``(u1, u2) = (Vp, -Vp)`` (``nu = 0``, ``omega = -Vp / b``) the costate is constant in the world,
    so the evader runs along a fixed world direction whose angle off the robot's heading grows at ``Vp / b`` in
    retro-time: ``v2(sigma) = theta + Vp sigma / b``. From ``(x0, y0)`` with ``(sin theta, cos theta) = (st, ct)``
    the path is ``X(sigma) = R(Vp sigma / b) ((x0, y0) - Ve sigma (st, ct))`` (``R`` clockwise); ``residual`` is
    ``dX/dsigma + f`` along it (zero: it solves the retro-time equations ``dX/dsigma = -f``).
    """

    x: sp.Expr
    y: sp.Expr
    symbols: tuple            # (x0, y0, st, ct, sigma)
    residual: tuple


@derivation
def rotating_path() -> RotatingPath:
    """The closed-form retro path of a turn in place, checked against ``dX/dsigma = -f`` (Eq. (1))."""
    k = reduced_kinematics()
    x0, y0, st, ct = sp.symbols("x0 y0 st ct", real=True)
    sig = sp.Symbol("sigma", nonnegative=True)
    D = Vp * sig / b
    r0, r1 = x0 - Ve * sig * st, y0 - Ve * sig * ct
    X = sp.cos(D) * r0 + sp.sin(D) * r1
    Y = sp.cos(D) * r1 - sp.sin(D) * r0
    # v2 = theta + D: its sine and cosine from (st, ct) by the addition formulas
    sv, cv = st * sp.cos(D) + ct * sp.sin(D), ct * sp.cos(D) - st * sp.sin(D)
    on = {u1: Vp, u2: -Vp, v1: Ve}
    f = [e.subs(on).subs({sp.sin(v2): sv, sp.cos(v2): cv}).subs({x: X, y: Y}) for e in (k.xdot, k.ydot)]
    res = tuple(sp.simplify(sp.expand(sp.diff(Z, sig) + fz)) for Z, fz in zip((X, Y), f))
    return RotatingPath(X, Y, (x0, y0, st, ct, sig), res)


@dataclass(frozen=True)
class Switching:
    """Lemma 6 by quadrant: which switching function changes sign along the straight path, and when.

    ``cases[q]`` holds, for quadrant ``q`` of the terminal point, ``sigma1(tau)`` and
    ``sigma2(tau)`` (in ``|sin s| = S_n``, ``|cos s| = C_n``), which control switches
    (``"u1"``/``"u2"``), the sign of the other one (constant), and ``tau_s``.
    """

    cases: dict
    tau_s: sp.Expr        # b cos s / (Vp sin s), quadrant I
    tau_s_abs: sp.Expr    # |b cos s / (Vp sin s)|, every quadrant
    reach_y_axis_first: sp.Expr  # tau_s - tau_c, quadrant I
    s_c: sp.Expr                 # atan(rho_v rho_d): tau_c <= tau_s iff s <= s_c (quadrant I)


def _sign(expr):
    if expr.is_positive:
        return 1
    if expr.is_negative:
        return -1
    return None


@derivation
def switching() -> Switching:
    """Derive Lemma 6 (and the comparison ``tau_c`` vs ``tau_s`` behind Lemmas 8 and 9)."""
    I, P = isaacs(), retro_path()
    cases = {}
    for q, (ss, cs) in QUADRANTS.items():
        sub = {sp.sin(s): ss * _Sn, sp.cos(s): cs * _Cn}
        path = P.forward if cs > 0 else P.backward
        X, Y = (e.subs(sub) for e in path)
        grad = {Vx: rho * ss * _Sn, Vy: rho * cs * _Cn}
        sig = [sp.factor(sp.expand(sg.subs(grad).subs({x: X, y: Y}))) for sg in (I.sigma1, I.sigma2)]
        signs0 = [_sign(sg.subs(tau, 0)) for sg in sig]
        entry = {"sigma1": sig[0], "sigma2": sig[1], "initial_signs": signs0}
        for i, sg in enumerate(sig):
            roots = [rt for rt in sp.solve(sp.Eq(sg, 0), tau) if _sign(rt) == 1]
            if _sign(sg) is not None:
                entry[f"u{i + 1}"] = "constant sign"
            elif roots:
                entry[f"u{i + 1}"] = "switches"
                entry["switches"] = f"u{i + 1}"
                entry["tau_s"] = sp.simplify(roots[0])
                # linear in tau with a non-zero slope: the sign really changes at the root
                entry["slope"] = sp.simplify(sg.diff(tau))
        cases[q] = entry
    tau_s = b * sp.cos(s) / (Vp * sp.sin(s))
    gap = sp.simplify(tau_s - P.tau_c)
    return Switching(cases, tau_s, sp.Abs(tau_s), gap, sp.atan(rho_v * rho_d))


@dataclass(frozen=True)
class TransitionSurface:
    """Eq. (9): the end points of the quadrant-I straight paths at ``tau_s``, for ``s`` in ``(s_c, S]``."""

    x: sp.Expr
    y: sp.Expr
    at_s_c: tuple[sp.Expr, sp.Expr]   # should be (0, y_c): the TS starts on the y-axis at the US end


@derivation
def transition_surface() -> TransitionSurface:
    """Evaluate the retro-time path of Eq. (A.1) at the switching time of Lemma 6."""
    P, W = retro_path(), switching()
    X, Y = (sp.simplify(e.subs(tau, W.tau_s).subs(Ve, rho_v * Vp)) for e in P.forward)
    sc = W.s_c
    at = tuple(sp.simplify(sp.expand_trig(e.subs(s, sc)).subs(b, rho_d * l)) for e in (X, Y))
    return TransitionSurface(X, Y, at)


@dataclass(frozen=True)
class Barrier:
    """Lemma 7 and Lemma 11: the barrier from the BUP and its polar radius.

    The barrier is the straight retro-time path from the BUP (``s = S``) up to the switch
    of Lemma 6; ``meets_y_axis_gap`` is ``tau_s(S) - tau_c`` and ``gap_factorization`` the
    identity ``tau_s(S) - tau_c = l/(Ve tan S) (rho_v rho_d - tan S)``.
    """

    start: tuple[sp.Expr, sp.Expr]
    direction: tuple[sp.Expr, sp.Expr]
    end: tuple[sp.Expr, sp.Expr]
    tangency: sp.Expr              # n . f at the BUP under straight motion (0: semipermeable)
    meets_y_axis_gap: sp.Expr
    gap_factorization_residual: sp.Expr
    radius: sp.Expr                # r_B(phi)


@derivation
def barrier() -> Barrier:
    """Derive the barrier segment and Eq. (A.3)."""
    P, W, U = retro_path(), switching(), usable_part()
    S = U.angle
    X, Y = P.forward
    start = tuple(sp.simplify(e.subs(tau, 0).subs(s, S)) for e in (X, Y))
    direction = tuple(sp.simplify(e.diff(tau).subs(s, S)) for e in (X, Y))
    end = tuple(sp.simplify(e.subs(tau, W.tau_s).subs(s, S)) for e in (X, Y))
    k = reduced_kinematics()
    nf = (sp.sin(s) * k.xdot + sp.cos(s) * k.ydot).subs({u1: Vp, u2: Vp, v1: Ve, v2: s, x: l * sp.sin(s),
                                                         y: l * sp.cos(s)})
    tangency = sp.simplify(nf.subs(s, S))
    gap = sp.simplify(W.tau_s.subs(s, S) - P.tau_c)
    tanS = sp.tan(S)
    resid = sp.simplify((gap - l / (Ve * tanS) * ((Ve / Vp) * (b / l) - tanS)))
    # the barrier line through `start` with `direction`, in polar coordinates (r sin phi, r cos phi)
    R = sp.Symbol("R", positive=True)
    line = sp.Eq((R * sp.sin(phi) - start[0]) * direction[1] - (R * sp.cos(phi) - start[1]) * direction[0], 0)
    radius = sp.solve(line, R)[0]
    return Barrier(start, direction, end, tangency, gap, resid, sp.simplify(radius))

"""Section 4.4: Isaacs' Hamiltonian, the main equation, the optimal controls (Eq. (8)) and the adjoint.

The payoff is the capture time (Eq. (5)), so the running cost is 1 and the
Hamiltonian is ``H = V_x xdot + V_y ydot + 1``; the pursuer minimizes, the evader
maximizes, and the main equation is ``min_u max_v H = 0``.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derivations._persist import derivation
from derivations.model import reduced_kinematics
from derivations.symbols import Ve, Vp, Vx, Vy, omega, t, u1, u2, v1, v2, x, y

__all__ = ["Isaacs", "isaacs", "Adjoint", "adjoint"]


@dataclass(frozen=True)
class Isaacs:
    """The Hamiltonian and everything Isaacs' method derives from it.

    ``sigma1``, ``sigma2`` are the switching functions (the coefficients of ``u1``, ``u2``
    in ``H``); the pursuer's minimizing controls are ``u_i* = -Vp sign(sigma_i)``.
    ``evader_gain`` is the evader's part of ``H`` and ``evader_gain_at_optimum`` its
    value at Eq. (8); ``main_equation`` is ``min_u max_v H`` (to be set to zero).
    """

    H: sp.Expr
    sigma1: sp.Expr
    sigma2: sp.Expr
    u1_opt: sp.Expr
    u2_opt: sp.Expr
    rest: sp.Expr                       # H with the u-terms removed
    second_derivatives: tuple[sp.Expr, ...]  # d2H/du_i du_j: all zero -> H is affine in u
    evader_gain: sp.Expr
    v1_opt: sp.Expr
    sin_v2_opt: sp.Expr
    cos_v2_opt: sp.Expr
    rho: sp.Expr
    direction_identity_residual: sp.Expr  # (rho - gain) - rho (1 - cos(v2 - v2*)); zero proves gain <= rho
    main_equation: sp.Expr


@derivation
def isaacs() -> Isaacs:
    """Derive the Hamiltonian of Eq. (1), the switching functions, Eq. (8) and the main equation."""
    k = reduced_kinematics()
    H = sp.expand(Vx * k.xdot + Vy * k.ydot + 1)
    sig1, sig2 = sp.factor(H.diff(u1)), sp.factor(H.diff(u2))
    second = (H.diff(u1, 2), H.diff(u2, 2), H.diff(u1, u2))
    rest = sp.expand(H - sig1 * u1 - sig2 * u2)
    # evader: H contains v1 (V_x sin v2 + V_y cos v2); maximise over v2 then v1 in [0, Ve]
    gain = sp.expand(rest - rest.subs(v1, 0)) / v1
    gain = sp.simplify(gain)
    rho = sp.sqrt(Vx**2 + Vy**2)
    s_opt, c_opt = Vx / rho, Vy / rho
    # V_x sin v2 + V_y cos v2 = rho cos(v2 - v2*) with (sin v2*, cos v2*) = (V_x, V_y)/rho
    v2s = sp.Symbol("v_2^*", real=True)
    cos_shift = sp.expand(sp.expand_trig(sp.cos(v2 - v2s))).subs({sp.sin(v2s): s_opt, sp.cos(v2s): c_opt})
    gap = sp.simplify(rho - gain) - sp.simplify(rho * (1 - cos_shift))
    main = sp.simplify(rest.subs(v1, 0)) + Ve * rho - Vp * (sp.Abs(sig1) + sp.Abs(sig2))
    return Isaacs(H, sig1, sig2, -Vp * sp.sign(sig1), -Vp * sp.sign(sig2), rest, second, gain,
                  Ve, s_opt, c_opt, rho, sp.simplify(gap), main)


@dataclass(frozen=True)
class Adjoint:
    """The adjoint (costate) equations and what they imply.

    ``Vx_dot``, ``Vy_dot`` are ``-dH/dx``, ``-dH/dy``; ``norm_rate`` is
    ``d/dt (V_x^2 + V_y^2)`` (zero: ``|grad V|`` is constant); ``world_direction_rate``
    is the time derivative of the evader's optimal direction expressed in the world frame
    (zero: the evader runs on a straight line in the realistic space), for any ``omega``.
    """

    Vx_dot: sp.Expr
    Vy_dot: sp.Expr
    norm_rate: sp.Expr
    world_direction_rate: tuple[sp.Expr, sp.Expr]


@derivation
def adjoint() -> Adjoint:
    """Derive the adjoint equations and the two invariants of the ``adjoint`` claim."""
    k = reduced_kinematics()
    Hw = sp.expand(Vx * k.xdot_unicycle + Vy * k.ydot_unicycle + 1)  # in (omega, nu): covers both controls
    Vxd, Vyd = -Hw.diff(x), -Hw.diff(y)
    norm_rate = sp.simplify(2 * Vx * Vxd + 2 * Vy * Vyd)
    # evader's world direction: (V_x e_x + V_y e_y)/|grad V|, e_x = (sin th, -cos th), e_y = (cos th, sin th)
    th = sp.Function("theta")(t)
    X, Y = sp.Function("V_x")(t), sp.Function("V_y")(t)
    ex = sp.Matrix([sp.sin(th), -sp.cos(th)])
    ey = sp.Matrix([sp.cos(th), sp.sin(th)])
    w = (X * ex + Y * ey) / sp.sqrt(X**2 + Y**2)
    rates = {th.diff(t): omega, X.diff(t): Vxd.subs({Vx: X, Vy: Y}), Y.diff(t): Vyd.subs({Vx: X, Vy: Y})}
    wdot = tuple(sp.simplify(c.diff(t).subs(rates)) for c in w)
    return Adjoint(Vxd, Vyd, norm_rate, wdot)

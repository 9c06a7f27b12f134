"""Section 3: the reduced-space kinematics (Eq. (1)) and the wheel-speed map (Eq. (2)).

Conventions (Section 3 and Fig. 1): the reduced frame is fixed to the robot, its
y-axis along the heading and its x-axis to the robot's right; ``v2`` is the evader's
direction of motion measured clockwise from the heading; ``u1`` drives the left wheel
and ``u2`` the right wheel (wheel radius 1), ``omega`` is counter-clockwise positive.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derivations._persist import derivation
from derivations.symbols import Vp, b, nu, omega, t, u1, u2, v1, v2, x, y

__all__ = ["Kinematics", "reduced_kinematics", "WheelMap", "wheel_map", "AffineForm", "affine_form"]


@dataclass(frozen=True)
class Kinematics:
    """Eq. (1) derived: ``xdot``, ``ydot`` in terms of ``(omega, nu)`` and of the wheel speeds."""

    xdot_unicycle: sp.Expr  # in omega, nu
    ydot_unicycle: sp.Expr
    xdot: sp.Expr           # in u1, u2 (Eq. (1))
    ydot: sp.Expr


@derivation
def reduced_kinematics() -> Kinematics:
    """Derive Eq. (1) by differentiating the evader's coordinates in the robot's rotating frame.

    World frame: pursuer ``P(t)`` with heading angle ``theta(t)``, ``Pdot = nu h``,
    ``thetadot = omega``, ``h = (cos theta, sin theta)``; the right-hand axis is
    ``e_x = (sin theta, -cos theta)``. The evader's world velocity is
    ``v1 (sin v2 e_x + cos v2 e_y)``. The reduced state is ``(x, y) = ((E-P).e_x, (E-P).e_y)``.
    """
    th = sp.Function("theta")(t)
    Px, Py, Ex, Ey = (sp.Function(n)(t) for n in ("P_x", "P_y", "E_x", "E_y"))
    ex = sp.Matrix([sp.sin(th), -sp.cos(th)])
    ey = sp.Matrix([sp.cos(th), sp.sin(th)])
    rel = sp.Matrix([Ex - Px, Ey - Py])
    X, Y = rel.dot(ex), rel.dot(ey)
    evader_velocity = v1 * (sp.sin(v2) * ex + sp.cos(v2) * ey)
    rates = {th.diff(t): omega, Px.diff(t): nu * sp.cos(th), Py.diff(t): nu * sp.sin(th),
             Ex.diff(t): evader_velocity[0], Ey.diff(t): evader_velocity[1]}
    # express E - P back in reduced coordinates: E - P = x e_x + y e_y
    back = {Ex: Px + x * ex[0] + y * ey[0], Ey: Py + x * ex[1] + y * ey[1]}
    xdot = sp.simplify(X.diff(t).subs(rates).subs(back))
    ydot = sp.simplify(Y.diff(t).subs(rates).subs(back))
    wheels = wheel_map()
    on_wheels = {omega: wheels.omega, nu: wheels.nu}
    return Kinematics(xdot, ydot, sp.expand(xdot.subs(on_wheels)), sp.expand(ydot.subs(on_wheels)))


@dataclass(frozen=True)
class WheelMap:
    """Eq. (2) derived: the linear map ``(u1, u2) -> (nu, omega)`` and the image of the control square."""

    nu: sp.Expr
    omega: sp.Expr
    matrix: sp.Matrix                 # (nu, omega) = M (u1, u2)
    vertex_images: tuple[tuple[sp.Expr, sp.Expr], ...]
    bound: sp.Expr                    # (Vp - |nu|)/b, the largest |omega| at speed nu


@derivation
def wheel_map() -> WheelMap:
    """Derive Eq. (2) from the wheel velocities (Section 3, wheel radius 1, ``u1`` left, ``u2`` right).

    ``nu = (v_l + v_r)/2`` and ``omega = (v_r - v_l)/(2b)``. The control set is the square
    ``[-Vp, Vp]^2``; the map is invertible, so the set of reachable ``(nu, omega)`` is the
    convex hull of the images of the square's four vertices.
    """
    nu_ = (u1 + u2) / 2
    om_ = (u2 - u1) / (2 * b)
    M = sp.Matrix([[sp.Rational(1, 2), sp.Rational(1, 2)], [-1 / (2 * b), 1 / (2 * b)]])
    verts = [(Vp, Vp), (Vp, -Vp), (-Vp, -Vp), (-Vp, Vp)]
    images = tuple(tuple(sp.simplify(c) for c in M * sp.Matrix(v)) for v in verts)
    return WheelMap(nu_, om_, M, images, (Vp - sp.Abs(nu)) / b)


@dataclass(frozen=True)
class AffineForm:
    """Eq. (1) as ``qdot = f0 + G_u (u1, u2) + G_e (w1, w2)``, with ``(w1, w2) = v1 (sin v2, cos v2)``.

    The evader's velocity in the robot's frame is ``w``, so the evader's control set is the
    disc ``|w| <= Ve``; the pursuer's is the square ``[-Vp, Vp]^2``. ``residual`` is Eq. (1)
    minus the affine form (zero: the split is exact).
    """

    f0: sp.Matrix
    G_u: sp.Matrix
    G_e: sp.Matrix
    w: tuple[sp.Symbol, sp.Symbol]
    residual: sp.Matrix


@derivation
def affine_form() -> AffineForm:
    """Split Eq. (1) into drift, pursuer and evader parts (the form a level-set solver takes)."""
    k = reduced_kinematics()
    w1, w2 = sp.symbols("w_1 w_2", real=True)
    q = sp.Matrix([k.xdot, k.ydot])
    qw = q.subs({v1 * sp.sin(v2): w1, v1 * sp.cos(v2): w2})
    zero = {u1: 0, u2: 0, w1: 0, w2: 0}
    f0 = qw.subs(zero)
    G_u = qw.jacobian([u1, u2])
    G_e = qw.jacobian([w1, w2])
    back = {w1: v1 * sp.sin(v2), w2: v1 * sp.cos(v2)}
    affine = f0 + G_u * sp.Matrix([u1, u2]) + G_e * sp.Matrix([w1, w2])
    residual = sp.simplify(q - affine.subs(back))
    return AffineForm(f0, G_u, G_e, (w1, w2), residual)

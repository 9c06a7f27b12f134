"""Isaacs' equation at the universal surface in the viscosity sense (issue 28, item 5).

On the y-axis beyond ``y_c = l / rho_v`` (Lemma 5) the synthesis of [29] is ``V_s = (y - l)/(Vp - Ve)`` (the US,
Sec. 4.2) and beside it Region III: rotating characteristics leave the US at ``(0, y0)`` with the costate
``(a(y0), c)`` (:func:`verify.paper.game.characteristics.us_tributary_costate`). Everything below is derived from
:func:`derivations.paths.retro_path`, :func:`derivations.hamiltonian.isaacs` and
:func:`derivations.model.reduced_kinematics`:

* **The value and its one-sided gradients on the axis.** The forward retro path at ``s = 0`` (Eq. (11)) gives
  ``V_s(0, y) = (y - l)/(Vp - Ve)`` and ``c = dV_s/dy = 1/(Vp - Ve)``. Region III's forward map
  ``(y0, sigma) -> X`` (in retro-time the robot turns at ``Vp / b`` while the evader runs along the costate) has an
  invertible Jacobian at ``sigma = 0``; the gradient ``p`` of ``V_s = V_s(0, y0) + sigma`` solves
  ``J^T p = (c, 1)``, whose first component is ``a``, the root of the rotation-branch main equation
  ``1 - Vp y a / b + Ve sqrt(a^2 + c^2) = 0`` (``jacobian_residual`` is zero on it). By the symmetry
  ``x -> -x`` of Eq. (1) (``u1 <-> u2``, ``v2 -> -v2``, ``symmetry_residual``) the gradient from ``x < 0`` is
  ``(-a, c)``. Since ``a > 0``, ``V_s(x, y) = V_s(0, y) + c dy + a |x| + o(|x| + |dy|)``: a convex kink, with
  Frechet subdifferential ``D^- V_s = {(p, c) : |p| <= a}`` and empty superdifferential.
* **The viscosity test.** With ``H(x, p) = min_u max_v p . f(x, u, v) + 1`` (``isaacs().main_equation``, Isaacs'
  condition holds: Eq. (1) separates the players), the value of the minimum-time game is a viscosity solution of
  ``H(x, DV) = 0`` outside the target, with the convention that makes the minimum-time function of a pure control
  problem one (validated in the tests on ``T = 1 - |x|``, a concave kink that passes, and ``T = |x|``, a convex kink
  that fails): a *supersolution* needs ``H(x, p) <= 0`` for every ``p`` in ``D^- V``, a *subsolution*
  ``H(x, p) >= 0`` for every ``p`` in ``D^+ V``. At ``(0, y)``, ``H((p, c)) = 1 - Vp c + Ve sqrt(p^2 + c^2)`` for
  ``0 <= p <= b c / y`` (straight drive, increasing in ``p``) and ``1 - Vp y p / b + Ve sqrt(p^2 + c^2)`` for
  ``b c / y <= p <= a`` (rotation, decreasing): zero at both ends of the subdifferential and largest at the corner
  ``p* = b c / y``, where the pursuer is indifferent (``sigma_2 = 0``):
  ``H(p*) = Ve c (sqrt(1 + b^2 / y^2) - 1) = Ve c b^2 / (y (y + sqrt(y^2 + b^2))) > 0``. So ``V_s`` is a viscosity
  subsolution on the axis and not a supersolution, at every ``y > y_c``, for all parameters with ``0 < Ve < Vp``.
* **The evader's best heading.** ``max_{p in D^- V_s} H`` equals the instantaneous game on the one-sided directional
  derivative ``D V_s(x; w) = c w_y + a |w_x|`` with the evader committing first:
  ``max_e min_u D V_s(x; f(x, u, e)) + 1 = H(p*)``, at the heading ``psi* = atan(b / y)`` off the axis (either side),
  against which the pursuer's best reply turns at ``omega = -e_x / y`` (the state stays on the axis) and drives at
  ``Vp - b |omega|``. With the pursuer committing first the figure is larger,
  ``min_u max_e D V_s + 1 = Ve (sqrt(a^2 + c^2) - c)`` (drive straight, the evader takes the costate direction
  ``(a, c)``); it is not the test of the value (a non-anticipative pursuer sees the evader's control).
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derivations._persist import derivation
from derivations.hamiltonian import isaacs
from derivations.model import reduced_kinematics
from derivations.paths import retro_path, rotating_path
from derivations.symbols import Ve, Vp, Vx, Vy, b, s, tau, u1, u2, v1, v2, x, y

__all__ = ["AxisViscosity", "axis_viscosity", "PIECES", "resolve_abs", "check_holds"]

#: the pursuer's two plays on the pieces of the subdifferential: straight for ``0 <= p <= b c / y``, rotation beyond
PIECES = ("straight", "rotate")

_p, _q = sp.symbols("p q", positive=True)            # a subgradient's x-component, a positive offset
_d = sp.Symbol("d", positive=True)                   # Vp - Ve > 0
_C = sp.Symbol("C", positive=True)                   # V_y on the axis (c = 1/(Vp - Ve) > 0)
_Y = sp.Symbol("Y", positive=True)                   # y on the axis beyond y_c
_a = sp.Symbol("a", positive=True)                   # the one-sided V_x at x = 0+, as a symbol
_e1, _e2 = sp.symbols("e_1 e_2", real=True)          # the evader's velocity in the robot's frame
_psi = sp.Symbol("psi", real=True)


@dataclass(frozen=True)
class AxisViscosity:
    """The viscosity test of Isaacs' equation at ``(0, y)``, ``y > y_c``, in closed form (module docstring).

    Expressions in ``y, l, b, V_p, V_e`` (and ``p``, the x-component of a subgradient, in :attr:`hamiltonian`).
    ``checks`` maps a name to a SymPy expression that is identically zero (``*_residual``) or to the bool SymPy
    decides (``*_positive``, ``*_negative``, ``*_signs``): the facts the argument uses, each derived here.
    """

    value_on_axis: sp.Expr          # V_s(0, y) = (y - l)/(Vp - Ve), from the retro path at s = 0
    c: sp.Expr                      # dV_s/dy on the axis
    a: sp.Expr                      # one-sided V_x at x = 0+ (Region III's costate on the US)
    main_equation_a: sp.Expr        # the rotation-branch main equation in the symbol ``a`` (zero at :attr:`a`)
    hamiltonian: dict               # piece -> H((p, c)) at (0, y) on that piece of [0, a]
    kink_subgradient: sp.Expr       # p* = b c / y: the maximizer of H over the subdifferential
    margin: sp.Expr                 # H(p*) = max over D^- V_s of H, rationalized (manifestly positive)
    heading: sp.Expr                # psi* = atan(b / y): the evader's best heading off the axis
    evader_commits: sp.Expr         # max_e min_u D V_s(x; f) + 1
    pursuer_commits: sp.Expr        # min_u max_e D V_s(x; f) + 1
    pursuer_reply_omega: sp.Expr    # the pursuer's best turn rate against the heading psi*: -e_x / y
    checks: dict


def resolve_abs(expr: sp.Expr, at: dict) -> sp.Expr:
    """``expr`` with every ``Abs(g)`` replaced by ``g`` or ``-g``, the sign of ``g`` decided by SymPy at the substitution
    ``at`` (a representative of the piece, in positive symbols); ``ValueError`` if a sign is not decided."""
    def rep(g):
        sgn = sp.factor(sp.together(g.subs(at)))
        if sgn.is_nonnegative:
            return g
        if sgn.is_nonpositive:
            return -g
        raise ValueError(f"the sign of {g} is not decided at {at}")
    return expr.replace(sp.Abs, rep)


def check_holds(name: str, value) -> bool:
    """Whether one entry of :attr:`AxisViscosity.checks` holds: a ``*_residual`` is zero (each entry of a tuple), a
    ``*_positive`` / ``*_negative`` / ``*_signs`` fact is ``True`` (SymPy decided it; ``None``, undecided, does not
    hold)."""
    vals = value if isinstance(value, tuple) else (value,)
    if name.endswith("_residual"):
        return all(sp.sympify(v) == 0 for v in vals)
    return all(v is True for v in vals)


@derivation
def axis_viscosity() -> AxisViscosity:
    """Derive the value, the one-sided gradients and the viscosity test on the US (module docstring)."""
    checks: dict = {}
    I, k = isaacs(), reduced_kinematics()
    d_of = {Vp: Ve + _d}                                                  # Vp > Ve
    # --- the value on the axis: the forward retro path at s = 0 (Eq. (11)), inverted for tau
    X0, Y0 = (e.subs(s, 0) for e in retro_path().forward)
    checks["axis_path_residual"] = sp.simplify(X0)                       # the path stays on the axis
    V_axis = sp.factor(sp.solve(sp.Eq(Y0, y), tau)[0])
    c = sp.factor(V_axis.diff(y))
    checks["c_positive"] = c.subs(d_of).is_positive
    # --- the one-sided V_x: the main equation at (0, Y), V = (a, C), on the rotation branch Y a > b C
    rho_a = sp.sqrt(_a**2 + _C**2)
    at_axis = {x: 0, y: _Y, Vx: _a, Vy: _C}
    main_a = resolve_abs(I.main_equation.subs(at_axis), {_a: _C * b / _Y + _q})
    kk = Vp * _Y / b                                                      # the turn rate times y
    # squared (Vp Y a / b - 1 = Ve rho) it is a quadratic in a; of its two roots a_+ = a_root and a_- only a_+ has
    # Vp Y a / b - 1 >= 0 (the unsquared equation), on the US where Vp Y / b > Ve
    quad = sp.expand((kk * _a - 1) ** 2 - Ve**2 * rho_a**2)
    disc = sp.sqrt(1 + _C**2 * (kk**2 - Ve**2))
    a_root, a_other = ((kk + sgn * Ve * disc) / (kk**2 - Ve**2) for sgn in (1, -1))
    checks["root_quadratic_residual"] = tuple(sp.simplify(sp.together(sp.expand(quad.subs(_a, r))))
                                              for r in (a_root, a_other))
    checks["quadratic_degree_residual"] = sp.degree(quad, _a) - 2
    # Vp Y / b > Ve on the US (y > y_c = l Vp / Ve >= b Vp / Ve as l >= b, so Vp y / b > Vp^2 / Ve > Ve)
    on_us = {_Y: b * (Ve + _d) / Ve + _q}

    def on_us_sign(e):
        return sp.factor(sp.together(sp.radsimp(e.subs(on_us).subs(d_of))))
    checks["root_branch_positive"] = on_us_sign(kk * a_root - 1).is_positive
    # a_-: (Vp Y a_- / b - 1)(k^2 - Ve^2)/Ve = Ve - k disc < Ve - k < 0, as disc^2 - 1 = C^2 (k^2 - Ve^2) > 0
    checks["other_root_residual"] = sp.simplify((kk * a_other - 1) * (kk**2 - Ve**2) / Ve - (Ve - kk * disc))
    checks["disc_above_one_positive"] = on_us_sign(disc**2 - 1).is_positive
    checks["speed_gap_positive"] = on_us_sign(kk - Ve).is_positive
    # --- Region III's forward map (y0, sigma) -> X at sigma = 0 (the synthesis's _rotate_xy) and the gradient of
    # V_s = V0(y0) + sigma it gives: J^T p = (dV0/dy0, 1)
    th_s, th_c = _a / rho_a, _C / rho_a                                   # sin, cos of the costate direction
    R = rotating_path()                                                   # the turn in place, u = (Vp, -Vp)
    x0_, y0_, st_, ct_, sig = R.symbols
    at = {x0_: 0, y0_: _Y, st_: th_s, ct_: th_c}                          # from P0 = (0, y0) along the costate
    Xr, Yr = R.x.subs(at), R.y.subs(at)
    checks["rotating_path_residual"] = R.residual
    J = sp.Matrix([[Xr.diff(_Y), Xr.diff(sig)], [Yr.diff(_Y), Yr.diff(sig)]]).subs(sig, 0)
    # det J = -(Vp Y / b - Ve sin theta) < 0 (speed_gap_positive, |sin theta| <= 1): the map is a local diffeomorphism
    checks["jacobian_determinant_residual"] = sp.simplify(J.det() + (kk - Ve * th_s))
    grad = J.T.solve(sp.Matrix([_C, 1]))
    checks["gradient_y_residual"] = sp.simplify(grad[1] - _C)
    # p_x - a is the main equation over the Jacobian's pivot: zero exactly on the root a
    checks["jacobian_residual"] = sp.simplify((grad[0] - _a) * (kk - Ve * th_s) - main_a)
    # --- the symmetry x -> -x of Eq. (1): u1 <-> u2, v2 -> -v2 maps f to (-f_x, f_y)
    sw = {x: -x, u1: u2, u2: u1, v2: -v2}
    checks["symmetry_residual"] = (sp.simplify(k.xdot.subs(sw, simultaneous=True) + k.xdot),
                                   sp.simplify(k.ydot.subs(sw, simultaneous=True) - k.ydot))
    # --- H((p, C)) at (0, Y) on the two pieces of the subdifferential [0, a] (p >= 0; p <= 0 by the symmetry)
    pc = b * _C / _Y
    Hfull = I.main_equation.subs({x: 0, y: _Y, Vx: _p, Vy: _C})
    H = {"straight": sp.expand(resolve_abs(Hfull, {_p: pc / (1 + _q)})),
         "rotate": sp.expand(resolve_abs(Hfull, {_p: pc + _q}))}
    checks["H_at_zero_residual"] = sp.simplify(H["straight"].subs(_p, 0).subs(_C, c).subs(_Y, y))   # the US's own
    checks["H_at_a_residual"] = sp.simplify(H["rotate"].subs(_p, _a) - main_a)                    # Region III's
    checks["H_continuous_residual"] = sp.simplify(H["straight"].subs(_p, pc) - H["rotate"].subs(_p, pc))
    checks["straight_increasing_positive"] = sp.simplify(H["straight"].diff(_p)).is_positive
    slope_bound = Ve - kk                                                 # dH/dp < Ve p / rho - Vp Y / b < Ve - kk
    checks["rotate_slope_bound_residual"] = sp.simplify(H["rotate"].diff(_p) - (Ve * _p / sp.sqrt(_p**2 + _C**2) - kk))
    checks["rotate_decreasing_negative"] = on_us_sign(slope_bound).is_negative
    # p* lies inside [0, a]: a - b C / Y = b (Ve (rho_a - C) - main_a + (1 + Ve C - Vp C)) / (Vp Y), and at C = c
    # the last term vanishes: a - b c / y = b Ve (rho_a - c) / (Vp y) > 0
    checks["kink_inside_residual"] = sp.simplify(
        (_a - pc) - (b * Ve * (rho_a - _C) / (Vp * _Y) - b * main_a / (Vp * _Y) + b * (1 + Ve * _C - Vp * _C) / (Vp * _Y)))
    checks["kink_inside_on_axis_residual"] = sp.simplify((1 + Ve * _C - Vp * _C).subs(_C, c))   # zero at C = c
    margin_raw = H["straight"].subs(_p, pc).subs(_C, c).subs(d_of)
    margin = Ve * c * b**2 / (_Y * (_Y + sp.sqrt(_Y**2 + b**2)))
    checks["margin_residual"] = sp.simplify(sp.radsimp(margin_raw - margin.subs(d_of)))
    checks["margin_positive"] = margin.subs(d_of).is_positive
    # --- the instantaneous game on D V_s(x; w) = C w_y + a |w_x|: (nu, omega) on the diamond |nu| + b |omega| <= Vp
    nu_, om_ = sp.symbols("nu omega", real=True)
    fx, fy = om_ * _Y + _e1, -nu_ + _e2                                   # Eq. (1) at x = 0
    on_axis = {x: 0, y: _Y, v1: 1, u1: nu_ - b * om_, u2: nu_ + b * om_}
    checks["kinematics_on_axis_residual"] = tuple(
        sp.simplify(e.subs(on_axis).subs({sp.sin(v2): _e1, sp.cos(v2): _e2}) - f)
        for e, f in ((k.xdot, fx), (k.ydot, fy)))
    # evader first: for fixed e the objective decreases in nu, so nu = Vp - b |omega|, and
    # g(omega) = -C Vp + C b |omega| + a |omega Y + e_1| is convex piecewise linear: its minimum is at a kink,
    # omega = 0 (g = -C Vp + a |e_1|) or omega = -e_1 / Y (g = -C Vp + C b |e_1| / Y), the second not larger (a > b C / Y)
    reply_omega = -_e1 / _Y
    g_turn = _C * _e2 - _C * Vp + _C * b * sp.Abs(_e1) / _Y
    checks["reply_better_residual"] = sp.simplify(
        (_C * _e2 - _C * Vp + _a * sp.Abs(_e1)) - g_turn - sp.Abs(_e1) * (_a - pc))
    evq = g_turn.subs({_e1: Ve * sp.sin(_psi), _e2: Ve * sp.cos(_psi)}).subs(sp.Abs(sp.sin(_psi)), sp.sin(_psi))
    psi_star = sp.atan(b / _Y)
    checks["heading_stationary_residual"] = sp.simplify(evq.diff(_psi).subs(_psi, psi_star))
    checks["heading_maximum_negative"] = sp.simplify(evq.diff(_psi, 2).subs(_psi, psi_star)).is_negative
    evader_commits = sp.simplify(evq.subs(_psi, psi_star).subs(_C, c) + 1)
    checks["evader_commits_residual"] = sp.simplify(sp.radsimp((evader_commits - margin).subs(d_of)))
    # pursuer first: max_e [C e_2 + a |omega Y + e_1|] = a Y |omega| + Ve sqrt(a^2 + C^2); then omega = 0, nu = Vp
    pursuer_commits = 1 - c * Vp + Ve * sp.sqrt(_a**2 + c**2)
    back = {_Y: y}
    return AxisViscosity(V_axis, c, a_root.subs(_C, c).subs(back), main_a.subs(back), {
        n: e.subs(_C, c).subs(back) for n, e in H.items()}, pc.subs(_C, c).subs(back), margin.subs(back),
        psi_star.subs(back), evader_commits.subs(back), pursuer_commits.subs(_a, a_root.subs(_C, c)).subs(back),
        reply_omega.subs(back), checks)

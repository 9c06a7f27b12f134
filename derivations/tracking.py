"""The y-axis beyond ``y_c`` as a tracking surface: a pursuer strategy with a proven capture time (issue 29).

The paper's synthesis is not the value on the axis beyond ``y_c = l Vp / Ve`` (finding synthesis-off-axis,
:mod:`derivations.viscosity`). This module derives what replaces it there, from Eq. (1)
(:func:`derivations.model.reduced_kinematics`) and Isaacs' equation (:func:`derivations.hamiltonian.isaacs`):

* **Tracking.** A pursuer that sees the evader's velocity ``e`` (an Elliott-Kalton non-anticipative strategy) keeps a
  state ``(0, y)`` on the axis by turning at ``omega = -e_x / y`` (``xdot = 0``) and spends the rest of its wheel budget
  ``|nu| + b |omega| <= Vp`` driving: ``nu = Vp - b |e_x| / y`` (one wheel at ``Vp``, the other at
  ``Vp - 2 b |e_x| / y``, inside the square for ``y >= b Ve / Vp``). Then ``ydot = -Vp + b |e_x| / y + e_y``, and over
  the evader's disc the largest ``ydot`` is ``-(Vp - Ve sqrt(1 + b^2 / y^2))`` at the heading ``atan(b / y)`` off the
  axis: the *closing rate* ``Vp - Ve sqrt(1 + b^2/y^2)`` (positive for ``y > Ve b / sqrt(Vp^2 - Ve^2)``).
* **Straight drive below y_c.** A pursuer that drives straight (``omega = 0``) moves the reduced frame by
  translation, so after ``T`` the evader lies in the disc of radius ``Ve T`` about ``(0, y - Vp T)``. At
  ``T = (y - l)/(Vp - Ve)`` that disc lies in the capture disc exactly when ``y <= l Vp / Ve = y_c`` (Lemma 5's
  ``y_c``): from ``(0, y)``, ``y <= y_c``, capture by ``(y - l)/(Vp - Ve)`` against every evader.
* **Radial flight.** Fleeing radially, ``rdot = Ve - nu y / r >= Ve - Vp`` whatever the pursuer does (the turn rate
  drops out): capture not before ``(r - l)/(Vp - Ve)`` from any state. With the line above, the value on the axis for
  ``y <= y_c`` is ``(y - l)/(Vp - Ve)`` exactly.
* **The axis beyond y_c.** Tracking from ``(0, y)`` down to ``(0, y_c)``, then driving straight, captures every
  evader by ``U(y) = (y_c - l)/(Vp - Ve) + F(y) - F(y_c)``, ``F' = 1/(Vp - Ve sqrt(1 + b^2/s^2))``, with the closed
  form :attr:`TrackingSurface.antiderivative`. Switching to the straight drive higher is not possible (the disc
  no longer fits) and lower is worse (the closing rate is below ``Vp - Ve``): ``U`` is the best such composite.
* **Isaacs' equation at the corner.** With the one-sided gradients ``(+-a, C)`` of a convex kink on the axis
  (``a >= b C / y``), the largest ``H`` over the subdifferential is at ``p* = b C / y``:
  ``H = 1 - (Vp - Ve sqrt(1 + b^2/y^2)) C``, zero exactly when ``C`` is the tracking rate ``1 / closing rate``. A
  value with that kink passes the viscosity supersolution test with equality: the axis is then a universal surface
  on which the pursuer's control is singular (it tracks) and the evader heads ``atan(b / y)`` off the axis. This is
  the structure the conjecture ``V*(0, y) = U(y)`` rests on; ``U`` itself is proven only as an upper bound.
* **Rotate, then track.** Off the axis a pursuer that turns in place towards the evader (wheels ``(Vp, -Vp)`` for
  ``x > 0``: ``nu = 0``, ``omega = -Vp / b``) does not move in the world, and the evader's bearing off its heading
  ``phi = atan2(x, y)`` changes at ``phidot = -Vp / b + (y e_x - x e_y) / r^2``, so ``phidot <= -(Vp/b - Ve/l)`` while
  ``r >= l`` (Cauchy-Schwarz; positive as ``b <= l``, ``Ve < Vp``): the bearing reaches 0 (the evader on the
  heading, where the tracking pursuer takes over with ``U``) by ``S = phi_0 / (Vp/b - Ve/l)``, unless the evader is
  captured first. At the bearing's zero at time ``s`` the evader is on the ray at angle ``Vp s / b`` from the heading
  the pursuer started with, within ``Ve s`` of its start ``E_0``, so at most :attr:`TrackingSurface.rotation_reach`
  ``= r cos(delta) + sqrt(Ve^2 s^2 - r^2 sin^2 delta)`` from the pursuer (``delta = Vp s / b - phi_0``,
  ``r = |E_0|``). Hence the pursuer captures every evader by ``sup_{0 <= s <= S} [s + U(rotation_reach(s))]`` with
  ``U`` nondecreasing and 0 inside the disc (a capture during the turn at time ``t`` is no later than the turn's end
  with the evader standing still there, which the supremum covers). Behind (``y < 0``) the pursuer turns towards its
  back and tracks in reverse (the game is symmetric under ``y -> -y`` with the wheels' signs changed).
* **Region III's characteristics.** From ``(0, q)`` with the corner's costate ``p* = (b C / q, C)`` (``C`` the
  tracking rate; it solves the rotation branch's main equation, so Region III's start costate ``(a, C)`` has
  ``a = b C / q`` exactly), in retro-time the pursuer turns in place and the evader runs along the costate; the costate
  rotates with the frame (``dp/dsigma = dH/dz``), ``|p|`` and ``p x z = b C`` stay constant, and so does the turn's
  ``H = 1 - closing C = 0``. The other vertices' ``H`` exceed the turn's by ``Vp (C - V_y)`` (straight), ``Vp (C +
  V_y)`` (reverse) and ``2 Vp C`` (the other turn); with ``V_y = |p| cos(theta + Vp sigma / b)``, ``C = |p| cos
  theta``, ``theta = atan(b / q)``, the turn is Isaacs' minimizer exactly up to ``sigma = (b / Vp)(pi - 2 theta)``,
  where the reverse drive ties with it. The map ``(q, sigma) -> (x, y)`` has a Jacobian affine in ``sigma``,
  negative at ``sigma = 0``, so it folds only once, at :attr:`TrackingSurface.region3_fold_time`. A state's label is ``q = b / sqrt(((Vp - 1/C)/Ve)^2 - 1)`` with ``C = (p x
  z) / b``.
* **Rotate, then switch at the TS.** The paper's pursuer in Region II turns in place until the state reaches Region I
  (bounded, in quadrant I, by the UP, the barrier, the TS and the axis up to ``y_c``), then drives straight. From a
  point of a straight retro-time path from the UP (Eq. (11); Region I, the TS and the barrier are made of them) at
  retro-time ``tau`` the straight drive's disc of radius ``Ve tau`` about ``(x, y - Vp tau)`` is tangent to the capture
  circle from inside, so the straight drive captures every evader from there by ``tau``: by ``tau_s(s) = b cos s /
  (Vp sin s)`` from the TS point of parameter ``s`` (falling in ``s``, from ``l / Ve`` at ``(0, y_c)``), and along the
  barrier by ``tau`` falling linearly from ``tau_s(S) = b Ve / (Vp k)`` at its TS end to 0 at the BUP. The map
  ``(s, tau) -> `` the path's point has Jacobian ``(l - Ve tau)(Vp cos s - Ve) > 0`` inside its domain, so Region I's
  edge, off the circle and the axis, is the TS and the barrier. From a state outside Region I (the straight set
  contains it), the first event of the turn is an entry
  through the TS or the barrier, or an alignment on the axis beyond ``y_c`` (tracking, ``U``), at a point within
  ``Ve s`` of where the evader started; a capture during the turn is through the non-usable part of the circle, and
  the turn, with the evader standing still there, would have brought it to the BUP later. So the pursuer captures
  by ``sup_s`` of ``s`` plus the entry curve's guarantee at its point nearest ``(0, y_c)`` within reach, or ``s +
  U(reach(s))``.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derivations._persist import derivation
from derivations.hamiltonian import isaacs
from derivations.model import reduced_kinematics
from derivations.paths import barrier, retro_path, rotating_path, switching, transition_surface, usable_part
from derivations.symbols import Ve, Vp, Vx, Vy, b, l, rho_d, rho_v, tau, u1, u2, v1, v2, x, y
from derivations.symbols import s as s_up
from derivations.viscosity import check_holds  # one rule for a derived fact (re-exported)

__all__ = ["TrackingSurface", "tracking_surface", "check_holds"]

_s = sp.Symbol("s", positive=True)                 # a point y = s on the axis
_T = sp.Symbol("T", positive=True)                 # a time
_C = sp.Symbol("C", positive=True)                 # V_y on the axis
_q = sp.Symbol("q", positive=True)                 # a positive offset
_k = sp.Symbol("k", positive=True)                 # sqrt(Vp^2 - Ve^2)
_psi = sp.Symbol("psi", real=True)                 # the evader's heading off the axis
_nu, _om = sp.symbols("nu omega", real=True)
_r = sp.Symbol("r", positive=True)                 # the evader's distance at the start of a turn
_d = sp.Symbol("delta", real=True)                 # the ray's angle off the start's bearing


@dataclass(frozen=True)
class TrackingSurface:
    """The tracking surface on the y-axis (module docstring), in closed form.

    Expressions in ``y`` (or ``s``), ``l``, ``b``, ``V_p``, ``V_e``. ``checks`` maps a name to a SymPy expression that
    is identically zero (``*_residual``) or to the bool SymPy decides (``*_positive``): the facts used, each derived.
    """

    closing_rate: sp.Expr          # Vp - Ve sqrt(1 + b^2/y^2): the slowest approach under tracking
    tracking_rate: sp.Expr         # 1 / closing_rate: dU/dy beyond y_c
    heading: sp.Expr               # atan(b / y): the evader's best heading against tracking
    tracking_omega: sp.Expr        # the pursuer's turn rate that keeps x = 0, in the evader's e_x (symbol ``e_x``)
    wheels: tuple                  # (u1, u2) while tracking an evader with e_x > 0
    straight_time: sp.Expr         # (y - l)/(Vp - Ve): the straight drive's guarantee for y <= y_c
    y_c: sp.Expr                   # l Vp / Ve: where the straight drive's disc stops fitting
    straight_set: sp.Expr          # k |x| + Ve y - Vp l (<= 0: the straight drive captures every evader)
    straight_set_lower: sp.Expr    # Ve |x| - k y (<= 0 too: the closest approach T* is not in the past)
    straight_set_time: sp.Expr     # the straight drive's guaranteed capture time from a state of that set
    antiderivative: sp.Expr        # F(s), F' = tracking_rate(s) for s > Ve b / sqrt(Vp^2 - Ve^2)
    upper_bound: sp.Expr           # U(y) for y >= y_c
    corner_hamiltonian: sp.Expr    # H((b C / y, C)) at (0, y): 1 - closing_rate C
    rotation_bearing_rate: sp.Expr  # phidot while turning in place towards an evader at x > 0, in (e_x, e_y)
    rotation_reach: sp.Expr        # in r, delta, T (= s): the farthest point of the ray within Ve s of the start
    edge_time: sp.Expr             # the straight drive's guarantee on the straight set's front edge, in x (= |x|)
    edge_corner: sp.Expr           # x of the front edge's end on the capture circle: k l / Vp
    edge_entry: sp.Expr            # in z_x, z_y, T: the front edge's smallest x within Ve T of (z_x, z_y)
    edge_exit: sp.Expr             # ... and its largest (the edge's line meets the disc between the two)
    edge_entry_discriminant: sp.Expr  # its discriminant (no point of the edge is within reach where it is < 0)
    ts_point: tuple                # (x, y) of the TS point of UP angle s (Eq. (9))
    ts_time: sp.Expr               # tau_s(s): the straight drive's guarantee there (falls in s)
    barrier_ends: tuple            # ((x, y) of the BUP, (x, y) of the barrier's TS end)
    barrier_end_time: sp.Expr      # tau_s(S) = b Ve / (Vp k): the guarantee at the TS end (linear to 0 at the BUP)
    region3_path: tuple            # (x, y) of Region III's characteristic from (0, q) after retro-time sigma (s, sigma)
    region3_costate: tuple         # (V_x, V_y) along it, with C the tracking rate at q (symbol C)
    region3_margins: tuple         # H of the straight, reverse and other-turn vertices minus the turn's, along it
    region3_switch_time: sp.Expr   # (b / Vp)(pi - 2 atan(b / q)): where the reverse vertex ties with the turn
    region3_label: sp.Expr         # q of the characteristic through a state, from C = (p x z) / b
    region3_jacobian: sp.Expr      # det d(x, y)/d(q, sigma) along Region III's characteristics: affine in sigma
    region3_fold_time: sp.Expr     # the sigma where that determinant vanishes (beyond the tie: no fold before it)
    checks: dict

    def region3_symbols(self) -> tuple[sp.Symbol, sp.Symbol, sp.Symbol]:
        """``(q, sigma, C)`` of Region III's fields: the label (the symbol named ``s``), the retro-time and the
        tracking rate at ``q`` (the costate's symbol)."""
        X = self.region3_path[0]
        (q,) = {v for v in X.free_symbols if v.name == "s"}
        (sig,) = {v for v in X.free_symbols if v.name == "sigma"}
        (C,) = {v for v in self.region3_costate[0].free_symbols if v.name == "C"}
        return q, sig, C


@derivation
def tracking_surface() -> TrackingSurface:
    """Derive the tracking closing rate, the straight drive's guarantee, ``U`` and the corner's Hamiltonian."""
    checks: dict = {}
    kin, I = reduced_kinematics(), isaacs()
    ex, ey = sp.symbols("e_x e_y", real=True)
    # --- Eq. (1) in (nu, omega) with the evader's velocity e: the wheels u1 = nu - b omega, u2 = nu + b omega
    uni = {u1: _nu - b * _om, u2: _nu + b * _om}
    ev = {v1 * sp.sin(v2): ex, v1 * sp.cos(v2): ey}
    xdot = sp.expand(kin.xdot.subs(uni)).subs(ev)
    ydot = sp.expand(kin.ydot.subs(uni)).subs(ev)
    # --- tracking at (0, y): xdot = 0 fixes omega; the rest of the budget drives
    om_track = sp.solve(sp.Eq(xdot.subs(x, 0), 0), _om)[0]
    checks["tracking_omega_residual"] = sp.simplify(om_track + ex / y)
    nu_track = Vp - b * sp.Abs(om_track)
    yd = sp.simplify(ydot.subs({x: 0, _om: om_track, _nu: nu_track}))
    # the evader at speed Ve, heading psi in [0, pi/2] off the axis (e_x >= 0; the other side by x -> -x)
    yd_psi = yd.subs({ex: Ve * sp.sin(_psi), ey: Ve * sp.cos(_psi)}).subs(sp.Abs(sp.sin(_psi)), sp.sin(_psi))
    yd_psi = yd_psi.subs(sp.Abs(Ve * sp.sin(_psi) / y), Ve * sp.sin(_psi) / y)
    heading = sp.atan(b / y)
    checks["heading_stationary_residual"] = sp.simplify(sp.diff(yd_psi, _psi).subs(_psi, heading).subs(y, _s))
    closing = Vp - Ve * sp.sqrt(1 + b**2 / y**2)
    checks["closing_rate_residual"] = sp.simplify((yd_psi.subs(_psi, heading) + closing).subs(y, _s))
    # a maximum: the function Ve (cos psi + (b/y) sin psi) - Vp has second derivative -(its value + Vp) < 0
    checks["heading_maximum_residual"] = sp.simplify(sp.diff(yd_psi, _psi, 2) + (yd_psi + Vp))
    # the wheels while tracking an evader with e_x > 0 (omega < 0: the right wheel at Vp - 2 b e_x / y)
    wheels = tuple(sp.simplify(w.subs({_nu: nu_track, _om: om_track}).subs(sp.Abs(ex / y), ex / y)) for w in
                   (uni[u1], uni[u2]))
    checks["wheels_residual"] = (sp.simplify(wheels[0] - Vp), sp.simplify(wheels[1] - (Vp - 2 * b * ex / y)))
    # inside the square when 2 b Ve / y <= 2 Vp, i.e. y >= b Ve / Vp, which holds beyond y_c (l >= b, Ve < Vp)
    # --- radial flight: r rdot = x xdot + y ydot with e = Ve (x, y)/r; the turn rate drops out
    rr = sp.sqrt(x**2 + y**2)
    rdot_r = sp.expand((x * xdot + y * ydot).subs({ex: Ve * x / rr, ey: Ve * y / rr}))
    checks["radial_turn_free_residual"] = sp.simplify(sp.diff(rdot_r, _om))
    checks["radial_rate_residual"] = sp.simplify(rdot_r - (Ve * rr - _nu * y))
    # --- the straight drive: at T = (y - l)/(Vp - Ve) the disc of radius Ve T about (0, y - Vp T) touches the capture
    # disc from inside (|y - Vp T| + Ve T = l), with y - Vp T >= 0 exactly for y <= l Vp / Ve
    T_s = (y - l) / (Vp - Ve)
    centre = sp.simplify(y - Vp * T_s)
    checks["straight_fit_residual"] = sp.simplify(centre + Ve * T_s - l)
    y_c = sp.solve(sp.Eq(centre, 0), y)[0]
    checks["y_c_residual"] = sp.simplify(y_c - l * Vp / Ve)
    checks["centre_sign_residual"] = sp.simplify(centre - Ve * (y_c - y) / (Vp - Ve))
    # off the axis: f(T) = |(x, y - Vp T)| + Ve T - l is convex in T, stationary where (y - Vp T) / |.| = Ve / Vp,
    # i.e. y - Vp T = Ve |x| / k, and its minimum there is (k |x| + Ve y - Vp l) / Vp: the straight drive captures
    # every evader from (x, y) (y >= Ve |x| / k) iff k |x| + Ve y <= Vp l; on the axis iff y <= y_c
    kk = sp.sqrt(Vp**2 - Ve**2)
    ax = sp.Symbol("X", positive=True)                                  # |x|
    f_T = sp.sqrt(ax**2 + (y - Vp * _T) ** 2) + Ve * _T - l
    T_star = (y - Ve * ax / kk) / Vp
    vk = {Vp: sp.sqrt(_k**2 + Ve**2)}                                    # Vp > Ve: Vp^2 - Ve^2 = k^2
    checks["straight_set_stationary_residual"] = sp.simplify(sp.diff(f_T, _T).subs(_T, T_star).subs(vk))
    checks["straight_set_minimum_residual"] = sp.simplify(
        (f_T.subs(_T, T_star) - (kk * ax + Ve * y - Vp * l) / Vp).subs(vk))
    straight_set = kk * sp.Abs(x) + Ve * y - Vp * l
    straight_set_lower = Ve * sp.Abs(x) - kk * y
    checks["straight_set_lower_residual"] = sp.simplify((Vp * kk * T_star + straight_set_lower.subs(x, ax)).subs(vk))
    # the first T with f(T) = 0: (Vp^2 - Ve^2) T^2 - 2 (Vp y - Ve l) T + x^2 + y^2 - l^2 = 0, the smaller root
    disc_ = (Vp * y - Ve * l) ** 2 - kk**2 * (x**2 + y**2 - l**2)
    set_time = ((Vp * y - Ve * l) - sp.sqrt(disc_)) / kk**2
    checks["straight_set_time_residual"] = sp.simplify(sp.expand(
        (kk**2 * _T**2 - 2 * (Vp * y - Ve * l) * _T + x**2 + y**2 - l**2).subs(_T, set_time)))
    # on the axis below y_c (y = y_c - q, q > 0, so Vp l - Ve y = Ve q > 0) it is the straight drive's (y - l)/(Vp - Ve)
    below = {y: y_c - _q}
    checks["straight_set_axis_residual"] = sp.simplify(sp.radsimp(
        (set_time.subs(x, 0).subs(below) - T_s.subs(below)).subs(vk)))
    # --- U: F' = 1/closing rate, in closed form with k = sqrt(Vp^2 - Ve^2) (valid for k s > Ve b)
    u = sp.sqrt(_s**2 + b**2)
    F = ((Vp * _s + Ve * u) / _k**2
         + Vp * Ve * b / (2 * _k**3) * (sp.log((_k * _s - Ve * b) / (_k * _s + Ve * b))
                                        + sp.log((_k * u - Vp * b) / (_k * u + Vp * b))))
    dF = sp.diff(F, _s)
    rate_s = 1 / closing.subs(y, _s)
    on_k = {Vp: sp.sqrt(_k**2 + Ve**2)}
    checks["antiderivative_residual"] = sp.simplify(sp.radsimp(sp.together((dF - rate_s).subs(on_k))))
    F_y = F.subs(_k, sp.sqrt(Vp**2 - Ve**2))
    U = T_s.subs(y, y_c) + F_y.subs(_s, y) - F_y.subs(_s, y_c)
    # --- Isaacs' H at the corner's kink subgradient p* = (b C / y, C), on the axis
    Hc = I.main_equation.subs({x: 0, y: _s, Vx: b * _C / _s, Vy: _C})
    Hc = sp.simplify(Hc.replace(sp.Abs, lambda g: g if sp.simplify(g.subs({_C: 1, _s: 2, b: 1})).is_nonnegative else -g))
    checks["corner_residual"] = sp.simplify(sp.radsimp(Hc - (1 - closing.subs(y, _s) * _C)))
    # H = 0 at C = 1 / closing rate: the tracking rate is the smallest C a kink there admits
    checks["corner_zero_residual"] = sp.simplify(Hc.subs(_C, rate_s))
    # the closing rate below y_c's straight rate Vp - Ve: tracking is slower, so the switch is best at y_c
    gap = Ve * b**2 / (_s * (_s + sp.sqrt(_s**2 + b**2)))
    checks["closing_gap_residual"] = sp.simplify(sp.radsimp((Vp - Ve) - closing.subs(y, _s) - gap))
    checks["closing_below_straight_positive"] = gap.is_positive
    # --- rotate, then track: in place towards an evader at x > 0 (wheels (Vp, -Vp), inside the square)
    rot = {_nu: 0, _om: -Vp / b}
    checks["rotation_wheels_residual"] = (sp.simplify(uni[u1].subs(rot) - Vp), sp.simplify(uni[u2].subs(rot) + Vp))
    bearing_rate = sp.simplify(((y * xdot - x * ydot) / (x**2 + y**2)).subs(rot))
    checks["rotation_bearing_rate_residual"] = sp.simplify(bearing_rate - (-Vp / b + (y * ex - x * ey) / (x**2 + y**2)))
    # the ray's farthest point within the disc of radius Ve s about the start: the larger root of
    # rho^2 - 2 rho r cos(delta) + r^2 = Ve^2 s^2
    reach = _r * sp.cos(_d) + sp.sqrt(Ve**2 * _T**2 - _r**2 * sp.sin(_d) ** 2)
    checks["rotation_reach_residual"] = sp.simplify(sp.expand(reach**2 - 2 * reach * _r * sp.cos(_d) + _r**2
                                                              - Ve**2 * _T**2))
    # --- rotate, then drive: the front edge k x + Ve y = Vp l (x >= 0) of the straight set, y = (Vp l - k x)/Ve.
    # The disc fits exactly there (a double root), so the guarantee is linear in x: l/Ve at (0, y_c), 0 at the corner
    ye = (Vp * l - kk * ax) / Ve
    on_edge = {x: ax, y: ye}
    checks["edge_double_root_residual"] = sp.simplify(sp.expand(disc_.subs(on_edge)))
    edge_time = l / Ve - Vp * ax / (kk * Ve)
    checks["edge_time_residual"] = sp.simplify(sp.radsimp(((Vp * y - Ve * l) / kk**2).subs(on_edge) - edge_time))
    corner = kk * l / Vp
    checks["edge_corner_on_circle_residual"] = sp.simplify(sp.expand((corner**2 + ye.subs(ax, corner) ** 2 - l**2)
                                                                     .subs(vk)))
    checks["edge_corner_time_residual"] = sp.simplify(edge_time.subs(ax, corner))
    # the edge's points within Ve T of (z_x, z_y): (1 + m^2) x^2 - 2 x (z_x + m (y_c - z_y)) + z_x^2 + (y_c - z_y)^2
    # - Ve^2 T^2 <= 0 with m = k / Ve; the smallest is the smaller root
    zx, zy = sp.symbols("z_x z_y", real=True)
    m_ = kk / Ve
    a2, be = 1 + m_**2, zx + m_ * (y_c - zy)
    ga = zx**2 + (y_c - zy) ** 2 - Ve**2 * _T**2
    disc_e = be**2 - a2 * ga
    entry, exit_ = (be - sp.sqrt(disc_e)) / a2, (be + sp.sqrt(disc_e)) / a2
    for name, root in (("edge_entry_residual", entry), ("edge_exit_residual", exit_)):
        checks[name] = sp.simplify(sp.expand((root - zx) ** 2 + (ye.subs(ax, root) - zy) ** 2 - Ve**2 * _T**2))
    # --- rotate, then switch at the TS: the straight drive from a straight retro-time path from the UP at retro-time
    # tau captures by tau (its disc is tangent to the capture circle from inside then)
    P, W, Bar, S_up = retro_path(), switching(), barrier(), usable_part().angle
    X_, Y_ = P.forward
    checks["up_path_straight_fit_residual"] = sp.simplify(sp.expand(X_**2 + (Y_ - Vp * tau) ** 2 - (l - Ve * tau) ** 2))
    # the map (s, tau) -> (X, Y) has Jacobian (l - Ve tau)(Vp cos s - Ve), nonzero for s < S, tau < l/Ve: a local
    # diffeomorphism inside, so Region I's edge off the circle and the axis is the image of its domain's edge (the TS,
    # the barrier s = S, the apex), whatever the map does globally
    jac = sp.Matrix([[sp.diff(X_, s_up), sp.diff(X_, tau)], [sp.diff(Y_, s_up), sp.diff(Y_, tau)]]).det()
    checks["up_path_jacobian_residual"] = sp.simplify(jac - (l - Ve * tau) * (Vp * sp.cos(s_up) - Ve))
    TS = transition_surface()
    rv = {rho_v: Ve / Vp}
    ts_point = (TS.x.subs(rv), TS.y.subs(rv))
    checks["ts_on_up_path_residual"] = tuple(sp.simplify(a - e.subs(tau, W.tau_s)) for a, e in zip(ts_point, P.forward))
    checks["ts_time_falls_residual"] = sp.simplify(sp.diff(W.tau_s, s_up) + b / (Vp * sp.sin(s_up) ** 2))
    checks["ts_start_residual"] = (sp.simplify(sp.expand_trig(ts_point[0].subs(s_up, W.s_c.subs(rho_d, b / l).subs(rv)))),
                                   sp.simplify(sp.expand_trig(ts_point[1].subs(s_up, W.s_c.subs(rho_d, b / l).subs(rv))
                                                              - y_c)),
                                   sp.simplify(sp.expand_trig(W.tau_s.subs(s_up, W.s_c.subs(rho_d, b / l).subs(rv))
                                                              - l / Ve)))
    checks["barrier_end_on_ts_residual"] = tuple(sp.simplify(sp.expand_trig(a.subs(s_up, S_up)) - e)
                                                 for a, e in zip(ts_point, Bar.end))
    end_time = b * Ve / (Vp * kk)
    checks["barrier_end_time_residual"] = sp.simplify(sp.expand_trig(W.tau_s.subs(s_up, S_up)) - end_time)
    checks["barrier_on_up_path_residual"] = tuple(sp.simplify(e.subs(s_up, S_up).subs(tau, end_time) - a)
                                                  for a, e in zip(Bar.end, P.forward))
    # --- Region III's characteristics (the corrected synthesis): from (0, q) with the corner's costate p* = (b C / q, C)
    # (C the tracking rate), in retro-time the pursuer turns in place (wheels (Vp, -Vp)) and the evader runs along the
    # costate. p* solves the rotation branch's main equation 1 - Vp q a / b + Ve |(a, C)| = 0 (so a = b C / q exactly)
    a_ = b * _C / _s
    rho3 = _C * sp.sqrt(1 + b**2 / _s**2)
    checks["region3_start_residual"] = sp.simplify(sp.radsimp(
        (1 - Vp * _s * a_ / b + Ve * rho3) - (1 - closing.subs(y, _s) * _C)))
    R = rotating_path()
    px0, py0, st, ct, sig = R.symbols
    start = {px0: 0, py0: _s, st: b / sp.sqrt(b**2 + _s**2), ct: _s / sp.sqrt(b**2 + _s**2)}
    X3, Y3 = R.x.subs(start), R.y.subs(start)
    D = Vp * sig / b
    P3x, P3y = sp.cos(D) * a_ + sp.sin(D) * _C, sp.cos(D) * _C - sp.sin(D) * a_
    # the costate rotates with the frame: dp/dsigma = dH/dz (retro-time) on the turning vertex
    Hv = {}
    norm_p = sp.Symbol("P", positive=True)            # |p|, apart: it does not depend on the state (dH/dz)
    for name, (w1, w2) in {"turn": (Vp, -Vp), "straight": (Vp, Vp), "reverse": (-Vp, -Vp), "other": (-Vp, Vp)}.items():
        f = [e.subs({u1: w1, u2: w2, v1: 0}) for e in (kin.xdot, kin.ydot)]
        Hv[name] = 1 + Vx * f[0] + Vy * f[1] + Ve * norm_p
    dH = [sp.diff(Hv["turn"], v) for v in (x, y)]
    on3 = {x: X3, y: Y3, Vx: P3x, Vy: P3y}
    checks["region3_costate_residual"] = tuple(sp.simplify(sp.diff(Pk, sig) - g.subs(on3)) for Pk, g in
                                               zip((P3x, P3y), dH))
    # the evader's heading on the path (rotating_path's v2 = theta + D) is the costate's direction
    sv, cv = (st * sp.cos(D) + ct * sp.sin(D)).subs(start), (ct * sp.cos(D) - st * sp.sin(D)).subs(start)
    checks["region3_heading_residual"] = (sp.simplify(sv * rho3 - P3x), sp.simplify(cv * rho3 - P3y))
    # |p| stays rho3 and H on the turning vertex stays its start value 1 - closing C (0 at the tracking rate)
    checks["region3_norm_residual"] = sp.simplify(sp.expand(P3x**2 + P3y**2 - rho3**2))
    Hs = {k: sp.simplify(sp.expand_trig(h.subs(on3).subs(norm_p, rho3))) for k, h in Hv.items()}
    checks["region3_turn_hamiltonian_residual"] = sp.simplify(sp.radsimp(Hs["turn"] - (1 - closing.subs(y, _s) * _C)))
    # the other vertices' margins over the turn: Vp (C - V_y), Vp (C + V_y) and 2 Vp C; with V_y = rho cos(theta + D),
    # C = rho cos(theta), theta = atan(b / q): Isaacs' minimum is the turn exactly while D <= pi - 2 theta
    th3 = sp.atan(b / _s)
    margins = (Vp * (_C - P3y), Vp * (_C + P3y), 2 * Vp * _C)
    checks["region3_margins_residual"] = tuple(sp.simplify(sp.radsimp(Hs[k] - Hs["turn"] - m)) for k, m in
                                               zip(("straight", "reverse", "other"), margins))
    checks["region3_costate_angle_residual"] = sp.simplify(sp.expand_trig(P3y - rho3 * sp.cos(th3 + D)))
    switch = b * (sp.pi - 2 * th3) / Vp
    checks["region3_switch_residual"] = sp.simplify(sp.expand_trig((_C + P3y).subs(sig, switch)))
    # a state's label: p x z = b C is constant along the characteristic (the turn's H is), and C(q) is the tracking
    # rate, falling in q: q = b / sqrt(((Vp - 1/C) / Ve)^2 - 1)
    checks["region3_invariant_residual"] = sp.simplify(sp.expand_trig(sp.expand(P3x * Y3 - P3y * X3 - b * _C)))
    # the costate is the gradient of U(q) + sigma wherever the map (q, sigma) -> (x, y) is regular: p . dz/dq = C = U'(q)
    # for every sigma, and p . dz/dsigma = 1 at the tracking rate (the turn's H = 0); the evader's certificate uses it
    checks["region3_gradient_label_residual"] = sp.simplify(sp.expand_trig(sp.expand(
        P3x * sp.diff(X3, _s) + P3y * sp.diff(Y3, _s) - _C)))
    checks["region3_gradient_time_residual"] = sp.simplify(sp.expand_trig(sp.expand(
        P3x * sp.diff(X3, sig) + P3y * sp.diff(Y3, sig))).subs(_C, rate_s) - 1)
    label = b / sp.sqrt(((Vp - 1 / _C) / Ve) ** 2 - 1)
    checks["region3_label_residual"] = sp.simplify(sp.radsimp(label.subs(_C, rate_s) - _s))
    # the map (q, sigma) -> (x, y): its Jacobian is affine in sigma, negative at sigma = 0 (Ve b^2 < Vp q |(b, q)|),
    # vanishing once, at the fold time; so it is nonzero on [0, sigma_tie] wherever the fold time exceeds the tie
    jac3 = sp.simplify(sp.expand_trig(sp.Matrix([[sp.diff(X3, _s), sp.diff(X3, sig)],
                                                 [sp.diff(Y3, _s), sp.diff(Y3, sig)]]).det()))
    checks["region3_jacobian_affine_residual"] = sp.simplify(sp.diff(jac3, sig, 2))
    j0, j1 = sp.simplify(jac3.subs(sig, 0)), sp.simplify(sp.diff(jac3, sig))
    rb = sp.sqrt(b**2 + _s**2)
    checks["region3_jacobian_start_residual"] = sp.simplify(j0 - (Ve * b**2 - Vp * _s * rb) / (b * rb))
    fold = sp.simplify(-j0 / j1)
    return TrackingSurface(closing, 1 / closing, heading, om_track, wheels, T_s, y_c, straight_set,
                           straight_set_lower, set_time, F, U,
                           Hc.subs(_s, y), bearing_rate, reach, edge_time, corner, entry, exit_, disc_e,
                           ts_point, W.tau_s, (Bar.start, Bar.end), end_time, (X3, Y3), (P3x, P3y), margins, switch,
                           label, jac3, fold, checks)

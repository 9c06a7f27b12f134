"""Independent checks of :mod:`derivations.viscosity` (Isaacs' equation at the universal surface, viscosity sense).

Nothing is compared with itself: the closed forms are evaluated with ``lambdify`` and held against the synthesis
module's own numbers (:mod:`verify.paper.game.synthesis`, :mod:`verify.paper.game.characteristics`: the Region III
costate, ``V`` and ``grad V`` from its Newton inversion, finite differences of ``V``), against brute force over the
controls (grids of evader directions, the pursuer's vertices, and ``scipy.optimize.linprog`` for the convex
piecewise-linear minimum over the square), and the sign convention of the viscosity test against toy problems whose
answer is known. Tolerances are stated where they are used.
"""
from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import linprog, minimize_scalar

from derivations.hamiltonian import isaacs
from derivations.symbols import Ve, Vp, Vx, Vy, b, l, x, y
from derivations.viscosity import AxisViscosity, axis_viscosity, check_holds
from verify.paper.game import Synthesis
from verify.paper.game.characteristics import us_tributary_vx
from verify.paper.params import GameParameters

P = GameParameters()                      # l = 1, b = 0.75, Vp = 1, Ve_max = 0.6
NV = 3600                                 # evader directions of the brute-force grids


@pytest.fixture(scope="module")
def A() -> AxisViscosity:
    return axis_viscosity()


def _num(p: GameParameters, yv: float) -> dict:
    return {l: p.l, b: p.b, Vp: p.Vp_max, Ve: p.Ve_max, y: yv}


def _f(expr, game, yv, **extra) -> float:
    e = sp.sympify(expr).subs(_num(game, yv))
    return float(e.subs({sp.Symbol(k, positive=True): v for k, v in extra.items()}))


PARAMS = [P, GameParameters(l=1.0, b=0.5, Vp_max=1.0, Ve_max=0.45, Ve=0.2),
          GameParameters(l=1.3, b=1.1, Vp_max=1.7, Ve_max=0.9, Ve=0.4, q1=(2.0, 1.0))]


def test_every_identity_and_sign_of_the_argument_holds(A):
    assert len(A.checks) >= 25
    broken = [k for k, v in A.checks.items() if not check_holds(k, v)]
    assert not broken, broken
    # check_holds itself can fail
    assert not check_holds("x_residual", sp.Symbol("q")) and not check_holds("x_positive", None)


@pytest.mark.parametrize("p", PARAMS, ids=["paper", "slow", "scaled"])
def test_value_and_one_sided_gradients_agree_with_the_synthesis(A, p):
    """V_s and its one-sided gradients on the axis: the closed forms against the synthesis module (its US formula,
    its Region III costate from the Newton inversion just off the axis, and finite differences of its V)."""
    Sy = Synthesis.from_params(p)
    for frac in (1.1, 1.5, 3.0):
        yv = frac * Sy.partition.surfaces.y_c
        a, c = _f(A.a, p, yv), _f(A.c, p, yv)
        assert a > 0 and c > 0                                                   # a convex kink
        assert a == pytest.approx(float(us_tributary_vx(Sy.partition.surfaces, yv)), rel=1e-12)
        F0 = Sy.value(0.0, yv)
        assert int(F0.family) == 2 and float(F0.V) == pytest.approx(_f(A.value_on_axis, p, yv), rel=1e-14)
        h = 1e-6 * yv
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            R, L = Sy.value(h, yv), Sy.value(-h, yv)
        assert int(R.family) == 5 and int(L.family) == 5                        # Region III on both sides
        # the costate at distance h from its start differs by O(h) (|d grad/d sigma| <= Vp/b |grad| + ...): 1e-4 is
        # 100 h / y
        assert float(R.Vx) == pytest.approx(a, abs=1e-4) and float(L.Vx) == pytest.approx(-a, abs=1e-4)
        assert float(R.Vy) == pytest.approx(c, abs=1e-4) and float(L.Vy) == pytest.approx(c, abs=1e-4)
        # finite differences of V itself: error |V_xx| d / 2 + 2 eps_V / d, eps_V ~ 1e-12 (Newton), d = 1e-4 y
        d = 1e-4 * yv
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            Vd, Vm = float(Sy.value(d, yv).V), float(Sy.value(-d, yv).V)
            Vup = float(Sy.value(0.0, yv + d).V)
        assert (Vd - float(F0.V)) / d == pytest.approx(a, abs=2e-3)
        assert (Vm - float(F0.V)) / d == pytest.approx(a, abs=2e-3)                # the symmetry: V(-x) = V(x)
        assert (Vup - float(F0.V)) / d == pytest.approx(c, rel=1e-8)


def _H_brute(p: GameParameters, X: float, Y: float, px: float, py: float) -> float:
    """min over the pursuer's square of max over the evader's disc of (px, py) . f + 1, by brute force: the four
    vertices (p . f is linear in u) and NV evader directions at full speed (misses by <= Ve |p| (1 - cos(pi/NV)))."""
    th = np.linspace(0, 2 * np.pi, NV, endpoint=False)
    ev = p.Ve_max * np.max(px * np.sin(th) + py * np.cos(th))
    best = np.inf
    for u1 in (-p.Vp_max, p.Vp_max):
        for u2 in (-p.Vp_max, p.Vp_max):
            om, nu = (u2 - u1) / (2 * p.b), (u1 + u2) / 2
            best = min(best, px * om * Y + py * (-om * X - nu))
    return best + ev + 1


@pytest.mark.parametrize("p", PARAMS, ids=["paper", "slow", "scaled"])
def test_H_on_the_subdifferential_against_brute_force(A, p):
    """H((p, c)) on [0, a]: the two pieces against brute force, zero at both ends, largest at p* = b c / y with the
    closed-form margin, which is positive: the supersolution test fails."""
    yv = 1.5 * p.l * p.Vp_max / p.Ve_max
    a, c, ps = _f(A.a, p, yv), _f(A.c, p, yv), _f(A.kink_subgradient, p, yv)
    tol = 2 * p.Ve_max * math.hypot(a, c) * (1 - math.cos(math.pi / NV)) + 1e-12
    grid = np.linspace(0, a, 401)
    Hb = np.array([_H_brute(p, 0.0, yv, q, c) for q in grid])
    for q, hb in zip(grid[::40], Hb[::40]):
        piece = "straight" if q <= ps else "rotate"
        assert _f(A.hamiltonian[piece], p, yv, p=q) == pytest.approx(hb, abs=tol)
    assert abs(Hb[0]) <= tol and abs(Hb[-1]) <= tol
    m = _f(A.margin, p, yv)
    assert m > 0 and Hb.max() <= m + tol and Hb.max() >= m - 0.02 * m             # the p-grid step a/400
    assert abs(grid[np.argmax(Hb)] - ps) <= a / 400 + 1e-12
    assert m == pytest.approx(_H_brute(p, 0.0, yv, ps, c), abs=tol)


def _min_over_square(p: GameParameters, Y: float, a: float, c: float, e1: float, e2: float) -> float:
    """min over (u1, u2) in the square of c (-nu + e2) + a |omega Y + e1| + 1, as a linear program in (u1, u2, t)."""
    # omega Y + e1 = (u2 - u1) Y / (2b) + e1; nu = (u1 + u2)/2; minimize -c nu + a t, t >= +-(omega Y + e1)
    k = Y / (2 * p.b)
    res = linprog([c / 2, c / 2, a], A_ub=[[-k, k, -1], [k, -k, -1]], b_ub=[-e1, e1],
                  bounds=[(-p.Vp_max, p.Vp_max)] * 2 + [(0, None)], method="highs")
    assert res.status == 0
    return res.fun + c * e2 + 1


@pytest.mark.parametrize("p", PARAMS[:2], ids=["paper", "slow"])
def test_the_instantaneous_game_on_the_one_sided_derivative(A, p):
    """Evader first: max over headings of the pursuer's best (an LP) equals the margin, at psi* = atan(b / y); the
    pursuer's best reply turns at -e_x / y. Pursuer first: the larger closed form (brute force over headings)."""
    for yv in (1.05 * p.l * p.Vp_max / p.Ve_max, 2.5, 6.0):
        a, c = _f(A.a, p, yv), _f(A.c, p, yv)
        psis = np.linspace(-np.pi / 2, np.pi / 2, 91)

        def best(q):
            return _min_over_square(p, yv, a, c, p.Ve_max * math.sin(q), p.Ve_max * math.cos(q))
        vals = [best(q) for q in psis]
        i = int(np.argmax(vals))
        # refine the grid's best heading (bounded scalar search on the neighbouring cells; xatol 1e-10)
        r = minimize_scalar(lambda q: -best(q), bounds=(psis[max(i - 1, 0)], psis[min(i + 1, 90)]), method="bounded",
                            options={"xatol": 1e-10})
        m = _f(A.margin, p, yv)
        # the LP's optimum to 1e-9 (HiGHS's tolerances); at the refined heading the margin to that
        assert -r.fun == pytest.approx(m, abs=1e-8) and _f(A.evader_commits, p, yv) == pytest.approx(m, rel=1e-12)
        assert abs(abs(r.x) - math.atan(p.b / yv)) <= 1e-4      # a maximum: the value is flat to 2nd order there
        assert _f(A.heading, p, yv) == pytest.approx(math.atan(p.b / yv), rel=1e-14)
        # pursuer first: for each u the evader's best over NV headings; u = (Vp, Vp) (omega = 0) is the minimizer
        th = np.linspace(0, 2 * np.pi, NV, endpoint=False)
        worst = [np.max(c * (-(u1 + u2) / 2 + p.Ve_max * np.cos(th))
                        + a * np.abs((u2 - u1) / (2 * p.b) * yv + p.Ve_max * np.sin(th))) + 1
                 for u1 in np.linspace(-p.Vp_max, p.Vp_max, 21) for u2 in np.linspace(-p.Vp_max, p.Vp_max, 21)]
        pc = _f(A.pursuer_commits, p, yv)
        assert min(worst) == pytest.approx(pc, abs=2 * p.Ve_max * math.hypot(a, c) * (1 - math.cos(math.pi / NV)))
        assert pc > m


def _viscosity_defects(H, sub=(), sup=()):
    """The viscosity tests at one point, in this module's convention (H = min_u max_v p . f + 1): the largest
    H over the subdifferential (a supersolution needs <= 0) and the smallest over the superdifferential (a
    subsolution needs >= 0)."""
    return (max((H(q) for q in sub), default=-np.inf), min((H(q) for q in sup), default=np.inf))


def test_the_sign_convention_on_toy_problems():
    """xdot = u, |u| <= 1: T = 1 - |x| (target {-1, 1}, the minimum time) has a concave kink at 0 and passes; a
    convex kink (|x| + 1) fails the supersolution test, as the value of a pure minimum-time problem never has one."""
    def H(q):
        return min(q * u for u in (-1.0, 1.0)) + 1.0
    ps = np.linspace(-1, 1, 201)
    sup_def, sub_def = _viscosity_defects(H, sup=ps)                   # 1 - |x|: D^+ = [-1, 1], D^- empty
    assert sup_def == -np.inf and sub_def >= 0
    sup_def, sub_def = _viscosity_defects(H, sub=ps)                   # 1 + |x|: D^- = [-1, 1]
    assert sup_def > 0                                                  # not a supersolution: at q = 0, H = 1
    # smooth: T = 1 - x near x = 0.5 (target x = 1): H(-1) = 0 exactly
    assert H(-1.0) == 0.0


def test_the_synthesis_satisfies_isaacs_equation_with_equality_where_it_is_smooth():
    """Regions I, II and III off the axis: min_u max_v DV . f + 1 = 0 at the synthesis's gradient and at central
    finite differences of its V (error O(d^2 |V'''|) + eps_V / d, d = 1e-5: within 1e-5)."""
    Sy = Synthesis.from_params(P)
    rng = np.random.default_rng(7)
    seen = set()
    main = sp.lambdify((x, y, Vx, Vy), isaacs().main_equation.subs({l: P.l, b: P.b, Vp: P.Vp_max, Ve: P.Ve_max}))
    for X, Y in rng.uniform([0.1, 0.1], [4.0, 4.0], size=(200, 2)):
        F = Sy.value(X, Y)
        fam = int(F.family)
        if fam not in (1, 3, 5) or math.hypot(X, Y) < 1.05 * P.l:
            continue
        d = 1e-5
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            gx = (float(Sy.value(X + d, Y).V) - float(Sy.value(X - d, Y).V)) / (2 * d)
            gy = (float(Sy.value(X, Y + d).V) - float(Sy.value(X, Y - d).V)) / (2 * d)
        if not (np.isfinite(gx) and np.isfinite(gy)) or abs(gx - float(F.Vx)) > 1e-4:
            continue                                 # a difference across a singular surface: not a smooth point
        assert abs(main(X, Y, float(F.Vx), float(F.Vy))) <= 1e-9
        assert abs(main(X, Y, gx, gy)) <= 1e-5 * (1 + math.hypot(gx, gy)) * 10
        seen.add(fam)
    assert seen == {1, 3, 5}


def test_the_concave_kink_of_the_dispersal_surface_passes():
    """On the DS (the x-axis) the synthesis has a concave kink (gradients (V_x, +-V_y)); the subsolution test over
    its superdifferential passes and the supersolution test is vacuous: the test does not refute every kink."""
    Sy = Synthesis.from_params(P)
    for X in (1.5, 2.5, 4.0):
        up, dn = Sy.value(X, 1e-7), Sy.value(X, -1e-7)
        gx, gy = float(up.Vx), float(up.Vy)
        assert float(dn.Vx) == pytest.approx(gx, abs=1e-6) and float(dn.Vy) == pytest.approx(-gy, abs=1e-6)
        assert gy < 0                                 # V is larger on the axis than beside it: a ridge
        segment = [(gx, t * gy) for t in np.linspace(-1, 1, 101)]
        H = [_H_brute(P, X, 0.0, qx, qy) for qx, qy in segment]
        tol = 2 * P.Ve_max * math.hypot(gx, gy) * (1 - math.cos(math.pi / NV)) + 1e-6
        assert min(H) >= -tol
        assert abs(H[0]) <= tol and abs(H[-1]) <= tol

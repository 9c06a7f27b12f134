"""Independent numeric spot checks of every formula derived in :mod:`derivations`.

The derivation modules obtain the paper's formulas symbolically (SymPy).  The tests in
this file never reuse that symbolic route: each one recomputes the quantity by a
different, purely numerical method and compares the result with the derived expression
(turned into a NumPy function with ``sympy.lambdify``) at random parameters drawn from a
seeded ``numpy.random.default_rng``:

* the reduced velocity is obtained by simulating the *world-frame* motion (pursuer
  unicycle + evader) and differentiating the change of frame numerically (complex-step
  derivative, exact to rounding) or by integrating it with ``solve_ivp``;
* min-max values of the Hamiltonian are found by brute force over grids of the controls;
* costate rates are finite differences of the numerical Hamiltonian;
* retro-time paths, switching times and y-axis hits come from ``solve_ivp`` with event
  location; the angle ``s_c`` and the BUP angle ``S`` are roots found with ``brentq``;
* the camera projection is built geometrically (normalise to the sphere, intersect a ray
  with a plane by solving a linear system with ``numpy.linalg``).

Tolerances follow from the method: about ``1e-8`` (relative to the size of the state) for
ODE solutions integrated with ``rtol=1e-11``; the grid resolution for brute force (a grid
of ``N`` directions misses the best direction by at most ``pi/N``, which costs at most
``v1 rho (1 - cos(pi/N))``); rounding-level bounds for linear algebra and complex-step
derivatives.  Every assertion can fail: nothing is compared with itself.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from derivations import camera, hamiltonian, model, paths, printed, quartic

#: random parameter sets, plus CLOSED: a fixed set whose barrier closes (s_c > S, Theorem 4)
CLOSED = 99
SEEDS = [0, 1, 2, 3, 4, CLOSED]
RTOL, ATOL = 1e-11, 1e-12          # solve_ivp tolerances
ODE_TOL = 1e-8                      # relative to 1 + |state| for solutions integrated with RTOL
NV2 = 720                           # directions of the evader in the brute-force grids
CSTEP = 1e-30                       # complex-step size


# ----------------------------------------------------------------------------- helpers

@lru_cache(maxsize=None)
def _lambdified(expr):
    expr = sp.sympify(expr)
    syms = tuple(sorted(expr.free_symbols, key=lambda q: q.name))
    return tuple(q.name for q in syms), sp.lambdify(syms, expr, "numpy")


def ev(expr, values):
    """Evaluate a derived SymPy expression numerically; ``values`` maps symbol *names* to numbers/arrays."""
    names, f = _lambdified(sp.sympify(expr))
    missing = [n for n in names if n not in values]
    if missing:
        raise KeyError(f"no value for {missing} in {expr}")
    out = np.asarray(f(*[values[n] for n in names]), dtype=float)
    shape = np.broadcast_shapes((), *(np.shape(values[n]) for n in names))
    return out if out.shape == shape else np.broadcast_to(out, shape)


@lru_cache(maxsize=None)
def params(seed: int) -> dict:
    """Random game parameters: l in [0.5, 2], b in (0.1, l], Vp in [0.5, 2], Ve in (0.05, 0.95) Vp.

    ``CLOSED`` gives rho_v = rho_d = 0.9 (s_c = atan 0.81 > S = acos 0.9): none of the random
    sets has that ordering, and the branches for it must run too.
    """
    if seed == CLOSED:
        l, b, Vp, Ve = 1.2, 1.08, 1.3, 1.17
    else:
        rng = np.random.default_rng(seed)
        l = rng.uniform(0.5, 2.0)
        b = l - rng.uniform(0.0, l - 0.1)
        Vp = rng.uniform(0.5, 2.0)
        Ve = rng.uniform(0.05, 0.95) * Vp
    return {"l": l, "b": b, "V_p": Vp, "V_e": Ve, "rho_v": Ve / Vp, "rho_d": b / l}


def rng_for(seed: int, test: int) -> np.random.Generator:
    return np.random.default_rng([seed, test])


def heading(th):
    return np.cos(th), np.sin(th)


def right_axis(th):
    return np.sin(th), -np.cos(th)


def world_reduced(t, x0, y0, u1, u2, v1, v2, b, th0):
    """Reduced coordinates at time ``t`` of the exact world-frame motion with constant controls.

    At ``t = 0`` the pursuer is at the origin with heading ``th0`` and the evader at
    ``x0 e_x + y0 e_y``; the pursuer drives with wheel speeds ``(u1, u2)`` (``nu`` the mean,
    ``omega = (u2 - u1)/(2b)`` counter-clockwise, Sec. 3), the evader moves with the constant
    world velocity ``v1 (sin v2 e_x + cos v2 e_y)`` (``v2`` clockwise from the heading,
    ``e_x`` the robot's right). Works for complex ``t`` (complex-step differentiation).
    """
    nu = (u1 + u2) / 2
    om = (u2 - u1) / (2 * b)
    hx, hy = heading(th0)
    ex, ey = right_axis(th0)
    Ex = x0 * ex + y0 * hx + v1 * (np.sin(v2) * ex + np.cos(v2) * hx) * t
    Ey = x0 * ey + y0 * hy + v1 * (np.sin(v2) * ey + np.cos(v2) * hy) * t
    z = om * t / 2
    sinc = np.sinc(z / np.pi)                  # sin z / z, exact arc of the unicycle
    Px = nu * t * sinc * np.cos(th0 + z)
    Py = nu * t * sinc * np.sin(th0 + z)
    th = th0 + om * t
    dx, dy = Ex - Px, Ey - Py
    rx, ry = right_axis(th)
    hx, hy = heading(th)
    return dx * rx + dy * ry, dx * hx + dy * hy


def f_num(x, y, u1, u2, v1, v2, b, th0=0.7):
    """Reduced velocity by complex-step differentiation of the world motion at ``t = 0``."""
    X, Y = world_reduced(1j * CSTEP, np.asarray(x, dtype=complex), y, u1, u2, v1, v2, b, th0)
    return np.imag(X) / CSTEP, np.imag(Y) / CSTEP


def H_num(x, y, Vx, Vy, u1, u2, v1, v2, b):
    """Hamiltonian ``V_x xdot + V_y ydot + 1`` with the numerical reduced velocity."""
    fx, fy = f_num(x, y, u1, u2, v1, v2, b)
    return Vx * fx + Vy * fy + 1.0


_ST = np.array([-2.0, -1.0, 1.0, 2.0])
_SW = np.array([1.0, -8.0, 8.0, -1.0]) / 12.0   # 5-point central stencil


def grad_H_num(x, y, Vx, Vy, u1, u2, v1, v2, b, h=1e-2):
    """(dH/dx, dH/dy) by 5-point central differences (controls held fixed)."""
    Hx = H_num(x + h * _ST, y, Vx, Vy, u1, u2, v1, v2, b)
    Hy = H_num(x, y + h * _ST, Vx, Vy, u1, u2, v1, v2, b)
    return _SW @ Hx / h, _SW @ Hy / h


def sigma_num(x, y, Vx, Vy, b, v1=0.0, v2=0.0):
    """Switching functions dH/du_i by differencing H in u_i (H is affine in u)."""
    Hp1 = H_num(x, y, Vx, Vy, 1.0, 0.0, v1, v2, b)
    Hm1 = H_num(x, y, Vx, Vy, -1.0, 0.0, v1, v2, b)
    Hp2 = H_num(x, y, Vx, Vy, 0.0, 1.0, v1, v2, b)
    Hm2 = H_num(x, y, Vx, Vy, 0.0, -1.0, v1, v2, b)
    return (Hp1 - Hm1) / 2, (Hp2 - Hm2) / 2


def tight(a, b_, tol):
    a, b_ = np.asarray(a, dtype=float), np.asarray(b_, dtype=float)
    err = np.max(np.abs(a - b_))
    assert err <= tol, f"max deviation {err:.3e} > {tol:.1e}"
    return err


# --------------------------------------------------------------- retro-time integration

_XS = np.concatenate([[0.0], _ST, np.zeros(4)])   # one vectorised call: the point and both stencils
_YS = np.concatenate([[0.0], np.zeros(4), _ST])


def _rhs_state_costate(x, y, Vx, Vy, u1, u2, Ve, b, h=1e-2):
    """(f, dH/dX) at one point, f by complex step, dH/dX by 5-point differences, v2 from Eq. (8)."""
    v2 = np.arctan2(Vx, Vy)
    fx, fy = f_num(x + h * _XS, y + h * _YS, u1, u2, Ve, v2, b)
    H = Vx * fx + Vy * fy + 1.0
    return fx[0], fy[0], _SW @ H[1:5] / h, _SW @ H[5:] / h


def _retro_rhs(P, u1, u2):
    b, Ve = P["b"], P["V_e"]

    def rhs(tau, z):
        fx, fy, gx, gy = _rhs_state_costate(*z, u1, u2, Ve, b)
        return [-fx, -fy, gx, gy]   # dX/dtau = -f, dlambda/dtau = +dH/dX
    return rhs


class _Piecewise:
    """Dense output and events of a retro-time integration carried out in stages."""

    def __init__(self):
        self.parts, self.t_events = [], [[], [], []]

    def sol(self, t):
        scalar = np.ndim(t) == 0
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if np.any(t < 0) or np.any(t > self.parts[-1][1]):
            raise ValueError("retro-time outside the integrated horizon")
        out = np.full((4,) + t.shape, np.nan)
        for (a, c, so) in self.parts:
            m = (t >= a) & (t <= c)
            if np.any(m):
                out[:, m] = so(t[m])
        return out[:, 0] if scalar else out


@lru_cache(maxsize=None)
def retro(seed: int, s: float, rho: float = 1.0):
    """Integrate the retro-time state+costate from the terminal point at angle ``s``.

    Controls ``u1 = u2 = sign(cos s) Vp`` (straight); costate starts at ``rho n``. Events:
    ``x = 0``, ``sigma1 = 0``, ``sigma2 = 0`` with the *numerical* switching functions. The
    horizon is doubled stage by stage until ``x = 0`` and a switch have both been located,
    and then until it is at least twice the later of the two.
    """
    P = params(seed)
    l, b, Vp = P["l"], P["b"], P["V_p"]
    u = np.sign(np.cos(s)) * Vp

    def ev_x(tau, z):
        return z[0]

    def ev_s1(tau, z):
        return float(sigma_num(z[0], z[1], z[2], z[3], b)[0])

    def ev_s2(tau, z):
        return float(sigma_num(z[0], z[1], z[2], z[3], b)[1])

    out = _Piecewise()
    z = [l * np.sin(s), l * np.cos(s), rho * np.sin(s), rho * np.cos(s)]
    t0, span = 0.0, l / Vp
    while True:
        st = solve_ivp(_retro_rhs(P, u, u), (t0, t0 + span), z, method="DOP853", rtol=RTOL, atol=ATOL,
                       dense_output=True, events=[ev_x, ev_s1, ev_s2])
        assert st.status == 0, st.message
        out.parts.append((t0, t0 + span, st.sol))
        for k in range(3):
            out.t_events[k].extend(t for t in st.t_events[k] if t > t0 or t0 == 0.0)
        if out.t_events[0] and (out.t_events[1] or out.t_events[2]):
            last = max(out.t_events[0][0], min(out.t_events[1][:1] + out.t_events[2][:1]))
            if t0 + span >= 2 * last:
                return out
        assert t0 < 1e6, "no event found"
        t0, z, span = t0 + span, st.y[:, -1], 2 * span


def first_event(sol, k):
    t = sol.t_events[k]
    return float(t[0]) if len(t) else None


def tau_switch_num(seed, s):
    sol = retro(seed, s)
    ts = [first_event(sol, 1), first_event(sol, 2)]
    ts = [t for t in ts if t is not None]
    return min(ts)


@lru_cache(maxsize=None)
def s_c_num(seed):
    """The angle where the switch time equals the y-axis time, by brentq on numerical event times."""
    return brentq(lambda s: tau_switch_num(seed, s) - first_event(retro(seed, s), 0), 1e-3, np.pi / 2 - 1e-3,
                  xtol=1e-13, rtol=1e-13)


@lru_cache(maxsize=None)
def S_num(seed):
    """The BUP angle: the normal velocity n.f vanishes for straight motion and v2 = s (brentq)."""
    P = params(seed)
    l, b, Vp, Ve = P["l"], P["b"], P["V_p"], P["V_e"]

    def nf(s):
        fx, fy = f_num(l * np.sin(s), l * np.cos(s), Vp, Vp, Ve, s, b)
        return float(np.sin(s) * fx + np.cos(s) * fy)
    return brentq(nf, 0.0, np.pi / 2, xtol=1e-15, rtol=1e-15)


# ================================================================== 1. Eq. (1)

@pytest.mark.parametrize("seed", SEEDS)
def test_eq1_world_frame_simulation(seed):
    """Simulate the world-frame unicycle + evader and integrate derived Eq. (1) from the same start."""
    P = params(seed)
    rng = rng_for(seed, 1)
    b, Vp, Ve = P["b"], P["V_p"], P["V_e"]
    K = model.reduced_kinematics()
    controls = [(Vp, Vp), (Vp, -Vp), (-0.3 * Vp, 0.9 * Vp), tuple(rng.uniform(-Vp, Vp, 2))]
    T = 1.5
    ts = np.linspace(0, T, 13)
    for u1, u2 in controls:
        nu, om = (u1 + u2) / 2, (u2 - u1) / (2 * b)
        th0 = rng.uniform(-np.pi, np.pi)
        P0 = rng.normal(size=2)
        E0 = P0 + rng.uniform(-3, 3, 2)
        a = rng.uniform(-np.pi, np.pi)
        vE = Ve * rng.uniform(0.2, 1.0) * np.array([np.cos(a), np.sin(a)])

        def world(t, z):
            return [nu * np.cos(z[2]), nu * np.sin(z[2]), om, vE[0], vE[1]]
        W = solve_ivp(world, (0, T), [*P0, th0, *E0], method="DOP853", rtol=RTOL, atol=ATOL, dense_output=True)

        def reduced_from_world(t):
            Px, Py, th, Ex, Ey = W.sol(t)
            rx, ry = right_axis(th)
            hx, hy = heading(th)
            return np.array([(Ex - Px) * rx + (Ey - Py) * ry, (Ex - Px) * hx + (Ey - Py) * hy])

        def evader_controls(t):
            th = th0 + om * t
            rx, ry = right_axis(th)
            hx, hy = heading(th)
            return np.hypot(*vE), np.arctan2(vE[0] * rx + vE[1] * ry, vE[0] * hx + vE[1] * hy)

        def eq1(t, X):
            v1, v2 = evader_controls(t)
            vals = {"x": X[0], "y": X[1], "u_1": u1, "u_2": u2, "b": b, "v_1": v1, "v_2": v2}
            return [float(ev(K.xdot, vals)), float(ev(K.ydot, vals))]

        def eq1_unicycle(t, X):
            v1, v2 = evader_controls(t)
            vals = {"x": X[0], "y": X[1], "omega": om, "nu": nu, "v_1": v1, "v_2": v2}
            return [float(ev(K.xdot_unicycle, vals)), float(ev(K.ydot_unicycle, vals))]

        start = reduced_from_world(0.0)
        ref = np.array([reduced_from_world(t) for t in ts])
        scale = 1 + np.max(np.abs(ref))
        for rhs in (eq1, eq1_unicycle):
            R = solve_ivp(rhs, (0, T), start, method="DOP853", rtol=RTOL, atol=ATOL, t_eval=ts)
            tight(R.y.T, ref, ODE_TOL * scale)
        # the reduced state really moves (so the comparison is not vacuous)
        assert np.max(np.abs(ref - start)) > 0.1


@pytest.mark.parametrize("seed", SEEDS)
def test_eq1_velocity_complex_step(seed):
    """Derived xdot, ydot equal the complex-step derivative of the world-frame change of coordinates."""
    P = params(seed)
    rng = rng_for(seed, 2)
    K = model.reduced_kinematics()
    n = 400
    vals = {"x": rng.uniform(-4, 4, n), "y": rng.uniform(-4, 4, n), "u_1": rng.uniform(-P["V_p"], P["V_p"], n),
            "u_2": rng.uniform(-P["V_p"], P["V_p"], n), "v_1": rng.uniform(0, P["V_e"], n),
            "v_2": rng.uniform(0, 2 * np.pi, n), "b": P["b"]}
    th0 = rng.uniform(-np.pi, np.pi, n)
    fx, fy = f_num(vals["x"], vals["y"], vals["u_1"], vals["u_2"], vals["v_1"], vals["v_2"], P["b"], th0)
    tight(ev(K.xdot, vals), fx, 1e-12)
    tight(ev(K.ydot, vals), fy, 1e-12)
    vals.update(nu=(vals["u_1"] + vals["u_2"]) / 2, omega=(vals["u_2"] - vals["u_1"]) / (2 * P["b"]))
    tight(ev(K.xdot_unicycle, vals), fx, 1e-12)
    tight(ev(K.ydot_unicycle, vals), fy, 1e-12)


# ================================================================== 2. Eq. (2)

@pytest.mark.parametrize("seed", SEEDS)
def test_eq2_wheel_map_and_bound(seed):
    P = params(seed)
    rng = rng_for(seed, 3)
    b, Vp = P["b"], P["V_p"]
    W = model.wheel_map()
    corners = np.array([(Vp, Vp), (Vp, -Vp), (-Vp, -Vp), (-Vp, Vp)])
    u = np.vstack([rng.uniform(-Vp, Vp, (20000, 2)), corners,
                   np.column_stack([np.full(200, Vp), rng.uniform(-Vp, Vp, 200)])])
    u1, u2 = u.T
    # physical definitions (Sec. 3, wheel radius 1): mean wheel speed, speed difference over the axle 2b
    nu_def, om_def = (u1 + u2) / 2, (u2 - u1) / (2 * b)
    vals = {"u_1": u1, "u_2": u2, "b": b, "V_p": Vp}
    tight(ev(W.nu, vals), nu_def, 1e-14)
    tight(ev(W.omega, vals), om_def, 1e-13)
    M = np.array([[float(ev(W.matrix[i, j], vals)) for j in range(2)] for i in range(2)])
    tight(u @ M.T, np.column_stack([nu_def, om_def]), 1e-13)
    imgs = np.array([[float(ev(c, vals)) for c in v] for v in W.vertex_images])
    tight(imgs, np.column_stack([(corners.sum(1)) / 2, (corners[:, 1] - corners[:, 0]) / (2 * b)]), 1e-13)
    # the bound holds for every admissible control ...
    bound = ev(W.bound, {"nu": nu_def, "b": b, "V_p": Vp})
    assert np.all(np.abs(om_def) <= bound + 1e-12)
    # ... and is attained: max |omega| at fixed nu over a fine grid of u1 (u2 = 2 nu - u1)
    n_grid = 4001
    u1g = np.linspace(-Vp, Vp, n_grid)
    du = u1g[1] - u1g[0]
    for nu in np.linspace(-Vp, Vp, 41):
        u2g = 2 * nu - u1g
        ok = np.abs(u2g) <= Vp + 1e-15
        best = np.max(np.abs(u2g[ok] - u1g[ok]) / (2 * b))
        bnd = float(ev(W.bound, {"nu": nu, "b": b, "V_p": Vp}))
        assert bnd - du / b - 1e-12 <= best <= bnd + 1e-12, (nu, best, bnd)
    # the bound characterises the reachable (nu, omega) exactly: invert the wheel map numerically
    no = np.column_stack([rng.uniform(-Vp, Vp, 20000), rng.uniform(-Vp / b, Vp / b, 20000)])
    A = np.array([[0.5, 0.5], [-1 / (2 * b), 1 / (2 * b)]])
    uu = np.linalg.solve(A, no.T).T
    inside = np.all(np.abs(uu) <= Vp, axis=1)
    predicted = np.abs(no[:, 1]) <= ev(W.bound, {"nu": no[:, 0], "b": b, "V_p": Vp})
    margin = np.abs(np.abs(no[:, 1]) - ev(W.bound, {"nu": no[:, 0], "b": b, "V_p": Vp})) > 1e-9
    assert np.array_equal(inside[margin], predicted[margin])
    assert 0.2 < inside.mean() < 0.8   # both outcomes occur


# ================================================================== 3. Isaacs' main equation

@pytest.mark.parametrize("seed", SEEDS)
def test_isaacs_main_equation_bruteforce(seed):
    P = params(seed)
    rng = rng_for(seed, 4)
    b, Vp, Ve = P["b"], P["V_p"], P["V_e"]
    I = hamiltonian.isaacs()
    U = np.linspace(-Vp, Vp, 15)                       # includes the corners
    V1 = np.linspace(0, Ve, 5)                          # includes 0 and Ve
    V2 = np.linspace(0, 2 * np.pi, NV2, endpoint=False)
    u1g, u2g, v1g, v2g = np.meshgrid(U, U, V1, V2, indexing="ij")
    for _ in range(4):
        x, y = rng.uniform(-3, 3, 2)
        Vx, Vy = rng.normal(size=2)
        rho = np.hypot(Vx, Vy)
        Hg = H_num(x, y, Vx, Vy, u1g, u2g, v1g, v2g, b)
        vals = {"x": x, "y": y, "V_x": Vx, "V_y": Vy, "b": b, "V_p": Vp, "V_e": Ve}
        # the derived H is the Hamiltonian (spot check on the grid)
        idx = (rng.integers(0, 15, 50), rng.integers(0, 15, 50), rng.integers(0, 5, 50), rng.integers(0, NV2, 50))
        tight(ev(I.H, {**vals, "u_1": u1g[idx], "u_2": u2g[idx], "v_1": v1g[idx], "v_2": v2g[idx]}), Hg[idx], 1e-11)
        # min over u of max over v
        maxv = Hg.reshape(15, 15, -1).max(axis=2)
        brute = maxv.min()
        derived = float(ev(I.main_equation, vals))
        grid_gap = Ve * rho * (1 - np.cos(np.pi / NV2))
        assert derived - grid_gap - 1e-11 <= brute <= derived + 1e-11, (brute, derived, grid_gap)
        # switching functions = coefficients of u in H
        s1, s2 = sigma_num(x, y, Vx, Vy, b)
        tight([float(ev(I.sigma1, vals)), float(ev(I.sigma2, vals))], [s1, s2], 1e-12)
        # the minimiser is u_i = -Vp sign(sigma_i)
        i, j = np.unravel_index(np.argmin(maxv), maxv.shape)
        assert min(abs(s1), abs(s2)) > 1e-6
        assert U[i] == pytest.approx(float(ev(I.u1_opt, vals)), abs=1e-14)
        assert U[j] == pytest.approx(float(ev(I.u2_opt, vals)), abs=1e-14)
        # the maximiser at the optimal u: v1 = Ve and direction of Eq. (8) (within half a grid step)
        k, m = np.unravel_index(np.argmax(Hg[i, j]), Hg[i, j].shape)
        assert V1[k] == pytest.approx(float(ev(I.v1_opt, vals)), abs=1e-14)
        chord = np.hypot(np.sin(V2[m]) - float(ev(I.sin_v2_opt, vals)), np.cos(V2[m]) - float(ev(I.cos_v2_opt, vals)))
        assert chord <= 2 * np.sin(np.pi / (2 * NV2)) + 1e-12
        assert float(ev(I.rho, vals)) == pytest.approx(rho, rel=1e-14)


# ================================================================== 4. adjoint

@pytest.mark.parametrize("seed", SEEDS)
def test_adjoint_invariants(seed):
    """Integrate state + costate (costate rates = finite differences of H) with piecewise-constant controls."""
    P = params(seed)
    rng = rng_for(seed, 5)
    b, Vp, Ve = P["b"], P["V_p"], P["V_e"]
    A = hamiltonian.adjoint()
    segments = [((Vp, Vp), 0.6), ((Vp, -Vp), 0.5), ((0.2 * Vp, 0.9 * Vp), 0.7), ((-Vp, -0.4 * Vp), 0.5),
                ((-Vp, Vp), 0.4)]
    z = np.array([*rng.uniform(-3, 3, 2), *rng.normal(size=2), rng.uniform(-np.pi, np.pi)])
    samples = []
    for (u1, u2), dt in segments:
        om, nu = (u2 - u1) / (2 * b), (u1 + u2) / 2

        def rhs(t, q):
            fx, fy, gx, gy = _rhs_state_costate(*q[:4], u1, u2, Ve, b)
            return [fx, fy, -gx, -gy, om]
        sol = solve_ivp(rhs, (0, dt), z, method="DOP853", rtol=RTOL, atol=ATOL, t_eval=np.linspace(0, dt, 6))
        for q in sol.y.T:
            samples.append(q)
            # derived adjoint rates vs finite differences of the numerical H
            x, y, Vx, Vy, _ = q
            gx, gy = grad_H_num(x, y, Vx, Vy, u1, u2, Ve, np.arctan2(Vx, Vy), b)
            vals = {"V_x": Vx, "V_y": Vy, "omega": om, "nu": nu, "x": x, "y": y, "b": b}
            tight([float(ev(A.Vx_dot, vals)), float(ev(A.Vy_dot, vals))], [-gx, -gy], 1e-9 * (1 + np.hypot(Vx, Vy)))
            assert abs(float(ev(A.norm_rate, vals)) - 2 * (Vx * -gx + Vy * -gy)) <= 1e-9
        z = sol.y[:, -1]
    S = np.array(samples)
    norm = np.hypot(S[:, 2], S[:, 3])
    assert np.max(np.abs(norm - norm[0])) <= ODE_TOL * norm[0]
    rx, ry = right_axis(S[:, 4])
    hx, hy = heading(S[:, 4])
    w = np.column_stack([S[:, 2] * rx + S[:, 3] * hx, S[:, 2] * ry + S[:, 3] * hy]) / norm[:, None]
    tight(w, np.broadcast_to(w[0], w.shape), ODE_TOL)
    # the costate really rotates in the reduced frame (the invariants are not trivial)
    assert np.max(np.abs(S[:, 2:4] - S[0, 2:4])) > 0.1 * norm[0]
    for comp in A.world_direction_rate:
        assert abs(float(ev(comp, {"V_x": 0.3, "V_y": -1.1, "omega": 0.7, "nu": 0.2, "x": 1.0, "y": 2.0,
                                   "b": b}))) <= 1e-12


# ================================================================== 5. usable part

@pytest.mark.parametrize("seed", SEEDS)
def test_usable_part_bruteforce(seed):
    P = params(seed)
    l, b, Vp, Ve = P["l"], P["b"], P["V_p"], P["V_e"]
    Up = paths.usable_part()
    I = hamiltonian.isaacs()
    U = np.linspace(-Vp, Vp, 7)
    V1 = np.array([0.0, Ve / 2, Ve])
    V2 = np.linspace(0, 2 * np.pi, NV2, endpoint=False)
    u1g, u2g, v1g, v2g = np.meshgrid(U, U, V1, V2, indexing="ij")
    grid_gap = Ve * (1 - np.cos(np.pi / NV2))
    S = float(ev(Up.angle, P))
    ss = np.linspace(-np.pi, np.pi, 36, endpoint=False) + 0.037
    signs = set()
    for s in ss:
        n = np.array([np.sin(s), np.cos(s)])
        x, y = l * n
        fx, fy = f_num(x, y, u1g, u2g, v1g, v2g, b)
        nf = n[0] * fx + n[1] * fy
        brute = nf.reshape(7, 7, -1).max(axis=2).min()
        derived = float(ev(Up.penetration, {**P, "s": s}))
        assert derived - grid_gap - 1e-11 <= brute <= derived + 1e-11, (s, brute, derived)
        if abs(derived) > 2 * grid_gap:
            signs.add(np.sign(brute))
            # usable part (n.f < 0) exactly where |cos s| > rho_v, i.e. |s| < S or |s| > pi - S
            assert (brute < 0) == (min(abs(s), np.pi - abs(s)) < S)
        # rotation does not move the state across the circle: same nu, different omega
        a, c = f_num(x, y, 0.3 * Vp, 0.3 * Vp, Ve, 1.0, b), f_num(x, y, Vp, -0.4 * Vp, Ve, 1.0, b)
        assert abs(n @ np.array(a) - n @ np.array(c)) <= 1e-12
        assert abs(float(ev(Up.omega_coefficient, {**P, "s": s}))) <= 1e-12
        if 0 < s < S and derived < -2 * grid_gap:
            # costate magnitude: the main equation 1 + rho * min max n.f = 0 gives rho = -1/brute
            rho_brute = -1 / brute
            rho_der = float(ev(Up.costate_magnitude, {**P, "s": s}))
            assert abs(rho_brute - rho_der) <= rho_der**2 * grid_gap / (1 - rho_der * grid_gap) + 1e-10
            # switching functions at the terminal point (quadrant I)
            rho = 1.3
            sg = sigma_num(x, y, rho * n[0], rho * n[1], b)
            tight([float(ev(e, {**P, "s": s, "rho": rho})) for e in Up.terminal_controls], sg, 1e-12)
            tight([float(ev(I.sigma1, {**P, "x": x, "y": y, "V_x": rho * n[0], "V_y": rho * n[1]}))], [sg[0]], 1e-12)
    assert signs == {-1.0, 1.0}   # both arcs were sampled


# ================================================================== 6. retro paths, Lemmas 5-9

def _quadrant_angles(seed):
    """One angle on the usable arc of each quadrant (|cos s| > rho_v), as (name, s)."""
    S = S_num(seed)
    s1 = S * rng_for(seed, 6).uniform(0.15, 0.85)
    return [("I", s1), ("II", -s1), ("III", -(np.pi - s1)), ("IV", np.pi - s1)]


@pytest.mark.parametrize("seed", SEEDS)
def test_retro_paths_switching_lemmas_5_6(seed):
    """Retro-time paths (Eq. (A.1)), Lemma 5 (tau_c, y_c) and Lemma 6 (which control switches, tau_s)."""
    P = params(seed)
    b, Vp, Ve = P["b"], P["V_p"], P["V_e"]
    I = hamiltonian.isaacs()
    R = paths.retro_path()
    W = paths.switching()
    for q, s in _quadrant_angles(seed):
        Sn, Cn = abs(np.sin(s)), abs(np.cos(s))
        rho = 1 / (Vp * Cn - Ve)
        sol = retro(seed, s, rho)
        tc = first_event(sol, 0)
        t1, t2 = first_event(sol, 1), first_event(sol, 2)
        ts = t1 if t1 is not None else t2
        # Eq. (A.1): the forward arc in quadrants I-II, the backward arc in III-IV
        path = R.forward if np.cos(s) > 0 else R.backward
        taus = np.linspace(0, 1.2 * max(tc, ts), 9)
        Z = sol.sol(taus)
        scale = 1 + np.max(np.abs(Z[:2]))
        for k, expr in enumerate(path):
            tight(ev(expr, {**P, "s": s, "tau": taus}), Z[k], ODE_TOL * scale)
        # the costate stays rho n along the straight path (so the evader runs along n: v2 = s)
        tight(Z[2:].T, np.broadcast_to([rho * np.sin(s), rho * np.cos(s)], (len(taus), 2)), ODE_TOL * (1 + rho))
        # Lemma 5: the path meets the y-axis at tau_c = l/Ve, y = +-l Vp/Ve
        assert abs(tc - float(ev(R.tau_c, P))) <= ODE_TOL * (1 + tc)
        yc = sol.sol(tc)[1]
        hit = R.y_axis_hit_forward if np.cos(s) > 0 else R.y_axis_hit_backward
        assert abs(yc - float(ev(hit, P))) <= ODE_TOL * (1 + abs(yc))
        # Lemma 6: which switching function changes sign (the other keeps its sign up to 2x the switch)
        case = W.cases[q]
        switched = [name for name, t in (("u1", t1), ("u2", t2)) if t is not None]
        assert switched == [case["switches"]], (q, switched, case["switches"])
        vals = {**P, "S_n": Sn, "C_n": Cn, "s": s, "rho": rho}
        assert abs(ts - float(ev(case["tau_s"], vals))) <= ODE_TOL * (1 + ts)
        assert abs(ts - float(ev(W.tau_s_abs, vals))) <= ODE_TOL * (1 + ts)
        if q == "I":
            assert abs(ts - float(ev(W.tau_s, vals))) <= ODE_TOL * (1 + ts)
        # brentq on the *derived* switching function along the numerically integrated path
        derived_sigma = I.sigma1 if case["switches"] == "u1" else I.sigma2

        def sig_along(tau):
            x, y, Vx, Vy = sol.sol(tau)
            return float(ev(derived_sigma, {"x": x, "y": y, "V_x": Vx, "V_y": Vy, "b": b}))
        root = brentq(sig_along, 0.0, 2 * ts, xtol=1e-14, rtol=1e-14)
        assert abs(root - float(ev(case["tau_s"], vals))) <= ODE_TOL * (1 + ts)
        # the case's sigma(tau) agree with the numerical switching functions along the path
        for tau in (0.0, 0.5 * ts, 1.5 * ts):
            x, y, Vx, Vy = sol.sol(tau)
            sg = sigma_num(x, y, Vx, Vy, b)
            tight([float(ev(case["sigma1"], {**vals, "tau": tau})), float(ev(case["sigma2"], {**vals, "tau": tau}))],
                  sg, ODE_TOL * (1 + rho * scale))
            assert np.sign(sg[0]) * np.sign(sg[1]) != 0
        # the initial signs: u = -Vp sign(sigma) at tau = 0 is the straight control the path uses
        sg0 = sigma_num(*sol.sol(0.0), b)
        assert [int(np.sign(v)) for v in sg0] == case["initial_signs"]
        assert -np.sign(sg0[0]) == np.sign(np.cos(s))


@pytest.mark.parametrize("seed", SEEDS)
def test_lemmas_8_9_y_axis_versus_switch(seed):
    P = params(seed)
    W = paths.switching()
    S = S_num(seed)
    sc = float(ev(W.s_c, P))
    sc_n = s_c_num(seed)
    assert abs(sc_n - sc) <= 1e-9
    assert abs(float(ev(W.reach_y_axis_first, {**P, "s": sc}))) <= 1e-9 * (1 + P["l"] / P["V_e"])
    below = [f * min(sc, S) for f in (0.2, 0.6, 0.97)]
    above = [sc + f * (S - sc) for f in (0.03, 0.5, 0.97)] if sc < S else []
    for s in below:    # Lemma 8: reaches the y-axis before the switch
        sol = retro(seed, s)
        assert first_event(sol, 0) < tau_switch_num(seed, s)
        gap = float(ev(W.reach_y_axis_first, {**P, "s": s}))
        assert abs(gap - (tau_switch_num(seed, s) - first_event(sol, 0))) <= ODE_TOL * (1 + abs(gap))
    for s in above:    # Lemma 9: switches first
        sol = retro(seed, s)
        assert tau_switch_num(seed, s) < first_event(sol, 0)


# ================================================================== 7. Eq. (9)

@pytest.mark.parametrize("seed", SEEDS)
def test_eq9_transition_surface(seed):
    P = params(seed)
    TS = paths.transition_surface()
    W = paths.switching()
    sc = float(ev(W.s_c, P))
    S = S_num(seed)
    top = S if sc < S else np.pi / 2 - 0.05    # Eq. (9) is the switch point of every quadrant-I path
    for s in [sc + f * (top - sc) for f in (0.05, 0.4, 0.8, 0.99)] + [0.5 * sc]:
        sol = retro(seed, s)
        ts = tau_switch_num(seed, s)
        X = sol.sol(ts)[:2]
        tight([float(ev(TS.x, {**P, "s": s})), float(ev(TS.y, {**P, "s": s}))], X, ODE_TOL * (1 + np.max(np.abs(X))))
    # at s_c the switch happens on the y-axis at l/rho_v
    sc_n = s_c_num(seed)
    X = retro(seed, sc_n).sol(tau_switch_num(seed, sc_n))[:2]
    tight([float(ev(e, P)) for e in TS.at_s_c], X, 1e-7 * (1 + np.max(np.abs(X))))
    tight([float(ev(TS.x, {**P, "s": sc})), float(ev(TS.y, {**P, "s": sc}))], X, 1e-7 * (1 + np.max(np.abs(X))))


# ================================================================== 8. Lemma 10

@pytest.mark.parametrize("seed", SEEDS)
def test_lemma10_quartic(seed):
    P = params(seed)
    rng = rng_for(seed, 8)
    E = quartic.eliminate_s()
    sc = float(ev(paths.switching().s_c, P))
    terms = sp.Add.make_args(sp.expand(E.generator))

    def G(x, y):
        vals = {**P, "x": x, "y": y}
        return float(ev(E.generator, vals)), sum(abs(float(ev(t, vals))) for t in terms)

    for s in [sc * 0.5, sc + 0.3 * (np.pi / 2 - sc), sc + 0.7 * (np.pi / 2 - sc)]:
        X = retro(seed, s).sol(tau_switch_num(seed, s))[:2]        # numerical TS point
        val, scale = G(*X)
        assert abs(val) <= 1e-8 * scale, (s, val, scale)
        off, off_scale = G(*(X * (1 + 1e-3)))                       # a nearby point is clearly off the curve
        assert abs(off) > 1e-6 * off_scale
    # the closed form is a constant multiple of the generator
    pts = rng.uniform(-4, 4, (20, 2))
    ratios = [float(ev(E.generator, {**P, "x": a, "y": c})) / float(ev(E.closed_form, {**P, "x": a, "y": c}))
              for a, c in pts]
    assert np.ptp(ratios) <= 1e-9 * np.max(np.abs(ratios))
    # polar form equals the printed (A.2)
    rr, ph = rng.uniform(0.3, 8, 50), rng.uniform(-np.pi, np.pi, 50)
    A2 = ev(printed.quartic_A2(), {**P, "r": rr, "phi": ph})
    polar_derived = ev(quartic.polar(E.generator), {**P, "r": rr, "phi": ph})
    direct = ev(E.generator, {**P, "x": rr * np.sin(ph), "y": rr * np.cos(ph)})
    scale = 1 + rr**4
    assert np.max(np.abs(polar_derived - A2) / scale) <= 1e-11
    assert np.max(np.abs(direct - A2) / scale) <= 1e-11


# ================================================================== 9. barrier, Lemma 11

@pytest.mark.parametrize("seed", SEEDS)
def test_barrier_lemma11(seed):
    P = params(seed)
    l, b, Vp, Ve = P["l"], P["b"], P["V_p"], P["V_e"]
    B = paths.barrier()
    Sn = S_num(seed)
    assert abs(Sn - float(ev(paths.usable_part().angle, P))) <= 1e-12
    start = l * np.array([np.sin(Sn), np.cos(Sn)])
    fx, fy = f_num(*start, Vp, Vp, Ve, Sn, b)
    direction = -np.array([fx, fy], dtype=float)                  # retro-time velocity of the straight path
    sol = retro(seed, Sn)
    ts = tau_switch_num(seed, Sn)
    end = sol.sol(ts)[:2]
    tight([float(ev(e, P)) for e in B.start], start, 1e-12)
    tight([float(ev(e, P)) for e in B.direction], direction, 1e-12)
    tight([float(ev(e, P)) for e in B.end], end, ODE_TOL * (1 + np.max(np.abs(end))))
    assert abs(float(ev(B.tangency, P))) <= 1e-12
    assert abs(float(ev(B.meets_y_axis_gap, P)) - (ts - first_event(sol, 0))) <= ODE_TOL * (1 + ts)
    # Lemma 11: r_B(phi) (sin phi, cos phi) lies on the segment from start to end
    phi_end = np.arctan2(*[float(ev(e, P)) for e in B.end])   # angle of barrier().end, from the y-axis
    assert phi_end < Sn
    dlen = np.hypot(*direction)
    for ph in np.linspace(phi_end, Sn, 25):
        rB = float(ev(B.radius, {**P, "phi": ph}))
        p = rB * np.array([np.sin(ph), np.cos(ph)])
        cross = (p - start)[0] * direction[1] - (p - start)[1] * direction[0]
        assert abs(cross) / dlen <= 1e-9 * (1 + rB)
        t_along = (p - start) @ direction / dlen**2
        assert -1e-9 <= t_along <= ts * (1 + 1e-9) + 1e-9
        assert float(ev(printed.barrier_radius_A3(), {**P, "phi": ph})) == pytest.approx(rB, rel=1e-12)
    assert float(ev(B.radius, {**P, "phi": Sn})) == pytest.approx(l, rel=1e-12)


# ================================================================== 10. camera

def _geometric_projection(p, xi, psi):
    """Normalise to the sphere, then intersect the ray from (0, 0, xi) with z = -psi (4x4 linear solve)."""
    sph = p / np.linalg.norm(p, axis=1, keepdims=True)
    c = np.array([0.0, 0.0, xi])
    d = sph - c
    n = len(p)
    M = np.zeros((n, 4, 4))
    M[:, :3, :3] = np.eye(3)
    M[:, :3, 3] = -d                 # X - t d = c
    M[:, 3, 2] = 1.0                 # X_z = -psi
    rhs = np.tile(np.array([0.0, 0.0, xi, -psi]), (n, 1))
    sol = np.linalg.solve(M, rhs[..., None])[..., 0]
    return sph, sol[:, :3]


def _camera_cases(seed):
    rng = rng_for(seed, 10)
    xi = rng.uniform(0, 1)
    dfv = rng.uniform(0.2, 2)
    return [("k>0", xi, rng.uniform(-xi + 0.05, 3.0)), ("k<0", xi, -xi - rng.uniform(0.05, 3.0)),
            ("parabolic", 1.0, 2 * dfv - 1 if 2 * dfv - 1 > -0.95 else 0.5), ("xi=0", 0.0, rng.uniform(0.05, 2))]


@pytest.mark.parametrize("seed", SEEDS)
def test_camera_projection(seed):
    rng = rng_for(seed, 11)
    Pj = camera.projection()
    z0 = -rng.uniform(0.2, 3.0)
    for _name, xi, psi in _camera_cases(seed):
        k = xi + psi
        xy = rng.uniform(-5, 5, (300, 2))
        p = np.column_stack([xy, np.full(len(xy), z0)])
        sph, img = _geometric_projection(p, xi, psi)
        tight(img[:, 2], -psi, 1e-12)
        vals = {"x": xy[:, 0], "y": xy[:, 1], "z_0": z0, "xi": xi, "psi": psi}
        scale = 1 + np.max(np.abs(img))
        tight(np.column_stack([ev(e, vals) for e in Pj.on_plane]), img[:, :2], 1e-12 * scale)
        # the composition for general points of the domain z/|p| < xi, and the ray step alone
        q = rng.uniform(-4, 4, (600, 3))
        q = q[q[:, 2] / np.linalg.norm(q, axis=1) < xi - 0.05]
        qs, qimg = _geometric_projection(q, xi, psi)
        cvals = {"p_x": q[:, 0], "p_y": q[:, 1], "p_z": q[:, 2], "xi": xi, "psi": psi}
        tight(np.column_stack([ev(e, cvals) for e in Pj.composed[:2]]), qimg[:, :2], 1e-11 * (1 + np.max(np.abs(qimg))))
        xs, ys, zs = (q_.name for q_ in Pj.sphere_point)
        rvals = {xs: qs[:, 0], ys: qs[:, 1], zs: qs[:, 2], "xi": xi, "psi": psi}
        tight(np.column_stack([ev(e, rvals) for e in Pj.ray_to_plane[:2]]), qimg[:, :2], 1e-11 * (1 + np.max(np.abs(qimg))))
        # image radius and angle (Proposition 3)
        G = camera.radial_map()
        r = np.hypot(xy[:, 0], xy[:, 1])
        g = ev(G.g, {"r": r, "xi": xi, "psi": psi, "z_0": z0})
        rbar = np.hypot(img[:, 0], img[:, 1])
        dphi = np.angle(np.exp(1j * (np.arctan2(img[:, 0], img[:, 1]) - np.arctan2(xy[:, 0], xy[:, 1]))))
        if k > 0:
            tight(rbar, g, 1e-12 * scale)
            tight(dphi, 0.0, 1e-10)
        else:
            tight(rbar, -g, 1e-12 * scale)
            tight(np.abs(dphi), np.pi, 1e-10)


@pytest.mark.parametrize("seed", SEEDS)
def test_camera_radial_map_derivative_and_monotonicity(seed):
    rng = rng_for(seed, 12)
    G = camera.radial_map()
    z0 = -rng.uniform(0.2, 3.0)
    for _name, xi, psi in _camera_cases(seed):
        k = xi + psi
        vals = {"xi": xi, "psi": psi, "z_0": z0}
        r = rng.uniform(0.01, 20, 200)
        h = 1e-3 * abs(z0)
        gs = np.array([ev(G.g, {**vals, "r": r + c * h}) for c in _ST])
        fd = (_SW @ gs) / h
        dg = ev(G.dg, {**vals, "r": r})
        tight(dg, fd, 1e-9 * (1 + np.max(np.abs(dg))))
        grid = np.linspace(0, 100, 4001)
        steps = np.diff(ev(G.g, {**vals, "r": grid}))
        if k > 0:
            assert np.all(steps > 0) and np.all(dg > 0)
        else:
            assert np.all(steps < 0) and np.all(dg < 0)

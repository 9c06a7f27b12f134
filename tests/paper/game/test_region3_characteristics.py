"""Region III's characteristics of the corrected synthesis (:mod:`derivations.tracking`, ``region3_*``) against brute
force: the closed-form path and costate against a numerical integration of the retro-time state and adjoint
equations written out from Eq. (1) here, the four wheel vertices' Hamiltonians along it (the turn is Isaacs'
minimizer exactly up to the derived tie with the reverse drive), and the labels read off ``grad V*`` against the
path through the state."""
from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp

from derivations.symbols import Ve, Vp, b
from derivations.tracking import tracking_surface
from verify.paper.game.corrected import CorrectedSynthesis
from verify.paper.game.tracking import region3_fold_time, region3_switch_time, tracking_rate
from verify.paper.params import GameParameters

P = GameParameters()                                     # l = 1, b = 0.75, Vp = 1, Ve_max = 0.6
VERTICES = {"turn": (1, -1), "straight": (1, 1), "reverse": (-1, -1), "other": (-1, 1)}


def _f(z, u1, u2):
    """Eq. (1) without the evader: nu = (u1 + u2)/2, omega = (u2 - u1)/(2 b); xdot = omega y, ydot = -nu - omega x."""
    nu, om = (u1 + u2) / 2, (u2 - u1) / (2 * P.b)
    return np.array([om * z[1], -nu - om * z[0]])


def _hamiltonians(z, p, speed):
    """``1 + p . f_v + Ve |p|`` at the four wheel vertices."""
    return {k: 1 + p @ _f(z, P.Vp_max * w1, P.Vp_max * w2) + speed * np.hypot(*p) for k, (w1, w2) in VERTICES.items()}


def _closed_form(speed):
    T = tracking_surface()
    (q,) = T.region3_switch_time.free_symbols - {b, Vp}
    (C,) = T.region3_costate[0].free_symbols - {b, Vp, Ve, q} - {s for s in T.region3_path[0].free_symbols
                                                                    if s.name == "sigma"}
    (sig,) = {s for s in T.region3_path[0].free_symbols if s.name == "sigma"}
    at = {b: P.b, Vp: P.Vp_max, Ve: speed}
    path = sp.lambdify((q, sig), [e.subs(at) for e in T.region3_path], "numpy")
    cost = sp.lambdify((q, sig, C), [e.subs(at) for e in T.region3_costate], "numpy")
    return path, cost


@pytest.mark.parametrize("speed,q_over_yc", [(0.6, 1.05), (0.6, 2.0), (0.3, 1.5)])
def test_the_closed_form_is_the_integrated_characteristic_and_the_turn_is_the_minimizer_up_to_the_tie(speed, q_over_yc):
    q = q_over_yc * P.l * P.Vp_max / speed
    C = float(tracking_rate(P.l, P.b, P.Vp_max, speed, q))
    p0 = np.array([P.b * C / q, C])
    tie = float(region3_switch_time(P, q))
    assert tie == pytest.approx(P.b * (math.pi - 2 * math.atan(P.b / q)) / P.Vp_max, rel=1e-14)

    def retro(_, w):      # dz/dsigma = -f_turn(z) - Ve p/|p|, dp/dsigma = dH_turn/dz
        z, p = w[:2], w[2:]
        om = -P.Vp_max / P.b
        return np.r_[-_f(z, P.Vp_max, -P.Vp_max) - speed * p / np.hypot(*p), -om * p[1], om * p[0]]
    # past the tie the reverse drive is lower while the costate turns by the next 2 theta (theta = atan(b/q))
    window = 2 * math.atan(P.b / q) * P.b / P.Vp_max
    sig = np.linspace(0, tie + 0.9 * window, 41)
    sol = solve_ivp(retro, (0, sig[-1]), np.r_[0.0, q, p0], t_eval=sig, rtol=1e-12, atol=1e-12)
    path, cost = _closed_form(speed)
    # the integrator's tolerance 1e-12 over a retro-time below 3: agreement to 1e-8
    assert np.allclose(np.array(path(q, sig)), sol.y[:2], atol=1e-8)
    assert np.allclose(np.array(cost(q, sig, C)), sol.y[2:], atol=1e-8)
    for k, s in enumerate(sig):
        H = _hamiltonians(sol.y[:2, k], sol.y[2:, k], speed)
        assert abs(H["turn"]) < 1e-8                                   # Isaacs' equation along the characteristic
        others = min(H["straight"], H["reverse"], H["other"])
        if s == 0:
            assert abs(H["straight"]) < 1e-12                          # on the axis the straight drive ties (corner)
        elif s < tie - 1e-3:
            assert others > 0                                          # the turn is the minimizer
        elif s > tie + 1e-3:
            assert H["reverse"] < 0                                    # past the tie the reverse drive is lower


def test_the_labels_read_off_grad_v_star_give_the_path_through_the_state():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        C = CorrectedSynthesis.from_params(P)
        g = np.linspace(0.05, 3 * 1.667, 40)
        X, Y = (a.ravel() for a in np.meshgrid(g, g, indexing="ij"))
        F = C.value(X, Y)
    r3 = (F.family == 5) & np.isfinite(F.V)
    assert r3.sum() > 300
    q, s = C.region3_labels(X[r3], Y[r3])
    path, _ = _closed_form(P.Ve_max)
    x, y = path(q, s)
    # V*'s inversion converges to 1e-9 (1 + V*); the label's closed form loses a few digits to C -> 1/(Vp - Ve)
    assert np.max(np.hypot(x - X[r3], y - Y[r3])) < 1e-6
    assert np.all(s < region3_switch_time(P, q))
    # a costate turned by 0.05 rad is caught: the path through its labels misses the state
    c, sn = math.cos(0.05), math.sin(0.05)
    bent = type(F)(F.V[r3], c * F.Vx[r3] + sn * F.Vy[r3], c * F.Vy[r3] - sn * F.Vx[r3], F.family[r3])
    qb, sb = C.region3_labels(X[r3], Y[r3], bent)
    xb, yb = path(qb, sb)
    assert np.nanmedian(np.hypot(xb - X[r3], yb - Y[r3])) > 1e-3


@pytest.mark.parametrize("speed,q_over_yc", [(0.6, 1.0), (0.6, 3.0), (0.3, 1.2)])
def test_the_map_folds_once_at_the_derived_time(speed, q_over_yc):
    """The Jacobian of ``(q, sigma) -> (x, y)`` by central differences of the closed-form path changes sign once, at
    :func:`region3_fold_time`, which lies beyond the reverse drive's tie."""
    q = q_over_yc * P.l * P.Vp_max / speed
    fold = float(region3_fold_time(P, speed, q))
    assert fold > float(region3_switch_time(P, q))
    path, _ = _closed_form(speed)
    sig = np.linspace(0, 1.5 * fold, 301)
    e = 1e-6 * q
    (xq1, yq1), (xq0, yq0) = path(q + e, sig), path(q - e, sig)
    (xs1, ys1), (xs0, ys0) = path(q, sig + 1e-7), path(q, sig - 1e-7)
    J = ((xq1 - xq0) * (ys1 - ys0) - (yq1 - yq0) * (xs1 - xs0)) / (2 * e * 2e-7)
    assert J[0] < 0 and np.count_nonzero(np.diff(np.sign(J))) == 1
    assert sig[np.argmax(J > 0)] == pytest.approx(fold, abs=2 * (sig[1] - sig[0]))

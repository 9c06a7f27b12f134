"""Numerical method of characteristics: retro-time state and costate with Isaacs' controls.

Independent of the closed forms: the pursuer's wheel speeds are chosen at every instant
from the signs of the switching functions (``u_i = -Vp sign sigma_i``, Sec. 4.4) and
the evader runs along the costate (Eq. (8)); state and costate are integrated backwards
from the terminal circle (or any start) with ``scipy.integrate.solve_ivp``, with events
where a switching function changes sign, where the path meets the y-axis and where it
meets the x-axis (the DS). Used to check Eq. (9), Table 1 and the partition.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp

from derivations.paths import usable_part
from derivations.symbols import Ve, Vp, s as s_sym
from verify.paper.game.surfaces import SingularSurfaces

__all__ = ["Characteristic", "retro_characteristic", "up_costate", "up_costate_magnitude", "rotation_costate_magnitude",
           "us_tributary_costate", "us_tributary_vx"]


@dataclass
class Characteristic:
    """One retro-time characteristic: samples and the events met.

    ``t`` are retro-times (``t = 0`` at the start, which has value ``value0``); ``X``,
    ``lam`` have shape ``(2, n)``; ``u`` holds the wheel speeds used on each sample
    (shape ``(2, n)``); ``events`` lists ``(kind, tau, x, y)`` in order; ``segments`` holds, per stretch of
    constant controls, ``(t_start, t_end, u, interpolant)`` (the integrator's dense output, for :meth:`at`).
    """

    t: np.ndarray
    X: np.ndarray
    lam: np.ndarray
    u: np.ndarray
    value0: float
    events: list = field(default_factory=list)
    segments: list = field(default_factory=list)

    def at(self, t) -> tuple[np.ndarray, np.ndarray]:
        """The state ``X`` (shape ``(2, n)``) and the wheel speeds ``u`` (``(2, n)``) at retro-times ``t`` (array, within
        ``[0, t[-1]]``), from the dense output of the stretch each ``t`` falls in (a time on an event belongs to the
        stretch that ends there)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        X, u = np.full((2, t.size), np.nan), np.full((2, t.size), np.nan)
        for t0, t1, uk, sol in self.segments:
            m = (t >= t0) & (t <= t1) & np.isnan(X[0])
            if m.any():
                X[:, m] = sol(t[m])[:2]
                u[:, m] = np.asarray(uk, float)[:, None]
        return X, u

    def first(self, kind: str):
        """The first event of ``kind`` (``'switch1'``, ``'switch2'``, ``'y_axis'``, ``'x_axis'``, ``'disc'``), or ``None``."""
        return next((e for e in self.events if e[0] == kind), None)


def up_costate_magnitude(S: SingularSurfaces, s):
    """``rho(s)`` with ``grad V = rho n`` on the UP: the main equation's root, lambdified from
    :func:`derivations.paths.usable_part` (``1/(Vp cos s - V)``, infinite at the BUP); vectorized."""
    key = (S.Vp, S.speed)
    f = _RHO_CACHE.get(key)
    if f is None:
        f = _RHO_CACHE[key] = sp.lambdify(s_sym, usable_part().costate_magnitude.subs({Vp: S.Vp, Ve: S.speed}), "numpy")
    with np.errstate(divide="ignore"):
        return np.asarray(f(np.asarray(s, dtype=float)), dtype=float)


_RHO_CACHE: dict = {}


def up_costate(S: SingularSurfaces, s: float) -> np.ndarray:
    """The costate at the UP point of angle ``s``: ``rho(s) n`` (see :func:`up_costate_magnitude`)."""
    return np.array([np.sin(s), np.cos(s)]) * up_costate_magnitude(S, s)


def rotation_costate_magnitude(S: SingularSurfaces, y0, theta):
    """``|grad V|`` at ``(0, y0)`` for the costate direction ``theta`` on the rotation branch of the main equation.

    With ``u = (Vp, -Vp)`` at ``x = 0``, ``|sigma1| + |sigma2| = y0 V_x / b``, so the main equation reads
    ``-Vp y0 rho sin(theta) / b + V rho + 1 = 0``.
    """
    return 1.0 / (S.Vp * np.asarray(y0, float) * np.sin(theta) / S.b - S.speed)


def us_tributary_costate(S: SingularSurfaces, y0):
    """``(V_x, V_y)`` of the rotating characteristic leaving the US at ``(0, y0)``, ``y0 >= y_c``; vectorized.

    ``V_y = 1/(Vp - V)`` (continuity of ``V = (y - l)/(Vp - V)`` along the US) and ``V_x`` is the
    root of the rotation-branch main equation ``-Vp y0 V_x / b + V |grad V| + 1 = 0`` with
    ``Vp y0 V_x / b - 1 = V |grad V| >= 0`` (squared: a quadratic in ``V_x``).
    """
    Vx = us_tributary_vx(S, y0)
    return np.stack([Vx, np.full_like(Vx, 1.0 / (S.Vp - S.speed))])


def us_tributary_vx(S: SingularSurfaces, y0):
    """``V_x`` of :func:`us_tributary_costate` alone (its ``V_y`` is the constant ``1/(Vp - V)``); vectorized."""
    y0 = np.asarray(y0, dtype=float)
    Vy = 1.0 / (S.Vp - S.speed)
    a = S.Vp * y0 / S.b
    a2 = a * a
    A = a2 - S.speed ** 2
    with np.errstate(invalid="ignore"):
        return (a + np.sqrt(a2 - A * (1 - S.speed ** 2 * Vy * Vy))) / A


def _sigmas(S, X, lam):
    x, y = X
    lx, ly = lam
    return ((x * ly - y * lx - S.b * ly) / (2 * S.b), (y * lx - x * ly - S.b * ly) / (2 * S.b))


def _controls(S, X, lam, sticky):
    s1, s2 = _sigmas(S, X, lam)
    u1 = -S.Vp * np.sign(s1) if abs(s1) > 1e-13 else sticky[0]
    u2 = -S.Vp * np.sign(s2) if abs(s2) > 1e-13 else sticky[1]
    return u1, u2


def retro_characteristic(S: SingularSurfaces, X0, lam0, value0: float = 0.0, t_max: float = 20.0,
                         initial_u=None, max_events: int = 6, rtol: float = 1e-11, atol: float = 1e-13) -> Characteristic:
    """Integrate the characteristic backwards in time from ``(X0, lam0)`` until ``t_max`` or the x-axis.

    Between events the controls are constant (the ODE is smooth); at each switching event
    the control whose function changed sign flips. ``initial_u`` resolves a start exactly
    on a switching surface (for example the TS); by default the signs at the start decide.
    """
    X, lam = np.array(X0, float), np.array(lam0, float)
    u = tuple(initial_u) if initial_u is not None else _controls(S, X, lam, (S.Vp, S.Vp))
    t0 = 0.0
    ts, Xs, Ls, Us, events, segs = [np.array([0.0])], [X[:, None]], [lam[:, None]], [np.array(u)[:, None]], [], []
    for _ in range(max_events):
        u1, u2 = u
        om, nu = (u2 - u1) / (2 * S.b), (u1 + u2) / 2

        def rhs(t, z):
            x, y, lx, ly = z
            n = np.hypot(lx, ly)
            # forward: xdot = om y + V lx/n, ydot = -om x - nu + V ly/n; lam_dot = (om ly, -om lx); retro = minus
            return [-(om * y + S.speed * lx / n), -(-om * x - nu + S.speed * ly / n), -(om * ly), -(-om * lx)]

        # each event fires only when its function leaves the sign the current control needs
        def ev_s1(t, z):
            return _sigmas(S, z[:2], z[2:])[0]
        def ev_s2(t, z):
            return _sigmas(S, z[:2], z[2:])[1]
        def ev_y(t, z):
            return z[0]
        def ev_x(t, z):
            return z[1]
        def ev_disc(t, z):
            return np.hypot(z[0], z[1]) - S.l
        ev_s1.direction = 1.0 if u1 > 0 else -1.0   # u1 = +Vp needs sigma1 <= 0
        ev_s2.direction = 1.0 if u2 > 0 else -1.0
        ev_y.direction = -1.0 if X[0] >= 0 else 1.0
        ev_x.direction = -1.0 if X[1] >= 0 else 1.0
        ev_disc.direction = -1.0  # entering the capture disc (only meaningful in retro-time after leaving it)
        for e in (ev_s1, ev_s2, ev_y, ev_x, ev_disc):
            e.terminal = True
        sol = solve_ivp(rhs, (t0, t_max), np.r_[X, lam], events=[ev_s1, ev_s2, ev_y, ev_x, ev_disc], rtol=rtol, atol=atol,
                        dense_output=True, max_step=0.05)
        ts.append(sol.t[1:])
        Xs.append(sol.y[:2, 1:])
        Ls.append(sol.y[2:, 1:])
        Us.append(np.repeat(np.array(u)[:, None], len(sol.t) - 1, axis=1))
        segs.append((float(sol.t[0]), float(sol.t[-1]), u, sol.sol))
        if sol.status != 1:
            break
        hit = [(k, te[0], ye[0]) for k, te, ye in zip(("switch1", "switch2", "y_axis", "x_axis", "disc"), sol.t_events, sol.y_events)
               if len(te)]
        kind, te, ye = min(hit, key=lambda h: h[1])
        events.append((kind, float(te), float(ye[0]), float(ye[1])))
        t0, X, lam = float(te), ye[:2].copy(), ye[2:].copy()
        if kind in ("y_axis", "x_axis", "disc"):
            break
        u = (-u[0], u[1]) if kind == "switch1" else (u[0], -u[1])
    return Characteristic(np.concatenate(ts), np.concatenate(Xs, axis=1), np.concatenate(Ls, axis=1),
                          np.concatenate(Us, axis=1), value0, events, segs)

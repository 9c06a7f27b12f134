"""Sampled-data closed-loop play: both players' feedbacks held over each sampling interval ``dt`` (zero-order hold).

This is how a robot runs a state feedback, and it is well posed where the continuous-time
feedback is not (a discontinuous law that chatters, for example on the US: see ``value-bounds``).
Over each hold the motions are exact: the pursuer drives the arc of its constant ``(nu, omega)``
(the closed form of :mod:`.simulate`), the evader a straight segment. Capture is detected at the
end of a hold and its time interpolated linearly in the distance (error ``O(dt^2)`` for a transversal
capture). Everything is vectorized over games.

Feedbacks: a pursuer is a callable ``(x, y) -> (u1, u2)`` on reduced states (arrays); an evader is
a callable ``(x, y, th, games) -> (wx, wy)`` giving its unit world direction (``th`` the pursuer's heading,
``games`` the indices of the games still running),
see :func:`reduced_evader` and :func:`straight_evader`.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..params import GameParameters
from .simulate import _frame, _pose, _reduced

__all__ = ["SampledPlay", "play_sampled", "reduced_evader", "straight_evader"]

Pursuer = Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]
Evader = Callable[[np.ndarray, np.ndarray, np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]]


def reduced_evader(direction: Callable) -> Evader:
    """An evader feedback given in the reduced frame, ``(x, y) -> (sin v2, cos v2)``, as a world direction."""
    def world(x, y, th, games):
        sx, cy = direction(x, y)
        sx, cy = np.nan_to_num(sx), np.nan_to_num(cy, nan=1.0)
        (exx, exy), (eyx, eyy) = _frame(th)
        wx, wy = sx * exx + cy * eyx, sx * exy + cy * eyy
        n = np.hypot(wx, wy)
        n = np.where(n > 0, n, 1.0)
        return wx / n, wy / n
    return world


def straight_evader(heading) -> Evader:
    """Committed straight lines: world headings (radians from the world x-axis), one per game (array) or shared."""
    heading = np.asarray(heading, float)

    def world(x, y, th, games):
        h = heading[games] if heading.ndim else np.broadcast_to(heading, np.shape(x))
        return np.cos(h), np.sin(h)
    return world


@dataclass(frozen=True)
class SampledPlay:
    """Per game: ``capture_time`` (``inf`` if not captured by ``t_max``), the mean forward speed of the pursuer
    ``mean_nu`` and the fraction of holds in which it rotated in place, ``rotating``."""

    capture_time: np.ndarray
    mean_nu: np.ndarray
    rotating: np.ndarray
    dt: float
    t_max: float


def play_sampled(params: GameParameters, pursuer: Pursuer, evader: Evader, x0, y0, speed: float,
                 dt: float = 0.01, t_max: float = 30.0) -> SampledPlay:
    """Play games from reduced states ``(x0, y0)`` (the pursuer at the origin heading along the world y-axis)."""
    x0, y0 = (np.asarray(v, float).ravel() for v in np.broadcast_arrays(x0, y0))
    n = x0.size
    l, b = params.l, params.b
    Px, Py, th = np.zeros(n), np.zeros(n), np.full(n, np.pi / 2)
    Ex, Ey = x0.copy(), y0.copy()   # at th = pi/2 the robot frame is the world frame
    T = np.where(np.hypot(x0, y0) <= l, 0.0, np.inf)
    live = np.flatnonzero(np.isinf(T))
    nu_sum, rot = np.zeros(n), np.zeros(n)
    steps = np.zeros(n)
    t = 0.0
    d_prev = np.hypot(x0, y0)
    while live.size and t < t_max - 1e-12:
        x, y = _reduced(Px[live], Py[live], th[live], Ex[live], Ey[live])
        u1, u2 = pursuer(x, y)
        u1, u2 = np.nan_to_num(u1), np.nan_to_num(u2)
        nu, om = (u1 + u2) / 2, (u2 - u1) / (2 * b)
        wx, wy = evader(x, y, th[live], live)
        Px[live], Py[live], th[live] = _pose(Px[live], Py[live], th[live], nu, om, dt)
        Ex[live] += speed * wx * dt
        Ey[live] += speed * wy * dt
        nu_sum[live] += nu
        rot[live] += (np.abs(nu) < 1e-12) & (np.abs(om) > 0)
        steps[live] += 1
        d = np.hypot(Ex[live] - Px[live], Ey[live] - Py[live])
        hit = d <= l
        if hit.any():
            a, c = d_prev[live][hit], d[hit]
            T[live[hit]] = t + dt * np.clip((a - l) / np.where(a > c, a - c, 1.0), 0.0, 1.0)
        d_prev[live] = d
        t += dt
        live = live[~hit]
    with np.errstate(invalid="ignore", divide="ignore"):
        return SampledPlay(T, nu_sum / steps, rot / steps, dt, t_max)

"""The engine's sampled-data mode: both players' feedbacks held over each sampling interval ``dt`` (zero-order hold).

This is how a robot runs a state feedback, and it is well posed where the continuous-time feedback is not (a
discontinuous law that chatters, for example on the US: see ``value-bounds``). At every hold the pursuer decides
once (:meth:`~verify.paper.game.play.players.Players.hold_controls`: a pursuer with memory receives the previous
hold's controls); a missed detection (``detected``) holds the previous controls instead. Capture is detected at the
end of a hold and its time interpolated linearly in the distance
(:func:`~verify.paper.game.play.motion.interpolated_capture`, error ``O(dt^2)`` for a transversal capture).
Everything is vectorized over games; each distinct player object is called once per hold on all its live games.

Two integrations of a hold (``integrator``):

* ``"exact"`` (default): the motions are exact. The pursuer drives the arc of its constant ``(nu, omega)``
  (:func:`~verify.paper.game.play.motion.pose`, the closed form of the event-driven mode), the evader a straight
  segment along the world heading its feedback gives at the hold's start (``Evader.heading``). The hold times
  accumulate, ``t += dt``, until ``t_max - 1e-12``.
* ``"rk4"``: the fixed-step loop of the image claims. Eq. (1) is integrated in the reduced frame by one classical
  Runge-Kutta step per hold (:func:`~verify.paper.game.play.motion.rk4_reduced_step`), the pursuer's control held
  and the evader's reduced-frame feedback (``direction_at``, ``nan`` read as ``0``) evaluated at every stage; the
  hold times are ``k dt``, ``k < ceil(t_max / dt)``. It is not the exact per-hold motion (the evader turns within
  a hold, and RK4 has its own error): its capture times differ from ``"exact"``'s in the ``1e-6`` range, and the
  claims that recorded them keep this integration so that their numbers do not move.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from verify.paper.params import GameParameters
from verify.paper.game.play.motion import interpolated_capture, pose, reduced, rk4_reduced_step, wheel_motion, world_start
from verify.paper.game.play.players import FunctionPursuer, HoldPursuer, Match, Players
from verify.paper.game.protocols import Evader, Pursuer, require

__all__ = ["INTEGRATORS", "SampledPlay", "play_sampled", "play_sampled_matches", "rotation_limited_hold"]

#: how a hold is integrated (see the module docstring)
INTEGRATORS = ("exact", "rk4")


@dataclass(frozen=True)
class SampledPlay:
    """The outcome of sampled-data games (arrays of shape ``(n,)``).

    Per game: ``capture_time`` (``inf`` if not captured by ``t_max``), the mean forward speed of the pursuer
    ``mean_nu`` and the fraction of holds in which it rotated in place, ``rotating``; ``min_distance``, the smallest
    pursuer-evader distance at the start and the ends of the holds played, and ``min_monitor``, the smallest value of
    the ``monitor(x, y)`` of :func:`play_sampled_matches` at the same instants (``None`` without a monitor);
    ``switches``, the number of holds whose controls differ from the previous hold's.
    """

    capture_time: np.ndarray
    mean_nu: np.ndarray
    rotating: np.ndarray
    dt: float
    t_max: float
    min_distance: np.ndarray | None = None
    min_monitor: np.ndarray | None = None
    switches: np.ndarray | None = None

    @property
    def captured(self) -> np.ndarray:
        """Games captured by ``t_max``."""
        return np.isfinite(self.capture_time)


def rotation_limited_hold(params: GameParameters, dt: float, max_turn: float = 0.1) -> float:
    """The hold ``min(dt, max_turn b / Vp_max)``: a pursuer rotating in place turns at most ``max_turn`` per hold.

    A longer hold makes a held rotation overshoot the evader's bearing, and the sampled loop chatters where the
    continuous feedback would align (at ``b = 0.05 l`` a 0.02 hold turns 0.4 rad: pure pursuit then misses games it
    wins with 0.005 holds).

    Parameters
    ----------
    params : GameParameters
        The game.
    dt : float
        The hold asked for.
    max_turn : float
        The largest turn per hold (radians) at ``omega = Vp_max / b``.

    Returns
    -------
    float
    """
    if not (dt > 0 and max_turn > 0):
        raise ValueError(f"dt, max_turn: must be > 0, got {dt}, {max_turn}")
    return min(float(dt), max_turn * params.b / params.Vp_max)


def play_sampled(params: GameParameters, pursuer: Pursuer | Callable, evader: Evader, x0, y0, speed: float,
                 dt: float = 0.01, t_max: float = 30.0, **kw) -> SampledPlay:
    """Play sampled-data games from reduced states ``(x0, y0)`` (the pursuer at the origin heading along world y).

    Parameters
    ----------
    params : GameParameters
        The game.
    pursuer : Pursuer or callable
        A :class:`~verify.paper.game.protocols.Pursuer` (or a :class:`~verify.paper.game.play.players.HoldPursuer`)
        or a function ``(x, y) -> (u1, u2)``.
    evader : Evader
        Run at ``speed`` (its ``games`` are the indices of ``x0``).
    x0, y0 : array_like
        The starts.
    speed : float
        The evader's speed.
    dt, t_max : float
        The hold and the time bound.
    **kw
        ``monitor``, ``integrator``, ``memory``, ``detected``, ``fps`` of :func:`play_sampled_matches`.

    Returns
    -------
    SampledPlay
    """
    return play_sampled_matches(params, [Match(pursuer, evader, x0, y0)], speed, dt=dt, t_max=t_max, **kw)[0]


def _pursuer_of(m: Match, i: int, wrapped: dict):
    pu = m.pursuer
    if isinstance(pu, (Pursuer, HoldPursuer)):
        return pu
    if callable(pu):   # one wrapper per function, so that games sharing it are evaluated together
        return wrapped.setdefault(id(pu), FunctionPursuer(pu))
    return require(pu, Pursuer, f"matches[{i}].pursuer")


def play_sampled_matches(params: GameParameters, matches, speed: float, dt: float = 0.01, t_max: float = 30.0,
                         monitor: Callable | None = None, *, integrator: str = "exact", memory: bool = False,
                         detected=None, fps: float | None = None) -> list[SampledPlay]:
    """Play several :class:`~verify.paper.game.play.players.Match` es in one lockstep loop: one :class:`SampledPlay`
    per match, as :func:`play_sampled` gives for each alone.

    The arithmetic is per game; each distinct pursuer or evader object is called once per hold on all its live
    games, and an evader's (or a hold pursuer's) ``games`` are indices within its match. A match's ``schedule``,
    ``t_max`` and ``max_events`` are not used (every evader runs at ``speed`` until ``t_max``).

    Parameters
    ----------
    params : GameParameters
        The game.
    matches : sequence of Match
        The groups of games; a match's ``pursuer`` may be a plain function ``(x, y) -> (u1, u2)``.
    speed : float
        The evaders' speed.
    dt, t_max : float
        The hold and the time bound.
    monitor : callable, optional
        ``(x, y) -> values`` of reduced states whose smallest value along each run is kept
        (``SampledPlay.min_monitor``; a captured game's minimum stops at its last hold).
    integrator : str
        One of :data:`INTEGRATORS` (see the module docstring); ``"rk4"`` needs feedback evaders (``direction_at``).
    memory : bool
        Give hold pursuers the previous hold's controls of their games (else ``last = None``).
    detected : array_like, optional
        Missed detections: ``(n, n_frames)`` booleans over the batch's games (in match order), frame
        ``floor(t fps)``; frames beyond the last column count as detected. In a missed frame the pursuer is not
        called and holds the previous hold's controls (before any control: stands still, ``u1 = u2 = 0``).
    fps : float, optional
        The frame rate of ``detected`` (needed with it).

    Returns
    -------
    list of SampledPlay
    """
    matches = list(matches)
    if not matches:
        raise ValueError("matches: need at least one match")
    if integrator not in INTEGRATORS:
        raise ValueError(f"integrator: one of {INTEGRATORS}, got {integrator!r}")
    pursuers, starts, wrapped = [], [], {}
    for i, m in enumerate(matches):
        pursuers.append(_pursuer_of(m, i, wrapped))
        require(m.evader, Evader, f"matches[{i}].evader")
        if integrator == "rk4" and not callable(getattr(m.evader, "direction_at", None)):
            raise TypeError(f"matches[{i}].evader: the rk4 integration needs a feedback evader (direction_at)")
        starts.append(tuple(np.asarray(v, float).ravel() for v in np.broadcast_arrays(m.x0, m.y0)))
    sizes = [a.size for a, _ in starts]
    players = Players(matches, sizes, pursuers, schedules=False)
    x0 = np.concatenate([a for a, _ in starts])
    y0 = np.concatenate([c for _, c in starts])
    seen = None
    if detected is not None:
        if fps is None or fps <= 0:
            raise ValueError("detected: needs the frame rate fps > 0")
        seen = np.asarray(detected, bool).reshape(x0.size, -1)
    holds = _ExactHolds(params, players, x0, y0, speed) if integrator == "exact" else _RK4Holds(params, players, x0, y0,
                                                                                                speed)
    times = _accumulated(dt, t_max) if integrator == "exact" else (k * dt for k in range(math.ceil(t_max / dt)))
    T, nu_sum, rot, steps, d_min, mon_min, switches = _run(params, players, holds, x0, y0, float(speed), dt, times,
                                                          monitor, memory, seen, fps)
    with np.errstate(invalid="ignore", divide="ignore"):
        mean_nu, rotating = nu_sum / steps, rot / steps
    cut = np.cumsum([0] + sizes)
    return [SampledPlay(T[i:j], mean_nu[i:j], rotating[i:j], dt, t_max, d_min[i:j],
                        None if mon_min is None else mon_min[i:j], switches[i:j]) for i, j in zip(cut[:-1], cut[1:])]


def _accumulated(dt: float, t_max: float):
    t = 0.0
    while t < t_max - 1e-12:
        yield t
        t += dt


class _ExactHolds:
    """The world state of the games; a hold is the exact arc and the evader's straight segment."""

    def __init__(self, params, players, x0, y0, speed):
        self.b, self.pl, self.speed = params.b, players, speed
        self.Px, self.Py, self.th, self.Ex, self.Ey = world_start(x0, y0)

    def reduced(self, live):
        return reduced(self.Px[live], self.Py[live], self.th[live], self.Ex[live], self.Ey[live])

    def advance(self, live, x, y, nu, om, tt, vv, dt):
        """Step the live games; returns their reduced states and distances at the hold's end."""
        wx, wy = self.pl.heading(live, x, y, self.th[live], tt, vv)
        self.Px[live], self.Py[live], self.th[live] = pose(self.Px[live], self.Py[live], self.th[live], nu, om, dt)
        self.Ex[live] += self.speed * wx * dt
        self.Ey[live] += self.speed * wy * dt
        d = np.hypot(self.Ex[live] - self.Px[live], self.Ey[live] - self.Py[live])
        return self.reduced, d


class _RK4Holds:
    """The reduced state of the games; a hold is one RK4 step of Eq. (1) with the evader's feedback per stage."""

    def __init__(self, params, players, x0, y0, speed):
        self.pl, self.speed = players, speed
        self.X, self.Y = x0.copy(), y0.copy()

    def reduced(self, live):
        return self.X[live], self.Y[live]

    def advance(self, live, x, y, nu, om, tt, vv, dt):
        """Step the live games; returns their reduced states and distances at the hold's end."""
        V = self.speed

        def rhs(x_, y_, nu_, om_, t_):
            sx, cy = self.pl.direction(live, x_, y_, t_, vv)
            sx = np.nan_to_num(sx)
            cy = np.nan_to_num(cy)
            return om_ * y_ + V * sx, -nu_ - om_ * x_ + V * cy
        xn, yn = rk4_reduced_step(rhs, x, y, nu, om, tt, dt)
        self.X[live], self.Y[live] = xn, yn
        return (lambda _: (xn, yn)), np.hypot(xn, yn)


def _run(params, pl: Players, holds, x0, y0, speed: float, dt: float, times, monitor, memory: bool, seen, fps):
    """The hold loop of :func:`play_sampled_matches`, common to both integrations."""
    n = x0.size
    l, b = params.l, params.b
    d_prev = np.hypot(x0, y0)
    T = np.where(d_prev <= l, 0.0, np.inf)
    live = np.flatnonzero(np.isinf(T))
    nu_sum, rot, steps = np.zeros(n), np.zeros(n), np.zeros(n)
    last = np.full((n, 2), np.nan)
    switches = np.zeros(n, np.int64)
    d_min = d_prev.copy()
    mon_min = np.asarray(monitor(x0, y0), float).copy() if monitor is not None else None
    for t in times:
        if not live.size:
            break
        x, y = holds.reduced(live)
        tt, vv = np.full(live.size, t), np.full(live.size, speed)
        prev = last[live]
        if seen is None:
            u1, u2 = pl.hold_controls(live, x, y, tt, vv, prev if memory else None)
        else:
            f = int(math.floor(t * fps))
            see = seen[live, f] if f < seen.shape[1] else np.ones(live.size, bool)
            u1 = np.where(np.isfinite(prev[:, 0]), prev[:, 0], 0.0)
            u2 = np.where(np.isfinite(prev[:, 1]), prev[:, 1], 0.0)
            js = np.flatnonzero(see)
            if js.size:
                u1[js], u2[js] = pl.hold_controls(live[js], x[js], y[js], tt[js], vv[js], prev[js] if memory else None)
        u1 = np.where(np.isfinite(u1), u1, 0.0)
        u2 = np.where(np.isfinite(u2), u2, 0.0)
        switches[live] += (np.isfinite(prev[:, 0]) & ((prev[:, 0] != u1) | (prev[:, 1] != u2))).astype(np.int64)
        if seen is None:
            last[live, 0], last[live, 1] = u1, u2
        else:                                   # standing still before the first detection is no action to hold
            keep = see | np.isfinite(prev[:, 0])
            last[live[keep], 0], last[live[keep], 1] = u1[keep], u2[keep]
        nu, om = wheel_motion(u1, u2, b)
        end, d = holds.advance(live, x, y, nu, om, tt, vv, dt)
        nu_sum[live] += nu
        rot[live] += (np.abs(nu) < 1e-12) & (np.abs(om) > 0)
        steps[live] += 1
        d_min[live] = np.minimum(d_min[live], d)
        if mon_min is not None:
            mon_min[live] = np.minimum(mon_min[live], monitor(*end(live)))
        hit = d <= l
        if hit.any():
            T[live[hit]] = interpolated_capture(t, dt, d_prev[live][hit], d[hit], l)
        d_prev[live] = d
        live = live[~hit]
    return T, nu_sum, rot, steps, d_min, mon_min, switches

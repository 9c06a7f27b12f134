"""Sampled-data closed-loop play: both players' feedbacks held over each sampling interval ``dt`` (zero-order hold).

This is how a robot runs a state feedback, and it is well posed where the continuous-time
feedback is not (a discontinuous law that chatters, for example on the US: see ``value-bounds``).
Over each hold the motions are exact: the pursuer drives the arc of its constant ``(nu, omega)``
(the closed form of :mod:`.simulate`), the evader a straight segment. Capture is detected at the
end of a hold and its time interpolated linearly in the distance (error ``O(dt^2)`` for a transversal
capture). Everything is vectorized over games.

The players are the protocols of :mod:`verify.paper.game.protocols`, as for the exact simulator: a
pursuer's ``controls(x, y, t, speed)`` (or a plain function ``(x, y) -> (u1, u2)``, see
:class:`FunctionPursuer`) and an evader's ``heading(x, y, theta, t, speed, games)``; the evader runs at
the constant ``speed`` of :func:`play_sampled`. :func:`reduced_evader` makes a feedback evader of a
reduced-frame direction function, :func:`straight_evader` open-loop straight lines (one per game or
shared).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from verify.paper.params import GameParameters
from verify.paper.game.protocols import Evader, FeedbackEvader, OpenLoopEvader, Pursuer, require
from verify.paper.game.simulate import Match, _pose, _reduced, _Roster

__all__ = ["SampledPlay", "play_sampled", "play_sampled_matches", "rotation_limited_hold", "reduced_evader", "straight_evader", "FunctionPursuer", "ReducedEvader",
           "StraightLines", "USPursuitPursuer"]


@dataclass(frozen=True)
class FunctionPursuer:
    """A pursuer given as a plain function ``(x, y) -> (u1, u2)`` of reduced states (a :class:`Pursuer`)."""

    fn: Callable

    def controls(self, x, y, t=None, speed=None) -> tuple[np.ndarray, np.ndarray]:
        """``fn(x, y)``."""
        return self.fn(x, y)


@dataclass(frozen=True, eq=False)
class ReducedEvader(FeedbackEvader):
    """A feedback evader from a reduced-frame direction function ``direction(x, y) -> (sin v2, cos v2)``.

    Where the function gives ``nan`` the evader runs along the pursuer's heading (``(0, 1)``); the world
    direction is normalized.
    """

    direction: Callable
    schedule: object = None

    def direction_at(self, x, y, t, speed) -> tuple[np.ndarray, np.ndarray]:
        """``direction(x, y)`` with ``nan`` replaced by ``(0, 1)``."""
        sx, cy = self.direction(x, y)
        return np.nan_to_num(sx), np.nan_to_num(cy, nan=1.0)

    def heading(self, x, y, theta, t, speed, games=None) -> tuple[np.ndarray, np.ndarray]:
        """The unit world direction (see :meth:`verify.paper.game.protocols.Evader.heading`)."""
        wx, wy = super().heading(x, y, theta, t, speed, games)
        n = np.hypot(wx, wy)
        n = np.where(n > 0, n, 1.0)
        return wx / n, wy / n

    def branch(self, x, y, t, speed, games=None) -> np.ndarray:
        """One branch: the sampled loop holds the direction per step and never asks."""
        return np.zeros(np.shape(x), np.int64)


@dataclass(frozen=True, eq=False)
class StraightLines(OpenLoopEvader):
    """Committed straight lines: world headings ``angles`` (radians from the world x-axis), one per game or shared."""

    angles: np.ndarray
    schedule: object = None

    def world_heading(self, t, games=None) -> tuple[np.ndarray, np.ndarray]:
        """``(cos, sin)`` of the games' angles."""
        h = np.asarray(self.angles, float)
        if h.ndim:
            if games is None:
                raise ValueError("games: StraightLines with one angle per game needs the games' indices")
            h = h[games]
        else:
            h = np.broadcast_to(h, np.shape(t))
        return np.cos(h), np.sin(h)


@dataclass
class USPursuitPursuer:
    """``Pi_P(V)`` (Table 1) regularised beside the y-axis: where Pi_P rotates in place and the evader's bearing off
    the axis of travel (front or back) is below ``phi0``, the continuous pursuit law of
    :class:`~verify.paper.game.strategies.PursuitStrategy` (turn toward the bearing, proportionally inside ``phi0``, at the
    largest forward speed the turn leaves); the paper's feedback everywhere else (so straight in Region I and on the
    US). For sampled-data play.

    Why: as printed, Pi_P stalls in sampled data where both sides of the US rotate toward it (``value-bounds``'
    filippov-stall), and a drive-straight band on the US
    (:class:`~verify.paper.game.strategies.BandedPartitionStrategy`) still stalls against ``Gamma_P`` at the corner
    ``(0, y_c)``, where Region III meets the segment Y of Region I (the state chatters across the axis with no net
    progress). Against the evader's best play a pure pursuit closes the distance only down to ``r* = b / tan S``
    (``Vp = Ve sqrt(1 + b^2 / r^2)``), which lies below ``y_c = l / rho_v`` exactly where the barrier is open
    (``rho_v rho_d < tan S``); near the boundary the margin is thin and the closing slow.
    """

    params: GameParameters
    speed: float
    phi0: float = 0.2
    seed: int = 0

    def __post_init__(self) -> None:
        from verify.paper.game.strategies import PartitionStrategy, PursuitStrategy
        self._paper = PartitionStrategy(self.params, self.speed, self.seed)
        self._pursuit = PursuitStrategy(self.params, self.phi0)

    def controls(self, x, y, t=None, speed=None) -> tuple[np.ndarray, np.ndarray]:
        """``(u1, u2)`` at states ``(x, y)``."""
        x, y = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float))
        u1, u2 = self._paper.controls(x, y)
        near = (np.abs(np.arctan2(x, np.abs(y))) < self.phi0) & (u1 != u2)
        if near.any():
            p1, p2 = self._pursuit.controls(x[near], y[near])
            u1, u2 = np.array(u1, float), np.array(u2, float)
            u1[near], u2[near] = p1, p2
        return u1, u2

    def name(self) -> str:
        """What it is."""
        return (f"Pi_P({self.speed:g}) with the pursuit law (phi0 = {self.phi0:g}) where Pi_P rotates within "
                f"{self.phi0:g} rad of the axis")


def reduced_evader(direction: Callable) -> ReducedEvader:
    """An evader feedback given in the reduced frame, ``(x, y) -> (sin v2, cos v2)``, as an :class:`Evader`."""
    return ReducedEvader(direction)


def straight_evader(heading) -> StraightLines:
    """Committed straight lines: world headings (radians from the world x-axis), one per game (array) or shared."""
    return StraightLines(np.asarray(heading, float))


@dataclass(frozen=True)
class SampledPlay:
    """Per game: ``capture_time`` (``inf`` if not captured by ``t_max``), the mean forward speed of the pursuer
    ``mean_nu`` and the fraction of holds in which it rotated in place, ``rotating``; ``min_distance``, the smallest
    pursuer-evader distance at the start and the ends of the holds played, and ``min_monitor``, the smallest value of
    the ``monitor(x, y)`` of :func:`play_sampled_matches` at the same instants (``None`` without a monitor)."""

    capture_time: np.ndarray
    mean_nu: np.ndarray
    rotating: np.ndarray
    dt: float
    t_max: float
    min_distance: np.ndarray | None = None
    min_monitor: np.ndarray | None = None


def rotation_limited_hold(params: GameParameters, dt: float, max_turn: float = 0.1) -> float:
    """The hold ``min(dt, max_turn b / Vp_max)``: a pursuer rotating in place (``omega = Vp_max / b``) turns at most
    ``max_turn`` radians per hold.

    A longer hold makes a held rotation overshoot the evader's bearing, and the sampled loop chatters where the
    continuous feedback would align (at ``b = 0.05 l`` a 0.02 hold turns 0.4 rad: pure pursuit then misses games it
    wins with 0.005 holds).
    """
    if not (dt > 0 and max_turn > 0):
        raise ValueError(f"dt, max_turn: must be > 0, got {dt}, {max_turn}")
    return min(float(dt), max_turn * params.b / params.Vp_max)


def play_sampled(params: GameParameters, pursuer: Pursuer | Callable, evader: Evader, x0, y0, speed: float,
                 dt: float = 0.01, t_max: float = 30.0) -> SampledPlay:
    """Play games from reduced states ``(x0, y0)`` (the pursuer at the origin heading along the world y-axis).

    ``pursuer``: a :class:`~verify.paper.game.protocols.Pursuer` or a function ``(x, y) -> (u1, u2)``;
    ``evader``: an :class:`~verify.paper.game.protocols.Evader`, run at ``speed`` (its ``games`` are the indices of ``x0``).
    """
    return play_sampled_matches(params, [Match(pursuer, evader, x0, y0)], speed, dt=dt, t_max=t_max)[0]


def play_sampled_matches(params: GameParameters, matches, speed: float, dt: float = 0.01,
                         t_max: float = 30.0, monitor: Callable | None = None) -> list[SampledPlay]:
    """Play several :class:`~verify.paper.game.simulate.Match` es in one lockstep loop: one :class:`SampledPlay` per match,
    as :func:`play_sampled` gives for each alone (the arithmetic is per game; each distinct pursuer or evader object
    is called once per hold on all its live games, and an evader's ``games`` are indices within its match).

    A match's ``pursuer`` may be a plain function ``(x, y) -> (u1, u2)``; its ``schedule``, ``t_max`` and
    ``max_events`` are not used (every evader runs at ``speed`` until ``t_max``). ``monitor``: a function
    ``(x, y) -> values`` of reduced states whose smallest value along each run is kept (``SampledPlay.min_monitor``;
    a captured game's minimum stops at its last hold).
    """
    matches = list(matches)
    if not matches:
        raise ValueError("matches: need at least one match")
    pursuers, starts = [], []
    wrapped: dict[int, FunctionPursuer] = {}
    for i, m in enumerate(matches):
        pu = m.pursuer
        if not isinstance(pu, Pursuer):
            if callable(pu):   # one wrapper per function, so that games sharing it are evaluated together
                pu = wrapped.setdefault(id(m.pursuer), FunctionPursuer(m.pursuer))
            else:
                require(pu, Pursuer, f"matches[{i}].pursuer")
        require(m.evader, Evader, f"matches[{i}].evader")
        pursuers.append(pu)
        starts.append(tuple(np.asarray(v, float).ravel() for v in np.broadcast_arrays(m.x0, m.y0)))
    sizes = [a.size for a, _ in starts]
    gid = np.repeat(np.arange(len(matches)), sizes)
    local = np.arange(gid.size) - np.repeat(np.cumsum([0] + sizes[:-1]), sizes)
    who_p, who_e = _Roster(pursuers, gid), _Roster([m.evader for m in matches], gid)
    x0 = np.concatenate([a for a, _ in starts])
    y0 = np.concatenate([c for _, c in starts])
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
    d_min = d_prev.copy()
    mon_min = np.asarray(monitor(x0, y0), float).copy() if monitor is not None else None
    while live.size and t < t_max - 1e-12:
        x, y = _reduced(Px[live], Py[live], th[live], Ex[live], Ey[live])
        tt, vv = np.full(live.size, t), np.full(live.size, float(speed))
        u1, u2 = who_p.call(live, lambda pu, *a: pu.controls(*a), (x, y, tt, vv), (float, float))
        u1, u2 = np.nan_to_num(u1), np.nan_to_num(u2)
        nu, om = (u1 + u2) / 2, (u2 - u1) / (2 * b)
        wx, wy = who_e.call(live, lambda e, g, *a: e.heading(*a, games=g), (local[live], x, y, th[live], tt, vv),
                            (float, float))
        Px[live], Py[live], th[live] = _pose(Px[live], Py[live], th[live], nu, om, dt)
        Ex[live] += speed * wx * dt
        Ey[live] += speed * wy * dt
        nu_sum[live] += nu
        rot[live] += (np.abs(nu) < 1e-12) & (np.abs(om) > 0)
        steps[live] += 1
        d = np.hypot(Ex[live] - Px[live], Ey[live] - Py[live])
        d_min[live] = np.minimum(d_min[live], d)
        if mon_min is not None:
            mon_min[live] = np.minimum(mon_min[live], monitor(*_reduced(Px[live], Py[live], th[live], Ex[live], Ey[live])))
        hit = d <= l
        if hit.any():
            a, c = d_prev[live][hit], d[hit]
            T[live[hit]] = t + dt * np.clip((a - l) / np.where(a > c, a - c, 1.0), 0.0, 1.0)
        d_prev[live] = d
        t += dt
        live = live[~hit]
    with np.errstate(invalid="ignore", divide="ignore"):
        mean_nu, rotating = nu_sum / steps, rot / steps
    cut = np.cumsum([0] + sizes)
    return [SampledPlay(T[i:j], mean_nu[i:j], rotating[i:j], dt, t_max, d_min[i:j],
                        None if mon_min is None else mon_min[i:j]) for i, j in zip(cut[:-1], cut[1:])]

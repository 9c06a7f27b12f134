"""Who plays: the games' matches, the rosters that call each distinct player once per round, and player adapters.

The players are the protocols of :mod:`verify.paper.game.protocols` (a pursuer's ``controls``, an evader's
``heading`` and ``branch``, a speed schedule). A :class:`Match` is one group of games of a batch (a pursuer
against an evader from a set of starts); a :class:`Roster` calls each distinct object playing one role on the
points of all its games together, so that games sharing a player are evaluated in one call.

Adapters: :class:`FunctionPursuer` (a plain function ``(x, y) -> (u1, u2)`` as a pursuer),
:class:`ReducedEvader` (a reduced-frame direction function as a feedback evader, :func:`reduced_evader`) and
:class:`StraightLines` (committed straight lines, one per game or shared, :func:`straight_evader`).

The sampled-data mode also knows a pursuer that decides once per hold with memory, :class:`HoldPursuer`:
``hold_controls(x, y, t, speed, last, games)`` receives the previous hold's controls of its games (``nan``: none)
and the games' indices within its match.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable, Protocol, runtime_checkable

import numpy as np

from verify.paper.game.protocols import Evader, FeedbackEvader, OpenLoopEvader, Pursuer, SpeedSchedule

__all__ = ["Match", "Roster", "Players", "HoldPursuer", "FunctionPursuer", "ReducedEvader", "StraightLines",
           "reduced_evader", "straight_evader"]


@dataclass(frozen=True)
class Match:
    """One group of games of a batch: ``pursuer`` against ``evader`` from reduced states ``(x0, y0)``.

    ``schedule`` is the evader's speed schedule for these games (default ``evader.schedule``), so one
    evader object can run several schedules in one batch (:func:`verify.paper.game.play.simulate_matches`);
    ``t_max`` and ``max_events`` bound these games in the event-driven mode (default: the batch's bounds).
    """

    pursuer: Pursuer
    evader: Evader
    x0: Any
    y0: Any
    schedule: SpeedSchedule | None = None
    t_max: float | None = None
    max_events: int | None = None

    @property
    def speed_schedule(self) -> SpeedSchedule:
        """The schedule the evader runs in these games."""
        return self.evader.schedule if self.schedule is None else self.schedule


@runtime_checkable
class HoldPursuer(Protocol):
    """A pursuer of the sampled-data mode that decides once per hold and remembers (the hysteresis image law)."""

    def hold_controls(self, x, y, t, speed, last, games) -> tuple[np.ndarray, np.ndarray]:
        """The wheel speeds ``(u1, u2)`` for this hold.

        Parameters
        ----------
        x, y, t, speed : numpy.ndarray, shape ``(m,)``
            Reduced states, times and the evader's speed.
        last : numpy.ndarray, shape ``(m, 2)``, or None
            The previous hold's controls of these games (``nan`` rows: none yet); ``None`` without memory.
        games : numpy.ndarray of int, shape ``(m,)``
            The games' indices within the pursuer's match.

        Returns
        -------
        tuple of numpy.ndarray
            ``(u1, u2)``.
        """


class Roster:
    """The distinct objects playing one role (pursuers, evaders or schedules) over the games of a batch.

    A call is made once per distinct object on the points of its games, so games that share an object
    (the same evader against two pursuers, say) are evaluated together.

    Parameters
    ----------
    members : list
        The object of each match.
    gid : numpy.ndarray of int
        The match of each game.
    """

    def __init__(self, members: list, gid: np.ndarray):
        objs: list = []
        code = []
        for obj in members:
            k = next((i for i, o in enumerate(objs) if o is obj), None)
            if k is None:
                objs.append(obj)
                k = len(objs) - 1
            code.append(k)
        self.objs = objs
        self.of = np.asarray(code, np.int64)[gid]           # the member index of each game
        self.single = objs[0] if len(objs) == 1 else None

    def call(self, games, fn, args, dtypes):
        """``fn(member, *args)`` on each member's points; ``args`` have the shape of ``games``; one output per dtype."""
        if self.single is not None:
            return fn(self.single, *args)
        games = np.asarray(games)
        k = self.of[games]
        outs = [np.empty(k.shape, dt) for dt in dtypes]
        for i, obj in enumerate(self.objs):
            m = k == i
            if not m.any():
                continue
            r = fn(obj, *(np.broadcast_to(a, k.shape)[m] for a in args))
            for o, ri in zip(outs, r if len(dtypes) > 1 else (r,)):
                o[m] = ri
        return tuple(outs) if len(dtypes) > 1 else outs[0]


class Players:
    """Who plays each game of a batch: the pursuers, evaders and speed schedules of its matches (by game index).

    Every call takes the games (batch indices) of its points, an array of the points' shape.

    Parameters
    ----------
    matches : list of Match
        The matches (their pursuers may be replaced by ``pursuers``).
    sizes : list of int
        The number of games of each match.
    pursuers : list, optional
        The pursuer of each match (default: the matches' own).
    schedules : bool
        Build the schedules' roster (the event-driven mode; the sampled mode runs at a constant speed).
    """

    def __init__(self, matches, sizes, pursuers=None, schedules: bool = True):
        gid = np.repeat(np.arange(len(matches)), sizes)
        self.local = np.arange(gid.size) - np.repeat(np.cumsum([0] + list(sizes[:-1])), sizes)   # index within the match
        self.pursuers = Roster([m.pursuer for m in matches] if pursuers is None else list(pursuers), gid)
        self.evaders = Roster([m.evader for m in matches], gid)
        if schedules:
            self.schedules = Roster([m.speed_schedule for m in matches], gid)
            self.piecewise_constant = np.array([bool(s.piecewise_constant)
                                                for s in self.schedules.objs])[self.schedules.of]

    def speed(self, games, t):
        """The schedules' speeds ``Ve(t)``."""
        return self.schedules.call(games, lambda s, t_: s(t_), (t,), (float,))

    def distance(self, games, t0, tau):
        """The schedules' ``int_{t0}^{t0 + tau} Ve``."""
        return self.schedules.call(games, lambda s, a, b: s.distance(a, b), (t0, tau), (float,))

    def next_change(self, games, t):
        """The schedules' next jump times."""
        return self.schedules.call(games, lambda s, t_: s.next_change(t_), (t,), (float,))

    def controls(self, games, x, y, t, v):
        """The pursuers' wheel speeds."""
        return self.pursuers.call(games, lambda p, *a: p.controls(*a), (x, y, t, v), (float, float))

    def hold_controls(self, games, x, y, t, v, last):
        """The pursuers' wheel speeds for one hold: ``hold_controls`` (with ``last``, the previous hold's controls or
        ``None``, and the match-local games) where a pursuer has it, ``controls`` elsewhere."""
        def one(p, g, x_, y_, t_, v_, *rest):
            if isinstance(p, HoldPursuer):
                return p.hold_controls(x_, y_, t_, v_, np.stack(rest, axis=1) if rest else None, g)
            return p.controls(x_, y_, t_, v_)
        extra = () if last is None else (last[:, 0], last[:, 1])
        return self.pursuers.call(games, one, (self.local[games], x, y, t, v) + extra, (float, float))

    def heading(self, games, x, y, th, t, v):
        """The evaders' world directions."""
        return self.evaders.call(games, lambda e, g, *a: e.heading(*a, games=g), (self.local[games], x, y, th, t, v),
                                 (float, float))

    def direction(self, games, x, y, t, v):
        """The feedback evaders' reduced-frame directions ``(sin v2, cos v2)`` (``direction_at``)."""
        return self.evaders.call(games, lambda e, *a: e.direction_at(*a), (x, y, t, v), (float, float))

    def branch(self, games, x, y, t, v):
        """The evaders' feedback branches."""
        return self.evaders.call(games, lambda e, g, *a: e.branch(*a, games=g), (self.local[games], x, y, t, v),
                                 (np.int64,))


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


def reduced_evader(direction: Callable) -> ReducedEvader:
    """An evader feedback given in the reduced frame as an :class:`~verify.paper.game.protocols.Evader`.

    Parameters
    ----------
    direction : callable
        ``(x, y) -> (sin v2, cos v2)``.

    Returns
    -------
    ReducedEvader
    """
    return ReducedEvader(direction)


def straight_evader(heading) -> StraightLines:
    """Committed straight lines as an :class:`~verify.paper.game.protocols.Evader`.

    Parameters
    ----------
    heading : float or array_like
        World headings (radians from the world x-axis), one per game (array) or shared.

    Returns
    -------
    StraightLines
    """
    return StraightLines(np.asarray(heading, float))

"""Closed-loop play of the game, event-driven and exact (Sec. 5): capture times and trajectories.

The game is simulated in the realistic space (the pursuer's pose ``(P, theta)`` and the evader's
position ``E``), and the reduced state is read off as ``x = (E - P).e_x``, ``y = (E - P).e_y``
(Eq. (1)'s frame; ``theta = pi/2`` at ``t = 0`` so both spaces coincide at the start).

The players are the protocols of :mod:`verify.paper.game.protocols`: a pursuer's ``controls``, an evader's
``heading`` and ``branch``, a speed schedule. The simulator treats every evader alike: a feedback
evader (``Gamma_P(V)``) and an open-loop one (a straight line) differ only in what ``heading``
returns. :func:`simulate_matches` plays several pursuer/evader/schedule groups in one batch (each
strategy object is evaluated once per round on all its games); every game's result is the one it
has alone.

Between events the pursuer's wheel speeds are constant, so its motion is a circular arc in closed
form (a straight line or a rotation in place for the paper's controls), and the evader runs on a
straight line whose length is the schedule's integral (closed form for every schedule here).
Events are located on that closed-form path by bisection on the predicate "same pursuer control
and outside the capture disc" to a few ulps of ``t``; they are the pursuer's control changes
(region changes), capture, and the evader's speed jumps (segment ends). The bisection evaluates
several halvings per call where a call costs more than its points (:meth:`_Segment._bisect`: the
same midpoints, so the same result).

The evader is held at its world direction during a segment, which is exact where its heading is
constant along the motion (always for an open-loop evader; for a feedback evader, on its own
characteristics: the evader's optimal motion is a straight line in the realistic space, see
``adjoint``). The simulator checks this at the end of every segment; where the heading turns during
the segment (for example the pursuer rotating in ``P(Ve)``'s Region I, the mismatched play of
Theorem 1), the segment is first re-run ending where the feedback's branch changes, then
integrated instead with an adaptive Dormand-Prince 5(4) step, one step per sub-segment, and the
event search runs on the step (in a batch, a game whose trial step is rejected retries it in the next
round, alongside the others, rather than holding the round up: the same steps). ``Play.integrated``
counts those steps; ``Play.max_drift`` records how far the heading turned on the closed-form segments
that were accepted.

Every speed-up keeps the arithmetic of each game: a heading evaluated ahead (for the next segment's
start) is used only where its inputs are the same to the bit, and the players' methods must be pure
(:mod:`verify.paper.game.protocols`), so a game's result does not depend on the batch it ran in.

Chattering: a run of tiny alternating segments (``slide_run`` segments each shorter than
``slide_dt``) is reported as ``ended_by = "sliding"`` with its location, never followed by
endlessly smaller steps. Every run is bounded in time (``t_max``), events (``max_events``) and
distance (``r_max``), and says which bound ended it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from verify.paper.params import GameParameters, ParameterError
from verify.paper.game.protocols import Evader, Pursuer, SpeedSchedule, require

__all__ = ["Play", "Trajectory", "Match", "simulate", "simulate_matches", "simulate_one", "simulate_batch",
           "ENDINGS"]

#: why a run ended
ENDINGS = ("captured", "t_max", "max_events", "sliding", "escaped", "undefined")

# Dormand-Prince 5(4) tableau
_DP_C = np.array([0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0])
_DP_A = [[], [1 / 5], [3 / 40, 9 / 40], [44 / 45, -56 / 15, 32 / 9],
         [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729],
         [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656]]
_DP_B5 = np.array([35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84])
_DP_B4 = np.array([5179 / 57600, 0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100])
_DP_B4_LAST = 1 / 40   # weight of the FSAL stage f(t+h, y5) in the 4th-order solution
# the 4th-order continuous extension (Shampine; as in scipy's RK45): y(t0 + th h) = y0 + h K^T P [th, th^2, th^3, th^4]
_DP_P = np.array([
    [1, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
    [0, 0, 0, 0],
    [0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799],
    [0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
    [0, 127303824393 / 49829197408, -318862633887 / 49829197408, 701980252875 / 199316789632],
    [0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
    [0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423]])


@dataclass
class Trajectory:
    """One recorded game: times and both spaces' coordinates at segment samples, and the event log.

    Arrays ``t, x, y, Px, Py, theta, Ex, Ey, u1, u2`` have one entry per recorded point;
    ``events`` is a list of ``(t, kind, x, y)`` with ``kind`` in ``{"switch", "speed", "captured", ...}``.
    """

    t: list = field(default_factory=list)
    x: list = field(default_factory=list)
    y: list = field(default_factory=list)
    Px: list = field(default_factory=list)
    Py: list = field(default_factory=list)
    theta: list = field(default_factory=list)
    Ex: list = field(default_factory=list)
    Ey: list = field(default_factory=list)
    u1: list = field(default_factory=list)
    u2: list = field(default_factory=list)
    events: list = field(default_factory=list)

    def arrays(self) -> dict[str, np.ndarray]:
        """The recorded points as NumPy arrays."""
        return {k: np.asarray(getattr(self, k)) for k in ("t", "x", "y", "Px", "Py", "theta", "Ex", "Ey", "u1", "u2")}


@dataclass(frozen=True)
class Play:
    """The outcome of a batch of games (arrays of shape ``(n,)``).

    ``capture_time`` is ``nan`` where the run did not end in capture; ``ended_by`` holds one of
    :data:`ENDINGS`; ``x_end, y_end`` the final reduced state; ``events`` the number of segments;
    ``integrated`` how many of them were integrated (feedback turning within the segment);
    ``max_drift`` the largest turn of the evader's feedback (radians) over the accepted closed-form
    segments; ``trajectories`` one :class:`Trajectory` per game when recorded; ``slide_time`` the time each game
    spent sliding along the y-axis (the US) on the simulator's on-axis path.
    """

    capture_time: np.ndarray
    ended_by: np.ndarray
    t_end: np.ndarray
    x_end: np.ndarray
    y_end: np.ndarray
    events: np.ndarray
    integrated: np.ndarray
    max_drift: np.ndarray
    trajectories: list | None = None
    slide_time: np.ndarray | None = None

    @property
    def captured(self) -> np.ndarray:
        """Runs that ended in capture."""
        return self.ended_by == "captured"


def _frame(th):
    """``(e_x, e_y)`` of the robot frame at heading ``th``: ``e_y = (cos, sin)``, ``e_x = (sin, -cos)``."""
    c, s = np.cos(th), np.sin(th)
    return (s, -c), (c, s)


def _reduced(Px, Py, th, Ex, Ey):
    (exx, exy), (eyx, eyy) = _frame(th)
    rx, ry = Ex - Px, Ey - Py
    return rx * exx + ry * exy, rx * eyx + ry * eyy


def _pose(P0x, P0y, th0, nu, om, tau):
    """The pursuer's pose after ``tau`` at constant ``(nu, omega)``: the exact arc (chord form, stable as omega -> 0)."""
    th = th0 + om * tau
    chord = nu * tau * np.sinc(om * tau / (2 * math.pi))
    mid = th0 + 0.5 * om * tau
    return P0x + chord * np.cos(mid), P0y + chord * np.sin(mid), th


#: points per evaluation below which the bisection evaluates several levels at once (see :meth:`_Segment._bisect`)
_SPECULATE, _SPECULATE_WATCHED = 128, 16
#: halvings evaluated ahead on each chain of repeated outcomes, for bisections of at most this many games
_CHAIN, _CHAIN_GAMES = 48, 4


class _Roster:
    """The distinct objects playing one role (pursuers, evaders or schedules) over the games of a batch.

    A call is made once per distinct object on the points of its games, so games that share an object
    (the same evader against two pursuers, say) are evaluated together.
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


class _Players:
    """Who plays each game of a batch: the pursuers, evaders and speed schedules of its matches (by game index)."""

    def __init__(self, matches, sizes):
        gid = np.repeat(np.arange(len(matches)), sizes)
        self.local = np.arange(gid.size) - np.repeat(np.cumsum([0] + list(sizes[:-1])), sizes)   # index within the match
        self.pursuers = _Roster([m.pursuer for m in matches], gid)
        self.evaders = _Roster([m.evader for m in matches], gid)
        self.schedules = _Roster([m.speed_schedule for m in matches], gid)
        self.piecewise_constant = np.array([bool(s.piecewise_constant) for s in self.schedules.objs])[self.schedules.of]

    # every call below takes the games (batch indices) of its points, an array of the points' shape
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

    def heading(self, games, x, y, th, t, v):
        """The evaders' world directions."""
        return self.evaders.call(games, lambda e, g, *a: e.heading(*a, games=g), (self.local[games], x, y, th, t, v),
                                 (float, float))

    def branch(self, games, x, y, t, v):
        """The evaders' feedback branches."""
        return self.evaders.call(games, lambda e, g, *a: e.branch(*a, games=g), (self.local[games], x, y, t, v),
                                 (np.int64,))


@dataclass(frozen=True)
class Match:
    """One group of games of a batch: ``pursuer`` against ``evader`` from reduced states ``(x0, y0)``.

    ``schedule`` is the evader's speed schedule for these games (default ``evader.schedule``), so one
    evader object can run several schedules in one batch (:func:`simulate_matches`); ``t_max`` and
    ``max_events`` bound these games (default: the batch's bounds).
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


class _Batch:
    """The mutable state of a batch run (one entry per game)."""

    def __init__(self, params, players: _Players, x0, y0, t0):
        n = x0.size
        self.p, self.pl, self.n = params, players, n
        self.t = np.full(n, float(t0))
        self.Px, self.Py, self.th = np.zeros(n), np.zeros(n), np.full(n, math.pi / 2)
        self.Ex, self.Ey = x0.astype(float).copy(), y0.astype(float).copy()   # at theta = pi/2 the frames agree
        self.active = np.ones(n, bool)
        self.ended = np.full(n, "", dtype=object)
        self.capture = np.full(n, np.nan)
        self.events = np.zeros(n, np.int64)
        self.integrated = np.zeros(n, np.int64)
        self.max_drift = np.zeros(n)
        self.rk_mode = np.zeros(n, bool)
        self.mode_watch = np.zeros(n, bool)    # end segments where the evader's feedback changes branch
        self.h_rk = np.full(n, 0.05 * min(params.l, params.b) / params.Vp_max)
        self.rk_tries = np.zeros(n, np.int64)  # rejected steps so far of the step being chosen
        self.last_u = np.full((n, 2), np.nan)
        self.tiny_run = np.zeros(n, np.int64)
        self.axis = np.zeros(n, bool)          # sliding along the y-axis (the US) with the on-axis controls
        self.max_snap = np.zeros(n)
        self.slid = np.zeros(n)                # time spent sliding on the axis
        self._kept, self._kept_ok = None, None

    def reduced(self, idx=slice(None)):
        return _reduced(self.Px[idx], self.Py[idx], self.th[idx], self.Ex[idx], self.Ey[idx])

    # the evaders' headings evaluated ahead (at the end of a segment, for the start of the next), per game
    def keep_heading(self, games, inputs, wx, wy) -> None:
        """Remember ``heading(*inputs) = (wx, wy)`` for ``games`` (``inputs``: ``x, y, theta, t, speed``)."""
        if self._kept is None:
            self._kept = np.zeros((self.n, 7))
            self._kept_ok = np.zeros(self.n, bool)
        self._kept[games] = np.stack(list(inputs) + [wx, wy], axis=1)
        self._kept_ok[games] = True

    def heading(self, games, x, y, th, t, v):
        """The evaders' headings at these inputs: the kept ones where the inputs are the same to the bit, else evaluated."""
        if self._kept is None or not self._kept_ok[games].any():
            return self.pl.heading(games, x, y, th, t, v)
        inp = np.stack([x, y, th, t, v], axis=1)
        same = self._kept_ok[games] & np.all(self._kept[games, :5].view(np.int64) == inp.view(np.int64), axis=1)
        self._kept_ok[games] = False
        wx, wy = self._kept[games, 5].copy(), self._kept[games, 6].copy()
        miss = ~same
        if miss.any():
            wx[miss], wy[miss] = self.pl.heading(games[miss], x[miss], y[miss], th[miss], t[miss], v[miss])
        return wx, wy


def _heading_at(pl: _Players, games, Px, Py, th, Ex, Ey, t, on_axis=None, v=None):
    """The evaders' world directions at the given poses (``on_axis``: read ``x`` as 0; ``v``: the speeds at ``t``)."""
    x, y = _reduced(Px, Py, th, Ex, Ey)
    if on_axis is not None:
        x = np.where(on_axis, 0.0, x)
    return pl.heading(games, x, y, th, t, pl.speed(games, t) if v is None else v)


def simulate(params: GameParameters, pursuer: Pursuer, evader: Evader, x0, y0, *, schedule: SpeedSchedule | None = None,
             **kw) -> Play:
    """Play ``pursuer`` against ``evader`` from reduced states ``(x0, y0)`` (arrays, all games in lockstep).

    Parameters
    ----------
    params : GameParameters
        The game (``l``, ``b``, ``Vp_max``, ``Ve_max``).
    pursuer : Pursuer
        ``controls(x, y, t, speed) -> (u1, u2)`` (:class:`verify.paper.game.protocols.Pursuer`).
    evader : Evader
        ``schedule``, ``heading(x, y, theta, t, speed)`` and ``branch(x, y, t, speed)``
        (:class:`verify.paper.game.protocols.Evader`; a feedback or an open-loop evader).
    x0, y0 : array_like, shape ``(n,)`` (or scalars)
        Initial reduced states.
    schedule : SpeedSchedule, optional
        The evader's speed schedule (default ``evader.schedule``).
    **kw
        The bounds and tolerances of :func:`simulate_matches`.

    Returns
    -------
    Play
    """
    return _simulate(params, [Match(pursuer, evader, x0, y0, schedule)], roles=("pursuer", "evader"), **kw)[0]


def simulate_matches(params: GameParameters, matches, *, t0: float = 0.0, t_max: float = 60.0, max_events: int = 400,
                     r_max: float | None = None, record: bool = False, samples: int = 24, drift_tol: float = 1e-6,
                     rk_tol: float = 1e-12, slide_dt: float = 1e-9, slide_run: int = 8) -> list[Play]:
    """Play several :class:`Match` es in one batch: one :class:`Play` per match, as if each were simulated alone.

    All games run in lockstep; each strategy object is called once per round on the games it plays
    (so a shared evader or pursuer is evaluated on all its games together). Every game's result is
    the one :func:`simulate` gives for its match alone: the arithmetic is per game.

    Parameters
    ----------
    params : GameParameters
        The game.
    matches : sequence of Match
        The groups of games.
    t_max, max_events, r_max : float, int, float
        The bounds of a run (``t_max``, ``max_events``: unless a match sets its own; ``r_max`` defaults to
        ``100 (l + |q0|)`` with ``|q0|`` the largest start of the match).
    record : bool
        Keep a :class:`Trajectory` per game (for figures; slower).
    samples : int
        Samples per segment for the event search (events are then bisected to ulps).
    drift_tol : float
        The largest turn (radians) of the evader's feedback accepted on a closed-form segment.
    rk_tol : float
        The local error bound of the integrated segments (absolute, on ``E``).
    slide_dt, slide_run : float, int
        ``slide_run`` consecutive segments shorter than ``slide_dt`` end the run as sliding.

    Returns
    -------
    list of Play
    """
    return _simulate(params, list(matches), t0=t0, t_max=t_max, max_events=max_events, r_max=r_max, record=record,
                     samples=samples, drift_tol=drift_tol, rk_tol=rk_tol, slide_dt=slide_dt, slide_run=slide_run)


def _simulate(params: GameParameters, matches: list, *, roles=None, t0: float = 0.0, t_max: float = 60.0,
              max_events: int = 400, r_max: float | None = None, record: bool = False, samples: int = 24,
              drift_tol: float = 1e-6, rk_tol: float = 1e-12, slide_dt: float = 1e-9, slide_run: int = 8) -> list[Play]:
    if not matches:
        raise ParameterError("matches: need at least one match")
    starts = []
    for i, m in enumerate(matches):
        if not isinstance(m, Match):
            raise TypeError(f"matches[{i}]: expected a Match, got {type(m).__name__}")
        pr, er = roles if roles else (f"matches[{i}].pursuer", f"matches[{i}].evader")
        require(m.pursuer, Pursuer, pr)
        require(m.evader, Evader, er)
        sched = require(m.speed_schedule, SpeedSchedule, f"{er}.schedule" if m.schedule is None else f"matches[{i}].schedule")
        x0, y0 = np.broadcast_arrays(np.atleast_1d(np.asarray(m.x0, float)), np.atleast_1d(np.asarray(m.y0, float)))
        x0, y0 = x0.ravel(), y0.ravel()
        if not (np.all(np.isfinite(x0)) and np.all(np.isfinite(y0))):
            raise ParameterError("x0, y0: initial states must be finite numbers")
        if sched.max_speed > params.Ve_max * (1 + 1e-12):
            raise ParameterError(f"evader schedule: its largest speed {sched.max_speed} exceeds Ve_max = {params.Ve_max}")
        starts.append((x0, y0))
    t_maxes = [float(t_max if m.t_max is None else m.t_max) for m in matches]
    max_evs = [int(max_events if m.max_events is None else m.max_events) for m in matches]
    if min(t_maxes) <= t0 or min(max_evs) < 1:
        raise ParameterError("t_max, max_events: need t_max > t0 and max_events >= 1")
    l, b, Vp = params.l, params.b, params.Vp_max
    sizes = [s[0].size for s in starts]
    t_max, max_events = np.repeat(t_maxes, sizes), np.repeat(max_evs, sizes)
    x0 = np.concatenate([s[0] for s in starts])
    y0 = np.concatenate([s[1] for s in starts])
    if r_max is None:
        r_max = np.repeat([100.0 * (l + float(np.max(np.hypot(*s)))) if s[0].size else np.inf for s in starts], sizes)
    else:
        r_max = np.full(x0.size, float(r_max))
    pl = _Players(matches, sizes)
    st = _Batch(params, pl, x0, y0, t0)
    trajs = [_Trajectory_start(st, i) for i in range(st.n)] if record else None
    dt_sample = 0.05 * min(l, b) / Vp
    H_cap = samples * dt_sample

    # already captured at the start
    x, y = st.reduced()
    cap0 = np.hypot(x, y) <= l
    st.capture[cap0], st.ended[cap0], st.active[cap0] = t0, "captured", False

    while st.active.any():
        idx = np.flatnonzero(st.active)
        t = st.t[idx]
        x, y = st.reduced(idx)
        ax = st.axis[idx]
        if ax.any():                                            # put the evader back on the heading line (rounding)
            ia = idx[ax]
            st.max_snap[ia] = np.maximum(st.max_snap[ia], np.abs(x[ax]))
            (_, _), (eyx, eyy) = _frame(st.th[ia])
            st.Ex[ia], st.Ey[ia] = st.Px[ia] + y[ax] * eyx, st.Py[ia] + y[ax] * eyy
            x = np.where(ax, 0.0, x)
        v_now = pl.speed(idx, t)
        u1, u2 = pl.controls(idx, x, y, t, v_now)
        bad = ~(np.isfinite(u1) & np.isfinite(u2))
        if bad.any():                                           # only inside the disc; defensive
            _finish(st, idx[bad], "undefined")
            keep = ~bad
            idx, t, x, y, v_now, u1, u2, ax = (a[keep] for a in (idx, t, x, y, v_now, u1, u2, ax))
            if idx.size == 0:
                continue
        nu, om = 0.5 * (u1 + u2), (u2 - u1) / (2 * b)
        # the evader's direction for the segment (world frame)
        xh, yh = st.reduced(idx)
        wx, wy = st.heading(idx, np.where(ax, 0.0, xh), yh, st.th[idx], t, v_now)
        undefined = ~(np.isfinite(wx) & np.isfinite(wy))
        if undefined.any():
            _finish(st, idx[undefined], "undefined")
            keep = ~undefined
            idx, t, x, y, v_now, u1, u2, nu, om, wx, wy, ax = (a[keep] for a in (idx, t, x, y, v_now, u1, u2, nu, om, wx,
                                                                                 wy, ax))
            if idx.size == 0:
                continue
        ax = st.axis[idx]
        if ax.any():                                            # leave the axis where its controls no longer keep the state there
            (exx, exy), _ = _frame(st.th[idx])
            off = ax & ((u1 != u2) | (np.abs(wx * exx + wy * exy) > 1e-12))
            st.axis[idx[off]] = False
        H = np.minimum(np.minimum(t_max[idx] - t, pl.next_change(idx, t) - t), H_cap)
        rk = st.rk_mode[idx]
        seg = _Segment(st, idx, t, u1, u2, nu, om, wx, wy, rk, st.mode_watch[idx] & ~rk, v_now, ax)
        if rk.any():
            jr = np.flatnonzero(rk)
            h_rk, waiting = seg.prepare_rk(jr, rk_tol, defer=idx.size > 1)
            H[jr] = np.minimum(H[jr], h_rk)
            if waiting.any():                                   # rejected steps: retried from the same start next round
                w = jr[waiting]
                xw, yw = st.reduced(idx[w])                     # (the next round starts with the same heading)
                st.keep_heading(idx[w], (xw, yw, st.th[idx[w]], t[w], v_now[w]), wx[w], wy[w])
                keep = np.ones(idx.size, bool)
                keep[w] = False
                seg.restrict(keep)
                idx, t, u1, u2, v_now, wx, wy, rk, H = (a[keep] for a in (idx, t, u1, u2, v_now, wx, wy, rk, H))
                if idx.size == 0:
                    continue
        # capture in closed form where the relative motion is linear (straight line or rotation in place at a
        # constant evader speed): a grazing pass through the disc between two samples cannot be missed
        tau_cap = seg.capture_in_closed_form()
        cap_first = tau_cap <= H
        H = np.where(cap_first, tau_cap, H)
        tau_end, hit = seg.search(H, samples)
        cap_hit = cap_first & ~hit                            # no control change before the analytic capture
        hit = hit | cap_first
        # where the games arrive (unless a segment is redone)
        end = seg.path(np.arange(idx.size), tau_end)
        # the evader's direction must not have turned on a closed-form segment (checked just before the end)
        cf = np.flatnonzero(~rk)
        if cf.size:
            probe = np.maximum(tau_end[cf] * (1 - 1e-9) - 1e-12, 0.0)
            Px, Py, th, Ex, Ey = seg.path(cf, probe)
            xp, yp = _reduced(Px, Py, th, Ex, Ey)
            xp, gp, tp = np.where(seg.axis[cf], 0.0, xp), idx[cf], t[cf] + probe
            vp = pl.speed(gp, tp)
            if idx.size <= _SPECULATE:
                # few games, so a call costs more than its points: the headings the next round starts from (at the
                # end states) are evaluated in the same call and kept (used where the next round's input is the same)
                je = np.flatnonzero(~seg.axis)
                xe, ye = _reduced(*(a[je] for a in end))
                ge, te = idx[je], t[je] + tau_end[je]
                ve = pl.speed(ge, te)
                hx, hy = pl.heading(np.concatenate([gp, ge]), np.concatenate([xp, xe]), np.concatenate([yp, ye]),
                                    np.concatenate([th, end[2][je]]), np.concatenate([tp, te]), np.concatenate([vp, ve]))
                fx, fy = hx[:cf.size], hy[:cf.size]
                st.keep_heading(ge, (xe, ye, end[2][je], te, ve), hx[cf.size:], hy[cf.size:])
            else:
                fx, fy = pl.heading(gp, xp, yp, th, tp, vp)
            drift = np.arccos(np.clip(fx * wx[cf] + fy * wy[cf], -1.0, 1.0))
            drift = np.where(np.isfinite(drift) & ~((fx == wx[cf]) & (fy == wy[cf])), drift, 0.0)
            redo = drift > drift_tol
            st.max_drift[idx[cf[~redo]]] = np.maximum(st.max_drift[idx[cf[~redo]]], drift[~redo])
            if redo.any():                                   # first watch the feedback's branch, then integrate
                g = idx[cf[redo]]
                st.rk_mode[g] = st.mode_watch[g]
                st.mode_watch[g] = True
                keep = np.ones(idx.size, bool)
                keep[cf[redo]] = False
                seg.restrict(keep)
                idx, t, tau_end, hit, cap_hit = idx[keep], t[keep], tau_end[keep], hit[keep], cap_hit[keep]
                u1, u2 = u1[keep], u2[keep]
                end = tuple(a[keep] for a in end)
                if idx.size == 0:
                    continue
        # advance
        Px, Py, th, Ex, Ey = end
        if record:
            seg.record(trajs, tau_end, samples)
        st.Px[idx], st.Py[idx], st.th[idx], st.Ex[idx], st.Ey[idx] = Px, Py, th, Ex, Ey
        st.t[idx] = t + tau_end
        st.events[idx] += 1
        st.integrated[idx] += seg.rk.astype(np.int64)
        st.slid[idx] += np.where(seg.axis, tau_end, 0.0)
        xr, yr = _reduced(Px, Py, th, Ex, Ey)
        r = np.hypot(xr, yr)
        lost = ~np.isfinite(r)                                   # the feedback was undefined on the way
        _finish(st, idx[lost], "undefined", trajs)
        captured = ((hit & (r <= l)) | cap_hit) & ~lost
        st.capture[idx[captured]] = st.t[idx[captured]]
        _finish(st, idx[captured], "captured", trajs)
        # control changed: leave integration mode, watch for chattering
        switched = hit & ~captured
        st.rk_mode[idx[switched]] = False
        st.mode_watch[idx[switched]] = False
        uu = np.stack([u1, u2], axis=1)
        tiny = switched & (tau_end < slide_dt)
        alternating = np.all(st.last_u[idx] != uu, axis=1) | np.any(np.isnan(st.last_u[idx]), axis=1)
        st.tiny_run[idx] = np.where(tiny & alternating, st.tiny_run[idx] + 1, 0)
        st.last_u[idx] = uu
        # arriving on the y-axis: if the pursuer goes straight there and the evader runs along the axis,
        # the state slides along it (the US): follow it with the on-axis controls instead of chattering
        near_axis = switched & (np.abs(xr) <= 1e-12 * (1 + np.abs(yr))) & ~st.axis[idx]
        if near_axis.any():
            ja = np.flatnonzero(near_axis)
            g = idx[ja]
            tj = st.t[g]
            zero = np.zeros(ja.size)
            vj = pl.speed(g, tj)
            a1, a2 = pl.controls(g, zero, yr[ja], tj, vj)
            straight = np.isfinite(a1) & (a1 == a2)
            hx, hy = pl.heading(g, zero, yr[ja], st.th[g], tj, vj)
            (exx, exy), _ = _frame(st.th[g])
            along = np.abs(hx * exx + hy * exy) <= 1e-12        # the evader's reduced-frame x-velocity vanishes
            st.axis[g[straight & along]] = True
        if record:
            for j in np.flatnonzero(switched):
                trajs[idx[j]].events.append((float(st.t[idx[j]]), "switch", float(xr[j]), float(yr[j])))
        live = ~captured
        _finish(st, idx[live & (st.tiny_run[idx] >= slide_run)], "sliding", trajs)
        _finish(st, idx[live & (st.t[idx] >= t_max[idx])], "t_max", trajs)
        _finish(st, idx[live & (st.events[idx] >= max_events[idx])], "max_events", trajs)
        _finish(st, idx[live & (r > r_max[idx])], "escaped", trajs)
    xe, ye = st.reduced()
    ended = st.ended.astype(str)
    out, lo = [], 0
    for n in sizes:
        sl = slice(lo, lo + n)
        out.append(Play(st.capture[sl].copy(), ended[sl].copy(), st.t[sl].copy(), xe[sl].copy(), ye[sl].copy(),
                        st.events[sl].copy(), st.integrated[sl].copy(), st.max_drift[sl].copy(),
                        trajs[sl] if record else None, st.slid[sl].copy()))
        lo += n
    return out


def _finish(st: _Batch, which, why: str, trajs=None) -> None:
    which = np.asarray(which, dtype=np.int64)
    if which.size == 0:
        return
    which = which[st.active[which]]
    st.active[which] = False
    st.ended[which] = why
    if trajs is not None:
        for i in which:
            x, y = _reduced(st.Px[i], st.Py[i], st.th[i], st.Ex[i], st.Ey[i])
            trajs[i].events.append((float(st.t[i]), why, float(x), float(y)))


def _Trajectory_start(st: _Batch, i: int) -> Trajectory:
    tr = Trajectory()
    x, y = _reduced(st.Px[i], st.Py[i], st.th[i], st.Ex[i], st.Ey[i])
    for k, v in (("t", st.t[i]), ("x", x), ("y", y), ("Px", st.Px[i]), ("Py", st.Py[i]), ("theta", st.th[i]),
                 ("Ex", st.Ex[i]), ("Ey", st.Ey[i]), ("u1", np.nan), ("u2", np.nan)):
        getattr(tr, k).append(float(v))
    return tr


class _Segment:
    """The closed-form (or one-RK-step) paths of the active games over one segment."""

    def __init__(self, st: _Batch, idx, t, u1, u2, nu, om, wx, wy, rk, watch, v0, read_on_axis):
        self.st, self.idx, self.t, self.u1, self.u2, self.v0 = st, idx, t, u1, u2, v0
        self.read_on_axis = read_on_axis.copy()    # the start heading (wx, wy) was read with x = 0
        self.nu, self.om, self.wx, self.wy, self.rk = nu, om, wx, wy, rk.copy()
        self.axis = st.axis[idx].copy()
        self.P0x, self.P0y, self.th0 = st.Px[idx].copy(), st.Py[idx].copy(), st.th[idx].copy()
        self.E0x, self.E0y = st.Ex[idx].copy(), st.Ey[idx].copy()
        self.watch = watch
        self.mode0 = None
        if watch.any():
            x, y = _reduced(self.P0x[watch], self.P0y[watch], self.th0[watch], self.E0x[watch], self.E0y[watch])
            self.mode0 = np.zeros(idx.size, np.int64)
            g, tw = idx[watch], t[watch]
            self.mode0[watch] = st.pl.branch(g, x, y, tw, st.pl.speed(g, tw))
        self.K = np.zeros((idx.size, 7, 2))   # the accepted RK stages of integrated games
        self.h = np.ones(idx.size)            # and their step sizes

    def restrict(self, keep) -> None:
        for k in ("idx", "t", "u1", "u2", "v0", "nu", "om", "wx", "wy", "rk", "axis", "read_on_axis", "watch", "P0x", "P0y",
                  "th0", "E0x", "E0y", "K", "h"):
            setattr(self, k, getattr(self, k)[keep])
        if self.mode0 is not None:
            self.mode0 = self.mode0[keep]

    # ----- paths --------------------------------------------------------------------------------------
    def path(self, j, tau):
        """World poses ``(Px, Py, theta, Ex, Ey)`` of games ``j`` (local indices) after ``tau`` (shape ``(m,)`` or ``(m, K)``)."""
        j = np.asarray(j)
        tau = np.asarray(tau, float)
        col = (lambda a: a[j][:, None]) if tau.ndim == 2 else (lambda a: a[j])
        Px, Py, th = _pose(col(self.P0x), col(self.P0y), col(self.th0), col(self.nu), col(self.om), tau)
        Ex = np.empty_like(tau)
        Ey = np.empty_like(tau)
        rk = self.rk[j]
        cf = ~rk
        if cf.any():
            games = np.broadcast_to(col(self.idx), tau.shape)[cf]
            D = self.st.pl.distance(games, col(self.t)[cf], tau[cf])
            Ex[cf] = col(self.E0x)[cf] + D * col(self.wx)[cf]
            Ey[cf] = col(self.E0y)[cf] + D * col(self.wy)[cf]
        if rk.any():                                             # the accepted step's continuous extension
            jr = j[rk]
            th_ = tau[rk] / (self.h[jr][:, None] if tau.ndim == 2 else self.h[jr])
            pw = np.stack([th_, th_ ** 2, th_ ** 3, th_ ** 4], axis=-1)         # (..., 4)
            Q = np.einsum("mkd,kp->mdp", self.K[jr], _DP_P)                   # (m, 2, 4)
            if tau.ndim == 2:
                inc = np.einsum("mdp,mKp->mKd", Q, pw) * self.h[jr][:, None, None]
                Ex[rk] = self.E0x[jr][:, None] + inc[..., 0]
                Ey[rk] = self.E0y[jr][:, None] + inc[..., 1]
            else:
                inc = np.einsum("mdp,mp->md", Q, pw) * self.h[jr][:, None]
                Ex[rk] = self.E0x[jr] + inc[:, 0]
                Ey[rk] = self.E0y[jr] + inc[:, 1]
        return Px, Py, th, Ex, Ey

    def _rhs(self, j, t, Ex, Ey):
        """``E' = Ve(t) w(E, t)``: the feedback evader's world velocity with the pursuer's pose in closed form."""
        tt = t - (self.t[j][:, None] if t.ndim == 2 else self.t[j])
        col = (lambda a: a[j][:, None]) if t.ndim == 2 else (lambda a: a[j])
        Px, Py, th = _pose(col(self.P0x), col(self.P0y), col(self.th0), col(self.nu), col(self.om), tt)
        games = np.broadcast_to(col(self.idx), np.shape(t))
        v = self.st.pl.speed(games, t)
        fin = np.isfinite(Ex) & np.isfinite(Ey) & np.isfinite(Px) & np.isfinite(Py) & np.isfinite(th)
        if fin.all():
            wx, wy = _heading_at(self.st.pl, games, Px, Py, th, Ex, Ey, t, v=v)
        else:   # a stage after an undefined heading (nan): no feedback there, and the step is rejected
            wx, wy = np.full(fin.shape, np.nan), np.full(fin.shape, np.nan)
            if fin.any():
                pick = lambda a: np.broadcast_to(a, fin.shape)[fin]   # noqa: E731
                wx[fin], wy[fin] = _heading_at(self.st.pl, pick(games), pick(Px), pick(Py), pick(th), pick(Ex),
                                               pick(Ey), pick(t), v=pick(v))
        # a trial stage inside the disc (past capture) has no feedback; the capture event ends the path first
        inside = np.hypot(Ex - Px, Ey - Py) <= self.st.p.l
        wx = np.where(inside, 0.0, wx)
        wy = np.where(inside, 0.0, wy)
        return v * wx, v * wy

    def _first_stage(self, j, h, t0, x0, y0):
        """The first stage ``f(t0, E0)`` of a step: the segment's start heading times the start speed (the same
        evaluation), evaluated afresh only where that heading was read on the axis or ``h`` is not finite."""
        fresh = self.read_on_axis[j] | ~np.isfinite(h)
        # as in _rhs: no feedback inside the disc
        inside = np.hypot(self.E0x[j] - self.P0x[j], self.E0y[j] - self.P0y[j]) <= self.st.p.l
        v = self.v0[j]
        fx, fy = v * np.where(inside, 0.0, self.wx[j]), v * np.where(inside, 0.0, self.wy[j])
        if fresh.any():
            fx[fresh], fy[fresh] = self._rhs(j[fresh], t0[fresh] + _DP_C[0] * h[fresh], x0[fresh], y0[fresh])
        return fx, fy

    def _rk_step(self, j, h):
        """One Dormand-Prince step of size ``h`` from the segment start: ``(Ex, Ey, error)``."""
        two = h.ndim == 2
        col = (lambda a: a[j][:, None]) if two else (lambda a: a[j])
        t0, x0, y0 = col(self.t), col(self.E0x), col(self.E0y)
        t0 = np.broadcast_to(t0, h.shape)
        x0, y0 = np.broadcast_to(x0, h.shape), np.broadcast_to(y0, h.shape)
        kx, ky = [], []
        for s in range(6):
            xs = x0 + h * sum(a * kx[m] for m, a in enumerate(_DP_A[s])) if s else x0
            ys = y0 + h * sum(a * ky[m] for m, a in enumerate(_DP_A[s])) if s else y0
            fx, fy = self._rhs(j, t0 + _DP_C[s] * h, xs, ys) if s or two else self._first_stage(j, h, t0, x0, y0)
            kx.append(fx)
            ky.append(fy)
        x5 = x0 + h * sum(c * k for c, k in zip(_DP_B5, kx))
        y5 = y0 + h * sum(c * k for c, k in zip(_DP_B5, ky))
        fx, fy = self._rhs(j, t0 + h, x5, y5)
        ex = h * (sum((c5 - c4) * k for c5, c4, k in zip(_DP_B5, _DP_B4, kx)) - _DP_B4_LAST * fx)
        ey = h * (sum((c5 - c4) * k for c5, c4, k in zip(_DP_B5, _DP_B4, ky)) - _DP_B4_LAST * fy)
        K = np.stack([np.stack(kx + [fx], axis=-1), np.stack(ky + [fy], axis=-1)], axis=-1)   # (m, 7, 2)
        return x5, y5, np.hypot(ex, ey), K

    def prepare_rk(self, jr, tol: float, defer: bool = False):
        """Choose accepted step sizes (error below ``tol``) for the integrated games: ``(h, waiting)``.

        A rejected step is retried with a smaller one, at most 60 times in all (then the last is taken).
        ``defer``: a game whose step is rejected waits (``waiting``) and retries from the same start in the
        next round, with the other games' evaluations, instead of holding this round up (the same steps).
        """
        st = self.st
        g = self.idx[jr]
        h, tries = st.h_rk[g].copy(), st.rk_tries[g].copy()
        err, K = np.empty(jr.size), np.empty((jr.size, 7, 2))
        waiting = np.zeros(jr.size, bool)
        todo = np.arange(jr.size)                                # only rejected steps are retried
        while todo.size:
            _, _, e, k = self._rk_step(jr[todo], h[todo])
            err[todo], K[todo] = e, k
            tries[todo] += 1
            bad = ~(e <= tol)                                    # nan (undefined feedback) is rejected too
            todo = todo[bad]
            with np.errstate(invalid="ignore"):
                h[todo] *= np.where(np.isnan(e[bad]), 0.1, np.clip(0.9 * (tol / e[bad]) ** 0.2, 0.1, 0.5))
            todo = todo[tries[todo] < 60]
            if defer:                                            # (a game sliding on the axis retries at once)
                later = ~self.axis[jr[todo]]
                waiting[todo[later]] = True
                todo = todo[~later]
        acc = ~waiting
        with np.errstate(divide="ignore"):
            grow = np.clip(0.9 * (tol / np.maximum(err[acc], 1e-300)) ** 0.2, 1.0, 4.0)
        st.h_rk[g[acc]] = h[acc] * grow
        st.rk_tries[g[acc]] = 0
        st.h_rk[g[waiting]], st.rk_tries[g[waiting]] = h[waiting], tries[waiting]
        self.h[jr[acc]] = h[acc]
        self.K[jr[acc]] = K[acc]
        return h, waiting

    def capture_in_closed_form(self) -> np.ndarray:
        """First root of ``|E - P| = l`` along segments with linear relative motion (``inf``: none or not linear).

        Linear: a straight line or a rotation in place, the evader at a constant speed over the segment."""
        out = np.full(self.idx.size, np.inf)
        lin = (~self.rk) & ((self.nu == 0) | (self.om == 0)) & self.st.pl.piecewise_constant[self.idx]
        if not lin.any():
            return out
        j = np.flatnonzero(lin)
        v = self.st.pl.speed(self.idx[j], self.t[j])
        hx, hy = np.cos(self.th0[j]), np.sin(self.th0[j])
        vx = v * self.wx[j] - self.nu[j] * hx
        vy = v * self.wy[j] - self.nu[j] * hy
        rx, ry = self.E0x[j] - self.P0x[j], self.E0y[j] - self.P0y[j]
        A, B, C = vx * vx + vy * vy, 2 * (rx * vx + ry * vy), rx * rx + ry * ry - self.st.p.l ** 2
        disc = B * B - 4 * A * C
        with np.errstate(invalid="ignore", divide="ignore"):
            root = (2 * C) / (-B + np.sqrt(disc))              # the smaller root, without cancellation
        ok = (A > 0) & (B < 0) & (disc >= 0) & (C > 0)
        out[j] = np.where(ok, root, np.inf)
        return out

    # ----- the event search ----------------------------------------------------------------------
    def _ok(self, j, tau):
        """Same pursuer control and outside the disc at ``tau`` (games ``j``; ``tau`` shape ``(m,)`` or ``(m, K)``).

        For games watching the evader's branch, also the same branch as at the segment start; the
        branch (the costly test) is evaluated only where the pursuer's test passed and, along samples,
        before its first failure (the first failure is all the search uses).
        """
        st, pl = self.st, self.st.pl
        two = tau.ndim == 2
        Px, Py, th, Ex, Ey = self.path(j, tau)
        x, y = _reduced(Px, Py, th, Ex, Ey)
        ax = self.axis[j][:, None] if two else self.axis[j]
        x = np.where(ax, 0.0, x)
        tt = (self.t[j][:, None] + tau) if two else self.t[j] + tau
        games = np.broadcast_to(self.idx[j][:, None], tau.shape) if two else self.idx[j]
        v = pl.speed(games, tt)
        u1, u2 = pl.controls(games.ravel(), x.ravel(), y.ravel(), tt.ravel(), v.ravel())
        u1, u2 = u1.reshape(tau.shape), u2.reshape(tau.shape)
        c1 = self.u1[j][:, None] if two else self.u1[j]
        c2 = self.u2[j][:, None] if two else self.u2[j]
        ok = (u1 == c1) & (u2 == c2) & (np.hypot(x, y) > st.p.l)
        w = self.watch[j]
        if w.any():                                              # the evader's feedback keeps its branch
            okw = ok[w]
            need = np.logical_and.accumulate(okw, axis=1) if two else okw
            if need.any():
                m0 = np.broadcast_to(self.mode0[j][w][:, None], okw.shape) if two else self.mode0[j][w]
                gw, xw, yw, tw, vw = (a[w][need] for a in (games, x, y, tt, v))
                okw[need] = pl.branch(gw, xw, yw, tw, vw) == m0[need]
                ok[w] = okw
        return ok

    def search(self, H, K: int):
        """The first event in ``(0, H]`` for every game: ``(tau_end, hit)`` (``hit``: an event ended it)."""
        m = self.idx.size
        frac = np.arange(1, K + 1) / K
        taus = H[:, None] * frac[None, :]
        ok = self._ok(np.arange(m), taus)
        first_bad = np.where(ok.all(axis=1), K, np.argmin(ok, axis=1))
        hit = first_bad < K
        tau_end = H.copy()
        j = np.flatnonzero(hit)
        if j.size:
            k = first_bad[j]
            lo = np.where(k > 0, taus[j, np.maximum(k - 1, 0)], 0.0)
            hi = taus[j, k]
            tau_end[j] = self._bisect(j, lo, hi)
        return tau_end, hit

    def _bisect(self, j, lo, hi, iters: int = 80):
        """Bisect ``[lo, hi]`` (``ok`` at ``lo``, not at ``hi``) of games ``j`` to four ulps of ``t``; returns ``hi``.

        Each game takes at most ``iters`` halvings, each ``mid = (lo + hi) / 2``. The halvings are
        evaluated several at a time, in one call: all ``2^d - 1`` midpoints the next ``d`` halvings can
        take, and for few games, first, the two chains where every outcome repeats (the event at the
        bracket's end, as at a speed jump, or near its start); the walk then follows the outcomes. The
        same midpoints and outcomes as one halving per call, so the same result, with fewer calls where a
        call costs more than its points (few games).
        """
        if j.size <= _CHAIN_GAMES and not self.watch[j].any():
            return self._bisect_few(j, lo, hi, iters)
        lo, hi = lo.copy(), hi.copy()
        t = self.t[j]
        used = np.zeros(j.size, np.int64)

        def done(a, b, tt):
            return (b - a) <= 4 * np.spacing(np.maximum(tt + b, 1.0))
        live = np.arange(j.size)
        while True:
            live = live[~done(lo[live], hi[live], t[live]) & (used[live] < iters)]
            if not live.size:
                return hi
            n = live.size
            budget = _SPECULATE_WATCHED if self.watch[j[live]].any() else _SPECULATE
            d = int(max(1, min(np.floor(np.log2(budget / n + 1.0)), iters - used[live].min())))
            # the tree of midpoints, level by level (heap order: the children of node i are 2i+1 (ok), 2i+2 (not ok))
            a, b = lo[live][:, None], hi[live][:, None]
            tl = t[live][:, None]
            mids, need = [], []
            for level in range(d):
                mids.append(0.5 * (a + b))
                need.append(~done(a, b, tl))
                if level + 1 < d:
                    mid = mids[-1]
                    a = np.stack([mid, a], axis=2).reshape(n, -1)
                    b = np.stack([b, mid], axis=2).reshape(n, -1)
            M, N = np.concatenate(mids, axis=1), np.concatenate(need, axis=1)
            res = np.zeros(M.shape, bool)
            rows, cols = np.nonzero(N)
            res[rows, cols] = self._ok(j[live][rows], M[rows, cols])
            node = np.zeros(n, np.int64)
            r = np.arange(n)
            for level in range(d):
                a, b = lo[live], hi[live]
                go = ~done(a, b, t[live]) & (used[live] < iters)
                flat = (1 << level) - 1 + node
                okm = res[r, flat]
                mid = M[r, flat]
                lo[live] = np.where(go & okm, mid, a)
                hi[live] = np.where(go & ~okm, mid, b)
                used[live] += go
                node = 2 * node + np.where(okm, 0, 1)

    def _bisect_few(self, j, lo, hi, iters: int):
        """:meth:`_bisect` for a few games, in scalar arithmetic (the same IEEE operations): the first call
        evaluates a 5-level tree and the two chains of repeated outcomes beyond it, later calls 7-level trees."""
        state = [[float(a), float(b), 0, float(tt)] for a, b, tt in zip(lo, hi, self.t[j])]   # lo, hi, halvings, t

        def done(a, b, tt):
            return (b - a) <= 4 * math.ulp(max(tt + b, 1.0))
        first = True
        while True:
            live = [g for g, (a, b, u, tt) in enumerate(state) if u < iters and not done(a, b, tt)]
            if not live:
                return np.array([s_[1] for s_ in state])
            d, chain = (5, _CHAIN) if first else (7, 0)
            first = False
            plans, games, taus = [], [], []
            for g in live:
                a0, b0, _, tt = state[g]
                pts, level = [], [(a0, b0)]
                for lev in range(d):                         # (a node the walk cannot reach costs one point)
                    nxt = []
                    for a, b in level:
                        m = 0.5 * (a + b)
                        pts.append(m)
                        if lev + 1 < d:
                            nxt += [(m, b), (a, m)]
                    if lev + 1 < d:
                        level = nxt
                (ra, rb), (la, lb) = level[0], level[-1]
                ra, lb = 0.5 * (ra + rb), 0.5 * (la + lb)          # past the all-ok and the all-not-ok leaves
                live_r = live_l = True
                for _ in range(chain):                       # each chain ends where its bracket is resolved
                    live_r = live_r and not done(ra, rb, tt)
                    live_l = live_l and not done(la, lb, tt)
                    m = 0.5 * (ra + rb)
                    pts.append(m if live_r else None)
                    ra = m
                    m = 0.5 * (la + lb)
                    pts.append(m if live_l else None)
                    lb = m
                plans.append(pts)
                for m in pts:
                    if m is not None:
                        games.append(j[g])
                        taus.append(m)
            res = iter(self._ok(np.asarray(games), np.asarray(taus)).tolist())
            for g, pts in zip(live, plans):
                outs = [None if m is None else next(res) for m in pts]
                a, b, u, tt = state[g]
                node = 0
                for lev in range(d):
                    if u >= iters or done(a, b, tt):
                        break
                    flat = (1 << lev) - 1 + node
                    if outs[flat]:
                        a = pts[flat]
                    else:
                        b = pts[flat]
                    u += 1
                    node = 2 * node + (0 if outs[flat] else 1)
                else:
                    side = 0 if node == 0 else 1 if node == (1 << d) - 1 else None
                    for k in range(chain if side is not None else 0):
                        if u >= iters or done(a, b, tt):
                            break
                        col = (1 << d) - 1 + 2 * k + side
                        ok_ = outs[col]
                        if ok_:
                            a = pts[col]
                        else:
                            b = pts[col]
                        u += 1
                        if ok_ != (side == 0):                  # the outcome changed: off the chain
                            break
                state[g] = [a, b, u, tt]

    def record(self, trajs, tau_end, K: int) -> None:
        """Append samples of the segment (and its end) to the games' trajectories."""
        frac = np.arange(1, K + 1) / K
        taus = tau_end[:, None] * frac[None, :]
        Px, Py, th, Ex, Ey = self.path(np.arange(self.idx.size), taus)
        x, y = _reduced(Px, Py, th, Ex, Ey)
        for a, i in enumerate(self.idx):
            tr = trajs[i]
            tr.t.extend((self.t[a] + taus[a]).tolist())
            for name, arr in (("x", x), ("y", y), ("Px", Px), ("Py", Py), ("theta", th), ("Ex", Ex), ("Ey", Ey)):
                getattr(tr, name).extend(arr[a].tolist())
            tr.u1.extend([float(self.u1[a])] * K)
            tr.u2.extend([float(self.u2[a])] * K)


def simulate_one(params: GameParameters, pursuer: Pursuer, evader: Evader, x0: float, y0: float, **kw):
    """One recorded game: ``(capture_time, ended_by, trajectory)`` (see :func:`simulate`)."""
    play = simulate(params, pursuer, evader, [x0], [y0], record=True, **kw)
    return float(play.capture_time[0]), str(play.ended_by[0]), play.trajectories[0]


_POOL_GAME: tuple | None = None   # (params, pursuer, evader, kwargs), inherited by forked workers


def _pool_chunk(bounds):
    params, pursuer, evader, X, Y, kw = _POOL_GAME
    lo, hi = bounds
    return simulate(params, pursuer, evader, X[lo:hi], Y[lo:hi], **kw)


def simulate_batch(params: GameParameters, pursuer, evader, x0, y0, jobs: int = 2, **kw) -> Play:
    """:func:`simulate` split over ``jobs`` forked processes (contiguous chunks; results in the input order)."""
    global _POOL_GAME
    import multiprocessing as mp
    from verify.core.procs import fork_pool
    X, Y = np.broadcast_arrays(np.atleast_1d(np.asarray(x0, float)), np.atleast_1d(np.asarray(y0, float)))
    X, Y = X.ravel(), Y.ravel()
    if jobs <= 1 or X.size < 2 * jobs or "fork" not in mp.get_all_start_methods():
        return simulate(params, pursuer, evader, X, Y, **kw)
    edges = np.linspace(0, X.size, jobs + 1).astype(int)
    _POOL_GAME = (params, pursuer, evader, X, Y, {k: v for k, v in kw.items() if k != "record"})
    try:
        with fork_pool(jobs) as pool:
            parts = list(pool.map(_pool_chunk, list(zip(edges[:-1], edges[1:]))))
    finally:
        _POOL_GAME = None
    cat = lambda name: np.concatenate([getattr(q, name) for q in parts])
    return Play(cat("capture_time"), cat("ended_by"), cat("t_end"), cat("x_end"), cat("y_end"), cat("events"),
                cat("integrated"), cat("max_drift"), None, cat("slide_time"))

"""The engine's event-driven mode: exact closed-loop play of the game (Sec. 5), capture times and trajectories.

The game is simulated in the realistic space (the pursuer's pose ``(P, theta)`` and the evader's
position ``E``), and the reduced state is read off as ``x = (E - P).e_x``, ``y = (E - P).e_y``
(Eq. (1)'s frame; ``theta = pi/2`` at ``t = 0`` so both spaces coincide at the start).

The players are the protocols of :mod:`verify.paper.game.protocols` (called through
:class:`~verify.paper.game.play.players.Players`): a pursuer's ``controls``, an evader's
``heading`` and ``branch``, a speed schedule. The simulator treats every evader alike: a feedback
evader (``Gamma_P(V)``) and an open-loop one (a straight line) differ only in what ``heading``
returns. :func:`simulate_matches` plays several pursuer/evader/schedule groups in one batch (each
strategy object is evaluated once per round on all its games); every game's result is the one it
has alone.

Between events the pursuer's wheel speeds are constant, so its motion is a circular arc in closed
form (a straight line or a rotation in place for the paper's controls; :func:`~verify.paper.game.play.motion.pose`,
shared with the sampled-data mode), and the evader runs on a straight line whose length is the schedule's integral
(closed form for every schedule here). The paths and the event search are :mod:`verify.paper.game.play.segment`.
Events are located on that closed-form path by bisection on the predicate "same pursuer control
and outside the capture disc" to a few ulps of ``t``; they are the pursuer's control changes
(region changes), capture, and the evader's speed jumps (segment ends). The bisection evaluates
several halvings per call where a call costs more than its points (:meth:`~verify.paper.game.play.segment.Segment._bisect`:
the same midpoints, so the same result).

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

import multiprocessing as mp
from dataclasses import dataclass, field

import numpy as np

from verify.core.procs import fork_pool
from verify.paper.params import GameParameters, ParameterError
from verify.paper.game.play.motion import frame, reduced, wheel_motion
from verify.paper.game.play.players import Match, Players
from verify.paper.game.play.segment import Batch, Segment, evaluate_ahead
from verify.paper.game.protocols import Evader, Pursuer, SpeedSchedule, require

__all__ = ["ENDINGS", "Play", "Trajectory", "simulate", "simulate_matches", "simulate_one", "simulate_batch"]

#: why a run ended
ENDINGS = ("captured", "t_max", "max_events", "sliding", "escaped", "undefined")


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
    """Play several :class:`~verify.paper.game.play.players.Match` es in one batch: one :class:`Play` per match, as if each were simulated alone.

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
    pl = Players(matches, sizes)
    st = Batch(params, pl, x0, y0, t0)
    trajs = [_trajectory_start(st, i) for i in range(st.n)] if record else None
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
            (_, _), (eyx, eyy) = frame(st.th[ia])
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
        nu, om = wheel_motion(u1, u2, b)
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
            (exx, exy), _ = frame(st.th[idx])
            off = ax & ((u1 != u2) | (np.abs(wx * exx + wy * exy) > 1e-12))
            st.axis[idx[off]] = False
        H = np.minimum(np.minimum(t_max[idx] - t, pl.next_change(idx, t) - t), H_cap)
        rk = st.rk_mode[idx]
        seg = Segment(st, idx, t, u1, u2, nu, om, wx, wy, rk, st.mode_watch[idx] & ~rk, v_now, ax)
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
            xp, yp = reduced(Px, Py, th, Ex, Ey)
            xp, gp, tp = np.where(seg.axis[cf], 0.0, xp), idx[cf], t[cf] + probe
            vp = pl.speed(gp, tp)
            if evaluate_ahead(idx.size):
                # few games, so a call costs more than its points: the headings the next round starts from (at the
                # end states) are evaluated in the same call and kept (used where the next round's input is the same)
                je = np.flatnonzero(~seg.axis)
                xe, ye = reduced(*(a[je] for a in end))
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
        xr, yr = reduced(Px, Py, th, Ex, Ey)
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
            (exx, exy), _ = frame(st.th[g])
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


def _finish(st: Batch, which, why: str, trajs=None) -> None:
    which = np.asarray(which, dtype=np.int64)
    if which.size == 0:
        return
    which = which[st.active[which]]
    st.active[which] = False
    st.ended[which] = why
    if trajs is not None:
        for i in which:
            x, y = reduced(st.Px[i], st.Py[i], st.th[i], st.Ex[i], st.Ey[i])
            trajs[i].events.append((float(st.t[i]), why, float(x), float(y)))


def _trajectory_start(st: Batch, i: int) -> Trajectory:
    tr = Trajectory()
    x, y = reduced(st.Px[i], st.Py[i], st.th[i], st.Ex[i], st.Ey[i])
    for k, v in (("t", st.t[i]), ("x", x), ("y", y), ("Px", st.Px[i]), ("Py", st.Py[i]), ("theta", st.th[i]),
                 ("Ex", st.Ex[i]), ("Ey", st.Ey[i]), ("u1", np.nan), ("u2", np.nan)):
        getattr(tr, k).append(float(v))
    return tr


def simulate_one(params: GameParameters, pursuer: Pursuer, evader: Evader, x0: float, y0: float, **kw):
    """One recorded game (see :func:`simulate`).

    Parameters
    ----------
    params : GameParameters
        The game.
    pursuer, evader : Pursuer, Evader
        The players.
    x0, y0 : float
        The start.
    **kw
        The bounds and tolerances of :func:`simulate_matches`.

    Returns
    -------
    tuple
        ``(capture_time, ended_by, trajectory)``.
    """
    play = simulate(params, pursuer, evader, [x0], [y0], record=True, **kw)
    return float(play.capture_time[0]), str(play.ended_by[0]), play.trajectories[0]


_POOL_GAME: tuple | None = None   # (params, pursuer, evader, kwargs), inherited by forked workers


def _pool_chunk(bounds):
    params, pursuer, evader, X, Y, kw = _POOL_GAME
    lo, hi = bounds
    return simulate(params, pursuer, evader, X[lo:hi], Y[lo:hi], **kw)


def simulate_batch(params: GameParameters, pursuer, evader, x0, y0, jobs: int = 2, **kw) -> Play:
    """:func:`simulate` split over ``jobs`` forked processes (contiguous chunks; results in the input order).

    Parameters
    ----------
    params : GameParameters
        The game.
    pursuer, evader : Pursuer, Evader
        The players.
    x0, y0 : array_like
        The starts.
    jobs : int
        Worker processes (``1``, or too few games, or no ``fork``: one process).
    **kw
        The bounds and tolerances of :func:`simulate_matches` (``record`` is dropped).

    Returns
    -------
    Play
    """
    global _POOL_GAME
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

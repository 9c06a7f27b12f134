"""Closed-loop play of the game, event-driven and exact (Sec. 5): capture times and trajectories.

The game is simulated in the realistic space (the pursuer's pose ``(P, theta)`` and the evader's
position ``E``), and the reduced state is read off as ``x = (E - P).e_x``, ``y = (E - P).e_y``
(Eq. (1)'s frame; ``theta = pi/2`` at ``t = 0`` so both spaces coincide at the start).

Between events the pursuer's wheel speeds are constant, so its motion is a circular arc in closed
form (a straight line or a rotation in place for the paper's controls), and the evader runs on a
straight line whose length is the schedule's integral (closed form for every schedule here).
Events are located on that closed-form path by bisection on the predicate "same pursuer control
and outside the capture disc" to a few ulps of ``t``; they are the pursuer's control changes
(region changes), capture, and the evader's speed jumps (segment ends).

A feedback evader (``Gamma_P(V)``) is held at its world direction during a segment, which is
exact where the feedback is constant along the motion (the evader's optimal motion is a straight
line in the realistic space on its own characteristics: ``adjoint``). The simulator checks this at
the end of every segment; where the feedback turns during the segment (for example the pursuer
rotating in ``P(Ve)``'s Region I, the mismatched play of Theorem 1), the segment is integrated
instead with an adaptive Dormand-Prince 5(4) step, one step per sub-segment, and the event search
runs on the step. ``Play.integrated`` counts those steps; ``Play.max_drift`` records how far the
feedback turned on the closed-form segments that were accepted.

Chattering: a run of tiny alternating segments (``slide_run`` segments each shorter than
``slide_dt``) is reported as ``ended_by = "sliding"`` with its location, never followed by
endlessly smaller steps. Every run is bounded in time (``t_max``), events (``max_events``) and
distance (``r_max``), and says which bound ended it.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..params import GameParameters, ParameterError

__all__ = ["Play", "Trajectory", "simulate", "simulate_one", "simulate_batch", "simulate_reference", "ENDINGS"]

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
    segments; ``trajectories`` one :class:`Trajectory` per game when recorded.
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


class _Batch:
    """The mutable state of a batch run (one entry per game)."""

    def __init__(self, params, pursuer, evader, x0, y0, t0):
        n = x0.size
        self.p, self.pursuer, self.evader, self.n = params, pursuer, evader, n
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
        self.last_u = np.full((n, 2), np.nan)
        self.tiny_run = np.zeros(n, np.int64)
        self.axis = np.zeros(n, bool)          # sliding along the y-axis (the US) with the on-axis controls
        self.max_snap = np.zeros(n)

    def reduced(self, idx=slice(None)):
        return _reduced(self.Px[idx], self.Py[idx], self.th[idx], self.Ex[idx], self.Ey[idx])


def _feedback_world(evader, Px, Py, th, Ex, Ey, t, on_axis=None):
    """The evader's feedback direction at the given poses, as a world unit vector (``on_axis``: read ``x`` as 0)."""
    x, y = _reduced(Px, Py, th, Ex, Ey)
    if on_axis is not None:
        x = np.where(on_axis, 0.0, x)
    sx, cy = evader.direction(x, y, t)
    (exx, exy), (eyx, eyy) = _frame(th)
    return sx * exx + cy * eyx, sx * exy + cy * eyy


def simulate(params: GameParameters, pursuer, evader, x0, y0, *, t0: float = 0.0, t_max: float = 60.0,
             max_events: int = 400, r_max: float | None = None, record: bool = False, samples: int = 24,
             drift_tol: float = 1e-6, rk_tol: float = 1e-12, slide_dt: float = 1e-9, slide_run: int = 8) -> Play:
    """Play ``pursuer`` against ``evader`` from reduced states ``(x0, y0)`` (arrays, all games in lockstep).

    Parameters
    ----------
    params : the game (``l``, ``b``, ``Vp_max``, ``Ve_max``).
    pursuer : an object with ``controls(x, y, t, speed) -> (u1, u2)`` (see :mod:`verify.game.strategies`).
    evader : an object with a ``schedule`` and either ``feedback = True`` and ``direction(x, y, t)``
        (reduced frame) or ``feedback = False`` and a ``world_direction``.
    x0, y0 : initial reduced states, shape ``(n,)`` (or scalars).
    t_max, max_events, r_max : the bounds of a run (``r_max`` defaults to ``100 (l + |q0|)``).
    record : keep a :class:`Trajectory` per game (for figures; slower).
    samples : samples per segment for the event search (events are then bisected to ulps).
    drift_tol : the largest turn (radians) of the evader's feedback accepted on a closed-form segment.
    rk_tol : the local error bound of the integrated segments (absolute, on ``E``).
    slide_dt, slide_run : ``slide_run`` consecutive segments shorter than ``slide_dt`` end the run as sliding.

    Returns
    -------
    Play
    """
    x0, y0 = np.broadcast_arrays(np.atleast_1d(np.asarray(x0, float)), np.atleast_1d(np.asarray(y0, float)))
    x0, y0 = x0.ravel(), y0.ravel()
    if not (np.all(np.isfinite(x0)) and np.all(np.isfinite(y0))):
        raise ParameterError("x0, y0: initial states must be finite numbers")
    sched = evader.schedule
    if sched.max_speed > params.Ve_max * (1 + 1e-12):
        raise ParameterError(f"evader schedule: its largest speed {sched.max_speed} exceeds Ve_max = {params.Ve_max}")
    if t_max <= t0 or max_events < 1:
        raise ParameterError("t_max, max_events: need t_max > t0 and max_events >= 1")
    l, b, Vp = params.l, params.b, params.Vp_max
    if r_max is None:
        r_max = 100.0 * (l + float(np.max(np.hypot(x0, y0))))
    st = _Batch(params, pursuer, evader, x0, y0, t0)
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
        v_now = evader.schedule(t)
        u1, u2 = pursuer.controls(x, y, t, v_now)
        bad = ~(np.isfinite(u1) & np.isfinite(u2))
        if bad.any():                                           # only inside the disc; defensive
            _finish(st, idx[bad], "undefined")
            keep = ~bad
            idx, t, x, y, v_now, u1, u2, ax = (a[keep] for a in (idx, t, x, y, v_now, u1, u2, ax))
            if idx.size == 0:
                continue
        nu, om = 0.5 * (u1 + u2), (u2 - u1) / (2 * b)
        # the evader's direction for the segment (world frame)
        if evader.feedback:
            wx, wy = _feedback_world(evader, st.Px[idx], st.Py[idx], st.th[idx], st.Ex[idx], st.Ey[idx], t, ax)
            undefined = ~(np.isfinite(wx) & np.isfinite(wy))
        else:
            d = evader.world_direction
            wx, wy = np.full(idx.size, d[0]), np.full(idx.size, d[1])
            undefined = np.zeros(idx.size, bool)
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
        H = np.minimum(np.minimum(float(t_max) - t, sched.next_change(t) - t), H_cap)
        rk = st.rk_mode[idx]
        seg = _Segment(st, idx, t, u1, u2, nu, om, wx, wy, rk, st.mode_watch[idx] & ~rk)
        if rk.any():
            jr = np.flatnonzero(rk)
            H[jr] = np.minimum(H[jr], seg.prepare_rk(jr, rk_tol))
        # capture in closed form where the relative motion is linear (straight line or rotation in place at a
        # constant evader speed): a grazing pass through the disc between two samples cannot be missed
        tau_cap = seg.capture_in_closed_form(sched.piecewise_constant)
        cap_first = tau_cap <= H
        H = np.where(cap_first, tau_cap, H)
        tau_end, hit = seg.search(H, samples)
        cap_hit = cap_first & ~hit                            # no control change before the analytic capture
        hit = hit | cap_first
        # the feedback must not have turned on a closed-form segment (checked just before the end)
        if evader.feedback:
            cf = np.flatnonzero(~rk)
            if cf.size:
                probe = np.maximum(tau_end[cf] * (1 - 1e-9) - 1e-12, 0.0)
                Px, Py, th, Ex, Ey = seg.path(cf, probe)
                fx, fy = _feedback_world(evader, Px, Py, th, Ex, Ey, t[cf] + probe, seg.axis[cf])
                drift = np.arccos(np.clip(fx * wx[cf] + fy * wy[cf], -1.0, 1.0))
                drift = np.where(np.isfinite(drift), drift, 0.0)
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
                    if idx.size == 0:
                        continue
        # advance
        Px, Py, th, Ex, Ey = seg.path(np.arange(idx.size), tau_end)
        if record:
            seg.record(trajs, tau_end, samples)
        st.Px[idx], st.Py[idx], st.th[idx], st.Ex[idx], st.Ey[idx] = Px, Py, th, Ex, Ey
        st.t[idx] = t + tau_end
        st.events[idx] += 1
        st.integrated[idx] += seg.rk.astype(np.int64)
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
            tj = st.t[idx[ja]]
            zero = np.zeros(ja.size)
            a1, a2 = pursuer.controls(zero, yr[ja], tj, evader.schedule(tj))
            straight = np.isfinite(a1) & (a1 == a2)
            if evader.feedback:
                sx, _ = evader.direction(zero, yr[ja], tj)
                along = np.abs(sx) <= 1e-12
            else:
                along = np.zeros(ja.size, bool)
            st.axis[idx[ja[straight & along]]] = True
        if record:
            for j in np.flatnonzero(switched):
                trajs[idx[j]].events.append((float(st.t[idx[j]]), "switch", float(xr[j]), float(yr[j])))
        live = ~captured
        _finish(st, idx[live & (st.tiny_run[idx] >= slide_run)], "sliding", trajs)
        _finish(st, idx[live & (st.t[idx] >= t_max)], "t_max", trajs)
        _finish(st, idx[live & (st.events[idx] >= max_events)], "max_events", trajs)
        _finish(st, idx[live & (r > r_max)], "escaped", trajs)
    xe, ye = st.reduced()
    return Play(st.capture, st.ended.astype(str), st.t.copy(), xe, ye, st.events, st.integrated, st.max_drift, trajs)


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

    def __init__(self, st: _Batch, idx, t, u1, u2, nu, om, wx, wy, rk, watch):
        self.st, self.idx, self.t, self.u1, self.u2 = st, idx, t, u1, u2
        self.nu, self.om, self.wx, self.wy, self.rk = nu, om, wx, wy, rk.copy()
        self.axis = st.axis[idx].copy()
        self.P0x, self.P0y, self.th0 = st.Px[idx].copy(), st.Py[idx].copy(), st.th[idx].copy()
        self.E0x, self.E0y = st.Ex[idx].copy(), st.Ey[idx].copy()
        self.watch = watch
        self.mode0 = None
        if watch.any():
            x, y = _reduced(self.P0x[watch], self.P0y[watch], self.th0[watch], self.E0x[watch], self.E0y[watch])
            self.mode0 = np.zeros(idx.size, np.int64)
            self.mode0[watch] = st.evader.mode(x, y, t[watch])
        self.K = np.zeros((idx.size, 7, 2))   # the accepted RK stages of integrated games
        self.h = np.ones(idx.size)            # and their step sizes

    def restrict(self, keep) -> None:
        for k in ("idx", "t", "u1", "u2", "nu", "om", "wx", "wy", "rk", "axis", "watch", "P0x", "P0y", "th0", "E0x", "E0y",
                  "K", "h"):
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
            D = self.st.evader.schedule.distance(col(self.t)[cf], tau[cf])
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
        wx, wy = _feedback_world(self.st.evader, Px, Py, th, Ex, Ey, t)
        v = self.st.evader.schedule(t)
        # a trial stage inside the disc (past capture) has no feedback; the capture event ends the path first
        inside = np.hypot(Ex - Px, Ey - Py) <= self.st.p.l
        wx = np.where(inside, 0.0, wx)
        wy = np.where(inside, 0.0, wy)
        return v * wx, v * wy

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
            fx, fy = self._rhs(j, t0 + _DP_C[s] * h, xs, ys)
            kx.append(fx)
            ky.append(fy)
        x5 = x0 + h * sum(c * k for c, k in zip(_DP_B5, kx))
        y5 = y0 + h * sum(c * k for c, k in zip(_DP_B5, ky))
        fx, fy = self._rhs(j, t0 + h, x5, y5)
        ex = h * (sum((c5 - c4) * k for c5, c4, k in zip(_DP_B5, _DP_B4, kx)) - _DP_B4_LAST * fx)
        ey = h * (sum((c5 - c4) * k for c5, c4, k in zip(_DP_B5, _DP_B4, ky)) - _DP_B4_LAST * fy)
        K = np.stack([np.stack(kx + [fx], axis=-1), np.stack(ky + [fy], axis=-1)], axis=-1)   # (m, 7, 2)
        return x5, y5, np.hypot(ex, ey), K

    def prepare_rk(self, jr, tol: float):
        """Choose accepted step sizes (error below ``tol``) for the integrated games; returns them."""
        st = self.st
        h = st.h_rk[self.idx[jr]].copy()
        for _ in range(60):
            _, _, err, K = self._rk_step(jr, h)
            bad = ~(err <= tol)                                  # nan (undefined feedback) is rejected too
            if not bad.any():
                break
            h[bad] *= np.clip(0.9 * (tol / err[bad]) ** 0.2, 0.1, 0.5)
        with np.errstate(divide="ignore"):
            grow = np.clip(0.9 * (tol / np.maximum(err, 1e-300)) ** 0.2, 1.0, 4.0)
        st.h_rk[self.idx[jr]] = h * grow
        self.h[jr] = h
        self.K[jr] = K
        return h

    def capture_in_closed_form(self, constant_speed: bool) -> np.ndarray:
        """First root of ``|E - P| = l`` along segments with linear relative motion (``inf``: none or not linear)."""
        out = np.full(self.idx.size, np.inf)
        lin = (~self.rk) & ((self.nu == 0) | (self.om == 0))
        if not constant_speed or not lin.any():
            return out
        j = np.flatnonzero(lin)
        v = self.st.evader.schedule(self.t[j])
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
        """Same pursuer control and outside the disc at ``tau`` (games ``j``; ``tau`` shape ``(m,)`` or ``(m, K)``)."""
        st = self.st
        Px, Py, th, Ex, Ey = self.path(j, tau)
        x, y = _reduced(Px, Py, th, Ex, Ey)
        ax = self.axis[j][:, None] if tau.ndim == 2 else self.axis[j]
        x = np.where(ax, 0.0, x)
        tt = (self.t[j][:, None] + tau) if tau.ndim == 2 else self.t[j] + tau
        v = st.evader.schedule(tt)
        u1, u2 = st.pursuer.controls(x.ravel(), y.ravel(), tt.ravel(), v.ravel())
        u1, u2 = u1.reshape(tau.shape), u2.reshape(tau.shape)
        c1 = self.u1[j][:, None] if tau.ndim == 2 else self.u1[j]
        c2 = self.u2[j][:, None] if tau.ndim == 2 else self.u2[j]
        ok = (u1 == c1) & (u2 == c2) & (np.hypot(x, y) > st.p.l)
        w = self.watch[j]
        if w.any():                                              # the evader's feedback keeps its branch
            m0 = self.mode0[j][w][:, None] if tau.ndim == 2 else self.mode0[j][w]
            ok[w] &= st.evader.mode(x[w], y[w], tt[w]) == m0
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
            for _ in range(80):
                gap = hi - lo
                done = gap <= 4 * np.spacing(np.maximum(self.t[j] + hi, 1.0))
                if done.all():
                    break
                mid = np.where(done, hi, 0.5 * (lo + hi))
                okm = self._ok(j, mid)
                lo = np.where(~done & okm, mid, lo)
                hi = np.where(~done & ~okm, mid, hi)
            tau_end[j] = hi
        return tau_end, hit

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


def simulate_one(params: GameParameters, pursuer, evader, x0: float, y0: float, **kw):
    """One recorded game: ``(capture_time, ended_by, trajectory)`` (see :func:`simulate`)."""
    play = simulate(params, pursuer, evader, [x0], [y0], record=True, **kw)
    return float(play.capture_time[0]), str(play.ended_by[0]), play.trajectories[0]


def simulate_reference(params: GameParameters, pursuer, evader, x0: float, y0: float, t_max: float = 60.0,
                       rtol: float = 1e-12, atol: float = 1e-13, max_events: int = 400) -> float:
    """The plain baseline: ``scipy.integrate.solve_ivp`` (DOP853) on Eq. (1) with events; the capture time.

    The reduced state and the heading are integrated (the heading turns a fixed-direction evader);
    each pursuer control is held until an event, located by SciPy's event search on an indicator of
    "the control changed" and on ``|x| - l``. Independent of :func:`simulate`'s closed forms.
    """
    from scipy.integrate import solve_ivp
    b, l = params.b, params.l
    z = np.array([x0, y0, math.pi / 2], float)
    t = 0.0
    for _ in range(max_events):
        if math.hypot(z[0], z[1]) <= l:
            return t
        v = float(evader.schedule(np.array(t)))
        a1, a2 = pursuer.controls(np.array([z[0]]), np.array([z[1]]), np.array([t]), np.array([v]))
        c = (float(a1[0]), float(a2[0]))
        nu, om = 0.5 * (c[0] + c[1]), (c[1] - c[0]) / (2 * b)
        t_next = min(t_max, float(evader.schedule.next_change(np.array(t))))

        def rhs(tt, zz, nu=nu, om=om):
            if math.hypot(zz[0], zz[1]) <= l:
                sx, cy = 0.0, 0.0
            elif evader.feedback:
                d = evader.direction(np.array([zz[0]]), np.array([zz[1]]), np.array([tt]))
                sx, cy = float(d[0][0]), float(d[1][0])
            else:
                w = evader.world_direction
                sx, cy = w[0] * math.sin(zz[2]) - w[1] * math.cos(zz[2]), w[0] * math.cos(zz[2]) + w[1] * math.sin(zz[2])
            vv = float(evader.schedule(np.array(tt)))
            return [om * zz[1] + vv * sx, -nu - om * zz[0] + vv * cy, om]

        def changed(tt, zz, c=c):
            u = pursuer.controls(np.array([zz[0]]), np.array([zz[1]]), np.array([tt]),
                                 np.array([float(evader.schedule(np.array(tt)))]))
            return 1.0 if (float(u[0][0]), float(u[1][0])) == c else -1.0

        def captured(tt, zz):
            return math.hypot(zz[0], zz[1]) - l

        changed.terminal = captured.terminal = True
        sol = solve_ivp(rhs, (t, t_next), z, method="DOP853", rtol=rtol, atol=atol, events=[changed, captured],
                        max_step=0.05 * min(l, b) / params.Vp_max)
        if sol.t_events[1].size:
            return float(sol.t_events[1][0])
        if sol.t_events[0].size:
            t, z = float(sol.t_events[0][0]), sol.y_events[0][0]
            z = z + 1e-13 * np.asarray(rhs(t, z))           # step off the boundary
        else:
            t, z = float(sol.t[-1]), sol.y[:, -1]
        if t >= t_max:
            break
    return math.nan


_POOL_GAME: tuple | None = None   # (params, pursuer, evader, kwargs), inherited by forked workers


def _pool_chunk(bounds):
    params, pursuer, evader, X, Y, kw = _POOL_GAME
    lo, hi = bounds
    return simulate(params, pursuer, evader, X[lo:hi], Y[lo:hi], **kw)


def simulate_batch(params: GameParameters, pursuer, evader, x0, y0, jobs: int = 2, **kw) -> Play:
    """:func:`simulate` split over ``jobs`` forked processes (contiguous chunks; results in the input order)."""
    global _POOL_GAME
    import multiprocessing as mp
    from .._procs import fork_pool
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
                cat("integrated"), cat("max_drift"), None)

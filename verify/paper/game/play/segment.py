"""The event-driven mode's state and segments: the batch, the closed-form paths, the integrated steps, the event search.

Between events the pursuer's wheel speeds are constant, so its motion is a circular arc in closed form
(:func:`~verify.paper.game.play.motion.pose`), and the evader runs on a straight line whose length is the schedule's
integral. A :class:`Segment` holds the active games' paths over one segment: the closed form, or, where the evader's
feedback turns within the segment, one adaptive Dormand-Prince 5(4) step with its continuous extension. Events are
located on the path by bisection on the predicate "same pursuer control and outside the capture disc" to a few ulps of
``t`` (:meth:`Segment.search`); the bisection evaluates several halvings per call where a call costs more than its
points (the same midpoints, so the same result). :class:`Batch` is the mutable state of a run (one entry per game).
See :mod:`verify.paper.game.play.exact` for the loop.
"""
from __future__ import annotations

import math

import numpy as np

from verify.paper.game.play.motion import pose, reduced, world_start
from verify.paper.game.play.players import Players

__all__ = ["Batch", "Segment", "heading_at", "evaluate_ahead"]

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



#: points per evaluation below which the bisection evaluates several levels at once (see :meth:`Segment._bisect`)
_SPECULATE, _SPECULATE_WATCHED = 128, 16
#: halvings evaluated ahead on each chain of repeated outcomes, for bisections of at most this many games
_CHAIN, _CHAIN_GAMES = 48, 4


def evaluate_ahead(n: int) -> bool:
    """Whether a round of ``n`` games is few enough that a call costs more than its points (then the loop evaluates
    the next round's headings ahead, in the same call as the drift probes).

    Parameters
    ----------
    n : int
        The active games.

    Returns
    -------
    bool
    """
    return n <= _SPECULATE


class Batch:
    """The mutable state of an event-driven batch run (one entry per game).

    Parameters
    ----------
    params : GameParameters
        The game.
    players : Players
        Who plays each game.
    x0, y0 : numpy.ndarray
        The reduced starts.
    t0 : float
        The start time.
    """

    def __init__(self, params, players: Players, x0, y0, t0):
        n = x0.size
        self.p, self.pl, self.n = params, players, n
        self.t = np.full(n, float(t0))
        self.Px, self.Py, self.th, self.Ex, self.Ey = world_start(x0, y0)   # at theta = pi/2 the frames agree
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
        """The reduced states of games ``idx``."""
        return reduced(self.Px[idx], self.Py[idx], self.th[idx], self.Ex[idx], self.Ey[idx])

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



def heading_at(pl: Players, games, Px, Py, th, Ex, Ey, t, on_axis=None, v=None):
    """The evaders' world directions at the given poses.

    Parameters
    ----------
    pl : Players
        Who plays.
    games : numpy.ndarray of int
        The games of the points.
    Px, Py, th, Ex, Ey, t : numpy.ndarray
        World poses and times.
    on_axis : numpy.ndarray of bool, optional
        Read ``x`` as ``0`` there.
    v : numpy.ndarray, optional
        The speeds at ``t`` (default: the schedules').

    Returns
    -------
    tuple of numpy.ndarray
        ``(wx, wy)``.
    """
    x, y = reduced(Px, Py, th, Ex, Ey)
    if on_axis is not None:
        x = np.where(on_axis, 0.0, x)
    return pl.heading(games, x, y, th, t, pl.speed(games, t) if v is None else v)


class Segment:
    """The closed-form (or one-RK-step) paths of the active games over one segment, and the event search on them.

    Parameters
    ----------
    st : Batch
        The batch.
    idx : numpy.ndarray of int
        The active games.
    t, u1, u2, nu, om, wx, wy, v0 : numpy.ndarray
        Their start times, held controls and motions, the evaders' world directions and speeds at the start.
    rk, watch, read_on_axis : numpy.ndarray of bool
        Integrated games, games watching the evader's branch, starts read with ``x = 0``.
    """

    def __init__(self, st: Batch, idx, t, u1, u2, nu, om, wx, wy, rk, watch, v0, read_on_axis):
        self.st, self.idx, self.t, self.u1, self.u2, self.v0 = st, idx, t, u1, u2, v0
        self.read_on_axis = read_on_axis.copy()    # the start heading (wx, wy) was read with x = 0
        self.nu, self.om, self.wx, self.wy, self.rk = nu, om, wx, wy, rk.copy()
        self.axis = st.axis[idx].copy()
        self.P0x, self.P0y, self.th0 = st.Px[idx].copy(), st.Py[idx].copy(), st.th[idx].copy()
        self.E0x, self.E0y = st.Ex[idx].copy(), st.Ey[idx].copy()
        self.watch = watch
        self.mode0 = None
        if watch.any():
            x, y = reduced(self.P0x[watch], self.P0y[watch], self.th0[watch], self.E0x[watch], self.E0y[watch])
            self.mode0 = np.zeros(idx.size, np.int64)
            g, tw = idx[watch], t[watch]
            self.mode0[watch] = st.pl.branch(g, x, y, tw, st.pl.speed(g, tw))
        self.K = np.zeros((idx.size, 7, 2))   # the accepted RK stages of integrated games
        self.h = np.ones(idx.size)            # and their step sizes

    def restrict(self, keep) -> None:
        """Keep only the games ``keep`` (a mask over the segment's games)."""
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
        Px, Py, th = pose(col(self.P0x), col(self.P0y), col(self.th0), col(self.nu), col(self.om), tau)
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
        Px, Py, th = pose(col(self.P0x), col(self.P0y), col(self.th0), col(self.nu), col(self.om), tt)
        games = np.broadcast_to(col(self.idx), np.shape(t))
        v = self.st.pl.speed(games, t)
        fin = np.isfinite(Ex) & np.isfinite(Ey) & np.isfinite(Px) & np.isfinite(Py) & np.isfinite(th)
        if fin.all():
            wx, wy = heading_at(self.st.pl, games, Px, Py, th, Ex, Ey, t, v=v)
        else:   # a stage after an undefined heading (nan): no feedback there, and the step is rejected
            wx, wy = np.full(fin.shape, np.nan), np.full(fin.shape, np.nan)
            if fin.any():
                pick = lambda a: np.broadcast_to(a, fin.shape)[fin]   # noqa: E731
                wx[fin], wy[fin] = heading_at(self.st.pl, pick(games), pick(Px), pick(Py), pick(th), pick(Ex),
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
        x, y = reduced(Px, Py, th, Ex, Ey)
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
        x, y = reduced(Px, Py, th, Ex, Ey)
        for a, i in enumerate(self.idx):
            tr = trajs[i]
            tr.t.extend((self.t[a] + taus[a]).tolist())
            for name, arr in (("x", x), ("y", y), ("Px", Px), ("Py", Py), ("theta", th), ("Ex", Ex), ("Ey", Ey)):
                getattr(tr, name).extend(arr[a].tolist())
            tr.u1.extend([float(self.u1[a])] * K)
            tr.u2.extend([float(self.u2[a])] * K)



"""The synthesis of optimal play by the method of characteristics: the value ``V`` (capture time), ``grad V``
and the evader's optimal direction (Eq. (8)) at any state.

Quadrant I is built from four families of retro-time characteristics (the other quadrants
follow by the symmetries of Eq. (1)):

* Region I: straight paths from the UP (Eq. (11)); ``V`` in closed form (the smaller root
  of ``x^2 + (y - Vp tau)^2 = (l - V tau)^2``) and ``grad V = rho(s) n_s``.
* US: ``V = (y - l)/(Vp - V)``, ``grad V = (0, 1/(Vp - V))``.
* Rotation families: in retro-time the pursuer turns in place (``omega = -Vp/b``) while the
  evader runs straight in the world, so ``X(sigma) = R(Vp sigma / b)(P0 - V sigma d)`` and
  ``V = V0 + sigma`` with ``R`` the clockwise rotation; the costate turns with ``R``.
  Region II starts on the TS (``P0 = TS(s)``, ``d = n_s``, ``V0 = tau_s(s)``); Region III on
  the US (``P0 = (0, y0)``, ``d`` from the main equation on the rotation branch,
  ``V0 = (y0 - l)/(Vp - V)``); and a fan of characteristics leaves the corner ``(0, y_c)``
  with the costate directions between the two (the TS and the US meet there with different
  costates). A characteristic is followed while its switching functions keep the rotation's
  signs, it stays outside the capture disc and in quadrant I.

The inverse (state -> characteristic) is a nearest-sample start from a table of each
family, refined by vectorized Newton steps; where several families reach a state, the
smallest value is taken (the others are not optimal there). Region III reaches to infinity but
its table ends with the US starts at ``y0 = 40``: beyond, its characteristics are inverted by
Newton from the rotation's own start (``y0 = r``, ``sigma = phi b / Vp``), in units of the state's
magnitude so that no square overflows.

Caveat, found by the CasADi check (``partition-ocp``, ``universal-surface``): in Region III and on
the US the value built here — the paper's description of that play, rotate until aligned and
then run straight with the evader fleeing along the axis — is *below* what an evader running on
one straight line off the axis can force against the pursuer's best reply, so it is not the game
value there; Regions I and II agree with the optimal control to 1e-7. The corrected synthesis
(:class:`~verify.paper.game.corrected.CorrectedSynthesis`) replaces the US by the tracking surface and rebuilds Region III
from it, through the hooks :meth:`Synthesis._region3_start_value` and :meth:`Synthesis._region3_costate`.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
from scipy.spatial import cKDTree

from verify.paper.params import GameParameters
from verify.paper.game.characteristics import (rotation_costate_magnitude, up_costate_magnitude, us_tributary_costate,
                                                us_tributary_vx)
from verify.paper.game.partition import _CAPTURED, _DS, _I, _ROTATE, _US, Partition, as_states

__all__ = ["Synthesis", "ValueField", "Family", "UnresolvedStateWarning"]


def _num(v: float) -> np.ndarray:
    """``v`` as a read-only 0-d float64 array. On the tiny arrays of the Newton loops a ufunc takes it faster than a
    Python number (which it converts at every call: about a third of the cost of an operation on a few elements), and
    computes the same: the operand is the same double."""
    a = np.array(v, dtype=np.float64)
    a.flags.writeable = False
    return a


# the numbers of the Newton loops (named by their values)
_0, _1, _M1, _1e_7, _0_1, _M0_1, _0_5, _M0_5 = (_num(v) for v in (0.0, 1.0, -1.0, 1e-7, 0.1, -0.1, 0.5, -0.5))


class UnresolvedStateWarning(RuntimeWarning):
    """:meth:`Synthesis.value` found no characteristic through some states (family ``-1``: ``V`` and ``grad V`` ``nan``).

    Issued once per call; ``count`` of ``total`` states (attributes, not in the message, so that the default filter
    shows it once per calling line and not once per call). Known where: on the edges between the rotating families
    beside the corner ``(0, y_c)``, a curve the matched play runs along (the simulator ends such a run "undefined").
    """

    def __init__(self, count: int, total: int):
        super().__init__("Synthesis.value: states without a characteristic of the synthesis through them "
                         "(family -1): V and grad V are nan there")
        self.count, self.total = count, total


@dataclass(frozen=True)
class ValueField:
    """``V``, ``grad V`` and the evader's optimal direction at an array of states (each of the states' shape).

    ``family`` codes: 0 captured, 1 Region I, 2 US, 3 Region II, 4 fan at (0, y_c), 5 Region III,
    6 DS (value from the quadrant's own families, both tie), -1 unresolved (no characteristic found:
    reported with an :class:`UnresolvedStateWarning`, never guessed). In the capture disc (family 0)
    ``V = 0`` and ``grad V`` is ``nan``: the game is over and the evader has no direction.
    """

    V: np.ndarray
    Vx: np.ndarray
    Vy: np.ndarray
    family: np.ndarray

    @property
    def evader_direction(self) -> tuple[np.ndarray, np.ndarray]:
        """``(sin v2*, cos v2*) = grad V / |grad V|`` (Eq. (8))."""
        n = np.hypot(self.Vx, self.Vy)
        with np.errstate(invalid="ignore", divide="ignore"):
            return self.Vx / n, self.Vy / n


class Family:
    """One rotating family: start point, evader direction, costate magnitude, start value, as functions of ``q``.

    ``start(q)`` gives the start point as a pair ``(x, y)``, each an array of ``q``'s shape or, where the coordinate is
    the same for the whole family, a 0-d array; :meth:`P0` stacks them. ``costate(q)`` is ``(d_angle(q), rho0(q))``
    (a family may compute the two at once).
    """

    def __init__(self, name: str, code: int, q_lo: float, q_hi: float, start, d_angle, rho0, V0, costate=None):
        self.name, self.code, self.q_lo, self.q_hi = name, code, q_lo, q_hi
        self.start, self.d_angle, self.rho0, self.V0 = start, d_angle, rho0, V0
        self.costate = costate if costate is not None else (lambda q: (self.d_angle(q), self.rho0(q)))

    def P0(self, q) -> np.ndarray:
        """The start point, shape ``(2,) + q.shape``."""
        shape = np.shape(q)
        return np.stack([np.broadcast_to(c, shape) for c in self.start(q)])


@lru_cache(maxsize=16)
def _shared(cls, partition: Partition) -> "Synthesis":
    return cls(partition)


@dataclass(frozen=True)
class Synthesis:
    """The synthesis for the partition ``P(V)``; build with :meth:`from_params`."""

    partition: Partition

    @classmethod
    def from_params(cls, params: GameParameters, speed: float | None = None) -> "Synthesis":
        """The synthesis of ``P(speed)`` (default ``Ve_max``); built once per process for each partition.

        Its tables take about two seconds and every caller (the evader's strategy, the checks, the
        figures) needs the same ones, so syntheses are shared; they are immutable apart from that caching.
        """
        part = Partition.from_params(params, speed)
        if part.surfaces.barrier_closes:
            raise ValueError("the barrier closes for these parameters: the synthesis assumes capture from everywhere")
        return _shared(cls, part)

    # ----- constants and families ---------------------------------------------------------------
    @cached_property
    def _k(self):
        S = self.partition.surfaces
        return S.l, S.b, S.Vp, S.speed, S.y_c, S.Vp / S.b

    @cached_property
    def _k0(self):
        """:attr:`_k` as 0-d arrays (:func:`_num`), and ``-omega``: for the Newton loops."""
        return tuple(_num(v) for v in self._k) + (_num(-self._k[5]),)

    def us_costate(self, y0):
        """``(V_x, V_y)`` of the rotating characteristic leaving the US at ``(0, y0)`` (see :func:`us_tributary_costate`)."""
        return tuple(us_tributary_costate(self.partition.surfaces, y0))

    @cached_property
    def families(self) -> list[Family]:
        """Region II, the fan at ``(0, y_c)``, Region III."""
        S = self.partition.surfaces
        l, b, Vp, V, y_c, _ = self._k
        sc, SS = S.s_c, S.usable_part_angle

        th3 = float(np.arctan2(*self.us_costate(y_c * (1 + 1e-12))))
        fam_II = Family("II", 3, sc, SS, S.transition_surface, lambda q: q, lambda q: up_costate_magnitude(S, q),
                        lambda q: S.tau_s(q))
        y_c0 = _num(y_c)
        fam_fan = Family("fan", 4, sc, th3, lambda q: (_0, y_c0), lambda q: q,
                         lambda q: rotation_costate_magnitude(S, y_c, q), lambda q: np.full_like(q, l / V))
        fam_III = Family("III", 5, y_c, 1e6 * y_c, lambda q: (_0, q), lambda q: self._region3_costate(q)[0],
                         lambda q: self._region3_costate(q)[1], self._region3_start_value, self._region3_costate)
        return [fam_II, fam_fan, fam_III]

    def _region3_start_value(self, q):
        """``V`` at the US point ``(0, q)`` Region III's characteristics leave: the printed ``(q - l)/(Vp - V)``."""
        l, _, Vp, V, _, _ = self._k
        return (q - l) / (Vp - V)

    def _region3_costate(self, q):
        """``(direction, |costate|)`` of the characteristic leaving the US at ``(0, q)`` (:meth:`us_costate`), from its
        ``V_x`` alone: ``V_y`` is the constant ``1/(Vp - V)``."""
        _, _, Vp, V, _, _ = self._k
        vx = us_tributary_vx(self.partition.surfaces, q)
        Vy3 = 1.0 / (Vp - V)
        return np.arctan2(vx, Vy3), np.hypot(vx, Vy3)

    # ----- one family: forward map and its end ---------------------------------------------------
    def _state(self, fam: Family, q, sig):
        """The forward map of ``fam``: the state ``(x, y)`` (a pair of arrays) and the rotated direction."""
        x0, y0 = fam.start(q)
        x, y, ang = self._rotate_xy(x0, y0, fam.d_angle(q), sig)
        return (x, y), ang

    def _rotate(self, P0, th, sig):
        """The forward map from a characteristic's start ``P0`` (shape ``(2, ...)``) and direction ``th`` after
        retro-time ``sig`` (all broadcast): the state (stacked) and the rotated direction."""
        x, y, ang = self._rotate_xy(P0[0], P0[1], th, sig)
        return np.stack([x, y]), ang

    def _rotate_xy(self, x0, y0, th, sig):
        """:meth:`_rotate` from the start's coordinates ``x0, y0``: ``(x, y, direction)``, nothing stacked."""
        _, _, _, V, _, om, _ = self._k0
        Vs = V * sig
        r0, r1 = x0 - Vs * np.sin(th), y0 - Vs * np.cos(th)
        D = om * sig
        c, s = np.cos(D), np.sin(D)
        # c r1 - s r0 is -s r0 + c r1 bit for bit (negation is exact, the sum commutes; at most a nan's sign differs)
        return c * r0 + s * r1, c * r1 - s * r0, th + D

    def _sigma_end(self, fam: Family, q):
        """Retro-time where the characteristic leaves the rotation's validity (switch, disc, x-axis)."""
        _, b, _, V, _, om, _ = self._k0
        (x0, y0), th = fam.start(q), fam.d_angle(q)
        cth, sth = np.cos(th), np.sin(th)
        # x lam_y - y lam_x is constant along the rotation; sigma1 < 0 needs cos(th + D) > c0 / (b rho)
        c0_over_rho = x0 * cth - y0 * sth
        arg = np.minimum(np.maximum(c0_over_rho / b, _M1), _1)   # np.clip(., -1, 1)
        D_switch = np.arccos(arg) - th
        D_switch = np.where(D_switch > _0, D_switch, np.inf)
        # capture disc: |P0 - V sig d| = l, smaller root
        pd = x0 * sth + y0 * cth
        disc = pd * pd - (x0 ** 2 + y0 ** 2 - self._k[0] * self._k[0])
        sig_disc = np.where(disc >= _0, (pd - np.sqrt(np.maximum(disc, _0))) / V, np.inf)
        sig_disc = np.where(sig_disc >= _0, sig_disc, np.inf)
        return np.minimum(D_switch / om, sig_disc)

    #: converged Newton iterates leave the arrays once this many converge in one step (fewer stay, frozen: on a few
    #: elements copying the arrays costs more than computing with them); the same numbers either way
    _LEAVE = 8

    #: Region III's table starts on the US up to ``y0 = 40``; beyond half that radius an unresolved state may be past
    #: the table's end and is inverted from the rotation's own start (:meth:`_invert_far`)
    TABLE_RADIUS = 40.0

    def _table(self, fam: Family, nq: int = 600, ns: int = 400, r_max: float = TABLE_RADIUS):
        if fam.name == "III":
            q = fam.q_lo * np.geomspace(1 + 1e-9, r_max / fam.q_lo, nq)
        else:
            q = np.linspace(fam.q_lo, fam.q_hi, nq)
        se = self._sigma_end(fam, q)
        se = np.minimum(se, 40.0)
        frac = np.linspace(0, 1, ns)
        Q = np.repeat(q[:, None], ns, axis=1)
        SIG = se[:, None] * frac[None, :]
        # the start and direction once per characteristic (the TS point is costly), broadcast over its retro-times
        P0, th = fam.P0(q), fam.d_angle(q)
        X, _ = self._rotate(P0[:, :, None], th[:, None], SIG)
        X = X.reshape(2, -1)
        keep = (X[1] >= -1e-12) & np.isfinite(X[0]) & np.isfinite(X[1])
        Qk, Sk, Xk = Q.ravel()[keep], SIG.ravel()[keep], X[:, keep]
        # the fan's characteristics share their start: repeated points would degrade the KD-tree
        _, first = np.unique(np.round(Xk / 1e-9).astype(np.int64), axis=1, return_index=True)
        return Qk[first], Sk[first], Xk[:, first]

    @cached_property
    def _tables(self):
        out = []
        for fam in self.families:
            q, sig, X = self._table(fam)
            tree = cKDTree(X.T, compact_nodes=False)   # the fan's samples are degenerate: compact nodes made queries ~30x slower
            # the table's own sample spacing bounds how far a state of the family can be from its nearest sample
            spacing = float(np.max(tree.query(X.T, k=2)[0][:, 1]))
            out.append((fam, q, sig, tree, 4.0 * spacing))
        return out

    def _invert(self, fam: Family, tree_data, X, iters: int = 30):
        """Newton from the nearest table sample: ``(q, sigma, ok)`` for targets ``X`` (shape ``(2, n)``).

        Only the targets within the table's sample spacing are iterated (the family cannot reach
        the others); ``dX/dsigma`` is analytic, ``dX/dq`` a forward difference; converged targets stop.
        ``q`` and ``sigma`` are the final iterates (0 where the family does not reach the target), meaningful where ``ok``.
        """
        _, q_tab, s_tab, tree, reach = tree_data
        n = X.shape[1]
        q, sig = np.zeros(n), np.zeros(n)
        ok = np.zeros(n, bool)
        # the nearest sample within the table's spacing; a target beyond twice that from the table's bounding box in x
        # or y is farther than it from every sample, and is not queried (the tree would answer "none" for it)
        x_lo, x_hi, y_lo, y_hi = self._table_box(tree, reach)
        tx, ty = X[0], X[1]
        near = (tx >= x_lo) & (tx <= x_hi) & (ty >= y_lo) & (ty <= y_hi)
        k = np.count_nonzero(near)
        if not k:
            return q, sig, ok
        cand = None if k == n else np.flatnonzero(near)
        dist, idx = tree.query(np.ascontiguousarray((X if cand is None else X[:, cand]).T), distance_upper_bound=reach)
        hit = np.isfinite(dist)   # farther than the table's spacing: this family does not reach the state
        if cand is None and np.count_nonzero(hit) == n:
            act = None            # every target (no copies of the targets)
        else:
            act = np.flatnonzero(hit) if cand is None else cand[hit]
            if not act.size:
                return q, sig, ok
            idx, tx, ty = idx[hit], tx[act], ty[act]
        qa, sa = q_tab[idx], s_tab[idx]
        scale = (abs(fam.q_hi - fam.q_lo) if fam.name != "III" else None)
        if scale:
            lim, m_lim = self._q_step(scale)
        _, _, _, V, _, om, m_om = self._k0
        hyp1 = 1 + np.hypot(tx, ty)
        # the live iterates: all targets until enough have converged to leave (out: the final iterates and states,
        # the live ones at positions pos of the targets); converged iterates that stay are frozen (below)
        qq, ss, TX, TY, tol, out, pos, res = qa, sa, tx, ty, 1e-14 * hyp1, None, None, None
        with np.errstate(invalid="ignore", divide="ignore"):
            for _ in range(iters):
                hq = _1e_7 * (np.abs(qq) + _1)
                # the iterate and its q-shifted twin in one call (elementwise: the same numbers, half the overhead)
                m = qq.size
                (bx, by), ang2 = self._state(fam, np.concatenate([qq, qq + hq]), np.concatenate([ss, ss]))
                Fvx, Fvy = bx[:m], by[:m]
                Fx, Fy = Fvx - TX, Fvy - TY
                res = np.hypot(Fx, Fy)
                conv = res <= tol
                nconv = np.count_nonzero(conv)
                if nconv == m:
                    break
                ang = ang2[:m]
                Fqx, Fqy = (bx[m:] - Fvx) / hq, (by[m:] - Fvy) / hq
                # dX/dsigma = om J X - V R d, with R d = (sin, cos) of the rotated direction
                Fsx, Fsy = om * Fvy - V * np.sin(ang), m_om * Fvx - V * np.cos(ang)
                det = Fqx * Fsy - Fqy * Fsx
                if not scale:
                    lim = _0_1 * (np.abs(qq) + _1)
                    m_lim = -lim
                # clipped Newton steps (the step in q to 0.1 of the family's range, or of |q| + 1 in Region III); a
                # singular Jacobian (nan) does not move the iterate, an infinite step is clipped
                # (np.minimum(np.maximum(.)) is np.clip, nan through, without its Python-level overhead)
                dq = np.minimum(np.maximum((Fx * Fsy - Fy * Fsx) / det, m_lim), lim)
                ds = np.minimum(np.maximum((Fqx * Fy - Fqy * Fx) / det, _M1), _1)
                if nconv >= self._LEAVE:   # the converged iterates and their states are final: they leave the arrays
                    if out is None:
                        out = np.empty((4, qa.size))
                    at = conv if pos is None else pos[conv]
                    out[0, at], out[1, at], out[2, at], out[3, at] = qq[conv], ss[conv], Fvx[conv], Fvy[conv]
                    keep = ~conv
                    pos = np.flatnonzero(keep) if pos is None else pos[keep]
                    qq, ss, dq, ds, TX, TY, tol = qq[keep], ss[keep], dq[keep], ds[keep], TX[keep], TY[keep], tol[keep]
                elif nconv:   # a converged iterate stays where it is: the same state, converged again, each iteration
                    dq[conv] = 0.0
                    ds[conv] = 0.0
                dq[np.isnan(dq)] = 0.0
                ds[np.isnan(ds)] = 0.0
                qq, ss = qq - dq, ss - ds
            else:   # out of iterations: the state of the last iterates
                (Fvx, Fvy), _ = self._state(fam, qq, ss)
                res = None
        if out is None:
            qf, sf, Xf, Yf = qq, ss, Fvx, Fvy
        else:
            out[0, pos], out[1, pos], out[2, pos], out[3, pos] = qq, ss, Fvx, Fvy
            qf, sf, Xf, Yf = out
            res = None
        if res is None:
            res = np.hypot(Xf - tx, Yf - ty)
        oka = (res <= 1e-9 * hyp1) & (qf >= fam.q_lo - 1e-12) & (qf <= fam.q_hi + 1e-12) & (sf >= -1e-12)
        w = np.flatnonzero(oka)   # the end of the characteristic only where the rest holds
        if w.size:
            qc = np.minimum(np.maximum(qf[w], fam.q_lo), fam.q_hi)   # np.clip
            oka[w] = sf[w] <= self._sigma_end(fam, qc) * (1 + 1e-9) + 1e-12
        if act is None:
            return qf, sf, oka
        q[act], sig[act], ok[act] = qf, sf, oka
        return q, sig, ok

    @staticmethod
    @lru_cache(maxsize=64)
    def _q_step(scale: float) -> tuple[np.ndarray, np.ndarray]:
        """``(0.1 scale, -(0.1 scale))`` as 0-d arrays (:func:`_num`): the bounds of a Newton step in ``q``."""
        return _num(0.1 * scale), _num(-(0.1 * scale))

    def _table_box(self, tree, reach):
        """``(x_lo, x_hi, y_lo, y_hi)``: a table's bounding box widened by twice its reach (cached per tree)."""
        boxes = self._boxes
        box = boxes.get(id(tree))
        if box is None or box[0] is not tree:
            lo, hi = tree.mins - 2.0 * reach, tree.maxes + 2.0 * reach
            box = boxes[id(tree)] = (tree, (float(lo[0]), float(hi[0]), float(lo[1]), float(hi[1])))
        return box[1]

    @cached_property
    def _boxes(self) -> dict:
        return {}

    # ----- Region III beyond its table -------------------------------------------------------------
    def _us_tributary(self, q):
        """``(theta, rho, q sin theta)`` of Region III's characteristic from the US at ``(0, q)``, for any ``q`` up to ``inf``.

        :func:`us_tributary_costate` rewritten so that nothing overflows: its ``(Vp q / b)^2`` is ``inf`` beyond
        ``q ~ 1e154``, while ``V_x`` falls like ``1/q`` and ``q V_x`` has a finite limit.
        """
        _, _, Vp, V, _, _ = self._k
        Vy = 1.0 / (Vp - V)
        qVx = self._us_tributary_qvx(q)
        Vx = qVx / q
        rho = np.hypot(Vx, Vy)
        return np.arctan2(Vx, Vy), rho, qVx / rho

    def _us_tributary_qvx(self, q):
        """``q V_x`` of :meth:`_us_tributary` (finite up to ``q = inf``)."""
        V, Vp, b, k1, k1c, b_Vp = self._qvx_k
        with np.errstate(over="ignore"):
            e = V / (Vp * q / b)                             # V / a; 0 at q = inf
        return b_Vp * (_1 + np.sqrt(k1 + k1c * e * e)) / (_1 - e * e)

    @cached_property
    def _qvx_k(self):
        """The numbers of :meth:`_us_tributary_qvx` as 0-d arrays (:func:`_num`): ``V, Vp, b``, ``k1 = (V V_y)^2`` (1 - k
        of the quadratic's discriminant), ``1 - k1`` and ``b / Vp``."""
        _, b, Vp, V, _, _ = self._k
        Vy = 1.0 / (Vp - V)
        k1 = (V * Vy) ** 2
        return tuple(_num(v) for v in (V, Vp, b, k1, 1.0 - k1, b / Vp))

    def _far_state(self, u, sig, s):
        """Region III's forward map :meth:`_state` in units of ``s``: ``X(q = u s, sigma) / s`` and the rotated direction,
        as ``(x, y, direction)``."""
        _, _, _, V, _, om, _ = self._k0
        Vy = 1.0 / (self._k[2] - self._k[3])
        with np.errstate(over="ignore"):
            q = u * s
            th = np.arctan2(self._us_tributary_qvx(q) / q, Vy)   # theta of _us_tributary
        Vs = V * sig / s
        r0, r1 = -Vs * np.sin(th), u - Vs * np.cos(th)
        D = om * sig
        c, sn = np.cos(D), np.sin(D)
        return c * r0 + sn * r1, c * r1 - sn * r0, th + D          # as in _rotate_xy

    def _far_sigma_end(self, q):
        """:meth:`_sigma_end` of Region III for any ``q`` up to ``inf`` (with ``P0 = (0, q)``, in terms of ``q sin theta``)."""
        l, b, _, V, _, om = self._k
        th, _, qs = self._us_tributary(q)
        D_switch = np.arccos(np.clip(-qs / b, -1, 1)) - th
        D_switch = np.where(D_switch > 0, D_switch, np.inf)
        disc = l * l - qs * qs                               # pd^2 - (|P0|^2 - l^2), without the cancellation
        with np.errstate(over="ignore", invalid="ignore"):
            sig_disc = np.where(disc >= 0, (q * np.cos(th) - np.sqrt(np.maximum(disc, 0))) / V, np.inf)
        sig_disc = np.where(sig_disc >= 0, sig_disc, np.inf)
        return np.minimum(D_switch / om, sig_disc)

    def _invert_far(self, X, Y, iters: int = 40):
        """Region III's ``(q, sigma, direction, ok)`` at quadrant-I targets ``(X, Y)`` (shape ``(n,)``) without its table.

        Newton from the rotation's own start (the US point at the state's radius, ``sigma = phi / omega`` with ``phi`` the
        angle from the y-axis: far out the evader's run is negligible), in units of a power of two ``s`` near the state's
        magnitude (exact scaling; ``q = u s`` may be ``inf``, where the capture time exceeds the largest float).
        """
        fam = self.families[2]
        _, _, _, V, _, om, m_om = self._k0
        s = np.ldexp(1.0, np.frexp(np.maximum(X, Y))[1] - 1)   # <= max(X, Y) < 2 s
        tx, ty = X / s, Y / s
        ht = np.hypot(tx, ty)
        # the live iterates, as in _invert (out: the final iterates, states and directions once some have left)
        uu, ss, ssc, TX, TY, tol, out, pos = ht, np.arctan2(tx, ty) / om, s, tx, ty, 1e-15 * ht, None, None
        with np.errstate(invalid="ignore", divide="ignore"):
            for _ in range(iters):
                hu = _1e_7 * uu
                m = uu.size
                bx, by, ang2 = self._far_state(np.concatenate([uu, uu + hu]), np.concatenate([ss, ss]),
                                               np.concatenate([ssc, ssc]))
                Gx, Gy, ang = bx[:m], by[:m], ang2[:m]
                Fx, Fy = Gx - TX, Gy - TY
                conv = np.hypot(Fx, Fy) <= tol
                nconv = np.count_nonzero(conv)
                if nconv == m:
                    break
                Fux, Fuy = (bx[m:] - Gx) / hu, (by[m:] - Gy) / hu
                Vsc = V / ssc
                Fsx, Fsy = om * Gy - Vsc * np.sin(ang), m_om * Gx - Vsc * np.cos(ang)
                det = Fux * Fsy - Fuy * Fsx
                # np.clip, as in _invert
                du = np.minimum(np.maximum((Fx * Fsy - Fy * Fsx) / det, _M0_1), _0_1)
                ds = np.minimum(np.maximum((Fux * Fy - Fuy * Fx) / det, _M0_5), _0_5)
                if nconv >= self._LEAVE:
                    if out is None:
                        out = np.empty((5, ht.size))
                    at = conv if pos is None else pos[conv]
                    out[0, at], out[1, at], out[2, at], out[3, at], out[4, at] = (uu[conv], ss[conv], Gx[conv],
                                                                                  Gy[conv], ang[conv])
                    keep = ~conv
                    pos = np.flatnonzero(keep) if pos is None else pos[keep]
                    uu, ss, ssc, du, ds = uu[keep], ss[keep], ssc[keep], du[keep], ds[keep]
                    TX, TY, tol = TX[keep], TY[keep], tol[keep]
                elif nconv:
                    du[conv] = 0.0
                    ds[conv] = 0.0
                du[np.isnan(du)] = 0.0
                ds[np.isnan(ds)] = 0.0
                uu, ss = uu - du, ss - ds
            else:   # out of iterations: the state of the last iterates
                Gx, Gy, ang = self._far_state(uu, ss, ssc)
            if out is None:
                uf, sf, Gxf, Gyf, af = uu, ss, Gx, Gy, ang
            else:
                out[0, pos], out[1, pos], out[2, pos], out[3, pos], out[4, pos] = uu, ss, Gx, Gy, ang
                uf, sf, Gxf, Gyf, af = out
            with np.errstate(over="ignore"):
                q = uf * s
            ok = (np.hypot(Gxf - tx, Gyf - ty) <= 1e-12 * ht) & (q >= fam.q_lo * (1 - 1e-12)) & (sf >= -1e-12)
            ok &= sf <= self._far_sigma_end(q) * (1 + 1e-9) + 1e-12
        return q, sf, af, ok

    # ----- the field ------------------------------------------------------------------------------
    def value(self, x, y) -> ValueField:
        """``V``, ``grad V`` and the family at states ``(x, y)`` in the whole plane (by the symmetries of Eq. (1)).

        Parameters
        ----------
        x, y : array_like of real numbers, broadcastable to one shape ``shape`` (0-d for scalars)
            The states, each finite, of any magnitude. Ints, floats, numpy scalars and lists are read as floats;
            complex, bool, string and object arrays raise ``TypeError`` naming the argument; nan or infinite states,
            and shapes that do not broadcast, raise ``ValueError`` (:func:`~verify.paper.game.partition.as_states`).
            ``-0.0`` is ``0.0`` (the positive side of an axis).

        Returns
        -------
        ValueField
            ``V``, ``Vx``, ``Vy``, ``family``, each of shape ``shape``. The synthesis covers the whole plane (the
            barrier does not close): in the capture disc ``x^2 + y^2 <= l^2`` ``V = 0`` with ``grad V`` ``nan`` (family
            0); outside it ``V`` is finite and ``> 0`` (far out Region III: ``V ~ r / (Vp - V)``), except the capture
            times beyond the largest float, which are ``inf`` (states beyond about ``(Vp - V) 1.8e308``), and the
            states no characteristic is found through (the edges of the families beside the corner ``(0, y_c)``):
            family ``-1``, ``nan``, and one :class:`UnresolvedStateWarning` per call.
        """
        x, y = as_states(x, y)
        shape = x.shape
        xf, yf = x.ravel(), y.ravel()
        X, Y = np.abs(xf), np.abs(yf)
        n = X.size
        l, b, Vp, V, y_c, om = self._k
        reg, tau_straight = self.partition._quadrant_one(X, Y)[:2]
        Vv, Gx, Gy = np.full((3, n), np.nan)
        fam_code = np.full(n, -1, np.int8)
        # each region's work only where it has states (the simulators ask for one state at a time)
        n_cap, n_I, n_US, n_rot, n_DS = np.bincount(reg, minlength=5).tolist()
        if n_cap:
            m = slice(None) if n_cap == n else reg == _CAPTURED
            Vv[m], fam_code[m] = 0.0, 0
        if n_I:
            m = slice(None) if n_I == n else reg == _I
            tau, Xm = tau_straight[m], X[m]
            nx, ny = Xm, Y[m] - Vp * tau
            nrm = np.hypot(nx, ny)
            pos = nrm > 0
            den = np.where(pos, nrm, 1)
            nx, ny = np.where(pos, nx / den, 0.0), np.where(pos, ny / den, 1.0)
            rho = 1.0 / (Vp * ny - V)
            gx = rho * nx
            gx[Xm == 0] = 0.0                              # on the axis
            Vv[m], Gx[m], Gy[m], fam_code[m] = tau, gx, rho * ny, 1
        if n_US:
            m = slice(None) if n_US == n else reg == _US
            with np.errstate(over="ignore"):              # inf beyond about (Vp - V) 1.8e308 on the axis
                Vv[m], Gx[m], Gy[m], fam_code[m] = (Y[m] - l) / (Vp - V), 0.0, 1.0 / (Vp - V), 2
        if n_rot or n_DS:
            rot = np.arange(n) if n_rot + n_DS == n else np.flatnonzero((reg == _ROTATE) | (reg == _DS))
            Xr, Yr = X[rot], Y[rot]
            T = np.empty((2, rot.size))                    # np.stack([Xr, Yr])
            T[0], T[1] = Xr, Yr
            best = np.full(rot.size, np.inf)
            for data in self._tables:
                fam = data[0]
                q, sig, ok = self._invert(fam, data, T)
                if not np.count_nonzero(ok):
                    continue
                qc = np.minimum(np.maximum(q, fam.q_lo), fam.q_hi)   # np.clip
                val = np.where(ok, fam.V0(qc) + sig, np.inf)
                better = val < best
                if np.count_nonzero(better):
                    qq, ss = qc[better], sig[better]
                    th, rr = fam.costate(qq)
                    ang = th + om * ss                     # the rotated direction of _state (its point is not needed)
                    idx = rot[better]
                    Vv[idx], Gx[idx], Gy[idx] = val[better], rr * np.sin(ang), rr * np.cos(ang)
                    fam_code[idx] = np.where(reg[idx] == _DS, 6, fam.code)
                    best = np.minimum(best, val)
            # no table reached these far states: Region III beyond its table's last start; nearer in, an unresolved
            # state is the tables' own answer (the edges of the families beside the corner (0, y_c)) and stays one
            unreached = ~np.isfinite(best)
            if np.count_nonzero(unreached):
                with np.errstate(over="ignore"):          # inf beyond 1.8e308: far
                    miss = np.flatnonzero(unreached & (np.hypot(Xr, Yr) > 0.5 * self.TABLE_RADIUS))
                if miss.size:
                    idx = rot[miss]
                    q, sig, ang, ok = self._invert_far(X[idx], Y[idx])
                    idx, q, sig, ang = idx[ok], q[ok], sig[ok], ang[ok]
                    fam = self.families[2]
                    with np.errstate(over="ignore"):      # a capture time beyond the largest float is inf
                        Vv[idx] = fam.V0(q) + sig
                    rr = self._us_tributary(q)[1]
                    Gx[idx], Gy[idx] = rr * np.sin(ang), rr * np.cos(ang)
                    fam_code[idx] = np.where(reg[idx] == _DS, 6, fam.code)
        unresolved = np.count_nonzero(fam_code == -1)
        if unresolved:
            warnings.warn(UnresolvedStateWarning(int(unresolved), fam_code.size), stacklevel=2)
        # the symmetries: x -> -x flips V_x, y -> -y flips V_y
        neg = xf < 0
        if np.count_nonzero(neg):
            Gx = np.where(neg, -Gx, Gx)
        neg = yf < 0
        if np.count_nonzero(neg):
            Gy = np.where(neg, -Gy, Gy)
        return ValueField(Vv.reshape(shape), Gx.reshape(shape), Gy.reshape(shape), fam_code.reshape(shape))

    #: region names of :meth:`classify` (the family codes of :class:`ValueField`)
    REGION_NAMES = {-1: "unresolved", 0: "captured", 1: "I", 2: "US", 3: "II", 4: "fan", 5: "III", 6: "DS"}

    def classify(self, x, y):
        """Regions I, II, III (and the fan), US, DS, captured, with the pursuer's controls: ``(codes, u1, u2)``.

        The codes are :attr:`REGION_NAMES`; the controls are the partition's (Table 1), ``nan``
        inside the disc and on the DS (where :class:`~verify.paper.game.strategies.PartitionStrategy` draws one).
        States as in :meth:`value`; the three arrays have their broadcast shape.
        """
        F = self.value(x, y)
        c = self.partition.classify(x, y, margins=False)   # the controls only (the margins overflowed far out)
        return F.family, c.u1, c.u2

    def tributaries(self, n: int = 200) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """The two edges of the fan at ``(0, y_c)``, quadrant I: the last Region II characteristic
        (``"II_edge"``, from the TS at ``s_c``) and the first Region III one (``"III_edge"``, from the US
        at ``y_c``); the paper's tributary separating Regions II and III lies between them."""
        out = {}
        for fam, name in ((self.families[0], "II_edge"), (self.families[2], "III_edge")):
            q = np.array([fam.q_lo * (1 + 1e-12)])
            end = float(np.minimum(self._sigma_end(fam, q)[0], 40.0))
            sig = np.linspace(0.0, end, n)
            X, _ = self._state(fam, np.full(n, q[0]), sig)
            keep = X[1] >= 0
            out[name] = (X[0][keep], X[1][keep])
        return out

    def main_equation_residual(self, x, y, Vx, Vy):
        """``min_u max_v H = 1 - Vp(|sigma1| + |sigma2|) + V |grad V|`` at states and costates (zero on optimal play)."""
        l, b, Vp, V, _, _ = self._k
        s1 = (x * Vy - y * Vx - b * Vy) / (2 * b)
        s2 = (y * Vx - x * Vy - b * Vy) / (2 * b)
        return 1.0 - Vp * (np.abs(s1) + np.abs(s2)) + V * np.hypot(Vx, Vy)

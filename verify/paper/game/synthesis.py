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
value there; Regions I and II agree with the optimal control to 1e-7.
"""
from __future__ import annotations

import warnings
from dataclasses import dataclass
from functools import cached_property, lru_cache

import numpy as np
from scipy.spatial import cKDTree

from verify.paper.params import GameParameters
from verify.paper.game.characteristics import rotation_costate_magnitude, up_costate_magnitude, us_tributary_costate
from verify.paper.game.partition import Partition, Region, as_states

__all__ = ["Synthesis", "ValueField", "Family", "UnresolvedStateWarning"]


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
    """One rotating family: start point, evader direction, costate magnitude, start value, as functions of ``q``."""

    def __init__(self, name: str, code: int, q_lo: float, q_hi: float, P0, d_angle, rho0, V0):
        self.name, self.code, self.q_lo, self.q_hi = name, code, q_lo, q_hi
        self.P0, self.d_angle, self.rho0, self.V0 = P0, d_angle, rho0, V0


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

    def us_costate(self, y0):
        """``(V_x, V_y)`` of the rotating characteristic leaving the US at ``(0, y0)`` (see :func:`us_tributary_costate`)."""
        return tuple(us_tributary_costate(self.partition.surfaces, y0))

    @cached_property
    def families(self) -> list[Family]:
        """Region II, the fan at ``(0, y_c)``, Region III."""
        S = self.partition.surfaces
        l, b, Vp, V, y_c, _ = self._k
        sc, SS = S.s_c, S.usable_part_angle

        def ts_point(q):
            x, y = S.transition_surface(q)
            return np.stack([x, y])

        th3 = float(np.arctan2(*self.us_costate(y_c * (1 + 1e-12))))
        fam_II = Family("II", 3, sc, SS, ts_point, lambda q: q, lambda q: up_costate_magnitude(S, q), lambda q: S.tau_s(q))
        fam_fan = Family("fan", 4, sc, th3, lambda q: np.stack([np.zeros_like(q), np.full_like(q, y_c)]), lambda q: q,
                         lambda q: rotation_costate_magnitude(S, y_c, q), lambda q: np.full_like(q, l / V))

        def d3(q):
            vx, vy = self.us_costate(q)
            return np.arctan2(vx, vy)

        def r3(q):
            vx, vy = self.us_costate(q)
            return np.hypot(vx, vy)
        fam_III = Family("III", 5, y_c, 1e6 * y_c, lambda q: np.stack([np.zeros_like(q), q]), d3, r3,
                         lambda q: (q - l) / (Vp - V))
        return [fam_II, fam_fan, fam_III]

    # ----- one family: forward map and its end ---------------------------------------------------
    def _state(self, fam: Family, q, sig):
        return self._rotate(fam.P0(q), fam.d_angle(q), sig)

    def _rotate(self, P0, th, sig):
        """The forward map from a characteristic's start ``P0`` (shape ``(2, ...)``) and direction ``th`` after
        retro-time ``sig`` (all broadcast): the state and the rotated direction."""
        _, _, _, V, _, om = self._k
        Vs = V * sig
        r0, r1 = P0[0] - Vs * np.sin(th), P0[1] - Vs * np.cos(th)
        D = om * sig
        c, s = np.cos(D), np.sin(D)
        return np.stack([c * r0 + s * r1, -s * r0 + c * r1]), th + D

    def _sigma_end(self, fam: Family, q):
        """Retro-time where the characteristic leaves the rotation's validity (switch, disc, x-axis)."""
        l, b, _, V, _, om = self._k
        P0, th = fam.P0(q), fam.d_angle(q)
        # x lam_y - y lam_x is constant along the rotation; sigma1 < 0 needs cos(th + D) > c0 / (b rho)
        c0_over_rho = P0[0] * np.cos(th) - P0[1] * np.sin(th)
        arg = np.clip(c0_over_rho / b, -1, 1)
        D_switch = np.arccos(arg) - th
        D_switch = np.where(D_switch > 0, D_switch, np.inf)
        # capture disc: |P0 - V sig d| = l, smaller root
        pd = P0[0] * np.sin(th) + P0[1] * np.cos(th)
        disc = pd * pd - (P0[0] ** 2 + P0[1] ** 2 - l * l)
        sig_disc = np.where(disc >= 0, (pd - np.sqrt(np.maximum(disc, 0))) / V, np.inf)
        sig_disc = np.where(sig_disc >= 0, sig_disc, np.inf)
        return np.minimum(D_switch / om, sig_disc)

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
        """
        _, q_tab, s_tab, tree, reach = tree_data
        n = X.shape[1]
        q, sig = np.zeros(n), np.zeros(n)
        ok = np.zeros(n, bool)
        dist, idx = tree.query(np.ascontiguousarray(X.T), distance_upper_bound=reach)
        act = np.flatnonzero(np.isfinite(dist))   # farther than the table's spacing: this family does not reach the state
        if not act.size:
            return q, sig, ok
        qa, sa, Xa = q_tab[idx[act]].copy(), s_tab[idx[act]].copy(), X[:, act]
        scale = (abs(fam.q_hi - fam.q_lo) if fam.name != "III" else None)
        _, _, _, V, _, om = self._k
        with np.errstate(invalid="ignore", divide="ignore"):
            live = np.arange(act.size)
            for _ in range(iters):
                qq, ss, TT = qa[live], sa[live], Xa[:, live]
                hq = 1e-7 * (np.abs(qq) + 1.0)
                # the iterate and its q-shifted twin in one call (elementwise: the same numbers, half the overhead)
                m = qq.size
                both, ang2 = self._state(fam, np.concatenate([qq, qq + hq]), np.concatenate([ss, ss]))
                Fv, ang = both[:, :m], ang2[:m]
                F = Fv - TT
                conv = np.hypot(*F) <= 1e-14 * (1 + np.hypot(*TT))
                if conv.all():
                    break
                Fq = (both[:, m:] - Fv) / hq
                # dX/dsigma = om J X - V R d, with R d = (sin, cos) of the rotated direction
                Fs = np.stack([om * Fv[1] - V * np.sin(ang), -om * Fv[0] - V * np.cos(ang)])
                det = Fq[0] * Fs[1] - Fq[1] * Fs[0]
                lim = 0.1 * (scale if scale else np.abs(qq) + 1.0)
                # clipped Newton steps; a singular Jacobian (nan) does not move the iterate, an infinite step is clipped
                dq = np.clip((F[0] * Fs[1] - F[1] * Fs[0]) / det, -lim, lim)
                ds = np.clip((Fq[0] * F[1] - Fq[1] * F[0]) / det, -1.0, 1.0)
                dq[conv | np.isnan(dq)] = 0.0
                ds[conv | np.isnan(ds)] = 0.0
                qa[live] = qq - dq
                sa[live] = ss - ds
                live = live[~conv]
            F, _ = self._state(fam, qa, sa)
        res = np.hypot(*(F - Xa))
        oka = (res <= 1e-9 * (1 + np.hypot(*Xa))) & (qa >= fam.q_lo - 1e-12) & (qa <= fam.q_hi + 1e-12) & (sa >= -1e-12)
        oka &= sa <= self._sigma_end(fam, np.clip(qa, fam.q_lo, fam.q_hi)) * (1 + 1e-9) + 1e-12
        q[act], sig[act], ok[act] = qa, sa, oka
        return q, sig, ok

    # ----- Region III beyond its table -------------------------------------------------------------
    def _us_tributary(self, q):
        """``(theta, rho, q sin theta)`` of Region III's characteristic from the US at ``(0, q)``, for any ``q`` up to ``inf``.

        :func:`us_tributary_costate` rewritten so that nothing overflows: its ``(Vp q / b)^2`` is ``inf`` beyond
        ``q ~ 1e154``, while ``V_x`` falls like ``1/q`` and ``q V_x`` has a finite limit.
        """
        _, b, Vp, V, _, _ = self._k
        Vy = 1.0 / (Vp - V)
        k1 = (V * Vy) ** 2                                   # 1 - k of the quadratic's discriminant
        with np.errstate(over="ignore"):
            e = V / (Vp * q / b)                             # V / a; 0 at q = inf
        qVx = (b / Vp) * (1.0 + np.sqrt(k1 + (1.0 - k1) * e * e)) / (1.0 - e * e)
        Vx = qVx / q
        rho = np.hypot(Vx, Vy)
        return np.arctan2(Vx, Vy), rho, qVx / rho

    def _far_state(self, u, sig, s):
        """Region III's forward map :meth:`_state` in units of ``s``: ``X(q = u s, sigma) / s`` and the rotated direction."""
        _, _, _, V, _, om = self._k
        with np.errstate(over="ignore"):
            th = self._us_tributary(u * s)[0]
        Vs = V * sig / s
        r0, r1 = -Vs * np.sin(th), u - Vs * np.cos(th)
        D = om * sig
        c, sn = np.cos(D), np.sin(D)
        return np.stack([c * r0 + sn * r1, -sn * r0 + c * r1]), th + D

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
        _, _, _, V, _, om = self._k
        s = np.ldexp(1.0, np.frexp(np.maximum(X, Y))[1] - 1)   # <= max(X, Y) < 2 s
        t = np.stack([X / s, Y / s])
        u, sig = np.hypot(*t), np.arctan2(t[0], t[1]) / om
        with np.errstate(invalid="ignore", divide="ignore"):
            live = np.arange(u.size)
            for _ in range(iters):
                uu, ss, ssc, tt = u[live], sig[live], s[live], t[:, live]
                hu = 1e-7 * uu
                m = uu.size
                both, ang2 = self._far_state(np.concatenate([uu, uu + hu]), np.concatenate([ss, ss]),
                                             np.concatenate([ssc, ssc]))
                G, ang = both[:, :m], ang2[:m]
                F = G - tt
                conv = np.hypot(*F) <= 1e-15 * np.hypot(*tt)
                if conv.all():
                    break
                Fu = (both[:, m:] - G) / hu
                Fs = np.stack([om * G[1] - V / ssc * np.sin(ang), -om * G[0] - V / ssc * np.cos(ang)])
                det = Fu[0] * Fs[1] - Fu[1] * Fs[0]
                du = np.clip((F[0] * Fs[1] - F[1] * Fs[0]) / det, -0.1, 0.1)
                ds = np.clip((Fu[0] * F[1] - Fu[1] * F[0]) / det, -0.5, 0.5)
                du[conv | np.isnan(du)] = 0.0
                ds[conv | np.isnan(ds)] = 0.0
                u[live], sig[live] = uu - du, ss - ds
                live = live[~conv]
            G, ang = self._far_state(u, sig, s)
            with np.errstate(over="ignore"):
                q = u * s
            ok = (np.hypot(*(G - t)) <= 1e-12 * np.hypot(*t)) & (q >= fam.q_lo * (1 - 1e-12)) & (sig >= -1e-12)
            ok &= sig <= self._far_sigma_end(q) * (1 + 1e-9) + 1e-12
        return q, sig, ang, ok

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
        l, b, Vp, V, y_c, _ = self._k
        c = self.partition.classify(X, Y, margins=False)
        Vv = np.full(X.shape, np.nan)
        Gx, Gy = np.full(X.shape, np.nan), np.full(X.shape, np.nan)
        fam_code = np.full(X.shape, -1, np.int8)
        reg = c.region
        cap = reg == Region.CAPTURED
        Vv[cap], fam_code[cap] = 0.0, 0
        m = reg == Region.REGION_I
        tau = c.tau_straight[m]
        nx, ny = X[m], Y[m] - Vp * tau
        nrm = np.hypot(nx, ny)
        nx, ny = np.where(nrm > 0, nx / np.where(nrm > 0, nrm, 1), 0.0), np.where(nrm > 0, ny / np.where(nrm > 0, nrm, 1), 1.0)
        rho = 1.0 / (Vp * ny - V)
        Vv[m], Gx[m], Gy[m], fam_code[m] = tau, rho * nx, rho * ny, 1
        on_axis = (reg == Region.REGION_I) & (X == 0)
        Gx[on_axis] = 0.0
        m = reg == Region.US
        with np.errstate(over="ignore"):                  # inf beyond about (Vp - V) 1.8e308 on the axis
            Vv[m], Gx[m], Gy[m], fam_code[m] = (Y[m] - l) / (Vp - V), 0.0, 1.0 / (Vp - V), 2
        rot = np.flatnonzero((reg == Region.ROTATE) | (reg == Region.DS))
        if rot.size:
            T = np.stack([X[rot], Y[rot]])
            best = np.full(rot.size, np.inf)
            for data in self._tables:
                fam = data[0]
                q, sig, ok = self._invert(fam, data, T)
                val = np.where(ok, fam.V0(np.clip(q, fam.q_lo, fam.q_hi)) + sig, np.inf)
                better = val < best
                if better.any():
                    qq, ss = np.clip(q[better], fam.q_lo, fam.q_hi), sig[better]
                    _, ang = self._state(fam, qq, ss)
                    rr = fam.rho0(qq)
                    idx = rot[better]
                    Vv[idx], Gx[idx], Gy[idx] = val[better], rr * np.sin(ang), rr * np.cos(ang)
                    fam_code[idx] = np.where(reg[idx] == Region.DS, 6, fam.code)
                    best = np.minimum(best, val)
            # no table reached these far states: Region III beyond its table's last start; nearer in, an unresolved
            # state is the tables' own answer (the edges of the families beside the corner (0, y_c)) and stays one
            with np.errstate(over="ignore"):              # inf beyond 1.8e308: far
                miss = np.flatnonzero(~np.isfinite(best) & (np.hypot(X[rot], Y[rot]) > 0.5 * self.TABLE_RADIUS))
            if miss.size:
                idx = rot[miss]
                q, sig, ang, ok = self._invert_far(X[idx], Y[idx])
                idx, q, sig, ang = idx[ok], q[ok], sig[ok], ang[ok]
                fam = self.families[2]
                with np.errstate(over="ignore"):          # a capture time beyond the largest float is inf
                    Vv[idx] = fam.V0(q) + sig
                rr = self._us_tributary(q)[1]
                Gx[idx], Gy[idx] = rr * np.sin(ang), rr * np.cos(ang)
                fam_code[idx] = np.where(reg[idx] == Region.DS, 6, fam.code)
        unresolved = int((fam_code == -1).sum())
        if unresolved:
            warnings.warn(UnresolvedStateWarning(unresolved, fam_code.size), stacklevel=2)
        # the symmetries: x -> -x flips V_x, y -> -y flips V_y
        Gx = np.where(xf < 0, -Gx, Gx)
        Gy = np.where(yf < 0, -Gy, Gy)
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

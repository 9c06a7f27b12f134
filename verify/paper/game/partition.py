"""The partition of the reduced space (Fig. 2) and the pursuer's control at any state (Table 1).

A state is classified by inverting the straight retro-time paths exactly: the path from
the UP angle ``s`` reaches ``(x, y)`` at the retro-time ``tau`` solving
``x^2 + (y - Vp tau)^2 = (l - V tau)^2`` (Eq. (11); ``V`` the partition's evader speed),
and the state is in Region I iff the smaller root has ``V tau <= l`` (not past the
y-axis, Lemma 5), ``tau < tau_s(s)`` (before the switch, Lemma 6; the TS itself rotates,
as Theorem 5 (1a) says) and ``s <= S`` (from the usable part; the BS, ``s = S``, goes
straight — Theorem 5 leaves it unassigned). All three tests are polynomial in
``(x, y, tau)``; no angle is computed on the fast path.

The other quadrants follow by the symmetries of Eq. (1): ``x -> -x`` swaps ``u1`` and
``u2``; ``y -> -y`` (driving backwards) negates both. The x-axis beyond ``l`` is the
dispersal surface (rotating towards the front or towards the back tie there).

:meth:`Partition.perturbed` returns the partition with displaced boundaries (:class:`Perturbation`), against which
a sampled check measures its power (issue 15); without one the classifier is unchanged.
"""
from __future__ import annotations

import enum
import math
import operator
from dataclasses import dataclass, replace
from functools import cached_property

import numpy as np
from scipy.optimize import brentq

from verify.paper.params import GameParameters
from verify.paper.game.surfaces import SingularSurfaces

__all__ = ["Region", "Classification", "Partition", "Perturbation", "regions_of_quadrant_one", "table1_controls",
           "as_states", "real_array"]


class Region(enum.IntEnum):
    """Region codes of :meth:`Partition.classify` (``R_S`` = REGION_I | US; ``R_R`` = ROTATE)."""

    CAPTURED = 0   # |x| <= l: inside the capture disc (terminal)
    REGION_I = 1   # straight line (Table 1), including the segment Y of the y-axis below y_c
    US = 2         # universal surface: the y-axis beyond y_c, straight
    ROTATE = 3     # Regions II and III: rotate in place toward the evader
    DS = 4         # dispersal surface: the x-axis beyond l, randomized


# the codes as plain int8 for the hot paths (an Enum attribute lookup costs a microsecond, per call)
_CAPTURED, _I, _US, _ROTATE, _DS = (np.int8(r) for r in Region)

#: how close (relative) to a boundary a state must be for the classifier to say so
BOUNDARY_RTOL = 1e-12


def real_array(name: str, value) -> np.ndarray:
    """``value`` as a float array (its own shape; 0-d for a scalar), refusing what is not a real number.

    Ints, floats, numpy scalars and (nested) lists of them are accepted. Complex, bool, string and object arrays raise
    ``TypeError`` naming ``name``: converting them to float would drop an imaginary part with only a ComplexWarning,
    read a mask as coordinates, or parse text.
    """
    try:
        a = np.asarray(value)
    except ValueError as e:   # a ragged list
        raise ValueError(f"{name}: not an array of numbers ({e})") from None
    if a.dtype.kind not in "iuf":
        raise TypeError(f"{name}: must be real numbers (ints or floats), got an array of dtype {a.dtype}")
    return a.astype(float, copy=False)


def as_states(x, y) -> tuple[np.ndarray, np.ndarray]:
    """States ``(x, y)`` as float arrays broadcast to one shape (the answer's), each finite.

    Raises ``TypeError`` for a coordinate that is not real (:func:`real_array`), ``ValueError`` naming ``x, y`` for
    shapes that do not broadcast or a nan or infinite coordinate (which would otherwise fall through every test of
    the classifier into Region III, with controls).
    """
    x, y = real_array("x", x), real_array("y", y)
    if x.shape != y.shape:   # (broadcast_arrays returns arrays of one shape as they are)
        try:
            x, y = np.broadcast_arrays(x, y)
        except ValueError:
            raise ValueError(f"x, y: shapes {x.shape} and {y.shape} do not broadcast") from None
    bad = ~(np.isfinite(x) & np.isfinite(y))
    if np.count_nonzero(bad):
        i = np.unravel_index(int(np.argmax(bad)), bad.shape)
        at = f" at index {tuple(int(k) for k in i)}" if bad.ndim else ""
        raise ValueError(f"x, y: every state must be finite; {int(bad.sum())} of {bad.size} are not "
                         f"(the first{at}: ({x[i]}, {y[i]}))")
    return x, y


@dataclass(frozen=True)
class Classification:
    """The classifier's answer for an array of states (all arrays have the states' shape).

    ``u1``, ``u2`` are the pursuer's wheel speeds (``nan`` inside the disc and on the DS);
    ``near_boundary`` flags states within floating-point distance of a region boundary,
    where the answer follows the convention but a perturbation at rounding level could
    change it (``None`` from ``classify(..., margins=False)``); ``tau_straight`` is the retro-time of the straight path through the state
    (``nan`` outside Region I), which is the capture time there.
    """

    region: np.ndarray
    u1: np.ndarray
    u2: np.ndarray
    near_boundary: np.ndarray | None
    tau_straight: np.ndarray

    @property
    def straight(self) -> np.ndarray:
        """``R_S``: Region I or the US."""
        return (self.region == Region.REGION_I) | (self.region == Region.US)


def regions_of_quadrant_one(straight, X, Y, captured, y_c) -> np.ndarray:
    """Region codes from the quadrant-I test ``straight`` at ``(X, Y) = (|x|, |y|)`` and the axes' conventions.

    The y-axis is the US from ``y_c`` on (Region I's segment Y below), the x-axis beyond the disc is
    the DS, ``captured`` wins. ``y_c`` is a number or one per state. Shared by the state classifier
    and the image-based law (Theorem 3), which differ only in how they compute ``straight``.
    """
    on_y = (X == 0) & ~captured
    on_x = (Y == 0) & ~captured
    reg = np.where(straight, _I, _ROTATE)
    if np.count_nonzero(on_y):
        y_c_axis = y_c[on_y] if np.ndim(y_c) else y_c
        reg[on_y] = np.where(Y[on_y] >= y_c_axis, _US, _I)
    reg[on_x] = _DS
    reg[captured] = _CAPTURED
    return reg


def table1_controls(region, x, y, Vp: float) -> tuple[np.ndarray, np.ndarray]:
    """Table 1's wheel speeds ``(u1, u2)`` for region codes at states ``(x, y)`` (``nan`` in the disc and on the DS).

    Quadrant I: straight ``(Vp, Vp)`` in Region I and on the US, rotate ``(Vp, -Vp)`` elsewhere; the
    symmetries of Eq. (1): ``x < 0`` swaps the wheels, ``y < 0`` negates both.
    """
    q2 = np.where((region == _I) | (region == _US), Vp, -Vp)
    sy = np.where(y < 0, -1.0, 1.0)
    left = x < 0
    a = sy * np.where(left, q2, Vp)
    c = sy * np.where(left, Vp, q2)
    undefined = (region == _CAPTURED) | (region == _DS)
    a[undefined] = np.nan
    c[undefined] = np.nan
    return a, c


def _region_one(X, Y, l: float, b: float, Vp: float, V, margins: bool, b_sw: float | None = None,
                rv_up: float | None = None):
    """Region I of quadrant I at ``(X, Y)`` by the straight retro-time path through it (module docstring).

    Returns ``(inside, C, tau, m)``: the straight path from the UP reaches the state before the y-axis, before its
    switch and from the usable part; ``C = r^2 - l^2`` (``<= 0`` captured); its retro-time ``tau``; the smallest
    relative margin ``m`` of the four tests (``None`` unless ``margins``; ``nan`` where there is no straight path).
    ``b_sw`` (default ``b``) replaces ``b`` in the switch test (``tau_s`` scaled by ``b_sw / b``) and ``rv_up``
    (default ``V / Vp``) the bound ``cos S`` of the usable-part test: the displacements of :class:`Perturbation`.
    """
    rv = V / Vp if rv_up is None else rv_up
    if b_sw is None:
        b_sw = b
    # beyond about 1e154 the squares overflow to inf: C = inf (not captured) and disc = nan (no straight path) are right
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        r2 = X * X + Y * Y
        B = Y * Vp - l * V
        C = r2 - l * l
        disc = B * B - (Vp * Vp - V * V) * C
        tau = C / (B + np.sqrt(disc))                    # the smaller root, no cancellation (nan if disc < 0)
        reach = l - V * tau                              # >= 0: not past the y-axis (Lemma 5)
        Vp_tau = Vp * tau
        dy = Y - Vp_tau
        g_sw = b_sw * dy - Vp_tau * X                    # > 0: before the switch (the TS is 0)
        g_up = dy - rv * reach                           # >= 0: s <= S (the BS is 0)
        inside = (B > 0) & (reach >= 0) & (g_sw > 0) & (g_up >= 0)   # nan compares False
    if not margins:
        return inside, C, tau, None
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        s1 = 1.0 + X + Y
        m = np.abs(g_sw) / (s1 * s1 * max(l, b, 1.0))
        np.fmin(m, np.abs(g_up) / s1, out=m)              # fmin: a nan margin (no real root) must not hide the others
        np.fmin(m, np.abs(reach) / max(l, 1.0), out=m)
        m_disc = np.abs(disc) / (s1 ** 4 * max(l, b, 1.0) ** 2) * max(l, 1.0) ** 2
        # reach >= 0 confines Region I to r <= y_c = l Vp / V, so far out the sign of disc cannot change the answer, and
        # this margin, falling like 1 / r^2, flagged every state beyond r ~ 1e5 as near a boundary: it is dropped beyond
        # 1e4 y_c (kept unchanged nearer in, where it flags the corner (0, y_c), disc's double root, as the checks expect)
        y_c = l * Vp / V
        m_disc = np.where(r2 <= 1e8 * y_c * y_c, m_disc, np.nan)
        np.fmin(m, m_disc, out=m)
    return inside, C, tau, m


@dataclass(frozen=True)
class Perturbation:
    """Deliberately displaced boundaries of the partition, to measure the power of a sampled check (issue 15).

    In the polar description of Region I (``l < r < r_TS(phi)`` for ``phi`` below ``phi_TS``, ``l < r <= r_B(phi)`` up
    to ``S``), ``ts`` scales the TS radially by ``1 + ts`` and ``bs`` the BS by ``1 + bs``: on the angles of each
    surface a state is in Region I iff the state scaled by ``1/(1 + k)`` is, or lies in the capture disc. ``tau_s``
    moves the TS along the straight paths instead (the switching retro-time ``tau_s(s)`` of Lemma 6 scaled by
    ``1 + tau_s``); ``up`` rotates the BS (the usable-part bound ``cos S = rho_v`` scaled by ``1 + up``: the UP ends
    sooner); ``y_c`` moves the start of the US on the y-axis to ``y_c (1 + y_c)``. Negative values move a boundary the
    other way. The straight path (``tau_straight``, ``nan`` where none reaches a state) and the controls of each region
    are the partition's own.
    """

    ts: float = 0.0
    bs: float = 0.0
    y_c: float = 0.0
    tau_s: float = 0.0
    up: float = 0.0

    #: the displacements, for callers that try each in turn (the field names)
    KINDS = ("ts", "tau_s", "bs", "up", "y_c")
    #: each displacement that changes the partition, in words, with its field and sign (a check's power tries each;
    #: a negative ``up`` changes nothing: the straight paths from beyond ``S`` head into the capture disc)
    DISPLACEMENTS = {"TS scaled radially outward": ("ts", 1.0), "TS scaled radially inward": ("ts", -1.0),
                     "TS moved outward along the straight paths (tau_s scaled up)": ("tau_s", 1.0),
                     "TS moved inward along the straight paths (tau_s scaled down)": ("tau_s", -1.0),
                     "BS scaled radially outward": ("bs", 1.0), "BS scaled radially inward": ("bs", -1.0),
                     "BS rotated inward (the usable part's bound cos S scaled up)": ("up", 1.0),
                     "US start y_c moved up": ("y_c", 1.0), "US start y_c moved down": ("y_c", -1.0)}

    def __post_init__(self) -> None:
        for k in self.KINDS:
            v = getattr(self, k)
            if not (math.isfinite(v) and v > -1.0):
                raise ValueError(f"{k}: a relative shift must be finite and > -1, got {v}")

    def displace(self, surfaces: SingularSurfaces, X, Y, inside, m) -> None:
        """Region I (``inside``) and its margins ``m`` (or ``None``) at quadrant-I states, displaced in place."""
        S = surfaces
        b_sw = S.b * (1.0 + self.tau_s) if self.tau_s else None
        rv_up = S.rho_v * (1.0 + self.up) if self.up else None
        if b_sw is not None or rv_up is not None:
            ins, _, _, mk = _region_one(X, Y, S.l, S.b, S.Vp, S.speed, m is not None, b_sw, rv_up)
            inside[...] = ins
            if m is not None:
                m[...] = mk
        if not (self.ts or self.bs):
            return
        phi = np.arctan2(X, Y)
        for k, w in ((self.ts, phi < S.phi_TS), (self.bs, (phi >= S.phi_TS) & (phi <= S.usable_part_angle))):
            if not k or not w.any():
                continue
            ins, C, _, mk = _region_one(X[w] / (1.0 + k), Y[w] / (1.0 + k), S.l, S.b, S.Vp, S.speed, m is not None,
                                        b_sw, rv_up)
            inside[w] = ins | (C <= 0)
            if m is not None:
                m[w] = mk


@dataclass(frozen=True)
class Partition:
    """``P(V)``: the partition for the robot of ``params`` against an evader of maximum speed ``V``.

    ``perturbation`` (default ``None``: the partition itself) displaces its boundaries (:meth:`perturbed`).
    """

    surfaces: SingularSurfaces
    perturbation: Perturbation | None = None

    @classmethod
    def from_params(cls, params: GameParameters, speed: float | None = None) -> "Partition":
        """``P(speed)``; ``speed`` defaults to ``Ve_max``."""
        return cls(SingularSurfaces.from_params(params, speed))

    def perturbed(self, **shifts: float) -> "Partition":
        """A copy with displaced boundaries: the keywords of :class:`Perturbation` (``ts``, ``bs``: the TS, the BS
        scaled radially by ``1 + ts``, ``1 + bs``; ``tau_s``: the TS moved along the straight paths; ``up``: the BS
        rotated; ``y_c``: the US starting at ``y_c (1 + y_c)``). All zero classifies as this partition, bit for bit.
        A perturbed partition classifies at its own speed only (``classify(..., speed=None)``).

        For a sampled check's power: the smallest displacement of a boundary its sample detects."""
        return replace(self, perturbation=Perturbation(**{k: float(v) for k, v in shifts.items()}))

    @property
    def speed(self) -> float:
        """The evader speed this partition is built for."""
        return self.surfaces.speed

    @cached_property
    def _c(self):
        S = self.surfaces
        return S.l, S.b, S.Vp, S.speed, S.y_c

    # ----- quadrant I, fast path ---------------------------------------------------------------
    def _quadrant_one(self, X: np.ndarray, Y: np.ndarray, V=None, margins: bool = False):
        """The regions at quadrant-I states ``(X, Y) = (|x|, |y|)`` (float arrays, finite; not checked):
        ``(region, tau, captured, y_c, m)``, with ``tau`` the straight path's retro-time (meaningful in Region I only),
        ``y_c`` the US's start used and ``m`` the margins (``None`` unless ``margins``). ``V`` as in
        :meth:`_classify_block`. :meth:`classify` without its checks and controls, for the synthesis's hot path."""
        l, b, Vp, V0, y_c = self._c
        if V is None:
            V = V0
        else:
            y_c = l * Vp / V
        inside, C, tau, m = _region_one(X, Y, l, b, Vp, V, margins)
        pt = self.perturbation
        if pt is not None:
            pt.displace(self.surfaces, X, Y, inside, m)
            y_c = y_c * (1.0 + pt.y_c)
        captured = C <= 0
        return regions_of_quadrant_one(inside, X, Y, captured, y_c), tau, captured, y_c, m

    def _classify_block(self, x: np.ndarray, y: np.ndarray, region, u1, u2, near, tau_out, V=None) -> None:
        """Classify one contiguous block into the output slices (in place; one pass of temporaries).

        ``V`` (an array like ``x``) classifies each state in the partition of its own evader speed;
        ``near`` ``None`` skips the boundary margins (half the work, for callers that need only the controls).
        """
        tol = BOUNDARY_RTOL
        X, Y = np.abs(x), np.abs(y)
        reg, tau, captured, y_c, m = self._quadrant_one(X, Y, V, near is not None)
        l, Vp = self._c[0], self._c[2]
        region[...] = reg
        u1[...], u2[...] = table1_controls(reg, x, y, Vp)
        tau[reg != _I] = np.nan
        tau_out[...] = tau
        if near is None:
            return
        on_y = (X == 0) & ~captured
        on_x = (Y == 0) & ~captured
        nb = (m <= tol) & ~on_y & ~on_x                      # nan margins (no straight path) compare False
        nb |= (X <= tol * (1 + Y)) & ~on_y
        nb |= (Y <= tol * (1 + X)) & ~on_x
        with np.errstate(over="ignore"):                     # inf beyond about 1e154: not near the circle
            nb |= np.abs(np.sqrt(X * X + Y * Y) - l) <= tol * (1 + l)
        y_c_axis = y_c[on_y] if np.ndim(y_c) else y_c
        nb[on_y] |= np.abs(Y[on_y] - y_c_axis) <= tol * (1 + y_c_axis)
        near[...] = nb

    def classify(self, x, y, block: int = 1 << 16, speed=None, margins: bool = True) -> Classification:
        """Classify states ``(x, y)`` in the whole plane.

        Parameters
        ----------
        x, y : array_like of real numbers, broadcastable to one shape ``shape`` (0-d for scalars)
            The states; every one finite. Ints, floats, numpy scalars and lists are read as floats; complex, bool,
            string and object arrays raise ``TypeError`` naming the argument; nan or infinite states, and shapes that
            do not broadcast, raise ``ValueError`` (:func:`as_states`). ``-0.0`` is ``0.0``: the axes' conventions
            hold on both sides of zero. Any finite magnitude is classified (far states are in Regions II/III,
            the US or the DS; Region I lies within ``r <= y_c``).
        block : int, >= 1
            States per cache-sized block of work.
        speed : array_like of real numbers, broadcastable with ``x``, each in ``(0, Vp_max)``, optional
            Classify every state in the partition of its own evader speed instead (``Pi_P(Ve(t))`` with a continuously
            varying speed).
        margins : bool
            ``False`` skips the boundary-margin test (``near`` is then ``None``): the strategies need only the region
            and the controls, and the simulator asks for them at millions of trial states.

        Returns
        -------
        Classification
            Every array of shape ``shape`` (``near_boundary`` ``None`` without margins).

        Conventions on the boundaries: the capture circle ``|x| = l`` is captured (and so is its inside, where the
        controls are ``nan``: the game is over); the TS rotates (Theorem 5 (1a)); the BS and the segment Y of the y-axis
        go straight; the US goes straight; the x-axis beyond ``l`` is the DS.
        """
        try:
            block = operator.index(block)
        except TypeError:
            raise TypeError(f"block: must be an integer, got {block!r}") from None
        if block < 1:
            raise ValueError(f"block: must be >= 1, got {block}")   # 0 failed in range(), < 0 returned np.empty
        x, y = as_states(x, y)
        if speed is not None:
            if self.perturbation is not None:
                raise ValueError("speed: a perturbed partition classifies at its own speed only")
            sp = real_array("speed", speed)
            try:
                x, y, sp = np.broadcast_arrays(x, y, sp)
            except ValueError:
                raise ValueError(f"speed: shape {sp.shape} does not broadcast with the states' {x.shape}") from None
            if not np.all((sp > 0) & (sp < self.surfaces.Vp)):
                raise ValueError(f"speed: every speed must lie in (0, Vp_max = {self.surfaces.Vp})")
            spf = np.ascontiguousarray(sp).ravel()
        else:
            spf = None
        shape = x.shape
        xf, yf = np.ascontiguousarray(x).ravel(), np.ascontiguousarray(y).ravel()
        n = xf.size
        region = np.empty(n, np.int8)
        u1, u2, tau = np.empty(n), np.empty(n), np.empty(n)
        near = np.empty(n, bool) if margins else None
        for k in range(0, n, block):
            sl = slice(k, min(n, k + block))
            self._classify_block(xf[sl], yf[sl], region[sl], u1[sl], u2[sl], near[sl] if margins else None, tau[sl],
                                 None if spf is None else spf[sl])
        return Classification(region.reshape(shape), u1.reshape(shape), u2.reshape(shape),
                              near.reshape(shape) if margins else None, tau.reshape(shape))

    def ds_controls(self, x, toward_front) -> tuple[np.ndarray, np.ndarray]:
        """The two rotations tied on the DS: toward the front (``toward_front=True``) or the back.

        On the positive x-axis, turning clockwise brings the evader ahead (then drive forward),
        counter-clockwise brings it behind (then drive backward); mirrored for ``x < 0``.
        """
        Vp = self.surfaces.Vp
        x, front = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(toward_front, dtype=bool))
        u1 = np.where(front, Vp, -Vp)
        u2 = -u1
        left = x < 0
        return np.where(left, u2, u1), np.where(left, u1, u2)

    def choose_on_ds(self, x, region, u1, u2, rng) -> tuple[np.ndarray, np.ndarray]:
        """``(u1, u2)`` with a random one of the two tied rotations (:meth:`ds_controls`) drawn from ``rng`` on the DS."""
        u1, u2 = np.array(u1, dtype=float), np.array(u2, dtype=float)
        ds = region == _DS
        if ds.any():
            xs = np.broadcast_to(np.asarray(x, float), region.shape)[ds]
            u1[ds], u2[ds] = self.ds_controls(xs, rng.random(int(ds.sum())) < 0.5)
        return u1, u2

    # ----- the plain baseline: one root solve per state -----------------------------------------
    def classify_baseline(self, x: float, y: float) -> Region:
        """Classify one state by polar angle against ``r_TS(phi)`` (a scalar root solve) and ``r_B(phi)``.

        Independent of :meth:`classify`'s inversion; used to cross-check it and as the
        benchmark baseline. ``x``, ``y``: one real, finite state (``TypeError`` / ``ValueError`` as in :meth:`classify`).
        """
        if self.perturbation is not None:
            raise ValueError("classify_baseline: the baseline is the unperturbed partition's (it has no perturbation)")
        S = self.surfaces
        l, _, _, _, y_c = self._c
        xa, ya = real_array("x", x), real_array("y", y)   # float() of a numpy complex drops its imaginary part
        if xa.ndim or ya.ndim:
            raise ValueError(f"x, y: one state (two scalars), got shapes {xa.shape} and {ya.shape}")
        X, Y = abs(float(xa)), abs(float(ya))
        if not (math.isfinite(X) and math.isfinite(Y)):   # nan compared False with every bound and came out ROTATE
            raise ValueError(f"x, y: the state must be finite, got ({x}, {y})")
        r = math.hypot(X, Y)
        if r <= l:
            return Region.CAPTURED
        if X == 0:
            return Region.US if Y >= y_c else Region.REGION_I
        if Y == 0:
            return Region.DS
        ph = math.atan2(X, Y)
        if ph < S.phi_TS:
            sv = brentq(lambda q: float(S.ts_angle(q)) - ph, S.s_c, S.usable_part_angle, xtol=1e-15, rtol=1e-15)
            tx, ty = S.transition_surface(sv)
            return Region.REGION_I if r < math.hypot(float(tx), float(ty)) else Region.ROTATE
        if ph <= S.usable_part_angle:
            return Region.REGION_I if r <= float(S.barrier_radius(ph)) else Region.ROTATE
        return Region.ROTATE

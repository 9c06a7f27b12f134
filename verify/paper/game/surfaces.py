"""The singular surfaces of the first quadrant for given parameters (Fig. 2(a), Appendix A).

Everything is the lambdified output of :mod:`derivations`: the usable part (angle ``S``),
the straight retro-time paths (Eq. (11)), the transition surface (Eq. (9), ``s`` in
``(s_c, S]``), the barrier (Lemma 7, from the BUP to the TS end point at ``phi_TS``) and the
universal surface (the y-axis beyond ``y_c``, Lemma 5). Polar angles ``phi`` are measured
clockwise from the positive y-axis, ``phi = atan2(x, y)``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import mpmath
import numpy as np
import sympy as sp

from derivations.paths import barrier, transition_surface
from derivations.printed import quartic_A2
from derivations.symbols import Ve, Vp, b, l, phi, r as r_sym, rho_v, s
from verify.paper.params import GameParameters, barrier_closes, switch_limit_angle, usable_part_angle

__all__ = ["SingularSurfaces", "quartic_coefficients", "quartic_value", "quartic_positive_roots", "smallest_positive_root",
           "root_condition", "ROOT_RTOL", "ROOT_ERROR_FACTOR"]

FloatArray = np.ndarray


@dataclass(frozen=True)
class SingularSurfaces:
    """The surfaces of the partition ``P(V)`` for the robot of ``params`` against an evader of speed ``V``.

    Build with :meth:`from_params`. ``speed`` is the evader speed the partition is built
    for (``Ve_max`` for ``P(Ve_max)``, the lower ``Ve`` for ``P(Ve)``).
    """

    l: float
    b: float
    Vp: float
    speed: float

    @classmethod
    def from_params(cls, params: GameParameters, speed: float | None = None) -> "SingularSurfaces":
        """Surfaces of ``P(speed)`` (default ``P(Ve_max)``); ``0 < speed < Vp_max``."""
        speed = params.Ve_max if speed is None else float(speed)
        if not 0 < speed < params.Vp_max:
            raise ValueError(f"speed: must satisfy 0 < speed < Vp_max = {params.Vp_max}, got {speed}")
        return cls(params.l, params.b, params.Vp_max, speed)

    # ----- scalars ----------------------------------------------------------------------------
    @property
    def rho_v(self) -> float:
        """``speed / Vp_max`` (Eq. (3) for this partition)."""
        return self.speed / self.Vp

    @property
    def usable_part_angle(self) -> float:
        """``S = arccos(rho_v)``: the BUP angle (Sec. 4.2)."""
        return usable_part_angle(self.rho_v)

    @property
    def s_c(self) -> float:
        """``atan(rho_v rho_d)``: the last UP angle whose path reaches the y-axis (Lemma 8)."""
        return switch_limit_angle(self.rho_v, self.b / self.l)

    @property
    def y_c(self) -> float:
        """``l / rho_v``: where the US starts (Lemma 5)."""
        return self.l / self.rho_v

    @property
    def barrier_closes(self) -> bool:
        """Lemma 7: the barrier meets the y-axis, so capture is not possible everywhere."""
        return barrier_closes(self.rho_v, self.b / self.l)

    def tau_s(self, s_: FloatArray) -> FloatArray:
        """Switching retro-time ``b cos s / (Vp sin s)`` (Lemma 6), quadrant I."""
        return self.b * np.cos(s_) / (self.Vp * np.sin(s_))

    # ----- the curves -------------------------------------------------------------------------
    @cached_property
    def _num(self) -> dict:
        return {l: self.l, b: self.b, Vp: self.Vp, Ve: self.speed, rho_v: self.rho_v}

    @cached_property
    def _ts(self):
        T = transition_surface()
        return (sp.lambdify(s, T.x.subs(self._num), "numpy"), sp.lambdify(s, T.y.subs(self._num), "numpy"))

    def transition_surface(self, s_: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Eq. (9) at UP angles ``s`` (array), quadrant I: ``(x, y)`` of the TS points."""
        fx, fy = self._ts
        s_ = np.asarray(s_, dtype=float)
        return self._as_shape(fx(s_), s_), self._as_shape(fy(s_), s_)

    @staticmethod
    def _as_shape(v, s_: np.ndarray) -> np.ndarray:
        """A lambdified curve's value at ``s_`` as a new float array of its shape (a constant expression returns a
        number); a new array of that shape, as it usually returns, as it is (the synthesis evaluates the TS on one or
        two points at a time, where the copy cost as much as the curve)."""
        if type(v) is np.ndarray and v.dtype == np.float64 and v.shape == s_.shape and v is not s_:
            return v
        return np.broadcast_to(v, s_.shape).astype(float)

    def ts_angle(self, s_: FloatArray) -> FloatArray:
        """Polar angle of the TS point of parameter ``s``."""
        x, y = self.transition_surface(s_)
        return np.arctan2(x, y)

    @cached_property
    def barrier_end(self) -> tuple[float, float]:
        """The TS/BS junction ``(x(S), y(S))`` (Eq. (9) at ``s = S``)."""
        B = barrier()
        return tuple(float(e.subs(self._num)) for e in B.end)

    @property
    def bup(self) -> tuple[float, float]:
        """The boundary of the usable part ``(l sin S, l cos S)``."""
        S = self.usable_part_angle
        return (self.l * math.sin(S), self.l * math.cos(S))

    @property
    def phi_TS(self) -> float:
        """Polar angle of the TS/BS junction (Note 2, Sec. 6.3)."""
        return math.atan2(*self.barrier_end)

    @cached_property
    def _rb(self):
        return sp.lambdify(phi, barrier().radius.subs(self._num), "numpy")

    def barrier_radius(self, phi_: FloatArray) -> FloatArray:
        """``r_B(phi)`` (Lemma 11, Eq. (A.3)) for ``phi`` in ``[phi_TS, S]``."""
        return np.asarray(self._rb(np.asarray(phi_, dtype=float)), dtype=float)

    def ts_parameter(self, phi_: FloatArray, iterations: int = 60) -> FloatArray:
        """The UP angle ``s`` in ``[s_c, S]`` whose TS point has polar angle ``phi`` (vectorized bisection).

        The TS angle increases from 0 at ``s_c`` to ``phi_TS`` at ``S`` (checked at build);
        ``phi`` outside ``[0, phi_TS]`` gives ``nan``.
        """
        phi_ = np.asarray(phi_, dtype=float)
        lo = np.full(phi_.shape, self.s_c)
        hi = np.full(phi_.shape, self.usable_part_angle)
        for _ in range(iterations):
            mid = 0.5 * (lo + hi)
            below = self.ts_angle(mid) < phi_
            lo = np.where(below, mid, lo)
            hi = np.where(below, hi, mid)
        out = 0.5 * (lo + hi)
        return np.where((phi_ >= 0) & (phi_ <= self.phi_TS), out, np.nan)

    def ts_radius(self, phi_: FloatArray) -> FloatArray:
        """``r_TS(phi)``: the radius of the TS on the ray of angle ``phi`` in ``[0, phi_TS]``."""
        x, y = self.transition_surface(self.ts_parameter(phi_))
        return np.hypot(x, y)

    def curves(self, n: int = 200, extent: float | None = None) -> dict[str, list[tuple[FloatArray, FloatArray]]]:
        """Every singular surface as sampled curves in all four quadrants (mirrored by the symmetries of Eq. (1)).

        Keys ``UP``, ``TS``, ``BS``, ``US``, ``DS``; each value is a list of ``(x, y)`` arrays
        (shape ``(n,)``), one per quadrant (the axes' surfaces: one per half-axis).
        ``extent`` (default ``4 y_c``) bounds the unbounded US and DS.
        """
        extent = 4 * self.y_c if extent is None else extent
        S = self.usable_part_angle
        up = np.linspace(0, S, n)
        q1 = {"UP": (self.l * np.sin(up), self.l * np.cos(up)),
              "TS": self.transition_surface(np.linspace(self.s_c, S, n)),
              "BS": (np.linspace(self.bup[0], self.barrier_end[0], n), np.linspace(self.bup[1], self.barrier_end[1], n))}
        out = {k: [(sx * v[0], sy * v[1]) for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1))] for k, v in q1.items()}
        t = np.linspace(self.y_c, extent, n)
        out["US"] = [(np.zeros(n), t), (np.zeros(n), -t)]
        t = np.linspace(self.l, extent, n)
        out["DS"] = [(t, np.zeros(n)), (-t, np.zeros(n))]
        return out

    def ts_angle_is_monotone(self, n: int = 4001) -> bool:
        """Whether the TS angle increases strictly with ``s`` on ``(s_c, S]`` (sampled; the bisection needs it)."""
        a = self.ts_angle(np.linspace(self.s_c, self.usable_part_angle, n)[1:])
        return bool(np.all(np.diff(a) > 0))


def quartic_coefficients(surfaces: SingularSurfaces, phi_: FloatArray) -> FloatArray:
    """Coefficients (highest power first) of ``F_phi(r)`` (Eq. (A.2)) at angles ``phi``; shape ``(5,) + phi.shape``.

    Taken from the printed (A.2), which the ``lemma-10`` check proves identical to the
    elimination of ``s`` from Eq. (9).
    """
    key = (surfaces.l, surfaces.b, surfaces.rho_v)
    fns = _QUARTIC_CACHE.get(key)
    if fns is None:
        F = sp.Poly(sp.expand(quartic_A2().subs({l: surfaces.l, b: surfaces.b, rho_v: surfaces.rho_v})), r_sym)
        fns = [sp.lambdify(phi, c, "numpy") for c in F.all_coeffs()]
        _QUARTIC_CACHE[key] = fns
    phi_ = np.asarray(phi_, dtype=float)
    return np.stack([np.broadcast_to(np.asarray(f(phi_), dtype=float), phi_.shape) for f in fns])


_QUARTIC_CACHE: dict = {}


def quartic_value(surfaces: SingularSurfaces, r_: FloatArray, phi_: FloatArray) -> FloatArray:
    """``F(r, phi)`` of Eq. (A.2), vectorized (Horner in ``r``)."""
    c = quartic_coefficients(surfaces, phi_)
    r_ = np.asarray(r_, dtype=float)
    out = np.zeros(np.broadcast(r_, c[0]).shape)
    for ck in c:
        out = out * r_ + ck
    return out


def _mp_quartic(surfaces: SingularSurfaces):
    key = ("mp", surfaces.l, surfaces.b, surfaces.rho_v)
    fns = _QUARTIC_CACHE.get(key)
    if fns is None:
        ex = {l: sp.Rational(repr(surfaces.l)), b: sp.Rational(repr(surfaces.b)), rho_v: sp.nsimplify(surfaces.rho_v)}
        F = sp.Poly(sp.expand(quartic_A2().subs(ex)), r_sym)
        fns = [sp.lambdify(phi, c, "mpmath") for c in F.all_coeffs()]
        _QUARTIC_CACHE[key] = fns
    return fns


def quartic_positive_roots(surfaces: SingularSurfaces, phi_: float, precise: bool = False) -> np.ndarray:
    """The set ``R_phi`` of Observation 6.2: the positive real roots of ``F_phi``, sorted.

    By default the NumPy companion matrix (one Newton polish). ``precise=True`` evaluates the
    coefficients and the roots with 60-digit mpmath, for angles where two roots nearly
    coincide (``phi -> 0``: the TS root and the next one both tend to ``y_c``), where float64
    coefficients alone move the roots by ``~sqrt(eps)``.
    """
    if precise:
        with mpmath.workdps(60):
            cs = [f(mpmath.mpf(float(phi_))) for f in _mp_quartic(surfaces)]
            roots = mpmath.polyroots(cs, maxsteps=600, extraprec=600)
            real = sorted(float(z.real) for z in roots if abs(z.imag) <= mpmath.mpf(10) ** -40 * (1 + abs(z)) and z.real > 0)
        return np.array(real)
    c = quartic_coefficients(surfaces, np.array(float(phi_)))
    if abs(c[0]) < 1e-6 * np.max(np.abs(c)):
        # tiny leading coefficient (phi near 0): the companion matrix loses the small roots; use mpmath
        with mpmath.workdps(60):
            roots = np.array([complex(z) for z in mpmath.polyroots([mpmath.mpf(float(v)) for v in c],
                                                                     maxsteps=400, extraprec=400)])
    else:
        roots = np.roots(c)
    real = roots[np.abs(roots.imag) <= 1e-9 * (1 + np.abs(roots))].real
    real = real[real > 0]
    # one Newton polish step per root against the real polynomial
    d = np.polyder(c)
    real = real - np.polyval(c, real) / np.polyval(d, real)
    return np.sort(real)


#: the relative accuracy ``r_phi`` must have: a tenth of the ``1e-12 r`` band next to it that the claims leave out as
#: rounding (:func:`smallest_positive_root` re-solves in 60 digits where the float root's estimated error exceeds it)
ROOT_RTOL = 1e-13
#: the float root's error estimate, ``ROOT_ERROR_FACTOR kappa eps``, empirical: the coefficients' own rounding
#: (formulas with cancellation) made the observed error up to about 6.4 times the first-order ``kappa eps`` (measured
#: against Arb at the edge parameters p11, phi = 1e-4: 5.5e-12 against 8.6e-13); min-root-vs-arb polices it (an
#: angle off Arb beyond ROOT_RTOL without the re-solve fails the claim)
ROOT_ERROR_FACTOR = 8.0


def root_condition(coefficients: FloatArray, r: float) -> float:
    """The relative condition number of the simple root ``r`` of the polynomial (coefficients highest power first)
    under relative perturbations of its coefficients: ``sum |c_k| r^k / (|p'(r)| r)`` (``inf`` at a multiple root)."""
    c = np.asarray(coefficients, dtype=float)
    dp = abs(float(np.polyval(np.polyder(c), r)))
    return float(np.polyval(np.abs(c), abs(r))) / (dp * abs(r)) if dp > 0 and r != 0 else math.inf


def smallest_positive_root(surfaces: SingularSurfaces, phi_: FloatArray, fallbacks: dict | None = None) -> FloatArray:
    """``r_phi = min R_phi`` (Lemma 4): the smallest positive root of ``F_phi`` (Eq. (A.2)) at each angle.

    Computed from the quartic alone (it does not consult the TS). Per distinct angle:
    :func:`quartic_positive_roots`, redone with 60-digit mpmath where two roots nearly coincide
    (relative gap below ``1e-3``: ``phi -> 0``, where the TS root and the next tend to ``y_c``), where
    the float64 search finds fewer than three below ``phi = 1e-3`` (it may lose that pair) or none, and where the
    smallest root is ill-conditioned (its estimated error ``ROOT_ERROR_FACTOR`` :func:`root_condition` ``eps``
    exceeds :data:`ROOT_RTOL`: the pair's gap alone missed it at edge parameters).
    ``nan`` where ``R_phi`` is empty.

    Parameters
    ----------
    surfaces : SingularSurfaces
        The game's surfaces (``l``, ``b``, ``rho_v``).
    phi_ : array_like
        The angles.
    fallbacks : dict, optional
        Where given, the 60-digit re-solves are counted in it per distinct angle and reason: ``"empty"``, ``"few"``
        (fewer than three roots below ``phi = 1e-3``), ``"clustered"`` or ``"ill-conditioned"``.

    Returns
    -------
    numpy.ndarray
        ``r_phi``, the shape of ``phi_``.
    """
    phi_ = np.asarray(phi_, dtype=float)
    uniq, inv = np.unique(phi_.ravel(), return_inverse=True)
    out = np.full(uniq.shape, np.nan)
    C = quartic_coefficients(surfaces, uniq)   # once, vectorized: the conditioning clause reads them per angle
    for i, p in enumerate(uniq):
        R = quartic_positive_roots(surfaces, p)
        # near phi = 0 the TS root and the next nearly coincide: float64 may lose the pair (finding one root, not three)
        clustered = (len(R) > 1 and np.min(np.diff(R) / R[1:]) < 1e-3)
        ill = len(R) > 0 and ROOT_ERROR_FACTOR * root_condition(C[:, i], R[0]) * np.finfo(float).eps > ROOT_RTOL
        if len(R) == 0 or (len(R) < 3 and p < 1e-3) or clustered or ill:
            if fallbacks is not None:     # the reason from the condition's own clauses (no second threshold)
                why = ("empty" if len(R) == 0 else "few" if len(R) < 3 and p < 1e-3 else "clustered" if clustered
                       else "ill-conditioned")
                fallbacks[why] = fallbacks.get(why, 0) + 1
            R = quartic_positive_roots(surfaces, p, precise=True)
        if len(R):
            out[i] = R[0]
    return out[inv].reshape(phi_.shape)

"""Physical catadioptric cameras, built from their mirror surfaces and projected by actual reflection.

Frame (Sec. 6.2): the mirror's (outer) focus ``F1`` is the origin, the axis is ``z``, the world
(the reduced space ``z = z0``) is below. Each mirror is a surface of revolution ``z = h(R)``,
``R = sqrt(x^2 + y^2)``, convex side down, facing the camera:

* :class:`ParabolicMirror` — the paraboloid with focus at the origin and vertex ``(0, 0, -f)``,
  ``h(R) = R^2/(4f) - f``; ``f`` is the focus-to-vertex distance. The camera is orthographic,
  looking up along the axis with unit magnification: the image of a mirror point is its ``(x, y)``.
* :class:`HyperbolicMirror` — the sheet around ``F1`` of the two-sheeted hyperboloid with foci
  ``F1 = 0`` and ``F2 = (0, 0, -d)`` (``d = 2c`` the distance between the foci), semi-axes
  ``a_h, b_h`` (``c^2 = a_h^2 + b_h^2``): ``h(R) = -c + a_h sqrt(1 + R^2/b_h^2)``. The camera is a
  pinhole at ``F2`` looking up, focal length ``focal`` (default ``d``, the image plane through
  ``F1``): the image of a mirror point ``M`` is ``focal (M_x, M_y)/(M_z + d)``.

How the Sec. 6.1 table's symbols map to these (worked out from its formulas, which are those of
the unified model of Geyer and Daniilidis): ``d`` is the distance between the foci (mirror focus to
the pinhole), and ``d_fv`` is ``p``, a quarter of the latus rectum, ``p = b_h^2 / (2 a_h)``. For the
parabola ``p = f`` *is* the focus-to-vertex distance, as the paper says; for the hyperbola the
focus-to-vertex distance is ``c - a_h = (d + 2p - sqrt(d^2 + 4p^2)) / 2 < p``.

:meth:`Mirror.trace` does not use the focal property: for each world point it finds, in the
meridian plane through the point (a 1-D root in the radial coordinate ``t`` of the mirror point,
by symmetry), the mirror point whose reflected ray (angle of incidence = angle of reflection
about the surface normal) passes through the camera's centre (pinhole) or runs along the axis
(orthographic), by a vectorized bracketing scan followed by bisection.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp
from scipy.optimize import minimize_scalar

from verify.paper.params import ParameterError
from verify.paper.image.projection import project_points

__all__ = ["Mirror", "ParabolicMirror", "HyperbolicMirror", "TraceResult", "fit_scale", "fit_xi",
           "reflection_defects", "hyperbolic_closed_form"]


def _pos(name: str, v) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)) or not math.isfinite(float(v)) or float(v) <= 0:
        raise ParameterError(f"{name}: must be a finite number > 0, got {v!r}")
    return float(v)


@dataclass(frozen=True)
class TraceResult:
    """A ray trace: the mirror points ``(N, 3)``, the camera image ``(N, 2)`` and the 2-D residual at the root.

    Rows where no reflecting mirror point was found are ``nan``.
    """

    mirror_points: np.ndarray
    image: np.ndarray
    residual: np.ndarray

    @property
    def ok(self) -> np.ndarray:
        """Rows with a mirror point."""
        return np.isfinite(self.image).all(axis=-1)


class Mirror:
    """A mirror of revolution about the ``z``-axis with a camera below it (see the module docstring)."""

    #: the camera centre on the axis (pinhole) or ``None`` (orthographic, looking up)
    camera_z: float | None = None

    def h(self, R):
        """Height ``z = h(R)`` of the surface at radial coordinate ``R``."""
        raise NotImplementedError

    def dh(self, R):
        """Slope ``h'(R)``."""
        raise NotImplementedError

    @property
    def length_scale(self) -> float:
        """A length of the mirror's size (for the root bracket)."""
        raise NotImplementedError

    def camera_image(self, M: np.ndarray) -> np.ndarray:
        """Image coordinates ``(N, 2)`` of mirror points ``M`` ``(N, 3)`` in the camera."""
        raise NotImplementedError

    # ----- reflection in the meridian plane ---------------------------------------------------
    def _residual(self, t, Rp, zp):
        """2-D cross product of the reflected direction with the direction to the camera, and their dot product."""
        mz = self.h(t)
        iR, iz = t - Rp, mz - zp
        ni = np.hypot(iR, iz)
        iR, iz = iR / ni, iz / ni
        s = self.dh(t)
        nn = np.sqrt(1 + s * s)
        nR, nz = -s / nn, 1 / nn
        dot = iR * nR + iz * nz
        rR, rz = iR - 2 * dot * nR, iz - 2 * dot * nz
        if self.camera_z is None:
            wR, wz = np.zeros_like(t), -np.ones_like(t)
        else:
            wR, wz = -t, self.camera_z - mz
            nw = np.hypot(wR, wz)
            wR, wz = wR / nw, wz / nw
        return rR * wz - rz * wR, rR * wR + rz * wz

    def trace(self, points, grid: int = 600, iterations: int = 100) -> TraceResult:
        """Project world points by reflection off the mirror into the camera.

        Parameters
        ----------
        points : array_like, shape (N, 3)
            World points in the mirror frame; points on the axis (``R = 0``) map to the image centre.
        grid : int
            Samples of the radial coordinate used to bracket the root (geometric spacing).
        iterations : int
            Bisection steps.

        Returns
        -------
        TraceResult
        """
        P = np.atleast_2d(np.asarray(points, dtype=float))
        Rp = np.hypot(P[:, 0], P[:, 1])
        zp = P[:, 2]
        L = self.length_scale
        tg = np.concatenate([[0.0], L * np.geomspace(1e-7, 200.0, grid - 1)])
        with np.errstate(divide="ignore", invalid="ignore"):
            F, D = self._residual(tg[None, :], Rp[:, None], zp[:, None])
        change = (np.sign(F[:, :-1]) * np.sign(F[:, 1:]) <= 0) & (D[:, :-1] > 0) & (D[:, 1:] > 0)
        has = change.any(axis=1)
        k = np.argmax(change, axis=1)
        lo, hi = tg[k], tg[k + 1]
        flo = F[np.arange(len(k)), k]
        for _ in range(iterations):
            mid = 0.5 * (lo + hi)
            fm, _d = self._residual(mid, Rp, zp)
            same = np.sign(fm) == np.sign(flo)
            lo, flo = np.where(same, mid, lo), np.where(same, fm, flo)
            hi = np.where(same, hi, mid)
        t = 0.5 * (lo + hi)
        res, _d = self._residual(t, Rp, zp)
        axis = Rp == 0
        t = np.where(axis, 0.0, np.where(has, t, np.nan))
        with np.errstate(divide="ignore", invalid="ignore"):
            ex, ey = np.where(axis, 0.0, P[:, 0] / Rp), np.where(axis, 0.0, P[:, 1] / Rp)
        M = np.stack([t * ex, t * ey, self.h(t)], axis=-1)
        img = self.camera_image(M)
        return TraceResult(M, img, np.where(axis, 0.0, np.where(has, res, np.nan)))

    def xi_exact(self) -> float:
        """The unified model's ``xi`` of this mirror (closed form)."""
        raise NotImplementedError


@dataclass(frozen=True)
class ParabolicMirror(Mirror):
    """Paraboloid ``z = R^2/(4f) - f`` (focus at the origin, vertex at ``(0, 0, -f)``), orthographic camera.

    Parameters
    ----------
    f : float
        Focus-to-vertex distance (the table's ``d_fv``), ``> 0``.
    magnification : float
        Orthographic magnification (default 1).
    """

    f: float
    magnification: float = 1.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "f", _pos("d_fv (focus-to-vertex distance f)", self.f))
        object.__setattr__(self, "magnification", _pos("magnification", self.magnification))

    def h(self, R):
        """``R^2/(4f) - f``."""
        return R * R / (4 * self.f) - self.f

    def dh(self, R):
        """``R/(2f)``."""
        return R / (2 * self.f)

    @property
    def length_scale(self) -> float:
        """``f``."""
        return self.f

    def camera_image(self, M):
        """Orthographic: ``magnification (M_x, M_y)``."""
        return self.magnification * M[:, :2]

    def xi_exact(self) -> float:
        """``xi = 1``."""
        return 1.0

    def psi_exact(self) -> float:
        """``psi`` with ``xi + psi = 2 f magnification`` (unit magnification: ``2f - 1``, the table's value)."""
        return 2 * self.f * self.magnification - 1.0


@dataclass(frozen=True)
class HyperbolicMirror(Mirror):
    """The sheet around the focus ``F1 = 0`` of the hyperboloid with foci ``0`` and ``(0, 0, -d)``; pinhole at ``F2``.

    Parameters
    ----------
    a_h, b_h : float
        Semi-axes (``> 0``); ``c = sqrt(a_h^2 + b_h^2)`` and ``d = 2c``.
    focal : float or None
        Pinhole focal length; ``None`` means ``d`` (the image plane through the mirror's focus).

    Build with :meth:`from_table` (the table's ``(d, d_fv)``) or :meth:`from_focus_vertex`.
    """

    a_h: float
    b_h: float
    focal: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "a_h", _pos("a_h (real semi-axis)", self.a_h))
        object.__setattr__(self, "b_h", _pos("b_h (imaginary semi-axis)", self.b_h))
        if self.focal is not None:
            object.__setattr__(self, "focal", _pos("focal", self.focal))

    @classmethod
    def from_table(cls, d: float, d_fv: float, focal: float | None = None) -> "HyperbolicMirror":
        """The mirror of the table's ``(d, d_fv)``: ``d`` the distance between the foci, ``d_fv = p = b_h^2/(2 a_h)``."""
        d, p = _pos("d (focus-to-pinhole distance)", d), _pos("d_fv (p, a quarter of the latus rectum)", d_fv)
        c = d / 2
        a = (math.sqrt(d * d + 4 * p * p) - 2 * p) / 2
        return cls(a, math.sqrt(c * c - a * a), focal)

    @classmethod
    def from_focus_vertex(cls, d: float, v: float, focal: float | None = None) -> "HyperbolicMirror":
        """The mirror whose focus-to-vertex distance is ``v`` (``0 < v < d/2``), foci ``d`` apart."""
        d, v = _pos("d (focus-to-pinhole distance)", d), _pos("v (focus-to-vertex distance)", v)
        if not v < d / 2:
            raise ParameterError(f"v: the focus-to-vertex distance must satisfy 0 < v < d/2 = {d / 2}, got {v}")
        c = d / 2
        a = c - v
        return cls(a, math.sqrt(c * c - a * a), focal)

    @property
    def c(self) -> float:
        """Half the distance between the foci."""
        return math.hypot(self.a_h, self.b_h)

    @property
    def d(self) -> float:
        """Distance between the foci (mirror focus to pinhole)."""
        return 2 * self.c

    @property
    def p(self) -> float:
        """A quarter of the latus rectum, ``b_h^2 / (2 a_h)`` (the table's ``d_fv``)."""
        return self.b_h**2 / (2 * self.a_h)

    @property
    def focus_vertex(self) -> float:
        """Focus-to-vertex distance ``c - a_h``."""
        return self.c - self.a_h

    @property
    def eccentricity(self) -> float:
        """``c / a_h > 1``."""
        return self.c / self.a_h

    @property
    def camera_z(self) -> float:  # type: ignore[override]
        """The pinhole at ``F2 = (0, 0, -d)``."""
        return -self.d

    @property
    def focal_length(self) -> float:
        """The pinhole's focal length (``d`` by default)."""
        return self.d if self.focal is None else self.focal

    def h(self, R):
        """``-c + a_h sqrt(1 + R^2/b_h^2)``."""
        return -self.c + self.a_h * np.sqrt(1 + (R / self.b_h) ** 2)

    def dh(self, R):
        """``a_h R / (b_h^2 sqrt(1 + R^2/b_h^2))``."""
        return self.a_h * R / (self.b_h**2 * np.sqrt(1 + (R / self.b_h) ** 2))

    @property
    def length_scale(self) -> float:
        """``b_h``."""
        return self.b_h

    def camera_image(self, M):
        """Pinhole at ``(0, 0, -d)`` looking up: ``focal (M_x, M_y) / (M_z + d)``."""
        return self.focal_length * M[:, :2] / (M[:, 2:3] + self.d)

    def xi_exact(self) -> float:
        """``xi = 2e/(1+e^2) = d/sqrt(d^2 + 4p^2)``."""
        e = self.eccentricity
        return 2 * e / (1 + e * e)

    def psi_exact(self) -> float:
        """``psi`` with ``xi + psi = focal * 2p / sqrt(d^2+4p^2)`` (focal ``d``: ``d(2p-1)/sqrt(d^2+4p^2)``)."""
        q = math.hypot(self.d, 2 * self.p)
        return self.focal_length * 2 * self.p / q - self.d / q


def reflection_defects(mirror: Mirror, points, trace: TraceResult) -> dict[str, np.ndarray]:
    """Independent checks of a trace: the law of reflection in 3-D and the reflected ray's aim.

    Returns
    -------
    dict
        ``angle_defect``: |angle of incidence - angle of reflection| (rad); ``coplanarity``: the
        reflected direction's component off the plane of incidence; ``aim``: distance from the
        camera centre to the reflected line (pinhole) or the sine of its angle to the axis
        (orthographic); ``focal_line``: distance of the mirror point from the line focus–world point
        (the focal property, which the trace does not use).
    """
    P = np.atleast_2d(np.asarray(points, dtype=float))
    M = trace.mirror_points
    R = np.hypot(M[:, 0], M[:, 1])
    s = mirror.dh(R)
    with np.errstate(divide="ignore", invalid="ignore"):
        er = np.where(R[:, None] > 0, M[:, :2] / R[:, None], 0.0)
    n = np.column_stack([-s * er[:, 0], -s * er[:, 1], np.ones_like(s)])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    inc = M - P
    inc /= np.linalg.norm(inc, axis=1, keepdims=True)
    if mirror.camera_z is None:
        out = np.tile([0.0, 0.0, -1.0], (len(M), 1))
    else:
        out = np.array([0.0, 0.0, mirror.camera_z]) - M
        out /= np.linalg.norm(out, axis=1, keepdims=True)
    a_in = np.arccos(np.clip(np.abs(np.sum(inc * n, axis=1)), -1, 1))
    a_out = np.arccos(np.clip(np.abs(np.sum(out * n, axis=1)), -1, 1))
    coplanar = np.abs(np.sum(np.cross(inc, n) * out, axis=1))
    refl = inc - 2 * np.sum(inc * n, axis=1, keepdims=True) * n
    if mirror.camera_z is None:
        aim = np.linalg.norm(np.cross(refl, [0.0, 0.0, -1.0]), axis=1)
    else:
        w = np.array([0.0, 0.0, mirror.camera_z]) - M
        aim = np.linalg.norm(np.cross(refl, w), axis=1)
    u = P / np.linalg.norm(P, axis=1, keepdims=True)
    focal = np.linalg.norm(np.cross(u, M), axis=1)
    return {"angle_defect": np.abs(a_in - a_out), "coplanarity": coplanar, "aim": aim, "focal_line": focal}


def fit_scale(model, traced) -> tuple[float, float, float]:
    """Least-squares single scale ``s`` with ``traced ~ s * model`` (2-D image points, sign included).

    Returns
    -------
    (float, float, float)
        ``s``, the relative RMS residual ``||traced - s model|| / ||traced||`` and the largest
        pointwise residual relative to the largest traced image radius.
    """
    m, t = np.asarray(model, float).reshape(-1, 2), np.asarray(traced, float).reshape(-1, 2)
    ok = np.isfinite(m).all(axis=1) & np.isfinite(t).all(axis=1)
    m, t = m[ok], t[ok]
    mm = float(np.sum(m * m))
    s = float(np.sum(m * t)) / mm if mm > 0 else 0.0
    res = t - s * m
    rel = float(np.sqrt(np.sum(res * res) / np.sum(t * t)))
    mx = float(np.max(np.hypot(*res.T)) / np.max(np.hypot(*t.T)))
    return s, rel, mx


def fit_xi(points, traced) -> tuple[float, float]:
    """The ``xi`` in ``[0, 1]`` whose unified image best fits ``traced`` up to one scale; returns ``(xi, relative residual)``."""


    def cost(x):
        return fit_scale(project_points(points, x, 1.0 - x), traced)[1]   # psi = 1 - xi: scale 1, any value would do

    best = minimize_scalar(cost, bounds=(0.0, 1.0), method="bounded", options={"xatol": 1e-12})
    return float(best.x), float(best.fun)


@lru_cache(maxsize=None)
def hyperbolic_closed_form() -> dict[str, sp.Expr]:
    """SymPy: the pinhole image of the hyperbolic mirror as a unified-model image, in closed form.

    The mirror point on the ray of polar angle ``alpha`` (from ``+z``) from the focus is
    ``rho (sin alpha, cos alpha)``, ``rho = L/(1 - e cos alpha)`` (focal equation of the sheet,
    ``L = b_h^2/a_h``, ``e = c/a_h``); its image at focal length ``f_c`` is
    ``f_c rho sin alpha / (rho cos alpha + d)``. The function rewrites that as
    ``K sin alpha / (xi - cos alpha)`` and returns ``xi``, ``K`` in terms of ``(d, p)``, and the
    residual of the identity (zero).
    """
    al = sp.Symbol("alpha", real=True)
    a_, c_, fc = sp.symbols("a_h c f_c", positive=True)
    p_, d_ = sp.symbols("p d", positive=True)
    b2 = c_**2 - a_**2
    e, L, dd = c_ / a_, b2 / a_, 2 * c_
    rho = L / (1 - e * sp.cos(al))
    img = fc * rho * sp.sin(al) / (rho * sp.cos(al) + dd)
    xi_g = sp.simplify(dd / (dd * e - L))
    K_g = sp.simplify(fc * L / (dd * e - L))
    resid = sp.simplify(img - K_g * sp.sin(al) / (xi_g - sp.cos(al)))
    # in terms of d = 2c and p = b^2/(2a): a = (sqrt(d^2+4p^2) - 2p)/2
    sub = {c_: d_ / 2, a_: (sp.sqrt(d_**2 + 4 * p_**2) - 2 * p_) / 2}
    xi_dp = sp.simplify(sp.radsimp(xi_g.subs(sub)))
    K_dp = sp.simplify(sp.radsimp(K_g.subs(sub)))
    return {"xi": xi_g, "K": K_g, "identity_residual": resid, "xi_dp": xi_dp, "K_dp": K_dp,
            "symbols": (al, a_, c_, fc, p_, d_)}

"""The unified central projection ``pi_{xi,psi}`` of Sec. 6.1 and the frames of Sec. 6.2, in NumPy.

A point ``p`` is sent to the unit sphere, then from ``(0, 0, xi)`` through that sphere point
to the plane ``z = -psi`` (Fig. 7). The formulas are not re-typed: :func:`project_points`
lambdifies :func:`derivations.camera.projection` (``composed``), and the inverse on the image of
the plane ``z = z0`` lambdifies :func:`inverse_radius_expr`, whose correctness the
``observation-6-1`` check proves with SymPy.

Frames (Sec. 6.2): the origin is the mirror's focus (the effective viewpoint), the camera's
optical centre is at ``z = -d`` and the reduced space is the plane ``z = z0 = -(a + d)``,
``a`` being the height of the camera above the robot's surface. Polar angles in the reduced
space and on the image are measured from the positive ``y``-axis, ``phi = atan2(x, y)``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import sympy as sp

from derivations.camera import projection, radial_map, xi_unit
from derivations.printed import mirror_table
from derivations.symbols import d as d_sym, d_fv as d_fv_sym, psi as psi_sym, r, xi as xi_sym, z0
from verify.paper.params import ParameterError

__all__ = ["UnifiedCamera", "project_points", "inverse_radius_expr", "inverse_symbols", "table_parameters", "corrected_hyperbolic_parameters"]

#: symbols of the inverse: image radius, |xi + psi|, xi, z0
_rb, _kabs = sp.Symbol("rbar", nonnegative=True), sp.Symbol("kappa", positive=True)
_xi, _z0 = sp.Symbol("xi", nonnegative=True), sp.Symbol("z_0", negative=True)


@lru_cache(maxsize=None)
def _radial():
    return sp.lambdify((r, xi_unit, psi_sym, z0), radial_map().g, "numpy")


@lru_cache(maxsize=None)
def _composed():
    P = projection()
    px, py, pz = P.point
    return sp.lambdify((px, py, pz, xi_sym, psi_sym), P.composed[:2], "numpy")


def project_points(points, xi: float, psi: float) -> np.ndarray:
    """``pi_{xi,psi}`` applied to points of ``R^3``.

    Parameters
    ----------
    points : array_like, shape (..., 3)
        Points ``(x, y, z)`` in the mirror frame (origin at the focus).
    xi, psi : float
        The model's parameters (projection centre ``(0, 0, xi)``, image plane ``z = -psi``).

    Returns
    -------
    ndarray, shape (..., 2)
        The image coordinates ``(x_bar, y_bar)`` (``z_bar = -psi``); ``nan`` outside the domain
        ``z / ||p|| < xi`` (where the ray from ``(0,0,xi)`` does not meet the plane as the model says).
    """
    p = np.asarray(points, dtype=float)
    if p.shape[-1] != 3:
        raise ValueError(f"points: expected shape (..., 3), got {p.shape}")
    x, y, z = p[..., 0], p[..., 1], p[..., 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        xb, yb = _composed()(x, y, z, float(xi), float(psi))
        n = np.sqrt(x * x + y * y + z * z)
        bad = ~(z < xi * n) | (n == 0)
    out = np.stack(np.broadcast_arrays(np.asarray(xb, dtype=float), np.asarray(yb, dtype=float)), axis=-1)
    out[bad] = np.nan
    return out


def inverse_radius_expr() -> sp.Expr:
    """The radius ``r >= 0`` on the plane ``z = z0 < 0`` whose image radius is ``rbar`` (SymPy).

    With ``kappa = |xi + psi| > 0`` the image radius is ``rbar = kappa r / (xi sqrt(r^2+z0^2) - z0)``;
    squaring gives a quadratic in ``r`` whose admissible root is
    ``r = rbar |z0| (kappa + xi sqrt(kappa^2 + rbar^2 (1 - xi^2))) / (kappa^2 - xi^2 rbar^2)``,
    valid for ``0 <= rbar < kappa / xi`` (the image of the plane is the open disc of that radius).

    Returns
    -------
    sympy.Expr
        The expression in the symbols ``rbar``, ``kappa``, ``xi``, ``z_0`` (see :func:`inverse_symbols`).
    """
    return _rb * (-_z0) * (_kabs + _xi * sp.sqrt(_kabs**2 + _rb**2 * (1 - _xi**2))) / (_kabs**2 - _xi**2 * _rb**2)


def inverse_symbols() -> tuple[sp.Symbol, sp.Symbol, sp.Symbol, sp.Symbol]:
    """The symbols ``(rbar, kappa, xi, z0)`` of :func:`inverse_radius_expr`."""
    return _rb, _kabs, _xi, _z0


@lru_cache(maxsize=None)
def _inverse():
    return sp.lambdify((_rb, _kabs, _xi, _z0), inverse_radius_expr(), "numpy")


def table_parameters(mirror: str, d_fv: float, d: float) -> tuple[float, float]:
    """The printed Sec. 6.1 table's ``(xi, psi)`` for ``mirror`` in ``{"parabolic", "hyperbolic"}`` (from :mod:`derivations.printed`)."""
    tab = mirror_table()
    if mirror not in tab:
        raise ParameterError(f"mirror: must be one of {sorted(tab)}, got {mirror!r}")
    xi_e, psi_e = tab[mirror]
    vals = {d_sym: d, d_fv_sym: d_fv}
    return float(sp.sympify(xi_e).subs(vals)), float(sp.sympify(psi_e).subs(vals))


def corrected_hyperbolic_parameters(d_fv: float, d: float) -> tuple[float, float]:
    """``(xi, psi) = (d/sqrt(d^2+4p^2), d(2p-1)/sqrt(d^2+4p^2))`` with ``p = d_fv``: the values that reproduce the ray trace.

    ``p`` is a quarter of the latus rectum (``b^2 / 2a``), ``d`` the distance between the foci;
    the image is that of a pinhole of focal length ``d`` (image plane through the mirror's focus),
    see :mod:`verify.paper.image.mirrors`.
    """
    q = math.sqrt(d * d + 4 * d_fv * d_fv)
    return d / q, d * (2 * d_fv - 1) / q


def _positive(name: str, value, allow_zero: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise ParameterError(f"{name}: expected a number, got {value!r}")
    v = float(value)
    if not math.isfinite(v) or (v < 0 if allow_zero else v <= 0):
        raise ParameterError(f"{name}: must be finite and {'>= 0' if allow_zero else '> 0'}, got {value!r}")
    return v


@dataclass(frozen=True)
class UnifiedCamera:
    """The unified model ``pi_{xi,psi}`` looking at the reduced space ``z = z0``.

    Parameters
    ----------
    xi : float
        Projection centre ``(0, 0, xi)``, ``0 <= xi <= 1``.
    psi : float
        Image plane ``z = -psi``; ``xi + psi != 0`` (else the whole plane maps to one point).
        ``xi + psi < 0`` is allowed (the printed hyperbolic table gives it): the image is then
        reflected through the centre, ``phi_bar = phi + pi``.
    z0 : float
        Height of the reduced space, ``z0 < 0`` (Sec. 6.2: ``z0 = -(a + d)``).
    """

    xi: float
    psi: float
    z0: float

    def __post_init__(self) -> None:
        for name in ("xi", "psi", "z0"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)) or not math.isfinite(float(v)):
                raise ParameterError(f"{name}: expected a finite number, got {v!r}")
            object.__setattr__(self, name, float(v))
        if not 0.0 <= self.xi <= 1.0:
            raise ParameterError(f"xi: must lie in [0, 1] (Sec. 6.1), got {self.xi}")
        if self.xi + self.psi == 0.0:
            raise ParameterError(f"psi: must satisfy xi + psi != 0 (the image would collapse to a point), got psi = {self.psi} = -xi")
        if not self.z0 < 0.0:
            raise ParameterError(f"z0: the reduced space must lie below the focus, z0 < 0 (Sec. 6.2: z0 = -(a+d)), got {self.z0}")

    # ----- factories ---------------------------------------------------------------------------
    @classmethod
    def parabolic(cls, d_fv: float, d: float, a: float) -> "UnifiedCamera":
        """The printed table's parabolic entry ``(1, 2 d_fv - 1)``; ``d_fv`` focus-to-vertex, ``z0 = -(a + d)``.

        Parameters
        ----------
        d_fv : float
            Focus-to-vertex distance of the paraboloid, ``> 0``.
        d : float
            Height of the focus above the camera's reference point, ``> 0`` (Sec. 6.2).
        a : float
            Height of the camera above the robot's surface, ``>= 0``.
        """
        d_fv, d, a = _positive("d_fv", d_fv), _positive("d", d), _positive("a", a, allow_zero=True)
        xi, psi = table_parameters("parabolic", d_fv, d)
        return cls(xi, psi, -(a + d))

    @classmethod
    def from_table(cls, kind: str, d: float, d_fv: float, a: float) -> "UnifiedCamera":
        """The printed table's ``kind`` (``"parabolic"`` or ``"hyperbolic"``) entry at ``z0 = -(a + d)``."""
        if kind == "parabolic":
            return cls.parabolic(d_fv, d, a)
        if kind == "hyperbolic":
            return cls.hyperbolic(d_fv, d, a)
        raise ParameterError(f"kind: must be 'parabolic' or 'hyperbolic', got {kind!r}")

    @classmethod
    def hyperbolic(cls, d_fv: float, d: float, a: float, corrected: bool = False) -> "UnifiedCamera":
        """The table's hyperbolic entry, printed (default) or with the corrected ``psi`` (``corrected=True``).

        Parameters
        ----------
        d_fv : float
            The table's ``d_fv`` (``> 0``); it reproduces a real mirror when read as a quarter of the
            latus rectum, which equals the focus-to-vertex distance only for the parabola.
        d : float
            Distance between the mirror's focus and the pinhole (the second focus), ``> 0``.
        a : float
            Height of the camera above the robot's surface, ``>= 0``.
        corrected : bool
            Use ``psi = d(2 d_fv - 1)/sqrt(d^2 + 4 d_fv^2)`` instead of the printed ``d(1 - 2 d_fv)/...``.
        """
        d_fv, d, a = _positive("d_fv", d_fv), _positive("d", d), _positive("a", a, allow_zero=True)
        xi, psi = corrected_hyperbolic_parameters(d_fv, d) if corrected else table_parameters("hyperbolic", d_fv, d)
        return cls(xi, psi, -(a + d))

    # ----- the projection ----------------------------------------------------------------------
    @property
    def k(self) -> float:
        """``xi + psi``: the scale of the image (its sign says whether the image is reflected)."""
        return self.xi + self.psi

    @property
    def image_radius_bound(self) -> float:
        """Supremum ``|xi + psi| / xi`` of the image radius of the plane ``z = z0`` (``inf`` for ``xi = 0``)."""
        return math.inf if self.xi == 0 else abs(self.k) / self.xi

    def project(self, points) -> np.ndarray:
        """``pi_{xi,psi}`` of points ``(..., 3)`` of ``R^3``: image coordinates ``(..., 2)`` (see :func:`project_points`)."""
        return project_points(points, self.xi, self.psi)

    def project_state(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """Image coordinates ``(x_bar, y_bar)`` of reduced-space states ``(x, y)`` (the points ``(x, y, z0)``)."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        img = self.project(np.stack([x, y, np.full(x.shape, self.z0)], axis=-1))
        return img[..., 0], img[..., 1]

    def image_polar(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """Polar coordinates ``(r_bar, phi_bar)`` on the image of states ``(x, y)``, ``phi_bar = atan2(x_bar, y_bar)``."""
        xb, yb = self.project_state(x, y)
        return np.hypot(xb, yb), np.arctan2(xb, yb)

    def g(self, r) -> np.ndarray:
        """``g(r) = r (xi+psi) / (xi sqrt(r^2+z0^2) - z0)`` (Prop. 3 / Lemma 3; negative when ``xi+psi < 0``).

        Lambdified from :func:`derivations.camera.radial_map`.
        """
        return np.asarray(_radial()(np.asarray(r, dtype=float), self.xi, self.psi, self.z0), dtype=float)

    def radius_from_image(self, rbar) -> np.ndarray:
        """The state radius ``r`` whose image radius is ``rbar`` (``nan`` outside ``[0, |xi+psi|/xi)``)."""
        rbar = np.asarray(rbar, dtype=float)
        with np.errstate(divide="ignore", invalid="ignore"):
            out = np.asarray(_inverse()(rbar, abs(self.k), self.xi, self.z0), dtype=float)
        return np.where((rbar >= 0) & (rbar < self.image_radius_bound), out, np.nan)

    def state_from_image(self, xb, yb) -> tuple[np.ndarray, np.ndarray]:
        """The inverse of :meth:`project_state` on the image of the plane ``z = z0``.

        Parameters
        ----------
        xb, yb : array_like
            Image coordinates; points outside the image disc ``r_bar < |xi+psi|/xi`` give ``nan``.

        Returns
        -------
        (ndarray, ndarray)
            The states ``(x, y)``.
        """
        xb, yb = np.broadcast_arrays(np.asarray(xb, dtype=float), np.asarray(yb, dtype=float))
        rb = np.hypot(xb, yb)
        r = self.radius_from_image(rb)
        lam = self.k / (self.xi * np.sqrt(r * r + self.z0**2) - self.z0)   # (x_bar, y_bar) = lam (x, y)
        return xb / lam, yb / lam

"""Section 6.1-6.3: the unified central projection, Proposition 3 and Lemma 3, derived.

The projection ``pi_{xi,psi}`` sends a point ``p`` to the unit sphere, then from
``(0, 0, xi)`` through that sphere point to the plane ``z = -psi``. The reduced space is
the plane ``z = z0 < 0`` (``z0 = -(a + d)``, Sec. 6.2). ``k = xi + psi`` is kept as a
symbol of its own so that its sign — the hypothesis the proofs need — stays visible.
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derivations._persist import derivation
from derivations.symbols import psi, r, x, xi, y, z0

__all__ = ["Projection", "projection", "RadialMap", "radial_map", "k_pos", "k_neg", "xi_unit"]

#: xi + psi with a sign assumption (the case the paper needs, and the other one)
k_pos = sp.Symbol("k", positive=True)
k_neg = sp.Symbol("k", negative=True)
#: xi in [0, 1]; SymPy cannot hold an interval, so the derivations use xi >= 0 (and check xi <= 1 apart)
xi_unit = sp.Symbol("xi", nonnegative=True)


@dataclass(frozen=True)
class Projection:
    """The derived projection: sphere step, ray step, composition, and its restriction to ``z = z0``.

    ``scale`` is the common factor ``lambda`` with ``(x_bar, y_bar) = lambda (x, y)`` on the
    plane ``z = z0``: positive when ``xi + psi > 0`` (then ``phi_bar = phi``), negative when
    ``xi + psi < 0`` (then the image point is reflected through the origin).
    """

    ray_to_plane: tuple[sp.Expr, sp.Expr, sp.Expr]      # pi_Omega(s) for a sphere point s = (xs, ys, zs)
    composed: tuple[sp.Expr, sp.Expr, sp.Expr]          # pi_{xi,psi}(p), p = (px, py, pz)
    on_plane: tuple[sp.Expr, sp.Expr]                   # (x_bar, y_bar) for p = (x, y, z0)
    scale: sp.Expr                                      # lambda(r) in terms of k = xi + psi
    sphere_point: tuple[sp.Symbol, sp.Symbol, sp.Symbol]
    point: tuple[sp.Symbol, sp.Symbol, sp.Symbol]


@derivation
def projection() -> Projection:
    """Derive ``pi_Omega`` (the ray from ``(0,0,xi)``) and the composition ``pi_{xi,psi}``."""
    xs, ys, zs = sp.symbols("x_s y_s z_s", real=True)
    tt = sp.Symbol("t", real=True)
    ray = [tt * xs, tt * ys, xi + tt * (zs - xi)]          # p_xi + t (s - p_xi)
    tsol = sp.solve(sp.Eq(ray[2], -psi), tt)[0]           # meets z = -psi
    ray_img = (sp.simplify(ray[0].subs(tt, tsol)), sp.simplify(ray[1].subs(tt, tsol)), -psi)
    px, py, pz = sp.symbols("p_x p_y p_z", real=True)
    n = sp.sqrt(px**2 + py**2 + pz**2)
    sphere = {xs: px / n, ys: py / n, zs: pz / n}
    comp = tuple(sp.simplify(sp.cancel(e.subs(sphere, simultaneous=True) * 1)) for e in ray_img[:2]) + (-psi,)
    comp = tuple(sp.simplify(sp.together(e)) for e in comp)
    onp = tuple(sp.simplify(e.subs({px: x, py: y, pz: z0})) for e in comp[:2])
    scale = sp.simplify(sp.factor((onp[0] / x).subs(psi, k_pos - xi).subs(y, sp.sqrt(r**2 - x**2))))
    return Projection(ray_img, comp, onp, scale, (xs, ys, zs), (px, py, pz))


@dataclass(frozen=True)
class RadialMap:
    """Proposition 3 and Lemma 3: the image radius ``g(r)`` and its derivative.

    ``rbar_from_norm`` is ``sqrt(x_bar^2 + y_bar^2)`` simplified under ``xi >= 0``,
    ``z0 < 0`` and ``xi + psi > 0``; ``dg_factored`` is the derived factorization
    ``g'(r) = (xi+psi) (xi z0^2 - z0 sqrt(r^2+z0^2)) / (sqrt(r^2+z0^2) (xi sqrt(r^2+z0^2) - z0)^2)``
    and ``dg_factored_residual`` its difference from the true derivative (zero).
    """

    g: sp.Expr
    rbar_from_norm: sp.Expr
    rbar_from_norm_negative_k: sp.Expr
    dg: sp.Expr
    dg_factored: sp.Expr
    dg_factored_residual: sp.Expr
    core: sp.Expr              # xi z0^2 - z0 sqrt(r^2+z0^2): positive for xi >= 0, z0 < 0
    core_positive: bool | None
    denominator_positive: bool | None


@derivation
def radial_map() -> RadialMap:
    """Derive ``r_bar = g(r)`` from the projection and differentiate it."""
    P = projection()
    xb, yb = (e.subs(xi, xi_unit) for e in P.on_plane)
    norm2 = sp.simplify((xb**2 + yb**2).subs(x**2, r**2 - y**2))
    rbar_pos = sp.simplify(sp.sqrt(sp.factor(norm2.subs(psi, k_pos - xi_unit))))
    rbar_neg = sp.simplify(sp.sqrt(sp.factor(norm2.subs(psi, k_neg - xi_unit))))
    q = sp.sqrt(r**2 + z0**2)
    g = r * (xi_unit + psi) / (xi_unit * q - z0)
    dg = sp.diff(g, r)
    core = xi_unit * z0**2 - z0 * q
    fact = (xi_unit + psi) * core / (q * (xi_unit * q - z0) ** 2)
    resid = sp.simplify(dg - fact)
    return RadialMap(g, rbar_pos, rbar_neg, dg, fact, resid, core, core.is_positive,
                     (xi_unit * q - z0).is_positive)

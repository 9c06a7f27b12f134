"""Lemma 10: eliminate ``s`` from Eq. (9) to get the implicit equation of the transition surface.

With ``c = cos s`` and ``sn = sin s`` (``sn != 0`` on the TS), Eq. (9) is the polynomial
system ``x - l sn + b rho_v c = 0``, ``y sn - b c - l c sn + b rho_v c^2 = 0``,
``c^2 + sn^2 - 1 = 0``. Its elimination ideal in ``Q(l, b, rho_v)[x, y]`` is computed
twice, by resultants and by a lex Gröbner basis, and the generator is written in polar
coordinates to compare with the printed (A.2).
"""
from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from derivations._persist import derivation
from derivations.symbols import b, l, phi, r, rho_v, x, y

__all__ = ["Elimination", "eliminate_s", "polar"]

c_, sn_ = sp.symbols("c sn", real=True)


def polar(expr: sp.Expr) -> sp.Expr:
    """Substitute ``x = r sin phi``, ``y = r cos phi`` (angles from the positive y-axis)."""
    return sp.expand(expr.subs({x: r * sp.sin(phi), y: r * sp.cos(phi)}, simultaneous=True))


@dataclass(frozen=True)
class Elimination:
    """The elimination of ``s``: the system, the resultant, its factors and the Gröbner generator.

    ``generator`` is the primitive generator of the elimination ideal (Gröbner), in
    Cartesian coordinates; ``resultant_factors`` the irreducible factors of the resultant
    (with multiplicity) — the generator must be one of them, the others are extraneous.
    ``closed_form`` is the derived simplification ``x^2((b+x)^2 + y^2) - (l(b+x) - b rho_v y)^2``.
    """

    system: tuple[sp.Expr, sp.Expr, sp.Expr]
    resultant: sp.Expr
    resultant_content: sp.Expr          # the constant factor of the resultant
    resultant_factors: tuple[tuple[sp.Expr, int], ...]
    generator: sp.Expr
    closed_form: sp.Expr
    generator_vs_closed_form: sp.Expr   # generator / closed_form (a non-zero constant)
    on_curve_residual: sp.Expr          # generator evaluated on Eq. (9): identically zero


@derivation
def eliminate_s() -> Elimination:
    """Eliminate ``s`` from Eq. (9) (by resultants and by a Gröbner basis) and simplify the result."""
    P1 = x - l * sn_ + b * rho_v * c_
    P2 = y * sn_ - b * c_ - l * c_ * sn_ + b * rho_v * c_**2
    P3 = c_**2 + sn_**2 - 1
    # P1 is linear in sn: eliminate sn from (P1, P2) and (P1, P3), then c
    R12 = sp.resultant(P1, P2, sn_)
    R13 = sp.resultant(P1, P3, sn_)
    R = sp.factor(sp.resultant(R12, R13, c_))
    content, factors = sp.factor_list(sp.expand(R), x, y)
    G = sp.groebner([P1, P2, P3], c_, sn_, x, y, order="lex", domain=sp.QQ.frac_field(l, b, rho_v))
    elim = [g for g in G.exprs if not g.has(c_) and not g.has(sn_)]
    if len(elim) != 1:
        raise ArithmeticError(f"the elimination ideal is not principal here: {elim}")
    gen = sp.factor(elim[0])
    closed = x**2 * ((b + x) ** 2 + y**2) - (l * (b + x) - b * rho_v * y) ** 2
    ratio = sp.cancel(sp.expand(gen) / sp.expand(closed))
    # check on the curve itself (Eq. (9))
    from derivations.paths import transition_surface
    T = transition_surface()
    on = sp.simplify(sp.expand_trig(gen.subs({x: T.x, y: T.y}, simultaneous=True)))
    return Elimination((P1, P2, P3), R, content, tuple((f, m) for f, m in factors), gen, closed, ratio, on)

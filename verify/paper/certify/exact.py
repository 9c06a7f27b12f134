"""The game's numbers as exact SymPy rationals keyed by the derivations' symbols: the one substitution every exact
check of a derived expression makes (from :meth:`~verify.paper.params.GameParameters.exact`, the shortest decimals)."""
from __future__ import annotations

from fractions import Fraction
from typing import Any, Mapping

import sympy as sp

from derivations.symbols import Ve, Vp, b, l, rho_v

__all__ = ["exact_substitution"]


def exact_substitution(params: Any, speed: Any = None, *, with_rho_v: bool = False) -> dict:
    """``{l, b, Vp, Ve: sp.Rational}`` for ``params`` (a :class:`~verify.paper.params.GameParameters` or the mapping
    its ``exact()`` returns).

    Parameters
    ----------
    params : GameParameters or mapping
        The game.
    speed : float, str or rational, optional
        The evader's speed of ``P(speed)`` (a float at its shortest decimal); default ``Ve_max``.
    with_rho_v : bool
        Also ``rho_v = Ve / Vp``.
    """
    ex: Mapping[str, Any] = params.exact() if hasattr(params, "exact") else params
    ve = Fraction(str(ex["Ve_max"])) if speed is None else (
        Fraction(repr(float(speed))) if isinstance(speed, float) else Fraction(str(speed)))
    num = {l: sp.Rational(str(ex["l"])), b: sp.Rational(str(ex["b"])), Vp: sp.Rational(str(ex["Vp_max"])),
           Ve: sp.Rational(ve.numerator, ve.denominator)}
    if with_rho_v:
        num[rho_v] = num[Ve] / num[Vp]
    return num

"""Theorem 4's boundary against the barrier's geometry over the ratios ``(rho_v, rho_d)`` (Lemma 7, Theorem 4).

Capture from everywhere holds iff ``rho_v < |tan S| / rho_d`` (Theorem 4); the barrier of Lemma 7 closes (its segment
from the BUP reaches the y-axis) exactly on the other side. :func:`barrier_phase_diagram` holds the analytic boundary
against the derived barrier's end point on a grid of ``(0, 1) x (0, 1]``; ``lemma-7`` and ``theorem-4`` both record it.
"""
from __future__ import annotations

from typing import Callable

import numpy as np
import sympy as sp

from derivations.paths import barrier
from derivations.symbols import Ve, Vp, b, l

__all__ = ["barrier_phase_diagram"]


def barrier_phase_diagram(n: int, smallest_detected: Callable[[Callable[[float], bool]], float | None]) -> dict:
    """Over ``(rho_v, rho_d)`` in ``(0, 1) x (0, 1]`` (an ``n x n`` grid): the analytic boundary against the barrier's
    geometry, and its power: ``smallest_detected(detects)`` (the claims' ladder search,
    :func:`verify.paper.claims._power.smallest_detected`) finds the smallest relative displacement of the boundary
    that a grid point detects. The ``"arrays"`` entry, ``(RV, RD, analytic_closes)``, is for the figure."""
    rv = np.linspace(0.02, 0.98, n)
    rd = np.linspace(0.02, 1.0, n)
    RV, RD = np.meshgrid(rv, rd, indexing="ij")
    S = np.arccos(RV)
    analytic_closes = RV >= np.tan(S) / RD
    # geometry: the barrier segment from the BUP to its end (Lemma 7, derived); does it reach x <= 0? (l = Vp = 1)
    fx = sp.lambdify((Ve, b), barrier().end[0].subs({Vp: 1, l: 1}), "numpy")
    x_end = fx(RV, RD)
    geometric_closes = x_end <= 0
    margin = np.abs(RV - np.tan(S) / RD)
    decided = margin > 1e-12
    agree = analytic_closes == geometric_closes

    def detects(k: float) -> bool:
        """The analytic boundary moved to rho_v = k tan(S)/rho_d: does a decided grid point disagree that agreed?"""
        return bool((((RV >= k * np.tan(S) / RD) != geometric_closes) & decided & agree).any())
    power = {f"boundary rho_v = tan(S)/rho_d scaled {w}": smallest_detected(lambda e, sg=sg: detects(1 + sg * e))
             for w, sg in (("up", 1.0), ("down", -1.0))}
    power.update({"grid_points": n * n, "meaning": (
        "the smallest relative displacement of Theorem 4's boundary for which a grid point changes side against the "
        "barrier's geometry: about the grid's spacing next to the boundary")})
    return {"grid": [n, n], "agree": int((agree & decided).sum()), "disagree": int((~agree & decided).sum()),
            "on_boundary_within_1e-12": int((~decided).sum()), "closing_fraction": float(analytic_closes.mean()),
            "power": power, "arrays": (RV, RD, analytic_closes)}

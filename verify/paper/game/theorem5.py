"""Theorem 5's printed state-feedback law and the Lemma 10 quartic, in floating point (issue 3).

The printed law of Theorem 5 assigns the pursuer's control in quadrant I by the sign of the Lemma 10 quartic
``F(r, phi)`` of Eq. (A.2) on ``(0, phi_TS)`` and by the barrier radius ``r_B`` of Lemma 11 on ``[phi_TS, S]``
(:func:`theorem5_law`); where ``F_phi`` has more than one positive root on ``(0, phi_TS)`` the sign test and the
geometric partition part (:func:`extra_root_wedge`). :func:`quartic_sign_is_reliable` marks where a float64 value of
``F`` has the right sign, and :func:`curve_parameter` reads a zero of ``F`` back as a point of Eq. (9) (Observation
6.2 (2c): exactly one root of ``F_phi`` lies on the TS). The exact counterparts are in
:mod:`verify.paper.certify.lemma10`.
"""
from __future__ import annotations

import math

import numpy as np

from verify.paper.game.surfaces import quartic_coefficients, quartic_positive_roots, quartic_value

__all__ = ["theorem5_law", "quartic_sign_is_reliable", "extra_root_wedge", "curve_parameter"]


def quartic_sign_is_reliable(surfaces, r, phi) -> np.ndarray:
    """Where the float64 value of ``F(r, phi)`` is larger than its rounding error (so its sign is right)."""
    c = np.abs(quartic_coefficients(surfaces, phi))
    scale = np.zeros(np.broadcast(r, c[0]).shape)
    for ck in c:
        scale = scale * np.abs(r) + ck
    return np.abs(quartic_value(surfaces, r, phi)) > 64 * np.finfo(float).eps * scale


def theorem5_law(surfaces, x, y):
    """Theorem 5 as printed, quadrant I: ``(rotate, straight)`` boolean arrays (neither: unassigned)."""
    r, ph = np.hypot(x, y), np.arctan2(x, y)
    F = quartic_value(surfaces, r, ph)
    rB = surfaces.barrier_radius(ph)
    pts, B = surfaces.phi_TS, surfaces.usable_part_angle
    rotate = (((0 < ph) & (ph < pts) & (F >= 0)) | ((pts <= ph) & (ph <= B) & (r > rB))
              | ((B < ph) & (ph <= math.pi / 2) & (r >= surfaces.l)))
    straight = ((0 < ph) & (ph < pts) & (F < 0)) | ((pts <= ph) & (ph <= B) & (r < rB))
    return rotate, straight


def extra_root_wedge(surfaces, n: int = 2000) -> dict:
    """Where ``F_phi`` has more than one positive root on ``(0, phi_TS)``: the largest such ``phi``, by bisection."""
    # uniform and log-spaced angles: for a slow evader the wedge is thinner than phi_TS / n (Ve = 0.1: phi* ~ 1e-5)
    phis = np.union1d(np.linspace(0, surfaces.phi_TS, n + 1)[1:-1],
                      np.geomspace(1e-9 * surfaces.phi_TS, surfaces.phi_TS, n // 4, endpoint=False))
    counts = np.array([len(quartic_positive_roots(surfaces, p)) for p in phis])
    multi = phis[counts > 1]
    if not len(multi):
        return {"phi_star": None, "max_roots": int(counts.max())}
    lo, hi = float(multi.max()), float(phis[phis > multi.max()][0]) if (phis > multi.max()).any() else surfaces.phi_TS
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if len(quartic_positive_roots(surfaces, mid)) > 1 else (lo, mid)
    return {"phi_star": lo, "max_roots": int(counts.max()),
            "phi_with_extra_roots_sampled": [float(multi.min()), float(multi.max())]}


def curve_parameter(surfaces, x, y) -> tuple[float, bool]:
    """For a point of ``F = 0``, the angle ``s`` with ``(x, y) = Eq. (9)(s)`` and whether ``s`` is on the TS arc.

    On Eq. (9), ``y sin s = (b + x) cos s``, so ``(sin s, cos s) = +-(b + x, y)/D`` with
    ``D = |(b + x, y)|``; the sign is the one for which ``x = l sin s - b rho_v cos s``.
    """
    l, b, rv = surfaces.l, surfaces.b, surfaces.rho_v
    D = math.hypot(b + x, y)
    plus = abs(x - (l * (b + x) - b * rv * y) / D) <= abs(x + (l * (b + x) - b * rv * y) / D)
    s_ = math.atan2(b + x, y) if plus else math.atan2(-(b + x), -y)
    on_ts = plus and surfaces.s_c - 1e-9 <= s_ <= surfaces.usable_part_angle + 1e-9
    return s_, on_ts

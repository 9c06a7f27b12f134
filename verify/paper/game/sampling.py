"""State samples of the reduced plane of Eq. (1).

* :func:`polar_samples`: dense samples of quadrant I that reach close to every surface and to the axes, for the
  claims that compare a printed control law with the geometric partition: a polar grid (geometric spacing toward the
  axes) plus, on every ray, radii just either side of the TS (``r_TS(phi) (1 +- 10^-k)``) and of the BS (``r_B(phi)``).
* :func:`polar_grid`: a plain polar grid of all four quadrants outside the capture disc, off the axes, the starts of
  Section 5's closed-loop games (Proposition 2) and of Theorem 4's capture and escape runs.
"""
from __future__ import annotations

import math

import numpy as np

from verify.paper.game.surfaces import SingularSurfaces

__all__ = ["polar_samples", "polar_grid", "polar_coverage"]


def polar_samples(surfaces: SingularSurfaces, n_phi: int = 400, n_r: int = 200, r_max_over_l: float = 8.0,
                  closest: int = 9) -> tuple[np.ndarray, np.ndarray]:
    """States ``(x, y)`` of quadrant I outside the capture disc; shapes ``(N,)``.

    ``phi`` runs over ``(0, pi/2)`` uniformly plus geometric steps down to ``1e-closest`` of
    each axis; radii run from ``l (1 + 1e-closest)`` to ``r_max_over_l * l`` and, on the
    rays that cross the TS or the BS, to within ``10^-k`` (``k = 2 .. closest``) of them.
    """
    S = surfaces
    l = S.l
    eps = 10.0 ** -np.arange(1, closest + 1)
    phis = np.concatenate([np.linspace(0, np.pi / 2, n_phi + 2)[1:-1], eps, np.pi / 2 - eps,
                           [S.phi_TS * (1 - 1e-9), S.phi_TS * (1 + 1e-9), S.usable_part_angle * (1 - 1e-9)]])
    phis = np.unique(phis[(phis > 0) & (phis < np.pi / 2)])
    radii = np.concatenate([l * (1 + eps), np.geomspace(l * 1.001, r_max_over_l * l, n_r)])
    P, R = np.meshgrid(phis, radii, indexing="ij")
    pts = [P.ravel(), R.ravel()]
    # close to the TS and the BS on every ray that meets them
    near = np.concatenate([-(10.0 ** -np.arange(2, closest + 1)), 10.0 ** -np.arange(2, closest + 1)])
    ts_phi = phis[phis < S.phi_TS]
    bs_phi = phis[(phis >= S.phi_TS) & (phis <= S.usable_part_angle)]
    for ph, rr in ((ts_phi, S.ts_radius(ts_phi)), (bs_phi, S.barrier_radius(bs_phi))):
        Pn, Dn = np.meshgrid(ph, near, indexing="ij")
        Rn = np.repeat(rr[:, None], len(near), axis=1) * (1 + Dn)
        pts[0] = np.concatenate([pts[0], Pn.ravel()])
        pts[1] = np.concatenate([pts[1], Rn.ravel()])
    phi_all, r_all = pts
    keep = r_all > l
    return r_all[keep] * np.sin(phi_all[keep]), r_all[keep] * np.cos(phi_all[keep])


def polar_grid(l: float, n_r: int, n_phi: int, r_max: float = 4.0) -> tuple[np.ndarray, np.ndarray]:
    """States on ``l < r <= r_max l`` (all quadrants), offset so no state lies on an axis: ``(x, y)`` of shape ``(n_r n_phi,)``."""
    r = l * np.linspace(1.02, r_max, n_r)
    ph = np.linspace(-math.pi, math.pi, n_phi, endpoint=False) + math.pi / n_phi / 2
    R, PH = np.meshgrid(r, ph)
    return (R * np.sin(PH)).ravel(), (R * np.cos(PH)).ravel()


def polar_coverage(l: float, x, y, speeds=None) -> dict:
    """What a sample of states ``(x, y)`` (played at ``speeds``, if given) spans, measured from the states themselves
    (:mod:`verify.core.coverage`): its bearings ``atan2(x, y)`` (a span, and the shortest arc of the circle that holds
    them), its radii in units of ``l`` (a span) and the set of speeds."""
    from verify.core.coverage import circle_arc, span, value_set
    x, y = np.asarray(x, float).ravel(), np.asarray(y, float).ravel()
    bearing = np.arctan2(x, y)
    out = {"bearings": span(bearing), "bearing_arc": circle_arc(bearing), "radii": span(np.hypot(x, y) / l)}
    if speeds is not None:
        out["speeds"] = value_set(speeds)
    return out

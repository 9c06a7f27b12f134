"""The rotate-then-track pursuer against the best straight-running evader, first alignment exact
(:func:`verify.paper.game.tracking.straight_evader_alignment_time`): Region III's value at the paper's parameters and
at edge set p07 (where the disc guarantee is loose), never above that guarantee, symmetric, and a brute-force scan of
headings and times agrees."""
from __future__ import annotations

import math
import tomllib
import warnings
from pathlib import Path

import numpy as np
import pytest

from verify.paper.game.corrected import CorrectedSynthesis
from verify.paper.game.tracking import (axis_upper_bound, disc_alignment_is_first, rotation_upper_bound,
                                        straight_evader_alignment_time)
from verify.paper.params import GameParameters

P = GameParameters()
EDGE = Path(__file__).resolve().parents[4] / "shared" / "params" / "edge" / "p07_just_open.toml"


def _p07() -> GameParameters:
    g = tomllib.loads(EDGE.read_text())["game"]
    return GameParameters(**{k: tuple(v) if isinstance(v, list) else v for k, v in g.items()})


def _region3(p: GameParameters, n: int = 24):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        C = CorrectedSynthesis.from_params(p)
        g = np.linspace(0.05, 3 * C.partition.surfaces.y_c, n)
        X, Y = (a.ravel() for a in np.meshgrid(g, g, indexing="ij"))
        F = C.value(X, Y)
    on = (F.family == 5) & np.isfinite(F.V)
    return X[on], Y[on], F.V[on]


@pytest.mark.parametrize("which", ["paper", "p07"])
def test_it_is_region_iii_and_below_the_disc_guarantee(which):
    p = P if which == "paper" else _p07()
    x, y, V = _region3(p)
    G = straight_evader_alignment_time(p, p.Ve_max, x, y)
    UB = rotation_upper_bound(p, p.Ve_max, x, y)
    assert np.all(G <= UB + 1e-9 * (1 + UB))
    # V*'s Newton tolerance 1e-9 (1 + V*); the corner states (alignment at y_c) aside, which the check leaves out
    close = np.abs(G - V) <= 1e-9 * (1 + V)
    assert close.mean() > 0.98
    # the disc guarantee's maximizer is a straight runner's first alignment exactly where it equals V*
    _, s_star, reach = rotation_upper_bound(p, p.Ve_max, x, y, alignment=True)
    first = disc_alignment_is_first(p, p.Ve_max, x, y, s_star, reach)
    equal = np.abs(UB - V) <= 1e-9 * (1 + V)
    assert np.mean(first == equal) > 0.98
    if which == "p07":
        assert np.count_nonzero(UB - V > 1.0) > 20            # the disc guarantee is loose there, G is not
        assert np.all(close[UB - V > 1.0]) and not np.any(first[UB - V > 1.0])
    else:
        assert first.mean() > 0.98


def test_symmetry_the_axis_and_the_disc():
    x, y = np.array([0.7, 1.9, 2.5]), np.array([1.8, 0.6, 0.2])
    G = straight_evader_alignment_time(P, 0.6, x, y)
    for sx, sy in ((-1, 1), (1, -1), (-1, -1)):
        assert np.array_equal(straight_evader_alignment_time(P, 0.6, sx * x, sy * y), G)
    ys = np.array([1.2, 2.5])
    assert np.array_equal(straight_evader_alignment_time(P, 0.6, np.zeros(2), ys), axis_upper_bound(P, 0.6, ys))
    assert straight_evader_alignment_time(P, 0.6, 0.3, 0.3) == 0.0


def test_a_brute_force_scan_agrees():
    """2000 headings, each played on a 20000-point time grid until the bearing first reaches 0 (the evader's turn
    about the pursuer unwrapped along the grid), then U at the distance: the best payoff within the grids' resolution
    (the payoff's slope in t is at most 1 + U' Ve, so a grid step of S / 20000 costs at most about 1e-3)."""
    p = _p07()
    V = p.Ve_max
    om = p.Vp_max / p.b
    x0, y0 = 1.2, 0.4
    phi0 = math.atan2(x0, y0)
    S = phi0 / (om - V / p.l)
    t = np.linspace(0.0, S, 20000)
    best = -np.inf
    for beta in np.linspace(0, 2 * np.pi, 2000, endpoint=False):
        ex, ey = x0 + V * t * math.sin(beta), y0 + V * t * math.cos(beta)
        rho = np.hypot(ex, ey)
        bearing = np.unwrap(np.arctan2(ex, ey)) - om * t
        k_in = np.argmax(rho <= p.l) if np.any(rho <= p.l) else None
        k_al = int(np.argmax(bearing <= 0))
        if k_in is not None and k_in < k_al:
            best = max(best, t[k_in])
            continue
        best = max(best, t[k_al] + float(axis_upper_bound(p, V, max(rho[k_al], p.l))))
    G = float(straight_evader_alignment_time(p, V, x0, y0))
    assert G == pytest.approx(best, abs=5e-3)
    assert G < float(rotation_upper_bound(p, V, x0, y0)) - 1.0

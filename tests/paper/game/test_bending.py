"""The bending measurement (:mod:`verify.paper.game.bending`): the optimal vertex's denominator is exactly -1 (the
flow runs down the retro-time at unit rate: a check of the Jacobian's inverse and of the costate), the other
vertices' rates vanish where a vertex ties and are positive elsewhere, and the closures the README reports."""
from __future__ import annotations

import numpy as np
import pytest

from verify.paper.game.bending import (family_bending_rates, region1_bending_rate, region1_closure, region3_bending_rate,
                                      region3_closure)
from verify.paper.game.corrected import CorrectedSynthesis
from verify.paper.params import GameParameters

P = GameParameters()


@pytest.fixture(scope="module")
def C():
    return CorrectedSynthesis.from_params(P)


def test_region3_rates(C):
    y_c = C.partition.surfaces.y_c
    q, sig = np.meshgrid(y_c * np.array([1.05, 2.0, 4.0]), np.linspace(1e-3, 1.2, 50), indexing="ij")
    rate, d_turn = region3_bending_rate(C, q, sig)
    assert np.allclose(d_turn, -1.0, atol=1e-9)
    assert np.all(rate > 0) and np.all(np.isfinite(rate))
    # the straight drive ties with the turn on the axis: no bending there, more further out
    assert np.all(rate[:, 0] < 0.1 * rate[:, -1])


def test_region1_rates():
    s, t = np.meshgrid(np.linspace(0.05, 0.9, 20), np.linspace(0.05, 1.5, 20), indexing="ij")
    rate, d_straight = region1_bending_rate(P, P.Ve_max, s, t)
    assert np.allclose(d_straight, -1.0, atol=1e-9)
    assert np.all(rate > 0)


def test_the_closures(C):
    near, far = region3_closure(C, 1.6, n_sigma=800), region3_closure(C, 4.0, n_sigma=800)
    assert near.shortfall < -0.2 < 0.1 < far.shortfall < 0.3      # closed with room; a shift within 2% of V* needed
    assert np.all(near.end > 1.0) and np.all(near.gap_at_end > 3.0)
    away, everywhere, gap = region1_closure(P, P.Ve_max, n_s=100, n_tau=200)
    assert away < 0 and abs(everywhere) < 1e-9 and 0.3 < gap < 0.35


def test_the_generic_family_map_agrees_with_the_closed_form_and_pins_region_ii_at_the_ts(C):
    y_c = C.partition.surfaces.y_c
    q, sig = np.meshgrid(y_c * np.array([1.1, 2.0]), np.array([0.2, 0.6, 1.0]), indexing="ij")
    R3 = family_bending_rates(C, "III", q, sig)
    closed, _ = region3_bending_rate(C, q, sig)
    # central differences (steps 1e-6, 1e-7) against the closed-form Jacobian: agreement to 1e-5 relative
    assert np.allclose(R3["phi_rate"], closed, rtol=1e-5)
    assert np.allclose(R3["phi_turn"], -1, atol=1e-6) and np.allclose(R3["G_turn"], 0, atol=1e-6)
    II = {f.name: f for f in C.families}["II"]
    s_ts = np.linspace(II.q_lo, II.q_hi, 7)[1:-1]
    R2 = family_bending_rates(C, "II", s_ts[:, None], np.array([1e-4, 0.1])[None, :])
    assert np.all(R2["own"]) and np.allclose(R2["phi_turn"], -1, atol=1e-6)
    assert np.all(R2["G_rate"][:, 0] < 0.01) and np.all(R2["G_rate"][:, 1] > 0.5)   # pinned on the TS only
    assert 0.25 < np.max(R2["gap"][:, 0]) < 0.32                                      # V* - W0 along the TS

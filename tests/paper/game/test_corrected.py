"""The corrected synthesis (:mod:`verify.paper.game.corrected`): what it keeps, what it changes, and that a broken
correction is caught by value-solution's structure check."""
from __future__ import annotations

import warnings

import numpy as np
import pytest

from verify.paper.claims.value_solution import _crosses, _jumps, _structure
from verify.paper.game import Synthesis
from verify.paper.game.synthesis import ValueField
from verify.paper.game.corrected import CorrectedSynthesis, corrected_evader
from verify.paper.game.tracking import axis_upper_bound
from verify.paper.params import GameParameters

P = GameParameters()


@pytest.fixture(scope="module", params=[0.6, 0.3])
def pair(request):
    v = request.param
    y_c = P.l * P.Vp_max / v
    g = np.linspace(0.0, 3 * y_c, 120)
    X, Y = (a.ravel() for a in np.meshgrid(g, g, indexing="ij"))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return v, X, Y, CorrectedSynthesis.from_params(P, v).value(X, Y), Synthesis.from_params(P, v).value(X, Y)


def test_regions_i_and_ii_are_the_papers_and_the_rest_is_not_below(pair):
    v, X, Y, C, S = pair
    kept = np.isin(C.family, (0, 1, 3)) & (C.family == S.family)
    assert np.count_nonzero(kept) > 500
    assert np.array_equal(C.V[kept], S.V[kept])
    both = np.isfinite(C.V) & np.isfinite(S.V)
    assert np.all(C.V[both] >= S.V[both] - 1e-9)                     # the correction only raises the value
    changed = both & np.isin(C.family, (2, 4, 5, 6))
    assert np.count_nonzero(C.V[changed] > S.V[changed] + 1e-6) > 0.5 * np.count_nonzero(changed)


def test_on_the_axis_it_is_the_tracking_bound_and_isaacs_holds_off_it(pair):
    v, X, Y, C, S = pair
    on = C.family == 2
    assert np.allclose(C.V[on], axis_upper_bound(P, v, Y[on]), rtol=1e-13)
    rot = np.isin(C.family, (3, 4, 5, 6))
    res = CorrectedSynthesis.from_params(P, v).main_equation_residual(X[rot], Y[rot], C.Vx[rot], C.Vy[rot])
    assert np.nanmax(np.abs(res)) < 1e-9


def test_a_correction_that_does_not_meet_the_axis_is_caught(monkeypatch):
    """Shift U on the axis only (Region III keeps the true start values): the seam check of value-solution's structure
    method fails, and the fault-free synthesis passes it; so does a reverse drive's tie moved into Region III."""
    from verify.paper.game import hji
    Cs = {v: CorrectedSynthesis.from_params(P, v) for v in (0.6,)}
    fields = {0.6: hji.solve_sequences(P, (0.6,), "quick")[0]}
    ok, _, ev = _structure(P, Cs, fields)
    assert ok.value == "verified" and ev["V=0.6"]["axis_seam"] < 1e-5
    assert ev["V=0.6"]["region3_smallest_margin_to_the_tie"] > 0.1 and ev["V=0.6"]["region3_value_identity_max"] < 1e-9
    # a tie a third as late (turning in place would stop being the pursuer's minimizer inside Region III) is caught
    import verify.paper.claims.value_solution as vs
    real_tie = vs.region3_switch_time
    monkeypatch.setattr(vs, "region3_switch_time", lambda p, q: real_tie(p, q) / 3)
    early, detail, _ = _structure(P, Cs, fields)
    assert early.value == "failed" and "is not Isaacs' minimizer" in detail
    assert ev["V=0.6"]["region3_smallest_margin_to_the_fold"] > 1
    monkeypatch.setattr(vs, "region3_switch_time", real_tie)
    real = CorrectedSynthesis.value

    def shifted(self, x, y):
        F = real(self, x, y)
        return type(F)(np.where(F.family == 2, F.V + 0.05, F.V), F.Vx, F.Vy, F.family)
    monkeypatch.setattr(CorrectedSynthesis, "value", shifted)
    bad, detail, ev = _structure(P, Cs, fields)
    assert bad.value == "failed" and ev["V=0.6"]["axis_seam"] > 0.04


def _stepped(step: float = 0.3):
    """A lattice field on [0, 1]^2 with a jump of ``step`` at x = 0.5 (family 5, unit gradients): ``(F, X, Y, h)``."""
    g = np.linspace(0, 1, 50)
    X, Y = np.meshgrid(g, g, indexing="ij")
    F = ValueField(X + Y + (X > 0.5) * step, np.ones_like(X), np.ones_like(X), np.full(X.shape, 5))
    return F, X, Y, g[1] - g[0]


def test_jumps_flag_a_discontinuity():
    f, X, Y, h = _stepped()
    j = _jumps(f, X, Y, h)
    assert j and all(abs(r["from"][0] - 0.5) < 0.03 for r in j)
    assert not _jumps(*_stepped(0.0))


def test_jumps_across_the_barrier_are_told_apart():
    """The value jumps across the barrier (Lemma 7): a jump along a segment standing for it is marked
    ``across_barrier``; the same jump with the barrier elsewhere is not."""
    f, X, Y, h = _stepped()
    on = _jumps(f, X, Y, h, barrier=((0.5, -0.1), (0.5, 1.1)))
    off = _jumps(f, X, Y, h, barrier=((0.2, -0.1), (0.2, 1.1)))
    assert on and all(j["across_barrier"] for j in on) and not any(j["across_barrier"] for j in off)
    # collinear but apart, and touching at an end
    assert not _crosses((0, 0), (1, 0), (2, 0), (3, 0)) and _crosses((0, 0), (1, 0), (1, 0), (1, 1))


def test_the_corrected_evader_heads_atan_b_over_y_on_the_axis():
    sx, cy = corrected_evader(P, 0.6).direction(np.zeros(3), np.array([2.0, 3.0, 4.0]))
    assert np.allclose(np.arctan2(sx, cy), np.arctan(P.b / np.array([2.0, 3.0, 4.0])))


def test_a_loop_realizes_the_value_directly_or_by_first_order_convergence():
    from verify.paper.claims.value_solution import _loop_realizes, _richardson
    V, tol = np.array([10.0, 10.0, 10.0, 10.0]), 0.1
    # within the tolerance at the finer hold; first order with a large constant (50 dt); stalled; diverging
    fine = np.array([10.05, 10.2, 11.0, 10.5])
    coarse = np.array([10.08, 10.4, 11.0, 10.3])
    direct, rich = _loop_realizes(fine, coarse, V, tol)
    assert direct.tolist() == [True, False, False, False]
    assert rich.tolist() == [False, True, False, False]
    # super-linear convergence overshoots the first-order extrapolant: not accepted
    d2, r2 = _loop_realizes(np.array([10.5]), np.array([12.0]), V[:1], tol)
    assert not d2[0] and not r2[0]
    assert np.isinf(_richardson(np.array([np.inf]), np.array([12.0]))[0])
    assert _richardson(np.array([11.0]), np.array([np.inf]))[0] == 11.0


def test_the_observed_order_recovers_the_limit_and_refuses_a_loop_that_does_not_converge():
    from verify.paper.claims.value_solution import _observed_order
    dts = np.array([0.008, 0.004, 0.002])
    for q in (1.0, 1.5, 2.0):                                   # T(dt) = 10 + 40 dt^q
        T0, order = _observed_order(*(10 + 40 * dts ** q))
        assert order == pytest.approx(q) and T0 == pytest.approx(10.0, abs=1e-9)
    # oscillating, stalled and growing differences: no order
    for T in ([11.0, 10.5, 10.9], [11.0, 11.0, 11.0], [10.2, 10.4, 10.9]):
        T0, order = _observed_order(*np.array(T))
        assert np.isnan(T0) and np.isnan(order)

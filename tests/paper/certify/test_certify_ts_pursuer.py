"""The rotate-to-TS pursuer's guarantee (:mod:`derivations.tracking`, "rotate, then switch at the TS";
:func:`rotate_to_ts_upper_bound`, :func:`rotate_to_ts_bound_ball`): Region I's membership in floats and in Arb, the
Arb enclosure around the float supremum, equality with ``V*`` in Region II (two independent computations: a
one-dimensional supremum and the synthesis's inversion of its characteristics), the bound kept in sampled play, and a
wrong guarantee along the TS caught."""
from __future__ import annotations

import numpy as np
import pytest

from derivations.tracking import check_holds, tracking_surface
from verify.paper.certify.tracking import certified_bracket, outside_region_one, rotate_to_ts_bound_ball
from verify.paper.game import tracking as tr
from verify.paper.game.corrected import CorrectedSynthesis
from verify.paper.game.play import play_sampled, straight_evader
from verify.paper.game.tracking import (TrackingPursuer, entry_curve, in_region_one, rotate_then_drive_upper_bound,
                                       rotate_to_ts_upper_bound, straight_set)
from verify.paper.params import GameParameters

P = GameParameters()


def test_the_derivations_facts_hold():
    T = tracking_surface()
    for name in ("up_path_straight_fit_residual", "up_path_jacobian_residual", "ts_on_up_path_residual", "ts_time_falls_residual",
                 "ts_start_residual", "barrier_end_on_ts_residual", "barrier_end_time_residual",
                 "barrier_on_up_path_residual"):
        assert check_holds(name, T.checks[name]), name


@pytest.mark.parametrize("speed", [0.6, 0.3])
def test_the_entry_curve_runs_from_the_corner_to_the_bup_with_a_falling_guarantee(speed):
    c = entry_curve(P, speed)
    x, y, T = c.point(np.linspace(0.0, 2.0, 2001))
    assert np.isclose(x[0], 0.0, atol=1e-12) and np.isclose(y[0], P.l * P.Vp_max / speed)
    assert np.isclose(T[0], P.l / speed) and T[-1] == 0.0 and np.all(np.diff(T) < 0)
    assert np.allclose((x[-1], y[-1]), c.bup) and np.isclose(np.hypot(x[-1], y[-1]), P.l)
    # it is Region I's edge: 1e-6 off it (along its normal, away from the corner, the BUP and the TS's end) a point
    # is in Region I on the disc's side and not on the other; Region I lies in the straight set
    th = np.concatenate([np.linspace(0.02, 0.98, 49), np.linspace(1.02, 1.98, 49)])
    px, py, _ = c.point(th)
    dx, dy = (c.point(th + 1e-7)[i] - c.point(th - 1e-7)[i] for i in (0, 1))
    nx, ny = -dy / np.hypot(dx, dy), dx / np.hypot(dx, dy)          # outward (the curve runs clockwise)
    inner, outer = (px - 1e-6 * nx, py - 1e-6 * ny), (px + 1e-6 * nx, py + 1e-6 * ny)
    assert in_region_one(P, speed, *inner).all() and not in_region_one(P, speed, *outer).any()
    assert straight_set(P, speed, *inner).all()
    assert all(outside_region_one(P, speed, a, b) for a, b in zip(*(o[::12] for o in outer)))


@pytest.mark.parametrize("speed", [0.6, 0.3])
def test_region_one_is_the_synthesis_region_i_and_the_arb_test_agrees(speed):
    C = CorrectedSynthesis.from_params(P, speed)
    g = np.linspace(0.03, 2.5, 60)
    X, Y = (a.ravel() for a in np.meshgrid(g, g))
    F = C.value(X, Y)
    on = F.family > 0
    inside = in_region_one(P, speed, X[on], Y[on])
    fam = F.family[on]
    assert np.array_equal(inside[fam == 1], np.ones((fam == 1).sum(), bool))
    assert not inside[np.isin(fam, (3, 5))].any()
    rng = np.random.default_rng(7)
    for i in rng.choice(np.flatnonzero(on), 25, replace=False):
        proven_out = outside_region_one(P, speed, X[i], Y[i])
        assert not (proven_out and in_region_one(P, speed, X[i], Y[i]))
        if F.family[i] in (3, 5):
            assert proven_out


@pytest.mark.parametrize("speed", [0.6, 0.3])
def test_equal_to_the_value_in_region_ii_and_never_below_it(speed):
    """``V*`` in Region II is the paper's synthesis (its characteristics inverted by Newton); the guarantee is a
    supremum over the turn: they agree to ``V*``'s Newton tolerance, and ``V*`` is nowhere above the guarantee. The
    rotate-then-drive pursuer, which switches at the straight set's edge, is above ``V*`` there."""
    C = CorrectedSynthesis.from_params(P, speed)
    g = np.linspace(0.05, 2.5, 36)
    X, Y = (a.ravel() for a in np.meshgrid(g, g))
    F = C.value(X, Y)
    on = (F.family > 0) & np.isfinite(F.V)
    # a sample of Region II and of the rest
    rng = np.random.default_rng(3)
    two, rest = np.flatnonzero(on & (F.family == 3)), np.flatnonzero(on & (F.family != 3))
    on = np.concatenate([rng.choice(two, min(60, two.size), replace=False), rng.choice(rest, 60, replace=False)])
    G = rotate_to_ts_upper_bound(P, speed, X[on], Y[on])
    V, fam = F.V[on], F.family[on]
    assert np.all(V <= G + 1e-9 * (1 + V))
    two = fam == 3
    assert two.sum() > 10 and np.all(np.abs(G[two] - V[two]) <= 1e-9 * (1 + V[two]))
    assert np.median(rotate_then_drive_upper_bound(P, speed, X[on][two], Y[on][two]) / V[two]) > 1.01


@pytest.mark.parametrize("state", [(0.5, 1.05), (1.0, 0.3), (0.45, 1.45)])
def test_the_arb_bound_encloses_the_float_and_the_value(state):
    R = rotate_to_ts_bound_ball(P, 0.6, *state)
    f = float(rotate_to_ts_upper_bound(P, 0.6, *state))
    assert R["holds"] and not R["budget_exhausted"]
    # searched to its tol 1e-7 (1 + f), then rounded up to a dyadic
    assert f <= R["bound_float"] <= f + 2e-7 * (1 + f) and R["gap"] <= 2e-7 * (1 + f)


def test_states_it_does_not_cover_are_refused_with_the_reason():
    assert "Region I" in rotate_to_ts_bound_ball(P, 0.6, 0.3, 1.2)["reason"]         # in Region I
    assert "axis" in rotate_to_ts_bound_ball(P, 0.6, 0.0, 2.0)["reason"]
    assert not rotate_to_ts_bound_ball(P, 0.6, 0.5, 0.5)["holds"]                    # inside the capture disc


def test_the_bracket_takes_it_in_region_ii():
    c = certified_bracket(P, 0.6, 0.5, 1.05)
    V = float(CorrectedSynthesis.from_params(P, 0.6).value(np.array([0.5]), np.array([1.05])).V[0])
    assert c["upper_by"] == "rotate-to-TS pursuer" and V <= c["upper"] <= V + 1e-6


def test_the_bound_holds_in_sampled_play():
    """The tracking pursuer that drives straight in Region I only is the rotate-to-TS pursuer as a state feedback:
    from Region II states no straight-line evader of a fan of 24 runs past the guarantee (hold 2e-3, band 5e-3, to
    1e-2), and the best of the fan comes close to it."""
    speed = 0.6
    x0, y0 = np.array([0.5, 1.0]), np.array([1.05, 0.3])
    ub = rotate_to_ts_upper_bound(P, speed, x0, y0)
    fan = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    pursuer = TrackingPursuer(P, speed, band=0.005, switch_at_ts=True)
    lines = play_sampled(P, pursuer, straight_evader(np.tile(fan, 2)), np.repeat(x0, 24), np.repeat(y0, 24), speed,
                         dt=0.002, t_max=20)
    worst = lines.capture_time.reshape(2, 24).max(axis=1)
    assert np.all(worst <= ub + 1e-2) and np.all(worst >= ub - 0.1)
    assert "Region I" in pursuer.name()


def test_a_wrong_guarantee_along_the_ts_is_caught(monkeypatch):
    """The straight drive's guarantee along the TS a little too small (0.5%): the supremum falls below ``V*`` in
    Region II, which ``value-solution`` reports as ``V*`` above a proven bound."""
    C = CorrectedSynthesis.from_params(P, 0.6)
    x, y = np.array([0.5, 0.7, 1.0]), np.array([1.05, 0.8, 0.3])
    V = C.value(x, y).V
    good = rotate_to_ts_upper_bound(P, 0.6, x, y)
    point = tr.EntryCurve.point
    monkeypatch.setattr(tr.EntryCurve, "point", lambda self, th: (lambda p: (p[0], p[1], 0.995 * p[2]))(point(self, th)))
    bad = rotate_to_ts_upper_bound(P, 0.6, x, y)
    assert np.all(np.abs(good - V) <= 1e-9 * (1 + V)) and np.all(bad < V - 1e-4)

"""The rotate-then-track pursuer's guarantee (:mod:`derivations.tracking`, :func:`rotation_upper_bound`,
:func:`rotation_bound_ball`): ``U`` on the axis, the game's symmetries, the Arb enclosure around the float supremum,
equality with the corrected synthesis in Region III (two independent computations: a one-dimensional supremum and the
synthesis's inversion of its characteristics), the bound kept in sampled play, and a wrong guarantee caught."""
from __future__ import annotations

import math

import numpy as np
import pytest

from verify.core import Status
from verify.paper.certify.tracking import certified_bracket, rotate_then_drive_bound_ball, rotation_bound_ball
from verify.paper.claims import value_solution
from verify.paper.game.corrected import CorrectedSynthesis, corrected_evader
from verify.paper.game.play import play_sampled, straight_evader
from verify.paper.game.tracking import (TrackingPursuer, axis_upper_bound, rotate_then_drive_upper_bound,
                                       rotation_upper_bound, straight_capture_time)
from verify.paper.params import GameParameters

P = GameParameters()


def test_on_the_axis_it_is_U_and_it_respects_the_games_symmetries():
    ys = np.array([1.2, 2.0, 3.5])
    assert np.array_equal(rotation_upper_bound(P, 0.6, np.zeros(3), ys), axis_upper_bound(P, 0.6, ys))
    # in the capture disc it is 0 (captured already: no turn, aligned where it stands), as the other guarantees
    g, s_star, reach = rotation_upper_bound(P, 0.6, np.array([0.3, 0.0]), np.array([0.3, -0.9]), alignment=True)
    assert np.array_equal(g, [0.0, 0.0]) and np.array_equal(s_star, [0.0, 0.0])
    assert np.allclose(reach, [math.hypot(0.3, 0.3), 0.9])
    x, y = np.array([0.4, 1.3, 2.2]), np.array([1.9, 0.8, 0.3])
    ub = rotation_upper_bound(P, 0.6, x, y)
    for sx, sy in ((-1, 1), (1, -1), (-1, -1)):      # x -> -x (wheels swap), y -> -y (reverse: wheels change sign)
        assert np.array_equal(rotation_upper_bound(P, 0.6, sx * x, sy * y), ub)
    # a longer turn (the same distance, a larger bearing) never helps the pursuer
    r = np.hypot(1.0, 2.0)
    phis = np.linspace(0.05, np.pi / 2, 12)
    assert np.all(np.diff(rotation_upper_bound(P, 0.6, r * np.sin(phis), r * np.cos(phis))) > 0)


@pytest.mark.parametrize("state", [(1.375, 1.375), (0.3, 2.0), (1.2, -0.3), (3.0, 0.1), (0.5, 1.0)])
def test_the_arb_bound_encloses_the_float_supremum(state):
    R = rotation_bound_ball(P, 0.6, *state)
    f = float(rotation_upper_bound(P, 0.6, *state))
    assert R["holds"] and not R["budget_exhausted"]
    # the bound is above every point value it found and the float supremum, and within its gap of them
    assert R["best"] <= R["bound_float"] and f <= R["bound_float"]
    assert R["bound_float"] - f <= 1e-8 * (1 + f) and R["gap"] <= 1e-8 * (1 + f)


def test_hypotheses_are_checked():
    fast = GameParameters(Ve_max=0.95, Ve=0.5)     # the tracking pursuer cannot close in at y_c
    r = rotation_bound_ball(fast, 0.95, 1.0, 2.0)
    assert not r["holds"] and "does not close in" in r["reason"]
    assert not rotation_bound_ball(P, 0.6, 0.5, 0.5)["holds"]        # inside the capture disc


@pytest.mark.parametrize("speed", [0.6, 0.3])
def test_equal_to_the_corrected_value_in_region_iii_and_never_below_it(speed):
    """``V*`` is built by inverting Region III's characteristics; the guarantee is a supremum over the turn's length.
    They agree to ``V*``'s Newton tolerance in Region III (except where the supremum aligns at ``y_c``, the fan's
    apex), and ``V*`` is nowhere above the guarantee (which bounds the value)."""
    C = CorrectedSynthesis.from_params(P, speed)
    y_c = P.l * P.Vp_max / speed
    g = np.linspace(0.05, 3 * y_c, 40)
    X, Y = (a.ravel() for a in np.meshgrid(g, g))
    F = C.value(X, Y)
    on = (F.family > 0) & np.isfinite(F.V)
    UB, _, rho = rotation_upper_bound(P, speed, X[on], Y[on], alignment=True)
    V, fam = F.V[on], F.family[on]
    tol = 1e-9 * (1 + V)
    assert np.all(V <= UB + tol)
    r3 = (fam == 5) & (rho > y_c * (1 + 1e-6))
    assert r3.sum() > 300 and np.all(np.abs(UB - V)[r3] <= tol[r3])
    assert np.max((UB - V)[fam == 1]) > 0.1       # in Region I the pursuer does better by driving straight at once


def test_a_slow_evader_far_out_is_found():
    """At Ve = 0.05 (y_c = 20 l) the heading's ray meets the evader's disc only in a window of the turn 1e-3 long; the
    scan is restricted to it, so the supremum is finite and matches the Arb bound."""
    slow = GameParameters(Ve_max=0.1, Ve=0.05)
    ub = float(rotation_upper_bound(slow, 0.05, 0.606, 23.6))
    R = rotation_bound_ball(slow, 0.05, 0.606, 23.6)
    assert np.isfinite(ub) and R["holds"] and ub <= R["bound_float"] <= ub + 1e-8 * (1 + ub)


def test_the_bound_holds_in_sampled_play_and_the_corrected_evader_forces_it():
    """The tracking pursuer turns in place beyond its band and tracks inside it: rotate-then-track as a state feedback.
    From Region III states (hold 2e-3, band 5e-3) no straight-line evader of a fan of 24 runs past the guarantee,
    and the corrected evader (straight in the world along ``grad V*``, then ``atan(b/y)`` off the axis) forces it,
    both to ``1e-2`` (ten times the feedback's measured excess on the axis, test_tracking)."""
    speed = 0.6
    x0, y0 = np.array([1.375, 0.6, 1.3]), np.array([1.375, 2.4, 2.2])
    ub = rotation_upper_bound(P, speed, x0, y0)
    pursuer = TrackingPursuer(P, speed, band=0.005)
    fan = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    lines = play_sampled(P, pursuer, straight_evader(np.tile(fan, 3)), np.repeat(x0, 24), np.repeat(y0, 24), speed,
                         dt=0.002, t_max=20)
    assert np.all(lines.capture_time.reshape(3, 24).max(axis=1) <= ub + 1e-2)
    best = play_sampled(P, pursuer, corrected_evader(P, speed), x0, y0, speed, dt=0.002, t_max=20)
    assert np.all(np.abs(best.capture_time - ub) <= 1e-2)


def test_the_bracket_uses_it_off_the_axis():
    c = certified_bracket(P, 0.6, 1.375, 1.375)
    assert c["upper_by"] == "rotate-then-track pursuer"
    assert c["upper"] == rotation_bound_ball(P, 0.6, 1.375, 1.375)["bound_float"] and c["lower"] <= c["upper"]


def test_a_wrong_guarantee_is_caught(monkeypatch):
    """value-solution's rotation-guarantee fails on V* above a guarantee (a guarantee 0.1% too small: V* is then not
    the value, a fault of the construction) and when the two no longer agree in Region III (one 0.1% too large)."""
    Cs = {v: CorrectedSynthesis.from_params(P, v) for v in (0.6, 0.3)}
    monkeypatch.setattr(value_solution, "GUARANTEE_LATTICE", 40)     # a coarser lattice: the same rule, faster
    real = value_solution.rotation_upper_bound
    assert value_solution._rotation_guarantee(P, Cs)[0] is Status.VERIFIED
    for factor, says in ((0.999, "not the value there"), (1.001, "differ")):
        def scaled(*a, factor=factor, **k):
            ub, s, rho = real(*a, **k)
            return ub * factor, s, rho
        monkeypatch.setattr(value_solution, "rotation_upper_bound", scaled)
        status, detail, ev = value_solution._rotation_guarantee(P, Cs)
        assert status is Status.FAILED and says in detail
    assert ev["V=0.6"]["region3_unequal"] > 100


@pytest.mark.parametrize("state", [(0.875, 0.625), (0.625, 0.875), (1.5, 0.05), (1.375, 1.375)])
def test_the_rotate_then_drive_bound_encloses_its_float(state):
    """Region II, beside the DS and Region III: the Arb bound is above the float supremum and within 1e-8 of it,
    without spending its budget."""
    R = rotate_then_drive_bound_ball(P, 0.6, *state)
    f = float(rotate_then_drive_upper_bound(P, 0.6, *state))
    assert R["holds"] and not R["budget_exhausted"]
    assert f <= R["bound_float"] <= f + 1e-8 * (1 + f) and R["gap"] <= 1e-8 * (1 + f)


def test_a_state_on_the_edge_of_the_straight_set():
    """Within rounding of the straight set's front edge (exactly just outside it; the float test says inside): the
    entry is a tangency at a turn of about 1e-11, which the interval arithmetic resolves only to its dependency, so
    the bound spends its budget and is 1% loose, but stays above the straight drive's time it converges to."""
    x, y = 0.15151515151515152, 1.4646464646464648
    R = rotate_then_drive_bound_ball(P, 0.6, x, y)
    T = float(straight_capture_time(P, 0.6, x, y))
    assert R["holds"] and R["budget_exhausted"] and T <= R["bound_float"] <= 1.01 * T


@pytest.mark.parametrize("speed", [0.6, 0.3])
def test_rotate_then_drive_is_the_straight_drive_in_region_i_and_never_below_the_value(speed):
    """In the straight set (Region I here) the guarantee is the straight drive's, which is V* there; elsewhere V* is
    never above it, and in Region II it is above V* (the paper's pursuer switches at the TS, later than the set's
    edge) but below the rotate-then-track guarantee somewhere."""
    C = CorrectedSynthesis.from_params(P, speed)
    g = np.linspace(0.05, 4.0, 30)
    X, Y = (a.ravel() for a in np.meshgrid(g, g))
    F = C.value(X, Y)
    on = (F.family > 0) & np.isfinite(F.V)
    D = rotate_then_drive_upper_bound(P, speed, X[on], Y[on])
    V, fam = F.V[on], F.family[on]
    assert np.all(V <= D + 1e-9 * (1 + V))
    one = fam == 1
    assert one.sum() > 5 and np.allclose(D[one], V[one], rtol=1e-12, atol=1e-12)
    two = fam == 3
    assert np.all(D[two] > V[two]) and np.any(D[two] < rotation_upper_bound(P, speed, X[on][two], Y[on][two]))
    assert np.array_equal(D[one], straight_capture_time(P, speed, X[on][one], Y[on][one]))


def test_the_rotate_then_drive_bound_holds_in_sampled_play():
    """The tracking pursuer is that pursuer as a state feedback (straight in the set, a turn in place outside it and
    the tracking band): from Region II states no straight-line evader of a fan of 24 runs past the guarantee
    (hold 2e-3, band 5e-3, to 1e-2 as above)."""
    speed = 0.6
    x0, y0 = np.array([0.875, 0.625]), np.array([0.625, 0.875])
    ub = rotate_then_drive_upper_bound(P, speed, x0, y0)
    fan = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    lines = play_sampled(P, TrackingPursuer(P, speed, band=0.005), straight_evader(np.tile(fan, 2)),
                         np.repeat(x0, 24), np.repeat(y0, 24), speed, dt=0.002, t_max=20)
    worst = lines.capture_time.reshape(2, 24).max(axis=1)
    assert np.all(worst <= ub + 1e-2) and np.all(worst >= ub - 0.2)


def test_a_fast_turn_sweeping_the_state_into_the_straight_set_is_seen():
    """A narrow robot (edge set p03, b = 0.05 l) at Ve = 0.3 just outside the set's front edge: the turn sweeps the
    evader's start across the edge's line in a window of turns narrower than the scan's step. The float bound once
    missed it and returned -inf (a V* 'above a proven bound'); it now scans around the crossing, stays below the Arb
    enclosure and above V*."""
    p = GameParameters(l=1.0, b=0.05, Vp_max=1.0, Ve_max=0.6, Ve=0.3, q1=(0.8363, 0.6261))
    x, y = 0.10101010101010101, 3.0303030303030303
    f = float(rotate_then_drive_upper_bound(p, 0.3, x, y))
    R = rotate_then_drive_bound_ball(p, 0.3, x, y)
    V = float(CorrectedSynthesis.from_params(p, 0.3).value(np.array([x]), np.array([y])).V[0])
    assert np.isfinite(f) and R["holds"]
    assert V <= f <= R["bound_float"]


def test_the_tracking_pursuer_reverses_towards_an_evader_behind_it():
    """The tracking pursuer is the rotate-then-track pursuer as a feedback on the whole plane: under ``y -> -y`` its
    wheels change sign (the game's mirror), so an evader behind it is met by reversing, and from states behind it no
    straight-line evader of a fan runs past the proven guarantee (hold 2e-3, band 5e-3: to 3e-2). Before, it turned
    to face such an evader, half a turn that the guarantee does not pay for."""
    pursuer = TrackingPursuer(P, 0.6, band=0.005)
    x, y = np.array([0.3, 1.2, 2.0, 0.0]), np.array([1.5, 0.4, 2.5, 2.0])
    u1, u2 = pursuer.controls(x, y)
    m1, m2 = pursuer.controls(x, -y)
    assert np.array_equal(m1, -u1) and np.array_equal(m2, -u2)
    x0, y0 = np.array([0.5, 1.3]), np.array([-1.6, -2.1])
    ub = rotation_upper_bound(P, 0.6, x0, y0)
    fan = np.linspace(0, 2 * np.pi, 16, endpoint=False)
    lines = play_sampled(P, pursuer, straight_evader(np.tile(fan, 2)), np.repeat(x0, 16), np.repeat(y0, 16), 0.6,
                         dt=0.002, t_max=30)
    assert np.all(lines.capture_time.reshape(2, 16).max(axis=1) <= ub + 3e-2)

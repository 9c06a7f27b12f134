"""Independent checks of :mod:`derivations.tracking` and of the players and bounds built on it.

The closed forms are held against brute force: the tracking closing rate against a grid of evader headings, the
antiderivative against adaptive quadrature, the straight drive's set and time against a dense scan of ``T``, the
Arb enclosures against the float formulas, and the bound ``U`` against the simulator (the tracking pursuer against
straight-line and feedback evaders). A pursuer that does not track is caught by the same evaders. Tolerances are
stated where they are used.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import quad

from derivations.symbols import b, y
from derivations.tracking import check_holds, tracking_surface
from verify.paper.certify.tracking import axis_upper_bound_ball, certified_bracket, straight_drive_bound_ball
from verify.paper.game.play import play_sampled, straight_evader
from verify.paper.game.surfaces import SingularSurfaces
from verify.paper.game.tracking import (TrackingPursuer, axis_upper_bound, closing_rate, straight_capture_time,
                                        straight_set, tracking_evader, tracking_feasible)
from verify.paper.params import GameParameters

P = GameParameters()                                     # l = 1, b = 0.75, Vp = 1, Ve_max = 0.6


def test_every_identity_of_the_derivation_holds():
    T = tracking_surface()
    failed = {k: v for k, v in T.checks.items() if not check_holds(k, v)}
    assert not failed
    used = {"closing_rate_residual", "heading_maximum_residual", "wheels_residual", "radial_rate_residual",
            "straight_fit_residual", "y_c_residual", "straight_set_minimum_residual", "straight_set_time_residual",
            "antiderivative_residual", "corner_residual", "corner_zero_residual", "closing_below_straight_positive",
            "region3_start_residual", "region3_costate_residual", "region3_margins_residual", "region3_switch_residual",
            "region3_invariant_residual", "region3_label_residual", "region3_gradient_label_residual",
            "region3_gradient_time_residual"}
    assert used <= set(T.checks)
    # the check of a residual can fail: the closing rate off by b^2 / y^3
    assert not check_holds("closing_rate_residual", sp.simplify(T.closing_rate - T.closing_rate + b**2 / y**3))


@pytest.mark.parametrize("speed", [0.3, 0.6, 0.9])
@pytest.mark.parametrize("yy", [1.2, 2.0, 5.0])
def test_closing_rate_is_the_slowest_approach_over_evader_headings(speed, yy):
    """ydot under tracking, ``-Vp + b |e_x| / y + e_y``, maximized over 36001 headings (grid error ``O(1e-8)``)."""
    psi = np.linspace(-math.pi, math.pi, 36001)
    ydot = -P.Vp_max + P.b * speed * np.abs(np.sin(psi)) / yy + speed * np.cos(psi)
    assert -ydot.max() == pytest.approx(float(closing_rate(P, speed, yy)), abs=1e-7)
    heading = float(tracking_surface().heading.subs({b: P.b, y: yy}))
    assert abs(psi[np.argmax(ydot)]) == pytest.approx(heading, abs=1e-3)


@pytest.mark.parametrize("speed", [0.3, 0.6])
def test_upper_bound_against_quadrature_and_its_shape(speed):
    y_c = SingularSurfaces.from_params(P, speed).y_c                  # Lemma 5's y_c: the derivation's l Vp / Ve
    assert y_c == pytest.approx(P.l * P.Vp_max / speed, rel=1e-12)
    ys = np.linspace(1.0, 4 * y_c, 41)
    U = axis_upper_bound(P, speed, ys)
    ref = [(yy - 1) / (1 - speed) if yy <= y_c else
           (y_c - 1) / (1 - speed) + quad(lambda s: 1 / float(closing_rate(P, speed, s)), y_c, yy, epsabs=1e-13)[0]
           for yy in ys]
    assert np.allclose(U, ref, rtol=1e-11, atol=1e-12)
    assert np.all(np.diff(U) > 0)                                      # increasing along the axis
    assert np.all(U >= (ys - 1) / (1 - speed) - 1e-12)                 # never below the paper's (and radial) value
    assert np.all(U[ys > y_c * 1.01] > (ys[ys > y_c * 1.01] - 1) / (1 - speed))


def test_straight_set_and_time_against_a_scan_of_the_disc():
    """The first ``T`` at which the disc of radius ``Ve T`` about ``(x, y - Vp T)`` fits in the capture disc, by a scan
    of ``T`` in steps of ``1e-5`` (so agreement to ``2e-5``), against the closed forms."""
    speed = 0.6
    T = np.arange(0, 5, 1e-5)
    rng = np.random.default_rng(3)
    for _ in range(40):
        x0, y0 = rng.uniform(0, 1.2), rng.uniform(0.2, 2.0)
        if x0 * x0 + y0 * y0 <= 1:
            continue
        fits = np.hypot(x0, y0 - P.Vp_max * T) + speed * T <= P.l
        inside = bool(straight_set(P, speed, x0, y0))
        assert inside == bool(fits.any()) or abs(0.8 * x0 + speed * y0 - 1) < 1e-4
        if inside and fits.any():
            assert float(straight_capture_time(P, speed, x0, y0)) == pytest.approx(T[np.argmax(fits)], abs=2e-5)


def test_arb_enclosures_contain_the_floats_and_hypotheses_are_checked():
    for speed, yy in ((0.6, 1.5), (0.6, 2.0), (0.6, 3.7), (0.3, 5.0)):
        u = axis_upper_bound_ball(P, speed, yy)
        assert u["holds"] and float(axis_upper_bound(P, speed, yy)) <= u["bound_float"] < float(
            axis_upper_bound(P, speed, yy)) + 1e-9
    fast = GameParameters(Ve_max=0.95, Ve=0.5)                       # the tracking pursuer cannot close in at y_c
    assert not tracking_feasible(fast, 0.95)
    r = axis_upper_bound_ball(fast, 0.95, 3.0)
    assert not r["holds"] and "does not close in" in r["reason"]
    assert np.isinf(axis_upper_bound(fast, 0.95, 3.0))
    assert axis_upper_bound_ball(P, 0.6, 0.5)["holds"] is False        # inside the capture disc
    s = straight_drive_bound_ball(P, 0.3, 0.625, 1.125)
    assert s["holds"] and float(straight_capture_time(P, 0.3, 0.625, 1.125)) <= s["bound_float"]
    assert not straight_drive_bound_ball(P, 0.6, 1.0, 2.0)["holds"]


def test_certified_bracket_orders_its_sides():
    """Lower (radial or the committed line's proven reply bound) below upper (the tracking pursuer)."""
    for yy in (1.5, 2.0, 2.5):
        c = certified_bracket(P, 0.6, 0.0, yy, alpha=0.0, line_bound=(yy - 1) / 0.4)
        assert c["lower"] <= c["upper"]
        assert c["lower"] >= (yy - 1) / 0.4 * (1 - 1e-12)


def test_tracking_pursuer_keeps_its_bound_and_a_straight_pursuer_does_not():
    """In sampled data (hold 2e-3, band 5e-3 l) the tracking pursuer captures every straight-line evader of a fan of
    48 and the heading-atan(b/y) evader within ``U`` (the state feedback only approximates the exact strategy, so the
    tolerance is ``1e-2``, ten times the measured excess); a pursuer that drives straight beyond ``y_c`` lets one of
    the same evaders run past ``U``."""
    speed, ys = 0.6, np.array([2.0, 3.0])
    U = axis_upper_bound(P, speed, ys)
    fan = np.linspace(0, 2 * np.pi, 48, endpoint=False)
    pursuer = TrackingPursuer(P, speed, band=0.005)
    for yy, u in zip(ys, U):
        lines = play_sampled(P, pursuer, straight_evader(fan), np.zeros(48), np.full(48, yy), speed, dt=0.002, t_max=20)
        assert np.all(np.isfinite(lines.capture_time)) and lines.capture_time.max() <= u + 1e-2
    fb = play_sampled(P, pursuer, tracking_evader(P), np.zeros(2), ys, speed, dt=0.002, t_max=20)
    assert np.all(fb.capture_time <= U + 1e-2)

    def straight(xx, yy):
        one = np.ones(np.shape(xx))
        return P.Vp_max * one, P.Vp_max * one
    beaten = play_sampled(P, straight, straight_evader(fan), np.zeros(48), np.full(48, 3.0), speed, dt=0.002, t_max=20)
    assert not np.all(beaten.capture_time <= U[1] + 1e-2)


def test_the_float_straight_set_is_the_exact_one():
    """:func:`straight_set` (floats) decides as :func:`straight_drive_bound_ball` (exact rationals) on a lattice
    around the disc, the lower edges ``k y >= Ve |x|`` included: beside the disc near the x-axis the straight drive
    never captures (the closest approach is now), though ``k |x| + Ve y <= Vp l`` holds there."""
    g = np.linspace(-1.6, 1.6, 33)
    X, Y = (a.ravel() for a in np.meshgrid(g, g))
    out = np.hypot(X, Y) > 1.0 + 1e-9
    fl = straight_set(P, 0.6, X[out], Y[out])
    ex = np.array([straight_drive_bound_ball(P, 0.6, a, c)["holds"] for a, c in zip(X[out], Y[out])])
    assert fl.any() and np.array_equal(fl, ex)
    assert not straight_set(P, 0.6, 1.03, 0.02) and np.isnan(straight_capture_time(P, 0.6, 1.03, 0.02))

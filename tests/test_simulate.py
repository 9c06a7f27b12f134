"""The exact closed-loop simulator: closed forms, agreement with the synthesis and solve_ivp, bounds, bad input."""
import math

import numpy as np
import pytest

from verify.game import Partition
from verify.game.simulate import _pose, simulate, simulate_batch, simulate_one, simulate_reference
from verify.game.strategies import (ConstantSpeed, EvaderStrategy, PartitionStrategy, StraightLineEvader,
                                    SwitchingSpeed)
from verify.params import DEFAULTS, ParameterError

P = DEFAULTS


@pytest.fixture(scope="module")
def matched():
    return PartitionStrategy(P, P.Ve), EvaderStrategy(P, P.Ve)


def _starts(n=600, seed=3):
    rng = np.random.default_rng(seed)
    r, ph = rng.uniform(1.05, 4.0, n), rng.uniform(-math.pi, math.pi, n)
    return r * np.sin(ph), r * np.cos(ph)


def test_region_one_capture_time_is_the_closed_form(matched):
    X, Y = _starts()
    c = Partition.from_params(P, P.Ve).classify(X, Y)
    m = c.region == 1
    assert m.sum() > 20
    play = simulate(P, *matched, X[m], Y[m])
    assert play.captured.all()
    assert np.max(np.abs(play.capture_time - c.tau_straight[m])) < 1e-9
    assert play.integrated.sum() == 0            # straight play against the matched evader is closed form


def test_matched_play_attains_the_synthesised_value(matched):
    X, Y = _starts(400)
    play = simulate(P, *matched, X, Y)
    V = matched[1].synthesis.value(X, Y).V
    # a run ends "undefined" only where it reaches the synthesis' gap beside the corner (0, y_c) (no characteristic)
    assert set(play.ended_by[~play.captured]) <= {"undefined"} and (~play.captured).sum() <= 0.01 * X.size
    assert np.all(np.hypot(play.x_end[~play.captured], play.y_end[~play.captured] - P.l / P.Ve * P.Vp_max) < 0.05)
    ok = np.isfinite(V) & play.captured
    assert np.max(np.abs(play.capture_time[ok] - V[ok])) < 1e-9


def test_theorem_1_against_solve_ivp(matched):
    gam = matched[1]
    pi_vm = PartitionStrategy(P, P.Ve_max)
    T = simulate(P, pi_vm, gam, [P.q1[0]], [P.q1[1]])
    assert T.integrated[0] > 0                    # the mismatched rotation turns the evader's feedback
    ref = simulate_reference(P, pi_vm, gam, *P.q1)
    assert abs(T.capture_time[0] - ref) < 1e-9


class _Rotate:
    """Always rotate clockwise in place."""

    def controls(self, x, y, t=None, speed=None):
        x = np.asarray(x, float)
        return np.full(x.shape, P.Vp_max), np.full(x.shape, -P.Vp_max)


def test_rotation_only_start_follows_the_circle():
    still = StraightLineEvader(0.0, ConstantSpeed(0.0))
    cap, end, tr = simulate_one(P, _Rotate(), still, 0.0, 2.0, t_max=1.0)
    assert end == "t_max" and math.isnan(cap)
    d = tr.arrays()
    assert np.allclose(np.hypot(d["x"], d["y"]), 2.0, atol=1e-13)
    # reduced angle advances at Vp/b clockwise: x = 2 sin(w t), y = 2 cos(w t) for the evader ahead, robot turning cw
    w = P.Vp_max / P.b
    assert np.allclose(d["x"][-1], -2 * math.sin(w * d["t"][-1]), atol=1e-12)


def test_closed_form_pose_is_reversible():
    rng = np.random.default_rng(0)
    px, py, th, nu, om, tau = rng.normal(size=(6, 50))
    x1, y1, th1 = _pose(px, py, th, nu, om, tau)
    x0, y0, th0 = _pose(x1, y1, th1, -nu, -om, tau)  # drive back with the opposite controls
    assert np.allclose([x0, y0, th0], [px, py, th], atol=1e-12)


def test_dispersal_surface_start_ties(matched):
    Ts = [simulate(P, PartitionStrategy(P, P.Ve, seed=s), matched[1], [2.0], [0.0]).capture_time[0] for s in range(6)]
    assert np.all(np.isfinite(Ts)) and max(Ts) - min(Ts) < 1e-9


class _Chatter:
    """Rotate toward the y-axis from either side (never straight): slides on the axis."""

    def controls(self, x, y, t=None, speed=None):
        x = np.asarray(x, float)
        s = np.where(x > 0, 1.0, -1.0) * P.Vp_max
        return s, -s


def test_sliding_is_detected_not_followed_forever():
    still = StraightLineEvader(0.0, ConstantSpeed(0.0))
    play = simulate(P, _Chatter(), still, [0.5], [3.0], t_max=5.0)
    assert play.ended_by[0] == "sliding"
    assert abs(play.x_end[0]) < 1e-9 and play.events[0] < 100


def test_bounds_end_a_run(matched):
    play = simulate(P, matched[0], matched[1], [3.0], [-3.0], t_max=0.5)
    assert play.ended_by[0] == "t_max" and abs(play.t_end[0] - 0.5) < 1e-12
    play = simulate(P, matched[0], matched[1], [3.0], [-3.0], max_events=1)
    assert play.ended_by[0] == "max_events"


def test_bad_inputs_are_rejected(matched):
    with pytest.raises(ParameterError, match="ConstantSpeed.value"):
        ConstantSpeed(-0.1)
    fast = StraightLineEvader(0.0, SwitchingSpeed((1.0,), (0.3, P.Ve_max * 1.5)))
    with pytest.raises(ParameterError, match="exceeds Ve_max"):
        simulate(P, matched[0], fast, [2.0], [2.0])
    with pytest.raises(ParameterError, match="finite"):
        simulate(P, matched[0], matched[1], [np.nan], [2.0])


def test_batch_on_two_cores_matches_one(matched):
    X, Y = _starts(200, seed=9)
    a = simulate(P, *matched, X, Y)
    b = simulate_batch(P, *matched, X, Y, jobs=2)
    assert np.array_equal(a.capture_time, b.capture_time, equal_nan=True)


class _HalfUndefined:
    """Straight, except no control at all for states with x > 2 (a pursuer with holes)."""

    def controls(self, x, y, t=None, speed=None):
        x = np.asarray(x, float)
        u = np.where(x > 2, np.nan, P.Vp_max)
        return u, u.copy()


def test_games_with_undefined_controls_end_alone(matched):
    # the other games go on: the per-game masks stay aligned when a game is dropped mid-round
    play = simulate(P, _HalfUndefined(), matched[1], [3.0, 0.0, 0.0], [1.0, 3.0, 2.0])
    assert play.ended_by[0] == "undefined" and play.captured[1:].all()

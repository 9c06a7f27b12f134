"""The exact closed-loop simulator: closed forms, agreement with the synthesis and solve_ivp, bounds, bad input."""
import math

import numpy as np
import pytest

from verify.paper.game import Partition
from verify.paper.game.crosscheck import simulate_reference
from verify.paper.game.play import simulate, simulate_batch, simulate_one
from verify.paper.game.play.motion import pose
from verify.paper.game.strategies import (ConstantSpeed, EvaderStrategy, PartitionStrategy, StraightLineEvader,
                                    SwitchingSpeed)
from verify.paper.params import DEFAULTS, ParameterError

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
    x1, y1, th1 = pose(px, py, th, nu, om, tau)
    x0, y0, th0 = pose(x1, y1, th1, -nu, -om, tau)  # drive back with the opposite controls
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


# ----- the protocols, the batched matches and the speculative bisection (issue 11) -------------------------------
from verify.paper.game.play import segment as _seg  # noqa: E402
from verify.paper.game.protocols import Evader, FeedbackEvader, OpenLoopEvader, Pursuer, SpeedSchedule  # noqa: E402
from verify.paper.game.play import Match, simulate_matches  # noqa: E402
from verify.paper.game.strategies import DegradingSpeed, InstantaneousPartitionStrategy  # noqa: E402


def _same(a, b):
    for f in ("capture_time", "ended_by", "t_end", "x_end", "y_end", "events", "integrated", "max_drift"):
        u, v = getattr(a, f), getattr(b, f)
        assert np.array_equal(u, v, equal_nan=u.dtype.kind == "f"), f


def _mixed_matches():
    """Feedback and open-loop evaders, constant, switching and decaying speeds, closed-form and integrated play."""
    X, Y = _starts(8, seed=5)
    gam = EvaderStrategy(P, P.Ve)
    return [Match(PartitionStrategy(P, P.Ve), gam, X, Y),
            Match(PartitionStrategy(P, P.Ve_max), gam, X, Y),                       # mismatched: integrated segments
            Match(PartitionStrategy(P, P.Ve), StraightLineEvader(0.4, ConstantSpeed(P.Ve)), X[:4], Y[:4]),
            Match(InstantaneousPartitionStrategy(P), EvaderStrategy(P, P.Ve_max), X[:3], Y[:3],
                  schedule=DegradingSpeed(P.Ve_max, P.Ve, 0.5)),
            Match(InstantaneousPartitionStrategy(P), EvaderStrategy(P, None, SwitchingSpeed((0.15,), (P.Ve_max, P.Ve),
                                                                                        period=0.35)),
                  [0.8], [0.69], t_max=1.2)]


def test_matches_in_one_batch_equal_each_alone():
    """simulate_matches evaluates shared strategies once per round; every game's result is the one it has alone."""
    ms = _mixed_matches()
    together = simulate_matches(P, ms)
    assert sum(p.integrated.sum() for p in together) > 0
    for m, play in zip(ms, together):
        alone = simulate(P, m.pursuer, m.evader, m.x0, m.y0, schedule=m.schedule,
                         **({"t_max": m.t_max} if m.t_max else {}))
        _same(play, alone)


def test_speculative_bisection_equals_one_halving_per_call(monkeypatch):
    """Several halvings per call (the default: trees and chains) take the same midpoints as the plain bisection, so the
    same runs."""
    ms = _mixed_matches()
    fast = simulate_matches(P, ms)
    monkeypatch.setattr(_seg, "_SPECULATE", 1)
    monkeypatch.setattr(_seg, "_SPECULATE_WATCHED", 1)
    monkeypatch.setattr(_seg, "_CHAIN", 0)
    for a, b in zip(fast, simulate_matches(P, ms)):
        _same(a, b)


def test_batched_closed_form_runs_agree_with_solve_ivp():
    """The batched event-driven runs against the independent solve_ivp integration (Eq. (1) in the reduced frame)."""
    gam = EvaderStrategy(P, P.Ve)
    cases = [(PartitionStrategy(P, P.Ve), gam, (1.2, 1.5)), (PartitionStrategy(P, P.Ve_max), gam, tuple(P.q1)),
             (PartitionStrategy(P, P.Ve), StraightLineEvader(1.0, ConstantSpeed(P.Ve)), (-1.2, 1.8)),
             (PartitionStrategy(P, P.Ve), StraightLineEvader(2.5, ConstantSpeed(P.Ve)), (2.0, 0.5))]
    plays = simulate_matches(P, [Match(pi, ev, [q[0]], [q[1]]) for pi, ev, q in cases])
    for (pi, ev, q), play in zip(cases, plays):
        assert play.captured[0]
        ref = simulate_reference(P, pi, ev, *q)
        assert abs(play.capture_time[0] - ref) < 1e-9, (q, play.capture_time[0], ref)


def test_the_strategies_implement_the_protocols():
    for obj in (PartitionStrategy(P, P.Ve), InstantaneousPartitionStrategy(P)):
        assert isinstance(obj, Pursuer)
    for obj in (EvaderStrategy(P, P.Ve), StraightLineEvader(0.0, ConstantSpeed(0.1))):
        assert isinstance(obj, Evader) and not hasattr(obj, "feedback")      # a kind, not a flag
    assert isinstance(EvaderStrategy(P, P.Ve), FeedbackEvader)
    assert isinstance(StraightLineEvader(0.0, ConstantSpeed(0.1)), OpenLoopEvader)
    for s in (ConstantSpeed(0.1), SwitchingSpeed((1.0,), (0.1, 0.2)), DegradingSpeed(0.5, 0.1, 1.0)):
        assert isinstance(s, SpeedSchedule)


class _OldStyleEvader:
    """The pre-protocol evader: a flag and a reduced-frame direction, no heading."""

    feedback = True
    schedule = ConstantSpeed(0.2)

    def direction(self, x, y, t=0.0):
        return np.zeros(np.shape(x)), np.ones(np.shape(x))


class _NoControls:
    def decide(self, x, y):
        return x, y


def test_objects_without_the_protocol_are_rejected_clearly(matched):
    with pytest.raises(TypeError, match=r"evader: _OldStyleEvader does not implement the Evader protocol.*heading.*"
                                        r"FeedbackEvader"):
        simulate(P, matched[0], _OldStyleEvader(), [2.0], [2.0])
    with pytest.raises(TypeError, match=r"pursuer: _NoControls does not implement the Pursuer protocol.*controls"):
        simulate(P, _NoControls(), matched[1], [2.0], [2.0])
    with pytest.raises(TypeError, match=r"matches\[0\]\.schedule: .*SpeedSchedule protocol"):
        simulate_matches(P, [Match(matched[0], matched[1], [2.0], [2.0], schedule=0.3)])
    with pytest.raises(TypeError, match="expected a Match"):
        simulate_matches(P, [(matched[0], matched[1], [2.0], [2.0])])


class _RunAhead(FeedbackEvader):
    """A user-defined feedback evader: always straight away from the pursuer (reduced frame), as a FeedbackEvader."""

    schedule = ConstantSpeed(0.3)

    def direction_at(self, x, y, t, speed):
        r = np.hypot(x, y)
        return x / r, y / r

    def branch(self, x, y, t, speed, games=None):
        return np.zeros(np.shape(x), np.int64)


def test_a_new_feedback_evader_needs_only_the_protocol():
    play = simulate(P, PartitionStrategy(P, 0.3), _RunAhead(), [0.0], [2.0])
    # on the y-axis ahead of the pursuer, running straight away: Region I's closed form (y - l) / (Vp - V)
    assert play.captured[0] and abs(play.capture_time[0] - (2.0 - P.l) / (P.Vp_max - 0.3)) < 1e-9


def test_sampled_loop_takes_the_same_protocols():
    """play_sampled calls the same Pursuer/Evader protocols (a plain function is wrapped), per-game lines included."""
    from verify.paper.game.play import FunctionPursuer, play_sampled, reduced_evader, straight_evader
    pi = PartitionStrategy(P, P.Ve)
    X, Y = _starts(6, seed=2)
    heads = np.linspace(0, 2 * np.pi, 6, endpoint=False)
    a = play_sampled(P, pi, straight_evader(heads), X, Y, P.Ve, dt=0.02, t_max=8.0)
    b = play_sampled(P, pi.controls, straight_evader(heads), X, Y, P.Ve, dt=0.02, t_max=8.0)
    assert np.array_equal(a.capture_time, b.capture_time)
    assert isinstance(FunctionPursuer(pi.controls), Pursuer) and isinstance(reduced_evader(lambda x, y: (x, y)), Evader)
    with pytest.raises(ValueError, match="one angle per game"):
        straight_evader(heads).heading(X, Y, np.zeros(6), np.zeros(6), np.full(6, 0.3))
    with pytest.raises(TypeError, match="Evader protocol"):
        play_sampled(P, pi, _OldStyleEvader(), X, Y, P.Ve)


def test_sampled_matches_equal_each_match_played_alone():
    """play_sampled_matches: several pursuers and evaders in one lockstep loop give, game for game, the numbers of
    play_sampled run on each match alone (a per-game straight line keeps its match-local game index)."""
    from verify.paper.game.play import play_sampled, play_sampled_matches, reduced_evader, straight_evader
    from verify.paper.game.play import Match
    pi, pi_slow = PartitionStrategy(P, P.Ve_max), PartitionStrategy(P, P.Ve)
    gam = reduced_evader(EvaderStrategy(P, P.Ve_max).direction)
    X, Y = _starts(5, seed=4)
    heads = np.linspace(0, 2 * np.pi, 5, endpoint=False)
    matches = [Match(pi, gam, X, Y), Match(pi_slow.controls, straight_evader(heads), X, Y),
               Match(pi, straight_evader(heads[::-1]), X[:3], Y[:3])]
    together = play_sampled_matches(P, matches, P.Ve_max, dt=0.02, t_max=10.0)
    assert [t.capture_time.size for t in together] == [5, 5, 3]
    for m, got in zip(matches, together):
        alone = play_sampled(P, m.pursuer, m.evader, m.x0, m.y0, P.Ve_max, dt=0.02, t_max=10.0)
        for field in ("capture_time", "mean_nu", "rotating"):
            assert np.array_equal(getattr(got, field), getattr(alone, field), equal_nan=True)
    with pytest.raises(ValueError, match="at least one match"):
        play_sampled_matches(P, [], P.Ve_max)


def test_the_sampled_mode_s_two_integrations():
    """The sampled-data mode integrates a hold exactly (arc and straight segment) or by one RK4 step of Eq. (1) with the
    evader's feedback per stage (the image claims' fixed-step loop): close, not equal; RK4 needs a feedback evader."""
    from verify.paper.game.play import INTEGRATORS, play_sampled, straight_evader
    pi, gam = PartitionStrategy(P, P.Ve), EvaderStrategy(P, P.Ve)
    X, Y = _starts(8, seed=5)
    a = play_sampled(P, pi, gam, X, Y, P.Ve, dt=0.01, t_max=6.0)
    b = play_sampled(P, pi, gam, X, Y, P.Ve, dt=0.01, t_max=6.0, integrator="rk4")
    assert INTEGRATORS == ("exact", "rk4") and np.array_equal(a.captured, b.captured) and a.captured.sum() >= 4
    c = a.captured
    assert 0 < np.max(np.abs(a.capture_time[c] - b.capture_time[c])) < 0.01
    assert b.switches is not None and b.switches.shape == X.shape
    with pytest.raises(TypeError, match="feedback evader"):
        play_sampled(P, pi, straight_evader(1.0), X, Y, P.Ve, integrator="rk4")
    with pytest.raises(ValueError, match="integrator"):
        play_sampled(P, pi, gam, X, Y, P.Ve, integrator="euler")

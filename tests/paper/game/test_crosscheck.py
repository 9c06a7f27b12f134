"""The independent integration of closed-loop plays (verify.paper.game.crosscheck, issue 15 item 3) and the section 5 methods
that now stand on it: each simulator path agrees with solve_ivp, and a broken path makes the method fail."""
import math

import numpy as np
import pytest

from verify.paper.game import play as _play
from verify.paper.game.play import sampled as _sampled
from verify.paper.game.play import segment as _seg
from verify.paper.game import strategies as _strategies
from verify.paper.game.crosscheck import (REL_TOL, CrossCheck, cross_check, cross_check_sampled, games_of, reference_play,
                                    reference_sampled)
from verify.paper.game.play import reduced_evader
from verify.paper.game.play import Match, simulate_matches
from verify.paper.game.strategies import (ConstantSpeed, DegradingSpeed, EvaderStrategy, PartitionStrategy, PursuitStrategy,
                                    StraightLineEvader)
from verify.paper.params import DEFAULTS as P
from verify.core import Context, Outcome, Status


class _Arc:
    """Constant wheel speeds (0.6, 1.0): forward speed 0.8 and turn rate 0.267, a circle of radius 3 (a general arc)."""

    def controls(self, x, y, t=None, speed=None):
        x = np.asarray(x, float)
        return np.full(x.shape, 0.6), np.full(x.shape, 1.0)


def _arc_matches():
    starts = ([-1.5, -1.0, -2.0], [3.3, 3.0, 2.0])
    return [Match(_Arc(), StraightLineEvader(0.3, ConstantSpeed(0.1)), *starts),
            Match(_Arc(), StraightLineEvader(-1.0, ConstantSpeed(0.2)), *starts),
            Match(_Arc(), StraightLineEvader(0.3, ConstantSpeed(0.1)), *starts, schedule=DegradingSpeed(0.3, 0.05, 1.0))]


def test_a_general_arc_agrees_with_solve_ivp():
    """nu != 0 and omega != 0 on every segment (no closed-form capture: the simulator's sampled event search on the
    chord-form arc) against the reference, at constant and decaying evader speeds."""
    ms = _arc_matches()
    plays = simulate_matches(P, ms, t_max=30.0)
    games = [g for k, (m, pl) in enumerate(zip(ms, plays)) for g in games_of(f"arc {k}", m, pl, [0, 1, 2])]
    assert all(g.ended_by == "captured" for g in games)
    cc = cross_check(P, games)
    assert cc.all_agree, cc.rows
    assert cc.max_difference < 1e-10


def test_a_one_percent_fault_in_the_arc_is_seen(monkeypatch):
    """A turn rate 1% off in the simulator's closed-form pose: the reference (which never uses it) disagrees."""
    good = _seg.pose
    monkeypatch.setattr(_seg, "pose", lambda px, py, th, nu, om, tau: good(px, py, th, nu, 1.01 * om, tau))
    ms = _arc_matches()[:1]
    play, = simulate_matches(P, ms, t_max=30.0)
    cc = cross_check(P, games_of("arc", ms[0], play, [0, 1]))
    assert cc.disagree >= 1 and not cc.all_agree


def test_the_sliding_along_the_us_agrees_with_solve_ivp():
    """Pi_P(Ve_max) against Gamma_P(Ve) from a start that lands on the y-axis beyond y_c and slides to capture: the
    simulator's on-axis path and the reference's Filippov motion on the axis give the same capture and slide time."""
    gam = EvaderStrategy(P, P.Ve)
    m = Match(PartitionStrategy(P, P.Ve_max), gam, [-0.179639, 0.338961], [-1.8239, 3.44153])
    play, = simulate_matches(P, [m])
    assert play.captured.all() and (play.slide_time > 0).all()
    cc = cross_check(P, games_of("US", m, play, [0, 1]))
    assert cc.all_agree, cc.rows
    for r in cc.rows:
        assert r["reference"]["slide_time"] == pytest.approx(r["exact"]["slide_time"], abs=1e-8)


def test_the_sampled_loop_arcs_agree_and_a_fault_is_seen(monkeypatch):
    """The pursuit law's holds are general arcs; each hold integrated by solve_ivp reproduces the sampled loop."""
    pu, ev = PursuitStrategy(P).controls, reduced_evader(EvaderStrategy(P, P.Ve).direction)
    x, y = np.array([0.75, -1.5]), np.array([0.75, 2.0])
    res = cross_check_sampled(P, pu, ev, x, y, P.Ve, 0.02, 20.0)
    assert res["agree"] and res["general_arcs"] > 10 and res["max_difference"] < 1e-10, res["rows"]
    good = _sampled.pose
    monkeypatch.setattr(_sampled, "pose", lambda px, py, th, nu, om, tau: good(px, py, th, 1.01 * nu, om, tau))
    assert not cross_check_sampled(P, pu, ev, x, y, P.Ve, 0.02, 20.0)["agree"]


def test_reference_play_on_closed_forms():
    """Straight at Vp toward a standing evader: capture at (y0 - l) / Vp; against one running away at v: (y0 - l)/(Vp - v)
    with the speed read pointwise from a switching schedule (the closed form per phase)."""
    straight = PartitionStrategy(P, P.Ve)       # Region I on the positive y-axis: straight
    r = reference_play(P, straight, StraightLineEvader(math.pi / 2, ConstantSpeed(0.0)), 0.0, 2.5)
    assert r.ended_by == "captured" and r.capture_time == pytest.approx(1.5, abs=1e-11)
    from verify.paper.game.strategies import SwitchingSpeed
    r = reference_play(P, straight, StraightLineEvader(math.pi / 2, SwitchingSpeed((1.0,), (0.2, 0.1))), 0.0, 2.5)
    assert r.capture_time == pytest.approx(1.0 + (2.5 - 0.8 - 1.0) / 0.9, abs=1e-11) and r.events >= 2


def test_reference_sampled_reads_a_plain_function_pursuer():
    ev = StraightLineEvader(1.0, ConstantSpeed(0.0))
    r = reference_sampled(P, lambda x, y: (np.full(np.shape(x), 1.0), np.full(np.shape(x), 1.0)), ev, 0.0, 2.0, 0.0, 0.01)
    assert r.capture_time == pytest.approx(1.0, abs=1e-9) and r.general_arcs == 0


def _degrading(ctx=None) -> Outcome:
    from verify.paper.claims.section5 import _degrading_evader
    out = Outcome()
    _degrading_evader(out, P, ctx or Context(params=P, quick=True, jobs=1))
    return out


def _flipped_distance(self, t0, tau):
    """DegradingSpeed.distance with the sign of its decaying term flipped (the fault of issue 15)."""
    t0, tau = np.asarray(t0, float), np.asarray(tau, float)
    return self.v_min * tau + (self.v0 - self.v_min) * self.tau * np.exp(-t0 / self.tau) * np.expm1(-tau / self.tau)


def test_degrading_evader_is_cross_checked():
    out = _degrading()
    (m,) = out.methods
    assert m.status is Status.VERIFIED, m.detail
    ii = out.evidence["degrading_evader"]["independent_integration"]
    assert ii and all(c["agree"] == c["games"] and c["max_time_difference"] < 1e-9 for c in ii.values())


def test_a_sign_flip_in_the_degrading_distance_fails_the_method(monkeypatch):
    """The fault the pipeline missed: with the distance's sign flipped Pi_P(Ve(t)) is still faster in some games, which
    passed the method; the independent integration (the speed read pointwise) no longer reproduces them."""
    monkeypatch.setattr(_strategies.DegradingSpeed, "distance", _flipped_distance)
    out = _degrading()
    (m,) = out.methods
    assert m.status is Status.FAILED, m.detail
    assert "not reproduced" in m.detail
    rows = out.evidence["degrading_evader"]["rows"]
    assert sum(r["pi_instantaneous_faster"] for r in rows) > 0     # the existence alone would still have passed


def test_a_sign_flip_in_the_degrading_distance_is_seen_by_the_reference(monkeypatch):
    """The same fault, one game played in closed form (straight on the characteristic, no segment integrated): the
    closed-form distance is not what solve_ivp integrates from the speed."""
    s = DegradingSpeed(P.Ve_max, P.Ve, 0.5)
    ev = EvaderStrategy(P, P.Ve_max)
    m = Match(PartitionStrategy(P, P.Ve_max), ev, [0.079], [2.603], schedule=s)
    play, = simulate_matches(P, [m])
    assert play.captured[0] and play.integrated[0] == 0
    assert cross_check(P, games_of("ok", m, play, [0])).all_agree
    monkeypatch.setattr(_strategies.DegradingSpeed, "distance", _flipped_distance)
    play, = simulate_matches(P, [m])
    assert cross_check(P, games_of("flipped", m, play, [0])).disagree == 1


# ----- proposition-2's count of undecided states (issue 15 item 5) ----------------------------------------------------
def test_undecided_states_are_counted_per_state():
    """A state whose two runs both end otherwise is one undecided state, not two: the old count (runs ending otherwise
    subtracted from states not both captured) printed -1 states where the synthesis is undefined."""
    from verify.paper.claims.section5 import undecided_states
    a = np.array(["captured", "t_max", "undefined", "captured", "undefined", "sliding"])
    b = np.array(["captured", "t_max", "undefined", "max_events", "t_max", "captured"])
    c = undecided_states(a, b)
    assert c == {"undecided": 5, "undefined": 1, "other": 4}
    assert c["undefined"] + c["other"] == c["undecided"] and min(c.values()) >= 0


def _fake_play(ended, T):
    n = len(ended)
    ended = np.asarray(ended)
    cap = np.where(ended == "captured", np.asarray(T, float), np.nan)
    z = np.zeros(n)
    return _play.Play(cap, ended, np.nan_to_num(cap, nan=60.0), z, z, z.astype(np.int64), z.astype(np.int64), z, None, z)


def test_proposition_2_never_reports_a_negative_count(monkeypatch):
    """Both runs of one state ended by t_max: the detail said '(-1 where the synthesis leaves Gamma_P(Ve) undefined,
    2 ended otherwise)'. Reproduced through the check with the plays replaced."""
    from verify.paper.claims import section5
    ctx = Context(params=P, quick=True, jobs=1)
    n = section5.polar_grid(P.l, 12, 16)[0].size

    def pairs(p, cases):
        ends = ["captured"] * n
        ends[0] = "t_max"
        a, b = _fake_play(ends, np.full(n, 2.0)), _fake_play(ends, np.full(n, 3.0))
        return [((None, a), (None, b)) for _ in cases]
    monkeypatch.setattr(section5, "_pair_plays", pairs)
    monkeypatch.setattr(section5, "_proposition_2_cross_check", lambda *a: (CrossCheck(rows=[
        {"verdict": "agrees", "game": "g", "time_difference": 0.0, "point_difference": 0.0,
         "exact": {"slide_time": 0.0}}]), True, False))
    out = section5.proposition_2(ctx)
    (m,) = out.methods
    speeds = len(section5.section5_speeds(P, 3))
    assert f"{speeds} state(s) undecided (0 where the synthesis leaves Gamma_P(Ve) undefined, {speeds} ended otherwise)" \
        in m.detail, m.detail
    assert m.status is Status.FAILED
    assert all(r["undecided_states"] == {"undecided": 1, "undefined": 0, "other": 1} for r in out.evidence["speeds"])


def test_the_tolerance_is_recorded_with_its_reason():
    gam = EvaderStrategy(P, P.Ve)
    m = Match(PartitionStrategy(P, P.Ve), gam, [1.2], [1.5])
    play, = simulate_matches(P, [m])
    ev = cross_check(P, games_of("I", m, play, [0])).evidence()
    assert ev["agree"] == 1 and ev["tolerance"].startswith(f"|dT| <= {REL_TOL:g}") and "brentq" in ev["tolerance_reason"]
    assert math.isfinite(ev["max_time_difference"]) and ev["max_time_difference"] < 1e-10


def test_lemma_2_cycle_replayed_independently(monkeypatch):
    """One period of the Lemma 2 witness by solve_ivp returns to q (the exact return map's cycle); a replay that
    ends elsewhere disagrees."""
    from verify.paper.claims.cycle import witness_search
    from verify.paper.game import crosscheck
    from verify.paper.game import cycle as game_cycle
    from verify.paper.game.cycle import reference_period
    from verify.paper.params import DEFAULTS
    cyc, _, p = witness_search(DEFAULTS)
    ref = reference_period(p, cyc)
    assert ref["agrees"] and ref["ended_by"] == "t_max" and ref["distance_from_q"] < 1e-10
    real = crosscheck.reference_play

    def off(*a, **k):
        r = real(*a, **k)
        return crosscheck.ReferencePlay(r.capture_time, r.ended_by, r.t_end, r.x_end + 1e-6, r.y_end, r.events,
                                        r.slide_time, r.evaluations)
    monkeypatch.setattr(game_cycle, "reference_play", off)   # the name reference_period calls
    assert not reference_period(p, cyc)["agrees"]

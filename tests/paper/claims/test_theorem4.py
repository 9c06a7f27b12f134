"""Theorem 4 on both sides: the support-line escape evader, the margin it keeps, capture from the UP's region."""
from __future__ import annotations

import math

import numpy as np
import pytest

from verify.paper.game.escape import SupportLineEvader, escape_margin, margin_rate_lower_bound, support_margin
from verify.paper.game.play import play_sampled_matches, rotation_limited_hold, straight_evader
from verify.paper.game.play import Match, simulate
from verify.paper.game.strategies import PartitionStrategy
from verify.paper.params import GameParameters

CLOSED = GameParameters(l=1.0, b=1.0, Vp_max=1.0, Ve_max=0.85, Ve=0.4, q1=(2.0, 2.0))   # rho_v >= tan S / rho_d
OPEN = GameParameters(l=1.0, b=0.75, Vp_max=1.0, Ve_max=0.6, Ve=0.3, q1=(0.8363, 0.6261))  # the paper's: open


def _starts(p, n=12, r=(1.6, 2.6)):
    ang = np.linspace(0, 2 * math.pi, n, endpoint=False) + 0.1
    R, A = np.meshgrid(np.linspace(*r, 2), ang)
    return (R * np.sin(A)).ravel(), (R * np.cos(A)).ravel()


def test_parameter_sets_are_on_the_sides_claimed():
    assert CLOSED.barrier_closes and escape_margin(CLOSED) > 0
    assert not OPEN.barrier_closes and escape_margin(OPEN) < 0


def test_escape_evader_escapes_pi_p_when_the_barrier_is_closed():
    from verify.paper.claims.theorem4 import _closed_pursuers, escape_games
    X, Y = _starts(CLOSED)
    assert np.all(support_margin(CLOSED, X, Y) > 0)
    res = escape_games(CLOSED, X, Y, SupportLineEvader(CLOSED).direction, CLOSED.Ve_max, _closed_pursuers(CLOSED),
                       dt=rotation_limited_hold(CLOSED, 0.01), t_max=30.0)
    assert res["escaped"], res
    for r in res["pursuers"].values():
        assert r["min_distance"] > CLOSED.l * 1.0001


def test_escape_evader_is_captured_when_the_barrier_is_open():
    from verify.paper.game.strategies import USPursuitPursuer
    X, Y = _starts(OPEN)
    pl, = play_sampled_matches(OPEN, [Match(USPursuitPursuer(OPEN, OPEN.Ve_max).controls,
                                            SupportLineEvader(OPEN), X, Y)], OPEN.Ve_max, dt=0.01, t_max=20.0)
    assert np.all(np.isfinite(pl.capture_time))


def test_margin_rate_is_nonnegative_only_where_the_barrier_closes():
    rng = np.random.default_rng(0)
    x, y = rng.uniform(-4, 4, (2, 50_000))
    for p, want in ((CLOSED, True), (OPEN, False)):
        m = support_margin(p, x, y)
        band = (m > 0) & (m <= max(escape_margin(p), 0.05))
        assert bool(margin_rate_lower_bound(p, x[band], y[band]).min() >= -1e-12) is want


def test_standing_evader_inside_the_up_region_is_captured_so_no_escape_is_claimed():
    # the broken input: starts inside C (contiguous to the UP) with an evader that does not move
    from verify.paper.claims.theorem4 import _closed_pursuers, escape_games
    S = CLOSED.S
    R, B = np.meshgrid(np.linspace(1.01, 1.1, 3), np.linspace(-0.5 * S, 0.5 * S, 5))
    X, Y = (R * np.sin(B)).ravel(), (R * np.cos(B)).ravel()
    inside = support_margin(CLOSED, X, Y) < 0
    X, Y = X[inside], Y[inside]
    assert X.size >= 5
    standing = straight_evader(0.0)
    res = escape_games(CLOSED, X, Y, standing, 0.0, {"Pi_P": _closed_pursuers(CLOSED)["Pi_P(Ve_max)"]},
                       dt=0.01, t_max=10.0)
    assert not res["escaped"] and res["all_captured"]
    # and the escape evader itself does not escape from there either
    res = escape_games(CLOSED, X, Y, SupportLineEvader(CLOSED).direction, CLOSED.Ve_max,
                       {"Pi_P": _closed_pursuers(CLOSED)["Pi_P(Ve_max)"]}, dt=0.01, t_max=10.0)
    assert not res["escaped"] and res["all_captured"]


def test_a_sliding_run_is_never_counted_as_capture(monkeypatch):
    # a straight-line evader from beside the US makes the exact Pi_P chatter: the run ends "sliding", not captured
    import verify.paper.claims.theorem4 as g
    import verify.paper.game.play as sim_mod
    from verify.paper.game.strategies import ConstantSpeed, StraightLineEvader
    p = OPEN
    play = simulate(p, PartitionStrategy(p, p.Ve_max), StraightLineEvader(math.radians(70.0), ConstantSpeed(p.Ve_max)),
                    [0.0], [2.5], t_max=50.0, max_events=300)
    assert play.ended_by[0] == "sliding"
    assert not play.captured[0] and not np.isfinite(play.capture_time[0])
    # and the check's exact method counts only "captured": a sliding outcome makes it undecided

    real = sim_mod.simulate_matches

    def sliding(params, matches, **kw):
        plays = real(params, matches, **kw)
        pl = plays[0]
        ended = pl.ended_by.copy()
        ended[0] = "sliding"
        return [type(pl)(pl.capture_time, ended, pl.t_end, pl.x_end, pl.y_end, pl.events, pl.integrated, pl.max_drift)]
    monkeypatch.setattr(g, "simulate_matches", sliding)   # the name the check calls
    from verify.core import Context, Outcome
    out = Outcome()
    g._capture_by_simulation(out, Context(params=p, quick=True))
    m = [m for m in out.methods if m.name == "capture-by-simulation"][0]
    assert m.status.value == "failed", m.detail


def test_the_check_reports_both_sides():
    import verify.paper.claims  # noqa: F401  (the catalogue declares the methods)
    from verify.core import REGISTRY
    methods = set(REGISTRY["theorem-4"].methods)
    assert {"capture-by-simulation", "capture-open-side", "escape-viability", "escape-closed-side",
            "capture-closed-side", "hji-capture-basin", "phase-diagram"} <= methods


@pytest.mark.parametrize("x, y", [(0.0, 1.5), (1.5, 0.2), (-0.3, -1.6)])
def test_support_margin_is_positive_exactly_outside_the_lens(x, y):
    # on the axis the lens reaches y_c = l / rho_v; beside the circle it is the disc
    m = float(support_margin(CLOSED, x, y))
    inside = (abs(x) <= 1e-12 and abs(y) <= 1 / CLOSED.rho_v) or math.hypot(x, y) <= 1
    assert (m <= 0) is inside


@pytest.mark.parametrize("game", [
    GameParameters(l=5.0, b=3.75, Vp_max=10.0, Ve_max=6.0, Ve=3.0, q1=(4.1815, 3.1305)),                # the paper's, scaled
    GameParameters(l=1.1979, b=0.612, Vp_max=1.6852, Ve_max=1.0705, Ve=0.5691, q1=(1.351, 3.1329)),      # edge p11
])
def test_the_simulated_pairs_take_the_users_ratios_once(game):
    """The simulated (rho_v, rho_d) pairs were once scaled twice (Ve_max * Vp_max), a ParameterError in other units
    (the runner now hands every check the game in units of l and Vp_max: tests/paper/test_scale.py)."""
    from verify.paper.claims.theorem4 import _ratio_params
    q = _ratio_params(game, game.rho_v, game.rho_d)
    assert (q.l, q.Vp_max, q.q1) == (game.l, game.Vp_max, game.q1)
    assert abs(q.rho_v - game.rho_v) < 1e-12 and abs(q.rho_d - game.rho_d) < 1e-12
    assert q.barrier_closes == game.barrier_closes

"""Lemma 2's cycle (verify.paper.game.cycle) and the Theorem 2 comparison (verify.paper.claims.cycle)."""
import math

import numpy as np
import pytest

from verify.paper.game.cycle import (CycleError, CycleSchedule, check_start, cycle_guess, find_cycle, period_states, play_cycle,
                               play_cycles, return_map)
from verify.paper.game.play import simulate
from verify.paper.game.strategies import EvaderStrategy, InstantaneousPartitionStrategy, SwitchingSpeed
from verify.paper.params import DEFAULTS, GameParameters

#: a start of R_S' - R_S next to the BS of P(Ve_max) that admits a two-arc cycle for the defaults
START = (0.8, 0.69)


@pytest.fixture(scope="module")
def cycle():
    return find_cycle(DEFAULTS, START)


def test_cycle_closes_outside_the_disc(cycle):
    assert cycle.residual <= 1e-12
    assert cycle.t_A > 0 and cycle.t_B > 0
    assert cycle.min_distance_over_l > 1.0
    assert cycle.checks["two_arc_cycle"] and cycle.checks["fraction_in_R_S'-R_S"] == 1.0
    assert all(math.isfinite(abs(m)) for m in cycle.multipliers)
    assert cycle.stable == (max(abs(m) for m in cycle.multipliers) < 1)


def test_one_period_returns_to_q_with_the_plain_strategies(cycle):
    """The brief's construction, independent of the helpers: one period of the exact simulator ends at q."""
    p = DEFAULTS
    ev = EvaderStrategy(p, None, SwitchingSpeed((cycle.t_A,), (p.Ve_max, p.Ve), period=cycle.period))
    play = simulate(p, InstantaneousPartitionStrategy(p), ev, [cycle.q[0]], [cycle.q[1]], t_max=cycle.period, max_events=50)
    assert play.ended_by[0] == "t_max"
    assert math.hypot(play.x_end[0] - cycle.q[0], play.y_end[0] - cycle.q[1]) <= 1e-12


def test_a_few_periods_stay_on_the_cycle(cycle):
    play = play_cycle(DEFAULTS, cycle, 20.5)
    assert play.ended_by[0] == "t_max" and not play.captured[0]
    _, drift = period_states(cycle, play.trajectories[0])
    assert drift.size == 20 and drift.max() <= 1e-10


@pytest.mark.slow
def test_pi_vmax_captures_against_the_same_behaviour(cycle):
    play = play_cycle(DEFAULTS, cycle, 60.5, fixed=True, record=False)
    assert play.captured[0]
    assert play.capture_time[0] < 60 * cycle.period


def test_schedule_edges_always_advance():
    """SwitchingSpeed.next_change may return t itself at a rounded edge; CycleSchedule never does."""
    s = CycleSchedule.of(DEFAULTS, 0.15051404041234567, 0.19905321123456789)
    T = s.period
    t = np.array([k * T + d for k in range(1, 400) for d in (0.0, s.times[0])])
    t = np.concatenate([t, np.nextafter(t, 0), np.nextafter(t, 1)])
    assert np.all(s.next_change(t) > t)
    assert np.all(s(np.arange(1, 400) * T) == DEFAULTS.Ve_max)


def test_start_inside_R_S_is_rejected():
    with pytest.raises(CycleError, match="R_S of P\\(Ve_max\\)") as exc:
        find_cycle(DEFAULTS, (0.2, 1.3))
    assert exc.value.kind == "input"


def test_start_outside_R_S_prime_is_rejected():
    with pytest.raises(CycleError, match="not in Region I of P\\(Ve\\)"):
        check_start(DEFAULTS, (2.5, 2.5))


def test_barrier_closing_is_rejected():
    p = GameParameters(l=1.0, b=1.0, Vp_max=1.0, Ve_max=0.8, Ve=0.3, q1=(0.9, 0.7))
    assert p.barrier_closes
    with pytest.raises(CycleError, match="barrier closes") as exc:
        find_cycle(p, (0.9, 0.7))
    assert exc.value.kind == "input"


def test_q1_crosses_outside_R_S_prime():
    """From the paper's q1 the rotating orbit re-crosses the characteristic just beyond the TS of P(Ve)."""
    g = cycle_guess(DEFAULTS, DEFAULTS.q1)
    assert not g.admits and "outside R_S'" in g.reason
    with pytest.raises(CycleError) as exc:
        find_cycle(DEFAULTS, DEFAULTS.q1)
    assert exc.value.kind == "no-crossing"


def test_return_map_batch_matches_single(cycle):
    starts = np.array([[cycle.q[0], cycle.q[0] + 1e-4], [cycle.q[1], cycle.q[1]]])
    ends, _ = return_map(DEFAULTS, cycle.q, cycle.t_A, cycle.t_B, starts=starts)
    one, _ = return_map(DEFAULTS, cycle.q, cycle.t_A, cycle.t_B)
    assert np.allclose(ends[:, 0], one[:, 0], atol=1e-13)


def test_theorem_2_grid_has_no_counterexample():
    from verify.paper.claims.cycle import controls_by_region
    g = controls_by_region(DEFAULTS, 120)
    assert g["n_counterexamples"] == 0 and g["pi_ve_t_at_Ve_max_equals_pi_vmax"]
    assert g["counts"]["R_S' - R_S"] > 0 and len(set(g["quadrants_of_band"].values())) == 1


def test_catalogue_expects_verified():
    from verify.paper.claims import catalogue  # noqa: F401
    from verify.core import REGISTRY, Status
    for cid in ("lemma-2", "theorem-2"):
        c = REGISTRY[cid]
        assert c.expected is Status.VERIFIED and c.check is not None and c.methods


def test_long_runs_in_one_batch_equal_each_alone(cycle):
    """lemma-2 plays its long runs as one batch (play_cycles): the same trajectories as one run at a time."""
    runs = [(cycle, 6.5, False), (cycle, 4.5, True)]
    together = play_cycles(DEFAULTS, runs)
    for (c, periods, fixed), play in zip(runs, together):
        alone = play_cycle(DEFAULTS, c, periods, fixed=fixed)
        for f in ("capture_time", "ended_by", "t_end", "x_end", "y_end", "events", "integrated"):
            assert np.array_equal(getattr(play, f), getattr(alone, f), equal_nan=f != "ended_by"), f
        a, b = play.trajectories[0].arrays(), alone.trajectories[0].arrays()
        assert all(np.array_equal(a[k], b[k], equal_nan=True) for k in a)
    assert together[1].integrated[0] > 0           # Pi_P(Ve_max) rotates in phase B: its integrated steps are deferred


def test_an_unstable_cycle_is_followed_only_as_long_as_rounding_allows():
    """Edge files p01/p02 (b ~ l): the cycle's largest Floquet modulus is 1.03, the rounded start drifts off it after
    ~700 periods and the 1000-period run "failed"; the run is judged over the periods a fixed-time schedule can follow."""
    from types import SimpleNamespace

    from verify.paper.claims.cycle import PERIODS, followable_periods
    assert followable_periods(SimpleNamespace(multipliers=[0.99, 0.5])) == PERIODS
    n = followable_periods(SimpleNamespace(multipliers=[1.03128, 0.993]))
    assert 500 < n < PERIODS and 1e-15 * 1.03128 ** n <= 1e-8
    assert followable_periods(SimpleNamespace(multipliers=[50.0, 0.1])) == 10


def test_witness_search_refines_then_falls_back_to_the_paper_example():
    """Edge files p08 and p03: at rho_v = 0.2 the 0.02 l grid misses the thin crossing region and the 0.005 l grid finds
    a witness at the run's parameters; at b = 0.05 l no grid state admits a two-arc cycle at all, and the existence
    statement is decided by the paper's example, which the report names."""
    from verify.paper.claims.cycle import _witness_origin, witness_search
    from verify.paper.params import GameParameters
    p03 = GameParameters(l=1.0, b=0.05, Vp_max=1.0, Ve_max=0.6, Ve=0.3, q1=(0.8363, 0.6261))
    cyc, report, at = witness_search(p03)
    assert cyc is not None and at == DEFAULTS and report["parameters"] == "paper example"
    assert [r["grid"]["admit_two_arc_cycle"] for r in report["searches_at_run_parameters"]] == [0, 0]
    assert "AT THE PAPER'S EXAMPLE" in _witness_origin(report, p03)
    cyc, report, at = witness_search(DEFAULTS)
    assert cyc is not None and at is DEFAULTS and report["parameters"] == "run" and _witness_origin(report, DEFAULTS) == ""


def test_fig6_from_the_papers_q1_is_reproducible():
    """Fig. 6 from q1 = (0.8363, 0.6261): no two-arc cycle from q1 itself (q2 lies just beyond the TS of P(Ve)), a
    stable closed orbit with a third rotation arc of ~1.7e-5, and a two-arc start within q1's printed rounding."""
    from verify.paper.claims.cycle import Q1_ROUNDING, _nearest_two_arc_start
    with pytest.raises(CycleError) as exc:
        find_cycle(DEFAULTS, DEFAULTS.q1)
    assert exc.value.kind == "no-crossing"
    c = find_cycle(DEFAULTS, DEFAULTS.q1, strict=False)
    assert not c.checks["two_arc_cycle"] and c.stable and c.residual <= 1e-12 and c.min_distance_over_l > 1.0
    near, tried = _nearest_two_arc_start(DEFAULTS)
    assert near is not None and tried == 2
    assert max(abs(near[0] - DEFAULTS.q1[0]), abs(near[1] - DEFAULTS.q1[1])) <= Q1_ROUNDING * DEFAULTS.l
    assert near == _nearest_two_arc_start(DEFAULTS)[0]


# ----- the switching speed as the exact simulator plays it (lemma-2's schedule-vs-closed-form) -------------------------

def _left_side_fault(monkeypatch):
    """The fresh catalogue's fresh-switching-speed-left-at-jump, applied to the real strategies.py: its
    ``SwitchingSpeed.__call__`` put on the real class (so CycleSchedule inherits it, as in the faulted tree)."""
    import sys
    import types
    from pathlib import Path

    import verify.paper.game.strategies as strategies
    from verify.paper.fault_catalogue_fresh import FRESH_FAULTS
    fault = next(f for f in FRESH_FAULTS if f["id"] == "fresh-switching-speed-left-at-jump")
    src = Path(strategies.__file__).read_text()
    assert src.count(fault["old"]) == 1
    mod = types.ModuleType("faulty_strategies")
    monkeypatch.setitem(sys.modules, mod.__name__, mod)
    exec(compile(src.replace(fault["old"], fault["new"]), "faulty_strategies.py", "exec"), mod.__dict__)
    monkeypatch.setattr(SwitchingSpeed, "__call__", mod.SwitchingSpeed.__call__)
    return fault


def test_a_switching_speed_is_right_continuous():
    """The schedule's convention, which the simulator relies on (it starts a segment at each jump and runs it at the
    speed reported there): the speed after a jump at the jump, the one before just before it."""
    s = SwitchingSpeed((1.0, 2.5), (0.6, 0.3, 0.5))
    assert s(np.array([1.0, 2.5])).tolist() == [0.3, 0.5]
    assert s(np.array([1.0 - 1e-12, 2.5 - 1e-12])).tolist() == [0.6, 0.3]
    c = CycleSchedule.of(DEFAULTS, 0.25, 0.5)
    assert c(np.array([0.25, 0.75, 1.0, 1.5])).tolist() == [DEFAULTS.Ve, DEFAULTS.Ve_max, DEFAULTS.Ve, DEFAULTS.Ve_max]


def test_the_schedule_is_played_as_its_closed_form(cycle):
    from verify.paper.claims.cycle import schedule_vs_closed_form
    ev = schedule_vs_closed_form(DEFAULTS, cycle)
    assert ev["ok"] and ev["right_continuous"] and ev["left_limits"] and ev["jumps_checked"] == 8, ev
    assert all(g["segments"] == 8 and g["error"] <= g["tolerance"] for g in ev["games"]), ev   # measured <= 4.1e-16


def test_the_left_side_at_a_jump_fault_is_caught(cycle, monkeypatch):
    """fresh-switching-speed-left-at-jump: the simulator reads the speed at each jump (every segment after the first
    starts at one), so the evader runs each phase B at Ve_max: 0.0267 l too far over 3.5 periods. In Lemma 2's own plays
    the feedback players change controls at the jump and the event search cuts that segment at once (measured: the
    cycle still closes to 1e-15; the Pi_P(Ve_max) run ends 3.6e-11 away after 3.5 periods)."""
    from verify.paper.claims.cycle import schedule_vs_closed_form
    fault = _left_side_fault(monkeypatch)
    ev = schedule_vs_closed_form(DEFAULTS, cycle)
    assert not ev["ok"] and not ev["right_continuous"] and ev["left_limits"], ev
    assert all(g["error"] > 0.02 for g in ev["games"]), ev
    assert "survives" not in fault

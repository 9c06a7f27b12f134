"""CasADi minimum-time optimal control: known answers, degenerate cases, an infeasible bound, agreement with the synthesis."""
import math

import numpy as np
import pytest

from verify.paper.claims.optimal_control import partition_label
from verify.paper.game import Partition, Synthesis
from verify.paper.ocp import evader_optimum, general_min_time, solve_batch, structured_min_time
from verify.paper.params import DEFAULTS


def test_region_I_state_matches_the_closed_form():
    syn = Synthesis.from_params(DEFAULTS)
    S = syn.partition.surfaces
    tx, ty = (float(v) for v in S.transition_surface(0.7))
    x, y = 0.9 * tx, 0.9 * ty
    F = syn.value(x, y)
    assert int(F.family) == 1
    e = evader_optimum(DEFAULTS, x, y, DEFAULTS.Ve_max)
    assert e.pursuer.first_action == "straight"
    assert abs(e.value - float(F.V)) < 1e-6
    dx, dy = F.evader_direction
    assert abs(e.alpha - math.atan2(float(dx), float(dy))) < 1e-4


def test_state_behind_the_robot_rotates_first():
    x, y = 1.5, -1.2
    e = evader_optimum(DEFAULTS, x, y, DEFAULTS.Ve_max)
    c = Partition.from_params(DEFAULTS).classify(x, y)
    assert e.pursuer.first_action.startswith("rotate")
    assert e.pursuer.first_action == partition_label(float(c.u1), float(c.u2))
    g = general_min_time(DEFAULTS, x, y, e.alpha, DEFAULTS.Ve_max, N=60)
    assert g.converged and g.first_action == e.pursuer.first_action and g.switches <= 1
    assert abs(g.T - e.value) < 2e-3 * (1 + e.value)


def test_inside_the_capture_disc_is_time_zero():
    assert structured_min_time(DEFAULTS, 0.3, 0.2, 0.0, 0.6).T == 0.0
    assert general_min_time(DEFAULTS, 0.3, 0.2, 0.0, 0.6).T == 0.0
    assert evader_optimum(DEFAULTS, 0.5, -0.5, 0.6).value == 0.0


def test_an_infeasible_time_bound_is_reported():
    g = general_min_time(DEFAULTS, 0.0, 5.0, 0.0, 0.6, N=30, T_max=1.0)  # needs 10: cannot capture within 1
    assert not g.converged
    assert "Infeasible" in g.status, g.status


def test_agreement_with_the_synthesis_in_regions_I_and_II():
    syn = Synthesis.from_params(DEFAULTS)
    rng = np.random.default_rng(5)
    x, y = rng.uniform(-2, 2, (2, 4000))
    F = syn.value(x, y)
    pick = [i for code in (1, 3) for i in np.flatnonzero(F.family == code)[:3]]
    res = solve_batch(DEFAULTS, [(x[i], y[i]) for i in pick], DEFAULTS.Ve_max, jobs=2, general=False)
    for i, r in zip(pick, res):
        assert abs(r["value"] - float(F.V[i])) < 1e-5 * (1 + float(F.V[i])), (x[i], y[i], r)


def test_a_warm_start_gives_the_cold_answer():
    e = evader_optimum(DEFAULTS, 1.5, -1.2, DEFAULTS.Ve_max)
    near = general_min_time(DEFAULTS, 1.6, -1.1, e.alpha, DEFAULTS.Ve_max, N=60)
    cold = general_min_time(DEFAULTS, 1.5, -1.2, e.alpha, DEFAULTS.Ve_max, N=60)
    warm = general_min_time(DEFAULTS, 1.5, -1.2, e.alpha, DEFAULTS.Ve_max, N=60, warm=near)
    assert near.converged and cold.converged and warm.converged
    assert warm.extra["warm_started"] and not cold.extra["warm_started"]
    assert abs(warm.T - cold.T) < 1e-5 and warm.first_action == cold.first_action
    other_n = general_min_time(DEFAULTS, 1.5, -1.2, e.alpha, DEFAULTS.Ve_max, N=40, warm=near)  # N differs: ignored
    assert not other_n.extra["warm_started"] and other_n.converged


def test_warm_batch_agrees_with_cold_and_keeps_the_order():
    # two clusters away from the dispersal surface (where the two turns tie and either may be found)
    states = [(0.5, 2.0), (1.5, -1.2), (0.6, 2.2), (1.7, -1.3), (0.4, 2.4), (1.6, -1.5)]
    cold = solve_batch(DEFAULTS, states, DEFAULTS.Ve_max, jobs=2, n_scan=36, warm_start=False)
    warm = solve_batch(DEFAULTS, states, DEFAULTS.Ve_max, jobs=1, n_scan=36, chains=1)  # one chain through all six
    assert [(r["x"], r["y"]) for r in warm] == states == [(r["x"], r["y"]) for r in cold]
    for c, w in zip(cold, warm):
        assert c["general_converged"] and w["general_converged"]
        assert abs(w["general_T"] - c["general_T"]) < 1e-5, (c, w)
        assert w["general_action"] == c["general_action"] and w["action"] == c["action"]


def test_chunked_warm_batch_keeps_the_order():
    rng = np.random.default_rng(3)
    states = [(float(a), float(c)) for a, c in rng.uniform(1.5, 3.0, (9, 2)) * rng.choice([-1, 1], (9, 2))]
    res = solve_batch(DEFAULTS, states, DEFAULTS.Ve_max, jobs=2, n_scan=8)  # chunks over two workers
    assert [(r["x"], r["y"]) for r in res] == states
    assert all(r["general_converged"] for r in res)


def test_solver_free_outer_maximization_agrees_with_ipopt():
    """The default outer maximization (closed-form scan, IPOPT reply) against IPOPT's own, state by state."""
    states = [(0.4, 1.4), (2.5, 1.0), (-1.2, -1.4)]
    scan = solve_batch(DEFAULTS, states, DEFAULTS.Ve_max, jobs=1, general=False)
    ipopt = solve_batch(DEFAULTS, states, DEFAULTS.Ve_max, jobs=1, general=False, outer="ipopt")
    for s, i in zip(scan, ipopt):
        assert s["outer"] == "scan" and i["outer"] == "ipopt"
        assert abs(s["value"] - i["value"]) < 1e-7 * (1 + i["value"]), (s, i)
        assert abs(s["scan_value"] - s["ipopt_reply_T"]) < 1e-7 * (1 + s["value"])
        assert s["action"] == i["action"]
    with pytest.raises(ValueError, match="outer"):
        solve_batch(DEFAULTS, states, DEFAULTS.Ve_max, outer="newton")


def test_beside_the_dispersal_surface_the_two_turns_tie():
    """Against the evader's best line beside the DS the pursuer's two rotation senses give the same time (the max-min
    lies where they cross); away from it one sense is strictly better."""
    from verify.paper.ocp import best_straight_line, is_turn_tie, reply_by_turn_sense
    _, a = best_straight_line(DEFAULTS, 2.0, 0.03, DEFAULTS.Ve_max)
    cw, ccw, none = reply_by_turn_sense(DEFAULTS, 2.0, 0.03, a, DEFAULTS.Ve_max)
    assert abs(cw - ccw) < 1e-6 * cw and is_turn_tie((cw, ccw, none))
    _, a = best_straight_line(DEFAULTS, 0.5, 2.0, DEFAULTS.Ve_max)
    cw, ccw, none = reply_by_turn_sense(DEFAULTS, 0.5, 2.0, a, DEFAULTS.Ve_max)
    assert abs(cw - ccw) > 1e-2 and not is_turn_tie((cw, ccw, none))
    _, a = best_straight_line(DEFAULTS, 0.05, 1.3, DEFAULTS.Ve_max)   # Region I beside the axis: no turn needed
    t = reply_by_turn_sense(DEFAULTS, 0.05, 1.3, a, DEFAULTS.Ve_max)
    assert t[0] == t[1] == t[2] and not is_turn_tie(t)


def test_batch_answers_do_not_depend_on_the_workers():
    """The warm-start chains are cut the same way for any ``jobs`` (each chain starts cold), so a check gives the
    same numbers whether the runner lets it fork workers or not."""
    rng = np.random.default_rng(4)
    states = [(float(a), float(c)) for a, c in rng.uniform(1.3, 2.8, (9, 2)) * rng.choice([-1, 1], (9, 2))]
    one = solve_batch(DEFAULTS, states, DEFAULTS.Ve_max, jobs=1, n_scan=8)
    two = solve_batch(DEFAULTS, states, DEFAULTS.Ve_max, jobs=2, n_scan=8)
    for a, b in zip(one, two):
        assert a["general_T"] == b["general_T"] and a["general_action"] == b["general_action"] and a["value"] == b["value"]

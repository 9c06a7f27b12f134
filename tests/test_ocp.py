"""CasADi minimum-time optimal control: known answers, degenerate cases, an infeasible bound, agreement with the synthesis."""
import math

import numpy as np

from verify.claims.optimal_control import partition_label
from verify.game import Partition, Synthesis
from verify.ocp import evader_optimum, general_min_time, solve_batch, structured_min_time
from verify.params import DEFAULTS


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

"""The HJI level-set value (verify.paper.game.hji), the sampled-data loop and the checks built on them (issue 10).

The fields are the quick sequence (h = 0.2, 0.1, 0.05), solved once and cached under .cache/hji/.
"""
import numpy as np
import pytest

from verify import GameParameters
from verify.paper.game.reference import compare_families, hji_states
from verify.paper.game import PartitionStrategy, Synthesis, hji
from verify.paper.game.play import play_sampled, straight_evader
from verify.paper.ocp import best_straight_line, evader_optimum

P = GameParameters()


@pytest.fixture(scope="module")
def fields():
    return hji.solve_sequence(P, P.Ve_max, "quick", progress=False)


def test_affine_split_of_eq1_is_exact():
    from derivations.model import affine_form
    assert all(e == 0 for e in affine_form().residual)


def test_region_i_closed_form_within_the_error_bar(fields):
    syn = Synthesis.from_params(P)
    x, y = hji_states(P, P.Ve_max, 0.5)
    F = syn.value(x, y)
    E = hji.extrapolate(fields, x, y)
    value, err, _ = hji.group_extrapolation(E, F.family)
    m = (F.family == 1) & E.reached
    assert m.sum() >= 3
    # Region I's V is the closed-form root of |q - (0, Vp V)| = l - Ve V (certified elsewhere)
    assert np.all(np.abs(value[m] - F.V[m]) <= err[m] + 1e-6)


def test_quarter_plane_equals_whole_plane(fields):
    q = fields[0]
    f = hji.solve_field(q.spec.full_plane(), progress=False)
    X, Y = np.meshgrid(q.x, q.y, indexing="ij")
    a, c = q.value(X, Y), f.value(X, Y)
    both = np.isfinite(a) & np.isfinite(c)
    assert both.sum() > 50
    assert np.max(np.abs(a[both] - c[both])) < 1e-4
    # and the whole plane is mirror symmetric
    assert np.allclose(f.value(-X, Y)[both], c[both], atol=1e-4)
    assert np.allclose(f.value(X, -Y)[both], c[both], atol=1e-4)


@pytest.mark.parametrize("speed, scale", [(P.Ve_max, 0.9), (P.Ve, 0.98)])
def test_a_wrong_synthesis_is_caught(speed, scale):
    # at the quick grids (the session's, cached): Region II's error bar at Ve_max (~0.06) is wider than a 2% error, so
    # there V is scaled by 0.9 (the default grids, about 25 s each, catch 0.98 at both speeds); at Ve, 0.98 is caught
    fields = hji.solve_sequence(P, speed, "quick", progress=False)
    syn = Synthesis.from_params(P, speed=speed)
    x, y = hji_states(P, speed, 0.25)
    F = syn.value(x, y)
    E = hji.extrapolate(fields, x, y)
    right = compare_families(E, F.V, F.family, x, y)
    wrong_V = np.where(F.family == 3, scale * F.V, F.V)     # V scaled in Region II
    wrong = compare_families(E, wrong_V, F.family, x, y)
    assert right["II"]["verdict"] != "disagrees"
    assert wrong["II"]["verdict"] == "disagrees"


def test_controls_from_the_gradient(fields):
    f = fields[-1]
    # on the axis below y_c the pursuer goes straight and the evader runs straight away
    u1, u2 = f.pursuer_controls(np.array([0.0]), np.array([1.4]))
    assert u1[0] == u2[0] == P.Vp_max
    sx, cy = f.evader_direction(np.array([0.0]), np.array([1.4]))
    assert abs(sx[0]) < 1e-9 and cy[0] > 0.99
    # by the mirror symmetry x -> -x the turn reverses
    a = f.pursuer_controls(np.array([1.2, -1.2]), np.array([1.2, 1.2]))
    assert a[0][0] == a[1][1] and a[1][0] == a[0][1]


def test_straight_line_bound_matches_ipopt():
    for x0, y0 in ((0.0, 2.0), (1.0, 1.0)):
        v, _ = best_straight_line(P, x0, y0, P.Ve_max)
        e = evader_optimum(P, x0, y0, P.Ve_max)
        assert abs(v - e.value) < 1e-6


def test_bounds_bracket_region_i():
    # Region I on the axis: the value (y - l)/(Vp - Ve) is forced by the line and guaranteed by going straight
    x0, y0 = 0.0, 1.4
    exact = (y0 - P.l) / (P.Vp_max - P.Ve_max)
    lower, _ = best_straight_line(P, x0, y0, P.Ve_max)
    straight = lambda x, y: (np.full_like(x, P.Vp_max), np.full_like(x, P.Vp_max))
    heads = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    up = play_sampled(P, straight, straight_evader(heads), np.zeros(24), np.full(24, y0), P.Ve_max, dt=0.005).capture_time
    assert lower <= exact + 1e-9 <= up.max() + 0.01
    assert abs(lower - exact) < 1e-6


def test_the_us_band_regularises_the_paper_law():
    from verify.paper.game import BandedPartitionStrategy
    band = BandedPartitionStrategy(P, P.Ve_max, band=0.05)
    y0 = 1.3 * P.y_c
    r = play_sampled(P, band.controls, straight_evader(np.pi / 2 - np.deg2rad(20)), [0.0], [y0], P.Ve_max, dt=0.01,
                     t_max=20.0)
    assert np.isfinite(r.capture_time[0])
    u1, u2 = band.controls(np.array([0.01, 0.01]), np.array([y0, -y0]))
    assert u1[0] == u2[0] == P.Vp_max and u1[1] == u2[1] == -P.Vp_max   # forward ahead, backward behind
    with pytest.raises(ValueError, match="band"):
        BandedPartitionStrategy(P, P.Ve_max, band=0.0)


def test_a_stalling_pursuer_is_caught():
    # Pi_P(Ve_max) as printed chatters on the US: against an evader leaving the axis it never captures
    paper = PartitionStrategy(P, P.Ve_max)
    y0 = 1.3 * P.y_c
    r = play_sampled(P, lambda x, y: paper.controls(x, y), straight_evader(np.pi / 2 - np.deg2rad(20)),
                     [0.0], [y0], P.Ve_max, dt=0.01, t_max=20.0)
    assert np.isinf(r.capture_time[0])
    assert abs(r.mean_nu[0]) < 1e-9


def test_grid_spec_rejects_bad_input():
    with pytest.raises(ValueError, match="speed"):
        hji.GridSpec.for_params(P, 1.5, 0.1)
    with pytest.raises(ValueError, match="h"):
        hji.GridSpec.for_params(P, 0.6, -0.1)
    with pytest.raises(ValueError, match="depth"):
        hji.grid_sequence(P, 0.6, "deep")


def test_coarse_grids_do_not_cry_wolf():
    # edge parameters p11 at the quick grids: an observed order ~2.5 once shrank the error bars into a false
    # Region II "disagreement" (the default grids show the order near 0.5 and agreement); orders are capped
    p = GameParameters(l=1.1979, b=0.612, Vp_max=1.6852, Ve_max=1.0705, Ve=0.5691, q1=(1.351, 3.1329))
    fields = hji.solve_sequence(p, p.Ve, "quick", progress=False)
    x, y = hji_states(p, p.Ve, 0.25)
    F = Synthesis.from_params(p, speed=p.Ve).value(x, y)
    fam = compare_families(hji.extrapolate(fields, x, y), F.V, F.family, x, y)
    assert fam["II"]["verdict"] != "disagrees"


def test_a_wide_error_bar_is_not_agreement(fields):
    # the same gaps with error bars inflated beyond the resolution: no family may "agree"
    syn = Synthesis.from_params(P)
    x, y = hji_states(P, P.Ve_max, 0.5)
    F = syn.value(x, y)
    E = hji.extrapolate(fields, x, y)
    wide = hji.Extrapolated(E.values, E.finest, E.order, E.value, E.error + 1.0, np.zeros_like(E.monotone))
    fams = compare_families(wide, F.V, F.family, x, y)
    assert fams and all(f["verdict"] == "undecided" for f in fams.values())


def test_the_box_stays_bounded_for_a_slow_evader():
    # edge parameters p05 (Ve = 0.01 Vp): y_c = 100 l once asked for a grid of ten million nodes
    p = GameParameters(Ve=0.01)
    spec = hji.GridSpec.for_params(p, p.Ve, 0.025)
    assert spec.y_max <= 7.0 * p.l and spec.shape[0] * spec.shape[1] < 100_000


def test_the_pursuit_law_drives_at_the_speed_its_turn_leaves():
    from verify.paper.game import PursuitStrategy
    law = PursuitStrategy(P)
    x = np.array([0.0, 0.5, -0.5, 3.0, 0.0])
    y = np.array([2.0, 2.0, 2.0, 0.1, -2.0])
    u1, u2 = law.controls(x, y)
    nu, om = (u1 + u2) / 2, (u2 - u1) / (2 * P.b)
    assert np.allclose(np.abs(nu) + P.b * np.abs(om), P.Vp_max)       # Eq. (2)'s bound, tight
    assert u1[0] == u2[0] == P.Vp_max and u1[4] == u2[4] == -P.Vp_max  # straight at an evader ahead / behind
    assert om[1] < 0 < om[2]                                           # toward the evader (clockwise to the right)
    assert np.all(np.abs(u1) <= P.Vp_max + 1e-12) and np.all(np.abs(u2) <= P.Vp_max + 1e-12)


@pytest.mark.slow
def test_value_bounds_with_the_us_beyond_the_box(tmp_path):
    # edge parameters p08 (rho_v = 0.1): y_c = 10 l lies beyond the state box, so no axis state exists; the axis
    # figure once crashed on the empty list
    import verify.core.runner as runner
    p = GameParameters(Ve_max=0.1, Ve=0.05)
    rec = runner.run_one("value-bounds", p, True, str(tmp_path))
    assert rec["status"] != "error", rec.get("error")


# --- the numerical Hamiltonians (verify.paper.game._hji_worker), in NumPy: JAX stays in the solver's process


def _gu_nodes(n, rng, spec_b=P.b):
    from verify.paper.game._hji_worker import _affine_parts
    X, Y = rng.uniform(-4, 4, n), rng.uniform(-4, 4, n)
    G = _affine_parts({"b": spec_b})(X, Y)
    return [[np.broadcast_to(np.asarray(G[i][j], float), X.shape) for j in range(2)] for i in range(2)]


def test_hamiltonian_is_the_min_max_of_eq1():
    # brute force over the wheels' box (its vertices: the form is linear in u) and a fine circle of evader headings
    from verify.paper.game._hji_worker import hamiltonian
    rng = np.random.default_rng(3)
    g = _gu_nodes(200, rng)
    Pc, Qc = rng.normal(size=200), rng.normal(size=200)
    Vp, Ve = P.Vp_max, P.Ve_max
    wheels = [(s1 * Vp, s2 * Vp) for s1 in (-1, 1) for s2 in (-1, 1)]
    pursuer = np.min([Pc * (g[0][0] * u1 + g[0][1] * u2) + Qc * (g[1][0] * u1 + g[1][1] * u2) for u1, u2 in wheels], 0)
    th = np.linspace(0, 2 * np.pi, 20001)
    evader = np.max(Ve * (np.outer(Pc, np.cos(th)) + np.outer(Qc, np.sin(th))), 1)
    assert np.allclose(hamiltonian(np, g, Vp, Ve, Pc, Qc), pursuer + evader, atol=1e-6)


@pytest.mark.parametrize("seed", range(4))
def test_godunov_flux_is_the_extremum_over_the_interval(seed):
    # max over [pl, pr] if pl <= pr, min over [pr, pl] otherwise: against a dense scan of the interval
    from verify.paper.game._hji_worker import godunov_x_hamiltonian, hamiltonian
    rng = np.random.default_rng(seed)
    n = 300
    g = _gu_nodes(n, rng)
    pl, pr, Q = rng.normal(0, 2, n), rng.normal(0, 2, n), rng.normal(0, 2, n)
    Q[:20] = 0.0                                   # a zero y-derivative: the stationary points sit at P = 0
    pr[20:40] = pl[20:40]                          # a degenerate interval: H itself (consistency)
    Vp, Ve = P.Vp_max, P.Ve_max
    got = godunov_x_hamiltonian(np, g, Vp, Ve, pl, pr, Q)
    s = np.linspace(0, 1, 4001)[:, None]
    grid = np.minimum(pl, pr) + s * np.abs(pr - pl)
    H = hamiltonian(np, [[np.broadcast_to(e, grid.shape) for e in row] for row in g], Vp, Ve, grid, Q)
    want = np.where(pl <= pr, H.max(0), H.min(0))
    # the scan's own resolution: |dH/dP| <= Ve + Vp (|g00| + |g01|), times half the scan step
    slack = (Ve + Vp * (np.abs(g[0][0]) + np.abs(g[0][1]))) * np.abs(pr - pl) / 4000
    assert np.all(np.abs(got - want) <= slack + 1e-12)
    assert np.allclose(got[20:40], hamiltonian(np, [[e[20:40] for e in row] for row in g], Vp, Ve, pl[20:40], Q[20:40]))
    # Lax-Friedrichs' value at the same data lies beyond Godunov's on the dissipative side (the smearing it measures)
    alpha = Ve + Vp * (np.abs(g[0][0]) + np.abs(g[0][1]))
    lf = hamiltonian(np, g, Vp, Ve, (pl + pr) / 2, Q) + alpha * (pr - pl) / 2
    assert np.all(np.where(pl <= pr, lf >= got - 1e-12, lf <= got + 1e-12))


def test_grid_spec_rejects_an_unknown_scheme():
    with pytest.raises(ValueError, match="scheme"):
        hji.GridSpec.for_params(P, 0.6, 0.1, scheme="upwind")
    with pytest.raises(ValueError, match="domain"):
        hji.GridSpec.for_params(P, 0.6, 0.1, domain="half")


def test_godunov_removes_the_lag_on_the_tracking_surface(fields):
    # on the y-axis beyond y_c the value is U(y) (derivations.tracking; U is proven an upper bound, the HJI converges to
    # it): at h = 0.05 l Lax-Friedrichs lags by about 6% of U, Godunov's flux by under 1%; both converge to U
    from verify.paper.game.surfaces import SingularSurfaces
    from verify.paper.game.corrected import CorrectedSynthesis
    lf = hji.solve_fields(hji.grid_sequence(P, P.Ve_max, "quick", scheme="lax-friedrichs"), progress=False)
    y_c = SingularSurfaces.from_params(P, P.Ve_max).y_c
    y = np.linspace(1.1, 1.8, 8) * y_c
    x = np.zeros_like(y)
    U = CorrectedSynthesis.from_params(P, speed=P.Ve_max).value(x, y).V
    god, lax = fields[-1].value(x, y), lf[-1].value(x, y)
    assert np.all(np.isfinite(god)) and np.all(np.isfinite(lax))
    assert np.max(np.abs(god - U) / U) < 0.01
    assert np.min((lax - U) / U) > 0.04
    for seq in (fields, lf):   # both sequences approach U as h halves
        e = [np.max(np.abs(f.value(x, y) - U)) for f in seq]
        assert e[0] > e[1] > e[2]


def test_a_widened_domain_keeps_the_nodes():
    s = hji.GridSpec.for_params(P, 0.6, 0.1)
    w = s.widened(P.l)
    assert w.shape == (s.shape[0] + 10, s.shape[1] + 10) and w.h == s.h
    with pytest.raises(ValueError, match="margin"):
        s.widened(0.15 * P.l)

"""The value reference of issue 10 (``verify.paper.game.reference``): the synthesis where the HJI confirms it, the HJI
value elsewhere; the DS corner test; the optimal play beside the US; depth-dependent expectations."""
import numpy as np
import pytest

from verify.paper.game.bounds import axis_structure
from verify.paper.game import Synthesis, hji
from verify.paper.game.reference import ValueReference, ridge_has_corner, ridge_slopes
from verify.paper.params import DEFAULTS
from verify.core import REGISTRY, Claim, Status


@pytest.fixture(scope="module")
def slow_speed_reference():
    return ValueReference.solve(DEFAULTS, DEFAULTS.Ve, "quick", progress=False)


@pytest.fixture(scope="module")
def fast_speed_reference():
    return ValueReference.solve(DEFAULTS, DEFAULTS.Ve_max, "quick", progress=False)


def test_reference_takes_the_synthesis_only_where_confirmed(slow_speed_reference):
    R = slow_speed_reference
    assert R.verdicts["I"] == "agrees"
    gx, gy = np.meshgrid(np.linspace(0.1, 1.5, 8), np.linspace(1.2, 3.0, 8))
    fam = Synthesis.from_params(DEFAULTS, speed=DEFAULTS.Ve).value(gx.ravel(), gy.ravel()).family
    x, y = gx.ravel()[fam == 1][:4], gy.ravel()[fam == 1][:4]    # Region I at Ve = 0.3
    assert x.size == 4
    ref = R.value(x, y)
    assert np.all(ref.family == 1) and np.all(ref.source == 1)
    np.testing.assert_array_equal(ref.V, Synthesis.from_params(DEFAULTS, speed=DEFAULTS.Ve).value(x, y).V)
    # and the HJI value it was confirmed by lies within its bar of it
    assert np.all(np.abs(ref.hji - ref.V) <= ref.hji_error)


def test_reference_is_the_hji_value_where_unconfirmed(fast_speed_reference):
    R = fast_speed_reference
    x, y = np.array([0.0, 0.0, 0.8]), np.array([2.0, 2.5, 2.2])   # on the US and in Region III at Ve_max
    ref = R.value(x, y)
    fam = {Synthesis.REGION_NAMES[int(c)] for c in ref.family}
    assert not any(R.verdicts[f] == "agrees" for f in fam)
    assert np.all(ref.source == 2)
    np.testing.assert_array_equal(ref.V, ref.hji)
    assert np.all(ref.error > 0)


def test_reference_has_the_symmetries_of_eq_1(fast_speed_reference):
    x, y = np.array([0.4, 1.2, 2.0]), np.array([1.7, 0.6, 2.2])
    a = fast_speed_reference.value(x, y).V
    for sx, sy in ((-1, 1), (1, -1), (-1, -1)):
        np.testing.assert_array_equal(fast_speed_reference.value(sx * x, sy * y).V, a)


def test_outside_the_box_there_is_no_reference(fast_speed_reference):
    ref = fast_speed_reference.value(np.array([9.0]), np.array([9.0]))
    assert ref.source[0] == 0 and np.isnan(ref.V[0])


def _synthetic_fields(T_of):
    """Three nested quarter-plane 'fields' holding a known function (no solve)."""
    out = []
    for h in (0.1, 0.05, 0.025):
        spec = hji.GridSpec(l=1.0, b=0.75, Vp=1.0, speed=0.6, h=h, x_max=3.0, y_max=1.0, horizon=10.0, snapshot=h)
        x, y = np.arange(0, 3.0 + h / 2, h), np.arange(0, 1.0 + h / 2, h)
        X, Y = np.meshgrid(x, y, indexing="ij")
        out.append(hji.CaptureTimeField(spec, x, y, T_of(X, Y), 0.0))
    return out


def test_ridge_corner_is_told_from_a_smooth_ridge():
    corner = _synthetic_fields(lambda X, Y: 5.0 + X - 1.5 * Y)          # |y| folded: slope 1.5 on both sides
    smooth = _synthetic_fields(lambda X, Y: 5.0 + X - 3.0 * Y ** 2)     # T_y = 0 on the axis
    s, e = ridge_slopes(corner, 2.0, [0.05, 0.1])
    np.testing.assert_allclose(s, [1.5, 1.5], atol=1e-9)
    assert ridge_has_corner(s, e)
    s, e = ridge_slopes(smooth, 2.0, [0.05, 0.1])
    np.testing.assert_allclose(s, [0.15, 0.3], atol=1e-9)
    assert not ridge_has_corner(s, e)
    # a state no grid reached gives no slope
    unreached = _synthetic_fields(lambda X, Y: np.where(X > 1.5, np.inf, 5.0 - Y))
    assert ridge_slopes(unreached, 2.0, [0.05, 0.1]) is None


def test_evader_heading_beside_the_us_is_oblique():
    """Beside the US the HJI evader heads 15-23 deg off radial, as the best straight line does (two methods)."""
    fields = hji.solve_sequence(DEFAULTS, DEFAULTS.Ve_max, "quick", progress=False)
    st = axis_structure(DEFAULTS, DEFAULTS.Ve_max, fields)
    assert st["oblique"] and st["line_oblique"] and st["decided_rows"] >= 2
    for r in st["rows"]:
        assert 10 < r["line_heading_deg"] < 30
        assert r["line_value"] > r["radial_line_value"]
    assert st["max_heading_difference_deg"] < 2.0


def test_expectation_can_depend_on_the_depth():
    c = Claim(id="x", title="t", location="l", statement="s", section="S", expected=Status.FAILED,
              expected_at=(("thorough", Status.REFUTED),))
    assert c.expected_for("default") is Status.FAILED and c.expected_for("quick") is Status.FAILED
    assert c.expected_for("thorough") is Status.REFUTED
    # value-hji is refuted at every depth through universal-surface's exact argument; its HJI comparison alone
    # decides only under --thorough
    assert all(REGISTRY["value-hji"].expected_for(d) is Status.REFUTED for d in ("quick", "default", "thorough"))
    m = REGISTRY["value-hji"].expected_methods_for("quick")
    assert m["isaacs-on-the-axis"] is Status.REFUTED


def test_the_ds_is_a_corner_of_the_hji_value():
    """On the DS at Ve_max the HJI value has a ridge with a corner (slope about 1.5 kept as d halves: 1.49 and 1.37 at
    d = 0.1, 0.2 on the quick grids, offsets of at least twice the finest step; the default grids give 1.5 at d = 0.05,
    0.1), and the HJI pursuer takes the opposite rotations just above and below the axis."""
    fields = hji.solve_sequence(DEFAULTS, DEFAULTS.Ve_max, "quick", progress=False)   # the session's, cached
    s, e = ridge_slopes(fields, 1.3 * DEFAULTS.l, [0.1, 0.2])
    assert ridge_has_corner(s, e)
    h = fields[-1].spec.h
    up = fields[-1].pursuer_controls(np.array([1.3]), np.array([2 * h]))
    dn = fields[-1].pursuer_controls(np.array([1.3]), np.array([-2 * h]))
    assert np.sign(up[1] - up[0]) == -np.sign(dn[1] - dn[0]) != 0


def test_hji_capture_basin_tells_the_two_sides_of_theorem_4():
    """Theorem 4 by the level-set tube: stationary (escape outside it) where the barrier closes, still growing where
    it is open."""
    from verify.paper.claims.theorem4 import BASIN_PAIRS, capture_basin
    from verify.paper.params import GameParameters
    found = {}
    for rv, rd in BASIN_PAIRS:
        q = GameParameters(l=1.0, b=rd, Vp_max=1.0, Ve_max=rv, Ve=rv / 2, q1=DEFAULTS.q1)
        spec = hji.GridSpec(l=1.0, b=rd, Vp=1.0, speed=rv, h=0.1, x_max=2.5, y_max=2.5, horizon=4.0, snapshot=0.1)
        found[q.barrier_closes] = capture_basin(hji.solve_fields([spec], progress=False), 1.0, 4.0)
    assert found[True]["stationary"] and not found[True]["growing"]
    assert found[False]["growing"] and not found[False]["stationary"]


def _fam(n, verdict="agrees", disagree=0, below=0, gap=0.0, err=0.01):
    return {"n": n, "verdict": verdict, "disagree": disagree, "below": below, "extrapolated_median_gap": gap,
            "median_error": err, "agree": n - disagree, "resolved": verdict == "agrees"}


def test_value_hji_corrected_decides_agreement_where_the_synthesis_is_the_value_and_the_side_where_it_is_not():
    """value-hji-corrected (issue 28): Regions I and II refute on a state beyond three error bars and verify only with a
    resolved agreeing family; beside the axis only an HJI value below the synthesis refutes (above is the side the
    exact argument gives)."""
    from verify.paper.claims.value import hji_consistency
    ok = {"set0": {"I": _fam(7, "undecided"), "II": _fam(1, "undecided"), "US": _fam(4, "undecided", gap=0.2),
                   "III": _fam(17, "disagrees", disagree=3, gap=0.2)},
          "set1": {"I": _fam(20), "II": _fam(26), "US": _fam(7), "III": _fam(35)}}
    (s1, d1, n1), (s2, d2, n2) = hji_consistency(ok)
    assert (s1, n1, s2, n2) == (Status.VERIFIED, 54, Status.VERIFIED, 63) and "set1 / I" in d1
    broken = {**ok, "set1": {**ok["set1"], "II": _fam(26, "disagrees", disagree=2)}}        # the synthesis off in II
    assert hji_consistency(broken)[0][0] is Status.REFUTED
    unresolved = {lab: {k: _fam(f["n"], "undecided") for k, f in fs.items()} for lab, fs in ok.items()}
    assert hji_consistency(unresolved)[0][0] is Status.FAILED
    below = {**ok, "set0": {**ok["set0"], "III": _fam(17, "disagrees", disagree=3, below=1, gap=-0.2)}}
    assert hji_consistency(below)[1][0] is Status.REFUTED
    assert hji_consistency({"s": {"I": _fam(3)}})[1][0] is Status.SKIPPED                   # nothing beside the axis

"""Hostile inputs to the numerical API (issue 26): ``Partition.classify``, ``Synthesis.value`` and ``Synthesis.classify``
at far states, with complex / object / string / bool arrays, nan and inf, empty arrays, shapes that do not broadcast,
0-d scalars, huge magnitudes, negative zero on the axes and states inside the capture disc.

Each answer is either right (a closed form, a symmetry) or a documented error naming the argument; never a silent nan.
"""
import math
import warnings

import numpy as np
import pytest

from verify.paper.game import Partition, Region, Synthesis
from verify.paper.game.characteristics import us_tributary_costate
from verify.paper.game.synthesis import UnresolvedStateWarning
from verify.paper.params import DEFAULTS


@pytest.fixture(scope="module")
def part():
    return Partition.from_params(DEFAULTS, speed=0.3)


@pytest.fixture(scope="module")
def syn():
    return Synthesis.from_params(DEFAULTS, speed=0.3)




# ----- far states: the synthesis is defined there (capture from everywhere), Region III reaches to infinity ---------

def _region_III_state(syn, q, frac):
    """The state Region III's characteristic from the US at ``(0, q)`` reaches after the retro-time ``frac`` of the way
    to the x-axis, and its value and costate: the closed form of the rotation (module docstring of the synthesis)."""
    S = syn.partition.surfaces
    l, Vp, V, om = S.l, S.Vp, S.speed, S.Vp / S.b
    vx, vy = (float(c) for c in us_tributary_costate(S, q))
    th, rho = math.atan2(vx, vy), math.hypot(vx, vy)
    sig = frac * (math.pi / 2) / om                       # D = om sigma <= pi/2: quadrant I, before the switch
    r0, r1 = -V * sig * math.sin(th), q - V * sig * math.cos(th)
    D = om * sig
    x, y = math.cos(D) * r0 + math.sin(D) * r1, -math.sin(D) * r0 + math.cos(D) * r1
    return x, y, (q - l) / (Vp - V) + sig, (rho * math.sin(th + D), rho * math.cos(th + D))


@pytest.mark.parametrize("q", [45.0, 60.0, 1e3, 1e6, 1e12, 1e150])
def test_far_states_take_the_closed_form_value_of_region_III(syn, q):
    pts = [_region_III_state(syn, q, f) for f in (0.05, 0.5, 0.97)]
    x, y = np.array([p[0] for p in pts]), np.array([p[1] for p in pts])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        F = syn.value(x, y)
    assert (F.family == 5).all()
    np.testing.assert_allclose(F.V, [p[2] for p in pts], rtol=1e-12)
    np.testing.assert_allclose(F.Vx, [p[3][0] for p in pts], rtol=1e-9, atol=1e-12 / q)
    np.testing.assert_allclose(F.Vy, [p[3][1] for p in pts], rtol=1e-9)


def test_the_issue_s_far_states_are_finite_and_symmetric(syn):
    S = syn.partition.surfaces
    x, y = np.array([50.0, 1e154, 1e308, 50.0]), np.array([1.0, 1.0, 1.0, 0.0])
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        F = syn.value(x, y)
        assert (F.family == [5, 5, 5, 6]).all()              # the last is on the DS
        assert np.isfinite(F.V).all() and np.isfinite(F.Vx).all() and np.isfinite(F.Vy).all()
        # far out the rotation (sigma <= pi / (2 om)) is negligible: V = r / (Vp - V) to rounding
        np.testing.assert_allclose(F.V[1:3], x[1:3] / (S.Vp - S.speed), rtol=1e-14)
        for sx, sy in ((-1, 1), (1, -1), (-1, -1)):
            G = syn.value(sx * x, sy * y)
            np.testing.assert_array_equal(G.V, F.V)
            np.testing.assert_array_equal(G.family, F.family)
            np.testing.assert_array_equal(G.Vx, sx * F.Vx)
            np.testing.assert_array_equal(G.Vy, np.where(y == 0, F.Vy, sy * F.Vy))


def test_far_gradient_is_the_finite_difference_one_and_solves_the_main_equation(syn):
    rng = np.random.default_rng(7)
    r, ph = rng.uniform(45, 400, 300), rng.uniform(0.01, math.pi / 2 - 0.01, 300)
    x, y = r * np.sin(ph), r * np.cos(ph)
    F = syn.value(x, y)
    assert (F.family == 5).all()
    h = 1e-6
    gx = (syn.value(x + h, y).V - syn.value(x - h, y).V) / (2 * h)
    gy = (syn.value(x, y + h).V - syn.value(x, y - h).V) / (2 * h)
    np.testing.assert_allclose(gx, F.Vx, atol=1e-6)
    np.testing.assert_allclose(gy, F.Vy, atol=1e-6)          # the difference's rounding: 1e-16 V / h ~ 1e-7
    assert np.max(np.abs(syn.main_equation_residual(x, y, F.Vx, F.Vy))) < 1e-9


def test_the_far_inversion_agrees_with_the_tables_where_both_reach(syn):
    # two independent starts of Newton (the table's nearest sample; the rotation's own) on Region III inside the table
    rng = np.random.default_rng(5)
    r, ph = rng.uniform(1.5, 39.0, 3000), rng.uniform(0.0, math.pi / 2, 3000)
    x, y = r * np.sin(ph), r * np.cos(ph)
    F = syn.value(x, y)
    m = F.family == 5
    q, sig, ang, ok = syn._invert_far(x[m], y[m])
    assert m.sum() > 2000 and ok.mean() > 0.99
    np.testing.assert_allclose((syn.families[2].V0(q) + sig)[ok], F.V[m][ok], rtol=1e-12)
    rho = syn._us_tributary(q)[1]
    np.testing.assert_allclose((rho * np.sin(ang))[ok], F.Vx[m][ok], atol=1e-12)
    np.testing.assert_allclose((rho * np.cos(ang))[ok], F.Vy[m][ok], atol=1e-12)


def test_a_capture_time_beyond_the_largest_float_is_inf(syn):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        F = syn.value(1.5e308, 1.5e308)        # r = 2.1e308: the capture time > r / Vp overflows
    assert F.V == np.inf and int(F.family) == 5 and np.isfinite(F.Vx) and np.isfinite(F.Vy)


def test_no_silent_nan_on_a_wide_sample_outside_the_disc(syn):
    rng = np.random.default_rng(11)
    x, y = rng.uniform(-2e3, 2e3, (2, 2000))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        F = syn.value(x, y)
    assert (F.family > 0).all() and np.isfinite(F.V).all()


def test_an_unresolved_state_is_warned_about_once_per_call(syn, monkeypatch):
    def nowhere(self, fam, data, X, iters=30):
        n = X.shape[1]
        return np.zeros(n), np.zeros(n), np.zeros(n, bool)
    monkeypatch.setattr(Synthesis, "_invert", nowhere)
    monkeypatch.setattr(Synthesis, "_invert_far", lambda self, X, Y: (np.zeros(X.size),) * 3 + (np.zeros(X.size, bool),))
    with pytest.warns(UnresolvedStateWarning, match="family -1") as rec:
        F = syn.value([4.0, 3.0, 0.5], [1.0, 3.0, 0.5])   # two in Regions II/III, one captured
    assert len(rec) == 1 and (rec[0].message.count, rec[0].message.total) == (2, 3)
    assert np.isnan(F.V[:2]).all() and (F.family[:2] == -1).all() and F.V[2] == 0.0


# ----- what a state is: real numbers, finite, shapes that broadcast --------------------------------------------------

NOT_REAL = [np.array([1.0 + 1.0j]), 1.0 + 0.0j, np.array(["1.5"]), np.array([1.0], dtype=object), [True], ["2"]]


@pytest.mark.parametrize("bad", NOT_REAL, ids=["complex-array", "complex", "str", "object", "bool", "str-list"])
@pytest.mark.parametrize("where", ["x", "y"])
def test_states_must_be_real_numbers(part, bad, where):
    args = {"x": [2.0], "y": [3.0]}
    args[where] = bad
    with warnings.catch_warnings():
        warnings.simplefilter("error")         # the ComplexWarning used to be all the caller got
        with pytest.raises(TypeError, match=rf"^{where}: "):
            part.classify(args["x"], args["y"])
    with pytest.raises(TypeError, match=r"^speed: "):
        part.classify([2.0], [3.0], speed=np.array([0.3 + 0j]))
    with pytest.raises(TypeError, match=r"^x: "):
        part.classify_baseline(np.complex128(2.0 + 1.0j), 3.0)


@pytest.mark.parametrize("x, y", [(np.nan, 1.0), (2.0, np.inf), ([-np.inf, 1.0], 0.0), ([1.0, 2.0], [3.0, np.nan])])
def test_states_must_be_finite(part, x, y):
    with pytest.raises(ValueError, match=r"^x, y: every state must be finite"):
        part.classify(x, y)
    for a, c in np.broadcast(x, y):
        if not (math.isfinite(a) and math.isfinite(c)):
            with pytest.raises(ValueError, match="finite"):
                part.classify_baseline(a, c)     # nan used to come out ROTATE


def test_shapes_that_do_not_broadcast_are_named(part):
    with pytest.raises(ValueError, match=r"^x, y: shapes \(3,\) and \(2,\) do not broadcast"):
        part.classify([2.0, 3.0, 4.0], [1.0, 2.0])
    with pytest.raises(ValueError, match=r"^speed: shape \(2,\)"):
        part.classify([2.0, 3.0, 4.0], 1.0, speed=[0.3, 0.2])


STATES = (np.array([[3.0, 0.5], [2.0, 50.0]]), np.array([[4.0, 0.0], [0.0, 1.0]]))
SAME_STATES = [([[3, 0.5], [2, 50]], [[4, 0], [0, 1]]),
               (np.array([[3, 0], [2, 50]], np.int64) + np.array([[0, 0.5], [0, 0]]), np.array([[4, 0], [0, 1]], np.int32)),
               (np.array([[3, 0.5], [2, 50]], np.float32), [[np.float64(4), np.int8(0)], [np.uint16(0), 1]])]


def test_numbers_of_any_real_kind_give_the_float_answer_and_keep_the_shape(part):
    ref = part.classify(*STATES)
    for x, y in SAME_STATES:
        c = part.classify(x, y)
        for f in ("region", "u1", "u2", "near_boundary", "tau_straight"):
            assert getattr(c, f).shape == (2, 2)
            np.testing.assert_array_equal(getattr(c, f), getattr(ref, f))
    c = part.classify(3, np.int64(4))            # 0-d in, 0-d out
    assert c.region.shape == c.u1.shape == c.near_boundary.shape == () and int(c.region) == int(ref.region[0, 0])
    assert part.classify(np.array([[3.0], [2.0], [50.0]]), [4.0, 1.0]).region.shape == (3, 2)   # broadcasting


@pytest.mark.parametrize("shape", [(0,), (0, 3), (2, 0)])
def test_empty_arrays_give_empty_answers(part, shape):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        c = part.classify(np.zeros(shape), np.zeros(shape))
    for a in (c.region, c.u1, c.u2, c.near_boundary, c.tau_straight):
        assert a.shape == shape


@pytest.mark.parametrize("block", [0, -1, 2.5, "8"])
def test_classify_block_must_be_a_positive_integer(part, block):
    with pytest.raises((ValueError, TypeError), match=r"^block: "):   # -1 returned np.empty's garbage as controls
        part.classify(np.arange(5.0) + 3, np.ones(5), block=block)


def test_classify_in_blocks_of_one_is_the_same(part):
    x, y = np.linspace(-5, 5, 7), np.linspace(4, -3, 7)
    a, c = part.classify(x, y, block=1), part.classify(x, y)
    for f in ("region", "u1", "u2", "near_boundary", "tau_straight"):
        np.testing.assert_array_equal(getattr(a, f), getattr(c, f))


# ----- huge and tiny magnitudes, the axes, the disc ------------------------------------------------------------------

def test_huge_states_classify_without_overflow_warnings_or_false_boundary_flags(part):
    ph = np.linspace(0.05, math.pi / 2 - 0.05, 50)
    for r in (1e5, 1e10, 1e100, 1e154, 1e200, 1e308):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            c = part.classify(r * np.sin(ph), r * np.cos(ph))
        assert (c.region == Region.ROTATE).all()
        assert not c.near_boundary.any(), r            # Region I lies within r <= y_c: no boundary is near them
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        c = part.classify([0.0, 1e308, 1e-300, 1e308], [1e308, 0.0, 1e-300, 1e-300])
    assert list(c.region) == [Region.US, Region.DS, Region.CAPTURED, Region.ROTATE]


NEG_ZERO = [((0.0, 5.0), (-0.0, 5.0)), ((0.0, 2.0), (-0.0, 2.0)), ((5.0, 0.0), (5.0, -0.0)), ((60.0, 0.0), (60.0, -0.0)),
            ((-5.0, 0.0), (-5.0, -0.0)), ((0.0, -5.0), (-0.0, -5.0))]


def test_negative_zero_is_zero_on_both_axes(part):
    # on the US, Region I's segment Y, the DS near and far: -0.0 is +0.0 (the same side and controls)
    for (x, y), (xm, ym) in NEG_ZERO:
        c0, cm = part.classify(x, y), part.classify(xm, ym)
        np.testing.assert_array_equal([c0.region, c0.u1, c0.u2], [cm.region, cm.u1, cm.u2])
        assert int(c0.region) != Region.CAPTURED


def test_inside_the_disc_the_game_is_over(part):
    S = part.surfaces
    ph = np.linspace(0, 2 * math.pi, 9)
    for r in (0.0, 1e-300, 0.5 * S.l, S.l):
        c = part.classify(r * np.sin(ph), r * np.cos(ph))
        assert (c.region == Region.CAPTURED).all() and np.isnan(c.u1).all() and np.isnan(c.u2).all()
    assert int(part.classify(S.l * (1 + 1e-9), 0.0).region) == Region.DS


# ----- the same inputs to Synthesis.value and Synthesis.classify ------------------------------------------------------

@pytest.mark.parametrize("bad", NOT_REAL, ids=["complex-array", "complex", "str", "object", "bool", "str-list"])
@pytest.mark.parametrize("where", ["x", "y"])
def test_synthesis_states_must_be_real_numbers(syn, bad, where):
    args = {"x": [2.0], "y": [3.0]}
    args[where] = bad
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for f in (syn.value, syn.classify):
            with pytest.raises(TypeError, match=rf"^{where}: "):
                f(args["x"], args["y"])


@pytest.mark.parametrize("x, y", [(np.nan, 1.0), (2.0, np.inf), ([-np.inf, 1.0], 0.0), ([1.0, 2.0], [3.0, np.nan])])
def test_synthesis_states_must_be_finite(syn, x, y):
    for f in (syn.value, syn.classify):
        with pytest.raises(ValueError, match=r"^x, y: every state must be finite"):
            f(x, y)


def test_synthesis_shapes_that_do_not_broadcast_are_named(syn):
    for f in (syn.value, syn.classify):
        with pytest.raises(ValueError, match=r"^x, y: shapes \(3,\) and \(2,\) do not broadcast"):
            f([2.0, 3.0, 4.0], [1.0, 2.0])


def test_synthesis_numbers_of_any_real_kind_give_the_float_answer_and_keep_the_shape(syn):
    ref, (rc, r1, r2) = syn.value(*STATES), syn.classify(*STATES)
    for x, y in SAME_STATES:
        F, (c, u1, u2) = syn.value(x, y), syn.classify(x, y)
        for a, b in zip((F.V, F.Vx, F.Vy, F.family, c, u1, u2), (ref.V, ref.Vx, ref.Vy, ref.family, rc, r1, r2)):
            assert a.shape == (2, 2)
            np.testing.assert_array_equal(a, b)
    assert np.isfinite(ref.V).all() and list(ref.family.ravel()) == [5, 0, 6, 5]   # (50, 1) was nan
    F = syn.value(np.float64(3.0), 4)                                  # 0-d in, 0-d out
    assert F.V.shape == F.Vx.shape == F.family.shape == () and float(F.V) == float(ref.V[0, 0])
    G = syn.value(np.array([[3.0], [2.0], [50.0]]), [4.0, 1.0])        # broadcasting
    assert G.V.shape == (3, 2) and G.V[2, 1] == ref.V[1, 1]


@pytest.mark.parametrize("shape", [(0,), (0, 3), (2, 0)])
def test_synthesis_empty_arrays_give_empty_answers(syn, shape):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        F, (codes, u1, u2) = syn.value(np.zeros(shape), np.zeros(shape)), syn.classify(np.zeros(shape), np.zeros(shape))
    for a in (F.V, F.Vx, F.Vy, F.family, codes, u1, u2, *F.evader_direction):
        assert a.shape == shape


def test_synthesis_at_huge_states_warns_nothing(syn):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        F = syn.value([0.0, 1.7e308, 1e308, 1e-300, 1e200], [1.7e308, 0.0, 1e-300, 1e-300, 1e200])
        syn.classify([0.0, 1e308, 1e200], [1e308, 0.0, 1e200])
    assert list(F.family) == [2, 6, 5, 0, 5]
    assert F.V[0] == np.inf and F.V[1] == np.inf            # capture times beyond the largest float
    assert np.isfinite(F.V[2]) and F.V[3] == 0 and np.isfinite(F.V[4])


def test_synthesis_negative_zero_is_zero_on_both_axes(syn):
    for (x, y), (xm, ym) in NEG_ZERO:
        F0, Fm = syn.value(x, y), syn.value(xm, ym)
        np.testing.assert_array_equal([F0.V, F0.Vx, F0.Vy, F0.family], [Fm.V, Fm.Vx, Fm.Vy, Fm.family])
        assert np.isfinite(F0.V) and F0.V > 0


def test_synthesis_inside_the_disc_the_game_is_over(syn):
    l = syn.partition.surfaces.l
    ph = np.linspace(0, 2 * math.pi, 9)
    for r in (0.0, 1e-300, 0.5 * l, l):
        F = syn.value(r * np.sin(ph), r * np.cos(ph))
        assert (F.V == 0).all() and (F.family == 0).all() and np.isnan(F.Vx).all() and np.isnan(F.Vy).all()
        assert np.isnan(F.evader_direction[0]).all()
    F = syn.value(l * (1 + 1e-9), 0.0)
    assert F.V > 0 and int(F.family) == 6

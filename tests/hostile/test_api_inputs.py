"""Hostile inputs to the numerical API (issue 26): ``Partition.classify`` with complex / object / string / bool arrays,
nan and inf, empty arrays, shapes that do not broadcast, 0-d scalars, huge magnitudes, negative zero on the axes and
states inside the capture disc.

Each answer is either right (a closed form, a symmetry) or a documented error naming the argument; never a silent nan.
"""
import math
import warnings

import numpy as np
import pytest

from verify.paper.game import Partition, Region
from verify.paper.params import DEFAULTS


@pytest.fixture(scope="module")
def part():
    return Partition.from_params(DEFAULTS, speed=0.3)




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

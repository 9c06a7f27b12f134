"""The partition classifier: symmetry, the per-state baseline, hand-computed states, Region I's closed form, Lemma 1."""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from verify.paper.game import Partition, Region, SingularSurfaces
from verify.paper.params import DEFAULTS, GameParameters

PARAMS = [DEFAULTS, GameParameters(l=2.0, b=0.4, Vp_max=1.5, Ve_max=0.5, Ve=0.2, q1=(3.0, 1.0)),
          GameParameters(l=1.0, b=1.0, Vp_max=1.0, Ve_max=0.7, Ve=0.4, q1=(2.0, 1.0))]


@pytest.fixture(params=range(len(PARAMS)), ids=["paper", "narrow", "wide"])
def part(request):
    p = PARAMS[request.param]
    assert not Partition.from_params(p).surfaces.barrier_closes
    return Partition.from_params(p)


def test_symmetries(part):
    rng = np.random.default_rng(0)
    x, y = rng.uniform(-5, 5, (2, 20000))
    c, cx, cy = part.classify(x, y), part.classify(-x, y), part.classify(x, -y)
    assert np.array_equal(c.region, cx.region) and np.array_equal(c.region, cy.region)
    m = ~np.isnan(c.u1)
    assert np.array_equal(c.u1[m], cx.u2[m]) and np.array_equal(c.u2[m], cx.u1[m])  # x -> -x swaps the wheels
    assert np.array_equal(c.u1[m], -cy.u1[m]) and np.array_equal(c.u2[m], -cy.u2[m])  # y -> -y drives backwards


def test_against_the_per_state_baseline(part):
    rng = np.random.default_rng(1)
    x, y = rng.uniform(-4, 4, (2, 4000)) * part.surfaces.l
    c = part.classify(x, y)
    base = np.array([part.classify_baseline(a, b) for a, b in zip(x, y)])
    assert np.array_equal(c.region[~c.near_boundary], base[~c.near_boundary])


def test_hand_computed_states():
    P = Partition.from_params(DEFAULTS)
    S = P.surfaces
    tx, ty = (float(v) for v in S.transition_surface(0.7))
    bx, by = (0.5 * (S.bup[0] + S.barrier_end[0]), 0.5 * (S.bup[1] + S.barrier_end[1]))
    cases = {
        (tx * (1 - 1e-7), ty * (1 - 1e-7)): Region.REGION_I,   # just below the TS
        (tx * (1 + 1e-7), ty * (1 + 1e-7)): Region.ROTATE,     # just above it
        (bx * (1 - 1e-7), by * (1 - 1e-7)): Region.REGION_I,   # just inside the BS
        (bx * (1 + 1e-7), by * (1 + 1e-7)): Region.ROTATE,     # just outside it
        (0.0, 2.0): Region.US, (1e-7, 2.0): Region.ROTATE, (0.0, 1.5): Region.REGION_I, (1e-7, 1.5): Region.REGION_I,
        (0.0, S.y_c): Region.US, (2.0, 0.0): Region.DS, (-2.0, 0.0): Region.DS, (0.5, 0.5): Region.CAPTURED,
        (1.0, 0.0): Region.CAPTURED, (3.0, 0.1): Region.ROTATE, (0.0, -3.0): Region.US,
    }
    for (x, y), want in cases.items():
        got = Region(int(P.classify(x, y).region))
        assert got == want, ((x, y), got, want)
    c = P.classify(0.0, 3.0)
    assert (float(c.u1), float(c.u2)) == (1.0, 1.0)
    c = P.classify(0.0, -3.0)
    assert (float(c.u1), float(c.u2)) == (-1.0, -1.0)   # the US behind: drive backwards
    c = P.classify(3.0, 1.0)
    assert (float(c.u1), float(c.u2)) == (1.0, -1.0)    # evader to the right: turn clockwise (omega < 0)
    c = P.classify(-3.0, 1.0)
    assert (float(c.u1), float(c.u2)) == (-1.0, 1.0)
    assert np.isnan(P.classify(2.0, 0.0).u1)           # the DS is randomized by the strategy
    u1, u2 = P.ds_controls(2.0, True)
    assert (float(u1), float(u2)) == (1.0, -1.0)


def test_on_the_surfaces_flags_near_boundary():
    P = Partition.from_params(DEFAULTS)
    S = P.surfaces
    s_ = np.linspace(S.s_c + 0.01, S.usable_part_angle - 0.01, 50)
    tx, ty = S.transition_surface(s_)
    c = P.classify(tx, ty)
    assert c.near_boundary.all()
    assert not P.classify(tx * 0.99, ty * 0.99).near_boundary.any()


def test_region_I_capture_time_is_the_straight_retro_time(part):
    S = part.surfaces
    rng = np.random.default_rng(2)
    s_ = rng.uniform(0.01, S.usable_part_angle - 0.01, 2000)
    tau_max = np.minimum(S.l / S.speed, S.tau_s(s_))
    tau = rng.uniform(0.0, 1.0, 2000) * tau_max * 0.999
    x = S.l * np.sin(s_) - tau * S.speed * np.sin(s_)
    y = S.l * np.cos(s_) + tau * (S.Vp - S.speed * np.cos(s_))
    c = part.classify(x, y)
    inside = c.region == Region.REGION_I
    assert inside[tau > 1e-6].all()
    np.testing.assert_allclose(c.tau_straight[inside], tau[inside], rtol=1e-9, atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(b=st.floats(0.05, 1.0), V=st.floats(0.05, 0.95), frac=st.floats(0.01, 0.99), seed=st.integers(0, 2**31 - 1))
def test_lemma_1_nesting_property_hypothesis(b, V, frac, seed):
    """Property (hypothesis): R_S(V) is contained in R_S(V') for every V' = frac V < V."""
    p = GameParameters(l=1.0, b=b, Vp_max=1.0, Ve_max=0.99, Ve=0.5, q1=(2.0, 2.0))
    A, B = Partition.from_params(p, V), Partition.from_params(p, frac * V)
    assume(not A.surfaces.barrier_closes)
    x, y = np.random.default_rng(seed).uniform(-4, 4, (2, 20000))
    a, c = A.classify(x, y), B.classify(x, y)
    assert not (a.straight & ~c.straight & ~a.near_boundary & ~c.near_boundary).any()


@pytest.mark.parametrize("seed", range(8))
def test_lemma_1_nesting_property(seed):
    """R_S(V) is contained in R_S(V') for V' < V (random robots and speeds)."""
    rng = np.random.default_rng(100 + seed)
    while True:  # draw until the barrier of the faster partition does not close (Lemma 1's setting)
        b, V = rng.uniform(0.05, 1.0), rng.uniform(0.05, 0.95)
        V2 = rng.uniform(0.01, V)
        p = GameParameters(l=1.0, b=b, Vp_max=1.0, Ve_max=0.99, Ve=0.5, q1=(2.0, 2.0))
        A, B = Partition.from_params(p, V), Partition.from_params(p, V2)
        if not A.surfaces.barrier_closes:
            break
    x, y = rng.uniform(-4, 4, (2, 50000))
    a, c = A.classify(x, y), B.classify(x, y)
    assert not (a.straight & ~c.straight & ~a.near_boundary & ~c.near_boundary).any()


def test_bad_speed_is_rejected():
    with pytest.raises(ValueError, match="speed: must satisfy 0 < speed < Vp_max"):
        SingularSurfaces.from_params(DEFAULTS, 1.5)
    with pytest.raises(ValueError):
        Partition.from_params(DEFAULTS, -0.1)


def test_curves_in_four_quadrants_are_mirror_images():
    S = SingularSurfaces.from_params(DEFAULTS)
    c = S.curves(n=50)
    for name in ("UP", "TS", "BS"):
        (x1, y1), (x2, y2), (x3, y3), (x4, y4) = c[name]
        np.testing.assert_array_equal(x2, -x1)
        np.testing.assert_array_equal(y3, -y1)
        np.testing.assert_array_equal(x4, x1)
    # every TS point is on the partition's boundary in every quadrant
    P = Partition.from_params(DEFAULTS)
    for x, y in c["TS"]:
        assert P.classify(x[1:-1], y[1:-1]).near_boundary.all()


def test_classify_without_margins_gives_the_same_regions_and_controls(part):
    """``margins=False`` (the strategies' fast path) skips only the boundary flags: regions, controls and the
    straight-path time are the same to the bit, including on the axes, the circle and at mixed speeds."""
    rng = np.random.default_rng(5)
    l = part.surfaces.l
    x = np.concatenate([rng.uniform(-5, 5, 4000) * l, [0.0, 0.0, l, 2 * l, 0.0], np.zeros(50)])
    y = np.concatenate([rng.uniform(-5, 5, 4000) * l, [l, 3 * l, 0.0, 0.0, part.surfaces.y_c],
                        np.linspace(0.5, 4, 50) * part.surfaces.y_c])
    for speed in (None, rng.uniform(0.2, 0.9, x.size) * part.surfaces.Vp):
        full, fast = part.classify(x, y, speed=speed), part.classify(x, y, speed=speed, margins=False)
        assert fast.near_boundary is None and full.near_boundary is not None
        for name in ("region", "u1", "u2", "tau_straight"):
            assert np.array_equal(getattr(full, name), getattr(fast, name), equal_nan=True), name

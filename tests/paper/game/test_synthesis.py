"""The synthesis of optimal play: the main equation, the gradient, continuity, symmetry, and the strategies."""
import math

import numpy as np
import pytest
import sympy as sp

from derivations.paths import rotating_path
from derivations.symbols import Ve, Vp, b
from verify.paper.game import (ConstantSpeed, DegradingSpeed, EvaderStrategy, PartitionStrategy, Synthesis,
                         SwitchingSpeed)
from verify.paper.params import DEFAULTS, GameParameters

PARAMS = [DEFAULTS, GameParameters(l=2.0, b=0.4, Vp_max=1.5, Ve_max=0.5, Ve=0.2, q1=(3.0, 1.0))]


@pytest.fixture(scope="module", params=range(len(PARAMS)), ids=["paper", "narrow"])
def syn(request):
    return Synthesis.from_params(PARAMS[request.param])


def test_main_equation_and_gradient(syn):
    rng = np.random.default_rng(0)
    l = syn.partition.surfaces.l
    x, y = rng.uniform(-4, 4, (2, 3000)) * l
    F = syn.value(x, y)
    assert (F.family >= 0).all()  # every state resolved
    h = 1e-6 * l
    Fs = [syn.value(x + h, y), syn.value(x - h, y), syn.value(x, y + h), syn.value(x, y - h)]
    same = (F.family > 0) & (F.family != 6) & np.all([G.family == F.family for G in Fs], axis=0)
    gx, gy = (Fs[0].V - Fs[1].V) / (2 * h), (Fs[2].V - Fs[3].V) / (2 * h)
    assert same.sum() > 2500
    assert np.max(np.abs(syn.main_equation_residual(x, y, F.Vx, F.Vy))[same]) < 1e-12
    assert np.max(np.abs(syn.main_equation_residual(x, y, gx, gy))[same]) < 1e-5
    np.testing.assert_allclose(gx[same], F.Vx[same], rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(gy[same], F.Vy[same], rtol=1e-5, atol=1e-6)


def test_region_I_is_the_straight_line_time_in_closed_form(syn):
    S = syn.partition.surfaces
    s_, tau = 0.3 * S.usable_part_angle, 0.5 * S.l / S.speed
    if s_ > S.s_c:
        tau = min(tau, 0.5 * S.tau_s(s_))
    x = S.l * math.sin(s_) - tau * S.speed * math.sin(s_)
    y = S.l * math.cos(s_) + tau * (S.Vp - S.speed * math.cos(s_))
    F = syn.value(x, y)
    assert int(F.family) == 1
    assert abs(float(F.V) - tau) < 1e-12
    np.testing.assert_allclose(F.evader_direction, (math.sin(s_), math.cos(s_)), atol=1e-12)


def test_continuous_across_the_TS(syn):
    S = syn.partition.surfaces
    ss = np.linspace(S.s_c + 0.02, S.usable_part_angle - 0.05, 40)
    tx, ty = S.transition_surface(ss)
    gaps = []
    for d in (1e-4, 1e-6):
        a, b = syn.value(tx * (1 - d), ty * (1 - d)), syn.value(tx * (1 + d), ty * (1 + d))
        assert (a.family == 1).all() and (b.family == 3).all()
        gaps.append(np.max(np.abs(a.V - b.V)))
    assert gaps[1] < gaps[0] / 50  # the jump vanishes with the offset


def test_symmetry_of_the_value(syn):
    rng = np.random.default_rng(3)
    x, y = rng.uniform(0.05, 4, (2, 500))
    F, Fx, Fy = syn.value(x, y), syn.value(-x, y), syn.value(x, -y)
    np.testing.assert_allclose(F.V, Fx.V, rtol=1e-12)
    np.testing.assert_allclose(F.V, Fy.V, rtol=1e-12)
    np.testing.assert_allclose(F.Vx, -Fx.Vx, rtol=1e-12)
    np.testing.assert_allclose(F.Vy, -Fy.Vy, rtol=1e-12)


def test_us_value():
    syn = Synthesis.from_params(DEFAULTS)
    F = syn.value(0.0, 3.0)
    assert int(F.family) == 2 and abs(float(F.V) - (3.0 - 1.0) / (1.0 - 0.6)) < 1e-12


def test_closed_barrier_is_rejected():
    closed = GameParameters(l=1.0, b=1.0, Vp_max=1.0, Ve_max=0.9, Ve=0.3, q1=(2.0, 2.0))
    with pytest.raises(ValueError, match="barrier closes"):
        Synthesis.from_params(closed)


def test_strategies():
    pi = PartitionStrategy(DEFAULTS, DEFAULTS.Ve_max, seed=4)
    u1, u2 = pi.controls(np.array([2.0, 3.0, 0.0, 0.5]), np.array([0.0, 1.0, 3.0, 0.5]))
    assert abs(u1[0]) == 1.0 and u2[0] == -u1[0]          # DS: one of the two tied rotations
    assert (u1[1], u2[1]) == (1.0, -1.0) and (u1[2], u2[2]) == (1.0, 1.0) and np.isnan(u1[3])
    again = PartitionStrategy(DEFAULTS, DEFAULTS.Ve_max, seed=4).controls(np.array([2.0]), np.array([0.0]))
    assert again[0][0] == u1[0]                            # deterministic under a seed
    gam = EvaderStrategy(DEFAULTS, DEFAULTS.Ve, SwitchingSpeed((1.0,), (0.6, 0.3)))
    v1, v2 = gam.controls(np.array([0.0]), np.array([3.0]), t=np.array([2.0]))
    assert v1[0] == 0.3 and abs(v2[0]) < 1e-12            # on the US the evader runs straight away
    assert ConstantSpeed(0.4)(np.zeros(3)).tolist() == [0.4] * 3
    d = DegradingSpeed(0.6, 0.2, 2.0)(np.array([0.0, 1e9]))
    assert d[0] == 0.6 and abs(d[1] - 0.2) < 1e-12
    with pytest.raises(ValueError):
        SwitchingSpeed((1.0, 0.5), (0.1, 0.2, 0.3))


def test_classify_names_every_region():
    syn = Synthesis.from_params(DEFAULTS)
    S = syn.partition.surfaces
    tx, ty = (float(v) for v in S.transition_surface(0.7))
    pts = {"I": (tx * 0.98, ty * 0.98), "II": (tx * 1.02, ty * 1.02), "III": (2.0, 2.0), "US": (0.0, 3.0),
           "DS": (2.0, 0.0), "captured": (0.2, 0.2)}
    x = np.array([p[0] for p in pts.values()])
    y = np.array([p[1] for p in pts.values()])
    codes, u1, u2 = syn.classify(x, y)
    assert [Synthesis.REGION_NAMES[int(c)] for c in codes] == list(pts)
    assert (u1[0], u2[0]) == (1.0, 1.0) and (u1[1], u2[1]) == (1.0, -1.0)


def test_the_rotation_forward_map_is_the_derived_path():
    """``Synthesis._rotate_xy`` (NumPy, the families' forward map) against the turn in place derived and checked
    against ``dX/dsigma = -f`` in :func:`derivations.paths.rotating_path`."""
    p = GameParameters()
    S = Synthesis.from_params(p)
    R = rotating_path()
    assert R.residual == (0, 0)
    f = sp.lambdify(R.symbols, [e.subs({Ve: p.Ve_max, Vp: p.Vp_max, b: p.b}) for e in (R.x, R.y)], "numpy")
    rng = np.random.default_rng(3)
    x0, y0, th, sig = rng.uniform(-2, 2, 50), rng.uniform(1, 4, 50), rng.uniform(-3, 3, 50), rng.uniform(0, 3, 50)
    X, Y, _ = S._rotate_xy(x0, y0, th, sig)
    Xd, Yd = f(x0, y0, np.sin(th), np.cos(th), sig)
    assert np.max(np.abs(X - Xd)) < 1e-12 and np.max(np.abs(Y - Yd)) < 1e-12

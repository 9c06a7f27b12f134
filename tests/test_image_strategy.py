"""The image-based law of Theorem 3 (verify.image.strategy) against the state-space classifier."""
import math

import numpy as np
import pytest

from verify.claims.image_strategy import boundary_states, compare_laws
from verify.game.partition import Partition
from verify.game.simulate import simulate
from verify.game.strategies import EvaderStrategy, PartitionStrategy
from verify.image.strategy import (REALISTIC_MIRRORS, Camera, HysteresisImagePursuer, ImageStrategy, NoisyImagePursuer,
                                   fixed_step_play, frame_noise, mirror_camera)
from verify.params import DEFAULTS as P

CAMS = {k: mirror_camera(**m) for k, m in REALISTIC_MIRRORS.items()}


@pytest.fixture(scope="module")
def strategies():
    return {k: ImageStrategy(P, c) for k, c in CAMS.items()}


def _random(n, seed=0, r_max=7.0):
    rng = np.random.default_rng(seed)
    r, ph = r_max * np.sqrt(rng.random(n)), rng.uniform(-math.pi, math.pi, n)
    return r * np.sin(ph), r * np.cos(ph)


@pytest.mark.parametrize("kind", sorted(CAMS))
def test_cameras_have_positive_k(kind):
    assert CAMS[kind].k > 0


@pytest.mark.parametrize("kind", sorted(CAMS))
def test_random_states_agree(strategies, kind):
    x, y = _random(50_000, seed=1)
    c = compare_laws(strategies[kind], CAMS[kind], x, y)
    assert c["disagreements"] == 0, c["examples"]


@pytest.mark.parametrize("kind", sorted(CAMS))
def test_states_beside_every_boundary_agree(strategies, kind):
    part = strategies[kind].partition
    for name, (x, y) in boundary_states(part, 300, 1e-9).items():
        c = compare_laws(strategies[kind], CAMS[kind], x, y)
        assert c["disagreements"] == 0, (name, c["examples"])


def test_exact_ts_mode_equals_table_mode(strategies):
    st = strategies["hyperbolic"]
    x, y = _random(5000, seed=2)
    xb, yb = CAMS["hyperbolic"].project_state(x, y)
    a, b = st.decide(xb, yb), st.decide(xb, yb, exact=True)
    assert np.array_equal(a.region, b.region)


def test_quadrant_symmetries(strategies):
    st = strategies["parabolic"]
    x, y = _random(5000, seed=3)
    x, y = np.abs(x) + 1e-3, np.abs(y) + 1e-3
    cam = CAMS["parabolic"]
    q1 = st.decide(*cam.project_state(x, y))
    q2 = st.decide(*cam.project_state(-x, y))      # x -> -x swaps the wheels
    q4 = st.decide(*cam.project_state(x, -y))      # y -> -y negates both
    ok = np.isfinite(q1.u1)
    assert np.array_equal(q2.u1[ok], q1.u2[ok]) and np.array_equal(q2.u2[ok], q1.u1[ok])
    assert np.array_equal(q4.u1[ok], -q1.u1[ok]) and np.array_equal(q4.u2[ok], -q1.u2[ok])


def test_reflected_camera_is_refused_and_detected():
    bad = mirror_camera("hyperbolic", 1.0, 2.0, 1.2)
    assert bad.k < 0
    with pytest.raises(ValueError):
        ImageStrategy(P, bad)
    x, y = _random(20_000, seed=4)
    c = compare_laws(ImageStrategy(P, bad, allow_negative=True), bad, x, y)
    assert c["disagreements"] > 0


def test_mismatched_camera_is_detected(strategies):
    x, y = _random(20_000, seed=5)
    c = compare_laws(strategies["parabolic"], CAMS["hyperbolic"], x, y)
    assert c["disagreements"] > 0


def test_identity_camera_is_the_polar_description():
    ident = Camera(0.0, 1.0, -1.0)
    x, y = _random(20_000, seed=6)
    assert np.allclose(ident.g(np.hypot(x, y)), np.hypot(x, y), rtol=0, atol=0)
    assert compare_laws(ImageStrategy(P, ident), ident, x, y)["disagreements"] == 0


def test_g_inverse_and_reconstruction(strategies):
    cam = CAMS["hyperbolic"]
    r = np.linspace(0, 20, 1001)
    assert np.max(np.abs(cam.radius_from_image(cam.g(r)) - r)) < 1e-10
    x, y = _random(5000, seed=7)
    xb, yb = cam.project_state(x, y)
    rec = strategies["hyperbolic"].reconstruct_and_classify(xb, yb)
    assert np.mean(rec.region == Partition.from_params(P).classify(x, y).region) > 0.999


@pytest.mark.parametrize("kind", sorted(CAMS))
def test_closed_loop_same_capture_times(strategies, kind):
    gam = EvaderStrategy(P, P.Ve_max)
    X = np.array([0.5, 2.0, -1.5, 0.3, -2.5])
    Y = np.array([1.6, 0.7, -2.0, -3.0, 2.2])
    a = simulate(P, strategies[kind], gam, X, Y)
    b = simulate(P, PartitionStrategy(P, P.Ve_max), gam, X, Y)
    assert np.array_equal(a.ended_by, b.ended_by)
    assert np.nanmax(np.abs(a.capture_time - b.capture_time)) <= 1e-12


def test_frame_noise_is_deterministic_and_normal():
    a = frame_noise(3, np.arange(20000))
    b = frame_noise(3, np.arange(20000))
    assert np.array_equal(a[0], b[0])
    assert abs(np.mean(a[0])) < 0.05 and abs(np.std(a[1]) - 1) < 0.05
    assert not np.array_equal(frame_noise(4, np.arange(10))[0], a[0][:10])


def test_noise_free_noisy_pursuer_equals_law(strategies):
    st = strategies["hyperbolic"]
    x, y = _random(2000, seed=8, r_max=5)
    x, y = x[np.hypot(x, y) > 1.01], y[np.hypot(x, y) > 1.01]
    u = NoisyImagePursuer(st, 0.0).controls(x, y, np.zeros(x.size))
    v = st.controls(x, y)
    ok = np.isfinite(v[0])
    assert np.array_equal(u[0][ok], v[0][ok])


def test_fixed_step_with_us_band_captures(strategies):
    st = strategies["hyperbolic"]
    pix = CAMS["hyperbolic"].image_radius_bound / 500
    gam = EvaderStrategy(P, P.Ve_max)
    X, Y = np.array([0.5, 2.0]), np.array([1.6, 0.7])
    h = HysteresisImagePursuer(NoisyImagePursuer(st, 1 * pix, fps=10, seed=1), 8 * pix, us_layer=True)
    T, cap, _ = fixed_step_play(P, h, gam, X, Y, dt=0.025, t_max=20.0, memory=True)
    assert cap.all()

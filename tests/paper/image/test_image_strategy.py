"""The image-based law of Theorem 3 (verify.paper.image.strategy) against the state-space classifier."""
import math

import numpy as np
import pytest

from verify.paper.claims.image_strategy import boundary_states, compare_laws
from verify.paper.game.partition import Partition, Region
from verify.paper.game.play import simulate
from verify.paper.game.strategies import EvaderStrategy, PartitionStrategy
from verify.paper.image.strategy import (REALISTIC_MIRRORS, Camera, HysteresisImagePursuer, ImageStrategy, NoisyImagePursuer,
                                   fixed_step_play, fixed_step_play_many, frame_noise, mirror_camera)
from verify.paper.params import DEFAULTS as P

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
    _, cap, _ = fixed_step_play(P, h, gam, X, Y, dt=0.025, t_max=20.0, memory=True)
    assert cap.all()


# ----- the vectorized closed loops against the loop they replace -----------------------------------------------
class _RefNoisy:
    """The noisy image law as it was written before the fused evaluation (one pursuer, its own call)."""

    def __init__(self, st, sigma, fps, seed):
        self.st, self.sigma, self.fps, self.seed = st, sigma, fps, seed

    def detect(self, x, y, t):
        xb, yb = self.st.camera.project_state(x, y)
        if self.sigma == 0:
            return xb, yb
        n1, n2 = frame_noise(self.seed, np.floor(np.asarray(t, float) * self.fps))
        return xb + self.sigma * n1, yb + self.sigma * n2

    def controls(self, x, y, t, speed=None):
        xb, yb = self.detect(x, y, t)
        u1, u2 = self.st._ds(xb, self.st.decide(xb, yb))
        bad = ~np.isfinite(u1)
        if bad.any():
            sy = np.where(np.asarray(yb)[bad] < 0, -1.0, 1.0) * self.st.surfaces.Vp
            u1[bad], u2[bad] = sy, sy
        return u1, u2


class _RefHysteresis:
    """The hysteresis pursuer as it was written before the fused evaluation."""

    def __init__(self, noisy, band, us_layer=False):
        self.noisy, self.band, self.us_layer, self.memory_array = noisy, band, us_layer, None

    def hold_controls(self, x, y, t, speed, last, games):
        self.memory_array = last
        return self.controls(x, y, t)

    def controls(self, x, y, t):
        st = self.noisy.st
        xb, yb = self.noisy.detect(x, y, t)
        d = st.decide(xb, yb)
        u1, u2 = self.noisy.controls(x, y, t)
        if self.us_layer:
            on = (np.abs(xb) < self.band) & (np.abs(yb) >= st.g_yc)
            sy = np.where(yb < 0, -1.0, 1.0) * st.surfaces.Vp
            u1, u2 = np.where(on, sy, u1), np.where(on, sy, u2)
            if self.memory_array is None or self.band <= 0:
                return u1, u2
            m = np.asarray(self.memory_array, float).reshape(-1, 2)
            hold = (np.abs(d.margin) < self.band) & ~on & (d.region != Region.CAPTURED) & np.isfinite(m[:, 0])
            return np.where(hold, m[:, 0], u1), np.where(hold, m[:, 1], u2)
        if self.memory_array is None or self.band <= 0:
            return u1, u2
        m = np.asarray(self.memory_array, float).reshape(-1, 2)
        hold = (np.abs(d.margin) < self.band) | (np.abs(xb) < self.band) | (np.abs(yb) < self.band)
        hold &= (d.region != Region.CAPTURED) & np.isfinite(m[:, 0])
        return np.where(hold, m[:, 0], u1), np.where(hold, m[:, 1], u2)


def _ref_one_game(params, pursuer, evader, x0, y0, dt, t_max):
    """ONE game of the engine's fixed-step (RK4) sampled mode, the reference pursuer on its own."""
    T, cap, sw = fixed_step_play(params, pursuer, evader, [x0], [y0], dt, t_max=t_max, memory=True)
    return float(T[0]), int(sw[0])


def _pursuer_pairs(st, pix):
    """The fused pursuers and their reference twins: law, hysteresis, hysteresis with the US layer, two noise levels."""
    out = []
    for s in (0.0, 2 * pix):
        out.append((NoisyImagePursuer(st, s, fps=10, seed=11), _RefNoisy(st, s, 10, 11)))
        out.append((HysteresisImagePursuer(NoisyImagePursuer(st, s, fps=10, seed=11), 8 * pix),
                    _RefHysteresis(_RefNoisy(st, s, 10, 11), 8 * pix)))
        out.append((HysteresisImagePursuer(NoisyImagePursuer(st, s, fps=10, seed=11), 8 * pix, us_layer=True),
                    _RefHysteresis(_RefNoisy(st, s, 10, 11), 8 * pix, us_layer=True)))
    return out


def test_fused_controls_equal_the_per_pursuer_law(strategies):
    st = strategies["hyperbolic"]
    pix = CAMS["hyperbolic"].image_radius_bound / 500
    rng = np.random.default_rng(9)
    x, y = _random(3000, seed=9, r_max=5)
    x, y = x[np.hypot(x, y) > 1.01], y[np.hypot(x, y) > 1.01]
    x = np.concatenate([x, rng.uniform(-0.02, 0.02, 500)])          # near the US: the bands matter
    y = np.concatenate([y, rng.uniform(1.5, 4.0, 500) * rng.choice([-1, 1], 500)])
    t = rng.uniform(0, 5, x.size)
    mem = np.where(rng.random((x.size, 1)) < 0.1, np.nan, rng.choice([-1.0, 1.0], (x.size, 2)) * st.surfaces.Vp)
    law = None
    for new, ref in _pursuer_pairs(st, pix):
        if hasattr(new, "memory_array"):
            new.memory_array = ref.memory_array = mem
        a, b = new.controls(x, y, t), ref.controls(x, y, t)
        assert np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1])
        if isinstance(new, HysteresisImagePursuer):                  # the band and the memory are exercised
            assert np.any(a[0] != law[0])
        else:
            law = a


def test_fixed_step_play_many_equals_one_game_at_a_time(strategies):
    st = strategies["hyperbolic"]
    pix = CAMS["hyperbolic"].image_radius_bound / 500
    gam = EvaderStrategy(P, P.Ve_max)
    X, Y = np.array([0.005, 2.0, -0.8]), np.array([1.75, 0.7, -1.3])    # near the US, near the TS, behind
    pairs = _pursuer_pairs(st, pix)
    dt, t_max = 0.025, 1.5
    T, cap, sw = fixed_step_play_many(P, [q for q, _ in pairs], gam, X, Y, dt, t_max=t_max, memory=True)
    assert T.shape == (len(pairs), X.size) and sw.sum() > 0
    for i, (_, ref) in enumerate(pairs):
        for j in range(X.size):
            Tr, swr = _ref_one_game(P, ref, gam, X[j], Y[j], dt, t_max)
            assert (math.isnan(Tr) and not cap[i, j]) or T[i, j] == Tr, (i, j, T[i, j], Tr)
            assert sw[i, j] == swr, (i, j, sw[i, j], swr)
    # a pursuer without law parameters is called on its own games; fixed_step_play is the one-pursuer case
    mixed = [PartitionStrategy(P, P.Ve_max), pairs[4][0]]
    Tm, cm, swm = fixed_step_play_many(P, mixed, gam, X, Y, dt, t_max=t_max, memory=True)
    for i, q in enumerate(mixed):
        T1, c1, sw1 = fixed_step_play(P, q, gam, X, Y, dt, t_max=t_max, memory=True)
        assert np.array_equal(Tm[i], T1, equal_nan=True) and np.array_equal(cm[i], c1) and np.array_equal(swm[i], sw1)
    assert np.array_equal(Tm[1], T[4], equal_nan=True)


def test_bounded_boundary_query_gives_the_exact_distances(strategies):
    from verify.paper.claims.image_strategy import _boundary_tree
    st = strategies["hyperbolic"]
    x, y = _random(4000, seed=10, r_max=7)
    pts = np.stack(CAMS["hyperbolic"].project_state(x, y), axis=1)
    tree = _boundary_tree(st)
    full, _ = tree.query(pts)
    bound = 0.05
    part, _ = tree.query(pts, distance_upper_bound=bound)
    found = np.isfinite(part)
    assert found.any() and not found.all()
    assert np.array_equal(part[found], full[found]) and np.all(full[~found] >= bound)


# ----- missed detections (occlusion), the closed-loop verdict, the corrected claim -------------------------------
def _starts(n=6, seed=3):
    rng = np.random.default_rng(seed)
    r0, a0 = rng.uniform(1.3, 3.0, n), rng.uniform(-math.pi, math.pi, n)
    return r0 * np.sin(a0), r0 * np.cos(a0)


def test_detection_schedule_rates_and_bursts():
    from verify.paper.image.occlusion import detection_schedule, seven_point_frame_probability
    rng = np.random.default_rng(0)
    assert detection_schedule(rng, 3, 50, 1.0).all() and not detection_schedule(rng, 3, 50, 0.0).any()
    ind = detection_schedule(rng, 200, 400, 0.7)
    bur = detection_schedule(rng, 200, 400, 0.7, mean_burst=5.0)
    assert abs(ind.mean() - 0.7) < 0.01 and abs(bur.mean() - 0.7) < 0.02

    def mean_run(a):                         # mean length of a run of misses
        runs = [len(r) for row in a for r in "".join("m" if not v else "h" for v in row).split("h") if r]
        return np.mean(runs)
    assert mean_run(ind) == pytest.approx(1 / 0.7, rel=0.05) and mean_run(bur) == pytest.approx(5.0, rel=0.1)
    assert seven_point_frame_probability(0.9) == pytest.approx(0.9 ** 7)
    with pytest.raises(ValueError):
        detection_schedule(rng, 1, 5, 0.1, mean_burst=2.0)   # no chain: 1 - p > p * mean_burst


def test_every_frame_detected_reproduces_the_no_miss_loop(strategies):
    st = strategies["hyperbolic"]
    pix = CAMS["hyperbolic"].image_radius_bound / 500
    gam = EvaderStrategy(P, P.Ve_max)
    X, Y = _starts()
    qs = [HysteresisImagePursuer(NoisyImagePursuer(st, 2 * pix, fps=10, seed=1), 8 * pix, us_layer=True),
          NoisyImagePursuer(st, 0.0, fps=10, seed=1)]
    T0, c0, s0 = fixed_step_play_many(P, qs, gam, X, Y, 0.025, t_max=12.0, memory=True)
    T1, c1, s1 = fixed_step_play_many(P, qs, gam, X, Y, 0.025, t_max=12.0, memory=True,
                                      detected=np.ones((X.size, 200), bool), fps=10.0)
    assert np.array_equal(T0, T1, equal_nan=True) and np.array_equal(c0, c1) and np.array_equal(s0, s1)


def _band_law(strategies):
    """Gamma_P(Ve_max), the starts, and the image law with 8 px bands (noise-free): the miss model's test bed."""
    pix = CAMS["hyperbolic"].image_radius_bound / 500
    q = HysteresisImagePursuer(NoisyImagePursuer(strategies["hyperbolic"], 0.0, fps=10, seed=1), 8 * pix, us_layer=True)
    return (EvaderStrategy(P, P.Ve_max), *_starts(), q)


def test_no_detection_with_hold_never_captures(strategies):
    """p -> 0: if the first frame misses there is nothing to hold, the pursuer stands still and the evader runs away."""
    gam, X, Y, q = _band_law(strategies)
    _, c, sw = fixed_step_play_many(P, [q], gam, X, Y, 0.025, t_max=10.0, memory=True,
                                    detected=np.zeros((X.size, 101), bool), fps=10.0)
    assert not c.any() and not sw.any()
    # one detected frame then nothing: the held action is kept (no switch afterwards)
    det = np.zeros((X.size, 101), bool)
    det[:, 0] = True
    _, _, sw = fixed_step_play_many(P, [q], gam, X, Y, 0.025, t_max=10.0, memory=True, detected=det, fps=10.0)
    assert np.all(sw <= 3)                    # only within the detected first frame (4 steps)


def test_misses_cost_capture_time_with_the_band_law(strategies):
    from verify.paper.image.occlusion import detection_schedule
    gam, X, Y, q = _band_law(strategies)
    det = detection_schedule(np.random.default_rng(5), X.size, 301, 0.7)
    T, c, _ = fixed_step_play_many(P, [q, q], gam, X, Y, 0.025, t_max=30.0, memory=True,
                                   detected=np.stack([np.ones_like(det), det]), fps=10.0)
    assert c.all() and np.all(T[1] >= T[0] - 0.05) and np.mean(T[1] - T[0]) > 0


def test_closed_loop_verdict_follows_the_evidence():
    from verify.paper.claims.image_strategy import closed_loop_verdict
    from verify.core import Status
    ok = [{"sigma_px": 0.0, "captured": 8, "games": 8}, {"sigma_px": 2.0, "captured": 8, "games": 8}]
    assert closed_loop_verdict(ok) is Status.VERIFIED
    lost = ok + [{"sigma_px": 8.0, "captured": 7, "games": 8}]
    assert closed_loop_verdict(lost) is Status.REFUTED
    no_base = [{"sigma_px": 0.0, "captured": 7, "games": 8}, {"sigma_px": 2.0, "captured": 8, "games": 8}]
    assert closed_loop_verdict(no_base) is Status.FAILED
    # per game: only games the noise-free run captures count
    per = [{"sigma_px": 0.0, "captured": 1, "games": 2, "captured_games": [True, False]},
           {"sigma_px": 2.0, "captured": 1, "games": 2, "captured_games": [True, False]}]
    assert closed_loop_verdict(per) is Status.VERIFIED
    per[1]["captured_games"] = [False, True]
    assert closed_loop_verdict(per) is Status.REFUTED
    per[0]["captured_games"] = [False, False]
    assert closed_loop_verdict(per) is Status.FAILED


def test_sliding_on_the_us_does_not_translate(strategies):
    """At a point beside the US both sides rotate in place (nu = 0): the Filippov motion cannot approach."""
    from verify.paper.claims.image_strategy import _sliding_motion
    st = strategies["hyperbolic"]
    m = _sliding_motion(st, EvaderStrategy(P, P.Ve_max), 0.003, 3.0)
    assert m["nu_both_sides"] == [0.0, 0.0] and m["drdt_with_nu_0"] > 0 and m["escapes"]
    m = _sliding_motion(st, EvaderStrategy(P, P.Ve_max), 0.003, 1.2)   # below y_c: Region I, straight on both sides
    assert not m["escapes"]


def test_corrected_robustness_claim_is_declared():
    from verify.paper.claims import catalogue  # noqa: F401
    from verify.core import REGISTRY, Status
    c = REGISTRY["image-robustness-corrected"]
    assert c.corrects == "image-robustness" and c.section.startswith("C ")
    assert c.check is not None and {"band-law-noise", "band-law-occlusion"} <= set(c.methods)
    assert REGISTRY["image-robustness"].expected is Status.REFUTED and not REGISTRY["image-robustness"].pending


def test_band_law_criterion_fails_without_the_band(strategies):
    """The corrected claim's loop can fail: with a zero band (the law as printed) a start that reaches the US is lost."""
    st = strategies["hyperbolic"]
    pix = CAMS["hyperbolic"].image_radius_bound / 500
    gam = EvaderStrategy(P, P.Ve_max)
    X, Y = np.array([0.4]), np.array([3.0])
    qs = [HysteresisImagePursuer(NoisyImagePursuer(st, 2 * pix, fps=10, seed=1), w * pix, us_layer=True) for w in (8.0, 0.0)]
    _, c, _ = fixed_step_play_many(P, qs, gam, X, Y, 0.025, t_max=15.0, memory=True)
    assert c[0].all() and not c[1].any()

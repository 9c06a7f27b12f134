"""One reference for every loop (issue 27, item 5): each closed-loop implementation a claim uses, against the exact simulator.

Inventory of the closed loops the claims use, and what compares each with the exact simulator
(:func:`verify.paper.game.play.simulate`) on the same players in a setting where both apply:

1. The exact event-driven simulator (:mod:`verify.paper.game.play.exact`, :mod:`~verify.paper.game.play.segment`: closed-form
   arcs between events, an adaptive Dormand-Prince step where the evader's feedback turns within a segment, the on-axis
   sliding path). The reference. Compared with the independent ``solve_ivp`` (DOP853) replay of
   :mod:`verify.paper.game.crosscheck` (``cross_check``) in the claims of Section 5 (theorem-1, proposition-2, ...) and in
   ``tests/paper/game/test_crosscheck.py``; the image law in it against the state law: theorem-3 ``closed-loop``.
2. The independent reference itself (``crosscheck.reference_play``, ``solve_ivp``): compared with the exact simulator by
   ``cross_check`` (the same games), as in 1.
3. The sampled-data mode with exact holds (``play_sampled``, ``play_sampled_matches``, ``integrator="exact"``: the arc and
   the evader's straight segment per hold): theorem-4 (``capture-open-side``, ``escape-viability``, ...), value-bounds,
   :mod:`verify.paper.game.bounds`. Its holds are compared with ``solve_ivp`` per hold (``crosscheck.reference_sampled``,
   ``cross_check_sampled`` in proposition-1's claim): the same sampled loop integrated twice, not the loop against the
   exact simulator. The limit ``dt -> 0`` against the exact simulator: here (a test,
   :func:`test_the_exact_hold_sampled_loop_converges_to_the_exact_simulator`); no claim method yet.
4. The FIXED-STEP loop of the image claims (:func:`verify.paper.image.strategy.fixed_step_play_many`: the sampled mode with
   one RK4 step per hold, ``integrator="rk4"``): image-robustness (the fixed-step rows of ``closed-loop-noise``,
   ``occlusion``) and image-robustness-corrected (``band-law-noise``, ``band-law-occlusion``). Before this module it was
   compared only with itself (many pursuers against one game at a time, every frame detected against no miss model) and
   with the exact-hold sampled mode (``test_the_sampled_mode_s_two_integrations``), never with the exact simulator.
   Now: the claims' method ``fixed-step-vs-exact`` (:func:`verify.paper.claims.image_strategy.fixed_step_vs_exact`), in the
   setting where both apply: the image law without noise (no memory, so the exact simulator can run it), every frame
   detected, Gamma_P(Ve_max), the starts the exact play captures without sliding on the US (where it slides, the sampled
   law chatters and loses the game: that is the claims' finding, not a fault of the loop). The zero-order hold of step
   ``dt`` delays each switch by less than ``dt``: the capture time is off by ``O(dt)``, and halving ``dt`` halves it.
   The tests below show the agreement, the order, and that a loop running a player at a wrong speed is caught.
   That comparison is dominated by the hold's ``O(dt)``, so a wrong RK4 stage (second order) stayed inside it: the
   claims' method ``rk4-vs-closed-form`` (:func:`verify.paper.claims.image_strategy.rk4_vs_closed_form`) checks the
   loop's integrator itself, one hold at the loop's step against the closed-form arcs of held controls, within
   RK4's exact ``dt^5`` bound for Eq. (1) there and at observed order 4.
5. The exact simulator's reading of a switching speed (Lemma 2's schedule): lemma-2's ``schedule-vs-closed-form``
   plays the witness's schedule against its closed-form integral (``tests/paper/game/test_cycle.py``).

Other integrations in the claims are not closed loops of the game: the characteristics (``solve_ivp`` of the
adjoint system, :mod:`verify.paper.game.characteristics`) and Lemma 2's return map (:mod:`verify.paper.game.cycle`, on
the exact simulator).
"""
from __future__ import annotations

import numpy as np
import pytest

import verify.paper.claims  # noqa: F401  (declares the catalogue)
import verify.paper.game.play.sampled as sampled_mode
import verify.paper.image.strategy as image_strategy
from verify.core import REGISTRY, Context, Status
from verify.core.rules import deviates, method_deviations
from verify.core.runner import run_one
from verify.paper.claims.image_strategy import FPS, fixed_step_vs_exact, mirror_camera
from verify.paper.game.play import Match, play_sampled, simulate, simulate_matches
from verify.paper.game.strategies import EvaderStrategy, PartitionStrategy
from verify.paper.image.strategy import REALISTIC_MIRRORS, ImageStrategy, NoisyImagePursuer, fixed_step_play_many
from verify.paper.params import DEFAULTS as P, GameParameters

#: starts the exact play of the noise-free image law against Gamma_P(Ve_max) captures without sliding on the US
STARTS = np.array([[0.02136547, -1.21863594], [0.13789434, -1.13961782], [-1.02951706, 0.4094256],
                   [0.76621535, -0.92015021], [-0.74421176, 0.91846241]])
DT = 1.0 / (4 * FPS)      # the claims' step


@pytest.fixture(scope="module")
def players():
    st = ImageStrategy(P, mirror_camera(**REALISTIC_MIRRORS["hyperbolic"]))
    return st, NoisyImagePursuer(st, 0.0, fps=FPS, seed=11), EvaderStrategy(P, P.Ve_max)


@pytest.fixture(scope="module")
def exact(players):
    _, q, gam = players
    ex = simulate_matches(P, [Match(q, gam, STARTS[:, 0], STARTS[:, 1])])[0]
    assert ex.captured.all() and np.all(ex.slide_time == 0)         # the setting where both loops apply
    return ex


def _errors(q, gam, ex, dt):
    T, c, _ = fixed_step_play_many(P, [q], gam, STARTS[:, 0], STARTS[:, 1], dt, t_max=6.0, memory=True)
    assert c.all()
    return np.abs(T[0] - ex.capture_time)


def test_the_fixed_step_loop_agrees_with_the_exact_simulator_at_order_one(players, exact):
    """Noise-free, every frame detected, the same players: the capture times agree to dt per segment of the exact play,
    and the error is O(dt): halving dt halves the mean error (measured 6.4e-3, 1.3e-3, 6.3e-4 at dt = 0.025, /2, /4)."""
    _, q, gam = players
    errs = {k: _errors(q, gam, exact, DT / 2 ** k) for k in range(3)}
    for k, e in errs.items():
        assert np.all(e <= DT / 2 ** k * exact.events), (k, e / (DT / 2 ** k))
    means = [float(np.mean(errs[k])) for k in range(3)]
    assert means[0] / means[1] >= 1.5 and means[1] / means[2] >= 1.5, means    # order about 1 per halving
    assert 1.0 <= np.log2(means[0] / means[2]) / 2 <= 2.0, means               # first order, not RK4's fourth
    # every frame detected (the occlusion runs' path) is the same loop
    T1, _, _ = fixed_step_play_many(P, [q], gam, STARTS[:, 0], STARTS[:, 1], DT, t_max=6.0, memory=True,
                                    detected=np.ones((len(STARTS), 61), bool), fps=FPS)
    assert np.array_equal(np.abs(T1[0] - exact.capture_time), errs[0])


def test_the_claim_method_agrees_and_reports_its_samples(players):
    st, _, gam = players
    r = fixed_step_vs_exact(Context(P, quick=True), st, gam)
    ev = r["evidence"]
    assert r["status"] is Status.VERIFIED and r["samples"] == ev["compared"] >= 3, r["detail"]
    assert ev["sliding_in_exact"] > 0 and ev["observed_order"] >= 0.5
    assert all(s["captured"] == ev["compared"] for s in ev["steps"])
    for cid in ("image-robustness", "image-robustness-corrected"):
        c = REGISTRY[cid]
        assert "fixed-step-vs-exact" in c.methods and "fixed-step-vs-exact" in c.sampled


def _slow_evader(monkeypatch, factor=0.9):
    """The fixed-step loop with the evader at ``factor`` of its speed (the exact simulator untouched)."""
    real = image_strategy.play_sampled_matches

    def wrong(params, matches, speed, *a, **kw):
        return real(params, matches, factor * speed, *a, **kw)
    monkeypatch.setattr(image_strategy, "play_sampled_matches", wrong)


def test_a_wrong_evader_speed_in_the_loop_is_caught(players, exact, monkeypatch):
    st, q, gam = players
    _slow_evader(monkeypatch)
    errs = [_errors(q, gam, exact, DT / 2 ** k) for k in range(3)]
    assert np.mean(errs[2]) > 0.5 * np.mean(errs[0])                           # converges to another game
    r = fixed_step_vs_exact(Context(P, quick=True), st, gam)
    assert r["status"] is Status.FAILED and "not the game" in r["detail"], r["detail"]   # the toolkit's loop: undecided


def test_wrong_wheel_speeds_in_the_loop_are_caught(players, monkeypatch):
    st, _, gam = players
    real = sampled_mode.wheel_motion
    monkeypatch.setattr(sampled_mode, "wheel_motion", lambda u1, u2, b: real(0.9 * u1, 0.9 * u2, b))
    r = fixed_step_vs_exact(Context(P, quick=True), st, gam)
    assert r["status"] is Status.FAILED, r["detail"]


def test_the_claim_deviates_with_a_wrong_loop(monkeypatch, tmp_path):
    """make verify sees it: image-robustness-corrected (its verdicts rest on the loop) with the evader at 0.9 of its speed."""
    _slow_evader(monkeypatch)
    rec = run_one("image-robustness-corrected", P, True, str(tmp_path))
    m = {x["name"]: x for x in rec["methods"]}["fixed-step-vs-exact"]
    assert m["status"] == "failed" and m["samples"] >= 3, m
    pinned = {n: str(st) for n, st in REGISTRY["image-robustness-corrected"].expected_methods_for("quick").items()}
    rec = {**rec, "expected_methods": pinned}          # as the runner records it
    assert rec["status"] == "failed" and deviates(rec)   # undecided: the verdicts rest on a loop that is not the game
    assert ("fixed-step-vs-exact", "failed", "verified") in method_deviations(rec)


def test_the_loop_step_is_rotation_limited():
    """Edge file p03 (b = 0.05 l): at the claims' 0.025 step a pursuer rotating in place turns 0.5 rad per step, the
    fixed-step loop chattered where the exact play captured, and fixed-step-vs-exact refuted image-robustness without
    an erratum (the run ended in error). The step is now rotation-limited; at the paper's parameters it is unchanged."""
    from verify.paper.claims.image_strategy import FPS, loop_step
    assert loop_step(P) == 1.0 / (4 * FPS) == 0.025
    assert loop_step(GameParameters(b=0.05)) == pytest.approx(0.005)


def test_the_exact_hold_sampled_loop_converges_to_the_exact_simulator():
    """Inventory item 3 (theorem-4, value-bounds): play_sampled with exact holds, Pi_P(Ve_max) against Gamma_P(Ve_max),
    on starts captured without sliding: O(dt) too (both players held; the evader's heading per hold)."""
    pi, gam = PartitionStrategy(P, P.Ve_max), EvaderStrategy(P, P.Ve_max)
    ex = simulate(P, pi, gam, STARTS[:, 0], STARTS[:, 1])
    assert ex.captured.all() and np.all(ex.slide_time == 0)
    errs = []
    for k in range(3):
        dt = DT / 2 ** k
        got = play_sampled(P, pi, gam, STARTS[:, 0], STARTS[:, 1], P.Ve_max, dt=dt, t_max=6.0)
        assert got.captured.all()
        errs.append(np.abs(got.capture_time - ex.capture_time))
        assert np.all(errs[-1] <= dt * ex.events), (k, errs[-1] / dt)
    assert np.mean(errs[0]) / np.mean(errs[2]) >= 2.0, [float(np.mean(e)) for e in errs]


# ----- the loop's integrator against the closed-form motion (rk4-vs-closed-form) ---------------------------------------

def _rk4_faulted(monkeypatch):
    """The fresh catalogue's fresh-rk4-third-stage-from-first applied to the real motion.py, as the loop's step."""
    import sys
    import types
    from pathlib import Path

    import verify.paper.game.play.motion as motion
    from verify.paper.fault_catalogue_fresh import FRESH_FAULTS
    fault = next(f for f in FRESH_FAULTS if f["id"] == "fresh-rk4-third-stage-from-first")
    src = Path(motion.__file__).read_text()
    assert src.count(fault["old"]) == 1
    mod = types.ModuleType("faulty_motion")
    monkeypatch.setitem(sys.modules, mod.__name__, mod)
    exec(compile(src.replace(fault["old"], fault["new"]), "faulty_motion.py", "exec"), mod.__dict__)
    monkeypatch.setattr(sampled_mode, "rk4_reduced_step", mod.rk4_reduced_step)
    return fault


def test_the_rk4_hold_is_fourth_order_and_within_its_exact_bound():
    from verify.paper.claims.image_strategy import RK4_MIN_ORDER, rk4_vs_closed_form
    for quick, n in ((True, 64), (False, 256)):
        r = rk4_vs_closed_form(Context(P, quick=quick))
        ev = r["evidence"]
        assert r["status"] is Status.VERIFIED and r["samples"] == n, r["detail"]
        assert ev["dt"] == DT and ev["max_error_over_bound"] <= 1.0, ev         # measured 0.983 / 0.978: the leading term
        assert abs(ev["observed_order_median"] - 4) < 0.05 and RK4_MIN_ORDER < 4, ev
        assert ev["order_holds"] >= 16, ev


def test_the_rk4_third_stage_fault_is_caught(monkeypatch):
    """fresh-rk4-third-stage-from-first: the third stage from k1 makes the step second order (k3 = k2 for this motion):
    the one-step error is 5 orders over its bound and the observed order 2; fixed-step-vs-exact, dominated by the
    zero-order hold's O(dt), did not see it."""
    from verify.paper.claims.image_strategy import rk4_vs_closed_form
    fault = _rk4_faulted(monkeypatch)
    r = rk4_vs_closed_form(Context(P, quick=True))
    ev = r["evidence"]
    assert r["status"] is Status.FAILED and "over the bound" in r["detail"], r["detail"]
    assert ev["max_error_over_bound"] > 1e3 and abs(ev["observed_order_median"] - 2) < 0.1, ev
    assert "survives" not in fault


def test_an_euler_step_in_the_loop_is_caught(monkeypatch):
    """A broken step (one Euler stage instead of four): first order."""
    from verify.paper.claims.image_strategy import rk4_vs_closed_form

    def euler_like(rhs, x, y, nu, om, t, dt):
        k1 = rhs(x, y, nu, om, t)
        return x + dt * k1[0], y + dt * k1[1]
    monkeypatch.setattr(sampled_mode, "rk4_reduced_step", euler_like)
    r = rk4_vs_closed_form(Context(P, quick=True))
    assert r["status"] is Status.FAILED and r["evidence"]["observed_order_median"] < 1.5, r["detail"]

"""``make bench``: measure each fast path against a plain baseline in the same run -> ``reports/bench.json``.

Each entry is ``{name, value, unit, baseline, ratio}``: ``value`` is the fast path's
figure, ``baseline`` the plain implementation's on the same work, ``ratio`` how many
times faster the fast path is. Timing assertions belong here, never in the tests.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Callable

import numpy as np

from verify.core.io import ROOT, environment, write_json_atomic
from verify.core.timing import measure

# lazy imports: each benchmark imports what it measures inside its own function, so that ``--only WORD`` loads only
# the subjects it runs (CasADi, JAX and the Arb prover among them).

__all__ = ["Benchmark", "measure", "BENCHMARKS", "main"]


@dataclass(frozen=True)
class Benchmark:
    """One measured comparison; ``ratio`` is how many times better the fast path is (rates: fast/baseline, times: baseline/fast)."""

    name: str
    value: float
    unit: str
    baseline: float
    ratio: float
    detail: str = ""


def bench_transition_surface() -> Benchmark:
    """Eq. (9) on many angles: lambdified NumPy against per-point exact SymPy evaluation."""
    import sympy as sp
    from derivations.paths import transition_surface
    from derivations.symbols import b, l, rho_v, s
    from verify.paper.params import DEFAULTS
    p = DEFAULTS
    T = transition_surface()
    num = {l: p.l, b: p.b, rho_v: p.rho_v}
    ex, ey = T.x.subs(num), T.y.subs(num)
    fx, fy = sp.lambdify(s, ex, "numpy"), sp.lambdify(s, ey, "numpy")
    ss = np.linspace(p.s_c, p.S, 100_000)
    t_fast = measure(lambda: (fx(ss), fy(ss)))
    few = ss[:: len(ss) // 50][:50]
    t_slow = measure(lambda: [(float(ex.subs(s, v)), float(ey.subs(s, v))) for v in few], min_seconds=0.5, repeat=1)
    fast_rate, slow_rate = len(ss) / t_fast, len(few) / t_slow
    # the two must agree, or the comparison means nothing
    err = max(abs(fx(v) - float(ex.subs(s, v))) + abs(fy(v) - float(ey.subs(s, v))) for v in few[:10])
    return Benchmark("transition_surface_points", fast_rate, "points/s", slow_rate, fast_rate / slow_rate,
                     f"lambdified NumPy vs SymPy subs per point; max disagreement {err:.1e}")


def bench_classifier() -> Benchmark:
    """The partition classifier (vectorized exact inversion) against the per-state root-solve baseline, one core."""
    from verify.paper.game import Partition
    from verify.paper.params import DEFAULTS
    P = Partition.from_params(DEFAULTS)
    rng = np.random.default_rng(0)
    x, y = rng.uniform(-4, 4, (2, 2_000_000))
    P.classify(x[:100], y[:100])
    t_fast = measure(lambda: P.classify(x, y), min_seconds=0.5)
    xs, ys = x[:2000], y[:2000]
    t_slow = measure(lambda: [P.classify_baseline(a, b) for a, b in zip(xs, ys)], min_seconds=0.5, repeat=1)
    fast_rate, slow_rate = len(x) / t_fast, len(xs) / t_slow
    fast = P.classify(xs, ys)
    base = np.array([P.classify_baseline(a, b) for a, b in zip(xs, ys)])
    agree = int(np.sum(fast.region == base))
    return Benchmark("partition_classifier", fast_rate, "states/s", slow_rate, fast_rate / slow_rate,
                     f"float64, one core, 2e6 uniform states in [-4, 4]^2; agrees with the baseline on {agree}/{len(xs)}")


def bench_value_field() -> Benchmark:
    """``V`` and the evader direction on a 401 x 401 grid (vectorized inversion) against per-state calls."""
    from verify.paper.game import Synthesis
    from verify.paper.params import DEFAULTS
    Sy = Synthesis.from_params(DEFAULTS)
    Sy.value(0.5, 2.0)  # builds the characteristic tables (cached)
    g = np.linspace(-4, 4, 401)
    X, Y = np.meshgrid(g, g)
    t_fast = measure(lambda: Sy.value(X, Y).evader_direction, min_seconds=0.1, repeat=1)
    pts = np.stack([X.ravel()[::997], Y.ravel()[::997]], axis=1)[:100]
    t_slow = measure(lambda: [Sy.value(a, b) for a, b in pts], min_seconds=0.2, repeat=1)
    grid_seconds = t_fast
    baseline_seconds = t_slow / len(pts) * X.size
    return Benchmark("value_and_direction_401x401", grid_seconds, "s", baseline_seconds, baseline_seconds / grid_seconds,
                     "target < 1 s (issue 3); baseline = one call per state, extrapolated from 100 states")


def bench_ocp() -> list[Benchmark]:
    """CasADi solves: median wall time of one structured and one general solve, and batch throughput on two cores vs one."""
    from verify.paper.ocp import general_min_time, solve_batch, structured_min_time
    from verify.paper.params import DEFAULTS
    rng = np.random.default_rng(1)
    pts = [(float(a), float(c)) for a, c in rng.uniform(-3, 3, (12, 2)) if math.hypot(a, c) > 1.2][:8]
    structured_min_time(DEFAULTS, 2.0, 2.0, 0.5, 0.6)
    general_min_time(DEFAULTS, 2.0, 2.0, 0.5, 0.6, N=60)
    ts, tg = [], []
    for a, c in pts:
        t0 = time.perf_counter()
        structured_min_time(DEFAULTS, a, c, 0.5, 0.6)
        ts.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        general_min_time(DEFAULTS, a, c, 0.5, 0.6, N=60, guesses=2)
        tg.append(time.perf_counter() - t0)
    med_s, med_g = float(np.median(ts)), float(np.median(tg))
    batch = pts * 2
    t0 = time.perf_counter()
    solve_batch(DEFAULTS, batch, 0.6, jobs=1, general=False)
    one = time.perf_counter() - t0
    t0 = time.perf_counter()
    solve_batch(DEFAULTS, batch, 0.6, jobs=2, general=False)
    two = time.perf_counter() - t0
    return [Benchmark("ocp_structured_solve_median", med_s, "s", med_g, med_g / med_s,
                      "baseline = the general multiple-shooting solve (N = 60) on the same states; ratio general/structured"),
            Benchmark("ocp_batch_states_per_second", len(batch) / two, "states/s", len(batch) / one, one / two,
                      "evader optimum per state (outer maximization of the structured OCP); two cores vs one")]


def bench_ocp_warm_start() -> Benchmark:
    """The OCP batch on 40 states with warm starts (neighbour chains) against independent cold solves, two workers.

    Also times the general solves alone (the part warm starts act on), one core, and reports how far
    the warm and cold answers differ: capture times and first actions.
    """
    from verify.paper.ocp import _neighbour_order, general_min_time, solve_batch
    from verify.paper.params import DEFAULTS
    p = DEFAULTS
    rng = np.random.default_rng(7)
    pts = [(float(a), float(c)) for a, c in rng.uniform(-3, 3, (80, 2)) if math.hypot(a, c) > 1.1 * p.l][:40]
    general_min_time(p, 2.0, 2.0, 0.5, p.Ve_max, N=60)
    t0 = time.perf_counter()
    cold = solve_batch(p, pts, p.Ve_max, jobs=2, warm_start=False)
    t_cold = time.perf_counter() - t0
    t0 = time.perf_counter()
    warm = solve_batch(p, pts, p.Ve_max, jobs=2, warm_start=True)
    t_warm = time.perf_counter() - t0
    both = [(c, w) for c, w in zip(cold, warm) if c.get("general_converged") and w.get("general_converged")]
    dT = max((abs(w["general_T"] - c["general_T"]) for c, w in both), default=math.nan)
    lower = sum(w["general_T"] < c["general_T"] - 1e-7 for c, w in both)
    acts = sum(c["general_action"] != w["general_action"] for c, w in both)
    solves = {}
    for on in (False, True):   # the general solves alone, in the same neighbour order, against the same evader lines
        prev, t0 = None, time.perf_counter()
        for i in _neighbour_order(pts):
            g = general_min_time(p, *pts[i], cold[i]["alpha"], p.Ve_max, N=60, warm=prev if on else None)
            prev = g if g.converged else prev
        solves[on] = time.perf_counter() - t0
    return Benchmark("ocp_warm_start_batch_seconds", t_warm, "s", t_cold, t_cold / t_warm,
                     f"{len(pts)} states, default parameters, jobs = 2; general solves alone {solves[True]:.1f} s warm vs "
                     f"{solves[False]:.1f} s cold (x{solves[False] / solves[True]:.1f}, one core); max |T_warm - T_cold| "
                     f"{dT:.1e} over {len(both)} converged pairs, {lower} lower with the warm start, {acts} first-action "
                     "disagreements (the evader's optimum, identical in both, dominates the batch)")


def bench_simulator() -> list[Benchmark]:
    """Closed-loop games (Pi_P(Ve) vs Gamma_P(Ve), random starts): batch on two cores vs one, and vs solve_ivp."""
    from verify.paper.game.partition import Partition
    from verify.paper.game.crosscheck import simulate_reference
    from verify.paper.game.play import simulate, simulate_batch
    from verify.paper.game.strategies import EvaderStrategy, PartitionStrategy
    from verify.paper.params import DEFAULTS as p
    pi, gam = PartitionStrategy(p, p.Ve), EvaderStrategy(p, p.Ve)
    rng = np.random.default_rng(5)
    r, ph = rng.uniform(1.05, 4.0, 20000) * p.l, rng.uniform(-math.pi, math.pi, 20000)
    X, Y = r * np.sin(ph), r * np.cos(ph)
    t0 = time.perf_counter()
    one = simulate(p, pi, gam, X, Y)
    t1 = time.perf_counter() - t0
    t0 = time.perf_counter()
    two = simulate_batch(p, pi, gam, X, Y, jobs=2)
    t2 = time.perf_counter() - t0
    same = float(np.nanmax(np.abs(one.capture_time - two.capture_time)))
    c = Partition.from_params(p, p.Ve).classify(X, Y)
    m = c.region == 1
    err_I = float(np.max(np.abs(one.capture_time[m] - c.tau_straight[m])))
    k = 4
    t0 = time.perf_counter()
    ref = np.array([simulate_reference(p, pi, gam, X[i], Y[i]) for i in range(k)])
    t_ref = (time.perf_counter() - t0) / k
    err_ref = float(np.nanmax(np.abs(ref - one.capture_time[:k])))
    return [Benchmark("simulator_games_per_s_2_cores", X.size / t2, "games/s", X.size / t1, t1 / t2,
                      f"{X.size} games; one core {X.size / t1:.0f}/s; same results to {same:.1g}; "
                      f"Region I capture times vs the closed form: max error {err_I:.2g} ({int(m.sum())} games)"),
            Benchmark("simulator_vs_solve_ivp", t_ref / (t1 / X.size), "x faster per game", t_ref, t_ref / (t1 / X.size),
                      f"solve_ivp DOP853 rtol 1e-12 with events: {t_ref * 1e3:.0f} ms/game; exact simulator "
                      f"{t1 / X.size * 1e6:.0f} us/game in batch; max capture-time difference {err_ref:.2g} on {k} games")]


def bench_lemma3_certificate() -> Benchmark:
    """The Lemma 3 Arb certificate (full derivative, hyperbolic box, r in [0, 1/2]) against plain interval bisection.

    The fast path uses the gradient enclosure (monotonicity and the mean-value form) and splits
    the most influential coordinate; the baseline evaluates the same function on the same box
    by natural interval extension only, bisecting the widest coordinate. Both must prove it.
    """
    from verify.paper.certify import lemma3_functions, mirror_domain
    from verify.prover import prove_positive
    f = lemma3_functions()["full"]
    hyp = mirror_domain()["hyperbolic"]
    box = {"r": ("0", "1/2"), "xi": hyp["xi"], "psi": hyp["psi"], "z0": hyp["z0"]}
    fast = prove_positive(f, box)
    base = prove_positive(f, box, derivative=False, monotone=False, split="width")
    if fast.verdict is not True or base.verdict is not True:
        raise RuntimeError(f"a certificate failed: fast {fast.verdict}, baseline {base.verdict}")
    return Benchmark("lemma3_arb_certificate", fast.seconds, "s", base.seconds, base.seconds / fast.seconds,
                     f"dg/dr > 0 on r in [0, 1/2], hyperbolic box {hyp}: {fast.boxes} boxes (depth {fast.max_depth}) with "
                     f"derivative refinement vs {base.boxes} boxes (depth {base.max_depth}) plain interval bisection")


def bench_observation_6_2_certificate() -> Benchmark:
    """Observation 6.2 (2d), F < 0 on [0, phi_TS] x [0, l] at the defaults: Arb branch-and-bound against plain bisection.

    The fast path uses the gradient enclosure (monotonicity and the mean-value form); the baseline the
    natural interval extension of the same quartic, bisecting the widest coordinate. Both must prove it.
    """
    from verify.paper.certify import observation_6_2_certificate
    from verify.paper.params import DEFAULTS as p
    fast = observation_6_2_certificate(p)
    base = observation_6_2_certificate(p, derivative=False)
    if not (fast["proven"] and base["proven"]):
        raise RuntimeError(f"a certificate failed: fast {fast['proven']}, baseline {base['proven']}")
    f, b = fast["certificate"], base["certificate"]
    return Benchmark("observation_6_2_arb_certificate", f["seconds"], "s", b["seconds"], b["seconds"] / f["seconds"],
                     f"-F > 0 on phi in [0, {fast['phi_hi']}], r in [0, l]: {f['boxes']} boxes with derivative refinement vs "
                     f"{b['boxes']} boxes plain interval bisection")


def bench_image_decisions() -> Benchmark:
    """Theorem 3's image law (vectorized, table of g(r_TS) with exact fallback) against the state classifier, same states."""
    from verify.paper.game.partition import Partition
    from verify.paper.image.strategy import REALISTIC_MIRRORS, ImageStrategy, mirror_camera
    from verify.paper.params import DEFAULTS as p
    cam = mirror_camera(**REALISTIC_MIRRORS["hyperbolic"])
    st = ImageStrategy(p, cam)
    part = Partition.from_params(p)
    rng = np.random.default_rng(9)
    n = 200_000
    r, ph = 4 * p.y_c * np.sqrt(rng.random(n)), rng.uniform(-math.pi, math.pi, n)
    X, Y = r * np.sin(ph), r * np.cos(ph)
    xb, yb = cam.project_state(X, Y)
    t_img = measure(lambda: st.decide(xb, yb))
    t_state = measure(lambda: part.classify(X, Y))
    t_rec = measure(lambda: st.reconstruct_and_classify(xb, yb))
    same = int(np.sum(st.decide(xb, yb).u1 == part.classify(X, Y).u1))
    return Benchmark("image_decisions", n / t_img, "decisions/s", n / t_state, t_state / t_img,
                     f"{n} states, hyperbolic camera; state classifier {n / t_state:.3g}/s (the baseline), reconstruction "
                     f"(invert g) then classify {n / t_rec:.3g}/s; {same} identical u1 (nan inside the disc excluded); "
                     "ratio < 1 means the image law is slower than classifying the state directly")


BENCHMARKS: list[Callable[[], Benchmark]] = [bench_transition_surface, bench_classifier, bench_value_field, bench_ocp,
                                             bench_ocp_warm_start, bench_simulator, bench_lemma3_certificate,
                                             bench_observation_6_2_certificate, bench_image_decisions]


def bench_hji() -> list[Benchmark]:
    """The level-set solve per grid (quick sequence, no cache) against the synthesis's ``V`` on the same nodes, its
    cost growth per halving of ``h``, and the observed order in Region I (closed form known)."""
    from verify.paper.game import Synthesis, hji
    from verify.paper.params import DEFAULTS
    specs = hji.grid_sequence(DEFAULTS, DEFAULTS.Ve_max, "quick")
    fields = hji.solve_fields(specs, progress=False, cache=False)
    Sy = Synthesis.from_params(DEFAULTS)
    Sy.value(0.5, 2.0)  # builds the characteristic tables (cached) outside the timing
    out = []
    for f in fields:
        X, Y = np.meshgrid(f.x, f.y, indexing="ij")
        t_syn = measure(lambda: Sy.value(X, Y), min_seconds=0.1, repeat=1)
        out.append(Benchmark(f"hji_solve_h{f.spec.h:g}", f.seconds, "s", t_syn, t_syn / f.seconds,
                             f"{f.spec.shape[0]}x{f.spec.shape[1]} quarter-plane nodes, horizon {f.spec.horizon:.3g}; "
                             f"baseline = the synthesis's V on the same nodes (ratio < 1: the PDE is the slower path)"))
    growth = [fields[k + 1].seconds / fields[k].seconds for k in range(2)]
    x, y = np.zeros(5), np.linspace(1.1, 1.6, 5)
    E = hji.extrapolate(fields, x, y)
    out.append(Benchmark("hji_cost_growth_per_halving", float(np.mean(growth)), "x", 8.0, 8.0 / float(np.mean(growth)),
                         f"measured {['%.2f' % g for g in growth]}; baseline = 8 (nodes x4, CFL steps x2); observed order on "
                         f"the axis in Region I: {np.round(E.order, 2).tolist()}"))
    return out


def bench_hji_flux() -> list[Benchmark]:
    """The reference flux (Godunov's in ``x``) against the library's Lax-Friedrichs step on the default sequence at
    ``Ve_max`` (no cache): the solve time, and the error on the y-axis beyond ``y_c`` against ``U`` (proven upper
    bound, which the HJI converges to: ``value-solution``), finest grid and extrapolated value."""
    from verify.paper.game import SingularSurfaces, hji
    from verify.paper.game.corrected import CorrectedSynthesis
    from verify.paper.params import DEFAULTS
    p = DEFAULTS
    runs = {s: hji.solve_fields(hji.grid_sequence(p, p.Ve_max, "default", scheme=s), progress=False, cache=False)
            for s in ("godunov", "lax-friedrichs")}
    y_c = SingularSurfaces.from_params(p, p.Ve_max).y_c
    y = np.linspace(1.1, 1.8, 15) * y_c
    x = np.zeros_like(y)
    U = CorrectedSynthesis.from_params(p, speed=p.Ve_max).value(x, y).V
    err = {}
    for s, fields in runs.items():
        E = hji.extrapolate(fields, x, y)
        err[s] = (float(np.max(np.abs(fields[-1].value(x, y) - U) / U)), float(np.median(E.error / U)))
    t = {s: sum(f.seconds for f in fields) for s, fields in runs.items()}
    g, lf = err["godunov"], err["lax-friedrichs"]
    return [Benchmark("hji_godunov_flux_solve", t["godunov"], "s", t["lax-friedrichs"], t["lax-friedrichs"] / t["godunov"],
                      "the three default grids at Ve_max; baseline = hj_reachability's own Lax-Friedrichs step"),
            Benchmark("hji_godunov_flux_axis_error", g[0], "rel", lf[0], lf[0] / g[0],
                      f"largest |T - U|/U on the y-axis at 1.1-1.8 y_c, finest default grid (h = 0.025 l); median "
                      f"error bar / U: {g[1]:.2g} (Godunov) against {lf[1]:.2g} (Lax-Friedrichs)")]


BENCHMARKS.append(bench_hji)
BENCHMARKS.append(bench_hji_flux)


def bench_ts_guarantee() -> list[Benchmark]:
    """The rotate-to-TS pursuer's guarantee (issue 29), both fast paths against plain baselines, paper parameters at
    ``Ve_max``:

    * floats, at 12 Region II states: :func:`~verify.paper.game.tracking.rotate_to_ts_upper_bound` (candidate chords,
      golden sections, bisection) against a dense scan (3001 turn lengths by 6001 points of the entry curve), with
      each one's largest distance from ``V*`` (which equals the guarantee there);
    * Arb, at ``(0.5, 1.05)``: :func:`~verify.paper.certify.tracking.rotate_to_ts_bound_ball` with the mean-value form
      on the first-entry branch against the same branch and bound without it (it spends its budget of 4000
      intervals), the bound's excess over ``V*`` in the note."""
    from verify.paper.certify.tracking import rotate_to_ts_bound_ball
    from verify.paper.game.corrected import CorrectedSynthesis
    from verify.paper.game.tracking import entry_curve, rotate_to_ts_upper_bound, rotation_turn_bound
    from verify.paper.params import DEFAULTS
    p, V = DEFAULTS, DEFAULTS.Ve_max
    C = CorrectedSynthesis.from_params(p, V)
    g = np.linspace(0.05, 1.6, 32)
    X, Y = (a.ravel() for a in np.meshgrid(g, g))
    two = np.flatnonzero(C.value(X, Y).family == 3)
    pick = two[np.linspace(0, two.size - 1, 12).astype(int)]
    x, y = X[pick], Y[pick]
    Vs = C.value(x, y).V
    t0 = time.perf_counter()
    fast = rotate_to_ts_upper_bound(p, V, x, y)
    t_fast = time.perf_counter() - t0
    curve = entry_curve(p, V)
    cx, cy, cT = curve.point(np.linspace(0.0, 2.0, 6001))
    t0 = time.perf_counter()
    dense = []
    for xi, yi in zip(x, y):
        r, phi, S = (float(np.ravel(v)[0]) for v in rotation_turn_bound(p, V, xi, yi))
        s = np.linspace(0.0, S, 3001)[:, None]
        zx, zy = r * np.sin(phi - p.Vp_max / p.b * s), r * np.cos(phi - p.Vp_max / p.b * s)
        inside = np.hypot(cx[None, :] - zx, cy[None, :] - zy) <= V * s
        first = np.where(inside.any(axis=1), cT[np.argmax(inside, axis=1)], -np.inf)
        dense.append(float(np.max(s[:, 0] + first)))
    t_dense = time.perf_counter() - t0
    e_fast, e_dense = float(np.max(np.abs(fast - Vs) / Vs)), float(np.max(np.abs(np.array(dense) - Vs) / Vs))
    t0 = time.perf_counter()
    mv = rotate_to_ts_bound_ball(p, V, 0.5, 1.05)
    t_mv = time.perf_counter() - t0
    t0 = time.perf_counter()
    plain = rotate_to_ts_bound_ball(p, V, 0.5, 1.05, mean_value=False)
    t_plain = time.perf_counter() - t0
    v0 = float(C.value(np.array([0.5]), np.array([1.05])).V[0])
    return [Benchmark("ts_guarantee_float", t_fast, "s", t_dense, t_dense / t_fast,
                      f"12 Region II states; largest |bound - V*| / V*: {e_fast:.1e} (fast) against {e_dense:.1e} "
                      "(dense scan)"),
            Benchmark("ts_guarantee_arb", t_mv, "s", t_plain, t_plain / t_mv,
                      f"(0.5, 1.05), tol 1e-7: {mv['intervals']} intervals, bound - V* = "
                      f"{mv['bound_float'] - v0:.1e} (mean-value form) against {plain['intervals']} intervals"
                      f"{' (budget spent)' if plain['budget_exhausted'] else ''}, {plain['bound_float'] - v0:.1e}")]


BENCHMARKS.append(bench_ts_guarantee)


def bench_reply_bound() -> Benchmark:
    """The reply-bound certificate at universal-surface's witness: Arb branch-and-bound against plain bisection.

    Paper parameters, the evader at ``(0, 2.5)`` on the OCP's line (17.1 deg off the axis, rounded to an exact
    one): every pursuer control captures after ``T_lb = L - SLACK (1 + L)``, ``L`` the OCP's bound (what
    ``line-beats-radial-certificate`` proves there). The fast path uses the gradient enclosure (monotonicity and
    the mean-value form) and splits the most influential coordinate; the baseline the same potential bound by
    its natural interval extension only, bisecting the widest coordinate. Both must prove it.
    """
    from flint import fmpq
    from verify.paper.certify.reply import exact_direction, line_capture_lower_bound
    from verify.paper.certify.reply_methods import SLACK, dyadic_floor
    from verify.paper.params import DEFAULTS as p
    alpha, L = math.radians(-17.111532598378197), 3.8462293077678766   # universal-surface's OCP line and bound
    t_max = dyadic_floor(L - float(SLACK) * (1 + L), 40)
    kw = dict(params_exact=p.exact(), E0=(0, fmpq(5, 2)), direction=exact_direction(alpha), speed=p.exact()["Ve_max"],
              t_max=t_max, max_boxes=400_000)
    fast = line_capture_lower_bound(**kw)
    base = line_capture_lower_bound(**kw, derivative=False, monotone=False, split="width")
    if fast.verdict != "proven" or base.verdict != "proven":
        raise RuntimeError(f"a certificate failed: fast {fast.verdict}, baseline {base.verdict}")
    return Benchmark("reply_bound_arb_certificate", fast.seconds, "s", base.seconds, base.seconds / fast.seconds,
                     f"G > 0 on t in [0, {float(t_max):.10g}] x w in [0, 63/10] at (0, 2.5), the OCP's line: {fast.boxes} "
                     f"boxes with derivative refinement vs {base.boxes} boxes plain interval bisection")


BENCHMARKS.append(bench_reply_bound)


def bench_ts_segment_box() -> Benchmark:
    """The TS-segment certificate over a +-2% box of (rho_v, rho_d) around the defaults: refined against plain bisection.

    The statement of lemma-4's ``ts-segment-parameter-box`` (four sub-proofs over ``(u, t, rho_v, rho_d)``). The
    baseline runs the same sub-proofs by natural interval extension only, bisecting the widest coordinate, with the
    same budget per sub-proof; it must prove the statement too (or the comparison is reported as not made).
    """
    from verify.paper.certify.lemma10 import ts_segment_box_certificate
    from verify.paper.params import DEFAULTS as p
    rv, rd = p.rho_v, p.rho_d
    box = dict(rho_v=(rv * 0.98, rv * 1.02), rho_d=(rd * 0.98, rd * 1.02))
    ts_segment_box_certificate(**box, max_boxes=1)          # warm-up: the SymPy setup is compiled once per process
    fast = ts_segment_box_certificate(**box, max_boxes=200_000)
    base = ts_segment_box_certificate(**box, max_boxes=200_000, refine=False)
    if not (fast["proven"] and base["proven"]):
        raise RuntimeError(f"a certificate failed: fast {fast['proven']} ({fast['reason']}), baseline {base['proven']} "
                           f"({base['reason']})")
    return Benchmark("ts_segment_box_certificate", fast["seconds"], "s", base["seconds"], base["seconds"] / fast["seconds"],
                     f"F(t X(s)) < 0 over (rho_v, rho_d) in {fast['box']['rho_v']} x {fast['box']['rho_d']}: "
                     f"{fast['boxes']} boxes with derivative refinement vs {base['boxes']} boxes plain interval bisection")


BENCHMARKS.append(bench_ts_segment_box)


def bench_ocp_expand() -> Benchmark:
    """A general multiple-shooting solve (N = 40) on the expanded SX graph against the MX graph as built."""
    from verify.paper.ocp import best_straight_line, general_min_time
    from verify.paper.params import DEFAULTS as p
    states = [(1.2, 2.0), (2.0, 1.0), (0.5, 2.5), (2.5, 2.5), (1.8, 0.4), (0.2, 1.8)]
    lines = [best_straight_line(p, x, y, p.Ve_max)[1] for x, y in states]
    times, values = {}, {}
    for expand in (True, False):
        general_min_time(p, 2.0, 2.0, 0.5, p.Ve_max, N=40, expand=expand)   # builds the solver outside the timing
        t0 = time.perf_counter()
        values[expand] = [general_min_time(p, x, y, a, p.Ve_max, N=40, expand=expand).T for (x, y), a in zip(states, lines)]
        times[expand] = (time.perf_counter() - t0) / len(states)
    dT = max(abs(a - c) for a, c in zip(values[True], values[False]))
    return Benchmark("ocp_general_solve_expanded", times[True], "s", times[False], times[False] / times[True],
                     f"{len(states)} states against the evader's best line, default parameters, one core; the same "
                     f"optima to {dT:.1e} (IPOPT tol 1e-10)")


def bench_outer_scan() -> Benchmark:
    """The evader's best straight line: the solver-free closed-form scan against IPOPT's outer maximization."""
    from verify.paper.ocp import best_straight_line, evader_optimum
    from verify.paper.params import DEFAULTS as p
    states = [(1.2, 2.0), (2.0, 1.0), (0.5, 2.5), (2.5, 0.6)]
    t0 = time.perf_counter()
    scan = [best_straight_line(p, x, y, p.Ve_max)[0] for x, y in states]
    t_scan = (time.perf_counter() - t0) / len(states)
    t0 = time.perf_counter()
    opt = [evader_optimum(p, x, y, p.Ve_max).value for x, y in states]
    t_opt = (time.perf_counter() - t0) / len(states)
    d = max(c - a for a, c in zip(scan, opt))
    return Benchmark("ocp_outer_scan_seconds_per_state", t_scan, "s", t_opt, t_opt / t_scan,
                     f"{len(states)} states at Ve_max; largest IPOPT-minus-scan value {d:+.1e} (partition-ocp takes the "
                     "smaller of the scan and an IPOPT reply to its line, and confirms the scan with IPOPT on a sample)")


def bench_batched_matches() -> list[Benchmark]:
    """Several pursuer/evader groups in one lockstep batch against one call per group: the exact simulator
    (Gamma_P and two straight lines, as in ``theorem-4``) and the sampled loop (as in ``value-bounds``)."""
    from verify.paper.game.play import (Match, play_sampled, play_sampled_matches, reduced_evader, simulate,
                                        simulate_matches, straight_evader)
    from verify.paper.game.sampling import polar_grid
    from verify.paper.game.strategies import BandedPartitionStrategy, ConstantSpeed, EvaderStrategy, PartitionStrategy, StraightLineEvader
    from verify.paper.params import GameParameters
    q = GameParameters(l=1.0, b=0.4, Vp_max=1.0, Ve_max=0.3, Ve=0.15, q1=(2.0, 2.0))
    X, Y = polar_grid(q.l, 8, 18, r_max=4.0)
    pi = PartitionStrategy(q, q.Ve_max)
    matches = [Match(pi, EvaderStrategy(q, q.Ve_max), X, Y, t_max=200.0, max_events=1000)] + [
        Match(pi, StraightLineEvader(math.radians(a), ConstantSpeed(q.Ve_max)), X, Y, t_max=100.0, max_events=300)
        for a in (0.0, 90.0)]
    simulate_matches(q, matches[:1])
    t0 = time.perf_counter()
    alone = [simulate(q, m.pursuer, m.evader, m.x0, m.y0, t_max=m.t_max, max_events=m.max_events) for m in matches]
    t_alone = time.perf_counter() - t0
    t0 = time.perf_counter()
    together = simulate_matches(q, matches)
    t_batch = time.perf_counter() - t0
    same = all(np.array_equal(a.capture_time, b.capture_time, equal_nan=True) for a, b in zip(alone, together))
    from verify.paper.params import DEFAULTS as p
    rng = np.random.default_rng(3)
    xs, ys = rng.uniform(-2.5, 2.5, 12), rng.uniform(0.5, 3.0, 12)
    pursuers = [PartitionStrategy(p, p.Ve_max).controls, BandedPartitionStrategy(p, p.Ve_max, band=0.05).controls]
    evaders = [reduced_evader(EvaderStrategy(p, p.Ve_max).direction), straight_evader(np.linspace(0, 6, 12))]
    pairs = [(pu, ev) for pu in pursuers for ev in evaders]
    t0 = time.perf_counter()
    sep = [play_sampled(p, pu, ev, xs, ys, p.Ve_max, dt=0.02, t_max=15.0) for pu, ev in pairs]
    t_sep = time.perf_counter() - t0
    t0 = time.perf_counter()
    one = play_sampled_matches(p, [Match(pu, ev, xs, ys) for pu, ev in pairs], p.Ve_max, dt=0.02, t_max=15.0)
    t_one = time.perf_counter() - t0
    same_s = all(np.array_equal(a.capture_time, b.capture_time) for a, b in zip(sep, one))
    return [Benchmark("simulate_matches_seconds", t_batch, "s", t_alone, t_alone / t_batch,
                      f"{len(matches)} groups of {X.size} games (rho_v = 0.3, rho_d = 0.4); identical results: {same}"),
            Benchmark("play_sampled_matches_seconds", t_one, "s", t_sep, t_sep / t_one,
                      f"{len(pairs)} pursuer/evader pairs of {xs.size} games, dt = 0.02; identical results: {same_s}")]


def bench_classify_without_margins() -> Benchmark:
    """The classifier as the strategies call it (batches of ~120 trial states, no boundary margins) against the
    full classification on the same batches."""
    from verify.paper.game import Partition
    from verify.paper.params import DEFAULTS
    P = Partition.from_params(DEFAULTS)
    rng = np.random.default_rng(2)
    batches = [rng.uniform(-4, 4, (2, 121)) for _ in range(400)]
    t_fast = measure(lambda: [P.classify(x, y, margins=False) for x, y in batches], min_seconds=0.3)
    t_full = measure(lambda: [P.classify(x, y) for x, y in batches], min_seconds=0.3)
    n = 121 * len(batches)
    return Benchmark("partition_controls_small_batches", n / t_fast, "states/s", n / t_full, t_full / t_fast,
                     "batches of 121 states (the exact simulator's speculative bisection); the same regions and controls")


def bench_cold_claims() -> Benchmark:
    """The whole claim set cold (no claim or HJI cache, default depth, 2 jobs) in a fresh process: the claims' wall
    time against the sum of the claims' own times (ratio: how well the two workers are packed)."""
    with tempfile.TemporaryDirectory(prefix="bench-cold-") as tmp:
        env = {**os.environ, "VERIFY_CACHE": str(Path(tmp) / "cache")}   # the one cache, cold
        out = Path(tmp) / "results.json"
        subprocess.run([sys.executable, "-m", "verify", "--no-pdf", "--no-cache", "--jobs", "2", "--json", str(out),
                        "--figures", str(Path(tmp) / "figures")], cwd=ROOT, env=env, check=False,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        res = json.loads(out.read_text(encoding="utf-8"))
    wall = float(res["timing"]["total_seconds"])
    per = {k: float(v["seconds"]) for k, v in res["claims"].items()}
    top = ", ".join(f"{k} {s:.0f} s" for k, s in sorted(per.items(), key=lambda kv: -kv[1])[:6])
    return Benchmark("claims_cold_wall_seconds", wall, "s", sum(per.values()), sum(per.values()) / wall,
                     f"{len(per)} claims, budget 150 s (issue 11); baseline = the sum of the claims' own times; "
                     f"slowest: {top}")


def _atlas_pass(grid, ids, workers: int) -> tuple[dict, float]:
    """One uncached atlas on a fresh local cluster of ``workers``: the document and the cluster's start-up seconds."""
    from verify.paper.atlas import run_atlas
    from verify.core.engine import DaskEngine
    t0 = time.perf_counter()
    with DaskEngine.local(workers) as eng:
        eng.client.run(lambda: __import__("verify.paper.claims"))   # the workers' imports are start-up, not cells
        start = time.perf_counter() - t0
        atlas = run_atlas(grid, ids, eng, cache_dir=None, progress=False)   # as the atlas runs: no figures in the cells
    return atlas, start


def bench_atlas() -> list[Benchmark]:
    """The claim atlas on dask.distributed: cells per second with 2 workers against 1 (same grid, no cache), the
    scheduler's overhead per task against a real task, and the 100 x 100 atlas's projected cost on N workers."""
    from verify.paper.atlas import AtlasGrid
    from verify.core.engine import DaskEngine
    grid, ids = AtlasGrid.regular(3, 3, (0.2, 0.8), (0.3, 1.0)), ("usable-part", "lemma-8", "lemma-11", "theorem-5")
    one, start1 = _atlas_pass(grid, ids, 1)
    two, start2 = _atlas_pass(grid, ids, 2)
    rate1, rate2 = one["timing"]["cells_per_second"], two["timing"]["cells_per_second"]
    task_s = one["timing"]["task_seconds"] / one["timing"]["tasks"]
    with DaskEngine.local(2) as eng:
        n = 400
        list(eng.map_unordered(_noop, [(f"noop-{k}", (k,)) for k in range(20)]))   # warm the workers
        t0 = time.perf_counter()
        list(eng.map_unordered(_noop, [(f"noop-{k}", (k,)) for k in range(20, 20 + n)]))
        overhead = (time.perf_counter() - t0) / n
    cell_s = one["timing"]["wall_seconds"] / one["timing"]["cells"]      # one worker: a cell's cost, overhead included
    efficiency = rate2 / (2 * rate1)
    proj = {w: 10_000 * cell_s / (w * (efficiency if w > 1 else 1.0)) for w in (1, 2, 8, 32, 128)}
    text = ", ".join(f"{w} workers {s / 3600:.2f} h" for w, s in proj.items())
    return [
        Benchmark("atlas_cells_per_second_2_workers", rate2, "cells/s", rate1, rate2 / rate1,
                  f"{grid.shape[0]}x{grid.shape[1]} cells x {len(ids)} claims ({', '.join(ids)}), quick, no cache; "
                  f"baseline = 1 worker; cluster start-up {start1:.1f} s (1) and {start2:.1f} s (2), not counted"),
        Benchmark("atlas_scheduler_overhead_per_task", overhead, "s", task_s, task_s / overhead,
                  f"{n} no-op tasks through the scheduler on 2 workers; baseline = the mean atlas task ({task_s:.2f} s)"),
        Benchmark("atlas_100x100_projection_2_workers", proj[2], "s", proj[1], proj[1] / proj[2],
                  f"10,000 cells x these claims at {cell_s:.2f} s a cell (1 worker, measured), parallel efficiency "
                  f"{efficiency:.2f} (measured at 2, assumed beyond): {text}; the default atlas's claims cost more a cell"),
    ]


def _noop(k: int) -> int:
    return k


BENCHMARKS += [bench_ocp_expand, bench_outer_scan, bench_batched_matches, bench_classify_without_margins,
               bench_cold_claims, bench_atlas]


def main(argv: list[str] | None = None) -> int:
    """Run every benchmark and write ``reports/bench.json``; ``--only WORD`` runs the benchmarks whose function name
    contains ``WORD`` (repeatable) and writes nothing."""
    ap = argparse.ArgumentParser(prog="python -m verify.paper.bench", description="fast paths against plain baselines")
    ap.add_argument("--only", action="append", default=[], metavar="WORD",
                    help="run only the benchmarks whose function name contains WORD (results are printed, not written)")
    args = ap.parse_args(argv)
    chosen = [fn for fn in BENCHMARKS if not args.only or any(w in fn.__name__ for w in args.only)]
    if not chosen:
        ap.error(f"--only: no benchmark matches {args.only}; they are {[fn.__name__ for fn in BENCHMARKS]}")
    out = ROOT / "reports" / "bench.json"
    results = []
    for fn in chosen:
        got = fn()
        for b in (got if isinstance(got, list) else [got]):
            results.append(asdict(b))
            print(f"{b.name:32s} {b.value:12.4g} {b.unit:12s} baseline {b.baseline:10.4g}  x{b.ratio:.1f}  {b.detail}")
    if args.only:
        return 0
    write_json_atomic(out, {"schema": 1, "benchmarks": results, "environment": environment()})
    print(f"wrote {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main(sys.argv[1:]))

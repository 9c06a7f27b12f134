"""Checks of Section 5 by exact closed-loop simulation (issue 5): Theorem 1, Corollary 1, Propositions 1-2.

Every capture time here is a closed-loop run of :func:`verify.paper.game.play.simulate` (closed-form
motions, events bisected to ulps; feedback that turns within a segment is integrated and counted).
Each method's verdict also stands on games replayed by an independent integrator
(:mod:`verify.paper.game.crosscheck`: solve_ivp on Eq. (1), the sliding along the US as Filippov's motion), one per
simulator path the method uses; a disagreement beyond the recorded tolerance leaves the method ``failed``.
``J(Pi, Gamma)`` is the capture time of pursuer strategy ``Pi`` against evader strategy ``Gamma``.
"""
from __future__ import annotations

import math

import numpy as np

from verify.paper.game import Partition, Synthesis
from verify.paper.game.crosscheck import CrossCheck, cross_check, games_of
from verify.paper.game.play import Match, simulate, simulate_matches, simulate_one
from verify.paper.game.strategies import EvaderStrategy, PartitionStrategy, StraightLineEvader
from verify.paper.ocp import best_reply_scan, general_min_time, solve_batch
from verify.core import Context, HypothesisNotMet, Outcome, Status, check, key_figure
from verify.paper.claims._spec import CORRECTED, SEC5, claim

__all__ = ["polar_grid", "region_margins", "section5_speeds", "between_partitions"]

#: capture times closer than this (relative) count as equal: the simulator's accuracy with integrated segments
J_TOL = 1e-9


def polar_grid(l: float, n_r: int, n_phi: int, r_max: float = 4.0) -> tuple[np.ndarray, np.ndarray]:
    """States on ``l < r <= r_max l`` (all quadrants), offset so no state lies on an axis: ``(x, y)`` of shape ``(n_r n_phi,)``."""
    r = l * np.linspace(1.02, r_max, n_r)
    ph = np.linspace(-math.pi, math.pi, n_phi, endpoint=False) + math.pi / n_phi / 2
    R, PH = np.meshgrid(r, ph)
    return (R * np.sin(PH)).ravel(), (R * np.cos(PH)).ravel()


def section5_speeds(p, n: int) -> list[float]:
    """``n`` lower evader speeds ``k Ve_max / (n + 1)``, the one nearest ``Ve`` replaced by ``Ve`` itself."""
    v = [p.Ve_max * k / (n + 1) for k in range(1, n + 1)]
    v[int(np.argmin([abs(a - p.Ve) for a in v]))] = p.Ve
    return sorted(set(round(a, 12) for a in v))


def region_margins(p, speed: float, x: float, y: float) -> dict:
    """Where ``(x, y)`` lies in ``P(speed)`` and its distance to the capture circle and to each singular surface."""
    part = Partition.from_params(p, speed)
    c = part.classify(np.array([x]), np.array([y]))
    d = {"region": ["captured", "I", "US", "rotate", "DS"][int(c.region[0])], "straight": bool(c.straight[0]),
         "capture_circle": math.hypot(x, y) - p.l}
    for name, curves in part.surfaces.curves(n=4000).items():
        d[name] = float(min(np.min(np.hypot(cx - x, cy - y)) for cx, cy in curves))
    return d


def between_partitions(p, speed: float, x, y) -> np.ndarray:
    """``R_S'(speed) - R_S``: straight in ``P(speed)`` but not in ``P(Ve_max)``, where ``Pi_P(speed)`` and
    ``Pi_P(Ve_max)`` differ (Remark 2)."""
    return (Partition.from_params(p, speed).classify(x, y, margins=False).straight
            & ~Partition.from_params(p).classify(x, y, margins=False).straight)


# ----- Theorem 1 -------------------------------------------------------------------------------------
def theorem_1_scenario(p, n: int = 40) -> tuple[tuple[float, float] | None, str]:
    """The start of Theorem 1's scenario: ``q1`` if it lies in ``R_S' - R_S`` (where the two strategies differ, Remark
    2), else the state of an ``n x n`` grid of that region in quadrant I (``r <= 3 l``) where ``Pi_P(Ve)`` saves the
    most time against ``Gamma_P(Ve)``; ``None`` if the region has no grid state. Returns ``(state, how it was found)``."""
    q = tuple(p.q1)
    if bool(between_partitions(p, p.Ve, *q)):
        return q, "the given q1, which lies in R_S' - R_S"
    g = (np.arange(n) + 0.5) / n * 3.0 * p.l
    X, Y = (a.ravel() for a in np.meshgrid(g, g))
    keep = (np.hypot(X, Y) > 1.02 * p.l) & between_partitions(p, p.Ve, X, Y)
    if not keep.any():
        return None, "R_S' - R_S has no state on the search grid"
    X, Y = X[keep], Y[keep]
    a, b = _pair_runs(p, p.Ve, X, Y)
    saved = np.where(a.captured & b.captured, b.capture_time - a.capture_time, -np.inf)
    best = [int(k) for k in np.argsort(-saved)[:12] if np.isfinite(saved[k]) and saved[k] > 0]
    # of the best dozen, the first whose two plays never run along a US: there the feedback slides (only the exact
    # axis goes straight), which the event-driven simulator follows and an independent integrator cannot (p07, p10)
    i = next((k for k in best if not _slides_on_a_us(p, X[k], Y[k])), None)
    if i is None and n < 120:   # a thin band (p10: 2 states on the 40 x 40 grid): a finer grid before giving in
        return theorem_1_scenario(p, 3 * n)
    if i is None:
        i = best[0] if best else int(np.argmax(saved))
    note = "" if not best or i == best[0] else " among those whose plays do not slide along a US"
    return (float(X[i]), float(Y[i])), (f"the given q1 = {q} is not in R_S' - R_S (the theorem's hypothesis), so the "
                                        f"scenario starts at the state of that region ({int(keep.sum())} grid states "
                                        f"searched) where Pi_P(Ve) saves the most time{note}")


def _slides_on_a_us(p, x: float, y: float) -> bool:
    """Whether ``Pi_P(Ve)`` or ``Pi_P(Ve_max)`` against ``Gamma_P(Ve)`` from ``(x, y)`` runs along the y-axis beyond the
    nearer ``y_c`` (the recorded states within ``1e-12 l`` of the axis)."""
    gam = EvaderStrategy(p, p.Ve)
    y_c = Partition.from_params(p).surfaces.y_c     # Lemma 5 at Ve_max: the nearer of the two USs
    for speed in (p.Ve, p.Ve_max):
        _, _, tr = simulate_one(p, PartitionStrategy(p, speed), gam, x, y)
        a = tr.arrays()
        if np.any((np.abs(a["x"]) <= 1e-12 * p.l) & (np.abs(a["y"]) >= y_c * (1 - 1e-9))):
            return True
    return False


def _first_action(part, q) -> str:
    return "goes straight" if bool(part.classify(*q).straight) else "rotates first"


def _pair_status(cc: CrossCheck, confirmed: bool, contradicted: bool) -> Status:
    """A cross-check's verdict on what the claim needs from its games: ``verified`` where every replayed game agrees
    with the exact simulation and the replay shows what the claim needs (``confirmed``); ``refuted`` where the replay
    contradicts the claim (``contradicted``: both integrators agree on the contradiction, or the reference alone shows
    it where they differ); ``failed`` otherwise (a disagreement, a replay stopped short, or a margin within the
    integrators' tolerance): an exact result the independent integration does not reproduce is not a pass."""
    if contradicted:
        return Status.REFUTED
    return Status.VERIFIED if cc.all_agree and confirmed else Status.FAILED


claim("theorem-1", "Pi_P(Ve) can capture strictly earlier", "Theorem 1, Fig. 5",
      "From q1 with the evader at constant Ve = 0.3, Pi_P(Ve) captures strictly earlier than Pi_P(Ve_max).",
      SEC5, depends=("remark-2", "table-1"), requires_capture=True,
      methods=("exact-simulation", "independent-integration"), expected=Status.VERIFIED,
      expected_reason="the paper's scenario simulated exactly (closed-form motions, events to ulps) and by solve_ivp",
      general=True, expect="exact-simulation=verified independent-integration=verified")


@check("theorem-1")
def theorem_1(ctx: Context) -> Outcome:
    """From ``q1`` with the evader at constant ``Ve`` playing ``Gamma_P(Ve)``: ``J(Pi_P(Ve)) < J(Pi_P(Ve_max))``.

    Theorem 1 is an existence statement: where the given ``q1`` does not lie in ``R_S' - R_S`` a scenario that
    does is searched (:func:`theorem_1_scenario`); an empty region skips the claim with the reason."""
    from verify.paper.figures import Theorem1Plays, theorem1_figure
    out = Outcome()
    p = ctx.params
    q, how = theorem_1_scenario(p)
    if q is None:
        raise HypothesisNotMet(how)
    gam = EvaderStrategy(p, p.Ve)
    pi_ve, pi_vm = PartitionStrategy(p, p.Ve), PartitionStrategy(p, p.Ve_max)
    pair = [Match(pi_ve, gam, [q[0]], [q[1]]), Match(pi_vm, gam, [q[0]], [q[1]])]
    play_ve, play_vm = simulate_matches(p, pair, record=True)
    (T_ve, T_vm), (end_ve, end_vm) = ((float(a.capture_time[0]) for a in (play_ve, play_vm)),
                                      (str(a.ended_by[0]) for a in (play_ve, play_vm)))
    tr_ve, tr_vm = play_ve.trajectories[0], play_vm.trajectories[0]
    out.evidence.update({
        "parameters": {"l": p.l, "b": p.b, "Vp_max": p.Vp_max, "Ve_max": p.Ve_max, "Ve": p.Ve, "q1": list(p.q1)},
        "scenario_start": list(q), "scenario": how,
        "capture_time_pi_ve": T_ve, "capture_time_pi_vmax": T_vm, "time_saved": T_vm - T_ve,
        "ended_by": {"pi_ve": end_ve, "pi_vmax": end_vm},
        "switches": {"pi_ve": [e for e in tr_ve.events], "pi_vmax": [e for e in tr_vm.events]},
        "margins": {"P(Ve_max)": region_margins(p, p.Ve_max, *q), "P(Ve)": region_margins(p, p.Ve, *q)},
    })
    if end_ve != "captured" or end_vm != "captured":
        out.method("exact-simulation", Status.FAILED, f"a run did not end in capture: Pi_P(Ve) {end_ve}, Pi_P(Ve_max) {end_vm}")
        return out
    holds = T_ve < T_vm * (1 - J_TOL)
    out.method("exact-simulation", Status.VERIFIED if holds else Status.REFUTED,
               f"from {tuple(round(c, 6) for c in q)} ({how}): J(Pi_P(Ve)) = {T_ve:.10g} {'<' if holds else '>='} "
               f"J(Pi_P(Ve_max)) = {T_vm:.10g} against Gamma_P(Ve) at Ve = {p.Ve}; at the start Pi_P(Ve) "
               f"{_first_action(Partition.from_params(p, p.Ve), q)}, Pi_P(Ve_max) "
               f"{_first_action(Partition.from_params(p), q)}")
    # the one scenario the theorem asks for, played again by an independent integrator (verify.paper.game.crosscheck); its
    # steps are bounded (max_step = 0.05 min(l, b)/Vp, each evaluating the synthesis), so a game too long for it is
    # not integrated rather than run for minutes, and the single scenario then stands uncross-checked: undecided
    steps = max(T_ve, T_vm) * p.Vp_max / (0.05 * min(p.l, p.b))
    budget = ctx.samples(4000, 1500, 20000)
    if steps > budget:
        out.method("independent-integration", Status.FAILED,
                   f"not run: the games last {max(T_ve, T_vm):.4g}, about {steps:.0f} solve_ivp steps of the "
                   f"synthesis feedback, beyond this depth's budget of {budget}; the single scenario of exact-simulation "
                   "is then not cross-checked, which leaves the theorem undecided")
    else:
        cc = cross_check(p, games_of("Pi_P(Ve) vs Gamma_P(Ve)", pair[0], play_ve, [0])
                         + games_of("Pi_P(Ve_max) vs Gamma_P(Ve)", pair[1], play_vm, [0]))
        r_ve, r_vm = cc.reference_time(0), cc.reference_time(1)
        out.evidence["solve_ivp_reference"] = {"pi_ve": r_ve, "pi_vmax": r_vm, "max_difference": cc.max_difference,
                                               **cc.evidence()}
        ref_holds = r_ve < r_vm * (1 - J_TOL)        # nan (not captured) compares False
        out.method("independent-integration", _pair_status(cc, ref_holds, contradicted=math.isfinite(r_ve) and
                                                           math.isfinite(r_vm) and not ref_holds),
                   f"{cc.summary()}: J(Pi_P(Ve)) = {r_ve:.10g} {'<' if ref_holds else 'not <'} J(Pi_P(Ve_max)) = "
                   f"{r_vm:.10g}" + ("" if cc.all_agree else "; the two integrators do not agree on the scenario"))
    # robustness: perturbations of the start
    rows, radii = [], (1e-3, 1e-2, 3e-2)
    a = np.linspace(0, 2 * math.pi, 16, endpoint=False)
    starts = [(q[0] + rad * p.l * np.sin(a), q[1] + rad * p.l * np.cos(a)) for rad in radii]
    plays = simulate_matches(p, [Match(pi, gam, X, Y) for X, Y in starts for pi in (pi_ve, pi_vm)])   # one batch
    for k, rad in enumerate(radii):
        J1, J2 = plays[2 * k].capture_time, plays[2 * k + 1].capture_time
        ok = J1 < J2 * (1 - J_TOL)
        rows.append({"radius": rad, "states": int(a.size), "pi_ve_faster": int(ok.sum()),
                     "min_time_saved": float(np.nanmin(J2 - J1)), "max_time_saved": float(np.nanmax(J2 - J1))})
    out.evidence["perturbations"] = rows
    robust = all(r["pi_ve_faster"] == r["states"] for r in rows)
    out.evidence["robust"] = (f"Pi_P(Ve) is strictly faster at every perturbed start up to radius {rows[-1]['radius']} l"
                              if robust else "the conclusion changes under some perturbations of the start (see perturbations)")
    out.figures.append(ctx.save_figure(theorem1_figure(p, Theorem1Plays(tr_ve, tr_vm)), "fig5_theorem1",
                                            caption="Fig. 5 reproduced (Theorem 1): the plays of Pi_P(Ve) and Pi_P(Ve_max) from the scenario's start against the evader at constant Ve, in the reduced and the realistic space."))
    return out


# ----- Proposition 2 ---------------------------------------------------------------------------------
def _pair_runs(p, speed, X, Y):
    return _pair_runs_many(p, [(speed, X, Y)])[0]


def _pair_runs_many(p, cases):
    """``J(Pi_P(v), Gamma_P(v))`` and ``J(Pi_P(Ve_max), Gamma_P(v))`` from states ``(X, Y)`` for every ``(v, X, Y)`` of
    ``cases``, all in one simulator batch (the two runs of a speed share the evader): a list of ``(a, b)`` Plays."""
    return [(a, b) for (_, a), (_, b) in _pair_plays(p, cases)]


def _pair_plays(p, cases):
    """:func:`_pair_runs_many` with the matches: a list of ``((match_a, a), (match_b, b))``."""
    matches = []
    for v, X, Y in cases:
        gam = EvaderStrategy(p, v)
        matches += [Match(PartitionStrategy(p, v), gam, X, Y), Match(PartitionStrategy(p, p.Ve_max), gam, X, Y)]
    plays = simulate_matches(p, matches)
    return [((matches[2 * k], plays[2 * k]), (matches[2 * k + 1], plays[2 * k + 1])) for k in range(len(cases))]


def _name(obj) -> str:
    """A strategy's name for the evidence."""
    return obj.name() if hasattr(obj, "name") else type(obj).__name__


def _pick_faster(saved, Ta, Tb, counted, k: int) -> list[int]:
    """Up to ``k`` of the ``counted`` games, the clearest margin per unit of integration first (largest
    ``saved / (Ta + Tb)``): the games a cross-check replays."""
    idx = np.flatnonzero(counted)
    if not idx.size:
        return []
    order = np.argsort(-(saved[idx] / (Ta[idx] + Tb[idx])))
    return [int(i) for i in idx[order[:k]]]


def _cross_check_pairs(p, label: str, ma, a, mb, b, idx) -> tuple[CrossCheck, list[bool]]:
    """Replay the pairs ``idx`` (game ``i`` of ``(ma, a)`` and of ``(mb, b)``) independently; also, per pair, whether
    the replay confirms the first strictly faster (both games agree and the reference's saving exceeds ``J_TOL``)."""
    games = []
    for i in idx:
        games += (games_of(f"{label}: {_name(ma.pursuer)}", ma, a, [i])
                  + games_of(f"{label}: {_name(mb.pursuer)}", mb, b, [i]))
    cc = cross_check(p, games)
    confirmed = []
    for k in range(len(idx)):
        ra, rb = cc.reference_time(2 * k), cc.reference_time(2 * k + 1)
        agree = cc.rows[2 * k]["verdict"] == cc.rows[2 * k + 1]["verdict"] == "agrees"
        confirmed.append(bool(agree and rb - ra > J_TOL * (1 + rb)))
    return cc, confirmed


claim("proposition-2", "Pi_P(Ve) never worse at constant speed", "Proposition 2",
      "For constant Ve, J(Pi_P(Ve)) <= J(Pi_P(Ve_max)) against Gamma_P(Ve).",
      SEC5, depends=("proposition-1",), requires_capture=True, methods=("exact-simulation-grid",), expected=Status.VERIFIED,
      expected_reason="a dense polar grid at five speeds, both strategies simulated against Gamma_P(Ve)",
      general=True, cost=15, expect="exact-simulation-grid=verified")


@check("proposition-2")
def proposition_2(ctx: Context) -> Outcome:
    """For constant ``Ve``: ``J(Pi_P(Ve), Gamma_P(Ve)) <= J(Pi_P(Ve_max), Gamma_P(Ve))`` on a dense grid at several speeds."""
    out = Outcome()
    p = ctx.params
    n_r, n_phi = ctx.samples(40, 12), ctx.samples(72, 16)
    X, Y = polar_grid(p.l, n_r, n_phi)
    speeds = section5_speeds(p, ctx.samples(5, 3))
    rows, violations, worst, worst_bad = [], [], None, None
    pairs = _pair_plays(p, [(v, X, Y) for v in speeds])
    for k, (v, ((_, a), (_, b))) in enumerate(zip(speeds, pairs)):
        ok = a.captured & b.captured
        d = a.capture_time - b.capture_time
        bad = ok & (d > J_TOL * (1 + b.capture_time))
        for i in np.flatnonzero(bad)[:10]:
            violations.append({"Ve": v, "x": float(X[i]), "y": float(Y[i]), "J_pi_ve": float(a.capture_time[i]),
                               "J_pi_vmax": float(b.capture_time[i])})
        i = int(np.nanargmax(np.where(ok, d, -np.inf)))
        if worst is None or d[i] > worst["J_pi_ve_minus_J_pi_vmax"]:
            worst = {"Ve": v, "x": float(X[i]), "y": float(Y[i]), "J_pi_ve_minus_J_pi_vmax": float(d[i])}
            worst_bad = (k, i) if bad[i] else None
        rows.append({"Ve": v, "states": int(X.size), "both_captured": int(ok.sum()), "violations": int(bad.sum()),
                     "strictly_faster": int((ok & (d < -J_TOL * (1 + b.capture_time))).sum()),
                     "max_time_saved": float(np.nanmax(-d)), "integrated_runs": int((b.integrated > 0).sum()),
                     "sliding_runs": int((a.slide_time > 0).sum() + (b.slide_time > 0).sum()),
                     "not_captured": {k_: int(v_) for k_, v_ in zip(*np.unique(np.concatenate([a.ended_by[~a.captured],
                                                                                                b.ended_by[~b.captured]]),
                                                                                 return_counts=True))},
                     "undecided_states": undecided_states(a.ended_by, b.ended_by)})
    out.evidence.update({"grid": f"{n_r} radii in (1.02 l, 4 l] x {n_phi} angles, all quadrants", "speeds": rows,
                         "worst_case": worst, "violations": violations, "tolerance": f"{J_TOL} relative"})
    total = sum(r["violations"] for r in rows)
    # a run ends "undefined" only where the synthesis has no characteristic (Gamma_P(Ve) undefined): that state is
    # outside the domain of the check and is listed; any other ending (time, events, sliding) makes the check fail.
    # Counted per state (not_captured counts runs: a state whose two runs both end otherwise is one state)
    uncaptured = sum(r["undecided_states"]["undecided"] for r in rows)
    undefined = sum(r["undecided_states"]["undefined"] for r in rows)
    other = sum(r["undecided_states"]["other"] for r in rows)
    # the grid's verdict rests on the simulator's paths (closed-form arcs, integrated segments, the sliding along the
    # y-axis): games of each path are played again by solve_ivp, and the verdict stands only where they agree
    cc, ref_holds, contradicted = _proposition_2_cross_check(out, p, speeds, pairs, worst_bad)
    if total:   # a violation is a counterexample only where the independent integration reproduces it
        st = Status.REFUTED if contradicted else Status.FAILED
    elif other or not (cc.all_agree and ref_holds):
        st = Status.FAILED
    else:
        st = Status.VERIFIED
    out.method("exact-simulation-grid", st,
               f"{len(speeds)} speeds x {X.size} states: {total} violations; worst J(Pi_P(Ve)) - J(Pi_P(Ve_max)) = "
               f"{worst['J_pi_ve_minus_J_pi_vmax']:.3g}; {uncaptured} state(s) undecided "
               f"({undefined} where the synthesis leaves Gamma_P(Ve) undefined, {other} ended otherwise). Cross-check: "
               f"{cc.summary()}: " + "; ".join(r["game"] for r in cc.rows)
               + ("; the reference confirms the violation" if contradicted else
                  "; the reference does not reproduce the violation: undecided" if total else "")
               + ("" if cc.all_agree else "; the exact simulation is not reproduced on these games: undecided"))
    return out


def undecided_states(ended_a, ended_b) -> dict:
    """Per state of a pair of runs (their ``ended_by`` arrays): ``undecided`` (not both captured), of which ``undefined``
    (every uncaptured run of the state ended ``undefined``) and ``other`` (some run ended otherwise); the two add up."""
    ea, eb = np.asarray(ended_a).astype(str), np.asarray(ended_b).astype(str)
    undecided = (ea != "captured") | (eb != "captured")
    other = np.isin(ea, ("captured", "undefined"), invert=True) | np.isin(eb, ("captured", "undefined"), invert=True)
    return {"undecided": int(undecided.sum()), "undefined": int((undecided & ~other).sum()), "other": int(other.sum())}


def _proposition_2_cross_check(out: Outcome, p, speeds, pairs, worst_bad) -> tuple[CrossCheck, bool, bool]:
    """Games of the grid played again by solve_ivp (:mod:`verify.paper.game.crosscheck`), covering the simulator's paths the
    grid uses: at ``Ve``, the pair where Pi_P(Ve) saves the most (Pi_P(Ve_max)'s play is integrated where the evader's
    feedback turns) and the shortest play of each pursuer that slides along the y-axis (the US path); and the worst
    violation, if any (a counterexample must not be the simulator's). Returns the comparison, whether the reference
    shows ``J(Pi_P(Ve)) <= J(Pi_P(Ve_max))`` on every replayed pair, and whether it shows a violation."""
    k = int(np.argmin([abs(v - p.Ve) for v in speeds]))
    (ma, a), (mb, b) = pairs[k]
    ok = a.captured & b.captured
    saved = np.where(ok, b.capture_time - a.capture_time, -np.inf)
    picks = [("largest saving", k, int(np.argmax(saved)))] if ok.any() else []
    if worst_bad is not None:
        picks.append(("worst violation", *worst_bad))
    games = []
    for what, kk, i in picks:
        (mA, A), (mB, B) = pairs[kk]
        games += games_of(f"{what}, Ve = {speeds[kk]:g}: {_name(mA.pursuer)}", mA, A, [i])
        games += games_of(f"{what}, Ve = {speeds[kk]:g}: {_name(mB.pursuer)}", mB, B, [i])
    slides = 0
    for m, pl in ((ma, a), (mb, b)):
        sl = np.flatnonzero(pl.captured & (pl.slide_time > 0))
        if sl.size:
            slides += 1
            games += games_of(f"sliding on the y-axis, Ve = {speeds[k]:g}: {_name(m.pursuer)}", m, pl,
                              [int(sl[np.argmin(pl.capture_time[sl])])])
    cc = cross_check(p, games)
    out.evidence["independent_integration"] = {**cc.evidence(), "sliding_pursuers_replayed": slides}
    holds, contradicted = True, False
    for n_ in range(len(picks)):
        ra, rb = cc.reference_time(2 * n_), cc.reference_time(2 * n_ + 1)
        both = math.isfinite(ra) and math.isfinite(rb)
        holds = holds and both and ra - rb <= J_TOL * (1 + rb)
        contradicted = contradicted or (both and ra - rb > J_TOL * (1 + rb))
    return cc, bool(holds), bool(contradicted)


claim("corollary-1", "Innumerably many such scenarios", "Corollary 1",
      "The set Omega of initial states where Pi_P(Ve) is strictly faster has positive area.",
      SEC5, depends=("theorem-1",), requires_capture=True, methods=("exact-simulation-area", "degrading-evader"),
      expected=Status.VERIFIED,
      expected_reason="cell counting on a grid of R_S' - R_S at three speeds, every cell simulated",
      general=True, cost=20, expect="exact-simulation-area=verified degrading-evader=verified")


# ----- Corollary 1 -----------------------------------------------------------------------------------
@check("corollary-1")
def corollary_1(ctx: Context) -> Outcome:
    """The set ``Omega`` (start in ``R_S' - R_S``, constant ``Ve``, ``Pi_P(Ve)`` strictly faster) has positive area."""
    from verify.paper.figures import OmegaMaps, omega_map_figure
    out = Outcome()
    p = ctx.params
    n = ctx.samples(200, 60)
    ext = 3.0 * p.l
    g = (np.arange(n) + 0.5) / n * ext
    GX, GY = np.meshgrid(g, g)                 # quadrant I; the others follow by the symmetries of Eq. (1)
    cell = (ext / n) ** 2
    maps, rows = [], []
    speeds = section5_speeds(p, ctx.samples(3, 2))
    outside_R_S = ~Partition.from_params(p).classify(GX, GY).straight
    between = [Partition.from_params(p, v).classify(GX, GY).straight & outside_R_S for v in speeds]
    runs = _pair_plays(p, [(v, GX[m], GY[m]) for v, m in zip(speeds, between)])   # all speeds in one batch
    checks, k_check = [], ctx.samples(1, 1, 3)
    for v, in_between, ((ma, a), (mb, b)) in zip(speeds, between, runs):
        X, Y = GX[in_between], GY[in_between]
        saved = b.capture_time - a.capture_time
        faster = a.captured & b.captured & (saved > J_TOL * (1 + b.capture_time))
        # the paper's Omega also asks the play of Pi_P(Ve) to stay in R_S' - R_S until capture: Pi_P(Ve) runs
        # straight on the P(Ve) characteristic, so sample that segment up to the capture point
        stays = _straight_play_stays_between(p, v, X, Y, a.x_end, a.y_end)
        omega = faster & stays
        full = np.full(GX.shape, np.nan)
        full[in_between] = np.where(faster, saved, 0.0)
        maps.append((v, full))
        # the faster cells are counted from the exact simulation: some of them are played again independently
        cc, confirmed = _cross_check_pairs(p, f"Ve = {v:g}", ma, a, mb, b,
                                           _pick_faster(saved, a.capture_time, b.capture_time, faster, k_check))
        checks.append((v, cc, confirmed))
        rows.append({"Ve": v, "states_in_between": int(in_between.sum()), "faster": int(faster.sum()),
                     "omega": int(omega.sum()), "area_between_q1_x4": 4 * cell * float(in_between.sum()),
                     "area_omega_x4": 4 * cell * float(omega.sum()),
                     "area_faster_x4": 4 * cell * float(faster.sum()), "max_time_saved": float(np.nanmax(saved)),
                     "cross_checked": len(confirmed), "cross_check_confirms_faster": int(sum(confirmed))})
    out.evidence.update({"grid": f"{n} x {n} cells on [0, {ext:g}]^2 (quadrant I, areas x4 by symmetry)", "speeds": rows})
    out.evidence["independent_integration"] = {"area": {f"Ve={v:g}": cc.evidence() for v, cc, _ in checks}}
    # the statement: innumerably many scenarios where Pi_P(Ve) is strictly faster (positive area of such starts); the
    # proof's Omega (the play also stays in R_S' - R_S until capture) is one way to build them, reported beside. A
    # positive area is a count of faster cells: it stands only where the independent integration reproduces them
    positive = all(r["area_faster_x4"] > 0 for r in rows)
    crossed = all(cc.all_agree and any(conf) for _, cc, conf in checks)
    proof_set_empty = [r["Ve"] for r in rows if r["area_faster_x4"] > 0 and not r["area_omega_x4"] > 0]
    out.method("exact-simulation-area", Status.REFUTED if not positive else Status.VERIFIED if crossed else Status.FAILED,
               "; ".join(f"Ve = {r['Ve']:g}: Pi_P(Ve) strictly faster from an area {r['area_faster_x4']:.4g} of the "
                         f"{r['area_between_q1_x4']:.4g} of R_S' - R_S, of which the proof's Omega (the play stays in "
                         f"R_S' - R_S until capture) {r['area_omega_x4']:.4g}" for r in rows)
               + (f". At Ve = {', '.join(f'{v:g}' for v in proof_set_empty)} the proof's Omega is empty (every faster play "
                  "leaves R_S' - R_S before capture): the corollary holds, its proof's construction does not witness it here"
                  if proof_set_empty else "")
               + ". Cross-check of the faster cells: " + "; ".join(
                   f"Ve = {v:g}: {cc.summary()}, {sum(conf)} of {len(conf)} pair(s) confirmed strictly faster"
                   for v, cc, conf in checks)
               + ("" if crossed or not positive else
                  ": the independent integration does not reproduce a counted faster cell at every speed, so the "
                  "area is undecided"))
    out.figures.append(ctx.save_figure(omega_map_figure(p, OmegaMaps(maps, ext)), "corollary1_omega",
                                            caption="Corollary 1: the time Pi_P(Ve) saves over Pi_P(Ve_max) on R_S' - R_S (quadrant I), one panel per evader speed; Omega is where it is positive."))
    _degrading_evader(out, p, ctx)
    return out


def _degrading_evader(out: Outcome, p, ctx: Context) -> None:
    """The introduction's motivation: an evader whose speed decays (battery, fatigue), ``Ve(t)`` from ``Ve_max`` to ``Ve``.

    The evader runs along ``Gamma_P(Ve_max)``'s direction at its current speed; the pursuer plays
    ``Pi_P(Ve_max)`` or ``Pi_P(Ve(t))`` (the partition of the instantaneous speed). A method of this
    claim because Corollary 1's Omega is defined for a time-varying ``Ve(t) < Ve_max``.
    """
    from verify.paper.game.strategies import DegradingSpeed, InstantaneousPartitionStrategy
    rng = np.random.default_rng(11)
    k = ctx.samples(16, 6)
    # starts in quadrant I, those of R_S'(Ve) - R_S first: only there can the two laws differ once the evader has slowed
    # (elsewhere both play alike; at Ve close to Ve_max the band is thin and uniform starts missed it, p10)
    r, ph = rng.uniform(1.001, 3.0, 20000) * p.l, rng.uniform(0, math.pi / 2, 20000)
    cx, cy = r * np.sin(ph), r * np.cos(ph)
    band = between_partitions(p, p.Ve, cx, cy)
    pick = np.concatenate([np.flatnonzero(band), np.flatnonzero(~band)])[:k]
    X, Y = np.append(cx[pick], p.q1[0]), np.append(cy[pick], p.q1[1])
    rows = []
    taus = ctx.pick((0.3, 1.0, 3.0), quick=(0.5, 2.0))
    ev = EvaderStrategy(p, p.Ve_max)       # one evader object for every schedule: evaluated once per round
    matches = [Match(pi, ev, X, Y, schedule=DegradingSpeed(p.Ve_max, p.Ve, tau)) for tau in taus
               for pi in (InstantaneousPartitionStrategy(p), PartitionStrategy(p, p.Ve_max))]
    plays = simulate_matches(p, matches)
    candidates = []                        # (index of tau, game, margin per unit of integration) of the counted games
    for i, tau in enumerate(taus):
        a, b = plays[2 * i], plays[2 * i + 1]
        ok = a.captured & b.captured
        d = b.capture_time - a.capture_time
        counted = ok & (d > J_TOL * (1 + b.capture_time))
        for j in _pick_faster(d, a.capture_time, b.capture_time, counted, 1):
            candidates.append((i, j, d[j] / (a.capture_time[j] + b.capture_time[j])))
        rows.append({"tau": tau, "states": int(X.size), "both_captured": int(ok.sum()),
                     "pi_instantaneous_faster": int(counted.sum()),
                     "pi_instantaneous_slower": int((ok & (d < -J_TOL * (1 + b.capture_time))).sum()),
                     "max_time_saved": float(np.nanmax(d)), "max_time_lost": float(np.nanmax(-d)),
                     "q1": {"pi_ve_t": float(a.capture_time[-1]), "pi_vmax": float(b.capture_time[-1])}})
    out.evidence["degrading_evader"] = {"schedule": "Ve(t) = Ve + (Ve_max - Ve) exp(-t/tau)", "rows": rows,
                                        "evader": "Gamma_P(Ve_max)'s direction at the current speed"}
    uncaught = sum(r_["states"] - r_["both_captured"] for r_ in rows)
    faster = sum(r_["pi_instantaneous_faster"] for r_ in rows)
    slower = sum(r_["pi_instantaneous_slower"] for r_ in rows)
    endings = sorted({str(e) for pl in plays for e in pl.ended_by[~pl.captured]})
    out.evidence["degrading_evader"]["uncaptured_endings"] = endings
    # the counted games rest on the simulator's decaying-speed path (the evader's run as the schedule's closed-form
    # integral, segments integrated where the feedback turns): the clearest counted game (largest saving per unit of
    # play; under --thorough, that of every decay time) is played again by solve_ivp with the speed read pointwise
    # from the schedule (about a second a pair: the synthesis is evaluated at every stage)
    candidates.sort(key=lambda c: -c[2])
    picked = candidates[: ctx.samples(1, 1, len(taus))]
    checks = [(taus[i], *_cross_check_pairs(p, f"tau = {taus[i]:g}", matches[2 * i], plays[2 * i], matches[2 * i + 1],
                                            plays[2 * i + 1], [j])) for i, j, _ in picked]
    # the counted games are integrated almost throughout (the feedback turns): the closed-form path is taken where a
    # play runs on its characteristic, mostly in games both laws play alike. The game leaning most on it (entirely in
    # closed form if one is, the shortest such) is replayed as well, whatever its outcome: a wrong path fails the method
    path = _closed_form_game(plays)
    if path is not None:
        g, j = path
        cc_path = cross_check(p, games_of(f"tau = {taus[g // 2]:g}, closed-form path: {_name(matches[g].pursuer)}",
                                          matches[g], plays[g], [j]))
        checks.append((taus[g // 2], cc_path, []))
    confirmed = sum(sum(conf) for _, _, conf in checks)
    agree = all(cc.all_agree for _, cc, _ in checks)
    out.evidence["degrading_evader"]["independent_integration"] = {
        f"tau={t:g}" + ("" if conf else ", closed-form path"): cc.evidence() for t, cc, conf in checks}
    # an existence statement: a faster game (both captured) that the independent integration reproduces shows it,
    # whatever another start did; a counted game it does not reproduce leaves the method undecided (the simulator's
    # path is in doubt); without a faster game, a game that did not end in capture leaves it undecided, and none at all
    # decides nothing (the method is then not counted, and the claim rests on the constant-speed starts of
    # exact-simulation-area)
    if faster:
        st = Status.VERIFIED if agree and confirmed else Status.FAILED
    else:
        st = Status.FAILED if uncaught else Status.SKIPPED
    out.evidence["degrading_evader"]["starts_in_R_S'(Ve)-R_S"] = int(min(k, band.sum()))
    cross = "; ".join(f"tau = {t:g}" + ("" if conf else " (the closed-form path)") + f": {cc.summary()}"
                      for t, cc, conf in checks)
    out.method("degrading-evader", st,
               f"evader slowing from Ve_max to Ve: Pi_P(Ve(t)) captures strictly earlier than Pi_P(Ve_max) in {faster} "
               f"and later in {slower} of {sum(r_['states'] for r_ in rows)} games ({len(rows)} decay times; "
               f"{int(min(k, band.sum()))} of the {k} starts per decay time in R_S'(Ve) - R_S, plus q1); "
               f"{uncaught} not captured" + (f" (ended by {', '.join(endings)}; the games that show a faster capture "
                                             "stand without them)" if uncaught else "")
               + (f". Independent integration of the clearest counted game and of the closed-form path: {cross}; "
                  f"{confirmed} of {len(picked)} counted pair(s) confirmed strictly faster" if checks else "")
               + ("" if not faster or (agree and confirmed) else
                  ": the counted games are not reproduced by the independent integration, so they show nothing")
               + ("" if faster or uncaught else ": no faster game among these starts (at the "
                                                                 "slowest speed the two laws differ on a thin band only), "
                                                                 "so this method decides nothing and is not counted"))


def _closed_form_game(plays) -> tuple[int, int] | None:
    """``(play, game)`` of the captured game that leans most on the simulator's closed-form segments (not integrated):
    one entirely in closed form if any (the shortest), else the one with the most such segments; ``None`` if none."""
    best, key = None, None
    for g, pl in enumerate(plays):
        cf = pl.events - pl.integrated
        for j in np.flatnonzero(pl.captured & (cf > 0)):
            k = (pl.integrated[j] > 0, -int(cf[j]) if pl.integrated[j] > 0 else 0, float(pl.capture_time[j]))
            if key is None or k < key:
                best, key = (g, int(j)), k
    return best


def _straight_play_stays_between(p, v, X, Y, Xc, Yc, k: int = 64) -> np.ndarray:
    """Whether the straight reduced-space segment from each start to its capture point stays in ``R_S' - R_S``."""
    f = np.linspace(0, 1, k)[None, :-1]
    SX, SY = X[:, None] + f * (Xc - X)[:, None], Y[:, None] + f * (Yc - Y)[:, None]
    a = Partition.from_params(p, v).classify(SX, SY).straight
    b = Partition.from_params(p).classify(SX, SY).straight
    return np.all(a & ~b, axis=1)


# ----- Proposition 1 ---------------------------------------------------------------------------------
#: |L - J| <= LINE_TOL (1 + J) counts as equal: the OCP line value is converged to ~1e-7 (IPOPT, closed-form reply)
LINE_TOL = 1e-5


def line_bound_verdict(J: float, L: float, tol: float = LINE_TOL) -> str:
    """A lower bound on the value against ``J``: ``"agree"``, ``"below"`` or ``"above"`` (Proposition 1).

    ``L`` is what an evader committed to one straight line forces against the pursuer's best reply, a lower bound
    on the value ``V``. Only ``L > J + tol (1 + J)`` contradicts ``J = V`` (the evader forces more than ``J``);
    ``L < J - tol (1 + J)`` is consistent with ``J = V`` and no confirmation of it (the line is not the evader's
    best play, or the search missed it); within the tolerance the bound reaches ``J``.
    """
    t = tol * (1 + abs(J))
    if L > J + t:
        return "above"
    if L < J - t:
        return "below"
    return "agree"


def _line_bound_counts(rows) -> str:
    n = len(rows)
    c = {k: sum(r["line_bound"] == k for r in rows) for k in ("agree", "below", "above")}
    conf = sum(bool(r.get("confirmed")) for r in rows)
    return (f"{c['agree']}/{n} agree" + (f", {c['below']} lower bound below J (consistent, not a confirmation)"
                                          if c["below"] else "")
            + (f", {c['above']} line forces more than J ({conf} confirmed by the closed-form scan and the general OCP)"
               if c["above"] else ""))


claim("proposition-1", "Pi_P(Ve) attains the value at constant speed", "Proposition 1",
      "Against an evader at constant Ve, Pi_P(Ve)'s closed-loop capture time equals the game value.",
      SEC5, depends=("table-1", "universal-surface", "isaacs-hamiltonian", "value-hji"), requires_capture=True,
      methods=("closed-loop-vs-synthesis", "closed-loop-vs-ocp", "closed-loop-vs-hji", "reply-bound-witness"),
      expected=Status.REFUTED,
      expected_reason=("Regions I and II agree with the CasADi value; in Region III the evader can force a later capture "
                       "on a straight line than J(Pi_P(Ve), Gamma_P(Ve)), so that J is not the value there; "
                       "reply-bound-witness makes it rigorous (Arb potential bound against the Krawczyk-enclosed J)"),
      general=True, cost=12, expect="closed-loop-vs-synthesis=verified closed-loop-vs-ocp=refuted "
                  "closed-loop-vs-hji=failed|quick=verified reply-bound-witness=refuted")


@check("proposition-1")
def proposition_1(ctx: Context) -> Outcome:
    """At constant ``Ve``: the closed-loop ``J(Pi_P(Ve), Gamma_P(Ve))`` against the value (CasADi, independent)."""
    out = Outcome()
    p = ctx.params
    v = p.Ve
    Sy = Synthesis.from_params(p, v)
    rng = np.random.default_rng(ctx.seed)
    per = ctx.samples(6, 2, 20)
    x, y = rng.uniform(-4, 4, (2, 20000)) * p.l
    keep = np.hypot(x, y) > 1.05 * p.l
    x, y = x[keep], y[keep]
    fam = Sy.value(x, y).family
    states = []
    for code, name in ((1, "I"), (3, "II"), (5, "III")):
        idx = np.flatnonzero(fam == code)
        states += [(name, float(x[i]), float(y[i])) for i in rng.choice(idx, size=min(per, idx.size), replace=False)]
    X, Y = np.array([s[1] for s in states]), np.array([s[2] for s in states])
    gam = EvaderStrategy(p, v)
    play = simulate(p, PartitionStrategy(p, v), gam, X, Y)
    V_syn = Sy.value(X, Y).V
    ocp = solve_batch(p, list(zip(X, Y)), v, jobs=ctx.jobs, general=False)
    rows, agree, below = [], 0, []
    # the evader's best straight line (found by the OCP) played against Pi_P(Ve) itself, every state in one batch
    lines = simulate_matches(p, [Match(PartitionStrategy(p, v), StraightLineEvader(math.pi / 2 - r["alpha"], gam.schedule),
                                       [a], [c]) for (_, a, c), r in zip(states, ocp)])
    for (name, a, c), J, Vs, r, pl_line in zip(states, play.capture_time, V_syn, ocp, lines):
        J_line = float(pl_line.capture_time[0]) if pl_line.captured[0] else str(pl_line.ended_by[0])
        verdict = line_bound_verdict(float(J), r["value"])
        ok = verdict == "agree"
        agree += ok
        row = {"region": name, "x": a, "y": c, "J_closed_loop": float(J), "synthesis_V": float(Vs), "ocp_value": r["value"],
               "J_pi_ve_vs_best_line": J_line, "agree": bool(ok), "line_bound": verdict, "ocp_alpha": r["alpha"]}
        rows.append(row)
        if verdict == "above":
            # before calling it a counterexample, confirm the pursuer's best reply to that line without IPOPT
            # (a dense closed-form scan of rotate-then-straight replies) and by the unstructured OCP
            row["best_reply_scan"] = best_reply_scan(p, a, c, r["alpha"], v, t_hi=float(J) + 1.0, n=4001)
            g = general_min_time(p, a, c, r["alpha"], v, N=60)
            row["best_reply_general_ocp"] = g.T if g.converged else None
            confirmed = row["best_reply_scan"] > J + 1e-6 and (g.T > J + 1e-6 if g.converged else False)
            row["confirmed"] = bool(confirmed)
            if confirmed:
                below.append(row)
    gap_syn = float(np.nanmax(np.abs(play.capture_time - V_syn)))
    out.evidence.update({"speed": v, "states": rows, "closed_loop_vs_synthesis_max_gap": gap_syn,
                         "evader_forces_more": below[:10]})
    out.method("closed-loop-vs-synthesis", Status.VERIFIED if gap_syn <= 1e-8 else Status.REFUTED,
               f"the simulated J(Pi_P(Ve), Gamma_P(Ve)) equals the synthesised V at {len(rows)} states to {gap_syn:.2g}")
    by = {n: [r for r in rows if r["region"] == n] for n in ("I", "II", "III")}
    summary = "; ".join(f"Region {n}: " + _line_bound_counts(rs) for n, rs in by.items())
    short = [r for r in rows if r["line_bound"] == "below"]
    if short:
        summary += ("; where the line falls short of J it is a lower bound below J, consistent with J = V and no "
                    "confirmation of it: " + ", ".join(f"({r['x']:.4g}, {r['y']:.4g}) Region {r['region']}: L = "
                                                       f"{r['ocp_value']:.6g} < J = {r['J_closed_loop']:.6g}"
                                                       for r in short[:3]))
    if below:
        w = max(below, key=lambda r: r["ocp_value"] - r["J_closed_loop"])
        st = Status.REFUTED
        detail = (f"closed loop against the OCP value (evader's best straight line, pursuer's best reply): {summary}. "
                  f"At ({w['x']:.4g}, {w['y']:.4g}) (Region {w['region']}) J(Pi_P(Ve), Gamma_P(Ve)) = {w['J_closed_loop']:.6g} "
                  f"but the evader can force {w['ocp_value']:.6g} on a straight line (against Pi_P(Ve) itself that line "
                  f"gives: {w['J_pi_ve_vs_best_line']}): Gamma_P(Ve) is not the evader's best reply there, so J is not the value")
        out.erratum(
            kind="false", location="Proposition 1",
            printed="V(x(t_s)) = J(x(t_s), Pi_P(Ve), Gamma_P(Ve)) for an evader at constant Ve",
            derived=(f"at ({w['x']:.4g}, {w['y']:.4g}) (Region III of P({v:g})) J = {w['J_closed_loop']:.6g}, but an evader "
                     f"on one straight line forces {w['best_reply_scan']:.6g} against the pursuer's best reply"),
            detail=("the closed-loop J is simulated exactly; the bound is the pursuer's best rotate-then-straight reply to the "
                    "line by a dense closed-form scan (no solver), matching IPOPT, and the unstructured OCP finds no faster "
                    "reply. The proof's step 'Gamma_P(Ve) is optimal for the evader' fails where the partition's Region III "
                    "play is not optimal (see partition-ocp, universal-surface); in Regions I and II no straight line forces more than J "
                    "(proposition-1-corrected)."))
    else:
        # a lower bound counts one way: only a line forcing more than J (confirmed) refutes; one below J decides nothing
        st = Status.VERIFIED if agree == len(rows) else Status.FAILED
        detail = (f"closed loop against the OCP value: {summary}"
                  + ("" if agree == len(rows) else "; undecided where the line does not reach J or is not confirmed"))
    out.method("closed-loop-vs-ocp", st, detail)
    _proposition_1_reply_bound(out, p, v, Sy, below, ctx)
    _closed_loop_vs_hji(out, p, v, X, Y, play.capture_time, [s[0] for s in states], ctx)
    return out


def _proposition_1_reply_bound(out: Outcome, p, v: float, Sy: Synthesis, confirmed: list, ctx: Context) -> None:
    """``reply-bound-witness``: the confirmed states where a straight line forces more than ``J``, re-proven in Arb
    (:mod:`verify.paper.certify.reply`), the erratum's witness (the largest excess) first.

    ``J(Pi_P(Ve), Gamma_P(Ve))`` is enclosed from its closed form, the synthesis' Region III value (rotate in place
    until aligned, then straight along the US, against the evader's strategy;
    :func:`~verify.paper.certify.reply.synthesis_value_enclosure`), which the exact closed loop reproduces
    (``closed-loop-vs-synthesis``); the simulated ``J`` must lie within 1e-8 (1 + J) of the enclosure, else the
    state is undecided. The margin is small here (about 0.01), so the bound must be, and is, tight.
    """
    import time
    from verify.paper.certify.reply import record_witness_method, synthesis_value_enclosure, witness_method
    t0 = time.perf_counter()
    ex = p.exact()
    cands = []
    for r in sorted(confirmed, key=lambda r: -(r["ocp_value"] - r["J_closed_loop"]))[: ctx.samples(4, 2, 12)]:
        enc = synthesis_value_enclosure(Sy, ex, r["x"], r["y"])
        c = {"state": (r["x"], r["y"]), "alpha": r["ocp_alpha"], "speed": v, "ocp_bound": r["ocp_value"],
             "claimed": enc["value"], "reason": enc["reason"],
             "claimed_label": f"J = {enc['how']}; the simulated J = {r['J_closed_loop']!r}" if enc["how"] else None}
        J = r["J_closed_loop"]
        if c["claimed"] is not None and abs(float(c["claimed"].mid()) - J) > 1e-8 * (1 + abs(J)):
            c.update(claimed=None, reason=f"the simulated J = {J!r} differs from the closed form "
                                          f"{c['claimed'].str(12, radius=True)} by more than 1e-8 (1 + J)")
        cands.append(c)
    w = witness_method(p, cands, max_boxes=ctx.samples(20_000, 5_000, 100_000))
    out.method("reply-bound-witness", *record_witness_method(out, w, {"speed": v, "seconds_in_all": round(time.perf_counter() - t0, 4)}))


def _closed_loop_vs_hji(out: Outcome, p, v: float, X, Y, J, regions, ctx: Context) -> None:
    """``closed-loop-vs-hji``: the closed-loop ``J(Pi_P(V), Gamma_P(V))`` against the HJI value (issue 10's reference,
    independent of the synthesis) within its error bar, at ``V = Ve`` and at ``V = Ve_max`` (Proposition 1 holds for any
    constant speed); a disagreement counts beyond three error bars, the rule of ``value-hji``."""
    from verify.paper.game.reference import FAMILY_NAMES, ValueReference
    cases = {}
    for speed in dict.fromkeys((v, p.Ve_max)):
        if speed == v:
            Js, names = np.asarray(J, float), list(regions)
        else:
            play = simulate(p, PartitionStrategy(p, speed), EvaderStrategy(p, speed), X, Y)
            Js = np.where(play.captured, play.capture_time, np.nan)
            names = [FAMILY_NAMES.get(int(c), str(int(c))) for c in Synthesis.from_params(p, speed).value(X, Y).family]
        R = ValueReference.solve(p, speed, ctx.depth)
        ref = R.value(X, Y)
        rows, by = [], {}
        for i, name in enumerate(names):
            d = by.setdefault(name, {"n": 0, "within": 0, "beyond": 0, "outside_box": 0})
            if not (np.isfinite(ref.hji[i]) and np.isfinite(Js[i])):
                d["outside_box"] += 1
                continue
            z = abs(Js[i] - ref.hji[i]) / ref.hji_error[i]
            d["n"] += 1
            d["within"] += bool(z <= 1)
            d["beyond"] += bool(z > 3)
            rows.append({"region": name, "x": float(X[i]), "y": float(Y[i]), "J": float(Js[i]), "hji": float(ref.hji[i]),
                         "hji_error": float(ref.hji_error[i]), "beyond_3_bars": bool(z > 3)})
        cases[f"V={speed:g}"] = {"speed": speed, "grids": [f.spec.h for f in R.fields], "by_region": by, "states": rows}
    out.evidence["closed_loop_vs_hji"] = cases
    beyond = sum(d["beyond"] for c in cases.values() for d in c["by_region"].values())
    all_within = all(d["within"] == d["n"] for c in cases.values() for d in c["by_region"].values())
    parts = []
    for label, c in cases.items():
        gaps = [r["hji"] - r["J"] for r in c["states"]]
        med = float(np.median([r["hji_error"] for r in c["states"]])) if c["states"] else float("nan")
        regs = ", ".join(f"{k}: {d['within']}/{d['n']} within one bar, {d['beyond']} beyond three"
                         + (f", {d['outside_box']} outside the box" if d["outside_box"] else "")
                         for k, d in c["by_region"].items())
        parts.append(f"{label} (h = {c['grids']} l): {regs}; HJI - J in [{min(gaps, default=0):+.3g}, "
                     f"{max(gaps, default=0):+.3g}], median bar {med:.2g}")
    compared = all(c["states"] for c in cases.values())   # a speed with no state inside the HJI box decides nothing
    st = Status.REFUTED if beyond else Status.VERIFIED if all_within and compared else Status.FAILED
    max_line = max((r["ocp_value"] - r["J_closed_loop"] for r in out.evidence.get("evader_forces_more", [])), default=0.0)
    note = (f"; the straight-line counterexample of closed-loop-vs-ocp (the line forces up to {max_line:.2g} more than J "
            f"at V = {v:g}) lies inside the bars there, so the HJI value neither confirms nor contradicts it"
            if max_line > 0 else "")
    out.method("closed-loop-vs-hji", st, "J(Pi_P(V), Gamma_P(V)) against the HJI value: " + "; ".join(parts) + note
               + ("; J lies below the value beyond three error bars: Gamma_P(V) is not the evader's best reply there"
                  if beyond else ""))


# ----- Proposition 1, corrected ------------------------------------------------------------------------
#: the families of the synthesis the corrected Proposition 1 holds on: Region I (straight) and Region II (rotate, then
#: straight, below the TS); Region III (and the US) is where the straight-line evader of proposition-1 forces more
CORRECTED_FAMILIES = {1: "I", 3: "II"}


def bracket_verdicts(rows, tol_lower: float = LINE_TOL, tol_upper: float = 0.02) -> dict:
    """The three decisions of ``proposition-1-corrected`` from per-state rows (pure: testable on synthetic rows).

    Each row has ``J`` (the exact closed loop ``J(Pi_P(Ve), Gamma_P(Ve))``), ``lower`` (``L``: the evader's best
    committed straight line against the pursuer's best reply, a lower bound on ``V``), ``upper`` (``U``: the latest
    capture the strongest evaders searched force against the best of the sampled pursuer feedbacks, ``None`` if one
    escaped), ``hji`` and ``hji_error`` (``None`` outside the HJI box). A lower bound counts one way: ``L > J + tol``
    refutes ``J = V``, ``L < J - tol`` is consistent and decides nothing. ``U`` bounds ``V`` only as far as the
    evader search goes, so ``U < J`` refutes nothing and ``U > J + tol_upper`` leaves the upper side undecided.
    ``tol_lower`` is relative (``tol (1 + J)``); ``tol_upper`` absolute (the sampled loop's ``2 dt``; a row's own
    ``upper_tol`` replaces it where that row's ``U`` was computed with a finer hold).

    Returns ``{"lower": (status, counts), "upper": ..., "hji": ..., "decided_equal": [...], "widths": [...]}``.
    """
    lo = {"agree": [], "below": [], "above": []}
    up_ok, up_bad = [], []
    h_within, h_mid, h_beyond, h_out = [], [], [], []
    decided, widths = [], []
    for r in rows:
        J = r["J"]
        v = line_bound_verdict(J, r["lower"], tol_lower)
        lo[v].append(r)
        u = r["upper"]
        upper_ok = u is not None and math.isfinite(u) and u <= J + r.get("upper_tol", tol_upper)
        (up_ok if upper_ok else up_bad).append(r)
        if v == "agree" and upper_ok:
            decided.append(r)
            widths.append(max(u - r["lower"], 0.0))
        if r.get("hji") is None or r.get("hji_error") is None or not (r["hji_error"] > 0):
            h_out.append(r)
            continue
        z = abs(J - r["hji"]) / r["hji_error"]
        (h_within if z <= 1 else h_beyond if z > 3 else h_mid).append(r)
    st_lo = Status.REFUTED if lo["above"] else Status.VERIFIED if rows else Status.FAILED
    st_up = Status.VERIFIED if rows and not up_bad else Status.FAILED
    st_h = (Status.REFUTED if h_beyond else Status.VERIFIED if h_within and not h_mid and not h_out else Status.FAILED)
    return {"lower": (st_lo, lo), "upper": (st_up, (up_ok, up_bad)), "hji": (st_h, (h_within, h_mid, h_beyond, h_out)),
            "decided_equal": decided, "widths": widths}


def corrected_states(p, v: float, ctx: Context):
    """States of Regions I and II of ``P(v)`` for ``proposition-1-corrected``: value-bounds' states
    (:func:`~verify.paper.claims.value.bounds_states`: on the y-axis below ``y_c``, in Regions I and II from the HJI lattice,
    beside the DS) restricted to the two families, with the HJI fields and orders they are read on."""
    from verify.paper.game import hji
    from verify.paper.game.reference import hji_states
    from verify.paper.claims.value import _lattice_step, bounds_states
    fields = hji.solve_sequence(p, v, hji.reference_depth(p, v, ctx.depth))
    lx, ly = hji_states(p, v, _lattice_step(ctx))
    fam = Synthesis.from_params(p, speed=v).value(lx, ly).family
    _, _, orders = hji.group_extrapolation(hji.extrapolate(fields, lx, ly), fam, None)
    rng = np.random.default_rng(ctx.seed + 41)
    states = bounds_states(p, v, (lx, ly), fam, hji.extrapolate(fields, lx, ly).reached, rng, ctx.samples(6, 3, 12))
    xs, ys = np.array([s[1] for s in states]), np.array([s[2] for s in states])
    keep = np.isin(Synthesis.from_params(p, speed=v).value(xs, ys).family, list(CORRECTED_FAMILIES))
    return [s for s, k in zip(states, keep) if k], fields, orders


def _refine_upper(p, v: float, fields, orders, ctx: Context, rows: list, dt: float, halvings: int = 2) -> list:
    """Replay the upper bound, with the hold halved up to ``halvings`` times, at the captured rows whose ``U`` exceeds
    ``J + 2 dt``; a row keeps the finest replay and its tolerance ``2 dt'`` (``upper_tol``). A sampled pursuer's
    lateness shrinks with its hold where it is a sampling effect, and stays where ``J`` is not what the evaders allow.
    Returns one line per replayed state (``(x, y): U - J at each hold``)."""
    from verify.paper.claims.value import _bounds_for_speed
    late = [r for r in rows if math.isfinite(r["J"]) and not (r["upper"] is not None and r["upper"] <= r["J"] + 2 * dt)]
    notes = {id(r): [] for r in late}
    hold = dt
    for _ in range(halvings):
        if not late:
            break
        hold /= 2
        states = [(r["kind"], r["x"], r["y"]) for r in late]
        again, info = _bounds_for_speed(p, v, fields, states, orders, ctx, general=False, hold=hold)
        still = []
        for r, b in zip(late, again):
            r["upper"], r["upper_tol"], r["upper_hold"] = b["upper"], 2 * info["dt"], info["dt"]
            notes[id(r)].append(f"dt = {info['dt']:g}: U - J = " + (f"{b['upper'] - r['J']:+.3g}" if b["upper"] is not None
                                                                   else "no capture"))
            if not (b["upper"] is not None and b["upper"] <= r["J"] + 2 * info["dt"]):
                still.append(r)
        late = still
    return [f"({r['x']:.3f}, {r['y']:.3f}): " + ", ".join(notes[id(r)]) for r in rows if id(r) in notes]


claim("proposition-1-corrected", "Proposition 1 where it holds: Regions I and II", "Proposition 1 (corrected)",
      "Changed against the paper: Regions I and II of P(Ve) only (not Region III nor the US, where a straight-line evader "
      "forces a later capture), and the value equality as a numerical two-sided bracket. Against an evader at constant "
      "Ve, at sampled states of Regions I and II: no evader committed to a straight line forces a later capture than "
      "J = J(Pi_P(Ve), Gamma_P(Ve)) against the pursuer's best reply (lower bound L <= J + 1e-5 (1 + J)); the strongest "
      "evaders searched force no later capture than J + 2 dt against the best sampled-data pursuer feedback (upper "
      "estimate U, a bound on V only as far as the search goes); and J agrees with the HJI value within one error bar. "
      "Where L reaches J, V lies in [L, U] with J, so |J - V| <= U - L; beside the DS the committed line stays below J "
      "and only the HJI value speaks for J = V. Not shown: that Pi_P(Ve) guarantees J against every evader.",
      CORRECTED, depends=("table-1", "value-hji"), requires_capture=True, corrects="proposition-1",
      methods=("lower-bound-lines", "upper-bound-feedback", "hji-within-bars"), expected=Status.VERIFIED,
      expected_reason=("on value-bounds' 17 states of Regions I and II of P(0.3) no straight line forces more than J (it "
                       "reaches J at 14, falls short beside the DS at 3), the best sampled pursuer captures by J + 2 dt "
                       "(at (0.375, 3.125) l next to the axis only with the hold halved: U - J = 0.021 at dt = 0.01, "
                       "0.002 at dt = 0.005, a sampling effect) and the HJI value agrees within one bar at all 17"),
      cost=10,
      general=True, expect="lower-bound-lines=verified upper-bound-feedback=verified hji-within-bars=verified")


@check("proposition-1-corrected")
def proposition_1_corrected(ctx: Context) -> Outcome:
    """Proposition 1 where it holds: Regions I and II of ``P(Ve)``, bracketed by a lower and an upper bound and the HJI value.

    The same machinery as ``proposition-1`` and ``value-bounds``: ``J`` by the exact closed loop
    (:func:`~verify.paper.game.play.simulate`), ``L`` and ``U`` by value-bounds' ``_bounds_for_speed`` (best
    committed straight line against the best reply; three sampled-data pursuer feedbacks against the strongest
    evaders searched), the HJI value extrapolated over three grids with its error bar.
    """
    from verify.paper.claims.value import _bounds_for_speed
    out = Outcome()
    p = ctx.params
    v = p.Ve
    states, fields, orders = corrected_states(p, v, ctx)
    if not states:
        out.method("lower-bound-lines", Status.FAILED, f"no sampled state of Regions I or II of P({v:g}) inside the HJI box")
        return out
    xs, ys = np.array([s[1] for s in states]), np.array([s[2] for s in states])
    play = simulate(p, PartitionStrategy(p, v), EvaderStrategy(p, v), xs, ys)
    bounds, info = _bounds_for_speed(p, v, fields, states, orders, ctx, general=False)
    # the upper bound's pursuit law drives general arcs in the sampled loop (forward speed and turn rate both non-zero):
    # some of its games, against Gamma_P(Ve), are played again hold by hold by solve_ivp (verify.paper.game.crosscheck)
    from verify.paper.game import PursuitStrategy
    from verify.paper.game.crosscheck import cross_check_sampled
    from verify.paper.game.play import reduced_evader
    off = np.flatnonzero(np.abs(xs) > 1e-6 * p.l)     # off the axis, where the law turns and drives at once
    off = off if off.size else np.arange(xs.size)
    pick = off[np.unique(np.linspace(0, off.size - 1, min(off.size, ctx.samples(1, 1, 3))).round().astype(int))]
    arcs = cross_check_sampled(p, PursuitStrategy(p).controls, reduced_evader(EvaderStrategy(p, v).direction), xs[pick],
                               ys[pick], v, info["dt"], info["t_max"])
    rows = []
    for b, J, cap, end in zip(bounds, play.capture_time, play.captured, play.ended_by):
        rows.append({**b, "region": b["family"], "J": float(J) if cap else math.inf, "J_ended_by": str(end)})
    uncaught = [r for r in rows if not math.isfinite(r["J"])]
    tol_u = 2 * info["dt"]
    refined = _refine_upper(p, v, fields, orders, ctx, rows, info["dt"])
    d = bracket_verdicts([r for r in rows if math.isfinite(r["J"])], LINE_TOL, tol_u)
    st_lo, lo = d["lower"]
    st_up, (up_ok, up_bad) = d["upper"]
    st_h, (hw, hm, hb, ho) = d["hji"]
    if uncaught:
        st_lo = st_lo if st_lo is Status.REFUTED else Status.FAILED
    if not arcs["agree"] and st_up is Status.VERIFIED:   # the sampled loop's arcs are not reproduced: U is in doubt
        st_up = Status.FAILED
    out.evidence.update({
        "speed": v, "states": rows, "runs": info, "grids": [f.spec.h for f in fields], "sampled_arc_integration": arcs,
        "tolerances": {"lower": f"|L - J| <= {LINE_TOL:g} (1 + J): the line's best reply is converged to ~1e-7",
                       "upper": f"U <= J + {tol_u:g} (2 dt, the sampled loop's resolution)",
                       "hji": "|J - HJI| <= one error bar agrees; beyond three refutes; between: undecided"},
        "decided_equal": [{"x": r["x"], "y": r["y"], "region": r["region"], "J": r["J"], "lower": r["lower"],
                           "upper": r["upper"]} for r in d["decided_equal"]],
        "max_bracket_width_where_decided": max(d["widths"], default=None),
        "reading": ("L <= V always (up to the optimality of the pursuer's reply); V <= U only as far as the evader search "
                    "found the worst evader; where L reaches J and U <= J + 2 dt, |J - V| <= U - L"),
    })

    def regs(rs):
        return ", ".join(f"{n}: {sum(r['region'] == n for r in rs)}" for n in CORRECTED_FAMILIES.values())
    short = lo["below"]
    out.method("lower-bound-lines", st_lo,
               f"{len(rows)} states of Regions I and II of P({v:g}) ({regs(rows)}): the evader's best committed straight "
               f"line forces more than J(Pi_P(Ve), Gamma_P(Ve)) at {len(lo['above'])}"
               + (f" (worst L - J = {max(r['lower'] - r['J'] for r in lo['above']):.3g})" if lo["above"] else "")
               + f"; it reaches J (|L - J| <= {LINE_TOL:g} (1 + J)) at {len(lo['agree'])} ({regs(lo['agree'])})"
               + (f" and falls short at {len(short)} ({regs(short)}; by up to {max(r['J'] - r['lower'] for r in short):.3g}, "
                  f"at {', '.join(r['kind'] for r in short[:4])}): a lower bound below J is consistent with J = V and no "
                  "confirmation of it" if short else "")
               + (f"; {len(uncaught)} closed-loop play(s) not captured ({[r['J_ended_by'] for r in uncaught][:3]}): undecided"
                  if uncaught else ""))
    worst_up = max((r["upper"] - r["J"] for r in up_ok), default=float("nan"))
    out.method("upper-bound-feedback", st_up,
               f"against {info['straight_line_headings']} straight lines, the HJI evader, Gamma_P(Ve) and the lower bound's "
               f"line, the best of three sampled-data pursuers (dt = {info['dt']:g}: Pi_P({v:g}) with a US band, the "
               f"HJI-gradient pursuer, pursuit) captures by J + 2 dt at {len(up_ok)} of {len(rows) - len(uncaught)} "
               f"states (largest U - J {worst_up:+.3g})"
               + (f"; {len(refined)} state(s) where U > J + {tol_u:g} at dt = {info['dt']:g} were replayed with the hold "
                  f"halved: {refined}" if refined else "")
               + (f"; later or never at {[(round(r['x'], 3), round(r['y'], 3), r['upper']) for r in up_bad[:4]]}: undecided "
                  "(U is an upper estimate, not a bound against every evader)" if up_bad else "")
               + ". This bounds V from above only as far as the evader search goes: a guarantee of Pi_P(Ve) against "
                 "every evader is not computed"
               + f". The sampled loop's arcs, cross-checked: the pursuit law against Gamma_P(Ve) from {arcs['games']} "
                 f"state(s), {arcs['general_arcs']} of {arcs['holds']} holds general arcs (nu and omega non-zero), each "
                 f"hold integrated by solve_ivp: capture times "
               + (f"agree to {arcs['max_difference']:.2g} ({arcs['tolerance']})" if arcs["agree"] else
                  f"differ (largest {arcs['max_difference']}; {arcs['tolerance']}): the sampled loop is not reproduced, "
                  "so U is undecided"))
    out.method("hji-within-bars", st_h,
               f"J against the HJI value (h = {[f.spec.h for f in fields]} l): within one error bar at {len(hw)}, between "
               f"one and three at {len(hm)}, beyond three at {len(hb)}, outside the HJI box at {len(ho)}"
               + (f"; median bar {float(np.median([r['hji_error'] for r in hw + hm + hb])):.2g}" if hw + hm + hb else ""))
    n_dec = len(d["decided_equal"])
    out.evidence["summary"] = (f"J = V decided to within U - L <= {max(d['widths'], default=float('nan')):.3g} at {n_dec} of "
                               f"{len(rows)} states (where L reaches J and U <= J + {tol_u:g}); elsewhere the HJI value "
                               "alone speaks for it")
    return out


# ----- key figures for the claim atlas (verify.paper.atlas) ---------------------------------------------------------------
@key_figure("corollary-1", "Omega's area at Ve", "l^2")
def _omega_area(evidence, params):
    """The area of Omega (states where Pi_P(Ve) captures strictly earlier) at the game's Ve, all quadrants."""
    rows = [r for r in evidence.get("speeds", []) if math.isclose(r.get("Ve", math.nan), params.Ve, rel_tol=1e-12)]
    return rows[0]["area_omega_x4"] / params.l ** 2 if rows and rows[0].get("area_omega_x4") is not None else None


@key_figure("theorem-1", "time saved by Pi_P(Ve)", "l/Vp")
def _time_saved(evidence, params):
    """How much earlier Pi_P(Ve) captures than Pi_P(Ve_max) in Theorem 1's scenario."""
    t = evidence.get("time_saved")
    return None if t is None else t * params.Vp_max / params.l

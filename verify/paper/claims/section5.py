"""Checks of Section 5 by exact closed-loop simulation (issue 5): Theorem 1, Proposition 2, Corollary 1 (Proposition 1:
:mod:`.proposition1`).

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

from verify.paper.game import Partition
from verify.paper.game.crosscheck import CrossCheck, cross_check, games_of
from verify.paper.game.sampling import polar_coverage, polar_grid
from verify.paper.game.play import Match, simulate_matches, simulate_one
from verify.paper.game.strategies import (DegradingSpeed, EvaderStrategy, InstantaneousPartitionStrategy, PartitionStrategy)
from verify.core import Context, HypothesisNotMet, Outcome, Status, check, key_figure
from verify.paper.claims._spec import SEC5, claim

__all__ = ["region_margins", "section5_speeds", "between_partitions"]

#: capture times closer than this (relative) count as equal: the simulator's accuracy with integrated segments
J_TOL = 1e-9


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
      general=True, sampled=("independent-integration",),   # exact-simulation: the one scenario, a witness
      expect="exact-simulation=verified independent-integration=verified",
      samples="independent-integration=2",
      tolerance={
          "independent-integration": {
              "replay": "1e-08",
          },
      })


@check("theorem-1")
def theorem_1(ctx: Context) -> Outcome:
    """From ``q1`` with the evader at constant ``Ve`` playing ``Gamma_P(Ve)``: ``J(Pi_P(Ve)) < J(Pi_P(Ve_max))``.

    Theorem 1 is an existence statement: where the given ``q1`` does not lie in ``R_S' - R_S`` a scenario that
    does is searched (:func:`theorem_1_scenario`); an empty region skips the claim with the reason."""
    from verify.paper.figures import Theorem1Plays, theorem1_figure  # lazy: the figures load matplotlib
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
                   "is then not cross-checked, which leaves the theorem undecided", samples=0)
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
                   f"{r_vm:.10g}" + ("" if cc.all_agree else "; the two integrators do not agree on the scenario"),
                   samples=len(cc.rows), tolerance={"replay": cc.rel_tol})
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
      general=True, cost=15, sampled=("exact-simulation-grid",), expect="exact-simulation-grid=verified",
      samples="exact-simulation-grid=14398|quick=576",
      tolerance={
          "exact-simulation-grid": {
              "J": "1e-09",
              "replay": "1e-08",
          },
      },
      coverage={
          "exact-simulation-grid": {
              "bearings": "-3.119776038:3.076142807|quick=-3.043417883:2.847068342",
              "bearing_arc": "6.195918845|quick=5.890486225",
              "radii": "1.02:4",
              "speeds": "0.1,0.2,0.3,0.4,0.5|quick=0.15,0.3,0.45",
          },
      })


@check("proposition-2")
def proposition_2(ctx: Context) -> Outcome:
    """For constant ``Ve``: ``J(Pi_P(Ve), Gamma_P(Ve)) <= J(Pi_P(Ve_max), Gamma_P(Ve))`` on a dense grid at several speeds."""
    out = Outcome()
    p = ctx.params
    n_r, n_phi = ctx.samples(40, 12), ctx.samples(72, 16)
    X, Y = polar_grid(p.l, n_r, n_phi)
    speeds = section5_speeds(p, ctx.samples(5, 3))
    rows, violations, worst, worst_bad = [], [], None, None
    judged: list = []   # (speed, x, y) of the pairs compared: the coverage is what was judged, not what was asked
    pairs = _pair_plays(p, [(v, X, Y) for v in speeds])
    for k, (v, ((_, a), (_, b))) in enumerate(zip(speeds, pairs)):
        ok = a.captured & b.captured
        if ok.any():
            judged.append((v, X[ok], Y[ok]))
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
               + ("" if cc.all_agree else "; the exact simulation is not reproduced on these games: undecided"),
               samples=sum(r["both_captured"] for r in rows),   # the pairs compared: both runs captured
               tolerance={"J": J_TOL, "replay": cc.rel_tol},
               coverage=polar_coverage(p.l, np.concatenate([j[1] for j in judged] or [X[:0]]),
                                       np.concatenate([j[2] for j in judged] or [Y[:0]]), [j[0] for j in judged]))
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
      general=True, cost=20, sampled=("exact-simulation-area", "degrading-evader"),
      expect="exact-simulation-area=verified degrading-evader=verified",
      samples="exact-simulation-area=6506|quick=471 degrading-evader=51|quick=14",
      tolerance={
          "degrading-evader": {
              "replay": "1e-08",
          },
      })


# ----- Corollary 1 -----------------------------------------------------------------------------------
@check("corollary-1")
def corollary_1(ctx: Context) -> Outcome:
    """The set ``Omega`` (start in ``R_S' - R_S``, constant ``Ve``, ``Pi_P(Ve)`` strictly faster) has positive area."""
    from verify.paper.figures import OmegaMaps, omega_map_figure  # lazy: the figures load matplotlib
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
                  "area is undecided"), samples=sum(r["states_in_between"] for r in rows))   # the cells simulated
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
    replay_tol = max((cc.rel_tol for _, cc, _ in checks), default=None)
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
                                                                 "so this method decides nothing and is not counted"),
               samples=sum(r_["states"] for r_ in rows),
               tolerance=None if replay_tol is None else {"replay": replay_tol})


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

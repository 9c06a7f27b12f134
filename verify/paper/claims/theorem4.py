"""Theorem 4: capture from everywhere iff ``rho_v < |tan S| / rho_d`` (issue 3).

The boundary itself (the phase diagram, :func:`verify.paper.game.phase.barrier_phase_diagram`), capture from every
sampled state where the barrier is open (exact and sampled-data play against several evader classes), escape behind a
closed barrier (the support-line evader of :mod:`verify.paper.game.escape`, its viability inequality and its runs),
capture from the region contiguous to the UP, and the HJI capture basin (:func:`capture_basin`).
"""
from __future__ import annotations

import math

import numpy as np

from verify.paper.game import (EvaderStrategy, PartitionStrategy, PursuitStrategy, SingularSurfaces,
                               hji)
from verify.paper.game.escape import (RadialEvader, SupportLineEvader, escape_margin, margin_rate_lower_bound,
                                      support_margin)
from verify.core.coverage import span
from verify.paper.game.phase import barrier_phase_diagram
from verify.paper.game.play import (Match, play_sampled_matches, reduced_evader, rotation_limited_hold, simulate_matches,
                                    straight_evader)
from verify.paper.game.sampling import polar_coverage, polar_grid
from verify.paper.game.strategies import USPursuitPursuer
from verify.paper.game.tracking import TrackingPursuer, rotation_upper_bound
from verify.paper.certify.tracking import tracking_hypotheses
from verify.paper.game.symmetry import MIRROR_TOL, controls_mirror, mirror_states
from verify.paper.params import GameParameters, barrier_closes
from verify.core import Context, Outcome, Status, check
from verify.paper.claims._power import record_power, smallest_detected
from verify.paper.claims._spec import APPA, claim

__all__ = ["capture_basin", "escape_games", "BASIN_PAIRS", "CLOSED_PAIRS"]


claim("theorem-4", "Capture from everywhere", "Theorem 4",
      "Capture from everywhere iff rho_v < |tan S| / rho_d.",
      APPA, depends=("lemma-7",),
      scope={"table-1-stall": (
          "capture is checked with the fastest of several pursuers, among them ones that do not stall (Table 1's law "
          "with the pursuit law beside the y-axis, the pursuit law), not with Table 1's law as a feedback alone, which "
          "stalls on the universal surface")},
      methods=("phase-diagram", "capture-by-simulation", "capture-open-side",
                                           "escape-viability", "escape-closed-side", "capture-closed-side",
                                           "hji-capture-basin", "strategy-mirror"), expected=Status.VERIFIED,
      expected_reason=("numerical on both sides: the boundary, capture of every evader class from every sampled start at "
                       "the open pairs (next to the boundary, at (rho_v, rho_d) = (0.8, 0.9), by the tracking pursuer, "
                       "whose continuous-time guarantee is proven, where Pi_P with the pursuit law leaves Gamma_P and "
                       "the support-line evader uncaptured within its horizon), escape of the support-line evader behind "
                       "a closed barrier (with its margin bound), capture from the region contiguous to the UP, and the "
                       "HJI basin"),
      general=True, cost=40, sampled=("phase-diagram", "capture-by-simulation", "capture-open-side", "escape-viability",
                                      "escape-closed-side", "capture-closed-side", "hji-capture-basin", "strategy-mirror"),
      expect="phase-diagram=verified capture-by-simulation=verified capture-open-side=verified "
             "escape-viability=verified escape-closed-side=verified capture-closed-side=verified "
             "hji-capture-basin=verified strategy-mirror=verified",
      samples="phase-diagram=160801|quick=6561 capture-by-simulation=2016|quick=144 capture-open-side=1680|quick=448 escape-viability=91821|quick=42664 escape-closed-side=488|quick=88 capture-closed-side=348|quick=60 hji-capture-basin=3394|quick=702 strategy-mirror=3280",
      power={
          "phase-diagram": {
              "boundary rho_v = tan(S)/rho_d scaled up": "0.0001241|quick=0.001334",
              "boundary rho_v = tan(S)/rho_d scaled down": "4.532e-05|quick=0.003924",
          },
      },
      tolerance={
          "strategy-mirror": {
              "mirror": "2e-12",
          },
      },
      coverage={
          "phase-diagram": {
              "rho_v": "0.02:0.98",
              "rho_d": "0.02:1",
          },
          "capture-by-simulation": {
              "bearings": "-3.097959422:3.01069296|quick=-3.01069296:2.748893572",
              "bearing_arc": "6.108652382|quick=5.759586532",
              "radii": "1.02:4",
          },
          "capture-open-side": {
              "bearings": "-3.01069296:2.748893572|quick=-2.945243113:2.552544031",
              "bearing_arc": "5.759586532|quick=5.497787144",
              "radii": "1.02:4",
          },
          "escape-closed-side": {
              "bearings": "-3.043417883:2.847068342|quick=-2.945243113:2.552544031",
              "bearing_arc": "5.890486225|quick=5.497787144",
              "radii": "1.02:4",
          },
          "capture-closed-side": {
              "bearings": "-3.062202546:3.141592654|quick=-2.864187137:3.141592654",
              "bearing_arc": "3.696403687",
              "radii": "1.005:1.15197479|quick=1.005:1.119313725",
          },
          "strategy-mirror": {
              "relations": "12",
          },
      })


@check("theorem-4")
def theorem_4(ctx: Context) -> Outcome:
    """Theorem 4 on both sides of its boundary: the boundary itself (phase diagram), capture from every sampled state
    where the barrier is open (exact and sampled-data play against several evader classes), escape behind a closed
    barrier (the support-line evader, its viability inequality and its runs) and capture from the region contiguous
    to the UP, and the HJI capture basin."""
    out = Outcome()
    pd = barrier_phase_diagram(ctx.samples(401, 81), smallest_detected)
    RV, RD, closes = pd.pop("arrays")
    from verify.paper.figures import PhaseDiagram, phase_diagram_figure  # lazy: the figures load matplotlib
    out.figures.append(ctx.save_figure(phase_diagram_figure(ctx.params, PhaseDiagram(RV, RD, closes)), "phase_diagram",
                                            caption="Theorem 4 / Lemma 7: where the barrier closes over (rho_v, rho_d) (red: the evader can escape), the boundary rho_v = tan(S)/rho_d, and the paper's example."))
    out.evidence["phase_diagram"] = pd
    power = record_power(out, "phase-diagram", pd.pop("power"))
    out.method("phase-diagram", Status.VERIFIED if pd["disagree"] == 0 else Status.REFUTED,
               f"{pd['agree']} grid points: rho_v >= tan(S)/rho_d exactly where the barrier segment reaches the y-axis "
               f"(the TS vanishes); {pd['disagree']} disagree; power: the boundary displaced by "
               + " / ".join(f"{v:.1e}" if v is not None else "-" for k, v in power.items() if k.startswith("boundary"))
               + " (up / down, relative) is detected", samples=pd["agree"] + pd["disagree"],
               coverage={"rho_v": span(RV), "rho_d": span(RD)})
    _capture_by_simulation(out, ctx)
    _capture_open_side(out, ctx)
    _escape_viability(out, ctx)
    _closed_side(out, ctx)
    _capture_basin_by_hji(out, ctx)
    _strategy_mirror(out, ctx)
    return out


def _strategy_mirror(out: Outcome, ctx: Context) -> None:
    """``strategy-mirror``: the pursuers this check plays, at the run's parameters, obey the mirror symmetries of
    Eq. (1) (:func:`verify.paper.game.symmetry.controls_mirror`): the wheels swap under ``x -> -x`` and change sign
    under ``y -> -y``. A law that breaks them on one side only (a sign, an ``abs`` dropped) is otherwise hidden: each
    game takes the fastest capture over several pursuers, and most starts lie on one side of the axis."""
    p = ctx.params
    x, y = mirror_states(p.l, ctx.seed)
    players = {"Pi_P(Ve_max)": PartitionStrategy(p, p.Ve_max), "pursuit law": PursuitStrategy(p),
               "Pi_P + pursuit beside the axis": USPursuitPursuer(p, p.Ve_max)}
    rows, bad, n, relations = {}, [], 0, 0
    tol = MIRROR_TOL * (1 + p.Vp_max)   # the one tolerance: compared with, reported and pinned
    for name, player in players.items():
        res = controls_mirror(player.controls, x, y)
        rows[name] = res
        for mirror, rels in res.items():
            for rel, r in rels.items():
                n += r["n"]
                relations += r["n"] > 0   # a relation that compared no state is not a relation checked
                if not r["max"] <= tol:
                    bad.append(f"{name}, {mirror}: {rel} (off by {r['max']:.3g} at ({r['x']:.4g}, {r['y']:.4g}))")
    # no relation compared (a pursuer without wheels, a mirror dropped): 0.0, and the count of relations says so
    worst_v = max((r["max"] for res in rows.values() for rels in res.values() for r in rels.values()), default=0.0)
    out.evidence["strategy_mirror"] = {"states": int(x.size), "tolerance": tol,
                                       "players": rows, "violated": bad}
    out.method("strategy-mirror", Status.VERIFIED if not bad else Status.REFUTED,
               f"{', '.join(players)} at {x.size} states (a third within 0.05 l of each axis) and their images under "
               "x -> -x (u1 <-> u2) and y -> -y (u -> -u), Eq. (1); largest violation "
               f"{worst_v:.2g} (tolerance {tol:.1e}: the laws fold exactly)"
               + (f"; violated: {'; '.join(bad[:4])}" if bad else ""), samples=n,
               tolerance={"mirror": tol}, coverage={"relations": relations})


def _ratio_params(p0: GameParameters, rv: float, rd: float) -> GameParameters:
    """The game at the ratios ``(rho_v, rho_d)``, in the user's ``l`` and ``Vp_max``."""
    return GameParameters(l=p0.l, b=rd * p0.l, Vp_max=p0.Vp_max, Ve_max=rv * p0.Vp_max, Ve=0.5 * rv * p0.Vp_max, q1=p0.q1)


def _open_pairs(ctx: Context) -> list[tuple[float, float]]:
    """The user's ratios first, then pairs across the open side (one just inside the boundary: rho_v = 0.8 closes at
    rho_d = 0.9375)."""
    p0 = ctx.params
    return [(p0.rho_v, p0.rho_d)] + ctx.pick([(0.3, 0.4), (0.8, 0.9), (0.5, 0.2)], quick=[(0.8, 0.9)])   # quick keeps the pair the verdict hangs on


#: closed pairs of the escape runs (the HJI basin's (0.85, 1) and a fast evader with the paper's rho_d)
CLOSED_PAIRS = ((0.85, 1.0), (0.95, 0.75))


def _closed_pairs(ctx: Context) -> list[tuple[float, float]]:
    """The user's ratios if the barrier closes there, then :data:`CLOSED_PAIRS` (one of them in ``--quick``)."""
    p0 = ctx.params
    own = [(p0.rho_v, p0.rho_d)] if p0.barrier_closes else []
    return own + list(ctx.pick(CLOSED_PAIRS, quick=CLOSED_PAIRS[:0 if own else 1]))


def _counts(a) -> dict:
    return {str(k): int(v) for k, v in zip(*np.unique(np.asarray(a), return_counts=True))}


def _capture_by_simulation(out: Outcome, ctx: Context) -> None:
    """``capture-by-simulation``: the open side with the paper's own pair, ``Pi_P(Ve_max)`` against ``Gamma_P(Ve_max)``,
    in the exact event-driven closed loop, for several ``(rho_v, rho_d)`` with the barrier open. A run that ends
    other than captured (``sliding``, ``t_max``, ``max_events``, ``undefined``) is undecided, never capture."""
    p0 = ctx.params
    rows, missed, starts = [], [], []
    n_r, n_phi = ctx.pick((14, 36), quick=(6, 12), thorough=(20, 48))
    for ve, rd in _open_pairs(ctx):
        q = _ratio_params(p0, ve, rd)
        if q.barrier_closes:
            continue
        X, Y = polar_grid(q.l, n_r, n_phi, r_max=4.0)
        starts.append((X, Y))
        play, = simulate_matches(q, [Match(PartitionStrategy(q, q.Ve_max), EvaderStrategy(q, q.Ve_max), X, Y, t_max=200.0,
                                           max_events=1000)])
        for i in np.flatnonzero(~play.captured)[:5]:
            missed.append({"rho_v": ve, "rho_d": q.rho_d, "x": float(X[i]), "y": float(Y[i]),
                           "ended_by": str(play.ended_by[i]), "t_end": float(play.t_end[i])})
        rows.append({"rho_v": ve, "rho_d": q.rho_d, "states": int(X.size), "against_Gamma": _counts(play.ended_by),
                     "captured": int(play.captured.sum())})
    out.evidence["capture_by_simulation"] = {
        "rows": rows, "not_captured": missed, "pursuer": "Pi_P(Ve_max), exact event-driven closed loop",
        "evader": "Gamma_P(Ve_max) (Eq. (8) from the synthesis gradient)",
        "starts": f"polar grid {n_r} x {n_phi} on l < r <= 4 l, all bearings", "t_max": 200.0}
    games = sum(r["states"] for r in rows)
    caught = sum(r["captured"] for r in rows)
    if not rows:
        out.method("capture-by-simulation", Status.SKIPPED, "no open (rho_v, rho_d) pair to play (the barrier closes)")
        return
    out.method("capture-by-simulation", Status.VERIFIED if caught == games else Status.FAILED,
               f"barrier open, {len(rows)} (rho_v, rho_d) pairs, exact closed loop: Pi_P(Ve_max) captured Gamma_P(Ve_max) "
               f"from {caught} of {games} starts (polar grid {n_r} x {n_phi}, l < r <= 4 l) within t = 200"
               + ("" if caught == games else f"; the rest ended {[m['ended_by'] for m in missed]} (undecided)"),
               samples=games, coverage=_starts_coverage(p0.l, starts))


def _starts_coverage(l: float, starts) -> dict:
    """:func:`~verify.paper.game.sampling.polar_coverage` of the starts ``[(X, Y), ...]`` played over the pairs."""
    return polar_coverage(l, np.concatenate([X for X, _ in starts]), np.concatenate([Y for _, Y in starts]))


def _open_evaders(q: GameParameters) -> dict:
    """The evader classes of the open side (sampled loop): Gamma_P, the distance-greedy radial evader, the support-line
    escape evader and straight lines in four headings (the other four follow by the grid's mirror symmetry)."""
    ev = {"Gamma_P(Ve_max)": reduced_evader(EvaderStrategy(q, q.Ve_max).direction),
          "radial (distance-greedy)": reduced_evader(RadialEvader(q).direction),
          "support-line escape evader": reduced_evader(SupportLineEvader(q).direction)}
    for k in range(4):
        ev[f"straight line {45 * k} deg"] = straight_evader(math.radians(45 * k))
    return ev


def _capture_open_side(out: Outcome, ctx: Context) -> None:
    """``capture-open-side``: with the barrier open, one pursuer that does not stall captures every evader class tried
    from every start, in sampled data (zero-order hold, exact motions per hold). Two are played per pair:
    :class:`USPursuitPursuer` (Pi_P with the pursuit law beside the axis where Pi_P rotates) within ``t_max = 2 (3 l /
    (Vp - Ve) + pi b / Vp)``, and the tracking pursuer (:class:`~verify.paper.game.tracking.TrackingPursuer`, the
    rotate-then-track pursuer as a feedback) where its hypotheses hold and the first left games open, within 1.25
    times its proven continuous-time guarantee from the starts plus one
    (:func:`~verify.paper.game.tracking.rotation_upper_bound`; near the boundary the tracking closes in slowly, so its
    captures can take longer than the fixed horizon). A pair is decided by a pursuer that captured all its games; a
    game not captured by its horizon is undecided."""
    p0 = ctx.params
    n_r, n_phi = ctx.pick((5, 12), quick=(4, 8), thorough=(10, 24))
    rows, names, starts = [], set(), []
    for ve, rd in _open_pairs(ctx):
        q = _ratio_params(p0, ve, rd)
        if q.barrier_closes:
            continue
        X, Y = polar_grid(q.l, n_r, n_phi, r_max=4.0)
        starts.append((X, Y))
        evaders = _open_evaders(q)
        dt = rotation_limited_hold(q, 0.01)
        # twice the straight-chase time from 4 l plus a half turn
        pursuers = [(USPursuitPursuer(q, q.Ve_max), 2.0 * (3.0 * q.l / (q.Vp_max - q.Ve_max) + math.pi * q.b / q.Vp_max))]
        if tracking_hypotheses(q, q.Ve_max, 4.0 * q.l)[0]:
            guarantee = rotation_upper_bound(q, q.Ve_max, X, Y)
            if np.all(np.isfinite(guarantee)):
                pursuers.append((TrackingPursuer.for_hold(q, q.Ve_max, dt), 1.25 * float(np.max(guarantee)) + q.l / q.Vp_max))
        by = {}
        for pu, t_max in pursuers:   # cheapest first: the next pursuer plays only where the last left games open
            plays = play_sampled_matches(q, [Match(pu.controls, e, X, Y) for e in evaders.values()], q.Ve_max, dt=dt,
                                         t_max=t_max)
            names.add(pu.name())
            per = {}
            for name, pl in zip(evaders, plays):
                T = pl.capture_time
                cap = np.isfinite(T) & (T <= t_max)
                per[name] = {"captured": int(cap.sum()), "of": int(X.size),
                             "latest_capture": float(T[cap].max()) if cap.any() else None,
                             "not_captured_from": [(float(X[i]), float(Y[i])) for i in np.flatnonzero(~cap)[:3]]}
            by[pu.name()] = {"t_max": t_max, "evaders": per,
                             "captured": sum(v["captured"] for v in per.values()),
                             "of": sum(v["of"] for v in per.values())}
            if by[pu.name()]["captured"] == by[pu.name()]["of"]:
                break
        best = max(by, key=lambda k: by[k]["captured"])
        rows.append({"rho_v": ve, "rho_d": q.rho_d, "dt": dt, "pursuers": by, "deciding_pursuer": best,
                     "decided": by[best]["captured"] == by[best]["of"]})
    if not rows:
        out.method("capture-open-side", Status.SKIPPED, "no open (rho_v, rho_d) pair to play (the barrier closes)")
        return
    games = sum(r["pursuers"][r["deciding_pursuer"]]["of"] for r in rows)
    caught = sum(r["pursuers"][r["deciding_pursuer"]]["captured"] for r in rows)
    out.evidence["capture_open_side"] = {
        "pursuers": sorted(names), "rows": rows,
        "starts": f"polar grid {n_r} x {n_phi} on l < r <= 4 l, all bearings",
        "loop": "sampled data: both feedbacks held over each dt (rotation-limited hold), exact motions per hold"}
    short = [(r["rho_v"], r["rho_d"], k, v["of"] - v["captured"]) for r in rows if not r["decided"]
             for k, v in r["pursuers"][r["deciding_pursuer"]]["evaders"].items() if v["captured"] < v["of"]]
    how = "; ".join(f"({r['rho_v']:g}, {r['rho_d']:g}): {r['deciding_pursuer']} "
                    f"{r['pursuers'][r['deciding_pursuer']]['captured']}/{r['pursuers'][r['deciding_pursuer']]['of']} "
                    f"(t_max {r['pursuers'][r['deciding_pursuer']]['t_max']:.3g})"
                    + "".join(f", {k} {v['captured']}/{v['of']}" for k, v in r["pursuers"].items()
                              if k != r["deciding_pursuer"]) for r in rows)
    out.method("capture-open-side", Status.VERIFIED if all(r["decided"] for r in rows) else Status.FAILED,
               f"barrier open, {len(rows)} (rho_v, rho_d) pairs, sampled data, the best of the pursuers per pair "
               f"captured from {caught} of {games} starts (polar grid {n_r} x {n_phi} on l < r <= 4 l per pair and "
               f"evader; evaders {', '.join(_open_evaders(_ratio_params(p0, 0.5, 0.5)))}): {how}"
               + ("" if not short else "; undecided (not captured within t_max), as (rho_v, rho_d, evader, games): "
                  + "; ".join(f"({a:g}, {b_:g}, {k}, {n})" for a, b_, k, n in short[:6])), samples=games,
               coverage=_starts_coverage(p0.l, starts))
#: (rho_v, rho_d) pairs on both sides of Theorem 4's boundary (at rho_v = 0.85 the barrier closes for rho_d >= 0.729)
BASIN_PAIRS = ((0.85, 1.0), (0.85, 0.4))


def capture_basin(fields, l: float, horizon: float) -> dict:
    """Whether the HJI backward reachable tube of the capture disc stops growing: the nodes of ``[0, 2 l]^2`` outside
    the disc first reached in the second half of the horizon, on each grid. For a time-invariant game a tube that does
    not grow over an interval never grows again (R(t + d) = Pre_d(R(t))), so a stationary tube with unreached states
    is a bounded capture basin: the states outside it escape."""
    rows = []
    for f in fields:
        X, Y = np.meshgrid(f.x, f.y, indexing="ij")
        box = (np.hypot(X, Y) > l * (1 + 1e-9)) & (X <= 2 * l + 1e-9) & (Y <= 2 * l + 1e-9)
        T = f.T[box]
        reached = np.isfinite(T)
        late = reached & (T > horizon / 2)
        rows.append({"h": f.spec.h, "nodes": int(box.sum()), "reached": int(reached.sum()),
                     "reached_in_second_half": int(late.sum()),
                     "max_first_reach_time": float(T[reached].max()) if reached.any() else None,
                     "basin_radius": float(np.hypot(X[box][reached], Y[box][reached]).max()) if reached.any() else None})
    stationary = all(r["reached_in_second_half"] == 0 and r["reached"] < r["nodes"] for r in rows)
    growing = all(r["reached_in_second_half"] > 0 for r in rows)
    return {"grids": rows, "stationary": stationary, "growing": growing}


def _capture_basin_by_hji(out: Outcome, ctx: Context) -> None:
    """``hji-capture-basin``: Theorem 4's two sides by the level-set solution (independent of the barrier's geometry):
    where the barrier closes the tube of the capture disc stops growing (escape outside it), where it is open the
    tube still grows at the end of the horizon. Two grids (one in ``--quick``, three in ``--thorough``): a tube that
    stalls on a coarse grid only can be the grid's artefact (at rho_v = 0.9 h = 0.1 l stalls although the barrier is
    open)."""
    p0 = ctx.params
    l, Vp = p0.l, p0.Vp_max
    hs = ctx.pick((0.1, 0.05), quick=(0.1,), thorough=(0.1, 0.05, 0.025))
    horizon = 4.0 * l / Vp
    cases = []
    for rv, rd in BASIN_PAIRS:
        specs = [hji.GridSpec(l=l, b=rd * l, Vp=Vp, speed=rv * Vp, h=h * l, x_max=2.5 * l, y_max=2.5 * l,
                              horizon=horizon, snapshot=h * l / Vp) for h in hs]
        cases.append((rv, rd, specs))
    fields = hji.solve_fields([s for *_, specs in cases for s in specs])
    rows, k, agree = [], 0, 0
    for rv, rd, specs in cases:
        b = capture_basin(fields[k:k + len(specs)], l, horizon)
        k += len(specs)
        closes = barrier_closes(rv, rd)   # Theorem 4's condition (Lemma 7), against which the tube is judged
        ok = b["stationary"] if closes else b["growing"]
        agree += ok
        rows.append({"rho_v": rv, "rho_d": rd, "barrier_closes": closes, **b, "agrees_with_theorem_4": ok})
    out.evidence["hji_capture_basin"] = {"pairs": rows, "horizon": horizon, "state_box": "[0, 2 l]^2 outside the disc"}
    desc = "; ".join(f"(rho_v, rho_d) = ({r['rho_v']:g}, {r['rho_d']:g}), barrier {'closed' if r['barrier_closes'] else 'open'}: "
                     + ("tube stationary after t = " + ", ".join(f"{g['max_first_reach_time']:.3g}" for g in r["grids"])
                        + f" of {horizon:g} (basin radius {r['grids'][-1]['basin_radius']:.3g} l; the rest escapes)"
                        if r["stationary"] else
                        "tube still growing at the horizon (" + ", ".join(f"{g['reached_in_second_half']}" for g in r["grids"])
                        + " nodes first reached in its second half)" if r["growing"] else "neither stationary nor growing")
                     for r in rows)
    out.method("hji-capture-basin", Status.VERIFIED if agree == len(rows) else Status.FAILED,
               f"level-set tube of the capture disc on grids h = {list(hs)} l: {desc}",
               samples=sum(g["nodes"] for r in rows for g in r["grids"]))   # the grid nodes judged, every pair and grid


def _escape_viability(out: Outcome, ctx: Context) -> None:
    """``escape-viability``: the inequality behind the support-line evader (:mod:`verify.paper.game.escape`), sampled.

    Behind a closed barrier, on ``0 < m(q) <= eps*`` the worst-case rate of ``n* . q`` over the wheel box is ``>= 0``
    (so ``m(t) >= min(m(0), eps*)`` against any pursuer); ``eps* >= 0`` exactly where Lemma 7's barrier closes (over
    the phase-diagram grid); the barrier of the toolkit's surfaces is the tangent at the BUP through ``(0, y_c)``.
    On the open side the same inequality fails beside ``C`` (the argument is not vacuous)."""
    p0 = ctx.params
    rng = np.random.default_rng(ctx.seed + 41)
    n = ctx.samples(200_000, 40_000)
    tol = 1e-12 * p0.Vp_max   # the rate is a difference of O(Vp) terms: rounding only
    rows, ok = [], True
    for rv, rd in _closed_pairs(ctx) + [(rv, rd) for rv, rd in _open_pairs(ctx) if not barrier_closes(rv, rd)]:
        q = _ratio_params(p0, rv, rd)
        S = SingularSurfaces.from_params(q)
        e = escape_margin(q)
        x, y = rng.uniform(-4, 4, (2, n)) * q.l
        m = support_margin(q, x, y)
        band = (m > 0) & (m <= (e if e > 0 else 0.05 * q.l))
        rate = margin_rate_lower_bound(q, x[band], y[band])
        n_vec = np.array([math.sin(S.usable_part_angle), math.cos(S.usable_part_angle)])
        tangent = abs(float(n_vec @ np.array(S.barrier_end)) - q.l) <= 1e-9 * q.l
        row = {"rho_v": rv, "rho_d": q.rho_d, "barrier_closes": q.barrier_closes, "eps_star": e,
               "band_states": int(band.sum()), "min_worst_rate": float(rate.min()) if rate.size else None,
               "negative_rates": int((rate < -tol).sum()), "BS_is_the_BUP_tangent": tangent}
        if q.barrier_closes:
            ok &= row["negative_rates"] == 0 and tangent and e >= 0 and band.sum() > 0
        else:
            ok &= e < 0 and row["negative_rates"] > 0   # where open the argument must not go through
        rows.append(row)
    RV, RD = np.meshgrid(np.linspace(0.02, 0.98, 201), np.linspace(0.02, 1.0, 201), indexing="ij")
    lhs = RV * RD / np.tan(np.arccos(RV)) - 1.0       # eps* / l
    closes = RV >= np.tan(np.arccos(RV)) / RD
    dec = np.abs(lhs) > 1e-12
    same = bool(np.all((lhs >= 0)[dec] == closes[dec]))
    ok &= same
    out.evidence["escape_viability"] = {"pairs": rows, "samples_per_pair": n, "domain": "[-4 l, 4 l]^2, 0 < m <= eps*",
                                        "rate_tolerance": tol, "eps_star_sign_equals_lemma_7_on_201x201_grid": same}
    closed = [r for r in rows if r["barrier_closes"]]
    out.method("escape-viability", Status.VERIFIED if ok else Status.FAILED,
               "support-line evader: worst-case d(n*.q)/dt over the wheel box >= 0 on 0 < m <= eps* at "
               + "; ".join(f"(rho_v, rho_d) = ({r['rho_v']:g}, {r['rho_d']:g}) closed, eps* = {r['eps_star']:.3g} l: "
                           f"{r['band_states']} states, {r['negative_rates']} negative" for r in closed)
               + "; open pairs: " + "; ".join(f"({r['rho_v']:g}, {r['rho_d']:g}) eps* = {r['eps_star']:.3g} l, "
                                            f"{r['negative_rates']} of {r['band_states']} negative on 0 < m <= 0.05 l"
                                            for r in rows if not r["barrier_closes"])
               + f"; eps* >= 0 iff Lemma 7's barrier closes on a 201 x 201 grid: {same}; the BS is the BUP tangent "
               f"through (0, y_c): {all(r['BS_is_the_BUP_tangent'] for r in rows)}",
               samples=sum(r["band_states"] for r in rows) + int(dec.sum()))   # the band states and the decided grid points


def escape_games(q: GameParameters, X, Y, evader, speed: float, pursuers: dict, dt: float, t_max: float) -> dict:
    """Sampled-data games of ``evader`` (a reduced-frame direction function or an :class:`Evader`) at ``speed`` from
    ``(X, Y)`` against each of ``pursuers`` (name -> feedback): per pursuer the captures, the smallest distance and the
    smallest support margin ``m`` over the run, against the bound ``min(m(0), eps*)`` (:mod:`verify.paper.game.escape`).

    ``escaped`` holds only if no game was captured within ``t_max`` and the margin never fell below the bound by more
    than ``tol = 1e-3 l``."""
    ev = reduced_evader(evader) if callable(evader) and not hasattr(evader, "heading") else evader
    m0 = support_margin(q, X, Y)
    bound = np.minimum(m0, escape_margin(q))
    plays = play_sampled_matches(q, [Match(f, ev, X, Y) for f in pursuers.values()], speed, dt=dt, t_max=t_max,
                                 monitor=lambda x, y: support_margin(q, x, y))
    tol = 1e-3 * q.l
    rows = {}
    for name, pl in zip(pursuers, plays):
        cap = np.isfinite(pl.capture_time)
        deficit = float(np.max(bound - pl.min_monitor))
        rows[name] = {"captured": int(cap.sum()), "of": int(np.size(X)), "min_distance": float(pl.min_distance.min()),
                      "min_margin": float(pl.min_monitor.min()), "largest_margin_deficit": deficit,
                      "latest_capture": float(pl.capture_time[cap].max()) if cap.any() else None}
    escaped = all(r["captured"] == 0 and r["largest_margin_deficit"] <= tol for r in rows.values())
    return {"pursuers": rows, "escaped": escaped, "all_captured": all(r["captured"] == r["of"] for r in rows.values()),
            "tolerance": tol, "dt": dt, "t_max": t_max}


def _closed_pursuers(q: GameParameters) -> dict:
    """The pursuers tried behind a closed barrier (sampled data): the paper's Pi_P, Pi_P with the pursuit law beside the
    axis, the pursuit law alone, and driving straight at the evader's half-plane (forward or backward)."""
    Vp = q.Vp_max

    def straight(x, y):
        d = np.where(np.asarray(y, float) >= 0, Vp, -Vp)
        return d, d
    return {"Pi_P(Ve_max)": PartitionStrategy(q, q.Ve_max).controls,
            "Pi_P + pursuit beside the axis": USPursuitPursuer(q, q.Ve_max).controls,
            "pursuit law": PursuitStrategy(q).controls, "drive straight": straight}


def _closed_side(out: Outcome, ctx: Context) -> None:
    """``escape-closed-side`` and ``capture-closed-side``: behind a closed barrier the support-line evader is never
    captured by any pursuer tried and keeps its margin; from the region ``C`` contiguous to the UP (strictly inside)
    Pi_P captures every evader class tried."""
    p0 = ctx.params
    n_r, n_phi = ctx.pick((4, 16), quick=(3, 8), thorough=(8, 32))
    esc_rows, cap_rows, starts, starts_in = [], [], [], []
    for rv, rd in _closed_pairs(ctx):
        q = _ratio_params(p0, rv, rd)
        l = q.l
        dt = rotation_limited_hold(q, 0.01)
        X, Y = polar_grid(l, n_r, n_phi, r_max=4.0)
        keep = support_margin(q, X, Y) > 1e-3 * l            # strictly behind the barrier
        starts.append((X[keep], Y[keep]))
        t_long = 30.0 * l / (q.Vp_max - q.Ve_max) if q.Vp_max > q.Ve_max else 30.0
        t_long = min(t_long, ctx.pick(30.0, quick=20.0, thorough=60.0) * l / q.Vp_max)
        res = escape_games(q, X[keep], Y[keep], SupportLineEvader(q).direction, q.Ve_max, _closed_pursuers(q), dt, t_long)
        esc_rows.append({"rho_v": rv, "rho_d": q.rho_d, "starts": int(keep.sum()), **res})
        # inside C: a fine polar grid of the cones, strictly inside (m < -0.01 l)
        S = q.S
        r_in = l * np.linspace(1.005, 1.0 / q.rho_v, ctx.pick(8, quick=4))
        b_in = np.concatenate([np.linspace(-S, S, ctx.pick(9, quick=5)), math.pi + np.linspace(-S, S, ctx.pick(9, quick=5))])
        R, B = np.meshgrid(r_in, b_in)
        Xi, Yi = (R * np.sin(B)).ravel(), (R * np.cos(B)).ravel()
        inside = (support_margin(q, Xi, Yi) < -0.01 * l) & (np.hypot(Xi, Yi) > l * 1.001)
        Xi, Yi = Xi[inside], Yi[inside]
        starts_in.append((Xi, Yi))
        evaders = {"support-line escape evader": SupportLineEvader(q), "radial (distance-greedy)": RadialEvader(q)}
        for k in range(4):
            evaders[f"straight line {45 * k} deg"] = straight_evader(math.radians(45 * k))
        pi = _closed_pursuers(q)["Pi_P(Ve_max)"]
        t_in = 4.0 * l / (q.Vp_max - q.Ve_max)
        plays = play_sampled_matches(q, [Match(pi, e, Xi, Yi) for e in evaders.values()], q.Ve_max, dt=dt, t_max=t_in)
        per = {name: {"captured": int(np.isfinite(pl.capture_time).sum()), "of": int(Xi.size),
                      "latest_capture": float(np.max(pl.capture_time[np.isfinite(pl.capture_time)]))
                      if np.isfinite(pl.capture_time).any() else None}
               for name, pl in zip(evaders, plays)}
        cap_rows.append({"rho_v": rv, "rho_d": q.rho_d, "starts": int(Xi.size), "t_max": t_in, "dt": dt, "evaders": per})
    out.evidence["escape_closed_side"] = {
        "rows": esc_rows, "evader": "support-line escape evader (verify.paper.game.escape), sampled data",
        "starts": f"polar grid {n_r} x {n_phi} on l < r <= 4 l with support margin m > 1e-3 l (behind the barrier)"}
    out.evidence["capture_closed_side"] = {
        "rows": cap_rows, "pursuer": "Pi_P(Ve_max) in sampled data (drives straight in C, Region I)",
        "starts": "polar grid of the front and back cones |s| < S, l < r < y_c, with m < -0.01 l (strictly inside C)"}
    if not esc_rows:
        out.method("escape-closed-side", Status.SKIPPED, "no closed pair to play")
        out.method("capture-closed-side", Status.SKIPPED, "no closed pair to play")
        return
    esc_ok = all(r["escaped"] for r in esc_rows)
    out.method("escape-closed-side", Status.VERIFIED if esc_ok else Status.FAILED,
               "barrier closed, support-line evader behind it, sampled data against "
               f"{', '.join(_closed_pursuers(_ratio_params(p0, 0.9, 1.0)))}: "
               + "; ".join(f"(rho_v, rho_d) = ({r['rho_v']:g}, {r['rho_d']:g}): {r['starts']} starts, "
                           f"{sum(v['captured'] for v in r['pursuers'].values())} captures within t = {r['t_max']:g}, "
                           f"smallest distance {min(v['min_distance'] for v in r['pursuers'].values()):.4g} l, margin "
                           f"below min(m(0), eps*) by at most "
                           f"{max(v['largest_margin_deficit'] for v in r['pursuers'].values()):.1e} (tolerance 1e-3 l)"
                           for r in esc_rows),
               samples=sum(v["of"] for r in esc_rows for v in r["pursuers"].values()),   # no start behind it: no game
               coverage=_starts_coverage(p0.l, starts))
    cap_games = sum(v["of"] for r in cap_rows for v in r["evaders"].values())
    cap_n = sum(v["captured"] for r in cap_rows for v in r["evaders"].values())
    out.method("capture-closed-side", Status.VERIFIED if cap_n == cap_games and cap_games > 0 else Status.FAILED,
               f"barrier closed, starts strictly inside the region contiguous to the UP: Pi_P(Ve_max) (sampled) captured "
               f"{cap_n} of {cap_games} games (support-line, radial and 4 straight-line evaders; "
               + "; ".join(f"({r['rho_v']:g}, {r['rho_d']:g}): {r['starts']} starts, latest capture "
                           f"{max((v['latest_capture'] or 0.0) for v in r['evaders'].values()):.3g}" for r in cap_rows)
               + ")", samples=cap_games, coverage=_starts_coverage(p0.l, starts_in))

"""Checks of Lemma 2 and Theorem 2 (issue 5): the cycle without capture under ``Pi_P(Ve(t))``.

``lemma-2``: an explicit closed orbit of Lemma 2's play (:mod:`verify.paper.game.cycle`), simulated for 1000
periods with the exact simulator, and ``Pi_P(Ve_max)`` capturing against the same evader behaviour.
``theorem-2``: the region-by-region comparison of the two strategies on a dense grid, and whether sampled
states of ``R_S' - R_S`` start a Lemma 2 witness.
"""
from __future__ import annotations

import math

import numpy as np

from verify.paper.game import Partition, Region
from verify.paper.game.cycle import (Cycle, CycleError, cycle_starts, find_cycle, period_states, play_cycles, reference_period,
                          search_cycle_cached)
from verify.paper.game.strategies import InstantaneousPartitionStrategy, PartitionStrategy, StraightLineEvader
from verify.paper.game.play import simulate
from verify.paper.params import DEFAULTS, GameParameters
from verify.core import Context, Outcome, Status, check, key_figure
from verify.paper.claims._spec import SEC5, claim
from verify.paper.claims._common import witness_float

__all__ = ["lemma_2", "theorem_2", "controls_by_region", "witness_search"]

#: periods of the long run of ``lemma-2`` (``t_max = (PERIODS + 0.5) * period``)
PERIODS = 1000


def followable_periods(c: Cycle, start_error: float = 1e-15, drift: float = 1e-8) -> int:
    """Periods over which a fixed-time switching schedule can follow the cycle ``c`` from its rounded start.

    A start off the cycle by ``start_error`` (rounding) drifts by the largest Floquet modulus ``lam`` per period;
    past ``log(drift / start_error) / log(lam)`` periods an unstable cycle cannot be followed without re-timing the
    switches, so the long run stops there (at least 10 periods, at most :data:`PERIODS`; a stable cycle: ``PERIODS``).
    """
    lam = max(abs(m) for m in c.multipliers)
    if not lam > 1 + 1e-12:
        return PERIODS
    return int(max(10, min(PERIODS, math.floor(math.log(drift / start_error) / math.log(lam)))))


#: grid spacings (in l) of the witness search at the run's parameters: the usual grid, then a finer one
WITNESS_STEPS = (0.02, 0.005)


def witness_search(params: GameParameters) -> tuple[Cycle | None, dict, GameParameters]:
    """The Lemma 2 witness: ``(cycle, report, the parameters it is found at)``.

    :func:`verify.paper.game.cycle.search_cycle` at ``params`` on the grids of :data:`WITNESS_STEPS`; where neither holds a
    two-arc cycle (the crossing test is necessary and sufficient for one from a grid start), at the paper's example
    (:data:`~verify.paper.params.DEFAULTS`, its Fig. 6): Lemma 2 says that such scenarios exist, and a scenario is a game
    and a play. The report says where the witness comes from (``"parameters"``: ``"run"`` or ``"paper example"``)
    and keeps the searches at ``params``.
    """
    tried = []
    for step in WITNESS_STEPS:
        cyc, report = search_cycle_cached(params, step)
        tried.append(report)
        if cyc is not None:
            return cyc, {**report, "parameters": "run", "searches_at_run_parameters": tried[:-1]}, params
    if params == DEFAULTS:
        return None, {**tried[0], "parameters": "run", "searches_at_run_parameters": tried}, params
    cyc, report = search_cycle_cached(DEFAULTS, WITNESS_STEPS[0])
    return cyc, {**report, "parameters": "paper example", "searches_at_run_parameters": tried}, DEFAULTS


def _witness_origin(report: dict, params: GameParameters) -> str:
    """A sentence saying where the witness was found (empty at the run's parameters)."""
    if report.get("parameters") != "paper example":
        return ""
    grids = ", ".join(f"{r['grid']['step_over_l']:g} l: {r['grid']['states_in_band']} states, "
                      f"{r['grid']['admit_two_arc_cycle']} admit" for r in report["searches_at_run_parameters"] if "grid" in r)
    return (f"AT THE PAPER'S EXAMPLE (rho_v = {DEFAULTS.rho_v:g}, rho_d = {DEFAULTS.rho_d:g}), not at these parameters "
            f"(rho_v = {params.rho_v:.4g}, rho_d = {params.rho_d:.4g}): here no grid state of R_S' - R_S starts a two-arc "
            f"cycle ({grids}; q1: {report['searches_at_run_parameters'][0]['q1'].get('result')}), so Lemma 2's "
            "construction does not occur at these parameters; its existence statement rests on the example. ")


def _drift_summary(cyc: Cycle, traj) -> dict:
    _, d = period_states(cyc, traj)
    if not d.size:
        return {"periods_with_state": 0, "first": math.nan, "max": math.nan, "last": math.nan}
    at = {str(k): float(d[k - 1]) for k in (1, 10, 100, 200, 500, 1000) if k <= d.size}
    lam = max(abs(m) for m in cyc.multipliers)
    out = {"periods_with_state": int(d.size), "first": float(d[0]), "max": float(d.max()), "last": float(d[-1]), "at_period": at,
           "largest_multiplier_modulus": lam}
    if lam > 1:
        out["periods_to_1e-3_from_1e-16_predicted"] = math.log(1e-3 / 1e-16) / math.log(lam)
    return out


def _q1_orbit(p: GameParameters) -> tuple[dict, Cycle | None]:
    """What happens from the paper's ``q1``: the closed orbit of the return map, even if it breaks the two-arc
    structure (its long run is added by :func:`_q1_long_run`)."""
    try:
        c = find_cycle(p, p.q1, strict=False)
    except CycleError as exc:
        return {"q": list(p.q1), "result": exc.kind, "reason": str(exc)}, None
    ev = c.evidence()
    out = {"q": list(p.q1), "result": "two-arc cycle" if c.checks["two_arc_cycle"] else "closed orbit with an extra arc",
           **{k: ev[k] for k in ("t_A", "t_B", "period", "closure_residual", "min_distance_over_l", "floquet_moduli", "stable")},
           "fraction_in_R_S'-R_S": c.checks["fraction_in_R_S'-R_S"], "breaks": c.checks.get("breaks", "")}
    return out, c


def _q1_long_run(out: dict, c: Cycle, periods: int, play) -> None:
    """``periods`` periods of the orbit from ``q1`` (``play``, simulated for ``periods + 0.5``)."""
    out["long_run"] = {"periods": periods, "ended_by": str(play.ended_by[0]), "drift": _drift_summary(c, play.trajectories[0])}


#: schedule-vs-closed-form: the periods the witness's schedule is played over (plus half a period) and the headings
SCHEDULE_PERIODS, SCHEDULE_HEADINGS = 3, 4


class _StandingPursuer:
    """A pursuer that stands still (both wheels at 0): the evader's distance travelled is the schedule's integral."""

    def controls(self, x, y, t, speed):
        """``(0, 0)`` everywhere."""
        z = np.zeros(np.shape(x))
        return z, z

    def name(self) -> str:
        """``standing still``."""
        return "standing still"


def schedule_vs_closed_form(params: GameParameters, cyc: Cycle) -> dict:
    """The witness's switching speed as the exact simulator plays it, against its closed-form integral (issue 27, item 5).

    The schedule ``Ve_max`` on ``[0, t_A)``, ``Ve`` on ``[t_A, t_A + t_B)``, repeated, run by a straight-line evader
    against a pursuer standing still (no event but the schedule's jumps, so every segment but the first starts at a
    jump and runs at the speed the schedule reports there) for :data:`SCHEDULE_PERIODS` periods and a half, in
    :data:`SCHEDULE_HEADINGS` headings from ``(0, 2 l)``: the distance travelled must be
    ``k (t_A Ve_max + t_B Ve) + min(rem, t_A) Ve_max + max(rem - t_A, 0) Ve`` (``k`` periods and ``rem``), from the
    cycle's numbers, not the schedule's code, to ``8 eps (segments + 1) (|E0| + D)`` (each segment rounds its length
    and the summed position). And the schedule's convention, right-continuity: at each jump it reports the speed
    after it, ``1e-6`` period before it the speed before it. Lemma 2's own plays read the speed at a jump too, but
    their feedback players change controls there, so the event search cuts the segment at once.

    Returns
    -------
    dict
        ``ok`` and the evidence (the distances, the errors, the tolerance, the jumps checked).
    """
    sched, P, tA, tB = cyc.schedule(), cyc.period, cyc.t_A, cyc.t_B
    T = (SCHEDULE_PERIODS + 0.5) * P
    k = math.floor(T / P)
    rem = T - k * P
    D = k * (tA * params.Ve_max + tB * params.Ve) + min(rem, tA) * params.Ve_max + max(rem - tA, 0.0) * params.Ve
    x0, y0 = np.zeros(1), np.full(1, 2.0 * params.l)
    rows = []
    for a in np.linspace(0.0, 2 * math.pi, SCHEDULE_HEADINGS, endpoint=False) + 0.3:
        play = simulate(params, _StandingPursuer(), StraightLineEvader(float(a), sched), x0, y0, t_max=T,
                        max_events=20 * (SCHEDULE_PERIODS + 1))
        d = float(np.hypot(play.x_end[0] - x0[0], play.y_end[0] - y0[0]))
        tol = 8 * float(np.finfo(float).eps) * (int(play.events[0]) + 1) * (2.0 * params.l + D)
        rows.append({"heading": float(a), "distance": d, "error": abs(d - D), "tolerance": tol,
                     "segments": int(play.events[0]), "ended_by": str(play.ended_by[0])})
    jumps = [(j * P + e, before, after) for j in range(k + 1)
             for e, before, after in ((tA, params.Ve_max, params.Ve), (P, params.Ve, params.Ve_max))]
    at = [float(np.asarray(sched(np.array(t)))) for t, _, _ in jumps]
    just_before = [float(np.asarray(sched(np.array(t - 1e-6 * P)))) for t, _, _ in jumps]
    right = all(v == after for v, (_, _, after) in zip(at, jumps))
    left = all(v == before for v, (_, before, _) in zip(just_before, jumps))
    wrong = [{"t": t, "reported": v, "after": after} for v, (t, _, after) in zip(at, jumps) if v != after]
    ok = (all(r["error"] <= r["tolerance"] and r["ended_by"] == "t_max" for r in rows) and right and left)
    return {"ok": ok, "closed_form_distance": D, "t_max": T, "games": rows, "jumps_checked": len(jumps),
            "right_continuous": right, "left_limits": left, "wrong_side": wrong[:4]}


def _schedule_method(out: Outcome, params: GameParameters, cyc: Cycle) -> None:
    """Method ``schedule-vs-closed-form`` of lemma-2 (:func:`schedule_vs_closed_form`)."""
    ev = schedule_vs_closed_form(params, cyc)
    out.evidence["schedule_vs_closed_form"] = ev
    worst = max(ev["games"], key=lambda r: r["error"] / r["tolerance"])
    detail = (f"the witness's switching speed (Ve_max for t_A, Ve for t_B, repeated) played by the exact simulator, a "
              f"straight-line evader against a standing pursuer over {ev['t_max'] / cyc.period:g} periods in "
              f"{len(ev['games'])} headings ({worst['segments']} segments, each but the first starting at a jump): "
              f"distance travelled against the closed form {ev['closed_form_distance']:.12g}, worst error "
              f"{worst['error']:.3g} (tolerance {worst['tolerance']:.3g}, rounding per segment); right-continuous at all "
              f"{ev['jumps_checked']} jumps: {ev['right_continuous']}, the old speed just before them: {ev['left_limits']}")
    if not ev["ok"]:
        detail += (f": the simulator does not play the stated schedule (wrong side at {ev['wrong_side'][:2]}), so "
                   "the plays resting on it are undecided")
    out.method("schedule-vs-closed-form", Status.VERIFIED if ev["ok"] else Status.FAILED, detail)


claim("lemma-2", "A cycle without capture", "Lemma 2, Fig. 6",
      "There is an evader behaviour switching between Ve_max and Ve for which Pi_P(Ve(t)) cycles "
      "forever without capture, while Pi_P(Ve_max) captures.",
      SEC5, depends=("remark-2", "theorem-4"), requires_capture=True,
      methods=("return-map-root", "long-run", "pi-vmax-captures", "fig6-q1", "schedule-vs-closed-form"),
      expected=Status.VERIFIED,
      expected_reason=("an explicit two-arc cycle (scipy root on the exact return map) simulated for 1000 periods without "
                       "capture; the cycle is unstable (a Floquet multiplier above one), reported with its drift"),
      # nothing sampled: each method rests on one witness (the cycle, its long run, the capturing game, Fig. 6's start)
      general=True, cost=25, expect="return-map-root=verified long-run=verified pi-vmax-captures=verified fig6-q1=verified "
                                  "schedule-vs-closed-form=verified")


@check("lemma-2")
def lemma_2(ctx: Context) -> Outcome:
    """A closed orbit of ``Pi_P(Ve(t))`` against the switching evader, 1000 periods without capture; ``Pi_P(Ve_max)`` captures."""
    out = Outcome()
    cyc, report, p = witness_search(ctx.params)   # p: the witness's parameters (the run's, or the paper's example)
    out.evidence["search"] = report
    out.evidence["witness_parameters"] = {"l": p.l, "b": p.b, "Vp_max": p.Vp_max, "Ve_max": p.Ve_max, "Ve": p.Ve,
                                          "at": report["parameters"]}
    q1_info, q1_orbit = _q1_orbit(ctx.params)
    out.evidence["q1_closed_orbit"] = q1_info
    # the long runs (the orbit from q1, the witness under Pi_P(Ve(t)) and under Pi_P(Ve_max)) in one simulator batch
    # (two when the witness is the paper's example: one game per batch)
    q1_periods = ctx.samples(1000, 100)
    q1_runs = [(q1_orbit, q1_periods + 0.5, False), (q1_orbit, q1_periods + 0.5, True)] if q1_orbit is not None else []
    w_runs = [(cyc, PERIODS + 0.5, False), (cyc, PERIODS + 0.5, True)] if cyc is not None else []
    if p is ctx.params:
        plays = play_cycles(p, q1_runs + w_runs) if q1_runs + w_runs else []
    else:
        plays = (play_cycles(ctx.params, q1_runs) if q1_runs else []) + (play_cycles(p, w_runs) if w_runs else [])
    q1_fixed = None
    if q1_orbit is not None:
        _q1_long_run(q1_info, q1_orbit, q1_periods, plays.pop(0))
        q1_fixed = plays.pop(0)
    _fig6_check(out, ctx.params, q1_info, q1_orbit, q1_fixed)
    if cyc is None:
        fails = report.get("failures", [])
        grid = report.get("grid", {})
        # Lemma 2 states that a cycle exists: a search that finds none on its grid decides nothing (undecided)
        out.method("return-map-root", Status.FAILED,
                   f"no two-arc cycle from q1 ({report['q1'].get('result')}) nor from the {grid.get('states_in_band', 0)} "
                   f"grid states of R_S' - R_S around the BS of P(Ve_max) ({grid.get('admit_two_arc_cycle', 0)} "
                   f"passed the crossing test; failures: {[f['kind'] for f in fails]})")
        return out
    _schedule_method(out, p, cyc)          # the switching speed as the simulator plays it
    ev = cyc.evidence()
    out.evidence.update({k: ev[k] for k in ("q", "q2", "t_A", "t_B", "period", "closure_residual", "floquet_multipliers",
                                            "floquet_moduli", "stable", "return_map_jacobian", "margin_time", "checks")})
    lam = max(abs(m) for m in cyc.multipliers)
    ref = reference_period(p, cyc)   # the exact return map's cycle, replayed by an independent integrator
    out.evidence["independent_period"] = ref
    out.method("return-map-root", Status.VERIFIED if ref["agrees"] else Status.FAILED, _witness_origin(report, ctx.params) +
               f"from q = ({cyc.q[0]:.6g}, {cyc.q[1]:.6g}) in R_S' - R_S ({report['chosen']}): t_A = {cyc.t_A:.9g} at Ve_max "
               f"(rotating, C2), t_B = {cyc.t_B:.9g} at Ve (straight, C1), period {cyc.period:.9g}; closure residual "
               f"{cyc.residual:.2g} (scipy root on the exact return map); the recorded period rotates in P(Ve_max) and goes "
               f"straight in P(Ve) throughout, min |x|/l = {cyc.min_distance_over_l:.6g}; Floquet multipliers "
               f"{', '.join(f'{m.real:.6g}' + (f'{m.imag:+.3g}i' if abs(m.imag) > 1e-12 else '') for m in cyc.multipliers)} "
               f"({'stable' if cyc.stable else f'unstable: the largest has modulus {lam:.6g} > 1'}); one period replayed "
               f"by solve_ivp returns to within {ref['distance_from_q']:.2g} of q (tolerance {ref['tolerance']:.2g}"
               + ("" if ref["agrees"] else f", DISAGREES: ended by {ref['ended_by']}") + ")")
    # the long run
    play, fixed = plays
    traj = play.trajectories[0]
    a = traj.arrays()
    drift = _drift_summary(cyc, traj)
    captured = bool(play.captured[0])
    ended = str(play.ended_by[0])
    mind = float(np.min(np.hypot(a["x"], a["y"])) / p.l)
    n_follow = followable_periods(cyc)
    out.evidence.update({"periods_simulated": PERIODS, "t_max": (PERIODS + 0.5) * cyc.period, "long_run_ended_by": ended,
                         "followable_periods": n_follow,
                         "followable_periods_rule": ("an unstable cycle is followed for log(1e-8 / 1e-15) / log(lam) periods "
                                                     f"(lam = {lam:.6g}; at most {PERIODS}): the rounded start drifts "
                                                     "by lam per period under a fixed-time schedule"),
                         "long_run_events": int(play.events[0]), "long_run_integrated_segments": int(play.integrated[0]),
                         "min_distance_over_l": min(mind, cyc.min_distance_over_l), "drift": drift, "period": cyc.period})
    if captured or ended != "t_max":
        # captured while still on the cycle refutes it; an orbit that left an unstable cycle after the periods rounding
        # lets a fixed-time schedule follow it shows what a run can (verified over those); leaving it sooner: undecided
        on_cycle = not drift["max"] > 1e-6          # nan (no full period) counts as on the cycle
        t_end_periods = float(play.t_end[0]) / cyc.period
        if not on_cycle and not cyc.stable and t_end_periods >= n_follow:
            # the orbit left an unstable cycle only after the horizon over which rounding lets a fixed-time schedule
            # follow it: over that horizon the play never captured, which is what the run can show
            out.method("long-run", Status.VERIFIED,
                       f"never captured over the {n_follow} periods a fixed-time schedule can follow this unstable cycle "
                       f"(multiplier {lam:.6g}: a start exact to 1e-15 drifts to 1e-8 by then); the orbit then left it and "
                       f"ended by {ended} at t = {float(play.t_end[0]):.6g} ({t_end_periods:.1f} periods; largest distance "
                       f"from q at a period end {drift['max']:.2g}); holding it longer needs the evader to re-time its switches")
        else:
            st = Status.REFUTED if captured and on_cycle else Status.FAILED
            out.method("long-run", st, f"the play from q ended by {ended} at t = {float(play.t_end[0]):.6g} "
                                       f"({t_end_periods:.1f} periods); the largest distance from q at a period "
                                       f"end was {drift['max']:.2g}" + ("" if on_cycle else f" (the cycle is unstable, multiplier "
                                                                                             f"{lam:.6g}: the orbit left it after "
                                                                                             f"{t_end_periods:.0f} < {n_follow} "
                                                                                             "followable periods)"))
    else:
        note = ("the cycle attracts: the drift stays at rounding level" if cyc.stable else
                f"the cycle is unstable (multiplier {lam:.6g}): the rounding errors grow geometrically, so the drift rises "
                f"from {drift['first']:.2g} to {drift['last']:.2g} at period {drift['periods_with_state']}; the fixed-time "
                "schedule follows the cycle over this horizon only because the start is exact to rounding, and would "
                "leave it later unless the evader re-timed its switches")
        out.method("long-run", Status.VERIFIED,
                   f"{PERIODS} periods (t_max = {PERIODS + 0.5} periods, {int(play.events[0])} events, exact event-driven "
                   f"simulator): never captured, min |x|/l = {mind:.6g}; distance from q at the period ends: first "
                   f"{drift['first']:.2g}, max {drift['max']:.2g}, last {drift['last']:.2g}; {note}")
    # Pi_P(Ve_max) against the same evader behaviour (played in the batch above)
    ct = float(fixed.capture_time[0])
    out.evidence["capture_time_pi_vmax"] = ct if fixed.captured[0] else None
    out.evidence["capture_time_pi_vmax_in_periods"] = ct / cyc.period if fixed.captured[0] else None
    out.method("pi-vmax-captures", Status.VERIFIED if fixed.captured[0] else Status.REFUTED,
               (f"Pi_P(Ve_max) (PartitionStrategy(params, Ve_max)) against the same switching evader from q captures at "
                f"t = {ct:.9g} ({ct / cyc.period:.2f} periods; it rotates wherever the state is outside its R_S, whatever the "
                f"evader's speed, so phase B no longer brings the state back to q)")
               if fixed.captured[0] else f"Pi_P(Ve_max) does not capture (ended by {fixed.ended_by[0]})")
    out.figures.append(_figure(ctx, p, cyc, fixed.trajectories[0], traj, q1_orbit if p is ctx.params else None))
    return out


#: q1 is printed to four decimals: a start within half a unit of the last digit is the paper's q1 as far as it is printed
Q1_ROUNDING = 0.5e-4


def _nearest_two_arc_start(p: GameParameters, n: int = 5) -> tuple[tuple[float, float] | None, int]:
    """The state nearest ``q1`` on an ``n x n`` grid of its rounding box (``+- Q1_ROUNDING`` l) that starts a checked
    two-arc cycle, tried in order of distance (stops at the first): ``(state or None, starts tried)``."""
    d = np.linspace(-Q1_ROUNDING, Q1_ROUNDING, n) * p.l
    cand = sorted(((float(a), float(b)) for a in d for b in d), key=lambda c: math.hypot(*c))
    for k, (a, b) in enumerate(cand, 1):
        q = (p.q1[0] + a, p.q1[1] + b)
        try:
            find_cycle(p, q)
            return q, k
        except CycleError:
            continue
    return None, len(cand)


def _fig6_check(out: Outcome, p: GameParameters, info: dict, orbit: Cycle | None, fixed_play) -> None:
    """``fig6-q1``: Lemma 2's Fig. 6 from the paper's ``q1``: does ``Pi_P(Ve(t))`` cycle as drawn (arc C2 rotating at
    ``Ve_max`` to ``q2``, arc C1 straight at ``Ve`` back to ``q1``), and does ``Pi_P(Ve_max)`` capture?

    Counted (verified) when the play from ``q1`` cycles without capture and ``Pi_P(Ve_max)`` captures; when the
    example fails the method is not counted (skipped: Lemma 2 is an existence statement and rests on the witness of
    ``return-map-root``) and the failure is an erratum on the proof's construction.
    """
    q = tuple(p.q1)
    if orbit is None:
        if info.get("result") == "input":
            out.method("fig6-q1", Status.SKIPPED, f"q1 = {q} is not a Lemma 2 start at these parameters: {info['reason']}")
            return
        out.method("fig6-q1", Status.SKIPPED, f"not counted: from q1 = {q} the play has no closed orbit ({info['result']}: "
                                              f"{info['reason']}); the lemma rests on the witness of return-map-root")
        if p == DEFAULTS:
            out.erratum(kind="hypothesis", location="proof of Lemma 2, Fig. 6",
                        printed="from q1 in R_S' - R_S the play rotates (C2) to q2, goes straight (C1) back to q1, and repeats",
                        derived=f"from q1 = {q} the return map has no closed orbit: {info['reason']}",
                        detail=("the construction needs more than q1 in R_S' - R_S: the rotating orbit must come back to "
                                "the straight characteristic through q1 inside R_S' (see theorem-2's crossing map); Lemma 2 "
                                "itself survives by the witness of return-map-root"))
        return
    lr = info.get("long_run", {})
    cycles = lr.get("ended_by") == "t_max"
    captures = fixed_play is not None and bool(fixed_play.captured[0])
    T = float(fixed_play.capture_time[0]) if captures else None
    two_arc = info["result"] == "two-arc cycle"
    ev = orbit.trajectory.events
    extra = [e[0] for e in ev if e[1] == "switch" and orbit.t_A + 1e-12 < e[0] < orbit.period - 1e-12]
    arc = (extra[0] - orbit.t_A) if extra else 0.0
    near, tried = (None, 0) if two_arc else _nearest_two_arc_start(p)
    fig = {"q1": list(q), "two_arc_from_q1": two_arc, "extra_rotation_at_Ve": arc, "t_A": orbit.t_A, "t_B": orbit.t_B,
           "stable": orbit.stable, "floquet_moduli": [abs(m) for m in orbit.multipliers], "periods": lr.get("periods"),
           "ended_by": lr.get("ended_by"), "drift_max": lr.get("drift", {}).get("max"),
           "pi_vmax_capture_time": T, "rounding_box_half_width_over_l": Q1_ROUNDING,
           "nearest_two_arc_start": None if near is None else list(near), "rounding_box_starts_tried": tried}
    out.evidence["fig6_from_q1"] = fig
    what = (f"from q1 = {q} (the paper's example parameters, Ve_max for t_A = {orbit.t_A:.9g}, Ve for t_B = "
            f"{orbit.t_B:.9g}, repeated): Pi_P(Ve(t)) {'cycles' if cycles else 'does not cycle'} on a "
            f"{'stable' if orbit.stable else 'unstable'} closed orbit (Floquet moduli "
            f"{', '.join(f'{abs(m):.4g}' for m in orbit.multipliers)}), {lr.get('periods')} periods ended by "
            f"{lr.get('ended_by')}, largest drift at a period end {fig['drift_max']:.2g}; Pi_P(Ve_max) against the same "
            f"evader {'captures at T = ' + format(T, '.6g') if captures else 'does not capture'}")
    if not (cycles and captures):
        out.method("fig6-q1", Status.SKIPPED, "not counted (the lemma rests on the witness of return-map-root): " + what)
        if p == DEFAULTS:
            out.erratum(kind="hypothesis", location="proof of Lemma 2, Fig. 6",
                        printed="from q1 the play cycles indefinitely under Pi_P(Ve), while Pi_P(Ve_max) captures",
                        derived=what, detail=("the paper's own example does not behave as drawn; Lemma 2 (existence) "
                                              "survives by the witness of return-map-root"))
        return
    if two_arc:
        shape = "the two arcs of Fig. 6 (C2 rotating, C1 straight), as drawn"
    else:
        shape = (f"not exactly the two arcs of Fig. 6: q2 lies just beyond the TS of P(Ve), so at the speed change the "
                 f"pursuer rotates {arc:.3g} longer before going straight (a third arc of about {arc * p.Vp_max / p.b:.2g} "
                 "rad of the pursuer's heading)")
        if near is not None:
            shape += (f"; the start ({near[0]:.6f}, {near[1]:.6f}), within the printed rounding of q1 (+-{Q1_ROUNDING:g} l; "
                      f"{tried} starts tried nearest first), starts a checked two-arc cycle: Fig. 6 is the paper's q1 as "
                      "far as it is printed, no erratum")
    out.method("fig6-q1", Status.VERIFIED, what + "; the orbit has " + shape)
    if not two_arc and near is None and p == DEFAULTS:
        out.erratum(kind="typo", location="proof of Lemma 2, Fig. 6",
                    printed="at q2 the DDR applies Pi_P(Ve) and moves in a straight line along C1 back to q1",
                    derived=f"from q1 = {q} the closed orbit rotates {arc:.3g} longer at Ve before the straight arc",
                    detail=("a third arc too short to see; the orbit still closes outside the capture disc and Pi_P(Ve_max) "
                            "captures, so the corrected figure changes nothing of the lemma"))


def _figure(ctx: Context, p: GameParameters, cyc: Cycle, capture_traj, long_traj, q1_orbit: Cycle | None) -> str:
    from verify.paper.figures import CycleDrawing, lemma2_cycle_figure  # lazy: the figures load matplotlib
    a = cyc.trajectory.arrays()
    A = a["t"] <= cyc.t_A
    B = a["t"] >= cyc.t_A
    c = capture_traj.arrays()
    L = long_traj.arrays()
    n = 80
    keep = L["t"] <= n * cyc.period
    real = {k: L[k][keep] for k in ("Px", "Py", "Ex", "Ey")}
    others = []
    if q1_orbit is not None:
        o = q1_orbit.trajectory.arrays()
        others.append((o["x"], o["y"], "closed orbit from $q_1$ (extra short arc)"))
    data = CycleDrawing(c2=(a["x"][A], a["y"][A]), c1=(a["x"][B], a["y"][B]), q=cyc.q, q2=cyc.q2, capture=(c["x"], c["y"]),
                        realistic=real, realistic_title=f"realistic space, {n} periods of the cycle", others=tuple(others))
    return ctx.save_figure(lemma2_cycle_figure(p, data), "fig6_lemma2_cycle",
                           caption="Fig. 6 / Lemma 2: the witness cycle, arc C2 (rotating, evader at Ve_max) and arc C1 (straight, evader at Ve), over the partitions P(Ve_max) and P(Ve); across the chord, and in the realistic space.")


def controls_by_region(params: GameParameters, n: int, extent: float = 4.0) -> dict:
    """Theorem 2's case analysis on an ``n x n`` grid over ``[-extent, extent]^2 l``: where ``Pi_P(Ve_max)`` and
    ``Pi_P(Ve(t))`` at ``Ve(t) = Ve`` agree (``R_S``, ``R_R'``) and differ (``R_S' - R_S``).

    States inside the disc, on the DS and within rounding of a region boundary are left out (counted).
    Returns counts and the counterexamples (at most 10 of each kind).
    """
    p = params
    g = np.linspace(-extent, extent, n) * p.l
    X, Y = (v.ravel() for v in np.meshgrid(g, g))
    A, B = Partition.from_params(p), Partition.from_params(p, p.Ve)
    a, b = A.classify(X, Y), B.classify(X, Y)
    fixed, inst = PartitionStrategy(p, p.Ve_max), InstantaneousPartitionStrategy(p)
    keep = (a.region != Region.CAPTURED) & (a.region != Region.DS) & (b.region != Region.DS) & ~a.near_boundary & ~b.near_boundary
    X, Y, ast, bst = X[keep], Y[keep], a.straight[keep], b.straight[keep]
    u_fix = fixed.controls(X, Y)
    u_inst = inst.controls(X, Y, speed=p.Ve)
    u_same = inst.controls(X, Y, speed=p.Ve_max)
    differ = (u_fix[0] != u_inst[0]) | (u_fix[1] != u_inst[1])
    R_S, band, R_R2, lemma1_bad = ast & bst, bst & ~ast, ~bst & ~ast, ast & ~bst

    def pts(m):
        return [[float(x), float(y)] for x, y in zip(X[m][:10], Y[m][:10])]
    return {
        "grid": f"{n} x {n} over [-{extent:g}, {extent:g}]^2 l", "states": int(keep.size), "compared": int(keep.sum()),
        "left_out_disc_DS_or_boundary": int((~keep).sum()),
        "counts": {"R_S": int(R_S.sum()), "R_S' - R_S": int(band.sum()), "R_R'": int(R_R2.sum()),
                   "R_S - R_S'": int(lemma1_bad.sum())},
        "agree_on_R_S": int((R_S & ~differ).sum()), "agree_on_R_R'": int((R_R2 & ~differ).sum()),
        "differ_on_R_S'-R_S": int((band & differ).sum()),
        "quadrants_of_band": {q: int((band & m).sum()) for q, m in (("I", (X > 0) & (Y > 0)), ("II", (X < 0) & (Y > 0)),
                                                                     ("III", (X < 0) & (Y < 0)), ("IV", (X > 0) & (Y < 0)))},
        "counterexamples": {"differ_outside_band": pts(differ & ~band), "agree_inside_band": pts(band & ~differ),
                            "in_R_S_not_R_S'": pts(lemma1_bad)},
        "n_counterexamples": int((differ & ~band).sum() + (band & ~differ).sum() + lemma1_bad.sum()),
        "pi_ve_t_at_Ve_max_equals_pi_vmax": bool(np.array_equal(u_same[0], u_fix[0]) and np.array_equal(u_same[1], u_fix[1])),
    }


def _band_samples(p: GameParameters, rng, n_uniform: int, n_near: int, extent: float = 4.0) -> list[tuple[str, float, float]]:
    """States of ``R_S' - R_S`` (all quadrants).

    Uniform in ``[-extent, extent]^2 l``, and within ``0.1 l`` outside the BS of ``P(Ve_max)`` (mirrored).
    """
    A, B = Partition.from_params(p), Partition.from_params(p, p.Ve)
    S = A.surfaces
    out = []
    x, y = rng.uniform(-extent, extent, (2, 200_000)) * p.l
    a, b = A.classify(x, y), B.classify(x, y)
    m = np.flatnonzero(b.straight & (b.region == Region.REGION_I) & ~a.straight & (a.region != Region.CAPTURED))
    out += [("uniform", float(x[i]), float(y[i])) for i in m[:n_uniform]]
    (bx, by), (ex, ey) = S.bup, S.barrier_end
    d = np.array([ex - bx, ey - by])
    nrm = np.array([d[1], -d[0]]) / np.hypot(*d)          # away from the origin side of the BS
    t, o = rng.uniform(0, 1, 200_000), rng.uniform(0, 0.1 * p.l, 200_000)
    sx, sy = rng.choice([-1.0, 1.0], 200_000), rng.choice([-1.0, 1.0], 200_000)
    x = sx * (bx + t * d[0] + o * nrm[0])
    y = sy * (by + t * d[1] + o * nrm[1])
    a, b = A.classify(x, y), B.classify(x, y)
    m = np.flatnonzero(b.straight & (b.region == Region.REGION_I) & ~a.straight & (a.region != Region.CAPTURED))
    out += [("near the BS of P(Ve_max)", float(x[i]), float(y[i])) for i in m[:n_near]]
    return out


def _mirror_witnesses(p: GameParameters, cyc: Cycle) -> list[dict]:
    """The witness mirrored into the other quadrants (the symmetries of Eq. (1)), each solved afresh."""
    rows = []
    for sx, sy, name in ((-1, 1, "II"), (-1, -1, "III"), (1, -1, "IV")):
        q = (sx * cyc.q[0], sy * cyc.q[1])
        try:
            c = find_cycle(p, q)
            rows.append({"quadrant": name, "q": list(q), "witness": True, "t_A": c.t_A, "t_B": c.t_B,
                         "residual": c.residual, "min_distance_over_l": c.min_distance_over_l})
        except CycleError as exc:
            rows.append({"quadrant": name, "q": list(q), "witness": False, "kind": exc.kind, "reason": str(exc)})
    return rows


claim("theorem-2", "Instantaneous speed alone does not help", "Theorem 2",
      "The strategies agree on R_S and R_R', differ on R_S' - R_S, and Lemma 2 witnesses start in R_S' - R_S.",
      SEC5, depends=("lemma-1", "lemma-2", "theorem-1"), requires_capture=True,
      methods=("dense-grid-controls", "witness-sampling", "conclusion"), expected=Status.VERIFIED,
      scope={"table-1-stall": (
          "the contrast is checked on the Lemma 2 witnesses' plays, where Pi_P(Ve_max) captures; a capture guarantee "
          "of Pi_P(Ve_max) from every state is not claimed: as a feedback, Table 1's law stalls on the universal "
          "surface")},
      expected_reason=("the region-by-region comparison on a dense grid, Lemma 2 witnesses from R_S' - R_S, and the "
                       "witness re-played: Pi_P(Ve(t)) uncaptured over 200 periods while Pi_P(Ve_max) captures; the "
                       "theorem's quantifier over every strategy using Ve(t) alone is not computed"),
      general=True, cost=10, sampled=("dense-grid-controls", "witness-sampling"),   # conclusion: the witness re-played
      expect="dense-grid-controls=verified witness-sampling=verified conclusion=verified",
      samples="dense-grid-controls=152180|quick=38048 witness-sampling=24|quick=10")


@check("theorem-2")
def theorem_2(ctx: Context) -> Outcome:
    """The strategies agree on R_S and R_R', differ exactly on R_S' - R_S, where Lemma 2 witnesses start."""
    out = Outcome()
    p = ctx.params
    n = ctx.samples(400, 200, 1000)
    grid = controls_by_region(p, n)
    out.evidence["controls_by_region"] = grid
    c = grid["counts"]
    n_rs, n_band, n_rr, n_l1 = c["R_S"], c["R_S' - R_S"], c["R_R'"], c["R_S - R_S'"]
    ok_a = grid["n_counterexamples"] == 0 and grid["pi_ve_t_at_Ve_max_equals_pi_vmax"]
    out.method("dense-grid-controls", Status.VERIFIED if ok_a else Status.REFUTED,
               f"{grid['compared']} grid states ({grid['grid']}, all quadrants; {grid['left_out_disc_DS_or_boundary']} in the "
               f"disc, on the DS or within rounding of a boundary left out): Pi_P(Ve_max) and Pi_P(Ve(t)) at Ve(t) = Ve agree on "
               f"all {n_rs} states of R_S and all {n_rr} of R_R', differ on all {n_band} of R_S' - R_S; "
               f"{grid['n_counterexamples']} counterexamples; R_S - R_S' has {n_l1} states (Lemma 1); at "
               f"Ve(t) = Ve_max the two coincide everywhere: {grid['pi_ve_t_at_Ve_max_equals_pi_vmax']}",
               samples=grid["compared"])
    # (b) witnesses from sampled states of R_S' - R_S
    rng = np.random.default_rng(ctx.seed + 25)
    samples = _band_samples(p, rng, ctx.samples(12, 3), ctx.samples(8, 3))
    starts = cycle_starts(p, [s[1] for s in samples], [s[2] for s in samples])
    rows = []
    for (stratum, x, y), s in zip(samples, starts):
        row = {"stratum": stratum, "q": [x, y], "witness": False}
        if s.admits:
            try:
                cyc = find_cycle(p, (x, y))
                row.update(witness=True, t_A=cyc.t_A, t_B=cyc.t_B, residual=cyc.residual,
                           floquet_moduli=[abs(m) for m in cyc.multipliers])
            except CycleError as exc:
                row.update(kind=exc.kind, reason=str(exc))
        else:
            row.update(kind="no-crossing", reason=s.reason)
        rows.append(row)
    witness, report, pw = witness_search(p)
    mirrored = _mirror_witnesses(pw, witness) if witness is not None else []
    by = {}
    for r in rows:
        d = by.setdefault(r["stratum"], {"states": 0, "witnesses": 0})
        d["states"] += 1
        d["witnesses"] += r["witness"]
    map_ = _crossing_map(p, ctx.samples(0.05, 0.1, 0.025))
    out.evidence.update({"sampled_states": rows, "by_stratum": by, "without_witness": [r for r in rows if not r["witness"]],
                         "lemma_2_witness": None if witness is None else witness.evidence(),
                         "mirrored_witnesses": mirrored, "quadrant_I_crossing_map": map_})
    found = sum(r["witness"] for r in rows)
    n_all = found + (witness is not None) + sum(m["witness"] for m in mirrored)
    fr = ", ".join(f"{k}: {v['witnesses']}/{v['states']}" for k, v in by.items())
    st_b = Status.VERIFIED if n_all else Status.FAILED   # no witness found on the samples: undecided, not a refutation
    origin = _witness_origin(report, p)
    out.method("witness-sampling", st_b,
               f"{len(rows)} sampled states of R_S' - R_S start a checked two-arc Lemma 2 cycle at {found} ({fr}); the Lemma 2 "
               f"witness {'exists' if witness is not None else 'was not found'}"
               + (f" ({origin.strip()})" if origin and witness is not None else "")
               + (f" and its mirror images in quadrants II-IV close too ({sum(m['witness'] for m in mirrored)}/3)"
                  if mirrored else "")
               + f"; on a quadrant-I grid (spacing {map_['step_over_l']:g} l) {map_['admit']} of {map_['states']} states of "
               f"R_S' - R_S ({map_['fraction']:.1%}) pass the crossing test"
               + (f", all within {map_['max_distance_to_BS_over_l']:.3g} l of the BS of P(Ve_max): the witnesses start in a "
                  "small part of R_S' - R_S next to it, elsewhere the rotating orbit never comes back to the characteristic "
                  "through the start" if map_["admit"] else
                  " (the crossing region, if any, is narrower than this grid)"),
               samples=len(rows) + (witness is not None) + len(mirrored))   # the starts tried: sampled, searched, mirrored
    _conclusion(out, ctx, ok_a, witness, pw, origin if found == 0 else "")
    return out


#: periods of theorem-2's re-run of the Lemma 2 witness (lemma-2 runs PERIODS; here the followable horizon, capped)
CONCLUSION_PERIODS = 200


def conclusion_verdict(ok_a: bool, inst: dict | None, fixed: dict | None) -> tuple[Status, str]:
    """Theorem 2's conclusion for one witness, from the two plays of the same switching evader (pure: testable).

    ``inst``: the play of ``Pi_P(Ve(t))`` (``captured``, ``ended_by``, ``min_distance_over_l``, ``periods``);
    ``fixed``: that of ``Pi_P(Ve_max)`` (``captured``, ``capture_time``). Verified only if the grid comparison (a)
    holds, ``Pi_P(Ve(t))`` runs the whole horizon uncaptured outside the disc (``J = inf`` over it) and
    ``Pi_P(Ve_max)`` captures at a finite time; (a) failing refutes; a witness that is captured or stops early, or
    ``Pi_P(Ve_max)`` not capturing, decides nothing (failed).
    """
    if not ok_a:
        return Status.REFUTED, "(a) failed: the strategies do not agree outside R_S' - R_S as the argument needs"
    if inst is None or fixed is None:
        return Status.FAILED, "no Lemma 2 witness was found, so neither 'nor capture' nor 'nor reduce J' is witnessed"
    if inst["captured"] or inst["ended_by"] != "t_max" or not inst["min_distance_over_l"] > 1.0:
        return Status.FAILED, (f"the witness does not witness it: Pi_P(Ve(t)) against the switching evader ended by "
                               f"{inst['ended_by']} (captured: {inst['captured']}) within {inst['periods']} periods")
    if not fixed["captured"]:
        return Status.FAILED, "Pi_P(Ve_max) does not capture against the same evader: no finite J to compare with"
    return Status.VERIFIED, ""


def _conclusion(out: Outcome, ctx: Context, ok_a: bool, witness: Cycle | None, pw: GameParameters, origin: str) -> None:
    """``conclusion``: the Lemma 2 witness re-played (lemma-2's machinery: :func:`play_cycles`) under ``Pi_P(Ve(t))`` and
    under ``Pi_P(Ve_max)`` against the same switching evader, over the periods a fixed-time schedule can follow it."""
    inst = fixed = None
    n = 0
    if witness is not None:
        n = min(followable_periods(witness), ctx.samples(CONCLUSION_PERIODS, 50))
        # Pi_P(Ve_max) over lemma-2's horizon (its play stops at capture, tens of periods in): the capture is what counts
        a, b = play_cycles(pw, [(witness, n + 0.5, False), (witness, PERIODS + 0.5, True)], record=True, samples=8)
        tr = a.trajectories[0].arrays()
        inst = {"captured": bool(a.captured[0]), "ended_by": str(a.ended_by[0]), "periods": n,
                "t_end": float(a.t_end[0]), "min_distance_over_l": float(np.min(np.hypot(tr["x"], tr["y"])) / pw.l)}
        fixed = {"captured": bool(b.captured[0]),
                 "capture_time": float(b.capture_time[0]) if b.captured[0] else None}
    st, why = conclusion_verdict(ok_a, inst, fixed)
    out.evidence["conclusion_plays"] = {"periods": n, "pi_ve_t": inst, "pi_vmax": fixed,
                                        "start": None if witness is None else list(witness.q)}
    if st is Status.VERIFIED:
        detail = (origin + f"from the Lemma 2 witness q = ({witness_float(witness.q[0])}, {witness_float(witness.q[1])}) in R_S' - R_S, the "
                  f"switching evader (Ve_max for {witness.t_A:.6g}, Ve for {witness.t_B:.6g}, repeated) is not captured by "
                  f"Pi_P(Ve(t)) over {n} periods (t = {inst['t_end']:.6g}; min |x|/l = {inst['min_distance_over_l']:.6g}: "
                  f"J = inf over the simulated horizon) while Pi_P(Ve_max) captures it at T = {fixed['capture_time']:.6g}: "
                  "for this evader the instantaneous-speed strategy neither reduces J(Pi_P(Ve_max), .) nor captures, so "
                  "it guarantees neither; with (a), Pi_P(Ve(t)) differs from Pi_P(Ve_max) only on R_S' - R_S. Not "
                  "computed: the theorem's quantifier over every pursuer strategy that uses Ve(t) alone (only Pi_P(Ve(t)) "
                  "is played), and the horizon is finite (lemma-2 runs 1000 periods)")
    else:
        detail = why + ("; the theorem's quantifier over every strategy using Ve(t) alone is not computed in any case")
    out.method("conclusion", st, detail)


def _crossing_map(p: GameParameters, step: float) -> dict:
    """The crossing test of :func:`verify.paper.game.cycle.cycle_starts` on a quadrant-I grid of ``R_S' - R_S``."""
    A, B = Partition.from_params(p), Partition.from_params(p, p.Ve)
    top = 1.05 * B.surfaces.y_c
    g = np.arange(0.5 * step, top, step) * p.l
    X, Y = (v.ravel() for v in np.meshgrid(g, g))
    a, b = A.classify(X, Y), B.classify(X, Y)
    m = (b.straight & (b.region == Region.REGION_I) & ~a.straight & (a.region != Region.CAPTURED)
         & ~a.near_boundary & ~b.near_boundary)
    X, Y = X[m], Y[m]
    res = cycle_starts(p, X, Y)
    ok = np.array([r.admits for r in res])
    (bx, by), (ex, ey) = A.surfaces.bup, A.surfaces.barrier_end
    d = np.array([ex - bx, ey - by])
    t = np.clip(((X - bx) * d[0] + (Y - by) * d[1]) / (d @ d), 0, 1)
    dist = np.hypot(X - (bx + t * d[0]), Y - (by + t * d[1]))
    return {"step_over_l": step, "states": int(X.size), "admit": int(ok.sum()), "fraction": float(ok.mean()) if X.size else 0.0,
            "max_distance_to_BS_over_l": float(dist[ok].max() / p.l) if ok.any() else math.nan,
            "admitting_box": ([float(X[ok].min()), float(X[ok].max()), float(Y[ok].min()), float(Y[ok].max())]
                              if ok.any() else None),
            "simulator_failures": sum("simulator failed" in r.reason for r in res)}


# ----- key figures for the claim atlas (verify.paper.atlas) ---------------------------------------------------------------
@key_figure("lemma-2", "period of the cycle", "l/Vp")
def _cycle_period(evidence, params):
    """The period of the two-arc cycle found (the start of largest margin)."""
    t = evidence.get("period")
    return None if t is None else t * params.Vp_max / params.l

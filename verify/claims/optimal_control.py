"""Checks by CasADi minimum-time optimal control (issue 4): ``partition-ocp``, ``universal-surface``, ``dispersal-surface``.

The OCP side never uses the partition or the synthesis: for each state the evader's best
straight line is found by an outer maximization of the pursuer's minimum time, which is
a lower bound on the game value (the evader can commit to that line, and the pursuer's best
response to it is what the inner problem computes); the general multiple-shooting solve
confirms the structure of the pursuer's response.
"""
from __future__ import annotations

import math

import numpy as np

from ..game import Synthesis
from ..ocp import is_turn_tie, solve_batch, structured_min_time
from ..params import GameParameters
from ..registry import Context, Outcome, Status, check

__all__ = ["variant_parameters", "partition_label"]


def variant_parameters(p: GameParameters, more: bool = False) -> list[GameParameters]:
    """The paper's parameters and two others with the barrier open (a narrow and a wide robot).

    ``more`` (the thorough run) adds two more: a slow evader and a wide robot against a fast one.
    """
    out = [p]
    fracs = ((0.4, 0.75), (1.0, 0.5)) + (((0.6, 0.3), (0.9, 0.7)) if more else ())
    for b_frac, v_frac in fracs:
        q = GameParameters(l=p.l, b=b_frac * p.l, Vp_max=p.Vp_max, Ve_max=v_frac * p.Vp_max,
                           Ve=0.5 * v_frac * p.Vp_max, q1=p.q1)
        if not q.barrier_closes:
            out.append(q)
    return out


def partition_label(u1: float, u2: float) -> str:
    """The first action named as the OCP names it."""
    if not (math.isfinite(u1) and math.isfinite(u2)):
        return "none"
    if u1 == u2:
        return "straight" if u1 > 0 else "backward"
    return "rotate_cw" if u1 > u2 else "rotate_ccw"


#: two rotation senses whose replies differ by at most this (relative) are tied (the solves are accurate to ~1e-8)
TURN_TIE_TOL = 1e-6
#: an OCP line bound and the synthesis' value agree to this (relative, ``(1 + V)``): partition-ocp's capture-time
#: verdict and the states ocp-multipliers compares at
VALUE_RTOL = 1e-4


def _turn_tie(r: dict, partition_action: str) -> bool:
    """Whether the OCP's first action is a tie between the two rotation senses (and the partition rotates too)."""
    tt = r.get("turn_times")
    if not tt or not (str(r.get("action")).startswith("rotate") and partition_action.startswith("rotate")):
        return False
    return is_turn_tie(tt, TURN_TIE_TOL)


def _stratified_states(Sy: Synthesis, per: int, rng) -> list[tuple[str, float, float]]:
    S = Sy.partition.surfaces
    l = S.l
    ext = max(4 * l, 2 * S.y_c)        # 4 l, or farther when the US starts beyond it (a small disc, a fast evader)
    x, y = rng.uniform(-1, 1, (2, 40000)) * ext
    keep = np.hypot(x, y) > 1.03 * l   # strata near the BS below are kept outside the disc the same way
    x, y = x[keep], y[keep]
    fam = Sy.value(x, y).family
    out = []
    for code, name in ((1, "I"), (3, "II"), (5, "III")):
        idx = np.flatnonzero(fam == code)
        for i in rng.choice(idx, size=min(per, idx.size), replace=False):
            out.append((name, float(x[i]), float(y[i])))
    k = max(1, per // 2)
    sgn = lambda: (rng.choice([-1.0, 1.0]), rng.choice([-1.0, 1.0]))
    margin = min(0.02, 0.1 * (S.usable_part_angle - S.s_c))   # the TS may be a short arc (barrier just open)
    ts_angles = rng.uniform(S.s_c + margin, S.usable_part_angle - margin, k) if margin > 0 else []
    for sv in ts_angles:
        tx, ty = (float(v) for v in S.transition_surface(sv))
        for f, name in ((0.98, "below TS"), (1.02, "above TS")):
            a, c = sgn()
            out.append((name, a * tx * f, c * ty * f))
    for t in rng.uniform(0.2, 0.8, k):
        bx, by = S.bup[0] + t * (S.barrier_end[0] - S.bup[0]), S.bup[1] + t * (S.barrier_end[1] - S.bup[1])
        for f, name in ((0.98, "inside BS"), (1.02, "outside BS")):
            a, c = sgn()
            if math.hypot(bx * f, by * f) > 1.01 * l:
                out.append((name, a * bx * f, c * by * f))
    for yy in rng.uniform(S.y_c * 1.1, ext, k):
        a, c = sgn()
        out.append(("beside US", a * 0.03 * l, c * yy))
    for xx in rng.uniform(1.2 * l, ext, k):
        a, c = sgn()
        out.append(("beside DS", a * xx, c * 0.03 * l))
    return out


@check("partition-ocp")
def partition_ocp(ctx: Context) -> Outcome:
    """First pursuer action and capture time: CasADi minimum-time play against the partition and the synthesis."""
    out = Outcome()
    rng = np.random.default_rng(ctx.seed + 4)
    per = ctx.samples(18, 2, 36)  # >= 300 states over three parameter sets by default (issue 4), ~1000 over five when thorough
    params_sets = variant_parameters(ctx.params, more=ctx.pick(False, thorough=True))
    rows, summary, confirm = [], {}, []
    for k, p in enumerate(params_sets):
        Sy = Synthesis.from_params(p)   # built once per parameter set: its tables take seconds
        states = _stratified_states(Sy, per, rng)
        res = solve_batch(p, [(a, c) for _, a, c in states], p.Ve_max, jobs=ctx.jobs)
        # the outer maximization ran solver-free (closed-form scan); IPOPT's own outer maximization confirms it
        # at the first state of every stratum
        first_of: dict[str, int] = {}
        for i, (name, _, _) in enumerate(states):
            first_of.setdefault(name, i)
        first = list(first_of.values())
        conf = solve_batch(p, [states[i][1:] for i in first], p.Ve_max, jobs=ctx.jobs, general=False, outer="ipopt")
        for i, r in zip(first, conf):
            confirm.append({"params": k, "stratum": states[i][0], "x": states[i][1], "y": states[i][2],
                            "scan_value": res[i]["value"], "ipopt_value": r["value"],
                            "scan_minus_ipopt": res[i]["value"] - r["value"]})
        part = Sy.partition
        xs = np.array([a for _, a, _ in states])
        ys = np.array([c for _, _, c in states])
        cl, F = part.classify(xs, ys), Sy.value(xs, ys)
        for (stratum, a, c), r, u1, u2, V in zip(states, res, cl.u1, cl.u2, F.V):
            act = partition_label(float(u1), float(u2))
            dv = r["value"] - float(V)
            rows.append({"params": k, "stratum": stratum, "x": a, "y": c, "partition_action": act, "ocp_action": r["action"],
                         "ocp_value": r["value"], "synthesis_value": float(V), "value_gap": dv,
                         "general_action": r.get("general_action"), "general_T": r.get("general_T"),
                         "general_switches": r.get("general_switches"), "general_converged": r.get("general_converged"),
                         "turn_times": r.get("turn_times"), "turn_tie": _turn_tie(r, act)})
    for row in rows:
        s = summary.setdefault(row["stratum"], {"n": 0, "action_agree": 0, "value_agree": 0, "worst_value_gap": 0.0})
        s["n"] += 1
        s["action_agree"] += row["partition_action"] == row["ocp_action"]
        ok_v = abs(row["value_gap"]) <= VALUE_RTOL * (1 + row["synthesis_value"])
        s["value_agree"] += ok_v
        s["worst_value_gap"] = max(s["worst_value_gap"], abs(row["value_gap"]))
    n = len(rows)
    act_tied = [r for r in rows if r["partition_action"] != r["ocp_action"] and r["turn_tie"]]
    act_bad = [r for r in rows if r["partition_action"] != r["ocp_action"] and not r["turn_tie"]]
    val_bad = [r for r in rows if abs(r["value_gap"]) > VALUE_RTOL * (1 + r["synthesis_value"])]
    gen_ok = [r for r in rows if r["general_converged"]]
    gen_confirms = [r for r in gen_ok if (r["general_action"] == r["ocp_action"]
                                          or (r["turn_tie"] and str(r["general_action"]).startswith("rotate")))
                    and (r["general_switches"] or 0) <= 1
                    and abs(r["general_T"] - r["ocp_value"]) <= 2e-3 * (1 + r["ocp_value"])]
    out.evidence.update({
        "states": n, "parameter_sets": [q.to_dict() for q in params_sets], "by_stratum": summary,
        "first_action_disagreements": act_bad[:10], "first_action_ties": len(act_tied), "tied_examples": act_tied[:5],
        "tie_rule": (f"the OCP's two rotation senses give the same time to {TURN_TIE_TOL:g} (1 + T) against the evader's "
                     "line (ocp.reply_by_turn_sense; the solves are accurate to ~1e-8): the OCP prefers neither, so a "
                     "partition action of the other rotation is a tie, and so is a general solve's"),
        "capture_time_disagreements": sorted(val_bad, key=lambda r: -abs(r["value_gap"]))[:10],
        "general_solves_converged": len(gen_ok), "general_confirms_structure": len(gen_confirms),
        "note": ("ocp_value is the evader's best straight line against the pursuer's best response (a lower bound on the game "
                 "value); a positive value_gap means the synthesis' value is below what the evader can force.")})
    strata_bad = sorted({r["stratum"] for r in act_bad})
    tied_strata = sorted({r["stratum"] for r in act_tied})
    out.method("first-action", Status.VERIFIED if not act_bad else Status.REFUTED,
               f"{n - len(act_bad) - len(act_tied)} of {n} states: the OCP's first pursuer action equals the partition's"
               + (f"; at {len(act_tied)} (in {tied_strata}) the partition takes the other rotation where the OCP's two "
                  f"rotation senses tie to {TURN_TIE_TOL:g} (1 + T) against the evader's best line (its maximum lies where "
                  "the two turns cross)" if act_tied else "")
               + (f"; {len(act_bad)} disagree, in {strata_bad}" if act_bad else ""))
    worst = max((abs(r["value_gap"]) for r in rows), default=0.0)
    by = {k: f"{v['value_agree']}/{v['n']}" for k, v in summary.items()}
    # the scan maximizes over twice IPOPT's headings: it may find a better line (scan above), never a worse one
    # beyond the two refinements' tolerance (1e-9 in alpha; the maximum is flat, so ~1e-8 in value)
    scan_short = [c for c in confirm if c["scan_minus_ipopt"] < -1e-6 * (1 + c["ipopt_value"])]
    out.evidence["outer_maximization"] = {
        "method": ("solver-free closed-form scan over 144 headings and 2001 rotation times with bounded refinements "
                   "(ocp.best_straight_line), IPOPT solving the pursuer's reply to the line found; value = the smaller "
                   "reply. Confirmed by IPOPT's own outer maximization (72 headings, each an IPOPT solve) at the first "
                   "state of every stratum"),
        "confirmed_states": len(confirm), "scan_below_ipopt": len(scan_short),
        "largest_abs_difference": max((abs(c["scan_minus_ipopt"]) for c in confirm), default=None),
        "states": confirm}
    cap_status = Status.REFUTED if val_bad else Status.VERIFIED
    if scan_short:
        cap_status = Status.FAILED
    out.method("capture-time", cap_status,
               f"{n - len(val_bad)} of {n} states agree to 1e-4 (1 + V); worst gap {worst:.3g}; by stratum {by}; the "
               f"solver-free outer maximization agrees with IPOPT's at {len(confirm) - len(scan_short)} of {len(confirm)} "
               f"sampled states" + (" (undecided: the scan found a worse line than IPOPT)" if scan_short else ""))
    out.figures.append(_trajectories_figure(ctx))
    out.method("general-confirms-structure", Status.VERIFIED if len(gen_confirms) == len(gen_ok) and gen_ok else Status.FAILED,
               f"the multiple-shooting solve (60 intervals, no assumed structure) converged at {len(gen_ok)} of {n} states and "
               f"confirmed rotate-then-straight (at most one switch, same first action or either rotation where the OCP ties, same time to 2e-3) at {len(gen_confirms)}")
    return out


def _trajectories_figure(ctx: Context) -> str:
    """A few general (unstructured) OCP solutions against the evader's best line, mapped to the reduced space."""
    from ..figures import OcpTrajectories, ocp_trajectories_figure
    from ..ocp import best_straight_line, general_min_time
    p = ctx.params
    trajs = []
    for x0, y0 in [(0.4, 1.4), (2.5, 1.0), (1.5, -2.0), (-3.0, 0.5), (0.3, 3.2), (-1.2, -1.4)][: ctx.samples(6, 2)]:
        x0, y0 = x0 * p.l, y0 * p.l          # in units of l: outside the disc at every scale
        _, alpha = best_straight_line(p, x0, y0, p.Ve_max)
        g = general_min_time(p, x0, y0, alpha, p.Ve_max, N=60)
        if not g.converged or g.times is None:
            continue
        t = g.times
        E = np.array([x0, y0])[:, None] + p.Ve_max * t[None, :] * np.array([[math.sin(alpha)], [math.cos(alpha)]])
        rel = E - g.states[:2]
        th = g.states[2]
        trajs.append((rel[0] * np.sin(th) - rel[1] * np.cos(th), rel[0] * np.cos(th) + rel[1] * np.sin(th), ""))
    return ctx.save_figure(ocp_trajectories_figure(p, OcpTrajectories(tuple(trajs))), "ocp_trajectories",
                           caption="CasADi minimum-time trajectories in the reduced space, one per sampled region, over the partition P(Ve_max).")


@check("universal-surface")
def universal_surface(ctx: Context) -> Outcome:
    """On the US: is straight-on pursuit with the evader running directly away optimal? The value against the OCP bound."""
    out = Outcome()
    p = ctx.params
    Sy = Synthesis.from_params(p)
    S = Sy.partition.surfaces
    ys = S.y_c * np.array(ctx.pick([1.05, 1.5, 2.0, 3.0, 5.0], quick=[1.5, 3.0]))
    states = [(0.0, float(v)) for v in ys] + [(0.0, -float(v)) for v in ys[:2]]
    res = solve_batch(p, states, p.Ve_max, jobs=ctx.jobs)
    rows = []
    for (a, c), r in zip(states, res):
        formula = (abs(c) - p.l) / (p.Vp_max - p.Ve_max)
        radial = structured_min_time(p, a, c, 0.0 if c > 0 else math.pi, p.Ve_max)
        rows.append({"x": a, "y": c, "US_value": formula, "ocp_value": r["value"], "gain": r["value"] - formula,
                     "evader_best_alpha_deg": math.degrees(r["alpha"]), "pursuer_reply": r["action"],
                     "against_radial_flight": {"T": radial.T, "first_action": radial.first_action}})
    consistent = all(abs(row["against_radial_flight"]["T"] - row["US_value"]) <= 1e-6 * (1 + row["US_value"]) for row in rows)
    out.evidence.update({"states": rows, "domain": f"the y-axis at |y| in {list(np.round(ys, 4))}"})
    out.method("radial-flight-consistency", Status.VERIFIED if consistent else Status.REFUTED,
               "against an evader running directly away the pursuer's best reply is straight pursuit with T = (|y| - l)/(Vp - Ve)"
               if consistent else "the radial-flight time differs from the US formula")
    bad = [row for row in rows if row["gain"] > 1e-6 * (1 + row["US_value"])]
    if bad:
        w = max(bad, key=lambda r: r["gain"])
        out.method("evader-optimality-ocp", Status.REFUTED,
                   f"at {len(bad)} of {len(rows)} US states a straight line off the axis forces a later capture: at (0, {w['y']:.4g}) "
                   f"running {w['evader_best_alpha_deg']:.3g} deg off the heading gives {w['ocp_value']:.6g} > {w['US_value']:.6g} "
                   "against the pursuer's best reply (a lower bound on the value)")
        out.erratum(
            kind="false", location="Sec. 4.2, Table 1 (US), Lemma 5",
            printed="on the US the pursuer goes straight and the evader runs directly away (V = (y - l)/(Vp - Ve))",
            derived=f"the evader does better by running obliquely: at (0, {w['y']:.4g}) it forces {w['ocp_value']:.6g} > {w['US_value']:.6g}",
            detail=("CasADi minimum-time replies (rotate-then-straight, confirmed by an unstructured multiple-shooting solve) to an "
                    "evader running on a straight line off the axis; since the evader can commit to that line, the value on the US "
                    "is at least that, above the printed one. Radial flight is the evader's worst straight line near the axis "
                    "(the pursuer then needs no turn)."),
            witness=w,
        )
    else:
        out.method("evader-optimality-ocp", Status.VERIFIED, "no straight line beats radial flight on the sampled US states")
    return out


@check("dispersal-surface")
def dispersal_surface(ctx: Context) -> Outcome:
    """On the DS (the x-axis): the two tied pursuer actions (turn to the front or to the back) give the same value."""
    out = Outcome()
    p = ctx.params
    Sy = Synthesis.from_params(p)
    xs = p.l * np.array(ctx.pick([1.3, 2.0, 3.0, 5.0], quick=[2.0, 3.5]))
    states = [(float(v), 0.0) for v in xs] + [(-float(xs[0]), 0.0)]
    res = solve_batch(p, states, p.Ve_max, jobs=ctx.jobs)
    rows, ties = [], 0
    for (a, c), r in zip(states, res):
        # the two plays the DS ties: turn clockwise and drive forwards, or counter-clockwise and drive backwards
        # (mirrored for x < 0), each the pursuer's best of its kind against the evader's best line
        cw = (1, 1) if a > 0 else (-1, 1)
        ccw = (-1, -1) if a > 0 else (1, -1)
        front = structured_min_time(p, a, c, r["alpha"], p.Ve_max, combos=(cw,))
        back = structured_min_time(p, a, c, r["alpha"], p.Ve_max, combos=(ccw,))
        tied = abs(front.T - back.T) <= 1e-7 * (1 + front.T) and front.first_action != back.first_action
        ties += tied
        rows.append({"x": a, "y": c, "ocp_value": r["value"], "alpha_deg": math.degrees(r["alpha"]),
                     "front": {"T": front.T, "first_action": front.first_action},
                     "back": {"T": back.T, "first_action": back.first_action}, "tied": tied,
                     "synthesis_value": float(Sy.value(a, c).V)})
    out.evidence.update({"states": rows})
    out.method("mirror-tie", Status.VERIFIED if ties == len(rows) else Status.REFUTED,
               f"{ties} of {len(rows)} DS states: turning to face the evader (then forwards) and turning to put it behind "
               "(then backwards) give the same minimum time against the evader's best line: the optimal play is not unique")
    gap = max(rows, key=lambda r: abs(r["synthesis_value"] - r["ocp_value"]))
    out.evidence["synthesis_value_gap"] = (
        f"synthesis - OCP bound up to {gap['synthesis_value'] - gap['ocp_value']:+.3g} (at x = {gap['x']:g}): the evader's "
        "best committed line is a weak lower bound on the DS (hji-corner: the HJI value lies above both); the paper "
        "states no value here")
    _ds_against_hji(out, p, rows, ctx)
    return out


def _ds_against_hji(out: Outcome, p: GameParameters, rows: list, ctx: Context) -> None:
    """``hji-corner``: on the DS the HJI value has a ridge with a corner (non-zero one-sided slope across the x-axis), and
    the HJI pursuer's controls just above and below it are the two tied rotations; the DS value against the reference.

    The one-sided slope ``(T(x, 0) - T(x, d)) / d`` is Richardson-extrapolated over the three grids at ``d = 0.05 l``
    and ``0.1 l``: a corner keeps the slope as ``d`` halves, a smooth ridge (``T_y = 0``) halves it.
    """
    from ..game.reference import ValueReference, ridge_has_corner, ridge_slopes
    R = ValueReference.solve(p, p.Ve_max, ctx.depth)
    fields = R.fields
    ds_rows = []
    for r in rows:
        x0 = abs(r["x"])
        ds = np.array([0.05, 0.1]) * p.l
        res = ridge_slopes(fields, x0, ds)
        if res is None:
            ds_rows.append({"x": r["x"], "inside_hji_box": False})
            continue
        slopes, errs = (a.tolist() for a in res)
        up = fields[-1].pursuer_controls(np.array([x0]), np.array([2 * fields[-1].spec.h]))
        dn = fields[-1].pursuer_controls(np.array([x0]), np.array([-2 * fields[-1].spec.h]))
        omega_up, omega_dn = float(up[1][0] - up[0][0]), float(dn[1][0] - dn[0][0])   # sign of (u2 - u1)/(2b)
        ref = R.value(np.array([r["x"]]), np.array([0.0]))
        corner = ridge_has_corner(res[0], res[1])
        ds_rows.append({"x": r["x"], "inside_hji_box": True, "one_sided_slope": slopes, "slope_error": errs,
                        "d": ds.tolist(), "corner": corner,
                        "hji_rotation_sense_above_below": [float(np.sign(omega_up)), float(np.sign(omega_dn))],
                        "hji_value": float(ref.hji[0]), "hji_error": float(ref.hji_error[0]),
                        "synthesis_value": r["synthesis_value"], "ocp_lower_bound": r["ocp_value"]})
    inside = [d for d in ds_rows if d["inside_hji_box"]]
    out.evidence["hji_on_ds"] = {"states": ds_rows, "grids": [f.spec.h for f in fields]}
    if not inside:
        out.method("hji-corner", Status.SKIPPED, "no DS state inside the HJI state box within its horizon")
        return
    ok = all(d["corner"] and abs(d["hji_rotation_sense_above_below"][0]) == 1   # nan or 0: not a rotation
             and d["hji_rotation_sense_above_below"][0] == -d["hji_rotation_sense_above_below"][1]
             and d["ocp_lower_bound"] <= d["hji_value"] + d["hji_error"] for d in inside)
    vals = "; ".join(f"x = {d['x']:g}: HJI {d['hji_value']:.4g} +- {d['hji_error']:.2g}, synthesis {d['synthesis_value']:.4g}, "
                     f"line bound {d['ocp_lower_bound']:.4g}, one-sided slope {d['one_sided_slope'][0]:.3g} +- "
                     f"{d['slope_error'][0]:.2g} (at d = 0.05 l) vs {d['one_sided_slope'][1]:.3g} (0.1 l)" for d in inside)
    out.method("hji-corner", Status.VERIFIED if ok else Status.FAILED,
               f"the HJI value has a ridge with a corner on the DS at {len(inside)} of {len(ds_rows)} states (the others "
               f"lie beyond the HJI box or its horizon), the HJI pursuer rotates one way just above the axis and the other "
               f"way just below (the two tied actions), and the line bound lies below the HJI value: {vals}")


def costate_outcome(out: Outcome, ctx: Context) -> None:
    """The OCP's multipliers of the initial-state constraint against ``grad V`` of the synthesis (Regions I and II).

    ``dT*/dE0 = grad V`` holds where the evader's best committed line is its optimal play, with a unique pursuer
    reply: states where the line's bound differs from the synthesis' value (beyond partition-ocp's 1e-4 (1 + V)) or
    where the pursuer's two rotation senses tie against it (the max-min sits on a crossing, whose multiplier is one
    branch's) are excluded with the reason, and the next sampled state of the family is taken.
    """
    from ..ocp import best_straight_line, general_min_time, reply_by_turn_sense
    p = ctx.params
    Sy = Synthesis.from_params(p)
    rng = np.random.default_rng(ctx.seed + 6)
    x, y = rng.uniform(-2.0, 2.0, (2, 20000)) * p.l
    F = Sy.value(x, y)
    want = ctx.samples(4, 1)
    N = 120
    rows, excluded = [], []
    for code in (1, 3):
        taken = 0
        for i in np.flatnonzero((F.family == code) & (np.hypot(x, y) > 1.05 * p.l))[: 10 * want]:
            if taken == want:
                break
            xi, yi, Vi = float(x[i]), float(y[i]), float(F.V[i])
            bound, alpha = best_straight_line(p, xi, yi, p.Ve_max)
            turns = reply_by_turn_sense(p, xi, yi, alpha, p.Ve_max)
            if abs(bound - Vi) > VALUE_RTOL * (1 + Vi):
                excluded.append({"x": xi, "y": yi, "family": code, "reason": "line bound differs from the synthesis",
                                 "line_bound": bound, "synthesis_value": Vi})
                continue
            if is_turn_tie(turns, TURN_TIE_TOL):
                excluded.append({"x": xi, "y": yi, "family": code, "reason": "the two rotation senses tie",
                                 "turn_times": list(turns)})
                continue
            taken += 1
            g = general_min_time(p, xi, yi, alpha, p.Ve_max, N=N)
            if not g.converged:
                rows.append({"x": xi, "y": yi, "converged": False})
                continue
            lam = np.array(g.extra["costate0"][:2])
            grad = np.array([float(F.Vx[i]), float(F.Vy[i])])
            rows.append({"x": xi, "y": yi, "family": int(F.family[i]), "ocp_costate": lam.tolist(),
                         "grad_V": grad.tolist(), "relative_error": float(np.linalg.norm(lam - grad) / np.linalg.norm(grad)),
                         "converged": True})
    errs = [r["relative_error"] for r in rows if r["converged"]]
    tol = 2e-2  # the switch is located only to one interval of the N = 120 grid (<= 2% of the capture time here)
    out.evidence["ocp_multipliers"] = {"states": rows, "excluded": excluded, "N": N, "tolerance": tol,
                                       "meaning": "multiplier of the initial-state constraint = dT*/dE0 = grad V at the evader's optimum"}
    ok = bool(errs) and max(errs) <= tol and len(errs) == len(rows)
    out.method("ocp-multipliers", Status.VERIFIED if ok else Status.FAILED if not errs or len(errs) < len(rows) else Status.REFUTED,
               f"CasADi/IPOPT multipliers at t = 0 against grad V at {len(errs)} states of Regions I and II: worst relative "
               f"error {max(errs) if errs else float('nan'):.2e} (tolerance {tol:g}, the grid resolution of the switch)"
               + (f"; {len(excluded)} sampled state(s) excluded (line bound off the synthesis, or a tie of the two turns)"
                  if excluded else ""))

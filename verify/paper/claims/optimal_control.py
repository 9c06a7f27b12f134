"""The partition against CasADi minimum-time optimal control (issue 4): ``partition-ocp`` and the corrected
``partition-ocp-corrected`` (the singular surfaces against it: :mod:`.singular_surfaces`).

The OCP side never uses the partition or the synthesis: for each state the evader's best
straight line is found by an outer maximization of the pursuer's minimum time, which is
a lower bound on the game value (the evader can commit to that line, and the pursuer's best
response to it is what the inner problem computes); the general multiple-shooting solve
confirms the structure of the pursuer's response. A lower bound counts one way
(:func:`verify.paper.ocp.classify_bound`): above the synthesis' V it refutes V, within tolerance it shows the
evader can force V, below it says nothing either way.
"""
from __future__ import annotations

import math
import time

import numpy as np

from verify.paper.certify.reply_methods import (SLACK, lower_bound_method, record_lower_bound_method, record_witness_method,
                                               witness_method)
from verify.paper.certify.reply_values import synthesis_value_enclosure, value_enclosure_from_float
from verify.paper.game import Synthesis
from verify.paper.game.corrected import CorrectedSynthesis
from verify.paper.ocp import (BOUND_MEANING, BOUND_RTOL, TURN_TIE_TOL, best_straight_line, classify_bound, general_min_time,
                              is_turn_tie, lower_bound, solve_batch)
from verify.paper.params import GameParameters
from verify.prover.arb import NegativeControlError, dyadic_above
from verify.core import Context, Outcome, Status, check, key_figure
from verify.core.cache import Cache
from verify.paper.claims._common import variant_parameters, witness_float
from verify.paper.claims._spec import CORRECTED, SEC4, claim

__all__ = ["variant_parameters", "partition_label", "lower_bound", "classify_bound", "classify_first_action",
           "classify_rows", "stratum_table", "decide_corrected", "corrected_samples", "partition_solves", "BOUND_RTOL",
           "BOUND_MEANING"]


def partition_label(u1: float, u2: float) -> str:
    """The first action named as the OCP names it."""
    if not (math.isfinite(u1) and math.isfinite(u2)):
        return "none"
    if u1 == u2:
        return "straight" if u1 > 0 else "backward"
    return "rotate_cw" if u1 > u2 else "rotate_ccw"


#: the one cache (namespace ``ocp``): the solves partition-ocp and partition-ocp-corrected share
_CACHE = Cache()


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
            if math.hypot(tx * f, ty * f) > 1.01 * l:   # a TS hugging the disc (a slow evader): 0.98 of it may be inside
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


#: the unstructured (60-interval) reply and the rotate-then-straight one agree to this (relative): the multiple
#: shooting grid places the switch only to one interval
GENERAL_RTOL = 2e-3

#: the classes of :func:`classify_first_action` that neither confirm nor refute the partition's first action
NEUTRAL_ACTIONS = ("turn tie", "other turn against a sub-optimal line")


def first_action_rule_control() -> dict:
    """The negative and positive controls of the first-action rules (issue 15): :func:`verify.paper.ocp.is_turn_tie` and
    :func:`classify_first_action` on known cases, before partition-ocp judges its states by them (a rule that called
    every rotation a tie would hide every disagreement). Raises :class:`~verify.paper.certify.NegativeControlError`."""
    cases = [("equal senses, both beat straight: a tie", is_turn_tie((2.0, 2.0, 3.0), TURN_TIE_TOL), True),
             ("one sense strictly better: no tie", is_turn_tie((2.0, 2.5, 3.0), TURN_TIE_TOL), False),
             ("equal senses, neither beats straight: no tie", is_turn_tie((2.0, 2.0, 2.0), TURN_TIE_TOL), False),
             ("opposite rotations, no tie, line within V: disagree",
              classify_first_action("rotate cw", "rotate ccw", False, "within"), "disagree"),
             ("opposite rotations at a tie: turn tie", classify_first_action("rotate cw", "rotate ccw", True, "within"),
              "turn tie"),
             ("straight against a rotation: disagree", classify_first_action("straight", "rotate cw", True, "below"),
              "disagree")]
    wrong = [f"{name}: {got!r}" for name, got, want in cases if got != want]
    if wrong:
        raise NegativeControlError("the first-action rules' control failed: " + "; ".join(wrong))
    return {"cases": [name for name, _, _ in cases], "passed": True}


def classify_first_action(partition_action: str, ocp_action: str, turn_tie: bool, bound_class: str) -> str:
    """The OCP's first pursuer action (its best reply to the evader's committed line) against the partition's (Table 1).

    ``"agree"``; ``"turn tie"`` (both rotate, opposite senses, and the OCP's two senses give the same time to
    :data:`TURN_TIE_TOL`: the OCP prefers neither); ``"other turn against a sub-optimal line"`` (both rotate, opposite
    senses, at a state whose line bound lies below V: a pursuer that knows the evader's committed line, which is not
    the evader's optimal play there, turns toward the side that line goes, which the game's pursuer cannot know);
    ``"disagree"`` otherwise. The two middle classes neither confirm nor refute (:data:`NEUTRAL_ACTIONS`).
    """
    if partition_action == ocp_action or (ocp_action == "captured" and partition_action == "none"):
        return "agree"   # (both see the state inside the capture disc)
    if str(partition_action).startswith("rotate") and str(ocp_action).startswith("rotate"):
        if turn_tie:
            return "turn tie"
        if bound_class == "below":
            return "other turn against a sub-optimal line"
    return "disagree"


def classify_rows(rows: list[dict], rtol: float = BOUND_RTOL) -> list[dict]:
    """Each solved row with its signed gap ``gap = L - V`` (:func:`lower_bound`), its :func:`classify_bound` class and
    its :func:`classify_first_action` class (new dicts; the inputs are not changed)."""
    out = []
    for r in rows:
        L, V = lower_bound(r), float(r["synthesis_value"])
        cls = classify_bound(L, V, rtol)
        out.append({**r, "lower_bound": L, "gap": L - V if math.isfinite(L) and math.isfinite(V) else None,
                    "bound": cls,
                    "action_class": classify_first_action(r["partition_action"], r["ocp_action"], bool(r.get("turn_tie")), cls)})
    return out


def stratum_table(rows: list[dict]) -> dict[str, dict]:
    """Per stratum of classified rows (:func:`classify_rows`): counts of the bound classes, the signed gaps
    ``L - V`` (min, max), and the first-action classes."""
    out: dict[str, dict] = {}
    for r in rows:
        s = out.setdefault(r["stratum"], {"n": 0, "above": 0, "within": 0, "below": 0, "undecided": 0,
                                          "min_gap": math.inf, "max_gap": -math.inf, "first_action": {}})
        s["n"] += 1
        s[r["bound"]] += 1
        if r["gap"] is not None:
            s["min_gap"], s["max_gap"] = min(s["min_gap"], r["gap"]), max(s["max_gap"], r["gap"])
        s["first_action"][r["action_class"]] = s["first_action"].get(r["action_class"], 0) + 1
    for s in out.values():
        if not math.isfinite(s["min_gap"]):
            s["min_gap"] = s["max_gap"] = None
    return out


def _fmt_table(table: dict[str, dict], strata=None) -> str:
    """One line per stratum: ``name: above/within/below of n, L - V in [min, max]``."""
    parts = []
    for k, s in table.items():
        if strata is not None and k not in strata:
            continue
        rng = (f"L - V in [{s['min_gap']:+.2g}, {s['max_gap']:+.2g}]" if s["min_gap"] is not None else "no finite gap")
        parts.append(f"{k}: {s['above']} above / {s['within']} within / {s['below']} below of {s['n']}, {rng}")
    return "; ".join(parts)


#: intervals of the unstructured solve (:func:`~verify.paper.ocp.solve_batch` uses 60)
GENERAL_N = 60


def _short_rotation_sense(r: dict) -> bool:
    """Where the structured reply rotates for less than one interval of the unstructured grid (``t1 < T/N``), that
    grid can only blend the rotation into its first interval's drive, so its first action reads as straight; the
    first interval's turning sense (the sign of ``u1 - u2``, clockwise if positive) is what it resolves. True if that
    sense is the OCP's rotation."""
    ph, u0 = r.get("phases"), r.get("general_u0")
    if not (ph and u0 and str(r["ocp_action"]).startswith("rotate") and r["general_action"] in ("straight", "backward")):
        return False
    if not (0 < ph[0] < r["ocp_value"] / GENERAL_N):
        return False
    turn = u0[0] - u0[1]
    return turn > 0 if r["ocp_action"] == "rotate_cw" else turn < 0


def _structure_confirmed(r: dict) -> bool:
    """The unstructured reply confirms rotate-then-straight at a row: at most one switch, the same first action (either
    rotation where the OCP's senses tie; the same turning sense of the first interval where the rotation is shorter
    than one interval, :func:`_short_rotation_sense`) and the same time to :data:`GENERAL_RTOL`."""
    return bool(r.get("general_converged")) and (
        (r["general_action"] == r["ocp_action"] or (r.get("turn_tie") and str(r["general_action"]).startswith("rotate"))
         or _short_rotation_sense(r))
        and (r.get("general_switches") or 0) <= 1
        and abs(r["general_T"] - r["ocp_value"]) <= GENERAL_RTOL * (1 + r["ocp_value"]))


def _compute_solves(params: GameParameters, per: int, more: bool, seed: int, jobs: int, variants: bool = True) -> dict:
    """The OCP solves of ``partition-ocp``: stratified states of :func:`variant_parameters`, each solved by
    :func:`~verify.paper.ocp.solve_batch` (the evader's best line, the structured and the general reply), IPOPT's own outer
    maximization at the first state of every stratum, and the partition's action and the synthesis' V at each.

    Returns plain data: ``{"parameter_sets", "rows", "confirm"}`` (rows unclassified: see :func:`classify_rows`).
    """
    rng = np.random.default_rng(seed + 4)
    params_sets = variant_parameters(params, more=more) if variants else [params]
    rows, confirm = [], []
    for k, p in enumerate(params_sets):
        Sy = Synthesis.from_params(p)   # built once per parameter set: its tables take seconds
        states = _stratified_states(Sy, per, rng)
        res = solve_batch(p, [(a, c) for _, a, c in states], p.Ve_max, jobs=jobs)
        # the outer maximization ran solver-free (closed-form scan); IPOPT's own outer maximization confirms it
        # at the first state of every stratum
        first_of: dict[str, int] = {}
        for i, (name, _, _) in enumerate(states):
            first_of.setdefault(name, i)
        first = list(first_of.values())
        conf = solve_batch(p, [states[i][1:] for i in first], p.Ve_max, jobs=jobs, general=False, outer="ipopt")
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
            rows.append({"params": k, "stratum": stratum, "x": a, "y": c, "alpha": r["alpha"], "partition_action": act,
                         "ocp_action": r["action"], "ocp_value": r["value"], "synthesis_value": float(V),
                         "general_action": r.get("general_action"), "general_T": r.get("general_T"),
                         "general_switches": r.get("general_switches"), "general_converged": r.get("general_converged"),
                         "general_status": r.get("general_status"), "general_u0": r.get("general_u0"),
                         "phases": r.get("phases"),
                         "turn_times": r.get("turn_times"), "turn_tie": _turn_tie(r, act)})
    return {"parameter_sets": [q.to_dict() for q in params_sets], "rows": rows, "confirm": confirm}


def partition_solves(ctx: Context) -> dict:
    """:func:`_compute_solves` at the run's parameters, depth and seed, shared by ``partition-ocp`` and
    ``partition-ocp-corrected`` through the one cache (:class:`verify.core.cache.Cache`, namespace ``ocp``).

    The two claims run in different worker processes (``verify.core.runner``), so an in-process cache would not reach
    the second; the solves (about 40 s) are written once, keyed by the parameters, the depth's sample counts, the
    seed, the code they run (this module and everything it imports) and the package versions, so a change of any of
    them solves afresh; a lock keeps two processes from solving the same set twice. The answers do not depend on
    ``jobs`` (:func:`~verify.paper.ocp.solve_batch` cuts its warm-start chains the same way for any).
    """
    per = ctx.samples(18, 2, 36)  # >= 300 states over three parameter sets by default (issue 4), ~1000 over five when thorough
    more = ctx.pick(False, thorough=True)
    key = _CACHE.key("ocp", {"params": ctx.params.to_dict(), "per": per, "more": more, "seed": ctx.seed,
                             **({} if ctx.variants else {"variants": False})},
                     code=(__name__,), packages=("numpy", "scipy", "casadi"))
    with _CACHE.lock("ocp", [key]):
        data = _CACHE.get_json("ocp", key, valid=lambda d: isinstance(d, dict) and {"rows", "confirm"} <= set(d))
        if data is not None:
            return {**data, "from_cache": True}
        data = _compute_solves(ctx.params, per, more, ctx.seed, ctx.jobs, ctx.variants)
        _CACHE.put_json("ocp", key, data)   # inf and nan as JSON's Infinity/NaN: read back exactly
        return {**data, "from_cache": False}


def _outer_check(confirm: list[dict]) -> tuple[dict, list[dict]]:
    """The scan's outer maximization against IPOPT's at the confirmation states: evidence and the states where the
    scan found a worse line (beyond 1e-6 (1 + V): the two refinements' tolerances, the maximum being flat)."""
    short = [c for c in confirm if c["scan_minus_ipopt"] < -1e-6 * (1 + c["ipopt_value"])]
    return {"method": ("solver-free closed-form scan over 144 headings and 2001 rotation times with bounded refinements "
                       "(ocp.best_straight_line), IPOPT solving the pursuer's reply to the line found; value = the smaller "
                       "reply. Confirmed by IPOPT's own outer maximization (72 headings, each an IPOPT solve) at the first "
                       "state of every stratum"),
            "confirmed_states": len(confirm), "scan_below_ipopt": len(short),
            "largest_abs_difference": max((abs(c["scan_minus_ipopt"]) for c in confirm), default=None),
            "states": confirm}, short


#: what the capture-time tolerance covers, stated in the evidence of both partition claims
TOLERANCE_NOTE = (
    f"L and V are told apart beyond {BOUND_RTOL:g} (1 + V). The pursuer's replies are solved to ~1e-9 (IPOPT tol 1e-10; "
    "the closed-form reply refined to 1e-12 in the rotation time); the synthesis inverts its characteristics to a "
    "residual of 1e-9 (1 + |X|); the evader's heading is located by a bounded search to about sqrt(eps)|alpha| + 1e-10 "
    "(~5e-8 rad), which at a kinked maximum (the line where two pursuer replies cross) costs up to |dT/dalpha| x 5e-8, "
    "below 1e-6 here; the scan and IPOPT's own outer maximization agree to the largest difference reported. A missed "
    "heading only lowers L (any committed line is a lower bound), so the tolerance matters for 'within', never for "
    "'above': L is a lower bound up to the optimality of the pursuer's reply, which the unstructured multiple-shooting "
    "solve checks (L is the smaller of the two replies).")


def _bound_erratum(out: Outcome, rows: list[dict], parameter_sets: list[dict], claim: str | None = None) -> dict:
    """The ``false`` erratum of ``partition-ocp``'s capture time: the state where the evader's line exceeds V most."""
    above = [r for r in rows if r["bound"] == "above"]
    paper = [r for r in above if r["params"] == 0]   # the paper's own parameters first: where it uses the claim
    w = max(paper or above, key=lambda r: r["gap"])
    q = parameter_sets[w["params"]]
    witness = {"parameters": {k: q[k] for k in ("l", "b", "Vp_max", "Ve_max", "Ve")}, "stratum": w["stratum"],
               "x": w["x"], "y": w["y"], "evader_heading_alpha_rad": w.get("alpha"), "lower_bound_L": w["lower_bound"],
               "synthesis_V": w["synthesis_value"], "L_minus_V": w["gap"], "pursuer_reply": w["ocp_action"],
               "structured_reply_T": w["ocp_value"], "general_reply_T": w.get("general_T")}
    strata = sorted({r["stratum"] for r in above})
    out.erratum(
        kind="false", location="Sec. 4.2-4.3, Table 1 (Region III, US)",
        printed=("the time-optimal play of the partition (in Region III rotate in place until aligned, then straight, with "
                 "the evader fleeing along the axis) gives the capture time, the same as minimum-time optimal control"),
        derived=(f"in {', '.join(strata)} an evader committed to one straight line forces a later capture than the "
                 f"synthesis of that play: at ({witness_float(w['x'])}, {witness_float(w['y'])}) with b = {q['b']:g}, Ve_max = {q['Ve_max']:g} "
                 f"(l = {q['l']:g}, Vp = {q['Vp_max']:g}) the line bound is {w['lower_bound']:.6g} > V = "
                 f"{w['synthesis_value']:.6g} (by {w['gap']:.3g})"),
        detail=("CasADi/IPOPT minimum-time replies of the pursuer (rotate-then-straight, and an unstructured 60-interval "
                "multiple-shooting solve that found no better reply) to an evader committed to its best straight line "
                "(heading alpha, clockwise from the pursuer's initial heading); since the evader can commit to that "
                "line, the value is at least the smaller reply, above the synthesis's V"),
        witness=witness, **({"claim": claim} if claim else {}))
    return witness


claim("partition-ocp", "Partition against minimum-time optimal control", "Sec. 4.2-4.3",
      "At sampled states in every region, minimum-time solutions give the same first pursuer "
      "action and the same capture time as the analytic synthesis.",
      SEC4, depends=("table-1", "universal-surface", "theorem-5"),
      methods=("first-action", "capture-time", "general-confirms-structure", "reply-bound-witness"),
      expected=Status.REFUTED, expected_reason=("the OCP value is the evader's best committed line, a lower bound on the "
                                                "value, so it counts against V only where it lies above: in Region III and "
                                                "beside the US it does (the evader forces a later capture than the synthesis "
                                                "of the paper's play, rotate until aligned then straight); in Regions I, II "
                                                "and around the TS and BS it forces V; beside the DS it lies below V "
                                                "(consistent, not confirmed); reply-bound-witness re-proves the "
                                                "largest excesses in Arb (V exact on the US, Krawczyk-enclosed in "
                                                "Region III)"),
      requires_capture=True,
      general=True, cost=45, sampled=("first-action", "capture-time", "general-confirms-structure"),
      expect="first-action=verified capture-time=refuted general-confirms-structure=verified reply-bound-witness=refuted",
      samples="first-action=303|quick=33 capture-time=309|quick=35 general-confirms-structure=309|quick=35")


@check("partition-ocp")
def partition_ocp(ctx: Context) -> Outcome:
    """First pursuer action and capture time: CasADi minimum-time play against the partition and the synthesis.

    The OCP value at a state is the evader's best committed straight line against the pursuer's best reply: a LOWER
    bound on the game value. It counts against the synthesis only where it exceeds V (:func:`verify.paper.ocp.classify_bound`); a bound
    below V is consistent with it and confirms nothing. ``reply-bound-witness`` re-proves the largest excesses in Arb
    (:func:`_partition_reply_bound`).
    """
    out = Outcome()
    out.evidence.setdefault("negative_controls", {})["first-action-rules"] = first_action_rule_control()
    data = partition_solves(ctx)
    rows = classify_rows(data["rows"])
    table = stratum_table(rows)
    n = len(rows)
    outer, scan_short = _outer_check(data["confirm"])
    out.evidence.update({
        "states": n, "parameter_sets": data["parameter_sets"], "by_stratum": table,
        "bound_classes": BOUND_MEANING, "tolerance": TOLERANCE_NOTE, "outer_maximization": outer,
        "solves_from_cache": data.get("from_cache", False),
        "gap_sign": "gap = L - V, L the evader's line bound (a lower bound on the value), V the synthesis",
        "tie_rule": (f"the OCP's two rotation senses give the same time to {TURN_TIE_TOL:g} (1 + T) against the evader's "
                     "line (ocp.reply_by_turn_sense; the solves are accurate to ~1e-8): the OCP prefers neither, so a "
                     "partition action of the other rotation is a tie, and so is a general solve's"),
        "rows_by_state": [{k: r[k] for k in ("params", "stratum", "x", "y", "partition_action", "ocp_action", "general_action",
                                             "lower_bound", "synthesis_value", "gap", "bound", "action_class")} for r in rows],
    })
    # first action
    acts = {c: [r for r in rows if r["action_class"] == c] for c in ("agree", "disagree") + NEUTRAL_ACTIONS}
    bad = acts["disagree"]
    out.evidence["first_action_disagreements"] = bad[:10]
    out.evidence["first_action_neutral_examples"] = [r for c in NEUTRAL_ACTIONS for r in acts[c][:3]]
    neutral = "; ".join(f"{len(acts[c])} {c} (in {sorted({r['stratum'] for r in acts[c]})})" for c in NEUTRAL_ACTIONS if acts[c])
    decided = n - sum(len(acts[c]) for c in NEUTRAL_ACTIONS)
    if bad:
        w = bad[0]
        out.erratum(kind="false", location="Table 1",
                    printed="the partition's first pursuer action is the minimum-time one",
                    derived=(f"at ({witness_float(w['x'])}, {witness_float(w['y'])}) (parameter set {w['params']}) the OCP's best reply to the "
                             f"evader's best line starts with {w['ocp_action']}, the partition with {w['partition_action']}, "
                             "and the OCP's two turns do not tie"),
                    detail="CasADi rotate-then-straight and unstructured replies to the evader's best committed line",
                    witness={**{k: w.get(k) for k in ("x", "y", "stratum", "partition_action", "ocp_action",
                                                      "general_action", "turn_times", "lower_bound", "synthesis_value")},
                             "parameters": data["parameter_sets"][w["params"]]})
    out.method("first-action", Status.VERIFIED if not bad and acts["agree"] else Status.REFUTED if bad else Status.FAILED,
               f"{len(acts['agree'])} of {decided} decided states: the OCP's first pursuer action (its best reply to the "
               f"evader's best line) equals the partition's" + (f"; {len(bad)} disagree, in {sorted({r['stratum'] for r in bad})}"
                                                                 if bad else "")
               + (f"; neither confirming nor refuting: {neutral} (a tie of the OCP's two rotation senses to "
                  f"{TURN_TIE_TOL:g} (1 + T), or the other turn of a pursuer that knows a committed line that forces less "
                  "than V)" if neutral else ""), samples=decided)
    # capture time: a lower bound counts one way
    above = [r for r in rows if r["bound"] == "above"]
    within = [r for r in rows if r["bound"] == "within"]
    below = [r for r in rows if r["bound"] == "below"]
    out.evidence["capture_time_above"] = sorted(above, key=lambda r: -r["gap"])[:10]
    out.evidence["capture_time_below_examples"] = sorted(below, key=lambda r: r["gap"])[:5]
    summary = (f"{len(above)} above V, {len(within)} within, {len(below)} below (consistent, not confirmed) of {n} states "
               f"(tolerance {BOUND_RTOL:g} (1 + V)); signed gaps L - V by stratum: {_fmt_table(table)}; the solver-free "
               f"outer maximization agrees with IPOPT's at {len(data['confirm']) - len(scan_short)} of "
               f"{len(data['confirm'])} sampled states")
    if above:
        w = _bound_erratum(out, rows, data["parameter_sets"])
        out.method("capture-time", Status.REFUTED,
                   f"the synthesis' V is not the value where the evader's committed line forces later capture: {summary}; "
                   f"worst at ({witness_float(w['x'])}, {witness_float(w['y'])}) in {w['stratum']}: L = {w['lower_bound_L']:.6g} > V = "
                   f"{w['synthesis_V']:.6g}", samples=n)
    elif scan_short or below or any(r["bound"] == "undecided" for r in rows):
        out.method("capture-time", Status.FAILED,
                   f"undecided: no bound above V, but V is not attained at every state: {summary}"
                   + (" (the scan found a worse line than IPOPT)" if scan_short else ""), samples=n)
    else:
        out.method("capture-time", Status.VERIFIED, f"the evader's best line forces V at every state: {summary}", samples=n)
    _partition_reply_bound(out, rows, data["parameter_sets"], ctx)
    out.figures.append(_trajectories_figure(ctx))
    gen_ok = [r for r in rows if r["general_converged"]]
    unconf = [r for r in gen_ok if not _structure_confirmed(r)]
    better = [r for r in unconf if r["general_T"] < r["ocp_value"] - GENERAL_RTOL * (1 + r["ocp_value"])]
    out.evidence["general_not_confirming"] = [
        {k: r.get(k) for k in ("params", "stratum", "x", "y", "ocp_action", "general_action", "general_switches",
                               "ocp_value", "general_T", "general_status", "turn_tie", "turn_times")} for r in unconf]
    short = [r for r in gen_ok if _structure_confirmed(r) and _short_rotation_sense(r)]
    out.method("general-confirms-structure",
               Status.VERIFIED if gen_ok and len(gen_ok) == n and not unconf else Status.FAILED,
               f"the multiple-shooting solve (60 intervals, no assumed structure) converged at {len(gen_ok)} of {n} states and "
               f"confirmed rotate-then-straight (at most one switch, same first action or either rotation where the OCP "
               f"ties, same time to {GENERAL_RTOL:g}) at {len(gen_ok) - len(unconf)}"
               + (f" ({len(short)} of them where the structured rotation lasts less than one of the {GENERAL_N} intervals "
                  f"(t1 < T/{GENERAL_N}): there the grid blends it into the first interval, read as straight, whose turning "
                  f"sense u1 - u2 is the OCP's)" if short else "")
               + (f"; not at {len(unconf)} (listed under general_not_confirming), of which {len(better)} with a shorter "
                  "time than the structured reply" if unconf else ""), samples=n)
    return out


def _parameter_set(ctx: Context, parameter_sets: list[dict], k: int) -> GameParameters:
    """The ``k``-th parameter set of the solves (:func:`variant_parameters`, stored by ``to_dict``): the run's own for
    ``k = 0``, else rebuilt with its ``q1`` (a default ``q1`` may lie inside a scaled capture disc)."""
    if k == 0:
        return ctx.params
    q = parameter_sets[k]
    return GameParameters(**{f: q[f] for f in ("l", "b", "Vp_max", "Ve_max", "Ve")}, q1=tuple(q["q1"]))


def _partition_reply_bound(out: Outcome, rows: list[dict], parameter_sets: list[dict], ctx: Context) -> None:
    """``reply-bound-witness`` of ``partition-ocp``: the states where the OCP's line bound exceeds the synthesis' V,
    re-proven in Arb (:mod:`verify.paper.certify.reply`), the erratum's witness first (the largest gap at the first
    parameter set with one). V is enclosed from its closed form (:func:`~verify.paper.certify.reply_values.synthesis_value_enclosure`:
    exact on the US, Krawczyk in Region III); a state of another family is undecided, and the next is tried."""
    t0 = time.perf_counter()
    above = [r for r in rows if r["bound"] == "above"]
    if not above:
        out.method("reply-bound-witness", *record_witness_method(out, witness_method(ctx.params, [])))
        return
    k = 0 if any(r["params"] == 0 for r in above) else min(r["params"] for r in above)
    p = _parameter_set(ctx, parameter_sets, k)
    ex = p.exact()
    Sy = Synthesis.from_params(p)   # built by the solves already unless they came from the file cache
    cands = []
    for r in sorted((r for r in above if r["params"] == k), key=lambda r: -r["gap"])[: ctx.samples(4, 2, 12)]:
        enc = synthesis_value_enclosure(Sy, ex, r["x"], r["y"])
        cands.append({"state": (r["x"], r["y"]), "alpha": r["alpha"], "speed": p.Ve_max, "ocp_bound": r["lower_bound"],
                      "claimed": enc["value"], "claimed_label": enc["how"], "reason": enc["reason"]})
    w = witness_method(p, cands, max_boxes=ctx.samples(20_000, 5_000, 100_000))
    out.method("reply-bound-witness", *record_witness_method(
        out, w, {"parameter_set": k, "seconds_in_all": round(time.perf_counter() - t0, 4)}))


#: strata of partition-ocp-corrected's three parts: agreement, the evader forcing later capture, neither
AGREEMENT_STRATA = ("I", "II", "below TS", "above TS", "inside BS", "outside BS")
LATER_STRATA = ("III", "beside US")
NEITHER_STRATA = ("beside DS",)


def decide_corrected(rows: list[dict], confirm: list[dict]) -> list[tuple[str, Status, str]]:
    """The verdicts of ``partition-ocp-corrected`` from classified rows (:func:`classify_rows`) and the outer
    maximization's confirmation states: ``[(method, status, detail), ...]``.

    * ``agreement``: in :data:`AGREEMENT_STRATA` the evader's best line forces the synthesis' V (``within``) at every
      state where the pursuer's two rotation senses do not tie against it; at a tie (the line at the crossing of the
      two turns) it may lie below V; and no state of these strata or of :data:`NEITHER_STRATA` lies above V.
    * ``later-capture``: in :data:`LATER_STRATA` the line forces a later capture than V (``above``) at every state.
    * ``first-action``: no first-action class ``disagree`` in any stratum.

    A part that its evidence does not support is ``failed``, with the states that break it; an outer maximization
    that found a worse line than IPOPT's makes ``agreement`` undecided (a missed heading lowers L). A line bound above
    V in the agreement strata or beside the DS refutes ``agreement``: the value exceeds V where (a) says it does not.
    """
    _, short = _outer_check(confirm)
    out = []
    agree, side, later = _corrected_parts(rows)
    table = stratum_table(rows)
    untied_off = [r for r in agree if not r.get("turn_tie") and r["bound"] != "within"]
    tied = [r for r in agree if r.get("turn_tie")]
    tied_below = [r for r in tied if r["bound"] == "below"]
    over = [r for r in agree + side if r["bound"] == "above"]
    ok = bool(agree) and not untied_off and not over and not short
    w = lambda rs: ", ".join(f"({r['x']:.4g}, {r['y']:.4g}) set {r['params']} {r['stratum']}: L - V = {r['gap']:+.3g}"
                             for r in rs[:4])
    detail = (f"{len(agree) - len(tied)} states of {', '.join(AGREEMENT_STRATA)} without a turn tie: the line forces V "
              f"(within {BOUND_RTOL:g} (1 + V)) at {len(agree) - len(tied) - len(untied_off)}; {len(tied)} at a tie of the "
              f"two turns ({len(tied_below)} of them below V: consistent, not confirmed); no state of these strata or "
              f"beside the DS above V: {not over}; by stratum {_fmt_table(table, AGREEMENT_STRATA + NEITHER_STRATA)}")
    if untied_off:
        detail += f"; not within V without a tie: {w(untied_off)}"
    if over:
        detail += f"; above V: {w(over)}"
    if short:
        detail += f"; undecided: the scan found a worse line than IPOPT at {len(short)} confirmation state(s)"
    # a line bound above V where the statement says none is, is a counterexample (a lower bound counts that way);
    # one below V only leaves the agreement unconfirmed
    out.append(("agreement", Status.REFUTED if over else Status.VERIFIED if ok else Status.FAILED, detail))
    not_above = [r for r in later if r["bound"] != "above"]
    gaps = [r["gap"] for r in later if r["bound"] == "above"]
    detail = (f"{len(later) - len(not_above)} of {len(later)} states of {', '.join(LATER_STRATA)}: the evader's best line "
              f"forces a later capture than V (so the value exceeds V there by at least L - V"
              + (f", from {min(gaps):.3g} to {max(gaps):.3g}" if gaps else "") + f"); {_fmt_table(table, LATER_STRATA)}")
    if not_above:
        detail += f"; not above V: {w(not_above)}"
    out.append(("later-capture", Status.VERIFIED if later and not not_above else Status.FAILED, detail))
    bad = [r for r in rows if r["action_class"] == "disagree"]
    neutral = sum(r["action_class"] in NEUTRAL_ACTIONS for r in rows)
    detail = (f"{sum(r['action_class'] == 'agree' for r in rows)} of {len(rows) - neutral} decided states in every stratum: "
              f"the OCP's first action against the evader's best line equals the partition's; {neutral} neither (tied "
              "turns, or the other turn against a line below V)" + (f"; disagree: {w(bad)}" if bad else ""))
    out.append(("first-action", Status.VERIFIED if rows and not bad else Status.FAILED, detail))
    return out


def _corrected_parts(rows: list[dict]) -> tuple[list[dict], list[dict], list[dict]]:
    """The rows of :data:`AGREEMENT_STRATA`, :data:`NEITHER_STRATA` and :data:`LATER_STRATA`, in that order."""
    return tuple([r for r in rows if r["stratum"] in strata] for strata in (AGREEMENT_STRATA, NEITHER_STRATA, LATER_STRATA))


def corrected_samples(rows: list[dict]) -> dict[str, int]:
    """How many of the classified ``rows`` each verdict of :func:`decide_corrected` is over: ``agreement`` the states of
    :data:`AGREEMENT_STRATA` and :data:`NEITHER_STRATA` (no bound above V in either), ``later-capture`` those of
    :data:`LATER_STRATA`, ``first-action`` the states whose first-action class decides (not :data:`NEUTRAL_ACTIONS`)."""
    agree, side, later = _corrected_parts(rows)
    return {"agreement": len(agree) + len(side), "later-capture": len(later),
            "first-action": sum(r["action_class"] not in NEUTRAL_ACTIONS for r in rows)}


claim("partition-ocp-corrected", "Partition against minimum-time optimal control, region by region",
      "Sec. 4.2-4.3 (corrected)",
      "Changed against the paper: agreement holds in Regions I and II and around the TS and BS, not in every region, and "
      "the capture-time comparison is one-sided (the OCP value is the evader's best committed straight line against the "
      "pursuer's best reply: a lower bound L on the value). At sampled states of three parameter sets with the barrier "
      "open: (a) in Regions I and II and on both sides of the TS and the BS, L equals the synthesis's V to 1e-5 (1 + V) "
      "wherever the pursuer's two rotation senses do not tie against the line (so the value is at least V there: V is "
      "attained from below; that the pursuer can hold the evader to V is not shown by this method), at a tie (near the "
      "DS) L may lie below V, and no L exceeds V in these strata nor beside the DS; (b) in Region III and beside the US "
      "the synthesis's V (the paper's play: rotate until aligned, then straight, the evader fleeing along the axis) is "
      "not the value: L > V at every sampled state, so the evader forces a later capture by at least L - V, and the "
      "value there is the corrected synthesis' V* of value-solution (L <= V*; conjectured the value, see there); (c) in every "
      "stratum the OCP's first pursuer action against the evader's best line equals the partition's, except where the "
      "OCP's two rotation senses tie (beside the DS), which neither confirms nor refutes.",
      CORRECTED, depends=("table-1",), requires_capture=True, corrects="partition-ocp",
      methods=("agreement", "later-capture", "first-action", "later-capture-certificate", "corrected-value"),
      expected=Status.VERIFIED,
      expected_reason=("numerical, the same CasADi solves as partition-ocp: the evader's straight-line bound L within "
                       "1e-5 (1 + V) of V at every untied state of Regions I, II, TS and BS (the synthesis is the value "
                       "there); L above V at every state of Region III and beside the US, which the corrected statement "
                       "excludes (finding synthesis-off-axis); first actions agree or tie"),
      cost=10,
      general=True, sampled=("agreement", "later-capture", "first-action", "later-capture-certificate",
                             "corrected-value"),
      expect="agreement=verified later-capture=verified first-action=verified later-capture-certificate=certified "
             "corrected-value=verified",
      samples="agreement=228|quick=26 later-capture=81|quick=9 first-action=303|quick=33 later-capture-certificate=81|quick=9 corrected-value=81|quick=9",
      tolerance={
          "corrected-value": {
              "ocp": "0.002",
          },
      })


@check("partition-ocp-corrected")
def partition_ocp_corrected(ctx: Context) -> Outcome:
    """What the minimum-time OCP supports of the partition's play and the synthesis' V, stratum by stratum: the same
    solves as ``partition-ocp`` (:func:`partition_solves`, read from its file cache when that claim ran first).
    ``later-capture-certificate`` proves part (b) in Arb (:func:`_later_capture_certificate`)."""
    out = Outcome()
    data = partition_solves(ctx)
    rows = classify_rows(data["rows"])
    outer, _ = _outer_check(data["confirm"])
    decided = {name: (status, detail) for name, status, detail in decide_corrected(rows, data["confirm"])}
    counts = corrected_samples(rows)
    out.method("agreement", *decided["agreement"], samples=counts["agreement"])
    out.method("later-capture", *decided["later-capture"], samples=counts["later-capture"])
    out.method("first-action", *decided["first-action"], samples=counts["first-action"])
    _later_capture_certificate(out, rows, data["parameter_sets"], ctx)
    _corrected_value(out, rows, data["parameter_sets"], ctx)
    out.evidence.update({
        "states": len(rows), "parameter_sets": data["parameter_sets"], "by_stratum": stratum_table(rows),
        "strata": {"agreement": AGREEMENT_STRATA, "later_capture": LATER_STRATA, "neither": NEITHER_STRATA},
        "bound_classes": BOUND_MEANING, "tolerance": TOLERANCE_NOTE, "outer_maximization": outer,
        "solves_from_cache": data.get("from_cache", False),
        "gap_sign": "gap = L - V, L the evader's line bound (a lower bound on the value), V the synthesis"})
    return out


def _corrected_value(out: Outcome, rows: list[dict], parameter_sets: list[dict], ctx: Context) -> None:
    """``corrected-value``: at the states of :data:`LATER_STRATA` the corrected synthesis' ``V*``
    (:class:`~verify.paper.game.corrected.CorrectedSynthesis`, value-solution) is the value the statement points to:
    the evader's committed-line bound ``L`` (a lower bound on the value) must not exceed it beyond the OCP's
    discretization, 2e-3 (1 + L) (the 40-interval solves, as in value-bounds); the margin ``V* - L`` is what the
    evader's closed-loop play adds to its best committed line. A parameter set where ``V*`` is not built (the tracking
    pursuer does not close in at ``y_c``) is skipped, named."""
    later = [r for r in rows if r["stratum"] in LATER_STRATA and math.isfinite(r["lower_bound"])]
    built, skipped = {}, []
    for k in sorted({r["params"] for r in later}):
        q = _parameter_set(ctx, parameter_sets, k)
        try:
            built[k] = CorrectedSynthesis.from_params(q, q.Ve_max)
        except ValueError as exc:
            skipped.append(f"set {k}: {exc}")
    judged = [r for r in later if r["params"] in built]
    if not judged:
        out.method("corrected-value", Status.SKIPPED, "no state of Region III or beside the US with V* built"
                   + (f" ({'; '.join(skipped)})" if skipped else ""))
        return
    vstar = {id(r): float(built[r["params"]].value(r["x"], r["y"]).V) for r in judged}
    above = [r for r in judged if r["lower_bound"] > vstar[id(r)] + 2e-3 * (1 + r["lower_bound"])]
    gaps = [vstar[id(r)] - r["lower_bound"] for r in judged]
    raised = [vstar[id(r)] - r["synthesis_value"] for r in judged]
    out.method("corrected-value", Status.VERIFIED if not above else Status.FAILED,
               f"at {len(judged)} states of Region III and beside the US the corrected synthesis' V* is not below the "
               f"evader's committed-line bound L (V* - L from {min(gaps):.3g} to {max(gaps):.3g}, within the OCP's "
               f"2e-3 (1 + L)); V* exceeds the paper's V by {min(raised):.3g} to {max(raised):.3g} there"
               + (f"; L above V* at {[(r['params'], r['x'], r['y']) for r in above[:4]]}" if above else "")
               + (f"; not built: {'; '.join(skipped)}" if skipped else ""), samples=len(judged),
               tolerance={"ocp": 2e-3})


def _later_capture_certificate(out: Outcome, rows: list[dict], parameter_sets: list[dict], ctx: Context) -> None:
    """``later-capture-certificate``: part (b) of ``partition-ocp-corrected`` in Arb. At every sampled state of
    :data:`LATER_STRATA` (of every parameter set) the synthesis' V is enclosed from its Region III closed form
    (:func:`~verify.paper.certify.reply_values.value_enclosure_from_float`: Krawczyk, identified with the synthesis by its float
    value, read from the solves' file cache without building the synthesis' tables) and every pursuer control is
    proven to capture the evader on the OCP's line (rounded to an exact one) strictly after a rational above that
    enclosure, so ``V < value``; and after ``T_lb = L - SLACK (1 + L)`` (1e-5, :data:`BOUND_RTOL`) where the bound
    is tight. A state whose V
    cannot be enclosed is undecided, named, and the method fails."""
    t0 = time.perf_counter()
    later = [r for r in rows if r["stratum"] in LATER_STRATA]
    params = {k: _parameter_set(ctx, parameter_sets, k) for k in range(len(parameter_sets))}
    cands, enclosures = [], {"enclosed": 0, "not_enclosed": []}
    for r in later:
        p = params[r["params"]]
        ex = p.exact()
        lab = f"set {r['params']} {r['stratum']} ({r['x']:.4g}, {r['y']:.4g})"
        try:
            enc = value_enclosure_from_float(ex, ex["Ve_max"], r["x"], r["y"], r["synthesis_value"], family="III")
        except (ArithmeticError, ValueError, NotImplementedError) as exc:   # not set up here: undecided, said so
            enc = {"value": None, "reason": f"{type(exc).__name__}: {exc}"}
        thr = None
        if enc["value"] is not None:
            try:
                thr = dyadic_above(enc["value"], 40)
            except ArithmeticError as exc:
                enc["reason"] = f"{type(exc).__name__}: {exc}"
        if thr is None:
            enclosures["not_enclosed"].append({"label": lab, "reason": enc["reason"]})
        else:
            enclosures["enclosed"] += 1
        alpha = r.get("alpha")
        ok_line = alpha is not None and math.isfinite(alpha) and math.isfinite(r["lower_bound"])
        cands.append({"state": (r["x"], r["y"]), "alpha": alpha if ok_line else 0.0, "speed": p.Ve_max,
                      "threshold": thr if ok_line else None,
                      "reason": enc["reason"] if thr is None else "no finite OCP line at this state",
                      "threshold_label": "V (a rational above its Arb enclosure)", "line_bound": r["lower_bound"],
                      "params": r["params"], "label": lab})
    w = lower_bound_method(lambda c: params[c["params"]], cands, what="the synthesis' V", slack=SLACK,
                           max_boxes=ctx.samples(50_000, 20_000, 200_000), method="later-capture-certificate",
                           skip_reason=f"no sampled state in {', '.join(LATER_STRATA)}: nothing to certify")
    if cands:
        ne = enclosures["not_enclosed"]
        w["detail"] += (f"; V enclosed at {enclosures['enclosed']} of {len(cands)} states of {', '.join(LATER_STRATA)} "
                        f"over {len(parameter_sets)} parameter set(s)"
                        + (f", not at {len(ne)} (" + "; ".join(f"{e['label']}: {e['reason']}" for e in ne[:4])
                           + (" ..." if len(ne) > 4 else "") + ")" if ne else ""))
    out.method("later-capture-certificate", *record_lower_bound_method(
        out, w, "later_capture_certificate", {"seconds_in_all": round(time.perf_counter() - t0, 4), "enclosures": enclosures}),
        samples=len(cands))   # each sampled state certified on its own: a finite sample, not a box


def _trajectories_figure(ctx: Context) -> str:
    """A few general (unstructured) OCP solutions against the evader's best line, mapped to the reduced space."""
    from verify.paper.figures import OcpTrajectories, ocp_trajectories_figure  # lazy: the figures load matplotlib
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


# ----- key figures for the claim atlas (verify.paper.atlas) ---------------------------------------------------------------
@key_figure("partition-ocp", "worst Region III gap L - V", "l/Vp")
def _region_iii_gap(evidence, params):
    """The largest excess of the evader's line bound over the synthesized value in Region III, at the run's own
    parameters (set 0; the check adds two parameter sets of its own unless ``Context.variants`` is off)."""
    gaps = [r["gap"] for r in evidence.get("rows_by_state", []) if r.get("params") == 0 and r.get("stratum") == "III"
            and r.get("gap") is not None]
    return max(gaps) * params.Vp_max / params.l if gaps else None

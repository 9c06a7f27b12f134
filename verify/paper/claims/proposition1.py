"""Proposition 1 and its correction by exact closed-loop simulation (issue 5): ``proposition-1`` (``Pi_P(Ve)`` attains
the value at constant speed) and ``proposition-1-corrected`` (where it holds: Regions I and II, bracketed).

``J = J(Pi_P(Ve), Gamma_P(Ve))`` is the exact closed loop (:func:`verify.paper.game.play.simulate`), held against
the evader's best committed straight line against the pursuer's best reply (a lower bound on the value, re-proven in
Arb where it refutes: :mod:`verify.paper.certify.reply`), the HJI value (:mod:`verify.paper.game.hji`) and, for the
correction, the value's bracket (:func:`verify.paper.game.bounds.value_bracket`). Each method's verdict also stands on
games replayed by an independent integrator (:mod:`verify.paper.game.crosscheck`).
"""
from __future__ import annotations

import math
import time

import numpy as np

from verify.paper.certify.reply_methods import record_witness_method, witness_method
from verify.paper.certify.reply_values import synthesis_value_enclosure
from verify.paper.game import PursuitStrategy, Synthesis, hji
from verify.paper.game.bounds import bounds_states, lattice_step, refine_upper, search_coverage, value_bracket
from verify.paper.game.crosscheck import cross_check_sampled
from verify.paper.game.reference import FAMILY_NAMES, ValueReference, hji_states
from verify.paper.game.play import Match, reduced_evader, simulate, simulate_matches
from verify.paper.game.strategies import EvaderStrategy, PartitionStrategy, StraightLineEvader
from verify.paper.ocp import best_reply_scan, general_min_time, solve_batch
from verify.core import Context, Outcome, Status, check
from verify.paper.claims._spec import CORRECTED, SEC5, claim
from verify.paper.claims._common import witness_float

__all__ = ["line_bound_verdict", "bracket_verdicts", "corrected_states", "LINE_TOL"]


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
      general=True, cost=12, sampled=("closed-loop-vs-synthesis", "closed-loop-vs-ocp", "closed-loop-vs-hji"),
      expect="closed-loop-vs-synthesis=verified closed-loop-vs-ocp=refuted closed-loop-vs-hji=refuted|quick=failed "
             "reply-bound-witness=refuted",
      samples="closed-loop-vs-synthesis=18|quick=6 closed-loop-vs-ocp=18|quick=6 closed-loop-vs-hji=28|quick=9")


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
    n_syn = int(np.isfinite(play.capture_time - V_syn).sum())   # the states the largest gap is taken over
    out.evidence.update({"speed": v, "states": rows, "closed_loop_vs_synthesis_max_gap": gap_syn,
                         "evader_forces_more": below[:10]})
    out.method("closed-loop-vs-synthesis", Status.VERIFIED if gap_syn <= 1e-8 else Status.REFUTED,
               f"the simulated J(Pi_P(Ve), Gamma_P(Ve)) equals the synthesised V at {len(rows)} states to {gap_syn:.2g}",
               samples=n_syn)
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
                  f"At ({witness_float(w['x'])}, {witness_float(w['y'])}) (Region {w['region']}) J(Pi_P(Ve), Gamma_P(Ve)) = {w['J_closed_loop']:.6g} "
                  f"but the evader can force {w['ocp_value']:.6g} on a straight line (against Pi_P(Ve) itself that line "
                  f"gives: {w['J_pi_ve_vs_best_line']}): Gamma_P(Ve) is not the evader's best reply there, so J is not the value")
        out.erratum(
            kind="false", location="Proposition 1",
            printed="V(x(t_s)) = J(x(t_s), Pi_P(Ve), Gamma_P(Ve)) for an evader at constant Ve",
            derived=(f"at ({witness_float(w['x'])}, {witness_float(w['y'])}) (Region III of P({v:g})) J = {w['J_closed_loop']:.6g}, but an evader "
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
    out.method("closed-loop-vs-ocp", st, detail, samples=len(rows))
    _proposition_1_reply_bound(out, p, v, Sy, below, ctx)
    _closed_loop_vs_hji(out, p, v, X, Y, play.capture_time, [s[0] for s in states], ctx)
    return out


def _proposition_1_reply_bound(out: Outcome, p, v: float, Sy: Synthesis, confirmed: list, ctx: Context) -> None:
    """``reply-bound-witness``: the confirmed states where a straight line forces more than ``J``, re-proven in Arb
    (:mod:`verify.paper.certify.reply`), the erratum's witness (the largest excess) first.

    ``J(Pi_P(Ve), Gamma_P(Ve))`` is enclosed from its closed form, the synthesis' Region III value (rotate in place
    until aligned, then straight along the US, against the evader's strategy;
    :func:`~verify.paper.certify.reply_values.synthesis_value_enclosure`), which the exact closed loop reproduces
    (``closed-loop-vs-synthesis``); the simulated ``J`` must lie within 1e-8 (1 + J) of the enclosure, else the
    state is undecided. The margin is small here (about 0.01), so the bound must be, and is, tight.
    """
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
                  if beyond else ""), samples=sum(d["n"] for c in cases.values() for d in c["by_region"].values()))
    if beyond and not any(e.kind == "false" for e in out.errata):
        # the refutation stands on the HJI alone (no straight line confirmed above J): the erratum names its witness
        c, w = max(((c, r) for c in cases.values() for r in c["states"] if r["beyond_3_bars"]),
                   key=lambda cr: abs(cr[1]["hji"] - cr[1]["J"]) / cr[1]["hji_error"])
        side = "below" if w["J"] < w["hji"] else "above"
        out.erratum(
            kind="false", location="Proposition 1",
            printed="V(x(t_s)) = J(x(t_s), Pi_P(Ve), Gamma_P(Ve)) for an evader at constant Ve",
            derived=(f"at ({witness_float(w['x'])}, {witness_float(w['y'])}) (Region {w['region']}, V = {c['speed']:g}) "
                     f"J = {w['J']:.6g} lies {side} the HJI value {w['hji']:.6g} +- {w['hji_error']:.2g} by more than "
                     f"three error bars"),
            detail=("the closed-loop J is simulated exactly; the HJI value is the level-set solution of Eq. (1) "
                    "(value-hji), extrapolated over three grids with its grid-convergence error bar; no straight-line "
                    "evader was confirmed to force more than J at these states, so the refutation rests on the HJI"))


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
    (:func:`~verify.paper.game.bounds.bounds_states`: on the y-axis below ``y_c``, in Regions I and II from the HJI lattice,
    beside the DS) restricted to the two families, with the HJI fields and orders they are read on."""
    fields = hji.solve_sequence(p, v, hji.reference_depth(p, v, ctx.depth))
    lx, ly = hji_states(p, v, lattice_step(ctx.depth))
    fam = Synthesis.from_params(p, speed=v).value(lx, ly).family
    _, _, orders = hji.group_extrapolation(hji.extrapolate(fields, lx, ly), fam, None)
    rng = np.random.default_rng(ctx.seed + 41)
    states = bounds_states(p, v, (lx, ly), fam, hji.extrapolate(fields, lx, ly).reached, rng, ctx.samples(6, 3, 12))
    xs, ys = np.array([s[1] for s in states]), np.array([s[2] for s in states])
    keep = np.isin(Synthesis.from_params(p, speed=v).value(xs, ys).family, list(CORRECTED_FAMILIES))
    return [s for s, k in zip(states, keep) if k], fields, orders


def _refine_upper(p, v: float, fields, orders, ctx: Context, rows: list, dt: float, halvings: int = 2) -> list:
    """Replay the upper bound, with the hold halved up to ``halvings`` times, at the captured rows whose ``U`` exceeds
    ``J + 2 dt`` (:func:`~verify.paper.game.bounds.refine_upper`); a row keeps the finest replay and its tolerance
    ``2 dt'`` (``upper_tol``). A sampled pursuer's lateness shrinks with its hold where it is a sampling effect, and
    stays where ``J`` is not what the evaders allow. Returns one line per replayed state (``(x, y): U - J at each
    hold``)."""
    def resolved(r, u, hold):
        return not math.isfinite(r["J"]) or (u is not None and u <= r["J"] + 2 * hold)
    history = refine_upper(p, v, fields, orders, ctx.depth, rows, dt, resolved, halvings)
    for r in rows:
        if id(r) in history and history[id(r)]:
            r["upper_tol"] = 2 * r["upper_hold"]
    return [f"({r['x']:.3f}, {r['y']:.3f}): " + ", ".join(
        f"dt = {h:g}: U - J = " + (f"{u - r['J']:+.3g}" if u is not None else "no capture") for h, u in history[id(r)])
        for r in rows if id(r) in history]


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
      expected_reason=("on value-bounds' states of Regions I and II of P(Ve) at Ve = 0.3 no straight line forces more "
                       "than J (the closed loop's capture time; it reaches J except beside the DS), the best sampled "
                       "pursuer captures within J + 2 dt (next to the axis only with the hold halved: a sampling effect "
                       "that shrinks with the hold) and the HJI value agrees with J within one error bar at every one"),
      cost=10,
      general=True, sampled=("lower-bound-lines", "upper-bound-feedback", "hji-within-bars"),
      expect="lower-bound-lines=verified upper-bound-feedback=verified hji-within-bars=verified",
      samples="lower-bound-lines=17|quick=12 upper-bound-feedback=17|quick=12 hji-within-bars=17|quick=12",
      tolerance={
          "lower-bound-lines": {
              "line": "1e-05",
          },
          "upper-bound-feedback": {
              "upper": "0.02|quick=0.04",
              "replay": "1e-08",
          },
      },
      coverage={
          "lower-bound-lines": {
              "line headings": "144",
              "line arc": "6.239552076",
          },
          "upper-bound-feedback": {
              "fan headings": "12|quick=8",
              "fan arc": "5.759586532|quick=5.497787144",
          },
      })


@check("proposition-1-corrected")
def proposition_1_corrected(ctx: Context) -> Outcome:
    """Proposition 1 where it holds: Regions I and II of ``P(Ve)``, bracketed by a lower and an upper bound and the HJI value.

    The same machinery as ``proposition-1`` and ``value-bounds``: ``J`` by the exact closed loop
    (:func:`~verify.paper.game.play.simulate`), ``L`` and ``U`` by value-bounds' :func:`~verify.paper.game.bounds.value_bracket` (best
    committed straight line against the best reply; four sampled-data pursuer feedbacks against the strongest
    evaders searched), the HJI value extrapolated over three grids with its error bar.
    """
    out = Outcome()
    p = ctx.params
    v = p.Ve
    states, fields, orders = corrected_states(p, v, ctx)
    if not states:
        out.method("lower-bound-lines", Status.FAILED, f"no sampled state of Regions I or II of P({v:g}) inside the HJI box",
                   samples=0)
        return out
    xs, ys = np.array([s[1] for s in states]), np.array([s[2] for s in states])
    play = simulate(p, PartitionStrategy(p, v), EvaderStrategy(p, v), xs, ys)
    bounds, info = value_bracket(p, v, fields, states, orders, ctx.depth, general=False)
    # the upper bound's pursuit law drives general arcs in the sampled loop (forward speed and turn rate both non-zero):
    # some of its games, against Gamma_P(Ve), are played again hold by hold by solve_ivp (verify.paper.game.crosscheck)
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
    captured = [r for r in rows if math.isfinite(r["J"])]   # the states the three verdicts are over
    d = bracket_verdicts(captured, LINE_TOL, tol_u)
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
                  if uncaught else ""), samples=len(captured), tolerance={"line": LINE_TOL},
               coverage=search_coverage([info], "line"))
    worst_up = max((r["upper"] - r["J"] for r in up_ok), default=float("nan"))
    out.method("upper-bound-feedback", st_up,
               f"against {info['straight_line_headings']} straight lines, the HJI evader, Gamma_P(Ve) and the lower bound's "
               f"line, the best of four sampled-data pursuers (dt = {info['dt']:g}: Pi_P({v:g}) with a US band, the "
               f"HJI-gradient pursuer, pursuit, tracking) captures by J + 2 dt at {len(up_ok)} of {len(rows) - len(uncaught)} "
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
                  "so U is undecided"), samples=len(captured),
               tolerance={"upper": tol_u, "replay": arcs["rel_tol"]}, coverage=search_coverage([info], "fan"))
    out.method("hji-within-bars", st_h,
               f"J against the HJI value (h = {[f.spec.h for f in fields]} l): within one error bar at {len(hw)}, between "
               f"one and three at {len(hm)}, beyond three at {len(hb)}, outside the HJI box at {len(ho)}"
               + (f"; median bar {float(np.median([r['hji_error'] for r in hw + hm + hb])):.2g}" if hw + hm + hb else ""),
               samples=len(hw) + len(hm) + len(hb))   # the states inside the HJI box
    n_dec = len(d["decided_equal"])
    out.evidence["summary"] = (f"J = V decided to within U - L <= {max(d['widths'], default=float('nan')):.3g} at {n_dec} of "
                               f"{len(rows)} states (where L reaches J and U <= J + {tol_u:g}); elsewhere the HJI value "
                               "alone speaks for it")
    return out

"""The singular surfaces against minimum-time optimal control and the HJI value (issue 4): ``universal-surface``,
``dispersal-surface`` and the corrected ``universal-surface-corrected``.

On the US (the y-axis beyond ``y_c``) and the DS the OCP's best committed straight line of the evader, against the
pursuer's best reply, is a lower bound on the value (:func:`verify.paper.ocp.lower_bound`, counted one way by
:func:`verify.paper.ocp.classify_bound`); its refutations are re-proven in Arb (:mod:`verify.paper.certify.reply`),
and the HJI field (:mod:`verify.paper.game.hji`) shows the structure the OCP cannot.
"""
from __future__ import annotations

import math
import time
from fractions import Fraction

import numpy as np
import sympy as sp
from flint import arb

from verify.paper.certify.reply_methods import SLACK, lower_bound_method, record_lower_bound_method, record_witness_method, witness_method
from verify.paper.certify.reply_values import us_value
from verify.paper.certify.partition import BOX_WIDTH, parameter_box
from verify.paper.certify.viscosity import (closed_form_figures, heading_certificate, supersolution_violation,
                                            supersolution_violation_box)
from verify.prover.record import add_certificate
from verify.paper.game import Synthesis, hji
from verify.paper.certify.tracking import axis_upper_bound_ball
from verify.paper.game.bounds import axis_structure, lattice_step, search_coverage, value_bracket
from verify.paper.game.reference import RESOLUTION, ValueReference, hji_states, ridge_has_corner, ridge_slopes
from verify.paper.ocp import (BOUND_RTOL, classify_bound, lower_bound, solve_batch,
                              structured_min_time)
from verify.paper.params import GameParameters
from verify.core import Context, Outcome, Status, check, key_figure
from verify.paper.claims._spec import CORRECTED, SEC4, claim


claim("universal-surface", "The universal surface", "Sec. 4.2, Table 1",
      "On the US (the y-axis beyond y_c) the time-optimal pursuer motion is a straight line, with "
      "the evader running directly away.",
      SEC4, depends=("lemma-5", "table-1"),
      methods=("radial-flight-consistency", "evader-optimality-ocp", "reply-bound-witness", "viscosity-supersolution"),
      expected=Status.REFUTED, expected_reason=("an evader running on a straight line off the axis forces a later "
                                                "capture than radial flight (CasADi lower bound on the value, re-proven "
                                                "in Arb by reply-bound-witness: every pursuer control captures after "
                                                "the exact printed value); and exactly, for all parameters, the printed "
                                                "value violates Isaacs' equation on the axis in the viscosity sense "
                                                "(viscosity-supersolution: at its convex kink a subgradient has "
                                                "min_u max_v p.f + 1 > 0; SymPy, re-proven in Arb)"),
      requires_capture=True,
      general=True, sampled=("radial-flight-consistency", "evader-optimality-ocp"),
      expect="radial-flight-consistency=verified evader-optimality-ocp=refuted reply-bound-witness=refuted "
             "viscosity-supersolution=refuted",
      samples="radial-flight-consistency=7|quick=4 evader-optimality-ocp=7|quick=4")


@check("universal-surface")
def universal_surface(ctx: Context) -> Outcome:
    """On the US: is straight-on pursuit with the evader running directly away optimal? The value against the OCP bound.

    ``reply-bound-witness`` re-proves each refuting state in Arb (:mod:`verify.paper.certify.reply`): against the OCP's
    line, rounded to an exact one, every pursuer control captures after the exact printed value.
    ``viscosity-supersolution`` is the exact local argument (:func:`_us_viscosity`).
    """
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
        L = lower_bound({"ocp_value": r["value"], "general_T": r.get("general_T"),
                         "general_converged": r.get("general_converged")})   # the better of the two pursuer replies
        rows.append({"x": a, "y": c, "US_value": formula, "ocp_value": L, "gain": L - formula,
                     "bound": classify_bound(L, formula), "structured_reply_T": r["value"], "general_reply_T": r.get("general_T"),
                     "evader_best_alpha_deg": math.degrees(r["alpha"]), "pursuer_reply": r["action"],
                     "against_radial_flight": {"T": radial.T, "first_action": radial.first_action}})
    consistent = all(abs(row["against_radial_flight"]["T"] - row["US_value"]) <= 1e-6 * (1 + row["US_value"]) for row in rows)
    out.evidence.update({"states": rows, "domain": f"the y-axis at |y| in {list(np.round(ys, 4))}"})
    out.method("radial-flight-consistency", Status.VERIFIED if consistent else Status.REFUTED,
               "against an evader running directly away the pursuer's best reply is straight pursuit with T = (|y| - l)/(Vp - Ve)"
               if consistent else "the radial-flight time differs from the US formula", samples=len(rows))
    bad = [row for row in rows if row["bound"] == "above"]   # a lower bound counts one way: only above the US value
    if bad:
        w = max(bad, key=lambda r: r["gain"])
        out.method("evader-optimality-ocp", Status.REFUTED,
                   f"at {len(bad)} of {len(rows)} US states a straight line off the axis forces a later capture: at (0, {w['y']:.4g}) "
                   f"running {w['evader_best_alpha_deg']:.3g} deg off the heading gives {w['ocp_value']:.6g} > {w['US_value']:.6g} "
                   "against the pursuer's best reply (a lower bound on the value)", samples=len(rows))
        out.erratum(
            kind="false", location="Sec. 4.2, Table 1 (US), Lemma 5",
            printed="on the US the pursuer goes straight and the evader runs directly away (V = (y - l)/(Vp - Ve))",
            derived=f"the evader does better by running obliquely: at (0, {w['y']:.4g}) it forces {w['ocp_value']:.6g} > {w['US_value']:.6g}",
            detail=("CasADi minimum-time replies (rotate-then-straight, confirmed by an unstructured multiple-shooting solve) to an "
                    "evader running on a straight line off the axis; since the evader can commit to that line, the value on the US "
                    "is at least that, above the printed one. Radial flight is the evader's worst straight line near the axis "
                    "(the pursuer then needs no turn)."),
            witness={**w, "parameters": {k: getattr(p, k) for k in ("l", "b", "Vp_max", "Ve_max", "Ve")},
                     "tolerance": f"L - V > {BOUND_RTOL:g} (1 + V)"},
        )
    else:
        # no line beats radial flight: consistent with the printed play, not a proof of it (lower bounds only)
        out.method("evader-optimality-ocp", Status.FAILED,
                   "undecided: no straight line beats radial flight on the sampled US states (a lower bound at or below "
                   "the printed value neither confirms nor refutes it)", samples=len(rows))
    _us_reply_bound(out, p, rows, res, ctx)
    _us_viscosity(out, p, rows, ctx)
    return out


def _us_viscosity(out: Outcome, p: GameParameters, rows: list[dict], ctx: Context) -> None:
    """``viscosity-supersolution``: Isaacs' equation at the US in the viscosity sense (:mod:`derivations.viscosity`,
    certificates :mod:`verify.paper.certify.viscosity`).

    On the axis beyond ``y_c`` the printed ``V_s = (y - l)/(Vp - Ve)`` meets Region III with the one-sided gradients
    ``(+-a, c)``, ``a > 0``: a convex kink, ``D^- V_s = {(p, c): |p| <= a}``. The value of the game is a viscosity
    solution of ``H(x, DV) = min_u max_v DV . f + 1 = 0`` (Evans-Souganidis; for minimum-time games with a continuous
    value, Bardi and Capuzzo-Dolcetta, Ch. VIII), so every subgradient must have ``H <= 0``; at ``p* = (b c / y, c)``
    ``H = Ve c b^2 / (y (y + sqrt(y^2 + b^2))) > 0``. Refuted when every identity of the derivation holds (a proof
    for all parameters with ``0 < Ve < Vp``, ``l >= b``), the run's parameters satisfy those hypotheses, and the Arb
    certificates at the run's parameters (an interval of ``y``, and the evader's best heading at each sampled state)
    and over a parameter box are proven. The OCP's line headings of the same states are reported beside it.
    """
    from derivations.viscosity import axis_viscosity, check_holds   # the derivation is loaded once per process
    t0 = time.perf_counter()
    A = axis_viscosity()
    broken = [k for k, v in A.checks.items() if not check_holds(k, v)]
    ex = p.exact()
    hyp = 0 < ex["Ve_max"] < ex["Vp_max"] and ex["l"] >= ex["b"]
    top = ctx.pick(20, quick=10)
    iv = supersolution_violation(p, y_over_y_c=(1, top), max_boxes=ctx.samples(20_000, 5_000, 100_000))
    (rv0, rv1), (rd0, rd1) = parameter_box(p, ctx.pick(BOX_WIDTH["default"], quick=BOX_WIDTH["quick"],
                                                       thorough=BOX_WIDTH["thorough"]))
    bx = supersolution_violation_box(rho_v=(rv0, rv1), rho_d=(rd0, min(rd1, Fraction(1))),   # l >= b (Eq. (4))
                                     max_boxes=ctx.samples(40_000, 10_000, 200_000))
    add_certificate(out.evidence, iv["record"])
    add_certificate(out.evidence, bx["record"])
    states = []
    for row in rows:
        if row["y"] <= 0:
            continue                                  # the certificates are stated on the upper half-axis
        f = closed_form_figures(p, row["y"])
        h = heading_certificate(p, row["y"], floor=0.9 * f["margin"], max_boxes=ctx.samples(20_000, 5_000, 100_000))
        add_certificate(out.evidence, h["record"])
        states.append({"y": row["y"], "y_over_y_c": row["y"] * p.Ve_max / (p.l * p.Vp_max), "a": f["a"],
                       "p_star": f["p_star"], "local_rate": f["margin"], "certified_rate": h["margin"],
                       "heading_deg": f["heading_deg"], "exact_heading_deg": h["psi_deg"], "heading_proven": h["proven"],
                       "pursuer_commits_rate": f["pursuer_commits"], "ocp_line_heading_deg": abs(row["evader_best_alpha_deg"]),
                       "ocp_gain": row["gain"]})
    # the box is about parameters around the run's: not proven there, it is reported and does not decide the run's
    ok = not broken and hyp and iv["proven"] and all(s_["heading_proven"] for s_ in states)
    out.evidence["viscosity"] = {
        "states": states, "checks": {k: str(v) for k, v in A.checks.items()}, "broken_checks": broken,
        "hypotheses_hold": hyp, "interval": {k: iv[k] for k in ("proven", "margin", "y", "y_over_y_c", "boxes", "reason")},
        "box": {k: bx[k] for k in ("proven", "margin", "domain", "boxes")},
        "formulas": {"value_on_axis": str(A.value_on_axis), "c": str(A.c), "a": str(A.a),
                     "H": {k: str(v) for k, v in A.hamiltonian.items()}, "p_star": str(A.kink_subgradient),
                     "margin": str(A.margin), "heading": str(A.heading), "pursuer_commits": str(A.pursuer_commits)},
        "seconds": round(time.perf_counter() - t0, 4)}
    out.derive(r"\max_{p \in D^-V_s(0,y)} H\big((0,y), p\big)", sp.latex(A.margin) + r" > 0")
    out.derive(r"p^*,\ \psi^*", sp.latex(sp.Tuple(A.kink_subgradient, A.heading)))
    figs = "; ".join(f"y = {s_['y']:.4g}: heading {s_['heading_deg']:.1f} deg (line {s_['ocp_line_heading_deg']:.1f}), "
                     f"rate {s_['local_rate']:.4g} (certified >= {s_['certified_rate']:.4g})" for s_ in states)
    if not ok:
        why = (f"derivation identities not shown: {broken}" if broken else
               "the run's parameters are outside the proof's hypotheses (0 < Ve < Vp, l >= b)" if not hyp else
               f"Arb: {iv['reason'] if not iv['proven'] else 'a heading certificate'}"
               " not proven")
        out.method("viscosity-supersolution", Status.FAILED, f"undecided: {why}")
        return
    out.method("viscosity-supersolution", Status.REFUTED,
               "exact: on the y-axis beyond y_c the printed value V_s = (y - l)/(Vp - Ve) (c = 1/(Vp - Ve)) meets "
               "Region III with one-sided gradients (+-a, c), a > 0 the root of 1 - Vp y a / b + Ve sqrt(a^2 + c^2) = 0 "
               "(from Region III's characteristic map): a convex kink, subdifferential {(p, c): |p| <= a}. Isaacs' "
               "H(x, p) = min_u max_v p . f + 1 is 1 - Vp c + Ve sqrt(p^2 + c^2) (straight) for p <= b c / y and "
               "1 - Vp y p / b + Ve sqrt(p^2 + c^2) (rotate) beyond: 0 at p = 0 and p = a, largest at the pursuer's "
               "indifference p* = b c / y with H = Ve c b^2 / (y (y + sqrt(y^2 + b^2))) > 0, so V_s is not a viscosity "
               f"supersolution (SymPy, for all y > y_c and all parameters with 0 < Ve < Vp, l >= b; {len(A.checks)} "
               "identities and signs). The value is one (Evans-Souganidis; Bardi and Capuzzo-Dolcetta Ch. VIII), so it differs from "
               "V_s in every neighbourhood of each such state. The same number is the instantaneous game on V_s's "
               "one-sided derivative c w_y + a |w_x| with the evader committing first: its best heading is "
               "psi* = atan(b / y) off the axis, and the pursuer's best reply turns to keep it on the axis "
               "(omega = -e_x / y) at the reduced speed Vp - b |omega|. Arb at the run's parameters: proven on "
               f"y / y_c in [1, {top}] (margin >= {iv['margin']:.3g}, at the far end), "
               + (f"over rho_v in [{bx['domain']['rho_v'][0]}, {bx['domain']['rho_v'][1]}], rho_d in "
                  f"[{bx['domain']['rho_d'][0]}, {bx['domain']['rho_d'][1]}], y / y_c in [{bx['domain']['eta'][0]}, "
                  f"{bx['domain']['eta'][1]}] (margin >= {bx['margin']:.3g})" if bx["proven"] else
                  "not proven over the parameter box around the run's (reported in the certificates)")
               + f", and against the exact heading near psi* every pursuer control leaves V_s + t increasing: {figs}")
    if not out.errata:
        out.erratum(
            kind="false", location="Sec. 4.2, Table 1 (US), Lemma 5",
            printed="on the US the pursuer goes straight and the evader runs directly away (V = (y - l)/(Vp - Ve))",
            derived=("V_s violates Isaacs' equation there in the viscosity sense: max over its subdifferential of "
                     "min_u max_v p . f + 1 = Ve c b^2 / (y (y + sqrt(y^2 + b^2))) > 0, at the evader's heading "
                     "atan(b / y) off the axis"),
            detail="derivations/viscosity.py, re-proven in Arb by verify/paper/certify/viscosity.py",
            witness={"y": states[0]["y"] if states else None, "local_rate": states[0]["local_rate"] if states else None})


def _us_reply_bound(out: Outcome, p: GameParameters, rows: list[dict], res: list[dict], ctx: Context) -> None:
    """``reply-bound-witness``: each US state where the OCP's line beats radial flight, re-proven in Arb
    (:mod:`verify.paper.certify.reply`): every pursuer control captures after the exact printed value
    ``(|y| - l)/(Vp - Ve)``, the largest gain (the erratum's witness) first."""
    t0 = time.perf_counter()
    ex = p.exact()
    above = sorted(((row, r) for row, r in zip(rows, res) if row["bound"] == "above"), key=lambda t: -t[0]["gain"])
    cands = [{"state": (row["x"], row["y"]), "alpha": r["alpha"], "speed": p.Ve_max, "ocp_bound": row["ocp_value"],
              "claimed": arb(us_value(ex, ex["Ve_max"], row["y"])), "claimed_label": "(|y| - l)/(Vp - Ve), exact"}
             for row, r in above]
    w = witness_method(p, cands, max_boxes=ctx.samples(20_000, 5_000, 100_000))
    out.method("reply-bound-witness", *record_witness_method(out, w, {"seconds_in_all": round(time.perf_counter() - t0, 4)}))


#: the y-axis states of universal-surface-corrected, in units of y_c (the US starts at y_c, Lemma 5)
US_FRACTIONS = (1.05, 1.3, 1.5, 1.7, 2.0, 3.0, 5.0)


def _radial_time(p: GameParameters, y: float) -> float:
    """The printed value on the US: ``(|y| - l)/(Vp - Ve)`` (Sec. 4.2, Lemma 5)."""
    return (abs(y) - p.l) / (p.Vp_max - p.Ve_max)


claim("universal-surface-corrected", "The y-axis beyond y_c: straight pursuit against radial flight, which is not optimal",
      "Sec. 4.2, Table 1 (corrected)",
      "Changed against the paper: radial flight is not the evader's optimal play on the y-axis beyond y_c and "
      "(|y| - l)/(Vp - Ve) is not the value there. Against radial flight the pursuer's best reply is straight pursuit with "
      "that time; but at every sampled |y| in [1.05, 5] y_c an evader committed to a straight line off the axis forces a "
      "later capture against the pursuer's best reply, so the value exceeds (|y| - l)/(Vp - Ve) by at least that line's "
      "excess; where the HJI state box reaches, the HJI evader's heading at x = 0+ is oblique beyond three error bars, "
      "and the value lies between that lower bound and the guarantee of the best sampled-data pursuer feedback found "
      "(a bound only as far as the evader search goes), with the HJI value in that bracket within its error bar. It is "
      "at most U(|y|) = (y_c - l)/(Vp - Ve) + int_{y_c}^{|y|} ds / (Vp - Ve sqrt(1 + b^2/s^2)), the guarantee of a "
      "pursuer that tracks the evader on the axis (turning at -e_x/y, driving at Vp - b |omega|) down to y_c and then "
      "drives straight (proven); the corrected synthesis of value-solution takes U as the value (its optimality for "
      "the evader, heading atan(b/|y|) off the axis, is supported by the HJI, not proven); there the pursuer's first "
      "action on the axis is to track, and against a committed oblique line its best reply first turns toward the "
      "line's side.",
      CORRECTED, depends=("lemma-5", "value-hji"), requires_capture=True, corrects="universal-surface",
      methods=("radial-reply", "line-beats-radial", "oblique-heading", "bracket", "line-beats-radial-certificate",
               "tracking-bound"),
      expected=Status.VERIFIED,
      expected_reason=("numerical: at axis states beyond y_c (|y| from just above y_c to 5 y_c) the evader's best "
                       "committed line, oblique to the axis, beats radial flight (CasADi lower bounds, re-proven in Arb), "
                       "so the pursuer's straight drive is not its best reply there; the HJI heading at x = 0+ is oblique "
                       "beyond 3 error bars; value-bounds' bracket is consistent at the states inside the HJI box"),
      cost=10,
      general=True, sampled=("radial-reply", "line-beats-radial", "oblique-heading", "bracket",
                             "line-beats-radial-certificate", "tracking-bound"),
      expect="radial-reply=verified line-beats-radial=verified oblique-heading=verified "
             "bracket=verified line-beats-radial-certificate=certified tracking-bound=verified",
      samples="radial-reply=9|quick=5 line-beats-radial=9|quick=5 oblique-heading=4|quick=2 bracket=4|quick=2 line-beats-radial-certificate=9|quick=5 tracking-bound=9|quick=5",
      tolerance={
          "bracket": {
              "upper": "0.02|quick=0.04",
          },
      },
      coverage={
          "bracket": {
              "line headings": "144",
              "line arc": "6.239552076",
              "fan headings": "12|quick=8",
              "fan arc": "5.759586532|quick=5.497787144",
          },
      })


@check("universal-surface-corrected")
def universal_surface_corrected(ctx: Context) -> Outcome:
    """The y-axis beyond y_c as the OCP, the HJI field and the two-sided bounds of ``value-bounds`` show it.

    ``radial-reply``: against radial flight the pursuer's best reply is straight pursuit with the printed time.
    ``line-beats-radial``: the evader's best committed line (the smaller of the rotate-then-straight and the
    unstructured reply) forces more than that time beyond :data:`BOUND_RTOL`, at every sampled ``|y|``: a lower
    bound, so the value exceeds the printed one by at least the excess. ``line-beats-radial-certificate``: the same in
    Arb (:func:`_line_beats_radial_certificate`): every pursuer control captures after the printed time against the
    line, and after the line's bound less 1e-5 (1 + L) where the potential bound is tight. ``oblique-heading``: the HJI evader's
    heading at ``x = 0+`` is oblique beyond three error bars (:func:`~verify.paper.game.bounds.axis_structure`). ``bracket``: inside the
    HJI state box, ``value-bounds``' lower bound, pursuer-feedback upper bound and HJI value are consistent.
    """
    out = Outcome()
    p = ctx.params
    speed = p.Ve_max
    S = Synthesis.from_params(p).partition.surfaces
    fr = ctx.pick(US_FRACTIONS, quick=(1.05, 1.5, 3.0))
    ys = [f * S.y_c for f in fr] + [-fr[0] * S.y_c, -fr[1] * S.y_c]   # two mirrored states: the symmetry y -> -y
    res = solve_batch(p, [(0.0, y) for y in ys], speed, jobs=ctx.jobs)
    rows, radial_ok = [], True
    for y, r in zip(ys, res):
        T_rad = _radial_time(p, y)
        radial = structured_min_time(p, 0.0, y, 0.0 if y > 0 else math.pi, speed)
        L = lower_bound({"ocp_value": r["value"], "general_T": r.get("general_T"),
                         "general_converged": r.get("general_converged")})
        # straight pursuit: forwards for y > 0, backwards for y < 0 (the evader behind; the symmetry y -> -y)
        ok_r = (radial.first_action == ("straight" if y > 0 else "backward")
                and abs(radial.T - T_rad) <= BOUND_RTOL * (1 + T_rad))
        radial_ok &= ok_r
        rows.append({"x": 0.0, "y": y, "y_over_y_c": y / S.y_c, "radial_time": T_rad, "radial_reply_T": radial.T,
                     "radial_reply_ok": ok_r,
                     "radial_reply_first_action": radial.first_action, "lower_bound": L, "excess": L - T_rad,
                     "bound": classify_bound(L, T_rad), "line_heading_deg": math.degrees(r["alpha"]),
                     "reply_to_line": r["action"], "general_T": r.get("general_T"),
                     "general_converged": r.get("general_converged")})
    out.evidence["axis_states"] = rows
    out.method("radial-reply", Status.VERIFIED if radial_ok else Status.FAILED,
               f"at {sum(r['radial_reply_ok'] for r in rows)} of {len(rows)} states on the y-axis "
               f"at |y| / y_c in {sorted({round(abs(r['y_over_y_c']), 3) for r in rows})}: against radial flight the pursuer's "
               f"best reply is straight pursuit (backwards for y < 0) with T = (|y| - l)/(Vp - Ve) to {BOUND_RTOL:g} (1 + T)",
               samples=len(rows))
    above = [r for r in rows if r["bound"] == "above"]
    lo = min(rows, key=lambda r: r["excess"])
    heads = ", ".join(f"{abs(r['line_heading_deg']):.1f}" for r in rows if r["y"] > 0)
    at = ", ".join(f"{r['y_over_y_c']:g}" for r in rows if r["y"] > 0)
    out.method("line-beats-radial", Status.VERIFIED if len(above) == len(rows) else Status.FAILED,
               f"at {len(above)} of {len(rows)} states an evader committed to a straight line off the axis forces a later "
               f"capture than radial flight against the pursuer's best reply (the smaller of rotate-then-straight and the "
               f"unstructured 60-interval solve): the value exceeds (|y| - l)/(Vp - Ve) by at least "
               f"{min(r['excess'] for r in rows):.3g} (at |y| = {abs(lo['y']):.4g}) to {max(r['excess'] for r in rows):.3g}; "
               f"the line's heading off the axis is {heads} deg at y / y_c = "
               f"{at}; the pursuer's best reply to it "
               f"first {sorted({r['reply_to_line'] for r in rows})} (it knows the line's side)", samples=len(rows))
    _line_beats_radial_certificate(out, p, rows, res, ctx)
    _tracking_bound(out, p, speed, rows)
    if not above:
        return out
    # inside the HJI state box: value-bounds' machinery (same functions, same fields) at the y > 0 states
    _, _, _, y_s, _ = hji.reference_domain(p, speed)
    box = [r for r in rows if 1.05 * p.l < r["y"] <= y_s]
    if not box:
        outside = f"no US state inside the HJI state box (y <= {y_s:g}; y_c = {S.y_c:.4g})"
        out.method("oblique-heading", Status.SKIPPED, outside)
        out.method("bracket", Status.SKIPPED, outside)
        return out
    fields = hji.solve_sequence(p, speed, hji.reference_depth(p, speed, ctx.depth))
    st = axis_structure(p, speed, fields, fractions=tuple(r["y_over_y_c"] for r in box))
    out.evidence["hji_heading"] = st
    dec = [r for r in st["rows"] if np.isfinite(r["hji_heading_deg"]) and np.isfinite(r["hji_heading_error_deg"])]
    if not dec:
        out.method("oblique-heading", Status.FAILED, "no axis state where the HJI grids resolve the heading", samples=0)
    else:
        out.method("oblique-heading", Status.VERIFIED if st["oblique"] else Status.FAILED,
                   "the HJI evader's heading at x = 0+ (finest grid, extrapolated from x = d, 2d, 3d, d = "
                   f"{st['offset']:.3g}) is " + ", ".join(f"{r['hji_heading_deg']:.1f} +- {r['hji_heading_error_deg']:.1f} deg "
                                                         f"at y = {r['y']:.4g}" for r in dec)
                   + f": oblique beyond three error bars at every one: {st['oblique']}", samples=len(dec))
    lx, ly = hji_states(p, speed, lattice_step(ctx.depth))   # value-bounds' lattice: its family orders
    fam = Synthesis.from_params(p, speed=speed).value(lx, ly).family
    _, _, orders = hji.group_extrapolation(hji.extrapolate(fields, lx, ly), fam)
    states = [("axis above y_c", 0.0, r["y"]) for r in box]
    brows, info = value_bracket(p, speed, fields, states, orders, ctx.depth, general=True)
    tol = 2 * info["dt"]   # the sampled loop's capture time is accurate to O(dt), value-bounds' rule
    bad = []
    for b, r in zip(brows, box):
        T_rad = r["radial_time"]
        b["radial_time"] = T_rad
        b["hji_resolved"] = b["hji"] is not None and b["hji_error"] <= RESOLUTION * b["hji"]
        b["hji_minus_radial_in_error_bars"] = ((b["hji"] - T_rad) / b["hji_error"]) if b["hji"] is not None else None
        if b["upper"] is None or b["lower"] > b["upper"] + tol or b["hji"] is None or \
                b["hji"] + b["hji_error"] < b["lower"] - 1e-6 or b["hji"] - b["hji_error"] > b["upper"] + tol:
            bad.append(b)
    out.evidence["bracket"] = {"states": brows, "runs": info, "tolerance": tol,
                               "caveat": ("lower is a bound up to the optimality of the pursuer's reply; upper bounds the "
                                          "value only as far as the evader search found the worst evader against the "
                                          "feedbacks (value-bounds)")}
    vals = "; ".join(f"y = {b['y']:.4g}: [{b['lower']:.4g}, {b['upper']:.4g}]" if b["upper"] is not None else
                     f"y = {b['y']:.4g}: [{b['lower']:.4g}, none]" for b in brows)
    hj = "; ".join(f"HJI {b['hji']:.4g} +- {b['hji_error']:.2g} ({'resolved' if b['hji_resolved'] else 'not resolved'} to "
                   f"{RESOLUTION:.0%}; {b['hji_minus_radial_in_error_bars']:.2g} error bars above the radial time "
                   f"{b['radial_time']:.4g})" for b in brows if b["hji"] is not None)
    out.method("bracket", Status.VERIFIED if not bad else Status.FAILED,
               f"inside the HJI box at {len(brows)} states the value lies in [evader's best line, best pursuer feedback's "
               f"guarantee against the evaders searched] = {vals}, and the HJI value lies in that bracket within its error "
               f"bar: {hj or 'no HJI value (a grid did not reach these states within its horizon)'}"
               + (f"; undecided (no upper bound, no HJI value, or inconsistent) at {[(b['x'], b['y']) for b in bad]}"
                  if bad else ""), samples=len(brows), tolerance={"upper": tol},
               coverage={**search_coverage([info], "line"), **search_coverage([info], "fan")})
    return out


def _tracking_bound(out: Outcome, p: GameParameters, speed: float, rows: list[dict]) -> None:
    """``tracking-bound``: at each axis state the value is at most ``U(|y|)``, the guarantee of the pursuer that tracks
    the evader on the axis down to ``y_c`` and then drives straight (:mod:`derivations.tracking`, its hypotheses checked
    exactly and ``U`` enclosed in Arb by :func:`~verify.paper.certify.tracking.axis_upper_bound_ball`); with the
    committed line's lower bound the value lies in ``[L, U]``. By the symmetry ``y -> -y`` (both wheels negated) the
    bound at ``-y`` is the one at ``y``."""
    got = []
    for r in rows:
        u = axis_upper_bound_ball(p, speed, abs(r["y"]))
        r["tracking_bound"] = u.get("bound_float")
        r["tracking_bound_ball"] = u.get("ball")
        got.append(u)
    held = [r for r, u in zip(rows, got) if u["holds"]]
    why = sorted({u["reason"] for u in got if not u["holds"]})
    if not held:
        out.method("tracking-bound", Status.SKIPPED, f"the tracking guarantee's hypotheses fail: {why}")
        return
    crossed = [r for r in held if r["lower_bound"] > r["tracking_bound"]]
    widths = [(r["tracking_bound"] - r["lower_bound"]) / r["tracking_bound"] for r in held]
    out.method("tracking-bound", Status.VERIFIED if not crossed and len(held) == len(rows) else Status.FAILED,
               f"at {len(held)} of {len(rows)} axis states the value is at most U(|y|) (the tracking pursuer, proven: "
               f"Arb enclosures of the closed form, hypotheses checked exactly), so it lies in [line bound, U] of "
               f"relative width {min(widths):.2g} to {max(widths):.2g}; U exceeds the printed (|y| - l)/(Vp - Ve) by "
               f"{min(r['tracking_bound'] - r['radial_time'] for r in held):.3g} to "
               f"{max(r['tracking_bound'] - r['radial_time'] for r in held):.3g}"
               + (f"; the line's bound exceeds U at {[r['y'] for r in crossed]} (a contradiction of two proofs)"
                  if crossed else "") + (f"; not applicable at the others: {why}" if why else ""),
               samples=len(rows))


def _line_beats_radial_certificate(out: Outcome, p: GameParameters, rows: list[dict], res: list[dict], ctx: Context) -> None:
    """``line-beats-radial-certificate``: at each axis state where ``line-beats-radial`` finds the evader's committed
    line beating radial flight, every pursuer control captures strictly after ``(|y| - l)/(Vp - Ve)`` against that line
    (rounded to an exact one), proven in Arb (:func:`~verify.paper.certify.reply_methods.lower_bound_method`), so the value exceeds
    the printed one there; and the stated lower bound itself, ``T_lb = L - SLACK (1 + L)`` (1e-5, :data:`BOUND_RTOL`;
    ``L`` the line's bound), where the potential bound is tight. The exact printed value at ``y``'s shortest decimal
    is the threshold."""
    t0 = time.perf_counter()
    ex = p.exact()
    cands = [{"state": (0.0, row["y"]), "alpha": r["alpha"], "speed": p.Ve_max, "line_bound": row["lower_bound"],
              "threshold": us_value(ex, ex["Ve_max"], row["y"]), "threshold_label": "(|y| - l)/(Vp - Ve)",
              "label": f"y = {row['y']:.4g} ({row['y_over_y_c']:.3g} y_c)"}
             for row, r in zip(rows, res) if row["bound"] == "above" and math.isfinite(r["alpha"])]
    w = lower_bound_method(p, cands, what="(|y| - l)/(Vp - Ve)", slack=SLACK, max_boxes=ctx.samples(50_000, 20_000, 200_000),
                           skip_reason=("no sampled axis state where line-beats-radial finds a committed line beating "
                                        "radial flight: nothing to certify"))
    out.method("line-beats-radial-certificate", *record_lower_bound_method(
        out, w, "line_beats_radial_certificate", {"seconds_in_all": round(time.perf_counter() - t0, 4), "of_states": len(rows)}),
        samples=len(cands))   # each state certified on its own: a finite sample, not a box


claim("dispersal-surface", "The dispersal surface", "Sec. 4.2",
      "On the DS an optimal strategy is not unique and the alternatives give the same value.",
      SEC4, depends=("table-1", "universal-surface", "value-hji"), methods=("mirror-tie", "hji-corner"), expected=Status.VERIFIED,
      expected_reason=("turning to the front and to the back tie against the evader's best line (CasADi); the HJI value "
                       "has a ridge with a corner there and its pursuer takes the two tied rotations on the two sides"),
      requires_capture=True,
      general=True, cost=30, sampled=("mirror-tie", "hji-corner"), expect="mirror-tie=verified hji-corner=verified",
      samples="mirror-tie=5|quick=3 hji-corner=3|quick=2")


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
               "(then backwards) give the same minimum time against the evader's best line: the optimal play is not unique",
               samples=len(rows))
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
               f"way just below (the two tied actions), and the line bound lies below the HJI value: {vals}", samples=len(inside))


# ----- key figures for the claim atlas (verify.paper.atlas) ---------------------------------------------------------------
@key_figure("universal-surface", "evader's gain on the y-axis", "l/Vp")
def _axis_gain(evidence, params):
    """The largest excess of the evader's best straight line over the US value on the y-axis beyond y_c."""
    gains = [s["gain"] for s in evidence.get("states", []) if s.get("gain") is not None]
    return max(gains) * params.Vp_max / params.l if gains else None

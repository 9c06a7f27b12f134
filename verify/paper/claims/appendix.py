"""Appendix A checks: ``lemma-5`` ... ``lemma-11`` (Theorem 4 and 5 come with the partition, issue 3)."""
from __future__ import annotations

import dataclasses
import math

import flint
import mpmath
import numpy as np
import sympy as sp

from derivations import printed
from derivations.compare import compare
from derivations.paths import QUADRANTS, barrier, retro_path, switching, transition_surface
from derivations.quartic import eliminate_s, polar
from derivations.symbols import factor_radicands, RHO_V_OF_W, SQRT_1_MINUS_RHO_V2_OF_W, Ve, Vp, b, l, phi, r, rho_d, rho_v, s, tau
from derivations.paths import _Cn, _Sn  # (|sin s|, |cos s| of the quadrant case split)
from verify.paper.certify.lemma10 import lemma10_witness, sign_test_wedge, theorem5_witness
from verify.paper.certify.partition import as_record, polar_description_certificate
from verify.paper.certify.ts_method import ts_certificate_method
from verify.paper.game import Partition
from verify.paper.game.phase import barrier_phase_diagram
from verify.paper.game.sampling import polar_coverage, polar_samples
from verify.paper.game.surfaces import (ROOT_RTOL, _mp_quartic, quartic_coefficients, quartic_positive_roots,
                                        quartic_value, root_condition, smallest_positive_root)
from verify.paper.game.theorem5 import extra_root_wedge, quartic_sign_is_reliable, theorem5_law
from verify.prover.record import add_certificate, certificate_record
from verify.core import Context, Outcome, Status, check, key_figure
from verify.core.coverage import span
from verify.paper.claims._common import add_comparisons, facts_method, identity_method, is_zero, tex, witness_float
from verify.paper.claims._power import smallest_detected
from verify.paper.claims._spec import APPA, CORRECTED, claim

_Q1 = {s: (0.05, 1.5)}  # sample s inside quadrant I for numeric witnesses


def _ratios(expr):
    """Write Ve and b through rho_v and rho_d, by the printed definitions Eqs. (3)-(4)."""
    rv, rd = printed.eq3_eq4()
    sub = {Ve: sp.solve(sp.Eq(rho_v, rv), Ve)[0], b: sp.solve(sp.Eq(rho_d, rd), b)[0]}
    return sp.simplify(sp.sympify(expr).subs(sub))


claim("lemma-5", "The US starts at y_c", "Lemma 5, Eq. (A.1)",
      "Trajectories of Eq. (A.1) reaching the y-axis reach it at y = l / rho_v.",
      APPA, depends=("adjoint", "usable-part"), methods=("sympy-derivation", "y-axis-crossing"), expected=Status.CERTIFIED,
      general=True, expect="sympy-derivation=certified y-axis-crossing=certified")


@check("lemma-5")
def lemma_5(ctx: Context) -> Outcome:
    """Integrate the straight retro-time paths (Eq. (A.1)) and find where they meet the y-axis."""
    out = Outcome()
    P = retro_path()
    pA1p, pA1m, p11 = printed.eqA1(+1), printed.eqA1(-1), printed.eq11()
    cmps = add_comparisons(out, [
        compare("(A.1) x, front arc", pA1p[0], P.forward[0], location="Eq. (A.1)", kind_if_different="false", detail="Eq. (A.1) with +"),
        compare("(A.1) y, front arc", pA1p[1], P.forward[1], location="Eq. (A.1)", kind_if_different="false", detail="Eq. (A.1) with +"),
        compare("(A.1) x, back arc", pA1m[0], P.backward[0], location="Eq. (A.1)", kind_if_different="false", detail="Eq. (A.1) with -"),
        compare("(A.1) y, back arc", pA1m[1], P.backward[1], location="Eq. (A.1)", kind_if_different="false", detail="Eq. (A.1) with -"),
        compare("(11) x", p11[0], P.forward[0], location="Eq. (11)", kind_if_different="false", detail="Eq. (11)"),
        compare("(11) y", p11[1], P.forward[1], location="Eq. (11)", kind_if_different="false", detail="Eq. (11)"),
        compare("tau_c", printed.tau_c_lemma4(), P.tau_c, location="proof of Lemma 4", kind_if_different="false", detail="retro-time of reaching the y-axis"),
        compare("y_c (Lemma 5)", printed.y_c_lemma5(), P.y_axis_hit_forward, location="Lemma 5, Sec. 4.2", kind_if_different="false", detail="where the paths meet the y-axis"),
        compare("y_c (Lemma 1, b)", printed.y_c_lemma1(), P.y_axis_hit_forward, location="proof of Lemma 1, b)", kind_if_different="false", detail="the same point as in Lemma 5"),
    ])
    identity_method(out, "sympy-derivation", cmps, "paths integrated from the terminal circle with the evader along the normal")
    facts = {"x(tau) = sin s (l - Ve tau): every path with sin s != 0 meets the y-axis at tau_c = l/Ve, independently of s":
             is_zero(P.forward[0] - sp.sin(s) * (l - Ve * tau)),
             "the back-arc paths meet it at y = -l/rho_v (the US behind the robot)": is_zero(P.y_axis_hit_backward + Vp * l / Ve)}
    facts_method(out, "y-axis-crossing", facts, "Lemma 5 for both arcs")
    out.evidence["y_c_at_parameters"] = ctx.params.y_c
    out.derive(r"x(\tau),\,y(\tau)\ \text{front}", tex(sp.Matrix(P.forward).T))
    out.derive(r"x(\tau),\,y(\tau)\ \text{back}", tex(sp.Matrix(P.backward).T))
    out.derive(r"\tau_c", tex(P.tau_c))
    out.derive(r"y(\tau_c)", tex(P.y_axis_hit_forward))
    return out


claim("lemma-6", "The switching time", "Lemma 6",
      "tau_s = |b cos s / (Vp_max sin s)|; u2* switches first for s in [0, pi], otherwise u1*.",
      APPA, depends=("adjoint", "usable-part"), methods=("sympy-derivation", "tau_s-quadrant-I"), expected=Status.CERTIFIED,
      general=True, expect="sympy-derivation=certified tau_s-quadrant-I=certified")


@check("lemma-6")
def lemma_6(ctx: Context) -> Outcome:
    """Find, quadrant by quadrant, which switching function changes sign along the straight path and when."""
    out = Outcome()
    W = switching()
    printed_tau = printed.tau_s_lemma6()
    facts, table = {}, {}
    for q, (ss, cs) in QUADRANTS.items():
        case = W.cases[q]
        sub = {sp.sin(s): ss * _Sn, sp.cos(s): cs * _Cn}
        expect = "u2" if ss > 0 else "u1"  # printed: s in [0, pi] -> u2 first, otherwise u1
        other = "u1" if expect == "u2" else "u2"
        facts[f"quadrant {q}: {expect} switches, {other} keeps its sign"] = (
            True if case.get("switches") == expect and case.get(other) == "constant sign" else False)
        facts[f"quadrant {q}: the switching function is linear in tau with non-zero slope (a real sign change)"] = (
            True if case.get("slope") is not None and case["slope"].is_nonzero else None)
        ptau = printed_tau.subs(sub)
        facts[f"quadrant {q}: tau_s = |b cos s / (Vp sin s)|"] = (
            is_zero(ptau - case["tau_s"]) if "tau_s" in case else False)
        table[q] = {"switches": case.get("switches"), "tau_s": str(case.get("tau_s")),
                    "sigma1": str(case["sigma1"]), "sigma2": str(case["sigma2"])}
    q1 = W.cases["I"]
    facts["quadrant I: u2 switches from +Vp to -Vp (sigma2 < 0 before, > 0 after), as Sec. 4.2 says"] = (
        True if q1["initial_signs"][1] == -1 and q1["slope"].is_positive else False)
    facts_method(out, "sympy-derivation", facts, "switching functions along the straight retro-time paths")
    cmps = add_comparisons(out, [compare("tau_s (Lemma 4, quadrant I)", printed.tau_s_lemma4(), W.tau_s,
                                         location="proof of Lemma 4", kind_if_different="false", detail="switching time", domain=_Q1)])
    identity_method(out, "tau_s-quadrant-I", cmps, "Lemma 4's tau_s equals Lemma 6's in quadrant I")
    out.evidence["by_quadrant"] = table
    out.erratum(
        kind="notation", location="Lemma 6",
        printed="if s in [0, pi], u2* switches first, otherwise u1*", derived="s in (0, pi): u2 switches; s in (-pi, 0): u1 switches; s in {0, pi}: no switch",
        printed_latex=r"s \in [0,\pi]", derived_latex=r"s \in (0,\pi)",
        detail="at s = 0 and s = pi the path runs along the y-axis, sin s = 0, tau_s is undefined and no control ever switches (the switching functions keep the sign of -cos s).",
    )
    out.derive(r"\sigma_1(\tau),\ \sigma_2(\tau)\ \text{(quadrant I, } S_n=|\sin s|,\ C_n=|\cos s|)",
               tex(sp.Matrix([q1["sigma1"], q1["sigma2"]]).T))
    out.derive(r"\tau_s", tex(W.tau_s_abs))
    return out


claim("lemma-8", "UP angles reaching the y-axis", "Lemma 8",
      "Retro-time trajectories reaching the y-axis have s in [0, arctan(rho_v rho_d)].",
      APPA, depends=("lemma-5", "lemma-6"), methods=("sympy-derivation", "s_c-printed-vs-derived"), expected=Status.CERTIFIED,
      general=True, expect="sympy-derivation=certified s_c-printed-vs-derived=certified")


@check("lemma-8")
def lemma_8(ctx: Context) -> Outcome:
    """Prove tau_c <= tau_s iff s <= atan(rho_v rho_d) on (0, pi/2)."""
    out = Outcome()
    W, P = switching(), retro_path()
    gap = _ratios(W.tau_s - P.tau_c)
    factor = l / (rho_v * Vp * sp.tan(s))
    facts = {
        "tau_s - tau_c = l/(Ve tan s) (rho_v rho_d - tan s)": is_zero(gap - factor * (rho_v * rho_d - sp.tan(s))),
        "l/(Ve tan s) > 0 for s in (0, pi/2)": True if factor.subs(sp.tan(s), _Sn).is_positive else None,
        "tan is strictly increasing on (0, pi/2), so tan s <= rho_v rho_d iff s <= atan(rho_v rho_d)":
            True if sp.is_strictly_increasing(sp.tan(s), sp.Interval.open(0, sp.pi / 2)) else None,
        "s = 0: the path runs along the y-axis (x = 0 for all tau)": is_zero(P.forward[0].subs(s, 0)),
    }
    facts_method(out, "sympy-derivation", facts, "the paths reaching the y-axis before the switch")
    cmps = add_comparisons(out, [
        compare("s_c (Sec. 5, Lemma 8)", printed.s_c_section5(), W.s_c, location="Sec. 5, Lemma 8",
                kind_if_different="false", detail="the last UP angle whose path reaches the y-axis"),
    ])
    identity_method(out, "s_c-printed-vs-derived", cmps, "s_c = atan(rho_v rho_d)")
    add_comparisons(out, [
        compare("tan^{-1}(rho_v, rho_d) (Lemma 4)", printed.s_c_lemma4(), W.s_c, location="proof of Lemma 4 (twice)",
                kind_if_different="typo", claim="lemma-4",
                detail="Lemma 4 writes tan^{-1}(rho_v, rho_d); read as a two-argument arctangent it is atan(rho_v/rho_d), "
                       "a different angle; the proof means Lemma 8's atan(rho_v rho_d)."),
    ], key="misprints")
    p = ctx.params
    out.evidence["at_parameters"] = {"s_c_rad": p.s_c, "s_c_deg": math.degrees(p.s_c),
                                     "atan2(rho_v, rho_d)_deg": math.degrees(math.atan2(p.rho_v, p.rho_d))}
    out.derive(r"\tau_s - \tau_c", tex(sp.factor(gap)))
    out.derive("s_c", tex(W.s_c))
    return out


claim("lemma-9", "UP angles ending at the switch", "Lemma 9",
      "Straight trajectories with s in (arctan(rho_v rho_d), arccos(rho_v)] terminate when the DDR switches.",
      APPA, depends=("lemma-6", "lemma-8"), methods=("sympy-derivation",), expected=Status.CERTIFIED,
      general=True, expect="sympy-derivation=certified")


@check("lemma-9")
def lemma_9(ctx: Context) -> Outcome:
    """Prove that paths with s in (s_c, S] switch before reaching the y-axis, inside quadrant I."""
    out = Outcome()
    W, P = switching(), retro_path()
    x_at_switch = sp.simplify(P.forward[0].subs(tau, W.tau_s))
    gap = _ratios(W.tau_s - P.tau_c)
    factor = l / (rho_v * Vp * sp.tan(s))
    facts = {
        "tau_s - tau_c = l/(Ve tan s)(rho_v rho_d - tan s) < 0 for s in (s_c, pi/2)": is_zero(gap - factor * (rho_v * rho_d - sp.tan(s))),
        "x(tau_s) = sin s (l - Ve tau_s) > 0 iff tau_s < tau_c: the switch happens inside quadrant I":
            is_zero(x_at_switch - sp.sin(s) * (l - Ve * W.tau_s)),
        "cos S = rho_v > 0 and S lies in [0, pi] (the range of acos), so S < pi/2 and (s_c, S] lies in (0, pi/2)":
            True if sp.cos(sp.acos(rho_v)) == rho_v and rho_v.is_positive else None,
    }
    facts_method(out, "sympy-derivation", facts, "the paths ending at the switch")
    p = ctx.params
    out.evidence["interval_at_parameters_deg"] = [math.degrees(p.s_c), math.degrees(p.S)]
    out.evidence["interval_nonempty"] = p.s_c < p.S
    out.evidence["note"] = "(s_c, S] is non-empty exactly when the barrier does not close (Lemma 7)"
    out.derive(r"x(\tau_s)", tex(x_at_switch))
    return out


claim("lemma-7", "The barrier", "Lemma 7",
      "The barrier is a straight segment and meets the y-axis iff rho_v >= |tan S| / rho_d.",
      APPA, depends=("usable-part", "lemma-6"), methods=("sympy-derivation", "condition-printed-vs-derived", "phase-diagram"),
      certifying=("sympy-derivation", "condition-printed-vs-derived"), expected=Status.CERTIFIED,
      expected_reason=("proved by SymPy: the barrier is straight, ends at Eq. (9) at s = S, and tau_s(S) - tau_c = "
                       "l/(Ve tan S)(rho_v rho_d - tan S), which is the printed condition; the phase diagram is a "
                       "numerical cross-check"),
      general=True, sampled=("phase-diagram",),
      expect="sympy-derivation=certified condition-printed-vs-derived=certified phase-diagram=verified",
      samples="phase-diagram=160801|quick=6561",
      coverage={
          "phase-diagram": {
              "rho_v": "0.02:0.98",
              "rho_d": "0.02:1",
          },
      })


@check("lemma-7")
def lemma_7(ctx: Context) -> Outcome:
    """Derive the barrier from the BUP: tangency, straightness, end point, and when it meets the y-axis."""
    out = Outcome()
    B, T = barrier(), transition_surface()
    S = sp.acos(Ve / Vp)
    ts_end = [sp.simplify(e.subs(rho_v, Ve / Vp).subs(s, S)) for e in (T.x, T.y)]
    facts = {
        "n . f = 0 at the BUP under straight motion (the barrier is semipermeable there)": is_zero(B.tangency),
        "omega = 0 until the switch, so the costate is constant and the path is affine in tau (d^2/dtau^2 = 0): a straight segment":
            is_zero(retro_path().forward[0].diff(tau, 2)) and is_zero(retro_path().forward[1].diff(tau, 2)),
        "the segment ends at the TS end point, Eq. (9) at s = S": is_zero(B.end[0] - ts_end[0]) and is_zero(B.end[1] - ts_end[1]),
        "tau_s(S) - tau_c = l/(Ve tan S)(rho_v rho_d - tan S)": is_zero(B.gap_factorization_residual),
    }
    facts_method(out, "sympy-derivation", facts, "the barrier from the BUP")
    # the printed condition against the derived one, exactly, with rho_v = w(w+2)/(w^2+2w+2) in (0, 1)
    tanS_w = SQRT_1_MINUS_RHO_V2_OF_W / RHO_V_OF_W
    printed_cond = printed.barrier_meets_y_axis_lemma7()
    lhs_minus_rhs = sp.simplify(factor_radicands((printed_cond.lhs - printed_cond.rhs).subs(rho_v, RHO_V_OF_W)))
    derived_gap = sp.simplify(factor_radicands((rho_v * rho_d - sp.tan(sp.acos(rho_v))).subs(rho_v, RHO_V_OF_W)))
    same = sp.simplify(lhs_minus_rhs * rho_d - derived_gap)
    facts2 = {"printed 'rho_v >= |tan S|/rho_d' equals 'rho_v rho_d - tan S >= 0' (times rho_d > 0), for every rho_v in (0,1)":
              is_zero(same), "tan S > 0 for rho_v in (0, 1)": True if tanS_w.is_positive else None}
    facts_method(out, "condition-printed-vs-derived", facts2, "Lemma 7's condition")
    pd = barrier_phase_diagram(ctx.samples(401, 81), smallest_detected)
    RV, RD, _ = pd.pop("arrays")
    out.evidence["phase_diagram"] = pd
    out.method("phase-diagram", Status.VERIFIED if pd["disagree"] == 0 else Status.REFUTED,
               f"over a {pd['grid'][0]}x{pd['grid'][1]} grid of (rho_v, rho_d): the barrier (derived end point) reaches "
               f"the y-axis exactly where rho_v >= tan(S)/rho_d; {pd['disagree']} disagree",
               samples=pd["agree"] + pd["disagree"],   # the grid points off the boundary (within 1e-12 of it: undecided)
               coverage={"rho_v": span(RV), "rho_d": span(RD)})
    p = ctx.params
    out.evidence["at_parameters"] = {"rho_v": p.rho_v, "tan_S_over_rho_d": math.tan(p.S) / p.rho_d,
                                     "barrier_meets_y_axis": p.barrier_closes}
    out.derive(r"\text{BUP}", tex(sp.Matrix(B.start).T))
    out.derive(r"\text{direction}", tex(sp.Matrix(B.direction).T))
    out.derive(r"\text{end} = (x(S), y(S))", tex(sp.Matrix(B.end).T))
    out.derive(r"\tau_s(S) - \tau_c", tex(B.meets_y_axis_gap))
    return out


claim("lemma-11", "The barrier radius", "Lemma 11, Eq. (A.3)",
      "On the BS, r = r_B = Vp_max l sin S / (Vp_max sin phi - Ve_max sin(phi - S)).",
      APPA, depends=("lemma-7",), methods=("sympy-derivation", "end-points"), expected=Status.CERTIFIED,
      general=True, expect="sympy-derivation=certified end-points=certified")


@check("lemma-11")
def lemma_11(ctx: Context) -> Outcome:
    """Derive the polar radius of the barrier line and compare with Eq. (A.3)."""
    out = Outcome()
    B = barrier()
    cmps = add_comparisons(out, [compare("r_B", printed.barrier_radius_A3(), B.radius, location="Eq. (A.3)",
                                         kind_if_different="false", detail="the barrier radius",
                                         domain={phi: (0.05, 1.5), Ve: (0.1, 0.9), Vp: (1.0, 1.9)})])
    identity_method(out, "sympy-derivation", cmps, "r_B from the line through the BUP along the barrier direction")
    S = sp.acos(Ve / Vp)
    end_r = sp.sqrt(B.end[0] ** 2 + B.end[1] ** 2)
    phi_ts = sp.atan2(B.end[0], B.end[1])
    facts = {"r_B(S) = l (the barrier starts at the BUP)": is_zero(B.radius.subs(phi, S) - l)}
    p = ctx.params
    ex = p.exact()   # exact rationals: a 50-digit comparison of float-substituted expressions would be 16-digit noise
    num = {Ve: sp.Rational(ex["Ve_max"]), Vp: sp.Rational(ex["Vp_max"]), l: sp.Rational(ex["l"]), b: sp.Rational(ex["b"])}
    phi_ts_v = float(phi_ts.subs(num))
    rb_ts = float(B.radius.subs(num).subs(phi, phi_ts_v))
    out.evidence["at_parameters"] = {"phi_TS_deg": math.degrees(phi_ts_v), "phi_B_deg": math.degrees(p.S),
                                     "r_B(phi_TS)": rb_ts, "|TS(S)|": float(end_r.subs(num))}
    facts["r_B(phi_TS) = |(x(S), y(S))| at the given parameters (50 digits)"] = (
        True if abs(sp.N(B.radius.subs(num).subs(phi, phi_ts.subs(num)) - end_r.subs(num), 50)) < 1e-40 else False)
    facts_method(out, "end-points", facts, "the barrier radius at both ends")
    out.derive("r_B", tex(B.radius))
    return out


# ----- Lemma 10's sign property and Theorem 5's law against the geometric partition (issue 3) ------------------
def _point(x, y, **extra) -> dict:
    return {"x": float(x), "y": float(y), "r": float(math.hypot(x, y)), "phi": float(math.atan2(x, y)), **extra}


def _dense_samples(ctx: Context):
    """The partition's surfaces, dense quadrant-I samples, their classification and polar coordinates."""
    P = Partition.from_params(ctx.params)
    S = P.surfaces
    x, y = polar_samples(S, n_phi=ctx.samples(400, 120), n_r=ctx.samples(200, 60))
    return S, x, y, P.classify(x, y), np.hypot(x, y), np.arctan2(x, y)


def _grid_coverage(S, x, y, mask) -> dict:
    """The bearings and radii the compared states (``mask`` of the dense samples) span, measured."""
    return polar_coverage(S.l, x[mask], y[mask])


def sign_property_outcome(out: Outcome, ctx: Context) -> None:
    """Lemma 10's sign property, as stated (all of quadrant I) and on ``phi`` in ``(0, phi_TS)``."""
    S, x, y, c, r, ph = _dense_samples(ctx)
    F = quartic_value(S, r, ph)
    ok = ~c.near_boundary & quartic_sign_is_reliable(S, r, ph)
    positive = ok & (F > 0)
    bad = positive & c.straight
    band = (ph > 0) & (ph < S.phi_TS)
    bad_band = bad & band
    n_pos, n_band = int(positive.sum()), int((positive & band).sum())
    out.evidence["sign_property"] = {
        "samples": int(len(x)), "excluded_near_boundary_or_rounding": int((~ok).sum()),
        "states_with_F_positive": n_pos, "of_which_in_R_S": int(bad.sum()),
        "states_with_F_positive_and_phi_in_(0,phi_TS)": n_band, "of_which_in_R_S_in_band": int(bad_band.sum()),
        "counterexamples": [_point(a, b_, F=float(f), region="Region I (straight)")
                            for a, b_, f in zip(x[bad][:8], y[bad][:8], F[bad][:8])],
        "phi_TS": S.phi_TS, "S": S.usable_part_angle}
    # the property is about the states with F > 0: they are its sample (n_pos, n_band), not the whole grid
    if bad.any():
        out.method("sign-property-as-stated", Status.REFUTED,
                   f"{int(bad.sum())} of {n_pos} sampled states with F > 0 lie in R_S (Region I), all with phi in "
                   f"[{ph[bad].min():.4f}, {ph[bad].max():.4f}] outside (0, phi_TS = {S.phi_TS:.4f}); first one in the evidence",
                   samples=n_pos, coverage=_grid_coverage(S, x, y, positive))
    else:
        out.method("sign-property-as-stated", Status.VERIFIED, f"all {n_pos} sampled states with F > 0 lie in R_R",
                   samples=n_pos, coverage=_grid_coverage(S, x, y, positive))
    if bad_band.any():
        out.method("sign-property-on-(0,phi_TS)", Status.REFUTED, f"{int(bad_band.sum())} counterexamples with phi in (0, phi_TS)",
                   samples=n_band, coverage=_grid_coverage(S, x, y, positive & band))
    else:
        out.method("sign-property-on-(0,phi_TS)", Status.VERIFIED,
                   f"all {n_band} sampled states with F > 0 and 0 < phi < phi_TS lie in R_R (rounding-safe samples; "
                   f"grid reaching 1e-9 of the TS, the BS and the axes)", samples=n_band,
                   coverage=_grid_coverage(S, x, y, positive & band))
    if bad.any():
        k = int(np.argmax(bad))
        out.erratum(
            kind="hypothesis", location="Lemma 10",
            printed="if the right term of (A.2) is > 0, the state is above the TS (in R_R)",
            derived="true for phi in (0, phi_TS) only; near the barrier F > 0 inside Region I",
            printed_latex=r"F(r,\phi) > 0 \Rightarrow (r,\phi) \in R_R",
            derived_latex=r"F(r,\phi) > 0,\ 0<\phi<\phi_{TS} \Rightarrow (r,\phi) \in R_R",
            detail=(f"counterexample: (x, y) = ({witness_float(x[k])}, {witness_float(y[k])}), phi = {ph[k]:.6g} in [phi_TS, S] = "
                    f"[{S.phi_TS:.6g}, {S.usable_part_angle:.6g}], F = {F[k]:.3g} > 0, but the state is in Region I "
                    "(its straight path from the UP reaches it before the switch). Theorem 5 applies the test only "
                    "on (0, phi_TS), where it holds."),
        )


def theorem5_outcome(out: Outcome, ctx: Context) -> None:
    """Theorem 5's controls against the geometric partition on dense quadrant-I samples."""
    S, x, y, c, r, ph = _dense_samples(ctx)
    rotate, straight = theorem5_law(S, x, y)
    ok = ~c.near_boundary & quartic_sign_is_reliable(S, r, ph) & (np.abs(r - S.barrier_radius(ph)) > 1e-12 * r)
    geo_straight = c.straight
    wrong = ok & ((rotate & geo_straight) | (straight & ~geo_straight))
    unassigned = ok & ~rotate & ~straight
    n = int(ok.sum())
    wedge = extra_root_wedge(S, n=ctx.samples(2000, 400))
    ex = []
    idx = np.flatnonzero(wrong)
    idx = idx[np.argsort(-ph[idx])]                   # the widest angles first: the least degenerate examples
    _, first = np.unique(np.round(ph[idx], 12), return_index=True)
    for i in idx[np.sort(first)][:8]:
        roots = quartic_positive_roots(S, ph[i])
        ex.append(_point(x[i], y[i], F=float(quartic_value(S, r[i], ph[i])), theorem5="straight" if straight[i] else "rotate",
                         partition="straight" if geo_straight[i] else "rotate", r_TS=float(S.ts_radius(ph[i])),
                         roots_of_F_phi=[float(v) for v in roots]))
    out.evidence.update({
        "samples_compared": n, "excluded_near_boundary_or_rounding": int(len(x) - n),
        "disagreements": int(wrong.sum()), "unassigned_by_theorem5": int(unassigned.sum()),
        "counterexamples": ex, "extra_roots": wedge,
        "domain": "quadrant I, l < r <= 8 l, phi in (0, pi/2), radii within 1e-9 of the TS and BS and angles within 1e-9 of the axes"})
    if wrong.any() and wedge["phi_star"] is None:
        # no angle with extra roots was sampled: the wedge explanation does not apply, so the states are listed as found
        out.method("dense-grid-vs-partition", Status.REFUTED,
                   f"{int(wrong.sum())} of {n} states get the wrong control (phi up to {ph[wrong].max():.4g}); the search "
                   f"for angles where F_phi has extra positive roots found none (at most {wedge['max_roots']}), so the cause "
                   "is not located: see the counterexamples and their roots", samples=n, coverage=_grid_coverage(S, x, y, ok))
    elif wrong.any():
        out.method("dense-grid-vs-partition", Status.REFUTED,
                   f"{int(wrong.sum())} of {n} states get the wrong control; all have phi < {ph[wrong].max():.4g}, where F_phi "
                   f"has three positive roots (phi < phi* = {wedge['phi_star']:.6g}): F < 0 between the 2nd and 3rd root "
                   "although the state is above the TS (rotation)", samples=n, coverage=_grid_coverage(S, x, y, ok))
    if wrong.any() and wedge["phi_star"] is not None:
        i = int(idx[0])
        out.erratum(
            kind="false", location="Theorem 5 (1a), (2a)",
            printed="phi in (0, phi_TS): rotate iff the Lemma 10 equation >= 0, straight iff < 0",
            derived="rotate iff r >= r_phi = min R_phi (as Theorem 3 does); the sign test fails where F_phi has three positive roots",
            printed_latex=r"\phi\in(0,\phi_{TS}):\ F(r,\phi) \ge 0 \iff (r,\phi)\in R_R",
            derived_latex=r"\phi\in(0,\phi_{TS}):\ r \ge r_\phi = \min R_\phi \iff (r,\phi)\in R_R",
            detail=(f"for phi < phi* = {wedge['phi_star']:.6g} rad, F_phi has positive roots r_TS < r_2 < r_3 (the extra two lie on "
                    "the continuation of Eq. (9) to s near -pi, not on the TS); between r_2 and r_3, F < 0 but the state is above "
                    f"the TS, in R_R. Example: (x, y) = ({witness_float(x[i])}, {witness_float(y[i])}), F = {quartic_value(S, r[i], ph[i]):.3g}: "
                    "Theorem 5 says straight, the partition rotates."),
            witness=ex[0] if ex else None,
        )
    if not wrong.any():
        out.method("dense-grid-vs-partition", Status.VERIFIED, f"all {n} states agree", samples=n,
                   coverage=_grid_coverage(S, x, y, ok))
    if unassigned.any():
        out.evidence["note_unassigned"] = "Theorem 5 assigns no control on the BS (r = r_B) nor on the y-axis (phi = 0)"


claim("lemma-10", "The transition-surface quartic", "Lemma 10, Eq. (A.2)",
      "Eliminating s from Eq. (9) gives the quartic (A.2); if its right side is > 0 the state is above the TS.",
      APPA, depends=("eq-9",), methods=("resultant-elimination", "elimination-facts", "sign-property-as-stated",
                                           "sign-property-on-(0,phi_TS)", "sign-property", "arb-witness"),
      expected=Status.REFUTED, expected_reason=("the quartic is certified, but F > 0 also holds inside Region I next to "
                                                "the barrier (phi in [phi_TS, S]); on (0, phi_TS) the property holds"),
      general=True, sampled=("sign-property-as-stated", "sign-property-on-(0,phi_TS)"),
      expect="resultant-elimination=certified elimination-facts=certified sign-property-as-stated=refuted "
             "sign-property-on-(0,phi_TS)=verified sign-property=skipped arb-witness=refuted",
      samples="sign-property-as-stated=82244|quick=9034 sign-property-on-(0,phi_TS)=22335|quick=2327",
      coverage={
          "sign-property-as-stated": {
              "bearings": "1e-05:1.570796326",
              "bearing_arc": "1.570786326",
              "radii": "1.000000001:8",
          },
          "sign-property-on-(0,phi_TS)": {
              "bearings": "1e-05:0.5044412914",
              "bearing_arc": "0.5044312914",
              "radii": "1.096585611:8",
          },
      })


@check("lemma-10")
def lemma_10(ctx: Context) -> Outcome:
    """Eliminate s from Eq. (9) by resultants and a Gröbner basis; compare with the printed (A.2)."""
    out = Outcome()
    E = eliminate_s()
    F_derived = polar(E.generator)
    cmps = add_comparisons(out, [compare("(A.2)", printed.quartic_A2(), F_derived, location="Eq. (A.2)",
                                         kind_if_different="false", detail="the TS quartic of Lemma 10")])
    identity_method(out, "resultant-elimination", cmps, "(A.2) against the generator of the elimination ideal, in polar form")
    irreducible = [f for f, _ in E.resultant_factors]
    facts = {
        "the resultant has the Gröbner generator as its only non-constant factor": True if len(irreducible) == 1 and is_zero(sp.expand(irreducible[0]) - sp.expand(E.generator) * sp.cancel(irreducible[0] / E.generator)) and sp.cancel(irreducible[0] / E.generator).is_number else None,
        "generator = x^2((b+x)^2 + y^2) - (l(b+x) - b rho_v y)^2 exactly (coefficient ratio 1)": True if E.generator_vs_closed_form == 1 else None,
        "the generator vanishes identically on Eq. (9)": is_zero(E.on_curve_residual),
    }
    facts_method(out, "elimination-facts", facts, "the elimination of s")
    out.evidence["normalisation"] = (
        "(A.2) is the polar form of the elimination-ideal generator normalised to a unit coefficient of x^4 "
        f"(the resultant is {sp.sstr(E.resultant_content)} times it); (A.2)'s r^4 sin^2 phi cos^2 phi + r^4 sin^4 phi "
        "is r^4 sin^2 phi left unsimplified. On the TS, tan s = (b + x)/y, which is how s disappears.")
    out.evidence["zero_set"] = ("F = 0 is the whole curve of Eq. (9) for every s with sin s != 0 (both signs of "
                                "x sqrt((b+x)^2+y^2) = l(b+x) - b rho_v y): the TS is only its arc s in (s_c, S]")
    if ctx.params.barrier_closes:
        out.method("sign-property", Status.SKIPPED, "the barrier closes: there is no TS to be above")
        out.method("arb-witness", Status.SKIPPED, "the barrier closes: no sampled counterexample to re-evaluate")
    else:
        sign_property_outcome(out, ctx)
        out.errata = [_with_uses_analysis(e) if e.kind == "hypothesis" and e.location == "Lemma 10" else e
                      for e in out.errata]
        _witness_method(out, ctx, out.evidence["sign_property"].get("counterexamples", []), lemma10_witness,
                        "Lemma 10 as printed (F > 0 => R_R)")
    out.derive(r"\mathrm{Res}", tex(sp.factor(E.resultant)))
    out.derive(r"F(x,y)", tex(E.closed_form))
    out.derive(r"F(r,\phi)", tex(_reduced_trig(F_derived)))
    return out


def _reduced_trig(F: sp.Expr) -> sp.Expr:
    """``F(r, phi)`` tidied for display: reduced modulo ``sin^2 + cos^2 = 1`` (cosine to at most the first power), in powers of r.

    Polynomial division, deterministic and fast; ``sp.trigsimp`` on the whole quartic can run for many minutes under
    some hash seeds (its factorization order depends on them), which once stalled a CI run.
    """
    sn, cs = sp.symbols("sn cs")
    P = sp.expand(F).subs({sp.sin(phi): sn, sp.cos(phi): cs})
    _, rem = sp.reduced(P, [sn**2 + cs**2 - 1], cs, sn)
    return sp.collect(sp.expand(rem.subs({sn: sp.sin(phi), cs: sp.cos(phi)})), r)


claim("theorem-5", "State-feedback controls of [17]", "Theorem 5",
      "The controls as stated (the sign test of Lemma 10 and the barrier test) match the geometric partition.",
      APPA, depends=("lemma-10", "lemma-11", "lemma-4"), methods=("dense-grid-vs-partition", "arb-witness"),
      expected=Status.REFUTED, expected_reason=("the sign test gives 'straight' on a wedge above the TS next to the US, "
                                                "where F_phi has three positive roots"), requires_capture=True,
      general=True, sampled=("dense-grid-vs-partition",), expect="dense-grid-vs-partition=refuted arb-witness=refuted",
      samples="dense-grid-vs-partition=91866|quick=11001",
      coverage={
          "dense-grid-vs-partition": {
              "bearings": "1e-09:1.570796326",
              "bearing_arc": "1.570796325",
              "radii": "1.000000001:8",
          },
      })


@check("theorem-5")
def theorem_5(ctx: Context) -> Outcome:
    """Theorem 5's state-feedback controls against the geometric partition, on a dense grid."""
    out = Outcome()
    theorem5_outcome(out, ctx)
    _witness_method(out, ctx, [w for w in out.evidence.get("counterexamples", [])
                               if w.get("theorem5") == "straight" and w.get("partition") == "rotate"],
                    theorem5_witness, "Theorem 5 (2a) (0 < phi < phi_TS, F < 0 => straight)")
    out.errata = [dataclasses.replace(e, detail=e.detail + " " + _THEOREM5_KIND) if e.kind == "false" and
                  (e.claim or "theorem-5") == "theorem-5" else e for e in out.errata]
    return out


def _witness_method(out: Outcome, ctx: Context, candidates: list, evaluate, what: str, tries: int = 4) -> None:
    """The method ``arb-witness``: the sampled counterexamples re-evaluated in Arb at exact rational states.

    ``evaluate(params, x, y)`` is :func:`verify.paper.certify.lemma10.lemma10_witness` or ``theorem5_witness``. The first
    candidates (their float coordinates read as exact shortest decimals) are evaluated in turn until one is decided:
    refuted (a rigorous counterexample) when every enclosure excludes its threshold, failed (undecided) when each
    tried has an enclosure that straddles or a condition that does not hold; skipped when there is no candidate.
    """
    if not candidates:
        out.method("arb-witness", Status.SKIPPED, f"no sampled counterexample of {what} to re-evaluate")
        return
    results = []
    for c in candidates[:tries]:
        w = evaluate(ctx.params, c["x"], c["y"])
        results.append(w)
        if w["verdict"] == "proven":
            break
    w = results[-1]
    out.evidence["arb_witness"] = w
    if len(results) > 1:
        out.evidence["arb_witness_tried"] = [{"state": r["state"], "reason": r["reason"]} for r in results[:-1]]
    add_certificate(out.evidence, certificate_record(
        "arb-witness", "witness", w["statement"], {"x": w["state"]["x"], "y": w["state"]["y"]}, w["verdict"],
        seconds=sum(r["seconds"] for r in results), witness=w["state"],
        conditions={k: {"holds": v["holds"], "enclosure": v["enclosure"]} for k, v in w["conditions"].items()},
        precision_bits=w["precision_bits"], reason=w["reason"]))
    conds = "; ".join(f"{k}: {v['enclosure']}" for k, v in w["conditions"].items())
    if w["verdict"] == "proven":
        out.method("arb-witness", Status.REFUTED,
                   f"rigorous: {what} fails at the exact rational state (x, y) = ({w['state']['x']}, {w['state']['y']}) "
                   f"(the sampled counterexample's shortest decimals), every enclosure deciding at {w['precision_bits']} bits: "
                   f"{w['statement']}. Enclosures: {conds}")
    else:
        out.method("arb-witness", Status.FAILED,
                   f"undecided: {len(results)} sampled counterexample(s) re-evaluated in Arb, none rigorous ({w['reason']}); "
                   f"last: (x, y) = ({w['state']['x']}, {w['state']['y']}): {conds}")


# ----- the analysis behind the errata kinds of lemma-10 and theorem-5 (the erratum rule, registry.ERRATUM_RULE) -------
_LEMMA10_USES = (
    "Kind 'hypothesis' by the erratum rule: Lemma 10 is printed without an interval, but every use of it in the paper "
    "lies on phi in (0, phi_TS), where the corrected statement holds (lemma-10-corrected: certified by Arb at the given "
    "parameters, F(t X(s)) < 0 on every segment from the origin to a TS point X(s), s in [s_c, S]). The uses: "
    "Observation 6.2 (1)-(2) takes the equation (A.2) for phi in (0, phi_TS) only and uses its zero set, not the sign; "
    "Lemma 4 (phi in (0, phi_TS)) uses the construction of F = 0, not the sign; Theorem 5 (1a)/(2a) applies the sign "
    "test only for phi in (0, phi_TS) ((1b), (2b) use r_B on [phi_TS, phi_B], (1c) r >= l); Theorem 3's proof uses "
    "Lemma 4's r_phi, not the sign of F. Theorem 5's own failure (theorem-5) is not a use of Lemma 10 outside this "
    "hypothesis: it lies at phi < phi* < phi_TS, inside the corrected hypothesis, where Lemma 10 (F > 0 => R_R, so "
    "R_S => F <= 0) is true; what fails there is (2a) 'F < 0 => R_S', the converse, which Lemma 10 does not state.")

_THEOREM5_KIND = (
    "Kind 'false' by the erratum rule: Theorem 5 is the control law for every state of quadrant I and the paper uses it "
    "so (Theorem 3 and Sec. 6.4 call the image law congruent with it; Sec. 4 plays it), and the wedge phi < phi* where it "
    "fails lies inside that domain, so no corrected hypothesis that every use satisfies rescues it. The failure is "
    "Theorem 5's own: (1a) 'F >= 0 => rotate' is Lemma 10 on (0, phi_TS) (true there, lemma-10-corrected) plus F = 0 only "
    "at r_TS and above it; (2a) 'F < 0 => straight' is the converse of Lemma 10, which Lemma 10 does not state and which "
    "is false exactly for phi in (0, phi*) (theorem-5-corrected: tan phi* is a root of the discriminant of F_phi). "
    "Theorem 3's test r >= r_phi = min R_phi (Lemma 4) is the correct one, so Theorem 3 is not congruent with the printed "
    "Theorem 5 on that wedge.")


def _with_uses_analysis(e):
    """Lemma 10's erratum with the analysis of where the paper uses it (why its kind is ``hypothesis``)."""
    return dataclasses.replace(e, detail=e.detail + " " + _LEMMA10_USES)


# ----- corrected statements (CLAIMS.md, Corrected statements) --------------------------------------------------------
claim("lemma-10-corrected", "The transition-surface quartic, sign property on (0, phi_TS)", "Lemma 10, Eq. (A.2)",
      "Eliminating s from Eq. (9) gives the quartic (A.2); changed against the paper: the hypothesis 0 < phi < phi_TS is "
      "added, so: if F(r, phi) > 0 and 0 < phi < phi_TS, then r > r_TS(phi), the state is above the TS (in R_R).",
      CORRECTED, depends=("eq-9",), corrects="lemma-10",
      methods=("resultant-elimination", "sign-property-on-(0,phi_TS)", "ts-segment-arb-certificate"),
      certifying=("resultant-elimination", "ts-segment-arb-certificate"), expected=Status.CERTIFIED, requires_capture=True,
      expected_reason=("the quartic identity is exact (SymPy); F(t X(s)) < 0 on every segment from the origin to a TS point "
                       "X(s), s in [s_c, S], by Arb at the given parameters (so F > 0 => r > r_TS(phi) for every phi in "
                       "[0, phi_TS]); the sampled states with F > 0 in the wedge all lie in the partition's R_R"), cost=8,
      general=True, sampled=("sign-property-on-(0,phi_TS)",),
      expect="resultant-elimination=certified sign-property-on-(0,phi_TS)=verified ts-segment-arb-certificate=certified",
      samples="sign-property-on-(0,phi_TS)=22335|quick=2327",
      coverage={
          "sign-property-on-(0,phi_TS)": {
              "bearings": "1e-05:0.5044412914",
              "bearing_arc": "0.5044312914",
              "radii": "1.096585611:8",
          },
      })


@check("lemma-10-corrected")
def lemma_10_corrected(ctx: Context) -> Outcome:
    """Lemma 10 with ``phi`` restricted to ``(0, phi_TS)``: the quartic identity and its sign property there."""
    out = Outcome()
    E = eliminate_s()
    cmps = add_comparisons(out, [compare("(A.2)", printed.quartic_A2(), polar(E.generator), location="Eq. (A.2)",
                                         kind_if_different="false", detail="the TS quartic of Lemma 10")])
    identity_method(out, "resultant-elimination", cmps, "(A.2) against the generator of the elimination ideal, in polar form")
    # the sampled sign property: the same function as lemma-10's, on the same grid; only its (0, phi_TS) part is this claim
    scratch = Outcome()
    sign_property_outcome(scratch, ctx)
    band = next(m for m in scratch.methods if m.name == "sign-property-on-(0,phi_TS)")
    out.method("sign-property-on-(0,phi_TS)", band.status,
               band.detail + " (Partition.classify's R_R: the geometric partition, not the TS test)", samples=band.samples,
               tolerance=band.tolerance, coverage=band.coverage)
    sp_ev = scratch.evidence["sign_property"]
    out.evidence["sign_property"] = {k: v for k, v in sp_ev.items() if k != "counterexamples"}
    cert, st, detail = ts_certificate_method(out, ctx.params, method="ts-segment-arb-certificate")
    out.method("ts-segment-arb-certificate", st, detail)
    if band.status is Status.REFUTED:
        out.erratum(kind="false", location="Lemma 10 (phi in (0, phi_TS))", printed="F > 0, 0 < phi < phi_TS => R_R",
                    derived="sampled states with F > 0 and 0 < phi < phi_TS lie in R_S", detail=band.detail,
                    witness=next((w for w in sp_ev.get("counterexamples", []) if 0 < w["phi"] < sp_ev["phi_TS"]), None))
    out.evidence["statement_changed"] = ("Lemma 10 as printed: F > 0 => R_R on all of quadrant I (refuted: lemma-10). "
                                         "Corrected: the hypothesis 0 < phi < phi_TS is added; nothing else changes.")
    out.evidence["reach"] = ("certificate: every phi in [0, phi_TS] and every radius up to the TS (no margin); sampling: "
                             f"{sp_ev['samples']} quadrant-I states (r <= 8 l, angles to 1e-9 of the axes and of phi_TS, "
                             f"radii to 1e-9 of the TS and the BS), {sp_ev['excluded_near_boundary_or_rounding']} within "
                             "rounding of a boundary or of a root of F excluded")
    if cert["proven"]:
        out.derive(r"F(tX(s)) = (t-1)K(s,t),\ K(s_c,t)", r"b^2 l^2 (1-t)")
    return out


def _theorem5_corrected_law(surfaces, x, y, radius=None):
    """Theorem 5 with (1a)/(2a) decided by the root test ``r >= r_phi = min R_phi`` (Lemma 4), as Theorem 3 does.

    ``radius(surfaces, phi)`` gives the test radius on ``(0, phi_TS)`` (default
    :func:`verify.paper.game.surfaces.smallest_positive_root`); (1b), (1c), (2b) are as printed.
    Returns ``(rotate, straight)`` boolean arrays.
    """
    radius = smallest_positive_root if radius is None else radius
    r, ph = np.hypot(x, y), np.arctan2(x, y)
    pts, B = surfaces.phi_TS, surfaces.usable_part_angle
    wedge = (0 < ph) & (ph < pts)
    r_phi = np.full(r.shape, np.nan)
    r_phi[wedge] = radius(surfaces, ph[wedge])
    rB = surfaces.barrier_radius(ph)
    rotate = ((wedge & (r >= r_phi)) | ((pts <= ph) & (ph <= B) & (r > rB)) | ((B < ph) & (ph <= math.pi / 2) & (r >= surfaces.l)))
    straight = (wedge & (r < r_phi)) | ((pts <= ph) & (ph <= B) & (r < rB))
    return rotate, straight


def _law_against_partition(ctx: Context, law) -> dict:
    """A control law ``law(surfaces, x, y) -> (rotate, straight)`` against the geometric partition on theorem-5's grid.

    The grid and the exclusions are theorem-5's (``_dense_samples``; states the partition flags as within rounding of a
    boundary, states within rounding of a root of F, states within 1e-12 r of r_B), plus states within 1e-12 r of
    ``r_phi = min R_phi``, where the root's own rounding (about 1e-14 relative, 60 digits where roots cluster) could flip
    the root test.
    """
    S, x, y, c, r, ph = _dense_samples(ctx)
    rotate, straight = law(S, x, y)
    wedge = (0 < ph) & (ph < S.phi_TS)
    r_phi = np.full(r.shape, np.nan)
    r_phi[wedge] = smallest_positive_root(S, ph[wedge])
    ok = (~c.near_boundary & quartic_sign_is_reliable(S, r, ph) & (np.abs(r - S.barrier_radius(ph)) > 1e-12 * r)
          & ~(wedge & (np.abs(r - r_phi) <= 1e-12 * r)))
    wrong = ok & ((rotate & c.straight) | (straight & ~c.straight))
    unassigned = ok & ~rotate & ~straight
    idx = np.flatnonzero(wrong)
    return {"S": S, "x": x, "y": y, "r": r, "phi": ph, "ok": ok, "wrong": wrong, "unassigned": unassigned, "partition": c,
            "rotate": rotate, "straight": straight, "wedge": wedge,
            "examples": [{"x": float(x[i]), "y": float(y[i]), "r": float(r[i]), "phi": float(ph[i]),
                          "law": "rotate" if rotate[i] else ("straight" if straight[i] else "none"),
                          "partition": "straight" if c.straight[i] else "rotate"} for i in idx[:8]]}


def _decide_corrected_law(out: Outcome, ctx: Context, law=None) -> dict:
    """Record the method ``dense-grid-vs-partition`` of theorem-5-corrected for ``law`` (default: the corrected law)."""
    law = _theorem5_corrected_law if law is None else law
    cmp = _law_against_partition(ctx, law)
    n, nw, nu = int(cmp["ok"].sum()), int(cmp["wrong"].sum()), int(cmp["unassigned"].sum())
    out.evidence["dense_grid"] = {"samples_compared": n, "excluded_near_boundary_or_rounding": int(len(cmp["x"]) - n),
                                  "disagreements": nw, "unassigned": nu, "counterexamples": cmp["examples"],
                                  "domain": ("theorem-5's grid: quadrant I, l < r <= 8 l, phi in (0, pi/2), radii within 1e-9 "
                                             "of the TS and BS, angles within 1e-9 of the axes and of phi_TS")}
    if nw or nu:
        out.method("dense-grid-vs-partition", Status.REFUTED,
                   f"{nw} of {n} states get the wrong control and {nu} none; first: {cmp['examples'][:1]}", samples=n,
                   coverage=_grid_coverage(cmp["S"], cmp["x"], cmp["y"], cmp["ok"]))
    else:
        out.method("dense-grid-vs-partition", Status.VERIFIED,
                   f"all {n} states agree with the geometric partition (the same grid and exclusions as theorem-5, plus "
                   f"{int((cmp['wedge'] & ~cmp['ok']).sum())} wedge states excluded in all; root test r >= min R_phi on "
                   "(0, phi_TS), r_B and r >= l elsewhere as printed)", samples=n,
                   coverage=_grid_coverage(cmp["S"], cmp["x"], cmp["y"], cmp["ok"]))
    return cmp


#: min-root-vs-arb: the largest relative error of ``r_phi`` (the float path and its 60-digit re-solve, as the claim
#: calls them) against Arb. The claim leaves out states within ``1e-12 r`` of ``r_phi`` as within its rounding, so
#: ``r_phi`` must be right well inside that band: a tenth of it. Achievable: the re-solve is exact to the final rounding
#: (measured 0 ulp), and the float path, off by about ``eps cond`` (``cond`` the root's condition number for float64
#: coefficients), is measured within it wherever the re-solve does not fire
MIN_ROOT_TOL = ROOT_RTOL   # the root finder's own accuracy target (surfaces.ROOT_RTOL): one number


def arb_positive_roots(surfaces, phi_: float, prec: int = 400) -> np.ndarray:
    """The positive real roots of ``F_phi`` (Eq. (A.2)) at the float ``phi_``, by Arb (python-flint), sorted.

    The coefficients are evaluated in 120-digit mpmath at ``phi_`` exactly and every complex root is isolated by
    ``acb_poly.roots`` to ``1e-40``: an independent root finder (the toolkit's precise path is mpmath's ``polyroots``).

    Parameters
    ----------
    surfaces : SingularSurfaces
        The game's surfaces.
    phi_ : float
        The angle.
    prec : int
        Arb's working precision in bits.

    Returns
    -------
    numpy.ndarray
        The midpoints of the real positive enclosures (a root whose imaginary enclosure contains 0 is real: the
        isolating discs are disjoint and the polynomial is real); raises where Arb cannot isolate the roots.
    """
    with mpmath.workdps(120):
        cs = [mpmath.nstr(f(mpmath.mpf(float(phi_))), 110) for f in _mp_quartic(surfaces)]
    old = flint.ctx.prec
    flint.ctx.prec = prec
    try:
        roots = flint.acb_poly([flint.acb(c) for c in reversed(cs)]).roots(tol=1e-40)
        real = [float(z.real.mid()) for z in roots if z.imag.contains(0) and z.real > 0]
    finally:
        flint.ctx.prec = old
    return np.sort(np.array(real))


def min_root_vs_arb(surfaces, phis) -> dict:
    """``r_phi`` as theorem-5-corrected computes it (:func:`~verify.paper.game.surfaces.smallest_positive_root`: the
    float path, re-solved in 60 digits where its roots cluster) against Arb at the angles ``phis`` (issue 27, item 3).

    At each angle: the returned ``r_phi`` against Arb's smallest positive root (relative, :data:`MIN_ROOT_TOL`); the
    float path alone (:func:`~verify.paper.game.surfaces.quartic_positive_roots`) against it too: an angle where the
    float path is off by more than the tolerance or misses a root is ill-conditioned for it, measured independently
    of the re-solve's trigger, and the re-solve must have fired there (its count's floor).

    Returns
    -------
    dict
        ``ok`` and the evidence: the angles, the re-solves per reason, the ill-conditioned angles, the worst errors.
    """
    eps = float(np.finfo(float).eps)
    ev = {"angles": 0, "fallbacks": {"empty": 0, "few": 0, "clustered": 0, "ill-conditioned": 0}, "ill_conditioned": 0,
          "ill_without_fallback": [], "over_tolerance": [], "worst_relative_error": 0.0, "worst_phi": None,
          "worst_float_path_error_where_kept": 0.0, "max_float_cond_where_kept": 0.0, "tolerance": MIN_ROOT_TOL}
    for p in np.unique(np.asarray(phis, float)):
        ref = arb_positive_roots(surfaces, float(p))
        fb: dict = {}
        got = float(smallest_positive_root(surfaces, np.array([p]), fb)[0])
        raw = quartic_positive_roots(surfaces, float(p))
        ev["angles"] += 1
        for k, v in fb.items():
            ev["fallbacks"][k] += v
        if not len(ref):
            ev["over_tolerance"].append({"phi": float(p), "r_phi": got, "arb": "no positive root"})
            continue
        r0 = float(ref[0])
        err = abs(got - r0) / r0 if math.isfinite(got) else math.inf
        raw_err = abs(float(raw[0]) - r0) / r0 if len(raw) == len(ref) else math.inf
        if err > ev["worst_relative_error"] or ev["worst_phi"] is None:
            ev["worst_relative_error"], ev["worst_phi"] = err, float(p)
        if not err <= MIN_ROOT_TOL:
            ev["over_tolerance"].append({"phi": float(p), "r_phi": got, "arb": r0, "relative_error": err,
                                         "fallback": sorted(fb)})
        if not raw_err <= MIN_ROOT_TOL:
            ev["ill_conditioned"] += 1
            if not fb:
                ev["ill_without_fallback"].append({"phi": float(p), "float_path_error": raw_err, "returned_error": err})
        elif not fb:
            cond = root_condition(quartic_coefficients(surfaces, np.array(float(p))), r0)
            ev["worst_float_path_error_where_kept"] = max(ev["worst_float_path_error_where_kept"], raw_err)
            ev["max_float_cond_where_kept"] = max(ev["max_float_cond_where_kept"], cond)
    ev["worst_ulps"] = ev["worst_relative_error"] / eps
    ev["ok"] = bool(ev["angles"]) and not ev["over_tolerance"] and not ev["ill_without_fallback"]
    return ev


def _min_root_vs_arb_method(out: Outcome, cmp: dict) -> None:
    """Method ``min-root-vs-arb`` of theorem-5-corrected on the angles of its own wedge states."""
    ev = min_root_vs_arb(cmp["S"], cmp["phi"][cmp["wedge"]])
    out.evidence["min_root_vs_arb"] = ev
    fb = ev["fallbacks"]
    detail = (f"r_phi = min R_phi as the root test computes it (float companion matrix, re-solved in 60 digits where "
              f"clustered, few or empty) against Arb's isolated roots at all {ev['angles']} angles of the claim's wedge "
              f"states: worst relative error {ev['worst_relative_error']:.3g} ({ev['worst_ulps']:.3g} eps; tolerance "
              f"{MIN_ROOT_TOL:g}, a tenth of the 1e-12 r band the comparison leaves out); the re-solve fired at "
              f"{sum(fb.values())} angles ({fb['clustered']} clustered, {fb['few']} few, {fb['empty']} empty); it must "
              f"fire at each of the {ev['ill_conditioned']} where the float path alone is measured off Arb by more than "
              "the tolerance "
              f"(where kept it is off by at most {ev['worst_float_path_error_where_kept']:.3g}, float-coefficient condition "
              f"number up to {ev['max_float_cond_where_kept']:.3g})")
    if not ev["ok"]:
        detail += (f": {len(ev['over_tolerance'])} angles over the tolerance (first {ev['over_tolerance'][:1]}), "
                   f"{len(ev['ill_without_fallback'])} ill-conditioned angles kept without the re-solve (first "
                   f"{ev['ill_without_fallback'][:1]})")
    out.method("min-root-vs-arb", Status.VERIFIED if ev["ok"] else Status.FAILED, detail, samples=ev["angles"])


claim("theorem-5-corrected", "State-feedback controls of [17] with the root test", "Theorem 5",
      "Theorem 5 with (1a)/(2a) changed: for phi in (0, phi_TS), rotate iff r >= r_phi = min R_phi (Lemma 4, the test of "
      "Theorem 3), straight iff r < r_phi; (1b), (1c), (2b) as printed. The printed sign test stays right where stated: "
      "(1a) 'F >= 0 => rotate' on all of (0, phi_TS), (2a) 'F < 0 => straight' exactly for phi in [phi*, phi_TS), where "
      "tan phi* is the root of the discriminant of F_phi below which F_phi has three positive roots.",
      CORRECTED, depends=("lemma-10-corrected", "lemma-11", "lemma-4"), corrects="theorem-5", requires_capture=True,
      methods=("dense-grid-vs-partition", "sign-test-where-valid", "phi-star-exact", "min-root-is-TS-certificate",
               "polar-description-certificate", "min-root-vs-arb"),
      certifying=("phi-star-exact", "min-root-is-TS-certificate", "polar-description-certificate"), expected=Status.CERTIFIED,
      expected_reason=("proved at the given parameters: min R_phi = r_TS (Arb TS certificate) and the polar description "
                       "of the partition (certified) make the root test the partition wherever Theorem 5 assigns a control "
                       "((1b), (1c), (2b) are the polar description's barrier clauses); the exact root counts along "
                       "x = m y (1 positive root above phi*, 3 simple ones below) decide where the printed sign test is "
                       "right; the dense grid and the sampled sign test are cross-checks"), cost=8,
      general=True, sampled=("dense-grid-vs-partition", "sign-test-where-valid", "min-root-vs-arb"),
      expect="dense-grid-vs-partition=verified sign-test-where-valid=verified phi-star-exact=certified "
             "min-root-is-TS-certificate=certified polar-description-certificate=certified min-root-vs-arb=verified",
      samples="dense-grid-vs-partition=91866|quick=11001 sign-test-where-valid=31018|quick=4048 "
              "min-root-vs-arb=412|quick=134",
      coverage={
          "dense-grid-vs-partition": {
              "bearings": "1e-09:1.570796326",
              "bearing_arc": "1.570796325",
              "radii": "1.000000001:8",
          },
      })


@check("theorem-5-corrected")
def theorem_5_corrected(ctx: Context) -> Outcome:
    """Theorem 5 with the root test on ``(0, phi_TS)``, and exactly where the printed sign test is right."""
    out = Outcome()
    cmp = _decide_corrected_law(out, ctx)
    _min_root_vs_arb_method(out, cmp)
    # the exact wedge where F_phi has more than one positive root, hence where (2a)'s sign test can differ
    w = sign_test_wedge(ctx.params)
    out.evidence["sign_test_wedge"] = w
    star = w["phi_star"]
    S = cmp["S"]
    counts = [iv[2] for iv in w["intervals"]]
    # the stated shape: 3 positive roots on a (possibly empty) first stretch, 1 after it, nothing else
    counts_ok = (bool(counts) and set(counts) <= {1, 3} and counts == sorted(counts, reverse=True)
                 and w.get("rigorous") is True)   # exact isolation and separation from tan phi_TS
    # phi* must end the last piece with 3 roots (phi_TS when every piece has 3; none when none has): the wedge and the
    # counts are read from the same exact isolation, so they must agree exactly
    if counts_ok:
        last3 = max((i for i, n in enumerate(counts) if n == 3), default=None)
        end = None if last3 is None else w["intervals"][last3][1]
        tan_star = w.get("tan_phi_star_value")
        consistent = (star is None) if last3 is None else (
            star is not None and tan_star is not None
            and abs(float(sp.N(sp.sympify(tan_star), 30)) - float(sp.N(sp.sympify(end), 30))) <= 1e-12 * (1 + abs(float(sp.N(sp.sympify(end), 30)))))
        out.evidence["sign_test_wedge_consistent"] = {"last_piece_with_3_roots_ends_at": end, "tan_phi_star": tan_star,
                                                      "consistent": bool(consistent)}
        counts_ok = bool(consistent)
    where = ("F_phi has 3 positive roots on all of (0, phi_TS): phi* = phi_TS" if star is not None and counts[-1] == 3 else
             f"F_phi has 3 positive roots for phi in (0, phi*) and 1 for phi in (phi*, phi_TS), phi* = {star!r}"
             if star is not None else "F_phi has 1 positive root on all of (0, phi_TS): no wedge")
    out.method("phi-star-exact", Status.CERTIFIED if counts_ok else Status.FAILED,
               (f"along x = m y (m = tan phi) F(m y, y) has leading coefficient m^2 (1 + m^2) > 0 and constant term -l^2 b^2, so "
                f"its number of positive roots changes only at real roots of its discriminant in m; on (0, tan phi_TS = "
                f"{float(sp.N(sp.sympify(w['tan_phi_TS']))):.12g}) the counts (exact Sturm at a rational point of each piece) "
                f"are {[(iv[0][:12], iv[1][:12], iv[2]) for iv in w['intervals']]}: {where}"
                + (f"; tan phi* = {w['tan_phi_star_value'][:20]} = {w['tan_phi_star']}" if star is not None else "")
                + "; the discriminant's roots isolated exactly (python-flint, Sturm) and separated from tan phi_TS. "
                "Hence, with min R_phi = r_TS(phi) (min-root-is-TS-certificate): where F_phi has 1 positive root it is "
                "r_TS, so F < 0 iff r < r_TS and the printed (2a) is right; at phi* itself by continuity (F >= 0 beyond "
                "r_TS for every larger phi); where it has 3 they are simple (F(0) < 0 < F(+inf) makes the positive "
                "multiplicity odd), F < 0 between the second and the third, above the TS, so (2a) fails there; and "
                "(1a) holds everywhere, F >= 0 implying r >= r_TS")
               if counts_ok else f"root counts {w['intervals']} are not of the stated shape (3 then 1), or not rigorous: "
               "undecided")
    # where the printed sign test is right, on the same samples: (1a) everywhere on (0, phi_TS), (2a) exactly for phi >= phi*
    rot_p, str_p = theorem5_law(S, cmp["x"], cmp["y"])
    ok, c, ph, r = cmp["ok"], cmp["partition"], cmp["phi"], cmp["r"]
    wedge = cmp["wedge"]
    F = quartic_value(S, r, ph)
    bad_1a = ok & wedge & (F >= 0) & c.straight
    bad_2a = ok & wedge & (F < 0) & ~c.straight
    below = ph < (star if star is not None else -1.0)
    miss = bad_2a & ~below                            # a sign-test failure the exact wedge does not explain
    none_below = ok & wedge & below & (F < 0) & ~c.straight
    n_above = int((ok & wedge & ~below).sum())
    agree_above = int((ok & wedge & ~below & ((rot_p == cmp["rotate"]) & (str_p == cmp["straight"]))).sum())
    out.evidence["printed_sign_test"] = {"1a_failures": int(bad_1a.sum()), "2a_failures": int(bad_2a.sum()),
                                         "2a_failures_at_phi_>=_phi*": int(miss.sum()),
                                         "2a_failures_at_phi_<_phi*": int(none_below.sum()),
                                         "wedge_samples_at_phi_>=_phi*": n_above, "of_which_sign_test_equals_root_test": agree_above}
    st = Status.VERIFIED if not bad_1a.any() and not miss.any() and agree_above == n_above else Status.REFUTED
    out.method("sign-test-where-valid", st,
               f"on the same samples, phi in (0, phi_TS): (1a) F >= 0 => rotate fails at {int(bad_1a.sum())}; (2a) F < 0 => "
               f"straight fails at {int(bad_2a.sum())}, {int(miss.sum())} of them at phi >= phi*; at all {n_above} states with "
               f"phi* <= phi < phi_TS the printed sign test gives the root test's control in {agree_above}",
               samples=int((ok & wedge).sum()))   # (1a) is judged on every wedge state, (2a) on those at phi >= phi*
    cert, st, detail = ts_certificate_method(out, ctx.params, method="min-root-is-TS-certificate")
    out.method("min-root-is-TS-certificate", st, detail)
    pc = polar_description_certificate(ctx.params, root_test=False)   # r_phi = r_TS is min-root-is-TS-certificate's
    add_certificate(out.evidence, as_record(pc, "polar-description-certificate"))
    out.method("polar-description-certificate",
               Status.CERTIFIED if pc["proven"] else Status.REFUTED if pc["verdict"] == "refuted" else Status.FAILED,
               pc["detail"] + ("; with min-root-is-TS-certificate the corrected law is the partition wherever it assigns a "
                               "control (r = r_B on [phi_TS, S] and phi = 0 are left unassigned)" if pc["proven"] else ""))
    out.evidence["statement_changed"] = (
        "Theorem 5 (1a)/(2a) as printed: rotate iff F >= 0 on (0, phi_TS) (refuted: theorem-5). Corrected: rotate iff "
        "r >= r_phi = min R_phi (Lemma 4, Theorem 3's test), straight iff r < r_phi; (1b), (1c), (2b) unchanged. The sign "
        "test is kept where it is right: (1a) on all of (0, phi_TS), (2a) exactly for phi in [phi*, phi_TS)"
        + (f", phi* = {star:.9g}" if star is not None else ", which is all of (0, phi_TS) here"))
    if cert["proven"]:
        out.evidence["root_test_is_TS_test"] = "min R_phi = r_TS(phi) for every phi in [0, phi_TS] (the Arb certificate)"
    return out


# ----- key figures for the claim atlas (verify.paper.atlas) ---------------------------------------------------------------
@key_figure("theorem-5", "phi*", "deg")
def _phi_star(evidence, params):
    """The wedge angle phi* below which F_phi has extra roots (Theorem 5's sign test fails there); 0 where the search
    (:func:`~verify.paper.game.theorem5.extra_root_wedge`) ran and found no angle with extra roots: no wedge."""
    wedge = evidence.get("extra_roots")
    if wedge is None:
        return None
    return 0.0 if wedge.get("phi_star") is None else math.degrees(wedge["phi_star"])


@key_figure("lemma-7", "tan(S)/rho_d - rho_v")
def _barrier_margin(evidence, params):
    """How far the barrier is from closing (Lemma 7): positive where it stays open."""
    at = evidence.get("at_parameters") or {}
    return None if "tan_S_over_rho_d" not in at else at["tan_S_over_rho_d"] - at["rho_v"]


@key_figure("lemma-11", "r_B(phi_TS)", "l")
def _barrier_radius_at_ts(evidence, params):
    """The barrier radius where the TS ends (Eq. (A.3))."""
    at = evidence.get("at_parameters") or {}
    return None if "r_B(phi_TS)" not in at else at["r_B(phi_TS)"] / params.l

"""Section 4 checks: ``isaacs-hamiltonian``, ``adjoint``, ``usable-part``."""
from __future__ import annotations

import math

import numpy as np
import sympy as sp

from derivations import printed
from derivations.compare import compare
from derivations.hamiltonian import adjoint, isaacs
from derivations.paths import barrier, usable_part
from derivations.symbols import Ve, Vp, nu, phi as phi_sym, s, u1, u2, v1, v2
from verify.core import Context, Outcome, Status, check
from verify.core.coverage import circle_arc, span
from verify.paper.game import Partition, Region, Synthesis
from verify.paper.game.partition import Perturbation
from verify.paper.ocp import TURN_TIE_TOL, best_straight_line, general_min_time, is_turn_tie, reply_by_turn_sense
from verify.paper.claims._common import add_comparisons, facts_method, identity_method, is_zero, nonnegative_sum, tex
from verify.paper.claims._power import record_power, smallest_detected
from verify.paper.claims._spec import SEC4, claim

_C = sp.Symbol("C", positive=True)  # |cos s| off the axis

#: an OCP line bound and the synthesis' value agree to this (relative, ``(1 + V)``) at the states ocp-multipliers
#: compares at (a looser screen than partition-ocp's ``BOUND_RTOL``: the multipliers are compared to 2e-2)
VALUE_RTOL = 1e-4


claim("isaacs-hamiltonian", "Isaacs Hamiltonian, main equation and optimal controls", "Sec. 4.4, Eq. (8)",
      "The Hamiltonian of Eq. (1) with payoff = capture time, the main equation, the pursuer's "
      "bang-bang controls as signs of two switching functions, and the evader's optimal controls "
      "v1* = Ve_max, (sin v2*, cos v2*) = grad V/|grad V|.",
      SEC4, depends=("eq-1", "eq-2"), methods=("sympy-derivation", "eq-8-printed-vs-derived"),
      expected=Status.CERTIFIED,
      expect="sympy-derivation=certified eq-8-printed-vs-derived=certified")


@check("isaacs-hamiltonian")
def isaacs_hamiltonian(ctx: Context) -> Outcome:
    """Derive H, the switching functions, the bang-bang controls, Eq. (8) and the main equation."""
    out = Outcome()
    I = isaacs()
    facts = {
        "H is affine in (u1, u2): all second derivatives vanish, so min over the square is at u_i = -Vp sign(sigma_i)":
            True if all(d == 0 for d in I.second_derivatives) else None,
        "H = sigma1 u1 + sigma2 u2 + (terms free of u)": is_zero(I.H - I.sigma1 * u1 - I.sigma2 * u2 - I.rest),
        "evader term is v1 (V_x sin v2 + V_y cos v2)": is_zero(I.evader_gain - (sp.Symbol("V_x", real=True) * sp.sin(v2)
                                                                             + sp.Symbol("V_y", real=True) * sp.cos(v2))),
        "rho - (V_x sin v2 + V_y cos v2) = rho (1 - cos(v2 - v2*)) >= 0: the maximum over v2 is rho, at Eq. (8)'s v2*":
            is_zero(I.direction_identity_residual),
        "the evader term v1 rho is non-decreasing in v1 (d/dv1 = rho >= 0), so v1* = Ve_max":
            True if sp.diff(v1 * I.rho, v1).is_nonnegative else None,
    }
    facts_method(out, "sympy-derivation", facts, "Isaacs' min-max of the Hamiltonian of Eq. (1)")
    p_v1, p_sin, p_cos = printed.eq8()
    cmps = add_comparisons(out, [
        compare("v1*", p_v1, I.v1_opt, location="Eq. (8)", kind_if_different="false", detail="Eq. (8), evader speed"),
        compare("sin v2*", p_sin, I.sin_v2_opt, location="Eq. (8)", kind_if_different="false", detail="Eq. (8)"),
        compare("cos v2*", p_cos, I.cos_v2_opt, location="Eq. (8)", kind_if_different="false", detail="Eq. (8)"),
    ])
    identity_method(out, "eq-8-printed-vs-derived", cmps, "Eq. (8)")
    out.derive("H", tex(I.H))
    out.derive(r"\sigma_1 = \partial H/\partial u_1", tex(I.sigma1))
    out.derive(r"\sigma_2 = \partial H/\partial u_2", tex(I.sigma2))
    out.derive(r"u_i^* = -V_p^{\max}\,\mathrm{sign}\,\sigma_i,\quad v_1^* = V_e^{\max},\quad (\sin v_2^*, \cos v_2^*)",
               r"\left(\frac{V_x}{\rho}, \frac{V_y}{\rho}\right),\ \rho = \sqrt{V_x^2+V_y^2}")
    out.derive(r"\min_u \max_v H = 0", tex(I.main_equation) + " = 0")
    return out


claim("adjoint", "Adjoint equations", "Sec. 4.4",
      "|grad V| is constant along optimal paths and the evader's optimal motion is a straight "
      "line in the realistic space, under both pursuer controls.",
      SEC4, depends=("isaacs-hamiltonian",), methods=("sympy-derivation", "ocp-multipliers"),
      expected=Status.CERTIFIED, certifying=("sympy-derivation",),
      cost=10, sampled=("ocp-multipliers",), expect="sympy-derivation=certified ocp-multipliers=verified",
      samples="ocp-multipliers=8|quick=2")


@check("adjoint")
def adjoint_equations(ctx: Context) -> Outcome:
    """Derive the adjoint equations; prove |grad V| constant and the evader's world path straight."""
    out = Outcome()
    A = adjoint()
    straight = {u1: Vp, u2: Vp}
    rotate = {u1: Vp, u2: -Vp}
    nu_w, om_w = (u1 + u2) / 2, (u2 - u1)
    facts = {
        "d/dt |grad V|^2 = 0 along the adjoint flow (any omega)": is_zero(A.norm_rate),
        "d/dt of the evader's optimal direction in the world frame = 0 (any omega, any nu)":
            is_zero(A.world_direction_rate[0]) and is_zero(A.world_direction_rate[1]),
        "straight motion u1 = u2 = Vp has omega = 0 (the costate is constant)": True if om_w.subs(straight) == 0 else None,
        "rotation in place u1 = -u2 = Vp has nu = 0": True if nu_w.subs(rotate) == 0 else None,
    }
    facts_method(out, "sympy-derivation", facts, "adjoint equations dV/dt = -dH/dx")
    if ctx.params.barrier_closes:
        out.method("ocp-multipliers", "skipped", "the barrier closes: no synthesis to compare the costate with")
    else:
        costate_outcome(out, ctx)  # the numerical costate, shared with isaacs-hamiltonian's grad V
    out.derive(r"\dot V_x = -\partial H/\partial x", tex(A.Vx_dot))
    out.derive(r"\dot V_y = -\partial H/\partial y", tex(A.Vy_dot))
    out.derive(r"\tfrac{d}{dt}(V_x^2+V_y^2)", tex(A.norm_rate))
    out.derive(r"\tfrac{d}{dt}\,\frac{V_x e_x + V_y e_y}{|\nabla V|}", tex(sp.Matrix(A.world_direction_rate).T))
    return out


def costate_outcome(out: Outcome, ctx: Context) -> None:
    """The OCP's multipliers of the initial-state constraint against ``grad V`` of the synthesis (Regions I and II).

    ``dT*/dE0 = grad V`` holds where the evader's best committed line is its optimal play, with a unique pursuer
    reply: states where the line's bound differs from the synthesis' value (beyond partition-ocp's 1e-4 (1 + V)) or
    where the pursuer's two rotation senses tie against it (the max-min sits on a crossing, whose multiplier is one
    branch's) are excluded with the reason, and the next sampled state of the family is taken.
    """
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
                  if excluded else ""), samples=len(errs))


def usable_part_geometric(out: Outcome, ctx: Context) -> None:
    """Just outside the circle, the partition goes straight exactly on the two usable arcs (all four quadrants)."""
    P = Partition.from_params(ctx.params)
    S = P.surfaces
    SS = S.usable_part_angle
    bups = np.array([SS, -SS, math.pi - SS, SS - math.pi])
    grid = np.linspace(-math.pi, math.pi, ctx.samples(20001, 2001))
    # two rings: r = l(1 + 1e-7) over the uniform angles and r = l(1 + 1e-10) over them and dense angles on both sides
    # of each BUP. The BS is tangent to the circle at the BUP (r_B'(S) = 0), so Region I's width at angle S - d is
    # O(d^2): on each ring stay 100 sqrt(eps) away from the BUP angles (3.2e-2 and 1e-3 rad)
    near_bup = (bups[:, None, None] + np.array([-1.0, 1.0])[None, :, None] * np.geomspace(1.5e-3, 5e-2, 12)[None, None, :]).ravel()
    rings = []
    for eps, angles in ((1e-7, grid), (1e-10, np.concatenate([grid, np.angle(np.exp(1j * near_bup))]))):
        far = np.min(np.abs(np.angle(np.exp(1j * angles[:, None]) / np.exp(1j * bups[None, :]))), axis=1) > 100 * math.sqrt(eps)
        rings.append((S.l * (1 + eps), angles[far]))
    xs = np.concatenate([r * np.sin(a) for r, a in rings])
    ys = np.concatenate([r * np.cos(a) for r, a in rings])
    want = np.abs(np.concatenate([np.cos(a) for _, a in rings])) > S.rho_v

    def disagree(Q: Partition) -> np.ndarray:
        c = Q.classify(xs, ys)
        return (c.straight != want) & ~c.near_boundary & (c.region != Region.DS)
    bad = disagree(P)
    c0 = P.classify(xs, ys)
    counted = ~c0.near_boundary & (c0.region != Region.DS)   # the states disagree() can count
    judged = int(counted.sum())
    s_ = np.concatenate([a for _, a in rings])
    power = {label: smallest_detected(lambda e, k=Perturbation.DISPLACEMENTS[label]: bool(
                 (disagree(P.perturbed(**{k[0]: k[1] * e})) & ~bad).any()))
             for label in ("BS rotated inward (the usable part's bound cos S scaled up)", "BS scaled radially inward")}
    record_power(out, "geometric-partition", {
        **power, "samples": int(xs.size),
        "meaning": ("the smallest displacement of the UP's end (the BS rotated: the usable part shrinks) or of the BS "
                    "(scaled radially inward) for which a state just outside the circle changes side; the TS and y_c are "
                    "not this method's object (far from the circle). A BS rotated outward changes no state (the straight "
                    "paths from beyond S head into the disc)")})
    rb = barrier().radius
    tangent = is_zero(sp.simplify(sp.diff(rb, phi_sym).subs(phi_sym, sp.acos(Ve / Vp))))
    facts_method(out, "BS-tangent-at-BUP", {"r_B'(S) = 0: the barrier leaves the BUP tangentially to the circle": tangent},
                 "the geometry at the BUP")
    out.evidence["geometric"] = {"angles": int(len(s_)), "radii": [r for r, _ in rings],
                                 "angles_per_radius": [int(a.size) for _, a in rings], "disagreements": int(bad.sum()),
                                 "excluded_near_BUP": "angles within 100 sqrt(eps) rad of +-S, pi +- S at r = l(1 + eps)",
                                 "straight_angles_deg": "|s| < S or |s - 180| < S", "S_deg": math.degrees(S.usable_part_angle)}
    worst = max((v for v in power.values() if v is not None), default=None)
    out.method("geometric-partition", Status.VERIFIED if not bad.any() else Status.REFUTED,
               f"at r = l(1 + 1e-7) and l(1 + 1e-10) the partition goes straight exactly where |cos s| > rho_v, at "
               f"{len(s_)} angles" + (f"; {int(bad.sum())} disagree" if bad.any() else "")
               + "; power: the UP's end (cos S) or the BS displaced by "
               + (f"{worst:.1e}" if worst is not None else "-") + " (relative) or more is detected", samples=judged,
               coverage={"bearings": span(np.arctan2(xs[counted], ys[counted])),
                         "bearing_arc": circle_arc(np.arctan2(xs[counted], ys[counted]))})


claim("usable-part", "The usable part", "Sec. 4.2",
      "The usable part is the arc |s| < S = arccos(rho_v) of the terminal circle.",
      SEC4, depends=("isaacs-hamiltonian",), methods=("sympy-derivation", "S-printed-vs-derived", "BS-tangent-at-BUP", "geometric-partition"),
      certifying=("sympy-derivation", "S-printed-vs-derived"), expected=Status.CERTIFIED,
      expected_reason=("proved by SymPy: max_v min_u n.f < 0 on the terminal circle iff |cos s| > rho_v, and S = acos(rho_v) "
                       "equals the printed angle; the geometric partition on dense angles is a numerical cross-check"),
      general=True, sampled=("geometric-partition",),
      expect="sympy-derivation=certified S-printed-vs-derived=certified BS-tangent-at-BUP=certified "
             "geometric-partition=verified",
      samples="geometric-partition=39262|quick=4006",
      power={
          "geometric-partition": {
              "BS rotated inward (the usable part's bound cos S scaled up)": "0.00154|quick=0.002054",
              "BS scaled radially inward": "1e-06|quick=1.155e-06",
          },
      },
      coverage={
          "geometric-partition": {
              "bearings": "-3.141278494:3.141278494|quick=-3.138451060:3.138451060",
              "bearing_arc": "6.280986192|quick=6.276902121",
          },
      })


@check("usable-part")
def usable_part_claim(ctx: Context) -> Outcome:
    """Derive the usable part from n . f on the terminal circle and compare S with the printed angle."""
    out = Outcome()
    U = usable_part()
    expected_nf = -nu * sp.cos(s) + v1 * sp.cos(s - v2)
    facts = {
        "the rotation term of n . f vanishes on the circle (omega coefficient = 0)": is_zero(U.omega_coefficient),
        "n . f = -nu cos s + v1 cos(s - v2) on the terminal circle": is_zero(sp.expand_trig(U.normal_velocity - expected_nf)),
        "max over v1 in [0, Ve], v2 of v1 cos(s - v2) is Ve: Ve - v1 cos(s - v2) = (Ve - v1) + 2 v1 sin^2((s - v2)/2) >= 0, zero at v1 = Ve, v2 = s":
            nonnegative_sum(Ve - v1 * sp.cos(s - v2), [Ve - v1, 2 * v1 * sp.sin((s - v2) / 2) ** 2], hypotheses=[Ve - v1]),
        "min over |nu| <= Vp of -nu cos s is -Vp |cos s| (zero gap at nu = Vp sign(cos s)): with C = |cos s| > 0, "
        "cos s > 0: -nu C + Vp C = C (Vp - nu) >= 0; cos s < 0: nu C + Vp C = C (Vp + nu) >= 0":
            nonnegative_sum(-nu * _C + Vp * _C, [_C * (Vp - nu)], hypotheses=[Vp - nu])
            and nonnegative_sum(nu * _C + Vp * _C, [_C * (Vp + nu)], hypotheses=[Vp + nu]),
        "quadrant I: grad V = rho n with rho = 1/(Vp cos s - Ve) solves the main equation (rho > 0 iff cos s > rho_v)":
            is_zero(U.main_equation_q1.subs(sp.Symbol("rho", positive=True), 1 / (Vp * sp.Symbol("C_n", positive=True) - Ve))),
        "quadrant I: sigma1 = sigma2 = -rho cos s / 2 < 0 at the terminal point, so u1 = u2 = +Vp (straight, Table 1)":
            is_zero(U.terminal_controls[0] + sp.Symbol("rho", positive=True) * sp.cos(s) / 2)
            and is_zero(U.terminal_controls[1] - U.terminal_controls[0]),
        "cos is strictly decreasing on (0, pi/2), so |cos s| > rho_v iff s < acos(rho_v) there":
            True if sp.is_strictly_decreasing(sp.cos(s), sp.Interval.open(0, sp.pi / 2)) else None,
    }
    facts_method(out, "sympy-derivation", facts, "usable part {max_v min_u n.f < 0} = {|cos s| > rho_v}")
    cmps = add_comparisons(out, [compare("S", printed.usable_part_angle(), U.angle, location="Sec. 4.2",
                                         kind_if_different="false", detail="the usable-part angle")])
    identity_method(out, "S-printed-vs-derived", cmps, "S = acos(rho_v)")
    usable_part_geometric(out, ctx)
    p = ctx.params
    out.evidence["at_parameters"] = {"S_rad": p.S, "S_deg": math.degrees(p.S), "rho_v": p.rho_v,
                                     "arcs": {"front (robot drives forward)": f"|s| < {math.degrees(p.S):.4f} deg",
                                              "back (robot drives backward)": f"|s - 180 deg| < {math.degrees(p.S):.4f} deg"}}
    out.erratum(
        kind="notation", location="Sec. 4.2",
        printed="the usable part is an arc |s| < S", derived="two arcs: |s| < S and |s - pi| < S",
        printed_latex=r"\mathrm{UP} = \{|s| < S\}", derived_latex=r"\mathrm{UP} = \{|\cos s| > \rho_v\} = \{|s| < S\} \cup \{|s-\pi| < S\}",
        detail=("the DDR can also drive backwards (u1 = u2 = -Vp), so the terminal circle has a second usable arc "
                "behind the robot, the mirror image under y -> -y; the paper's single arc is the front one "
                "(quadrants I-II), and its statement holds there."),
    )
    out.derive(r"n\cdot f\big|_{r=l}", tex(U.normal_velocity))
    out.derive(r"\max_v \min_u n\cdot f", tex(U.penetration))
    out.derive(r"\rho\big|_{\mathrm{UP}}", tex(U.costate_magnitude))
    out.derive("S", tex(U.angle))
    return out

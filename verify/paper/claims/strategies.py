"""Section 4 checks: ``isaacs-hamiltonian``, ``adjoint``, ``usable-part``."""
from __future__ import annotations

import math

import sympy as sp

from derivations import printed
from derivations.compare import compare
from derivations.hamiltonian import adjoint, isaacs
from derivations.paths import usable_part
from derivations.symbols import Ve, Vp, nu, s, u1, u2, v1, v2
from verify.core import Context, Outcome, Status, check
from verify.paper.claims._common import add_comparisons, facts_method, identity_method, is_zero, nonnegative_sum, tex
from verify.paper.claims.geometry import usable_part_geometric
from verify.paper.claims.optimal_control import costate_outcome
from verify.paper.claims._spec import SEC4, claim

_C = sp.Symbol("C", positive=True)  # |cos s| off the axis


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
      cost=10, expect="sympy-derivation=certified ocp-multipliers=verified")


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


claim("usable-part", "The usable part", "Sec. 4.2",
      "The usable part is the arc |s| < S = arccos(rho_v) of the terminal circle.",
      SEC4, depends=("isaacs-hamiltonian",), methods=("sympy-derivation", "S-printed-vs-derived", "BS-tangent-at-BUP", "geometric-partition"),
      certifying=("sympy-derivation", "S-printed-vs-derived"), expected=Status.CERTIFIED,
      expected_reason=("proved by SymPy: max_v min_u n.f < 0 on the terminal circle iff |cos s| > rho_v, and S = acos(rho_v) "
                       "equals the printed angle; the geometric partition on dense angles is a numerical cross-check"),
      general=True, expect="sympy-derivation=certified S-printed-vs-derived=certified BS-tangent-at-BUP=certified "
                "geometric-partition=verified")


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

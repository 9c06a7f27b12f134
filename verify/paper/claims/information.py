"""Section 5 checks: ``eq-9`` (the rest of Section 5 needs the partition and the simulator, issues 3 and 5)."""
from __future__ import annotations

import sympy as sp

from derivations import printed
from derivations.compare import compare
from derivations.paths import barrier, transition_surface
from derivations.symbols import Ve, Vp, l, rho_d, rho_v, s
from verify.paper.figures import singular_surfaces_figure
from verify.paper.claims.geometry import characteristics_vs_eq9
from verify.core import Context, Outcome, Status, check
from verify.paper.claims._common import add_comparisons, facts_method, identity_method, is_zero, tex
from verify.paper.claims._spec import SEC5, claim

_Q1 = {s: (0.05, 1.5)}


claim("eq-9", "The transition surface", "Eqs. (9)-(10), Lemma 6",
      "The transition surface is the retro-time trajectory of Eq. (11) at the switching time of Lemma 6.",
      SEC5, depends=("lemma-6", "lemma-9"), methods=("sympy-derivation", "end-points", "characteristics"),
      certifying=("sympy-derivation", "end-points"), expected=Status.CERTIFIED,
      expected_reason=("proved by SymPy: Eqs. (9)-(10) are the retro-time path (A.1) at Lemma 6's switching time and join "
                       "the US and the barrier; numerically integrated characteristics are a cross-check"),
      general=True, expect="sympy-derivation=certified end-points=certified characteristics=verified")


@check("eq-9")
def eq_9(ctx: Context) -> Outcome:
    """Evaluate the retro-time path of Eq. (11) at Lemma 6's switching time; compare with Eqs. (9)-(10)."""
    out = Outcome()
    T, B = transition_surface(), barrier()
    px, py = printed.eq9()
    qx, qy = printed.eq10()
    rv2 = printed.rho_v_prime
    cmps = add_comparisons(out, [
        compare("x(s)", px, T.x, location="Eq. (9)", kind_if_different="false", detail="TS abscissa", domain=_Q1),
        compare("y(s)", py, T.y, location="Eq. (9)", kind_if_different="false", detail="TS ordinate", domain=_Q1),
        compare("x'(s)", qx, T.x.subs(rho_v, rv2), location="Eq. (10)", kind_if_different="false", detail="TS' abscissa", domain=_Q1),
        compare("y'(s)", qy, T.y.subs(rho_v, rv2), location="Eq. (10)", kind_if_different="false", detail="TS' ordinate", domain=_Q1),
    ])
    identity_method(out, "sympy-derivation", cmps, "Eq. (A.1) at tau = tau_s")
    S = sp.acos(rho_v)
    end = [sp.simplify(e.subs(Ve, rho_v * Vp)) for e in B.end]
    facts = {
        "the TS starts on the y-axis at y_c = l/rho_v (s = s_c), where the US ends": is_zero(T.at_s_c[0]) and is_zero(T.at_s_c[1] - l / rho_v),
        "the TS ends at the barrier's end point (s = S)": is_zero(sp.simplify(T.x.subs(s, S) - end[0]).subs(sp.Symbol("b", positive=True), rho_d * l))
            and is_zero(sp.simplify(T.y.subs(s, S) - end[1])),
    }
    facts_method(out, "end-points", facts, "the TS joins the US and the barrier")
    characteristics_vs_eq9(out, ctx)
    out.figures.append(ctx.save_figure(singular_surfaces_figure(ctx.params), "surfaces_q1",
                                            caption="Quadrant I: the usable part, the straight paths, the transition surface (Eq. (9)), the barrier, the universal surface and the zero set of (A.2)."))
    out.derive("x(s)", tex(T.x))
    out.derive("y(s)", tex(sp.simplify(T.y)))
    return out

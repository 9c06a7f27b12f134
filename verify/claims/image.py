"""Section 6 checks: ``proposition-3``, ``lemma-3`` (symbolic parts) and ``observation-6-2`` part 1."""
from __future__ import annotations

import math

import sympy as sp

from derivations import printed
from derivations.camera import k_neg, k_pos, projection, radial_map, xi_unit
from derivations.compare import compare
from derivations.paths import barrier
from derivations.quartic import eliminate_s, polar
from derivations.symbols import Ve, Vp, b, d, d_fv, l, phi, psi, r, xi, z0
from ..figures import radial_map_figure
from ..registry import Context, Outcome, check
from .partition import roots_outcome
from ._common import add_comparisons, facts_method, identity_method, is_zero, tex

_CAM = {xi: (0.05, 0.95), psi: (0.1, 1.9), z0: (-1.9, -0.3)}


def _hyperbolic_counterexample():
    """The printed hyperbolic table entry with d = 1, d_fv = 2 (xi + psi < 0) and g at r = 1, 2 (z0 = -1)."""
    xi_h, psi_h = printed.mirror_table()["hyperbolic"]
    vals = {d: 1, d_fv: 2}
    xv, pv = sp.nsimplify(xi_h.subs(vals)), sp.nsimplify(psi_h.subs(vals))
    g = printed.lemma3_g().subs({xi: xv, psi: pv, z0: -1})
    return {"mirror": "hyperbolic, d = 1, d_fv = 2 (printed table)", "xi": str(xv), "psi": str(pv),
            "xi_plus_psi": str(sp.nsimplify(xv + pv)), "g(1)": float(g.subs(r, 1)), "g(2)": float(g.subs(r, 2))}


@check("proposition-3")
def proposition_3(ctx: Context) -> Outcome:
    """Derive the projection, then the image's polar coordinates on the plane z = z0."""
    out = Outcome()
    P, R = projection(), radial_map()
    xs, ys, zs = P.sphere_point
    px, py, pz = P.point
    pr = printed.pi_omega_sec61(xs, ys, zs)
    pc = printed.projection_sec61(px, py, pz)
    cmps = add_comparisons(out, [
        compare("pi_Omega x", pr[0], P.ray_to_plane[0], location="Sec. 6.1", kind_if_different="false", detail="ray from (0,0,xi)",
                domain={zs: (-0.9, 0.0), xi: (0.05, 0.95)}),
        compare("pi_Omega y", pr[1], P.ray_to_plane[1], location="Sec. 6.1", kind_if_different="false", detail="ray from (0,0,xi)",
                domain={zs: (-0.9, 0.0), xi: (0.05, 0.95)}),
        compare("x_bar", pc[0], P.composed[0], location="Sec. 6.1", kind_if_different="false", detail="composition", domain={pz: (-1.9, -0.1), xi: (0.05, 0.95)}),
        compare("y_bar", pc[1], P.composed[1], location="Sec. 6.1", kind_if_different="false", detail="composition", domain={pz: (-1.9, -0.1), xi: (0.05, 0.95)}),
        compare("r_bar (xi + psi > 0)", printed.prop3_rbar().subs({xi: xi_unit, psi: k_pos - xi_unit}), R.rbar_from_norm,
                location="Proposition 3", kind_if_different="false", detail="image radius"),
    ])
    identity_method(out, "sympy-derivation", cmps, "projection and image radius (xi >= 0, z0 < 0, xi + psi > 0)")
    lam = P.scale.subs(xi, xi_unit)
    facts = {
        "(x_bar, y_bar) = lambda (x, y) with lambda = (xi+psi)/(xi sqrt(r^2+z0^2) - z0) > 0, so phi_bar = phi":
            True if lam.is_positive else None,
        "with xi + psi < 0 the same lambda is negative: the image is reflected, phi_bar = phi + pi and (r_bar as printed) < 0":
            True if lam.subs(k_pos, k_neg).is_negative else None,
    }
    facts_method(out, "polar-angle", facts, "phi_bar = phi")
    add_comparisons(out, [compare("y_bar in the proof", printed.prop3_proof_ybar(), P.on_plane[1], location="proof of Proposition 3",
                                  kind_if_different="typo", detail="the radicand swallows -z0: sqrt(x^2+y^2+z0^2-z0) for sqrt(x^2+y^2+z0^2) - z0",
                                  domain=_CAM)], key="misprints")
    cx = _hyperbolic_counterexample()
    out.evidence["hypothesis_counterexample"] = cx
    out.errata.append({
        "kind": "hypothesis", "location": "proof of Proposition 3; table of Sec. 6.1",
        "printed": "xi in [0,1] and psi >= 0, so |xi + psi| = xi + psi", "derived": "needs only xi + psi > 0; the printed table violates psi >= 0",
        "printed_latex": r"\psi \ge 0", "derived_latex": r"\xi + \psi > 0",
        "detail": ("the printed table gives psi = 2 d_fv - 1 < 0 (parabolic, d_fv < 1/2) and psi = d(1 - 2 d_fv)/sqrt(d^2 + 4 d_fv^2) < 0 "
                   "(hyperbolic, d_fv > 1/2), so the proof's hypothesis does not follow from it. The formula holds exactly when "
                   f"xi + psi > 0; for the hyperbolic entry with d_fv > 1 it fails (example: {cx['mirror']}, xi + psi = {cx['xi_plus_psi']}: "
                   "the image is the reflection of the point through the centre). Whether the table itself is right is the mirror-table claim."),
    })
    out.errata.append({
        "kind": "notation", "location": "Sec. 6.3 (polar coordinates), proof of Proposition 3",
        "printed": "phi = tan^{-1}(x/y); tan(phi_bar) = tan(phi) hence phi_bar = phi", "derived": "phi = atan2(x, y); phi_bar = phi because (x_bar, y_bar) = lambda (x, y), lambda > 0",
        "printed_latex": r"\phi = \tan^{-1}(x/y)", "derived_latex": r"\phi = \operatorname{atan2}(x, y)",
        "detail": "equal tangents leave phi_bar = phi + pi open; the angle must be the four-quadrant one and the proof needs the sign of lambda.",
    })
    out.derive(r"\pi_{\Omega_\psi}(x_s,y_s,z_s)", tex(sp.Matrix(P.ray_to_plane).T))
    out.derive(r"(\bar x, \bar y)\big|_{z=z_0}", tex(sp.Matrix(P.on_plane).T))
    out.derive(r"\bar r\ (k = \xi+\psi > 0)", tex(R.rbar_from_norm))
    return out


@check("lemma-3")
def lemma_3(ctx: Context) -> Outcome:
    """Differentiate g, factor the derivative and find the exact condition for g' > 0."""
    out = Outcome()
    R = radial_map()
    cmps = add_comparisons(out, [
        compare("g'(r)", printed.lemma3_dg().subs(xi, xi_unit), R.dg, location="proof of Lemma 3", kind_if_different="false",
                detail="the derivative of g"),
        compare("final condition", printed.lemma3_final_condition().subs(xi, xi_unit), R.core, location="proof of Lemma 3",
                kind_if_different="false", detail="the last inequality of the proof"),
    ])
    identity_method(out, "sympy-derivation", cmps, "the derivative of g and the proof's final expression")
    facts = {
        "g'(r) = (xi+psi)(xi z0^2 - z0 sqrt(r^2+z0^2)) / (sqrt(r^2+z0^2)(xi sqrt(r^2+z0^2) - z0)^2)": is_zero(R.dg_factored_residual),
        "xi z0^2 - z0 sqrt(r^2+z0^2) > 0 for xi >= 0, z0 < 0, r >= 0": True if R.core_positive else None,
        "xi sqrt(r^2+z0^2) - z0 > 0 for xi >= 0, z0 < 0": True if R.denominator_positive else None,
        "hence sign(g') = sign(xi + psi): g is strictly increasing on r >= 0 iff xi + psi > 0 (constant 0 if xi + psi = 0, decreasing if < 0)":
            True if R.core_positive and R.denominator_positive else None,
    }
    facts_method(out, "exact-condition", facts, "the exact domain of Lemma 3")
    out.evidence["exact_domain"] = "xi >= 0 (in particular xi in [0, 1]), z0 < 0, r >= 0: g' > 0 everywhere iff xi + psi > 0"
    cx = _hyperbolic_counterexample()
    out.evidence["counterexample_outside_domain"] = cx
    out.errata.append({
        "kind": "hypothesis", "location": "proof of Lemma 3",
        "printed": "dg/dr > 0 iff xi sqrt(r^2+z0^2) - z0 - r^2 xi (r^2+z0^2)^{-1/2} > 0", "derived": "dg/dr > 0 iff (xi + psi)(...) > 0",
        "printed_latex": r"g'(r) > 0 \iff \xi\sqrt{r^2+z_0^2} - z_0 - r^2\xi(r^2+z_0^2)^{-1/2} > 0",
        "derived_latex": r"\operatorname{sign} g'(r) = \operatorname{sign}(\xi+\psi)",
        "detail": ("the proof drops the factor (xi + psi); the lemma holds iff xi + psi > 0. With the printed hyperbolic table entry "
                   f"d = 1, d_fv = 2 (xi + psi = {cx['xi_plus_psi']}), g(1) = {cx['g(1)']:.6f} > g(2) = {cx['g(2)']:.6f} at z0 = -1."),
    })
    add_comparisons(out, [compare("g in Theorem 3", printed.theorem3_g(), printed.lemma3_g(), location="Theorem 3 (last line)",
                                  kind_if_different="typo", claim="theorem-3", domain=_CAM,
                                  detail="Theorem 3 restates 'the function in Lemma 3' with the radicand swallowing -z0: "
                                         "sqrt(r^2 + z0^2 - z0) for sqrt(r^2 + z0^2) - z0")], key="misprints")
    out.figures.append(radial_map_figure(ctx.figure_dir))
    out.derive("g(r)", tex(R.g))
    out.derive("g'(r)", tex(R.dg_factored))
    return out


@check("observation-6-2")
def observation_6_2(ctx: Context) -> Outcome:
    """Part 1: F_phi(r) = (A.2) is a polynomial of degree four in r for phi in (0, phi_TS)."""
    out = Outcome()
    F = polar(eliminate_s().generator)
    poly = sp.Poly(sp.expand(F), r)
    lead = sp.simplify(poly.LC())
    p = ctx.params
    end = [float(e.subs({Ve: p.Ve_max, Vp: p.Vp_max, l: p.l, b: p.b})) for e in barrier().end]
    phi_ts = math.atan2(end[0], end[1])  # the TS/BS junction (x(S), y(S))
    facts = {
        "F_phi is a polynomial in r of degree 4": True if poly.degree() == 4 else False,
        "its leading coefficient is sin^2 phi": is_zero(lead - sp.sin(phi) ** 2),
        f"sin^2 phi > 0 on (0, phi_TS): 0 < phi_TS = {math.degrees(phi_ts):.6g} deg < 90 deg at these parameters":
            True if 0 < phi_ts < math.pi / 2 else False,
    }
    facts_method(out, "sympy-degree", facts, "part (1): degree four")
    roots_outcome(out, ctx, lemma4=False)
    out.evidence["phi_TS_deg"] = math.degrees(phi_ts)
    out.evidence["coefficients"] = [str(sp.factor(sp.trigsimp(c))) for c in poly.all_coeffs()]
    out.derive(r"F_\phi(r)", tex(sum(sp.factor(sp.trigsimp(c)) * r**k for k, c in zip(range(4, -1, -1), poly.all_coeffs()))))
    return out


@check("lemma-4")
def lemma_4(ctx: Context) -> Outcome:
    """``r_phi = min R_phi`` lies on the TS, for dense ``phi`` in ``(0, phi_TS)``."""
    out = Outcome()
    roots_outcome(out, ctx, lemma4=True)
    from ..figures import fig10_roots_figure
    out.figures.append(fig10_roots_figure(ctx.params, ctx.figure_dir))
    return out

"""Section 6 checks: ``proposition-3``, ``lemma-3`` (symbolic parts) and ``observation-6-2`` part 1."""
from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import sympy as sp

from derivations import printed
from derivations.camera import k_neg, k_pos, projection, radial_map, xi_unit
from derivations.compare import compare
from derivations.paths import barrier
from derivations.quartic import eliminate_s, polar
from derivations.symbols import Ve, Vp, b, d, d_fv, l, phi, psi, r, rho_d, rho_v, xi, z0
from verify.paper.certify.exact import exact_substitution
from verify.paper.certify import R_RANGE, lemma3_certificate, observation_6_2_certificate, observation_6_2_sos
from verify.paper.certify.lemma10 import sign_test_wedge, ts_segment_box_certificate
from verify.paper.certify.paper import observation_6_2_box_certificate
from verify.paper.certify.partition import BOX_WIDTH, parameter_box
from verify.paper.certify.ts_method import ts_certificate_method
from verify.paper.figures import fig10_roots_figure, radial_map_figure
from verify.paper.game import Partition
from verify.paper.game.surfaces import quartic_coefficients, quartic_positive_roots
from verify.paper.game.theorem5 import curve_parameter
from verify.paper.image.mirrors import HyperbolicMirror, ParabolicMirror
from verify.paper.image.projection import UnifiedCamera
from verify.prover.record import add_certificate, certificate_record
from verify.core import Context, Outcome, Status, check, key_figure
from verify.paper.claims._common import add_comparisons, facts_method, identity_method, is_zero, tex
from verify.paper.claims._spec import SEC6, claim

_CAM = {xi: (0.05, 0.95), psi: (0.1, 1.9), z0: (-1.9, -0.3)}


def _hyperbolic_counterexample():
    """The printed hyperbolic table entry with d = 1, d_fv = 2 (xi + psi < 0) and g at r = 1, 2 (z0 = -1)."""
    xi_h, psi_h = printed.mirror_table()["hyperbolic"]
    vals = {d: 1, d_fv: 2}
    xv, pv = sp.nsimplify(xi_h.subs(vals)), sp.nsimplify(psi_h.subs(vals))
    g = printed.lemma3_g().subs({xi: xv, psi: pv, z0: -1})
    return {"mirror": "hyperbolic, d = 1, d_fv = 2 (printed table)", "xi": str(xv), "psi": str(pv),
            "xi_plus_psi": str(sp.nsimplify(xv + pv)), "g(1)": float(g.subs(r, 1)), "g(2)": float(g.subs(r, 2))}


claim("proposition-3", "Polar coordinates of a projected point", "Proposition 3",
      "r_bar = r(xi+psi)/(xi sqrt(r^2+z0^2) - z0), phi_bar = phi.",
      SEC6, depends=("observation-6-1",), methods=("sympy-derivation", "polar-angle", "ray-traced-mirrors"),
      expected=Status.CERTIFIED, certifying=("sympy-derivation", "polar-angle"),
      sampled=("ray-traced-mirrors",), expect="sympy-derivation=certified polar-angle=certified ray-traced-mirrors=verified",
      samples="ray-traced-mirrors=36000|quick=4800")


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

    def _ray_traced_method(out: Outcome, ctx: Context) -> None:
        """Numerical method of Proposition 3: the formula r_bar = g(r), phi_bar = phi against ray-traced mirrors (one fitted scale each)."""

        rng = np.random.default_rng(ctx.seed)
        n = ctx.samples(3000, 400)
        cases, worst_r, worst_phi = [], 0.0, 0.0
        setups = [(ParabolicMirror(f), lambda a, f=f: UnifiedCamera.parabolic(f, 0.3, a), 0.3, f"parabolic d_fv={f}") for f in (0.05, 0.25)]
        setups += [(HyperbolicMirror.from_table(dd, pp), lambda a, dd=dd, pp=pp: UnifiedCamera.hyperbolic(pp, dd, a), dd, f"hyperbolic d={dd} d_fv={pp}")
                   for dd, pp in ((0.3, 0.1), (1.0, 0.25))]
        for mirror, make, _dd, label in setups:
            for a in (0.2, 0.5, 1.5):
                cam = make(a)
                rr = np.concatenate([np.geomspace(1e-3, 20.0, n // 2), rng.uniform(0, 20.0, n - n // 2)])
                ph = rng.uniform(-math.pi, math.pi, rr.size)
                P = np.column_stack([rr * np.sin(ph), rr * np.cos(ph), np.full(rr.size, cam.z0)])
                tr = mirror.trace(P)
                ok = tr.ok
                rt, pt = np.hypot(tr.image[ok, 0], tr.image[ok, 1]), np.arctan2(tr.image[ok, 0], tr.image[ok, 1])
                g = cam.g(rr[ok])
                s = float(g @ rt / (g @ g))
                rel = float(np.linalg.norm(rt - s * g) / np.linalg.norm(rt))
                dphi = float(np.max(np.abs(np.angle(np.exp(1j * (pt - ph[ok]))))))
                worst_r, worst_phi = max(worst_r, rel), max(worst_phi, dphi)
                cases.append({"mirror": label, "a": a, "z0": cam.z0, "traced": int(ok.sum()), "of": int(rr.size), "scale": s,
                              "rel_residual": rel, "max_phi_error": dphi})
        good = worst_r < 1e-9 and worst_phi < 1e-9 and all(c["traced"] == c["of"] for c in cases)
        out.evidence["ray_traced"] = cases
        out.method("ray-traced-mirrors", Status.VERIFIED if good else Status.FAILED,
                   f"{len(cases)} ray-traced cameras (parabolic + orthographic, hyperbolic + pinhole at the second focus; the table's (xi, psi) "
                   f"with d_fv read as p for the hyperbola, see mirror-table), {n} states each on z = z0: r_bar = g(r) up to one fitted scale "
                   f"(worst relative residual {worst_r:.1e}), max |phi_bar - phi| = {worst_phi:.1e}",
                   samples=sum(c["traced"] for c in cases))

    _ray_traced_method(out, ctx)
    add_comparisons(out, [compare("y_bar in the proof", printed.prop3_proof_ybar(), P.on_plane[1], location="proof of Proposition 3",
                                  kind_if_different="typo", detail="the radicand swallows -z0: sqrt(x^2+y^2+z0^2-z0) for sqrt(x^2+y^2+z0^2) - z0",
                                  domain=_CAM)], key="misprints")
    cx = _hyperbolic_counterexample()
    out.evidence["hypothesis_counterexample"] = cx
    out.erratum(
        kind="hypothesis", location="proof of Proposition 3; table of Sec. 6.1",
        printed="xi in [0,1] and psi >= 0, so |xi + psi| = xi + psi", derived="needs only xi + psi > 0; the printed table violates psi >= 0",
        printed_latex=r"\psi \ge 0", derived_latex=r"\xi + \psi > 0",
        detail=("the printed table gives psi = 2 d_fv - 1 < 0 (parabolic, d_fv < 1/2) and psi = d(1 - 2 d_fv)/sqrt(d^2 + 4 d_fv^2) < 0 "
                "(hyperbolic, d_fv > 1/2), so the proof's hypothesis does not follow from it. The formula holds exactly when "
                f"xi + psi > 0; for the hyperbolic entry with d_fv > 1 it fails (example: {cx['mirror']}, xi + psi = {cx['xi_plus_psi']}: "
                "the image is the reflection of the point through the centre). Whether the table itself is right is the mirror-table claim."),
    )
    out.erratum(
        kind="notation", location="Sec. 6.3 (polar coordinates), proof of Proposition 3",
        printed="phi = tan^{-1}(x/y); tan(phi_bar) = tan(phi) hence phi_bar = phi", derived="phi = atan2(x, y); phi_bar = phi because (x_bar, y_bar) = lambda (x, y), lambda > 0",
        printed_latex=r"\phi = \tan^{-1}(x/y)", derived_latex=r"\phi = \operatorname{atan2}(x, y)",
        detail="equal tangents leave phi_bar = phi + pi open; the angle must be the four-quadrant one and the proof needs the sign of lambda.",
    )
    out.derive(r"\pi_{\Omega_\psi}(x_s,y_s,z_s)", tex(sp.Matrix(P.ray_to_plane).T))
    out.derive(r"(\bar x, \bar y)\big|_{z=z_0}", tex(sp.Matrix(P.on_plane).T))
    out.derive(r"\bar r\ (k = \xi+\psi > 0)", tex(R.rbar_from_norm))
    return out


claim("lemma-3", "g is strictly increasing", "Lemma 3",
      "g(r) = r(xi+psi)/(xi sqrt(r^2+z0^2) - z0) is strictly increasing on r >= 0.",
      SEC6, depends=("proposition-3",), methods=("sympy-derivation", "exact-condition", "arb-branch-and-bound"),
      expected=Status.CERTIFIED, expected_reason=("exactly (SymPy): sign g' = sign(xi + psi) for xi >= 0, z0 < 0, r >= 0, so the lemma needs xi + psi > 0; "
                                   "Arb: dg/dr > 0 on r in [0, 10] over boxes containing the printed table's (xi, psi, z0) for "
                                   "realistic mirrors (d_fv in [0.005, 0.1] m, d in [0.01, 0.5] m, a in [0.1, 2] m)"),
      cost=11, expect="sympy-derivation=certified exact-condition=certified arb-branch-and-bound=certified")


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
    out.erratum(
        kind="hypothesis", location="proof of Lemma 3",
        printed="dg/dr > 0 iff xi sqrt(r^2+z0^2) - z0 - r^2 xi (r^2+z0^2)^{-1/2} > 0", derived="dg/dr > 0 iff (xi + psi)(...) > 0",
        printed_latex=r"g'(r) > 0 \iff \xi\sqrt{r^2+z_0^2} - z_0 - r^2\xi(r^2+z_0^2)^{-1/2} > 0",
        derived_latex=r"\operatorname{sign} g'(r) = \operatorname{sign}(\xi+\psi)",
        detail=("the proof drops the factor (xi + psi); the lemma holds iff xi + psi > 0. With the printed hyperbolic table entry "
                f"d = 1, d_fv = 2 (xi + psi = {cx['xi_plus_psi']}), g(1) = {cx['g(1)']:.6f} > g(2) = {cx['g(2)']:.6f} at z0 = -1."),
    )
    add_comparisons(out, [compare("g in Theorem 3", printed.theorem3_g(), printed.lemma3_g(), location="Theorem 3 (last line)",
                                  kind_if_different="typo", claim="theorem-3", domain=_CAM,
                                  detail="Theorem 3 restates 'the function in Lemma 3' with the radicand swallowing -z0: "
                                         "sqrt(r^2 + z0^2 - z0) for sqrt(r^2 + z0^2) - z0")], key="misprints")
    full_r = ctx.pick(("0", "4"), quick=("0", "1"), thorough=R_RANGE)   # route 1 always covers R_RANGE
    lc = lemma3_certificate(R_RANGE, full_r_range=full_r)
    out.evidence["arb_certificate"] = lc
    dom = lc["domain"]
    fmt = lambda bx: ", ".join(f"{k} in [{a}, {b_}]" for k, (a, b_) in bx.items())  # noqa: E731
    full_boxes = {fam: (c["boxes"], c["seconds"]) for fam, c in lc["full"].items()}
    st = Status.CERTIFIED if lc["proven"] else (Status.REFUTED if lc["refuted"] else Status.FAILED)
    out.method("arb-branch-and-bound", st,
               f"dg/dr > 0 {'proven' if lc['proven'] else 'NOT proven'} by Arb ball arithmetic for r in [{lc['r'][0]}, {lc['r'][1]}] on the "
               f"parabolic box ({fmt(dom['parabolic'])}) and the hyperbolic box ({fmt(dom['hyperbolic'])}); the boxes contain the printed "
               f"table's (xi, psi, z0 = -(a+d)) for d_fv in [1/200, 1/10] m, d in [1/100, 1/2] m, a in [1/10, 2] m (containment proven by "
               f"Arb: {'yes' if dom['proven'] else 'NO'}); xi + psi >= 1/100 on both. Route 1: the exact SymPy factorization "
               f"dg/dr = (xi+psi) core/(q den^2) and each factor > 0 on the boxes. Route 2: the full unsimplified derivative by "
               f"branch-and-bound with monotonicity and the mean-value form, for r in [{lc['r_full'][0]}, {lc['r_full'][1]}]"
               f"{'' if lc['r_full'] == lc['r'] else ' (shorter r range outside a thorough run; route 1 covers the whole range rigorously)'}: "
               + ", ".join(f"{fam} {n} boxes in {t:.1f} s" for fam, (n, t) in full_boxes.items())
               + f"; {lc['boxes']} boxes, {lc['seconds']:.1f} s in all. Outside xi + psi > 0 the lemma is false (exact-condition).")
    _lemma3_records(out, lc, R)
    out.figures.append(ctx.save_figure(radial_map_figure(), "radial_map",
                                            caption="Lemma 3: the radial map g(r) for several (xi, psi) at z0 = -1; it increases exactly when xi + psi > 0."))
    out.derive("g(r)", tex(R.g))
    out.derive("g'(r)", tex(R.dg_factored))
    return out


def _lemma3_records(out: Outcome, lc: dict, R) -> None:
    """The certificate records of lemma-3: one ``point`` record per mirror box, one ``parameter-box`` for the game parameters.

    ``g`` and ``dg/dr`` are functions of ``(r, xi, psi, z0)`` only (their free symbols, checked here): no game
    parameter enters, so each mirror-box certificate holds for every ``(rho_v, rho_d)``.
    """
    verdict = "proven" if lc["proven"] else ("refuted" if lc["refuted"] else "undecided")
    dom = lc["domain"]
    for fam in ("parabolic", "hyperbolic"):
        fac = lc["factor"].get(fam, {})
        full = lc["full"].get(fam)
        fam_ok = all(c["verdict"] is True for c in fac.values()) and (full is None or full["verdict"] is True)
        fam_bad = any(c["verdict"] is False for c in fac.values()) or (full is not None and full["verdict"] is False)
        add_certificate(out.evidence, certificate_record(
            "arb-branch-and-bound", "point",
            f"dg/dr > 0 on the {fam} mirror box (route 1: each factor of the exact factorization > 0"
            + (f"; route 2: the full derivative for r in [{lc['r_full'][0]}, {lc['r_full'][1]}]" if full else "") + ")",
            {"r": list(lc["r"]), **{k: list(v) for k, v in dom[fam].items()}},
            "proven" if fam_ok and dom["proven"] and lc["factorization_exact"] else ("refuted" if fam_bad else "undecided"),
            boxes=sum(c["boxes"] for c in fac.values()) + (full["boxes"] if full else 0),
            seconds=sum(c["seconds"] for c in fac.values()) + (full["seconds"] if full else 0.0),
            proof=(fac, full), mirror_ranges_m=dom["ranges_m"]))
    free = sorted(map(str, (R.g.free_symbols | R.dg.free_symbols)))
    no_game = not ((R.g.free_symbols | R.dg.free_symbols) & {l, b, Vp, Ve, rho_v, rho_d})
    fmt = lambda bx: ", ".join(f"{k} in [{a}, {b_}]" for k, (a, b_) in bx.items())  # noqa: E731
    add_certificate(out.evidence, certificate_record(
        "arb-branch-and-bound", "parameter-box",
        f"dg/dr > 0 on both mirror boxes for every game parameter: g and dg/dr involve only {', '.join(free)} "
        "(their free symbols), no game parameter, so the mirror-box certificates hold for any (rho_v, rho_d)",
        {"mirror box": f"parabolic: {fmt(dom['parabolic'])}; hyperbolic: {fmt(dom['hyperbolic'])}; r in [{lc['r'][0]}, {lc['r'][1]}]",
         "rho_v": "any", "rho_d": "any"},
        verdict if no_game else "undecided", boxes=lc["boxes"], seconds=lc["seconds"],
        proof=(lc["factor"], lc["full"]), free_symbols_of_g=free))


claim("observation-6-2", "The roots of F_phi", "Observation 6.2",
      "F_phi has degree four; R_phi is non-empty, has at most four elements, exactly one on the TS, all exceed l.",
      SEC6, depends=("lemma-10", "eq-9"),
      methods=("sympy-degree", "2a-nonempty", "2b-at-most-four", "2c-exactly-one-on-TS", "2d-all-above-l-sampled",
               "2d-arb-certificate", "2d-sos-certificate", "2a-2c-ts-certificate", "2a-2b-root-counts",
               "2d-parameter-box", "fast-vs-precise-roots"),
      certifying=("sympy-degree", "2a-2c-ts-certificate", "2a-2b-root-counts", "2d-arb-certificate"), expected=Status.CERTIFIED,
      expected_reason=("certified at the given parameters: (1) degree four exactly; (2a), (2c) from the Arb TS certificate "
                       "(F vanishes on Eq. (9), each ray of [0, phi_TS] meets the TS once); (2a), (2b) from exact root "
                       "counts along x = m y (the discriminant's roots isolated exactly, Sturm counts on each piece, at "
                       "least one and at most four positive roots at every m); (2d) by Arb branch-and-bound and exact SOS; "
                       "(2d) also over a box of (rho_v, rho_d); the dense-phi samples are cross-checks"),
      requires_capture=True,
      # 2b-at-most-four is not sampled: it rests on the degree (part 1); the sampled angles only look for a fifth root
      general=True, sampled=("2a-nonempty", "2c-exactly-one-on-TS", "2d-all-above-l-sampled", "fast-vs-precise-roots"),
      expect="sympy-degree=certified 2a-nonempty=verified 2b-at-most-four=certified "
             "2c-exactly-one-on-TS=verified 2d-all-above-l-sampled=verified 2d-arb-certificate=certified "
             "2d-sos-certificate=certified 2a-2c-ts-certificate=certified 2a-2b-root-counts=certified "
             "2d-parameter-box=certified fast-vs-precise-roots=verified",
      samples="2a-nonempty=8032|quick=1232 2c-exactly-one-on-TS=8032|quick=1232 2d-all-above-l-sampled=8032|quick=1232 "
              "fast-vs-precise-roots=128|quick=47")


@check("observation-6-2")
def observation_6_2(ctx: Context) -> Outcome:
    """Part 1: F_phi(r) = (A.2) is a polynomial of degree four in r for phi in (0, phi_TS)."""
    out = Outcome()
    F = polar(eliminate_s().generator)
    poly = sp.Poly(sp.expand(F), r)
    lead = sp.simplify(poly.LC())
    p = ctx.params
    num = exact_substitution(p)
    end_exact = [sp.sympify(e).subs(num) for e in barrier().end]      # the TS/BS junction (x(S), y(S)), exactly
    end = [float(e) for e in end_exact]
    phi_ts = math.atan2(end[0], end[1])
    # 0 < phi_TS < pi/2 iff the junction is in the open first quadrant: decided by the exact algebraic signs
    quadrant = all(e.is_positive for e in end_exact) or (False if any(e.is_nonpositive for e in end_exact) else None)
    facts = {
        "F_phi is a polynomial in r of degree 4": True if poly.degree() == 4 else False,
        "its leading coefficient is sin^2 phi": is_zero(lead - sp.sin(phi) ** 2),
        f"sin^2 phi > 0 on (0, phi_TS): x(S) > 0 and y(S) > 0 exactly, so 0 < phi_TS = {math.degrees(phi_ts):.6g} deg < 90 deg":
            quadrant,
    }
    facts_method(out, "sympy-degree", facts, "part (1): degree four")
    roots_outcome(out, ctx, lemma4=False)
    oc = observation_6_2_certificate(p)
    out.evidence["arb_certificate_2d"] = oc
    oce = oc.get("certificate", {})
    st = Status.CERTIFIED if oc["proven"] else (Status.REFUTED if oce.get("verdict") is False else Status.FAILED)
    if "certificate" in oc:
        add_certificate(out.evidence, arb_2d_record(oc))
    out.method("2d-arb-certificate", st,
               (f"F(r, phi) < 0 proven by Arb branch-and-bound on the closed box phi in [0, {oc['phi_hi']}] (a dyadic bound above "
                f"phi_TS in {oc['phi_TS']}), r in [0, l = {oc['params_exact']['l']}], with the parameters exactly "
                f"(l, b, Vp, Ve) = ({oc['params_exact']['l']}, {oc['params_exact']['b']}, {oc['params_exact']['V_p']}, "
                f"{oc['params_exact']['V_e']}): F <= -{oce['min_lower_bound']:.3g} there ({oce['boxes']} boxes, {oce['seconds']:.3f} s). "
                "So for every phi in [0, phi_TS] (both ends included) F_phi has no root in [0, l]: every positive root exceeds l. "
                "The endpoints need no separate argument: F(0, phi) = -l^2 b^2 and F(r, 0) = -b^2 (l - rho_v r)^2 < 0 for r <= l.")
               if "certificate" in oc else f"not attempted: {oc.get('reason')}")
    so = observation_6_2_sos(p)
    out.evidence["sos_certificate_2d"] = so
    # an optional second route: without a certificate at this degree it is inconclusive, not a failure of the claim
    # when the Arb route has proven part 2d
    out.method("2d-sos-certificate", Status.CERTIFIED if so["proven"] else (Status.SKIPPED if oc["proven"] else Status.FAILED),
               (f"Putinar SOS certificate -F = s0 + sum s_i g_i on the closed sector {so['sector']} (phi in [0, phi_TS], "
                f"tan phi_TS = {so['tan_phi_TS']}, r <= l), found by cvxpy + Clarabel, rounded to rationals and validated exactly: "
                f"identity residual {so['identity_residual']}, every Gram matrix positive definite by exact LDL^T "
                f"(s0's smallest pivot {float(Fraction(so['gram_s0_min_pivot'])):.3g}); Cartesian F identical to (A.2) in polar form "
                f"({so['cartesian_form_equals_A2']}); {so['seconds']:.2f} s")
               if so["proven"] else f"no exactly validated SOS certificate: {so.get('reason', so.get('statement'))}")
    _observation_6_2_certified_parts(out, ctx)
    out.evidence["phi_TS_deg"] = math.degrees(phi_ts)
    out.evidence["coefficients"] = [str(sp.factor(sp.trigsimp(c))) for c in poly.all_coeffs()]
    out.derive(r"F_\phi(r)", tex(sum(sp.factor(sp.trigsimp(c)) * r**k for k, c in zip(range(4, -1, -1), poly.all_coeffs()))))
    return out


def _parameter_box(ctx: Context) -> tuple[tuple, tuple]:
    """The ``(rho_v, rho_d)`` box around the run's parameters, exactly (one home: ``verify.paper.certify.partition``)."""
    return parameter_box(ctx.params, ctx.pick(BOX_WIDTH["default"], quick=BOX_WIDTH["quick"], thorough=BOX_WIDTH["thorough"]))


def _box_method(out: Outcome, name: str, cert: dict):
    """Record a parameter-box certificate's record; return ``(status, detail)`` of its method (certified, or skipped
    "not proven over the box: ...") for the caller to report under the literal ``name``."""
    verdict = "proven" if cert["proven"] else ("refuted" if cert.get("refuted") else "undecided")
    box = cert.get("box") or {}
    add_certificate(out.evidence, certificate_record(name, "parameter-box", cert.get("statement") or "not set up", box, verdict,
                                                     boxes=cert.get("boxes", 0), seconds=cert.get("seconds", 0.0),
                                                     witness=cert.get("witness"), reason=cert.get("reason", ""),
                                                     proof=cert, needs=cert.get("needs"), covers=cert.get("covers")))
    where = ", ".join(f"{k} in [{v[0]}, {v[1]}]" if isinstance(v, list) else f"{k}: {v}" for k, v in box.items())
    cost = f"{cert.get('boxes', 0)} boxes, {cert.get('seconds', 0.0):.2f} s"
    if cert["proven"]:
        return (Status.CERTIFIED, f"proven by Arb over the box {where}: {cert['statement']}; exact identities "
                f"(scaling with l, only rho_v = Ve/Vp enters): {', '.join(cert.get('identities', {}))} ({cost})")
    return (Status.SKIPPED, f"not proven over the box: {cert.get('reason')} (box {where or 'none'}; {cost}); "
            + ("a rigorous counterexample at other parameters: a finding about them, " if cert.get("refuted") else "")
            + "it does not decide the claim at the run's parameters")


def arb_2d_record(oc: dict) -> dict:
    """The certificate record of Observation 6.2 (2d)'s Arb certificate
    (:func:`~verify.paper.certify.paper.observation_6_2_certificate`), with the domain its statement needs."""
    oce = oc["certificate"]
    return certificate_record(
        "2d-arb-certificate", "point", oc["statement"], oce.get("domain") or {},
        "proven" if oc["proven"] else ("refuted" if oce.get("verdict") is False else "undecided"),
        boxes=oce.get("boxes", 0), seconds=oce.get("seconds", 0.0), witness=oce.get("witness"),
        proof=oc, needs=oc.get("needs"), covers=oc.get("covers"), phi_TS=oc["phi_TS"])


def _observation_6_2_certified_parts(out: Outcome, ctx: Context) -> None:
    """Observation 6.2 (2a)-(2c) by the TS certificate and by exact root counts, and (2d) over a parameter box."""
    cert, st, detail = ts_certificate_method(out, ctx.params, method="2a-2c-ts-certificate")
    out.method("2a-2c-ts-certificate", st,
               ("(2a) F vanishes identically on Eq. (9), so for every phi in (0, phi_TS) the TS point r_TS(phi) of the ray "
                "is a positive root of F_phi: R_phi is non-empty; (2c) every TS point on the ray is a root, and the ray "
                "meets the TS only once, so exactly one root of F_phi lies on the TS. The certificate: " + detail)
               if cert["proven"] else detail)
    w = sign_test_wedge(ctx.params)
    out.evidence["root_counts"] = w
    counts = [iv[2] for iv in w["intervals"]]
    pieces = [(iv[0][:10], iv[1][:10], iv[2]) for iv in w["intervals"]]
    if w["rigorous"] and counts and all(1 <= n <= 4 for n in counts):
        st = Status.CERTIFIED
    elif w["rigorous"] and counts:
        st = Status.REFUTED
    else:
        st = Status.FAILED
    out.method("2a-2b-root-counts", st,
               (f"on the ray x = m y (m = tan phi in (0, tan phi_TS = {w['tan_phi_TS']}), y = r cos phi > 0) Q_m(y) = F(m y, y) "
                "has degree 4, leading coefficient m^2 (1 + m^2) > 0 and Q_m(0) = -l^2 b^2 < 0 (exact; Cartesian F = printed "
                "(A.2) exactly), so at every m > 0, the discriminant's roots included, Q_m has at least one positive root "
                "(intermediate values) and at most four (degree): (2a) and (2b) for every phi in (0, phi_TS). The counts "
                f"themselves: the real roots of the discriminant in (0, tan phi_TS) isolated exactly ({len(w.get('cuts', []))}: "
                f"{[c['isolating_interval'] for c in w.get('cuts', [])]}); on each piece between them the roots are simple and "
                "cannot cross y = 0 nor escape, so the number of positive roots is constant, counted by an exact Sturm sequence "
                f"at a rational point: {pieces} (all in [1, 4]; {w['seconds']:.2f} s)")
               if st is Status.CERTIFIED else f"root counts not rigorous or out of [1, 4]: {w.get('reason')}; {pieces}")
    rv_b, rd_b = _parameter_box(ctx)
    out.method("2d-parameter-box", *_box_method(out, "2d-parameter-box", observation_6_2_box_certificate(
        rv_b, rd_b, max_boxes=ctx.pick(8_000, quick=3_000, thorough=100_000))))


#: the fast roots against the 60-digit ones, in units of ``eps * cond`` with ``cond = sum |c_i| r^i / (r |F_phi'(r)|)``
#: the root's relative condition number for float64 coefficients (rounding each coefficient moves a simple root by
#: about ``eps * cond`` relative; the Newton polish adds an ulp or two): measured at most 1.44 at the paper's parameters
#: (both depths), so 64 is loose for a correct float path and tight for one off by ``1e-13`` relative (about 450 units)
FAST_ROOT_TOL = 64.0
#: the largest fraction of angles at which the fast min root may be off ``r_TS`` (the disagreement fallback to the
#: 60-digit solve): measured 0 at the paper's parameters; a float path that is off fires it at every angle
MAX_OFF_TS_FALLBACK = 0.01


def root_fallback(R: np.ndarray, rt: float) -> str | None:
    """Why the dense checks replace the fast roots ``R`` at an angle with TS radius ``rt`` by the 60-digit solve:
    ``"empty"``, ``"clustered"`` (relative gap below ``1e-3``, ill-conditioned) or ``"off-TS"`` (``min R`` disagrees
    with ``r_TS`` beyond ``1e-12``, the fallback that would hide a wrong fast path); ``None`` where ``R`` is kept."""
    if len(R) == 0:
        return "empty"
    if len(R) > 1 and np.min(np.diff(R) / R[1:]) < 1e-3:
        return "clustered"
    if abs(R[0] - rt) > 1e-12 * rt:
        return "off-TS"
    return None


def fast_vs_precise_roots(S, ph: float, R: np.ndarray) -> tuple[float, np.ndarray]:
    """The fast roots ``R`` of ``F_phi`` at ``ph`` against the 60-digit ones ``P``: ``(max |R - P| / (P eps cond), P)``
    (:data:`FAST_ROOT_TOL`), ``inf`` when the counts differ."""
    P = quartic_positive_roots(S, ph, precise=True)
    if len(P) != len(R):
        return math.inf, P
    if not len(P):
        return 0.0, P
    c = quartic_coefficients(S, np.array(float(ph)))
    cond = np.polyval(np.abs(c), P) / np.abs(P * np.polyval(np.polyder(c), P))
    return float(np.max(np.abs(R - P) / (P * np.finfo(float).eps * cond))), P


def fast_vs_precise_method(out: Outcome, fb: dict) -> None:
    """``fast-vs-precise-roots``: the float path against the 60-digit solve at the sampled angles where it is not
    ill-conditioned (not empty or clustered, whether or not the disagreement fallback replaced it), and the disagreement fallback's rate against :data:`MAX_OFF_TS_FALLBACK` (both pinned; ``failed`` when the
    fast path is off, as the verdict would then rest on the fallback alone)."""
    rate = fb["fallbacks"]["off-TS"] / max(fb["angles"], 1)
    ok_cmp = bool(fb["compared"]) and fb["worst_ratio"] <= FAST_ROOT_TOL
    ok_rate = rate <= MAX_OFF_TS_FALLBACK
    st = Status.VERIFIED if ok_cmp and ok_rate else Status.FAILED
    out.method("fast-vs-precise-roots", st,
               f"float roots (companion matrix, one Newton step) against 60-digit mpmath at {fb['compared']} sampled angles "
               f"(not empty or clustered): worst {fb['worst_ratio']:.3g} eps*cond (tolerance {FAST_ROOT_TOL:g}); "
               f"the 60-digit fallback fired at {sum(fb['fallbacks'].values())} of {fb['angles']} angles "
               f"({fb['fallbacks']['clustered']} clustered, {fb['fallbacks']['empty']} empty, {fb['fallbacks']['off-TS']} "
               f"off r_TS: {rate:.2%}, at most {MAX_OFF_TS_FALLBACK:.0%})"
               + ("" if ok_cmp else ": the fast path disagrees with the precise solve")
               + ("" if ok_rate else ": the fallback hides a fast path off r_TS"), samples=fb["compared"])


def roots_outcome(out: Outcome, ctx: Context, lemma4: bool) -> None:
    """Observation 6.2 (2a)-(2d) numerically, or Lemma 4 (``min R_phi`` is on the TS), over dense ``phi`` in
    ``(0, phi_TS)``, in the partitions of both speeds the paper plays (``Ve_max`` and ``Ve``: the statements are for the
    game at any evader speed, and at ``Ve`` the TS reaches angles where ``F_phi`` has roots in ``(-l, 0)``)."""
    n = ctx.samples(4000, 600)
    grid = []
    for speed in dict.fromkeys((ctx.params.Ve_max, ctx.params.Ve)):
        S = Partition.from_params(ctx.params, speed).surfaces
        phis = np.concatenate([np.linspace(0, S.phi_TS, n + 2)[1:-1], S.phi_TS * 10.0 ** -np.arange(2, 10),
                               S.phi_TS * (1 - 10.0 ** -np.arange(2, 10))])
        grid += [(S, float(ph), float(rt)) for ph, rt in zip(phis, S.ts_radius(phis))]
    empty, over4, not_one, below_l, min_off = [], [], [], [], []
    worst_min = 0.0
    others = []
    picks = set(np.unique(np.linspace(0, len(grid) - 1, ctx.samples(128, 48)).round().astype(int)).tolist())
    fb = {"angles": len(grid), "fallbacks": {"empty": 0, "clustered": 0, "off-TS": 0}, "compared": 0, "worst_ratio": 0.0,
          "worst": None, "tolerance_eps_cond": FAST_ROOT_TOL, "max_off_TS_fraction": MAX_OFF_TS_FALLBACK}
    for i, (S, ph, rt) in enumerate(grid):
        R = quartic_positive_roots(S, ph)
        why = root_fallback(R, rt)
        if why in (None, "off-TS") and i in picks:   # the fast answer (not ill-conditioned) against the precise one
            ratio, P = fast_vs_precise_roots(S, ph, R)
            fb["compared"] += 1
            if fb["worst"] is None or ratio > fb["worst_ratio"]:
                fb["worst_ratio"] = ratio
                fb["worst"] = {"phi": ph, "speed": float(S.speed), "fast": [float(v) for v in R], "precise": [float(v) for v in P]}
        if why is not None:
            fb["fallbacks"][why] += 1
            R = quartic_positive_roots(S, ph, precise=True)  # empty, clustered or doubtful: 60 digits
        if len(R) == 0:
            empty.append(float(ph))
            continue
        if len(R) > 4:
            over4.append(float(ph))
        on = [curve_parameter(S, r * math.sin(ph), r * math.cos(ph)) for r in R]
        n_on = sum(1 for _, o in on if o)
        if n_on != 1:
            not_one.append({"phi": float(ph), "roots": [float(v) for v in R], "s": [float(q) for q, _ in on]})
        if (R <= S.l).any():
            below_l.append({"phi": float(ph), "roots": [float(v) for v in R]})
        rel = abs(R[0] - rt) / rt
        worst_min = max(worst_min, rel)
        if rel > 1e-9:
            min_off.append({"phi": float(ph), "min_root": float(R[0]), "r_TS": float(rt)})
        if len(R) > 1 and len(others) < 5:
            others.append({"phi": float(ph), "roots": [float(v) for v in R],
                           "s_of_roots_deg": [math.degrees(q) for q, _ in on]})
    phis = [ph for _, ph, _ in grid]
    rooted = len(phis) - len(empty)   # the angles whose roots were compared (an empty R_phi refutes 2a and Lemma 4)
    common = {"phi_samples": int(len(phis)), "speeds": sorted({float(S.speed) for S, _, _ in grid}),
              "domain": "phi in (0, phi_TS) at each speed, dense plus 1e-9 of both ends", "roots_and_their_s": others}
    out.evidence["fast_vs_precise_roots"] = fb
    fast_vs_precise_method(out, fb)
    if lemma4:
        out.evidence.update(common, worst_relative_gap_min_root_vs_r_TS=worst_min, off=min_off[:5])
        st = Status.VERIFIED if not min_off and not empty else Status.REFUTED
        out.method("min-root-vs-TS", st, f"min R_phi against r_TS(phi) from the inverted Eq. (9) at {len(phis)} angles: "
                   f"worst relative gap {worst_min:.2e} (tolerance 1e-9)", samples=rooted)
        return
    out.evidence.update(common, empty=empty[:5], more_than_four=over4[:5], not_exactly_one_on_TS=not_one[:5],
                        roots_not_above_l=below_l[:5])
    out.method("2a-nonempty", Status.VERIFIED if not empty else Status.REFUTED,
               f"R_phi non-empty at all {len(phis)} angles" if not empty else f"R_phi empty at {len(empty)} angles",
               samples=len(phis))
    out.method("2b-at-most-four", Status.CERTIFIED if not over4 else Status.REFUTED,
               "degree four (part 1), so at most four roots" if not over4 else "more than four roots found")
    out.method("2c-exactly-one-on-TS", Status.VERIFIED if not not_one else Status.REFUTED,
               "exactly one root on the TS arc s in (s_c, S] at every angle; the others lie on Eq. (9) at other s "
               "(examples in the evidence)" if not not_one else f"{len(not_one)} angles violate it", samples=rooted)
    out.method("2d-all-above-l-sampled", Status.VERIFIED if not below_l else Status.REFUTED,
               "every root exceeds l at every sampled angle (the certificate over the whole interval is the 2d-arb-certificate method)"
               if not below_l else f"{len(below_l)} angles have a root <= l", samples=rooted)


claim("lemma-4", "The smallest root lies on the TS", "Lemma 4, Fig. 10",
      "For phi in (0, phi_TS), r_phi = min R_phi lies on the TS.",
      SEC6, depends=("observation-6-2", "eq-9"), methods=("min-root-vs-TS", "ts-segment-arb-certificate", "ts-segment-parameter-box",
                                                        "fast-vs-precise-roots"),
      certifying=("ts-segment-arb-certificate",), expected=Status.CERTIFIED,
      expected_reason=("Arb: F(t X(s)) < 0 for s in [s_c, S], t in [0, 1) at the given parameters, so for every phi in "
                       "[0, phi_TS] min R_phi = r_TS(phi); also over a +-5 % box of (rho_v, rho_d) (+-15 % thorough); "
                       "dense phi is a cross-check"), requires_capture=True,
      general=True, sampled=("min-root-vs-TS", "fast-vs-precise-roots"),
      expect="min-root-vs-TS=verified ts-segment-arb-certificate=certified ts-segment-parameter-box=certified "
             "fast-vs-precise-roots=verified",
      samples="min-root-vs-TS=8032|quick=1232 fast-vs-precise-roots=128|quick=47")


@check("lemma-4")
def lemma_4(ctx: Context) -> Outcome:
    """``r_phi = min R_phi`` lies on the TS: dense ``phi`` in ``(0, phi_TS)``, the TS certificate, and over a parameter box."""
    out = Outcome()
    roots_outcome(out, ctx, lemma4=True)
    cert, st, detail = ts_certificate_method(out, ctx.params, method="ts-segment-arb-certificate")
    out.method("ts-segment-arb-certificate", st,
               ("Lemma 4 for every phi in [0, phi_TS] (so on (0, phi_TS)): F_phi < 0 on [0, r_TS(phi)) and F_phi(r_TS(phi)) = 0, "
                "so r_phi = min R_phi = r_TS(phi), the ray's TS point. " + detail) if cert["proven"] else detail)
    rv_b, rd_b = _parameter_box(ctx)
    out.method("ts-segment-parameter-box", *_box_method(
        out, "ts-segment-parameter-box",
        ts_segment_box_certificate(rv_b, rd_b, max_boxes=ctx.pick(8_000, quick=3_000, thorough=100_000))))
    out.figures.append(ctx.save_figure(fig10_roots_figure(ctx.params), "fig10_roots",
                                            caption="Fig. 10 and Observation 6.2: the TS, the zero set of the quartic (A.2), and the positive roots of F_phi on two rays."))
    return out


# ----- key figures for the claim atlas (verify.paper.atlas) ---------------------------------------------------------------
def _margins(node):
    """Every ``min_lower_bound`` of a proven branch-and-bound certificate inside ``node``."""
    if isinstance(node, dict):
        if node.get("verdict") is True and isinstance(node.get("min_lower_bound"), (int, float)):
            yield node["min_lower_bound"]
        for v in node.values():
            yield from _margins(v)
    elif isinstance(node, list):
        for v in node:
            yield from _margins(v)


@key_figure("observation-6-2", "smallest certified margin")
def _smallest_margin(evidence, params):
    """The smallest lower bound a proven box of the 2d and TS-segment certificates reached."""
    found = list(_margins({k: evidence.get(k) for k in ("arb_certificate_2d", "ts_segment_certificate")}))
    return min(found) if found else None


@key_figure("lemma-4", "worst |min root - r_TS| / r_TS")
def _min_root_gap(evidence, params):
    """The largest relative distance between the smallest root of F_phi and the TS radius (sampled)."""
    return evidence.get("worst_relative_gap_min_root_vs_r_TS")

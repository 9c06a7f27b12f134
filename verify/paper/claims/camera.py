"""Section 6 checks of the camera model (issue 6): observation-6-1, mirror-table, proposition-4, commutative-diagram.

The unified model is :mod:`verify.paper.image.projection` (lambdified from :mod:`derivations.camera`);
the physical mirrors are :mod:`verify.paper.image.mirrors` (projection by actual reflection).
The camera parameters are not game parameters: the checks sweep the mirror configurations of
:data:`PARABOLIC` and :data:`HYPERBOLIC` (lengths in the game's units, the robot radius ``l = 1``
by default) and the camera heights :data:`HEIGHTS`.
"""
from __future__ import annotations

import math

import numpy as np
import sympy as sp

from derivations.camera import projection, radial_map
from derivations.printed import mirror_table as printed_table
from derivations.symbols import d as d_sym, d_fv as d_fv_sym, xi
from verify.paper.game.partition import Partition, Region
from verify.paper.game.surfaces import SingularSurfaces
from verify.paper.image.mirrors import HyperbolicMirror, ParabolicMirror, fit_scale, fit_xi, hyperbolic_closed_form, reflection_defects
from verify.paper.image.projection import (UnifiedCamera, corrected_hyperbolic_parameters, inverse_radius_expr, inverse_symbols,
                                project_points, table_parameters)
from verify.core import Context, Outcome, Status, check
from verify.paper.claims._common import facts_method, is_zero, tex
from verify.paper.claims._spec import CORRECTED, SEC6, claim
from verify.paper.certify.mirror import hyperbolic_witness
from verify.paper.certify.partition import as_record, image_law_reduction, polar_description_certificate
from verify.prover.record import add_certificate

__all__ = ["PARABOLIC", "HYPERBOLIC", "HEIGHTS", "RESIDUAL_TOL", "world_points", "cameras",
           "printed_entry", "observation_6_1", "mirror_table", "proposition_4", "commutative_diagram"]

#: parabolic mirrors: focus-to-vertex distances f (= the table's d_fv)
PARABOLIC = (0.02, 0.05, 0.1, 0.25, 0.5, 1.5)
#: hyperbolic mirrors: (d, d_fv) with d the focus-to-pinhole distance; d_fv >= 1 shows the printed psi's sign
HYPERBOLIC = ((0.3, 0.1), (0.5, 0.05), (1.0, 0.25), (0.2, 0.4), (1.0, 2.0), (1.0, 1.0))
#: camera heights a above the robot's surface (z0 = -(a + d))
HEIGHTS = (0.2, 0.5, 1.5)
#: a traced image "is reproduced" when the relative RMS residual of the one-scale fit is below this
RESIDUAL_TOL = 1e-9


def world_points(rng: np.random.Generator, mirror, z0s, n: int) -> np.ndarray:
    """Reduced-space points on the planes ``z = z0`` (radii up to 20) plus random 3-D points, all visible from outside the mirror.

    A point is kept when it lies below the mirror surface by a margin (``z < h(R) - 0.05 L``, ``L`` the mirror's size),
    i.e. on the side the camera sees (points closer to the surface need a finer root bracket); the 3-D points have ``z / ||p|| < 0.3`` (below or slightly above the focus' horizon).
    """
    pts = []
    for zz in z0s:
        rr = np.concatenate([np.geomspace(1e-3, 20.0, n // 2), rng.uniform(0, 20.0, n - n // 2)])
        ph = rng.uniform(-math.pi, math.pi, rr.size)
        pts.append(np.column_stack([rr * np.sin(ph), rr * np.cos(ph), np.full(rr.size, zz)]))
    u = rng.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    u = u[u[:, 2] < 0.3]
    pts.append(u * rng.uniform(0.5, 20.0, (len(u), 1)) * max(abs(z) for z in z0s))
    P = np.vstack(pts)
    R = np.hypot(P[:, 0], P[:, 1])
    return P[P[:, 2] < mirror.h(R) - 0.05 * mirror.length_scale]


def cameras(corrected: bool = True):
    """Representative cameras for the numerical checks: ``(label, UnifiedCamera)`` over :data:`PARABOLIC`, :data:`HYPERBOLIC` (``d_fv < 1``) and :data:`HEIGHTS`."""
    out = []
    for a in HEIGHTS:
        for f in PARABOLIC:
            out.append((f"parabolic d_fv={f} d=0.3 a={a}", UnifiedCamera.parabolic(f, 0.3, a)))
        for d, p in HYPERBOLIC:
            if p < 1:
                out.append((f"hyperbolic d={d} d_fv={p} a={a}" + (" (corrected psi)" if corrected else ""),
                            UnifiedCamera.hyperbolic(p, d, a, corrected=corrected)))
    return out


claim("observation-6-1", "The unified projection and its restriction", "Observation 6.1",
      "pi_{xi,psi} is not bijective on R^3; its restriction to the plane z = z0 is a bijection onto its image.",
      SEC6, methods=("sympy-non-injective", "sympy-injectivity", "round-trip"), expected=Status.CERTIFIED,
      certifying=("sympy-non-injective", "sympy-injectivity"), sampled=("round-trip",),
      expected_reason="proved with SymPy (explicit inverse) for z0 < 0 and xi + psi != 0; numerical round trip as a cross-check",
      expect="sympy-non-injective=certified sympy-injectivity=certified round-trip=verified",
      samples="round-trip=1246200|quick=130200")


# ---------------------------------------------------------------------------------------------
@check("observation-6-1")
def observation_6_1(ctx: Context) -> Outcome:
    """Part (1): two distinct points with one image (SymPy: pi is homogeneous of degree 0). Part (2): the restriction to z = z0 has a proved left inverse."""
    out = Outcome()
    P = projection()
    px, py, pz = P.point
    t = sp.Symbol("t", positive=True)
    hom = [sp.simplify(e.subs({px: t * px, py: t * py, pz: t * pz}, simultaneous=True) - e) for e in P.composed[:2]]
    p1 = np.array([[0.3, -0.4, -1.2]])
    witness = {"p1": p1[0].tolist(), "p2": (2.5 * p1[0]).tolist()}
    cam = UnifiedCamera.parabolic(0.1, 0.3, 0.5)
    i1, i2 = cam.project(p1)[0], cam.project(2.5 * p1)[0]
    witness.update({"xi": cam.xi, "psi": cam.psi, "image_p1": i1.tolist(), "image_p2": i2.tolist()})
    out.evidence["non_injective_witness"] = witness
    facts1 = {"pi_{xi,psi}(t p) = pi_{xi,psi}(p) for every t > 0 (so pi is not injective on its domain)": is_zero(sum(e**2 for e in hom)),
              f"numeric witness: p and 2.5 p have the same image (|difference| = {float(np.linalg.norm(i1 - i2)):.2e})":
                  True if np.allclose(i1, i2, rtol=0, atol=1e-12) and not np.allclose(i1, 0) else False}
    facts_method(out, "sympy-non-injective", facts1, "part (1): pi_{xi,psi} is not injective on R^3")

    # part (2): (x_bar, y_bar) = lambda(r) (x, y) with lambda = k/(xi q - z0); with kappa = |k| the image radius is
    # kappa r/(xi q - z0) and inverse_radius_expr() is a left inverse of it (proved with q = sqrt(r^2+z0^2) as variable)
    rb, ka, xu, zu = inverse_symbols()
    Q = sp.Symbol("Q", positive=True)
    rr = sp.sqrt(Q**2 - zu**2)
    gq = ka * rr / (xu * Q - zu)
    left = sp.together(inverse_radius_expr().subs(rb, gq))
    left = left.replace(lambda a: a.is_Pow and a.exp == sp.S.Half, lambda a: sp.sqrt(sp.factor(sp.expand(a.base))))
    lam = P.scale.subs(xi, xu)
    Rr = sp.Symbol("R", positive=True)
    sup = sp.limit(ka * Rr / (xu * sp.sqrt(Rr**2 + zu**2) - zu), Rr, sp.oo)
    on_plane_scale = [sp.simplify(P.on_plane[0] / sp.Symbol("x", real=True) - P.on_plane[1] / sp.Symbol("y", real=True))]
    R = radial_map()
    facts2 = {
        "on z = z0, (x_bar, y_bar) = lambda(r) (x, y) with one scalar lambda for both coordinates": is_zero(on_plane_scale[0]),
        "lambda = (xi+psi)/(xi sqrt(r^2+z0^2) - z0): nonzero with the sign of xi+psi (xi >= 0, z0 < 0)":
            True if (lam.is_positive and R.denominator_positive) else None,
        "r = h(r_bar) (inverse_radius_expr) is a left inverse of the image radius kappa r/(xi sqrt(r^2+z0^2) - z0), kappa = |xi+psi| > 0":
            is_zero(sp.simplify(left - rr)),
        "the image radius increases from 0 to its supremum kappa/xi (so Omega_Im is the open disc r_bar < |xi+psi|/xi)":
            True if (sp.simplify(sup - ka / xu) == 0 and R.core_positive and R.denominator_positive) else None,
    }
    facts_method(out, "sympy-injectivity", facts2, "part (2): f = pi restricted to z = z0 is a bijection onto Omega_Im, with explicit inverse")
    out.evidence["inverse"] = {"r(r_bar)": str(inverse_radius_expr()), "phi": "phi = phi_bar if xi+psi > 0, phi_bar + pi if xi+psi < 0",
                               "image_of_plane": "open disc r_bar < |xi+psi|/xi (the whole plane if xi = 0)",
                               "domain": "xi in [0, 1], z0 < 0, xi + psi != 0"}

    # numeric round trip, both families, including a printed entry with xi + psi < 0
    rng = np.random.default_rng(ctx.seed)
    n = ctx.samples(20000, 2000)
    worst, worst_img, trips = 0.0, 0.0, 0
    cams = cameras(corrected=False) + [("printed hyperbolic d=1 d_fv=2 a=0.5", UnifiedCamera.hyperbolic(2.0, 1.0, 0.5))]
    for _, c in cams:
        rr_ = np.concatenate([rng.uniform(0, 30, n), np.geomspace(1e-6, 1e3, 200)])
        ph = rng.uniform(-math.pi, math.pi, rr_.size)
        x, y = rr_ * np.sin(ph), rr_ * np.cos(ph)
        xb, yb = c.project_state(x, y)
        X, Y = c.state_from_image(xb, yb)
        worst = max(worst, float(np.max(np.hypot(X - x, Y - y) / np.maximum(1.0, rr_))))
        # right inverse: image points of the disc go back to themselves
        rb_ = rng.uniform(0, 0.999 * c.image_radius_bound, n) if c.xi > 0 else rng.uniform(0, 50, n)
        pb = rng.uniform(-math.pi, math.pi, n)
        xb2, yb2 = rb_ * np.sin(pb), rb_ * np.cos(pb)
        X2, Y2 = c.state_from_image(xb2, yb2)
        xb3, yb3 = c.project_state(X2, Y2)
        worst_img = max(worst_img, float(np.max(np.hypot(xb3 - xb2, yb3 - yb2)) / c.image_radius_bound if c.xi > 0 else 1.0))
        trips += rr_.size + rb_.size   # the states and the image points sent round
    ok = worst < 1e-8 and worst_img < 1e-8
    out.method("round-trip", Status.VERIFIED if ok else Status.FAILED,
               f"{len(cams)} cameras, {n} + 200 states each: max |f^-1(f(p)) - p|/max(1, r) = {worst:.1e}, "
               f"max |f(f^-1(q)) - q|/sup r_bar = {worst_img:.1e}", samples=trips)
    out.evidence["round_trip"] = {"cameras": len(cams), "max_state_error": worst, "max_image_error": worst_img}

    # surjectivity: the composite reaches every image point (preimage on the sphere along the line from (0,0,xi))
    q = rng.uniform(-3, 3, (200, 2))
    ca = UnifiedCamera.hyperbolic(0.1, 0.3, 0.5)
    dirs = np.column_stack([q, np.full(len(q), -ca.psi)]) - np.array([0, 0, ca.xi])
    # |p_xi + t dirs| = 1, t > 0
    A = np.sum(dirs**2, 1)
    B = 2 * ca.xi * dirs[:, 2]
    tt = (-B + np.sqrt(B * B - 4 * A * (ca.xi**2 - 1))) / (2 * A)
    s = np.array([0, 0, ca.xi]) + tt[:, None] * dirs
    onto = float(np.max(np.abs(ca.project(s) - q)))
    out.evidence["composite_is_onto"] = {"camera": "hyperbolic d=0.3 d_fv=0.1", "max_error": onto,
                                         "note": "every plane point has a preimage on the sphere; only the south pole's image, "
                                                 "the image centre, is missed by pi_Omega on S_xi = {-1 < z' < xi}"}
    out.erratum(
        kind="hypothesis", location="Observation 6.1 (2)",
        printed="f: Omega_z0 -> Omega_Im, f(p) = pi_{xi,psi}(p), is a bijection (for a fixed z0)",
        derived="a bijection iff xi + psi != 0, for z0 < 0 (as Sec. 6.2 has); its inverse is r = h(r_bar), phi = phi_bar (+ pi if xi+psi < 0)",
        detail=("with xi + psi = 0 every point maps to the image centre. The printed hyperbolic table entry gives xi + psi = "
                "2d(1 - d_fv)/sqrt(d^2 + 4 d_fv^2) = 0 at d_fv = 1 (any d): e.g. d = 1, d_fv = 1, xi = -psi = 1/sqrt(5). "
                "For z0 > 0 part of the plane leaves the domain z/||p|| < xi."),
    )
    out.erratum(
        kind="notation", location="Sec. 6.1, S_xi and Observation 6.1 (1)",
        printed="S_xi = {-1 < z' < xi}; pi_Omega is not surjective", derived="S_xi = {-1 <= z' < xi}; then pi_Omega is onto Omega_psi",
        detail=("the domain D(pi) = {z/||p|| < xi} contains the negative z-axis, whose sphere image (the south pole) is excluded from S_xi; "
                "pi_Omega misses only the image centre, and the composite pi_{xi,psi} is onto Omega_psi (checked: max error "
                f"{onto:.1e}). The observation's conclusion (not bijective) stands, because pi_S2 is not injective."),
    )
    out.derive(r"r = f^{-1}(\bar r)", tex(inverse_radius_expr()))
    return out


# ---------------------------------------------------------------------------------------------
def printed_entry(mirror: str):
    """The printed table's ``(xi, psi)`` of ``mirror`` as SymPy expressions in ``d``, ``d_fv``."""
    return printed_table()[mirror]


def _trace_compare(mirror, P, xi_, psi_):
    tr = mirror.trace(P)
    ok = tr.ok
    s, rel, mx = fit_scale(project_points(P[ok], xi_, psi_), tr.image[ok])
    return tr, ok, s, rel, mx


claim("mirror-table", "Mirror parameters (xi, psi)", "Sec. 6.1, table",
      "The (xi, psi) of the parabolic and hyperbolic mirrors reproduce ray-traced mirror images.",
      SEC6, depends=("observation-6-1",),
      methods=("ray-trace-reflection", "ray-trace-parabolic", "sympy-closed-form", "ray-trace-hyperbolic-corrected",
               "ray-trace-hyperbolic-printed", "ray-trace-witness"), expected=Status.REFUTED,
      expected_reason=("the parabolic entry reproduces the orthographic ray trace exactly; the hyperbolic entry as printed "
                       "does not (erratum, kind false): read with d_fv the focus-to-vertex distance its images do not "
                       "match the ray trace, and under no reading is it right without flipping the sign of 2 d_fv - 1 (xi + psi = 0 at "
                       "d_fv = 1); the fix: d_fv a quarter of the latus rectum (notation) and the sign (typo)"),
      sampled=("ray-trace-reflection", "ray-trace-parabolic", "ray-trace-hyperbolic-corrected",
               "ray-trace-hyperbolic-printed"),
      expect="ray-trace-reflection=verified ray-trace-parabolic=verified sympy-closed-form=certified "
             "ray-trace-hyperbolic-corrected=verified ray-trace-hyperbolic-printed=refuted ray-trace-witness=refuted",
      samples="ray-trace-reflection=25358|quick=6324 ray-trace-parabolic=12367|quick=3083 ray-trace-hyperbolic-corrected=12991|quick=3241 ray-trace-hyperbolic-printed=19570|quick=4877")


@check("mirror-table")
def mirror_table(ctx: Context) -> Outcome:
    """Ray-trace parabolic and hyperbolic mirrors and fit the unified model with the table's (xi, psi) up to one scale."""
    out = Outcome()
    rng = np.random.default_rng(ctx.seed)
    n = ctx.samples(600, 150)
    rows, defects = [], 0.0
    par_ok = hyp_printed_ok = hyp_corr_ok = hyp_literal_ok = True
    worst = {"parabolic": 0.0, "corrected": 0.0}
    for f in PARABOLIC:
        m = ParabolicMirror(f)
        P = world_points(rng, m, [-(a + 0.3) for a in HEIGHTS], n)
        xi_, psi_ = table_parameters("parabolic", f, 0.3)
        tr, ok, s, rel, mx = _trace_compare(m, P, xi_, psi_)
        dfx = reflection_defects(m, P[ok], type(tr)(tr.mirror_points[ok], tr.image[ok], tr.residual[ok]))
        defects = max(defects, *(float(np.max(v)) for v in dfx.values()))
        good = rel < RESIDUAL_TOL and bool(ok.all())
        par_ok &= good
        worst["parabolic"] = max(worst["parabolic"], rel)
        rows.append({"mirror": "parabolic", "d_fv": f, "points": int(ok.sum()), "traced_all": bool(ok.all()), "xi": xi_, "psi": psi_,
                     "scale": s, "rel_residual": rel, "max_rel_error": mx, "reproduced": good})
    hyp_cases, n_literal = [], 0
    for d, p in HYPERBOLIC:
        m = HyperbolicMirror.from_table(d, p)
        P = world_points(rng, m, [-(a + d) for a in HEIGHTS], n)
        xi_p, psi_p = table_parameters("hyperbolic", p, d)
        xi_c, psi_c = corrected_hyperbolic_parameters(p, d)
        tr, ok, s, rel, mx = _trace_compare(m, P, xi_p, psi_p)
        _, _, s_c, rel_c, mx_c = _trace_compare(m, P, xi_c, psi_c)
        xi_fit, _res_fit = fit_xi(P[ok], tr.image[ok])
        dfx = reflection_defects(m, P[ok], type(tr)(tr.mirror_points[ok], tr.image[ok], tr.residual[ok]))
        defects = max(defects, *(float(np.max(v)) for v in dfx.values()))
        k_exact = sp.nsimplify(sum(printed_entry("hyperbolic")).subs({d_sym: sp.nsimplify(d), d_fv_sym: sp.nsimplify(p)}))
        degenerate = k_exact == 0
        printed_good = rel < RESIDUAL_TOL and s > 0 and not degenerate
        hyp_printed_ok &= printed_good
        corr_good = rel_c < RESIDUAL_TOL and abs(s_c - 1) < 1e-9
        hyp_corr_ok &= corr_good
        worst["corrected"] = max(worst["corrected"], rel_c)
        # the paper's literal reading: d_fv = focus-to-vertex distance (needs d_fv < d/2)
        lit = None
        if p < d / 2:
            ml = HyperbolicMirror.from_focus_vertex(d, p)
            Pl = world_points(rng, ml, [-(a + d) for a in HEIGHTS], n)
            _, okl, s_l, rel_l, mx_l = _trace_compare(ml, Pl, xi_p, psi_p)
            lit = {"scale": s_l, "rel_residual": rel_l, "max_rel_error": mx_l, "xi_needed": ml.xi_exact()}
            n_literal += int(okl.sum())
            hyp_literal_ok &= rel_l < RESIDUAL_TOL
        row = {"mirror": "hyperbolic", "d": d, "d_fv": p, "points": int(ok.sum()), "traced_all": bool(ok.all()),
               "semi_axes": [m.a_h, m.b_h], "focus_vertex": m.focus_vertex, "xi_printed": xi_p, "psi_printed": psi_p,
               "xi_plus_psi_printed": xi_p + psi_p, "scale_printed": s, "rel_residual_printed": rel,
               "xi_corrected": xi_c, "psi_corrected": psi_c, "scale_corrected": s_c, "rel_residual_corrected": rel_c,
               "xi_plus_psi_printed_exact": str(k_exact), "printed_reproduces_up_to_positive_scale": printed_good,
               "xi_fitted": xi_fit, "xi_closed_form": m.xi_exact(), "literal_focus_vertex_reading": lit}
        rows.append(row)
        hyp_cases.append(row)
    out.evidence["cases"] = rows
    out.evidence["ray_trace_defects_max"] = defects
    points = {k: sum(r["points"] for r in rows if r["mirror"] == k) for k in ("parabolic", "hyperbolic")}   # traced
    out.evidence["conventions"] = (
        "mirror focus at the origin (the effective viewpoint), world below; projection centre (0,0,xi), image plane z = -psi, "
        "image coordinates NOT inverted (a virtual image plane in front of the pinhole). Parabolic: orthographic camera looking "
        "up, unit magnification, d_fv = focus-to-vertex distance f: the traced image equals the unified image exactly (scale 1). "
        "Hyperbolic: pinhole at the second focus (0,0,-d), d = distance between the foci, focal length d (image plane through "
        "the mirror's focus); d_fv must be read as p = b^2/(2a), a quarter of the latus rectum; then xi = d/sqrt(d^2+4p^2) is right "
        "and psi = d(2p-1)/sqrt(d^2+4p^2) gives scale 1; the printed psi = d(1-2p)/sqrt(d^2+4p^2) gives the scale p/(1-p) "
        "(negative for p > 1: image reflected through the centre; undefined for p = 1: the model image collapses to a point).")
    trace_ok = defects < 1e-10
    out.method("ray-trace-reflection", Status.VERIFIED if trace_ok else Status.FAILED,
               f"law of reflection, aim at the camera centre and the focal property at every traced point: max defect {defects:.1e}",
               samples=points["parabolic"] + points["hyperbolic"])
    out.method("ray-trace-parabolic", Status.VERIFIED if par_ok else Status.REFUTED,
               f"{len(PARABOLIC)} parabolic mirrors x {len(HEIGHTS)} heights + 3-D points: printed (1, 2 d_fv - 1) reproduces the "
               f"orthographic ray trace with scale 1, worst relative residual {worst['parabolic']:.1e}",
               samples=points["parabolic"])
    CF = hyperbolic_closed_form()
    cf_ok = is_zero(CF["identity_residual"]) and sp.simplify(CF["xi_dp"] - CF["symbols"][5] / sp.sqrt(CF["symbols"][5]**2 + 4 * CF["symbols"][4]**2)) == 0
    out.method("sympy-closed-form", Status.CERTIFIED if cf_ok else Status.FAILED,
               "the pinhole image of the hyperbolic mirror is K sin(alpha)/(xi - cos(alpha)) with xi = 2e/(1+e^2) = d/sqrt(d^2+4p^2), "
               "K = 2 f_c p/sqrt(d^2+4p^2) (exact)")
    out.derive(r"\xi_{hyp}", tex(CF["xi_dp"]))
    out.derive(r"\xi+\psi\ (\text{focal } f_c)", tex(CF["K_dp"]))
    out.method("ray-trace-hyperbolic-corrected", Status.VERIFIED if hyp_corr_ok else Status.FAILED,
               f"{len(HYPERBOLIC)} hyperbolic mirrors: (d/sqrt(d^2+4p^2), d(2p-1)/sqrt(d^2+4p^2)) with p = d_fv reproduces the pinhole "
               f"ray trace (focal length d) with scale 1, worst relative residual {worst['corrected']:.1e}; fitted xi = closed form",
               samples=points["hyperbolic"])
    bad = [c for c in hyp_cases if not c["printed_reproduces_up_to_positive_scale"]]
    lit = [c for c in hyp_cases if c["literal_focus_vertex_reading"] is not None]
    wl = max(lit, key=lambda c: c["literal_focus_vertex_reading"]["rel_residual"]) if lit else None
    out.method("ray-trace-hyperbolic-printed", Status.VERIFIED if (hyp_printed_ok and hyp_literal_ok) else Status.REFUTED,
               "the printed hyperbolic entry: with d_fv the focus-to-vertex distance (as the paper says) the best one-scale fit leaves a "
               f"relative residual up to {wl['literal_focus_vertex_reading']['rel_residual']:.2%} (d = {wl['d']}, d_fv = {wl['d_fv']}); "
               f"with d_fv = p the shape is right up to the scale p/(1-p) (1 for the corrected psi), which fails to be a positive scale in "
               f"{len(bad)} of {len(hyp_cases)} cases (d_fv = 1: xi + psi = 0, no image; d_fv > 1: reflected)" if wl else "no literal-reading case",
               samples=points["hyperbolic"] + n_literal)   # both readings' traced points
    _ray_trace_witness(out)
    w1 = next((c for c in hyp_cases if c["d_fv"] == 1.0), None)
    w2 = next((c for c in hyp_cases if c["d_fv"] > 1.0), None)
    # errata: the printed hyperbolic entry is false as printed (its witness); the notation and the sign are the two parts of the fix
    if not (hyp_printed_ok and hyp_literal_ok):
        L = wl["literal_focus_vertex_reading"] if wl is not None else None
        lit_txt = (f"d = {wl['d']}, d_fv = {wl['d_fv']}: best one-scale fit residual {L['rel_residual']:.3%} (max pointwise "
                   f"{L['max_rel_error']:.3%})" if L else "no mirror of the sweep has d_fv < d/2 (no literal-reading witness)")
        out.erratum(
            kind="false", location="Sec. 6.1, table (hyperbolic entry) and the sentence below it",
            printed="hyperbolic: xi = d/sqrt(d^2 + 4 d_fv^2), psi = d(1 - 2 d_fv)/sqrt(d^2 + 4 d_fv^2), d_fv the focus-to-vertex distance",
            derived="xi = d/sqrt(d^2 + 4p^2), psi = d(2p - 1)/sqrt(d^2 + 4p^2), p = b^2/(2a) a quarter of the latus rectum (mirror-table-corrected)",
            detail=(f"read as printed (d_fv = focus-to-vertex distance) the entry does not reproduce the ray-traced mirror: {lit_txt}; "
                    "under no reading of d_fv is it right without the sign flip of psi: with d_fv = p the image has the scale "
                    "p/(1-p), which vanishes at p = 1 and reflects the image for p > 1"
                    + (f" (d = {w2['d']}, d_fv = {w2['d_fv']}: fitted scale {w2['scale_printed']:.4g})" if w2 else "")
                    + ". The fix has two parts, recorded as the notation and typo entries: read d_fv as p, flip the sign of 2 d_fv - 1"),
            witness={"literal_reading": ({"d": wl["d"], "d_fv": wl["d_fv"], "xi_printed": wl["xi_printed"], "xi_needed": L["xi_needed"],
                                          "rel_residual": L["rel_residual"]} if L else None),
                     "sign": ({"d": w2["d"], "d_fv": w2["d_fv"], "scale_printed": w2["scale_printed"]} if w2 else None)})
    if wl is not None:
        L = wl["literal_focus_vertex_reading"]
        out.erratum(
            kind="notation", location="Sec. 6.1, below the table",
            printed="In both cases, d_fv is the distance from the focus of the mirror to its vertex",
            derived="hyperbolic: d_fv = p = b^2/(2a), a quarter of the latus rectum (focus-to-vertex = (d + 2p - sqrt(d^2+4p^2))/2 < p); parabolic: as printed",
            detail=(f"witness: hyperbolic mirror with foci d = {wl['d']} apart and focus-to-vertex distance {wl['d_fv']}: the printed "
                    f"xi = {wl['xi_printed']:.6f}, the ray trace needs xi = 2e/(1+e^2) = {L['xi_needed']:.6f}; best one-scale fit "
                    f"relative residual {L['rel_residual']:.3%} (max pointwise {L['max_rel_error']:.3%}). Reading d_fv as p the printed "
                    "xi reproduces the ray trace exactly (residual < 1e-9)."),
        )
    out.erratum(
        kind="typo", location="Sec. 6.1, table (hyperbolic psi)",
        printed="psi = d(1 - 2 d_fv)/sqrt(d^2 + 4 d_fv^2)", derived="psi = d(2 d_fv - 1)/sqrt(d^2 + 4 d_fv^2)",
        printed_latex=r"\psi = \frac{d(1-2d_{fv})}{\sqrt{d^2+4d_{fv}^2}}", derived_latex=r"\psi = \frac{d(2d_{fv}-1)}{\sqrt{d^2+4d_{fv}^2}}",
        detail=("the sign of 2 d_fv - 1 is flipped relative to the parabolic column: with the derived value xi + psi = 2 d d_fv/sqrt(d^2+4d_fv^2) > 0, "
                "the pinhole ray trace (focal length d) is reproduced with scale 1 and d -> infinity gives the parabolic entry (1, 2 d_fv - 1); "
                "the printed value gives xi + psi = 2d(1 - d_fv)/sqrt(d^2+4d_fv^2), which depends on the unit of length, "
                + (f"vanishes at d_fv = 1 (d = {w1['d']}: xi + psi = {w1['xi_plus_psi_printed']:.1e}, every point images to the centre, "
                   f"while the traced image is not a point; fitted scale {w1['scale_printed']:.3g}) " if w1 else "")
                + (f"and is negative for d_fv > 1 (d = {w2['d']}, d_fv = {w2['d_fv']}: fitted scale {w2['scale_printed']:.4g}, the image reflected)." if w2 else "")),
    )
    out.figures.append(_fig8(ctx))
    return out


def _ray_trace_witness(out: Outcome) -> None:
    """Method ``ray-trace-witness``: the printed hyperbolic entry's counterexample in Arb (:mod:`verify.paper.certify.mirror`)."""
    w = hyperbolic_witness()
    add_certificate(out.evidence, w.pop("record"))
    out.evidence["ray_trace_witness"] = w
    lit, sg = w["literal_reading"], w["sign_reading"]
    out.method("ray-trace-witness", Status.REFUTED if w["decided"] else Status.FAILED,
               ("rigorous (Arb, exact rational inputs; the law-of-reflection root bracketed by enclosed signs): read "
                f"literally (d = {lit['mirror']['d']}, focus-to-vertex {lit['mirror']['focus_vertex']}), the traced image "
                f"radii of two points on z0 = {lit['z0']} have the ratio {lit['ratio_traced']}, the printed model's "
                f"{lit['ratio_model']} (disjoint enclosures, {lit['relative_ratio_gap']:.1%} apart), so no common scale maps "
                f"one onto the other; read with d_fv = p (d = {sg['mirror']['d']}, p = {sg['mirror']['d_fv_as_p']}), "
                f"xi + psi = {sg['printed_xi_plus_psi']} < 0 and the printed model images the point "
                f"{sg['world_point']} at x_bar = {sg['model_x_bar']}, the mirror at {sg['traced_x_bar']}: opposite signs, "
                f"so no positive scale either ({w['seconds']:.2f} s)")
               if w["decided"] else
               f"undecided: an enclosure did not clear its threshold (literal reading decided: {lit['decided']}, sign "
               f"reading decided: {sg['decided']})")


def _fig8(ctx: Context) -> str:
    from verify.paper.figures import fig8_mirror_projection_figure  # lazy: the figures load matplotlib
    return ctx.save_figure(fig8_mirror_projection_figure(ctx.params), "fig8_mirror_projection",
                           caption="Fig. 8 reproduced: the critical curves of the reduced space (UP, TS, BS, US, DS) as seen by the parabolic and the hyperbolic mirror of the printed table, projected by the unified model.")


claim("proposition-4", "Order along rays is preserved", "Proposition 4",
      "For points on one ray, r_bar_1 < r_bar_2 iff r_1 < r_2.",
      SEC6, depends=("lemma-3",), methods=("sympy-sign", "dense-rays"), expected=Status.CERTIFIED, certifying=("sympy-sign",),
      sampled=("dense-rays",),
      expected_reason="proved for xi + psi > 0 (sign of dg/dr); dense rays for both mirror families as a cross-check",
      expect="sympy-sign=certified dense-rays=verified",
      samples="dense-rays=15363840|quick=360720")


# ---------------------------------------------------------------------------------------------
@check("proposition-4")
def proposition_4(ctx: Context) -> Outcome:
    """sign(dg/dr) = sign(xi + psi) symbolically (from derivations.camera), then dense rays for both mirror families."""
    out = Outcome()
    R = radial_map()
    facts = {
        "g'(r) = (xi+psi)(xi z0^2 - z0 sqrt(r^2+z0^2)) / (sqrt(r^2+z0^2)(xi sqrt(r^2+z0^2) - z0)^2)": is_zero(R.dg_factored_residual),
        "xi z0^2 - z0 sqrt(r^2+z0^2) > 0 and xi sqrt(r^2+z0^2) - z0 > 0 for xi >= 0, z0 < 0, r >= 0":
            True if (R.core_positive and R.denominator_positive) else None,
        "hence for xi + psi > 0: g strictly increasing, r_bar_1 < r_bar_2 iff r_1 < r_2 on every ray (phi_bar = phi, Prop. 3)":
            True if (R.core_positive and R.denominator_positive) else None,
    }
    facts_method(out, "sympy-sign", facts, "sign(dg/dr) = sign(xi + psi)")
    out.evidence["domain"] = ("xi in [0, 1], z0 < 0, xi + psi > 0, r >= 0. For xi + psi < 0 the printed g is strictly decreasing "
                              "(order reversed); the true image radius |g| still increases, but the image lies on the opposite ray "
                              "(phi_bar = phi + pi), so the statement with p_bar = (r_bar, phi) fails.")
    rng = np.random.default_rng(ctx.seed)
    nr, nphi = ctx.samples(4000, 500), ctx.samples(64, 12)
    rr = np.concatenate([[0.0], np.geomspace(1e-6, 1e4, nr)])
    worst_angle, min_step, ncam = 0.0, math.inf, 0
    for _, c in cameras(corrected=False) + cameras(corrected=True):
        if c.k <= 0:
            continue
        ncam += 1
        for ph in rng.uniform(-math.pi, math.pi, nphi):
            rb, pb = c.image_polar(rr * math.sin(ph), rr * math.cos(ph))
            min_step = min(min_step, float(np.min(np.diff(rb))))
            worst_angle = max(worst_angle, float(np.max(np.abs(np.angle(np.exp(1j * (pb[1:] - ph)))))))
    ok = min_step > 0 and worst_angle < 1e-9
    out.method("dense-rays", Status.VERIFIED if ok else Status.FAILED,
               f"{ncam} cameras (both families, printed and corrected psi, xi+psi > 0) x {nphi} rays x {nr} radii in [1e-6, 1e4]: "
               f"image radius strictly increasing along each ray (min step {min_step:.2e}), max |phi_bar - phi| = {worst_angle:.1e}",
               samples=ncam * nphi * rr.size)   # the points along the rays
    cr = UnifiedCamera.hyperbolic(2.0, 1.0, 0.5)
    g1, g2 = float(cr.g(1.0)), float(cr.g(2.0))
    rb, pb = cr.image_polar(np.array([0.0, 0.0]), np.array([1.0, 2.0]))
    out.evidence["reversed_case"] = {"camera": "printed hyperbolic d = 1, d_fv = 2, a = 0.5", "xi_plus_psi": cr.k, "g(1)": g1, "g(2)": g2,
                                     "image radius (1, 2)": rb.tolist(), "phi_bar (phi = 0)": pb.tolist()}
    out.erratum(
        kind="hypothesis", location="Proposition 4",
        printed="r_bar_1 < r_bar_2 iff r_1 < r_2 (with p_bar = (r_bar, phi))", derived="holds iff xi + psi > 0",
        detail=(f"with the printed hyperbolic entry d = 1, d_fv = 2 (xi + psi = {cr.k:.4f}): g(1) = {g1:.5f} > g(2) = {g2:.5f}, and the true "
                f"image of (0, 1), (0, 2) lies at phi_bar = {pb[0]:.4f} (not phi = 0) with radii {rb[0]:.5f} < {rb[1]:.5f}."),
    )
    return out


# ---------------------------------------------------------------------------------------------
def _image_controls(cam: UnifiedCamera, surf: SingularSurfaces, xb, yb, vp: float):
    """Region class and wheel speeds from image coordinates alone: compare r_bar with the image boundary radii g(r_b(phi_bar))."""
    rb = np.hypot(xb, yb)
    ph1 = np.arctan2(np.abs(xb), np.abs(yb))
    gl = float(np.abs(cam.g(surf.l)))
    g = lambda rad: np.abs(cam.g(rad))  # noqa: E731
    straight = np.zeros(rb.shape, bool)
    ts = ph1 <= surf.phi_TS                     # the TS/BS junction X(S) is on the TS: it rotates, as in classify
    if ts.any():
        straight[ts] = rb[ts] < g(surf.ts_radius(ph1[ts]))
    bs = (ph1 > surf.phi_TS) & (ph1 <= surf.usable_part_angle)
    if bs.any():
        straight[bs] = rb[bs] <= g(surf.barrier_radius(ph1[bs]))
    axis_y = xb == 0
    straight[axis_y] = True                     # the y-axis: Region I segment Y or the US, both straight
    cls = np.where(straight, 1, 3)
    cls = np.where((yb == 0) & (xb != 0), 4, cls)
    cls = np.where(rb <= gl, 0, cls)
    u1 = np.where(cls == 1, vp, np.where(cls == 3, vp, np.nan))
    u2 = np.where(cls == 1, vp, np.where(cls == 3, -vp, np.nan))
    sw = xb < 0                                 # x -> -x swaps the wheels; y -> -y negates both
    u1, u2 = np.where(sw, u2, u1), np.where(sw, u1, u2)
    ng = yb < 0
    return cls, np.where(ng, -u1, u1), np.where(ng, -u2, u2)


claim("commutative-diagram", "Congruent strategies", "Sec. 6.4",
      "pi_Im o pi = pi_RS.", SEC6, depends=("theorem-3",), requires_capture=True,
      methods=("boundary-images", "image-law-vs-partition", "reduction-certificate"),
      certifying=("reduction-certificate",), expected=Status.CERTIFIED, sampled=("boundary-images", "image-law-vs-partition"),
      expected_reason=("Theorem 3's reduction for each of the check's 14 camera tables (xi + psi > 0 exactly) and the certified "
                       "polar description; boundary images and the image law on dense states are cross-checks"),
      scope={"theorem-5-extra-roots": (
          "pi_RS is the time-optimal partition of Sec. 4 (the toolkit's classifier), not the law of [17] as printed in "
          "Theorem 5, which differs from it in the wedge phi < phi*: the diagram is certified for the partition's law; "
          "with Theorem 5's printed law it fails in that wedge")},
      cost=13, expect="boundary-images=verified image-law-vs-partition=verified reduction-certificate=certified",
      samples="boundary-images=268800|quick=67200 image-law-vs-partition=8400000|quick=840000")


@check("commutative-diagram")
def commutative_diagram(ctx: Context) -> Outcome:
    """Camera side of Sec. 6.4: pi maps each region boundary onto r_bar = g(r_b(phi)), and the image law equals the partition's."""
    out = Outcome()
    p = ctx.params
    surf = SingularSurfaces.from_params(p)
    part = Partition.from_params(p)
    curves = surf.curves(n=ctx.samples(400, 100))
    rng = np.random.default_rng(ctx.seed)
    n = ctx.samples(200000, 20000)
    ext = 4 * surf.y_c
    worst_curve, mism, near_total, total, curve_points = 0.0, 0, 0, 0, 0
    per_cam = []
    cams = cameras(corrected=False) + [lab_c for lab_c in cameras(corrected=True) if "hyperbolic" in lab_c[0]]
    for lab, cam in cams:
        for _key, segs in curves.items():
            for cx, cy in segs:
                rb, pb = cam.image_polar(cx, cy)
                rr = np.hypot(cx, cy)
                e_r = np.abs(rb - cam.g(rr)) / max(1.0, float(np.max(np.abs(cam.g(rr)))))
                e_p = np.abs(np.angle(np.exp(1j * (pb - np.arctan2(cx, cy)))))
                worst_curve = max(worst_curve, float(np.max(e_r)), float(np.max(e_p)))
                curve_points += int(np.size(cx))
        x = rng.uniform(-ext, ext, n)
        y = rng.uniform(-ext, ext, n)
        x[: n // 50] = 0.0
        y[n // 50: n // 25] = 0.0
        c = part.classify(x, y)
        xb, yb = cam.project_state(x, y)
        cls, u1, u2 = _image_controls(cam, surf, xb, yb, p.Vp_max)
        ref = np.select([c.region == Region.CAPTURED, (c.region == Region.REGION_I) | (c.region == Region.US), c.region == Region.ROTATE,
                         c.region == Region.DS], [0, 1, 3, 4], -1)
        same_u = ((np.isnan(u1) & np.isnan(c.u1)) | (u1 == c.u1)) & ((np.isnan(u2) & np.isnan(c.u2)) | (u2 == c.u2))
        bad = ~((cls == ref) & same_u)
        near = c.near_boundary
        # a state within 1e-9 (relative) of a boundary in the image may fall either side after projection rounding
        mism += int(np.sum(bad & ~near))
        near_total += int(np.sum(bad & near))
        total += n
        per_cam.append({"camera": lab, "disagree_away_from_boundaries": int(np.sum(bad & ~near)), "disagree_on_boundaries": int(np.sum(bad & near))})
    out.evidence["per_camera"] = per_cam
    out.evidence["boundary_image_max_error"] = worst_curve
    out.method("boundary-images", Status.VERIFIED if worst_curve < 1e-12 else Status.FAILED,
               f"{len(cams)} cameras: every point of UP, TS, BS, US, DS (4 quadrants) maps to r_bar = g(r), phi_bar = phi; max error {worst_curve:.1e}",
               samples=curve_points)
    out.method("image-law-vs-partition", Status.VERIFIED if mism == 0 else Status.REFUTED,
               f"{total} states over {len(cams)} cameras: region class and (u1, u2) from the image (r_bar vs g(r_TS(phi_bar)), "
               f"g(r_B(phi_bar)), g(l); quadrant from the image signs) equal Partition.classify at every state away from the "
               f"boundaries ({mism} disagreements; {near_total} on floating-point boundaries)",
               samples=total - near_total)   # the disagreements on floating-point boundaries are not counted, nor their states
    # the reflected case: the printed hyperbolic entry with xi + psi < 0 gives the wrong controls in image quadrants
    cr = UnifiedCamera.hyperbolic(2.0, 1.0, 0.5)
    x = rng.uniform(-ext, ext, 20000)
    y = rng.uniform(-ext, ext, 20000)
    c = part.classify(x, y)
    xb, yb = cr.project_state(x, y)
    cls, u1, u2 = _image_controls(cr, surf, xb, yb, p.Vp_max)
    live = ~np.isnan(c.u1)
    frac = float(np.mean((u1[live] != c.u1[live]) | (u2[live] != c.u2[live])))
    out.evidence["printed_hyperbolic_d1_dfv2"] = {"xi_plus_psi": cr.k, "fraction_of_states_with_wrong_controls": frac,
                                                  "note": ("the image is reflected through the centre: the region class is right (point symmetry) and the controls are those of (-x, -y), i.e. (-u2, -u1): the same rotation in R_R, straight backwards instead of forwards in R_S")}
    _reduction_certificate(out, ctx)
    return out


def _camera_ks() -> dict[str, sp.Expr]:
    """The exact ``xi + psi`` of every camera of :func:`cameras` used by commutative-diagram (the table at the rational
    ``d``, ``d_fv``; the height ``a`` does not enter): printed parabolic and hyperbolic (``d_fv < 1``), corrected hyperbolic."""
    q = sp.nsimplify
    out = {}
    for f in PARABOLIC:
        xi_e, psi_e = printed_entry("parabolic")
        out[f"parabolic d_fv={f} d=0.3"] = sp.simplify((xi_e + psi_e).subs({d_sym: q("0.3"), d_fv_sym: q(str(f))}))
    for d, p in HYPERBOLIC:
        if p < 1:
            for lab, (xi_e, psi_e) in (("", printed_entry("hyperbolic")), (" (corrected psi)", corrected_table()["hyperbolic"])):
                out[f"hyperbolic d={d} d_fv={p}{lab}"] = sp.simplify((xi_e + psi_e).subs({d_sym: q(str(d)), d_fv_sym: q(str(p))}))
    return out


def _reduction_certificate(out: Outcome, ctx: Context) -> None:
    """commutative-diagram's reduction-certificate: pi_Im o pi = pi_RS through Theorem 3's reduction and the polar certificate.

    The image law of this check (:func:`_image_controls`) compares ``r_bar`` with ``g(r_TS(phi_bar))`` (strict, on
    ``[0, phi_TS]``), ``g(r_B(phi_bar))`` (non-strict, on ``(phi_TS, S]``) and ``g(l)``, and reads the quadrant from the
    image signs: with Lemma 3 and Proposition 3 (``g`` strictly increasing, ``phi_bar = phi``, signs kept) for every
    camera with ``xi + psi > 0`` it is the polar description composed with the projection, and the polar description
    is ``Partition.classify`` (:func:`verify.paper.certify.partition.polar_description_certificate`).
    """
    ks = _camera_ks()
    facts = image_law_reduction(ks)
    pc = polar_description_certificate(ctx.params)
    bad = [k for k, v in facts.items() if not v]
    rec = as_record(pc, "reduction-certificate")
    rec["statement"] = (f"pi_Im o pi = pi_RS for the {len(ks)} camera tables of this check (Lemma 3, Proposition 3, xi + psi > 0: "
                        "exact), through the polar description: " + pc["statement"])
    if bad:
        rec["verdict"], rec["reason"] = "undecided", f"not proved: {'; '.join(bad)}"
    add_certificate(out.evidence, rec)
    out.evidence["reduction_facts"] = {k: ("proved" if v else "not proved") for k, v in facts.items()}
    if bad or not pc["proven"]:
        st = Status.REFUTED if pc["verdict"] == "refuted" else Status.FAILED
        out.method("reduction-certificate", st, "not proven: " + "; ".join(
            ([f"not proved: {'; '.join(bad)}"] if bad else []) + ([pc["detail"]] if not pc["proven"] else [])))
        return
    out.method("reduction-certificate", Status.CERTIFIED,
               f"exact: for the {len(ks)} camera tables of this check (xi + psi > 0 exactly at their rational d, d_fv; "
               "z0 = -(a + d) < 0, 0 <= xi <= 1) Lemma 3 and Proposition 3 make the image law the polar description composed "
               "with the projection (r < r_TS iff g(r) < g(r_TS), r <= r_B iff g(r) <= g(r_B), r <= l iff g(r) <= g(l); "
               "phi_bar = phi; quadrant from the image signs), and the polar description is Partition.classify: "
               + pc["detail"] + ". So pi_Im o pi = pi_RS at every state (exact arithmetic)")


# ---------------------------------------------------------------------------------------------
def corrected_table() -> dict[str, tuple]:
    """The corrected Sec. 6.1 table in the symbols ``d``, ``d_fv``: the parabolic entry as printed, the hyperbolic
    entry ``(d/sqrt(d^2+4p^2), d(2p-1)/sqrt(d^2+4p^2))`` with ``p = d_fv`` a quarter of the latus rectum."""
    q = sp.sqrt(d_sym**2 + 4 * d_fv_sym**2)
    return {"parabolic": printed_entry("parabolic"), "hyperbolic": (d_sym / q, d_sym * (2 * d_fv_sym - 1) / q)}


def _exact_zero(expr, point: dict) -> bool | None:
    """``True`` if SymPy proves ``expr`` zero; ``False`` if it is nonzero at the rational ``point``; else ``None``."""
    if is_zero(expr):
        return True
    v = complex(sp.N(expr.subs(point), 30))
    return False if abs(v) > 1e-12 else None


def table_facts(table: dict[str, tuple]) -> dict[str, bool | None]:
    """Exact facts that ``table`` is the table of the ray-traced mirrors (the conventions of :func:`mirror_table`).

    Hyperbolic (pinhole at the second focus, focal length ``d``): ``xi`` equals the closed form ``xi_dp`` of
    :func:`verify.paper.image.mirrors.hyperbolic_closed_form` and ``xi + psi`` its ``K_dp`` at ``f_c = d``. Parabolic
    (orthographic, unit magnification): the mirror point ``rho (sin a, cos a)``, ``rho = 2f/(1 - cos a)``, lies on
    ``z = R^2/(4f) - f`` and its image radius ``rho sin a`` equals the unified image ``(xi+psi) sin a/(xi - cos a)``.
    """
    CF = hyperbolic_closed_form()
    al, _, _, fc, p_, d_ = CF["symbols"]
    ren = {d_sym: d_, d_fv_sym: p_}
    xh, ph = (sp.sympify(e).subs(ren) for e in table["hyperbolic"])
    pt = {d_: sp.Rational(3, 10), p_: sp.Rational(1, 10), al: sp.Rational(7, 10), fc: sp.Rational(3, 10)}
    f = sp.Symbol("f", positive=True)
    xp, pp = (sp.sympify(e).subs({d_fv_sym: f, d_sym: sp.Rational(3, 10)}) for e in table["parabolic"])
    rho = 2 * f / (1 - sp.cos(al))
    on_parabola = rho * sp.cos(al) - (rho * sp.sin(al)) ** 2 / (4 * f) + f
    image = rho * sp.sin(al) - (xp + pp) * sp.sin(al) / (xp - sp.cos(al))
    ppt = {f: sp.Rational(1, 10), al: sp.Rational(7, 10)}
    return {
        "the pinhole image of the hyperbolic mirror is K sin(a)/(xi - cos(a)) (closed form, exact)": is_zero(CF["identity_residual"]),
        "hyperbolic: xi = d/sqrt(d^2+4p^2) of the closed form": _exact_zero(sp.simplify(xh - CF["xi_dp"]), pt),
        "hyperbolic: xi + psi = K at focal length f_c = d": _exact_zero(sp.simplify(xh + ph - CF["K_dp"].subs(fc, d_)), pt),
        "parabolic: rho = 2f/(1 - cos a) lies on z = R^2/(4f) - f": _exact_zero(sp.simplify(on_parabola), ppt),
        "parabolic: the orthographic image rho sin a equals (xi+psi) sin a/(xi - cos a)": _exact_zero(sp.simplify(image), ppt),
    }


def table_traces(table: dict[str, tuple], rng: np.random.Generator, n: int) -> tuple[list[dict], bool]:
    """Ray-trace every mirror of :data:`PARABOLIC` and :data:`HYPERBOLIC` (``d_fv = p``) and fit the unified model with
    ``table``'s ``(xi, psi)``: rows and whether every fit reproduces the trace with scale 1 (:data:`RESIDUAL_TOL`)."""
    ent = {k: sp.lambdify((d_sym, d_fv_sym), list(v), "math") for k, v in table.items()}
    rows, ok_all = [], True
    cases = [("parabolic", ParabolicMirror(f), 0.3, f) for f in PARABOLIC]
    cases += [("hyperbolic", HyperbolicMirror.from_table(d, p), d, p) for d, p in HYPERBOLIC]
    for kind, m, d, p in cases:
        P = world_points(rng, m, [-(a + d) for a in HEIGHTS], n)
        xi_, psi_ = ent[kind](d, p)
        tr, ok, s, rel, mx = _trace_compare(m, P, xi_, psi_)
        good = bool(ok.all()) and rel < RESIDUAL_TOL and abs(s - 1) < 1e-9
        ok_all &= good
        rows.append({"mirror": kind, "d": d, "d_fv": p, "xi": xi_, "psi": psi_, "points": int(ok.sum()), "scale": s,
                     "rel_residual": rel, "max_rel_error": mx, "reproduced": good})
    return rows, ok_all


claim("mirror-table-corrected", "Mirror parameters (xi, psi), corrected", "Sec. 6.1, table",
      "With d_fv read as p = b^2/(2a) (a quarter of the latus rectum) for the hyperbolic mirror, the hyperbolic entry "
      "(xi, psi) = (d/sqrt(d^2+4p^2), d(2p-1)/sqrt(d^2+4p^2)) (the printed psi with the sign of 2 d_fv - 1 flipped) and "
      "the parabolic entry (1, 2 d_fv - 1) as printed are the unified-model parameters of the mirrors (pinhole at the "
      "second focus with focal length d; orthographic camera), for every d > 0, d_fv > 0.",
      CORRECTED, depends=("observation-6-1",), methods=("sympy-closed-form", "ray-trace"), expected=Status.CERTIFIED,
      certifying=("sympy-closed-form",), corrects="mirror-table", sampled=("ray-trace",),
      expected_reason=("SymPy proves both entries from the mirrors' closed forms (exact); ray traces of 6 + 6 mirrors "
                       "reproduce them with scale 1 as a cross-check"),
      expect="sympy-closed-form=certified ray-trace=verified",
      samples="ray-trace=25406|quick=6322")


@check("mirror-table-corrected")
def mirror_table_corrected(ctx: Context) -> Outcome:
    """The corrected table: SymPy proves both entries from the mirrors' closed forms; ray traces cross-check them."""
    out = Outcome()
    table = corrected_table()
    out.evidence["table"] = {k: [str(e) for e in v] for k, v in table.items()}
    out.evidence["conventions"] = ("d_fv = p = b^2/(2a) (a quarter of the latus rectum) for the hyperbolic mirror, the "
                                   "focus-to-vertex distance f for the parabolic one; hyperbolic: pinhole at the second focus, "
                                   "focal length d; parabolic: orthographic, unit magnification (as mirror-table)")
    facts_method(out, "sympy-closed-form", table_facts(table),
                 "the corrected hyperbolic entry and the printed parabolic entry are the mirrors' unified-model parameters")
    rows, ok = table_traces(table, np.random.default_rng(ctx.seed), ctx.samples(600, 150))
    out.evidence["cases"] = rows
    worst = max(r["rel_residual"] for r in rows)
    out.method("ray-trace", Status.VERIFIED if ok else Status.REFUTED,
               f"{len(PARABOLIC)} parabolic and {len(HYPERBOLIC)} hyperbolic mirrors (d_fv up to 2, past the printed entry's "
               f"zero at d_fv = 1) x {len(HEIGHTS)} heights + 3-D points: the table reproduces the ray trace with scale 1, worst "
               f"relative residual {worst:.1e} (tolerance {RESIDUAL_TOL:g}; the trace itself is exact to about 1e-12)"
               + ("" if ok else ": NOT reproduced for " + str([(r["mirror"], r["d"], r["d_fv"]) for r in rows if not r["reproduced"]])),
               samples=sum(r["points"] for r in rows))
    return out

"""Section 6 checks of the image-based strategy (issue 6): theorem-3 and image-robustness.

``theorem-3``: the image law of :mod:`verify.paper.image.strategy` (decided from ``(x_bar, y_bar)`` only) against
:meth:`Partition.classify` on dense random states and on states ``1e-9`` beside every boundary, for a
parabolic and a hyperbolic camera of the printed table with ``xi + psi > 0``; the reduction of the
theorem to Lemma 3, Proposition 3 and the polar description of the partition; the closed loop.
``image-robustness``: the cost of one decision, misclassification under pixel noise, and the
closed-loop cost of pixel noise (exact simulator; a FIXED-STEP loop for the pursuers with memory). Both claims that
run the fixed-step loop compare it with the exact simulator on the same players where both apply
(``fixed-step-vs-exact``, :func:`fixed_step_vs_exact`).
"""
from __future__ import annotations

import math

import numpy as np
import sympy as sp
from scipy.spatial import cKDTree

from derivations import printed
from derivations.symbols import d as d_sym, d_fv as dfv_sym
from verify.paper.game.partition import Partition
from verify.paper.game.play import Match, rotation_limited_hold, simulate_matches
from verify.paper.game.play.motion import pose, reduced, wheel_motion
from verify.paper.game.play.sampled import _RK4Holds
from verify.paper.game.strategies import EvaderStrategy, PartitionStrategy
from verify.paper.image.strategy import (REALISTIC_MIRRORS, Camera, HysteresisImagePursuer, ImageStrategy, NoisyImagePursuer,
                              fixed_step_play_many, mirror_camera)
from verify.core import Context, Outcome, Status, check
from verify.paper.claims._spec import CORRECTED, SEC6, claim
from verify.core.timing import measure   # the one timing helper (shared with verify.paper.bench)
from verify.paper.claims._common import witness_float
from verify.paper.certify.partition import BOX_WIDTH, as_record, image_law_reduction, parameter_box, polar_description_box_certificate, polar_description_certificate
from verify.paper.certify.stall import us_band_certificate
from verify.paper.image.occlusion import detection_schedule, seven_point_frame_probability
from verify.prover.record import add_certificate

__all__ = ["PIXELS_ACROSS", "boundary_states", "compare_laws", "fixed_step_vs_exact"]

#: the image of the horizon (radius (xi+psi)/xi) spans this many pixels: a 1000 px wide omnidirectional image
PIXELS_ACROSS = 500
#: the offset from every boundary at which equality is required (a disagreement there is a counterexample)
OFFSET = 1e-9
#: smaller offsets, reported as diagnostics (floating point may make them ambiguous)
DIAG_OFFSETS = (1e-11, 1e-13, 1e-15, 0.0)


def boundary_states(part: Partition, n: int, delta: float, extent: float | None = None) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """States ``delta`` beside every boundary of ``part`` (both sides, all four quadrants), keyed by boundary.

    TS and BS points (Eq. (9), Lemma 7) and the capture circle are offset radially by ``+-delta``; the
    rays ``phi = phi_TS`` and ``phi = S`` angularly by ``+-delta/r``; the y-axis (segment Y and US) and the
    x-axis (DS) by ``+-delta`` across the axis; the US end ``(0, y_c)`` along the axis.
    """
    S = part.surfaces
    extent = 4 * S.y_c if extent is None else extent
    out = {}
    tx, ty = S.transition_surface(np.linspace(S.s_c, S.usable_part_angle, n)[1:-1])
    bx = np.linspace(S.bup[0], S.barrier_end[0], n)[1:-1]
    by = np.linspace(S.bup[1], S.barrier_end[1], n)[1:-1]
    a = np.linspace(0, math.pi / 2, n)[1:-1]
    cx, cy = S.l * np.sin(a), S.l * np.cos(a)
    for name, (px, py) in {"TS": (tx, ty), "BS": (bx, by), "capture_circle": (cx, cy)}.items():
        rr = np.hypot(px, py)
        f = np.concatenate([1 + delta / rr, 1 - delta / rr])
        out[name] = (np.tile(px, 2) * f, np.tile(py, 2) * f)
    rr = np.linspace(S.l * 1.001, extent, n)
    for name, ang in {"ray_phi_TS": S.phi_TS, "ray_S": S.usable_part_angle}.items():
        A = np.concatenate([ang + delta / rr, ang - delta / rr])
        R = np.tile(rr, 2)
        out[name] = (R * np.sin(A), R * np.cos(A))
    t = np.linspace(S.l * 1.001, extent, n)
    out["y_axis"] = (np.concatenate([np.full(n, delta), np.full(n, -delta)]), np.tile(t, 2))
    out["x_axis"] = (np.tile(t, 2), np.concatenate([np.full(n, delta), np.full(n, -delta)]))
    out["US_end"] = (np.zeros(2), np.array([S.y_c + delta, S.y_c - delta]))
    for k, (x, y) in out.items():
        out[k] = (np.concatenate([x, -x, -x, x]), np.concatenate([y, y, -y, -y]))
    return out


def compare_laws(strategy: ImageStrategy, camera: Camera, x, y, part: Partition | None = None) -> dict:
    """Project ``(x, y)`` through ``camera``, decide with ``strategy``; compare with ``classify``: counts and examples."""
    part = strategy.partition if part is None else part
    xb, yb = camera.project_state(x, y)
    d = strategy.decide(xb, yb)
    c = part.classify(x, y)
    same_u = ((d.u1 == c.u1) | (np.isnan(d.u1) & np.isnan(c.u1))) & ((d.u2 == c.u2) | (np.isnan(d.u2) & np.isnan(c.u2)))
    bad = ~(same_u & (d.region == c.region))
    idx = np.flatnonzero(bad)
    ex = [{"x": float(x[i]), "y": float(y[i]), "x_bar": float(xb[i]), "y_bar": float(yb[i]),
           "image_region": int(d.region[i]), "state_region": int(c.region[i]),
           "image_u": [float(d.u1[i]), float(d.u2[i])], "state_u": [float(c.u1[i]), float(c.u2[i])],
           "classifier_near_boundary": bool(c.near_boundary[i])} for i in idx[:10]]
    return {"states": int(np.size(x)), "disagreements": int(bad.sum()),
            "control_disagreements": int((~same_u).sum()),
            "near_boundary_disagreements": int((bad & c.near_boundary).sum()),
            "exact_fallbacks": int(d.exact_fallback), "examples": ex}


def _random_states(rng, n: int, r_max: float):
    r = r_max * np.sqrt(rng.random(n))
    ph = rng.uniform(-math.pi, math.pi, n)
    return r * np.sin(ph), r * np.cos(ph)


def _cameras():
    out = {}
    for name, m in REALISTIC_MIRRORS.items():
        out[name] = (m, mirror_camera(**m))
    return out


def _k_exact(m: dict):
    xi_e, psi_e = printed.mirror_table()[m["kind"]]
    sub = {d_sym: sp.nsimplify(m["d"]), dfv_sym: sp.nsimplify(m["d_fv"])}
    return sp.nsimplify(sp.simplify((xi_e + psi_e).subs(sub)))


#: how far outside the capture circle (relative) an image law's "captured" still counts as capture: the projection
#: rounds |q| = l (1 + 2e-16) onto g(l) (p08, parabolic mirror); a thousand ulps is far below any play's resolution
CIRCLE_RTOL = 1e-13


def _image_endings(play, l: float) -> tuple[np.ndarray, np.ndarray, int]:
    """A play of an image law: ``(endings, capture times, how many games the law ended on the circle)``.

    The image law returns no control once the image says captured; where that happens within :data:`CIRCLE_RTOL` of
    the capture circle the simulator's ``undefined`` is the capture, at ``t_end``.
    """
    at_circle = (play.ended_by == "undefined") & (np.hypot(play.x_end, play.y_end) <= l * (1 + CIRCLE_RTOL))
    return (np.where(at_circle, "captured", play.ended_by), np.where(at_circle, play.t_end, play.capture_time),
            int(at_circle.sum()))


# ----- Theorem 3 --------------------------------------------------------------------------------------
def _polar_certificate_methods(out: Outcome, ctx: Context) -> None:
    """theorem-3's polar-description-certificate (at the run's parameters) and polar-description-parameter-box."""
    pc = polar_description_certificate(ctx.params)
    out.evidence["polar_description_certificate"] = {k: v for k, v in pc.items() if k != "detail"}
    add_certificate(out.evidence, as_record(pc, "polar-description-certificate"))
    st = {"proven": Status.CERTIFIED, "refuted": Status.REFUTED}.get(pc["verdict"], Status.FAILED)
    out.method("polar-description-certificate", st,
               pc["detail"] + (". With reduction: image law = polar description = partition, so Theorem 3 holds at "
                               "every state (exact arithmetic)" if pc["proven"] else ""))
    rv, rd = parameter_box(ctx.params, ctx.pick(BOX_WIDTH["default"], quick=BOX_WIDTH["quick"], thorough=BOX_WIDTH["thorough"]))
    bc = polar_description_box_certificate(rv, rd)
    out.evidence["polar_description_parameter_box"] = {k: v for k, v in bc.items() if k != "detail"}
    add_certificate(out.evidence, as_record(bc, "polar-description-parameter-box"))
    if bc["proven"]:
        out.method("polar-description-parameter-box", Status.CERTIFIED,
                   bc["detail"] + " (with the reduction, which holds for any parameters: Theorem 3 over the box)")
    else:
        out.method("polar-description-parameter-box", Status.SKIPPED, f"not proven over the box: {bc['detail']}")


#: the largest fraction of the random states whose image-law decision falls back from the table to the exact
#: bisection (measured 0 of 100192 per mirror at --quick): a table band grown wide would make every decision exact
MAX_RANDOM_FALLBACK = 0.01
#: the table against the exact boundary, in table errors: linear interpolation's error peaks at the cell midpoints,
#: where ``table_error`` is measured (it varies from cell to cell with g''; measured worst 0.98), and the decision's
#: band is 4 of them; a table off by more than this is not the table the band was sized for
TABLE_TOL = 2.0


def table_vs_exact(st: ImageStrategy, n: int, seed: int) -> dict:
    """The image law's fast boundary (the ``g(r_TS(phi))`` table) against the exact one (bisection of Eq. (9)) at ``n``
    random angles in ``[0, phi_TS]``: the decision's exact fallback is right only where the table is within
    ``table_band`` of the exact boundary (a wider error is a decision the fallback does not see). ``worst`` is
    ``max |table - exact|``, also in units of ``table_error`` (the midpoint error linear interpolation peaks at);
    ``within_tolerance``: at most :data:`TABLE_TOL` of them."""
    ph = np.random.default_rng([seed, 27, 3]).uniform(0.0, st.phi_TS, n)
    worst = float(np.max(np.abs(st.ts_image_radius(ph, exact=False) - st.ts_image_radius(ph, exact=True))))
    return {"angles": int(n), "worst": worst, "worst_over_table_error": worst / st.table_error if st.table_error else None,
            "table_error": st.table_error, "table_band": st.table_band, "within_band": bool(worst <= st.table_band),
            "within_tolerance": bool(worst <= TABLE_TOL * st.table_error)}


claim("theorem-3", "The image-based control law", "Theorem 3",
      "The image-space controls equal the state-space controls at every state.",
      SEC6, depends=("proposition-4", "lemma-4", "lemma-11", "theorem-5"), requires_capture=True,
      methods=("dense-sampling", "polar-description", "reduction", "detects-wrong-camera", "closed-loop",
               "polar-description-certificate", "polar-description-parameter-box", "table-vs-exact-boundary"),
      certifying=("reduction", "polar-description-certificate"), expected=Status.CERTIFIED,
      expected_reason=("the image law is the polar description composed with g (exact: Lemma 3, Proposition 3, xi + psi > 0), "
                       "and the polar description is Partition.classify in exact arithmetic (exact identities, one Arb "
                       "inequality; min R_phi = r_TS by the TS segment certificate); dense, boundary and closed-loop sampling "
                       "cross-check it"),
      general=True, cost=15, sampled=("dense-sampling", "polar-description", "detects-wrong-camera", "closed-loop",
                                      "table-vs-exact-boundary"),
      expect="dense-sampling=verified polar-description=verified reduction=certified detects-wrong-camera=verified "
             "closed-loop=verified polar-description-certificate=certified polar-description-parameter-box=certified "
             "table-vs-exact-boundary=verified",
      samples="dense-sampling=4240218|quick=424218 polar-description=2119960|quick=211960 detects-wrong-camera=200000|quick=40000 closed-loop=32|quick=12 "
              "table-vs-exact-boundary=8192|quick=2048")


@check("theorem-3")
def theorem_3(ctx: Context) -> Outcome:
    """Image law = state law: dense and boundary sampling for both mirrors, the reduction, the closed loop."""
    from verify.paper.figures import image_partition_figure  # lazy: the figures load matplotlib
    out = Outcome()
    p = ctx.params
    part = Partition.from_params(p)
    S = part.surfaces
    n_rand = ctx.samples(10 ** 6, 10 ** 5)
    n_bd = ctx.samples(20000, 2000)
    rng = np.random.default_rng(ctx.seed)
    r_max = 4 * S.y_c
    cams = _cameras()
    per_mirror, counter, diag, flagged, tables = {}, 0, {}, 0, {}
    for name, (m, cam) in cams.items():
        st = ImageStrategy(p, cam)
        tables[name] = table_vs_exact(st, ctx.samples(4096, 1024), ctx.seed)
        x, y = _random_states(rng, n_rand, r_max)
        # exact axis and circle states too
        x = np.concatenate([x, np.zeros(64), np.linspace(-r_max, r_max, 64), S.l * np.sin(np.linspace(0, 6.28, 64))])
        y = np.concatenate([y, np.linspace(-r_max, r_max, 64), np.zeros(64), S.l * np.cos(np.linspace(0, 6.28, 64))])
        rows = {"random": compare_laws(st, cam, x, y, part)}
        for bname, (bx, by) in boundary_states(part, n_bd, OFFSET).items():
            rows[f"{bname}+-{OFFSET:g}"] = compare_laws(st, cam, bx, by, part)
        total = sum(v["states"] for v in rows.values())
        bad = sum(v["disagreements"] - v["near_boundary_disagreements"] for v in rows.values())
        flagged += sum(v["near_boundary_disagreements"] for v in rows.values())
        counter += bad
        dg = {}
        for delta in DIAG_OFFSETS:
            acc = {"states": 0, "disagreements": 0, "near_boundary_disagreements": 0}
            for bx, by in boundary_states(part, max(n_bd // 10, 50), delta).values():
                c = compare_laws(st, cam, bx, by, part)
                for k in acc:
                    acc[k] += c[k]
            dg[f"{delta:g}"] = acc
        diag[name] = dg
        per_mirror[name] = {"mirror": m, "xi": cam.xi, "psi": cam.psi, "z0": cam.z0, "xi_plus_psi": cam.k,
                            "xi_plus_psi_exact": str(_k_exact(m)), "table_error": st.table_error,
                            "table_band": st.table_band, "states": total, "counterexamples": bad, "rows": rows}
    out.evidence["per_mirror"] = per_mirror
    out.evidence["diagnostic_offsets"] = diag
    tot = sum(v["states"] for v in per_mirror.values())
    closest = min([OFFSET] + [float(k) for dg in diag.values() for k, v in dg.items()
                              if v["disagreements"] == 0 and float(k) > 0])
    amb = {n: [k for k, v in dg.items() if v["disagreements"]] for n, dg in diag.items()}
    out.evidence["equality_verified_down_to_offset"] = closest
    out.evidence["ambiguous_offsets"] = amb
    out.method("dense-sampling", Status.VERIFIED if counter == 0 else Status.REFUTED,
               f"{tot} states over both mirrors ({n_rand} random per mirror, r <= {r_max:.3g}, all quadrants, plus "
               f"{OFFSET:g} beside the TS, BS, capture circle, rays phi_TS and S, both axes and the US end): "
               f"{counter} disagreements in region or (u1, u2) ({flagged} more on states placed exactly on the capture "
               "circle or an axis, each flagged near_boundary by the classifier: rounding decides their side, not counted); "
               "equality also holds at every boundary offset down to "
               f"{closest:g}; offsets with disagreements (floating-point ambiguous, not counted): {amb}",
               samples=tot - flagged)   # the flagged states' disagreements are not counted, so neither are they
    # the fast path (the table) against its fallback (the exact boundary), and how often the fallback fired
    fired = {n: {k: [v["exact_fallbacks"], v["states"]] for k, v in pm["rows"].items()} for n, pm in per_mirror.items()}
    rand = max(f["random"][0] / max(f["random"][1], 1) for f in fired.values())
    ts_row = f"TS+-{OFFSET:g}"
    beside = min(f[ts_row][0] / max(f[ts_row][1], 1) for f in fired.values() if ts_row in f) if fired else 0.0
    out.evidence["table_vs_exact"] = {"per_mirror": tables, "exact_fallbacks_per_row": fired,
                                      "max_random_fallback_fraction": MAX_RANDOM_FALLBACK}
    ok_tab, ok_rate = all(t["within_tolerance"] for t in tables.values()), rand <= MAX_RANDOM_FALLBACK
    out.method("table-vs-exact-boundary", Status.VERIFIED if ok_tab and ok_rate else Status.FAILED,
               "the image law's g(r_TS) table against the exact boundary at "
               + ", ".join(f"{t['angles']} random angles ({n}: worst {t['worst']:.2g} = {t['worst_over_table_error']:.3g} "
                           f"table errors, tolerance {TABLE_TOL:g}, band {t['table_band']:.2g})" for n, t in tables.items())
               + f"; the exact fallback fired on {rand:.2%} of the random states at most (at most {MAX_RANDOM_FALLBACK:.0%}) and "
               f"on {beside:.1%} at least of the states {OFFSET:g} beside the TS (those decisions rest on the exact boundary)"
               + ("" if ok_tab else ": the table disagrees with the exact boundary (beyond the band, decisions "
                                    "outside it are wrong where no sampled state lies)")
               + ("" if ok_rate else ": the fallback fires on too many random states"),
               samples=sum(t["angles"] for t in tables.values()))
    # the polar description of the partition against classify: the identity camera (xi = 0, psi = 1, z0 = -1: g(r) = r)
    ident = Camera(0.0, 1.0, -1.0)
    st_id = ImageStrategy(p, ident)
    x, y = _random_states(rng, n_rand, r_max)
    pol = {"random": compare_laws(st_id, ident, x, y, part)}
    for bname, (bx, by) in boundary_states(part, n_bd, OFFSET).items():
        pol[bname] = compare_laws(st_id, ident, bx, by, part)
    pbad = sum(v["disagreements"] for v in pol.values())
    out.evidence["polar_description"] = {
        "statement": ("quadrant I, r > l: straight iff (0 < phi <= phi_TS and r < r_TS(phi)) or (phi_TS < phi <= S and "
                      "r <= r_B(phi)); phi = 0: straight (US beyond y_c); phi = pi/2: DS; else rotate"),
        "rows": {k: {kk: v[kk] for kk in ("states", "disagreements")} for k, v in pol.items()}}
    out.method("polar-description", Status.VERIFIED if pbad == 0 else Status.REFUTED,
               f"the polar description (with r_TS by bisection of Eq. (9), r_B of (A.3)) equals Partition.classify on "
               f"{sum(v['states'] for v in pol.values())} states (random and {OFFSET:g} beside every boundary): {pbad} "
               "disagreements. This replaces Lemma 4 / Theorem 5's printed sign test (theorem-5 is refuted here: the "
               "printed test is wrong on a wedge above the TS), so the reduction rests on the geometric partition",
               samples=sum(v["states"] for v in pol.values()))
    # the reduction certificate
    ks = {n: _k_exact(m) for n, (m, _) in cams.items()}
    facts = image_law_reduction(ks)
    out.evidence["reduction_facts"] = {k: ("proved" if v else "not proved") for k, v in facts.items()}
    out.evidence["reduction_argument"] = (
        "The law compares r_bar = g(r) with g(r_TS(phi_bar)) (strict), g(r_B(phi_bar)) (non-strict), g(l) and g(y_c), and "
        "reads the quadrant from the signs of x_bar, y_bar. With phi_bar = phi, equal signs (lambda > 0) and g strictly "
        "increasing, r < r_TS(phi) iff g(r) < g(r_TS(phi)), r <= r_B(phi) iff g(r) <= g(r_B(phi)), r <= l iff g(r) <= g(l), "
        "y >= y_c iff g(y) >= g(y_c), x = 0 iff x_bar = 0: so the law is the polar description of the partition, in exact "
        "arithmetic, for every state. Theorem 3 is thereby reduced to the polar description, which "
        "polar-description-certificate proves equal to Partition.classify (exact arithmetic; polar-description is its "
        "floating-point cross-check). Ingredients: lemma-3 and proposition-3 (certified symbolically in this toolkit; "
        "re-proved above).")
    ok = all(facts.values())
    out.method("reduction", Status.CERTIFIED if ok else Status.FAILED,
               "exact: Lemma 3 (g' has the sign of xi + psi), Proposition 3 (lambda > 0, so phi_bar = phi and the quadrant "
               "is kept) and xi + psi > 0 for both cameras imply that the image law is the polar description of the partition "
               "(boundaries compared through the strictly increasing g); the polar description is the partition by "
               "polar-description-certificate"
               if ok else f"an ingredient is not proved: {[k for k, v in facts.items() if not v]}")
    _polar_certificate_methods(out, ctx)
    # sensitivity: a reflected camera (xi + psi < 0) and a mismatched one must be detected
    bad_cam = mirror_camera("hyperbolic", 1.0, 2.0, 1.2)
    x, y = _random_states(rng, ctx.samples(10 ** 5, 2 * 10 ** 4), r_max)
    neg = compare_laws(ImageStrategy(p, bad_cam, allow_negative=True), bad_cam, x, y, part)
    hyp, par = cams["hyperbolic"][1], cams["parabolic"][1]
    mis = compare_laws(ImageStrategy(p, par), hyp, x, y, part)
    sens = {"reflected_camera": {"xi": bad_cam.xi, "psi": bad_cam.psi, "xi_plus_psi": bad_cam.k,
                                 "states": neg["states"], "disagreements": neg["disagreements"]},
            "mismatched_camera": {"law": "parabolic", "projection": "hyperbolic", "states": mis["states"],
                                  "disagreements": mis["disagreements"]}}
    out.evidence["sensitivity"] = sens
    detected = neg["disagreements"] > 0 and mis["disagreements"] > 0
    out.method("detects-wrong-camera", Status.VERIFIED if detected else Status.FAILED,
               f"the same comparison with a reflected camera (printed hyperbolic, d = 1, d_fv = 2, xi + psi = {bad_cam.k:.3g} "
               f"< 0: outside the hypothesis, the recorded Lemma 3 erratum) disagrees on {neg['disagreements']}/{neg['states']} "
               f"states, with a law built for the parabolic camera but fed hyperbolic images on {mis['disagreements']}/"
               f"{mis['states']}: the check can fail", samples=neg["states"] + mis["states"])
    # closed loop: the image law as a pursuer in the exact simulator
    gam = EvaderStrategy(p, p.Ve_max)
    n_g = ctx.samples(16, 6)
    r0 = rng.uniform(1.1, 4.0, n_g) * p.l
    a0 = rng.uniform(-math.pi, math.pi, n_g)
    X, Y = r0 * np.sin(a0), r0 * np.cos(a0)
    ref, *gots = simulate_matches(p, [Match(PartitionStrategy(p, p.Ve_max), gam, X, Y)]
                                  + [Match(ImageStrategy(p, cam), gam, X, Y) for _, cam in cams.values()])
    loop = {}
    worst = 0.0
    for (name, _), got in zip(cams.items(), gots):
        ended, T_got, on_circle = _image_endings(got, p.l)
        same_end = bool(np.all(ended == ref.ended_by))
        dT = float(np.nanmax(np.abs(T_got - ref.capture_time))) if np.any(ref.captured) else 0.0
        worst = max(worst, dT if same_end else math.inf)
        loop[name] = {"games": n_g, "same_endings": same_end, "max_capture_time_difference": dT,
                      "captured_on_the_circle_by_the_image": on_circle,
                      "events_image": int(got.events.sum()), "events_state": int(ref.events.sum())}
    out.evidence["closed_loop"] = {"evader": "Gamma_P(Ve_max)", "starts": [[float(a), float(b)] for a, b in zip(X, Y)],
                                   "capture_time_state_law": ref.capture_time.tolist(), "per_mirror": loop}
    out.method("closed-loop", Status.VERIFIED if worst <= 1e-12 else Status.REFUTED,
               f"exact simulator, {n_g} games against Gamma_P(Ve_max) per mirror: the image law through the camera and the "
               f"state law give the same endings and capture times to {worst:.2g}"
               + (f" (the image law ended {sum(v['captured_on_the_circle_by_the_image'] for v in loop.values())} games "
                  f"by calling capture within {CIRCLE_RTOL:g} l of the circle, where the projection rounds |q| onto g(l): "
                  "counted as captured there)" if any(v["captured_on_the_circle_by_the_image"] for v in loop.values()) else "")
               + ("" if worst <= 1e-12 else ": the laws differ"), samples=sum(v["games"] for v in loop.values()))
    out.erratum(
        claim="theorem-3", kind="typo", location="proof of Theorem 3, case (2)",
        printed="there exists r_B such that (r_B, phi) in TS", derived="(r_B, phi) in BS (the barrier, Lemma 11)",
        detail="case (2) is about the barrier; the point (r_B(phi), phi) lies on the BS, not on the TS")
    out.erratum(
        claim="theorem-3", kind="notation", location="Theorem 3 (statement)",
        printed="phi in (0, phi_TS), [phi_TS, phi_B] (r_bar = g(r_B) unassigned), (phi_B, pi/2] rotate with r_bar >= g(l)",
        derived="the law must also fix r_bar = g(r_B) (the BS goes straight), phi = 0 (the y-axis: straight, US beyond g(y_c)), "
                "phi = pi/2 (the DS: randomized, not rotate) and r_bar = g(l) (captured)",
        detail=("the statement covers quadrant I up to measure-zero sets; the toolkit completes it with the conventions of "
                "Partition.classify, and needs phi = atan2(x, y) and xi + psi > 0 (recorded under proposition-3 and lemma-3)"))
    out.figures.append(ctx.save_figure(image_partition_figure(p, {n: c for n, (_, c) in cams.items()}), "theorem3_image_partition",
                                            caption="Theorem 3: the partition's boundaries in the image of each camera, with sampled evader detections coloured by the control the image law picks."))
    return out


# ----- image-robustness -------------------------------------------------------------------------------
#: the camera's frame rate in the closed loops (the noise is drawn once per frame, a miss lasts a frame)
FPS = 10.0
#: the frame rate of the cost reference: a decision is "cheap" when it takes under a thousandth of a frame period
COST_REFERENCE_FPS = 30.0
#: the drive-straight band around the US image and the hysteresis band of the modified law (pixels)
BAND_PX = 8.0
#: detection probabilities of the occlusion runs (independent misses; in bursts of mean BURST frames), and the
#: smallest ones the corrected statement claims capture for
MISS_LEVELS, BURST_LEVELS, BURST = (0.9, 0.7, 0.5, 0.3), (0.9, 0.7, 0.5), 5.0
CLAIMED_P_INDEPENDENT, CLAIMED_P_BURST = 0.5, 0.7
#: the noise levels (px) the corrected statement claims capture for with the band (16 px is reported beyond it)
BAND_NOISE_LEVELS, CLAIMED_SIGMA_PX = (0.0, 0.5, 2.0, 8.0, 16.0), 8.0


def _timeit(fn, min_seconds: float = 0.05, repeat: int = 3) -> float:
    """Best seconds per call of ``fn`` over ``repeat`` rounds of at least ``min_seconds`` (:func:`verify.core.timing.measure`).

    At the sample sizes used here a call of the timed functions takes from a few milliseconds (projection,
    classification) to about 0.25 s (the exact-TS decision), so a round of 50 ms holds one to about ten calls;
    the best of three rounds is reported (one round for the exact-TS decision, whose single call is long).
    """
    return measure(fn, min_seconds=min_seconds, repeat=repeat)


def _boundary_tree(st: ImageStrategy, n: int = 4000, extent: float | None = None):
    """A KD-tree of the image of every control boundary (TS, BS, capture circle, US, DS; all quadrants)."""
    S = st.surfaces
    extent = 8 * S.y_c if extent is None else extent
    cam = st.camera
    pts = []
    for name, curves in S.curves(n=n, extent=extent).items():
        if name == "UP":
            continue
        for cx, cy in curves:
            pts.append(np.stack(cam.project_state(cx, cy), axis=1))
    a = np.linspace(0, 2 * math.pi, 4 * n)
    pts.append(np.stack(cam.project_state(S.l * np.sin(a), S.l * np.cos(a)), axis=1))
    return cKDTree(np.concatenate(pts))


def decision_cost(ctx: Context, part: Partition, cams, rng) -> tuple[dict, Status, str]:
    """The cost of one decision (vectorized) against a stated reference: ``(evidence, status, detail)``.

    The reference is the linear solve alone of the seven-point estimate of [17]: the 1-D trifocal tensor has
    2 x 2 x 2 = 8 entries, seven correspondences give a 7 x 8 homogeneous system, solved by an SVD (per frame,
    batched). That is a LOWER bound on the estimate's cost (its pose extraction and the state reconstruction
    come on top), so it counts one way: an image law cheaper than it is cheaper than the estimate (``verified``
    with the frame budget below); an image law dearer than it decides nothing (``failed``). The second
    criterion: a decision takes under a thousandth of a frame period at :data:`COST_REFERENCE_FPS`.
    """
    p = ctx.params
    S = part.surfaces
    n = ctx.samples(10 ** 5, 2 * 10 ** 4)
    x, y = _random_states(rng, n, 4 * S.y_c)
    cost = {}
    for name, (_, cam) in cams.items():
        st = ImageStrategy(p, cam)
        xb, yb = cam.project_state(x, y)
        t_img = _timeit(lambda st=st, xb=xb, yb=yb: st.decide(xb, yb))
        t_exact = _timeit(lambda st=st, xb=xb, yb=yb: st.decide(xb, yb, exact=True), repeat=1)
        t_state = _timeit(lambda: part.classify(x, y))
        t_rec = _timeit(lambda st=st, xb=xb, yb=yb: st.reconstruct_and_classify(xb, yb))
        t_proj = _timeit(lambda cam=cam: cam.project_state(x, y))
        cost[name] = {"states": n, "image_decision_us": 1e6 * t_img / n, "image_decision_exact_ts_us": 1e6 * t_exact / n,
                      "state_classify_us": 1e6 * t_state / n, "reconstruct_then_classify_us": 1e6 * t_rec / n,
                      "projection_us": 1e6 * t_proj / n,
                      "agree_reconstruction": int(np.sum(st.reconstruct_and_classify(xb, yb).region == st.decide(xb, yb).region))}
    m = max(n // 10, 1000)
    A = rng.standard_normal((m, 7, 8))
    t_svd = _timeit(lambda: np.linalg.svd(A))
    ref_us = 1e6 * t_svd / m
    budget_us = 1e3 / COST_REFERENCE_FPS            # a thousandth of a frame period, in us
    worst = max(c["image_decision_us"] for c in cost.values())
    cost["reference"] = {"seven_point_linear_solve_us": ref_us, "frames": m, "frame_budget_us": budget_us,
                         "what": "SVD of a 7 x 8 matrix per frame (numpy, batched): the linear solve alone of the "
                                 "seven-point 1-D trifocal tensor estimate of [17], a lower bound on its cost"}
    ok = worst < ref_us and worst < budget_us
    c0 = cost["hyperbolic"]
    detail = (f"vectorized, {n} decisions per camera: image law {worst:.3g} us/decision at worst over both cameras (table of "
              f"g(r_TS) with exact fallback; {c0['image_decision_exact_ts_us']:.3g} us with r_TS by bisection per call), "
              f"against the reference {ref_us:.3g} us per frame for the 7 x 8 SVD alone of the seven-point estimate (a lower "
              f"bound on that method's cost) and a budget of {budget_us:.3g} us (1/1000 of a {COST_REFERENCE_FPS:g} fps frame): "
              + ("cheaper than both" if ok else "NOT below both, so undecided (the reference is a lower bound)")
              + f". For comparison: state classifier {c0['state_classify_us']:.3g} us, reconstruction (invert g) then classify "
              f"{c0['reconstruct_then_classify_us']:.3g} us: the image law is not cheaper than inverting g, which is closed-form "
              "here; what it avoids is the seven-point estimate")
    return cost, (Status.VERIFIED if ok else Status.FAILED), detail


def misclassification(ctx: Context, part: Partition, cams, rng, levels=(0.0, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0)):
    """Decision-level robustness: ``(curves, robust)`` per camera and Gaussian pixel-noise level.

    Criterion (falsifiable): at every level the misclassification rate is at most the fraction of states whose
    image lies within 2 sigma of a boundary image, and no state farther than 6 sigma from every boundary image is
    misclassified.
    """
    p = ctx.params
    S = part.surfaces
    nm = ctx.samples(2 * 10 ** 5, 3 * 10 ** 4)
    x, y = _random_states(rng, nm, 4 * S.y_c)
    x, y = x[np.hypot(x, y) > p.l], y[np.hypot(x, y) > p.l]
    truth = part.classify(x, y)
    curves, robust = {}, True
    for name, (_, cam) in cams.items():
        st = ImageStrategy(p, cam)
        pix = cam.image_radius_bound / PIXELS_ACROSS
        xb, yb = cam.project_state(x, y)
        tree, pts = _boundary_tree(st), np.stack([xb, yb], axis=1)
        # the distance to the nearest boundary-image point, exact below a bound above the largest 2 sigma (inf beyond,
        # where every "within 2 sigma" test is false anyway); the misclassified states get it exactly (the 6 sigma test)
        bound = 2 * max(levels) * pix * (1 + 1e-9)
        dist, _ = tree.query(pts, distance_upper_bound=bound)
        rows = []
        for lv in levels:
            sig = lv * pix
            nx, ny = rng.standard_normal(xb.size), rng.standard_normal(xb.size)
            d = st.decide(xb + sig * nx, yb + sig * ny)
            wrong = ~(((d.u1 == truth.u1) | (np.isnan(d.u1) & np.isnan(truth.u1)))
                      & ((d.u2 == truth.u2) | (np.isnan(d.u2) & np.isnan(truth.u2))))
            unknown = wrong & ~np.isfinite(dist)
            if unknown.any():
                dist[unknown] = tree.query(pts[unknown])[0]
            near2 = float(np.mean(dist < 2 * sig)) if sig > 0 else 0.0
            far = int(np.sum(wrong & (dist > 6 * sig))) if sig > 0 else int(wrong.sum())
            rate = float(np.mean(wrong))
            ok = rate <= near2 + 1e-12 and far == 0
            robust &= ok
            rows.append({"sigma_px": lv, "sigma_image": sig, "misclassification_rate": rate,
                         "fraction_within_2_sigma_of_a_boundary": near2, "misclassified_beyond_6_sigma": far,
                         "within_criterion": ok})
        curves[name] = {"pixel_size_image_units": pix, "states": int(xb.size), "rows": rows}
    return curves, robust


def _misclassification_method(out: Outcome, curves, robust: bool) -> None:
    levels = [r["sigma_px"] for r in curves["hyperbolic"]["rows"]]
    out.method("misclassification-vs-noise", Status.VERIFIED if robust else Status.REFUTED,
               f"Gaussian noise of {levels[1:]} px on the image point (pixel = horizon image radius / {PIXELS_ACROSS}), "
               f"{curves['hyperbolic']['states']} states per mirror: the misclassification rate "
               + ("stays within the fraction of states within 2 sigma of a boundary image, with no errors beyond 6 sigma"
                  if robust else "breaks the criterion at " + str([(k, r["sigma_px"]) for k, c in curves.items()
                                                                    for r in c["rows"] if not r["within_criterion"]])),
               samples=sum(c["states"] * len(c["rows"]) for c in curves.values()))   # a decision per state and level


def _decision_methods(out: Outcome, ctx: Context):
    """The decision-level part shared by ``image-robustness`` and its corrected statement: ``decision-cost`` and
    ``misclassification-vs-noise`` recorded in ``out``. Returns the random generator (its state after these draws
    seeds the closed-loop starts) and the misclassification curves."""
    part = Partition.from_params(ctx.params)
    rng = np.random.default_rng(ctx.seed + 7)
    cams = _cameras()
    cost, st_cost, detail = decision_cost(ctx, part, cams, rng)
    out.evidence["cost_per_decision"] = cost
    out.method("decision-cost", st_cost, detail,
               samples=sum(c["states"] for k, c in cost.items() if k != "reference"))   # the decisions timed
    curves, robust = misclassification(ctx, part, cams, rng)
    out.evidence["misclassification"] = curves
    _misclassification_method(out, curves, robust)
    return rng, curves


def closed_loop_verdict(rows) -> Status:
    """The closed loop's verdict on robustness to noise, from rows ``{"sigma_px", "captured", "games"}``.

    With per-game outcomes (``"captured_games"``, booleans in one order of starts) only the games the noise-free
    run captures count: ``refuted`` if a noisy level loses one of them, ``verified`` if none is lost, ``failed``
    if the noise-free run captures nothing. With counts only: ``failed`` unless the noise-free run captures every
    game (else noise cannot be blamed), ``refuted`` if a noisy level captures fewer, else ``verified``.
    """
    base = [r for r in rows if r["sigma_px"] == 0]
    noisy = [r for r in rows if r["sigma_px"] > 0]
    if base and all("captured_games" in r for r in rows):
        ok0 = np.asarray(base[0]["captured_games"], bool)
        if not ok0.any():
            return Status.FAILED
        lost = any(np.any(ok0 & ~np.asarray(r["captured_games"], bool)) for r in noisy)
        return Status.REFUTED if lost else Status.VERIFIED
    if not base or any(r["captured"] < r["games"] for r in base):
        return Status.FAILED
    return Status.REFUTED if any(r["captured"] < r["games"] for r in noisy) else Status.VERIFIED


def _sliding_motion(st: ImageStrategy, gam: EvaderStrategy, x: float, y: float) -> dict:
    """At a point where a noisy run slid: the image law's controls on both sides of the (shifted) axis and dr/dt.

    Both sides rotating in place (``nu = 0``) means every Filippov combination has ``nu = 0``: the pursuer does
    not translate, and ``dr/dt = Ve (x sin v2 + y cos v2) / r`` is then the evader's radial speed.
    """
    p = st.params
    _, yb = st.camera.project_state(np.array([x]), np.array([y]))
    eps = 1e-9 * st.camera.image_radius_bound
    d = st.decide(np.array([eps, -eps]), np.array([yb[0], yb[0]]))
    nu = 0.5 * (d.u1 + d.u2)
    sx, cy = gam.direction(np.array([x]), np.array([y]))
    rdot = float(p.Ve_max * (x * sx[0] + y * cy[0]) / math.hypot(x, y))
    return {"x": x, "y": y, "controls_right": [float(d.u1[0]), float(d.u2[0])], "controls_left": [float(d.u1[1]), float(d.u2[1])],
            "nu_both_sides": [float(nu[0]), float(nu[1])], "drdt_with_nu_0": rdot,
            "escapes": bool(np.all(nu == 0) and rdot > 0)}


def _stall_witness(out: Outcome, ctx: Context, wit: dict | None, verdict: Status) -> None:
    """Method ``stall-witness``: the closed loop's stall at the US made rigorous where it can be (:mod:`verify.paper.certify.stall`).

    The band of Region III around the US beyond ``y_c`` and the rotation's dominance are proven in Arb; the image law
    equals the partition there by Theorem 3's certified reduction (exact ``xi + psi > 0`` of the camera and the
    certified polar description); only the evader's radial speed at the sliding point is a float.
    """
    if verdict is not Status.REFUTED or wit is None:
        out.method("stall-witness", Status.SKIPPED, "no closed-loop stall to make rigorous: closed-loop-noise did not refute")
        return
    band = us_band_certificate(ctx.params, (wit["x"], wit["y"]))
    rec = band.pop("record", None)
    if rec is not None:
        add_certificate(out.evidence, rec)
    cam = REALISTIC_MIRRORS["hyperbolic"]
    red = image_law_reduction({"hyperbolic": _k_exact(cam)})
    pol = polar_description_certificate(ctx.params)
    rdot = float(wit["drdt_with_nu_0"])
    out.evidence["stall_witness"] = {"band": band, "reduction": red, "polar_description_proven": bool(pol.get("proven")),
                                     "drdt_float": rdot}
    ok = bool(band.get("proven") and band.get("witness_in_band") and all(red.values()) and pol.get("proven") and rdot > 0)
    out.method("stall-witness", Status.REFUTED if ok else Status.FAILED,
               (f"rigorous except one float: every state at an angle 0 < |phi| <= {band['phi0_deg']:.4g} deg from the nearer half "
                f"of the y-axis with r >= R1 = {band['R1_float']:.9g} (y_c = {float(sp.Rational(band['y_c'])):.9g}) lies above "
                "the TS or its mirror image under x -> -x, y -> -y (Arb: |X(s)| < R1 on the TS arc reaching that angle, and "
                "each ray meets the TS once), so the partition (certified polar "
                "description) and hence the image law of the printed hyperbolic camera (Theorem 3's exact reduction, "
                "xi + psi > 0) rotate in place there, nu = 0, toward the axis on either side; Vp/b > Ve/R1 exactly, so the "
                "pursuer's rotation holds the bearing in the band and every Filippov combination keeps nu = 0. The "
                f"sliding point ({wit['x']:.6g}, {wit['y']:.6g}) lies in the band; Gamma_P(Ve_max) moves away there at "
                f"dr/dt = {rdot:.6g} (float, against rounding of order 1e-15): the distance grows, capture is lost "
                f"({band['seconds']:.2f} s)")
               if ok else
               f"undecided: band proven {band.get('proven')} ({band.get('reason')}), sliding point in the band "
               f"{band.get('witness_in_band')}, reduction {all(red.values())}, polar description {pol.get('proven')}, "
               f"dr/dt = {rdot:.3g}")


def _fixed_step_rows(runs, Ts, cs, sws, ref, n_g: int) -> list[dict]:
    rows = []
    for (lv, label, extra, _), T, c, sw in zip(runs, Ts, cs, sws):
        both = c & ref.captured
        rows.append({"sigma_px": lv, "pursuer": label, **extra, "captured": int(c.sum()), "games": n_g,
                     "mean_capture_time_cost_vs_exact": float(np.mean(T[both] - ref.capture_time[both])) if both.any() else None,
                     "max_capture_time_cost_vs_exact": float(np.max(T[both] - ref.capture_time[both])) if both.any() else None,
                     "lost_starts": [int(i) for i in np.flatnonzero(~c)][:8], "mean_switches": float(sw.mean())})
    return rows


def _loop_setup(ctx: Context, rng):
    p = ctx.params
    cam = _cameras()["hyperbolic"][1]
    st = ImageStrategy(p, cam)
    pix = cam.image_radius_bound / PIXELS_ACROSS
    gam = EvaderStrategy(p, p.Ve_max)
    n_g = ctx.samples(24, 8)
    r0 = rng.uniform(1.1, 4.0, n_g) * p.l
    a0 = rng.uniform(-math.pi, math.pi, n_g)
    X, Y = r0 * np.sin(a0), r0 * np.cos(a0)
    ref = simulate_matches(p, [Match(PartitionStrategy(p, p.Ve_max), gam, X, Y)])[0]
    return st, pix, gam, X, Y, ref


def _seven_point_count(levels) -> list[dict]:
    return [{"p": float(q), "one_point_frame": float(q), "seven_point_frame": float(seven_point_frame_probability(q))}
            for q in levels]


def _claimed_p(r: dict) -> bool:
    return r["detection_p"] >= (CLAIMED_P_INDEPENDENT if r["mean_burst"] is None else CLAIMED_P_BURST)


def _miss_label(r: dict) -> str:
    return f"p={r['detection_p']:g}" + ("" if r["mean_burst"] is None else f" bursts of {r['mean_burst']:g}")


def _horizon(ctx: Context, units: float, quick_units: float) -> float:
    """The fixed-step loop's ``t_max``: ``units`` capture-time units ``l / (Vp_max - Ve_max)`` (2.5 at the paper's
    parameters, so 12 units = 30), so that a game scaled in length or speed gets the same horizon in its own units."""
    p = ctx.params
    return round(ctx.pick(units, quick=quick_units) * p.l / (p.Vp_max - p.Ve_max), 9)   # 30, not 29.999999999999996


def loop_step(p) -> float:
    """The fixed-step loop's step: four per camera frame (``1 / (4 FPS)``), rotation-limited
    (:func:`~verify.paper.game.play.rotation_limited_hold`: at ``b = 0.05 l`` a 0.025 step turns a pursuer rotating in
    place by 0.5 rad, and the loop chatters where the law it samples captures)."""
    return rotation_limited_hold(p, 1.0 / (4 * FPS))


#: fixed-step-vs-exact: the halvings of the claims' step 1 / (4 FPS) (one at --quick), the seed offset of its own
#: starts (the claims' generator is left as it was), the smallest observed order of the mean error over the halvings,
#: and the exact play's horizon in capture-time units l / (Vp_max - Ve_max) (the games compared are shorter)
VS_EXACT_HALVINGS, VS_EXACT_SEED, VS_EXACT_MIN_ORDER, VS_EXACT_HORIZON = 2, 27, 0.5, 1.6


def fixed_step_vs_exact(ctx: Context, st: ImageStrategy, gam, n_starts: int | None = None) -> dict:
    """The FIXED-STEP loop against the exact simulator on the same players, where both apply (issue 27, item 5).

    The players are the image law without noise (``NoisyImagePursuer`` at ``sigma = 0``, the same object in both
    loops) and ``gam``; the loop runs as the claims run it (:func:`fixed_step_play_many`, ``memory=True``), once
    with ``detected=None`` and once with every frame detected (the occlusion runs' path). Both apply on the starts
    whose exact play is captured without sliding on the US: there the law is a piecewise-constant feedback whose
    switches the state crosses, so the zero-order hold of step ``dt`` converges to it; where the exact play slides,
    the sampled law chatters (off the axis both sides rotate in place) and loses the game, which closed-loop-noise
    and occlusion record. The starts are drawn as the claims' (``r`` in ``[1.1, 4] l``) from a generator of their own.

    Order: each switch of the exact play reaches the loop at the next step, less than ``dt`` late, which moves the
    state and the capture time by ``O(dt)``; the RK4 step (``O(dt^4)``, the evader's feedback read at every stage)
    and the interpolated capture (``O(dt^2)``) are of higher order. So the tolerance of a game is ``dt`` per
    segment of its exact play (its switches and the capture step), at every step, and the mean error must shrink
    with ``dt``: observed order ``log2(E(dt) / E(dt / 2))`` at least :data:`VS_EXACT_MIN_ORDER` over the halvings.
    A loop that runs a player at a wrong speed converges to another game: its error does not shrink.

    Returns
    -------
    dict
        ``status``, ``detail``, ``samples`` (games compared, each at every step) and the evidence (per step: the
        errors, tolerances and the mean error; the observed orders).
    """
    p = ctx.params
    rng = np.random.default_rng(ctx.seed + VS_EXACT_SEED)
    n = ctx.samples(64, 24) if n_starts is None else n_starts
    r0 = rng.uniform(1.1, 4.0, n) * p.l
    a0 = rng.uniform(-math.pi, math.pi, n)
    X, Y = r0 * np.sin(a0), r0 * np.cos(a0)
    q = NoisyImagePursuer(st, 0.0, fps=FPS, seed=11)
    t_exact = _horizon(ctx, VS_EXACT_HORIZON, VS_EXACT_HORIZON)   # longer games are not compared (the cost)
    ex = simulate_matches(p, [Match(q, gam, X, Y)], t_max=t_exact)[0]
    slid = ex.slide_time if ex.slide_time is not None else np.zeros(n)
    keep = np.flatnonzero(ex.captured & (slid == 0))
    ev = {"pursuer": "the image law, no noise (NoisyImagePursuer sigma = 0), hyperbolic camera", "evader": "Gamma_P(Ve_max)",
          "candidates": n, "sliding_in_exact": int(np.sum(slid > 0)), "compared": int(keep.size),
          "starts": [[float(X[i]), float(Y[i])] for i in keep], "exact_capture_time": ex.capture_time[keep].tolist(),
          "exact_segments": ex.events[keep].tolist(), "steps": []}
    if not keep.size:
        return {"status": Status.FAILED, "samples": 0, "evidence": ev,
                "detail": f"undecided: none of {n} starts is captured by the exact simulator without sliding on the US"}
    Xk, Yk, Tk, seg = X[keep], Y[keep], ex.capture_time[keep], ex.events[keep].astype(float)
    t_max = round(2.0 * float(np.max(Tk)) + 1.0, 9)
    dt0 = loop_step(p)
    n_frames = int(math.ceil(t_max * FPS)) + 1
    bad, means = None, []
    halvings = ctx.pick(VS_EXACT_HALVINGS, quick=1)
    for k in range(halvings + 1):
        dt = dt0 / 2 ** k
        T, c, _ = fixed_step_play_many(p, [q], gam, Xk, Yk, dt, t_max=t_max, memory=True)
        if k == 0:      # the occlusion runs' path, every frame detected, at their step
            Td, cd, _ = fixed_step_play_many(p, [q], gam, Xk, Yk, dt, t_max=t_max, memory=True,
                                             detected=np.ones((keep.size, n_frames), bool), fps=FPS)
        else:
            Td, cd = T, c
        err = np.where(c[0], np.abs(T[0] - Tk), np.inf)
        err_d = np.where(cd[0], np.abs(Td[0] - Tk), np.inf)
        tol = dt * seg
        worst = np.maximum(err, err_d)
        means.append(float(np.mean(err)))
        ev["steps"].append({"dt": dt, "captured": int(c[0].sum()), "captured_every_frame_detected": int(cd[0].sum()),
                            "abs_error": err.tolist(), "abs_error_every_frame_detected": err_d.tolist(),
                            "tolerance": tol.tolist(), "mean_abs_error": means[-1],
                            "max_error_over_dt": float(np.max(worst) / dt)})
        over = np.flatnonzero(~(worst <= tol))
        if bad is None and over.size:
            i = int(over[0])
            bad = (dt, i, float(worst[i]), float(tol[i]))
    orders = [math.log2(a / b) if a > 0 and b > 0 else math.inf for a, b in zip(means[:-1], means[1:])]
    order = (math.log2(means[0] / means[-1]) / halvings if means[-1] > 0 else math.inf) if means[0] > 0 else math.inf
    ev.update({"observed_orders": orders, "observed_order": order, "min_order": VS_EXACT_MIN_ORDER,
               "tolerance_reason": "dt per segment of the exact play: each switch reaches the fixed-step loop less than "
                                   "one step late (zero-order hold, O(dt) in the state and the capture time); RK4 is "
                                   "O(dt^4) and the interpolated capture O(dt^2)"})
    ok = bad is None and order >= VS_EXACT_MIN_ORDER
    steps = ", ".join(f"dt = {s['dt']:g}: mean {s['mean_abs_error']:.2g}, max/dt {s['max_error_over_dt']:.2g}"
                      for s in ev["steps"])
    detail = (f"the fixed-step loop (as the claims run it, and with every frame detected) against the exact simulator, "
              f"the same players (the image law without noise, Gamma_P(Ve_max)), on the {keep.size} of {n} starts the exact "
              f"play captures without sliding on the US (where both apply): capture-time errors {steps}; observed order "
              f"{order:.2f} (a zero-order hold: 1; per halving {[round(o, 2) for o in orders]}); tolerance dt per segment "
              "of the exact play at every step")
    if ok:
        return {"status": Status.VERIFIED, "samples": int(keep.size), "evidence": ev, "detail": detail}
    why = (f"at dt = {bad[0]:g} start {ev['starts'][bad[1]]} misses by {bad[2]:.3g} > {bad[3]:.3g}" if bad is not None
           else f"the error does not shrink with dt (order {order:.2f} < {VS_EXACT_MIN_ORDER:g})")
    # the loop is the toolkit's, not the paper's: where it is not the game, the verdicts resting on it are undecided
    return {"status": Status.FAILED, "samples": int(keep.size), "evidence": ev,
            "detail": detail + f": the loop is not the game the exact simulator plays ({why}), so the verdicts that "
                               "rest on it are undecided"}


#: rk4-vs-closed-form: the seed offset of its draws, the smallest median observed order of accuracy (RK4: 4; a stage
#: off gives 2 or 3), and the smallest turn per step ``|omega| dt`` of the games the order is read from (below it the
#: one-step error nears the rounding)
RK4_SEED, RK4_MIN_ORDER, RK4_ORDER_MIN_TURN = 28, 3.5, 0.02


class _HeldDirection:
    """An evader whose reduced-frame direction ``(sx, cy)`` is held per game (it turns with the pursuer): with the
    pursuer's ``(nu, omega)`` held too, both players drive circular arcs at the rate ``omega``, in closed form."""

    def __init__(self, sx, cy):
        self.sx, self.cy = sx, cy

    def direction(self, games, x, y, t, speed):
        """The held direction of ``games`` (the other arguments are those of the loop's feedback evaders)."""
        return self.sx[games], self.cy[games]


def rk4_vs_closed_form(ctx: Context, n: int | None = None) -> dict:
    """The fixed-step loop's RK4 hold against the closed-form motion, at the loop's own step (issue 27, item 5).

    One hold of the loop's integration (:class:`~verify.paper.game.play.sampled._RK4Holds`, its right-hand side of
    Eq. (1) and :func:`~verify.paper.game.play.motion.rk4_reduced_step`) from random states at ``r`` in ``[1.1, 4] l``,
    the pursuer's wheel speeds held (half at the extremes the laws use: rotation in place, straight; half uniform),
    the evader at ``Ve_max`` in a held reduced-frame direction; exactly, both drive arcs at the rate ``omega``
    (:func:`~verify.paper.game.play.motion.pose`). In ``z = x + i y`` the motion is ``z' = -i omega z + f0``, so RK4
    (affine-invariant, stability function ``R(w) = sum_{k<=4} w^k / k!``) errs by exactly
    ``(e^w - R(w)) (z0 + f0 / (-i omega))`` with ``w = -i omega dt``: at most
    ``e^{|omega| dt} dt^5 (|omega|^5 |z0| + |omega|^4 |f0|) / 120``, plus the rounding (``32 eps`` of the magnitudes).
    Every hold must be within that bound, and the median observed order ``log2(e(dt) / e(dt / 2)) - 1`` over the
    holds turning by at least :data:`RK4_ORDER_MIN_TURN` must be at least :data:`RK4_MIN_ORDER`.

    Returns
    -------
    dict
        ``status``, ``detail``, ``samples`` (holds compared) and the evidence.
    """
    p = ctx.params
    rng = np.random.default_rng(ctx.seed + RK4_SEED)
    n = ctx.samples(256, 64) if n is None else n
    r0, a0 = rng.uniform(1.1, 4.0, n) * p.l, rng.uniform(-math.pi, math.pi, n)
    x0, y0 = r0 * np.sin(a0), r0 * np.cos(a0)
    V, Vp = p.Ve_max, p.Vp_max
    ext = np.array([[Vp, -Vp], [-Vp, Vp], [Vp, Vp]])[rng.integers(0, 3, n)]
    u = np.where((np.arange(n) % 2 == 0)[:, None], ext, rng.uniform(-Vp, Vp, (n, 2)))
    nu, om = wheel_motion(u[:, 0], u[:, 1], p.b)
    psi = rng.uniform(-math.pi, math.pi, n)
    sx, cy = np.cos(psi), np.sin(psi)          # at the start (theta = pi/2) the frames agree: world = reduced
    dt0 = loop_step(p)
    eps = float(np.finfo(float).eps)
    errs, bounds = [], []
    for dt in (dt0, dt0 / 2):
        holds = _RK4Holds(p, _HeldDirection(sx, cy), x0, y0, V)
        live = np.arange(n)
        holds.advance(live, x0.copy(), y0.copy(), nu, om, np.zeros(n), np.full(n, V), dt)
        Px, Py, th = pose(0.0, 0.0, math.pi / 2, nu, om, dt)
        Ex, Ey, _ = pose(x0, y0, np.arctan2(cy, sx), V, om, dt)
        xe, ye = reduced(Px, Py, th, Ex, Ey)
        errs.append(np.hypot(holds.X - xe, holds.Y - ye))
        w, f0 = np.abs(om) * dt, np.hypot(V * sx, V * cy - nu)
        bounds.append(np.exp(w) * dt ** 5 * (np.abs(om) ** 5 * r0 + np.abs(om) ** 4 * f0) / 120
                      + 32 * eps * (r0 + dt * f0 + np.hypot(xe, ye)))
    over = np.flatnonzero(~(errs[0] <= bounds[0]) | ~(errs[1] <= bounds[1]))
    turn = np.abs(om) * dt0 >= RK4_ORDER_MIN_TURN
    with np.errstate(divide="ignore", invalid="ignore"):
        orders = np.log2(errs[0][turn] / errs[1][turn]) - 1
    order = float(np.median(orders)) if orders.size else math.nan
    ratio = float(np.max(errs[0] / bounds[0]))
    ev = {"holds": int(n), "dt": dt0, "speed": V, "max_turn_per_step": float(np.max(np.abs(om) * dt0)),
          "max_error": float(np.max(errs[0])), "max_error_over_bound": ratio,
          "max_error_over_bound_half_step": float(np.max(errs[1] / bounds[1])), "order_holds": int(orders.size),
          "observed_order_median": order, "observed_order_range": [float(np.min(orders)), float(np.max(orders))]
          if orders.size else None, "min_order": RK4_MIN_ORDER,
          "over_bound": [{"x0": float(x0[i]), "y0": float(y0[i]), "u": u[i].tolist(), "error": float(errs[0][i]),
                          "bound": float(bounds[0][i])} for i in over[:5]]}
    ok = not over.size and orders.size > 0 and order >= RK4_MIN_ORDER
    detail = (f"one RK4 hold of the fixed-step loop (its right-hand side of Eq. (1)) against the closed-form arcs at "
              f"the loop's step dt = {dt0:g} from {n} states (held wheel speeds, the evader at Ve_max in a held "
              f"direction; turns up to {ev['max_turn_per_step']:.3g} rad per step): the error is at most "
              f"{ratio:.3g} of the exact bound e^(|w| dt) dt^5 (|w|^5 |z0| + |w|^4 |f0|) / 120 + rounding (largest "
              f"{ev['max_error']:.3g} l); observed order log2(e(dt) / e(dt/2)) - 1, median {order:.3f} over the "
              f"{orders.size} holds turning at least {RK4_ORDER_MIN_TURN:g} rad (RK4: 4; at least {RK4_MIN_ORDER:g})")
    if not ok:
        detail += (f": {over.size} holds over the bound (first {ev['over_bound'][:1]})" if over.size else
                   f": the observed order is below {RK4_MIN_ORDER:g}") + "; the loop does not integrate Eq. (1) as RK4"
    return {"status": Status.VERIFIED if ok else Status.FAILED, "samples": int(n), "evidence": ev, "detail": detail}


def _rk4_vs_closed_form_method(out: Outcome, ctx: Context) -> None:
    """Method ``rk4-vs-closed-form``: the fixed-step loop's integrator against the closed-form motion."""
    r = rk4_vs_closed_form(ctx)
    out.evidence["rk4_vs_closed_form"] = r["evidence"]
    out.method("rk4-vs-closed-form", r["status"], r["detail"], samples=r["samples"])


def _fixed_step_vs_exact_method(out: Outcome, ctx: Context, st: ImageStrategy, gam) -> None:
    """Method ``fixed-step-vs-exact``: the claim's fixed-step loop against the exact simulator (:func:`fixed_step_vs_exact`)."""
    r = fixed_step_vs_exact(ctx, st, gam)
    out.evidence["fixed_step_vs_exact"] = r["evidence"]
    out.method("fixed-step-vs-exact", r["status"], r["detail"], samples=r["samples"])


def occlusion_rows(ctx: Context, st: ImageStrategy, gam, X, Y, ref, rng, make, label: str) -> list[dict]:
    """Missed detections with hold in the FIXED-STEP loop: one row per detection probability (independent, bursts).

    ``make()`` builds the pursuer (noise-free); the schedules are :func:`verify.paper.image.occlusion.detection_schedule`.
    """
    p = ctx.params
    dt, t_fixed = loop_step(ctx.params), _horizon(ctx, 12.0, 8.0)
    n_frames = int(math.ceil(t_fixed * FPS)) + 1
    specs = [(q, None) for q in MISS_LEVELS] + [(q, BURST) for q in BURST_LEVELS]
    dets = [detection_schedule(rng, X.size, n_frames, q, b) for q, b in specs]
    runs = [(0.0, label, {"detection_p": q, "mean_burst": b}, make()) for q, b in specs]
    Ts, cs, sws = fixed_step_play_many(p, [r[3] for r in runs], gam, X, Y, dt, t_max=t_fixed, memory=True,
                                       detected=np.stack(dets), fps=FPS)
    rows = _fixed_step_rows(runs, Ts, cs, sws, ref, X.size)
    for r, det in zip(rows, dets):
        r["missed_fraction"] = float(1 - det.mean())
    return rows


claim("image-robustness", "Cost and robustness of the image law", "Abstract; Sec. 6.3, Sec. 7",
      "The image law is computationally cheap and robust to noise and occlusion.",
      SEC6, depends=("theorem-3",), requires_capture=True,
      methods=("decision-cost", "misclassification-vs-noise", "closed-loop-noise", "occlusion", "stall-witness",
               "fixed-step-vs-exact", "rk4-vs-closed-form"),
      expected=Status.REFUTED,
      expected_reason=("cheap (below the 7 x 8 linear solve of the seven-point estimate it avoids) and robust per decision "
                       "(misclassification confined to states within 2 sigma of a boundary image); but in closed loop pixel "
                       "noise of any size makes the law chatter on the US (both sides rotate in place) and lose capture, so "
                       "'robust to noise' is false for the law as printed (erratum, kind false); occlusion is undecided for "
                       "it (sampled, it does not capture even without misses); see image-robustness-corrected"),
      cost=25, sampled=("decision-cost", "misclassification-vs-noise", "closed-loop-noise", "occlusion", "fixed-step-vs-exact",
                        "rk4-vs-closed-form"),
      expect="decision-cost=verified misclassification-vs-noise=verified closed-loop-noise=refuted occlusion=failed "
             "stall-witness=refuted fixed-step-vs-exact=verified rk4-vs-closed-form=verified",
      samples="decision-cost=200000|quick=40000 misclassification-vs-noise=3127584|quick=469552 closed-loop-noise=72|quick=8 occlusion=0 fixed-step-vs-exact=8|quick=4 "
              "rk4-vs-closed-form=256|quick=64")


@check("image-robustness")
def image_robustness(ctx: Context) -> Outcome:
    """Cost per decision; misclassification under pixel noise; the closed loop under noise; missed detections."""
    from verify.paper.figures import RobustnessCurves, image_robustness_figure  # lazy: the figures load matplotlib
    out = Outcome()
    p = ctx.params
    rng, curves = _decision_methods(out, ctx)
    out.evidence["robust_means"] = ("decision-level robustness: at every noise level the misclassification rate is at most "
                                    "the fraction of states whose image lies within 2 sigma of the image of a control "
                                    "boundary, and no state farther than 6 sigma from every boundary image is misclassified")
    # the closed loop under noise: the exact simulator, noise drawn once per camera frame
    st, pix, gam, X, Y, ref = _loop_setup(ctx, rng)
    _fixed_step_vs_exact_method(out, ctx, st, gam)     # the fixed-step loop below, against the exact simulator
    _rk4_vs_closed_form_method(out, ctx)               # and its integrator against the closed-form motion
    n_g = X.size
    loop_levels = ctx.pick([0.0, 0.5, 2.0, 8.0], quick=[0.0, 2.0])
    noisy = simulate_matches(p, [Match(NoisyImagePursuer(st, lv * pix, fps=FPS, seed=11), gam, X, Y) for lv in loop_levels])
    exact_rows = []
    for lv, got in zip(loop_levels, noisy):
        ends = {str(k): int(v) for k, v in zip(*np.unique(got.ended_by, return_counts=True))}
        cap = got.captured & ref.captured
        slid = np.flatnonzero(got.ended_by == "sliding")
        exact_rows.append({"sigma_px": lv, "endings": ends, "captured": ends.get("captured", 0), "games": n_g,
                           "captured_games": [bool(v) for v in got.captured],
                           "sliding": ends.get("sliding", 0),
                           "mean_capture_time_cost": float(np.mean(got.capture_time[cap] - ref.capture_time[cap])) if cap.any() else None,
                           "sliding_motion": [dict(game=int(i), start=[float(X[i]), float(Y[i])],
                                                   **_sliding_motion(st, gam, float(got.x_end[i]), float(got.y_end[i])))
                                              for i in slid[:8]]})
    out.evidence["closed_loop_exact"] = {"games": n_g, "evader": "Gamma_P(Ve_max)", "fps": FPS, "camera": "hyperbolic",
                                         "state_law_captured": int(ref.captured.sum()),
                                         "noise": "one Gaussian draw per camera frame, a seeded hash of the frame index "
                                                  "(shared by the games of one level); within a frame the detection moves "
                                                  "with the state", "rows": exact_rows}
    # the law as printed and Sec. 7's hysteresis remedy in the FIXED-STEP loop (sampled at 4 steps per frame)
    dt = loop_step(p)
    t_fixed = _horizon(ctx, 8.0, 4.8)
    kinds = (("law", lambda s: NoisyImagePursuer(st, s, fps=FPS, seed=11), loop_levels),
             (f"hysteresis band {BAND_PX:g} px (Sec. 7)", lambda s: HysteresisImagePursuer(
                 NoisyImagePursuer(st, s, fps=FPS, seed=11), BAND_PX * pix), loop_levels[:1] + loop_levels[-2:-1]))
    runs = [(lv, label, {}, mk(lv * pix)) for label, mk, lvs in kinds for lv in lvs]
    Ts, cs, sws = fixed_step_play_many(p, [q for *_, q in runs], gam, X, Y, dt, t_max=t_fixed, memory=True)
    fixed_rows = _fixed_step_rows(runs, Ts, cs, sws, ref, n_g)
    out.evidence["closed_loop_fixed_step"] = {"dt": dt, "t_max": t_fixed, "note": "FIXED-STEP RK4 loop, not the exact simulator",
                                              "rows": fixed_rows}
    verdict = closed_loop_verdict(exact_rows)
    cap0 = exact_rows[0]["captured_games"] if exact_rows[0]["sigma_px"] == 0 else [True] * n_g
    wit = next((s for r in exact_rows if r["sigma_px"] > 0 for s in r["sliding_motion"] if cap0[s["game"]]), None)
    escapes = all(s["escapes"] for r in exact_rows for s in r["sliding_motion"])
    if verdict is Status.REFUTED and (wit is None or not escapes):
        verdict = Status.FAILED                 # the simulator stopped sliding, but the sliding motion may still approach
    sl = {r["sigma_px"]: f"{r['captured']}/{r['games']}" for r in exact_rows}
    law_fixed = {r["sigma_px"]: f"{r['captured']}/{r['games']}" for r in fixed_rows if r["pursuer"] == "law"}
    hyst = {r["sigma_px"]: f"{r['captured']}/{r['games']}" for r in fixed_rows if r["pursuer"] != "law"}
    out.method("closed-loop-noise", verdict,
               f"exact simulator, {n_g} games vs Gamma_P(Ve_max), hyperbolic camera, noise per frame at {FPS:g} fps: captured per "
               f"noise level (px) {sl}. "
               + ("With any noise the law chatters on the universal surface: off the y-axis both sides rotate in place (in "
                  "opposite directions), only the exact axis drives straight, so the state slides on a shifted axis; at every "
                  "sliding point both sides' controls have nu = 0, so the Filippov motion does not translate and the evader "
                  f"runs away (dr/dt = {wit['drdt_with_nu_0']:.3g} > 0 at the first witness): capture is lost. "
                  if verdict is Status.REFUTED and wit else "")
               + f"Fixed-step loop (dt = {dt:g}, t_max = {t_fixed:g}): the law captures {law_fixed}, Sec. 7's hysteresis "
               f"remedy {hyst}. Reading: the paper says the method is 'robust to occlusions and noise in the image' (abstract, "
               "Sec. 6.3) about the control law a pursuer runs, so the closed loop decides it, not single decisions "
               "(misclassification-vs-noise)",
               # the noisy games of the starts the noise-free law captures: only those can lose capture to noise
               samples=int(np.sum(cap0)) * sum(r["sigma_px"] > 0 for r in exact_rows))
    _stall_witness(out, ctx, wit, verdict)
    if verdict is Status.REFUTED and wit is not None:
        lv = next(r["sigma_px"] for r in exact_rows if r["sigma_px"] > 0 and any(m is wit for m in r["sliding_motion"]))
        out.erratum(
            kind="false", location="Abstract; Sec. 1; Sec. 6.3 (after Theorem 3)",
            printed="This approach is computationally efficient, and robust to occlusions and noise in the image",
            derived=("the decisions are robust to pixel noise (errors only near boundary images), but in closed loop the law "
                     "as printed loses capture under pixel noise of any size: it chatters on the US, where both sides rotate "
                     "in place; a drive-straight band around the US image restores capture (image-robustness-corrected)"),
            detail=(f"default parameters, printed hyperbolic camera {REALISTIC_MIRRORS['hyperbolic']}, evader Gamma_P(Ve_max), "
                    f"noise {lv:g} px per frame at {FPS:g} fps: {sl[lv]} games captured against {sl[0.0]} without noise; "
                    f"witness start {wit['start']}, sliding at ({witness_float(wit['x'])}, {witness_float(wit['y'])}) with controls "
                    f"{wit['controls_right']} / {wit['controls_left']} on the two sides (nu = 0), dr/dt = {wit['drdt_with_nu_0']:.3g}. "
                    "Sec. 7 foresees chattering and proposes hysteresis as future work; the hysteresis band does not restore "
                    f"capture either ({hyst} in the fixed-step loop)."),
            witness={"start": wit["start"], "sigma_px": lv, "fps": FPS, "sliding_point": [wit["x"], wit["y"]],
                     "nu_both_sides": wit["nu_both_sides"], "drdt": wit["drdt_with_nu_0"]})
    # occlusion: the count of the paper's comparison, and the printed law under missed detections
    count = _seven_point_count(MISS_LEVELS)
    out.evidence["occlusion"] = {"seven_point_count": count, "model": (
        "each frame the evader's image point is detected with probability p (independently, or in bursts); on a miss the "
        "pursuer holds its last action (verify.paper.image.occlusion; the fixed-step loop with detected=)")}
    base = next(r for r in fixed_rows if r["pursuer"] == "law" and r["sigma_px"] == 0)
    counted = ("The paper's comparison is a count: one point per frame is detected with probability p, seven with p^7 ("
               + ", ".join(f"p = {c['p']:g}: {c['seven_point_frame']:.3g}" for c in count) + "), true but about frames, not capture")
    if base["captured"] < base["games"]:
        out.method("occlusion", Status.FAILED,
                   "undecided for the law as printed: the closed loop with missed detections is a sampled loop, and sampled the "
                   f"law captures only {base['captured']}/{base['games']} games even with every frame detected and no noise (it "
                   "chatters at the US, closed-loop-noise), so the effect of misses on the law itself cannot be isolated. "
                   + counted + ". With a drive-straight band around the US the loop captures and misses are measured: "
                   "image-robustness-corrected")
    else:
        miss_rows = occlusion_rows(ctx, st, gam, X, Y, ref, rng, lambda: NoisyImagePursuer(st, 0.0, fps=FPS, seed=11), "law")
        out.evidence["occlusion"]["law_rows"] = miss_rows
        ok = all(r["captured"] == r["games"] for r in miss_rows if _claimed_p(r))
        fm = {_miss_label(r): f"{r['captured']}/{r['games']}" for r in miss_rows}
        out.method("occlusion", Status.VERIFIED if ok else Status.FAILED,
                   f"the law as printed, missed detections with hold (fixed-step loop, no noise; it captures every start with "
                   f"every frame detected): captured {fm}; "
                   + (f"capture kept for p >= {CLAIMED_P_INDEPENDENT:g} (independent) and p >= {CLAIMED_P_BURST:g} (bursts)"
                      if ok else "capture lost at a tested level; the paper names no miss rate, so this does not decide "
                                 "'robust to occlusions' either way")
                   + ". " + counted, samples=sum(r["games"] for r in miss_rows if _claimed_p(r)))
    out.figures.append(ctx.save_figure(image_robustness_figure(RobustnessCurves(curves, exact_rows, fixed_rows, count=count)),
                                       "image_robustness",
                                       caption="Robustness of the image law as printed: the misclassification rate against pixel "
                                               "noise with the fraction of states near a boundary image; the fraction of games "
                                               "captured in closed loop against pixel noise (exact simulator and fixed-step loop); "
                                               "the probability that a frame is usable with one observed point (p) and with seven (p^7)."))
    return out


claim("image-robustness-corrected", "Cost and robustness of the image law, corrected", "Abstract; Sec. 6.3, Sec. 7",
      "The image law decides in well under a microsecond per decision (vectorized), less than the 7 x 8 linear solve "
      "alone of the seven-point estimate it avoids; each decision is robust to pixel noise (misclassification only "
      "within 2 sigma of a boundary image, none beyond 6 sigma, sigma <= 16 px). Changed against the paper: closed-loop "
      "robustness holds not for the law as printed (it chatters on the US under any pixel noise and loses capture, "
      "decided in image-robustness) but for the law modified by an 8 px hysteresis band and straight driving within "
      "8 px of the US image: it captures from every sampled start (fixed-step loop, 10 fps, against "
      "Gamma_P(Ve_max)) under pixel noise sigma <= 8 px, and under missed detections with hold-the-last-action for "
      "detection probability p >= 0.5 (independent) and p >= 0.7 (bursts of mean 5 frames).",
      CORRECTED, depends=("theorem-3",), requires_capture=True,
      methods=("decision-cost", "misclassification-vs-noise", "band-law-noise", "band-law-occlusion", "fixed-step-vs-exact",
               "rk4-vs-closed-form"),
      expected=Status.VERIFIED,
      corrects="image-robustness", cost=30,
      expected_reason=("measured and sampled: the cost against a lower bound of the avoided method, the decision-level "
                       "criterion, and 24 starts per noise level and per miss probability in the fixed-step loop"),
      sampled=("decision-cost", "misclassification-vs-noise", "band-law-noise", "band-law-occlusion", "fixed-step-vs-exact",
               "rk4-vs-closed-form"),
      expect="decision-cost=verified misclassification-vs-noise=verified band-law-noise=verified "
             "band-law-occlusion=verified fixed-step-vs-exact=verified rk4-vs-closed-form=verified",
      samples="decision-cost=200000|quick=40000 misclassification-vs-noise=3127584|quick=469552 band-law-noise=96|quick=32 band-law-occlusion=120|quick=40 fixed-step-vs-exact=8|quick=4 "
              "rk4-vs-closed-form=256|quick=64")


@check("image-robustness-corrected")
def image_robustness_corrected(ctx: Context) -> Outcome:
    """The corrected statement: cheap, robust decisions; the law with a drive-straight US band under noise and misses."""
    from verify.paper.figures import RobustnessCurves, image_robustness_figure  # lazy: the figures load matplotlib
    out = Outcome()
    p = ctx.params
    rng, curves = _decision_methods(out, ctx)
    st, pix, gam, X, Y, ref = _loop_setup(ctx, rng)
    _fixed_step_vs_exact_method(out, ctx, st, gam)     # the fixed-step loop below, against the exact simulator
    _rk4_vs_closed_form_method(out, ctx)               # and its integrator against the closed-form motion
    n_g = X.size
    dt = loop_step(p)
    t_fixed = _horizon(ctx, 12.0, 8.0)

    def band(s):
        return HysteresisImagePursuer(NoisyImagePursuer(st, s, fps=FPS, seed=11), BAND_PX * pix, us_layer=True)

    runs = [(lv, "band law", {"detection_p": 1.0}, band(lv * pix)) for lv in BAND_NOISE_LEVELS]
    Ts, cs, sws = fixed_step_play_many(p, [r[3] for r in runs], gam, X, Y, dt, t_max=t_fixed, memory=True)
    noise_rows = _fixed_step_rows(runs, Ts, cs, sws, ref, n_g)
    miss_rows = occlusion_rows(ctx, st, gam, X, Y, ref, rng, lambda: band(0.0), "band law")
    out.evidence["band_law"] = {"band_px": BAND_PX, "dt": dt, "t_max": t_fixed, "fps": FPS, "games": n_g,
                                "note": ("FIXED-STEP RK4 loop; the law with an 8 px hysteresis band and straight driving within "
                                         "8 px of the US image (HYSTERESIS_US); misses: hold the last action"),
                                "noise_rows": noise_rows, "miss_rows": miss_rows, "seven_point_count": _seven_point_count(MISS_LEVELS)}
    claimed_noise = [r for r in noise_rows if r["sigma_px"] <= CLAIMED_SIGMA_PX]
    ok_noise = all(r["captured"] == r["games"] for r in claimed_noise)
    fmt = {r["sigma_px"]: f"{r['captured']}/{r['games']}" for r in noise_rows}
    out.method("band-law-noise", Status.VERIFIED if ok_noise else Status.REFUTED,
               f"fixed-step loop (dt = {dt:g}, t_max = {t_fixed:g}, {FPS:g} fps), {n_g} starts vs Gamma_P(Ve_max), hyperbolic "
               f"camera: with the {BAND_PX:g} px bands the law captures {fmt} per noise level (px); claimed: every start for "
               f"sigma <= {CLAIMED_SIGMA_PX:g} px" + ("" if ok_noise else ": a start is lost within the claim") + "; mean capture-time "
               "cost vs the exact state law " + str({r["sigma_px"]: round(r["mean_capture_time_cost_vs_exact"], 3)
                                                     for r in noise_rows if r["mean_capture_time_cost_vs_exact"] is not None}),
               samples=sum(r["games"] for r in claimed_noise))

    ok_miss = all(r["captured"] == r["games"] for r in miss_rows if _claimed_p(r))
    fm = {_miss_label(r): f"{r['captured']}/{r['games']}" for r in miss_rows}
    out.method("band-law-occlusion", Status.VERIFIED if ok_miss else Status.REFUTED,
               f"missed detections, hold the last action (before the first detection: stand still), no noise: captured {fm}; "
               f"claimed: every start for p >= {CLAIMED_P_INDEPENDENT:g} (independent misses) and p >= {CLAIMED_P_BURST:g} "
               f"(bursts of mean {BURST:g} frames)" + ("" if ok_miss else ": a start is lost within the claim")
               + ". The seven-point comparison is a count: a frame with all seven points has probability p^7 ("
               + ", ".join(f"{c['p']:g} -> {c['seven_point_frame']:.3g}" for c in _seven_point_count(MISS_LEVELS)) + ")",
               samples=sum(r["games"] for r in miss_rows if _claimed_p(r)))
    lost = [(r, "noise") for r in noise_rows if r["sigma_px"] <= CLAIMED_SIGMA_PX and r["captured"] < r["games"]]
    lost += [(r, "misses") for r in miss_rows if _claimed_p(r) and r["captured"] < r["games"]]
    if lost:
        r, what = lost[0]
        i = r["lost_starts"][0]
        out.erratum(
            kind="false", claim="image-robustness-corrected", location="the corrected statement (this toolkit), at these parameters",
            printed=(f"with the {BAND_PX:g} px bands the law captures from every sampled start under sigma <= {CLAIMED_SIGMA_PX:g} px "
                     f"and for p >= {CLAIMED_P_INDEPENDENT:g} (independent) / {CLAIMED_P_BURST:g} (bursts)"),
            derived=f"a start is lost ({what}: {r['captured']}/{r['games']} captured)",
            detail=f"parameters {ctx.params}; row {r}",
            witness={"start": [float(X[i]), float(Y[i])], "row": r})
    out.figures.append(ctx.save_figure(
        image_robustness_figure(RobustnessCurves(curves, [], noise_rows, count=_seven_point_count(MISS_LEVELS),
                                                 miss_rows=miss_rows)), "image_robustness_corrected",
        caption=("The corrected statement: the misclassification rate against pixel noise; the fraction of games the law with "
                 f"a {BAND_PX:g} px drive-straight band around the US image captures against pixel noise; and against the "
                 "detection probability p of a frame (independent misses and bursts, hold the last action), with the "
                 "probability that a frame is usable with one point (p) and with seven (p^7).")))
    return out

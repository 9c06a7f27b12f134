"""Checks against the geometric partition (issue 3): ``theorem-5`` and the sign property of ``lemma-10``.

The geometric partition (:class:`verify.paper.game.Partition`) comes from inverting the straight
retro-time paths; the printed control law of Theorem 5 uses the sign of the Lemma 10
quartic and the barrier radius. Both are evaluated on :func:`verify.paper.game.sampling.polar_samples`.
"""
from __future__ import annotations

import math

import numpy as np

from verify.paper.game import Partition
from verify.paper.game.sampling import polar_samples
from verify.paper.game.surfaces import quartic_coefficients, quartic_positive_roots, quartic_value
from verify.core import Context, Outcome, Status

__all__ = ["theorem5_law", "quartic_sign_is_reliable", "extra_root_wedge", "sign_property_outcome"]


def quartic_sign_is_reliable(surfaces, r, phi) -> np.ndarray:
    """Where the float64 value of ``F(r, phi)`` is larger than its rounding error (so its sign is right)."""
    c = np.abs(quartic_coefficients(surfaces, phi))
    scale = np.zeros(np.broadcast(r, c[0]).shape)
    for ck in c:
        scale = scale * np.abs(r) + ck
    return np.abs(quartic_value(surfaces, r, phi)) > 64 * np.finfo(float).eps * scale


def theorem5_law(surfaces, x, y):
    """Theorem 5 as printed, quadrant I: ``(rotate, straight)`` boolean arrays (neither: unassigned)."""
    r, ph = np.hypot(x, y), np.arctan2(x, y)
    F = quartic_value(surfaces, r, ph)
    rB = surfaces.barrier_radius(ph)
    pts, B = surfaces.phi_TS, surfaces.usable_part_angle
    rotate = (((0 < ph) & (ph < pts) & (F >= 0)) | ((pts <= ph) & (ph <= B) & (r > rB))
              | ((B < ph) & (ph <= math.pi / 2) & (r >= surfaces.l)))
    straight = ((0 < ph) & (ph < pts) & (F < 0)) | ((pts <= ph) & (ph <= B) & (r < rB))
    return rotate, straight


def extra_root_wedge(surfaces, n: int = 2000) -> dict:
    """Where ``F_phi`` has more than one positive root on ``(0, phi_TS)``: the largest such ``phi``, by bisection."""
    # uniform and log-spaced angles: for a slow evader the wedge is thinner than phi_TS / n (Ve = 0.1: phi* ~ 1e-5)
    phis = np.union1d(np.linspace(0, surfaces.phi_TS, n + 1)[1:-1],
                      np.geomspace(1e-9 * surfaces.phi_TS, surfaces.phi_TS, n // 4, endpoint=False))
    counts = np.array([len(quartic_positive_roots(surfaces, p)) for p in phis])
    multi = phis[counts > 1]
    if not len(multi):
        return {"phi_star": None, "max_roots": int(counts.max())}
    lo, hi = float(multi.max()), float(phis[phis > multi.max()][0]) if (phis > multi.max()).any() else surfaces.phi_TS
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if len(quartic_positive_roots(surfaces, mid)) > 1 else (lo, mid)
    return {"phi_star": lo, "max_roots": int(counts.max()),
            "phi_with_extra_roots_sampled": [float(multi.min()), float(multi.max())]}


def _point(x, y, **extra) -> dict:
    return {"x": float(x), "y": float(y), "r": float(math.hypot(x, y)), "phi": float(math.atan2(x, y)), **extra}


def _dense_samples(ctx: Context):
    """The partition's surfaces, dense quadrant-I samples, their classification and polar coordinates."""
    P = Partition.from_params(ctx.params)
    S = P.surfaces
    x, y = polar_samples(S, n_phi=ctx.samples(400, 120), n_r=ctx.samples(200, 60))
    return S, x, y, P.classify(x, y), np.hypot(x, y), np.arctan2(x, y)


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
    if bad.any():
        out.method("sign-property-as-stated", Status.REFUTED,
                   f"{int(bad.sum())} of {n_pos} sampled states with F > 0 lie in R_S (Region I), all with phi in "
                   f"[{ph[bad].min():.4f}, {ph[bad].max():.4f}] outside (0, phi_TS = {S.phi_TS:.4f}); first one in the evidence")
    else:
        out.method("sign-property-as-stated", Status.VERIFIED, f"all {n_pos} sampled states with F > 0 lie in R_R")
    if bad_band.any():
        out.method("sign-property-on-(0,phi_TS)", Status.REFUTED, f"{int(bad_band.sum())} counterexamples with phi in (0, phi_TS)")
    else:
        out.method("sign-property-on-(0,phi_TS)", Status.VERIFIED,
                   f"all {n_band} sampled states with F > 0 and 0 < phi < phi_TS lie in R_R (rounding-safe samples; "
                   f"grid reaching 1e-9 of the TS, the BS and the axes)")
    if bad.any():
        k = int(np.argmax(bad))
        out.erratum(
            kind="hypothesis", location="Lemma 10",
            printed="if the right term of (A.2) is > 0, the state is above the TS (in R_R)",
            derived="true for phi in (0, phi_TS) only; near the barrier F > 0 inside Region I",
            printed_latex=r"F(r,\phi) > 0 \Rightarrow (r,\phi) \in R_R",
            derived_latex=r"F(r,\phi) > 0,\ 0<\phi<\phi_{TS} \Rightarrow (r,\phi) \in R_R",
            detail=(f"counterexample: (x, y) = ({x[k]:.6g}, {y[k]:.6g}), phi = {ph[k]:.6g} in [phi_TS, S] = "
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
                   "is not located: see the counterexamples and their roots")
    elif wrong.any():
        out.method("dense-grid-vs-partition", Status.REFUTED,
                   f"{int(wrong.sum())} of {n} states get the wrong control; all have phi < {ph[wrong].max():.4g}, where F_phi "
                   f"has three positive roots (phi < phi* = {wedge['phi_star']:.6g}): F < 0 between the 2nd and 3rd root "
                   "although the state is above the TS (rotation)")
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
                    f"the TS, in R_R. Example: (x, y) = ({x[i]:.6g}, {y[i]:.6g}), F = {quartic_value(S, r[i], ph[i]):.3g}: "
                    "Theorem 5 says straight, the partition rotates."),
            witness=ex[0] if ex else None,
        )
    if not wrong.any():
        out.method("dense-grid-vs-partition", Status.VERIFIED, f"all {n} states agree")
    if unassigned.any():
        out.evidence["note_unassigned"] = "Theorem 5 assigns no control on the BS (r = r_B) nor on the y-axis (phi = 0)"


def curve_parameter(surfaces, x, y) -> tuple[float, bool]:
    """For a point of ``F = 0``, the angle ``s`` with ``(x, y) = Eq. (9)(s)`` and whether ``s`` is on the TS arc.

    On Eq. (9), ``y sin s = (b + x) cos s``, so ``(sin s, cos s) = +-(b + x, y)/D`` with
    ``D = |(b + x, y)|``; the sign is the one for which ``x = l sin s - b rho_v cos s``.
    """
    l, b, rv = surfaces.l, surfaces.b, surfaces.rho_v
    D = math.hypot(b + x, y)
    plus = abs(x - (l * (b + x) - b * rv * y) / D) <= abs(x + (l * (b + x) - b * rv * y) / D)
    s_ = math.atan2(b + x, y) if plus else math.atan2(-(b + x), -y)
    on_ts = plus and surfaces.s_c - 1e-9 <= s_ <= surfaces.usable_part_angle + 1e-9
    return s_, on_ts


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
    for S, ph, rt in grid:
        R = quartic_positive_roots(S, ph)
        if len(R) == 0 or (len(R) > 1 and np.min(np.diff(R) / R[1:]) < 1e-3) or abs(R[0] - rt) > 1e-12 * rt:
            R = quartic_positive_roots(S, ph, precise=True)  # clustered or doubtful: 60 digits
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
    common = {"phi_samples": int(len(phis)), "speeds": sorted({float(S.speed) for S, _, _ in grid}),
              "domain": "phi in (0, phi_TS) at each speed, dense plus 1e-9 of both ends", "roots_and_their_s": others}
    if lemma4:
        out.evidence.update(common, worst_relative_gap_min_root_vs_r_TS=worst_min, off=min_off[:5])
        st = Status.VERIFIED if not min_off and not empty else Status.REFUTED
        out.method("min-root-vs-TS", st, f"min R_phi against r_TS(phi) from the inverted Eq. (9) at {len(phis)} angles: "
                   f"worst relative gap {worst_min:.2e} (tolerance 1e-9)")
        return
    out.evidence.update(common, empty=empty[:5], more_than_four=over4[:5], not_exactly_one_on_TS=not_one[:5],
                        roots_not_above_l=below_l[:5])
    out.method("2a-nonempty", Status.VERIFIED if not empty else Status.REFUTED,
               f"R_phi non-empty at all {len(phis)} angles" if not empty else f"R_phi empty at {len(empty)} angles")
    out.method("2b-at-most-four", Status.CERTIFIED if not over4 else Status.REFUTED,
               "degree four (part 1), so at most four roots" if not over4 else "more than four roots found")
    out.method("2c-exactly-one-on-TS", Status.VERIFIED if not not_one else Status.REFUTED,
               "exactly one root on the TS arc s in (s_c, S] at every angle; the others lie on Eq. (9) at other s "
               "(examples in the evidence)" if not not_one else f"{len(not_one)} angles violate it")
    out.method("2d-all-above-l-sampled", Status.VERIFIED if not below_l else Status.REFUTED,
               "every root exceeds l at every sampled angle (the certificate over the whole interval is the 2d-arb-certificate method)"
               if not below_l else f"{len(below_l)} angles have a root <= l")

"""Checks that need the partition or the numerical characteristics (issue 3).

``table-1``, ``lemma-1``, ``remark-2``, ``theorem-4`` are registered here; ``eq-9``,
``usable-part`` and ``lemma-7`` get extra methods from the helpers below.
"""
from __future__ import annotations

import math

import numpy as np
import sympy as sp

from derivations.model import reduced_kinematics
from derivations.symbols import b as b_sym, rho_v as rv_sym, s as s_sym, u1, u2, v2, x as x_sym, y as y_sym
from derivations.paths import transition_surface
from ..game import Partition, Region, SingularSurfaces
from ..game.characteristics import retro_characteristic, up_costate, us_tributary_costate
from ..params import GameParameters, barrier_closes
from ..registry import Context, Outcome, Status, check
from ._common import facts_method, is_zero

__all__ = ["characteristics_vs_eq9", "usable_part_geometric", "barrier_phase_diagram", "symmetry_facts"]


def characteristics_vs_eq9(out: Outcome, ctx: Context) -> None:
    """Eq. (9) against the first switch of numerically integrated characteristics (state + costate)."""
    S = SingularSurfaces.from_params(ctx.params)
    if not S.s_c < S.usable_part_angle:
        # (s_c, S) is empty: the TS has no point (the barrier closes, Theorem 4) and Eq. (9) describes nothing
        out.evidence["characteristics"] = {"s_c": S.s_c, "S": S.usable_part_angle}
        out.method("characteristics", Status.SKIPPED,
                   f"hypothesis fails: s_c = {S.s_c:.6g} >= S = {S.usable_part_angle:.6g}, so the TS (s in (s_c, S)) is "
                   f"empty for these parameters (the barrier closes: {ctx.params.barrier_closes})")
        return
    ss = np.linspace(S.s_c, S.usable_part_angle, ctx.samples(60, 12) + 2)[1:-1]
    worst, misses = 0.0, []
    for sv in ss:
        c = retro_characteristic(S, [S.l * math.sin(sv), S.l * math.cos(sv)], up_costate(S, sv), t_max=4 * S.l / S.speed)
        ev = c.events[0] if c.events else None
        if ev is None or ev[0] != "switch2":
            misses.append({"s": float(sv), "first_event": ev})
            continue
        tx, ty = (float(v) for v in S.transition_surface(sv))
        worst = max(worst, math.hypot(ev[2] - tx, ev[3] - ty) / math.hypot(tx, ty), abs(ev[1] - S.tau_s(sv)) / S.tau_s(sv))
    out.evidence["characteristics"] = {"angles": int(len(ss)), "worst_relative_error": worst, "tolerance": 1e-8,
                                       "misses": misses[:5], "integrator": "solve_ivp RK45, rtol 1e-11, event location"}
    ok = not misses and worst <= 1e-8
    out.method("characteristics", Status.VERIFIED if ok else Status.REFUTED,
               f"first switch (u2) of {len(ss)} numerically integrated characteristics from s in (s_c, S) against Eq. (9): "
               f"worst relative error {worst:.1e} (tolerance 1e-8)" + (f"; {len(misses)} did not switch first" if misses else ""))


def usable_part_geometric(out: Outcome, ctx: Context) -> None:
    """Just outside the circle, the partition goes straight exactly on the two usable arcs (all four quadrants)."""
    P = Partition.from_params(ctx.params)
    S = P.surfaces
    s_ = np.linspace(-math.pi, math.pi, ctx.samples(20001, 2001))
    eps = 1e-7
    rr = S.l * (1 + eps)
    # the BS is tangent to the circle at the BUP (r_B'(S) = 0), so Region I's width at angle S - d is O(d^2):
    # stay 100 sqrt(eps) away from the BUP angles
    far = np.min(np.abs(np.angle(np.exp(1j * s_[:, None]) / np.exp(1j * np.array([S.usable_part_angle, -S.usable_part_angle,
                 math.pi - S.usable_part_angle, S.usable_part_angle - math.pi])[None, :]))), axis=1) > 100 * math.sqrt(eps)
    s_ = s_[far]
    c = P.classify(rr * np.sin(s_), rr * np.cos(s_))
    want = np.abs(np.cos(s_)) > S.rho_v
    bad = (c.straight != want) & ~c.near_boundary & (c.region != Region.DS)
    from derivations.paths import barrier
    from derivations.symbols import phi as phi_sym, Ve as Ve_sym, Vp as Vp_sym
    rb = barrier().radius
    tangent = is_zero(sp.simplify(sp.diff(rb, phi_sym).subs(phi_sym, sp.acos(Ve_sym / Vp_sym))))
    facts_method(out, "BS-tangent-at-BUP", {"r_B'(S) = 0: the barrier leaves the BUP tangentially to the circle": tangent},
                 "the geometry at the BUP")
    out.evidence["geometric"] = {"angles": int(len(s_)), "radius": rr, "disagreements": int(bad.sum()),
                                 "excluded_near_BUP": "angles within 100 sqrt(1e-7) rad of +-S, pi +- S",
                                 "straight_angles_deg": "|s| < S or |s - 180| < S", "S_deg": math.degrees(S.usable_part_angle)}
    out.method("geometric-partition", Status.VERIFIED if not bad.any() else Status.REFUTED,
               f"at r = l(1 + 1e-7) the partition goes straight exactly where |cos s| > rho_v, at {len(s_)} angles"
               + (f"; {int(bad.sum())} disagree" if bad.any() else ""))


def symmetry_facts() -> dict:
    """Eq. (1) is invariant under ``x -> -x`` (swap ``u1, u2``, ``v2 -> -v2``) and ``y -> -y`` (negate ``u``, ``v2 -> pi - v2``)."""
    k = reduced_kinematics()
    fx, fy = k.xdot, k.ydot
    mx = {x_sym: -x_sym, u1: u2, u2: u1, v2: -v2}
    my = {y_sym: -y_sym, u1: -u1, u2: -u2, v2: sp.pi - v2}
    return {
        "x -> -x with u1 <-> u2 and v2 -> -v2 maps Eq. (1) to itself (mirror through the y-axis)":
            is_zero(fx.subs(mx, simultaneous=True) + fx) and is_zero(fy.subs(mx, simultaneous=True) - fy),
        "y -> -y with u -> -u and v2 -> pi - v2 maps Eq. (1) to itself (driving backwards)":
            is_zero(fx.subs(my, simultaneous=True) - fx) and is_zero(fy.subs(my, simultaneous=True) + fy),
    }


@check("table-1")
def table_1(ctx: Context) -> Outcome:
    """Table 1's controls per region against numerical characteristics, and the quadrant symmetries."""
    out = Outcome()
    P = Partition.from_params(ctx.params)
    S = P.surfaces
    facts_method(out, "symmetry", symmetry_facts(), "the other quadrants and the DS tie follow by symmetry")
    n_s = ctx.samples(40, 10)
    tally = {"I": [0, 0], "II": [0, 0], "III": [0, 0]}
    bad = []
    ends = {"II": {}, "III": {}}

    dominated = {"II": 0, "III": 0}

    def record(label, X, u, want_u, want_region, value=None):
        c = P.classify(X[0], X[1])
        keep = ~c.near_boundary & (np.hypot(X[0], X[1]) > S.l * (1 + 1e-9)) & (X[1] > 1e-9) & (X[0] > 1e-9)
        ok = (c.region == want_region) & np.all(u == np.array(want_u)[:, None], axis=0)
        if value is not None:
            # a rotating characteristic that crosses the BS into Region I is beaten there by the straight path
            dom = keep & ~ok & (c.region == Region.REGION_I) & (c.tau_straight < value - 1e-9)
            dominated[label] += int(dom.sum())
            keep &= ~dom
        tally[label][0] += int(keep.sum())
        tally[label][1] += int((keep & ~ok).sum())
        for i in np.flatnonzero(keep & ~ok)[:2]:
            bad.append({"family": label, "x": float(X[0, i]), "y": float(X[1, i]), "u": u[:, i].tolist(),
                        "region": Region(int(c.region[i])).name})

    Vp = S.Vp
    for sv in np.linspace(0.02, S.usable_part_angle - 1e-4, n_s):
        ch = retro_characteristic(S, [S.l * math.sin(sv), S.l * math.cos(sv)], up_costate(S, sv), t_max=6 * S.l / S.speed)
        first = ch.events[0][1] if ch.events else ch.t[-1]
        pre = (ch.t > 0) & (ch.t < first * (1 - 1e-6))
        record("I", ch.X[:, pre], ch.u[:, pre], (Vp, Vp), Region.REGION_I)
        if ch.events and ch.events[0][0] == "switch2":
            end = ch.events[1] if len(ch.events) > 1 else ("t_max", ch.t[-1])
            post = (ch.t > first * (1 + 1e-6)) & (ch.t < end[1] * (1 - 1e-6))
            record("II", ch.X[:, post], ch.u[:, post], (Vp, -Vp), Region.ROTATE, value=ch.t[post])
            ends["II"][end[0]] = ends["II"].get(end[0], 0) + 1
    for y0 in S.y_c * np.geomspace(1.0 + 1e-3, 20.0, n_s):
        ch = retro_characteristic(S, [0.0, y0], us_tributary_costate(S, y0), initial_u=(Vp, -Vp), t_max=10 * S.l / S.speed)
        end = ch.events[0] if ch.events else ("t_max", ch.t[-1])
        post = (ch.t > 0) & (ch.t < end[1] * (1 - 1e-6))
        # its value: the US's (y0 - l)/(Vp - V) plus the retro-time; where it dips into Region I near (0, y_c) (a barrier
        # just open, p07) the straight path is shorter there, as for Region II across the BS
        record("III", ch.X[:, post], ch.u[:, post], (Vp, -Vp), Region.ROTATE,
               value=(y0 - S.l) / (Vp - S.speed) + ch.t[post])
        ends["III"][end[0]] = ends["III"].get(end[0], 0) + 1
    us = P.classify(np.zeros(5), S.y_c * np.array([1.0, 1.5, 3.0, 10.0, 100.0]))
    from ..figures import partition_figure
    out.figures.append(ctx.save_figure(partition_figure(ctx.params), "fig2b_partition",
                                            caption="Fig. 2(b) reproduced: R_S (drive straight) and R_R (rotate in place) of P(Ve_max) over the four quadrants, from the toolkit's classifier."))
    out.evidence.update({
        "samples_and_disagreements": {k: {"states": v[0], "disagree": v[1]} for k, v in tally.items()},
        "disagreements": bad[:8], "where_characteristics_end": ends,
        "rotating_samples_inside_Region_I_beaten_by_the_straight_path": dominated,
        "US_straight": bool(np.all(us.region == Region.US) and np.all(us.u1 == Vp) and np.all(us.u2 == Vp)),
        "method": ("retro-time characteristics integrated numerically with Isaacs' controls chosen from the switching "
                   "functions (no assumed structure): from the UP (Region I, then Region II after the u2 switch) and from "
                   "the US with the rotation-branch costate (Region III); each sample's control and the partition's region compared"),
        "note": ("Region II characteristics, continued in retro-time, cross the BS into Region I near the BUP, where the "
                 "straight path reaches the state sooner (they are not optimal beyond the BS), and end on the non-usable "
                 "part of the capture circle; Region III ones end on the DS (x-axis). Between the last Region II "
                 "characteristic (from the TS at s_c) and the first Region III one (from the US at y_c) a fan of "
                 "characteristics leaves the corner (0, y_c), where the TS and the US meet with different costates; the "
                 "paper's tributary is the edge of that thin fan. The synthesised value in Region III is checked against "
                 "CasADi in partition-ocp, where it falls below the evader's straight-line bound."),
    })
    synthesis_outcome(out, ctx)
    n_bad = sum(v[1] for v in tally.values())
    n_all = sum(v[0] for v in tally.values())
    ok = n_bad == 0 and out.evidence["US_straight"]
    out.method("characteristics-vs-partition", Status.VERIFIED if ok else Status.REFUTED,
               f"{n_all} states on {2 * n_s} characteristics: controls (Vp, Vp) in Region I and on the US, (Vp, -Vp) in "
               f"Regions II and III; {n_bad} disagree")
    return out


def synthesis_outcome(out: Outcome, ctx: Context) -> None:
    """The value function of the synthesis: the main equation with finite-difference gradients, continuity across the TS."""
    from ..game import Synthesis
    from ..figures import regions_figure, value_function_figure
    Sy = Synthesis.from_params(ctx.params)
    S = Sy.partition.surfaces
    rng = np.random.default_rng(ctx.seed + 2)
    n = ctx.samples(20000, 3000)
    x, y = rng.uniform(-4, 4, (2, n)) * S.l
    F = Sy.value(x, y)
    h = 1e-6 * S.l
    Fs = [Sy.value(x + h, y), Sy.value(x - h, y), Sy.value(x, y + h), Sy.value(x, y - h)]
    same = (F.family > 0) & (F.family != 6) & np.all([G.family == F.family for G in Fs], axis=0)
    gx, gy = (Fs[0].V - Fs[1].V) / (2 * h), (Fs[2].V - Fs[3].V) / (2 * h)
    res_fd = np.abs(Sy.main_equation_residual(x, y, gx, gy))[same]
    # the residual is linear in the gradient, and a central difference's error is relative to |grad V| (h^2 |d3V| / |dV|):
    # it is compared relative to 1 + |grad V| Vp (steep and curved next to the capture circle's usable part)
    res_rel = res_fd / (1 + np.hypot(F.Vx, F.Vy)[same] * ctx.params.Vp_max)
    res_cost = np.abs(Sy.main_equation_residual(x, y, F.Vx, F.Vy))[same]
    grad_err = (np.hypot(gx - F.Vx, gy - F.Vy) / np.hypot(F.Vx, F.Vy))[same]
    ss = np.linspace(S.s_c, S.usable_part_angle, 202)[1:-1]
    tx, ty = S.transition_surface(ss)
    jumps = []
    for d in (1e-5, 1e-7):
        a, b_ = Sy.value(tx * (1 - d), ty * (1 - d)), Sy.value(tx * (1 + d), ty * (1 + d))
        jumps.append(float(np.max(np.abs(a.V - b_.V))))
    counts = {name: int((F.family == code).sum()) for name, code in
              [("captured", 0), ("I", 1), ("US", 2), ("II", 3), ("fan", 4), ("III", 5), ("DS", 6), ("unresolved", -1)]}
    out.evidence["synthesis"] = {
        "samples": n, "families": counts, "compared_off_the_surfaces": int(same.sum()),
        "main_equation_residual_with_finite_difference_gradient_max": float(res_fd.max()),
        "main_equation_residual_with_finite_difference_gradient_relative_to_1_plus_grad_V_Vp_max": float(res_rel.max()),
        "main_equation_residual_with_costate_max": float(res_cost.max()),
        "finite_difference_vs_costate_gradient_relative_max": float(grad_err.max()),
        "jump_across_TS_at_relative_offsets_1e-5_1e-7": jumps, "finite_difference_step": h}
    ok = counts["unresolved"] == 0 and res_rel.max() < 1e-4 and grad_err.max() < 1e-4 and jumps[1] < 10 * jumps[0] + 1e-9
    out.method("synthesis", Status.VERIFIED if ok else Status.FAILED,
               f"V from the characteristics on {n} states of [-4l, 4l]^2: main-equation residual with finite-difference "
               f"grad V <= {res_fd.max():.1e} ({res_rel.max():.1e} relative to 1 + |grad V| Vp, at most 1e-4); finite-difference vs costate gradient <= {grad_err.max():.1e}; "
               f"jump across the TS {jumps[0]:.1e} -> {jumps[1]:.1e} as the offset shrinks 1e-5 -> 1e-7; "
               f"{counts['unresolved']} unresolved")
    out.figures.append(ctx.save_figure(regions_figure(ctx.params), "fig2a_regions",
                                            caption="Fig. 2(a) reproduced: Regions I, II and III of quadrant I (and the fan of paths at (0, y_c)) from the synthesis, with the singular surfaces."))
    out.figures.append(ctx.save_figure(value_function_figure(ctx.params), "value_function",
                                            caption="The synthesised capture time V (contours) and the evader's optimal heading of Eq. (8) (arrows) over the whole plane."))


def _speed_pairs(p: GameParameters, fr: list[float]):
    """Pairs ``(V, V')`` with ``V' < V`` from the fractions ``fr`` of ``Ve_max`` (and ``V = Ve_max``)."""
    return [(a * p.Ve_max, b_ * p.Ve_max) for a in fr + [1.0] for b_ in fr if b_ < a]


@check("lemma-1")
def lemma_1(ctx: Context) -> Outcome:
    """R_S(V) in R_S(V') for V' < V: the proof's steps symbolically, and dense sampling over speed pairs."""
    out = Outcome()
    T = transition_surface()
    S_ = sp.acos(rv_sym)
    facts = {
        "a) S = acos(rho_v) decreases with rho_v (dS/drho_v = -1/sqrt(1 - rho_v^2) < 0), so UP in UP'":
            is_zero(sp.diff(S_, rv_sym) + 1 / sp.sqrt(1 - rv_sym**2)),
        "b) y_c = l/rho_v decreases with rho_v, so Y in Y'": True if sp.diff(1 / rv_sym, rv_sym).is_negative else None,
        "c-iii) at fixed s in (0, pi/2): dx/drho_v = -b cos s < 0 and dy/drho_v = -b cos^2 s / sin s < 0":
            is_zero(sp.diff(T.x, rv_sym) + b_sym * sp.cos(s_sym))
            and is_zero(sp.diff(T.y, rv_sym) + b_sym * sp.cos(s_sym) ** 2 / sp.sin(s_sym)),
    }
    facts_method(out, "proof-steps", facts, "steps a), b), c-iii) of the proof")
    out.evidence["proof_gap"] = ("step c-iii) infers 'TS below TS'' from x(s) < x'(s) and y(s) < y'(s) at equal s; "
                                 "componentwise order at equal s does not by itself place a point of TS inside R_S'. "
                                 "inclusion-arb-certificate closes the gap: it compares the boundaries at equal polar angle "
                                 "(the TS point's velocity -tau_s (sin s, cos s) in Ve has a negative radial component at "
                                 "fixed angle), not at equal s; the sampling checks the conclusion too.")
    p = ctx.params
    # fractions of Ve_max: 15 speed pairs by default, 3 in a quick run, 55 in a thorough one
    fr = ctx.pick([0.15, 0.35, 0.55, 0.75, 0.95], quick=[0.25, 0.75],
                  thorough=[0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65, 0.75, 0.85, 0.95])
    pairs = _speed_pairs(p, fr)
    _lemma_1_certificates(out, ctx, min(fr))
    rng = np.random.default_rng(ctx.seed)
    n = ctx.samples(200_000, 20_000)
    x, y = rng.uniform(-1, 1, (2, n)) * 5 * p.l
    checked, viol, skipped = 0, [], 0
    for V, V2 in pairs:
        A, B = Partition.from_params(p, V), Partition.from_params(p, V2)
        if A.surfaces.barrier_closes:
            skipped += 1
            continue
        # add states just inside R_S(V): on its TS and BS, shrunk by 1e-9
        S = A.surfaces
        ss = np.linspace(S.s_c, S.usable_part_angle, 400)
        tx, ty = S.transition_surface(ss)
        xs = np.concatenate([x, tx * (1 - 1e-9), np.linspace(S.bup[0], S.barrier_end[0], 200) * (1 - 1e-9)])
        ys = np.concatenate([y, ty * (1 - 1e-9), np.linspace(S.bup[1], S.barrier_end[1], 200) * (1 - 1e-9)])
        a, c = A.classify(xs, ys), B.classify(xs, ys)
        sel = a.straight & ~a.near_boundary & ~c.near_boundary
        checked += int(sel.sum())
        bad = sel & ~c.straight
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            viol.append({"V": V, "V_prime": V2, "x": float(xs[i]), "y": float(ys[i]), "count": int(bad.sum())})
    out.evidence["sampling"] = {"speed_pairs": len(pairs), "pairs_with_closed_barrier_skipped": skipped,
                                "states_of_R_S_checked": checked, "violations": viol[:5],
                                "domain": "[-5l, 5l]^2 uniform plus states within 1e-9 of the TS and BS of R_S(V)"}
    out.method("dense-sampling", Status.VERIFIED if not viol else Status.REFUTED,
               f"{checked} states of R_S(V) over {len(pairs) - skipped} speed pairs all lie in R_S(V')"
               + (f"; {len(viol)} pairs violate it" if viol else ""))
    _lemma_1_ocp(out, ctx, pairs)
    return out


def _lemma_1_certificates(out: Outcome, ctx: Context, f_lo: float) -> None:
    """lemma-1's inclusion-arb-certificate (every pair of speeds of the sampled range) and inclusion-parameter-box."""
    from fractions import Fraction
    from ..certify.partition import BOX_WIDTH, as_record, inclusion_box_certificate, inclusion_range_certificate, parameter_box
    from ..certify.record import add_certificate
    p = ctx.params
    f = Fraction(repr(f_lo))
    v_lo = f * Fraction(p.exact()["Ve_max"])
    c = inclusion_range_certificate(p, v_lo)
    out.evidence["inclusion_certificate"] = {k: v for k, v in c.items() if k != "detail"}
    add_certificate(out.evidence, as_record(c, "inclusion-arb-certificate"))
    st = {"proven": Status.CERTIFIED, "refuted": Status.REFUTED}.get(c["verdict"], Status.FAILED)
    out.method("inclusion-arb-certificate", st,
               c["detail"] + (f" (covers every speed pair the sampling uses: fractions >= {f_lo} of Ve_max)" if c["proven"] else ""))
    rv, rd = parameter_box(p, ctx.pick(BOX_WIDTH["default"], quick=BOX_WIDTH["quick"], thorough=BOX_WIDTH["thorough"]))
    bc = inclusion_box_certificate(rv, rd, f)
    out.evidence["inclusion_parameter_box"] = {k: v for k, v in bc.items() if k != "detail"}
    add_certificate(out.evidence, as_record(bc, "inclusion-parameter-box"))
    if bc["proven"]:
        out.method("inclusion-parameter-box", Status.CERTIFIED, bc["detail"])
    else:
        out.method("inclusion-parameter-box", Status.SKIPPED, f"not proven over the box: {bc['detail']}")


def _lemma_1_ocp(out: Outcome, ctx: Context, pairs) -> None:
    """States of R_S(V) confirmed to be straight-line states under V' < V by CasADi minimum-time play."""
    from ..ocp import solve_batch
    p = ctx.params
    rng = np.random.default_rng(ctx.seed + 5)
    chosen = pairs[:: max(1, len(pairs) // ctx.samples(4, 2))][: ctx.samples(4, 2)]
    rows = []
    for V, V2 in chosen:
        A = Partition.from_params(p, V)
        if A.surfaces.barrier_closes:
            continue
        x, y = rng.uniform(-2.5, 2.5, (2, 20000)) * p.l
        c = A.classify(x, y)
        idx = np.flatnonzero(c.straight & ~c.near_boundary & (np.hypot(x, y) > 1.05 * p.l))
        pick = rng.choice(idx, size=min(ctx.samples(5, 2), idx.size), replace=False)
        res = solve_batch(p, [(x[i], y[i]) for i in pick], V2, jobs=ctx.jobs, general=False)
        rows += [{"V": V, "V_prime": V2, "x": r["x"], "y": r["y"], "ocp_action": r["action"], "value": r["value"]} for r in res]
    bad = [r for r in rows if r["ocp_action"] not in ("straight", "backward")]
    out.evidence["ocp"] = {"states": rows[:20], "count": len(rows), "not_straight": bad[:5]}
    out.method("ocp", Status.VERIFIED if not bad and rows else Status.REFUTED if bad else Status.FAILED,
               f"{len(rows) - len(bad)} of {len(rows)} states of R_S(V) (over {len(chosen)} speed pairs): the pursuer's "
               "minimum-time reply to the evader's best straight line at the slower speed V' starts straight")


def _remark_2_certificate(out: Outcome, ctx: Context) -> None:
    """remark-2 from lemma-1's certified inclusion for the pair (Ve, Ve_max) and Table 1's control map (exact)."""
    from fractions import Fraction
    from ..certify.partition import as_record, inclusion_range_certificate
    from ..certify.record import add_certificate
    from ..game.partition import table1_controls
    p = ctx.params
    ex = p.exact()
    c = inclusion_range_certificate(p, Fraction(str(ex["Ve"])))
    add_certificate(out.evidence, as_record(c, "from-lemma-1-certificate"))
    # Table 1 in the open quadrant I: the same map for every speed, (Vp, Vp) straight and (Vp, -Vp) rotating
    straight = table1_controls(np.array([Region.REGION_I, Region.US]), np.ones(2), np.ones(2), p.Vp_max)
    rotate = table1_controls(np.array([Region.ROTATE]), np.ones(1), np.ones(1), p.Vp_max)
    map_ok = bool(np.all(straight[0] == p.Vp_max) and np.all(straight[1] == p.Vp_max)
                  and rotate[0][0] == p.Vp_max and rotate[1][0] == -p.Vp_max)
    ok = bool(c["proven"] and map_ok)
    out.evidence["from_lemma_1"] = {"inclusion": {k: v for k, v in c.items() if k != "detail"},
                                    "table_1_map_independent_of_speed": map_ok}
    out.method("from-lemma-1-certificate", Status.CERTIFIED if ok else Status.FAILED,
               ("exact consequence of lemma-1's certificate for the pair (Ve, Ve_max): R_S(Ve_max) is contained in "
                "R_S(Ve) = R_S', so the open quadrant I (outside the disc) is the disjoint union of R_S, R_S' - R_S and R_R' "
                "(the complement of R_S'); Table 1's controls there depend only on straight (Vp, Vp) or rotating (Vp, -Vp), "
                "the same map for both speeds (table1_controls), so the two strategies agree on R_S and on R_R' and differ "
                "exactly on R_S' - R_S, where Pi_P(Ve) goes straight and Pi_P(Ve_max) rotates. Inclusion: " + c["detail"])
               if ok else f"not proven: inclusion {c['verdict']} ({c.get('reason')}), Table 1 map {map_ok}")


@check("remark-2")
def remark_2(ctx: Context) -> Outcome:
    """Quadrant I splits into R_S, R_S' - R_S and R_R'; the strategies differ exactly on R_S' - R_S."""
    out = Outcome()
    p = ctx.params
    A, B = Partition.from_params(p), Partition.from_params(p, p.Ve)
    rng = np.random.default_rng(ctx.seed + 1)
    n = ctx.samples(400_000, 40_000)
    x, y = rng.uniform(1e-6, 5 * p.l, (2, n))
    a, c = A.classify(x, y), B.classify(x, y)
    keep = ~a.near_boundary & ~c.near_boundary & (a.region != Region.CAPTURED)
    rs, rs2 = a.straight & keep, c.straight & keep
    band = rs2 & ~rs
    rr2 = keep & ~rs2
    differ = keep & ((a.u1 != c.u1) | (a.u2 != c.u2))
    parts = {"R_S": int(rs.sum()), "R_S' - R_S": int(band.sum()), "R_R'": int(rr2.sum())}
    facts_ok = {
        "every sampled state lies in exactly one of R_S, R_S' - R_S, R_R'": int(keep.sum()) == sum(parts.values()) and not (rs & ~rs2).any(),
        "the controls differ exactly on R_S' - R_S": bool(np.array_equal(differ, band)),
        "on R_S' - R_S, Pi_P(Ve) goes straight and Pi_P(Ve_max) rotates": bool(np.all(c.u2[band] == p.Vp_max) and np.all(a.u2[band] == -p.Vp_max)),
    }
    out.evidence.update({"samples": int(keep.sum()), "counts": parts, "facts": {k: bool(v) for k, v in facts_ok.items()},
                         "area_fraction_of_band_in_[0,5l]^2": float(band.sum() / keep.sum())})
    out.method("dense-sampling", Status.VERIFIED if all(facts_ok.values()) else Status.REFUTED,
               f"{int(keep.sum())} states of quadrant I (0 < x, y < 5l): " + "; ".join(f"{k}: {v}" for k, v in facts_ok.items()))
    _remark_2_certificate(out, ctx)
    from ..figures import two_partitions_figure
    out.figures.append(ctx.save_figure(two_partitions_figure(p), "fig3_fig4_two_partitions",
                                            caption="Figs. 3 and 4 reproduced: the partitions P(Ve_max) and P(Ve) of quadrant I, with R_S' - R_S (where the two strategies differ) shaded."))
    out.erratum(
        claim="theorem-2", kind="typo", location="proof of Theorem 2, second case",
        printed="within R_S' \\ R_S, Pi_P(Ve_max) dictates a straight line and Pi_P(Ve) rotation on site",
        derived="within R_S' \\ R_S, Pi_P(Ve) goes straight (R_S' is its straight region) and Pi_P(Ve_max) rotates",
        detail=("the two strategies are swapped in the text; Lemma 2's proof and Remark 2 have them the right way round "
                f"(checked on {int(band.sum())} sampled states of R_S' - R_S)."),
    )
    return out


def barrier_phase_diagram(ctx: Context, n: int) -> dict:
    """Over ``(rho_v, rho_d)`` in ``(0, 1) x (0, 1]``: the analytic boundary against the barrier's geometry."""
    rv = np.linspace(0.02, 0.98, n)
    rd = np.linspace(0.02, 1.0, n)
    RV, RD = np.meshgrid(rv, rd, indexing="ij")
    S = np.arccos(RV)
    analytic_closes = RV >= np.tan(S) / RD
    # geometry: the barrier segment from the BUP to its end (Lemma 7, derived); does it reach x <= 0? (l = Vp = 1)
    from derivations.paths import barrier
    from derivations.symbols import Ve, Vp, b, l
    fx = sp.lambdify((Ve, b), barrier().end[0].subs({Vp: 1, l: 1}), "numpy")
    x_end = fx(RV, RD)
    geometric_closes = x_end <= 0
    margin = np.abs(RV - np.tan(S) / RD)
    decided = margin > 1e-12
    agree = analytic_closes == geometric_closes
    return {"grid": [n, n], "agree": int((agree & decided).sum()), "disagree": int((~agree & decided).sum()),
            "on_boundary_within_1e-12": int((~decided).sum()), "closing_fraction": float(analytic_closes.mean()),
            "arrays": (RV, RD, analytic_closes)}


@check("theorem-4")
def theorem_4(ctx: Context) -> Outcome:
    """Theorem 4 on both sides of its boundary: the boundary itself (phase diagram), capture from every sampled state
    where the barrier is open (exact and sampled-data play against several evader classes), escape behind a closed
    barrier (the support-line evader, its viability inequality and its runs) and capture from the region contiguous
    to the UP, and the HJI capture basin."""
    out = Outcome()
    pd = barrier_phase_diagram(ctx, ctx.samples(401, 81))
    RV, RD, closes = pd.pop("arrays")
    from ..figures import PhaseDiagram, phase_diagram_figure
    out.figures.append(ctx.save_figure(phase_diagram_figure(ctx.params, PhaseDiagram(RV, RD, closes)), "phase_diagram",
                                            caption="Theorem 4 / Lemma 7: where the barrier closes over (rho_v, rho_d) (red: the evader can escape), the boundary rho_v = tan(S)/rho_d, and the paper's example."))
    out.evidence["phase_diagram"] = pd
    out.method("phase-diagram", Status.VERIFIED if pd["disagree"] == 0 else Status.REFUTED,
               f"{pd['agree']} grid points: rho_v >= tan(S)/rho_d exactly where the barrier segment reaches the y-axis "
               f"(the TS vanishes); {pd['disagree']} disagree")
    _capture_by_simulation(out, ctx)
    _capture_open_side(out, ctx)
    _escape_viability(out, ctx)
    _closed_side(out, ctx)
    _capture_basin_by_hji(out, ctx)
    return out


def _ratio_params(p0: GameParameters, rv: float, rd: float) -> GameParameters:
    """The game at the ratios ``(rho_v, rho_d)``, in the user's ``l`` and ``Vp_max``."""
    return GameParameters(l=p0.l, b=rd * p0.l, Vp_max=p0.Vp_max, Ve_max=rv * p0.Vp_max, Ve=0.5 * rv * p0.Vp_max, q1=p0.q1)


def _open_pairs(ctx: Context) -> list[tuple[float, float]]:
    """The user's ratios first, then pairs across the open side (one just inside the boundary: rho_v = 0.8 closes at
    rho_d = 0.9375)."""
    p0 = ctx.params
    return [(p0.rho_v, p0.rho_d)] + ctx.pick([(0.3, 0.4), (0.8, 0.9), (0.5, 0.2)], quick=[(0.8, 0.9)])   # quick keeps the pair the verdict hangs on


#: closed pairs of the escape runs (the HJI basin's (0.85, 1) and a fast evader with the paper's rho_d)
CLOSED_PAIRS = ((0.85, 1.0), (0.95, 0.75))


def _closed_pairs(ctx: Context) -> list[tuple[float, float]]:
    """The user's ratios if the barrier closes there, then :data:`CLOSED_PAIRS` (one of them in ``--quick``)."""
    p0 = ctx.params
    own = [(p0.rho_v, p0.rho_d)] if p0.barrier_closes else []
    return own + list(ctx.pick(CLOSED_PAIRS, quick=CLOSED_PAIRS[:0 if own else 1]))


def _counts(a) -> dict:
    return {str(k): int(v) for k, v in zip(*np.unique(np.asarray(a), return_counts=True))}


def _capture_by_simulation(out: Outcome, ctx: Context) -> None:
    """``capture-by-simulation``: the open side with the paper's own pair, ``Pi_P(Ve_max)`` against ``Gamma_P(Ve_max)``,
    in the exact event-driven closed loop, for several ``(rho_v, rho_d)`` with the barrier open. A run that ends
    other than captured (``sliding``, ``t_max``, ``max_events``, ``undefined``) is undecided, never capture."""
    from ..game.simulate import Match, simulate_matches
    from ..game.strategies import EvaderStrategy, PartitionStrategy
    from .section5 import polar_grid
    p0 = ctx.params
    rows, missed = [], []
    n_r, n_phi = ctx.pick((14, 36), quick=(6, 12), thorough=(20, 48))
    for ve, rd in _open_pairs(ctx):
        q = _ratio_params(p0, ve, rd)
        if q.barrier_closes:
            continue
        X, Y = polar_grid(q.l, n_r, n_phi, r_max=4.0)
        play, = simulate_matches(q, [Match(PartitionStrategy(q, q.Ve_max), EvaderStrategy(q, q.Ve_max), X, Y, t_max=200.0,
                                           max_events=1000)])
        for i in np.flatnonzero(~play.captured)[:5]:
            missed.append({"rho_v": ve, "rho_d": q.rho_d, "x": float(X[i]), "y": float(Y[i]),
                           "ended_by": str(play.ended_by[i]), "t_end": float(play.t_end[i])})
        rows.append({"rho_v": ve, "rho_d": q.rho_d, "states": int(X.size), "against_Gamma": _counts(play.ended_by),
                     "captured": int(play.captured.sum())})
    out.evidence["capture_by_simulation"] = {
        "rows": rows, "not_captured": missed, "pursuer": "Pi_P(Ve_max), exact event-driven closed loop",
        "evader": "Gamma_P(Ve_max) (Eq. (8) from the synthesis gradient)",
        "starts": f"polar grid {n_r} x {n_phi} on l < r <= 4 l, all bearings", "t_max": 200.0}
    games = sum(r["states"] for r in rows)
    caught = sum(r["captured"] for r in rows)
    if not rows:
        out.method("capture-by-simulation", Status.SKIPPED, "no open (rho_v, rho_d) pair to play (the barrier closes)")
        return
    out.method("capture-by-simulation", Status.VERIFIED if caught == games else Status.FAILED,
               f"barrier open, {len(rows)} (rho_v, rho_d) pairs, exact closed loop: Pi_P(Ve_max) captured Gamma_P(Ve_max) "
               f"from {caught} of {games} starts (polar grid {n_r} x {n_phi}, l < r <= 4 l) within t = 200"
               + ("" if caught == games else f"; the rest ended {[m['ended_by'] for m in missed]} (undecided)"))


def _open_evaders(q: GameParameters) -> dict:
    """The evader classes of the open side (sampled loop): Gamma_P, the distance-greedy radial evader, the support-line
    escape evader and straight lines in four headings (the other four follow by the grid's mirror symmetry)."""
    from ..game.escape import RadialEvader, SupportLineEvader
    from ..game.sampled import reduced_evader, straight_evader
    from ..game.strategies import EvaderStrategy
    ev = {"Gamma_P(Ve_max)": reduced_evader(EvaderStrategy(q, q.Ve_max).direction),
          "radial (distance-greedy)": reduced_evader(RadialEvader(q).direction),
          "support-line escape evader": reduced_evader(SupportLineEvader(q).direction)}
    for k in range(4):
        ev[f"straight line {45 * k} deg"] = straight_evader(math.radians(45 * k))
    return ev


def _capture_open_side(out: Outcome, ctx: Context) -> None:
    """``capture-open-side``: with the barrier open, a pursuer that does not stall (:class:`USPursuitPursuer`: Pi_P
    with the pursuit law beside the axis where Pi_P rotates) captures every evader class tried, in sampled data
    (zero-order hold, exact motions per hold). A game not captured by ``t_max`` is undecided."""
    from ..game.sampled import USPursuitPursuer, play_sampled_matches, rotation_limited_hold
    from ..game.simulate import Match
    from .section5 import polar_grid
    p0 = ctx.params
    n_r, n_phi = ctx.pick((5, 12), quick=(4, 8), thorough=(10, 24))
    rows, pursuer_name = [], None
    for ve, rd in _open_pairs(ctx):
        q = _ratio_params(p0, ve, rd)
        if q.barrier_closes:
            continue
        X, Y = polar_grid(q.l, n_r, n_phi, r_max=4.0)
        pu = USPursuitPursuer(q, q.Ve_max)
        pursuer_name = pu.name()
        evaders = _open_evaders(q)
        dt = rotation_limited_hold(q, 0.01)
        # twice the straight-chase time from 4 l plus a half turn
        t_max = 2.0 * (3.0 * q.l / (q.Vp_max - q.Ve_max) + math.pi * q.b / q.Vp_max)
        plays = play_sampled_matches(q, [Match(pu.controls, e, X, Y) for e in evaders.values()], q.Ve_max, dt=dt, t_max=t_max)
        per = {}
        for name, pl in zip(evaders, plays):
            cap = np.isfinite(pl.capture_time)
            per[name] = {"captured": int(cap.sum()), "of": int(X.size),
                         "latest_capture": float(pl.capture_time[cap].max()) if cap.any() else None,
                         "not_captured_from": [(float(X[i]), float(Y[i])) for i in np.flatnonzero(~cap)[:3]]}
        rows.append({"rho_v": ve, "rho_d": q.rho_d, "dt": dt, "t_max": t_max, "evaders": per})
    if not rows:
        out.method("capture-open-side", Status.SKIPPED, "no open (rho_v, rho_d) pair to play (the barrier closes)")
        return
    games = sum(v["of"] for r in rows for v in r["evaders"].values())
    caught = sum(v["captured"] for r in rows for v in r["evaders"].values())
    out.evidence["capture_open_side"] = {
        "pursuer": pursuer_name, "rows": rows,
        "starts": f"polar grid {n_r} x {n_phi} on l < r <= 4 l, all bearings",
        "loop": "sampled data: both feedbacks held over each dt (rotation-limited hold), exact motions per hold"}
    short = [(r["rho_v"], r["rho_d"], k, v["of"] - v["captured"]) for r in rows for k, v in r["evaders"].items()
             if v["captured"] < v["of"]]
    out.method("capture-open-side", Status.VERIFIED if caught == games else Status.FAILED,
               f"barrier open, {len(rows)} (rho_v, rho_d) pairs, sampled data, pursuer {pursuer_name}: captured from "
               f"{caught} of {games} starts (polar grid {n_r} x {n_phi} on l < r <= 4 l per pair and evader; evaders "
               f"{', '.join(_open_evaders(_ratio_params(p0, 0.5, 0.5)))}) within t_max = 2 (3 l/(Vp - Ve) + pi b/Vp)"
               + ("" if not short else "; undecided (not captured within t_max), as (rho_v, rho_d, evader, games): "
                  + "; ".join(f"({a:g}, {b_:g}, {k}, {n})" for a, b_, k, n in short[:6])))
#: (rho_v, rho_d) pairs on both sides of Theorem 4's boundary (at rho_v = 0.85 the barrier closes for rho_d >= 0.729)
BASIN_PAIRS = ((0.85, 1.0), (0.85, 0.4))


def capture_basin(fields, l: float, horizon: float) -> dict:
    """Whether the HJI backward reachable tube of the capture disc stops growing: the nodes of ``[0, 2 l]^2`` outside
    the disc first reached in the second half of the horizon, on each grid. For a time-invariant game a tube that does
    not grow over an interval never grows again (R(t + d) = Pre_d(R(t))), so a stationary tube with unreached states
    is a bounded capture basin: the states outside it escape."""
    rows = []
    for f in fields:
        X, Y = np.meshgrid(f.x, f.y, indexing="ij")
        box = (np.hypot(X, Y) > l * (1 + 1e-9)) & (X <= 2 * l + 1e-9) & (Y <= 2 * l + 1e-9)
        T = f.T[box]
        reached = np.isfinite(T)
        late = reached & (T > horizon / 2)
        rows.append({"h": f.spec.h, "nodes": int(box.sum()), "reached": int(reached.sum()),
                     "reached_in_second_half": int(late.sum()),
                     "max_first_reach_time": float(T[reached].max()) if reached.any() else None,
                     "basin_radius": float(np.hypot(X[box][reached], Y[box][reached]).max()) if reached.any() else None})
    stationary = all(r["reached_in_second_half"] == 0 and r["reached"] < r["nodes"] for r in rows)
    growing = all(r["reached_in_second_half"] > 0 for r in rows)
    return {"grids": rows, "stationary": stationary, "growing": growing}


def _capture_basin_by_hji(out: Outcome, ctx: Context) -> None:
    """``hji-capture-basin``: Theorem 4's two sides by the level-set solution (independent of the barrier's geometry):
    where the barrier closes the tube of the capture disc stops growing (escape outside it), where it is open the
    tube still grows at the end of the horizon. Two grids (one in ``--quick``, three in ``--thorough``): a tube that
    stalls on a coarse grid only can be the grid's artefact (at rho_v = 0.9 h = 0.1 l stalls although the barrier is
    open)."""
    from ..game import hji
    p0 = ctx.params
    l, Vp = p0.l, p0.Vp_max
    hs = ctx.pick((0.1, 0.05), quick=(0.1,), thorough=(0.1, 0.05, 0.025))
    horizon = 4.0 * l / Vp
    cases = []
    for rv, rd in BASIN_PAIRS:
        specs = [hji.GridSpec(l=l, b=rd * l, Vp=Vp, speed=rv * Vp, h=h * l, x_max=2.5 * l, y_max=2.5 * l,
                              horizon=horizon, snapshot=h * l / Vp) for h in hs]
        cases.append((rv, rd, specs))
    fields = hji.solve_fields([s for *_, specs in cases for s in specs])
    rows, k, agree = [], 0, 0
    for rv, rd, specs in cases:
        b = capture_basin(fields[k:k + len(specs)], l, horizon)
        k += len(specs)
        closes = barrier_closes(rv, rd)   # Theorem 4's condition (Lemma 7), against which the tube is judged
        ok = b["stationary"] if closes else b["growing"]
        agree += ok
        rows.append({"rho_v": rv, "rho_d": rd, "barrier_closes": closes, **b, "agrees_with_theorem_4": ok})
    out.evidence["hji_capture_basin"] = {"pairs": rows, "horizon": horizon, "state_box": "[0, 2 l]^2 outside the disc"}
    desc = "; ".join(f"(rho_v, rho_d) = ({r['rho_v']:g}, {r['rho_d']:g}), barrier {'closed' if r['barrier_closes'] else 'open'}: "
                     + ("tube stationary after t = " + ", ".join(f"{g['max_first_reach_time']:.3g}" for g in r["grids"])
                        + f" of {horizon:g} (basin radius {r['grids'][-1]['basin_radius']:.3g} l; the rest escapes)"
                        if r["stationary"] else
                        "tube still growing at the horizon (" + ", ".join(f"{g['reached_in_second_half']}" for g in r["grids"])
                        + " nodes first reached in its second half)" if r["growing"] else "neither stationary nor growing")
                     for r in rows)
    out.method("hji-capture-basin", Status.VERIFIED if agree == len(rows) else Status.FAILED,
               f"level-set tube of the capture disc on grids h = {list(hs)} l: {desc}")


def _escape_viability(out: Outcome, ctx: Context) -> None:
    """``escape-viability``: the inequality behind the support-line evader (:mod:`verify.game.escape`), sampled.

    Behind a closed barrier, on ``0 < m(q) <= eps*`` the worst-case rate of ``n* . q`` over the wheel box is ``>= 0``
    (so ``m(t) >= min(m(0), eps*)`` against any pursuer); ``eps* >= 0`` exactly where Lemma 7's barrier closes (over
    the phase-diagram grid); the barrier of the toolkit's surfaces is the tangent at the BUP through ``(0, y_c)``.
    On the open side the same inequality fails beside ``C`` (the argument is not vacuous)."""
    from ..game.escape import escape_margin, margin_rate_lower_bound, support_margin
    p0 = ctx.params
    rng = np.random.default_rng(ctx.seed + 41)
    n = ctx.samples(200_000, 40_000)
    tol = 1e-12 * p0.Vp_max   # the rate is a difference of O(Vp) terms: rounding only
    rows, ok = [], True
    for rv, rd in _closed_pairs(ctx) + [(rv, rd) for rv, rd in _open_pairs(ctx) if not barrier_closes(rv, rd)]:
        q = _ratio_params(p0, rv, rd)
        S = SingularSurfaces.from_params(q)
        e = escape_margin(q)
        x, y = rng.uniform(-4, 4, (2, n)) * q.l
        m = support_margin(q, x, y)
        band = (m > 0) & (m <= (e if e > 0 else 0.05 * q.l))
        rate = margin_rate_lower_bound(q, x[band], y[band])
        n_vec = np.array([math.sin(S.usable_part_angle), math.cos(S.usable_part_angle)])
        tangent = abs(float(n_vec @ np.array(S.barrier_end)) - q.l) <= 1e-9 * q.l
        row = {"rho_v": rv, "rho_d": q.rho_d, "barrier_closes": q.barrier_closes, "eps_star": e,
               "band_states": int(band.sum()), "min_worst_rate": float(rate.min()) if rate.size else None,
               "negative_rates": int((rate < -tol).sum()), "BS_is_the_BUP_tangent": tangent}
        if q.barrier_closes:
            ok &= row["negative_rates"] == 0 and tangent and e >= 0 and band.sum() > 0
        else:
            ok &= e < 0 and row["negative_rates"] > 0   # where open the argument must not go through
        rows.append(row)
    RV, RD = np.meshgrid(np.linspace(0.02, 0.98, 201), np.linspace(0.02, 1.0, 201), indexing="ij")
    lhs = RV * RD / np.tan(np.arccos(RV)) - 1.0       # eps* / l
    closes = RV >= np.tan(np.arccos(RV)) / RD
    dec = np.abs(lhs) > 1e-12
    same = bool(np.all((lhs >= 0)[dec] == closes[dec]))
    ok &= same
    out.evidence["escape_viability"] = {"pairs": rows, "samples_per_pair": n, "domain": "[-4 l, 4 l]^2, 0 < m <= eps*",
                                        "rate_tolerance": tol, "eps_star_sign_equals_lemma_7_on_201x201_grid": same}
    closed = [r for r in rows if r["barrier_closes"]]
    out.method("escape-viability", Status.VERIFIED if ok else Status.FAILED,
               "support-line evader: worst-case d(n*.q)/dt over the wheel box >= 0 on 0 < m <= eps* at "
               + "; ".join(f"(rho_v, rho_d) = ({r['rho_v']:g}, {r['rho_d']:g}) closed, eps* = {r['eps_star']:.3g} l: "
                           f"{r['band_states']} states, {r['negative_rates']} negative" for r in closed)
               + "; open pairs: " + "; ".join(f"({r['rho_v']:g}, {r['rho_d']:g}) eps* = {r['eps_star']:.3g} l, "
                                            f"{r['negative_rates']} of {r['band_states']} negative on 0 < m <= 0.05 l"
                                            for r in rows if not r["barrier_closes"])
               + f"; eps* >= 0 iff Lemma 7's barrier closes on a 201 x 201 grid: {same}; the BS is the BUP tangent "
               f"through (0, y_c): {all(r['BS_is_the_BUP_tangent'] for r in rows)}")


def escape_games(q: GameParameters, X, Y, evader, speed: float, pursuers: dict, dt: float, t_max: float) -> dict:
    """Sampled-data games of ``evader`` (a reduced-frame direction function or an :class:`Evader`) at ``speed`` from
    ``(X, Y)`` against each of ``pursuers`` (name -> feedback): per pursuer the captures, the smallest distance and the
    smallest support margin ``m`` over the run, against the bound ``min(m(0), eps*)`` (:mod:`verify.game.escape`).

    ``escaped`` holds only if no game was captured within ``t_max`` and the margin never fell below the bound by more
    than ``tol = 1e-3 l``."""
    from ..game.escape import escape_margin, support_margin
    from ..game.sampled import play_sampled_matches, reduced_evader
    from ..game.simulate import Match
    ev = reduced_evader(evader) if callable(evader) and not hasattr(evader, "heading") else evader
    m0 = support_margin(q, X, Y)
    bound = np.minimum(m0, escape_margin(q))
    plays = play_sampled_matches(q, [Match(f, ev, X, Y) for f in pursuers.values()], speed, dt=dt, t_max=t_max,
                                 monitor=lambda x, y: support_margin(q, x, y))
    tol = 1e-3 * q.l
    rows = {}
    for name, pl in zip(pursuers, plays):
        cap = np.isfinite(pl.capture_time)
        deficit = float(np.max(bound - pl.min_monitor))
        rows[name] = {"captured": int(cap.sum()), "of": int(np.size(X)), "min_distance": float(pl.min_distance.min()),
                      "min_margin": float(pl.min_monitor.min()), "largest_margin_deficit": deficit,
                      "latest_capture": float(pl.capture_time[cap].max()) if cap.any() else None}
    escaped = all(r["captured"] == 0 and r["largest_margin_deficit"] <= tol for r in rows.values())
    return {"pursuers": rows, "escaped": escaped, "all_captured": all(r["captured"] == r["of"] for r in rows.values()),
            "tolerance": tol, "dt": dt, "t_max": t_max}


def _closed_pursuers(q: GameParameters) -> dict:
    """The pursuers tried behind a closed barrier (sampled data): the paper's Pi_P, Pi_P with the pursuit law beside the
    axis, the pursuit law alone, and driving straight at the evader's half-plane (forward or backward)."""
    from ..game.sampled import USPursuitPursuer
    from ..game.strategies import PartitionStrategy, PursuitStrategy
    Vp = q.Vp_max

    def straight(x, y):
        d = np.where(np.asarray(y, float) >= 0, Vp, -Vp)
        return d, d
    return {"Pi_P(Ve_max)": PartitionStrategy(q, q.Ve_max).controls,
            "Pi_P + pursuit beside the axis": USPursuitPursuer(q, q.Ve_max).controls,
            "pursuit law": PursuitStrategy(q).controls, "drive straight": straight}


def _closed_side(out: Outcome, ctx: Context) -> None:
    """``escape-closed-side`` and ``capture-closed-side``: behind a closed barrier the support-line evader is never
    captured by any pursuer tried and keeps its margin; from the region ``C`` contiguous to the UP (strictly inside)
    Pi_P captures every evader class tried."""
    from ..game.escape import RadialEvader, SupportLineEvader, support_margin
    from ..game.sampled import play_sampled_matches, rotation_limited_hold, straight_evader
    from ..game.simulate import Match
    from .section5 import polar_grid
    p0 = ctx.params
    n_r, n_phi = ctx.pick((4, 16), quick=(3, 8), thorough=(8, 32))
    esc_rows, cap_rows = [], []
    for rv, rd in _closed_pairs(ctx):
        q = _ratio_params(p0, rv, rd)
        l = q.l
        dt = rotation_limited_hold(q, 0.01)
        X, Y = polar_grid(l, n_r, n_phi, r_max=4.0)
        keep = support_margin(q, X, Y) > 1e-3 * l            # strictly behind the barrier
        t_long = 30.0 * l / (q.Vp_max - q.Ve_max) if q.Vp_max > q.Ve_max else 30.0
        t_long = min(t_long, ctx.pick(30.0, quick=20.0, thorough=60.0) * l / q.Vp_max)
        res = escape_games(q, X[keep], Y[keep], SupportLineEvader(q).direction, q.Ve_max, _closed_pursuers(q), dt, t_long)
        esc_rows.append({"rho_v": rv, "rho_d": q.rho_d, "starts": int(keep.sum()), **res})
        # inside C: a fine polar grid of the cones, strictly inside (m < -0.01 l)
        S = q.S
        r_in = l * np.linspace(1.005, 1.0 / q.rho_v, ctx.pick(8, quick=4))
        b_in = np.concatenate([np.linspace(-S, S, ctx.pick(9, quick=5)), math.pi + np.linspace(-S, S, ctx.pick(9, quick=5))])
        R, B = np.meshgrid(r_in, b_in)
        Xi, Yi = (R * np.sin(B)).ravel(), (R * np.cos(B)).ravel()
        inside = (support_margin(q, Xi, Yi) < -0.01 * l) & (np.hypot(Xi, Yi) > l * 1.001)
        Xi, Yi = Xi[inside], Yi[inside]
        evaders = {"support-line escape evader": SupportLineEvader(q), "radial (distance-greedy)": RadialEvader(q)}
        for k in range(4):
            evaders[f"straight line {45 * k} deg"] = straight_evader(math.radians(45 * k))
        pi = _closed_pursuers(q)["Pi_P(Ve_max)"]
        t_in = 4.0 * l / (q.Vp_max - q.Ve_max)
        plays = play_sampled_matches(q, [Match(pi, e, Xi, Yi) for e in evaders.values()], q.Ve_max, dt=dt, t_max=t_in)
        per = {name: {"captured": int(np.isfinite(pl.capture_time).sum()), "of": int(Xi.size),
                      "latest_capture": float(np.max(pl.capture_time[np.isfinite(pl.capture_time)]))
                      if np.isfinite(pl.capture_time).any() else None}
               for name, pl in zip(evaders, plays)}
        cap_rows.append({"rho_v": rv, "rho_d": q.rho_d, "starts": int(Xi.size), "t_max": t_in, "dt": dt, "evaders": per})
    out.evidence["escape_closed_side"] = {
        "rows": esc_rows, "evader": "support-line escape evader (verify.game.escape), sampled data",
        "starts": f"polar grid {n_r} x {n_phi} on l < r <= 4 l with support margin m > 1e-3 l (behind the barrier)"}
    out.evidence["capture_closed_side"] = {
        "rows": cap_rows, "pursuer": "Pi_P(Ve_max) in sampled data (drives straight in C, Region I)",
        "starts": "polar grid of the front and back cones |s| < S, l < r < y_c, with m < -0.01 l (strictly inside C)"}
    if not esc_rows:
        out.method("escape-closed-side", Status.SKIPPED, "no closed pair to play")
        out.method("capture-closed-side", Status.SKIPPED, "no closed pair to play")
        return
    esc_ok = all(r["escaped"] for r in esc_rows)
    out.method("escape-closed-side", Status.VERIFIED if esc_ok else Status.FAILED,
               "barrier closed, support-line evader behind it, sampled data against "
               f"{', '.join(_closed_pursuers(_ratio_params(p0, 0.9, 1.0)))}: "
               + "; ".join(f"(rho_v, rho_d) = ({r['rho_v']:g}, {r['rho_d']:g}): {r['starts']} starts, "
                           f"{sum(v['captured'] for v in r['pursuers'].values())} captures within t = {r['t_max']:g}, "
                           f"smallest distance {min(v['min_distance'] for v in r['pursuers'].values()):.4g} l, margin "
                           f"below min(m(0), eps*) by at most "
                           f"{max(v['largest_margin_deficit'] for v in r['pursuers'].values()):.1e} (tolerance 1e-3 l)"
                           for r in esc_rows))
    cap_games = sum(v["of"] for r in cap_rows for v in r["evaders"].values())
    cap_n = sum(v["captured"] for r in cap_rows for v in r["evaders"].values())
    out.method("capture-closed-side", Status.VERIFIED if cap_n == cap_games and cap_games > 0 else Status.FAILED,
               f"barrier closed, starts strictly inside the region contiguous to the UP: Pi_P(Ve_max) (sampled) captured "
               f"{cap_n} of {cap_games} games (support-line, radial and 4 straight-line evaders; "
               + "; ".join(f"({r['rho_v']:g}, {r['rho_d']:g}): {r['starts']} starts, latest capture "
                           f"{max((v['latest_capture'] or 0.0) for v in r['evaders'].values()):.3g}" for r in cap_rows)
               + ")")

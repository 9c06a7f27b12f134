"""Lemma 1 and Remark 2: the straight-line region grows as the evader slows, and the three regions of quadrant I
(Fig. 4) (issue 3).

``lemma-1``: ``R_S(V) in R_S(V')`` for ``V' < V``, sampled at speed pairs with the power of the inclusion, certified
in Arb for every speed pair (:mod:`verify.paper.certify.inclusion`) and held against the OCP. ``remark-2``: the
regions of ``P(Ve_max)`` and ``P(Ve)`` and the strategies the text names for them.
"""
from __future__ import annotations

import time
from fractions import Fraction

import numpy as np
import sympy as sp

from derivations.symbols import b as b_sym, rho_v as rv_sym, s as s_sym
from derivations.paths import transition_surface
from verify.paper.certify.inclusion import inclusion_box_certificate, inclusion_range_certificate
from verify.paper.certify.partition import BOX_WIDTH, as_record, parameter_box
from verify.paper.game import (Partition, Region, SingularSurfaces)
from verify.paper.game.partition import Perturbation, table1_controls
from verify.paper.ocp import solve_batch
from verify.paper.params import GameParameters
from verify.prover.record import add_certificate
from verify.core import Context, Outcome, Status, check
from verify.paper.claims._common import facts_method, is_zero
from verify.paper.claims._power import record_power, smallest_detected
from verify.paper.claims._spec import SEC5, claim


#: the top of the ladder of an inclusion check's power (the slack between R_S(V) and R_S(V') can exceed it: then
#: not detected, reported as None)
INCLUSION_POWER_HI = 0.25

#: the displacements that enlarge R_S(V), the object of an inclusion check R_S(V) in R_S(V')
_ENLARGING = ("TS scaled radially outward", "TS moved outward along the straight paths (tau_s scaled up)",
              "BS scaled radially outward")


def _boundary_probes(S: SingularSurfaces, k: float, S2: SingularSurfaces | None = None, k2: float = 1.0,
                     n_ts: int = 400, n_bs: int = 200):
    """States on the TS and the BS of ``S`` scaled by ``k`` (and of ``S2`` by ``k2``), quadrant I: ``(x, y)``."""
    xs, ys = [], []
    for T, f in ((S, k), (S2, k2)):
        if T is None:
            continue
        if T.s_c < T.usable_part_angle:
            tx, ty = T.transition_surface(np.linspace(T.s_c, T.usable_part_angle, n_ts))
            xs.append(tx * f)
            ys.append(ty * f)
        xs.append(np.linspace(T.bup[0], T.barrier_end[0], n_bs) * f)
        ys.append(np.linspace(T.bup[1], T.barrier_end[1], n_bs) * f)
    return np.concatenate(xs), np.concatenate(ys)


def _inclusion_power(A: Partition, xs, ys, outside_B) -> dict:
    """An inclusion check ``R_S(A)`` in ``R_S(B)`` on the states ``(xs, ys)``: per displacement that enlarges ``R_S(A)``
    (:data:`_ENLARGING`), the smallest for which a state outside ``R_S(B)`` (``outside_B``, off its boundary) falls in
    the displaced ``R_S(A)`` (off its boundary): the check would then fail. At least the slack between the regions.

    Only states that a displacement up to :data:`INCLUSION_POWER_HI` can reach are tried: within ``(1 + hi) r_max``
    of the origin (``r_max`` the largest radius of ``R_S(A)``'s TS and BS) plus ``hi (Vp + V) tau_s(s_c)`` (how far
    the switch moves along a path), off the y-axis (no displacement of the TS or BS changes it)."""
    S = A.surfaces
    hi = INCLUSION_POWER_HI
    bx, by = _boundary_probes(S, 1.0)
    r_max = float(np.max(np.hypot(bx, by)))
    reach = (1 + hi) * r_max + hi * (S.Vp + S.speed) * S.tau_s(max(S.s_c, 1e-9))
    m = outside_B & (np.hypot(xs, ys) <= reach) & (xs != 0)
    xo, yo = xs[m], ys[m]
    rows = {}
    for label in _ENLARGING:
        k, sign = Perturbation.DISPLACEMENTS[label]

        def inside(e, X, Y, k=k, sign=sign):
            c = A.perturbed(**{k: sign * e}).classify(X, Y)
            return c.straight & ~c.near_boundary
        cand = inside(hi, xo, yo)   # the displaced region grows with e: only these can be detected
        xc, yc = xo[cand], yo[cand]
        rows[label] = smallest_detected(lambda e: bool(inside(e, xc, yc).any()), hi=hi) if xc.size else None
    return rows


def _inclusion_power_text(power: dict) -> str:
    """The power of an inclusion check, in words."""
    return "; ".join(f"{k}: " + (f"{v:.2g}" if v is not None else f"not up to {INCLUSION_POWER_HI:g}")
                     for k, v in power.items())


def _speed_pairs(p: GameParameters, fr: list[float]):
    """Pairs ``(V, V')`` with ``V' < V`` from the fractions ``fr`` of ``Ve_max`` (and ``V = Ve_max``)."""
    return [(a * p.Ve_max, b_ * p.Ve_max) for a in fr + [1.0] for b_ in fr if b_ < a]


claim("lemma-1", "Straight-line region grows as the evader slows", "Lemma 1",
      "For Ve' < Ve, R_S(Ve) is contained in R_S(Ve').",
      SEC5, depends=("usable-part", "lemma-5", "eq-9", "lemma-7", "lemma-8"), requires_capture=True,
      methods=("proof-steps", "dense-sampling", "ocp", "inclusion-arb-certificate", "inclusion-parameter-box"),
      certifying=("inclusion-arb-certificate",), expected=Status.CERTIFIED,
      expected_reason=("proved for every speed pair 0.15 Ve_max <= Ve' < Ve <= Ve_max: the certified polar description at "
                       "every speed and, on every ray, the boundary radius of R_S strictly decreasing in the speed (exact "
                       "SymPy identities, two Arb inequalities over (s, Ve)); dense sampling and CasADi are cross-checks"),
      general=True, cost=11, sampled=("dense-sampling", "ocp"),
      expect="proof-steps=certified dense-sampling=verified ocp=verified inclusion-arb-certificate=certified "
             "inclusion-parameter-box=certified",
      samples="dense-sampling=50959|quick=2405 ocp=20|quick=4",
      power={
          "dense-sampling": {
              "TS scaled radially outward": "0.01708|quick=0.09302",
              "TS moved outward along the straight paths (tau_s scaled up)": "none",
              "BS scaled radially outward": "0.0007638|quick=0.01708",
          },
      })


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
    power, least, t_power = {}, {}, 0.0
    parts = {}   # one partition per speed: its surfaces cache their curves

    def part(V):
        return parts.setdefault(V, Partition.from_params(p, V))
    for V, V2 in pairs:
        A, B = part(V), part(V2)
        if A.surfaces.barrier_closes:
            skipped += 1
            continue
        # add states just inside R_S(V) (on its TS and BS, shrunk by 1e-9) and just outside R_S(V') (its TS and BS
        # stretched by 1e-9): where the two regions come closest
        xs, ys = _boundary_probes(A.surfaces, 1 - 1e-9, B.surfaces if not B.surfaces.barrier_closes else None, 1 + 1e-9)
        xs, ys = np.concatenate([x, xs]), np.concatenate([y, ys])
        a, c = A.classify(xs, ys), B.classify(xs, ys)
        sel = a.straight & ~a.near_boundary & ~c.near_boundary
        checked += int(sel.sum())
        bad = sel & ~c.straight
        if bad.any():
            i = int(np.flatnonzero(bad)[0])
            viol.append({"V": V, "V_prime": V2, "x": float(xs[i]), "y": float(ys[i]), "count": int(bad.sum())})
        t0 = time.perf_counter()
        for label, e in _inclusion_power(A, xs, ys, ~c.straight & ~c.near_boundary).items():
            if e is not None and (power.get(label) is None or e < power[label]):
                power[label], least[label] = e, [V, V2]
            power.setdefault(label, None)
        t_power += time.perf_counter() - t0
    record_power(out, "dense-sampling", {
        **power, "attained_at_speed_pair": least, "states_per_pair": int(xs.size), "seconds": round(t_power, 3),
        "meaning": ("the smallest outward displacement of R_S(V)'s boundary, over the speed pairs, for which a sampled state "
                    "outside R_S(V') falls in the displaced R_S(V) (the inclusion then fails): at least the slack between "
                    "the two regions, which the states just outside R_S(V') probe; None: not detected up to 0.25")},
        ladder_hi=INCLUSION_POWER_HI)
    out.evidence["sampling"] = {"speed_pairs": len(pairs), "pairs_with_closed_barrier_skipped": skipped,
                                "states_of_R_S_checked": checked, "violations": viol[:5],
                                "domain": "[-5l, 5l]^2 uniform plus states within 1e-9 of the TS and BS of R_S(V) (inside) "
                                          "and of R_S(V') (outside)"}
    out.method("dense-sampling", Status.VERIFIED if not viol else Status.REFUTED,
               f"{checked} states of R_S(V) over {len(pairs) - skipped} speed pairs all lie in R_S(V')"
               + (f"; {len(viol)} pairs violate it" if viol else "") + "; power: " + _inclusion_power_text(power),
               samples=checked)
    _lemma_1_ocp(out, ctx, pairs)
    return out


def _lemma_1_certificates(out: Outcome, ctx: Context, f_lo: float) -> None:
    """lemma-1's inclusion-arb-certificate (every pair of speeds of the sampled range) and inclusion-parameter-box."""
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
               "minimum-time reply to the evader's best straight line at the slower speed V' starts straight",
               samples=len(rows))


def _remark_2_certificate(out: Outcome, ctx: Context) -> None:
    """remark-2 from lemma-1's certified inclusion for the pair (Ve, Ve_max) and Table 1's control map (exact)."""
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


claim("remark-2", "Three regions of the first quadrant", "Remark 2, Fig. 4",
      "The first quadrant splits into R_S, R_S' - R_S, R_R', and the strategies differ exactly on R_S' - R_S.",
      SEC5, depends=("lemma-1",), requires_capture=True, methods=("dense-sampling", "from-lemma-1-certificate"),
      certifying=("from-lemma-1-certificate",), expected=Status.CERTIFIED,
      expected_reason=("exact consequence of lemma-1's certified inclusion for the pair (Ve, Ve_max) and Table 1's control "
                       "map (the same for both speeds); dense sampling of quadrant I is a cross-check"),
      general=True, sampled=("dense-sampling",), expect="dense-sampling=verified from-lemma-1-certificate=certified",
      samples="dense-sampling=388680|quick=40040",
      power={
          "dense-sampling": {
              "TS scaled radially outward": "0.1885",
              "TS moved outward along the straight paths (tau_s scaled up)": "none",
              "BS scaled radially outward": "0.06089",
          },
      })


@check("remark-2")
def remark_2(ctx: Context) -> Outcome:
    """Quadrant I splits into R_S, R_S' - R_S and R_R'; the strategies differ exactly on R_S' - R_S."""
    out = Outcome()
    p = ctx.params
    A, B = Partition.from_params(p), Partition.from_params(p, p.Ve)
    rng = np.random.default_rng(ctx.seed + 1)
    n = ctx.samples(400_000, 40_000)
    x, y = rng.uniform(1e-6, 5 * p.l, (2, n))
    # and states just inside R_S (its TS and BS shrunk by 1e-9) and just outside R_S' (stretched by 1e-9)
    xp, yp = _boundary_probes(A.surfaces, 1 - 1e-9, B.surfaces, 1 + 1e-9)
    x, y = np.concatenate([x, xp]), np.concatenate([y, yp])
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
    t0 = time.perf_counter()
    power = _inclusion_power(A, x, y, keep & ~c.straight)
    record_power(out, "dense-sampling", {
        **power, "samples": int(x.size), "seconds": round(time.perf_counter() - t0, 3),
        "meaning": ("the smallest outward displacement of R_S = R_S(Ve_max)'s boundary for which a sampled state of R_R' "
                    "falls in the displaced R_S (the split then fails): at least the slack between R_S and R_S', which the "
                    "states just outside R_S' probe; None: not detected up to 0.25")}, ladder_hi=INCLUSION_POWER_HI)
    uni = np.arange(x.size) < n
    out.evidence.update({"samples": int(keep.sum()), "counts": parts, "facts": {k: bool(v) for k, v in facts_ok.items()},
                         "boundary_probes": int(xp.size),
                         "area_fraction_of_band_in_[0,5l]^2": float((band & uni).sum() / (keep & uni).sum())})
    out.method("dense-sampling", Status.VERIFIED if all(facts_ok.values()) else Status.REFUTED,
               f"{int(keep.sum())} states of quadrant I (0 < x, y < 5l, and {xp.size} within 1e-9 of the boundaries of R_S "
               "and R_S'): " + "; ".join(f"{k}: {v}" for k, v in facts_ok.items())
               + "; power: " + _inclusion_power_text(power), samples=int(keep.sum()))
    _remark_2_certificate(out, ctx)
    from verify.paper.figures import two_partitions_figure  # lazy: the figures load matplotlib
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

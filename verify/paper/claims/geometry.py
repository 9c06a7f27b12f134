"""Checks that need the partition or the numerical characteristics (issue 3).

``table-1``, ``lemma-1``, ``remark-2``, ``theorem-4`` are registered here; ``eq-9``,
``usable-part`` and ``lemma-7`` get extra methods from the helpers below.
"""
from __future__ import annotations

import math
import time

import numpy as np
import sympy as sp

from derivations.model import reduced_kinematics
from derivations.symbols import b as b_sym, rho_v as rv_sym, s as s_sym, u1, u2, v2, x as x_sym, y as y_sym
from derivations.paths import transition_surface
from verify.paper.game import Partition, Region, SingularSurfaces
from verify.paper.game.partition import Perturbation
from verify.paper.game.characteristics import retro_characteristic, up_costate, us_tributary_costate
from verify.paper.params import GameParameters, barrier_closes
from verify.core import Context, Outcome, Status, check
from verify.paper.claims._common import facts_method, is_zero
from verify.paper.claims._power import record_power, smallest_detected
from verify.paper.claims._spec import APPA, SEC4, SEC5, claim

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
    misses, hits = [], []
    for sv in ss:
        c = retro_characteristic(S, [S.l * math.sin(sv), S.l * math.cos(sv)], up_costate(S, sv), t_max=4 * S.l / S.speed)
        ev = c.events[0] if c.events else None
        if ev is None or ev[0] != "switch2":
            misses.append({"s": float(sv), "first_event": ev})
            continue
        tx, ty = (float(v) for v in S.transition_surface(sv))
        hits.append((ev[2], ev[3], ev[1], tx, ty, float(S.tau_s(sv))))
    H = np.array(hits, dtype=float).reshape(-1, 6)

    def worst_error(k_ts: float = 1.0, k_tau: float = 1.0) -> float:
        """The worst relative error against Eq. (9) with its points scaled by ``k_ts`` and ``tau_s`` by ``k_tau``."""
        if not H.size:
            return 0.0
        tx, ty, tau = k_ts * H[:, 3], k_ts * H[:, 4], k_tau * H[:, 5]
        return float(max(np.max(np.hypot(H[:, 0] - tx, H[:, 1] - ty) / np.hypot(tx, ty)),
                         np.max(np.abs(H[:, 2] - tau) / tau)))
    worst = worst_error()
    tol = 1e-8
    out.evidence["characteristics"] = {"angles": int(len(ss)), "worst_relative_error": worst, "tolerance": tol,
                                       "misses": misses[:5], "integrator": "solve_ivp RK45, rtol 1e-11, event location"}
    record_power(out, "characteristics", {
        **{f"Eq. (9) TS scaled radially {w}": smallest_detected(lambda e, sg=sg: worst_error(k_ts=1 + sg * e) > tol, lo=1e-12)
           for w, sg in (("outward", 1.0), ("inward", -1.0))},
        **{f"tau_s (Lemma 6) scaled {w}": smallest_detected(lambda e, sg=sg: worst_error(k_tau=1 + sg * e) > tol, lo=1e-12)
           for w, sg in (("up", 1.0), ("down", -1.0))},
        "samples": int(len(ss)), "meaning": "the smallest relative displacement of Eq. (9)'s points (or of tau_s) that "
                                            "fails the tolerance 1e-8 on these characteristics: the tolerance itself, "
                                            "as they agree with Eq. (9) far below it"},
        ladder_lo=1e-12)
    ok = not misses and worst <= tol
    out.method("characteristics", Status.VERIFIED if ok else Status.REFUTED,
               f"first switch (u2) of {len(ss)} numerically integrated characteristics from s in (s_c, S) against Eq. (9): "
               f"worst relative error {worst:.1e} (tolerance 1e-8)" + (f"; {len(misses)} did not switch first" if misses else ""))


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
    from derivations.paths import barrier
    from derivations.symbols import phi as phi_sym, Ve as Ve_sym, Vp as Vp_sym
    rb = barrier().radius
    tangent = is_zero(sp.simplify(sp.diff(rb, phi_sym).subs(phi_sym, sp.acos(Ve_sym / Vp_sym))))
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
               + (f"{worst:.1e}" if worst is not None else "-") + " (relative) or more is detected")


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


#: relative offsets of the states table-1 samples on both sides of each surface: in retro-time from the switch where a
#: characteristic crosses the TS and from where a Region II characteristic crosses the BS, and from y_c on the y-axis
#: (from 1e-6, far above the integrator's tolerance 1e-11, to 1e-2: a displaced surface lies between two of them)
SURFACE_OFFSETS = tuple(float(d) for d in np.geomspace(1e-6, 1e-2, 9))

#: the families of table-1's states: the characteristics' (I from the UP before its switch, II after it, III from the
#: US) and the y-axis' (the US beyond y_c and the segment Y below it)
_T1_FAMILIES = ("I", "II", "III", "US", "Y")


def _straight_path_valid(S: SingularSurfaces, X, tau) -> np.ndarray:
    """Whether the straight retro-time path reaching ``X`` at retro-time ``tau`` (Eq. (11)) is one of the game's: it
    starts on the usable part (``cos s >= rho_v``, Sec. 4.2) and has not switched yet (``tau <= tau_s(s)``, Lemma 6).
    Only such a path can beat a rotating characteristic at a state (table-1's dominated samples)."""
    with np.errstate(invalid="ignore", divide="ignore"):
        reach = S.l - S.speed * tau
        sin_s, cos_s = X[0] / reach, (X[1] - S.Vp * tau) / reach
        return (reach > 0) & (cos_s >= S.rho_v - 1e-12) & (S.b * cos_s - S.Vp * tau * sin_s >= -1e-12 * (1 + S.b))


def _bs_crossings(ch, S: SingularSurfaces, t_lo: float, t_hi: float) -> list[float]:
    """Retro-times in ``(t_lo, t_hi)`` where the characteristic ``ch`` crosses the BS: the straight path of the BUP
    (``s = S``, Eq. (11)) from the BUP to its switch, located on the dense output by bisection."""
    SS = S.usable_part_angle
    bup = np.array(S.bup)
    d = np.array([-S.speed * math.sin(SS), S.Vp - S.speed * math.cos(SS)])     # d/dtau of the path (retro-time)
    length = S.tau_s(SS)

    def side(X):
        return d[0] * (X[1] - bup[1]) - d[1] * (X[0] - bup[0])
    m = (ch.t > t_lo) & (ch.t < t_hi)
    t, f = ch.t[m], side(ch.X[:, m])
    out = []
    for k in np.flatnonzero(np.sign(f[:-1]) * np.sign(f[1:]) < 0):
        a, b_ = float(t[k]), float(t[k + 1])
        fa = f[k]
        for _ in range(48):
            mid = 0.5 * (a + b_)
            fm = side(ch.at(mid)[0])[0]
            if np.sign(fm) == np.sign(fa):
                a, fa = mid, fm
            else:
                b_ = mid
        Xc = ch.at(0.5 * (a + b_))[0][:, 0]
        along = float(np.dot(Xc - bup, d) / np.dot(d, d))
        if 0.0 <= along <= length:
            out.append(0.5 * (a + b_))
    return out


def _table_1_sample(S: SingularSurfaces, n_s: int, y_ref: float, ts_fracs=()) -> dict:
    """The states table-1 compares, as flat arrays: the characteristics' samples (from ``n_s`` UP angles in
    ``(0, S)``, from the UP angles ``s_c + f (S - s_c)`` for ``f`` in ``ts_fracs``, which switch on the TS, and from
    ``n_s`` points of the US), states on both sides of the TS and the BS where characteristics cross them
    (:data:`SURFACE_OFFSETS`), and states of the y-axis on both sides of ``y_ref`` (Lemma 5's ``y_c``, from the
    parameters). Per state: its family, the characteristic's controls ``u``, the wanted controls and region, its value
    (rotating states; ``nan`` otherwise)."""
    Vp = S.Vp
    D = np.array(SURFACE_OFFSETS)
    parts = []
    ends = {"II": {}, "III": {}}
    near = {"TS": 0, "BS": 0, "y_c": 0}

    def add(label, X, u, want_u, want_region, value=None):
        n = X.shape[1]
        parts.append((np.full(n, _T1_FAMILIES.index(label), np.int8), X, np.asarray(u, float),
                      np.repeat(np.array(want_u, float)[:, None], n, axis=1), np.full(n, int(want_region), np.int8),
                      np.full(n, np.nan) if value is None else np.broadcast_to(np.asarray(value, float), (n,))))

    s_up = np.linspace(0.02, S.usable_part_angle - 1e-4, n_s)
    if S.s_c < S.usable_part_angle:
        # the TS's own angles: near its two ends the uniform angles may miss it (a barrier just open: (s_c, S) is thin),
        # and the Region II characteristics from near s = S are the ones that cross the BS
        s_up = np.concatenate([s_up, S.s_c + np.asarray(ts_fracs, float) * (S.usable_part_angle - S.s_c)])
    for sv in s_up:
        ch = retro_characteristic(S, [S.l * math.sin(sv), S.l * math.cos(sv)], up_costate(S, sv), t_max=6 * S.l / S.speed)
        first = ch.events[0][1] if ch.events else ch.t[-1]
        pre = (ch.t > 0) & (ch.t < first * (1 - 1e-6))
        add("I", ch.X[:, pre], ch.u[:, pre], (Vp, Vp), Region.REGION_I)
        if ch.events and ch.events[0][0] == "switch2":
            end = ch.events[1] if len(ch.events) > 1 else ("t_max", ch.t[-1])
            post = (ch.t > first * (1 + 1e-6)) & (ch.t < end[1] * (1 - 1e-6))
            add("II", ch.X[:, post], ch.u[:, post], (Vp, -Vp), Region.ROTATE, value=ch.t[post])
            ends["II"][end[0]] = ends["II"].get(end[0], 0) + 1
            # both sides of the TS, where this characteristic switches
            tb, ta = first * (1 - D), first * (1 + D)
            ta = ta[ta < end[1] * (1 - 1e-6)]
            X, u = ch.at(tb)
            add("I", X, u, (Vp, Vp), Region.REGION_I)
            X, u = ch.at(ta)
            add("II", X, u, (Vp, -Vp), Region.ROTATE, value=ta)
            near["TS"] += tb.size + ta.size
            # both sides of the BS, where it crosses it (near the BUP; beyond it the straight path is sooner)
            for tc in _bs_crossings(ch, S, first * (1 + 1e-6), end[1] * (1 - 1e-6)):
                tt = np.concatenate([tc * (1 - D), tc * (1 + D)])
                tt = tt[(tt > first * (1 + 1e-6)) & (tt < end[1] * (1 - 1e-6))]
                X, u = ch.at(tt)
                add("II", X, u, (Vp, -Vp), Region.ROTATE, value=tt)
                near["BS"] += tt.size
    for y0 in S.y_c * np.geomspace(1.0 + 1e-3, 20.0, n_s):
        ch = retro_characteristic(S, [0.0, y0], us_tributary_costate(S, y0), initial_u=(Vp, -Vp), t_max=10 * S.l / S.speed)
        end = ch.events[0] if ch.events else ("t_max", ch.t[-1])
        post = (ch.t > 0) & (ch.t < end[1] * (1 - 1e-6))
        # its value: the US's (y0 - l)/(Vp - V) plus the retro-time; where it dips into Region I near (0, y_c) (a barrier
        # just open, p07) the straight path is shorter there, as for Region II across the BS
        add("III", ch.X[:, post], ch.u[:, post], (Vp, -Vp), Region.ROTATE, value=(y0 - S.l) / (Vp - S.speed) + ch.t[post])
        ends["III"][end[0]] = ends["III"].get(end[0], 0) + 1
    # the y-axis: the US (straight) from y_c on, the segment Y (Region I, straight) below it
    y_us = np.concatenate([y_ref * np.array([1.0, 1.5, 3.0, 10.0, 100.0]), y_ref * (1 + D)])
    y_y = y_ref * (1 - D)
    y_y = y_y[y_y > S.l * (1 + 1e-9)]
    add("US", np.stack([np.zeros_like(y_us), y_us]), np.full((2, y_us.size), Vp), (Vp, Vp), Region.US)
    add("Y", np.stack([np.zeros_like(y_y), y_y]), np.full((2, y_y.size), Vp), (Vp, Vp), Region.REGION_I)
    near["y_c"] = 2 * len(D)
    fam, X, u, want_u, want_region, value = (np.concatenate(k, axis=-1) for k in zip(*parts))
    return {"family": fam, "X": X, "u": u, "want_u": want_u, "want_region": want_region, "value": value,
            "ends": ends, "near_surfaces": near, "characteristics": int(s_up.size) + n_s}


def _table_1_compare(P: Partition, smp: dict):
    """Each state of ``smp`` against the partition ``P``: ``(classification, kept, agrees, dominated)``.

    A state agrees when ``P``'s region and Table 1's controls there are the characteristic's. Kept: off the axes and the
    circle and not within rounding of a boundary of ``P`` (the y-axis states all); dropped as dominated: a rotating
    state that ``P`` puts in Region I where a straight path of the game (:func:`_straight_path_valid`) reaches it sooner
    (Region II characteristics continued across the BS, Region III ones dipping into Region I near ``(0, y_c)``)."""
    S = P.surfaces
    X = smp["X"]
    c = P.classify(X[0], X[1])
    axis = smp["family"] >= _T1_FAMILIES.index("US")
    keep = axis | (~c.near_boundary & (np.hypot(X[0], X[1]) > S.l * (1 + 1e-9)) & (X[1] > 1e-9) & (X[0] > 1e-9))
    ok = (c.region == smp["want_region"]) & np.all(smp["u"] == smp["want_u"], axis=0)
    with np.errstate(invalid="ignore"):
        dom = (keep & ~ok & np.isfinite(smp["value"]) & (c.region == Region.REGION_I)
               & (c.tau_straight < smp["value"] - 1e-9) & _straight_path_valid(S, X, c.tau_straight))
    return c, keep & ~dom, ok, dom


def _table_1_power(P: Partition, smp: dict) -> dict:
    """The smallest displacement of each boundary of ``P`` (:class:`~verify.paper.game.partition.Perturbation`, each kind
    both ways) that makes a state of ``smp`` that the real ``P`` gets right disagree (:func:`smallest_detected`)."""
    _, keep0, ok0, _ = _table_1_compare(P, smp)
    right = keep0 & ok0

    def detects(**kw) -> bool:
        _, keep, ok, _ = _table_1_compare(P.perturbed(**kw), smp)
        return bool((keep & ~ok & right).any())
    return {label: smallest_detected(lambda e, k=k, sign=sign: detects(**{k: sign * e}))
            for label, (k, sign) in Perturbation.DISPLACEMENTS.items()}


claim("table-1", "Pursuer controls per region", "Table 1, Fig. 2(b)",
      "US and I: straight; II and III: rotate in place toward the evader; DS: randomized; merged "
      "regions R_S, R_R, for all four quadrants by symmetry.",
      SEC4, depends=("isaacs-hamiltonian", "eq-9", "lemma-7", "lemma-5"), requires_capture=True,
      methods=("symmetry", "synthesis", "characteristics-vs-partition"), expected=Status.VERIFIED,
      expected_reason="numerical characteristics and the synthesis of V against the partition",
      general=True, expect="symmetry=certified synthesis=verified characteristics-vs-partition=verified")


@check("table-1")
def table_1(ctx: Context) -> Outcome:
    """Table 1's controls per region against numerical characteristics, and the quadrant symmetries."""
    out = Outcome()
    P = Partition.from_params(ctx.params)
    S = P.surfaces
    p = ctx.params
    facts_method(out, "symmetry", symmetry_facts(), "the other quadrants and the DS tie follow by symmetry")
    n_s = ctx.samples(40, 10)
    smp = _table_1_sample(S, n_s, p.l * p.Vp_max / p.Ve_max,
                          ctx.pick((1e-3, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99, 0.999), quick=(0.01, 0.1, 0.5, 0.9, 0.99, 0.999)))
    c, keep, ok, dom = _table_1_compare(P, smp)
    fam = smp["family"]
    tally = {k: {"states": int((keep & (fam == i)).sum()), "disagree": int((keep & ~ok & (fam == i)).sum())}
             for i, k in enumerate(_T1_FAMILIES)}
    bad = [{"family": _T1_FAMILIES[int(fam[i])], "x": float(smp["X"][0, i]), "y": float(smp["X"][1, i]),
            "u": smp["u"][:, i].tolist(), "region": Region(int(c.region[i])).name}
           for i in np.flatnonzero(keep & ~ok)[:8]]
    dominated = {k: int((dom & (fam == _T1_FAMILIES.index(k))).sum()) for k in ("II", "III")}
    us = fam == _T1_FAMILIES.index("US")
    t0 = time.perf_counter()
    power = _table_1_power(P, smp)
    n_all = sum(v["states"] for v in tally.values())
    record_power(out, "characteristics-vs-partition", {
        **power, "samples": n_all, "states_on_both_sides_of_the_surfaces": smp["near_surfaces"],
        "surface_offsets": list(SURFACE_OFFSETS), "seconds": round(time.perf_counter() - t0, 3),
        "meaning": ("the smallest relative displacement of each boundary of the partition (the others unchanged) for which "
                    "some state that the partition gets right disagrees; None: not detected up to the ladder's top")})
    from verify.paper.figures import partition_figure
    out.figures.append(ctx.save_figure(partition_figure(ctx.params), "fig2b_partition",
                                            caption="Fig. 2(b) reproduced: R_S (drive straight) and R_R (rotate in place) of P(Ve_max) over the four quadrants, from the toolkit's classifier."))
    out.evidence.update({
        "samples_and_disagreements": tally,
        "disagreements": bad, "where_characteristics_end": smp["ends"],
        "rotating_samples_inside_Region_I_beaten_by_the_straight_path": dominated,
        "US_straight": bool(np.all(ok[us])),
        "method": ("retro-time characteristics integrated numerically with Isaacs' controls chosen from the switching "
                   "functions (no assumed structure): from the UP (Region I, then Region II after the u2 switch) and from "
                   "the US with the rotation-branch costate (Region III); each sample's control and the partition's region "
                   "compared, with states on both sides of the TS and the BS where characteristics cross them (dense output "
                   "at relative retro-time offsets 1e-6..1e-2) and of the y-axis on both sides of y_c = l Vp / Ve_max"),
        "note": ("Region II characteristics, continued in retro-time, cross the BS into Region I near the BUP, where the "
                 "straight path reaches the state sooner (they are not optimal beyond the BS), and end on the non-usable "
                 "part of the capture circle; Region III ones end on the DS (x-axis). Between the last Region II "
                 "characteristic (from the TS at s_c) and the first Region III one (from the US at y_c) a fan of "
                 "characteristics leaves the corner (0, y_c), where the TS and the US meet with different costates; the "
                 "paper's tributary is the edge of that thin fan. The synthesised value in Region III is checked against "
                 "CasADi in partition-ocp, where it falls below the evader's straight-line bound."),
    })
    synthesis_outcome(out, ctx)
    n_bad = sum(v["disagree"] for v in tally.values())
    worst = max((v for v in power.values() if v is not None), default=None)
    blind = [k for k, v in power.items() if v is None]
    ok_all = n_bad == 0 and out.evidence["US_straight"]
    out.method("characteristics-vs-partition", Status.VERIFIED if ok_all else Status.REFUTED,
               f"{n_all} states on {smp['characteristics']} characteristics and the y-axis: controls (Vp, Vp) in Region I "
               f"and on the US, (Vp, -Vp) in Regions II and III; {n_bad} disagree; power: each of {len(power)} "
               "displacements of the partition's TS, BS and y_c (evidence['power']) is detected from a relative size of "
               + (f"{worst:.1e}" if worst is not None else "-") + " on"
               + (f"; not detected up to 0.1: {', '.join(blind)}" if blind else ""))
    return out


#: the synthesis method's tolerances: the main-equation residual with a finite-difference gradient (relative to
#: 1 + |grad V| Vp) and that gradient against the costate (relative), and how much the jump of V across the TS (and
#: across the US) must shrink, at every point, as the offset shrinks 100-fold (1e-5 -> 1e-7; a continuous V: ~1/100, a
#: discontinuous one not at all; the largest ratio seen over open cells of the atlas's range is 0.08)
SYNTHESIS_TOL = {"residual": 1e-4, "gradient": 1e-4, "jump_ratio": 0.25, "jump_floor": 1e-9}

#: the synthesis method's families whose value its power displaces (code of :class:`~verify.paper.game.ValueField`)
_SYNTHESIS_FAMILIES = {"Region I": 1, "Region II": 3, "the fan at (0, y_c)": 4, "Region III": 5}


def _synthesis_verdict(Sy, x, y, h, F, Fs, a, b_, Vp: float) -> dict:
    """The synthesis method's figures and verdict from sampled fields: ``F`` at the states, ``Fs`` at their four
    neighbours ``+-h``, ``a``/``b_`` on the two sides of the surfaces V must be continuous across (the TS, the US), at
    the offsets 1e-5 and 1e-7 (lists of two fields, the surfaces' points concatenated)."""
    same = (F.family > 0) & (F.family != 6) & np.all([G.family == F.family for G in Fs], axis=0)
    gx, gy = (Fs[0].V - Fs[1].V) / (2 * h), (Fs[2].V - Fs[3].V) / (2 * h)
    res_fd = np.abs(Sy.main_equation_residual(x, y, gx, gy))[same]
    # the residual is linear in the gradient, and a central difference's error is relative to |grad V| (h^2 |d3V| / |dV|):
    # it is compared relative to 1 + |grad V| Vp (steep and curved next to the capture circle's usable part)
    res_rel = res_fd / (1 + np.hypot(F.Vx, F.Vy)[same] * Vp)
    grad_err = (np.hypot(gx - F.Vx, gy - F.Vy) / np.hypot(F.Vx, F.Vy))[same]
    J = [np.abs(ai.V - bi.V) for ai, bi in zip(a, b_)]
    t = SYNTHESIS_TOL
    with np.errstate(invalid="ignore"):
        shrinks = bool(np.all(J[1] <= t["jump_ratio"] * J[0] + t["jump_floor"]))   # a nan (unresolved) does not shrink
    ok = bool(np.all(F.family != -1) and res_rel.max() < t["residual"] and grad_err.max() < t["gradient"] and shrinks)
    return {"same": same, "res_fd": res_fd, "res_rel": res_rel, "grad_err": grad_err, "gx": gx, "gy": gy,
            "jumps": [float(np.max(j)) for j in J], "jump_ratio_max": float(np.nanmax(J[1] / np.maximum(J[0], 1e-300))),
            "shrinks": shrinks, "ok": ok}


def _displaced_field(G, code: int, scale: float = 1.0, shift: float = 0.0):
    """The field ``G`` with ``V`` replaced by ``scale V + shift`` on the family ``code`` (its costate unchanged)."""
    from verify.paper.game import ValueField
    m = G.family == code
    return ValueField(np.where(m, scale * G.V + shift, G.V), G.Vx, G.Vy, G.family)


def _synthesis_power(Sy, x, y, h, F, Fs, a, b_, Vp: float) -> dict:
    """The smallest displacement of V on each family (scaled by ``1 + eps``; shifted by ``eps`` times its median value,
    a jump across the family's boundary) that the synthesis method's verdict detects, on the same samples."""
    rows = {}
    for name, code in _SYNTHESIS_FAMILIES.items():
        if not np.any(F.family == code):
            continue
        med = float(np.median(F.V[F.family == code]))
        for kind, disp in (("scaled by 1 + eps", lambda e: {"scale": 1.0 + e}), ("shifted by eps times its median",
                                                                                   lambda e: {"shift": e * med})):
            def detects(e, code=code, disp=disp):
                d = disp(e)
                Gs = [_displaced_field(G, code, **d) for G in (F, *Fs, *a, *b_)]
                return not _synthesis_verdict(Sy, x, y, h, Gs[0], Gs[1:5], Gs[5:7], Gs[7:9], Vp)["ok"]
            rows[f"V on {name} {kind}"] = smallest_detected(detects)
    return rows


def _family_boundaries_near_corner(Sy, S, radii=(0.1, 0.2, 0.4, 0.8), n: int = 4001, steps: int = 48):
    """Points just on both sides of every boundary between two families of the synthesis on circles around the US's
    start ``(0, y_c)`` (radii in ``l``), where the thin fan of characteristics from the corner meets Region III and
    Region II: ``(rho, theta_lo, theta_hi)`` arrays, the angle from ``+y`` bracketing each boundary to ``pi 2^-steps``
    (vectorized bisection). The y-axis itself (the US) is left to the US test."""
    rs, los, his = [], [], []
    th = np.linspace(0.0, np.pi, n)
    for rho in radii:
        r = rho * S.l
        fam = Sy.value(r * np.sin(th), S.y_c + r * np.cos(th)).family
        i = np.flatnonzero((fam[:-1] != fam[1:]) & (th[:-1] > 1e-3))
        rs.append(np.full(i.size, r))
        los.append(th[i])
        his.append(th[i + 1])
    r, lo, hi = (np.concatenate(v) for v in (rs, los, his))
    if r.size == 0:
        return r, lo, hi
    f_lo = Sy.value(r * np.sin(lo), S.y_c + r * np.cos(lo)).family
    for _ in range(steps):
        mid = 0.5 * (lo + hi)
        same = Sy.value(r * np.sin(mid), S.y_c + r * np.cos(mid)).family == f_lo
        lo, hi = np.where(same, mid, lo), np.where(same, hi, mid)
    return r, lo, hi


def synthesis_outcome(out: Outcome, ctx: Context) -> None:
    """The value function of the synthesis: the main equation with finite-difference gradients, continuity across the TS."""
    from verify.paper.game import Synthesis
    from verify.paper.figures import regions_figure, value_function_figure
    Sy = Synthesis.from_params(ctx.params)
    S = Sy.partition.surfaces
    Vp = ctx.params.Vp_max
    rng = np.random.default_rng(ctx.seed + 2)
    n = ctx.samples(20000, 3000)
    x, y = rng.uniform(-4, 4, (2, n)) * S.l
    F = Sy.value(x, y)
    h = 1e-6 * S.l
    Fs = [Sy.value(x + h, y), Sy.value(x - h, y), Sy.value(x, y + h), Sy.value(x, y - h)]
    ss = np.linspace(S.s_c, S.usable_part_angle, 202)[1:-1]
    tx, ty = S.transition_surface(ss)
    # the US (value (y - l)/(Vp - V)) against Region III beside it, from y_c to the sampled box's 4 l (at least 2 y_c)
    yu = S.y_c * np.geomspace(1 + 1e-3, max(2.0, 4 * S.l / S.y_c), 50)
    # and every family boundary near the corner (0, y_c): the fan against Region III and II, II against I
    fr, flo, fhi = _family_boundaries_near_corner(Sy, S)
    a = [Sy.value(np.concatenate([tx * (1 - d), np.zeros_like(yu), fr * np.sin(flo - d * S.l / fr)]),
                  np.concatenate([ty * (1 - d), yu, S.y_c + fr * np.cos(flo - d * S.l / fr)])) for d in (1e-5, 1e-7)]
    b_ = [Sy.value(np.concatenate([tx * (1 + d), d * yu, fr * np.sin(fhi + d * S.l / fr)]),
                   np.concatenate([ty * (1 + d), yu, S.y_c + fr * np.cos(fhi + d * S.l / fr)])) for d in (1e-5, 1e-7)]
    v = _synthesis_verdict(Sy, x, y, h, F, Fs, a, b_, Vp)
    same, res_fd, res_rel, grad_err, jumps = v["same"], v["res_fd"], v["res_rel"], v["grad_err"], v["jumps"]
    res_cost = np.abs(Sy.main_equation_residual(x, y, F.Vx, F.Vy))[same]
    counts = {name: int((F.family == code).sum()) for name, code in
              [("captured", 0), ("I", 1), ("US", 2), ("II", 3), ("fan", 4), ("III", 5), ("DS", 6), ("unresolved", -1)]}
    out.evidence["synthesis"] = {
        "samples": n, "families": counts, "compared_off_the_surfaces": int(same.sum()),
        "main_equation_residual_with_finite_difference_gradient_max": float(res_fd.max()),
        "main_equation_residual_with_finite_difference_gradient_relative_to_1_plus_grad_V_Vp_max": float(res_rel.max()),
        "main_equation_residual_with_costate_max": float(res_cost.max()),
        "finite_difference_vs_costate_gradient_relative_max": float(grad_err.max()),
        "jump_across_TS_and_US_at_relative_offsets_1e-5_1e-7": jumps, "jump_ratio_1e-7_over_1e-5_max_over_points":
            v["jump_ratio_max"], "jump_points": {"TS": int(ss.size), "US": int(yu.size)},
        "tolerances": dict(SYNTHESIS_TOL), "finite_difference_step": h}
    t0 = time.perf_counter()
    power = _synthesis_power(Sy, x, y, h, F, Fs, a, b_, Vp)
    record_power(out, "synthesis", {
        **power, "samples": n, "TS_and_US_points": int(ss.size + yu.size), "seconds": round(time.perf_counter() - t0, 3),
        "meaning": ("the smallest relative displacement of V on one family (its costate unchanged) for which the method's "
                    "verdict fails on the same samples; the partition's boundaries are characteristics-vs-partition's "
                    "object (the value beyond a displaced boundary is a smooth solution of the main equation too)")})
    worst = max((e for e in power.values() if e is not None), default=None)
    ok = v["ok"]
    out.method("synthesis", Status.VERIFIED if ok else Status.FAILED,
               f"V from the characteristics on {n} states of [-4l, 4l]^2: main-equation residual with finite-difference "
               f"grad V <= {res_fd.max():.1e} ({res_rel.max():.1e} relative to 1 + |grad V| Vp, at most 1e-4); finite-difference vs costate gradient <= {grad_err.max():.1e}; "
               f"jump across the TS and the US {jumps[0]:.1e} -> {jumps[1]:.1e} as the offset shrinks 1e-5 -> 1e-7 (at "
               f"every one of {ss.size} TS and {yu.size} US points by at least 4x: {v['shrinks']}); "
               f"{counts['unresolved']} unresolved; power: V scaled or shifted on Region I, II or III by "
               + (f"{worst:.1e}" if worst is not None else "-") + " (relative) or more is detected"
               + ("" if all(e is not None for e in power.values()) else
                  f", not up to 0.1: {', '.join(k for k, e in power.items() if e is None)}"))
    out.figures.append(ctx.save_figure(regions_figure(ctx.params), "fig2a_regions",
                                            caption="Fig. 2(a) reproduced: Regions I, II and III of quadrant I (and the fan of paths at (0, y_c)) from the synthesis, with the singular surfaces."))
    out.figures.append(ctx.save_figure(value_function_figure(ctx.params), "value_function",
                                            caption="The synthesised capture time V (contours) and the evader's optimal heading of Eq. (8) (arrows) over the whole plane."))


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
      general=True, cost=11, expect="proof-steps=certified dense-sampling=verified ocp=verified inclusion-arb-certificate=certified "
            "inclusion-parameter-box=certified")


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
               + (f"; {len(viol)} pairs violate it" if viol else "") + "; power: " + _inclusion_power_text(power))
    _lemma_1_ocp(out, ctx, pairs)
    return out


def _lemma_1_certificates(out: Outcome, ctx: Context, f_lo: float) -> None:
    """lemma-1's inclusion-arb-certificate (every pair of speeds of the sampled range) and inclusion-parameter-box."""
    from fractions import Fraction
    from verify.paper.certify.partition import BOX_WIDTH, as_record, inclusion_box_certificate, inclusion_range_certificate, parameter_box
    from verify.prover.record import add_certificate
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
    from verify.paper.ocp import solve_batch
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
    from verify.paper.certify.partition import as_record, inclusion_range_certificate
    from verify.prover.record import add_certificate
    from verify.paper.game.partition import table1_controls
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
      general=True, expect="dense-sampling=verified from-lemma-1-certificate=certified")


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
               + "; power: " + _inclusion_power_text(power))
    _remark_2_certificate(out, ctx)
    from verify.paper.figures import two_partitions_figure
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

    def detects(k: float) -> bool:
        """The analytic boundary moved to rho_v = k tan(S)/rho_d: does a decided grid point disagree that agreed?"""
        return bool((((RV >= k * np.tan(S) / RD) != geometric_closes) & decided & agree).any())
    power = {f"boundary rho_v = tan(S)/rho_d scaled {w}": smallest_detected(lambda e, sg=sg: detects(1 + sg * e))
             for w, sg in (("up", 1.0), ("down", -1.0))}
    power.update({"grid_points": n * n, "meaning": (
        "the smallest relative displacement of Theorem 4's boundary for which a grid point changes side against the "
        "barrier's geometry: about the grid's spacing next to the boundary")})
    return {"grid": [n, n], "agree": int((agree & decided).sum()), "disagree": int((~agree & decided).sum()),
            "on_boundary_within_1e-12": int((~decided).sum()), "closing_fraction": float(analytic_closes.mean()),
            "power": power, "arrays": (RV, RD, analytic_closes)}


claim("theorem-4", "Capture from everywhere", "Theorem 4",
      "Capture from everywhere iff rho_v < |tan S| / rho_d.",
      APPA, depends=("lemma-7",), methods=("phase-diagram", "capture-by-simulation", "capture-open-side",
                                           "escape-viability", "escape-closed-side", "capture-closed-side",
                                           "hji-capture-basin"), expected=Status.FAILED,
      expected_reason=("undecided on the open side next to the boundary: at (rho_v, rho_d) = (0.8, 0.9) (open; it closes at "
                       "rho_d = 0.9375) no non-stalling pursuer tried captures Gamma_P or the support-line evader within "
                       "t_max in sampled data (the exact Pi_P captures Gamma_P there but chatters against other evaders); "
                       "decided elsewhere: the boundary, capture of every evader class from every sampled start at three "
                       "open pairs, escape of the support-line evader behind a closed barrier (with its margin bound), "
                       "capture from the region contiguous to the UP, and the HJI basin"),
      general=True, cost=40, expect="phase-diagram=verified capture-by-simulation=verified capture-open-side=failed "
              "escape-viability=verified escape-closed-side=verified capture-closed-side=verified "
              "hji-capture-basin=verified")


@check("theorem-4")
def theorem_4(ctx: Context) -> Outcome:
    """Theorem 4 on both sides of its boundary: the boundary itself (phase diagram), capture from every sampled state
    where the barrier is open (exact and sampled-data play against several evader classes), escape behind a closed
    barrier (the support-line evader, its viability inequality and its runs) and capture from the region contiguous
    to the UP, and the HJI capture basin."""
    out = Outcome()
    pd = barrier_phase_diagram(ctx, ctx.samples(401, 81))
    RV, RD, closes = pd.pop("arrays")
    from verify.paper.figures import PhaseDiagram, phase_diagram_figure
    out.figures.append(ctx.save_figure(phase_diagram_figure(ctx.params, PhaseDiagram(RV, RD, closes)), "phase_diagram",
                                            caption="Theorem 4 / Lemma 7: where the barrier closes over (rho_v, rho_d) (red: the evader can escape), the boundary rho_v = tan(S)/rho_d, and the paper's example."))
    out.evidence["phase_diagram"] = pd
    power = record_power(out, "phase-diagram", pd.pop("power"))
    out.method("phase-diagram", Status.VERIFIED if pd["disagree"] == 0 else Status.REFUTED,
               f"{pd['agree']} grid points: rho_v >= tan(S)/rho_d exactly where the barrier segment reaches the y-axis "
               f"(the TS vanishes); {pd['disagree']} disagree; power: the boundary displaced by "
               + " / ".join(f"{v:.1e}" if v is not None else "-" for k, v in power.items() if k.startswith("boundary"))
               + " (up / down, relative) is detected")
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
    from verify.paper.game.play import Match, simulate_matches
    from verify.paper.game.strategies import EvaderStrategy, PartitionStrategy
    from verify.paper.claims.section5 import polar_grid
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
    from verify.paper.game.escape import RadialEvader, SupportLineEvader
    from verify.paper.game.play import reduced_evader, straight_evader
    from verify.paper.game.strategies import EvaderStrategy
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
    from verify.paper.game.play import play_sampled_matches, rotation_limited_hold
    from verify.paper.game.strategies import USPursuitPursuer
    from verify.paper.game.play import Match
    from verify.paper.claims.section5 import polar_grid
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
    from verify.paper.game import hji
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
    """``escape-viability``: the inequality behind the support-line evader (:mod:`verify.paper.game.escape`), sampled.

    Behind a closed barrier, on ``0 < m(q) <= eps*`` the worst-case rate of ``n* . q`` over the wheel box is ``>= 0``
    (so ``m(t) >= min(m(0), eps*)`` against any pursuer); ``eps* >= 0`` exactly where Lemma 7's barrier closes (over
    the phase-diagram grid); the barrier of the toolkit's surfaces is the tangent at the BUP through ``(0, y_c)``.
    On the open side the same inequality fails beside ``C`` (the argument is not vacuous)."""
    from verify.paper.game.escape import escape_margin, margin_rate_lower_bound, support_margin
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
    smallest support margin ``m`` over the run, against the bound ``min(m(0), eps*)`` (:mod:`verify.paper.game.escape`).

    ``escaped`` holds only if no game was captured within ``t_max`` and the margin never fell below the bound by more
    than ``tol = 1e-3 l``."""
    from verify.paper.game.escape import escape_margin, support_margin
    from verify.paper.game.play import play_sampled_matches, reduced_evader
    from verify.paper.game.play import Match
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
    from verify.paper.game.strategies import USPursuitPursuer
    from verify.paper.game.strategies import PartitionStrategy, PursuitStrategy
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
    from verify.paper.game.escape import RadialEvader, SupportLineEvader, support_margin
    from verify.paper.game.play import play_sampled_matches, rotation_limited_hold, straight_evader
    from verify.paper.game.play import Match
    from verify.paper.claims.section5 import polar_grid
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
        "rows": esc_rows, "evader": "support-line escape evader (verify.paper.game.escape), sampled data",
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

"""Beyond the paper: the corrected synthesis where the paper's fails (issue 29): ``value-solution``.

``V*`` (:class:`~verify.paper.game.corrected.CorrectedSynthesis`) is the paper's construction with the universal
surface replaced by the tracking surface of :mod:`derivations.tracking`: on the y-axis beyond ``y_c`` the pursuer
tracks and the evader heads ``atan(b / y)`` off the axis, and Region III is rebuilt from that surface. The check holds
``V*`` against the derivation's identities and Isaacs' equation, against the HJI solution (independent of it), against
the rigorous bracket (:func:`~verify.paper.certify.tracking.certified_bracket`), and in closed loop: the corrected
players against each other realize ``V*``, and neither gains against the other's strongest opponents found.
"""
from __future__ import annotations

import math

import numpy as np

from derivations.tracking import check_holds, tracking_surface
from verify.core import Context, Outcome, Status, check
from verify.paper.certify.tracking import certified_bracket
from verify.paper.claims._spec import BEYOND, claim
from verify.paper.game import PursuitStrategy, Synthesis, hji
from verify.paper.game.bounds import axis_structure, lattice_step
from verify.paper.game.corrected import CorrectedPursuer, CorrectedSynthesis, corrected_evader
from verify.paper.game.synthesis import ValueField
from verify.paper.game.play import play_sampled_matches, reduced_evader, straight_evader
from verify.paper.game.play.players import Match
from verify.paper.game.reference import compare_families, hji_states
from verify.paper.game.strategies import BandedPartitionStrategy, EvaderStrategy
from verify.paper.game.tracking import (region3_fold_time, region3_switch_time, rotate_then_drive_upper_bound,
                                        rotate_to_ts_upper_bound, rotation_upper_bound, straight_evader_alignment_time,
                                        tracking_feasible, disc_alignment_is_first)
from verify.paper.ocp import best_straight_line
from verify.paper.params import GameParameters

__all__ = ["solution_states"]

#: the families ``V*`` changes (tracking surface, fan, Region III, beside the DS) and the ones it keeps (I, II)
CHANGED, KEPT = (2, 4, 5, 6), (1, 3)


claim("value-solution", "The corrected synthesis near the y-axis", "beyond the paper",
      "Where the paper's synthesis is not the value (on and beside the y-axis beyond y_c, in Region III), the corrected "
      "synthesis: its singular surfaces, which player is indifferent where, both players' controls, its value V* "
      "against the HJI value and inside the bracket of value-bounds, and its strategies realizing V* in closed loop.",
      BEYOND, depends=("value-bounds",), requires_capture=True,
      methods=("structure", "value-vs-hji", "inside-bracket", "rotation-guarantee", "closed-loop"),
      expected=Status.VERIFIED,
      expected_reason=("V* is the paper's construction with the US replaced by the tracking surface (derived; its "
                       "value on the axis is the tracking pursuer's proven guarantee U, its optimality a conjecture "
                       "that rests on the corner condition); it is expected to agree with the HJI family by family, to "
                       "lie in every proven bracket, to equal the rotate-then-track pursuer's proven guarantee in "
                       "Region III and the rotate-to-TS pursuer's in Region II and stay below them elsewhere, and the "
                       "corrected players to realize it in sampled data to O(dt)"),
      general=True, cost=25, sampled=("value-vs-hji", "inside-bracket", "rotation-guarantee", "closed-loop"),
      expect="structure=verified value-vs-hji=verified inside-bracket=verified rotation-guarantee=verified "
             "closed-loop=verified",
      samples="value-vs-hji=397|quick=123 inside-bracket=62|quick=52 rotation-guarantee=19587 closed-loop=7",
      tolerance={
          "inside-bracket": {
              "value": "1e-09",
          },
          "rotation-guarantee": {
              "value": "1e-09",
          },
          "closed-loop": {
              "loop": "0.09551663498|quick=0.1015811605",
          },
      })


def solution_states(p: GameParameters, speed: float, C: CorrectedSynthesis, rng, n_region3: int) -> list[tuple[str, float, float]]:
    """States ``(kind, x, y)`` where ``V*`` is held against the bracket at one speed: 10 on the y-axis beyond ``y_c``
    (``y / y_c`` from 1.05 to 3), 3 beside it (``x = 0.1 l``), ``n_region3`` drawn by ``rng`` from ``V*``'s Region III
    on the centres of a 48 x 48 lattice of ``[0, 3 y_c]^2`` (inside ``r = 3 y_c``), and 3 beside the DS."""
    y_c = C.partition.surfaces.y_c
    out = [("axis above y_c", 0.0, f * y_c) for f in (1.05, 1.1, 1.2, 1.3, 1.4, 1.5, 1.75, 2.0, 2.5, 3.0)]
    out += [("beside axis", 0.1 * p.l, f * y_c) for f in (1.1, 1.3, 1.5)]
    g = (np.arange(48) + 0.5) * (3 * y_c / 48)       # 48 x 48 cells of [0, 3 y_c]^2 (y_c may be 100 l)
    X, Y = (a.ravel() for a in np.meshgrid(g, g, indexing="ij"))
    keep = (np.hypot(X, Y) < 3 * y_c) & (X > 0.2 * p.l)
    X, Y = X[keep], Y[keep]
    fam = C.value(X, Y).family
    idx = np.flatnonzero(fam == 5)
    out += [("III", float(X[i]), float(Y[i])) for i in rng.choice(idx, size=min(n_region3, idx.size), replace=False)]
    out += [("beside DS", f * p.l, 0.05 * p.l) for f in (1.5, 1.75, 2.0)]
    return out


#: the corrected synthesis' singular surfaces and both players' controls (derivations.tracking, the families of
#: CorrectedSynthesis); what is derived and what is conjectured
STRUCTURE = {
    "tracking surface (the y-axis beyond y_c)": (
        "a universal surface of the pursuer: it tracks, turning at omega = -e_x / y and driving at Vp - b |omega| (one "
        "wheel at Vp, the other at Vp - 2 b |e_x| / y: a singular control between straight drive and rotation, where its "
        "switching function sigma_2 vanishes at the kink's subgradient p* = (b C / y, C)); the evader heads atan(b / y) "
        "off the axis, on either side (it picks one: the value has a convex corner there); the state slides along the "
        "axis at the closing rate Vp - Ve sqrt(1 + b^2 / y^2), and V* = U(y). Derived: the pursuer's guarantee "
        "(proven), the corner condition H(p*) = 0; conjectured: that the evader can force U (the HJI agrees)"),
    "straight drive's set (k |x| + Ve y <= Vp l)": (
        "the pursuer drives straight and captures every evader (proven); it meets the axis at y_c, where the tracking "
        "surface ends and the paper's straight pursuit (Region I) takes over; the evader flees radially there"),
    "Region III (beside the axis, and beside the DS)": (
        "rebuilt from the tracking surface: in retro-time the pursuer turns in place towards the evader and the evader "
        "runs straight in the world along the costate (a, C(q)) it leaves the axis with, a the root of the rotation "
        "branch's main equation at V_y = C(q); V* = U(q) + sigma"),
    "fan at (0, y_c)": "the paper's fan of rotating characteristics, widened to the corrected axis costate at y_c",
    "Regions I and II, the TS, the BS, the DS": "the paper's (the HJI and the OCP agree with them)",
    "straight band on the axis": (
        "none: the pursuer tracks (its turn rate is e_x / y, not zero); the HJI's straight band of a grid spacing or "
        "two is its grid's smearing of the corner (value-hji)"),
}

#: nodes per side of the lattice V*'s continuity and Isaacs' equation are checked on (over [0, 3 y_c]^2)
LATTICE = 300
#: nodes per side of the lattice V* is held against the rotate-then-track guarantee on (over [0, 3 y_c]^2)
GUARANTEE_LATTICE = 100


def _quantiles(a: np.ndarray) -> dict | None:
    """The median and the largest of ``a`` (``None`` when empty)."""
    return {"median": float(np.median(a)), "max": float(np.max(a))} if a.size else None


def _richardson(fine, coarse) -> np.ndarray:
    """First-order Richardson extrapolant ``2 T(dt) - T(2 dt)`` of capture times at holds ``dt`` and ``2 dt``; ``inf``
    where the finer hold's play does not capture (nothing to extrapolate), the finer value where only it captures."""
    fine, coarse = np.asarray(fine, float), np.asarray(coarse, float)
    with np.errstate(invalid="ignore"):
        return np.where(np.isfinite(fine) & np.isfinite(coarse), 2 * fine - coarse, fine)


def _loop_realizes(fine, coarse, value, tol) -> tuple[np.ndarray, np.ndarray]:
    """Whether sampled plays at holds ``dt`` (``fine``) and ``2 dt`` (``coarse``) realize ``value``, per state:
    ``direct`` (the finer hold within ``tol``, its error not above the coarser's) or ``by_richardson`` (otherwise: the
    error at least shrinks to 0.6 of the coarser's, as first-order convergence halves it, and the Richardson
    extrapolant :func:`_richardson` is within ``tol``)."""
    err_f, err_c = np.abs(fine - value), np.abs(coarse - value)
    direct = (err_f <= tol) & (err_f <= err_c + 1e-9)
    by_richardson = ~direct & (err_f <= 0.6 * err_c) & (np.abs(_richardson(fine, coarse) - value) <= tol)
    return direct, by_richardson


def _observed_order(T1, T2, T3) -> tuple[np.ndarray, np.ndarray]:
    """``(T0, order)`` from capture times at holds ``4 dt``, ``2 dt``, ``dt``: the observed order ``log2(d1 / d2)`` of
    the differences ``d1 = T1 - T2``, ``d2 = T2 - T3`` and the extrapolant ``T3 - d2 / (2^order - 1)`` (Richardson with
    the order measured, not assumed); ``nan`` where the differences do not shrink with one sign."""
    T1, T2, T3 = (np.asarray(a, float) for a in (T1, T2, T3))
    d1, d2 = T1 - T2, T2 - T3
    with np.errstate(invalid="ignore", divide="ignore"):
        ok = np.isfinite(d1) & np.isfinite(d2) & (d1 * d2 > 0) & (np.abs(d1) > np.abs(d2))
        order = np.where(ok, np.log2(np.abs(d1) / np.abs(d2)), np.nan)
        return np.where(ok, T3 - d2 / (2.0 ** order - 1.0), np.nan), order


def _rotation_guarantee(p: GameParameters, Cs: dict) -> tuple[Status, str, dict]:
    """``V*`` against the rotate-then-track pursuer's guarantee (:func:`~verify.paper.game.tracking.rotation_upper_bound`,
    an independent one-dimensional supremum; proven in Arb at the bracket's states), the rotate-then-drive pursuer's
    (:func:`~verify.paper.game.tracking.rotate_then_drive_upper_bound`) and, in Region II, the rotate-to-TS pursuer's
    (:func:`~verify.paper.game.tracking.rotate_to_ts_upper_bound`, the paper's Region II play): never above any (each
    bounds the value); equal to the first in Region III, whose characteristics are that pursuer's play against the
    evader running straight to its best alignment point, except where the supremum aligns at or below ``y_c`` (the
    fan's apex, where the straight drive's set, which that guarantee does not use, is entered first) and where that
    guarantee is loose (its disc ignores that the alignment must be the first): there equal to the same pursuer's
    capture time against the best straight-running evader, first alignment exact
    (:func:`~verify.paper.game.tracking.straight_evader_alignment_time`); and equal to the
    third in Region II, whose characteristics are the paper's pursuer turning until the TS against the evader running
    straight to its best point of it."""
    ev, notes, ok, above_any = {}, [], True, False
    n = 0
    for speed, C in Cs.items():
        y_c = C.partition.surfaces.y_c
        g = np.linspace(0.0, 3 * y_c, GUARANTEE_LATTICE)
        X, Y = np.meshgrid(g, g, indexing="ij")
        F = C.value(X, Y)
        on = (F.family > 0) & np.isfinite(F.V)
        UB, s_star, rho = rotation_upper_bound(p, speed, X[on], Y[on], alignment=True)
        drive = rotate_then_drive_upper_bound(p, speed, X[on], Y[on])
        V, fam = F.V[on], F.family[on]
        r2 = fam == 3
        ts = np.full(V.shape, np.inf)
        ts[r2] = rotate_to_ts_upper_bound(p, speed, X[on][r2], Y[on][r2])
        # V* converged to 1e-9 (1 + V*) (its Newton tolerance); the suprema are refined to far below that
        tol = 1e-9 * (1 + np.abs(V))
        best = np.minimum(np.minimum(UB, drive), ts)
        above = V > best + tol
        r3 = fam == 5
        # the supremum at U's kink y_c: its refined maximizer lies within rounding of y_c (1e-6 is far above that)
        corner = rho <= y_c * (1 + 1e-6)
        unequal = r3 & ~corner & (np.abs(UB - V) > tol)
        # where the guarantee can be loose (its maximizer is no first alignment of a straight runner: its disc ignores
        # that the alignment must be the first; a slowly closing bearing, edge set p07) Region III's V* must still be
        # that pursuer's play against the best straight-running evader, its first alignment exact (an independent
        # one-dimensional search; a payoff, not a bound). Where the maximizer is a first alignment the guarantee is a
        # straight runner's payoff, and V* must equal it
        loose = unequal & ~disc_alignment_is_first(p, speed, X[on], Y[on], s_star, rho)
        straight = np.full(V.shape, np.nan)
        if loose.any():
            straight[loose] = straight_evader_alignment_time(p, speed, X[on][loose], Y[on][loose])
        explained = loose & (np.abs(straight - V) <= tol)
        unequal2 = r2 & (np.abs(ts - V) > tol)
        n += int(on.sum())
        worst = [{"x": float(a), "y": float(b), "V*": float(v), "guarantee": float(u)}
                 for a, b, v, u in zip(X[on][above], Y[on][above], V[above], best[above])][:6]
        ev[f"V={speed:g}"] = {"states": int(on.sum()), "above_guarantee": int(above.sum()), "worst_above": worst,
                              "region3_states": int(r3.sum()), "region3_equal": int((r3 & ~unequal & ~corner).sum()),
                              "region3_corner_alignment": int((r3 & corner).sum()),
                              "region3_unequal": int(unequal.sum()),
                              "region3_equal_straight_evader": int(explained.sum()),
                              "region3_loose": int(loose.sum()),
                              "region3_straight_evader_max_difference": float(np.max(np.abs(straight - V)[loose],
                                                                                     initial=0.0)),
                              "region3_max_difference": float(np.max(np.abs(UB - V)[r3 & ~corner], initial=0.0)),
                              "largest_excess_elsewhere": float(np.max((UB - V)[~r3], initial=0.0)),
                              "region2_states": int(r2.sum()), "region2_equal_ts": int((r2 & ~unequal2).sum()),
                              "region2_max_difference": float(np.max(np.abs(ts - V)[r2], initial=0.0)),
                              "region2_drive_over_V*": _quantiles(((np.minimum(UB, drive) - V) / V)[r2])}
        above_any |= bool(above.any())
        ok &= not (unequal & ~explained).any() and not unequal2.any()
        e = ev[f"V={speed:g}"]
        q2 = e["region2_drive_over_V*"]
        notes.append(f"V = {speed:g}: {e['states']} lattice states, V* above a guarantee at {e['above_guarantee']}; "
                     f"in Region III equal to it at {e['region3_equal']} of {e['region3_states']} (largest difference "
                     f"{e['region3_max_difference']:.1e}; {e['region3_corner_alignment']} align at or below y_c, "
                     f"{e['region3_unequal']} differ"
                     + (f": at {e['region3_loose']} of them the guarantee's maximizer is no first alignment of a "
                        f"straight runner (the guarantee loose), and there V* is that pursuer's capture time against the "
                        f"best straight-running evader, its first alignment exact, at "
                        f"{e['region3_equal_straight_evader']} (largest difference "
                        f"{e['region3_straight_evader_max_difference']:.1e}; not proven an upper bound there)"
                        if e["region3_unequal"] else "")
                     + f"); in Region II equal to the rotate-to-TS guarantee at "
                     f"{e['region2_equal_ts']} of {e['region2_states']} (largest difference "
                     f"{e['region2_max_difference']:.1e}), where the better of the other two is "
                     + (f"{100 * q2['median']:.2g}% (median) and {100 * q2['max']:.2g}% (largest) above V*" if q2
                        else "not sampled"))
    detail = ("V* against the rotate-then-track pursuer's guarantee sup_s [s + U(reach(s))], the "
              "rotate-then-drive pursuer's (it drives straight once the state is in the straight set) and in Region II "
              "the rotate-to-TS pursuer's (it drives straight once the state is in Region I), each an upper "
              "bound on the value (tolerance 1e-9 (1 + V*), V*'s Newton tolerance): " + "; ".join(notes))
    # V* above a proven upper bound is not the value there: a fault of the construction (not of the paper), so FAILED
    status = Status.VERIFIED if ok and not above_any else Status.FAILED
    if above_any:
        detail += "; V* is above a proven upper bound on the value, so it is not the value there"
    return status, detail, {**ev, "samples": n}


def _crosses(p0, p1, q0, q1) -> bool:
    """Whether the segments ``p0 p1`` and ``q0 q1`` meet (orientations of each pair's ends about the other, and their
    boxes overlapping, which settles the collinear case)."""
    def side(a, b, c):
        return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    boxes = all(min(p0[k], p1[k]) <= max(q0[k], q1[k]) and min(q0[k], q1[k]) <= max(p0[k], p1[k]) for k in (0, 1))
    return boxes and side(p0, p1, q0) * side(p0, p1, q1) <= 0 and side(q0, q1, p0) * side(q0, q1, p1) <= 0


def _jumps(F, X, Y, h: float, barrier=None) -> list[dict]:
    """Neighbour pairs of a lattice field ``F`` (``(n, n)`` arrays, spacing ``h``) whose difference exceeds three
    local Lipschitz bounds ``h max(|grad V|)`` of the pair (pairs with a captured node left out: the value jumps at
    the capture circle's non-usable part), worst first. With ``barrier`` (its two ends, the BUP and its TS end) each
    pair says whether it straddles it (``across_barrier``): the barrier of Lemma 7 is where the value jumps, between
    the states captured through the UP and those that first go round it."""
    V, G, fam = F.V, np.hypot(F.Vx, F.Vy), F.family
    out = []
    for axis in (0, 1):
        a = [slice(None)] * 2
        b = [slice(None)] * 2
        a[axis], b[axis] = slice(0, -1), slice(1, None)
        a, b = tuple(a), tuple(b)
        d = np.abs(V[b] - V[a])
        loc = h * np.fmax(G[a], G[b])
        ok = (fam[a] > 0) & (fam[b] > 0) & np.isfinite(d) & np.isfinite(loc)
        ratio = np.where(ok, d / np.where(loc > 0, loc, np.inf), 0.0)
        for i in zip(*np.nonzero(ratio > 3)):
            p0, p1 = (float(X[a][i]), float(Y[a][i])), (float(X[b][i]), float(Y[b][i]))
            out.append({"ratio": float(ratio[i]), "jump": float(d[i]),
                        "families": (int(fam[a][i]), int(fam[b][i])), "from": list(p0), "to": list(p1),
                        "across_barrier": bool(barrier is not None and _crosses(p0, p1, *barrier))})
    return sorted(out, key=lambda j: -j["ratio"])


def _structure(p: GameParameters, Cs: dict, fields_by_speed: dict) -> tuple[Status, str, dict]:
    """The derivation's identities, Isaacs' main equation on V*'s families, V*'s continuity, and the HJI's heading at
    the axis against atan(b / y)."""
    T = tracking_surface()
    failed = sorted(k for k, v in T.checks.items() if not check_holds(k, v))
    ev: dict = {"identities": len(T.checks), "identities_failed": failed}
    ok = not failed
    notes = []
    for speed, C in Cs.items():
        y_c = C.partition.surfaces.y_c
        g = np.linspace(0.0, 3 * y_c, LATTICE)
        h = float(g[1] - g[0])
        X, Y = np.meshgrid(g, g, indexing="ij")
        F = C.value(X, Y)
        # Isaacs' main equation on the rotation families (the tracking surface's kink: corner_zero_residual, exact)
        rot = np.isin(F.family, (3, 4, 5, 6))
        res = np.abs(C.main_equation_residual(X[rot], Y[rot], F.Vx[rot], F.Vy[rot]))
        res = res[np.isfinite(res)]
        S = C.partition.surfaces
        jumps = _jumps(F, X, Y, h, barrier=(S.bup, S.barrier_end))
        changed = [j for j in jumps if (j["families"][0] in CHANGED or j["families"][1] in CHANGED)
                   and not j["across_barrier"]]
        # the axis: V* from Region III at x = 1e-7 against U on the axis (the start value of its characteristics)
        ya = y_c * np.array([1.05, 1.3, 1.7, 2.5])
        seam = float(np.max(np.abs(C.value(np.full(4, 1e-7), ya).V - C.value(np.zeros(4), ya).V)))
        unresolved = int(np.count_nonzero(F.family == -1))
        # Isaacs' minimum along Region III's characteristics: the turn is the pursuer's minimizer up to the reverse
        # drive's tie sigma_tie(q) (derivation's region3_margins_residual, region3_switch_residual); each state's (q,
        # sigma) read off grad V* alone (region3_labels), so V* = U(q) + sigma also checks the inversion
        r3 = (F.family == 5) & (X > 0) & np.isfinite(F.V)
        F3 = ValueField(F.V[r3], F.Vx[r3], F.Vy[r3], F.family[r3])
        q3, s3 = C.region3_labels(X[r3], Y[r3], F3)
        margin = region3_switch_time(p, q3) - s3
        fold = region3_fold_time(p, speed, q3) - s3          # the map's Jacobian is nonzero before its fold
        identity = np.abs(C.axis_value(q3) + s3 - F3.V) / (1 + F3.V)
        # no Region III state on the lattice: nothing to hold (vacuous)
        tie_ok = bool(not r3.any() or (np.all(np.isfinite(margin)) and margin.min() > 0 and np.all(fold > 0)))
        ax = axis_structure(p, speed, fields_by_speed[speed])
        heads = [{"y": r["y"], "hji_deg": r["hji_heading_deg"], "error_deg": r["hji_heading_error_deg"],
                  "tracking_deg": math.degrees(math.atan(p.b / r["y"]))} for r in ax["rows"]
                 if np.isfinite(r["hji_heading_deg"]) and np.isfinite(r["hji_heading_error_deg"])]
        off = [r for r in heads if abs(r["hji_deg"] - r["tracking_deg"]) > 3 * r["error_deg"]]
        ev[f"V={speed:g}"] = {"main_equation_max_residual": float(res.max()) if res.size else None,
                              "lattice_step": h, "lattice_states": int(X.size), "unresolved_states": unresolved,
                              "jumps_beyond_three_local_bounds": jumps[:8], "jumps_at_changed_families": len(changed),
                              "axis_seam": seam, "headings": heads,
                              "region3_states": int(r3.sum()),
                              "region3_smallest_margin_to_the_tie": float(np.min(margin)) if r3.any() else None,
                              "region3_largest_sigma": float(np.max(s3)) if r3.any() else None,
                              "region3_smallest_margin_to_the_fold": float(np.min(fold)) if r3.any() else None,
                              "region3_value_identity_max": float(np.nanmax(identity)) if r3.any() else None}
        if not r3.any():
            r3_note = "no Region III state on the lattice; "
        elif tie_ok:
            r3_note = (f"turning in place is Isaacs' minimizer at all {int(r3.sum())} Region III states (their retro-"
                       f"times below the reverse drive's tie (b/Vp)(pi - 2 atan(b/q)) by at least {margin.min():.2g}, "
                       f"and below the fold of the map (q, sigma) -> (x, y) by at least {fold.min():.2g}; V* = U(q) + "
                       f"sigma from grad V* alone to {np.nanmax(identity):.1e} (1 + V*)); ")
        else:
            r3_note = (f"turning in place is not Isaacs' minimizer, or the characteristics fold, at some of the "
                       f"{int(r3.sum())} Region III states (smallest margins to the reverse drive's tie "
                       f"{np.min(margin):.2g}, to the fold {np.min(fold):.2g}); ")
        good = res.size and res.max() <= 1e-8 and not changed and seam <= 1e-5 and not off and tie_ok
        ok &= bool(good)
        notes.append(f"V = {speed:g}: main-equation residual <= {res.max():.1e} on {res.size} rotation states; on a "
                     f"{h:.3g} lattice {len(jumps)} neighbour jumps beyond three local Lipschitz bounds, "
                     f"{len(changed)} of them at a changed family off the barrier (the others are the paper's, at the "
                     f"capture disc, or across the barrier: {sum(j['across_barrier'] for j in jumps)}); "
                     f"Region III meets U on the axis to {seam:.1e}; "
                     + r3_note
                     + f"the HJI heading from the axis within three error "
                     f"bars of atan(b/y) at {len(heads) - len(off)} of {len(heads)} heights")
    detail = (f"{len(T.checks) - len(failed)} of {len(T.checks)} identities of the tracking surface hold; " + "; ".join(notes)
              + " (conjectured, not proven: that U is the value on the axis, i.e. that the evader can force it)")
    return (Status.VERIFIED if ok else Status.FAILED), detail, ev


@check("value-solution")
def value_solution(ctx: Context) -> Outcome:
    """V* (the synthesis with the tracking surface) against Isaacs' equation, the HJI, the proven bracket and play."""
    out = Outcome()
    p = ctx.params
    speeds = (p.Ve_max, p.Ve)
    blocked = [v for v in speeds if not tracking_feasible(p, v)]
    if blocked:
        why = (f"the tracking pursuer does not close in at y_c for speed {blocked} (Vp <= Ve sqrt(1 + b^2/y_c^2)): "
               "the corrected synthesis is not built there")
        out.method("structure", Status.SKIPPED, why)
        out.method("value-vs-hji", Status.SKIPPED, why)
        out.method("inside-bracket", Status.SKIPPED, why)
        out.method("rotation-guarantee", Status.SKIPPED, why)
        out.method("closed-loop", Status.SKIPPED, why)
        return out
    Cs = {v: CorrectedSynthesis.from_params(p, v) for v in speeds}
    cases = hji.paper_cases(p, ctx.depth)
    solved = hji.solve_fields([s for q, v, dep in cases for s in hji.grid_sequence(q, v, dep)])
    fields_by_speed = {v: solved[3 * k:3 * k + 3] for k, (_, v, _) in enumerate(cases)}

    st, detail, ev = _structure(p, Cs, fields_by_speed)
    out.method("structure", st, detail)
    out.evidence["structure"] = {**ev, "surfaces": STRUCTURE}

    # --- V* against the HJI on value-hji's lattice, family by family (compare_families' rule)
    fams, n_cmp, paper_fams, orders = {}, 0, {}, {}
    for v in speeds:
        x, y = hji_states(p, v, lattice_step(ctx.depth))
        F = Cs[v].value(x, y)
        E = hji.extrapolate(fields_by_speed[v], x, y)
        orders[v] = hji.group_extrapolation(E, F.family)[2]
        fams[f"V={v:g}"] = compare_families(E, F.V, F.family, x, y)
        S = Synthesis.from_params(p, speed=v).value(x, y)
        paper_fams[f"V={v:g}"] = {k: f["verdict"] for k, f in compare_families(E, S.V, S.family, x, y).items()}
        n_cmp += int(np.count_nonzero(E.reached & np.isfinite(F.V)))
    dis = [(lab, name) for lab, fs in fams.items() for name, f in fs.items() if f["verdict"] == "disagrees"]
    agree = [(lab, name) for lab, fs in fams.items() for name, f in fs.items() if f["verdict"] == "agrees"]
    out.method("value-vs-hji", Status.VERIFIED if not dis and agree else Status.FAILED,
               f"{n_cmp} states at both speeds: no family of V* beyond three HJI error bars"
               + (f" except {dis}" if dis else "") + f"; resolved and agreeing: {agree}; the paper's synthesis on the "
               f"same states: {paper_fams}", samples=n_cmp)
    out.evidence["families"] = {lab: {name: {k: f[k] for k in ("n", "extrapolated_median_gap", "extrapolated_worst_gap",
                                                                "median_error", "agree", "undecided", "disagree",
                                                                "resolved", "verdict")}
                                      for name, f in fs.items()} for lab, fs in fams.items()}
    out.evidence["paper_synthesis_families"] = paper_fams

    # --- V* inside the proven bracket
    rng = np.random.default_rng(ctx.seed + 29)
    rows = []
    for v in speeds:
        states = solution_states(p, v, Cs[v], rng, ctx.samples(20, 14, 40) if v == p.Ve_max else ctx.samples(10, 6, 20))
        # the rotate-to-TS pursuer's float guarantee as a batch (the bracket encloses it where it is the lowest)
        ts = rotate_to_ts_upper_bound(p, v, np.array([s[1] for s in states]), np.array([s[2] for s in states]))
        for (kind, x0, y0), est in zip(states, ts.tolist()):
            line, alpha = best_straight_line(p, x0, y0, v)
            c = certified_bracket(p, v, x0, y0, alpha=alpha, line_bound=line, ts_estimate=est)
            rows.append({"x": x0, "y": y0, "speed": v, "kind": kind, "value": None, "lower": c["lower"],
                         "upper": c["upper"], "lower_by": c["lower_by"], "upper_by": c["upper_by"],
                         "width": None if c["upper"] is None else (c["upper"] - c["lower"]) / c["upper"]})
    for v in speeds:
        mine = [r for r in rows if r["speed"] == v]
        for r, val in zip(mine, Cs[v].value(np.array([r["x"] for r in mine]), np.array([r["y"] for r in mine])).V):
            r["value"] = float(val)
    # V* is a float from Newton iterations converged to 1e-9 (1 + |X|) in the state: 1e-9 (1 + V*) in the value
    tol = lambda r: 1e-9 * (1 + abs(r["value"]))   # noqa: E731
    below = [r for r in rows if r["value"] < r["lower"] - tol(r)]
    above = [r for r in rows if r["upper"] is not None and r["value"] > r["upper"] + tol(r)]
    axis = [r for r in rows if r["kind"] == "axis above y_c" and r["speed"] == p.Ve_max]
    r3 = [r for r in rows if r["kind"] == "III" and r["speed"] == p.Ve_max]
    narrow = [r for r in axis if r["width"] is not None and r["width"] <= 0.02]
    narrow3 = [r for r in r3 if r["width"] is not None and r["width"] <= 0.02]
    proven3 = [r for r in r3 if r["upper"] is not None]
    at_top = max((abs(r["upper"] - r["value"]) / (1 + r["value"]) for r in proven3), default=0.0)
    # V* outside a proven bracket is not the value there: a fault of the construction, not of the paper (FAILED)
    out.method("inside-bracket", Status.VERIFIED if not (below or above) else Status.FAILED,
               f"V* within the proven bracket at all {len(rows) - len(below) - len(above)} of {len(rows)} states "
               f"(lower: the committed line's reply bound or radial flight; upper: the tracking pursuer on the axis, "
               f"where V* is that bound by construction, the straight drive in its set, the rotate-then-track, "
               f"rotate-then-drive and rotate-to-TS pursuers elsewhere); on the axis beyond y_c at Ve_max the bracket is at most 2% wide at {len(narrow)} of "
               f"{len(axis)} states (widest {100 * max((r['width'] for r in axis), default=0):.2g}%); in Region III "
               f"an upper side is proven at {len(proven3)} of {len(r3)} states, V* within {at_top:.1e} (1 + V*) of it, "
               f"and the bracket is at most 2% wide at {len(narrow3)} (widest "
               f"{100 * max((r['width'] for r in proven3), default=0):.2g}%: the lower side, the committed line, is "
               f"the wide one)"
               + (f"; below the lower side at {[(r['x'], r['y'], r['speed']) for r in below[:4]]}" if below else "")
               + (f"; above the upper side at {[(r['x'], r['y'], r['speed']) for r in above[:4]]}" if above else ""),
               samples=len(rows), tolerance={"value": 1e-9})
    st, detail, ev = _rotation_guarantee(p, Cs)
    out.method("rotation-guarantee", st, detail, samples=ev.pop("samples"), tolerance={"value": 1e-9})
    out.evidence["rotation_guarantee"] = ev
    for v in speeds:   # CLAIMS.md's evidence per state: the HJI value and its error bar (None outside its box)
        mine = [r for r in rows if r["speed"] == v]
        xs_, ys_ = np.array([r["x"] for r in mine]), np.array([r["y"] for r in mine])
        E = hji.extrapolate(fields_by_speed[v], xs_, ys_)
        hv, he, _ = hji.group_extrapolation(E, Cs[v].value(xs_, ys_).family, orders[v])
        for r, a, e in zip(mine, hv, he):
            r["hji"], r["hji_error"] = (float(a), float(e)) if np.isfinite(a) and np.isfinite(e) else (None, None)
    out.evidence["states"] = rows

    # --- closed loop: the corrected players against each other and against the strongest opponents found; the same
    # loop plays item 4's table (the paper's strategies against the strongest opponents found)
    v = p.Ve_max
    y_c = Cs[v].partition.surfaces.y_c
    starts = [(0.0, 1.2 * y_c), (0.0, 1.5 * y_c), (0.1 * p.l, 1.3 * y_c)]
    starts += [(r["x"], r["y"]) for r in sorted(r3, key=lambda r: r["value"])[:3]] + [(1.5 * p.l, 0.05 * p.l)]
    xs, ys = np.array([s[0] for s in starts]), np.array([s[1] for s in starts])
    Fs = Cs[v].value(xs, ys)
    Vstar = Fs.V
    # the plays start where V* changes the paper's value (a changed family), and cost holds in proportion to V*:
    # starts beyond 20 l / Vp (a slow evader's y_c far out) are left out
    near = np.isfinite(Vstar) & (Vstar <= 20 * p.l / p.Vp_max) & np.isin(Fs.family, CHANGED)
    if not near.any():
        out.method("closed-loop", Status.SKIPPED, f"no start in a changed family with V* below 20 l/Vp (y_c = "
                   f"{y_c:.4g} l): the sampled plays would take more than 5000 holds each")
        return out
    starts = [s_ for s_, k in zip(starts, near) if k]
    xs, ys, Vstar = xs[near], ys[near], Vstar[near]
    fine = fields_by_speed[v][-1]
    holds = (0.008, 0.004)              # a halving: the Richardson extrapolant below assumes it
    t_max = 1.25 * float(np.max(Vstar)) + 1.0
    fan = np.linspace(0, 2 * np.pi, 24, endpoint=False)
    lines = straight_evader(np.tile(fan, xs.size))
    rx, ry = np.repeat(xs, 24), np.repeat(ys, 24)
    # Gamma_P through the nan-safe reduced feedback (as value-bounds plays it): where the paper's synthesis has no
    # characteristic through a state (family -1) it runs along the heading instead of leaving the game undefined
    paper_p, paper_e = BandedPartitionStrategy(p, v, band=0.05 * p.l), reduced_evader(EvaderStrategy(p, v).direction)
    hji_e = reduced_evader(fine.evader_direction)
    loops = {}
    for dt in holds:
        band = 3 * p.Vp_max / p.b * dt      # the tracking turn's band: stable and without overshoot at this hold
        cp, ce = CorrectedPursuer(p, v, band), corrected_evader(p, v)
        named = {"corrected vs corrected": Match(cp.controls, ce, xs, ys),
                 "corrected pursuer vs 24 straight lines": Match(cp.controls, lines, rx, ry),
                 "corrected pursuer vs the HJI evader": Match(cp.controls, hji_e, xs, ys),
                 "corrected pursuer vs the paper's evader Gamma_P": Match(cp.controls, paper_e, xs, ys),
                 "the HJI pursuer vs the corrected evader": Match(hji.HJIPursuer(fine, paper_p).controls, ce, xs, ys),
                 "the paper's pursuer Pi_P (US band 0.05) vs the corrected evader": Match(paper_p.controls, ce, xs, ys),
                 "the pursuit law vs the corrected evader": Match(PursuitStrategy(p).controls, ce, xs, ys)}
        if dt == holds[-1]:
            named.update({"the paper's pursuer vs 24 straight lines": Match(paper_p.controls, lines, rx, ry),
                          "the paper's pursuer vs the HJI evader": Match(paper_p.controls, hji_e, xs, ys),
                          "the HJI pursuer vs the paper's evader": Match(hji.HJIPursuer(fine, paper_p).controls,
                                                                         paper_e, xs, ys)})
        plays = play_sampled_matches(p, list(named.values()), v, dt=dt, t_max=t_max)
        loops[dt] = {k: (pl.capture_time.reshape(xs.size, 24).max(axis=1) if "24 straight" in k else pl.capture_time)
                     for k, pl in zip(named, plays)}
    fine_dt, coarse_dt = holds[-1], holds[0]
    # the sampled loop realizes the exact strategies to O(dt): the tolerance is 3 (1 + V*) dt at the finer hold, and the
    # error must shrink from the coarser hold. Where the closing rate is slim (the error's constant grows like its
    # inverse) the finer hold's error may exceed that tolerance while the loop still converges at first order: there
    # the error must halve with the hold (ratio at most 0.6) and the first-order Richardson extrapolant
    # 2 T(dt) - T(2 dt) must meet the same tolerance
    tol_cl = 3 * fine_dt * (1 + Vstar)
    L, Lc = loops[fine_dt], loops[coarse_dt]
    T_f, T_c = L["corrected vs corrected"], Lc["corrected vs corrected"]
    err_f, err_c, err_r = np.abs(T_f - Vstar), np.abs(T_c - Vstar), np.abs(_richardson(T_f, T_c) - Vstar)
    direct, by_richardson = _loop_realizes(T_f, T_c, Vstar, tol_cl)
    # where neither decides (the loop converging faster than first order: edge set p07), further holds dt / 2, dt / 4
    # measure the order from the last three: the Richardson extrapolant with it (between 0.5 and 3) must meet the
    # tolerance
    pending = ~(direct | by_richardson)
    by_order, order, third = np.zeros_like(pending), np.full(xs.size, np.nan), {}
    times, hold = [T_c, T_f], fine_dt
    for _ in range(2):                     # up to two more halvings, each at the states still undecided
        todo = pending & ~by_order
        if not todo.any():
            break
        hold /= 2
        cp3 = CorrectedPursuer(p, v, 3 * p.Vp_max / p.b * hold)
        (pl,) = play_sampled_matches(p, [Match(cp3.controls, corrected_evader(p, v), xs[todo], ys[todo])], v,
                                     dt=hold, t_max=t_max)
        T3 = np.full(xs.size, np.nan)
        T3[todo] = pl.capture_time
        times.append(T3)
        T0, o = _observed_order(times[-3], times[-2], T3)
        order = np.where(todo, o, order)
        by_order |= todo & (o >= 0.5) & (o <= 3.0) & (np.abs(T0 - Vstar) <= tol_cl)
        third = {"hold": hold, "holds": [coarse_dt, fine_dt] + [fine_dt / 2 ** (k + 1) for k in range(len(times) - 2)],
                 "capture_times": [[None if not np.isfinite(a) else round(float(a), 4) for a in T] for T in times[2:]],
                 "order": [None if not np.isfinite(a) else round(float(a), 3) for a in order]}
    realized = bool(np.all(direct | by_richardson | by_order))
    p_keys = [k for k in L if k.startswith("corrected pursuer")]
    e_keys = [k for k in L if k.endswith("corrected evader")]
    p_worst = np.max(np.stack([L[k] for k in p_keys]), axis=0)
    e_best = np.min(np.stack([L[k] for k in e_keys]), axis=0)
    p_worst_r = np.max(np.stack([_richardson(L[k], Lc[k]) for k in p_keys]), axis=0)
    e_best_r = np.min(np.stack([_richardson(L[k], Lc[k]) for k in e_keys]), axis=0)
    saddle = bool(np.all((p_worst <= Vstar + tol_cl) | (by_richardson & (p_worst_r <= Vstar + tol_cl)))
                  and np.all((e_best >= Vstar - tol_cl) | (by_richardson & (e_best_r >= Vstar - tol_cl))))
    extrap = (f"; at {int(by_richardson.sum())} of {xs.size} the finer hold's error is above the tolerance (closing "
              f"rate slim) and the loop converges at first order (error ratio at most "
              f"{np.max((err_f / err_c)[by_richardson]):.2g}), its Richardson extrapolant 2 T(dt) - T(2 dt) within {np.max(err_r[by_richardson]):.2g} of V*, and the "
              f"strongest opponents' extrapolants within the tolerance" if by_richardson.any() else "")
    if pending.any():
        extrap += (f"; at {int(pending.sum())} neither decides and finer holds (down to {third['hold']:g}) measure "
                   f"the order: {np.nanmin(order[pending]):.2g}-{np.nanmax(order[pending]):.2g} from the last three, "
                   f"the extrapolant with it within the tolerance at {int(by_order.sum())} of them"
                   if np.isfinite(order[pending]).any() else
                   f"; at {int(pending.sum())} neither decides and finer holds (down to {third['hold']:g}) show no "
                   "converging order")
    out.method("closed-loop", Status.VERIFIED if realized and saddle else Status.FAILED,
               f"from {xs.size} states at Ve_max: the corrected players realize V* to {err_c.max():.2g} (hold "
               f"{coarse_dt:g}) and {err_f.max():.2g} (hold {fine_dt:g}); against the corrected pursuer the strongest "
               f"evader found forces V* {np.max(p_worst - Vstar):+.2g} at most, and against the corrected evader the "
               f"strongest pursuer found captures at V* {np.min(e_best - Vstar):+.2g} at the earliest (tolerance "
               f"3 (1 + V*) dt = {tol_cl.max():.2g}; t_max = {t_max:.3g})" + extrap,
               samples=xs.size, tolerance={"loop": float(tol_cl.max())})

    def _f(a):
        return [None if not np.isfinite(t) else round(float(t), 4) for t in a]
    out.evidence["closed_loop"] = {"starts": [[float(a), float(b)] for a, b in starts], "V*": _f(Vstar), "t_max": t_max,
                                   "third_hold": third,
                                   "holds": {str(dt): {k: _f(a) for k, a in d.items()} for dt, d in loops.items()}}
    # --- item 4: what the paper's strategies give away against the strongest opponents found (finer hold)
    S = Synthesis.from_params(p, speed=v).value(xs, ys).V
    pp = np.max(np.stack([L["the paper's pursuer vs 24 straight lines"], L["the paper's pursuer vs the HJI evader"],
                          L["the paper's pursuer Pi_P (US band 0.05) vs the corrected evader"]]), axis=0)
    pe = np.min(np.stack([L["corrected pursuer vs the paper's evader Gamma_P"],
                          L["the HJI pursuer vs the paper's evader"]]), axis=0)
    cc = L["corrected vs corrected"]
    out.evidence["players"] = [
        {"x": float(a), "y": float(b), "V*": float(w), "paper V_s": float(sv),
         "paper's pursuer vs the strongest evader found": None if not np.isfinite(q) else float(q),
         "paper's evader vs the strongest pursuer found": None if not np.isfinite(e) else float(e),
         "corrected vs corrected": None if not np.isfinite(c) else float(c),
         "paper's pursuer gives away": None if not np.isfinite(q) else float(q - w),
         "paper's evader gives away": None if not np.isfinite(e) else float(w - e)}
        for a, b, w, sv, q, e, c in zip(xs, ys, Vstar, S, pp, pe, cc)]
    brk = {(r["x"], r["y"]): r for r in rows if r["speed"] == v}
    for row in out.evidence["players"]:
        b = brk.get((row["x"], row["y"]))
        row["lower"], row["upper"] = (b["lower"], b["upper"]) if b else (None, None)
    # Gamma_P beside the axis runs along the paper's Region III costate leaving (0, y): its angle off atan(b/y)
    ya = ys[(xs == 0.0) & (ys > y_c)]
    vx, vy = Synthesis.from_params(p, speed=v).us_costate(ya)
    off = np.degrees(np.abs(np.arctan2(vx, vy) - np.arctan(p.b / ya)))
    out.evidence["players_note"] = (
        f"sampled data at hold {fine_dt:g}; None: no capture within t_max = {t_max:.3g} (the paper's pursuer stalls); "
        "'gives away' is against the strongest opponent found, so it bounds what the strategy loses from below. The "
        "paper's evader runs radially on the axis itself (in exact play against the tracking pursuer that gives away "
        "V* - V_s: the closing rate is then Vp - Ve) but beside it along the paper's Region III costate, "
        f"{', '.join(f'{d:.2g}' for d in off)} deg off atan(b/y) at y = {', '.join(f'{q:.3g}' for q in ya)}; in sampled "
        "data the state leaves the axis after one hold, so it loses less than the loop's resolution")
    if all(r["lower"] is not None for r in out.evidence["players"]):
        from verify.paper.figures import PlayersTable, players_table_figure  # lazy: the figures load matplotlib
        out.figures.append(ctx.save_figure(
            lambda: players_table_figure(p, PlayersTable(tuple(out.evidence["players"]), t_max, fine_dt)),
            "value_solution_players",
            caption=("The players at Ve_max from seven states: the paper's value, the corrected V*, the proven "
                     "bracket, the paper's pursuer against the strongest evader found (it stalls), the paper's evader "
                     "against the strongest pursuer found, and the corrected players against each other.")))
    return out

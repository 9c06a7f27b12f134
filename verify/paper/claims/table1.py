"""Table 1 and Fig. 2(b): the pursuer's controls per region of the partition, and the synthesis (issue 3).

``table-1`` holds the geometric partition (:class:`verify.paper.game.Partition`) against numerically integrated
characteristics (state and costate) on both sides of every singular surface, with the symmetries of Eq. (1) that
carry quadrant I to the others (:func:`symmetry_facts`), and the paper's synthesis (the value ``V`` and its families,
Fig. 2(a)) against the main equation (Eq. (8)) and the costates.
"""
from __future__ import annotations

import math
import time
import warnings

import numpy as np
import sympy as sp

from derivations.model import reduced_kinematics
from derivations.symbols import u1, u2, v2, x as x_sym, y as y_sym
from verify.paper.game import (Partition, Region, SingularSurfaces,
                               Synthesis, ValueField)
from verify.paper.game.characteristics import retro_characteristic, up_costate, us_tributary_costate
from verify.paper.game.partition import Perturbation
from verify.paper.game.symmetry import MIRROR_TOL, mirror_states, mirror_violations
from verify.paper.game.synthesis import UnresolvedStateWarning
from verify.core import Context, Outcome, Status, check, key_figure
from verify.core.coverage import circle_arc, span
from verify.paper.claims._common import facts_method, is_zero
from verify.paper.claims._power import record_power, smallest_detected
from verify.paper.claims._spec import SEC4, claim
from verify.paper.certify.stall import us_band_certificate

__all__ = ["feedback_stall", "symmetry_facts"]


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
      methods=("symmetry", "synthesis", "characteristics-vs-partition", "mirror-relations"), expected=Status.VERIFIED,
      expected_reason="numerical characteristics and the synthesis of V against the partition",
      general=True, sampled=("synthesis", "characteristics-vs-partition", "mirror-relations"),
      scope={"table-1-stall": (
          "Table 1 is checked as the controls of each region's optimal play (against the characteristics and the "
          "synthesis), not as a state feedback: used as one, it stalls on the universal surface")},
      expect="symmetry=certified synthesis=verified characteristics-vs-partition=verified mirror-relations=verified",
      samples="synthesis=19678|quick=3217 characteristics-vs-partition=6547|quick=1947 mirror-relations=600",
      power={
          "characteristics-vs-partition": {
              "TS scaled radially outward": "1e-06",
              "TS scaled radially inward": "1e-06",
              "TS moved outward along the straight paths (tau_s scaled up)": "4.87e-06",
              "TS moved inward along the straight paths (tau_s scaled down)": "1.075e-06",
              "BS scaled radially outward": "1e-06",
              "BS scaled radially inward": "1e-06",
              "BS rotated inward (the usable part's bound cos S scaled up)": "0.0001334",
              "US start y_c moved up": "1e-06",
              "US start y_c moved down": "1e-06",
          },
          "synthesis": {
              "V on Region I scaled by 1 + eps": "8.66e-06",
              "V on Region I shifted by eps times its median": "1.54e-05|quick=1.334e-05",
              "V on Region II scaled by 1 + eps": "6.043e-06",
              "V on Region II shifted by eps times its median": "7.499e-06|quick=6.978e-06",
              "V on the fan at (0, y_c) scaled by 1 + eps": "4.87e-06",
              "V on the fan at (0, y_c) shifted by eps times its median": "3.652e-06|quick=3.924e-06",
              "V on Region III scaled by 1 + eps": "1e-06",
              "V on Region III shifted by eps times its median": "1e-06",
          },
      },
      tolerance={
          "synthesis": {
              "residual": "0.0001",
              "gradient": "0.0001",
              "jump_ratio": "0.25",
              "jump_floor": "1e-09",
          },
          "mirror-relations": {
              "mirror": "1.731825667e-11",
          },
      },
      coverage={
          "synthesis": {
              "x": "-3.999736815:3.999600835|quick=-3.992941484:3.997199866",
              "y": "-3.999986581:3.999635527|quick=-3.999736815:3.995082604",
              "bearing_arc": "6.27920413|quick=6.260924634",
              "far_radius": "4.021382415:490.0662285|quick=4.480746586:397.9890824",
              "far_bearing_arc": "6.158118512|quick=5.928855181",
          },
          "mirror-relations": {
              "relations": "14",
          },
      })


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
    from verify.paper.figures import partition_figure  # lazy: the figures load matplotlib
    out.figures.append(ctx.save_figure(lambda: partition_figure(ctx.params), "fig2b_partition",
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
    mirror_outcome(out, Synthesis.from_params(ctx.params), ctx.seed)
    out.evidence["feedback_stall"] = feedback_stall(p)
    n_bad = sum(v["disagree"] for v in tally.values())
    worst = max((v for v in power.values() if v is not None), default=None)
    blind = [k for k, v in power.items() if v is None]
    ok_all = n_bad == 0 and out.evidence["US_straight"]
    out.method("characteristics-vs-partition", Status.VERIFIED if ok_all else Status.REFUTED,
               f"{n_all} states on {smp['characteristics']} characteristics and the y-axis: controls (Vp, Vp) in Region I "
               f"and on the US, (Vp, -Vp) in Regions II and III; {n_bad} disagree; power: each of {len(power)} "
               "displacements of the partition's TS, BS and y_c (evidence['power']) is detected from a relative size of "
               + (f"{worst:.1e}" if worst is not None else "-") + " on"
               + (f"; not detected up to 0.1: {', '.join(blind)}" if blind else ""), samples=n_all)
    return out


#: the synthesis method's tolerances: the main-equation residual with a finite-difference gradient (relative to
#: 1 + |grad V| Vp) and that gradient against the costate (relative), and how much the jump of V across the TS (and
#: across the US) must shrink, at every point, as the offset shrinks 100-fold (1e-5 -> 1e-7; a continuous V: ~1/100, a
#: discontinuous one not at all; the largest ratio seen over open cells of the atlas's range is 0.08)
SYNTHESIS_TOL = {"residual": 1e-4, "gradient": 1e-4, "jump_ratio": 0.25, "jump_floor": 1e-9}

#: the synthesis method's families whose value its power displaces (code of :class:`~verify.paper.game.ValueField`)
_SYNTHESIS_FAMILIES = {"Region I": 1, "Region II": 3, "the fan at (0, y_c)": 4, "Region III": 5}


def _synthesis_verdict(Sy, x, y, h, F, Fs, a, b_, Vp: float, far=None) -> dict:
    """The synthesis method's figures and verdict from sampled fields: ``F`` at the states, ``Fs`` at their four
    neighbours ``+-h``, ``a``/``b_`` on the two sides of the surfaces V must be continuous across (the TS, the US), at
    the offsets 1e-5 and 1e-7 (lists of two fields, the surfaces' points concatenated). ``far`` marks the far-field
    states (boolean, the shape of ``x``): the main equation's finite-difference residual is judged there relative to
    the residual's own sensitivity to the gradient, which grows with the distance (the rotation term)."""
    same = (F.family > 0) & (F.family != 6) & np.all([G.family == F.family for G in Fs], axis=0)
    far = np.zeros(np.shape(x), bool) if far is None else far
    gx, gy = (Fs[0].V - Fs[1].V) / (2 * h), (Fs[2].V - Fs[3].V) / (2 * h)
    res_fd = np.abs(Sy.main_equation_residual(x, y, gx, gy))[same]
    # the residual is linear in the gradient, and a central difference's error is relative to |grad V| (h^2 |d3V| / |dV|):
    # it is compared relative to 1 + |grad V| Vp (steep and curved next to the capture circle's usable part). Far out
    # the residual's rotation term multiplies the gradient's error by r Vp / b (and rounding, eps V / h, grows with
    # V): there the residual is relative to 1 + |grad V| (Vp (1 + r / b) + Ve), its sensitivity to the gradient
    S = Sy.partition.surfaces
    sens = Vp + np.where(far, Vp * np.hypot(x, y) / S.b + S.rho_v * Vp, 0.0)
    res_rel = res_fd / (1 + np.hypot(F.Vx, F.Vy)[same] * sens[same])
    grad_err = (np.hypot(gx - F.Vx, gy - F.Vy) / np.hypot(F.Vx, F.Vy))[same]
    J = [np.abs(ai.V - bi.V) for ai, bi in zip(a, b_)]
    t = SYNTHESIS_TOL
    with np.errstate(invalid="ignore"):
        shrinks = bool(np.all(J[1] <= t["jump_ratio"] * J[0] + t["jump_floor"]))   # a nan (unresolved) does not shrink
    ok = bool(np.all(F.family != -1) and res_rel.max() < t["residual"] and grad_err.max() < t["gradient"] and shrinks)
    return {"same": same, "res_fd": res_fd, "res_rel": res_rel, "grad_err": grad_err, "gx": gx, "gy": gy,
            "jumps": [float(np.max(j)) for j in J], "jump_ratio_max": float(np.nanmax(J[1] / np.maximum(J[0], 1e-300))),
            "shrinks": shrinks, "ok": ok, "tolerance": dict(t)}


def _displaced_field(G, code: int, scale: float = 1.0, shift: float = 0.0):
    """The field ``G`` with ``V`` replaced by ``scale V + shift`` on the family ``code`` (its costate unchanged)."""
    m = G.family == code
    return ValueField(np.where(m, scale * G.V + shift, G.V), G.Vx, G.Vy, G.family)


def _synthesis_power(Sy, x, y, h, F, Fs, a, b_, Vp: float, far=None) -> dict:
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
                return not _synthesis_verdict(Sy, x, y, h, Gs[0], Gs[1:5], Gs[5:7], Gs[7:9], Vp, far)["ok"]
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


def mirror_outcome(out: Outcome, Sy: Synthesis, seed: int) -> dict:
    """``mirror-relations``: the synthesis' ``V``, ``grad V`` and evader heading, and the partition's wheels ``u1, u2``,
    at :func:`mirror_states` and their images under ``x -> -x`` and ``y -> -y``, against the relations of Eq. (1)
    (:mod:`verify.paper.game.symmetry`): ``V`` even in both; ``V_x`` odd in ``x``, even in ``y``; ``V_y`` the converse;
    ``u1 <-> u2`` under ``x -> -x``, ``u -> -u`` under ``y -> -y``; ``sin v2`` odd in ``x``, ``cos v2`` odd in ``y``."""
    x, y = mirror_states(Sy.partition.surfaces.l, seed)

    def evaluate(x, y):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UnresolvedStateWarning)   # unresolved: nan on both sides, left out
            F = Sy.value(x, y)
        s, c = F.evader_direction
        C = Sy.partition.classify(x, y, margins=False)
        return {"V": F.V, "Vx": F.Vx, "Vy": F.Vy, "sin_v2": s, "cos_v2": c, "u1": C.u1, "u2": C.u2}

    res = mirror_violations(evaluate, x, y)
    # relative to 1 + |Q|: the relation's scale at the worst state
    here = evaluate(x, y)
    scale = 1.0 + max(float(np.nanmax(np.abs(np.where(np.isfinite(v), v, np.nan)))) for v in here.values())
    tol = MIRROR_TOL * scale   # the one tolerance: compared with, reported and pinned
    bad = {f"{m}: {rel}": r for m, rels in res.items() for rel, r in rels.items() if not r["max"] <= tol}
    worst_v = max(r["max"] for rels in res.values() for r in rels.values())
    n = 2 * x.size
    out.evidence["mirror_relations"] = {"states": int(x.size), "tolerance": tol, "relations": res,
                                        "violated": sorted(bad)}
    out.method("mirror-relations", Status.VERIFIED if not bad else Status.REFUTED,
               f"{x.size} states (a third within 0.05 l of each axis) and their images under x -> -x and y -> -y: V "
               "even; V_x odd in x, V_y odd in y; the partition's wheels swap (u1 <-> u2) under x -> -x and change sign "
               "under y -> -y; the evader's sin v2 odd in x, cos v2 odd in y (Eq. (1)); largest violation "
               f"{worst_v:.2g} (tolerance {tol:.1e}: exact folding)"
               + (f"; violated: {', '.join(sorted(bad))}" if bad else ""), samples=n,
               tolerance={"mirror": tol},   # the relations that compared at least one state
               coverage={"relations": sum(r["n"] > 0 for rels in res.values() for r in rels.values())})
    return res


def synthesis_outcome(out: Outcome, ctx: Context) -> None:
    """The value function of the synthesis: the main equation with finite-difference gradients, continuity across the TS."""
    from verify.paper.figures import regions_figure, value_function_figure  # lazy: the figures load matplotlib
    Sy = Synthesis.from_params(ctx.params)
    S = Sy.partition.surfaces
    Vp = ctx.params.Vp_max
    rng = np.random.default_rng(ctx.seed + 2)
    n_box, n_far = ctx.samples(20000, 3000), ctx.samples(400, 100)
    xb, yb = rng.uniform(-4, 4, (2, n_box)) * S.l
    # and the far field, log-uniform in radius out to 500 l: Region III beyond its table, whose characteristics
    # are inverted from the rotation's own start (Synthesis._invert_far), is on the synthesis's domain too
    r_far, th_far = np.exp(rng.uniform(np.log(4.0), np.log(500.0), n_far)) * S.l, rng.uniform(-np.pi, np.pi, n_far)
    x, y = np.concatenate([xb, r_far * np.sin(th_far)]), np.concatenate([yb, r_far * np.cos(th_far)])
    n = n_box + n_far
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
    far = np.arange(n) >= n_box
    v = _synthesis_verdict(Sy, x, y, h, F, Fs, a, b_, Vp, far)
    same, res_fd, res_rel, grad_err, jumps = v["same"], v["res_fd"], v["res_rel"], v["grad_err"], v["jumps"]
    res_cost = np.abs(Sy.main_equation_residual(x, y, F.Vx, F.Vy))[same]
    counts = {name: int((F.family == code).sum()) for name, code in
              [("captured", 0), ("I", 1), ("US", 2), ("II", 3), ("fan", 4), ("III", 5), ("DS", 6), ("unresolved", -1)]}
    out.evidence["synthesis"] = {
        "samples": n, "box_samples": n_box, "far_field_samples": n_far, "far_field_radii": [4.0 * S.l, 500.0 * S.l],
        "families": counts, "compared_off_the_surfaces": int(same.sum()),
        "main_equation_residual_with_finite_difference_gradient_max": float(res_fd.max()),
        "main_equation_residual_with_finite_difference_gradient_relative_to_1_plus_grad_V_Vp_max": float(res_rel.max()),
        "far_field_residual": "relative to 1 + |grad V| (Vp (1 + r / b) + Ve) there (the finite difference's "
                              "error is amplified by the residual's rotation term), in the relative figure above",
        "main_equation_residual_with_costate_max": float(res_cost.max()),
        "finite_difference_vs_costate_gradient_relative_max": float(grad_err.max()),
        "jump_across_TS_and_US_at_relative_offsets_1e-5_1e-7": jumps, "jump_ratio_1e-7_over_1e-5_max_over_points":
            v["jump_ratio_max"], "jump_points": {"TS": int(ss.size), "US": int(yu.size)},
        "tolerances": dict(SYNTHESIS_TOL), "finite_difference_step": h}
    t0 = time.perf_counter()
    power = _synthesis_power(Sy, x, y, h, F, Fs, a, b_, Vp, far)
    record_power(out, "synthesis", {
        **power, "samples": n, "TS_and_US_points": int(ss.size + yu.size), "seconds": round(time.perf_counter() - t0, 3),
        "meaning": ("the smallest relative displacement of V on one family (its costate unchanged) for which the method's "
                    "verdict fails on the same samples; the partition's boundaries are characteristics-vs-partition's "
                    "object (the value beyond a displaced boundary is a smooth solution of the main equation too)")})
    worst = max((e for e in power.values() if e is not None), default=None)
    ok = v["ok"]
    out.method("synthesis", Status.VERIFIED if ok else Status.FAILED,
               f"V from the characteristics on {n_box} states of [-4l, 4l]^2 and {n_far} of the far field (radius 4l to "
               f"500l, log-uniform): main-equation residual with finite-difference "
               f"grad V <= {res_fd.max():.1e} ({res_rel.max():.1e} relative to 1 + |grad V| Vp, to "
               "1 + |grad V| (Vp (1 + r/b) + Ve) in the far field, at most 1e-4); finite-difference vs costate gradient <= "
               f"{grad_err.max():.1e}; "
               f"jump across the TS and the US {jumps[0]:.1e} -> {jumps[1]:.1e} as the offset shrinks 1e-5 -> 1e-7 (at "
               f"every one of {ss.size} TS and {yu.size} US points by at least 4x: {v['shrinks']}); "
               f"{counts['unresolved']} unresolved; power: V scaled or shifted on Region I, II or III by "
               + (f"{worst:.1e}" if worst is not None else "-") + " (relative) or more is detected"
               + ("" if all(e is not None for e in power.values()) else
                  f", not up to 0.1: {', '.join(k for k, e in power.items() if e is None)}"),
               samples=int(same.sum()) + int(np.size(a[0].V)),   # the main equation's states and the jump points
               tolerance=v["tolerance"],
               coverage={"x": span(xb / S.l), "y": span(yb / S.l), "bearing_arc": circle_arc(np.arctan2(xb, yb)),
                         "far_radius": span(r_far / S.l), "far_bearing_arc": circle_arc(th_far)})
    out.figures.append(ctx.save_figure(lambda: regions_figure(ctx.params), "fig2a_regions",
                                            caption="Fig. 2(a) reproduced: Regions I, II and III of quadrant I (and the fan of paths at (0, y_c)) from the synthesis, with the singular surfaces."))
    out.figures.append(ctx.save_figure(lambda: value_function_figure(ctx.params), "value_function",
                                            caption="The synthesised capture time V (contours) and the evader's optimal heading of Eq. (8) (arrows) over the whole plane."))


def feedback_stall(p) -> dict:
    """The stall that table-1's scope names (finding ``table-1-stall``), measured at ``p``: the band of Region III
    around the US beyond ``y_c`` (Lemma 5) where Table 1's law, used as a state feedback, rotates in place (``nu = 0``)
    toward the axis from both sides and holds the bearing there (:func:`~verify.paper.certify.stall.us_band_certificate`,
    steps 1-2, proven in Arb): the pursuer does not translate, so an evader running away is never captured.

    Evidence, not a method: Table 1 is checked as each region's optimal controls, which the band agrees with (Region
    III rotates); the band refutes only the law's use as a feedback (``image-robustness``'s ``stall-witness``).

    Returns
    -------
    dict
        The certificate's ``proven``, ``reason``, ``phi0``/``phi0_deg`` (the band's half-width), ``R1``/``R1_float``
        (the radius from which it holds), ``y_c``, ``rotation_dominates`` (``Vp/b > Ve/R1``, exact) and the
        branch-and-bound's ``radius_bound``, without its certificate record (that is the witness method's).
    """
    band = us_band_certificate(p)
    band.pop("record", None)
    return band


# ----- key figures for the claim atlas (verify.paper.atlas) ---------------------------------------------------------------
@key_figure("table-1", "stall band phi0", "deg")
def _stall_band(evidence, params):
    """The half-width of the certified band around the US (:func:`feedback_stall`) in which Table 1's law as a feedback
    stalls, for ``r >= R1`` (just above ``y_c``): a lower bound (the certificate's TS arc is its first eighth past
    ``s_c``; the stall may reach wider angles), ``None`` where the band is not proven."""
    band = evidence.get("feedback_stall") or {}
    return band.get("phi0_deg") if band.get("proven") else None

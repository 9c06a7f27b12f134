"""Beyond the paper: the game's true value (issue 10): ``value-hji`` and ``value-bounds``.

``value-hji`` holds the paper's synthesis (:class:`~verify.paper.game.Synthesis`) against the level-set
solution of the HJI equation (:mod:`verify.paper.game.hji`), which shares nothing with it but Eq. (1).
A family of the synthesis *agrees* where the extrapolated gap lies inside the HJI error bar, and
*disagrees* only beyond three error bars, at states where the three grids converge monotonically
(the asymptotic range); everything in between is undecided and counted as such.
"""
from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

from verify.paper.game import PartitionStrategy, PursuitStrategy, SingularSurfaces, Synthesis
from verify.paper.game import hji
from verify.paper.game.hji import paper_cases
from verify.paper.game.bending import certificate_decrease_samples
from verify.paper.game.corrected import CorrectedSynthesis
from verify.paper.certify.evader import (certificate_record_of, certify_evader, design_evader_certificate,
                                         evader_lower_bound)
from verify.paper.certify.tracking import axis_upper_bound_ball, certified_bracket, rotation_bound_ball
from verify.paper.certify.viscosity import closed_form_figures, supersolution_violation
from verify.paper.game.hji import _switching_functions
from verify.paper.game.symmetry import difference, mirror_violations
from verify.core.coverage import value_set
from verify.paper.game.bounds import (axis_structure, bounds_states, lattice_step, refine_upper, search_coverage,
                                      value_bracket)
from verify.paper.game.reference import FAMILY_NAMES, RESOLUTION, compare_families, control_structure, hji_states
from verify.paper.game.play import play_sampled, rotation_limited_hold, straight_evader
from verify.paper.game.tracking import (TrackingPursuer, axis_upper_bound, rotate_to_ts_upper_bound,
                                        rotation_upper_bound)
from verify.paper.ocp import best_straight_line
from verify.paper.params import GameParameters
from verify.prover.arb import NegativeControlError
from verify.prover.record import add_certificate
from verify.core import Context, Outcome, Status, check, key_figure
from verify.paper.claims._common import variant_parameters
from verify.paper.claims._spec import BEYOND, CORRECTED, claim

__all__ = ["filippov_stall", "line_candidate", "pursuit_law_control"]


def _study(p: GameParameters, speed: float, fields, step: float):
    """States, synthesis and extrapolation for one parameter set and speed on its three ``fields``."""
    x, y = hji_states(p, speed, step)
    F = Synthesis.from_params(p, speed=speed).value(x, y)
    E = hji.extrapolate(fields, x, y)
    fams = compare_families(E, F.V, F.family, x, y)
    for fam in fams.values():
        for row, f in zip(fam["per_grid"], fields):
            row["h"] = f.spec.h
    grids = [{"h": f.spec.h, "shape": list(f.spec.shape), "seconds": round(f.seconds, 2), "horizon": f.spec.horizon,
              "domain": [f.spec.x_max, f.spec.y_max]} for f in fields]
    unreached = int((~E.reached).sum())
    return fields, (x, y), F, E, fams, grids, unreached


claim("value-hji", "The synthesis against an independent HJI solution", "Sec. 4 (Eq. (1), (8)), beyond the paper",
      "The value built by the paper's synthesis equals the viscosity solution of the Hamilton-Jacobi-Isaacs equation "
      "of Eq. (1) (minimum capture time), family by family, at both speeds.",
      BEYOND, depends=("table-1", "universal-surface"), requires_capture=True,
      methods=("hji-convergence", "two-schemes", "synthesis-vs-hji", "optimal-play", "mirror-relations",
               "isaacs-on-the-axis"),
      expected=Status.REFUTED,
      expected_reason=("refuted through universal-surface's exact argument, re-run here at both speeds: on the y-axis "
                       "beyond y_c the synthesis fails the viscosity supersolution test of Isaacs' equation (certified "
                       "in Arb), so it is not the viscosity solution there (finding synthesis-off-axis); the HJI "
                       "comparison refutes it too, at every depth: it is expected to agree in Regions I and II and to "
                       "lie above the synthesis on the US and in Region III by many error bars at Ve_max at the "
                       "default grids (Godunov's flux in x resolves the value's corner on the axis, which the "
                       "library's Lax-Friedrichs step smears), and the library's own step to extrapolate to the same "
                       "value within its much wider error bars (two-schemes). The evader's "
                       "optimal heading from the US is expected oblique (HJI and the best straight line), so the "
                       "value has a corner on the axis"),
      general=True, cost=75, sampled=("hji-convergence", "two-schemes", "synthesis-vs-hji", "optimal-play",
                                      "mirror-relations"),
      expect="hji-convergence=verified two-schemes=verified synthesis-vs-hji=refuted optimal-play=verified "
             "mirror-relations=verified isaacs-on-the-axis=refuted",
      samples="hji-convergence=718|quick=193 two-schemes=71|quick=26 synthesis-vs-hji=613|quick=123 optimal-play=4 mirror-relations=792|quick=516",
      tolerance={
          "mirror-relations": {
              "quarter": "6.377861065e-11|quick=3.394030917e-11",
              "V": "6.246484875e-09|quick=6.217683748e-09",
              "Vx": "6.246484875e-08|quick=3.108841874e-08",
              "Vy": "6.246484875e-08|quick=3.108841874e-08",
              "u1": "0",
              "u2": "0",
              "sin_v2": "1.470516399e-06|quick=7.336706156e-07",
              "cos_v2": "1.470516399e-06|quick=7.336706156e-07",
          },
      },
      coverage={
          "mirror-relations": {
              "quarter relations": "14",
              "whole-plane relations": "14",
              "across-the-axes quantities": "5",
          },
      })


@check("value-hji")
def value_hji(ctx: Context) -> Outcome:
    """The synthesis's V against the HJI capture time, per family, with observed orders and extrapolated gaps."""
    from verify.paper.figures import HjiFields, hji_gap_figure, hji_controls_figure  # lazy: the figures load matplotlib
    out = Outcome()
    p = ctx.params
    depth = ctx.depth
    step = lattice_step(ctx.depth)
    # Ve_max at the run's depth, Ve one level coarser (hji.reference_depth); the other parameter sets of partition-ocp
    # one level coarser too (the budget of issue 10)
    cases = paper_cases(p, depth)
    if ctx.pick(True, quick=False) and ctx.variants:
        cases += [(q, q.Ve_max, hji.COARSER[depth]) for q in variant_parameters(p)[1:]]
    specs = [hji.grid_sequence(q, speed, dep) for q, speed, dep in cases]
    mirror_spec = specs[0][0].full_plane()
    # the library's own Lax-Friedrichs step, one grid level coarser, at the paper's parameters and Ve_max (two-schemes)
    lf_specs = hji.grid_sequence(p, p.Ve_max, hji.COARSER[depth], scheme="lax-friedrichs")
    # the domain's margin: the coarsest grid of each of the paper's two cases again, its far edges one l further out
    wide_specs = [specs[k][0].widened(p.l) for k in range(2)]
    solved = hji.solve_fields([s for seq in specs for s in seq] + [mirror_spec] + lf_specs + wide_specs)  # one JAX start
    wide_fields, lf_fields, solved = solved[-2:], solved[-5:-2], solved[:-5]
    studies, rows, all_verdicts = {}, [], {}
    region_i_ok, region_i_bars, region_i_n = [], [], []
    paper_fast, paper_studies, margin_rows = None, [], []
    for k, (q, speed, dep) in enumerate(cases):
        fields, (x, y), F, E, fams, grids, unreached = _study(q, speed, solved[3 * k:3 * k + 3], step)
        if k == 0:   # the paper's parameters at Ve_max: the lattice the structure below is read on
            paper_fast = (fields, x, y, F, E)
        label = f"set{k}: b/l={q.rho_d:.3g}, V={speed:.3g}" + (" (paper)" if q is p else "")
        studies[label] = {"parameters": {"l": q.l, "b": q.b, "Vp_max": q.Vp_max, "speed": speed}, "depth": dep,
                          "grids": grids, "states": int(x.size), "unreached_within_horizon": unreached, "families": fams}
        for name, fam in fams.items():
            all_verdicts[f"{label} / {name}"] = fam["verdict"]
            rows.append((label, name, fam))
        if "I" in fams:  # honest error bars: Region I's closed form inside them (their width is reported, not judged)
            region_i_ok.append(fams["I"]["disagree"] == 0 and fams["I"]["agree"] >= 2 * fams["I"]["n"] / 3)
            region_i_bars.append(fams["I"]["median_error"])
            region_i_n.append(fams["I"]["n"])
        if q is p:
            paper_studies.append(HjiFields(speed, tuple(fields)))
        if k < 2:   # the domain's margin (one more l at the far edges) at the study's states, on the coarsest grid
            wide = wide_fields[k].value(x, y)
            both = np.isfinite(wide) & np.isfinite(E.values[0])
            _, err_k, _ = hji.group_extrapolation(E, F.family)
            margin_rows.append({"speed": speed, "h": fields[0].spec.h, "states": int(both.sum()),
                                "max_abs_change": float(np.max(np.abs(wide[both] - E.values[0][both]))) if both.any()
                                else float("nan"),
                                "median_error_bar": float(np.nanmedian(err_k[E.reached]))})
    if paper_studies:   # both speeds in one figure, then the controls at Ve_max
        out.figures.append(ctx.save_figure(hji_gap_figure(p, paper_studies), "hji_gap",
            caption="The extrapolated HJI capture time minus the synthesis's V at both evader speeds, with the contours where the gap is one and three HJI error bars, over the partition."))
        out.figures.append(ctx.save_figure(hji_controls_figure(p, paper_studies[0]), "hji_controls",
            caption="The pursuer's controls read from the HJI gradient (finest grid) over the partition of Table 1."))
    # the mirror boundary conditions against the whole plane, on the coarsest grid of the paper's case, at the nodes
    # reached before the tube first touches an outer edge of either domain: from then on the edges' extrapolation
    # feeds in and the two solves differ by their far boundaries, not by the mirror (a slow evader's long horizon)
    quarter, full = solved[0], solved[-1]
    xs, ys = np.meshgrid(quarter.x, quarter.y, indexing="ij")
    a, c = quarter.value(xs, ys), full.value(xs, ys)
    t_edge = min(quarter.far_edge_first_reach(), full.far_edge_first_reach())
    both = np.isfinite(a) & np.isfinite(c) & (np.maximum(a, c) < t_edge)
    mirror_diff = float(np.max(np.abs(a[both] - c[both]))) if both.any() else float("nan")
    out.evidence.update({
        "cases": studies, "verdicts": all_verdicts,
        "mirror_check": {"h": quarter.spec.h, "nodes": int(both.sum()), "max_abs_difference": mirror_diff,
                         "outer_edge_first_reached_at": t_edge if math.isfinite(t_edge) else None,
                         "seconds_quarter": round(quarter.seconds, 2), "seconds_full": round(full.seconds, 2)},
        "method": ("hj_reachability 0.7's grid, boundary conditions and WENO5 one-sided derivatives; Godunov's "
                   "numerical Hamiltonian in x (the exact extremum of H over the interval of the two one-sided "
                   "x-derivatives: the viscosity condition at the value's kink on the y-axis) with Lax-Friedrichs "
                   "dissipation in y, TVD-RK3, CFL 0.75, float64 (verify.paper.game._hji_worker); the minimum "
                   "capture time is the first time the backward reachable tube of the capture disc covers a state "
                   "(linear interpolation between snapshots one grid spacing apart in time); the quarter plane with "
                   "mirror boundaries; three grids halving h; per state the observed order p = log2(d1/d2) and the "
                   "Richardson value with the grid convergence index 1.25 max(|d2|, |d1|/2^p)/(2^p - 1) as its error, "
                   "p capped at 1 (outside the asymptotic range: the finest value with 3 max|d|); two-schemes "
                   "compares the limit with the library's own Lax-Friedrichs step"),
        "gap_sign": "gap = HJI - synthesis: positive means the synthesis is below the value (the evader can force more)",
    })
    # float64 rounding over the horizon (measured: 1e-14 at the paper's parameters; float32 needed 1e-4)
    tol_mirror = 1e-9 * float(np.nanmax(a[both])) if both.any() else 0.0
    # the domain is wide enough if one more l at its far edges moves no compared state by a tenth of the median bar
    margin_ok = all(r["states"] > 0 and r["max_abs_change"] <= 0.1 * r["median_error_bar"] for r in margin_rows)
    out.evidence["domain_margin"] = margin_rows
    conv_ok = all(region_i_ok) and bool(region_i_ok) and mirror_diff <= tol_mirror and margin_ok
    out.method("hji-convergence", Status.VERIFIED if conv_ok else Status.FAILED,
               f"the solver reproduces Region I's closed-form time within its own error bars in "
               f"{sum(region_i_ok)}/{len(region_i_ok)} cases (median bars {', '.join(f'{e:.2g}' for e in region_i_bars)}); "
               f"quarter plane vs whole plane: max |dT| = {mirror_diff:.2e} "
               f"(tolerance {tol_mirror:.1e}, rounding over the horizon) on {int(both.sum())} nodes"
               + (f" reached before the tube touches an outer edge (t = {t_edge:.3g}; later the far boundaries differ)"
                  if math.isfinite(t_edge) else "")
               + "; the domain's margin: one more l at the far edges moves the compared states by at most "
               + ", ".join(f"{r['max_abs_change']:.1e} (V = {r['speed']:g}, h = {r['h']:g}, median bar "
                           f"{r['median_error_bar']:.1e})" for r in margin_rows)
               + " (allowed: a tenth of the median bar)",
               samples=sum(region_i_n) + int(both.sum()))   # Region I's states in every case and the mirror's nodes
    two_schemes_method(out, *paper_fast, lf_fields)
    _structure_method(out, p, *paper_fast)
    mirror_method(out, p, solved[2], quarter, full, t_edge, tol_mirror, ctx.seed)
    bad = sorted(k for k, v in all_verdicts.items() if v == "disagrees")
    open_ = sorted(k for k, v in all_verdicts.items() if v == "undecided")
    good = sorted(k for k, v in all_verdicts.items() if v == "agrees")
    summary = "; ".join(f"{lab.split(':')[0]} {name}: {fam['extrapolated_median_gap']:+.3g} (median, error "
                        f"{fam['median_error']:.2g}, {fam['disagree']}/{fam['n']} beyond 3 error bars)"
                        for lab, name, fam in rows if fam["verdict"] == "disagrees")
    if bad:
        st = Status.REFUTED
        detail = (f"the synthesis is not the value: {len(bad)} family/case pairs disagree beyond 3 HJI error bars "
                  f"({summary}); agree: {', '.join(good) or 'none'}; undecided: {', '.join(open_) or 'none'}")
    elif open_:
        st, detail = Status.FAILED, (f"undecided (gaps between 1 and 3 error bars, or error bars wider than "
                                     f"{RESOLUTION:.0%} of V): {', '.join(open_)}; agree: {', '.join(good)}")
    else:
        st, detail = Status.VERIFIED, (f"every family agrees with the HJI value within its error bar, resolved to "
                                       f"{RESOLUTION:.0%}: {', '.join(good)}")
    out.method("synthesis-vs-hji", st, detail, samples=sum(fam["n"] for _, _, fam in rows))
    axis = isaacs_on_the_axis(out, p, ctx)
    if st is Status.REFUTED or axis is Status.REFUTED:
        not_the_value_erratum(out, "; ".join(m.detail for m in out.methods
                                             if m.name in ("isaacs-on-the-axis", "synthesis-vs-hji")
                                             and m.status is Status.REFUTED))
    return out


def two_schemes_method(out: Outcome, fields, x, y, F, E: hji.Extrapolated, lf_fields) -> dict:
    """Method ``two-schemes``: the reference solve (Godunov's flux in ``x``, :mod:`verify.paper.game._hji_worker`)
    against ``hj_reachability``'s own Lax-Friedrichs step on grids one level coarser, at the paper's parameters and
    ``Ve_max``, on value-hji's lattice ``x, y`` (synthesis ``F``, reference extrapolation ``E``). Two monotone,
    consistent schemes converge to the one viscosity solution, so their extrapolated values must agree within three
    of their combined error bars (both with the synthesis's family orders, :func:`~verify.paper.game.hji.
    group_extrapolation`) wherever both grid sequences converge monotonically; a state beyond fails the method (the
    reference flux is then not trusted). The evidence gives both schemes' median error bars per family: what the
    flux paid."""
    Elf = hji.extrapolate(lf_fields, x, y)
    v_g, e_g, _ = hji.group_extrapolation(E, F.family)
    v_l, e_l, _ = hji.group_extrapolation(Elf, F.family)
    m = E.reached & Elf.reached & E.monotone & Elf.monotone
    z = np.abs(v_g - v_l) / (e_g + e_l)
    beyond = m & (z > 3)
    per = {}
    for code in sorted(set(int(c) for c in F.family[m])):
        k = m & (F.family == code)
        if code > 0 and k.any():
            per[FAMILY_NAMES[code]] = {"n": int(k.sum()), "median_error_godunov": float(np.median(e_g[k])),
                                       "median_error_lax_friedrichs": float(np.median(e_l[k])),
                                       "median_difference": float(np.median(v_g[k] - v_l[k])),
                                       "worst_combined_bars": float(z[k].max())}
    info = {"lax_friedrichs_grids": [f.spec.h for f in lf_fields], "godunov_grids": [f.spec.h for f in fields],
            "states": int(m.sum()), "beyond_three_combined_bars": int(beyond.sum()), "families": per,
            "seconds": {"godunov": round(sum(f.seconds for f in fields), 2),
                        "lax_friedrichs": round(sum(f.seconds for f in lf_fields), 2)}}
    out.evidence["two_schemes"] = info
    bars = "; ".join(f"{n}: {r['median_error_godunov']:.2g} against {r['median_error_lax_friedrichs']:.2g}"
                     for n, r in per.items())
    if not m.any():
        st, detail = Status.FAILED, "undecided: no state where both grid sequences converge monotonically"
    elif beyond.any():
        i = int(np.flatnonzero(beyond)[np.argmax(z[beyond])])
        st = Status.FAILED
        detail = (f"the reference flux and the library's Lax-Friedrichs step disagree beyond three combined error bars "
                  f"at {int(beyond.sum())} of {int(m.sum())} states (worst ({x[i]:.3g}, {y[i]:.3g}): "
                  f"{v_g[i]:.5g} +- {e_g[i]:.2g} against {v_l[i]:.5g} +- {e_l[i]:.2g})")
    else:
        st = Status.VERIFIED
        detail = (f"Godunov's flux in x (h = {', '.join(f'{f.spec.h:g}' for f in fields)}) and the library's "
                  f"Lax-Friedrichs step (h = {', '.join(f'{f.spec.h:g}' for f in lf_fields)}) extrapolate to one value "
                  f"within three combined error bars at all {int(m.sum())} states where both converge monotonically "
                  f"(worst {float(z[m].max()):.2f} bars); median error bars, Godunov against Lax-Friedrichs: {bars}")
    out.method("two-schemes", st, detail, samples=int(m.sum()))
    return info


def isaacs_on_the_axis(out: Outcome, p: GameParameters, ctx: Context) -> Status:
    """Method ``isaacs-on-the-axis``: the claim decided through its dependency ``universal-surface`` (issue 28, item
    2). Its exact argument (:func:`verify.paper.certify.viscosity.supersolution_violation`: on the y-axis beyond
    ``y_c`` the synthesis's V fails the viscosity supersolution test of Isaacs' equation, proven in Arb), re-run at
    both speeds of the claim: where it is proven the synthesis is not the viscosity solution, whatever the HJI's
    error bars; where it is not, the method is undecided."""
    from derivations.viscosity import axis_viscosity, check_holds   # the derivation is loaded once per process
    A = axis_viscosity()
    broken = [k for k, v in A.checks.items() if not check_holds(k, v)]   # the argument itself, as universal-surface
    top = ctx.pick(20, quick=10)
    rows, proven = [], []
    for speed in (p.Ve_max, p.Ve):
        iv = supersolution_violation(p, y_over_y_c=(1, top), max_boxes=ctx.samples(20_000, 5_000, 100_000),
                                     speed=speed)
        proven.append(bool(iv["proven"]))
        add_certificate(out.evidence, {**iv["record"], "method": "isaacs-on-the-axis"})
        rows.append({"speed": speed, "proven": bool(iv["proven"]), "margin": iv["margin"],
                     "y_over_y_c": [1, top], "boxes": iv["boxes"]})
    out.evidence["isaacs_on_the_axis"] = rows
    what = ", ".join(f"V = {r['speed']:g}: " + (f"proven, H(p*) >= {r['margin']:.3g}" if r["proven"] else "not proven")
                     for r in rows)
    if broken:
        st = Status.FAILED
        detail = f"undecided: the derivation's identities {', '.join(broken)} do not hold ({what})"
    elif all(proven):
        st = Status.REFUTED
        detail = (f"the synthesis is not the viscosity solution on the y-axis beyond y_c at either speed: it fails "
                  f"the supersolution test of Isaacs' equation there (universal-surface's exact argument, re-run in "
                  f"Arb on y in [1, {top}] y_c: {what})")
    else:
        st = Status.FAILED
        detail = f"undecided: universal-surface's exact argument is not proven at every speed ({what})"
    out.method("isaacs-on-the-axis", st, detail)
    return st


def not_the_value_erratum(out: Outcome, detail: str) -> None:
    """The erratum a refuted ``value-hji`` carries (the erratum rule: a refuted claim carries one of kind false): the
    synthesis of [29], which Sec. 4 presents as the value and Proposition 1 and Sec. 5 use as such, is not the value
    on the y-axis beyond ``y_c`` (the exact argument) nor where the HJI solution lies above it beyond three error bars
    (finding synthesis-off-axis)."""
    out.erratum(kind="false", location="Sec. 4 (the synthesis of [29]); its uses: Proposition 1, Sec. 5",
                printed="the synthesis's V is the game's value (the minimum capture time of Eq. (1) with Eq. (8))",
                derived="not on the y-axis beyond y_c, where it fails Isaacs' equation in the viscosity sense, nor where "
                        "the HJI viscosity solution lies above it beyond three error bars",
                detail=detail)


#: the mirror method's states: this many in the quarter field's state box (a third within two grid spacings of the
#: y-axis, where the central differences straddle it, a third of the x-axis), and at most this many of the whole-plane
#: field's nodes (seeded subset)
MIRROR_STATES = 150

#: tolerance of the relations read through the quarter-plane field, relative to ``1 + |Q|``: it folds the state to
#: ``(|x|, |y|)`` and restores the signs, which is exact in floating point
MIRROR_EXACT = 1e-12


def _grad_floor(p: GameParameters, speed: float, x, y) -> np.ndarray:
    """Half the least ``|grad T|`` the HJI equation allows at ``(x, y)``: ``min_u max_w grad T . f = -1`` with
    ``|f| <= Vp (1 + r / b) + V`` gives ``|grad T| >= 1 / (Vp (1 + r / b) + V)``; a smaller finite-difference gradient
    (a kink's symmetric difference) has no heading to compare."""
    return 0.5 / (p.Vp_max * (1 + np.hypot(x, y) / p.b) + speed)


def _field_quantities(f: hji.CaptureTimeField, grad_tol: float = 0.0, p: GameParameters | None = None):
    """``evaluate`` of :func:`~verify.paper.game.symmetry.mirror_violations` for a field: ``V``, ``grad V``, the
    pursuer's wheels and the evader's heading; the wheels are ``nan`` (left out) where a switching function's sign is
    not decided within ``grad_tol`` on each gradient component (the four corners of the box: ``sigma`` is linear), the
    heading where ``|grad T|`` is below :func:`_grad_floor` (with ``p``)."""

    def evaluate(x, y):
        V = f.value(x, y)
        gx, gy = f.gradient(x, y)
        u1, u2 = f.pursuer_controls(x, y)
        s, c = f.evader_direction(x, y)
        if grad_tol > 0:
            s1f, s2f = _switching_functions()
            for u, sf in ((u1, s1f), (u2, s2f)):
                signs = [np.sign(sf(x, y, gx + a * grad_tol, gy + d * grad_tol, f.spec.b)) for a in (-1, 1) for d in (-1, 1)]
                u[~np.all([sg == signs[0] for sg in signs], axis=0)] = np.nan
        if p is not None:
            low = ~(np.hypot(gx, gy) >= _grad_floor(p, f.spec.speed, x, y))
            s, c = np.where(low, np.nan, s), np.where(low, np.nan, c)
        return {"V": V, "Vx": gx, "Vy": gy, "u1": u1, "u2": u2, "sin_v2": s, "cos_v2": c}
    return evaluate


def mirror_method(out: Outcome, p: GameParameters, fine: hji.CaptureTimeField, quarter: hji.CaptureTimeField,
                  full: hji.CaptureTimeField, t_edge: float, tol_value: float, seed: int) -> dict:
    """``mirror-relations``: the HJI value, its gradient, the pursuer's wheels and the evader's heading against the
    mirror relations of Eq. (1) (:mod:`verify.paper.game.symmetry`), three ways:

    * ``quarter``: the finest quarter-plane field ``fine`` read at seeded states and their images (exact: the field
      folds the state and restores the signs, tolerance :data:`MIRROR_EXACT`);
    * ``whole plane``: the whole-plane solve ``full`` (no mirror built in) at its interior nodes (three nodes, the WENO5
      stencil's half-width, from every edge) reached before the tube touches an outer edge: the discrete scheme on a
      grid symmetric about both axes is symmetric up to its rounding, which ``hji-convergence`` bounds by
      ``tol_value`` on ``T``; a central difference of two values each within ``tol_value`` is within
      ``tol_value / h`` (the gradient's tolerance); the heading's within ``tol_value / (h |grad T|)``; a wheel is
      compared where its switching function's sign is decided within the gradient's tolerance;
    * ``across the axes``: the coarsest quarter-plane field ``quarter`` (its central differences straddle the axes
      through the mirrored ghost nodes) against the whole-plane solve on the same grid, at the whole plane's nodes
      within two spacings of an axis, tolerances as for the whole plane.
    """
    rng = np.random.default_rng(seed + 27)
    _, _, xs_, ys_, _ = hji.reference_domain(p, fine.spec.speed)
    n, k, h = MIRROR_STATES, MIRROR_STATES // 3, fine.spec.h
    x = np.concatenate([rng.uniform(0, xs_, n - 2 * k), rng.uniform(0, 2 * h, k), rng.uniform(0, xs_, k)])
    y = np.concatenate([rng.uniform(0, ys_, n - 2 * k), rng.uniform(0, ys_, k), rng.uniform(0, 2 * h, k)])
    keep = np.isfinite(fine.value(x, y))
    x, y = x[keep], y[keep]
    res_q = mirror_violations(_field_quantities(fine), x, y)
    fq = _field_quantities(fine)(x, y)
    scale = 1.0 + max(float(np.nanmax(np.abs(np.where(np.isfinite(v), v, np.nan)))) for v in fq.values())
    # the whole plane's interior nodes reached before an outer edge feeds in
    X, Y = np.meshgrid(full.x, full.y, indexing="ij")
    inner = np.zeros(X.shape, bool)
    inner[3:-3, 3:-3] = True
    ok = inner & np.isfinite(full.T) & (full.T < t_edge)
    H = full.spec.h
    tol_g = tol_value / H
    first = ok & (X > 0) & (Y > 0)
    idx = np.flatnonzero(first)
    idx = np.sort(rng.choice(idx, min(n, idx.size), replace=False)) if idx.size else idx
    xf, yf = X.ravel()[idx], Y.ravel()[idx]
    res_f = mirror_violations(_field_quantities(full, tol_g, p), xf, yf)
    # the heading: grad T / |grad T| moves by at most 2 |d grad T| / |grad T|, bounded below by _grad_floor
    tol_h = 2 * tol_g / float(np.min(_grad_floor(p, full.spec.speed, xf, yf))) if xf.size else 0.0
    # within two spacings, up to the node coordinates' rounding (-x_max + k h lands a bit beyond 2 h in float64)
    near = ok & ((np.abs(X) <= 2 * H * (1 + 1e-9)) | (np.abs(Y) <= 2 * H * (1 + 1e-9)))
    xa, ya = X[near], Y[near]
    fa, qa = _field_quantities(full, tol_g)(xa, ya), _field_quantities(quarter, tol_g)(xa, ya)
    across = {}
    for name in ("V", "Vx", "Vy", "u1", "u2"):
        d, both = difference(fa[name], qa[name])
        d = d[~both]
        across[name] = {"max": float(d.max()) if d.size else 0.0, "n": int(d.size)}
    tols = {"V": tol_value, "Vx": tol_g, "Vy": tol_g, "u1": 0.0, "u2": 0.0, "sin_v2": tol_h, "cos_v2": tol_h}
    bad = [f"quarter {m}: {rel}" for m, rels in res_q.items() for rel, r in rels.items()
           if not r["max"] <= MIRROR_EXACT * scale]
    bad += [f"whole plane {m}: {rel}" for m, rels in res_f.items() for rel, r in rels.items()
            if not r["max"] <= tols[rel.split("(")[0]]]
    bad += [f"across the axes: {q}" for q, r in across.items() if not r["max"] <= tols[q]]
    wq = max(r["max"] for rels in res_q.values() for r in rels.values())
    wf = {q: max(r["max"] for rels in res_f.values() for rel, r in rels.items() if rel.startswith(q + "("))
          for q in ("V", "Vx", "Vy", "u1")}
    out.evidence["mirror_relations"] = {
        "quarter": {"h": h, "states": int(x.size), "tolerance": MIRROR_EXACT * scale, "relations": res_q},
        "whole_plane": {"h": H, "nodes": int(xf.size), "tolerances": tols, "relations": res_f},
        "across_the_axes": {"h": H, "nodes": int(xa.size), "quantities": across}, "violated": bad}
    out.method("mirror-relations", Status.VERIFIED if not bad else Status.REFUTED,
               f"V even, V_x odd in x, V_y odd in y, wheels u1 <-> u2 under x -> -x and u -> -u under y -> -y, sin v2 odd "
               f"in x and cos v2 in y (Eq. (1)): the quarter field (h = {h:g}) at {x.size} states, a third within 2h of "
               f"each axis, largest violation {wq:.2g} (exact folding); the whole-plane solve (h = {H:g}) at {xf.size} "
               f"interior nodes, largest |dT| {wf['V']:.2g}, |d grad T| {max(wf['Vx'], wf['Vy']):.2g} (tolerances "
               f"{tol_value:.1e}, {tol_g:.1e} = tol_T / h), wheels {wf['u1']:.2g} where decided; the quarter field's "
               f"central differences across the axes against the whole plane's at {xa.size} nodes: |d grad T| "
               f"{max(across['Vx']['max'], across['Vy']['max']):.2g}" + (f"; violated: {', '.join(bad)}" if bad else ""),
               samples=int(x.size + xf.size + xa.size), tolerance={"quarter": MIRROR_EXACT * scale, **tols},
               coverage={"quarter relations": sum(len(r) for r in res_q.values()),
                         "whole-plane relations": sum(len(r) for r in res_f.values()),
                         "across-the-axes quantities": len(across)})
    return out.evidence["mirror_relations"]


def line_candidate(p: GameParameters, speed: float, x, y, F, E: hji.Extrapolated, per_family: int = 12,
                   seed: int = 0) -> dict:
    """A candidate corrected synthesis on the US, in Region III and on the DS, held against the HJI value: the evader
    commits to its best straight line (the adjoint equations make its optimal motion straight) and the pursuer replies
    with its best rotate-then-straight play (``ocp.best_straight_line``). Per family: the HJI value minus the
    candidate (median, range), the median error bar and the states beyond three bars. Positive gaps beyond the bars
    mean the evader does better than any committed line: its optimal play there reacts to the pursuer's. ``x, y`` is
    value-hji's lattice with its synthesis ``F`` and extrapolation ``E``."""
    hv, he, _ = hji.group_extrapolation(E, F.family)
    rng = np.random.default_rng(seed)
    out = {}
    for code in (2, 5, 6):
        idx = np.flatnonzero((F.family == code) & np.isfinite(hv))
        if idx.size == 0:
            continue
        idx = np.sort(rng.choice(idx, size=min(per_family, idx.size), replace=False))
        L = np.array([best_straight_line(p, float(x[i]), float(y[i]), speed)[0] for i in idx])
        gap, bar = hv[idx] - L, he[idx]
        out[FAMILY_NAMES[code]] = {"n": int(idx.size), "median_gap": float(np.median(gap)), "min_gap": float(gap.min()),
                                   "max_gap": float(gap.max()), "median_error": float(np.median(bar)),
                                   "beyond_3_bars": int((np.abs(gap) > 3 * bar).sum()),
                                   "within_1_bar": int((np.abs(gap) <= bar).sum()),
                                   "synthesis_median_gap": float(np.median(hv[idx] - F.V[idx]))}
    return out


def _structure_method(out: Outcome, p: GameParameters, fields, x, y, F, E: hji.Extrapolated) -> None:
    """``optimal-play``: the structure of the true solution beside the US at ``Ve_max`` (item 4 of issue 10), on
    value-hji's lattice ``x, y`` (synthesis ``F``, extrapolation ``E``) of the paper's parameters."""
    speed = p.Ve_max
    st = axis_structure(p, speed, fields)
    fam = F.family
    st["pursuer_controls_by_family"] = {FAMILY_NAMES[c]: control_structure(fields[-1], x[fam == c], y[fam == c])
                                        for c in sorted(set(int(c) for c in fam)) if c > 0}
    out.evidence["optimal_play_beside_US"] = st
    cand = line_candidate(p, speed, x, y, F, E)
    out.evidence["corrected_synthesis_candidate"] = {
        "construction": "evader on its best committed straight line, pursuer's best rotate-then-straight reply",
        "families": cand, "grids": [f.spec.h for f in fields],
        "reading": ("HJI minus candidate: within the error bars the candidate is the value; beyond them (positive) the "
                    "evader's optimal play reacts to the pursuer and no committed-line construction gives the value; "
                    "the reference there stays the HJI field")}
    rows = st["rows"]
    if not rows:
        out.method("optimal-play", Status.SKIPPED, "the US starts beyond the HJI state box")
        return
    for r in rows:   # the exact argument's heading (universal-surface's viscosity test: atan(b/y)) beside both
        r["exact_local_heading_deg"] = closed_form_figures(p, r["y"])["heading_deg"] if r.get("y", 0) > 0 else None
        r["exact_within_hji_bars"] = (r["exact_local_heading_deg"] is not None and np.isfinite(r["hji_heading_error_deg"])
                                      and abs(r["exact_local_heading_deg"] - r["hji_heading_deg"])
                                      <= r["hji_heading_error_deg"])
    heads = ", ".join(f"{r['y_over_y_c']:g} y_c: {r['hji_heading_deg']:.1f} +- {r['hji_heading_error_deg']:.1f} deg (line "
                      f"{r['line_heading_deg']:.1f}, exact local {r['exact_local_heading_deg']:.1f})"
                      for r in rows if np.isfinite(r["hji_heading_error_deg"]))
    if st["decided_rows"] < len(rows):
        heads += f" ({len(rows) - st['decided_rows']} higher y not reached by a grid within the horizon)"
    bands = ", ".join(f"{r['straight_band_half_width']:.3g}" for r in rows if r["straight_band_half_width"] is not None)
    widths = [r["straight_band_half_width"] / r["h"] for r in rows if r["straight_band_half_width"] is not None]
    ok = st["oblique"] and st["line_oblique"]
    out.method("optimal-play", Status.VERIFIED if ok else Status.FAILED,
               (f"beside the US at Ve_max the evader's optimal heading is oblique, not radial (Table 1), by two independent "
                f"methods: the HJI gradient at x = 0+ gives {heads} (beyond 3 error bars from radial: {st['oblique']}), "
                f"and the best straight line from the axis beats radial flight at every y ({st['line_oblique']}); the two "
                f"headings differ by at most {st['max_heading_difference_deg']:.2g} deg; the exact argument's local heading "
                f"atan(b/y) (universal-surface) lies within the HJI's error bar at "
                f"{sum(bool(r['exact_within_hji_bars']) for r in rows)} of "
                f"{sum(bool(np.isfinite(r['hji_heading_error_deg'])) for r in rows)} states. So the value has a corner on the "
                f"axis (the evader picks a side) and the US is not universal. At the HJI's resolution the pursuer's "
                f"controls of Table 1 survive: straight on the axis, rotating beside it (wheel patterns by family in the "
                f"evidence; value-solution's tracking surface refines 'straight' on the axis to one wheel at Vp and the "
                f"other at Vp - 2 b |e_x| / y); the HJI straight "
                f"band around the axis has half-width {bands} l at h = {rows[0]['h']:g} l "
                f"({', '.join(f'{w:.2g}' for w in widths)} h: the grid's smearing of the corner)"), samples=len(rows))


# ----- value-bounds ---------------------------------------------------------------------------------------------
def pursuit_law_control(p: GameParameters, dt: float = 0.02, t_max: float = 20.0) -> dict:
    """The positive control of the pursuit law (one of value-bounds' four feedbacks; issue 15): it must capture a
    motionless evader (speed 1e-9) from four starts around the pursuer within ``t_max``, with the hold the upper bound's
    plays use (:func:`~verify.paper.game.play.rotation_limited_hold`: a narrow robot, ``b = 0.05 l``, overshoots its
    held rotation at ``dt = 0.02`` and never captures from behind). The upper bound takes the best of the feedbacks, so
    a broken one would otherwise hide behind the others. Raises :class:`~verify.paper.certify.NegativeControlError`
    when a start is not captured."""
    x0 = np.array([1.5, -2.0, 0.3, 3.0]) * p.l
    y0 = np.array([2.0, 1.0, -2.5, -0.5]) * p.l
    dt = rotation_limited_hold(p, dt)
    r = play_sampled(p, PursuitStrategy(p).controls, straight_evader(np.zeros(x0.size)), x0, y0, 1e-9, dt=dt, t_max=t_max)
    times = [float(t) for t in r.capture_time]
    if not all(np.isfinite(times)):
        raise NegativeControlError(f"the pursuit law's control failed: it does not capture a motionless evader from "
                                   f"every start ({list(zip(x0.tolist(), y0.tolist()))}: {times})")
    return {"starts": [[float(a), float(b)] for a, b in zip(x0, y0)], "capture_times": times, "passed": True}


def filippov_stall(p: GameParameters, speed: float, field, dts=(0.01, 0.002), t_max: float = 30.0) -> dict:
    """The paper's feedback ``Pi_P(V)`` on the US against an evader that leaves the axis, in sampled data.

    Off the axis above ``y_c`` both sides rotate toward it (Table 1, Region III), so the closed loop slides on
    the axis; Filippov's solution there is the convex combination of the two in-place rotations that keeps
    ``xdot = 0``: ``nu = 0``, ``omega = w_x / y``. The sampled loop shows the same: the pursuer turns to keep the
    evader ahead and does not advance. Against the same evader the tracking pursuer captures (the positive control:
    its guarantee ``U(y)`` is proven, :mod:`derivations.tracking`; its band of bearings ``2 (Vp / b) dt`` keeps its
    sampled turn from overshooting), and so does the HJI-gradient pursuer where its grid resolves the corner
    (reported: for a narrow robot, ``b`` near ``h``, its own sampled turn chatters on the axis too).
    """
    y_c = SingularSurfaces.from_params(p, speed).y_c
    y0 = np.array([1.2, 1.4]) * y_c
    x0 = np.zeros_like(y0)
    off = np.deg2rad(20.0)   # the evader runs 20 degrees off the pursuer's heading
    ev = straight_evader(np.pi / 2 - off)
    paper = PartitionStrategy(p, speed)
    out = {"evader": "straight line 20 deg off the initial heading, at speed V", "y0": y0.tolist(), "runs": []}
    hjip = play_sampled(p, field.pursuer_controls, ev, x0, y0, speed, dt=dts[0], t_max=t_max)
    tracker = TrackingPursuer.for_hold(p, speed, dts[0])
    track = play_sampled(p, tracker.controls, ev, x0, y0, speed, dt=dts[0], t_max=t_max)
    for dt in dts:
        r = play_sampled(p, paper.controls, ev, x0, y0, speed, dt=dt, t_max=t_max)
        out["runs"].append({"dt": dt, "capture_time": [None if not np.isfinite(t) else float(t) for t in r.capture_time],
                            "mean_forward_speed": r.mean_nu.tolist(), "fraction_rotating": r.rotating.tolist()})
    out["hji_pursuer_capture_time"] = [None if not np.isfinite(t) else float(t) for t in hjip.capture_time]
    out["tracking_pursuer_capture_time"] = [None if not np.isfinite(t) else float(t) for t in track.capture_time]
    out["tracking_band"] = tracker.band
    out["tracking_guarantee_U"] = axis_upper_bound(p, speed, y0).tolist()
    out["t_max"] = t_max
    return out


#: the families of the synthesis where it is the value (value-hji-corrected) and those beside the y-axis beyond y_c,
#: where it is not (the US itself and Region III, which it bounds)
VALUE_FAMILIES, NOT_VALUE_FAMILIES = ("I", "II"), ("US", "III")

claim("value-hji-corrected", "The synthesis against the HJI solution: the value in Regions I and II, below it by the axis",
      "Sec. 4 (Eq. (1), (8)), beyond the paper (corrected)",
      "Changed against value-hji: the synthesis is not the viscosity solution on the y-axis beyond y_c (value-hji, "
      "through universal-surface's exact argument). At the paper's parameters and both speeds, the HJI solution agrees "
      "with the synthesis in Regions I and II (no state beyond three HJI error bars, and at least one of these "
      "families resolved to 2% of V and agreeing), and on the y-axis beyond y_c and in Region III no state has the "
      "HJI value below the synthesis beyond three error bars: the value there is at least the synthesis's, within the "
      "HJI's accuracy.",
      CORRECTED, depends=("value-hji",), requires_capture=True, corrects="value-hji",
      methods=("agrees-in-regions-i-ii", "not-below-beside-the-axis"), expected=Status.VERIFIED,
      expected_reason=("numerical: the same HJI fields as value-hji (from the cache); in Regions I and II no state of "
                       "either speed lies beyond three error bars and the lower speed's families are resolved and "
                       "agree; beside the axis no state has the HJI value below the synthesis beyond three error bars "
                       "(a weak test where the bars are wide: the side is that of the rigorous line witnesses of "
                       "universal-surface and partition-ocp, which the exact argument does not give)"),
      cost=10, sampled=("agrees-in-regions-i-ii", "not-below-beside-the-axis"),
      expect="agrees-in-regions-i-ii=verified not-below-beside-the-axis=verified",
      samples="agrees-in-regions-i-ii=167|quick=54 not-below-beside-the-axis=230|quick=69")


def hji_consistency(fams: dict[str, dict[str, dict]]) -> tuple[tuple[Status, str, int], tuple[Status, str, int]]:
    """The two methods of ``value-hji-corrected`` from :func:`~verify.paper.game.reference.compare_families`'s output
    per case (``label -> family -> record``): ``(status, detail, samples)`` for the agreement in
    :data:`VALUE_FAMILIES` and for the side of the HJI value in :data:`NOT_VALUE_FAMILIES`.

    Regions I and II are refuted by a state beyond three error bars, verified when none is and at least one family is
    resolved and agrees, undecided otherwise; beside the axis a state with the HJI value below the synthesis beyond
    three error bars refutes, none verifies, and no such state in the HJI box skips."""
    agree = [(lab, name, f) for lab, fs in fams.items() for name, f in fs.items() if name in VALUE_FAMILIES]
    side = [(lab, name, f) for lab, fs in fams.items() for name, f in fs.items() if name in NOT_VALUE_FAMILIES]
    bad = [f"{lab} / {name}: {f['disagree']} of {f['n']}" for lab, name, f in agree if f["disagree"]]
    good = [f"{lab} / {name}" for lab, name, f in agree if f["verdict"] == "agrees"]
    n_agree = sum(f["n"] for _, _, f in agree)
    if bad:
        first = (Status.REFUTED, f"states beyond three HJI error bars: {'; '.join(bad)}", n_agree)
    elif good:
        first = (Status.VERIFIED, f"no state of {n_agree} beyond three HJI error bars; resolved to {RESOLUTION:.0%} of V "
                 f"and agreeing: {', '.join(good)}; the others within three of their (wider) error bars", n_agree)
    else:
        first = (Status.FAILED, f"no state beyond three error bars, but no family is resolved to {RESOLUTION:.0%} of V",
                 n_agree)
    below = [f"{lab} / {name}: {f['below']} of {f['n']}" for lab, name, f in side if f["below"]]
    n_side = sum(f["n"] for _, _, f in side)
    gaps = ", ".join(f"{lab.split(':')[0]} {name} {f['extrapolated_median_gap']:+.3g} +- {f['median_error']:.2g}"
                     for lab, name, f in side)
    second = ((Status.REFUTED, f"the HJI value lies below the synthesis beyond three error bars: {'; '.join(below)}",
               n_side) if below else
              (Status.VERIFIED, f"no state of {n_side} has the HJI value below the synthesis beyond three error bars "
               f"(median gaps HJI - synthesis: {gaps}; resolved to {RESOLUTION:.0%} of V: "
               f"{', '.join(f'{lab} / {name}' for lab, name, f in side if f['resolved']) or 'none'}, so elsewhere "
               f"only a gap below of three error bars could show)", n_side) if side else
              (Status.SKIPPED, "no state of the US or Region III lies in the HJI state box at these parameters "
               "(the US starts at y_c, beyond the box for a slow evader): nothing to compare", 0))
    return first, second


@check("value-hji-corrected")
def value_hji_corrected(ctx: Context) -> Outcome:
    """value-hji's HJI fields at the paper's parameters (both speeds, from the cache) against the synthesis: agreement
    where it is the value, the side of the HJI value where it is not (:func:`hji_consistency`)."""
    out = Outcome()
    p = ctx.params
    step = lattice_step(ctx.depth)
    cases = paper_cases(p, ctx.depth)
    solved = hji.solve_fields([s for q, speed, dep in cases for s in hji.grid_sequence(q, speed, dep)])
    fams = {}
    for k, (q, speed, _) in enumerate(cases):
        fams[f"set{k}: V={speed:.3g} (paper)"] = _study(q, speed, solved[3 * k:3 * k + 3], step)[4]
    (s1, d1, n1), (s2, d2, n2) = hji_consistency(fams)
    out.method("agrees-in-regions-i-ii", s1, d1, samples=n1)
    out.method("not-below-beside-the-axis", s2, d2, samples=n2)
    out.evidence["families"] = {lab: {name: {k: f[k] for k in ("n", "extrapolated_median_gap", "median_error",
                                                                "agree", "disagree", "below", "resolved", "verdict")}
                                         for name, f in fs.items()} for lab, fs in fams.items()}
    return out


claim("value-bounds", "Two-sided bounds on the value", "beyond the paper",
      "At sampled states on and beside the y-axis, in Regions I-III and beside the DS, the value lies between what "
      "the evader can force and what a pursuer feedback guarantees, and the HJI value lies between the two.",
      BEYOND, depends=("value-hji",), requires_capture=True,
      methods=("lower-straight-line", "upper-feedback", "consistency", "filippov-stall", "rigorous-bracket",
               "lower-certificate"),
      expected=Status.VERIFIED,
      expected_reason=("numerical bounds: straight-line evaders against the best reply (lower), four sampled-data pursuer "
                       "feedbacks against the strongest evaders found (upper), the HJI value between them; every lower "
                       "side proven in Arb (the committed line's reply bound, or radial flight), every upper side "
                       "proven (the tracking pursuer on the y-axis, the straight drive in its set, the "
                       "rotate-then-track, rotate-then-drive and rotate-to-TS pursuers elsewhere), the HJI within "
                       "three error bars of every proven bracket; on the y-axis beyond y_c and in Region III the lower "
                       "side is the evader's certificate, certified (lower-certificate)"),
      general=True, cost=35, sampled=("lower-straight-line", "upper-feedback", "consistency", "filippov-stall",
                                      "rigorous-bracket", "lower-certificate"),
      expect="lower-straight-line=verified upper-feedback=verified consistency=verified filippov-stall=verified "
             "rigorous-bracket=verified lower-certificate=certified",
      samples="lower-straight-line=60|quick=42 upper-feedback=60|quick=42 consistency=60|quick=42 filippov-stall=6 rigorous-bracket=60|quick=42 lower-certificate=120",
      tolerance={
          "consistency": {
              "upper": "0.02|quick=0.04",
          },
      },
      coverage={
          "lower-straight-line": {
              "line headings": "144",
              "line arc": "6.239552076",
              "speeds": "0.3,0.6",
          },
          "upper-feedback": {
              "fan headings": "12|quick=8",
              "fan arc": "5.759586532|quick=5.497787144",
              "speeds": "0.3,0.6",
          },
      })


@check("value-bounds")
def value_bounds(ctx: Context) -> Outcome:
    """Two-sided bounds on the value at 60+ states, both speeds, with the HJI value between them."""
    from verify.paper.figures import AxisBounds, value_bounds_axis_figure  # lazy: the figures load matplotlib
    out = Outcome()
    p = ctx.params
    out.evidence.setdefault("negative_controls", {})["pursuit-law"] = pursuit_law_control(p)
    rng = np.random.default_rng(ctx.seed + 10)
    per = ctx.samples(7, 3, 12)
    rows, runs, stall = [], {}, None
    evader: dict = {"skipped": "the certificate is built at Ve_max only"}
    speeds = (p.Ve_max, p.Ve)
    for speed, fields in zip(speeds, hji.solve_sequences(p, speeds, ctx.depth)):
        lx, ly = hji_states(p, speed, lattice_step(ctx.depth))   # value-hji's lattice: its family orders
        fam = Synthesis.from_params(p, speed=speed).value(lx, ly).family
        E = hji.extrapolate(fields, lx, ly)
        _, _, orders = hji.group_extrapolation(E, fam)
        states = bounds_states(p, speed, (lx, ly), fam, E.reached, rng, per)
        r, info = value_bracket(p, speed, fields, states, orders, ctx.depth, general=ctx.pick(True, quick=False))
        # where no sampled pursuer captured within t_max (a slim closing rate against the tracking band, or a value
        # beyond the HJI's horizon: edge set p07), the hold is halved up to twice and the horizon reaches 1.25 times
        # the rotate-then-track pursuer's float guarantee there
        late = [row for row in r if row["upper"] is None]
        guarantee = rotation_upper_bound(p, speed, [row["x"] for row in late], [row["y"] for row in late]) if late else []
        horizon = max([info["t_max"]] + [1.25 * g + 1.0 for g in np.ravel(guarantee) if np.isfinite(g)])
        replay_t_max = min(horizon, 100.0 * p.l / p.Vp_max)
        replays = refine_upper(p, speed, fields, orders, ctx.depth, r, info["dt"], lambda row, u, hold: u is not None,
                               t_max=replay_t_max)
        rows += r
        runs[f"V={speed:g}"] = {**info, "grids": [f.spec.h for f in fields], "replay_t_max": replay_t_max,
                                "replayed_at_finer_holds": [{"x": row["x"], "y": row["y"], "replays": replays[id(row)]}
                                                            for row in r if id(row) in replays]}
        if speed == p.Ve_max:
            stall = filippov_stall(p, speed, fields[-1])
            evader = _evader_certificate(p, speed, fields, orders)
    n = len(rows)
    bracket = _certify_sides(p, rows, evader)
    tol = 2 * max(i["dt"] for i in runs.values())  # the sampled loop's capture time is accurate to O(dt)
    # a rigorous lower side above a rigorous upper one is a contradiction of two proofs (no tolerance)
    lo_bad = [r for r in rows if r["upper"] is not None and r["lower"] > r["upper"] + (
        0.0 if r["lower_rigorous"] and r["upper_rigorous"] else tol)]
    hji_bad = [r for r in rows if r["hji"] is not None and (r["hji"] + r["hji_error"] < r["lower"] - 1e-6 or
                                                           (r["upper"] is not None and r["hji"] - r["hji_error"] > r["upper"] + tol))]
    no_upper = [r for r in rows if r["upper_sampled"] is None]
    above_syn = [r for r in rows if r["lower_line"] > r["synthesis"] + 1e-6 * (1 + r["synthesis"])]
    out.evidence.update({
        "states": rows, "runs": runs, "filippov_stall": stall,
        "evader_classes": {"lower": "committed straight lines in the realistic space (scan of 144 headings, then a "
                                    "bounded search) against the pursuer's best rotate-then-straight reply (closed form, "
                                    "scanned and refined in t1); on and beside the axis the smaller of that and the general "
                                    "multiple-shooting reply (IPOPT, 40 intervals) at the same line",
                           "upper": ("four pursuer feedbacks sampled every dt (zero-order hold, exact motions over each "
                                     "hold): the wheels read from the HJI gradient (finest grid), Pi_P(V) with a band "
                                     "|x| < 0.05 l on the US where it goes straight, a continuous pursuit law, and the "
                                     "tracking pursuer (rotate-then-track as a feedback, band 2 (Vp/b) dt); evaders "
                                     "searched against each: the HJI-gradient evader, the synthesis's Gamma_P(V), the lower "
                                     "bound's line and a fan of straight lines; upper = the smallest of the pursuers' latest "
                                     "captures found")},
        "caveat": ("lower_line is the OCP's committed line (a bound up to the optimality of the pursuer's reply) and "
                   "upper_sampled bounds the value only as far as the evader search found the worst evader; lower and "
                   "upper are proven where lower_rigorous / upper_rigorous say so: the line's reply bound or radial "
                   "flight (verify.paper.certify.tracking.certified_bracket), the tracking pursuer on the y-axis, "
                   "the straight drive in its set and the rotate-then-track, rotate-then-drive and rotate-to-TS "
                   "pursuers elsewhere (derivations.tracking); "
                   "the tracking pursuer reads the evader's "
                   "velocity (an Elliott-Kalton strategy), so its bound is on the upper value, the value under Isaacs' "
                   "condition"),
        "lower_above_synthesis": len(above_syn),
    })
    # the bound holds only if the rotate-then-straight reply is the pursuer's best: the unstructured OCP must not beat it
    # (2e-3 (1 + T): the 40-interval discretization, as in partition-ocp)
    beaten = [r for r in rows if r["lower_general_ocp"] is not None
              and r["lower_general_ocp"] < r["lower_structured"] - 2e-3 * (1 + r["lower_structured"])]
    infinite = [r for r in rows if not np.isfinite(r["lower"])]
    checked = sum(r["lower_general_ocp"] is not None for r in rows)
    out.method("lower-straight-line", Status.VERIFIED if not (beaten or infinite) else Status.FAILED,
               f"{n} states; the evader's best straight line forces more than the synthesis's V at {len(above_syn)} "
               f"(by up to {max((r['lower_line'] - r['synthesis'] for r in above_syn), default=0.0):.3g}); the general OCP "
               f"reply beat the rotate-then-straight one at {len(beaten)} of {checked} states checked"
               + (f"; no finite bound at {len(infinite)}" if infinite else ""), samples=n,
               coverage={**search_coverage(runs.values(), "line"), "speeds": value_set(r["speed"] for r in rows)})
    # the bound is the best of the feedbacks (each guarantee is an upper bound); which of them captured from every
    # state is recorded (guarantee_by_pursuer, runs.*.pursuers_capturing_from_every_state) but not required: at the
    # default depth the HJI-gradient pursuer misses one Region II state, a finding about that feedback, not a fault
    kind = lambda nm: nm.split(" (")[0]   # noqa: E731  (the feedback, without its speed and grid)
    lacking = sorted({kind(nm) for r in rows for nm, v in r["guarantee_by_pursuer"].items() if v is None})
    holds = [h for i in runs.values() for rp in i["replayed_at_finer_holds"] for h, _ in rp["replays"]]
    out.method("upper-feedback", Status.VERIFIED if not no_upper else Status.FAILED,
               f"a pursuer feedback captured every evader searched from {n - len(no_upper)} of {n} states"
               + (f" (not from every state: {', '.join(lacking)})" if lacking else "")
               + (f"; not within t_max from {[(r['x'], r['y'], r['speed']) for r in no_upper[:5]]}" if no_upper else "")
               + (f"; replayed with the hold halved (down to {min(holds):g}) where no pursuer had captured: "
                  f"{sum(len(i['replayed_at_finer_holds']) for i in runs.values())} states" if holds else ""),
               samples=n, coverage={**search_coverage(runs.values(), "fan"),
                                    "speeds": value_set(r["speed"] for r in rows)})
    if lo_bad or hji_bad:
        out.method("consistency", Status.REFUTED,
                   f"lower > upper at {len(lo_bad)} states, HJI outside [lower, upper] by more than its error bar at "
                   f"{len(hji_bad)}: {[(r['x'], r['y'], r['speed']) for r in (lo_bad + hji_bad)[:6]]}", samples=n)
    else:
        out.method("consistency", Status.VERIFIED,
                   f"lower <= upper (+{tol:g}, the sampled loop's resolution) and the HJI value within its error bar of "
                   f"[lower, upper] at all {n} states", samples=n, tolerance={"upper": tol})
    st, detail = _bracket_method(p, rows, bracket)
    out.method("rigorous-bracket", st, detail, samples=n)
    out.evidence["bracket"] = bracket
    st, detail, n_ev = _evader_method(evader)
    out.method("lower-certificate", st, detail, samples=n_ev)
    if "certificate" in evader:
        add_certificate(out.evidence, certificate_record_of(evader["certificate"], "lower-certificate"))
    out.evidence["evader_certificate"] = {k: v for k, v in evader.items() if k != "design_object"}
    paper_runs = stall["runs"]
    stalled = all(t is None for run in paper_runs for t in run["capture_time"])
    # the finding is the contrast: the paper's law stalls where a pursuer of the true value captures the same evader
    captures = all(t is not None for t in stall["tracking_pursuer_capture_time"])
    out.method("filippov-stall", Status.VERIFIED if stalled and captures else Status.FAILED,
               f"Pi_P({p.Ve_max:g}) in sampled data from the US (y = 1.2 y_c, 1.4 y_c) against an evader 20 deg off the axis: "
               + "; ".join(f"dt = {run['dt']:g}: captures {run['capture_time']}, mean forward speed "
                           f"{np.round(run['mean_forward_speed'], 3).tolist()}" for run in paper_runs)
               + f"; against the same evader the tracking pursuer (band {stall['tracking_band']:.3g} rad) captures at "
               f"{np.round(np.array(stall['tracking_pursuer_capture_time'], float), 3).tolist()} (its proven guarantee "
               f"U = {np.round(stall['tracking_guarantee_U'], 3).tolist()} in continuous time), the HJI-gradient pursuer "
               f"at {np.round(np.array(stall['hji_pursuer_capture_time'], float), 3).tolist()}",
               samples=sum(len(run["capture_time"]) for run in paper_runs) + len(stall["tracking_pursuer_capture_time"]))
    if stalled:
        out.erratum(
            claim="universal-surface", kind="false",
            printed="Table 1: on the US the pursuer moves straight; off it (Region III) it rotates in place toward the evader",
            derived=("as a state feedback the law is ill-posed on the US: both sides rotate toward the axis, so the closed "
                     "loop slides on it, and Filippov's solution is the average of the two rotations, nu = 0, omega = w_x/y: "
                     "the pursuer turns to keep the evader ahead and never advances"),
            detail=(f"an evader leaving the axis at 20 deg is never captured by Pi_P({p.Ve_max:g}) sampled at dt = "
                    f"{', '.join(str(r['dt']) for r in paper_runs)} within {stall['t_max']:g} (mean forward speed "
                    f"{paper_runs[-1]['mean_forward_speed']}), while the HJI-gradient pursuer captures it at "
                    f"{stall['hji_pursuer_capture_time']}; a band or sliding rule on the axis is needed"),
        )
    axis = [r for r in rows if r["x"] == 0.0]
    if axis:  # a slow evader's US starts beyond the state box (y_c > 4 l): no axis states to draw
        out.figures.append(ctx.save_figure(value_bounds_axis_figure(p, AxisBounds(tuple(axis))), "value_bounds_axis",
                caption="Along the y-axis at both speeds: the proven lower bound, the proven upper bound (the tracking pursuer's guarantee, the corrected V* there), the sampled upper estimate, the HJI value with its error bar and the synthesis's V against y."))
    else:
        out.evidence["axis_figure"] = "no states on the y-axis inside the box (y_c beyond it at both speeds)"
    return out


#: where the evader's certificate starts its bending, as fractions of its rectangle's retro-time, tried in order
SIGMA_A_FRACTIONS = (Fraction(7, 8), Fraction(3, 4), Fraction(3, 8))


def _evader_certificate(p: GameParameters, speed: float, fields, orders) -> dict:
    """The evader's certificate at ``speed`` (:mod:`verify.paper.certify.evader`) for the labels up to ``1.9 y_c``, and
    the bracket it closes at its states: the y-axis at ``1.1 ... 1.9 y_c`` and the Region III states of the HJI
    lattice (step ``l / 4``) whose labels lie inside its rectangle; per state the proven lower side, the proven
    upper side (the tracking pursuer on the axis, the rotate-then-track pursuer in Region III), ``V*``, the HJI value
    with its error bar and the width ``(upper - lower) / upper``."""
    try:
        C = CorrectedSynthesis.from_params(p, speed)
    except ValueError as e:
        return {"skipped": f"no corrected synthesis at Ve = {speed:g}: {e}"}
    y_c = C._k[4]
    # the latest start of the bending first (the most states unbent), earlier ones where the edge does not close
    tried, D, cert = [], None, None
    for frac in SIGMA_A_FRACTIONS:
        Dk = design_evader_certificate(p, speed, 1.9 * y_c, sigma_a_fraction=frac)
        if Dk is None:
            tried.append({"sigma_a_fraction": str(frac), "design": None})
            continue
        D, cert = Dk, certify_evader(p, speed, Dk)
        tried.append({"sigma_a_fraction": str(frac), "sigma_a": float(D.sigma_a), "proven": cert["proven"],
                      "not_proven": [k for k, v in cert["parts"].items() if not v]})
        if cert["proven"]:
            break
    if D is None:
        return {"skipped": "no design: the vertices allow no bending on Region III's rectangle at these parameters"}
    cert["designs_tried"] = tried
    # the same statement sampled in floats, with none of the proof's formulas: a fault in either shows as a disagreement
    sampled = certificate_decrease_samples(C, D)
    lx, ly = hji_states(p, speed, 0.25)
    F = C.value(lx, ly)
    m = (F.family == 5) & (lx > 0)                          # family 5: Region III (bounds_states' codes)
    xs = np.concatenate([np.zeros(9), lx[m]])
    ys = np.concatenate([y_c * np.linspace(1.1, 1.9, 9), ly[m]])
    kinds = ["axis above y_c"] * 9 + ["III"] * int(m.sum())
    fam = Synthesis.from_params(p, speed=speed).value(xs, ys).family
    hv, he, _ = hji.group_extrapolation(hji.extrapolate(fields, xs, ys), fam, orders)
    Vs = C.value(xs, ys).V
    states = []
    for kind, xx, yy, hvi, hei, v in zip(kinds, xs, ys, hv, he, Vs):
        lo = evader_lower_bound(p, speed, D, float(xx), float(yy)) if cert["proven"] else {"lower": None,
                                                                                             "reason": "not proven"}
        if lo["lower"] is None:
            continue                                         # outside the rectangle (or unproven): not a state of it
        up = (axis_upper_bound_ball(p, speed, float(yy)) if xx == 0 else rotation_bound_ball(p, speed, float(xx), float(yy)))
        upper = up["bound_float"] if up.get("holds") else None
        if kind == "III" and (lo["sigma"] > float(D.sigma_a) or lo["q"] > float(D.q_ramp)):
            kind = "III, bent (sigma > sigma_a or q > q_ramp)"
        states.append({"kind": kind, "x": float(xx), "y": float(yy), "q": lo["q"], "sigma": lo["sigma"],
                       "lower": lo["lower"], "upper": upper, "V_star": float(v),
                       "hji": float(hvi) if np.isfinite(hvi) else None, "hji_error": float(hei) if np.isfinite(hei) else None,
                       "width": (upper - lo["lower"]) / upper if upper else None})
    return {"speed": speed, "certificate": cert, "sampled_decrease": sampled, "design_object": D, "states": states}


def _evader_method(ev: dict) -> tuple[Status, str, int]:
    """``lower-certificate``: the certificate is proven whole, and at its states the proven lower side lies below the
    proven upper side, ``V*`` between them, and the HJI value within three error bars of the bracket."""
    if "skipped" in ev:
        return Status.SKIPPED, ev["skipped"], 0
    cert, states = ev["certificate"], ev["states"]
    if not cert["proven"]:
        # an optional tightening that does not close here: the lower sides stay the committed line's and radial
        # flight's (rigorous-bracket); what failed is said
        bad = [k for k, v in cert["parts"].items() if not v]
        first = (cert["gamma"]["failed"][:1] if not cert["parts"]["gamma"] else
                 [v["failed"] for v in cert["vertices"].values() if v["failed"]][:1])
        return (Status.SKIPPED, f"the evader's certificate does not close at these parameters (not proven: "
                f"{', '.join(bad)}{'; first: ' + str(first[0]) if first else ''}); the lower sides stay the committed "
                "line's and radial flight's", 0)
    # the central difference's error: O(h^2) W'' + rounding / h, below 1e-9 at h = 1e-5 (the certificate's margin
    # at the turning vertex alone is 1 - lam = 0.019)
    dec = ev["sampled_decrease"]
    if dec["least_rate_plus_one"] < -1e-7:
        return (Status.FAILED, f"the proof holds but the sampled decrease does not: dW/dt + 1 = "
                f"{dec['least_rate_plus_one']:.3g} at {dec['where']} (a fault in the proof or in the sampling)", 0)
    crossed = [s for s in states if s["upper"] is not None and s["lower"] > s["upper"]]
    # V* is a float (Newton's inversion, to about 1e-12 relative), the sides proven: 1e-9 is room for the float only
    outside = [s for s in states if s["upper"] is not None and not (
        s["lower"] <= s["V_star"] * (1 + 1e-9) and s["V_star"] <= s["upper"] * (1 + 1e-9))]
    missed = [s for s in states if s["hji"] is not None and s["hji_error"] is not None and s["upper"] is not None
              and (s["hji"] + 3 * s["hji_error"] < s["lower"] or s["hji"] - 3 * s["hji_error"] > s["upper"])]
    no_upper = [s for s in states if s["upper"] is None]
    D = cert["design"]
    groups = {}
    for s in states:
        g = groups.setdefault(s["kind"], [])
        if s["width"] is not None:
            g.append(s["width"])
    widths = "; ".join(f"{k}: at most 2% wide at {sum(w <= 0.02 for w in ws)} of {len(ws)} (widest {100 * max(ws):.3g}%)"
                       for k, ws in groups.items() if ws)
    detail = (f"the evader's certificate on Region III's rectangle q in [{D['q_lo']:.4g}, {D['q_hi']:.4g}], sigma in "
              f"[0, {D['sigma_hi']:.4g}] (lam = {D['lam']:g}, phi = 0 up to sigma = {D['sigma_a']:.3g}, G = 0 up to "
              f"q = {D['q_ramp']:.4g}) is proven ({sum(v['boxes'] for v in cert['vertices'].values())} vertex boxes, "
              f"{cert['jordan']['segments']} edge segments, {cert['gamma']['line']} committed lines and "
              f"{cert['gamma']['radial']} radial flights on the edge, {cert['seconds']:.3g} s; sampled in floats at "
              f"{dec['samples']} points, dW/dt + 1 >= {dec['least_rate_plus_one']:.3g}); at {len(states)} states "
              f"the proven bracket: {widths}")
    if crossed:
        return Status.REFUTED, detail + f"; the proven sides contradict each other at {[(s['x'], s['y']) for s in crossed[:4]]}", len(states)
    if outside or missed or no_upper or not states:
        detail += (f"; V* outside the bracket at {len(outside)}, the HJI value beyond three error bars at {len(missed)}, "
                   f"no proven upper side at {len(no_upper)}")
        return Status.FAILED, detail, len(states)
    return Status.CERTIFIED, detail + "; V* and the HJI value (within three error bars) inside it at every one", len(states)


def _certify_sides(p: GameParameters, rows: list[dict], evader: dict | None = None) -> dict:
    """Make each row's sides rigorous where a proof reaches (:func:`~verify.paper.certify.tracking.certified_bracket`):
    ``lower``/``upper`` become the proven bounds (``*_rigorous`` true), the sampled figures stay as ``lower_line`` (the
    OCP's committed line) and ``upper_sampled`` (the feedbacks' worst evader found). Returns the bracket's summary:
    per group of states the widths ``(upper - lower) / upper`` of the rigorous brackets."""
    groups: dict[str, dict] = {}
    ts = {}         # the rotate-to-TS pursuer's float guarantee, a batch per speed (it decides whether to enclose it)
    for v in {r["speed"] for r in rows}:
        mine = [i for i, r in enumerate(rows) if r["speed"] == v]
        est = rotate_to_ts_upper_bound(p, v, np.array([rows[i]["x"] for i in mine]), np.array([rows[i]["y"] for i in mine]))
        ts.update(zip(mine, est.tolist()))
    for i, r in enumerate(rows):
        c = certified_bracket(p, r["speed"], r["x"], r["y"], alpha=r["lower_alpha"], line_bound=r["lower"],
                              ts_estimate=ts[i])
        r["lower_line"], r["upper_sampled"] = r["lower"], r["upper"]
        r["lower"], r["lower_rigorous"], r["lower_by"] = c["lower"], True, c["lower_by"]
        if evader and evader.get("certificate", {}).get("proven") and r["speed"] == evader["speed"]:
            e = evader_lower_bound(p, r["speed"], evader["design_object"], r["x"], r["y"])
            if e["lower"] is not None and e["lower"] > r["lower"]:
                r["lower"], r["lower_by"] = e["lower"], "evader certificate"
                c["lower_proof"] = {**c["lower_proof"], "evader_certificate": e}
        if c["upper"] is not None:
            r["upper"], r["upper_rigorous"], r["upper_by"] = c["upper"], True, c["upper_by"]
        r["bracket_proofs"] = {"lower": c["lower_proof"], "upper": c["upper_proof"]}
        r["bracket_width"] = ((r["upper"] - r["lower"]) / r["upper"]) if r["upper_rigorous"] else None
        g = groups.setdefault(f"{r['kind']} (V={r['speed']:g})", {"states": 0, "rigorous": 0, "widths": []})
        g["states"] += 1
        if r["bracket_width"] is not None:
            g["rigorous"] += 1
            g["widths"].append(round(r["bracket_width"], 6))
    for g in groups.values():
        g["within_2_percent"] = sum(w <= 0.02 for w in g["widths"])
        g["largest_width"] = max(g["widths"], default=None)
    return groups


def _bracket_method(p: GameParameters, rows: list[dict], bracket: dict) -> tuple[Status, str]:
    """``rigorous-bracket``: every state has a proven lower side; where both sides are proven they are consistent and
    the HJI value lies within three of its error bars of the bracket (an independent computation: a miss points to
    a fault in it or in a proof)."""
    both = [r for r in rows if r["lower_rigorous"] and r["upper_rigorous"]]
    crossed = [r for r in both if r["lower"] > r["upper"]]
    missed = [r for r in both if r["hji"] is not None and r["hji_error"] is not None
              and (r["hji"] + 3 * r["hji_error"] < r["lower"] or r["hji"] - 3 * r["hji_error"] > r["upper"])]
    unproven = [r for r in rows if not r["lower_rigorous"]]
    status = Status.VERIFIED if not (crossed or missed or unproven) else Status.FAILED
    by = sorted({r["upper_by"] for r in both})
    widths = "; ".join(f"{name}: at most 2% wide at {g['within_2_percent']} of {g['rigorous']} (widest "
                       f"{100 * (g['largest_width'] or 0):.2g}%)" for name, g in bracket.items() if g["rigorous"])
    detail = (f"a proven lower side at {len(rows) - len(unproven)} of {len(rows)} states, a proven upper side at "
              f"{len(both)} ({', '.join(by)}); per group of states: {widths}")
    if crossed:
        detail += f"; the proofs contradict each other at {[(r['x'], r['y'], r['speed']) for r in crossed[:4]]}"
    if missed:
        detail += (f"; the HJI value misses the proven bracket by more than three error bars at "
                   f"{[(r['x'], r['y'], r['speed']) for r in missed[:4]]}")
    return status, detail


# ----- key figures for the claim atlas (verify.paper.atlas) ---------------------------------------------------------------
@key_figure("value-bounds", "worst gap lower - synthesis", "l/Vp")
def _worst_lower_gap(evidence, params):
    """The largest excess of the proven lower bound on the value over the synthesis."""
    gaps = [s["lower"] - s["synthesis"] for s in evidence.get("states", [])
            if s.get("lower") is not None and s.get("synthesis") is not None]
    return max(gaps) * params.Vp_max / params.l if gaps else None

"""Section 5 checks: ``eq-9`` (the rest of Section 5 needs the partition and the simulator, issues 3 and 5).

Eq. (9) is held symbolically against the retro-time path and numerically against the first switch of integrated
characteristics (:func:`characteristics_vs_eq9`)."""
from __future__ import annotations

import math

import numpy as np
import sympy as sp

from derivations import printed
from derivations.compare import compare
from derivations.paths import barrier, transition_surface
from derivations.symbols import Ve, Vp, l, rho_d, rho_v, s
from verify.paper.figures import singular_surfaces_figure
from verify.core import Context, Outcome, Status, check
from verify.paper.game import SingularSurfaces
from verify.paper.game.characteristics import retro_characteristic, up_costate
from verify.paper.claims._common import add_comparisons, facts_method, identity_method, is_zero, tex
from verify.paper.claims._power import record_power, smallest_detected
from verify.paper.claims._spec import SEC5, claim

_Q1 = {s: (0.05, 1.5)}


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
               f"worst relative error {worst:.1e} (tolerance 1e-8)" + (f"; {len(misses)} did not switch first" if misses else ""),
               samples=len(ss))


claim("eq-9", "The transition surface", "Eqs. (9)-(10), Lemma 6",
      "The transition surface is the retro-time trajectory of Eq. (11) at the switching time of Lemma 6.",
      SEC5, depends=("lemma-6", "lemma-9"), methods=("sympy-derivation", "end-points", "characteristics"),
      certifying=("sympy-derivation", "end-points"), expected=Status.CERTIFIED,
      expected_reason=("proved by SymPy: Eqs. (9)-(10) are the retro-time path (A.1) at Lemma 6's switching time and join "
                       "the US and the barrier; numerically integrated characteristics are a cross-check"),
      general=True, sampled=("characteristics",),
      expect="sympy-derivation=certified end-points=certified characteristics=verified",
      samples="characteristics=60|quick=12",
      power={
          "characteristics": {
              "Eq. (9) TS scaled radially outward": "1e-08",
              "Eq. (9) TS scaled radially inward": "1e-08",
              "tau_s (Lemma 6) scaled up": "1e-08",
              "tau_s (Lemma 6) scaled down": "1e-08",
          },
      })


@check("eq-9")
def eq_9(ctx: Context) -> Outcome:
    """Evaluate the retro-time path of Eq. (11) at Lemma 6's switching time; compare with Eqs. (9)-(10)."""
    out = Outcome()
    T, B = transition_surface(), barrier()
    px, py = printed.eq9()
    qx, qy = printed.eq10()
    rv2 = printed.rho_v_prime
    cmps = add_comparisons(out, [
        compare("x(s)", px, T.x, location="Eq. (9)", kind_if_different="false", detail="TS abscissa", domain=_Q1),
        compare("y(s)", py, T.y, location="Eq. (9)", kind_if_different="false", detail="TS ordinate", domain=_Q1),
        compare("x'(s)", qx, T.x.subs(rho_v, rv2), location="Eq. (10)", kind_if_different="false", detail="TS' abscissa", domain=_Q1),
        compare("y'(s)", qy, T.y.subs(rho_v, rv2), location="Eq. (10)", kind_if_different="false", detail="TS' ordinate", domain=_Q1),
    ])
    identity_method(out, "sympy-derivation", cmps, "Eq. (A.1) at tau = tau_s")
    S = sp.acos(rho_v)
    end = [sp.simplify(e.subs(Ve, rho_v * Vp)) for e in B.end]
    facts = {
        "the TS starts on the y-axis at y_c = l/rho_v (s = s_c), where the US ends": is_zero(T.at_s_c[0]) and is_zero(T.at_s_c[1] - l / rho_v),
        "the TS ends at the barrier's end point (s = S)": is_zero(sp.simplify(T.x.subs(s, S) - end[0]).subs(sp.Symbol("b", positive=True), rho_d * l))
            and is_zero(sp.simplify(T.y.subs(s, S) - end[1])),
    }
    facts_method(out, "end-points", facts, "the TS joins the US and the barrier")
    characteristics_vs_eq9(out, ctx)
    out.figures.append(ctx.save_figure(singular_surfaces_figure(ctx.params), "surfaces_q1",
                                            caption="Quadrant I: the usable part, the straight paths, the transition surface (Eq. (9)), the barrier, the universal surface and the zero set of (A.2)."))
    out.derive("x(s)", tex(T.x))
    out.derive("y(s)", tex(sp.simplify(T.y)))
    return out

"""A rigorous witness for the stall of the image law on the universal surface (``image-robustness``).

The refutation of "robust to noise" is a closed-loop observation: under pixel noise of any size the
printed law never sees the exact axis, both sides of the US beyond ``y_c`` rotate in place toward the
axis, and the Filippov (sliding) motion along the axis does not translate. Its rigorous core, at the
run's parameters taken exactly:

1. **A band of Region III around the axis.** Let ``X(s)`` be the TS (Eq. (9)), ``s_c`` its end on the
   y-axis. For a rational ``s1 > s_c`` the polar angle of ``X(s1)`` is enclosed above ``phi0 > 0`` and
   ``|X(s)| < R1`` is proven on ``[s_lo, s1]`` (``s_lo <= s_c``) by Arb branch-and-bound. By the
   intermediate value theorem every ray of angle ``phi`` in ``(0, phi0]`` meets the TS at some
   ``s`` in ``[s_c, s1]``, and by the TS certificate (``ts_segment_certificate``: each ray meets the TS
   once) that point is ``r_TS(phi) < R1``. So every state with ``0 < |phi| <= phi0`` and ``r >= R1`` lies
   above the TS: the partition (and the image law, through Theorem 3's reduction) rotates in place
   (Table 1, Region III), ``nu = 0``, toward the axis on either side.
2. **The band holds the state.** With ``nu = 0`` the pursuer's rotation turns the bearing at rate
   ``Vp/b`` toward the axis, the evader can turn it away at most at ``Ve/r <= Ve/R1``; ``Vp/b > Ve/R1`` is
   checked exactly, so ``|phi|`` cannot grow in the band, every Filippov combination keeps ``nu = 0`` and
   ``r`` changes only by the evader's own motion.
   By the symmetries of Eq. (1) (``x -> -x``, ``y -> -y``, Table 1 for all quadrants) the same band lies around
   the other half-axes (the robot driving backward on the lower half of the y-axis).
3. **The evader runs away.** ``dr/dt`` of ``Gamma_P(Ve_max)`` at the simulator's sliding point, in
   floating point (the only non-rigorous number, with a margin of order ``Ve`` against rounding of order
   1e-15): positive, so the distance grows and capture is lost.
"""
from __future__ import annotations

import time

import numpy as np
import sympy as sp
from flint import arb

from verify.paper.certify.exact import exact_substitution
from verify.prover.arb import ArbFunction, CertificateError, dyadic_above, enclosure, prove_positive, to_fmpq
from verify.paper.certify.needs import ts_arc
from verify.prover.record import certificate_record
from derivations.paths import transition_surface
from derivations.symbols import Ve, Vp, b, l, rho_v, s as s_sym
from verify.paper.certify.lemma10 import ts_segment_certificate

__all__ = ["us_band_certificate"]


def us_band_certificate(params, witness_xy: tuple[float, float] | None = None, max_boxes: int = 20_000) -> dict:
    """Prove the band of Region III around the US beyond ``y_c`` (module docstring, steps 1-2).

    Parameters
    ----------
    params : GameParameters
        The game, taken exactly (``params.exact()``).
    witness_xy : (x, y), optional
        A sliding point of the closed loop; reported whether it lies in the band (exact rationals of its floats).
    max_boxes : int
        Budget of the branch-and-bound.

    Returns
    -------
    dict
        ``proven`` (steps 1-2), ``phi0``, ``R1`` (exact strings), ``witness_in_band``, the TS certificate's verdict,
        the time and a certificate record (kind ``witness``).
    """
    t0 = time.perf_counter()
    num = exact_substitution(params, with_rho_v=True)
    out: dict = {"proven": False}
    ts = ts_segment_certificate(params)
    out["ts_certificate_proven"] = bool(ts.get("proven"))
    if params.barrier_closes or not ts.get("proven"):
        out["reason"] = ("the barrier closes: no US beyond y_c in the game's sense" if params.barrier_closes else
                         f"the TS certificate is not proven: {ts.get('reason')}")
        out["seconds"] = time.perf_counter() - t0
        return out
    s = sp.Symbol("s", real=True)
    T = transition_surface()
    X, Y = (sp.sympify(e).subs(num).subs(s_sym, s) for e in (T.x, T.y))
    sc, S = sp.atan(num[rho_v] * num[b] / num[l]), sp.acos(num[rho_v])
    sca, Sa = enclosure(sc, S)
    Xf, Yf = ArbFunction.from_sympy(X, [s], gradient=False), ArbFunction.from_sympy(Y, [s], gradient=False)
    frac = arb(1) / 8
    if witness_xy is not None and witness_xy[1] != 0:
        # a band wide enough for the witness's angle: the smallest s1 of a dyadic ladder whose TS angle exceeds it
        want = abs(float(witness_xy[0])) / abs(float(witness_xy[1]))
        for k in range(12, -1, -1):
            f = arb(1) / 2**k
            xk, yk = Xf.value(sca + (Sa - sca) * f), Yf.value(sca + (Sa - sca) * f)
            if yk > 0 and xk / yk > want * 1.01:
                frac = f
                break
    try:
        s_lo = -dyadic_above(-sca, 40)
        s1 = dyadic_above(sca + (Sa - sca) * frac, 20)
    except CertificateError as exc:
        out.update(reason=f"no rigorous bounds on s_c: {exc}", seconds=time.perf_counter() - t0)
        return out
    x1, y1 = Xf.value(arb(s1)), Yf.value(arb(s1))
    if not (x1 > 0 and y1 > 0):
        out.update(reason="the TS point at s1 is not in the open first quadrant", seconds=time.perf_counter() - t0)
        return out
    phi1 = (x1 / y1).atan()
    phi0 = -dyadic_above(-phi1, 30)                      # a dyadic angle below the enclosure of angle(X(s1))
    # R1: a little above the float maximum of |X(s)| on [s_lo, s1], then proven by Arb
    xs = np.linspace(float(s_lo), float(s1), 2001)
    fx, fy = sp.lambdify(s, X, "numpy"), sp.lambdify(s, Y, "numpy")
    rmax = float(np.max(np.hypot(fx(xs), fy(xs))))
    R1 = to_fmpq(repr(rmax * (1 + 1e-4)))
    R1s = sp.Rational(int(R1.p), int(R1.q))
    cert = prove_positive(ArbFunction.from_sympy(R1s**2 - X**2 - Y**2, [s]), {"s": (s_lo, s1)}, max_boxes=max_boxes)
    # step 2: Vp/b > Ve/R1, exactly
    holds = bool(num[Vp] / num[b] > num[Ve] / R1s)
    out.update(s_lo=str(s_lo), s1=str(s1), phi0=str(phi0), phi0_deg=float(phi0) * 180 / 3.141592653589793,
               R1=str(R1), R1_float=float(R1), y_c=str(num[l] / num[rho_v]), radius_bound=cert.to_evidence(),
               rotation_dominates={"Vp/b": str(num[Vp] / num[b]), "Ve/R1": str(sp.nsimplify(num[Ve] / R1s)),
                                   "holds": holds})
    proven = cert.verdict is True and holds
    if witness_xy is not None:
        wx, wy = (to_fmpq(repr(float(v))) for v in witness_xy)
        r2 = wx * wx + wy * wy
        # the symmetries of Eq. (1) (x -> -x, y -> -y; Table 1 for all quadrants) carry the band to the other three
        # half-axes: the angle is measured from the nearer half of the y-axis
        ang = (arb(abs(wx)) / arb(abs(wy))).atan() if wy != 0 else None
        out["witness_in_band"] = bool(ang is not None and ang <= arb(phi0) and r2 > R1 * R1)
        out["witness"] = [str(wx), str(wy)]
    out["proven"] = bool(proven)
    out["seconds"] = time.perf_counter() - t0
    out["reason"] = ("steps 1-2 hold" if proven else
                     f"|X(s)| < R1 not proven: {cert.reason}" if cert.verdict is not True else "Vp/b <= Ve/R1")
    out["record"] = certificate_record(
        "stall-witness", "witness",
        (f"every state with 0 < |phi| <= phi0 = {float(phi0):.6g} rad and r >= R1 = {float(R1):.6g} lies above the TS "
         "(r > r_TS(phi)), so the law rotates in place (nu = 0) toward the axis on both sides, and Vp/b > Ve/R1 keeps "
         "the state in that band"),
        {"phi": ["0", str(phi0)], "r": [str(R1), "inf"], "s (TS arc)": [str(s_lo), str(s1)]},
        "proven" if proven else "undecided", boxes=cert.boxes, seconds=out["seconds"],
        # |X(s)| < R1 is needed on the TS arc from its end s_c on the y-axis (enclosed apart) to s1, which defines phi0
        needs={"s (TS arc)": [ts_arc(num[rho_v], num[b] / num[l])[0], str(s1)]},
        covers=[{"s (TS arc)": list(cert.domain["s"])}] if cert.verdict is True else [],
        witness=None if witness_xy is None else {"x": out["witness"][0], "y": out["witness"][1],
                                                  "in_band": out["witness_in_band"]})
    return out

"""The paper's rigorous certificates (Sec. 6, Appendix A), built on the general prover :mod:`verify.prover.arb`.

* :func:`lemma3_certificate`: ``dg/dr > 0`` (Lemma 3) on boxes of ``(r, xi, psi, z0)``
  that contain the printed mirror table's image of realistic mirror sizes and heights
  (:func:`mirror_domain`), with the full derivative and with its derived factors.
* :func:`observation_6_2_certificate`: Observation 6.2 (2d) at given game parameters,
  ``F(r, phi) < 0`` (Eq. (A.2)) on the closed box ``[0, phi_hi] x [0, l]`` with
  ``phi_hi >= phi_TS`` rigorous, so no root of ``F_phi`` lies in ``(0, l]``.
* :func:`observation_6_2_sos`: the same on the closed sector by an exactly validated Putinar
  certificate (:func:`verify.prover.arb.sos_certificate`).
* :func:`observation_6_2_box_certificate`: Observation 6.2 (2d) for every ``(rho_v, rho_d)`` in a box.

All square roots of the functions used here have arguments bounded below by a positive
constant on the boxes, as :func:`~verify.prover.arb.prove_positive` requires.
"""
from __future__ import annotations

import itertools
import math
import time
from fractions import Fraction
from functools import lru_cache
from typing import Mapping

import sympy as sp
from flint import fmpq

from verify.paper.certify.exact import exact_substitution
from verify.core.domains import ANY
from verify.paper.certify.needs import interval, phi_ts as needed_phi_ts, rho_of
from verify.prover.arb import ArbFunction, CertificateError, Number, dyadic_above, enclosure, prove_positive, sos_certificate, to_fmpq
from derivations.camera import radial_map, xi_unit
from derivations.paths import barrier
from derivations.printed import quartic_A2
from derivations.quartic import polar
from derivations.symbols import Ve, Vp, b, l, phi, psi, r, rho_d, rho_v, rho_v as rho_s, x as x_s, xi, y as y_s, z0

__all__ = ["MIRROR_RANGES", "R_RANGE", "mirror_domain", "lemma3_functions", "lemma3_certificate",
           "observation_6_2_certificate", "observation_6_2_sos", "observation_6_2_box_certificate"]


# ----- Lemma 3 ------------------------------------------------------------------------------------------
#: realistic mirror sizes and heights (metres): focus-vertex distance, focus-camera distance, height
MIRROR_RANGES = {"d_fv": ("1/200", "1/10"), "d": ("1/100", "1/2"), "a": ("1/10", "2")}
#: radii of the reduced space covered: [0, 10] (ten capture radii at the default l = 1)
R_RANGE = ("0", "10")


def mirror_domain(ranges: Mapping[str, tuple[Number, Number]] = MIRROR_RANGES, max_boxes: int = 20_000) -> dict:
    """Boxes of ``(xi, psi, z0)`` containing the printed table's image of the mirror ranges, proven by Arb.

    Parabolic: ``xi = 1``, ``psi = 2 d_fv - 1`` (linear: the end points are exact).
    Hyperbolic: ``xi = d / sqrt(d^2 + 4 d_fv^2)``, ``psi = d (1 - 2 d_fv) / sqrt(d^2 + 4 d_fv^2)``; the
    bounds ``xi_lo < xi < 1``, ``psi_lo < psi < psi_hi`` (decimals rounded outward from the corner
    values) are each proven by :func:`prove_positive` over the ``(d, d_fv)`` box. ``z0 = -(a + d)``.

    Parameters
    ----------
    ranges : mapping
        ``d_fv``, ``d``, ``a`` -> (lo, hi).
    max_boxes : int
        Budget of each containment proof.

    Returns
    -------
    dict
        ``{"parabolic": {xi, psi, z0}, "hyperbolic": {...}, "proofs": [...], "proven": bool}`` with
        interval end points as strings.
    """
    dfv, dd, aa = (tuple(to_fmpq(v) for v in ranges[k]) for k in ("d_fv", "d", "a"))
    z0 = (-(aa[1] + dd[1]), -(aa[0] + dd[0]))
    para = {"xi": (fmpq(1), fmpq(1)), "psi": (2 * dfv[0] - 1, 2 * dfv[1] - 1), "z0": z0}
    ds, fs = sp.symbols("d d_fv", positive=True)
    q = sp.sqrt(ds**2 + 4 * fs**2)
    xi_h, psi_h = ds / q, ds * (1 - 2 * fs) / q

    def fl(e, dv, fv):
        return float(e.subs({ds: sp.Rational(int(dv.p), int(dv.q)), fs: sp.Rational(int(fv.p), int(fv.q))}))
    corners = [(a, b) for a in dd for b in dfv]
    xs = [fl(xi_h, a, b) for a, b in corners]
    ps = [fl(psi_h, a, b) for a, b in corners]
    xi_lo = to_fmpq(Fraction(math.floor(min(xs) * 1000), 1000))
    psi_lo = to_fmpq(Fraction(math.floor(min(ps) * 1000), 1000))
    psi_hi = to_fmpq(Fraction(math.ceil(max(ps) * 1000), 1000))
    box = {"d": dd, "d_fv": dfv}
    proofs = []
    for name, expr in ((f"xi - {xi_lo}", xi_h - sp.Rational(str(xi_lo))), ("1 - xi", 1 - xi_h),
                       (f"psi - {psi_lo}", psi_h - sp.Rational(str(psi_lo))), (f"{psi_hi} - psi", sp.Rational(str(psi_hi)) - psi_h)):
        c = prove_positive(ArbFunction.from_sympy(expr, [ds, fs]), box, max_boxes=max_boxes)
        proofs.append({"claim": f"{name} > 0 on the (d, d_fv) box", "verdict": c.verdict, "boxes": c.boxes,
                       "seconds": round(c.seconds, 4)})
    hyp = {"xi": (xi_lo, fmpq(1)), "psi": (psi_lo, psi_hi), "z0": z0}

    def s(b):
        return {k: (str(v[0]), str(v[1])) for k, v in b.items()}
    return {"ranges_m": {k: tuple(map(str, v)) for k, v in ranges.items()}, "parabolic": s(para), "hyperbolic": s(hyp),
            "proofs": proofs, "proven": all(p["verdict"] is True for p in proofs)}


def lemma3_functions() -> dict[str, ArbFunction | sp.Expr]:
    """The Lemma 3 derivative (from ``derivations.camera.radial_map``) and its factors, as Arb functions.

    Returns
    -------
    dict
        ``full``: ``dg/dr`` in ``(r, xi, psi, z0)``, exactly ``sp.diff(g, r)`` (unsimplified);
        ``full_k``: the same with ``psi = k - xi`` (coordinates ``(r, xi, k, z0)``);
        ``core``: ``xi z0^2 - z0 sqrt(r^2 + z0^2)``; ``q``: ``sqrt(r^2+z0^2)``; ``den``:
        ``xi sqrt(r^2+z0^2) - z0``; ``k``: ``xi + psi``; ``residual``: the SymPy residual of
        ``dg/dr = (xi+psi) core / (q den^2)`` (zero when the factorization is exact).
    """
    R = radial_map()
    rr, xx, pp, zz, kk = sp.symbols("r xi psi z0 k", real=True)
    sub = {r: rr, xi_unit: xx, xi: xx, psi: pp, z0: zz}
    dg = R.dg.subs(sub, simultaneous=True)
    q = sp.sqrt(rr**2 + zz**2)
    core = R.core.subs(sub, simultaneous=True)
    den = xx * q - zz
    resid = sp.simplify(dg - (xx + pp) * core / (q * den**2))
    return {"full": ArbFunction.from_sympy(dg, [rr, xx, pp, zz]),
            "full_k": ArbFunction.from_sympy(dg.subs(pp, kk - xx), [rr, xx, kk, zz]),
            "core": ArbFunction.from_sympy(core, [rr, xx, zz]), "q": ArbFunction.from_sympy(q, [rr, zz]),
            "den": ArbFunction.from_sympy(den, [rr, xx, zz]), "k": ArbFunction.from_sympy(xx + pp, [xx, pp]),
            "residual": resid, "dg": dg}


def lemma3_certificate(r_range: tuple[Number, Number] = R_RANGE, ranges: Mapping = MIRROR_RANGES, full: bool = True,
                       max_boxes: int = 1_000_000, derivative: bool = True, monotone: bool = True,
                       full_r_range: tuple[Number, Number] | None = None) -> dict:
    """Certify ``dg/dr > 0`` on the mirror-family boxes of :func:`mirror_domain`, by factors and (optionally) in full.

    Parameters
    ----------
    r_range : (lo, hi)
        Radii of the reduced space covered.
    ranges : mapping
        Mirror ranges (see :data:`MIRROR_RANGES`).
    full : bool
        Also run the branch-and-bound on the full (unsimplified) derivative.
    full_r_range : (lo, hi), optional
        Radii for the full-derivative route (default ``r_range``; a quick run uses a shorter one).
    max_boxes : int
        Budget per branch-and-bound run.
    derivative, monotone : bool
        Refinements passed to :func:`prove_positive`.

    Returns
    -------
    dict
        ``proven`` (all certificates True), ``refuted`` (some verdict False: a rigorous point with
        ``dg/dr <= 0``), ``domain`` (the family boxes), ``factor`` and ``full`` results per family,
        total ``boxes`` and ``seconds``.
    """
    t0 = time.perf_counter()
    dom = mirror_domain(ranges)
    fns = lemma3_functions()
    rlo, rhi = r_range
    flo, fhi = r_range if full_r_range is None else full_r_range
    out = {"domain": dom, "r": (str(to_fmpq(rlo)), str(to_fmpq(rhi))), "r_full": (str(to_fmpq(flo)), str(to_fmpq(fhi))),
           "factorization_exact": fns["residual"] == 0, "factor": {}, "full": {}}
    verdicts = []
    ok = dom["proven"] and out["factorization_exact"]
    boxes = sum(p["boxes"] for p in dom["proofs"])
    for fam in ("parabolic", "hyperbolic"):
        b = dom[fam]
        base = {"r": (rlo, rhi), "xi": b["xi"], "z0": b["z0"]}
        facs = {"k = xi + psi": (fns["k"], {"xi": b["xi"], "psi": b["psi"]}),
                "core = xi z0^2 - z0 sqrt(r^2+z0^2)": (fns["core"], base),
                "q = sqrt(r^2+z0^2)": (fns["q"], {"r": (rlo, rhi), "z0": b["z0"]}),
                "den = xi sqrt(r^2+z0^2) - z0": (fns["den"], base)}
        res = {}
        for name, (fn, bx) in facs.items():
            c = prove_positive(fn, bx, max_boxes=max_boxes)
            res[name] = c.to_evidence()
            ok = ok and c.verdict is True
            verdicts.append(c.verdict)
            boxes += c.boxes
        out["factor"][fam] = res
        if full:
            c = prove_positive(fns["full"], {**base, "r": (flo, fhi), "psi": b["psi"]}, max_boxes=max_boxes,
                               derivative=derivative, monotone=monotone)
            out["full"][fam] = c.to_evidence()
            ok = ok and c.verdict is True
            verdicts.append(c.verdict)
            boxes += c.boxes
    out["proven"] = bool(ok)
    out["refuted"] = any(v is False for v in verdicts)
    out["boxes"] = boxes
    out["seconds"] = time.perf_counter() - t0
    return out


# ----- Observation 6.2 (2d) -------------------------------------------------------------------------
def observation_6_2_certificate(params, max_boxes: int = 200_000, derivative: bool = True) -> dict:
    """Certify ``F(r, phi) < 0`` (Eq. (A.2)) on ``[0, phi_hi] x [0, l]`` with ``phi_hi >= phi_TS`` rigorous.

    The parameters are taken exactly (``params.exact()``: shortest decimals). ``phi_TS`` is the
    polar angle ``atan(x_end / y_end)`` of the TS/BS junction (``derivations.paths.barrier().end``),
    enclosed in Arb; ``phi_hi`` is a dyadic number above its enclosure. Since ``F < 0`` on the
    closed box, ``F_phi`` has no root in ``(0, l]`` (indeed in ``[0, l]``) for every ``phi`` in
    ``[0, phi_TS]``, the endpoints included: every positive root exceeds ``l`` (Observation 6.2 (2d)).

    Parameters
    ----------
    params : GameParameters
        The game (``l``, ``b``, ``Vp_max``, ``Ve_max``).
    max_boxes : int
        Budget of the branch-and-bound.
    derivative : bool
        Use the mean-value form and monotonicity.

    Returns
    -------
    dict
        ``proven``, ``phi_TS`` (enclosure), ``phi_hi``, the certificate and the exact parameters.
    """
    ex = params.exact()
    num = exact_substitution(ex, with_rho_v=True)
    xe, ye = (sp.nsimplify(sp.sympify(e).subs(num)) for e in barrier().end)
    xa, ya = enclosure(xe, ye)
    if not (xa > 0 and ya > 0):
        return {"proven": False, "reason": "the TS/BS junction is not in the open first quadrant"}
    phi_ts = (xa / ya).atan()
    try:
        phi_hi = dyadic_above(phi_ts, 20)   # a dyadic number rigorously above the enclosure
    except CertificateError as exc:
        return {"proven": False, "reason": f"no rigorous bound above phi_TS: {exc}"}
    pp, rr = sp.symbols("phi r", real=True)
    F = sp.expand(quartic_A2().subs(num).subs({phi: pp, r: rr}, simultaneous=True))
    fn = ArbFunction.from_sympy(-F, [pp, rr])
    c = prove_positive(fn, {"phi": (0, phi_hi), "r": (0, num[l])}, max_boxes=max_boxes, derivative=derivative,
                       monotone=derivative)
    rv_, rd_ = rho_of(ex)
    try:   # the statement's [0, phi_TS] x [0, l], phi_TS enclosed from Eq. (9) at S, independently of the set-up above
        needs = {"phi": interval(0, needed_phi_ts(rv_, rd_)), "r": ["0", str(ex["l"])]}
    except ValueError:
        needs = None
    return {"proven": c.verdict is True, "phi_TS": phi_ts.str(12, radius=True), "phi_TS_deg": float(phi_ts) * 180 / 3.141592653589793,
            "needs": needs, "covers": [{k: list(v) for k, v in c.domain.items()}],
            "phi_hi": str(phi_hi), "junction": [str(xe), str(ye)],
            "params_exact": {str(k): str(v) for k, v in num.items()}, "certificate": c.to_evidence(),
            "statement": f"-F(r, phi) > 0 for phi in [0, {phi_hi}] (contains [0, phi_TS]) and r in [0, {num[l]}]"}


# ----- Observation 6.2 (2d) by an exactly validated SOS (Putinar) certificate -------------------------
def observation_6_2_sos(params, denominator: int = 2**24) -> dict:
    """Certify ``F < 0`` on the closed sector ``r <= l``, ``0 <= phi <= phi_TS`` by an exact SOS identity.

    In Cartesian coordinates ``F = x^2((b+x)^2 + y^2) - (l(b+x) - b rho_v y)^2`` (Eq. (A.2); the
    ``lemma-10`` check proves the two forms identical). The sector is
    ``K = {x >= 0, y >= 0, t y - x >= 0, l^2 - x^2 - y^2 >= 0}`` with ``t = x_end / y_end =
    tan(phi_TS)`` when that is rational (the default parameters: ``t = 53/96``), otherwise a
    rational upper bound (``K`` then contains the sector). A Putinar certificate
    ``-F = s0 + sum_i s_i g_i`` (``g_i`` the constraints and their pairwise products of degree 2,
    ``s_i`` SOS) is found and validated exactly by :func:`~verify.prover.arb.sos_certificate`
    (cvxpy + Clarabel, rounded to rationals, the identity made exact, every Gram matrix positive
    definite by an exact rational LDL^T). Then ``-F >= s0 >= lambda_min(Q0) > 0`` on ``K``.

    Parameters
    ----------
    params : GameParameters
        The game; taken exactly (shortest decimals).
    denominator : int
        Rounding grid of the multipliers' Gram matrices.

    Returns
    -------
    dict
        ``proven``, the sector, the solver status, the smallest exact LDL pivot of each Gram matrix,
        the residual of the identity (``"0"`` when exact) and the time.
    """
    t0 = time.perf_counter()
    ex = params.exact()
    L, B_, VP, VE = (sp.Rational(str(ex[k])) for k in ("l", "b", "Vp_max", "Ve_max"))
    rho = VE / VP
    xe, ye = (sp.nsimplify(sp.sympify(e).subs({l: L, b: B_, Vp: VP, Ve: VE})) for e in barrier().end)
    if not (sp.sympify(xe).is_positive and sp.sympify(ye).is_positive):
        return {"proven": False, "reason": "the TS/BS junction is not in the open first quadrant", "seconds": time.perf_counter() - t0}
    tan_ts = sp.nsimplify(xe / ye)
    if tan_ts.is_Rational:
        t = tan_ts
    else:
        try:
            q = dyadic_above(enclosure(tan_ts)[0], 30)   # rigorously above tan(phi_TS)
        except CertificateError as exc:
            return {"proven": False, "reason": f"no rigorous bound above tan(phi_TS): {exc}",
                    "seconds": time.perf_counter() - t0}
        t = sp.Rational(int(q.p), int(q.q))
    x, y = sp.symbols("x y", real=True)
    F = sp.expand(x**2 * ((B_ + x) ** 2 + y**2) - (L * (B_ + x) - B_ * rho * y) ** 2)
    a2 = quartic_A2().subs({l: L, b: B_, rho_s: rho})
    same = sp.simplify(sp.expand_trig(polar(F.subs({x: x_s, y: y_s})) - a2)) == 0
    g_lin = [x, y, t * y - x]
    gs = [L**2 - x**2 - y**2] + g_lin + [sp.expand(a * c) for a, c in itertools.combinations(g_lin, 2)]
    B0 = [x**i * y**j for i in range(3) for j in range(3 - i)]
    B1 = [sp.Integer(1), x, y]
    sos = sos_certificate(-F, gs, [x, y], B0, B1, denominator=denominator)
    if sos["solver_status"] is None and sos["reason"].startswith("solver error"):
        return {"proven": False, "reason": sos["reason"]}
    out = {"sector": f"x >= 0, y >= 0, {t} y - x >= 0, x^2 + y^2 <= {L**2}", "t": str(t), "tan_phi_TS": str(tan_ts),
           "cartesian_form_equals_A2": bool(same),
           "solver_status": sos["solver_status"], "multipliers": [str(g) for g in gs]}
    if "identity_residual" not in sos:   # no SDP solution, or no rounding that s0 can absorb
        out.update(proven=False, reason=sos["reason"], seconds=time.perf_counter() - t0)
        return out
    ok = same and sos["validated"]
    out.update(proven=bool(ok), identity_residual=sos["identity_residual"], gram_s0_min_pivot=sos["gram_s0_min_pivot"],
               gram_multiplier_min_pivots=sos["gram_multiplier_min_pivots"], seconds=time.perf_counter() - t0,
               **({"negative_control": sos["negative_control"]} if "negative_control" in sos else {}),
               statement=(f"-F = s0 + sum s_i g_i exactly, all Gram matrices positive definite (exact LDL^T): F < 0 on {out['sector']}"
                          if ok else "validation failed"))
    return out


# ----- Observation 6.2 (2d) over a box of (rho_v, rho_d) --------------------------------------------------------
@lru_cache(maxsize=None)
def _observation_6_2_box_setup() -> dict:
    """The exact identities and the compiled ``-F`` of :func:`observation_6_2_box_certificate`, once per process."""
    v, rr = sp.symbols("v r", real=True)
    A2 = quartic_A2()
    F1 = A2.subs({l: 1, b: rho_d})
    xe, ye = (sp.sympify(e) for e in barrier().end)
    sub = {Ve: rho_v * Vp, b: rho_d * l}
    xe1, ye1 = (sp.simplify(e.subs(sub).subs({l: 1, Vp: 1})) for e in (xe, ye))
    facts = {
        "F(l r, phi; l, b = rho_d l, rho_v) = l^4 F(r, phi; 1, rho_d, rho_v) (Eq. (A.2) is homogeneous)":
            sp.expand(A2.subs({b: rho_d * l}).subs(r, l * r) - l**4 * F1) == 0,
        "the TS/BS junction scales with l and involves the speeds only through rho_v: (x, y)(S) = l (x1, y1)(rho_v, rho_d)":
            all(sp.simplify(e.subs(sub) - l * e1) == 0 for e, e1 in ((xe, xe1), (ye, ye1))),
    }
    phi_ts = sp.atan(xe1 / ye1)
    negF = -F1.subs({phi: v * phi_ts, r: rr}, simultaneous=True)
    return {"facts": facts, "junction": (str(xe1), str(ye1)),
            "-F": ArbFunction.from_sympy(negF, [v, rr, rho_v, rho_d]),
            "x_end": ArbFunction.from_sympy(xe1, [rho_v, rho_d]), "y_end": ArbFunction.from_sympy(ye1, [rho_v, rho_d])}


def observation_6_2_box_certificate(rho_v: tuple[Number, Number], rho_d: tuple[Number, Number],
                                    max_boxes: int = 50_000) -> dict:
    """Certify Observation 6.2 (2d) for every ``(rho_v, rho_d)`` in a box: ``F < 0`` on ``[0, phi_TS] x [0, l]``.

    ``l = 1`` without loss of generality: (A.2) is homogeneous of degree 4 in ``(r, l, b)`` with ``b = rho_d l``,
    and the TS/BS junction ``(x(S), y(S))`` (``derivations.paths.barrier().end``) scales with ``l`` and involves
    ``Ve, Vp`` only through ``rho_v``, so ``phi_TS`` depends on ``(rho_v, rho_d)`` only (both checked exactly).
    With ``phi = v phi_TS(rho_v, rho_d)``, ``v`` in ``[0, 1]``, the box is fixed: the proofs are
    ``x(S) > 0`` and ``y(S) > 0`` on the parameter box (the junction is in the open first quadrant, so
    ``phi_TS = atan(x(S)/y(S))`` is in ``(0, pi/2)``; ``x(S) > 0`` fails exactly where the barrier closes,
    Lemma 7) and ``-F(r, v phi_TS) > 0`` on ``[0, 1] x [0, 1] x box`` (Arb branch-and-bound over
    ``(v, r, rho_v, rho_d)``). Then for every parameter in the box and every ``phi`` in ``[0, phi_TS]`` the
    quartic ``F_phi`` has no root in ``[0, l]``: every positive root exceeds ``l``.

    Parameters
    ----------
    rho_v, rho_d : (lo, hi)
        The parameter box (exact rationals or decimals), ``0 < rho_v < 1``, ``rho_d > 0``.
    max_boxes : int
        Budget of each branch-and-bound.

    Returns
    -------
    dict
        ``proven``, ``refuted`` (a rigorous point with ``F >= 0``: ``witness``), ``reason``, ``box``,
        ``statement``, the identities, the certificates, ``boxes``, ``seconds``.
    """
    t0 = time.perf_counter()
    out = {"box": {}, "proven": False, "refuted": False, "witness": None, "boxes": 0}
    rv_b, rd_b = (tuple(to_fmpq(a) for a in v) for v in (rho_v, rho_d))
    if rv_b[0] > rv_b[1] or rd_b[0] > rd_b[1]:
        out.update(reason="not a box: lo > hi", seconds=time.perf_counter() - t0)
        return out
    out["box"] = {"rho_v": [str(rv_b[0]), str(rv_b[1])], "rho_d": [str(rd_b[0]), str(rd_b[1])], "l": "any (scaling)"}
    if not (0 < rv_b[0] and rv_b[1] < 1 and 0 < rd_b[0]):
        out.update(reason="outside the game's parameters: needs 0 < rho_v < 1 and rho_d > 0", seconds=time.perf_counter() - t0)
        return out
    setup = _observation_6_2_box_setup()
    out["identities"] = {k: bool(v) for k, v in setup["facts"].items()}
    out["junction_at_l_1"] = list(setup["junction"])
    if not all(setup["facts"].values()):
        out.update(reason="exact identities not proven", seconds=time.perf_counter() - t0)
        return out
    pbox = {"rho_v": rv_b, "rho_d": rd_b}
    proofs = {"x(S) > 0 on the box (the barrier is open, Lemma 7)": prove_positive(setup["x_end"], pbox, max_boxes=max_boxes),
              "y(S) > 0 on the box": prove_positive(setup["y_end"], pbox, max_boxes=max_boxes)}
    if all(c.verdict is True for c in proofs.values()):
        proofs["-F(r, v phi_TS) > 0 on v in [0, 1], r in [0, 1]"] = prove_positive(
            setup["-F"], {"v": (0, 1), "r": (0, 1), **pbox}, max_boxes=max_boxes)
    bad = [k for k, c in proofs.items() if c.verdict is not True]
    ok = not bad and len(proofs) == 3
    fkey = "-F(r, v phi_TS) > 0 on v in [0, 1], r in [0, 1]"
    refuted = fkey in bad and proofs[fkey].verdict is False
    if ok:
        reason = "all sub-proofs hold"
    elif bad[0].startswith("x(S)") and proofs[bad[0]].verdict is False:
        reason = f"the barrier closes inside the box (x(S) <= 0 at {proofs[bad[0]].witness}): no TS there"
    else:
        reason = "; ".join(f"{k}: {proofs[k].reason}" + (f" (witness {proofs[k].witness}, value {proofs[k].witness_value})"
                                                          if proofs[k].witness else "") for k in bad)
    box_txt = f"rho_v in [{rv_b[0]}, {rv_b[1]}], rho_d in [{rd_b[0]}, {rd_b[1]}], every l > 0"
    # the statement's domain: phi = v phi_TS over v in [0, 1], r in [0, l = 1], the asked box; what -F > 0 proved
    out["needs"] = {"v": ["0", "1"], "r": ["0", "1"], "rho_v": [str(to_fmpq(a)) for a in rho_v],
                    "rho_d": [str(to_fmpq(a)) for a in rho_d]}
    out["covers"] = {k: [{"v": ANY, "r": ANY, **{n: list(x) for n, x in c.domain.items()}}] if c.verdict is True else []
                     for k, c in proofs.items()}   # each inequality on the whole box (x(S), y(S): of the parameters only)
    out.update(proven=bool(ok), refuted=bool(refuted), reason=reason,
               witness=proofs[fkey].witness if refuted else None,
               proofs={k: c.to_evidence() for k, c in proofs.items()}, boxes=sum(c.boxes for c in proofs.values()),
               statement=f"for every {box_txt}: F(r, phi) < 0 for phi in [0, phi_TS], r in [0, l] (Observation 6.2 (2d))",
               seconds=time.perf_counter() - t0)
    return out

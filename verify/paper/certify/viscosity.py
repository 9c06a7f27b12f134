"""The synthesis violates Isaacs' equation on the universal surface, in the viscosity sense: Arb certificates.

:mod:`derivations.viscosity` proves symbolically, for all parameters with ``0 < Ve < Vp`` and ``l >= b``, that at
every ``(0, y)``, ``y > y_c``, the synthesis ``V_s`` has a convex kink with subdifferential ``{(p, c): |p| <= a}``
and that ``H(x, (p*, c)) = min_u max_v (p*, c) . f(x, u, v) + 1 > 0`` at ``p* = b c / y``: ``V_s`` is not a
viscosity supersolution of Isaacs' equation there. The certificates here re-prove that at exact parameters with
Arb, from Eq. (1) itself rather than from the closed-form maximum:

* :func:`supersolution_violation`: on an interval of ``y`` beyond ``y_c`` (at the run's parameters) or on a box of
  ``(rho_v, rho_d, y / y_c)`` (:func:`supersolution_violation_box`, the claim method asks for the box around the
  run's ratios of :func:`~verify.paper.certify.partition.parameter_box`; ``l = Vp = 1``, which loses nothing: the test is
  invariant under the scalings of length and time), by branch-and-bound: (i) ``a(y) - p*(y) > 0`` (``p*`` is in
  the subdifferential) and (ii) for each of the four vertices ``u`` of the control square,
  ``1 + (p*, c) . f(0, y, u, 0) + Ve |(p*, c)| > 0``. A linear function of ``u`` takes its minimum over the square
  at a vertex and the evader's best reply to a costate ``p`` adds ``Ve |p|`` (Eq. (8)), so (ii) is
  ``H(x, (p*, c)) > 0``; the smallest certified lower bound is the margin.
* :func:`heading_certificate`: at one state, against the evader's velocity ``e`` at an exact rational heading near
  ``psi* = atan(b / y)`` (``|e| = Ve`` exactly), ``1 + D V_s(x; f(x, u, e)) > 0`` for every ``u`` in the square,
  ``D V_s(x; w) = c w_y + a |w_x|``, by branch-and-bound over ``(u1, u2)``: whatever the pursuer does against that
  heading, ``V_s(x(t)) + t`` increases at the start, at a certified rate.

The one-sided gradient ``(a, c)`` can be replaced (``one_sided``) to test the certificates on wrong inputs: a
gradient without a kink (``a = 0``) or a synthesis whose axis value is perturbed (``c`` scaled) is not refuted.
"""
from __future__ import annotations

import math
import time
from fractions import Fraction
from typing import Mapping

import sympy as sp

from derivations.model import reduced_kinematics
from derivations.symbols import Ve, Vp, b, l, u1, u2, v1, v2, x, y
from derivations.viscosity import axis_viscosity
from verify.paper.certify.exact import exact_substitution
from verify.paper.certify.needs import axis_stretch
from verify.prover.arb import ArbFunction, prove_positive, to_fmpq
from verify.prover.record import certificate_record

__all__ = ["SUPERSOLUTION_STATEMENT", "HEADING_STATEMENT", "axis_functions", "supersolution_violation",
           "supersolution_violation_box", "heading_certificate", "exact_heading"]

METHOD = "viscosity-supersolution"

#: what :func:`supersolution_violation` proves (the certificate record's statement)
SUPERSOLUTION_STATEMENT = (
    "on the y-axis beyond y_c the synthesis V_s is not a viscosity supersolution of Isaacs' equation "
    "H(x, DV) = min_u max_v DV . f + 1 = 0: p* = (b c / y, c) is in its subdifferential (0 < b c / y < a, a the "
    "one-sided V_x at x = 0+) and H(x, p*) > 0, each of the four vertex terms 1 + p* . f(0, y, u, 0) + Ve |p*| proven "
    "positive by Arb branch-and-bound (verify/paper/certify/viscosity.py)")

#: what :func:`heading_certificate` proves
HEADING_STATEMENT = (
    "against the evader's velocity e (|e| = Ve, an exact heading psi off the axis) every pursuer control u in "
    "[-Vp, Vp]^2 gives 1 + D V_s(x; f(x, u, e)) > 0, D V_s(x; w) = c w_y + a |w_x| the one-sided directional "
    "derivative of the synthesis at the kink (Arb branch-and-bound over (u1, u2))")

_VERTICES = ((1, 1), (1, -1), (-1, -1), (-1, 1))


def _exact(params, speed=None) -> dict:
    """The game's numbers as SymPy rationals (from their shortest decimals, :meth:`GameParameters.exact`), the
    evader's speed that of ``P(speed)`` (default ``Ve_max``)."""
    return exact_substitution(params, speed)


def axis_functions(one_sided: tuple[sp.Expr, sp.Expr] | None = None) -> dict:
    """The functions of ``y`` (and ``l, b, Vp, Ve``) the certificates prove positive.

    Parameters
    ----------
    one_sided : (a, c), optional
        The one-sided gradient ``(a, c)`` of ``V_s`` at ``(0+, y)``; default the synthesis's
        (:func:`derivations.viscosity.axis_viscosity`). A test passes a wrong one.

    Returns
    -------
    dict
        ``a``, ``c``, ``p_star`` (``b c / y``), ``inside`` (name -> a function whose positivity puts ``p*`` inside
        ``[0, a)``: through the quadratic ``a`` solves, or ``a - p*`` for a replaced gradient), ``vertex`` (``(u1, u2)/Vp -> 1 + p* . f +
        Ve |p*|``, Eq. (1) at ``x = 0``, ``v1 = 0``) and ``directional`` (``1 + D V_s(x; f(x, u, e))`` in ``u1, u2`` and
        the evader's velocity ``e_1, e_2``).
    """
    A = axis_viscosity()
    a, c = one_sided if one_sided is not None else (A.a, A.c)
    k = reduced_kinematics()
    p_star = b * c / y
    fx0, fy0 = (e.subs({x: 0, v1: 0}) for e in (k.xdot, k.ydot))
    norm = sp.sqrt(p_star**2 + c**2)
    vertex = {(s1, s2): 1 + (p_star * fx0 + c * fy0).subs({u1: s1 * Vp, u2: s2 * Vp}) + Ve * norm
              for s1, s2 in _VERTICES}
    e1, e2 = sp.symbols("e_1 e_2", real=True)
    fx, fy = (e.subs({x: 0, v1: 1}).subs({sp.sin(v2): e1, sp.cos(v2): e2}) for e in (k.xdot, k.ydot))
    if one_sided is None:
        # p* < a: a is the larger root of the squared main equation Q(p) = (Vp y p / b - 1)^2 - Ve^2 (p^2 + c^2)
        # (derivations.viscosity: root_quadratic_residual, root_branch_positive), whose leading coefficient
        # (Vp y / b)^2 - Ve^2 is positive; Q(p*) < 0 puts p* strictly between the roots
        kk = Vp * y / b
        inside = {"leading coefficient (Vp y / b)^2 - Ve^2": kk**2 - Ve**2,
                  "-Q(p*)": -((kk * p_star - 1) ** 2 - Ve**2 * (p_star**2 + c**2))}
    else:
        inside = {"a - p*": a - p_star}
    return {"a": a, "c": c, "p_star": p_star, "inside": inside, "vertex": vertex,
            "directional": (1 + c * fy + a * sp.Abs(fx), (e1, e2))}


def _prove(expr: sp.Expr, var: sp.Symbol, lo, hi, max_boxes: int, gradient: bool = True):
    return prove_positive(ArbFunction.from_sympy(expr, [var], gradient=gradient), {var.name: (lo, hi)},
                          max_boxes=max_boxes)


def supersolution_violation(params, *, y_over_y_c: tuple[Fraction, Fraction] = (Fraction(1), Fraction(20)),
                            max_boxes: int = 20_000, one_sided=None, speed=None) -> dict:
    """Prove ``H(x, p*) > 0`` with ``p*`` in ``D^- V_s(x)`` at every ``x = (0, y)``, ``y / y_c`` in ``y_over_y_c``.

    Parameters
    ----------
    params : GameParameters
        The game, taken exactly (``params.exact()``); ``y_c = l Vp / Ve`` exactly (Lemma 5).
    y_over_y_c : (Fraction, Fraction)
        The interval of ``y`` in units of ``y_c``.
    max_boxes : int
        Budget of each branch-and-bound (five of them).
    one_sided : (a, c), optional
        A replacement one-sided gradient (:func:`axis_functions`).
    speed : float, optional
        The evader's speed of the partition ``P(speed)`` the synthesis is built for (default ``Ve_max``).

    Returns
    -------
    dict
        ``proven``, ``margin`` (the smallest certified lower bound of ``H(x, p*)``, a float below the true one),
        ``y`` (the exact interval), ``boxes``, ``seconds``, ``proofs`` (each branch-and-bound's
        evidence) and ``record`` (:func:`~verify.prover.record.certificate_record`, kind ``point``).
    """
    t0 = time.perf_counter()
    num = _exact(params, speed)
    F = axis_functions(one_sided)
    y_c = num[l] * num[Vp] / num[Ve]
    lo, hi = (y_c * sp.Rational(f.numerator, f.denominator) for f in y_over_y_c)
    ys = sp.Symbol("y", positive=True)
    proofs, boxes = {}, 0
    parts = {**{f"p* inside D^- V_s: {n}": e for n, e in F["inside"].items()},
             **{f"vertex u = ({s1:+d}, {s2:+d}) Vp": e for (s1, s2), e in F["vertex"].items()}}
    for name, e in parts.items():
        cert = _prove(sp.sympify(e).subs(num).subs(y, ys), ys, lo, hi, max_boxes)
        proofs[name] = cert.to_evidence()
        boxes += cert.boxes
    proven = all(p["verdict"] is True for p in proofs.values())
    vert = [p["min_lower_bound"] for n, p in proofs.items() if n.startswith("vertex")]
    margin = min(vert) if proven else None
    out = {"proven": proven, "margin": margin,
           "y": [str(lo), str(hi)], "y_over_y_c": [str(f) for f in y_over_y_c], "boxes": boxes, "proofs": proofs}
    failed = {n: (p["witness"], p["reason"]) for n, p in proofs.items() if p["verdict"] is not True}
    out["reason"] = "every part proven" if proven else f"not proven: {failed}"
    out["seconds"] = time.perf_counter() - t0
    out["record"] = certificate_record(
        METHOD, "point", SUPERSOLUTION_STATEMENT + f", at every y in [{lo}, {hi}] (y / y_c in "
        f"[{y_over_y_c[0]}, {y_over_y_c[1]}]) of P(Ve = {num[Ve]})", {"y": [str(lo), str(hi)]},
        "proven" if proven else "undecided",
        boxes=boxes, seconds=out["seconds"], proof=list(proofs.values()),
        needs={"y": axis_stretch(params.exact(), speed, y_over_y_c)},
        covers=[{"y": list(p["domain"]["y"])} for p in proofs.values()] if proven else [], margin=margin)
    return out


def supersolution_violation_box(*, rho_v=(Fraction(1, 2), Fraction(7, 10)), rho_d=(Fraction(1, 2), Fraction(1)),
                                eta=(Fraction(1), Fraction(4)), max_boxes: int = 40_000) -> dict:
    """:func:`supersolution_violation` over a box of ``(rho_v, rho_d)`` and ``eta = y / y_c``, with ``l = Vp = 1``
    (``Ve = rho_v``, ``b = rho_d``, ``y = eta / rho_v``; Eqs. (3)-(4)): kind ``parameter-box``."""
    t0 = time.perf_counter()
    F = axis_functions()
    rv, rd, et = sp.symbols("rho_v rho_d eta", positive=True)
    sub = {l: 1, Vp: 1, Ve: rv, b: rd, y: et / rv}
    box = {"rho_v": rho_v, "rho_d": rho_d, "eta": eta}
    proofs, boxes = {}, 0
    parts = {**{f"p* inside D^- V_s: {n}": e for n, e in F["inside"].items()},
             **{f"vertex u = ({s1:+d}, {s2:+d}) Vp": e for (s1, s2), e in F["vertex"].items()}}
    for name, e in parts.items():
        cert = prove_positive(ArbFunction.from_sympy(sp.sympify(e).subs(sub), [rv, rd, et]), box, max_boxes=max_boxes)
        proofs[name] = cert.to_evidence()
        boxes += cert.boxes
    proven = all(p["verdict"] is True for p in proofs.values())
    margin = min(p["min_lower_bound"] for n, p in proofs.items() if n.startswith("vertex")) if proven else None
    dom = {k: [str(to_fmpq(v[0])), str(to_fmpq(v[1]))] for k, v in box.items()}
    seconds = time.perf_counter() - t0
    record = certificate_record(
        METHOD, "parameter-box", SUPERSOLUTION_STATEMENT + " (l = Vp = 1, Ve = rho_v, b = rho_d, y = eta y_c)", dom,
        "proven" if proven else "undecided", boxes=boxes, seconds=seconds, proof=list(proofs.values()),
        needs=dom, covers=[{k: list(p["domain"][k]) for k in box} for p in proofs.values()] if proven else [],
        margin=margin)
    return {"proven": proven, "margin": margin, "domain": dom, "boxes": boxes, "seconds": seconds, "proofs": proofs,
            "record": record}


def exact_heading(psi: float, bits: int = 20) -> tuple[Fraction, Fraction]:
    """An exact unit vector ``(sin psi', cos psi')`` near ``(sin psi, cos psi)``: the rational point of the unit circle
    ``(2t/(1 + t^2), (1 - t^2)/(1 + t^2))`` at ``t``, ``tan(psi/2)`` rounded to ``2^-bits``."""
    t = Fraction(round(math.tan(psi / 2) * 2**bits), 2**bits)
    return 2 * t / (1 + t * t), (1 - t * t) / (1 + t * t)


def heading_certificate(params, y_state: float, *, psi: float | None = None, max_boxes: int = 20_000,
                        one_sided=None, floor: float = 0.0) -> dict:
    """Prove ``1 + D V_s(x; f(x, u, e)) > 0`` for every ``u`` in the square, at ``x = (0, y_state)`` (exact rational of
    the float) and the evader's velocity ``e = Ve (sin psi', cos psi')`` (:func:`exact_heading`; default
    ``psi = atan(b / y)``, the heading of :func:`derivations.viscosity.axis_viscosity`). With ``floor > 0`` the
    statement is ``1 + D V_s >= floor`` (rounded down to ``2^-30``): a caller passes a fraction of the closed-form rate
    so that the certified margin is near the true one and not only the prover's first positive lower bound.

    Returns
    -------
    dict
        ``proven``, ``margin`` (certified lower bound of ``1 + D V_s`` over the square, ``floor`` plus the prover's
        smallest lower bound), ``floor``, ``psi_deg`` (the exact heading's angle), ``y``, ``reason``, ``boxes``,
        ``seconds``, ``proof``, ``record`` (kind ``point``).
    """
    t0 = time.perf_counter()
    num = _exact(params)
    F = axis_functions(one_sided)
    yq = to_fmpq(repr(float(y_state)))
    ye = sp.Rational(int(yq.p), int(yq.q))
    if psi is None:
        psi = math.atan(float(num[b]) / float(ye))
    sn, cs = exact_heading(psi)
    expr, (e1, e2) = F["directional"]
    U1, U2 = sp.symbols("U_1 U_2", real=True)
    vp = num[Vp]
    e = sp.sympify(expr).subs({e1: num[Ve] * sp.Rational(sn.numerator, sn.denominator),
                               e2: num[Ve] * sp.Rational(cs.numerator, cs.denominator)})
    m_hat = sp.Rational(math.floor(floor * 2**30), 2**30) if floor > 0 else sp.Integer(0)
    e = e.subs(num).subs(y, ye).subs({u1: U1, u2: U2}) - m_hat
    cert = prove_positive(ArbFunction.from_sympy(e, [U1, U2], gradient=False), {"U_1": (-vp, vp), "U_2": (-vp, vp)},
                          max_boxes=max_boxes)
    proven = cert.verdict is True
    psi_exact = math.degrees(math.atan2(float(sn), float(cs)))
    seconds = time.perf_counter() - t0
    out = {"proven": proven, "margin": float(m_hat) + cert.min_lower if proven else None, "floor": str(m_hat),
           "psi_deg": psi_exact, "y": str(ye),
           "boxes": cert.boxes, "seconds": seconds, "proof": cert.to_evidence(), "reason": cert.reason or "proven"}
    out["record"] = certificate_record(
        METHOD, "point", HEADING_STATEMENT + f" (indeed >= {m_hat}), at (0, {ye}) with sin psi = {sn}, cos psi = {cs} "
        f"(psi = {psi_exact:.6g} deg)", {"u1": [str(-vp), str(vp)], "u2": [str(-vp), str(vp)], "y": str(ye)},
        "proven" if proven else "undecided", boxes=cert.boxes, seconds=seconds, proof=cert.to_evidence(),
        needs={"u1": [str(-vp), str(vp)], "u2": [str(-vp), str(vp)]},
        covers=[{"u1": list(cert.domain["U_1"]), "u2": list(cert.domain["U_2"])}] if proven else [],
        margin=out["margin"])
    return out


def closed_form_figures(params, y_state: float) -> Mapping[str, float]:
    """The closed forms of :func:`derivations.viscosity.axis_viscosity` at a state, in floats (for a method's detail):
    ``a``, ``p_star``, ``margin``, ``heading_deg``, ``pursuer_commits``."""
    A = axis_viscosity()
    num = {**_exact(params), y: sp.Rational(str(to_fmpq(repr(float(y_state)))))}
    f = {k: float(sp.N(getattr(A, k).subs(num), 17)) for k in ("a", "kink_subgradient", "margin", "heading",
                                                                  "evader_commits", "pursuer_commits")}
    return {"a": f["a"], "p_star": f["kink_subgradient"], "margin": f["margin"], "heading_deg": math.degrees(f["heading"]),
            "evader_commits": f["evader_commits"], "pursuer_commits": f["pursuer_commits"]}


__all__ += ["closed_form_figures"]

"""The reply bound (:mod:`verify.paper.certify.reply`) as a check's methods: the reply-bound witnesses of the
refutations and the certified lower bounds of the corrected statements.

*Witnesses.* :func:`reply_bound_witness` certifies that an evader on the OCP's line forces capture after a rigorous
enclosure of the claimed value (:mod:`verify.paper.certify.reply_values`), so the claimed value is not the value
(``universal-surface``, ``partition-ocp``, ``proposition-1``); :func:`witness_method` runs it on a check's refuting
states and :func:`record_witness_method` puts the result into the check's ``Outcome``.

*Certified lower bounds.* The same bound certifies what ``universal-surface-corrected`` and
``partition-ocp-corrected`` (b) state: that the value exceeds the printed one at the sampled states, and by at least
the committed line's excess up to a stated slack: :func:`value_lower_bound` proves capture after
``T_lb = L - slack (1 + L)`` (``L`` the line's bound, the smaller of the OCP's and the potential's; rounded down by
:func:`dyadic_floor`) and, where that is not proven, after the threshold itself; :func:`lower_bound_method` turns a
set of states into a method's verdict (certified only when every state is proven, and ``T_lb`` at every state where
the potential bound reaches the OCP's, :data:`TIGHT_RTOL`), and :func:`record_lower_bound_method` records it.
"""
from __future__ import annotations

import math
import time
from typing import Mapping

from flint import arb, fmpq

from verify.core import Status
from verify.prover.arb import Number, dyadic_above
from verify.prover.record import add_certificate, certificate_record
from verify.paper.certify.needs import full_turn, interval
from verify.paper.certify.reply import W_RANGE, _q, exact_direction, float_line_bound, line_capture_lower_bound
from verify.paper.certify.reply_inequality import potential_inequality_certificate

__all__ = ["reply_bound_witness", "witness_method", "record_witness_method", "WITNESS_STATEMENT", "value_lower_bound",
           "lower_bound_method", "record_lower_bound_method", "LOWER_BOUND_STATEMENT", "SLACK", "TIGHT_RTOL", "dyadic_floor"]


# ----- the witness method ----------------------------------------------------------------------------------
#: what a rigorous reply-bound witness proves (the certificate record's statement)
WITNESS_STATEMENT = ("every pursuer control (Eq. (2): |nu| + b|omega| <= Vp) captures the evader on the exact straight line "
             "E0 + Ve t u strictly after t_max, with t_max above the Arb enclosure of the claimed value: the potential "
             "bound G(t, w) = g_X(0, +y) - Vp t > 0 on [0, t_max] x [0, 63/10], X = E(t) + l (sin w, cos w), proven by "
             "Arb branch-and-bound (verify/paper/certify/reply.py), so the value exceeds the claimed one")


def reply_bound_witness(params, state: tuple[float, float], alpha: float, speed: float, claimed: arb,
                        claimed_label: str, ocp_bound: float | None = None, max_boxes: int = 20_000,
                        bits: int = 40, method: str = "reply-bound-witness") -> dict:
    """Certify that an evader on the OCP's line from ``state`` forces capture after the claimed value.

    ``t_max`` is the least multiple of ``2^-bits`` above the enclosure ``claimed`` (:func:`dyadic_above`); the
    line is the OCP's heading ``alpha`` rounded to an exact unit vector (:func:`exact_direction`). The
    witness is rigorous when :func:`line_capture_lower_bound` proves ``G > 0`` on ``[0, t_max]``: then the
    value is ``> t_max > claimed``.

    Parameters
    ----------
    params : GameParameters
        The parameters (taken exactly).
    state : (float, float)
        The evader's start in the reduced frame.
    alpha : float
        The OCP's evader heading (clockwise from ``+y``).
    speed : float
        The evader's speed.
    claimed : arb
        An enclosure of the claimed value ``V`` (or ``J``).
    claimed_label : str
        How the claimed value was enclosed (for the evidence).
    ocp_bound : float, optional
        The CasADi line bound at the state (for the evidence: the potential bound should match it).
    max_boxes, bits : int
        Budget and the rounding of ``t_max``.
    method : str
        The method name of the record.

    Returns
    -------
    dict
        ``rigorous`` (bool), ``record`` (:func:`~verify.prover.record.certificate_record`, kind ``witness``),
        ``summary`` (one line for a method's detail), ``bound`` (:meth:`LineBound.to_evidence`).
    """
    t0 = time.perf_counter()
    tm = dyadic_above(claimed, bits)
    u = exact_direction(alpha)
    E0 = (_q(state[0]), _q(state[1]))
    res = line_capture_lower_bound(params.exact(), E0, u, _q(speed), tm, max_boxes=max_boxes)
    fb = float_line_bound(params.l, params.b, params.Vp_max, float(speed), (float(state[0]), float(state[1])),
                          (float(u[0]), float(u[1])))
    secs = time.perf_counter() - t0
    ok = res.verdict == "proven"
    heading = math.degrees(math.atan2(float(u[0]), float(u[1])))
    cl = claimed.str(20, radius=True)   # enough digits that the printed ball lies below t_max (reproducible)
    summary = (f"({float(state[0]):.4g}, {float(state[1]):.4g}) on the line {heading:.4g} deg: "
               + (f"rigorous, every pursuer control captures after t_max = {float(tm):.15g} > {cl} "
                  f"(min G >= {res.min_G:.3g}, {res.boxes} boxes, {secs:.2f} s)" if ok else
                  f"undecided ({res.verdict}: {res.reason}; {res.boxes} boxes)")
               + f"; potential bound {fb:.7g}" + (f" vs the CasADi bound {ocp_bound:.7g}" if ocp_bound is not None else ""))
    rec = certificate_record(
        method, "witness", WITNESS_STATEMENT, {"t": res.domain["t"], "w": res.domain["w"]},
        "proven" if ok else "undecided", boxes=res.boxes, seconds=secs,
        # the bound must hold at every capture point of the circle, up to the claimed value's upper end
        needs={"t": interval(0, claimed), "w": full_turn()}, covers=[res.domain],
        witness={"x": E0[0], "y": E0[1], "u_x": u[0], "u_y": u[1], "speed": _q(speed)},
        claimed_value=cl, claimed_enclosure=claimed_label, t_max=str(tm), min_G_lower_bound=res.min_G,
        potential_bound_float=fb, ocp_bound=ocp_bound, reason=res.reason, bound_verdict=res.verdict)
    return {"rigorous": ok, "record": rec, "summary": summary, "bound": res.to_evidence(), "t_max": str(tm)}


def witness_method(params, candidates, *, max_boxes: int = 20_000, limit: int | None = None,
                   method: str = "reply-bound-witness") -> dict:
    """Run :func:`reply_bound_witness` on a check's refuting states, strongest first: the method's verdict.

    Parameters
    ----------
    params : GameParameters
        The parameters of the states.
    candidates : sequence of dict
        Each with ``state`` (x, y), ``alpha`` (the OCP's evader heading), ``speed``, ``claimed`` (an ``arb``
        enclosure of the claimed value, or ``None``), ``claimed_label`` and ``ocp_bound``; ``reason`` says why
        ``claimed`` is ``None``. The first is the check's own witness (its erratum's).
    max_boxes : int
        Budget of each branch-and-bound.
    limit : int, optional
        Certify at most this many candidates.
    method : str
        The method name of the records.

    Returns
    -------
    dict
        ``status`` (``"refuted"`` when at least one witness is rigorous and the key inequality of the bound is
        proven, ``"failed"`` when none is, ``"skipped"`` without candidates), ``detail``, ``records`` (one
        certificate record per candidate), ``potential_inequality`` (:func:`potential_inequality_certificate`),
        ``seconds``.
    """
    t0 = time.perf_counter()
    cands = list(candidates)[:limit] if limit is not None else list(candidates)
    ineq = potential_inequality_certificate()
    if not cands:
        return {"status": "skipped", "detail": "no refuting state to certify", "records": [],
                "potential_inequality": ineq, "seconds": round(time.perf_counter() - t0, 4)}
    records, lines, rigorous = [], [], []
    for i, c in enumerate(cands):
        if c.get("claimed") is None:
            rec = certificate_record(method, "witness", WITNESS_STATEMENT, {}, "undecided",
                                     witness={"x": _q(c["state"][0]), "y": _q(c["state"][1]), "speed": _q(c["speed"])},
                                     reason=c.get("reason") or "the claimed value has no rigorous enclosure here",
                                     ocp_bound=c.get("ocp_bound"))
            records.append(rec)
            lines.append(f"({float(c['state'][0]):.4g}, {float(c['state'][1]):.4g}): undecided, {rec['reason']}")
            continue
        try:
            w = reply_bound_witness(params, c["state"], c["alpha"], c["speed"], c["claimed"], c["claimed_label"],
                                    ocp_bound=c.get("ocp_bound"), max_boxes=max_boxes, method=method)
        except ArithmeticError as exc:   # CertificateError (a non-finite enclosure) and the like: undecided, said so
            rec = certificate_record(method, "witness", WITNESS_STATEMENT, {}, "undecided",
                                     witness={"x": _q(c["state"][0]), "y": _q(c["state"][1]), "speed": _q(c["speed"])},
                                     reason=f"{type(exc).__name__}: {exc}", ocp_bound=c.get("ocp_bound"))
            records.append(rec)
            lines.append(f"({float(c['state'][0]):.4g}, {float(c['state'][1]):.4g}): undecided, {rec['reason']}")
            continue
        records.append(w["record"])
        lines.append(w["summary"])
        if w["rigorous"]:
            rigorous.append(i)
    secs = time.perf_counter() - t0
    ineq_ok = ineq["proven"]
    boxes = sum(r["boxes"] for r in records)
    head = (f"{len(rigorous)} of {len(cands)} refuting states rigorous"
            + (" (the check's own witness among them)" if 0 in rigorous else
               f" (not the check's own witness; the first rigorous is candidate {rigorous[0] + 1})" if rigorous else "")
            + f"; {boxes} boxes, {secs:.2f} s in all; the bound's rate inequality at the control vertices "
            + ("proven" if ineq_ok else "NOT proven") + " by Arb")
    # the first rigorous witness in full, the others briefly (all of them are in the certificate records)
    first = rigorous[0] if rigorous else 0
    rest = [f"({float(c['state'][0]):.4g}, {float(c['state'][1]):.4g}) "
            + ("rigorous" if i in rigorous else "undecided") for i, c in enumerate(cands) if i != first]
    body = lines[first] + (f"; the others: {', '.join(rest)}" if rest else "")
    if rigorous and ineq_ok:
        status = "refuted"
        detail = ("rigorous: an evader committed to one exact straight line forces a capture later than the claimed "
                  "value against every pursuer control (Arb potential bound, verify/paper/certify/reply.py): " + head
                  + ". " + body)
    else:
        status = "failed"
        detail = "undecided: no rigorous witness: " + head + ". " + "; ".join(lines)
    return {"status": status, "detail": detail, "records": records, "potential_inequality": ineq,
            "seconds": round(secs, 4)}


def record_witness_method(out, w: dict, extra: Mapping | None = None) -> tuple:
    """Put :func:`witness_method`'s outcome into a check's ``Outcome``: the certificate records
    (:func:`~verify.prover.record.add_certificate`) and ``evidence["reply_bound_witness"]`` (the key inequality's
    certificate, seconds, ``extra``); return ``(status, detail)`` for the check to report under its literal method
    name (``reply-bound-witness``).

    Parameters
    ----------
    out : Outcome
        The check's outcome.
    w : dict
        :func:`witness_method`'s result.
    extra : mapping, optional
        More evidence (for example the seconds spent enclosing the claimed values).

    Returns
    -------
    tuple
        ``(Status, detail)``.
    """
    for rec in w["records"]:
        add_certificate(out.evidence, rec)
    out.evidence["reply_bound_witness"] = {"potential_inequality": w["potential_inequality"],
                                           "seconds": w["seconds"], **dict(extra or {})}
    return Status(w["status"]), w["detail"]


# ----- certified lower bounds on the value (the corrected statements) ------------------------------------------
#: the slack of the stated lower bound: the certificate proves capture after ``T_lb = L - SLACK (1 + L)`` (rounded
#: down to a multiple of ``2^-40``), ``L`` the line's bound (the smaller of the OCP's and the potential's). It is the
#: tolerance at which the corrected statements tell a line's bound from the printed value
#: (``optimal_control.BOUND_RTOL``); the boxes grow about as ``SLACK^(-1/2)`` (1e-6 costs three times as many)
SLACK = fmpq(1, 10**5)
#: the potential bound is *tight* at a state when its float value reaches the OCP's line bound to this (relative,
#: ``(1 + L)``): then ``T_lb`` is the OCP's bound up to :data:`SLACK`, and the corrected statement's "by at least
#: the line's excess" is certified up to that slack
TIGHT_RTOL = 1e-7

#: what a certified lower bound on the value states (the certificate record's statement)
LOWER_BOUND_STATEMENT = (
    "every pursuer control (Eq. (2): |nu| + b|omega| <= Vp) captures the evader on the exact straight line E0 + Ve t u "
    "strictly after t_max (the potential bound G(t, w) = g_X(0, +y) - Vp t > 0 on [0, t_max] x [0, 63/10], "
    "X = E(t) + l (sin w, cos w), proven by Arb branch-and-bound, verify/paper/certify/reply.py), so the value at E0 "
    "exceeds t_max; t_max is T_lb = L - slack (1 + L) rounded down to a multiple of 2^-40 (L the line's bound, the "
    "stated lower bound; the slack is in the record) or, where that is not proven, the threshold itself; "
    "t_max >= threshold is checked exactly")


def dyadic_floor(v: Number, bits: int) -> fmpq:
    """The largest multiple of ``2^-bits`` at or below ``v``, exactly (the counterpart of
    :func:`~verify.prover.arb.dyadic_above` for a time to prove: any rational below the bound will do).

    Parameters
    ----------
    v : number
        The value (a float is taken at its shortest decimal).
    bits : int
        Binary digits after the point.

    Returns
    -------
    fmpq
        ``floor(2^bits v) / 2^bits``.
    """
    d = 2**bits
    return fmpq(int((_q(v) * d).floor()), d)


def value_lower_bound(params, state: tuple[float, float], alpha: float, speed: float, threshold: fmpq, *,
                      line_bound: float | None = None, threshold_label: str = "", max_boxes: int = 20_000,
                      slack: fmpq = SLACK, tight_rtol: float = TIGHT_RTOL, bits: int = 40,
                      method: str = "line-beats-radial-certificate") -> dict:
    """Certify that the value at ``state`` exceeds ``threshold``, and where the bound is tight the line's bound itself.

    The evader commits to the OCP's line (heading ``alpha`` rounded to an exact unit vector,
    :func:`exact_direction`). First the stated lower bound ``T_lb = Lm - slack (1 + Lm)`` rounded down to a
    multiple of ``2^-bits``, ``Lm`` the smaller of ``line_bound`` (the OCP's) and the float potential bound
    (:func:`float_line_bound`), is tried when it lies above ``threshold``; if :func:`line_capture_lower_bound`
    proves it, the value is ``> T_lb >= threshold``. Otherwise ``threshold`` itself is tried. Proving
    ``G > 0`` on ``[0, t]`` means every pursuer control captures strictly after ``t``.

    Parameters
    ----------
    params : GameParameters
        The parameters (taken exactly).
    state : (float, float)
        The evader's start in the reduced frame.
    alpha : float
        The OCP's evader heading (clockwise from ``+y``).
    speed : float
        The evader's speed (exact at its shortest decimal).
    threshold : fmpq
        The time to exceed: the printed value exactly, or a rational above an enclosure of the claimed value.
    line_bound : float, optional
        The OCP's line bound at the state (the lower bound the corrected statement states).
    threshold_label : str
        What ``threshold`` is (for the evidence).
    max_boxes : int
        Budget of each branch-and-bound (exhausted: undecided).
    slack : fmpq
        Relative slack of ``T_lb``.
    tight_rtol : float
        The tightness tolerance (:data:`TIGHT_RTOL`).
    bits : int
        Rounding of ``T_lb``.
    method : str
        The method name of the record.

    Returns
    -------
    dict
        ``proven`` (the value exceeds ``threshold``), ``strong`` (it exceeds ``T_lb``), ``tight``, ``t_proven``
        (string or ``None``) and ``t_ok`` (the same ``fmpq``), ``T_lb``, ``record`` (:func:`~verify.prover.record.certificate_record`, kind ``point``),
        ``summary`` (one line).
    """
    t0 = time.perf_counter()
    thr = _q(threshold)
    u = exact_direction(alpha)
    E0 = (_q(state[0]), _q(state[1]))
    sp_ = _q(speed)
    ex = params.exact()
    fb = float_line_bound(params.l, params.b, params.Vp_max, float(sp_), (float(E0[0]), float(E0[1])),
                          (float(u[0]), float(u[1])))
    Lm = fb if line_bound is None or not math.isfinite(line_bound) else min(float(line_bound), fb)
    tight = line_bound is not None and math.isfinite(fb) and math.isfinite(line_bound) \
        and fb >= line_bound - tight_rtol * (1 + abs(line_bound))
    T_lb = dyadic_floor(Lm - float(slack) * (1 + abs(Lm)), bits) if math.isfinite(Lm) else None
    tries, res, t_ok = [], None, None
    for tm, level in ((T_lb, "T_lb"), (thr, "threshold")):
        if tm is None or (level == "T_lb" and not tm > thr):
            continue
        res = line_capture_lower_bound(ex, E0, u, sp_, tm, max_boxes=max_boxes)
        tries.append({"t_max": str(tm), "level": level, "verdict": res.verdict, "boxes": res.boxes,
                      "seconds": round(res.seconds, 4), "min_G_lower_bound": res.min_G, "reason": res.reason,
                      **({"negative_control": res.control} if res.control else {})})
        if res.verdict == "proven":
            t_ok = tm
            break
    secs = time.perf_counter() - t0
    ok = t_ok is not None and t_ok >= thr
    strong = ok and T_lb is not None and t_ok >= T_lb   # (T_lb <= threshold: implied by the threshold's proof)
    boxes = sum(t["boxes"] for t in tries)
    heading = math.degrees(math.atan2(float(u[0]), float(u[1])))
    where = f"({float(E0[0]):.4g}, {float(E0[1]):.4g}) on the line {heading:.4g} deg"
    if ok:
        summary = (f"{where}: proven, every pursuer control captures after {float(t_ok):.12g}"
                   + (" = T_lb" if t_ok == T_lb else f" (the threshold; T_lb = {float(T_lb):.12g} not proven)"
                      if T_lb is not None and T_lb > thr else " (the threshold)")
                   + f" > {threshold_label or float(thr)} ({boxes} boxes, {secs:.2f} s)")
    else:
        last = tries[-1] if tries else {"verdict": "undecided", "reason": "nothing to prove"}
        summary = f"{where}: undecided ({last['verdict']}: {last['reason'] or 'the bound does not reach it'}; {boxes} boxes)"
    rec = certificate_record(
        method, "point", LOWER_BOUND_STATEMENT,
        {"t": ["0", str(t_ok if ok else (tries[-1]["t_max"] if tries else thr))], "w": [str(W_RANGE[0]), str(W_RANGE[1])]},
        "proven" if ok else "undecided", boxes=boxes, seconds=secs,
        # every capture point of the circle, up to the threshold the value must exceed
        needs={"t": interval(0, thr), "w": full_turn()}, covers=[res.domain] if ok else None,
        line={"E0": [str(E0[0]), str(E0[1])], "u": [str(u[0]), str(u[1])], "speed": str(sp_)},
        threshold=str(thr), threshold_label=threshold_label, T_lb=None if T_lb is None else str(T_lb),
        t_proven=None if not ok else str(t_ok), strong=strong, tight=tight, line_bound=line_bound,
        potential_bound_float=fb, slack=str(slack), attempts=tries, proof=tries)
    return {"proven": ok, "strong": strong, "tight": tight, "t_proven": None if not ok else str(t_ok), "t_ok": t_ok,
            "T_lb": T_lb, "record": rec, "summary": summary, "seconds": secs, "boxes": boxes,
            "potential_bound": fb}


def lower_bound_method(params_of, candidates, *, what: str, max_boxes: int = 20_000, slack: fmpq = SLACK,
                       method: str = "line-beats-radial-certificate", skip_reason: str = "no state to certify") -> dict:
    """Run :func:`value_lower_bound` at every candidate state: the verdict of a lower-bound certificate method.

    Parameters
    ----------
    params_of : GameParameters or callable
        The parameters, or ``candidate -> GameParameters`` (states of several parameter sets).
    candidates : sequence of dict
        Each with ``state``, ``alpha``, ``speed``, ``threshold`` (``fmpq``, or ``None`` with ``reason``: not set
        up), ``threshold_label``, ``line_bound`` and ``label`` (the state's name in the detail).
    what : str
        What ``threshold`` is, in the detail (for example ``"(|y| - l)/(Vp - Ve)"``).
    max_boxes : int
        Budget of each branch-and-bound.
    slack : fmpq
        Relative slack of the stated lower bound ``T_lb`` (:func:`value_lower_bound`).
    method : str
        The method name of the records.
    skip_reason : str
        The detail when there is no candidate.

    Returns
    -------
    dict
        ``status`` (``"certified"`` when the value is proven to exceed the threshold at every candidate, ``T_lb``
        is proven at every tight one and the bound's key inequality is proven; ``"failed"`` when any is
        undecided, named in the detail; ``"skipped"`` without candidates), ``detail``, ``records``,
        ``potential_inequality``, ``seconds``, ``counts``.
    """
    t0 = time.perf_counter()
    cands = list(candidates)
    ineq = potential_inequality_certificate()
    if not cands:
        return {"status": "skipped", "detail": skip_reason, "records": [], "potential_inequality": ineq,
                "seconds": round(time.perf_counter() - t0, 4), "counts": {}, "slack": str(slack)}
    records, undecided, weak_only, not_tight, gaps = [], [], [], [], []
    n_strong = 0
    for c in cands:
        lab = c.get("label") or f"({float(c['state'][0]):.4g}, {float(c['state'][1]):.4g})"
        if c.get("threshold") is None:
            records.append(certificate_record(method, "point", LOWER_BOUND_STATEMENT, {}, "undecided",
                                              line={"E0": [str(_q(c["state"][0])), str(_q(c["state"][1]))]},
                                              reason=c.get("reason") or "no threshold"))
            undecided.append(f"{lab}: {c.get('reason') or 'no threshold'}")
            continue
        p = params_of(c) if callable(params_of) else params_of
        try:
            r = value_lower_bound(p, c["state"], c["alpha"], c["speed"], c["threshold"], line_bound=c.get("line_bound"),
                                  threshold_label=c.get("threshold_label", ""), max_boxes=max_boxes, slack=slack,
                                  method=method)
        except ArithmeticError as exc:   # a non-finite enclosure and the like: undecided, said so
            records.append(certificate_record(method, "point", LOWER_BOUND_STATEMENT, {}, "undecided",
                                              line={"E0": [str(_q(c["state"][0])), str(_q(c["state"][1]))]},
                                              reason=f"{type(exc).__name__}: {exc}"))
            undecided.append(f"{lab}: {type(exc).__name__}: {exc}")
            continue
        r["record"]["label"] = lab
        records.append(r["record"])
        if not r["proven"]:
            undecided.append(f"{lab}: {r['summary'].split(': ', 1)[1]}")
            continue
        n_strong += r["strong"]
        if r["tight"] and not r["strong"]:
            weak_only.append(lab)
        if not r["tight"]:
            not_tight.append(f"{lab} (potential bound {r['potential_bound']:.7g} vs the OCP's {c.get('line_bound')})")
        if r["strong"]:
            gaps.append(float(r["t_ok"] - _q(c["threshold"])))   # the certified excess over the threshold (> it)
    secs = time.perf_counter() - t0
    boxes = sum(r["boxes"] for r in records)
    proven = len(cands) - len(undecided)
    ok = not undecided and not weak_only and ineq["proven"]
    head = (f"{proven} of {len(cands)} states: every pursuer control captures the evader on the OCP's line (rounded to an "
            f"exact one) strictly after {what} (Arb potential bound, verify/paper/certify/reply.py), so the value exceeds it; "
            f"at {n_strong} the stated lower bound itself, T_lb = L - {float(slack):g} (1 + L) rounded down (L the line's "
            f"bound), is proven: the value exceeds {what} by at least the proven time minus the threshold"
            + (f" = {min(gaps):.3g} to {max(gaps):.3g}" if gaps else "")
            + f"; {boxes} boxes, {secs:.2f} s; the bound's rate inequality at the control vertices "
            + ("proven" if ineq["proven"] else "NOT proven") + " by Arb")
    if not_tight:
        head += (f"; at {len(not_tight)} the potential bound is below the OCP's line bound (not tight: T_lb from the "
                 "potential bound, so the excess is certified only up to it): " + ", ".join(not_tight[:6])
                 + (" ..." if len(not_tight) > 6 else ""))
    if weak_only:
        head += f"; T_lb not proven although the bound is tight (undecided): {', '.join(weak_only)}"
    if undecided:
        head += f"; undecided at {len(undecided)}: " + "; ".join(undecided[:6]) + (" ..." if len(undecided) > 6 else "")
    return {"status": "certified" if ok else "failed", "detail": head if ok else "undecided: " + head,
            "records": records, "potential_inequality": ineq, "seconds": round(secs, 4),
            "slack": str(slack), "counts": {"states": len(cands), "proven": proven, "T_lb_proven": n_strong,
                                            "not_tight": len(not_tight), "undecided": len(undecided)}}


def record_lower_bound_method(out, w: dict, key: str, extra: Mapping | None = None) -> tuple:
    """Put :func:`lower_bound_method`'s outcome into a check's ``Outcome``: the certificate records
    (:func:`~verify.prover.record.add_certificate`) and ``evidence[key]`` (the key inequality's certificate, counts,
    seconds, ``extra``); return ``(status, detail)`` for the check to report under its literal method name.

    Parameters
    ----------
    out : Outcome
        The check's outcome.
    w : dict
        :func:`lower_bound_method`'s result.
    key : str
        The evidence key.
    extra : mapping, optional
        More evidence.

    Returns
    -------
    tuple
        ``(Status, detail)``.
    """
    for rec in w["records"]:
        add_certificate(out.evidence, rec)
    out.evidence[key] = {"potential_inequality": w["potential_inequality"], "counts": w["counts"], "slack": w.get("slack"),
                         "seconds": w["seconds"], **dict(extra or {})}
    return Status(w["status"]), w["detail"]

"""Lemma 1, certified: the straight-line region grows as the evader slows, ``R_S(V) subset R_S(V')`` for
``V' < V`` (issue 3), by the polar description of :mod:`verify.paper.certify.partition` at every speed between.

**Lemma 1** (:func:`inclusion_range_certificate`): ``R_S(V) subset R_S(V')`` for ``V_lo <= V' < V <= V_hi``.
Write ``rho_t(phi)`` for the boundary radius of ``R_S(t)`` on the ray (``r_TS`` on ``[0, phi_TS(t)]``,
``r_B`` on ``[phi_TS(t), S(t)]``). By the polar description at every speed ``t`` in ``[V', V]``,
``R_S(t)`` meets the ray of angle ``phi`` in ``(0, S(t))`` in ``(l, rho_t(phi))`` or ``(l, rho_t(phi)]`` and is
empty beyond ``l`` on rays ``phi >= S(t)``; ``S`` decreases with the speed ((12)). It suffices that
``t -> rho_t(phi)`` strictly decreases on ``[V', V]`` for every ``phi`` in ``(0, S(V))``:

* ``r_B,t(phi) = l / cos(S(t) - phi)`` decreases ((12): ``dS/dt < 0``, ``0 < S(t) - phi < pi/2``);
* the TS of Eq. (9), extended to ``s`` in ``[s_c(t), pi/2)``, keeps (7) ``> 0`` (Arb over ``(s, t)``), so its
  radius ``r_TS,t(phi)`` is defined near ``[0, phi_TS(t)]`` and smooth in ``(t, phi)``; at fixed ``phi``
  (11) ``d r_TS,t/dt = |X| (X_s x X_t) / (X_s x X)`` with ``X_s x X = x' y - x y' > 0`` and, by (9), (10),
  ``X_s x X_t = -tau_s(s) (x + b) / sin s < 0`` (``x + b > 0``: Arb; ``tau_s, sin s > 0``): it decreases;
* so ``rho_t(phi)`` is locally strictly decreasing at every ``t`` (where ``phi = phi_TS(t0)`` both pieces
  agree and both decrease), hence strictly decreasing on the interval.

Then ``R_S(V)`` on the ray lies in ``(l, rho_V] subset (l, rho_V') subset R_S(V')``. The formulation is
infinitesimal, so its margin does not vanish as ``V' -> V``. Domain: the Arb box of speeds (``V_lo > 0``,
where (7) keeps a positive margin) and the run's ``l``, ``b``, ``Vp``, with the barrier open at ``V_hi``.
"""
from __future__ import annotations

import time
from fractions import Fraction
from functools import lru_cache

import sympy as sp

from derivations.paths import retro_path, transition_surface
from derivations.symbols import Ve, Vp, b, l, phi, rho_v, s, tau
from verify.paper.certify.needs import arc_fraction
from verify.prover.arb import ArbFunction, Number, prove_positive
from verify.paper.certify.partition import (ROTATE, STRAIGHT, _R, _barrier_identities, _boundary_radius, _box_frac, _frac,
                                            _identity_7_rhs, _key, _memo, _num, _state, _surfaces, _trig_zero, arb_region,
                                            polar_identities)

__all__ = ["inclusion_identities", "inclusion_range_certificate", "inclusion_certificate", "inclusion_box_certificate"]


@lru_cache(maxsize=None)
def inclusion_identities() -> dict[str, bool]:
    """The exact identities (9)-(12) of Lemma 1's proof (module docstring), every parameter symbolic.

    Returns
    -------
    dict
        Statement -> ``True`` when SymPy proves it, ``False`` otherwise.
    """
    X, Y = retro_path().forward
    T = transition_surface()
    taus = b * sp.cos(s) / (Vp * sp.sin(s))
    XV = [sp.diff(e.subs(tau, taus), Ve) for e in (X, Y)]
    a1, a2, b1, b2, c1, c2 = sp.symbols("a1 a2 b1 b2 c1 c2", real=True)

    def cr(u1, u2, v1, v2):
        return u1 * v2 - u2 * v1
    vec = sp.expand((a1 * b1 + a2 * b2) * cr(a1, a2, c1, c2) - (a1 * c1 + a2 * c2) * cr(a1, a2, b1, b2)
                    - (a1**2 + a2**2) * cr(b1, b2, c1, c2))
    S, Sv = sp.acos(Ve / Vp), sp.Symbol("S_", positive=True)
    rB = l / sp.cos(Sv - phi)
    return {
        "(9) at fixed s the TS point moves with the speed as dX/dVe = -tau_s(s) (sin s, cos s)":
            sp.simplify(XV[0] + taus * sp.sin(s)) == 0 and sp.simplify(XV[1] + taus * sp.cos(s)) == 0,
        "(10) x_s cos s - y_s sin s = (x + b) / sin s on the TS (so X_s x (sin s, cos s) = (x + b) / sin s)":
            _trig_zero(sp.diff(T.x, s) * sp.cos(s) - sp.diff(T.y, s) * sp.sin(s) - (T.x + b) / sp.sin(s), s),
        "(11) (a.b)(a x c) - (a.c)(a x b) = |a|^2 (b x c) for plane vectors (the radius change at fixed angle)": vec == 0,
        "(12) dS/dVe = -1/sqrt(Vp^2 - Ve^2) < 0 and d/dS [l / cos(S - phi)] = l sin(S - phi) / cos^2(S - phi)":
            sp.simplify(sp.diff(S, Ve) + 1 / sp.sqrt(Vp**2 - Ve**2)) == 0
            and sp.simplify(sp.diff(rB, Sv) - l * sp.sin(Sv - phi) / sp.cos(Sv - phi) ** 2) == 0,
    }


# ----- Lemma 1 -------------------------------------------------------------------------------------------------
def _extended_ts_certificates(L, B_, v_box: tuple, max_boxes: int, d_box: tuple | None = None) -> tuple[dict, dict]:
    """Arb over ``(u, v)`` (and ``d = rho_d`` if ``d_box``): identity (7) > 0 and ``x + b > 0`` for ``s`` in ``[s_c(v), pi/2]``.

    ``s = s_c(v) + u (pi/2 - s_c(v))``, ``v = rho_v`` (``L``, ``B_`` the lengths, or ``l = 1``, ``b = d``). Returns the
    certificates and, per inequality, the boxes it covers in the arc's coordinate ``w`` (a record's ``covers``).
    """
    u, v, d = sp.symbols("u v d", positive=True)
    bb = d if d_box is not None else _R(B_)
    ll = 1 if d_box is not None else _R(L)
    sc = sp.atan(v * bb / ll)
    sub = {l: ll, b: bb, rho_v: v}
    ss = sc + u * (sp.pi / 2 - sc)
    R = _identity_7_rhs().subs(sub).subs(s, ss)
    xb = (transition_surface().x + b).subs(sub).subs(s, ss)
    vars_ = [u, v] + ([d] if d_box is not None else [])
    box = {"u": (0, 1), "v": v_box, **({"d": d_box} if d_box is not None else {})}
    certs = {"(7) > 0 on [s_c, pi/2]": prove_positive(ArbFunction.from_sympy(R, vars_), box, max_boxes=max_boxes),
             "x + b > 0 on [s_c, pi/2]": prove_positive(ArbFunction.from_sympy(xb, vars_), box, max_boxes=max_boxes)}
    # what the (u, v) boxes cover of the statement's arc [s_c(v), pi/2], in its own coordinate (needs.arc_fraction)
    # from each proof's recorded domain (the box it ran, not the one asked for): a shrunk range shows
    covers = {k: [{"w": arc_fraction(ss, u, sp.atan(v * bb / ll), sp.pi / 2, vars_, c.domain, at=tuple(c.domain["u"])),
                   **{n: list(c.domain[n]) for n in c.domain if n != "u"}}] if c.verdict is True else []
              for k, c in certs.items()}   # each inequality is needed on the whole arc
    return certs, covers


def inclusion_range_certificate(params, v_lo: Number, v_hi: Number | None = None, *, max_boxes: int = 20_000) -> dict:
    """Certify Lemma 1, ``R_S(V) subset R_S(V')``, for every pair ``v_lo <= V' < V <= v_hi`` at the run's ``l``, ``b``, ``Vp``.

    The proof is in the module docstring: the polar description at every speed in the range (the barrier
    is open at ``v_hi``, exactly, hence below it), and the boundary radius ``rho_t(phi)`` strictly
    decreasing in ``t`` on every ray, from the exact identities (9)-(12) and two Arb inequalities over
    ``(s, t)`` in ``{s_c(t) <= s <= pi/2} x [v_lo, v_hi]``. Memoized per exact parameters within a process.

    Parameters
    ----------
    params : GameParameters
        The game (``l``, ``b``, ``Vp_max`` exactly; ``Ve_max`` is not used).
    v_lo, v_hi : number
        The speed range (``0 < v_lo < v_hi < Vp_max``); ``v_hi`` defaults to ``Ve_max``.
    max_boxes : int
        Budget of each branch-and-bound.

    Returns
    -------
    dict
        ``proven``, ``verdict``, ``reason``, ``statement``, ``domain``, ``identities``, ``certificates``,
        ``boxes``, ``seconds``, ``witness``, ``detail``, ``kind`` (``"point"``).
    """
    num = _num(params)
    lo = _frac(v_lo)
    hi = num["V"] if v_hi is None else _frac(v_hi)
    return _memo(("inclusion", _key(num), lo, hi, max_boxes), lambda: _inclusion(num, lo, hi, max_boxes, None))


def _inclusion(num, lo, hi, max_boxes, d_box, statement: str | None = None) -> dict:
    t0 = time.perf_counter()
    Vp_ = num["Vp"]
    rd_hi = num["rho_d"] if d_box is None else d_box[1]
    if not 0 < lo < hi < Vp_:
        raise ValueError(f"speeds: need 0 < v_lo < v_hi < Vp, got [{lo}, {hi}] with Vp = {Vp_}")
    dom = ({"l": str(num["l"]), "b": str(num["b"]), "Vp": str(Vp_)} if d_box is None else
           {"rho_d": [str(d_box[0]), str(d_box[1])]})
    dom.update({"Ve": [str(lo), str(hi)], "pairs": "v_lo <= Ve' < Ve <= v_hi"})
    out = {"kind": "point" if d_box is None else "parameter-box", "domain": dom, "witness": None,
           "statement": statement or (f"R_S(Ve) subset R_S(Ve') for every pair {lo} <= Ve' < Ve <= {hi}: on every ray "
                                      "the boundary radius of R_S decreases strictly with the speed")}
    corner = (hi / Vp_) ** 4 * rd_hi**2 + (hi / Vp_) ** 2
    if corner >= 1:
        out.update(proven=False, verdict="undecided", identities={}, certificates={}, boxes=0,
                   reason=(f"the barrier closes at Ve = {hi} (rho_v^4 rho_d^2 + rho_v^2 = {corner} >= 1, exact): no polar "
                           "description there"), seconds=time.perf_counter() - t0)
        out["detail"] = out["reason"]
        return out
    ids = {**polar_identities(), **_barrier_identities(), **inclusion_identities()}
    certs, covers = _extended_ts_certificates(num["l"], num["b"], (lo / Vp_, hi / Vp_), max_boxes, d_box)
    # the statement's domain: the arc [s_c(v), pi/2] (w in [0, 1]) for every speed ratio of the range (and rho_d box)
    out["needs"] = {"w": ["0", "1"], "v": [str(lo / Vp_), str(hi / Vp_)],
                    **({"d": [str(d_box[0]), str(d_box[1])]} if d_box is not None else {})}
    out["covers"] = covers
    out["identities"] = {k: ("proved" if v else "not proved") for k, v in ids.items()}
    out["certificates"] = {k: c.to_evidence() for k, c in certs.items()}
    out["boxes"] = sum(c.boxes for c in certs.values())
    ok = all(ids.values()) and all(c.verdict is True for c in certs.values())
    refuted = [k for k, c in certs.items() if c.verdict is False]
    if ok:
        verdict, reason = "proven", "every identity, the open barrier at v_hi and the Arb inequalities hold"
    elif refuted:
        c = certs[refuted[0]]
        verdict, reason = "refuted", f"{refuted[0]} fails at a rigorous point {c.witness} ({c.witness_value})"
        out["witness"] = c.witness
    else:
        verdict, reason = "undecided", "; ".join([f"{k}: {c.reason}" for k, c in certs.items() if c.verdict is not True]
                                                 + [f"not proved: {k}" for k, v in ids.items() if not v])
    out.update(proven=ok, verdict=verdict, reason=reason, seconds=time.perf_counter() - t0)
    out["detail"] = ((f"{out['statement']}. Exact: {len(ids)} SymPy identities (the polar description at every speed; "
                      "dX/dVe = -tau_s (sin s, cos s); X_s x (sin s, cos s) = (x + b)/sin s; the radius change at fixed angle "
                      "|X| (X_s x X_Ve)/(X_s x X); dS/dVe < 0 and r_B = l / cos(S - phi)), the barrier open at the top speed "
                      f"(rho_v^4 rho_d^2 + rho_v^2 = {corner} < 1); Arb over (s, Ve) with s in [s_c(Ve), pi/2]: sin^2 s (x'y - xy') > 0 "
                      f"and x + b > 0 ({out['boxes']} boxes). So r_TS and r_B at a fixed angle decrease strictly with the speed, "
                      f"the margin does not vanish as Ve' -> Ve ({out['seconds']:.2f} s)") if ok else
                     f"not proven ({verdict}): {reason}")
    return out


def inclusion_box_certificate(rho_v: tuple, rho_d: tuple, fraction_lo: Number, *, max_boxes: int = 50_000) -> dict:
    """Lemma 1 over a parameter box: for every ``(rho_v, rho_d)`` in it, every pair ``f rho_v <= rho_v' < rho_v'' <= rho_v``.

    ``f = fraction_lo``; the union of those pairs lies in ``[f rho_v_lo, rho_v_hi]``, so this is
    :func:`inclusion_range_certificate`'s proof with ``l = Vp = 1`` (scale invariance) and ``rho_d`` a box
    coordinate of the Arb inequalities; the barrier must be open at the corner ``(rho_v_hi, rho_d_hi)``.

    Parameters
    ----------
    rho_v, rho_d : (lo, hi)
        The box.
    fraction_lo : number
        The smallest speed of a pair, as a fraction of ``Ve_max`` (``0 < f < 1``).
    max_boxes : int
        Budget of each branch-and-bound.

    Returns
    -------
    dict
        As :func:`inclusion_range_certificate`, ``kind`` ``"parameter-box"`` and ``box``.
    """
    rv, rd, f = _box_frac(rho_v), _box_frac(rho_d), _frac(fraction_lo)
    if not 0 < f < 1:
        raise ValueError(f"fraction_lo must lie in (0, 1), got {f}")

    def build():
        num = {"l": Fraction(1), "b": rd[1], "Vp": Fraction(1), "V": rv[1], "rho_v": rv[1], "rho_d": rd[1]}
        st = (f"for every (rho_v, rho_d) in [{rv[0]}, {rv[1]}] x [{rd[0]}, {rd[1]}] and every pair of speed ratios "
              f"{f} rho_v <= rho_v' < rho_v'' <= rho_v: R_S(rho_v'') subset R_S(rho_v') (every l, b, Vp with these ratios)")
        c = _inclusion(num, f * rv[0], rv[1], max_boxes, rd, st)
        c["box"] = {"rho_v": [str(rv[0]), str(rv[1])], "rho_d": [str(rd[0]), str(rd[1])], "fraction_lo": str(f)}
        c["domain"] = {**c["box"], "pairs": "f rho_v <= rho_v' < rho_v'' <= rho_v for each rho_v of the box"}
        # the statement's: the arc for every speed ratio of a pair, f rho_v_lo to rho_v_hi, and every rho_d of the box
        c["needs"] = {"w": ["0", "1"], "v": [str(f * rv[0]), str(rv[1])], "d": [str(rd[0]), str(rd[1])]}
        return c
    return _memo(("inclusion-box", rv, rd, f, max_boxes), build)


def inclusion_certificate(params, V: Number, V_prime: Number, *, shrink: Number = 1, max_boxes: int = 20_000,
                          n: int = 32) -> dict:
    """Lemma 1 for one pair: is ``R_S(V)`` contained in ``shrink * R_S(V')``?

    For ``V' < V`` and ``shrink = 1`` this is :func:`inclusion_range_certificate` on ``[V', V]``. Otherwise
    (``V' > V``, or a shrunken ``R_S(V')``: not Lemma 1's statement) it searches a rigorous counterexample:
    a rational state ``Z`` with ``Z`` straight in ``P(V)`` and ``Z / shrink`` not straight in ``P(V')``, both
    decided by :func:`arb_region` (``refuted``), else ``undecided``; it never proves such a pair.

    Parameters
    ----------
    params : GameParameters
        The game (``l``, ``b``, ``Vp_max`` exactly).
    V, V_prime : number
        The two speeds, in ``(0, Vp_max)``.
    shrink : number
        Scale ``R_S(V')`` by this factor (``1``: the lemma).
    max_boxes : int
        Budget of the branch-and-bound.
    n : int
        Rays searched for a counterexample.

    Returns
    -------
    dict
        ``proven``, ``verdict``, ``reason``, ``witness`` (the state and the two regions), ``kind``, ...
    """
    num = _num(params, V)
    Vf, V2, k = _frac(V), _frac(V_prime), _frac(shrink)
    if V2 < Vf and k == 1:
        return inclusion_range_certificate(params, V2, Vf, max_boxes=max_boxes)
    if V2 == Vf and k == 1:
        return {"kind": "point", "proven": True, "verdict": "proven", "reason": "the same partition", "witness": None,
                "boxes": 0, "seconds": 0.0, "statement": "R_S(V) subset R_S(V)", "domain": {"Ve": str(Vf)}, "detail": "trivial"}
    t0 = time.perf_counter()
    num2 = _num(params, V2)
    surf = _surfaces(num)
    out = {"kind": "witness", "statement": f"R_S({Vf}) subset {k} R_S({V2})",
           "domain": {"Ve": str(Vf), "Ve'": str(V2), "shrink": str(k)}, "boxes": 0, "witness": None}
    S = surf.usable_part_angle
    for j in range(1, n + 1):
        ph = S * j / (n + 1)
        rho = _boundary_radius(surf, ph)
        for e in (2.0 ** -12, 2.0 ** -8, 2.0 ** -5, 2.0 ** -3):
            r = rho - e * (rho - float(num["l"]))
            xq, yq = _state(r, ph)
            if xq <= 0 or yq <= 0:
                continue
            a = arb_region(num, xq, yq)
            c = arb_region(num2, xq / k, yq / k)
            if a in STRAIGHT and c is not None and c not in STRAIGHT:
                out.update(proven=False, verdict="refuted", seconds=time.perf_counter() - t0,
                           witness={"x": str(xq), "y": str(yq), "region_at_Ve": "straight",
                                    "region_of_state/shrink_at_Ve'": "rotate" if c == ROTATE else str(c)},
                           reason="a state of R_S(Ve) outside the other set, both regions decided rigorously (exact + Arb)")
                out["detail"] = f"refuted (rigorous): {out['reason']}: {out['witness']}"
                return out
    out.update(proven=False, verdict="undecided", seconds=time.perf_counter() - t0,
               reason="not Lemma 1's statement, and no rigorous counterexample found on the rays searched")
    out["detail"] = out["reason"]
    return out

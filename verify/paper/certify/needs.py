"""The domains the paper's statements need, enclosed in Arb independently of the certificates (issue 27 item 2).

Each certificate record states ``needs`` (:func:`verify.prover.record.certificate_record`): the domain its statement
needs, compared exactly with what its branch-and-bound covered (:data:`verify.core.rules.DOMAIN_RULE`). The
enclosures here come from the paper's definitions and the parameters alone, by python-flint directly (not from the
SymPy set-up or the dyadic bounds a certificate derives for itself), so a certificate that proves over less than its
statement needs shows, and a fault that moves the certificate's own bounds does not move these:

* ``S = acos(rho_v)`` (the usable part's end, Lemma 7), ``s_c = atan(rho_v rho_d)`` (the TS end on the y-axis,
  Lemma 5/Eq. (9) at ``x(s_c) = 0``);
* ``phi_TS = atan(x(S) / y(S))`` with ``x, y`` of Eq. (9) at ``s = S`` in closed form (``cos S = rho_v``);
* the full turn ``[0, 2 pi]``;
* a stretch of the y-axis in units of ``y_c = l Vp / Ve`` (Lemma 5), in exact rationals.

Balls are written ``"[m +/- r]"`` (:func:`verify.core.domains.endpoint` reads them on the sound side).
"""
from __future__ import annotations

from fractions import Fraction
from typing import Any, Mapping

import sympy as sp
from flint import arb, fmpq

__all__ = ["ball", "full_turn", "ts_arc", "phi_ts", "rho_of", "boxes_of", "interval", "arc_fraction", "axis_stretch"]


def _arb(q: Any) -> arb:
    q = Fraction(str(q)) if not isinstance(q, (Fraction, int)) else Fraction(q)
    return arb(fmpq(q.numerator, q.denominator))


def ball(x: arb) -> str:
    """``x`` as an Arb ball string ``"[m +/- r]"`` (its enclosure; an exact ``x`` is written exactly)."""
    return x.str(20, radius=True) if x.rad() != 0 else x.str(20, radius=True).strip("[]")


def interval(lo: Any, hi: Any) -> list[str]:
    """``[lo, hi]`` as endpoint strings (exact rationals as ``p/q``, balls as :func:`ball`)."""
    return [ball(v) if isinstance(v, arb) else str(v) for v in (lo, hi)]


def rho_of(params_exact: Mapping[str, Any]) -> tuple[Fraction, Fraction]:
    """``(rho_v, rho_d) = (Ve / Vp, b / l)`` exactly from ``GameParameters.exact()`` (or any mapping with ``l``,
    ``b``, ``Vp_max``, ``Ve_max``)."""
    ex = {k: Fraction(str(v)) for k, v in params_exact.items() if k in ("l", "b", "Vp_max", "Ve_max")}
    return ex["Ve_max"] / ex["Vp_max"], ex["b"] / ex["l"]


def axis_stretch(params_exact: Mapping[str, Any], speed: Any, y_over_y_c: tuple[Any, Any]) -> list[str]:
    """``[f0 y_c, f1 y_c]`` with ``y_c = l Vp / Ve`` (Lemma 5), exactly, from ``GameParameters.exact()`` and the
    evader's speed (its shortest decimal; ``None``: ``Ve_max``)."""
    ex = {k: Fraction(str(v)) for k, v in params_exact.items() if k in ("l", "Vp_max", "Ve_max")}
    ve = ex["Ve_max"] if speed is None else Fraction(repr(float(speed)))
    y_c = ex["l"] * ex["Vp_max"] / ve
    return interval(*(y_c * Fraction(str(f)) for f in y_over_y_c))


def full_turn() -> list[str]:
    """The full circle ``[0, 2 pi]`` of a capture-circle angle."""
    return interval(0, 2 * arb.pi())


def ts_arc(rho_v: Any, rho_d: Any) -> list[str]:
    """The TS arc of Eq. (9), ``[s_c, S] = [atan(rho_v rho_d), acos(rho_v)]``, enclosed."""
    rv, rd = _arb(rho_v), _arb(rho_d)
    return interval((rv * rd).atan(), rv.acos())


def phi_ts(rho_v: Any, rho_d: Any) -> arb:
    """``phi_TS``, the polar angle of the TS/BS junction ``X(S)``, with ``l = 1`` (the angle does not scale).

    At ``s = S``: ``cos S = rho_v``, ``sin S = sqrt(1 - rho_v^2)``, so Eq. (9) gives
    ``x(S) = sin S - rho_d rho_v^2`` and ``y(S) = (x(S) + rho_d) cos S / sin S``; ``phi_TS = atan(x(S)/y(S))``
    (the junction in the open first quadrant; a ball that is not positive there raises ``ValueError``).
    """
    rv, rd = _arb(rho_v), _arb(rho_d)
    sn = (1 - rv * rv).sqrt()
    x = sn - rd * rv * rv
    y = (x + rd) * rv / sn
    if not (x > 0 and y > 0):
        raise ValueError("the TS/BS junction is not in the open first quadrant: no phi_TS")
    return (x / y).atan()


def boxes_of(proofs: Mapping[str, Mapping[str, Any]], keys=None, rename: Mapping[str, str] | None = None) -> list[dict]:
    """The boxes the branch-and-bounds of ``proofs`` proved (each evidence's ``domain``, as the prover ran it), for a
    record's ``covers``.

    Parameters
    ----------
    proofs : mapping
        Sub-proof name -> :meth:`verify.prover.arb.Certificate.to_evidence` (with ``verdict`` and ``domain``).
    keys : iterable of str, optional
        The sub-proofs whose boxes carry the statement (default: all). Only those proven count.
    rename : mapping, optional
        Variable renames (the prover's coordinate name -> the record's).

    Returns
    -------
    list of dict
        ``name -> [lo, hi]`` per proven box.
    """
    rename = rename or {}
    out = []
    for k in (proofs if keys is None else keys):
        c = proofs.get(k) or {}
        if c.get("verdict") is True and isinstance(c.get("domain"), Mapping):
            out.append({rename.get(n, n): [str(v[0]), str(v[1])] for n, v in c["domain"].items()})
    return out


def arc_fraction(s_of_u: sp.Expr, u: sp.Symbol, start: sp.Expr, end: sp.Expr, variables, box: Mapping[str, Any],
                 at: tuple = (0, 1)) -> list[str]:
    """The part of the statement's arc ``[start, end]`` that a certificate's ``u`` in ``at`` covers, in the arc's own
    coordinate ``w = (s - start) / (end - start)``: ``[w(s_of_u(at[0])), w(s_of_u(at[1]))]``.

    ``s_of_u`` is the substitution the certificate's branch-and-bound ran (its own set-up); ``start`` and ``end`` are
    the statement's, written by the caller from the paper's definitions. Each end is exact when it simplifies to a
    rational number (``at`` itself for a correct set-up), else the Arb enclosure of its range over ``box``
    (``name -> (lo, hi)``, the certificate's other coordinates), a ball the domain rule reads inward. ``w`` is
    continuous in ``u``, so the image of ``at`` contains the interval between the two ends (and a reversed pair is
    an empty box, which covers nothing).
    """
    out = []
    for k in at:
        w = (s_of_u.subs(u, sp.Rational(str(k))) - start) / (end - start)
        if not w.is_Rational:
            w = sp.cancel(sp.expand(w))
        if w.is_Rational:
            out.append(str(w))
            continue
        from verify.prover.arb import ArbFunction   # deferred: the prover compiles SymPy
        balls = [_arb(box[str(x)][0]).union(_arb(box[str(x)][1])) for x in variables]
        val = ArbFunction.from_sympy(w, list(variables), gradient=False).value(*balls)
        out.append(val.str(20, radius=True) if val.is_finite() else "unbounded")   # unreadable: covers nothing
    return out

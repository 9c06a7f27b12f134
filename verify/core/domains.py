"""Exact containment of domains: does what a certificate proved cover what its statement needs (issue 27)?

Paper-neutral (``verify.core``). A certificate record (:class:`~verify.core.evidence.CertificateRecord`) may carry
``needs``, the domain its statement needs (``name -> [lo, hi]``), computed by its producer independently of the
certificate's own set-up, and ``covers``, the boxes its branch-and-bound actually proved (a union where the proof is
piecewise; without it the record's ``domain`` is the one box). :func:`uncovered` decides, exactly, whether the union
contains the needed box; :func:`domain_problems` says so for one record (the rule is
:data:`verify.core.rules.DOMAIN_RULE`).

An endpoint is an exact rational or decimal (``"1/8"``, ``"6.3"``, ``"1e-3"``; read by :class:`fractions.Fraction`)
or an Arb ball ``"[m +/- r]"``. A ball is read on the side that makes a pass sound: a needed lower end at ``m - r``
and a needed upper end at ``m + r`` (the need widened), a proven lower end at ``m + r`` and a proven upper end at
``m - r`` (the proof narrowed). No float enters.
"""
from __future__ import annotations

import re
from fractions import Fraction
from typing import Any, Mapping, Sequence

__all__ = ["ANY", "endpoint", "uncovered", "domain_problems", "describe_cell"]

#: a proven box's value for a variable its inequality does not involve (it holds for every value of it)
ANY = "any"

_BALL = re.compile(r"^\[\s*(\S*?)\s*\+/-\s*([^\s\]]+)\s*\]$")


def endpoint(text: Any, side: str) -> Fraction:
    """The exact rational an endpoint string stands for, read toward ``side``.

    Parameters
    ----------
    text : str
        An exact rational or decimal, or an Arb ball ``"[m +/- r]"`` (``"[+/- r]"``: ``m = 0``).
    side : {"down", "up"}
        For a ball: ``m - r`` (``"down"``) or ``m + r`` (``"up"``); an exact number is itself either way.

    Returns
    -------
    fractions.Fraction

    Raises
    ------
    ValueError
        When ``text`` is not such a string (a float, ``"inf"``, words).
    """
    if side not in ("down", "up"):
        raise ValueError(f"side must be 'down' or 'up', not {side!r}")
    if not isinstance(text, str):
        raise ValueError(f"an endpoint must be a string, not {type(text).__name__} {text!r}")
    s = text.strip()
    m = _BALL.match(s)
    if m:
        mid = Fraction(m.group(1)) if m.group(1) else Fraction(0)
        rad = Fraction(m.group(2))
        if rad < 0:
            raise ValueError(f"negative radius in {text!r}")
        return mid - rad if side == "down" else mid + rad
    try:
        return Fraction(s)
    except (ValueError, ZeroDivisionError) as exc:
        raise ValueError(f"not an exact number or an Arb ball: {text!r}") from exc


def _interval(v: Any, proven: bool) -> tuple[Fraction, Fraction]:
    if isinstance(v, str):
        v = [v, v]
    if not (isinstance(v, (list, tuple)) and len(v) == 2):
        raise ValueError(f"an interval must be [lo, hi] or one value, not {v!r}")
    # a need is widened, a proof narrowed: a pass is then sound whatever the balls' radii
    return (endpoint(v[0], "up" if proven else "down"), endpoint(v[1], "down" if proven else "up"))


def uncovered(needs: Mapping[str, Any], boxes: Sequence[Mapping[str, Any]]) -> dict[str, tuple] | None:
    """A part of the needed box that no proven box covers, or ``None`` when their union contains it.

    Decided exactly. The boxes are closed; their union is closed, so it contains the needed box when it contains
    every open cell of the grid their endpoints cut it into (and every point of a degenerate coordinate). A proven
    box that does not name a needed variable covers nothing (it does not say where it holds); the variables of a
    box the need does not name are not judged.

    Parameters
    ----------
    needs : mapping
        ``name -> [lo, hi]`` (or one value: a point), endpoint strings (:func:`endpoint`).
    boxes : sequence of mapping
        The proven boxes, ``name -> [lo, hi]`` or ``name -> value``, or ``name -> "any"`` (:data:`ANY`: the proven
        inequality does not involve that variable).

    Returns
    -------
    dict or None
        ``name -> (a, b, closed)``: the uncovered cell, ``a < b`` an open interval (``closed`` False) or ``a == b`` a
        point (``closed`` True), as Fractions; ``None`` when covered.

    Raises
    ------
    ValueError
        When a needed endpoint is unreadable or the need is empty (``lo > hi``): a need that cannot be read is not
        met (the caller reports it).
    """
    need = {k: _interval(v, proven=False) for k, v in needs.items()}
    for k, (a, b) in need.items():
        if a > b:
            raise ValueError(f"the need for {k} is empty: [{needs[k][0]}, {needs[k][1]}]")
    proven = []
    for bx in boxes:
        try:   # "any": the proven inequality does not involve the variable, so it holds for each of its values
            iv = {k: need[k] if bx[k] == ANY else _interval(bx[k], proven=True) for k in need if k in bx}
        except ValueError:
            continue   # an unreadable proven box covers nothing
        if len(iv) == len(need) and all(lo <= hi for lo, hi in iv.values()):
            proven.append(iv)
    return _uncovered(list(need), need, proven)


def _uncovered(names: list[str], need: dict, boxes: list[dict]) -> dict | None:
    if not names:
        return None if boxes else {}
    x, rest = names[0], names[1:]
    a, b = need[x]
    if a == b:
        here = [bx for bx in boxes if bx[x][0] <= a <= bx[x][1]]
        cell = _uncovered(rest, need, here)
        return None if cell is None else {x: (a, a, True), **cell}
    cuts = sorted({a, b} | {e for bx in boxes for e in bx[x] if a < e < b})
    for p, q in zip(cuts, cuts[1:]):
        # every box's x-range contains [p, q] or misses (p, q): the cuts include all its ends inside (a, b)
        cell = _uncovered(rest, need, [bx for bx in boxes if bx[x][0] <= p and bx[x][1] >= q])
        if cell is not None:
            return {x: (p, q, False), **cell}
    return None


def _show(q: Fraction) -> str:
    return str(q) if q.denominator == 1 or len(str(q)) <= 12 else f"{float(q):.10g}"


def describe_cell(cell: Mapping[str, tuple]) -> str:
    """An uncovered cell (:func:`uncovered`) in words: ``u in (1/8, 1/4), t in (1/2, 1)`` (long rationals shown to
    10 digits, with the width when they hide it; the decision was exact)."""
    def part(k, a, b, closed):
        if closed:
            return f"{k} = {_show(a)}"
        width = "" if _show(a) != _show(b) else f" (width {float(b - a):.3g})"
        return f"{k} in ({_show(a)}, {_show(b)}){width}"
    return ", ".join(part(k, *v) for k, v in cell.items())


def domain_problems(certificate: Mapping[str, Any]) -> list[str]:
    """Why a certificate record's proven domain falls short of its ``needs`` (empty when it does not, or when the
    record is not ``proven`` or states no ``needs``; a witness whose rigor rests on a proof over a domain states it too).

    The proven domain is ``covers`` (the union of the boxes the branch-and-bound proved) when present, else the
    record's ``domain``. A certificate made of several inequalities states ``covers`` as ``part -> boxes``: each part
    must cover the need on its own (a union across different inequalities proves none of them there).

    Parameters
    ----------
    certificate : mapping
        The JSON form of a :class:`~verify.core.evidence.CertificateRecord`.

    Returns
    -------
    list of str
        One message per shortfall, naming the variable(s) and the uncovered part.
    """
    needs = certificate.get("needs")
    if certificate.get("verdict") != "proven" or not needs:
        return []
    covers = certificate.get("covers")
    parts = (dict(covers) if isinstance(covers, Mapping) else
             {"": covers if covers is not None else [certificate.get("domain") or {}]})
    want = "; ".join(f"{k} in [{v[0]}, {v[1]}]" if isinstance(v, (list, tuple)) else f"{k} = {v}"
                     for k, v in needs.items())
    if not parts:   # a proof of no part proves nothing of what is needed
        return [f"proves a smaller domain than its statement needs: its covers name no part (needs {want})"]
    out = []
    for part, boxes in parts.items():
        of = f" (its part {part!r})" if part else ""
        boxes = list(boxes or ())
        try:
            cell = uncovered(needs, boxes)
        except ValueError as exc:
            out.append(f"its needed domain cannot be read{of} ({exc})")
            continue
        if cell is None:
            continue
        missing = [k for k in needs if not any(k in bx for bx in boxes)]
        if missing and boxes:
            out.append(f"its proven domain{of} does not state {', '.join(missing)} (needs {want})")
        else:
            out.append(f"proves a smaller domain than its statement needs{of}: {describe_cell(cell) or 'all'} is not "
                       f"covered (needs {want}; proven on {len(boxes)} box(es))")
    return out

"""Helpers shared by the claim checks: turn comparisons and symbolic facts into methods and evidence."""
from __future__ import annotations

from typing import Iterable

import sympy as sp

from derivations.compare import Comparison, comparison_control, zero, zero_control
from verify.paper.params import GameParameters
from verify.core import Erratum, Outcome, Status


def witness_float(v: float) -> str:
    """A witness coordinate as printed in an erratum or a method's detail: the shortest decimal that reads back as the
    same float (``repr``), so that re-evaluating the printed state gives the quoted figure (issue 28, item 6; rounded
    to 4 or 6 digits, a steep value function moves the quoted bound in its 4th digit)."""
    return repr(float(v))


def add_comparisons(out: Outcome, comparisons: Iterable[Comparison], key: str = "printed_vs_derived") -> list[Comparison]:
    """Record comparisons in the evidence and their errata in the outcome; return them."""
    comparisons = list(comparisons)
    out.evidence.setdefault(key, []).extend(c.evidence() for c in comparisons)
    out.evidence.setdefault("negative_controls", {})["printed-vs-derived"] = comparison_control()
    for c in comparisons:
        if c.erratum is not None:
            out.errata.append(Erratum.from_dict(c.erratum))
    return comparisons


def identity_method(out: Outcome, name: str, comparisons: Iterable[Comparison], what: str) -> Status:
    """One method deciding that printed formulas which *are* the claim equal the derived ones.

    All identical (proved) -> ``certified``; any proven different -> ``refuted`` (the witness
    is in the evidence); otherwise ``failed`` (undecided — never passed).
    """
    comparisons = list(comparisons)
    bad = [c.name for c in comparisons if c.verdict is False]
    open_ = [c.name for c in comparisons if c.verdict is None]
    if bad:
        st, detail = Status.REFUTED, f"{what}: printed differs from derived for {', '.join(bad)} (witness in evidence)"
    elif open_:
        st, detail = Status.FAILED, f"{what}: SymPy could not decide {', '.join(open_)}"
    else:
        st, detail = Status.CERTIFIED, f"{what}: {len(comparisons)} printed formula(s) identical to the derived ones (SymPy, exact)"
        record_zero_control(out)
    out.method(name, st, detail)
    return st


def record_zero_control(out: Outcome) -> None:
    """Put the identity prover's negative control in the evidence (:func:`derivations.compare.zero_control`: it
    raises, making the claim ``error``, if the rule proves a non-identity zero)."""
    out.evidence.setdefault("negative_controls", {})["identity-prover"] = zero_control()


def facts_method(out: Outcome, name: str, facts: dict[str, bool | None], what: str) -> Status:
    """One method from named exact facts (each ``True`` proved, ``False`` disproved, ``None`` undecided)."""
    out.evidence.setdefault("facts", {}).update({k: {True: "proved", False: "disproved", None: "undecided"}[v]
                                                 for k, v in facts.items()})
    bad = [k for k, v in facts.items() if v is False]
    open_ = [k for k, v in facts.items() if v is None]
    if bad:
        st, detail = Status.REFUTED, f"{what}: disproved: {'; '.join(bad)}"
    elif open_:
        st, detail = Status.FAILED, f"{what}: undecided: {'; '.join(open_)}"
    else:
        st, detail = Status.CERTIFIED, f"{what}: {len(facts)} exact fact(s) proved"
        record_zero_control(out)
    out.method(name, st, detail)
    return st


def is_zero(expr) -> bool | None:
    """``True`` if proved identically zero, ``None`` otherwise (a failed simplification proves nothing)."""
    return True if zero(expr) else None


def tex(expr) -> str:
    """LaTeX for the report."""
    return sp.latex(expr)


def nonnegative_sum(expr, terms, hypotheses=()) -> bool | None:
    """Prove ``expr >= 0`` by the exact identity ``expr = sum(terms)`` with each term non-negative.

    A term is accepted when SymPy's assumptions show it non-negative, or when it is a
    non-negative multiple of one of ``hypotheses`` (constraints of the problem known to be
    non-negative, e.g. ``Ve - v1`` for ``v1 <= Ve``).
    """
    if not zero(sp.expand(expr - sum(terms))):
        return None
    hyp = [sp.sympify(h) for h in hypotheses]
    for term in terms:
        if term.is_nonnegative:
            continue
        if any(sp.cancel(term / h).is_nonnegative for h in hyp):
            continue
        return None
    return True


def variant_parameters(p: GameParameters, more: bool = False) -> list[GameParameters]:
    """The paper's parameters and two others with the barrier open (a narrow and a wide robot).

    ``more`` (the thorough run) adds two more: a slow evader and a wide robot against a fast one.
    """
    out = [p]
    fracs = ((0.4, 0.75), (1.0, 0.5)) + (((0.6, 0.3), (0.9, 0.7)) if more else ())
    for b_frac, v_frac in fracs:
        q = GameParameters(l=p.l, b=b_frac * p.l, Vp_max=p.Vp_max, Ve_max=v_frac * p.Vp_max,
                           Ve=0.5 * v_frac * p.Vp_max, q1=p.q1)
        if not q.barrier_closes:
            out.append(q)
    return out

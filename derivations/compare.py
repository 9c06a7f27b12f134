"""Printed versus derived: decide whether two expressions are identical, exactly.

:func:`identical` returns ``True`` only when SymPy reduces the difference to zero (a
proof); ``False`` only with a witness point at which the difference is certainly
non-zero (evaluated with 50 significant digits, far above the rounding error);
``None`` when neither could be shown (the caller must report ``failed``, never pass).
:func:`compare` wraps that into an errata entry of ``CLAIMS.md``'s shape.
"""
from __future__ import annotations

import random
from dataclasses import dataclass, field
from typing import Any, Mapping

import sympy as sp

__all__ = ["Comparison", "identical", "compare", "zero", "zero_control", "comparison_control", "ZeroControlError"]

_DIGITS = 50
_NONZERO = sp.Float("1e-30")


def _simplifiers():
    yield lambda e: sp.expand(e)
    yield lambda e: sp.cancel(sp.together(e))
    yield lambda e: sp.simplify(e)
    yield lambda e: sp.simplify(sp.expand_trig(sp.trigsimp(e)))
    yield lambda e: sp.simplify(sp.radsimp(sp.expand(e)))


def _zero(expr: sp.Expr) -> bool:
    expr = sp.sympify(expr)
    if expr == 0:
        return True
    for f in _simplifiers():
        try:
            if f(expr) == 0:
                return True
        except Exception:  # a simplifier that fails proves nothing
            continue
    return False


class ZeroControlError(RuntimeError):
    """The negative control of :func:`zero` failed: it proved a non-identity zero (the decision rule is broken)."""


_x = sp.Symbol("x", real=True)
_p = sp.Symbol("p", positive=True)
#: non-identities one term away from identities: a correct :func:`zero` proves none of them
_CONTROLS = (
    ("sin(x)^2 + cos(x)^2 - 1 + 2^-30", sp.sin(_x) ** 2 + sp.cos(_x) ** 2 - 1 + sp.Rational(1, 2 ** 30)),
    ("(x + 1)^2 - x^2 - 2x - 1 + 2^-30 x", (_x + 1) ** 2 - _x ** 2 - 2 * _x - 1 + _x / 2 ** 30),
    ("sqrt(x^2) - x, x real (false for x < 0)", sp.sqrt(_x ** 2) - _x),
    ("acos(p/(p+1)) - atan(sqrt(2p+1)/p) + 2^-30", sp.acos(_p / (_p + 1)) - sp.atan(sp.sqrt(2 * _p + 1) / _p)
     + sp.Rational(1, 2 ** 30)),
)
_CONTROL_RESULT: dict | None = None


def zero_control() -> dict:
    """The negative control of every identity proof: :func:`zero` must prove none of :data:`_CONTROLS`.

    Run once per process (memoized); returns ``{"controls": [...], "passed": True}`` with the rule's positive
    control (``sin^2 + cos^2 - 1`` proved zero) beside them; raises :class:`ZeroControlError` when a control is
    proved zero or the positive control is not.
    """
    global _CONTROL_RESULT
    if _CONTROL_RESULT is None:
        import time
        t0 = time.perf_counter()
        proved = [name for name, e in _CONTROLS if _zero(e)]
        positive = _zero(sp.sin(_x) ** 2 + sp.cos(_x) ** 2 - 1)
        if proved or not positive:
            raise ZeroControlError("the identity prover's negative control failed: "
                                   + (f"it proved {'; '.join(proved)} zero" if proved else
                                      "it did not prove sin(x)^2 + cos(x)^2 - 1 zero"))
        _CONTROL_RESULT = {"controls": [name for name, _ in _CONTROLS], "proved": [], "positive_control": True,
                           "passed": True, "seconds_once": round(time.perf_counter() - t0, 4)}
    return dict(_CONTROL_RESULT)


def zero(expr: sp.Expr) -> bool:
    """True if SymPy proves ``expr == 0`` identically (under the symbols' assumptions).

    The first proof in a process runs :func:`zero_control` (a broken rule raises :class:`ZeroControlError`).
    """
    if not _zero(expr):
        return False
    zero_control()
    return True


def _sample_point(symbols, domain: Mapping[sp.Symbol, tuple[float, float]], rng: random.Random):
    point = {}
    for sym in symbols:
        lo, hi = domain.get(sym, (0.2, 1.9) if sym.is_positive else (-1.9, -0.2) if sym.is_negative else (-1.9, 1.9))
        point[sym] = sp.Rational(round(rng.uniform(lo, hi), 4)).limit_denominator(10**4)
    return point


_COMPARISON_CONTROL: dict | None = None


def comparison_control() -> dict:
    """The negative and positive controls of :func:`identical` (once per process, memoized): a misprint one term
    away (``x^2 + x / 1000`` against ``x^2``) must get a witness where the two differ, an identity
    (``sin^2 + cos^2`` against 1) must be proved, and a difference below the witness threshold
    (``x^2 + 10^-40 x`` against ``x^2``) must get no witness. Raises :class:`ZeroControlError` otherwise."""
    global _COMPARISON_CONTROL
    if _COMPARISON_CONTROL is None:
        _COMPARISON_CONTROL = {}   # set before the runs: they call identical() themselves
        x = sp.Symbol("x", real=True)
        checks = []
        v, w = identical(x ** 2 + x / 1000, x ** 2)
        checks.append(("a misprint gets a witness where the sides differ",
                       v is False and w is not None and abs(sp.Float(w["difference"])) > _NONZERO))
        checks.append(("an identity is proved", identical(sp.sin(x) ** 2 + sp.cos(x) ** 2, 1)[0] is True))
        checks.append(("no witness below the threshold", identical(x ** 2 + x / sp.Integer(10) ** 40, x ** 2)[1] is None))
        bad = [name for name, ok in checks if not ok]
        if bad:
            _COMPARISON_CONTROL = None
            raise ZeroControlError("the printed-versus-derived rule's control failed: " + "; ".join(bad))
        _COMPARISON_CONTROL = {"controls": [name for name, _ in checks], "passed": True}
    return dict(_COMPARISON_CONTROL)


def identical(a, b, domain: Mapping[sp.Symbol, tuple[float, float]] | None = None, trials: int = 12,
              seed: int = 7) -> tuple[bool | None, dict[str, Any] | None]:
    """Decide ``a == b`` identically; returns ``(verdict, witness)``.

    ``domain`` maps symbols to the intervals where the identity is meant to hold
    (defaults: by the symbol's sign assumption). The witness, when ``a != b``, records
    the rational point and both sides' values. The first call in a process runs :func:`comparison_control`.
    """
    if _COMPARISON_CONTROL is None:
        comparison_control()
    a, b = sp.sympify(a), sp.sympify(b)
    diff = a - b
    if zero(diff):
        return True, None
    rng = random.Random(seed)
    syms = sorted(diff.free_symbols, key=str)
    for _ in range(trials):
        pt = _sample_point(syms, domain or {}, rng)
        try:
            va, vb = a.subs(pt).evalf(_DIGITS), b.subs(pt).evalf(_DIGITS)
            dv = sp.N(va - vb, _DIGITS)
        except (TypeError, ValueError, ZeroDivisionError):
            continue
        if dv.is_real is False or not dv.is_finite:
            continue
        if abs(dv) > _NONZERO:
            return False, {"point": {str(k): str(v) for k, v in pt.items()},
                           "printed_value": str(sp.N(va, 15)), "derived_value": str(sp.N(vb, 15)),
                           "difference": str(sp.N(dv, 15))}
    return None, None


@dataclass
class Comparison:
    """One printed formula held against its derived twin."""

    name: str
    location: str
    printed: sp.Expr
    derived: sp.Expr
    verdict: bool | None
    witness: dict[str, Any] | None = None
    erratum: dict[str, Any] | None = field(default=None)

    def evidence(self) -> dict[str, Any]:
        """JSON-ready summary for a claim's evidence."""
        return {"name": self.name, "location": self.location,
                "identical": {True: "yes (symbolic proof)", False: "no", None: "undecided"}[self.verdict],
                "printed": str(self.printed), "derived": str(self.derived),
                **({"witness": self.witness} if self.witness else {})}


def compare(name: str, printed, derived, *, location: str, kind_if_different: str, detail: str,
            claim: str | None = None, domain=None) -> Comparison:
    """Compare a printed formula with the derived one; a proven difference yields an erratum.

    ``kind_if_different`` is the consequence of a mismatch (``typo``, ``notation``,
    ``hypothesis`` or ``false``), judged by the caller from the formula's role: ``false``
    when the formula *is* the claim, ``typo`` when the text elsewhere uses the right one.
    """
    verdict, witness = identical(printed, derived, domain)
    cmp = Comparison(name, location, sp.sympify(printed), sp.sympify(derived), verdict, witness)
    if verdict is False:
        cmp.erratum = {"kind": kind_if_different, "location": location,
                       "printed": str(printed), "derived": str(derived),
                       "printed_latex": sp.latex(printed), "derived_latex": sp.latex(derived),
                       "detail": detail, "witness": witness}
        if claim:
            cmp.erratum["claim"] = claim
    return cmp

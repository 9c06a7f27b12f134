"""Reproducible from the record (issue 28, item 6): every proven witness is re-evaluated from its own fields.

A witness certificate (kind ``witness``, verdict ``proven``) is a counterexample that a reader must be able to check
from what is printed: its fields (``witness``) are exact (rationals, booleans or Arb ball strings, never a rounded
decimal) and, where the paper's front declares a *reproducer* for its method (:meth:`~verify.core.Registry.
add_reproducer`), re-evaluating the fields as printed gives the figures the record quotes. Both are judged at the end
of every run, beside the status, erratum and finding rules (:data:`REPRODUCIBILITY_RULE`); a breach is listed in
``results.json`` under ``run.rule_violations``. The core knows nothing of the paper: a reproducer is a function of a
certificate's JSON form and the run's parameters that returns what does not reproduce, or None.
"""
from __future__ import annotations

import re
from fractions import Fraction
from typing import Any, Callable, Mapping

__all__ = ["REPRODUCIBILITY_RULE", "Reproducer", "exact_field", "reproduction_problems", "reproduction_self_test"]

#: a reproducer: (the certificate's JSON form, the run's canonical parameters) -> the problem, or None when the printed
#: fields give the quoted figures
Reproducer = Callable[[Mapping[str, Any], Any], "str | None"]

REPRODUCIBILITY_RULE = (
    "Every proven witness is reproducible from its record: its fields are exact (a rational, a boolean or an Arb "
    "ball, never a rounded decimal), and where a reproducer is declared for its method, re-evaluating the fields as "
    "printed gives the figures the record quotes. A breach is listed in results.json under run.rule_violations.")

_BALL = re.compile(r"^\[?\s*-?[\d.]+(?:e[+-]?\d+)?\s*(?:\+/-\s*[\d.]+(?:e[+-]?\d+)?)?\s*\]$")


def exact_field(value: str) -> bool:
    """True for a field a reader can take exactly: a rational (``-3/100``, ``5/2``, an integer), a boolean, or an Arb
    ball (``[0.0531 +/- 3.96e-10]``), whose radius states its own accuracy."""
    text = str(value).strip()
    if text in ("True", "False", "true", "false"):
        return True
    if _BALL.match(text) and text.startswith("["):
        return True
    if "." in text or "e" in text.lower():
        return False     # a decimal: rounded, unless it is a ball
    try:
        Fraction(text)
        return True
    except (ValueError, ZeroDivisionError):
        return False


def reproduction_problems(reproducers: Mapping[str, Reproducer], claims: Mapping[str, Mapping[str, Any]],
                          params: Any) -> list[str]:
    """The breaches of :data:`REPRODUCIBILITY_RULE` in a run (``results.json`` ``claims``): a proven witness with an
    inexact field, and one whose method's reproducer reports a figure it does not give (or crashes)."""
    problems = []
    for cid, rec in claims.items():
        evidence = rec.get("evidence") if isinstance(rec, Mapping) else None
        certs = evidence.get("certificates", []) if isinstance(evidence, Mapping) else []
        for c in certs:
            if not (isinstance(c, Mapping) and c.get("kind") == "witness" and c.get("verdict") == "proven"):
                continue
            fields = c.get("witness") or {}
            inexact = sorted(k for k, v in fields.items() if not exact_field(v))
            if inexact:
                problems.append(f"{cid!r} {c.get('method')!r}: the witness's field(s) {', '.join(inexact)} are not exact")
            fn = reproducers.get(str(c.get("method")))
            if fn is None or inexact:
                continue
            try:
                why = fn(c, params)
            except Exception as exc:   # noqa: BLE001 - a reproducer that crashes is a breach, named, not a crashed run
                why = f"the reproducer crashed: {exc!r}"
            if why:
                problems.append(f"{cid!r} {c.get('method')!r}: not reproducible from its record: {why}")
    return problems


def reproduction_self_test() -> None:
    """Raise ``AssertionError`` unless :func:`reproduction_problems` catches what it should: a rounded field, a quoted
    figure the reproducer does not give, a crashing reproducer; and passes an exact, reproduced witness."""
    def doubles(c, _params):
        return None if Fraction(c["witness"]["x"]) * 2 == Fraction(c["quoted"]) else "2 x differs from the quote"

    def crashes(c, _params):
        raise RuntimeError("boom")

    def rec(method, x, quoted):
        return {"evidence": {"certificates": [{"method": method, "kind": "witness", "verdict": "proven",
                                               "witness": {"x": x, "in_band": "True", "r": "[1.5 +/- 1e-12]"},
                                               "quoted": quoted}]}}
    reps = {"m": doubles, "boom": crashes}
    assert reproduction_problems(reps, {"a": rec("m", "3/4", "3/2")}, None) == []
    assert len(reproduction_problems(reps, {"a": rec("m", "0.75", "3/2")}, None)) == 1     # rounded
    assert len(reproduction_problems(reps, {"a": rec("m", "3/4", "7/4")}, None)) == 1      # does not reproduce
    assert "crashed" in reproduction_problems(reps, {"a": rec("boom", "1", "2")}, None)[0]
    assert reproduction_problems(reps, {"a": rec("other", "1", "5")}, None) == []          # no reproducer: exactness only

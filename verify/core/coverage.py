"""What a sampled check's sample spans, measured from the samples it judged (issue 27, item 6).

Paper-neutral (``verify.core``). A method reports next to its count (``samples``) the tolerance it judged with and
its coverage (:class:`verify.core.MethodResult` ``tolerance`` and ``coverage``); the catalogue pins both per depth
and :func:`verify.core.rules.bound_deviations` makes a looser tolerance or a smaller coverage a deviation. A coverage
figure is one of three kinds, each compared its own way:

* a number (a count, an extent): at least the pinned one;
* a span ``{"min": a, "max": b}`` (:func:`span`): it contains the pinned span;
* a set, a list (:func:`value_set`): it contains every pinned member.

The helpers measure them from the values a check actually used, never from the constants it was given.
"""
from __future__ import annotations

import math
from typing import Any, Iterable

import numpy as np

__all__ = ["span", "circle_arc", "value_set", "coverage_kind", "coverage_problem"]


def span(values: Iterable[float]) -> dict[str, float | None]:
    """``{"min", "max"}`` of the finite ``values`` (``None`` both when there are none: a span of nothing covers
    nothing)."""
    v = np.asarray(list(values) if not isinstance(values, np.ndarray) else values, float).ravel()
    v = v[np.isfinite(v)]
    return {"min": float(v.min()), "max": float(v.max())} if v.size else {"min": None, "max": None}


def circle_arc(angles: Iterable[float]) -> float:
    """The shortest arc of the circle that holds every one of ``angles`` (radians): ``2 pi`` minus the largest gap
    between neighbours around the circle; a fan that covers the whole circle evenly with ``n`` headings spans
    ``2 pi (1 - 1/n)``, one confined to a quarter turn less than ``pi / 2``. 0 for fewer than two distinct angles."""
    a = np.unique(np.mod(np.asarray(list(angles) if not isinstance(angles, np.ndarray) else angles, float).ravel(),
                         2 * math.pi))
    a = a[np.isfinite(a)]
    if a.size < 2:
        return 0.0
    gaps = np.diff(np.concatenate([a, [a[0] + 2 * math.pi]]))
    return float(2 * math.pi - gaps.max())


def value_set(values: Iterable[Any], digits: int = 10) -> list:
    """The distinct ``values`` (numbers rounded to ``digits`` significant digits, in increasing order; strings as
    they are): the set a sample actually played, say its speeds."""
    out = set()
    for v in values:
        out.add(v if isinstance(v, str) else float(f"{float(v):.{digits}g}"))
    return sorted(out, key=lambda v: (isinstance(v, str), v))


def coverage_kind(value: Any) -> str | None:
    """``"number"``, ``"span"`` or ``"set"`` for a well-formed coverage figure, else ``None``."""
    if isinstance(value, bool):
        return None
    if isinstance(value, (int, float)):
        return "number" if math.isfinite(value) else None
    if isinstance(value, dict) and set(value) == {"min", "max"} and all(
            value[k] is None or (isinstance(value[k], (int, float)) and not isinstance(value[k], bool)
                                 and math.isfinite(value[k])) for k in ("min", "max")):
        return "span"
    if isinstance(value, (list, tuple)) and all(isinstance(v, (str, int, float)) and not isinstance(v, bool)
                                                for v in value):
        return "set"
    return None


def coverage_problem(value: Any) -> str | None:
    """Why ``value`` is no coverage figure (``None`` when it is one)."""
    return None if coverage_kind(value) else (f"a coverage figure is a number, a span {{min, max}} or a list, "
                                              f"got {value!r}")

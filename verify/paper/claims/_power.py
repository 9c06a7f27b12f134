"""The power of a sampled check (issue 15): the smallest perturbation of what it tests that its own sample detects.

A sampled method that reports "0 disagreements of n states" says nothing until it is known which errors the n states
would have shown. Each sampled method therefore re-runs its own comparison, on the *same* sample, against a
deliberately displaced object (a boundary of the partition scaled radially, a threshold shifted, ...) and records the
smallest relative displacement that makes it disagree (:func:`smallest_detected`), in ``evidence["power"][method]``
(:func:`record_power`).
"""
from __future__ import annotations

import math
from typing import Callable

from verify.core import Outcome
from verify.core.evidence import PowerFigure

__all__ = ["LADDER", "smallest_detected", "record_power"]

#: the displacements tried: a geometric ladder of LADDER["per_decade"] steps a decade from LADDER["lo"] to
#: LADDER["hi"], then LADDER["refine"] bisections (geometric means) between the last miss and the first hit
LADDER = {"lo": 1e-6, "hi": 1e-1, "per_decade": 2, "refine": 4}


def smallest_detected(detects: Callable[[float], bool], lo: float | None = None, hi: float | None = None,
                      per_decade: int | None = None, refine: int | None = None) -> float | None:
    """The smallest ``eps`` in ``[lo, hi]`` with ``detects(eps)`` true, to a factor ``10 ** (1 / (per_decade 2^refine))``.

    A geometric ladder from ``lo`` up, stopping at the first hit, then ``refine`` bisections in log scale between it and
    the last miss (detection is taken to be monotone between two rungs). ``lo`` itself when it is already detected
    (the power is at least that fine); ``None`` when not even ``hi`` is.
    """
    lo = LADDER["lo"] if lo is None else lo
    hi = LADDER["hi"] if hi is None else hi
    per_decade = LADDER["per_decade"] if per_decade is None else per_decade
    refine = LADDER["refine"] if refine is None else refine
    n = max(1, int(math.ceil(round(math.log10(hi / lo) * per_decade, 9))))
    miss = None
    for k in range(n + 1):
        eps = lo * (hi / lo) ** (k / n)
        if detects(eps):
            if miss is None:
                return eps
            hit = eps
            for _ in range(refine):
                mid = math.sqrt(miss * hit)
                if detects(mid):
                    hit = mid
                else:
                    miss = mid
            return hit
        miss = eps
    return None


def record_power(out: Outcome, method: str, entry: dict, ladder_lo: float | None = None,
                 ladder_hi: float | None = None) -> dict:
    """Put a method's power in ``evidence["power"][method]`` (with the ladder used: :data:`LADDER`, its ends
    ``ladder_lo``, ``ladder_hi`` where given) and return the entry: the JSON form of a
    :class:`~verify.core.evidence.PowerFigure`, validated (a :class:`~verify.core.RecordError` names a bad field)."""
    ends = {k: v for k, v in (("lo", ladder_lo), ("hi", ladder_hi)) if v is not None}
    entry = PowerFigure.from_dict(method, {**entry, "ladder": {**LADDER, **ends}}).to_dict()
    out.evidence.setdefault("power", {})[method] = entry
    return entry

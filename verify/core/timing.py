"""The one timing helper, for the benchmarks (``verify.paper.bench``) and for checks that report a measured cost.

This module imports nothing from the package (``tests/test_imports.py`` checks it).
"""
from __future__ import annotations

import math
import time
from typing import Callable

__all__ = ["measure"]


def measure(fn: Callable[[], object], min_seconds: float = 0.2, repeat: int = 3) -> float:
    """Best wall time of one call of ``fn`` over ``repeat`` rounds of at least ``min_seconds``.

    Parameters
    ----------
    fn : callable
        Called without arguments, as often as a round needs.
    min_seconds : float
        The least duration of one round.
    repeat : int
        The number of rounds.

    Returns
    -------
    float
        Seconds per call in the fastest round.
    """
    best = math.inf
    for _ in range(repeat):
        n, t0 = 0, time.perf_counter()
        while True:
            fn()
            n += 1
            elapsed = time.perf_counter() - t0
            if elapsed >= min_seconds:
                break
        best = min(best, elapsed / n)
    return best

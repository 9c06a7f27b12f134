"""The derivations kept in the repository's one cache (:mod:`verify.core.cache`): a process that needs Eq. (9) loads
the SymPy result instead of re-deriving it (about 1.5 s of ``simplify`` per process, paid by every pipeline worker,
level-set solver, atlas worker and test process).

The key is the derivation's name, the digest of its module and everything that module imports
(:func:`verify.core.cache.code_digest`: an edit to a derivation is a new entry) and SymPy's and Python's versions;
the entry is the pickled result, read back only when its HMAC matches the cache's secret. A run with ``--no-cache``
derives afresh (the cache follows the run's root), except in the fault harness's probes, which share one cache of
derivations per harness run (:func:`verify.core.cache.pure_cache`). Within a process the result is kept as ``functools.lru_cache``
kept it.
"""
from __future__ import annotations

import functools
import pickle
from typing import Callable, TypeVar

from verify.core.cache import pure_cache

__all__ = ["derivation", "entry_key"]

T = TypeVar("T")
NAMESPACE = "derivations"
_CACHE = pure_cache()


def entry_key(fn: Callable) -> str:
    """The cache key of derivation ``fn`` (undecorated or decorated) in this tree."""
    fn = getattr(fn, "__wrapped__", fn)
    return _CACHE.key(NAMESPACE, {"derivation": f"{fn.__module__}.{fn.__qualname__}"}, code=(fn.__module__,),
                      packages=("sympy",))


def derivation(fn: Callable[[], T]) -> Callable[[], T]:
    """Decorate a derivation without arguments: computed once per process, and once per code version across processes."""

    @functools.lru_cache(maxsize=None)
    @functools.wraps(fn)
    def derived() -> T:
        if not _CACHE.enabled:
            return fn()
        key = entry_key(fn)
        data = _CACHE.get_bytes(NAMESPACE, key, ".pickle")
        if data is not None:
            try:
                return pickle.loads(data)   # noqa: S301  (the entry's HMAC matched this cache's secret)
            except Exception:   # noqa: BLE001  (an entry that does not load is derived again and rewritten)
                pass
        out = fn()
        _CACHE.put_bytes(NAMESPACE, key, pickle.dumps(out, protocol=pickle.HIGHEST_PROTOCOL), ".pickle")
        return out

    return derived

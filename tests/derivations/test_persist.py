"""The derivations in the repository's one cache (``derivations/_persist.py``): what is loaded equals what is derived,
an entry that does not load is derived again, and a run without the cache derives afresh."""
import pytest

from derivations import _persist, paths
from verify.core.cache import Cache, run_root


@pytest.fixture(autouse=True)
def run_following_cache(monkeypatch):
    """The derivations' cache as a run without ``VERIFY_PURE_CACHE`` has it: the run's own (the test session shares
    one of its own between its processes, tests/conftest.py)."""
    monkeypatch.setattr(_persist, "_CACHE", Cache())


def _entry(root, fn):
    return root / _persist.NAMESPACE / f"{_persist.entry_key(fn)}.pickle"


def test_a_derivation_from_the_cache_equals_the_derivation(tmp_path):
    fn = paths.transition_surface
    try:
        with run_root(tmp_path):
            fn.cache_clear()
            derived = fn()                      # derived, then stored
            assert _entry(tmp_path, fn).is_file()
            fn.cache_clear()
            loaded = fn()                       # read back
        assert loaded == derived and loaded is not derived
        with run_root(None):                    # --no-cache: derived afresh, nothing written
            fn.cache_clear()
            assert fn() == derived
    finally:
        fn.cache_clear()


def test_an_entry_that_does_not_load_is_derived_again(tmp_path):
    fn = paths.barrier
    try:
        with run_root(tmp_path):
            fn.cache_clear()
            derived = fn()
            entry = _entry(tmp_path, fn)
            Cache().put_bytes(_persist.NAMESPACE, entry.stem, b"not a pickle", ".pickle")   # a valid digest over junk
            fn.cache_clear()
            assert fn() == derived
            assert entry.read_bytes() != b"not a pickle"   # rewritten
    finally:
        fn.cache_clear()

"""The library leaves numpy's global floating-point error state as it found it (``np.errstate``, never ``np.seterr``)."""
import re

import numpy as np
import pytest

from verify.paper.game import Synthesis
from verify.paper.params import DEFAULTS
from verify.core.io import ROOT



def test_no_module_sets_numpy_error_state_globally():
    hits = [f"{f.relative_to(ROOT)}:{i}" for pkg in ("verify", "derivations") for f in sorted((ROOT / pkg).rglob("*.py"))
            for i, line in enumerate(f.read_text().splitlines(), 1) if re.search(r"\bseterr\s*\(", line)]
    assert not hits, hits


def test_synthesis_value_restores_the_error_state_even_when_it_raises():
    before = np.geterr()
    S = Synthesis.from_params(DEFAULTS, speed=0.3)
    xs, ys = np.array([0.5, 1.0, 2.0]), np.array([2.0, 1.5, 3.0])
    S.value(xs, ys)
    assert np.geterr() == before

    def boom(*a, **k):
        raise RuntimeError("inside the Newton iteration")
    object.__setattr__(S, "_state", boom)   # frozen dataclass; tables built: fails inside the silenced Newton loop
    try:
        with pytest.raises(RuntimeError, match="Newton"):
            S.value(xs, ys)
    finally:
        object.__delattr__(S, "_state")      # from_params caches S: later tests must get the real method back
    assert np.geterr() == before
    assert np.isfinite(S.value(xs, ys).V).all()

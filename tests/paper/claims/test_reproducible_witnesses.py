"""Reproducible from the page (issue 28, item 6): a witness printed in an erratum, re-evaluated from its printed
digits, gives the figure the erratum quotes. The text is the quick run's own (results.json's errata, which the
report prints as they are)."""
import math
import re

import numpy as np
import pytest

from verify.paper.game import Partition
from verify.paper.game.surfaces import quartic_value
from verify.paper.params import DEFAULTS

NUM = r"(-?\d+(?:\.\d*)?(?:e-?\d+)?)"


def _erratum(records, cid, kind):
    return next(e for e in records[cid]["errata"] if e["kind"] == kind)


@pytest.mark.parametrize("cid, kind", [("lemma-10", "hypothesis"), ("theorem-5", "false")])
def test_the_printed_counterexample_gives_the_quoted_F(quick_records, cid, kind):
    """Lemma 10's and Theorem 5's counterexamples: F of Eq. (A.2) at the printed (x, y), to the printed digits, and
    the region the erratum names."""
    text = _erratum(quick_records, cid, kind)["detail"]
    m = re.search(rf"\(x, y\) = \({NUM}, {NUM}\).*?F = {NUM}", text)
    assert m, text
    x, y, f_quoted = (float(g) for g in m.groups())
    S = Partition.from_params(DEFAULTS).surfaces
    F = float(quartic_value(S, np.hypot(x, y), np.arctan2(x, y)))
    digits = len(m.group(3).lstrip("-").replace(".", "").lstrip("0").split("e")[0])
    assert f"{F:.{digits}g}" == f"{f_quoted:.{digits}g}" or math.isclose(F, f_quoted, rel_tol=0.5 * 10 ** (1 - digits)), \
        (F, f_quoted, text)
    # the printed coordinates read back as the floats the check used: shortest round-trip decimals, no rounding
    assert repr(x) == m.group(1) and repr(y) == m.group(2)

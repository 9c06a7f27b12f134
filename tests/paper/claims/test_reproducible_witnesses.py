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


def test_every_proven_witness_of_the_run_reproduces_from_its_record(quick_records):
    """REPRODUCIBILITY_RULE at the quick run (issue 28, item 6): every proven witness's fields are exact and the
    paper's reproducers (committed lines, the quartic's sign) give the quoted figures; a deliberately wrong quote, a
    rounded field and a moved state are caught."""
    import copy
    from verify.core import REGISTRY
    from verify.core.reproduce import reproduction_problems, reproduction_self_test
    from verify.paper.claims import reproduce  # noqa: F401  (registers the reproducers)
    reproduction_self_test()
    reps = REGISTRY.reproducers
    assert {"reply-bound-witness", "arb-witness"} <= set(reps)
    assert reproduction_problems(reps, quick_records, DEFAULTS) == []
    counted = [c["method"] for r in quick_records.values() for c in r.get("evidence", {}).get("certificates", [])
               if c.get("kind") == "witness" and c.get("verdict") == "proven" and c.get("method") in reps]
    assert counted.count("reply-bound-witness") >= 3 and counted.count("arb-witness") >= 2
    for cid, method, change in [("universal-surface", "reply-bound-witness", ("potential_bound_float", 3.8)),
                                ("universal-surface", "reply-bound-witness", ("witness", {"y": "2.5"})),
                                ("lemma-10", "arb-witness", ("witness", {"y": "4354246526958912/5000000000000000"}))]:
        records = copy.deepcopy(quick_records)
        cert = next(c for c in records[cid]["evidence"]["certificates"]
                    if c["method"] == method and c["verdict"] == "proven")
        key, value = change
        if key == "witness":
            cert["witness"].update(value)
        else:
            cert[key] = value
        assert reproduction_problems(reps, {cid: records[cid]}, DEFAULTS), (cid, change)

"""Issue 11, item 2: random valid parameters through the cheap checks at ``--quick``: no ``error``, no traceback, and
``skipped`` only with the failed hypothesis as the reason."""
import math

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from verify.paper.params import GameParameters
from verify.core.runner import RunConfig, run_claims

import verify.paper.claims  # noqa: E402,F401  (declares the claims)
from verify.core import REGISTRY  # noqa: E402

#: the general claims of the least declared cost (a few seconds at --quick), from the registry
CHEAP = tuple(c.id for c in REGISTRY if c.general and c.cost <= 1.0)


@st.composite
def game_parameters(draw):
    l = draw(st.floats(0.5, 5.0))
    Vp = draw(st.floats(0.5, 5.0))
    Ve_max = draw(st.floats(0.05, 0.97)) * Vp
    r, a = draw(st.floats(1.05, 3.0)), draw(st.floats(0.0, 2 * math.pi))
    # in units anywhere from 1e-200 to 1e200 (issue 26: the verdicts once depended on them; tests/paper/test_scale.py
    # draws 300 games in random units, so two examples here suffice for the claims' own edges)
    length, speed = 10.0 ** draw(st.floats(-200.0, 200.0)), 10.0 ** draw(st.floats(-200.0, 200.0))
    l, Vp, Ve_max = l * length, Vp * speed, Ve_max * speed
    return GameParameters(l=l, b=draw(st.floats(0.05, 1.0)) * l, Vp_max=Vp, Ve_max=Ve_max,
                          Ve=draw(st.floats(0.05, 0.95)) * Ve_max, q1=(r * l * math.sin(a), r * l * math.cos(a)))


@pytest.mark.slow
@settings(max_examples=2, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(game_parameters())
def test_random_parameters_end_decided_or_skipped_with_a_reason(p):
    # no figures: the verdicts are the subject (the figures are drawn at the paper's parameters by the session's run)
    res = run_claims(RunConfig(params=p, ids=CHEAP, quick=True, jobs=1, cache_dir=None, figure_dir=None, progress=False))
    for cid, rec in res["claims"].items():
        assert rec["status"] != "error", (cid, p, rec.get("error"), rec.get("traceback", "")[-2000:])
        if rec["status"] == "skipped":
            assert rec.get("hypothesis_failed") and rec["skip_reason"].startswith("hypothesis fails"), (cid, p, rec)

"""One run-depth mechanism: checks choose by depth through ``Context.samples`` and ``Context.pick`` only."""
import re

import pytest

from verify.paper.params import DEFAULTS
from verify.core import Context
from verify.core.io import ROOT

CLAIMS = ROOT / "verify" / "paper" / "claims"
DIRECT = re.compile(r"\bctx\s*\.\s*(quick|thorough)\b")


def _ctx(depth: str) -> Context:
    return Context(DEFAULTS, quick=depth == "quick", thorough=depth == "thorough")


@pytest.mark.parametrize("depth, want", [("quick", "q"), ("default", "d"), ("thorough", "t")])
def test_pick_returns_the_value_of_the_depth(depth, want):
    assert _ctx(depth).pick("d", quick="q", thorough="t") == want


def test_pick_falls_back_to_the_default_and_keeps_falsy_values():
    assert _ctx("thorough").pick([1, 2], quick=[]) == [1, 2]          # no thorough value: the default
    assert _ctx("quick").pick([1, 2], thorough=[3]) == [1, 2]         # no quick value: the default
    assert _ctx("quick").pick([1, 2], quick=[]) == []                 # an empty list is a value, not a fallback
    assert _ctx("quick").pick(True, quick=False) is False
    assert _ctx("thorough").pick(0.01, quick=0.02, thorough=0.0) == 0.0


def test_samples_is_pick_for_counts():
    for depth in ("quick", "default", "thorough"):
        c = _ctx(depth)
        assert c.samples(200, 20) == c.pick(200, quick=20)
        assert c.samples(200, 20, 2000) == c.pick(200, quick=20, thorough=2000)


def test_no_check_tests_the_depth_flags_directly():
    """A check that tests ``ctx.quick`` ignores ``--thorough`` (and vice versa): use ``ctx.samples``/``ctx.pick``."""
    assert len(list(CLAIMS.glob("*.py"))) >= 10, CLAIMS   # the claim modules are where this test looks
    hits = [f"{f.name}:{i}: {line.strip()}" for f in sorted(CLAIMS.glob("*.py"))
            for i, line in enumerate(f.read_text().splitlines(), 1) if DIRECT.search(line)]
    assert not hits, "depth flags tested directly:\n" + "\n".join(hits)

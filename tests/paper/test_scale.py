"""Issue 26, item 1: the same verdict in any units. Eqs. (1)-(4) are invariant under scaling lengths and speeds; the
runner hands every check the canonical (dimensionless) game, so the units cannot reach a verdict, and ratios the
checks cannot decide are refused up front, naming the range."""
import math

import pytest
from hypothesis import given, settings, strategies as st

import verify.paper.claims  # noqa: F401  (declares the claims, the canonical form among them)
from verify.core import REGISTRY
from verify.core.runner import RunConfig, run_claims, run_one
from verify.paper.params import CANONICAL_DIGITS, DECIDABLE_GAP, DEFAULTS, GameParameters, ParameterError


def scaled(p: GameParameters, length: float, speed: float) -> GameParameters:
    """``p`` with lengths times ``length`` and speeds times ``speed``: the same game in other units."""
    return GameParameters(l=p.l * length, b=p.b * length, Vp_max=p.Vp_max * speed, Ve_max=p.Ve_max * speed,
                          Ve=p.Ve * speed, q1=(p.q1[0] * length, p.q1[1] * length))


@st.composite
def games(draw):
    l, vp = draw(st.floats(0.01, 100.0)), draw(st.floats(0.01, 100.0))
    ve_max = draw(st.floats(0.01, 0.99)) * vp
    r, a = draw(st.floats(1.01, 50.0)), draw(st.floats(-math.pi, math.pi))
    return GameParameters(l=l, b=draw(st.floats(0.01, 1.0)) * l, Vp_max=vp, Ve_max=ve_max,
                          Ve=draw(st.floats(0.01, 0.99)) * ve_max, q1=(r * l * math.sin(a), r * l * math.cos(a)))


def _close(a: GameParameters, b: GameParameters) -> bool:
    """Equal but for the last of the canonical digits (two ratios of rounded products may straddle a rounding
    boundary; one unit in the 12th digit is a relative 1e-11 at most)."""
    tol = 10.0 ** (1 - CANONICAL_DIGITS)
    pa, pb = a.to_dict(), b.to_dict()
    return all(math.isclose(x, y, rel_tol=tol, abs_tol=tol) for k in ("l", "b", "Vp_max", "Ve_max", "Ve")
               for x, y in [(pa[k], pb[k])]) and all(math.isclose(x, y, rel_tol=tol, abs_tol=tol)
                                                      for x, y in zip(a.q1, b.q1))


@settings(max_examples=300, deadline=None, derandomize=True)
@given(games(), st.floats(-250.0, 250.0), st.floats(-250.0, 250.0))
def test_the_canonical_game_does_not_depend_on_the_units(p, log_length, log_speed):
    q = scaled(p, 10.0 ** log_length, 10.0 ** log_speed)
    c = q.canonical()
    assert c.l == c.Vp_max == 1.0 and c.is_canonical
    assert _close(c, p.canonical())
    assert (c.rho_v, c.rho_d, c.barrier_closes) == pytest.approx((p.rho_v, p.rho_d, p.barrier_closes), rel=1e-11)


def test_the_papers_game_in_other_units_is_the_papers_game_bit_for_bit():
    for length, speed in ((5.0, 10.0), (1e-300, 1e300), (1e300, 1e-300), (7.3, 0.013)):
        assert scaled(DEFAULTS, length, speed).canonical() == DEFAULTS
    assert DEFAULTS.is_canonical


def test_every_check_sees_the_canonical_game(monkeypatch, tmp_path):
    """The runner, not each check, takes the units out: a check sees l = Vp_max = 1 whatever the user gave, and the
    same game in two units is one cache entry."""
    claim = REGISTRY["lemma-6"]
    seen = []
    check = claim.check
    monkeypatch.setattr(claim, "check", lambda ctx: (seen.append(ctx.params), check(ctx))[1])
    big = scaled(DEFAULTS, 1e7, 1e-5)
    rec = run_one("lemma-6", big, True, str(tmp_path))
    assert rec["status"] == "certified" and seen == [DEFAULTS]
    cfg = dict(ids=("lemma-6",), quick=True, jobs=1, cache_dir=tmp_path / "cache", figure_dir=tmp_path, progress=False)
    first = run_claims(RunConfig(params=big, **cfg))
    again = run_claims(RunConfig(params=scaled(DEFAULTS, 3e-9, 2e4), **cfg))
    assert first["claims"]["lemma-6"]["cached"] is False and again["claims"]["lemma-6"]["cached"] is True
    # results.json keeps what the user gave and says what the checks saw, in which units
    assert first["parameters"]["l"] == 1e7 and first["run"]["canonical_parameters"]["l"] == 1.0
    assert "units of l" in first["run"]["units"]


_G = DECIDABLE_GAP


@pytest.mark.parametrize("kw, field, lo, hi", [
    (dict(Ve=1e-9), "Ve / Ve_max", _G, 1 - _G), (dict(Ve_max=0.9999999, Ve=0.5), "rho_v", _G, 1 - _G),
    (dict(b=1e-7), "rho_d", _G, 1.0), (dict(q1=(1e7, 0.0)), "|q1| / l", 1 + _G, 1 / _G),
    (dict(q1=(1.0000001, 0.0)), "|q1| / l", 1 + _G, 1 / _G), (dict(q1=(1e-300, 1e300)), "|q1| / l", 1 + _G, 1 / _G),
])
def test_ratios_the_checks_cannot_decide_are_refused_naming_the_range(kw, field, lo, hi):
    with pytest.raises(ParameterError, match="the checks decide only") as exc:
        GameParameters(**kw)
    msg = str(exc.value)
    assert field in msg and f"{lo:.7g} <= " in msg and f" <= {hi:.7g}" in msg, msg


def test_any_magnitude_of_the_units_is_accepted():
    for length, speed in ((1e-300, 1.0), (1e300, 1.0), (1.0, 1e-300), (1.0, 1e300)):
        assert scaled(DEFAULTS, length, speed).canonical() == DEFAULTS

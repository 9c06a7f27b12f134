"""The parameter object: defaults, derived values, every invalid case, TOML loading."""
import math

import pytest

from verify.paper.params import DEFAULTS, GameParameters, ParameterError


def test_defaults_are_the_papers_example():
    p = DEFAULTS
    assert (p.l, p.b, p.Vp_max, p.Ve_max, p.Ve, p.q1) == (1.0, 0.75, 1.0, 0.6, 0.3, (0.8363, 0.6261))


def test_derived_quantities():
    p = GameParameters(l=2.0, b=1.0, Vp_max=2.0, Ve_max=1.0, Ve=0.5, q1=(3.0, 1.0))
    assert p.rho_v == 0.5 and p.rho_d == 0.5
    assert math.isclose(p.S, math.acos(0.5))
    assert math.isclose(p.s_c, math.atan(0.25))
    assert math.isclose(p.y_c, 4.0)
    assert p.barrier_closes is False


def test_barrier_closing_parameters_are_accepted_and_flagged():
    # rho_v >= tan(S)/rho_d  <=>  rho_v^2 rho_d >= sqrt(1 - rho_v^2): fast evader, wide robot
    p = GameParameters(l=1.0, b=1.0, Vp_max=1.0, Ve_max=0.9, Ve=0.3, q1=(2.0, 2.0))
    assert p.barrier_closes is True
    assert p.rho_v >= math.tan(p.S) / p.rho_d


def test_frozen():
    import dataclasses
    with pytest.raises(dataclasses.FrozenInstanceError):
        DEFAULTS.l = 2.0  # type: ignore[misc]


@pytest.mark.parametrize("field, kwargs, needle", [
    ("l", dict(l=-1.0), "l: capture distance must be > 0"),
    ("l", dict(l=0.0), "l: capture distance must be > 0"),
    ("b", dict(b=0.0), "b: wheel offset must be > 0"),
    ("b", dict(b=1.5), "b <= l"),
    ("Vp_max", dict(Vp_max=-1.0), "Vp_max: must be > 0"),
    ("Ve_max", dict(Ve_max=0.0), "Ve_max: must be > 0"),
    ("Ve_max", dict(Ve_max=1.0), "Ve_max < Vp_max"),
    ("Ve_max", dict(Ve_max=2.0), "Ve_max < Vp_max"),
    ("Ve", dict(Ve=0.0), "0 < Ve < Ve_max"),
    ("Ve", dict(Ve=0.6), "0 < Ve < Ve_max"),
    ("Ve", dict(Ve=0.7), "0 < Ve < Ve_max"),
    ("q1", dict(q1=(0.5, 0.5)), "outside the capture disc"),
    ("q1", dict(q1=(1.0,)), "q1: expected a pair"),
    ("q1", dict(q1="ab"), "q1: expected a pair"),
    ("l", dict(l="1"), "l: expected a number"),
    ("l", dict(l=True), "l: expected a number"),
    ("b", dict(b=float("nan")), "b: must be finite"),
    ("Vp_max", dict(Vp_max=float("inf")), "Vp_max: must be finite"),
])
def test_invalid_values_name_the_field_and_range(field, kwargs, needle):
    with pytest.raises(ParameterError) as exc:
        GameParameters(**kwargs)
    assert needle in str(exc.value)
    assert str(exc.value).startswith(field.split("[")[0])


def test_toml_roundtrip(tmp_path):
    f = tmp_path / "robot.toml"
    f.write_text("[game]\nl = 2.0\nb = 1.0\nVp_max = 1.5\nVe_max = 0.5\nVe = 0.25\nq1 = [3.0, 1.0]\n")
    p = GameParameters.from_toml(f)
    assert (p.l, p.b, p.Vp_max, p.Ve_max, p.Ve, p.q1) == (2.0, 1.0, 1.5, 0.5, 0.25, (3.0, 1.0))


def test_toml_top_level_and_partial(tmp_path):
    f = tmp_path / "p.toml"
    f.write_text("Ve_max = 0.5\n")
    assert GameParameters.from_toml(f).Ve_max == 0.5


@pytest.mark.parametrize("text, needle", [
    ("[game\nl = 1", "malformed TOML"),
    ("[game]\nwheel = 3\n", "unknown parameter(s) ['wheel']"),
    ("[game]\nb = 2.0\n", "b <= l"),
    ("[camera]\nxi = 1\n", "unknown parameter(s) ['camera']"),
    ("game = 3\n", "[game] must be a table"),
])
def test_bad_files_get_clear_errors(tmp_path, text, needle):
    f = tmp_path / "bad.toml"
    f.write_text(text)
    with pytest.raises(ParameterError) as exc:
        GameParameters.from_toml(f)
    assert needle in str(exc.value)
    assert str(f) in str(exc.value)


def test_missing_file(tmp_path):
    with pytest.raises(ParameterError, match="cannot read parameter file"):
        GameParameters.from_toml(tmp_path / "nope.toml")


def test_exact_values_are_rationals():
    from fractions import Fraction
    e = DEFAULTS.exact()
    assert e["b"] == Fraction(3, 4) and e["Ve_max"] == Fraction(3, 5)

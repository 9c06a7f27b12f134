"""Printed versus derived: identities are proved, differences come with a witness, and a
deliberately altered printed formula is caught as an erratum."""
import sympy as sp
import pytest

from derivations import printed
from derivations.compare import compare, identical
from derivations.symbols import b, l, phi, r, rho_v, s, x
from verify.paper.params import DEFAULTS
from verify.core.runner import run_one


def test_identical_proves_trig_identity():
    assert identical(sp.sin(s) ** 2 + sp.cos(s) ** 2, 1) == (True, None)
    assert identical(sp.cot(s) * sp.sin(s), sp.cos(s), {s: (0.1, 1.5)})[0] is True


def test_difference_has_a_witness():
    verdict, witness = identical(x**2 + 1, x**2 + 1 + sp.Rational(1, 10**6))
    assert verdict is False
    assert set(witness) == {"point", "printed_value", "derived_value", "difference"}


def test_compare_builds_an_erratum_only_on_difference():
    same = compare("id", sp.sin(2 * s), 2 * sp.sin(s) * sp.cos(s), location="here", kind_if_different="typo", detail="d")
    assert same.verdict is True and same.erratum is None
    diff = compare("id", sp.sin(2 * s), sp.sin(s) * sp.cos(s), location="here", kind_if_different="typo", detail="d")
    assert diff.verdict is False and diff.erratum["kind"] == "typo" and diff.erratum["witness"]


_A2, _EQ9 = printed.quartic_A2, printed.eq9


def _altered_A2():
    return _A2() + 4 * b * l**2 * r * sp.sin(phi)  # flips the sign of the -2 b l^2 r sin(phi) term of (A.2)


def _altered_eq9():
    px, py = _EQ9()
    return px + 2 * b * rho_v * sp.cos(s), py  # x(s) = l sin s + b rho_v cos s: a sign misprint


@pytest.mark.parametrize("claim, attr, altered", [
    ("lemma-10", "quartic_A2", _altered_A2),
    ("eq-9", "eq9", _altered_eq9),
])
def test_altered_printed_formula_is_refuted_with_an_erratum(monkeypatch, tmp_path, claim, attr, altered):
    monkeypatch.setattr(printed, attr, altered)
    rec = run_one(claim, DEFAULTS, True, str(tmp_path))
    assert rec["status"] == "refuted"
    first = [m for m in rec["methods"] if m["name"] in ("resultant-elimination", "sympy-derivation")][0]
    assert first["status"] == "refuted"
    false = [e for e in rec["errata"] if e["kind"] == "false"]
    assert false and false[0]["witness"]["difference"] != "0"


def test_untouched_printed_formula_certifies(quick_records):
    rec = quick_records["lemma-10"]   # the session's quick run: the printed formula as it is
    elimination = [m for m in rec["methods"] if m["name"] == "resultant-elimination"]
    assert elimination[0]["status"] == "certified" and not [e for e in rec["errata"] if e["kind"] == "false"]


def test_typo_erratum_comes_from_the_comparison(monkeypatch, tmp_path, quick_records):
    """Theorem 3's misprinted g is an erratum only because it differs from Lemma 3's; print it right and it goes."""
    rec = quick_records["lemma-3"]
    assert any(e["claim"] == "theorem-3" and e["kind"] == "typo" for e in rec["errata"])
    monkeypatch.setattr(printed, "theorem3_g", printed.lemma3_g)
    rec = run_one("lemma-3", DEFAULTS, True, str(tmp_path))
    assert not any(e["claim"] == "theorem-3" for e in rec["errata"])

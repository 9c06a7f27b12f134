"""Negative controls: every certifying routine runs a control that must not certify, and a broken routine is caught.

The broken routines are the prover's own source with one small fault (the kind ``make faults`` injects), loaded as a
separate module, so the test exercises the real code path with exactly that change.
"""
import sys
import types
from fractions import Fraction
from pathlib import Path

import pytest
import sympy as sp

import derivations.compare as compare
from verify.prover import arb as prover
from verify.prover.arb import ArbFunction, NegativeControlError, prove_positive

x, y = sp.symbols("x y", real=True)
TRUE_F = sp.cos(x) + y ** 2 + sp.Rational(1, 10)          # >= cos(1) + 1/10 > 0 on the box below
BOX = {"x": (0, 1), "y": (-1, 1)}


def _faulty_prover(old: str, new: str, monkeypatch) -> types.ModuleType:
    src = Path(prover.__file__).read_text()
    assert src.count(old) == 1, old
    mod = types.ModuleType("verify.paper.certify._faulty_prover")
    monkeypatch.setitem(sys.modules, mod.__name__, mod)   # dataclasses look their module up there
    exec(compile(src.replace(old, new), "faulty_prover.py", "exec"), mod.__dict__)  # noqa: S102
    return mod


def test_a_proof_carries_its_controls_and_margin():
    cert = prove_positive(ArbFunction.from_sympy(TRUE_F, [x, y]), BOX)
    assert cert.verdict is True
    ctl = cert.to_evidence()["negative_control"]
    assert ctl["passed"] and ctl["shifted"]["verdict"] is False     # false at the tightest point: a witness
    assert ctl["touching"]["verdict"] is None                        # touches zero: never certified, never refuted
    assert 0 < ctl["margin"] <= float(sp.cos(1) + sp.Rational(1, 10)) + 1e-12
    # the shifted control's point lies in the box and the shift is f there (up to 2^-40)
    at = {k: Fraction(v) for k, v in ctl["shifted"]["at"].items()}
    assert 0 <= at["x"] <= 1 and -1 <= at["y"] <= 1
    assert ctl["shifted"]["shift"] == pytest.approx(float(TRUE_F.subs({x: at["x"], y: at["y"]})), rel=1e-9)


def test_no_control_no_cost():
    cert = prove_positive(ArbFunction.from_sympy(TRUE_F, [x, y]), BOX, control=False)
    assert cert.verdict is True and cert.control is None


@pytest.mark.parametrize("old, new", [
    ("        if lb is not None and lb > 0:\n", "        if lb is not None and lb > -1e-9:\n"),   # slightly negative
    ("                h = (red_hi[i] - red_lo[i]) / 2\n", "                h = (red_hi[i] - red_lo[i]) / 4\n"),  # MV radius
    ("                    if g > 0:\n                        red_hi[i] = lo[i]",                    # wrong end point
     "                    if g > 0:\n                        red_lo[i] = hi[i]"),
])
def test_a_broken_prover_is_caught_by_its_control(old, new, monkeypatch):
    bad = _faulty_prover(old, new, monkeypatch)
    f = bad.ArbFunction.from_sympy(TRUE_F, [x, y])
    with pytest.raises(bad.NegativeControlError):
        bad.prove_positive(f, BOX)


def test_the_control_error_is_not_an_undecided_certificate():
    # checks turn CertificateError into an undecided method; a failed control must crash the claim instead
    assert not issubclass(NegativeControlError, prover.CertificateError)


def test_sos_controls_reject_singular_and_indefinite_grams():
    Q = [[Fraction(2), Fraction(1)], [Fraction(1), Fraction(3)]]
    out = prover._sos_controls(Q, sp.Rational(1, 7))
    assert out["passed"] and out["accepted"] == []
    assert Fraction(out["margin"]) == 2                      # LDL of Q: D = (2, 5/2), the smallest pivot


def test_a_broken_ldl_is_caught(monkeypatch):
    monkeypatch.setattr(prover, "_ldl_pivots", lambda M: [abs(M[i][i]) + 1 for i in range(len(M))])
    with pytest.raises(NegativeControlError, match="touching|negative"):
        prover._sos_controls([[Fraction(2), Fraction(1)], [Fraction(1), Fraction(3)]], sp.Rational(1, 7))


def test_identity_prover_control(monkeypatch):
    assert compare.zero_control()["passed"]
    # a rule that calls anything numerically small zero proves the controls zero: caught
    monkeypatch.setattr(compare, "_CONTROL_RESULT", None)
    monkeypatch.setattr(compare, "_zero", lambda e: abs(complex(sp.sympify(e).subs(
        {s: sp.Rational(3, 7) for s in sp.sympify(e).free_symbols}).evalf())) < 1e-6)
    with pytest.raises(compare.ZeroControlError):
        compare.zero(sp.Integer(0))


def test_a_proven_certificate_must_carry_its_control():
    from verify.prover.record import certificate_record, collect_controls
    cert = prove_positive(ArbFunction.from_sympy(TRUE_F, [x, y]), BOX)
    rec = certificate_record("m", "point", "f > 0", BOX, "proven", proof={"proofs": [cert.to_evidence()]})
    assert rec["negative_control"]["count"] == 1 and rec["negative_control"]["passed"]
    assert rec["negative_control"]["margin"] == pytest.approx(cert.min_lower)
    with pytest.raises(ValueError, match="must carry its negative control"):
        certificate_record("m", "point", "f > 0", BOX, "proven")
    # an undecided certificate or a witness needs none
    assert certificate_record("m", "point", "f > 0", BOX, "undecided")["negative_control"]["count"] == 0
    assert certificate_record("m", "witness", "fails", {}, "proven")["verdict"] == "proven"
    failed = {"negative_control": {"passed": False}}
    assert collect_controls([failed])["passed"] is False


def test_root_count_control(monkeypatch):
    from verify.prover import roots
    assert roots.root_count_control()["passed"]
    monkeypatch.setattr(roots, "_CONTROL", None)
    real = roots.sturm_sequence
    monkeypatch.setattr(roots, "sturm_sequence", lambda p: real(p)[:2])   # a truncated chain miscounts
    with pytest.raises(NegativeControlError, match="root count"):
        roots.root_count_control()


def test_comparison_control(monkeypatch):
    assert compare.comparison_control()["passed"]
    monkeypatch.setattr(compare, "_COMPARISON_CONTROL", None)
    monkeypatch.setattr(compare, "_NONZERO", sp.Float(10))   # a threshold no misprint clears: no witness
    with pytest.raises(compare.ZeroControlError, match="misprint"):
        compare.comparison_control()


def test_first_action_rule_control(monkeypatch):
    from verify.paper.claims import optimal_control as oc
    assert oc.first_action_rule_control()["passed"]
    monkeypatch.setattr(oc, "is_turn_tie", lambda times, rtol=1e-6: max(times[:2]) < times[2])   # 'or' for 'and'
    with pytest.raises(NegativeControlError, match="one sense strictly better"):
        oc.first_action_rule_control()

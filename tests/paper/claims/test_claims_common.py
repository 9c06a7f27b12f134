"""The proof helpers used by the checks prove what they say and nothing else."""
import sympy as sp

from verify.paper.claims._common import nonnegative_sum, is_zero

a, b = sp.symbols("a b", positive=True)
x = sp.Symbol("x", real=True)


def test_nonnegative_sum_accepts_a_true_decomposition():
    assert nonnegative_sum(a**2 + 2 * a * b + b**2, [(a + b) ** 2]) is True
    assert nonnegative_sum(a * (1 - x), [a * (1 - x)], hypotheses=[1 - x]) is True


def test_nonnegative_sum_rejects_a_wrong_identity_or_an_unproved_sign():
    assert nonnegative_sum(a**2 + b**2, [(a + b) ** 2]) is None          # not an identity
    assert nonnegative_sum(x, [x]) is None                               # sign unknown
    assert nonnegative_sum(a * (1 - x), [a * (1 - x)], hypotheses=[x - 1]) is None  # wrong hypothesis


def test_is_zero_never_says_false():
    assert is_zero(sp.sin(x) ** 2 + sp.cos(x) ** 2 - 1) is True
    assert is_zero(x) is None

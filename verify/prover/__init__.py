"""The general prover: it knows nothing of the paper (a test imports it with the paper's package unimportable).

* :mod:`verify.prover.arb`: Arb (python-flint) branch-and-bound (:func:`prove_positive` on :class:`ArbFunction`),
  interval helpers, rigorous rational bounds, and exactly validated SOS (Putinar) certificates
  (:func:`sos_certificate`).
* :mod:`verify.prover.roots`: exact real-root counts and isolation of rational polynomials (python-flint, Sturm).
* :mod:`verify.prover.record`: the one record shape of every certificate and witness (``evidence["certificates"]``).
"""
from verify.prover import arb, record, roots
from verify.prover.arb import *  # noqa: F401,F403
# internal helpers the tests exercise directly (not part of the public API)
from verify.prover.arb import _iabs, _ipow, _isqrt, _ldl_pivots  # noqa: F401
from verify.prover.record import *  # noqa: F401,F403
from verify.prover.roots import *  # noqa: F401,F403

__all__ = [n for m in (arb, roots, record) for n in m.__all__]

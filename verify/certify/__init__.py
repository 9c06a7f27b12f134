"""Rigorous certificates: a general Arb prover and the paper's certificates built on it.

* :mod:`verify.certify.prover`: the general part, which knows nothing of the paper: Arb
  (python-flint) branch-and-bound (:func:`prove_positive` on :class:`ArbFunction`), interval
  helpers, rigorous rational bounds, and exactly validated SOS (Putinar) certificates
  (:func:`sos_certificate`).
* :mod:`verify.certify.paper`: the certificates of the paper's Lemma 3 and Observation 6.2 (2d).

Everything is re-exported here, so ``from verify.certify import X`` works for either part.
"""
from .paper import (MIRROR_RANGES, R_RANGE, lemma3_certificate, lemma3_functions, mirror_domain,
                    observation_6_2_certificate, observation_6_2_sos)
from .prover import (ArbFunction, Certificate, CertificateError, Number, dyadic_above, enclosure, interval,
                     prove_positive, sos_certificate, to_fmpq)
# internal helpers the tests exercise directly (not part of the public API)
from .prover import _iabs, _ipow, _isqrt, _ldl_pivots  # noqa: F401

__all__ = ["ArbFunction", "Certificate", "CertificateError", "Number", "prove_positive", "interval", "to_fmpq",
           "enclosure", "dyadic_above", "sos_certificate", "MIRROR_RANGES", "R_RANGE", "mirror_domain",
           "lemma3_functions", "lemma3_certificate", "observation_6_2_certificate", "observation_6_2_sos"]

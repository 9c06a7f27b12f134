"""Rigorous certificates: a general Arb prover and the paper's certificates built on it.

* :mod:`verify.certify.prover`: the general part, which knows nothing of the paper: Arb
  (python-flint) branch-and-bound (:func:`prove_positive` on :class:`ArbFunction`), interval
  helpers, rigorous rational bounds, and exactly validated SOS (Putinar) certificates
  (:func:`sos_certificate`).
* :mod:`verify.certify.roots`: exact real-root counts and isolation of rational polynomials (python-flint, Sturm).
* :mod:`verify.certify.record`: the one record shape of every certificate and witness (``evidence["certificates"]``).
* :mod:`verify.certify.paper`: Lemma 3 and Observation 6.2 (2d), at a point and over a parameter box.
* :mod:`verify.certify.lemma10`: the TS-segment certificate (Lemma 4, Observation 6.2 (2a, 2c), Lemma 10 on
  ``(0, phi_TS)``), over a parameter box too, the exact sign-test wedge of Theorem 5 and the witnesses of
  lemma-10 and theorem-5.
* :mod:`verify.certify.partition`: the polar description of the partition (Theorem 3's reduction) and Lemma 1's
  inclusion for every speed pair.
* :mod:`verify.certify.reply`: a rigorous lower bound on the pursuer's best reply to an evader committed to a
  straight line (the potential bound), the claimed values it is compared with (the US exactly, Region III by a
  Krawczyk test), the reply-bound witnesses of the refutations and the certified lower bounds of the corrected
  statements.
* :mod:`verify.certify.mirror` (the printed hyperbolic mirror entry against an Arb ray trace) and
  :mod:`verify.certify.stall` (the band of Region III around the US where the image law stalls).

Everything public is re-exported here, so ``from verify.certify import X`` works for every part.
"""
from . import lemma10, mirror, paper, partition, prover, record, reply, roots, stall
from .lemma10 import *  # noqa: F401,F403
from .mirror import *  # noqa: F401,F403
from .paper import *  # noqa: F401,F403
from .partition import *  # noqa: F401,F403
from .prover import *  # noqa: F401,F403
# internal helpers the tests exercise directly (not part of the public API)
from .prover import _iabs, _ipow, _isqrt, _ldl_pivots  # noqa: F401
from .record import *  # noqa: F401,F403
from .reply import *  # noqa: F401,F403
from .roots import *  # noqa: F401,F403
from .stall import *  # noqa: F401,F403

__all__ = [n for m in (prover, roots, record, paper, lemma10, partition, reply, mirror, stall) for n in m.__all__]

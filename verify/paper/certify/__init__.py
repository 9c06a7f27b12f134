"""The paper's certificates, built on the general prover (:mod:`verify.prover`).

* :mod:`verify.paper.certify.paper`: Lemma 3 and Observation 6.2 (2d), at a point and over a parameter box.
* :mod:`verify.paper.certify.lemma10`: the TS-segment certificate (Lemma 4, Observation 6.2 (2a, 2c), Lemma 10 on
  ``(0, phi_TS)``), over a parameter box too, the exact sign-test wedge of Theorem 5 and the witnesses of
  lemma-10 and theorem-5; :mod:`verify.paper.certify.ts_method` records the TS-segment certificate as a claim method.
* :mod:`verify.paper.certify.partition`: the polar description of the partition (Theorem 3's reduction);
  :mod:`verify.paper.certify.inclusion`: Lemma 1's inclusion for every speed pair.
* :mod:`verify.paper.certify.reply`: a rigorous lower bound on the pursuer's best reply to an evader committed to a
  straight line (the potential bound); :mod:`~verify.paper.certify.reply_values` the claimed values it is compared
  with (the US exactly, Region III by a Krawczyk test); :mod:`~verify.paper.certify.reply_inequality` the machine
  check of its key inequality; :mod:`~verify.paper.certify.reply_methods` the reply-bound witnesses of the
  refutations and the certified lower bounds of the corrected statements, as a check's methods.
* :mod:`verify.paper.certify.mirror` (the printed hyperbolic mirror entry against an Arb ray trace),
  :mod:`verify.paper.certify.stall` (the band of Region III around the US where the image law stalls) and
  :mod:`verify.paper.certify.viscosity` (the synthesis against Isaacs' equation on the US, in the viscosity sense).

Everything public is re-exported here; the general prover's names come from :mod:`verify.prover`.
"""

from verify.paper.certify import (inclusion, lemma10, mirror, paper, partition, reply, reply_inequality, reply_methods,
                                  reply_values, stall, ts_method, viscosity)
from verify.paper.certify.lemma10 import *  # noqa: F401,F403
from verify.paper.certify.mirror import *  # noqa: F401,F403
from verify.paper.certify.paper import *  # noqa: F401,F403
from verify.paper.certify.partition import *  # noqa: F401,F403
from verify.paper.certify.inclusion import *  # noqa: F401,F403
from verify.paper.certify.reply import *  # noqa: F401,F403
from verify.paper.certify.reply_inequality import *  # noqa: F401,F403
from verify.paper.certify.reply_methods import *  # noqa: F401,F403
from verify.paper.certify.reply_values import *  # noqa: F401,F403
from verify.paper.certify.stall import *  # noqa: F401,F403
from verify.paper.certify.ts_method import *  # noqa: F401,F403
from verify.paper.certify.viscosity import *  # noqa: F401,F403

__all__ = [n for m in (paper, lemma10, ts_method, partition, inclusion, reply, reply_values, reply_inequality, reply_methods, mirror, stall, viscosity) for n in m.__all__]

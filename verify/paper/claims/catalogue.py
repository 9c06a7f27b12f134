"""The claim catalogue of ``CLAIMS.md``: the order of the claims, the paper's title and the hypotheses they require.

Each claim is declared with its whole spec next to its check (:func:`verify.paper.claims._spec.claim`, in the module
per part of the paper beside this one); the catalogue keeps what is about all of them: the order the report and
``results.json`` list them in (:data:`ORDER`, the paper's), the paper's title, and the hypotheses claims may require
(``capture``: the barrier does not close, Lemma 7 / Theorem 4). :func:`finalize` puts the registry in this order
once every module has declared its claims, and refuses a claim missing from the order or an id of the order that no
module declares. Adding a claim touches its module and :data:`ORDER` (and ``CLAIMS.md`` for a new id of the paper).
"""
from __future__ import annotations

import math

from verify.core import REGISTRY
from verify.paper.params import UNITS, GameParameters

__all__ = ["ORDER", "capture_from_everywhere", "finalize"]

REGISTRY.paper = "Image Feedback based Optimal Control and the Value of Information in a Differential Game"


def capture_from_everywhere(params: GameParameters) -> str | None:
    """The hypothesis ``capture``: ``None`` if the barrier is open for ``params`` (Theorem 4), else why it fails."""
    if not params.barrier_closes:
        return None
    return (f"the barrier closes for these parameters "
            f"(rho_v = {params.rho_v:.6g} >= tan(S)/rho_d = {math.tan(params.S) / params.rho_d:.6g}, "
            f"Lemma 7 / Theorem 4), and this claim assumes capture from everywhere")


REGISTRY.hypothesis("capture", capture_from_everywhere)
#: Eqs. (1)-(4) are invariant under scaling lengths and speeds: every check sees the game in units of l and Vp_max
REGISTRY.set_canonical(GameParameters.canonical, UNITS)

#: every claim id, in the paper's order (then the toolkit's own claims and the corrected statements)
ORDER = (
    # Section 3
    "eq-1", "eq-2",
    # Section 4
    "isaacs-hamiltonian", "adjoint", "usable-part", "table-1", "universal-surface", "dispersal-surface",
    "partition-ocp", "lemma-1", "eq-9", "remark-2",
    # Section 5
    "theorem-1", "corollary-1", "proposition-1", "proposition-2", "lemma-2", "theorem-2",
    # Section 6
    "observation-6-1", "mirror-table", "proposition-3", "lemma-3", "proposition-4", "observation-6-2", "lemma-4",
    "theorem-3", "commutative-diagram", "image-robustness",
    # Appendix A
    "theorem-4", "lemma-5", "lemma-6", "lemma-7", "lemma-8", "lemma-9", "lemma-10", "lemma-11", "theorem-5",
    # beyond the paper
    "value-hji", "value-bounds", "value-solution",
    # corrected statements
    "partition-ocp-corrected", "universal-surface-corrected", "proposition-1-corrected", "mirror-table-corrected",
    "image-robustness-corrected", "lemma-10-corrected", "theorem-5-corrected",
)


def finalize() -> None:
    """Put :data:`verify.core.REGISTRY` in :data:`ORDER` once every claim module is imported (ValueError when the
    order and the declared claims differ, or a corrected statement comes before the claim it corrects)."""
    REGISTRY.reorder(ORDER)

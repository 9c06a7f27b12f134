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
from fractions import Fraction

from verify.core import REGISTRY
from verify.paper.params import DEFAULTS, UNITS, GameParameters

__all__ = ["ORDER", "capture_from_everywhere", "capture_exact", "finalize"]

REGISTRY.paper = "Image Feedback based Optimal Control and the Value of Information in a Differential Game"


def capture_from_everywhere(params: GameParameters) -> str | None:
    """The hypothesis ``capture``: ``None`` if the barrier is open for ``params`` (Theorem 4), else why it fails."""
    if not params.barrier_closes:
        return None
    return (f"the barrier closes for these parameters "
            f"(rho_v = {params.rho_v:.6g} >= tan(S)/rho_d = {math.tan(params.S) / params.rho_d:.6g}, "
            f"Lemma 7 / Theorem 4), and this claim assumes capture from everywhere")


def capture_exact(params: GameParameters) -> tuple[bool, str]:
    """The independent re-check of ``capture``, in exact rational arithmetic on the parameters as written
    (:meth:`GameParameters.exact`): ``(holds, how)``.

    With ``S = arccos(rho_v)``, ``tan(S) = sqrt(1 - rho_v^2) / rho_v``, so for ``0 < rho_v < 1`` and ``rho_d > 0`` the
    barrier closes (``rho_v >= tan(S) / rho_d``, Lemma 7) iff ``rho_v^2 rho_d >= sqrt(1 - rho_v^2)``, iff (both
    sides positive) ``rho_v^4 rho_d^2 >= 1 - rho_v^2``: a comparison of rationals, no arccos, tangent or rounding.
    """
    x = params.exact()
    rho_v, rho_d = Fraction(x["Ve_max"]) / x["Vp_max"], Fraction(x["b"]) / x["l"]
    lhs, rhs = rho_v ** 4 * rho_d ** 2, 1 - rho_v ** 2
    closes = lhs >= rhs
    gap = float(lhs - rhs)
    return not closes, (f"exactly, rho_v^4 rho_d^2 {'>=' if closes else '<'} 1 - rho_v^2 (difference {gap:.3e}, "
                        f"rho_v = {float(rho_v)!r}, rho_d = {float(rho_d)!r}): the barrier {'closes' if closes else 'is open'}")


REGISTRY.hypothesis("capture", capture_from_everywhere, recheck=capture_exact)
#: the paper's own parameters: every claim's expectation is pinned there, so every claim applies (a hypothesis skip
#: there is a deviation, whatever the hypothesis test says)
REGISTRY.set_reference(DEFAULTS)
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
    "value-hji-corrected", "partition-ocp-corrected", "universal-surface-corrected", "proposition-1-corrected", "mirror-table-corrected",
    "image-robustness-corrected", "lemma-10-corrected", "theorem-5-corrected",
)


def finalize() -> None:
    """Put :data:`verify.core.REGISTRY` in :data:`ORDER` once every claim module is imported (ValueError when the
    order and the declared claims differ, or a corrected statement comes before the claim it corrects)."""
    REGISTRY.reorder(ORDER)
    REGISTRY.check_findings()

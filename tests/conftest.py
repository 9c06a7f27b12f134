"""Shared fixtures."""
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared"


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT

#: the public contract: the claim ids of CLAIMS.md
CATALOGUE_IDS = [
    "eq-1", "eq-2", "isaacs-hamiltonian", "adjoint", "usable-part", "table-1", "universal-surface",
    "dispersal-surface", "partition-ocp", "lemma-1", "eq-9", "remark-2", "theorem-1", "corollary-1",
    "proposition-1", "proposition-2", "lemma-2", "theorem-2", "observation-6-1", "mirror-table", "proposition-3",
    "lemma-3", "proposition-4", "observation-6-2", "lemma-4", "theorem-3", "commutative-diagram", "image-robustness",
    "theorem-4", "lemma-5", "lemma-6", "lemma-7", "lemma-8", "lemma-9", "lemma-10", "lemma-11", "theorem-5",
    "value-hji", "value-bounds",
]


@pytest.fixture(scope="session")
def catalogue_ids() -> list[str]:
    return list(CATALOGUE_IDS)

"""Shared fixtures."""
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared"
CLAIMS_MD = SHARED / "CLAIMS.md"


def claims_md_ids(path: Path = CLAIMS_MD) -> list[str] | None:
    """The claim ids of ``CLAIMS.md`` in their order (the list items that start with backquoted ids), or ``None``
    when the file is not beside this checkout."""
    if not path.exists():
        return None
    ids: list[str] = []
    for line in path.read_text(encoding="utf-8").splitlines():
        m = re.match(r"^- (`[a-z0-9-]+`(?:, `[a-z0-9-]+`)*)", line)
        if m:
            ids.extend(i for i in re.findall(r"`([a-z0-9-]+)`", m.group(1)) if i not in ids)
    return ids


def _registry_ids() -> list[str]:
    import verify.paper.claims  # noqa: F401  (declares the catalogue)
    from verify.core import REGISTRY
    return REGISTRY.ids()


def corrected_ids(listed: list[str]) -> list[str]:
    """The registry's ``<id>-corrected`` claims whose ``<id>`` is in ``listed``: CLAIMS.md states the convention
    (Corrected statements) instead of listing each one."""
    import verify.paper.claims  # noqa: F401
    from verify.core import REGISTRY
    return [c.id for c in REGISTRY if c.corrects is not None and c.corrects in listed]


def _catalogue_ids() -> list[str]:
    listed = claims_md_ids()
    if listed is None:
        return _registry_ids()
    return listed + corrected_ids(listed)


#: the public contract: the claim ids of CLAIMS.md when it is present, with the ``<id>-corrected`` claims of its
#: Corrected statements convention (compared to the registry by tests/core/test_registry.py), else the registry's own
#: (derived, never typed: adding a claim touches the catalogue and the module of its check only)
CATALOGUE_IDS = _catalogue_ids()


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT


@pytest.fixture(scope="session")
def catalogue_ids() -> list[str]:
    return list(CATALOGUE_IDS)

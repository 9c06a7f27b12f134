"""Shared fixtures; :func:`quick_run`, the quick pipeline run once per test session, which every pipeline-level
assertion reads."""
import fcntl
import json
import os
import re
import subprocess
import sys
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


def _session_dir(tmp_path_factory) -> Path:
    """A directory shared by every xdist worker of this test session (the session's own under plain pytest)."""
    uid = os.environ.get("PYTEST_XDIST_TESTRUNUID")
    base = tmp_path_factory.getbasetemp()
    return (base.parent / f"session-{uid}") if uid else (base / "session")


@pytest.fixture(scope="session")
def quick_run(tmp_path_factory):
    """The quick pipeline at the paper's parameters, as a user runs it (``python -m verify --quick``: the runner, the
    one cache, ``results.json``, the figures, the report and its PDF when TeX is there), once per test session: the
    first xdist worker to ask runs it under a lock, the others read what it wrote.

    Returns ``(out, proc, data)``: the output directory (``results.json``, ``figures/``, ``proof-check.tex``,
    ``build/``), the command's ``{"returncode", "stdout", "stderr"}`` and the parsed ``results.json``.
    """
    out = _session_dir(tmp_path_factory) / "quick-run"
    out.mkdir(parents=True, exist_ok=True)
    with open(out.parent / "quick-run.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        done = out / "proc.json"
        if not done.exists():
            proc = subprocess.run([sys.executable, "-m", "verify", "--quick", "--json", str(out / "results.json"),
                                   "--figures", str(out / "figures")], capture_output=True, text=True, timeout=1200,
                                  cwd=ROOT, env={**os.environ, "VERIFY_PROGRESS": "0"})
            done.write_text(json.dumps({"returncode": proc.returncode, "stdout": proc.stdout, "stderr": proc.stderr}))
    proc = json.loads(done.read_text())
    data = json.loads((out / "results.json").read_text()) if (out / "results.json").exists() else {}
    return out, proc, data


@pytest.fixture(scope="session")
def quick_records(quick_run):
    """The quick run's claim records (``results.json``'s ``claims``), for tests about one claim at the paper's
    parameters: they read the session's one run instead of running the check again."""
    _, proc, data = quick_run
    assert data.get("claims"), proc["stderr"][-3000:]
    return data["claims"]

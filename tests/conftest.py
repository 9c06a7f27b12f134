"""Shared fixtures; :func:`quick_run`, the quick pipeline run once per test session, which every pipeline-level
assertion reads."""
import json
import os
import re
import signal
import subprocess
import shutil
import sys
import tempfile
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared"
CLAIMS_MD = SHARED / "CLAIMS.md"

#: one cache of the code-only entries (the SymPy derivations: ``verify.core.cache.pure_cache``) for every process of
#: the session: the xdist workers, the atlas's workers, the command lines the tests start. Set here, before anything
#: imports ``derivations``, by the first process (the xdist controller; its workers inherit it). Without it each
#: process with a fresh or no claim cache derived them again: 60 derivations, about 60 s of a cold session.
#: The quick pipeline runs without it, as a user's run does.
PURE_ENV = "VERIFY_PURE_CACHE"
_OWN_PURE = PURE_ENV not in os.environ
if _OWN_PURE:
    os.environ[PURE_ENV] = tempfile.mkdtemp(prefix="verify-test-derivations-")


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


QUICK_FIXTURES = ("quick_run", "quick_records")
QUICK_TIMEOUT = 1200.0


def _session_dir(base: Path) -> Path:
    """A directory shared by every process of this test session: the xdist controller's basetemp (each worker's is a
    folder of it), or the plain session's own."""
    return (base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base) / "session"


def _quick_dir(config) -> Path:
    return _session_dir(config._tmp_path_factory.getbasetemp()) / "quick-run"


def _uses_quick_run(item) -> bool:
    return any(f in getattr(item, "fixturenames", ()) for f in QUICK_FIXTURES)


def _start_quick_run(out: Path) -> None:
    """Start the quick pipeline in the background, once per session (the first process to create ``out`` starts it):
    it runs beside the tests that do not read it, and :func:`quick_run` waits for its ``proc.json``."""
    out.parent.mkdir(parents=True, exist_ok=True)
    try:
        out.mkdir()
    except FileExistsError:
        return
    cmd = [sys.executable, str(Path(__file__).with_name("quick_pipeline.py")), str(out)]
    env = {k: v for k, v in os.environ.items() if k != PURE_ENV}
    proc = subprocess.Popen(cmd, cwd=ROOT, env={**env, "VERIFY_PROGRESS": "0"}, start_new_session=True,
                            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    (out / "pid").write_text(str(proc.pid))


def pytest_collection_modifyitems(config, items):
    """Scheduling only (no test depends on another's order): files with ``slow`` tests first, so that ``--dist loadfile
    (with ``--no-loadscope-reorder``) hands out the long ones before the short ones, and the files that read the
    session's quick run last, so that they find it done instead of waiting for it; the order inside a file is kept."""
    files: dict[str, list] = {}
    for item in items:
        files.setdefault(item.nodeid.split("::")[0], []).append(item)

    def key(name):
        its = files[name]
        return (any(_uses_quick_run(i) for i in its), -sum(1 for i in its if i.get_closest_marker("slow")))

    items[:] = [i for name in sorted(files, key=key) for i in files[name]]


def pytest_collection_finish(session):
    if any(_uses_quick_run(i) for i in session.items):
        _start_quick_run(_quick_dir(session.config))


def pytest_sessionfinish(session, exitstatus):
    """The controller (or the plain session) stops a quick run nobody waited for (``-x``, Ctrl-C, a selection)."""
    if os.environ.get("PYTEST_XDIST_WORKER"):
        return
    if _OWN_PURE:
        shutil.rmtree(os.environ[PURE_ENV], ignore_errors=True)
    out = _quick_dir(session.config)
    if (out / "pid").exists() and not (out / "proc.json").exists():
        try:
            os.killpg(int((out / "pid").read_text()), signal.SIGTERM)
        except (ProcessLookupError, PermissionError, ValueError):
            pass


@pytest.fixture(scope="session")
def quick_run(request):
    """The quick pipeline at the paper's parameters, as a user runs it (``python -m verify --quick``: the runner, the
    one cache, ``results.json``, the figures, the report and its PDF when TeX is there), once per test session: it
    starts in the background when the collection holds a test that reads it (:func:`pytest_collection_finish`), and
    this waits for it.

    Returns ``(out, proc, data)``: the output directory (``results.json``, ``figures/``, ``proof-check.tex``,
    ``build/``), the command's ``{"returncode", "stdout", "stderr"}`` and the parsed ``results.json``.
    """
    out = _quick_dir(request.config)
    _start_quick_run(out)
    done, t0 = out / "proc.json", time.monotonic()
    while not done.exists():
        if time.monotonic() - t0 > QUICK_TIMEOUT:
            pytest.fail(f"the session's quick pipeline did not finish within {QUICK_TIMEOUT:.0f} s ({out})")
        time.sleep(0.2)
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

"""The one disk cache: content-addressed, validated, keyed by the code that computes each entry.

Every cached thing of a run (a claim's record, a batch of OCP solves, an HJI field) is an *entry* of one
namespace under one root (``.cache/`` of the repository, or ``VERIFY_CACHE``). Its key is the SHA-256 of

* the namespace and the caller's data (parameters, depth, sample counts: anything the entry depends on),
* the *code* that computes it: the source of the named modules and of every module of the repository they import,
  directly or not, found statically (:func:`code_digest`), so a change to an unrelated module keeps the entry and a
  change to any module on its path drops it; no list of files is kept by hand,
* the versions of the packages the caller names.

An entry is written atomically with a keyed digest (HMAC-SHA256) over its namespace, its key and its payload; a
read checks it (a file edited by hand, moved to another key, copied from another cache or truncated is not trusted)
and the caller's own validation, and returns ``None`` when either fails: the entry is then recomputed, never
reported. The digest's key is the cache's own secret, :data:`SECRET` in the root (32 random bytes, mode 0600,
created atomically on first use): without it a hand-edited entry with its digest recomputed would pass. A missing
secret is made anew, so every older entry is untrusted and recomputed; an unreadable one turns the cache off. A
lock per key keeps two processes from computing the same entry twice. A cache that cannot be read or written (a
file where a directory should be, no permission, a full disk) is turned off for the rest of the process with one
warning, never a crash; a run checks it before it forks its workers (:meth:`Cache.usable`), so they inherit the
verdict instead of each warning again. Paper-neutral (``verify.core``).
"""
from __future__ import annotations

import ast
import contextlib
import fcntl
import hashlib
import hmac
import io
import json
import os
import secrets
import stat
import sys
import tempfile
import warnings
from functools import lru_cache
from pathlib import Path
from typing import Any, Callable, Iterable, Iterator, Mapping

from verify.core.io import ROOT, versions, write_bytes_atomic, write_json_atomic

__all__ = ["Cache", "code_digest", "module_closure", "DEFAULT_ROOT", "run_root", "current_run_root", "child_env", "SECRET",
           "NO_CACHE_ENV", "PURE_CACHE_ENV", "pure_cache"]

#: the cache's root directory (``VERIFY_CACHE`` overrides it; an empty one is unset, not the current directory)
DEFAULT_ROOT = Path(os.environ.get("VERIFY_CACHE") or ROOT / ".cache")
#: the file of the root holding the cache's secret, the key of every entry's digest
SECRET = "secret.key"
_SECRET_BYTES = 32
#: the roots this process found unusable (each warned about once; a forked worker inherits them), with the reason
_UNUSABLE: dict[str, str] = {}
#: the top-level packages of the repository whose modules a code digest follows
_PACKAGES = ("verify", "derivations")


def _module_file(name: str, root: Path) -> Path | None:
    """The source file of module ``name`` in the repository at ``root`` (``None`` outside it)."""
    parts = name.split(".")
    if parts[0] not in _PACKAGES:
        return None
    base = root.joinpath(*parts)
    for cand in (base.with_suffix(".py"), base / "__init__.py"):
        if cand.is_file():
            return cand
    return None


def _imports(path: Path, name: str) -> frozenset[str]:
    """The repository modules ``path`` (module ``name``) imports anywhere in its body, statically (parsed once per
    content of the file in a process: every claim's key walks the same modules)."""
    return _parsed_imports(path.read_bytes(), name, path.name == "__init__.py")


@lru_cache(maxsize=1024)
def _parsed_imports(source: bytes, name: str, is_package: bool) -> frozenset[str]:
    tree = ast.parse(source.decode("utf-8"))
    package = name if is_package else name.rpartition(".")[0]
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[:len(base) - (node.level - 1)] if node.level > 1 else base
                mod = ".".join(base + ([node.module] if node.module else []))
            else:
                mod = node.module or ""
            out.add(mod)
            out.update(f"{mod}.{a.name}" for a in node.names)   # `from pkg import submodule`
    return frozenset(out)


def module_closure(modules: Iterable[str], root: Path = ROOT) -> list[Path]:
    """The source files of ``modules`` and of every repository module they import, transitively (and the
    ``__init__`` of each package on the way, which Python runs first), sorted.

    The graph is static (``ast``): imports inside functions count; a module loaded by name at run time (a
    subprocess's ``-m``, ``importlib``) must be named by the caller.
    """
    seen: dict[str, Path] = {}
    todo = list(modules)
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        path = _module_file(name, root)
        if path is None:
            continue
        seen[name] = path
        parts = name.split(".")
        todo.extend(".".join(parts[:i]) for i in range(1, len(parts)))   # the parent packages
        todo.extend(m for m in _imports(path, name) if m.split(".")[0] in _PACKAGES)
    return sorted(set(seen.values()))


@lru_cache(maxsize=256)
def _closure_digest(modules: tuple[str, ...], root: str, stamp: tuple) -> str:
    h = hashlib.sha256()
    for path in module_closure(modules, Path(root)):
        h.update(str(path.relative_to(root)).encode())
        h.update(b"\0")
        h.update(path.read_bytes())
    return h.hexdigest()


def _tree_stamp(root: Path) -> tuple:
    """A cheap stamp of the repository's sources (paths, sizes, modification times): a memo key, not a digest."""
    out = []
    for pkg in _PACKAGES:
        for p in sorted((root / pkg).rglob("*.py")):
            st = p.stat()
            out.append((str(p), st.st_size, st.st_mtime_ns))
    return tuple(out)


def code_digest(*modules: str, root: Path = ROOT) -> str:
    """SHA-256 over the sources of ``modules`` and everything of the repository they import (:func:`module_closure`)."""
    return _closure_digest(tuple(sorted(modules)), str(root), _tree_stamp(root))


def _read_secret(path: Path) -> bytes:
    """The secret in ``path``: a regular file of exactly :data:`_SECRET_BYTES` bytes (``FileNotFoundError`` if there is
    none, another ``OSError`` if it is something else)."""
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))   # NONBLOCK: a FIFO does not hang
    try:
        st = os.fstat(fd)
        data = os.read(fd, _SECRET_BYTES + 1) if stat.S_ISREG(st.st_mode) else b""
    finally:
        os.close(fd)
    if len(data) != _SECRET_BYTES:
        raise OSError(f"not a regular file of {_SECRET_BYTES} bytes (delete it to start the cache afresh): {path}")
    return data


def _secret_of(root: Path) -> bytes:
    """The secret of the cache at ``root``, created (random, mode 0600, atomically: of two first runs one secret wins
    and both use it) when missing."""
    path = root / SECRET
    try:
        return _read_secret(path)
    except FileNotFoundError:
        pass
    write_bytes_atomic(path, secrets.token_bytes(_SECRET_BYTES), mode=0o600, replace=False)
    return _read_secret(path)


#: set to ``1`` in a child process's environment, the run that started it had the cache off (:func:`child_env`)
NO_CACHE_ENV = "VERIFY_NO_CACHE"
#: the root of the current run's cache (``None``: off), which ``Cache()`` follows; :func:`run_root` sets it
_RUN_ROOT: list[Path | None] = [None if os.environ.get(NO_CACHE_ENV) == "1" else DEFAULT_ROOT]
_FOLLOW_RUN = object()


def current_run_root() -> Path | None:
    """The cache root of the run in progress (:func:`run_root`), else :data:`DEFAULT_ROOT`."""
    return _RUN_ROOT[0]


#: a cache root for entries that are pure functions of their code (no parameters, no depth: derivations), shared by
#: runs that otherwise go without the cache (the fault harness's probes: :func:`pure_cache`)
PURE_CACHE_ENV = "VERIFY_PURE_CACHE"


def pure_cache() -> Cache:
    """The cache of entries that depend on their code alone: under ``VERIFY_PURE_CACHE`` when that is set (the fault
    harness gives its probes, which run without the cache, one such root per harness run, so that a fault outside a
    derivation's code does not re-derive it; a fault inside changes the entry's key), else the run's (:class:`Cache`
    following :func:`run_root`, so off under ``--no-cache``)."""
    where = os.environ.get(PURE_CACHE_ENV)
    return Cache(Path(where)) if where else Cache()


def child_env(env: Mapping[str, str]) -> dict[str, str]:
    """``env`` for a child interpreter that follows this run's cache: its root as ``VERIFY_CACHE``, or, with the cache
    off (``--no-cache``), ``VERIFY_NO_CACHE=1`` (a fresh interpreter does not inherit :func:`run_root`)."""
    out = dict(env)
    root = _RUN_ROOT[0]
    if root is None:
        out[NO_CACHE_ENV] = "1"
    else:
        out.pop(NO_CACHE_ENV, None)
        out["VERIFY_CACHE"] = str(root)
    return out


@contextlib.contextmanager
def run_root(root: Path | None) -> Iterator[None]:
    """Within the block, every ``Cache()`` made without a root (the OCP batches', the HJI fields') uses ``root``
    (``None``: off), so that a run's ``--no-cache`` or its own cache directory reaches every entry, not only the
    claim records; forked workers inherit it. The previous root comes back after the block."""
    before = _RUN_ROOT[0]
    _RUN_ROOT[0] = None if root is None else Path(root)
    try:
        yield
    finally:
        _RUN_ROOT[0] = before


class Cache:
    """The cache under ``root`` (default: the run's, :func:`run_root`, else :data:`DEFAULT_ROOT`); ``Cache(None)`` is
    off (every read misses, nothing is written).

    Parameters
    ----------
    root : pathlib.Path or None
        The directory holding one sub-directory per namespace (and :data:`SECRET`).
    """

    def __init__(self, root: Path | None | object = _FOLLOW_RUN) -> None:
        self._root = root if root is _FOLLOW_RUN or root is None else Path(root)

    @property
    def root(self) -> Path | None:
        """The directory (``None``: off); a cache made without one follows the run's (:func:`run_root`)."""
        return _RUN_ROOT[0] if self._root is _FOLLOW_RUN else self._root

    @property
    def enabled(self) -> bool:
        """Whether the cache reads and writes at all (not when off, nor once found unusable in this process)."""
        return self.root is not None and os.path.abspath(self.root) not in _UNUSABLE

    def usable(self, namespace: str) -> bool:
        """Whether the cache works for ``namespace``: its secret read (or made) and a file written into the namespace's
        directory. A failure turns the cache off for this process with one warning; a run asks before it forks its
        workers, so that they inherit the answer."""
        if not self.enabled or self._secret() is None:
            return False
        try:
            (self.root / namespace).mkdir(parents=True, exist_ok=True)
            with tempfile.NamedTemporaryFile(dir=self.root / namespace, prefix=".probe-", delete=True):
                pass
        except OSError as exc:
            self._fail(exc)
            return False
        return True

    def key(self, namespace: str, data: Mapping[str, Any], code: Iterable[str] = (),
            packages: Iterable[str] = ()) -> str:
        """The key of an entry: ``namespace``, the caller's ``data`` (JSON-serializable), the digest of the ``code``
        modules (:func:`code_digest`) and the versions of ``packages`` (with Python's)."""
        installed = versions(tuple(packages))
        blob = {"namespace": namespace, "data": data, "code": code_digest(*code) if code else "",
                "versions": {pkg: installed.get(pkg, "missing") for pkg in packages}, "python": sys.version.split()[0]}
        return hashlib.sha256(json.dumps(blob, sort_keys=True, default=str).encode()).hexdigest()[:32]

    def _path(self, namespace: str, key: str, suffix: str) -> Path:
        assert self.root is not None
        return self.root / namespace / f"{key}{suffix}"

    def _fail(self, exc: Exception) -> None:
        """Turn the cache off for the rest of this process, with one warning (the first failure's)."""
        where = os.path.abspath(self.root)
        if where not in _UNUSABLE:
            _UNUSABLE[where] = f"{type(exc).__name__}: {exc}"
            warnings.warn(f"the cache under {self.root} is not usable ({_UNUSABLE[where]}); going on without it",
                          RuntimeWarning, stacklevel=3)

    def _secret(self) -> bytes | None:
        """The secret (read afresh: another process may have just made it), or ``None`` with the cache turned off."""
        try:
            return _secret_of(self.root)
        except OSError as exc:
            self._fail(exc)
            return None

    def _digest(self, namespace: str, key: str, payload: bytes) -> str | None:
        """HMAC-SHA256 with the cache's secret over the namespace, the key and the payload (``None``: no secret)."""
        secret = self._secret()
        if secret is None:
            return None
        return hmac.new(secret, namespace.encode() + b"\0" + key.encode() + b"\0" + payload, hashlib.sha256).hexdigest()

    def _read(self, path: Path, text: bool = False) -> bytes | str | None:
        """The content of the entry file ``path``; ``None`` for a miss (no such file) or a failure (which turns the
        cache off, :meth:`_fail`)."""
        try:
            return path.read_text(encoding="utf-8") if text else path.read_bytes()
        except FileNotFoundError:
            return None
        except UnicodeDecodeError:   # a damaged entry, not an unusable cache
            return None
        except OSError as exc:
            self._fail(exc)
            return None

    @staticmethod
    def _matches(found: Any, expected: str | None) -> bool:
        return expected is not None and isinstance(found, str) and hmac.compare_digest(found, expected)

    # ----- JSON entries -----------------------------------------------------------------------------------------
    def get_json(self, namespace: str, key: str, valid: Callable[[Any], bool] = lambda _: True) -> Any | None:
        """The payload of a JSON entry, or ``None`` when there is none, its digest fails (it does not belong to this
        namespace, key and cache, or it was edited) or ``valid(payload)`` is false."""
        if not self.enabled:
            return None
        text = self._read(self._path(namespace, key, ".json"), text=True)
        if text is None:
            return None
        try:
            blob = json.loads(text)
        except ValueError:
            return None
        if not (isinstance(blob, dict) and set(blob) == {"payload", "hmac"}):
            return None
        canonical = json.dumps(blob["payload"], sort_keys=True, default=str).encode()
        if not self._matches(blob["hmac"], self._digest(namespace, key, canonical)):
            return None
        try:
            return blob["payload"] if valid(blob["payload"]) else None
        except Exception:   # a validator that breaks on a strange payload: not trusted
            return None

    def put_json(self, namespace: str, key: str, payload: Any) -> Any:
        """Write a JSON entry atomically (the payload as read back: JSON turns int keys into strings) and return that
        read-back form; an unusable cache is warned about once and skipped."""
        stored = json.loads(json.dumps(payload, default=str))
        if self.enabled:
            canonical = json.dumps(stored, sort_keys=True, default=str).encode()
            digest = self._digest(namespace, key, canonical)
            if digest is None:
                return stored
            try:
                write_json_atomic(self._path(namespace, key, ".json"), {"payload": stored, "hmac": digest})
            except OSError as exc:
                self._fail(exc)
        return stored

    # ----- binary entries (NumPy archives) ----------------------------------------------------------------------
    def get_bytes(self, namespace: str, key: str, suffix: str = ".bin") -> bytes | None:
        """The bytes of a binary entry, or ``None`` when there is none or its digest (a sidecar file) fails."""
        if not self.enabled:
            return None
        path = self._path(namespace, key, suffix)
        data = self._read(path)
        digest = self._read(path.with_name(path.name + ".hmac"), text=True) if data is not None else None
        if data is None or digest is None:
            return None
        return data if self._matches(digest.strip(), self._digest(namespace, key, data)) else None

    def put_bytes(self, namespace: str, key: str, data: bytes, suffix: str = ".bin") -> None:
        """Write a binary entry and its digest atomically (the digest last, so a reader never trusts half a file)."""
        if not self.enabled:
            return
        digest = self._digest(namespace, key, data)
        if digest is None:
            return
        path = self._path(namespace, key, suffix)
        try:
            write_bytes_atomic(path, data)
            write_bytes_atomic(path.with_name(path.name + ".hmac"), digest.encode())
        except OSError as exc:
            self._fail(exc)

    def get_npz(self, namespace: str, key: str) -> Any | None:
        """A NumPy archive entry (:func:`numpy.load` of its validated bytes), or ``None``."""
        data = self.get_bytes(namespace, key, ".npz")
        if data is None:
            return None
        import numpy as np   # lazily: the core needs NumPy only for array entries
        try:
            with np.load(io.BytesIO(data), allow_pickle=False) as z:
                return {k: z[k] for k in z.files}
        except (OSError, ValueError):
            return None

    def put_npz(self, namespace: str, key: str, **arrays: Any) -> None:
        """Write a NumPy archive entry."""
        import numpy as np   # lazily: the core needs NumPy only for array entries
        buf = io.BytesIO()
        np.savez(buf, **arrays)
        self.put_bytes(namespace, key, buf.getvalue(), ".npz")

    # ----- one computation per key ------------------------------------------------------------------------------
    @contextlib.contextmanager
    def lock(self, namespace: str, keys: Iterable[str]) -> Iterator[None]:
        """Hold an exclusive lock per key (taken in sorted order: two processes never deadlock), so that an entry is
        computed once; a cache that cannot hold locks is turned off (one warning) and the body runs unlocked."""
        handles = []
        try:
            if self.enabled:
                try:
                    (self.root / namespace).mkdir(parents=True, exist_ok=True)
                    for k in sorted(set(keys)):
                        fh = open(self._path(namespace, k, ".lock"), "w")
                        handles.append(fh)
                        fcntl.flock(fh, fcntl.LOCK_EX)
                except OSError as exc:
                    self._fail(exc)
            yield
        finally:
            for fh in handles:
                fh.close()

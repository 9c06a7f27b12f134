"""The one disk cache: content-addressed, validated, keyed by the code that computes each entry.

Every cached thing of a run (a claim's record, a batch of OCP solves, an HJI field) is an *entry* of one
namespace under one root (``.cache/`` of the repository, or ``VERIFY_CACHE``). Its key is the SHA-256 of

* the namespace and the caller's data (parameters, depth, sample counts: anything the entry depends on),
* the *code* that computes it: the source of the named modules and of every module of the repository they import,
  directly or not, found statically (:func:`code_digest`), so a change to an unrelated module keeps the entry and a
  change to any module on its path drops it; no list of files is kept by hand,
* the versions of the packages the caller names.

An entry is written atomically with a digest over its namespace, its key and its payload; a read checks the
digest (a file edited by hand, moved to another key or truncated is not trusted) and the caller's own
validation, and returns ``None`` when either fails: the entry is then recomputed, never reported. A lock per key
keeps two processes from computing the same entry twice. An unwritable cache is skipped with a warning, never a
crash. Paper-neutral (``verify.core``).
"""
from __future__ import annotations

import ast
import contextlib
import fcntl
import hashlib
import io
import json
import os
import sys
import warnings
from functools import lru_cache
from pathlib import Path
from typing import Any, Callable, Iterable, Iterator, Mapping

from verify.core.io import ROOT, versions, write_bytes_atomic, write_json_atomic

__all__ = ["Cache", "code_digest", "module_closure", "DEFAULT_ROOT"]

#: the cache's root directory (``VERIFY_CACHE`` overrides it)
DEFAULT_ROOT = Path(os.environ.get("VERIFY_CACHE", ROOT / ".cache"))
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


def _imports(path: Path, name: str) -> set[str]:
    """The repository modules ``path`` (module ``name``) imports anywhere in its body, statically."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    package = name if path.name == "__init__.py" else name.rpartition(".")[0]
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
    return out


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


class Cache:
    """The cache under ``root`` (default :data:`DEFAULT_ROOT`); ``Cache(None)`` is off (every read misses, nothing is
    written).

    Parameters
    ----------
    root : pathlib.Path or None
        The directory holding one sub-directory per namespace.
    """

    def __init__(self, root: Path | None = DEFAULT_ROOT) -> None:
        self.root = None if root is None else Path(root)
        self._warned = False

    @property
    def enabled(self) -> bool:
        """Whether the cache reads and writes at all."""
        return self.root is not None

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

    @staticmethod
    def _digest(namespace: str, key: str, payload: bytes) -> str:
        return hashlib.sha256(namespace.encode() + b"\0" + key.encode() + b"\0" + payload).hexdigest()

    def _warn(self, exc: Exception) -> None:
        if not self._warned:
            warnings.warn(f"the cache under {self.root} is not usable ({type(exc).__name__}: {exc}); going on without it",
                          RuntimeWarning, stacklevel=3)
            self._warned = True

    # ----- JSON entries -----------------------------------------------------------------------------------------
    def get_json(self, namespace: str, key: str, valid: Callable[[Any], bool] = lambda _: True) -> Any | None:
        """The payload of a JSON entry, or ``None`` when there is none, its digest fails (it does not belong to this
        namespace and key, or it was edited) or ``valid(payload)`` is false."""
        if not self.enabled:
            return None
        try:
            blob = json.loads(self._path(namespace, key, ".json").read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        if not (isinstance(blob, dict) and set(blob) == {"payload", "digest"}):
            return None
        canonical = json.dumps(blob["payload"], sort_keys=True, default=str).encode()
        if blob["digest"] != self._digest(namespace, key, canonical):
            return None
        try:
            return blob["payload"] if valid(blob["payload"]) else None
        except Exception:   # a validator that breaks on a strange payload: not trusted
            return None

    def put_json(self, namespace: str, key: str, payload: Any) -> Any:
        """Write a JSON entry atomically (the payload as read back: JSON turns int keys into strings) and return that
        read-back form; an unwritable cache is warned about once and skipped."""
        stored = json.loads(json.dumps(payload, default=str))
        if self.enabled:
            canonical = json.dumps(stored, sort_keys=True, default=str).encode()
            try:
                write_json_atomic(self._path(namespace, key, ".json"),
                                  {"payload": stored, "digest": self._digest(namespace, key, canonical)})
            except OSError as exc:
                self._warn(exc)
        return stored

    # ----- binary entries (NumPy archives) ----------------------------------------------------------------------
    def get_bytes(self, namespace: str, key: str, suffix: str = ".bin") -> bytes | None:
        """The bytes of a binary entry, or ``None`` when there is none or its digest (a sidecar file) fails."""
        if not self.enabled:
            return None
        try:
            data = self._path(namespace, key, suffix).read_bytes()
            digest = self._path(namespace, key, suffix + ".sha256").read_text().strip()
        except OSError:
            return None
        return data if digest == self._digest(namespace, key, data) else None

    def put_bytes(self, namespace: str, key: str, data: bytes, suffix: str = ".bin") -> None:
        """Write a binary entry and its digest atomically (the digest last, so a reader never trusts half a file)."""
        if not self.enabled:
            return
        path = self._path(namespace, key, suffix)
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            for target, content in ((path, data), (path.with_name(path.name + ".sha256"),
                                                   self._digest(namespace, key, data).encode())):
                write_bytes_atomic(target, content)
        except OSError as exc:
            self._warn(exc)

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
        computed once; a cache that cannot hold locks is warned about and the body runs unlocked."""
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
                    self._warn(exc)
            yield
        finally:
            for fh in handles:
                fh.close()

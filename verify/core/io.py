"""Low-level helpers shared by the runner, the command line and the benchmarks: the repository root, the
reproducibility record of the environment, and atomic writers.

This module imports nothing from the package (``tests/test_imports.py`` checks it), so any module may use it
without an import circle.
"""
from __future__ import annotations

import json
import os
import platform
import secrets
import subprocess
import sys
from importlib import metadata
from functools import lru_cache
from pathlib import Path
from typing import Any

__all__ = ["ROOT", "PACKAGES", "versions", "git_commit", "environment", "write_bytes_atomic", "write_json_atomic",
           "save_figure", "figure_min_font", "MIN_FONT_KEYWORD", "run_entry_point"]

#: the repository root (the directory holding ``verify/`` and ``derivations/``)
ROOT = Path(__file__).resolve().parents[2]

#: the packages whose versions are recorded (and enter the result cache's key)
PACKAGES = ("sympy", "numpy", "scipy", "matplotlib", "jinja2", "tqdm", "python-flint", "casadi",
            "jax", "hj_reachability",
            "cvxpy", "clarabel")


def versions(packages: tuple[str, ...] = PACKAGES) -> dict[str, str]:
    """The installed version of each of ``packages`` (those not installed are left out).

    Parameters
    ----------
    packages : tuple of str
        Distribution names.

    Returns
    -------
    dict
        Name -> version string.
    """
    return dict(_versions(tuple(packages)))


@lru_cache(maxsize=64)
def _versions(packages: tuple[str, ...]) -> tuple[tuple[str, str], ...]:
    # once per process: reading the distributions' metadata costs ~1 ms a package, and every cache key asks
    out = []
    for name in packages:
        try:
            out.append((name, metadata.version(name)))
        except metadata.PackageNotFoundError:
            pass
    return tuple(out)


def git_commit(root: Path = ROOT) -> str | None:
    """The checked-out commit of ``root`` (``-dirty`` appended when tracked files changed), or ``None``.

    Parameters
    ----------
    root : Path
        A directory inside the git work tree.

    Returns
    -------
    str or None
        The commit hash, or ``None`` without git or outside a repository.
    """
    try:
        r = subprocess.run(["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=10)
        commit = r.stdout.strip() if r.returncode == 0 else None
        if commit:
            dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no"], cwd=root,
                                   capture_output=True, text=True, timeout=10).stdout.strip()
            return commit + ("-dirty" if dirty else "")
    except (OSError, subprocess.SubprocessError):
        pass
    return None


def environment() -> dict[str, Any]:
    """Python, platform, package versions and git commit, for the reproducibility appendix.

    Returns
    -------
    dict
        ``python``, ``platform``, ``packages``, ``git_commit`` and ``cpu_count``.
    """
    return {"python": platform.python_version(), "platform": platform.platform(),
            "packages": versions(), "git_commit": git_commit(), "cpu_count": os.cpu_count()}


def write_bytes_atomic(path: Path, data: bytes, mode: int = 0o666, replace: bool = True) -> bool:
    """Write ``data`` to ``path`` through a new temporary file beside it and an atomic rename: a reader sees the old
    file or the new one, never half of it.

    Parameters
    ----------
    path : Path
        The target; its directory is created if missing.
    data : bytes
        The content.
    mode : int, optional
        The permission bits of the new file before the umask: the default 0o666 gives the usual 0644 under umask
        022 (``tempfile.mkstemp`` would give 0600 whatever the umask); 0o600 for a secret.
    replace : bool, optional
        Replace an existing ``path`` (default). If False, ``path`` is created only if it does not exist, atomically
        (a hard link of the complete temporary file): of two writers, one wins and neither sees half a file.

    Returns
    -------
    bool
        Whether ``path`` now holds ``data`` (False: ``replace`` is False and ``path`` existed).
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    flags = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0)
    for _ in range(100):   # O_EXCL: a fresh file, never another writer's (a name taken is drawn again)
        tmp = path.with_name(f".{path.name}.{secrets.token_hex(6)}.tmp")
        try:
            fd = os.open(tmp, flags, mode)
            break
        except FileExistsError:
            continue
    else:  # pragma: no cover
        raise FileExistsError(f"no free temporary name beside {path}")
    try:
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
        if replace:
            os.replace(tmp, path)
            return True
        try:
            os.link(tmp, path)   # never replaces: the first writer's file stays
        except FileExistsError:
            return False
        finally:
            tmp.unlink(missing_ok=True)
        return True
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_json_atomic(path: Path, data: Any) -> None:
    """Write JSON to ``path`` atomically (:func:`write_bytes_atomic`, so mode 0644 under the usual umask).

    Parameters
    ----------
    path : Path
        The target; its directory is created if missing.
    data : object
        A JSON-serializable document.
    """
    write_bytes_atomic(path, (json.dumps(data, indent=1, sort_keys=False) + "\n").encode("utf-8"))


#: the PDF keyword under which :func:`save_figure` records a figure's smallest font size (pt, at its drawn size)
MIN_FONT_KEYWORD = "min-font-pt"


def figure_min_font(fig: Any) -> float | None:
    """The smallest font size (pt) of the visible, non-empty texts of a matplotlib figure at its drawn size (tick
    labels, labels, legends, annotations; a mathtext sub- or superscript is smaller than its text's size, which is
    what is counted); None if it has no text."""
    from matplotlib.text import Text  # lazily: only checks that draw load matplotlib
    sizes = [t.get_fontsize() for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip()]
    return min(sizes) if sizes else None


def save_figure(fig: Any, figure_dir: Path, name: str) -> str:
    """Write the matplotlib figure ``fig`` as ``name.pdf`` and ``name.png`` into ``figure_dir`` (created if missing),
    close it, and return ``name.pdf`` (the file name a record's figure entry holds). The PDF's keywords carry its
    smallest font size (``min-font-pt=...``, :func:`figure_min_font`), so that the report can state it at print
    size."""
    import matplotlib.pyplot as plt  # lazily: only checks that draw load matplotlib
    figure_dir = Path(figure_dir)
    figure_dir.mkdir(parents=True, exist_ok=True)
    smallest = figure_min_font(fig)
    meta = {"Keywords": f"{MIN_FONT_KEYWORD}={smallest:g}"} if smallest is not None else {}
    fig.savefig(figure_dir / f"{name}.pdf", bbox_inches="tight", dpi=200, metadata=meta)   # dpi: of rasterized meshes
    fig.savefig(figure_dir / f"{name}.png", dpi=150, bbox_inches="tight")
    plt.close(fig)
    return f"{name}.pdf"


def run_entry_point(main: Any) -> None:
    """``sys.exit(main())`` for a ``python -m`` entry point, quiet when the reader of its output goes away
    (``... | head``): a closed pipe is the reader's choice, not an error with a traceback. Ctrl-C is the user's
    choice too: one line, ``interrupted``, and exit code 130 (128 + SIGINT, as a shell reports it)."""
    try:
        code = main()
        sys.stdout.flush()
    except BrokenPipeError:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())   # no second error at interpreter exit
        code = 1
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        code = 130
    sys.exit(code)


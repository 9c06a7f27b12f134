"""Detect TeX (pdflatex + latexmk) and, when allowed, install it with apt-get.

Only the Debian/Ubuntu packages in :data:`TEX_PACKAGES` are needed by the
report template; they are a fraction of a full TeX Live.
"""
from __future__ import annotations

import os
import shutil
import subprocess
import sys
from typing import TextIO

__all__ = ["TEX_PACKAGES", "tex_available", "ensure_tex", "install_command", "install_hint"]

TEX_PACKAGES = ("texlive-latex-base", "texlive-latex-recommended", "texlive-fonts-recommended",
                "texlive-pictures", "latexmk")

_PROGRAMS = ("pdflatex", "latexmk")


def tex_available() -> bool:
    """Whether pdflatex and latexmk are both on ``PATH``.

    Returns
    -------
    bool
        True if both programs are found.
    """
    return all(shutil.which(p) for p in _PROGRAMS)


def _is_root() -> bool:
    """Whether we run as root (never on systems without ``os.geteuid``)."""
    return hasattr(os, "geteuid") and os.geteuid() == 0


def install_command(root: bool | None = None) -> str:
    """The shell command that installs the TeX packages the report needs.

    Parameters
    ----------
    root : bool, optional
        Whether the command will run as root; by default, whether we are root.
        Without root the command is prefixed with ``sudo``.

    Returns
    -------
    str
        ``[sudo ]apt-get install -y --no-install-recommends texlive-latex-base ...``.
    """
    root = _is_root() if root is None else root
    prefix = "" if root else "sudo "
    return f"{prefix}apt-get install -y --no-install-recommends {' '.join(TEX_PACKAGES)}"


def install_hint() -> str:
    """A sentence saying what is missing and the command that installs it.

    Returns
    -------
    str
        For example ``pdflatex and latexmk not found; install them with:
        sudo apt-get install -y --no-install-recommends ...``.
    """
    missing = [p for p in _PROGRAMS if not shutil.which(p)] or list(_PROGRAMS)
    return (f"{' and '.join(missing)} not found; install {'it' if len(missing) == 1 else 'them'} with: "
            f"{install_command()}")


def _stream(cmd: list[str], out: TextIO) -> int:
    """Run ``cmd`` non-interactively, copying its output line by line to ``out``; return its exit code."""
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    print(f"$ {' '.join(cmd)}", file=out, flush=True)
    try:
        with subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                              text=True, errors="replace", env=env) as proc:
            assert proc.stdout is not None
            for line in proc.stdout:
                out.write(line)
                out.flush()
            return proc.wait()
    except OSError as exc:
        print(f"cannot run {cmd[0]}: {exc}", file=out, flush=True)
        return 127


def ensure_tex(auto_install: bool, out: TextIO | None = None) -> tuple[bool, str]:
    """Make sure pdflatex and latexmk are available, installing them if allowed.

    Installation happens only if ``auto_install`` is set, we are root and
    ``apt-get`` exists. ``apt-get update`` is run only if the first install
    attempt fails (typically: no package lists yet on a fresh machine), and
    then the install is retried once.

    Parameters
    ----------
    auto_install : bool
        Allow installing with apt-get.
    out : TextIO, optional
        Where apt-get's output is streamed (default: ``sys.stderr``).

    Returns
    -------
    tuple of (bool, str)
        Whether TeX is available now, and a message. When it is not, the
        message contains the exact command to run (with ``sudo`` when we are
        not root).
    """
    if tex_available():
        return True, "pdflatex and latexmk found"
    hint = install_hint()
    if not auto_install:
        return False, hint
    if not _is_root():
        return False, f"{hint} (not installing automatically: not running as root)"
    if shutil.which("apt-get") is None:
        return False, f"{hint} (apt-get not found: install TeX Live with your system's package manager)"
    out = sys.stderr if out is None else out
    install = ["apt-get", "install", "-y", "--no-install-recommends", *TEX_PACKAGES]
    rc = _stream(install, out)
    if rc != 0:
        if _stream(["apt-get", "update"], out) == 0:
            rc = _stream(install, out)
    if rc == 0 and tex_available():
        return True, f"installed {' '.join(TEX_PACKAGES)}"
    return False, f"automatic installation failed (exit {rc}); {hint}"

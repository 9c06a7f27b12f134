"""Display equations: SymPy's long expressions broken into lines that fit the page."""
from __future__ import annotations

import re

from verify.report.escape import safe_math

__all__ = ["display_math", "split_math"]

# Derivations longer than this are shrunk to the line width if they do not fit.
_LONG_MATH = 120
# About how many math symbols a broken display line holds (see _visible_length).
_LINE_SYMBOLS = 60


def split_math(latex: str, width: int) -> list[str] | None:
    """Break math at top-level `` + ``, `` - `` and `` = `` into lines of about ``width`` symbols.

    Only cuts outside every brace, bracket, parenthesis, ``\\left``/``\\right``
    pair and environment are used, so each line is valid LaTeX on its own.

    Parameters
    ----------
    latex : str
        Math-mode LaTeX.
    width : int
        About how many visible symbols a line may hold.

    Returns
    -------
    list of str or None
        The lines (at least two), or None when there is no such cut or the
        groups do not balance.
    """
    depth, i, cuts = 0, 0, []
    while i < len(latex):
        if latex.startswith((r"\left", r"\right"), i):
            word = r"\left" if latex.startswith(r"\left", i) else r"\right"
            if not latex[i + len(word):i + len(word) + 1].isalpha():  # not \leftarrow, \rightarrow
                depth += 1 if word == r"\left" else -1
                i += len(word)
                continue
        if latex.startswith((r"\begin", r"\end"), i):
            depth += 1 if latex.startswith(r"\begin", i) else -1
            i += 6 if latex.startswith(r"\begin", i) else 4
            continue
        ch = latex[i]
        if ch == "\\":
            i += 2  # an escaped character (\{) or the start of a control word
            continue
        if ch in "{[(":
            depth += 1
        elif ch in "}])":
            depth -= 1
        elif depth == 0 and latex.startswith((" + ", " - ", " = "), i) and i > 0:
            cuts.append(i)
        i += 1
    if depth != 0 or not cuts:
        return None
    pieces = [latex[a:b].strip() for a, b in zip([0] + cuts, cuts + [len(latex)])]
    lines = [pieces[0]]
    for piece in pieces[1:]:
        if _visible_length(lines[-1]) + _visible_length(piece) <= width:
            lines[-1] += " " + piece
        else:
            lines.append(piece)
    return lines if len(lines) > 1 else None


def _visible_length(latex: str) -> int:
    """A rough count of the symbols a piece of math shows (control words count as one)."""
    return len(re.sub(r"\\[A-Za-z]+|[{}^_&\s]", "", latex)) + len(re.findall(r"\\[A-Za-z]+", latex)) // 2


def display_math(latex: str) -> str:
    """A display equation.

    Parameters
    ----------
    latex : str
        Trusted math-mode LaTeX (a derivation step); made safe with
        :func:`~verify.report.escape.safe_math`.

    Returns
    -------
    str
        ``\\[ ... \\]`` for a short equation. A long one is broken into the
        lines of an ``align*`` at top-level ``+``/``-``/``=`` when possible;
        each line, or the whole equation when it cannot be broken, is shrunk
        to the line width (``\\fiteq``, defined by the template) only if it
        does not fit.
    """
    body = safe_math(latex)
    if len(body) <= _LONG_MATH:
        return "\\[\n" + body + "\n\\]"
    lines = split_math(body, width=_LINE_SYMBOLS)
    if lines is None:
        return "\\[\n\\fiteq{" + body + "}\n\\]"
    rows = [r"&\fiteq[0.95\linewidth]{" + lines[0] + "}"]
    rows += [r"&\quad\fiteq[0.9\linewidth]{" + line + "}" for line in lines[1:]]
    return "\\begin{align*}\n" + " \\\\\n".join(rows) + "\n\\end{align*}"

"""Render ``results.json`` to LaTeX with Jinja2 and build the PDF with latexmk.

The template (``reports/templates/proof-check.tex.j2``) uses LaTeX-friendly
delimiters so that it stays readable as LaTeX::

    \\BLOCK{ for c in claims }   block statement
    \\VAR{ c.title | e }         expression (``e`` escapes free text)
    \\#{ ... }                   comment
    %% if x                     line statement
    %# ...                      line comment

Every piece of free text from the JSON goes through :func:`latex_escape`; the
derivation strings are ``sympy.latex`` output and are inserted untouched, as
math-mode content.
"""
from __future__ import annotations

import datetime as _dt
import json
import math
import os
import re
import shutil
import signal
import subprocess
import unicodedata
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Mapping

import jinja2

from . import tex as _tex

__all__ = [
    "BuildResult", "STATUSES", "STATUS_COLOURS", "STATUS_MEANING", "ERRATA_KINDS",
    "latex_escape", "plain_text", "claim_label", "format_number", "render_evidence",
    "render_tex", "build_pdf", "build_report",
]

#: The template directory (in the repository, beside the reports it renders).
TEMPLATE_DIR = Path(__file__).resolve().parents[2] / "reports" / "templates"
TEMPLATE_NAME = "proof-check.tex.j2"

STATUSES = ("certified", "verified", "refuted", "failed", "error", "skipped")

#: Fill colour (HTML hex) and text colour of each status; ``unknown`` catches statuses of a newer schema.
STATUS_COLOURS: dict[str, tuple[str, str]] = {
    "certified": ("006400", "white"),   # dark green
    "verified": ("5CB85C", "black"),    # green
    "refuted": ("D32F2F", "white"),     # red
    "failed": ("F0960F", "black"),      # orange
    "error": ("9C27B0", "white"),       # magenta / purple
    "skipped": ("C8C8C8", "black"),     # grey
    "unknown": ("FFFFFF", "black"),
}

STATUS_MEANING = {
    "certified": "exact symbolic identity, or a rigorous certificate over a stated domain",
    "verified": "numerically confirmed; the sample count, domain and tolerance are recorded in the evidence",
    "refuted": "a counterexample was found",
    "failed": "the check ran but could not decide the claim",
    "error": "the check crashed (message and traceback in the claim's section)",
    "skipped": "not implemented yet, or the claim's hypotheses fail for these parameters",
}

ERRATA_KINDS = {
    "typo": "changes nothing once corrected",
    "notation": "a symbol or convention is used inconsistently; the mathematics is unaffected",
    "hypothesis": "an assumption is stronger, weaker or other than what the proof needs",
    "false": "changes a result of the paper",
}

# What the primary and derived parameters mean (from verify/params.py), for the appendix.
_PARAMETER_NOTES = {
    "l": "capture distance (robot radius)",
    "b": "distance from the robot centre to each wheel",
    "Vp_max": "maximum wheel speed of the pursuer",
    "Ve_max": "maximum speed of the evader",
    "Ve": "the lower evader speed of Section 5",
    "q1": "initial state of Theorem 1 (reduced space)",
    "rho_v": "speed ratio Ve_max / Vp_max, Eq. (3)",
    "rho_d": "length ratio b / l, Eq. (4)",
    "S": "usable-part angle arccos(rho_v)",
    "s_c": "arctan(rho_v rho_d), Lemma 8",
    "y_c": "lower end of the universal surface l / rho_v, Lemma 5",
    "barrier_closes": "rho_v >= tan(S) / rho_d (Lemma 7, Theorem 4)",
}

# Derivations longer than this are shrunk to the line width if they do not fit.
_LONG_MATH = 120
# About how many math symbols a broken display line holds (see _visible_length).
_LINE_SYMBOLS = 60
# Evidence rendering limits, to keep a page readable however much a check records.
_MAX_DEPTH = 4          # LaTeX allows 6 nested lists; keep room for the surrounding ones
_HEAD_NUMBERS = 6       # numbers shown of a long numeric list
_INLINE_NUMBERS = 8     # a numeric list this short is shown whole
_MAX_ITEMS = 20         # items shown of a long list of non-numbers
_MAX_STRING = 1500      # characters shown of a long string
_VERBATIM_WIDTH = 96    # columns of a verbatim block (tracebacks, multi-line strings)


# ----- escaping ---------------------------------------------------------------------------------
_SPECIAL = {
    "\\": r"\textbackslash{}", "&": r"\&", "%": r"\%", "$": r"\$", "#": r"\#", "_": r"\_",
    "{": r"\{", "}": r"\}", "~": r"\textasciitilde{}", "^": r"\textasciicircum{}",
    "<": r"\textless{}", ">": r"\textgreater{}", "|": r"\textbar{}",
}

_GREEK = {
    "α": "alpha", "β": "beta", "γ": "gamma", "δ": "delta", "ε": "varepsilon", "ϵ": "epsilon",
    "ζ": "zeta", "η": "eta", "θ": "theta", "ϑ": "vartheta", "ι": "iota", "κ": "kappa",
    "λ": "lambda", "μ": "mu", "ν": "nu", "ξ": "xi", "π": "pi", "ϖ": "varpi", "ρ": "rho",
    "ϱ": "varrho", "σ": "sigma", "ς": "varsigma", "τ": "tau", "υ": "upsilon", "φ": "varphi",
    "ϕ": "phi", "χ": "chi", "ψ": "psi", "ω": "omega",
    "Γ": "Gamma", "Δ": "Delta", "Θ": "Theta", "Λ": "Lambda", "Ξ": "Xi", "Π": "Pi",
    "Σ": "Sigma", "Υ": "Upsilon", "Φ": "Phi", "Ψ": "Psi", "Ω": "Omega",
}
# Capital Greek letters that look like Latin ones have no macro.
_GREEK_LATIN = {"Α": "A", "Β": "B", "Ε": "E", "Ζ": "Z", "Η": "H", "Ι": "I", "Κ": "K", "Μ": "M",
                "Ν": "N", "Ο": "O", "Ρ": "P", "Τ": "T", "Χ": "X", "ο": "o"}

# Unicode -> (LaTeX for text mode, plain ASCII for PDF bookmarks and verbatim blocks).
_UNICODE: dict[str, tuple[str, str]] = {
    **{ch: (rf"\ensuremath{{\{name}}}", name) for ch, name in _GREEK.items()},
    **{ch: (latin, latin) for ch, latin in _GREEK_LATIN.items()},
    "≤": (r"\ensuremath{\le}", "<="), "≥": (r"\ensuremath{\ge}", ">="), "≠": (r"\ensuremath{\neq}", "!="),
    "≈": (r"\ensuremath{\approx}", "~="), "≡": (r"\ensuremath{\equiv}", "=="), "∼": (r"\ensuremath{\sim}", "~"),
    "∘": (r"\ensuremath{\circ}", "o"), "√": (r"\ensuremath{\surd}", "sqrt"), "∞": (r"\ensuremath{\infty}", "inf"),
    "±": (r"\ensuremath{\pm}", "+/-"), "∓": (r"\ensuremath{\mp}", "-/+"), "×": (r"\ensuremath{\times}", "x"),
    "·": (r"\ensuremath{\cdot}", "."), "⋅": (r"\ensuremath{\cdot}", "."), "÷": (r"\ensuremath{\div}", "/"),
    "∈": (r"\ensuremath{\in}", " in "), "∉": (r"\ensuremath{\notin}", " not in "),
    "⊂": (r"\ensuremath{\subset}", " subset "), "⊆": (r"\ensuremath{\subseteq}", " subseteq "),
    "∪": (r"\ensuremath{\cup}", " u "), "∩": (r"\ensuremath{\cap}", " n "), "∅": (r"\ensuremath{\emptyset}", "{}"),
    "∀": (r"\ensuremath{\forall}", "for all "), "∃": (r"\ensuremath{\exists}", "exists "),
    "¬": (r"\ensuremath{\neg}", "not "), "∧": (r"\ensuremath{\wedge}", " and "), "∨": (r"\ensuremath{\vee}", " or "),
    "→": (r"\ensuremath{\to}", "->"), "←": (r"\ensuremath{\leftarrow}", "<-"), "↦": (r"\ensuremath{\mapsto}", "|->"),
    "⇒": (r"\ensuremath{\Rightarrow}", "=>"), "⇔": (r"\ensuremath{\Leftrightarrow}", "<=>"),
    "↔": (r"\ensuremath{\leftrightarrow}", "<->"), "∂": (r"\ensuremath{\partial}", "d"),
    "∇": (r"\ensuremath{\nabla}", "nabla"), "∑": (r"\ensuremath{\sum}", "sum"), "∏": (r"\ensuremath{\prod}", "prod"),
    "∫": (r"\ensuremath{\int}", "int"), "‖": (r"\ensuremath{\|}", "||"), "∥": (r"\ensuremath{\parallel}", "||"),
    "⊥": (r"\ensuremath{\perp}", "_|_"), "∠": (r"\ensuremath{\angle}", "angle"), "°": (r"\ensuremath{^\circ}", " deg"),
    "′": (r"\ensuremath{'}", "'"), "″": (r"\ensuremath{''}", "''"), "ℓ": (r"\ensuremath{\ell}", "l"),
    "ℝ": (r"\ensuremath{\mathbb{R}}", "R"), "ℕ": (r"\ensuremath{\mathbb{N}}", "N"), "ℤ": (r"\ensuremath{\mathbb{Z}}", "Z"),
    "ℚ": (r"\ensuremath{\mathbb{Q}}", "Q"), "ℂ": (r"\ensuremath{\mathbb{C}}", "C"),
    "−": (r"\ensuremath{-}", "-"), "–": ("--", "-"), "—": ("---", "-"), "‐": ("-", "-"), "‑": ("-", "-"),
    "…": (r"\ldots{}", "..."), "‘": ("`", "'"), "’": ("'", "'"), "“": ("``", '"'), "”": ("''", '"'),
    "«": ("<<", "<<"), "»": (">>", ">>"), "\u00a0": ("~", " "), "\u2009": (r"\,", " "), "\u202f": (r"\,", " "),
    "§": (r"\S{}", "Sec. "), "¶": (r"\P{}", "P"), "†": (r"\dag{}", "+"), "‡": (r"\ddag{}", "++"),
    "•": (r"\ensuremath{\bullet}", "*"), "✓": ("yes", "yes"), "✗": ("no", "no"),
    "⁄": ("/", "/"), "∗": (r"\ensuremath{\ast}", "*"), "⋆": (r"\ensuremath{\star}", "*"),
    **{ch: (rf"\ensuremath{{^{{{d}}}}}", f"^{d}") for ch, d in zip("⁰¹²³⁴⁵⁶⁷⁸⁹", "0123456789")},
    **{ch: (rf"\ensuremath{{_{{{d}}}}}", f"_{d}") for ch, d in zip("₀₁₂₃₄₅₆₇₈₉", "0123456789")},
}


def _fold(ch: str) -> str:
    """ASCII for a character without an entry in the table: strip accents, else name the code point."""
    decomposed = unicodedata.normalize("NFKD", ch)
    ascii_part = "".join(c for c in decomposed if ord(c) < 128)
    if ascii_part:
        return ascii_part
    if unicodedata.combining(ch):
        return ""
    return f"[U+{ord(ch):04X}]"


def latex_escape(text: Any, breakable: bool = False) -> str:
    """Escape free text for LaTeX text mode.

    Parameters
    ----------
    text : Any
        The text; anything else is converted with ``str`` (``None`` gives "").
    breakable : bool, optional
        Also allow line breaks after ``_``, ``-``, ``/``, ``=`` and ``.``
        between letters, for identifiers and paths in narrow table columns.

    Returns
    -------
    str
        Text in which ``\\ & % $ # _ { } ~ ^ < > |`` print literally, ``--``
        does not become a dash, line breaks and tabs become spaces, and every
        non-ASCII character is replaced by a math symbol (``ρ`` ->
        ``\\ensuremath{\\rho}``, ``≤`` -> ``\\ensuremath{\\le}``), its
        unaccented letter, or ``[U+XXXX]``, so that the output is pure ASCII.
    """
    if text is None:
        return ""
    s = str(text)
    out = []
    for i, ch in enumerate(s):
        if ch in _SPECIAL:
            out.append(_SPECIAL[ch])
            if breakable and ch == "_":
                out.append(r"\allowbreak{}")
        elif ch == "-":
            # "--" would be an en dash: keep each hyphen separate. Typewriter fonts do not
            # break at hyphens by themselves, so breakable text allows it explicitly.
            out.append("-{}" if s[i + 1:i + 2] == "-" else "-")
            if breakable:
                out.append(r"\allowbreak{}")
        elif ch in "\n\r\t\f\v":
            out.append(" ")
        elif ord(ch) < 32 or ord(ch) == 127:
            continue
        elif ord(ch) < 128:
            out.append(ch)
            if breakable and (ch in "/=*,(" or (ch == "." and s[i + 1:i + 2].isalpha())):
                out.append(r"\allowbreak{}")
        elif ch in _UNICODE:
            out.append(_UNICODE[ch][0])
        else:
            out.append(latex_escape(_fold(ch)))
    return "".join(out)


def plain_text(text: Any) -> str:
    """Pure ASCII version of ``text`` without markup (for verbatim blocks and PDF strings).

    Parameters
    ----------
    text : Any
        The text; converted with ``str`` (``None`` gives "").

    Returns
    -------
    str
        ``text`` with every non-ASCII character transliterated (``ρ`` -> ``rho``,
        ``≤`` -> ``<=``) and control characters other than newline removed.
    """
    if text is None:
        return ""
    out = []
    for ch in str(text).replace("\r\n", "\n").expandtabs(4):
        if ch in _UNICODE:
            out.append(_UNICODE[ch][1])
        elif ord(ch) >= 128:
            out.append(_fold(ch))
        elif ch == "\n" or 32 <= ord(ch) < 127:
            out.append(ch)
    return "".join(out)


def _heading(text: Any) -> str:
    """Escaped text for a sectioning command, with an ASCII form for the PDF bookmarks."""
    tex = latex_escape(text)
    if tex == text:
        return tex
    # In bookmarks only letters, digits and simple punctuation survive cleanly.
    pdf = re.sub(r"[\\{}$&%#^~_<>|]", " ", plain_text(text).replace("\n", " "))
    return rf"\texorpdfstring{{{tex}}}{{{' '.join(pdf.split())}}}"


def claim_label(claim_id: str) -> str:
    """The LaTeX label of a claim's section.

    Parameters
    ----------
    claim_id : str
        A claim id (normally a slug such as ``lemma-10``).

    Returns
    -------
    str
        ``claim:<id>`` with every character outside ``[A-Za-z0-9.-]`` replaced by
        ``+<hex code>+``, so that the label is safe for ``\\label`` and
        ``\\hyperref`` and distinct ids keep distinct labels.
    """
    safe = "".join(c if c.isascii() and (c.isalnum() or c in ".-") else f"+{ord(c):x}+" for c in str(claim_id))
    return f"claim:{safe}"


def format_number(value: Any, digits: int = 6) -> str:
    """Typeset a JSON number (or ``true``/``false``/``null``) for text mode.

    Parameters
    ----------
    value : Any
        An int, float, bool or None; anything else is escaped as text.
    digits : int, optional
        Significant digits of floats (``%.6g`` by default).

    Returns
    -------
    str
        Numbers in math mode (so that minus signs are minus signs), with
        exponents as ``\\times 10^{n}``; ``\\texttt{true}``/``\\texttt{false}``;
        ``\\emph{null}``.
    """
    if isinstance(value, bool):
        return rf"\texttt{{{str(value).lower()}}}"
    if value is None:
        return r"\emph{null}"
    if isinstance(value, int):
        return rf"\ensuremath{{{value}}}"
    if isinstance(value, float):
        if math.isnan(value):
            return r"\texttt{nan}"
        if math.isinf(value):
            return r"\ensuremath{-\infty}" if value < 0 else r"\ensuremath{\infty}"
        s = f"{value:.{digits}g}"
        if "e" in s:
            mantissa, exponent = s.split("e")
            mantissa = "" if mantissa == "1" else ("-" if mantissa == "-1" else mantissa + r"\times ")
            return rf"\ensuremath{{{mantissa}10^{{{int(exponent)}}}}}"
        return rf"\ensuremath{{{s}}}"
    return latex_escape(value)


# ----- evidence -----------------------------------------------------------------------------------
def _is_number(v: Any) -> bool:
    """A JSON number (booleans are not numbers here)."""
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _scalar(v: Any) -> str:
    """One JSON scalar; the strings the runner uses for non-finite floats print as math."""
    if isinstance(v, str):
        special = {"inf": r"\ensuremath{\infty}", "-inf": r"\ensuremath{-\infty}", "nan": r"\texttt{nan}"}
        if v in special:
            return special[v]
        if len(v) > _MAX_STRING:
            return latex_escape(v[:_MAX_STRING], breakable=True) + rf"\ldots{{}} \emph{{({len(v)} characters in all)}}"
        return latex_escape(v, breakable=True)
    return format_number(v)


def _number_list(values: list[Any]) -> str:
    """A numeric list: whole if short, else the first few plus count and range."""
    shown = values if len(values) <= _INLINE_NUMBERS else values[:_HEAD_NUMBERS]
    body = ", ".join(format_number(v) for v in shown)
    if len(shown) == len(values):
        return f"[{body}]"
    lo, hi = min(values), max(values)
    return (rf"[{body}, \ldots] \emph{{({len(values)} values, "
            rf"min {format_number(lo)}, max {format_number(hi)})}}")


def _tuple_list(values: list[list[Any]]) -> str:
    """A list of short numeric tuples (points, intervals): the first few plus the count."""
    shown = values[:_HEAD_NUMBERS]
    body = ", ".join("(" + ", ".join(format_number(x) for x in t) + ")" for t in shown)
    if len(shown) == len(values):
        return f"[{body}]"
    return rf"[{body}, \ldots] \emph{{({len(values)} entries)}}"


def _verbatim(text: str) -> str:
    """A fancyvrb block of ASCII text, hard-wrapped so that nothing runs off the page."""
    lines = []
    for line in plain_text(text).rstrip("\n").split("\n"):
        while len(line) > _VERBATIM_WIDTH:
            lines.append(line[:_VERBATIM_WIDTH])
            line = "    " + line[_VERBATIM_WIDTH:]
        lines.append(line)
    body = "\n".join(lines).replace(r"\end{Verbatim}", r"\end {Verbatim}")
    return "\\begin{Verbatim}[fontsize=\\footnotesize,frame=leftline]\n" + body + "\n\\end{Verbatim}"


def _records_table(rows: list[dict[str, Any]]) -> str | None:
    """A list of flat records (dicts of scalars, at most 6 keys in all) as a table; None otherwise."""
    keys = list(dict.fromkeys(k for row in rows for k in row))
    if len(keys) > 6 or any(isinstance(v, (dict, list)) for row in rows for v in row.values()):
        return None
    shown = rows[:_MAX_ITEMS]
    widest = [max([len(str(k))] + [len(str(row.get(k, ""))) for row in shown]) for k in keys]
    if sum(widest) <= 80:
        spec = "l" * len(keys)
    else:  # share the line width so long cells wrap instead of running off the page
        cell = rf">{{\raggedright\arraybackslash}}p{{\dimexpr{0.95 / len(keys):.3f}\linewidth-2\tabcolsep\relax}}"
        spec = cell * len(keys)
    # \mbox{} puts an item's label on a line of its own, above the table.
    lines = [rf"\mbox{{}}\par\smallskip{{\footnotesize\begin{{tabular}}{{@{{}}{spec}@{{}}}}", r"\toprule",
             " & ".join(rf"\texttt{{{latex_escape(k, breakable=True)}}}" for k in keys) + r" \\", r"\midrule"]
    for row in shown:
        lines.append(" & ".join(_scalar(row[k]) if k in row else "" for k in keys) + r" \\")
    if len(rows) > len(shown):
        lines.append(rf"\multicolumn{{{len(keys)}}}{{@{{}}l}}{{\ldots{{}} \emph{{and {len(rows) - len(shown)} more "
                     rf"({len(rows)} in all)}}}} \\")
    lines += [r"\bottomrule", r"\end{tabular}}\par"]
    return "\n".join(lines)


def _short_floats(value: Any) -> Any:
    """Floats to 6 significant digits, recursively (for display only: results.json keeps every digit)."""
    if isinstance(value, float):
        return float(f"{value:.6g}") if math.isfinite(value) else value
    if isinstance(value, dict):
        return {k: _short_floats(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_short_floats(v) for v in value]
    return value


def _compact(value: Any, limit: int = 300) -> str:
    """Deeply nested evidence as one escaped JSON line (beyond the LaTeX list depth), floats to 6 digits."""
    s = json.dumps(_short_floats(value), ensure_ascii=False, separators=(", ", ": "))
    if len(s) > limit:
        s = s[:limit] + " ..."
    return r"\texttt{\small " + latex_escape(s, breakable=True) + "}"


_LONG_KEY = 40  # characters; longer evidence keys are typeset as body text


def render_evidence(value: Any, depth: int = 0) -> str:
    """Typeset an arbitrary JSON value readably.

    Parameters
    ----------
    value : Any
        Parsed JSON: dicts, lists, strings, numbers, booleans, null.
    depth : int, optional
        Current list nesting depth; below ``_MAX_DEPTH`` levels the value is
        shown as one line of JSON.

    Returns
    -------
    str
        LaTeX for text mode: a dict becomes an ``evidence`` list (a compact
        ``description`` defined by the template) of escaped keys; a numeric
        list its first few entries with the count, minimum and maximum; a list
        of short numeric tuples its first few tuples and the count; a list of
        flat records (at most six keys) a table of its first rows; other lists
        an ``itemize`` of at most ``_MAX_ITEMS`` items; multi-line strings a
        verbatim block; scalars via :func:`format_number` or
        :func:`latex_escape`.
    """
    if isinstance(value, dict):
        if not value:
            return r"\emph{(empty)}"
        if depth >= _MAX_DEPTH:
            return _compact(value)
        # a long key (a proved statement, say) cannot wrap inside a label: put it in the item's body
        items = [rf"\item[{{{latex_escape(k, breakable=True)}}}] {render_evidence(v, depth + 1)}"
                 if len(str(k)) <= _LONG_KEY else
                 rf"\item[] \emph{{{latex_escape(k, breakable=True)}}}: {render_evidence(v, depth + 1)}"
                 for k, v in value.items()]
        return "\\begin{evidence}\n" + "\n".join(items) + "\n\\end{evidence}"
    if isinstance(value, list):
        if not value:
            return r"\emph{(empty list)}"
        if all(_is_number(v) for v in value):
            return _number_list(value)
        if all(isinstance(t, list) and 0 < len(t) <= 4 and all(_is_number(x) for x in t) for t in value):
            return _tuple_list(value)
        if all(not isinstance(v, (dict, list)) for v in value) and len(value) <= _INLINE_NUMBERS \
                and sum(len(str(v)) for v in value) < 120:
            return "[" + ", ".join(_scalar(v) for v in value) + "]"
        if len(value) > 1 and all(isinstance(v, dict) and v for v in value):
            table = _records_table(value)
            if table:
                return table
        if depth >= _MAX_DEPTH:
            return _compact(value)
        shown = value[:_MAX_ITEMS]
        items = [rf"\item {render_evidence(v, depth + 1)}" for v in shown]
        if len(value) > len(shown):
            items.append(rf"\item \ldots{{}} \emph{{and {len(value) - len(shown)} more ({len(value)} in all)}}")
        return "\\begin{itemize}\n" + "\n".join(items) + "\n\\end{itemize}"
    if isinstance(value, str) and "\n" in value.strip("\n"):
        # \mbox{} puts an item's label on a line of its own, above the block.
        return "\\mbox{}\n" + _verbatim(value) + "\n"
    return _scalar(value)


# ----- the template's data ------------------------------------------------------------------------
def _math(latex: str) -> str:
    """Trusted math content, made safe for pdflatex without changing its meaning.

    Blank lines are removed (a paragraph break inside math is an error) and any
    non-ASCII character becomes its LaTeX symbol (sympy prints a symbol named
    ``ρ`` as ``ρ``).
    """
    text = re.sub(r"\n\s*\n", "\n", str(latex)).strip()
    return "".join(ch if ord(ch) < 128 else (_UNICODE[ch][0] if ch in _UNICODE else latex_escape(_fold(ch)))
                   for ch in text)


def _split_math(latex: str, width: int) -> list[str] | None:
    """Break math at top-level `` + ``, `` - `` and `` = `` into lines of about ``width`` symbols.

    Only cuts outside every brace, bracket, parenthesis, ``\\left``/``\\right``
    pair and environment are used, so each line is valid LaTeX on its own.
    Returns None when there is no such cut or the groups do not balance.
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


def _display(latex: str) -> str:
    """A display equation.

    A long one is broken into lines at top-level ``+``/``-``/``=`` when
    possible; each line, or the whole equation when it cannot be broken, is
    shrunk to the line width only if it does not fit.
    """
    body = _math(latex)
    if len(body) <= _LONG_MATH:
        return "\\[\n" + body + "\n\\]"
    lines = _split_math(body, width=_LINE_SYMBOLS)
    if lines is None:
        return "\\[\n\\fiteq{" + body + "}\n\\]"
    rows = [r"&\fiteq[0.95\linewidth]{" + lines[0] + "}"]
    rows += [r"&\quad\fiteq[0.9\linewidth]{" + line + "}" for line in lines[1:]]
    return "\\begin{align*}\n" + " \\\\\n".join(rows) + "\n\\end{align*}"


def _section_key(section: str) -> tuple:
    """Order the paper's sections: numbered ones by number, then appendices by letter."""
    m = re.match(r"\s*(\d+)(?:\.(\d+))?\b", section)
    if m:
        return (0, int(m.group(1)), int(m.group(2) or 0), section)
    m = re.match(r"\s*([A-Z])\b", section)
    if m:
        return (1, m.group(1), 0, section)
    return (2, section, 0, section)


def _section_title(section: str) -> str:
    """``3 System model`` -> ``Paper Section 3: System model``; ``A ...`` -> ``Paper Appendix A: ...``."""
    m = re.match(r"\s*(\d+(?:\.\d+)*)\s+(.*)$", section)
    if m:
        return f"Paper Section {m.group(1)}: {m.group(2)}"
    m = re.match(r"\s*([A-Z])\s+(.*)$", section)
    if m:
        return f"Paper Appendix {m.group(1)}: {m.group(2)}"
    return section or "Unsectioned claims"


def _plural(n: int, one: str, many: str | None = None) -> str:
    """``1 erratum``, ``3 errata``."""
    return f"{n} {one if n == 1 else (many or one + 's')}"


def _deviates(rec: Mapping[str, Any]) -> bool:
    """The same rule as ``verify.runner.unexpected``: a failed hypothesis is not a deviation."""
    return rec.get("status") != rec.get("expected") and not rec.get("hypothesis_failed")


def _verdict(claims: Mapping[str, Mapping[str, Any]], errata: list) -> dict[str, Any]:
    """The counts and lists the title page states."""
    by_status = {s: [c for c, r in claims.items() if r.get("status") == s] for s in STATUSES}
    others = [c for c, r in claims.items() if r.get("status") not in STATUSES]
    decided = by_status["certified"] + by_status["verified"] + by_status["refuted"]
    hyp = [c for c in by_status["skipped"] if claims[c].get("hypothesis_failed")]
    not_impl = [c for c in by_status["skipped"] if c not in hyp]
    deviations = [c for c, r in claims.items() if _deviates(r)]
    parts = [_plural(len(not_impl), "not yet implemented", "not yet implemented")]
    if hyp:
        parts.append(f"{len(hyp)} skipped because their hypotheses fail")
    if by_status["failed"]:
        parts.append(f"{len(by_status['failed'])} undecided")
    if by_status["error"]:
        parts.append(f"{len(by_status['error'])} crashed")
    if others:
        parts.append(_plural(len(others), "with an unknown status", "with an unknown status"))
    parts.append(_plural(len(errata), "erratum", "errata"))
    if deviations:
        headline = f"DEVIATIONS: {len(deviations)} of {_plural(len(claims), 'claim')} not as expected"
    elif decided:
        headline = ("The decided claim is as expected" if len(decided) == 1
                    else f"All {len(decided)} decided claims as expected")
    else:
        headline = "No claim decided yet"
    return {
        "ok": not deviations,
        "headline": headline,
        "details": "; ".join(parts),
        "deviations": deviations,
        "refuted": by_status["refuted"],
        "errors": by_status["error"],
        "counts": [(s, len(by_status[s])) for s in STATUSES] + ([("unknown", len(others))] if others else []),
        "total": len(claims),
    }


# Characters that \includegraphics cannot take literally (spaces, dots and underscores are fine).
_UNSAFE_PATH = "%#{}\\&$~^"


def _figures(paths: Iterable[str], figure_dir: Path, tex_dir: Path) -> list[dict[str, Any]]:
    """Resolve each figure to a file LaTeX can include (PDF preferred over PNG), or mark it missing."""
    out = []
    for rel in paths or ():
        base = figure_dir / rel
        stem = base.with_suffix("") if base.suffix.lower() in (".pdf", ".png", ".jpg", ".jpeg") else base
        candidates = [stem.with_suffix(".pdf"), stem.with_suffix(".png"), base,
                      stem.with_suffix(".jpg"), stem.with_suffix(".jpeg")]
        found = next((p for p in candidates if p.is_file() and p.suffix.lower() in (".pdf", ".png", ".jpg", ".jpeg")),
                     None)
        entry: dict[str, Any] = {"name": rel, "path": None, "problem": "is missing from the figure directory"}
        if found is not None:
            try:
                include = Path(os.path.relpath(found.resolve(), tex_dir.resolve())).as_posix()
            except ValueError:  # another drive (Windows)
                include = found.resolve().as_posix()
            if set(include) & set(_UNSAFE_PATH):
                entry["problem"] = "has a path that LaTeX cannot include (special characters)"
            else:
                entry.update(path=include, problem="")
        out.append(entry)
    return out


def _erratum(e: Mapping[str, Any], known: set[str], numbers: list[Mapping[str, Any]]) -> dict[str, Any]:
    """One erratum with every field the template shows (absent ones empty).

    ``numbers`` is the top-level errata list: an erratum's number is its place there.
    """
    kind = str(e.get("kind") or "")
    number = next((str(i) for i, other in enumerate(numbers, 1) if other == e), "")
    return {
        "number": number,
        "claim": str(e.get("claim") or ""),
        "linked": e.get("claim") in known,
        "kind": kind or "unspecified",
        "kind_key": kind if kind in ERRATA_KINDS else "unknown",
        "location": e.get("location") or "",
        "printed": e.get("printed") or "",
        "derived": e.get("derived") or "",
        "printed_latex": _math(e["printed_latex"]) if e.get("printed_latex") else "",
        "derived_latex": _math(e["derived_latex"]) if e.get("derived_latex") else "",
        "detail": e.get("detail") or "",
    }


def _claim_context(cid: str, rec: Mapping[str, Any], claims: Mapping[str, Any], used_by: dict[str, list[str]],
                   top_errata: list[Mapping[str, Any]], figure_dir: Path, tex_dir: Path) -> dict[str, Any]:
    """Everything the template shows of one claim, with defaults for missing keys."""
    status = rec.get("status") or "unknown"
    expected = rec.get("expected") or "unknown"
    return {
        "id": cid,
        "label": claim_label(cid),
        "title": rec.get("title") or cid,
        "location": rec.get("location") or "",
        "statement": rec.get("statement") or "",
        "section": rec.get("section") or "",
        "status": status,
        "status_key": status if status in STATUSES else "unknown",
        "expected": expected,
        "expected_key": expected if expected in STATUSES else "unknown",
        "expected_reason": rec.get("expected_reason") or "",
        "deviates": _deviates(rec),
        "hypothesis_failed": bool(rec.get("hypothesis_failed")),
        "depends": [d for d in rec.get("depends") or ()],
        "used_by": used_by.get(cid, []),
        "methods": [{"name": m.get("name", ""), "status": m.get("status", "unknown"),
                     "status_key": m.get("status") if m.get("status") in STATUSES else "unknown",
                     "detail": m.get("detail", "")} for m in rec.get("methods") or ()],
        "planned_methods": list(rec.get("planned_methods") or ()),
        "pending": list(rec.get("pending") or ()),
        "evidence": rec.get("evidence") or {},
        "errata": [_erratum(e, set(claims), top_errata) for e in rec.get("errata") or ()],
        "figures": _figures(rec.get("figures") or (), figure_dir, tex_dir),
        "derivation": [{"label": d.get("label", ""), "display": _display(d.get("latex", ""))}
                       for d in rec.get("derivation") or ()],
        "skip_reason": rec.get("skip_reason") or "",
        "error": rec.get("error") or "",
        "traceback": rec.get("traceback") or "",
        "seconds": rec.get("seconds"),
        "cached": bool(rec.get("cached")),
    }


def _context(results: Mapping[str, Any], figure_dir: Path, tex_dir: Path) -> dict[str, Any]:
    """The template's variables, computed from the parsed ``results.json``."""
    from .graph import dependency_graph_tikz  # graph imports this module: import lazily

    claims: Mapping[str, Mapping[str, Any]] = results.get("claims") or {}
    used_by: dict[str, list[str]] = {c: [] for c in claims}
    for cid, rec in claims.items():
        for dep in rec.get("depends") or ():
            if dep in used_by:
                used_by[dep].append(cid)
    top_errata = list(results.get("errata") or ())
    items = [_claim_context(c, r, claims, used_by, top_errata, figure_dir, tex_dir) for c, r in claims.items()]
    sections: dict[str, list[dict[str, Any]]] = {}
    for item in items:
        sections.setdefault(item["section"], []).append(item)
    errata = [_erratum(e, set(claims), top_errata) for e in top_errata]
    params = dict(results.get("parameters") or {})
    derived = params.pop("derived", {}) or {}
    env = dict(results.get("environment") or {})
    packages = env.pop("packages", {}) or {}
    return {
        "paper": results.get("paper") or "(untitled paper)",
        "schema": results.get("schema"),
        # the run's own time when the JSON records it, else the day of rendering
        "date": (results.get("run") or {}).get("finished") or _dt.date.today().isoformat(),
        "commit": env.get("git_commit"),
        "run": results.get("run") or {},
        "claims": items,
        "claims_by_id": {item["id"]: item for item in items},
        "known": set(claims),
        "sections": [{"title": _section_title(s), "claims": sections[s]}
                     for s in sorted(sections, key=_section_key)],
        "verdict": _verdict(claims, errata),
        "errata": errata,
        "graph": dependency_graph_tikz(claims) if claims else "",
        "parameters": [(k, v, _PARAMETER_NOTES.get(k, "")) for k, v in params.items()],
        "derived": [(k, v, _PARAMETER_NOTES.get(k, "")) for k, v in derived.items()],
        "environment": env,
        "packages": packages,
        "timing": results.get("timing") or {},
        "status_colours": STATUS_COLOURS,
        "status_meaning": STATUS_MEANING,
        "statuses": STATUSES,
        "errata_kinds": ERRATA_KINDS,
    }


def _value(v: Any) -> str:
    """A parameter or setting value: numbers formatted, pairs as tuples, the rest escaped."""
    if isinstance(v, list) and all(_is_number(x) for x in v):
        return "(" + ", ".join(format_number(x) for x in v) + ")"
    if isinstance(v, (dict, list)):
        return _compact(v)
    return format_number(v) if not isinstance(v, str) else latex_escape(v, breakable=True)


def _environment() -> jinja2.Environment:
    """The Jinja2 environment: LaTeX-friendly delimiters, no autoescaping, the report's filters."""
    env = jinja2.Environment(
        loader=jinja2.FileSystemLoader(str(TEMPLATE_DIR)),
        block_start_string=r"\BLOCK{", block_end_string="}",
        variable_start_string=r"\VAR{", variable_end_string="}",
        comment_start_string=r"\#{", comment_end_string="}",
        line_statement_prefix="%%", line_comment_prefix="%#",
        trim_blocks=True, lstrip_blocks=True, autoescape=False,
        undefined=jinja2.StrictUndefined, keep_trailing_newline=True,
    )
    env.filters.update(
        e=latex_escape,
        escape=latex_escape,
        eb=lambda s: latex_escape(s, breakable=True),
        heading=_heading,
        num=format_number,
        value=_value,
        evidence=render_evidence,
        label=claim_label,
        verbatim=_verbatim,
        math=_math,
        seconds=lambda s: "--" if s is None else f"{float(s):.2f}",
    )
    return env


def render_tex(results: dict, figure_dir: Path, out_tex: Path) -> Path:
    """Render results (the parsed results.json dict) to a .tex file.

    Figures are referenced relative to out_tex's directory.

    Parameters
    ----------
    results : dict
        The parsed ``results.json`` (schema 1). Missing optional keys get
        defaults, so partial documents still render.
    figure_dir : Path
        The directory the claims' ``figures`` paths are relative to. A figure
        is included as PDF when ``name.pdf`` exists, else as PNG; a missing
        one, or one whose path holds characters LaTeX cannot take in a file
        name (``% # { } \\ & $ ~ ^``), is replaced by a note.
    out_tex : Path
        Where to write the LaTeX source; its directory is created.

    Returns
    -------
    Path
        ``out_tex``.
    """
    out_tex = Path(out_tex)
    out_tex.parent.mkdir(parents=True, exist_ok=True)
    ctx = _context(results, Path(figure_dir), out_tex.parent)
    text = _environment().get_template(TEMPLATE_NAME).render(**ctx).lstrip("\n")
    tmp = out_tex.with_name(out_tex.name + ".tmp")
    tmp.write_text(text, encoding="ascii", errors="replace")
    os.replace(tmp, out_tex)  # never leave a half-written .tex behind
    return out_tex


# ----- building -----------------------------------------------------------------------------------
@dataclass(frozen=True)
class BuildResult:
    """The outcome of a PDF build.

    Attributes
    ----------
    pdf : Path or None
        The PDF next to the ``.tex``, or None if none was built.
    ok : bool
        True if the build succeeded without undefined references (or, from
        :func:`build_report`, if TeX is unavailable and only the ``.tex`` was
        written).
    message : str
        What happened, for a person; on failure the LaTeX error and the log's path.
    warnings : list of str
        The undefined-reference warnings of the final LaTeX run.
    """

    pdf: Path | None
    ok: bool
    message: str
    warnings: list[str] = field(default_factory=list)


_UNDEFINED = re.compile(
    r"(LaTeX Warning: (?:Reference|Citation) `[^']*' on page \S+ undefined[^\n]*"
    r"|Package hyperref Warning: (?:Hyper )?[Rr]eference `[^']*' on page \S+ undefined[^\n]*"
    r"|LaTeX Warning: There were undefined references\.?"
    r"|[^\n]*undefined references[^\n]*)")


def _unwrap_log(text: str) -> str:
    """Undo TeX's hard wrapping of log lines at ``max_print_line`` (79) characters."""
    lines, cur = [], ""
    for line in text.splitlines():
        cur += line
        if len(line) != 79:
            lines.append(cur)
            cur = ""
    if cur:
        lines.append(cur)
    return "\n".join(lines)


def _log_warnings(log: str) -> list[str]:
    """Undefined reference and citation warnings, once each, in order."""
    found = [m.group(0).strip() for m in _UNDEFINED.finditer(_unwrap_log(log))]
    return list(dict.fromkeys(found))


def _log_error(log: str) -> str:
    """The first TeX error of a log (``! ...`` and the two lines after it), or ""."""
    lines = _unwrap_log(log).splitlines()
    for i, line in enumerate(lines):
        if line.startswith("! ") or re.match(r"^\S+:\d+: ", line):
            return " | ".join(x.strip() for x in lines[i:i + 3] if x.strip())
    return ""


def _run(cmd: list[str], cwd: Path, timeout: float) -> tuple[int | None, str]:
    """Run a command in its own process group; on timeout kill the whole group (latexmk and pdflatex)."""
    env = dict(os.environ, max_print_line="10000", error_line="254", half_error_line="238")
    with subprocess.Popen(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                          stdin=subprocess.DEVNULL, text=True, errors="replace", env=env,
                          start_new_session=True) as proc:
        try:
            out, _ = proc.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                proc.kill()
            out, _ = proc.communicate()
            return None, out
    return proc.returncode, out


def build_pdf(tex_path: Path, timeout: float = 300) -> BuildResult:
    """Compile a .tex file with latexmk in a build directory and copy the PDF next to it.

    Runs ``latexmk -pdf -interaction=nonstopmode -halt-on-error`` with the
    output directory ``build/`` beside the ``.tex`` (``reports/build/`` for the
    report), from the ``.tex``'s directory so relative figure paths resolve.
    If the first attempt fails, the auxiliary files are removed and it is
    tried once more (stale ``.aux`` files from an older template are a common
    cause).

    Parameters
    ----------
    tex_path : Path
        The LaTeX source.
    timeout : float, optional
        Seconds for each latexmk attempt; the process group is killed after it.

    Returns
    -------
    BuildResult
        ``ok`` is False if latexmk fails or times out, or if the final LaTeX run
        reports undefined references or citations (listed in ``warnings``).
    """
    tex_path = Path(tex_path).resolve()
    build_dir = tex_path.parent / "build"
    build_dir.mkdir(parents=True, exist_ok=True)
    if shutil.which("latexmk") is None:
        return BuildResult(None, False, f"latexmk not found; {_tex.install_hint()}", [])
    cmd = ["latexmk", "-pdf", "-interaction=nonstopmode", "-halt-on-error", "-file-line-error",
           f"-outdir={build_dir}", tex_path.name]
    log_path = build_dir / (tex_path.stem + ".log")
    built = build_dir / (tex_path.stem + ".pdf")
    for attempt in (1, 2):
        rc, output = _run(cmd, tex_path.parent, timeout)
        if rc == 0:
            break
        if rc is None:
            return BuildResult(None, False, f"latexmk timed out after {timeout:g} s; log: {log_path}", [])
        if attempt == 1:
            for ext in (".aux", ".toc", ".out", ".fdb_latexmk", ".fls", ".lof", ".lot"):
                (build_dir / (tex_path.stem + ext)).unlink(missing_ok=True)
    log = log_path.read_text(encoding="latin-1") if log_path.exists() else ""
    warnings = _log_warnings(log)
    if rc != 0:
        error = _log_error(log) or (output.strip().splitlines() or ["no output"])[-1]
        return BuildResult(None, False, f"latexmk failed (exit {rc}): {error}; log: {log_path}", warnings)
    if not built.exists():
        return BuildResult(None, False, f"latexmk succeeded but {built} is missing; log: {log_path}", warnings)
    pdf = tex_path.with_suffix(".pdf")
    shutil.copy2(built, pdf)
    pages = re.search(r"Output written on .*?\((\d+) pages?", log.replace("\n", ""))
    overfull = len(re.findall(r"^Overfull \\[hv]box", log, flags=re.M))
    info = f"wrote {pdf}" + (f" ({pages.group(1)} pages)" if pages else "")
    if overfull:
        info += f"; {_plural(overfull, 'overfull box', 'overfull boxes')}"
    if warnings:
        return BuildResult(pdf, False, f"{info}; undefined references: {len(warnings)} (see {log_path})", warnings)
    return BuildResult(pdf, True, info, [])


def build_report(results_path: Path, figure_dir: Path, out_tex: Path, pdf: bool = True,
                 auto_install_tex: bool = False) -> BuildResult:
    """Read results.json, render the .tex and, if asked, build the PDF.

    Parameters
    ----------
    results_path : Path
        The ``results.json`` written by the runner.
    figure_dir : Path
        The directory the claims' figure paths are relative to.
    out_tex : Path
        Where to write the LaTeX source (the PDF goes beside it).
    pdf : bool, optional
        Build the PDF too (default). If False only the ``.tex`` is written.
    auto_install_tex : bool, optional
        Install TeX with apt-get when it is missing and we are root (see
        :func:`verify.report.tex.ensure_tex`).

    Returns
    -------
    BuildResult
        The result of :func:`build_pdf`; or, when only the ``.tex`` was written
        (``pdf=False``, or TeX is missing and cannot be installed), ``ok=True``,
        ``pdf=None`` and a message that, when TeX is missing, contains the one
        command that installs it.

    Raises
    ------
    ValueError
        If the document's ``schema`` is not 1.
    OSError
        If ``results_path`` cannot be read.
    """
    results = json.loads(Path(results_path).read_text(encoding="utf-8"))
    if results.get("schema") != 1:
        raise ValueError(f"{results_path}: results schema {results.get('schema')!r} is not supported (expected 1)")
    tex_path = render_tex(results, Path(figure_dir), Path(out_tex))
    if not pdf:
        return BuildResult(None, True, f"wrote {tex_path}", [])
    available, message = _tex.ensure_tex(auto_install_tex)
    if not available:
        return BuildResult(None, True, f"wrote {tex_path}; PDF not built: {message}", [])
    return build_pdf(tex_path)

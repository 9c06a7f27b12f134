"""Free text to LaTeX: escaping, transliteration, labels, numbers and verbatim blocks.

Every piece of free text the report takes from ``results.json`` goes through
:func:`latex_escape` (or :func:`plain_text` where no markup may appear: PDF
bookmarks and verbatim blocks). Math from SymPy is trusted and only made safe for
pdflatex by :func:`safe_math`. The output of every function here is pure ASCII.
"""
from __future__ import annotations

import math
import re
import unicodedata
from typing import Any

__all__ = ["latex_escape", "plain_text", "heading", "claim_label", "format_number", "safe_math", "verbatim",
           "math_text", "derivation_label", "caption_text", "prose_text"]

_VERBATIM_WIDTH = 96    # columns of a verbatim block (tracebacks, multi-line strings)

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


#: digits of a number or a hash after which breakable text may break it (exact witnesses have 16-digit terms)
_DIGIT_RUN = 8


def latex_escape(text: Any, breakable: bool = False) -> str:
    """Escape free text for LaTeX text mode.

    Parameters
    ----------
    text : Any
        The text; anything else is converted with ``str`` (``None`` gives "").
    breakable : bool, optional
        Also allow line breaks after ``_``, ``-``, ``/``, ``=`` and ``.``
        between letters, and inside a run of more than :data:`_DIGIT_RUN` digits or hexadecimal digits, for
        identifiers, paths, exact rationals and hashes in narrow table columns.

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
    # the places a long number or hexadecimal hash may break: after every _DIGIT_RUN characters of its run
    runs = {m.start() + k - 1 for m in re.finditer(r"[0-9a-f]{%d,}" % (_DIGIT_RUN + 1), s) if re.search(r"\d", m.group())
            for k in range(_DIGIT_RUN, len(m.group()), _DIGIT_RUN)} if breakable else set()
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
            elif breakable and i in runs:
                # an exact rational's numerator or denominator, or a commit hash, is longer than a narrow column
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


def heading(text: Any, prose: bool = False) -> str:
    """Escaped text for a sectioning command, with an ASCII form for the PDF bookmarks.

    Parameters
    ----------
    text : Any
        The heading's free text.
    prose : bool, optional
        Typeset its plain-text symbols as math (:func:`prose_text`), for a claim's title.

    Returns
    -------
    str
        :func:`latex_escape` of ``text``; when escaping changed it, wrapped in
        ``\\texorpdfstring`` with a plain ASCII form for the bookmarks.
    """
    tex = prose_text(text) if prose else latex_escape(text)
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


def safe_math(latex: str) -> str:
    """Trusted math content, made safe for pdflatex without changing its meaning.

    Parameters
    ----------
    latex : str
        Math-mode LaTeX (``sympy.latex`` output, or an erratum's formula).

    Returns
    -------
    str
        ``latex`` without blank lines (a paragraph break inside math is an
        error) and with every non-ASCII character replaced by its LaTeX symbol
        (sympy prints a symbol named ``ρ`` as ``ρ``).
    """
    text = re.sub(r"\n\s*\n", "\n", str(latex)).strip()
    return "".join(ch if ord(ch) < 128 else (_UNICODE[ch][0] if ch in _UNICODE else latex_escape(_fold(ch)))
                   for ch in text)


def verbatim(text: str) -> str:
    """A fancyvrb block of ASCII text, hard-wrapped so that nothing runs off the page.

    Parameters
    ----------
    text : str
        Multi-line text (a traceback, say); it goes through :func:`plain_text`.

    Returns
    -------
    str
        A ``Verbatim`` environment whose lines are at most 96
        columns (longer ones continue, indented, on the next line); an
        ``\\end{Verbatim}`` inside the text cannot close it.
    """
    lines = []
    for line in plain_text(text).rstrip("\n").split("\n"):
        while len(line) > _VERBATIM_WIDTH:
            lines.append(line[:_VERBATIM_WIDTH])
            line = "    " + line[_VERBATIM_WIDTH:]
        lines.append(line)
    body = "\n".join(lines).replace(r"\end{Verbatim}", r"\end {Verbatim}")
    return "\\begin{Verbatim}[fontsize=\\footnotesize,frame=leftline]\n" + body + "\n\\end{Verbatim}"


# ----- text with math: derivation labels and figure captions ---------------------------------------
def _balanced(math: str) -> bool:
    """Whether math-mode text has balanced braces (outside ``\\{``/``\\}``) and no paragraph break or ``$``."""
    depth, i = 0, 0
    while i < len(math):
        ch = math[i]
        if ch == "\\":
            i += 2
            continue
        depth += {"{": 1, "}": -1}.get(ch, 0)
        if depth < 0 or ch == "$":
            return False
        i += 1
    return depth == 0 and not re.search(r"\n\s*\n", math)


def _math_segments(text: str) -> list[tuple[bool, str]] | None:
    """``text`` split at unescaped ``$`` into (is_math, piece); None when the dollars do not pair up."""
    pieces = re.split(r"(?<!\\)\$", text)
    if len(pieces) % 2 == 0:
        return None
    return [(i % 2 == 1, piece) for i, piece in enumerate(pieces)]


def math_text(text: Any) -> str:
    """Free text in which ``$...$`` segments are math: the math is kept, everything else escaped.

    Parameters
    ----------
    text : Any
        The text (``str`` of it); ``None`` gives "".

    Returns
    -------
    str
        Each ``$...$`` segment as ``\\ensuremath{...}`` (made safe with :func:`safe_math`), the
        rest through :func:`latex_escape`. Unpaired dollars, or a segment whose braces do not
        balance, are escaped as text, so that a malformed label can never break the build.
    """
    if text is None:
        return ""
    segments = _math_segments(str(text))
    if segments is None:
        return latex_escape(text)
    return "".join((r"\ensuremath{" + safe_math(piece) + "}" if _balanced(piece) else latex_escape("$" + piece + "$"))
                   if is_math else latex_escape(piece) for is_math, piece in segments)


_LATEX_MATH = re.compile(r"\\[A-Za-z]+|[\^_{}]")


def derivation_label(label: Any) -> str:
    """A derivation step's label: math where it is written as math, else escaped text.

    Parameters
    ----------
    label : Any
        The label a check gave :meth:`verify.core.Outcome.derive`: plain text, text with
        ``$...$`` math, or (as most checks write it) math-mode LaTeX without dollars, such as
        ``\\dot x \\;(\\omega,\\nu)``.

    Returns
    -------
    str
        With dollars, :func:`math_text`; without, a label holding a control word, or ``^``, ``_``
        or braces and no word of text, is typeset as math (when its braces balance); anything else
        is escaped.
    """
    s = "" if label is None else str(label)
    if "$" in s:
        return math_text(s)
    # math-mode LaTeX: a control word, or ^ _ { in a label without a word of text (a_b, x^2, F_{phi})
    words = re.sub(r"\\[A-Za-z]+", " ", s)
    if (re.search(r"\\[A-Za-z]+", s) or (_LATEX_MATH.search(s) and not re.search(r"[A-Za-z]{4}", words))) \
            and _balanced(s):
        return r"\ensuremath{" + safe_math(s) + "}"
    return latex_escape(s)


# Plain-text names of the paper's symbols, as checks write them in captions, and their math.
_SYMBOLS = [(re.compile(r"(?<![A-Za-z0-9_\\])" + pattern + r"(?![A-Za-z0-9_])"), tex) for pattern, tex in (
    (r"Pi_P\(Ve_max\)", r"\Pi_{P(V_e^{\max})}"), (r"Pi_P\(Ve\)", r"\Pi_{P(V_e)}"),
    (r"Gamma_P\(Ve_max\)", r"\Gamma_{P(V_e^{\max})}"), (r"Gamma_P\(Ve\)", r"\Gamma_{P(V_e)}"),
    (r"P\(Ve_max\)", r"P(V_e^{\max})"), (r"P\(Ve\)", r"P(V_e)"),
    (r"R_S'", r"R_S'"), (r"R_R'", r"R_R'"), (r"R_S", r"R_S"), (r"R_R", r"R_R"),
    (r"Ve_max", r"V_e^{\max}"), (r"Vp_max", r"V_p^{\max}"), (r"Ve", r"V_e"), (r"Vp", r"V_p"),
    (r"rho_v", r"\rho_v"), (r"rho_d", r"\rho_d"), (r"y_c", r"y_c"), (r"s_c", r"s_c"),
    (r"q1", r"q_1"), (r"q2", r"q_2"), (r"phi_TS", r"\phi_{TS}"), (r"T_HJI", r"T_{\mathrm{HJI}}"),
    (r"xi", r"\xi"), (r"psi", r"\psi"), (r"z0", r"z_0"), (r"d_fv", r"d_{fv}"),
)]


def _symbol_pieces(text: str) -> list[tuple[bool, str]]:
    """Plain text cut into (is_math, piece) at the known symbol names (their math as the piece)."""
    out: list[tuple[bool, str]] = []
    i = 0
    while i < len(text):
        best = None
        for pattern, tex in _SYMBOLS:
            m = pattern.search(text, i)
            if m and (best is None or m.start() < best[0].start()):
                best = (m, tex)
        if best is None:
            out.append((False, text[i:]))
            break
        m, tex = best
        if m.start() > i:
            out.append((False, text[i:m.start()]))
        out.append((True, tex))
        i = m.end()
    return out


#: the Greek letters checks spell out, as words or as a symbol's base or subscript
_GREEK = {name: "\\" + name for name in ("alpha", "beta", "gamma", "delta", "theta", "kappa", "lambda", "mu", "nu", "xi",
                                          "pi", "rho", "sigma", "tau", "phi", "psi", "omega", "Gamma", "Delta", "Theta",
                                          "Lambda", "Xi", "Pi", "Sigma", "Phi", "Psi", "Omega")}
_GREEK["eps"] = r"\varepsilon"
_FUNCTIONS = ("sin", "cos", "tan", "exp", "log")
# a plain-text symbol: a base, subscripts after underscores, a power; not inside a path, a JSON path or a word
_GENERIC = re.compile(r"(?<![A-Za-z_/.\\])([A-Za-z][A-Za-z0-9]*)((?:_[A-Za-z0-9]+)*)(\^[0-9]+)?(?![A-Za-z0-9_])")


def _subscript(sub: str) -> str:
    """One subscript of a plain-text symbol in math: a Greek name as its letter, ``max``/``min`` as operators, the
    rest as written (``TS``, ``fv``: as the paper's named symbols are set)."""
    if sub in _GREEK:
        return _GREEK[sub]
    if sub in ("max", "min"):
        return "\\" + sub
    return sub


def _generic_symbol(m: re.Match) -> tuple[str, str] | None:
    """``("math", tex)`` for a plain-text symbol (``phi_TS``, ``r_bar_1``, ``d^2``, ``tau_s``, a Greek name),
    ``("code", text)`` for an identifier of the code (a word with underscores, ``negative_controls``), None for a word
    of text."""
    base, subs, power = m.group(1), [x for x in m.group(2).split("_") if x], m.group(3) or ""
    if not power and m.string[m.end():m.end() + 1] == "/":
        return None   # a directory of a path
    letter = len(base) == 1 or re.fullmatch(r"[A-Za-z][0-9]+", base)
    if not (base in _GREEK or (subs and letter) or power):
        return ("code", m.group(0)) if subs else None
    head = _GREEK.get(base) or ("\\" + base if base in _FUNCTIONS else
                                base[0] + "_{" + base[1:] + "}" if letter and len(base) > 1 else base)
    if "bar" in subs:
        subs.remove("bar")
        head = r"\bar{" + head + "}"
    tex = head + ("_{" + ",".join(_subscript(x) for x in subs) + "}" if subs else "")
    return "math", tex + power


def _generic_pieces(text: str) -> list[tuple[bool | str, str]]:
    """Plain text cut into pieces: ``(True, math)`` for the symbols :func:`_generic_symbol` recognizes, ``("code",
    text)`` for code identifiers, ``(False, text)`` for the rest."""
    out: list[tuple[bool | str, str]] = []
    i = 0
    for m in _GENERIC.finditer(text):
        kind = _generic_symbol(m)
        if kind is None:
            continue
        if m.start() > i:
            out.append((False, text[i:m.start()]))
        out.append((True, kind[1]) if kind[0] == "math" else ("code", kind[1]))
        i = m.end()
    if i < len(text):
        out.append((False, text[i:]))
    return out


def _typeset(text: Any, breakable: bool) -> str:
    """Plain text with ``$...$`` math kept, the paper's named symbols, any plain-text symbol and code identifier
    typeset; the shared core of :func:`caption_text` and :func:`prose_text`."""
    if text is None:
        return ""
    segments = _math_segments(str(text)) or [(False, str(text))]
    pieces: list[tuple[bool | str, str]] = []
    for is_math, piece in segments:
        if is_math:
            pieces.append((True, piece) if _balanced(piece) else (False, "$" + piece + "$"))
            continue
        for known, sub in _symbol_pieces(piece):
            pieces.extend([(known, sub)] if known else _generic_pieces(sub))
    merged: list[tuple[bool | str, str]] = []
    for is_math, piece in pieces:
        power = re.match(r"\^[0-9]+", piece) if is_math is False else None
        if power and merged and merged[-1][0] is True:   # a named symbol's power: rho_v^4
            merged[-1] = (True, merged[-1][1] + power.group(0))
            piece = piece[power.end():]
            if not piece:
                continue
        if (is_math is True and len(merged) >= 2 and merged[-2][0] is True and merged[-1][0] is False
                and merged[-1][1].strip() in ("-", "+", "=", "<", ">", "<=", ">=")):
            op = {"<=": r"\le", ">=": r"\ge"}.get(merged[-1][1].strip(), merged[-1][1].strip())
            merged[-2:] = [(True, f"{merged[-2][1]} {op} {piece}")]
        elif is_math is True and merged and merged[-1][0] is True:
            merged[-1] = (True, merged[-1][1] + " " + piece)
        else:
            merged.append((is_math, piece))
    return "".join(r"\ensuremath{" + safe_math(piece) + "}" if is_math is True else
                   r"\texttt{" + latex_escape(piece, breakable=True) + "}" if is_math == "code" else
                   latex_escape(piece, breakable=breakable) for is_math, piece in merged)


def caption_text(text: Any) -> str:
    """A figure caption: ``$...$`` math kept, the paper's symbols written in plain text typeset as math.

    Parameters
    ----------
    text : Any
        The caption a check gave :meth:`verify.core.Context.save_figure`.

    Returns
    -------
    str
        As :func:`math_text`, and outside the math the names ``R_S``, ``R_S'``, ``Pi_P(Ve)``,
        ``Pi_P(Ve_max)``, ``Gamma_P(Ve)``, ``P(Ve_max)``, ``Ve_max``, ``Ve``, ``rho_v``, ``y_c``,
        ``q1``... (whole words only) become their symbols, and so does any plain-text symbol
        (:func:`prose_text`); ``A - B`` between two symbols is one formula with a minus sign. Everything
        else is escaped.
    """
    return _typeset(text, breakable=False)


def prose_text(text: Any) -> str:
    """A sentence of a check or of the catalogue, as prose (issue 28: no raw ASCII identifiers in prose).

    Parameters
    ----------
    text : Any
        Free text: a statement, a method's detail, an erratum, a finding's cause.

    Returns
    -------
    str
        As :func:`caption_text` (the paper's named symbols and every plain-text symbol as math: a Greek name, a
        letter with subscripts such as ``phi_TS``, ``r_bar_1``, ``tau_s``, a power such as ``d^2``; not inside a
        path or a JSON path; a code identifier with underscores in typewriter), with line breaks allowed in the
        text (:func:`latex_escape`, ``breakable``), for table cells and narrow columns.
    """
    return _typeset(text, breakable=True)


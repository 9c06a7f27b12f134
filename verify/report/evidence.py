"""Evidence to LaTeX: any JSON value a check records, typeset readably in about a page.

A check may record anything JSON can hold. :func:`render_evidence` chooses a form by shape: a
description list of a dict's entries, a table of a list of records (or of a dict of records), a
number list with its count and range, a verbatim block for multi-line text. What does not fit is
summarised, never dropped silently: a long list shows its first rows, the count and the JSON path
where ``results.json`` keeps it whole (``claims.<id>.evidence.<key>...``); a structure nested too
deep is named by its shape and path. Nothing is ever printed as a cut JSON text.

The amount shown is chosen per claim: the renderer tries a few levels of detail, from generous to
terse, and keeps the first whose estimated height fits about one page (:data:`PAGE_LINES`).
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

from verify.report.escape import format_number, latex_escape, prose_text, verbatim

__all__ = ["render_evidence", "compact", "format_value", "json_path", "PAGE_LINES"]

#: About how many lines of text a claim's evidence may take (a page of the report holds about 60).
PAGE_LINES = 10

_INLINE_NUMBERS = 8     # a numeric list this short is shown whole
_HEAD_NUMBERS = 6       # numbers shown of a longer one
_MAX_STRING = 2000      # characters shown of a long string (its path names the whole text); the notes of checks are shorter
_VERBATIM_LINES = 14    # lines shown of a multi-line string
_INLINE_CHARS = 90      # a nested value this short (as text) is shown inline in a table cell
_TOP_KEYS = 40          # entries of the evidence dict itself shown at every level of detail
_TABLE_COLUMNS = 6      # columns of one table; more keys are split over several tables
_LONG_KEY = 40          # characters; longer evidence keys are typeset as body text, not as a label
_CHARS_PER_LINE = 100   # of body text, to estimate heights
_NATURAL_TABLE_CHARS = 34   # a table this narrow (characters) keeps its natural width: the appendix's columns hold ~45


@dataclass(frozen=True)
class _Limits:
    """One level of detail: rows of a table or items of a list, entries of a dict, levels of nesting shown, and
    tables of six columns shown of a wide list of records."""

    rows: int
    keys: int
    depth: int
    groups: int = 3


# From generous to terse; the first that fits the budget is used. The evidence's own entries are always all shown
# (up to _TOP_KEYS): only what is nested in them is shortened.
_LEVELS = (_Limits(10, 30, 4), _Limits(8, 20, 3), _Limits(6, 14, 3), _Limits(5, 10, 3), _Limits(4, 8, 2, 2),
           _Limits(3, 6, 2, 1), _Limits(2, 5, 2, 1), _Limits(2, 4, 1, 1))


@dataclass(frozen=True)
class _Block:
    """Rendered LaTeX and an estimate of its height in lines; ``nested``: the shape of a value beyond the depth shown
    (:func:`_summary`), which its parent lists with its siblings' on one line instead of a line each."""

    tex: str
    lines: float
    nested: str | None = None


# ----- paths into results.json -------------------------------------------------------------------
_PLAIN_KEY = re.compile(r"^[A-Za-z0-9_\-]+$")


def json_path(base: str, key: Any) -> str:
    """The path of ``key`` below ``base``: ``base.key``, ``base["odd key"]`` or ``base[3]``.

    Parameters
    ----------
    base : str
        The path so far (for example ``claims.lemma-1.evidence``); may be empty.
    key : str or int
        A dict key or a list index.

    Returns
    -------
    str
        The joined path, in the dotted form a reader types into ``jq`` (keys that are not plain
        identifiers are quoted).
    """
    if isinstance(key, int):
        return f"{base}[{key}]"
    key = str(key)
    if _PLAIN_KEY.match(key):
        return f"{base}.{key}" if base else key
    quoted = key.replace("\\", "\\\\").replace('"', '\\"')
    return f'{base}["{quoted}"]'


def _where(path: str) -> str:
    """``results.json, <path>`` typeset (the path breakable)."""
    if not path:
        return r"results.json"
    return r"results.json, \texttt{" + latex_escape(path, breakable=True) + "}"


def _note(text: str, path: str) -> str:
    """A small italic remark (``text`` is LaTeX, escaped by the caller) that names where the whole value is kept."""
    return rf"{{\footnotesize\emph{{({text}; full: }}{_where(path)}\emph{{)}}}}"


# ----- shapes ------------------------------------------------------------------------------------
def _is_number(v: Any) -> bool:
    """A JSON number (booleans are not numbers here)."""
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _is_scalar(v: Any) -> bool:
    return not isinstance(v, (dict, list, tuple))


def _describe(v: Any) -> str:
    """A few words for a nested value's shape: ``dict of 5 keys (a, b, ...)``, ``list of 12 items``."""
    if isinstance(v, dict):
        short = [str(k) if len(str(k)) <= 24 else str(k)[:20].rstrip() + "..." for k in list(v)[:4]]
        names = ", ".join(short) + (", ..." if len(v) > 4 else "")
        return f"dict of {len(v)} {'key' if len(v) == 1 else 'keys'} ({names})" if v else "empty dict"
    if isinstance(v, (list, tuple)):
        return f"list of {len(v)} {'item' if len(v) == 1 else 'items'}" if v else "empty list"
    return type(v).__name__


def _plain(v: Any) -> str:
    """A scalar or a small nested value as plain text (for measuring and for inline cells)."""
    if isinstance(v, float):
        return f"{v:.6g}"
    if isinstance(v, dict):
        return ", ".join(f"{k}: {_plain(x)}" for k, x in v.items())
    if isinstance(v, (list, tuple)):
        return "(" + ", ".join(_plain(x) for x in v) + ")"
    return str(v)


def _inline_ok(v: Any) -> bool:
    """Whether a nested value is small enough to be shown inline (a pair, a short flat dict or list)."""
    if _is_scalar(v):
        return True
    items = v.values() if isinstance(v, dict) else v
    return (len(v) <= 6 and all(_is_scalar(x) for x in items) and len(_plain(v)) <= _INLINE_CHARS)


# ----- scalars and inline values -----------------------------------------------------------------
def _scalar(v: Any, path: str = "") -> str:
    """One JSON scalar; the strings the runner uses for non-finite floats print as math."""
    if isinstance(v, str):
        special = {"inf": r"\ensuremath{\infty}", "-inf": r"\ensuremath{-\infty}", "nan": r"\texttt{nan}"}
        if v in special:
            return special[v]
        # a sentence is prose (its symbols as math); a single token (a name, a path) is escaped as it is
        text = prose_text if " " in v.strip() else (lambda t: latex_escape(t, breakable=True))
        if len(v) > _MAX_STRING:
            cut = v.rfind(" ", 0, _MAX_STRING)
            cut = cut if cut > _MAX_STRING // 2 else _MAX_STRING
            return text(v[:cut]) + r"\ldots{} " + _note(f"{len(v)} characters", path)
        return text(v)
    return format_number(v)


def _inline(v: Any) -> str:
    """A small value inline: scalars as themselves, lists as ``(a, b)``, dicts as ``k: v, k: v``."""
    if _is_scalar(v):
        return _scalar(v)
    if isinstance(v, dict):
        return ", ".join(rf"{latex_escape(k, breakable=True)}: {_scalar(x)}" for k, x in v.items())
    return "(" + ", ".join(_scalar(x) for x in v) + ")"


def _width(v: Any) -> int:
    """About how many characters a table cell shows."""
    return len(_plain(v)) if _inline_ok(v) else len(_describe(v).split(" (")[0]) + 2


def _cell(v: Any) -> tuple[str, bool]:
    """A table cell and whether it was summarised (too big to show inline)."""
    if _inline_ok(v):
        return _inline(v), False
    return rf"\emph{{[{_describe(v).split(' (')[0]}]}}", True


def _number_list(values: list[Any], path: str) -> _Block:
    """A numeric list: whole if short, else the first few plus count, range and path."""
    if len(values) <= _INLINE_NUMBERS:
        return _Block("[" + ", ".join(format_number(v) for v in values) + "]", 1 + len(values) / 12)
    finite = [v for v in values if not (isinstance(v, float) and not math.isfinite(v))]
    rng = (f", min {format_number(min(finite))}, max {format_number(max(finite))}" if finite else "")
    head = ", ".join(format_number(v) for v in values[:_HEAD_NUMBERS])
    return _Block(rf"[{head}, \ldots] " + _note(f"{len(values)} values{rng}", path), 2)


def _tuple_list(values: list[list[Any]], rows: int, path: str) -> _Block:
    """A list of short scalar tuples (points, intervals, events): the first few plus the count and path."""
    shown = values[:max(rows, _HEAD_NUMBERS)]
    body = "; ".join(_inline(t) for t in shown)
    lines = 1 + len(_plain(shown)) / _CHARS_PER_LINE
    if len(shown) == len(values):
        return _Block(f"[{body}]", lines)
    return _Block(rf"[{body}; \ldots] " + _note(f"{len(values)} entries", path), lines + 1)


# ----- tables ------------------------------------------------------------------------------------
def _column_groups(keys: list[str]) -> list[list[str]]:
    """The keys split into groups of at most :data:`_TABLE_COLUMNS` (one table each)."""
    return [keys[i:i + _TABLE_COLUMNS] for i in range(0, len(keys), _TABLE_COLUMNS)] or [[]]


def _table(header: list[str], rows: list[list[str]], widths: list[int], label_col: bool = False) -> str:
    """A small table: natural width when narrow, else ``tabularx`` over the line width with wrapping cells.

    With ``label_col`` the first column holds row names: as narrow as they are when short.
    """
    n = len(header)
    if sum(widths) + 2 * n <= _NATURAL_TABLE_CHARS:
        spec = "l" * n
        begin, end = rf"\begin{{tabular}}{{@{{}}{spec}@{{}}}}", r"\end{tabular}"
    else:
        # \hspace{0pt} lets a cell's first word hyphenate
        col = r">{\raggedright\arraybackslash\hspace{0pt}}X"
        first = ("l" if widths[0] <= 16 else r">{\raggedright\arraybackslash\hspace{0pt}}p{0.2\linewidth}") if label_col else col
        spec = first + col * (n - 1)
        begin, end = rf"\begin{{tabularx}}{{\linewidth}}{{@{{}}{spec}@{{}}}}", r"\end{tabularx}"
    lines = [r"\mbox{}\par\smallskip{\footnotesize\setlength{\tabcolsep}{4pt}" + begin, r"\toprule",
             " & ".join(header) + r" \\", r"\midrule"]
    lines += [" & ".join(r) + r" \\" for r in rows]
    lines += [r"\bottomrule", end + r"}\par"]
    return "\n".join(lines)


def _head(key: Any) -> str:
    """A column header: the JSON key in small sans serif (which hyphenates, unlike typewriter type)."""
    return r"\textsf{" + latex_escape(key, breakable=True) + "}"


def _records(rows: list[dict[str, Any]], names: list[str] | None, lim: _Limits, path: str,
             corner: str = "") -> _Block:
    """Records (dicts) as tables: one row each, the first ``lim.rows`` rows, columns in groups of six.

    ``names`` are row names for a dict of records (its keys), shown in a first column; for a list the
    rows are numbered only when the table is split or cut.
    """
    keys = list(dict.fromkeys(k for row in rows for k in row))
    shown = rows[:_cut(len(rows), lim.rows)]
    summarised = False
    cells = []
    for row in shown:
        out = []
        for k in keys:
            if k in row:
                text, cut = _cell(row[k])
                summarised |= cut
            else:
                text = "--"
            out.append(text)
        cells.append(out)
    groups = _column_groups(keys)
    hidden = [k for g in groups[lim.groups:] for k in g]
    groups = groups[:lim.groups]
    label_col = names is not None or len(groups) > 1 or len(shown) < len(rows)
    labels = ([latex_escape(n, breakable=True) for n in names[:len(shown)]] if names is not None
              else [format_number(i) for i in range(len(shown))])
    tex, height = [], 0.0
    for group in groups:
        idx = [keys.index(k) for k in group]
        header = ([_head(corner or ("key" if names is not None else "#"))] if label_col else []) + [_head(k) for k in group]
        body = [([labels[r]] if label_col else []) + [cells[r][i] for i in idx] for r in range(len(shown))]
        widths = ([max(len(str(n)) for n in (names or ["#"]))] if label_col else []) + [
            max([len(str(k))] + [_width(row.get(k, "")) for row in shown]) for k in group]
        tex.append(_table(header, body, widths, label_col))
        wrap = max(1.0, sum(widths) / 110)  # footnotesize: about 110 characters a line
        height += 2.2 + len(shown) * 0.85 * wrap
    notes = []
    if len(shown) < len(rows):
        notes.append(f"first {len(shown)} of {len(rows)} {'rows' if names is None else 'entries'}")
    if hidden:
        names = ", ".join(str(k) for k in hidden[:4]) + (", ..." if len(hidden) > 4 else "")
        notes.append(f"{len(hidden)} more columns: " + latex_escape(names, breakable=True))
    if summarised:
        notes.append("nested values in brackets")
    if notes:
        tex.append(_note("; ".join(notes), path))
        height += 1
    return _Block("\n".join(tex), height)


def _records_like(value: dict[str, Any]) -> bool:
    """A dict whose values are records sharing their keys (per stratum, per mirror): shown as one table."""
    if len(value) < 2 or not all(isinstance(v, dict) and v for v in value.values()):
        return False
    keys = list(dict.fromkeys(k for v in value.values() for k in v))
    if len(keys) > 3 * _TABLE_COLUMNS or any(len(str(k)) > _LONG_KEY for k in value):
        return False
    cells = [x for v in value.values() for x in v.values()]
    # mostly small cells: a dict of large nested structures reads better as a list of its parts
    return sum(not _inline_ok(x) for x in cells) <= 0.25 * len(cells)


# ----- the renderer ------------------------------------------------------------------------------
def _cut(n: int, limit: int) -> int:
    """How many of ``n`` items to show under ``limit``: all of them when only one or two would be left out."""
    return n if n <= limit + 2 else limit


def _render(value: Any, path: str, depth: int, lim: _Limits) -> _Block:
    """One value at one level of detail (see :func:`render_evidence`)."""
    if isinstance(value, dict):
        return _dict(value, path, depth, lim)
    if isinstance(value, (list, tuple)):
        return _list(list(value), path, depth, lim)
    if isinstance(value, str) and "\n" in value.strip("\n"):
        text = value.strip("\n").split("\n")
        shown = "\n".join(text[:_VERBATIM_LINES])
        # \mbox{} puts an item's label on a line of its own, above the block.
        tex = "\\mbox{}\n" + verbatim(shown) + "\n"
        if len(text) > _VERBATIM_LINES:
            tex += _note(f"first {_VERBATIM_LINES} of {len(text)} lines", path) + "\n"
        return _Block(tex, 2 + min(len(text), _VERBATIM_LINES) * 1.2)
    tex = _scalar(value, path)
    return _Block(tex, max(1.0, len(_plain(value)[:_MAX_STRING]) / _CHARS_PER_LINE))


def _summary(value: Any, path: str) -> _Block:
    """A nested value beyond the depth shown: its shape and where it is (alone), or its size (:attr:`_Block.nested`)
    for its parent's one line of the entries kept in ``results.json`` only (:func:`_nested_line`)."""
    size = (f"{len(value)} {'key' if len(value) == 1 else 'keys'}" if isinstance(value, dict) else
            f"{len(value)} {'item' if len(value) == 1 else 'items'}" if isinstance(value, (list, tuple)) else "")
    return _Block(rf"\emph{{{latex_escape(_describe(value), breakable=True)}}} " + _note("in results.json", path), 1.2,
                  nested=size)


def _nested_line(nested: list[tuple[Any, str]], path: str) -> _Block:
    """One line naming the entries of ``path`` that are kept in ``results.json`` only, with their sizes."""
    text = ", ".join(f"{k} ({size})" if size else str(k) for k, size in nested)
    return _Block(r"\item[] \emph{" + f"in results.json only: {latex_escape(text, breakable=True)}" + "} "
                  + _note(f"{len(nested)} nested {'entry' if len(nested) == 1 else 'entries'}", path),
                  1.0 + len(text) / _CHARS_PER_LINE)


def _dict(value: dict[str, Any], path: str, depth: int, lim: _Limits) -> _Block:
    if not value:
        return _Block(r"\emph{(empty)}", 1)
    if depth >= lim.depth:
        return _summary(value, path)
    if _records_like(value):
        return _records(list(value.values()), [str(k) for k in value], lim, path)
    entries = list(value.items())
    keep = _TOP_KEYS if depth == 0 else _cut(len(entries), lim.keys)
    children = [_render(v, json_path(path, k), depth + 1, lim) for k, v in entries[:keep]]
    return _items(entries, children, path)


def _item(key: Any, child: _Block) -> _Block:
    """One entry of an ``evidence`` list."""
    k = latex_escape(key, breakable=True)
    # a nested list starts on the line below its key (\mbox{} gives the label a line of its own)
    body = ("\\mbox{}\n" + child.tex, child.lines + 1) if child.tex.startswith("\\begin{evidence}") else (child.tex, child.lines)
    child = _Block(*body)
    # a long key (a proved statement, say) cannot wrap inside a label: put it in the item's body
    if len(str(key)) <= _LONG_KEY:
        return _Block(rf"\item[{{{k}}}] {child.tex}", max(1.0, child.lines))
    return _Block(rf"\item[] \emph{{{k}}}: {child.tex}", max(1.0, child.lines + len(str(key)) / _CHARS_PER_LINE))


def _items(entries: list[tuple[Any, Any]], children: list[_Block], path: str) -> _Block:
    """The ``evidence`` list of a dict's first ``len(children)`` entries, and a line naming the rest."""
    pairs = list(zip(entries, children))
    nested = [(k, c.nested) for (k, _), c in pairs if c.nested is not None]
    if len(nested) < 2:   # a single one reads as well in place
        nested = []
    shown = [_item(k, c) for (k, _), c in pairs if not (nested and c.nested is not None)]
    if nested:
        shown.append(_nested_line(nested, path))
    items = [b.tex for b in shown]
    height = sum(b.lines for b in shown)
    keep = len(children)
    if len(entries) > keep:
        rest = [str(k) for k, _ in entries[keep:]]
        names = ", ".join(rest[:6]) + (", ..." if len(rest) > 6 else "")
        items.append(r"\item[] \emph{and " + f"{len(rest)} more: " + latex_escape(names, breakable=True) + "} "
                     + _note(f"{len(entries)} entries in all", path))
        height += 1.5
    return _Block("\\begin{evidence}\n" + "\n".join(items) + "\n\\end{evidence}", height + 0.5)


def _list(value: list[Any], path: str, depth: int, lim: _Limits) -> _Block:
    if not value:
        return _Block(r"\emph{(empty list)}", 1)
    if all(_is_number(v) for v in value):
        return _number_list(value, path)
    if all(isinstance(t, (list, tuple)) and 0 < len(t) <= 6 and all(_is_scalar(x) for x in t) for t in value):
        return _tuple_list(value, lim.rows, path)
    if all(_is_scalar(v) for v in value) and len(value) <= _INLINE_NUMBERS and len(_plain(value)) < 120:
        return _Block("[" + ", ".join(_scalar(v) for v in value) + "]", 1 + len(_plain(value)) / _CHARS_PER_LINE)
    if depth >= lim.depth:
        return _summary(value, path)
    if all(isinstance(v, dict) and v for v in value):
        return _records(value, None, lim, path)
    shown = value[:_cut(len(value), lim.rows)]
    children = [_render(v, json_path(path, i), depth + 1, lim) for i, v in enumerate(shown)]
    items = [rf"\item {c.tex}" for c in children]
    height = sum(max(1.0, c.lines) for c in children) + 0.5
    if len(value) > len(shown):
        items.append(r"\item " + _note(f"first {len(shown)} of {len(value)} items", path))
        height += 1
    return _Block("\\begin{itemize}\n" + "\n".join(items) + "\n\\end{itemize}", height)


def _fit_entries(value: dict[str, Any], path: str, budget: float) -> _Block:
    """The evidence dict with a level of detail per entry: small entries in full, large ones shortened.

    Every entry starts at the tersest level; then, as long as the total fits ``budget``, the entry whose
    next level costs the fewest extra lines is shown in more detail.
    """
    entries = list(value.items())[:_TOP_KEYS]
    options = [[_render(v, json_path(path, k), 1, lim) for lim in reversed(_LEVELS)] for k, v in entries]
    level = [0] * len(entries)

    def cost(i: int, j: int) -> float:
        return _item(entries[i][0], options[i][j]).lines

    total = sum(cost(i, 0) for i in range(len(entries)))
    while True:
        steps = [(cost(i, level[i] + 1) - cost(i, level[i]), i) for i in range(len(entries))
                 if level[i] + 1 < len(_LEVELS)]
        steps = [(d, i) for d, i in steps if total + d <= budget]
        if not steps:
            break
        d, i = min(steps)
        level[i] += 1
        total += d
    return _items(list(value.items()), [options[i][level[i]] for i in range(len(entries))], path)


def render_evidence(value: Any, path: str = "evidence", budget: float = PAGE_LINES) -> str:
    """Typeset an arbitrary JSON value readably, in at most about ``budget`` lines.

    Parameters
    ----------
    value : Any
        Parsed JSON: dicts, lists, strings, numbers, booleans, null.
    path : str, optional
        Where ``value`` is in ``results.json`` (``claims.<id>.evidence``): every summary names the
        path of the whole value it shortens.
    budget : float, optional
        About how many lines the evidence may take (default :data:`PAGE_LINES`, a page).

    Returns
    -------
    str
        LaTeX for text mode. A dict becomes an ``evidence`` list (a compact ``description`` defined
        by the template) of escaped keys; a list of records, or a dict of records that share their
        keys (per stratum, per mirror...), a table (``tabularx`` when wide, at most six columns per
        table, small nested values inline and larger ones named by their shape); a numeric list its
        first few entries with the count, minimum and maximum; a list of short tuples its first few
        tuples; a multi-line string a verbatim block; scalars via :func:`format_number` or
        :func:`latex_escape`. The most detailed of a few levels (rows per table, entries per dict,
        depth) whose estimated height fits ``budget`` is used; whatever is shortened says what was
        left out and names its path.
    """
    if isinstance(value, dict) and value:
        return _fit_entries(value, path, budget).tex
    block = None
    for lim in _LEVELS:
        block = _render(value, path, 0, lim)
        if block.lines <= budget:
            break
    assert block is not None
    return block.tex


def compact(value: Any, limit: int = 300) -> str:
    """A nested value as one line of ``key: value`` text, floats to 6 digits; never a cut JSON text.

    Parameters
    ----------
    value : Any
        Parsed JSON.
    limit : int, optional
        Characters of text shown; a longer value is named by its shape instead (the JSON file keeps
        every digit).

    Returns
    -------
    str
        The text, escaped and breakable, in a small typewriter font.
    """
    text = _plain(value)
    if len(text) > limit:
        text = _describe(value)
    return r"\texttt{\small " + latex_escape(text, breakable=True) + "}"


def format_value(v: Any) -> str:
    """A parameter or setting value: numbers formatted, pairs as tuples, the rest escaped.

    Parameters
    ----------
    v : Any
        A JSON value from the parameters, the run settings or the environment.

    Returns
    -------
    str
        A numeric list as a tuple ``(a, b)``; a list of other scalars comma-separated; a dict as
        ``key: value`` pairs separated by semicolons (nested values the same way, in parentheses);
        numbers via :func:`~verify.report.escape.format_number`; strings escaped (breakable).
    """
    if isinstance(v, list) and all(_is_number(x) for x in v):
        return "(" + ", ".join(format_number(x) for x in v) + ")"
    if isinstance(v, list):
        return ", ".join(format_value(x) if _is_scalar(x) else "(" + format_value(x) + ")" for x in v) or r"\emph{none}"
    if isinstance(v, dict):
        return "; ".join(rf"{latex_escape(k, breakable=True)}: "
                         + (format_value(x) if _is_scalar(x) or isinstance(x, list) else "(" + format_value(x) + ")")
                         for k, x in v.items()) or r"\emph{none}"
    return format_number(v) if not isinstance(v, str) else latex_escape(v, breakable=True)

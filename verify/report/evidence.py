"""Evidence to LaTeX: any JSON value a check records, typeset readably and within bounds.

A check may record anything JSON can hold. :func:`render_evidence` chooses a form
by shape (a description list, a number list with its range, a table of records,
a verbatim block) and caps the amount shown, so that a page stays readable
however much a check records; ``results.json`` keeps everything.
"""
from __future__ import annotations

import json
import math
from typing import Any

from .escape import format_number, latex_escape, verbatim

__all__ = ["render_evidence", "compact", "format_value"]

# Evidence rendering limits, to keep a page readable however much a check records.
_MAX_DEPTH = 4          # LaTeX allows 6 nested lists; keep room for the surrounding ones
_HEAD_NUMBERS = 6       # numbers shown of a long numeric list
_INLINE_NUMBERS = 8     # a numeric list this short is shown whole
_MAX_ITEMS = 20         # items shown of a long list of non-numbers
_MAX_STRING = 1500      # characters shown of a long string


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


def compact(value: Any, limit: int = 300) -> str:
    """Deeply nested evidence as one escaped JSON line (beyond the LaTeX list depth), floats to 6 digits.

    Parameters
    ----------
    value : Any
        Parsed JSON.
    limit : int, optional
        Characters of JSON shown; a longer text is cut and ends in `` ...``.

    Returns
    -------
    str
        The JSON text, escaped and breakable, in a small typewriter font.
        Floats show 6 significant digits (the JSON file keeps every digit).
    """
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
            return compact(value)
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
            return compact(value)
        shown = value[:_MAX_ITEMS]
        items = [rf"\item {render_evidence(v, depth + 1)}" for v in shown]
        if len(value) > len(shown):
            items.append(rf"\item \ldots{{}} \emph{{and {len(value) - len(shown)} more ({len(value)} in all)}}")
        return "\\begin{itemize}\n" + "\n".join(items) + "\n\\end{itemize}"
    if isinstance(value, str) and "\n" in value.strip("\n"):
        # \mbox{} puts an item's label on a line of its own, above the block.
        return "\\mbox{}\n" + verbatim(value) + "\n"
    return _scalar(value)


def format_value(v: Any) -> str:
    """A parameter or setting value: numbers formatted, pairs as tuples, the rest escaped.

    Parameters
    ----------
    v : Any
        A JSON value from the parameters, the run settings or the environment.

    Returns
    -------
    str
        A numeric list as a tuple ``(a, b)``; other lists and dicts as one line
        of JSON (:func:`compact`); numbers via
        :func:`~verify.report.escape.format_number`; strings escaped (breakable).
    """
    if isinstance(v, list) and all(_is_number(x) for x in v):
        return "(" + ", ".join(format_number(x) for x in v) + ")"
    if isinstance(v, (dict, list)):
        return compact(v)
    return format_number(v) if not isinstance(v, str) else latex_escape(v, breakable=True)

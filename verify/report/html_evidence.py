"""Any JSON evidence value as HTML for the site (issue 30): nested tables that open and close, nothing cut.

The HTML counterpart of :mod:`verify.report.evidence` (which fits evidence to a third of a PDF page). Here every
value is shown whole: a mapping is a two-column table whose nested values sit in ``<details>``; a short list of
scalars is a line, a list of records with the same keys is a table; a long list (more than :data:`LONG_LIST`
items) is summarized (its length, the range of its numbers, its first items) and its whole JSON fragment is one
click away. Each table carries its path in ``results.json`` so that a reader can find the value there.
"""
from __future__ import annotations

import html
import json
import math
from typing import Any

from verify.report.evidence import json_path

__all__ = ["LONG_LIST", "render_evidence_html", "json_fragment"]

#: lists longer than this are summarized (their whole JSON one click away) instead of tabulated item by item
LONG_LIST = 40
#: how many first items a summary shows
_HEAD = 5
#: a mapping or list nested deeper than this opens closed (the reader opens what they need)
_OPEN_DEPTH = 1


def _esc(text: Any) -> str:
    return html.escape(str(text), quote=True)


def _is_scalar(v: Any) -> bool:
    return v is None or isinstance(v, (str, int, float, bool))


def _scalar(v: Any) -> str:
    """A scalar in full: numbers as JSON writes them (repr, never rounded), strings whole."""
    if v is None:
        return '<span class="null">null</span>'
    if isinstance(v, bool):
        return f'<span class="bool">{str(v).lower()}</span>'
    if isinstance(v, (int, float)):
        return f'<span class="num">{_esc(json.dumps(v))}</span>'
    text = str(v)
    if "\n" in text:
        return f'<pre class="text">{_esc(text)}</pre>'
    return f'<span class="str">{_esc(text)}</span>'


def json_fragment(value: Any, path: str, label: str = "the whole fragment as JSON") -> str:
    """A closed ``<details>`` with ``value`` as indented JSON, whole.

    Parameters
    ----------
    value : Any
        A JSON value.
    path : str
        Its path in ``results.json`` (shown in the summary).
    label : str, optional
        The summary's words.

    Returns
    -------
    str
        ``<details class="json">`` holding a ``<pre>`` of ``json.dumps(value, indent=1)``.
    """
    text = json.dumps(value, indent=1, ensure_ascii=False, default=str)
    return (f'<details class="json"><summary>{_esc(label)} <code>{_esc(path)}</code> '
            f'({len(text)} characters)</summary><pre>{_esc(text)}</pre></details>')


def _numbers(values: list[Any]) -> list[float]:
    return [v for v in values if isinstance(v, (int, float)) and not isinstance(v, bool)]


def _list_summary(value: list[Any], path: str) -> str:
    """A long list: its length and kinds, its numbers' range, its first items, and the whole list as JSON."""
    nums = _numbers(value)
    kinds = sorted({type(v).__name__ for v in value})
    parts = [f"list of {len(value)} items ({', '.join(kinds)})"]
    finite = [v for v in nums if math.isfinite(v)]
    if finite:
        parts.append(f"numbers from {json.dumps(min(finite))} to {json.dumps(max(finite))}")
    head = ", ".join(json.dumps(v, ensure_ascii=False, default=str) for v in value[:_HEAD])
    return (f'<div class="summary">{_esc("; ".join(parts))}; the first {min(_HEAD, len(value))}: '
            f'<code>{_esc(head)}</code></div>' + json_fragment(value, path))


def _records(rows: list[dict[str, Any]], path: str, depth: int) -> str:
    """A list of mappings as a table: one row per item, one column per key (in first-seen order)."""
    keys: list[str] = list(dict.fromkeys(k for r in rows for k in r))
    head = "".join(f"<th>{_esc(k)}</th>" for k in keys)
    body = []
    for i, r in enumerate(rows):
        cells = "".join(f"<td>{_value(r[k], json_path(json_path(path, i), k), depth + 1) if k in r else ''}</td>"
                        for k in keys)
        body.append(f"<tr><th>{i}</th>{cells}</tr>")
    return (f'<table class="ev records" data-path="{_esc(path)}"><thead><tr><th>#</th>{head}</tr></thead>'
            f'<tbody>{"".join(body)}</tbody></table>')


def _value(v: Any, path: str, depth: int) -> str:
    """Any value: scalars inline, containers as tables (inside ``<details>`` below the top level)."""
    if _is_scalar(v):
        return _scalar(v)
    if isinstance(v, dict):
        if not v:
            return '<span class="empty">{} (empty)</span>'
        rows = "".join(f'<tr><th>{_esc(k)}</th><td>{_value(x, json_path(path, k), depth + 1)}</td></tr>'
                       for k, x in v.items())
        inner = f'<table class="ev" data-path="{_esc(path)}"><tbody>{rows}</tbody></table>'
        return inner if depth == 0 else _fold(f"{len(v)} keys", inner, depth)
    if isinstance(v, (list, tuple)):
        v = list(v)
        if not v:
            return '<span class="empty">[] (empty)</span>'
        if len(v) > LONG_LIST:
            return _list_summary(v, path)
        if all(_is_scalar(x) and not (isinstance(x, str) and "\n" in x) for x in v):
            return '<span class="list">[' + ", ".join(_scalar(x) for x in v) + "]</span>"
        if all(isinstance(x, dict) for x in v):
            return _fold(f"{len(v)} records", _records(v, path, depth), depth)
        rows = "".join(f"<tr><th>{i}</th><td>{_value(x, json_path(path, i), depth + 1)}</td></tr>"
                       for i, x in enumerate(v))
        return _fold(f"list of {len(v)}", f'<table class="ev" data-path="{_esc(path)}"><tbody>{rows}</tbody></table>',
                     depth)
    return _scalar(str(v))


def _fold(what: str, inner: str, depth: int) -> str:
    """``inner`` in a ``<details>``: open near the top, closed deeper down."""
    return f'<details{" open" if depth <= _OPEN_DEPTH else ""}><summary>{_esc(what)}</summary>{inner}</details>'


def render_evidence_html(value: Any, path: str = "evidence") -> str:
    """Render a claim's evidence (any JSON value) as HTML, whole.

    Parameters
    ----------
    value : Any
        The evidence (usually a mapping of names to JSON values).
    path : str, optional
        Its path in ``results.json`` (``claims.<id>.evidence``), carried by every table.

    Returns
    -------
    str
        A ``<div class="evidence">``: the nested tables (no value cut, long lists summarized with their JSON one
        click away) and, at the end, the whole value as JSON (:func:`json_fragment`).
    """
    return (f'<div class="evidence">{_value(value, path, 0)}'
            f'{json_fragment(value, path, "the whole evidence as JSON")}</div>')

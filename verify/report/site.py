"""The audit as a static web site (issue 30): ``results.json`` -> ``reports/site/``.

:func:`build_site` writes an index (the findings' triage, the status counts, a filter box over the claims), one
page per claim and per finding, the dependency graph as an SVG whose nodes link to the claims' pages, the atlas
maps and a gallery of the figures. The site works offline, from ``file://`` and from any static server: every
asset is a file of the site (figures are copied in, as SVG where poppler's ``pdftocairo`` converts their PDFs,
else as their PNGs), the mathematics is MathML (``latex2mathml``; plain text
where a formula does not convert) and nothing is fetched from the network.

What is shown comes from the PDF report's own builders: the claims, statuses, proof scopes, triage and
certificates from :func:`verify.report.context.template_context` and :mod:`verify.report.findings`, the graph's
layout from :func:`verify.report.graph.layout_graph`, the atlas from :func:`verify.report.atlas.atlas_context`;
the evidence is rendered whole by :mod:`verify.report.html_evidence`.
"""
from __future__ import annotations

import html
import inspect
import json
import os
import re
import shutil
import subprocess
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable, Mapping

from verify.core.results import ClaimResult, Results, load_results
from verify.report.atlas import ATLAS_FILES, atlas_context, latest_atlas, load_atlas
from verify.report.context import template_context
from verify.report.graph import layout_graph
from verify.report.html_evidence import json_fragment, render_evidence_html
from verify.report.records import STATUSES, UNKNOWN, status_key

__all__ = ["SiteResult", "build_site", "claim_page", "finding_page", "SITE_DIR", "math_html"]

#: the site's directory beside ``results.json`` (``reports/site``)
SITE_DIR = "site"
#: the repository root, for the links to the checks' source files
_REPO = Path(__file__).resolve().parents[2]
#: pixels per centimetre of the graph layout (:mod:`verify.report.graph` works in cm; its 0.13 cm per character is
#: about 7 px of the 12 px font)
_PX = 55.0
#: the graph's box height and font size in px
_BOX_H, _FONT = 22.0, 12.0


@dataclass(frozen=True)
class SiteResult:
    """The outcome of a site build.

    Attributes
    ----------
    ok : bool
        Whether the site was written.
    message : str
        What happened, for a person.
    pages : int
        How many HTML pages were written.
    out_dir : Path
        The site's directory.
    """

    ok: bool
    message: str
    pages: int
    out_dir: Path


def _slug(text: str) -> str:
    """A file-name-safe form of an id (ids are ``[a-z0-9-]``; anything else becomes ``_``)."""
    return re.sub(r"[^A-Za-z0-9._-]", "_", str(text)) or "_"


def claim_page(claim_id: str) -> str:
    """The path of a claim's page inside the site, ``claims/<id>.html`` (the PDF names it).

    Parameters
    ----------
    claim_id : str
        A claim id.

    Returns
    -------
    str
        The page's path relative to the site's directory.
    """
    return f"claims/{_slug(claim_id)}.html"


def finding_page(finding_id: str) -> str:
    """The path of a finding's page inside the site, ``findings/<id>.html``.

    Parameters
    ----------
    finding_id : str
        A finding id (``results.json`` ``findings[].id``).

    Returns
    -------
    str
        The page's path relative to the site's directory.
    """
    return f"findings/{_slug(finding_id)}.html"


def _e(text: Any) -> str:
    return html.escape("" if text is None else str(text), quote=True)


# ---------------------------------------------------------------------------------------------------- mathematics

def math_html(latex: str, display: bool = False) -> str:
    """A LaTeX formula as MathML (``latex2mathml``), or as plain text in ``<code>`` when it does not convert.

    Parameters
    ----------
    latex : str
        The formula (math-mode content, as ``sympy.latex`` writes it).
    display : bool, optional
        A display (block) formula.

    Returns
    -------
    str
        ``<math ...>...</math>``, or ``<code class="tex">`` with the source.
    """
    try:
        # imported here: latex2mathml is needed by the site only, not by the PDF or the runner
        from latex2mathml.converter import convert
        out = convert(latex, display="block" if display else "inline")
        if _is_mathml(out):
            return out
    except Exception:   # noqa: BLE001  (any formula the converter cannot read is shown as its source)
        pass
    return f'<code class="tex">{_e(latex)}</code>'


#: the MathML Core elements a converted formula may hold; anything else (the converter copies \text{} verbatim, so a
#: result's text could smuggle markup in) makes the formula shown as its escaped source
_MATHML_TAGS = frozenset(
    "math semantics annotation mrow mi mn mo ms mtext mspace mfrac msqrt mroot mstyle merror mpadded mphantom "
    "msub msup msubsup munder mover munderover mmultiscripts mprescripts none mtable mtr mtd".split())


def _is_mathml(markup: str) -> bool:
    """True if ``markup`` parses as XML made of MathML elements only (no other element can be injected)."""
    import xml.etree.ElementTree as ET  # imported here: only the site converts formulas
    try:
        root = ET.fromstring(markup)
    except ET.ParseError:
        return False
    return all(el.tag.rsplit("}", 1)[-1] in _MATHML_TAGS for el in root.iter())


def _prose(text: str) -> str:
    """Free text with its ``$...$`` spans as MathML, the rest escaped."""
    out, last = [], 0
    for m in re.finditer(r"\$([^$]+)\$", text or ""):
        out += [_e(text[last:m.start()]), math_html(m.group(1))]
        last = m.end()
    out.append(_e((text or "")[last:]))
    return "".join(out)


def _latex_words(text: str) -> str:
    """LaTeX text (the atlas's ranges) as the plain text :func:`_prose` takes: commands and braces dropped outside
    ``$...$``, the math kept for MathML."""
    parts = re.split(r"(\$[^$]+\$)", text or "")
    return "".join(p if p.startswith("$") else re.sub(r"\\[a-zA-Z]+\s*|[{}]", "", p) for p in parts)


# ---------------------------------------------------------------------------------------------------- page frame

def _css() -> str:
    """The stylesheet: the statuses' colours from :class:`verify.core.Status`, layouts that never overflow."""
    rules = [f".st-{s.value}{{background:#{s.colour};color:{s.text_colour}}}" for s in STATUSES]
    rules.append(f".st-{UNKNOWN}{{background:#888;color:white}}")
    return "\n".join([
        "*{box-sizing:border-box}",
        "body{font-family:system-ui,sans-serif;margin:0 auto;max-width:72rem;padding:0 1rem 3rem;line-height:1.45;"
        "overflow-wrap:anywhere}",
        "nav{padding:.6rem 0;border-bottom:1px solid #ccc;margin-bottom:1rem}nav a{margin-right:1rem}",
        "table{border-collapse:collapse;display:block;overflow-x:auto;max-width:100%;margin:.4rem 0}",
        "th,td{border:1px solid #ddd;padding:.2rem .45rem;vertical-align:top;text-align:left}",
        "thead th{background:#f3f3f3}th{overflow-wrap:normal}td:first-child>a>code{white-space:nowrap}",
        "pre{white-space:pre-wrap;overflow-wrap:anywhere;background:#f7f7f7;padding:.4rem;max-width:100%}",
        "code{overflow-wrap:anywhere}",
        "math[display=block]{display:block;overflow-x:auto;max-width:100%}",
        "img{max-width:100%;height:auto}figure img{width:48rem}figure{margin:1rem 0}figcaption{font-size:.92em;color:#333}",
        ".badge{display:inline-block;padding:0 .45rem;border-radius:.3rem;font-size:.9em;white-space:nowrap}",
        ".deviates{color:#b00;font-weight:bold}",
        ".scroll{overflow-x:auto;max-width:100%;border:1px solid #eee}",
        "details{margin:.15rem 0}summary{cursor:pointer;color:#245}",
        "details.json>pre{max-height:40rem;overflow:auto}",
        "dl.kv{display:grid;grid-template-columns:minmax(6rem,12rem) 1fr;gap:.2rem .8rem}dl.kv dt{font-weight:bold}",
        "dl.kv dd{margin:0}",
        "@media (max-width:40rem){dl.kv{grid-template-columns:1fr}}",
        "#filter{width:100%;max-width:30rem;padding:.3rem;font-size:1rem}",
        "svg a:hover rect{stroke:#000;stroke-width:2}",
        *rules,
    ]) + "\n"


#: the filter box: the claims' rows whose text holds every word typed (id, title, status, section)
_JS = """\
(function () {
  var box = document.getElementById('filter');
  if (!box) { return; }
  var rows = document.querySelectorAll('#claims tbody tr');
  var count = document.getElementById('shown');
  function apply() {
    var words = box.value.toLowerCase().split(/\\s+/).filter(Boolean);
    var n = 0;
    rows.forEach(function (row) {
      var text = row.getAttribute('data-search');
      var hit = words.every(function (w) { return text.indexOf(w) >= 0; });
      row.hidden = !hit;
      if (hit) { n += 1; }
    });
    count.textContent = n;
  }
  box.addEventListener('input', apply);
  apply();
})();
"""


def _page(title: str, body: str, depth: int) -> str:
    """A whole HTML page; ``depth`` is how many folders below the site's root it is (for relative links)."""
    up = "../" * depth
    return (
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
        '<meta name="viewport" content="width=device-width, initial-scale=1">'
        # an empty icon: a browser would otherwise ask the server for /favicon.ico
        '<link rel="icon" href="data:,">'
        f"<title>{_e(title)}</title><link rel=\"stylesheet\" href=\"{up}assets/site.css\"></head><body>"
        f'<nav><a href="{up}index.html">Index</a><a href="{up}graph.html">Dependency graph</a>'
        f'<a href="{up}atlas.html">Atlas</a><a href="{up}figures.html">Figures</a></nav>'
        f"<main>{body}</main><script src=\"{up}assets/site.js\"></script></body></html>\n")


def _seconds(s: float | None) -> str:
    return "--" if s is None else f"{float(s):.2f}"


def _badge(status: str) -> str:
    return f'<span class="badge st-{status_key(status)}">{_e(status or UNKNOWN)}</span>'


def _claim_link(cid: str, known: set[str], up: str) -> str:
    if cid in known:
        return f'<a href="{up}{claim_page(cid)}"><code>{_e(cid)}</code></a>'
    return f"<code>{_e(cid)}</code>"


def _links(ids: Iterable[str], known: set[str], up: str) -> str:
    ids = list(ids)
    return ", ".join(_claim_link(c, known, up) for c in ids) if ids else "none"


def _table(header: list[str], rows: list[list[str]], cls: str = "") -> str:
    head = "".join(f"<th>{h}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>" for r in rows)
    return f'<table class="{cls}"><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>'


# ---------------------------------------------------------------------------------------------------- figures

#: seconds for one PDF -> SVG conversion (a figure takes a fraction of a second; past this the PNG is shown)
_SVG_TIMEOUT = 20.0


def _pdf_to_svg(pdf: Path, svg: Path) -> bool:
    """Convert a figure's PDF to SVG with poppler's ``pdftocairo`` (vector, so it survives zooming; rasterized
    meshes stay embedded images); False when the tool is missing or fails."""
    tool = shutil.which("pdftocairo")
    if tool is None:
        return False
    try:
        proc = subprocess.run([tool, "-svg", str(pdf), str(svg)], capture_output=True, timeout=_SVG_TIMEOUT,
                              stdin=subprocess.DEVNULL)
    except (OSError, subprocess.TimeoutExpired):
        return False
    if proc.returncode != 0 or not svg.is_file():
        svg.unlink(missing_ok=True)
        return False
    return True


def _copy_figure(name: str, figure_dir: Path, out_dir: Path, copied: dict[str, str]) -> str | None:
    """Put a figure into the site and return its site path, or None: an SVG beside it, else its PDF converted to
    SVG (:func:`_pdf_to_svg`), else its PNG (or JPEG) copied."""
    if name in copied:
        return copied[name]
    base = figure_dir / name
    stem = base.with_suffix("") if base.suffix.lower() in (".pdf", ".png", ".svg", ".jpg", ".jpeg") else base
    pdf, svg = stem.with_suffix(".pdf"), stem.with_suffix(".svg")
    if not svg.is_file() and pdf.is_file():
        rel = f"figures/{_slug(svg.name)}"
        if _pdf_to_svg(pdf, out_dir / rel):
            copied[name] = rel
            return rel
    for ext in (".svg", ".png", ".jpg", ".jpeg"):
        src = stem.with_suffix(ext)
        if src.is_file():
            rel = f"figures/{_slug(src.name)}"
            shutil.copy2(src, out_dir / rel)
            copied[name] = rel
            return rel
    return None


def _figure_html(name: str, caption: str, figure_dir: Path, out_dir: Path, copied: dict[str, str], up: str) -> str:
    rel = _copy_figure(name, figure_dir, out_dir, copied)
    cap = _prose(caption) if caption else "<em>No caption recorded.</em>"
    if rel is None:
        return f'<p class="missing">Figure <code>{_e(name)}</code> is missing from the figure directory.</p>'
    return (f'<figure><a href="{up}{rel}"><img src="{up}{rel}" alt="{_e(caption or name)}" loading="lazy"></a>'
            f"<figcaption>{cap} <small>(file <code>{_e(name)}</code>)</small></figcaption></figure>")


# ---------------------------------------------------------------------------------------------------- graph

def graph_svg(claims: Mapping[str, ClaimResult], up: str = "") -> str:
    """The dependency and consequence graph as an SVG: each claim a box coloured by its status, linked to its page.

    Parameters
    ----------
    claims : Mapping[str, ClaimResult]
        ``results.claims``.
    up : str, optional
        The prefix from the page that shows the SVG to the site's root.

    Returns
    -------
    str
        An ``<svg>`` element laid out by :func:`verify.report.graph.layout_graph` (layers from the top, arrows from
        a dependency to its dependent, dotted from a claim to its corrected statement, red from a refuted claim;
        a claim that deviates from its expectation has a red dashed border).
    """
    layout = layout_graph(claims)
    if not layout.x:
        return "<p>No claims.</p>"
    width = {c: (len(c) * 0.62 * _FONT + 12) for c in layout.x}
    xs = {c: layout.x[c] * _PX for c in layout.x}
    ys = {c: -layout.y(c) * _PX * 1.25 for c in layout.x}
    x0 = min(xs[c] - width[c] / 2 for c in xs) - 10
    x1 = max(xs[c] + width[c] / 2 for c in xs) + 10
    y1 = max(ys.values()) + _BOX_H + 10
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" class="graph" width="{x1 - x0:.0f}" height="{y1 + 10:.0f}" '
           f'viewBox="{x0:.1f} -{_BOX_H:.0f} {x1 - x0:.1f} {y1 + 10:.1f}" font-family="sans-serif" '
           f'font-size="{_FONT:.0f}" role="img" aria-label="claim dependency graph">',
           '<defs><marker id="arrow" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="7" markerHeight="7" '
           'orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" fill="#555"/></marker></defs>']
    for u, v in layout.edges:
        pts = [(xs[u], ys[u] + _BOX_H / 2)]
        pts += [(px * _PX, -py * _PX * 1.25) for px, py in layout.routes[(u, v)]]
        pts.append((xs[v], ys[v] - _BOX_H / 2))
        colour = "#b22" if str(claims[u].status) == "refuted" else "#777"
        dash = ' stroke-dasharray="2,3"' if claims[v].corrects == u else ""
        d = " ".join(f"{x:.1f},{y:.1f}" for x, y in pts)
        out.append(f'<polyline points="{d}" fill="none" stroke="{colour}" stroke-width="1.2"{dash} '
                   'marker-end="url(#arrow)"/>')
    for cid in layout.x:
        rec = claims[cid]
        st = _FILL.get(status_key(str(rec.status)), _FILL[UNKNOWN])
        border = ' stroke="#c00" stroke-width="2.5" stroke-dasharray="4,2"' if rec.deviates() else ' stroke="#333"'
        w = width[cid]
        out.append(f'<a href="{up}{claim_page(cid)}" class="node" data-claim="{_e(cid)}">'
                   f'<title>{_e(cid)}: {_e(rec.title)} ({_e(rec.status)})</title>'
                   f'<rect x="{xs[cid] - w / 2:.1f}" y="{ys[cid] - _BOX_H / 2:.1f}" width="{w:.1f}" '
                   f'height="{_BOX_H:.0f}" rx="4" fill="#{st[0]}"{border}/>'
                   f'<text x="{xs[cid]:.1f}" y="{ys[cid] + _FONT / 3:.1f}" text-anchor="middle" fill="{st[1]}">'
                   f"{_e(cid)}</text></a>")
    out.append("</svg>")
    return "\n".join(out)


#: each status key's fill (hex) and text colour, from :class:`verify.core.Status`
_FILL: dict[str, tuple[str, str]] = {s.value: (s.colour, s.text_colour) for s in STATUSES}
_FILL[UNKNOWN] = ("888888", "white")


# ---------------------------------------------------------------------------------------------------- source links

def _source_link(cid: str, out_dir: Path, page_dir: Path) -> str:
    """A relative link to the file and line of the claim's registered check, or "" when there is none."""
    try:
        # imported here: the registry's claims are loaded only when a site asks for their sources
        from verify.core.registry import REGISTRY, load_claims
        load_claims()
        fn = REGISTRY[cid].check
        if fn is None:
            return ""
        fn = inspect.unwrap(fn)
        src = Path(inspect.getsourcefile(fn) or "")
        line = inspect.getsourcelines(fn)[1]
    except Exception:   # noqa: BLE001  (an unknown id or a check without source: no link)
        return ""
    try:
        shown = src.resolve().relative_to(_REPO).as_posix()
    except ValueError:
        shown = src.name
    rel = Path(os.path.relpath(src.resolve(), page_dir.resolve())).as_posix()
    return f'<a class="src" href="{_e(rel)}#L{line}"><code>{_e(shown)}</code>, line {line}</a>'


# ---------------------------------------------------------------------------------------------------- pages

def _claim_body(c: dict[str, Any], rec: ClaimResult, ctx: dict[str, Any], fdx: dict[str, Any], *,
                figure_dir: Path, out_dir: Path, copied: dict[str, str], atlas: dict | None) -> str:
    """The page of one claim (``c`` from :func:`template_context`, ``rec`` its typed record)."""
    up, known = "../", ctx["known"]
    cid = c["id"]
    parts = [f'<h1><code>{_e(cid)}</code>: {_e(c["title"])}</h1>',
             f'<p>{_badge(c["status"])} expected {_badge(c["expected"])}'
             + (' <span class="deviates">DEVIATION</span>' if c["deviates"] else "")
             + (" (hypotheses fail for these parameters: not a deviation)" if c["hypothesis_failed"] else "")
             + f' <small>time {_seconds(c["seconds"])} s'
             + (" (from the cache)" if c["cached"] else "") + "</small></p>"]
    kv = [("Section", _e(c["section"])), ("Location", _prose(c["location"])),
          ("Statement", f"<em>{_prose(c['statement'])}</em>")]
    if c["where"]:
        kv.append(("Proven", _e(c["where"])))
    for sc in c["scope"]:
        kv.append(("Scope", f'{_prose(sc["text"])} (finding <a href="{up}{finding_page(sc["finding"])}">'
                            f'<code>{_e(sc["finding"])}</code></a>)' if sc["finding"] in fdx["all"]
                   else f'{_prose(sc["text"])} (finding <code>{_e(sc["finding"])}</code>)'))
    if c["expected_reason"]:
        kv.append(("Why expected", _prose(c["expected_reason"])))
    kv.append(("Depends on", _links(c["depends"], known, up)))
    kv.append(("Used by", _links(c["used_by"], known, up)))
    mine = [f for f in fdx["all"].values() if cid in (f.get("claims") or []) or cid in fdx["affected"].get(f["id"], ())]
    kv.append(("Finding", ", ".join(f'<a href="{up}{finding_page(f["id"])}"><code>{_e(f["id"])}</code></a>'
                                    for f in mine) or "none"))
    rests = [r for r in ctx["findings"]["consequences"] if r["id"] == cid]
    if rests:
        kv.append(("Rests on refuted", _links(rests[0]["rests_on"], known, up)))
    src = _source_link(cid, out_dir, out_dir / "claims")
    kv.append(("Check", src or "no registered check found"))
    parts.append('<dl class="kv">' + "".join(f"<dt>{k}</dt><dd>{v}</dd>" for k, v in kv) + "</dl>")

    parts.append("<h2 id=\"methods\">Methods</h2>")
    if c["methods"]:
        parts.append(_table(["method", "status", "what it did and found"],
                            [[f"<code>{_e(m['name'])}</code>"
                              + (" <small>(pending: not implemented)</small>" if m["name"] in c["pending"] else ""),
                              _badge(m["status"]), _prose(m["detail"])] for m in c["methods"]], "methods"))
    reported = {m["name"] for m in c["methods"]}
    rest = [m for m in c["planned_methods"] if m not in reported]
    if rest:
        parts.append("<p>Declared but not reported by this run: " + ", ".join(f"<code>{_e(m)}</code>" for m in rest)
                     + "</p>")
    if not c["methods"] and not rest:
        parts.append("<p>No methods.</p>")
    if c["skip_reason"]:
        parts.append(f"<h2 id=\"skipped\">Skipped</h2><p>{_prose(c['skip_reason'])}</p>")
    if c["error"]:
        parts.append(f"<h2 id=\"error\">Error</h2><p>{_e(c['error'])}</p>"
                     + (f"<pre>{_e(c['traceback'])}</pre>" if c["traceback"] else ""))

    parts.append('<h2 id="certificates">Certificates and witnesses</h2>')
    if rec.certificates:
        rows = []
        for k, cert in enumerate(rec.certificates):
            nc = cert.negative_control
            rows.append([str(k), f"<code>{_e(cert.method)}</code>", _e(cert.kind), _e(cert.verdict),
                         _e(cert.statement), _e(cert.domain_text), str(cert.boxes), f"{float(cert.seconds):.3g}",
                         _e(json.dumps(dict(cert.witness), ensure_ascii=False)) if cert.witness else "",
                         f"{nc.count} ({'passed' if nc.passed else 'FAILED'})" if nc.count else ""])
        parts.append(_table(["#", "method", "kind", "verdict", "statement", "domain", "boxes", "s", "witness",
                             "negative controls"], rows, "certs"))
        parts.append(json_fragment(rec.evidence.get("certificates"), f"claims.{cid}.evidence.certificates",
                                   "the certificate records as JSON"))
    else:
        parts.append("<p>None recorded.</p>")
    witnesses = [w for w in fdx["certificates"]["witnesses"] if w["id"] == cid]
    for w in witnesses:
        parts.append(f"<p>Witness of <code>{_e(w['method'])}</code> (exact fields):</p>"
                     + _table(["field", "value"], [[_e(k), f"<code>{_e(v)}</code>"] for k, v in w["witness"].items()]
                              + [[_e(k), f"<code>{_e(v)}</code>"] for k, v in w["figures"].items()]))

    parts.append('<h2 id="controls">Negative controls and power</h2>')
    nc = rec.controls
    parts.append(f"<p>{nc.count} negative controls" + (f" ({_e(', '.join(nc.kinds))})" if nc.kinds else "")
                 + (f", {'all passed' if nc.passed else 'NOT all passed'}" if nc.count else "")
                 + (f"; smallest certified margin {nc.margin!r}" if nc.margin is not None else "") + ".</p>")
    if rec.power:
        parts.append(_table(["method", "smallest displacement detected, per object", "ladder"],
                            [[f"<code>{_e(p.method)}</code>",
                              "; ".join(f"{_e(k)}: {'not detected' if v is None else repr(v)}"
                                        for k, v in p.displacements.items()),
                              _e(json.dumps(dict(p.ladder)))] for p in rec.power]))
    else:
        parts.append("<p>No power figures recorded.</p>")

    if c["derivation"]:
        parts.append('<h2 id="derivation">Derivation</h2>')
        for d in rec.derivation:
            parts.append(f"<div class=\"step\"><p>{math_html(d.get('label', '')) if d.get('label') else ''}</p>"
                         f"{math_html(d.get('latex', ''), display=True)}</div>")
    if c["errata"]:
        parts.append('<h2 id="errata">Errata</h2>')
        parts.append(_table(["#", "kind", "location", "printed", "derived", "detail"],
                            [[_e(e["number"]), _e(e["kind"]), _prose(e["location"]),
                              math_html(e["printed_latex"]) if e["printed_latex"] else _e(e["printed"]),
                              math_html(e["derived_latex"]) if e["derived_latex"] else _e(e["derived"]),
                              _prose(e["detail"])] for e in c["errata"]]))
    figs = list(rec.figures)
    atlas_fig = next((a for a in (atlas or {}).get("claims", []) if a["id"] == cid), None)
    if figs or atlas_fig:
        parts.append('<h2 id="figures">Figures</h2>')
        for f in figs:
            name = str(f.get("file") or "") if isinstance(f, Mapping) else str(f)
            cap = str(f.get("caption") or "") if isinstance(f, Mapping) else ""
            parts.append(_figure_html(name, cap, figure_dir, out_dir, copied, up))
        if atlas_fig and atlas_fig.get("figure"):
            cap = f"{cid} over the atlas grid: {_latex_words(atlas_fig['text'])}"
            parts.append(_figure_html(atlas_fig["figure"]["name"], cap, figure_dir, out_dir, copied, up))
    parts.append('<h2 id="evidence">Evidence</h2>')
    if rec.free_evidence:
        parts.append(render_evidence_html(rec.free_evidence, f"claims.{cid}.evidence"))
    else:
        parts.append("<p>No evidence recorded.</p>")
    return "\n".join(parts)


_FINDING_FIELDS = ("cause", "severity_text", "provenance", "citation", "location", "change", "evidence", "measured",
                   "evidence_shown")


def _finding_body(f: Mapping[str, Any], ctx: dict[str, Any]) -> str:
    """The page of one finding (``results.json`` ``findings[]``)."""
    up, known = "../", ctx["known"]
    parts = [f"<h1>Finding <code>{_e(f.get('id'))}</code></h1>",
             f"<p>{'active in this run' if f.get('active') else 'not active in this run'}</p>", '<dl class="kv">']
    for k in _FINDING_FIELDS:
        if f.get(k):
            parts.append(f"<dt>{_e(k.replace('_', ' '))}</dt><dd>{_prose(str(f[k]))}</dd>")
    for k in ("claims", "claims_refuted"):
        if f.get(k):
            parts.append(f"<dt>{_e(k.replace('_', ' '))}</dt><dd>{_links(f[k], known, up)}</dd>")
    for k in ("errata", "errata_shown", "uses", "proof", "premise_of"):
        if f.get(k):
            parts.append(f"<dt>{_e(k.replace('_', ' '))}</dt><dd><ul>"
                         + "".join(f"<li>{_prose(str(x))}</li>" for x in f[k]) + "</ul></dd>")
    if f.get("statuses"):
        parts.append("<dt>statuses</dt><dd>" + ", ".join(f"{_claim_link(c, known, up)} {_badge(str(s))}"
                                                          for c, s in f["statuses"].items()) + "</dd>")
    parts.append("</dl><h2 id=\"record\">The record</h2>")
    parts.append(render_evidence_html(dict(f), f"findings[id={f.get('id')}]"))
    return "\n".join(parts)


def _index_body(ctx: dict[str, Any], claims: Mapping[str, ClaimResult], fdx: dict[str, Any]) -> str:
    """The index: headline, status counts, the findings' triage, the filterable claim list."""
    v, known = ctx["verdict"], ctx["known"]
    parts = [f"<h1>{_e(ctx['paper'])}</h1>", f"<p><strong>{_e(ctx['findings']['headline'])}</strong></p>",
             f"<p>{_e(v['headline'])}; {_e(v['details'])}.</p>",
             f"<p>Run {_e(ctx['date'])}" + (f", commit <code>{_e(ctx['commit'])}</code>" if ctx["commit"] else "")
             + "</p>", '<h2 id="counts">Status counts</h2>',
             _table(["status", "claims", "meaning"],
                    [[_badge(s), str(n), _e(next((st.meaning for st in STATUSES if st.value == s), ""))]
                     for s, n in v["counts"]] + [["total", str(v["total"]), ""]]),
             '<h2 id="triage">Findings</h2>']
    triage = ctx["findings"]["triage"]
    if triage:
        parts.append(_table(["finding", "severity", "source", "cause", "claims affected"],
                            [[f'<a href="{finding_page(t["id"])}"><code>{_e(t["id"])}</code></a>',
                              _e(t["severity_text"]), _e(t["source_short"]), _prose(t["cause"]),
                              _links(t["affected"], known, "")] for t in triage]))
    else:
        parts.append("<p>No active finding.</p>")
    inactive = [f for f in fdx["all"].values() if not f.get("active")]
    if inactive:
        parts.append("<p>Not active in this run: " + ", ".join(
            f'<a href="{finding_page(f["id"])}"><code>{_e(f["id"])}</code></a>' for f in inactive) + ".</p>")
    parts.append('<h2 id="claims-list">Claims</h2><p><label for="filter">Filter (id, title, status, section):</label> '
                 '<input id="filter" type="search" autocomplete="off" placeholder="for example lemma-7 or refuted"> '
                 f'<span id="shown">{len(ctx["claims"])}</span> shown</p>')
    rows = []
    for c in ctx["claims"]:
        search = " ".join([c["id"], c["title"], c["status"], c["section"]]).lower()
        rows.append(f'<tr data-id="{_e(c["id"])}" data-search="{_e(search)}"><td>{_claim_link(c["id"], known, "")}</td>'
                    f'<td>{_e(c["title"])}</td><td>{_badge(c["status"])}'
                    + (' <span class="deviates">deviates</span>' if c["deviates"] else "")
                    + f'</td><td>{_e(c["section"])}</td></tr>')
    parts.append('<table id="claims"><thead><tr><th>id</th><th>title</th><th>status</th><th>section</th></tr></thead>'
                 f'<tbody>{"".join(rows)}</tbody></table>')
    return "\n".join(parts)


def _atlas_body(atlas: dict | None, figure_dir: Path, out_dir: Path, copied: dict[str, str], known: set[str]) -> str:
    if not atlas:
        return "<h1>Atlas</h1><p>No atlas was computed for this run (<code>python -m verify atlas</code>).</p>"
    g = atlas["grid"]
    parts = ["<h1>Atlas</h1>", f"<p>The claims stated for general parameters over rho_v in {_e(g['rho_v'])}, rho_d in "
             f"{_e(g['rho_d'])} ({_e(g['shape'])} cells, depth {_e(atlas.get('depth'))}).</p>"]
    for a in atlas["claims"]:
        text = _latex_words(a["text"])
        parts.append(f'<h2 id="{_e(_slug(a["id"]))}">{_claim_link(a["id"], known, "")}: {_e(a["title"])}</h2>'
                     f"<p>{_prose(text)}</p>")
        if a.get("figure"):
            parts.append(_figure_html(a["figure"]["name"], f"{a['id']} over the atlas grid", figure_dir, out_dir,
                                      copied, ""))
    return "\n".join(parts)


def _figures_body(copied_before: list[tuple[str, str, str]]) -> str:
    rows = [f'<figure><a href="{rel}"><img src="{rel}" alt="{_e(name)}" loading="lazy"></a><figcaption>'
            f'<a href="{claim_page(cid)}"><code>{_e(cid)}</code></a>: <code>{_e(name)}</code></figcaption></figure>'
            for cid, name, rel in copied_before]
    return "<h1>Figures</h1>" + ("".join(rows) or "<p>No figures.</p>")


# ---------------------------------------------------------------------------------------------------- the build

def _write(path: Path, text: str) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")


def write_site(results: Results, figure_dir: Path, out_dir: Path, atlas: dict | None = None) -> int:
    """Write the site for a typed results document; the number of HTML pages.

    The pages are written into a fresh directory beside ``out_dir`` and moved into place when all are written, so
    a failed or interrupted build leaves the earlier site (or nothing), never a half-written one.

    Parameters
    ----------
    results : Results
        The run's document (:func:`verify.core.results.load_results`).
    figure_dir : Path
        The directory the claims' figure paths are relative to.
    out_dir : Path
        The site's directory; an earlier site there is replaced (any other non-empty directory is refused).
    atlas : dict, optional
        The parsed atlas (:func:`verify.report.atlas.load_atlas`).

    Returns
    -------
    int
        How many HTML pages were written.

    Raises
    ------
    FileExistsError
        If ``out_dir`` is a non-empty directory that is not a site.
    """
    out_dir, figure_dir = Path(out_dir), Path(figure_dir)
    if out_dir.exists():
        # only an earlier site (or nothing) is replaced: a mistyped directory is never emptied; the browser tests'
        # screenshots (SCREENS) are the site's own and are kept
        others = [p for p in out_dir.iterdir() if p.name != SCREENS]
        if others and not (out_dir / "assets" / "site.css").is_file():
            raise FileExistsError(f"{out_dir} holds files that are not a site; not replacing it")
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    # a sibling, so that every relative link (figures, sources) is the same from it as from out_dir
    fresh = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.", dir=out_dir.parent))
    old = None
    try:
        pages = _write_pages(results, figure_dir, fresh, atlas)
        if (out_dir / SCREENS).is_dir():
            shutil.move(str(out_dir / SCREENS), str(fresh / SCREENS))
        if out_dir.exists():
            old = out_dir.with_name(f"{fresh.name}.old")
            out_dir.rename(old)
        fresh.rename(out_dir)
    except BaseException:
        if old is not None and not out_dir.exists():
            old.rename(out_dir)                    # the earlier site back in place
            old = None
        if (fresh / SCREENS).is_dir() and out_dir.is_dir() and not (out_dir / SCREENS).exists():
            shutil.move(str(fresh / SCREENS), str(out_dir / SCREENS))
        shutil.rmtree(fresh, ignore_errors=True)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)
    return pages


def _write_pages(results: Results, figure_dir: Path, out_dir: Path, atlas: dict | None) -> int:
    """:func:`write_site`'s pages, written into the empty directory ``out_dir``."""
    for sub in ("assets", "claims", "findings", "figures"):
        (out_dir / sub).mkdir(parents=True, exist_ok=True)
    ctx = template_context(results, figure_dir, out_dir)
    claims = results.claims
    all_findings = {str(f.get("id")): dict(f) for f in results.findings if f.get("id")}
    fdx = {"all": all_findings, "affected": {t["id"]: t["affected"] for t in ctx["findings"]["triage"]},
           "certificates": ctx["findings"]["certificates"]}
    atlas_ctx = atlas_context(atlas, figure_dir, out_dir) if atlas else None
    copied: dict[str, str] = {}
    _write(out_dir / "assets" / "site.css", _css())
    _write(out_dir / "assets" / "site.js", _JS)
    pages = 0
    gallery: list[tuple[str, str, str]] = []
    for c in ctx["claims"]:
        body = _claim_body(c, claims[c["id"]], ctx, fdx, figure_dir=figure_dir, out_dir=out_dir, copied=copied,
                           atlas=atlas_ctx)
        _write(out_dir / claim_page(c["id"]), _page(f"{c['id']}: {c['title']}", body, 1))
        pages += 1
        for f in claims[c["id"]].figures:
            name = str(f.get("file") or "") if isinstance(f, Mapping) else str(f)
            if name in copied:
                gallery.append((c["id"], name, copied[name]))
    for fid, f in all_findings.items():
        _write(out_dir / finding_page(fid), _page(f"Finding {fid}", _finding_body(f, ctx), 1))
        pages += 1
    _write(out_dir / "index.html", _page(ctx["paper"], _index_body(ctx, claims, fdx), 0))
    graph = ("<h1>Dependency and consequence graph</h1><p>Each box is a claim, coloured by its status, and links "
             "to its page; arrows run from a dependency to the claim that uses it (red from a refuted claim, "
             "dotted to a corrected statement); a red dashed border marks a deviation.</p><p>"
             + " ".join(_badge(s.value) for s in STATUSES) + '</p><div class="scroll">' + graph_svg(claims) + "</div>")
    _write(out_dir / "graph.html", _page("Dependency graph", graph, 0))
    _write(out_dir / "atlas.html", _page("Atlas", _atlas_body(atlas_ctx, figure_dir, out_dir, copied,
                                                              ctx["known"]), 0))
    _write(out_dir / "figures.html", _page("Figures", _figures_body(gallery), 0))
    return pages + 4


#: the site's subdirectory of screenshots (written by its browser tests; a rebuild keeps it)
SCREENS = "_screens"


def build_site(results_path: Path, figure_dir: Path, out_dir: Path | None = None,
               atlas_path: Path | None = None) -> SiteResult:
    """Read ``results.json`` and write the static site (the whole stage, as :func:`~verify.report.build.build_report`
    is for the PDF).

    Parameters
    ----------
    results_path : Path
        The ``results.json`` written by the runner.
    figure_dir : Path
        The directory the claims' figure paths are relative to.
    out_dir : Path, optional
        The site's directory (default: :data:`SITE_DIR` beside ``results_path``).
    atlas_path : Path, optional
        The claim atlas (default: the latest of ``atlas.json`` and ``atlas-coarse.json`` beside ``results_path``).

    Returns
    -------
    SiteResult
        ``ok`` False (with the reason) when the results cannot be read or a page cannot be written; never raises,
        so that a site failure cannot lose the run's results.
    """
    results_path = Path(results_path)
    out_dir = Path(out_dir) if out_dir is not None else results_path.with_name(SITE_DIR)
    t0 = time.monotonic()
    try:
        results = load_results(results_path, partial=True)
        atlas = (load_atlas(Path(atlas_path)) if atlas_path else
                 latest_atlas(results_path.with_name(n) for n in ATLAS_FILES))
        pages = write_site(results, Path(figure_dir), out_dir, atlas)
    except Exception as exc:   # noqa: BLE001  (whatever goes wrong, the run's results and PDF stand: say it, as a report failure)
        return SiteResult(False, f"site not built: {type(exc).__name__}: {exc}", 0, out_dir)
    return SiteResult(True, f"wrote {out_dir}/index.html ({pages} pages, {time.monotonic() - t0:.1f} s)", pages,
                      out_dir)

"""Render ``results.json`` to LaTeX with Jinja2.

The template (``reports/templates/proof-check.tex.j2``) uses LaTeX-friendly
delimiters so that it stays readable as LaTeX::

    \\BLOCK{ for c in claims }   block statement
    \\VAR{ c.title | e }         expression (``e`` escapes free text)
    \\#{ ... }                   comment
    %% if x                     line statement
    %# ...                      line comment

Every piece of free text from the JSON goes through
:func:`~verify.report.escape.latex_escape` (the ``e`` and ``eb`` filters); the
derivation strings are ``sympy.latex`` output and are inserted untouched, as
math-mode content. Derivation labels (``dlabel``) and figure captions
(``caption``) keep their ``$...$`` math (:func:`~verify.report.escape.derivation_label`,
:func:`~verify.report.escape.caption_text`); the evidence (``evidence(path)``) is
summarised to about a page by :func:`~verify.report.evidence.render_evidence`,
every shortened value naming its path in ``results.json``. The template's variables come from
:func:`verify.report.context.template_context`.
"""
from __future__ import annotations

import os
from pathlib import Path

import jinja2

from verify.core.results import Results, as_results
from verify.report.context import template_context
from verify.report.atlas import atlas_context
from verify.report.robustness import robustness_context
from verify.report.escape import (caption_text, prose_text, claim_label, derivation_label, format_number, heading, latex_escape, safe_math,
                     verbatim)
from verify.report.evidence import format_value, render_evidence
from verify.report.site import SITE_DIR, claim_page

__all__ = ["TEMPLATE_DIR", "TEMPLATE_NAME", "render_tex"]

#: The template directory (in the repository, beside the reports it renders).
TEMPLATE_DIR = Path(__file__).resolve().parents[2] / "reports" / "templates"
TEMPLATE_NAME = "proof-check.tex.j2"


def derivation_step(step: dict) -> str:
    """One derivation step: its label and its display equation, on one line when the equation is short.

    Parameters
    ----------
    step : dict
        ``{"label", "display"}`` from the template context (``display`` from
        :func:`verify.report.equations.display_math`).

    Returns
    -------
    str
        For a one-line display, one paragraph ``label:  math`` (display-style math, shrunk to the room
        left by the label only if it would not fit); else the label on a line of its own above the display.
    """
    label, display = derivation_label(step.get("label", "")), str(step.get("display", ""))
    if display.startswith("\\[\n") and display.endswith("\n\\]") and "\\fiteq" not in display and label:
        body = display[3:-3]
        return "\\par\\smallskip\\noindent " + label + r":\quad\fiteq[0.8\linewidth]{" + body + "}\\par\\smallskip"
    return (label + ":\n" if label else "") + display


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
        heading=heading,
        num=format_number,
        value=format_value,
        evidence=render_evidence,
        dlabel=derivation_label,
        step=derivation_step,
        caption=caption_text,
        prose=prose_text,
        label=claim_label,
        verbatim=verbatim,
        math=safe_math,
        sitepage=lambda cid: f"{SITE_DIR}/{claim_page(cid)}",
        seconds=lambda s: "--" if s is None else f"{float(s):.2f}",
    )
    return env


def render_tex(results: Results | dict, figure_dir: Path, out_tex: Path, atlas: dict | None = None,
               faults: dict | None = None) -> Path:
    """Render results (the parsed results.json dict) to a .tex file.

    Figures are referenced relative to out_tex's directory.

    Parameters
    ----------
    results : Results or dict
        The typed document (:func:`verify.core.results.load_results`), or the parsed ``results.json`` (schema 1),
        read partially (:func:`verify.core.results.as_results`): missing keys get defaults, so partial documents
        still render; what is there must follow the schema (:class:`~verify.core.RecordError` otherwise).
    figure_dir : Path
        The directory the claims' ``figures`` paths are relative to. A figure
        is included as PDF when ``name.pdf`` exists, else as PNG; a missing
        one, or one whose path holds characters LaTeX cannot take in a file
        name (``% # { } \\ & $ ~ ^``), is replaced by a note.
    out_tex : Path
        Where to write the LaTeX source; its directory is created.
    atlas : dict, optional
        The parsed ``atlas.json`` (:mod:`verify.paper.atlas`): its section and the executive summary's parameter ranges;
        ``None`` says in the report that no atlas was computed.
    faults : dict, optional
        The parsed ``faults.json`` (:mod:`verify.core.faults`) for the section *Checks that can fail*; ``None`` says that
        no fault-injection run was found.

    Returns
    -------
    Path
        ``out_tex``.
    """
    out_tex = Path(out_tex)
    out_tex.parent.mkdir(parents=True, exist_ok=True)
    results = as_results(results)
    ctx = template_context(results, Path(figure_dir), out_tex.parent)
    ctx["atlas"] = atlas_context(atlas, Path(figure_dir), out_tex.parent)
    ctx["robustness"] = robustness_context(results, faults)
    text = _environment().get_template(TEMPLATE_NAME).render(**ctx).lstrip("\n")
    tmp = out_tex.with_name(out_tex.name + ".tmp")
    tmp.write_text(text, encoding="ascii", errors="replace")
    os.replace(tmp, out_tex)  # never leave a half-written .tex behind
    return out_tex

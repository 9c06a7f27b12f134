"""The PDF report: ``results.json`` -> ``reports/proof-check.tex`` -> ``reports/proof-check.pdf``.

Typical use::

    from verify.report import build_report
    result = build_report(Path("reports/results.json"), Path("reports/figures"),
                          Path("reports/proof-check.tex"))
    print(result.message)

The modules, each with one job, depend on each other in one direction only:

- :mod:`~verify.report.escape` -- free text to LaTeX (escaping, labels, numbers);
- :mod:`~verify.report.equations` -- display equations broken to fit the page;
- :mod:`~verify.report.evidence` -- any JSON evidence value to LaTeX;
- :mod:`~verify.report.records` -- a claim record's status mapped to its colour key;
- :mod:`~verify.report.graph` -- the dependency graph laid out as TikZ;
- :mod:`~verify.report.context` -- the template's variables from ``results.json``;
- :mod:`~verify.report.render` -- the Jinja2 template rendered to ``.tex``;
- :mod:`~verify.report.build` -- latexmk, and the whole stage (:func:`build_report`);
- :mod:`~verify.report.tex` -- finding (or installing) pdflatex and latexmk.

The statuses, their meaning and colours come from :class:`verify.core.Status`, the rule
for a deviation from :func:`verify.core.deviates` and the errata kinds from
:data:`verify.core.ERRATUM_KINDS`; nothing here declares them again.
"""
from verify.report.build import BuildResult, build_pdf, build_report
from verify.report.graph import dependency_graph_tikz
from verify.report.render import render_tex
from verify.report.tex import TEX_PACKAGES, ensure_tex, tex_available

__all__ = ["BuildResult", "render_tex", "build_pdf", "build_report", "tex_available", "ensure_tex",
           "TEX_PACKAGES", "dependency_graph_tikz"]

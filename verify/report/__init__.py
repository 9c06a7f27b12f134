"""The PDF report: ``results.json`` -> ``reports/proof-check.tex`` -> ``reports/proof-check.pdf``.

Typical use::

    from verify.report import build_report
    result = build_report(Path("reports/results.json"), Path("reports/figures"),
                          Path("reports/proof-check.tex"))
    print(result.message)
"""
from .latex import BuildResult, build_pdf, build_report, render_tex
from .graph import dependency_graph_tikz
from .tex import TEX_PACKAGES, ensure_tex, tex_available

__all__ = ["BuildResult", "render_tex", "build_pdf", "build_report", "tex_available", "ensure_tex",
           "TEX_PACKAGES", "dependency_graph_tikz"]

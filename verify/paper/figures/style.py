"""The figures' style: the Agg backend, the report's text width and font sizes, and the axis labels, panels and
legends every figure module shares.

The report includes every figure at the text width (6.5 in) and at most 3.64 in tall: figures are drawn within
that box (:data:`WIDTH`, :data:`MAX_HEIGHT`), so that the fonts below are their printed sizes (>= 8 pt); dense meshes
are rasterized, everything else stays vector.
"""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")   # before pyplot: no display
import matplotlib.pyplot as plt  # noqa: E402

from derivations.symbols import Ve, Vp, b, l, rho_v  # noqa: E402
from verify.paper.params import GameParameters  # noqa: E402

__all__ = ["WIDTH", "MAX_HEIGHT"]

#: the report's text width (inches): every figure is drawn at it
WIDTH = 6.5
#: the tallest figure the report prints at its drawn size (inches): it includes a figure at most 0.36 of the text
#: height (0.36 x 257 mm = 3.64 in) tall, so one drawn taller would be scaled down, its fonts with it (issue 28: no
#: figure text below 6 pt at print size)
MAX_HEIGHT = 3.6
matplotlib.rcParams.update({"font.size": 9, "axes.titlesize": 9, "axes.labelsize": 9, "xtick.labelsize": 8,
                            "ytick.labelsize": 8, "legend.fontsize": 8, "figure.titlesize": 9,
                            "legend.frameon": False, "pdf.fonttype": 42})

_Curve = tuple  # (x, y, label): two 1-D arrays of reduced coordinates of the same length, and a legend label


def _numeric(p: GameParameters) -> dict:
    return {l: p.l, b: p.b, Vp: p.Vp_max, Ve: p.Ve_max, rho_v: p.rho_v}


def _length(sym: str, p: GameParameters, note: str = "") -> str:
    """An axis label for a length coordinate: ``$x/l$`` when ``l = 1`` (the plotted numbers are then in units of
    ``l``), else the symbol with the value of ``l`` stated."""
    unit = f"${sym}/l$" if p.l == 1 else f"${sym}$ (length units, $l = {p.l:g}$)"
    return f"{unit} {note}".strip()


def _time(p: GameParameters, what: str = "capture time $T$") -> str:
    """An axis label for a time: in units of ``l / Vp_max`` when both are 1."""
    return f"{what} ($l/V_p^{{\\max}}$)" if p.l == 1 and p.Vp_max == 1 else f"{what} (time units)"


def _square(height: float = MAX_HEIGHT):
    """One equal-aspect panel at the text width, at most :data:`MAX_HEIGHT` tall; the room right of it holds a
    legend (``fig.legend`` 'outside')."""
    return plt.subplots(figsize=(WIDTH, min(height, MAX_HEIGHT)), layout="constrained")


def _legend_right(fig, ax, **kw) -> None:
    """The legend of ``ax`` outside the axes, on the right of the figure (constrained layout keeps it on the page)."""
    fig.legend(*ax.get_legend_handles_labels(), loc="outside right upper", **kw)


def _legend_below(fig, ax, ncols: int = 3, **kw) -> None:
    """The legend of ``ax`` (shared by every panel) below the panels."""
    fig.legend(*ax.get_legend_handles_labels(), loc="outside lower center", ncols=ncols, **kw)

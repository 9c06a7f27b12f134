"""The claim atlas map of one claim over (rho_v, rho_d) (:mod:`verify.paper.atlas`).

A claim with a key figure is mapped by it: each cell coloured by the figure's value (a labelled colour bar), a marker
for its status, hatched where the run gives no value (a skipped cell, for example where the barrier closes). A claim
without one is mapped by status alone. The map is drawn at the size the report prints it, two to a row
(:data:`MAP_WIDTH`), so that its fonts (:data:`FONT`, :data:`MATH_FONT`) are their printed sizes.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Mapping

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import ListedColormap, Normalize
from matplotlib.lines import Line2D
from matplotlib.patches import Patch, Rectangle

from verify.paper.figures.style import WIDTH
from verify.paper.params import barrier_closes

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["AtlasMap", "atlas_map_figure", "MAP_WIDTH", "FONT", "MATH_FONT", "STATUS_MARKERS"]

#: the map's width (inches): half the report's text width, less the gap between two maps of a row (the atlas
#: template includes each at the width of a 0.49-line-width minipage)
MAP_WIDTH = 0.49 * WIDTH

#: the marker of each status on a value map (its fill is the status's colour); shapes differ so that the map reads
#: in grey too
STATUS_MARKERS = {"certified": "o", "verified": "s", "refuted": "X", "failed": "^", "error": "P", "skipped": "D"}

#: the fill and hatch of a cell whose run gives no key figure
_NO_VALUE = {"facecolor": "#f4f4f4", "edgecolor": "#9a9a9a", "hatch": "////", "linewidth": 0.0}

#: the map's text sizes (points, printed): 8 pt, and 9 pt where a label has sub- or superscripts (mathtext draws them
#: at 0.7 of the size: 6.3 pt)
FONT, MATH_FONT = 8, 9


@dataclass(frozen=True)
class AtlasMap:
    """One claim's statuses and key figure over the atlas grid, for :func:`atlas_map_figure`.

    Parameters
    ----------
    claim, title : str
        The claim's id and title.
    rho_v, rho_d : tuple of float
        The grid's axes, of lengths ``n_v`` and ``n_d``.
    status : ndarray of str, shape (n_v, n_d)
        Each cell's status word (``""`` where the claim did not run).
    value : ndarray of float, shape (n_v, n_d)
        Each cell's key figure, ``nan`` where there is none.
    value_name, value_unit : str or None
        The key figure's name and unit (``None``: the claim has none).
    paper_point : tuple of float
        The paper's ``(rho_v, rho_d)``, marked on the map.
    ve_fraction : float
        ``Ve / Ve_max`` of every cell.
    colours : mapping
        Each status word, in the legend's order, to its fill colour (hex without ``#``; the statuses' own colours).
    """
    claim: str
    title: str
    rho_v: tuple
    rho_d: tuple
    status: Any
    value: Any
    value_name: str | None
    value_unit: str
    paper_point: tuple
    ve_fraction: float
    colours: Mapping[str, str]

    @property
    def has_values(self) -> bool:
        """Whether the map is one of the key figure (a named figure with a value at one cell at least)."""
        return bool(self.value_name) and bool(np.isfinite(np.asarray(self.value, float)).any())

    @property
    def value_label(self) -> str:
        """The colour bar's label: the key figure's name and unit (``phi* [deg]``)."""
        return f"{self.value_name} [{self.value_unit}]" if self.value_unit else str(self.value_name)


def _edges(axis) -> np.ndarray:
    a = np.asarray(axis, float)
    if a.size == 1:
        return np.array([a[0] - 0.05, a[0] + 0.05])
    mid = (a[1:] + a[:-1]) / 2
    return np.concatenate([[a[0] - (mid[0] - a[0])], mid, [a[-1] + (a[-1] - mid[-1])]])


def _value_norm(values: np.ndarray) -> Normalize:
    """The colour scale over the finite values (a flat one widened, so that a single value still has a colour)."""
    lo, hi = float(np.nanmin(values)), float(np.nanmax(values))
    if hi <= lo:
        pad = 0.5 * abs(lo) or 1.0
        lo, hi = lo - pad, hi + pad
    return Normalize(lo, hi)


def atlas_map_figure(data: AtlasMap) -> Figure:
    """The claim atlas map of one claim over ``(rho_d, rho_v)``.

    With a key figure: each cell coloured by its value (colour bar labelled with the figure's name and unit), a marker
    of its status (:data:`STATUS_MARKERS`, filled with the status's colour) and hatched where the run gives no value;
    without one: each cell coloured by its status. Both draw the curve where the barrier closes (Lemma 7:
    ``rho_v = tan(S)/rho_d``, from the parameters' own test) and the paper's point.
    """
    order = list(data.colours)
    ed, ev = _edges(data.rho_d), _edges(data.rho_v)
    fig, ax = plt.subplots(figsize=(MAP_WIDTH, 3.4), layout="constrained")
    handles: list = []
    if data.has_values:
        value = np.asarray(data.value, float)
        finite = np.isfinite(value)
        mesh = ax.pcolormesh(ed, ev, np.ma.masked_invalid(value), cmap="viridis", norm=_value_norm(value[finite]),
                             edgecolors="white", linewidth=0.4, rasterized=True)
        cb = fig.colorbar(mesh, ax=ax, location="right", shrink=0.95, pad=0.02)
        cb.set_label(data.value_label, fontsize=FONT)
        cb.ax.tick_params(labelsize=FONT)
        for i, j in zip(*np.nonzero(~finite)):
            ax.add_patch(Rectangle((ed[j], ev[i]), ed[j + 1] - ed[j], ev[i + 1] - ev[i], **_NO_VALUE))
        # the marker a little under half the smaller cell side (points), so that it never hides the cell's colour
        fig_w, fig_h = fig.get_size_inches()
        cell_pt = 72 * 0.75 * min(fig_w * 0.6 / len(data.rho_d), fig_h * 0.55 / len(data.rho_v))
        size = float(np.clip(0.4 * cell_pt, 3.0, 7.0)) ** 2
        dd, vv = np.meshgrid(np.asarray(data.rho_d, float), np.asarray(data.rho_v, float))
        for st in order:
            at = data.status == st
            if at.any():
                ax.scatter(dd[at], vv[at], s=size, marker=STATUS_MARKERS.get(st, "o"), c=f"#{data.colours[st]}",
                           edgecolors="black", linewidths=0.5, zorder=3)
                handles.append(Line2D([], [], marker=STATUS_MARKERS.get(st, "o"), linestyle="none", markersize=5,
                                      markerfacecolor=f"#{data.colours[st]}", markeredgecolor="black",
                                      markeredgewidth=0.5, label=st))
        if (~finite).any():
            handles.append(Patch(label="no key figure", **{**_NO_VALUE, "linewidth": 0.5}))
    else:
        code = np.full(data.status.shape, np.nan)
        for k, st in enumerate(order):
            code[data.status == st] = k
        cmap = ListedColormap([f"#{data.colours[st]}" for st in order])
        ax.pcolormesh(ed, ev, np.ma.masked_invalid(code), cmap=cmap, vmin=-0.5, vmax=len(order) - 0.5,
                      edgecolors="white", linewidth=0.4, rasterized=True)
        handles += [Patch(facecolor=f"#{data.colours[st]}", label=st) for st in order if (data.status == st).any()]
    # the barrier closes above this curve (Lemma 7), from the parameters' own test
    gd, gv = np.meshgrid(np.linspace(min(data.rho_d[0], 0.05), 1.0, 240), np.linspace(0.01, 0.99, 240))
    closes = np.vectorize(barrier_closes)(gv, gd).astype(float)
    ax.contour(gd, gv, closes, levels=[0.5], colors="black", linewidths=1.0, linestyles="--")
    ax.plot([data.paper_point[1]], [data.paper_point[0]], marker="*", color="gold", markeredgecolor="black",
            markersize=10, linestyle="none", zorder=4)
    # the two long entries first: a column of their own (the legend fills by column) keeps it within the map's width
    handles = [Line2D([], [], color="black", linestyle="--", label="barrier closes (Lemma 7)"),
               Line2D([], [], marker="*", color="gold", markeredgecolor="black", linestyle="none", markersize=8,
                      label="the paper's parameters"), *handles]
    ax.set_xlabel(r"$\rho_d = b/l$", fontsize=MATH_FONT)
    ax.set_ylabel(r"$\rho_v = V_e^{max}/V_p^{max}$", fontsize=MATH_FONT)
    ax.tick_params(labelsize=FONT)
    ax.set_xlim(max(ed[0], 0.0), min(ed[-1], 1.0 + (ed[-1] - data.rho_d[-1])))
    ax.set_ylim(max(ev[0], 0.0), min(ev[-1], 1.0))
    fig.legend(handles=handles, loc="outside lower center", ncols=2, fontsize=FONT, handlelength=1.2,
               handletextpad=0.4, columnspacing=0.8, borderaxespad=0.2)
    ax.set_title(f"{data.claim}  ($V_e = {data.ve_fraction:g}\\,V_e^{{max}}$)", fontsize=MATH_FONT)
    return fig

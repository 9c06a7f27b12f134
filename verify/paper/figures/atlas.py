"""The claim atlas map of one claim over (rho_v, rho_d) (:mod:`verify.paper.atlas`).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Mapping

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.patches import Patch

from verify.paper.params import barrier_closes

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["AtlasMap", "atlas_map_figure"]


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


def _edges(axis) -> np.ndarray:
    a = np.asarray(axis, float)
    if a.size == 1:
        return np.array([a[0] - 0.05, a[0] + 0.05])
    mid = (a[1:] + a[:-1]) / 2
    return np.concatenate([[a[0] - (mid[0] - a[0])], mid, [a[-1] + (a[-1] - mid[-1])]])


def atlas_map_figure(data: AtlasMap) -> Figure:
    """The claim atlas map of one claim: each cell coloured by its status over ``(rho_v, rho_d)``, the key figure as
    contours (labelled), the curve where the barrier closes (Lemma 7: ``rho_v = tan(S)/rho_d``) and the paper's point."""
    order = list(data.colours)
    code = np.full(data.status.shape, np.nan)
    for k, st in enumerate(order):
        code[data.status == st] = k
    fig, ax = plt.subplots(figsize=(4.0, 3.3))
    cmap = ListedColormap([f"#{data.colours[st]}" for st in order])
    ax.pcolormesh(_edges(data.rho_d), _edges(data.rho_v), np.ma.masked_invalid(code), cmap=cmap, vmin=-0.5,
                  vmax=len(order) - 0.5, edgecolors="white", linewidth=0.4, rasterized=True)
    # the barrier closes above this curve (Lemma 7), from the parameters' own test
    dd, vv = np.meshgrid(np.linspace(min(data.rho_d[0], 0.05), 1.0, 240), np.linspace(0.01, 0.99, 240))
    closes = np.vectorize(barrier_closes)(vv, dd).astype(float)
    ax.contour(dd, vv, closes, levels=[0.5], colors="black", linewidths=1.0, linestyles="--")
    finite = np.isfinite(data.value)
    if data.value_name and finite.sum() >= 4 and min(data.status.shape) >= 2 and np.ptp(data.value[finite]) > 0:
        cs = ax.contour(np.asarray(data.rho_d), np.asarray(data.rho_v), np.ma.masked_invalid(data.value), levels=6,
                        colors="#1f3a93", linewidths=0.8)
        ax.clabel(cs, fontsize=8, fmt="%.3g")
    ax.plot([data.paper_point[1]], [data.paper_point[0]], marker="*", color="gold", markeredgecolor="black",
            markersize=11, linestyle="none", label="the paper's parameters")
    ax.set_xlabel(r"$\rho_d = b/l$")
    ax.set_ylabel(r"$\rho_v = V_e^{max}/V_p^{max}$")
    ex, ey = _edges(data.rho_d), _edges(data.rho_v)
    ax.set_xlim(max(ex[0], 0.0), min(ex[-1], 1.0 + (ex[-1] - data.rho_d[-1])))
    ax.set_ylim(max(ey[0], 0.0), min(ey[-1], 1.0))
    present = [st for st in order if (data.status == st).any()]
    handles = [Patch(facecolor=f"#{data.colours[st]}", label=st) for st in present]
    handles.append(plt.Line2D([], [], color="black", linestyle="--", label="barrier closes (Lemma 7)"))
    if data.value_name and finite.sum() >= 4:
        unit = f" [{data.value_unit}]" if data.value_unit else ""
        handles.append(plt.Line2D([], [], color="#1f3a93", label=f"{data.value_name}{unit}"))
    handles.append(plt.Line2D([], [], marker="*", color="gold", markeredgecolor="black", linestyle="none",
                              label="the paper's parameters"))
    ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    ax.set_title(f"{data.claim}: {data.title}" + f"  ($V_e = {data.ve_fraction:g}\\,V_e^{{max}}$)", fontsize=9)
    return fig

"""Figures beyond the paper: the HJI value against the synthesis (issue 10), the HJI pursuer's controls, and the
value's two-sided bounds along the y-axis.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.patches import Patch

from verify.paper.game import Synthesis, hji
from verify.paper.params import GameParameters
from verify.paper.figures.section4 import _draw_partition
from verify.paper.figures.style import MAX_HEIGHT, WIDTH, _legend_below, _length, _square, _time

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from verify.paper.game.hji import CaptureTimeField

__all__ = ["HjiFields", "AxisBounds", "PlayersTable", "hji_gap_figure", "hji_controls_figure", "value_bounds_axis_figure",
           "players_table_figure"]


@dataclass(frozen=True)
class HjiFields:
    """One HJI study at one evader speed, for :func:`hji_gap_figure` and :func:`hji_controls_figure`.

    Parameters
    ----------
    speed : float
        The evader's speed the fields were solved for (the partition drawn is ``P(speed)``).
    fields : sequence of verify.paper.game.hji.CaptureTimeField
        The first-reach times on the study's grid sequence, coarsest first (three grids for Richardson extrapolation);
        the controls are read from the last, finest one.
    """
    speed: float
    fields: Sequence[CaptureTimeField]


@dataclass(frozen=True)
class AxisBounds:
    """The value bounds on the y-axis, for :func:`value_bounds_axis_figure`.

    Parameters
    ----------
    rows : sequence of mapping
        The evidence records of ``value-bounds`` with ``x == 0``, one per state and speed: ``speed``, ``y``,
        ``synthesis``, ``lower``, ``upper``, ``hji``, ``hji_error`` (``None`` where undecided, drawn as a gap).
    """
    rows: Sequence[Mapping[str, Any]]


def _hji_box(p: GameParameters, speed: float, n: int = 161):
    _, _, x_s, y_s, _ = hji.reference_domain(p, speed)
    X, Y = np.meshgrid(np.linspace(0, x_s, n), np.linspace(0, y_s, int(n * y_s / x_s)), indexing="xy")
    return X, Y, x_s, y_s


def hji_gap_figure(p: GameParameters, studies: Sequence[HjiFields]) -> Figure:
    """Quadrant I, one panel per study (evader speed): the extrapolated HJI capture time minus the synthesis's ``V``,
    with the contours where the gap is one and three HJI error bars, over the partition ``P(speed)``; one colour scale
    per panel, the legend shared below."""
    boxes = [_hji_box(p, st.speed, n=121) for st in studies]
    aspect = max(y_s / x_s for _, _, x_s, y_s in boxes)
    n = len(studies)
    # panels of width WIDTH / n at the tallest box's aspect, plus room for the colour bars and the legend
    fig, axes = plt.subplots(1, n, figsize=(WIDTH, min(1.6 + 0.84 * WIDTH * aspect / n, MAX_HEIGHT)),
                             squeeze=False, layout="constrained")
    for ax, st, (X, Y, x_s, y_s) in zip(axes[0], studies, boxes):
        speed, fields = st.speed, st.fields
        F = Synthesis.from_params(p, speed=speed).value(X, Y)
        value, error, _ = hji.group_extrapolation(hji.extrapolate(fields, X, Y), F.family)  # value-hji's family orders
        gap = np.where(np.hypot(X, Y) > p.l, value - F.V, np.nan)
        lim = float(np.nanpercentile(np.abs(gap), 99)) or 1e-3
        # rasterized: as vector PDF the mesh is thousands of paths and took seconds to write
        pc = ax.pcolormesh(X, Y, gap, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="auto", rasterized=True)
        cb = fig.colorbar(pc, ax=ax, shrink=0.8, location="bottom")
        cb.set_label(_time(p, r"$T_{\mathrm{HJI}} - V_{\mathrm{synthesis}}$"))
        z = np.abs(gap) / error
        ax.contour(X, Y, z, levels=[1.0], colors="0.35", linewidths=0.8, linestyles="--")
        ax.contour(X, Y, z, levels=[3.0], colors="k", linewidths=1.0)
        _draw_partition(ax, p, speed, "tab:green", f"P({speed:g})", y_s)
        th = np.linspace(0, np.pi / 2, 100)
        ax.fill(np.r_[0, p.l * np.sin(th)], np.r_[0, p.l * np.cos(th)], color="0.85")
        ax.set_xlim(0, x_s)
        ax.set_ylim(0, y_s)
        ax.set_aspect("equal")
        ax.set_xlabel(_length("x", p))
        ax.set_title(f"$V_e = {speed:g}$")
    axes[0][0].set_ylabel(_length("y", p, "(heading)"))
    ax = axes[0][0]
    ax.plot([], [], color="0.35", ls="--", lw=0.8, label="gap = 1 error bar")
    ax.plot([], [], color="k", lw=1.0, label="gap = 3 error bars")
    ax.fill([], [], color="0.85", label="capture disc")
    ax.plot([], [], color="tab:green", lw=3, label="UP, US (thick)")
    ax.plot([], [], color="tab:green", lw=1.8, ls="--", label="BS (dashed)")
    handles, labels = ax.get_legend_handles_labels()
    keep = [i for i, lab in enumerate(labels) if lab in ("gap = 1 error bar", "gap = 3 error bars", "capture disc",
                                                          "UP, US (thick)", "BS (dashed)")]
    fig.legend([handles[i] for i in keep], [labels[i] for i in keep], loc="outside lower center", ncols=3)
    return fig


def hji_controls_figure(p: GameParameters, study: HjiFields) -> Figure:
    """Quadrant I: the pursuer's controls read from the HJI gradient (finest grid of ``study``) over the partition of Table 1."""
    speed, field = study.speed, study.fields[-1]
    X, Y, x_s, y_s = _hji_box(p, speed, n=241)
    u1, u2 = field.pursuer_controls(X, Y)
    code = np.full(X.shape, np.nan)
    code[(u1 > 0) & (u2 > 0)] = 0
    code[u1 > u2] = 1
    code[u1 < u2] = 2
    code[(u1 < 0) & (u2 < 0)] = 3
    code[np.hypot(X, Y) <= p.l] = np.nan
    colors = ["#9ecae1", "#fdae6b", "#a1d99b", "#bcbddc"]
    names = ["straight", "rotate cw (toward +x)", "rotate ccw", "backward"]
    fig, ax = _square(height=min(0.8 + 3.6 * y_s / x_s, MAX_HEIGHT))
    ax.pcolormesh(X, Y, code, cmap=ListedColormap(colors), vmin=-0.5, vmax=3.5, shading="auto", rasterized=True)
    _draw_partition(ax, p, speed, "k", "Table 1", y_s)
    fig.legend(handles=[Patch(color=c, label=n) for c, n in zip(colors, names)] +
               [plt.Line2D([], [], color="k", label="Table 1: UP, TS, BS (dashed), US")], loc="outside right upper")
    ax.set_xlim(0, x_s)
    ax.set_ylim(0, y_s)
    ax.set_aspect("equal")
    ax.set_xlabel(_length("x", p))
    ax.set_ylabel(_length("y", p, "(heading)"))
    ax.set_title(f"Pursuer controls from the HJI gradient, $h = {field.spec.h:g}$, $V_e = {speed:g}$")
    return fig


def value_bounds_axis_figure(p: GameParameters, data: AxisBounds) -> Figure:
    """Along the y-axis, both speeds: the proven lower and upper bounds (the upper is the tracking pursuer's guarantee,
    ``V*`` on the axis), the sampled upper estimate, the HJI value with its error bar and the synthesis against ``y``
    (``data.rows``: the evidence records of ``value-bounds`` with ``x == 0``)."""
    rows = data.rows
    speeds = sorted({r["speed"] for r in rows}, reverse=True)
    fig, axes = plt.subplots(1, len(speeds), figsize=(WIDTH, MAX_HEIGHT), squeeze=False, layout="constrained")
    for ax, sp_ in zip(axes[0], speeds):
        rr = sorted((r for r in rows if r["speed"] == sp_), key=lambda r: r["y"])
        yv = np.array([r["y"] for r in rr])
        get = lambda k: np.array([np.nan if r[k] is None else r[k] for r in rr], float)
        ax.plot(yv, get("synthesis"), "k-", lw=1.2, label="synthesis (paper)")
        ax.plot(yv, get("lower"), "v-", color="tab:blue", ms=4, label="lower (proven): committed line or radial")
        ax.plot(yv, get("upper"), "^-", color="tab:red", ms=4, label="upper (proven): tracking pursuer, $V^*$")
        if all("upper_sampled" in r for r in rr):
            ax.plot(yv, get("upper_sampled"), "^:", color="tab:red", ms=3, alpha=0.5,
                    label="sampled: feedbacks vs worst evader found")
        ax.errorbar(yv, get("hji"), yerr=get("hji_error"), fmt="o", color="tab:green", ms=3, capsize=2,
                    label="HJI (extrapolated)")
        ax.axvline(p.l * p.Vp_max / sp_, color="0.5", ls=":", lw=1)
        ax.text(p.l * p.Vp_max / sp_, ax.get_ylim()[1], " $y_c$", va="top", fontsize=8, color="0.4")
        ax.set_xlabel(_length("y", p, "on the axis ($x = 0$)"))
        ax.set_ylabel(_time(p))
        ax.set_title(f"$V_e = {sp_:g}$")
    _legend_below(fig, axes[0][0], ncols=2)
    return fig


@dataclass(frozen=True)
class PlayersTable:
    """What the paper's strategies give away against the corrected ones, for :func:`players_table_figure`.

    Parameters
    ----------
    rows : sequence of mapping
        ``value-solution``'s ``players`` records: ``x``, ``y``, ``paper V_s``, ``V*``, ``lower``, ``upper`` (the proven
        bracket; ``upper`` ``None`` where no side is proven), the paper's pursuer against the strongest evader found
        (``None``: no capture within ``t_max``), the paper's evader against the strongest pursuer found, and the
        corrected players against each other.
    t_max : float
        The horizon of the plays (a stall is shown as ``> t_max``).
    hold : float
        The sampled-data hold of the plays.
    """
    rows: Sequence[Mapping[str, Any]]
    t_max: float
    hold: float


def players_table_figure(p: GameParameters, data: PlayersTable) -> Figure:
    """The players' table of issue 29 (item 4) drawn as a table: per start state, the paper's value ``V_s``, the
    corrected ``V*``, the proven bracket, and the capture times of the paper's pursuer against the strongest evader
    found, of the paper's evader against the strongest pursuer found, and of the corrected players against each
    other (sampled data)."""
    cols = ["state $(x, y)$", "$V_s$ (paper)", "$V^*$", "proven bracket", "$\\Pi_P$ vs best\nevader found",
            "$\\Gamma_P$ vs best\npursuer found", "corrected vs\ncorrected"]

    def num(v):
        return "--" if v is None else f"{v:.3f}"
    cells = []
    for r in data.rows:
        br = f"[{r['lower']:.3f}, {num(r['upper'])}]"
        pp = r["paper's pursuer vs the strongest evader found"]
        cells.append([f"({r['x']:.3g}, {r['y']:.3g})", num(r["paper V_s"]), num(r["V*"]), br,
                      f"> {data.t_max:.3g} (stalls)" if pp is None else num(pp),
                      num(r["paper's evader vs the strongest pursuer found"]), num(r["corrected vs corrected"])])
    fig, ax = plt.subplots(figsize=(WIDTH, 0.5 + 0.24 * (len(cells) + 2)), layout="constrained")
    ax.axis("off")
    tab = ax.table(cellText=cells, colLabels=cols, loc="center", cellLoc="center",
                   colWidths=[0.15, 0.11, 0.09, 0.17, 0.18, 0.16, 0.14])
    tab.auto_set_font_size(False)
    tab.set_fontsize(7)
    tab.scale(1.0, 1.35)
    for (i, _), cell in tab.get_celld().items():
        if i == 0:
            cell.set_height(cell.get_height() * 1.9)
            cell.set_text_props(fontweight="bold")
    ax.set_title(f"$V_e = {p.Ve_max:g}$: sampled data at hold {data.hold:g}; '--': no proven upper side", fontsize=8)
    return fig

"""Figures of Section 4 (and the surfaces of Section 5's Eq. (9)): the singular surfaces, the partition of Table 1
(Fig. 2(b)) and of two speeds (Remark 2, Fig. 4), the synthesis's regions (Fig. 2(a)) and value, and the OCP's
trajectories against the partition.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Sequence

import matplotlib.pyplot as plt
import numpy as np
import sympy as sp

from derivations.paths import barrier, retro_path, transition_surface
from derivations.quartic import eliminate_s
from derivations.symbols import s, tau, x, y
from verify.paper.game import Partition, Region, Synthesis
from verify.paper.params import GameParameters
from verify.paper.figures.style import _Curve, _legend_right, _length, _numeric, _square, _time

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["OcpTrajectories", "singular_surfaces_figure", "partition_figure", "two_partitions_figure", "regions_figure",
           "value_function_figure", "ocp_trajectories_figure"]


@dataclass(frozen=True)
class OcpTrajectories:
    """Minimum-time trajectories of the optimal-control solver in the reduced space, for :func:`ocp_trajectories_figure`.

    Parameters
    ----------
    paths : sequence of (numpy.ndarray, numpy.ndarray, str)
        One ``(x, y, label)`` per solve: 1-D arrays of the reduced coordinates along it, of one length, the
        first entry the start (marked with a dot); the label is not drawn.
    """
    paths: Sequence[_Curve]


def singular_surfaces_figure(p: GameParameters) -> Figure:
    """Quadrant I: UP, the straight paths, the TS (Eq. (9)), the barrier, the US, and the zero set of (A.2)."""
    num = _numeric(p)
    T, B, P = transition_surface(), barrier(), retro_path()
    fx = sp.lambdify(s, T.x.subs(num), "numpy")
    fy = sp.lambdify(s, T.y.subs(num), "numpy")
    fig, ax = _square()
    th = np.linspace(0, math.pi / 2, 200)
    ax.plot(p.l * np.sin(th), p.l * np.cos(th), color="0.6", lw=1, label="terminal circle")
    up = np.linspace(0, p.S, 100)
    ax.plot(p.l * np.sin(up), p.l * np.cos(up), "k", lw=3, label="UP ($|s|<S$)")
    # a few straight retro-time paths, each until it meets the y-axis or switches (Lemmas 8-9)
    px = sp.lambdify((s, tau), P.forward[0].subs(num), "numpy")
    py = sp.lambdify((s, tau), P.forward[1].subs(num), "numpy")
    tau_c = p.l / p.Ve_max
    for k, sv in enumerate(np.linspace(0.05, p.S, 9)):
        tau_s = p.b * math.cos(sv) / (p.Vp_max * math.sin(sv))
        tt = np.linspace(0, min(tau_c, tau_s), 50)
        ax.plot(px(sv, tt), py(sv, tt), color="tab:gray", lw=0.8, ls=":",
                label="straight retro-time paths" if k == 0 else None)
    if p.s_c < p.S:
        ss = np.linspace(p.s_c, p.S, 300)
        ax.plot(fx(ss), fy(ss), color="tab:red", lw=2, label="TS, Eq. (9)")
    bs = [float(e.subs(num)) for e in B.start]
    be = [float(e.subs(num)) for e in B.end]
    ax.plot([bs[0], be[0]], [bs[1], be[1]], color="magenta", lw=2, label="BS (Lemma 7)")
    top = max(3.0 * p.y_c, 4.0)
    ax.plot([0, 0], [p.y_c, top], color="tab:blue", lw=3, label="US ($y \\geq y_c$)")
    # zero set of the quartic (A.2): the whole curve of Eq. (9), of which the TS is one arc
    F = sp.lambdify((x, y), eliminate_s().generator.subs(num), "numpy")
    X, Y = np.meshgrid(np.linspace(0, top, 400), np.linspace(0, top, 400))
    ax.contour(X, Y, F(X, Y), levels=[0], colors="tab:orange", linewidths=0.8, linestyles="--")
    ax.plot([], [], color="tab:orange", ls="--", lw=0.8, label="$F=0$, Eq. (A.2)")
    ax.set_xlim(0, top)
    ax.set_ylim(0, top)
    ax.set_aspect("equal")
    ax.set_xlabel(_length("x", p))
    ax.set_ylabel(_length("y", p))
    ax.set_title(f"Singular surfaces, quadrant I ($\\rho_v={p.rho_v:g}$, $\\rho_d={p.rho_d:g}$)")
    _legend_right(fig, ax)
    return fig


def _draw_partition(ax, p: GameParameters, speed: float, color: str, label: str, extent: float, fill: bool = False):
    P = Partition.from_params(p, speed)
    S = P.surfaces
    ss = np.linspace(S.s_c, S.usable_part_angle, 300)
    tx, ty = S.transition_surface(ss)
    up = np.linspace(0, S.usable_part_angle, 100)
    ax.plot(S.l * np.sin(up), S.l * np.cos(up), color=color, lw=3)
    ax.plot(tx, ty, color=color, lw=1.8, label=f"{label}: TS")
    ax.plot([S.bup[0], S.barrier_end[0]], [S.bup[1], S.barrier_end[1]], color=color, lw=1.8, ls="--")
    ax.plot([0, 0], [S.y_c, extent], color=color, lw=3, alpha=0.6)
    return P


def partition_figure(p: GameParameters, extent: float = 4.0) -> Figure:
    """Fig. 2(b): ``R_S`` (straight) and ``R_R`` (rotate) of ``P(Ve_max)`` over all four quadrants, from the classifier."""
    P = Partition.from_params(p)
    g = np.linspace(-extent, extent, 801)
    X, Y = np.meshgrid(g, g)
    c = P.classify(X, Y)
    fig, ax = _square()
    img = np.where(c.region == Region.CAPTURED, 0, np.where(c.straight, 1, 2))
    ax.contourf(X, Y, img, levels=[-0.5, 0.5, 1.5, 2.5], colors=["white", "#9ecae1", "#fdd0a2"])
    ax.plot([-extent, -p.l], [0, 0], color="tab:orange", lw=2.5)
    ax.plot([p.l, extent], [0, 0], color="tab:orange", lw=2.5, label="DS")
    ax.plot([0, 0], [P.surfaces.y_c, extent], color="tab:blue", lw=3, label="US")
    ax.plot([0, 0], [-P.surfaces.y_c, -extent], color="tab:blue", lw=3)
    th = np.linspace(0, 2 * np.pi, 400)
    ax.plot(p.l * np.sin(th), p.l * np.cos(th), color="0.3", lw=1, label="capture circle")
    ax.fill([], [], color="#9ecae1", label="$R_S$: straight")
    ax.fill([], [], color="#fdd0a2", label="$R_R$: rotate")
    ax.set_aspect("equal")
    ax.set_xlabel(_length("x", p))
    ax.set_ylabel(_length("y", p, "(heading)"))
    ax.set_title(f"Fig. 2(b): the partition $P(V_e^{{\\max}})$, $V_e^{{\\max}}={p.Ve_max:g}$")
    _legend_right(fig, ax)
    return fig


def two_partitions_figure(p: GameParameters, extent: float = 3.0) -> Figure:
    """Figs. 3 and 4: ``P(Ve_max)`` and ``P(Ve)`` in quadrant I, the ``s`` intervals, and ``R_S' - R_S`` shaded."""
    A, B = Partition.from_params(p), Partition.from_params(p, p.Ve)
    g = np.linspace(0, extent, 700)
    X, Y = np.meshgrid(g, g)
    a, c = A.classify(X, Y), B.classify(X, Y)
    band = c.straight & ~a.straight
    fig, ax = _square()
    ax.contourf(X, Y, band.astype(float), levels=[0.5, 1.5], colors=["#c7e9c0"])
    _draw_partition(ax, p, p.Ve_max, "tab:red", f"$P(V_e^{{\\max}}={p.Ve_max:g})$", extent)
    _draw_partition(ax, p, p.Ve, "tab:purple", f"$P(V_e={p.Ve:g})$", extent)
    th = np.linspace(0, np.pi / 2, 200)
    ax.plot(p.l * np.sin(th), p.l * np.cos(th), color="0.5", lw=0.8)
    for ang, lab in [(A.surfaces.s_c, "$s_c$"), (A.surfaces.usable_part_angle, "$S$"), (B.surfaces.s_c, "$s_c'$"),
                     (B.surfaces.usable_part_angle, "$S'$")]:
        ax.plot([0, 1.12 * p.l * np.sin(ang)], [0, 1.12 * p.l * np.cos(ang)], color="0.4", lw=0.6, ls=":")
        ax.text(1.17 * p.l * np.sin(ang), 1.17 * p.l * np.cos(ang), lab, fontsize=8)
    ax.fill([], [], color="#c7e9c0", label="$R_S' - R_S$ (Fig. 4)")
    ax.plot(*p.q1, "ko", ms=4)
    ax.text(p.q1[0] + 0.05, p.q1[1], "$q_1$", fontsize=8)
    ax.set_xlim(0, extent)
    ax.set_ylim(0, extent)
    ax.set_aspect("equal")
    ax.set_xlabel(_length("x", p))
    ax.set_ylabel(_length("y", p))
    ax.set_title("Figs. 3-4: two partitions and $R_S' - R_S$")
    ax.plot([], [], color="0.4", lw=3, label="UP (thick), US (thick, faded)")
    ax.plot([], [], color="0.4", lw=1.8, ls="--", label="BS (dashed)")
    _legend_right(fig, ax)
    return fig


def regions_figure(p: GameParameters, extent: float = 3.5) -> Figure:
    """Fig. 2(a): Regions I, II, III (and the fan at ``(0, y_c)``) of quadrant I from the synthesis, with the surfaces."""
    Sy = Synthesis.from_params(p)
    S = Sy.partition.surfaces
    g = np.linspace(1e-4, extent, 500)
    X, Y = np.meshgrid(g, g)
    F = Sy.value(X, Y)
    fam = np.where(F.family == 6, 5, F.family).astype(float)
    fig, ax = _square()
    colors = ["white", "#9ecae1", "#6baed6", "#fdae6b", "#e7969c", "#c7e9c0"]  # captured, I, US, II, fan, III
    ax.contourf(X, Y, fam, levels=np.arange(-0.5, 6.0, 1.0), colors=colors)
    for _code, lab, col in [(1, "Region I", colors[1]), (3, "Region II", colors[3]), (4, "fan at $(0, y_c)$", colors[4]),
                           (5, "Region III", colors[5])]:
        ax.fill([], [], color=col, label=lab)
    ss = np.linspace(S.s_c, S.usable_part_angle, 300)
    tx, ty = S.transition_surface(ss)
    ax.plot(tx, ty, color="tab:red", lw=2, label="TS")
    ax.plot([S.bup[0], S.barrier_end[0]], [S.bup[1], S.barrier_end[1]], color="magenta", lw=2, label="BS")
    ax.plot([0, 0], [S.y_c, extent], color="tab:blue", lw=3, label="US")
    ax.plot([p.l, extent], [0, 0], color="tab:orange", lw=3, label="DS")
    up = np.linspace(0, S.usable_part_angle, 100)
    ax.plot(p.l * np.sin(up), p.l * np.cos(up), "k", lw=3, label="UP")
    trib = Sy.tributaries()
    ax.plot(*trib["II_edge"], color="darkgreen", ls="--", lw=1.2, label="tributary (fan edges)")
    ax.plot(*trib["III_edge"], color="darkgreen", ls="--", lw=1.2)
    ax.set_xlim(0, extent)
    ax.set_ylim(0, extent)
    ax.set_aspect("equal")
    ax.set_xlabel(_length("x", p))
    ax.set_ylabel(_length("y", p))
    ax.set_title("Fig. 2(a): regions of quadrant I (synthesis)")
    _legend_right(fig, ax)
    return fig


def value_function_figure(p: GameParameters, extent: float = 4.0) -> Figure:
    """Contours of the capture time ``V`` with the evader's optimal directions (Eq. (8)), whole plane.

    ``extent`` is in units of ``l`` (the drawing scales with the game)."""
    Sy = Synthesis.from_params(p)
    extent = extent * p.l
    g = np.linspace(-extent, extent, 241)
    X, Y = np.meshgrid(g, g)
    F = Sy.value(X, Y)
    fig, ax = _square()
    vmax = float(np.nanmax(F.V)) if np.isfinite(F.V).any() else 0.0
    levels = np.linspace(0.0, vmax, 9)[1:]   # eight levels whatever the time scale (l / Vp_max)
    if vmax > 0:
        cs = ax.contour(X, Y, F.V, levels=levels, cmap="viridis", linewidths=0.8)
        ax.clabel(cs, fontsize=8, fmt="%.3g")
        cb = fig.colorbar(cs, ax=ax, shrink=0.7, location="bottom")
        cb.set_label(_time(p, "capture time $V$"))
    q = np.linspace(-extent, extent, 17)
    QX, QY = np.meshgrid(q, q)
    Fq = Sy.value(QX, QY)
    dx, dy = Fq.evader_direction
    ax.quiver(QX, QY, dx, dy, color="tab:red", scale=30, width=0.003, label="evader's optimal direction, Eq. (8)")
    th = np.linspace(0, 2 * np.pi, 300)
    ax.plot(p.l * np.sin(th), p.l * np.cos(th), "k", lw=1, label="capture circle")
    ax.plot([], [], color=plt.get_cmap("viridis")(0.5), lw=0.8, label="level sets of $V$ (labelled)")
    ax.set_aspect("equal")
    ax.set_xlabel(_length("x", p))
    ax.set_ylabel(_length("y", p, "(heading)"))
    ax.set_title("Capture time $V$ and the evader's optimal direction")
    _legend_right(fig, ax)
    return fig


def ocp_trajectories_figure(p: GameParameters, data: OcpTrajectories, extent: float = 4.0) -> Figure:
    """CasADi minimum-time trajectories (``data.paths``), drawn in the reduced space over the partition ``P(Ve_max)``."""
    P = Partition.from_params(p)
    g = np.linspace(-extent, extent, 601)
    X, Y = np.meshgrid(g, g)
    c = P.classify(X, Y)
    img = np.where(c.region == 0, 0, np.where(c.straight, 1, 2))
    fig, ax = _square()
    ax.contourf(X, Y, img, levels=[-0.5, 0.5, 1.5, 2.5], colors=["white", "#c6dbef", "#fdd0a2"])
    for k, (xs, ys, _lab) in enumerate(data.paths):
        ax.plot(xs, ys, lw=1.3, label=f"OCP solutions ({len(data.paths)}), one colour each" if k == 0 else None)
        ax.plot(xs[0], ys[0], "ko", ms=3, label="start" if k == 0 else None)
    th = np.linspace(0, 2 * np.pi, 300)
    ax.plot(p.l * np.sin(th), p.l * np.cos(th), "k", lw=1, label="capture circle")
    ax.fill([], [], color="#c6dbef", label="$R_S$: straight")
    ax.fill([], [], color="#fdd0a2", label="$R_R$: rotate")
    ax.set_aspect("equal")
    ax.set_xlim(-extent, extent)
    ax.set_ylim(-extent, extent)
    ax.set_xlabel(_length("x", p))
    ax.set_ylabel(_length("y", p, "(heading)"))
    ax.set_title("CasADi minimum-time play over $P(V_e^{\\max})$")
    _legend_right(fig, ax)
    return fig

"""Figures of Section 5: Theorem 1's two plays (Fig. 5), Corollary 1's set Omega, and Lemma 2's cycle without capture
(Fig. 6).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Mapping, Sequence

import matplotlib.pyplot as plt
import numpy as np

from verify.paper.params import GameParameters
from verify.paper.figures.section4 import _draw_partition
from verify.paper.figures.style import MAX_HEIGHT, WIDTH, _Curve, _length, _time
from verify.paper.game import Partition

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from verify.paper.game.play import Trajectory

__all__ = ["Theorem1Plays", "OmegaMaps", "CycleDrawing", "theorem1_figure", "omega_map_figure", "lemma2_cycle_figure"]


@dataclass(frozen=True)
class Theorem1Plays:
    """The two plays of Fig. 5, from ``q1`` against ``Gamma_P(Ve)``, for :func:`theorem1_figure`.

    Parameters
    ----------
    pi_ve, pi_vmax : verify.paper.game.play.Trajectory
        The plays of ``Pi_P(Ve)`` and of ``Pi_P(Ve_max)``; each ``arrays()`` gives 1-D arrays of one length
        (``t``, the reduced ``x, y``, the realistic ``Px, Py, Ex, Ey``), the last entry at capture.
    """
    pi_ve: Trajectory
    pi_vmax: Trajectory


@dataclass(frozen=True)
class OmegaMaps:
    """The time ``Pi_P(Ve)`` saves over ``Pi_P(Ve_max)`` on ``R_S' - R_S``, per speed, for :func:`omega_map_figure`.

    Parameters
    ----------
    maps : sequence of (float, numpy.ndarray)
        One ``(Ve, saved)`` per panel: ``saved`` of shape ``(n, n)`` on cell centres of ``[0, extent]^2`` (quadrant I,
        row index ``y``, column index ``x``), ``nan`` outside ``R_S' - R_S`` and 0 where nothing is saved.
    extent : float
        The side of that square, in the units of the parameters.
    """
    maps: Sequence[tuple[float, np.ndarray]]
    extent: float


@dataclass(frozen=True)
class CycleDrawing:
    """The Lemma 2 cycle and the plays around it, for :func:`lemma2_cycle_figure`.

    Parameters
    ----------
    c2, c1 : (numpy.ndarray, numpy.ndarray)
        Reduced ``(x, y)`` of the cycle's arcs: C2 (rotate in place, evader at ``Ve_max``) from ``q`` to ``q2``, then
        C1 (straight, evader at ``Ve``) back to ``q``; 1-D arrays, each pair of one length.
    q, q2 : (float, float)
        The cycle's corners in the reduced space.
    capture : (numpy.ndarray, numpy.ndarray)
        Reduced ``(x, y)`` of ``Pi_P(Ve_max)`` against the same evader from ``q`` until capture.
    realistic : mapping of str to numpy.ndarray
        ``Px, Py, Ex, Ey``: 1-D arrays of one length, both players in the plane over some periods of the cycle.
    realistic_title : str
        The title of the realistic-space panel.
    others : sequence of (numpy.ndarray, numpy.ndarray, str)
        More closed orbits ``(x, y, label)`` for the first panel.
    """
    c2: tuple[np.ndarray, np.ndarray]
    c1: tuple[np.ndarray, np.ndarray]
    q: tuple[float, float]
    q2: tuple[float, float]
    capture: tuple[np.ndarray, np.ndarray]
    realistic: Mapping[str, np.ndarray]
    realistic_title: str = "realistic space"
    others: Sequence[_Curve] = ()


def theorem1_figure(p: GameParameters, plays: Theorem1Plays, extent: float = 1.6) -> Figure:
    """Fig. 5: the plays of ``Pi_P(Ve)`` and ``Pi_P(Ve_max)`` from ``q1`` against ``Gamma_P(Ve)``, reduced and realistic space."""
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(WIDTH, MAX_HEIGHT), layout="constrained")
    _draw_partition(a1, p, p.Ve_max, "tab:blue", "$P(V_e^{\\max})$", extent)
    _draw_partition(a1, p, p.Ve, "tab:cyan", "$P(V_e)$", extent)
    th = np.linspace(0, 2 * np.pi, 300)
    a1.plot(p.l * np.sin(th), p.l * np.cos(th), "k", lw=1)
    for tr, col, lab in ((plays.pi_ve, "c", "$\\Pi_{P(V_e)}$"), (plays.pi_vmax, "b", "$\\Pi_{P(V_e^{\\max})}$")):
        d = tr.arrays()
        a1.plot(d["x"], d["y"], color=col, lw=2, label=f"{lab}: $T$ = {d['t'][-1]:.4f}")
        a2.plot(d["Px"], d["Py"], color=col, lw=2, label=f"pursuer, {lab}")
        a2.plot(d["Ex"], d["Ey"], color=col, lw=1, ls="--", label=f"evader vs {lab}")
        a2.plot(d["Px"][-1] + p.l * np.cos(th), d["Py"][-1] + p.l * np.sin(th), color=col, lw=0.6)
    a1.plot(*p.q1, "ko", ms=4)
    a1.annotate("$q_1$", p.q1, textcoords="offset points", xytext=(4, 4))
    a1.set_xlim(0, extent)
    a1.set_ylim(0, extent)
    a1.set_aspect("equal")
    a1.set_xlabel(_length("x", p))
    a1.set_ylabel(_length("y", p))
    a1.plot([], [], color="tab:blue", lw=3, label="$P(V_e^{\\max})$: UP, US (thick), BS (dashed)")
    a1.plot([], [], color="tab:cyan", lw=3, label="$P(V_e)$: UP, US (thick), BS (dashed)")
    a1.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16))
    a1.set_title("reduced space")
    a2.set_aspect("equal")
    a2.set_xlabel(_length("X", p))
    a2.set_ylabel(_length("Y", p))
    a2.plot([], [], color="0.4", lw=0.6, label="capture circle at the end")
    a2.legend(loc="upper center", bbox_to_anchor=(0.5, -0.16))
    a2.set_title("realistic space")
    return fig


def omega_map_figure(p: GameParameters, data: OmegaMaps) -> Figure:
    """Corollary 1: the time ``Pi_P(Ve)`` saves over ``Pi_P(Ve_max)`` on ``R_S' - R_S`` (quadrant I), one panel per speed."""
    maps, extent = data.maps, data.extent
    fig, axes = plt.subplots(1, len(maps), figsize=(WIDTH, min(1.3 + WIDTH / max(len(maps), 2), MAX_HEIGHT)), squeeze=False,
                             layout="constrained", sharey=True)
    th = np.linspace(0, np.pi / 2, 100)
    top = max([float(np.nanmax(img)) for _, img in maps if np.isfinite(img).any()] + [1e-12])
    for k, (ax, (v, img)) in enumerate(zip(axes[0], maps)):
        im = ax.imshow(img, origin="lower", extent=(0, extent, 0, extent), cmap="viridis", vmin=0.0, vmax=top)
        ax.plot(p.l * np.sin(th), p.l * np.cos(th), "k", lw=1)
        ax.set_title(f"$V_e = {v:g}$")
        ax.set_xlabel(_length("x", p))
        if k == 0:
            ax.set_ylabel(_length("y", p))
    cb = fig.colorbar(im, ax=axes[0].tolist(), location="bottom", shrink=0.6)
    cb.set_label(_time(p, "time saved $T_{\\Pi_P(V_e^{\\max})} - T_{\\Pi_P(V_e)}$ on $R_S' - R_S$ (blank: outside)"))
    return fig


def lemma2_cycle_figure(p: GameParameters, data: CycleDrawing, extent: float = 1.6) -> Figure:
    """Fig. 6 / Lemma 2: the cycle's arcs C2 (rotate, ``Ve_max``) and C1 (straight, ``Ve``) over ``P(Ve_max)`` and ``P(Ve)``.

    Panels: quadrant I with both partitions; the cycle in coordinates
    along and across the chord ``q -> q2`` (the arcs nearly overlap at true scale); the realistic space.
    """
    A, B = Partition.from_params(p), Partition.from_params(p, p.Ve)
    fig, m = plt.subplot_mosaic([["A", "L"], ["B", "C"]], figsize=(WIDTH, MAX_HEIGHT), layout="constrained")
    axes = [m["A"], m["B"], m["C"]]
    g = np.linspace(0, extent, 500)
    X, Y = np.meshgrid(g, g)
    band = B.classify(X, Y).straight & ~A.classify(X, Y).straight
    q, q2 = np.asarray(data.q, float), np.asarray(data.q2, float)
    arcs, realistic = {"C2": data.c2, "C1": data.c1}, data.realistic
    ax = axes[0]
    ax.contourf(X, Y, band.astype(float), levels=[0.5, 1.5], colors=["#c7e9c0"])
    _draw_partition(ax, p, p.Ve_max, "tab:red", f"$P(V_e^{{\\max}}={p.Ve_max:g})$", extent)
    _draw_partition(ax, p, p.Ve, "tab:purple", f"$P(V_e={p.Ve:g})$", extent)
    th = np.linspace(0, np.pi / 2, 300)
    ax.plot(p.l * np.sin(th), p.l * np.cos(th), color="0.5", lw=0.8)
    ax.plot(*data.capture, color="tab:gray", lw=1.0, ls="-.", label="$\\Pi_{P(V_e^{\\max})}$ from $q$: captured")
    for xs, ys, lab in data.others:
        ax.plot(xs, ys, color="k", lw=0.9, ls=":", label=lab)
    ax.plot(*arcs["C2"], color="tab:orange", lw=2.2, label="C2: rotate, $V_e^{\\max}$")
    ax.plot(*arcs["C1"], color="tab:blue", lw=1.2, label="C1: straight, $V_e$")
    ax.plot(*q, "ko", ms=3)
    ax.text(q[0], q[1], "  $q$", fontsize=8, va="top")
    ax.fill([], [], color="#c7e9c0", label="$R_S' - R_S$")
    ax.set_xlim(0, extent)
    ax.set_ylim(0, extent)
    ax.set_aspect("equal")
    ax.set_xlabel(_length("x", p))
    ax.set_ylabel(_length("y", p))
    ax.set_title("the cycle over both partitions (quadrant I)")
    ax.plot([], [], color="0.4", lw=1.8, ls="--", label="BS of each partition (dashed)")
    m["L"].axis("off")
    m["L"].legend(*ax.get_legend_handles_labels(), loc="center")
    # chord coordinates: along (0 at q, 1 at q2) and across (signed, in units of l)
    d = q2 - q
    L2 = float(d @ d)
    nrm = np.array([-d[1], d[0]]) / math.sqrt(L2)
    ax = axes[1]
    for key, col, lab in (("C2", "tab:orange", "C2: rotate in place, evader at $V_e^{\\max}$"),
                          ("C1", "tab:blue", "C1: straight, evader at $V_e$")):
        xs, ys = (np.asarray(v) - c for v, c in zip(arcs[key], q))
        ax.plot((xs * d[0] + ys * d[1]) / L2, (xs * nrm[0] + ys * nrm[1]) / p.l, color=col, lw=2, label=lab)
    ax.plot([0], [0], "ko", ms=4)
    ax.plot([1], [0], "ks", ms=4)
    ax.text(0, 0, "  $q$", fontsize=8, va="top")
    ax.text(1, 0, "  $q_2$", fontsize=8, va="bottom")
    ax.set_xlabel("along the chord $q \\to q_2$ (fraction of $|q_2 - q|$)")
    ax.set_ylabel("across the chord ($/l$)")
    ax.set_title(f"chord coordinates ($|q_2 - q| = {math.sqrt(L2):.3g}\\,l$)")
    ax.legend(loc="best")
    ax = axes[2]
    ax.plot(realistic["Px"], realistic["Py"], color="tab:red", lw=1.0, label="pursuer")
    ax.plot(realistic["Ex"], realistic["Ey"], color="tab:green", lw=1.0, label="evader")
    ax.plot(realistic["Px"][0], realistic["Py"][0], "o", color="tab:red", ms=4)
    ax.plot(realistic["Ex"][0], realistic["Ey"][0], "o", color="tab:green", ms=4)
    ax.set_aspect("equal")
    ax.set_xlabel(_length("X", p))
    ax.set_ylabel(_length("Y", p))
    ax.set_title(data.realistic_title)
    ax.legend(loc="best")
    return fig
